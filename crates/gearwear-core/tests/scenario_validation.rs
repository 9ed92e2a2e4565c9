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
        assert!(validate(&s).is_ok(), "{}: {:?}", p.name, validate(&s).err());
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
        Err(ScenarioError::UnknownKey(_))
    ));
    assert!(matches!(
        s.set("gear", "3"),
        Err(ScenarioError::UnknownKey(_))
    ));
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
