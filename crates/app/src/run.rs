//! One colony run as the UI sees it: the worker thread's handle, the local copy of its
//! timeline, the run id, playback (playing, finished, the shown iteration) and the ant
//! animation clock.
//!
//! A [`RunState`] owns its own worker and history and knows nothing of the app, so a
//! second run (a side-by-side comparison) is a second `RunState` over its own [`RunSpec`].

use std::sync::Arc;
use std::time::Instant;

use iaca::{ColonyParams, ParamChange};

use super::message::{Message, MessageKind, Topic};
use super::worker::{EngineCommand, EngineHandle, IterSnapshot, RunSpec};

/// A run of the colony on its own worker thread, and what the UI copied of it.
pub struct RunState {
    /// The worker ("colony" thread); dropping the run stops it. Private: whatever sends
    /// to it takes `&mut self`, so a `&RunState` (a panel's view) cannot drive the run.
    engine: EngineHandle,
    /// Local copy of the worker's timeline (one snapshot per iteration, from 0).
    pub(super) history: Vec<Arc<IterSnapshot>>,
    /// The worker's run id the history belongs to (a reset starts a new one).
    pub(super) run_id: u64,
    /// The worker steps on its own.
    pub(super) playing: bool,
    /// The run has done all its iterations.
    pub(super) finished: bool,
    /// A finished run was restarted and played: until the worker publishes the new run
    /// (a new run id), the old run's state is not copied back (it would say "finished"
    /// beside "a new run started").
    restart_pending: Option<u64>,
    /// The nodes of the world of the run last asked for (a reset onto another grid
    /// drops the history at once).
    nodes: usize,
    /// Parameters in force in the worker.
    pub(super) engine_params: ColonyParams,
    /// The outcome of the last parameter change.
    pub(super) last_change: ParamChange,
    /// Selected timeline entry (`None`: the latest).
    pub(super) shown: Option<usize>,
    /// The iteration the ants are animated over and when its animation began.
    anim: (u32, Instant),
}

impl RunState {
    /// The snapshots pulled so far, iteration 0 first (the timeline).
    pub fn history(&self) -> &[Arc<IterSnapshot>] {
        &self.history
    }

    /// Which run this is (a new one on every reset).
    pub fn run_id(&self) -> u64 {
        self.run_id
    }

    /// Whether the run is stepping at the set speed.
    pub fn playing(&self) -> bool {
        self.playing
    }

    /// Start a worker on `spec` at `speed_ips` iterations per second (`f32::INFINITY`:
    /// as fast as possible); `repaint` is called when it has news.
    pub fn spawn(
        spec: RunSpec,
        speed_ips: f32,
        repaint: Box<dyn Fn() + Send>,
    ) -> std::io::Result<Self> {
        let engine_params = spec.params.clone();
        let nodes = spec.world.node_count();
        let engine = EngineHandle::spawn(spec, repaint)?;
        engine.send(EngineCommand::SetSpeed(speed_ips));
        let mut run = Self {
            engine,
            history: Vec::new(),
            run_id: u64::MAX,
            playing: false,
            finished: false,
            restart_pending: None,
            engine_params,
            last_change: ParamChange::Unchanged,
            shown: None,
            anim: (0, Instant::now()),
            nodes,
        };
        run.pull();
        Ok(run)
    }

    /// Copy what the worker published since the last call.
    pub fn pull(&mut self) {
        let sh = self.engine.shared();
        if self.restart_pending == Some(sh.run_id) {
            // The worker has not reset yet: the run is what was asked of it.
            return;
        }
        self.restart_pending = None;
        if sh.run_id != self.run_id {
            self.run_id = sh.run_id;
            self.history.clear();
            self.shown = None;
        }
        if sh.history.len() > self.history.len() {
            let new = sh.history[self.history.len()..].to_vec();
            self.history.extend(new);
        }
        self.playing = sh.playing;
        self.finished = sh.finished;
        self.engine_params = sh.params.clone();
        self.last_change = sh.last_change;
    }

    /// The worker's handle, to look at what it publishes (tests).
    pub fn engine(&self) -> &EngineHandle {
        &self.engine
    }

    /// Wait until the worker has handled every command, then copy its state (tests).
    pub fn sync(&mut self) {
        self.engine.sync();
        self.pull();
    }

    /// Play from the latest iteration; a finished run is restarted on `spec` first, and
    /// the message says so.
    pub fn play(&mut self, spec: impl FnOnce() -> RunSpec) -> Option<Message> {
        let restarted = self.finished.then(|| {
            self.reset(spec());
            Message::new(MessageKind::Info, "The run had finished: a new run started")
        });
        self.shown = None;
        self.engine.send(EngineCommand::Play);
        if restarted.is_some() {
            // Until the worker has reset, the run is what was just asked of it: a
            // frame in between must not say "finished" beside "a new run started".
            self.restart_pending = Some(self.run_id);
            self.finished = false;
            self.playing = true;
        }
        restarted
    }

    /// Stop stepping.
    pub fn pause(&mut self) {
        self.engine.send(EngineCommand::Pause);
    }

    /// One iteration, showing the latest.
    pub fn step(&mut self) {
        self.shown = None;
        self.engine.send(EngineCommand::Step(1));
    }

    /// `n` iterations now, showing the latest (a side-by-side rival catching up).
    pub fn step_by(&mut self, n: u32) {
        self.shown = None;
        if n > 0 {
            self.engine.send(EngineCommand::Step(n));
        }
    }

    /// Every remaining iteration, showing the latest.
    pub fn run_to_end(&mut self) {
        self.shown = None;
        self.engine.send(EngineCommand::RunToEnd);
    }

    /// A new run on `spec`, showing the latest.
    pub fn reset(&mut self, spec: RunSpec) {
        let nodes = spec.world.node_count();
        self.engine.send(EngineCommand::Reset(Box::new(spec)));
        self.shown = None;
        if nodes != self.nodes {
            // Another grid: the old run's snapshots name nodes the new world does not
            // have, so none is shown until the worker has published the new run.
            self.history.clear();
            self.restart_pending = Some(self.run_id);
            self.nodes = nodes;
        }
    }

    /// A new run on `spec` that goes on playing when this one was.
    pub fn replace(&mut self, spec: RunSpec) {
        let was_playing = self.playing;
        self.reset(spec);
        if was_playing {
            self.engine.send(EngineCommand::Play);
        }
    }

    /// Iterations per second while playing (`f32::INFINITY`: as fast as possible).
    pub fn set_speed(&mut self, ips: f32) {
        self.engine.send(EngineCommand::SetSpeed(ips));
    }

    /// New parameters from the next iteration on.
    pub fn set_params(&mut self, params: Box<ColonyParams>) {
        self.engine.send(EngineCommand::SetParams(params));
    }

    /// Show iteration `k` of the timeline (`None` or the latest: follow the latest).
    /// Scrubbing pauses the run; the message says so while it was playing, or while the
    /// last message was that pause (`scrub_pause`), so that it follows the scrubbing.
    pub fn show_iteration(&mut self, k: Option<usize>, scrub_pause: bool) -> Option<Message> {
        self.shown = k.filter(|&k| k + 1 < self.history.len());
        let k = self.shown?;
        let message = (self.playing || scrub_pause).then(|| {
            let it = self.history.get(k).map_or(k as u32, |s| s.iteration);
            Message {
                topic: Topic::ScrubPause,
                ..Message::new(MessageKind::Info, format!("Paused at iteration {it}"))
            }
        });
        self.engine.send(EngineCommand::Pause);
        message
    }

    /// The snapshot on screen.
    pub fn shown_snapshot(&self) -> Option<&Arc<IterSnapshot>> {
        match self.shown {
            Some(k) => self.history.get(k),
            None => self.history.last(),
        }
    }

    /// Iterations completed in the run.
    pub fn iterations_done(&self) -> u32 {
        self.history.last().map_or(0, |s| s.iteration)
    }

    /// Parameters the colony is running with.
    pub fn engine_params(&self) -> &ColonyParams {
        &self.engine_params
    }

    /// The latest pheromone, to carry into a run on an edited world of the same grid.
    pub fn latest_pheromone(&self) -> Option<Vec<f64>> {
        self.history
            .last()
            .map(|s| s.pheromone.values().iter().map(|&v| f64::from(v)).collect())
    }

    /// Restart the ant animation when the shown iteration changed.
    pub fn advance_animation(&mut self) {
        if let Some(it) = self.shown_snapshot().map(|s| s.iteration)
            && self.anim.0 != it
        {
            self.anim = (it, Instant::now());
        }
    }

    /// Fraction of the shown iteration's animation that has played (0..=1), at
    /// `speed_ips` iterations per second.
    pub fn animation_fraction(&self, speed_ips: f32) -> f32 {
        let period_s = 1.0 / speed_ips.clamp(0.25, 30.0);
        (self.anim.1.elapsed().as_secs_f32() / period_s).min(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use iaca::{Scenario, Variant, World};

    fn run() -> RunState {
        let world = Arc::new(World::new(&Scenario::paper()).expect("the paper's world"));
        let spec = RunSpec {
            world,
            variant: Variant::Iaca,
            params: Scenario::paper().colony,
            seed: 1,
            pheromone: None,
        };
        RunState::spawn(spec, 10.0, Box::new(|| {})).expect("a worker")
    }

    #[test]
    fn a_new_run_shows_iteration_zero() {
        let r = run();
        assert_eq!(r.iterations_done(), 0);
        assert_eq!(r.history.len(), 1);
        assert!(!r.playing && !r.finished);
    }

    #[test]
    fn stepping_appends_to_the_timeline_and_shows_the_latest() {
        let mut r = run();
        r.step();
        r.step();
        r.sync();
        assert_eq!(r.iterations_done(), 2);
        assert_eq!(r.shown_snapshot().map(|s| s.iteration), Some(2));
    }

    #[test]
    fn show_iteration_scrubs_back_and_follows_the_latest_again() {
        let mut r = run();
        for _ in 0..3 {
            r.step();
        }
        r.sync();
        assert_eq!(
            r.show_iteration(Some(1), false),
            None,
            "not playing: no message"
        );
        assert_eq!(r.shown_snapshot().map(|s| s.iteration), Some(1));
        let m = r
            .show_iteration(Some(2), true)
            .expect("the pause is kept up to date");
        assert_eq!(
            (m.topic, m.text.as_str()),
            (Topic::ScrubPause, "Paused at iteration 2")
        );
        // The latest entry (or past it) is "follow the latest".
        assert_eq!(r.show_iteration(Some(3), false), None);
        assert_eq!(r.shown, None);
        r.show_iteration(Some(1), false);
        r.show_iteration(None, false);
        assert_eq!(r.shown_snapshot().map(|s| s.iteration), Some(3));
    }

    #[test]
    fn reset_starts_a_new_run_with_its_own_id() {
        let mut r = run();
        r.step();
        r.sync();
        let id = r.run_id;
        let spec = RunSpec {
            world: r.engine.shared().world.clone(),
            variant: Variant::Aca,
            params: r.engine_params.clone(),
            seed: 2,
            pheromone: None,
        };
        r.reset(spec);
        r.sync();
        assert_ne!(r.run_id, id);
        assert_eq!(r.iterations_done(), 0);
        assert_eq!(r.engine.shared().variant, Variant::Aca);
    }

    #[test]
    fn two_runs_are_independent() {
        let (mut a, mut b) = (run(), run());
        a.step();
        a.sync();
        b.sync();
        assert_eq!((a.iterations_done(), b.iterations_done()), (1, 0));
    }
}
