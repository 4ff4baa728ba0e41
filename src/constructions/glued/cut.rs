//! The glued plectoneme's geometry (paper §4, corrected; derivation in `docs/glued_plectoneme_derivation.md`):
//! the end loop ([`EndLoop`], dimensionless: λ = √(Kb/F) = 1, Kb = F = 1, b = M3·λ/Kb) is cut at ±s1 where the
//! distance from its two-fold (y) axis is stationary (eq 13), and two helices about the y axis continue it:
//! r = √(X² + Z²), Q = Y′, A = (X·Z′ − Z·X′)/r² (signed, from tangent continuity), |α| = atan(|Q|/(|A|r)),
//! Frenet torsion τ = −A·Q (left-handed superhelix for b > 0).
//!
//! **The family of cuts.** For the homoclinic loop the tangency points (X·X′ + Z·Z′ = 0) form one smooth curve
//! in s1 (≈ 0.881 to 1.915). Along it b rises to a fold, b* ≈ 1.1886 at s1* ≈ 1.428 ([`fold`]), and falls
//! again: below the fold each b has two cuts, the *first root* (X² + Z² at a local maximum, the outer lobe) and
//! the *second root* (a local minimum) ([`tangency_roots`]).
use crate::error::{DomainError, SolveError};
use crate::numerics::newton;
use crate::rod::EndLoop;
use nalgebra::{SVector, Vector3};
use num_dual::{Dual, DualNum, DualSVec64};
use std::f64::consts::PI;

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

/// ln(z3 − 1) of a loop that is homoclinic to round-off everywhere the cut is used.
pub const ELL_HOMOCLINIC: f64 = -700.0;

/// The roots of the tangency function (eq 13) on s > 0 for the loop (b, ℓ = ln(z3 − 1)), in increasing s: the
/// first (outer lobe) and, below the fold, the second; found by a scan in steps of 0.02 up to s = 12 and
/// bisection (60 halvings). Above the fold (b > b* ≈ 1.1886) there is none; within about 1e-4 of b* below it the
/// two roots lie inside one scan step and neither is found ([`fold`] gives the cut there).
pub fn tangency_roots(b: f64, ell: f64) -> Result<Vec<f64>, SolveError> {
    let t = |s: f64| Cut::new(b, ell, s).map(|c| c.tangency());
    let mut roots = Vec::with_capacity(2);
    let mut prev = (0.02, t(0.02)?);
    let mut s = 0.04;
    while s < 12.0 && roots.len() < 2 {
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
            roots.push(0.5 * (lo + hi));
        }
        prev = (s, f);
        s += 0.02;
    }
    Ok(roots)
}

/// The first root of the tangency function ([`tangency_roots`]); none (b above the fold) is an error.
pub fn first_tangency_root(b: f64, ell: f64) -> Result<f64, SolveError> {
    tangency_roots(b, ell)?.first().copied().ok_or_else(|| {
        SolveError::Domain(DomainError::new(
            "first_tangency_root",
            "b",
            b,
            "below the fold of the cut family (b* ≈ 1.1886): no tangency point on the loop otherwise",
        ))
    })
}

/// The fold of the family of cuts of the homoclinic loop: (b*, s1*) where the two tangency roots meet, the
/// largest b with a cut, from Newton on [T, ∂T/∂s] = 0 (T = X·X′ + Z·Z′, exact dual derivatives in s).
pub fn fold() -> Result<(f64, f64), SolveError> {
    let f = |v: SVector<DualSVec64<2>, 2>| -> Result<SVector<DualSVec64<2>, 2>, SolveError> {
        let ell = DualSVec64::<2>::from(ELL_HOMOCLINIC);
        let (t, dt) = num_dual::first_derivative(
            |s| Cut::new(Dual::from_re(v[0]), Dual::from_re(ell), s).map(|c| c.tangency()),
            v[1],
        )?;
        Ok(SVector::from([t, dt]))
    };
    let r = newton(f, SVector::from([1.188, 1.43]), 1e-14, 50)?;
    Ok((r.x[0], r.x[1]))
}
