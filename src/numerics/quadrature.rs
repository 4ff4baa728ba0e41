//! Gauss–Legendre quadrature: the nodes and weights of the n-point rule on [−1, 1], by Newton on the Legendre
//! polynomial P_n from Chebyshev-like starts (to rounding), computed once per n and kept.
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The points of the rule the ensemble uses ([`gauss_legendre_32`]): it integrates polynomials of degree 63 exactly,
/// and a Gaussian over ±7.75 standard deviations to 3e-12 relative.
pub const POINTS: usize = 32;

/// The n-point Gauss–Legendre rule on [−1, 1]: (nodes ascending, weights).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Newton on P_n from the asymptotic start cos(π(i + 3/4)/(n + 1/2))
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n == 0 { 0.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() <= 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// The 32-point rule, computed once.
pub fn gauss_legendre_32() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: OnceLock<(Vec<f64>, Vec<f64>)> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(POINTS))
}

/// The rule for a Gaussian over a window `widths` standard deviations wide (whole or cut anywhere, times a low
/// power): the n = 2·widths + 8 point rule, rounded up to a multiple of 4 between 12 and 64, which takes such
/// integrands to 3e-14 relative up to 20 widths (against mpmath, `scripts/check_gauss_legendre_widths.py`, whose
/// exact values the test below checks); past ~28 widths the rule stays at 64 points and that bound does not hold. Each rule is
/// computed once.
pub fn gauss_legendre_for_widths(widths: f64) -> &'static (Vec<f64>, Vec<f64>) {
    const RULES: usize = 14;
    static TABLE: [OnceLock<(Vec<f64>, Vec<f64>)>; RULES] = [const { OnceLock::new() }; RULES];
    let n = if widths.is_finite() { (2.0 * widths.max(0.0) + 8.0).ceil() as usize } else { 64 };
    let i = (n.clamp(12, 64).div_ceil(4) - 3).min(RULES - 1);
    TABLE[i].get_or_init(|| gauss_legendre(4 * (i + 3)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_integrates_polynomials_to_degree_2n_minus_1_and_not_2n() {
        let (x, w) = gauss_legendre(8);
        let q = |p: i32| x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum::<f64>();
        for p in 0..16 {
            let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
            assert!((q(p) - exact).abs() < 1e-14, "x^{p}: {} vs {exact}", q(p));
        }
        // degree 2n = 16 is not integrated exactly: the rule is the 8-point one
        assert!((q(16) - 2.0 / 17.0).abs() > 1e-6);
    }

    #[test]
    fn a_gaussian_over_7_75_sigma_to_its_stated_accuracy() {
        // ∫_{−h}^{h} e^{−t²/2} dt = √(2π)·erf(h/√2); erf(h/√2) = 1 − 9.2e-15 at h = 7.75, below the rule's error
        let (x, w) = gauss_legendre_32();
        let h = 7.75;
        let q: f64 = x.iter().zip(w).map(|(x, w)| h * w * (-(h * x).powi(2) / 2.0).exp()).sum();
        let exact = (2.0 * PI).sqrt();
        assert!((q / exact - 1.0).abs() < 3e-12, "{}", q / exact - 1.0);
    }

    #[test]
    fn the_rule_for_widths_takes_a_cut_gaussian_to_its_stated_accuracy() {
        // ∫_0^W e^{−(t − c)²/2} dt = √(π/2)·(erf((W − c)/√2) + erf(c/√2)) by mpmath at 30 digits
        // (`scripts/check_gauss_legendre_widths.py --reference`): the peak at the cut, inside it, and at the window's
        // middle; the script finds the rules' error at most 3e-14 up to 20 widths
        const EXACT: [(f64, f64, f64); 15] = [
            (4.0, 0.0, 1.2532347492852287),
            (4.0, 1.0, 2.1055548366336962),
            (4.0, 2.0, 2.3925760266452163),
            (8.0, 0.0, 1.2533141373154988),
            (8.0, 1.0, 2.108938529204441),
            (8.0, 4.0, 2.5064694985704574),
            (12.0, 0.0, 1.2533141373155003),
            (12.0, 1.0, 2.108938529207649),
            (12.0, 6.0, 2.5066282696849833),
            (16.0, 0.0, 1.2533141373155003),
            (16.0, 1.0, 2.108938529207649),
            (16.0, 8.0, 2.5066282746309976),
            (20.0, 0.0, 1.2533141373155003),
            (20.0, 1.0, 2.108938529207649),
            (20.0, 10.0, 2.5066282746310007),
        ];
        for (w, c, exact) in EXACT {
            let (x, wq) = gauss_legendre_for_widths(w);
            assert!(x.len() >= (2.0 * w + 8.0) as usize && x.len() % 4 == 0);
            let q: f64 = x
                .iter()
                .zip(wq)
                .map(|(x, q)| 0.5 * w * q * (-(0.5 * w * (x + 1.0) - c).powi(2) / 2.0).exp())
                .sum();
            let rel = q / exact - 1.0;
            assert!(rel.abs() < 3e-14, "{w} widths, peak at {c}: {rel:e}");
        }
    }
}
