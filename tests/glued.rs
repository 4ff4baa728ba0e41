//! The glued plectoneme (balance and variational methods) against the independent mpmath prototype
//! (`scripts/proto/`, values in `docs/glued_plectoneme_derivation.md` §3 and `scripts/proto/grid_out.txt`).
use plectoneme::params::Dna;
use plectoneme::plectoneme::glued::{solve, universal_helix, Cut, GluedMethod, GluedScene};

fn dna(l: f64) -> Dna {
    Dna { length_nm: l, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 }
}

#[test]
fn universal_helices_match_the_high_precision_prototype() {
    // mpmath at 40 digits (universal.py). Tolerance 1e-12: Newton to 1e-14 on O(1) residuals, well conditioned.
    let (b, s1) = universal_helix(GluedMethod::Balance).unwrap();
    assert!((b - 0.4816228973772463).abs() < 1e-12 && (s1 - 0.9196664284007733).abs() < 1e-12, "{b} {s1}");
    let c = Cut::new(b, -700.0, s1).unwrap();
    assert!((c.r - 0.5518366064658946).abs() < 1e-12);
    assert!((c.alpha - 1.435912712886097).abs() < 1e-12);
    assert!((c.end_loop.writhe() - 0.8451729149148829).abs() < 1e-12);
    let (b, s1) = universal_helix(GluedMethod::Variational).unwrap();
    assert!((b - 1.051331487339839).abs() < 1e-12 && (s1 - 1.151766266282079).abs() < 1e-12, "{b} {s1}");
    let c = Cut::new(b, -700.0, s1).unwrap();
    assert!((c.r - 0.6501815853590576).abs() < 1e-12 && (c.alpha - 1.180054515864155).abs() < 1e-12);
}

#[test]
fn grid_points_match_the_prototype() {
    // (F, L, ΔLk, method, r nm, α, m, 2L2 nm, M3 pN nm) from grid_out.txt (mpmath, residuals ≤ 1e-26).
    // Tolerance 1e-9 relative: the f64 solve converges to 1e-13 in residual; m and 2L2 are conditioned by
    // the link equation (condition number ≈ ΔLk/(2m sin α) ≲ 10).
    let cases = [
        (
            1.0,
            1000.0,
            4.5,
            GluedMethod::Balance,
            7.901097787544,
            1.435912712886,
            0.5592927474826,
            412.9476421124,
            6.895790464624,
        ),
        (
            1.0,
            1000.0,
            8.6,
            GluedMethod::Variational,
            9.309183597808,
            1.180054515864,
            1.294491893868,
            397.5932394312,
            15.05277611392,
        ),
        (
            3.0,
            1000.0,
            14.5,
            GluedMethod::Variational,
            5.37465965613,
            1.180054515864,
            2.284555269863,
            405.1172145184,
            26.07217302427,
        ),
        (
            2.0,
            1250.0,
            7.3,
            GluedMethod::Balance,
            5.586919824391,
            1.435912712886,
            0.9856437557044,
            514.589333701,
            9.752120398355,
        ),
    ];
    for (f, l, dlk, method, r, alpha, m, two_l2, m3) in cases {
        let p = solve(&GluedScene::new(dna(l), f, dlk).unwrap(), method).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        println!(
            "{method:?} F={f} L={l}: r {} α {} m {} 2L2 {} M3 {} (iters {})",
            p.radius_nm, p.pitch_angle_rad, p.turns, p.plectoneme_length_nm, p.torque_pn_nm, p.iterations
        );
        assert!(rel(p.radius_nm, r) < 1e-9, "r {} vs {r}", p.radius_nm);
        assert!(rel(p.pitch_angle_rad, alpha) < 1e-9);
        assert!(rel(p.turns, m) < 1e-9, "m {} vs {m}", p.turns);
        assert!(rel(p.plectoneme_length_nm, two_l2) < 1e-9);
        assert!(rel(p.torque_pn_nm, m3) < 1e-9);
        assert!(p.residuals.iter().all(|v| v.abs() < 1e-12), "{:?}", p.residuals);
    }
}
