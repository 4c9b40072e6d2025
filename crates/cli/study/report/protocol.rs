//! The study's section on the paper's own protocol: Table 1 as 100-run tables over
//! many independent seed blocks, where the paper's single table falls among them, its
//! timing claim, and its Figures 1–2 (five paths of each colony over the map).

use std::fmt::Write as _;

use iaca::Scenario;
use iaca::study::protocol::{PAPER_GAINS_PCT, PAPER_TIMES_S, Protocol, Replicates, Spread};

use super::super::figures::{
    Figure, GREY, INK, Panel, Rule, Series, Stroke, VERMILION, algorithm_color,
};
use iaca::{Algorithm, Variant};

const GAIN_NAMES: [&str; 3] = ["mean", "max", "min"];

fn spread_text(s: Option<Spread>) -> String {
    match s {
        Some(s) => format!(
            "{:+.2} [{:+.2}, {:+.2}], {:+.2}…{:+.2}; {:.0} %",
            s.median,
            s.p5,
            s.p95,
            s.min,
            s.max,
            100.0 * s.at_least_paper
        ),
        None => "—".to_owned(),
    }
}

pub(super) fn protocol_section(md: &mut String, p: &Protocol) {
    let Some(first) = p.replicates.first() else {
        return;
    };
    let blocks = first[0].blocks.len();
    let runs = first[0].runs;
    let _ = writeln!(
        md,
        "## The paper's protocol: {blocks} tables of {runs} runs\n\n\
         The paper ran {runs} Monte-Carlo runs per algorithm, once. Here that table is run \
         {blocks} times on independent seed blocks (block b uses seeds {}..={} + {runs}·b), \
         at every turn limit, for the former IACA, the IACA and the conventional ACA, so \
         that the paper's gains can be placed among {runs}-run tables rather than compared \
         with extremes of longer runs. Each cell gives the gain's median over the blocks, \
         the 5th–95th percentile range in brackets, the smallest and largest, and the share \
         of blocks whose gain is at least the paper's (mean {:.2} %, max {:.2} %, min \
         {:.2} %). Gains are the paper's: `(former − IACA) / former` of each block's mean, \
         longest and shortest path.\n",
        1, runs, PAPER_GAINS_PCT[0], PAPER_GAINS_PCT[1], PAPER_GAINS_PCT[2],
    );
    let _ = writeln!(
        md,
        "| turn limit | statistic | mean gain, % | max gain, % | min gain, % | paired 95 % interval above 0 | blocks where the ACA found no path |\n|---|---|---|---|---|---|---|"
    );
    for pair in &p.replicates {
        for r in pair {
            let _ = writeln!(
                md,
                "| {}° | `{}` | {} | {} | {} | {} of {blocks} | {} of {blocks} |",
                r.turn_deg,
                r.statistic,
                spread_text(r.gain_spread(0)),
                spread_text(r.gain_spread(1)),
                spread_text(r.gain_spread(2)),
                r.paired_positive(),
                r.aca_never_found(),
            );
        }
    }
    let together = |r: &Replicates| {
        r.blocks
            .iter()
            .filter(|b| {
                (0..3).all(|k| b.gains_pct[k].is_some_and(|g| g >= PAPER_GAINS_PCT[k]))
                    && b.aca_found == 0
            })
            .count()
    };
    let all: Vec<String> = p
        .replicates
        .iter()
        .flat_map(|pair| pair.iter())
        .map(|r| format!("{}° `{}`: {}", r.turn_deg, r.statistic, together(r)))
        .collect();
    let _ = writeln!(
        md,
        "\nBlocks in which all three gains reach the paper's and the ACA finds no path, as \
         the paper reports them together: {} (of {blocks} each). A block's paired interval \
         is the 95 % Student-t interval of the gain seed by seed over its runs where both \
         colonies found a path.\n",
        all.join("; ")
    );
    // Timing: the same runs.
    let _ = writeln!(
        md,
        "**Timing.** The paper: {:.2} s per run for the IACA against {:.2} s for the former \
         IACA (a ratio of {:.3}, \"small\"). Here, on the same runs as the table (one \
         thread per run, two runs at a time on the 2-core machine that wrote this file), the \
         IACA's mean time over the former's, per block:\n",
        PAPER_TIMES_S[0],
        PAPER_TIMES_S[1],
        PAPER_TIMES_S[0] / PAPER_TIMES_S[1]
    );
    for pair in &p.replicates {
        let r = &pair[0];
        let ratios = r.time_ratios();
        if let Some(s) = Spread::of(&ratios, 1.0) {
            let ms: Vec<[f64; 2]> = r.blocks.iter().map(|b| b.mean_ms).collect();
            let mean = |k: usize| ms.iter().map(|m| m[k]).sum::<f64>() / ms.len() as f64;
            let _ = writeln!(
                md,
                "- {}°: median ratio {:.3} [{:.3}, {:.3}] over {} blocks ({:.2} ms against \
                 {:.2} ms on average); the IACA is the slower in {:.0} % of the blocks.",
                r.turn_deg,
                s.median,
                s.p5,
                s.p95,
                s.n,
                mean(1),
                mean(0),
                100.0 * s.at_least_paper
            );
        }
    }
    let _ = writeln!(
        md,
        "\nThe times are milliseconds where the paper's are seconds (its implementation and \
         machine are not given), so only the ratio compares. The IACA's global update \
         deposits on every successful tour, not only the iteration-best one, which costs it \
         time in proportion to the ants that reach the goal; a ratio near 1 in the paper and \
         above 1 here is what that predicts where most ants reach the goal.\n"
    );
    let _ = writeln!(
        md,
        "![The gains of {blocks} tables of {runs} runs at each turn limit, with the paper's](figures/protocol.png)\n"
    );
    let _ = writeln!(
        md,
        "**Figures 1–2.** The paper shows five paths of each colony. Here: the best paths \
         of the runs with seeds 1 to 5 at {}° (a run with no path draws none), over the \
         threats of the shipped scenario (peaks drawn at one spread, wind-shear areas at \
         their radius).\n\n![Five paths of the former IACA and of the IACA](figures/figures_1_2.png)\n",
        p.figure_turn_deg
    );
}

/// Each gain over the blocks, per turn limit and statistic, with the paper's line.
pub(super) fn protocol_figure(p: &Protocol) -> Figure {
    let turns: Vec<String> = p
        .replicates
        .iter()
        .map(|pair| format!("{}°", pair[0].turn_deg))
        .collect();
    let panels = (0..3)
        .map(|k| {
            let mut series = Vec::new();
            for (s, (color, offset)) in [
                (VERMILION, -0.12),
                (algorithm_color(Algorithm::Colony(Variant::Iaca)), 0.12),
            ]
            .into_iter()
            .enumerate()
            {
                let points: Vec<(f64, f64)> = p
                    .replicates
                    .iter()
                    .enumerate()
                    .flat_map(|(t, pair)| {
                        pair[s]
                            .blocks
                            .iter()
                            .filter_map(move |b| Some((t as f64 + offset, b.gains_pct[k]?)))
                    })
                    .collect();
                let label = format!("statistic {}", p.replicates[0][s].statistic);
                series.push(Series::new(label, color, Stroke::Points, points));
            }
            Panel {
                title: format!(
                    "{} gain of each {}-run table",
                    GAIN_NAMES[k], PAPER_RUNS_LABEL
                ),
                x_label: "turn limit".into(),
                y_label: "gain, %".into(),
                series,
                rules: vec![Rule {
                    label: format!("paper {:.2} %", PAPER_GAINS_PCT[k]),
                    at: PAPER_GAINS_PCT[k],
                    vertical: false,
                    color: INK,
                }],
                x_categories: Some(turns.clone()),
                y_range: Some(common_range(p)),
                ..Panel::default()
            }
        })
        .collect();
    Figure {
        width: 1500,
        height: 520,
        panels,
    }
}

const PAPER_RUNS_LABEL: u32 = iaca::study::protocol::PAPER_RUNS;

/// One y range for the three gain panels: every block's gains and the paper's.
fn common_range(p: &Protocol) -> (f64, f64) {
    let all = p
        .replicates
        .iter()
        .flat_map(|pair| pair.iter())
        .flat_map(|r| r.blocks.iter())
        .flat_map(|b| b.gains_pct.iter().flatten().copied())
        .chain(PAPER_GAINS_PCT);
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = 0.05 * (hi - lo).max(1.0);
    (lo - pad, hi + pad)
}

/// Figures 1–2: five paths of each colony over the threats.
pub(super) fn figures_1_2(p: &Protocol, base: &Scenario) -> Figure {
    let circle = |c: [f64; 2], r: f64| -> Vec<(f64, f64)> {
        (0..=48)
            .map(|k| {
                let a = f64::from(k) / 48.0 * std::f64::consts::TAU;
                (c[0] + r * a.cos(), c[1] + r * a.sin())
            })
            .collect()
    };
    let threats = || {
        let mut v: Vec<Series> = base
            .peaks
            .iter()
            .map(|pk| {
                Series::new(
                    String::new(),
                    GREY,
                    Stroke::Dashed,
                    circle(pk.center_km, pk.spread_km[0].min(pk.spread_km[1])),
                )
            })
            .collect();
        v.extend(base.wind_shears.iter().map(|w| {
            Series::new(
                String::new(),
                (90, 130, 220),
                Stroke::Solid,
                circle(w.center_km, w.radius_km),
            )
        }));
        v
    };
    let [x, y] = base.space.extent_km;
    let names = [
        "Fig. 1: five paths of the former IACA",
        "Fig. 2: five paths of the IACA",
    ];
    let colors = [
        algorithm_color(Algorithm::Colony(Variant::FormerIaca)),
        algorithm_color(Algorithm::Colony(Variant::Iaca)),
    ];
    let panels = (0..2)
        .map(|k| {
            let mut series = threats();
            for (n, path) in p.paths[k].iter().enumerate() {
                series.push(Series::new(
                    if n == 0 {
                        "path (seeds 1–5)".to_owned()
                    } else {
                        String::new()
                    },
                    colors[k],
                    Stroke::Solid,
                    path.iter().map(|q| (q[0], q[1])).collect(),
                ));
            }
            Panel {
                title: names[k].into(),
                x_label: "x, km".into(),
                y_label: "y, km".into(),
                series,
                x_range: Some((0.0, x)),
                y_range: Some((0.0, y)),
                ..Panel::default()
            }
        })
        .collect();
    Figure {
        width: 1400,
        height: 700,
        panels,
    }
}
