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

/// A plectoneme whose centreline the geometric tests build (F = 1 pN, L = 1000 nm, balance).
fn built(method: GluedMethod, dlk: f64) -> (GluedScene, plectoneme::plectoneme::GluedPlectoneme) {
    let scene = GluedScene::new(dna(1000.0), 1.0, dlk).unwrap();
    let p = solve(&scene, method).unwrap();
    (scene, p)
}

#[test]
fn built_centreline_is_continuous_at_the_cuts() {
    // Position and tangent on both sides of u = ±s1 and u = ±(s1 + L2), at u0 ∓ ε with ε = 1e-12 nm (each
    // side's own formula): the position jump P(u0+ε) − P(u0−ε) − 2ε·t is O(κε²) + round-off of |P| (≈ 1e-14 nm)
    // if continuous, the tangent jump O(κε) ≈ 1e-13. Bound 1e-10 relative (the issue's), positions relative to
    // the plectoneme radius. (The curvature is discontinuous at the cut, which is why ε must be small.)
    for (method, dlk) in [(GluedMethod::Balance, 4.5), (GluedMethod::Variational, 8.6)] {
        let (scene, p) = built(method, dlk);
        let lam = scene.lambda_nm();
        let l2 = 0.5 * p.plectoneme_length_nm;
        for u0 in [p.s1_nm, p.s1_nm + l2, -p.s1_nm, -(p.s1_nm + l2)] {
            let e = 1e-12;
            let (a, ta) = p.centreline(lam, u0 - e).unwrap();
            let (b, tb) = p.centreline(lam, u0 + e).unwrap();
            let dp = (b - a - ta * (2.0 * e)).norm() / p.radius_nm;
            let dt = (ta - tb).norm();
            assert!(dp < 1e-10 && dt < 1e-10, "{method:?} at u = {u0}: |ΔP|/r = {dp:e}, |Δt| = {dt:e}");
            assert!((ta.norm() - 1.0).abs() < 1e-13);
        }
    }
}

/// Gauss double-integral writhe of the built curve, closed at infinity by half-lines along the end tangent d
/// from where the tails are straight to round-off (βs = 22 on the loop: 1 − z < 1e-18); the curve–half-line
/// terms are integrated in closed form, ∫₀^∞ dτ/|w ∓ τd|³ = 1/(|w|(|w| ∓ w·d)). Midpoint rule with the
/// (integrable) diagonal left out; two steps and Richardson extrapolation (the rule is second order).
fn gauss_writhe(p: &plectoneme::plectoneme::GluedPlectoneme, lam: f64) -> f64 {
    let beta = Cut::new(p.b, p.ln_z3_minus_1, p.s1_nm / lam).unwrap().end_loop.beta();
    let s_end = (22.0 / beta).min(0.5 * p.loop_length_nm / lam * (1.0 - 1e-12));
    let u_end = (s_end + 0.5 * p.plectoneme_length_nm / lam) * lam; // nm
    let (e_top, d) = p.centreline(lam, u_end).unwrap();
    let (e_bot, _) = p.centreline(lam, -u_end).unwrap();
    let rule = |h: f64| {
        let n = (2.0 * u_end / h).round() as usize;
        let h = 2.0 * u_end / n as f64;
        let pts: Vec<_> = (0..n).map(|i| p.centreline(lam, -u_end + (i as f64 + 0.5) * h).unwrap()).collect();
        let (mut pairs, mut lines) = (0.0, 0.0);
        for (i, (pi, ti)) in pts.iter().enumerate() {
            for (pj, tj) in pts.iter().skip(i + 1) {
                let r = pi - pj;
                let r2 = r.norm_squared();
                pairs += 2.0 * ti.cross(tj).dot(&r) / (r2 * r2.sqrt());
            }
            let w = pi - e_top;
            let wn = w.norm();
            lines += 2.0 * ti.cross(&d).dot(&w) / (wn * (wn - w.dot(&d)));
            let w = pi - e_bot;
            let wn = w.norm();
            lines += 2.0 * ti.cross(&d).dot(&w) / (wn * (wn + w.dot(&d)));
        }
        (pairs * h * h + lines * h) / (4.0 * std::f64::consts::PI)
    };
    let (w1, w2) = (rule(0.04 * lam), rule(0.02 * lam));
    w2 + (w2 - w1) / 3.0
}

#[test]
fn gauss_writhe_plus_twist_equals_the_prescribed_link() {
    // |Wr + Tw − ΔLk| ≤ 1e-4 (the bound): the quadrature's extrapolated error is ~3e-7 (the mpmath
    // prototype's, docs/glued_plectoneme_derivation.md §2); Tw = M3·L/(2π Kt).
    for (method, dlk) in [(GluedMethod::Balance, 4.5), (GluedMethod::Variational, 8.6)] {
        let (scene, p) = built(method, dlk);
        let lam = scene.lambda_nm();
        let wr = gauss_writhe(&p, lam);
        let tw = p.torque_pn_nm * scene.dna.length_nm
            / (2.0 * std::f64::consts::PI * scene.dna.twist_modulus_pn_nm2);
        println!("{method:?}: Gauss Wr = {wr:.7}, Tw = {tw:.7}, Wr + Tw = {:.7}, ΔLk = {dlk}, loop writhe {:.7}, 2m sin α = {:.7}",
            wr + tw, p.loop_writhe, 2.0 * p.turns * p.pitch_angle_rad.sin());
        assert!((wr + tw - dlk).abs() < 1e-4, "{method:?}: Wr + Tw = {} vs ΔLk = {dlk}", wr + tw);
    }
}

#[test]
fn radius_scales_as_inverse_square_root_of_force() {
    // Exact scaling: with L/λ and ΔLk fixed, every dimensionless quantity is the same, so r·√F is constant
    // (L scaled with λ = √(Kb/F)); tolerance 1e-9 relative (solver residual 1e-13, well conditioned). At fixed
    // L the helix is the universal one up to O(z3 − 1), so r ∝ F^(−1/2) holds at fixed length to that order
    // (the paper's claim, Fig. 2a): tolerance 1e-9 + 10(z3 − 1).
    for method in [GluedMethod::Balance, GluedMethod::Variational] {
        let dlk = if method == GluedMethod::Balance { 4.5 } else { 8.6 };
        let base = solve(&GluedScene::new(dna(1000.0), 1.0, dlk).unwrap(), method).unwrap();
        for f in [0.5, 2.0, 4.0] {
            let scaled =
                solve(&GluedScene::new(dna(1000.0 / f64::sqrt(f)), f, dlk).unwrap(), method).unwrap();
            let k = scaled.radius_nm * f.sqrt() / base.radius_nm;
            assert!((k - 1.0).abs() < 1e-9, "{method:?} F = {f}: r√F ratio {k}");
            assert!((scaled.turns / base.turns - 1.0).abs() < 1e-9);
            let fixed_l = solve(
                &GluedScene::new(dna(1000.0), f, dlk * (1.0 + 0.5 * (f.sqrt() - 1.0))).unwrap(),
                method,
            );
            if let Ok(p) = fixed_l {
                // the finite-length correction of the cut geometry is O(z3 − 1) (1e-11 … 1e-8 here)
                let eps = p.ln_z3_minus_1.exp().max(base.ln_z3_minus_1.exp());
                let dev = (p.radius_nm * f.sqrt() / base.radius_nm - 1.0).abs();
                assert!(
                    dev < 1e-9 + 10.0 * eps,
                    "{method:?} F = {f} at fixed L: deviation {dev:e}, z3 − 1 = {eps:e}"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    assert_eq!(GluedScene::new(dna(1000.0), f64::NAN, 4.5).unwrap_err().field, "force_pn");
    assert_eq!(GluedScene::new(dna(1000.0), 1.0, -1.0).unwrap_err().field, "delta_lk");
    assert_eq!(GluedScene::new(dna(-5.0), 1.0, 4.5).unwrap_err().field, "length_nm");
    // ΔLk below what twist and the loop store: no plectoneme turns
    let e = solve(&GluedScene::new(dna(1000.0), 1.0, 1.0).unwrap(), GluedMethod::Balance).unwrap_err();
    assert!(e.to_string().contains("delta_lk"), "{e}");
    // too short for the helices at this link
    let e = solve(&GluedScene::new(dna(100.0), 1.0, 9.0).unwrap(), GluedMethod::Balance).unwrap_err();
    assert!(e.to_string().contains("length_nm"), "{e}");
}

#[test]
fn free_energy_minimum_of_the_glued_family_is_the_plain_end_loop() {
    // Independent reference: the mpmath prototype's SLSQP minimum (docs/glued_plectoneme_derivation.md §5):
    // F = 1 pN, L = 1000 nm, ΔLk = 4.5: b = 0.7053864461, G = −774.48642898 pN nm, at m = 0.
    // Tolerances: G to 1e-9 relative and b to 1e-8 (the reference's printed digits); m below 1e-10 (the
    // boundary value 0 reached through m = μ²); KKT ≤ 1e-9 and a positive-definite reduced Hessian.
    use plectoneme::energy::Terms;
    use plectoneme::solve::SqpOptions;
    let scene = GluedScene::new(dna(1000.0), 1.0, 4.5).unwrap();
    let eq = plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default()).unwrap();
    println!(
        "G = {} pN nm, b = {}, m = {:e}, KKT {:e}, c {:e}, λmin {:e}, iters {} ({}); eq 25 residual {:.3}, eq 17 residual {:.3}; terms {:?}",
        eq.free_energy_pn_nm, eq.state.b, eq.state.turns, eq.kkt_residual, eq.constraint_residual,
        eq.reduced_hessian_min_eigenvalue, eq.iterations, eq.termination, eq.pitch_angle_residual,
        eq.balance_residual, eq.terms
    );
    assert!((eq.free_energy_pn_nm / -774.48642898 - 1.0).abs() < 1e-9, "G = {}", eq.free_energy_pn_nm);
    assert!((eq.state.b - 0.7053864461).abs() < 1e-8, "b = {}", eq.state.b);
    assert!(eq.state.turns < 1e-10);
    assert!(eq.kkt_residual <= 1e-9 && eq.reduced_hessian_min_eigenvalue > 0.0);
    // The paper's claim (the minimizer satisfies eq 25) does not hold: the residual is O(1).
    assert!(eq.pitch_angle_residual.abs() > 0.1);
    let sum: f64 = eq.terms.iter().map(|t| t.1).sum();
    assert!((sum / eq.free_energy_pn_nm - 1.0).abs() < 1e-12);
}

/// `minimize_free_energy` at (F, L, ΔLk) reaches the plain end loop that `loop_state` solves independently
/// (2-unknown Newton): G and the extension to 1e-9 relative, b to 1e-8 (both converge to ≤ 1e-11 in residual;
/// G is stationary there, so its error is second order), m → 0 (below 1e-12), a positive-definite reduced
/// Hessian, and the torque G defines (dG/dΔLk/2π, the link multiplier) equal to M3 to `torque_tol` relative.
fn assert_minimum_is_the_loop_state(f: f64, l: f64, dlk: f64, torque_tol: f64) {
    use plectoneme::energy::Terms;
    use plectoneme::plectoneme::loop_state;
    use plectoneme::solve::SqpOptions;
    let scene = GluedScene::new(dna(l), f, dlk).unwrap();
    let ls = loop_state(&scene).unwrap();
    let eq = plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default())
        .unwrap_or_else(|e| panic!("F = {f}, L = {l}, ΔLk = {dlk} (b_loop = {}): {e}", ls.b));
    let torque = eq.link_torque_pn_nm / eq.state.torque_pn_nm - 1.0;
    println!(
        "F = {f}, L = {l}, ΔLk = {dlk}: b = {:.6}, it {}, KKT {:.1e}, dG/dΔLk/2π / M3 − 1 = {torque:.1e}, m {:.1e}",
        eq.state.b, eq.iterations, eq.kkt_residual, eq.state.turns
    );
    let at = format!("F = {f}, L = {l}, ΔLk = {dlk}");
    assert!((ls.free_energy_pn_nm / eq.free_energy_pn_nm - 1.0).abs() < 1e-9, "{at}: G");
    assert!((ls.extension_nm / eq.state.extension_nm - 1.0).abs() < 1e-9, "{at}: extension");
    assert!((ls.b / eq.state.b - 1.0).abs() < 1e-8, "{at}: b {} vs {}", ls.b, eq.state.b);
    assert!(
        torque.abs() < torque_tol,
        "{at}: dG/dΔLk/2π = {} vs M3 = {}",
        eq.link_torque_pn_nm,
        eq.state.torque_pn_nm
    );
    assert!(eq.state.turns < 1e-12 && eq.reduced_hessian_min_eigenvalue > 0.0, "{at}");
}

#[test]
fn loop_state_is_the_free_energy_minimum() {
    // Two routes to the same state: the 2-unknown Newton solve of the plectoneme-free loop and the SQP
    // minimum of G over the glued family (which drives m → 0).
    use plectoneme::energy::Terms;
    use plectoneme::plectoneme::loop_state;
    use plectoneme::solve::SqpOptions;
    // The last three links are beyond the balance method's reach (its helices would eat the whole rod): the
    // minimizer's start comes from the long-rod closed forms of the family, not from either closure.
    for (f, l, dlk) in [
        (1.0, 1000.0, 4.5),
        (3.0, 1250.0, 8.6),
        (0.5, 1500.0, 4.7),
        (1.0, 1000.0, 6.0),
        (3.0, 1250.0, 12.0),
        (0.5, 1500.0, 7.0),
    ] {
        // the torque G defines is M3 to 1e-10 relative here (the multiplier is the KKT solve's, converged to a
        // scaled residual ≤ 1e-11; observed ≤ 2.5e-12)
        assert_minimum_is_the_loop_state(f, l, dlk, 1e-10);
    }
    assert!(solve(&GluedScene::new(dna(1000.0), 1.0, 6.0).unwrap(), GluedMethod::Balance).is_err());
    // Beyond the link the loop holds with a cut (b_loop ≥ 1.1885; here b_loop = 1.42), G falls to the family's
    // edge: a typed error naming ΔLk and saying so, not a reported minimum.
    let scene = GluedScene::new(dna(1000.0), 1.0, 8.0).unwrap();
    assert!(loop_state(&scene).unwrap().b > 1.19);
    match plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default()) {
        Err(plectoneme::SolveError::Domain(e)) => {
            assert_eq!(e.argument, "delta_lk");
            assert!(e.range.contains("lowest at its edge"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    // Below the family's range (the loop holds the link with b = 0.019 < 0.02): no glued configuration at all
    let scene = GluedScene::new(dna(5000.0), 1.0, 1.5).unwrap();
    assert!(loop_state(&scene).unwrap().b < 0.02);
    match plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default()) {
        Err(plectoneme::SolveError::Domain(e)) => assert!(e.range.contains("none on the grid"), "{e}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn free_energy_minimum_over_long_and_short_rods_and_up_to_the_fold() {
    // The minimizer's reach: long rods (up to L = 100 µm, L̃ = 6984, where the end loop's ℓ = ln(z3 − 1) is
    // about −7000: z3 − 1 = e^ℓ underflows, and the loop's length and derivatives must be formed from ℓ), small
    // links (b_loop down to 0.023, just above the family's lower bound), and links whose loop needs b up to
    // 1.1796 (the fold is at 1.1885). Every case reaches the loop state (`assert_minimum_is_the_loop_state`),
    // with the torque G defines equal to M3 to 1e-8 relative: the multiplier's relative error is about the
    // scaled KKT residual over b (≤ 1e-11/0.02 = 5e-10 for b ≥ 0.02).
    for (f, l, dlk) in [
        (3.0, 3000.0, 3.0),
        (20.0, 1000.0, 3.0),
        (1.0, 5000.0, 4.0),
        (1.0, 5000.0, 8.0),
        (1.0, 10000.0, 50.0),
        (1.0, 12000.0, 3.0),
        (1.0, 100000.0, 30.0),
        (3.0, 1000.0, 1.2),
        (4.0, 1000.0, 1.3),
        (1.0, 1000.0, 6.835),
        (0.5, 1000.0, 5.0),
        (2.0, 1000.0, 9.4),
    ] {
        assert_minimum_is_the_loop_state(f, l, dlk, 1e-8);
    }
}

#[test]
fn straight_and_loop_states_exist_in_their_ranges() {
    use plectoneme::plectoneme::{loop_state, straight_state};
    // L = 1430 nm, 3 pN, Kb 175, Kt 411: the straight rod buckles (b = 2) at ΔLk = L̃/(π kt) = 25.37
    let d = Dna { length_nm: 1430.0, bend_modulus_pn_nm2: 175.0, twist_modulus_pn_nm2: 411.0 };
    let lt = 1430.0 / (175.0f64 / 3.0).sqrt();
    let limit = lt / (std::f64::consts::PI * 411.0 / 175.0);
    let (m3, g) = straight_state(&GluedScene::new(d, 3.0, 10.0).unwrap()).unwrap();
    // closed forms: M3 = 2π Kt ΔLk / L, G = M3² L/(2Kt) − F L (tolerance: a few roundings)
    let m3_exact = 2.0 * std::f64::consts::PI * 411.0 * 10.0 / 1430.0;
    assert!((m3 / m3_exact - 1.0).abs() < 1e-14);
    assert!((g / (m3_exact * m3_exact * 1430.0 / (2.0 * 411.0) - 3.0 * 1430.0) - 1.0).abs() < 1e-13);
    assert!(straight_state(&GluedScene::new(d, 3.0, limit * 1.001).unwrap()).is_err());
    assert!(loop_state(&GluedScene::new(d, 3.0, 0.9).unwrap()).unwrap_err().to_string().contains("delta_lk"));
    assert!(loop_state(&GluedScene::new(d, 3.0, limit * 1.001).unwrap()).is_err());
    let s = loop_state(&GluedScene::new(d, 3.0, 10.0).unwrap()).unwrap();
    assert!(s.residual < 1e-12 && s.b > 0.0 && s.b < 2.0);
    // A rod short against its twist stiffness (L̃ = 69.8 < 2kt = 100: Kt = 50 Kb): the loop's link
    // b·L̃/(2π·kt) + W_loop(b) falls with b, from 1 to L̃/(π·kt) = 0.444, so the state exists below ΔLk = 1.
    // Its b equals the root of that long-rod link equation (bisection here) up to the finite-length correction
    // z3 − 1 ≈ 16(1 − z1)e^{−βL̃}: below round-off at b = 0.50 (β = 1.0; bound 1e-10), 1.3e-7 at b = 1.93
    // (β = 0.27; bound 1e-6).
    let stiff = Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 10250.0 };
    let (lt, kt) = (1000.0 / 205.0f64.sqrt(), 50.0);
    let link =
        |b: f64| b * lt / (2.0 * std::f64::consts::PI * kt) + (0.5 * b).acos() * 2.0 / std::f64::consts::PI;
    for (dlk, tol) in [(0.95, 1e-10), (0.6, 1e-6)] {
        let (mut lo, mut hi) = (0.0, 2.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if link(mid) > dlk {
                lo = mid
            } else {
                hi = mid
            }
        }
        let s = loop_state(&GluedScene::new(stiff, 1.0, dlk).unwrap()).unwrap();
        assert!((s.b / lo - 1.0).abs() < tol, "ΔLk = {dlk}: b = {} vs {lo}", s.b);
    }
    assert!(loop_state(&GluedScene::new(stiff, 1.0, 1.01).unwrap()).is_err());
    assert!(loop_state(&GluedScene::new(stiff, 1.0, 0.44).unwrap()).is_err());
}

/// The cut of the homoclinic loop at b as a function of b: a dual number in b carried through the tangency root
/// s1(b) by implicit differentiation (ds1/db = −T_b/T_s from dual partials of eq 13), so every derived quantity
/// carries its exact derivative along the family.
fn cut_along_family(b: f64) -> Cut<num_dual::Dual64> {
    use num_dual::Dual64;
    use plectoneme::plectoneme::glued::first_tangency_root;
    const ELL: f64 = -700.0; // homoclinic: z3 − 1 = e^−700, its effect is far below round-off
    let s1 = first_tangency_root(b, ELL).unwrap();
    let tb = Cut::new(Dual64::new(b, 1.0), Dual64::from(ELL), Dual64::from(s1)).unwrap().tangency().eps;
    let ts = Cut::new(Dual64::from(b), Dual64::from(ELL), Dual64::new(s1, 1.0)).unwrap().tangency().eps;
    Cut::new(Dual64::new(b, 1.0), Dual64::from(ELL), Dual64::new(s1, -tb / ts)).unwrap()
}

#[test]
fn free_energy_falls_along_the_whole_glued_family() {
    // Why minimize_free_energy can never land on eq 25 (docs/model.md §3, "G along the family"). Long-rod
    // limit, units λ, F·λ: at fixed ΔLk the family is one curve in b, and with h(b) = (2r/sin2α)(1 + cos⁴α/(2r²)),
    // P(b) = 2πΔLk − bL̃/kt − 2πW(b) ≥ 0 (2π × the helices' writhe) and c = √(1 − b²/4),
    //     G(b) = 8c − L̃ + b²L̃/(2kt) + P·h,     dG/db = (h − b)(2/c − L̃/kt) + P·h′.
    // (i) h − b > 0 (the helix's Gibbs energy per length exceeds the straight rod's: Δ/F = (h − b)·sin2α/(2r))
    //     and h′ < 0 on the whole range of the cut (b from 0.02 to 1.188, the fold is at 1.1885), so in the
    //     long-rod limit dG/db < 0 wherever L̃ > 2kt/c: G has no stationary point with m > 0 there and falls to
    //     m = 0 (or to the edge b → 1.1885 of the family).
    // (ii) the closed-form dG/db equals the exact derivative of the library's G (energy::Terms over
    //     GluedState) along the family, to 1e-12 relative (both are exact: what remains is round-off in sums of
    //     O(L̃) ≈ 160 terms, ~1e-14 observed).
    use num_dual::DualNum;
    use plectoneme::energy::{GluedState, Terms};
    let (kt, mut worst_gap, mut worst_slope, mut worst_rel) =
        (431.0 / 205.0, f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for b in (2..=118).map(|i| 0.01 * i as f64).chain([1.182, 1.184, 1.186, 1.188]) {
        let c = cut_along_family(b);
        let (s2, co) = ((c.alpha * 2.0).sin(), c.alpha.cos());
        let h = c.r * 2.0 / s2 * (co * co * co * co / (c.r * c.r * 2.0) + 1.0);
        assert!(h.re - b > 0.0 && h.eps < 0.0, "b = {b}: h − b = {}, h′ = {}", h.re - b, h.eps);
        worst_gap = worst_gap.min(h.re - b);
        worst_slope = worst_slope.max(h.eps);
        for (f, l, dlk) in [(1.0, 1000.0, 6.5), (3.0, 1250.0, 14.0), (0.5, 1500.0, 7.5)] {
            let lt = l / (205.0f64 / f).sqrt();
            let p = -(c.end_loop.b() * lt / kt) - c.end_loop.writhe() * (2.0 * std::f64::consts::PI)
                + 2.0 * std::f64::consts::PI * dlk;
            let m = p / (c.alpha.sin() * (4.0 * std::f64::consts::PI));
            let st =
                GluedState { cut: c, turns: m, loop_length: -c.helix_length(m) * 2.0 + lt, length: lt, kt };
            let dg = Terms::default().total(&st).unwrap().eps;
            let cc = (1.0 - b * b / 4.0).sqrt();
            let closed = (h.re - b) * (2.0 / cc - lt / kt) + p.re * h.eps;
            assert!(
                (dg / closed - 1.0).abs() < 1e-12,
                "b = {b}, F = {f}: dG/db {dg} vs closed form {closed}"
            );
            worst_rel = worst_rel.max((dg / closed - 1.0).abs());
            if p.re >= 0.0 {
                assert!(dg < 0.0, "b = {b}, F = {f}: dG/db = {dg} on the feasible family");
            }
        }
    }
    println!("min (h − b) = {worst_gap:.4}, max h′ = {worst_slope:.4}, closed form vs G′ {worst_rel:.1e}");
}

#[test]
fn a_rod_of_a_few_lambda_has_an_interior_minimum_that_still_fails_eq_25() {
    // Outside the long-rod limit (L̃ = 4.68: F = 0.05 pN, L = 300 nm, ΔLk = 1.01) the closed-form argument that
    // G falls along the family does not apply, and G has a constrained minimum with m > 0 (docs/model.md §3).
    // Even there the paper's pitch-angle equation does not hold, and the torque G defines is not M3 (the
    // glued state is not a Kirchhoff equilibrium). Bounds: m above 1e-5 (observed 4.2e-4), a positive reduced
    // Hessian, KKT ≤ 1e-9; the eq 25 residual (observed 0.224) and the torque mismatch (10.08 vs 2.28 pN·nm)
    // are O(1), bounded away from 0 by 0.1 and by a factor 2.
    use plectoneme::energy::Terms;
    use plectoneme::solve::SqpOptions;
    let scene = GluedScene::new(dna(300.0), 0.05, 1.01).unwrap();
    let eq = plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default()).unwrap();
    println!(
        "m = {:e}, b = {}, KKT {:e}, λmin {}, eq 25 {}, dG/dΔLk/2π {} vs M3 {}",
        eq.state.turns,
        eq.state.b,
        eq.kkt_residual,
        eq.reduced_hessian_min_eigenvalue,
        eq.pitch_angle_residual,
        eq.link_torque_pn_nm,
        eq.state.torque_pn_nm
    );
    assert!(eq.state.turns > 1e-5 && eq.kkt_residual <= 1e-9 && eq.reduced_hessian_min_eigenvalue > 0.0);
    assert!(eq.pitch_angle_residual.abs() > 0.1);
    assert!(eq.link_torque_pn_nm > 2.0 * eq.state.torque_pn_nm);
}
