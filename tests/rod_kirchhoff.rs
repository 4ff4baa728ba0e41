//! The closed-form end loop against the Kirchhoff rod equations (paper eqs 1–3).
//!
//! 1. Direct integration: from the closed form's data at the apex (P, t, M at s = 0) the Kirchhoff equations
//!    P′ = t, t′ = M × t / Kb, M′ = F e_z × t are integrated with an adaptive Dormand–Prince 5(4) scheme at
//!    1e-14 local tolerance, and position and tangent are compared with the closed form along the loop.
//! 2. Residuals by exact differentiation: P(s) is evaluated with third-order dual numbers in s, and the force
//!    and moment balance M′ + t × F e_z = 0 with M = Kb t × t′ + M3 t, |t| = 1 and M·e_z = M3 are checked.
//! 3. The erratum: the printed eq 7 (argument s/λ without β) fails both checks.
use nalgebra::Vector3;
use num_dual::{Dual3_64, DualNum};
use plectoneme::rod::EndLoop;
use plectoneme::special::JacobiElliptic;

const F: f64 = 2.0; // pN
const KB: f64 = 205.0; // pN nm²

/// (b, z3 − 1): six cases from the homoclinic limit to a short, strongly finite loop.
const CASES: [(f64, f64); 6] = [(1.5, 1e-3), (1.2, 0.2), (1.6, 0.0), (0.6, 0.05), (1.9, 1.0), (1.0, 1e-12)];

fn make(b: f64, z3m1: f64) -> EndLoop<f64> {
    let lambda = (KB / F).sqrt();
    EndLoop::new(F, KB, b * KB / lambda, z3m1).unwrap()
}

/// Arc-length range to check: the whole loop for finite forms; |βs/λ| ≤ 8 for the homoclinic loop, whose
/// tails approach the straight state exponentially (sech²8 = 4.5e-7) and where the ODE is unstable
/// (perturbations grow like e^{βs/λ}), so integrating further would test the integrator, not the solution.
fn s_max(l: &EndLoop<f64>) -> f64 {
    let cap = 8.0 * l.lambda_nm() / l.beta();
    l.half_length_nm().map_or(cap, |h| h.min(cap))
}

type State = [f64; 9];

fn rhs(y: &State) -> State {
    let t = Vector3::new(y[3], y[4], y[5]);
    let m = Vector3::new(y[6], y[7], y[8]);
    let dt = m.cross(&t) / KB;
    let dm = Vector3::new(0.0, 0.0, F).cross(&t);
    [t[0], t[1], t[2], dt[0], dt[1], dt[2], dm[0], dm[1], dm[2]]
}

/// Dormand–Prince 5(4) with step-size control, landing exactly on each requested output point.
fn integrate(y0: State, s_out: &[f64], tol: f64) -> Vec<State> {
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    const B5: [f64; 7] =
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
    const B4: [f64; 7] = [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ];
    let mut out = Vec::with_capacity(s_out.len());
    let (mut s, mut y) = (0.0f64, y0);
    let dir = if s_out.last().copied().unwrap_or(0.0) < 0.0 { -1.0 } else { 1.0 };
    let mut h = 1e-3 * dir;
    for &target in s_out {
        let mut guard = 0;
        while (target - s) * dir > 0.0 {
            guard += 1;
            assert!(guard < 10_000_000, "integrator did not reach s = {target}");
            let last = (s + h - target) * dir >= 0.0;
            let hh = if last { target - s } else { h };
            let mut k = [[0.0; 9]; 7];
            k[0] = rhs(&y);
            for i in 1..7 {
                let mut yi = y;
                for (j, kj) in k.iter().enumerate().take(i) {
                    for (n, v) in yi.iter_mut().enumerate() {
                        *v += hh * A[i][j] * kj[n];
                    }
                }
                k[i] = rhs(&yi);
            }
            let mut y5 = y;
            let mut err = 0.0f64;
            for n in 0..9 {
                let (mut d5, mut d4) = (0.0, 0.0);
                for i in 0..7 {
                    d5 += B5[i] * k[i][n];
                    d4 += B4[i] * k[i][n];
                }
                y5[n] += hh * d5;
                let sc = tol * (1.0 + y[n].abs().max(y5[n].abs()));
                err = err.max((hh * (d5 - d4)).abs() / sc);
            }
            if err <= 1.0 {
                s = if last { target } else { s + hh };
                y = y5;
            }
            let fac = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
            if !last || err > 1.0 {
                h = hh * fac;
            }
        }
        out.push(y);
    }
    out
}

fn apex_state(l: &EndLoop<f64>) -> State {
    let p = l.position(0.0).unwrap();
    let t = l.tangent(0.0).unwrap();
    let m = l.moment(0.0).unwrap();
    [p[0], p[1], p[2], t[0], t[1], t[2], m[0], m[1], m[2]]
}

#[test]
fn closed_form_loop_matches_integrated_kirchhoff_rod() {
    for &(b, z3m1) in &CASES {
        let l = make(b, z3m1);
        let smax = s_max(&l);
        let mut worst_p = 0.0f64;
        let mut worst_t = 0.0f64;
        for dir in [1.0, -1.0] {
            let s: Vec<f64> = (1..=100).map(|i| dir * smax * i as f64 / 100.0).collect();
            let sol = integrate(apex_state(&l), &s, 1e-14);
            let size = s.iter().map(|&si| l.position(si).unwrap().norm()).fold(0.0, f64::max);
            for (si, y) in s.iter().zip(&sol) {
                let p = l.position(*si).unwrap();
                let t = l.tangent(*si).unwrap();
                let dp = (Vector3::new(y[0], y[1], y[2]) - p).norm() / size;
                let dt = (Vector3::new(y[3], y[4], y[5]) - t).norm();
                worst_p = worst_p.max(dp);
                worst_t = worst_t.max(dt);
            }
        }
        println!("b = {b}, z3-1 = {z3m1:e}: max |ΔP|/max|P| = {worst_p:.2e}, max |Δt| = {worst_t:.2e}");
        // 1e-9 relative (the bound): the integrator's global error at 1e-14 local tolerance is ~1e-12
        // and amplified at most e^8 ≈ 3e3 by the instability of the tails.
        assert!(worst_p <= 1e-9, "position mismatch {worst_p:e} for b = {b}, z3-1 = {z3m1}");
        assert!(worst_t <= 1e-9, "tangent mismatch {worst_t:e} for b = {b}, z3-1 = {z3m1}");
    }
}

/// Balance residuals of a centreline given as a function of s over third-order duals:
/// returns max over components of |M′ + t × F e_z|/F, ||t| − 1|, |M·e_z − M3|/(Fλ).
fn residuals(pos: impl Fn(Dual3_64) -> Vector3<Dual3_64>, s: f64, m3: f64, lambda: f64) -> (f64, f64, f64) {
    let p = pos(Dual3_64::from_re(s).derivative());
    let t = Vector3::new(p[0].v1, p[1].v1, p[2].v1);
    let dt = Vector3::new(p[0].v2, p[1].v2, p[2].v2);
    let ddt = Vector3::new(p[0].v3, p[1].v3, p[2].v3);
    let m = KB * t.cross(&dt) + m3 * t;
    let dm = KB * t.cross(&ddt) + m3 * dt;
    let bal = dm + t.cross(&Vector3::new(0.0, 0.0, F));
    (bal.amax() / F, (t.norm() - 1.0).abs(), (m[2] - m3).abs() / (F * lambda))
}

#[test]
fn closed_form_satisfies_balance_equations_exactly() {
    for &(b, z3m1) in &CASES {
        let lambda = (KB / F).sqrt();
        let m3 = b * KB / lambda;
        let ld = EndLoop::<Dual3_64>::new(F.into(), KB.into(), m3.into(), z3m1.into()).unwrap();
        let smax = s_max(&make(b, z3m1));
        let mut worst = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..100 {
            let s = -smax + 2.0 * smax * (i as f64 + 0.5) / 100.0;
            let r = residuals(|s| ld.position(s).unwrap(), s, m3, lambda);
            worst = (worst.0.max(r.0), worst.1.max(r.1), worst.2.max(r.2));
        }
        println!(
            "b = {b}, z3-1 = {z3m1:e}: balance {:.1e}, |t|-1 {:.1e}, Mz-M3 {:.1e}",
            worst.0, worst.1, worst.2
        );
        // 1e-10 (the bound); the residuals are combinations of O(1) terms, each exact to ~1e-15.
        assert!(
            worst.0 <= 1e-10 && worst.1 <= 1e-10 && worst.2 <= 1e-10,
            "{worst:?} for b = {b}, z3-1 = {z3m1}"
        );
    }
}

/// The printed eq 7, Z′ = z1 + (1 − z1) sn²(s/λ | k), without the factor β = √((z3 − z1)/2).
fn z_printed<D: DualNum<f64> + Copy>(l: &EndLoop<f64>, s: D) -> D {
    let (_, m1) = l.parameter();
    let j = (s / l.lambda_nm()).jacobi_comp(D::from(m1)).unwrap();
    j.sn * j.sn * (1.0 - l.z1()) + l.z1()
}

#[test]
fn printed_eq7_fails_the_rod_equations() {
    // Erratum check: (dz/du)² = 2(1 − z)(z − z1)(z3 − z) is the first integral of the Kirchhoff equations;
    // the corrected form satisfies it to round-off and the printed form does not. Also compared with the
    // integrated tangent's z-component.
    let (b, z3m1) = (1.2, 0.2);
    let l = make(b, z3m1);
    let z3 = 1.0 + z3m1;
    let smax = s_max(&l);
    let s: Vec<f64> = (1..=50).map(|i| smax * i as f64 / 50.0).collect();
    let sol = integrate(apex_state(&l), &s, 1e-14);
    let (mut dev_printed, mut dev_corrected, mut res_printed, mut res_corrected) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let lambda = (KB / F).sqrt();
    let ld =
        EndLoop::<num_dual::Dual64>::new(F.into(), KB.into(), (b * KB / lambda).into(), z3m1.into()).unwrap();
    let first_integral = |z: num_dual::Dual64| {
        let lhs = (z.eps * l.lambda_nm()).powi(2);
        let z = z.re;
        (lhs - 2.0 * (1.0 - z) * (z - l.z1()) * (z3 - z)).abs()
    };
    for (si, y) in s.iter().zip(&sol) {
        let sd = num_dual::Dual64::from_re(*si).derivative();
        let zp = z_printed(&l, sd);
        let zc = ld.z_prime(sd).unwrap();
        dev_printed = dev_printed.max((zp.re - y[5]).abs());
        dev_corrected = dev_corrected.max((zc.re - y[5]).abs());
        res_printed = res_printed.max(first_integral(zp));
        res_corrected = res_corrected.max(first_integral(zc));
    }
    println!(
        "printed eq 7: max |Δz| = {dev_printed:.3}, first-integral residual {res_printed:.3}; \
         corrected: {dev_corrected:.1e}, {res_corrected:.1e}"
    );
    assert!(dev_corrected < 1e-9 && res_corrected < 1e-10);
    // The printed form is off by O(0.1) (β = 0.84 here): far outside any round-off.
    assert!(
        dev_printed > 0.05 && res_printed > 0.05,
        "printed eq 7 unexpectedly satisfies the rod equations"
    );
}

#[test]
#[ignore]
fn debug_residual_profile() {
    let (b, z3m1) = (1.2, 0.2);
    let lambda = (KB / F).sqrt();
    let m3 = b * KB / lambda;
    let ld = EndLoop::<Dual3_64>::new(F.into(), KB.into(), m3.into(), z3m1.into()).unwrap();
    let smax = s_max(&make(b, z3m1));
    for i in 0..40 {
        let s = -smax + 2.0 * smax * (i as f64 + 0.5) / 40.0;
        let r = residuals(|s| ld.position(s).unwrap(), s, m3, lambda);
        let v = ld.beta().re * s / lambda;
        println!("s={s:8.3} v={v:7.3} {:.2e} {:.2e}", r.0, r.1);
    }
}
