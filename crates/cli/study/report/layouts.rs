//! Section 5 of the study: the gain on the random threat layouts, their exact
//! optima and the grid's bound, with the figure.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use iaca::study::data::{FORMER, IACA, StudyData, SweepFile, TURN_KEY};
use iaca::study::gains::{LayoutGains, layout_gains, mean_gain};

use super::super::figures::{Figure, GREY, INK, Panel, Rule, Series, Stroke};
use super::{km, pct, turn_color};

// ---------------------------------------------------------------- layouts

pub(super) fn layouts_section(
    md: &mut String,
    data: &StudyData,
    stats: &[String],
    turns: &[f64],
    optima: &[Option<f64>],
    layout_optima: &BTreeMap<String, Vec<Option<f64>>>,
    bound_km: f64,
) {
    let names = data.layout_names();
    let first = data.layouts.values().next();
    let _ = writeln!(
        md,
        "## 5. The threat layout\n\n\
         The paper does not publish its threat coordinates. {} random layouts \
         (`docs/data/layouts/`, written by `iaca study layouts`: 8 peaks and 8 wind-shear \
         cylinders drawn uniformly over the area, peak heights 2–5.5 km and spreads 6–9 km, \
         cylinder radii 3–7 km and tops 3–4 km, bracketing the shipped layout's values; a \
         draw is kept if the file is valid, the start, the goal and their neighbours are \
         free and a path exists at 45°, and nothing else) on the paper's set-up{}. Gain on \
         the mean and, in brackets, the former IACA / IACA mean km:\n",
        names.len(),
        first.map_or(String::new(), |f| format!(
            ", {} runs per algorithm and point (seeds {}..={})",
            f.runs,
            f.seed,
            iaca::stats::last_seed(f.seed, f.runs)
        ))
    );
    let _ = write!(md, "| layout |");
    for &t in turns {
        for s in stats {
            let _ = write!(md, " {t}° `{s}` |");
        }
        let _ = write!(md, " {t}° optimum km |");
    }
    let _ = writeln!(
        md,
        "\n|---|{}",
        "---|".repeat(turns.len() * (stats.len() + 1))
    );
    layout_row(
        md,
        stats,
        turns,
        "paper.toml (shipped)",
        |s| data.table1.get(s),
        optima,
    );
    for name in &names {
        let opt = layout_optima.get(name).cloned().unwrap_or_default();
        layout_row(
            md,
            stats,
            turns,
            name,
            |s| data.layouts.get(&(name.clone(), s.to_owned())),
            &opt,
        );
    }
    let _ = writeln!(md);
    for s in stats {
        for &t in turns {
            if let Some(LayoutGains {
                lo,
                hi,
                mean,
                count,
            }) = layout_gains(data, &names, s, t)
            {
                let _ = writeln!(
                    md,
                    "- `{s}`, {t}°: gain {lo:+.2} % to {hi:+.2} % over the {count} random layouts, mean {mean:+.2} %.",
                );
            }
        }
    }
    let at_bound: Vec<&String> = names
        .iter()
        .filter(|n| {
            layout_optima.get(*n).is_some_and(|o| {
                !o.is_empty()
                    && o.iter()
                        .all(|v| v.is_some_and(|v| (v - bound_km).abs() < 1e-6))
            })
        })
        .collect();
    if !at_bound.is_empty() {
        let _ = writeln!(
            md,
            "\nThe exact optimum of {} of the {} random layouts is {bound_km:.2} km at every turn \
             limit: the grid's bound for start and goal (their octile distance, no detour at all), so \
             no threat blocks the direct route there, and the colonies' mean lengths above are \
             still well above it.",
            at_bound.len(),
            names.len()
        );
    }
    let mut empty = Vec::new();
    for n in &names {
        for s in stats {
            let Some(f) = data.layouts.get(&(n.clone(), s.clone())) else {
                continue;
            };
            for &t in turns {
                let at = [(TURN_KEY, t)];
                let none = [FORMER, IACA]
                    .iter()
                    .all(|a| f.result(&at, a).is_none_or(|r| r.mean_km.is_none()));
                if none {
                    let reached = [FORMER, IACA]
                        .iter()
                        .filter_map(|a| f.result(&at, a).and_then(|r| r.ants_reached_pct))
                        .map(|x| format!("{x:.2} %"))
                        .collect::<Vec<_>>()
                        .join(" and ");
                    empty.push(format!(
                        "{n} at {t}° `{s}`{}",
                        if reached.is_empty() {
                            String::new()
                        } else {
                            format!(
                                " (ants that reached the goal, former IACA and IACA: {reached})"
                            )
                        }
                    ));
                }
            }
        }
    }
    if !empty.is_empty() {
        let _ = writeln!(
            md,
            "\nA dash: no run of either colony found a path under that statistic: {}.",
            empty.join("; ")
        );
    }
    let _ = writeln!(
        md,
        "\n![gain per layout](figures/layouts.png)\n\n\
         *Gain on the mean per layout (the shipped layout first), one colour per turn limit.*\n"
    );
}

pub(super) fn layout_row<'a>(
    md: &mut String,
    stats: &[String],
    turns: &[f64],
    name: &str,
    file: impl Fn(&str) -> Option<&'a SweepFile>,
    opt: &[Option<f64>],
) {
    let _ = write!(md, "| {name} |");
    for (k, &t) in turns.iter().enumerate() {
        for s in stats {
            let cell = file(s).map_or_else(
                || "not run".to_owned(),
                |f| {
                    let at = [(TURN_KEY, t)];
                    let m = |alg| f.result(&at, alg).and_then(|r| r.mean_km);
                    format!(
                        "{} ({} / {})",
                        pct(mean_gain(f, &at)),
                        km(m(FORMER)),
                        km(m(IACA))
                    )
                },
            );
            let _ = write!(md, " {cell} |");
        }
        let _ = write!(md, " {} |", km(opt.get(k).copied().flatten()));
    }
    md.push('\n');
}

pub(super) fn layouts_figure(data: &StudyData, stats: &[String], turns: &[f64]) -> Figure {
    let names = data.layout_names();
    let mut cats = vec!["paper".to_owned()];
    cats.extend(
        names
            .iter()
            .map(|n| n.trim_start_matches("random-").to_owned()),
    );
    let panels = stats
        .iter()
        .map(|stat| {
            let series = turns
                .iter()
                .enumerate()
                .map(|(k, &t)| {
                    let at = [(TURN_KEY, t)];
                    let dx = (k as f64 - (turns.len() as f64 - 1.0) / 2.0) * 0.15;
                    let mut s =
                        Series::new(format!("{t}°"), turn_color(k), Stroke::Points, Vec::new());
                    // The gain on the means, with the paired gain's 95 % interval.
                    let mut add = |x: f64, f: &iaca::study::data::SweepFile| {
                        if let Some(g) = mean_gain(f, &at) {
                            s.points.push((x + dx, g));
                            if let Some(h) = f
                                .paired(&at, iaca::study::data::FORMER, iaca::study::data::IACA)
                                .and_then(|p| p.gain_ci95_pct)
                            {
                                s.whiskers.push((x + dx, g - h, g + h));
                            }
                        }
                    };
                    if let Some(f) = data.table1.get(stat) {
                        add(0.0, f);
                    }
                    for (i, n) in names.iter().enumerate() {
                        if let Some(f) = data.layouts.get(&(n.clone(), stat.clone())) {
                            add(i as f64 + 1.0, f);
                        }
                    }
                    s
                })
                .collect();
            Panel {
                title: format!("gain per layout, statistic {stat}"),
                x_label: "layout (random-N)".into(),
                y_label: "gain on the mean (%)".into(),
                series,
                rules: vec![
                    Rule {
                        label: "paper: 5.39 %".into(),
                        at: 5.39,
                        vertical: false,
                        color: GREY,
                    },
                    Rule {
                        label: "no gain".into(),
                        at: 0.0,
                        vertical: false,
                        color: INK,
                    },
                ],
                x_categories: Some(cats.clone()),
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
