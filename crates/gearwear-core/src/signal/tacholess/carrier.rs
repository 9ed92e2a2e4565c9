//! The carrier of the tacholess estimate and its band (docs/model.md §8.3, step 2): each mesh
//! harmonic of the comb gets a band of ±0.5 orders of the averaged shaft, narrowed to 0.8 of
//! the distance to the nearest line of the train (other stages' mesh harmonics, sidebands
//! ±1, ±2 orders of every shaft) at least a tenth of the carrier's height; its score is the
//! line SNR times the band's share of ±0.5 orders, and the lowest harmonic within 6 dB of the
//! best score is followed (the least spread by speed variation and the least prone to phase
//! slips), unless the settings name one.

use super::super::train::GearTrain;
use super::super::tsa::TsaError;
use super::TachoLess;
use super::lines::Welch;
use super::speed::NominalLine;

/// A carrier candidate: stage, harmonic, line SNR (linear), band half-width [Hz], score.
#[derive(Debug, Clone, Copy)]
pub(super) struct Candidate {
    pub(super) stage: usize,
    pub(super) h: u32,
    pub(super) snr: f64,
    pub(super) band: f64,
    pub(super) score: f64,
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

/// Every allowed candidate of `lines` at input speed `f1` [rev/s] with its band and score.
pub(super) fn candidates(
    welch: &Welch,
    lines: &[NominalLine],
    s: &TachoLess,
    f1: f64,
) -> Vec<Candidate> {
    let train = &s.train;
    let r = train.ratios();
    let mesh_hz = |j: usize| f64::from(train.stages[j].driver_teeth) * r[j] * f1;
    let b_default = s.band_orders.unwrap_or(0.5) * f1 * r[s.shaft];
    let mut out = Vec::new();
    for l in lines {
        if s.mesh.is_some_and(|m| m != l.stage) || s.harmonic.is_some_and(|hh| hh != l.h) {
            continue;
        }
        let fc = f64::from(l.h) * mesh_hz(l.stage);
        let a = welch.at(fc);
        let snr = a / l.floor;
        let mut band = b_default;
        if s.band_orders.is_none() {
            for f in neighbours(train, f1, l.stage, l.h) {
                let d = (f - fc).abs();
                if d > 0.5 * welch.df && welch.at(f) >= 0.1 * a {
                    band = band.min(0.8 * d);
                }
            }
        }
        let band = band.max(2.0 * welch.df);
        out.push(Candidate {
            stage: l.stage,
            h: l.h,
            snr,
            band,
            score: snr * (band / b_default).min(1.0),
        });
    }
    out
}

/// The candidate followed (see the module docs), refused when no line of the train stands
/// `s.min_snr_db` over its floor.
pub(super) fn choose(cands: &[Candidate], s: &TachoLess) -> Result<Candidate, TsaError> {
    if cands.is_empty() {
        return Err(TsaError::BadSetting {
            field: "tacholess harmonic",
            value: f64::from(s.harmonic.unwrap_or(0)),
            allowed: "a harmonic of the named mesh below 0.45 × the sample rate",
        });
    }
    let top = cands.iter().map(|c| c.score).fold(0.0, f64::max);
    let c = *cands
        .iter()
        .filter(|c| c.score >= 0.5 * top)
        .min_by_key(|c| (c.h, c.stage))
        .unwrap_or(&cands[0]);
    let db = |v: f64| 20.0 * v.max(1e-12).log10();
    let best_snr_db = db(cands.iter().map(|c| c.snr).fold(0.0, f64::max));
    if best_snr_db < s.min_snr_db {
        return Err(TsaError::NoTach(format!(
            "no mesh line near the nominal speed: within ±{:.0} % of {:.1} rpm the strongest mesh harmonic of the train stands {best_snr_db:.1} dB over its floor (at least {:.0} dB needed); the record may hold noise only, its speed may vary too much, or the nominal speed or the teeth are wrong",
            100.0 * s.search,
            s.nominal_rev_s * 60.0,
            s.min_snr_db
        )));
    }
    if db(c.snr) < s.min_snr_db {
        return Err(TsaError::NoTach(format!(
            "mesh {} harmonic {} stands only {:.1} dB over its floor (at least {:.0} dB needed): choose another harmonic or mesh",
            c.stage + 1,
            c.h,
            db(c.snr),
            s.min_snr_db
        )));
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cand(h: u32, snr: f64, score: f64) -> Candidate {
        Candidate {
            stage: 0,
            h,
            snr,
            band: 1.0,
            score,
        }
    }

    /// The lowest harmonic within 6 dB of the best score is followed; a record whose best
    /// line stands under the least SNR is refused as having none.
    #[test]
    fn the_lowest_strong_harmonic_is_followed() {
        let s = TachoLess::at_nominal(1500.0, 19);
        let c = choose(
            &[
                cand(1, 20.0, 10.0),
                cand(2, 40.0, 18.0),
                cand(3, 40.0, 40.0),
            ],
            &s,
        )
        .unwrap();
        assert_eq!(c.h, 3, "1× and 2× more than 6 dB under 3×'s score");
        let c = choose(&[cand(1, 20.0, 25.0), cand(2, 40.0, 40.0)], &s).unwrap();
        assert_eq!(c.h, 1);
        let e = choose(&[cand(1, 2.0, 2.0)], &s).unwrap_err().to_string();
        assert!(e.contains("no mesh line near the nominal speed"), "{e}");
    }
}
