//! The thermal ensemble (`src/ensemble/`, `docs/model.md` §7): the exact-derivative identities of ln Z and central
//! differences of it, the two quadratures against each other, the sharp limit θ → 0 against the sharp buckling
//! point and the Laplace estimate of the shift, the hopping window against the two-state estimate, the length
//! dependence, the bimodal extension distribution, the mirror symmetry in ΔLk, typed errors and the
//! normalization. Each tolerance says what it covers; the values measured when it was set are quoted next to it
//! (printed with `--nocapture`).
//!
//! The test at the end covers a defect of `src/ensemble` found while writing this file (the grid's neglected weight
//! was not a bound near the Lp = 0 cut), now fixed. Another (derivatives of ln Z in Kb, Kt, c_ent silently missed the
//! helix's part) is fixed by `log_partition` taking only F, L and ΔLk.
use num_dual::{Dual2_64, Dual64, DualNum};
use plectoneme::constructions::straight;
use plectoneme::curve::{compute, Buckling};
use plectoneme::ensemble::{transitions, Ensemble, EnsembleOptions, EnsemblePoint, HelixTable, Quadrature};
use plectoneme::model::{Model, Params};
use plectoneme::numerics::quadrature::gauss_legendre;
use plectoneme::scene::{Scene, TermName};
use plectoneme::solve::Setup;
use plectoneme::SolveError;
use std::f64::consts::PI;

// ---- helpers ------------------------------------------------------------------------------------------------

/// The default scene (Kb 175, Kt 411 pN·nm², 0.14 M, all terms) at length `l` nm and force `f` pN.
fn scene(l: f64, f: f64) -> Scene {
    let mut s = Scene::default();
    s.dna.length_nm = Some(l);
    s.conditions.force_pn = f;
    s
}

fn setup(l: f64, f: f64) -> Setup {
    scene(l, f).setup().unwrap()
}

/// The default scene's model: 1430 nm, 3 pN.
fn default_model() -> Model {
    Scene::default().build().unwrap().0.model
}

/// The reference: Gauss–Legendre with the model at every node, every state integrated.
fn reference() -> EnsembleOptions {
    EnsembleOptions { quadrature: Quadrature::Direct, neglect_weight: 0.0, ..Default::default() }
}

fn ensemble(m: &Model, o: EnsembleOptions) -> Ensemble {
    Ensemble::new(m, o).unwrap()
}

/// The model's parameters on `D` with F seeded by `seed`.
fn with_force<D: DualNum<f64> + Copy>(m: &Model, seed: fn(D) -> D) -> Params<D> {
    let mut p = m.params::<D>();
    p.force_pn = seed(p.force_pn);
    p.live = true;
    p
}

/// ln Z at the model's own parameters.
fn ln_z(ens: &Ensemble, m: &Model, turns: f64) -> f64 {
    log_partition(ens, &m.params::<f64>(), turns).unwrap()
}

/// The sharp (zero-temperature) buckling point of the coexistence construction.
fn sharp(setup: &Setup) -> Buckling {
    // the sharp point lies near 0.013 turns per nm at 3 pN; the grid reaches 0.035 turns per nm
    let l = setup.model.dna.length_nm;
    let turns: Vec<f64> = (0..=200).map(|i| i as f64 * 0.25 * l / 1430.0).collect();
    compute(setup, &turns, &mut |_| {}).buckling.expect("the sharp curve buckles")
}

/// |ΔLk| where P(n ≥ 1) = ½, by Newton on ln(P/(1 − P)) from `k0`, whose exact slope in ΔLk is
/// 2π(⟨τ⟩_0 − ⟨τ⟩_{n≥1})/θ (steps capped at half a turn while P is 0 or 1 in f64).
fn half(ens: &Ensemble, k0: f64) -> (f64, EnsemblePoint) {
    let theta = ens.weight_temperature_pn_nm();
    let mut k = k0;
    for _ in 0..60 {
        let pt = ens.at(k).unwrap();
        let (p, _, tau_p) = pt.plectonemic();
        let tau_0 = pt.straight().expect("the straight state is counted").torque_mean_pn_nm;
        let step = ((p / (1.0 - p)).ln() / (2.0 * PI * (tau_0 - tau_p) / theta)).clamp(-0.5, 0.5);
        if step.abs() < 1e-12 {
            return (k, pt);
        }
        k -= step;
    }
    panic!("no P = ½ point from {k0} turns");
}

/// The local maxima of the extension density on 2001 points over its support: (z in nm, density).
fn maxima(pt: &EnsemblePoint) -> Vec<(f64, f64)> {
    let d = pt.distribution(2001);
    d.windows(3).filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1).map(|w| w[1]).collect()
}

/// The coexistence quantities at the sharp buckling point `b` of `m`, for the Laplace estimates: the link
/// densities ω(τ*), ω_h(τ*) (rad/nm), the plectoneme length Lp* (nm) there, the torsional compliance at fixed Lp
/// C = (L − Lp)ω′ + Lp·ω_h′ + 2π·W′ (rad·nm/(pN·nm)), and the straight state's dτ/dΔLk = 2π/(L·ω′(τ_s)) and
/// dz/dΔLk = L·ζ′(τ_s)·dτ_s/dΔLk.
struct Coexistence {
    link_gap: f64,
    lp: f64,
    compliance: f64,
    straight_torque_slope: f64,
    straight_extension_slope: f64,
}

fn coexistence(m: &Model, ens: &Ensemble, b: &Buckling) -> Coexistence {
    let l = m.dna.length_nm;
    let ph = *ens.phase().unwrap();
    let t = ph.torque_pn_nm;
    assert!((t - b.torque_plateau_pn_nm).abs() < 1e-9 * t, "the sharp plateau is the phase's torque");
    let (w, dw) = num_dual::first_derivative(|v| m.tails_link_density(v), t).unwrap();
    let loop_writhe = m.homoclinic_loop(Dual64::from(t).derivative()).unwrap().writhe();
    // a table of the helix's minima around τ* alone, independent of the ensemble's own
    let (_, wh) = HelixTable::new(m, &ph, 0.95 * t, 1.05 * t).unwrap().at(Dual64::from(t).derivative());
    let lp = (2.0 * PI * b.turns - l * w - 2.0 * PI * loop_writhe.re) / (wh.re - w);
    let compliance = (l - lp) * dw + lp * wh.eps + 2.0 * PI * loop_writhe.eps;
    let ts = straight::state(m, b.turns).unwrap().torque_pn_nm;
    let (_, dws) = num_dual::first_derivative(|v| m.tails_link_density(v), ts).unwrap();
    let (_, dzeta) = num_dual::first_derivative(|v| m.tails_extension(v), ts).unwrap();
    let straight_torque_slope = 2.0 * PI / (l * dws);
    Coexistence {
        link_gap: wh.re - w,
        lp,
        compliance,
        straight_torque_slope,
        straight_extension_slope: l * dzeta * straight_torque_slope,
    }
}

/// δ solving ΔG(k_b + δ) = θ·ln X, where ΔG = G_1* − G_0 = −2πΔτ·δ − π·(dτ_s/dΔLk)·δ² (the plectonemic torque is
/// the plateau τ* at every ΔLk, so G_1*'' = 0, and G_0'' = 2π·dτ_s/dΔLk): with `curvature` false, the linear
/// estimate −θ ln X/(2πΔτ).
fn laplace_shift(theta_ln_x: f64, dtau: f64, slope: f64, curvature: bool) -> f64 {
    if !curvature {
        return -theta_ln_x / (2.0 * PI * dtau);
    }
    // π s δ² + 2πΔτ δ + θ ln X = 0, the root continuous with the linear one
    let (a, b, c) = (PI * slope, 2.0 * PI * dtau, theta_ln_x);
    (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
}

// ---- 1. exact derivatives ------------------------------------------------------------------------------------

/// ⟨z⟩ = θ·∂ln Z/∂F, ⟨τ⟩ = −(θ/2π)·∂ln Z/∂ΔLk and Var z = θ²·∂²ln Z/∂F², with ln Z from `log_partition` on
/// Dual64 and Dual2_64 and the means from `at` (a separate computation: weighted sums over the nodes).
#[test]
fn the_means_are_the_exact_derivatives_of_ln_z() {
    let m = default_model();
    let direct = ensemble(&m, reference());
    let grid = ensemble(&m, EnsembleOptions { neglect_weight: 0.0, ..Default::default() });
    let theta = direct.weight_temperature_pn_nm();
    assert_eq!(theta, m.derived.thermal_energy_pn_nm, "θ = kT at weight_temperature 1");
    // worst relative discrepancies: (z, τ, Var z) against Direct, then against Grid; worst |Δ ln Z| of each
    let mut worst = [0.0f64; 6];
    let mut worst_ln_z = [0.0f64; 2];
    for k in [10.0, 16.9, 17.44, 17.9, 25.0, -17.44, -25.0] {
        let by_f =
            log_partition(&direct, &with_force::<Dual64>(&m, |d| d.derivative()), Dual64::from(k)).unwrap();
        let by_k = log_partition(&direct, &m.params::<Dual64>(), Dual64::from(k).derivative()).unwrap();
        let by_f2 =
            log_partition(&direct, &with_force::<Dual2_64>(&m, |d| d.derivative()), Dual2_64::from(k))
                .unwrap();
        let (z, tau, var) = (theta * by_f.eps, -theta / (2.0 * PI) * by_k.eps, theta * theta * by_f2.v2);
        for (j, pt) in [direct.at(k).unwrap(), grid.at(k).unwrap()].iter().enumerate() {
            let e = [
                (z - pt.extension_mean_nm).abs() / pt.extension_mean_nm,
                (tau - pt.torque_mean_pn_nm).abs() / pt.torque_mean_pn_nm.abs(),
                (var - pt.extension_std_nm.powi(2)).abs() / pt.extension_std_nm.powi(2),
            ];
            println!(
                "{} k = {k:6}: P = {:.4}, ⟨z⟩ {:.10} nm (rel {:.1e}), ⟨τ⟩ {:.10} pN·nm (rel {:.1e}), σ {:.8} nm \
                 (Var rel {:.1e})",
                ["direct", "grid  "][j],
                pt.p_plectoneme,
                pt.extension_mean_nm,
                e[0],
                pt.torque_mean_pn_nm,
                e[1],
                pt.extension_std_nm,
                e[2]
            );
            for i in 0..3 {
                worst[3 * j + i] = worst[3 * j + i].max(e[i]);
            }
            worst_ln_z[j] = worst_ln_z[j].max((pt.log_partition - by_f.re).abs());
        }
        // the sign: G rises with |ΔLk| (dG/dΔLk = 2πτ, τ with the sign of ΔLk), so ∂ln Z/∂ΔLk has the sign of −ΔLk
        // and the issue's +(kT/2π)·∂ln Z/∂ΔLk is −⟨τ⟩, not ⟨τ⟩
        let pt = direct.at(k).unwrap();
        assert!(by_k.eps * k < 0.0 && pt.torque_mean_pn_nm * k > 0.0, "signs at {k}");
        let issue = theta / (2.0 * PI) * by_k.eps;
        assert!((issue + pt.torque_mean_pn_nm).abs() < 1e-9 * pt.torque_mean_pn_nm.abs(), "{issue} at {k}");
        assert!((issue - pt.torque_mean_pn_nm).abs() > 20.0, "the issue's sign would give +⟨τ⟩ at {k}");
        // ln Z is one function of F on both dual types
        assert!((by_f2.v1 - by_f.eps).abs() <= 1e-12 * by_f.eps.abs());
    }
    println!(
        "worst relative: direct (z, τ, Var) {:.1e} {:.1e} {:.1e}; grid {:.1e} {:.1e} {:.1e}; |Δ ln Z| {:.1e} {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst_ln_z[0], worst_ln_z[1]
    );
    // ln Z itself (~200–750 here): Direct sums the same nodes as `log_partition` (whose moving ends and refined
    // straight torque agree with `at`'s to rounding), a few ulp (1 ulp = 1.1e-13 at 700); Grid is the same
    // integral to ~1e-11 of Z (the cut windows' interpolation). Measured 2.8e-13 and 1.4e-11
    assert!(worst_ln_z[0] < 1e-12 && worst_ln_z[1] < 5e-11, "ln Z: {worst_ln_z:?}");
    // Direct: `at` and `log_partition` sum the same nodes; they differ by the quadrature error of the terms that
    // are τ-derivatives (at fixed τ the integrand's F- and ΔLk-derivatives differ from −z/θ and −2πτ/θ by
    // d/dτ(…), which integrates to the e^{−30} window ends), ~1e-12 of the mean. Measured: z 1.8e-13, τ 4.5e-12,
    // Var 2.9e-11 (a second moment over a spread ~1/40 of the mean, so ~40× the mean's error)
    assert!(worst[0] < 1e-12, "⟨z⟩ vs θ∂lnZ/∂F: {:e}", worst[0]);
    assert!(worst[1] < 2e-11, "⟨τ⟩ vs −(θ/2π)∂lnZ/∂ΔLk: {:e}", worst[1]);
    assert!(worst[2] < 2e-10, "Var z vs θ²∂²lnZ/∂F²: {:e}", worst[2]);
    // Grid: the same integrals by the trapezoidal rule on the shared grid, good to ~1e-11 of a mean against the
    // reference (test below) and ~1e-10 of the variance. Measured: z 2.7e-12, τ 4.0e-13, Var 3.3e-10
    assert!(worst[3] < 1e-11, "grid ⟨z⟩: {:e}", worst[3]);
    assert!(worst[4] < 1e-11, "grid ⟨τ⟩: {:e}", worst[4]);
    assert!(worst[5] < 1e-9, "grid Var z: {:e}", worst[5]);
}

/// A central difference of `f` at `x` with step `h`.
/// ln Z at the parameters' F and L (the other parameters are the model's: `log_partition` takes only F, L, ΔLk).
fn log_partition<D: DualNum<f64> + Copy>(ens: &Ensemble, p: &Params<D>, k: D) -> Result<D, SolveError> {
    ens.log_partition(p.force_pn, p.length_nm, k)
}

fn central(f: &dyn Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

/// The discrepancy |D(h) − exact| of the central difference and what it is allowed: twice its own h² truncation
/// error, estimated from the step 2h as |D(2h) − D(h)|/3, plus the rounding of ln Z over 2h. ln Z is good to a few
/// ulp of itself and to ~1e-13 absolute (the e^{−30} window ends move in discrete steps with the parameters): η =
/// 4ε|ln Z| + 4e-13, so the rounding of D(h) is at most η/h.
fn fd_check(f: &dyn Fn(f64) -> f64, x: f64, h: f64, exact: f64) -> (f64, f64) {
    let d1 = central(f, x, h);
    let d2 = central(f, x, 2.0 * h);
    let eta = 4.0 * f64::EPSILON * f(x).abs() + 4e-13;
    ((d1 - exact).abs(), 2.0 * (d2 - d1).abs() / 3.0 + eta / h)
}

/// The dual derivatives of ln Z in F, ΔLk and L against central differences of the f64 ln Z at perturbed
/// parameters. The ensemble's helix table depends on neither F nor L (the free helix has no force and no length),
/// so one ensemble serves every perturbed point; rebuilding it at F ± h would add the table's own interpolation
/// error (2e-12 of F in g_h, times Lp/θ ≈ 1e-9 in ln Z), which does not difference away.
#[test]
fn the_dual_derivatives_match_central_differences() {
    let m = default_model();
    let ens = ensemble(&m, reference());
    let perturbed = |f: f64, l: f64, k: f64| {
        let mut q = m.params::<f64>();
        q.force_pn = f;
        q.length_nm = l;
        q.live = true;
        log_partition(&ens, &q, k).unwrap()
    };
    let (f0, l0) = (m.conditions.force_pn, m.dna.length_nm);
    for k in [10.0, 16.9, 17.44, 17.9, 25.0, -17.44] {
        let by_f =
            log_partition(&ens, &with_force::<Dual64>(&m, |d| d.derivative()), Dual64::from(k)).unwrap().eps;
        let by_k = log_partition(&ens, &m.params::<Dual64>(), Dual64::from(k).derivative()).unwrap().eps;
        let mut pl = m.params::<Dual64>();
        pl.length_nm = pl.length_nm.derivative();
        pl.live = true;
        let by_l = log_partition(&ens, &pl, Dual64::from(k)).unwrap().eps;
        // steps: ln Z bends on the scale of the hopping window (~0.2 turns in ΔLk, ~0.1 pN in F at fixed ΔLk), so
        // h = 1e-4 (turns, pN) keeps the h² truncation ~1e-9 relative while the rounding η/h stays below 1e-11
        // relative; for L, ln Z changes on the scale of L itself at fixed σ, and h = 1e-2 nm is 7e-6 of L
        let checks = [
            ("F", fd_check(&|f| perturbed(f, l0, k), f0, 1e-4, by_f), by_f),
            ("ΔLk", fd_check(&|kk| ln_z(&ens, &m, kk), k, 1e-4, by_k), by_k),
            ("L", fd_check(&|l| perturbed(f0, l, k), l0, 1e-2, by_l), by_l),
        ];
        for (name, (err, allowed), exact) in checks {
            println!(
                "k = {k:6}: ∂lnZ/∂{name} = {exact:.12e}, |FD − dual| = {err:.1e} (rel {:.1e}), allowed {allowed:.1e}",
                err / exact.abs()
            );
            assert!(err <= allowed, "∂lnZ/∂{name} at {k}: {err:e} > {allowed:e}");
            // and in any case close: the truncation at h = 1e-4 is at most ~1e-9 relative (measured ≤ 1.3e-9)
            assert!(err <= 1e-8 * exact.abs(), "∂lnZ/∂{name} at {k}: {err:e}");
        }
    }
}

// ---- 2. the two quadratures -----------------------------------------------------------------------------------

/// Grid (trapezoidal rule on the shared torque grid) and Direct (Gauss–Legendre with the model at every node)
/// over the default curve 0–40 turns, every state integrated by both (neglect_weight 0). With the default, each
/// method may leave out a state the other integrates: the test
/// `the_neglected_weight_bounds_what_the_grid_leaves_out` covers that.
#[test]
fn grid_and_direct_quadratures_agree_over_a_curve() {
    let m = default_model();
    let grid = ensemble(&m, EnsembleOptions { neglect_weight: 0.0, ..Default::default() });
    let direct = ensemble(&m, reference());
    let mut worst = [0.0f64; 4];
    for i in 0..=80 {
        let k = i as f64 * 0.5;
        let (a, b) = (grid.at(k).unwrap(), direct.at(k).unwrap());
        let e = [
            (a.p_plectoneme - b.p_plectoneme).abs(),
            (a.extension_mean_nm - b.extension_mean_nm).abs() / b.extension_mean_nm,
            (a.extension_std_nm - b.extension_std_nm).abs() / b.extension_std_nm,
            (a.torque_mean_pn_nm - b.torque_mean_pn_nm).abs() / b.torque_mean_pn_nm.abs().max(1e-300),
        ];
        for j in 0..4 {
            worst[j] = worst[j].max(e[j]);
        }
    }
    println!(
        "worst |ΔP| {:.1e}, relative ⟨z⟩ {:.1e}, σ {:.1e}, ⟨τ⟩ {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    // the trapezoidal rule on a Gaussian sampled at 1.5 points per width is exact to e^{−44}; what remains is the
    // degree-7 interpolation where a state is cut by Lp = 0 and the two rules' e^{−30} window ends, ~1e-12 of a
    // mean. σ is the root of a second moment about the mean, a spread ~1/50 of it, so its relative error is ~50×
    // the means'. Measured: P 3.3e-12, ⟨z⟩ 7.0e-12, σ 2.1e-10, ⟨τ⟩ 4.8e-12 (the docs quote 1e-10)
    assert!(worst[0] < 1e-11, "P: {:e}", worst[0]);
    assert!(worst[1] < 3e-11, "⟨z⟩: {:e}", worst[1]);
    assert!(worst[2] < 1e-9, "σ: {:e}", worst[2]);
    assert!(worst[3] < 3e-11, "⟨τ⟩: {:e}", worst[3]);
}

// ---- 3. the sharp limit ---------------------------------------------------------------------------------------

/// With θ → 0 at fixed G, the P = ½ point converges to the sharp buckling point and the jump to the sharp jump.
///
/// Derivation. Near the crossing only n = 1 counts (each further loop costs its nucleation free energy over θ).
/// By Laplace in Lp, Z_1 ≈ e^{−G_1*/θ}·X with X = ((L − Lp*)/ℓ)·√(2π)σ_Lp/ℓ (the position factor, then the Gaussian
/// in Lp over ℓ), σ_Lp = √(θ/G_1″) = √(θC)/|ω_h − ω|. P = ½ where Z_0 = Z_1, i.e. ΔG = G_1* − G_0 = θ ln X, and
/// ΔG(k_b + δ) = −2πΔτ·δ − π(dτ_s/dΔLk)·δ², so δ ≈ −θ ln X/(2πΔτ) ∝ θ·(ln(1/θ)/2 − const): the shift goes to 0 as
/// θ ln(1/θ). The linear estimate's relative error is the curvature term (dτ_s/dΔLk)·|δ|/(2Δτ) = O(θ ln 1/θ);
/// with it (the quadratic) the rest is O(θ): the Laplace skew, and Lp*, C taken at k_b rather than k_b + δ. The
/// jump moves with the branches' slopes: jump(k_b + δ) − jump_b ≈ (dz_s/dΔLk − dz_p/dΔLk)·δ, plus O(θ) from the
/// thermal means.
#[test]
fn the_sharp_limit_is_the_sharp_buckling_point() {
    let s = setup(1430.0, 3.0);
    let m = s.model;
    let b = sharp(&s);
    let kt = m.derived.thermal_energy_pn_nm;
    let (l, ell) = (m.dna.length_nm, EnsembleOptions::default().measure_length_nm);
    let c = coexistence(&m, &ensemble(&m, EnsembleOptions::default()), &b);
    println!(
        "sharp: k_b {:.10} turns, jump {:.6} nm, Δτ {:.6} pN·nm; Lp* {:.3} nm, C {:.4}, ω_h − ω {:.5}, dτ_s/dΔLk {:.4}",
        b.turns, b.extension_jump_nm, b.torque_jump_pn_nm, c.lp, c.compliance, c.link_gap, c.straight_torque_slope
    );
    let mut last: Option<(f64, f64)> = None;
    for w in [1e-2, 3e-3, 1e-3] {
        let ens = ensemble(&m, EnsembleOptions { weight_temperature: w, ..Default::default() });
        let theta = w * kt;
        let (k_half, pt) = half(&ens, b.turns);
        let delta = k_half - b.turns;
        let sigma_lp = (theta * c.compliance).sqrt() / c.link_gap.abs();
        let ln_x = ((l - c.lp) / ell * (2.0 * PI).sqrt() * sigma_lp / ell).ln();
        let linear = laplace_shift(theta * ln_x, b.torque_jump_pn_nm, c.straight_torque_slope, false);
        let quadratic = laplace_shift(theta * ln_x, b.torque_jump_pn_nm, c.straight_torque_slope, true);
        let (_, z_p, _) = pt.plectonemic();
        let jump = pt.straight().unwrap().extension_mean_nm - z_p;
        let jump_pred = b.extension_jump_nm + (c.straight_extension_slope - b.slope_nm_per_turn) * delta;
        println!(
            "θ/kT = {w:e}: k_½ {k_half:.10} (δ {delta:.6e}; linear {linear:.6e}, rel {:.2e}; quadratic {quadratic:.6e}, \
             rel {:.2e}), jump {jump:.6} nm (−sharp {:.3e}; −predicted {:.2e}), P(n ≥ 2) {:.1e}",
            delta / linear - 1.0,
            delta / quadratic - 1.0,
            jump - b.extension_jump_nm,
            jump - jump_pred,
            pt.plectonemes_mean - pt.p_plectoneme
        );
        // the entropy favours the plectoneme: the ensemble buckles before the sharp point
        assert!(delta < 0.0);
        // the linear estimate to its curvature term (dτ_s/dΔLk)|δ|/(2Δτ) ≈ 0.12·θ/kT here, with a factor 2 for
        // the O(θ) rest (measured rel 1.2e-3, 3.3e-4, 9.9e-5: 0.12, 0.11, 0.10 × θ/kT)
        assert!((delta / linear - 1.0).abs() < 0.25 * w, "linear Laplace at θ = {w}·kT");
        // the quadratic to O(θ) with a coefficient ~100× below the curvature term's (measured rel 1.5e-5, 4.6e-6,
        // 2.3e-6: 1.5–2.3e-3 × θ/kT; at θ = 1e-3 kT that is 1.6e-9 turns, where the helix table's and the grid's
        // ~1e-12 errors in ln Z_p/Z_0 start to count, 3e-6 in other builds of the table)
        assert!((delta / quadratic - 1.0).abs() < 5e-3 * w, "quadratic Laplace at θ = {w}·kT");
        // the jump moves with the shift along the two branches' slopes, to the O(θ) of the thermal means (measured
        // 3.25e-3, 9.8e-4, 3.3e-4 nm: 0.33 nm × θ/kT at each θ)
        assert!((jump - jump_pred).abs() < 0.6 * w, "jump at θ = {w}·kT: {jump} vs {jump_pred}");
        // convergence as θ·ln X(θ), ln X = const + ½ ln θ: each step of θ by 1/3.3 shrinks the shift and the jump's
        // difference by 3.3·ln X(θ)/ln X(θ/3.3) > 3.3 (measured 3.7 and 3.3 for both)
        if let Some((d0, j0)) = last {
            assert!(delta.abs() < d0.abs() / 3.0 && (jump - b.extension_jump_nm).abs() < j0 / 3.0);
        }
        last = Some((delta, (jump - b.extension_jump_nm).abs()));
    }
    // at θ = 1e-3 kT the ensemble is the sharp transition to 1e-3 turns and 0.02 nm (measured 6.86e-4, 0.0162)
    let (d, j) = last.unwrap();
    assert!(d.abs() < 1e-3 && j < 0.02, "{d} {j}");
}

/// With one plectoneme at most and no position entropy, at θ = kT, the shift of P = ½ from the sharp buckling point
/// is the Laplace estimate of Z_1 = ∫dLp/ℓ e^{−G_1/θ} ≈ e^{−G_1*/θ}·√(2πθ/G_1″)/ℓ, G_1″ = (ω − ω_h)²/C: ΔG = θ·ln X,
/// X = √(2π)·σ_Lp/ℓ, and with dΔG/dΔLk = 2π(τ_p − τ_s) = −2πΔτ, k_½ − k_b = −θ·ln(√(2π)σ_Lp/ℓ)/(2πΔτ).
#[test]
fn one_plectoneme_without_position_entropy_shifts_buckling_by_the_laplace_estimate() {
    let s = setup(1430.0, 3.0);
    let m = s.model;
    let b = sharp(&s);
    let options = EnsembleOptions { max_plectonemes: 1, position_entropy: false, ..Default::default() };
    let ens = ensemble(&m, options);
    let theta = ens.weight_temperature_pn_nm();
    let c = coexistence(&m, &ens, &b);
    let sigma_lp = (theta * c.compliance).sqrt() / c.link_gap.abs();
    let ln_x = ((2.0 * PI).sqrt() * sigma_lp / options.measure_length_nm).ln();
    let (k_half, pt) = half(&ens, b.turns);
    let delta = k_half - b.turns;
    let linear = laplace_shift(theta * ln_x, b.torque_jump_pn_nm, c.straight_torque_slope, false);
    let quadratic = laplace_shift(theta * ln_x, b.torque_jump_pn_nm, c.straight_torque_slope, true);
    let curvature = c.straight_torque_slope * linear.abs() / (2.0 * b.torque_jump_pn_nm);
    println!(
        "N = 1, no position entropy, θ = kT: σ_Lp {sigma_lp:.4} nm, ln X {ln_x:.5}; k_½ {k_half:.8}, δ {delta:.6} turns; \
         linear {linear:.6} (rel {:.2e}; curvature term {curvature:.2e}), quadratic {quadratic:.6} (rel {:.2e}); \
         Lp*/σ_Lp {:.2}; states {}",
        delta / linear - 1.0,
        delta / quadratic - 1.0,
        c.lp / sigma_lp,
        pt.states.len()
    );
    assert_eq!(pt.states.len(), 2, "the straight state and one plectoneme");
    assert!(delta < 0.0 && linear < 0.0, "√(2π)σ_Lp > ℓ: the length entropy favours the plectoneme");
    // the linear estimate (the brief's formula) holds to its neglected curvature of ΔG(ΔLk), (dτ_s/dΔLk)|δ|/(2Δτ)
    // = 5.15%, plus ≤ 1% for the O(θ) Laplace corrections (measured 5.58%: 0.43% beyond the curvature term)
    assert!((delta / linear - 1.0 - curvature).abs() < 0.01, "linear estimate: {delta} vs {linear}");
    // the quadratic leaves the O(θ) terms: C and Lp* move with δ (d ln σ_Lp/dΔLk·δ/ln X ≈ 0.2%) and the skew of
    // the Gaussian in Lp (Lp* ≈ 4σ_Lp from the Lp = 0 cut, whose erf factor is 1 to 1e-5); measured −0.17%
    assert!((delta / quadratic - 1.0).abs() < 0.005, "quadratic estimate: {delta} vs {quadratic}");
}

// ---- 4. the hopping window ------------------------------------------------------------------------------------

/// The width of 0.1 < P < 0.9 against the two-state estimate θ·ln 81/(2π|Δτ|) at P = ½, and the identity under
/// both: d ln(P/(1 − P))/dΔLk = 2π(⟨τ⟩_0 − ⟨τ⟩_{n≥1})/θ, so ∫ over the window of 2πΔτ/θ is ln 81 exactly.
#[test]
fn the_hopping_width_is_the_two_state_estimate_to_second_order() {
    let (x, wq) = gauss_legendre(20);
    for f in [1.0, 2.0, 3.0] {
        let s = setup(1430.0, f);
        let m = s.model;
        let b = sharp(&s);
        let ens = ensemble(&m, EnsembleOptions::default());
        let theta = ens.weight_temperature_pn_nm();
        // the window lies 1.4 (3 pN) to ~3 (1 pN) turns below the sharp point, ±0.5 turns: a sweep from 6 below
        // to 2 above
        let k0 = (4.0 * (b.turns - 6.0)).floor() / 4.0;
        let points: Vec<EnsemblePoint> = (0..=32).map(|i| ens.at(k0 + 0.25 * i as f64).unwrap()).collect();
        let (found, notes) = transitions(&ens, &points);
        assert!(notes.is_empty(), "{notes:?}");
        assert_eq!(found.len(), 1, "one side swept");
        let t = found[0];
        let [k1, k9] = t.hopping_window_turns;
        assert!(k1 < t.turns_at_half && t.turns_at_half < k9);
        // the identity: ∫_{k1}^{k9} 2πΔτ/θ dΔLk = ln 81, by 20-point Gauss–Legendre on the smooth Δτ(ΔLk)
        let mut integral = 0.0;
        let mut dtau = [0.0; 2];
        for (xi, wi) in x.iter().zip(&wq) {
            let pt = ens.at(0.5 * (k1 + k9) + 0.5 * (k9 - k1) * xi).unwrap();
            let (_, _, tau_p) = pt.plectonemic();
            integral +=
                0.5 * (k9 - k1) * wi * 2.0 * PI * (pt.straight().unwrap().torque_mean_pn_nm - tau_p) / theta;
        }
        for (j, k) in [k1, k9].iter().enumerate() {
            let pt = ens.at(*k).unwrap();
            dtau[j] = pt.straight().unwrap().torque_mean_pn_nm - pt.plectonemic().2;
        }
        // the width if Δτ were linear across the window, Δτ = Δτ_½ + Δτ′·x: ln(P/(1 − P)) = a·x + b·x²/2 with
        // a = 2πΔτ_½/θ, b = 2πΔτ′/θ, so x± = (−a + √(a² ± 2b·ln 9))/b and the width exceeds ln 81/a at second order
        let a = 2.0 * PI * t.torque_jump_pn_nm / theta;
        let bq = 2.0 * PI * (dtau[1] - dtau[0]) / (k9 - k1) / theta;
        let linear_dtau =
            ((a * a + 2.0 * bq * 9f64.ln()).sqrt() - (a * a - 2.0 * bq * 9f64.ln()).sqrt()) / bq;
        let rel = t.hopping_width_turns / t.two_state_width_turns - 1.0;
        println!(
            "F = {f} pN: P = ½ at {:.5} turns (sharp {:.5}), window [{k1:.5}, {k9:.5}], width {:.5} turns, two-state \
             {:.5} (rel {rel:.3e}), linear-Δτ {linear_dtau:.5} (rel {:.3e}); Δτ {:.4} → {:.4} pN·nm; ∫2πΔτ/θ − ln 81 = \
             {:.1e}; jump {:.3} nm, peak separation {:?}",
            t.turns_at_half,
            b.turns,
            t.hopping_width_turns,
            t.two_state_width_turns,
            linear_dtau / t.two_state_width_turns - 1.0,
            dtau[0],
            dtau[1],
            integral - 81f64.ln(),
            t.jump_nm,
            t.peak_separation_nm
        );
        // the identity: P at k1, k9 is found to 1e-12 and the quadrature of the smooth Δτ(ΔLk) over the window is
        // converged (10 to 80 points agree to 1e-9), so what is left is ⟨τ⟩ itself: the ~1e-10 relative error of
        // the means (test above; 9e-11 at 1 pN, where curls and short plectonemes cut at Lp = 0 count) enters
        // Δτ = ⟨τ⟩_0 − ⟨τ⟩_{n≥1} as ~1e-10·τ/(P·Δτ) ≈ 1e-8 at P = 0.1. Measured −1.1e-8 (1 pN), −1.4e-9 (2 pN),
        // −8.8e-11 (3 pN)
        assert!((integral - 81f64.ln()).abs() < 5e-8, "∫2πΔτ/θ = {integral}");
        // Δτ grows with ΔLk (the straight torque rises, the plectonemic one is near the plateau)
        assert!(dtau[1] > dtau[0]);
        // the two-state estimate is exact for constant Δτ; Δτ grows by half or more across the window, which moves the
        // window at first order and changes its width at second order only. Δτ linear in ΔLk would widen it by
        // `linear_dtau` (2–3%); the measured Δτ is not linear (at 1 pN it rises faster above P = ½ and the window is
        // narrower than the estimate), so the bound is on the size: measured rel −1.4% (1 pN), 1.6% (2 pN), 1.7%
        // (3 pN) against linear-Δτ 2.8%, 3.3%, 2.2%
        assert!(
            rel.abs() < linear_dtau / t.two_state_width_turns - 1.0,
            "width {} at {f} pN",
            t.hopping_width_turns
        );
        assert!(rel.abs() < 0.03, "two-state estimate to 3% at {f} pN: {rel}");
    }
}

// ---- 5. length ------------------------------------------------------------------------------------------------

/// At 3 pN, 0.14 M: the P = ½ point and the jump for L = 1000, 2000, 5000 nm, in σ = ΔLk/Lk0 with
/// Lk0 = L/(0.34 nm · 10.5) (`DnaSection::relaxed_link`).
///
/// The sharp point: the nucleation cost E of the loop against the straight state's excess torque gives
/// Δτ_b ∝ √(E/L), so k_b = L·ω(τ*)/2π + O(√L) and σ_b = σ_∞ + O(L^{−1/2}) falls with L, and the sharp jump, the
/// plectoneme's length at the crossing ∝ L·Δτ_b, grows as √L. The ensemble shift δ = −θ ln X/(2πΔτ) grows as
/// √L·ln(L/ℓ) (Δτ ∝ L^{−1/2} and the position entropy ln((L − Lp)/ℓ)), faster than the sharp jump: so the ensemble
/// buckles at lower σ than the sharp model, and the thermal jump, jump_b − (dz_s/dΔLk − dz_p/dΔLk)·|δ|, is a
/// falling fraction of the sharp one. Over 1000–5000 nm it still grows in nm (it falls only once
/// √L·ln L dominates √L).
#[test]
fn longer_molecules_buckle_at_lower_supercoiling_with_a_relatively_smaller_jump() {
    let mut rows = Vec::new();
    for l in [1000.0, 2000.0, 5000.0] {
        let sc = scene(l, 3.0);
        let s = sc.setup().unwrap();
        let lk0 = sc.dna.relaxed_link();
        assert!((lk0 - l / (0.34 * 10.5)).abs() < 1e-9 * lk0);
        let b = sharp(&s);
        let ens = ensemble(&s.model, EnsembleOptions::default());
        let (k_half, pt) = half(&ens, b.turns);
        let (_, z_p, _) = pt.plectonemic();
        let jump = pt.straight().unwrap().extension_mean_nm - z_p;
        println!(
            "L = {l} nm: sharp σ_b {:.6} ({:.4} turns), jump {:.3} nm; ensemble σ_½ {:.6} ({k_half:.4} turns, shift \
             {:.4}), jump {jump:.3} nm ({:.3} of sharp); ⟨n⟩ {:.4}, truncated {}",
            b.turns / lk0,
            b.turns,
            b.extension_jump_nm,
            k_half / lk0,
            k_half - b.turns,
            jump / b.extension_jump_nm,
            pt.plectonemes_mean,
            pt.truncated
        );
        assert!(!pt.truncated);
        rows.push((b.turns / lk0, k_half / lk0, k_half - b.turns, b.extension_jump_nm, jump));
    }
    for w in rows.windows(2) {
        let ((sb0, s0, d0, jb0, j0), (sb1, s1, d1, jb1, j1)) = (w[0], w[1]);
        assert!(s1 < s0, "the ensemble's σ_½ falls with L");
        assert!(sb1 < sb0, "the sharp σ_b falls with L (the loop's cost spread over more length)");
        assert!(s0 < sb0 && s1 < sb1, "the ensemble buckles before the sharp model");
        assert!(d1 < d0, "the thermal shift in turns grows with L");
        assert!(jb1 > jb0, "the sharp jump grows with L");
        assert!(j1 / jb1 < j0 / jb0, "the thermal jump is a falling fraction of the sharp one");
        // measured: the ensemble jump grows by ×1.24 and ×1.29 where the sharp one grows by ×1.40 and ×1.56
        assert!(j1 / j0 < jb1 / jb0, "the thermal jump grows slower than the sharp one");
    }
}

// ---- 6. bimodality --------------------------------------------------------------------------------------------

/// At P = ½ the extension distribution has two maxima about a jump apart with a minimum between them; where one
/// level dominates (P < 0.01 or P > 0.99) it has one.
#[test]
fn the_extension_distribution_is_bimodal_only_in_the_hopping_window() {
    let m = default_model();
    let ens = ensemble(&m, EnsembleOptions::default());
    let (k_half, pt) = half(&ens, 17.5);
    let (_, z_p, _) = pt.plectonemic();
    let jump = pt.straight().unwrap().extension_mean_nm - z_p;
    let mx = maxima(&pt);
    assert_eq!(mx.len(), 2, "two maxima at P = ½: {mx:?}");
    let (lo, hi) = (mx[0].0.min(mx[1].0), mx[0].0.max(mx[1].0));
    let dip = pt
        .distribution(2001)
        .into_iter()
        .filter(|(z, _)| *z > lo && *z < hi)
        .map(|(_, d)| d)
        .fold(f64::INFINITY, f64::min);
    println!(
        "P = ½ at {k_half:.5} turns: maxima {mx:?}, separation {:.3} nm vs jump {jump:.3} nm, minimum between {dip:.3e} \
         ({:.3} of the lower maximum)",
        hi - lo,
        dip / mx[0].1.min(mx[1].1)
    );
    // the maxima of two overlapping Gaussians (σ ≈ 13 and 22 nm, 59 nm apart) are pulled towards each other by
    // the other's tail: a few % of the separation (measured 57.6 vs 58.9 nm, 2.1%)
    assert!(((hi - lo) / jump - 1.0).abs() < 0.05);
    // the upper maximum is the straight level, the lower the plectonemic one
    assert!(lo < z_p + 0.1 * jump && hi > pt.straight().unwrap().extension_mean_nm - 0.1 * jump); // a real minimum between them (measured 0.52 of the lower maximum)
    assert!(dip < 0.75 * mx[0].1.min(mx[1].1));
    // the transition's own P = ½ (Newton from a Hermite start) is this one, and its peak separation (maxima bracketed
    // on 101 points, refined by Newton on dp/dz = 0) lies within the 2001-point grid's quantization of its maxima:
    // each grid maximum is within half a spacing of the true one, so the separations differ by at most a spacing
    let points: Vec<EnsemblePoint> = (0..=12).map(|i| ens.at(16.0 + 0.25 * i as f64).unwrap()).collect();
    let (found, notes) = transitions(&ens, &points);
    assert!(notes.is_empty(), "{notes:?}");
    let t = found[0];
    let d = pt.distribution(2001);
    let spacing = d[1].0 - d[0].0;
    let separation = t.peak_separation_nm.expect("two maxima at P = ½");
    println!(
        "transition: P = ½ at {:.12} turns, peak separation {separation:.6} nm (2001-point grid: {:.6} ± {spacing:.3})",
        t.turns_at_half,
        hi - lo
    );
    // both P = ½ points are Newton roots to |P − ½| ≤ 1e-12, with dP/dΔLk ≈ 1.9 per turn: 1e-11 turns apart at most
    assert!((t.turns_at_half - k_half).abs() < 1e-11, "{} vs {k_half}", t.turns_at_half);
    assert!((separation - (hi - lo)).abs() <= spacing, "{separation} vs {}", hi - lo);
    let mut seen = [0usize; 2];
    for i in 0..=40 {
        let k = 12.0 + 0.25 * i as f64;
        let pt = ens.at(k).unwrap();
        let p = pt.p_plectoneme;
        let n = maxima(&pt).len();
        if !(0.01..=0.99).contains(&p) {
            // the minor level's peak P/σ_minor against the major's tail there, (1 − P)/σ_major·e^{−(jump/σ)²/2}:
            // with P < 0.01 the minor mixture is a shoulder, not a maximum (measured: one maximum for P ≤ 0.098 and
            // P ≥ 0.992, two for 0.136 ≤ P ≤ 0.985)
            assert_eq!(n, 1, "one maximum at {k} turns, P = {p}");
            seen[0] += 1;
        } else if (0.25..=0.75).contains(&p) {
            assert_eq!(n, 2, "two maxima at {k} turns, P = {p}");
            seen[1] += 1;
        }
    }
    assert!(seen[0] > 10 && seen[1] >= 2, "the scan covers both regimes: {seen:?}");
}

// ---- 7. mirror symmetry ---------------------------------------------------------------------------------------

/// G is even in ΔLk with τ odd: at(−k) is at(k) with the torques negated, to the bit; ln Z is even and its
/// ΔLk-derivative odd.
#[test]
fn negative_turns_mirror_positive_turns() {
    let m = default_model();
    for options in [EnsembleOptions::default(), reference()] {
        let ens = ensemble(&m, options);
        for k in [5.0, 12.5, 16.9, 17.44, 17.9, 25.0, 33.0] {
            let mut mirrored = ens.at(k).unwrap();
            mirrored.turns = -k;
            mirrored.torque_mean_pn_nm = -mirrored.torque_mean_pn_nm;
            for s in &mut mirrored.states {
                s.torque_mean_pn_nm = -s.torque_mean_pn_nm;
            }
            assert_eq!(ens.at(-k).unwrap(), mirrored, "at({k}) mirrored");
            assert_eq!(ln_z(&ens, &m, -k).to_bits(), ln_z(&ens, &m, k).to_bits());
            let d = |t: f64| {
                log_partition(&ens, &m.params::<Dual64>(), Dual64::from(t).derivative()).unwrap().eps
            };
            assert_eq!(d(-k), -d(k), "∂ln Z/∂ΔLk is odd at {k}");
        }
    }
}

// ---- 8. bad input ---------------------------------------------------------------------------------------------

/// The argument a domain error names.
fn argument(e: &SolveError) -> &'static str {
    match e {
        SolveError::Domain(d) => d.argument,
        other => panic!("not a domain error: {other:?}"),
    }
}

#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let m = default_model();
    let l = m.dna.length_nm;
    let d = EnsembleOptions::default();
    for (options, name) in [
        (EnsembleOptions { measure_length_nm: 0.0, ..d }, "ensemble_length_nm"),
        (EnsembleOptions { measure_length_nm: -3.4, ..d }, "ensemble_length_nm"),
        (EnsembleOptions { measure_length_nm: l * (1.0 + 1e-9), ..d }, "ensemble_length_nm"),
        (EnsembleOptions { measure_length_nm: f64::NAN, ..d }, "ensemble_length_nm"),
        (EnsembleOptions { max_plectonemes: 0, ..d }, "ensemble_max_plectonemes"),
        (EnsembleOptions { weight_temperature: 0.0, ..d }, "weight_temperature"),
        (EnsembleOptions { weight_temperature: f64::NAN, ..d }, "weight_temperature"),
        (EnsembleOptions { weight_temperature: -1.0, ..d }, "weight_temperature"),
        (EnsembleOptions { neglect_weight: -1e-10, ..d }, "ensemble_neglect_weight"),
        (EnsembleOptions { neglect_weight: f64::NAN, ..d }, "ensemble_neglect_weight"),
    ] {
        let e = Ensemble::new(&m, options).unwrap_err();
        assert_eq!(argument(&e), name, "{options:?}");
        assert!(e.to_string().contains(name), "the message names {name}: {e}");
    }
    // ℓ = L is the edge of the range, allowed
    assert!(Ensemble::new(&m, EnsembleOptions { measure_length_nm: l, ..d }).is_ok());
    // a model without the end loop: no nucleation cost, no bound on the number of plectonemes
    let mut s = Scene::default();
    s.model.terms =
        ["tails", "entropy", "electrostatics"].map(|t| TermName::try_from(t.to_string()).unwrap()).to_vec();
    let e = Ensemble::new(&s.setup().unwrap().model, d).unwrap_err();
    assert_eq!(argument(&e), "terms");
    assert!(e.to_string().contains("end_loop"), "{e}");
    // turns: non-finite, and beyond where the plectonemic states fit the molecule
    let ens = ensemble(&m, d);
    for k in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 80.0, -1e6] {
        assert_eq!(argument(&ens.at(k).unwrap_err()), "turns", "at({k})");
    }
    for k in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 80.0] {
        assert_eq!(
            argument(&log_partition(&ens, &m.params::<f64>(), k).unwrap_err()),
            "turns",
            "ln Z at {k}"
        );
    }
    // without electrostatics there is no plectoneme phase: the ensemble is the straight state alone
    let mut s = Scene::default();
    s.model.terms = ["tails", "end_loop"].map(|t| TermName::try_from(t.to_string()).unwrap()).to_vec();
    let ens = ensemble(&s.setup().unwrap().model, d);
    assert!(ens.phase().is_err());
    let pt = ens.at(20.0).unwrap();
    assert_eq!((pt.p_plectoneme, pt.states.len()), (0.0, 1));
}

// ---- 9. normalization -----------------------------------------------------------------------------------------

#[test]
fn probabilities_are_normalized_and_the_neglected_weight_is_small() {
    // at 1 pN the states with many plectonemes reach zero extension from 29.5 turns (a domain error, `turns`)
    for (f, last) in [(1.0, 29.0), (3.0, 40.0), (5.0, 40.0)] {
        let m = setup(1430.0, f).model;
        let n_max = EnsembleOptions::default().max_plectonemes;
        let ens = ensemble(&m, EnsembleOptions::default());
        let mut worst_neglected = 0.0f64;
        let mut worst_cut = 0.0f64;
        for i in 0..=(2.0 * last) as usize {
            let k = 0.5 * i as f64;
            let pt = ens.at(k).unwrap_or_else(|e| panic!("{f} pN, {k} turns: {e}"));
            let total: f64 = pt.states.iter().map(|s| s.probability).sum();
            // a sum of ≤ 9 ratios a_n/Σa: a few ulp
            assert!((total - 1.0).abs() < 1e-14, "Σ P(n) = {total} at {k}");
            assert!(pt.states.iter().all(|s| s.probability >= 0.0 && s.extension_std_nm >= 0.0));
            let p: f64 = pt.states.iter().filter(|s| s.plectonemes > 0).map(|s| s.probability).sum();
            assert_eq!(pt.p_plectoneme, p);
            assert!(pt.p_plectoneme >= 0.0 && pt.p_plectoneme <= 1.0 + 1e-15);
            // ⟨n⟩ between P(n ≥ 1) and N·P(n ≥ 1)
            assert!(pt.plectonemes_mean >= pt.p_plectoneme * (1.0 - 1e-14));
            assert!(pt.plectonemes_mean <= n_max as f64 * pt.p_plectoneme * (1.0 + 1e-14));
            assert!(pt.extension_std_nm > 0.0, "σ > 0 at {k}");
            // the components are the same weights, normalized: a sum of ≤ 300 terms
            let w: f64 = pt.components.iter().map(|c| c.weight).sum();
            assert!((w - 1.0).abs() < 1e-13, "Σ component weights {w} at {k}");
            let (zmin, zmax) = pt.components.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                (a.min(c.extension_nm), b.max(c.extension_nm))
            });
            assert!(pt.extension_mean_nm >= zmin - 1e-9 && pt.extension_mean_nm <= zmax + 1e-9);
            // the count of plectonemes is cut where the N-th state carries more than e^{−40} of the largest; at 3
            // and 5 pN it never does, at 1 pN from 27 turns, where P(N = 16) ≤ 5.3e-11 (measured): below 1e-9
            if pt.truncated {
                let p_n = pt.states.iter().find(|s| s.plectonemes == n_max).map_or(0.0, |s| s.probability);
                assert!(f < 2.0 && p_n < 1e-9, "truncated at {f} pN, {k} turns with P(N) = {p_n:e}");
                worst_cut = worst_cut.max(p_n);
            }
            worst_neglected = worst_neglected.max(pt.neglected_weight);
        }
        println!("{f} pN: largest neglected weight {worst_neglected:.2e}, largest P(N) where truncated {worst_cut:.1e}");
        // the default leaves out states bounded below 1e-10 of Z each, and few of them (measured 1e-10)
        assert!(worst_neglected <= 1e-9, "neglected {worst_neglected:e}");
    }
}

// ---- defects found in src/ensemble while writing this file (fixed) -------------------------------------------

/// The grid's bound on a state it leaves out (`neglected_weight`) must bound that state's weight; near the Lp = 0
/// end at small ΔLk it does not (the peak is taken over the grid points only, while the integrand peaks at the
/// cut between them): at 7.5 and 8.5 turns (3 pN) the grid leaves out the one-plectoneme state with bounds 3.4e-12
/// and 5.3e-11 of Z while it carries 1.13e-10 and 9.8e-10 (Direct, every state integrated).
#[test]
fn the_neglected_weight_bounds_what_the_grid_leaves_out() {
    let m = default_model();
    let grid = ensemble(&m, EnsembleOptions::default());
    let direct = ensemble(&m, reference());
    for i in 0..=80 {
        let k = 0.5 * i as f64;
        let (Ok(a), Ok(b)) = (grid.at(k), direct.at(k)) else { continue };
        // what the grid lacks is at most what it reports left out, plus the quadratures' difference (1e-12)
        assert!(
            b.p_plectoneme - a.p_plectoneme <= a.neglected_weight + 1e-11,
            "{k} turns: grid P {:e} (neglected {:e}), all states integrated {:e}",
            a.p_plectoneme,
            a.neglected_weight,
            b.p_plectoneme
        );
    }
}
