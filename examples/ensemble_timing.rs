//! The cost of the thermal ensemble against the sharp curve (`docs/performance.md`, issue 15): a 200-point
//! curve of the default scene (0 to 39.8 turns, step 0.2), the minimum and median over RUNS runs of
//! * the sharp curve (`curve::compute`, what `plectoneme curve` computes without the ensemble);
//! * the ensemble over the same turns (`ensemble::sweep::turns_sweep`: its set-up, every point, the
//!   transitions), on one thread and on all cores;
//! * the ensemble with the `direct` reference quadrature, on all cores;
//! * the whole `compute_plan` without and with `[model] ensemble = true` (the sharp curve alone, and the sharp curve
//!   with the ensemble beside it), on all cores.
//!
//! `cargo run --release --example ensemble_timing -- [RUNS]` (default 20) prints a markdown table.
use plectoneme::curve::{compute, compute_plan};
use plectoneme::ensemble::{sweep::turns_sweep, EnsembleOptions, Quadrature};
use plectoneme::scene;
use std::time::Instant;

fn stats(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn time(runs: usize, mut f: impl FnMut()) -> (f64, f64) {
    stats(
        (0..runs)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let runs: usize = std::env::args().nth(1).map_or(Ok(20), |r| r.parse())?;
    let runs = runs.max(1);
    let turns: Vec<f64> = (0..200).map(|i| 0.2 * i as f64).collect();
    let text = scene::builtin("default").ok_or("no default scene")?;
    let (setup, _) = scene::load(text, &[])?.build()?;
    let (esetup, mut plan) = scene::load(text, &["model.ensemble=true".into()])?.build()?;
    plan.values = turns.clone();
    let (_, mut splan) = scene::load(text, &[])?.build()?;
    splan.values = turns.clone();
    let model = setup.model;
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let grid = EnsembleOptions::default();
    let direct = EnsembleOptions { quadrature: Quadrature::Direct, ..grid };
    let cores = rayon::current_num_threads();
    let rows: Vec<(String, (f64, f64))> = vec![
        (
            "sharp curve (`curve::compute`), 1 thread".into(),
            time(runs, || {
                std::hint::black_box(compute(&setup, &turns, &mut |_| {}));
            }),
        ),
        (
            "ensemble (`grid`), 1 thread".into(),
            time(runs, || {
                one.install(|| std::hint::black_box(turns_sweep(&model, grid, &turns)));
            }),
        ),
        (
            format!("ensemble (`grid`), {cores} threads"),
            time(runs, || {
                std::hint::black_box(turns_sweep(&model, grid, &turns));
            }),
        ),
        (
            format!("ensemble (`direct`), {cores} threads"),
            time(runs.div_ceil(4), || {
                std::hint::black_box(turns_sweep(&model, direct, &turns));
            }),
        ),
        (
            format!("sharp (`compute_plan`, ensemble = false), {cores} threads"),
            time(runs, || {
                std::hint::black_box(compute_plan(&setup, &splan, &mut |_| {}));
            }),
        ),
        (
            format!("sharp + ensemble (`compute_plan`, ensemble = true), {cores} threads"),
            time(runs, || {
                std::hint::black_box(compute_plan(&esetup, &plan, &mut |_| {}));
            }),
        ),
    ];
    let sharp = rows[0].1 .0;
    println!("| 200-point curve, default scene | min (ms) | median (ms) | min / sharp min |");
    println!("| --- | --- | --- | --- |");
    for (name, (min, median)) in &rows {
        println!("| {name} | {:.3} | {:.3} | {:.2} |", 1e3 * min, 1e3 * median, min / sharp);
    }
    Ok(())
}
