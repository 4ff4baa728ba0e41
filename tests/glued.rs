//! The glued plectoneme (the paper's balance and variational closures, and the minimum of G over the whole
//! family of cuts) against the independent mpmath prototype (`scripts/proto/`, values in
//! `docs/glued_plectoneme_derivation.md` §3 and `scripts/proto/grid_out.txt`), the loop state, and closed forms
//! written here.
use plectoneme::constructions::glued::{self, closures, Cut, GluedShape};
use plectoneme::constructions::{straight, Equilibrium, GluedClosure};
use plectoneme::model::Model;
use plectoneme::numerics::SqpOptions;
use plectoneme::params::Dna;
use std::f64::consts::PI;

fn dna(l: f64) -> Dna {
    Dna { length_nm: l, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 }
}

/// The zero-temperature model (elastic tails over L1, helix bending and twist, end loop) of `dna(l)` at F.
fn elastic(l: f64, f: f64) -> Model {
    Model::elastic(dna(l), f).unwrap()
}

/// A named residual of an equilibrium (panics, naming it, if the construction did not report it).
fn named(v: &[(String, f64)], name: &str) -> f64 {
    v.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no residual {name:?} in {v:?}")).1
}

/// The old closed form of the zero-temperature G of a glued configuration (units F·λ, lengths in λ), written
/// here from the cut alone, independently of the library's terms:
///     G̃ = [δ + (h − 1)L̃1] + b²L̃/(2kt) + (cos⁴α/r²)·L̃2 − (L̃1 − δ)
/// (the loop's bending over its length L̃1, the twist of the whole rod, the helices' bending, the force work),
/// with δ, h, r, α and L̃2 = 2πm/|A| of the cut (b, ℓ, s1). Returned in pN·nm.
fn closed_form_g(model: &Model, sh: &GluedShape) -> f64 {
    let lam = model.lambda_nm();
    let (lt, kt) =
        (model.dna.length_nm / lam, model.dna.twist_modulus_pn_nm2 / model.dna.bend_modulus_pn_nm2);
    let c = Cut::new(sh.b, sh.ln_z3_minus_1, sh.s1_nm / lam).unwrap();
    let el = &c.end_loop;
    let (delta, h, b) = (el.extension_deficit_nm(), el.h(), el.b());
    let l1 = sh.loop_length_nm / lam;
    let l2 = c.helix_length(sh.turns);
    let co = c.alpha.cos();
    let g = (delta + (h - 1.0) * l1) + b * b * lt / (2.0 * kt) + co.powi(4) / (c.r * c.r) * l2 - (l1 - delta);
    g * model.conditions.force_pn * lam
}

/// G of a glued equilibrium (the reported value, the sum of its terms, and Model::total on the state the
/// configuration of its unknowns builds) equals the closed form [`closed_form_g`] to 1e-12 relative: the
/// closed form uses L̃ where the terms use L̃1 + 2L̃2, equal to the length constraint's residual (≤ 1e-13
/// here), and both sides sum O(10) terms of O(|G|) (round-off ~1e-15).
fn assert_g_is_the_closed_form(model: &Model, e: &Equilibrium, at: &str) -> GluedShape {
    let sh = glued::shape(model, e).unwrap();
    let lam = model.lambda_nm();
    let y = [sh.b, sh.ln_z3_minus_1, sh.s1_nm / lam, sh.turns, sh.loop_length_nm / lam];
    let (_, st) = glued::configuration(model, y).unwrap();
    let total = model.total(&st).unwrap();
    let sum: f64 = e.terms.iter().map(|t| t.1).sum();
    let closed = closed_form_g(model, &sh);
    for (what, g) in [("reported G", e.free_energy_pn_nm), ("Σ terms", sum), ("Model::total", total)] {
        assert!((g / closed - 1.0).abs() < 1e-12, "{at}: {what} = {g} vs closed form G̃·Fλ = {closed}");
    }
    sh
}

#[test]
fn universal_helices_match_the_high_precision_prototype() {
    // mpmath at 40 digits (universal.py). Tolerance 1e-12: Newton to 1e-13 on O(1) residuals, quadratically
    // convergent and well conditioned (its last step leaves an error far below the residual tolerance).
    let m = elastic(1000.0, 1.0);
    let lam = m.lambda_nm();
    let h = closures::closure_helix(&m, GluedClosure::Balance).unwrap();
    let (b, s1) = (h.b, h.s1_nm / lam);
    assert!((b - 0.4816228973772463).abs() < 1e-12 && (s1 - 0.9196664284007733).abs() < 1e-12, "{b} {s1}");
    let c = Cut::new(b, -700.0, s1).unwrap();
    assert!((c.r - 0.5518366064658946).abs() < 1e-12);
    assert!((c.alpha - 1.435912712886097).abs() < 1e-12);
    assert!((c.end_loop.writhe() - 0.8451729149148829).abs() < 1e-12);
    let h = closures::closure_helix(&m, GluedClosure::Variational).unwrap();
    let (b, s1) = (h.b, h.s1_nm / lam);
    assert!((b - 1.051331487339839).abs() < 1e-12 && (s1 - 1.151766266282079).abs() < 1e-12, "{b} {s1}");
    let c = Cut::new(b, -700.0, s1).unwrap();
    assert!((c.r - 0.6501815853590576).abs() < 1e-12 && (c.alpha - 1.180054515864155).abs() < 1e-12);
}

/// The five glued equations at a closure's solution, each below 1e-12: tangency (eq 13) and loop ends (eq 18b)
/// as the library reports them, the closure's own equation (eq 17 or eq 25), and the link and length from their
/// closed forms written here: ΔLk = b·L̃/(2π·kt) + W_loop + 2m·sin α and (L1 + 2L2)/L = 1. Also Newton's ‖r‖∞.
fn assert_five_equations_hold(model: &Model, e: &Equilibrium, closure: GluedClosure, dlk: f64, at: &str) {
    let sh = glued::shape(model, e).unwrap();
    let lam = model.lambda_nm();
    let (lt, kt) =
        (model.dna.length_nm / lam, model.dna.twist_modulus_pn_nm2 / model.dna.bend_modulus_pn_nm2);
    let c = Cut::new(sh.b, sh.ln_z3_minus_1, sh.s1_nm / lam).unwrap();
    let link = sh.b * lt / (2.0 * PI * kt) + c.end_loop.writhe() + 2.0 * sh.turns * c.alpha.sin() - dlk;
    let length = (sh.loop_length_nm + sh.plectoneme_length_nm) / model.dna.length_nm - 1.0;
    let closure_name = match closure {
        GluedClosure::Balance => "balance_eq17",
        _ => "pitch_angle_eq25",
    };
    let res = [
        ("tangency_eq13", named(&e.closure_residuals, "tangency_eq13")),
        (closure_name, named(&e.paper_closures, closure_name)),
        ("link (closed form)", link),
        ("length (closed form)", length),
        ("loop_ends_eq18b", named(&e.closure_residuals, "loop_ends_eq18b")),
        ("Newton ‖r‖∞", e.constraint_residual),
    ];
    assert!(res.iter().all(|(_, v)| v.abs() < 1e-12), "{at}: {res:?}");
}

#[test]
fn grid_points_match_the_prototype() {
    // (F, L, ΔLk, closure, r nm, α, m, 2L2 nm, M3 pN nm) from grid_out.txt (mpmath, residuals ≤ 1e-26).
    // Tolerance 1e-9 relative: the f64 solve converges to 1e-13 in residual; m and 2L2 are conditioned by
    // the link equation (condition number ≈ ΔLk/(2m sin α) ≲ 10).
    let cases = [
        (
            1.0,
            1000.0,
            4.5,
            GluedClosure::Balance,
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
            GluedClosure::Variational,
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
            GluedClosure::Variational,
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
            GluedClosure::Balance,
            5.586919824391,
            1.435912712886,
            0.9856437557044,
            514.589333701,
            9.752120398355,
        ),
    ];
    for (f, l, dlk, closure, r, alpha, m, two_l2, m3) in cases {
        let model = elastic(l, f);
        let p = closures::solve(&model, dlk, closure).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let (pr, pa) = (p.radius_nm.unwrap(), p.pitch_angle_rad.unwrap());
        println!(
            "{closure:?} F={f} L={l}: r {pr} α {pa} m {} 2L2 {} M3 {} (iters {})",
            p.plectoneme_turns, p.plectoneme_length_nm, p.torque_pn_nm, p.iterations
        );
        assert!(rel(pr, r) < 1e-9, "r {pr} vs {r}");
        assert!(rel(pa, alpha) < 1e-9);
        assert!(rel(p.plectoneme_turns, m) < 1e-9, "m {} vs {m}", p.plectoneme_turns);
        assert!(rel(p.plectoneme_length_nm, two_l2) < 1e-9);
        assert!(rel(p.torque_pn_nm, m3) < 1e-9);
        let at = format!("{closure:?} F = {f}, L = {l}, ΔLk = {dlk}");
        assert_five_equations_hold(&model, &p, closure, dlk, &at);
        assert_g_is_the_closed_form(&model, &p, &at);
    }
}

/// A plectoneme whose centreline the geometric tests build (F = 1 pN, L = 1000 nm).
fn built(closure: GluedClosure, dlk: f64) -> (Model, Equilibrium, GluedShape) {
    let model = elastic(1000.0, 1.0);
    let p = closures::solve(&model, dlk, closure).unwrap();
    let sh = glued::shape(&model, &p).unwrap();
    (model, p, sh)
}

#[test]
fn built_centreline_is_continuous_at_the_cuts() {
    // Position and tangent on both sides of u = ±s1 and u = ±(s1 + L2), at u0 ∓ ε with ε = 1e-12 nm (each
    // side's own formula): the position jump P(u0+ε) − P(u0−ε) − 2ε·t is O(κε²) + round-off of |P| (≈ 1e-14 nm)
    // if continuous, the tangent jump O(κε) ≈ 1e-13. Bound 1e-10 relative (the issue's), positions relative to
    // the plectoneme radius. (The curvature is discontinuous at the cut, which is why ε must be small.)
    for (closure, dlk) in [(GluedClosure::Balance, 4.5), (GluedClosure::Variational, 8.6)] {
        let (_, p, sh) = built(closure, dlk);
        let radius = p.radius_nm.unwrap();
        let l2 = 0.5 * sh.plectoneme_length_nm;
        for u0 in [sh.s1_nm, sh.s1_nm + l2, -sh.s1_nm, -(sh.s1_nm + l2)] {
            let e = 1e-12;
            let (a, ta) = sh.centreline(u0 - e).unwrap();
            let (b, tb) = sh.centreline(u0 + e).unwrap();
            let dp = (b - a - ta * (2.0 * e)).norm() / radius;
            let dt = (ta - tb).norm();
            assert!(dp < 1e-10 && dt < 1e-10, "{closure:?} at u = {u0}: |ΔP|/r = {dp:e}, |Δt| = {dt:e}");
            assert!((ta.norm() - 1.0).abs() < 1e-13);
        }
    }
}

/// Gauss double-integral writhe of the built curve, closed at infinity by half-lines along the end tangent d
/// from where the tails are straight to round-off (βs = 22 on the loop: 1 − z < 1e-18); the curve–half-line
/// terms are integrated in closed form, ∫₀^∞ dτ/|w ∓ τd|³ = 1/(|w|(|w| ∓ w·d)). Midpoint rule with the
/// (integrable) diagonal left out; two steps and Richardson extrapolation (the rule is second order).
fn gauss_writhe(p: &GluedShape) -> f64 {
    let lam = p.lambda_nm;
    let beta = Cut::new(p.b, p.ln_z3_minus_1, p.s1_nm / lam).unwrap().end_loop.beta();
    let s_end = (22.0 / beta).min(0.5 * p.loop_length_nm / lam * (1.0 - 1e-12));
    let u_end = (s_end + 0.5 * p.plectoneme_length_nm / lam) * lam; // nm
    let (e_top, d) = p.centreline(u_end).unwrap();
    let (e_bot, _) = p.centreline(-u_end).unwrap();
    let rule = |h: f64| {
        let n = (2.0 * u_end / h).round() as usize;
        let h = 2.0 * u_end / n as f64;
        let pts: Vec<_> = (0..n).map(|i| p.centreline(-u_end + (i as f64 + 0.5) * h).unwrap()).collect();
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
        (pairs * h * h + lines * h) / (4.0 * PI)
    };
    let (w1, w2) = (rule(0.04 * lam), rule(0.02 * lam));
    w2 + (w2 - w1) / 3.0
}

#[test]
fn gauss_writhe_plus_twist_equals_the_prescribed_link() {
    // |Wr + Tw − ΔLk| ≤ 1e-4 (the bound): the quadrature's extrapolated error is ~3e-7 (the mpmath
    // prototype's, docs/glued_plectoneme_derivation.md §2); Tw = M3·L/(2π Kt).
    for (closure, dlk) in [(GluedClosure::Balance, 4.5), (GluedClosure::Variational, 8.6)] {
        let (model, p, sh) = built(closure, dlk);
        let wr = gauss_writhe(&sh);
        let tw = p.torque_pn_nm * model.dna.length_nm / (2.0 * PI * model.dna.twist_modulus_pn_nm2);
        let loop_writhe =
            Cut::new(sh.b, sh.ln_z3_minus_1, sh.s1_nm / sh.lambda_nm).unwrap().end_loop.writhe();
        println!(
            "{closure:?}: Gauss Wr = {wr:.7}, Tw = {tw:.7}, Wr + Tw = {:.7}, ΔLk = {dlk}, loop writhe {loop_writhe:.7}, 2m sin α = {:.7}",
            wr + tw,
            2.0 * p.plectoneme_turns * p.pitch_angle_rad.unwrap().sin()
        );
        assert!((wr + tw - dlk).abs() < 1e-4, "{closure:?}: Wr + Tw = {} vs ΔLk = {dlk}", wr + tw);
    }
}

#[test]
fn radius_scales_as_inverse_square_root_of_force() {
    // Exact scaling: with L/λ and ΔLk fixed, every dimensionless quantity is the same, so r·√F is constant
    // (L scaled with λ = √(Kb/F)); tolerance 1e-9 relative (solver residual 1e-13, well conditioned). At fixed
    // L the helix is the universal one up to O(z3 − 1), so r ∝ F^(−1/2) holds at fixed length to that order
    // (the paper's claim, Fig. 2a): tolerance 1e-9 + 10(z3 − 1).
    for closure in [GluedClosure::Balance, GluedClosure::Variational] {
        let dlk = if closure == GluedClosure::Balance { 4.5 } else { 8.6 };
        let base_model = elastic(1000.0, 1.0);
        let base = closures::solve(&base_model, dlk, closure).unwrap();
        let base_sh = glued::shape(&base_model, &base).unwrap();
        let base_r = base.radius_nm.unwrap();
        for f in [0.5, 2.0, 4.0] {
            let scaled = closures::solve(&elastic(1000.0 / f64::sqrt(f), f), dlk, closure).unwrap();
            let k = scaled.radius_nm.unwrap() * f.sqrt() / base_r;
            assert!((k - 1.0).abs() < 1e-9, "{closure:?} F = {f}: r√F ratio {k}");
            assert!((scaled.plectoneme_turns / base.plectoneme_turns - 1.0).abs() < 1e-9);
            let fixed_model = elastic(1000.0, f);
            let fixed_l = closures::solve(&fixed_model, dlk * (1.0 + 0.5 * (f.sqrt() - 1.0)), closure);
            if let Ok(p) = fixed_l {
                // the finite-length correction of the cut geometry is O(z3 − 1) (1e-11 … 1e-8 here)
                let sh = glued::shape(&fixed_model, &p).unwrap();
                let eps = sh.ln_z3_minus_1.exp().max(base_sh.ln_z3_minus_1.exp());
                let dev = (p.radius_nm.unwrap() * f.sqrt() / base_r - 1.0).abs();
                assert!(
                    dev < 1e-9 + 10.0 * eps,
                    "{closure:?} F = {f} at fixed L: deviation {dev:e}, z3 − 1 = {eps:e}"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    assert_eq!(Model::elastic(dna(1000.0), f64::NAN).unwrap_err().field, "force_pn");
    assert_eq!(Model::elastic(dna(-5.0), 1.0).unwrap_err().field, "length_nm");
    let model = elastic(1000.0, 1.0);
    // ΔLk is no longer validated with the scene: a ΔLk that is not finite or zero is a typed error naming it
    for bad in [f64::NAN, f64::INFINITY, 0.0] {
        for closure in [GluedClosure::Balance, GluedClosure::Variational] {
            match closures::solve(&model, bad, closure) {
                Err(plectoneme::SolveError::Domain(e)) => assert_eq!(e.argument, "turns", "{e}"),
                other => panic!("ΔLk = {bad}: {other:?}"),
            }
        }
    }
    // … and a negative ΔLk (an error before) is the mirror image of |ΔLk|: the same shape, extension and G,
    // the opposite torque and slope (to round-off: the same solve at |ΔLk| with the signs flipped, 1e-14)
    for (closure, dlk) in [(GluedClosure::Balance, 4.5), (GluedClosure::Variational, 8.6)] {
        let (p, q) =
            (closures::solve(&model, dlk, closure).unwrap(), closures::solve(&model, -dlk, closure).unwrap());
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(b.abs());
        assert!(
            same(p.radius_nm.unwrap(), q.radius_nm.unwrap()) && same(p.plectoneme_turns, q.plectoneme_turns)
        );
        assert!(same(p.extension_nm, q.extension_nm) && same(p.free_energy_pn_nm, q.free_energy_pn_nm));
        assert!(same(p.torque_pn_nm, -q.torque_pn_nm) && same(p.slope_nm_per_turn, -q.slope_nm_per_turn));
        assert!(p.torque_pn_nm > 0.0, "{closure:?}: M3 = {}", p.torque_pn_nm);
    }
    // ΔLk below what twist and the loop store: no plectoneme turns
    let e = closures::solve(&model, 1.0, GluedClosure::Balance).unwrap_err();
    assert!(e.to_string().contains("turns"), "{e}");
    // too short for the helices at this link
    let e = closures::solve(&elastic(100.0, 1.0), 9.0, GluedClosure::Balance).unwrap_err();
    assert!(e.to_string().contains("length_nm"), "{e}");
}

#[test]
fn free_energy_minimum_of_the_glued_family_is_the_plain_end_loop() {
    // Independent reference: the mpmath prototype's SLSQP minimum (docs/glued_plectoneme_derivation.md §5):
    // F = 1 pN, L = 1000 nm, ΔLk = 4.5: b = 0.7053864461, G = −774.48642898 pN nm, at m = 0.
    // Tolerances: G to 1e-9 relative and b to 1e-8 (the reference's printed digits); m below 1e-10 (the
    // boundary value 0 reached through m = μ²); KKT ≤ 1e-9 and a positive-definite reduced Hessian.
    let model = elastic(1000.0, 1.0);
    let eq = glued::minimize(&model, 4.5, None, SqpOptions::default()).unwrap();
    let sh = glued::shape(&model, &eq).unwrap();
    let (eq25, eq17) =
        (named(&eq.paper_closures, "pitch_angle_eq25"), named(&eq.paper_closures, "balance_eq17"));
    println!(
        "G = {} pN nm, b = {}, m = {:e}, KKT {:e}, c {:e}, λmin {:?}, iters {} ({}); eq 25 residual {eq25:.3}, eq 17 residual {eq17:.3}; terms {:?}",
        eq.free_energy_pn_nm, sh.b, eq.plectoneme_turns, eq.kkt_residual, eq.constraint_residual,
        eq.reduced_hessian_min_eigenvalue, eq.iterations, eq.termination, eq.terms
    );
    assert!((eq.free_energy_pn_nm / -774.48642898 - 1.0).abs() < 1e-9, "G = {}", eq.free_energy_pn_nm);
    assert!((sh.b - 0.7053864461).abs() < 1e-8, "b = {}", sh.b);
    assert!(eq.plectoneme_turns < 1e-10);
    assert!(eq.kkt_residual <= 1e-9 && eq.reduced_hessian_min_eigenvalue.is_some_and(|h| h > 0.0));
    // The paper's claim (the minimizer satisfies eq 25) does not hold: the residual is O(1).
    assert!(eq25.abs() > 0.1);
    // The terms (elastic tails, helix bending and twist, end loop) sum to G, which is the old closed form.
    assert_g_is_the_closed_form(&model, &eq, "F = 1, L = 1000, ΔLk = 4.5");
}

/// `glued::minimize` at (F, L, ΔLk) reaches the plain end loop that `loop_state` solves independently
/// (2-unknown Newton): G and the extension to 1e-9 relative, b to 1e-8 (both converge to ≤ 1e-11 in residual;
/// G is stationary there, so its error is second order), m → 0 (below 1e-12), a positive-definite reduced
/// Hessian, and the torque G defines (dG/dΔLk/2π, the link multiplier) equal to M3 to `torque_tol` relative.
/// G is also the closed form of [`closed_form_g`].
fn assert_minimum_is_the_loop_state(f: f64, l: f64, dlk: f64, torque_tol: f64) {
    let model = elastic(l, f);
    let ls = glued::loop_state(&model, dlk).unwrap();
    let eq = glued::minimize(&model, dlk, None, SqpOptions::default())
        .unwrap_or_else(|e| panic!("F = {f}, L = {l}, ΔLk = {dlk} (b_loop = {}): {e}", ls.b));
    let at = format!("F = {f}, L = {l}, ΔLk = {dlk}");
    let sh = assert_g_is_the_closed_form(&model, &eq, &at);
    let torque = eq.link_torque_pn_nm / eq.torque_pn_nm - 1.0;
    println!(
        "{at}: b = {:.6} (loop {:.6}), s1 = {:.4} λ, it {}, KKT {:.1e}, dG/dΔLk/2π / M3 − 1 = {torque:.1e}, m {:.1e}, G {} vs loop {}",
        sh.b, ls.b, sh.s1_nm / model.lambda_nm(), eq.iterations, eq.kkt_residual, eq.plectoneme_turns,
        eq.free_energy_pn_nm, ls.free_energy_pn_nm
    );
    assert!((ls.free_energy_pn_nm / eq.free_energy_pn_nm - 1.0).abs() < 1e-9, "{at}: G");
    assert!((ls.extension_nm / eq.extension_nm - 1.0).abs() < 1e-9, "{at}: extension");
    assert!((ls.b / sh.b - 1.0).abs() < 1e-8, "{at}: b {} vs {}", ls.b, sh.b);
    assert!(
        torque.abs() < torque_tol,
        "{at}: dG/dΔLk/2π = {} vs M3 = {}",
        eq.link_torque_pn_nm,
        eq.torque_pn_nm
    );
    assert!(
        eq.plectoneme_turns < 1e-12 && eq.reduced_hessian_min_eigenvalue.is_some_and(|h| h > 0.0),
        "{at}"
    );
}

/// `glued::minimize` at (F, L, ΔLk) where the loop alone would need b past the fold: an interior minimum with
/// m > 0 on the second tangency root (s1 > s1*), which is not a Kirchhoff equilibrium. Asserted: convergence
/// (KKT ≤ 1e-9, reduced Hessian > 0, constraints ≤ 1e-12), m > 1e-3 (a plectoneme, not the loop's m → 0
/// limit, which is 1e-12 at most there), s1 > s1* and s1 on the second root of eq 13 at the minimum's (b, ℓ):
/// T = X·X′ + Z·Z′ = ½(r²)′ vanishes (≤ 1e-12) with ∂T/∂s > 0 there (r² at a local minimum; the first root is
/// its local maximum, ∂T/∂s < 0), and where tangency_roots resolves the two roots (its scan steps 0.02 in s, so
/// not within ~1e-4 of the fold in b) s1 is the second of them to 1e-9 λ (the tangency residual ≤ 1e-12 over
/// ∂T/∂s ≥ 1e-3; the bisection is exact to 1e-15); G the closed form, the eq 25 residual O(1) (above 0.1, the
/// bound of the other glued minima; observed 0.63–0.69) and dG/dΔLk/2π away from M3 (a relative gap above 0.1,
/// observed 0.40, where a Kirchhoff equilibrium has them equal to the multiplier's accuracy, 1e-8 in the
/// loop-state cases).
fn assert_interior_minimum_on_the_second_root(f: f64, l: f64, dlk: f64) {
    let model = elastic(l, f);
    let at = format!("F = {f}, L = {l}, ΔLk = {dlk}");
    let eq =
        glued::minimize(&model, dlk, None, SqpOptions::default()).unwrap_or_else(|e| panic!("{at}: {e}"));
    let sh = assert_g_is_the_closed_form(&model, &eq, &at);
    let (b_fold, s_fold) = glued::fold().unwrap();
    let s1 = sh.s1_nm / model.lambda_nm();
    let roots = glued::tangency_roots(sh.b, sh.ln_z3_minus_1).unwrap();
    let (t, dt_ds) = num_dual::first_derivative(
        |s| {
            Cut::new(num_dual::Dual64::from(sh.b), num_dual::Dual64::from(sh.ln_z3_minus_1), s)
                .map(|c| c.tangency())
        },
        s1,
    )
    .unwrap();
    let eq25 = named(&eq.paper_closures, "pitch_angle_eq25");
    let torque = eq.link_torque_pn_nm / eq.torque_pn_nm - 1.0;
    println!(
        "{at}: b = {:.6} (fold {b_fold:.6}), s1 = {s1:.6} λ (s1* = {s_fold:.6}, roots {roots:?}, T {t:.1e}, ∂T/∂s {dt_ds:.3e}), m = {:.6}, \
         KKT {:.1e}, c {:.1e}, λmin {:?}, it {}; eq 25 residual {eq25:.4}, eq 17 residual {:.4}, \
         dG/dΔLk/2π = {:.4} vs M3 = {:.4} pN·nm (ratio − 1 = {torque:.3}); G = {} pN·nm",
        sh.b, eq.plectoneme_turns, eq.kkt_residual, eq.constraint_residual, eq.reduced_hessian_min_eigenvalue,
        eq.iterations, named(&eq.paper_closures, "balance_eq17"), eq.link_torque_pn_nm, eq.torque_pn_nm,
        eq.free_energy_pn_nm
    );
    assert!(eq.kkt_residual <= 1e-9 && eq.constraint_residual <= 1e-12, "{at}");
    assert!(eq.reduced_hessian_min_eigenvalue.is_some_and(|h| h > 0.0), "{at}");
    assert!(eq.plectoneme_turns > 1e-3, "{at}: m = {}", eq.plectoneme_turns);
    assert!(sh.b < b_fold && s1 > s_fold, "{at}: (b, s1) = ({}, {s1}) vs fold ({b_fold}, {s_fold})", sh.b);
    assert!(t.abs() <= 1e-12 && dt_ds > 0.0, "{at}: T = {t:e}, ∂T/∂s = {dt_ds:e} at s1 = {s1}");
    if roots.len() == 2 {
        assert!(dt_ds >= 1e-3 && (s1 - roots[1]).abs() < 1e-9, "{at}: s1 = {s1}, roots {roots:?}");
    } else {
        // the two roots fall into one step of the scan: only within ~1e-4 of the fold
        assert!(roots.is_empty() && b_fold - sh.b < 1e-4, "{at}: b = {}, roots {roots:?}", sh.b);
    }
    assert!(eq25.abs() > 0.1, "{at}: eq 25 residual {eq25}");
    assert!(torque.abs() > 0.1, "{at}: dG/dΔLk/2π = {} vs M3 = {}", eq.link_torque_pn_nm, eq.torque_pn_nm);
}

#[test]
fn loop_state_is_the_free_energy_minimum() {
    // Two routes to the same state: the 2-unknown Newton solve of the plectoneme-free loop and the SQP
    // minimum of G over the glued family (which drives m → 0).
    // The last three links are beyond the balance closure's reach (its helices would eat the whole rod): the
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
    assert!(closures::solve(&elastic(1000.0, 1.0), 6.0, GluedClosure::Balance).is_err());
    // Beyond the link the loop holds with a cut (b_loop ≥ 1.1886; here b_loop = 1.42) the family continues
    // through the fold onto the second tangency root, and G has an interior minimum there with a plectoneme
    // (m > 0): not the loop state (which is off the family), and not a Kirchhoff equilibrium (eq 25 fails,
    // dG/dΔLk/2π ≠ M3). (Before the family was continued through the fold this was a typed error, "G on the
    // family is lowest at its edge".)
    let model = elastic(1000.0, 1.0);
    assert!(glued::loop_state(&model, 8.0).unwrap().b > 1.19);
    assert_interior_minimum_on_the_second_root(1.0, 1000.0, 8.0);
    // Below the family's range (the loop holds the link with b = 0.019 < 0.02): no glued configuration at all
    let model = elastic(5000.0, 1.0);
    assert!(glued::loop_state(&model, 1.5).unwrap().b < 0.02);
    match glued::minimize(&model, 1.5, None, SqpOptions::default()) {
        Err(plectoneme::SolveError::Domain(e)) => {
            assert_eq!(e.argument, "turns");
            // (the error of no sampled configuration; its wording names the link and m > 0)
            assert!(
                e.range.contains("a link some glued configuration holds") && e.range.contains("m > 0"),
                "{e}"
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn past_the_link_the_loop_holds_with_a_cut_the_minimum_is_on_the_second_root() {
    // F = 1 pN, L = 1000 nm, Kb = 205, Kt = 431: the loop state's b reaches the fold b* ≈ 1.1886 at ΔLk ≈ 6.9
    // (b_loop = 1.1796 at ΔLk = 6.835, a loop-state minimum, free_energy_minimum_over_long_and_short_rods_…).
    // Past it the minimum of G over the family is interior, with m > 0, on the second root — at every link
    // here, not only at the one loop_state_is_the_free_energy_minimum checks.
    let model = elastic(1000.0, 1.0);
    let (b_fold, s_fold) = glued::fold().unwrap();
    // the fold is where the two tangency roots meet: two roots either side of s1* just below b*, none above
    // (the scan of tangency_roots steps 0.02 in s, so 1e-3 below b* the roots, ≈ ±0.1 apart, are resolved)
    let below = glued::tangency_roots(b_fold - 1e-3, glued::ELL_HOMOCLINIC).unwrap();
    assert!(below.len() == 2 && below[0] < s_fold && below[1] > s_fold, "{below:?} vs s1* = {s_fold}");
    assert!(glued::tangency_roots(b_fold + 1e-3, glued::ELL_HOMOCLINIC).unwrap().is_empty());
    assert!((b_fold - 1.1886).abs() < 1e-4 && (s_fold - 1.428).abs() < 1e-3, "fold ({b_fold}, {s_fold})");
    for dlk in [7.0, 7.5, 8.0, 9.0] {
        assert!(glued::loop_state(&model, dlk).map_or(true, |s| s.b > b_fold), "ΔLk = {dlk}");
        assert_interior_minimum_on_the_second_root(1.0, 1000.0, dlk);
    }
}

#[test]
fn free_energy_minimum_over_long_and_short_rods_and_up_to_the_fold() {
    // The minimizer's reach: long rods (up to L = 100 µm, L̃ = 6984, where the end loop's ℓ = ln(z3 − 1) is
    // about −7000: z3 − 1 = e^ℓ underflows, and the loop's length and derivatives must be formed from ℓ), small
    // links (b_loop down to 0.023, just above the family's lower bound), and links whose loop needs b up to
    // 1.1796 (the fold is at 1.1886). Every case reaches the loop state (`assert_minimum_is_the_loop_state`),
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
    // L = 1430 nm, 3 pN, Kb 175, Kt 411: the straight rod buckles (b = 2) at ΔLk = L̃/(π kt) = 25.37
    let d = Dna { length_nm: 1430.0, bend_modulus_pn_nm2: 175.0, twist_modulus_pn_nm2: 411.0 };
    let m = Model::elastic(d, 3.0).unwrap();
    let lt = 1430.0 / (175.0f64 / 3.0).sqrt();
    let limit = lt / (PI * 411.0 / 175.0);
    let s = straight::state(&m, 10.0).unwrap();
    let (m3, g) = (s.torque_pn_nm, s.free_energy_pn_nm);
    // closed forms: M3 = 2π Kt ΔLk / L, G = M3² L/(2Kt) − F L (tolerance: a few roundings)
    let m3_exact = 2.0 * PI * 411.0 * 10.0 / 1430.0;
    assert!((m3 / m3_exact - 1.0).abs() < 1e-14, "{m3} vs {m3_exact}");
    assert!((g / (m3_exact * m3_exact * 1430.0 / (2.0 * 411.0) - 3.0 * 1430.0) - 1.0).abs() < 1e-13);
    assert!(straight::state(&m, limit * 1.001).is_err());
    assert!(glued::loop_state(&m, 0.9).unwrap_err().to_string().contains("turns"));
    assert!(glued::loop_state(&m, limit * 1.001).is_err());
    let s = glued::loop_state(&m, 10.0).unwrap();
    assert!(s.residual < 1e-12 && s.b > 0.0 && s.b < 2.0);
    // A rod short against its twist stiffness (L̃ = 69.8 < 2kt = 100: Kt = 50 Kb): the loop's link
    // b·L̃/(2π·kt) + W_loop(b) falls with b, from 1 to L̃/(π·kt) = 0.444, so the state exists below ΔLk = 1.
    // Its b equals the root of that long-rod link equation (bisection here) up to the finite-length correction
    // z3 − 1 ≈ 16(1 − z1)e^{−βL̃}: below round-off at b = 0.50 (β = 1.0; bound 1e-10), 1.3e-7 at b = 1.93
    // (β = 0.27; bound 1e-6).
    let stiff = Model::elastic(
        Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 10250.0 },
        1.0,
    )
    .unwrap();
    let (lt, kt) = (1000.0 / 205.0f64.sqrt(), 50.0);
    let link = |b: f64| b * lt / (2.0 * PI * kt) + (0.5 * b).acos() * 2.0 / PI;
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
        let s = glued::loop_state(&stiff, dlk).unwrap();
        assert!((s.b / lo - 1.0).abs() < tol, "ΔLk = {dlk}: b = {} vs {lo}", s.b);
    }
    assert!(glued::loop_state(&stiff, 1.01).is_err());
    assert!(glued::loop_state(&stiff, 0.44).is_err());
}

/// The cut of the homoclinic loop at b on the FIRST tangency root, as a function of b: a dual number in b
/// carried through the root s1(b) by implicit differentiation (ds1/db = −T_b/T_s from dual partials of eq 13),
/// so every derived quantity carries its exact derivative along the family.
fn cut_along_first_root(b: f64) -> (Cut<num_dual::Dual64>, num_dual::Dual64) {
    use num_dual::Dual64;
    let ell = glued::ELL_HOMOCLINIC; // z3 − 1 = e^−700: its effect is far below round-off
    let s1 = glued::first_tangency_root(b, ell).unwrap();
    let tb = Cut::new(Dual64::new(b, 1.0), Dual64::from(ell), Dual64::from(s1)).unwrap().tangency().eps;
    let ts = Cut::new(Dual64::from(b), Dual64::from(ell), Dual64::new(s1, 1.0)).unwrap().tangency().eps;
    let s = Dual64::new(s1, -tb / ts);
    (Cut::new(Dual64::new(b, 1.0), Dual64::from(ell), s).unwrap(), s)
}

#[test]
fn free_energy_falls_along_the_first_tangency_root() {
    // Why the minimum of G never lies on the FIRST tangency root (the outer lobe, s1 < s1*) with m > 0, so
    // never on eq 25 there (docs/model.md §3, "G along the family"). The argument holds on the first root only:
    // past the fold, on the second root, h′ changes sign and G has interior minima with m > 0
    // (past_the_link_the_loop_holds_with_a_cut_the_minimum_is_on_the_second_root). Long-rod limit, units λ, F·λ:
    // at fixed ΔLk the family is one curve in b, and with h(b) = (2r/sin2α)(1 + cos⁴α/(2r²)),
    // P(b) = 2πΔLk − bL̃/kt − 2πW(b) ≥ 0 (2π × the helices' writhe) and c = √(1 − b²/4),
    //     G(b) = 8c − L̃ + b²L̃/(2kt) + P·h,     dG/db = (h − b)(2/c − L̃/kt) + P·h′.
    // (i) h − b > 0 (the helix's Gibbs energy per length exceeds the straight rod's: Δ/F = (h − b)·sin2α/(2r))
    //     and h′ < 0 on the whole first root (b from 0.02 to 1.188, the fold is at 1.1886), so in the long-rod
    //     limit dG/db < 0 wherever L̃ > 2kt/c: on the first root G has no stationary point with m > 0 and falls
    //     to m = 0 or towards the fold.
    // (ii) the closed-form dG/db equals the exact derivative of the library's G (Model::total on the elastic
    //     model, over the state of glued::configuration) along the first root, to 1e-12 relative (both are
    //     exact: what remains is round-off in sums of O(L̃) ≈ 160 terms, ~1e-14 observed).
    use num_dual::DualNum;
    let (kt, mut worst_gap, mut worst_slope, mut worst_rel) =
        (431.0 / 205.0, f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let (_, s_fold) = glued::fold().unwrap();
    for b in (2..=118).map(|i| 0.01 * i as f64).chain([1.182, 1.184, 1.186, 1.188]) {
        let (c, s1) = cut_along_first_root(b);
        assert!(s1.re < s_fold, "b = {b}: s1 = {} is not on the first root (s1* = {s_fold})", s1.re);
        let (s2, co) = ((c.alpha * 2.0).sin(), c.alpha.cos());
        let h = c.r * 2.0 / s2 * (co * co * co * co / (c.r * c.r * 2.0) + 1.0);
        assert!(h.re - b > 0.0 && h.eps < 0.0, "b = {b}: h − b = {}, h′ = {}", h.re - b, h.eps);
        worst_gap = worst_gap.min(h.re - b);
        worst_slope = worst_slope.max(h.eps);
        for (f, l, dlk) in [(1.0, 1000.0, 6.5), (3.0, 1250.0, 14.0), (0.5, 1500.0, 7.5)] {
            let model = elastic(l, f);
            let lam = model.lambda_nm();
            let lt = l / lam;
            let p = -(c.end_loop.b() * lt / kt) - c.end_loop.writhe() * (2.0 * PI) + 2.0 * PI * dlk;
            let m = p / (c.alpha.sin() * (4.0 * PI));
            let l1 = -c.helix_length(m) * 2.0 + lt;
            let y = [c.end_loop.b(), num_dual::Dual64::from(glued::ELL_HOMOCLINIC), s1, m, l1];
            let (_, st) = glued::configuration(&model, y).unwrap();
            // G in units F·λ
            let dg = model.total(&st).unwrap().eps / (f * lam);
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
    let model = elastic(300.0, 0.05);
    let eq = glued::minimize(&model, 1.01, None, SqpOptions::default()).unwrap();
    let sh = assert_g_is_the_closed_form(&model, &eq, "F = 0.05, L = 300, ΔLk = 1.01");
    let eq25 = named(&eq.paper_closures, "pitch_angle_eq25");
    println!(
        "m = {:e}, b = {}, s1 = {} λ, KKT {:e}, λmin {:?}, eq 25 {eq25}, dG/dΔLk/2π {} vs M3 {}",
        eq.plectoneme_turns,
        sh.b,
        sh.s1_nm / model.lambda_nm(),
        eq.kkt_residual,
        eq.reduced_hessian_min_eigenvalue,
        eq.link_torque_pn_nm,
        eq.torque_pn_nm
    );
    assert!(eq.plectoneme_turns > 1e-5 && eq.kkt_residual <= 1e-9);
    assert!(eq.reduced_hessian_min_eigenvalue.is_some_and(|h| h > 0.0));
    assert!(eq25.abs() > 0.1);
    assert!(eq.link_torque_pn_nm > 2.0 * eq.torque_pn_nm);
}
