//! The constrained minimizer on problems with known solutions, and its failure modes.
use nalgebra::SVector;
use num_dual::DualNum;
use plectoneme::numerics::{minimize, ConstrainedProblem, SqpOptions};
use plectoneme::SolveError;

/// min x + y on the circle x² + y² = 2: minimum (−1, −1) with λ = 1/2 (1 + 2xλ = 0); the point (1, 1) is the
/// constrained maximum.
struct Circle;
impl ConstrainedProblem<2, 1> for Circle {
    fn objective<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 2>) -> Result<D, SolveError> {
        Ok(x[0] + x[1])
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 2>) -> Result<SVector<D, 1>, SolveError> {
        Ok(SVector::from([x[0] * x[0] + x[1] * x[1] - 2.0]))
    }
}

#[test]
fn circle_minimum_and_multiplier() {
    // Tolerance 1e-10: the solver stops at a scaled KKT residual of 1e-11; the solution is well conditioned.
    for x0 in [[0.5, -1.5], [1.2, 0.9], [-3.0, 0.2]] {
        let r = minimize(&Circle, SVector::from(x0), SqpOptions::default()).unwrap();
        assert!((r.x[0] + 1.0).abs() < 1e-10 && (r.x[1] + 1.0).abs() < 1e-10, "{:?} from {x0:?}", r.x);
        assert!((r.multipliers[0] - 0.5).abs() < 1e-10);
        assert!(r.reduced_hessian_min_eigenvalue > 0.0);
        assert!(r.kkt_residual <= 1e-11 && r.constraint_residual <= 1e-11);
    }
}

#[test]
fn starting_at_the_constrained_maximum_still_finds_the_minimum() {
    // (1, 1) is a KKT point (λ = −1/2) with negative reduced curvature: it must not be reported as converged.
    let r = minimize(&Circle, SVector::from([1.0, 1.0]), SqpOptions::default()).unwrap();
    assert!((r.x[0] + 1.0).abs() < 1e-10 && (r.x[1] + 1.0).abs() < 1e-10, "{:?}", r.x);
}

/// Quadratic with two linear constraints: min x² + y² + z² s.t. x + 2y + 3z = 14, x − y = 0; the solution is
/// the minimum-norm point of the affine set.
struct Quadratic;
impl ConstrainedProblem<3, 2> for Quadratic {
    fn objective<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 3>) -> Result<D, SolveError> {
        Ok(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 3>) -> Result<SVector<D, 2>, SolveError> {
        Ok(SVector::from([x[0] + x[1] * 2.0 + x[2] * 3.0 - 14.0, x[0] - x[1]]))
    }
}

#[test]
fn quadratic_program_in_one_newton_step() {
    // Minimum-norm point x = Aᵀ(AAᵀ)⁻¹b with A = [[1,2,3],[1,−1,0]], b = (14, 0): AAᵀ = [[14, −1], [−1, 2]],
    // (AAᵀ)⁻¹b = (28, 14)/27, x = (42, 42, 84)/27. Tolerance 1e-12: one exact Newton step, round-off only.
    let r = minimize(&Quadratic, SVector::from([0.0, 0.0, 0.0]), SqpOptions::default()).unwrap();
    let expect = [42.0 / 27.0, 42.0 / 27.0, 84.0 / 27.0];
    for (xi, ei) in r.x.iter().zip(expect) {
        assert!((xi - ei).abs() < 1e-12, "{:?}", r.x);
    }
    assert!(r.iterations <= 2, "a QP takes one Newton step; took {}", r.iterations);
}

/// Unbounded below inside the box: min −x² + y² s.t. y = 0.5, |x| < 10. There is no interior minimum, so the
/// solver must report failure (not converge to the saddle at x = 0, nor claim success at the iteration limit).
struct Unbounded;
impl ConstrainedProblem<2, 1> for Unbounded {
    fn objective<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 2>) -> Result<D, SolveError> {
        Ok(-x[0] * x[0] + x[1] * x[1])
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 2>) -> Result<SVector<D, 1>, SolveError> {
        Ok(SVector::from([x[1] - 0.5]))
    }
    fn bounds(&self) -> (SVector<f64, 2>, SVector<f64, 2>) {
        (SVector::from([-10.0, -10.0]), SVector::from([10.0, 10.0]))
    }
}

#[test]
fn no_minimum_is_an_error_with_residuals() {
    for x0 in [[0.0, 0.0], [0.3, 2.0]] {
        let e = minimize(&Unbounded, SVector::from(x0), SqpOptions { tolerance: 1e-11, max_iterations: 50 });
        match e {
            Err(SolveError::NotConverged { kkt_residual, .. }) => assert!(kkt_residual > 1e-6),
            Err(SolveError::Internal(_)) => {}
            other => panic!("expected a failure, got {other:?}"),
        }
    }
}
