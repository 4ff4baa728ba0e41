//! The plectoneme's helix as a function of its torque, for the ensemble's integrals: g_h(τ), the helix's Gibbs
//! energy per length minimized over (r, α) at torque τ, and ω_h(τ) = τ/Kt + sin 2α/(2r), its link density there
//! (ω_h = −dg_h/dτ by the envelope theorem). The helix does not depend on the force, so one table serves every
//! ΔLk and every force derivative of a curve. Each is a Chebyshev interpolant through exact minima
//! (`coexistence::helix_minimum`, Newton with the exact Hessian, each started from the extrapolation of the last
//! two) at Chebyshev nodes, in τ or, above a fold of the minimum, in u = √(τ − τ_fold) (`docs/model.md` §7),
//! evaluated by Clenshaw's recurrence on any dual type; [`HelixTable::sampled_error`] measures it against exact
//! minima between the nodes.
use crate::constructions::coexistence::{self, helix_state, CoexistencePhase};
use crate::error::SolveError;
use crate::model::Model;
use num_dual::DualNum;
use std::f64::consts::PI;

/// Chebyshev nodes of a table in the torque: the interpolants are of degree `NODES − 1`.
pub const NODES: usize = 64;

/// Chebyshev nodes of a table in u = √(τ − τ_fold) ([`HelixTable::with_fold`]).
pub const FOLD_NODES: usize = 32;

/// g_h(τ) and ω_h(τ) on [lo, hi] as Chebyshev series in τ, or in u = √(τ − τ_fold) above a fold.
#[derive(Debug, Clone, PartialEq)]
pub struct HelixTable {
    /// The lowest torque of the table in pN·nm.
    pub lo_pn_nm: f64,
    /// The highest torque of the table in pN·nm.
    pub hi_pn_nm: f64,
    /// The torque of the fold below the table (pN·nm) whose square-root singularity u = √(τ − τ_fold) removes,
    /// if the table is in u.
    pub fold_pn_nm: Option<f64>,
    gibbs: Vec<f64>,
    link: Vec<f64>,
}

impl HelixTable {
    /// The table on [lo, hi] (pN·nm), from exact minima at the Chebyshev nodes, in two chains outwards from the node
    /// nearest the phase's torque, each minimum started from the extrapolation of the last two (`HelixPath`;
    /// the phase's helix for the first), or from the last one where that fails. A torque at which the helix has no
    /// minimum is the minimizer's error.
    pub fn new(m: &Model, phase: &CoexistencePhase, lo: f64, hi: f64) -> Result<Self, SolveError> {
        Self::build(m, phase, lo, hi, None)
    }

    /// The table on [lo, hi] above a fold of the helix's minimum at τ_fold < lo (pN·nm): below the fold the helix
    /// has no minimum, and at it (r, α) go as √(τ − τ_fold) (a saddle-node), so that g_h and ω_h are analytic in
    /// u = √(τ − τ_fold) and not in τ. The series are in u, on FOLD_NODES nodes. A τ_fold above the true fold by
    /// δ leaves a singularity at u = ±i√δ, which for δ ≪ lo − τ_fold slows the convergence little. A fold not
    /// below lo is a typed error.
    pub fn with_fold(
        m: &Model,
        phase: &CoexistencePhase,
        lo: f64,
        hi: f64,
        fold: f64,
    ) -> Result<Self, SolveError> {
        if fold.is_nan() || fold >= lo {
            return Err(SolveError::Domain(crate::error::DomainError::new(
                "HelixTable::with_fold",
                "fold_pn_nm",
                fold,
                format!("τ_fold < lo = {} pN·nm", crate::error::show(lo)),
            )));
        }
        Self::build(m, phase, lo, hi, Some(fold))
    }

    fn build(
        m: &Model,
        phase: &CoexistencePhase,
        lo: f64,
        hi: f64,
        fold: Option<f64>,
    ) -> Result<Self, SolveError> {
        let nodes = if fold.is_some() { FOLD_NODES } else { NODES };
        let var = |t: f64| fold.map_or(t, |f| (t - f).sqrt());
        let (ulo, uhi) = (var(lo), var(hi));
        let (mid, half) = (0.5 * (uhi + ulo), 0.5 * (uhi - ulo));
        // the torque at the variable's value v
        let torque = |v: f64| fold.map_or(v, |f| f + v * v);
        let x: Vec<f64> = (0..nodes).map(|j| (PI * (j as f64 + 0.5) / nodes as f64).cos()).collect();
        // from the node nearest the phase's torque outwards, each minimum started from the last
        let nearest = (0..nodes)
            .min_by(|&a, &b| {
                let d = |j: usize| (torque(mid + half * x[j]) - phase.torque_pn_nm).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0);
        // the two chains (down from the nearest node, and up from the one above it) on two threads
        let chain = |nodes: Vec<usize>| -> Result<Vec<(usize, f64, f64)>, SolveError> {
            let mut out = Vec::with_capacity(nodes.len());
            let mut path = HelixPath::new(phase);
            for j in nodes {
                let tau = torque(mid + half * x[j]);
                let (gh, r, a) = coexistence::helix_minimum(m, tau, Some(path.start(tau)))
                    .or_else(|_| coexistence::helix_minimum(m, tau, Some(path.last())))?;
                out.push((j, gh, m.helix_link_density(&helix_state(tau, r, a))));
                path.push(tau, r, a);
            }
            Ok(out)
        };
        let (down, up) =
            rayon::join(|| chain((nearest..nodes).collect()), || chain((0..nearest).rev().collect()));
        let mut g = vec![0.0; nodes];
        let mut w = vec![0.0; nodes];
        for (j, gh, wh) in down?.into_iter().chain(up?) {
            g[j] = gh;
            w[j] = wh;
        }
        Ok(Self {
            lo_pn_nm: lo,
            hi_pn_nm: hi,
            fold_pn_nm: fold,
            gibbs: coefficients(&g),
            link: coefficients(&w),
        })
    }

    /// The series' variable in [−1, 1] at torque τ, on any dual type.
    fn scaled<D: DualNum<f64> + Copy>(&self, tau: D) -> D {
        match self.fold_pn_nm {
            None => (tau - 0.5 * (self.hi_pn_nm + self.lo_pn_nm)) / (0.5 * (self.hi_pn_nm - self.lo_pn_nm)),
            Some(f) => {
                let (ulo, uhi) = ((self.lo_pn_nm - f).sqrt(), (self.hi_pn_nm - f).sqrt());
                ((tau - f).sqrt() - 0.5 * (uhi + ulo)) / (0.5 * (uhi - ulo))
            }
        }
    }

    /// (g_h(τ) in pN, ω_h(τ) in rad/nm) on any dual type; τ must lie in the table (callers keep it there).
    pub fn at<D: DualNum<f64> + Copy>(&self, tau: D) -> (D, D) {
        let u = self.scaled(tau);
        (clenshaw(&self.gibbs, u), clenshaw(&self.link, u))
    }

    /// The largest difference between the table and exact minima at `samples` torques spread over it, midway
    /// between Chebyshev nodes: (|Δg_h| relative to F, |Δω_h| relative to ω_h).
    pub fn sampled_error(
        &self,
        m: &Model,
        phase: &CoexistencePhase,
        samples: usize,
    ) -> Result<(f64, f64), SolveError> {
        let nodes = self.gibbs.len();
        let mut worst = (0.0f64, 0.0f64);
        let mut start = (phase.radius_nm, phase.pitch_angle_rad);
        for s in 0..samples {
            // midway (in angle) between nodes j and j+1, spread over the table from its top (j = 0) to its bottom
            // (j = N − 2): the torque where the series' variable is cos(π(j + 1)/N)
            let j = (s * (nodes - 2)) / samples.saturating_sub(1).max(1);
            let v = (PI * (j as f64 + 1.0) / nodes as f64).cos();
            let tau = bisect_variable(|t| self.scaled(t), v, self.lo_pn_nm, self.hi_pn_nm);
            // from the last sample's helix, else from a scan (the samples are far apart)
            let (gh, r, a) = coexistence::helix_minimum(m, tau, Some(start))
                .or_else(|_| coexistence::helix_minimum(m, tau, None))?;
            start = (r, a);
            let wh = m.helix_link_density(&helix_state(tau, r, a));
            let (tg, tw) = self.at(tau);
            worst.0 = worst.0.max((tg - gh).abs() / m.conditions.force_pn);
            worst.1 = worst.1.max((tw - wh).abs() / wh.abs());
        }
        Ok(worst)
    }
}

/// The torque in [lo, hi] at which the increasing map `scaled` takes the value v ∈ [−1, 1] (by bisection, to
/// rounding).
fn bisect_variable(scaled: impl Fn(f64) -> f64, v: f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if scaled(mid) < v {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A path of helix minima in the torque, for warm starts: the next start is the linear extrapolation of the last
/// two minima in (ln r, α) (the last one alone, or the phase's helix, before there are two).
#[derive(Debug, Clone, Copy)]
pub(crate) struct HelixPath {
    last: [(f64, f64, f64); 2],
    count: usize,
}

impl HelixPath {
    /// A path from the phase's helix at its torque.
    pub(crate) fn new(phase: &CoexistencePhase) -> Self {
        let at = (phase.torque_pn_nm, phase.radius_nm.ln(), phase.pitch_angle_rad);
        Self { last: [at, at], count: 1 }
    }

    /// The start (r in nm, α) for the minimum at torque τ.
    pub(crate) fn start(&self, tau: f64) -> (f64, f64) {
        let [(t0, r0, a0), (t1, r1, a1)] = self.last;
        if self.count < 2 || t1 == t0 {
            return (r1.exp(), a1);
        }
        let s = (tau - t1) / (t1 - t0);
        ((r1 + (r1 - r0) * s).exp(), a1 + (a1 - a0) * s)
    }

    /// The last minimum's (r in nm, α).
    pub(crate) fn last(&self) -> (f64, f64) {
        (self.last[1].1.exp(), self.last[1].2)
    }

    /// A minimum (r in nm, α) found at torque τ.
    pub(crate) fn push(&mut self, tau: f64, r: f64, a: f64) {
        self.last = [self.last[1], (tau, r.ln(), a)];
        self.count += 1;
    }
}

/// Chebyshev coefficients c_k = (2/N)·Σ_j f_j·cos(πk(j + ½)/N) of the interpolant through the values at the
/// nodes cos(π(j + ½)/N), with c_0 halved.
fn coefficients(f: &[f64]) -> Vec<f64> {
    let n = f.len();
    (0..n)
        .map(|k| {
            let s: f64 = f
                .iter()
                .enumerate()
                .map(|(j, v)| v * (PI * k as f64 * (j as f64 + 0.5) / n as f64).cos())
                .sum();
            s * 2.0 / n as f64 * if k == 0 { 0.5 } else { 1.0 }
        })
        .collect()
}

/// Σ c_k T_k(u) by Clenshaw's recurrence, on any dual type.
fn clenshaw<D: DualNum<f64> + Copy>(c: &[f64], u: D) -> D {
    let (mut b1, mut b2) = (D::zero(), D::zero());
    for &ck in c.iter().skip(1).rev() {
        let b0 = u * b1 * 2.0 - b2 + ck;
        b2 = b1;
        b1 = b0;
    }
    u * b1 - b2 + c[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clenshaw_sums_the_chebyshev_series() {
        // T0 = 1, T1 = u, T2 = 2u² − 1, T3 = 4u³ − 3u at u = 0.3
        let u: f64 = 0.3;
        let v = clenshaw(&[1.0, 2.0, 3.0, 4.0], u);
        let want = 1.0 + 2.0 * u + 3.0 * (2.0 * u * u - 1.0) + 4.0 * (4.0 * u.powi(3) - 3.0 * u);
        assert!((v - want).abs() < 1e-15, "{v} {want}");
    }

    #[test]
    fn the_interpolant_is_exact_on_a_polynomial_of_lower_degree() {
        // the interpolant through N nodes reproduces a polynomial of degree < N to rounding
        let f = |u: f64| 0.5 - u + 3.0 * u.powi(5) - 0.25 * u.powi(9);
        let x: Vec<f64> = (0..NODES).map(|j| (PI * (j as f64 + 0.5) / NODES as f64).cos()).collect();
        let c = coefficients(&x.iter().map(|&u| f(u)).collect::<Vec<_>>());
        for u in [-0.97, -0.3, 0.0, 0.41, 0.999] {
            assert!((clenshaw(&c, u) - f(u)).abs() < 1e-14, "{u}");
        }
    }

    #[test]
    fn the_table_in_u_above_the_fold_matches_exact_minima_at_201_torques() {
        // the ensemble's table (in u = √(τ − τ_fold), 32 nodes) against exact minima at 201 torques over it, at 1, 3
        // and 10 pN, beside the 64-node table in τ on the same range: both to the minima's own convergence (a Newton
        // step of 1e-13 in ln r and α moves ω_h by ~1e-13 relative). Measured: g_h 5e-15, 3e-15, 3e-15 of F and ω_h
        // 6e-14, 9e-14, 7e-14 relative in u; 7e-15, 4e-15, 4e-15 and 7e-14, 6e-14, 8e-14 in τ
        for f in [1.0, 3.0, 10.0] {
            let m = crate::scene::Scene::default().build().unwrap().0.with_force(f).unwrap().model;
            let ens =
                crate::ensemble::Ensemble::new(&m, crate::ensemble::EnsembleOptions::default()).unwrap();
            let ph = *ens.phase().unwrap();
            let (lo, hi) = ens.table_range_pn_nm().unwrap();
            let fold = ens.table_fold_pn_nm().expect("the default helix has a fold below its table");
            let in_u = HelixTable::with_fold(&m, &ph, lo, hi, fold).unwrap();
            let in_tau = HelixTable::new(&m, &ph, lo, hi).unwrap();
            let mut start = (ph.radius_nm, ph.pitch_angle_rad);
            let mut worst = [0.0f64; 4];
            for i in (0..=200).rev() {
                let tau = lo + (hi - lo) * i as f64 / 200.0;
                let (gh, r, a) = coexistence::helix_minimum(&m, tau, Some(start)).unwrap();
                start = (r, a);
                let wh = m.helix_link_density(&helix_state(tau, r, a));
                for (j, t) in [&in_u, &in_tau].iter().enumerate() {
                    let (g, w) = t.at(tau);
                    worst[2 * j] = worst[2 * j].max((g - gh).abs() / f);
                    worst[2 * j + 1] = worst[2 * j + 1].max((w - wh).abs() / wh.abs());
                }
            }
            assert!(worst[0] < 2e-14 && worst[1] < 2e-13, "{f} pN, in u: {worst:?}");
            assert!(worst[2] < 2e-14 && worst[3] < 2e-13, "{f} pN, in τ: {worst:?}");
        }
    }

    #[test]
    fn a_fold_not_below_the_table_is_a_typed_error() {
        let m = crate::scene::Scene::default().build().unwrap().0.model;
        let ph = coexistence::coexistence_phase(&m).unwrap();
        let t = ph.torque_pn_nm;
        for fold in [0.9 * t, t, f64::NAN] {
            match HelixTable::with_fold(&m, &ph, 0.9 * t, 1.1 * t, fold) {
                Err(SolveError::Domain(e)) => assert!(format!("{e}").contains("fold_pn_nm"), "{e}"),
                other => panic!("fold {fold}: {other:?}"),
            }
        }
    }
}
