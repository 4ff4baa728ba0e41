//! Fluctuating tails at fixed link (Moroz–Nelson, [`crate::model::moroz_nelson`]): L_t·f(τ), f = g + τω, which
//! includes their force work −F·extension.
use super::Term;
use crate::error::SolveError;
use crate::model::{lifted1, Model, State};
use num_dual::DualNum;

/// Fluctuating tails: L_t·(g + τω).
pub struct Tails;
impl Term for Tails {
    const NAME: &'static str = "tails";
    fn included(m: &Model) -> bool {
        m.terms.has_index(crate::model::TAILS)
    }
    fn value<D: DualNum<f64> + Copy>(m: &Model, s: &State<D>) -> Result<D, SolveError> {
        let f = m.conditions.force_pn;
        let density = lifted1(
            s.torque_pn_nm,
            |t| Ok(m.moroz_nelson.fixed_link_free_energy_per_length(D::from(f), t)?),
            |t| Ok(m.moroz_nelson.fixed_link_free_energy_per_length(f.into(), t)?),
        )?;
        Ok(s.tails_length_nm * density)
    }
}
