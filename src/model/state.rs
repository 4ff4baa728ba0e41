//! The configuration every term of G reads, in physical units, whichever construction made it.
//!
//! A molecule of length L is split into tails of length L_t (straight on average, at torque τ, holding the
//! end loop), and a plectoneme: two interwound helices of radius r and pitch angle α holding the DNA length
//! Lp (both strands) at twist moment τ_h. The end loop enters through three numbers (its bending energy,
//! extension deficit and writhe), which the construction computes (homoclinic at torque τ for the thermal
//! constructions; finite, of length L_t, for the zero-temperature glued plectoneme). A construction is a map
//! from its unknowns to this state (`crate::constructions`).
use num_dual::DualNum;
use std::f64::consts::PI;

/// The end loop's contribution to G, the extension and the link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopMeasures<D> {
    /// Bending energy ∫(Kb/2)κ² ds over the loop in pN·nm (homoclinic: the excess over the straight rod).
    pub bending_energy_pn_nm: D,
    /// Extension deficit δ in nm (length minus end-to-end extension).
    pub extension_deficit_nm: D,
    /// Writhe of the loop relative to the straight rod (Fuller).
    pub writhe: D,
}

/// The configuration G is evaluated on (nm, pN·nm, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<D> {
    /// Length of the tails L_t in nm (all the DNA outside the helices, the end loop included).
    pub tails_length_nm: D,
    /// Torque τ of the tails (and of the end loop) in pN·nm.
    pub torque_pn_nm: D,
    /// DNA length in the plectoneme Lp (both strands) in nm.
    pub plectoneme_length_nm: D,
    /// Helix radius r in nm.
    pub radius_nm: D,
    /// Pitch angle α in rad.
    pub pitch_angle_rad: D,
    /// The helices' twist moment τ_h = Kt·κ3 in pN·nm.
    pub helix_torque_pn_nm: D,
    /// The end loop, if the model has one.
    pub end_loop: Option<LoopMeasures<D>>,
}

impl<D: DualNum<f64> + Copy> State<D> {
    /// Writhe of the helices per length of DNA in them, sin 2α/(4πr) (per nm).
    pub fn helix_writhe_density(&self) -> D {
        (self.pitch_angle_rad * 2.0).sin() / (self.radius_nm * (4.0 * PI))
    }

    /// Writhe of the plectoneme, Lp·sin 2α/(4πr) = 2m·sin α.
    pub fn plectoneme_writhe(&self) -> D {
        self.plectoneme_length_nm * self.helix_writhe_density()
    }

    /// Turns per helix m = Lp·cos α/(4πr).
    pub fn plectoneme_turns(&self) -> D {
        self.plectoneme_length_nm * self.pitch_angle_rad.cos() / (self.radius_nm * (4.0 * PI))
    }

    /// The helix per unit length of DNA (Lp = 1 nm), for densities.
    pub fn per_unit_plectoneme_length(&self) -> Self {
        Self { plectoneme_length_nm: D::one(), ..*self }
    }

    /// The real part.
    pub fn re(&self) -> State<f64> {
        State {
            tails_length_nm: self.tails_length_nm.re(),
            torque_pn_nm: self.torque_pn_nm.re(),
            plectoneme_length_nm: self.plectoneme_length_nm.re(),
            radius_nm: self.radius_nm.re(),
            pitch_angle_rad: self.pitch_angle_rad.re(),
            helix_torque_pn_nm: self.helix_torque_pn_nm.re(),
            end_loop: self.end_loop.map(|l| LoopMeasures {
                bending_energy_pn_nm: l.bending_energy_pn_nm.re(),
                extension_deficit_nm: l.extension_deficit_nm.re(),
                writhe: l.writhe.re(),
            }),
        }
    }
}
