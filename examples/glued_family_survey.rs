//! The survey of the zero-temperature glued family's free-energy minimum (`docs/model.md` §3): L = 1000 nm,
//! Kb = 205, Kt = 431 pN·nm², F = 0.5, 1, 2, 3, 4 pN, ΔLk = 1.2 to 10 in steps of 0.1 (445 scenes). For each
//! scene: a minimum (with m > 0 or m → 0, on which tangency root), or the typed error and its kind.
//!
//! Run: `cargo run --release --example glued_family_survey`
use plectoneme::constructions::glued;
use plectoneme::prelude::*;
use std::collections::BTreeMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dna = Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 };
    let (_, s1_fold) = glued::fold()?;
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut iterations = Vec::new();
    let t0 = std::time::Instant::now();
    println!("| F (pN) | ΔLk with m > 0 (second root) | ΔLk with m → 0 (loop state) | errors |");
    println!("|---|---|---|---|");
    for f in [0.5, 1.0, 2.0, 3.0, 4.0] {
        let model = Model::elastic(dna, f)?;
        let (mut plect, mut plain, mut errs) = (Vec::new(), Vec::new(), Vec::new());
        for k in 12..=100 {
            let turns = 0.1 * k as f64;
            let kind = match glued::minimize(&model, turns, None, SqpOptions::default()) {
                Ok(e) => {
                    iterations.push(e.iterations);
                    let s1 =
                        e.unknowns.iter().find(|u| u.0 == "s1_nm").map_or(0.0, |u| u.1) / model.lambda_nm();
                    let root = if s1 > s1_fold { "second root" } else { "first root" };
                    if e.plectoneme_turns > 1e-6 {
                        plect.push(turns);
                        format!("minimum, m > 0, {root}")
                    } else {
                        plain.push(turns);
                        "minimum, m → 0 (the plain end loop; its cut is immaterial)".to_string()
                    }
                }
                Err(SolveError::Domain(d)) => {
                    errs.push(turns);
                    if d.range.contains("extreme cut") {
                        "typed error: G lowest at the family's edge".to_string()
                    } else {
                        format!("typed error: {}", d.range.chars().take(60).collect::<String>())
                    }
                }
                Err(e) => {
                    errs.push(turns);
                    format!("solver error: {}", e.to_string().chars().take(60).collect::<String>())
                }
            };
            *counts.entry(kind).or_default() += 1;
        }
        let span = |v: &[f64]| match (v.first(), v.last()) {
            (Some(a), Some(b)) => format!("{a:.1}–{b:.1} ({})", v.len()),
            _ => "none".into(),
        };
        println!("| {f} | {} | {} | {} |", span(&plect), span(&plain), span(&errs));
    }
    println!("\n| outcome | scenes |\n|---|---|");
    for (k, n) in &counts {
        println!("| {k} | {n} |");
    }
    iterations.sort();
    if let (Some(lo), Some(hi)) = (iterations.first(), iterations.last()) {
        println!(
            "\nSQP iterations {lo}–{hi} (median {}); {:.2} s in all",
            iterations[iterations.len() / 2],
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
