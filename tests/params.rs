//! Tests of `plectoneme::params`: validation names the right field, serde round-trips and rejects unknown
//! fields, and the derived quantities match exact products or textbook values.

use plectoneme::params::{
    bjerrum_length_nm, debye_length_nm, thermal_energy_pn_nm, water_relative_permittivity, Conditions,
    Derived, Dna,
};
use plectoneme::ParameterError;

/// Values that are invalid for any strictly positive field.
const NOT_POSITIVE: [f64; 5] = [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// Values that are invalid for any bounded field.
const NOT_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

fn assert_rejects(result: Result<(), ParameterError>, field: &str, value: f64) {
    let err = result.expect_err(&format!("{field} = {value} should be rejected"));
    assert_eq!(err.field, field, "wrong field for {field} = {value}");
    assert!(
        err.value == value || (err.value.is_nan() && value.is_nan()),
        "error reports value {} for {field} = {value}",
        err.value
    );
    assert!(!err.range.is_empty());
    // The message names the field.
    assert!(err.to_string().contains(field), "{err}");
}

fn rel_err(x: f64, reference: f64) -> f64 {
    ((x - reference) / reference).abs()
}

#[test]
fn defaults_are_valid_and_are_fig_5a() {
    let dna = Dna::default();
    let cond = Conditions::default();
    dna.validate().unwrap();
    cond.validate().unwrap();
    assert_eq!(dna, Dna::new(1430.0, 175.0, 411.0).unwrap());
    assert_eq!(cond, Conditions::new(3.0, 0.14, 298.15).unwrap());
}

#[test]
fn dna_invalid_values_name_the_field() {
    for &v in &NOT_POSITIVE {
        let d = Dna::default();
        assert_rejects(Dna { length_nm: v, ..d }.validate(), "length_nm", v);
        assert_rejects(Dna { bend_modulus_pn_nm2: v, ..d }.validate(), "bend_modulus_pn_nm2", v);
        assert_rejects(Dna { twist_modulus_pn_nm2: v, ..d }.validate(), "twist_modulus_pn_nm2", v);
        // The constructor reports the same field.
        assert_eq!(Dna::new(v, 175.0, 411.0).unwrap_err().field, "length_nm");
        assert_eq!(Dna::new(1430.0, v, 411.0).unwrap_err().field, "bend_modulus_pn_nm2");
        assert_eq!(Dna::new(1430.0, 175.0, v).unwrap_err().field, "twist_modulus_pn_nm2");
    }
}

#[test]
fn force_invalid_values_name_the_field() {
    for &v in &NOT_POSITIVE {
        let c = Conditions::default();
        assert_rejects(Conditions { force_pn: v, ..c }.validate(), "force_pn", v);
        assert_eq!(Conditions::new(v, 0.14, 298.15).unwrap_err().field, "force_pn");
    }
}

#[test]
fn salt_invalid_values_name_the_field() {
    let c = Conditions::default();
    for &v in NOT_FINITE.iter().chain(&[0.0, -0.1, 9e-5, 5.1]) {
        assert_rejects(Conditions { salt_molar: v, ..c }.validate(), "salt_molar", v);
        assert_eq!(Conditions::new(3.0, v, 298.15).unwrap_err().field, "salt_molar");
    }
    // The bounds themselves are accepted.
    for v in [1e-4, 5.0] {
        Conditions::new(3.0, v, 298.15).unwrap();
    }
}

#[test]
fn temperature_invalid_values_name_the_field() {
    let c = Conditions::default();
    for &v in NOT_FINITE.iter().chain(&[0.0, -300.0, 249.9, 400.1]) {
        assert_rejects(Conditions { temperature_k: v, ..c }.validate(), "temperature_k", v);
        assert_eq!(Conditions::new(3.0, 0.14, v).unwrap_err().field, "temperature_k");
    }
    for v in [250.0, 400.0] {
        Conditions::new(3.0, 0.14, v).unwrap();
    }
}

#[test]
fn derived_validates_its_inputs() {
    let bad_dna = Dna { length_nm: -1.0, ..Dna::default() };
    let bad_cond = Conditions { temperature_k: f64::NAN, ..Conditions::default() };
    assert_eq!(Derived::new(&bad_dna, &Conditions::default()).unwrap_err().field, "length_nm");
    assert_eq!(Derived::new(&Dna::default(), &bad_cond).unwrap_err().field, "temperature_k");
}

#[test]
fn json_round_trip() {
    let dna = Dna::new(3400.0, 205.0, 430.0).unwrap();
    let cond = Conditions::new(0.5, 0.01, 310.0).unwrap();
    let dna_json = serde_json::to_string(&dna).unwrap();
    let cond_json = serde_json::to_string(&cond).unwrap();
    assert_eq!(serde_json::from_str::<Dna>(&dna_json).unwrap(), dna);
    assert_eq!(serde_json::from_str::<Conditions>(&cond_json).unwrap(), cond);
    // The keys are the field names that errors report.
    for key in ["length_nm", "bend_modulus_pn_nm2", "twist_modulus_pn_nm2"] {
        assert!(dna_json.contains(key), "{dna_json}");
    }
    for key in ["force_pn", "salt_molar", "temperature_k"] {
        assert!(cond_json.contains(key), "{cond_json}");
    }
}

#[test]
fn toml_round_trip() {
    let dna = Dna::default();
    let cond = Conditions::default();
    let dna_toml = toml::to_string(&dna).unwrap();
    let cond_toml = toml::to_string(&cond).unwrap();
    assert_eq!(toml::from_str::<Dna>(&dna_toml).unwrap(), dna);
    assert_eq!(toml::from_str::<Conditions>(&cond_toml).unwrap(), cond);
}

#[test]
fn unknown_fields_are_rejected() {
    let dna = r#"{"length_nm": 1430, "bend_modulus_pn_nm2": 175, "twist_modulus_pn_nm2": 411,
                  "persistence_nm": 50}"#;
    let err = serde_json::from_str::<Dna>(dna).unwrap_err().to_string();
    assert!(err.contains("unknown field"), "{err}");
    assert!(err.contains("persistence_nm"), "{err}");

    // A misspelt key is an unknown field, not a silently defaulted one.
    let cond = "force_pn = 3.0\nsalt_molar = 0.14\ntemperature_K = 298.15\n";
    let err = toml::from_str::<Conditions>(cond).unwrap_err().to_string();
    assert!(err.contains("unknown field"), "{err}");
    assert!(err.contains("temperature_K"), "{err}");

    // A missing field is an error too.
    let err =
        serde_json::from_str::<Conditions>(r#"{"force_pn": 3, "salt_molar": 0.14}"#).unwrap_err().to_string();
    assert!(err.contains("temperature_k"), "{err}");
}

#[test]
fn deserialized_non_finite_values_fail_validation() {
    // TOML can spell NaN and infinities; deserializing accepts them, validation does not.
    let cond: Conditions =
        toml::from_str("force_pn = nan\nsalt_molar = 0.14\ntemperature_k = 298.15\n").unwrap();
    assert_eq!(cond.validate().unwrap_err().field, "force_pn");
    let cond: Conditions =
        toml::from_str("force_pn = 3.0\nsalt_molar = 0.14\ntemperature_k = inf\n").unwrap();
    assert_eq!(cond.validate().unwrap_err().field, "temperature_k");
    let dna: Dna =
        toml::from_str("length_nm = 1430.0\nbend_modulus_pn_nm2 = -inf\ntwist_modulus_pn_nm2 = 411.0\n")
            .unwrap();
    assert_eq!(dna.validate().unwrap_err().field, "bend_modulus_pn_nm2");
}

#[test]
fn thermal_energy_is_the_exact_product() {
    // k_B = 1.380649e-23 J/K exactly and 1 pN nm = 1e-21 J, so kT(298.15 K) = 1.380649e-2 × 298.15
    // = 4.1164049935 pN nm exactly in decimal.
    let kt = thermal_energy_pn_nm(298.15);
    assert_eq!(kt, 1.380649e-2 * 298.15);
    assert!((kt - 4.1164049935).abs() < 1e-13, "kT = {kt}");
    // The same through SI units.
    assert!(rel_err(kt, 1.380649e-23 * 298.15 / 1e-21) < 1e-15);
    let d = Derived::new(&Dna::default(), &Conditions::default()).unwrap();
    assert_eq!(d.thermal_energy_pn_nm, kt);
}

#[test]
fn lambda_is_sqrt_of_kb_over_f() {
    let dna = Dna::new(1000.0, 205.0, 430.0).unwrap();
    let cond = Conditions::new(1.0, 0.1, 298.15).unwrap();
    let d = Derived::new(&dna, &cond).unwrap();
    assert_eq!(d.lambda_nm, 205f64.sqrt());
    // And at the Fig. 5a defaults, √(175/3).
    let d = Derived::new(&Dna::default(), &Conditions::default()).unwrap();
    assert!(rel_err(d.lambda_nm, (175.0f64 / 3.0).sqrt()) < 1e-15);
}

#[test]
fn persistence_lengths_are_moduli_over_kt() {
    let d = Derived::new(&Dna::default(), &Conditions::default()).unwrap();
    let kt = 1.380649e-2 * 298.15;
    assert!(rel_err(d.bend_persistence_nm, 175.0 / kt) < 1e-15);
    assert!(rel_err(d.twist_persistence_nm, 411.0 / kt) < 1e-15);
    // About 42.5 nm and 99.8 nm.
    assert!((d.bend_persistence_nm - 42.51).abs() < 0.01);
    assert!((d.twist_persistence_nm - 99.84).abs() < 0.01);
}

#[test]
fn water_permittivity_matches_malmberg_maryott() {
    // At 0 °C the fit is its constant term; at 25 °C Malmberg & Maryott tabulate 78.30.
    assert!((water_relative_permittivity(273.15) - 87.740).abs() < 1e-12);
    assert!((water_relative_permittivity(298.15) - 78.30).abs() < 0.01);
    // Monotonically decreasing and positive over the whole accepted range.
    let mut previous = f64::INFINITY;
    for i in 0..=150 {
        let eps = water_relative_permittivity(250.0 + i as f64);
        assert!(eps > 0.0 && eps < previous, "ε_r({}) = {eps}", 250 + i);
        previous = eps;
    }
}

#[test]
fn bjerrum_length_at_25_celsius() {
    // Textbook l_B ≈ 0.7135 nm at 25 °C uses ε_r ≈ 78.5; the Malmberg–Maryott ε_r(25 °C) = 78.30 gives
    // ≈ 0.7157 nm, 0.3% longer, hence the 0.5% tolerance.
    let lb = bjerrum_length_nm(298.15);
    assert!(rel_err(lb, 0.7135) < 5e-3, "l_B = {lb} nm");
    let d = Derived::new(&Dna::default(), &Conditions::default()).unwrap();
    assert_eq!(d.bjerrum_nm, lb);
    // l_B = e²/(4π ε0 ε_r kT) scales as 1/(ε_r T).
    let ratio = bjerrum_length_nm(350.0) / lb;
    let expected =
        (water_relative_permittivity(298.15) * 298.15) / (water_relative_permittivity(350.0) * 350.0);
    assert!(rel_err(ratio, expected) < 1e-14);
}

#[test]
fn debye_length_at_0_1_molar_25_celsius() {
    // The textbook λ_D ≈ 0.304/√c nm (c in mol/L, 25 °C) has a rounded prefactor (three significant
    // digits, and a rounded ε_r), so agreement is only expected to ~0.3%.
    let ld = debye_length_nm(0.1, 298.15);
    let textbook = 0.304 / 0.1f64.sqrt();
    assert!((textbook - 0.9613).abs() < 1e-4);
    assert!(rel_err(ld, textbook) < 3e-3, "λ_D = {ld} nm");
    let cond = Conditions::new(3.0, 0.1, 298.15).unwrap();
    assert_eq!(Derived::new(&Dna::default(), &cond).unwrap().debye_nm, ld);
}

#[test]
fn debye_length_scales_and_matches_bjerrum_form() {
    // λ_D ∝ 1/√c.
    let ratio = debye_length_nm(0.01, 298.15) / debye_length_nm(1.0, 298.15);
    assert!(rel_err(ratio, 10.0) < 1e-14);
    // λ_D = 1/√(8π l_B N_A·1000 c), with l_B and λ_D in the same units (nm, c converted to 1/nm³).
    for (c, t) in [(1e-4, 250.0), (0.14, 298.15), (5.0, 400.0)] {
        let n_per_nm3 = 6.02214076e23 * 1000.0 * c * 1e-27;
        let from_lb = 1.0 / (8.0 * std::f64::consts::PI * bjerrum_length_nm(t) * n_per_nm3).sqrt();
        assert!(rel_err(debye_length_nm(c, t), from_lb) < 1e-13);
    }
}
