//! The localizing (end-loop) solution of the isotropic, inextensible Kirchhoff rod (paper §3, corrected).
//!
//! Notation: force F along e_z, λ = √(Kb/F), u = s/λ, b = M3·λ/Kb, z = Z′ = cos θ (θ: angle of the tangent
//! to the force), φ: azimuth of the tangent. With both end tangents along e_z the moment about the force axis is
//! M_z = M3, and the energy integral of the rod gives (derivation in `docs/model.md`)
//!
//! (dz/du)² = 2(1 − z)(z − z1)(z3 − z),   z1 < 1 ≤ z3,   b² = (1 + z1)(1 + z3)   (paper eq 8, an identity),
//!
//! solved by z = z1 + (1 − z1)·sn²(βu | m) with **β = √((z3 − z1)/2)** (the factor the paper's eqs 6, 7, 10,
//! 18b miss), m = (1 − z1)/(z3 − z1), m1 = 1 − m = (z3 − 1)/(z3 − z1). The loop's ends sit at βL1/(2λ) = K(m).
//! With v = βu and (sn, cn, dn) = (sn, cn, dn)(v | m):
//!
//! * Z(s) = s + λ·((z3 − 1)·v/β − 2β·E(am v | m))           (paper eq 6 corrected)
//! * φ(s) = b/(β(1 + z1)) · Π(−(1 − z1)/(1 + z1); am v | m)   (from φ′ = M3/(Kb(1 + z)))
//! * X = λ√(1 − z1)·(−2β sn dn cos φ + b cn sin φ)/√(1 + z),
//!   Y = λ√(1 − z1)·(−2β sn dn sin φ − b cn cos φ)/√(1 + z)   (from M + P × F = M3·e_z)
//! * curvature κ² = 2(h − z)/λ², h = (1 + z1 + z3 − z1 z3)/2;  moment M = (−F·Y, F·X, M3).
//!
//! The origin is chosen so that M + P × F = M3·e_z; the loop's two-fold symmetry axis is then the y axis
//! (P(−s) = (−X, Y, −Z)(s)) and the apex P(0) lies on it.
//!
//! **Homoclinic limit** z3 → 1 (m1 → 0): sn = tanh v, cn = dn = sech v, E = tanh v and
//! Π = [v + √ν·atan(√ν·tanh v)]·(1 + z1)/2 with ν = (1 − z1)/(1 + z1). At each point the first-order
//! correction of the finite form, (m1/4)·cosh²v relative (DLMF 22.10.ii), is compared with round-off: below
//! 1e-18 the homoclinic closed forms are used (`LoopForm` records which form the loop-level quantities use).
//!
//! All lengths are in nm, forces in pN, moments in pN·nm; every function is generic over
//! [`DualNum`], so derivatives with respect to s or to the parameters are exact.
use crate::error::DomainError;
use crate::special::elliptic::{e_comp, e_scd, k_comp, k_comp_ln, pi_comp, pi_scd};
use crate::special::jacobi::jacobi_unchecked;
use nalgebra::Vector3;
use num_dual::DualNum;
use std::f64::consts::PI;

/// Below this, the relative finite-length correction is far below round-off (2^-53 ≈ 1.1e-16).
const SWITCH: f64 = 1e-18;

/// Smallest |b| = |M3|·λ/Kb accepted: as b → 0 the loop becomes planar, 1 + z1 = b²/(1 + z3) → 0 and the
/// azimuth φ′ = b/(1 + z) of the tangent is singular at the apex (the Euler-angle description degenerates).
const MIN_B: f64 = 1e-6;

/// Largest z3 − 1 accepted (a loop of length ≈ πλ/√(2·1e6) ≈ 2e-3 λ); beyond it the characteristic of the
/// azimuth integral leaves the domain of Carlson's R_J.
const MAX_Z3_MINUS_1: f64 = 1e6;

/// Which closed form the loop-level quantities (length, writhe, deficit, energy) use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopForm {
    /// Finite-length elliptic form (z3 > 1): the loop has length L1 = 2λK(m)/β.
    Finite,
    /// Homoclinic (z3 → 1): the finite-length correction m1·(1 + K) is below 1e-18, or z3 = 1 exactly.
    /// The loop is infinitely long; its writhe, extension deficit and bending energy are finite.
    Homoclinic,
}

/// The localizing end loop for given force, bending modulus and twist moment. All fields are derived.
#[derive(Debug, Clone, Copy)]
pub struct EndLoop<D> {
    force: D,
    lambda: D,
    b: D,
    z1: D,
    /// 1 − z1 and 1 + z1, formed without cancellation.
    one_minus_z1: D,
    one_plus_z1: D,
    z3m1: D,
    beta: D,
    m: D,
    m1: D,
    /// K(m) (∞ in the homoclinic form).
    k: D,
    form: LoopForm,
}

/// Accepts x ∈ [1e-100, 1e100]: far beyond any physical force or modulus, and inside the range where λ = √(Kb/F)
/// and its derivatives stay representable.
fn finite_pos(f: &'static str, name: &'static str, x: f64, range: &'static str) -> Result<(), DomainError> {
    if (1e-100..=1e100).contains(&x) {
        Ok(())
    } else {
        Err(DomainError::new(f, name, x, range))
    }
}

/// Cross product of two 3-vectors of dual numbers.
fn cross<D: DualNum<f64> + Copy>(a: &Vector3<D>, b: &Vector3<D>) -> Vector3<D> {
    Vector3::new(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
}

/// sn, cn, dn, E(am v) and Π(n; am v) at one point, in the form chosen there.
struct Point<D> {
    sn: D,
    cn: D,
    dn: D,
    e: D,
    pi: D,
}

/// sn, cn, dn, E(am v) and Π(n; am v) at v = βs/λ (|v| ≤ K), in the finite or the homoclinic form. In the
/// homoclinic form Π = [v + √ν·atan(√ν·tanh v)]/(1 + ν) with ν = −n (since (1 + z1)/2 = 1/(1 + ν)).
fn point_formulas<D: DualNum<f64> + Copy>(v: D, m: D, m1: D, n: D, homoclinic: bool) -> Point<D> {
    if homoclinic {
        let (t, sech) = crate::special::tanh_sech(v);
        let nu = -n;
        let sq = nu.sqrt();
        let pi = (v + sq * (sq * t).atan()) / (nu + 1.0);
        Point { sn: t, cn: sech, dn: sech, e: t, pi }
    } else {
        let j = jacobi_unchecked(v, m, m1);
        let cn = if j.cn.re() < 0.0 { D::zero() } else { j.cn };
        let e = e_scd(j.sn, cn, j.dn, m, m1);
        let pi = pi_scd(n, j.sn, cn, j.dn);
        Point { sn: j.sn, cn, dn: j.dn, e, pi }
    }
}

impl<D: DualNum<f64> + Copy> EndLoop<D> {
    /// The loop for force F (pN), bending modulus Kb (pN·nm²), twist moment M3 (pN·nm) and z3 − 1 ∈ [0, 1e6]
    /// (the complementary form of z3; 0 gives the homoclinic loop, below 1e-300 it is treated as 0). Then
    /// z1 = b²/(1 + z3) − 1, which must lie in (−1, 1): 1e-6 ≤ |b| < √(2(1 + z3)) (|b| → 0 is the planar
    /// elastica, excluded; |b| → √(2(1+z3)) the straight rod). F and Kb in [1e-100, 1e100].
    pub fn new(force_pn: D, bend_modulus_pn_nm2: D, m3_pn_nm: D, z3_minus_1: D) -> Result<Self, DomainError> {
        Self::new_with_ln("EndLoop::new", force_pn, bend_modulus_pn_nm2, m3_pn_nm, z3_minus_1, None)
    }

    /// The same loop from ℓ = ln(z3 − 1) ≤ ln 1e6 (−∞ < ℓ; below ln 1e-300 it is the homoclinic loop). Use it
    /// for dual numbers in ℓ: K(m) is then formed from ℓ itself, so its derivatives stay exact for long rods
    /// (z3 − 1 = e^ℓ below 1e-154, where squaring the derivative parts of z3 − 1 underflows).
    pub fn with_ln_z3_minus_1(
        force_pn: D,
        bend_modulus_pn_nm2: D,
        m3_pn_nm: D,
        ell: D,
    ) -> Result<Self, DomainError> {
        const F: &str = "EndLoop::with_ln_z3_minus_1";
        if ell.re().is_nan() || ell.re() > MAX_Z3_MINUS_1.ln() {
            return Err(DomainError::new(F, "ell", ell.re(), "ln(z3 − 1) ≤ ln 1e6 (not NaN)"));
        }
        Self::new_with_ln(F, force_pn, bend_modulus_pn_nm2, m3_pn_nm, ell.exp(), Some(ell))
    }

    fn new_with_ln(
        f_name: &'static str,
        force_pn: D,
        bend_modulus_pn_nm2: D,
        m3_pn_nm: D,
        z3_minus_1: D,
        ln_z3_minus_1: Option<D>,
    ) -> Result<Self, DomainError> {
        let f = f_name;
        finite_pos(f, "force_pn", force_pn.re(), "[1e-100, 1e100] pN")?;
        finite_pos(f, "bend_modulus_pn_nm2", bend_modulus_pn_nm2.re(), "[1e-100, 1e100] pN·nm²")?;
        if !(z3_minus_1.re() >= 0.0 && z3_minus_1.re() <= MAX_Z3_MINUS_1) {
            return Err(DomainError::new(f, "z3_minus_1", z3_minus_1.re(), "[0, 1e6]"));
        }
        if !m3_pn_nm.re().is_finite() {
            return Err(DomainError::new(f, "m3_pn_nm", m3_pn_nm.re(), "finite"));
        }
        let lambda = (bend_modulus_pn_nm2 / force_pn).sqrt();
        let b = m3_pn_nm * lambda / bend_modulus_pn_nm2;
        let two_z3 = z3_minus_1 + 2.0; // 1 + z3
        let one_plus_z1 = b * b / two_z3;
        let one_minus_z1 = (two_z3 * 2.0 - b * b) / two_z3;
        if !(b.re().abs() >= MIN_B && one_plus_z1.re() > 0.0 && one_minus_z1.re() > 0.0) {
            return Err(DomainError::new(
                f,
                "m3_pn_nm",
                m3_pn_nm.re(),
                "1e-6 ≤ |M3|·λ/Kb < √(2(1 + z3)) (a loop exists only below the straight-rod torque; the planar \
                 limit M3 → 0, where the apex tangent reverses, is excluded)",
            ));
        }
        Ok(Self::build(force_pn, lambda, b, one_minus_z1, one_plus_z1, z3_minus_1, ln_z3_minus_1))
    }

    /// The homoclinic (infinitely long) loop, z3 = 1: z1 = b²/2 − 1, requires 0 < |b| < 2.
    pub fn homoclinic(force_pn: D, bend_modulus_pn_nm2: D, m3_pn_nm: D) -> Result<Self, DomainError> {
        Self::new(force_pn, bend_modulus_pn_nm2, m3_pn_nm, D::zero())
    }

    /// The loop from its shape parameters: 1 − z1 ∈ (0, 2) and z3 − 1 ≥ 0, with M3 = +Kb·√((1+z1)(1+z3))/λ.
    pub fn from_shape(
        force_pn: D,
        bend_modulus_pn_nm2: D,
        one_minus_z1: D,
        z3_minus_1: D,
    ) -> Result<Self, DomainError> {
        const F: &str = "EndLoop::from_shape";
        finite_pos(F, "force_pn", force_pn.re(), "[1e-100, 1e100] pN")?;
        finite_pos(F, "bend_modulus_pn_nm2", bend_modulus_pn_nm2.re(), "[1e-100, 1e100] pN·nm²")?;
        if !(one_minus_z1.re() > 0.0 && one_minus_z1.re() < 2.0 - 1e-12) {
            return Err(DomainError::new(
                F,
                "one_minus_z1",
                one_minus_z1.re(),
                "(0, 2 − 1e-12) (planar limit excluded)",
            ));
        }
        if !(z3_minus_1.re() >= 0.0 && z3_minus_1.re() <= MAX_Z3_MINUS_1) {
            return Err(DomainError::new(F, "z3_minus_1", z3_minus_1.re(), "[0, 1e6]"));
        }
        let lambda = (bend_modulus_pn_nm2 / force_pn).sqrt();
        let one_plus_z1 = -one_minus_z1 + 2.0;
        let b = (one_plus_z1 * (z3_minus_1 + 2.0)).sqrt();
        Ok(Self::build(force_pn, lambda, b, one_minus_z1, one_plus_z1, z3_minus_1, None))
    }

    fn build(
        force: D,
        lambda: D,
        b: D,
        one_minus_z1: D,
        one_plus_z1: D,
        z3m1: D,
        ln_z3m1: Option<D>,
    ) -> Self {
        // z3 − 1 below 1e-300 (subnormal m1) is the homoclinic loop: the finite-length correction is below every
        // representable scale, and subnormal parameters would underflow inside the Landen moduli.
        let z3m1 = if z3m1.re() < 1e-300 { D::zero() } else { z3m1 };
        let z3_minus_z1 = one_minus_z1 + z3m1;
        let beta = (z3_minus_z1 * 0.5).sqrt();
        let m = one_minus_z1 / z3_minus_z1;
        let m1 = z3m1 / z3_minus_z1;
        let (k, form) = if m1.re() == 0.0 {
            // homoclinic to round-off; a loop given by a finite ℓ = ln(z3 − 1) keeps its finite length
            // L1/2 = λK/β, K = ln 4 − ½ ln m1 (the O(m1) terms are far below round-off)
            match ln_z3m1.filter(|l| l.re().is_finite()) {
                Some(l) => (k_comp_ln(m1, l - z3_minus_z1.ln()), LoopForm::Homoclinic),
                None => (D::from(f64::INFINITY), LoopForm::Homoclinic),
            }
        } else {
            let k = match ln_z3m1 {
                Some(l) => k_comp_ln(m1, l - z3_minus_z1.ln()),
                None => k_comp(m1),
            };
            // The loop-level finite-length corrections are O(m1·K) relative.
            let form =
                if m1.re() * (1.0 + k.re()) < SWITCH { LoopForm::Homoclinic } else { LoopForm::Finite };
            (k, form)
        };
        Self {
            force,
            lambda,
            b,
            z1: -one_minus_z1 + 1.0,
            one_minus_z1,
            one_plus_z1,
            z3m1,
            beta,
            m,
            m1,
            k,
            form,
        }
    }

    /// λ = √(Kb/F) in nm.
    pub fn lambda_nm(&self) -> D {
        self.lambda
    }
    /// b = M3·λ/Kb (dimensionless twist moment).
    pub fn b(&self) -> D {
        self.b
    }
    /// M3 in pN·nm.
    pub fn m3_pn_nm(&self) -> D {
        self.b * self.force * self.lambda
    }
    /// z1 = cos θ at the apex.
    pub fn z1(&self) -> D {
        self.z1
    }
    /// z3 − 1 ≥ 0.
    pub fn z3_minus_1(&self) -> D {
        self.z3m1
    }
    /// β = √((z3 − z1)/2), the factor in the elliptic argument βs/λ.
    pub fn beta(&self) -> D {
        self.beta
    }
    /// Elliptic parameter m = (1 − z1)/(z3 − z1) and its complement m1 = (z3 − 1)/(z3 − z1).
    pub fn parameter(&self) -> (D, D) {
        (self.m, self.m1)
    }
    /// h = (1 + z1 + z3 − z1·z3)/2, the conserved Kb|t′|²/(2F) + z.
    pub fn h(&self) -> D {
        // h − 1 = (1 − z1)(z3 − 1)/2
        self.one_minus_z1 * self.z3m1 * 0.5 + 1.0
    }
    /// Which form the loop-level quantities use.
    pub fn form(&self) -> LoopForm {
        self.form
    }

    /// Half the loop length, L1/2 = λK(m)/β in nm (`None` when z3 = 1 exactly: the loop is infinite).
    pub fn half_length_nm(&self) -> Option<D> {
        self.k.re().is_finite().then(|| self.lambda * self.k / self.beta)
    }

    fn check_s(&self, s: D) -> Result<(), DomainError> {
        if !s.re().is_finite() {
            return Err(DomainError::new("EndLoop", "s_nm", s.re(), "finite, |s| ≤ L1/2"));
        }
        // the azimuth grows like b·βs/(2λ): beyond |βs/λ| = 1e12 its f64 rounding (~1e-4 rad) makes the
        // transverse position meaningless
        if (self.beta * s / self.lambda).re().abs() > 1e12 {
            return Err(DomainError::new("EndLoop", "s_nm", s.re(), "|s| ≤ 1e12·λ/β (and |s| ≤ L1/2)"));
        }
        if self.k.re().is_finite() {
            let half = (self.lambda * self.k / self.beta).re();
            // one ulp of slack: s = ±L1/2 computed by the caller may round past the end.
            if s.re().abs() > half * (1.0 + 4.0 * f64::EPSILON) {
                return Err(DomainError::new("EndLoop", "s_nm", s.re(), "|s| ≤ L1/2 = λK(m)/β"));
            }
        }
        Ok(())
    }

    /// ν = (1 − z1)/(1 + z1) = −n, the characteristic of the azimuth integral.
    fn nu(&self) -> D {
        self.one_minus_z1 / self.one_plus_z1
    }

    /// Whether the homoclinic closed forms are used at arc length s: the finite form's first-order correction
    /// (m1/4)·cosh²v is below round-off there.
    fn homoclinic_at(&self, s: D) -> bool {
        let vr = (self.beta * s / self.lambda).re().abs();
        // cosh² v overflows past |v| ≈ 355; there m1·cosh²v ≥ 1 for any representable m1 > 0.
        self.m1.re() == 0.0 || (vr < 300.0 && self.m1.re() * vr.cosh().powi(2) < SWITCH)
    }

    fn point(&self, s: D) -> Point<D> {
        self.point_in(s, self.homoclinic_at(s))
    }

    fn point_in(&self, s: D, homoclinic: bool) -> Point<D> {
        let v = self.beta * s / self.lambda;
        let n = -self.nu();
        if crate::special::lift::worth_lifting::<D, 4>() {
            // (sn, cn, dn, E, Π) as functions of (v, m, m1, n), lifted to D by the chain rule (special::lift)
            let [sn, cn, dn, e, pi] = crate::special::lift::lift([v, self.m, self.m1, n], |[v, m, m1, n]| {
                let p = point_formulas(v, m, m1, n, homoclinic);
                [p.sn, p.cn, p.dn, p.e, p.pi]
            });
            return Point { sn, cn, dn, e, pi };
        }
        point_formulas(v, self.m, self.m1, n, homoclinic)
    }

    /// z(s) = Z′(s) = cos θ (paper eq 7 corrected), formed as 1 − (1 − z1)cn².
    pub fn z_prime(&self, s_nm: D) -> Result<D, DomainError> {
        self.check_s(s_nm)?;
        let p = self.point(s_nm);
        Ok(-self.one_minus_z1 * p.cn * p.cn + 1.0)
    }

    /// Position P(s) = (X, Y, Z) in nm.
    pub fn position(&self, s_nm: D) -> Result<Vector3<D>, DomainError> {
        self.check_s(s_nm)?;
        Ok(self.position_at(s_nm, &self.point(s_nm)))
    }

    fn azimuth(&self, p: &Point<D>) -> D {
        self.b / (self.beta * self.one_plus_z1) * p.pi
    }

    fn position_at(&self, s: D, p: &Point<D>) -> Vector3<D> {
        let v = self.beta * s / self.lambda;
        let (sphi, cphi) = self.azimuth(p).sin_cos();
        let one_plus_z = self.one_plus_z1 + self.one_minus_z1 * p.sn * p.sn;
        let pref = self.lambda * (self.one_minus_z1 / one_plus_z).sqrt();
        let a = self.beta * p.sn * p.dn * 2.0;
        let bc = self.b * p.cn;
        let x = pref * (-a * cphi + bc * sphi);
        let y = pref * (-a * sphi - bc * cphi);
        let z = s + self.lambda * (self.z3m1 * v / self.beta - self.beta * p.e * 2.0);
        Vector3::new(x, y, z)
    }

    /// Unit tangent t = (sin θ cos φ, sin θ sin φ, cos θ), sin θ = √(1 − z1)·cn·√(1 + z).
    pub fn tangent(&self, s_nm: D) -> Result<Vector3<D>, DomainError> {
        self.check_s(s_nm)?;
        let p = self.point(s_nm);
        let (sphi, cphi) = self.azimuth(&p).sin_cos();
        let one_plus_z = self.one_plus_z1 + self.one_minus_z1 * p.sn * p.sn;
        let sin_theta = (self.one_minus_z1 * one_plus_z).sqrt() * p.cn;
        Ok(Vector3::new(sin_theta * cphi, sin_theta * sphi, -self.one_minus_z1 * p.cn * p.cn + 1.0))
    }

    /// Curvature κ(s) = √(2(h − z))/λ in 1/nm, with h − z = (1 − z1)((z3 − 1)/2 + cn²).
    pub fn curvature(&self, s_nm: D) -> Result<D, DomainError> {
        self.check_s(s_nm)?;
        let p = self.point(s_nm);
        Ok((self.one_minus_z1 * (self.z3m1 * 0.5 + p.cn * p.cn) * 2.0).sqrt() / self.lambda)
    }

    /// Internal moment M(s) = M3·e_z − P × F·e_z = (−F·Y, F·X, M3) in pN·nm.
    pub fn moment(&self, s_nm: D) -> Result<Vector3<D>, DomainError> {
        let p = self.position(s_nm)?;
        let f = Vector3::new(D::zero(), D::zero(), self.force);
        Ok(Vector3::new(D::zero(), D::zero(), self.m3_pn_nm()) - cross(&p, &f))
    }

    /// Writhe of the loop relative to the straight rod along e_z (Fuller's formula,
    /// Wr = (1/2π)∫(1 − z)φ′ ds): finite (b/(πβ))·(2Π(n|m)/(1 + z1) − K(m)), homoclinic (2/π)·atan(2β/b).
    pub fn writhe(&self) -> D {
        match self.form {
            LoopForm::Homoclinic => (self.beta * 2.0 / self.b).atan() * (2.0 / PI),
            LoopForm::Finite => {
                let pi = pi_comp(-self.nu(), self.m1);
                self.b / (self.beta * PI) * (pi * 2.0 / self.one_plus_z1 - self.k)
            }
        }
    }

    /// Extension deficit L1 − (Z(L1/2) − Z(−L1/2)) in nm: finite 4βλE(m) − 2λ(z3 − 1)K/β; homoclinic 4βλ.
    pub fn extension_deficit_nm(&self) -> D {
        match self.form {
            LoopForm::Homoclinic => self.beta * self.lambda * 4.0,
            LoopForm::Finite => {
                self.beta * self.lambda * e_comp(self.m1) * 4.0
                    - self.lambda * self.z3m1 * self.k / self.beta * 2.0
            }
        }
    }

    /// Bending energy of the loop ∫(Kb/2)κ² ds = F·(h·L1 − ΔZ) = F·(deficit + (h − 1)·L1) in pN·nm;
    /// homoclinic 4βλF (the excess over the straight rod).
    pub fn bending_energy_pn_nm(&self) -> D {
        self.bending_energy_over_pn_nm(self.lambda * self.k / self.beta * 2.0)
    }

    /// [`Self::bending_energy_pn_nm`] with the loop's length L1 given (nm): F·(deficit + (h − 1)·L1), the form
    /// a constrained problem uses while its loop length is an unknown; homoclinic 4βλF whatever L1.
    pub fn bending_energy_over_pn_nm(&self, length_nm: D) -> D {
        let deficit = self.extension_deficit_nm();
        match self.form {
            LoopForm::Homoclinic => deficit * self.force,
            LoopForm::Finite => (deficit + (self.h() - 1.0) * length_nm) * self.force,
        }
    }
}

impl EndLoop<f64> {
    /// The loop whose ends sit at ±L1/2 (paper eqs 10 and 18b with the factor β: βL1/(2λ) = K(m)) for the
    /// given total length L1 (nm): z3 − 1 solved by bisection in ln(z3 − 1) over [1e-300, 1e6] (at most 2000
    /// halvings; the root is bracketed because L1 decreases monotonically from ∞ to 0 as z3 grows). A loop
    /// longer than the one at z3 − 1 = 1e-300 is homoclinic to round-off and is returned in that form.
    pub fn with_length(f: f64, kb: f64, m3: f64, length_nm: f64) -> Result<Self, DomainError> {
        if !(length_nm.is_finite() && length_nm > 0.0) {
            return Err(DomainError::new("EndLoop::with_length", "length_nm", length_nm, "(0, ∞) nm"));
        }
        let half = |eps: f64| -> Result<f64, DomainError> {
            let l = EndLoop::new(f, kb, m3, eps)?;
            Ok(l.lambda * l.k / l.beta)
        };
        let (mut lo, mut hi) = (1e-300f64.ln(), 1e6f64.ln());
        if half(lo.exp())? < 0.5 * length_nm {
            return EndLoop::new(f, kb, m3, 0.0);
        }
        if half(hi.exp())? > 0.5 * length_nm {
            return Err(DomainError::new(
                "EndLoop::with_length",
                "length_nm",
                length_nm,
                "longer than the loop at z3 − 1 = 1e6",
            ));
        }
        for _ in 0..2000 {
            let mid = 0.5 * (lo + hi);
            if half(mid.exp())? > 0.5 * length_nm {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 * lo.abs().max(1.0) {
                break;
            }
        }
        EndLoop::new(f, kb, m3, (0.5 * (lo + hi)).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the point where the automatic switch changes form, both forms agree to round-off (the neglected
    /// correction is < 1e-18 relative). Bounds, times (1 + v) for the condition number v·tanh v of sech v
    /// (a relative rounding of the AGM acts like one of u): sn, cn, dn 1e-15 (a few roundings of tanh/sech
    /// against the Gauss transformation); E, Π and the position/λ 4e-15 (sums of Carlson integrals, each
    /// with ~10 roundings).
    #[test]
    fn switch_between_finite_and_homoclinic_forms_is_continuous() {
        for &z3m1 in &[1e-20, 1e-26, 1e-40] {
            let l = EndLoop::new(2.0, 205.0, 28.0, z3m1).unwrap();
            assert_eq!(l.form(), LoopForm::Homoclinic);
            // Find the switch point by bisection in s.
            let (mut lo, mut hi) = (0.0, l.half_length_nm().unwrap());
            assert!(l.homoclinic_at(lo) && !l.homoclinic_at(hi));
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if l.homoclinic_at(mid) {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            for s in [lo, hi] {
                let cond = 1.0 + (l.beta() * s / l.lambda_nm()).abs();
                let (ph, pf) = (l.point_in(s, true), l.point_in(s, false));
                let (xh, xf) = (l.position_at(s, &ph), l.position_at(s, &pf));
                let d = (xh - xf).norm() / l.lambda_nm();
                assert!(d < 4e-15 * cond, "z3-1 = {z3m1:e}: jump {d:e} at s = {s}");
                for (a, b, tol) in [
                    (ph.sn, pf.sn, 1e-15),
                    (ph.cn, pf.cn, 1e-15),
                    (ph.dn, pf.dn, 1e-15),
                    (ph.e, pf.e, 4e-15),
                    (ph.pi, pf.pi, 4e-15),
                ] {
                    assert!((a - b).abs() <= tol * cond * a.abs(), "z3-1 = {z3m1:e}: {a} vs {b}");
                }
            }
        }
    }
}
