//! Damped Newton on a square system F(x) = 0 with an exact Jacobian from forward dual numbers
//! (num-dual's `jacobian`; no finite differences). Used by the balance and variational methods.
use crate::error::SolveError;
use nalgebra::{DMatrix, DVector, SVector};
use num_dual::{jacobian, DualSVec64};

/// Result of a Newton solve.
#[derive(Debug, Clone)]
pub struct NewtonReport<const N: usize> {
    /// The root.
    pub x: SVector<f64, N>,
    /// ‖F(x)‖∞ at the root.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// Solve F(x) = 0 from x0: Newton steps with backtracking on ‖F‖₂ (halving, at most 40 times), at most
/// `max_iterations` steps; converged when ‖F‖∞ ≤ tol. Failure (iteration limit, singular Jacobian, no
/// decrease) is a `SolveError::NotConverged` carrying the last residual.
pub fn newton<const N: usize>(
    f: impl Fn(SVector<DualSVec64<N>, N>) -> Result<SVector<DualSVec64<N>, N>, SolveError>,
    x0: SVector<f64, N>,
    tol: f64,
    max_iterations: usize,
) -> Result<NewtonReport<N>, SolveError> {
    let eval = |x: &SVector<f64, N>| -> Result<SVector<f64, N>, SolveError> {
        let (fx, _) = jacobian(&f, x)?;
        Ok(fx)
    };
    let mut x = x0;
    let (mut fx, mut jx) = jacobian(&f, &x)?;
    if fx.iter().any(|v| !v.is_finite()) {
        return Err(SolveError::Internal("Newton: the residual is not finite at the start point".into()));
    }
    for it in 0..max_iterations {
        let res = fx.amax();
        if res <= tol {
            return Ok(NewtonReport { x, residual: res, iterations: it });
        }
        let jd = DMatrix::from_iterator(N, N, jx.iter().copied());
        let fd = DVector::from_iterator(N, fx.iter().map(|v| -v));
        let step = jd.lu().solve(&fd).map(|s| SVector::<f64, N>::from_iterator(s.iter().copied()));
        let step = step.ok_or_else(|| SolveError::NotConverged {
            iterations: it as u64,
            kkt_residual: res,
            constraint_residual: res,
            reason: "singular Jacobian".into(),
        })?;
        let norm0 = fx.norm();
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..40 {
            let xt = x + step * alpha;
            if let Ok(ft) = eval(&xt) {
                if ft.iter().all(|v| v.is_finite()) && ft.norm() < (1.0 - 1e-4 * alpha) * norm0 {
                    accepted = Some(xt);
                    break;
                }
            }
            alpha *= 0.5;
        }
        let Some(xn) = accepted else {
            return Err(SolveError::NotConverged {
                iterations: it as u64,
                kkt_residual: res,
                constraint_residual: res,
                reason: "Newton step gave no decrease of the residual".into(),
            });
        };
        x = xn;
        (fx, jx) = jacobian(&f, &x)?;
    }
    let res = fx.amax();
    if res <= tol {
        return Ok(NewtonReport { x, residual: res, iterations: max_iterations });
    }
    Err(SolveError::NotConverged {
        iterations: max_iterations as u64,
        kkt_residual: res,
        constraint_residual: res,
        reason: "iteration limit".into(),
    })
}

/// A root of a scalar function f on a bracket (lo, hi) across which f changes sign, by Newton steps with the
/// exact derivative that fall back to bisection when they leave the bracket. `f(x)` returns (f, f′, payload);
/// `increasing` says whether f rises from lo to hi. Converged when |f| ≤ `f_tol` or the bracket is below
/// `x_tol`; returns (x, payload, iterations). The iteration limit (200) is a `NotConverged` error with the
/// last |f| and bracket width, labelled `what`.
#[allow(clippy::too_many_arguments)]
pub fn bracketed_root<T>(
    mut f: impl FnMut(f64) -> Result<(f64, f64, T), SolveError>,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    increasing: bool,
    f_tol: f64,
    x_tol: f64,
    what: &str,
) -> Result<(f64, T, usize), SolveError> {
    let mut x = x0;
    let mut last = f64::NAN;
    for it in 0..200 {
        let (v, dv, payload) = f(x)?;
        last = v;
        if (v > 0.0) == increasing {
            hi = x;
        } else {
            lo = x;
        }
        if v.abs() <= f_tol || hi - lo <= x_tol {
            return Ok((x, payload, it));
        }
        let step = x - v / dv;
        x = if step > lo && step < hi { step } else { 0.5 * (lo + hi) };
    }
    Err(SolveError::NotConverged {
        iterations: 200,
        kkt_residual: last.abs(),
        constraint_residual: hi - lo,
        reason: what.to_string(),
    })
}
