//! The glued construction (the paper's §4–6, corrected; derivation in `docs/glued_plectoneme_derivation.md`):
//! an end loop cut at ±s1 where the distance from its two-fold axis is stationary (eq 13, [`cut`]), two
//! helices of m turns inserted there, and tails: the molecule's DNA outside the helices, L1 = L − Lp, all of
//! it at the loop's torque M3 and in its shape (the loop is the finite Kirchhoff loop whose ends sit at
//! ±L1/2, eq 18b with β).
//!
//! Unknowns (dimensionless: lengths in λ = √(Kb/F), b = M3·λ/Kb) y = (b, ℓ/100, s1, m, L̃1) with
//! ℓ = ln(z3 − 1) (z1 = b²/(1 + z3) − 1 follows): the design card's (s1, z1, z3, M3, m, L1). Constraints:
//! tangency (eq 13), link (eq 11 with the loop's writhe, and the tails' fluctuations when the model has them),
//! length (eq 12, L̃1 + 2L̃2 = L̃) and the loop's ends (eq 18b). G is the model's ([`crate::model`]): the terms
//! read the [`State`] of [`configuration`].
//!
//! **Closures.** What fixes the remaining freedom (one parameter: the position along the family of cuts):
//! * [`GluedClosure::FreeEnergy`]: the minimum of G over the whole family ([`minimize`]: both tangency roots,
//!   through the fold);
//! * the paper's closures ([`closures`]): the balance of forces and moments at the cut (corrected eq 17) and
//!   the pitch-angle equation (corrected eq 25; eq 24 with the thermal terms).
//!
//! Negative ΔLk is the mirror image: solved at |ΔLk|, with the torques, the writhe and the slope reversed.
use super::{Construction, Equilibrium, GluedClosure};
use crate::error::{DomainError, SolveError};
use crate::model::{LoopMeasures, Model, State, DNA_RADIUS_NM};
use crate::numerics::{minimize as sqp, sensitivity, ConstrainedProblem, SqpOptions};
use nalgebra::{SVector, Vector3};
use num_dual::DualNum;
use std::f64::consts::PI;

pub mod closures;
pub mod cut;

pub use cut::{first_tangency_root, fold, tangency_roots, Cut, ELL_HOMOCLINIC};

/// Scale of ℓ = ln(z3 − 1) in the unknown vector (ℓ ranges over −20 … −300 for DNA-sized molecules).
pub(crate) const ELL_SCALE: f64 = 100.0;

/// The names of the reported unknowns: s1, z1, ln(z3 − 1), M3, m, L1 (the design card's), in physical units.
pub const UNKNOWNS: [&str; 6] =
    ["s1_nm", "z1", "ln_z3_minus_1", "m3_pn_nm", "plectoneme_turns", "loop_length_nm"];

/// A glued configuration in physical units: the unknowns, and what the centreline is built from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GluedShape {
    /// b = M3·λ/Kb.
    pub b: f64,
    /// ln(z3 − 1) of the loop.
    pub ln_z3_minus_1: f64,
    /// Cut position s1 in nm.
    pub s1_nm: f64,
    /// Turns per helix m.
    pub turns: f64,
    /// Length of the loop and tails L1 = L − Lp in nm.
    pub loop_length_nm: f64,
    /// DNA length in the two helices 2·L2 in nm.
    pub plectoneme_length_nm: f64,
    /// λ = √(Kb/F) in nm.
    pub lambda_nm: f64,
}

/// The cut and the state of the glued configuration (b, ℓ, s1, m, L̃1) (dimensionless): tails of length L1 at
/// torque M3 = b·√(Kb·F) holding the finite loop (its bending over L1, its deficit and writhe), helices of
/// radius r·λ, pitch angle α and DNA length 2·L̃2·λ at the same twist moment.
pub fn configuration<D: DualNum<f64> + Copy>(
    model: &Model,
    y: [D; 5],
) -> Result<(Cut<D>, State<D>), SolveError> {
    let [b, ell, s1, m, l1] = y;
    let cut = Cut::new(b, ell, s1)?;
    let lam = model.lambda_nm();
    let el = &cut.end_loop;
    let tau = b * model.torque_unit_pn_nm();
    let state = State {
        tails_length_nm: l1 * lam,
        torque_pn_nm: tau,
        plectoneme_length_nm: cut.helix_length(m) * (2.0 * lam),
        radius_nm: cut.r * lam,
        pitch_angle_rad: cut.alpha,
        helix_torque_pn_nm: tau,
        end_loop: Some(loop_measures(model, el, l1)),
    };
    Ok((cut, state))
}

/// The measures of the dimensionless finite loop `el` (F = Kb = 1) of length L̃1 in physical units.
fn loop_measures<D: DualNum<f64> + Copy>(
    model: &Model,
    el: &crate::rod::EndLoop<D>,
    l1: D,
) -> LoopMeasures<D> {
    let lam = model.lambda_nm();
    LoopMeasures {
        bending_energy_pn_nm: el.bending_energy_over_pn_nm(l1) * (model.conditions.force_pn * lam),
        extension_deficit_nm: el.extension_deficit_nm() * lam,
        writhe: el.writhe(),
    }
}

/// The state of the plectoneme-free loop (b, ℓ) of the whole length L (no helix).
fn loop_only_state<D: DualNum<f64> + Copy>(model: &Model, b: D, ell: D) -> Result<State<D>, SolveError> {
    let one = b * 0.0 + 1.0;
    let el = crate::rod::EndLoop::with_ln_z3_minus_1(one, one, b, ell)?;
    let lt = model.dna.length_nm / model.lambda_nm();
    let tau = b * model.torque_unit_pn_nm();
    Ok(State {
        tails_length_nm: one * model.dna.length_nm,
        torque_pn_nm: tau,
        plectoneme_length_nm: b * 0.0,
        radius_nm: one,
        pitch_angle_rad: one,
        helix_torque_pn_nm: tau,
        end_loop: Some(loop_measures(model, &el, one * lt)),
    })
}

/// The constraints every glued configuration obeys at |ΔLk| = `turns`: [eq 13, link − ΔLk, length, loop ends]
/// (the last two relative to L̃).
pub(crate) fn constraints<D: DualNum<f64> + Copy>(
    model: &Model,
    turns: f64,
    cut: &Cut<D>,
    state: &State<D>,
    l1: D,
) -> Result<SVector<D, 4>, SolveError> {
    let lt = model.dna.length_nm / model.lambda_nm();
    let link = model.link(state)? - turns;
    let length = (state.tails_length_nm + state.plectoneme_length_nm) / model.dna.length_nm - 1.0;
    let half = cut.end_loop.half_length_nm().ok_or_else(|| {
        SolveError::Domain(DomainError::new(
            "glued",
            "loop_length",
            l1.re(),
            "a finite loop (ℓ = ln(z3 − 1) finite): the glued configuration needs the loop's ends",
        ))
    })?;
    let ends = (l1 * 0.5 - half) / lt;
    Ok(SVector::from([cut.tangency(), link, length, ends]))
}

/// The long-rod configuration of the family at the homoclinic cut `c` (b, s1): the turns m from the link (which
/// is linear in m at fixed b and s1), L̃1 from the length, and ℓ from the loop ends, K ≈ ln(4/√m1) = βL̃1/2 (so
/// m1 ≈ 16e^{−βL̃1} and z3 − 1 ≈ m1(1 − z1)). It is a glued configuration where m > 0, L̃1 > 2s1 + 2 (a loop is
/// left beyond the cuts) and ℓ < −1; the callers check.
pub(crate) fn long_rod_configuration(
    model: &Model,
    turns: f64,
    c: &Cut<f64>,
    s1: f64,
) -> Result<(f64, f64, f64), SolveError> {
    let lt = model.dna.length_nm / model.lambda_nm();
    let b = c.end_loop.b();
    let link = |m: f64| -> Result<f64, SolveError> {
        let l1 = lt - 2.0 * c.helix_length(m);
        model.link(&configuration(model, [b, ELL_HOMOCLINIC, s1, m, l1])?.1)
    };
    let (k0, k1) = (link(0.0)?, link(1.0)?);
    let m = (turns - k0) / (k1 - k0);
    let l1 = lt - 2.0 * c.helix_length(m);
    let ell = (16.0 * (1.0 - c.end_loop.z1())).ln() - c.end_loop.beta() * l1;
    Ok((m, l1, ell))
}

/// The constrained free-energy problem of the glued family: unknowns y = (b, ℓ/100, s1, μ, L̃1/L̃) with m = μ²
/// (so that m = 0, the plectoneme-free end loop, is an interior point), objective G/(F·L), constraints
/// [eq 13, link, length, loop ends].
struct FamilyProblem<'a> {
    model: &'a Model,
    turns: f64,
}

impl FamilyProblem<'_> {
    fn unscale<D: DualNum<f64> + Copy>(&self, y: &SVector<D, 5>) -> [D; 5] {
        let lt = self.model.dna.length_nm / self.model.lambda_nm();
        [y[0], y[1] * ELL_SCALE, y[2], y[3] * y[3], y[4] * lt]
    }
    fn energy_scale(&self) -> f64 {
        self.model.conditions.force_pn * self.model.dna.length_nm
    }
}

impl ConstrainedProblem<5, 4> for FamilyProblem<'_> {
    fn objective<D: DualNum<f64> + Copy>(&self, y: &SVector<D, 5>) -> Result<D, SolveError> {
        Ok(self.objective_and_constraints(y)?.0)
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, y: &SVector<D, 5>) -> Result<SVector<D, 4>, SolveError> {
        Ok(self.objective_and_constraints(y)?.1)
    }
    fn objective_and_constraints<D: DualNum<f64> + Copy>(
        &self,
        y: &SVector<D, 5>,
    ) -> Result<(D, SVector<D, 4>), SolveError> {
        // one cut (end loop, position and tangent at s1) for both
        let u = self.unscale(y);
        let (cut, st) = configuration(self.model, u)?;
        let g = self.model.total(&st)? / self.energy_scale();
        Ok((g, constraints(self.model, self.turns, &cut, &st, u[4])?))
    }
    fn bounds(&self) -> (SVector<f64, 5>, SVector<f64, 5>) {
        // b: a cut exists up to the fold b* ≈ 1.1886 (the tangency constraint keeps b below it); s1 over both
        // tangency roots; ℓ = ln(z3 − 1) ∈ (−1e5, −1) (the loop is built from ℓ, so its length λK/β,
        // K = ln 4 − ½ ln m1, stays exact however long it is)
        (
            SVector::from([B_MIN_CUT, -1e3, 0.05, -10.0, 0.0]),
            SVector::from([B_MAX_CUT, -0.01, 12.0, 10.0, 1.5]),
        )
    }
}

/// Upper bound on b in the free-energy problem: above the fold (b* ≈ 1.1886, where the cut disappears), so that
/// the fold itself is an interior point.
const B_MAX_CUT: f64 = 1.25;
/// Lower bound on b (below it the loop is nearly planar and the cut's helix degenerates).
const B_MIN_CUT: f64 = 0.02;

/// The glued configuration at the cut s1 holding |ΔLk| = `turns`: the four constraints (tangency, link, length,
/// loop ends) solved for (b, ℓ, m, L̃1) by Newton with an exact Jacobian from `start` (s1 fixed: the family is a
/// curve parametrized by s1). `None` where Newton fails or the configuration is not one (m ≤ 0, or no loop
/// left beyond the cuts, L̃1 ≤ 2s1 + 2).
fn configuration_at_cut(model: &Model, turns: f64, s1: f64, start: [f64; 4]) -> Option<[f64; 5]> {
    use num_dual::DualSVec64;
    let lt = model.dna.length_nm / model.lambda_nm();
    let f = |v: SVector<DualSVec64<4>, 4>| -> Result<SVector<DualSVec64<4>, 4>, SolveError> {
        let u = [v[0], v[1] * ELL_SCALE, DualSVec64::from_re(s1), v[2], v[3] * lt];
        let (cut, st) = configuration(model, u)?;
        constraints(model, turns, &cut, &st, u[4])
    };
    let [b, ell, m, l1] = start;
    let r = crate::numerics::newton(f, SVector::from([b, ell / ELL_SCALE, m, l1 / lt]), 1e-13, 30).ok()?;
    let [b, e, m, l] = [r.x[0], r.x[1] * ELL_SCALE, r.x[2], r.x[3] * lt];
    (m > 0.0 && l > 2.0 * s1 + 2.0 && b > B_MIN_CUT && b < B_MAX_CUT).then_some([b, e, s1, m, l])
}

/// The glued family at ΔLk sampled along s1 over both tangency roots: the cuts of a grid — both roots at
/// b = 0.05, 0.10, …, 1.15, 1.18 and the fold (a finer grid from b = 0.0225 in steps of 0.01 when fewer than
/// three are configurations) — each started from [`long_rod_configuration`] and solved exactly at its s1
/// ([`configuration_at_cut`]). Returns (y = (b, ℓ/100, s1, √m, L̃1/L̃), G/(F·L)) in increasing s1; independent of
/// the paper's closures.
fn family_samples(problem: &FamilyProblem) -> Vec<(SVector<f64, 5>, f64)> {
    let model = problem.model;
    let lt = model.dna.length_nm / model.lambda_nm();
    let (lo, hi) = problem.bounds();
    let point = |b: f64, s1: f64, fine: bool| -> Option<(SVector<f64, 5>, f64)> {
        let c = Cut::new(b, ELL_HOMOCLINIC, s1).ok()?;
        let (m, l1, ell) = long_rod_configuration(model, problem.turns, &c, s1).ok()?;
        // on the fine grid (narrow families: small b) only cuts whose long-rod configuration is nearly one are
        // solved exactly, which keeps a scene without any configuration cheap
        if fine && !(m > -0.5 && l1 > 0.0) {
            return None;
        }
        let ell = ell.clamp(-1e4, -1.0);
        // a long loop (z3 − 1 = e^ℓ below e^−18 ≈ 1.5e-8) is homoclinic to that relative accuracy: its long-rod
        // configuration is a sample good enough to rank and to start from (the minimizer then solves it exactly);
        // a shorter loop is solved at its cut
        let [b, ell, s1, m, l1] = if ell < -18.0 {
            // (and a long loop that is no configuration is none)
            if !(m > 0.0 && l1 > 2.0 * s1 + 2.0) {
                return None;
            }
            [b, ell, s1, m, l1]
        } else {
            configuration_at_cut(model, problem.turns, s1, [b, ell, m.max(1e-3), l1])?
        };
        let y = SVector::from([b, ell / ELL_SCALE, s1, m.sqrt(), l1 / lt]);
        let g = problem.objective(&y).ok()?;
        let inside = (0..5).all(|i| y[i] > lo[i] && y[i] < hi[i]);
        (inside && g.is_finite()).then_some((y, g))
    };
    let grid = |cuts: &[(f64, f64)], fine: bool| -> Vec<(SVector<f64, 5>, f64)> {
        cuts.iter().filter_map(|&(b, s)| point(b, s, fine)).collect()
    };
    let mut samples = grid(homoclinic_cuts(false), false);
    if samples.len() < 3 {
        samples = grid(homoclinic_cuts(true), true);
    }
    samples.sort_by(|a, b| a.0[2].total_cmp(&b.0[2]));
    samples
}

/// The cuts (b, s1) of the homoclinic loop that sample the family: both tangency roots at b = 0.05, 0.10, …,
/// 1.15, 1.18 and the fold, or (`fine`) at b = 0.0225, 0.025, 0.0275, 0.03, 0.04, …, 1.18 and the fold. They
/// depend on nothing but b (the loop is dimensionless), so each grid is computed once per process.
fn homoclinic_cuts(fine: bool) -> &'static [(f64, f64)] {
    use std::sync::OnceLock;
    static COARSE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    static FINE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    let make = |bs: Vec<f64>| -> Vec<(f64, f64)> {
        bs.iter()
            .filter_map(|&b| tangency_roots(b, ELL_HOMOCLINIC).ok().map(|r| (b, r)))
            .flat_map(|(b, r)| r.into_iter().map(move |s| (b, s)))
            .chain(fold().ok())
            .collect()
    };
    if fine {
        FINE.get_or_init(|| {
            make([0.0225, 0.025, 0.0275].into_iter().chain((3..=118).map(|i| 0.01 * i as f64)).collect())
        })
    } else {
        COARSE.get_or_init(|| make((1..=23).map(|i| 0.05 * i as f64).chain([1.18]).collect()))
    }
}

/// The glued family at |ΔLk| = `turns` sampled along s1 over both tangency roots and the fold, each sample an exact configuration at its cut: (b, ℓ, s1/λ, m, L̃1) and G in
/// pN·nm at each sample, in increasing s1.
pub fn family_scan(model: &Model, turns: f64) -> Vec<([f64; 5], f64)> {
    let problem = FamilyProblem { model, turns };
    let lt = model.dna.length_nm / model.lambda_nm();
    family_samples(&problem)
        .into_iter()
        .map(|(y, g)| ([y[0], y[1] * ELL_SCALE, y[2], y[3] * y[3], y[4] * lt], g * problem.energy_scale()))
        .collect()
}

/// Minimize G over the whole glued family at ΔLk = `turns` under the constraints (tangency eq 13, link,
/// length, loop ends eq 18b), with argmin's executor running the exact-Hessian SQP of [`crate::numerics::sqp`]
/// from `start` (scaled unknowns of a nearby minimum) or, without one, from the feasible cut of lowest G on a
/// sampling of the family along s1 ([`family_scan`]: both tangency roots and the fold; not either closure's solution).
///
/// The result is what G says, not what the paper assumes: on the first tangency root G falls towards larger b
/// for long rods (`docs/model.md` §3), so the minimum lies on the second root, past the fold, where the loop
/// alone cannot hold the link, and at m → 0 (the end loop without plectoneme) where it can. Neither eq 17 nor
/// eq 25 holds there (both are reported), and dG/dΔLk/2π differs from M3: the minimum is not a Kirchhoff
/// equilibrium.
pub fn minimize(
    model: &Model,
    turns: f64,
    start: Option<[f64; 5]>,
    options: SqpOptions,
) -> Result<Equilibrium, SolveError> {
    let n = super::nonzero_turns("glued::minimize", turns)?;
    let problem = FamilyProblem { model, turns: n };
    // the family sampled along s1 (both roots, through the fold): the global picture the minimizer must agree
    // with, and its start
    let samples = family_samples(&problem);
    let (best, best_g) = samples.iter().min_by(|a, b| a.1.total_cmp(&b.1)).copied().ok_or_else(|| {
        SolveError::Domain(DomainError::new(
            "glued::minimize",
            "turns",
            turns,
            "a link some glued configuration holds at this length and force: none of the sampled cuts (both \
             tangency roots, b in (0.02, 1.19)) holds it with m > 0 turns and a loop left beyond the cuts \
             (L1 > 2s1 + 2λ)",
        ))
    })?;
    // a warm start (the minimum at a nearby ΔLk) is kept if it reaches the lowest G the samples show; else the
    // minimizer also starts from that sample, and the lower of the two minima is the result. From the coarse
    // samples it can need a few hundred iterations (m of tens of turns, or a minimum far along s1 from the
    // nearest sample): at least 1000 are allowed on that path.
    let lowest = |r: &crate::numerics::SqpReport<5, 4>| r.objective <= best_g + 1e-12 * best_g.abs().max(1.0);
    let warm = start.and_then(|y| sqp(&problem, SVector::from(y), options).ok());
    let cold = match &warm {
        Some(w) if lowest(w) => None,
        _ => Some(sqp(
            &problem,
            best,
            SqpOptions { max_iterations: options.max_iterations.max(1000), ..options },
        )),
    };
    let rep = match (warm, cold) {
        (Some(w), None) => w,
        (Some(w), Some(Ok(c))) => {
            if c.objective < w.objective {
                c
            } else {
                w
            }
        }
        (None, Some(Ok(c))) => c,
        (Some(w), Some(Err(_))) => w,
        // no minimum from the samples' lowest cut, and it is their first or last in s1: G over the sampled family
        // falls towards its edge
        (None, Some(Err(_))) if [samples.first(), samples.last()].iter().flatten().any(|s| s.0 == best) => {
            return Err(SolveError::Domain(DomainError::new(
                "glued::minimize",
                "turns",
                turns,
                "a link whose free-energy minimum lies inside the glued family: here G over the sampled family is \
                 lowest at its extreme cut in s1 (towards the end of the family, where the tails beyond the cut \
                 shorten below a few λ) and the minimizer finds no minimum from there",
            )));
        }
        (None, Some(Err(e))) => return Err(e),
        (None, None) => unreachable!("a cold start runs without a warm one"),
    };
    // a local minimum above the samples' lowest G (towards the family's edge) is what the minimizer found, and
    // says so
    let above = rep.objective - best_g;
    let y = rep.x;
    let (lo, hi) = problem.bounds();
    if let Some(i) = (0..5).find(|&i| (y[i] - lo[i]).abs() < 1e-9 || (hi[i] - y[i]).abs() < 1e-9) {
        const NAMES: [&str; 5] = ["b", "ln_z3_minus_1_over_100", "s1", "sqrt_m", "loop_length_over_length"];
        return Err(SolveError::Domain(DomainError::new(
            "glued::minimize",
            NAMES[i],
            y[i],
            "inside the glued family's bounds (b ∈ (0.02, 1.25), ℓ/100 ∈ (−1e3, −0.01), s1/λ ∈ (0.05, 12), \
             √m ∈ (−10, 10), L1/L ∈ (0, 1.5)): G over the family is lowest on this bound, not at a minimum",
        )));
    }
    let u = problem.unscale(&y);
    let (cut, st) = configuration(model, u)?;
    // m → 0 (to below 1e-12 turns) is the plain end loop: no helix to report (its cut's radius is no radius)
    let helix = u[3] > 1e-12;
    let mut e = Equilibrium::observe(model, Construction::Glued, turns, &st, helix)?
        .with_positive_extension("glued::minimize")?;
    e.glued_closure = Some(GluedClosure::FreeEnergy);
    let sign = turns.signum();
    let dy = sensitivity(&problem, &rep, SVector::from([0.0, -1.0, 0.0, 0.0]))?;
    let (_, dz) = num_dual::gradient(
        |v| {
            let (_, s) = configuration(model, problem.unscale(&v))?;
            model.extension(&s)
        },
        &y,
    )?;
    e.slope_nm_per_turn = sign * dz.dot(&dy);
    // L = G/(F·L) + μ·(link − ΔLk) + …, so dG/dΔLk = −μ_link·F·L
    e.link_torque_pn_nm = -sign * rep.multipliers[1] * problem.energy_scale() / (2.0 * PI);
    report(model, &mut e, &cut, u, true)?;
    e.kkt_residual = rep.kkt_residual;
    e.constraint_residual = rep.constraint_residual;
    e.reduced_hessian_min_eigenvalue = Some(rep.reduced_hessian_min_eigenvalue);
    e.iterations = rep.iterations;
    e.termination = rep.termination;
    if above > 1e-12 * best_g.abs().max(1.0) {
        e.termination.push_str(&format!(
            "; a local minimum: a sample of the family (towards its edge) has G lower by {} pN·nm",
            crate::error::show(above * problem.energy_scale())
        ));
    }
    e.x = y.iter().copied().collect();
    // the geometry must be one: the cut inside the loop (s1 < L1/2), and a helix no thinner than the DNA
    if u[2] >= 0.5 * u[4] {
        return Err(SolveError::Domain(DomainError::new(
            "glued::minimize",
            "turns",
            turns,
            "a glued configuration whose cut lies inside its loop (s1 < L1/2): here the minimum of G puts the cut \
             beyond the loop's end",
        )));
    }
    if helix && e.radius_nm.is_some_and(|r| r <= DNA_RADIUS_NM) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::minimize",
            "turns",
            turns,
            "a glued helix of radius above the DNA's hard core (r > 1 nm): here the minimum of G over the glued \
             family has a thinner helix, the strands overlapping",
        )));
    }
    Ok(e)
}

/// Fill the glued unknowns (physical units), the equations of the state and the paper's closures at a
/// configuration u = (b, ℓ, s1, m, L̃1) into `e` (`finite_loop`: the loop's ends are an equation of it).
pub(crate) fn report(
    model: &Model,
    e: &mut Equilibrium,
    cut: &Cut<f64>,
    u: [f64; 5],
    finite_loop: bool,
) -> Result<(), SolveError> {
    let lam = model.lambda_nm();
    let [_, ell, s1, m, l1] = u;
    let values = [s1 * lam, cut.end_loop.z1(), ell, e.torque_pn_nm, m, l1 * lam];
    e.unknowns = UNKNOWNS.iter().zip(values).map(|(n, v)| (n.to_string(), v)).collect();
    // the equations of this state (≈ 0): the tangency, the loop's ends (a finite loop), the closure that made it
    let lt = model.dna.length_nm / lam;
    e.closure_residuals = vec![("tangency_eq13".to_string(), cut.tangency())];
    if finite_loop {
        let h = cut.end_loop.half_length_nm().unwrap_or(f64::INFINITY);
        e.closure_residuals.push(("loop_ends_eq18b".to_string(), (0.5 * l1 - h) / lt));
    }
    // the paper's closures at this state, whichever made it (only that one vanishes)
    let pitch = if closures::has_thermal_helix(model) { "pitch_angle_eq24" } else { "pitch_angle_eq25" };
    e.paper_closures = vec![
        (pitch.to_string(), closures::residual(model, GluedClosure::Variational, cut)?),
        ("balance_eq17".to_string(), closures::residual(model, GluedClosure::Balance, cut)?),
    ];
    if !e.unknowns.iter().all(|(_, v)| v.is_finite()) || !e.free_energy_pn_nm.is_finite() {
        return Err(SolveError::Domain(DomainError::new(
            "glued",
            "scene",
            f64::INFINITY,
            "inputs whose results are representable in f64",
        )));
    }
    Ok(())
}

/// The glued shape of an equilibrium of the glued construction (from its named unknowns).
pub fn shape(model: &Model, e: &Equilibrium) -> Result<GluedShape, SolveError> {
    let get = |name: &str| {
        e.unknowns.iter().find(|(n, _)| n == name).map(|(_, v)| *v).ok_or_else(|| {
            SolveError::Domain(DomainError::new(
                "glued::shape",
                "construction",
                0.0,
                "an equilibrium of the glued construction (with its unknowns s1, ln(z3 − 1), M3, m, L1)",
            ))
        })
    };
    let lam = model.lambda_nm();
    Ok(GluedShape {
        b: get("m3_pn_nm")?.abs() / model.torque_unit_pn_nm(),
        ln_z3_minus_1: get("ln_z3_minus_1")?,
        s1_nm: get("s1_nm")?,
        turns: get("plectoneme_turns")?,
        loop_length_nm: get("loop_length_nm")?,
        plectoneme_length_nm: e.plectoneme_length_nm,
        lambda_nm: lam,
    })
}

impl GluedShape {
    /// Position and unit tangent of the built centreline at arc length u (nm, |u| ≤ L/2, u = 0 at the loop's
    /// apex): loop core on [0, s1], helix H(σ) = [r cos(Aσ + B), Qσ + D, r sin(Aσ + B)] (B, D from the cut) on
    /// [s1, s1 + L2], then the loop's tail rotated by Θ = A·L2 about the y axis and shifted by Q·L2 along it;
    /// the other half by the two-fold symmetry (x, y, z) → (−x, y, −z).
    pub fn centreline(&self, u_nm: f64) -> Result<(Vector3<f64>, Vector3<f64>), DomainError> {
        let lam = self.lambda_nm;
        let u = u_nm / lam;
        let half = self.loop_length_nm / lam * 0.5 + self.plectoneme_length_nm / lam * 0.5;
        if u.is_nan() || u.abs() > half * (1.0 + 1e-12) {
            return Err(DomainError::new("GluedShape::centreline", "u_nm", u_nm, "|u| ≤ L/2"));
        }
        let (s1, l2) = (self.s1_nm / lam, self.plectoneme_length_nm / lam * 0.5);
        let c = Cut::new(self.b, self.ln_z3_minus_1, s1)?;
        let w = u.abs();
        let (p, t) = if w <= s1 {
            (c.end_loop.position(w)?, c.end_loop.tangent(w)?)
        } else if w <= s1 + l2 {
            let sig = w - s1;
            let (bph, d) = (c.p[2].atan2(c.p[0]), c.p[1]);
            let ph = c.a * sig + bph;
            (
                Vector3::new(c.r * ph.cos(), c.q * sig + d, c.r * ph.sin()),
                Vector3::new(-c.r * c.a * ph.sin(), c.q, c.r * c.a * ph.cos()),
            )
        } else {
            let th = c.a * l2;
            let rot = |v: Vector3<f64>| {
                Vector3::new(v[0] * th.cos() - v[2] * th.sin(), v[1], v[0] * th.sin() + v[2] * th.cos())
            };
            // (the loop's own half-length, which the solved L1/2 matches to the solver's tolerance)
            let s_max = c.end_loop.half_length_nm().unwrap_or(f64::INFINITY);
            let s = (w - l2).min(s_max);
            (rot(c.end_loop.position(s)?) + Vector3::new(0.0, c.q * l2, 0.0), rot(c.end_loop.tangent(s)?))
        };
        Ok(if u >= 0.0 {
            (p * lam, t)
        } else {
            // B(−u) = C2·B(u), tangent −C2·t, C2 = diag(−1, 1, −1)
            (Vector3::new(-p[0], p[1], -p[2]) * lam, Vector3::new(t[0], -t[1], t[2]))
        })
    }
}

/// The plectoneme-free state of the whole molecule (the family's m → 0 limit): one finite end loop of length L
/// with both ends along F, carrying the added link as twist plus the loop's writhe (b·L̃/(2π·kt) + W_loop = ΔLk,
/// βL̃/2 = K(m)), at zero temperature (the model without the `tails` term).
#[derive(Debug, Clone, serde::Serialize)]
pub struct LoopState {
    /// b = M3·λ/Kb.
    pub b: f64,
    /// Torque M3 in pN·nm.
    pub torque_pn_nm: f64,
    /// ln(z3 − 1).
    pub ln_z3_minus_1: f64,
    /// The loop's writhe.
    pub writhe: f64,
    /// Extension L − δ in nm.
    pub extension_nm: f64,
    /// G in pN·nm (the model's terms).
    pub free_energy_pn_nm: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// ‖residual‖∞.
    pub residual: f64,
}

/// Solve the plectoneme-free end-loop state by Newton on (b, ℓ/100) with an exact Jacobian, from the long-rod
/// link equation solved by bisection.
///
/// The link of the state, b·L̃/(2π·kt) + W_loop(b), goes from 1 (b → 0, a planar loop of writhe 1) to
/// L̃/(π·kt) (b → 2, where the loop shrinks away), with d(link)/db = L̃/(2π·kt) − 1/(πc), c = √(1 − b²/4): for
/// L̃ > 2kt it rises to a maximum at c = 2kt/L̃ (just below b = 2 for DNA) and the state exists for
/// 1 < ΔLk < that maximum; for L̃ ≤ 2kt it falls and the state exists for L̃/(π·kt) < ΔLk < 1. Outside, or
/// for a model with fluctuating tails, a typed error says so.
pub fn loop_state(model: &Model, turns: f64) -> Result<LoopState, SolveError> {
    use crate::model::{Tails, Term};
    use crate::rod::EndLoop;
    use num_dual::DualSVec64;
    if Tails::included(model) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::loop_state",
            "terms",
            1.0,
            "a model without the `tails` term (the loop state is the zero-temperature end loop)",
        )));
    }
    let lam = model.lambda_nm();
    let (lt, twist_ratio) =
        (model.dna.length_nm / lam, model.dna.twist_modulus_pn_nm2 / model.dna.bend_modulus_pn_nm2);
    let link = |b: f64| b * lt / (2.0 * PI * twist_ratio) + (2.0 / PI) * (0.5 * b).acos();
    let (lo, hi) = if lt > 2.0 * twist_ratio {
        let c = 2.0 * twist_ratio / lt;
        (1.0, link(2.0 * (1.0 - c * c).sqrt()))
    } else {
        (lt / (PI * twist_ratio), 1.0)
    };
    if !(turns > lo && turns < hi) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::loop_state",
            "turns",
            turns,
            "between the planar loop's writhe 1 and the largest link b·L·Kb/(2π·λ·Kt) + W_loop(b) of a loop \
             (b < 2: below the buckling torque), or for L/λ ≤ 2Kt/Kb between L·Kb/(π·λ·Kt) and 1",
        )));
    }
    let f = |y: SVector<DualSVec64<2>, 2>| -> Result<SVector<DualSVec64<2>, 2>, SolveError> {
        let one = DualSVec64::<2>::from_re(1.0);
        let lp = EndLoop::with_ln_z3_minus_1(one, one, y[0], y[1] * ELL_SCALE)?;
        let half = lp.half_length_nm().ok_or_else(|| SolveError::Internal("z3 − 1 underflowed".into()))?;
        let lk = model.link(&loop_only_state(model, y[0], y[1] * ELL_SCALE)?)? - turns;
        Ok(SVector::from([lk, half * (2.0 / lt) - 1.0]))
    };
    // start: the long-rod link equation solved by bisection on its monotone branch (b below the maximum's b
    // for L̃ > 2kt, where the link rises from 1; all of (0, 2) otherwise, where it falls)
    let top =
        if lt > 2.0 * twist_ratio { 2.0 * (1.0 - (2.0 * twist_ratio / lt).powi(2)).sqrt() } else { 2.0 };
    let rising = lt > 2.0 * twist_ratio;
    let (mut blo, mut bhi) = (0.0, top);
    for _ in 0..60 {
        let mid = 0.5 * (blo + bhi);
        if (link(mid) < turns) == rising {
            blo = mid
        } else {
            bhi = mid
        }
    }
    let b0 = (0.5 * (blo + bhi)).clamp(1e-3, 1.999);
    let c0 = (1.0 - b0 * b0 / 4.0).sqrt();
    let ell0 = (16.0 * 2.0 * c0 * c0).ln() - c0 * lt;
    let rep = crate::numerics::newton(f, SVector::from([b0, ell0 / ELL_SCALE]), 1e-13, 80)?;
    let (b, ell) = (rep.x[0], rep.x[1] * ELL_SCALE);
    let s = loop_only_state(model, b, ell)?;
    let (g, ext) = (model.total(&s)?, model.extension(&s)?);
    if !(g.is_finite() && ext.is_finite()) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::loop_state",
            "scene",
            f64::INFINITY,
            "inputs whose results are representable in f64",
        )));
    }
    Ok(LoopState {
        b,
        torque_pn_nm: b * model.torque_unit_pn_nm(),
        ln_z3_minus_1: ell,
        writhe: s.end_loop.map_or(0.0, |l| l.writhe),
        extension_nm: ext,
        free_energy_pn_nm: g,
        iterations: rep.iterations,
        residual: rep.residual,
    })
}
