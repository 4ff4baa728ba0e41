//! The thermal ensemble at fixed force and added link (derivation: `docs/model.md` §7): the partition function
//! over the straight state and the states with n = 1…N plectonemes, all on the one free energy of the
//! coexistence construction ([`crate::model`]).
//!
//! Z(F, ΔLk) = e^{−G_0/kT} + Σ_{n≥1} ∫_0^L dLp Ω_n(Lp) e^{−G_n(Lp)/kT}, where G_0 is the straight state's G and
//! G_n(Lp) the G of n plectonemes holding the DNA length Lp (in all), with n end loops, the tails (length L − Lp)
//! and the helix at one torque τ fixed by the link (the fast variables τ, r, α at their saddle point). The
//! measure Ω_n(Lp) = ((L − Lp)/ℓ)ⁿ/n! · (Lp/ℓ)^{n−1}/(n − 1)! / ℓ counts the plectonemes' ordered positions along
//! the tails and the ways to share Lp among them, in units of the length ℓ
//! ([`EnsembleOptions::measure_length_nm`]); without the position entropy it is (Lp/ℓ)^{n−1}/(n − 1)!/ℓ.
//!
//! The integral over Lp is taken in the torque: at fixed n and ΔLk the link is linear in Lp, so
//! Lp(τ) = (2πΔLk − L·ω(τ) − 2πn·W_loop(τ))/(ω_h(τ) − ω(τ)) with |dLp/dτ| = C/(ω_h − ω), C = 2π·∂link/∂τ at
//! fixed Lp, and no root is solved per node. The integrand is a near-Gaussian in τ around the coexistence
//! torque τ* (where dG_n/dLp = g_h − g = 0) of width √(kT/C); a 32-point Gauss–Legendre rule over the window
//! where it is within e^{−30} of its peak takes it to ~1e-12 (`docs/model.md` §7, with the measured error).
use crate::constructions::coexistence::{self, CoexistencePhase};
use crate::constructions::straight;
use crate::error::{DomainError, ParameterError, SolveError};
use crate::model::{EndLoop, Model, Params, State, Term};
use crate::numerics::bracketed_root;
use crate::numerics::quadrature::{gauss_legendre_32, gauss_legendre_for_widths};
use num_dual::{Dual, Dual64, DualNum};
use rayon::prelude::*;
use std::f64::consts::PI;

pub mod helix_table;
pub mod sweep;
pub mod transition;
pub use helix_table::HelixTable;
pub use sweep::EnsembleCurve;
pub use transition::{transitions, Transition};

/// The log-weight below a state's peak at which the integrand is cut: e^{−30} ≈ 1e-13.
const CUT: f64 = 30.0;
/// A state whose ln Z_n is this far below the largest is negligible in f64 (e^{−40} ≈ 4e-18).
const NEGLIGIBLE: f64 = 40.0;
/// The most weight (a fraction of Z) of configurations outside the model a point may cut and still be reported.
const OUTSIDE: f64 = 1e-6;
/// The torque grid's spacing in widths σ of the narrowest integrand: the trapezoidal rule's error on a Gaussian,
/// e^{−2π²σ²/h²}, is then e^{−30.8}.
const GRID_SPACING: f64 = 1.0 / 1.25;

/// How the ensemble counts states (`[model] ensemble_*` in a scene).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct EnsembleOptions {
    /// ℓ in nm: the length in which plectoneme positions and lengths are counted. The continuum model does not
    /// fix it (it stands for the Gaussian prefactor of the loop's fluctuations, not computed); the default is
    /// one helical turn of B-DNA, 3.4 nm, the scale below which the rod model of DNA is not resolved. Each factor
    /// e in ℓ shifts ln Z_n by −2n (−n without the position entropy).
    pub measure_length_nm: f64,
    /// N: the most plectonemes counted. States with more are added while they are not negligible
    /// (ln Z_n within 40 of the largest); a point where the N-th still counts says so
    /// ([`EnsemblePoint::truncated`]).
    pub max_plectonemes: usize,
    /// Whether the plectonemes' positions along the tails are counted (the factor ((L − Lp)/ℓ)ⁿ/n!).
    pub position_entropy: bool,
    /// θ/kT: the temperature of the Boltzmann weights relative to the model's kT. 1 is the physical ensemble;
    /// θ → 0 with G fixed is the sharp limit (Z → e^{−min G/θ}), used to check the ensemble against the sharp
    /// transition.
    pub weight_temperature: f64,
    /// How the integral over plectoneme lengths is taken.
    pub quadrature: Quadrature,
    /// A state whose weight is bounded below this fraction of Z before it is integrated is left out, and the
    /// bounds of those left out are summed in [`EnsemblePoint::neglected_weight`] (default 1e-10: curls at small
    /// ΔLk, states far from their branch). 0 integrates every state down to e^{−40} of the largest.
    pub neglect_weight: f64,
}

/// How each state's integral over plectoneme lengths is taken (`[model] ensemble_quadrature`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Quadrature {
    /// The default: the per-torque quantities (tails, loop, helix) computed once per model on a uniform torque
    /// grid of spacing the narrowest integrand's width over 1.25, shared by every ΔLk and n; the trapezoidal rule on
    /// it (its error falls as e^{−2π²σ²/h²}, below e^{−30} here), and where a state is cut by Lp = 0 or Lp = L
    /// with weight, a Gauss–Legendre rule over the cut window (its order set by the window's width,
    /// [`gauss_legendre_for_widths`]) with the quantities interpolated (degree 7) from the grid. Against 96-point
    /// rules on the model: 3e-12 in P at 3 pN, 4e-10 at 1 pN (`docs/model.md` §7).
    #[default]
    Grid,
    /// The reference: the 32-point Gauss–Legendre rule over each state's window with the model evaluated at every
    /// node (6–8 × slower for a curve; with every state integrated the two agree to 3e-12 in P at 3 pN,
    /// `tests/ensemble.rs`).
    Direct,
}

impl Default for EnsembleOptions {
    fn default() -> Self {
        Self {
            measure_length_nm: 3.4,
            max_plectonemes: 16,
            position_entropy: true,
            weight_temperature: 1.0,
            quadrature: Quadrature::Grid,
            neglect_weight: 1e-10,
        }
    }
}

impl EnsembleOptions {
    /// Check each option against its range for a molecule of length L (nm).
    pub fn validate(&self, length_nm: f64) -> Result<(), ParameterError> {
        let l = self.measure_length_nm;
        if !(l.is_finite() && l > 0.0 && l <= length_nm) {
            return Err(ParameterError {
                field: "ensemble_length_nm",
                value: l,
                range: format!("0 < ℓ ≤ L = {} nm", crate::error::show(length_nm)).into(),
            });
        }
        if !(1..=64).contains(&self.max_plectonemes) {
            return Err(ParameterError {
                field: "ensemble_max_plectonemes",
                value: self.max_plectonemes as f64,
                range: "1 to 64 plectonemes".into(),
            });
        }
        let w = self.neglect_weight;
        if !(w.is_finite() && (0.0..=1e-6).contains(&w)) {
            return Err(ParameterError {
                field: "ensemble_neglect_weight",
                value: w,
                range: "0 ≤ w ≤ 1e-6 (a fraction of Z)".into(),
            });
        }
        let t = self.weight_temperature;
        if !(t.is_finite() && (1e-6..=1e3).contains(&t)) {
            return Err(ParameterError {
                field: "weight_temperature",
                value: t,
                range: "1e-6 ≤ θ/kT ≤ 1e3".into(),
            });
        }
        Ok(())
    }
}

/// One state n of a point: its probability and its conditional means.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StateSummary {
    /// The number of plectonemes n (0: the straight state).
    pub plectonemes: usize,
    /// P(n).
    pub probability: f64,
    /// ⟨z⟩ in the state, nm.
    pub extension_mean_nm: f64,
    /// The standard deviation of z in the state, nm (over its plectoneme lengths and the tails' fluctuations).
    pub extension_std_nm: f64,
    /// ⟨τ⟩ in the state, pN·nm (with the sign of ΔLk).
    pub torque_mean_pn_nm: f64,
    /// ⟨Lp⟩ in the state (all its plectonemes together), nm.
    pub plectoneme_length_mean_nm: f64,
    /// Whether the state is n curls (Lp = 0): its torque lies below the helix table, where there is no plectoneme.
    pub curls: bool,
}

/// One Gaussian of the extension distribution: a quadrature node of one state, or the straight state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Component {
    /// The number of plectonemes of its state.
    pub plectonemes: usize,
    /// Its probability (the components sum to 1).
    pub weight: f64,
    /// Its extension in nm (the mechanical extension (L − Lp)·ζ(τ) − n·δ_loop(τ)).
    pub extension_nm: f64,
    /// The tails' fluctuation about it, √(kT·∂z/∂F) at fixed Lp and ΔLk, in nm.
    pub std_nm: f64,
}

/// The ensemble at one ΔLk.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EnsemblePoint {
    /// ΔLk (turns).
    pub turns: f64,
    /// F in pN.
    pub force_pn: f64,
    /// P(n ≥ 1): the probability of at least one plectoneme.
    pub p_plectoneme: f64,
    /// ⟨z⟩ in nm.
    pub extension_mean_nm: f64,
    /// The standard deviation of z in nm: √(Var over the states + ⟨kT·∂z/∂F⟩), equal to √(kT·∂⟨z⟩/∂F).
    pub extension_std_nm: f64,
    /// ⟨τ⟩ in pN·nm, with the sign of ΔLk.
    pub torque_mean_pn_nm: f64,
    /// ⟨Lp⟩ in nm.
    pub plectoneme_length_mean_nm: f64,
    /// ⟨n⟩.
    pub plectonemes_mean: f64,
    /// Each state counted, n = 0 (when the straight state exists), 1, 2, …
    pub states: Vec<StateSummary>,
    /// ln Z (Z in units of the measure; G over θ).
    pub log_partition: f64,
    /// Whether the state with N plectonemes still carries weight (more would change the result).
    pub truncated: bool,
    /// The sum of the bounds on the relative weights of the states left out ([`EnsembleOptions::neglect_weight`]):
    /// 0 when none.
    pub neglected_weight: f64,
    /// The relative weight of the configurations cut from the integrals because they are outside the model (the
    /// tails cannot hold the loops, C ≤ 0, or the extension is not positive): at most 1e-6 (more is an error).
    pub outside_weight: f64,
    /// The extension distribution's Gaussians.
    #[serde(skip)]
    pub components: Vec<Component>,
}

impl EnsemblePoint {
    /// The probability density of the extension at z (per nm): the mixture of [`Self::components`].
    pub fn extension_density(&self, z_nm: f64) -> f64 {
        self.extension_density_slopes(z_nm)[0]
    }

    /// The density at z and its first two derivatives in z: [p (per nm), dp/dz (per nm²), d²p/dz² (per nm³)].
    pub fn extension_density_slopes(&self, z_nm: f64) -> [f64; 3] {
        // components below 1e-15 of the total do not change the density in f64
        let mut out = [0.0; 3];
        for c in self.components.iter().filter(|c| c.weight > 1e-15) {
            let s = c.std_nm.max(1e-9);
            let u = (z_nm - c.extension_nm) / s;
            let p = c.weight * (-0.5 * u * u).exp() / (s * (2.0 * PI).sqrt());
            out[0] += p;
            out[1] -= p * u / s;
            out[2] += p * (u * u - 1.0) / (s * s);
        }
        out
    }

    /// The density on `bins` points spanning every component's mean ± 4 standard deviations: (z in nm, density
    /// per nm).
    pub fn distribution(&self, bins: usize) -> Vec<(f64, f64)> {
        let Some((lo, hi, _)) = self.support() else { return Vec::new() };
        if bins < 2 {
            return Vec::new();
        }
        (0..bins)
            .map(|i| {
                let z = lo + (hi - lo) * i as f64 / (bins - 1) as f64;
                (z, self.extension_density(z))
            })
            .collect()
    }

    /// The span of the components above 1e-6 of the weight, each mean ± 4 standard deviations, and the smallest
    /// of their standard deviations (nm); `None` where there is no such span.
    pub fn support(&self) -> Option<(f64, f64, f64)> {
        let (mut lo, mut hi, mut narrowest) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        for c in self.components.iter().filter(|c| c.weight > 1e-6) {
            lo = lo.min(c.extension_nm - 4.0 * c.std_nm);
            hi = hi.max(c.extension_nm + 4.0 * c.std_nm);
            narrowest = narrowest.min(c.std_nm);
        }
        (lo.is_finite() && hi > lo).then_some((lo, hi, narrowest))
    }

    /// P(n ≥ 1) and the conditional means over the plectonemic states: (P, ⟨z⟩, ⟨τ⟩).
    pub fn plectonemic(&self) -> (f64, f64, f64) {
        let p: f64 = self.states.iter().filter(|s| s.plectonemes > 0).map(|s| s.probability).sum();
        let mean = |f: &dyn Fn(&StateSummary) -> f64| {
            self.states.iter().filter(|s| s.plectonemes > 0).map(|s| s.probability * f(s)).sum::<f64>() / p
        };
        (p, mean(&|s| s.extension_mean_nm), mean(&|s| s.torque_mean_pn_nm))
    }

    /// The straight state, if counted.
    pub fn straight(&self) -> Option<&StateSummary> {
        self.states.iter().find(|s| s.plectonemes == 0)
    }
}

/// The plectonemic phase and its helix table.
#[derive(Debug, Clone, PartialEq)]
struct Phase {
    phase: CoexistencePhase,
    table: HelixTable,
    grid: Grid,
    /// Whether the table's ends are the state's own limits: below the lowest end the helix has no minimum (there
    /// is no plectoneme), above the highest the tails reach their largest torque. An end that is not is where
    /// the table stops, and weight beyond it is estimated ([`Ensemble::beyond_edge`]).
    limits: (bool, bool),
}

/// The per-torque quantities on a uniform grid of torques over the helix table, on the nested dual whose outer
/// ε-part is ∂/∂F and inner one ∂/∂τ: computed once per model and shared by every ΔLk and n
/// ([`Quadrature::Grid`]).
#[derive(Debug, Clone, PartialEq)]
struct Grid {
    lo: f64,
    h: f64,
    /// Each grid torque's quantities as a flat row ([`row`]: 8 quantities × their 4 parts), for interpolation.
    rows: Vec<[f64; ROW]>,
    /// [`combine`] at each grid torque in its affine form.
    affine: Vec<Affine>,
}

/// [`combine`]'s (Lp, G, z) at one torque as affine functions of ΔLk = k and n, which they are (the link is
/// linear in both, and G and z are linear in Lp, n and k): each part is a + k·b + n·c, with a combine at
/// (k, n) = (0, 0) and b, c its exact derivatives in k and n (combine on a dual number in each; differences of
/// combine would lose ε·|L·g| in b, times k). Parts: Lp and z on the nested dual (re, ∂/∂F, ∂/∂τ, ∂²/∂F∂τ) and G
/// (re, ∂/∂F).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Affine {
    a: [f64; AFFINE],
    b: [f64; AFFINE],
    c: [f64; AFFINE],
}

/// The parts of [`Affine`].
const AFFINE: usize = 10;

impl Affine {
    /// The decomposition of combine at the quantities q, torque τ and molecule length L.
    fn new(q: &Local<Dual<Dual64, f64>>, t: Dual<Dual64, f64>, l: Dual<Dual64, f64>) -> Self {
        type Part = Dual<Dual64, f64>;
        let flat = |lp: Part, g: Part, z: Part| -> [f64; AFFINE] {
            [
                lp.re.re, lp.re.eps, lp.eps.re, lp.eps.eps, g.re.re, g.re.eps, z.re.re, z.re.eps, z.eps.re,
                z.eps.eps,
            ]
        };
        // combine at k = n = 0 on a dual number whose ε-part is ∂/∂k (k seeded) or ∂/∂n (n seeded)
        let lifted = Local::from_fields(q.fields().map(Dual::from_re));
        let (tt, ll) = (Dual::from_re(t), Dual::from_re(l));
        let (one, zero) = (Dual::new(Part::from(0.0), Part::from(1.0)), Dual::from_re(Part::from(0.0)));
        let (lp, g, z) = combine_count(&lifted, tt, zero, one, ll);
        let (lp_n, g_n, z_n) = combine_count(&lifted, tt, one, zero, ll);
        Self {
            a: flat(lp.re, g.re, z.re),
            b: flat(lp.eps, g.eps, z.eps),
            c: flat(lp_n.eps, g_n.eps, z_n.eps),
        }
    }

    /// The parts at (k, n).
    fn at(&self, k: f64, n: usize) -> [f64; AFFINE] {
        let nf = n as f64;
        std::array::from_fn(|i| self.a[i] + k * self.b[i] + nf * self.c[i])
    }

    /// Lp's real part at (k, n).
    fn lp(&self, k: f64, n: usize) -> f64 {
        self.a[0] + k * self.b[0] + n as f64 * self.c[0]
    }
}

/// The parts of a grid point's quantities: 8 quantities, each re, ∂/∂F, ∂/∂τ, ∂²/∂F∂τ.
const ROW: usize = 32;

/// A grid point's quantities as one flat row.
fn row(q: &Local<Dual<Dual64, f64>>) -> [f64; ROW] {
    let f = q.fields();
    std::array::from_fn(|c| {
        let e = f[c / 4];
        [e.re.re, e.re.eps, e.eps.re, e.eps.eps][c % 4]
    })
}

/// The inverse of [`row`].
fn unrow(r: &[f64; ROW]) -> Local<Dual<Dual64, f64>> {
    Local::from_fields(std::array::from_fn(|i| {
        Dual::new(Dual64::new(r[4 * i], r[4 * i + 1]), Dual64::new(r[4 * i + 2], r[4 * i + 3]))
    }))
}

/// The ensemble of one model: its coexistence phase and helix table, built once, then any ΔLk.
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    model: Model,
    options: EnsembleOptions,
    theta: f64,
    phase: Result<Phase, SolveError>,
    table_error: Option<(f64, f64)>,
}

/// One quadrature node (or the straight state's point) on any dual type D, its log-weight on W
/// ([`LogWeight`]).
#[derive(Debug, Clone, Copy)]
struct Node<D, W = D> {
    /// −G/θ + ln Ω + ln|dLp/dτ|.
    logw: W,
    /// Lp (for the straight state: the link residual L·ω/2π − ΔLk), and its τ-derivative.
    lp: D,
    lp_tau: D,
    /// The mechanical extension and its τ-derivative.
    z: D,
    z_tau: D,
    tau: D,
    /// ω_h − ω (rad/nm; 0 for the straight state).
    link_gap: D,
}

/// The type of a node's log-weight: the node's own dual type, for ln Z and its derivatives
/// ([`Ensemble::log_partition`]), or f64, for the observables, which take the partials of z and Lp at fixed τ but
/// not those of the weight ([`Ensemble::at`]).
trait LogWeight<D>: DualNum<f64> + Copy {
    /// The log-weight from its value on D.
    fn of(d: D) -> Self;
}

impl<D: DualNum<f64> + Copy> LogWeight<D> for D {
    fn of(d: D) -> D {
        d
    }
}

impl LogWeight<Dual64> for f64 {
    fn of(d: Dual64) -> f64 {
        d.re
    }
}

impl<D: Copy> Node<D> {
    /// The node with its log-weight on W.
    fn weighted<W: LogWeight<D>>(self) -> Node<D, W> {
        let Node { logw, lp, lp_tau, z, z_tau, tau, link_gap } = self;
        Node { logw: W::of(logw), lp, lp_tau, z, z_tau, tau, link_gap }
    }
}

/// The quantities of a node that depend on the torque alone (not on n or ΔLk), already combined with L: the
/// tails' L·ω, L·g and ζ, the loop's 2π·W, δ and Gibbs energy E − 2πτ·W (E = bending + F·δ), the helix's link gap
/// ω_h − ω and excess Gibbs energy per length g_h − g.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Local<E> {
    tails_link: E,
    tails_gibbs: E,
    zeta: E,
    loop_link: E,
    loop_deficit: E,
    loop_gibbs: E,
    gap: E,
    excess: E,
}

impl<E: Copy> Local<E> {
    /// The quantities in their order of declaration.
    fn fields(&self) -> [E; 8] {
        [
            self.tails_link,
            self.tails_gibbs,
            self.zeta,
            self.loop_link,
            self.loop_deficit,
            self.loop_gibbs,
            self.gap,
            self.excess,
        ]
    }

    /// The inverse of [`Self::fields`].
    fn from_fields(
        [tails_link, tails_gibbs, zeta, loop_link, loop_deficit, loop_gibbs, gap, excess]: [E; 8],
    ) -> Self {
        Local { tails_link, tails_gibbs, zeta, loop_link, loop_deficit, loop_gibbs, gap, excess }
    }
}

/// (Lp, G, z) of n plectonemes at torque τ and ΔLk = k on a molecule of length L (`docs/model.md` §7): the link
/// fixes Lp = (2πk − L·ω − 2πn·W_loop)/(ω_h − ω), and [`fixed_lp`] gives G and z at that Lp.
fn combine<E: DualNum<f64> + Copy>(q: &Local<E>, t: E, n: usize, k: E, l: E) -> (E, E, E) {
    combine_count(q, t, E::from(n as f64), k, l)
}

/// [`combine`] with the count n on E (for its derivative in n, [`Affine`]).
fn combine_count<E: DualNum<f64> + Copy>(q: &Local<E>, t: E, n: E, k: E, l: E) -> (E, E, E) {
    let lp = (k * (2.0 * PI) - q.tails_link - q.loop_link * n) / q.gap;
    let (g, z) = fixed_lp(q, t, n, k, l, lp);
    (lp, g, z)
}

/// The link of n loops and the tails with no plectoneme, less k (turns): (L·ω + 2πn·W_loop)/2π − k, whose root is
/// the straight state's torque (n = 0) or the curls'.
fn loops_link<E: DualNum<f64> + Copy>(q: &Local<E>, n: usize, k: E) -> E {
    (q.tails_link + q.loop_link * n as f64) / (2.0 * PI) - k
}

/// The model's parameters with F seeded (∂/∂F), for the partials at fixed τ that the observables use.
fn force_seeded(m: &Model) -> Params<Dual64> {
    let mut p = m.params::<Dual64>();
    p.force_pn = Dual64::from(m.conditions.force_pn).derivative();
    p.live = true;
    p
}

/// G and z of n plectonemes of total length Lp at torque τ and ΔLk = k: G = L·g + Lp·(g_h − g) + n·(E_loop −
/// 2πτ·W_loop) + 2πτ·k (the Gibbs energies at torque τ plus the work of the link, equal to G at fixed link on the
/// constraint), z = (L − Lp)·ζ − n·δ_loop.
fn fixed_lp<E: DualNum<f64> + Copy>(q: &Local<E>, t: E, n: E, k: E, l: E, lp: E) -> (E, E) {
    let g = q.tails_gibbs + lp * q.excess + q.loop_gibbs * n + t * k * (2.0 * PI);
    let z = (l - lp) * q.zeta - q.loop_deficit * n;
    (g, z)
}

/// A state's nodes by the grid: (phase, n, k, ln_max, neglected weight) → the nodes, `None` if negligible.
type GridState<'a, D, W> =
    &'a dyn Fn(&Phase, usize, f64, f64, &mut f64) -> Result<Option<Vec<(D, Node<D, W>)>>, SolveError>;

/// The nodes of one state: (quadrature weight, node).
struct StateNodes<D, W> {
    n: usize,
    nodes: Vec<(D, Node<D, W>)>,
    /// The largest node log-weight, and each node's weight relative to it, e^{logw − best} (0 for a node cut).
    best: f64,
    relative: Vec<f64>,
}

/// Nodes with their log-weights on W.
fn weighted<D: Copy, W: LogWeight<D>>(nodes: Vec<(D, Node<D>)>) -> Vec<(D, Node<D, W>)> {
    nodes.into_iter().map(|(w, nd)| (w, nd.weighted())).collect()
}

/// Where a state's integrand is taken: [a, b] in τ, and whether each end is the state's own boundary (a: Lp = L,
/// b: Lp = 0) rather than where the integrand falls below the cut.
#[derive(Debug, Clone, Copy)]
struct Window {
    a: f64,
    b: f64,
    peak: f64,
    a_full: bool,
    b_empty: bool,
}

/// What a state's configurations occupy: a window in τ, or (below the helix table) n curls at one torque.
#[derive(Debug, Clone, Copy)]
enum Region {
    Window(Window),
    Curl(f64),
}

/// The parameters on the nested dual Dual<D>, whose ε-part carries the τ-derivative.
fn nested<D: DualNum<f64> + Copy>(p: &Params<D>) -> Params<Dual<D, f64>> {
    Params {
        bend_modulus_pn_nm2: Dual::from_re(p.bend_modulus_pn_nm2),
        twist_modulus_pn_nm2: Dual::from_re(p.twist_modulus_pn_nm2),
        force_pn: Dual::from_re(p.force_pn),
        length_nm: Dual::from_re(p.length_nm),
        entropy_coefficient: Dual::from_re(p.entropy_coefficient),
        live: true,
    }
}

/// n! for n ≤ 16, exact in f64.
const FACTORIALS: [f64; 17] = {
    let mut f = [1.0; 17];
    let mut i = 1;
    while i < 17 {
        f[i] = f[i - 1] * i as f64;
        i += 1;
    }
    f
};

/// ln of n! for the measure.
fn ln_factorial(n: usize) -> f64 {
    (2..=n).map(|k| (k as f64).ln()).sum()
}

fn absent(e: &SolveError) -> bool {
    matches!(e, SolveError::Domain(_))
}

impl Ensemble {
    /// The ensemble of `model` (coexistence construction; the end loop, the plectoneme's nucleation cost, must be
    /// included). Without a plectoneme phase (`coexistence_phase`'s typed error) the ensemble is the straight state
    /// alone. The helix table spans the coexistence torque ± 12 widths √(kT/(L·min(dω/dτ, dω_h/dτ))), within the
    /// tails' torques, and is checked against exact minima at 4 torques between its nodes.
    pub fn new(model: &Model, options: EnsembleOptions) -> Result<Self, SolveError> {
        options
            .validate(model.dna.length_nm)
            .map_err(|e| SolveError::Domain(DomainError::new("Ensemble::new", e.field, e.value, e.range)))?;
        if !EndLoop::included(model) {
            return Err(SolveError::Domain(DomainError::new(
                "Ensemble::new",
                "terms",
                0.0,
                "the end_loop term included: it is each plectoneme's nucleation cost, without which the number of \
                 plectonemes is not bounded",
            )));
        }
        let theta = model.derived.thermal_energy_pn_nm * options.weight_temperature;
        let mut table_error = None;
        let phase = match coexistence::coexistence_phase(model) {
            Ok(ph) => {
                let t = ph.torque_pn_nm;
                let tmax = model.max_torque_pn_nm();
                let (_, dw) = num_dual::first_derivative(|v| model.tails_link_density(v), t)?;
                let s = coexistence::helix_state(
                    Dual64::from(t).derivative(),
                    Dual64::from(ph.radius_nm),
                    Dual64::from(ph.pitch_angle_rad),
                );
                // the helix's own compliance at fixed (r, α) bounds its dω_h/dτ from below (1/Kt)
                let dwh = model.helix_link_density(&s).eps;
                let c = model.dna.length_nm * dw.min(dwh);
                let half = 12.0 * (theta / c).sqrt();
                // down to the lowest torque at which the helix has a minimum (below it there is no plectoneme,
                // and the states there are curls, `Self::curl_torque`), in steps of τ*/12
                let mut lo = t;
                let mut path = helix_table::HelixPath::new(&ph);
                let mut below = None;
                // a minimum from the path's extrapolation, or from a scan where that start does not converge
                let minimum = |tau: f64, start: (f64, f64)| {
                    coexistence::helix_minimum(model, tau, Some(start))
                        .or_else(|_| coexistence::helix_minimum(model, tau, None))
                };
                while lo > 0.05 * t {
                    let tau = lo - t / 12.0;
                    match minimum(tau, path.start(tau)) {
                        Ok((_, r, a)) => {
                            lo = tau;
                            path.push(tau, r, a);
                        }
                        Err(_) => {
                            below = Some(tau);
                            break;
                        }
                    }
                }
                // the helix's lowest torque, bisected to τ*·1e-3, each minimum from the last one found (warm starts
                // only: below the lowest torque the minimizer fails, and a scan there would only fail more slowly; no
                // extrapolation, which overshoots towards the fold, where (r, α) go as √(τ − τ_fold))
                if let Some(mut bad) = below {
                    while lo - bad > 1e-3 * t {
                        let mid = 0.5 * (lo + bad);
                        match coexistence::helix_minimum(model, mid, Some(path.last())) {
                            Ok((_, r, a)) => {
                                lo = mid;
                                path.push(mid, r, a);
                            }
                            Err(_) => bad = mid,
                        }
                    }
                }
                // the table stops τ*/20 above that torque: the helix's compliance dω_h/dτ diverges at it (a
                // saddle-node of the minimum), where no polynomial interpolates; the plectonemic states end there
                let limited = below.is_some();
                // the fold lies in (bad, lo]: lo, the lowest torque with a minimum, stands for it
                let fold = lo;
                let mut lo = if limited { lo + t / 20.0 } else { lo.max(0.05 * t) };
                let hi = (t + half).min(tmax * (1.0 - 1e-6));
                let limits = (limited, hi == tmax * (1.0 - 1e-6));
                // a torque at which the helix has no minimum: the table is narrowed towards τ* until it has
                let fold = limited.then_some(fold);
                let table = |lo: f64| match fold {
                    Some(f) => HelixTable::with_fold(model, &ph, lo, hi, f),
                    None => HelixTable::new(model, &ph, lo, hi),
                };
                let mut built = table(lo);
                for _ in 0..6 {
                    if built.is_ok() {
                        break;
                    }
                    lo = 0.5 * (lo + t);
                    built = table(lo);
                }
                match built {
                    Ok(table) => {
                        // the grid's spacing: the narrowest integrand's width √(θ/C) (C ≤ L·max(ω′, ω_h′)) times
                        // GRID_SPACING; the grid and the table's check are independent (two threads where there are)
                        let dwh = table.at(Dual64::from(t).derivative()).1.eps;
                        let h = (theta / (model.dna.length_nm * dw.max(dwh))).sqrt() * GRID_SPACING;
                        let (error, grid) = rayon::join(
                            || table.sampled_error(model, &ph, 4),
                            || Grid::new(model, &table, h),
                        );
                        table_error = Some(error?);
                        let grid = grid?;
                        Ok(Phase { phase: ph, table, grid, limits })
                    }
                    Err(e) => Err(e),
                }
            }
            Err(e) if absent(&e) => Err(e),
            Err(e) => return Err(e),
        };
        Ok(Self { model: *model, options, theta, phase, table_error })
    }

    /// The options.
    pub fn options(&self) -> &EnsembleOptions {
        &self.options
    }

    /// θ = kT × [`EnsembleOptions::weight_temperature`], pN·nm.
    pub fn weight_temperature_pn_nm(&self) -> f64 {
        self.theta
    }

    /// The coexistence phase, or why there is none (then every point is the straight state).
    pub fn phase(&self) -> Result<&CoexistencePhase, &SolveError> {
        self.phase.as_ref().map(|p| &p.phase)
    }

    /// The helix table's torque range (pN·nm), if there is a phase.
    pub fn table_range_pn_nm(&self) -> Option<(f64, f64)> {
        self.phase.as_ref().ok().map(|p| (p.table.lo_pn_nm, p.table.hi_pn_nm))
    }

    /// The fold of the helix's minimum below the table (pN·nm: the lowest torque at which a minimum was found, to
    /// τ*·1e-3), if the table is in u = √(τ − τ_fold) ([`HelixTable::with_fold`]).
    pub fn table_fold_pn_nm(&self) -> Option<f64> {
        self.phase.as_ref().ok().and_then(|p| p.table.fold_pn_nm)
    }

    /// The helix table's sampled error: (|Δg_h|/F, |Δω_h|/ω_h), the largest of 4 exact minima between its nodes.
    pub fn table_error(&self) -> Option<(f64, f64)> {
        self.table_error
    }

    /// ln(Ω_n(Lp)·|dLp/dτ|), the measure in the torque, on any dual type; −∞ outside 0 < Lp < L. One logarithm of
    /// the product (powers up to n = 16; beyond, a sum of logarithms, which cannot overflow).
    fn ln_measure<D: DualNum<f64> + Copy>(&self, n: usize, lp: D, l: D, jacobian: D) -> D {
        if !(lp.re() > 0.0 && lp.re() < l.re()) {
            return D::from(f64::NEG_INFINITY);
        }
        let ell = self.options.measure_length_nm;
        let nf = n as f64;
        if n <= 16 {
            // (Lp/ℓ)^{n−1}/(n − 1)! · ((L − Lp)/ℓ)^n/n! · jacobian/ℓ by repeated products
            let inv = 1.0 / ell;
            let a = lp * inv;
            let mut v = jacobian * (inv / FACTORIALS[n - 1]);
            if self.options.position_entropy {
                let b = (l - lp) * inv;
                v *= b * (1.0 / FACTORIALS[n]);
                let ab = a * b;
                for _ in 1..n {
                    v *= ab;
                }
            } else {
                for _ in 1..n {
                    v *= a;
                }
            }
            return v.ln();
        }
        let mut v = (lp / ell).ln() * (nf - 1.0) - ln_factorial(n - 1) - ell.ln() + jacobian.ln();
        if self.options.position_entropy {
            v += ((l - lp) / ell).ln() * nf - ln_factorial(n);
        }
        v
    }

    /// The per-torque quantities at τ (on the nested dual `E` whose parts the caller chose) at the parameters `p`.
    fn local<E: DualNum<f64> + Copy>(&self, ph: &Phase, p: &Params<E>, t: E) -> Result<Local<E>, SolveError> {
        Self::local_at(&self.model, &ph.table, p, t)
    }

    /// [`Self::local`] for a model and a helix table.
    fn local_at<E: DualNum<f64> + Copy>(
        m: &Model,
        table: &HelixTable,
        p: &Params<E>,
        t: E,
    ) -> Result<Local<E>, SolveError> {
        let q = Self::loops_at(m, p, t, 1)?;
        let (gh, wh) = table.at(t);
        let l = p.length_nm;
        Ok(Local { gap: wh - q.tails_link / l, excess: gh - q.tails_gibbs / l, ..q })
    }
    /// A node's log-weight (on W) and parts from its Lp and z on the nested dual (ε-part: the τ-derivative) and its G.
    #[allow(clippy::too_many_arguments)]
    fn node_from<D: DualNum<f64> + Copy, W: LogWeight<D>>(
        &self,
        n: usize,
        lp: Dual<D, f64>,
        g: D,
        z: Dual<D, f64>,
        tau: D,
        link_gap: D,
        l: D,
    ) -> Node<D, W> {
        let logw = -W::of(g) / self.theta + self.ln_measure(n, W::of(lp.re), W::of(l), W::of(lp.eps).abs());
        Node { logw, lp: lp.re, lp_tau: lp.eps, z: z.re, z_tau: z.eps, tau, link_gap }
    }

    /// The node of n plectonemes at torque τ and ΔLk = k (≥ 0) at the parameters `p`, from the model's functions.
    fn node<D: DualNum<f64> + Copy>(
        &self,
        ph: &Phase,
        p: &Params<D>,
        n: usize,
        k: D,
        tau: D,
    ) -> Result<Node<D>, SolveError> {
        let pe = nested(p);
        let t = Dual::new(tau, D::one());
        let q = self.local(ph, &pe, t)?;
        let (lp, g, z) = combine(&q, t, n, Dual::from_re(k), pe.length_nm);
        Ok(self.node_from(n, lp, g.re, z, tau, q.gap.re, p.length_nm))
    }

    /// The point of n loops with no plectoneme at torque τ, the root of L·ω(τ)/2π + n·W_loop(τ) = k: the straight
    /// state (n = 0), or n curls (`docs/model.md` §7: a state whose configurations all lie below the torques at
    /// which the helix has a minimum, where Lp = 0). Its G and z are [`fixed_lp`]'s at Lp = 0; a curl is counted in
    /// its positions ((L/ℓ)ⁿ/n! with the position entropy) and one length bin ℓ each. `lp` carries the link
    /// residual, whose derivatives give the tails' fluctuation at fixed link.
    fn loops_node<D: DualNum<f64> + Copy>(
        &self,
        p: &Params<D>,
        n: usize,
        k: D,
        tau: D,
    ) -> Result<Node<D>, SolveError> {
        let m = &self.model;
        let pe = nested(p);
        let t = Dual::new(tau, D::one());
        let q = Self::loops_at(m, &pe, t, n)?;
        let kk = Dual::from_re(k);
        let (g, z) = fixed_lp(&q, t, Dual::from(n as f64), kk, pe.length_nm, Dual::from(0.0));
        let link = loops_link(&q, n, kk);
        let mut logw = -g.re / self.theta;
        if self.options.position_entropy && n > 0 {
            logw += (p.length_nm / self.options.measure_length_nm).ln() * n as f64 - ln_factorial(n);
        }
        Ok(Node { logw, lp: link.re, lp_tau: link.eps, z: z.re, z_tau: z.eps, tau, link_gap: D::zero() })
    }

    /// The per-torque quantities of the tails and (for n ≥ 1) the loops, without the helix (its fields zero).
    fn loops_at<E: DualNum<f64> + Copy>(
        m: &Model,
        p: &Params<E>,
        t: E,
        n: usize,
    ) -> Result<Local<E>, SolveError> {
        let l = p.length_nm;
        let (mut loop_link, mut loop_deficit, mut loop_gibbs) = (E::zero(), E::zero(), E::zero());
        if n > 0 {
            let lm = m.homoclinic_loop_measures_with(p, t)?.ok_or_else(|| {
                SolveError::Domain(DomainError::new(
                    "Ensemble::local",
                    "terms",
                    0.0,
                    "the end_loop term included",
                ))
            })?;
            let loop_state = State {
                tails_length_nm: E::zero(),
                torque_pn_nm: t,
                plectoneme_length_nm: E::zero(),
                radius_nm: E::one(),
                pitch_angle_rad: E::one(),
                helix_torque_pn_nm: t,
                end_loop: Some(lm),
            };
            loop_link = lm.writhe * (2.0 * PI);
            loop_deficit = lm.extension_deficit_nm;
            loop_gibbs = EndLoop::value_with(m, p, &loop_state)? - t * lm.writhe * (2.0 * PI);
        }
        Ok(Local {
            tails_link: l * m.tails_link_density_with(p, t)?,
            tails_gibbs: l * m.tails_gibbs_with(p, t)?,
            zeta: m.tails_extension_with(p, t)?,
            loop_link,
            loop_deficit,
            loop_gibbs,
            gap: E::zero(),
            excess: E::zero(),
        })
    }

    /// A root τ of `q` (on the nested dual, whose ε-part is dq/dτ) refined from its f64 value `t0` by three
    /// Newton steps on `D`: exact in the derivatives D carries (each step adds one order).
    fn refine<D: DualNum<f64> + Copy>(
        t0: f64,
        q: impl Fn(D) -> Result<Dual<D, f64>, SolveError>,
    ) -> Result<D, SolveError> {
        let mut t = D::from(t0);
        for _ in 0..3 {
            let v = q(t)?;
            t -= v.re / v.eps;
        }
        Ok(t)
    }

    /// The window of state n at ΔLk = k, in f64; `None` when the state's weight is negligible against
    /// `ln_max` (its configurations lie below the table, where the helix loses to the tails).
    fn window(
        &self,
        ph: &Phase,
        n: usize,
        k: f64,
        ln_max: f64,
        neglected: &mut f64,
    ) -> Result<Option<Region>, SolveError> {
        let p0 = self.model.params::<f64>();
        let l = self.model.dna.length_nm;
        let node = |t: f64| self.node(ph, &p0, n, k, t);
        let (lo, hi) = (ph.table.lo_pn_nm, ph.table.hi_pn_nm);
        let (at_lo, at_hi) = (node(lo)?, node(hi)?);
        if at_lo.lp <= 0.0 {
            // every torque of the table gives Lp ≤ 0: the state's configurations have τ below the table, where the
            // helix has no minimum: n curls (Lp = 0), at the torque that holds k, if one does
            return Ok(self.curl_torque(n, k, lo)?.map(Region::Curl));
        }
        if at_hi.lp >= l {
            return Err(SolveError::Domain(DomainError::new(
                "Ensemble::at",
                "turns",
                k,
                format!(
                    "ΔLk where the plectonemic states do not fill the molecule: with {n} plectoneme(s) Lp reaches L \
                     at every torque up to {} pN·nm",
                    crate::error::show(crate::error::round_sig(hi, 6))
                ),
            )));
        }
        let root = |target: f64, lo: f64, hi: f64| -> Result<f64, SolveError> {
            let (t, _, _) = bracketed_root(
                |t| {
                    let v = node(t)?;
                    Ok((v.lp - target, v.lp_tau, ()))
                },
                lo,
                hi,
                0.5 * (lo + hi),
                false,
                1e-12 * l,
                1e-15 * hi,
                "ensemble window",
            )?;
            Ok(t)
        };
        let (a, a_full) = if at_lo.lp >= l { (root(l, lo, hi)?, true) } else { (lo, false) };
        let (b, b_empty) = if at_hi.lp <= 0.0 { (root(0.0, a, hi)?, true) } else { (hi, false) };
        let eps = 1e-9 * (b - a);
        let c = ph.phase.torque_pn_nm.clamp(a + eps, b - eps);
        let nc = node(c)?;
        let compliance = -nc.lp_tau * nc.link_gap;
        let step = if compliance > 0.0 { (self.theta / compliance).sqrt() } else { (b - a) / 20.0 };
        let mut peak = nc.logw;
        let mut edge = |dir: f64, end: f64| -> Result<f64, SolveError> {
            let mut t = c;
            for j in 1..200 {
                t = if dir < 0.0 { (c - j as f64 * step).max(end) } else { (c + j as f64 * step).min(end) };
                let v = node(t)?.logw;
                peak = peak.max(v);
                if t == end || v < peak - CUT {
                    break;
                }
            }
            Ok(t)
        };
        let left = edge(-1.0, a)?;
        let right = edge(1.0, b)?;
        for (end, own, inward) in [(left, a_full, step), (right, b_empty, -step)] {
            // an end of the table that is the state's own limit is a boundary of its configurations
            let limit = (end == lo && ph.limits.0) || (end == hi && ph.limits.1);
            if (end == lo || end == hi) && !own && !limit && node(end)?.logw > peak - CUT {
                let (at_edge, inside) = (node(end)?.logw, node(end + inward)?.logw);
                self.beyond_edge(n, k, end, at_edge, inside, step, ln_max, neglected)?;
            }
        }
        Ok(Some(Region::Window(Window {
            a: left,
            b: right,
            peak,
            a_full: a_full && left == a,
            b_empty: b_empty && right == b,
        })))
    }

    /// A state whose integrand still counts at an edge of the helix table (`edge`, pN·nm; below the lowest edge the
    /// helix has no minimum, above the highest the tails approach their largest torque): the part beyond is
    /// estimated from the decay there, e^{logw_edge}/s with s the slope of logw between the edge and the node
    /// `dist` inside (the tail of a log-concave integrand). It is left out where it is below the neglected weight
    /// (and reported); else the point is outside what the table covers, a typed error with the estimate.
    #[allow(clippy::too_many_arguments)]
    fn beyond_edge(
        &self,
        n: usize,
        k: f64,
        edge: f64,
        at_edge: f64,
        inside: f64,
        dist: f64,
        ln_max: f64,
        neglected: &mut f64,
    ) -> Result<(), SolveError> {
        let slope = (inside - at_edge) / dist;
        let tail = if slope > 0.0 { at_edge - slope.ln() } else { f64::INFINITY };
        if self.neglect(tail, ln_max, neglected) {
            return Ok(());
        }
        Err(SolveError::Domain(DomainError::new(
            "Ensemble::at",
            "turns",
            k,
            format!(
                "ΔLk where the states with {n} plectoneme(s) stay within the torques at which the plectoneme's helix \
                 has a free-energy minimum (the table ends at {} pN·nm; the weight beyond it is about {} of Z): \
                 the ensemble is outside the model here",
                crate::error::show(crate::error::round_sig(edge, 4)),
                crate::error::show(crate::error::round_sig((tail - ln_max).exp(), 2))
            ),
        )))
    }

    /// Whether a state whose ln Z_n is at most `bound` may be left out: below e^{−40} of the largest (nothing to
    /// report), or below [`EnsembleOptions::neglect_weight`] of it (its bound added to `neglected`).
    fn neglect(&self, bound: f64, ln_max: f64, neglected: &mut f64) -> bool {
        if bound < ln_max - NEGLIGIBLE {
            return true;
        }
        if bound < ln_max + self.options.neglect_weight.ln() {
            *neglected += (bound - ln_max).exp();
            return true;
        }
        false
    }

    /// The torque of n curls at ΔLk = k below the torque `below`: the root of L·ω(τ)/2π + n·W_loop(τ) = k, which
    /// rises with τ where the tails hold the loops. `None` where even the smallest torque at which the homoclinic
    /// loop is defined (b = τ/√(Kb·F) ≥ 1e-6, where W_loop → 1) gives more link than k: then no configuration with n
    /// loops holds k (the tails would need a torque against the loops').
    fn curl_torque(&self, n: usize, k: f64, below: f64) -> Result<Option<f64>, SolveError> {
        let m = &self.model;
        let p = m.params::<Dual64>();
        let link = |t: f64| -> Result<(f64, f64), SolveError> {
            let v = loops_link(&Self::loops_at(m, &p, Dual64::from(t).derivative(), n)?, n, Dual64::from(k));
            Ok((v.re, v.eps))
        };
        let floor = 1e-5 * m.torque_unit_pn_nm();
        if link(floor)?.0 > 0.0 {
            return Ok(None);
        }
        let (t, _, _) = bracketed_root(
            |t| {
                let (v, d) = link(t)?;
                Ok((v, d, ()))
            },
            floor,
            below,
            0.5 * below,
            true,
            1e-13 * k.max(1.0),
            1e-15 * below,
            "ensemble curl",
        )?;
        Ok(Some(t))
    }

    /// Every state's nodes at ΔLk = k ≥ 0 at the parameters `p` (their real parts the model's). With
    /// `moving_ends`, the ends that are a state's own boundary (Lp = 0, Lp = L) and the straight state's torque
    /// carry the derivatives of D (for exact derivatives of ln Z); without, every node is fixed (for the
    /// partial derivatives at fixed τ that the observables use).
    #[allow(clippy::type_complexity)]
    fn evaluate<D: DualNum<f64> + Copy, W: LogWeight<D>>(
        &self,
        p: &Params<D>,
        k: D,
        moving_ends: bool,
        grid: Option<GridState<'_, D, W>>,
    ) -> Result<(Vec<StateNodes<D, W>>, bool, f64, f64), SolveError> {
        let m = &self.model;
        let kr = k.re();
        let mut states = Vec::new();
        let mut ln_max = f64::NEG_INFINITY;
        let mut truncated = false;
        let mut neglected = 0.0;
        let mut outside_weight = 0.0;
        match straight::state(m, kr) {
            Ok(s) => {
                let nodes = weighted::<D, W>(self.loops_nodes(p, 0, k, s.torque_pn_nm.abs(), moving_ends)?);
                ln_max = nodes[0].1.logw.re();
                states.push(StateNodes { n: 0, nodes, best: ln_max, relative: vec![1.0] });
            }
            Err(e) if absent(&e) => {}
            Err(e) => return Err(e),
        }
        if let Ok(ph) = &self.phase {
            let mut last = f64::INFINITY;
            for n in 1..=self.options.max_plectonemes {
                let found = match grid {
                    Some(state) => state(ph, n, kr, ln_max, &mut neglected)?,
                    None => {
                        self.direct_state(ph, p, n, k, ln_max, moving_ends, &mut neglected)?.map(weighted)
                    }
                };
                let Some(nodes) = found else {
                    if n > 1 {
                        break;
                    }
                    continue;
                };
                let best = nodes.iter().map(|(_, nd)| nd.logw.re()).fold(f64::NEG_INFINITY, f64::max);
                // configurations where the tails cannot hold the loops (C ≤ 0: the link's partition is a saddle, not
                // a minimum) or the extension is not positive are not states of the model: the integral is cut
                // there, their weight reported (`outside_weight`), and an error where it exceeds 1e-6 of Z
                let mut nodes = nodes;
                let ln_max_here = ln_max.max(best);
                for (wt, nd) in nodes.iter_mut() {
                    let outside = nd.link_gap.re() != 0.0 && (nd.lp_tau.re() >= 0.0 || nd.z.re() <= 0.0);
                    if !outside || !nd.logw.re().is_finite() {
                        continue;
                    }
                    let w = (nd.logw.re() + wt.re().ln() - ln_max_here).exp();
                    outside_weight += w;
                    if outside_weight > OUTSIDE {
                        return Err(SolveError::Domain(DomainError::new(
                            "Ensemble::at",
                            "turns",
                            kr,
                            format!(
                                "ΔLk where the states with {n} plectoneme(s) have tails long enough to hold their \
                                 loops and a positive extension but for at most {OUTSIDE} of Z (here {} of Z is \
                                 outside the model)",
                                crate::error::show(crate::error::round_sig(outside_weight, 2))
                            ),
                        )));
                    }
                    nd.logw = W::from(f64::NEG_INFINITY);
                }
                let best = nodes.iter().map(|(_, nd)| nd.logw.re()).fold(f64::NEG_INFINITY, f64::max);
                if best == f64::NEG_INFINITY {
                    continue;
                }
                let relative: Vec<f64> = nodes.iter().map(|(_, nd)| (nd.logw.re() - best).exp()).collect();
                let ln_zn =
                    best + nodes.iter().zip(&relative).map(|((wt, _), r)| wt.re() * r).sum::<f64>().ln();
                // a state integrated and found below the neglected weight is left out with its own weight
                if !moving_ends && self.neglect(ln_zn, ln_max, &mut neglected) {
                    if n > 1 {
                        break;
                    }
                    continue;
                }
                ln_max = ln_max.max(ln_zn);
                states.push(StateNodes { n, nodes, best, relative });
                if n == self.options.max_plectonemes && ln_zn > ln_max - NEGLIGIBLE {
                    truncated = true;
                }
                if n > 1 && ln_zn < ln_max - NEGLIGIBLE && ln_zn < last {
                    break;
                }
                last = ln_zn;
            }
        }
        if states.is_empty() {
            return Err(SolveError::Domain(DomainError::new(
                "Ensemble::at",
                "turns",
                kr,
                "ΔLk at which the model has a state (the straight state below its largest link, or a plectonemic phase)",
            )));
        }
        Ok((states, truncated, neglected, outside_weight))
    }

    /// State n by [`Quadrature::Direct`]: its window, and the 32-point Gauss–Legendre rule over it with the model
    /// evaluated at every node; `None` where the state is negligible.
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    fn direct_state<D: DualNum<f64> + Copy>(
        &self,
        ph: &Phase,
        p: &Params<D>,
        n: usize,
        k: D,
        ln_max: f64,
        moving_ends: bool,
        neglected: &mut f64,
    ) -> Result<Option<Vec<(D, Node<D>)>>, SolveError> {
        let win = match self.window(ph, n, k.re(), ln_max, neglected)? {
            None => return Ok(None),
            Some(Region::Window(w)) => w,
            Some(Region::Curl(t0)) => return self.loops_nodes(p, n, k, t0, moving_ends).map(Some),
        };
        if !moving_ends && self.neglect(win.peak + (win.b - win.a).ln(), ln_max, neglected) {
            return Ok(None);
        }
        let end = |full: bool, t0: f64| -> Result<D, SolveError> {
            if !moving_ends {
                return Ok(D::from(t0));
            }
            // the end where Lp = L (full) or Lp = 0 moves with the parameters: a root of the link's Lp − L or Lp
            Self::refine(t0, |t: D| {
                let pe = nested(p);
                let tt = Dual::new(t, D::one());
                let (lp, _, _) = combine(&self.local(ph, &pe, tt)?, tt, n, Dual::from_re(k), pe.length_nm);
                Ok(if full { lp - pe.length_nm } else { lp })
            })
        };
        let a = if win.a_full { end(true, win.a)? } else { D::from(win.a) };
        let b = if win.b_empty { end(false, win.b)? } else { D::from(win.b) };
        let half = (b - a) * 0.5;
        let mid = (b + a) * 0.5;
        let (x, w) = gauss_legendre_32();
        let mut nodes = Vec::with_capacity(x.len());
        for (xi, wi) in x.iter().zip(w) {
            nodes.push((half * *wi, self.node(ph, p, n, k, mid + half * *xi)?));
        }
        Ok(Some(nodes))
    }

    /// The one node of n loops with no plectoneme at ΔLk = k ([`Self::loops_node`]: the straight state, n = 0, or n
    /// curls), whose torque is `t0` in f64 (the straight state's, or from [`Self::curl_torque`]); with
    /// `moving_ends` the torque carries the derivatives of D.
    fn loops_nodes<D: DualNum<f64> + Copy>(
        &self,
        p: &Params<D>,
        n: usize,
        k: D,
        t0: f64,
        moving_ends: bool,
    ) -> Result<Vec<(D, Node<D>)>, SolveError> {
        let t = if moving_ends {
            Self::refine(t0, |t: D| {
                let q = Self::loops_at(&self.model, &nested(p), Dual::new(t, D::one()), n)?;
                Ok(loops_link(&q, n, Dual::from_re(k)))
            })?
        } else {
            D::from(t0)
        };
        Ok(vec![(D::one(), self.loops_node(p, n, k, t)?)])
    }

    /// The model's parameters with F seeded (∂/∂F), for the partials at fixed τ that the observables use.
    fn force_seeded(&self) -> Params<Dual64> {
        force_seeded(&self.model)
    }

    /// State n by [`Quadrature::Grid`] (F carried as the derivative the observables need); `None` where it is
    /// negligible against `ln_max`.
    #[allow(clippy::type_complexity)]
    fn grid_state(
        &self,
        ph: &Phase,
        n: usize,
        k: f64,
        ln_max: f64,
        neglected: &mut f64,
    ) -> Result<Option<Vec<(Dual64, Node<Dual64, f64>)>>, SolveError> {
        let g = &ph.grid;
        let l = self.model.dna.length_nm;
        let (kk, ll) = (Dual::from_re(Dual64::from(k)), Dual::from_re(Dual64::from(l)));
        let node = |q: &Local<Dual<Dual64, f64>>, t: f64| -> Node<Dual64, f64> {
            let tt = Dual::new(Dual64::from(t), Dual64::from(1.0));
            let (lp, gibbs, z) = combine(q, tt, n, kk, ll);
            self.node_from(n, lp, gibbs.re, z, Dual64::from(t), q.gap.re, Dual64::from(l))
        };
        // a grid torque's node from combine's affine form there
        let at = |j: usize| -> Node<Dual64, f64> {
            let p = g.affine[j].at(k, n);
            let nested = |i: usize| Dual::new(Dual64::new(p[i], p[i + 1]), Dual64::new(p[i + 2], p[i + 3]));
            let (lp, z) = (nested(0), nested(6));
            let gap = g.local(j).gap.re;
            self.node_from(n, lp, Dual64::new(p[4], p[5]), z, Dual64::from(g.tau(j)), gap, Dual64::from(l))
        };
        let last = g.last();
        // the cases the grid does not take, by [`Self::direct_state`]
        let direct = |neglected: &mut f64| -> Result<Option<Vec<(Dual64, Node<Dual64, f64>)>>, SolveError> {
            let p = self.force_seeded();
            Ok(self.direct_state(ph, &p, n, Dual64::from(k), ln_max, false, neglected)?.map(weighted))
        };
        // Lp at grid torque j (its real part alone), to locate the state's feasible grid points
        let lp = |j: usize| g.affine[j].lp(k, n);
        if lp(0) <= 0.0 {
            // every grid torque gives Lp ≤ 0: as in [`Self::window`], n curls below the table (grid torque 0 is
            // the table's lowest)
            return match self.curl_torque(n, k, ph.table.lo_pn_nm)? {
                Some(t0) => Ok(Some(weighted(self.loops_nodes(
                    &self.force_seeded(),
                    n,
                    Dual64::from(k),
                    t0,
                    false,
                )?))),
                None => Ok(None),
            };
        }
        if lp(last) >= l {
            // the states fill the molecule: [`Self::window`]'s typed error
            return direct(neglected);
        }
        // the feasible grid points 0 < Lp < L form one run (Lp falls with τ): its ends by bisection
        let first_below = |target: f64| {
            // the first j with Lp(j) < target (Lp(0) ≥ target assumed)
            let (mut lo, mut hi) = (0usize, last);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if lp(mid) < target {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi
        };
        let ja = if lp(0) >= l { first_below(l) } else { 0 };
        let jb = if lp(last) <= 0.0 { first_below(0.0) - 1 } else { last };
        if jb < ja {
            // no grid point between the two ends: a window narrower than the grid's spacing
            return direct(neglected);
        }
        let nearest = ((ph.phase.torque_pn_nm - g.lo) / g.h).round().max(0.0) as usize;
        let centre = nearest.clamp(ja, jb);
        let c = at(centre);
        // a state whose estimate from the centre (its log-weight there plus ln(√(2π)·width), with a margin of e⁵ for
        // a peak away from the centre) is below the neglected weight is not expanded; not where the centre is
        // clamped to a cut (the peak may then lie between grid torques at the cut)
        let compliance = -c.lp_tau.re * c.link_gap.re;
        if centre == nearest && centre > ja && centre < jb && compliance > 0.0 && c.logw.is_finite() {
            let estimate = c.logw + ((2.0 * PI * self.theta / compliance).sqrt()).ln() + 5.0;
            if self.neglect(estimate, ln_max, neglected) {
                return Ok(None);
            }
        }
        // the grid torques from the centre outwards while the integrand is within e^{−30} of its peak: the left
        // ones (in reverse), then the centre and the right ones
        let mut peak = c.logw;
        let mut nodes = Vec::with_capacity(2 * (CUT / 1.5) as usize);
        let mut jl = centre;
        while jl > ja {
            jl -= 1;
            let v = at(jl);
            peak = peak.max(v.logw);
            nodes.push(v);
            if v.logw < peak - CUT {
                break;
            }
        }
        nodes.reverse();
        nodes.push(c);
        let mut jr = centre;
        while jr < jb {
            jr += 1;
            let v = at(jr);
            peak = peak.max(v.logw);
            nodes.push(v);
            if v.logw < peak - CUT {
                break;
            }
        }
        // nodes[i] is grid torque jl + i
        let weight_at =
            |j: usize| if (jl..=jr).contains(&j) { nodes[j - jl].logw } else { f64::NEG_INFINITY };
        let heavy = |j: usize| weight_at(j) > peak - CUT;
        // a cut: the run ends at Lp = L (left) or Lp = 0 (right) while the integrand there still counts
        let mut left_cut = jl == ja && ja > 0 && heavy(ja);
        let mut right_cut = jr == jb && jb < last && heavy(jb);
        // the table's own edge with weight: a boundary where it is the state's limit (a cut there), else the part
        // beyond it estimated from the decay there
        let (mut left_at_limit, mut right_at_limit) = (false, false);
        if jl == 0 && ja == 0 && heavy(0) {
            if ph.limits.0 {
                (left_cut, left_at_limit) = (true, true);
            } else {
                self.beyond_edge(n, k, g.tau(0), weight_at(0), weight_at(1), g.h, ln_max, neglected)?;
            }
        }
        if jr == last && jb == last && heavy(last) {
            if ph.limits.1 {
                (right_cut, right_at_limit) = (true, true);
            } else {
                self.beyond_edge(
                    n,
                    k,
                    g.tau(last),
                    weight_at(last),
                    weight_at(last - 1),
                    g.h,
                    ln_max,
                    neglected,
                )?;
            }
        }
        if !left_cut && !right_cut {
            // a state bounded below the neglected weight is not integrated further (the peak over grid torques σ/1.25
            // apart is within e^{0.08} of the true one, and the window is ≥ 6 × the Gaussian's √(2π)σ)
            let bound = peak + ((jr - jl).max(1) as f64 * g.h).ln();
            if self.neglect(bound, ln_max, neglected) {
                return Ok(None);
            }
            // the trapezoidal rule: the ends carry e^{−30} of the peak, so their half weights do not matter
            let h = Dual64::from(g.h);
            return Ok(Some(nodes.into_iter().map(|v| (h, v)).collect()));
        }
        // a cut window: Gauss–Legendre over it, the quantities interpolated from the grid
        let interp = |t: f64| node(&g.at(t), t);
        let root = |target: f64, lo: f64, hi: f64| -> Result<f64, SolveError> {
            let (t, _, _) = bracketed_root(
                |t| {
                    let v = interp(t);
                    Ok((v.lp.re - target, v.lp_tau.re, ()))
                },
                lo,
                hi,
                0.5 * (lo + hi),
                false,
                1e-12 * l,
                1e-15 * hi,
                "ensemble cut",
            )?;
            Ok(t)
        };
        let a = match (left_cut, left_at_limit) {
            (true, true) => g.tau(0),
            (true, false) => root(l, g.tau(ja - 1), g.tau(ja))?,
            _ => g.tau(jl),
        };
        let b = match (right_cut, right_at_limit) {
            (true, true) => g.tau(last),
            (true, false) => root(0.0, g.tau(jb), g.tau(jb + 1))?,
            _ => g.tau(jr),
        }; // the window in widths of the state's integrand: its width at the centre √(θ/C), at least the narrowest
           // (h/GRID_SPACING) (against Gauss–Legendre rules of 96 points: `docs/model.md` §7)
        let narrowest = g.h / GRID_SPACING;
        let sigma =
            if compliance > 0.0 { (self.theta / compliance).sqrt().max(narrowest) } else { narrowest };
        let (x, w) = gauss_legendre_for_widths((b - a) / sigma);
        let (half, mid) = (0.5 * (b - a), 0.5 * (b + a));
        Ok(Some(x.iter().zip(w).map(|(xi, wi)| (Dual64::from(half * wi), interp(mid + half * xi))).collect()))
    }

    /// ln Z at the force F (pN), length L (nm) and ΔLk = `turns`, on any dual type: its derivatives are exact (the
    /// nodes that move with them carry them), so kT·∂ln Z/∂F is the mean extension and −(kT/2π)·∂ln Z/∂ΔLk the
    /// mean torque (`docs/model.md` §7). Kb, Kt and c_ent are the model's: the helix table is built at them and
    /// carries no derivatives in them. Every state is integrated (none is left out by `neglect_weight`).
    pub fn log_partition<D: DualNum<f64> + Copy>(
        &self,
        force_pn: D,
        length_nm: D,
        turns: D,
    ) -> Result<D, SolveError> {
        // the other parameters are the model's constants: the helix table is built at its Kb, Kt and c_ent
        let mut p = self.model.params::<D>();
        (p.force_pn, p.length_nm, p.live) = (force_pn, length_nm, true);
        let p = &p;
        let k = if turns.re() < 0.0 { -turns } else { turns };
        let (states, _, _, _) = self.evaluate::<D, D>(p, k, true, None)?;
        let top = states
            .iter()
            .flat_map(|s| s.nodes.iter().map(|(_, n)| n.logw.re()))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut sum = D::zero();
        for s in &states {
            for (wt, nd) in &s.nodes {
                if nd.logw.re().is_finite() {
                    sum += *wt * (nd.logw - top).exp();
                }
            }
        }
        Ok(sum.ln() + top)
    }

    /// The ensemble at ΔLk = `turns`: the state probabilities, the means and standard deviations, and the
    /// extension distribution. Outside the model (no state, or states that fill the molecule), a typed error.
    pub fn at(&self, turns: f64) -> Result<EnsemblePoint, SolveError> {
        if !turns.is_finite() {
            return Err(SolveError::Domain(DomainError::new("Ensemble::at", "turns", turns, "finite")));
        }
        let sign = if turns < 0.0 { -1.0 } else { 1.0 };
        let k = turns.abs();
        // F carries a derivative: the partials at fixed τ that the tails' fluctuations need
        let p = self.force_seeded();
        let grid = |ph: &Phase, n: usize, k: f64, ln_max: f64, neglected: &mut f64| {
            self.grid_state(ph, n, k, ln_max, neglected)
        };
        let fast: Option<GridState<'_, Dual64, f64>> = match self.options.quadrature {
            Quadrature::Grid => Some(&grid),
            Quadrature::Direct => None,
        };
        let (states, truncated, neglected, outside) = self.evaluate(&p, Dual64::from(k), false, fast)?;
        let top =
            states.iter().flat_map(|s| s.nodes.iter().map(|(_, n)| n.logw)).fold(f64::NEG_INFINITY, f64::max);
        let theta = self.theta;
        let mut components = Vec::with_capacity(states.iter().map(|s| s.nodes.len()).sum());
        let mut sums = Vec::with_capacity(states.len());
        for s in &states {
            // (Z_n, Σ w z, Σ w (z² + var), Σ w τ, Σ w Lp)
            let mut acc = [0.0; 5];
            let curls = s.n > 0 && s.nodes.iter().all(|(_, nd)| nd.link_gap.re == 0.0); // the nodes' weights relative to the largest of all, e^{logw − top}, from the state's own
            let scale = (s.best - top).exp();
            for ((wt, nd), r) in s.nodes.iter().zip(&s.relative) {
                if !nd.logw.is_finite() {
                    continue;
                }
                let wv = wt.re * r * scale;
                // the tails' fluctuation at fixed Lp (at fixed ΔLk for the straight state): θ·∂z/∂F there
                let var = (theta * (nd.z.eps - nd.z_tau.re * nd.lp.eps / nd.lp_tau.re)).max(0.0);
                let z = nd.z.re;
                acc[0] += wv;
                acc[1] += wv * z;
                acc[2] += wv * (z * z + var);
                acc[3] += wv * nd.tau.re;
                acc[4] += wv * if s.n == 0 { 0.0 } else { nd.lp.re };
                components.push(Component {
                    plectonemes: s.n,
                    weight: wv,
                    extension_nm: z,
                    std_nm: var.sqrt(),
                });
            }
            sums.push((s.n, acc, curls));
        }
        let z_total: f64 = sums.iter().map(|(_, a, _)| a[0]).sum();
        for c in &mut components {
            c.weight /= z_total;
        }
        let total = |i: usize| sums.iter().map(|(_, a, _)| a[i]).sum::<f64>() / z_total;
        let mean = total(1);
        let var = (total(2) - mean * mean).max(0.0);
        // a state whose weight underflows against the largest (below 1e-308 of it) has no conditional means
        let summaries: Vec<StateSummary> = sums
            .iter()
            .filter(|(_, a, _)| a[0] > 0.0)
            .map(|(n, a, curls)| {
                let zm = a[1] / a[0];
                StateSummary {
                    plectonemes: *n,
                    probability: a[0] / z_total,
                    extension_mean_nm: zm,
                    extension_std_nm: (a[2] / a[0] - zm * zm).max(0.0).sqrt(),
                    torque_mean_pn_nm: sign * a[3] / a[0],
                    plectoneme_length_mean_nm: a[4] / a[0],
                    curls: *curls,
                }
            })
            .collect();
        let point = EnsemblePoint {
            turns,
            force_pn: self.model.conditions.force_pn,
            p_plectoneme: summaries
                .iter()
                .filter(|s| s.plectonemes > 0)
                .map(|s| s.probability)
                .fold(0.0, |a, b| a + b),
            extension_mean_nm: mean,
            extension_std_nm: var.sqrt(),
            torque_mean_pn_nm: sign * total(3),
            plectoneme_length_mean_nm: total(4),
            plectonemes_mean: summaries
                .iter()
                .map(|s| s.probability * s.plectonemes as f64)
                .fold(0.0, |a, b| a + b),
            states: summaries,
            log_partition: top + z_total.ln(),
            truncated,
            neglected_weight: neglected,
            outside_weight: outside,
            components,
        };
        if !(point.extension_mean_nm.is_finite() && point.extension_std_nm.is_finite()) {
            return Err(SolveError::Domain(DomainError::new(
                "Ensemble::at",
                "turns",
                turns,
                "a state whose extension is representable in f64",
            )));
        }
        Ok(point)
    }
}

/// Points of the Lagrange interpolation between grid torques (degree 7).
const STENCIL: usize = 8;

impl Grid {
    /// The grid of spacing `h` (pN·nm) over the table, each point's quantities from `local` on the nested dual
    /// with F and τ seeded.
    fn new(m: &Model, table: &HelixTable, h: f64) -> Result<Self, SolveError> {
        let pe = nested(&force_seeded(m));
        let count = (((table.hi_pn_nm - table.lo_pn_nm) / h).floor() as usize).max(STENCIL);
        let h = (table.hi_pn_nm - table.lo_pn_nm) / count as f64;
        let points = (0..=count)
            .into_par_iter()
            .map(|j| {
                let t = Dual::new(Dual64::from(table.lo_pn_nm + h * j as f64), Dual64::from(1.0));
                let q = Ensemble::local_at(m, table, &pe, t)?;
                Ok((row(&q), Affine::new(&q, t, pe.length_nm)))
            })
            .collect::<Result<Vec<_>, SolveError>>()?;
        let (rows, affine) = points.into_iter().unzip();
        Ok(Self { lo: table.lo_pn_nm, h, rows, affine })
    }

    /// The grid's last index.
    fn last(&self) -> usize {
        self.rows.len() - 1
    }

    /// The quantities at grid torque j.
    fn local(&self, j: usize) -> Local<Dual<Dual64, f64>> {
        unrow(&self.rows[j])
    }

    /// The grid's torque j.
    fn tau(&self, j: usize) -> f64 {
        self.lo + self.h * j as f64
    }

    /// The quantities at torque τ by Lagrange interpolation on the 8 grid points around it (each part, the
    /// derivatives too).
    fn at(&self, t: f64) -> Local<Dual<Dual64, f64>> {
        let last = self.last();
        let j = ((t - self.lo) / self.h).floor().max(0.0) as usize;
        let s0 = j.saturating_sub(STENCIL / 2 - 1).min(last + 1 - STENCIL);
        let s = (t - self.tau(s0)) / self.h;
        // the Lagrange weights Π_{m≠i}(s − m)/(i − m) without a division: the products of (s − m) before and after
        // i, times the constant 1/Π_{m≠i}(i − m) = (−1)^{7−i}/(i!·(7 − i)!)
        const INVERSE: [f64; STENCIL] = [
            -1.0 / 5040.0,
            1.0 / 720.0,
            -1.0 / 240.0,
            1.0 / 144.0,
            -1.0 / 144.0,
            1.0 / 240.0,
            -1.0 / 720.0,
            1.0 / 5040.0,
        ];
        let mut before = [1.0; STENCIL];
        let mut after = [1.0; STENCIL];
        for i in 1..STENCIL {
            before[i] = before[i - 1] * (s - (i - 1) as f64);
            after[STENCIL - 1 - i] = after[STENCIL - i] * (s - (STENCIL - i) as f64);
        }
        let mut acc = [0.0; ROW];
        for (i, r) in self.rows[s0..s0 + STENCIL].iter().enumerate() {
            let wi = before[i] * after[i] * INVERSE[i];
            for (a, v) in acc.iter_mut().zip(r) {
                *a += wi * v;
            }
        }
        unrow(&acc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constructions::coexistence::BranchLine;

    fn model() -> Model {
        crate::scene::Scene::default().build().expect("the default scene builds").0.model
    }

    #[test]
    fn a_node_at_the_coexistence_torque_is_the_sharp_plectonemic_state() {
        // at τ = τ* the node's Lp, G and z are the coexistence branch's, which sums every term of G on its state
        // (`Model::total`): an independent evaluation of the same free energy (to rounding: 1e-12 of F·L)
        let m = model();
        let ens = Ensemble::new(&m, EnsembleOptions::default()).unwrap();
        let ph = ens.phase.as_ref().unwrap();
        let line = BranchLine::new(&m, &ph.phase).unwrap();
        for turns in [20.0, 25.0, 35.0] {
            let e = line.at(&m, turns, false).unwrap();
            let pe = nested(&m.params::<f64>());
            let t = Dual::new(ph.phase.torque_pn_nm, 1.0);
            let q = ens.local(ph, &pe, t).unwrap();
            let (lp, g, z) = combine(&q, t, 1, Dual::from(turns), pe.length_nm);
            let scale = m.conditions.force_pn * m.dna.length_nm;
            assert!((lp.re - e.plectoneme_length_nm).abs() < 1e-9 * m.dna.length_nm, "{turns}: Lp {}", lp.re);
            assert!(
                (g.re - e.free_energy_pn_nm).abs() < 1e-12 * scale,
                "{turns}: G {} vs {}",
                g.re,
                e.free_energy_pn_nm
            );
            assert!((z.re - e.extension_nm).abs() < 1e-9 * m.dna.length_nm, "{turns}: z {}", z.re);
            // and G is stationary in τ along the link there (dG/dτ = Δ(τ*)·dLp/dτ = 0 at coexistence)
            assert!(g.eps.abs() < 1e-8 * scale, "{turns}: dG/dτ = {}", g.eps);
        }
    }
    #[test]
    fn the_grid_affine_form_is_combine_at_any_turns_and_count() {
        // combine at (k, n) against the grid's a + k·b + n·c (b, c exact derivatives) at every grid torque: equal but
        // for rounding, a few ulps of the largest term (|Lp|, |G|, |z| up to ~1e4 in their units): measured 5.8e-16
        // of the parts' scale; a term not affine in k or n would be O(1)
        let m = model();
        let ens = Ensemble::new(&m, EnsembleOptions::default()).unwrap();
        let g = &ens.phase.as_ref().unwrap().grid;
        let l = Dual::from(m.dna.length_nm);
        let mut worst = 0.0f64;
        for (j, q) in (0..=g.last()).map(|j| (j, g.local(j))) {
            let t = Dual::new(Dual64::from(g.tau(j)), Dual64::from(1.0));
            for (k, n) in [(0.3, 1), (17.4, 2), (25.0, 5), (39.9, 16)] {
                let (lp, gibbs, z) = combine(&q, t, n, Dual::from(k), l);
                let exact = [
                    lp.re.re,
                    lp.re.eps,
                    lp.eps.re,
                    lp.eps.eps,
                    gibbs.re.re,
                    gibbs.re.eps,
                    z.re.re,
                    z.re.eps,
                    z.eps.re,
                    z.eps.eps,
                ];
                let affine = g.affine[j].at(k, n);
                let scale = exact.iter().chain(&g.affine[j].a).map(|v| v.abs()).fold(1.0, f64::max);
                for (a, e) in affine.iter().zip(&exact) {
                    worst = worst.max((a - e).abs() / scale);
                }
            }
        }
        println!("affine against combine: {worst:e} of the scale");
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn the_helix_table_matches_exact_minima_between_its_nodes() {
        // the sampled error is the table's interpolation error (exact minima to 1e-13 in ln r and α; measured 3e-15 and
        // 5e-15): g_h to 1e-13
        // of F and ω_h to 1e-12 relative (Chebyshev of degree 63 from the helix's lowest torque + τ*/20 to τ* + 12 widths)
        let ens = Ensemble::new(&model(), EnsembleOptions::default()).unwrap();
        let (dg, dw) = ens.table_error().unwrap();
        assert!(dg < 1e-13 && dw < 1e-12, "{dg:e} {dw:e}");
    }
}
