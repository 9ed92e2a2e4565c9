//! Gear trains (docs/model.md §21.1): the scenario's stages, the train's dynamics, modes,
//! wear and the virtual rig of a train. References: the one-stage model (a train of one
//! stage integrates the same equations; a second stage made stiff and light is the one-stage
//! model with its inertia and compliance lumped, an analytic limit), an eigen-analysis written
//! here (Jacobi rotations, independent of nalgebra), the train's kinematics (the research notes' §23: shaft ratios
//! Π z_d/z_g, mesh orders z_d·ratio) and the one-stage wear model at the stage's torque.

use gearwear_core::dynamics::{
    DynamicsOptions, DynamicsProblem, TrainProblem, simulate, simulate_train, train_matrices,
    train_modes,
};
use gearwear_core::scenario::{Scenario, Stage};

fn short(s: &Scenario, duration: f64) -> DynamicsOptions {
    let mut o = DynamicsOptions::of(s, Some(duration), None);
    o.transient = 0.02;
    o
}

fn rms(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn a_train_of_one_stage_is_the_one_stage_model() {
    let s = Scenario::default();
    let v = s.validate().unwrap();
    let one = v.healthy_problem().unwrap();
    let o = short(&s, 0.02);
    let a = simulate(&one, &o).unwrap();
    let t = s.validate_train().unwrap();
    let train = t.healthy_problem().unwrap();
    let b = simulate_train(&train, &o).unwrap();
    assert_eq!(a.time_s.len(), b.time_s.len());
    let scale = rms(&a.dte_m).max(1e-12);
    let worst = a
        .dte_m
        .iter()
        .zip(&b.meshes[0].dte_m)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // the same equations in the same order: equal to rounding
    assert!(
        worst < 1e-9 * scale.max(a.dte_m[0].abs()),
        "DTE differs by {worst:e} m"
    );
    let worst_a = a
        .accel_gear_y
        .iter()
        .zip(&b.bearings[0].gear_y)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_a < 1e-9 * rms(&a.accel_gear_y),
        "ÿ_g differs by {worst_a:e} m/s²"
    );
    assert_eq!(b.shaft_angle_rad.len(), 2);
}

/// The second stage as a 1:1 pair with a constant, stiff mesh, light gears and a stiff shaft:
/// in the limit it is rigid and massless, and the train is the one-stage model whose gear
/// carries the stage's inertia and whose output coupling is in series with the stage's
/// compliance (shaft, mesh and bearings referred to torsion: (1/k_m + 1/k_bp + 1/k_bg)/r_b²).
#[test]
fn a_stiff_light_second_stage_reproduces_the_one_stage_model() {
    let s = Scenario::default();
    let v = s.validate().unwrap();
    let one = v.healthy_problem().unwrap();
    let mut second: DynamicsProblem = one.clone();
    let (j2, m2, km2, kb2, ks) = (2e-6, 5e-3, 2e9, 2e9, 2e6);
    second.tables.constant_mesh_stiffness = Some(km2);
    second.tables.mean_stiffness = km2;
    second.inertia[1] = j2;
    second.inertia[2] = j2;
    second.mass = [m2, m2];
    second.bearing_stiffness = [kb2, kb2];
    second.coupling_stiffness[0] = ks;
    second.coupling_damping[0] = 0.0;
    let rb = second.base_radius[0];
    second.mesh_damping = 2.0 * 0.05 * (km2 * 0.5 * j2 / (rb * rb)).sqrt();
    second.static_deflection = second.pinion_torque / rb / km2;
    let train = TrainProblem::new(vec![one.clone(), second]);
    let mut lumped = one.clone();
    lumped.inertia[2] += 2.0 * j2;
    let stage = (1.0 / km2 + 2.0 / kb2) / (rb * rb);
    lumped.coupling_stiffness[1] = 1.0 / (1.0 / ks + stage + 1.0 / one.coupling_stiffness[1]);
    let mut o = short(&s, 0.02);
    o.time_step = 5e-7;
    let a = simulate(&lumped, &o).unwrap();
    let b = simulate_train(&train, &o).unwrap();
    let (ra, rb_) = (rms(&a.dte_m), rms(&b.meshes[0].dte_m));
    let diff: Vec<f64> = a
        .dte_m
        .iter()
        .zip(&b.meshes[0].dte_m)
        .map(|(x, y)| x - y)
        .collect();
    println!(
        "DTE RMS one-stage {ra:e}, train {rb_:e}, difference RMS {:e}; mean {:e} vs {:e}",
        rms(&diff),
        a.dte_m.iter().sum::<f64>() / a.dte_m.len() as f64,
        b.meshes[0].dte_m.iter().sum::<f64>() / b.meshes[0].dte_m.len() as f64
    );
    assert!(
        rms(&diff) < 0.01 * ra,
        "DTE differs by {:e} m RMS",
        rms(&diff)
    );
    let (ga, gb) = (rms(&a.accel_gear_y), rms(&b.bearings[0].gear_y));
    println!("ÿ_g RMS one-stage {ga:.3}, train {gb:.3} m/s²");
    assert!((ga - gb).abs() < 0.01 * ga);
    // and the modes: the train's lowest seven are the lumped model's
    let lm = gearwear_core::dynamics::modal::modes(&lumped);
    let tm = train_modes(&train);
    for (x, y) in lm.iter().zip(&tm) {
        assert!(
            (x.frequency_hz - y.frequency_hz).abs() < 1e-3 * x.frequency_hz,
            "{} Hz lumped, {} Hz train",
            x.frequency_hz,
            y.frequency_hz
        );
    }
    // the limit itself: the stage's mesh, bearings and shaft c times stiffer and its gears'
    // inertia c times smaller, the train's lowest modes converge on the one-stage model's (the
    // stage's compliance and inertia are O(1/c); its bodies' translations, decoupled from the
    // torsion in the limit, keep their mass, so the eigenproblem stays well conditioned)
    let reference = gearwear_core::dynamics::modal::modes(&one);
    let mut last = f64::INFINITY;
    for c in [1.0, 10.0, 100.0] {
        let mut st = train.stages[1].clone();
        st.tables.constant_mesh_stiffness = Some(km2 * c);
        st.tables.mean_stiffness = km2 * c;
        st.inertia[1] = j2 / c;
        st.inertia[2] = j2 / c;
        st.bearing_stiffness = [kb2 * c; 2];
        st.coupling_stiffness[0] = ks * c;
        let t = TrainProblem::new(vec![one.clone(), st]);
        let err = train_modes(&t)
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a.frequency_hz - b.frequency_hz).abs() / b.frequency_hz)
            .fold(0.0, f64::max);
        println!("stage {c}× stiffer and lighter: largest mode error {err:.2e}");
        assert!(err < last / 8.0, "no convergence: {err} after {last}");
        last = err;
    }
    assert!(last < 2e-4, "{last}");
}

/// Eigenvalues of a symmetric matrix by cyclic Jacobi rotations (written for this test).
fn jacobi_eigenvalues(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (rp, rq) = (a[p].clone(), a[q].clone());
                for (k, (apk, aqk)) in rp.into_iter().zip(rq).enumerate() {
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut e: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    e.sort_by(f64::total_cmp);
    e
}

#[test]
fn the_train_modes_match_an_independent_eigen_analysis() {
    let s = Scenario::preset("spectraquest-2-stage").unwrap();
    let t = s.validate_train().unwrap();
    let p = t.healthy_problem().unwrap();
    let (m, k, meshes) = train_matrices(&p);
    assert_eq!(m.len(), 14);
    let n = m.len();
    let a: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| k[i][j] / (m[i] * m[j]).sqrt()).collect())
        .collect();
    let reference: Vec<f64> = jacobi_eigenvalues(a)
        .into_iter()
        .map(|l| l.max(0.0).sqrt() / std::f64::consts::TAU)
        .filter(|f| *f >= 1e-3)
        .collect();
    let modes = train_modes(&p);
    assert_eq!(modes.len(), reference.len());
    for (x, f) in modes.iter().zip(&reference) {
        assert!(
            (x.frequency_hz - f).abs() < 1e-6 * f,
            "{} Hz vs {f} Hz",
            x.frequency_hz
        );
        let share: f64 = x.mesh_energy_share.iter().sum();
        assert!((0.0..=1.0 + 1e-9).contains(&share));
    }
    // each mesh has a mode that is mostly its own (the mesh modes)
    for i in 0..meshes.len() {
        let best = modes
            .iter()
            .map(|x| x.mesh_energy_share[i])
            .fold(0.0, f64::max);
        println!("mesh {i}: largest strain-energy share {best:.3}");
        assert!(best > 0.3, "mesh {i}: no mode holds its strain energy");
    }
}

#[test]
fn the_spectraquest_train_turns_at_its_ratios_and_carries_its_torques() {
    // friction off: the mean normal force then carries the whole torque
    let mut s = Scenario::preset("spectraquest-2-stage").unwrap();
    s.lubricant.friction_model = gearwear_core::scenario::FrictionModel::Constant;
    s.lubricant.constant_friction = 0.0;
    let t = s.validate_train().unwrap();
    let p = t.healthy_problem().unwrap();
    let o = short(&s, 0.05);
    let r = simulate_train(&p, &o).unwrap();
    let f0 = r.mean_shaft_revolutions_per_s(0).unwrap();
    assert!((f0 - 30.0).abs() < 0.05 * 30.0, "input {f0} rev/s");
    for (k, ratio) in [(1, 0.4), (2, 0.3)] {
        let fk = r.mean_shaft_revolutions_per_s(k).unwrap();
        assert!((fk / f0 - ratio).abs() < 1e-4, "shaft {k}: {}", fk / f0);
    }
    // the mean mesh force of stage i is T_i / r_bd,i, T_2 = T_1 · 80/32
    for (i, st) in p.stages.iter().enumerate() {
        let mean =
            r.meshes[i].mesh_force_n.iter().sum::<f64>() / r.meshes[i].mesh_force_n.len() as f64;
        let expect = st.pinion_torque / st.base_radius[0];
        println!("mesh {i}: mean force {mean:.1} N, expected {expect:.1} N");
        assert!((mean - expect).abs() < 2e-3 * expect);
    }
    assert!((p.stages[1].pinion_torque - 10.0 * 80.0 / 32.0).abs() < 1e-12);
}

#[test]
fn a_stage_wears_as_the_one_stage_model_at_its_torque() {
    let mut s = Scenario::preset("spectraquest-2-stage").unwrap();
    s.wear.coefficient = 1e-15;
    let t = s.validate_train().unwrap();
    let w = t.wear_runs(&[1e5]).unwrap();
    // the second stage alone: its pair at T_1·80/32 and n_1·32/80
    let mut one = Scenario {
        gear: s.stages[0].gear.clone(),
        ..s.clone()
    };
    one.stages.clear();
    one.operating.pinion_torque = s.operating.pinion_torque * 80.0 / 32.0;
    one.operating.speed_rpm = s.operating.speed_rpm * 32.0 / 80.0;
    let direct = one.validate().unwrap().wear_run(&[1e5 * 0.4]).unwrap();
    let (a, b) = (
        w.stages[1].checkpoints.last().unwrap(),
        direct.checkpoints.last().unwrap(),
    );
    assert!((a.revolutions - 4e4).abs() < 1e-6);
    assert!(a.pinion.max_depth_m > 0.0);
    assert_eq!(a.pinion.depth_m, b.pinion.depth_m);
    assert_eq!(a.gear.depth_m, b.gear.depth_m);
}

#[test]
fn scenario_files_of_both_formats_load_and_a_train_round_trips() {
    // a format-1 file is one stage, unchanged
    let one = Scenario::from_toml_str("format_version = 1\n[gear]\nmodule = 0.004\n").unwrap();
    assert!(one.stages.is_empty());
    assert_eq!(one.gear.module, 0.004);
    assert!(one.validate().is_ok());
    let s = Scenario::preset("spectraquest-2-stage").unwrap();
    let text = s.to_toml_string();
    assert!(text.contains("[[stages]]"));
    let back = Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back, s);
    // one pair asked of a train: a clear error naming the way out
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("--stage"), "{e}");
    // a bad stage is named by its index
    let mut bad = s.clone();
    bad.stages[0].gear.module = -1.0;
    bad.stages.push(Stage {
        shaft_stiffness: f64::NAN,
        ..Stage::default()
    });
    let e = bad.validate_train().unwrap_err().to_string();
    assert!(e.contains("stages[0].gear.module"), "{e}");
    assert!(e.contains("stages[1].shaft_stiffness"), "{e}");
    let _ = Stage::default();
}

/// `Scenario::set` reaches a later stage's keys as `stages[k].…` (what `--set` and the Python
/// package pass on), and answers a wrong index, an unknown key and a wrong value with what
/// would do.
#[test]
fn a_later_stage_is_set_by_its_key() {
    let mut s = Scenario::preset("spectraquest-2-stage").unwrap();
    s.set("stages[0].gear.teeth_pinion", "47").unwrap();
    s.set("stages[0].shaft_stiffness", "3e5").unwrap();
    s.set("stages[0].contact.extended", "false").unwrap();
    assert_eq!(s.stages[0].gear.teeth_pinion, 47);
    assert_eq!(s.stages[0].shaft_stiffness, 3e5);
    assert!(!s.stages[0].contact.extended);
    assert_eq!(s.stage_teeth()[1], [47, 64]);
    // the first stage is untouched, and the train still validates
    assert_eq!(s.stage_teeth()[0], [32, 80]);
    assert!(s.validate_train().is_ok());
    // an out-of-range value passes `set` and is named by validation, as for the first stage
    s.set("stages[0].gear.module", "-1").unwrap();
    let e = s.validate_train().unwrap_err().to_string();
    assert!(e.contains("stages[0].gear.module"), "{e}");
    // no such stage, a mistyped key, a list, a table, each refused with what would do
    s.stages[0].tooth_errors.pitch_pinion = vec![0.0; 47];
    for (key, value, says) in [
        (
            "stages[1].gear.module",
            "0.002",
            "stages[0], the only stage after the first",
        ),
        (
            "stages[x].gear.module",
            "0.002",
            "stages[0], the only stage after the first",
        ),
        (
            "stages[0].shaft_stifness",
            "1e5",
            "did you mean `stages[0].shaft_stiffness`?",
        ),
        (
            "stages[0].tooth_errors.pitch_pinion",
            "1e-6",
            "holds a list",
        ),
        ("stages[0].gear", "3", "unknown scenario key"),
    ] {
        let e = s.set(key, value).unwrap_err().to_string();
        assert!(e.contains(says), "{key}: {e}");
    }
    assert!(matches!(
        s.set("stages[0].gear.teeth_pinion", "many"),
        Err(gearwear_core::ScenarioError::BadValue { .. })
    ));
    // a one-stage scenario has no later stage to set
    let e = Scenario::default()
        .set("stages[0].gear.module", "0.002")
        .unwrap_err()
        .to_string();
    assert!(e.contains("this scenario is one stage"), "{e}");
}

/// Runout of a later stage's gear reaches that stage's mesh: e_r sin(2πk/z) sin α_w on tooth k
/// (docs/model.md §17) is a geometric transmission error once per turn of the intermediate
/// shaft. Far below the train's lowest mode the gears turn to follow it (the mesh force hardly
/// changes), so mesh 2's DTE at that shaft's order — projected on the shaft's own angle over
/// whole turns — is the error itself, e_r sin α_w (the kinematic limit, within 5 %; measured
/// 0.3 % below it, the lowest mode at 288 Hz).
#[test]
fn a_later_stages_runout_modulates_its_mesh_at_its_shaft_speed() {
    let base = Scenario::preset("spectraquest-2-stage").unwrap();
    let once_per_turn = |s: &Scenario| {
        let t = s.validate_train().unwrap();
        let p = t.healthy_problem().unwrap();
        let mut o = short(s, 0.26);
        o.transient = 0.05;
        let r = simulate_train(&p, &o).unwrap();
        let (th, x) = (&r.meshes[1].driving_angle_rad, &r.meshes[1].dte_m);
        let turns = ((th[th.len() - 1] - th[0]) / std::f64::consts::TAU).floor();
        let (mut re, mut im, mut n) = (0.0, 0.0, 0usize);
        for (a, v) in th.iter().zip(x) {
            if a - th[0] >= turns * std::f64::consts::TAU {
                break;
            }
            re += v * a.cos();
            im += v * a.sin();
            n += 1;
        }
        let lowest = train_modes(&p)
            .iter()
            .map(|m| m.frequency_hz)
            .fold(f64::INFINITY, f64::min);
        (2.0 * (re * re + im * im).sqrt() / n as f64, turns, lowest)
    };
    let (clean, _, _) = once_per_turn(&base);
    let mut worn = base.clone();
    let e_r = 2e-6;
    worn.set("stages[0].tooth_errors.runout_pinion", &e_r.to_string())
        .unwrap();
    assert_eq!(
        worn.stage_scenario(1).unwrap().tooth_errors.runout_pinion,
        e_r
    );
    assert!(worn.stage_scenario(0).unwrap().tooth_errors.is_none());
    let (with, turns, lowest) = once_per_turn(&worn);
    let alpha = worn.validate_train().unwrap().stages()[1]
        .pair()
        .working_pressure_angle;
    let kinematic = e_r * alpha.sin();
    println!(
        "mesh 2 DTE at the intermediate shaft's order (12 Hz; lowest mode {lowest:.1} Hz) over {turns} turns: {clean:.3e} m without runout, {with:.3e} m with {e_r:e} m (e_r sin α_w = {kinematic:.3e} m)"
    );
    assert!(turns >= 2.0);
    assert!(
        lowest > 3.0 * 12.0,
        "the check needs 12 Hz well below every mode"
    );
    assert!(with > 20.0 * clean, "{with} vs {clean}");
    assert!(
        (with / kinematic - 1.0).abs() < 0.05,
        "{with} vs {kinematic}"
    );
}

/// The SpectraQuest train on the virtual rig: the record's spectrum has the meshes at 32 and
/// 19.2 input-shaft orders (what the real records show, `../shared/real-gear-data/README.md`),
/// and tacholess estimates of the shafts' speeds, the input's from mesh 1 and the other two's
/// from mesh 2, measure them at 0.4 and 0.3 of the input. The accelerometer is on the
/// intermediate shaft's bearing, which carries a gear of each mesh.
#[test]
fn a_simulated_spectraquest_record_has_the_real_records_orders() {
    use gearwear_core::rig::{RigSettings, TrainSensor};
    use gearwear_core::signal::analysis::{AnalysisSettings, AngleSource, analyse_recording};
    use gearwear_core::signal::spectrum::{Window, amplitude_spectrum};
    let s = Scenario::preset("spectraquest-2-stage").unwrap();
    let t = s.validate_train().unwrap();
    let rig = RigSettings {
        revolutions: 40.0,
        sample_rate_hz: 12_905.0,
        speed_fluctuation: 0.0,
        snr_db: Some(40.0),
        ..RigSettings::default()
    };
    let (_, recs) = t.rig(0.0, &[TrainSensor::on_shaft(1, 2)], 0, &rig).unwrap();
    let rec = &recs[0];
    let f0 = rec.mean_speed_rpm / 60.0;
    let (f, a) = amplitude_spectrum(
        &rec.recording.vibration,
        rec.recording.sample_rate,
        Window::Hann,
    );
    let peak_order = |order: f64| {
        let (mut best, mut at) = (0.0, 0.0);
        for (fi, ai) in f.iter().zip(&a) {
            if (fi / f0 - order).abs() < 1.0 && *ai > best {
                best = *ai;
                at = fi / f0;
            }
        }
        (at, best)
    };
    for order in [32.0, 19.2, 64.0, 38.4] {
        let (at, amp) = peak_order(order);
        println!("line near order {order}: at {at:.3}, {amp:.4} m/s²");
        assert!(
            (at - order).abs() < 0.02,
            "the line near {order} is at {at}"
        );
    }
    // tacholess: the input shaft from mesh 1's line, the other two from mesh 2's, so the
    // ratios are measured, not the train's kinematics applied to one estimate
    let train = t.gear_train();
    let mut speeds = Vec::new();
    for shaft in 0..3 {
        let mut settings = AnalysisSettings {
            train: train.clone(),
            shaft,
            speed_shaft: 0,
            nominal_rpm: Some(1800.0),
            ..AnalysisSettings::gear(32)
        };
        settings.tacho.mesh = Some(if shaft == 0 { 0 } else { 1 });
        let mut no_tach = rec.recording.clone();
        no_tach.tach = None;
        let r = analyse_recording(&no_tach, AngleSource::TachoLess, &settings, None).unwrap();
        let est = r.tacho.as_ref().unwrap();
        println!(
            "shaft {shaft}: {:.2} rpm from mesh {} harmonic {}",
            est.mean_rpm,
            est.stage + 1,
            est.harmonic
        );
        assert_eq!(est.stage, if shaft == 0 { 0 } else { 1 });
        speeds.push(est.mean_rpm);
    }
    assert!((speeds[0] - rec.mean_speed_rpm).abs() < 1e-3 * rec.mean_speed_rpm);
    for (k, ratio) in [(1, 0.4), (2, 0.3)] {
        assert!(
            (speeds[k] / speeds[0] - ratio).abs() < 1e-4,
            "shaft {k}: {}",
            speeds[k] / speeds[0]
        );
    }
}

/// `set_stage` is the inverse of `stage_scenario`: writing a stage back unchanged changes
/// nothing (to rounding of the ratio), and an edit of a stage lands in that stage only.
#[test]
fn a_stage_edited_as_a_pair_writes_back_into_the_train() {
    let s = Scenario::preset("spectraquest-2-stage").unwrap();
    for i in 0..2 {
        let mut t = s.clone();
        t.set_stage(i, &s.stage_scenario(i).unwrap());
        assert_eq!(t.stages, s.stages);
        assert_eq!(t.gear, s.gear);
        assert_eq!(t.system, s.system);
        assert!((t.operating.speed_rpm - s.operating.speed_rpm).abs() < 1e-9);
        assert!((t.operating.pinion_torque - s.operating.pinion_torque).abs() < 1e-12);
    }
    let mut t = s.clone();
    let mut st = s.stage_scenario(1).unwrap();
    st.gear.face_width = 0.02;
    st.modification.tip_relief_amount = 5e-6;
    st.system.coupling_stiffness_input = 3e5;
    st.tooth_errors.tolerance_class = 6;
    st.operating.pinion_torque = 50.0; // the stage's torque: the input's is 50 · 32/80
    t.set_stage(1, &st);
    assert_eq!(t.stages[0].tooth_errors.tolerance_class, 6);
    assert!(
        t.tooth_errors.is_none(),
        "the first stage's errors stay its own"
    );
    assert_eq!(t.stages[0].gear.face_width, 0.02);
    assert_eq!(t.stages[0].modification.tip_relief_amount, 5e-6);
    assert_eq!(t.stages[0].shaft_stiffness, 3e5);
    assert_eq!(t.gear, s.gear);
    assert!((t.operating.pinion_torque - 20.0).abs() < 1e-12);
    assert_eq!(t.stage_scenario(1).unwrap().gear.face_width, 0.02);
    // the first stage's output coupling is the shaft to the second
    let mut t = s.clone();
    let mut st = s.stage_scenario(0).unwrap();
    st.system.coupling_stiffness_output = 4e5;
    t.set_stage(0, &st);
    assert_eq!(t.stages[0].shaft_stiffness, 4e5);
    assert_eq!(
        t.system.coupling_stiffness_output,
        s.system.coupling_stiffness_output
    );
}

/// Dynamic-load wear of a train (docs/model.md §21.2) takes every stage's loads from the
/// train's dynamics. A train of one stage integrates the one-stage equations, so its dynamic
/// loads, updates and depths are the one-stage model's (reference: the one-stage dynamic-load
/// wear, `tests/dynamic_wear.rs`); the wear life follows the same loads.
#[test]
fn a_train_of_one_stage_wears_under_dynamic_loads_as_the_one_stage_model() {
    let mut s = Scenario::default();
    let v = s.validate().unwrap();
    s.modification.tip_relief_amount = v.design_tip_relief_m();
    s.operating.speed_rpm = 3000.0;
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    // the train's integrator is the transient one: the one-stage model on the same solver
    // (the periodic one differs by the transient's undecayed start-up, 2·10⁻⁴ of the depth)
    s.numerics.solver = gearwear_core::scenario::DynamicsSolver::Transient;
    let v = s.validate().unwrap();
    let t = s.validate_train().unwrap();
    let revs = [0.0, 2e5, 4e5];
    let (one, n1) = v.wear_run_dynamic(&revs, 10).unwrap();
    let (train, n2) = t.wear_runs_dynamic(&revs).unwrap();
    assert_eq!(n1, n2, "dynamic updates");
    assert!(n1 >= 2);
    for (a, b) in one.checkpoints.iter().zip(&train.stages[0].checkpoints) {
        for (x, y) in [
            (a.pinion.max_depth_m, b.pinion.max_depth_m),
            (a.gear.max_depth_m, b.gear.max_depth_m),
        ] {
            println!("one-stage {x:e} m, train of one {y:e} m");
            assert!((x - y).abs() <= 1e-6 * x.abs().max(1e-12), "{x} vs {y}");
        }
    }
    assert!(
        train.stages[0]
            .warnings
            .iter()
            .any(|w| w.kind == "dynamic_wear" && w.message.contains("train's dynamics"))
    );
    let limit = 0.5 * one.checkpoints[2].deepest_m();
    let a = v.wear_life(&[], limit, 1e6).unwrap();
    let b = t.wear_life(limit, 1e6).unwrap();
    let (la, lb) = (
        a.life_revolutions.unwrap(),
        b.stages[0].life_revolutions.unwrap(),
    );
    println!("life to {limit:e} m: one-stage {la:.1}, train of one {lb:.1} revolutions");
    assert!((la - lb).abs() <= 1e-6 * la);
    assert_eq!(b.first.as_ref().map(|f| f.stage), Some(0));
}

/// The SpectraQuest train under dynamic loads: every stage wears (finite, positive depths that
/// grow), its result says where its loads came from, and the life names a stage.
#[test]
fn the_spectraquest_train_wears_under_its_own_dynamic_loads() {
    let mut s = Scenario::preset("spectraquest-2-stage").unwrap();
    s.wear.load_model = gearwear_core::scenario::WearLoadModel::Dynamic;
    s.wear.dynamic_update_steps = 2;
    let t = s.validate_train().unwrap();
    let revs = [0.0, 1e5, 2e5];
    let (w, updates) = t.wear_runs_dynamic(&revs).unwrap();
    let mut q = s.clone();
    q.wear.load_model = gearwear_core::scenario::WearLoadModel::QuasiStatic;
    let qs = q.validate_train().unwrap().wear_runs(&revs).unwrap();
    assert!(updates >= 2);
    for (i, (d, r)) in w.stages.iter().zip(&qs.stages).enumerate() {
        let depth = |c: &gearwear_core::wear::WearCheckpoint| c.deepest_m();
        let dd: Vec<f64> = d.checkpoints.iter().map(depth).collect();
        let dq: Vec<f64> = r.checkpoints.iter().map(depth).collect();
        println!(
            "stage {}: dynamic {dd:?} m, quasi-static {dq:?} m ({updates} updates)",
            i + 1
        );
        assert!(dd[1] > 0.0 && dd[2] > dd[1] && dd[2].is_finite());
        // the train's dynamic loads average to its static ones: the same order of depth
        assert!(dd[2] / dq[2] > 0.5 && dd[2] / dq[2] < 3.0, "stage {i}");
        assert!(
            d.warnings
                .iter()
                .any(|w| w.message.contains("train's dynamics"))
        );
    }
}

/// Every stage of a train takes its gears' masses and inertias from its own geometry when
/// they are `auto` (the SpectraQuest preset: 32/80 then 48/64, module 1.5 mm), and a set number
/// as set.
#[test]
fn each_stage_resolves_its_own_masses() {
    use gearwear_core::geometry::{GearPair, derived_masses};
    use gearwear_core::scenario::AutoValue;
    let mut s = Scenario::preset("spectraquest-2-stage").unwrap();
    let p = s.validate_train().unwrap().healthy_problem().unwrap();
    for (i, st) in p.stages.iter().enumerate() {
        let gear = if i == 0 {
            s.gear.clone()
        } else {
            s.stages[i - 1].gear.clone()
        };
        let d = derived_masses(&GearPair::new(&gear), s.material.density);
        assert_eq!(st.mass, [d.mass_pinion, d.mass_gear], "stage {i}");
        assert_eq!(
            [st.inertia[1], st.inertia[2]],
            [d.inertia_pinion, d.inertia_gear],
            "stage {i}"
        );
    }
    // the two stages' gears differ, and so do their masses
    assert!((p.stages[1].mass[1] / p.stages[0].mass[1] - 1.0).abs() > 0.2);
    s.stages[0].mass_gear = AutoValue::Set(0.75);
    s.stages[0].inertia_pinion = AutoValue::Set(1e-3);
    let q = s.validate_train().unwrap().healthy_problem().unwrap();
    assert_eq!(q.stages[1].mass[1], 0.75);
    assert_eq!(q.stages[1].inertia[1], 1e-3);
    assert_eq!(q.stages[1].mass[0], p.stages[1].mass[0]);
    assert_eq!(q.stages[0].mass, p.stages[0].mass);
}
