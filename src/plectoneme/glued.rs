//! The glued plectoneme at zero temperature (paper §4–5, corrected; derivation and verification in
//! `docs/glued_plectoneme_derivation.md`).
//!
//! Dimensionless throughout: lengths in λ = √(Kb/F), moments in Kb/λ, energies in F·λ; b = M3·λ/Kb,
//! kt = Kt/Kb, L̃ = L/λ. The end loop ([`EndLoop`]) is cut at ±s1 where the distance from its two-fold (y) axis
//! is stationary (eq 13), and two helices of m turns about the y axis are inserted:
//!
//! * r = √(X² + Z²), Q = Y′, A = (X·Z′ − Z·X′)/r² (signed, from tangent continuity), |α| = atan(|Q|/(|A|r)),
//!   Frenet torsion τ = −A·Q (left-handed superhelix for b > 0), helix length L2 = 2πm/|A| per strand;
//! * link (eq 11 + loop writhe): ΔLk = b·L̃/(2π·kt) + W_loop + 2m·sin|α|;
//! * length (eq 12): L̃1 + 2L̃2 = L̃;  loop ends (eq 18b with β): L̃1/2 = K(m)/β;
//! * balance (eq 17 corrected): |b − τ|·√(R(s1)² + τ²) = 1, R(s1)² = X² + Y² (the loop's curvature at the cut);
//! * variational (eq 25 corrected): −(2/r)cos³α sin α + χ·b·cos 2α + M_ω sin α = 0, χ = sgn τ,
//!   M_ω = −sgn(A)·X(s1) (the moment at the cut about the axis the strand winds positively around).
//!
//! Unknowns y = (b, ℓ/100, s1, m, L1/L) with ℓ = ln(z3 − 1): all O(1).
use crate::error::{DomainError, ParameterError, SolveError};
use crate::params::Dna;
use crate::rod::EndLoop;
use crate::solve::newton;
use nalgebra::{SVector, Vector3};
use num_dual::{DualNum, DualSVec64};
use std::f64::consts::PI;

/// Scale of ℓ = ln(z3 − 1) in the unknown vector (ℓ ranges over −20 … −300 for DNA-sized molecules).
const ELL_SCALE: f64 = 100.0;

/// Which condition closes the system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum GluedMethod {
    /// Balance of forces and moments at the cut (corrected eq 17).
    Balance,
    /// Corrected pitch-angle equation (eq 25) with the tangency condition (eq 13).
    Variational,
}

/// A molecule under a force with a prescribed added link.
#[derive(Debug, Clone, Copy)]
pub struct GluedScene {
    /// The molecule.
    pub dna: Dna,
    /// Pulling force F in pN.
    pub force_pn: f64,
    /// Added linking number ΔLk (turns).
    pub delta_lk: f64,
}

impl GluedScene {
    /// A validated scene (the molecule's fields, force > 0, ΔLk > 0 and finite).
    pub fn new(dna: Dna, force_pn: f64, delta_lk: f64) -> Result<Self, ParameterError> {
        dna.validate()?;
        if !(force_pn.is_finite() && force_pn > 0.0) {
            return Err(ParameterError { field: "force_pn", value: force_pn, range: "finite and > 0 pN" });
        }
        if !(delta_lk.is_finite() && delta_lk > 0.0) {
            return Err(ParameterError { field: "delta_lk", value: delta_lk, range: "finite and > 0 turns" });
        }
        let scene = Self { dna, force_pn, delta_lk };
        // the dimensionless numbers must be representable (e.g. Kt/Kb underflows for a subnormal Kt)
        if !(scene.kt().is_normal() && scene.kt() < 1e100) {
            let kt = dna.twist_modulus_pn_nm2;
            return Err(ParameterError {
                field: "twist_modulus_pn_nm2",
                value: kt,
                range: "Kt/Kb in [1e-300, 1e100]",
            });
        }
        if !(scene.l_tilde().is_normal() && scene.l_tilde() < 1e12) {
            return Err(ParameterError {
                field: "length_nm",
                value: dna.length_nm,
                range: "L/λ in [1e-300, 1e12] with λ = √(Kb/F)",
            });
        }
        Ok(scene)
    }

    /// λ = √(Kb/F) in nm.
    pub fn lambda_nm(&self) -> f64 {
        (self.dna.bend_modulus_pn_nm2 / self.force_pn).sqrt()
    }
    fn l_tilde(&self) -> f64 {
        self.dna.length_nm / self.lambda_nm()
    }
    fn kt(&self) -> f64 {
        self.dna.twist_modulus_pn_nm2 / self.dna.bend_modulus_pn_nm2
    }
}

/// The end loop and the helix fitted at the cut s1 (dimensionless, λ = 1).
#[derive(Debug, Clone, Copy)]
pub struct Cut<D> {
    /// The end loop (F = Kb = 1).
    pub end_loop: EndLoop<D>,
    /// P(s1).
    pub p: Vector3<D>,
    /// t(s1).
    pub t: Vector3<D>,
    /// Helix radius r = √(X² + Z²).
    pub r: D,
    /// Axial speed Q = Y′(s1).
    pub q: D,
    /// Angular speed A (signed).
    pub a: D,
    /// |pitch angle| in rad.
    pub alpha: D,
    /// Frenet torsion of the helix τ = −A·Q.
    pub tau: D,
}

impl<D: DualNum<f64> + Copy> Cut<D> {
    /// The cut of the loop (b, ℓ = ln(z3 − 1)) at s1 (all dimensionless).
    pub fn new(b: D, ell: D, s1: D) -> Result<Self, DomainError> {
        let end_loop = EndLoop::with_ln_z3_minus_1(D::one(), D::one(), b, ell)?;
        let p = end_loop.position(s1)?;
        let t = end_loop.tangent(s1)?;
        let r2 = p[0] * p[0] + p[2] * p[2];
        let r = r2.sqrt();
        let q = t[1];
        let a = (p[0] * t[2] - p[2] * t[0]) / r2;
        let alpha = (q.abs() / (a.abs() * r)).atan();
        Ok(Self { end_loop, p, t, r, q, a, alpha, tau: -a * q })
    }

    /// Eq 13: X·X′ + Z·Z′ (zero at the cut).
    pub fn tangency(&self) -> D {
        self.p[0] * self.t[0] + self.p[2] * self.t[2]
    }

    /// Corrected eq 17: |b − τ|·√(R(s1)² + τ²) − 1.
    pub fn balance_residual(&self) -> D {
        let b = self.end_loop.b();
        let r2 = self.p[0] * self.p[0] + self.p[1] * self.p[1];
        (b - self.tau).abs() * (r2 + self.tau * self.tau).sqrt() - 1.0
    }

    /// Corrected eq 25 (in units of Kb/λ²·λ): −(2/r)cos³α sin α + χ b cos 2α + M_ω sin α, from its closed form.
    pub fn pitch_residual(&self) -> D {
        let b = self.end_loop.b();
        let (s, c) = self.alpha.sin_cos();
        let chi = if self.tau.re() >= 0.0 { 1.0 } else { -1.0 };
        let m_w = -self.p[0] * self.a.re().signum();
        -(c * c * c * s * 2.0) / self.r + b * chi * (self.alpha * 2.0).cos() + m_w * s
    }

    /// Helix length per strand for m turns, L̃2 = 2πm/|A|.
    pub fn helix_length(&self, m: D) -> D {
        m * (2.0 * PI) / self.a.abs()
    }
}

/// Residuals of the glued system at y = (b, ℓ/100, s1, m, L1/L): [eq 13, closure (17 or 25), link, length, 18b].
fn residuals<D: DualNum<f64> + Copy>(
    scene: &GluedScene,
    method: GluedMethod,
    y: &SVector<D, 5>,
) -> Result<SVector<D, 5>, SolveError> {
    let c = Cut::new(y[0], y[1] * ELL_SCALE, y[2])?;
    let closure = match method {
        GluedMethod::Balance => c.balance_residual(),
        GluedMethod::Variational => c.pitch_residual(),
    };
    let k = constraints(scene, &c, y[3], y[4] * scene.l_tilde())?;
    Ok(SVector::from([k[0], closure, k[1], k[2], k[3]]))
}

/// The constraints every glued configuration obeys, [eq 13, link, length, loop ends], at the cut `c` with m
/// turns and loop length L̃1.
fn constraints<D: DualNum<f64> + Copy>(
    scene: &GluedScene,
    c: &Cut<D>,
    m: D,
    l1: D,
) -> Result<SVector<D, 4>, SolveError> {
    let (lt, kt) = (scene.l_tilde(), scene.kt());
    let b = c.end_loop.b();
    let link = b * (lt / (2.0 * PI * kt)) + c.end_loop.writhe() + m * c.alpha.sin() * 2.0 - scene.delta_lk;
    let length = (l1 + c.helix_length(m) * 2.0) / lt - 1.0;
    let half = c.end_loop.half_length_nm().ok_or_else(|| {
        SolveError::Domain(DomainError::new(
            "glued",
            "loop_length",
            l1.re(),
            "a finite loop (ℓ = ln(z3 − 1) finite): the glued solution needs the loop's ends",
        ))
    })?;
    let ends = (l1 * 0.5 - half) / lt;
    Ok(SVector::from([c.tangency(), link, length, ends]))
}

/// First root of the tangency function (eq 13) on s > 0 for the loop (b, ℓ = ln(z3 − 1)) (the outer lobe:
/// X² + Z² has a local maximum there), by a scan in steps of 0.02 up to s = 12 and bisection (60 halvings).
/// No root (b > 1.1885, the fold) is an error.
pub fn first_tangency_root(b: f64, ell: f64) -> Result<f64, SolveError> {
    let t = |s: f64| Cut::new(b, ell, s).map(|c| c.tangency());
    let mut prev = (0.02, t(0.02)?);
    let mut s = 0.04;
    while s < 12.0 {
        let f = t(s)?;
        if prev.1 * f < 0.0 {
            let (mut lo, mut hi) = (prev.0, s);
            let flo = prev.1;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if t(mid)? * flo > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok(0.5 * (lo + hi));
        }
        prev = (s, f);
        s += 0.02;
    }
    Err(SolveError::Internal(format!("no tangency point on the loop for b = {b}")))
}

/// The long-rod (homoclinic) helix of a method: (b, s1) solving [eq 13, closure] at z3 = 1.
pub fn universal_helix(method: GluedMethod) -> Result<(f64, f64), SolveError> {
    let b0 = match method {
        GluedMethod::Balance => 0.48,
        GluedMethod::Variational => 1.05,
    };
    let ell = -700.0; // z3 − 1 = e^-700: homoclinic to round-off everywhere used
    let s10 = first_tangency_root(b0, ell)?;
    let f = |v: SVector<DualSVec64<2>, 2>| -> Result<SVector<DualSVec64<2>, 2>, SolveError> {
        let c = Cut::new(v[0], DualSVec64::<2>::from(ell), v[1])?;
        let closure = match method {
            GluedMethod::Balance => c.balance_residual(),
            GluedMethod::Variational => c.pitch_residual(),
        };
        Ok(SVector::from([c.tangency(), closure]))
    };
    let r = newton(f, SVector::from([b0, s10]), 1e-14, 50)?;
    Ok((r.x[0], r.x[1]))
}

/// A solved glued plectoneme, in physical units.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GluedPlectoneme {
    /// The closing condition used.
    pub method: GluedMethod,
    /// b = M3·λ/Kb.
    pub b: f64,
    /// Twist moment (torque) M3 in pN·nm.
    pub torque_pn_nm: f64,
    /// z1 (cos θ at the apex).
    pub z1: f64,
    /// ln(z3 − 1).
    pub ln_z3_minus_1: f64,
    /// Cut position s1 in nm.
    pub s1_nm: f64,
    /// Turns per helix m.
    pub turns: f64,
    /// Loop (core + tails) length L1 in nm.
    pub loop_length_nm: f64,
    /// Length in the two helices 2·L2 in nm.
    pub plectoneme_length_nm: f64,
    /// Helix radius r in nm.
    pub radius_nm: f64,
    /// |pitch angle| α in rad.
    pub pitch_angle_rad: f64,
    /// Loop writhe.
    pub loop_writhe: f64,
    /// End-to-end extension L1 − δ in nm.
    pub extension_nm: f64,
    /// Residuals [eq 13, closure, link, length, eq 18b] at the solution.
    pub residuals: [f64; 5],
    /// Newton iterations.
    pub iterations: usize,
}

/// Solve the glued plectoneme of `scene` with `method` (balance or variational): a start from the long-rod
/// universal helix, then Newton on all five equations with an exact dual-number Jacobian.
pub fn solve(scene: &GluedScene, method: GluedMethod) -> Result<GluedPlectoneme, SolveError> {
    let lt = scene.l_tilde();
    let (b, s1) = universal_helix(method)?;
    let c = Cut::new(b, -700.0, s1)?;
    let (m, l1, ell) = long_rod_configuration(scene, &c);
    if m.is_nan() || m <= 0.0 {
        return Err(SolveError::Domain(DomainError::new(
            "glued::solve",
            "delta_lk",
            scene.delta_lk,
            "above the link stored by twist and the end loop alone (no plectoneme turns otherwise)",
        )));
    }
    if l1.is_nan() || l1 <= 2.0 * s1 + 2.0 {
        return Err(SolveError::Domain(DomainError::new(
            "glued::solve",
            "length_nm",
            scene.dna.length_nm,
            "long enough that the helices leave a loop: L1 = L − 2L2 > 2s1",
        )));
    }
    let y0 = SVector::from([b, ell / ELL_SCALE, s1, m, l1 / lt]);
    // outside the glued branch the long-rod start itself is not a valid configuration (a non-finite residual):
    // that is a branch that does not exist here, not a solver failure
    let f = |y: SVector<DualSVec64<5>, 5>| residuals(scene, method, &y);
    let (r0, j0) = num_dual::jacobian(f, &y0)?;
    if r0.iter().chain(j0.iter()).any(|v| !v.is_finite()) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::solve",
            "delta_lk",
            scene.delta_lk,
            "inside the glued branch (the long-rod start has non-finite residuals here)",
        )));
    }
    let rep = newton(f, y0, 1e-13, 60)?;
    report(scene, method, &rep.x, rep.iterations)
}

/// The long-rod (homoclinic) configuration of the glued family at the cut `c` (b, s1): the turns m from the
/// link, the loop length L̃1 from the length, and ℓ = ln(z3 − 1) from the loop ends, K ≈ ln(4/√m1) = βL̃1/2
/// (so m1 ≈ 16e^{−βL̃1} and z3 − 1 = m1(z3 − z1) ≈ m1(1 − z1)). It is a glued configuration where m > 0,
/// L̃1 > 2s1 + 2 (a loop is left beyond the cuts) and ℓ < −1; the callers check.
fn long_rod_configuration(scene: &GluedScene, c: &Cut<f64>) -> (f64, f64, f64) {
    let (lt, kt) = (scene.l_tilde(), scene.kt());
    let b = c.end_loop.b();
    let m = (scene.delta_lk - b * lt / (2.0 * PI * kt) - c.end_loop.writhe()) / (2.0 * c.alpha.sin());
    let l1 = lt - 2.0 * c.helix_length(m);
    let ell = (16.0 * (1.0 - c.end_loop.z1())).ln() - c.end_loop.beta() * l1;
    (m, l1, ell)
}

/// The solution in physical units from the unknowns y = (b, ℓ/100, s1, m, L1/L) (m itself, not μ).
fn report(
    scene: &GluedScene,
    method: GluedMethod,
    y: &SVector<f64, 5>,
    iterations: usize,
) -> Result<GluedPlectoneme, SolveError> {
    let res = residuals(scene, method, y)?;
    let lt = scene.l_tilde();
    let (b, ell, s1, m, l1) = (y[0], y[1] * ELL_SCALE, y[2], y[3], y[4] * lt);
    let c = Cut::new(b, ell, s1)?;
    let lam = scene.lambda_nm();
    finite_or_overflow("glued::solve", (c.r * lam, (l1 - c.end_loop.extension_deficit_nm()) * lam))?;
    finite_or_overflow("glued::solve", (b * scene.dna.bend_modulus_pn_nm2 / lam, m))?;
    Ok(GluedPlectoneme {
        method,
        b,
        torque_pn_nm: b * scene.dna.bend_modulus_pn_nm2 / lam,
        z1: c.end_loop.z1(),
        ln_z3_minus_1: ell,
        s1_nm: s1 * lam,
        turns: m,
        loop_length_nm: l1 * lam,
        plectoneme_length_nm: 2.0 * c.helix_length(m) * lam,
        radius_nm: c.r * lam,
        pitch_angle_rad: c.alpha,
        loop_writhe: c.end_loop.writhe(),
        extension_nm: (l1 - c.end_loop.extension_deficit_nm()) * lam,
        residuals: [res[0], res[1], res[2], res[3], res[4]],
        iterations,
    })
}

impl GluedPlectoneme {
    /// The free energy G (pN·nm) of this configuration: the sum of `terms` (see [`crate::energy`]).
    pub fn free_energy_pn_nm(
        &self,
        scene: &GluedScene,
        terms: crate::energy::Terms,
    ) -> Result<f64, SolveError> {
        let lam = scene.lambda_nm();
        let st = crate::energy::GluedState {
            cut: Cut::new(self.b, self.ln_z3_minus_1, self.s1_nm / lam)?,
            turns: self.turns,
            loop_length: self.loop_length_nm / lam,
            length: scene.l_tilde(),
            kt: scene.kt(),
        };
        Ok(terms.total(&st)? * lam * scene.force_pn)
    }

    /// Position and unit tangent of the built centreline at arc length u (nm, |u| ≤ L/2, u = 0 at the
    /// loop's apex), with λ = `lambda_nm`: loop core on [0, s1], helix H(σ) = [r cos(Aσ + B), Qσ + D,
    /// r sin(Aσ + B)] (B, D from the cut) on [s1, s1 + L2], then the loop's tail rotated by Θ = A·L2 about the
    /// y axis and shifted by Q·L2 along it; the other half by the two-fold symmetry (x, y, z) → (−x, y, −z).
    pub fn centreline(&self, lambda_nm: f64, u_nm: f64) -> Result<(Vector3<f64>, Vector3<f64>), DomainError> {
        let lam = lambda_nm;
        let u = u_nm / lam;
        let half = self.loop_length_nm / lam * 0.5 + self.plectoneme_length_nm / lam * 0.5;
        if u.is_nan() || u.abs() > half * (1.0 + 1e-12) {
            return Err(DomainError::new("GluedPlectoneme::centreline", "u_nm", u_nm, "|u| ≤ L/2"));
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

/// The free-energy minimum found by [`minimize_free_energy`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct Equilibrium {
    /// The configuration (same fields as the balance/variational solutions).
    pub state: GluedPlectoneme,
    /// G in pN·nm.
    pub free_energy_pn_nm: f64,
    /// Each enabled term's value in pN·nm.
    pub terms: Vec<(String, f64)>,
    /// Scaled KKT residual ‖∇G + Jᵀλ‖∞/max(1, ‖∇G‖∞).
    pub kkt_residual: f64,
    /// ‖c‖∞ of the constraints (tangency, link, length, loop ends).
    pub constraint_residual: f64,
    /// Smallest eigenvalue of the Hessian of the Lagrangian on the constraints' null space (> 0: a minimum).
    pub reduced_hessian_min_eigenvalue: f64,
    /// The corrected pitch-angle equation (eq 25) at the minimizer, from its closed form.
    pub pitch_angle_residual: f64,
    /// The corrected balance equation (eq 17) at the minimizer.
    pub balance_residual: f64,
    /// The torque the free energy itself defines, dG/dΔLk/2π = −λ_link·(G's scale)/2π, in pN·nm (the link
    /// constraint's multiplier λ_link). A Kirchhoff equilibrium has it equal to the twist moment M3
    /// (`state.torque_pn_nm`): the Euler–Lagrange condition that the torque is conjugate to the link.
    pub link_torque_pn_nm: f64,
    /// SQP iterations.
    pub iterations: u64,
    /// argmin's termination reason.
    pub termination: String,
}

/// The constrained free-energy problem of the glued family: unknowns y = (b, ℓ/100, s1, μ, L1/L) with
/// m = μ² (so that the boundary m = 0, the plectoneme-free end loop, is an interior point), objective G/L̃,
/// constraints [eq 13, link, length, loop ends].
struct GluedEnergy<'a> {
    scene: &'a GluedScene,
    terms: crate::energy::Terms,
}

impl GluedEnergy<'_> {
    fn state<D: DualNum<f64> + Copy>(
        &self,
        y: &SVector<D, 5>,
    ) -> Result<crate::energy::GluedState<D>, SolveError> {
        let lt = self.scene.l_tilde();
        let cut = Cut::new(y[0], y[1] * ELL_SCALE, y[2])?;
        Ok(crate::energy::GluedState {
            cut,
            turns: y[3] * y[3],
            loop_length: y[4] * lt,
            length: lt,
            kt: self.scene.kt(),
        })
    }
}

impl crate::solve::ConstrainedProblem<5, 4> for GluedEnergy<'_> {
    fn objective<D: DualNum<f64> + Copy>(&self, y: &SVector<D, 5>) -> Result<D, SolveError> {
        Ok(self.terms.total(&self.state(y)?)? / self.scene.l_tilde())
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, y: &SVector<D, 5>) -> Result<SVector<D, 4>, SolveError> {
        let st = self.state(y)?;
        constraints(self.scene, &st.cut, st.turns, st.loop_length)
    }
    fn objective_and_constraints<D: DualNum<f64> + Copy>(
        &self,
        y: &SVector<D, 5>,
    ) -> Result<(D, SVector<D, 4>), SolveError> {
        // one cut (end loop, position and tangent at s1) for both
        let st = self.state(y)?;
        let g = self.terms.total(&st)? / self.scene.l_tilde();
        Ok((g, constraints(self.scene, &st.cut, st.turns, st.loop_length)?))
    }
    fn bounds(&self) -> (SVector<f64, 5>, SVector<f64, 5>) {
        // b: the tangency point exists for b < 1.1885; s1 on the outer lobe; ℓ = ln(z3 − 1) ∈ (−1e5, −1) (the
        // loop is built from ℓ, so its length λK/β, K = ln 4 − ½ ln m1, stays exact however long it is)
        (
            SVector::from([B_MIN_CUT, -1e3, 0.05, -10.0, 0.0]),
            SVector::from([B_MAX_CUT, -0.01, 12.0, 10.0, 1.5]),
        )
    }
}

/// Upper bound on b inside the glued family: the tangency point of eq 13 (the cut) disappears at the fold
/// b ≈ 1.1885.
const B_MAX_CUT: f64 = 1.188;
/// Lower bound on b inside the glued family (below it the loop is nearly planar and the cut's helix degenerates).
const B_MIN_CUT: f64 = 0.02;

/// Where the SQP on the glued family starts, and what G on a grid of the family says.
struct FamilyStart {
    /// The start: the feasible grid point of lowest G.
    y0: SVector<f64, 5>,
    /// The lowest G of the grid is at its top point b = 1.18, with m > 0: G falls towards the family's edge.
    lowest_at_edge: bool,
}

/// A start on the glued family from the long-rod (homoclinic) closed forms, independent of either closure: at
/// each b of a grid of (0.02, 1.188) (step 0.05 with the top point 1.18, or 0.0225, 0.025, 0.0275 and step
/// 0.01 when that finds fewer than three feasible points) the cut gives s1, r, α and [`long_rod_configuration`] gives m, L̃1 and ℓ; of the
/// feasible points (m > 0, L̃1 > 2s1 + 2, inside the problem's bounds) the start is the one of lowest G (`problem`'s objective, the
/// same G the SQP minimizes). No feasible b is a typed error naming ΔLk.
fn family_start(problem: &GluedEnergy) -> Result<FamilyStart, SolveError> {
    let scene = problem.scene;
    let top = 1.18;
    let point = |b: f64| -> Option<(SVector<f64, 5>, f64)> {
        let s1 = first_tangency_root(b, -700.0).ok()?;
        let c = Cut::new(b, -700.0, s1).ok()?;
        let (m, l1, ell) = long_rod_configuration(scene, &c);
        let y = SVector::from([b, ell / ELL_SCALE, s1, m.sqrt(), l1 / scene.l_tilde()]);
        let g = crate::solve::ConstrainedProblem::objective(problem, &y).ok()?;
        let (lo, hi) = crate::solve::ConstrainedProblem::bounds(problem);
        let inside = (0..5).all(|i| y[i] > lo[i] && y[i] < hi[i]);
        (m > 0.0 && l1 > 2.0 * s1 + 2.0 && inside && g.is_finite()).then_some((y, g))
    };
    let grid = |bs: &mut dyn Iterator<Item = f64>| -> Vec<(SVector<f64, 5>, f64)> {
        bs.filter(|&b| b > B_MIN_CUT && b < B_MAX_CUT).filter_map(point).collect()
    };
    let mut feasible = grid(&mut (1..=23).map(|i| 0.05 * i as f64).chain([top]));
    if feasible.len() < 3 {
        feasible = grid(&mut [0.0225, 0.025, 0.0275].into_iter().chain((3..=118).map(|i| 0.01 * i as f64)));
    }
    let Some(best) = feasible.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_free_energy",
            "delta_lk",
            scene.delta_lk,
            "a link some glued configuration holds at this length and force: none on the grid of b in \
             (0.02, 1.18) has more link than twist and loop writhe (m > 0 turns) with a loop left beyond the \
             cuts (L1 > 2s1 + 2λ)",
        )));
    };
    Ok(FamilyStart { y0: best.0, lowest_at_edge: (best.0[0] - top).abs() < 1e-12 })
}

/// Minimize the zero-temperature free energy G (the sum of `terms`) over the glued family at the scene's
/// force and link, under the constraints (tangency eq 13, link, length, loop ends eq 18b), with argmin's
/// executor running the exact-Hessian SQP of [`crate::solve::sqp`] from a start built from the long-rod
/// closed forms (`family_start`: the feasible point of lowest G on a grid of b, not either closure's solution).
///
/// The result is what the free energy says, not what the paper assumes: for long rods (L̃ > 2kt/c, the
/// long-rod limit) G decreases along the family towards larger b, so the minimum is the end loop without
/// plectoneme (m → 0) where the loop holds the link with a cut, and neither eq 17 nor eq 25 holds there (both
/// residuals are reported); where it does not, G falls to the family's edge and the result is a typed error.
/// See `docs/model.md` §3 and `docs/glued_plectoneme_derivation.md` §5.
pub fn minimize_free_energy(
    scene: &GluedScene,
    terms: crate::energy::Terms,
    options: crate::solve::SqpOptions,
) -> Result<Equilibrium, SolveError> {
    let lam = scene.lambda_nm();
    let lt = scene.l_tilde();
    if scene.delta_lk <= 0.0 {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_free_energy",
            "delta_lk",
            scene.delta_lk,
            "> 0: the glued family is built for positive link; for ΔLk < 0 solve −ΔLk (the mirror image has the \
             same G, shape and extension, and the opposite torque and writhe)",
        )));
    }
    let problem = GluedEnergy { scene, terms };
    let start = family_start(&problem)?;
    let rep = match crate::solve::minimize(&problem, start.y0, options) {
        Ok(rep) => rep,
        // where G on the family's grid is lowest at its top point (m > 0 there), the solver's failure is G
        // falling to the family's edge (the cut's fold), which has no minimum inside the family: say so
        // rather than report a bare non-convergence (docs/model.md §3)
        Err(SolveError::NotConverged { .. } | SolveError::Internal(_)) if start.lowest_at_edge => {
            return Err(SolveError::Domain(DomainError::new(
                "minimize_free_energy",
                "delta_lk",
                scene.delta_lk,
                "a link with a free-energy minimum inside the glued family: here G on the family is lowest at \
                 its edge b = 1.18 with m > 0 turns and falls towards the cut's fold (b ≈ 1.1885, where the \
                 tangency point disappears), so the family has no minimum (the plain end loop would need a \
                 larger b)",
            )))
        }
        Err(e) => return Err(e),
    };
    let y = rep.x;
    let c = Cut::new(y[0], y[1] * ELL_SCALE, y[2])?;
    let st = problem.state(&y)?;
    let e = lam * scene.force_pn; // energy unit F·λ in pN·nm
    let terms_v =
        terms.contributions(&st)?.into_iter().map(|(n, v)| (n.to_string(), v * e)).collect::<Vec<_>>();
    let mut z = y;
    z[3] = y[3] * y[3]; // m = μ²
    Ok(Equilibrium {
        state: report(scene, GluedMethod::Balance, &z, 0)?,
        free_energy_pn_nm: rep.objective * lt * e,
        terms: terms_v,
        kkt_residual: rep.kkt_residual,
        constraint_residual: rep.constraint_residual,
        reduced_hessian_min_eigenvalue: rep.reduced_hessian_min_eigenvalue,
        pitch_angle_residual: c.pitch_residual(),
        balance_residual: c.balance_residual(),
        // L = G/(L̃·Fλ) + λ·c with c_link = link − ΔLk, so dG/dΔLk = −λ_link·L̃·Fλ (pN·nm per turn)
        link_torque_pn_nm: -rep.multipliers[1] * lt * e / (2.0 * PI),
        iterations: rep.iterations,
        termination: rep.termination,
    })
}

/// The plectoneme-free state of the whole molecule: one end loop of length L with both ends along F, carrying
/// the added link as twist plus the loop's writhe (b·L̃/(2π·kt) + W_loop = ΔLk, βL̃/2 = K(m)).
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
    /// G = loop bending + twist − F·extension, in pN·nm.
    pub free_energy_pn_nm: f64,
    /// Newton iterations and final residual.
    pub iterations: usize,
    /// ‖residual‖∞.
    pub residual: f64,
}

/// Solve the plectoneme-free end-loop state (the free-energy minimum of the glued family, see
/// [`minimize_free_energy`]) by Newton on (b, ℓ/100) with an exact Jacobian, from the straight-rod torque.
///
/// The link of the state, b·L̃/(2π·kt) + W_loop(b), goes from 1 (b → 0, a planar loop of writhe 1) to
/// L̃/(π·kt) (b → 2, where the loop shrinks away), with d(link)/db = L̃/(2π·kt) − 1/(πc), c = √(1 − b²/4): for
/// L̃ > 2kt it rises to a maximum at c = 2kt/L̃ (just below b = 2 for DNA) and the state exists for
/// 1 < ΔLk < that maximum; for L̃ ≤ 2kt it falls and the state exists for L̃/(π·kt) < ΔLk < 1. Outside, a
/// typed error says so.
pub fn loop_state(scene: &GluedScene) -> Result<LoopState, SolveError> {
    let (lt, kt) = (scene.l_tilde(), scene.kt());
    let link = |b: f64| b * lt / (2.0 * PI * kt) + (2.0 / PI) * (0.5 * b).acos();
    let (lo, hi) = if lt > 2.0 * kt {
        let c = 2.0 * kt / lt;
        (1.0, link(2.0 * (1.0 - c * c).sqrt()))
    } else {
        (lt / (PI * kt), 1.0)
    };
    if !(scene.delta_lk > lo && scene.delta_lk < hi) {
        return Err(SolveError::Domain(DomainError::new(
            "glued::loop_state",
            "delta_lk",
            scene.delta_lk,
            "between the planar loop's writhe 1 and the largest link b·L/(2π·λ·kt) + W_loop(b) of a loop \
             (b < 2: below the buckling torque), or for L/λ ≤ 2kt between L/(π·λ·kt) and 1",
        )));
    }
    let f = |y: SVector<DualSVec64<2>, 2>| -> Result<SVector<DualSVec64<2>, 2>, SolveError> {
        let one = DualSVec64::<2>::from_re(1.0);
        let lp = EndLoop::with_ln_z3_minus_1(one, one, y[0], y[1] * ELL_SCALE)?;
        let half = lp.half_length_nm().ok_or_else(|| SolveError::Internal("z3 − 1 underflowed".into()))?;
        let link = y[0] * (lt / (2.0 * PI * kt)) + lp.writhe() - scene.delta_lk;
        Ok(SVector::from([link, half * (2.0 / lt) - 1.0]))
    };
    // start: twist carries ΔLk less a half-turn of loop writhe; ℓ from K ≈ ln(4/√m1) = βL̃/2
    // start: the long-rod link equation solved by bisection on its monotone branch (b < the maximum's b for
    // L̃ > 2kt, where the link rises from 1; all of (0, 2) otherwise, where it falls)
    let top = if lt > 2.0 * kt { 2.0 * (1.0 - (2.0 * kt / lt).powi(2)).sqrt() } else { 2.0 };
    let rising = lt > 2.0 * kt;
    let (mut blo, mut bhi) = (0.0, top);
    for _ in 0..60 {
        let mid = 0.5 * (blo + bhi);
        if (link(mid) < scene.delta_lk) == rising {
            blo = mid
        } else {
            bhi = mid
        }
    }
    let b0 = (0.5 * (blo + bhi)).clamp(1e-3, 1.999);
    let c0 = (1.0 - b0 * b0 / 4.0).sqrt();
    let ell0 = (16.0 * 2.0 * c0 * c0).ln() - c0 * lt;
    let rep = newton(f, SVector::from([b0, ell0 / ELL_SCALE]), 1e-13, 80)?;
    let (b, ell) = (rep.x[0], rep.x[1] * ELL_SCALE);
    let lp = EndLoop::with_ln_z3_minus_1(1.0, 1.0, b, ell)?;
    let lam = scene.lambda_nm();
    let deficit = lp.extension_deficit_nm();
    let g = lp.bending_energy_pn_nm() + b * b * lt / (2.0 * kt) - (lt - deficit);
    finite_or_overflow("glued::loop_state", ((lt - deficit) * lam, g * lam * scene.force_pn))?;
    Ok(LoopState {
        b,
        torque_pn_nm: b * scene.dna.bend_modulus_pn_nm2 / lam,
        ln_z3_minus_1: ell,
        writhe: lp.writhe(),
        extension_nm: (lt - deficit) * lam,
        free_energy_pn_nm: g * lam * scene.force_pn,
        iterations: rep.iterations,
        residual: rep.residual,
    })
}

/// The straight twisted rod (no loop): torque M3 = 2π·Kt·ΔLk/L, extension L, G = M3²L/(2Kt) − F·L. It is a
/// zero-temperature equilibrium while M3 < 2√(Kb·F) (b < 2, the classical buckling torque); beyond, a typed
/// error.
pub fn straight_state(scene: &GluedScene) -> Result<(f64, f64), SolveError> {
    let (lt, kt) = (scene.l_tilde(), scene.kt());
    let b = 2.0 * PI * kt * scene.delta_lk / lt;
    if b >= 2.0 {
        return Err(SolveError::Domain(DomainError::new(
            "glued::straight_state",
            "delta_lk",
            scene.delta_lk,
            "below L/(π·λ·Kt/Kb): the straight rod buckles at M3 = 2√(Kb·F)",
        )));
    }
    let lam = scene.lambda_nm();
    finite_or_overflow(
        "glued::straight_state",
        (b * scene.dna.bend_modulus_pn_nm2 / lam, (b * b * lt / (2.0 * kt) - lt) * lam * scene.force_pn),
    )
}

/// Results that overflow f64 (absurd but representable inputs) become a typed error, never ±∞ or NaN.
fn finite_or_overflow(f: &'static str, v: (f64, f64)) -> Result<(f64, f64), SolveError> {
    if v.0.is_finite() && v.1.is_finite() {
        Ok(v)
    } else {
        Err(SolveError::Domain(DomainError::new(
            f,
            "scene",
            f64::INFINITY,
            "inputs whose results are representable in f64",
        )))
    }
}

/// d(extension)/d(ΔLk) of a glued solution, in nm/turn, by implicit differentiation of its five equations:
/// the link residual is the only one that depends on ΔLk (∂/∂ΔLk = −1), so dy/dΔLk = J⁻¹·e_link with J the
/// exact dual-number Jacobian, and the slope is ∇(extension)·dy. No finite differences.
pub fn slope_nm_per_turn(scene: &GluedScene, p: &GluedPlectoneme) -> Result<f64, SolveError> {
    let lam = scene.lambda_nm();
    let lt = scene.l_tilde();
    let y = SVector::from([
        p.b,
        p.ln_z3_minus_1 / ELL_SCALE,
        p.s1_nm / lam,
        p.turns,
        p.loop_length_nm / lam / lt,
    ]);
    let (_, j) = num_dual::jacobian(|v| residuals(scene, p.method, &v), &y)?;
    let dy = j
        .lu()
        .solve(&SVector::<f64, 5>::from([0.0, 0.0, 1.0, 0.0, 0.0]))
        .ok_or_else(|| SolveError::Internal("singular Jacobian in the glued slope".into()))?;
    let (_, dz) = num_dual::gradient(
        |v: SVector<_, 5>| -> Result<_, SolveError> {
            let lp = EndLoop::with_ln_z3_minus_1(v[0] * 0.0 + 1.0, v[0] * 0.0 + 1.0, v[0], v[1] * ELL_SCALE)?;
            Ok((v[4] * lt - lp.extension_deficit_nm()) * lam)
        },
        &y,
    )?;
    Ok(dz.dot(&dy))
}
