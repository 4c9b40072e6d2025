//! Everything the study's report computes beyond what its sweep files hold: the
//! exact optimum of every scenario and turn limit, the pheromone traces, and the
//! grid's bound for the random layouts. [`Analysis::run`] does all of it; the
//! report only formats it.

use std::collections::BTreeMap;
use std::path::Path;

use super::data::{StudyData, TURN_KEY};
use super::error::StudyError;
use super::trace;
use crate::colony::Variant;
use crate::optimal;
use crate::scenario::Scenario;
use crate::world::World;

/// The study's computed results, beside its [`StudyData`].
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The statistics of Table 1, `best` first.
    pub stats: Vec<String>,
    /// The turn limits of Table 1 (of its first statistic), degrees.
    pub turns: Vec<f64>,
    /// The base scenario's exact optimum at each turn limit, km (None: no path,
    /// or unknown).
    pub optima: Vec<Option<f64>>,
    /// The pheromone trace of the former IACA and the IACA at each turn limit.
    pub traces: Vec<trace::Summary>,
    /// The optimum at each turn limit of every random layout whose scenario file
    /// is in the layouts folder.
    pub layout_optima: BTreeMap<String, Vec<Option<f64>>>,
    /// The base scenario's shortest path with no threat at all, km ([`octile_bound_km`]);
    /// computed only when there are random layouts.
    pub bound_km: Option<f64>,
    /// Table 1 as the paper ran it ([`super::protocol`]); `None` until
    /// [`Analysis::with_protocol`] computes it.
    pub protocol: Option<super::protocol::Protocol>,
}

impl Analysis {
    /// Compute everything for `data` (read from `data_dir`, whose `layouts/` holds
    /// the random layouts' scenarios) on `base`, with `trace_runs` traced runs per
    /// colony and turn limit. Refuses data without a Table 1 sweep.
    pub fn run(
        data: &StudyData,
        data_dir: &Path,
        base: &Scenario,
        trace_runs: u32,
    ) -> Result<Self, StudyError> {
        if data.table1.is_empty() {
            return Err(StudyError::NoTable1 {
                dir: data_dir.to_owned(),
                base: base.name.clone(),
                key: TURN_KEY,
            });
        }
        let stats = data.statistics();
        let turns = data.table1[&stats[0]].values(TURN_KEY);
        let optima = turns.iter().map(|&t| optimum(base, t)).collect();
        let traces = turns
            .iter()
            .flat_map(|&t| [(t, Variant::FormerIaca), (t, Variant::Iaca)])
            .map(|(t, v)| trace::Summary::run(base, t, v, trace_runs))
            .collect::<Result<_, _>>()?;
        let layout_optima = layout_optima(&data_dir.join("layouts"), data, &turns)?;
        let bound_km = if data.layouts.is_empty() {
            None
        } else {
            Some(octile_bound_km(base)?)
        };
        Ok(Self {
            stats,
            turns,
            optima,
            traces,
            layout_optima,
            bound_km,
            protocol: None,
        })
    }

    /// Add Table 1 as the paper ran it: `blocks` blocks of 100 runs at every turn limit
    /// (none for 0).
    pub fn with_protocol(mut self, base: &Scenario, blocks: u32) -> Result<Self, StudyError> {
        if blocks > 0 {
            self.protocol = Some(super::protocol::Protocol::run(base, &self.turns, blocks)?);
        }
        Ok(self)
    }
}

/// The exact optimum of `s` at turn limit `turn`, km (None: no path, or unknown).
pub fn optimum(s: &Scenario, turn: f64) -> Option<f64> {
    let mut s = s.clone();
    s.aircraft.max_turn_deg = turn;
    let world = World::new(&s).ok()?;
    optimal::shortest_path(&world).length_km()
}

/// The shortest path on the grid with no threat at all: octile distance × pitch.
///
/// ```
/// // The paper's 50 × 50 grid of 2 km: (0, 20) to (80, 80) km is 30 diagonal and
/// // 10 straight steps.
/// let b = iaca::study::analysis::octile_bound_km(&iaca::Scenario::paper()).unwrap();
/// assert!((b - (30.0 * 8.0_f64.sqrt() + 20.0)).abs() < 1e-9);
/// ```
pub fn octile_bound_km(s: &Scenario) -> Result<f64, StudyError> {
    let world = World::new(s)?;
    let (a, b) = (world.node_ij(world.start()), world.node_ij(world.goal()));
    let dx = f64::from(a.0.abs_diff(b.0));
    let dy = f64::from(a.1.abs_diff(b.1));
    let [px, py] = world.pitch_km();
    let diag = dx.min(dy);
    let (straight, pitch) = if dx > dy {
        (dx - dy, px)
    } else {
        (dy - dx, py)
    };
    Ok(diag * px.hypot(py) + straight * pitch)
}

/// The optimum of every layout of `data` that has its scenario in `dir`.
fn layout_optima(
    dir: &Path,
    data: &StudyData,
    turns: &[f64],
) -> Result<BTreeMap<String, Vec<Option<f64>>>, StudyError> {
    let mut out = BTreeMap::new();
    for (name, _) in data.layouts.keys() {
        if out.contains_key(name) {
            continue;
        }
        let path = dir.join(format!("{name}.toml"));
        if path.is_file() {
            let s = Scenario::load(&path)?;
            out.insert(
                name.clone(),
                turns.iter().map(|&t| optimum(&s, t)).collect(),
            );
        }
    }
    Ok(out)
}
