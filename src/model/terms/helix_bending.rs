//! Bending energy of the helices: Lp·Kb·κ²/2 with the helix curvature κ = cos²α/r (paper eq 30; the
//! zero-temperature glued plectoneme's (Kb/2)κ²·2L2 of eq 32).
use super::Term;
use crate::error::SolveError;
use crate::model::{Model, State};
use num_dual::DualNum;

/// Bending energy of the helices: Lp·Kb·cos⁴α/(2r²).
pub struct HelixBending;
impl Term for HelixBending {
    const NAME: &'static str = "helix_bending";
    fn included(_: &Model) -> bool {
        true
    }
    fn value<D: DualNum<f64> + Copy>(m: &Model, s: &State<D>) -> Result<D, SolveError> {
        let c2 = s.pitch_angle_rad.cos().powi(2);
        Ok(s.plectoneme_length_nm * c2 * c2 / (s.radius_nm * s.radius_nm) * (0.5 * m.dna.bend_modulus_pn_nm2))
    }
}
