//! Scenario editing: the edit operations the mouse and the inspector perform,
//! validated like the scenario file, with an undo/redo history in which a whole
//! drag is one step.

use iaca::scenario::{Peak, WindShear};
use iaca::{Invalid, Scenario, World};

/// What can be selected and edited.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// `peak[i]`.
    Peak(usize),
    /// `wind_shear[i]`.
    WindShear(usize),
    /// The mission start.
    Start,
    /// The mission goal.
    Goal,
}

impl Selection {
    /// Human name, counted from 1 as a reader counts the file's `[[peak]]` entries
    /// (`Peak 3` is the third).
    pub fn name(self) -> String {
        match self {
            Self::Peak(i) => format!("Peak {}", i + 1),
            Self::WindShear(i) => format!("Wind-shear area {}", i + 1),
            Self::Start => "Start".into(),
            Self::Goal => "Goal".into(),
        }
    }
}

/// The inspector's label of each field of a peak and a wind-shear area, by its table
/// and key in the file: the inspector's rows and the app's messages about an edit both
/// read it (the command line keeps the file's keys).
pub const FIELD_LABELS: [(&str, &str, &str); 7] = [
    ("peak", "center_km", "centre"),
    ("peak", "height_km", "height h"),
    ("peak", "spread_km", "spread"),
    ("wind_shear", "center_km", "centre"),
    ("wind_shear", "radius_km", "radius"),
    ("wind_shear", "height_km", "top height"),
    ("wind_shear", "velocity_km_h", "drift"),
];

/// The inspector's label of `key` of `table` (`wind_shear`, `height_km` → `top
/// height`); the key itself where the table has none.
pub fn field_label(table: &str, key: &'static str) -> &'static str {
    FIELD_LABELS
        .iter()
        .find(|(t, k, _)| *t == table && *k == key)
        .map_or(key, |(_, _, l)| l)
}

/// A refused value as the app says it: the object and field named as the inspector
/// names them (`Wind-shear area 9 · top height = -1.0: must be in [0.0, 1000.0]`), the
/// value and the reason (with the allowed range) as the file's message has them; a key
/// of no object keeps the file's message.
pub fn refusal(err: &Invalid) -> String {
    use iaca::error::KeySeg;
    if let [KeySeg::Key(t), KeySeg::Index(i), KeySeg::Key(k)] = err.key.0.as_slice() {
        let object = match *t {
            "peak" => Some(Selection::Peak(*i)),
            "wind_shear" => Some(Selection::WindShear(*i)),
            _ => None,
        };
        if let Some(o) = object {
            let label = field_label(t, k);
            return format!("{} · {label} = {}: {}", o.name(), err.value, err.reason);
        }
    }
    err.to_string()
}

/// One edit of the scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit {
    /// Move a selectable object's centre to a ground point (km).
    Move(Selection, [f64; 2]),
    /// Scale a peak's spread or a cylinder's radius by a factor. The mouse sends
    /// rounded [`Edit::SetPeak`] / [`Edit::SetWindShear`] instead; kept for the property tests.
    Scale(Selection, f64),
    /// Set a peak's or a cylinder's height (km).
    SetHeight(Selection, f64),
    /// Replace a peak.
    SetPeak(usize, Peak),
    /// Replace a wind-shear area.
    SetWindShear(usize, WindShear),
    /// Add a peak.
    AddPeak(Peak),
    /// Add a wind-shear area.
    AddWindShear(WindShear),
    /// Remove a peak or a wind-shear area.
    Delete(Selection),
    /// Set keys of the typed table (a sweep point loaded from the Experiments workspace,
    /// a field of the scenario properties).
    SetKeys(Vec<(iaca::Key, f64)>),
    /// Set the grid's nodes `[nx, ny]` (`space.grid`).
    SetGrid([u32; 2]),
    /// Set the ground extent `[X, Y]`, km (`space.extent_km`).
    SetExtent([f64; 2]),
    /// Rename the scenario (`name`).
    SetName(String),
    /// Add a copy of a peak or a wind-shear area beside it ([`duplicate_offset_km`]).
    Duplicate(Selection),
    /// Move several objects' centres at once (km): a drag of a multiple selection.
    MoveAll(Vec<(Selection, [f64; 2])>),
    /// Remove several peaks and wind-shear areas at once (indices before the edit).
    DeleteAll(Vec<Selection>),
    /// Add a copy of each of several peaks and wind-shear areas, as [`Edit::Duplicate`]
    /// does for one (the copies appended in the order given).
    DuplicateAll(Vec<Selection>),
}

impl Selection {
    /// Whether it is a peak or a wind-shear area (what can be selected with others,
    /// deleted and duplicated).
    pub fn is_threat(self) -> bool {
        matches!(self, Self::Peak(_) | Self::WindShear(_))
    }
}

/// The selection after a Shift/Ctrl+click on `sel`, from `primary` and the `extra`
/// objects selected with it: a peak or wind-shear area is added, or removed when it was
/// selected (the next one then becomes the primary); the start or the goal is selected
/// alone.
pub fn toggled(
    primary: Option<Selection>,
    extra: &[Selection],
    sel: Selection,
) -> (Option<Selection>, Vec<Selection>) {
    match primary {
        _ if !sel.is_threat() => (Some(sel), Vec::new()),
        Some(p) if p == sel => {
            let mut rest = extra.to_vec();
            let next = (!rest.is_empty()).then(|| rest.remove(0));
            (next, rest)
        }
        Some(p) if p.is_threat() => {
            let mut rest = extra.to_vec();
            if let Some(k) = rest.iter().position(|&e| e == sel) {
                rest.remove(k);
            } else {
                rest.push(sel);
            }
            (Some(p), rest)
        }
        _ => (Some(sel), Vec::new()),
    }
}

/// The selection after the pointer grabbed (or right-clicked) `sel`: unchanged when
/// `sel` is part of it, else `sel` alone.
pub fn grabbed(
    primary: Option<Selection>,
    extra: &[Selection],
    sel: Selection,
) -> (Option<Selection>, Vec<Selection>) {
    if primary == Some(sel) || extra.contains(&sel) {
        (primary, extra.to_vec())
    } else {
        (Some(sel), Vec::new())
    }
}

/// The selection `list` as a primary object and the others: the first is the primary;
/// the others are kept only when all are peaks or wind-shear areas.
pub fn from_list(list: &[Selection]) -> (Option<Selection>, Vec<Selection>) {
    match list.split_first() {
        None => (None, Vec::new()),
        Some((first, rest)) if first.is_threat() && rest.iter().all(|s| s.is_threat()) => {
            let mut extra: Vec<Selection> = Vec::new();
            for &s in rest {
                if s != *first && !extra.contains(&s) {
                    extra.push(s);
                }
            }
            (Some(*first), extra)
        }
        Some((first, _)) => (Some(*first), Vec::new()),
    }
}

/// Round a moved object's coordinate to a micrometre: the offset of a multiple drag
/// kept exact while float noise (`60.590000000000003`) is dropped.
pub fn tidy_fine(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// How far a duplicate lies from its original, km: its own size (the larger spread of a
/// peak, the diameter of a cylinder), so the two do not cover each other; towards the
/// map's inside on an axis where the original is near the edge.
pub fn duplicate_offset_km(size_km: f64, center_km: [f64; 2], extent_km: [f64; 2]) -> [f64; 2] {
    let d = size_km.max(1.0);
    [0, 1].map(|a| {
        if center_km[a] + d <= extent_km[a] {
            d
        } else {
            -d
        }
    })
}

/// Apply `edit` to a copy of `scenario` and validate the result exactly as a file would be
/// (ranges, then start/goal not blocked). The original is untouched on error.
pub fn apply(scenario: &Scenario, edit: &Edit) -> Result<Scenario, Invalid> {
    apply_with_world(scenario, edit).map(|(s, _)| s)
}

/// Like [`apply`], also returning the edited scenario's world (built once, as the last check).
pub fn apply_with_world(scenario: &Scenario, edit: &Edit) -> Result<(Scenario, World), Invalid> {
    let s = edited(scenario, edit)?;
    let world = s.world()?;
    Ok((s, world))
}

/// Like [`apply`] without building the world: the same refusals at the cost of two nodes
/// ([`World::check_endpoints`]), for a large grid whose world then builds off the UI thread.
pub fn apply_checked(scenario: &Scenario, edit: &Edit) -> Result<Scenario, Invalid> {
    let s = edited(scenario, edit)?;
    s.validate()?;
    World::check_endpoints(&s)?;
    Ok(s)
}

/// `scenario` with `edit` applied (each key set checked against its own range).
fn edited(scenario: &Scenario, edit: &Edit) -> Result<Scenario, Invalid> {
    let mut s = scenario.clone();
    let missing = |what: Selection| Invalid {
        key: iaca::KeyPath::keys(&["selection"]),
        value: what.name(),
        reason: "no longer exists".into(),
    };
    match edit {
        Edit::Move(sel, p) => match *sel {
            Selection::Peak(i) => s.peaks.get_mut(i).ok_or_else(|| missing(*sel))?.center_km = *p,
            Selection::WindShear(i) => {
                s.wind_shears
                    .get_mut(i)
                    .ok_or_else(|| missing(*sel))?
                    .center_km = *p
            }
            Selection::Start => s.mission.start_km = *p,
            Selection::Goal => s.mission.goal_km = *p,
        },
        Edit::Scale(sel, f) => match *sel {
            Selection::Peak(i) => {
                let p = s.peaks.get_mut(i).ok_or_else(|| missing(*sel))?;
                p.spread_km = p.spread_km.map(|v| v * f);
            }
            Selection::WindShear(i) => {
                s.wind_shears
                    .get_mut(i)
                    .ok_or_else(|| missing(*sel))?
                    .radius_km *= f
            }
            Selection::Start | Selection::Goal => {}
        },
        Edit::SetHeight(sel, h) => match *sel {
            Selection::Peak(i) => s.peaks.get_mut(i).ok_or_else(|| missing(*sel))?.height_km = *h,
            Selection::WindShear(i) => {
                s.wind_shears
                    .get_mut(i)
                    .ok_or_else(|| missing(*sel))?
                    .height_km = *h
            }
            Selection::Start | Selection::Goal => {}
        },
        Edit::SetPeak(i, p) => {
            *s.peaks
                .get_mut(*i)
                .ok_or_else(|| missing(Selection::Peak(*i)))? = p.clone()
        }
        Edit::SetWindShear(i, w) => {
            *s.wind_shears
                .get_mut(*i)
                .ok_or_else(|| missing(Selection::WindShear(*i)))? = w.clone();
        }
        Edit::AddPeak(p) => s.peaks.push(p.clone()),
        Edit::AddWindShear(w) => s.wind_shears.push(w.clone()),
        Edit::Delete(sel) => match *sel {
            Selection::Peak(i) if i < s.peaks.len() => {
                s.peaks.remove(i);
            }
            Selection::WindShear(i) if i < s.wind_shears.len() => {
                s.wind_shears.remove(i);
            }
            _ => return Err(missing(*sel)),
        },
        Edit::SetKeys(set) => {
            for &(k, v) in set {
                k.set(&mut s, v)?;
            }
        }
        Edit::SetGrid(grid) => s.space.grid = *grid,
        Edit::SetExtent(extent) => s.space.extent_km = *extent,
        Edit::SetName(name) => s.name.clone_from(name),
        Edit::Duplicate(sel) => {
            let extent = s.space.extent_km;
            match *sel {
                Selection::Peak(i) => {
                    let mut p = s.peaks.get(i).ok_or_else(|| missing(*sel))?.clone();
                    let size = p.spread_km[0].max(p.spread_km[1]);
                    let d = duplicate_offset_km(size, p.center_km, extent);
                    p.center_km = [0, 1].map(|a| p.center_km[a] + d[a]);
                    s.peaks.push(p);
                }
                Selection::WindShear(i) => {
                    let mut w = s.wind_shears.get(i).ok_or_else(|| missing(*sel))?.clone();
                    let d = duplicate_offset_km(2.0 * w.radius_km, w.center_km, extent);
                    w.center_km = [0, 1].map(|a| w.center_km[a] + d[a]);
                    s.wind_shears.push(w);
                }
                Selection::Start | Selection::Goal => return Err(missing(*sel)),
            }
        }
        Edit::MoveAll(moves) => {
            for &(sel, p) in moves {
                s = edited(&s, &Edit::Move(sel, p))?;
            }
        }
        Edit::DeleteAll(sels) => {
            let mut peaks: Vec<usize> = Vec::new();
            let mut shears: Vec<usize> = Vec::new();
            for &sel in sels {
                match sel {
                    Selection::Peak(i) if i < s.peaks.len() => peaks.push(i),
                    Selection::WindShear(i) if i < s.wind_shears.len() => shears.push(i),
                    _ => return Err(missing(sel)),
                }
            }
            for list in [&mut peaks, &mut shears] {
                list.sort_unstable_by(|a, b| b.cmp(a));
                list.dedup();
            }
            for i in peaks {
                s.peaks.remove(i);
            }
            for i in shears {
                s.wind_shears.remove(i);
            }
        }
        Edit::DuplicateAll(sels) => {
            let original = s.clone();
            for &sel in sels {
                let copy = edited(&original, &Edit::Duplicate(sel))?;
                match sel {
                    Selection::Peak(_) => s.peaks.extend(copy.peaks.last().cloned()),
                    Selection::WindShear(_) => {
                        s.wind_shears.extend(copy.wind_shears.last().cloned());
                    }
                    Selection::Start | Selection::Goal => return Err(missing(sel)),
                }
            }
        }
    }
    Ok(s)
}

/// Undo/redo over whole scenarios (a scenario is a few hundred bytes).
#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Scenario>,
    redo: Vec<Scenario>,
    /// The scenario before the current drag began, if a drag is under way.
    drag_start: Option<Scenario>,
}

/// Undo steps kept.
pub const MAX_UNDO: usize = 500;

impl History {
    /// Record that `before` was replaced by `after` (one undo step, none if equal).
    pub fn record(&mut self, before: Scenario, after: &Scenario) {
        if self.drag_start.is_some() || before == *after {
            return; // a drag is recorded once, when it ends
        }
        self.push(before);
    }

    fn push(&mut self, before: Scenario) {
        self.undo.push(before);
        if self.undo.len() > MAX_UNDO {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// A drag begins on `current`: the whole drag becomes one undo step.
    pub fn begin_drag(&mut self, current: &Scenario) {
        if self.drag_start.is_none() {
            self.drag_start = Some(current.clone());
        }
    }

    /// The drag ended; `current` is the scenario after it.
    pub fn end_drag(&mut self, current: &Scenario) {
        if let Some(start) = self.drag_start.take()
            && start != *current
        {
            self.push(start);
        }
    }

    /// The scenario to go back to, given the current one.
    pub fn undo(&mut self, current: &Scenario) -> Option<Scenario> {
        self.end_drag(current);
        let prev = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(prev)
    }

    /// The scenario to go forward to, given the current one.
    pub fn redo(&mut self, current: &Scenario) -> Option<Scenario> {
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(next)
    }

    /// Steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// Steps that can be redone.
    pub fn redo_len(&self) -> usize {
        self.redo.len()
    }

    /// Forget everything (a new file was opened).
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}
/// What a drag under way changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DragKind {
    /// Move the centre; `offset` = centre − grab point.
    Move {
        /// Centre minus the point where the drag began, km.
        offset_km: [f64; 2],
    },
    /// Resize by the handle on the rim.
    Resize,
    /// Set a wind-shear cell's drift by its velocity arrow's tip.
    Drift,
}

/// A drag of an object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// The object.
    pub selection: Selection,
    /// Move or resize.
    pub kind: DragKind,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selections_are_named_from_one() {
        assert_eq!(Selection::Peak(0).name(), "Peak 1");
        assert_eq!(Selection::WindShear(7).name(), "Wind-shear area 8");
        assert_eq!(Selection::Goal.name(), "Goal");
    }
    use proptest::prelude::*;

    fn edit_strategy() -> impl Strategy<Value = Edit> {
        let sel = prop_oneof![
            (0usize..10).prop_map(Selection::Peak),
            (0usize..10).prop_map(Selection::WindShear),
            Just(Selection::Start),
            Just(Selection::Goal),
        ];
        let point = (0.0f64..100.0, 0.0f64..100.0).prop_map(|(x, y)| [x, y]);
        prop_oneof![
            (sel.clone(), point.clone()).prop_map(|(s, p)| Edit::Move(s, p)),
            (sel.clone(), 0.5f64..2.0).prop_map(|(s, f)| Edit::Scale(s, f)),
            (sel.clone(), 0.0f64..6.0).prop_map(|(s, h)| Edit::SetHeight(s, h)),
            (point.clone(), 0.5f64..5.0, 2.0f64..10.0).prop_map(|(c, h, sp)| Edit::AddPeak(Peak {
                center_km: c,
                height_km: h,
                spread_km: [sp, sp]
            })),
            (point, 1.0f64..8.0, 1.0f64..4.0).prop_map(|(c, r, h)| Edit::AddWindShear(WindShear {
                center_km: c,
                radius_km: r,
                height_km: h,
                velocity_km_h: [0.0, 0.0],
            })),
            sel.prop_map(Edit::Delete),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
        #[test]
        fn undo_all_restores_the_original(edits in prop::collection::vec(edit_strategy(), 1..30), drags in prop::collection::vec(any::<bool>(), 30)) {
            let original = Scenario::paper();
            let mut current = original.clone();
            let mut history = History::default();
            let mut states = vec![current.clone()];
            for (k, e) in edits.iter().enumerate() {
                // Some edits are the body of a drag: begin, several moves, end = one step.
                let drag = drags[k];
                if drag { history.begin_drag(&current); }
                if let Ok(next) = apply(&current, e) {
                    history.record(current.clone(), &next);
                    current = next;
                    if drag && let Ok(again) = apply(&current, e) { current = again; }
                }
                if drag { history.end_drag(&current); }
                if states.last() != Some(&current) { states.push(current.clone()); }
            }
            prop_assert_eq!(history.undo_len(), states.len() - 1);
            // Undo everything: each step restores the exact previous scenario.
            for expected in states.iter().rev().skip(1) {
                current = history.undo(&current).expect("an undo step");
                prop_assert_eq!(&current, expected);
            }
            prop_assert_eq!(&current, &original);
            prop_assert!(history.undo(&current).is_none());
            // Redo everything: back to the last state.
            for expected in states.iter().skip(1) {
                current = history.redo(&current).expect("a redo step");
                prop_assert_eq!(&current, expected);
            }
        }
    }

    #[test]
    fn an_invalid_edit_is_refused_with_the_file_message() {
        let s = Scenario::paper();
        // wind_shear[1] covers (58, 44): the goal cannot go there.
        let e = apply(&s, &Edit::Move(Selection::Goal, [58.0, 44.0])).expect_err("blocked goal");
        assert!(
            e.to_string().contains("the goal node (29, 22) is blocked"),
            "{e}"
        );
        let e = apply(&s, &Edit::SetHeight(Selection::WindShear(0), -1.0))
            .expect_err("negative height");
        assert_eq!(
            e.to_string(),
            "`wind_shear[0].height_km` = -1.0: must be in [0.0, 1000.0]"
        );
    }

    #[test]
    fn a_drag_is_one_undo_step() {
        let s0 = Scenario::paper();
        let mut h = History::default();
        h.begin_drag(&s0);
        let mut cur = s0.clone();
        for x in [30.0, 31.0, 32.0, 33.0] {
            let next = apply(&cur, &Edit::Move(Selection::Peak(3), [x, 70.0])).expect("move");
            h.record(cur.clone(), &next);
            cur = next;
        }
        h.end_drag(&cur);
        assert_eq!(h.undo_len(), 1);
        assert_eq!(h.undo(&cur), Some(s0));
    }

    #[test]
    fn at_least_a_hundred_steps() {
        let mut h = History::default();
        let mut cur = Scenario::paper();
        for k in 0..150 {
            let next = apply(
                &cur,
                &Edit::Move(Selection::Peak(0), [10.0 + f64::from(k) * 0.01, 34.1]),
            )
            .expect("move");
            h.record(cur.clone(), &next);
            cur = next;
        }
        let mut n = 0;
        while let Some(prev) = h.undo(&cur) {
            cur = prev;
            n += 1;
        }
        assert_eq!(n, 150);
        assert_eq!(cur, Scenario::paper());
    }
}
