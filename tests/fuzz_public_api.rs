//! Arbitrary finite and non-finite inputs to the public API: the only outcomes are a value without NaN or a
//! typed error (no panic). 2,000 cases per property (each runs solvers; the suite stays fast).
mod common;
use common::any_f64;
use num_dual::Dual2_64;
use plectoneme::constructions::glued::{self, closures};
use plectoneme::constructions::{straight, GluedClosure};
use plectoneme::model::{Model, MorozNelson};
use plectoneme::numerics::SqpOptions;
use plectoneme::params::Dna;
use plectoneme::rod::EndLoop;
use proptest::prelude::*;

fn cfg() -> ProptestConfig {
    common::proptest_config(2_000)
}

/// Half arbitrary values ([`any_f64`]), half log-uniform over the range the model accepts for the quantity
/// ([`Model::new`]: Kb, Kt in [1e-3, 1e7] pN·nm², F in [1e-6, 1e4] pN, L in [1e-3, 1e9] nm). The model's ranges
/// are narrower than the old scene's (any finite positive value), so without the second half only ~0.4% of the
/// cases would reach the solvers; with it ~15% do, at every corner of the accepted ranges.
fn accepted_or_any(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![1 => any_f64(), 1 => (lo.ln()..hi.ln()).prop_map(f64::exp)]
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
    fn glued_solvers_return_values_or_typed_errors(
        l in accepted_or_any(1e-3, 1e9), kb in accepted_or_any(1e-3, 1e7), kt in accepted_or_any(1e-3, 1e7),
        f in accepted_or_any(1e-6, 1e4), dlk in any_f64()
    ) {
        let dna = Dna { length_nm: l, bend_modulus_pn_nm2: kb, twist_modulus_pn_nm2: kt };
        let at = format!("L={l} Kb={kb} Kt={kt} F={f} ΔLk={dlk}");
        if let Ok(model) = Model::elastic(dna, f) {
            for closure in [GluedClosure::Balance, GluedClosure::Variational] {
                // the Newton solve with the finite loop
                if let Ok(p) = closures::solve(&model, dlk, closure) {
                    prop_assert!(p.radius_nm.is_some_and(f64::is_finite) && p.plectoneme_turns.is_finite()
                        && p.extension_nm.is_finite(), "{closure:?} at {at}: {p:?}");
                    prop_assert!([p.torque_pn_nm, p.free_energy_pn_nm, p.slope_nm_per_turn].iter().all(|v| v.is_finite()),
                        "{closure:?} at {at}: {p:?}");
                }
                // the closed form on the long-rod helix (what the glued curves use)
                if let Ok(h) = closures::closure_helix(&model, closure) {
                    prop_assert!([h.b, h.s1_nm, h.torque_pn_nm, h.radius_nm, h.pitch_angle_rad].iter().all(|v| v.is_finite()),
                        "{closure:?} at {at}: {h:?}");
                    if let Ok(p) = closures::homoclinic(&model, &h, dlk) {
                        prop_assert!([p.extension_nm, p.free_energy_pn_nm, p.slope_nm_per_turn, p.torque_pn_nm]
                            .iter().all(|v| v.is_finite()) && p.radius_nm.is_some_and(f64::is_finite),
                            "{closure:?} at {at}: {p:?}");
                    }
                }
            }
            if let Ok(s) = glued::loop_state(&model, dlk) {
                prop_assert!(s.free_energy_pn_nm.is_finite() && s.extension_nm.is_finite(), "{at}: {s:?}");
            }
            if let Ok(s) = straight::state(&model, dlk) {
                prop_assert!([s.torque_pn_nm, s.free_energy_pn_nm, s.extension_nm, s.slope_nm_per_turn].iter().all(|v| v.is_finite()),
                    "{at}: {s:?}");
            }
        }
    }

    #[test]
    fn tails_return_values_or_typed_errors(kb in any_f64(), kt in any_f64(), kt_th in any_f64(), f in any_f64(), tau in any_f64()) {
        let m = MorozNelson { bend_modulus_pn_nm2: kb, twist_modulus_pn_nm2: kt, thermal_energy_pn_nm: kt_th };
        if let Ok(z) = m.extension_per_length(f, tau) {
            // non-physical moduli may give inf, never NaN
            prop_assert!(!z.is_nan());
        }
    }
}

proptest! {
    // glued::minimize runs an SQP (≈ 10–100 ms a case; ≈ 1 s where no sampled cut holds the link, the typed
    // error after the finer grid of Newton solves): fewer cases, over the physical ranges where it can work
    // (force 0.01–100 pN, length 10 nm–30 µm, Kt 30–10⁴ pN·nm², ΔLk −5…80; a negative ΔLk is the mirror image
    // of |ΔLk|) and over arbitrary values. Before an old review fix, 34 of 125 such scenes never returned (an
    // SVD of a NaN Jacobian).
    #![proptest_config(common::proptest_config(300))]

    #[test]
    fn glued_minimize_returns_a_minimum_or_a_typed_error(
        lf in -2.0f64..2.0, ll in 1.0f64..4.5, lkt in 1.5f64..4.0, dlk in -5.0f64..80.0,
        f in any_f64(), l in any_f64(), d in any_f64()
    ) {
        for (physical, force, length, kt, turns) in
            [(true, 10f64.powf(lf), 10f64.powf(ll), 10f64.powf(lkt), dlk), (false, f, l, 431.0, d)]
        {
            let dna = Dna { length_nm: length, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: kt };
            let at = format!("F={force} L={length} Kt={kt} ΔLk={turns}");
            if let Ok(model) = Model::elastic(dna, force) {
                match glued::minimize(&model, turns, None, SqpOptions::default()) {
                    Ok(eq) => {
                        let sh = glued::shape(&model, &eq);
                        prop_assert!(sh.is_ok(), "{at}: {sh:?}");
                        let sh = sh.unwrap();
                        let eq25 = eq.paper_closures.iter().find(|(n, _)| n == "pitch_angle_eq25").map(|r| r.1);
                        let v = [eq.free_energy_pn_nm, sh.b, eq.plectoneme_turns, eq.extension_nm,
                            eq.kkt_residual, eq.link_torque_pn_nm, eq.torque_pn_nm, eq.slope_nm_per_turn,
                            eq25.unwrap_or(f64::NAN)];
                        prop_assert!(v.iter().all(|x| x.is_finite()), "{v:?} at {at}");
                        prop_assert!(eq.plectoneme_turns >= 0.0 && eq.kkt_residual <= 1e-9
                            && eq.reduced_hessian_min_eigenvalue.is_some_and(|h| h > 0.0), "{at}: {eq:?}");
                    }
                    // over the physical ranges a failure is a branch that does not exist (Domain) or a solver that
                    // says it did not converge, never an internal failure (a start outside the bounds, a NaN)
                    Err(plectoneme::SolveError::Internal(m)) => {
                        prop_assert!(!physical, "internal failure at {at}: {m}")
                    }
                    Err(_) => {}
                }
            }
        }
    }
}
