//! Section 4 of the study: the gain's sensitivity to w, Q and α, the sampling
//! noise that the repeated paper point shows, and the figure.

use std::fmt::Write as _;

use iaca::ColonyParams;
use iaca::study::data::{FORMER, IACA, StudyData, SweepFile, TURN_KEY};
use iaca::study::gains::mean_gain;

use super::super::figures::{Figure, GREY, Panel, Rule, Series, Stroke};
use super::{fmt_value, param_name, pct, turn_color};

// ---------------------------------------------------------------- sensitivity

pub(super) fn sensitivity_section(
    md: &mut String,
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    base: &ColonyParams,
) {
    let _ = writeln!(
        md,
        "## 4. Sensitivity of the gain to w, Q and α\n\n\
         The gain on the mean (former IACA − IACA, in % of the former) with one parameter \
         changed from the paper's value and everything else kept, at each turn limit. Q also \
         stands for the unit of L, which the paper does not give: with L in grid pitches \
         (2 km here) eq. (5) deposits what Q = 120 does with L in km, and with L in metres \
         what Q = 0.06 does. The former IACA's and the IACA's mean lengths behind every gain \
         are in the JSON files in `docs/data/`.\n"
    );
    for key in data.sensitivity_params() {
        let files: Vec<(&String, &SweepFile)> = stats
            .iter()
            .filter_map(|s| {
                data.sensitivity
                    .get(&(key.clone(), s.clone()))
                    .map(|f| (s, f))
            })
            .collect();
        let Some((_, first)) = files.first() else {
            continue;
        };
        let _ = writeln!(
            md,
            "**{}** (`{key}`; {} runs per algorithm and point, seeds {}..={}):\n",
            param_name(&key),
            first.runs,
            first.seed,
            iaca::stats::last_seed(first.seed, first.runs)
        );
        let _ = write!(md, "| {} |", param_name(&key));
        for &t in turns {
            for (s, _) in &files {
                let _ = write!(md, " {t}° `{s}` |");
            }
        }
        let _ = writeln!(md, "\n|---|{}", "---|".repeat(turns.len() * files.len()));
        let paper = base.float(key.trim_start_matches("colony."));
        for v in first.values(&key) {
            let mark = if paper.is_some_and(|p| (p - v).abs() < 1e-12) {
                " (paper)"
            } else {
                ""
            };
            let _ = write!(md, "| {}{mark} |", fmt_value(v));
            for &t in turns {
                for (_, f) in &files {
                    let at = [(key.as_str(), v), (TURN_KEY, t)];
                    let _ = write!(md, " {} |", pct(mean_gain(f, &at)));
                }
            }
            md.push('\n');
        }
        md.push('\n');
    }
    noise_paragraph(md, data, stats, turns, base);
    let _ = writeln!(
        md,
        "![gain against w, Q and alpha](figures/sensitivity.png)\n\n\
         *Gain on the mean against each parameter (categorical axis), one colour per turn \
         limit; solid `best`, dashed `last`.*\n"
    );
}

/// The paper's values appear in every sensitivity sweep and in Table 1, with
/// different run counts: how far apart their gains are shows the sampling noise.
pub(super) fn noise_paragraph(
    md: &mut String,
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    base: &ColonyParams,
) {
    let mut parts = Vec::new();
    let mut runs = None;
    for s in stats {
        let Some(t1) = data.table1.get(s) else {
            continue;
        };
        for &t in turns {
            let Some(reference) = mean_gain(t1, &[(TURN_KEY, t)]) else {
                continue;
            };
            let mut other = Vec::new();
            for ((key, stat), f) in &data.sensitivity {
                let Some(v) = base.float(key.trim_start_matches("colony.")) else {
                    continue;
                };
                if stat != s || !f.values(key).iter().any(|x| (x - v).abs() < 1e-12) {
                    continue;
                }
                if let Some(g) = mean_gain(f, &[(key.as_str(), v), (TURN_KEY, t)]) {
                    other.push(g);
                    runs = Some((f.runs, t1.runs));
                }
            }
            if let Some(g) = other.first() {
                parts.push(format!(
                    "{t}° `{s}`: {reference:+.2} % against {g:+.2} % ({:+.2} points)",
                    g - reference
                ));
            }
        }
    }
    if let (false, Some((few, many))) = (parts.is_empty(), runs) {
        let _ = writeln!(
            md,
            "**Nested samples.** The paper's values are a point of every sweep above, run with \
             {few} runs (seeds 1..={few}), and of Table 1, run with {many} (seeds 1..={many}). \
             The gains of the same settings differ by: {}. The {few} runs are part of the \
             {many}, so these differences understate the noise; the noise itself is in the \
             paired 95 % intervals (Table 1 and the error bars of the figure below) and in \
             the spread of the paper's protocol's 100-run tables. The `last` statistic, whose \
             lengths spread much wider (Table 1's max and min), is the noisier.\n",
            parts.join("; ")
        );
    }
}

pub(super) fn sensitivity_figure(data: &StudyData, stats: &[String], turns: &[f64]) -> Figure {
    let panels = data
        .sensitivity_params()
        .into_iter()
        .filter_map(|key| {
            let mut series = Vec::new();
            let mut cats = None;
            for (si, stat) in stats.iter().enumerate() {
                let f = data.sensitivity.get(&(key.clone(), stat.clone()))?;
                let values = f.values(&key);
                cats.get_or_insert_with(|| {
                    values.iter().map(|&v| fmt_value(v)).collect::<Vec<_>>()
                });
                for (k, &t) in turns.iter().enumerate() {
                    // Each turn limit a little aside, so the bars do not overlap.
                    let dx = (k as f64 - (turns.len() as f64 - 1.0) / 2.0) * 0.08
                        + if si == 0 { -0.02 } else { 0.02 };
                    let pts = values
                        .iter()
                        .enumerate()
                        .filter_map(|(i, &v)| {
                            mean_gain(f, &[(key.as_str(), v), (TURN_KEY, t)])
                                .map(|g| (i as f64 + dx, g))
                        })
                        .collect();
                    // The paired gain's 95 % interval, around the gain on the means.
                    let whiskers = values
                        .iter()
                        .enumerate()
                        .filter_map(|(i, &v)| {
                            let at = [(key.as_str(), v), (TURN_KEY, t)];
                            let g = mean_gain(f, &at)?;
                            let h = f.paired(&at, FORMER, IACA)?.gain_ci95_pct?;
                            Some((i as f64 + dx, g - h, g + h))
                        })
                        .collect();
                    let stroke = if si == 0 {
                        Stroke::Solid
                    } else {
                        Stroke::Dashed
                    };
                    let mut s = Series::new(format!("{t}° {stat}"), turn_color(k), stroke, pts);
                    s.whiskers = whiskers;
                    series.push(s);
                }
            }
            Some(Panel {
                title: format!("gain against {}", param_name(&key)),
                x_label: param_name(&key).to_owned(),
                y_label: "gain on the mean (%)".into(),
                series,
                rules: vec![Rule {
                    label: "paper: 5.39 %".into(),
                    at: 5.39,
                    vertical: false,
                    color: GREY,
                }],
                x_categories: cats,
                ..Panel::default()
            })
        })
        .collect::<Vec<_>>();
    Figure {
        width: 520 * panels.len().max(1) as u32,
        height: 520,
        panels,
    }
}
