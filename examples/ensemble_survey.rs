//! The thermal ensemble near buckling beside the sharp (zero-width) transition of the same model, over force,
//! salt and length, and its sensitivity to how the ensemble counts states. For each scene (the default scene:
//! coexistence construction with every thermal term, L = 1430 nm, Kb = 175, Kt = 411 pN·nm², 0.14 M, 3 pN,
//! with one key changed) the sharp model's curve (`curve::compute`: 0 to 0.12·Lk0 in steps of 0.5 turns to
//! find it, then ΔLk_b ± 4 turns in steps of 0.25) gives the buckling point ΔLk_b, its extension jump and the
//! post-buckling slope; the ensemble (`ensemble::Ensemble`, default options unless
//! stated) is swept over ΔLk_b ± 4 turns in steps of 0.25 (extended in the same steps until P(n ≥ 1) runs
//! from below 0.05 to above 0.95), and `ensemble::transitions` gives where P(n ≥ 1) = ½, the jump between the
//! two levels there, the hopping window 0.1 < P < 0.9, its width and the two-state estimate of the width.
//! ⟨n⟩ is the mean number of plectonemes 2 turns past P = ½.
//!
//! Tables (markdown, on stdout):
//! 1. force at 0.14 M, L = 1430 nm: F = 0.5, 1, 2, 3, 4, 5 pN;
//! 2. salt at 3 pN: 0.02, 0.05, 0.1, 0.14, 0.3, 0.5 M;
//! 3. length at 3 pN, 0.14 M: L = 1000 … 5000 nm, with σ = ΔLk/Lk0 and the ensemble's shift from the sharp
//!    buckling point;
//! 4. sensitivity at the default scene: the measure length ℓ = 1, 3.4, 10 nm; one plectoneme at most, without
//!    and with the position entropy; the default options.
//!
//! Writes every row, every column, to `out/examples/ensemble_survey.csv`, and prints the run time.
//!
//! Run: `cargo run --release --example ensemble_survey`
use plectoneme::curve::{compute, Buckling, Curve};
use plectoneme::ensemble::{transitions, Ensemble, EnsembleOptions, EnsemblePoint, Transition};
use plectoneme::scene::{builtin, load};
use std::fmt::Write as _;
use std::time::Instant;

/// The ensemble sweep's step in turns, and how far it reaches on each side of the sharp buckling point.
const STEP: f64 = 0.25;
const HALF_SPAN: f64 = 4.0;
/// The sweep is extended (in steps of [`STEP`]) until P(n ≥ 1) is below the first and above the second at its
/// ends, at most [`MAX_EXTRA`] steps on each side.
const P_ENDS: (f64, f64) = (0.05, 0.95);
const MAX_EXTRA: usize = 80;
/// ⟨n⟩ is taken this many turns past P = ½.
const PAST: f64 = 2.0;
/// The sharp model's coarse sweep (to locate buckling): 0 to this σ, in steps of [`COARSE_STEP`] turns.
const COARSE_SIGMA: f64 = 0.12;
const COARSE_STEP: f64 = 0.5;
/// Where the sweep's points are truncated at N plectonemes with weight, the transition is recomputed with this N.
const MAX_N: usize = 64;

/// The sharp model's buckling point.
#[derive(Debug, Clone, Copy)]
struct Sharp {
    turns: f64,
    jump_nm: f64,
    slope_nm_per_turn: f64,
    torque_jump_pn_nm: f64,
}

/// The ensemble's transition and what else a row shows.
#[derive(Debug, Clone, Copy)]
struct Ens {
    t: Transition,
    /// ⟨n⟩ and P(n ≥ 1) at ΔLk(P = ½) + [`PAST`].
    n_past: f64,
    p_past: f64,
    /// The ensemble sweep's points and range.
    points: usize,
    range: (f64, f64),
    /// The largest P(n = N) over the sweep's points that are truncated at N plectonemes (0 if none).
    p_top: f64,
}

/// One scene of the survey.
struct Row {
    table: &'static str,
    label: String,
    lk0: f64,
    sharp: Result<Sharp, String>,
    ens: Result<Ens, String>,
    notes: Vec<String>,
}

fn sharp_from(b: &Buckling) -> Sharp {
    Sharp {
        turns: b.turns,
        jump_nm: b.extension_jump_nm,
        slope_nm_per_turn: b.slope_nm_per_turn,
        torque_jump_pn_nm: b.torque_jump_pn_nm,
    }
}

fn failures(c: &Curve, what: &str, notes: &mut Vec<String>) {
    if let Some(f) = c.failed.first() {
        notes.push(format!(
            "sharp {what} sweep: {} failed point(s), first at {} turns: {}",
            c.failed.len(),
            f.turns,
            f.reason
        ));
    }
}

/// The grid from `a` to `b` in steps of [`STEP`] (both included, positive turns only).
fn grid(a: f64, b: f64) -> Vec<f64> {
    let n = ((b - a) / STEP).round() as i64;
    (0..=n).map(|i| a + i as f64 * STEP).filter(|&t| t > 0.0).collect()
}

/// The ensemble sweep around `centre` (extended until P runs from below 0.05 to above 0.95) and its transition.
fn ensemble_transition(ens: &Ensemble, centre: f64, notes: &mut Vec<String>) -> Result<Ens, String> {
    let mut pts: Vec<EnsemblePoint> = Vec::new();
    // the points where `Ensemble::at` failed: (turns, why)
    let mut failed: Vec<(f64, String)> = Vec::new();
    let at = |t: f64, failed: &mut Vec<(f64, String)>| match ens.at(t) {
        Ok(p) => Some(p),
        Err(e) => {
            failed.push((t, e.to_string()));
            None
        }
    };
    for t in grid(centre - HALF_SPAN, centre + HALF_SPAN) {
        pts.extend(at(t, &mut failed));
    }
    // extend below while the lowest point is not below P = 0.05, above while the highest is not above 0.95
    for _ in 0..MAX_EXTRA {
        let Some(first) = pts.first() else { break };
        let t = first.turns - STEP;
        if first.p_plectoneme < P_ENDS.0 || t <= 0.0 {
            break;
        }
        let Some(p) = at(t, &mut failed) else { break };
        pts.insert(0, p);
    }
    for _ in 0..MAX_EXTRA {
        let Some(last) = pts.last() else { break };
        if last.p_plectoneme > P_ENDS.1 {
            break;
        }
        let t = last.turns + STEP;
        let Some(p) = at(t, &mut failed) else { break };
        pts.push(p);
    }
    if let Some((t, why)) = failed.first() {
        let (lo, hi) =
            failed.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (t, _)| (a.min(*t), b.max(*t)));
        let table = ens.table_range_pn_nm().map_or_else(String::new, |(a, b)| {
            let star = ens.phase().map_or(f64::NAN, |p| p.torque_pn_nm);
            format!(" (helix table {a:.3}–{b:.3} pN·nm, τ* = {star:.3} pN·nm)")
        });
        notes.push(format!(
            "`Ensemble::at` failed at {} of {} sweep points, {lo:.2}–{hi:.2} turns{table}; at {t:.2} turns: {why}",
            failed.len(),
            failed.len() + pts.len()
        ));
    }
    if pts.is_empty() {
        return Err("no ensemble point".into());
    }
    let truncated: Vec<&EnsemblePoint> = pts.iter().filter(|p| p.truncated).collect();
    let n = ens.options().max_plectonemes;
    let mut p_top = 0.0;
    if !truncated.is_empty() {
        let (at_turns, top) = truncated
            .iter()
            .filter_map(|p| p.states.iter().find(|s| s.plectonemes == n).map(|s| (p.turns, s.probability)))
            .fold((f64::NAN, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        p_top = top;
        let design = if n == 1 { " (N = 1 by design)" } else { "" };
        notes.push(format!(
            "{} of {} ensemble points truncated at N = {n} plectonemes{design}: P(n = {n}) up to {top:.2e} \
             (at {at_turns:.2} turns)",
            truncated.len(),
            pts.len()
        ));
    }
    let neglected = pts.iter().map(|p| p.neglected_weight).fold(0.0, f64::max);
    if neglected > 1e-8 {
        notes.push(format!("largest neglected weight {neglected:.1e}"));
    }
    let range = (pts[0].turns, pts[pts.len() - 1].turns);
    let (found, tnotes) = transitions(ens, &pts);
    notes.extend(tnotes);
    let t = *found.iter().find(|t| t.turns_at_half > 0.0).ok_or_else(|| {
        format!(
            "no transition in {:.2}–{:.2} turns (P {:.3}–{:.3})",
            range.0,
            range.1,
            pts[0].p_plectoneme,
            pts[pts.len() - 1].p_plectoneme
        )
    })?;
    let past = ens.at(t.turns_at_half + PAST).map_err(|e| format!("ensemble past the window: {e}"))?;
    Ok(Ens { t, n_past: past.plectonemes_mean, p_past: past.p_plectoneme, points: pts.len(), range, p_top })
}

/// The sharp model and the ensemble of the default scene with `overrides`.
fn survey(table: &'static str, label: String, overrides: &[String], options: EnsembleOptions) -> Row {
    let mut notes = Vec::new();
    let text = builtin("default").expect("the default scene");
    let built = load(text, overrides).map_err(|e| e.to_string()).and_then(|s| {
        let lk0 = s.dna.relaxed_link();
        s.build().map(|(setup, _)| (setup, lk0)).map_err(|e| e.to_string())
    });
    let (setup, lk0) = match built {
        Ok(b) => b,
        Err(e) => {
            return Row { table, label, lk0: f64::NAN, sharp: Err(e.clone()), ens: Err(e), notes };
        }
    };
    // the sharp model: a coarse sweep locates buckling, then ΔLk_b ± 4 turns in steps of 0.25
    let coarse: Vec<f64> =
        (0..=((COARSE_SIGMA * lk0 / COARSE_STEP).ceil() as usize)).map(|i| i as f64 * COARSE_STEP).collect();
    let c = compute(&setup, &coarse, &mut |_| {});
    failures(&c, "coarse", &mut notes);
    let sharp = match c.buckling {
        None => Err(format!("no sharp buckling in 0–{:.1} turns", coarse[coarse.len() - 1])),
        Some(b0) => {
            let fine = compute(&setup, &grid(b0.turns - HALF_SPAN, b0.turns + HALF_SPAN), &mut |_| {});
            failures(&fine, "fine", &mut notes);
            match fine.buckling {
                Some(b) => {
                    if (b.turns - b0.turns).abs() > 1e-6 {
                        notes.push(format!(
                            "sharp buckling {:.6} (fine sweep) vs {:.6} (coarse sweep)",
                            b.turns, b0.turns
                        ));
                    }
                    Ok(sharp_from(&b))
                }
                None => {
                    notes.push("the fine sharp sweep found no buckling: the coarse sweep's is shown".into());
                    Ok(sharp_from(&b0))
                }
            }
        }
    };
    let centre = match &sharp {
        Ok(s) => Ok(s.turns),
        Err(e) => Err(e.clone()),
    };
    let ens = centre.and_then(|centre| {
        let e = Ensemble::new(&setup.model, options).map_err(|e| format!("Ensemble::new: {e}"))?;
        if let Err(why) = e.phase() {
            notes.push(format!("no plectoneme phase: {why}"));
        }
        let found = ensemble_transition(&e, centre, &mut notes)?;
        // truncation with weight: the transition again with the most plectonemes the ensemble allows
        if found.p_top > 1e-6 && options.max_plectonemes > 1 && options.max_plectonemes < MAX_N {
            let wide = EnsembleOptions { max_plectonemes: MAX_N, ..options };
            let check = Ensemble::new(&setup.model, wide)
                .map_err(|e| e.to_string())
                .and_then(|e| ensemble_transition(&e, centre, &mut Vec::new()));
            notes.push(match check {
                Ok(w) => format!(
                    "with N = {MAX_N}: ΔLk(P=½) {:+.2e} turns, jump {:+.2e} nm, width {:+.2e} turns, ⟨n⟩ at ½+{PAST} \
                     {:+.2e} (differences from N = {})",
                    w.t.turns_at_half - found.t.turns_at_half,
                    w.t.jump_nm - found.t.jump_nm,
                    w.t.hopping_width_turns - found.t.hopping_width_turns,
                    w.n_past - found.n_past,
                    options.max_plectonemes
                ),
                Err(e) => format!("with N = {MAX_N}: {e}"),
            });
        }
        Ok(found)
    });
    Row { table, label, lk0, sharp, ens, notes }
}

fn f(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite()).map_or_else(|| "—".into(), |x| format!("{x:.digits$}"))
}

fn sharp_of(r: &Row) -> Option<Sharp> {
    r.sharp.as_ref().ok().copied()
}

fn ens_of(r: &Row) -> Option<Ens> {
    r.ens.as_ref().ok().copied()
}

/// The force and salt tables' row.
fn print_transition_row(r: &Row) {
    let s = sharp_of(r);
    let e = ens_of(r);
    let ratio = match (s, e) {
        (Some(s), Some(e)) => Some(e.t.jump_nm / s.slope_nm_per_turn.abs()),
        _ => None,
    };
    let window = e.map_or_else(
        || "—".into(),
        |e| format!("[{:.3}, {:.3}]", e.t.hopping_window_turns[0], e.t.hopping_window_turns[1]),
    );
    println!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        r.label,
        f(s.map(|s| s.turns), 3),
        f(s.map(|s| s.jump_nm), 1),
        f(s.map(|s| s.slope_nm_per_turn), 1),
        f(e.map(|e| e.t.turns_at_half), 3),
        f(e.map(|e| e.t.jump_nm), 1),
        f(ratio, 2),
        window,
        f(e.map(|e| e.t.hopping_width_turns), 3),
        f(e.map(|e| e.t.two_state_width_turns), 3),
        f(e.map(|e| e.n_past), 3),
    );
}

fn transition_header(x: &str) {
    println!(
        "| {x} | sharp ΔLk_b | sharp jump (nm) | sharp slope (nm/turn) | ens. ΔLk(P=½) | ens. jump (nm) | \
         ens. jump/\\|slope\\| (turns) | window P=0.1–0.9 (turns) | width (turns) | two-state width (turns) | \
         ⟨n⟩ at ½+{PAST} |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
}

fn csv_row(csv: &mut String, r: &Row, default_half: Option<f64>) {
    let s = sharp_of(r);
    let e = ens_of(r);
    let o = |v: Option<f64>| v.filter(|x| x.is_finite()).map(|x| x.to_string()).unwrap_or_default();
    let error = match (&r.sharp, &r.ens) {
        (Err(a), _) => a.clone(),
        (_, Err(b)) => b.clone(),
        _ => String::new(),
    };
    let notes = r.notes.join("; ");
    writeln!(
        csv,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\",\"{}\"",
        r.table,
        r.label.replace(',', ";"),
        o(Some(r.lk0)),
        o(s.map(|s| s.turns)),
        o(s.map(|s| s.turns / r.lk0)),
        o(s.map(|s| s.jump_nm)),
        o(s.map(|s| s.slope_nm_per_turn)),
        o(s.map(|s| s.torque_jump_pn_nm)),
        o(e.map(|e| e.t.turns_at_half)),
        o(e.map(|e| e.t.turns_at_half / r.lk0)),
        o(s.zip(e).map(|(s, e)| e.t.turns_at_half - s.turns)),
        o(e.zip(default_half).map(|(e, d)| e.t.turns_at_half - d)),
        o(e.map(|e| e.t.jump_nm)),
        o(s.zip(e).map(|(s, e)| e.t.jump_nm / s.slope_nm_per_turn.abs())),
        o(e.map(|e| e.t.hopping_window_turns[0])),
        o(e.map(|e| e.t.hopping_window_turns[1])),
        o(e.map(|e| e.t.hopping_width_turns)),
        o(e.map(|e| e.t.two_state_width_turns)),
        o(e.map(|e| e.t.torque_jump_pn_nm)),
        o(e.and_then(|e| e.t.peak_separation_nm)),
        o(e.map(|e| e.n_past)),
        o(e.map(|e| e.p_past)),
        o(e.map(|e| e.points as f64)),
        o(e.map(|e| e.range.0)),
        o(e.map(|e| e.range.1)),
        error.replace('"', "'"),
        notes.replace('"', "'"),
    )
    .expect("writing to a String");
}

fn print_notes(rows: &[Row]) {
    let mut any = false;
    for r in rows {
        let mut lines: Vec<String> = r.notes.clone();
        if let Err(e) = &r.sharp {
            lines.push(format!("sharp: {e}"));
        } else if let Err(e) = &r.ens {
            lines.push(format!("ensemble: {e}"));
        }
        if let Some(e) = ens_of(r) {
            if e.p_past < 0.99 {
                lines.push(format!("P(n ≥ 1) = {:.4} only at ΔLk(P=½) + {PAST}", e.p_past));
            }
        }
        for l in lines {
            if !any {
                println!();
                any = true;
            }
            println!("- {}: {l}", r.label);
        }
    }
}

/// One table of the survey: a row for each value of the scene key `key`, timed into `timings`.
fn scan(
    table: &'static str,
    key: &str,
    values: &[f64],
    options: EnsembleOptions,
    timings: &mut Vec<(&'static str, f64)>,
) -> Vec<Row> {
    let t = Instant::now();
    let rows =
        values.iter().map(|&x| survey(table, format!("{x}"), &[format!("{key}={x:?}")], options)).collect();
    timings.push((table, t.elapsed().as_secs_f64()));
    rows
}

/// A table of transitions (one row each, with its csv row) and the rows' notes.
fn transition_table(csv: &mut String, rows: &[Row], x: &str) {
    transition_header(x);
    for r in rows {
        print_transition_row(r);
        csv_row(csv, r, None);
    }
    print_notes(rows);
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let t0 = Instant::now();
    let default = EnsembleOptions::default();
    let mut csv = String::from(
        "# ensemble_survey: the sharp model's buckling vs the thermal ensemble's transition (default scene: \
         coexistence, L = 1430 nm, Kb 175, Kt 411, 3 pN, 0.14 M, 298.15 K)\n\
         # turns in turns, lengths in nm, torques in pN·nm; shift = ensemble P=1/2 minus sharp buckling; \
         shift_vs_default (sensitivity only) = minus the default options' P=1/2; n_past, p_past at P=1/2 + 2 turns\n\
         table,case,lk0_turns,sharp_turns,sharp_sigma,sharp_jump_nm,sharp_slope_nm_per_turn,\
         sharp_torque_jump_pn_nm,ens_turns_half,ens_sigma_half,shift_turns,shift_vs_default_turns,ens_jump_nm,\
         ens_jump_over_abs_slope_turns,window_lo_turns,window_hi_turns,width_turns,two_state_width_turns,\
         ens_torque_jump_pn_nm,peak_separation_nm,n_mean_past,p_past,ens_points,ens_from_turns,ens_to_turns,error,notes\n",
    );
    let mut timings = Vec::new();

    // 1. force
    let rows = scan("force", "conditions.force_pn", &[0.5, 1.0, 2.0, 3.0, 4.0, 5.0], default, &mut timings);
    println!("## 1. Force (0.14 M, L = 1430 nm, Kb 175, Kt 411 pN·nm²)\n");
    transition_table(&mut csv, &rows, "F (pN)");

    // 2. salt
    let rows =
        scan("salt", "conditions.salt_molar", &[0.02, 0.05, 0.1, 0.14, 0.3, 0.5], default, &mut timings);
    println!("\n## 2. Salt (3 pN, L = 1430 nm)\n");
    transition_table(&mut csv, &rows, "salt (M)");

    // 3. length
    let rows =
        scan("length", "dna.length_nm", &[1000.0, 2000.0, 3000.0, 4000.0, 5000.0], default, &mut timings);
    println!("\n## 3. Length (3 pN, 0.14 M)\n");
    println!(
        "| L (nm) | Lk0 (turns) | sharp ΔLk_b | sharp σ_b | ens. ΔLk(P=½) | ens. σ(P=½) | shift ens. − sharp \
         (turns) | sharp jump (nm) | ens. jump (nm) | width (turns) | two-state width (turns) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let s = sharp_of(r);
        let e = ens_of(r);
        println!(
            "| {} | {:.1} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.label,
            r.lk0,
            f(s.map(|s| s.turns), 3),
            f(s.map(|s| s.turns / r.lk0), 5),
            f(e.map(|e| e.t.turns_at_half), 3),
            f(e.map(|e| e.t.turns_at_half / r.lk0), 5),
            f(s.zip(e).map(|(s, e)| e.t.turns_at_half - s.turns), 3),
            f(s.map(|s| s.jump_nm), 1),
            f(e.map(|e| e.t.jump_nm), 1),
            f(e.map(|e| e.t.hopping_width_turns), 3),
            f(e.map(|e| e.t.two_state_width_turns), 3),
        );
        csv_row(&mut csv, r, None);
    }
    print_notes(&rows);

    // 4. sensitivity
    let t = Instant::now();
    let variants: [(&str, EnsembleOptions); 6] = [
        ("ℓ = 1 nm", EnsembleOptions { measure_length_nm: 1.0, ..default }),
        ("ℓ = 3.4 nm", EnsembleOptions { measure_length_nm: 3.4, ..default }),
        ("ℓ = 10 nm", EnsembleOptions { measure_length_nm: 10.0, ..default }),
        (
            "N = 1, no position entropy",
            EnsembleOptions { max_plectonemes: 1, position_entropy: false, ..default },
        ),
        (
            "N = 1, position entropy",
            EnsembleOptions { max_plectonemes: 1, position_entropy: true, ..default },
        ),
        ("default (ℓ = 3.4 nm, N = 16, position entropy)", default),
    ];
    let rows: Vec<Row> =
        variants.iter().map(|(name, o)| survey("sensitivity", (*name).to_string(), &[], *o)).collect();
    timings.push(("sensitivity", t.elapsed().as_secs_f64()));
    let default_half = ens_of(&rows[rows.len() - 1]).map(|e| e.t.turns_at_half);
    println!("\n## 4. Sensitivity to the ensemble's counting (default scene: 3 pN, 0.14 M, L = 1430 nm)\n");
    if let Some(s) = sharp_of(&rows[0]) {
        println!(
            "Sharp model: ΔLk_b = {:.3} turns, jump {:.1} nm, slope {:.1} nm/turn, torque jump {:.2} pN·nm.\n",
            s.turns, s.jump_nm, s.slope_nm_per_turn, s.torque_jump_pn_nm
        );
    }
    println!(
        "| ensemble options | ens. ΔLk(P=½) | shift vs sharp (turns) | shift vs default (turns) | ens. jump (nm) | \
         width (turns) | two-state width (turns) | ⟨n⟩ at ½+{PAST} |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let s = sharp_of(r);
        let e = ens_of(r);
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            r.label,
            f(e.map(|e| e.t.turns_at_half), 3),
            f(s.zip(e).map(|(s, e)| e.t.turns_at_half - s.turns), 3),
            f(e.zip(default_half).map(|(e, d)| e.t.turns_at_half - d), 3),
            f(e.map(|e| e.t.jump_nm), 1),
            f(e.map(|e| e.t.hopping_width_turns), 3),
            f(e.map(|e| e.t.two_state_width_turns), 3),
            f(e.map(|e| e.n_past), 3),
        );
        csv_row(&mut csv, r, default_half);
    }
    print_notes(&rows);

    std::fs::create_dir_all("out/examples")?;
    std::fs::write("out/examples/ensemble_survey.csv", csv)?;
    let total = t0.elapsed().as_secs_f64();
    let parts: Vec<String> = timings.iter().map(|(n, s)| format!("{n} {s:.1} s")).collect();
    println!("\nwrote out/examples/ensemble_survey.csv; run time {total:.1} s ({})", parts.join(", "));
    Ok(())
}
