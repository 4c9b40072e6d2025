//! The editing state of the views: the undo/redo history, the selected objects (one
//! primary, and the peaks and wind-shear areas Shift/Ctrl+clicked with it), the
//! pointer drag under way, the tool, and where the context menu opened. Only command
//! handlers change it; views read it and push commands.

use iaca::Scenario;

use super::edit::{self, Drag, Edit, History, Selection};

/// Editing tool of the views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    /// Select and drag.
    Select,
    /// Click to add a peak.
    AddPeak,
    /// Click to add a wind-shear area.
    AddWindShear,
}

/// What the user is editing and how.
#[derive(Debug, Clone)]
pub struct EditState {
    /// Undo/redo of scenario edits.
    pub undo: History,
    /// The selected object (the primary one: the inspector's, with the resize handle).
    pub selection: Option<Selection>,
    /// The other selected peaks and wind-shear areas (Shift/Ctrl+click), in the order
    /// they were added; empty unless `selection` is a peak or a wind-shear area.
    pub extra: Vec<Selection>,
    /// The object drag under way.
    pub drag: Option<Drag>,
    /// The editing tool.
    pub tool: Tool,
    /// Where the context menu was opened, km.
    pub context_km: Option<[f64; 2]>,
}

impl Default for EditState {
    fn default() -> Self {
        Self {
            undo: History::default(),
            selection: None,
            extra: Vec::new(),
            drag: None,
            tool: Tool::Select,
            context_km: None,
        }
    }
}

impl EditState {
    /// `edit` turned `before` into `next`: one undo step (or part of the drag under way);
    /// an added or duplicated object is selected (all the copies of a multiple
    /// duplicate), a deleted one is not.
    pub fn edited(&mut self, edit: &Edit, before: Scenario, next: &Scenario) {
        match edit {
            Edit::AddPeak(_) => self.select(Some(Selection::Peak(next.peaks.len() - 1))),
            Edit::AddWindShear(_) | Edit::Duplicate(Selection::WindShear(_)) => {
                self.select(Some(Selection::WindShear(next.wind_shears.len() - 1)));
            }
            Edit::Duplicate(Selection::Peak(_)) => {
                self.select(Some(Selection::Peak(next.peaks.len() - 1)));
            }
            Edit::DuplicateAll(sels) => {
                let (mut peak, mut shear) = (before.peaks.len(), before.wind_shears.len());
                let copies: Vec<Selection> = sels
                    .iter()
                    .filter_map(|s| match s {
                        Selection::Peak(_) => {
                            peak += 1;
                            Some(Selection::Peak(peak - 1))
                        }
                        Selection::WindShear(_) => {
                            shear += 1;
                            Some(Selection::WindShear(shear - 1))
                        }
                        Selection::Start | Selection::Goal => None,
                    })
                    .collect();
                self.select_all(&copies);
            }
            Edit::Delete(_) | Edit::DeleteAll(_) => self.select(None),
            _ => {}
        }
        self.undo.record(before, next);
    }

    /// Every selected object, the primary one first.
    pub fn selected(&self) -> Vec<Selection> {
        self.selection
            .into_iter()
            .chain(self.extra.iter().copied())
            .collect()
    }

    /// The selected peaks and wind-shear areas (what Delete and Duplicate act on).
    pub fn threats(&self) -> Vec<Selection> {
        self.selected()
            .into_iter()
            .filter(|s| s.is_threat())
            .collect()
    }

    /// The edit that deletes the selected peaks and wind-shear areas (one undo step).
    pub fn delete_edit(&self) -> Option<Edit> {
        match self.threats().as_slice() {
            [] => None,
            [one] => Some(Edit::Delete(*one)),
            all => Some(Edit::DeleteAll(all.to_vec())),
        }
    }

    /// The edit that duplicates the selected peaks and wind-shear areas (one undo step).
    pub fn duplicate_edit(&self) -> Option<Edit> {
        match self.threats().as_slice() {
            [] => None,
            [one] => Some(Edit::Duplicate(*one)),
            all => Some(Edit::DuplicateAll(all.to_vec())),
        }
    }

    /// Select `sel` alone (or nothing).
    pub fn select(&mut self, sel: Option<Selection>) {
        self.selection = sel;
        self.extra.clear();
    }

    /// Select `list`, its first object the primary one ([`edit::from_list`]).
    pub fn select_all(&mut self, list: &[Selection]) {
        (self.selection, self.extra) = edit::from_list(list);
    }

    /// Shift/Ctrl+click on `sel`: add it to the selection or take it out ([`edit::toggled`]).
    pub fn toggle(&mut self, sel: Selection) {
        (self.selection, self.extra) = edit::toggled(self.selection, &self.extra, sel);
    }

    /// The scenario to go back to from `current`, if any (the selection kept when it
    /// still exists there).
    pub fn undo(&mut self, current: &Scenario) -> Option<Scenario> {
        let prev = self.undo.undo(current)?;
        self.fix_selection(&prev);
        Some(prev)
    }

    /// The scenario to go forward to from `current`, if any.
    pub fn redo(&mut self, current: &Scenario) -> Option<Scenario> {
        let next = self.undo.redo(current)?;
        self.fix_selection(&next);
        Some(next)
    }

    /// The pointer grabbed an object of `current`: it is selected and its drag is one undo step.
    /// A grabbed object that is part of a multiple selection keeps it (the drag moves
    /// them all).
    pub fn grab(&mut self, drag: Drag, current: &Scenario) {
        (self.selection, self.extra) = edit::grabbed(self.selection, &self.extra, drag.selection);
        self.drag = Some(drag);
        self.undo.begin_drag(current);
    }

    /// The pointer let go; `current` is the scenario after the drag.
    pub fn release(&mut self, current: &Scenario) {
        self.drag = None;
        self.undo.end_drag(current);
    }

    /// Back to the Select tool with nothing selected (Esc).
    pub fn cancel_tool(&mut self) {
        self.tool = Tool::Select;
        self.select(None);
    }

    /// The context menu opened at `at_km` over `selection`.
    pub fn context_menu(&mut self, at_km: Option<[f64; 2]>, selection: Option<Selection>) {
        self.context_km = at_km;
        if at_km.is_some() {
            match selection {
                Some(sel) => {
                    (self.selection, self.extra) = edit::grabbed(self.selection, &self.extra, sel);
                }
                None => self.select(None),
            }
        }
    }

    /// Another scenario was opened: nothing to undo, nothing selected.
    pub fn opened(&mut self) {
        self.undo.clear();
        self.select(None);
        self.drag = None;
    }

    fn fix_selection(&mut self, s: &Scenario) {
        self.selection = match self.selection {
            Some(Selection::Peak(i)) if i >= s.peaks.len() => None,
            Some(Selection::WindShear(i)) if i >= s.wind_shears.len() => None,
            other => other,
        };
        let fits = |sel: &Selection| match *sel {
            Selection::Peak(i) => i < s.peaks.len(),
            Selection::WindShear(i) => i < s.wind_shears.len(),
            Selection::Start | Selection::Goal => true,
        };
        self.extra.retain(fits);
        if self.selection.is_none() && !self.extra.is_empty() {
            self.selection = Some(self.extra.remove(0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::edit;
    use super::*;
    use crate::edit::DragKind;
    use iaca::scenario::Peak;

    fn peak() -> Peak {
        Peak {
            center_km: [30.0, 30.0],
            height_km: 2.0,
            spread_km: [5.0, 5.0],
        }
    }

    /// Apply `e` to `s` as the handler does; returns the new scenario.
    fn apply(st: &mut EditState, s: &Scenario, e: Edit) -> Scenario {
        let next = edit::apply(s, &e).expect("a valid edit");
        st.edited(&e, s.clone(), &next);
        next
    }

    #[test]
    fn adding_selects_the_new_object_and_deleting_clears_the_selection() {
        let mut st = EditState::default();
        let s0 = Scenario::paper();
        let s1 = apply(&mut st, &s0, Edit::AddPeak(peak()));
        assert_eq!(st.selection, Some(Selection::Peak(s0.peaks.len())));
        let sel = st.selection.expect("selected");
        let s2 = apply(&mut st, &s1, Edit::Delete(sel));
        assert_eq!(st.selection, None);
        assert_eq!(s2.peaks, s0.peaks);
        assert_eq!(st.undo.undo_len(), 2);
    }

    #[test]
    fn undo_and_redo_walk_the_history_and_drop_a_stale_selection() {
        let mut st = EditState::default();
        let s0 = Scenario::paper();
        let s1 = apply(&mut st, &s0, Edit::AddPeak(peak()));
        assert!(st.selection.is_some());
        let back = st.undo(&s1).expect("one step back");
        assert_eq!(back, s0);
        assert_eq!(st.selection, None, "the added peak is gone");
        assert_eq!((st.undo.undo_len(), st.undo.redo_len()), (0, 1));
        assert_eq!(st.undo(&back), None, "nothing more to undo");
        let fwd = st.redo(&back).expect("one step forward");
        assert_eq!(fwd, s1);
        assert_eq!(st.redo(&fwd), None);
    }

    #[test]
    fn a_grab_selects_and_its_whole_drag_is_one_undo_step() {
        let mut st = EditState::default();
        let s0 = Scenario::paper();
        st.grab(
            Drag {
                selection: Selection::Peak(1),
                kind: DragKind::Resize,
            },
            &s0,
        );
        assert_eq!(st.selection, Some(Selection::Peak(1)));
        let mut s = s0.clone();
        for x in [20.0, 21.0, 22.0] {
            s = apply(&mut st, &s, Edit::Move(Selection::Peak(1), [x, 40.0]));
        }
        assert_eq!(st.undo.undo_len(), 0, "recorded when the drag ends");
        st.release(&s);
        assert_eq!(st.drag, None);
        assert_eq!(st.undo.undo_len(), 1);
        assert_eq!(st.undo(&s), Some(s0));
    }

    #[test]
    fn esc_and_the_context_menu() {
        let mut st = EditState {
            tool: Tool::AddPeak,
            selection: Some(Selection::Goal),
            ..EditState::default()
        };
        st.cancel_tool();
        assert_eq!((st.tool, st.selection), (Tool::Select, None));
        st.context_menu(Some([1.0, 2.0]), Some(Selection::Start));
        assert_eq!(st.selection, Some(Selection::Start));
        st.context_menu(None, Some(Selection::Goal));
        assert_eq!(
            (st.context_km, st.selection),
            (None, Some(Selection::Start)),
            "over no ground the selection stays"
        );
    }
}
