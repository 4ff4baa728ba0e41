//! Constructions: each maps its own unknowns and constraints to the shared [`State`] that the terms of G read
//! ([`crate::model`]), and finds the equilibrium at a given added link by minimizing G under them.
//!
//! * [`straight`]: no plectoneme (the tails alone; the straight twisted rod at zero temperature).
//! * [`coexistence`]: tails and a plectoneme whose radius and pitch are free, at equal torque, with the end loop
//!   as nucleation cost.
//! * [`glued`]: the paper's plectoneme, the helix glued to the end loop's cut (eq 13), over the whole family
//!   of cuts (both tangency roots, through the fold), closed by the minimum of G or by the paper's closures.
//! * [`marko`]: Marko's two-phase model (PRE 2007), the cheap baseline.
use crate::model::{Model, State};
use nalgebra::SVector;
use std::f64::consts::PI;

pub mod coexistence;
pub mod glued;
pub mod marko;
pub mod straight;

/// How the plectoneme is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Construction {
    /// Helix radius and pitch free; tails and plectoneme at equal torque; the end loop as nucleation cost
    /// ([`coexistence`]).
    Coexistence,
    /// The paper's plectoneme: the helix glued to the end loop's cut (eq 13) ([`glued`]).
    Glued,
    /// No plectoneme: the straight (fluctuating) rod only ([`straight`]).
    Straight,
    /// Marko's two-phase model (PRE 2007) with plectoneme twist stiffness P ([`marko`]).
    Marko2007,
}

/// What closes the glued construction (`model.glued_closure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GluedClosure {
    /// The minimum of G over the glued family (the default).
    #[default]
    FreeEnergy,
    /// The paper's pitch-angle equation: corrected eq 25 at zero temperature, eq 24 with the thermal terms.
    Variational,
    /// The paper's balance of forces and moments at the cut (corrected eq 17; zero temperature only).
    Balance,
}

/// Serialize a named list [(name, value)] as a JSON-style map {name: value} (in its order).
pub(crate) fn named_map<S: serde::Serializer>(list: &[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeMap;
    let mut m = s.serialize_map(Some(list.len()))?;
    for (k, v) in list {
        m.serialize_entry(k, v)?;
    }
    m.end()
}

/// An equilibrium of one construction at ΔLk: its unknowns by name, the observables, every term of G, and the
/// residuals that say how well it is an equilibrium.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Equilibrium {
    /// The construction that made it.
    pub construction: Construction,
    /// For the glued construction, its closure.
    pub glued_closure: Option<GluedClosure>,
    /// Added link ΔLk (turns).
    pub turns: f64,
    /// The construction's unknowns at the solution, by name with their unit in the name.
    #[serde(serialize_with = "named_map")]
    pub unknowns: Vec<(String, f64)>,
    /// The twist moment M3 (the tails' torque) in pN·nm, with the sign of ΔLk.
    pub torque_pn_nm: f64,
    /// The torque the free energy defines, dG/dΔLk/2π, in pN·nm (from the link constraint's multiplier, or
    /// exact where the state is a closed form). It equals M3 at a Kirchhoff equilibrium; on the glued family's
    /// free-energy minimum it does not (that minimum is not a Kirchhoff equilibrium, `docs/model.md` §3).
    pub link_torque_pn_nm: f64,
    /// Extension in nm.
    pub extension_nm: f64,
    /// Helix radius r in nm (constructions with a helix).
    pub radius_nm: Option<f64>,
    /// Pitch angle α in rad (constructions with a helix).
    pub pitch_angle_rad: Option<f64>,
    /// DNA length in the plectoneme (both strands) in nm.
    pub plectoneme_length_nm: f64,
    /// Turns per helix m = Lp·cos α/(4πr).
    pub plectoneme_turns: f64,
    /// G in pN·nm.
    pub free_energy_pn_nm: f64,
    /// Each included term of G in pN·nm.
    #[serde(serialize_with = "named_map")]
    pub terms: Vec<(String, f64)>,
    /// d(extension)/d(turns) in nm/turn (exact: implicit differentiation).
    pub slope_nm_per_turn: f64,
    /// Scaled KKT residual of the minimization (0 for closed forms).
    pub kkt_residual: f64,
    /// ‖c‖∞ of the constraints.
    pub constraint_residual: f64,
    /// Smallest eigenvalue of the reduced Hessian of the Lagrangian (> 0: a minimum), where a minimizer ran.
    pub reduced_hessian_min_eigenvalue: Option<f64>,
    /// Euler–Lagrange residuals by name: ∂(G − 2πτ·ΔLk)/∂q over the physical unknowns q at the state's torque τ,
    /// from G by num-dual, each relative to the larger of its two parts (coexistence; empty for the glued
    /// construction, whose stationarity under its constraints is the KKT residual, and for closed forms).
    #[serde(serialize_with = "named_map")]
    pub euler_lagrange: Vec<(String, f64)>,
    /// The construction's other equations at the state, by name, each ≈ 0 (for the glued construction the
    /// tangency eq 13, the loop's ends eq 18b and the closure that made it).
    #[serde(serialize_with = "named_map")]
    pub closure_residuals: Vec<(String, f64)>,
    /// The paper's glued closures (eq 25, or eq 24 with thermal terms; eq 17) evaluated at the state, whichever
    /// made it: diagnostics, not equations of the state (only its own closure vanishes; at the minimum of G
    /// neither does).
    #[serde(serialize_with = "named_map")]
    pub paper_closures: Vec<(String, f64)>,
    /// Iterations of the solver.
    pub iterations: u64,
    /// Why the solver stopped (argmin's termination reason, or the closed form's).
    pub termination: String,
    /// The construction's scaled unknowns (a warm start for a nearby ΔLk, [`crate::solve::Start::Warm`]).
    pub x: Vec<f64>,
}

impl Equilibrium {
    /// A state's observables, terms and G at ΔLk = `turns` (the state solved at |ΔLk|; the signs of the torques
    /// and of the slope restored here). The solver's fields are to be filled in by the construction.
    pub(crate) fn observe(
        model: &Model,
        construction: Construction,
        turns: f64,
        s: &State<f64>,
        helix: bool,
    ) -> Result<Self, crate::error::SolveError> {
        let terms = model.contributions(s)?;
        let sign = turns.signum();
        Ok(Self {
            torque_pn_nm: sign * s.torque_pn_nm,
            extension_nm: model.extension(s)?,
            radius_nm: helix.then_some(s.radius_nm),
            pitch_angle_rad: helix.then_some(s.pitch_angle_rad),
            plectoneme_length_nm: if helix { s.plectoneme_length_nm } else { 0.0 },
            plectoneme_turns: if helix { s.plectoneme_turns() } else { 0.0 },
            free_energy_pn_nm: terms.iter().map(|t| t.1).sum(),
            terms: terms.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            ..Self::blank(construction, turns)
        })
    }

    /// An equilibrium of `construction` at `turns` with nothing filled in yet: no helix, the numbers NaN (to be
    /// set by the caller), no residuals.
    pub(crate) fn blank(construction: Construction, turns: f64) -> Self {
        Self {
            construction,
            glued_closure: None,
            turns,
            unknowns: Vec::new(),
            torque_pn_nm: f64::NAN,
            link_torque_pn_nm: f64::NAN,
            extension_nm: f64::NAN,
            radius_nm: None,
            pitch_angle_rad: None,
            plectoneme_length_nm: 0.0,
            plectoneme_turns: 0.0,
            free_energy_pn_nm: f64::NAN,
            terms: Vec::new(),
            slope_nm_per_turn: f64::NAN,
            kkt_residual: 0.0,
            constraint_residual: 0.0,
            reduced_hessian_min_eigenvalue: None,
            euler_lagrange: Vec::new(),
            closure_residuals: Vec::new(),
            paper_closures: Vec::new(),
            iterations: 0,
            termination: String::new(),
            x: Vec::new(),
        }
    }
}

/// |ΔLk| for a construction's solver, which needs a finite ΔLk ≠ 0 (`function` names it in the error).
pub(crate) fn nonzero_turns(function: &'static str, turns: f64) -> Result<f64, crate::error::SolveError> {
    if turns.is_finite() && turns != 0.0 {
        Ok(turns.abs())
    } else {
        Err(crate::error::SolveError::Domain(crate::error::DomainError::new(
            function,
            "turns",
            turns,
            "finite, ≠ 0",
        )))
    }
}

impl Equilibrium {
    /// A plectonemic state must have a positive extension: tails shorter than the end loop's extension deficit
    /// are outside the branch (a typed error naming `function` and the turn).
    pub(crate) fn with_positive_extension(
        self,
        function: &'static str,
    ) -> Result<Self, crate::error::SolveError> {
        if self.extension_nm > 0.0 {
            Ok(self)
        } else {
            Err(crate::error::SolveError::Domain(crate::error::DomainError::new(
                function,
                "turns",
                self.turns,
                "|ΔLk| leaving tails longer than the end loop's extension deficit (a positive extension)",
            )))
        }
    }
}

/// The Euler–Lagrange residuals of a state from the gradients of G and of the link in any coordinates x that map
/// to the physical unknowns q one by one (q_i a function of x_i alone, as the constructions' scalings are), from G
/// by num-dual (the minimizer's exact derivatives at the solution): r_i = (∂G/∂q_i − 2πτ·∂ΔLk/∂q_i)/max(|∂G/∂q_i|,
/// |2πτ·∂ΔLk/∂q_i|) at the state's torque τ (the multiplier of the link constraint is 2πτ at a Kirchhoff
/// equilibrium: the torque is conjugate to the link). The ratio does not depend on the coordinates, so ∂/∂x_i
/// gives the same r_i as ∂/∂q_i.
pub(crate) fn euler_lagrange<const N: usize>(
    dg_dx: &SVector<f64, N>,
    dlink_dx: &SVector<f64, N>,
    tau: f64,
    names: [&str; N],
) -> Vec<(String, f64)> {
    (0..N)
        .map(|i| {
            let a = dg_dx[i];
            let b = 2.0 * PI * tau * dlink_dx[i];
            (names[i].to_string(), (a - b) / a.abs().max(b.abs()).max(f64::MIN_POSITIVE))
        })
        .collect()
}
