//! Extended tooth contact (docs/model.md §4.1): the separation against an independent
//! computation of the two outlines' distance and the small-gap closed form, the extension
//! against the load, and the quasi-static limit of the dynamics it restores.

use gearwear_core::contact::extended::separation;
use gearwear_core::dynamics::{DynamicsOptions, simulate};
use gearwear_core::geometry::{GearGeometry, GearPair};
use gearwear_core::pipeline::healthy_problem;
use gearwear_core::scenario::{FrictionModel, Scenario};

fn pair(z1: u32, z2: u32, m: f64) -> GearPair {
    let mut s = Scenario::default();
    s.gear.teeth_pinion = z1;
    s.gear.teeth_gear = z2;
    s.gear.module = m;
    s.gear.pressure_angle_deg = 20.0;
    s.gear.profile_shift_pinion = 0.0;
    s.gear.profile_shift_gear = 0.0;
    GearPair::new(&s.gear)
}

/// The flank of `g` placed about `centre` so that its point at roll `t_q` lies at `q` with
/// its normal along the x axis (the line of action): the tooth-frame outline of
/// `GearGeometry::flank_point` turned about the centre, the mirror side chosen by that normal.
/// Returns the placement as a function of the roll.
fn placed(g: &GearGeometry, centre: [f64; 2], q: [f64; 2], t_q: f64) -> impl Fn(f64) -> [f64; 2] {
    let polar = |t: f64| {
        let (x, y) = g.flank_point(t);
        (x.hypot(y), x.atan2(y))
    };
    let arg_q = (q[1] - centre[1]).atan2(q[0] - centre[0]);
    let place = move |sign: f64, t: f64| {
        let (r, b) = polar(t);
        let c = arg_q - sign * polar(t_q).1;
        let a = c + sign * b;
        [centre[0] + r * a.cos(), centre[1] + r * a.sin()]
    };
    // the flank's tangent at q is perpendicular to the line of action (x): pick that mirror
    let dt = 1e-6;
    let sign = [1.0, -1.0]
        .into_iter()
        .min_by(|&a, &b| {
            let d = |s: f64| (place(s, t_q + dt)[0] - place(s, t_q - dt)[0]).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    move |t| place(sign, t)
}

/// Least distance from `p` to the polyline through `pts` [m].
fn distance_to(p: [f64; 2], pts: &[[f64; 2]]) -> f64 {
    pts.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let u =
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            (p[0] - a[0] - u * dx).hypot(p[1] - a[1] - u * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The gap before A and after E in the units of δ against the Euclidean distance between
/// the tip corner and the mating flank, each placed from its own tooth-frame outline
/// (independent of the ψ formula; the distance the flank's own rotation closes is exactly the
/// normal distance). Tolerance 0.5 % + 2 nm (the polyline of 40 000 points). And the small-gap
/// closed form ½ℓ²(1/ρ₁ + 1/ρ₂) (ℓ the corner's distance from the line of action, ρ the two
/// conjugate involutes' radii of curvature at Q), asymptotic: within 1 % at s = 1 µm.
#[test]
fn separation_is_the_outlines_distance() {
    for (z1, z2, m) in [(20, 40, 2e-3), (30, 30, 3e-3), (17, 71, 4e-3)] {
        let p = pair(z1, z2, m);
        let (rb1, rb2) = (p.pinion.base_radius, p.gear.base_radius);
        let o1 = [0.0, 0.0];
        let o2 = [p.loa.n1n2, rb1 + rb2];
        let theta_e = p.contact_ratio * p.mesh_period();
        for s_mm in [0.02, 0.1, 0.3, 0.6] {
            let ds = s_mm * 1e-3;
            for approach in [true, false] {
                let theta = if approach {
                    -ds / rb1
                } else {
                    theta_e + ds / rb1
                };
                let Some((g, _)) = separation(&p, theta) else {
                    panic!("no separation at s = {s_mm} mm ({z1}/{z2})");
                };
                let sq = p.loa.start + rb1 * theta;
                let q = [sq, rb1];
                let (t1q, t2q) = (sq / rb1, (p.loa.n1n2 - sq) / rb2);
                let pin = placed(&p.pinion, o1, q, t1q);
                let gear = placed(&p.gear, o2, q, t2q);
                let (corner, flank): ([f64; 2], Vec<[f64; 2]>) = if approach {
                    let lo = p.pinion.lowest_involute_roll();
                    let hi = p.pinion.tip_roll();
                    (
                        gear(p.gear.tip_roll()),
                        (0..=40_000)
                            .map(|i| pin(lo + (hi - lo) * i as f64 / 40_000.0))
                            .collect(),
                    )
                } else {
                    let lo = p.gear.lowest_involute_roll();
                    let hi = p.gear.tip_roll();
                    (
                        pin(p.pinion.tip_roll()),
                        (0..=40_000)
                            .map(|i| gear(lo + (hi - lo) * i as f64 / 40_000.0))
                            .collect(),
                    )
                };
                let d = distance_to(corner, &flank);
                assert!(
                    (g - d).abs() < 5e-3 * d + 2e-9,
                    "{z1}/{z2} m {m}, s {s_mm} mm, approach {approach}: g {g:e} vs distance {d:e}"
                );
                if s_mm == 0.02 {
                    // the small-gap form is asymptotic (the ratio tends to 1 linearly in s):
                    // at s = 1 µm within 1 %
                    let sm = 1e-6;
                    let th = if approach {
                        -sm / rb1
                    } else {
                        theta_e + sm / rb1
                    };
                    let (g1, _) = separation(&p, th).unwrap();
                    let sq = p.loa.start + rb1 * th;
                    let q = [sq, rb1];
                    let (t1q, t2q) = (sq / rb1, (p.loa.n1n2 - sq) / rb2);
                    let c = if approach {
                        placed(&p.gear, o2, q, t2q)(p.gear.tip_roll())
                    } else {
                        placed(&p.pinion, o1, q, t1q)(p.pinion.tip_roll())
                    };
                    let l = (c[1] - rb1).abs();
                    let closed = 0.5 * l * l * (1.0 / sq + 1.0 / (p.loa.n1n2 - sq));
                    assert!(
                        (g1 / closed - 1.0).abs() < 0.01,
                        "{z1}/{z2}, approach {approach}: g {g1:e} vs ½ℓ²(1/ρ₁+1/ρ₂) {closed:e}"
                    );
                }
            }
        }
    }
}

fn quiet(mut s: Scenario) -> Scenario {
    // the quasi-static analysis is frictionless: with friction the normal load itself
    // follows the friction moments by ±μR/r_b (≈ ±4 % here) at any speed
    s.lubricant.friction_model = FrictionModel::Constant;
    s.lubricant.constant_friction = 0.0;
    s
}

/// The pairs outside the path carry nothing at a load that tends to zero, and more, over a
/// longer stretch, as the load grows; off, the analysis has no extension at all.
#[test]
fn the_extension_grows_with_the_load() {
    let loaded = |torque: f64, on: bool| {
        let mut s = Scenario::default();
        s.operating.pinion_torque = torque;
        s.contact.extended = on;
        let v = s.validate().unwrap();
        let cp = gearwear_core::wear::WearSimulation::unworn_checkpoint(v.pair(), &s).unwrap();
        let c = cp.contact;
        let x = c.extended?;
        let nodes = x
            .before
            .iter()
            .chain(&x.after)
            .filter(|p| p.force_n > 0.0)
            .count();
        let (fb, fa) = x.carried_force();
        Some((nodes, (fb + fa) / c.normal_force))
    };
    assert!(loaded(60.0, false).is_none());
    // at a vanishing load the separation exceeds the reach of the tables at once (no nodes)
    // or no node outside the path carries
    if let Some((n0, f0)) = loaded(1e-4, true) {
        assert_eq!((n0, f0), (0, 0.0), "at 1e-4 N·m");
    }
    let mut last = (0, 0.0);
    for t in [30.0, 60.0, 120.0] {
        let (n, f) = loaded(t, true).unwrap();
        assert!(
            n > last.0 && f > last.1,
            "{t} N·m: {n} nodes, share {f} after {last:?}"
        );
        last = (n, f);
    }
}

/// The quasi-static limit (docs/model.md §4.1, issue's bound): at 100 rpm the dynamic mesh
/// force's maximum over its mean ≤ 1.05 and the DTE over a mesh cycle equals the loaded STE
/// of the contact analysis within 5 % of its mean; without extended contact the entering pair's
/// step makes the mesh ring (K_v ≥ 1.4 — the behaviour this model choice removes).
#[test]
fn the_dynamics_meet_the_quasi_static_limit() {
    for on in [true, false] {
        let mut s = quiet(Scenario::default());
        s.operating.speed_rpm = 100.0;
        s.contact.extended = on;
        let (_, p) = healthy_problem(&s).unwrap();
        let o = DynamicsOptions {
            time_step: 5e-6,
            output_rate: 20_000.0,
            duration: 0.6,
            transient: 0.3,
            split_at_events: true,
            mesh_locked_step: false,
        };
        let r = simulate(&p, &o).unwrap();
        let mean = r.mesh_force_n.iter().sum::<f64>() / r.mesh_force_n.len() as f64;
        let kv = r.mesh_force_n.iter().copied().fold(0.0, f64::max) / mean;
        if !on {
            assert!(kv >= 1.4, "off: K_v {kv}");
            continue;
        }
        assert!(kv <= 1.05, "K_v {kv} at 100 rpm");
        let v = s.validate().unwrap();
        let cp = gearwear_core::wear::WearSimulation::unworn_checkpoint(v.pair(), &s).unwrap();
        let ste = &cp.contact.transmission_error_m;
        let n = ste.len();
        let period = v.pair().mesh_period();
        let (mut sum, mut cnt) = (vec![0.0; n], vec![0usize; n]);
        for (th, d) in r.pinion_angle_rad.iter().zip(&r.dte_m) {
            let i = ((th.rem_euclid(period) / period * n as f64) as usize).min(n - 1);
            sum[i] += d;
            cnt[i] += 1;
        }
        let ste_mean = ste.iter().sum::<f64>() / n as f64;
        let worst = (0..n)
            .filter(|&i| cnt[i] > 0)
            .map(|i| (sum[i] / cnt[i] as f64 - ste[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 0.05 * ste_mean,
            "DTE − STE up to {worst:e} m against STE mean {ste_mean:e} m"
        );
    }
}

/// Where a tip corner touches outside the path it slides over the facing flank: each point
/// it passes is slid over by the contact band, S = 2a_h, so a pass wears k·p·2a_h = k·4F/(πW)
/// there (Archard with the Hertz band; independent of the radii). One wear step of 1000
/// revolutions from the unworn default pair, on against off: on the pinion's lower flank the
/// nodes the gear's corner sweeps before A (from A, the nearest outside node's load up to its
/// facing point) (whose own path loads are the same both ways: no
/// pair outside the path shares those positions) are deeper by exactly that, interpolated in
/// the facing roll between the nodes outside the path (relative 1e-9); the gear's tip, the
/// corner itself, wears the same both ways (its rounding by wear is not modelled).
#[test]
fn the_corner_wears_the_flank_it_sweeps() {
    let run = |on: bool| {
        let mut s = Scenario::default();
        s.contact.extended = on;
        let v = s.validate().unwrap();
        (s.clone(), v.wear_run(&[0.0, 1000.0]).unwrap().checkpoints)
    };
    let (s, on) = run(true);
    let (_, off) = run(false);
    let x = on[0].contact.extended.as_ref().expect("extended contact");
    let eng = &on[0].contact.engagement;
    let per_newton = s.wear.coefficient * 4.0 / (std::f64::consts::PI * s.gear.face_width);
    let revs = on[1].revolutions;
    assert_eq!((on[1].steps, off[1].steps), (1, 1));
    // the swept pinion nodes: facing rolls of the loaded nodes before A, ascending
    let mut pts: Vec<(f64, f64)> = x
        .before
        .iter()
        .map(|p| (p.roll_pinion, p.force_n))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
    let mut checked = 0;
    for (j, c) in eng.iter().enumerate() {
        let t = c.roll_pinion;
        // the sweep starts at A (the path's first node) and takes the nearest outside node's
        // load up to its facing point
        if !(t >= eng[0].roll_pinion && t < hi) || j >= on[0].contact.points - x.before.len() {
            continue;
        }
        let f = if t < lo {
            pts[0].1
        } else {
            let i = pts.partition_point(|p| p.0 <= t);
            let (a, b) = (pts[i - 1], pts[i]);
            a.1 + (t - a.0) / (b.0 - a.0) * (b.1 - a.1)
        };
        let extra = on[1].pinion.depth_m[j] - off[1].pinion.depth_m[j];
        let expect = per_newton * f * revs;
        assert!(
            (extra - expect).abs() <= 1e-9 * expect.abs().max(1e-15),
            "node {j}: {extra:e} vs {expect:e}"
        );
        if f > 0.0 {
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked} swept nodes carry");
    let tip = off[1].gear.depth_m.len() - 1;
    assert_eq!(on[1].gear.depth_m[tip], off[1].gear.depth_m[tip]);
}
