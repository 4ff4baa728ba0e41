//! The hopping transition of an ensemble curve, on each side of ΔLk = 0: where P(n ≥ 1) = ½, the window
//! 0.1 < P < 0.9, the jump between the two levels there, and the two-state estimate of the window's width.
//!
//! Two-state estimate (`docs/model.md` §7): ln(P/(1 − P)) = ln(Z_p/Z_0) and ∂ln Z_s/∂ΔLk = −2π⟨τ⟩_s/kT for each
//! set of states s, so d ln(P/(1 − P))/dΔLk = 2π(⟨τ⟩_0 − ⟨τ⟩_p)/kT = 2πΔτ/kT. With Δτ constant over the window,
//! P goes from 0.1 to 0.9 over kT·ln 81/(2π·Δτ) turns.
use super::{Ensemble, EnsemblePoint};
use crate::error::SolveError;
use crate::numerics::bracketed_root;
use std::f64::consts::PI;

/// The transition on one side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Transition {
    /// ΔLk where P(n ≥ 1) = ½ (turns, with the side's sign).
    pub turns_at_half: f64,
    /// ΔLk where P(n ≥ 1) = 0.1 and 0.9 (turns, with the side's sign, in order of |ΔLk|).
    pub hopping_window_turns: [f64; 2],
    /// The window's width in turns.
    pub hopping_width_turns: f64,
    /// The two-state estimate of the width, kT·ln 81/(2π·|Δτ|) with Δτ the torque jump at P = ½, in turns.
    pub two_state_width_turns: f64,
    /// The jump at P = ½: the straight state's mean extension minus the plectonemic states' (the centres of the
    /// two levels of a trace), in nm.
    pub jump_nm: f64,
    /// The distance between the two maxima of the extension distribution at P = ½, nm (none where it has one).
    pub peak_separation_nm: Option<f64>,
    /// ⟨τ⟩ of the straight state minus that of the plectonemic states at P = ½, pN·nm (positive side's sign).
    pub torque_jump_pn_nm: f64,
    /// The straight state's mean extension at P = ½, nm.
    pub straight_extension_nm: f64,
    /// The plectonemic states' mean extension at P = ½, nm.
    pub plectonemic_extension_nm: f64,
}

/// d ln(P/(1 − P))/d|ΔLk| at a point: 2π(⟨τ⟩_0 − ⟨τ⟩_p)/θ, exact (the module's derivation).
fn logit_slope(ens: &Ensemble, pt: &EnsemblePoint) -> f64 {
    let (_, _, tau_p) = pt.plectonemic();
    let tau_0 = pt.straight().map_or(tau_p, |s| s.torque_mean_pn_nm);
    2.0 * PI * (tau_0 - tau_p) / ens.weight_temperature_pn_nm()
}

/// P(n ≥ 1) − target at |ΔLk| = k and its exact derivative in k, P(1 − P)·2π(⟨τ⟩_0 − ⟨τ⟩_p)/θ.
fn p_minus(ens: &Ensemble, k: f64, target: f64) -> Result<(f64, f64, EnsemblePoint), SolveError> {
    let pt = ens.at(k)?;
    let p = pt.p_plectoneme;
    let d = p * (1.0 - p) * logit_slope(ens, &pt);
    Ok((p - target, d, pt))
}

/// ln(P/(1 − P)), finite for P in [0, 1].
fn logit(p: f64) -> f64 {
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    (p / (1.0 - p)).ln()
}

/// A curve point for the crossings: |ΔLk|, P and d logit P/d|ΔLk|.
type Sample = (f64, f64, f64);

/// |ΔLk| where P crosses `target` between curve points lo and hi, P(lo) < target ≤ P(hi): Newton on the exact
/// dP/dΔLk, safeguarded by the bracket, from the root of the cubic Hermite interpolant of logit P through the two
/// points' values and exact slopes (logit P is nearly linear in ΔLk: on the default curve, 0.2 turns apart, the
/// start is within 5e-7 turns, 1e-6 in P, and one Newton step ends it).
fn crossing(
    ens: &Ensemble,
    (lo, p_lo, s_lo): Sample,
    (hi, p_hi, s_hi): Sample,
    target: f64,
) -> Result<(f64, EnsemblePoint), SolveError> {
    let (a, b, goal) = (logit(p_lo), logit(p_hi), logit(target));
    let linear = if b > a { ((goal - a) / (b - a)).clamp(0.0, 1.0) } else { 0.5 };
    // the Hermite cubic in x = (k − lo)/(hi − lo), slopes scaled by hi − lo; where either point has P at 0 or 1 (its
    // logit clamped, its slope 0/0 or that of a missing state) the linear start
    let (m0, m1) = (s_lo * (hi - lo), s_hi * (hi - lo));
    let cubic = |x: f64| {
        let (h00, h10, h01, h11) = (
            2.0 * x.powi(3) - 3.0 * x * x + 1.0,
            x.powi(3) - 2.0 * x * x + x,
            -2.0 * x.powi(3) + 3.0 * x * x,
            x.powi(3) - x * x,
        );
        let (d00, d10, d01, d11) = (
            6.0 * x * x - 6.0 * x,
            3.0 * x * x - 4.0 * x + 1.0,
            -6.0 * x * x + 6.0 * x,
            3.0 * x * x - 2.0 * x,
        );
        (h00 * a + h10 * m0 + h01 * b + h11 * m1 - goal, d00 * a + d10 * m0 + d01 * b + d11 * m1)
    };
    let mut x = linear;
    let interior = |p: f64| p > 1e-300 && p < 1.0 - 1e-15;
    if interior(p_lo) && interior(p_hi) && m0.is_finite() && m1.is_finite() {
        for _ in 0..20 {
            let (v, d) = cubic(x);
            // a cubic that is not increasing here (or NaN): the linear start
            if d.is_nan() || d <= 0.0 {
                x = linear;
                break;
            }
            let next = (x - v / d).clamp(0.0, 1.0);
            if (next - x).abs() < 1e-15 {
                x = next;
                break;
            }
            x = next;
        }
    }
    let start = lo + (hi - lo) * x;
    let (k, pt, _) = bracketed_root(
        |k| p_minus(ens, k, target),
        lo,
        hi,
        start.clamp(lo, hi),
        true,
        1e-12,
        1e-12 * hi.max(1.0),
        "ensemble hopping window",
    )?;
    Ok((k, pt))
}

/// The two maxima of the extension distribution at `pt`, if it has two: their distance in nm. The maxima are
/// bracketed on points spaced at most a quarter of the narrowest significant component's width over the support
/// (101 to 2001 of them; 101 at the default conditions), and each refined by Newton on dp/dz = 0 with the exact
/// d²p/dz², to |dp/dz| ≤ 1e-13·p/Δz (Δz the spacing), a few 1e-11 nm.
fn peak_separation(pt: &EnsemblePoint) -> Option<f64> {
    let (lo, hi, narrowest) = pt.support()?;
    let bins = ((hi - lo) / (0.25 * narrowest)).ceil();
    let d = pt.distribution(if bins.is_finite() { (bins as usize).clamp(101, 2001) } else { 101 });
    let refine = |w: &[(f64, f64)]| -> (f64, f64) {
        // a maximum inside the bracket: dp/dz falls through 0 across it (else a flat top at rounding: the grid's)
        let slope = |z: f64| pt.extension_density_slopes(z)[1];
        if !(slope(w[0].0) > 0.0 && slope(w[2].0) < 0.0) {
            return w[1];
        }
        let found = bracketed_root(
            |z| {
                let [p, dp, ddp] = pt.extension_density_slopes(z);
                Ok((dp, ddp, p))
            },
            w[0].0,
            w[2].0,
            w[1].0,
            false,
            1e-13 * w[1].1 / (w[2].0 - w[1].0),
            1e-12 * (w[2].0 - w[0].0),
            "extension maximum",
        );
        found.map_or(w[1], |(z, p, _)| (z, p))
    };
    let mut maxima: Vec<(f64, f64)> =
        d.windows(3).filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1).map(refine).collect();
    if maxima.len() < 2 {
        return None;
    }
    // the two highest
    maxima.sort_by(|a, b| b.1.total_cmp(&a.1));
    Some((maxima[0].0 - maxima[1].0).abs())
}

/// The transitions of an ensemble curve (its points in any order), on each side where P(n ≥ 1) rises through ½
/// between grid points, with notes where a side's window reaches past the grid.
pub fn transitions(ens: &Ensemble, points: &[EnsemblePoint]) -> (Vec<Transition>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for sign in [1.0, -1.0] {
        let mut side: Vec<Sample> = points
            .iter()
            .filter(|p| p.turns * sign > 0.0)
            .map(|p| (p.turns.abs(), p.p_plectoneme, logit_slope(ens, p)))
            .collect();
        side.sort_by(|a, b| a.0.total_cmp(&b.0));
        let bracket =
            |target: f64| side.windows(2).find(|w| w[0].1 < target && w[1].1 >= target).map(|w| (w[0], w[1]));
        let Some((lo, hi)) = bracket(0.5) else { continue };
        let found = (|| -> Result<Transition, SolveError> {
            let edge = |target: f64| -> Result<f64, SolveError> {
                match bracket(target) {
                    Some((a, b)) => Ok(crossing(ens, a, b, target)?.0),
                    None => Err(SolveError::Domain(crate::error::DomainError::new(
                        "ensemble::transitions",
                        "turns",
                        sign * 0.5 * (lo.0 + hi.0),
                        format!("a sweep that contains P(n ≥ 1) = {target} on this side"),
                    ))),
                }
            };
            // the three crossings are independent: on two threads where there are
            let (half, (k1, k9)) =
                rayon::join(|| crossing(ens, lo, hi, 0.5), || rayon::join(|| edge(0.1), || edge(0.9)));
            let ((k_half, pt), k1, k9) = (half?, k1?, k9?);
            let (_, z_p, tau_p) = pt.plectonemic();
            let s = pt.straight().copied();
            let (z_0, tau_0) = s.map_or((f64::NAN, f64::NAN), |s| (s.extension_mean_nm, s.torque_mean_pn_nm));
            let dtau = tau_0 - tau_p;
            Ok(Transition {
                turns_at_half: sign * k_half,
                hopping_window_turns: [sign * k1, sign * k9],
                hopping_width_turns: k9 - k1,
                two_state_width_turns: ens.weight_temperature_pn_nm() * 81f64.ln() / (2.0 * PI * dtau.abs()),
                jump_nm: z_0 - z_p,
                peak_separation_nm: peak_separation(&pt),
                torque_jump_pn_nm: dtau,
                straight_extension_nm: z_0,
                plectonemic_extension_nm: z_p,
            })
        })();
        match found {
            Ok(t) if t.jump_nm.is_finite() => out.push(t),
            Ok(t) => notes.push(format!(
                "the hopping window on the {} side has no straight state at P = ½ ({} turns): no jump is defined",
                if sign > 0.0 { "positive" } else { "negative" },
                crate::error::show(crate::error::round_sig(t.turns_at_half, 6))
            )),
            Err(e) => notes.push(format!(
                "the hopping window on the {} side could not be located: {}",
                if sign > 0.0 { "positive" } else { "negative" },
                crate::curve::in_words(&e)
            )),
        }
    }
    (out, notes)
}
