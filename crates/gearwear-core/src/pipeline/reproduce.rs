//! The chapter's chain on one scenario, measured claim by claim (docs/model.md §15): wear
//! along the flank and the worn mesh stiffness (Fig. 117.3), the dynamic transmission error,
//! friction coefficient, dynamic mesh stiffness and friction force over a mesh cycle
//! (Figs. 117.5, 117.6), the Y acceleration spectra (Fig. 117.7), the mesh harmonics against
//! revolutions (Fig. 117.8) and the TSA mesh harmonics of the virtual rig (Fig. 117.10).
//!
//! Every verdict is computed from the numbers measured here; where the model differs from a
//! claim, the reason given is measured by running the dynamics again with one mechanism of
//! wear switched off: *stiffness only* keeps the worn beam stiffness but the unworn involute
//! (no wear deviations e_j), *profile only* keeps the worn deviations on the unworn beam
//! stiffness.

use super::stages::{StateRun, dynamics_options, problem_of, with_faults};
use super::{GearwearError, SimulatedState, Sweep, SweepOptions, TrendPoint, ValidScenario};
use crate::dynamics::modal::Mode;
use crate::dynamics::{DynamicsProblem, DynamicsResult, MeshTables};
use crate::rig::{RigSettings, record};
use crate::signal::indicators::Na4Baseline;
use crate::signal::report::{TsaSettings, analyse};
use crate::signal::spectrum::{Window, amplitude_spectrum};
use crate::wear::{FlankDepth, WearCheckpoint, ZoneSummary};

/// What the reproduction runs. `Default`: the chapter's ages (0, 1, 2, 3 ·10⁶ pinion
/// revolutions), a trend every 2.5·10⁵ revolutions, the rig at 50 kHz with 1 % sinusoidal
/// speed fluctuation and 30 dB SNR.
#[derive(Debug, Clone, PartialEq)]
pub struct ReproduceOptions {
    /// Ages of the figures [pinion revolutions] (default 0, 1e6, 2e6, 3e6).
    pub ages: Vec<f64>,
    /// Ages of the harmonic trend [pinion revolutions] (default 0 to 3e6 every 2.5e5).
    pub trend: Vec<f64>,
    /// Highest frequency of the spectra [Hz] (default 7000, the chapter's range).
    pub spectrum_max_hz: f64,
    /// Phase bins of one mesh period in the mesh-cycle curves [-] (default 120).
    pub cycle_bins: usize,
    /// The virtual rig of Fig. 117.10 (default 50 kHz, 60 revolutions, ε = 1 %, 30 dB, no
    /// transfer path: the bearing acceleration whose harmonics Fig. 117.8 shows).
    pub rig: RigSettings,
}

impl Default for ReproduceOptions {
    fn default() -> Self {
        Self {
            ages: vec![0.0, 1e6, 2e6, 3e6],
            trend: (0..=12).map(|i| f64::from(i) * 2.5e5).collect(),
            spectrum_max_hz: 7000.0,
            cycle_bins: 120,
            rig: RigSettings {
                speed_fluctuation: 0.01,
                snr_db: Some(30.0),
                ..RigSettings::default().direct()
            },
        }
    }
}

/// Quantities of one age averaged over the mesh cycle (binned by the phase of the pinion
/// angle within a mesh period, over every mesh period of the kept record).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshCycle {
    /// Pinion revolutions [-].
    pub revolutions: f64,
    /// Phase of the bin centres as a fraction of the mesh period [-].
    pub phase: Vec<f64>,
    /// Dynamic transmission error [m].
    pub dte_m: Vec<f64>,
    /// Load-weighted friction coefficient [-].
    pub mu: Vec<f64>,
    /// Dynamic mesh stiffness over the pairs in contact [N/m].
    pub k_mesh_n_per_m: Vec<f64>,
    /// Net friction force [N].
    pub friction_force_n: Vec<f64>,
}

/// Y acceleration spectra of one age up to [`ReproduceOptions::spectrum_max_hz`].
#[derive(Debug, Clone, PartialEq)]
pub struct AgeSpectrum {
    /// Pinion revolutions [-].
    pub revolutions: f64,
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// Amplitude of ÿ_g [m/s²].
    pub gear_y: Vec<f64>,
    /// Amplitude of ÿ_p [m/s²].
    pub pinion_y: Vec<f64>,
}

/// Scalar outputs of one dynamic state, for the trends and the mechanism switches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatePoint {
    /// Pinion revolutions [-].
    pub revolutions: f64,
    /// Mesh harmonics 1×, 2×, 3× of ÿ_g [m/s²].
    pub harmonics: [f64; 3],
    /// Mean dynamic mesh stiffness [N/m].
    pub k_mesh_mean_n_per_m: f64,
    /// RMS of the net friction force (mean included) [N].
    pub friction_rms_n: f64,
    /// Mean load-weighted friction coefficient [-].
    pub mu_mean: f64,
    /// Mean dynamic transmission error [m].
    pub dte_mean_m: f64,
    /// Peak-to-peak of the mesh-cycle average of the DTE [m].
    pub dte_ptp_m: f64,
    /// Fraction of time a statically loaded pair is out of contact [-].
    pub contact_loss_fraction: f64,
    /// Mean load imbalance |F_a − F_b| / (F_a + F_b) of the two pairs of a double contact,
    /// over the samples where exactly two pairs carry load [-].
    pub double_imbalance: f64,
    /// Largest wear depth on either gear at this age [m].
    pub max_wear_depth_m: f64,
}

/// Which mechanism of wear a run keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mechanism {
    /// Worn beam stiffness and worn profile (the model).
    Both,
    /// Worn beam stiffness, wear deviations e_j set to zero.
    StiffnessOnly,
    /// Worn deviations e_j on the unworn beam stiffness.
    ProfileOnly,
}

/// The verdict on one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Verdict {
    /// The model shows what the chapter claims.
    Agrees,
    /// The model shows something else (the claim's reason says why).
    Differs,
}

/// One claim of the chapter with what the model gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Claim {
    /// Letter of the claim (a)–(j).
    pub id: char,
    /// Figure of the chapter it belongs to, e.g. "117.3".
    pub figure: &'static str,
    /// The chapter's claim.
    pub statement: &'static str,
    /// The measured numbers, in words.
    pub measured: String,
    /// Agrees or differs.
    pub verdict: Verdict,
    /// Why it differs (measured), or what makes it hold.
    pub reason: String,
}

/// Everything the report draws and states.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// Mesh frequency [Hz].
    pub mesh_frequency_hz: f64,
    /// Natural frequencies of the unworn linearised system.
    pub modes: Vec<Mode>,
    /// Wear checkpoints at the figure ages.
    pub wear: Vec<WearCheckpoint>,
    /// Mesh-cycle curves at the figure ages.
    pub cycles: Vec<MeshCycle>,
    /// Spectra at the figure ages.
    pub spectra: Vec<AgeSpectrum>,
    /// Trend of the model (both mechanisms) over the trend ages.
    pub trend: Vec<StatePoint>,
    /// The same with the worn beam stiffness only.
    pub stiffness_only: Vec<StatePoint>,
    /// The same with the worn profile only.
    pub profile_only: Vec<StatePoint>,
    /// TSA of the rig's recording at the figure ages (NA4 against the running baseline).
    pub rig: Vec<TrendPoint>,
    /// Length of each rig recording [shaft revolutions].
    pub rig_revolutions: f64,
    /// The claims (a)–(j).
    pub claims: Vec<Claim>,
}

/// Runs the chain and measures the claims.
pub fn reproduce(v: &ValidScenario, o: &ReproduceOptions) -> Result<Reproduction, GearwearError> {
    if o.ages.is_empty() || o.trend.len() < 3 || o.cycle_bins < 8 {
        return Err(GearwearError::Input(
            "reproduce needs at least one age, three trend ages and 8 cycle bins".into(),
        ));
    }
    let mut all: Vec<f64> = o.trend.iter().chain(&o.ages).copied().collect();
    all.sort_by(f64::total_cmp);
    all.dedup();
    let report = Sweep::new(
        v,
        &SweepOptions {
            revolutions: all.clone(),
            ..SweepOptions::default()
        },
    )?
    .finish_fastest()?;
    let z = v.pair().pinion.teeth;
    let at = |revs: f64| all.iter().position(|&r| r == revs).expect("age in sweep");
    let cps = &report.wear.checkpoints;
    let states = &report.states;
    let point = |st: &SimulatedState| state_point(st, z, o.cycle_bins);
    let depth = |i: usize| cps[i].deepest_m();
    let trend: Vec<StatePoint> = o
        .trend
        .iter()
        .map(|&r| StatePoint {
            max_wear_depth_m: depth(at(r)),
            ..point(&states[at(r)])
        })
        .collect();
    let opts = dynamics_options(v.scenario(), None, None);
    let switched = |m: Mechanism| -> Result<Vec<StatePoint>, GearwearError> {
        o.trend
            .iter()
            .map(|&r| {
                let i = at(r);
                let problem = switched_problem(v, &cps[0], &cps[i], m)?;
                let mut run = StateRun::with_problem(v, problem, r, &opts)?;
                while !run.advance(usize::MAX)? {}
                Ok(StatePoint {
                    max_wear_depth_m: depth(i),
                    ..point(&run.finish())
                })
            })
            .collect()
    };
    let stiffness_only = switched(Mechanism::StiffnessOnly)?;
    let profile_only = switched(Mechanism::ProfileOnly)?;
    let wear: Vec<WearCheckpoint> = o.ages.iter().map(|&r| cps[at(r)].clone()).collect();
    let cycles = o
        .ages
        .iter()
        .map(|&r| mesh_cycle(&states[at(r)].signals, r, z, o.cycle_bins))
        .collect();
    let spectra = o
        .ages
        .iter()
        .map(|&r| age_spectrum(&states[at(r)].signals, r, o.spectrum_max_hz))
        .collect();
    let rig = rig_trend(v, &o.ages, &o.rig)?;
    let mut r = Reproduction {
        mesh_frequency_hz: report.mesh_frequency_hz,
        modes: report.modes.clone(),
        wear,
        cycles,
        spectra,
        trend,
        stiffness_only,
        profile_only,
        rig,
        rig_revolutions: o.rig.revolutions,
        claims: Vec::new(),
    };
    r.claims = claims(v, &r);
    Ok(r)
}

/// The dynamic problem of worn state `cp` with one mechanism of wear kept (`cp0`: the unworn
/// state).
fn switched_problem(
    v: &ValidScenario,
    cp0: &WearCheckpoint,
    cp: &WearCheckpoint,
    m: Mechanism,
) -> Result<DynamicsProblem, GearwearError> {
    let s = v.scenario();
    let fm = DynamicsProblem::friction_mode(s);
    Ok(match m {
        Mechanism::Both => problem_of(v, cp)?,
        Mechanism::StiffnessOnly => {
            // the wear's share of e_j removed; a relief stays
            let relief = crate::geometry::PairRelief::new(v.pair(), &s.modification);
            let mut t = MeshTables::new(s, &cp.geometric, &cp.contact, fm);
            let before = t.before;
            for (e, c) in t
                .deviation
                .iter_mut()
                .skip(before)
                .zip(&cp.contact.engagement)
            {
                *e = relief.at(c.roll_pinion, c.roll_gear);
            }
            if let Some(x) = &cp.contact.extended {
                // outside the path: the relief at the node's rolls and the separation
                let after = before + cp.contact.engagement.len();
                let outside = (0..).zip(x.before.iter().zip(&x.separation_before_m));
                let outside =
                    outside.chain((after..).zip(x.after.iter().zip(&x.separation_after_m)));
                for (j, (c, g)) in outside {
                    t.deviation[j] = relief.at(c.roll_pinion, c.roll_gear) + g;
                }
            }
            let t = with_faults(v, t, &[])?;
            DynamicsProblem::new(s, v.pair(), t, cp0.contact.transmission_error_m[0])
        }
        Mechanism::ProfileOnly => {
            let t = with_faults(
                v,
                MeshTables::new(s, &cp0.geometric, &cp.contact, fm),
                &cp.teeth,
            )?;
            DynamicsProblem::new(s, v.pair(), t, cp.contact.transmission_error_m[0])
        }
    })
}

/// The virtual rig and TSA at each age.
fn rig_trend(
    v: &ValidScenario,
    ages: &[f64],
    rig: &RigSettings,
) -> Result<Vec<TrendPoint>, GearwearError> {
    let rate = v
        .scenario()
        .numerics
        .output_rate
        .max(2.0 * rig.sample_rate_hz);
    let report = Sweep::new(
        v,
        &SweepOptions {
            revolutions: ages.to_vec(),
            duration_s: None,
            output_rate_hz: Some(rate),
        },
    )?
    .finish_fastest()?;
    let teeth = [v.pair().pinion.teeth, v.pair().gear.teeth];
    let tsa = TsaSettings {
        pulses_per_rev: rig.pulses_per_rev,
        teeth: teeth[0],
        ..TsaSettings::default()
    };
    let h = |x: &[f64]| [x[0], x[1], x[2]];
    let mut baseline = Na4Baseline::new();
    report
        .states
        .iter()
        .map(|st| {
            let rec = record(&st.signals, teeth, rig)?;
            let r = analyse(&rec.recording, None, &tsa, Some(&mut baseline))?;
            Ok(TrendPoint {
                revolutions: st.revolutions,
                tsa: h(&r.mesh_harmonics),
                model: h(&st.harmonics_gear_y),
                na4: r.indicators.na4,
            })
        })
        .collect()
}

/// Bins `signals` by the phase of the pinion angle within a mesh period (docs/model.md §15).
pub fn mesh_cycle(
    signals: &DynamicsResult,
    revolutions: f64,
    teeth: u32,
    bins: usize,
) -> MeshCycle {
    let period = std::f64::consts::TAU / f64::from(teeth);
    let mut sum = vec![[0.0f64; 4]; bins];
    let mut count = vec![0usize; bins];
    let th0 = signals.pinion_angle_rad.first().copied().unwrap_or(0.0);
    for (i, th) in signals.pinion_angle_rad.iter().enumerate() {
        let phase = ((th - th0) / period).rem_euclid(1.0);
        let b = ((phase * bins as f64) as usize).min(bins - 1);
        let row = [
            signals.dte_m[i],
            signals.mu[i],
            signals.k_mesh_n_per_m[i],
            signals.friction_force_n[i],
        ];
        for (s, x) in sum[b].iter_mut().zip(row) {
            *s += x;
        }
        count[b] += 1;
    }
    let col = |c: usize| -> Vec<f64> {
        sum.iter()
            .zip(&count)
            .map(|(s, &n)| if n > 0 { s[c] / n as f64 } else { f64::NAN })
            .collect()
    };
    MeshCycle {
        revolutions,
        phase: (0..bins).map(|b| (b as f64 + 0.5) / bins as f64).collect(),
        dte_m: col(0),
        mu: col(1),
        k_mesh_n_per_m: col(2),
        friction_force_n: col(3),
    }
}

/// Flat-top-window amplitude spectra of ÿ_g and ÿ_p up to `max_hz`.
fn age_spectrum(signals: &DynamicsResult, revolutions: f64, max_hz: f64) -> AgeSpectrum {
    let fs = signals.sample_rate_hz;
    let (f, g) = amplitude_spectrum(&signals.accel_gear_y, fs, Window::FlatTop);
    let (_, p) = amplitude_spectrum(&signals.accel_pinion_y, fs, Window::FlatTop);
    let n = f.iter().take_while(|&&x| x <= max_hz).count();
    AgeSpectrum {
        revolutions,
        frequency_hz: f[..n].to_vec(),
        gear_y: g[..n].to_vec(),
        pinion_y: p[..n].to_vec(),
    }
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn state_point(st: &SimulatedState, teeth: u32, bins: usize) -> StatePoint {
    let s = &st.signals;
    let cyc = mesh_cycle(s, st.revolutions, teeth, bins);
    let fin = cyc.dte_m.iter().filter(|x| x.is_finite());
    let (lo, hi) = fin.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
        (a.min(x), b.max(x))
    });
    StatePoint {
        revolutions: st.revolutions,
        harmonics: [
            st.harmonics_gear_y[0],
            st.harmonics_gear_y[1],
            st.harmonics_gear_y[2],
        ],
        k_mesh_mean_n_per_m: mean(&s.k_mesh_n_per_m),
        friction_rms_n: (mean(&s.friction_force_n.iter().map(|f| f * f).collect::<Vec<_>>()))
            .sqrt(),
        mu_mean: mean(&s.mu),
        dte_mean_m: mean(&s.dte_m),
        dte_ptp_m: hi - lo,
        contact_loss_fraction: s.contact_loss_fraction,
        double_imbalance: double_imbalance(s),
        max_wear_depth_m: 0.0,
    }
}

/// Mean of |F_a − F_b| / (F_a + F_b) over the samples where exactly two pairs carry load.
fn double_imbalance(s: &DynamicsResult) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for f in &s.pair_force_n {
        let mut loaded = f.iter().copied().filter(|&x| x > 0.0);
        if let (Some(a), Some(b), None) = (loaded.next(), loaded.next(), loaded.next()) {
            sum += (a - b).abs() / (a + b);
            n += 1;
        }
    }
    if n > 0 { sum / n as f64 } else { 0.0 }
}

/// Relative change from the first to the last of `x` [-].
fn change(first: f64, last: f64) -> f64 {
    (last - first) / first.abs()
}

fn pct(x: f64) -> String {
    format!("{:+.2} %", 100.0 * x)
}

/// Depth at the pitch point and the largest depths below and above it on one flank [m].
fn pitch_profile(f: &FlankDepth, pitch_radius: f64) -> (f64, f64, f64) {
    let i = f
        .radius_m
        .iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - pitch_radius)
                .abs()
                .total_cmp(&(b.1 - pitch_radius).abs())
        })
        .map_or(0, |(i, _)| i);
    let below = f
        .radius_m
        .iter()
        .zip(&f.depth_m)
        .filter(|(r, _)| **r < pitch_radius)
        .fold(0.0f64, |m, (_, d)| m.max(*d));
    let above = f
        .radius_m
        .iter()
        .zip(&f.depth_m)
        .filter(|(r, _)| **r > pitch_radius)
        .fold(0.0f64, |m, (_, d)| m.max(*d));
    (below, f.depth_m.get(i).copied().unwrap_or(0.0), above)
}

/// Trend in words: first → largest/smallest → last.
fn trend_words(x: &[f64]) -> String {
    let list: Vec<String> = x.iter().map(|v| format!("{v:.3}")).collect();
    list.join(" → ")
}

/// First → smallest → last of a trend, in words.
fn brief(x: &[f64]) -> String {
    let i = argmin(x);
    format!("{:.3} → {:.3} (least) → {:.3}", x[0], x[i], x[x.len() - 1])
}

/// Index of the largest value.
fn argmax(x: &[f64]) -> usize {
    x.iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i)
}

/// Index of the smallest value.
fn argmin(x: &[f64]) -> usize {
    x.iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i)
}

/// The shape of a trend: "rises", "falls", "falls, then rises", "rises, then falls".
fn shape(x: &[f64]) -> &'static str {
    let (first, last) = (x[0], x[x.len() - 1]);
    let (imax, imin) = (argmax(x), argmin(x));
    let interior = |i: usize| i > 0 && i + 1 < x.len();
    let tol = 0.01 * x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if interior(imax) && x[imax] - first.max(last) > tol {
        "rises, then falls"
    } else if interior(imin) && first.min(last) - x[imin] > tol {
        "falls, then rises"
    } else if last > first {
        "rises"
    } else {
        "falls"
    }
}

/// Which of the two switched runs carries a change of the same sign as the model's, in words.
fn attribution(name: &str, full: f64, stiff: f64, prof: f64) -> String {
    let words = format!(
        "{name} changes by {} with both mechanisms, {} with the worn beam stiffness only \
         (deviations off), {} with the worn profile only (unworn beam stiffness)",
        pct(full),
        pct(stiff),
        pct(prof)
    );
    let cause = if (full.signum() == prof.signum()) && prof.abs() >= stiff.abs() {
        "the change comes from the worn profile, which moves load between the pairs"
    } else if full.signum() == stiff.signum() && stiff.abs() > prof.abs() {
        "the change comes from the loss of beam stiffness"
    } else {
        "neither mechanism alone gives the change; they interact"
    };
    format!("{words}: {cause}")
}

/// The claims (a)–(j) measured on `r`.
fn claims(v: &ValidScenario, r: &Reproduction) -> Vec<Claim> {
    let mut out = Vec::new();
    let (first, last) = (&r.wear[0], &r.wear[r.wear.len() - 1]);
    let um = |m: f64| m * 1e6;
    // (a) wear depth along the flank
    let pr = [
        v.pair().pinion.working_pitch_radius,
        v.pair().gear.working_pitch_radius,
    ];
    let (pb, pp, pa) = pitch_profile(&last.pinion, pr[0]);
    let (gb, gp, ga) = pitch_profile(&last.gear, pr[1]);
    let a_ok = pp < 0.5 * pb.min(pa) && gp < 0.5 * gb.min(ga);
    out.push(Claim {
        id: 'a',
        figure: "117.3",
        statement: "Wear depth falls toward the pitch point and rises again beyond it.",
        measured: format!(
            "at {:.1e} revolutions: pinion {:.2} µm (largest below the pitch point) → {:.2} µm \
             (at it) → {:.2} µm (largest above); gear {:.2} → {:.2} → {:.2} µm",
            last.revolutions,
            um(pb),
            um(pp),
            um(pa),
            um(gb),
            um(gp),
            um(ga)
        ),
        verdict: if a_ok {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: "sliding vanishes at the pitch point (Archard's depth ∝ p·s)".into(),
    });
    // (b) beam mesh stiffness with wear, by zone
    let z0 = ZoneSummary::new(
        &first.geometric.k_n_per_m,
        &first.geometric.pairs_in_contact,
    );
    let z1 = ZoneSummary::new(&last.geometric.k_n_per_m, &last.geometric.pairs_in_contact);
    let (ds, dd) = (
        z1.single_mean - z0.single_mean,
        z1.double_mean - z0.double_mean,
    );
    let b_ok = z1.mean < z0.mean && dd < ds;
    out.push(Claim {
        id: 'b',
        figure: "117.3",
        statement: "Mesh stiffness falls with wear, more in the double-contact zone.",
        measured: format!(
            "beam TVMS mean {:.4e} → {:.4e} N/m ({}); single zone {:+.3e} N/m ({}), double \
             zone {:+.3e} N/m ({})",
            z0.mean,
            z1.mean,
            pct(change(z0.mean, z1.mean)),
            ds,
            pct(ds / z0.single_mean),
            dd,
            pct(dd / z0.double_mean)
        ),
        verdict: if b_ok {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: "two thinned teeth share the double zone, so its loss in N/m is the larger".into(),
    });
    let t0 = &r.trend[0];
    let tn = &r.trend[r.trend.len() - 1];
    let s_n = &r.stiffness_only[r.stiffness_only.len() - 1];
    let p_n = &r.profile_only[r.profile_only.len() - 1];
    // (c) DTE grows
    let c_ok = tn.dte_mean_m.abs() > t0.dte_mean_m.abs();
    out.push(Claim {
        id: 'c',
        figure: "117.5",
        statement: "The relative displacement (DTE) grows with wear.",
        measured: format!(
            "mean DTE {:.3} → {:.3} µm, mesh-cycle peak-to-peak {:.3} → {:.3} µm",
            um(t0.dte_mean_m),
            um(tn.dte_mean_m),
            um(t0.dte_ptp_m),
            um(tn.dte_ptp_m)
        ),
        verdict: if c_ok {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: format!(
            "the worn profile is a rigid offset the teeth must close: mean DTE with the profile \
             only {:.3} µm, with the stiffness only {:.3} µm",
            um(p_n.dte_mean_m),
            um(s_n.dte_mean_m)
        ),
    });
    // (d) μ shows no obvious change
    let dmu = change(t0.mu_mean, tn.mu_mean);
    out.push(Claim {
        id: 'd',
        figure: "117.5",
        statement: "The friction coefficient shows no obvious change with wear.",
        measured: format!(
            "mean μ {:.4} → {:.4} ({})",
            t0.mu_mean,
            tn.mu_mean,
            pct(dmu)
        ),
        verdict: if dmu.abs() < 0.05 {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: "μ (Xu 2007) depends on the load and speeds of a pair, which wear of a few µm \
                 hardly changes (agreement threshold: under 5 %)"
            .into(),
    });
    // (e) dynamic mesh stiffness rises slightly
    let (ke, kse, kpe) = (
        change(t0.k_mesh_mean_n_per_m, tn.k_mesh_mean_n_per_m),
        change(t0.k_mesh_mean_n_per_m, s_n.k_mesh_mean_n_per_m),
        change(t0.k_mesh_mean_n_per_m, p_n.k_mesh_mean_n_per_m),
    );
    out.push(Claim {
        id: 'e',
        figure: "117.6",
        statement: "The dynamic mesh stiffness rises slightly with wear.",
        measured: format!(
            "mean k_m over the pairs in contact {:.4e} → {:.4e} N/m ({})",
            t0.k_mesh_mean_n_per_m,
            tn.k_mesh_mean_n_per_m,
            pct(ke)
        ),
        verdict: if ke > 0.0 {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: {
            let onset = r.trend.iter().position(|p| p.contact_loss_fraction > 0.0);
            let mut w = attribution("k_m", ke, kse, kpe);
            match onset {
                Some(i) if i > 0 => {
                    let before = change(t0.k_mesh_mean_n_per_m, r.trend[i - 1].k_mesh_mean_n_per_m);
                    w += &format!(
                        ". Up to {:.2e} revolutions, before any loaded pair leaves contact, k_m \
                         changes by {}; from {:.2e} revolutions worn pairs lose contact \
                         ({:.1} % of the time at the last age) and k_m, which counts only the \
                         pairs in contact, falls",
                        r.trend[i - 1].revolutions,
                        pct(before),
                        r.trend[i].revolutions,
                        100.0 * tn.contact_loss_fraction
                    );
                }
                _ => w += ". No loaded pair leaves contact at any age",
            }
            w
        },
    });
    // (f) friction force falls slightly
    let (fe, fse, fpe) = (
        change(t0.friction_rms_n, tn.friction_rms_n),
        change(t0.friction_rms_n, s_n.friction_rms_n),
        change(t0.friction_rms_n, p_n.friction_rms_n),
    );
    out.push(Claim {
        id: 'f',
        figure: "117.6",
        statement: "The friction force falls slightly with wear.",
        measured: format!(
            "RMS net friction force {:.2} → {:.2} N ({})",
            t0.friction_rms_n,
            tn.friction_rms_n,
            pct(fe)
        ),
        verdict: if fe < 0.0 {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: format!(
            "{}. In double contact the two pairs lie on either side of the pitch point, so \
             their friction forces oppose; the mean load imbalance |F_a − F_b|/(F_a + F_b) of \
             the two pairs rises from {:.3} (unworn) to {:.3} (last age) ({:.3} with the worn \
             profile only, {:.3} with the beam stiffness only), so less of their friction \
             cancels, while the mean μ changes by only {}",
            attribution("the friction force", fe, fse, fpe),
            t0.double_imbalance,
            tn.double_imbalance,
            p_n.double_imbalance,
            s_n.double_imbalance,
            pct(dmu)
        ),
    });
    // (g) harmonics visible in 0–7 kHz, falling with order
    let sp = &r.spectra[0];
    let fm = r.mesh_frequency_hz;
    let orders = (sp.frequency_hz.last().copied().unwrap_or(0.0) / fm).floor() as usize;
    let amp_at = |h: usize| -> f64 {
        let f = h as f64 * fm;
        sp.frequency_hz
            .iter()
            .zip(&sp.gear_y)
            .filter(|(x, _)| (**x - f).abs() <= 0.02 * fm)
            .fold(0.0f64, |m, (_, a)| m.max(*a))
    };
    let amps: Vec<f64> = (1..=orders).map(amp_at).collect();
    let mut sorted = sp.gear_y.clone();
    sorted.sort_by(f64::total_cmp);
    let floor = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    let visible = amps.iter().take(5).all(|&a| a > 10.0 * floor);
    let falling = amps.windows(2).take(2).all(|w| w[1] < w[0]);
    let hmax = argmax(&amps) + 1;
    let fmax = hmax as f64 * fm;
    let near = r
        .modes
        .iter()
        .min_by(|a, b| {
            (a.frequency_hz - fmax)
                .abs()
                .total_cmp(&(b.frequency_hz - fmax).abs())
        })
        .map_or(f64::NAN, |m| m.frequency_hz);
    out.push(Claim {
        id: 'g',
        figure: "117.7",
        statement: "Mesh harmonics are clearly visible in 0–7 kHz and fall with harmonic order.",
        measured: format!(
            "unworn ÿ_g: 1×–3× = {:.3}, {:.3}, {:.3} m/s²; harmonics 1–5 are {} 10× the median \
             spectral level ({:.2e} m/s²); the largest is {}× ({:.0} Hz, {:.3} m/s²)",
            amps[0],
            amps[1],
            amps[2],
            if visible {
                "all above"
            } else {
                "not all above"
            },
            floor,
            hmax,
            fmax,
            amps[hmax - 1]
        ),
        verdict: if visible && falling {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: if falling {
            "the stiffness fluctuation's Fourier series falls with order".into()
        } else {
            format!(
                "the {hmax}× harmonic at {fmax:.0} Hz lies {:.1} % from the natural frequency \
                 {near:.0} Hz, which amplifies it; the ideal involute's stepwise stiffness \
                 (no tip relief in this model) excites high orders strongly",
                100.0 * (fmax - near).abs() / near
            )
        },
    });
    // (h) 1× and 2× grow; (i) 3× first grows, then falls
    let series =
        |pts: &[StatePoint], h: usize| -> Vec<f64> { pts.iter().map(|p| p.harmonics[h]).collect() };
    let describe = |h: usize| {
        let (m, s, p) = (
            series(&r.trend, h),
            series(&r.stiffness_only, h),
            series(&r.profile_only, h),
        );
        let dist = |a: &[f64]| -> f64 { a.iter().zip(&m).map(|(x, y)| (x - y).powi(2)).sum() };
        let whose = if dist(&p) < dist(&s) {
            "the model's trend follows the worn profile's"
        } else {
            "the model's trend follows the beam stiffness's"
        };
        (
            shape(&m),
            format!(
                "{}× of ÿ_g: {} m/s² ({})",
                h + 1,
                trend_words(&m),
                shape(&m)
            ),
            format!(
                "with the worn beam stiffness only {}× goes {} ({}), with the worn profile \
                 only {} ({}): {whose}",
                h + 1,
                brief(&s),
                shape(&s),
                brief(&p),
                shape(&p)
            ),
        )
    };
    let (s1, m1, w1) = describe(0);
    let (s2, m2, w2) = describe(1);
    let h_ok = s1 == "rises" && s2 == "rises";
    out.push(Claim {
        id: 'h',
        figure: "117.8",
        statement: "The 1× and 2× mesh harmonics grow with revolutions.",
        measured: format!("{m1}; {m2}"),
        verdict: if h_ok {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: {
            let m: Vec<f64> = series(&r.trend, 0);
            let i = argmin(&m);
            let ste0 = r.wear[0].loaded.mean_transmission_error_m;
            let onset = r.trend.iter().find(|p| p.contact_loss_fraction > 0.0);
            format!(
                "{w1}; {w2}. 1× is least at {:.2e} revolutions, where the deepest wear is {:.2} µm \
                 against the unworn pair's mean static transmission error of {:.2} µm: wear \
                 is deepest at the ends of the path of contact (both dedenda), where a tip \
                 relief removes material, and the usual design rule sets a relief near the \
                 static deflection at the design load to minimise the mesh excitation; deeper \
                 wear exceeds the deflection and a worn pair unloads \
                 early ({})",
                r.trend[i].revolutions,
                um(r.trend[i].max_wear_depth_m),
                um(ste0),
                onset.map_or(
                    "no loaded pair leaves contact in the run".into(),
                    |p| format!(
                        "dynamic contact loss from {:.2e} revolutions",
                        p.revolutions
                    )
                )
            )
        },
    });
    let (s3, m3, w3) = describe(2);
    out.push(Claim {
        id: 'i',
        figure: "117.8",
        statement: "The 3× mesh harmonic first grows, then falls.",
        measured: m3,
        verdict: if s3 == "rises, then falls" {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: w3,
    });
    // (j) TSA harmonics grow with operating time
    let (j0, jn) = (&r.rig[0], &r.rig[r.rig.len() - 1]);
    let grows: Vec<bool> = (0..3).map(|h| jn.tsa[h] > j0.tsa[h]).collect();
    out.push(Claim {
        id: 'j',
        figure: "117.10",
        statement: "TSA magnitudes of the first three mesh harmonics grow with operating time.",
        measured: format!(
            "TSA of the rig ({:.0} revolutions each): 1× {:.3} → {:.3}, 2× {:.3} → {:.3}, 3× \
             {:.3} → {:.3} m/s² from {:.1e} to {:.1e} revolutions",
            r.rig_revolutions,
            j0.tsa[0],
            jn.tsa[0],
            j0.tsa[1],
            jn.tsa[1],
            j0.tsa[2],
            jn.tsa[2],
            j0.revolutions,
            jn.revolutions
        ),
        verdict: if grows.iter().all(|&g| g) {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        reason: "TSA recovers the model's harmonics (see Fig. 117.8) through noise and speed \
                 fluctuation; its trend follows theirs"
            .into(),
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trend_shapes_are_named_by_their_extremes() {
        assert_eq!(shape(&[1.0, 2.0, 3.0]), "rises");
        assert_eq!(shape(&[3.0, 2.0, 1.0]), "falls");
        assert_eq!(shape(&[1.0, 0.5, 2.0]), "falls, then rises");
        assert_eq!(shape(&[1.0, 3.0, 2.0]), "rises, then falls");
        // a dip below 1 % of the largest value is not a turn
        assert_eq!(shape(&[1.0, 0.995, 2.0]), "rises");
    }

    #[test]
    fn mesh_cycle_bins_by_the_phase_of_the_pinion_angle() {
        let z = 19u32;
        let period = std::f64::consts::TAU / f64::from(z);
        let n = 40_000;
        let bins = 50;
        let angle: Vec<f64> = (0..n)
            .map(|i| 0.3 + 7.0 * period * i as f64 / n as f64)
            .collect();
        let wave = |th: f64| (std::f64::consts::TAU * (th - 0.3) / period).sin();
        let s = DynamicsResult {
            dte_m: angle.iter().map(|&t| wave(t)).collect(),
            mu: vec![0.05; n],
            k_mesh_n_per_m: vec![3e8; n],
            friction_force_n: angle.iter().map(|&t| 2.0 * wave(t)).collect(),
            pinion_angle_rad: angle,
            ..DynamicsResult::default()
        };
        let c = mesh_cycle(&s, 0.0, z, bins);
        assert_eq!(c.phase.len(), bins);
        for (k, ph) in c.phase.iter().enumerate() {
            let exact = (std::f64::consts::TAU * ph).sin();
            // the bin mean of a sine is sinc(π/bins) times its centre value
            let sinc =
                (std::f64::consts::PI / bins as f64).sin() / (std::f64::consts::PI / bins as f64);
            assert!(
                (c.dte_m[k] - sinc * exact).abs() < 2e-3,
                "bin {k}: {} vs {}",
                c.dte_m[k],
                exact
            );
            assert!((c.friction_force_n[k] - 2.0 * c.dte_m[k]).abs() < 1e-12);
            assert!((c.mu[k] - 0.05).abs() < 1e-15);
        }
    }

    #[test]
    fn double_contact_imbalance_counts_only_two_loaded_pairs() {
        let mut f = [0.0; crate::dynamics::MAX_PAIRS];
        let mut rows = Vec::new();
        f[0] = 3.0;
        f[1] = 1.0;
        rows.push(f); // two pairs: (3 − 1)/4 = 0.5
        let mut g = [0.0; crate::dynamics::MAX_PAIRS];
        g[1] = 5.0;
        rows.push(g); // one pair: not counted
        let mut h = [0.0; crate::dynamics::MAX_PAIRS];
        h[1] = 2.0;
        h[2] = 2.0;
        rows.push(h); // balanced: 0
        let s = DynamicsResult {
            pair_force_n: rows,
            ..DynamicsResult::default()
        };
        assert!((double_imbalance(&s) - 0.25).abs() < 1e-15);
        assert_eq!(double_imbalance(&DynamicsResult::default()), 0.0);
    }

    #[test]
    fn attribution_names_the_mechanism_that_carries_the_change() {
        assert!(attribution("x", 0.17, -0.004, 0.17).contains("worn profile"));
        assert!(attribution("x", -0.01, -0.012, 0.001).contains("beam stiffness"));
        assert!(attribution("x", 0.1, -0.05, -0.05).contains("interact"));
    }

    #[test]
    fn pitch_profile_finds_the_dip_and_the_two_peaks() {
        let radius: Vec<f64> = (0..11).map(|i| 1.0 + 0.1 * f64::from(i)).collect();
        let depth: Vec<f64> = radius.iter().map(|r| (r - 1.5f64).abs() * 10.0).collect();
        let f = FlankDepth {
            roll: vec![0.0; 11],
            radius_m: radius,
            depth_m: depth,
            max_depth_m: 5.0,
            max_at_roll: 0.0,
            max_at_radius_m: 1.0,
        };
        let (below, at, above) = pitch_profile(&f, 1.5);
        assert!((below - 5.0).abs() < 1e-12 && at.abs() < 1e-12 && (above - 5.0).abs() < 1e-12);
    }
}
