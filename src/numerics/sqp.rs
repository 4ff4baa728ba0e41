//! Equality-constrained minimization: min G(x) subject to c(x) = 0 and lower < x < upper (open box), with the
//! objective and constraints written once, generic over num-dual's `DualNum`.
//!
//! Each iteration (an argmin `Solver::next_iter`):
//! 1. exact g = ∇G, J = ∂c/∂x (forward duals) and H = ∇²(G + λ·c) (second-order duals) — no finite differences;
//! 2. inertia correction: with Z a basis of the null space of J, the reduced Hessian ZᵀHZ must be positive
//!    definite; if its smallest eigenvalue is below `1e-8·max(1, |H|)`, H is shifted by τI until it is;
//! 3. the KKT system [H Jᵀ; J 0]·[p; λ⁺] = −[g; c] gives the step and the new multipliers;
//! 4. backtracking (Armijo) on the ℓ1 merit φ = G + μ‖c‖₁, μ ≥ 1.1‖λ⁺‖∞, cut to stay inside the open box
//!    (fraction to the boundary 0.995).
//!
//! Convergence: ‖∇G + Jᵀλ‖∞ ≤ tol·max(1, ‖g‖∞) and ‖c‖∞ ≤ tol, with a positive-definite reduced Hessian at the
//! final point (a minimum, not a saddle). Reaching the iteration limit is reported as failure, never success.
use crate::error::SolveError;
use argmin::core::{
    CostFunction, Error as ArgminError, Executor, IterState, Problem, Solver, State, TerminationReason, KV,
};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{hessian, jacobian, DualNum};

/// A constrained problem in N variables with M equality constraints, written once over dual numbers.
pub trait ConstrainedProblem<const N: usize, const M: usize> {
    /// The objective G(x) (scaled to O(1) by the caller).
    fn objective<D: DualNum<f64> + Copy>(&self, x: &SVector<D, N>) -> Result<D, SolveError>;
    /// The constraint residuals c(x) (each scaled to O(1)).
    fn constraints<D: DualNum<f64> + Copy>(&self, x: &SVector<D, N>) -> Result<SVector<D, M>, SolveError>;
    /// Both at once, for the Lagrangian's Hessian; override when the two share expensive work (the default
    /// evaluates them separately).
    fn objective_and_constraints<D: DualNum<f64> + Copy>(
        &self,
        x: &SVector<D, N>,
    ) -> Result<(D, SVector<D, M>), SolveError> {
        Ok((self.objective(x)?, self.constraints(x)?))
    }
    /// Open bounds (lower, upper) on the variables; ±∞ where unbounded.
    fn bounds(&self) -> (SVector<f64, N>, SVector<f64, N>) {
        (SVector::repeat(f64::NEG_INFINITY), SVector::repeat(f64::INFINITY))
    }
}

/// Options of the minimizer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SqpOptions {
    /// Tolerance on the scaled KKT residual and on ‖c‖∞.
    pub tolerance: f64,
    /// Iteration limit (reaching it is a failure).
    pub max_iterations: u64,
}

impl Default for SqpOptions {
    fn default() -> Self {
        Self { tolerance: 1e-11, max_iterations: 200 }
    }
}

/// What the minimizer found.
#[derive(Debug, Clone)]
pub struct SqpReport<const N: usize, const M: usize> {
    /// The minimizer.
    pub x: SVector<f64, N>,
    /// Lagrange multipliers of the constraints (∇G + Jᵀλ = 0).
    pub multipliers: SVector<f64, M>,
    /// G at the minimizer.
    pub objective: f64,
    /// ‖∇G + Jᵀλ‖∞ / max(1, ‖∇G‖∞).
    pub kkt_residual: f64,
    /// ‖c‖∞.
    pub constraint_residual: f64,
    /// Smallest eigenvalue of the reduced Hessian ZᵀHZ (> 0 at a strict minimum).
    pub reduced_hessian_min_eigenvalue: f64,
    /// Iterations used.
    pub iterations: u64,
    /// argmin's termination reason, as text.
    pub termination: String,
    /// ∇G at the minimizer (exact, from num-dual).
    pub gradient: SVector<f64, N>,
    /// The constraints' Jacobian ∂c/∂x at the minimizer (exact, from num-dual).
    pub jacobian: SMatrix<f64, M, N>,
    /// The Lagrangian's Hessian and the constraints' Jacobian at (x, multipliers), from the last iteration
    /// (reused by [`sensitivity`]).
    second_order: Option<(SMatrix<f64, N, N>, SMatrix<f64, M, N>)>,
}

/// Derivatives of the problem at x (λ fixed for the Lagrangian Hessian).
struct Local<const N: usize, const M: usize> {
    g0: f64,
    g: SVector<f64, N>,
    c: SVector<f64, M>,
    j: SMatrix<f64, M, N>,
    h: SMatrix<f64, N, N>,
}

/// G, ∇G, c and ∂c/∂x at x from one first-order dual evaluation of `objective_and_constraints` (a problem whose
/// objective and constraints share work, such as one end loop, does that work once).
#[allow(clippy::type_complexity)]
fn first_order<P: ConstrainedProblem<N, M>, const N: usize, const M: usize>(
    p: &P,
    x: &SVector<f64, N>,
) -> Result<(f64, SVector<f64, N>, SVector<f64, M>, SMatrix<f64, M, N>), SolveError> {
    let (v, d) = jacobian(
        |y| {
            let (g, c) = p.objective_and_constraints(&y)?;
            Ok::<_, SolveError>(DVector::from_iterator(M + 1, std::iter::once(g).chain(c.iter().copied())))
        },
        x,
    )?;
    let g = SVector::<f64, N>::from_fn(|k, _| d[(0, k)]);
    let c = SVector::<f64, M>::from_fn(|i, _| v[i + 1]);
    let j = SMatrix::<f64, M, N>::from_fn(|i, k| d[(i + 1, k)]);
    Ok((v[0], g, c, j))
}

fn local<P: ConstrainedProblem<N, M>, const N: usize, const M: usize>(
    p: &P,
    x: &SVector<f64, N>,
    lambda: &SVector<f64, M>,
) -> Result<Local<N, M>, SolveError> {
    let (g0, g, c, j) = first_order(p, x)?;
    let (_, _, h) = hessian(
        |v| {
            let (mut l, cv) = p.objective_and_constraints(&v)?;
            for i in 0..M {
                l += cv[i] * lambda[i];
            }
            Ok::<_, SolveError>(l)
        },
        x,
    )?;
    // a point whose derivatives are not finite (a model evaluated at the edge of its domain) is not a point the
    // solver can work from: a typed error here, which the line search treats as a rejected trial (and never an
    // SVD of NaN, which does not terminate)
    let finite =
        g0.is_finite() && g.iter().chain(c.iter()).chain(j.iter()).chain(h.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(SolveError::Internal(format!(
            "non-finite objective, constraint or derivative at x = {:?}",
            x.as_slice()
        )));
    }
    Ok(Local { g0, g, c, j, h })
}

/// Solve the KKT system [H Jᵀ; J 0]·[p; λ] = [r_x; r_c] by LU; returns (p, λ) stacked.
fn solve_kkt<const N: usize, const M: usize>(
    h: &SMatrix<f64, N, N>,
    j: &SMatrix<f64, M, N>,
    r_x: &SVector<f64, N>,
    r_c: &SVector<f64, M>,
) -> Result<DVector<f64>, SolveError> {
    let n = N + M;
    let mut k = DMatrix::<f64>::zeros(n, n);
    let mut rhs = DVector::<f64>::zeros(n);
    k.view_mut((0, 0), (N, N)).copy_from(h);
    k.view_mut((0, N), (N, M)).copy_from(&j.transpose());
    k.view_mut((N, 0), (M, N)).copy_from(j);
    rhs.rows_mut(0, N).copy_from(r_x);
    rhs.rows_mut(N, M).copy_from(r_c);
    k.lu().solve(&rhs).ok_or_else(|| SolveError::Internal("singular KKT matrix".into()))
}

/// Orthonormal basis of the null space of J (N × (N − M)), from the SVD of Jᵀ padded to N × N.
fn null_space<const N: usize, const M: usize>(j: &SMatrix<f64, M, N>) -> DMatrix<f64> {
    let mut a = DMatrix::<f64>::zeros(N, N);
    a.view_mut((0, 0), (N, M)).copy_from(&j.transpose());
    let svd = a.svd(true, false);
    let u = svd.u.expect("U requested");
    // singular values are not sorted by nalgebra; take the columns of the N − M smallest
    let mut idx: Vec<usize> = (0..N).collect();
    idx.sort_by(|&p, &q| svd.singular_values[q].total_cmp(&svd.singular_values[p]));
    let cols: Vec<DVector<f64>> = idx[M..].iter().map(|&k| u.column(k).into_owned()).collect();
    if cols.is_empty() {
        DMatrix::zeros(N, 0)
    } else {
        DMatrix::from_columns(&cols)
    }
}

/// Smallest eigenvalue of the reduced Hessian ZᵀHZ and its eigenvector mapped back (Z·v).
fn reduced_min_eigen<const N: usize>(h: &SMatrix<f64, N, N>, z: &DMatrix<f64>) -> (f64, SVector<f64, N>) {
    if z.ncols() == 0 {
        return (f64::INFINITY, SVector::zeros());
    }
    let hd = DMatrix::from_iterator(N, N, h.iter().copied());
    let r = z.transpose() * hd * z;
    let r = (&r + r.transpose()) * 0.5;
    let e = r.symmetric_eigen();
    let (k, val) =
        e.eigenvalues
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |a, (i, &v)| if v < a.1 { (i, v) } else { a });
    let v = z * e.eigenvectors.column(k);
    (val, SVector::from_iterator(v.iter().copied()))
}

fn min_reduced_eigenvalue<const N: usize>(h: &SMatrix<f64, N, N>, z: &DMatrix<f64>) -> f64 {
    reduced_min_eigen(h, z).0
}

/// The argmin solver. Holds the multipliers and the merit weight between iterations.
pub struct Sqp<const N: usize, const M: usize> {
    options: SqpOptions,
    lambda: SVector<f64, M>,
    mu: f64,
    last: Option<(f64, f64, f64)>,
    /// Derivatives at the accepted point with the updated multipliers, computed for the convergence test and
    /// reused as the next iteration's start (they are the same evaluation).
    next: Option<(SVector<f64, N>, Local<N, M>)>,
}

/// argmin's state for this solver: parameter and gradient are SVectors, Hessian an SMatrix, cost f64.
pub type SqpState<const N: usize> =
    IterState<SVector<f64, N>, SVector<f64, N>, (), SMatrix<f64, N, N>, (), f64>;

/// The problem with its dimensions, as argmin's operator (the cost is G; the solver reaches the constraints
/// through the wrapped problem).
pub struct WrappedNM<'a, P, const N: usize, const M: usize>(pub &'a P);

impl<P: ConstrainedProblem<N, M>, const N: usize, const M: usize> CostFunction for WrappedNM<'_, P, N, M> {
    type Param = SVector<f64, N>;
    type Output = f64;
    fn cost(&self, x: &Self::Param) -> Result<f64, ArgminError> {
        Ok(self.0.objective(x)?)
    }
}

fn merit<P: ConstrainedProblem<N, M>, const N: usize, const M: usize>(
    p: &P,
    x: &SVector<f64, N>,
    mu: f64,
) -> Option<f64> {
    let (g, c) = p.objective_and_constraints(x).ok()?;
    let v = g + mu * c.abs().sum();
    v.is_finite().then_some(v)
}

impl<'a, P: ConstrainedProblem<N, M>, const N: usize, const M: usize>
    Solver<WrappedNM<'a, P, N, M>, SqpState<N>> for Sqp<N, M>
{
    fn name(&self) -> &str {
        "SQP (exact Hessian, inertia-corrected, l1 merit)"
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<WrappedNM<'a, P, N, M>>,
        mut state: SqpState<N>,
    ) -> Result<(SqpState<N>, Option<KV>), ArgminError> {
        let p: &P = problem.problem("sqp", |w| Ok(w.0))?;
        let x = state.take_param().ok_or_else(|| SolveError::Internal("no parameter".into()))?;
        let loc = match self.next.take() {
            Some((xc, l)) if xc == x => l,
            _ => local(p, &x, &self.lambda)?,
        };
        let z = null_space(&loc.j);
        let scale = loc.h.amax().max(1.0);
        let mut hm = loc.h;
        let mut eig = min_reduced_eigenvalue(&hm, &z);
        // A start that already satisfies the convergence test (a warm or exact start) is accepted as it is:
        // no step, no second evaluation.
        let lag0 = loc.g + loc.j.transpose() * self.lambda;
        let kkt0 = lag0.amax() / loc.g.amax().max(1.0);
        let cres0 = loc.c.amax();
        if kkt0 <= self.options.tolerance && cres0 <= self.options.tolerance && eig > 0.0 {
            self.last = Some((kkt0, cres0, eig));
            let state = state.param(x).cost(loc.g0).gradient(loc.g).hessian(loc.h);
            self.next = Some((x, loc));
            return Ok((state.terminate_with(TerminationReason::SolverConverged), None));
        }
        let mut tau = 0.0;
        while eig < 1e-8 * scale {
            tau = if tau == 0.0 { (1e-8 * scale - eig).max(1e-10 * scale) } else { tau * 4.0 };
            hm = loc.h + SMatrix::<f64, N, N>::identity() * tau;
            eig = min_reduced_eigenvalue(&hm, &z);
            if tau > 1e12 * scale {
                return Err(SolveError::Internal("inertia correction failed".into()).into());
            }
        }
        // KKT system
        let sol = solve_kkt(&hm, &loc.j, &(-loc.g), &(-loc.c))?;
        let mut step = SVector::<f64, N>::from_iterator(sol.iter().take(N).copied());
        let lambda_new = SVector::<f64, M>::from_iterator(sol.iter().skip(N).copied());
        // At a stationary point with negative curvature (a saddle or maximum on the constraint surface) the
        // corrected Newton step vanishes: move along the direction of most negative curvature instead.
        let (eig0, dir) = reduced_min_eigen(&loc.h, &z);
        if eig0 < -1e-8 * scale && step.norm() < 1e-6 * (1.0 + x.norm()) {
            let sgn = if loc.g.dot(&dir) > 0.0 { -1.0 } else { 1.0 };
            step = dir * (sgn * 0.1 * (1.0 + x.norm()));
        }
        // ℓ1 merit line search, inside the open box
        self.mu = self.mu.max(1.1 * lambda_new.amax());
        let (lo, hi) = p.bounds();
        let mut alpha: f64 = 1.0;
        for a in 0..N {
            if step[a] < 0.0 && lo[a].is_finite() {
                alpha = alpha.min(0.995 * (lo[a] - x[a]) / step[a]);
            }
            if step[a] > 0.0 && hi[a].is_finite() {
                alpha = alpha.min(0.995 * (hi[a] - x[a]) / step[a]);
            }
        }
        let phi0 = loc.g0 + self.mu * loc.c.abs().sum();
        let dphi = loc.g.dot(&step) - self.mu * loc.c.abs().sum();
        let mut accepted = None;
        for _ in 0..60 {
            let xt = x + step * alpha;
            if let Some(phi) = merit(p, &xt, self.mu) {
                if phi <= phi0 + 1e-4 * alpha * dphi.min(0.0) + 1e-14 * phi0.abs().max(1.0) {
                    // multipliers: full step on λ, scaled by α; the trial needs finite derivatives too
                    let lambda_t = self.lambda + (lambda_new - self.lambda) * alpha;
                    if let Ok(l) = local(p, &xt, &lambda_t) {
                        accepted = Some((xt, lambda_t, l));
                        break;
                    }
                }
            }
            alpha *= 0.5;
        }
        let (xn, lambda_n, locn) =
            accepted.ok_or_else(|| SolveError::Internal("line search failed".into()))?;
        self.lambda = lambda_n;
        let lag = locn.g + locn.j.transpose() * self.lambda;
        let kkt = lag.amax() / locn.g.amax().max(1.0);
        let cres = locn.c.amax();
        let eig_n = min_reduced_eigenvalue(&locn.h, &null_space(&locn.j));
        self.last = Some((kkt, cres, eig_n));
        let converged = kkt <= self.options.tolerance && cres <= self.options.tolerance && eig_n > 0.0;
        let mut state = state.param(xn).cost(locn.g0).gradient(locn.g).hessian(locn.h);
        self.next = Some((xn, locn));
        if converged {
            state = state.terminate_with(TerminationReason::SolverConverged);
        }
        Ok((state, None))
    }
}

/// Minimize `problem` from `x0`. Returns the report, or a typed error with the last residuals when it does not
/// converge (iteration limit, line-search failure, non-finite values).
pub fn minimize<P: ConstrainedProblem<N, M>, const N: usize, const M: usize>(
    problem: &P,
    x0: SVector<f64, N>,
    options: SqpOptions,
) -> Result<SqpReport<N, M>, SolveError> {
    let (lo, hi) = problem.bounds();
    for a in 0..N {
        if !(x0[a] > lo[a] && x0[a] < hi[a]) {
            return Err(SolveError::Internal(format!(
                "start point component {a} = {} outside its bounds",
                x0[a]
            )));
        }
    }
    // Least-squares multipliers at the start: min ‖g + Jᵀλ‖.
    // (first derivatives only: the solver's first iteration forms the Hessian with these multipliers)
    let (_, g0, _, j0) = first_order(problem, &x0)?;
    let lambda0 =
        (j0 * j0.transpose()).try_inverse().map(|inv| -(inv * j0 * g0)).unwrap_or_else(SVector::zeros);
    let solver = Sqp { options, lambda: lambda0, mu: 1.0, last: None, next: None };
    let res = Executor::new(WrappedNM::<P, N, M>(problem), solver)
        .configure(|s| s.param(x0).max_iters(options.max_iterations))
        .run();
    let res = match res {
        Ok(r) => r,
        Err(e) => {
            return Err(match e.downcast::<SolveError>() {
                Ok(se) => se,
                Err(other) => SolveError::Internal(other.to_string()),
            })
        }
    };
    let state = res.state();
    let reason = state.get_termination_reason().cloned();
    let (kkt, cres, eig) = res.solver.last.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    let x = *state.get_param().ok_or_else(|| SolveError::Internal("no final parameter".into()))?;
    let iterations = state.get_iter();
    if !matches!(reason, Some(TerminationReason::SolverConverged)) {
        return Err(SolveError::NotConverged {
            iterations,
            kkt_residual: kkt,
            constraint_residual: cres,
            reason: reason.map(|r| r.text().to_string()).unwrap_or_else(|| "unknown".into()),
        });
    }
    let (second_order, gradient, jacobian) = match &res.solver.next {
        Some((xn, l)) if *xn == x => (Some((l.h, l.j)), l.g, l.j),
        _ => {
            let (_, g, _, j) = first_order(problem, &x)?;
            (None, g, j)
        }
    };
    Ok(SqpReport {
        second_order,
        gradient,
        jacobian,
        x,
        multipliers: res.solver.lambda,
        objective: state.get_cost(),
        kkt_residual: kkt,
        constraint_residual: cres,
        reduced_hessian_min_eigenvalue: eig,
        iterations,
        termination: reason.map(|r| r.text().to_string()).unwrap_or_default(),
    })
}

/// Sensitivity of a minimizer to a parameter p that enters only the constraints, c(x; p), with ∂c/∂p =
/// `dc_dp` at the solution: the derivative of the KKT conditions (∇G + Jᵀλ = 0, c = 0) in p gives
/// [H Jᵀ; J 0]·[dx/dp; dλ/dp] = [0; −∂c/∂p], with H the Hessian of the Lagrangian (exact, from num-dual).
/// Returns dx/dp (implicit differentiation through the equilibrium: no finite differences).
pub fn sensitivity<P: ConstrainedProblem<N, M>, const N: usize, const M: usize>(
    problem: &P,
    report: &SqpReport<N, M>,
    dc_dp: SVector<f64, M>,
) -> Result<SVector<f64, N>, SolveError> {
    let (h, j) = match report.second_order {
        Some(hj) => hj,
        None => {
            let l = local(problem, &report.x, &report.multipliers)?;
            (l.h, l.j)
        }
    };
    let sol = solve_kkt(&h, &j, &SVector::zeros(), &(-dc_dp))?;
    Ok(SVector::<f64, N>::from_iterator(sol.iter().take(N).copied()))
}
