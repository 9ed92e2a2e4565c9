//! Operating maps (docs/model.md §19): the dynamics of one wear state over a grid of speeds
//! and torques — dynamic factor, RMS dynamic transmission error, mesh harmonics and contact
//! loss — with the speeds where a mesh harmonic meets a natural frequency that moves the mesh.

use super::stages::{dynamics_options, simulate_state};
use super::{GearwearError, ValidScenario};
use crate::dynamics::dof::{GEAR, GEAR_Y, PINION, PINION_Y};
use crate::dynamics::modal::modes;
use crate::scenario::Scenario;

/// What a map computes.
#[derive(Debug, Clone, PartialEq)]
pub struct MapOptions {
    /// Pinion speeds [rpm] (each > 0).
    pub speeds_rpm: Vec<f64>,
    /// Pinion torques [N·m]; empty for the scenario's.
    pub torques: Vec<f64>,
    /// Wear state of the map [pinion revolutions] (0: unworn; the wear at each torque).
    pub revolutions: f64,
    /// Highest mesh harmonic whose resonance speeds are listed [-] (default 3).
    pub harmonics: u32,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            speeds_rpm: Vec::new(),
            torques: Vec::new(),
            revolutions: 0.0,
            harmonics: 3,
        }
    }
}

/// One point of the map.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MapPoint {
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
    /// Pinion torque [N·m].
    pub pinion_torque: f64,
    /// Dynamic factor K_v: largest dynamic mesh force over the kept record / the static one
    /// T_p / r_b1 [-].
    pub dynamic_factor: f64,
    /// RMS of the dynamic transmission error about its mean [m].
    pub dte_rms_m: f64,
    /// Mesh harmonics 1×–3× of ÿ_g [m/s²].
    pub harmonics_gear_y: [f64; 3],
    /// Share of the time a statically loaded pair is out of contact [-].
    pub contact_loss_fraction: f64,
}

/// A speed where h·f_m meets a natural frequency with mesh participation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resonance {
    /// Pinion speed [rpm].
    pub speed_rpm: f64,
    /// Mesh harmonic h [-].
    pub harmonic: u32,
    /// Natural frequency [Hz].
    pub natural_frequency_hz: f64,
    /// Share of the mode's strain energy in the mesh, k̄_m δ² / ω² for the mass-normalised
    /// shape [-].
    pub mesh_participation: f64,
}

/// A natural frequency and the share of its mode's strain energy in the mesh: (f_n [Hz],
/// share [-]).
pub type ModeShare = (f64, f64);

/// The map.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OperatingMap {
    /// Points, speeds fastest, torque by torque.
    pub points: Vec<MapPoint>,
    /// Resonance speeds inside the speed range (modes with mesh participation ≥ 5 %).
    pub resonances: Vec<Resonance>,
    /// Natural frequencies of the unworn linearised system with their mesh participation:
    /// (f_n [Hz], share [-]) — the Campbell diagram's horizontal lines.
    pub natural_frequencies: Vec<ModeShare>,
}

/// Checks the options: speeds and torques positive and finite, at most 10 000 points.
fn check(o: &MapOptions) -> Result<(), GearwearError> {
    let bad = |m: String| Err(GearwearError::Input(m));
    if o.speeds_rpm.is_empty() {
        return bad("map: give at least one speed".into());
    }
    if let Some(s) = o
        .speeds_rpm
        .iter()
        .find(|s| !(s.is_finite() && **s > 0.0 && **s <= 1e6))
    {
        return bad(format!("map speed {s} rpm: must be in (0, 1e6]"));
    }
    if let Some(t) = o
        .torques
        .iter()
        .find(|t| !(t.is_finite() && **t > 0.0 && **t <= 1e7))
    {
        return bad(format!("map torque {t} N·m: must be in (0, 1e7]"));
    }
    if o.speeds_rpm.len() * o.torques.len().max(1) > 10_000 {
        return bad("map: at most 10 000 points".into());
    }
    if !(o.revolutions.is_finite() && (0.0..=1e12).contains(&o.revolutions)) {
        return bad(format!(
            "map revolutions {}: must be in [0, 1e12]",
            o.revolutions
        ));
    }
    Ok(())
}

/// The scenarios of the grid, in the map's order.
fn grid(v: &ValidScenario, o: &MapOptions) -> Vec<Scenario> {
    let base = v.scenario();
    let torques = if o.torques.is_empty() {
        vec![base.operating.pinion_torque]
    } else {
        o.torques.clone()
    };
    let mut out = Vec::new();
    for &t in &torques {
        for &n in &o.speeds_rpm {
            let mut s = base.clone();
            s.operating.speed_rpm = n;
            s.operating.pinion_torque = t;
            out.push(s);
        }
    }
    out
}

/// One point: the wear state at `revs` and its dynamics at the scenario's time settings.
pub fn map_point(s: &Scenario, revs: f64) -> Result<MapPoint, GearwearError> {
    let v = s.validate()?;
    let wear = v.wear_run(&[revs])?;
    let cp = wear
        .checkpoints
        .last()
        .ok_or_else(|| GearwearError::Failed("the wear run recorded no checkpoint".into()))?;
    let st = simulate_state(&v, cp, &dynamics_options(s, None, None))?;
    let sig = &st.signals;
    let f_static = s.operating.pinion_torque / v.pair().pinion.base_radius;
    let f_max = sig.mesh_force_n.iter().fold(0.0f64, |m, &f| m.max(f));
    let n = sig.dte_m.len().max(1) as f64;
    let mean = sig.dte_m.iter().sum::<f64>() / n;
    let rms = (sig.dte_m.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    Ok(MapPoint {
        speed_rpm: s.operating.speed_rpm,
        pinion_torque: s.operating.pinion_torque,
        dynamic_factor: f_max / f_static,
        dte_rms_m: rms,
        harmonics_gear_y: [
            st.harmonics_gear_y[0],
            st.harmonics_gear_y[1],
            st.harmonics_gear_y[2],
        ],
        contact_loss_fraction: sig.contact_loss_fraction,
    })
}

/// The natural frequencies of `v`'s unworn linearised system with the share of each mode's
/// strain energy in the mesh, and the speeds inside `speeds` where h·f_m = f_n for modes
/// with a share ≥ 5 % (docs/model.md §19).
pub fn resonances(
    v: &ValidScenario,
    speeds: &[f64],
    harmonics: u32,
) -> Result<(Vec<ModeShare>, Vec<Resonance>), GearwearError> {
    let p = v.healthy_problem()?;
    let [rbp, rbg] = p.base_radius;
    let k = p.tables.mean_stiffness;
    let z = f64::from(v.pair().pinion.teeth);
    let (lo, hi) = speeds
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
    let mut nat = Vec::new();
    let mut res = Vec::new();
    for m in modes(&p) {
        let sh = m.shape;
        let d = rbp * sh[PINION] - rbg * sh[GEAR] + sh[PINION_Y] - sh[GEAR_Y];
        let w = std::f64::consts::TAU * m.frequency_hz;
        let share = (k * d * d / (w * w)).min(1.0);
        nat.push((m.frequency_hz, share));
        if share < 0.05 {
            continue;
        }
        for h in 1..=harmonics.max(1) {
            let n = m.frequency_hz * 60.0 / (f64::from(h) * z);
            if n >= lo && n <= hi {
                res.push(Resonance {
                    speed_rpm: n,
                    harmonic: h,
                    natural_frequency_hz: m.frequency_hz,
                    mesh_participation: share,
                });
            }
        }
    }
    res.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    Ok((nat, res))
}

/// The map, one point after another (the browser's way; natively see
/// [`operating_map_parallel`]). `progress(done, total)` is called after each point.
pub fn operating_map(
    v: &ValidScenario,
    o: &MapOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<OperatingMap, GearwearError> {
    check(o)?;
    let g = grid(v, o);
    let mut points = Vec::with_capacity(g.len());
    for (i, s) in g.iter().enumerate() {
        points.push(map_point(s, o.revolutions)?);
        progress(i + 1, g.len());
    }
    let (natural_frequencies, resonances) = resonances(v, &o.speeds_rpm, o.harmonics)?;
    Ok(OperatingMap {
        points,
        resonances,
        natural_frequencies,
    })
}

/// [`operating_map`] with the points on all cores (rayon); `progress` from any thread.
#[cfg(not(target_arch = "wasm32"))]
pub fn operating_map_parallel(
    v: &ValidScenario,
    o: &MapOptions,
    progress: impl Fn() + Sync,
) -> Result<OperatingMap, GearwearError> {
    use rayon::prelude::*;
    check(o)?;
    let g = grid(v, o);
    let points: Result<Vec<MapPoint>, GearwearError> = g
        .par_iter()
        .map(|s| {
            let p = map_point(s, o.revolutions);
            progress();
            p
        })
        .collect();
    let (natural_frequencies, resonances) = resonances(v, &o.speeds_rpm, o.harmonics)?;
    Ok(OperatingMap {
        points: points?,
        resonances,
        natural_frequencies,
    })
}
