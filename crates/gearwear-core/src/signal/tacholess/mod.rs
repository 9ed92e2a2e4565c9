//! Shaft angle without a tachometer, from the phase of one mesh line of a gear train
//! (docs/model.md §8.3; phase demodulation after Bonnardot, El Badaoui, Randall, Danière &
//! Guillet 2005, MSSP 19:766–785; the ridge seed after the multi-step approach of Combet &
//! Gelman 2007, MSSP 21:2590–2606).
//!
//! 1. **Search.** A Welch amplitude spectrum of the record (Hann, 50 % overlap, resolution a
//!    tenth of the slowest shaft's order) is read along a comb of every mesh harmonic 1–3 of
//!    every stage of the train at input speeds within ±`search` of the nominal; each line
//!    counts as the log of its amplitude over the local floor (median over the neighbourhood),
//!    so a speed is found where the lines of all stages agree — a sideband, a fixed number of
//!    Hz off every harmonic, does not. The mean speed is the comb's maximum.
//! 2. **Carrier and band.** Each candidate line (stage, harmonic) gets a band: ±0.5 orders of
//!    the averaged shaft, narrowed to 0.8 of the distance to the nearest line of the train
//!    (other stages' mesh harmonics, sidebands ±1, ±2 orders of every shaft) whose amplitude
//!    is at least a tenth of the carrier's. The candidate with the largest line SNR times its
//!    band's share of ±0.5 orders (its score) is a candidate; the lowest harmonic within 6 dB of
//!    the best score is followed (the least spread by speed variation and the least prone to
//!    phase slips), unless `harmonic` / `mesh` name one.
//! 3. **Ridge.** A short-time spectrum (Hann frames whose main lobe fits in the band, hop a
//!    quarter frame) gives the speed frame by frame as the comb maximum of the followed
//!    stage's harmonics within ±`max_variation` of the mean; its integral is a first shaft
//!    angle. A frame at the edge of that range refuses the estimate (the speed varies more).
//! 4. **Refinement.** The record is resampled onto that angle, where the followed line is a
//!    stationary order; it is band-passed there in the narrow band, made analytic (FFT), and
//!    its unwrapped phase divided by the line's order is the new angle. This is repeated
//!    `iterations` times. The band's own FFT wraps at the record's ends, so the first and last
//!    2/b revolutions (b the band in orders) are dropped.
//! 5. **Pulses** are the instants where the averaged shaft's angle passes whole fractions 1/N
//!    of a revolution. The estimate reports its quality: the line SNR, the RMS of the last
//!    refinement's phase correction, the speed range of the ridge; its mean speed is compared
//!    with the nominal (outside ±`search`: refused, naming both).

use super::fft::{forward, forward_in_place, inverse};
use super::train::GearTrain;
use super::tsa::{Interpolation, TsaError, sample_at};
use rustfft::num_complex::Complex;
use std::f64::consts::TAU;

/// Settings of the estimate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TachoLess {
    /// Nominal speed of shaft `speed_shaft` [rev/s].
    pub nominal_rev_s: f64,
    /// The recorded gear train.
    pub train: GearTrain,
    /// 0-based shaft whose nominal speed is given [-].
    pub speed_shaft: usize,
    /// 0-based shaft whose pulses are handed out (the averaged shaft) [-].
    pub shaft: usize,
    /// 0-based stage whose mesh line is followed; `None` for the best (see module docs).
    pub mesh: Option<usize>,
    /// Mesh harmonic followed; `None` for the best of 1–3 [-].
    pub harmonic: Option<u32>,
    /// Half-width of the demodulation band in orders of the averaged shaft; `None` for the
    /// automatic band (at most ±0.5 orders, clear of the train's other strong lines) [-].
    pub band_orders: Option<f64>,
    /// Relative range searched around the nominal speed for the mean speed (default 0.03) [-].
    pub search: f64,
    /// Largest relative deviation of the instantaneous speed from the mean (default 0.1) [-].
    pub max_variation: f64,
    /// Refinements in the angle domain [-] (default 2).
    pub iterations: usize,
    /// Pulses per revolution of the averaged shaft to hand out [-].
    pub pulses_per_rev: usize,
    /// Least line SNR [dB] for a mesh line to count as found (default 10).
    pub min_snr_db: f64,
}

impl TachoLess {
    /// The estimate for one gear of `teeth` at `nominal_rpm` [rpm]: the best harmonic, the
    /// automatic band, one pulse a tooth.
    pub fn at_nominal(nominal_rpm: f64, teeth: u32) -> Self {
        Self::for_train(nominal_rpm, GearTrain::gear(teeth), 0, 0)
    }

    /// The estimate for `train` with shaft `speed_shaft` (0-based) at `nominal_rpm` [rpm],
    /// pulses for shaft `shaft`: one a tooth of its first synchronous mesh.
    pub fn for_train(nominal_rpm: f64, train: GearTrain, speed_shaft: usize, shaft: usize) -> Self {
        let ppr = train
            .synchronous_orders(shaft)
            .first()
            .copied()
            .unwrap_or(1)
            .max(1) as usize;
        Self {
            nominal_rev_s: nominal_rpm / 60.0,
            train,
            speed_shaft,
            shaft,
            mesh: None,
            harmonic: None,
            band_orders: None,
            search: 0.03,
            max_variation: 0.1,
            iterations: 2,
            pulses_per_rev: ppr,
            min_snr_db: 10.0,
        }
    }
}

/// The estimated shaft angle as pulses, with its quality.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TachoEstimate {
    /// Pulse times [s] from the record's first sample.
    #[serde(skip)]
    pub pulses: Vec<f64>,
    /// Pulses per revolution of the averaged shaft [-].
    pub pulses_per_rev: usize,
    /// Mean speed of the averaged shaft over the pulses [rpm].
    pub mean_rpm: f64,
    /// Lowest and highest frame speed of the averaged shaft (the ridge) [rpm].
    pub min_rpm: f64,
    /// See `min_rpm` [rpm].
    pub max_rpm: f64,
    /// Mean speed of the shaft whose nominal was given [rpm].
    pub speed_shaft_rpm: f64,
    /// That shaft's name.
    pub speed_shaft: String,
    /// The nominal given for that shaft [rpm].
    pub nominal_rpm: f64,
    /// 0-based stage whose line was followed.
    pub stage: usize,
    /// Harmonic followed [-].
    pub harmonic: u32,
    /// Frequency of the followed line at the mean speed [Hz].
    pub carrier_hz: f64,
    /// Half-width of the demodulation band [Hz].
    pub band_hz: f64,
    /// The same in orders of the averaged shaft [-].
    pub band_orders: f64,
    /// Amplitude of the followed line over the local spectral floor [dB].
    pub line_snr_db: f64,
    /// RMS of the last refinement's correction of the line's phase [rad] (small when the
    /// refinements have converged; of the order of 1/SNR for a clean line).
    pub phase_residual_rad: f64,
}

/// Welch amplitude spectrum: amplitude of a sine per bin (Hann, 50 % overlap) [unit of x].
struct Welch {
    amp: Vec<f64>,
    /// Bin width [Hz].
    df: f64,
}

impl Welch {
    fn of(x: &[f64], fs: f64, len: usize) -> Self {
        let len = len.max(16);
        let hop = len / 2;
        let w = super::spectrum::window(super::spectrum::Window::Hann, len);
        let sw: f64 = w.iter().sum();
        let fft = forward(len);
        let mut power = vec![0.0; len / 2 + 1];
        let mut segments = 0usize;
        let mut buf = vec![Complex::new(0.0, 0.0); len];
        let mut start = 0;
        while start + len <= x.len() {
            let seg = &x[start..start + len];
            let mean = seg.iter().sum::<f64>() / len as f64;
            for ((b, v), wi) in buf.iter_mut().zip(seg).zip(&w) {
                *b = Complex::new((v - mean) * wi, 0.0);
            }
            fft.process(&mut buf);
            for (p, b) in power.iter_mut().zip(&buf) {
                *p += b.norm_sqr();
            }
            segments += 1;
            start += hop;
        }
        let s = segments.max(1) as f64;
        Self {
            amp: power.iter().map(|p| 2.0 * (p / s).sqrt() / sw).collect(),
            df: fs / len as f64,
        }
    }

    /// Largest amplitude within ±1 bin of `f` [Hz] (a line between bins is not missed).
    fn at(&self, f: f64) -> f64 {
        let k = (f / self.df).round();
        if k.is_nan() || k < 1.0 || k as usize + 1 >= self.amp.len() {
            return 0.0;
        }
        let k = k as usize;
        self.amp[k - 1].max(self.amp[k]).max(self.amp[k + 1])
    }

    /// Median amplitude over the ring (1 − 2v) f … (1 − v) f and (1 + v) f … (1 + 2v) f
    /// around `f` [Hz]: outside the range a line at `f` occupies under a speed varying by ±v.
    fn floor(&self, f: f64, v: f64) -> f64 {
        let bin = |g: f64| ((g / self.df).round().max(1.0) as usize).min(self.amp.len() - 1);
        let mut vals: Vec<f64> = (bin(f * (1.0 - 2.0 * v))..=bin(f * (1.0 - v)))
            .chain(bin(f * (1.0 + v))..=bin(f * (1.0 + 2.0 * v)))
            .map(|k| self.amp[k])
            .collect();
        if vals.len() < 8 {
            return 0.0;
        }
        let m = vals.len() / 2;
        vals.select_nth_unstable_by(m, f64::total_cmp);
        vals[m]
    }
}

/// The largest SNR [dB] of the lines at `freqs` [Hz] in the Welch spectrum of `x` (the first
/// 2²⁰ samples at most) at a resolution of `resolution_hz` or finer, each over its floor ring
/// of ±10–20 % (see `Welch::floor`): whether a record holds a line where the kinematics put
/// one. Frequencies at or above the Nyquist frequency are skipped; −∞ when none is left.
pub fn line_snr_db(x: &[f64], fs: f64, freqs: &[f64], resolution_hz: f64) -> f64 {
    let x = &x[..x.len().min(1 << 20)];
    let mut len = ((fs / resolution_hz.max(1e-9)).ceil() as usize)
        .next_power_of_two()
        .min(1 << 16);
    while len > 64 && len * 4 > x.len() {
        len /= 2;
    }
    if x.len() < 64 {
        return f64::NEG_INFINITY;
    }
    let spec = Welch::of(x, fs, len);
    freqs
        .iter()
        .filter(|&&f| f > 0.0 && f < 0.5 * fs)
        .map(|&f| {
            let fl = spec.floor(f, 0.1);
            if fl > 0.0 {
                20.0 * (spec.at(f) / fl).max(1e-12).log10()
            } else {
                f64::NEG_INFINITY
            }
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The lines of the train near a carrier, for its band: other stages' mesh harmonics 1–6 and
/// the carrier's sidebands ±1, ±2 orders of every shaft, at input speed `f1` [rev/s] [Hz].
fn neighbours(train: &GearTrain, f1: f64, stage: usize, h: u32) -> Vec<f64> {
    let r = train.ratios();
    let mesh = |j: usize| f64::from(train.stages[j].driver_teeth) * r[j] * f1;
    let fc = f64::from(h) * mesh(stage);
    let mut out = Vec::new();
    for (j, _) in train.stages.iter().enumerate() {
        for hh in 1..=6u32 {
            let f = f64::from(hh) * mesh(j);
            if (f - fc).abs() > 1e-6 * fc {
                out.push(f);
            }
        }
    }
    for ri in &r {
        for k in [1.0, 2.0] {
            out.push(fc + k * ri * f1);
            out.push(fc - k * ri * f1);
        }
    }
    out
}

/// Analytic signal of `x` keeping the positive-frequency bins in [lo, hi] (bin units).
fn analytic_band(x: &[f64], lo: f64, hi: f64) -> Vec<Complex<f64>> {
    let n = x.len();
    let mut buf: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    forward_in_place(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = k as f64;
        if k <= n / 2 && f >= lo && f <= hi {
            *c *= 2.0;
        } else {
            *c = Complex::new(0.0, 0.0);
        }
    }
    inverse(n).process(&mut buf);
    buf.iter_mut().for_each(|c| *c /= n as f64);
    buf
}

/// Unwrapped phase of an analytic signal [rad].
fn unwrapped(z: &[Complex<f64>]) -> Vec<f64> {
    let mut out = Vec::with_capacity(z.len());
    let (mut prev, mut offset) = (0.0, 0.0);
    for (i, c) in z.iter().enumerate() {
        let p = c.arg();
        if i > 0 {
            let d = p - prev;
            if d > std::f64::consts::PI {
                offset -= TAU;
            } else if d < -std::f64::consts::PI {
                offset += TAU;
            }
        }
        prev = p;
        out.push(p + offset);
    }
    out
}

fn no_line(msg: String) -> TsaError {
    TsaError::NoTach(msg)
}

/// A carrier candidate: stage, harmonic, line SNR (linear), band half-width [Hz], score.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    stage: usize,
    h: u32,
    snr: f64,
    band: f64,
    score: f64,
}

/// Pulse times of the averaged shaft of record `x` sampled at `fs` [Hz], estimated from a
/// mesh line's phase (see the module docs), with the estimate's quality.
pub fn tacholess_pulses(x: &[f64], fs: f64, s: &TachoLess) -> Result<TachoEstimate, TsaError> {
    let n = x.len();
    let train = &s.train;
    train.check().map_err(TsaError::NoTach)?;
    let shafts = train.shafts();
    if !(fs.is_finite() && fs > 0.0 && s.nominal_rev_s.is_finite() && s.nominal_rev_s > 0.0) {
        return Err(TsaError::BadSetting {
            field: "nominal speed",
            value: s.nominal_rev_s * 60.0,
            allowed: "> 0 rpm, with a sample rate > 0",
        });
    }
    if s.shaft >= shafts || s.speed_shaft >= shafts {
        return Err(TsaError::BadSetting {
            field: "shaft",
            value: s.shaft.max(s.speed_shaft) as f64 + 1.0,
            allowed: "a shaft of the train",
        });
    }
    if !(s.search.is_finite() && s.search > 0.0 && s.search <= 0.3) {
        return Err(TsaError::BadSetting {
            field: "tacholess search",
            value: s.search,
            allowed: "in (0, 0.3] (relative to the nominal speed)",
        });
    }
    if !(s.max_variation.is_finite() && s.max_variation > 0.0 && s.max_variation <= 0.5) {
        return Err(TsaError::BadSetting {
            field: "tacholess speed variation",
            value: s.max_variation,
            allowed: "in (0, 0.5] (relative to the mean speed)",
        });
    }
    if let Some(b) = s.band_orders
        && !(b.is_finite() && b > 0.0 && b <= 10.0)
    {
        return Err(TsaError::BadSetting {
            field: "tacholess band",
            value: b,
            allowed: "in (0, 10] orders of the averaged shaft",
        });
    }
    if let Some(m) = s.mesh
        && m >= train.stages.len()
    {
        return Err(TsaError::BadSetting {
            field: "tacholess mesh",
            value: m as f64 + 1.0,
            allowed: "a stage of the train",
        });
    }
    if s.harmonic == Some(0) {
        return Err(TsaError::BadSetting {
            field: "tacholess harmonic",
            value: 0.0,
            allowed: "≥ 1",
        });
    }
    let r = train.ratios();
    // nominal input speed [rev/s]
    let f1_nom = s.nominal_rev_s / r[s.speed_shaft];
    let f_avg_nom = f1_nom * r[s.shaft];
    let duration = n as f64 / fs;
    if duration * f_avg_nom < 8.0 {
        return Err(TsaError::NoTach(format!(
            "the record spans {:.1} revolutions of the averaged shaft at the nominal speed; the tacholess estimate needs at least 8",
            duration * f_avg_nom
        )));
    }
    let mesh_hz = |j: usize, f1: f64| f64::from(train.stages[j].driver_teeth) * r[j] * f1;
    let slowest = r.iter().copied().fold(f64::INFINITY, f64::min) * f1_nom;
    // 1. the long spectrum: resolution a tenth of the slowest shaft's order, ≥ 8 segments
    let mut len = ((10.0 * fs / slowest).ceil() as usize).next_power_of_two();
    while len > 64 && len * 4 > n {
        len /= 2;
    }
    let spec = Welch::of(x, fs, len);
    let nyq = 0.45 * fs;
    let harmonics = |j: usize| -> Vec<u32> {
        (1..=3u32)
            .filter(|&h| {
                f64::from(h) * mesh_hz(j, f1_nom) * (1.0 + s.search + s.max_variation) < nyq
            })
            .collect()
    };
    // the floor ring clears the search and the speed variation, and a few shaft orders
    let ring = (s.search + s.max_variation).max(4.0 * f_avg_nom / mesh_hz(0, f1_nom));
    // floors of each candidate line at the nominal (they vary slowly with f)
    let mut comb: Vec<(usize, u32, f64, f64)> = Vec::new(); // stage, h, nominal Hz, floor
    for j in 0..train.stages.len() {
        for h in harmonics(j) {
            let f = f64::from(h) * mesh_hz(j, f1_nom);
            let fl = spec.floor(f, ring.min(0.3));
            if fl > 0.0 {
                comb.push((j, h, f, fl));
            }
        }
    }
    if comb.is_empty() {
        return Err(no_line(format!(
            "no mesh harmonic of the train lies below 0.45 × the sample rate ({:.0} Hz) at the nominal speed: check the nominal speed and the teeth",
            nyq
        )));
    }
    let fmax = comb.iter().map(|c| c.2).fold(0.0, f64::max);
    let step = 0.25 * spec.df / fmax; // relative speed step: the top line moves ¼ bin
    let points = (2.0 * s.search / step).ceil() as usize + 1;
    let (mut best, mut best_score) = (1.0, f64::NEG_INFINITY);
    for i in 0..points {
        let q = 1.0 - s.search + i as f64 * step;
        let score: f64 = comb
            .iter()
            .map(|&(_, _, f, fl)| (spec.at(f * q) / fl).max(1.0).ln())
            .sum();
        if score > best_score {
            best_score = score;
            best = q;
        }
    }
    let f1 = f1_nom * best;
    // 2. candidates with their bands and SNRs at the found speed
    let b_default = s.band_orders.unwrap_or(0.5) * f1 * r[s.shaft];
    let mut cands: Vec<Candidate> = Vec::new();
    for &(j, h, _, fl) in &comb {
        if s.mesh.is_some_and(|m| m != j) || s.harmonic.is_some_and(|hh| hh != h) {
            continue;
        }
        let fc = f64::from(h) * mesh_hz(j, f1);
        let a = spec.at(fc);
        let snr = a / fl;
        let mut band = b_default;
        if s.band_orders.is_none() {
            for f in neighbours(train, f1, j, h) {
                let d = (f - fc).abs();
                if d > 0.5 * spec.df && spec.at(f) >= 0.1 * a {
                    band = band.min(0.8 * d);
                }
            }
        }
        let band = band.max(2.0 * spec.df);
        cands.push(Candidate {
            stage: j,
            h,
            snr,
            band,
            score: snr * (band / b_default).min(1.0),
        });
    }
    if cands.is_empty() {
        return Err(TsaError::BadSetting {
            field: "tacholess harmonic",
            value: f64::from(s.harmonic.unwrap_or(0)),
            allowed: "a harmonic of the named mesh below 0.45 × the sample rate",
        });
    }
    // the lowest harmonic (the least spread by speed variation, the least prone to slip)
    // within 6 dB of the best score, the first stage on a tie
    let top = cands.iter().map(|c| c.score).fold(0.0, f64::max);
    let c = *cands
        .iter()
        .filter(|c| c.score >= 0.5 * top)
        .min_by_key(|c| (c.h, c.stage))
        .unwrap_or(&cands[0]);
    let snr_db = 20.0 * c.snr.max(1e-12).log10();
    let best_snr_db = 20.0
        * cands
            .iter()
            .map(|c| c.snr)
            .fold(0.0, f64::max)
            .max(1e-12)
            .log10();
    if best_snr_db < s.min_snr_db {
        return Err(no_line(format!(
            "no mesh line near the nominal speed: within ±{:.0} % of {:.1} rpm the strongest mesh harmonic of the train stands {best_snr_db:.1} dB over its floor (at least {:.0} dB needed); the record may hold noise only, its speed may vary too much, or the nominal speed or the teeth are wrong",
            100.0 * s.search,
            s.nominal_rev_s * 60.0,
            s.min_snr_db
        )));
    }
    if snr_db < s.min_snr_db {
        return Err(no_line(format!(
            "mesh {} harmonic {} stands only {snr_db:.1} dB over its floor (at least {:.0} dB needed): choose another harmonic or mesh",
            c.stage + 1,
            c.h,
            s.min_snr_db
        )));
    }
    // orders of the followed line on the input shaft [-]
    let order1 = f64::from(c.h) * f64::from(train.stages[c.stage].driver_teeth) * r[c.stage];
    let band1 = c.band / f1; // band in input orders
    // 3. ridge: frames whose Hann main lobe (±2 bins) fits in the band
    let mut flen = ((2.0 * fs / c.band).ceil() as usize)
        .next_power_of_two()
        .max(64);
    while flen > 64 && flen * 4 > n {
        flen /= 2;
    }
    let hop = (flen / 4).max(1);
    let hs: Vec<u32> = harmonics(c.stage);
    let fw = super::spectrum::window(super::spectrum::Window::Hann, flen);
    let fft = forward(flen);
    let fdf = fs / flen as f64;
    let long_amp: Vec<f64> = hs
        .iter()
        .map(|&h| spec.at(f64::from(h) * mesh_hz(c.stage, f1)).max(1e-300))
        .collect();
    let fmax_r = f64::from(*hs.last().unwrap_or(&1)) * mesh_hz(c.stage, f1);
    let rstep = 0.25 * fdf / fmax_r;
    let rpoints = (2.0 * s.max_variation / rstep).ceil() as usize + 1;
    let mut buf = vec![Complex::new(0.0, 0.0); flen];
    let mut mag = vec![0.0; flen / 2 + 1];
    let mut frames: Vec<(f64, f64)> = Vec::new(); // (centre time [s], input speed [rev/s])
    let mut start = 0usize;
    let mut at_edge = 0usize;
    while start + flen <= n {
        let seg = &x[start..start + flen];
        let mean = seg.iter().sum::<f64>() / flen as f64;
        for ((b, v), w) in buf.iter_mut().zip(seg).zip(&fw) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (m, b) in mag.iter_mut().zip(&buf) {
            *m = b.norm();
        }
        let read = |f: f64| {
            let u = f / fdf;
            let k = u.floor() as usize;
            if k + 1 >= mag.len() {
                return 0.0;
            }
            let t = u - k as f64;
            mag[k] * (1.0 - t) + mag[k + 1] * t
        };
        let score = |q: f64| -> f64 {
            hs.iter()
                .zip(&long_amp)
                .map(|(&h, la)| read(f64::from(h) * mesh_hz(c.stage, f1) * q) / la)
                .sum()
        };
        let (mut bi, mut bs) = (0usize, f64::NEG_INFINITY);
        let q_of = |i: usize| 1.0 - s.max_variation + i as f64 * rstep;
        for i in 0..rpoints {
            let v = score(q_of(i));
            if v > bs {
                bs = v;
                bi = i;
            }
        }
        if bi == 0 || bi + 1 >= rpoints {
            at_edge += 1;
        }
        // parabola through the maximum and its neighbours
        let mut q = q_of(bi);
        if bi > 0 && bi + 1 < rpoints {
            let (a, b, cc) = (score(q_of(bi - 1)), bs, score(q_of(bi + 1)));
            let den = a - 2.0 * b + cc;
            if den < 0.0 {
                q += rstep * (0.5 * (a - cc) / den).clamp(-0.5, 0.5);
            }
        }
        frames.push(((start as f64 + 0.5 * flen as f64) / fs, f1 * q));
        start += hop;
    }
    if frames.len() < 2 {
        return Err(no_line(
            "the record is too short for the speed ridge of the tacholess estimate".into(),
        ));
    }
    if at_edge * 20 > frames.len() {
        return Err(TsaError::NoTach(format!(
            "the shaft speed varies by more than ±{:.0} % from its mean {:.1} rpm in {at_edge} of {} frames: the speed varies too much for the tacholess estimate",
            100.0 * s.max_variation,
            f1 * r[s.speed_shaft] * 60.0,
            frames.len()
        )));
    }
    // a median of 5 frames takes out single-frame slips
    let med: Vec<f64> = (0..frames.len())
        .map(|i| {
            let lo = i.saturating_sub(2);
            let hi = (i + 3).min(frames.len());
            let mut w: Vec<f64> = frames[lo..hi].iter().map(|f| f.1).collect();
            let m = w.len() / 2;
            w.select_nth_unstable_by(m, f64::total_cmp);
            w[m]
        })
        .collect();
    let (fmin, fmax_s) = med
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    // first angle: the integral of the interpolated frame speed [input rad]
    let speed_at = |t: f64| -> f64 {
        let k = frames.partition_point(|f| f.0 <= t);
        if k == 0 {
            med[0]
        } else if k >= frames.len() {
            med[frames.len() - 1]
        } else {
            let (t0, t1) = (frames[k - 1].0, frames[k].0);
            let w = (t - t0) / (t1 - t0);
            med[k - 1] * (1.0 - w) + med[k] * w
        }
    };
    let mut theta = Vec::with_capacity(n);
    let mut acc = 0.0;
    let mut prev = speed_at(0.0);
    theta.push(0.0);
    for i in 1..n {
        let v = speed_at(i as f64 / fs);
        acc += TAU * 0.5 * (prev + v) / fs;
        prev = v;
        theta.push(acc);
    }
    // 4. refinements in the angle domain
    let mut residual = f64::NAN;
    for _ in 0..s.iterations {
        let revs = ((theta[n - 1] - theta[0]) / TAU).floor() as usize;
        if revs < 2 {
            break;
        }
        let per_rev = ((n as f64 / revs as f64).ceil() as usize).next_power_of_two();
        let m = revs * per_rev;
        // times of the uniform angles θ0 + 2πj/per_rev, inverting the monotone θ(t)
        let mut t_of = Vec::with_capacity(m);
        let mut i = 0usize;
        for j in 0..m {
            let target = theta[0] + TAU * j as f64 / per_rev as f64;
            while i + 1 < n && theta[i + 1] < target {
                i += 1;
            }
            let (a, b) = (theta[i], theta[(i + 1).min(n - 1)]);
            let w = if b > a { (target - a) / (b - a) } else { 0.0 };
            t_of.push(i as f64 + w.clamp(0.0, 1.0)); // in samples
        }
        let xa: Vec<f64> = t_of
            .iter()
            .map(|&u| sample_at(x, u, Interpolation::Cubic))
            .collect();
        // order domain: bin k is input order k / revs
        let rr = revs as f64;
        let za = analytic_band(&xa, (order1 - band1) * rr, (order1 + band1) * rr);
        let pa = unwrapped(&za);
        let phi0 = pa[0];
        let corr: Vec<f64> = pa
            .iter()
            .enumerate()
            .map(|(j, &p)| (p - phi0) / order1 - TAU * j as f64 / per_rev as f64)
            .collect();
        // the correction's mean is an arbitrary angle offset; its RMS about the mean over the
        // interior (away from the band's wrap) measures how far the angle moved
        let margin = ((2.0 / band1).ceil() as usize * per_rev).min(m / 4);
        let inner = &corr[margin..m - margin];
        let cm = inner.iter().sum::<f64>() / inner.len().max(1) as f64;
        residual = order1
            * (inner.iter().map(|v| (v - cm) * (v - cm)).sum::<f64>() / inner.len().max(1) as f64)
                .sqrt();
        // θ at sample times: θ(t_of[j]) = θ0 + 2πj/per_rev + corr[j], linear between the
        // uniform angles and extrapolated linearly past the first and last
        let mut new = Vec::with_capacity(n);
        let mut j = 0usize;
        for i in 0..n {
            let u = i as f64;
            while j + 2 < m && t_of[j + 1] < u {
                j += 1;
            }
            let jb = j + 1;
            let (ta, tb) = (t_of[j], t_of[jb]);
            let w = if tb > ta { (u - ta) / (tb - ta) } else { 0.0 };
            let th_a = TAU * j as f64 / per_rev as f64 + corr[j];
            let th_b = TAU * jb as f64 / per_rev as f64 + corr[jb];
            new.push(theta[0] + th_a + w * (th_b - th_a));
        }
        theta = new;
    }
    if theta
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(TsaError::NoTach(
            "the estimated shaft angle does not increase monotonically: the followed mesh line is too weak or too disturbed (try --tacho-harmonic, --tacho-band)".into(),
        ));
    }
    // 5. pulses of the averaged shaft, away from the band's wrap at both ends
    let ratio = r[s.shaft];
    let margin1 = (2.0 / band1).ceil() * TAU; // input rad
    let (lo, hi) = (theta[0] + margin1, theta[n - 1] - margin1);
    let step = TAU / s.pulses_per_rev.max(1) as f64 / ratio; // input rad per pulse
    let mut pulses = Vec::new();
    let mut k = (lo / step).ceil();
    for i in 1..n {
        let target = step * k;
        if target > hi {
            break;
        }
        if theta[i] >= target && theta[i - 1] < target {
            let w = (target - theta[i - 1]) / (theta[i] - theta[i - 1]);
            pulses.push((i as f64 - 1.0 + w) / fs);
            k += 1.0;
        }
    }
    let ppr = s.pulses_per_rev.max(1);
    if pulses.len() < 4 * ppr + 1 {
        return Err(TsaError::NoTach(format!(
            "the tacholess estimate leaves {} revolutions of the averaged shaft after dropping {:.0} revolutions at each end (the band's edge effect): the record is too short",
            pulses.len() / ppr,
            (2.0 / band1).ceil() * ratio
        )));
    }
    let mean_avg = (pulses.len() - 1) as f64 / ppr as f64 / (pulses[pulses.len() - 1] - pulses[0]);
    let f1_mean = mean_avg / ratio;
    let speed_shaft_rpm = f1_mean * r[s.speed_shaft] * 60.0;
    let nominal_rpm = s.nominal_rev_s * 60.0;
    if (speed_shaft_rpm / nominal_rpm - 1.0).abs() > s.search + 0.005 {
        return Err(TsaError::NoTach(format!(
            "the estimated mean speed {speed_shaft_rpm:.1} rpm of the {} shaft differs from the nominal {nominal_rpm:.1} rpm by {:.1} % (more than the ±{:.0} % searched): the estimate is inconsistent",
            train.shaft_name(s.speed_shaft),
            100.0 * (speed_shaft_rpm / nominal_rpm - 1.0),
            100.0 * s.search
        )));
    }
    Ok(TachoEstimate {
        pulses,
        pulses_per_rev: ppr,
        mean_rpm: mean_avg * 60.0,
        min_rpm: fmin * ratio * 60.0,
        max_rpm: fmax_s * ratio * 60.0,
        speed_shaft_rpm,
        speed_shaft: train.shaft_name(s.speed_shaft),
        nominal_rpm,
        stage: c.stage,
        harmonic: c.h,
        carrier_hz: order1 * f1_mean,
        band_hz: c.band,
        band_orders: c.band / (f1 * ratio),
        line_snr_db: snr_db,
        phase_residual_rad: if residual.is_finite() { residual } else { 0.0 },
    })
}
