//! Marko's two-phase model (J. F. Marko, Phys. Rev. E 76, 021926 (2007)) as a cheap baseline: a stretched
//! phase (here the same tails free energy as the thermal model, [`Model::tails_gibbs`]) coexisting with
//! a plectoneme phase of zero extension whose free energy per length is kT·P·ω²/2 (P the plectoneme's twist
//! stiffness, a length; Marko fits P ≈ 24 nm near physiological salt).
//!
//! At fixed torque τ the phases' Gibbs energies per length are g(τ) and −τ²/(2kT·P); they are equal at the
//! plateau torque τ*. Between ΔLk_s = L·ω_s/2π and ΔLk_p = L·ω_p/2π (ω_s = ω_tails(τ*), ω_p = τ*/(kT·P)) a
//! fraction x = (2πΔLk/L − ω_s)/(ω_p − ω_s) is plectoneme, the extension is (1 − x)·L·ζ(τ*), and the slope
//! −2π·ζ(τ*)/(ω_p − ω_s) is independent of L and of ΔLk.
use crate::error::{DomainError, SolveError};
use crate::model::Model;
use crate::numerics::bracketed_root;
use num_dual::first_derivative;
use std::f64::consts::PI;

/// Accepted range of Marko's plectoneme twist stiffness P, in nm (physical values are 10–100 nm; outside this
/// range the plectoneme phase's link density overflows or vanishes).
pub const PLECTONEME_TWIST_RANGE_NM: (f64, f64) = (1e-3, 1e5);

/// The plateau of the two-phase model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MarkoPlateau {
    /// τ* in pN·nm.
    pub torque_pn_nm: f64,
    /// Link density of the stretched phase ω_s in rad/nm.
    pub stretched_link_density: f64,
    /// Link density of the plectoneme phase ω_p in rad/nm.
    pub plectoneme_link_density: f64,
    /// Extension per length ζ(τ*) of the stretched phase.
    pub extension_per_length: f64,
    /// Slope d(extension)/d(turns) in nm/turn on the plateau.
    pub slope_nm_per_turn: f64,
}

/// A state of the two-phase model at ΔLk on the plateau.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MarkoState {
    /// ΔLk in turns.
    pub turns: f64,
    /// Plectoneme fraction x.
    pub plectoneme_fraction: f64,
    /// Torque in pN·nm (sign of ΔLk).
    pub torque_pn_nm: f64,
    /// Extension in nm.
    pub extension_nm: f64,
    /// G in pN·nm: the sum of the next two.
    pub free_energy_pn_nm: f64,
    /// The stretched phase's part of G, (1 − x)·L·f(τ), in pN·nm.
    pub tails_free_energy_pn_nm: f64,
    /// The plectoneme phase's part of G, x·L·kT·P·ω_p²/2, in pN·nm.
    pub plectoneme_free_energy_pn_nm: f64,
    /// Slope in nm/turn.
    pub slope_nm_per_turn: f64,
}

/// Solve g(τ) + τ²/(2kT·P) = 0 on (0, τ_max) by bracketed Newton (exact derivative dg/dτ = −ω). No root below
/// the tails' maximum torque is a typed error.
pub fn plateau(sc: &Model, plectoneme_twist_nm: f64) -> Result<MarkoPlateau, SolveError> {
    if !(PLECTONEME_TWIST_RANGE_NM.0..=PLECTONEME_TWIST_RANGE_NM.1).contains(&plectoneme_twist_nm) {
        return Err(SolveError::Domain(DomainError::new(
            "marko::plateau",
            "plectoneme_twist_nm",
            plectoneme_twist_nm,
            "[1e-3, 1e5] nm",
        )));
    }
    let kp = sc.derived.thermal_energy_pn_nm * plectoneme_twist_nm; // kT·P in pN·nm²
    let d = |t: f64| first_derivative(|v| Ok::<_, SolveError>(sc.tails_gibbs(v)? + v * v / (2.0 * kp)), t);
    let tmax = sc.max_torque_pn_nm() * (1.0 - 1e-12);
    if d(tmax)?.0 <= 0.0 {
        return Err(SolveError::Domain(DomainError::new(
            "marko::plateau",
            "plectoneme_twist_nm",
            plectoneme_twist_nm,
            "small enough that the plectoneme phase wins below the tails' maximum torque",
        )));
    }
    let (t, _, _) = bracketed_root(
        |t| {
            let (v, dv) = d(t)?;
            Ok((v, dv, ()))
        },
        0.0,
        tmax,
        0.5 * tmax,
        true,
        1e-15 * sc.conditions.force_pn,
        1e-15 * tmax,
        "Marko plateau torque",
    )?;
    let ws = sc.tails_link_density(t)?;
    let wp = t / kp;
    let z = sc.tails_extension(t)?;
    Ok(MarkoPlateau {
        torque_pn_nm: t,
        stretched_link_density: ws,
        plectoneme_link_density: wp,
        extension_per_length: z,
        slope_nm_per_turn: -2.0 * PI * z / (wp - ws),
    })
}

/// The two-phase state at ΔLk, inside the plateau (ΔLk_s < |ΔLk| < ΔLk_p); outside, a typed error.
pub fn state(
    sc: &Model,
    p: &MarkoPlateau,
    plectoneme_twist_nm: f64,
    turns: f64,
) -> Result<MarkoState, SolveError> {
    let l = sc.dna.length_nm;
    let w = 2.0 * PI * turns.abs() / l;
    let x = (w - p.stretched_link_density) / (p.plectoneme_link_density - p.stretched_link_density);
    if !(x > 0.0 && x < 1.0) {
        return Err(SolveError::Domain(DomainError::new(
            "marko::state",
            "turns",
            turns,
            "|ΔLk| between L·ω_s/2π and L·ω_p/2π (the two-phase plateau)",
        )));
    }
    let kp = sc.derived.thermal_energy_pn_nm * plectoneme_twist_nm;
    let t = p.torque_pn_nm;
    let (g_tails, g_plectoneme) =
        ((1.0 - x) * l * sc.tails_free_energy(t)?, x * l * kp * p.plectoneme_link_density.powi(2) / 2.0);
    let sign = turns.signum();
    Ok(MarkoState {
        turns,
        plectoneme_fraction: x,
        torque_pn_nm: sign * t,
        extension_nm: (1.0 - x) * l * p.extension_per_length,
        free_energy_pn_nm: g_tails + g_plectoneme,
        tails_free_energy_pn_nm: g_tails,
        plectoneme_free_energy_pn_nm: g_plectoneme,
        slope_nm_per_turn: sign * p.slope_nm_per_turn,
    })
}
