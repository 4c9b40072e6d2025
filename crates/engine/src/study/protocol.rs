//! Table 1 as the paper ran it: 100 Monte-Carlo runs per algorithm, repeated over many
//! independent seed blocks, so that the paper's single 100-run table can be placed
//! within the spread of such tables; the paper's timing claim measured on the same
//! runs; and its Figures 1–2, five paths of each colony.
//!
//! Block b (0-based) of `runs` runs uses seeds `seed + b·runs ..= seed + (b+1)·runs −
//! 1`. Per block and statistic it records the paper's three gains of the IACA over the
//! former IACA (mean, max and min lengths, each `(former − iaca) / former`), the
//! paired gain seed by seed with its 95 % interval, how many conventional-ACA runs
//! found a path, and the two colonies' mean times per run.

use std::sync::Arc;

use rayon::prelude::*;

use crate::colony::{Colony, Variant};
use crate::error::PlanError;
use crate::plan::{Algorithm, plan};
use crate::scenario::Scenario;
use crate::stats::{PairedGain, RunSummary, Statistic, paired_gain, summarize_runs};
use crate::world::{NodeId, World};

/// The paper's three gains of Table 1, percent: mean, max, min.
pub const PAPER_GAINS_PCT: [f64; 3] = [5.39, 4.99, 6.70];
/// The paper's mean times per run, s: the IACA, the former IACA.
pub const PAPER_TIMES_S: [f64; 2] = [13.49, 13.74];

/// One block's Table 1 under one statistic.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// The block's first seed.
    pub first_seed: u64,
    /// The paper's gains over this block, percent (`None` where a colony found no
    /// path): mean, max, min.
    pub gains_pct: [Option<f64>; 3],
    /// The gain seed by seed, with its interval.
    pub paired: PairedGain,
    /// Runs of the conventional ACA that found a path.
    pub aca_found: u32,
    /// Runs of the former IACA and of the IACA that found a path.
    pub found: [u32; 2],
    /// Mean time per run, ms: the former IACA, the IACA.
    pub mean_ms: [f64; 2],
}

/// Every block at one turn limit and statistic.
#[derive(Debug, Clone, PartialEq)]
pub struct Replicates {
    /// The turn limit, degrees.
    pub turn_deg: f64,
    /// Which length of a run counts.
    pub statistic: Statistic,
    /// Runs per block.
    pub runs: u32,
    /// The blocks, in seed order.
    pub blocks: Vec<Block>,
}

/// How a value spreads over the blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Blocks with a value.
    pub n: usize,
    /// Smallest.
    pub min: f64,
    /// 5th percentile (linear between order statistics).
    pub p5: f64,
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
    /// The share of blocks whose value is at least the paper's, 0..=1.
    pub at_least_paper: f64,
}

impl Spread {
    /// The spread of `values` and where `paper` falls (`None`: no value).
    pub fn of(values: &[f64], paper: f64) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let pos = p * (v.len() - 1) as f64;
            let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
            v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
        };
        Some(Self {
            n: v.len(),
            min: v[0],
            p5: q(0.05),
            median: q(0.5),
            p95: q(0.95),
            max: v[v.len() - 1],
            at_least_paper: v.iter().filter(|&&x| x >= paper).count() as f64 / v.len() as f64,
        })
    }
}

impl Replicates {
    /// The spread of gain `k` (0 mean, 1 max, 2 min) over the blocks, against the
    /// paper's.
    pub fn gain_spread(&self, k: usize) -> Option<Spread> {
        let v: Vec<f64> = self.blocks.iter().filter_map(|b| b.gains_pct[k]).collect();
        Spread::of(&v, PAPER_GAINS_PCT[k])
    }

    /// Blocks in which no conventional-ACA run found a path (the paper's ACA result).
    pub fn aca_never_found(&self) -> usize {
        self.blocks.iter().filter(|b| b.aca_found == 0).count()
    }

    /// Blocks whose paired 95 % interval lies wholly above zero (the IACA shorter).
    pub fn paired_positive(&self) -> usize {
        self.blocks
            .iter()
            .filter(|b| {
                b.paired
                    .gain_pct
                    .zip(b.paired.gain_ci95_pct)
                    .is_some_and(|(g, h)| g - h > 0.0)
            })
            .count()
    }

    /// The IACA's time over the former's, per block (the paper: 13.49 / 13.74).
    pub fn time_ratios(&self) -> Vec<f64> {
        self.blocks
            .iter()
            .filter(|b| b.mean_ms[0] > 0.0)
            .map(|b| b.mean_ms[1] / b.mean_ms[0])
            .collect()
    }
}

/// The runs of one colony variant on `world`, seeds `seed..seed + n`, in seed order.
fn runs_of(
    world: &Arc<World>,
    variant: Variant,
    params: &crate::ColonyParams,
    n: u32,
    seed: u64,
) -> Result<Vec<RunSummary>, PlanError> {
    let heuristic = world
        .goal_reachable()
        .then(|| Arc::new(Colony::build_heuristic(world, variant, params)));
    (0..n)
        .into_par_iter()
        .map(|k| {
            plan(
                world,
                Algorithm::Colony(variant),
                params,
                seed.wrapping_add(u64::from(k)),
                heuristic.as_ref(),
            )
            .map(|o| RunSummary::of(&o))
        })
        .collect()
}

/// Run `blocks` blocks of `runs` runs of the former IACA, the IACA and the conventional
/// ACA on `base` at turn limit `turn_deg`, from `seed`: the replicates under `best` and
/// under `last` (the same runs).
pub fn replicates(
    base: &Scenario,
    turn_deg: f64,
    blocks: u32,
    runs: u32,
    seed: u64,
) -> Result<[Replicates; 2], PlanError> {
    let mut s = base.clone();
    s.aircraft.max_turn_deg = turn_deg;
    let world = Arc::new(World::new(&s)?);
    let total = blocks * runs;
    let former = runs_of(&world, Variant::FormerIaca, &s.colony, total, seed)?;
    let iaca = runs_of(&world, Variant::Iaca, &s.colony, total, seed)?;
    let aca = runs_of(&world, Variant::Aca, &s.colony, total, seed)?;
    let of = |statistic: Statistic| Replicates {
        turn_deg,
        statistic,
        runs,
        blocks: (0..blocks as usize)
            .map(|b| {
                let r = b * runs as usize..(b + 1) * runs as usize;
                block(
                    seed.wrapping_add((b * runs as usize) as u64),
                    &former[r.clone()],
                    &iaca[r.clone()],
                    &aca[r],
                    statistic,
                )
            })
            .collect(),
    };
    Ok([of(Statistic::Best), of(Statistic::Last)])
}

/// One block's numbers.
fn block(
    first_seed: u64,
    former: &[RunSummary],
    iaca: &[RunSummary],
    aca: &[RunSummary],
    statistic: Statistic,
) -> Block {
    let f = summarize_runs(Algorithm::Colony(Variant::FormerIaca), former, statistic);
    let i = summarize_runs(Algorithm::Colony(Variant::Iaca), iaca, statistic);
    let a = summarize_runs(Algorithm::Colony(Variant::Aca), aca, statistic);
    let gain = |x: Option<f64>, y: Option<f64>| Some(100.0 * (x? - y?) / x?);
    Block {
        first_seed,
        gains_pct: [
            gain(f.mean_km, i.mean_km),
            gain(f.max_km, i.max_km),
            gain(f.min_km, i.min_km),
        ],
        paired: paired_gain(
            Algorithm::Colony(Variant::FormerIaca),
            former,
            Algorithm::Colony(Variant::Iaca),
            iaca,
            statistic,
        ),
        aca_found: a.found,
        found: [f.found, i.found],
        mean_ms: [f.mean_ms, i.mean_ms],
    }
}

/// The paper's Figures 1–2: the best paths of the first `count` runs (seeds `seed..`)
/// of the former IACA and of the IACA on `base` at turn limit `turn_deg`, as node
/// positions, km (a run without a path gives none).
pub fn five_paths(
    base: &Scenario,
    turn_deg: f64,
    count: u32,
    seed: u64,
) -> Result<[Vec<Vec<[f64; 2]>>; 2], PlanError> {
    let mut s = base.clone();
    s.aircraft.max_turn_deg = turn_deg;
    let world = Arc::new(World::new(&s)?);
    let paths = |v: Variant| -> Result<Vec<Vec<[f64; 2]>>, PlanError> {
        (0..count)
            .map(|k| {
                let o = plan(
                    &world,
                    Algorithm::Colony(v),
                    &s.colony,
                    seed.wrapping_add(u64::from(k)),
                    None,
                )?;
                Ok(o.nodes
                    .iter()
                    .map(|&n: &NodeId| {
                        let p = world.node_pos_km(n);
                        [p[0], p[1]]
                    })
                    .collect())
            })
            .filter(|p: &Result<Vec<[f64; 2]>, PlanError>| {
                p.as_ref().map_or(true, |p| !p.is_empty())
            })
            .collect()
    };
    Ok([paths(Variant::FormerIaca)?, paths(Variant::Iaca)?])
}

/// Everything the report's protocol section shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Protocol {
    /// Per turn limit, the replicates under `best` and `last`.
    pub replicates: Vec<[Replicates; 2]>,
    /// The turn limit of Figures 1–2, degrees.
    pub figure_turn_deg: f64,
    /// Figures 1–2: the former IACA's and the IACA's paths, km.
    pub paths: [Vec<Vec<[f64; 2]>>; 2],
}

/// Runs per block: the paper's Monte-Carlo count.
pub const PAPER_RUNS: u32 = 100;

impl Protocol {
    /// `blocks` blocks of [`PAPER_RUNS`] runs from seed 1 at every turn limit of
    /// `turns`, and Figures 1–2 (seeds 1..=5) at the first.
    pub fn run(base: &Scenario, turns: &[f64], blocks: u32) -> Result<Self, PlanError> {
        let replicates = turns
            .iter()
            .map(|&t| replicates(base, t, blocks, PAPER_RUNS, 1))
            .collect::<Result<_, _>>()?;
        let figure_turn_deg = turns.first().copied().unwrap_or(base.aircraft.max_turn_deg);
        Ok(Self {
            replicates,
            figure_turn_deg,
            paths: five_paths(base, figure_turn_deg, 5, 1)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocks are the same runs as one long Monte-Carlo: block b's gains are those
    /// of seeds `seed + b·runs ..`, and the paired entry matches [`paired_gain`] on them.
    #[test]
    fn blocks_are_consecutive_seed_ranges() {
        let base = Scenario::paper();
        let [best, last] = replicates(&base, 45.0, 2, 6, 11).expect("replicates");
        assert_eq!(best.blocks.len(), 2);
        assert_eq!(best.blocks[1].first_seed, 17);
        assert_eq!(last.statistic, Statistic::Last);
        let world = Arc::new(World::new(&base).expect("world"));
        let f = runs_of(&world, Variant::FormerIaca, &base.colony, 6, 17).expect("runs");
        let i = runs_of(&world, Variant::Iaca, &base.colony, 6, 17).expect("runs");
        let want = block(17, &f, &i, &f, Statistic::Best);
        assert_eq!(best.blocks[1].gains_pct, want.gains_pct);
        assert_eq!(best.blocks[1].paired, want.paired);
    }

    #[test]
    fn the_spread_places_the_paper_within_the_blocks() {
        let s = Spread::of(&[1.0, 2.0, 3.0, 4.0, 5.0], 4.0).expect("a spread");
        assert_eq!((s.min, s.median, s.max), (1.0, 3.0, 5.0));
        assert!((s.p5 - 1.2).abs() < 1e-12 && (s.p95 - 4.8).abs() < 1e-12);
        assert!((s.at_least_paper - 0.4).abs() < 1e-12);
        assert!(Spread::of(&[], 1.0).is_none());
    }

    #[test]
    fn five_paths_of_each_colony_run_from_start_to_goal() {
        let base = Scenario::paper();
        let [former, iaca] = five_paths(&base, 45.0, 5, 1).expect("paths");
        let world = World::new(&base).expect("world");
        let (s, g) = (
            world.node_pos_km(world.start()),
            world.node_pos_km(world.goal()),
        );
        for p in former.iter().chain(&iaca) {
            assert_eq!(p.first(), Some(&[s[0], s[1]]));
            assert_eq!(p.last(), Some(&[g[0], g[1]]));
        }
        assert!(!iaca.is_empty() && iaca.len() <= 5);
    }
}
