//! The zero-temperature free energy of the glued plectoneme, written once over dual numbers: one type per
//! term, G the sum over the terms a scene asks for (a term not asked for is not evaluated).
//!
//! Dimensionless (energies in F·λ, lengths in λ). With the end loop (b, z3) cut at s1 and helices of m turns:
//!
//! * [`LoopBending`]: (Kb/2)∫κ² over the whole loop (core and tails) = δ + (h − 1)·L̃1 (corrected eq 32);
//! * [`Twist`]: M3²·L/(2Kt) = b²·L̃/(2kt) (constant twist rate along the whole rod);
//! * [`HelixBending`]: (Kb/2)κ²·2L2 with κ = cos²α/r: (cos⁴α/r²)·L̃2;
//! * [`ForceWork`]: −F·(extension) = −(L̃1 − δ) (the helices' axis is ⟂ F, so they add no extension).
use crate::error::SolveError;
use crate::plectoneme::glued::Cut;
use num_dual::DualNum;

/// The configuration all terms read: the cut loop and the plectoneme's size (dimensionless).
#[derive(Debug, Clone, Copy)]
pub struct GluedState<D> {
    /// Loop and helix at the cut.
    pub cut: Cut<D>,
    /// Turns per helix m.
    pub turns: D,
    /// Loop length L̃1 (core + tails).
    pub loop_length: D,
    /// Total length L̃.
    pub length: f64,
    /// kt = Kt/Kb.
    pub kt: f64,
}

/// One contribution to G.
pub trait EnergyTerm {
    /// Name used in reports.
    const NAME: &'static str;
    /// The term's value (units F·λ), generic over the dual type.
    fn value<D: DualNum<f64> + Copy>(state: &GluedState<D>) -> Result<D, SolveError>;
}

/// Bending energy of the loop.
pub struct LoopBending;
impl EnergyTerm for LoopBending {
    const NAME: &'static str = "loop_bending";
    fn value<D: DualNum<f64> + Copy>(s: &GluedState<D>) -> Result<D, SolveError> {
        let lp = &s.cut.end_loop;
        Ok(lp.extension_deficit_nm() + (lp.h() - 1.0) * s.loop_length)
    }
}

/// Twist energy of the whole rod.
pub struct Twist;
impl EnergyTerm for Twist {
    const NAME: &'static str = "twist";
    fn value<D: DualNum<f64> + Copy>(s: &GluedState<D>) -> Result<D, SolveError> {
        let b = s.cut.end_loop.b();
        Ok(b * b * (s.length / (2.0 * s.kt)))
    }
}

/// Bending energy of the two helices.
pub struct HelixBending;
impl EnergyTerm for HelixBending {
    const NAME: &'static str = "helix_bending";
    fn value<D: DualNum<f64> + Copy>(s: &GluedState<D>) -> Result<D, SolveError> {
        let c = s.cut.alpha.cos();
        Ok(c * c * c * c / (s.cut.r * s.cut.r) * s.cut.helix_length(s.turns))
    }
}

/// Work of the force.
pub struct ForceWork;
impl EnergyTerm for ForceWork {
    const NAME: &'static str = "force_work";
    fn value<D: DualNum<f64> + Copy>(s: &GluedState<D>) -> Result<D, SolveError> {
        Ok(-(s.loop_length - s.cut.end_loop.extension_deficit_nm()))
    }
}

/// Which terms a scene includes (all by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Terms {
    /// [`LoopBending`]
    pub loop_bending: bool,
    /// [`Twist`]
    pub twist: bool,
    /// [`HelixBending`]
    pub helix_bending: bool,
    /// [`ForceWork`]
    pub force_work: bool,
}

impl Default for Terms {
    fn default() -> Self {
        Self { loop_bending: true, twist: true, helix_bending: true, force_work: true }
    }
}

impl Terms {
    /// G = Σ of the enabled terms (each evaluated only if enabled).
    pub fn total<D: DualNum<f64> + Copy>(&self, s: &GluedState<D>) -> Result<D, SolveError> {
        let mut g = D::zero();
        if self.loop_bending {
            g += LoopBending::value(s)?;
        }
        if self.twist {
            g += Twist::value(s)?;
        }
        if self.helix_bending {
            g += HelixBending::value(s)?;
        }
        if self.force_work {
            g += ForceWork::value(s)?;
        }
        Ok(g)
    }

    /// (name, value) of each enabled term, in units F·λ.
    pub fn contributions(&self, s: &GluedState<f64>) -> Result<Vec<(&'static str, f64)>, SolveError> {
        let mut v = Vec::new();
        if self.loop_bending {
            v.push((LoopBending::NAME, LoopBending::value(s)?));
        }
        if self.twist {
            v.push((Twist::NAME, Twist::value(s)?));
        }
        if self.helix_bending {
            v.push((HelixBending::NAME, HelixBending::value(s)?));
        }
        if self.force_work {
            v.push((ForceWork::NAME, ForceWork::value(s)?));
        }
        Ok(v)
    }
}
