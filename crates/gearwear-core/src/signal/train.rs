//! Kinematics of a recorded gear train (docs/model.md §8.4): a chain of stages, each a driver
//! gear on one shaft meshing with a driven gear on the next, so shaft i + 1 turns at
//! r_{i+1} = r_i · z_driver,i / z_driven,i of the input shaft's speed (rigid teeth, no slip).
//! Mesh i's frequency is z_driver,i · f_i; seen from shaft s it is the order
//! z_driver,i · r_i / r_s, a whole number only on the two shafts that carry its gears — the
//! meshes a synchronous average of shaft s keeps; the others average out.
//!
//! Text form (`--train`): stages separated by commas, each `DRIVER:DRIVEN` teeth, e.g.
//! `32:80,48:64`; a single number `Z` is one gear of Z teeth whose mate is not described (what
//! `--teeth Z` means): one shaft, one mesh of order Z.

/// One stage of a train: the driver on shaft i, the driven gear on shaft i + 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TrainStage {
    /// Teeth of the driving gear (on the stage's input shaft) [-].
    pub driver_teeth: u32,
    /// Teeth of the driven gear (on the next shaft) [-]; `None` when the mate is not described
    /// (only for the last stage: the train then ends at the driver's shaft).
    pub driven_teeth: Option<u32>,
}

/// A chain of stages from the input shaft (shaft 1) to the output.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct GearTrain {
    /// The stages, input first.
    pub stages: Vec<TrainStage>,
}

/// A mesh of the train seen from one shaft.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshOrder {
    /// 0-based stage index.
    pub stage: usize,
    /// Mesh order relative to the shaft [-] (mesh frequency over shaft frequency).
    pub order: f64,
    /// True when the shaft carries one of the mesh's gears, so the order is a whole number and
    /// the mesh survives a synchronous average of the shaft.
    pub synchronous: bool,
}

impl GearTrain {
    /// One gear of `teeth` whose mate is not described.
    pub fn gear(teeth: u32) -> Self {
        Self {
            stages: vec![TrainStage {
                driver_teeth: teeth,
                driven_teeth: None,
            }],
        }
    }

    /// Checks the train: at least one stage, every tooth count ≥ 1, only the last stage
    /// without a driven gear.
    pub fn check(&self) -> Result<(), String> {
        if self.stages.is_empty() {
            return Err("a gear train needs at least one stage".into());
        }
        if self.stages.len() > 16 {
            return Err(format!(
                "{} stages: at most 16 are supported",
                self.stages.len()
            ));
        }
        for (i, s) in self.stages.iter().enumerate() {
            if s.driver_teeth == 0 || s.driven_teeth == Some(0) {
                return Err(format!("stage {}: tooth counts must be ≥ 1", i + 1));
            }
            if s.driver_teeth > 100_000 || s.driven_teeth.is_some_and(|z| z > 100_000) {
                return Err(format!("stage {}: more than 100 000 teeth", i + 1));
            }
            if s.driven_teeth.is_none() && i + 1 != self.stages.len() {
                return Err(format!(
                    "stage {}: only the last stage may leave its driven gear out",
                    i + 1
                ));
            }
        }
        Ok(())
    }

    /// Number of shafts [-].
    pub fn shafts(&self) -> usize {
        let last_open = self.stages.last().is_some_and(|s| s.driven_teeth.is_none());
        self.stages.len() + usize::from(!last_open)
    }

    /// Speed of every shaft relative to the input shaft [-].
    pub fn ratios(&self) -> Vec<f64> {
        let mut r = vec![1.0];
        for s in &self.stages {
            if let Some(d) = s.driven_teeth {
                let last = r[r.len() - 1];
                r.push(last * f64::from(s.driver_teeth) / f64::from(d));
            }
        }
        r
    }

    /// Name of 0-based shaft `i`: input, intermediate (of a two-stage train), output, or
    /// `shaft N` (the one shaft of a gear whose mate is not described: `shaft 1`).
    pub fn shaft_name(&self, i: usize) -> String {
        let n = self.shafts();
        match (i, n) {
            (0, 1) => "shaft 1".into(),
            (0, _) => "input".into(),
            (i, n) if i + 1 == n => "output".into(),
            (1, 3) => "intermediate".into(),
            (i, _) => format!("shaft {}", i + 1),
        }
    }

    /// The 0-based shaft named `s`: a 1-based number, or input / intermediate / output.
    pub fn shaft_index(&self, s: &str) -> Result<usize, String> {
        let n = self.shafts();
        let t = s.trim().to_ascii_lowercase();
        let i = match t.as_str() {
            "input" => Some(0),
            "output" => Some(n - 1),
            "intermediate" if n == 3 => Some(1),
            _ => t
                .trim_start_matches("shaft")
                .trim()
                .parse::<usize>()
                .ok()
                .filter(|&k| (1..=n).contains(&k))
                .map(|k| k - 1),
        };
        i.ok_or_else(|| {
            format!(
                "shaft `{s}`: the train has {n} shaft{} (1..={n}{})",
                if n == 1 { "" } else { "s" },
                if n == 3 {
                    ", input, intermediate, output"
                } else if n > 1 {
                    ", input, output"
                } else {
                    ""
                }
            )
        })
    }

    /// Every mesh seen from 0-based shaft `s`: its order and whether it is synchronous.
    pub fn meshes_on(&self, s: usize) -> Vec<MeshOrder> {
        let r = self.ratios();
        let rs = r.get(s).copied().unwrap_or(1.0);
        self.stages
            .iter()
            .enumerate()
            .map(|(i, st)| {
                let order = f64::from(st.driver_teeth) * r[i] / rs;
                let synchronous = i == s || (i + 1 == s && st.driven_teeth.is_some());
                let whole = if i == s {
                    st.driver_teeth
                } else {
                    st.driven_teeth.unwrap_or(0)
                };
                MeshOrder {
                    stage: i,
                    order: if synchronous { f64::from(whole) } else { order },
                    synchronous,
                }
            })
            .collect()
    }

    /// The whole mesh orders a synchronous average of shaft `s` keeps, in stage order (one or
    /// two) [-].
    pub fn synchronous_orders(&self, s: usize) -> Vec<u32> {
        self.meshes_on(s)
            .iter()
            .filter(|m| m.synchronous)
            .map(|m| m.order.round() as u32)
            .collect()
    }
}

/// The scenario's train as the recording chain sees it; here rather than in `scenario` so the
/// scenario folder uses nothing after it in the chain.
impl crate::scenario::Scenario {
    /// The train's kinematics for the recording chain, shaft 0 the input: every stage's
    /// [z_driving, z_driven] from `Scenario::stage_teeth`.
    pub fn gear_train(&self) -> GearTrain {
        GearTrain {
            stages: self
                .stage_teeth()
                .iter()
                .map(|[d, g]| TrainStage {
                    driver_teeth: *d,
                    driven_teeth: Some(*g),
                })
                .collect(),
        }
    }
}

impl std::fmt::Display for TrainStage {
    /// `DRIVER:DRIVEN`, or `DRIVER` when the mate is not described.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.driven_teeth {
            Some(d) => write!(f, "{}:{d}", self.driver_teeth),
            None => write!(f, "{}", self.driver_teeth),
        }
    }
}

impl std::fmt::Display for GearTrain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, s) in self.stages.iter().enumerate() {
            if i > 0 {
                write!(f, ",")?;
            }
            write!(f, "{s}")?;
        }
        Ok(())
    }
}

impl std::str::FromStr for GearTrain {
    type Err = String;
    /// `32:80,48:64`, or one number for a gear whose mate is not described.
    fn from_str(s: &str) -> Result<Self, String> {
        let teeth = |t: &str| {
            t.trim().parse::<u32>().map_err(|_| {
                format!("gear train `{s}`: `{t}` is not a tooth count (stages are DRIVER:DRIVEN, separated by commas, e.g. 32:80,48:64)")
            })
        };
        let stages = s
            .split(',')
            .map(|st| match st.split_once(':') {
                Some((a, b)) => Ok(TrainStage {
                    driver_teeth: teeth(a)?,
                    driven_teeth: Some(teeth(b)?),
                }),
                None => Ok(TrainStage {
                    driver_teeth: teeth(st)?,
                    driven_teeth: None,
                }),
            })
            .collect::<Result<Vec<_>, String>>()?;
        let t = GearTrain { stages };
        t.check().map_err(|e| format!("gear train `{s}`: {e}"))?;
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The SpectraQuest train 32:80, 48:64: shaft ratios 1, 0.4, 0.3; mesh 2 at 19.2 orders of
    /// the input; the intermediate shaft keeps both meshes at 80 and 48.
    #[test]
    fn two_stage_kinematics() {
        let t: GearTrain = "32:80, 48:64".parse().unwrap();
        assert_eq!(t.shafts(), 3);
        let r = t.ratios();
        assert!((r[1] - 0.4).abs() < 1e-15 && (r[2] - 0.3).abs() < 1e-15);
        let m = t.meshes_on(0);
        assert_eq!(m[0].order, 32.0);
        assert!(m[0].synchronous && !m[1].synchronous);
        assert!((m[1].order - 19.2).abs() < 1e-12);
        assert_eq!(t.synchronous_orders(1), vec![80, 48]);
        assert_eq!(t.synchronous_orders(2), vec![64]);
        assert_eq!(t.shaft_index("intermediate").unwrap(), 1);
        assert_eq!(t.shaft_index("3").unwrap(), 2);
        assert!(t.shaft_index("4").is_err());
        assert_eq!(t.to_string(), "32:80,48:64");
        let g: GearTrain = "19".parse().unwrap();
        assert_eq!(g.shafts(), 1);
        assert_eq!(g.synchronous_orders(0), vec![19]);
        assert!("19,32:80".parse::<GearTrain>().is_err());
        assert!("32:0".parse::<GearTrain>().is_err());
        assert!("a:b".parse::<GearTrain>().is_err());
    }
}
