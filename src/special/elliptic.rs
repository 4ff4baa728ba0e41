//! Legendre's elliptic integrals in the parameter m = k² (Abramowitz & Stegun 17; DLMF §19.2), built on
//! Carlson's symmetric integrals (DLMF §19.25), with entry points taking the complementary parameter
//! m1 = 1 − m so that m → 1 keeps full relative accuracy (m1 down to the smallest normal f64).
//!
//! * K(m) = R_F(0, m1, 1)                                                     (DLMF 19.25.1)
//! * E(m) = (m1/3)·[R_D(0, m1, 1) + R_D(0, 1, m1)]  (no cancellation as m → 1)  (DLMF 19.25.1)
//! * Π(n|m) = K(m) + (n/3)·R_J(0, m1, 1, 1 − n)                               (DLMF 19.25.2)
//! * F(φ|m) = s·R_F(c², Δ², 1),  s = sin φ, c = cos φ, Δ² = c² + m1·s²          (DLMF 19.25.5)
//! * E(φ|m) = s·R_F(c², Δ², 1) − (m/3)·s³·R_D(c², Δ², 1)  for m ≤ ½, and
//!   E(φ|m) = m1·F(φ|m) + (m·m1/3)·s³·R_D(c², 1, Δ²) + m·s·c/Δ  for m > ½ (all terms positive; DLMF 19.25.10)
//! * Π(n; φ|m) = s·R_F(c², Δ², 1) + (n/3)·s³·R_J(c², Δ², 1, 1 − n·s²)          (DLMF 19.25.14)
//!
//! For |φ| > π/2 the quasi-periodicity F(φ + jπ) = F(φ) + 2jK (likewise E, Π) reduces φ to [−π/2, π/2].
//! Π is the integral ∫₀^φ dθ / ((1 − n sin²θ) √(1 − m sin²θ)) (A&S / mpmath sign convention for n).
use super::carlson::{ln0, rd, rd_roots, rf, rf_roots, rj, rj_roots};
use super::lift::{lift, worth_lifting};
use crate::error::DomainError;
use num_dual::DualNum;
use std::f64::consts::PI;

fn check_m1(f: &'static str, m1: f64) -> Result<(), DomainError> {
    if m1.is_finite() && (0.0..=1.0).contains(&m1) {
        Ok(())
    } else {
        Err(DomainError::new(f, "m1", m1, "[0, 1] (m1 = 1 − m)"))
    }
}

fn check_m(f: &'static str, m: f64) -> Result<(), DomainError> {
    if m.is_finite() && (0.0..=1.0).contains(&m) {
        Ok(())
    } else {
        Err(DomainError::new(f, "m", m, "[0, 1]"))
    }
}

fn check_phi(f: &'static str, phi: f64) -> Result<(), DomainError> {
    if phi.is_finite() {
        Ok(())
    } else {
        Err(DomainError::new(f, "phi", phi, "finite real"))
    }
}

/// Split |φ| = jπ + r with r ∈ (−π/2, π/2]; returns (sign of φ, j, r). The integrals are odd in φ, so the
/// caller applies the sign; j is chosen so that float(π/2) itself is not reduced (which would turn F(π/2 − δ)
/// into 2K − F(π/2 + δ − π), a cancellation as m → 1).
fn reduce_phi<D: DualNum<f64> + Copy>(phi: D) -> (f64, f64, D) {
    let sign = if phi.re() < 0.0 { -1.0 } else { 1.0 };
    let a = phi * sign;
    let j = (a.re() / PI - 0.5).ceil().max(0.0);
    (sign, j, if j == 0.0 { a } else { a - j * PI })
}

/// Incomplete integrals from sin φ, cos φ and Δ = √(1 − m sin²φ) for |φ| ≤ π/2 (c ≥ 0). Callers that already
/// hold sn, cn, dn (the rod) use these directly, which avoids forming cos φ near φ = π/2 by cancellation.
pub(crate) fn f_scd<D: DualNum<f64> + Copy>(s: D, c: D, d: D) -> D {
    if s.re() == 0.0 {
        return s; // F = s + O(s³); exact through the dual part at s = 0
    }
    s * rf_roots(c * c, d * d, D::one(), Some((c, d, D::one())))
}

/// E(φ|m) from sin, cos, Δ and the parameter pair (m, m1); see the module documentation for the two forms.
pub(crate) fn e_scd<D: DualNum<f64> + Copy>(s: D, c: D, d: D, m: D, m1: D) -> D {
    if s.re() == 0.0 {
        return s;
    }
    let (c2, d2) = (c * c, d * d);
    let s3 = s * s * s;
    let one = D::one();
    let roots = Some((c, d, one));
    if m.re() <= 0.5 {
        s * rf_roots(c2, d2, one, roots) - m * s3 * rd_roots(c2, d2, one, roots) / 3.0
    } else if c.re() == 0.0 || d.re() == 0.0 {
        // φ = ±π/2: the complete integral, sign of s.
        let e = (m1 / 3.0) * (rd(D::zero(), m1, D::one()) + rd(D::zero(), D::one(), m1));
        if s.re() < 0.0 {
            -e
        } else {
            e
        }
    } else {
        m1 * s * rf_roots(c2, d2, one, roots)
            + m * m1 * s3 * rd_roots(c2, one, d2, Some((c, one, d))) / 3.0
            + m * s * c / d
    }
}

/// Π(n; φ|m) from sin, cos, Δ (requires 1 − n s² > 0).
pub(crate) fn pi_scd<D: DualNum<f64> + Copy>(n: D, s: D, c: D, d: D) -> D {
    if s.re() == 0.0 {
        return s;
    }
    let (c2, d2, s2) = (c * c, d * d, s * s);
    let roots = Some((c, d, D::one()));
    s * rf_roots(c2, d2, D::one(), roots)
        + n * s2 * s * rj_roots(c2, d2, D::one(), -n * s2 + 1.0, roots) / 3.0
}

/// Below this m1 the logarithmic expansions about m = 1 are used for K and E (A&S 17.3.34, 17.3.36, to m1⁶):
/// K = Σ a_n m1ⁿ (L − b_n), E = 1 + Σ a_n·2n/(2n − 1)·m1ⁿ (L − b_n + 1/((2n − 1)2n)), L = ln(4/√m1),
/// a_n = ((2n − 1)!!/(2n)!!)², b_n = Σ_{j≤n} 2/((2j − 1)2j). The first omitted terms, O(m1⁷ ln m1), are below
/// 1e-19 relative at the threshold, also in the first and second m1-derivatives; above it the Carlson forms'
/// derivative cancellation (≈ eps/(m1·L)) is below 3e-14. Their dual parts do not overflow as m1 → 1e-300.
const LOG_EXPANSION_M1: f64 = 1e-3;

/// (a_n, b_n) of the expansions above, n = 0..6 (a_0 = 1, b_0 = 0).
const LOG_SERIES: [(f64, f64); 7] = [
    (1.0, 0.0),
    (0.25, 1.0),
    (9.0 / 64.0, 7.0 / 6.0),
    (25.0 / 256.0, 37.0 / 30.0),
    (1225.0 / 16384.0, 533.0 / 420.0),
    (3969.0 / 65536.0, 1627.0 / 1260.0),
    (53361.0 / 1048576.0, 18107.0 / 13860.0),
];

/// K from the complementary parameter, unchecked (m1 > 0).
pub(crate) fn k_comp<D: DualNum<f64> + Copy>(m1: D) -> D {
    if worth_lifting::<D, 1>() {
        return lift([m1], |[x]| [k_comp(x)])[0];
    }
    if m1.re() < LOG_EXPANSION_M1 {
        let l = -ln0(m1) * 0.5 + 4f64.ln();
        return LOG_SERIES.iter().rev().fold(D::zero(), |acc, &(a, b)| acc * m1 + (l - b) * a);
    }
    rf(D::zero(), m1, D::one())
}

/// K from the complementary parameter m1 and its logarithm ln m1 given separately (unchecked, m1 > 0): for
/// m1 < 1e-3 the logarithmic series K = Σ (ln(4/√m1) − b_i)·a_i·m1^i with the given ln m1, so that a dual m1
/// far below √(f64::MIN_POSITIVE) (the long rod's z3 − 1 = e^ℓ, ℓ < −354) keeps exact derivatives: forming
/// ln m1 from m1 would square its derivative parts, which underflow, against 1/m1², which overflows.
pub(crate) fn k_comp_ln<D: DualNum<f64> + Copy>(m1: D, ln_m1: D) -> D {
    if m1.re() < LOG_EXPANSION_M1 {
        let l = -ln_m1 * 0.5 + 4f64.ln();
        return LOG_SERIES.iter().rev().fold(D::zero(), |acc, &(a, b)| acc * m1 + (l - b) * a);
    }
    k_comp(m1)
}

/// E from the complementary parameter, unchecked (m1 ≥ 0).
pub(crate) fn e_comp<D: DualNum<f64> + Copy>(m1: D) -> D {
    if worth_lifting::<D, 1>() {
        return lift([m1], |[x]| [e_comp(x)])[0];
    }
    if m1.re() == 0.0 {
        return D::one() + m1 * 0.0;
    }
    if m1.re() < LOG_EXPANSION_M1 {
        let l = -ln0(m1) * 0.5 + 4f64.ln();
        let sum = LOG_SERIES[1..].iter().enumerate().rev().fold(D::zero(), |acc, (i, &(a, b))| {
            let n = (i + 1) as f64;
            let q = 2.0 * n / (2.0 * n - 1.0);
            acc * m1 + (l - b + 1.0 / ((2.0 * n - 1.0) * 2.0 * n)) * (a * q)
        });
        return sum * m1 + 1.0;
    }
    (m1 / 3.0) * (rd(D::zero(), m1, D::one()) + rd(D::zero(), D::one(), m1))
}

/// Π(n|m) from the complementary parameter, unchecked (m1 > 0, n < 1).
pub(crate) fn pi_comp<D: DualNum<f64> + Copy>(n: D, m1: D) -> D {
    if worth_lifting::<D, 2>() {
        return lift([n, m1], |[a, b]| [pi_comp(a, b)])[0];
    }
    rf(D::zero(), m1, D::one()) + n * rj(D::zero(), m1, D::one(), -n + 1.0) / 3.0
}

/// (s, c, Δ) of a reduced amplitude r ∈ [−π/2, π/2] with Δ² = c² + m1·s² for m > ½ (no cancellation as
/// m → 1) and Δ² = 1 − m·s² for m ≤ ½ (whose dual parts stay exact as m → 0).
fn scd<D: DualNum<f64> + Copy>(r: D, m: D, m1: D) -> (D, D, D) {
    let (s, c) = r.sin_cos();
    let c = if c.re() < 0.0 { D::zero() } else { c };
    let d2 = if m.re() > 0.5 { c * c + m1 * s * s } else { -m * s * s + 1.0 };
    (s, c, d2.sqrt())
}

/// Complete and incomplete Legendre elliptic integrals, as an extension trait on the first argument.
pub trait Elliptic: DualNum<f64> + Copy {
    /// Complete integral of the first kind K(m) (self = m ∈ [0, 1)).
    fn ellip_k(self) -> Result<Self, DomainError> {
        check_m("ellip_k", self.re())?;
        (-self + 1.0).ellip_k_comp().map_err(|_| DomainError::new("ellip_k", "m", self.re(), "[0, 1)"))
    }

    /// K(1 − m1) from the complementary parameter (self = m1 ∈ (0, 1]); accurate for m1 down to 1e-300.
    fn ellip_k_comp(self) -> Result<Self, DomainError> {
        check_m1("ellip_k_comp", self.re())?;
        if self.re() == 0.0 {
            return Err(DomainError::new("ellip_k_comp", "m1", 0.0, "(0, 1] (K diverges at m1 = 0)"));
        }
        Ok(k_comp(self))
    }

    /// Complete integral of the second kind E(m) (self = m ∈ [0, 1]).
    fn ellip_e(self) -> Result<Self, DomainError> {
        check_m("ellip_e", self.re())?;
        Ok(e_comp(-self + 1.0))
    }

    /// E(1 − m1) from the complementary parameter (self = m1 ∈ [0, 1]).
    fn ellip_e_comp(self) -> Result<Self, DomainError> {
        check_m1("ellip_e_comp", self.re())?;
        Ok(e_comp(self))
    }

    /// Complete integral of the third kind Π(n|m) (self = n < 1, m ∈ [0, 1)).
    fn ellip_pi(self, m: Self) -> Result<Self, DomainError> {
        check_m("ellip_pi", m.re())?;
        self.ellip_pi_comp(-m + 1.0).map_err(|e| {
            if e.argument == "m1" {
                DomainError::new("ellip_pi", "m", m.re(), "[0, 1)")
            } else {
                e
            }
        })
    }

    /// Π(n|1 − m1) from the complementary parameter (self = n < 1, m1 ∈ (0, 1]).
    fn ellip_pi_comp(self, m1: Self) -> Result<Self, DomainError> {
        check_m1("ellip_pi_comp", m1.re())?;
        if m1.re() == 0.0 {
            return Err(DomainError::new("ellip_pi_comp", "m1", 0.0, "(0, 1] (Π diverges at m1 = 0)"));
        }
        if !self.re().is_finite() || self.re() >= 1.0 {
            return Err(DomainError::new("ellip_pi_comp", "n", self.re(), "(−∞, 1), finite"));
        }
        Ok(pi_comp(self, m1))
    }

    /// Incomplete integral of the first kind F(φ|m) (self = φ, any finite real; m ∈ [0, 1], m = 1 only for
    /// |φ| < π/2).
    fn ellip_f(self, m: Self) -> Result<Self, DomainError> {
        check_m("ellip_f", m.re())?;
        f_impl("ellip_f", self, m, -m + 1.0)
    }

    /// F(φ|1 − m1) from the complementary parameter.
    fn ellip_f_comp(self, m1: Self) -> Result<Self, DomainError> {
        check_m1("ellip_f_comp", m1.re())?;
        f_impl("ellip_f_comp", self, -m1 + 1.0, m1)
    }

    /// Incomplete integral of the second kind E(φ|m) (self = φ, any finite real; m ∈ [0, 1]).
    fn ellip_e_inc(self, m: Self) -> Result<Self, DomainError> {
        check_m("ellip_e_inc", m.re())?;
        e_inc_impl("ellip_e_inc", self, m, -m + 1.0)
    }

    /// E(φ|1 − m1) from the complementary parameter.
    fn ellip_e_inc_comp(self, m1: Self) -> Result<Self, DomainError> {
        check_m1("ellip_e_inc_comp", m1.re())?;
        e_inc_impl("ellip_e_inc_comp", self, -m1 + 1.0, m1)
    }

    /// Incomplete integral of the third kind Π(n; φ|m) (self = φ; requires n·sin²φ < 1, and n < 1 when
    /// |φ| > π/2; m ∈ [0, 1]).
    fn ellip_pi_inc(self, n: Self, m: Self) -> Result<Self, DomainError> {
        check_m("ellip_pi_inc", m.re())?;
        pi_inc_impl("ellip_pi_inc", self, n, m, -m + 1.0)
    }

    /// Π(n; φ|1 − m1) from the complementary parameter.
    fn ellip_pi_inc_comp(self, n: Self, m1: Self) -> Result<Self, DomainError> {
        check_m1("ellip_pi_inc_comp", m1.re())?;
        pi_inc_impl("ellip_pi_inc_comp", self, n, -m1 + 1.0, m1)
    }
}

fn f_impl<D: DualNum<f64> + Copy>(f: &'static str, phi: D, m: D, m1: D) -> Result<D, DomainError> {
    check_phi(f, phi.re())?;
    let (sign, j, r) = reduce_phi(phi);
    let (s, c, d) = scd(r, m, m1);
    if d.re() == 0.0 || (j != 0.0 && m1.re() == 0.0) {
        return Err(DomainError::new(f, "phi", phi.re(), "|φ| < π/2 when m = 1 (F diverges)"));
    }
    let v = f_scd(s, c, d);
    Ok((if j == 0.0 { v } else { v + k_comp(m1) * (2.0 * j) }) * sign)
}

fn e_inc_impl<D: DualNum<f64> + Copy>(f: &'static str, phi: D, m: D, m1: D) -> Result<D, DomainError> {
    check_phi(f, phi.re())?;
    let (sign, j, r) = reduce_phi(phi);
    let (s, c, d) = scd(r, m, m1);
    let v = e_scd(s, c, d, m, m1);
    Ok((if j == 0.0 { v } else { v + e_comp(m1) * (2.0 * j) }) * sign)
}

fn pi_inc_impl<D: DualNum<f64> + Copy>(f: &'static str, phi: D, n: D, m: D, m1: D) -> Result<D, DomainError> {
    check_phi(f, phi.re())?;
    if !n.re().is_finite() {
        return Err(DomainError::new(f, "n", n.re(), "finite, n·sin²φ < 1"));
    }
    let (sign, j, r) = reduce_phi(phi);
    let (s, c, d) = scd(r, m, m1);
    let p = 1.0 - n.re() * s.re() * s.re();
    if p.is_nan() || p <= 0.0 {
        return Err(DomainError::new(f, "n", n.re(), "n·sin²φ < 1"));
    }
    if d.re() == 0.0 || (j != 0.0 && (m1.re() == 0.0 || n.re() >= 1.0)) {
        return Err(DomainError::new(f, "phi", phi.re(), "|φ| < π/2 when m = 1 or n ≥ 1 (Π diverges)"));
    }
    let v = pi_scd(n, s, c, d);
    Ok((if j == 0.0 { v } else { v + pi_comp(n, m1) * (2.0 * j) }) * sign)
}

impl<D: DualNum<f64> + Copy> Elliptic for D {}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Closed forms: K(0) = E(0) = π/2; E(1) = 1; F(φ|0) = φ; E(φ|1) = sin φ; Π(0|m) = K(m);
    // K(1/2) = Γ(1/4)²/(4√π). Tolerance 1e-15: a few roundings.
    #[test]
    fn closed_forms() {
        use std::f64::consts::FRAC_PI_2;
        assert_relative_eq!(0.0.ellip_k().unwrap(), FRAC_PI_2, max_relative = 1e-15);
        assert_relative_eq!(0.0.ellip_e().unwrap(), FRAC_PI_2, max_relative = 1e-15);
        assert_relative_eq!(1.0.ellip_e().unwrap(), 1.0, max_relative = 1e-15);
        assert_relative_eq!(0.7.ellip_f(0.0).unwrap(), 0.7, max_relative = 1e-15);
        assert_relative_eq!(0.7.ellip_e_inc(1.0).unwrap(), 0.7f64.sin(), max_relative = 1e-15);
        assert_relative_eq!(0.0.ellip_pi(0.3).unwrap(), 0.3.ellip_k().unwrap(), max_relative = 1e-15);
        let gamma_quarter: f64 = 3.625_609_908_221_908;
        assert_relative_eq!(
            0.5.ellip_k().unwrap(),
            gamma_quarter * gamma_quarter / (4.0 * std::f64::consts::PI.sqrt()),
            max_relative = 1e-15
        );
        // Quasi-periodicity
        let k = 0.3.ellip_k().unwrap();
        assert_relative_eq!(PI.ellip_f(0.3).unwrap(), 2.0 * k, max_relative = 1e-15);
    }
}
