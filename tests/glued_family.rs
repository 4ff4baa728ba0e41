//! The zero-temperature glued family over both tangency roots and through the fold (`docs/model.md` §3), checked
//! against an independent route: the mpmath reference `scripts/gen_glued_family_reference.py` (45+ digits), which
//! parametrizes the family by the cut s1 itself, solves the four constraints at each s1 by its own Newton, scans G
//! along s1 and refines the minimum by a secant on dG/ds1 (data: `tests/data/glued_family_reference.csv` and
//! `tests/data/glued_family_scan.csv`).
use plectoneme::constructions::glued;
use plectoneme::constructions::straight;
use plectoneme::prelude::*;

/// One row of a CSV file with a header, as (column name → text).
fn rows(path: &str) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().expect("a header").split(',').map(String::from).collect();
    lines.map(|l| header.iter().cloned().zip(l.split(',').map(String::from)).collect()).collect()
}

fn num(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key].parse().unwrap_or_else(|e| panic!("{key} = {:?}: {e}", row[key]))
}

fn unknown(e: &Equilibrium, name: &str) -> f64 {
    e.unknowns.iter().find(|u| u.0 == name).unwrap_or_else(|| panic!("no unknown {name}")).1
}

fn model(row: &std::collections::HashMap<String, String>) -> Model {
    let dna =
        Dna { length_nm: num(row, "length_nm"), bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 };
    Model::elastic(dna, num(row, "force_pn")).expect("model")
}

/// The library's minimum of G over the family equals the reference's, in every case: the interior minima with
/// m > 0 on the second root (ΔLk = 8.6 and 12 at 1 pN, 1000 nm, past the fold), the plain loop m → 0 (4.5), and
/// the short rod's interior minimum on the first root. Tolerances: G and the extension to 1e-9 relative, the
/// unknowns to 1e-7 (the minimizer stops at a scaled KKT residual of 1e-11, which bounds G's error quadratically
/// but the unknowns only linearly, through the reduced Hessian ≈ 0.2–1); the link torque (a multiplier, from the
/// reference's central difference with step 1e-10 at 40 digits) to 1e-7.
#[test]
fn the_minimum_over_the_whole_family_equals_the_independent_reference() {
    let (b_fold, s1_fold) = glued::fold().expect("fold");
    // the fold of the homoclinic cut family, as the reference script finds it (its stdout, 40 digits)
    assert!(
        (b_fold - 1.1886017).abs() < 1e-6 && (s1_fold - 1.4284112).abs() < 1e-6,
        "fold ({b_fold}, {s1_fold})"
    );
    for row in rows("tests/data/glued_family_reference.csv") {
        let m = model(&row);
        let turns = num(&row, "delta_lk");
        let e = glued::minimize(&m, turns, None, SqpOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let case = &row["case"];
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
        let g = num(&row, "free_energy_pn_nm");
        assert!(rel(e.free_energy_pn_nm, g) < 1e-9, "{case}: G {} vs {g}", e.free_energy_pn_nm);
        assert!(rel(e.extension_nm, num(&row, "extension_nm")) < 1e-9, "{case}: extension");
        let mm = num(&row, "m");
        assert!(
            (e.plectoneme_turns - mm).abs() < 1e-7 * mm.max(1.0),
            "{case}: m {} vs {mm}",
            e.plectoneme_turns
        );
        assert!(rel(e.torque_pn_nm, num(&row, "torque_pn_nm")) < 1e-7, "{case}: M3");
        let lt = num(&row, "link_torque_pn_nm");
        assert!(rel(e.link_torque_pn_nm, lt) < 1e-7, "{case}: dG/dΔLk/2π {} vs {lt}", e.link_torque_pn_nm);
        assert!(
            e.kkt_residual < 1e-9 && e.reduced_hessian_min_eigenvalue.unwrap() > 0.0,
            "{case}: a minimum"
        );
        if row["min_kind"] == "interior" {
            // the cut (s1 is fixed by the tangency only where the helix has length: m > 0)
            assert!(rel(unknown(&e, "s1_nm"), num(&row, "s1_nm")) < 1e-7, "{case}: s1");
            assert!(rel(e.radius_nm.unwrap(), num(&row, "radius_nm")) < 1e-7, "{case}: r");
            let second = unknown(&e, "s1_nm") / m.lambda_nm() > s1_fold;
            assert_eq!(second, row["root"] == "second", "{case}: root");
            // not a Kirchhoff equilibrium: the torque G defines is not M3, and eq 25 does not hold
            assert!((e.link_torque_pn_nm - e.torque_pn_nm).abs() > 1e-3 * e.torque_pn_nm, "{case}: torques");
            let eq25 = e.paper_closures.iter().find(|r| r.0 == "pitch_angle_eq25").unwrap().1;
            assert!(eq25.abs() > 1e-2, "{case}: eq 25 residual {eq25}");
        } else {
            assert!(e.plectoneme_turns < 1e-12, "{case}: the plain loop");
            // at the plain loop the torque G defines is M3 (dG/dΔLk = 2πM3: a Kirchhoff equilibrium)
            assert!(rel(e.link_torque_pn_nm, e.torque_pn_nm) < 1e-8, "{case}");
        }
        // the straight state beside it (the reference's closed form b_s²L̃/(2kt) − L̃ where b_s < 2)
        if let Ok(gs) = row["g_straight_pn_nm"].parse::<f64>() {
            let s = straight::state(&m, turns).expect("straight state");
            assert!(
                rel(s.free_energy_pn_nm, gs) < 1e-12,
                "{case}: straight G {} vs {gs}",
                s.free_energy_pn_nm
            );
        }
        println!(
            "{case}: G = {:.10} pN·nm, m = {:.6e}, s1/λ = {:.5}, M3 = {:.6}, dG/dΔLk/2π = {:.6}, {} iterations",
            e.free_energy_pn_nm,
            e.plectoneme_turns,
            unknown(&e, "s1_nm") / m.lambda_nm(),
            e.torque_pn_nm,
            e.link_torque_pn_nm,
            e.iterations
        );
    }
}

/// The reference's own scan of G along s1 (about 40 points per case over both roots, each an exact configuration
/// at its cut) never goes below the library's minimum: the minimum the library finds is the lowest G on the
/// family, not a local one.
#[test]
fn no_configuration_of_the_independent_scan_is_below_the_minimum() {
    let refs = rows("tests/data/glued_family_reference.csv");
    let scan = rows("tests/data/glued_family_scan.csv");
    for row in &refs {
        let case = &row["case"];
        let e = glued::minimize(&model(row), num(row, "delta_lk"), None, SqpOptions::default()).unwrap();
        let g: Vec<f64> =
            scan.iter().filter(|r| &r["case"] == case).map(|r| num(r, "free_energy_pn_nm")).collect();
        assert!(g.len() >= 20, "{case}: {} scan points", g.len());
        let lowest = g.iter().cloned().fold(f64::INFINITY, f64::min);
        // (1e-9 relative: the minimum's own accuracy)
        assert!(lowest >= e.free_energy_pn_nm - 1e-9 * e.free_energy_pn_nm.abs(), "{case}: {lowest} < G_min");
        // both roots are in the reference's scan
        for root in ["first", "second"] {
            assert!(
                scan.iter().any(|r| &r["case"] == case && r["root"] == root),
                "{case}: no {root}-root point"
            );
        }
    }
}

/// The library's own sampling of the family (`glued::family_scan`, a route that uses no minimizer) agrees: each
/// sample is a glued configuration holding the link (its state's link, from `Model::link`, is ΔLk to 1e-9 turns,
/// the accuracy of a long loop's sample, exact to e^ℓ < 1.5e-8 relative; its tails and helices make up L to 1e-9),
/// none is below the minimum, and the samples cover both roots.
#[test]
fn the_library_scan_covers_both_roots_and_stays_above_the_minimum() {
    let row =
        rows("tests/data/glued_family_reference.csv").into_iter().find(|r| r["case"] == "F1_L1000_dLk8.6");
    let row = row.expect("the 8.6-turn case");
    let m = model(&row);
    let e = glued::minimize(&m, 8.6, None, SqpOptions::default()).unwrap();
    let (_, s1_fold) = glued::fold().unwrap();
    let samples = glued::family_scan(&m, 8.6);
    assert!(samples.iter().any(|(y, _)| y[2] < s1_fold) && samples.iter().any(|(y, _)| y[2] > s1_fold));
    for (y, g) in &samples {
        let (_, s) = glued::configuration(&m, *y).unwrap();
        let link = m.link(&s).unwrap();
        assert!((link - 8.6).abs() <= 1e-9 * 8.6, "{y:?}: link {link}");
        let length = s.tails_length_nm + s.plectoneme_length_nm;
        assert!((length / 1000.0 - 1.0).abs() <= 1e-9, "{y:?}: length {length}");
        assert!(*g >= e.free_energy_pn_nm - 1e-9 * e.free_energy_pn_nm.abs(), "{y:?}: {g} below the minimum");
    }
}

/// At the minimum with m > 0 (ΔLk = 8.6, second root) the built centreline is a glued plectoneme whose strands
/// touch only where they are glued: points more than 20 nm apart along the rod are at least 2 nm apart in space
/// (two DNA radii; at zero temperature nothing else keeps the strands apart, so this is the check that the
/// construction does not pass the rod through itself; 20 nm of arc, over a curvature radius of at least r ≈ 10 nm,
/// keeps its own chord above 16 nm, so only a true self-approach can fail it), and the curve is continuous (successive samples 0.5 nm
/// apart along the rod are at most 0.5 nm apart in space, the rod being inextensible).
#[test]
fn the_minimum_built_centreline_does_not_pass_through_itself() {
    let dna = Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 };
    let m = Model::elastic(dna, 1.0).unwrap();
    let e = glued::minimize(&m, 8.6, None, SqpOptions::default()).unwrap();
    assert!(e.plectoneme_turns > 1.0);
    let shape = glued::shape(&m, &e).unwrap();
    let half = 0.5 * (shape.loop_length_nm + shape.plectoneme_length_nm);
    let step = 0.5;
    let n = (2.0 * half / step) as usize;
    let pts: Vec<_> =
        (0..=n).map(|i| shape.centreline((-half + i as f64 * step).min(half)).unwrap().0).collect();
    for w in pts.windows(2) {
        assert!((w[1] - w[0]).norm() <= step * (1.0 + 1e-6), "a gap in the built curve");
    }
    let mut closest = f64::INFINITY;
    let skip = (20.0 / step) as usize;
    for i in 0..pts.len() {
        for j in (i + skip)..pts.len() {
            closest = closest.min((pts[i] - pts[j]).norm());
        }
    }
    println!(
        "closest approach of parts > 20 nm apart along the rod: {closest:.3} nm (r = {:.3} nm)",
        e.radius_nm.unwrap()
    );
    assert!(closest >= 2.0, "the strands come within {closest} nm");
}
