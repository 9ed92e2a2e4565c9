//! Virtual test rig: turns a simulated steady-state response into a recording such as an
//! accelerometer and a tachometer on a real rig would give (docs/model.md §8).
//!
//! 1. The simulated signal is taken as a function of the **pinion angle**: it is resampled at
//!    N equal angle steps over the K whole pinion revolutions it spans
//!    ([`crate::signal::spectrum::angle_resample`]) and extended periodically (the model's teeth
//!    are identical, so the steady state repeats every pinion revolution). A recording longer
//!    than the simulated record repeats it: TSA over more revolutions than were simulated
//!    adds no independent revolutions (simulate as long as the recording to avoid that).
//! 2. The rig's pinion turns at Ω(t) = Ω₀ (1 + ε f(t)) with |f| ≤ 1: a sine at a set frequency
//!    or slow random variation (a sum of eight sines of random frequency below a set bandwidth
//!    and random phase, scaled to a peak of 1). The angle θ(t) = ∫Ω dt is integrated in closed
//!    form, and the vibration at rig time t is the angle-domain signal at θ(t) (periodic
//!    Catmull–Rom interpolation) — speed fluctuation is applied by **resampling**, never by
//!    relabelling time. The response is quasi-steady: its amplitude is that at the mean speed.
//! 3. Interfering tones (e.g. another shaft's mesh) A_i sin(2π f_i t + φ_i), A_i given as a
//!    fraction of the clean signal's RMS, are added; then Gaussian noise of standard deviation
//!    σ = RMS(clean)/10^(SNR/20).
//! 4. The tach is a square wave of `pulses_per_rev` pulses per revolution of the chosen shaft,
//!    0 V low and `tach_high_v` high, duty 50 %, with linear edges of `tach_rise_s` (a real
//!    sensor's finite slope, which also carries the edge position between samples).
//!
//! Between 1 and 2 the periodic table passes the transfer path, the sensor and the
//! acquisition's anti-alias filter ([`super::transfer`], docs/model.md §10.1); the noise of 3
//! is relative to that sensor signal.
//!
//! A fixed seed (ChaCha8, portable across platforms) makes every recording reproducible.

use super::transfer::{Sensor, TransferPath};
use crate::signal::Recording;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rand_distr::{Distribution, Normal};
use std::f64::consts::TAU;

/// The shaft the tach sits on and TSA follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shaft {
    /// Input (pinion) shaft.
    Pinion,
    /// Output (gear) shaft.
    Gear,
}

/// Which simulated acceleration the accelerometer sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// ÿ of the gear bearing [m/s²].
    GearY,
    /// ÿ of the pinion bearing [m/s²].
    PinionY,
}

/// Shape of the speed fluctuation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fluctuation {
    /// f(t) = sin(2π f t), f in Hz.
    Sine {
        /// Frequency of the speed variation [Hz].
        frequency_hz: f64,
    },
    /// Slow random variation, content below the bandwidth.
    Random {
        /// Highest frequency of the variation [Hz].
        bandwidth_hz: f64,
    },
}

/// An interfering tone.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tone {
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// Amplitude as a fraction of the clean signal's RMS [-].
    pub relative_amplitude: f64,
}

/// Settings of the virtual rig.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RigSettings {
    /// Accelerometer channel.
    pub channel: Channel,
    /// Shaft with the tach.
    pub shaft: Shaft,
    /// Tach pulses per revolution of that shaft [-].
    pub pulses_per_rev: usize,
    /// Length of the recording in revolutions of that shaft [-].
    pub revolutions: f64,
    /// Sensor sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Peak speed fluctuation ε as a fraction of the mean speed [-] (0.05 = ±5 %).
    pub speed_fluctuation: f64,
    /// Shape of the fluctuation.
    pub fluctuation: Fluctuation,
    /// Signal-to-noise ratio [dB]; `None` for no noise.
    pub snr_db: Option<f64>,
    /// Noise standard deviation [unit of the channel, m/s²], in place of the SNR when given (a
    /// series of recordings with one sensor's noise: the pipeline's rig-and-TSA run over a wear
    /// sweep sets it from the first); `None`: from the SNR.
    #[serde(default)]
    pub noise_sigma: Option<f64>,
    /// Interfering tones.
    pub tones: Vec<Tone>,
    /// Tach high level [V].
    pub tach_high_v: f64,
    /// Tach edge rise/fall time [s].
    pub tach_rise_s: f64,
    /// Seed of the random generator.
    pub seed: u64,
    /// Structure between the bearing and the sensor (docs/model.md §10.1).
    #[serde(default = "default_transfer")]
    pub transfer: TransferPath,
    /// The accelerometer.
    #[serde(default = "default_sensor")]
    pub sensor: Sensor,
    /// Anti-alias filter of the acquisition (flat to 0.4 f_s, nothing above 0.5 f_s, at the
    /// highest speed).
    #[serde(default = "default_anti_alias")]
    pub anti_alias: bool,
}

fn default_transfer() -> TransferPath {
    TransferPath::generic_housing()
}

fn default_sensor() -> Sensor {
    Sensor::GENERAL_PURPOSE
}

fn default_anti_alias() -> bool {
    true
}

impl RigSettings {
    /// Gain of the transfer path and sensor at `f_hz`, |T(f) S(f)| [-] (the anti-alias filter
    /// excluded: it is flat below 0.4 f_s, where mesh harmonics are compared).
    pub fn gain_at(&self, f_hz: f64) -> f64 {
        (self.transfer.response(f_hz) * self.sensor.response(f_hz)).norm()
    }

    /// The rig with no transfer path, an ideal sensor and no anti-alias filter: the sensor
    /// sees the bearing acceleration itself (the rig of earlier releases).
    pub fn direct(self) -> Self {
        Self {
            transfer: TransferPath::None,
            sensor: Sensor::IDEAL,
            anti_alias: false,
            ..self
        }
    }
}

impl Default for RigSettings {
    fn default() -> Self {
        Self {
            channel: Channel::GearY,
            shaft: Shaft::Pinion,
            pulses_per_rev: 1,
            revolutions: 60.0,
            sample_rate_hz: 50_000.0,
            speed_fluctuation: 0.02,
            fluctuation: Fluctuation::Sine { frequency_hz: 1.0 },
            snr_db: Some(10.0),
            noise_sigma: None,
            tones: vec![],
            tach_high_v: 5.0,
            tach_rise_s: 40e-6,
            seed: 2009,
            transfer: default_transfer(),
            sensor: default_sensor(),
            anti_alias: default_anti_alias(),
        }
    }
}

/// Errors of the virtual rig.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigError {
    /// A setting out of range.
    #[error("rig {field} = {value}: must be {allowed}")]
    BadSetting {
        /// Setting name.
        field: &'static str,
        /// Value given.
        value: f64,
        /// Allowed range in words.
        allowed: &'static str,
    },
    /// The simulated signal is too short or its angle does not increase.
    #[error(
        "the simulated signal spans {0:.4} pinion revolutions; the rig needs at least one whole: raise numerics.analysis_revolutions (a loaded pinion turns slightly slower than its nominal speed, so one nominal revolution of response is a little less than one)"
    )]
    TooShort(f64),
}

/// A virtual recording and what it was made from.
#[derive(Debug, Clone, PartialEq)]
pub struct RigRecording {
    /// Vibration [m/s²] and tach [V] at the sensor rate.
    pub recording: Recording,
    /// Tach pulses per revolution [-].
    pub pulses_per_rev: usize,
    /// Teeth on the tach shaft (its mesh order) [-].
    pub shaft_teeth: u32,
    /// Mean speed of the tach shaft [rpm].
    pub mean_speed_rpm: f64,
    /// Noise standard deviation added [m/s²].
    pub noise_sigma: f64,
    /// RMS of the sensor signal before tones and noise, the SNR's reference [m/s²].
    pub signal_rms: f64,
    /// The tach shaft's angle at the start of the recording's first tach pulse edge (a
    /// trigger on the edge adds the shaft's turn during `tach_rise_s`), in the dynamics' frame
    /// (pinion angle θ_p of the simulated signals; the gear's θ_p·z₁/z₂), reduced to [0, 2π)
    /// [rad]: the TSA's angle 0. Tooth k of the tach shaft's gear enters contact at its shaft
    /// angle 2πk/z (mesh cycle n has pinion tooth n mod z₁ and gear tooth n mod z₂,
    /// docs/model.md §17), so at TSA angle (2πk/z − this) mod 2π.
    pub first_pulse_shaft_angle_rad: f64,
    /// What the record cannot be, when the simulated signal was shorter than it needs (a gear
    /// train's period longer than the simulated record); `None` when exact.
    pub note: Option<String>,
}

fn bad(field: &'static str, value: f64, allowed: &'static str) -> RigError {
    RigError::BadSetting {
        field,
        value,
        allowed,
    }
}

fn check(s: &RigSettings) -> Result<(), RigError> {
    if !(1..=10_000).contains(&s.pulses_per_rev) {
        return Err(bad(
            "pulses per rev",
            s.pulses_per_rev as f64,
            "in [1, 10000]",
        ));
    }
    if !(s.revolutions.is_finite() && (1.0..=100_000.0).contains(&s.revolutions)) {
        return Err(bad("revolutions", s.revolutions, "in [1, 1e5]"));
    }
    if !(s.sample_rate_hz.is_finite() && (100.0..=1e7).contains(&s.sample_rate_hz)) {
        return Err(bad("sample rate", s.sample_rate_hz, "in [100 Hz, 10 MHz]"));
    }
    if !(s.speed_fluctuation.is_finite() && (0.0..=0.5).contains(&s.speed_fluctuation)) {
        return Err(bad("speed fluctuation", s.speed_fluctuation, "in [0, 0.5]"));
    }
    let f = match s.fluctuation {
        Fluctuation::Sine { frequency_hz }
        | Fluctuation::Random {
            bandwidth_hz: frequency_hz,
        } => frequency_hz,
    };
    if !(f.is_finite() && f > 0.0 && f <= 1e4) {
        return Err(bad("fluctuation frequency", f, "in (0, 10 kHz]"));
    }
    if let Some(snr) = s.snr_db
        && !(snr.is_finite() && (-40.0..=200.0).contains(&snr))
    {
        return Err(bad("SNR", snr, "in [−40, 200] dB"));
    }
    if let Some(sigma) = s.noise_sigma
        && !(sigma.is_finite() && sigma >= 0.0)
    {
        return Err(bad("noise σ", sigma, "finite and ≥ 0"));
    }
    for t in &s.tones {
        if !(t.frequency_hz.is_finite() && t.frequency_hz >= 0.0) {
            return Err(bad("tone frequency", t.frequency_hz, "finite and ≥ 0 Hz"));
        }
        if !(t.relative_amplitude.is_finite() && (0.0..=1e3).contains(&t.relative_amplitude)) {
            return Err(bad("tone amplitude", t.relative_amplitude, "in [0, 1000]"));
        }
    }
    if !(s.tach_high_v.is_finite() && s.tach_high_v > 0.0) {
        return Err(bad("tach high level", s.tach_high_v, "> 0 V"));
    }
    if !(s.tach_rise_s.is_finite() && s.tach_rise_s >= 0.0) {
        return Err(bad("tach rise time", s.tach_rise_s, "≥ 0 s"));
    }
    if let TransferPath::Frf(points) = &s.transfer {
        if points.len() < 2 || points.len() > 1_000_000 {
            return Err(bad("FRF points", points.len() as f64, "2 to 10⁶"));
        }
        for w in points.windows(2) {
            if w[1].frequency_hz.partial_cmp(&w[0].frequency_hz)
                != Some(std::cmp::Ordering::Greater)
            {
                return Err(bad(
                    "FRF frequency",
                    w[1].frequency_hz,
                    "increasing from one point to the next",
                ));
            }
        }
        for p in points {
            if !(p.frequency_hz.is_finite() && p.frequency_hz >= 0.0) {
                return Err(bad("FRF frequency", p.frequency_hz, "≥ 0 Hz"));
            }
            if !(p.magnitude.is_finite() && p.magnitude >= 0.0 && p.magnitude <= 1e6) {
                return Err(bad("FRF magnitude", p.magnitude, "in [0, 1e6]"));
            }
            if !p.phase_rad.is_finite() {
                return Err(bad("FRF phase", p.phase_rad, "a finite number"));
            }
        }
    }
    if let TransferPath::Modes(modes) = &s.transfer {
        if modes.len() > 100 {
            return Err(bad("structural modes", modes.len() as f64, "at most 100"));
        }
        for m in modes {
            if !(m.frequency_hz.is_finite() && m.frequency_hz > 0.0 && m.frequency_hz <= 1e7) {
                return Err(bad("mode frequency", m.frequency_hz, "in (0, 10 MHz]"));
            }
            if !(m.damping.is_finite() && m.damping > 0.0 && m.damping <= 1.0) {
                return Err(bad("mode damping", m.damping, "in (0, 1]"));
            }
            if !(m.gain.is_finite() && m.gain.abs() <= 1e3) {
                return Err(bad("mode gain", m.gain, "finite, |g| ≤ 1000"));
            }
        }
    }
    if let Some(f) = s.sensor.resonance_hz
        && !(f.is_finite() && f > 0.0 && f <= 1e7)
    {
        return Err(bad("sensor resonance", f, "in (0, 10 MHz]"));
    }
    if !(s.sensor.resonance_damping.is_finite()
        && s.sensor.resonance_damping > 0.0
        && s.sensor.resonance_damping <= 1.0)
    {
        return Err(bad(
            "sensor damping",
            s.sensor.resonance_damping,
            "in (0, 1]",
        ));
    }
    if let Some(f) = s.sensor.bandwidth_hz
        && !(f.is_finite() && f > 0.0 && f <= 1e7)
    {
        return Err(bad("sensor bandwidth", f, "in (0, 10 MHz]"));
    }
    Ok(())
}

/// Speed variation f(t), |f| ≤ 1, and its integral F(t) = ∫₀ᵗ f dt [s].
struct SpeedProfile {
    /// (angular frequency [rad/s], amplitude, phase [rad]) of each sine.
    parts: Vec<(f64, f64, f64)>,
}

impl SpeedProfile {
    fn new(fl: Fluctuation, duration: f64, rng: &mut ChaCha8Rng) -> Self {
        let unif = |r: &mut ChaCha8Rng| (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        match fl {
            Fluctuation::Sine { frequency_hz } => Self {
                parts: vec![(TAU * frequency_hz, 1.0, 0.0)],
            },
            Fluctuation::Random { bandwidth_hz } => {
                let parts: Vec<_> = (0..8)
                    .map(|_| {
                        let f = bandwidth_hz * (0.05 + 0.95 * unif(rng));
                        (TAU * f, 1.0, TAU * unif(rng))
                    })
                    .collect();
                let mut p = Self { parts };
                // scale to a peak of 1 over the record (sampled finely enough for the band)
                let n = ((duration * bandwidth_hz * 40.0).ceil() as usize).clamp(100, 1_000_000);
                let peak = (0..=n)
                    .map(|i| p.f(duration * i as f64 / n as f64).abs())
                    .fold(0.0, f64::max);
                if peak > 0.0 {
                    for q in &mut p.parts {
                        q.1 /= peak;
                    }
                }
                p
            }
        }
    }
    fn f(&self, t: f64) -> f64 {
        self.parts
            .iter()
            .map(|(w, a, ph)| a * (w * t + ph).sin())
            .sum()
    }
    fn integral(&self, t: f64) -> f64 {
        self.parts
            .iter()
            .map(|(w, a, ph)| a * (ph.cos() - (w * t + ph).cos()) / w)
            .sum()
    }
}

/// Periodic Catmull–Rom interpolation of `y` at fractional index u (wraps at the ends).
fn periodic_cubic(y: &[f64], u: f64) -> f64 {
    let n = y.len();
    let fl = u.floor();
    let t = u - fl;
    let i = (fl as i64).rem_euclid(n as i64) as usize;
    let at = |k: usize| y[k % n];
    let (p0, p1, p2, p3) = (at(i + n - 1), at(i), at(i + 1), at(i + 2));
    0.5 * (2.0 * p1
        + (-p0 + p2) * t
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t
        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t * t * t)
}

/// Records the simulated response `signals` of a pair with `teeth` = [z_pinion, z_gear] on the
/// virtual rig (see the module docs).
pub fn record(
    signals: &crate::dynamics::DynamicsResult,
    teeth: [u32; 2],
    settings: &RigSettings,
) -> Result<RigRecording, RigError> {
    record_with_noise_stream(signals, teeth, settings, 0)
}

/// [`record`] with the noise drawn from stream `noise_stream` of the seed's generator (0: the
/// seed's own, as [`record`]): the same speed profile and tones, independent noise — another
/// recording of the same rig, e.g. each wear checkpoint of a series (recordings made at
/// different ages do not share their noise).
pub fn record_with_noise_stream(
    signals: &crate::dynamics::DynamicsResult,
    teeth: [u32; 2],
    settings: &RigSettings,
    noise_stream: u64,
) -> Result<RigRecording, RigError> {
    check(settings)?;
    let x = match settings.channel {
        Channel::GearY => &signals.accel_gear_y,
        Channel::PinionY => &signals.accel_pinion_y,
    };
    let (ratio, shaft_teeth) = match settings.shaft {
        Shaft::Pinion => (1.0, teeth[0]),
        Shaft::Gear => (teeth[0] as f64 / teeth[1] as f64, teeth[1]),
    };
    record_signal(
        Simulated {
            x,
            angle: &signals.pinion_angle_rad,
            time_s: &signals.time_s,
            sample_rate_hz: signals.sample_rate_hz,
            revolutions_per_s: signals.mean_pinion_revolutions_per_s().unwrap_or(0.0),
            noise_stream,
        },
        TachShaft {
            ratio,
            teeth: shaft_teeth,
            period_revs: 1,
        },
        settings,
    )
}

/// One simulated signal against the angle of the shaft it repeats with (the input shaft).
struct Simulated<'a> {
    x: &'a [f64],
    angle: &'a [f64],
    time_s: &'a [f64],
    sample_rate_hz: f64,
    /// Mean speed of that shaft [rev/s].
    revolutions_per_s: f64,
    /// The random generator's stream for the noise (0: the seed's own; another sensor of the
    /// same rig: its own stream, the same speed profile and tones).
    noise_stream: u64,
}

/// The shaft with the tach: its speed over the input's [-], its teeth (its mesh order) and the
/// input revolutions after which the whole signal repeats (1 for a pair; the train's period).
struct TachShaft {
    ratio: f64,
    teeth: u32,
    period_revs: usize,
}

/// The rig's steps 1–4 (module docs) on one simulated signal.
fn record_signal(
    sim: Simulated<'_>,
    on: TachShaft,
    settings: &RigSettings,
) -> Result<RigRecording, RigError> {
    let (angle, x) = (sim.angle, sim.x);
    let n = x.len().min(angle.len()).min(sim.time_s.len());
    if n < 4 {
        return Err(RigError::TooShort(0.0));
    }
    let span_revs = (angle[n - 1] - angle[0]) / TAU;
    let f_rev = sim.revolutions_per_s;
    if !(span_revs.is_finite() && span_revs >= 1.0 && f_rev > 0.0) {
        return Err(RigError::TooShort(span_revs));
    }
    // whole train periods when the record holds one; else whole input revolutions, and a note
    let periods = |k: usize| {
        if k >= on.period_revs {
            k - k % on.period_revs
        } else {
            k
        }
    };
    let omega0 = TAU * f_rev; // mean pinion speed [rad/s]
    // angle-domain table: the simulated samples themselves when a revolution is a whole
    // number of them (a mesh-locked run, whose first sample is on the first mark); otherwise
    // ≥ 2 points per simulated sample, a power of two per revolution, by interpolation
    let (table, k_revs, per_rev_in) =
        match crate::signal::spectrum::whole_samples_per_rev(&angle[..n]) {
            Some((per, revs)) => {
                let revs = periods(revs);
                (x[..per * revs].to_vec(), revs, per)
            }
            None => {
                let sim_per_rev = sim.sample_rate_hz * TAU / omega0;
                let per_rev = ((2.0 * sim_per_rev).max(64.0) as usize)
                    .next_power_of_two()
                    .min(1 << 16);
                let (mut t, k) =
                    crate::signal::spectrum::angle_resample(&x[..n], &angle[..n], per_rev);
                let k = periods(k);
                t.truncate(k * per_rev);
                (t, k, per_rev)
            }
        };
    if k_revs == 0 {
        return Err(RigError::TooShort(span_revs));
    }
    // transfer path, sensor and anti-alias filter, in the order domain at the mean speed; the
    // filtered table comes back band-limited at ≥ 8 points per rig sample (zero-padded
    // spectrum), so the cubic read-out between its points below adds no error of its own
    let rig_per_rev = settings.sample_rate_hz * TAU / omega0;
    let per_rev = per_rev_in.max(((8.0 * rig_per_rev).ceil() as usize).min(1 << 17));
    let table = super::transfer::apply_in_order_domain(
        &table,
        k_revs,
        per_rev * k_revs,
        omega0 / TAU,
        &settings.transfer,
        &settings.sensor,
        settings
            .anti_alias
            .then_some((settings.sample_rate_hz, 1.0 + settings.speed_fluctuation)),
    );
    let mean = table.iter().sum::<f64>() / table.len() as f64;
    let clean_rms = crate::signal::indicators::rms(&table);

    // rig time base
    let ratio = on.ratio;
    let shaft_omega0 = omega0 * ratio;
    let duration = settings.revolutions * TAU / shaft_omega0;
    let fs = settings.sample_rate_hz;
    let samples = (duration * fs).ceil() as usize + 1;
    if samples > 200_000_000 {
        return Err(bad(
            "length",
            samples as f64,
            "at most 2·10⁸ samples (fewer revolutions or a lower rate)",
        ));
    }
    let (mut rng, profile, tones) = generator(settings, duration, clean_rms, sim.noise_stream);
    let eps = settings.speed_fluctuation;
    let sigma = noise_sigma(settings, clean_rms);
    let ppr = settings.pulses_per_rev as f64;
    let high = settings.tach_high_v;
    let rise = settings.tach_rise_s;
    let mut vib = Vec::with_capacity(samples);
    let mut tach = Vec::with_capacity(samples);
    let table_len = table.len() as f64;
    for i in 0..samples {
        let t = i as f64 / fs;
        let theta = omega0 * (t + eps * profile.integral(t)); // pinion angle [rad]
        let u = (theta / TAU * per_rev as f64).rem_euclid(table_len);
        let mut v = periodic_cubic(&table, u) - mean;
        for (w, a, ph) in &tones {
            v += a * (w * t + ph).sin();
        }
        vib.push(v);
        // tach: pulse phase ψ (starting half a pulse in, on the low part)
        let psi = theta * ratio / TAU * ppr + 0.5;
        let frac = psi - psi.floor();
        let rate = ppr * shaft_omega0 * (1.0 + eps * profile.f(t)) / TAU; // pulses per s
        let level = if rise <= 0.0 {
            if frac < 0.5 { 1.0 } else { 0.0 }
        } else if frac < 0.5 {
            (frac / rate / rise).min(1.0)
        } else {
            1.0 - ((frac - 0.5) / rate / rise).min(1.0)
        };
        tach.push(high * level);
    }
    // the noise, sample by sample after the signal (the generator draws nothing else from
    // here on, so a recording and its noise-free twin plus `add_noise` are the same numbers)
    add_noise(&mut vib, sigma, &mut rng)?;
    Ok(RigRecording {
        recording: Recording {
            start_time: 0.0,
            sample_rate: fs,
            vibration: vib,
            tach: Some(tach),
        },
        pulses_per_rev: settings.pulses_per_rev,
        shaft_teeth: on.teeth,
        mean_speed_rpm: shaft_omega0 * 60.0 / TAU,
        noise_sigma: sigma,
        signal_rms: clean_rms,
        // the table starts at the first simulated sample's angle; the tach's first rising
        // edge is half a pulse pitch in (ψ = 1 above)
        first_pulse_shaft_angle_rad: (angle[0] * ratio + std::f64::consts::PI / ppr)
            .rem_euclid(TAU),
        note: (k_revs % on.period_revs != 0).then(|| {
            format!(
                "the gear train repeats every {} input-shaft revolutions, more than the {k_revs} simulated: the record repeats those, so the lines whose orders are not whole multiples of 1/{k_revs} of the input jump where it wraps (spread around their orders); simulate at least {} (numerics.analysis_revolutions) for an exact record",
                on.period_revs, on.period_revs
            )
        }),
    })
}

/// The rig's random generator of a recording of `duration` seconds: seeded, its speed profile
/// and tone phases drawn (tones relative to `clean_rms`), then switched to the noise's stream.
#[allow(
    clippy::type_complexity,
    reason = "a private triple of what the generator gives"
)]
fn generator(
    settings: &RigSettings,
    duration: f64,
    clean_rms: f64,
    noise_stream: u64,
) -> (ChaCha8Rng, SpeedProfile, Vec<(f64, f64, f64)>) {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let profile = SpeedProfile::new(settings.fluctuation, duration, &mut rng);
    let tones: Vec<(f64, f64, f64)> = settings
        .tones
        .iter()
        .map(|t| {
            let ph = TAU * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64);
            (TAU * t.frequency_hz, t.relative_amplitude * clean_rms, ph)
        })
        .collect();
    if noise_stream > 0 {
        rng.set_stream(noise_stream);
    }
    (rng, profile, tones)
}

/// The noise standard deviation of `settings` for a signal of RMS `clean_rms` [m/s²].
fn noise_sigma(settings: &RigSettings, clean_rms: f64) -> f64 {
    settings.noise_sigma.unwrap_or_else(|| {
        settings
            .snr_db
            .map_or(0.0, |snr| clean_rms / 10f64.powf(snr / 20.0))
    })
}

/// Adds Gaussian noise of standard deviation `sigma` to `vib`, sample by sample from `rng`.
fn add_noise(vib: &mut [f64], sigma: f64, rng: &mut ChaCha8Rng) -> Result<(), RigError> {
    if sigma > 0.0 {
        let normal = Normal::new(0.0, sigma).map_err(|_| bad("SNR", sigma, "finite"))?;
        for v in vib.iter_mut() {
            *v += normal.sample(rng);
        }
    } else if !sigma.is_finite() {
        return Err(bad("SNR", sigma, "finite"));
    }
    Ok(())
}

/// A pair's recording `clean`, made by [`record`] / [`record_with_noise_stream`] with no noise
/// (`snr_db` and `noise_sigma` `None`), with the noise `settings` give it (their SNR or σ,
/// their seed) from stream `noise_stream`: the same numbers as
/// [`record_with_noise_stream`] with `settings` and that stream (the signal, tach, speed
/// profile and tones depend on the seed and the settings only, the noise comes last), at the
/// cost of the noise alone — many noise seeds on one simulated and recorded signal. `settings`
/// must be those of `clean` but for the noise and the seed (not checked; the seed must not
/// change a random speed profile's or tones' draws: only with a sine fluctuation and no
/// tones is a new seed a new noise alone).
pub fn with_noise(
    clean: &RigRecording,
    settings: &RigSettings,
    noise_stream: u64,
) -> Result<RigRecording, RigError> {
    check(settings)?;
    let duration = settings.revolutions * 60.0 / clean.mean_speed_rpm.max(f64::MIN_POSITIVE);
    let (mut rng, _, _) = generator(settings, duration, clean.signal_rms, noise_stream);
    let sigma = noise_sigma(settings, clean.signal_rms);
    let mut out = clean.clone();
    add_noise(&mut out.recording.vibration, sigma, &mut rng)?;
    out.noise_sigma = sigma;
    Ok(out)
}

/// An accelerometer of a gear train's rig (docs/model.md §21.1): it sums every bearing's
/// acceleration along its stage's line of action, each times a weight (the share of that
/// bearing's vibration reaching the sensor's mounting, direction cosines included), then sees
/// the sum through its transfer path.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrainSensor {
    /// Per stage: the weights [driving gear's bearing, driven gear's bearing] [-].
    pub weights: Vec<[f64; 2]>,
    /// Its own transfer path; `None`: the rig settings' one.
    #[serde(default)]
    pub transfer: Option<TransferPath>,
}

impl TrainSensor {
    /// A sensor on the bearing of shaft `k` of an `n`-stage train: weight 1 on the gears that
    /// shaft carries (stage k's driven gear, stage k + 1's driving gear), 0 elsewhere. The
    /// two gears of one mesh move in opposite senses along its line of action (±F/k_b), so a
    /// sensor weighting both alike would cancel that mesh: a sensor is on one shaft's bearing.
    pub fn on_shaft(k: usize, n: usize) -> Self {
        let mut weights = vec![[0.0, 0.0]; n];
        if k > 0 && k <= n {
            weights[k - 1][1] = 1.0;
        }
        if k < n {
            weights[k][0] = 1.0;
        }
        Self {
            weights,
            transfer: None,
        }
    }

    /// The default sensor of an `n`-stage train's rig: on the second shaft's bearing (the
    /// first stage's driven gear, with the second stage's driving gear: both meshes of a
    /// two-stage train).
    pub fn default_for(n: usize) -> Self {
        Self::on_shaft(1, n)
    }

    /// A sensor weighting the bearings by `w` [-]: driving then driven gear of each of the
    /// `n` stages (2n finite numbers).
    pub fn from_weights(w: &[f64], n: usize) -> Result<Self, String> {
        if w.len() != 2 * n || w.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "give {} finite weights (driving and driven gear of each of the {n} stages)",
                2 * n
            ));
        }
        Ok(Self {
            weights: w.chunks(2).map(|c| [c[0], c[1]]).collect(),
            transfer: None,
        })
    }

    /// A sensor from its text: a shaft of `train` (1-based number or input / intermediate /
    /// output: [`Self::on_shaft`]) or comma-separated bearing weights ([`Self::from_weights`]).
    pub fn parse(spec: &str, train: &crate::signal::train::GearTrain) -> Result<Self, String> {
        let n = train.stages.len();
        if spec.contains(',') {
            let w: Vec<f64> = spec
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| format!("`{spec}`: weights must be numbers"))?;
            return Self::from_weights(&w, n).map_err(|e| format!("`{spec}`: {e}"));
        }
        Ok(Self::on_shaft(train.shaft_index(spec)?, n))
    }
}

/// Input-shaft revolutions after which every shaft of a train with `teeth` ([z_d, z_g] per
/// stage) has turned a whole number of times: the least common multiple of the denominators of
/// the shaft ratios Π z_d/z_g in lowest terms [-] (10 for 32/80 + 48/64: ratios 2/5, 3/10).
pub fn train_period_revolutions(teeth: &[[u32; 2]]) -> usize {
    fn gcd(a: u64, b: u64) -> u64 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let (mut num, mut den, mut period) = (1u64, 1u64, 1u64);
    for [d, g] in teeth {
        num *= u64::from(*d);
        den *= u64::from(*g);
        let c = gcd(num, den).max(1);
        num /= c;
        den /= c;
        period = period / gcd(period, den).max(1) * den;
    }
    period as usize
}

/// Records a gear train's simulated response on the virtual rig, one recording per sensor:
/// each sensor's weighted sum of the bearing accelerations (its own transfer path if it has
/// one), with the tach on shaft `tach_shaft` (0: the input; k: the shaft of stage k's driven
/// gear) and that shaft's speed; every sensor sees the same speed profile and tones, and
/// its own noise (sensor j: stream j of the seed's generator). The simulated signal is
/// a function of the input-shaft angle with the train's period
/// ([`train_period_revolutions`]; the simulated record must span one).
pub fn record_train(
    signals: &crate::dynamics::TrainResult,
    teeth: &[[u32; 2]],
    sensors: &[TrainSensor],
    tach_shaft: usize,
    settings: &RigSettings,
) -> Result<Vec<RigRecording>, RigError> {
    check(settings)?;
    if teeth.is_empty()
        || teeth.iter().flatten().any(|z| *z == 0)
        || teeth.len() != signals.bearings.len()
    {
        return Err(bad(
            "train",
            teeth.len() as f64,
            "one [driving, driven] tooth count (≥ 1) per simulated stage",
        ));
    }
    if tach_shaft > teeth.len() {
        return Err(bad(
            "tach shaft",
            tach_shaft as f64,
            "a shaft of the train, 0 (input) to the number of stages",
        ));
    }
    if sensors.is_empty() || sensors.len() > 16 {
        return Err(bad("accelerometers", sensors.len() as f64, "1 to 16"));
    }
    let ratio: f64 = teeth
        .iter()
        .take(tach_shaft)
        .map(|[d, g]| f64::from(*d) / f64::from(*g))
        .product();
    let shaft_teeth = match teeth.get(tach_shaft) {
        Some(t) => t[0],
        None => teeth[teeth.len() - 1][1],
    };
    let period = train_period_revolutions(teeth);
    let mut out = Vec::new();
    for (j, sensor) in sensors.iter().enumerate() {
        if sensor.weights.len() != signals.bearings.len()
            || sensor.weights.iter().flatten().any(|w| !w.is_finite())
        {
            return Err(bad(
                "accelerometer weights",
                sensor.weights.len() as f64,
                "two finite weights per stage",
            ));
        }
        // the samples every series has (a run finished early has fewer accelerations)
        let n = signals
            .bearings
            .iter()
            .map(|b| b.pinion_y.len().min(b.gear_y.len()))
            .fold(signals.time_s.len(), usize::min);
        let mut x = vec![0.0; n];
        for (b, [wd, wg]) in signals.bearings.iter().zip(&sensor.weights) {
            for ((v, p), g) in x.iter_mut().zip(&b.pinion_y).zip(&b.gear_y) {
                *v += wd * p + wg * g;
            }
        }
        let mut own = settings.clone();
        if let Some(t) = &sensor.transfer {
            own.transfer = t.clone();
        }
        out.push(record_signal(
            Simulated {
                x: &x,
                angle: &signals.shaft_angle_rad[0],
                time_s: &signals.time_s,
                sample_rate_hz: signals.sample_rate_hz,
                revolutions_per_s: signals.mean_shaft_revolutions_per_s(0).unwrap_or(0.0),
                noise_stream: j as u64,
            },
            TachShaft {
                ratio,
                teeth: shaft_teeth,
                period_revs: period,
            },
            &own,
        )?);
    }
    Ok(out)
}
