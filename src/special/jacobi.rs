//! Jacobi elliptic functions sn, cn, dn and the amplitude am in the parameter m = k² (DLMF §22.2).
//!
//! Algorithms, chosen so that the dual parts (all derivative orders, in u and in m) are as accurate as the
//! values:
//! * |u| < 0.05: the Maclaurin series in u to u¹¹;
//! * m ≥ ½: the Jacobi imaginary transformation to the small parameter m1 with a descending Landen
//!   transformation at imaginary argument (no √m1 anywhere, so ∂/∂m1 stays accurate as m1 → 0 and
//!   cn, dn keep relative accuracy up to u = K);
//! * m < ½: the descending Landen transformation in sn form, with the quarter-period reflection above K/2.
//!
//! Arguments outside [−K, K] are reduced with the half-period 2K (sn, cn change sign). At m1 = 0 the functions
//! are tanh, sech, sech plus their first-order terms in m1 (A&S 16.15), so that ∂/∂m is exact there too.
use super::carlson::{ln0, sqrt0};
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

/// Bound on Landen steps: each squares the modulus (k_{n+1} ≈ k_n²/4), so 40 steps are far more than needed.
const MAX_LANDEN: usize = 40;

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
    let mut ks = [D::zero(); MAX_LANDEN];
    let (mut k2, mut kp) = (m, sqrt0(m1));
    let mut v = u;
    let mut n = 0;
    while k2.re() > 1e-10 && n < MAX_LANDEN {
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

/// m ≥ ½ (m1 ≤ ½), 0 ≤ u ≤ K: the Jacobi imaginary transformation (DLMF 22.6.1) maps (u | m) to the imaginary
/// argument iu at the small parameter m1: S = sn(iu|m1)/i = sc(u|m) is real, and sn, cn, dn follow from it.
/// S comes from the descending Landen transformation (DLMF 22.7.1) at imaginary argument,
/// S_n = (1 + k)S_{n+1}/(1 − kS²_{n+1}), on the moduli k_0² = m1, k′_0 = √m, k_{n+1} = k_n²/(1 + k′_n)²; the
/// bottom level uses the first-order expansion in k² (DLMF 22.10.1 at iu), stopped once k²·cosh²v < 1e-15 (the
/// neglected O(k⁴cosh⁴v) is then < 1e-30 in the value and < 1e-15 relative in the m1-derivative). Nothing here is a function of √m1, so derivatives in m1 stay accurate
/// as m1 → 0 (the real-argument transformations carry k′ = √m1, whose derivative is singular there), and
/// 1 − kS² > 0 up to the pole of sc at u = K (its cancellation near K matches the condition number K/(K − u)).
fn imaginary<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    let sc = sc_imaginary(u, m, m1);
    // From sc alone (1/cn² = 1 + sc², dn² = m1 + m·cn²), without the quotient-rule cancellations of S/C:
    // sn = S/√(1 + S²), cn = 1/√(1 + S²), dn = √((1 + m1·S²)/(1 + S²)); in t = 1/S beyond S = 1 (no overflow
    // of S² near the pole at u = K).
    match sc {
        Sc::S(s) => {
            let q = (s * s + 1.0).sqrt().recip();
            Jacobi { sn: s * q, cn: q, dn: ((m1 * s * s + 1.0) * q * q).sqrt() }
        }
        Sc::T(t) => {
            // (t < 0 by a rounding when u is K rounded up: cn then continues analytically through 0)
            let q = (t * t + 1.0).sqrt().recip();
            Jacobi { sn: q, cn: t * q, dn: sqrt0((t * t + m1) * q * q) }
        }
    }
}

/// sc(u|m) = sn/cn, as S itself (|S| ≤ 1) or as its reciprocal t = cs (|S| > 1).
enum Sc<D> {
    S(D),
    T(D),
}

/// 1/x for possibly huge |x|: as exp(−ln|x|) beyond 1e50, because num-dual's recip forms 2/x³ for the second
/// derivative, which underflows to 0 for |x| ≳ 1e103 (dropping a term) and overflows x′²-products.
fn recip_wide<D: DualNum<f64> + Copy>(x: D) -> D {
    if x.re().abs() > 1e50 {
        let sign = x.re().signum();
        (-(x * sign).ln()).exp() * sign
    } else {
        x.recip()
    }
}

/// S = sc(u|m) = sn(iu|m1)/i by the imaginary-argument Landen recursion (see [`imaginary`]).
fn sc_imaginary<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Sc<D> {
    let mut ks = [D::zero(); MAX_LANDEN];
    let (mut k2, mut kp) = (m1, sqrt0(m));
    let mut v = u;
    let mut n = 0;
    let ch2 = |x: f64| if x.abs() < 300.0 { x.cosh().powi(2) } else { f64::INFINITY };
    while k2.re() * ch2(v.re()) >= 1e-15 && k2.re() > 0.0 && n < MAX_LANDEN {
        let k = k2 / ((kp + 1.0) * (kp + 1.0));
        kp = sqrt0(kp) * 2.0 / (kp + 1.0);
        k2 = k * k;
        ks[n] = k;
        v /= k + 1.0;
        n += 1;
    }
    if n == 1 && v.re() > 300.0 {
        // sinh v would overflow its square: with k_1² below round-off (k_1²cosh²v < 1e-15), S_1 = sinh v =
        // e^v/2 to f64, and t = 1/S_0 = (2e^{−v} − e^{v + ln k}/2)/(1 + k) is formed in exponentials.
        let k = ks[0];
        return Sc::T(((-v).exp() * 2.0 - (v + ln0(k)).exp() * 0.5) / (k + 1.0));
    }
    // Bottom level: S_N = sinh v + (k²/4)(sinh v cosh v − v) cosh v. S_n = sn(iv_n|k_n²)/i, and the top-level
    // S_0 = sc(u|m) by the imaginary transformation sn(iu|m1) = i·sc(u|m); the recursion
    // S_n = (1 + k)S_{n+1}/(1 − k S²_{n+1}) involves S only.
    let (sh, chv) = (v.sinh(), v.cosh());
    let mut s = sh + (sh * chv - v) * k2 * 0.25 * chv;
    for (idx, &k) in ks[..n].iter().enumerate().rev() {
        let den = -k * s * s + 1.0;
        if idx == 0 {
            let num = (k + 1.0) * s;
            return if num.re().abs() <= den.re().abs() {
                Sc::S(num / den)
            } else {
                // t = (1 − kS²)/((1 + k)S) as two terms: the quotient form's dual parts overflow for S ≈ 1e140
                // (den′·num ≈ S³), while these stay at the size of the result's.
                Sc::T(recip_wide(num) - s * (k / (k + 1.0)))
            };
        }
        s = (k + 1.0) * s / den;
    }
    if s.re().abs() <= 1.0 {
        Sc::S(s)
    } else {
        Sc::T(s.recip())
    }
}

/// sn, cn, dn for 0 ≤ u ≤ K (m ≥ ½) or 0 ≤ u ≤ K/2 (m < ½), choosing the form as described above.
fn core<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    if u.re().abs() < MACLAURIN_U {
        return maclaurin(u, m);
    }
    if m1.re() <= 0.5 {
        return imaginary(u, m, m1);
    }
    landen(u, m, m1)
}

/// sn, cn, dn for 0 ≤ u ≤ K. For m ≥ ½ the imaginary-transformation form is valid on the whole quarter
/// period; for m < ½ (K < 1.86) the real Landen form is used up to K/2 and the quarter-period reflection
/// (DLMF 22.4.iii, v = K − u) above it: sn(u) = √(1 − m1·sd²(v)), cn(u) = k′·sd(v), dn(u) = k′·nd(v).
fn quarter<D: DualNum<f64> + Copy>(u: D, m: D, m1: D, k: D) -> Jacobi<D> {
    if m1.re() <= 0.5 || u.re() <= 0.5 * k.re() {
        return core(u, m, m1);
    }
    let j = core(k - u, m, m1);
    let kp = sqrt0(m1);
    let inv = j.dn.recip();
    let sd = j.sn * inv;
    Jacobi { sn: (-m1 * sd * sd + 1.0).sqrt(), cn: kp * sd, dn: kp * inv }
}

/// Reduce u to r ∈ [−K, K] with u = 2jK + r; returns (j, r, K). K = ∞ (no reduction) at m1 = 0.
fn reduce<D: DualNum<f64> + Copy>(u: D, m1: D) -> (f64, D, D) {
    if m1.re() == 0.0 {
        return (0.0, u, D::from(f64::INFINITY));
    }
    let k = k_comp(m1);
    // |u| ≤ K (with a few ulps of slack for a u that is K rounded up) is not reduced: reducing u ≈ K by 2K
    // would route ∂K/∂m1 (≈ −1/(2m1)) into the result's dual parts.
    let j = if u.re().abs() <= k.re() * (1.0 + 8.0 * f64::EPSILON) {
        0.0
    } else {
        (u.re() / (2.0 * k.re())).round()
    };
    if j == 0.0 {
        (0.0, u, k)
    } else {
        (j, u - k * (2.0 * j), k)
    }
}

/// m1 = 0: tanh, sech, sech with their first-order terms in m1 (A&S 16.15.1–3), written so that no
/// overflowing product appears: sn = tanh u + (m1/4)(tanh u − u sech²u), cn = sech u − (m1/4) tanh u (sinh u −
/// u sech u), dn = sech u + (m1/4) tanh u (sinh u + u sech u). For |u| > 350 the m1-terms (whose derivatives
/// exceed 1e150) are dropped.
fn hyperbolic<D: DualNum<f64> + Copy>(u: D, m1: D) -> Jacobi<D> {
    let (t, sech) = super::tanh_sech(u);
    if u.re().abs() > 350.0 {
        let z = D::zero();
        return Jacobi { sn: t, cn: z, dn: z };
    }
    let (sh, us) = (u.sinh(), u * sech);
    let q = m1 * 0.25;
    Jacobi { sn: t + q * (t - us * sech), cn: sech - q * t * (sh - us), dn: sech + q * t * (sh + us) }
}

fn check(f: &'static str, u: f64, m: f64, m1: f64) -> Result<(), DomainError> {
    if !u.is_finite() {
        return Err(DomainError::new(f, "u", u, "finite real"));
    }
    if !(m.is_finite() && (0.0..=1.0).contains(&m)) {
        return Err(DomainError::new(f, "m", m, "[0, 1]"));
    }
    if !(m1.is_finite() && (0.0..=1.0).contains(&m1)) {
        return Err(DomainError::new(f, "m1", m1, "[0, 1] (m1 = 1 − m)"));
    }
    Ok(())
}

/// sn, cn, dn without argument checks (u finite, m + m1 = 1, m1 ∈ [0, 1]).
pub(crate) fn jacobi_unchecked<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> Jacobi<D> {
    if super::lift::worth_lifting::<D, 3>() {
        let [sn, cn, dn] = super::lift::lift([u, m, m1], |[u, m, m1]| {
            let j = jacobi_unchecked(u, m, m1);
            [j.sn, j.cn, j.dn]
        });
        return Jacobi { sn, cn, dn };
    }
    if m1.re() == 0.0 {
        return hyperbolic(u, m1);
    }
    let (j, r, k) = reduce(u, m1);
    let neg = r.re() < 0.0;
    let q = quarter(if neg { -r } else { r }, m, m1, k);
    let odd = (j as i64) % 2 != 0;
    let sgn_sn = if neg { -1.0 } else { 1.0 } * if odd { -1.0 } else { 1.0 };
    let sgn_cn = if odd { -1.0 } else { 1.0 };
    Jacobi { sn: q.sn * sgn_sn, cn: q.cn * sgn_cn, dn: q.dn }
}

fn am_impl<D: DualNum<f64> + Copy>(u: D, m: D, m1: D) -> D {
    if m1.re() == 0.0 {
        // am(u|1) = gd(u) = atan(sinh u) (+ first order in m1 through sn/cn)
        let j = hyperbolic(u, m1);
        return (j.sn / j.cn).atan();
    }
    let (j, r, k) = reduce(u, m1);
    let neg = r.re() < 0.0;
    let ra = if neg { -r } else { r };
    if m1.re() <= 0.5 && ra.re() >= MACLAURIN_U {
        // am = atan(sc) directly from the imaginary-transformation form
        let a = match sc_imaginary(ra, m, m1) {
            Sc::S(s) => s.atan(),
            Sc::T(t) => -t.atan() + std::f64::consts::FRAC_PI_2,
        };
        return (if neg { -a } else { a }) + j * PI;
    }
    let q = quarter(ra, m, m1, k);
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
        check("jacobi", self.re(), m.re(), m1.re())?;
        Ok(jacobi_unchecked(self, m, m1))
    }

    /// sn, cn, dn at (u | 1 − m1) from the complementary parameter m1 ∈ [0, 1] (accurate down to 1e-300).
    fn jacobi_comp(self, m1: Self) -> Result<Jacobi<Self>, DomainError> {
        check("jacobi_comp", self.re(), 1.0 - m1.re(), m1.re())?;
        Ok(jacobi_unchecked(self, -m1 + 1.0, m1))
    }

    /// Jacobi amplitude am(u | m), continuous and increasing in u (am(u + 2K) = am(u) + π).
    fn jacobi_am(self, m: Self) -> Result<Self, DomainError> {
        let m1 = -m + 1.0;
        check("jacobi_am", self.re(), m.re(), m1.re())?;
        Ok(am_impl(self, m, m1))
    }

    /// am(u | 1 − m1) from the complementary parameter.
    fn jacobi_am_comp(self, m1: Self) -> Result<Self, DomainError> {
        check("jacobi_am_comp", self.re(), 1.0 - m1.re(), m1.re())?;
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
