//! Saving keeps the file the user wrote: an edited scenario is written over the
//! text it came from with `toml_edit`, so comments, key order and layout stay and
//! only the values that changed are rewritten (short arrays on one line).
//!
//! The diff is taken between two serialisations of the same schema (the scenario
//! as opened and as edited), so defaulted keys that did not change are not added,
//! and a value written differently by hand (`[50,50]`, `1e2`) is left alone unless
//! its value changed. Arrays of tables (`[[peak]]`, `[[wind_shear]]`) are matched
//! by position: a removed entry shifts the later ones up, and an added one is
//! written right after the last entry of its kind.

use toml_edit::{DocumentMut, Item, Table, Value};

use crate::scenario::Scenario;

impl Scenario {
    /// This scenario as TOML written over `original`, the text it was read from.
    /// Falls back to [`Scenario::to_toml_string`] when `original` is not a valid scenario.
    ///
    /// ```
    /// let original = "# my map\nname = \"x\"   # keep me\n".to_owned()
    ///     + &iaca::scenario::PAPER_TOML.replace("name = \"paper\"\n", "");
    /// let mut s = iaca::Scenario::from_toml_str(&original, "x.toml").unwrap();
    /// s.aircraft.max_turn_deg = 60.0;
    /// let text = s.to_toml_over(&original);
    /// assert!(text.starts_with("# my map\nname = \"x\"   # keep me\n"));
    /// assert!(text.contains("max_turn_deg = 60.0\n"));
    /// assert_eq!(iaca::Scenario::from_toml_str(&text, "x.toml").unwrap(), s);
    /// ```
    pub fn to_toml_over(&self, original: &str) -> String {
        // The schema alone: a `[terrain] dem` is not read again (see `read_back`).
        let (Ok(mut doc), Some(before)) = (
            original.parse::<DocumentMut>(),
            Scenario::parse_schema(original),
        ) else {
            return self.to_toml_string();
        };
        let (Some(old), Some(new)) = (plain(&before), plain(self)) else {
            return self.to_toml_string();
        };
        merge(doc.as_table_mut(), old.as_table(), new.as_table());
        let text = doc.to_string();
        // Never write what would not read back as this scenario.
        match Scenario::parse_schema(&text) {
            Some(mut back) => {
                // The same `[terrain]` reads the same DEM: this scenario's, already read.
                if let (Some(b), Some(t)) = (&mut back.space.terrain, &self.space.terrain)
                    && b.dem == t.dem
                    && b.dem_fill == t.dem_fill
                {
                    b.loaded = t.loaded.clone();
                }
                if back == *self {
                    text
                } else {
                    self.to_toml_string()
                }
            }
            None => self.to_toml_string(),
        }
    }
}

/// The scenario serialised compactly (arrays inline), as a document.
fn plain(s: &Scenario) -> Option<DocumentMut> {
    toml::to_string(s).ok()?.parse().ok()
}

/// A value's text without its surrounding whitespace and comments.
fn bare(v: &Value) -> String {
    v.clone().decorated("", "").to_string()
}

/// Make `target` (the user's table) hold `new`'s values where they differ from `old`'s.
fn merge(target: &mut Table, old: &Table, new: &Table) {
    let empty = Table::new();
    // A key the edit removed (an optional table such as `[geo]`): both sides are
    // serialisations of the schema, so one missing from `new` only was removed.
    for (key, _) in old.iter() {
        if !new.contains_key(key) {
            target.remove(key);
        }
    }
    for (key, new_item) in new.iter() {
        let old_item = old.get(key);
        match new_item {
            Item::Value(nv) => {
                if let Some(Item::Value(ov)) = old_item
                    && bare(ov) == bare(nv)
                {
                    continue;
                }
                let is_empty_array = nv.as_array().is_some_and(|a| a.is_empty());
                if is_empty_array && matches!(target.get(key), Some(Item::ArrayOfTables(_))) {
                    // Every `[[peak]]` removed.
                    target.remove(key);
                    continue;
                }
                let mut v = nv.clone().decorated(" ", "");
                if let Some(Item::Value(tv)) = target.get(key) {
                    *v.decor_mut() = tv.decor().clone();
                }
                target[key] = Item::Value(v);
            }
            Item::Table(nt) => {
                let ot = old_item.and_then(Item::as_table).unwrap_or(&empty);
                let created = !target.get(key).is_some_and(Item::is_table);
                if created {
                    target[key] = Item::Table(Table::new());
                }
                if let Some(tt) = target.get_mut(key).and_then(Item::as_table_mut) {
                    merge(tt, ot, nt);
                    if created && tt.is_empty() {
                        // Only defaults that did not change: leave the table out.
                        target.remove(key);
                    }
                }
            }
            Item::ArrayOfTables(na) => {
                if !target.get(key).is_some_and(Item::is_array_of_tables) {
                    target[key] = Item::ArrayOfTables(toml_edit::ArrayOfTables::new());
                }
                let oa = old_item.and_then(Item::as_array_of_tables);
                if let Some(ta) = target.get_mut(key).and_then(Item::as_array_of_tables_mut) {
                    for (i, nt) in na.iter().enumerate() {
                        let ot = oa.and_then(|a| a.get(i)).unwrap_or(&empty);
                        match ta.get_mut(i) {
                            Some(tt) => merge(tt, ot, nt),
                            None => {
                                // No position of its own (the one it had in the plain
                                // serialisation means nothing here): written right after
                                // the entry before it, so each kind stays together.
                                let mut added = nt.clone();
                                added.set_position(None);
                                ta.push(added);
                            }
                        }
                    }
                    while ta.len() > na.len() {
                        ta.remove(ta.len() - 1);
                    }
                }
            }
            Item::None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HAND_WRITTEN: &str = r#"# Valley run, checked by hand.
name = "valley"

[space]
extent_km = [40.0, 30.0]   # X, Y
ceiling_km = 4.0
grid = [40,30]

[mission]
# take-off strip
start_km = [2.0, 2.0]
goal_km = [36.0, 26.0]

[aircraft]
clearance_km = 0.3
max_turn_deg = 45.0
max_climb_deg = 15.0
max_dive_deg = 20.0
max_range_km = 250.0

[[peak]]   # the big one
center_km = [20.0, 15.0]
height_km = 2.5
spread_km = [5.0, 4.0]

[[peak]]
center_km = [10.0, 25.0]
height_km = 1.0
spread_km = [3.0, 3.0]
"#;

    #[test]
    fn an_edit_rewrites_only_the_changed_value() {
        let mut s = Scenario::from_toml_str(HAND_WRITTEN, "v.toml").expect("valid");
        s.peaks[0].center_km = [21.5, 15.0];
        s.aircraft.max_turn_deg = 60.0;
        let text = s.to_toml_over(HAND_WRITTEN);
        let expected = HAND_WRITTEN
            .replace("center_km = [20.0, 15.0]", "center_km = [21.5, 15.0]")
            .replace("max_turn_deg = 45.0", "max_turn_deg = 60.0");
        assert_eq!(text, expected);
    }

    #[test]
    fn added_and_removed_entries() {
        let mut s = Scenario::from_toml_str(HAND_WRITTEN, "v.toml").expect("valid");
        s.peaks.pop();
        s.wind_shears.push(crate::scenario::WindShear {
            center_km: [30.0, 10.0],
            radius_km: 2.0,
            height_km: 3.0,
            velocity_km_h: [0.0, 0.0],
        });
        let text = s.to_toml_over(HAND_WRITTEN);
        assert!(
            text.starts_with("# Valley run, checked by hand.\n"),
            "{text}"
        );
        assert!(text.contains("[[peak]]   # the big one\n"), "{text}");
        assert!(!text.contains("center_km = [10.0, 25.0]"), "{text}");
        assert!(
            text.contains("[[wind_shear]]\ncenter_km = [30.0, 10.0]\n"),
            "{text}"
        );
        assert_eq!(Scenario::from_toml_str(&text, "v.toml").expect("valid"), s);
        s.peaks.clear();
        let text = s.to_toml_over(HAND_WRITTEN);
        assert!(!text.contains("[[peak]]"), "{text}");
        assert_eq!(Scenario::from_toml_str(&text, "v.toml").expect("valid"), s);
    }

    /// The table headers of `text`, in order.
    fn headers(text: &str) -> Vec<&str> {
        text.lines()
            .filter(|l| l.starts_with('['))
            .map(|l| l.split_whitespace().next().unwrap_or(l))
            .collect()
    }

    #[test]
    fn new_entries_go_after_the_last_of_their_kind() {
        let original = crate::scenario::PAPER_TOML;
        let mut s = Scenario::from_toml_str(original, "paper.toml").expect("valid");
        let before = headers(original);
        s.peaks.push(crate::scenario::Peak {
            center_km: [12.5, 87.5],
            height_km: 1.5,
            spread_km: [4.0, 4.0],
        });
        s.wind_shears.push(crate::scenario::WindShear {
            center_km: [87.5, 12.5],
            radius_km: 3.0,
            height_km: 2.0,
            velocity_km_h: [0.0, 0.0],
        });
        let text = s.to_toml_over(original);
        assert_eq!(
            Scenario::from_toml_str(&text, "paper.toml").expect("valid"),
            s
        );
        // One more of each, right after the last entry of its kind: each kind together.
        let mut expected = before.clone();
        let last = |kind: &str, h: &[&str]| h.iter().rposition(|&x| x == kind).expect(kind);
        expected.insert(last("[[peak]]", &before) + 1, "[[peak]]");
        let at = last("[[wind_shear]]", &expected) + 1;
        expected.insert(at, "[[wind_shear]]");
        assert_eq!(headers(&text), expected, "{text}");
        let new_peak = text.find("center_km = [12.5, 87.5]").expect("the new peak");
        let first_shear = text.find("[[wind_shear]]").expect("a wind shear");
        assert!(new_peak < first_shear, "{text}");
        let new_shear = text.find("center_km = [87.5, 12.5]").expect("the new area");
        assert!(
            new_shear < text.find("[colony]").expect("[colony]"),
            "{text}"
        );
        // And a second save over the saved text adds after the new ones.
        s.peaks.push(crate::scenario::Peak {
            center_km: [50.0, 95.0],
            height_km: 1.0,
            spread_km: [3.0, 3.0],
        });
        let again = s.to_toml_over(&text);
        let third = again
            .find("center_km = [50.0, 95.0]")
            .expect("the third peak");
        assert!(
            again
                .find("center_km = [12.5, 87.5]")
                .expect("the new peak")
                < third
                && third < again.find("[[wind_shear]]").expect("a wind shear"),
            "{again}"
        );
    }

    #[test]
    fn an_unchanged_scenario_is_written_back_byte_for_byte() {
        let s = Scenario::from_toml_str(HAND_WRITTEN, "v.toml").expect("valid");
        assert_eq!(s.to_toml_over(HAND_WRITTEN), HAND_WRITTEN);
    }

    #[test]
    fn a_defaulted_key_appears_only_when_it_changes() {
        let mut s = Scenario::from_toml_str(HAND_WRITTEN, "v.toml").expect("valid");
        s.colony.alpha = 1.0;
        let text = s.to_toml_over(HAND_WRITTEN);
        assert!(text.contains("[colony]\nalpha = 1.0\n"), "{text}");
        assert!(!text.contains("beta"), "{text}");
        assert_eq!(Scenario::from_toml_str(&text, "v.toml").expect("valid"), s);
    }
}
