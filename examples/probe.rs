use gearwear::core::geometry::*;
use gearwear::core::scenario::*;
use gearwear::core::tvms::closed_form::healthy_tooth_compliance;
use gearwear::core::tvms::*;
fn main() {
    let s = Scenario::default();
    let pair = GearPair::new(&s.gear);
    println!(
        "eps {} formula {}",
        pair.contact_ratio,
        GearPair::contact_ratio_formula(&s.gear)
    );
    let g = &pair.pinion;
    let opts = TvmsOptions::default();
    let tm = ToothModel::new(g, &FlankWear::none(), &s.material, 0.016, &opts, "p").unwrap();
    for a1 in [0.0, 0.1, 0.3, 0.45] {
        let t = a1 + g.half_base_angle;
        let c = tm.compliance(t);
        let r = healthy_tooth_compliance(g, a1, 2.068e11, 0.3, 2.068e11, 0.016);
        println!(
            "a1 {a1}: sliced {:?} closed {:?} found {}",
            c.beam, r, c.foundation
        );
    }
    let r = gearwear::core::stiffness_report(&s).unwrap();
    println!("{:?}", r.mesh.summary);
    println!("iso {:?}", r.iso);
    println!("warn {:?}", r.warnings);
    let mut s2 = s.clone();
    s2.gear.teeth_pinion = 17;
    s2.gear.teeth_gear = 38;
    println!("{:?}", gearwear::core::validate(&s2).map(|x| x.1));
    for b in [0.002, 0.004, 0.008, 0.02, 0.025] {
        let g = GearGeometry {
            bore_radius: b,
            ..pair.pinion.clone()
        };
        println!("bore {b} {:?}", SainsotCoefficients::new(&g));
    }
    for z in [17u32, 19, 30, 62, 100] {
        let p = GearParams {
            teeth_pinion: z,
            ..GearParams::default()
        };
        let pr = GearPair::new(&p);
        println!("z {z} {:?}", SainsotCoefficients::new(&pr.pinion));
    }
    let t = 0.2 + g.half_base_angle;
    for n in [75usize, 150, 300, 600, 1200, 2400] {
        let o = TvmsOptions {
            slices: n,
            ..TvmsOptions::default()
        };
        let m = ToothModel::new(g, &FlankWear::none(), &s.material, 0.016, &o, "p").unwrap();
        println!("n {n} {:.10e}", m.compliance(t).beam.bending);
    }
}
#[allow(dead_code)]
fn f() {}
