//! Carlson's symmetric elliptic integrals R_F, R_D, R_J, R_C by the duplication algorithm
//! (B. C. Carlson, "Numerical computation of real or complex elliptic integrals", Numer. Algorithms 10 (1995);
//! DLMF §19.36(i)).
//!
//! The iteration stops when the Taylor remainder of the final step is below `TOL` relative, which makes the
//! truncation error about 1e-17; every operation is on the dual type, so derivatives converge with the value.
//! An argument that is exactly zero is treated as a constant (the derivative with respect to a zero argument is
//! infinite and is not propagated).
use crate::error::DomainError;
use num_dual::DualNum;

/// Truncation parameter r of Carlson (1995): the remainder of the final series is O(r).
const TOL: f64 = 1e-17;
/// Bound on the duplication steps. Each step divides the spread of the arguments by 4 and the loop ends when
/// 4^-n·spread < mean, so 400 steps suffice whenever spread/mean < 4^400 ≈ 1e240, i.e. for every argument set
/// with ratios inside the f64 range used here (the elliptic entry points need about 15 steps at m1 = 1e-300).
const MAX_STEPS: usize = 400;

/// `sqrt` that treats an exact zero as a constant (num-dual's sqrt at 0 would give 0·∞ = NaN derivatives),
/// and rescales tiny arguments (below 1e-100) by an exact power of 4 first: num-dual forms the k-th derivative
/// factor x^{1/2−k} before multiplying by the dual parts, which overflows to ∞ for x ≈ 1e-300 and turns
/// 0·∞ into NaN even when the dual parts are zero. √x = √(x·4^j)·2^{−j} exactly.
#[inline]
pub(crate) fn sqrt0<D: DualNum<f64> + Copy>(x: D) -> D {
    let r = x.re();
    if r == 0.0 {
        D::zero()
    } else if r < 1e-100 {
        let j = (-r.log2() / 2.0).floor();
        let f = 2f64.powi(j as i32);
        (x * f * f).sqrt() / f
    } else {
        x.sqrt()
    }
}

/// `ln` with the same rescaling as [`sqrt0`] for arguments below 1e-100: ln x = ln(x·2^k) − k·ln 2 exactly, so
/// that constant tiny arguments do not produce 0·∞ = NaN in the dual parts.
#[inline]
pub(crate) fn ln0<D: DualNum<f64> + Copy>(x: D) -> D {
    let r = x.re();
    if r > 0.0 && r < 1e-100 {
        let k = (-r.log2()).floor();
        let f = 2f64.powi((k / 2.0) as i32);
        let g = 2f64.powi((k - (k / 2.0).floor()) as i32);
        (x * f * g).ln() - k * std::f64::consts::LN_2
    } else {
        x.ln()
    }
}

fn check_nonneg(f: &'static str, name: &'static str, x: f64, range: &'static str) -> Result<(), DomainError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(DomainError::new(f, name, x, range))
    }
}

fn check_pos(f: &'static str, name: &'static str, x: f64, range: &'static str) -> Result<(), DomainError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(DomainError::new(f, name, x, range))
    }
}

/// R_C(1, 1 + e) = atan(√e)/√e (e > 0), atanh(√−e)/√−e (−1 < e < 0), with its Taylor series near e = 0
/// (so that the derivatives stay exact at e = 0). `one_plus_e` is 1 + e formed without cancellation by the
/// caller; for e < 0, atanh(s)/s = ln((1 + s)/√(1 + e))/s, which stays finite and accurate as e → −1.
fn rc1<D: DualNum<f64> + Copy>(e: D, one_plus_e: D) -> D {
    let er = e.re();
    if er.abs() < 1e-3 {
        // Σ (−e)^k/(2k+1), k ≤ 9: remainder < 1e-30.
        let mut sum = D::zero();
        for k in (0..10).rev() {
            sum = sum * (-e) + 1.0 / (2 * k + 1) as f64;
        }
        sum
    } else if er > 0.0 {
        let s = e.sqrt();
        s.atan() / s
    } else {
        let s = (-e).sqrt();
        ((s + 1.0) / sqrt0(one_plus_e)).ln() / s
    }
}

/// Carlson's symmetric integrals, as an extension trait on the first argument.
pub trait Carlson: DualNum<f64> + Copy {
    /// R_F(x, y, z) = ½∫₀^∞ dt / √((t+x)(t+y)(t+z)); x, y, z ≥ 0, at most one of them zero (DLMF 19.16.1).
    fn carlson_rf(self, y: Self, z: Self) -> Result<Self, DomainError> {
        const F: &str = "carlson_rf";
        const R: &str = "[0, ∞), at most one argument zero";
        check_nonneg(F, "x", self.re(), R)?;
        check_nonneg(F, "y", y.re(), R)?;
        check_nonneg(F, "z", z.re(), R)?;
        let zeros = [self.re(), y.re(), z.re()].iter().filter(|v| **v == 0.0).count();
        if zeros > 1 {
            return Err(DomainError::new(F, "x, y, z", 0.0, R));
        }
        Ok(rf(self, y, z))
    }

    /// R_D(x, y, z) = (3/2)∫₀^∞ dt / (√((t+x)(t+y)) (t+z)^{3/2}); x, y ≥ 0 (not both zero), z > 0.
    fn carlson_rd(self, y: Self, z: Self) -> Result<Self, DomainError> {
        const F: &str = "carlson_rd";
        check_nonneg(F, "x", self.re(), "[0, ∞), x + y > 0")?;
        check_nonneg(F, "y", y.re(), "[0, ∞), x + y > 0")?;
        check_pos(F, "z", z.re(), "(0, ∞)")?;
        if self.re() == 0.0 && y.re() == 0.0 {
            return Err(DomainError::new(F, "x + y", 0.0, "(0, ∞)"));
        }
        Ok(rd(self, y, z))
    }

    /// R_J(x, y, z, p) = (3/2)∫₀^∞ dt / (√((t+x)(t+y)(t+z)) (t+p)); x, y, z ≥ 0 (at most one zero), p > 0.
    fn carlson_rj(self, y: Self, z: Self, p: Self) -> Result<Self, DomainError> {
        const F: &str = "carlson_rj";
        const R: &str = "[0, ∞), at most one of x, y, z zero";
        check_nonneg(F, "x", self.re(), R)?;
        check_nonneg(F, "y", y.re(), R)?;
        check_nonneg(F, "z", z.re(), R)?;
        check_pos(F, "p", p.re(), "(0, ∞)")?;
        let zeros = [self.re(), y.re(), z.re()].iter().filter(|v| **v == 0.0).count();
        if zeros > 1 {
            return Err(DomainError::new(F, "x, y, z", 0.0, R));
        }
        // With p ≫ x, y, z the duplication no longer narrows the spread (λ ≪ p), so its stopping test is not
        // reached within the step bound: outside this range the algorithm is not accurate.
        if p.re() > 1e30 * self.re().max(y.re()).max(z.re()) {
            return Err(DomainError::new(F, "p", p.re(), "p ≤ 1e30·max(x, y, z)"));
        }
        Ok(rj(self, y, z, p))
    }

    /// R_C(x, y) = ½∫₀^∞ dt / (√(t+x) (t+y)); x ≥ 0, y > 0 (DLMF 19.2.17).
    fn carlson_rc(self, y: Self) -> Result<Self, DomainError> {
        const F: &str = "carlson_rc";
        check_nonneg(F, "x", self.re(), "[0, ∞)")?;
        check_pos(F, "y", y.re(), "(0, ∞)")?;
        Ok(rc(self, y))
    }
}

impl<D: DualNum<f64> + Copy> Carlson for D {}

/// R_C without checks (x ≥ 0, y > 0): R_C(x, y) = R_C(1, y/x)/√x, R_C(0, y) = π/(2√y).
pub(crate) fn rc<D: DualNum<f64> + Copy>(x: D, y: D) -> D {
    if x.re() == 0.0 {
        return sqrt0(y).recip() * std::f64::consts::FRAC_PI_2;
    }
    rc1((y - x) / x, y / x) / sqrt0(x)
}

/// Arguments above this are rescaled by homogeneity (R_F is of degree −1/2, R_D and R_J of degree −3/2), so that
/// no product of arguments in the duplication overflows.
const RESCALE_ABOVE: f64 = 1e60;

/// R_F without checks.
pub(crate) fn rf<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D) -> D {
    let big = x0.re().max(y0.re()).max(z0.re());
    if big > RESCALE_ABOVE {
        return rf_roots(x0 / big, y0 / big, z0 / big, None) / big.sqrt();
    }
    rf_roots(x0, y0, z0, None)
}

/// R_F with the square roots of the arguments supplied for the first duplication step. When an argument is
/// a square (cos²φ, cn², dn²) its root is known exactly; taking √ of the square instead would put the
/// singular derivatives of √x at x → 0 into the dual parts (second derivatives cancel like 1/x there).
pub(crate) fn rf_roots<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D, roots: Option<(D, D, D)>) -> D {
    let (mut x, mut y, mut z) = (x0, y0, z0);
    let mut roots = roots;
    let a0 = (x + y + z) / 3.0;
    let q = (3.0 * TOL).powf(-1.0 / 6.0)
        * (a0.re() - x.re()).abs().max((a0.re() - y.re()).abs()).max((a0.re() - z.re()).abs());
    let mut a = a0;
    let mut fac = 1.0; // 4^-n
    for _ in 0..MAX_STEPS {
        if fac * q < a.re().abs() {
            break;
        }
        let (sx, sy, sz) = roots.take().unwrap_or_else(|| (sqrt0(x), sqrt0(y), sqrt0(z)));
        let lam = sx * sy + sy * sz + sz * sx;
        a = (a + lam) * 0.25;
        x = (x + lam) * 0.25;
        y = (y + lam) * 0.25;
        z = (z + lam) * 0.25;
        fac *= 0.25;
    }
    let xx = (a0 - x0) * fac / a;
    let yy = (a0 - y0) * fac / a;
    let zz = -(xx + yy);
    let e2 = xx * yy - zz * zz;
    let e3 = xx * yy * zz;
    // Carlson (1995) eq. (2.7) to fifth degree; the sixth-degree terms are O(3·TOL).
    (e2 * (-0.1) + e3 / 14.0 + e2 * e2 / 24.0 - e2 * e3 * (3.0 / 44.0) + 1.0) / a.sqrt()
}

/// The fifth-degree series shared by R_D and R_J (Carlson 1995, eqs. (2.29) and (2.32)).
#[inline]
fn rdj_series<D: DualNum<f64> + Copy>(e2: D, e3: D, e4: D, e5: D) -> D {
    e2 * (-3.0 / 14.0) + e3 / 6.0 + e2 * e2 * (9.0 / 88.0) - e4 * (3.0 / 22.0) - e2 * e3 * (9.0 / 52.0)
        + e5 * (3.0 / 26.0)
        + 1.0
}

/// R_D without checks.
pub(crate) fn rd<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D) -> D {
    let big = x0.re().max(y0.re()).max(z0.re());
    if big > RESCALE_ABOVE {
        return rd_roots(x0 / big, y0 / big, z0 / big, None) / (big * big.sqrt());
    }
    rd_roots(x0, y0, z0, None)
}

/// R_D with known square roots for the first step (see [`rf_roots`]).
pub(crate) fn rd_roots<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D, roots: Option<(D, D, D)>) -> D {
    let (mut x, mut y, mut z) = (x0, y0, z0);
    let mut roots = roots;
    let a0 = (x + y + z * 3.0) / 5.0;
    let q = (TOL / 4.0).powf(-1.0 / 6.0)
        * (a0.re() - x.re()).abs().max((a0.re() - y.re()).abs()).max((a0.re() - z.re()).abs());
    let mut a = a0;
    let mut fac = 1.0;
    let mut sum = D::zero();
    for _ in 0..MAX_STEPS {
        if fac * q < a.re().abs() {
            break;
        }
        let (sx, sy, sz) = roots.take().unwrap_or_else(|| (sqrt0(x), sqrt0(y), sqrt0(z)));
        let lam = sx * sy + sy * sz + sz * sx;
        sum += (sz * (z + lam)).recip() * fac;
        a = (a + lam) * 0.25;
        x = (x + lam) * 0.25;
        y = (y + lam) * 0.25;
        z = (z + lam) * 0.25;
        fac *= 0.25;
    }
    let xx = (a0 - x0) * fac / a;
    let yy = (a0 - y0) * fac / a;
    let zz = -(xx + yy) / 3.0;
    let xy = xx * yy;
    let z2 = zz * zz;
    let e2 = xy - z2 * 6.0;
    let e3 = (xy * 3.0 - z2 * 8.0) * zz;
    let e4 = (xy - z2) * z2 * 3.0;
    let e5 = xy * z2 * zz;
    rdj_series(e2, e3, e4, e5) * fac / (a * a.sqrt()) + sum * 3.0
}

/// R_J without checks (p > 0).
pub(crate) fn rj<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D, p0: D) -> D {
    let big = x0.re().max(y0.re()).max(z0.re()).max(p0.re());
    if big > RESCALE_ABOVE {
        return rj_roots(x0 / big, y0 / big, z0 / big, p0 / big, None) / (big * big.sqrt());
    }
    rj_roots(x0, y0, z0, p0, None)
}

/// R_J with known square roots of x, y, z for the first step (see [`rf_roots`]).
pub(crate) fn rj_roots<D: DualNum<f64> + Copy>(x0: D, y0: D, z0: D, p0: D, roots: Option<(D, D, D)>) -> D {
    let (mut x, mut y, mut z, mut p) = (x0, y0, z0, p0);
    let mut roots = roots;
    let a0 = (x + y + z + p * 2.0) / 5.0;
    let q = (TOL / 4.0).powf(-1.0 / 6.0)
        * (a0.re() - x.re())
            .abs()
            .max((a0.re() - y.re()).abs())
            .max((a0.re() - z.re()).abs())
            .max((a0.re() - p.re()).abs());
    let mut a = a0;
    let mut fac = 1.0;
    let mut sum = D::zero();
    for _ in 0..MAX_STEPS {
        if fac * q < a.re().abs() {
            break;
        }
        // The R_C(α, β) form of the duplication (Carlson 1979; Numerical Recipes' rj): α and β are sums and
        // products of positive terms, so nothing cancels as p → 0 (the 1995 form's R_C(1, 1 + δ/d²) does).
        let (sx, sy, sz) = roots.take().unwrap_or_else(|| (sqrt0(x), sqrt0(y), sqrt0(z)));
        let lam = sx * sy + sy * sz + sz * sx;
        let al = p * (sx + sy + sz) + sx * sy * sz;
        let alpha = al * al;
        let beta = p * (p + lam) * (p + lam);
        sum += rc(alpha, beta) * fac;
        a = (a + lam) * 0.25;
        x = (x + lam) * 0.25;
        y = (y + lam) * 0.25;
        z = (z + lam) * 0.25;
        p = (p + lam) * 0.25;
        fac *= 0.25;
    }
    let xx = (a0 - x0) * fac / a;
    let yy = (a0 - y0) * fac / a;
    let zz = (a0 - z0) * fac / a;
    let pp = -(xx + yy + zz) * 0.5;
    let p2 = pp * pp;
    let xyz = xx * yy * zz;
    let e2 = xx * yy + xx * zz + yy * zz - p2 * 3.0;
    let e3 = xyz + e2 * pp * 2.0 + p2 * pp * 4.0;
    let e4 = (xyz * 2.0 + e2 * pp + p2 * pp * 3.0) * pp;
    let e5 = xyz * p2;
    rdj_series(e2, e3, e4, e5) * fac / (a * a.sqrt()) + sum * 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Closed forms (DLMF 19.20.1, 19.20.2): R_F(x,x,x) = x^{-1/2}, R_D(x,x,x) = R_J(x,x,x,x) = x^{-3/2},
    // R_F(0,1,1) = π/2, R_C(0,1/4) = π, R_C(9/4, 2) = ln 2. Tolerance 4 ulp-scale (1e-15): a handful of
    // roundings in the duplication steps.
    #[test]
    fn closed_forms() {
        assert_relative_eq!(rf(2.0, 2.0, 2.0), 2f64.powf(-0.5), max_relative = 1e-15);
        assert_relative_eq!(rd(3.0, 3.0, 3.0), 3f64.powf(-1.5), max_relative = 1e-15);
        assert_relative_eq!(rj(5.0, 5.0, 5.0, 5.0), 5f64.powf(-1.5), max_relative = 1e-15);
        assert_relative_eq!(rf(0.0, 1.0, 1.0), std::f64::consts::FRAC_PI_2, max_relative = 1e-15);
        assert_relative_eq!(rc(0.0, 0.25), std::f64::consts::PI, max_relative = 1e-15);
        assert_relative_eq!(rc(2.25, 2.0), 2f64.ln(), max_relative = 1e-15);
        // R_J(x,y,z,z) = R_D(x,y,z)
        assert_relative_eq!(rj(0.3, 1.7, 2.2, 2.2), rd(0.3, 1.7, 2.2), max_relative = 1e-15);
    }
}
