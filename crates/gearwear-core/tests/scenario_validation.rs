//! Scenario parsing, editing and validation: every rule names its field.

use gearwear_core::scenario::{PRESETS, Scenario};
use gearwear_core::{ScenarioError, validate};

fn fields(s: &Scenario) -> Vec<String> {
    match validate(s) {
        Err(ScenarioError::Invalid(p)) => p.into_iter().map(|p| p.field).collect(),
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => vec![],
    }
}

#[test]
fn presets_are_valid_and_round_trip_through_toml() {
    for p in PRESETS {
        let s = (p.build)();
        if s.stages.is_empty() {
            assert!(validate(&s).is_ok(), "{}: {:?}", p.name, validate(&s).err());
        } else {
            // a gear train: every stage valid at its operating point
            let t = s.validate_train();
            assert!(t.is_ok(), "{}: {:?}", p.name, t.err());
        }
        assert!(!s.source.is_empty());
        let back = Scenario::from_toml_str(&s.to_toml_string()).unwrap();
        assert_eq!(back, s, "{}", p.name);
    }
    assert!(matches!(
        Scenario::preset("nope"),
        Err(ScenarioError::UnknownPreset { .. })
    ));
}

#[test]
fn each_rule_rejects_with_the_field_named() {
    let cases: Vec<(&str, &str, &str)> = vec![
        ("gear.teeth_pinion", "12", "gear.teeth_pinion"), // undercut
        ("gear.addendum_coeff", "0.55", "contact_ratio"), // ε < 1
        ("gear.bore_radius_pinion", "0.03", "gear.bore_radius_pinion"), // bore ≥ r_f
        ("gear.bore_radius_gear", "0.0264", "gear.bore_radius_gear"), // bore = r_f
        ("gear.module", "0", "gear.module"),
        ("gear.face_width", "-0.01", "gear.face_width"),
        ("material.youngs_modulus", "-1", "material.youngs_modulus"),
        ("material.poisson_ratio", "0.5", "material.poisson_ratio"),
        ("material.poisson_ratio", "0", "material.poisson_ratio"),
        ("operating.speed_rpm", "nan", "operating.speed_rpm"),
        ("wear.coefficient", "-1e-17", "wear.coefficient"),
    ];
    for (key, value, field) in cases {
        let mut s = Scenario::default();
        s.set(key, value).unwrap();
        let f = fields(&s);
        assert!(f.iter().any(|x| x == field), "{key}={value}: got {f:?}");
        let msg = validate(&s).unwrap_err().to_string();
        assert!(msg.contains(field) && msg.contains("must be"), "{msg}");
    }
}

#[test]
fn all_problems_are_reported_at_once() {
    let mut s = Scenario::default();
    s.set("gear.module", "-1").unwrap();
    s.set("material.poisson_ratio", "0.7").unwrap();
    s.set("operating.pinion_torque", "0").unwrap();
    let f = fields(&s);
    assert_eq!(f.len(), 3, "{f:?}");
}

#[test]
fn unknown_keys_are_rejected_with_their_name() {
    let e = Scenario::from_toml_str("[gear]\nteeth_pinon = 20\n").unwrap_err();
    assert!(e.to_string().contains("teeth_pinon"), "{e}");
    let e = Scenario::from_toml_str("colour = 3\n").unwrap_err();
    assert!(e.to_string().contains("colour"), "{e}");
    let mut s = Scenario::default();
    assert!(matches!(
        s.set("gear.teeth", "3"),
        Err(ScenarioError::UnknownKey(..))
    ));
    assert!(matches!(
        s.set("gear", "3"),
        Err(ScenarioError::UnknownKey(..))
    ));
    // a typo is answered with the nearest key; something far from every key gets no guess
    let e = s.set("wear.coeficient", "1e-16").unwrap_err().to_string();
    assert!(e.contains("did you mean `wear.coefficient`?"), "{e}");
    let e = s.set("colour.of.the.sky", "3").unwrap_err().to_string();
    assert!(!e.contains("did you mean"), "{e}");
    assert!(matches!(
        s.set("gear.teeth_pinion", "many"),
        Err(ScenarioError::BadValue { .. })
    ));
    assert!(matches!(
        s.set("gear.teeth_pinion", "-3"),
        Err(ScenarioError::BadValue { .. })
    ));
}

#[test]
fn partial_files_fill_defaults_and_versions_are_checked() {
    let s = Scenario::from_toml_str("[gear]\nteeth_pinion = 23\n").unwrap();
    assert_eq!(s.gear.teeth_pinion, 23);
    assert_eq!(s.gear.teeth_gear, Scenario::default().gear.teeth_gear);
    let e = Scenario::from_toml_str("format_version = 99\n").unwrap_err();
    assert!(matches!(e, ScenarioError::Version { found: 99, .. }));
    let e = Scenario::from_toml_str("[gear]\nmodule = \"big\"\n").unwrap_err();
    assert!(e.to_string().contains("gear.module"), "{e}");
}

#[test]
fn every_documented_cli_key_can_be_set() {
    for (k, v) in [
        ("gear.teeth_pinion", "21"),
        ("gear.teeth_gear", "40"),
        ("gear.module", "0.004"),
        ("gear.pressure_angle_deg", "25"),
        ("gear.face_width", "0.02"),
        ("gear.bore_radius_pinion", "0.012"),
        ("gear.bore_radius_gear", "0.02"),
        ("material.youngs_modulus", "2.1e11"),
        ("material.poisson_ratio", "0.29"),
        ("operating.speed_rpm", "3000"),
        ("operating.pinion_torque", "80"),
        ("wear.coefficient", "1e-16"),
        ("material.beam_modulus", "plane_strain"),
    ] {
        let mut s = Scenario::default();
        s.set(k, v).unwrap_or_else(|e| panic!("{k}: {e}"));
        assert_ne!(s, Scenario::default(), "{k}");
    }
}

#[test]
fn sainsot_out_of_range_warns_and_travels_with_the_result() {
    let ok = gearwear_core::stiffness_report(&Scenario::default()).unwrap();
    assert!(
        ok.warnings.iter().all(|w| w.kind != "sainsot_range"),
        "{:?}",
        ok.warnings
    );
    let mut s = Scenario::default();
    // a 62-tooth pinion on the default 13.2 mm bore: h_f = 7.2, P* = 13.54 > 13.47
    s.set("gear.teeth_pinion", "62").unwrap();
    let r = gearwear_core::stiffness_report(&s).unwrap();
    let w: Vec<_> = r
        .warnings
        .iter()
        .filter(|w| w.kind == "sainsot_range")
        .collect();
    assert!(!w.is_empty());
    assert!(w[0].message.contains("pinion"));
}

/// Regression (found by the scenario property test): a huge value that passed "> 0" made the
/// mesh stiffness infinite; every quantity now has a ceiling and the message names it.
#[test]
fn huge_values_are_rejected_with_their_ceiling() {
    for (key, v) in [
        ("gear.face_width", "1e300"),
        ("operating.pinion_torque", "1e300"),
        ("system.bearing_stiffness_gear", "1e300"),
    ] {
        let mut s = gearwear_core::Scenario::default();
        s.set(key, v).unwrap();
        let p = s.problems();
        assert!(
            p.iter()
                .any(|q| q.field == key && q.to_string().contains("in (0,")),
            "{key}: {p:?}"
        );
    }
}

/// The field table covers every parameter of the scenario file exactly once, each entry reads
/// and writes the value `--set` addresses by its key, and its slider lies in its valid range.
#[test]
fn the_field_table_covers_every_parameter() {
    use gearwear_core::scenario::fields::Access;
    use gearwear_core::scenario::{AutoValue, FIELDS, field};
    let s = Scenario::default();
    let toml: toml::Table = toml::from_str(&s.to_toml_string()).unwrap();
    let mut keys = Vec::new();
    for (group, v) in &toml {
        if let Some(t) = v.as_table() {
            for k in t.keys() {
                keys.push(format!("{group}.{k}"));
            }
        }
    }
    keys.sort();
    let mut table: Vec<String> = FIELDS.iter().map(|f| f.key.to_string()).collect();
    table.sort();
    let before = table.len();
    table.dedup();
    assert_eq!(table.len(), before, "a key appears twice in FIELDS");
    assert_eq!(keys, table);
    for f in FIELDS {
        assert!(std::ptr::eq(field(f.key).unwrap(), f));
        // the table's accessor and the file's key address the same value
        let mut a = s.clone();
        let mut b = s.clone();
        match f.access {
            Access::Real { set, .. } => {
                let v = if f.valid.contains(f.valid.hi) {
                    f.valid.hi
                } else {
                    f.valid.lo + 0.5 * (f.valid.hi - f.valid.lo)
                };
                set(&mut a, v);
                b.set(f.key, &format!("{v:e}")).unwrap();
            }
            Access::Count { set, .. } => {
                set(&mut a, 17);
                b.set(f.key, "17").unwrap();
            }
            Access::Choice { options, set, .. } => {
                set(&mut a, options.len() - 1);
                b.set(f.key, options[options.len() - 1].0).unwrap();
            }
            Access::Flag { get, set } => {
                let v = !get(&s);
                set(&mut a, v);
                b.set(f.key, &v.to_string()).unwrap();
            }
            Access::Auto { get, set, .. } => {
                // both ways: a number, then back to the word
                assert!(get(&s).is_auto(), "{}: auto by default", f.key);
                let v = f.valid.hi;
                set(&mut a, AutoValue::Set(v));
                b.set(f.key, &format!("{v:e}")).unwrap();
                assert_eq!(a, b, "{}", f.key);
                let mut back = b.clone();
                back.set(f.key, "auto").unwrap();
                assert_eq!(back, s, "{}", f.key);
            }
        }
        assert_eq!(a, b, "{}", f.key);
        assert_eq!(f.value_text(&a), f.value_text(&b));
        if matches!(
            f.access,
            Access::Real { .. } | Access::Count { .. } | Access::Auto { .. }
        ) {
            let (lo, hi) = (f.slider.0 / f.display_factor, f.slider.1 / f.display_factor);
            assert!(lo < hi && lo >= f.valid.lo && hi <= f.valid.hi, "{}", f.key);
            // the default lies in the valid range
            assert!(f.problem(&s).is_none(), "{}", f.key);
            // a value past the ceiling is a problem naming the key
            let mut c = s.clone();
            match f.access {
                Access::Real { set, .. } => set(&mut c, f.valid.hi * 2.0 + 1.0),
                Access::Count { set, .. } => set(&mut c, f.valid.hi as u32 + 1),
                Access::Auto { set, .. } => set(&mut c, AutoValue::Set(f.valid.hi * 2.0 + 1.0)),
                _ => unreachable!(),
            }
            let p = c.problems();
            assert!(p.iter().any(|q| q.field == f.key), "{}: {p:?}", f.key);
        }
    }
}

/// Scenario files of format 1, as `gearwear scenario` writes them (tests/data), load to the
/// scenario they were written from: the preset of that release. Its gear masses and inertias
/// were numbers (solid discs of the reference circle), and stay those numbers (set) where
/// today's presets leave them `auto`; every other value is the preset's.
#[test]
fn format_1_files_still_load() {
    use gearwear_core::geometry::disc_mass_inertia;
    use gearwear_core::scenario::AutoValue;
    for (file, preset) in [
        ("scenario-format-1.toml", "default"),
        ("scenario-format-1-bgu.toml", "bgu-17-38"),
    ] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/data")
            .join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("format_version = 1"));
        let s = Scenario::from_toml_str(&text).unwrap();
        let mut p = Scenario::preset(preset).unwrap();
        // the old presets' numbers: the annulus between the bore and the reference circle
        let g = &p.gear;
        let (rho, w) = (p.material.density, g.face_width);
        let rp = |z: u32| 0.5 * g.module * f64::from(z);
        let (mp, jp) = disc_mass_inertia(rho, rp(g.teeth_pinion), g.bore_radius_pinion, w);
        let (mg, jg) = disc_mass_inertia(rho, rp(g.teeth_gear), g.bore_radius_gear, w);
        let y = &s.system;
        for (v, old) in [
            (y.mass_pinion, mp),
            (y.mass_gear, mg),
            (y.inertia_pinion, jp),
            (y.inertia_gear, jg),
        ] {
            let AutoValue::Set(v) = v else {
                panic!("{file}: a number reads as set, got {v:?}");
            };
            assert!((v / old - 1.0).abs() < 1e-12, "{file}: {v} {old}");
        }
        assert!(p.system.mass_gear.is_auto(), "{preset}: auto today");
        p.system = s.system.clone();
        assert_eq!(s, p, "{file}");
    }
    let e = Scenario::from_toml_str("format_version = 0\n").unwrap_err();
    assert!(e.to_string().contains("format_version 0"), "{e}");
}

/// The gears' masses and inertias round-trip as `"auto"` or a number, in TOML (format 3) and
/// JSON, and a file that leaves them out reads as `auto`.
#[test]
fn auto_masses_round_trip_in_the_scenario_file() {
    use gearwear_core::scenario::AutoValue;
    let mut s = Scenario::default();
    let text = s.to_toml_string();
    assert!(text.contains("format_version = 3"), "{text}");
    assert!(text.contains("mass_gear = \"auto\""), "{text}");
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    s.system.mass_gear = AutoValue::Set(0.5);
    s.system.inertia_pinion = AutoValue::Set(2e-4);
    let text = s.to_toml_string();
    assert!(text.contains("mass_gear = 0.5"), "{text}");
    let back = Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.resolved_masses().mass_gear, 0.5);
    let json = serde_json::to_string(&s).unwrap();
    assert!(json.contains("\"mass_pinion\":\"auto\""), "{json}");
    assert_eq!(serde_json::from_str::<Scenario>(&json).unwrap(), s);
    let partial = Scenario::from_toml_str("format_version = 2\n[gear]\nteeth_gear = 35\n").unwrap();
    assert!(partial.system.mass_gear.is_auto());
    let e = Scenario::from_toml_str("[system]\nmass_gear = \"heavy\"\n").unwrap_err();
    assert!(e.to_string().contains("system.mass_gear"), "{e}");
}

/// A torque far beyond elastic contact is refused naming the pressure, the largest torque the
/// model represents for the pair and the unit slip that explains it; ordinary and heavy loads
/// (the FZG C-type gear at its load stage 12, 534 N·m on the pinion) pass. The pressure is
/// checked against Hertz's line contact by hand at the pitch point (Johnson 1985, eq. 4.45).
#[test]
fn a_torque_beyond_elastic_contact_is_refused_naming_the_unit_slip() {
    use gearwear_core::scenario::Scenario;
    let mut s = Scenario::default();
    s.operating.pinion_torque = 60_000.0;
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("operating.pinion_torque"), "{e}");
    assert!(
        e.contains("did you mean 60 N·m, the value given in N·mm"),
        "{e}"
    );
    // by hand: F = T/r_b1, ρ_i = r_bi tan α_w, p0 = √(F E*/(π R′ W)), E* = E/(2(1 − ν²))
    let pair = gearwear_core::geometry::GearPair::new(&s.gear);
    let (rb1, rb2) = (pair.pinion.base_radius, pair.gear.base_radius);
    let tw = pair.working_pressure_angle.tan();
    let r_eq = rb1 * tw * rb2 * tw / (rb1 * tw + rb2 * tw);
    let e_star = s.material.youngs_modulus / (2.0 * (1.0 - s.material.poisson_ratio.powi(2)));
    let p0 = (60_000.0 / rb1 * e_star / (std::f64::consts::PI * r_eq * pair.face_width)).sqrt();
    assert!(
        e.contains(&format!("about {:.1} GPa", p0 / 1e9)),
        "{e} (by hand {p0:e} Pa)"
    );
    // the largest torque it names is within the model: 1 % below it passes
    let t_max = 60_000.0 * (10e9 / p0).powi(2);
    s.operating.pinion_torque = 0.99 * t_max;
    assert!(s.validate().is_ok());
    // a torque without a likely slip names none
    s.operating.pinion_torque = 1e9;
    let e = s.validate().unwrap_err().to_string();
    assert!(!e.contains("did you mean"), "{e}");
    let mut fzg = Scenario::preset("fzg-c").unwrap();
    fzg.operating.pinion_torque = 534.5;
    assert!(fzg.validate().is_ok());
}
