//! Arbitrary finite and non-finite inputs to the public API: the only outcomes are a value without NaN or a
//! typed error (no panic). 2,000 cases per property (each runs solvers; the suite stays fast).
mod common;
use common::any_f64;
use num_dual::Dual2_64;
use plectoneme::params::Dna;
use plectoneme::plectoneme::glued::{solve, GluedMethod, GluedScene};
use plectoneme::plectoneme::{loop_state, straight_state};
use plectoneme::rod::EndLoop;
use plectoneme::thermal::MorozNelson;
use proptest::prelude::*;

fn cfg() -> ProptestConfig {
    common::proptest_config(2_000)
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn end_loop_never_panics_or_returns_nan(f in any_f64(), kb in any_f64(), m3 in any_f64(), z in any_f64(), s in any_f64()) {
        if let Ok(l) = EndLoop::new(f, kb, m3, z) {
            for v in [l.writhe(), l.extension_deficit_nm(), l.bending_energy_pn_nm(), l.lambda_nm(), l.z1()] {
                prop_assert!(!v.is_nan(), "NaN loop quantity for F={f} Kb={kb} M3={m3} z3-1={z}");
            }
            if let Ok(p) = l.position(s) {
                prop_assert!(p.iter().all(|v| !v.is_nan()), "NaN position at s={s}");
            }
            if let Ok(t) = l.tangent(s) {
                prop_assert!(t.iter().all(|v| !v.is_nan()));
            }
            let ld = EndLoop::new(Dual2_64::from(f), Dual2_64::from(kb), Dual2_64::from(m3), Dual2_64::from(z)).unwrap();
            if let Ok(p) = ld.position(Dual2_64::from_re(s).derivative()) {
                prop_assert!(p.iter().all(|v| !v.re.is_nan() && !v.v1.is_nan()), "NaN dual position at s={s}");
            }
        }
    }

    #[test]
    fn glued_solvers_return_values_or_typed_errors(l in any_f64(), kb in any_f64(), kt in any_f64(), f in any_f64(), dlk in any_f64()) {
        let dna = Dna { length_nm: l, bend_modulus_pn_nm2: kb, twist_modulus_pn_nm2: kt };
        if let Ok(scene) = GluedScene::new(dna, f, dlk) {
            for method in [GluedMethod::Balance, GluedMethod::Variational] {
                if let Ok(p) = solve(&scene, method) {
                    prop_assert!(p.radius_nm.is_finite() && p.turns.is_finite() && p.extension_nm.is_finite());
                }
            }
            if let Ok(s) = loop_state(&scene) {
                prop_assert!(s.free_energy_pn_nm.is_finite() && s.extension_nm.is_finite());
            }
            if let Ok((m3, g)) = straight_state(&scene) {
                prop_assert!(m3.is_finite() && g.is_finite());
            }
        }
    }

    #[test]
    fn tails_return_values_or_typed_errors(kb in any_f64(), kt in any_f64(), kt_th in any_f64(), f in any_f64(), tau in any_f64()) {
        let m = MorozNelson { kb_pn_nm2: kb, kt_pn_nm2: kt, kt_thermal_pn_nm: kt_th };
        if let Ok(z) = m.extension_per_length(f, tau) {
            // non-physical moduli may give inf, never NaN
            prop_assert!(!z.is_nan());
        }
    }
}

proptest! {
    // minimize_free_energy runs an SQP (≈ 1–15 ms a case): fewer cases, over the physical ranges where it can
    // work (force 0.01–100 pN, length 10 nm–30 µm, Kt 30–10⁴ pN·nm², ΔLk −5…80) and over arbitrary values.
    // Before the review fix, 34 of 125 such scenes never returned (an SVD of a NaN Jacobian).
    #![proptest_config(common::proptest_config(300))]

    #[test]
    fn minimize_free_energy_returns_a_minimum_or_a_typed_error(
        lf in -2.0f64..2.0, ll in 1.0f64..4.5, lkt in 1.5f64..4.0, dlk in -5.0f64..80.0,
        f in any_f64(), l in any_f64(), d in any_f64()
    ) {
        use plectoneme::energy::Terms;
        use plectoneme::solve::SqpOptions;
        for (physical, force, length, kt, turns) in
            [(true, 10f64.powf(lf), 10f64.powf(ll), 10f64.powf(lkt), dlk), (false, f, l, 431.0, d)]
        {
            let dna = Dna { length_nm: length, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: kt };
            if let Ok(scene) = GluedScene::new(dna, force, turns) {
                match plectoneme::minimize_free_energy(&scene, Terms::default(), SqpOptions::default()) {
                    Ok(eq) => {
                        let v = [eq.free_energy_pn_nm, eq.state.b, eq.state.turns, eq.state.extension_nm,
                            eq.kkt_residual, eq.link_torque_pn_nm, eq.pitch_angle_residual];
                        prop_assert!(v.iter().all(|x| x.is_finite()), "{v:?} at F={force} L={length} Kt={kt} ΔLk={turns}");
                        prop_assert!(eq.state.turns >= 0.0 && eq.kkt_residual <= 1e-9 && eq.reduced_hessian_min_eigenvalue > 0.0);
                    }
                    // over the physical ranges a failure is a branch that does not exist (Domain) or a solver that
                    // says it did not converge, never an internal failure (a start outside the bounds, a NaN)
                    Err(plectoneme::SolveError::Internal(m)) => {
                        prop_assert!(!physical, "internal failure at F={force} L={length} Kt={kt} ΔLk={turns}: {m}")
                    }
                    Err(_) => {}
                }
            }
        }
    }
}
