//! The paper's closures of the glued construction, kept for comparison with the minimum of G
//! ([`super::minimize`]):
//!
//! * balance (corrected eq 17): |b − τ|·√(R(s1)² + τ²) = 1, R(s1)² = X² + Y² (the loop's curvature at the cut),
//!   τ the helix's Frenet torsion ([`Cut::balance_residual`]);
//! * variational (corrected eq 25): −(2/r)cos³α sin α + χ·b·cos 2α + M_ω sin α = 0 ([`Cut::pitch_residual`]),
//!   and with the thermal terms eq 24: the same plus r̃·λ²/Kb·∂(f_ent + f_el)/∂α, the α-derivative of the
//!   model's helix terms beyond bending by num-dual.
//!
//! Each fixes the cut (b, s1) of the long-rod (homoclinic) loop independently of ΔLk ([`closure_helix`]); the
//! link then fixes the plectoneme's length. [`solve`] solves the five equations [eq 13, closure, link, length,
//! loop ends] with the finite loop by Newton (the exact Kirchhoff version); [`homoclinic`] takes the loop
//! homoclinic and the length from the link in closed form, which is what the curves of the glued construction
//! use (equal to [`solve`] up to e^{−βL/λ}).
use super::{configuration, constraints, long_rod_configuration, report, Cut, ELL_HOMOCLINIC, ELL_SCALE};
use crate::constructions::{coexistence, Construction, Equilibrium, GluedClosure};
use crate::error::{DomainError, SolveError};
use crate::model::{Electrostatics, Entropy, HelixBending, Model, State, Term};
use crate::numerics::newton;
use nalgebra::SVector;
use num_dual::{first_derivative, Dual, DualNum, DualSVec64};

/// The closure's equation at the cut, dimensionless (the thermal part of eq 24 included for the variational
/// closure when the model has entropy or electrostatics).
pub fn residual<D: DualNum<f64> + Copy>(
    model: &Model,
    closure: GluedClosure,
    cut: &Cut<D>,
) -> Result<D, SolveError> {
    residual_scaled(model, closure, cut, 1.0)
}

/// [`residual`] with the thermal part scaled by `t` ∈ [0, 1] (the continuation parameter of [`closure_helix`]).
fn residual_scaled<D: DualNum<f64> + Copy>(
    model: &Model,
    closure: GluedClosure,
    cut: &Cut<D>,
    t: f64,
) -> Result<D, SolveError> {
    match closure {
        GluedClosure::Balance => Ok(cut.balance_residual()),
        GluedClosure::Variational => {
            let mut res = cut.pitch_residual();
            if t != 0.0 && has_thermal_helix(model) {
                let lam = model.lambda_nm();
                let r = cut.r * lam;
                // ∂f/∂α of the helix's terms beyond bending (entropy, electrostatics), at zero twist moment
                let (_, da) = first_derivative(
                    |a: Dual<D, f64>| {
                        let s = State {
                            tails_length_nm: Dual::from_re(D::zero()),
                            torque_pn_nm: Dual::from_re(D::zero()),
                            plectoneme_length_nm: Dual::from_re(D::one()),
                            radius_nm: Dual::from_re(r),
                            pitch_angle_rad: a,
                            helix_torque_pn_nm: Dual::from_re(D::zero()),
                            end_loop: None,
                        };
                        Ok::<_, SolveError>(model.helix_free_energy_per_length(&s)? - HelixBending::value(model, &s)?)
                    },
                    cut.alpha,
                )?;
                res += cut.r * da * (t * lam * lam / model.dna.bend_modulus_pn_nm2);
            }
            Ok(res)
        }
        GluedClosure::FreeEnergy => Err(SolveError::Domain(DomainError::new(
            "glued::closures::residual",
            "glued_closure",
            0.0,
            "one of the paper's closures, \"variational\" or \"balance\" (the free-energy closure has no equation \
             at the cut)",
        ))),
    }
}

/// The name of a closure's equation in reports.
fn closure_name(model: &Model, closure: GluedClosure) -> &'static str {
    match closure {
        GluedClosure::Balance => "balance_eq17",
        _ if has_thermal_helix(model) => "pitch_angle_eq24",
        _ => "pitch_angle_eq25",
    }
}

pub(crate) fn has_thermal_helix(model: &Model) -> bool {
    Entropy::included(model) || Electrostatics::included(model)
}

/// The cut fixed by a closure on the long-rod (homoclinic) loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ClosureHelix {
    /// The closure.
    pub closure: GluedClosure,
    /// b = τ/√(KbF).
    pub b: f64,
    /// The cut s1 in nm.
    pub s1_nm: f64,
    /// Torque τ in pN·nm.
    pub torque_pn_nm: f64,
    /// Radius r in nm.
    pub radius_nm: f64,
    /// Pitch angle α in rad.
    pub pitch_angle_rad: f64,
}

/// Solve eq 13 and the closure for (b, s1) on the homoclinic loop by Newton with an exact Jacobian: at zero
/// temperature from b = 0.48 (balance) or 1.05 (variational) at the first tangency root; with thermal terms
/// (variational closure, eq 24) continued from the zero-temperature helix (t = 0) by switching them on, t → 1,
/// in steps that halve on failure (down to 1/1024). If the branch leaves the region where the cut exists
/// (b ≥ 1.18, or the tangency root is lost) before t = 1, there is no glued helix for this model: a typed error
/// says how far the continuation got.
pub fn closure_helix(model: &Model, closure: GluedClosure) -> Result<ClosureHelix, SolveError> {
    let b0 = match closure {
        GluedClosure::Balance => 0.48,
        _ => 1.05,
    };
    let solve_at = |t: f64, x0: SVector<f64, 2>| {
        let f = |v: SVector<DualSVec64<2>, 2>| -> Result<SVector<DualSVec64<2>, 2>, SolveError> {
            let cut = Cut::new(v[0], DualSVec64::<2>::from(ELL_HOMOCLINIC), v[1])?;
            Ok(SVector::from([cut.tangency(), residual_scaled(model, closure, &cut, t)?]))
        };
        newton(f, x0, 1e-13, 50).map(|r| r.x)
    };
    let mut x = solve_at(0.0, SVector::from([b0, super::first_tangency_root(b0, ELL_HOMOCLINIC)?]))?;
    let (mut t, mut dt) = (0.0f64, 0.25f64);
    if closure == GluedClosure::Variational && has_thermal_helix(model) {
        while t < 1.0 {
            let tn = (t + dt).min(1.0);
            match solve_at(tn, x) {
                Ok(xn) if xn[0] > 0.0 && xn[0] < 1.18 => {
                    x = xn;
                    t = tn;
                    dt = (dt * 2.0).min(0.5);
                }
                _ if dt > 1.0 / 1024.0 => dt *= 0.5,
                _ => return Err(SolveError::Domain(DomainError::new(
                    "glued::closure_helix",
                    "thermal_terms_fraction",
                    t,
                    "1: a cut helix solving eq 24 with the thermal terms fully on (here the glued branch \
                         leaves the region where the loop's cut exists, b < 1.18, before that)",
                ))),
            }
        }
    }
    let (b, s1) = (x[0], x[1]);
    if !(b > 0.0 && b < 1.18 && b * model.torque_unit_pn_nm() < model.max_torque_pn_nm()) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::closure_helix",
            "b",
            b,
            "(0, 1.18) and below the tails' maximum torque: a cut helix solving the closure",
        )));
    }
    let cut = Cut::new(b, ELL_HOMOCLINIC, s1)?;
    let lam = model.lambda_nm();
    Ok(ClosureHelix {
        closure,
        b,
        s1_nm: s1 * lam,
        torque_pn_nm: b * model.torque_unit_pn_nm(),
        radius_nm: cut.r * lam,
        pitch_angle_rad: cut.alpha,
    })
}

/// The residuals of the five glued equations at y = (b, ℓ/100, s1, m, L̃1/L̃): [eq 13, closure, link, length,
/// loop ends].
fn residuals<D: DualNum<f64> + Copy>(
    model: &Model,
    closure: GluedClosure,
    turns: f64,
    y: &SVector<D, 5>,
) -> Result<SVector<D, 5>, SolveError> {
    let lt = model.dna.length_nm / model.lambda_nm();
    let u = [y[0], y[1] * ELL_SCALE, y[2], y[3], y[4] * lt];
    let (cut, st) = configuration(model, u)?;
    let k = constraints(model, turns, &cut, &st, u[4])?;
    Ok(SVector::from([k[0], residual(model, closure, &cut)?, k[1], k[2], k[3]]))
}

/// Solve the glued plectoneme with a paper's closure at ΔLk with the finite loop: a start from the long-rod
/// closure helix ([`closure_helix`]) and the long-rod configuration of its cut, then Newton on all five equations with an
/// exact dual-number Jacobian; the slope by implicit differentiation of the five equations (the link residual
/// is the only one that depends on ΔLk, so dy/dΔLk = J⁻¹·e_link). No finite differences.
pub fn solve(model: &Model, turns: f64, closure: GluedClosure) -> Result<Equilibrium, SolveError> {
    let n = crate::constructions::nonzero_turns("glued::closures::solve", turns)?;
    let h = closure_helix(model, closure)?;
    let lam = model.lambda_nm();
    let lt = model.dna.length_nm / lam;
    let s1 = h.s1_nm / lam;
    let c = Cut::new(h.b, ELL_HOMOCLINIC, s1)?;
    let (m, l1, ell) = long_rod_configuration(model, n, &c, s1)?;
    if m.is_nan() || m <= 0.0 {
        return Err(SolveError::Domain(DomainError::new(
            "glued::closures::solve",
            "turns",
            turns,
            "above the link stored by the tails and the end loop alone (no plectoneme turns otherwise)",
        )));
    }
    if l1.is_nan() || l1 <= 2.0 * s1 + 2.0 {
        return Err(SolveError::Domain(DomainError::new(
            "glued::closures::solve",
            "length_nm",
            model.dna.length_nm,
            "long enough that the helices leave a loop: L1 = L − 2L2 > 2s1",
        )));
    }
    let y0 = SVector::from([h.b, ell / ELL_SCALE, s1, m, l1 / lt]);
    // outside the glued branch the long-rod start itself is not a valid configuration (a non-finite residual):
    // that is a branch that does not exist here, not a solver failure
    let f = |y: SVector<DualSVec64<5>, 5>| residuals(model, closure, n, &y);
    let (r0, j0) = num_dual::jacobian(f, &y0)?;
    if r0.iter().chain(j0.iter()).any(|v| !v.is_finite()) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::closures::solve",
            "turns",
            turns,
            "inside the glued branch (the long-rod start has non-finite residuals here)",
        )));
    }
    let rep = newton(f, y0, 1e-13, 60)?;
    let y = rep.x;
    let u = [y[0], y[1] * ELL_SCALE, y[2], y[3], y[4] * lt];
    let (cut, st) = configuration(model, u)?;
    let mut e = Equilibrium::observe(model, Construction::Glued, turns, &st, true)?
        .with_positive_extension("glued::closures::homoclinic")?;
    e.glued_closure = Some(closure);
    let (_, j) = num_dual::jacobian(f, &y)?;
    let dy = j
        .lu()
        .solve(&SVector::<f64, 5>::from([0.0, 0.0, 1.0, 0.0, 0.0]))
        .ok_or_else(|| SolveError::Internal("singular Jacobian in the glued slope".into()))?;
    // the extension and G along the closure's branch (dy/dΔLk), from one dual evaluation; a closure's state is not
    // a minimum of G, so dG/dΔLk is ∇G·dy, not a multiplier
    let (_, d) = num_dual::jacobian(
        |v: SVector<_, 5>| {
            let (_, st) = configuration(model, [v[0], v[1] * ELL_SCALE, v[2], v[3], v[4] * lt])?;
            Ok::<_, SolveError>(SVector::from([model.extension(&st)?, model.total(&st)?]))
        },
        &y,
    )?;
    let (dz, dg) = (d.row(0), d.row(1));
    e.slope_nm_per_turn = turns.signum() * dz.dot(&dy.transpose());
    e.link_torque_pn_nm = turns.signum() * dg.dot(&dy.transpose()) / (2.0 * std::f64::consts::PI);
    report(model, &mut e, &cut, u, true)?;
    e.closure_residuals.push((closure_name(model, closure).to_string(), residual(model, closure, &cut)?));
    e.constraint_residual = rep.residual;
    e.iterations = rep.iterations as u64;
    e.termination = format!("Newton on the five glued equations: ‖residual‖∞ = {:e}", rep.residual);
    e.x = y.iter().copied().collect();
    Ok(e)
}

/// The glued state at ΔLk on the closure helix `h` with the homoclinic loop and tails L − Lp: Lp from the link
/// (linear in Lp), G from the model's terms; its slope is −ζ·dLp/dΔLk with dLp/dΔLk = 1/(∂link/∂Lp), exact.
/// Outside the branch (Lp ∉ (0, L)) a typed error.
pub fn homoclinic(model: &Model, h: &ClosureHelix, turns: f64) -> Result<Equilibrium, SolveError> {
    let n = crate::constructions::nonzero_turns("glued::closures::homoclinic", turns)?;
    let q = |lp| SVector::from([h.torque_pn_nm, lp, h.radius_nm, h.pitch_angle_rad, h.torque_pn_nm]);
    // a quantity of the state and its derivative in Lp (the only unknown left)
    // the link, the extension and G are linear in Lp at fixed torque and helix (tails L − Lp, helices Lp, one
    // loop): their values at Lp = 0 and their slopes, from one dual evaluation
    let (v0, d) = num_dual::jacobian(
        |v: SVector<DualSVec64<1>, 1>| {
            let x = q(0.0).map(DualSVec64::<1>::from_re);
            let st = coexistence::state(model, &SVector::from([x[0], v[0], x[2], x[3], x[4]]))?;
            Ok::<_, SolveError>(SVector::from([model.link(&st)?, model.extension(&st)?, model.total(&st)?]))
        },
        &SVector::from([0.0]),
    )?;
    let (k0, dk, dz, dg) = (v0[0], d[(0, 0)], d[(1, 0)], d[(2, 0)]);
    let lp = (n - k0) / dk;
    if !(lp > 0.0 && lp < model.dna.length_nm) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::closures::homoclinic",
            "turns",
            turns,
            "|ΔLk| inside the glued branch (between the links at Lp = 0 and Lp = L)",
        )));
    }
    let st = coexistence::state(model, &q(lp))?;
    let mut e = Equilibrium::observe(model, Construction::Glued, turns, &st, true)?
        .with_positive_extension("glued::closures::homoclinic")?;
    e.glued_closure = Some(h.closure);
    e.slope_nm_per_turn = turns.signum() * dz / dk;
    e.link_torque_pn_nm = turns.signum() * dg / dk / (2.0 * std::f64::consts::PI);
    let cut = Cut::new(h.b, ELL_HOMOCLINIC, h.s1_nm / model.lambda_nm())?;
    let l1 = (model.dna.length_nm - lp) / model.lambda_nm();
    let u = [h.b, ELL_HOMOCLINIC, h.s1_nm / model.lambda_nm(), st.plectoneme_turns(), l1];
    report(model, &mut e, &cut, u, false)?;
    e.closure_residuals.push((closure_name(model, h.closure).to_string(), residual(model, h.closure, &cut)?));
    e.closure_residuals.push(("link".to_string(), model.link(&st)? - n));
    e.termination = "closed form: Lp from the link on the closure's helix".into();
    Ok(e)
}
