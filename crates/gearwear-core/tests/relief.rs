//! Tip relief and the rig's transfer path (docs/model.md §16, §10.1): what a relief of the
//! loaded deflection does to the static transmission error (Munro's design rule, an
//! independent engineering result), to the mesh harmonics, and what the housing and sensor
//! do to a rig recording.

use gearwear_core::Scenario;
use gearwear_core::pipeline::{rig_sweep, validate};
use gearwear_core::rig::{RigSettings, Sensor, TransferPath};
use gearwear_core::scenario::{ReliefExtent, ReliefShape};
use gearwear_core::signal::report::{TsaSettings, analyse};
use gearwear_core::wear::WearSimulation;

/// Peak-to-peak of the loaded static transmission error of the unworn pair [m].
fn ste_ptp(s: &Scenario) -> f64 {
    let v = validate(s).unwrap();
    let cp = WearSimulation::unworn_checkpoint(v.pair(), s).unwrap();
    cp.loaded.transmission_error_ptp_m
}

fn with_relief(amount: f64, shape: ReliefShape) -> Scenario {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = amount;
    s.modification.relief_shape = shape;
    s
}

/// A long linear tip relief of the mesh deflection at the load, C_a = F_bt/(c_γα·b) (ISO
/// 6336-1 stiffness), flattens the loaded STE at that load: its peak-to-peak falls by more
/// than half (measured 4.21 → 0.72 µm), and that amount is near the best one — half or twice
/// it leaves more (Munro's chart: the optimum relief is the loaded deflection).
#[test]
fn design_relief_flattens_the_loaded_transmission_error() {
    let s = Scenario::default();
    let c = validate(&s).unwrap().design_tip_relief_m();
    assert!((5e-6..12e-6).contains(&c), "design relief {c}");
    let none = ste_ptp(&s);
    let at = ste_ptp(&with_relief(c, ReliefShape::Linear));
    assert!(at < 0.5 * none, "STE ptp {none} → {at}");
    for k in [0.5, 2.0] {
        let other = ste_ptp(&with_relief(k * c, ReliefShape::Linear));
        assert!(other > at, "{k}·C_a gives {other}, C_a gives {at}");
    }
    // parabolic relief of the same amount removes less near its start: less flattening
    let par = ste_ptp(&with_relief(c, ReliefShape::Parabolic));
    assert!(par > at && par < none, "parabolic {par}");
}

/// Relief acts only through the profile deviation: the beam TVMS of the unworn pair is the
/// same with and without it, the mean STE grows by less than the relief amount, and a short
/// relief changes the STE less than a long one.
#[test]
fn relief_is_a_deviation_not_a_stiffness_change() {
    let s0 = Scenario::default();
    let mut s1 = with_relief(8e-6, ReliefShape::Linear);
    let v0 = validate(&s0).unwrap();
    let v1 = validate(&s1).unwrap();
    let c0 = WearSimulation::unworn_checkpoint(v0.pair(), &s0).unwrap();
    let c1 = WearSimulation::unworn_checkpoint(v1.pair(), &s1).unwrap();
    assert_eq!(c0.geometric.k_n_per_m, c1.geometric.k_n_per_m);
    let grow = c1.loaded.mean_transmission_error_m - c0.loaded.mean_transmission_error_m;
    assert!(grow > 0.0 && grow < 8e-6, "mean STE grows by {grow}");
    s1.modification.relief_extent = ReliefExtent::Short;
    let short = ste_ptp(&s1);
    assert!(
        (short - c0.loaded.transmission_error_ptp_m).abs()
            < (c1.loaded.transmission_error_ptp_m - c0.loaded.transmission_error_ptp_m).abs(),
        "short {short}"
    );
}

/// A relief larger than the addendum is refused with the field and the allowed range.
#[test]
fn relief_beyond_the_addendum_is_refused() {
    let mut s = Scenario::default();
    s.modification.tip_relief_amount = 0.9e-3; // below the default addendum (3.2 mm)
    assert!(validate(&s).is_ok());
    s.gear.module = 0.5e-3; // addendum 0.5 mm
    let e = validate(&s).unwrap_err().to_string();
    assert!(
        e.contains("modification.tip_relief_amount") && e.contains("addendum"),
        "{e}"
    );
}

/// Through a transfer path and a sensor, the rig's TSA mesh harmonics are the model's times
/// |T·S| at their frequencies (within 3 %, as the direct rig gives the model's own within 3 %).
#[test]
fn housing_and_sensor_scale_the_harmonics_by_their_response() {
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let direct = RigSettings {
        speed_fluctuation: 0.0,
        snr_db: None,
        revolutions: 60.0,
        ..RigSettings::default().direct()
    };
    let housed = RigSettings {
        transfer: TransferPath::generic_housing(),
        sensor: Sensor::GENERAL_PURPOSE,
        anti_alias: true,
        ..direct.clone()
    };
    let set = TsaSettings {
        teeth: 19,
        ..TsaSettings::default()
    };
    let a = &rig_sweep(&v, &[0.0], &direct).unwrap()[0];
    let b = &rig_sweep(&v, &[0.0], &housed).unwrap()[0];
    let ra = analyse(&a.recording, None, &set, None).unwrap();
    let rb = analyse(&b.recording, None, &set, None).unwrap();
    let fm = v.mesh_frequency_hz() * a.mean_speed_rpm / s.operating.speed_rpm;
    for h in 0..3 {
        let f = (h + 1) as f64 * fm;
        let g = (housed.transfer.response(f) * housed.sensor.response(f)).norm();
        let ratio = rb.mesh_harmonics[h] / ra.mesh_harmonics[h];
        assert!(
            (ratio / g - 1.0).abs() < 0.03,
            "{}×: ratio {ratio} vs |H| {g}",
            h + 1
        );
    }
}

/// Healthy indicators on the virtual rig (50 kHz, 60 revolutions, 30 dB SNR, TSA defaults):
/// the pair with a design relief behind the default housing and sensor gives FM4 and NA4 near
/// 3 — the kurtosis of Gaussian noise, what a healthy gear gives (analytic reference); the
/// averaged noise of 2048 correlated samples a revolution spreads it by a few tenths — with
/// and without a 1 % speed fluctuation (within 25 % of each other; measured FM4 3.25 / 2.83,
/// NA4 3.05 / 2.98). What the model itself puts into the difference signal, measured on the
/// noise-free record, stays below a fifth of the averaged noise σ/√M (measured 0.029 m/s²
/// against 0.22 m/s²): the simulated response is tooth-periodic to well below the noise.
#[test]
fn healthy_indicators_near_3_with_relief_and_housing() {
    let mut s = Scenario::default();
    let v0 = validate(&s).unwrap();
    s.modification.tip_relief_amount = v0.design_tip_relief_m();
    let v = validate(&s).unwrap();
    let set = TsaSettings {
        teeth: 19,
        ..TsaSettings::default()
    };
    let record = |rig: &RigSettings| rig_sweep(&v, &[0.0], rig).unwrap().remove(0);
    let base = RigSettings {
        snr_db: Some(30.0),
        revolutions: 60.0,
        ..RigSettings::default()
    };
    let mut fm4 = Vec::new();
    let mut floor = 0.0;
    for eps in [0.0, 0.01] {
        let rec = record(&RigSettings {
            speed_fluctuation: eps,
            ..base.clone()
        });
        let r = analyse(&rec.recording, None, &set, None).unwrap();
        let (f, n) = (r.indicators.fm4.unwrap(), r.indicators.na4.unwrap());
        eprintln!("relief, housing, fluctuation {eps}: FM4 {f:.2}, NA4 {n:.2}");
        assert!((2.5..3.6).contains(&f), "FM4 {f} at fluctuation {eps}");
        assert!((2.5..3.6).contains(&n), "NA4 {n} at fluctuation {eps}");
        fm4.push(f);
        floor = rec.noise_sigma / (r.revolutions_averaged as f64).sqrt();
    }
    assert!((fm4[1] / fm4[0] - 1.0).abs() < 0.25, "FM4 {fm4:?}");
    let clean = record(&RigSettings {
        speed_fluctuation: 0.01,
        snr_db: None,
        ..base.clone()
    });
    let r = analyse(&clean.recording, None, &set, None).unwrap();
    let d = gearwear_core::signal::indicators::rms(&r.parts.difference);
    eprintln!("noise-free difference signal {d:.4} m/s², averaged noise {floor:.4} m/s²");
    assert!(d < 0.2 * floor, "difference {d} vs noise {floor}");
}
