//! The thermal model: fluctuating tails, and the plectoneme as a second phase at equal torque
//! (derivation in `docs/model.md` §5).
//!
//! At fixed force F and added link ΔLk, a molecule of length L is split into fluctuating tails of length
//! L − Lp (Moroz–Nelson, parametrized by their torque τ) and a plectoneme holding the DNA length Lp in two
//! interwound helices of radius r and pitch angle α with twist rate κ3 = τ_h/Kt; one end loop (the homoclinic
//! Kirchhoff loop at torque τ) joins them and is the plectoneme's nucleation cost. All of r, α, Lp, τ, τ_h are
//! free variables of one free energy
//!
//!   G = (L − Lp)·f_tails(τ) + Lp·[Kb cos⁴α/(2r²) + τ_h²/(2Kt) + f_ent(r, α) + f_el(r, α)] + E_loop(τ),
//!
//! minimized under the link constraint
//!
//!   (L − Lp)·ω(τ)/2π + Lp·(τ_h/Kt + sin 2α/(2r))/2π + W_loop(τ) = ΔLk,
//!
//! with f_tails = g + τω the tails' free energy at fixed link (g their Gibbs energy at fixed torque, ω = −∂g/∂τ),
//! E_loop = bending energy + F·extension deficit of the loop, W_loop its writhe, and Lp·sin 2α/(4πr) the
//! plectoneme's writhe (2m·sin α with m = Lp cos α/(4πr) turns per helix). The plectoneme adds no extension.
//!
//! Stationarity (coded separately in [`euler_lagrange_residuals`] from these closed forms, not from G's
//! gradient): equal torque τ_h = τ; the radial balance ∂f_hel/∂r + τ·sin 2α/(2r²) = 0; the pitch-angle
//! equation (corrected eq 24) r·∂f_hel/∂α − τ·cos 2α = 0; and phase coexistence
//! f_hel − τ·(κ3 + sin 2α/(2r)) = g(τ) (equal Gibbs energy per length at fixed torque). The loop drops out of
//! the torque equation because dE_loop/dτ = 2πτ·dW_loop/dτ exactly.
//!
//! Negative ΔLk is the mirror image: the same state with τ and the writhe reversed.
use crate::error::{DomainError, ParameterError, SolveError};
use crate::params::{Conditions, Derived, Dna};
use crate::rod::EndLoop;
use crate::solve::{bracketed_root, minimize, ConstrainedProblem, SqpOptions, SqpReport};
use crate::special::lift::{try_lift, worth_lifting};
use crate::thermal::helix::HelixEnvironment;
use crate::thermal::MorozNelson;
use nalgebra::SVector;
use num_dual::{first_derivative, Dual2SVec64, DualNum};
use std::f64::consts::PI;

/// The DNA's hard-core radius (nm): the strands of the plectoneme cannot come closer than 2 nm, so r > 1 nm.
/// (Without it G is unbounded below: as r → 0 and α → 90° with r ∝ cos³α the bending and writhe terms go like
/// −τ²/(2Kb·cos²α), faster than the entropy and the logarithmic K0 terms can stop them.)
pub const DNA_RADIUS_NM: f64 = 1.0;

/// Which optional terms of the thermal free energy a scene includes (the helix's bending and twist, and the
/// tails' elastic energy and force work, are always in).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalTerms {
    /// Fluctuating tails (Moroz–Nelson); off: the tails are a straight twisted rod (kT → 0).
    pub tails: bool,
    /// Confinement entropy of the helices.
    pub entropy: bool,
    /// Debye–Hückel electrostatics of the helices.
    pub electrostatics: bool,
    /// The end loop (nucleation cost, extension deficit and writhe).
    pub end_loop: bool,
}

impl Default for ThermalTerms {
    fn default() -> Self {
        Self { tails: true, entropy: true, electrostatics: true, end_loop: true }
    }
}

/// A validated thermal scene: molecule, conditions, the terms it includes, and every constant they need.
#[derive(Debug, Clone, Copy)]
pub struct ThermalScene {
    /// The molecule.
    pub dna: Dna,
    /// Force, salt, temperature.
    pub conditions: Conditions,
    /// kT, λ, persistence lengths, Bjerrum and Debye lengths.
    pub derived: Derived,
    /// The optional terms included.
    pub terms: ThermalTerms,
    /// Constants of the helix's entropy and electrostatics.
    pub helix: HelixEnvironment,
    /// The tails' free energy.
    pub tails: MorozNelson,
}

impl ThermalScene {
    /// Validate and build. The effective charge ν is looked up only when electrostatics is included (its table
    /// covers 1 mM–1 M); `entropy_coefficient` (1 as printed in eq 21) must be in [0, 1e3].
    pub fn new(
        dna: Dna,
        conditions: Conditions,
        terms: ThermalTerms,
        entropy_coefficient: f64,
    ) -> Result<Self, ParameterError> {
        let derived = Derived::new(&dna, &conditions)?;
        // the thermal model's working ranges (wider than any experiment; beyond them the torque scale √(Kb·F)
        // and the link densities overflow or underflow)
        for (field, v, lo, hi, range) in [
            ("bend_modulus_pn_nm2", dna.bend_modulus_pn_nm2, 1e-3, 1e7, "[1e-3, 1e7] pN·nm²"),
            ("twist_modulus_pn_nm2", dna.twist_modulus_pn_nm2, 1e-3, 1e7, "[1e-3, 1e7] pN·nm²"),
            ("force_pn", conditions.force_pn, 1e-6, 1e4, "[1e-6, 1e4] pN"),
            ("length_nm", dna.length_nm, 1e-3, 1e9, "[1e-3, 1e9] nm"),
        ] {
            if !(lo..=hi).contains(&v) {
                return Err(ParameterError { field, value: v, range });
            }
        }
        if !(0.0..=1e3).contains(&entropy_coefficient) {
            return Err(ParameterError {
                field: "entropy_coefficient",
                value: entropy_coefficient,
                range: "[0, 1e3]",
            });
        }
        let charge = if terms.electrostatics {
            crate::thermal::effective_charge::effective_charge_per_nm(conditions.salt_molar)?
        } else {
            0.0
        };
        let helix = HelixEnvironment {
            kt_pn_nm: derived.kt_pn_nm,
            bend_persistence_nm: derived.bend_persistence_nm,
            bjerrum_nm: derived.bjerrum_nm,
            debye_nm: derived.debye_nm,
            charge_per_nm: charge,
            entropy_coefficient,
        };
        let tails = MorozNelson {
            kb_pn_nm2: dna.bend_modulus_pn_nm2,
            kt_pn_nm2: dna.twist_modulus_pn_nm2,
            kt_thermal_pn_nm: derived.kt_pn_nm,
        };
        let scene = Self { dna, conditions, derived, terms, helix, tails };
        let l_over_lambda = dna.length_nm / derived.lambda_nm;
        if !(l_over_lambda.is_normal() && l_over_lambda < 1e12) {
            return Err(ParameterError {
                field: "length_nm",
                value: dna.length_nm,
                range: "L/λ in [1e-300, 1e12] with λ = √(Kb/F)",
            });
        }
        if terms.tails && scene.max_torque_pn_nm() <= 0.0 {
            return Err(ParameterError {
                field: "force_pn",
                value: conditions.force_pn,
                range: "Kb·F > 9kT²/32 (below it the Moroz–Nelson tails are not a stretched state)",
            });
        }
        Ok(scene)
    }

    /// √(Kb·F), the torque unit, in pN·nm.
    pub fn torque_unit_pn_nm(&self) -> f64 {
        (self.dna.bend_modulus_pn_nm2 * self.conditions.force_pn).sqrt()
    }

    /// The largest torque of the straight state: the tails' 2√(Kb·F − 9kT²/32) (where their extension reaches
    /// 0, [`MorozNelson::max_torque_pn_nm`]), or 2√(Kb·F) without
    /// fluctuations, in pN·nm.
    pub fn max_torque_pn_nm(&self) -> f64 {
        if self.terms.tails {
            self.tails.max_torque_pn_nm(self.conditions.force_pn)
        } else {
            2.0 * self.torque_unit_pn_nm()
        }
    }

    /// Tails' free energy per length at fixed link f = g + τω, in pN.
    pub fn tails_free_energy<D: DualNum<f64> + Copy>(&self, tau: D) -> Result<D, DomainError> {
        let f = self.conditions.force_pn;
        if self.terms.tails {
            self.tails.fixed_link_free_energy_per_length(D::from(f), tau)
        } else {
            Ok(tau * tau / (2.0 * self.dna.twist_modulus_pn_nm2) - f)
        }
    }

    /// Tails' Gibbs energy per length at fixed torque g, in pN.
    pub fn tails_gibbs<D: DualNum<f64> + Copy>(&self, tau: D) -> Result<D, DomainError> {
        let f = self.conditions.force_pn;
        if self.terms.tails {
            self.tails.free_energy_per_length(D::from(f), tau)
        } else {
            Ok(-(tau * tau) / (2.0 * self.dna.twist_modulus_pn_nm2) - f)
        }
    }

    /// Tails' link density ω = 2π·Lk/L in rad/nm.
    pub fn tails_link_density<D: DualNum<f64> + Copy>(&self, tau: D) -> Result<D, DomainError> {
        if self.terms.tails {
            self.tails.link_density_of(D::from(self.conditions.force_pn), tau)
        } else {
            Ok(tau / self.dna.twist_modulus_pn_nm2)
        }
    }

    /// Tails' extension per length ζ.
    pub fn tails_extension<D: DualNum<f64> + Copy>(&self, tau: D) -> Result<D, DomainError> {
        if self.terms.tails {
            self.tails.extension_per_length_of(D::from(self.conditions.force_pn), tau)
        } else {
            Ok(D::one())
        }
    }

    /// The homoclinic end loop at torque τ (F and Kb of the scene).
    pub fn end_loop<D: DualNum<f64> + Copy>(&self, tau: D) -> Result<EndLoop<D>, DomainError> {
        EndLoop::homoclinic(D::from(self.conditions.force_pn), D::from(self.dna.bend_modulus_pn_nm2), tau)
    }
}

/// The configuration every term reads (dimensionful: nm, pN·nm, rad).
#[derive(Debug, Clone, Copy)]
pub struct CoexistenceState<D> {
    /// Tails' torque τ in pN·nm.
    pub torque_pn_nm: D,
    /// DNA length in the plectoneme Lp (both strands) in nm.
    pub plectoneme_length_nm: D,
    /// Helix radius r in nm.
    pub radius_nm: D,
    /// Pitch angle α in rad.
    pub pitch_angle_rad: D,
    /// The helix's twist moment τ_h = Kt·κ3 in pN·nm.
    pub helix_torque_pn_nm: D,
}

impl<D: DualNum<f64> + Copy> CoexistenceState<D> {
    /// Writhe of the plectoneme, Lp·sin 2α/(4πr) = 2m·sin α.
    pub fn plectoneme_writhe(&self) -> D {
        self.plectoneme_length_nm * (self.pitch_angle_rad * 2.0).sin() / (self.radius_nm * (4.0 * PI))
    }
}

/// A density of one scalar on any dual type: directly on small types; on large ones (the SQP's Hessian duals)
/// once on a one-variable second-order dual and lifted by the chain rule ([`crate::special`]'s `lift`), the
/// same value and derivatives at a fraction of the cost. `direct` and `small` are the same function at the two
/// types.
fn density1<D: DualNum<f64> + Copy>(
    x: D,
    direct: impl FnOnce(D) -> Result<D, SolveError>,
    small: impl FnOnce(Dual2SVec64<1>) -> Result<Dual2SVec64<1>, SolveError>,
) -> Result<D, SolveError> {
    if worth_lifting::<D, 1>() {
        Ok(try_lift([x], |[y]| Ok::<_, SolveError>([small(y)?]))?[0])
    } else {
        direct(x)
    }
}

/// [`density1`] for a density of two scalars.
fn density2<D: DualNum<f64> + Copy>(
    x: [D; 2],
    direct: impl FnOnce(D, D) -> Result<D, SolveError>,
    small: impl FnOnce(Dual2SVec64<2>, Dual2SVec64<2>) -> Result<Dual2SVec64<2>, SolveError>,
) -> Result<D, SolveError> {
    if worth_lifting::<D, 2>() {
        Ok(try_lift(x, |[a, b]| Ok::<_, SolveError>([small(a, b)?]))?[0])
    } else {
        direct(x[0], x[1])
    }
}

/// One term of the thermal free energy, in pN·nm, written once over dual numbers.
pub trait ThermalTerm {
    /// Name used in reports.
    const NAME: &'static str;
    /// The term's value in pN·nm.
    fn value<D: DualNum<f64> + Copy>(scene: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError>;
}

/// Fluctuating tails at fixed link: (L − Lp)·(g + τω) (includes their force work −F·extension).
pub struct Tails;
impl ThermalTerm for Tails {
    const NAME: &'static str = "tails";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let lt = -s.plectoneme_length_nm + sc.dna.length_nm;
        let f = sc.conditions.force_pn;
        let g = density1(
            s.torque_pn_nm,
            |t| Ok(sc.tails.fixed_link_free_energy_per_length(D::from(f), t)?),
            |t| Ok(sc.tails.fixed_link_free_energy_per_length(f.into(), t)?),
        )?;
        Ok(lt * g)
    }
}

/// Straight elastic tails (the kT → 0 limit of [`Tails`]): (L − Lp)·(τ²/(2Kt) − F).
pub struct ElasticTails;
impl ThermalTerm for ElasticTails {
    const NAME: &'static str = "elastic_tails";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let lt = -s.plectoneme_length_nm + sc.dna.length_nm;
        let t = s.torque_pn_nm;
        Ok(lt * (t * t / (2.0 * sc.dna.twist_modulus_pn_nm2) - sc.conditions.force_pn))
    }
}

/// Bending energy of the helices: Lp·Kb·cos⁴α/(2r²).
pub struct HelixBending;
impl ThermalTerm for HelixBending {
    const NAME: &'static str = "helix_bending";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let c2 = s.pitch_angle_rad.cos().powi(2);
        Ok(s.plectoneme_length_nm * c2 * c2 / (s.radius_nm * s.radius_nm)
            * (0.5 * sc.dna.bend_modulus_pn_nm2))
    }
}

/// Twist energy of the helices: Lp·τ_h²/(2Kt).
pub struct HelixTwist;
impl ThermalTerm for HelixTwist {
    const NAME: &'static str = "helix_twist";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let t = s.helix_torque_pn_nm;
        Ok(s.plectoneme_length_nm * t * t / (2.0 * sc.dna.twist_modulus_pn_nm2))
    }
}

/// Confinement entropy of the helices: Lp·f_ent(r, α).
pub struct HelixEntropy;
impl ThermalTerm for HelixEntropy {
    const NAME: &'static str = "helix_entropy";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let x = [s.radius_nm, s.pitch_angle_rad];
        Ok(s.plectoneme_length_nm
            * density2(x, |r, a| Ok(sc.helix.entropy(r, a)?), |r, a| Ok(sc.helix.entropy(r, a)?))?)
    }
}

/// Electrostatics of the helices: Lp·f_el(r, α).
pub struct HelixElectrostatics;
impl ThermalTerm for HelixElectrostatics {
    const NAME: &'static str = "helix_electrostatics";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let x = [s.radius_nm, s.pitch_angle_rad];
        Ok(s.plectoneme_length_nm
            * density2(
                x,
                |r, a| Ok(sc.helix.electrostatics(r, a)?),
                |r, a| Ok(sc.helix.electrostatics(r, a)?),
            )?)
    }
}

/// The end loop's nucleation cost: its bending energy plus the work F·δ of its extension deficit.
pub struct LoopNucleation;
impl ThermalTerm for LoopNucleation {
    const NAME: &'static str = "end_loop";
    fn value<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
        let f = sc.conditions.force_pn;
        density1(
            s.torque_pn_nm,
            |t| {
                let lp = sc.end_loop(t)?;
                Ok(lp.bending_energy_pn_nm() + lp.extension_deficit_nm() * f)
            },
            |t| {
                let lp = sc.end_loop(t)?;
                Ok(lp.bending_energy_pn_nm() + lp.extension_deficit_nm() * f)
            },
        )
    }
}

fn add<T: ThermalTerm, D: DualNum<f64> + Copy>(
    on: bool,
    sc: &ThermalScene,
    s: &CoexistenceState<D>,
    acc: &mut D,
    list: &mut Option<&mut Vec<(&'static str, f64)>>,
) -> Result<(), SolveError> {
    if on {
        let v = T::value(sc, s)?;
        *acc += v;
        if let Some(l) = list.as_mut() {
            l.push((T::NAME, v.re()));
        }
    }
    Ok(())
}

/// G = Σ of the scene's terms, in pN·nm; each term not in the scene is never evaluated. With `list`, each
/// term's value is also recorded.
pub fn free_energy<D: DualNum<f64> + Copy>(
    sc: &ThermalScene,
    s: &CoexistenceState<D>,
    mut list: Option<&mut Vec<(&'static str, f64)>>,
) -> Result<D, SolveError> {
    let t = sc.terms;
    let mut g = D::zero();
    add::<Tails, D>(t.tails, sc, s, &mut g, &mut list)?;
    add::<ElasticTails, D>(!t.tails, sc, s, &mut g, &mut list)?;
    add::<HelixBending, D>(true, sc, s, &mut g, &mut list)?;
    add::<HelixTwist, D>(true, sc, s, &mut g, &mut list)?;
    add::<HelixEntropy, D>(t.entropy, sc, s, &mut g, &mut list)?;
    add::<HelixElectrostatics, D>(t.electrostatics, sc, s, &mut g, &mut list)?;
    add::<LoopNucleation, D>(t.end_loop, sc, s, &mut g, &mut list)?;
    Ok(g)
}

/// The helix's free energy per unit length of DNA in the plectoneme, f_hel (pN): the helix terms of G
/// ([`HelixBending`], [`HelixTwist`] and, if the scene has them, [`HelixEntropy`], [`HelixElectrostatics`])
/// evaluated at Lp = 1 nm.
pub fn helix_free_energy_per_length<D: DualNum<f64> + Copy>(
    sc: &ThermalScene,
    s: &CoexistenceState<D>,
) -> Result<D, SolveError> {
    let unit = CoexistenceState { plectoneme_length_nm: D::one(), ..*s };
    let mut g = HelixBending::value(sc, &unit)? + HelixTwist::value(sc, &unit)?;
    if sc.terms.entropy {
        g += HelixEntropy::value(sc, &unit)?;
    }
    if sc.terms.electrostatics {
        g += HelixElectrostatics::value(sc, &unit)?;
    }
    Ok(g)
}

/// Total link of a state (turns): tails + helix twist + plectoneme writhe + loop writhe.
pub fn link<D: DualNum<f64> + Copy>(sc: &ThermalScene, s: &CoexistenceState<D>) -> Result<D, SolveError> {
    let lt = -s.plectoneme_length_nm + sc.dna.length_nm;
    let w = density1(s.torque_pn_nm, |t| Ok(sc.tails_link_density(t)?), |t| Ok(sc.tails_link_density(t)?))?;
    let mut lk = (lt * w + s.plectoneme_length_nm * s.helix_torque_pn_nm / sc.dna.twist_modulus_pn_nm2)
        / (2.0 * PI)
        + s.plectoneme_writhe();
    if sc.terms.end_loop {
        lk += density1(s.torque_pn_nm, |t| Ok(sc.end_loop(t)?.writhe()), |t| Ok(sc.end_loop(t)?.writhe()))?;
    }
    Ok(lk)
}

/// The extension of a plectonemic state, which must be positive: tails shorter than the end loop's extension
/// deficit are outside the branch (a typed error naming `function` and the turn).
pub fn positive_extension(
    sc: &ThermalScene,
    s: &CoexistenceState<f64>,
    function: &'static str,
    turns: f64,
) -> Result<f64, SolveError> {
    let ext = extension(sc, s)?;
    if ext > 0.0 {
        Ok(ext)
    } else {
        Err(SolveError::Domain(DomainError::new(
            function,
            "turns",
            turns,
            "|ΔLk| leaving tails longer than the end loop's extension deficit (a positive extension)",
        )))
    }
}

/// Extension (nm): the tails' (L − Lp)·ζ(τ) less the loop's deficit.
pub fn extension<D: DualNum<f64> + Copy>(
    sc: &ThermalScene,
    s: &CoexistenceState<D>,
) -> Result<D, SolveError> {
    let lt = -s.plectoneme_length_nm + sc.dna.length_nm;
    let mut z = lt * sc.tails_extension(s.torque_pn_nm)?;
    if sc.terms.end_loop {
        z -= sc.end_loop(s.torque_pn_nm)?.extension_deficit_nm();
    }
    Ok(z)
}

/// Scaled unknowns x = (τ/√(KbF), Lp/L, ln(r/λ), α, τ_h/√(KbF)), all O(1); objective G/(F·L); constraint
/// (link − ΔLk)/S with S = max(1, L/(2πλ)).
struct Problem<'a> {
    scene: &'a ThermalScene,
    turns: f64,
}

impl Problem<'_> {
    fn link_scale(&self) -> f64 {
        (self.scene.dna.length_nm / (2.0 * PI * self.scene.derived.lambda_nm)).max(1.0)
    }
    fn state<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 5>) -> CoexistenceState<D> {
        let sc = self.scene;
        let u = sc.torque_unit_pn_nm();
        CoexistenceState {
            torque_pn_nm: x[0] * u,
            plectoneme_length_nm: x[1] * sc.dna.length_nm,
            radius_nm: x[2].exp() * sc.derived.lambda_nm,
            pitch_angle_rad: x[3],
            helix_torque_pn_nm: x[4] * u,
        }
    }
    fn energy_scale(&self) -> f64 {
        self.scene.conditions.force_pn * self.scene.dna.length_nm
    }
}

impl ConstrainedProblem<5, 1> for Problem<'_> {
    fn objective<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 5>) -> Result<D, SolveError> {
        Ok(free_energy(self.scene, &self.state(x), None)? / self.energy_scale())
    }
    fn constraints<D: DualNum<f64> + Copy>(&self, x: &SVector<D, 5>) -> Result<SVector<D, 1>, SolveError> {
        Ok(SVector::from([(link(self.scene, &self.state(x))? - self.turns) / self.link_scale()]))
    }
    fn bounds(&self) -> (SVector<f64, 5>, SVector<f64, 5>) {
        let bmax = self.scene.max_torque_pn_nm() / self.scene.torque_unit_pn_nm();
        let lam = self.scene.derived.lambda_nm;
        (
            SVector::from([1e-9, 0.0, (DNA_RADIUS_NM / lam).ln(), 1e-3, -10.0]),
            SVector::from([bmax.min(2.0), 1.0, (1e5 / lam).ln(), 0.5 * PI - 1e-3, 10.0]),
        )
    }
}

/// The plectonemic phase at coexistence, independent of ΔLk: the torque τ* at which the helix's Gibbs energy
/// per length, minimized over (r, α), equals the tails' (the plateau torque), and that helix.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CoexistencePhase {
    /// τ* in pN·nm.
    pub torque_pn_nm: f64,
    /// r in nm.
    pub radius_nm: f64,
    /// α in rad.
    pub pitch_angle_rad: f64,
}

/// The helix's Gibbs energy per length at torque τ: f_hel − τ·(τ/Kt + sin 2α/(2r)) minimized over κ3, i.e.
/// Kb cos⁴α/(2r²) − τ²/(2Kt) − τ sin 2α/(2r) + f_ent + f_el, in pN.
fn helix_gibbs<D: DualNum<f64> + Copy>(sc: &ThermalScene, tau: D, r: D, alpha: D) -> Result<D, SolveError> {
    let s = CoexistenceState {
        torque_pn_nm: tau,
        plectoneme_length_nm: D::one(),
        radius_nm: r,
        pitch_angle_rad: alpha,
        helix_torque_pn_nm: tau,
    };
    Ok(helix_free_energy_per_length(sc, &s)?
        - tau * (tau / sc.dna.twist_modulus_pn_nm2 + (alpha * 2.0).sin() / (r * 2.0)))
}

/// Minimize the helix's Gibbs energy over (ln r, α) at torque τ by Newton with the exact Hessian from a coarse
/// scan (or from `start`); returns (g_min, r, α).
fn helix_minimum(
    sc: &ThermalScene,
    tau: f64,
    start: Option<(f64, f64)>,
) -> Result<(f64, f64, f64), SolveError> {
    use num_dual::hessian;
    let g = |v: &SVector<f64, 2>| helix_gibbs(sc, tau, v[0].exp(), v[1]);
    let mut x = match start {
        Some((r, a)) => SVector::from([r.ln(), a]),
        None => {
            // coarse alternating scans for Newton's start: 30 radii from 1.01 to 300 nm (log-spaced by 0.2) at
            // α = 63°, then α in steps of 4.5° at the best radius, then the radii again at the best α
            let radii: Vec<f64> = (0..30)
                .map(|i| {
                    (1.01 * DNA_RADIUS_NM).ln() + (i as f64) * (300.0f64 / (1.01 * DNA_RADIUS_NM)).ln() / 29.0
                })
                .collect();
            let angles: Vec<f64> = (1..20).map(|j| j as f64 * (0.5 * PI) / 20.0).collect();
            let scan = |best: (f64, SVector<f64, 2>), pts: &mut dyn Iterator<Item = SVector<f64, 2>>| {
                pts.fold(best, |b, p| match g(&p) {
                    Ok(v) if v < b.0 => (v, p),
                    _ => b,
                })
            };
            let best = (f64::INFINITY, SVector::from([radii[8], 1.1]));
            let a0 = best.1[1];
            let best = scan(best, &mut radii.iter().map(|&lr| SVector::from([lr, a0])));
            let r0 = best.1[0];
            let best = scan(best, &mut angles.iter().map(|&a| SVector::from([r0, a])));
            let a1 = best.1[1];
            let best = scan(best, &mut radii.iter().map(|&lr| SVector::from([lr, a1])));
            best.1
        }
    };
    for _ in 0..200 {
        let (v0, grad, h) = hessian(|v| helix_gibbs(sc, v[0] * 0.0 + tau, v[0].exp(), v[1]), &x)?;
        // Newton step on the Hessian shifted to be positive definite (converged when the unshifted Newton step
        // is below 1e-13 in ln r and α); backtracking on g
        let eig = h.symmetric_eigenvalues();
        let lmin = eig.min();
        let shift = if lmin > 1e-12 * h.amax() { 0.0 } else { -lmin + 1e-6 * h.amax().max(1e-12) };
        let hs = h + nalgebra::Matrix2::identity() * shift;
        let step = match hs.cholesky() {
            Some(ch) => ch.solve(&(-grad)),
            None => -grad / h.amax().max(1e-12),
        };
        if shift == 0.0 && step.amax() <= 1e-13 {
            return Ok((v0, x[0].exp(), x[1]));
        }
        if x[0] > (1e4f64).ln() || x[1] > 0.5 * PI - 1e-6 || x[1] < 1e-6 {
            return Err(SolveError::Domain(DomainError::new(
                "coexistence_phase",
                "radius_nm",
                x[0].exp(),
                "a helix minimum inside r < 1e4 nm, 0 < α < π/2 (here its free energy falls towards the edge)",
            )));
        }
        // close to the minimum the decrease is below the rounding of g: take the full Newton step (quadratic
        // convergence on the gradient, which is computed accurately)
        if shift == 0.0 && step.amax() <= 1e-5 && x[0] + step[0] > DNA_RADIUS_NM.ln() {
            x += step;
            continue;
        }
        let mut t = 1.0;
        let mut moved = false;
        for _ in 0..50 {
            let xt = x + step * t;
            if xt[1] > 0.0 && xt[1] < 0.5 * PI && xt[0] > DNA_RADIUS_NM.ln() {
                if let Ok(vt) = g(&xt) {
                    if vt <= v0 + 1e-4 * t * grad.dot(&step).min(0.0) {
                        x = xt;
                        moved = true;
                        break;
                    }
                }
            }
            t *= 0.5;
        }
        if !moved {
            // no decrease along a descent direction: at a minimum to rounding if the gradient is tiny
            if shift == 0.0 && grad.amax() <= 1e-10 * v0.abs().max(1e-3) {
                return Ok((v0, x[0].exp(), x[1]));
            }
            if x[0] < (1.0 + 1e-6) * DNA_RADIUS_NM.ln().max(1e-300) || x[0].exp() < 1.0001 * DNA_RADIUS_NM {
                return Err(SolveError::Domain(DomainError::new(
                    "coexistence_phase",
                    "radius_nm",
                    x[0].exp(),
                    "> 1 nm: the helix reaches the strands' hard-core contact (2r = 2 nm), not modelled",
                )));
            }
            break;
        }
    }
    let (_, grad, _) = hessian(|v| helix_gibbs(sc, v[0] * 0.0 + tau, v[0].exp(), v[1]), &x)?;
    Err(SolveError::NotConverged {
        iterations: 200,
        kkt_residual: grad.amax(),
        constraint_residual: 0.0,
        reason: format!(
            "helix minimum at fixed torque {tau} pN·nm (r = {} nm, α = {} rad)",
            x[0].exp(),
            x[1]
        ),
    })
}

/// The coexistence torque τ* (the torque plateau) and its helix: the root of
/// Δ(τ) = min_{r,α} g_hel(τ) − g_tails(τ), with dΔ/dτ = ω_tails − ω_hel (envelope theorem), by safeguarded
/// Newton on (0, τ_max). No root (the helix never wins below the tails' maximum torque) is a typed error.
pub fn coexistence_phase(sc: &ThermalScene) -> Result<CoexistencePhase, SolveError> {
    if !sc.terms.electrostatics {
        // with entropy alone, r = Kb·cos³α/τ, α → 90° gives g ≈ (−τ²/(2Kb) + kT^{4/3}(τ/Kb)^{2/3})/cos²α → −∞
        // for τ > 2^{3/4}·kT: the free helix collapses onto the hard core
        return Err(SolveError::Domain(DomainError::new(
            "coexistence_phase",
            "terms",
            0.0,
            "electrostatics on: without the strands' repulsion the free helix collapses onto the hard core",
        )));
    }
    let tmax = sc.max_torque_pn_nm();
    let delta = |tau: f64, start: Option<(f64, f64)>| -> Result<(f64, f64, f64, f64), SolveError> {
        let (gh, r, a) = helix_minimum(sc, tau, start)?;
        let gt = sc.tails_gibbs(tau)?;
        let wh = tau / sc.dna.twist_modulus_pn_nm2 + (2.0 * a).sin() / (2.0 * r);
        let wt = sc.tails_link_density(tau)?;
        Ok((gh - gt, wt - wh, r, a))
    };
    // the upper end of the bracket: the largest torque below τ_max at which the helix has an interior minimum
    // (near τ_max it may collapse onto the hard core) and the helix wins
    let lo = 1e-6 * tmax;
    let mut hi = tmax * (1.0 - 1e-9);
    let mut last_err: Option<(f64, SolveError)> = None;
    let mut dhi = None;
    for k in 0..40 {
        match delta(hi, None) {
            Ok(mut d) => {
                // coming down from torques where the helix has no interior minimum (it collapses onto the hard
                // core), the largest torque where it has one lies between this step and the last: bisect to
                // it (to 1e-12 relative), so that the edge of the branch is not the search grid's
                if let Some((mut bad, _)) = last_err {
                    for _ in 0..45 {
                        let mid = 0.5 * (hi + bad);
                        match delta(mid, Some((d.2, d.3))) {
                            Ok(dm) => (hi, d) = (mid, dm),
                            Err(_) => bad = mid,
                        }
                        if bad - hi <= 1e-12 * tmax {
                            break;
                        }
                    }
                }
                if d.0 < 0.0 {
                    dhi = Some(d);
                }
                break;
            }
            Err(e) => last_err = Some((hi, e)),
        }
        hi = tmax * (1.0 - 1e-9) * (1.0 - 0.025 * (k + 1) as f64);
    }
    let Some(dhi) = dhi else {
        if let Some((_, e)) = last_err {
            return Err(e);
        }
        return Err(SolveError::Domain(DomainError::new(
            "coexistence_phase",
            "force_pn",
            sc.conditions.force_pn,
            "a plectoneme phase below the tails' maximum torque (its Gibbs energy stays above the tails')",
        )));
    };
    let mut guess = Some((dhi.2, dhi.3));
    let (tau, (r, a), _) = bracketed_root(
        |tau| {
            let (d, dd, r, a) = delta(tau, guess)?;
            guess = Some((r, a));
            Ok((d, dd, (r, a)))
        },
        lo,
        hi,
        0.9 * hi,
        false,
        1e-14 * sc.conditions.force_pn,
        1e-15 * tmax,
        "coexistence torque",
    )?;
    Ok(CoexistencePhase { torque_pn_nm: tau, radius_nm: r, pitch_angle_rad: a })
}

/// The straight state (no plectoneme, no loop) of the thermal model at ΔLk.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StraightState {
    /// Added link ΔLk (turns).
    pub turns: f64,
    /// Torque τ in pN·nm.
    pub torque_pn_nm: f64,
    /// Extension L·ζ(τ) in nm.
    pub extension_nm: f64,
    /// G = L·f_tails(τ) in pN·nm.
    pub free_energy_pn_nm: f64,
    /// d(extension)/d(turns) in nm/turn, exact (implicit differentiation of L·ω(τ)/2π = ΔLk).
    pub slope_nm_per_turn: f64,
    /// Newton iterations.
    pub iterations: usize,
}

/// Solve L·ω(τ)/2π = ΔLk for the straight state by Newton (exact dω/dτ), bracketed in (−τ_max, τ_max). Past
/// the tails' maximum torque there is no straight state: a typed error.
pub fn straight_state(sc: &ThermalScene, turns: f64) -> Result<StraightState, SolveError> {
    if !turns.is_finite() {
        return Err(SolveError::Domain(DomainError::new("straight_state", "turns", turns, "finite")));
    }
    let l = sc.dna.length_nm;
    let tmax = sc.max_torque_pn_nm();
    let lk = |t: f64| -> Result<(f64, f64), SolveError> {
        let (w, dw) = first_derivative(|v| sc.tails_link_density(v), t)?;
        Ok((l * w / (2.0 * PI), l * dw / (2.0 * PI)))
    };
    let sign = if turns < 0.0 { -1.0 } else { 1.0 };
    let n = turns.abs();
    let edge = tmax * (1.0 - 1e-12);
    if n >= lk(edge)?.0 {
        return Err(SolveError::Domain(DomainError::new(
            "straight_state",
            "turns",
            turns,
            "|ΔLk| below the link at the tails' maximum torque 2√(Kb·F − 9kT²/32) (zero extension)",
        )));
    }
    let t0 = (n * 2.0 * PI * sc.dna.twist_modulus_pn_nm2 / l).min(0.5 * edge);
    let (t, dlk_dt, it) = bracketed_root(
        |t| {
            let (v, dv) = lk(t)?;
            Ok((v - n, dv, dv))
        },
        0.0,
        edge,
        t0,
        true,
        1e-14 * n.max(1.0),
        4.0 * f64::EPSILON * edge,
        "straight state",
    )?;
    let (zeta, dzeta) = first_derivative(|v| sc.tails_extension(v), t)?;
    Ok(StraightState {
        turns,
        torque_pn_nm: sign * t,
        extension_nm: l * zeta,
        free_energy_pn_nm: l * sc.tails_free_energy(t)?,
        slope_nm_per_turn: sign * l * dzeta / dlk_dt,
        iterations: it,
    })
}

/// What an experimenter reads off a plectonemic state of the thermal model, whichever construction made it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plectoneme {
    /// Added link ΔLk (turns).
    pub turns: f64,
    /// Torque τ in pN·nm (sign of ΔLk).
    pub torque_pn_nm: f64,
    /// Extension in nm.
    pub extension_nm: f64,
    /// Helix radius r in nm.
    pub radius_nm: f64,
    /// Pitch angle α in rad.
    pub pitch_angle_rad: f64,
    /// DNA length in the plectoneme Lp (both strands), in nm.
    pub plectoneme_length_nm: f64,
    /// Turns per helix m = Lp·cos α/(4πr).
    pub plectoneme_turns: f64,
    /// G in pN·nm.
    pub free_energy_pn_nm: f64,
    /// Each included term's value in pN·nm.
    pub terms: Vec<(String, f64)>,
    /// d(extension)/d(turns) in nm/turn (exact: implicit differentiation).
    pub slope_nm_per_turn: f64,
}

impl Plectoneme {
    /// The observables of the state `s` at ΔLk = `turns` (s solved at |ΔLk|; signs restored here), with its
    /// extension, the slope d(extension)/d|ΔLk| and G's terms; G is their sum.
    pub fn new(
        turns: f64,
        s: &CoexistenceState<f64>,
        extension_nm: f64,
        slope_per_abs_turn: f64,
        terms: Vec<(&'static str, f64)>,
    ) -> Self {
        let sign = turns.signum();
        Self {
            turns,
            torque_pn_nm: sign * s.torque_pn_nm,
            extension_nm,
            radius_nm: s.radius_nm,
            pitch_angle_rad: s.pitch_angle_rad,
            plectoneme_length_nm: s.plectoneme_length_nm,
            plectoneme_turns: s.plectoneme_length_nm * s.pitch_angle_rad.cos() / (4.0 * PI * s.radius_nm),
            free_energy_pn_nm: terms.iter().map(|t| t.1).sum(),
            terms: terms.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
            slope_nm_per_turn: sign * slope_per_abs_turn,
        }
    }
}

/// A plectonemic equilibrium of the thermal model (coexistence construction) at ΔLk: the observables
/// ([`Plectoneme`], also reachable directly through `Deref`) and the minimizer's diagnostics.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CoexistenceEquilibrium {
    /// The observables.
    #[serde(flatten)]
    pub plectoneme: Plectoneme,
    /// dG/d(turns) in pN·nm/turn, from the link constraint's multiplier (equals 2πτ at a minimum).
    pub free_energy_per_turn_pn_nm: f64,
    /// Scaled KKT residual.
    pub kkt_residual: f64,
    /// ‖c‖∞ (scaled link residual).
    pub constraint_residual: f64,
    /// Smallest eigenvalue of the reduced Hessian (> 0: a minimum).
    pub reduced_hessian_min_eigenvalue: f64,
    /// Euler–Lagrange residuals from their own closed forms, scaled:
    /// [equal torque, radial balance, pitch angle (eq 24), phase coexistence].
    pub euler_lagrange: [f64; 4],
    /// SQP iterations.
    pub iterations: u64,
    /// Scaled unknowns at the minimizer (a warm start for the next point).
    pub x: [f64; 5],
}

impl std::ops::Deref for CoexistenceEquilibrium {
    type Target = Plectoneme;
    fn deref(&self) -> &Plectoneme {
        &self.plectoneme
    }
}

/// Euler–Lagrange residuals of a coexistence state, each from its closed form (not from G's gradient), scaled
/// to O(1): [(τ_h − τ)/√(KbF), (∂f_hel/∂r + τ sin 2α/(2r²))·λ/F, (r·∂f_hel/∂α − τ cos 2α)/(F·λ),
/// (f_hel − τ(κ3 + sin 2α/(2r)) − g(τ))/F].
pub fn euler_lagrange_residuals(
    sc: &ThermalScene,
    s: &CoexistenceState<f64>,
) -> Result<[f64; 4], SolveError> {
    let (kb, kt) = (sc.dna.bend_modulus_pn_nm2, sc.dna.twist_modulus_pn_nm2);
    let f = sc.conditions.force_pn;
    let lam = sc.derived.lambda_nm;
    let (tau, th, r, a) = (s.torque_pn_nm, s.helix_torque_pn_nm, s.radius_nm, s.pitch_angle_rad);
    let (sa, ca) = a.sin_cos();
    let (mut dr, mut da) = (-kb * ca.powi(4) / r.powi(3), -2.0 * kb * ca.powi(3) * sa / (r * r));
    let fh = helix_free_energy_per_length(sc, s)?;
    if sc.terms.entropy {
        let (x, y) = sc.helix.entropy_gradient(r, a)?;
        dr += x;
        da += y;
    }
    if sc.terms.electrostatics {
        let (x, y) = sc.helix.electrostatics_gradient(r, a)?;
        dr += x;
        da += y;
    }
    let s2 = (2.0 * a).sin();
    Ok([
        (th - tau) / sc.torque_unit_pn_nm(),
        (dr + tau * s2 / (2.0 * r * r)) * lam / f,
        (r * da - tau * (2.0 * a).cos()) / (f * lam),
        (fh - tau * (th / kt + s2 / (2.0 * r)) - sc.tails_gibbs(tau)?) / f,
    ])
}

/// Where the plectoneme branch exists: ΔLk between the link at Lp → 0 and at Lp → L, at the coexistence
/// torque (turns, both > 0).
pub fn branch_range(sc: &ThermalScene, phase: &CoexistencePhase) -> Result<(f64, f64), SolveError> {
    let mk = |lp: f64| CoexistenceState {
        torque_pn_nm: phase.torque_pn_nm,
        plectoneme_length_nm: lp,
        radius_nm: phase.radius_nm,
        pitch_angle_rad: phase.pitch_angle_rad,
        helix_torque_pn_nm: phase.torque_pn_nm,
    };
    Ok((link(sc, &mk(0.0))?, link(sc, &mk(sc.dna.length_nm))?))
}

/// Where [`minimize_coexistence`] starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// From the coexistence phase, computed here ([`coexistence_phase`]).
    Cold,
    /// From a coexistence phase computed before (the same for every ΔLk of a scene).
    Phase(CoexistencePhase),
    /// From the scaled unknowns `x` of a nearby equilibrium.
    Warm([f64; 5]),
}

/// The start point at ΔLk from the coexistence phase: τ = τ_h = τ*, (r, α) of the phase, and Lp interpolated
/// linearly between the branch's ends (exact when the loop is off). Outside the branch, a typed error.
pub fn start_from_phase(
    sc: &ThermalScene,
    ph: &CoexistencePhase,
    turns: f64,
) -> Result<[f64; 5], SolveError> {
    let n = turns.abs();
    let (lo, hi) = branch_range(sc, ph)?;
    if !(n > lo && n < hi) {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_coexistence",
            "turns",
            turns,
            "|ΔLk| inside the plectoneme branch (between the links at Lp = 0 and Lp = L)",
        )));
    }
    let b = ph.torque_pn_nm / sc.torque_unit_pn_nm();
    Ok([b, (n - lo) / (hi - lo), (ph.radius_nm / sc.derived.lambda_nm).ln(), ph.pitch_angle_rad, b])
}

/// A generic start at ΔLk that uses no solution of the phase problem: b = τ/√(KbF) at half the largest torque,
/// r = λ, α = 1 rad, τ_h = τ, and Lp/L interpolated in the link at these values (clamped to [0.05, 0.95]). For
/// measuring the minimizer from far away (`[solver] start = "generic"`); the default start is the phase.
pub fn generic_start(sc: &ThermalScene, turns: f64) -> Result<[f64; 5], SolveError> {
    let b = 0.5 * (sc.max_torque_pn_nm() / sc.torque_unit_pn_nm()).min(2.0);
    let st = |lp: f64| CoexistenceState {
        torque_pn_nm: b * sc.torque_unit_pn_nm(),
        plectoneme_length_nm: lp,
        radius_nm: sc.derived.lambda_nm,
        pitch_angle_rad: 1.0,
        helix_torque_pn_nm: b * sc.torque_unit_pn_nm(),
    };
    let (k0, k1) = (link(sc, &st(0.0))?, link(sc, &st(sc.dna.length_nm))?);
    let p = ((turns.abs() - k0) / (k1 - k0)).clamp(0.05, 0.95);
    Ok([b, p, 0.0, 1.0, b])
}

/// Minimize the thermal free energy G over (τ, Lp, r, α, τ_h) under the link constraint at ΔLk = `turns`
/// (coexistence construction), with the exact-Hessian SQP under argmin, from `start`. Outside the branch's range (no Lp in (0, L) carries the link) a
/// typed error says so.
pub fn minimize_coexistence(
    sc: &ThermalScene,
    turns: f64,
    start: Start,
    options: SqpOptions,
) -> Result<CoexistenceEquilibrium, SolveError> {
    if !turns.is_finite() || turns == 0.0 {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_coexistence",
            "turns",
            turns,
            "finite, ≠ 0",
        )));
    }
    let sign = turns.signum();
    let n = turns.abs();
    let problem = Problem { scene: sc, turns: n };
    let x0 = match start {
        Start::Warm(w) => SVector::from(w),
        Start::Phase(ph) => SVector::from(start_from_phase(sc, &ph, turns)?),
        Start::Cold => SVector::from(start_from_phase(sc, &coexistence_phase(sc)?, turns)?),
    };
    // The loop's writhe falls with τ (dW/dτ < 0) and enters the τ-curvature of the Lagrangian as 2π·dW/dτ: the
    // state is a minimum only while the tails + loop take up link as τ rises,
    // (L − Lp)·dω/dτ/2π + dW_loop/dτ > 0; past that (tails of a few λ) the homoclinic loop is no model of the
    // junction and the branch ends.
    if sc.terms.end_loop {
        let tau = x0[0] * sc.torque_unit_pn_nm();
        let lt = (1.0 - x0[1]) * sc.dna.length_nm;
        let (_, dw) = first_derivative(|t| sc.tails_link_density(t), tau)?;
        let (_, dwl) = first_derivative(|t| sc.end_loop(t).map(|l| l.writhe()), tau)?;
        if lt * dw / (2.0 * PI) + dwl <= 0.0 {
            return Err(SolveError::Domain(DomainError::new(
                "minimize_coexistence",
                "turns",
                turns,
                "tails long enough to hold the end loop: (L − Lp)·dω/dτ/2π + dW_loop/dτ > 0",
            )));
        }
    }
    let (blo, bhi) = problem.bounds();
    if (0..5).any(|i| !(x0[i] > blo[i] && x0[i] < bhi[i])) {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_coexistence",
            "turns",
            turns,
            "a start inside the branch (0 < Lp < L)",
        )));
    }
    let rep: SqpReport<5, 1> = minimize(&problem, x0, options)?;
    let x = rep.x;
    if x[1] < 1e-9 || x[1] > 1.0 - 1e-9 {
        return Err(SolveError::Domain(DomainError::new(
            "minimize_coexistence",
            "turns",
            turns,
            "|ΔLk| inside the plectoneme branch (the minimizer reached Lp = 0 or Lp = L)",
        )));
    }
    let s = problem.state(&x);
    let ext = positive_extension(sc, &s, "minimize_coexistence", turns)?;
    let mut list = Vec::new();
    free_energy(sc, &s, Some(&mut list))?;
    // sensitivity: c = (link − n)/S, ∂c/∂n = −1/S
    let dx = crate::solve::sqp::sensitivity(&problem, &rep, SVector::from([-1.0 / problem.link_scale()]))?;
    let (_, dz) = num_dual::gradient(|v| extension(sc, &problem.state(&v)), &x)?;
    let slope = dz.dot(&dx);
    let dg_dn = -rep.multipliers[0] * problem.energy_scale() / problem.link_scale();
    let el = euler_lagrange_residuals(sc, &s)?;
    Ok(CoexistenceEquilibrium {
        plectoneme: Plectoneme::new(turns, &s, ext, slope, list),
        free_energy_per_turn_pn_nm: sign * dg_dn,
        kkt_residual: rep.kkt_residual,
        constraint_residual: rep.constraint_residual,
        reduced_hessian_min_eigenvalue: rep.reduced_hessian_min_eigenvalue,
        euler_lagrange: el,
        iterations: rep.iterations,
        x: [x[0], x[1], x[2], x[3], x[4]],
    })
}
