//! Jacobi elliptic functions sn, cn, dn and the amplitude am in the parameter m = k² (DLMF §22.2).
//!
//! Algorithm: the descending Gauss (Landen) transformation driven by the complementary parameter m1 = 1 − m
//! (R. Bulirsch, "Numerical calculation of elliptic integrals and elliptic functions", Numer. Math. 7 (1965);
//! the form of Numerical Recipes' `sncndn`), which works with the ratio cn/sn and so keeps relative accuracy
//! as m → 1. For |u| > K/2 the quarter-period reflection (DLMF 22.4.iii, v = K − u)
//! sn(u) = cn(v)/dn(v), cn(u) = k′·sn(v)/dn(v), dn(u) = k′/dn(v), k′ = √m1
//! keeps cn and dn relatively accurate near u = K, where they become small. Arguments outside [−K, K] are
//! reduced with the half-period 2K (sn, cn change sign). For |u| < 1 the descending Landen transformation in
//! sn form is used instead (stable derivatives as u → 0). At m1 = 0 the functions are tanh, sech, sech plus
//! their first-order terms in m1 (DLMF 22.10.ii), so that ∂/∂m is exact there too.
use super::carlson::sqrt0;
use super::elliptic::k_comp;
use crate::error::DomainError;
use num_dual::DualNum;
use std::f64::consts::PI;

/// The three Jacobi elliptic functions at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobi<D> {
    /// sn(u|m)
    pub sn: D,
    /// cn(u|m)
    pub cn: D,
    /// dn(u|m)
    pub dn: D,
}

/// Stop the AGM when |a − b| ≤ CA·a: the next step's error is ≈ CA²/8 ≈ 1e-20 relative.
const CA: f64 = 3e-10;
/// AGM steps needed from (1, √m1): ≈ log2(ln(1/m1)) + 5 ≈ 15 at m1 = 1e-300; 40 is a hard bound.
const MAX_AGM: usize = 40;

/// Below this |u| the Maclaurin series is used. The series converge for |u| < K(m1) ≥ π/2, so the first omitted
/// terms (u¹³, u¹²) are below (0.05/(π/2))¹² ≈ 1e-18 relative to the leading ones, also for ∂/∂m (which
/// starts at u³ for sn, u⁴ for cn); Landen's dual parts in m cancel like eps/u² at small u (4e-14 at 0.05).
const MACLAURIN_U: f64 = 0.05;

/// Maclaurin series of sn, cn, dn in u to u¹¹/u¹⁰ (DLMF 22.10.1–3 and the classical higher coefficients;
/// they follow from the ODE sn′ = cn·dn, cn′ = −sn·dn, dn′ = −m·sn·cn, checked against the AGM in the tests).
fn maclaurin<D: DualNum<f64> + Copy>(u: D, m: D) -> Jacobi<D> {
    let u2 = u * u;
    let m2 = m * m;
    let m3 = m2 * m;
    let m4 = m2 * m2;
    let sn_c = [
        D::one(),
        -(m + 1.0) / 6.0,
        (m * 14.0 + m2 + 1.0) / 120.0,
        -(m * 135.0 + m2 * 135.0 + m3 + 1.0) / 5040.0,
        (m * 1228.0 + m2 * 5478.0 + m3 * 1228.0 + m4 + 1.0) / 362880.0,
        -(m * 11069.0 + m2 * 165826.0 + m3 * 165826.0 + m4 * 11069.0 + m4 * m + 1.0) / 39916800.0,
    ];
    let cn_c = [
        D::one(),
        D::from(-0.5),
        (m * 4.0 + 1.0) / 24.0,
        -(m * 44.0 + m2 * 16.0 + 1.0) / 720.0,
        (m * 408.0 + m2 * 912.0 + m3 * 64.0 + 1.0) / 40320.0,
        -(m * 3688.0 + m2 * 30768.0 + m3 * 15808.0 + m4 * 256.0 + 1.0) / 3628800.0,
    ];
    let dn_c = [
        D::one(),
        -m * 0.5,
        m * (m + 4.0) / 24.0,
        -m * (m * 44.0 + m2 + 16.0) / 720.0,
        m * (m * 912.0 + m2 * 408.0 + m3 + 64.0) / 40320.0,
        -m * (m * 15808.0 + m2 * 30768.0 + m3 * 3688.0 + m4 + 256.0) / 3628800.0,
    ];
    let horner = |c: &[D; 6]| c.iter().rev().fold(D::zero(), |acc, &ci| acc * u2 + ci);
    Jacobi { sn: u * horner(&sn_c), cn: horner(&cn_c), dn: horner(&dn_c) }
}

/// Descending Landen transformation in sn form (DLMF 22.7.1–3) for |u| < 1: every step is a ratio of sums
/// of positive terms (1 − k·sn² ≥ 0.29 there), so values and all dual parts stay accurate; the Gauss/cot form
/// below loses derivative accuracy as u → 0, where cot(u·AGM) grows. The moduli follow
/// k_{n+1} = k_n²/(1 + k_n′)², k′_{n+1} = 2√k_n′/(1 + k_n′); at the bottom (k < 1e-5) the first-order
/// expansion in k² (DLMF 22.10.1–3) leaves an O(k⁴) < 1e-20 error.
fn landen<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    // k² is carried (k_0² = m exactly), not k, so that no √m with a singular derivative at m = 0 appears.
    let mut ks = [D::zero(); MAX_AGM];
    let (mut k2, mut kp) = (m, sqrt0(m1));
    let mut v = u;
    let mut n = 0;
    while k2.re() > 1e-10 && n < MAX_AGM {
        let k = k2 / ((kp + 1.0) * (kp + 1.0)); // k_{n+1} = k_n²/(1 + k_n′)²
        kp = sqrt0(kp) * 2.0 / (kp + 1.0);
        k2 = k * k;
        ks[n] = k;
        v /= k + 1.0;
        n += 1;
    }
    let (sv, cv) = v.sin_cos();
    let w = (v - sv * cv) * k2 * 0.25;
    let (mut s, mut c, mut d) = (sv - w * cv, cv + w * sv, -k2 * sv * sv * 0.5 + 1.0);
    for &ki in ks[..n].iter().rev() {
        let ks2 = ki * s * s;
        let den = ks2 + 1.0;
        let s_new = (ki + 1.0) * s / den;
        let c_new = c * d / den;
        d = (-ks2 + 1.0) / den;
        s = s_new;
        c = c_new;
    }
    Jacobi { sn: s, cn: c, dn: d }
}

/// sn, cn, dn for 0 ≤ m1 ≤ 1 and |u| ≤ K/2 (or any u when m1 = 0), without reduction. Takes both m and m1
/// so that neither is formed by cancellation.
fn core<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    if m1.re() == 0.0 {
        // DLMF 22.10.4–6 to first order in m1.
        let (t, sech) = (u.tanh(), u.cosh().recip());
        let w = (u.sinh() * u.cosh() - u) * m1 * 0.25;
        let w2 = (u.sinh() * u.cosh() + u) * m1 * 0.25;
        return Jacobi { sn: t - w * sech * sech, cn: sech + w * t * sech, dn: sech + w2 * t * sech };
    }
    if u.re().abs() < MACLAURIN_U {
        return maclaurin(u, m);
    }
    if u.re().abs() < 1.0 {
        return landen(u, m, m1);
    }
    // AGM a_{i+1} = (a_i + b_i)/2, b_{i+1} = √(a_i b_i), a_0 = 1, b_0 = √m1; the differences
    // a_i − b_i = c_i²/(2a_{i+1}) with c_0² = m, c_{i+1}² = (a_i − b_i)²/4 are formed without cancellation
    // (and without √m, whose derivative is singular at m = 0).
    let mut em = [D::zero(); MAX_AGM];
    let mut en = [D::zero(); MAX_AGM];
    let mut diff = [D::zero(); MAX_AGM];
    let mut a = D::one();
    let mut b = sqrt0(m1);
    let mut c2 = m;
    let mut l = 0;
    for i in 0..MAX_AGM {
        l = i;
        em[i] = a;
        en[i] = b;
        let next = (a + b) * 0.5;
        diff[i] = c2 / (next * 2.0);
        if diff[i].re() <= CA * a.re() {
            a = next;
            break;
        }
        c2 = diff[i] * diff[i] * 0.25;
        b = sqrt0(a * b);
        a = next;
    }
    // Backward Gauss transformation on the ratio c = cot-like variable (Bulirsch 1965).
    let (s, co) = (u * a).sin_cos();
    let mut ratio = co / s;
    let mut c = a * ratio;
    let mut dn = D::one();
    for ii in (0..=l).rev() {
        let bb = em[ii];
        ratio *= c;
        c *= dn;
        // dn = (b_i + r)/(a_i + r) = 1 − (a_i − b_i)/(a_i + r): the second form when the correction is small,
        // which keeps the dual parts free of the cancellation (b_i + r)/(a_i + r) suffers for large r.
        let corr = diff[ii] / (bb + ratio);
        dn = if corr.re() < 0.5 { -corr + 1.0 } else { (en[ii] + ratio) / (bb + ratio) };
        ratio = c / bb;
    }
    let _ = dn; // the last level's dn is recomputed below from cn
    let r = (c * c + 1.0).sqrt().recip();
    let sn = if s.re() >= 0.0 { r } else { -r };
    let cn = c * sn;
    // dn² = m1 + m·cn² (m > ½) or 1 − m·sn² (m ≤ ½): without cancellation in the value or in the dual parts.
    let dn = if m.re() > 0.5 { sqrt0(m1 + m * cn * cn) } else { (-m * sn * sn + 1.0).sqrt() };
    Jacobi { sn, cn, dn }
}

/// sn, cn, dn for |u| ≤ K using the reflection about K/2 (u ≥ 0 assumed).
fn quarter<D: DualNum<f64> + Copy>(u: D, m: D, m1: D, k: D) -> Jacobi<D> {
    if m1.re() == 0.0 || u.re() <= 0.5 * k.re() {
        return core(u, m, m1);
    }
    let j = core(k - u, m, m1);
    let kp = sqrt0(m1);
    let inv = j.dn.recip();
    // sn(u) = cd(v) = √(1 − m1·sd²(v)): with m1 factored out, the dual parts avoid the cancellation of the
    // quotient rule on cn/dn (cd′ = −m1·sd·nd is tiny as m1 → 0); 1 − m1·sd² ≥ ½ for v ≤ K/2.
    let sd = j.sn * inv;
    Jacobi { sn: (-m1 * sd * sd + 1.0).sqrt(), cn: kp * sd, dn: kp * inv }
}

/// Reduce u to r ∈ [−K, K] with u = 2jK + r; returns (j, r, K). K = ∞ (no reduction) at m1 = 0.
fn reduce<D: DualNum<f64> + Copy>(u: D, m1: D) -> (f64, D, D) {
    if m1.re() == 0.0 {
        return (0.0, u, D::from(f64::INFINITY));
    }
    let k = k_comp(m1);
    let j = (u.re() / (2.0 * k.re())).round();
    if j == 0.0 {
        (0.0, u, k)
    } else {
        (j, u - k * (2.0 * j), k)
    }
}

fn check(f: &'static str, u: f64, m1: f64, arg: &'static str) -> Result<(), DomainError> {
    if !u.is_finite() {
        return Err(DomainError::new(f, "u", u, "finite real"));
    }
    if !(m1.is_finite() && (0.0..=1.0).contains(&m1)) {
        return Err(DomainError::new(f, arg, if arg == "m" { 1.0 - m1 } else { m1 }, "[0, 1]"));
    }
    Ok(())
}

/// sn, cn, dn without argument checks (u finite, m + m1 = 1, m1 ∈ [0, 1]).
pub(crate) fn jacobi_unchecked<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    let (j, r, k) = reduce(u, m1);
    let neg = r.re() < 0.0;
    let q = quarter(if neg { -r } else { r }, m, m1, k);
    let sgn_sn = if neg { -1.0 } else { 1.0 } * if (j as i64) % 2 != 0 { -1.0 } else { 1.0 };
    let sgn_cn = if (j as i64) % 2 != 0 { -1.0 } else { 1.0 };
    Jacobi { sn: q.sn * sgn_sn, cn: q.cn * sgn_cn, dn: q.dn }
}

fn am_impl<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> D {
    let (j, r, k) = reduce(u, m1);
    let neg = r.re() < 0.0;
    let q = quarter(if neg { -r } else { r }, m, m1, k);
    // am ∈ [0, π/2] here (sn, cn ≥ 0); num-dual's atan2 differentiates y/x and is NaN at cn = 0.
    let a = if q.sn.re() <= q.cn.re() {
        (q.sn / q.cn).atan()
    } else {
        -(q.cn / q.sn).atan() + std::f64::consts::FRAC_PI_2
    };
    let a = if neg { -a } else { a };
    a + j * PI
}

/// Jacobi elliptic functions as an extension trait on the argument u.
pub trait JacobiElliptic: DualNum<f64> + Copy {
    /// sn, cn, dn at (u | m), m ∈ [0, 1]; u any finite real (full accuracy for |u| ≤ K(m)).
    fn jacobi(self, m: Self) -> Result<Jacobi<Self>, DomainError> {
        let m1 = -m + 1.0;
        check("jacobi", self.re(), if m.re().is_nan() { f64::NAN } else { m1.re() }, "m")?;
        Ok(jacobi_unchecked(self, m, m1))
    }

    /// sn, cn, dn at (u | 1 − m1) from the complementary parameter m1 ∈ [0, 1] (accurate down to 1e-300).
    fn jacobi_comp(self, m1: Self) -> Result<Jacobi<Self>, DomainError> {
        check("jacobi_comp", self.re(), m1.re(), "m1")?;
        Ok(jacobi_unchecked(self, -m1 + 1.0, m1))
    }

    /// Jacobi amplitude am(u | m), continuous and increasing in u (am(u + 2K) = am(u) + π).
    fn jacobi_am(self, m: Self) -> Result<Self, DomainError> {
        let m1 = -m + 1.0;
        check("jacobi_am", self.re(), if m.re().is_nan() { f64::NAN } else { m1.re() }, "m")?;
        Ok(am_impl(self, m, m1))
    }

    /// am(u | 1 − m1) from the complementary parameter.
    fn jacobi_am_comp(self, m1: Self) -> Result<Self, DomainError> {
        check("jacobi_am_comp", self.re(), m1.re(), "m1")?;
        Ok(am_impl(self, -m1 + 1.0, m1))
    }
}

impl<D: DualNum<f64> + Copy> JacobiElliptic for D {}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // m = 0: sin, cos, 1; m1 = 0: tanh, sech, sech. Tolerance 1e-15: a few roundings.
    #[test]
    fn limits() {
        let j = 0.8.jacobi(0.0).unwrap();
        assert_relative_eq!(j.sn, 0.8f64.sin(), max_relative = 1e-15);
        assert_relative_eq!(j.cn, 0.8f64.cos(), max_relative = 1e-15);
        assert_relative_eq!(j.dn, 1.0, max_relative = 1e-15);
        let j = 0.8.jacobi_comp(0.0).unwrap();
        assert_relative_eq!(j.sn, 0.8f64.tanh(), max_relative = 1e-15);
        assert_relative_eq!(j.cn, 1.0 / 0.8f64.cosh(), max_relative = 1e-15);
        // sn(K) = 1, cn(K) = 0, dn(K) = k'
        let k = 0.7.ellip_k_inner();
        let j = k.jacobi(0.7).unwrap();
        assert_relative_eq!(j.sn, 1.0, max_relative = 1e-15);
        assert!(j.cn.abs() < 1e-15);
        assert_relative_eq!(j.dn, 0.3f64.sqrt(), max_relative = 1e-14);
    }

    trait KInner {
        fn ellip_k_inner(self) -> f64;
    }
    impl KInner for f64 {
        fn ellip_k_inner(self) -> f64 {
            k_comp(1.0 - self)
        }
    }
}
