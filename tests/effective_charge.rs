//! The effective charge ν(c) of DNA: the interpolated table against the Poisson–Boltzmann values written by
//! `scripts/gen_effective_charge.py` (`tests/data/effective_charge.csv`: the nodes;
//! `tests/data/effective_charge_check.csv`: off-node values solved directly, not interpolated).
use plectoneme::model::effective_charge::{
    effective_charge_per_nm, RADIUS_NM, SALT_MAX_MOLAR, SALT_MIN_MOLAR, TEMPERATURE_K,
};
use plectoneme::params::debye_length_nm;
use plectoneme::special::BesselK;

/// Rows (salt_molar, debye_nm, nu_per_nm) of a generated CSV, '#' comment lines and the header skipped.
fn read_table(name: &str) -> Vec<(f64, f64, f64)> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("salt_molar,debye_nm,nu_per_nm"), "{path}: header");
    lines
        .map(|l| {
            let v: Vec<f64> =
                l.split(',').map(|s| s.parse().unwrap_or_else(|e| panic!("{l}: {e}"))).collect();
            assert_eq!(v.len(), 3, "{l}");
            (v[0], v[1], v[2])
        })
        .collect()
}

#[test]
fn reproduces_the_table_at_its_nodes() {
    // At a node the Lagrange weights are exactly (1, 0, 0, 0), so only exp(ln ν) rounds: ≤ 1e-12 relative.
    let rows = read_table("effective_charge.csv");
    assert_eq!(rows.len(), 61);
    assert_eq!(rows[0].0, SALT_MIN_MOLAR);
    assert_eq!(rows[60].0, SALT_MAX_MOLAR);
    for &(c, _, nu) in &rows {
        let got = effective_charge_per_nm(c).unwrap();
        assert!((got / nu - 1.0).abs() <= 1e-12, "c = {c}: {got} vs {nu}");
    }
}

#[test]
fn table_uses_the_crate_debye_length() {
    // The script re-implements src/params.rs in the same operation order; the 13-digit column agrees.
    for name in ["effective_charge.csv", "effective_charge_check.csv"] {
        for (c, debye, _) in read_table(name) {
            let want = debye_length_nm(c, TEMPERATURE_K);
            assert!((debye / want - 1.0).abs() < 1e-12, "{name}, c = {c}: {debye} vs {want}");
        }
    }
}

#[test]
fn matches_direct_solutions_between_nodes() {
    // Off-node PB solutions (relative error ~5e-13) against the 4-point Lagrange interpolation in
    // (ln c, ln ν) on the 20-per-decade grid. The difference is the interpolation's truncation error,
    // O(h⁴) with h = ln(10)/20: the script measures at most 1.45e-6 at these points (in the last interval,
    // 0.89–1 M, where the stencil is one-sided and ln ν curves most; ≤ 8.6e-7 elsewhere, 8e-8 at 0.14 M);
    // 3e-6 allows for that with a margin, and is far below the model error of PB theory.
    let rows = read_table("effective_charge_check.csv");
    assert_eq!(rows.len(), 64);
    let mut worst: f64 = 0.0;
    for &(c, _, nu) in &rows {
        let err = (effective_charge_per_nm(c).unwrap() / nu - 1.0).abs();
        assert!(err <= 3e-6, "c = {c}: relative error {err:e}");
        worst = worst.max(err);
    }
    // The tolerance is not vacuous: the interpolation is not (accidentally) exact.
    assert!(worst > 1e-8, "worst {worst:e}");
}

#[test]
fn increases_with_salt() {
    let n = 3000;
    let mut prev = effective_charge_per_nm(SALT_MIN_MOLAR).unwrap();
    for k in 1..=n {
        let c = (SALT_MIN_MOLAR.ln() + (SALT_MAX_MOLAR / SALT_MIN_MOLAR).ln() * k as f64 / n as f64).exp();
        let c = c.clamp(SALT_MIN_MOLAR, SALT_MAX_MOLAR);
        let nu = effective_charge_per_nm(c).unwrap();
        assert!(nu > prev, "ν({c}) = {nu} ≤ {prev}");
        prev = nu;
    }
}

#[test]
fn documented_values_and_conventions() {
    // docs/effective_charge.md: ν (line charge) and ν′ = ν·κa·K1(κa) (DH cylinder of radius a = 1 nm),
    // to the 6 significant digits quoted there.
    let table = [
        (0.01, 2.37676, 2.15006),
        (0.05, 3.99879, 2.87360),
        (0.1, 5.62140, 3.28780),
        (0.14, 6.88460, 3.50815),
        (0.2, 8.82432, 3.75173),
        (0.5, 20.5623, 4.39071),
    ];
    for (c, nu_line, nu_cyl) in table {
        let nu = effective_charge_per_nm(c).unwrap();
        assert!((nu / nu_line - 1.0).abs() < 5e-6, "ν({c}) = {nu}");
        let ka = RADIUS_NM / debye_length_nm(c, TEMPERATURE_K);
        let cyl = nu * ka * ka.bessel_k1().unwrap();
        assert!((cyl / nu_cyl - 1.0).abs() < 5e-6, "ν′({c}) = {cyl}");
        // Both are renormalized (counterion condensation): ν′ below the bare 2/0.34 = 5.88 e/nm.
        assert!(cyl < 2.0 / 0.34);
    }
}

#[test]
fn rejects_salt_outside_the_table_and_nan() {
    let range = "[0.001, 1] mol/L (the tabulated Poisson–Boltzmann range)";
    for c in [0.0, -0.1, 9.99e-4, 1.0 + 1e-12, 5.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let e = effective_charge_per_nm(c).unwrap_err();
        assert_eq!(e.field, "salt_molar");
        assert_eq!(e.range, range);
        assert!(e.value == c || (c.is_nan() && e.value.is_nan()), "value {} for {c}", e.value);
    }
    assert!(effective_charge_per_nm(SALT_MIN_MOLAR).is_ok());
    assert!(effective_charge_per_nm(SALT_MAX_MOLAR).is_ok());
}
