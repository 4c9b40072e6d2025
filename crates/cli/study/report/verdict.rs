//! Sections 6 and 7 of the study: the verdict drawn from every measurement, and
//! what the paper leaves open.

use std::fmt::Write as _;

use iaca::study::data::{ACA, FORMER, IACA, StudyData, TURN_KEY};
use iaca::study::gains::{
    LayoutGains, PAPER_FORMER, PAPER_IACA, gain_pct, gains, layout_gains, mean_gain,
};
use iaca::study::trace;
use iaca::{ColonyParams, Variant};

use super::{param_name, signed1};

// ---------------------------------------------------------------- verdict

pub(super) fn verdict_section(
    md: &mut String,
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    traces: &[trace::Summary],
    p: &ColonyParams,
) {
    let _ = writeln!(md, "## 6. Verdict\n");
    let paper =
        [0, 1, 2].map(|i| gain_pct(Some(PAPER_FORMER[i]), Some(PAPER_IACA[i])).unwrap_or(0.0));
    let mut cells: Vec<(String, f64, [Option<f64>; 3])> = Vec::new();
    for s in stats {
        for &t in turns {
            cells.push((s.clone(), t, gains(&data.table1[s], &[(TURN_KEY, t)])));
        }
    }
    let with_mean: Vec<(String, f64, f64)> = cells
        .iter()
        .filter_map(|(s, t, g)| g[0].map(|g| (s.clone(), *t, g)))
        .collect();
    let list = |c: &[&(String, f64, f64)]| {
        if c.is_empty() {
            "no cell".to_owned()
        } else {
            c.iter()
                .map(|(s, t, g)| format!("{t}° `{s}` ({g:+.2} %)"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    };
    let shorter: Vec<&(String, f64, f64)> = with_mean.iter().filter(|c| c.2 > 0.0).collect();
    let _ = writeln!(
        md,
        "- **What reproduces: the direction.** On the shipped layout the IACA's mean path is \
         shorter than the former IACA's in {} of the {} Table 1 cells (turn limit × \
         statistic): {}.",
        shorter.len(),
        with_mean.len(),
        list(&with_mean.iter().collect::<Vec<_>>())
    );
    // Seed by seed, with the 95 % interval: which cells tell the gain from noise.
    let paired: Vec<(String, f64, f64, f64, u32)> = cells
        .iter()
        .filter_map(|(st, t, _)| {
            let p = data.table1[st].paired(&[(TURN_KEY, *t)], FORMER, IACA)?;
            Some((st.clone(), *t, p.gain_pct?, p.gain_ci95_pct?, p.n))
        })
        .collect();
    if !paired.is_empty() {
        let clear: Vec<String> = paired
            .iter()
            .filter(|c| c.2 - c.3 > 0.0)
            .map(|(st, t, g, h, n)| format!("{t}° `{st}` ({g:+.2} ± {h:.2} %, n = {n})"))
            .collect();
        let unclear: Vec<String> = paired
            .iter()
            .filter(|c| c.2 - c.3 <= 0.0)
            .map(|(st, t, g, h, n)| format!("{t}° `{st}` ({g:+.2} ± {h:.2} %, n = {n})"))
            .collect();
        let _ = writeln!(
            md,
            "  Seed by seed (the paired gain with its 95 % interval), the gain is told from \
             noise in {} of {} cells: {}{}.",
            clear.len(),
            paired.len(),
            if clear.is_empty() {
                "none".to_owned()
            } else {
                clear.join(", ")
            },
            if unclear.is_empty() {
                String::new()
            } else {
                format!(
                    "; not in {}, whose interval reaches 0: there the sign is not established",
                    unclear.join(", ")
                )
            }
        );
    }
    let above: Vec<_> = with_mean.iter().filter(|c| c.2 >= paper[0]).collect();
    let half: Vec<_> = with_mean
        .iter()
        .filter(|c| c.2 < paper[0] && c.2 >= paper[0] / 2.0)
        .collect();
    let below: Vec<_> = with_mean.iter().filter(|c| c.2 < paper[0] / 2.0).collect();
    let _ = writeln!(
        md,
        "- **The size depends on readings the paper leaves open.** The paper's {:.2} % on the \
         mean is reached at {}; half of it or more at {}; less than half at {}.",
        paper[0],
        list(&above),
        list(&half),
        list(&below)
    );
    let closest = cells
        .iter()
        .filter_map(|(s, t, g)| {
            let g = [g[0]?, g[1]?, g[2]?];
            let d = (0..3).map(|i| (g[i] - paper[i]).abs()).fold(0.0, f64::max);
            Some((d, s, t, g))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((d, s, t, g)) = closest {
        let _ = writeln!(
            md,
            "  {} the paper's three gains together (mean, max, min: {:.2}, {:.2}, {:.2} %) over \
             its 1000 runs: the closest cell, {t}° `{s}`, gives {:+.2}, {:+.2}, {:+.2} %, up \
             to {d:.1} points off. The max and the min of 1000 runs are not those of the \
             paper's 100, though: the paper's protocol section places its table among 100-run \
             tables.",
            if d <= 1.0 {
                "One cell reproduces, within a point,"
            } else {
                "No cell reproduces"
            },
            paper[0],
            paper[1],
            paper[2],
            g[0],
            g[1],
            g[2]
        );
    }
    if let Some((_, _, g)) = with_mean
        .iter()
        .find(|c| c.0 == "best" && (c.1 - 45.0).abs() < 1e-9)
    {
        let _ = writeln!(
            md,
            "- **As shipped** (45°, `best`: the shipped file and `iaca compare`'s default statistic) the gain \
             is {g:+.2} %: the paper's claim {} there.",
            if *g >= paper[0] / 2.0 {
                "reproduces at least in part"
            } else {
                "does not reproduce"
            }
        );
    }
    // Why: the former IACA's pheromone, and its distance from a colony without pheromone.
    let mut why = Vec::new();
    for &t in turns {
        let (Some(a), Some(b)) = (
            trace::find(traces, t, Variant::FormerIaca),
            trace::find(traces, t, Variant::Iaca),
        ) else {
            continue;
        };
        why.push(format!(
            "{t}°: mean τ on the best path {:.3} against {:.3}, {:.1} % of the iteration-best \
             nodes at exactly one deposit on τ_min, iteration-best tour {:.1} against {:.1} km",
            a.last_best_mean_tau,
            b.last_best_mean_tau,
            a.single_share * 100.0,
            a.late_iteration_best_km(),
            b.late_iteration_best_km()
        ));
    }
    if !why.is_empty() {
        let _ = writeln!(
            md,
            "- **Why.** With the paper's Q, τ_min, ρ and ξ the former IACA's pheromone stays at \
             τ_min: one deposit of ρ·Q/L on τ_min does not survive the next local update \
             (section 3). Former IACA against IACA (the pheromone trace; last iteration, \
             iteration-best tours averaged over iterations 10 to {}): {}.",
            p.iterations,
            why.join("; ")
        );
    }
    if let Some(f) = data
        .sensitivity
        .get(&("colony.alpha".to_owned(), stats[0].clone()))
    {
        let mut parts = Vec::new();
        for &t in turns {
            let m = |a: f64| {
                f.result(&[("colony.alpha", a), (TURN_KEY, t)], FORMER)
                    .and_then(|r| r.mean_km)
            };
            if let (Some(off), Some(on)) = (m(0.0), m(2.5)) {
                parts.push(format!(
                    "{t}°: {on:.2} km with α = 2.5, {off:.2} km with α = 0"
                ));
            }
        }
        let zero = turns.iter().all(|&t| {
            stats.iter().all(|s| {
                data.sensitivity
                    .get(&("colony.alpha".to_owned(), s.clone()))
                    .and_then(|f| mean_gain(f, &[("colony.alpha", 0.0), (TURN_KEY, t)]))
                    .is_some_and(|g| g.abs() < 1e-9)
            })
        });
        if !parts.is_empty() {
            let _ = writeln!(
                md,
                "  The former IACA is close to a colony without any pheromone (`{}`, mean \
                 length; {}).{} Its best path is the best of {} heuristic walks, which at 45° is \
                 about as short as the IACA's; the IACA's pheromone shows in its last iteration \
                 (`last`) and where wider turns give the ants more to choose from.",
                stats[0],
                parts.join("; "),
                if zero {
                    " With α = 0 the two variants make the same choices, and the gain is exactly 0 at every turn limit, as it must be."
                } else {
                    ""
                },
                p.iterations * p.ants
            );
        }
    }
    for key in data.sensitivity_params() {
        let mut parts = Vec::new();
        let mut runs = None;
        for s in stats {
            let Some(f) = data.sensitivity.get(&(key.clone(), s.clone())) else {
                continue;
            };
            runs = Some(f.runs);
            for &t in turns {
                let g: Vec<f64> = f
                    .values(&key)
                    .iter()
                    .filter_map(|&v| mean_gain(f, &[(key.as_str(), v), (TURN_KEY, t)]))
                    .collect();
                if let (Some(lo), Some(hi)) = (
                    g.iter().copied().reduce(f64::min),
                    g.iter().copied().reduce(f64::max),
                ) {
                    parts.push(format!(
                        "{} to {} % at {t}° (`{s}`)",
                        signed1(lo),
                        signed1(hi)
                    ));
                }
            }
        }
        if !parts.is_empty() {
            let _ = writeln!(
                md,
                "- **{}** over the tested values moves the gain ({} runs per algorithm and \
                 point): {}.",
                param_name(&key),
                runs.unwrap_or(0),
                parts.join(", ")
            );
        }
    }
    if !data.layouts.is_empty() {
        let names = data.layout_names();
        let mut parts = Vec::new();
        for s in stats {
            for &t in turns {
                if let Some(LayoutGains { lo, hi, mean, .. }) = layout_gains(data, &names, s, t) {
                    parts.push(format!(
                        "{} to {} % (mean {} %) at {t}° (`{s}`)",
                        signed1(lo),
                        signed1(hi),
                        signed1(mean)
                    ));
                }
            }
        }
        let _ = writeln!(
            md,
            "- **Layouts.** Over {} random layouts ({} runs per algorithm and point) the gain \
             on the mean ranges {}. The shipped layout is one draw among many, and the \
             paper's is unknown.",
            names.len(),
            data.layouts.values().next().map_or(0, |f| f.runs),
            parts.join(", ")
        );
    }
    let f = &data.table1[&stats[0]];
    let aca: Vec<String> = turns
        .iter()
        .map(|&t| {
            f.result(&[(TURN_KEY, t)], ACA).map_or_else(
                || format!("not run at {t}°"),
                |r| format!("{} of {} runs at {t}°", r.found, f.runs),
            )
        })
        .collect();
    let _ = writeln!(
        md,
        "- **The conventional ACA** finds a path in {} (`{}`). {}",
        aca.join(", "),
        stats[0],
        super::table1::aca_statement(data, stats, turns)
    );
    md.push('\n');
}

pub(super) fn open_section(md: &mut String, data: &StudyData, stats: &[String], turns: &[f64]) {
    let g: Vec<(f64, f64)> = turns
        .iter()
        .filter_map(|&t| Some((t, mean_gain(&data.table1[&stats[0]], &[(TURN_KEY, t)])?)))
        .collect();
    let lo = g.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    let hi = g.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let turn_effect = match (lo, hi) {
        (Some(lo), Some(hi)) => format!(
            "The turn limit alone moves the gain (`{}`) from {:+.2} % at {}° to {:+.2} % at {}° \
             (section 1).",
            stats[0], lo.1, lo.0, hi.1, hi.0
        ),
        _ => String::new(),
    };
    let _ = writeln!(
        md,
        "## 7. What the paper leaves open\n\n\
         - **The constraint values of its reference [16]**: the turn, climb and dive limits \
         and the range, none of which the paper states. {turn_effect}\n\
         - **The threat coordinates**: 8 peaks and 8 wind-shear areas are named but not \
         placed; lengths and gains change with the layout (section 5).\n\
         - **The unit of L** in Q/L (km, grid steps or metres): it scales every deposit like Q \
         does, and the gain with it (section 4, where Q = 120 and Q = 0.06 stand for L in grid \
         pitches and in metres).\n\
         - **The statistic of Table 1**: the best path of each run or its final iteration's \
         (`best` and `last` above), and the initial pheromone τ0 and the goal's \"big \
         value\", which it does not give either (ours: τ0 = 1, goal τ = τ_max)."
    );
}
