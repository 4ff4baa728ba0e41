//! Property tests of `plectoneme::special`: mathematical identities (values and dual-number derivatives) and
//! the domain contract (finite `Ok` inside the documented domain, `Err` outside), 10,000 cases each.
//!
//! # How the tolerances are set
//!
//! Every tolerance is "a few ulps times the condition number of the identity", written out per test:
//! if the computed f_i carry relative errors ≤ c·ε·(1 + κ_i), with κ_i = |u·∂f_i/∂u / f_i| (resp. m, x) the
//! condition number of f_i w.r.t. the input that an f64 algorithm may perturb by an ulp, an identity
//! I(f_1, f_2, ...) = 0 is violated by at most Σ |∂I/∂f_i|·|f_i|·c·ε·(1 + κ_i) plus the rounding of I itself.
//! The κ_i are evaluated from the computed values themselves (or from a dual number), never fitted to
//! the observed errors. `C_VAL` = 8 ulps for values; dual-number derivatives are held to the same contract as
//! in `special_accuracy.rs`, 1e-12 relative (times their own condition number).
mod common;
use num_dual::{Dual2_64, Dual64};
use plectoneme::special::{BesselK, Carlson, Elliptic, JacobiElliptic};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const EPS: f64 = f64::EPSILON;
/// A few ulps: the allowed relative error of a computed value, per unit of (1 + κ).
const C_VAL: f64 = 8.0 * EPS;
/// The accuracy contract for dual-number derivatives (as in `special_accuracy.rs`).
const C_DER: f64 = 1e-12;

/// 10,000 cases per property. The cases are drawn afresh on every run (set `PROPTEST_RNG_SEED=<u64>` to
/// replay a run); failures are not persisted to a regressions file, proptest prints the shrunk input instead.
fn cfg() -> ProptestConfig {
    common::proptest_config(10_000)
}

/// log-uniform m1 in [1e-300, 1].
fn m1_log() -> impl Strategy<Value = f64> {
    (-300.0f64..=0.0).prop_map(|e| 10f64.powf(e).min(1.0))
}

/// m in [0, 1): uniform, plus log-uniform tiny values and values close to 1.
fn m_any() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 0.0f64..1.0,
        1 => (-300.0f64..-1.0).prop_map(|e| 10f64.powf(e)),
        2 => (-15.0f64..-1.0).prop_map(|e| 1.0 - 10f64.powf(e)),
        1 => Just(0.0),
    ]
}

fn quarter_period(m: f64) -> f64 {
    m.ellip_k().expect("K(m) for m in [0, 1)")
}

fn quarter_period_comp(m1: f64) -> f64 {
    m1.ellip_k_comp().expect("K(1 - m1) for m1 in (0, 1]")
}

fn check_close(what: &str, got: f64, want: f64, tol: f64) -> Result<(), TestCaseError> {
    let err = (got - want).abs();
    prop_assert!(err <= tol, "{what}: got {got:e}, want {want:e}, |diff| = {err:e} > tol {tol:e}");
    Ok(())
}

// ------------------------------------------------------------------------------------------------------
// Jacobi: algebraic identities
// ------------------------------------------------------------------------------------------------------

/// sn² + cn² = 1 and dn² + m·sn² = 1 at (u, m, m1). The identity holds for every u, so an ulp-sized
/// backward perturbation of u common to sn, cn, dn leaves it intact; independent perturbations of sn and cn
/// cost 2|sn·sn′ − ... | ≤ 2|u·sn·cn·dn| per unit ε each. Bound:
/// C_VAL·(2 + 4|u·sn·cn·dn|) + 2ε for the rounding of the sum (and m·sn² = sn² − m1·sn² is formed without
/// rounding m = 1 − m1).
fn jacobi_algebraic(
    u: f64,
    m: f64,
    m1: f64,
    j: plectoneme::special::Jacobi<f64>,
) -> Result<(), TestCaseError> {
    let (sn, cn, dn) = (j.sn, j.cn, j.dn);
    prop_assert!(sn.is_finite() && cn.is_finite() && dn.is_finite());
    let w = (u * sn * cn * dn).abs();
    let tol = C_VAL * (2.0 + 4.0 * w) + 2.0 * EPS;
    check_close("sn^2 + cn^2", sn * sn + cn * cn, 1.0, tol)?;
    let msn2 = if m1 < 0.5 { sn * sn - m1 * sn * sn } else { m * sn * sn };
    let tol = C_VAL * (2.0 + 4.0 * m * w) + 2.0 * EPS;
    check_close("dn^2 + m sn^2", dn * dn + msn2, 1.0, tol)?;
    Ok(())
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn jacobi_pythagoras_direct(m in prop_oneof![9 => 0.0f64..1.0, 1 => (-15.0f64..-1.0).prop_map(|e| 1.0 - 10f64.powf(e))],
                                t in -1.0f64..=1.0) {
        let u = t * quarter_period(m);
        let j = u.jacobi(m).unwrap();
        jacobi_algebraic(u, m, 1.0 - m, j)?;
    }

    #[test]
    fn jacobi_pythagoras_comp(m1 in m1_log(), t in -1.0f64..=1.0) {
        let u = t * quarter_period_comp(m1);
        let j = u.jacobi_comp(m1).unwrap();
        jacobi_algebraic(u, 1.0 - m1, m1, j)?;
    }
}

// ------------------------------------------------------------------------------------------------------
// Jacobi: derivatives in u through Dual64
// ------------------------------------------------------------------------------------------------------

/// d sn/du = cn dn, d cn/du = −sn dn, d dn/du = −m sn cn, d am/du = dn.
/// The dual part g̃ has relative error ≤ C_DER·(1 + κ_g), κ_g = |u g′/g| with g′ the second derivative
/// (computed from the values: sn″ = −sn(dn² + m cn²), cn″ = cn(m sn² − dn²), dn″ = m dn(sn² − cn²));
/// the right-hand side is a product of two values, each within C_VAL·(1 + κ): the tolerance is the sum.
fn jacobi_u_derivatives(u: f64, m: f64, m1: f64, comp: bool) -> Result<(), TestCaseError> {
    let ud = Dual64::from_re(u).derivative();
    let (j, am) = if comp {
        let p = Dual64::from_re(m1);
        (ud.jacobi_comp(p).unwrap(), ud.jacobi_am_comp(p).unwrap())
    } else {
        let p = Dual64::from_re(m);
        (ud.jacobi(p).unwrap(), ud.jacobi_am(p).unwrap())
    };
    let (sn, cn, dn) = (j.sn.re, j.cn.re, j.dn.re);
    let au = u.abs();
    // κ of the values w.r.t. u
    let k_sn = if sn != 0.0 { (au * cn * dn / sn).abs() } else { 0.0 };
    let k_cn = if cn != 0.0 { (au * sn * dn / cn).abs() } else { 0.0 };
    let k_dn = (au * m * sn * cn / dn).abs();
    let checks = [
        ("d sn/du = cn dn", j.sn.eps, cn * dn, au * (sn * (dn * dn + m * cn * cn)).abs(), k_cn + k_dn, sn),
        ("d cn/du = -sn dn", j.cn.eps, -sn * dn, au * (cn * (m * sn * sn - dn * dn)).abs(), k_sn + k_dn, cn),
        (
            "d dn/du = -m sn cn",
            j.dn.eps,
            -m * sn * cn,
            au * (m * dn * (sn * sn - cn * cn)).abs(),
            k_sn + k_cn,
            dn,
        ),
        ("d am/du = dn", am.eps, dn, au * (m * sn * cn).abs(), k_dn, am.re),
    ];
    for (what, got, want, u_gprime, k_rhs, f) in checks {
        // + 1e-15·|f|: a derivative that vanishes with m (d dn/du ∝ m) is formed from O(|f|) dual parts, so it
        // carries a few ulps of |f| absolutely (the derivative contract documented in docs/numerics.md).
        let tol =
            C_DER * (want.abs() + u_gprime) + C_VAL * want.abs() * (2.0 + k_rhs) + 1e-15 * f.abs() + 1e-300;
        check_close(what, got, want, tol)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn jacobi_du_direct(m in m_any(), t in -1.0f64..=1.0) {
        let u = t * quarter_period(m);
        jacobi_u_derivatives(u, m, 1.0 - m, false)?;
    }

    #[test]
    fn jacobi_du_comp(m1 in m1_log(), t in -1.0f64..=1.0) {
        let u = t * quarter_period_comp(m1);
        jacobi_u_derivatives(u, 1.0 - m1, m1, true)?;
    }
}

// ------------------------------------------------------------------------------------------------------
// Complete integrals: Legendre's relation, complementary entry points, dK/dm, dE/dm
// ------------------------------------------------------------------------------------------------------

/// (value, relative condition number m·f′/f) of f at m, from a dual number seeded on m.
fn val_kappa(f: impl Fn(Dual64) -> Dual64, m: f64) -> (f64, f64) {
    let d = f(Dual64::from_re(m).derivative());
    (d.re, if d.re != 0.0 { (m * d.eps / d.re).abs() } else { 0.0 })
}

proptest! {
    #![proptest_config(cfg())]

    /// E K′ + E′ K − K K′ = π/2 with K′ = K(1 − m) = ellip_k_comp(m), E′ = ellip_e_comp(m).
    /// Each product carries the relative errors of its two factors, C_VAL·(1 + κ) each, κ = |m f′/f| taken
    /// from a dual number (large for K(m), E(m) at m → 1, where an ulp of m is a large relative change of
    /// 1 − m); the sum adds one ε per term. The identity itself cancels (terms ~ ln(1/m) ≫ π/2 for small m),
    /// which the tolerance reflects through the sizes of the terms.
    #[test]
    fn legendre_relation(m in prop_oneof![(1e-300f64..1.0).prop_map(|x| x), (-300.0f64..0.0).prop_map(|e| 10f64.powf(e).min(0.999_999))]) {
        let (k, kk) = val_kappa(|x| x.ellip_k().unwrap(), m);
        let (e, ke) = val_kappa(|x| x.ellip_e().unwrap(), m);
        let (kp, kkp) = val_kappa(|x| x.ellip_k_comp().unwrap(), m);
        let (ep, kep) = val_kappa(|x| x.ellip_e_comp().unwrap(), m);
        let (t1, t2, t3) = (e * kp, ep * k, k * kp);
        let tol = C_VAL * (t1.abs() * (2.0 + ke + kkp) + t2.abs() * (2.0 + kep + kk) + t3.abs() * (2.0 + kk + kkp))
            + 3.0 * EPS * (t1.abs() + t2.abs() + t3.abs());
        check_close("E K' + E' K - K K'", t1 + t2 - t3, FRAC_PI_2, tol)?;
    }

    /// ellip_k(m) = ellip_k_comp(1 − m) and ellip_e(m) = ellip_e_comp(1 − m) where 1 − m is exact:
    /// m = k·2^-53 ≤ 1/2 (then 1 − m = (2^53 − k)·2^-53 is a double) or m ∈ [1/2, 1) (Sterbenz).
    /// Same mathematical input, so only the rounding of the two code paths differs: 4 ulps.
    #[test]
    fn complementary_entry_points_agree(m in prop_oneof![
        (0u64..=(1u64 << 52)).prop_map(|k| k as f64 * 2f64.powi(-53)),
        0.5f64..1.0,
    ]) {
        let m1 = 1.0 - m;
        prop_assert_eq!(1.0 - m1, m);
        let (a, b) = (m.ellip_k().unwrap(), m1.ellip_k_comp().unwrap());
        check_close("K(m) vs K_comp(1-m)", a, b, 4.0 * EPS * b.abs())?;
        let (a, b) = (m.ellip_e().unwrap(), m1.ellip_e_comp().unwrap());
        check_close("E(m) vs E_comp(1-m)", a, b, 4.0 * EPS * b.abs())?;
    }

    /// dK/dm = (E − m1 K)/(2 m m1) and dE/dm = (E − K)/(2m), dual number seeded on m (direct entry).
    /// Left side: C_DER·(1 + κ′), κ′ = |m K″/K′| from a Dual2. Right side: the numerator cancels for small m,
    /// so its error is C_VAL·(|E|(1 + κ_E) + |m1 K|(1 + κ_K)) (plus the rounding of m1 = 1 − m), divided by
    /// |2 m m1|.
    #[test]
    fn dk_dm_direct(m in prop_oneof![1e-6f64..1.0, (-15.0f64..-1.0).prop_map(|e| 1.0 - 10f64.powf(e))]) {
        let m1 = 1.0 - m;
        let k2 = Dual2_64::from_re(m).derivative().ellip_k().unwrap();
        let e2 = Dual2_64::from_re(m).derivative().ellip_e().unwrap();
        let (k, dk, d2k) = (k2.re, k2.v1, k2.v2);
        let (e, de, d2e) = (e2.re, e2.v1, e2.v2);
        let kk = (m * dk / k).abs();
        let ke = (m * de / e).abs();
        let rhs = (e - m1 * k) / (2.0 * m * m1);
        let tol = C_DER * dk.abs() * (1.0 + (m * d2k / dk).abs())
            + C_VAL * (e.abs() * (1.0 + ke) + (m1 * k).abs() * (2.0 + kk)) / (2.0 * m * m1).abs();
        check_close("dK/dm", dk, rhs, tol)?;
        let rhs = (e - k) / (2.0 * m);
        let tol = C_DER * de.abs() * (1.0 + (m * d2e / de).abs())
            + C_VAL * (e.abs() * (1.0 + ke) + k.abs() * (1.0 + kk)) / (2.0 * m).abs();
        check_close("dE/dm", de, rhs, tol)?;
    }

    /// The same through the complementary entry points, dual seeded on m1 (log-uniform down to 1e-300):
    /// dK/dm1 = −(E − m1 K)/(2 m m1), dE/dm1 = (K − E)/(2m), m = 1 − m1 (m ≥ 1/2, its rounding ≤ ε/2).
    /// κ's w.r.t. m1 are O(1) here, so the tolerances are essentially C_DER and a few ulps.
    #[test]
    fn dk_dm1_comp(m1 in (-300.0f64..(0.5f64).log10()).prop_map(|e| 10f64.powf(e))) {
        let m = 1.0 - m1;
        let k2 = Dual2_64::from_re(m1).derivative().ellip_k_comp().unwrap();
        let e2 = Dual2_64::from_re(m1).derivative().ellip_e_comp().unwrap();
        let (k, dk, d2k) = (k2.re, k2.v1, k2.v2);
        let (e, de, d2e) = (e2.re, e2.v1, e2.v2);
        let kk = (m1 * dk / k).abs();
        let ke = (m1 * de / e).abs();
        let rhs = -(e - m1 * k) / (2.0 * m * m1);
        let tol = C_DER * dk.abs() * (1.0 + (m1 * d2k / dk).abs())
            + C_VAL * (e.abs() * (2.0 + ke) + (m1 * k).abs() * (2.0 + kk)) / (2.0 * m * m1).abs();
        check_close("dK/dm1", dk, rhs, tol)?;
        let rhs = (k - e) / (2.0 * m);
        let tol = C_DER * de.abs() * (1.0 + (m1 * d2e / de).abs())
            + C_VAL * (e.abs() * (2.0 + ke) + k.abs() * (2.0 + kk)) / (2.0 * m).abs();
        check_close("dE/dm1", de, rhs, tol)?;
    }
}

// ------------------------------------------------------------------------------------------------------
// Bessel K0, K1
// ------------------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(cfg())]

    /// K0′ = −K1 (Dual64), K0″ = K0 + K1/x (Dual2_64), K1′ = −K0 − K1/x (Dual64), x log-uniform in
    /// [1e-6, 700]. Derivative parts: C_DER·(1 + κ′) with κ′ = |x g′/g| of the derivative g, evaluated from
    /// the values via the Bessel recurrences (≈ x + 2 for large x, O(1) for small x). Right-hand sides are
    /// sums of positive terms: C_VAL·(1 + κ) per term, κ = |x f′/f| from the values.
    #[test]
    fn bessel_derivatives(x in (-6.0f64..700f64.log10()).prop_map(|e| 10f64.powf(e))) {
        let k0 = x.bessel_k0().unwrap();
        let k1 = x.bessel_k1().unwrap();
        let k0d = Dual64::from_re(x).derivative().bessel_k0().unwrap();
        let k1d = Dual64::from_re(x).derivative().bessel_k1().unwrap();
        let k0dd = Dual2_64::from_re(x).derivative().bessel_k0().unwrap();
        let kap0 = x * k1 / k0; // |x K0'/K0|
        let kap1 = 1.0 + x * k0 / k1; // |x K1'/K1|
        // K0' = -K1: kappa of K0' = kappa of K1
        check_close("K0' = -K1", k0d.eps, -k1, C_DER * k1 * (1.0 + kap1) + C_VAL * k1 * (1.0 + kap1))?;
        prop_assert!((k0dd.v1 + k1).abs() <= C_DER * k1 * (1.0 + kap1) + C_VAL * k1 * (1.0 + kap1),
            "K0' from Dual2: {} vs {}", k0dd.v1, -k1);
        // K0'' = K0 + K1/x; its own kappa: x K0'''/K0'' = (x K1 + K0 + 2 K1/x)/(K0 + K1/x)
        let g = k0 + k1 / x;
        let kap_g = (x * k1 + k0 + 2.0 * k1 / x) / g;
        let tol = C_DER * g * (1.0 + kap_g) + C_VAL * (k0 * (1.0 + kap0) + k1 / x * (2.0 + kap1));
        check_close("K0'' = K0 + K1/x", k0dd.v2, g, tol)?;
        // K1' = -K0 - K1/x = -K0'': the same quantity, so the same tolerance
        // (x |K1''/K1'| = (x K1 + K0 + 2 K1/x)/(K0 + K1/x) = kap_g).
        check_close("K1' = -K0 - K1/x", k1d.eps, -g, tol)?;
        // values themselves are finite and positive
        prop_assert!(k0 > 0.0 && k1 > 0.0);
    }
}

// ------------------------------------------------------------------------------------------------------
// Domain contract: finite Ok inside, Err outside
// ------------------------------------------------------------------------------------------------------

fn finite_ok(what: &str, r: Result<f64, plectoneme::DomainError>) -> Result<(), TestCaseError> {
    match r {
        Ok(v) => {
            prop_assert!(v.is_finite(), "{what}: returned non-finite {v}");
            Ok(())
        }
        Err(e) => Err(TestCaseError::fail(format!("{what}: unexpected Err: {e}"))),
    }
}

fn is_err(what: &str, r: Result<f64, plectoneme::DomainError>) -> Result<(), TestCaseError> {
    prop_assert!(r.is_err(), "{what}: expected Err, got {:?}", r);
    Ok(())
}

/// m in [0, 1] with edge values.
fn m_closed() -> impl Strategy<Value = f64> {
    prop_oneof![5 => 0.0f64..=1.0, 1 => Just(0.0), 1 => Just(1.0), 1 => (-320.0f64..0.0).prop_map(|e| 10f64.powf(e)),
                1 => (-16.0f64..0.0).prop_map(|e| 1.0 - 10f64.powf(e))]
}

/// m1 in [0, 1] with edge values, including subnormal m1.
fn m1_closed() -> impl Strategy<Value = f64> {
    prop_oneof![3 => (-323.0f64..=0.0).prop_map(|e| 10f64.powf(e).min(1.0)), 2 => 0.0f64..=1.0, 1 => Just(0.0),
                1 => Just(1.0), 1 => Just(f64::from_bits(1))]
}

/// Any finite real of moderate size for φ and u (the reduction by π or 2K stays meaningful).
fn real_arg() -> impl Strategy<Value = f64> {
    prop_oneof![4 => -10.0f64..10.0, 2 => -1e4f64..1e4, 1 => -1e6f64..1e6, 1 => Just(0.0), 1 => Just(FRAC_PI_2),
                1 => Just(-FRAC_PI_2), 1 => Just(PI)]
}

/// An invalid parameter value for m or m1 (outside [0, 1], or not finite).
fn bad_param() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        (1.0f64..1e10).prop_filter("> 1", |x| *x > 1.0),
        (-1e10f64..0.0).prop_filter("< 0", |x| *x < 0.0),
        Just(1.0 + EPS),
        Just(-f64::from_bits(1))
    ]
}

fn non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
}

// One property per group of functions, so that a failure in one group does not hide the others.
proptest! {
    #![proptest_config(cfg())]

    /// Complete integrals: finite Ok for m ∈ [0, 1] (K, Π: m < 1, they diverge at m = 1), m1 ∈ [0, 1]
    /// (K, Π: m1 > 0), n < 1.
    #[test]
    fn in_domain_complete(m in m_closed(), m1 in m1_closed(),
                          n in prop_oneof![3 => -1e3f64..1.0, 1 => -10.0f64..0.95, 1 => Just(0.0)]) {
        let ctx = format!("m={m:e} m1={m1:e} n={n:e}");
        if m < 1.0 {
            finite_ok(&format!("ellip_k {ctx}"), m.ellip_k())?;
            finite_ok(&format!("ellip_pi {ctx}"), n.ellip_pi(m))?;
        }
        if m1 > 0.0 {
            finite_ok(&format!("ellip_k_comp {ctx}"), m1.ellip_k_comp())?;
            finite_ok(&format!("ellip_pi_comp {ctx}"), n.ellip_pi_comp(m1))?;
        }
        finite_ok(&format!("ellip_e {ctx}"), m.ellip_e())?;
        finite_ok(&format!("ellip_e_comp {ctx}"), m1.ellip_e_comp())?;
    }

    /// Incomplete integrals: any finite φ for m < 1 (|φ| < π/2 at m = 1 for F and Π), n·sin²φ < 1
    /// (n < 1 for |φ| > π/2).
    #[test]
    fn in_domain_incomplete(m in m_closed(), m1 in m1_closed(), x in real_arg(),
                            n in prop_oneof![3 => -1e3f64..1.0, 1 => -10.0f64..0.95, 1 => Just(0.0)],
                            big_n in 1.0f64..1e3, s in 0.0f64..0.999) {
        let ctx = format!("phi={x:e} m={m:e} m1={m1:e} n={n:e}");
        let inside = x.abs() < FRAC_PI_2 * (1.0 - 1e-9);
        if m < 1.0 || inside {
            finite_ok(&format!("ellip_f {ctx}"), x.ellip_f(m))?;
            finite_ok(&format!("ellip_pi_inc {ctx}"), x.ellip_pi_inc(n, m))?;
        }
        if m1 > 0.0 || inside {
            finite_ok(&format!("ellip_f_comp {ctx}"), x.ellip_f_comp(m1))?;
            finite_ok(&format!("ellip_pi_inc_comp {ctx}"), x.ellip_pi_inc_comp(n, m1))?;
        }
        finite_ok(&format!("ellip_e_inc {ctx}"), x.ellip_e_inc(m))?;
        finite_ok(&format!("ellip_e_inc_comp {ctx}"), x.ellip_e_inc_comp(m1))?;
        // Π with n > 1 where n sin²φ < 1: |φ| < asin(1/√n)
        let phi_small = s * (1.0 / big_n.sqrt()).asin();
        finite_ok(&format!("ellip_pi_inc n>1 phi={phi_small:e} n={big_n:e} m={m:e}"), phi_small.ellip_pi_inc(big_n, m))?;
        finite_ok(&format!("ellip_pi_inc_comp n>1 phi={phi_small:e} n={big_n:e} m1={m1:e}"),
                  (-phi_small).ellip_pi_inc_comp(big_n, m1))?;
    }

    /// Jacobi functions: any finite u, m ∈ [0, 1], m1 ∈ [0, 1].
    #[test]
    fn in_domain_jacobi(m in m_closed(), m1 in m1_closed(), y in real_arg()) {
        let ctx = format!("u={y:e} m={m:e} m1={m1:e}");
        let j = y.jacobi(m);
        prop_assert!(j.is_ok(), "jacobi {ctx}: {j:?}");
        let j = j.unwrap();
        prop_assert!(j.sn.is_finite() && j.cn.is_finite() && j.dn.is_finite(), "jacobi {ctx}: {j:?}");
        let j = y.jacobi_comp(m1);
        prop_assert!(j.is_ok(), "jacobi_comp {ctx}: {j:?}");
        let j = j.unwrap();
        prop_assert!(j.sn.is_finite() && j.cn.is_finite() && j.dn.is_finite(), "jacobi_comp {ctx}: {j:?}");
        finite_ok(&format!("jacobi_am {ctx}"), y.jacobi_am(m))?;
        finite_ok(&format!("jacobi_am_comp {ctx}"), y.jacobi_am_comp(m1))?;
    }

    /// Bessel, x > 0 (K1 ~ 1/x overflows below ~1e-308, so x ≥ 1e-300; K0 underflows to 0 beyond ~705).
    #[test]
    fn in_domain_bessel(bx in (-300.0f64..3.0).prop_map(|e| 10f64.powf(e))) {
        finite_ok(&format!("bessel_k0 x={bx:e}"), bx.bessel_k0())?;
        finite_ok(&format!("bessel_k1 x={bx:e}"), bx.bessel_k1())?;
    }

    /// Carlson, arguments in [1e-100, 1e100] (results then stay inside the f64 range: R_F ≲ 1e50,
    /// R_D, R_J ≲ 1e150 up to logarithms), also with one zero among x, y, z.
    #[test]
    fn in_domain_carlson(cx in (-100.0f64..100.0).prop_map(|e| 10f64.powf(e)),
                         cy in (-100.0f64..100.0).prop_map(|e| 10f64.powf(e)),
                         cz in (-100.0f64..100.0).prop_map(|e| 10f64.powf(e)),
                         cp in (-100.0f64..100.0).prop_map(|e| 10f64.powf(e))) {
        let cctx = format!("carlson x={cx:e} y={cy:e} z={cz:e} p={cp:e}");
        finite_ok(&format!("rf {cctx}"), cx.carlson_rf(cy, cz))?;
        finite_ok(&format!("rf(0,y,z) {cctx}"), 0.0.carlson_rf(cy, cz))?;
        finite_ok(&format!("rd {cctx}"), cx.carlson_rd(cy, cz))?;
        finite_ok(&format!("rd(0,y,z) {cctx}"), 0.0.carlson_rd(cy, cz))?;
        finite_ok(&format!("rc {cctx}"), cx.carlson_rc(cy))?;
        finite_ok(&format!("rc(0,y) {cctx}"), 0.0.carlson_rc(cy))?;
    }

    /// R_J separately (it has its own failure mode when p is small compared with x, y, z).
    #[test]
    /// Domain of the R_J claim: arguments within 1e-60 … 1e60 (the complete and incomplete Π use R_J with
    /// arguments in [1e-300, 1] plus p = 1 − n sin²φ, covered by the reference table; products of two tiny
    /// arguments of ~1e-80 underflow in α, β of the duplication).
    fn in_domain_carlson_rj(cx in (-60.0f64..60.0).prop_map(|e| 10f64.powf(e)),
                            cy in (-60.0f64..60.0).prop_map(|e| 10f64.powf(e)),
                            cz in (-60.0f64..60.0).prop_map(|e| 10f64.powf(e)),
                            cp in (-60.0f64..60.0).prop_map(|e| 10f64.powf(e))) {
        let cctx = format!("carlson x={cx:e} y={cy:e} z={cz:e} p={cp:e}");
        // Documented domain: p ≤ 1e30·max(x, y, z) (beyond it the duplication does not converge); there the
        // contract is a typed error naming p.
        for (x, what) in [(cx, "rj"), (0.0, "rj(0,y,z,p)")] {
            if cp > 1e30 * x.max(cy).max(cz) {
                let e = x.carlson_rj(cy, cz, cp);
                prop_assert!(matches!(&e, Err(d) if d.argument == "p"), "{what} {cctx}: expected Err(p), got {e:?}");
            } else {
                finite_ok(&format!("{what} {cctx}"), x.carlson_rj(cy, cz, cp))?;
            }
        }
    }
}

proptest! {
    #![proptest_config(cfg())]

    /// Err for a parameter m or m1 outside [0, 1] or not finite.
    #[test]
    fn out_of_domain_parameter(bad in bad_param(), x in real_arg()) {
        is_err("ellip_k(bad)", bad.ellip_k())?;
        is_err("ellip_k_comp(bad)", bad.ellip_k_comp())?;
        is_err("ellip_e(bad)", bad.ellip_e())?;
        is_err("ellip_e_comp(bad)", bad.ellip_e_comp())?;
        is_err("ellip_pi(bad m)", (-0.5f64).ellip_pi(bad))?;
        is_err("ellip_pi_comp(bad m1)", (-0.5f64).ellip_pi_comp(bad))?;
        is_err("ellip_f(bad m)", x.ellip_f(bad))?;
        is_err("ellip_f_comp(bad m1)", x.ellip_f_comp(bad))?;
        is_err("ellip_e_inc(bad m)", x.ellip_e_inc(bad))?;
        is_err("ellip_e_inc_comp(bad m1)", x.ellip_e_inc_comp(bad))?;
        is_err("ellip_pi_inc(bad m)", x.ellip_pi_inc(-0.5, bad))?;
        is_err("ellip_pi_inc_comp(bad m1)", x.ellip_pi_inc_comp(-0.5, bad))?;
        prop_assert!(x.jacobi(bad).is_err() && x.jacobi_comp(bad).is_err());
        is_err("jacobi_am(bad m)", x.jacobi_am(bad))?;
        is_err("jacobi_am_comp(bad m1)", x.jacobi_am_comp(bad))?;
    }

    /// Err for a non-finite φ, u, n or x.
    #[test]
    fn out_of_domain_non_finite(nf in non_finite(), ok_m in 0.0f64..0.99) {
        is_err("ellip_pi(nf n)", nf.ellip_pi(ok_m))?;
        is_err("ellip_pi_comp(nf n)", nf.ellip_pi_comp(1.0 - ok_m))?;
        is_err("ellip_f(nf phi)", nf.ellip_f(ok_m))?;
        is_err("ellip_f_comp(nf phi)", nf.ellip_f_comp(1.0 - ok_m))?;
        is_err("ellip_e_inc(nf phi)", nf.ellip_e_inc(ok_m))?;
        is_err("ellip_e_inc_comp(nf phi)", nf.ellip_e_inc_comp(1.0 - ok_m))?;
        is_err("ellip_pi_inc(nf phi)", nf.ellip_pi_inc(-0.5, ok_m))?;
        is_err("ellip_pi_inc(nf n)", 0.7f64.ellip_pi_inc(nf, ok_m))?;
        is_err("ellip_pi_inc_comp(nf phi)", nf.ellip_pi_inc_comp(-0.5, 1.0 - ok_m))?;
        is_err("ellip_pi_inc_comp(nf n)", 0.7f64.ellip_pi_inc_comp(nf, 1.0 - ok_m))?;
        prop_assert!(nf.jacobi(ok_m).is_err() && nf.jacobi_comp(1.0 - ok_m).is_err());
        is_err("jacobi_am(nf u)", nf.jacobi_am(ok_m))?;
        is_err("jacobi_am_comp(nf u)", nf.jacobi_am_comp(1.0 - ok_m))?;
        is_err("bessel_k0(nf)", nf.bessel_k0())?;
        is_err("bessel_k1(nf)", nf.bessel_k1())?;
    }

    /// Err for x ≤ 0 (Bessel), n ≥ 1 (complete Π), n·sin²φ ≥ 1 (incomplete Π), and the divergent boundary
    /// points K(1), Π(n|1), F(φ|1) and Π(φ, n|1) with |φ| > π/2.
    #[test]
    fn out_of_domain_other(ok_m in 0.0f64..0.99, n_bad in 1.0f64..1e3,
                           bx in prop_oneof![Just(0.0), Just(-0.0), -1e3f64..0.0]) {
        is_err("bessel_k0(x<=0)", bx.bessel_k0())?;
        is_err("bessel_k1(x<=0)", bx.bessel_k1())?;
        is_err("ellip_pi(n>=1)", n_bad.ellip_pi(ok_m))?;
        is_err("ellip_pi_comp(n>=1)", n_bad.ellip_pi_comp(1.0 - ok_m))?;
        // φ with sin²φ ≥ 1/n (slightly above asin(1/√n), or π/2 if rounding undoes that)
        let phi = (1.0 / n_bad.sqrt()).asin() * 1.0000001;
        let phi = if (n_bad * phi.sin() * phi.sin()) >= 1.0 { phi } else { FRAC_PI_2 };
        is_err("ellip_pi_inc(n sin^2 >= 1)", phi.ellip_pi_inc(n_bad, ok_m))?;
        is_err("ellip_pi_inc_comp(n sin^2 >= 1)", (-phi).ellip_pi_inc_comp(n_bad, 1.0 - ok_m))?;
        is_err("ellip_k(1)", 1.0f64.ellip_k())?;
        is_err("ellip_k_comp(0)", 0.0f64.ellip_k_comp())?;
        is_err("ellip_pi(n|1)", (-0.5f64).ellip_pi(1.0))?;
        is_err("ellip_pi_comp(n|m1=0)", (-0.5f64).ellip_pi_comp(0.0))?;
        // (the double nearest π/2 is below π/2, where F(φ|1) = atanh(sin φ) is still finite; use |φ| > π/2)
        is_err("ellip_f(2|1)", 2.0f64.ellip_f(1.0))?;
        is_err("ellip_f_comp(-2|m1=0)", (-2.0f64).ellip_f_comp(0.0))?;
        is_err("ellip_pi_inc(2, n|1)", 2.0f64.ellip_pi_inc(-0.5, 1.0))?;
    }

    /// Carlson: Err for negative or non-finite arguments, more than one zero among x, y, z, and
    /// z ≤ 0 (R_D), p ≤ 0 (R_J), y ≤ 0 (R_C).
    #[test]
    fn out_of_domain_carlson(neg in prop_oneof![-1e10f64..0.0, Just(-f64::from_bits(1))], nf in non_finite()) {
        prop_assume!(neg < 0.0);
        is_err("rf(neg)", neg.carlson_rf(1.0, 2.0))?;
        is_err("rf(nf)", 1.0f64.carlson_rf(nf, 2.0))?;
        is_err("rf(0,0,z)", 0.0f64.carlson_rf(0.0, 2.0))?;
        is_err("rd(neg)", 1.0f64.carlson_rd(neg, 2.0))?;
        is_err("rd(z=0)", 1.0f64.carlson_rd(1.0, 0.0))?;
        is_err("rd(0,0,z)", 0.0f64.carlson_rd(0.0, 2.0))?;
        is_err("rd(nf)", 1.0f64.carlson_rd(1.0, nf))?;
        is_err("rj(neg)", 1.0f64.carlson_rj(1.0, neg, 1.0))?;
        is_err("rj(p<=0)", 1.0f64.carlson_rj(1.0, 2.0, neg))?;
        is_err("rj(p=0)", 1.0f64.carlson_rj(1.0, 2.0, 0.0))?;
        is_err("rj(nf)", nf.carlson_rj(1.0, 2.0, 1.0))?;
        is_err("rc(neg)", neg.carlson_rc(1.0))?;
        is_err("rc(y=0)", 1.0f64.carlson_rc(0.0))?;
        is_err("rc(y<0)", 1.0f64.carlson_rc(neg))?;
        is_err("rc(nf)", 1.0f64.carlson_rc(nf))?;
    }
}
