//! The periodic steady state (shooting, docs/model.md §7.3) against the transient
//! integration, its independent reference: the same equations integrated from static
//! equilibrium for long enough that the start-up has decayed (40 revolutions; the slowest
//! mode's multiplier per mesh cycle is below 0.8 on these cases, so 760 cycles leave
//! nothing of it), at a 100 kHz output. The transient's harmonics are read with a Hann window
//! over its whole revolutions ([`hann_orders`]): the plain order tracking of a finite record
//! leaked the large high harmonics into 1×–5× through its ends before it had a Hann window
//! (up to 4 % at 20 kHz and 0.8 % at 100 kHz on the default pair, varying with where the
//! record starts); the Hann DFT here is the independent reference.

use gearwear_core::Scenario;
use gearwear_core::dynamics::dof::{GEAR_Y, PINION};
use gearwear_core::dynamics::{PeriodicOptions, solve_periodic};
use gearwear_core::pipeline::{SimulatedState, dynamics_options, simulate_state, validate};
use gearwear_core::scenario::{DynamicsSolver, Fault, FaultGear, FaultKind};
use gearwear_core::signal::spectrum::mesh_harmonics;
use std::f64::consts::TAU;

/// The checkpoint at `revs` of `s` solved by `solver` at a 100 kHz output.
/// Amplitudes of mesh harmonics h = 1..=`count` of `x` sampled at times `time` [s] over
/// which the pinion turns by `angle` [rad]: the DFT at h·z times the mean shaft frequency
/// ω̄ = (θ_end − θ_0)/(t_end − t_0), over the record's whole revolutions at ω̄, with a Hann
/// window (weight 1 − cos 2πu, u from 0 to 1, so the partial samples at the ends weigh
/// nothing; revolution orders are whole bins, so the mesh harmonics and their sidebands at
/// ±1 revolution order, R bins away, do not leak into one another), divided by half the
/// window's sum. In time, as the core's order tracking between once-a-revolution marks: the
/// instantaneous pinion angle carries the torsional vibration at the mesh frequency, which
/// moves a share of the large high harmonics onto neighbouring orders in the angle domain.
fn hann_orders(x: &[f64], time: &[f64], angle: &[f64], z: u32, count: usize) -> Vec<f64> {
    let n = x.len();
    let w_mean = (angle[n - 1] - angle[0]) / (time[n - 1] - time[0]);
    let revs = ((angle[n - 1] - angle[0]) / TAU).floor();
    let span = revs * TAU / w_mean;
    let (mut acc, mut wsum) = (vec![(0.0, 0.0); count], 0.0);
    for i in 0..n {
        let u = (time[i] - time[0]) / span;
        if u >= 1.0 {
            break;
        }
        let w = 1.0 - (TAU * u).cos();
        wsum += w;
        for (h, a) in acc.iter_mut().enumerate() {
            let ph = (h + 1) as f64 * f64::from(z) * w_mean * (time[i] - time[0]);
            a.0 += w * x[i] * ph.cos();
            a.1 += w * x[i] * ph.sin();
        }
    }
    acc.iter()
        .map(|(c, s)| 2.0 * (c * c + s * s).sqrt() / wsum)
        .collect()
}

fn run(s: &Scenario, revs: f64, solver: DynamicsSolver) -> SimulatedState {
    let mut s = s.clone();
    s.numerics.solver = solver;
    s.numerics.output_rate = 100e3;
    s.numerics.transient_revolutions = 40.0;
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[revs]).unwrap();
    simulate_state(&v, &wear.checkpoints[0], &dynamics_options(&s, None, None)).unwrap()
}

/// The DTE of `b` at each sample of `a`, interpolated linearly in the pinion angle modulo the
/// period Θ [rad] (`b` sampled densely over a whole number of periods).
fn dte_at_phases_of(a: &SimulatedState, b: &SimulatedState, theta: f64) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = b
        .signals
        .pinion_angle_rad
        .iter()
        .zip(&b.signals.dte_m)
        .map(|(&t, &d)| (t.rem_euclid(theta), d))
        .collect();
    pts.sort_by(|x, y| x.0.total_cmp(&y.0));
    // wrapped around the period at both ends
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    pts.insert(0, (last.0 - theta, last.1));
    pts.push((first.0 + theta, first.1));
    a.signals
        .pinion_angle_rad
        .iter()
        .zip(&a.signals.dte_m)
        .map(|(&t, &d)| {
            let ph = t.rem_euclid(theta);
            let i = pts.partition_point(|p| p.0 < ph).clamp(1, pts.len() - 1);
            let (p0, p1) = (pts[i - 1], pts[i]);
            let w = if p1.0 > p0.0 {
                (ph - p0.0) / (p1.0 - p0.0)
            } else {
                0.0
            };
            (d, p0.1 + w * (p1.1 - p0.1))
        })
        .collect()
}

/// Periodic against transient on one checkpoint: 1×–5× of ÿ_g and ÿ_p and their RMS within
/// 0.5 %, the DTE at every sample within 0.5 % of its peak-to-peak; the report names the
/// periodic solver, its orbit is stable and of the expected period (`cycles` mesh cycles).
fn agrees(s: &Scenario, revs: f64, cycles: u64, label: &str) -> (SimulatedState, SimulatedState) {
    let p = run(s, revs, DynamicsSolver::Periodic);
    let t = run(s, revs, DynamicsSolver::Transient);
    assert_eq!(p.solver.solver, "periodic", "{label}: {:?}", p.solver);
    assert_eq!(t.solver.solver, "transient");
    let stats = p.solver.periodic.unwrap();
    assert_eq!(stats.mesh_cycles, cycles, "{label}");
    assert!(
        stats.floquet_max < 1.0 && stats.residual < 1e-8,
        "{label}: {stats:?}"
    );
    let z = s.gear.teeth_pinion;
    let ts = &t.signals;
    for (name, a, b) in [
        (
            "gear_y",
            &p.harmonics_gear_y,
            hann_orders(&ts.accel_gear_y, &ts.time_s, &ts.pinion_angle_rad, z, 5),
        ),
        (
            "pinion_y",
            &p.harmonics_pinion_y,
            hann_orders(&ts.accel_pinion_y, &ts.time_s, &ts.pinion_angle_rad, z, 5),
        ),
    ] {
        for h in 0..5 {
            let e = (a[h] - b[h]).abs() / b[h];
            assert!(
                e < 5e-3,
                "{label} {name} {}×: periodic {} transient {} ({:.3} %)",
                h + 1,
                a[h],
                b[h],
                100.0 * e
            );
        }
    }
    // and the transient checkpoint's own 1×–5× (the core's order tracking) as well
    for (a, b) in p.harmonics_gear_y.iter().zip(&t.harmonics_gear_y) {
        assert!(
            (a - b).abs() < 5e-3 * b,
            "{label}: periodic {a}, transient's own {b}"
        );
    }
    for (a, b) in [
        (p.rms_gear_y, t.rms_gear_y),
        (p.rms_pinion_y, t.rms_pinion_y),
    ] {
        assert!(
            (a - b).abs() / b < 5e-3,
            "{label} RMS: periodic {a} transient {b}"
        );
    }
    let theta = cycles as f64 * TAU / f64::from(z);
    let d = &t.signals.dte_m;
    let pp =
        d.iter().copied().fold(f64::MIN, f64::max) - d.iter().copied().fold(f64::MAX, f64::min);
    let pairs = dte_at_phases_of(&t, &p, theta);
    let worst = pairs.iter().map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(
        worst < 5e-3 * pp,
        "{label}: DTE differs by {worst:.3e} m, peak-to-peak {pp:.3e} m"
    );
    eprintln!(
        "{label}: {} iterations, {} Jacobians, {} steps (transient {}), |μ|max {:.3}, DTE within {:.2e} of p-p, contact loss {:.3} / {:.3}",
        stats.iterations,
        stats.jacobians,
        stats.steps,
        t.signals.steps,
        stats.floquet_max,
        worst / pp,
        p.signals.contact_loss_fraction,
        t.signals.contact_loss_fraction
    );
    (p, t)
}

#[test]
fn default_pair_unworn_and_worn() {
    let s = Scenario::default();
    agrees(&s, 0.0, 1, "default, unworn");
    agrees(&s, 3e6, 1, "default, 3e6 rev");
}

#[test]
fn heavy_wear_with_contact_loss() {
    let mut s = Scenario::default();
    s.wear.coefficient = 3e-16;
    let (p, t) = agrees(&s, 3e6, 1, "heavy wear");
    assert!(
        t.signals.contact_loss_fraction > 0.02,
        "no contact loss: {}",
        t.signals.contact_loss_fraction
    );
    assert!((p.signals.contact_loss_fraction - t.signals.contact_loss_fraction).abs() < 0.01);
}

#[test]
fn pitch_errors_take_the_hunting_period() {
    let mut s = Scenario::default();
    s.tooth_errors.tolerance_class = 6;
    s.tooth_errors.seed = 3;
    agrees(&s, 0.0, 19, "pitch errors");
}

#[test]
fn a_cracked_pinion_tooth_takes_a_pinion_revolution() {
    let mut s = Scenario::default();
    s.faults.push(Fault {
        gear: FaultGear::Pinion,
        tooth: 0,
        kind: FaultKind::Crack,
        size: 0.5,
        ..Fault::default()
    });
    agrees(&s, 0.0, 19, "cracked tooth");
}

#[test]
fn fzg_c_pair() {
    let s = Scenario::preset("fzg-c").unwrap();
    agrees(&s, 0.0, 1, "fzg-c");
}

/// Order tracking (`mesh_harmonics`) of a 20-revolution record at 20 kHz reads the periodic
/// orbit's exact Fourier coefficients within 0.1 % wherever the record starts (1×–3×; its
/// Hann window in the phase: without it 1× moved between 0.609 and 0.647 m/s², ±3 %, with the
/// record's start, the large high harmonics leaking through the record's ends).
#[test]
fn order_tracking_reads_the_exact_harmonics_wherever_the_record_starts() {
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[0.0]).unwrap();
    let o = dynamics_options(&s, None, None);
    let p = gearwear_core::pipeline::problem_of(&v, &wear.checkpoints[0]).unwrap();
    let orbit = solve_periodic(&p, &o, &PeriodicOptions::default()).unwrap();
    let r = orbit.record(&p, &o);
    let exact = orbit.mesh_harmonics(GEAR_Y, 3);
    for k in [0usize, 3, 7, 11, 17] {
        let h = mesh_harmonics(&r.accel_gear_y[k..], &r.pinion_angle_rad[k..], 19, 1024, 3);
        for (a, b) in h.iter().zip(&exact) {
            assert!(
                (a - b).abs() < 1e-3 * b,
                "start {k}: tracked {h:?}, exact {exact:?}"
            );
        }
    }
    assert!(r.pinion_angle_rad[0] == 0.0 && orbit.start()[PINION] == 0.0);
}

/// The reference estimator reads a synthetic record of known harmonics, a constant offset
/// and a sideband at one revolution order beside 1× to 10⁻⁶.
#[test]
fn hann_orders_reads_a_synthetic_record() {
    let (z, n, fs) = (16u32, 80_000, 100e3);
    let w = 25.3 * TAU;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let angle: Vec<f64> = time.iter().map(|t| 0.3 + w * t).collect();
    let x: Vec<f64> = time
        .iter()
        .map(|&t| {
            1.15 * (16.0 * w * t + 0.3).cos()
                + 0.4 * (17.0 * w * t).cos()
                + 177.0 * (80.0 * w * t).sin()
                + 50.0 * (160.0 * w * t).cos()
                + 3.0
        })
        .collect();
    let h = hann_orders(&x, &time, &angle, z, 5);
    assert!(
        (h[0] - 1.15).abs() < 1e-6 && (h[4] - 177.0).abs() < 1e-6 && h[1] < 1e-6,
        "{h:?}"
    );
}

/// Convergence in the step: the periodic orbit's exact 1×–3× of ÿ_g at Δt = 5, 2.5, 1.25 and
/// 0.625 µs on the default pair (split steps, so RK4 keeps its order through the contact
/// jumps; the output FIR is re-designed for each step's decimation): every step within 10⁻³
/// of the finest, the default 2.5 µs within 3·10⁻⁴.
#[test]
fn periodic_harmonics_converge_with_the_step() {
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[0.0]).unwrap();
    let p = gearwear_core::pipeline::problem_of(&v, &wear.checkpoints[0]).unwrap();
    let h: Vec<Vec<f64>> = [5e-6, 2.5e-6, 1.25e-6, 0.625e-6]
        .iter()
        .map(|&dt| {
            let o = gearwear_core::dynamics::DynamicsOptions {
                time_step: dt,
                ..dynamics_options(&s, None, None)
            };
            let orbit = solve_periodic(&p, &o, &PeriodicOptions::default()).unwrap();
            orbit.mesh_harmonics(GEAR_Y, 3)
        })
        .collect();
    eprintln!("{h:?}");
    for k in 0..3 {
        let fine = h[3][k];
        for (i, hi) in h.iter().enumerate().take(3) {
            let e = (hi[k] - fine).abs() / fine;
            assert!(e < if i == 1 { 3e-4 } else { 1e-3 }, "{}×: {h:?}", k + 1);
        }
    }
}

/// Continuation over wear: the checkpoint at 1.2·10⁶ revolutions solved from the orbit and
/// monodromy of the one at 9·10⁵ (as the app's and the CLI's sweeps do) is the orbit solved
/// from static equilibrium — 1×–5× within 10⁻⁶, the DTE within 10⁻⁶ of its peak at every
/// sample — for under a quarter of its integration steps (measured: 5 052 against 32 838), and
/// still reports a stable orbit.
#[test]
fn a_checkpoint_continued_from_its_neighbour_is_the_cold_orbit_for_a_fraction_of_the_steps() {
    use gearwear_core::pipeline::StateRun;
    let s = Scenario::default();
    let v = validate(&s).unwrap();
    let wear = v.wear_run(&[9e5, 1.2e6]).unwrap();
    let o = dynamics_options(&s, None, None);
    let solve = |i: usize, warm| {
        let mut run = StateRun::new(&v, &wear.checkpoints[i], &o)
            .unwrap()
            .with_warm(warm);
        while !run.advance(usize::MAX).unwrap() {}
        let w = run.warm_start();
        (run.finish(), w)
    };
    let (_, warm) = solve(0, None);
    assert!(warm.is_some());
    let (cold, _) = solve(1, None);
    let (cont, _) = solve(1, warm);
    let (sc, sw) = (cold.solver.periodic.unwrap(), cont.solver.periodic.unwrap());
    assert!(sw.steps * 4 < sc.steps, "{sw:?} against {sc:?}");
    assert!(sw.floquet_max < 1.0 && sw.residual < 1e-8);
    for (a, b) in cont.harmonics_gear_y.iter().zip(&cold.harmonics_gear_y) {
        assert!((a - b).abs() < 1e-6 * b, "{a} vs {b}");
    }
    let peak = cold
        .signals
        .dte_m
        .iter()
        .fold(0.0f64, |m, d| m.max(d.abs()));
    for (a, b) in cont.signals.dte_m.iter().zip(&cold.signals.dte_m) {
        assert!((a - b).abs() < 1e-6 * peak);
    }
}
