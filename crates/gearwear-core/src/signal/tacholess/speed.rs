//! The mean speed of a record without a tach (docs/model.md §8.3, §8.6): where the train's
//! lines stand in the long spectrum.
//!
//! * **Near the nominal** ([`mean_speed`]): the comb of mesh harmonics 1–3 of every stage,
//!   each line counting ln(max(SNR, 1)), at input speeds within ±`search` of the nominal; the
//!   speed is the comb's maximum. A sideband, a fixed number of Hz off every harmonic, does
//!   not line up.
//! * **Which multiple of the nominal** ([`hypotheses`]): a nominal k× off lands the search on
//!   the k-th harmonic or a sub-harmonic pattern that looks self-consistent. Each speed
//!   k × nominal, k in {1/3, 1/2, 2/3, 1, 3/2, 2, 3}, is scored by the full comb
//!   ([`full_comb`]): every harmonic of every stage's mesh below a frequency limit common to
//!   all hypotheses, and their first sidebands of every shaft at half weight, each line
//!   counting ln(max(SNR, 1)) − ln 2 — a line must stand 6 dB over its floor to count for a
//!   speed, and an empty line (a fractional order of the true mesh) counts against it. A speed
//!   half the true one predicts every true line and as many empty ones between them; a speed
//!   twice the true one misses the odd harmonics; both score lower than the truth.
//! * **Without a nominal** ([`search_range`]): the same score over a range of speeds, its
//!   local maxima the candidates.

use super::super::train::GearTrain;
use super::lines::{Floors, Welch};

/// Ratios of the rival speeds to the nominal that [`hypotheses`] scores [-].
pub const HYPOTHESES: [f64; 7] = [1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0, 1.5, 2.0, 3.0];

/// Score difference [-] (in the comb's units: the natural log of a line's SNR over 2, summed)
/// by which a rival speed must beat another to be called better: about that of three lines at
/// 12 dB that one speed explains and the other does not.
pub const DECISIVE_SCORE: f64 = 4.0;

/// A speed the record's lines were scored at.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpeedCandidate {
    /// Speed of the shaft whose nominal was given (or whose range was searched) [rpm].
    pub rpm: f64,
    /// Over the nominal speed (the hypothesis k), or 0 for a range search [-].
    pub ratio: f64,
    /// The full comb's score at that speed (see the module docs) [-].
    pub score: f64,
}

/// One line of the comb in orders of the input shaft, with its weight.
#[derive(Debug, Clone, Copy)]
pub(super) struct CombLine {
    pub(super) order: f64,
    pub(super) weight: f64,
}

/// The long spectrum with its floor, and the frequency limit of every comb [Hz].
pub(super) struct Spectrum {
    pub(super) welch: Welch,
    pub(super) floors: Floors,
    pub(super) limit_hz: f64,
}

/// Every mesh harmonic of every stage up to `max_order` input orders (weight 1), coincident
/// lines once, and the fractional orders (h − ⅓, h − ½, h − ⅔) of every stage's mesh that
/// are no line of the comb (weight −1: a line there betrays a speed too high).
pub(super) fn full_comb(train: &GearTrain, max_order: f64) -> Vec<CombLine> {
    let r = train.ratios();
    let meshes: Vec<f64> = train
        .stages
        .iter()
        .enumerate()
        .map(|(j, st)| f64::from(st.driver_teeth) * r[j])
        .collect();
    let near =
        |out: &[CombLine], order: f64| out.iter().any(|l| (l.order - order).abs() < 2e-3 * order);
    let mut out: Vec<CombLine> = Vec::new();
    for &mesh in &meshes {
        let mut h = 1.0;
        while h * mesh <= max_order && h <= 200.0 {
            if !near(&out, h * mesh) {
                out.push(CombLine {
                    order: h * mesh,
                    weight: 1.0,
                });
            }
            h += 1.0;
        }
    }
    // the first sidebands (±1 order of every shaft) of mesh harmonics 1–3 at half weight:
    // the modulation by the shafts' own speeds, which a speed that puts another stage's mesh
    // on a true line does not predict
    for &mesh in &meshes {
        for h in 1..=3 {
            for ri in &r {
                for order in [f64::from(h) * mesh - ri, f64::from(h) * mesh + ri] {
                    if !near(&out, order) && order <= max_order {
                        out.push(CombLine { order, weight: 0.5 });
                    }
                }
            }
        }
    }
    // every shaft's harmonics 1–8 at half weight: a speed a multiple too low predicts odd
    // shaft orders between the true ones, which stay empty
    for ri in &r {
        for h in 1..=8 {
            let order = f64::from(h) * ri;
            if !near(&out, order) && order <= max_order {
                out.push(CombLine { order, weight: 0.5 });
            }
        }
    }
    out
}

/// The full comb's score at input speed `f1` [rev/s] [-]: over the comb's lines below the
/// spectrum's limit whose floor is known, Σ (ln max(SNR, 1) − ln 2) of its lines minus
/// Σ max(0, ln SNR − ln 2) of its fractional orders.
pub(super) fn comb_score(spec: &Spectrum, comb: &[CombLine], f1: f64) -> f64 {
    let ln2 = std::f64::consts::LN_2;
    comb.iter()
        .filter_map(|l| {
            let f = l.order * f1;
            if f >= spec.limit_hz {
                return None;
            }
            let fl = spec.floors.at(f);
            if fl <= 0.0 {
                return None;
            }
            let p = (spec.welch.at(f) / fl).max(1.0).ln() - ln2;
            Some(if l.weight > 0.0 {
                l.weight * p
            } else {
                l.weight * p.max(0.0)
            })
        })
        .sum()
}

/// The best score within input speeds `lo`–`hi` [rev/s], stepped so the comb's top line moves
/// a quarter bin: (speed [rev/s], score).
pub(super) fn best_in(spec: &Spectrum, comb: &[CombLine], lo: f64, hi: f64) -> (f64, f64) {
    let top = comb.iter().map(|l| l.order).fold(0.0, f64::max).max(1.0);
    let step = (0.25 * spec.welch.df / (top * hi).min(spec.limit_hz)).max(1e-7);
    let points = (((hi / lo).ln() / step).ceil() as usize).clamp(1, 2_000_000);
    (0..=points)
        .map(|i| {
            let f = lo * (step * i as f64).exp();
            (f, comb_score(spec, comb, f))
        })
        .fold(
            (lo, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        )
}

/// Each rival speed k × the nominal input speed `f1_nom` [rev/s] (k in [`HYPOTHESES`]),
/// searched within ±`search` and scored by the full comb; `to_rpm` turns an input speed into
/// the nominal shaft's [rpm].
pub(super) fn hypotheses(
    spec: &Spectrum,
    comb: &[CombLine],
    f1_nom: f64,
    search: f64,
    to_rpm: f64,
) -> Vec<SpeedCandidate> {
    HYPOTHESES
        .iter()
        .map(|&k| {
            let (f, score) = best_in(
                spec,
                comb,
                k * f1_nom * (1.0 - search),
                k * f1_nom * (1.0 + search),
            );
            SpeedCandidate {
                rpm: f * to_rpm,
                ratio: k,
                score,
            }
        })
        .collect()
}

/// The candidate speeds of input speeds `lo`–`hi` [rev/s]: the full comb's local maxima, each
/// the best within ±4 % of itself, best first (at most 5); `to_rpm` as for [`hypotheses`].
pub(super) fn search_range(
    spec: &Spectrum,
    comb: &[CombLine],
    lo: f64,
    hi: f64,
    to_rpm: f64,
) -> Vec<SpeedCandidate> {
    let top = comb.iter().map(|l| l.order).fold(0.0, f64::max).max(1.0);
    let step = (0.25 * spec.welch.df / (top * hi).min(spec.limit_hz)).max(1e-7);
    let points = (((hi / lo).ln() / step).ceil() as usize).clamp(1, 4_000_000);
    let scores: Vec<(f64, f64)> = (0..=points)
        .map(|i| {
            let f = lo * (step * i as f64).exp();
            (f, comb_score(spec, comb, f))
        })
        .collect();
    let reach = (0.04f64.ln_1p() / step).ceil() as usize;
    let mut out: Vec<SpeedCandidate> = (0..scores.len())
        .filter(|&i| {
            let (a, b) = (i.saturating_sub(reach), (i + reach + 1).min(scores.len()));
            scores[a..b].iter().all(|s| s.1 <= scores[i].1)
                && scores[a..i].iter().all(|s| s.1 < scores[i].1)
        })
        .map(|i| SpeedCandidate {
            rpm: scores[i].0 * to_rpm,
            ratio: 0.0,
            score: scores[i].1,
        })
        .collect();
    out.sort_by(|a, b| b.score.total_cmp(&a.score));
    out.truncate(5);
    out
}

/// One line of the mean-speed comb: stage, harmonic, frequency at the nominal [Hz], floor.
#[derive(Debug, Clone, Copy)]
pub(super) struct NominalLine {
    pub(super) stage: usize,
    pub(super) h: u32,
    pub(super) hz: f64,
    pub(super) floor: f64,
}

/// Relative speed (over the nominal) where the comb `lines` of mesh harmonics 1–3 stands
/// highest within ±`search` [-].
pub(super) fn mean_speed(welch: &Welch, lines: &[NominalLine], search: f64) -> f64 {
    let fmax = lines.iter().map(|c| c.hz).fold(0.0, f64::max);
    let step = 0.25 * welch.df / fmax; // the top line moves ¼ bin
    let points = (2.0 * search / step).ceil() as usize + 1;
    let (mut best, mut best_score) = (1.0, f64::NEG_INFINITY);
    for i in 0..points {
        let q = 1.0 - search + i as f64 * step;
        let score: f64 = lines
            .iter()
            .map(|c| (welch.at(c.hz * q) / c.floor).max(1.0).ln())
            .sum();
        if score > best_score {
            best_score = score;
            best = q;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// One gear of 19 teeth: its mesh harmonics at weight 1, shaft harmonics 1–8 and the
    /// first sidebands of 1×–3× at half weight, each order once.
    #[test]
    fn the_full_comb_of_one_gear() {
        let comb = full_comb(&GearTrain::gear(19), 100.0);
        let w = |o: f64| {
            comb.iter()
                .find(|l| (l.order - o).abs() < 1e-9)
                .map(|l| l.weight)
        };
        for o in [19.0, 38.0, 57.0, 76.0, 95.0] {
            assert_eq!(w(o), Some(1.0), "{o}");
        }
        for o in [1.0, 8.0, 18.0, 20.0, 56.0, 58.0] {
            assert_eq!(w(o), Some(0.5), "{o}");
        }
        assert_eq!(w(9.0), None);
        assert_eq!(w(75.0), None, "sidebands of 1×–3× only");
        for (i, a) in comb.iter().enumerate() {
            assert!(
                comb[i + 1..]
                    .iter()
                    .all(|b| (a.order - b.order).abs() > 1e-6)
            );
        }
    }

    /// On a record of a 19-tooth gear at 25 rev/s (mesh harmonics 1–4 and shaft sidebands),
    /// the true speed outscores half and twice it by more than the decisive score, and the
    /// range search finds it first.
    #[test]
    fn the_true_speed_outscores_its_multiples() {
        let (fs, f1) = (20_000.0, 25.0);
        let mut state = 7u64;
        let mut noise = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let x: Vec<f64> = (0..(8.0 * fs) as usize)
            .map(|i| {
                let a = TAU * f1 * i as f64 / fs;
                let mut v = 0.3 * a.sin();
                for h in 1..=4 {
                    let m = 19.0 * h as f64;
                    v += (m * a).sin() / h as f64
                        + 0.1 * ((m + 1.0) * a).sin()
                        + 0.1 * ((m - 1.0) * a).sin();
                }
                v + 0.2 * noise()
            })
            .collect();
        let welch = Welch::of(&x, fs, 8192);
        let spec = Spectrum {
            floors: Floors::of(&welch, 0.13, 5.0, 9000.0),
            welch,
            limit_hz: 9000.0,
        };
        let comb = full_comb(&GearTrain::gear(19), 9000.0 / (f1 / 3.0));
        let c = hypotheses(&spec, &comb, f1, 0.03, 60.0);
        let score = |k: f64| c.iter().find(|c| c.ratio == k).unwrap().score;
        assert!(score(1.0) > score(0.5) + DECISIVE_SCORE, "{c:?}");
        assert!(score(1.0) > score(2.0) + DECISIVE_SCORE, "{c:?}");
        let r = search_range(&spec, &comb, 10.0, 60.0, 60.0);
        assert!((r[0].rpm / 1500.0 - 1.0).abs() < 3e-3, "{r:?}");
        assert!(r[0].score > r[1].score + DECISIVE_SCORE, "{r:?}");
    }
}
