//! Rotation-extension and torque curves: for a scene and a list of added turns, the straight and plectonemic
//! branches by continuation, the buckling point where their free energies cross (by Newton on the exact
//! dΔG/dΔLk = 2π(τ_p − τ_s), τ the torque G defines, dG/dΔLk/2π), the extension and torque jumps there, the range where each branch exists, and the
//! post-buckling slope from implicit differentiation (never a finite difference of the curve).
use crate::constructions::coexistence::BranchLine;
use crate::constructions::{straight, Construction, Equilibrium, GluedClosure};
use crate::error::{round_sig, SolveError};
use crate::model::moroz_nelson::MIN_RELIABLE_KS;
use crate::model::Term;
use crate::solve::{Prepared, Setup, Start, StartPolicy, Verify};
use straight::StraightState;

/// Which branch a point is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// No plectoneme.
    Straight,
    /// With a plectoneme (or Marko's plectoneme phase).
    Plectoneme,
}

impl Branch {
    /// Lower-case name, as in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Straight => "straight",
            Branch::Plectoneme => "plectoneme",
        }
    }

    /// The adjective, for sentences: "the straight branch", "the plectonemic branch".
    pub fn adjective(self) -> &'static str {
        match self {
            Branch::Straight => "straight",
            Branch::Plectoneme => "plectonemic",
        }
    }
}

/// One equilibrium on one branch.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Point {
    /// Added turns ΔLk.
    pub turns: f64,
    /// The pulling force in pN (the scene's, or the sweep's value in a force sweep).
    pub force_pn: f64,
    /// Branch.
    pub branch: Branch,
    /// Extension in nm.
    pub extension_nm: f64,
    /// Torque (the twist moment M3) in pN·nm.
    pub torque_pn_nm: f64,
    /// The torque G defines, dG/dΔLk/2π, in pN·nm: equal to `torque_pn_nm` at a Kirchhoff equilibrium (it
    /// differs on the glued family's free-energy minimum).
    pub link_torque_pn_nm: f64,
    /// Helix radius in nm (plectonemes with a geometry).
    pub radius_nm: Option<f64>,
    /// Pitch angle in degrees.
    pub pitch_angle_deg: Option<f64>,
    /// Turns per helix m.
    pub plectoneme_turns: f64,
    /// DNA length in the plectoneme (both strands) in nm.
    pub plectoneme_length_nm: f64,
    /// G in pN·nm.
    pub free_energy_pn_nm: f64,
    /// d(extension)/d(turns) in nm/turn (exact).
    pub slope_nm_per_turn: f64,
    /// Whether this branch has the lowest G at this turn (the equilibrium an experiment sees).
    pub stable: bool,
    /// Whether the point's own equations were solved here, with their residuals in [`Point::residuals`] (the
    /// straight state's link equation, a minimization): false where it comes from a construction's reduced
    /// solution unchecked (`[solver] verify`, [`Verify`]).
    pub verified: bool,
    /// Each term's value in pN·nm (where the construction reports them).
    #[serde(serialize_with = "crate::constructions::named_map")]
    pub terms: Vec<(String, f64)>,
    /// Named residuals (KKT, constraint, Euler–Lagrange…), all ≈ 0 at an equilibrium.
    #[serde(serialize_with = "crate::constructions::named_map")]
    pub residuals: Vec<(String, f64)>,
    /// The paper's glued closures at the state (glued construction), whichever made it: not equations of it.
    #[serde(serialize_with = "crate::constructions::named_map")]
    pub paper_closures: Vec<(String, f64)>,
}

/// A point that could not be computed (a solver failure, not a branch that does not exist there).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FailedPoint {
    /// Added turns.
    pub turns: f64,
    /// The force in pN.
    pub force_pn: f64,
    /// Branch.
    pub branch: Branch,
    /// Why.
    pub reason: String,
}

/// The buckling transition.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Buckling {
    /// ΔLk of the transition.
    pub turns: f64,
    /// The force in pN there (the scene's, or where a force sweep buckles).
    pub force_pn: f64,
    /// What sets it.
    pub kind: BucklingKind,
    /// Extension of the straight branch minus that of the plectonemic branch there, in nm.
    pub extension_jump_nm: f64,
    /// Torque of the straight branch minus that of the plectonemic branch there, in pN·nm.
    pub torque_jump_pn_nm: f64,
    /// Torque on the plectonemic branch there (the plateau for coexistence and Marko), in pN·nm.
    pub torque_plateau_pn_nm: f64,
    /// Post-buckling slope d(extension)/d(turns) on the plectonemic branch there, in nm/turn.
    pub slope_nm_per_turn: f64,
    /// Helix radius there, in nm.
    pub radius_nm: Option<f64>,
    /// Pitch angle there, in degrees.
    pub pitch_angle_deg: Option<f64>,
}

/// What sets the buckling point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BucklingKind {
    /// The branches' free energies cross (a first-order transition with jumps).
    FreeEnergyCrossing,
    /// The straight branch ends (its maximum torque) while its G is still the lower one: the jump happens at
    /// the stability limit.
    StabilityLimit,
    /// The free energies meet tangentially (Marko's two-phase model): no jump.
    Continuous,
}

/// What a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Added turns ΔLk at the scene's force (rotation-extension and torque curves).
    Turns,
    /// The force, in pN, at fixed added turns (force–extension curves).
    Force,
}

/// A computed curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    /// What the sweep varies.
    pub axis: Axis,
    /// The sweep's values along [`Curve::axis`] (turns, or forces in pN), ascending.
    pub grid: Vec<f64>,
    /// Every computed equilibrium, in sweep order, straight before plectoneme at equal values.
    pub points: Vec<Point>,
    /// Points that failed, with the reason.
    pub failed: Vec<FailedPoint>,
    /// The buckling transition: the first of [`Curve::buckling_points`] at positive turns (else the first).
    pub buckling: Option<Buckling>,
    /// Every buckling transition of the sweep, in sweep order (a hat sweep has one on each side).
    pub buckling_points: Vec<Buckling>,
    /// Each interval (first, last grid value) where the straight branch exists.
    pub straight_ranges: Vec<(f64, f64)>,
    /// Each interval where the plectonemic branch exists (stable or metastable).
    pub plectoneme_ranges: Vec<(f64, f64)>,
    /// Each interval where the straight branch exists but is not the lower-G state.
    pub straight_metastable: Vec<(f64, f64)>,
    /// Each interval where the plectonemic branch exists but is not the lower-G state.
    pub plectoneme_metastable: Vec<(f64, f64)>,
    /// How the points from a reduced solution were checked (`[solver] verify`); `None` where no point is.
    pub verification: Option<Verification>,
    /// Remarks on how the model was applied.
    pub notes: Vec<String>,
    /// The thermal ensemble over the same sweep (`[model] ensemble = true`).
    pub ensemble: Option<crate::ensemble::EnsembleCurve>,
}

/// The check of a curve's reduced solution against the full minimization (`[solver] verify`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Verification {
    /// The setting.
    pub mode: Verify,
    /// Points that come from the reduced solution unchecked.
    pub unverified_points: usize,
    /// Points (and buckling points) minimized and compared with the reduced solution.
    pub checked: usize,
    /// The largest difference found, relative to each observable's scale (extension: L; G: F·L; torque:
    /// √(Kb·F); slope: its own size or 1 nm/turn).
    pub max_relative_difference: f64,
    /// The tolerance: 1000 × the solver's tolerance (the minimizer stops at a scaled KKT residual of `tolerance`;
    /// with reduced-Hessian eigenvalues ≳ 1e-3 its state is within ~1000·tolerance of the exact one).
    pub tolerance: f64,
    /// Whether the check failed and every point was then minimized.
    pub fell_back: bool,
}

impl Curve {
    /// A curve with no points (what a sweep of no values computes).
    pub fn empty(axis: Axis) -> Self {
        assemble(axis, Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new())
    }
}

fn from_straight(s: &StraightState, setup: &Setup) -> Point {
    Point {
        turns: s.turns,
        force_pn: setup.model.conditions.force_pn,
        branch: Branch::Straight,
        extension_nm: s.extension_nm,
        torque_pn_nm: s.torque_pn_nm,
        link_torque_pn_nm: s.torque_pn_nm,
        radius_nm: None,
        pitch_angle_deg: None,
        plectoneme_turns: 0.0,
        plectoneme_length_nm: 0.0,
        free_energy_pn_nm: s.free_energy_pn_nm,
        slope_nm_per_turn: s.slope_nm_per_turn,
        stable: true,
        verified: true,
        terms: vec![(setup.model.tails_term_name().into(), s.free_energy_pn_nm)],
        residuals: vec![],
        paper_closures: vec![],
    }
}

/// A plectonemic point from a construction's equilibrium: its named residuals are the minimizer's (KKT,
/// constraint, reduced Hessian), the Euler–Lagrange residuals and the closures' equations.
fn from_equilibrium(e: &Equilibrium, force_pn: f64) -> Point {
    let mut residuals = Vec::new();
    if let Some(h) = e.reduced_hessian_min_eigenvalue {
        residuals.push(("kkt".to_string(), e.kkt_residual));
        residuals.push(("constraints".to_string(), e.constraint_residual));
        residuals.push(("reduced_hessian_min_eigenvalue".to_string(), h));
    }
    residuals.extend(e.euler_lagrange.iter().cloned());
    residuals.extend(e.closure_residuals.iter().cloned());
    Point {
        turns: e.turns,
        force_pn,
        branch: Branch::Plectoneme,
        extension_nm: e.extension_nm,
        torque_pn_nm: e.torque_pn_nm,
        link_torque_pn_nm: e.link_torque_pn_nm,
        radius_nm: e.radius_nm,
        pitch_angle_deg: e.pitch_angle_rad.map(f64::to_degrees),
        plectoneme_turns: e.plectoneme_turns,
        plectoneme_length_nm: e.plectoneme_length_nm,
        free_energy_pn_nm: e.free_energy_pn_nm,
        slope_nm_per_turn: e.slope_nm_per_turn,
        stable: true,
        verified: true,
        terms: e.terms.clone(),
        residuals,
        paper_closures: e.paper_closures.clone(),
    }
}

/// The plectonemic branch's solver, with the construction's precomputation.
struct PlectonemeBranch<'a> {
    setup: &'a Setup,
    prepared: Prepared,
    /// The glued family's last minimizer and its |ΔLk| (continuation along the sweep).
    last: Option<(f64, Vec<f64>)>,
    /// The coexistence branch in closed form, once computed.
    line: Option<BranchLine>,
    /// Its range in words, for the points outside it (formatted once per curve).
    outside_words: Option<String>,
}

impl<'a> PlectonemeBranch<'a> {
    fn new(setup: &'a Setup) -> Result<Self, SolveError> {
        Ok(Self { setup, prepared: setup.prepare()?, last: None, line: None, outside_words: None })
    }

    fn solve(&mut self, turns: f64) -> Result<Point, SolveError> {
        let s = self.setup;
        if s.construction == Construction::Straight {
            return Err(SolveError::Domain(crate::DomainError::new(
                "curve",
                "construction",
                0.0,
                "a construction with a plectoneme",
            )));
        }
        if let (Construction::Coexistence, StartPolicy::Phase, Prepared::Phase(ph)) =
            (s.construction, s.start, self.prepared)
        {
            if s.verify != Verify::Every {
                // the reduced solution: the phase, Lp linear in ΔLk (checked at samples by `verify_samples`)
                let line = match self.line {
                    Some(l) => l,
                    None => *self.line.insert(BranchLine::new(&s.model, &ph)?),
                };
                let (lo, hi) = line.range;
                if turns != 0.0 && turns.is_finite() && !(turns.abs() > lo && turns.abs() < hi) {
                    let words = self
                        .outside_words
                        .get_or_insert_with(|| crate::constructions::coexistence::branch_range_words(lo, hi));
                    return Err(crate::constructions::coexistence::outside_branch_in(turns, words.clone()));
                }
                let e = line.at(&s.model, turns, false)?;
                let mut p = from_equilibrium(&e, s.model.conditions.force_pn);
                p.verified = false;
                return Ok(p);
            }
        }
        let start = match (s.construction, s.start) {
            (Construction::Coexistence, StartPolicy::Generic) => {
                Start::Warm(crate::constructions::coexistence::generic_start(&s.model, turns)?.to_vec())
            }
            _ => Start::Prepared(self.prepared),
        };
        if s.construction == Construction::Glued && s.glued_closure == GluedClosure::FreeEnergy {
            // continuation: from the minimizer one step before (within a turn; `glued::minimize` also starts from
            // the family's samples and keeps the lower minimum), else from the samples alone
            let near = self.last.as_ref().filter(|(n, _)| (n - turns.abs()).abs() <= 1.0);
            let e = s.minimize(turns, near.map_or(start, |(_, x)| Start::Warm(x.clone())))?;
            self.last = Some((turns.abs(), e.x.clone()));
            return Ok(from_equilibrium(&e, s.model.conditions.force_pn));
        }
        Ok(from_equilibrium(&s.minimize(turns, start)?, s.model.conditions.force_pn))
    }
}

fn is_absent(e: &SolveError) -> bool {
    matches!(e, SolveError::Domain(_))
}

/// The transition record at ΔLk = `turns` from the two branches' states there.
fn transition(kind: BucklingKind, turns: f64, s: &StraightState, p: &Point) -> Buckling {
    jumps(kind, turns, (s.extension_nm, s.torque_pn_nm), p)
}

/// The transition record at ΔLk = `turns` from the straight branch's (extension, torque) and the plectonemic
/// point there.
fn jumps(kind: BucklingKind, turns: f64, (z_s, tau_s): (f64, f64), p: &Point) -> Buckling {
    Buckling {
        turns,
        force_pn: p.force_pn,
        kind,
        extension_jump_nm: z_s - p.extension_nm,
        torque_jump_pn_nm: tau_s - p.torque_pn_nm,
        torque_plateau_pn_nm: p.torque_pn_nm,
        slope_nm_per_turn: p.slope_nm_per_turn,
        radius_nm: p.radius_nm,
        pitch_angle_deg: p.pitch_angle_deg,
    }
}

/// Buckling by Newton on ΔG(n) = G_p(n) − G_s(n) with ΔG′ = 2π(τ_p − τ_s), bracketed by [lo, hi].
fn buckling(scene: &Setup, branch: &mut PlectonemeBranch, lo: f64, hi: f64) -> Result<Buckling, SolveError> {
    let sc = &scene.model;
    let (n, (s, p), _) = crate::numerics::bracketed_root(
        |n| {
            let s = straight::state(sc, n)?;
            let p = branch.solve(n)?;
            let d = p.free_energy_pn_nm - s.free_energy_pn_nm;
            // dG/dΔLk = 2π × the torque G defines (M3 at a Kirchhoff equilibrium; not on the glued family's minimum)
            let dd = 2.0 * std::f64::consts::PI * (p.link_torque_pn_nm - s.torque_pn_nm);
            Ok((d, dd, (s, p)))
        },
        lo,
        hi,
        0.5 * (lo + hi),
        false,
        1e-10 * sc.conditions.force_pn * sc.dna.length_nm,
        1e-13 * hi.abs().max(1.0),
        "buckling point",
    )?;
    Ok(transition(BucklingKind::FreeEnergyCrossing, n, &s, &p))
}

/// The plectonemic branch first appears on the grid at |ΔLk| = `first` already below the straight branch. Where
/// the branch starts is known (the coexistence phase's link at Lp = 0, n0), ΔG there decides: positive, the
/// branches cross in (n0, first) (Newton, as [`buckling`]); else the onset is continuous at n0 (no nucleation
/// cost), with the branches' differences there as jumps. For other constructions the onset is taken at
/// `first`. With no grid value before `first` on this side (`prev` = `None`), the transition lies below the
/// sweep: `Ok(None)`.
fn onset(
    scene: &Setup,
    branch: &mut PlectonemeBranch,
    prev: Option<f64>,
    first: f64,
) -> Result<Option<Buckling>, SolveError> {
    let sc = &scene.model;
    let Some(prev) = prev else { return Ok(None) };
    let start = match branch.prepared {
        Prepared::Phase(ph) => crate::constructions::coexistence::branch_range(sc, &ph)?.0 * (1.0 + 1e-6),
        _ => first,
    };
    let a = start.max(prev);
    let s = straight::state(sc, a)?;
    let p = branch.solve(a)?;
    if a < first && p.free_energy_pn_nm > s.free_energy_pn_nm {
        return buckling(scene, branch, a, first).map(Some);
    }
    Ok(Some(transition(BucklingKind::Continuous, a, &s, &p)))
}

/// Where the transition lies on one side of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Transition {
    /// G_p − G_s changes sign between these |ΔLk|.
    Crossing(f64, f64),
    /// The straight branch ends (before this |ΔLk|, where only the plectoneme exists) while its G is lower.
    Limit(f64),
    /// The plectonemic branch starts already below the straight one: its first |ΔLk| on the grid, and the
    /// grid's |ΔLk| before it on this side, if any.
    Onset {
        /// The grid's |ΔLk| before the first with both branches (`None`: that is the side's first value).
        prev: Option<f64>,
        /// The first |ΔLk| with both branches, the plectoneme lower.
        first: f64,
    },
    /// No transition in the sweep.
    None,
}

/// Locate the transition from (|ΔLk|, G) of each branch at each turn, ordered by increasing |ΔLk|: the first
/// sign change of G_p − G_s, else the straight branch's end while the plectoneme exists, else a plectonemic
/// branch that starts below the straight one.
#[allow(clippy::type_complexity)]
fn locate_transition(pairs: &[(Option<(f64, f64)>, Option<(f64, f64)>)]) -> Transition {
    let mut prev: Option<(f64, f64)> = None;
    let mut onset = None;
    let mut seen_both = false;
    let mut last_n: Option<f64> = None;
    for &(s, p) in pairs {
        let here = s.or(p).map(|q| q.0);
        let before = last_n;
        last_n = here.or(last_n);
        match (s, p) {
            (Some((n, gs)), Some((_, gp))) => {
                let d = gp - gs;
                if !seen_both && d <= 0.0 && n > 0.0 {
                    onset = Some(Transition::Onset { prev: before, first: n });
                }
                seen_both = true;
                if let Some((n0, d0)) = prev {
                    if d0 > 0.0 && d <= 0.0 && n > 0.0 {
                        return Transition::Crossing(n0, n);
                    }
                }
                prev = Some((n, d));
            }
            (None, Some((n, _))) => {
                if let Some((_, d0)) = prev {
                    if d0 > 0.0 {
                        return Transition::Limit(n);
                    }
                }
                prev = None;
            }
            _ => prev = None,
        }
    }
    onset.unwrap_or(Transition::None)
}

/// The straight branch's stability limit: the largest ΔLk of the straight state (its maximum torque), found
/// by bisection between the last straight turn below `n_plect` and `n_plect`, with the jump to the plectoneme.
fn stability_limit(
    scene: &Setup,
    branch: &mut PlectonemeBranch,
    n_plect: f64,
) -> Result<Buckling, SolveError> {
    let sc = &scene.model;
    let (mut lo, mut hi) = (0.0, n_plect);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if straight::state(sc, mid).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    let s = straight::state(sc, lo)?;
    let p = branch.solve(lo)?;
    Ok(transition(BucklingKind::StabilityLimit, lo, &s, &p))
}

/// Solve both branches at each turn (ascending), recording solver failures (anything but a
/// [`SolveError::Domain`], which means the branch does not exist there) in `failed`.
fn sweep(
    sorted: &[f64],
    force_pn: f64,
    straight: &mut dyn FnMut(f64) -> Result<Point, SolveError>,
    plect: &mut dyn FnMut(f64) -> Result<Point, SolveError>,
    failed: &mut Vec<FailedPoint>,
    absent: &mut Vec<(f64, Branch, SolveError)>,
    progress: &mut dyn FnMut(usize),
) -> Vec<(Option<Point>, Option<Point>)> {
    // by increasing |ΔLk| (the continuation of the glued family then runs outward on both sides alike: the
    // negative side is the mirror image of the positive one)
    let mut order: Vec<usize> = (0..sorted.len()).collect();
    order.sort_by(|&a, &b| sorted[a].abs().total_cmp(&sorted[b].abs()));
    let mut pairs: Vec<(Option<Point>, Option<Point>)> = (0..sorted.len()).map(|_| (None, None)).collect();
    for (done, &i) in order.iter().enumerate() {
        let n = sorted[i];
        let mut one = |branch: Branch, r: Result<Point, SolveError>| match r {
            Ok(p) => Some(p),
            Err(e) if is_absent(&e) => {
                // kept unformatted: most absences are never reported
                absent.push((n, branch, e));
                None
            }
            Err(e) => {
                failed.push(FailedPoint { turns: n, force_pn, branch, reason: e.to_string() });
                None
            }
        };
        let s = one(Branch::Straight, straight(n));
        let p = one(Branch::Plectoneme, plect(n));
        pairs[i] = (s, p);
        progress(done + 1);
    }
    pairs
}

/// Where each branch is missing, in words, where that is not plain from the curve: at a single sweep value,
/// in a gap inside a branch's range, where no state exists at all, and (`everywhere`) a branch absent from the
/// whole sweep. A run of values is split where its reason changes kind (its words without their numbers), and
/// each part gives the reason at its first value; `unit` names the axis' values ("turns", "pN").
fn absence_notes(
    grid: &[f64],
    pairs: &[(Option<Point>, Option<Point>)],
    reason: &dyn Fn(usize, Branch) -> Option<String>,
    unit: &str,
    everywhere: bool,
) -> Vec<String> {
    let show = crate::error::show;
    let at = |a: usize, b: usize| {
        if a == b {
            format!("at {} {unit}", show(round_sig(grid[a], 10)))
        } else {
            format!("at {} to {} {unit}", show(round_sig(grid[a], 10)), show(round_sig(grid[b], 10)))
        }
    };
    let kind = |w: &Option<String>| {
        w.as_ref().map(|w| w.replace(|c: char| c.is_ascii_digit() || c == '.' || c == '-', ""))
    };
    // the parts of the run [a, b] of one kind of reason each, as "at X to Y unit: why" (the reason alone when one
    // kind covers the run and `bare`)
    let parts = |a: usize, b: usize, br: Branch, bare: bool| -> Vec<String> {
        // ΔLk = 0 has its own reason (no plectoneme holds no link) and joins its neighbours' run
        let wild = |i: usize| unit == "turns" && grid[i] == 0.0 && a != b;
        let mut out = Vec::new();
        let mut i = a;
        while i <= b {
            let first = (i..=b).find(|&j| !wild(j)).unwrap_or(i);
            let k = kind(&reason(first, br));
            let mut j = first;
            while j < b && (wild(j + 1) || kind(&reason(j + 1, br)) == k) {
                j += 1;
            }
            if let Some(why) = reason(first, br) {
                out.push(if bare && i == a && j == b { why } else { format!("{}: {why}", at(i, j)) });
            }
            i = j + 1;
        }
        out
    };
    let mut notes = Vec::new();
    let none = |i: usize| pairs[i].0.is_none() && pairs[i].1.is_none();
    for (lo, hi) in intervals(grid, none) {
        let a = grid.iter().position(|&x| x == lo).unwrap_or(0);
        let b = grid.iter().position(|&x| x == hi).unwrap_or(a);
        let why: Vec<String> = [Branch::Straight, Branch::Plectoneme]
            .iter()
            .filter_map(|&br| {
                let p = parts(a, b, br, true);
                (!p.is_empty()).then(|| format!("{}: {}", br.adjective(), p.join("; ")))
            })
            .collect();
        if !why.is_empty() {
            notes.push(format!("no state {} ({})", at(a, b), why.join(" — ")));
        }
    }
    for branch in [Branch::Straight, Branch::Plectoneme] {
        let on = |q: &(Option<Point>, Option<Point>)| match branch {
            Branch::Straight => q.0.is_some(),
            Branch::Plectoneme => q.1.is_some(),
        };
        let (first, last) = (pairs.iter().position(on), pairs.iter().rposition(on));
        if first.is_none() && everywhere && grid.len() > 1 {
            let p = parts(0, grid.len() - 1, branch, true);
            if !p.is_empty() {
                notes.push(format!(
                    "no {} branch anywhere in the sweep: {}",
                    branch.adjective(),
                    p.join("; ")
                ));
            }
            continue;
        }
        let mut k = 0;
        while k < pairs.len() {
            let inside = matches!((first, last), (Some(a), Some(b)) if k > a && k < b);
            if !on(&pairs[k]) && !none(k) && (grid.len() == 1 || inside) {
                let start = k;
                while k < pairs.len() && !on(&pairs[k]) && !none(k) {
                    k += 1;
                }
                for p in parts(start, k - 1, branch, false) {
                    notes.push(format!("no {} branch {p}", branch.adjective()));
                }
            } else {
                k += 1;
            }
        }
    }
    notes
}

/// A reason in the user's words: a domain error without its function name, anything else as it reads.
pub fn in_words(e: &SolveError) -> String {
    match e {
        SolveError::Domain(d) => d.in_words(),
        other => other.to_string(),
    }
}

/// Mark which branch is stable at each sweep value: the lower G where both exist, the only one otherwise.
fn mark_stability(pairs: &mut [(Option<Point>, Option<Point>)]) {
    for (s, p) in pairs.iter_mut() {
        match (s.as_mut(), p.as_mut()) {
            (Some(s), Some(p)) => {
                let d = p.free_energy_pn_nm - s.free_energy_pn_nm;
                s.stable = d >= 0.0;
                p.stable = d < 0.0;
            }
            (None, Some(p)) => p.stable = true,
            (Some(s), None) => s.stable = true,
            _ => {}
        }
    }
}

/// The (first, last) sweep values of each run of consecutive values of the ascending `grid` at which one of
/// `xs` lies (marked by a binary search each, so linear in the points rather than their product with the grid).
fn intervals_at(grid: &[f64], xs: impl Iterator<Item = f64>) -> Vec<(f64, f64)> {
    let mut hit = vec![false; grid.len()];
    for x in xs {
        let first = grid.partition_point(|g| g.total_cmp(&x).is_lt());
        hit[first..]
            .iter_mut()
            .zip(&grid[first..])
            .take_while(|(_, g)| **g == x)
            .for_each(|(h, _)| *h = true);
    }
    intervals(grid, |i| hit[i])
}

/// The (first, last) sweep values of each run of consecutive grid values where `keep` holds.
fn intervals(grid: &[f64], keep: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 0..=grid.len() {
        match (i < grid.len() && keep(i), start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                out.push((grid[a], grid[i - 1]));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The curve from its solved pairs (one per grid value) and its transitions: the ranges per interval, the
/// points in sweep order, the first buckling point at positive turns (else the first) as [`Curve::buckling`].
fn assemble(
    axis: Axis,
    grid: Vec<f64>,
    pairs: Vec<(Option<Point>, Option<Point>)>,
    failed: Vec<FailedPoint>,
    mut buckling_points: Vec<Buckling>,
    notes: Vec<String>,
) -> Curve {
    buckling_points.sort_by(|a, b| match axis {
        Axis::Turns => a.turns.total_cmp(&b.turns),
        Axis::Force => a.force_pn.total_cmp(&b.force_pn),
    });
    let buckling = buckling_points.iter().find(|b| b.turns > 0.0).or(buckling_points.first()).copied();
    let ranges = |straight: bool, metastable: bool| {
        intervals(&grid, |i| {
            let q = if straight { pairs[i].0.as_ref() } else { pairs[i].1.as_ref() };
            q.is_some_and(|q| !metastable || !q.stable)
        })
    };
    let (straight_ranges, plectoneme_ranges) = (ranges(true, false), ranges(false, false));
    let (straight_metastable, plectoneme_metastable) = (ranges(true, true), ranges(false, true));
    let points = pairs.into_iter().flat_map(|(s, p)| s.into_iter().chain(p)).collect();
    Curve {
        axis,
        grid,
        points,
        failed,
        buckling,
        buckling_points,
        verification: None,
        straight_ranges,
        plectoneme_ranges,
        straight_metastable,
        plectoneme_metastable,
        notes,
        ensemble: None,
    }
}

/// The buckling record mirrored to negative turns (the model is even in ΔLk: G, the extension and the geometry
/// are unchanged, the torque changes sign).
fn mirrored(k: Buckling) -> Buckling {
    Buckling {
        turns: -k.turns,
        torque_jump_pn_nm: -k.torque_jump_pn_nm,
        torque_plateau_pn_nm: -k.torque_plateau_pn_nm,
        slope_nm_per_turn: -k.slope_nm_per_turn,
        ..k
    }
}

/// Compute the curve over `turns` (any order; computed in ascending order for continuation). `progress` is
/// called with the number of turn values done. Solver failures are listed in [`Curve::failed`], never
/// dropped; a branch that does not exist at a turn is simply absent there. Each side of ΔLk = 0 has its own
/// buckling point ([`Curve::buckling_points`]).
pub fn compute(scene: &Setup, turns: &[f64], progress: &mut dyn FnMut(usize)) -> Curve {
    compute_with_reasons(scene, turns, progress).0
}

/// [`compute`], and why each branch is absent at each turn where it is (turns, branch, the error).
pub(crate) fn compute_with_reasons(
    scene: &Setup,
    turns: &[f64],
    progress: &mut dyn FnMut(usize),
) -> (Curve, Vec<(f64, Branch, SolveError)>) {
    let sc = &scene.model;
    let mut sorted: Vec<f64> = turns.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut failed = Vec::new();
    let mut absent = Vec::new();
    let mut notes = Vec::new();
    let has_plectoneme = scene.construction != Construction::Straight;
    let mut setup_absent: Option<SolveError> = None;
    let (mut branch, branch_error) = match PlectonemeBranch::new(scene) {
        Ok(b) => (Some(b), None),
        Err(e) if is_absent(&e) => {
            if has_plectoneme {
                notes.push(format!("no plectonemic branch at any turns: {}", in_words(&e)));
                setup_absent = Some(e);
            }
            (None, None)
        }
        // a solver failure in the branch's set-up fails every point of the branch, each reported
        Err(e) => (None, Some(e)),
    };
    // a solver failure in the branch's set-up is one reported failure (at the sweep's first turn), not one
    // per turn
    if let Some(e) = &branch_error {
        failed.push(FailedPoint {
            turns: sorted.first().copied().unwrap_or(f64::NAN),
            force_pn: sc.conditions.force_pn,
            branch: Branch::Plectoneme,
            reason: format!("plectonemic branch set-up (every turn of the branch): {e}"),
        });
    }
    let mut straight = |n: f64| straight::state(sc, n).map(|s| from_straight(&s, scene));
    let pairs = {
        let mut plect = |n: f64| -> Result<Point, SolveError> {
            match (branch.as_mut(), &branch_error) {
                (_, Some(_)) => Err(SolveError::Domain(crate::DomainError::new(
                    "curve",
                    "turns",
                    n,
                    "a plectonemic branch (its set-up failed; reported once)",
                ))),
                (Some(b), None) if has_plectoneme && n != 0.0 => b.solve(n),
                (Some(_), None) if has_plectoneme => Err(SolveError::Domain(crate::DomainError::new(
                    "curve",
                    "turns",
                    n,
                    "ΔLk ≠ 0 (a plectoneme holds added turns)",
                ))),
                (None, None) if setup_absent.is_some() => Err(setup_absent.clone().expect("checked")),
                _ => Err(SolveError::Domain(crate::DomainError::new(
                    "curve",
                    "turns",
                    n,
                    "a construction with a plectoneme",
                ))),
            }
        };
        sweep(&sorted, sc.conditions.force_pn, &mut straight, &mut plect, &mut failed, &mut absent, progress)
    };
    // a plectonemic branch absent at its set-up is said once, above
    let setup_absent = setup_absent.is_some();
    // the absent record of each (grid index, branch), looked up rather than searched: a search per point made
    // the notes quadratic in the number of turn values
    let mut absent_at: Vec<[Option<usize>; 2]> = vec![[None; 2]; sorted.len()];
    for (k, (n, b, _)) in absent.iter().enumerate() {
        // every index holding this value (a grid may repeat one)
        let first = sorted.partition_point(|x| x.total_cmp(n).is_lt());
        for slot in absent_at[first..].iter_mut().zip(&sorted[first..]).take_while(|(_, x)| *x == n) {
            slot.0[*b as usize] = Some(k);
        }
    }
    let reason = |i: usize, br: Branch| {
        if br == Branch::Plectoneme && setup_absent {
            return None;
        }
        absent_at[i][br as usize].map(|k| in_words(&absent[k].2))
    };
    // a plectoneme absent everywhere is said once, above, when its set-up says why
    notes.extend(absence_notes(&sorted, &pairs, &reason, "turns", false));
    let mut pairs = pairs;
    mark_stability(&mut pairs);
    // the transitions: each side of ΔLk = 0 scanned by increasing |ΔLk|, the negative side computed at |ΔLk|
    // (its mirror image) and mirrored back
    let key = |q: &Option<Point>| q.as_ref().map(|q| (q.turns.abs(), q.free_energy_pn_nm));
    let side = |sign: f64| -> Vec<_> {
        let on_side = |(s, p): &&(Option<Point>, Option<Point>)| {
            s.as_ref().or(p.as_ref()).is_some_and(|q| q.turns * sign > 0.0)
        };
        let mut v: Vec<_> = pairs.iter().filter(on_side).map(|(s, p)| (key(s), key(p))).collect();
        if sign < 0.0 {
            v.reverse();
        }
        v
    };
    let mut buckling_points = Vec::new();
    for sign in [1.0, -1.0] {
        let pts = side(sign);
        let plect_on_side = pts.iter().any(|(_, p)| p.is_some());
        let found = match branch.as_mut() {
            None => None,
            Some(PlectonemeBranch { prepared: Prepared::Plateau(p), .. }) => plect_on_side.then(|| {
                // the two-phase free energies meet tangentially where the plateau starts (a continuous transition)
                let p = *p;
                Ok(Buckling {
                    turns: sc.dna.length_nm * p.stretched_link_density / (2.0 * std::f64::consts::PI),
                    force_pn: sc.conditions.force_pn,
                    kind: BucklingKind::Continuous,
                    extension_jump_nm: 0.0,
                    torque_jump_pn_nm: 0.0,
                    torque_plateau_pn_nm: p.torque_pn_nm,
                    slope_nm_per_turn: p.slope_nm_per_turn,
                    radius_nm: None,
                    pitch_angle_deg: None,
                })
            }),
            Some(b) => {
                let where_ = locate_transition(&pts);
                let r = match where_ {
                    Transition::Crossing(lo, hi) => Some(buckling(scene, b, lo, hi)),
                    Transition::Limit(n) => Some(stability_limit(scene, b, n)),
                    Transition::Onset { prev, first } => match onset(scene, b, prev, first) {
                        Ok(None) => {
                            notes.push(format!(
                                "the plectoneme is already the stable state at the sweep's first value on the {} \
                                 side ({} turns): the buckling point lies outside the sweep",
                                if sign > 0.0 { "positive" } else { "negative" },
                                crate::error::show(sign * first)
                            ));
                            None
                        }
                        Ok(Some(k)) => Some(Ok(k)),
                        Err(e) => Some(Err(e)),
                    },
                    Transition::None => None,
                };
                match r {
                    Some(Err(e)) if !is_absent(&e) => {
                        let n = match where_ {
                            Transition::Crossing(lo, hi) => 0.5 * (lo + hi),
                            Transition::Limit(n) | Transition::Onset { first: n, .. } => n,
                            Transition::None => f64::NAN,
                        };
                        failed.push(FailedPoint {
                            turns: sign * n,
                            force_pn: sc.conditions.force_pn,
                            branch: Branch::Plectoneme,
                            reason: format!("buckling point: {e}"),
                        });
                        None
                    }
                    other => other,
                }
            }
        };
        match found {
            Some(Ok(k)) => buckling_points.push(if sign < 0.0 { mirrored(k) } else { k }),
            // the branch does not exist where the bracket needs it: no buckling point, said in a note
            Some(Err(e)) => notes.push(format!(
                "the buckling point at {} turns could not be located: {}",
                if sign > 0.0 { "positive" } else { "negative" },
                in_words(&e)
            )),
            None => {}
        }
    }
    let verification = match branch.as_mut() {
        Some(b) if pairs.iter().any(|q| q.1.as_ref().is_some_and(|p| !p.verified)) => {
            let v = verify_samples(b, &mut pairs, &buckling_points);
            if v.fell_back {
                // the reduced solution is not the minimizer's here: the whole curve from the minimizer
                let every = Setup { verify: Verify::Every, ..*scene };
                let (mut c, reasons) = compute_with_reasons(&every, turns, &mut |_| {});
                c.notes.push(format!(
                    "the reduced solution differed from the minimizer by {} (relative; tolerance {}): every \
                     point was minimized",
                    crate::error::show(round_sig(v.max_relative_difference, 3)),
                    crate::error::show(v.tolerance)
                ));
                c.verification = Some(v);
                return (c, reasons);
            }
            Some(v)
        }
        _ => None,
    };
    let mut curve = assemble(Axis::Turns, sorted, pairs, failed, buckling_points, notes);
    curve.verification = verification;
    explain(scene, &mut curve);
    (curve, absent)
}

/// `[solver] verify = "sample"`: minimize the plectonemic branch at the ends of each of its intervals, at three
/// interior points of each, and at each buckling point, and compare with the reduced solution there (the
/// sampled points then carry the minimizer's state and residuals). `"none"`: no check.
fn verify_samples(
    branch: &mut PlectonemeBranch,
    pairs: &mut [(Option<Point>, Option<Point>)],
    buckling_points: &[Buckling],
) -> Verification {
    let s = branch.setup;
    let m = &s.model;
    let tolerance = (1e3 * s.solver.tolerance).max(1e-12);
    let mut v = Verification {
        mode: s.verify,
        unverified_points: 0,
        checked: 0,
        max_relative_difference: 0.0,
        tolerance,
        fell_back: false,
    };
    if s.verify != Verify::Sample {
        v.unverified_points = pairs.iter().filter(|q| q.1.as_ref().is_some_and(|p| !p.verified)).count();
        return v;
    }
    // the same precomputation (the phase), minimizing every point
    let full = Setup { verify: Verify::Every, ..*s };
    let mut full_branch = PlectonemeBranch {
        setup: &full,
        prepared: branch.prepared,
        last: None,
        line: None,
        outside_words: None,
    };
    let difference = |a: &Point, b: &Point| {
        let (l, fl, u) = (m.dna.length_nm, m.conditions.force_pn * m.dna.length_nm, m.torque_unit_pn_nm());
        [
            (a.extension_nm - b.extension_nm).abs() / l,
            (a.free_energy_pn_nm - b.free_energy_pn_nm).abs() / fl,
            (a.torque_pn_nm - b.torque_pn_nm).abs() / u,
            (a.slope_nm_per_turn - b.slope_nm_per_turn).abs() / b.slope_nm_per_turn.abs().max(1.0),
        ]
        .into_iter()
        .fold(0.0, f64::max)
    };
    let mut check = |reduced: &Point, v: &mut Verification| -> Option<Point> {
        v.checked += 1;
        match full_branch.solve(reduced.turns) {
            Ok(p) => {
                let d = difference(reduced, &p);
                v.max_relative_difference = v.max_relative_difference.max(d);
                // a NaN difference fails the check too
                if d.is_nan() || d > tolerance {
                    v.fell_back = true;
                }
                Some(p)
            }
            Err(_) => {
                v.fell_back = true;
                None
            }
        }
    };
    {
        let on = |i: usize| pairs[i].1.as_ref().is_some_and(|p| !p.verified);
        let mut samples = Vec::new();
        let mut i = 0;
        while i < pairs.len() {
            if !on(i) {
                i += 1;
                continue;
            }
            let a = i;
            while i < pairs.len() && on(i) {
                i += 1;
            }
            let b = i - 1;
            samples.extend([a, b]);
            // counted from the end nearest ΔLk = 0 on the negative side, so that a hat's samples are mirror
            // images and its table mirror-symmetric to the bit
            let negative = pairs[a].1.as_ref().is_some_and(|p| p.turns < 0.0);
            samples.extend((1..4).map(|k| if negative { b - (b - a) * k / 4 } else { a + (b - a) * k / 4 }));
        }
        samples.sort_unstable();
        samples.dedup();
        for i in samples {
            let Some(reduced) = pairs[i].1.clone() else { continue };
            if let Some(mut p) = check(&reduced, &mut v) {
                p.stable = reduced.stable;
                pairs[i].1 = Some(p);
            }
        }
        for b in buckling_points {
            if let Ok(reduced) = branch.solve(b.turns) {
                check(&reduced, &mut v);
            }
        }
    }
    v.unverified_points = pairs.iter().filter(|q| q.1.as_ref().is_some_and(|p| !p.verified)).count();
    v
}

/// The magnitude of the negative torque at which DNA melts locally, about 10 pN·nm (Bryant et al., Nature 424,
/// 338 (2003)): beyond it a real molecule's negative side is not this model's mirror image.
pub const NEGATIVE_MELTING_TORQUE_PN_NM: f64 = 10.0;

/// The notes that say where the result is outside the model or surprising: a negative extension jump, no
/// buckling point, and the tails outside their reliable regime ([`MIN_RELIABLE_KS`]).
fn explain(scene: &Setup, curve: &mut Curve) {
    let m = &scene.model;
    let show = crate::error::show;
    let (unit, x_of): (&str, fn(&Point) -> f64) = match curve.axis {
        Axis::Turns => ("turns", |p| p.turns),
        Axis::Force => ("pN", |p| p.force_pn),
    };
    let tails = crate::model::terms::Tails::included(m);
    let ks = |p: &Point| m.moroz_nelson.ks(p.force_pn, p.torque_pn_nm).ok();
    for b in &curve.buckling_points {
        if b.extension_jump_nm < 0.0 {
            // the straight branch's torque there is the plectoneme's plus the jump
            let straight_torque = b.torque_plateau_pn_nm + b.torque_jump_pn_nm;
            let why = match m.moroz_nelson.ks(b.force_pn, straight_torque).ok() {
                _ if b.kind == BucklingKind::StabilityLimit => "the straight branch ends there, at its largest link, \
                    where its tails' fluctuation expansion takes the extension to zero (K_s = 1/2, far outside the \
                    expansion's reliable K_s ≥ 2): the jump is an artefact of the model there"
                    .to_string(),
                Some(k) if tails && k < MIN_RELIABLE_KS => format!(
                    "the straight branch there is already shorter than the plectonemic one because its tails are \
                     far outside their reliable regime (K_s ≈ {:.2} < {MIN_RELIABLE_KS}: the fluctuation expansion \
                     overstates the shortening under torque); the jump is an artefact of the model here",
                    k
                ),
                _ => "the straight branch there is already shorter than the plectonemic one".to_string(),
            };
            curve.notes.push(format!(
                "at the buckling point at {} turns{} the extension rises by {} nm instead of falling: {why}",
                show(round_sig(b.turns, 6)),
                if curve.axis == Axis::Force {
                    format!(", {} pN", show(round_sig(b.force_pn, 6)))
                } else {
                    String::new()
                },
                show(round_sig(-b.extension_jump_nm, 4))
            ));
        }
    }
    let already = curve.notes.iter().any(|n| n.starts_with("the plectoneme is already the stable state"));
    if curve.buckling_points.is_empty()
        && curve.grid.len() > 1
        && scene.construction != Construction::Straight
        && !already
    {
        let plect = curve.points.iter().any(|p| p.branch == Branch::Plectoneme);
        // the stable state at each sweep value where both branches exist
        let mut both = curve.points.chunk_by(|a, b| x_of(a) == x_of(b)).filter(|g| g.len() == 2);
        let (mut n_both, mut plect_lower) = (0, 0);
        for g in both.by_ref() {
            n_both += 1;
            plect_lower += g.iter().any(|p| p.branch == Branch::Plectoneme && p.stable) as usize;
        }
        let why = if !plect && !curve.failed.is_empty() {
            format!("the plectonemic branch failed at {} points (listed as failed)", curve.failed.len())
        } else if !plect {
            "there is no plectonemic branch in it".to_string()
        } else if n_both == 0 {
            "the two branches never exist at the same sweep value".to_string()
        } else if plect_lower == n_both {
            "the plectoneme is the stable state wherever both branches exist: the buckling point lies outside \
             the sweep"
                .to_string()
        } else {
            "wherever both branches exist, the straight one has the lower free energy".to_string()
        };
        let failed = if plect && !curve.failed.is_empty() {
            format!(" ({} points failed)", curve.failed.len())
        } else {
            String::new()
        };
        curve.notes.push(format!("no buckling point in the sweep: {why}{failed}"));
    }
    // negative supercoiling: the model is even in ΔLk, DNA is not
    let melting = curve
        .points
        .iter()
        .filter(|p| p.stable && p.turns < 0.0 && p.torque_pn_nm < -NEGATIVE_MELTING_TORQUE_PN_NM)
        .map(|p| p.turns)
        .fold(f64::NEG_INFINITY, f64::max);
    if melting.is_finite() {
        curve.notes.push(format!(
            "at negative turns the model is the mirror image of positive turns, but DNA under a negative torque \
             beyond about −{NEGATIVE_MELTING_TORQUE_PN_NM} pN·nm melts locally instead of twisting further \
             (Bryant et al., Nature 2003), which the model does not include: here the stable state passes that \
             torque from {} turns",
            show(round_sig(melting, 6))
        ));
    }
    // a torque G defines beyond what any straight tail can hold: the state could not be held at its ends
    let over: Vec<&Point> = curve
        .points
        .iter()
        .filter(|p| p.branch == Branch::Plectoneme && p.link_torque_pn_nm.abs() > m.max_torque_pn_nm())
        .collect();
    if let Some(p0) = over.first() {
        let where_ = intervals_at(&curve.grid, over.iter().map(|p| x_of(p)));
        curve.notes.push(format!(
            "the plectonemic state's torque dG/dΔLk/2π (up to {} pN·nm here) exceeds the straight molecule's \
             largest torque ({} pN·nm at {} pN) at {}: no tails could hold it at the bead, so these states are \
             outside what the construction describes",
            show(round_sig(over.iter().map(|p| p.link_torque_pn_nm.abs()).fold(0.0, f64::max), 4)),
            show(round_sig(m.max_torque_pn_nm(), 4)),
            show(p0.force_pn),
            crate::output::text::describe_ranges(&where_, unit)
        ));
    }
    if !tails {
        return;
    }
    let f_min = m.moroz_nelson.min_reliable_force_pn();
    let low: Vec<f64> = curve.points.iter().map(|p| p.force_pn).filter(|&f| f < f_min).collect();
    if !low.is_empty() {
        let at = match curve.axis {
            Axis::Turns => format!("F = {} pN is", show(m.conditions.force_pn)),
            Axis::Force => format!("forces up to {} pN are", show(low.iter().cloned().fold(0.0, f64::max))),
        };
        curve.notes.push(format!(
            "{at} below {} pN, where the tails' fluctuation expansion (Moroz–Nelson, K_s ≥ {MIN_RELIABLE_KS}) \
             holds for this molecule even untwisted: results there are outside the model",
            show(crate::error::round_sig(f_min, 4))
        ));
    }
    for branch in [Branch::Straight, Branch::Plectoneme] {
        let poor: Vec<&Point> = curve
            .points
            .iter()
            .filter(|p| {
                p.branch == branch && p.force_pn >= f_min && ks(p).is_some_and(|k| k < MIN_RELIABLE_KS)
            })
            .collect();
        if poor.is_empty() {
            continue;
        }
        let where_ = intervals_at(&curve.grid, poor.iter().map(|p| x_of(p)));
        let stable = poor.iter().filter(|p| p.stable).count();
        let which = if stable == 0 { " (all metastable there)" } else { "" };
        let tmax = m.moroz_nelson.max_reliable_torque_pn_nm(poor[0].force_pn);
        curve.notes.push(format!(
            "the {} branch's tails are outside their reliable regime (K_s < {MIN_RELIABLE_KS}, torque above \
             {} pN·nm at {} pN) at {}{which}: their extension is not reliable there",
            branch.adjective(),
            show(round_sig(tmax, 4)),
            show(poor[0].force_pn),
            crate::output::text::describe_ranges(&where_, unit),
        ));
    }
}

/// The curve a scene's sweep asks for ([`Scene::build`](crate::scene::Scene::build)'s plan): [`compute`] over
/// its turns, or [`compute_force_sweep`] over its forces at its fixed turns.
pub fn compute_plan(setup: &Setup, plan: &crate::scene::Plan, progress: &mut dyn FnMut(usize)) -> Curve {
    // the ensemble (if asked for) is independent of the sharp curve: it runs on the thread pool while this thread
    // computes the sharp curve (which reports the progress)
    let mut ensemble = None;
    let mut curve = rayon::in_place_scope(|scope| {
        if let Some(options) = setup.ensemble {
            let ensemble = &mut ensemble;
            scope.spawn(move |_| {
                *ensemble = Some(match plan.axis {
                    Axis::Turns => crate::ensemble::sweep::turns_sweep(&setup.model, options, &plan.values),
                    Axis::Force => {
                        crate::ensemble::sweep::force_sweep(setup, options, plan.at_turns, &plan.values)
                    }
                });
            });
        }
        match plan.axis {
            Axis::Turns => compute(setup, &plan.values, progress),
            Axis::Force => compute_force_sweep(setup, plan.at_turns, &plan.values, progress),
        }
    });
    curve.ensemble = ensemble;
    curve
}

/// The force–extension curve at fixed ΔLk = `turns` over `forces` in pN (any order; computed ascending): at
/// each force both branches ([`compute`] at that force, so the same equilibria as a turns sweep there), and
/// the forces where the stable branch changes, located by Newton on ΔG(F) = G_p − G_s with the exact
/// dΔG/dF = −(z_p − z_s) (the envelope theorem: dG/dF = −extension at an equilibrium) or, where a branch ends,
/// by bisection on its existence. `progress` is called with the number of forces done.
pub fn compute_force_sweep(
    setup: &Setup,
    turns: f64,
    forces: &[f64],
    progress: &mut dyn FnMut(usize),
) -> Curve {
    let mut grid: Vec<f64> = forces.to_vec();
    grid.sort_by(f64::total_cmp);
    let mut failed = Vec::new();
    let mut pairs = Vec::with_capacity(grid.len());
    let mut reasons: Vec<(usize, Branch, String)> = Vec::new();
    let at = |f: f64| -> Result<Curve, SolveError> {
        let s = setup.with_force(f).map_err(|e| SolveError::InvalidScene(e.to_string()))?;
        Ok(compute(&s, &[turns], &mut |_| {}))
    };
    // each force is independent: all cores, the results in the grid's order (identical to a serial run)
    use rayon::prelude::*;
    let solved: Vec<_> = grid
        .par_iter()
        .map(|&f| {
            setup
                .with_force(f)
                .map_err(|e| SolveError::InvalidScene(e.to_string()))
                .map(|s| compute_with_reasons(&s, &[turns], &mut |_| {}))
        })
        .collect();
    for (i, one) in solved.into_iter().enumerate() {
        match one {
            Ok((c, why)) => {
                let s = c.points.iter().find(|p| p.branch == Branch::Straight).cloned();
                let p = c.points.iter().find(|p| p.branch == Branch::Plectoneme).cloned();
                reasons.extend(why.iter().map(|(_, b, w)| (i, *b, in_words(w))));
                failed.extend(c.failed);
                pairs.push((s, p));
            }
            Err(e) => {
                for b in [Branch::Straight, Branch::Plectoneme] {
                    reasons.push((i, b, in_words(&e)));
                }
                pairs.push((None, None));
            }
        }
        progress(i + 1);
    }
    if turns == 0.0 {
        // the plectoneme needs added turns, whatever the force: said once, not per force
        reasons.retain(|r| r.1 != Branch::Plectoneme);
        reasons.push((
            0,
            Branch::Plectoneme,
            "at zero added turns no plectoneme forms (it holds added link)".into(),
        ));
    }
    let reason = |i: usize, b: Branch| reasons.iter().find(|r| r.0 == i && r.1 == b).map(|r| r.2.clone());
    let mut notes = absence_notes(&grid, &pairs, &reason, "pN", true);
    mark_stability(&mut pairs);
    let mut buckling_points = Vec::new();
    for w in 0..grid.len().saturating_sub(1) {
        let (a, b) = (&pairs[w], &pairs[w + 1]);
        let stable_branch = |q: &(Option<Point>, Option<Point>)| {
            q.0.as_ref()
                .filter(|p| p.stable)
                .map(|_| Branch::Straight)
                .or(q.1.as_ref().map(|_| Branch::Plectoneme))
        };
        let (sa, sb) = (stable_branch(a), stable_branch(b));
        if sa.is_none() || sb.is_none() || sa == sb {
            continue;
        }
        let (lo, hi) = (grid[w], grid[w + 1]);
        let both = |q: &(Option<Point>, Option<Point>)| q.0.is_some() && q.1.is_some();
        let r = if both(a) && both(b) {
            // G_p − G_s rises across the bracket where the plectoneme is the stable state at its low end
            let rising = a.1.as_ref().is_some_and(|p| p.stable);
            force_crossing(&at, lo, hi, rising, setup.model.dna.length_nm)
        } else {
            force_limit(&at, lo, hi)
        };
        match r {
            Ok(k) => buckling_points.push(k),
            Err(e) => notes.push(format!(
                "the buckling force between {} and {} pN could not be located: {}",
                crate::error::show(lo),
                crate::error::show(hi),
                in_words(&e)
            )),
        }
    }
    let mut curve = assemble(Axis::Force, grid, pairs, failed, buckling_points, notes);
    explain(setup, &mut curve);
    curve
}

/// Both branches at one force, as a straight state and a plectonemic point (an error if either is missing).
fn both_at(c: &Curve) -> Result<(Point, Point), SolveError> {
    let find = |b: Branch| c.points.iter().find(|p| p.branch == b).cloned();
    match (find(Branch::Straight), find(Branch::Plectoneme)) {
        (Some(s), Some(p)) => Ok((s, p)),
        _ => Err(SolveError::Domain(crate::DomainError::new(
            "compute_force_sweep",
            "force_pn",
            c.points.first().map_or(f64::NAN, |p| p.force_pn),
            "a force where both branches exist",
        ))),
    }
}

/// The transition record of a force sweep from both branches at the force of the transition.
fn force_transition(kind: BucklingKind, s: &Point, p: &Point) -> Buckling {
    jumps(kind, p.turns, (s.extension_nm, s.torque_pn_nm), p)
}

/// The force in (lo, hi) where G_p − G_s changes sign, by bracketed Newton with dΔG/dF = −(z_p − z_s).
fn force_crossing(
    at: &dyn Fn(f64) -> Result<Curve, SolveError>,
    lo: f64,
    hi: f64,
    rising: bool,
    length_nm: f64,
) -> Result<Buckling, SolveError> {
    let (_, (s, p), _) = crate::numerics::bracketed_root(
        |f| {
            let (s, p) = both_at(&at(f)?)?;
            let d = p.free_energy_pn_nm - s.free_energy_pn_nm;
            Ok((d, -(p.extension_nm - s.extension_nm), (s, p)))
        },
        lo,
        hi,
        0.5 * (lo + hi),
        rising,
        // G is of order F·L: its crossing to 1e-10 of that, the force to 1e-12 relative
        1e-10 * hi * length_nm,
        1e-12 * hi,
        "buckling force",
    )?;
    Ok(force_transition(BucklingKind::FreeEnergyCrossing, &s, &p))
}

/// Where a branch ends inside (lo, hi), by bisection on where both branches exist: the stability limit of a
/// force sweep, with both branches at the force nearest the end where both exist.
fn force_limit(
    at: &dyn Fn(f64) -> Result<Curve, SolveError>,
    lo: f64,
    hi: f64,
) -> Result<Buckling, SolveError> {
    let exists_both = |f: f64| at(f).and_then(|c| both_at(&c)).ok();
    let (mut a, mut b) = (lo, hi);
    let (good_at_lo, mut keep) = (exists_both(lo).is_some(), None);
    for _ in 0..60 {
        let mid = 0.5 * (a + b);
        let r = exists_both(mid);
        if r.is_some() == good_at_lo {
            a = mid;
            if r.is_some() {
                keep = r;
            }
        } else {
            b = mid;
            if r.is_some() {
                keep = r;
            }
        }
        if b - a <= 1e-12 * b {
            break;
        }
    }
    let (s, p) = keep.or_else(|| exists_both(a)).or_else(|| exists_both(b)).ok_or_else(|| {
        SolveError::Domain(crate::DomainError::new(
            "compute_force_sweep",
            "force_pn",
            a,
            "a force near the branch's end where both branches exist",
        ))
    })?;
    // where the branches meet without jumps (Marko's plateau starting) the transition is continuous
    let meet = (s.extension_nm - p.extension_nm).abs() <= 1e-9 * s.extension_nm.abs().max(1.0)
        && (s.torque_pn_nm - p.torque_pn_nm).abs() <= 1e-9 * s.torque_pn_nm.abs().max(1.0);
    let kind = if meet { BucklingKind::Continuous } else { BucklingKind::StabilityLimit };
    Ok(force_transition(kind, &s, &p))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(n: f64, branch: Branch) -> Point {
        Point {
            turns: n,
            force_pn: 1.0,
            branch,
            extension_nm: 1.0,
            torque_pn_nm: 1.0,
            link_torque_pn_nm: 1.0,
            radius_nm: None,
            pitch_angle_deg: None,
            plectoneme_turns: 0.0,
            plectoneme_length_nm: 0.0,
            free_energy_pn_nm: 0.0,
            slope_nm_per_turn: 0.0,
            stable: true,
            verified: true,
            terms: vec![],
            residuals: vec![],
            paper_closures: vec![],
        }
    }

    #[test]
    fn a_failed_point_is_reported_not_dropped_and_an_absent_branch_is_not_a_failure() {
        let turns = [1.0, 2.0, 3.0];
        let mut failed = Vec::new();
        let mut straight = |n: f64| Ok(point(n, Branch::Straight));
        let mut plect = |n: f64| match n {
            1.0 => Err(SolveError::Domain(crate::DomainError::new("t", "turns", n, "absent"))),
            2.0 => Err(SolveError::NotConverged {
                iterations: 7,
                kkt_residual: 1e-3,
                constraint_residual: 2e-4,
                reason: "test".into(),
            }),
            _ => Ok(point(n, Branch::Plectoneme)),
        };
        let mut done = 0;
        let pairs =
            sweep(&turns, 1.0, &mut straight, &mut plect, &mut failed, &mut Vec::new(), &mut |k| done = k);
        assert_eq!(done, 3);
        assert_eq!(pairs.len(), 3);
        assert!(pairs[0].1.is_none() && pairs[1].1.is_none() && pairs[2].1.is_some());
        assert_eq!(failed.len(), 1);
        assert_eq!((failed[0].turns, failed[0].branch), (2.0, Branch::Plectoneme));
        assert!(failed[0].reason.contains("KKT residual 1e-3"), "{}", failed[0].reason);
    }
}
