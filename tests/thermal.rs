//! The thermal model (coexistence construction, straight state, Marko's two-phase baseline) and its curves:
//! residuals at every equilibrium, limits with known closed forms, exact slopes against finite differences of
//! the solved curve, and failure reporting.
use plectoneme::curve::{compute, BucklingKind, Construction, Model, Scene};
use plectoneme::params::{Conditions, Dna};
use plectoneme::plectoneme::coexistence::{
    coexistence_phase, minimize_coexistence, straight_state, Start, ThermalScene, ThermalTerms,
};
use plectoneme::plectoneme::glued::{self, GluedMethod, GluedScene};
use plectoneme::plectoneme::marko;
use plectoneme::solve::SqpOptions;
use std::f64::consts::PI;

fn scene(dna: Dna, f: f64, construction: Construction) -> Scene {
    let model = Model { construction, ..Model::default() };
    Scene::new(dna, Conditions { force_pn: f, ..Conditions::default() }, model, SqpOptions::default())
        .unwrap()
}

fn fig4_dna() -> Dna {
    Dna { length_nm: 1250.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 }
}

#[test]
fn every_equilibrium_of_a_coexistence_curve_satisfies_its_equations() {
    // KKT ≤ 1e-9 (issue's bound; the solver's tolerance is 1e-11); the Euler–Lagrange residuals, each coded from
    // its closed form, ≤ 1e-8 scaled; the reduced Hessian positive definite (a minimum).
    for f in [1.0, 2.0, 3.0] {
        let sc = scene(fig4_dna(), f, Construction::Coexistence);
        let turns: Vec<f64> = (1..=60).map(|i| i as f64 * 0.5).collect();
        let c = compute(&sc, &turns, &mut |_| {});
        assert!(c.failed.is_empty(), "F = {f}: {:?}", c.failed);
        let plect: Vec<_> = c.points.iter().filter(|p| p.radius_nm.is_some()).collect();
        assert!(plect.len() > 10, "F = {f}: {} plectonemic points", plect.len());
        for p in plect {
            for (name, v) in &p.residuals {
                match name.as_str() {
                    "kkt" => assert!(*v <= 1e-9, "F = {f}, n = {}: kkt {v}", p.turns),
                    "reduced_hessian_min_eigenvalue" => assert!(*v > 0.0, "F = {f}, n = {}: {v}", p.turns),
                    _ => assert!(v.abs() <= 1e-8, "F = {f}, n = {}: {name} = {v}", p.turns),
                }
            }
        }
        assert!(c.buckling.is_some(), "F = {f}");
    }
}

#[test]
fn multiplier_is_the_torque() {
    // dG/dΔLk from the link constraint's multiplier equals 2πτ (envelope theorem + torque equality); both exact,
    // so agreement to 1e-9 relative (a few roundings through the KKT solve).
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    for n in [18.0, 22.0, 35.0] {
        let e = minimize_coexistence(&sc, n, Start::Cold, SqpOptions::default()).unwrap();
        let want = 2.0 * PI * e.torque_pn_nm;
        assert!(
            (e.free_energy_per_turn_pn_nm / want - 1.0).abs() < 1e-9,
            "{} vs {want}",
            e.free_energy_per_turn_pn_nm
        );
    }
}

#[test]
fn slopes_from_implicit_differentiation_match_finite_differences_of_the_solved_curve() {
    // Central difference with h = 1e-3 turns: the truncation error is O(h²·z‴) ≈ 1e-7 relative at most here and
    // the rounding error ~1e-13/h·ext/slope ≈ 1e-8; the issue's bound 1e-6 relative holds with margin.
    let h = 1e-3;
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    let ph = coexistence_phase(&sc).unwrap();
    for n in [18.0, 22.0, 30.0] {
        let ext = |x: f64| {
            minimize_coexistence(&sc, x, Start::Phase(ph), SqpOptions::default()).unwrap().extension_nm
        };
        let e = minimize_coexistence(&sc, n, Start::Phase(ph), SqpOptions::default()).unwrap();
        let fd = (ext(n + h) - ext(n - h)) / (2.0 * h);
        assert!(
            (e.slope_nm_per_turn / fd - 1.0).abs() < 1e-6,
            "coexistence n = {n}: {} vs {fd}",
            e.slope_nm_per_turn
        );
        let s = straight_state(&sc, n).unwrap();
        let fd = (straight_state(&sc, n + h).unwrap().extension_nm
            - straight_state(&sc, n - h).unwrap().extension_nm)
            / (2.0 * h);
        assert!(
            (s.slope_nm_per_turn / fd - 1.0).abs() < 1e-6,
            "straight n = {n}: {} vs {fd}",
            s.slope_nm_per_turn
        );
    }
    // the glued (zero-temperature) plectoneme, through its Newton system's Jacobian
    let dna = Dna::default();
    for n in [16.0, 22.0] {
        let ext =
            |x: f64| glued::solve(&GluedScene::new(dna, 3.0, x).unwrap(), GluedMethod::Variational).unwrap();
        let gs = GluedScene::new(dna, 3.0, n).unwrap();
        let slope = glued::slope_nm_per_turn(&gs, &ext(n)).unwrap();
        let fd = (ext(n + h).extension_nm - ext(n - h).extension_nm) / (2.0 * h);
        assert!((slope / fd - 1.0).abs() < 1e-6, "glued n = {n}: {slope} vs {fd}");
    }
}

#[test]
fn without_fluctuations_the_straight_state_is_the_elastic_rod() {
    // tails off: τ = 2πKt·ΔLk/L and G = τ²L/(2Kt) − F·L, the zero-temperature straight state of the glued
    // module (independent code); both closed forms, 1e-12 relative.
    let terms = ThermalTerms { tails: false, entropy: false, electrostatics: false, end_loop: false };
    let dna = Dna::default();
    let sc = ThermalScene::new(dna, Conditions::default(), terms, 1.0).unwrap();
    for n in [1.0, 10.0, 25.0] {
        let s = straight_state(&sc, n).unwrap();
        let (m3, g) = glued::straight_state(&GluedScene::new(dna, 3.0, n).unwrap()).unwrap();
        assert!((s.torque_pn_nm / m3 - 1.0).abs() < 1e-12, "{} vs {m3}", s.torque_pn_nm);
        assert!((s.free_energy_pn_nm / g - 1.0).abs() < 1e-12, "{} vs {g}", s.free_energy_pn_nm);
        assert_eq!(s.extension_nm, dna.length_nm);
    }
}

#[test]
fn glued_construction_without_thermal_terms_is_the_elastic_glued_plectoneme() {
    // With tails, entropy and electrostatics off, the glued construction (homoclinic loop, eq 13 + eq 24) is the
    // zero-temperature variational glued plectoneme of the previous issue (finite loop, five equations by Newton):
    // the finite loop differs from the homoclinic one by ~e^(−L/λ) ≈ 1e-80, so the issue's bound 1e-10 relative
    // holds with margin, in r, α, m, torque, extension, G and the slope.
    let dna = Dna::default();
    let model = Model {
        construction: Construction::Glued,
        terms: ThermalTerms { tails: false, entropy: false, electrostatics: false, end_loop: true },
        ..Model::default()
    };
    let sc = Scene::new(dna, Conditions::default(), model, SqpOptions::default()).unwrap();
    for n in [16.0, 20.0, 24.0] {
        let c = compute(&sc, &[n], &mut |_| {});
        let p = c.points.iter().find(|p| p.radius_nm.is_some()).expect("glued point");
        let gs = GluedScene::new(dna, 3.0, n).unwrap();
        let g = glued::solve(&gs, GluedMethod::Variational).unwrap();
        let gg = g.free_energy_pn_nm(&gs, plectoneme::energy::Terms::default()).unwrap();
        let slope = glued::slope_nm_per_turn(&gs, &g).unwrap();
        for (name, a, b) in [
            ("r", p.radius_nm.unwrap(), g.radius_nm),
            ("α", p.pitch_angle_deg.unwrap(), g.pitch_angle_rad.to_degrees()),
            ("m", p.plectoneme_turns, g.turns),
            ("τ", p.torque_pn_nm, g.torque_pn_nm),
            ("extension", p.extension_nm, g.extension_nm),
            ("G", p.free_energy_pn_nm, gg),
            ("slope", p.slope_nm_per_turn, slope),
        ] {
            assert!((a / b - 1.0).abs() < 1e-10, "n = {n}, {name}: {a} vs {b}");
        }
        let s = c.points.iter().find(|p| p.radius_nm.is_none()).expect("straight point");
        assert_eq!(s.extension_nm, dna.length_nm);
    }
}

#[test]
fn glued_thermal_state_satisfies_its_equations() {
    // eq 13, the corrected eq 24 with entropy and electrostatics (closed-form α-derivatives), and the link, at
    // every glued point of a thermal curve: ≤ 1e-12 (Newton to 1e-13; link solved linearly).
    let sc = scene(Dna::default(), 3.0, Construction::Glued);
    let turns: Vec<f64> = (1..=80).map(|i| i as f64 * 0.5).collect();
    let c = compute(&sc, &turns, &mut |_| {});
    assert!(c.failed.is_empty(), "{:?}", c.failed);
    let pts: Vec<_> = c.points.iter().filter(|p| p.radius_nm.is_some()).collect();
    assert!(pts.len() > 10);
    for p in pts {
        for (name, v) in &p.residuals {
            assert!(v.abs() <= 1e-12 * p.turns.max(1.0), "n = {}: {name} = {v}", p.turns);
        }
    }
    // the glued helix never beats the tails per length (Δ > 0), so with fluctuating tails (whose straight branch
    // has no stability limit) the glued branch is never the lower-G state: no buckling point in 0–40 turns
    assert!(c.buckling.is_none(), "{:?}", c.buckling);
    assert!(c.points.iter().filter(|p| p.radius_nm.is_some()).all(|p| !p.stable));
}

#[test]
fn mirror_image_for_negative_turns() {
    // no twist–stretch coupling: −ΔLk gives the same extension and G, the opposite torque (1e-12: same
    // arithmetic up to signs).
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    let a = minimize_coexistence(&sc, 20.0, Start::Cold, SqpOptions::default()).unwrap();
    let b = minimize_coexistence(&sc, -20.0, Start::Cold, SqpOptions::default()).unwrap();
    assert!((a.extension_nm - b.extension_nm).abs() < 1e-9);
    assert!((a.torque_pn_nm + b.torque_pn_nm).abs() < 1e-12 * a.torque_pn_nm.abs());
    assert!((a.slope_nm_per_turn + b.slope_nm_per_turn).abs() < 1e-9 * a.slope_nm_per_turn.abs());
    let (s, t) = (straight_state(&sc, 5.0).unwrap(), straight_state(&sc, -5.0).unwrap());
    assert_eq!(s.extension_nm, t.extension_nm);
    assert_eq!(s.torque_pn_nm, -t.torque_pn_nm);
}

#[test]
fn coexistence_slope_and_plateau_do_not_depend_on_length_or_turns() {
    // At coexistence the torque is τ* for every ΔLk and the slope −2πζ/(ω_hel − ω_tails) involves no L: with the
    // end loop's cost independent of Lp, both are the same for L = 1000…5000 nm and along the branch, to the
    // solver's accuracy (1e-9 relative).
    let mut slopes = Vec::new();
    for l in [1000.0, 1430.0, 5000.0] {
        let dna = Dna { length_nm: l, ..Dna::default() };
        let sc = ThermalScene::new(dna, Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
        for n in [l / 1430.0 * 20.0, l / 1430.0 * 30.0] {
            let e = minimize_coexistence(&sc, n, Start::Cold, SqpOptions::default()).unwrap();
            slopes.push((e.slope_nm_per_turn, e.torque_pn_nm));
        }
    }
    for w in slopes.windows(2) {
        assert!((w[0].0 / w[1].0 - 1.0).abs() < 1e-9, "{slopes:?}");
        assert!((w[0].1 / w[1].1 - 1.0).abs() < 1e-9, "{slopes:?}");
    }
}

#[test]
fn marko_slope_is_independent_of_length_and_of_where_the_turns_start() {
    // the two-phase slope −2πζ/(ω_p − ω_s) in closed form: identical for every L and ΔLk on the plateau (1e-12).
    let mut s0 = None;
    for l in [500.0, 1430.0, 20000.0] {
        let dna = Dna { length_nm: l, ..Dna::default() };
        let sc = ThermalScene::new(dna, Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
        let p = marko::plateau(&sc, 24.0).unwrap();
        let n0 = l * p.stretched_link_density / (2.0 * PI);
        let n1 = l * p.plectoneme_link_density / (2.0 * PI);
        let h = 1e-3 * (n1 - n0);
        let z = |n: f64| marko::state(&sc, &p, 24.0, n).unwrap();
        for n in [n0 + 0.1 * (n1 - n0), n0 + 0.7 * (n1 - n0)] {
            let st = z(n);
            let fd = (z(n + h).extension_nm - z(n - h).extension_nm) / (2.0 * h);
            // the extension is linear on the plateau: the central difference is exact up to rounding (1e-9)
            assert!((st.slope_nm_per_turn / fd - 1.0).abs() < 1e-9);
            let s = *s0.get_or_insert(st.slope_nm_per_turn);
            assert!((st.slope_nm_per_turn / s - 1.0).abs() < 1e-12, "L = {l}");
        }
        // the plateau torque: the phases' Gibbs energies are equal, g(τ*) = −τ*²/(2kT·P)
        let kp = sc.derived.kt_pn_nm * 24.0;
        let g = sc.tails_gibbs(p.torque_pn_nm).unwrap();
        assert!((g + p.torque_pn_nm.powi(2) / (2.0 * kp)).abs() < 1e-12 * g.abs());
    }
}

#[test]
fn buckling_is_where_the_free_energies_cross_with_a_jump() {
    // The buckling point found by Newton on ΔG: G_straight = G_plectoneme there (1e-9 relative), and the
    // reported jumps are the branches' differences (the plectonemic branch is shorter and softer in torque).
    let sc = scene(Dna::default(), 3.0, Construction::Coexistence);
    let turns: Vec<f64> = (0..=120).map(|i| i as f64 * 0.25).collect();
    let c = compute(&sc, &turns, &mut |_| {});
    let b = c.buckling.expect("buckling");
    assert_eq!(b.kind, BucklingKind::FreeEnergyCrossing);
    let s = straight_state(&sc.thermal, b.turns).unwrap();
    let p = minimize_coexistence(&sc.thermal, b.turns, Start::Cold, SqpOptions::default()).unwrap();
    assert!((s.free_energy_pn_nm / p.free_energy_pn_nm - 1.0).abs() < 1e-9);
    assert!((b.extension_jump_nm - (s.extension_nm - p.extension_nm)).abs() < 1e-9 * s.extension_nm);
    assert!(b.extension_jump_nm > 0.0 && b.torque_jump_pn_nm > 0.0);
    // metastability: the plectonemic branch exists below the buckling point, the straight one above
    let (plo, _) = c.plectoneme_range.unwrap();
    let (_, shi) = c.straight_range.unwrap();
    assert!(plo < b.turns && shi > b.turns);
    // the metastable ranges sit on either side of the buckling point
    let (_, pm) = c.plectoneme_metastable.expect("plectoneme metastable below buckling");
    let (sm, _) = c.straight_metastable.expect("straight metastable above buckling");
    assert!(pm < b.turns && b.turns < sm, "{pm} {} {sm}", b.turns);
    // stability flags switch at the buckling point
    for q in &c.points {
        if q.radius_nm.is_some() && q.turns > b.turns + 1e-9 {
            assert!(q.stable, "n = {}", q.turns);
        }
    }
}

#[test]
fn a_solver_that_does_not_converge_says_so_with_its_residual() {
    // a start far from the minimum (τ at half the plateau, r = 3λ) and one SQP iteration: a typed
    // NotConverged error with finite residuals, never a result. (The curve's reporting of such failures is
    // tested in src/curve.rs.)
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    let e = minimize_coexistence(
        &sc,
        20.0,
        Start::Warm([0.5, 0.3, 1.1, 0.9, 0.5]),
        SqpOptions { tolerance: 1e-12, max_iterations: 1 },
    );
    match e {
        Err(plectoneme::SolveError::NotConverged {
            iterations, kkt_residual, constraint_residual, ..
        }) => {
            assert_eq!(iterations, 1);
            assert!(kkt_residual.is_finite() && constraint_residual.is_finite());
            assert!(kkt_residual > 1e-12 || constraint_residual > 1e-12);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_term_the_scene_does_not_list_is_not_evaluated() {
    // switching the entropy off removes it from the reported terms (it is never evaluated) and changes the
    // equilibrium; the remaining terms still sum to G (1e-12 relative).
    let terms = ThermalTerms { entropy: false, ..ThermalTerms::default() };
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), terms, 1.0).unwrap();
    let e = minimize_coexistence(&sc, 25.0, Start::Cold, SqpOptions::default()).unwrap();
    assert!(e.terms.iter().all(|(n, _)| n != "helix_entropy"));
    let sum: f64 = e.terms.iter().map(|(_, v)| v).sum();
    assert!((sum / e.free_energy_pn_nm - 1.0).abs() < 1e-12);
    let full =
        ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    let f = minimize_coexistence(&full, 25.0, Start::Cold, SqpOptions::default()).unwrap();
    assert!(f.terms.iter().any(|(n, _)| n == "helix_entropy"));
    assert!((f.radius_nm - e.radius_nm).abs() > 1e-6);
}

#[test]
fn zero_temperature_limit_of_the_tails_term() {
    // As kT → 0 (T is bounded below by 250 K in Conditions, so the limit is taken on MorozNelson directly):
    // fixed-link free energy → −F + τ²/(2Kt), extension → 1, link density → τ/Kt; deviations O(kT) ≈ 1e-10 at
    // kT = 1e-10 pN·nm.
    let m = plectoneme::thermal::MorozNelson { kb_pn_nm2: 175.0, kt_pn_nm2: 411.0, kt_thermal_pn_nm: 1e-10 };
    let (f, tau) = (3.0, 20.0);
    let fl = m.fixed_link_free_energy_per_length(f, tau).unwrap();
    assert!((fl - (-f + tau * tau / (2.0 * 411.0))).abs() < 1e-9);
    assert!((m.extension_per_length_of(f, tau).unwrap() - 1.0).abs() < 1e-9);
    assert!((m.link_density_of(f, tau).unwrap() * 411.0 / tau - 1.0).abs() < 1e-9);
}

#[test]
fn helix_gradients_in_closed_form_match_dual_derivatives() {
    // the hand-written ∂/∂r and ∂/∂α of the entropy and electrostatics (used by the Euler–Lagrange residuals)
    // against num-dual's exact derivatives of the energies: 1e-12 relative (a few roundings of K1 vs K0's dual).
    use num_dual::gradient;
    let sc = ThermalScene::new(Dna::default(), Conditions::default(), ThermalTerms::default(), 1.0).unwrap();
    for (r, a) in [(1.2, 0.3), (2.0, 1.1), (5.0, 0.7), (30.0, 1.5)] {
        let x = nalgebra::SVector::from([r, a]);
        let (_, ge) = gradient(|v| sc.helix.entropy(v[0], v[1]), &x).unwrap();
        let (_, gl) = gradient(|v| sc.helix.electrostatics(v[0], v[1]), &x).unwrap();
        let (er, ea) = sc.helix.entropy_gradient(r, a).unwrap();
        let (lr, la) = sc.helix.electrostatics_gradient(r, a).unwrap();
        for (got, want) in [(er, ge[0]), (ea, ge[1]), (lr, gl[0]), (la, gl[1])] {
            assert!((got - want).abs() <= 1e-12 * want.abs(), "r = {r}, α = {a}: {got} vs {want}");
        }
    }
}

#[test]
fn straight_state_torque_agrees_with_the_moroz_nelson_high_force_form() {
    // The paper's eq 26, τ = 2πΔLk/(L/Kt + L·kT/(4Kb√(KbF))), is the large-K form of ω = τ(1/Kt + 1/(4Kb·K_s)) with
    // K_s → K0 = √(KbF)/kT. With ε = (τ²/4 + kT²/32)/(KbF), 1/K_s = (1/K0)(1 + ε/2 + O(ε²)), so the exact torque is
    // lower by the fraction (ε/2)·q, q = (1/(4KbK0))/(1/Kt + 1/(4KbK0)), up to O(ε²): check that coefficient to
    // 10 % at F = 5, 20 pN.
    for f in [5.0, 20.0] {
        let sc = ThermalScene::new(
            Dna::default(),
            Conditions { force_pn: f, ..Conditions::default() },
            ThermalTerms::default(),
            1.0,
        )
        .unwrap();
        let (kb, kt, l) = (175.0, 411.0, 1430.0);
        let kth = sc.derived.kt_pn_nm;
        let n = 10.0;
        let tau = straight_state(&sc, n).unwrap().torque_pn_nm;
        let tau26 = 2.0 * PI * n / (l / kt + l * kth / (4.0 * kb * (kb * f).sqrt()));
        let k0 = (kb * f).sqrt() / kth;
        let eps = (tau * tau / 4.0 + kth * kth / 32.0) / (kb * f);
        let q = (1.0 / (4.0 * kb * k0)) / (1.0 / kt + 1.0 / (4.0 * kb * k0));
        let want = -(eps / 2.0) * q;
        let got = tau / tau26 - 1.0;
        assert!((got / want - 1.0).abs() < 0.1, "F = {f}: {got} vs {want}");
    }
}

#[test]
fn glued_family_under_the_same_free_energy_has_no_plectonemic_minimum() {
    // Δ(b) = g_hel(glued r, α) − g_tails > 0 for every b with a cut, at every force, with and without the
    // thermal terms: the elastic minimum over b is Δ/F = 0.3328 (dimensionless, the same for all F); the minimizer
    // therefore reports a typed error rather than a glued equilibrium.
    use plectoneme::plectoneme::glued_thermal::{gibbs_difference, minimize_glued};
    for f in [0.5, 1.0, 3.0, 10.0] {
        for terms in [
            ThermalTerms::default(),
            ThermalTerms { tails: false, entropy: false, electrostatics: false, end_loop: true },
        ] {
            let sc = ThermalScene::new(
                Dna::default(),
                Conditions { force_pn: f, ..Conditions::default() },
                terms,
                1.0,
            )
            .unwrap();
            let min = (1..=115)
                .filter_map(|i| gibbs_difference(&sc, 0.02 + 0.01 * i as f64).ok().map(|d| d.0 / f))
                .fold(f64::INFINITY, f64::min);
            assert!(min > 0.33, "F = {f}, tails {}: min Δ/F = {min}", terms.tails);
            match minimize_glued(&sc, 20.0) {
                Err(plectoneme::SolveError::Domain(e)) => {
                    assert_eq!(e.argument, "gibbs_difference_over_force")
                }
                other => panic!("{other:?}"),
            }
        }
    }
}

#[test]
fn without_the_end_loop_the_transition_is_continuous() {
    // no nucleation cost: the plectonemic branch starts (Lp → 0) exactly where the straight state reaches the
    // plateau torque, ΔLk = L·ω(τ*)/2π, and the branches meet there (jumps → 0; the onset is taken 1e-6 relative
    // inside the branch, so the extension jump is at most 1e-6·L·ζ-scale: below 1e-2 nm).
    let model = Model {
        construction: Construction::Coexistence,
        terms: ThermalTerms { end_loop: false, ..ThermalTerms::default() },
        ..Model::default()
    };
    let sc = Scene::new(Dna::default(), Conditions::default(), model, SqpOptions::default()).unwrap();
    let turns: Vec<f64> = (0..=160).map(|i| i as f64 * 0.25).collect();
    let c = compute(&sc, &turns, &mut |_| {});
    let b = c.buckling.expect("onset");
    assert_eq!(b.kind, BucklingKind::Continuous);
    let ph = coexistence_phase(&sc.thermal).unwrap();
    let n0 = sc.thermal.dna.length_nm * sc.thermal.tails_link_density(ph.torque_pn_nm).unwrap() / (2.0 * PI);
    assert!((b.turns / n0 - 1.0).abs() < 2e-6, "{} vs {n0}", b.turns);
    assert!(b.extension_jump_nm.abs() < 1e-2 && b.torque_jump_pn_nm.abs() < 1e-3, "{b:?}");
}

#[test]
fn a_sweep_of_negative_turns_finds_the_mirrored_transition() {
    // no twist–stretch coupling: the negative sweep's buckling is the positive one's mirror image (turns, torques
    // and slope change sign, jumps in extension do not), for each construction with a transition; same
    // arithmetic up to signs, so 1e-9 relative (the Newton's path may differ by rounding).
    for construction in [Construction::Coexistence, Construction::Marko2007] {
        let sc = scene(Dna::default(), 3.0, construction);
        let pos: Vec<f64> = (0..=120).map(|i| i as f64 * 0.25).collect();
        let neg: Vec<f64> = pos.iter().map(|t| -t).collect();
        let (a, b) = (compute(&sc, &pos, &mut |_| {}), compute(&sc, &neg, &mut |_| {}));
        let (a, b) = (a.buckling.expect("positive"), b.buckling.expect("negative"));
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1.0);
        assert!(close(a.turns, -b.turns), "{construction:?}: {a:?} {b:?}");
        assert!(close(a.extension_jump_nm, b.extension_jump_nm), "{construction:?}");
        assert!(close(a.torque_plateau_pn_nm, -b.torque_plateau_pn_nm), "{construction:?}");
        assert!(close(a.slope_nm_per_turn, -b.slope_nm_per_turn), "{construction:?}");
        assert_eq!(a.kind, b.kind);
    }
}

#[test]
fn the_coexistence_branch_ends_where_its_torque_meets_the_tails_limit_or_its_radius_the_hard_core() {
    // The plectoneme phase exists in a window of force and salt (docs/model.md §5, "Where the coexistence
    // construction has a plectoneme"). Its two edges have different causes, checked here from the boundary the
    // solver itself finds (bisection on the phase's existence to 1e-6 relative, not a tabulated value):
    // * low salt: the minimum over τ of Δ(τ) = g_hel − g_tails touches 0 just below the tails' maximum torque
    //   τ_max (Δ is flat there, its minimum near 0.9999·τ_max), so just inside the edge the plateau torque τ*
    //   sits within ~√(distance) of it: observed τ*/τ_max = 0.9996, bound 0.99;
    // * high force: the helix radius falls onto the hard core r = 1 nm, linearly in the distance to the edge:
    //   observed r* − 1 nm = 4e-7 nm at 1e-6 relative, bound 1e-5 nm.
    let sc = |f: f64, c: f64| {
        ThermalScene::new(
            Dna { length_nm: 1430.0, bend_modulus_pn_nm2: 175.0, twist_modulus_pn_nm2: 411.0 },
            Conditions { force_pn: f, salt_molar: c, ..Conditions::default() },
            ThermalTerms::default(),
            1.0,
        )
        .unwrap()
    };
    let edge = |mut inside: f64, mut outside: f64, at: &dyn Fn(f64) -> ThermalScene| {
        for _ in 0..60 {
            let m = (inside * outside).sqrt();
            if coexistence_phase(&at(m)).is_ok() {
                inside = m
            } else {
                outside = m
            }
            if (inside / outside - 1.0).abs() < 1e-6 {
                break;
            }
        }
        (inside, coexistence_phase(&at(inside)).unwrap(), coexistence_phase(&at(outside)).unwrap_err())
    };
    // salt edge at 3 pN (between 1 mM, no branch, and 0.14 M)
    let (c, ph, err) = edge(0.14, 0.001, &|c| sc(3.0, c));
    let tmax = sc(3.0, c).max_torque_pn_nm();
    println!("salt edge at 3 pN: {c:.5} M, τ*/τ_max = {:.5}; outside: {err}", ph.torque_pn_nm / tmax);
    assert!(ph.torque_pn_nm / tmax > 0.99 && c > 0.001 && c < 0.14);
    assert!(err.to_string().contains("maximum torque"), "{err}");
    // force edge at 0.14 M (between 3 pN and 100 pN, no branch)
    let (f, ph, err) = edge(3.0, 100.0, &|f| sc(f, 0.14));
    println!("force edge at 0.14 M: {f:.4} pN, r* − 1 nm = {:.2e} nm; outside: {err}", ph.radius_nm - 1.0);
    assert!(ph.radius_nm - 1.0 < 1e-5 && f > 3.0 && f < 100.0);
    assert!(err.to_string().contains("hard-core"), "{err}");
}
