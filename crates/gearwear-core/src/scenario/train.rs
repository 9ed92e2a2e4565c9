//! Gear trains in the scenario (format 2, docs/model.md §21): the scenario's own pair is the
//! first stage; `[[stages]]` adds the stages after it, each a spur pair with its own geometry,
//! modification, faults and contact model, the inertias, masses and bearings of its two gears,
//! and the shaft that joins it to the stage before (from that stage's driven gear to this
//! stage's driving gear). Material, lubricant, wear law, numerics, the motor, the load and the
//! couplings at the two ends are the train's.
//!
//! Each stage runs at its own operating point, from the input's speed and torque through the
//! ratios before it (lossless): n_i = n_1 Π_{j<i} z_{d,j}/z_{g,j},
//! T_i = T_1 Π_{j<i} z_{g,j}/z_{d,j}. [`Scenario::stage_scenario`] gives a stage as a one-stage
//! scenario at that point, so its geometry, stiffness and wear are the one-stage model's.

use super::definition::{Scenario, Stage};
use crate::error::Problem;

/// At most this many stages in a train [-].
pub const MAX_STAGES: usize = 4;

/// Valid torsional stiffness of the shaft before a later stage, [min, max] [N·m/rad].
pub const SHAFT_STIFFNESS_RANGE: [f64; 2] = [1.0, 1e12];

/// Valid torsional damping of the shaft before a later stage, [min, max] [N·m·s/rad].
pub const SHAFT_DAMPING_RANGE: [f64; 2] = [0.0, 1e6];

impl Stage {
    /// The field of [`super::FIELDS`] that a stage key is shown and checked as in the stage's
    /// one-stage scenario ([`Scenario::stage_scenario`]): the pair's `gear.`, `modification.`,
    /// `contact.` and `tooth_errors.` keys as themselves, the gears' inertias, masses, bearings and mesh
    /// damping as `system.…`, the shaft as the stage's input coupling.
    pub fn field_key(key: &str) -> String {
        match key {
            "shaft_stiffness" => "system.coupling_stiffness_input".into(),
            "shaft_damping" => "system.coupling_damping_input".into(),
            k if ["gear.", "modification.", "contact.", "tooth_errors."]
                .iter()
                .any(|g| k.starts_with(g)) =>
            {
                k.into()
            }
            k => format!("system.{k}"),
        }
    }
}

impl Scenario {
    /// Stages of the train, the scenario's own pair included (1 for a single pair) [-].
    pub fn stage_count(&self) -> usize {
        1 + self.stages.len()
    }

    /// Tooth numbers [z_driving, z_driven] of every stage, first stage first.
    pub fn stage_teeth(&self) -> Vec<[u32; 2]> {
        std::iter::once([self.gear.teeth_pinion, self.gear.teeth_gear])
            .chain(
                self.stages
                    .iter()
                    .map(|s| [s.gear.teeth_pinion, s.gear.teeth_gear]),
            )
            .collect()
    }

    /// Speed of stage `i`'s driving shaft over the input's, Π_{j<i} z_{d,j}/z_{g,j} [-].
    pub fn stage_speed_ratio(&self, i: usize) -> f64 {
        self.stage_teeth()
            .iter()
            .take(i)
            .map(|[d, g]| f64::from(*d) / f64::from(*g))
            .product()
    }

    /// Stage `i` (0: the scenario's own pair) as a one-stage scenario at its operating point
    /// (module docs): speed and torque (and every duty-cycle block) through the ratios before
    /// it; its pair, modification, faults, pitch errors and runout, contact model, gears'
    /// inertias, masses and bearings; its couplings the shafts on either side (the train's
    /// input coupling for the first stage, its output coupling for the last). The stages after
    /// it are dropped. `None` past the last stage.
    pub fn stage_scenario(&self, i: usize) -> Option<Scenario> {
        if i >= self.stage_count() {
            return None;
        }
        let mut s = self.clone();
        s.stages.clear();
        if self.stages.is_empty() {
            return Some(s);
        }
        let ratio = self.stage_speed_ratio(i);
        s.name = format!("{} — stage {}", self.name, i + 1);
        s.operating.speed_rpm *= ratio;
        s.operating.pinion_torque /= ratio;
        for b in &mut s.wear.duty_cycle {
            b.speed_rpm *= ratio;
            b.pinion_torque /= ratio;
        }
        if i > 0 {
            let st = &self.stages[i - 1];
            s.gear = st.gear.clone();
            s.modification = st.modification.clone();
            s.faults = st.faults.clone();
            s.contact = st.contact.clone();
            s.tooth_errors = st.tooth_errors.clone();
            let y = &mut s.system;
            y.inertia_pinion = st.inertia_pinion;
            y.inertia_gear = st.inertia_gear;
            y.mass_pinion = st.mass_pinion;
            y.mass_gear = st.mass_gear;
            y.bearing_stiffness_pinion = st.bearing_stiffness_pinion;
            y.bearing_stiffness_gear = st.bearing_stiffness_gear;
            y.bearing_damping_pinion = st.bearing_damping_pinion;
            y.bearing_damping_gear = st.bearing_damping_gear;
            y.mesh_damping_ratio = st.mesh_damping_ratio;
            y.coupling_stiffness_input = st.shaft_stiffness;
            y.coupling_damping_input = st.shaft_damping;
        }
        if let Some(next) = self.stages.get(i) {
            s.system.coupling_stiffness_output = next.shaft_stiffness;
            s.system.coupling_damping_output = next.shaft_damping;
        }
        Some(s)
    }

    /// Writes `stage`, an edited copy of [`Scenario::stage_scenario`]`(i)`, back into the train:
    /// the inverse of `stage_scenario` (an app edits one stage as a pair). Stage i's pair,
    /// modification, faults, pitch errors, contact model, gears' inertias, masses, bearings and mesh damping
    /// go to stage i; its couplings to the shafts on either side; its operating point and
    /// duty cycle, divided by the ratios before it, to the train's input; material,
    /// lubricant, wear law and numerics to the train; the first stage also gives the motor
    /// and the load. Name and source stay the train's. Out of range: no change.
    pub fn set_stage(&mut self, i: usize, stage: &Scenario) {
        if i >= self.stage_count() {
            return;
        }
        if self.stages.is_empty() {
            let stages = std::mem::take(&mut self.stages);
            *self = Scenario {
                stages,
                ..stage.clone()
            };
            return;
        }
        let ratio = self.stage_speed_ratio(i);
        let (name, source) = (self.name.clone(), self.source.clone());
        let stages = std::mem::take(&mut self.stages);
        let mut train = Scenario {
            stages,
            name,
            source,
            ..stage.clone()
        };
        train.operating.speed_rpm = stage.operating.speed_rpm / ratio;
        train.operating.pinion_torque = stage.operating.pinion_torque * ratio;
        for b in &mut train.wear.duty_cycle {
            b.speed_rpm /= ratio;
            b.pinion_torque *= ratio;
        }
        let y = &stage.system;
        if i > 0 {
            // the first stage's own pair, errors, gears and input coupling stay
            train.gear = self.gear.clone();
            train.modification = self.modification.clone();
            train.faults = self.faults.clone();
            train.contact = self.contact.clone();
            train.tooth_errors = self.tooth_errors.clone();
            train.system = self.system.clone();
            let st = &mut train.stages[i - 1];
            st.gear = stage.gear.clone();
            st.modification = stage.modification.clone();
            st.faults = stage.faults.clone();
            st.contact = stage.contact.clone();
            st.tooth_errors = stage.tooth_errors.clone();
            st.inertia_pinion = y.inertia_pinion;
            st.inertia_gear = y.inertia_gear;
            st.mass_pinion = y.mass_pinion;
            st.mass_gear = y.mass_gear;
            st.bearing_stiffness_pinion = y.bearing_stiffness_pinion;
            st.bearing_stiffness_gear = y.bearing_stiffness_gear;
            st.bearing_damping_pinion = y.bearing_damping_pinion;
            st.bearing_damping_gear = y.bearing_damping_gear;
            st.mesh_damping_ratio = y.mesh_damping_ratio;
            st.shaft_stiffness = y.coupling_stiffness_input;
            st.shaft_damping = y.coupling_damping_input;
        }
        match train.stages.get_mut(i) {
            Some(next) => {
                next.shaft_stiffness = y.coupling_stiffness_output;
                next.shaft_damping = y.coupling_damping_output;
                train.system.coupling_stiffness_output = self.system.coupling_stiffness_output;
                train.system.coupling_damping_output = self.system.coupling_damping_output;
            }
            None => {
                train.system.coupling_stiffness_output = y.coupling_stiffness_output;
                train.system.coupling_damping_output = y.coupling_damping_output;
            }
        }
        if i > 0 {
            // the motor and load are the train's, whatever the stage view held
            train.system.inertia_motor = self.system.inertia_motor;
            train.system.inertia_load = if i + 1 == self.stage_count() {
                y.inertia_load
            } else {
                self.system.inertia_load
            };
        }
        *self = train;
    }

    /// The problems of the train's further stages, each field named `stages[k].…` (k from 0
    /// for the second stage): the stage's own rules as a one-stage scenario, its shaft's range.
    pub(crate) fn stage_problems(&self) -> Vec<Problem> {
        let mut p = Vec::new();
        if self.stages.len() + 1 > MAX_STAGES {
            p.push(Problem::new(
                "stages",
                self.stages.len() as f64,
                &format!("at most {} stages after the first", MAX_STAGES - 1),
            ));
            return p;
        }
        for (k, st) in self.stages.iter().enumerate() {
            let name = |f: &str| format!("stages[{k}].{f}");
            for (f, v, [lo, hi]) in [
                ("shaft_stiffness", st.shaft_stiffness, SHAFT_STIFFNESS_RANGE),
                ("shaft_damping", st.shaft_damping, SHAFT_DAMPING_RANGE),
            ] {
                if !(v.is_finite() && v >= lo && v <= hi && (lo == 0.0 || v > 0.0)) {
                    p.push(Problem::new(&name(f), v, &format!("in [{lo}, {hi}]")));
                }
            }
            let Some(s) = self.stage_scenario(k + 1) else {
                continue;
            };
            for mut q in s.problems() {
                let own = [
                    "gear.",
                    "modification.",
                    "faults",
                    "contact.",
                    "tooth_errors",
                ]
                .iter()
                .any(|g| q.field.starts_with(g));
                if own {
                    q.field = name(&q.field);
                } else if let Some(f) = q.field.strip_prefix("system.") {
                    if matches!(f, "coupling_stiffness_input" | "coupling_damping_input") {
                        continue; // the shaft, checked above
                    }
                    if f.starts_with("coupling") || f.contains("motor") || f.contains("load") {
                        continue; // the train's own, reported without the prefix
                    }
                    q.field = name(f);
                } else {
                    continue; // the train's own fields, reported once
                }
                p.push(q);
            }
        }
        p
    }
}
