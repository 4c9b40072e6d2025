//! Command handling: the one place where [`AppCommand`]s change the app. [`IacaApp::apply`]
//! drains the queue in passes within the frame, so a follow-up that a handler pushes
//! (Save → SaveTo, a dialog's answer, the command waiting for the unsaved-changes
//! prompt) runs in the same frame. Each concern of [`AppCommand`] has its handler, an
//! exhaustive match whose every arm says whether the command makes the status line's
//! message stale ([`Stale`]): the run, the view choices, files and the document, editing,
//! presentation mode (recording, experiments and exports have theirs in their modules).

use std::sync::Arc;

use iaca::{Scenario, World};

use super::command::{
    EditCommand, FileCommand, MAX_PASSES, PresentCommand, RunCommand, Stale, ViewCommand,
};
use super::edit;
use super::rival::{Pinned, RivalChoice, ghost_of};
use super::{
    AppCommand, BUNDLED, Document, IacaApp, Message, MessageKind, Pheromone, RunState, Shown,
    Speed, Topic, UnsavedChoice, files, loader, present, record, speed_of,
};
use iaca_render::OrbitCamera;

impl IacaApp {
    /// Act on every command pushed so far, and on the follow-ups they push, in passes
    /// (at most `MAX_PASSES` = 16; what is left then waits for the next frame). A frame does
    /// this after drawing; tests and tools that drive the app without a window call it.
    pub fn apply(&mut self, ctx: &egui::Context) {
        for _ in 0..MAX_PASSES {
            let cmds = self.commands.take();
            if cmds.is_empty() {
                return;
            }
            for cmd in cmds {
                self.handle(cmd, ctx);
            }
        }
        if !self.commands.is_empty() {
            log::warn!(
                "{} follow-up commands left for the next frame",
                self.commands.pending().len()
            );
        }
    }

    /// Act on one command: its concern's handler, whose arms each say whether it makes
    /// the status line's message stale ([`Stale`]).
    fn handle(&mut self, cmd: AppCommand, ctx: &egui::Context) {
        match cmd {
            AppCommand::Run(c) => self.handle_run(c, ctx),
            AppCommand::View(c) => self.handle_view(c),
            AppCommand::File(c) => self.handle_file(c, ctx),
            AppCommand::Edit(c) => self.handle_edit(c),
            AppCommand::Present(c) => self.handle_present(c, ctx),
            AppCommand::Record(c) => {
                // Every recording command is an action.
                self.stale(Stale::Clears);
                record::apply(self, c);
            }
            AppCommand::Experiment(c) => super::experiments::apply(self, c, ctx),
            AppCommand::Export(c) => {
                // Every export command is an action.
                self.stale(Stale::Clears);
                super::export::apply(self, c);
            }
        }
    }

    /// Drop the status line's message when the command makes it stale.
    pub(super) fn stale(&mut self, stale: Stale) {
        match stale {
            Stale::Clears => self.message = None,
            Stale::Keeps => {}
        }
    }

    /// The colony run: playback, parameters, algorithm, seed, the timeline, the
    /// side-by-side rival. Each is applied to the rival too (lockstep), except a
    /// parameter change when the rival runs a pinned set. A parameter, algorithm or seed
    /// change keeps the run's best path as the ghost.
    fn handle_run(&mut self, cmd: RunCommand, ctx: &egui::Context) {
        // Read before the command clears it: scrubbing after a scrub pause keeps it.
        let scrub_pause = matches!(
            self.message,
            Some(Message {
                topic: Topic::ScrubPause,
                ..
            })
        );
        match cmd {
            RunCommand::Play => {
                self.stale(Stale::Clears);
                let spec = self.spec();
                let restart = self.run.finished;
                if let Some(m) = self.run.play(|| spec) {
                    self.message = Some(m);
                }
                let rspec = self.rival_spec();
                if let Some(r) = self.rival.run_mut() {
                    // A new colony run restarts the rival too (`play` restarts a finished
                    // one); a rival that finished alone (a pinned set of fewer iterations)
                    // stays at its end while the colony goes on.
                    if restart && !r.finished {
                        r.reset(rspec.clone());
                    }
                    if restart || !r.finished {
                        let _ = r.play(|| rspec);
                    }
                }
            }
            RunCommand::Pause => {
                self.stale(Stale::Clears);
                self.run.pause();
                self.on_rival(RunState::pause);
            }
            RunCommand::Step => {
                self.stale(Stale::Clears);
                self.run.step();
                self.on_rival(RunState::step);
            }
            RunCommand::RunToEnd => {
                self.stale(Stale::Clears);
                self.run.run_to_end();
                self.on_rival(RunState::run_to_end);
            }
            RunCommand::Reset => {
                self.stale(Stale::Clears);
                self.restart_runs();
            }
            RunCommand::SetSpeed(speed) => {
                self.stale(Stale::Keeps);
                (self.state.speed_ips, self.state.max_speed) = match speed {
                    Speed::IterationsPerSecond(ips) => (ips, false),
                    Speed::Max { kept_ips } => (kept_ips, true),
                };
                let ips = speed_of(&self.state);
                self.run.set_speed(ips);
                self.on_rival(|r| r.set_speed(ips));
            }
            RunCommand::SetParams(p) => {
                self.stale(Stale::Clears);
                if p.validate().is_ok() {
                    if *p != self.doc.scenario.colony {
                        self.keep_ghost(true);
                    }
                    self.doc.scenario.colony = (*p).clone();
                    if self.rival.follows_parameters() {
                        let rp = p.clone();
                        self.on_rival(|r| r.set_params(rp));
                    }
                    self.run.set_params(p);
                }
            }
            RunCommand::SetAlgorithm(a) => {
                self.stale(Stale::Clears);
                self.keep_ghost(false);
                self.state.algorithm = a;
                self.restart_runs();
            }
            RunCommand::SetSeed(s) => {
                self.stale(Stale::Clears);
                self.keep_ghost(false);
                self.state.seed = s;
                self.restart_runs();
            }
            RunCommand::ShowIteration(k) => {
                self.stale(Stale::Clears);
                if let Some(m) = self.run.show_iteration(k, scrub_pause) {
                    self.message = Some(m);
                }
                // The rival shows the same iteration (`extras`); scrubbing pauses it too.
                if k.is_some() {
                    self.on_rival(RunState::pause);
                }
            }
            RunCommand::SetSideBySide(on) => {
                self.stale(Stale::Clears);
                self.set_side_by_side(on, ctx);
            }
            RunCommand::SetRival(choice) => {
                self.stale(Stale::Clears);
                self.rival.choice = choice;
                if choice == RivalChoice::Pinned && self.rival.pinned.is_none() {
                    self.rival.pinned = Some(self.pin());
                }
                self.catch_up_rival();
            }
            RunCommand::PinParameters => {
                self.stale(Stale::Clears);
                self.rival.pinned = Some(self.pin());
                if self.rival.choice == RivalChoice::Pinned {
                    self.catch_up_rival();
                }
            }
        }
    }

    /// Apply `f` to the side-by-side rival's run, when there is one.
    fn on_rival(&mut self, f: impl FnOnce(&mut RunState)) {
        if let Some(r) = self.rival.run_mut() {
            f(r);
        }
    }

    /// A new run of the colony, and of the rival when there is one, from iteration 0.
    fn restart_runs(&mut self) {
        self.run.reset(self.spec());
        let rspec = self.rival_spec();
        self.on_rival(|r| r.reset(rspec));
    }

    /// Keep the run's best path as the ghost (when it has one). `once_per_iteration`:
    /// a slider drag (many changes at one iteration) keeps the path from before its
    /// first change.
    fn keep_ghost(&mut self, once_per_iteration: bool) {
        let at = (self.run.run_id, self.iterations_done());
        if once_per_iteration && self.ghost.as_ref().is_some_and(|g| g.at == at) {
            return;
        }
        if let Some(g) = ghost_of(&self.run, self.doc.generation, self.ghost.as_ref()) {
            self.ghost = Some(g);
        }
    }

    /// Side by side on or off: the rival starts in step with the colony, or stops.
    fn set_side_by_side(&mut self, on: bool, ctx: &egui::Context) {
        if !on {
            self.rival.run = None;
        } else if !self.rival.on() {
            let repaint = ctx.clone();
            match RunState::spawn(
                self.rival_spec(),
                speed_of(&self.state),
                Box::new(move || repaint.request_repaint()),
            ) {
                Ok(r) => {
                    self.rival.run = Some(r);
                    self.catch_up_rival();
                }
                Err(e) => {
                    self.message = Some(Message::new(
                        MessageKind::Error,
                        format!("cannot start the side-by-side colony: {e}"),
                    ));
                }
            }
        }
    }

    /// The current parameters and algorithm, to pin.
    fn pin(&self) -> Pinned {
        Pinned {
            algorithm: self.state.algorithm,
            params: self.doc.scenario.colony.clone(),
        }
    }

    /// Restart the rival on its spec and bring it to the colony's iteration (playing
    /// when the colony plays), so that both are in step.
    fn catch_up_rival(&mut self) {
        let spec = self.rival_spec();
        let done = self.iterations_done();
        let playing = self.run.playing;
        self.on_rival(|r| {
            r.reset(spec.clone());
            r.step_by(done);
            if playing {
                let _ = r.play(|| spec);
            }
        });
    }

    /// View choices: what shows, the camera, the status line. They keep the message
    /// (a message they bring replaces it).
    fn handle_view(&mut self, cmd: ViewCommand) {
        match cmd {
            ViewCommand::SetViewMode(m) => {
                self.stale(Stale::Keeps);
                self.state.view_mode = m;
            }
            ViewCommand::SetPlotsPanel(shown) => {
                self.stale(Stale::Keeps);
                self.state.show_plots = shown == Shown::Open;
            }
            ViewCommand::SetHelp(shown) => {
                self.stale(Stale::Keeps);
                self.state.show_help = shown == Shown::Open;
            }
            ViewCommand::SetLayers(l) => {
                self.stale(Stale::Keeps);
                self.state.layers = l;
            }
            ViewCommand::SetExaggeration(x) => {
                self.stale(Stale::Keeps);
                self.state.exaggeration = x;
            }
            ViewCommand::SetCamera(cam) => {
                self.stale(Stale::Keeps);
                // The user moved the camera: it stops following the path or the aircraft
                // (the flight goes on).
                self.follow = None;
                self.stop_chase();
                self.state.camera = cam;
            }
            ViewCommand::SetTopZoom(z) => {
                self.stale(Stale::Keeps);
                self.state.top_zoom = z;
            }
            ViewCommand::CameraTopDown => {
                self.stale(Stale::Keeps);
                self.follow = None;
                self.stop_chase();
                // Fitted to the 3D pane's own size, so a narrow pane shows the whole map.
                let vp = self
                    .view
                    .view3d_rect
                    .map_or([1500.0, 1000.0], |r| [r.width(), r.height()]);
                // Clear of the legend, as Reset view and Fit.
                let base =
                    OrbitCamera::top_down_fitted(&self.doc.world, vp, self.state.exaggeration);
                let cam = match self.view.view3d_rect {
                    Some(rect) => super::view3d::fitted_clear_of_legend(self, rect, base),
                    None => base,
                };
                self.state.camera = Some(cam);
            }
            ViewCommand::CameraReset => {
                self.stale(Stale::Keeps);
                self.follow = None;
                self.stop_chase();
                self.state.camera = None;
            }
            ViewCommand::CameraPreset(preset) => {
                self.stale(Stale::Keeps);
                self.follow = None;
                self.stop_chase();
                self.present.auto_orbit = false;
                let rect = self.view.view3d_rect.unwrap_or_else(|| {
                    egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1500.0, 1000.0))
                });
                self.state.camera = Some(super::camera_presets::preset_camera(self, rect, preset));
            }
            ViewCommand::FollowPath(on) => {
                self.stale(Stale::Keeps);
                if !on {
                    self.follow = None;
                } else if super::camera_presets::start_follow(self) {
                    self.present.auto_orbit = false;
                    self.stop_chase();
                } else {
                    self.message = Some(Message::new(
                        MessageKind::Warning,
                        "No best path to follow yet: run the colony first",
                    ));
                }
            }
            ViewCommand::Fly(on) => {
                self.stale(Stale::Keeps);
                if !on {
                    self.fly = None;
                    if self.planning_flight() {
                        self.drift = None;
                    }
                } else if !super::fly::start(self) {
                    self.message = Some(Message::new(
                        MessageKind::Warning,
                        "No track to fly yet: run the colony first",
                    ));
                }
            }
            ViewCommand::SetFlyChase(on) => {
                self.stale(Stale::Keeps);
                self.state.fly_chase = on;
                if let Some(f) = &mut self.fly {
                    f.chase = on;
                }
                if on && self.fly.is_some() {
                    self.follow = None;
                    self.present.auto_orbit = false;
                }
            }
            ViewCommand::SetFlyReplan(on) => {
                self.stale(Stale::Keeps);
                self.state.fly_replan = on;
            }
            ViewCommand::SeekFlight(t_s) => {
                self.stale(Stale::Keeps);
                super::fly::seek(self, t_s);
            }
            ViewCommand::SetFlyTimeScale(x) => {
                self.stale(Stale::Keeps);
                let r = super::fly::TIME_SCALE_RANGE;
                self.state.fly_time_scale = x.clamp(*r.start(), *r.end());
            }
            ViewCommand::Tell(m) => {
                self.stale(Stale::Keeps);
                self.message = Some(m);
            }
        }
    }

    /// The camera was moved by other means: the chase camera lets go of the aircraft
    /// (the flight goes on).
    fn stop_chase(&mut self) {
        if let Some(f) = &mut self.fly {
            f.chase = false;
        }
    }

    /// Presentation mode: a view choice, it keeps the message.
    fn handle_present(&mut self, cmd: PresentCommand, ctx: &egui::Context) {
        match cmd {
            PresentCommand::SetOn(on) => {
                self.stale(Stale::Keeps);
                present::set(self, ctx, on);
            }
            PresentCommand::SetAutoOrbit(on) => {
                self.stale(Stale::Keeps);
                self.present.auto_orbit = on && self.present.on;
                if self.present.auto_orbit {
                    self.follow = None;
                    self.stop_chase();
                }
            }
        }
    }

    /// Files and the document: open, new, save, the prompts, quit.
    fn handle_file(&mut self, cmd: FileCommand, ctx: &egui::Context) {
        match cmd {
            FileCommand::Open(ref path) => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    let p = path.clone();
                    let what = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    self.loader.start(
                        what,
                        Some(path.clone()),
                        Box::new(move || {
                            Scenario::load_with_text(&p)
                                .map(|(s, text)| (s, Some(text)))
                                .map_err(|e| e.to_string())
                        }),
                    );
                }
            }
            FileCommand::OpenBundled(name) => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone()))
                    && let Some((_, text)) = BUNDLED.iter().find(|(n, _)| *n == name)
                {
                    let text: &'static str = text;
                    self.loader.start(
                        format!("{name}.toml"),
                        None,
                        Box::new(move || {
                            Scenario::from_toml_str(text, &format!("{name}.toml"))
                                .map(|s| (s, Some(text.to_owned())))
                                .map_err(|e| e.to_string())
                        }),
                    );
                }
            }
            FileCommand::OpenDialog => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    match files::pick_open(self.no_dialog.as_deref()) {
                        files::Picked::Path(p) => {
                            self.commands.push(AppCommand::File(FileCommand::Open(p)));
                        }
                        files::Picked::Cancelled => {}
                        files::Picked::Unavailable(why) => {
                            self.path_prompt =
                                Some(files::PathPrompt::open(&why, self.doc.path.as_deref()));
                        }
                    }
                }
            }
            FileCommand::ImportDemDialog => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    match files::pick_dem(self.no_dialog.as_deref()) {
                        files::Picked::Path(p) => {
                            self.commands
                                .push(AppCommand::File(FileCommand::ImportDem(p)));
                        }
                        files::Picked::Cancelled => {}
                        files::Picked::Unavailable(why) => {
                            self.path_prompt = Some(files::PathPrompt::import_dem(
                                &why,
                                self.doc.path.as_deref(),
                            ));
                        }
                    }
                }
            }
            FileCommand::ImportDem(ref path) => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    let path = path.clone();
                    let base = self.doc.scenario.clone();
                    let note = self.import_note.clone();
                    self.loader.start(
                        format!("DEM {}", path.display()),
                        None,
                        Box::new(move || {
                            let (s, text) = files::scenario_over_dem(&path, &base)?;
                            if let Ok(mut n) = note.lock() {
                                *n = Some(text);
                            }
                            Ok((s, None))
                        }),
                    );
                }
            }
            FileCommand::New => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    self.loader.start(
                        "new scenario".into(),
                        None,
                        Box::new(|| Ok((files::new_scenario(), None))),
                    );
                }
            }
            FileCommand::Save => {
                self.stale(Stale::Clears);
                match self.doc.path.clone() {
                    Some(p) => self.commands.push(AppCommand::File(FileCommand::SaveTo(p))),
                    None => self.commands.push(AppCommand::File(FileCommand::SaveAs)),
                }
            }
            FileCommand::SaveAs => {
                self.stale(Stale::Clears);
                match files::pick_save(
                    self.no_dialog.as_deref(),
                    self.doc.path.as_deref(),
                    &self.doc.scenario.name,
                ) {
                    files::Picked::Path(p) => {
                        self.commands.push(AppCommand::File(FileCommand::SaveTo(p)));
                    }
                    files::Picked::Cancelled => self.pending = None,
                    files::Picked::Unavailable(why) => {
                        self.path_prompt = Some(files::PathPrompt::save(
                            &why,
                            self.doc.path.as_deref(),
                            &self.doc.scenario.name,
                        ));
                    }
                }
            }
            FileCommand::SaveTo(path) => {
                self.stale(Stale::Clears);
                self.keep_dem_found(&path);
                match self.save_to(&path) {
                    Ok(text) => {
                        self.doc.saved = self.doc.scenario.clone();
                        self.doc.saved_text = Some(text);
                        self.doc.path = Some(path.clone());
                        self.state.remember(&path);
                        self.message = Some(Message::new(
                            MessageKind::Info,
                            format!("saved {}", path.display()),
                        ));
                        if let Some(next) = self.pending.take() {
                            self.commands.push(next);
                        }
                    }
                    Err(e) => {
                        self.pending = None;
                        self.error =
                            Some(format!("Not saved; the previous file is intact.\n\n{e}"));
                    }
                }
            }
            FileCommand::PathPromptText(text) => {
                self.stale(Stale::Keeps);
                if let Some(p) = &mut self.path_prompt {
                    p.text = text;
                }
            }
            FileCommand::ClosePathPrompt => {
                self.stale(Stale::Keeps);
                self.path_prompt = None;
            }
            FileCommand::DismissError => {
                self.stale(Stale::Keeps);
                self.error = None;
            }
            FileCommand::Quit => {
                self.stale(Stale::Clears);
                if self.guard(AppCommand::File(cmd.clone())) {
                    self.allow_close = true;
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            FileCommand::Unsaved(choice) => {
                self.stale(Stale::Clears);
                let Some(next) = self.pending.take() else {
                    return;
                };
                match choice {
                    UnsavedChoice::Cancel => {}
                    UnsavedChoice::Discard => {
                        self.doc.saved = self.doc.scenario.clone();
                        self.commands.push(next);
                    }
                    UnsavedChoice::Save => {
                        self.pending = Some(next);
                        self.commands.push(AppCommand::File(FileCommand::Save));
                    }
                }
            }
        }
    }

    /// Editing the scenario: edits, drags, undo/redo, the selection, the tool. An edit,
    /// undo, redo or selection is an action; the gestures and the tool keep the message.
    fn handle_edit(&mut self, cmd: EditCommand) {
        match cmd {
            // A large grid: the edit is checked at once and its world builds on the
            // "world" thread; a small one builds it here (less than a frame).
            EditCommand::Apply(e)
                if builds_off_thread(self.doc.scenario.space.grid)
                    || matches!(e, edit::Edit::SetGrid(g) if builds_off_thread(g)) =>
            {
                self.stale(Stale::Clears);
                let current = &self.doc.scenario;
                match edit::apply_checked(current, &e) {
                    Ok(next) => {
                        self.edit.edited(&e, current.clone(), &next);
                        self.set_scenario(next, None);
                    }
                    Err(err) => {
                        let text = format!("edit refused: {}", edit::refusal(&err));
                        self.message = Some(Message::edit_error(text));
                    }
                }
            }
            EditCommand::Apply(e) => {
                self.stale(Stale::Clears);
                let current = &self.doc.scenario;
                match edit::apply_with_world(current, &e) {
                    Ok((next, world)) => {
                        self.edit.edited(&e, current.clone(), &next);
                        self.set_scenario(next, Some(world));
                    }
                    Err(err) => {
                        let text = format!("edit refused: {}", edit::refusal(&err));
                        self.message = Some(Message::edit_error(text));
                    }
                }
            }
            EditCommand::BeginDrag => {
                self.stale(Stale::Keeps);
                self.edit.undo.begin_drag(&self.doc.scenario);
            }
            EditCommand::EndDrag => {
                self.stale(Stale::Keeps);
                self.edit.undo.end_drag(&self.doc.scenario);
            }
            EditCommand::Grab(drag) => {
                self.stale(Stale::Keeps);
                self.edit.grab(drag, &self.doc.scenario);
            }
            EditCommand::Release => {
                self.stale(Stale::Keeps);
                self.edit.release(&self.doc.scenario);
            }
            EditCommand::ContextMenu { at_km, selection } => {
                self.stale(Stale::Keeps);
                self.edit.context_menu(at_km, selection);
            }
            EditCommand::Undo => {
                self.stale(Stale::Clears);
                if let Some(prev) = self.edit.undo(&self.doc.scenario) {
                    self.set_scenario(prev, None);
                }
            }
            EditCommand::Redo => {
                self.stale(Stale::Clears);
                if let Some(next) = self.edit.redo(&self.doc.scenario) {
                    self.set_scenario(next, None);
                }
            }
            EditCommand::Select(sel) => {
                self.stale(Stale::Clears);
                self.edit.select(sel);
            }
            EditCommand::ToggleSelect(sel) => {
                self.stale(Stale::Clears);
                self.edit.toggle(sel);
            }
            EditCommand::SelectAll(list) => {
                self.stale(Stale::Clears);
                self.edit.select_all(&list);
            }
            EditCommand::SetTool(t) => {
                self.stale(Stale::Keeps);
                self.edit.tool = t;
            }
            EditCommand::CancelTool => {
                self.stale(Stale::Keeps);
                self.edit.cancel_tool();
            }
            EditCommand::SetKeepPheromone(p) => {
                self.stale(Stale::Keeps);
                self.state.keep_pheromone = p == Pheromone::Keep;
            }
        }
    }

    /// Replace the scenario after an edit, undo or redo: rebuild the world and restart the
    /// colony, carrying the pheromone over when "keep pheromone" is on and the grid is the same.
    fn set_scenario(&mut self, scenario: Scenario, world: Option<World>) {
        if world.is_none() && builds_off_thread(scenario.space.grid) {
            // The edited scenario shows at once (threats, fields); the world on screen and
            // the colony stay until the "world" thread has built the new one.
            self.world_jobs.start(scenario.clone());
            self.doc.scenario = scenario;
            return;
        }
        self.install_world(scenario, world);
    }

    /// Take the world the "world" thread built for the latest edit (a frame step).
    pub(super) fn poll_world(&mut self) {
        let wait = self.background.wait_limit();
        match self.world_jobs.poll(wait) {
            None => {}
            Some(Ok(world)) => {
                let scenario = world.scenario().clone();
                self.install_world(scenario, Some(world));
            }
            Some(Err(e)) => {
                // Not expected (the edit passed the same checks); the edit is undone.
                self.message = Some(Message::edit_error(format!("edit refused: {e}")));
                self.doc.scenario = self.doc.world.scenario().clone();
            }
        }
    }

    /// Replace the document's scenario and world and restart the colony (see [`Self::set_scenario`]).
    fn install_world(&mut self, scenario: Scenario, world: Option<World>) {
        let world = match world.map_or_else(|| World::new(&scenario), Ok) {
            Ok(w) => Arc::new(w),
            Err(e) => {
                self.message = Some(Message::edit_error(format!("edit refused: {e}")));
                return;
            }
        };
        let same_grid = world.nx() == self.doc.world.nx() && world.ny() == self.doc.world.ny();
        let carry = (self.state.keep_pheromone && same_grid)
            .then(|| self.run.latest_pheromone())
            .flatten();
        let rival_carry = (self.state.keep_pheromone && same_grid)
            .then(|| self.rival.run().and_then(RunState::latest_pheromone))
            .flatten();
        self.doc.replace(scenario, world);
        self.start_optimum();
        self.view.top_texture = None;
        let mut spec = self.spec();
        spec.pheromone = carry;
        self.run.replace(spec);
        // The rival follows the edit (its own pheromone carried the same way); the ghost
        // belongs to the old world and is no longer drawn.
        let mut rspec = self.rival_spec();
        rspec.pheromone = rival_carry;
        self.on_rival(|r| r.replace(rspec));
    }

    /// Run `cmd` now, or ask first when it would drop unsaved changes.
    fn guard(&mut self, cmd: AppCommand) -> bool {
        if self.doc.dirty() {
            self.pending = Some(cmd);
            false
        } else {
            true
        }
    }

    /// Save the document to `path` over the text it came from (comments and layout
    /// kept), or plainly when it has none; returns the text written.
    /// Before saving into another folder: a `[terrain] dem` relative to the scenario's
    /// present folder becomes absolute, so that the saved file still finds its DEM.
    fn keep_dem_found(&mut self, path: &std::path::Path) {
        let old_dir = self.doc.path.as_deref().and_then(std::path::Path::parent);
        let new_dir = path.parent();
        if let (Some(old), Some(t)) = (old_dir, self.doc.scenario.space.terrain.as_mut())
            && std::path::Path::new(&t.dem).is_relative()
            && new_dir.map(std::path::absolute).and_then(Result::ok)
                != std::path::absolute(old).ok()
        {
            let abs = std::path::absolute(old.join(&t.dem)).unwrap_or_else(|_| old.join(&t.dem));
            t.dem = abs.display().to_string();
        }
    }

    fn save_to(&self, path: &std::path::Path) -> Result<String, iaca::SaveError> {
        let s = &self.doc.scenario;
        match &self.doc.saved_text {
            Some(original) => s.save_over(path, original),
            None => s.save(path).map(|()| s.to_toml_string()),
        }
    }

    /// Take the scenario being opened once its world is built.
    pub(super) fn poll_load(&mut self) {
        let wait = self.background.wait_limit();
        let Some(loaded) = self.loader.poll(wait) else {
            return;
        };
        if self.doc.dirty() && loaded.result.is_ok() {
            // Edited while it loaded (the unsaved-changes prompt came before the load).
            self.message = Some(Message::new(
                MessageKind::Warning,
                "The scenario was edited while another one loaded: that one was not opened",
            ));
            return;
        }
        let loader::Loaded { path, result } = *loaded;
        match result {
            Ok((scenario, text, world)) => {
                let mut doc = Document::with_world(scenario, path, self.doc.generation + 1, world);
                doc.saved_text = text;
                if let Some(p) = &doc.path {
                    self.state.remember(p);
                }
                self.doc = doc;
                self.world_jobs.cancel();
                self.start_optimum();
                self.state.camera = None;
                self.view.top_texture = None;
                // An imported DEM says what was chosen for it.
                self.message = self
                    .import_note
                    .lock()
                    .ok()
                    .and_then(|mut n| n.take())
                    .map(|t| Message::new(MessageKind::Info, t));
                self.edit.opened();
                self.restart_runs();
            }
            Err(e) => {
                self.error = Some(format!(
                    "The scenario was not opened; the current one is unchanged.\n\n{e}"
                ));
            }
        }
    }
}

/// Whether an edit of `scenario` builds its world on the "world" thread (a large grid).
fn builds_off_thread([nx, ny]: [u32; 2]) -> bool {
    u64::from(nx) * u64::from(ny) >= super::loader::ASYNC_WORLD_NODES
}

#[cfg(test)]
mod tests {
    use super::super::edit::Selection;
    use super::super::state::{Layers, ViewMode};
    use super::super::{AppCommand, IacaApp, MessageKind, Shown, Tool};
    use crate::command::{EditCommand, FileCommand, RunCommand, ViewCommand};
    use iaca::scenario::Peak;

    /// Push `cmds` and run one frame's command passes.
    fn apply(app: &mut IacaApp, ctx: &egui::Context, cmds: impl IntoIterator<Item = AppCommand>) {
        for c in cmds {
            app.push(c);
        }
        app.apply(ctx);
    }

    fn peak() -> Peak {
        Peak {
            center_km: [30.0, 30.0],
            height_km: 2.0,
            spread_km: [5.0, 5.0],
        }
    }

    #[test]
    fn a_follow_up_command_takes_effect_in_the_same_frame() {
        let dir = tempfile::tempdir().expect("a temp dir");
        let path = dir.path().join("saved.toml");
        let (mut app, ctx) = IacaApp::headless();
        app.doc.path = Some(path.clone());
        app.doc.scenario.name = "renamed".into();
        assert!(app.doc.dirty());
        // Save pushes SaveTo(path): both run in this one call.
        apply(&mut app, &ctx, [AppCommand::File(FileCommand::Save)]);
        assert!(app.commands.is_empty(), "nothing left for the next frame");
        assert!(!app.doc.dirty(), "saved in the same frame");
        assert!(path.exists());
        assert_eq!(app.message().map(|m| m.0), Some(MessageKind::Info));
    }

    #[test]
    fn a_command_waiting_for_the_prompt_runs_in_the_frame_of_the_answer() {
        let (mut app, ctx) = IacaApp::headless();
        app.doc.scenario.name = "edited".into();
        apply(
            &mut app,
            &ctx,
            [AppCommand::File(FileCommand::OpenBundled("easy"))],
        );
        assert!(app.prompting(), "unsaved changes: asks first");
        // Discard → OpenBundled again → the load starts, all in this frame.
        apply(
            &mut app,
            &ctx,
            [AppCommand::File(FileCommand::Unsaved(
                super::UnsavedChoice::Discard,
            ))],
        );
        assert!(!app.prompting());
        assert_eq!(app.loading(), Some("easy.toml"));
    }

    #[test]
    fn set_params_takes_valid_parameters_only() {
        let (mut app, ctx) = IacaApp::headless();
        let mut p = app.doc.scenario.colony.clone();
        p.alpha = 1.25;
        apply(
            &mut app,
            &ctx,
            [AppCommand::Run(RunCommand::SetParams(Box::new(p.clone())))],
        );
        assert_eq!(app.doc.scenario.colony.alpha, 1.25);
        app.sync();
        assert_eq!(app.engine_params().alpha, 1.25);
        p.rho = 7.0;
        apply(
            &mut app,
            &ctx,
            [AppCommand::Run(RunCommand::SetParams(Box::new(p)))],
        );
        assert_eq!(app.doc.scenario.colony.rho, Scenario::paper().colony.rho);
    }

    use iaca::Scenario;

    #[test]
    fn view_commands_change_the_view_state() {
        let (mut app, ctx) = IacaApp::headless();
        let layers = Layers {
            heatmap: false,
            optimum: true,
            ..Layers::default()
        };
        apply(
            &mut app,
            &ctx,
            [
                AppCommand::View(ViewCommand::SetViewMode(ViewMode::Top)),
                AppCommand::View(ViewCommand::SetLayers(layers)),
                AppCommand::View(ViewCommand::SetExaggeration(3.5)),
                AppCommand::View(ViewCommand::SetPlotsPanel(Shown::Closed)),
                AppCommand::View(ViewCommand::SetHelp(Shown::Closed)),
                AppCommand::Edit(EditCommand::SetKeepPheromone(super::Pheromone::Keep)),
                AppCommand::Edit(EditCommand::SetTool(Tool::AddWindShear)),
                AppCommand::Run(RunCommand::SetSpeed(super::Speed::Max { kept_ips: 7.0 })),
            ],
        );
        let s = &app.state;
        assert_eq!(s.view_mode, ViewMode::Top);
        assert_eq!(s.layers, layers);
        assert_eq!(s.exaggeration, 3.5);
        assert!(!s.show_plots && !s.show_help && s.keep_pheromone);
        assert_eq!((s.speed_ips, s.max_speed), (7.0, true));
        assert_eq!(app.edit.tool, Tool::AddWindShear);
        apply(&mut app, &ctx, [AppCommand::Edit(EditCommand::CancelTool)]);
        assert_eq!(app.edit.tool, Tool::Select);
    }

    #[test]
    fn view_commands_keep_the_message() {
        let (mut app, ctx) = IacaApp::headless();
        apply(
            &mut app,
            &ctx,
            [
                AppCommand::View(ViewCommand::Tell(super::Message::new(
                    MessageKind::Warning,
                    "look",
                ))),
                AppCommand::View(ViewCommand::SetViewMode(ViewMode::ThreeD)),
                AppCommand::View(ViewCommand::SetExaggeration(2.0)),
            ],
        );
        assert_eq!(app.message(), Some((MessageKind::Warning, "look")));
        apply(&mut app, &ctx, [AppCommand::Run(RunCommand::Step)]);
        assert_eq!(app.message(), None, "an action clears it");
    }

    #[test]
    fn view_choices_keep_the_message_and_actions_clear_it() {
        let told = || {
            AppCommand::View(ViewCommand::Tell(super::Message::new(
                MessageKind::Warning,
                "look",
            )))
        };
        for keeps in [
            AppCommand::View(ViewCommand::SetViewMode(ViewMode::Top)),
            AppCommand::View(ViewCommand::SetLayers(Layers::default())),
            AppCommand::View(ViewCommand::SetExaggeration(3.0)),
            AppCommand::Edit(EditCommand::SetTool(Tool::AddPeak)),
            AppCommand::View(ViewCommand::SetHelp(Shown::Closed)),
            AppCommand::View(ViewCommand::SetCamera(None)),
            AppCommand::Edit(EditCommand::Release),
        ] {
            let (mut app, ctx) = IacaApp::headless();
            apply(&mut app, &ctx, [told(), keeps.clone()]);
            assert!(app.message().is_some(), "{keeps:?} keeps the message");
        }
        for clears in [
            AppCommand::Run(RunCommand::Play),
            AppCommand::Edit(EditCommand::Undo),
            AppCommand::Edit(EditCommand::Select(None)),
            AppCommand::Run(RunCommand::SetSeed(3)),
        ] {
            let (mut app, ctx) = IacaApp::headless();
            apply(&mut app, &ctx, [told(), clears.clone()]);
            assert!(app.message().is_none(), "{clears:?} clears the message");
        }
    }

    #[test]
    fn edit_select_undo_redo() {
        let (mut app, ctx) = IacaApp::headless();
        let before = app.doc.scenario.clone();
        let generation = app.doc.generation;
        apply(
            &mut app,
            &ctx,
            [AppCommand::Edit(EditCommand::Apply(
                super::super::edit::Edit::AddPeak(peak()),
            ))],
        );
        assert_eq!(app.doc.scenario.peaks.len(), before.peaks.len() + 1);
        assert_eq!(app.doc.generation, generation + 1, "the world was rebuilt");
        assert_eq!(
            app.edit.selection,
            Some(Selection::Peak(before.peaks.len()))
        );
        apply(
            &mut app,
            &ctx,
            [AppCommand::Edit(EditCommand::Select(Some(Selection::Goal)))],
        );
        assert_eq!(app.edit.selection, Some(Selection::Goal));
        apply(&mut app, &ctx, [AppCommand::Edit(EditCommand::Undo)]);
        assert_eq!(app.doc.scenario, before);
        assert_eq!(app.edit.undo.redo_len(), 1);
        apply(&mut app, &ctx, [AppCommand::Edit(EditCommand::Redo)]);
        assert_eq!(app.doc.scenario.peaks.len(), before.peaks.len() + 1);
        // A refused edit changes nothing and says why.
        let after = app.doc.scenario.clone();
        apply(
            &mut app,
            &ctx,
            [AppCommand::Edit(EditCommand::Apply(
                super::super::edit::Edit::Delete(Selection::Peak(99)),
            ))],
        );
        assert_eq!(app.doc.scenario, after);
        assert!(
            app.message()
                .is_some_and(|m| m.1.starts_with("edit refused"))
        );
    }

    #[test]
    fn show_iteration_and_playback_through_the_app() {
        let (mut app, ctx) = IacaApp::headless();
        apply(
            &mut app,
            &ctx,
            [
                AppCommand::Run(RunCommand::Step),
                AppCommand::Run(RunCommand::Step),
            ],
        );
        app.sync();
        assert_eq!(app.iterations_done(), 2);
        apply(
            &mut app,
            &ctx,
            [AppCommand::Run(RunCommand::ShowIteration(Some(1)))],
        );
        assert_eq!(app.shown_snapshot().map(|s| s.iteration), Some(1));
        apply(
            &mut app,
            &ctx,
            [AppCommand::Run(RunCommand::ShowIteration(None))],
        );
        assert_eq!(app.shown_snapshot().map(|s| s.iteration), Some(2));
        apply(&mut app, &ctx, [AppCommand::Run(RunCommand::Reset)]);
        app.sync();
        assert_eq!(app.iterations_done(), 0);
    }
}
