//! Sections 1 and 2 of the study: Table 1 at several turn limits against the
//! paper's, with its figure, and the conventional ACA's runs with a path.

use std::fmt::Write as _;

use iaca::study::data::{ACA, FORMER, IACA, StudyData, TURN_KEY};
use iaca::study::gains::{PAPER_FORMER, PAPER_IACA, gain_pct, gains};

use super::super::figures::{Figure, Panel, Rule, Series, Stroke, algorithm_color};
use super::{km, paired_pct, pct, triple};
use iaca::{Algorithm, Variant};

// ---------------------------------------------------------------- Table 1

pub(super) fn table1_section(
    md: &mut String,
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    optima: &[Option<f64>],
) {
    let _ = writeln!(
        md,
        "## 1. Table 1 at turn limits {}\n\n\
         The paper does not give its turn limit (its flight-performance constraints are those \
         of its reference [16]); the shipped scenario uses 45°. Lengths are mean (± the \
         half-width of its 95 % Student-t interval) / max / min in km over the runs that \
         found a path. The paper's gains compare means, longest and shortest paths of the \
         two colonies' runs; the paired gain compares them seed by seed over the seeds where \
         both found a path, with its 95 % interval, so that signal can be told from noise.\n",
        turns
            .iter()
            .map(|t| format!("{t}°"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for stat in stats {
        let f = &data.table1[stat];
        let _ = writeln!(
            md,
            "**Statistic `{stat}`** ({} runs per algorithm and turn limit, seeds {}..={}):\n",
            f.runs,
            f.seed,
            iaca::stats::last_seed(f.seed, f.runs)
        );
        let _ = writeln!(
            md,
            "| turn limit | former IACA (found) | IACA (found) | gain mean / max / min | paired gain | ACA found | exact optimum |\n|---|---|---|---|---|---|---|"
        );
        for (k, &t) in turns.iter().enumerate() {
            let at = [(TURN_KEY, t)];
            let found = |alg| {
                f.result(&at, alg)
                    .map_or_else(|| "—".to_owned(), |r| format!("{}/{}", r.found, f.runs))
            };
            let g = gains(f, &at);
            let _ = writeln!(
                md,
                "| {t}° | {} ({}) | {} ({}) | {} / {} / {} | {} | {} | {} |",
                triple(f, &at, FORMER),
                found(FORMER),
                triple(f, &at, IACA),
                found(IACA),
                pct(g[0]),
                pct(g[1]),
                pct(g[2]),
                paired_pct(f.paired(&at, FORMER, IACA)),
                found(ACA),
                km(optima.get(k).copied().flatten()),
            );
        }
        let _ = writeln!(
            md,
            "| paper (limit not given, 100 runs) | {:.2} / {:.2} / {:.2} | {:.2} / {:.2} / {:.2} | {} / {} / {} | not given | none | — |\n",
            PAPER_FORMER[0],
            PAPER_FORMER[1],
            PAPER_FORMER[2],
            PAPER_IACA[0],
            PAPER_IACA[1],
            PAPER_IACA[2],
            pct(gain_pct(Some(PAPER_FORMER[0]), Some(PAPER_IACA[0]))),
            pct(gain_pct(Some(PAPER_FORMER[1]), Some(PAPER_IACA[1]))),
            pct(gain_pct(Some(PAPER_FORMER[2]), Some(PAPER_IACA[2]))),
        );
    }
    let _ = writeln!(
        md,
        "![Table 1 at three turn limits](figures/table1.png)\n\n\
         *Mean length per turn limit with its 95 % interval (bars), the longest and \
         shortest run (small dots), the exact optimum at each turn limit (diamonds, not \
         joined: there is no optimum between the turn limits run), and the paper's means \
         (dashed lines: its turn limit is not given). Both panels share one length axis.*\n"
    );
}

pub(super) fn table1_figure(
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    optima: &[Option<f64>],
) -> Figure {
    let former = Algorithm::Colony(Variant::FormerIaca);
    let iaca = Algorithm::Colony(Variant::Iaca);
    let panel_series = |stat: &String| {
        let f = &data.table1[stat];
        let of = |alg: Algorithm, dx: f64| {
            let mut mean = Series::new(
                format!("{} mean ± 95 %", alg.short_label()),
                algorithm_color(alg),
                Stroke::Solid,
                Vec::new(),
            );
            let mut ends = Series::new(
                format!("{} max, min", alg.short_label()),
                algorithm_color(alg),
                Stroke::Points,
                Vec::new(),
            );
            for &t in turns {
                if let Some(r) = f.result(&[(TURN_KEY, t)], alg.name())
                    && let (Some(m), Some(lo), Some(hi)) = (r.mean_km, r.min_km, r.max_km)
                {
                    mean.points.push((t + dx, m));
                    let h = r.mean_ci95_km.unwrap_or(0.0);
                    mean.whiskers.push((t + dx, m - h, m + h));
                    ends.points.extend([(t + dx, lo), (t + dx, hi)]);
                }
            }
            [mean, ends]
        };
        let opt: Vec<(f64, f64)> = turns
            .iter()
            .zip(optima)
            .filter_map(|(&t, o)| o.map(|o| (t, o)))
            .collect();
        let mut series: Vec<Series> = Vec::new();
        series.extend(of(former, -3.0));
        series.extend(of(iaca, 3.0));
        series.push(Series::new(
            "exact optimum",
            algorithm_color(Algorithm::Optimal),
            Stroke::Points,
            opt,
        ));
        series
    };
    // One length axis for every panel: all points, whiskers and the paper's means.
    let all: Vec<Vec<Series>> = stats.iter().map(panel_series).collect();
    let values = all
        .iter()
        .flatten()
        .flat_map(|s| {
            s.points
                .iter()
                .map(|p| p.1)
                .chain(s.whiskers.iter().flat_map(|w| [w.1, w.2]))
                .collect::<Vec<_>>()
        })
        .chain([PAPER_FORMER[0], PAPER_IACA[0]]);
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let span = (hi - lo).max(1.0);
    // Room at the top for the legend.
    let y_range = (lo - 0.05 * span, hi + 0.6 * span);
    let panels = stats
        .iter()
        .zip(all)
        .map(|(stat, series)| {
            let f = &data.table1[stat];
            Panel {
                title: format!("statistic {stat}, {} runs per point", f.runs),
                x_label: "turn limit (°)".into(),
                y_label: "path length (km)".into(),
                series,
                rules: vec![
                    Rule {
                        label: format!("paper, former IACA mean {:.2}", PAPER_FORMER[0]),
                        at: PAPER_FORMER[0],
                        vertical: false,
                        color: algorithm_color(former),
                    },
                    Rule {
                        label: format!("paper, IACA mean {:.2}", PAPER_IACA[0]),
                        at: PAPER_IACA[0],
                        vertical: false,
                        color: algorithm_color(iaca),
                    },
                ],
                y_range: Some(y_range),
                ..Panel::default()
            }
        })
        .collect();
    Figure {
        width: 1200,
        height: 480,
        panels,
    }
}

// ---------------------------------------------------------------- ACA

pub(super) fn aca_section(md: &mut String, data: &StudyData, stats: &[String], turns: &[f64]) {
    let _ = writeln!(
        md,
        "## 2. The conventional ACA\n\n\
         The paper reports that the conventional ACA (uniform pheromone, η = 1/d_ij, no goal \
         pheromone) finds no feasible path. On an 8-neighbour grid the turn limit decides how \
         many neighbours an ant may take: from 45° up to 90° only the three forward ones (a \
         heading change of 0° or ±45°), from 90° five, from 135° seven (the conventional ACA \
         has the same feasibility test as the others). Runs that found a path:\n"
    );
    let _ = write!(md, "| turn limit |");
    for s in stats {
        let _ = write!(md, " ACA found (`{s}`) | ACA mean km (`{s}`) |");
    }
    let _ = writeln!(md, "\n|---|{}", "---|---|".repeat(stats.len()));
    for &t in turns {
        let _ = write!(md, "| {t}° |");
        for s in stats {
            let f = &data.table1[s];
            match f.result(&[(TURN_KEY, t)], ACA) {
                Some(r) => {
                    let _ = write!(md, " {}/{} | {} |", r.found, f.runs, km(r.mean_km));
                }
                None => {
                    let _ = write!(md, " not run | — |");
                }
            }
        }
        md.push('\n');
    }
    let _ = writeln!(md, "\n{}\n", aca_statement(data, stats, turns));
}

/// The one wording of the conventional ACA's result, against the paper's "no feasible
/// path": where it holds (no run found a path, under every statistic) and where it is
/// nearly true (under 10 % of runs, under the first statistic).
pub(super) fn aca_statement(data: &StudyData, stats: &[String], turns: &[f64]) -> String {
    let never: Vec<String> = turns
        .iter()
        .filter(|&&t| {
            stats.iter().all(|s| {
                data.table1[s]
                    .result(&[(TURN_KEY, t)], ACA)
                    .is_some_and(|r| r.found == 0)
            })
        })
        .map(|t| format!("{t}°"))
        .collect();
    let f = &data.table1[&stats[0]];
    let rare: Vec<String> = turns
        .iter()
        .filter_map(|&t| {
            let r = f.result(&[(TURN_KEY, t)], ACA)?;
            let share = f64::from(r.found) / f64::from(f.runs.max(1)) * 100.0;
            (r.found > 0 && share < 10.0).then(|| format!("{t}° ({share:.1} % of runs)"))
        })
        .collect();
    format!(
        "The paper's statement that the ACA finds no feasible path holds here {}.{}",
        if never.is_empty() {
            "at none of these turn limits".to_owned()
        } else {
            format!("only at {}", never.join(" and "))
        },
        if rare.is_empty() {
            String::new()
        } else {
            format!(
                " It is nearly true, the ACA finding a path in under 10 % of runs (`{}`), at {}.",
                stats[0],
                rare.join(" and ")
            )
        }
    )
}
