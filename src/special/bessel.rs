//! Modified Bessel functions of the second kind K0 and K1 (DLMF §10.25), generic over dual numbers.
//!
//! * x ≤ 2: the ascending series (DLMF 10.31.2, A&S 9.6.13 and 9.6.11)
//!   K0 = −(ln(x/2) + γ)·I0(x) + Σ_{k≥1} H_k (x²/4)^k/(k!)²,
//!   K1 = 1/x + ln(x/2)·I1(x) − (x/4) Σ_{k≥0} (ψ(k+1) + ψ(k+2)) (x²/4)^k/(k!(k+1)!),
//!   whose cancellation at x = 2 costs about one digit.
//! * x > 2: the trapezoidal rule on K_ν(x) = ∫₀^∞ e^{−x cosh t} cosh(νt) dt (DLMF 10.32.9), which converges
//!   geometrically in the step h (the integrand is analytic in a strip); with h = min(0.25, 0.7/√x) the
//!   discretization error is below 1e-16 relative, and all terms are positive (no cancellation).
//!
//! The scaled forms e^x·K_ν(x) avoid underflow for large x (K0 underflows past x ≈ 705).
use crate::error::DomainError;
use num_dual::DualNum;

const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

fn series<D: DualNum<f64> + Copy>(x: D) -> (D, D) {
    let y = x * x * 0.25;
    let lg = (x * 0.5).ln();
    // I0, I1 and the ψ sums together; terms fall like (x²/4)^k/(k!)², 30 terms ≫ enough at x = 2.
    let (mut i0, mut i1) = (D::zero(), D::zero());
    let (mut s0, mut s1) = (D::zero(), D::zero());
    let mut t = D::one(); // (x²/4)^k/(k!)²
    let mut h = 0.0; // H_k
    for k in 0..30 {
        let kf = k as f64;
        if k > 0 {
            t = t * y / (kf * kf);
            h += 1.0 / kf;
        }
        let t1 = t / (kf + 1.0); // (x²/4)^k/(k!(k+1)!)
        i0 += t;
        i1 += t1;
        s0 += t * h;
        // ψ(k+1) + ψ(k+2) = −2γ + 2H_k + 1/(k+1)
        s1 += t1 * (2.0 * h + 1.0 / (kf + 1.0) - 2.0 * EULER_GAMMA);
        if t.re() < 1e-18 * i0.re() {
            break;
        }
    }
    let i1 = i1 * x * 0.5;
    let k0 = -(lg + EULER_GAMMA) * i0 + s0;
    let k1 = x.recip() + lg * i1 - x * 0.25 * s1;
    (k0, k1)
}

/// e^x·K0(x), e^x·K1(x) by the trapezoidal rule (x > 2).
fn trapezoid_scaled<D: DualNum<f64> + Copy>(x: D) -> (D, D) {
    let h = 0.25f64.min(0.7 / x.re().sqrt());
    // Terms decay like exp(−x(cosh t − 1)); stop once below 1e-18 of the sum (bounded loop).
    let mut s0 = x * 0.0 + 0.5; // t = 0 term, halved (even integrand: h·(f(0)/2 + Σ_{k≥1} f(kh)))
    let mut s1 = s0;
    for k in 1..2000 {
        let t = k as f64 * h;
        // cosh t − 1 = 2 sinh²(t/2), without the cancellation that costs x·eps/(cosh t − 1) near t = 0.
        let sh = (0.5 * t).sinh();
        let w = (-x * (2.0 * sh * sh)).exp();
        s0 += w;
        s1 += w * t.cosh();
        if w.re() < 1e-18 * s0.re() {
            break;
        }
    }
    (s0 * h, s1 * h)
}

fn check(f: &'static str, x: f64) -> Result<(), DomainError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(DomainError::new(f, "x", x, "(0, ∞)"))
    }
}

fn k01_scaled<D: DualNum<f64> + Copy>(x: D) -> (D, D) {
    if x.re() <= 2.0 {
        let (k0, k1) = series(x);
        let e = x.exp();
        (k0 * e, k1 * e)
    } else {
        trapezoid_scaled(x)
    }
}

/// Modified Bessel functions of the second kind, as an extension trait on the argument x > 0.
pub trait BesselK: DualNum<f64> + Copy {
    /// K0(x), x > 0 (returns 0 where K0 underflows, x ≳ 705).
    fn bessel_k0(self) -> Result<Self, DomainError> {
        check("bessel_k0", self.re())?;
        if self.re() <= 2.0 {
            return Ok(series(self).0);
        }
        Ok(trapezoid_scaled(self).0 * (-self).exp())
    }

    /// K1(x), x > 0.
    fn bessel_k1(self) -> Result<Self, DomainError> {
        check("bessel_k1", self.re())?;
        if self.re() <= 2.0 {
            return Ok(series(self).1);
        }
        Ok(trapezoid_scaled(self).1 * (-self).exp())
    }

    /// Scaled e^x·K0(x), x > 0.
    fn bessel_k0e(self) -> Result<Self, DomainError> {
        check("bessel_k0e", self.re())?;
        Ok(k01_scaled(self).0)
    }

    /// Scaled e^x·K1(x), x > 0.
    fn bessel_k1e(self) -> Result<Self, DomainError> {
        check("bessel_k1e", self.re())?;
        Ok(k01_scaled(self).1)
    }
}

impl<D: DualNum<f64> + Copy> BesselK for D {}
