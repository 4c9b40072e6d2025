//! Side by side: a second colony (the rival) run in lockstep with the one on screen over
//! the same world and seed, and the ghost of the previous run's best path.
//!
//! The rival is either another algorithm with the current parameters (it follows the
//! sliders) or a pinned parameter set ("Pin current parameters" keeps the parameters and
//! the algorithm of that moment). It is a second [`RunState`]: the run handlers mirror
//! every playback command, reset, seed change, algorithm change and world edit onto it
//! (`handlers.rs`), so both timelines advance together; the timeline's shown iteration
//! `k` shows iteration `k` of both.
//!
//! The ghost is the best path of the run on screen at the moment a parameter, algorithm
//! or seed change made it the "previous" run. It belongs to one world generation: an edit
//! of the world (or opening another scenario) drops it, since the old path may cross
//! what was edited.

use std::sync::Arc;

use iaca::{ColonyParams, NodeId};

use super::IacaApp;
use super::run::RunState;
use super::state::AlgorithmChoice;
use super::worker::{IterSnapshot, RunSpec};
use iaca_render::palette;

/// What the rival runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RivalChoice {
    /// This algorithm with the current parameters (it follows the sliders).
    Algorithm(AlgorithmChoice),
    /// The pinned parameter set and its algorithm.
    Pinned,
}

impl RivalChoice {
    /// The choices in menu order: every colony variant of the engine's table, then the pinned set.
    pub const ALL: [Self; AlgorithmChoice::ALL.len() + 1] = {
        let mut out = [Self::Pinned; AlgorithmChoice::ALL.len() + 1];
        let mut i = 0;
        while i < AlgorithmChoice::ALL.len() {
            out[i] = Self::Algorithm(AlgorithmChoice::ALL[i]);
            i += 1;
        }
        out
    };

    /// Label in the combo box.
    pub fn label(self) -> &'static str {
        match self {
            Self::Algorithm(a) => a.label(),
            Self::Pinned => "Pinned parameters",
        }
    }
}

/// The short name of an algorithm (legends, the status line), from the engine's table.
pub fn short_label(a: AlgorithmChoice) -> &'static str {
    a.short_label()
}

/// A parameter set kept for comparison, with its algorithm.
#[derive(Debug, Clone, PartialEq)]
pub struct Pinned {
    /// The algorithm in force when it was pinned.
    pub algorithm: AlgorithmChoice,
    /// The parameters.
    pub params: ColonyParams,
}

impl Pinned {
    /// One short line: the algorithm and the parameters the sliders show.
    pub fn summary(&self) -> String {
        let p = &self.params;
        format!(
            "{} · {} · {} ants × {}",
            short_label(self.algorithm),
            crate::format::key_params(p),
            p.ants,
            p.iterations
        )
    }
}

/// The side-by-side comparison: whether it is on, what the rival runs, and its run.
pub struct Rival {
    /// What the rival runs.
    pub choice: RivalChoice,
    /// The pinned parameter set (kept when side by side is turned off).
    pub pinned: Option<Pinned>,
    /// The rival's run while side by side is on (`None`: off).
    pub(super) run: Option<RunState>,
}

impl Default for Rival {
    fn default() -> Self {
        Self {
            choice: RivalChoice::Algorithm(AlgorithmChoice::Aca),
            pinned: None,
            run: None,
        }
    }
}

impl Rival {
    /// Whether side by side is on.
    pub fn on(&self) -> bool {
        self.run.is_some()
    }

    /// The rival's run, when side by side is on.
    pub fn run(&self) -> Option<&RunState> {
        self.run.as_ref()
    }

    /// The rival's run to drive (the handlers' lockstep).
    pub(super) fn run_mut(&mut self) -> Option<&mut RunState> {
        self.run.as_mut()
    }

    /// Whether the rival follows the current parameters (a slider change reaches it).
    pub fn follows_parameters(&self) -> bool {
        matches!(self.choice, RivalChoice::Algorithm(_)) || self.pinned.is_none()
    }

    /// The algorithm the rival runs, given the main run's `current` one.
    pub fn algorithm(&self, current: AlgorithmChoice) -> AlgorithmChoice {
        match (self.choice, &self.pinned) {
            (RivalChoice::Algorithm(a), _) => a,
            (RivalChoice::Pinned, Some(p)) => p.algorithm,
            (RivalChoice::Pinned, None) => current,
        }
    }

    /// The rival's label: its algorithm, or "Pinned" for a pinned set.
    pub fn label(&self, current: AlgorithmChoice) -> String {
        match self.choice {
            RivalChoice::Algorithm(a) => short_label(a).to_owned(),
            RivalChoice::Pinned => format!("Pinned {}", short_label(self.algorithm(current))),
        }
    }

    /// The rival's run over the main run's `spec` (same world and seed, its own
    /// algorithm and, when pinned, its own parameters).
    pub fn spec(&self, main: &RunSpec, current: AlgorithmChoice) -> RunSpec {
        let mut spec = main.clone();
        spec.variant = self.algorithm(current);
        if let (RivalChoice::Pinned, Some(p)) = (self.choice, &self.pinned) {
            spec.params = p.params.clone();
        }
        spec
    }

    /// The rival's snapshot for the main run's shown iteration: the same iteration `k`
    /// when the rival has it, else its latest (it never shows a later one).
    pub fn shown_snapshot(&self, iteration: Option<u32>) -> Option<&Arc<IterSnapshot>> {
        let run = self.run.as_ref()?;
        let k = iteration.map_or(usize::MAX, |k| k as usize);
        run.history.get(k).or_else(|| {
            run.history
                .iter()
                .rev()
                .find(|s| iteration.is_none_or(|k| s.iteration <= k))
        })
    }

    /// Copy what the rival's worker published (a frame step).
    pub fn pull(&mut self) {
        if let Some(r) = &mut self.run {
            r.pull();
        }
    }
}

/// The previous run's best path, drawn faintly after a parameter, algorithm or seed change.
#[derive(Debug, Clone, PartialEq)]
pub struct Ghost {
    /// The path's nodes.
    pub nodes: Vec<NodeId>,
    /// Its length, km.
    pub length_km: f64,
    /// The world generation it was found on (another world drops it).
    pub generation: u64,
    /// Increases with every new ghost (the overlays' key).
    pub id: u64,
    /// The run id and iteration it was taken at.
    pub at: (u64, u32),
}

/// The ghost of `run`'s best path on world `generation` (`None`: no path yet), numbered
/// after `previous`.
pub fn ghost_of(run: &RunState, generation: u64, previous: Option<&Ghost>) -> Option<Ghost> {
    let last = run.history.last()?;
    let best = last.best.as_ref()?;
    Some(Ghost {
        at: (run.run_id, last.iteration),
        nodes: best.nodes.clone(),
        length_km: best.length_km,
        generation,
        id: previous.map_or(1, |g| g.id + 1),
    })
}

/// The rival's and the ghost's paths the overlays show, and what identifies them.
#[derive(Debug, Clone, Default)]
pub struct Extras {
    /// The rival's shown snapshot, with its run id.
    pub rival: Option<(u64, Arc<IterSnapshot>)>,
    /// The ghost's nodes, with its id (only for the current world).
    pub ghost: Option<(u64, Vec<NodeId>)>,
    /// Side by side, the colony's and the rival's colours ([`colors`]).
    pub colors: Option<[[u8; 3]; 2]>,
}

/// What identifies a pane's extras in its overlays' key.
pub type ExtrasKey = (Option<(u64, u32)>, Option<u64>, Option<[[u8; 3]; 2]>);

impl Extras {
    /// What identifies these extras in the overlays' key: the rival's run and iteration,
    /// the ghost's id, the colours.
    pub fn key(&self) -> ExtrasKey {
        (
            self.rival.as_ref().map(|(id, s)| (*id, s.iteration)),
            self.ghost.as_ref().map(|(id, _)| *id),
            self.colors,
        )
    }
}

/// [`colors`] as RGB, while side by side is on.
pub fn colors_rgb(app: &IacaApp) -> Option<[[u8; 3]; 2]> {
    app.rival
        .on()
        .then(|| colors(app).map(|c| [c.r(), c.g(), c.b()]))
}

/// The extras to draw: the rival's snapshot for the shown `iteration`, the ghost when it
/// belongs to world `generation`.
pub fn extras(
    rival: &Rival,
    iteration: Option<u32>,
    ghost: Option<&Ghost>,
    generation: u64,
) -> Extras {
    Extras {
        rival: rival
            .run
            .as_ref()
            .zip(rival.shown_snapshot(iteration))
            .map(|(r, s)| (r.run_id, s.clone())),
        ghost: ghost
            .filter(|g| g.generation == generation)
            .map(|g| (g.id, g.nodes.clone())),
        colors: None,
    }
}

/// The tour-length plot's best-so-far curves: the colony's, and the rival's when side by
/// side is on (name, colour, points `[iteration, km]`).
pub fn length_curves(app: &IacaApp) -> Vec<(String, egui::Color32, Vec<[f64; 2]>)> {
    let curve = |run: &RunState| -> Vec<[f64; 2]> {
        run.history
            .iter()
            .filter_map(|s| s.report.as_ref())
            .filter_map(|r| r.best_km.map(|b| [f64::from(r.iteration), b]))
            .collect()
    };
    let mut out = Vec::new();
    match app.rival.run() {
        Some(r) => {
            let main = short_label(app.state.algorithm);
            let [mc, rc] = colors(app);
            out.push((format!("{main} best so far"), mc, curve(&app.run)));
            out.push((
                format!("{} best so far", app.rival.label(app.state.algorithm)),
                rc,
                curve(r),
            ));
        }
        None => out.push(("best so far".to_owned(), palette::BEST, curve(&app.run))),
    }
    out
}

/// The rival's result beside the colony's `snap`: "ACA best 118.30 km (+6.9 %)" (the
/// difference to the colony's best), or "ACA: no path yet" (`None`: side by side is off).
pub fn rival_text(app: &IacaApp, snap: &IterSnapshot) -> Option<String> {
    app.rival.run()?;
    let other = app.rival.label(app.state.algorithm);
    let mine = snap.best.as_ref().map(|b| b.length_km);
    let theirs = app
        .rival
        .shown_snapshot(Some(snap.iteration))
        .and_then(|s| s.best.as_ref())
        .map(|b| b.length_km);
    Some(match (theirs, mine) {
        (Some(t), Some(m)) => format!(
            "{other} best {t_km} ({})",
            crate::format::signed_percent((t - m) / m * 100.0),
            t_km = crate::format::km(t)
        ),
        (Some(t), None) => format!("{other} best {t_km}", t_km = crate::format::km(t)),
        (None, _) => format!("{other}: no path yet"),
    })
}

/// The status line's results while side by side is on, e.g. "IACA best 110.71 km",
/// "ACA best 118.30 km (+6.9 %)", "optimum 110.71 km" (`None`: side by side is off).
pub fn status_parts(app: &IacaApp, snap: &IterSnapshot) -> Option<Vec<egui::RichText>> {
    use egui::RichText;
    app.rival.run()?;
    let main = short_label(app.state.algorithm);
    let mine = snap.best.as_ref().map(|b| b.length_km);
    let theirs = app
        .rival
        .shown_snapshot(Some(snap.iteration))
        .and_then(|s| s.best.as_ref());
    let mut parts = vec![match mine {
        Some(b) => RichText::new(format!("{main} best {b_km}", b_km = crate::format::km(b)))
            .strong()
            .color(colors(app)[0]),
        None => RichText::new(format!("{main}: no path yet")).color(colors(app)[0]),
    }];
    let rival = RichText::new(rival_text(app, snap)?).color(colors(app)[1]);
    parts.push(if theirs.is_some() {
        rival.strong()
    } else {
        rival
    });
    if app.doc.optimum_computing() {
        parts.push(RichText::new("optimum: computing…"));
    } else if let Some(o) = app.doc.optimum_km() {
        parts.push(RichText::new(format!(
            "optimum {o_km}",
            o_km = crate::format::km(o)
        )));
    }
    Some(parts)
}

/// The two panes' titles side by side, each naming what differs between them: the
/// algorithms when they differ, then every colony parameter whose value differs
/// (`["IACA · β 1.5", "IACA · β 4"]`, `["IACA", "iaca-plus"]`); the same run on both
/// sides says so (`["IACA", "IACA (same parameters)"]`).
pub fn pane_titles(app: &IacaApp) -> [String; 2] {
    let main_alg = app.state.algorithm;
    let rival_alg = app.rival.algorithm(main_alg);
    let main = &app.doc.scenario.colony;
    let rival = match (app.rival.choice, &app.rival.pinned) {
        (RivalChoice::Pinned, Some(p)) => &p.params,
        _ => main,
    };
    titles_of(main_alg, main, rival_alg, rival)
}

/// A colony parameter a pane title may name: its symbol and how to read it.
type Field = (&'static str, fn(&ColonyParams) -> f64);

/// [`pane_titles`] of two runs.
pub fn titles_of(
    a_alg: AlgorithmChoice,
    a: &ColonyParams,
    b_alg: AlgorithmChoice,
    b: &ColonyParams,
) -> [String; 2] {
    use crate::format::number;
    let fields: [Field; 14] = [
        ("α", |p| p.alpha),
        ("β", |p| p.beta),
        ("ρ", |p| p.rho),
        ("ξ", |p| p.xi),
        ("q0", |p| p.q0),
        ("Q", |p| p.q),
        ("w", |p| p.w),
        ("τ0", |p| p.tau0),
        ("τ goal", |p| p.tau_goal),
        ("τ min", |p| p.tau_min),
        ("τ max", |p| p.tau_max),
        ("ants", |p| f64::from(p.ants)),
        ("iterations", |p| f64::from(p.iterations)),
        ("backtracks", |p| f64::from(p.plus_backtrack)),
    ];
    let mut out = [short_label(a_alg).to_owned(), short_label(b_alg).to_owned()];
    let mut differs = a_alg != b_alg;
    for (name, get) in fields {
        let (x, y) = (get(a), get(b));
        if x != y {
            differs = true;
            out[0].push_str(&format!(" · {name} {}", number(x)));
            out[1].push_str(&format!(" · {name} {}", number(y)));
        }
    }
    if !differs {
        out[1].push_str(" (same parameters)");
    }
    out
}

/// The colour of a second run of the same algorithm side by side (the table gives each
/// algorithm one colour): Okabe–Ito's yellow, apart from every algorithm's.
pub const SAME_ALGORITHM: egui::Color32 = egui::Color32::from_rgb(240, 228, 66);

/// The two colonies' colours: one colour per algorithm, the engine table's (as in the
/// Experiments workspace and the study's figures) while side by side is on, the
/// second run of the same algorithm in [`SAME_ALGORITHM`]; with one colony, the best
/// path's cyan ([`palette::BEST`]) and the rival's orange.
pub fn colors(app: &IacaApp) -> [egui::Color32; 2] {
    if !app.rival.on() {
        return [palette::BEST, palette::RIVAL];
    }
    let rgb = |a: AlgorithmChoice| {
        let [r, g, b] = iaca::Algorithm::Colony(a).color_srgb();
        egui::Color32::from_rgb(r, g, b)
    };
    let (main, rival) = (
        app.state.algorithm,
        app.rival.algorithm(app.state.algorithm),
    );
    [
        rgb(main),
        if main == rival {
            SAME_ALGORITHM
        } else {
            rgb(rival)
        },
    ]
}

/// The legend's name of the previous run's best path.
pub const GHOST_LABEL: &str = "Ghost: previous best";

/// The ghost drawn now: there is one for the current world and its layer is on.
pub fn shown_ghost(app: &IacaApp) -> Option<&Ghost> {
    app.ghost
        .as_ref()
        .filter(|g| app.state.layers.ghost && g.generation == app.doc.generation)
}

/// The legend's name of the rival's best path ("ACA best"), when side by side is on.
pub fn rival_label(app: &IacaApp) -> Option<String> {
    app.rival
        .on()
        .then(|| format!("{} best", app.rival.label(app.state.algorithm)))
}

/// The legend's name of the colony's best path while side by side is on ("IACA best").
pub fn main_best_label(app: &IacaApp) -> String {
    format!("{} best", short_label(app.state.algorithm))
}

#[cfg(test)]
mod tests {
    use super::*;
    use iaca::{Scenario, World};

    fn main_spec() -> RunSpec {
        RunSpec {
            world: Arc::new(World::new(&Scenario::paper()).expect("the paper's world")),
            variant: iaca::Variant::Iaca,
            params: Scenario::paper().colony,
            seed: 7,
            pheromone: None,
        }
    }

    #[test]
    fn an_algorithm_rival_keeps_the_world_seed_and_parameters() {
        let r = Rival::default();
        let main = main_spec();
        let s = r.spec(&main, AlgorithmChoice::Iaca);
        assert_eq!(s.variant, iaca::Variant::Aca);
        assert_eq!((s.seed, &s.params), (7, &main.params));
        assert!(Arc::ptr_eq(&s.world, &main.world));
        assert!(r.follows_parameters());
        assert_eq!(r.label(AlgorithmChoice::Iaca), "ACA");
    }

    #[test]
    fn pane_titles_name_what_differs() {
        let p = Scenario::paper().colony;
        let mut q = p.clone();
        q.beta = 4.0;
        assert_eq!(
            titles_of(AlgorithmChoice::Iaca, &p, AlgorithmChoice::Iaca, &q),
            [
                format!("IACA · β {}", crate::format::number(p.beta)),
                "IACA · β 4".to_owned()
            ]
        );
        let [a, b] = titles_of(AlgorithmChoice::Iaca, &p, AlgorithmChoice::Aca, &p);
        assert_eq!((a.as_str(), b.as_str()), ("IACA", "ACA"));
        let [_, b] = titles_of(AlgorithmChoice::Iaca, &p, AlgorithmChoice::Iaca, &p);
        assert_eq!(b, "IACA (same parameters)");
        q.ants = 40;
        let [a, b] = titles_of(AlgorithmChoice::Aca, &p, AlgorithmChoice::Iaca, &q);
        assert!(a.starts_with("ACA · β") && a.ends_with(&format!("ants {}", p.ants)));
        assert!(b.starts_with("IACA · β 4") && b.ends_with("ants 40"), "{b}");
    }

    #[test]
    fn a_pinned_rival_runs_its_own_parameters_and_algorithm() {
        let mut params = Scenario::paper().colony;
        params.alpha = 1.0;
        let r = Rival {
            choice: RivalChoice::Pinned,
            pinned: Some(Pinned {
                algorithm: AlgorithmChoice::FormerIaca,
                params: params.clone(),
            }),
            run: None,
        };
        let s = r.spec(&main_spec(), AlgorithmChoice::Iaca);
        assert_eq!((s.variant, s.params), (iaca::Variant::FormerIaca, params));
        assert!(!r.follows_parameters());
        assert_eq!(r.label(AlgorithmChoice::Iaca), "Pinned Former IACA");
        assert!(
            r.pinned
                .as_ref()
                .is_some_and(|p| p.summary().contains("α 1 "))
        );
    }
}
