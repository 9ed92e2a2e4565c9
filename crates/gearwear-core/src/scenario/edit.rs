//! Editing and checking a scenario: one value set by its dotted key (the command line's
//! `--set`, Python's `with_values`, the URL links) and every rule checked at once, both over
//! the field table (`fields`) and the train's stages (`train`).

use super::definition::*;
use crate::error::{Problem, ScenarioError};

impl Scenario {
    /// Sets one value by its dotted path (e.g. `gear.module = 0.004`), with the value parsed as
    /// TOML (so `19`, `3.2e-3`, `"plane_strain"` and bare words `plane_strain` all work).
    /// The key must be one of the field table ([`super::fields::FIELDS`]) or `name` / `source`, or a
    /// key of a later stage of a train, `stages[k].…` (k from 0, the second stage; the keys of
    /// a `[[stages]]` table, e.g. `stages[0].gear.teeth_pinion`, `stages[0].shaft_stiffness`).
    pub fn set(&mut self, path: &str, value: &str) -> Result<(), ScenarioError> {
        if let Some(rest) = path.strip_prefix("stages[") {
            return self.set_stage_value(path, rest, value);
        }
        let unknown = || {
            ScenarioError::UnknownKey(
                path.to_string(),
                nearest_key(
                    path,
                    super::fields::FIELDS
                        .iter()
                        .map(|f| f.key.to_string())
                        .chain(["name".into(), "source".into()]),
                ),
            )
        };
        if super::fields::field(path).is_none() && !matches!(path, "name" | "source") {
            return Err(unknown());
        }
        let mut root =
            toml::Value::try_from(&*self).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        set_leaf(&mut root, path, path, value, unknown)?;
        *self = read_back(root, path, value)?;
        Ok(())
    }

    /// [`Scenario::set`] of `stages[k].key` (`rest` is `k].key`).
    fn set_stage_value(
        &mut self,
        path: &str,
        rest: &str,
        value: &str,
    ) -> Result<(), ScenarioError> {
        let n = self.stages.len();
        let bad_index = || ScenarioError::BadValue {
            key: path.to_string(),
            value: value.to_string(),
            expected: if n == 0 {
                "a key of a train's later stage, but this scenario is one stage (a `[[stages]]` table in its file adds one)".into()
            } else if n == 1 {
                "stages[0], the only stage after the first, then `.` and a key".into()
            } else {
                format!(
                    "stages[0] to stages[{}] (the stages after the first), then `.` and a key",
                    n - 1
                )
            },
        };
        let (index, key) = rest.split_once("].").ok_or_else(bad_index)?;
        let k: usize = index.parse().map_err(|_| bad_index())?;
        let stage = self.stages.get(k).ok_or_else(bad_index)?;
        let mut root =
            toml::Value::try_from(stage).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        let keys = Stage::keys();
        let unknown = || {
            ScenarioError::UnknownKey(
                path.to_string(),
                nearest_key(key, keys.iter().cloned()).map(|b| format!("stages[{k}].{b}")),
            )
        };
        set_leaf(&mut root, path, key, value, unknown)?;
        self.stages[k] = read_back(root, path, value)?;
        Ok(())
    }

    /// Checks every rule and returns every problem at once (empty when the scenario is valid).
    ///
    /// Geometric rules (undercut, interference, contact ratio, bore) are in
    /// `GearPair::problems` (geometry); this adds the range checks of every
    /// other field.
    pub fn problems(&self) -> Vec<Problem> {
        let mut p = super::fields::field_problems(self);
        if p.iter().all(|x| !x.field.starts_with("gear.teeth")) {
            let teeth = [self.gear.teeth_pinion, self.gear.teeth_gear];
            for (i, f) in self.faults.iter().enumerate() {
                p.extend(f.problems(i, teeth));
            }
            p.extend(self.tooth_errors.problems(teeth));
        }
        let d = &self.wear.duty_cycle;
        for (i, b) in d.iter().enumerate() {
            let key = |f: &str| format!("wear.duty_cycle[{i}].{f}");
            if !(b.pinion_torque.is_finite() && b.pinion_torque > 0.0 && b.pinion_torque <= 1e7) {
                p.push(Problem::new(
                    &key("pinion_torque"),
                    b.pinion_torque,
                    "in (0, 1e7] N·m",
                ));
            }
            if !(b.speed_rpm.is_finite() && b.speed_rpm > 0.0 && b.speed_rpm <= 1e6) {
                p.push(Problem::new(
                    &key("speed_rpm"),
                    b.speed_rpm,
                    "in (0, 1e6] rpm",
                ));
            }
            if !(b.fraction.is_finite() && b.fraction > 0.0 && b.fraction <= 1.0) {
                p.push(Problem::new(&key("fraction"), b.fraction, "in (0, 1]"));
            }
        }
        let total: f64 = d.iter().map(|b| b.fraction).sum();
        if !d.is_empty() && (total - 1.0).abs() > 1e-6 {
            p.push(Problem::new(
                "wear.duty_cycle",
                total,
                "fractions adding to 1 (within 1e-6)",
            ));
        }
        if d.len() > 32 {
            p.push(Problem::new(
                "wear.duty_cycle",
                d.len() as f64,
                "at most 32 blocks",
            ));
        }
        if self.faults.len() > 64 {
            p.push(Problem::new(
                "faults",
                self.faults.len() as f64,
                "at most 64 faults",
            ));
        }
        p.extend(self.stage_problems());
        p
    }
}

fn type_name(v: &toml::Value) -> String {
    match v {
        toml::Value::Integer(_) => "an integer".into(),
        toml::Value::Float(_) => "a number".into(),
        toml::Value::Boolean(_) => "true or false".into(),
        toml::Value::String(_) => "a word or quoted string".into(),
        _ => "a value".into(),
    }
}

/// Replaces the leaf at dotted `key` under `root` by `value` parsed as the leaf's kind
/// (`path` the key as the user wrote it, for messages).
fn set_leaf(
    root: &mut toml::Value,
    path: &str,
    key: &str,
    value: &str,
    unknown: impl Fn() -> ScenarioError,
) -> Result<(), ScenarioError> {
    let mut slot = root;
    for part in key.split('.') {
        slot = slot
            .as_table_mut()
            .and_then(|t| t.get_mut(part))
            .ok_or_else(&unknown)?;
    }
    if slot.is_table() {
        return Err(unknown());
    }
    if slot.is_array() {
        return Err(ScenarioError::BadValue {
            key: path.to_string(),
            value: value.to_string(),
            expected: "a single value, but this key holds a list (faults, explicit pitch errors): write it in the scenario file".into(),
        });
    }
    *slot = parse_value_like(slot, value).ok_or_else(|| ScenarioError::BadValue {
        key: path.to_string(),
        value: value.to_string(),
        expected: type_name(slot),
    })?;
    Ok(())
}

/// `root` with the value `value` set at `path` ([`set_leaf`]) read back as a `T`, its
/// complaint (a value out of a choice's options, …) as the value's error.
fn read_back<T: serde::de::DeserializeOwned>(
    root: toml::Value,
    path: &str,
    value: &str,
) -> Result<T, ScenarioError> {
    T::deserialize(root).map_err(|e| ScenarioError::BadValue {
        key: path.to_string(),
        value: value.to_string(),
        expected: e.message().to_string(),
    })
}

/// Parses `text` as a TOML value of the same kind as `like`; a slot that may be `auto`
/// ([`AutoValue`]: holding a number or the word) takes either, the word or a number.
fn parse_value_like(like: &toml::Value, text: &str) -> Option<toml::Value> {
    let text = text.trim();
    let auto_word = super::auto::AUTO_WORD;
    let holds_auto = like.as_str() == Some(auto_word);
    if text.trim_matches('"') == auto_word && (holds_auto || like.is_float()) {
        // the word for a number's slot: the field's type decides whether it may take it
        return Some(toml::Value::String(auto_word.into()));
    }
    if holds_auto && let Ok(v) = text.parse::<f64>() {
        return Some(toml::Value::Float(v));
    }
    match like {
        toml::Value::Integer(_) => text.parse::<i64>().ok().map(toml::Value::Integer),
        toml::Value::Float(_) => text.parse::<f64>().ok().map(toml::Value::Float),
        toml::Value::Boolean(_) => text.parse::<bool>().ok().map(toml::Value::Boolean),
        toml::Value::String(_) => {
            let unquoted = text
                .strip_prefix('"')
                .and_then(|t| t.strip_suffix('"'))
                .unwrap_or(text);
            Some(toml::Value::String(unquoted.to_string()))
        }
        _ => None,
    }
}

/// The key of `keys` nearest to a mistyped `path` by edit distance (Levenshtein over the
/// characters), when it is within a third of the key's length (at least 2 edits): the hint
/// of an unknown `--set` key.
fn nearest_key(path: &str, keys: impl Iterator<Item = String>) -> Option<String> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut row = vec![i + 1; b.len() + 1];
            for (j, cb) in b.iter().enumerate() {
                row[j + 1] = (prev[j] + usize::from(ca != *cb))
                    .min(prev[j + 1] + 1)
                    .min(row[j] + 1);
            }
            prev = row;
        }
        prev[b.len()]
    }
    keys.map(|k| (distance(path, &k), k))
        .min()
        .filter(|(d, k)| *d <= (k.len() / 3).max(2))
        .map(|(_, k)| k)
}
