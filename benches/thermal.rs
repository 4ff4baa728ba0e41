//! Time of the thermal (coexistence) model's building blocks and solves: G alone (f64), G with its gradient
//! and with its Hessian in the 5 unknowns (τ, Lp, r, α, τ_h) through num-dual; G with every term, with the
//! entropy off, with the tails off and with the end loop off (terms not in the model are never evaluated);
//! one equilibrium cold, from a precomputed phase and warm from the previous solution; the crate-root
//! `minimize_free_energy` on the default scene; a 200-point curve for each construction (the glued one with
//! the paper's variational closure and with the minimum of G).
//! Default scene (L = 1430 nm, Kb = 175, Kt = 411, F = 3 pN, 0.14 M, 298.15 K), ΔLk = 25.
//!
//! Run: `cargo bench --bench thermal`
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use num_dual::{gradient, hessian, DualNum};
use plectoneme::constructions::coexistence::{self, coexistence_phase};
use plectoneme::constructions::{Construction, GluedClosure};
use plectoneme::curve::compute;
use plectoneme::model::{Model, Terms};
use plectoneme::numerics::SqpOptions;
use plectoneme::params::{Conditions, Dna};
use plectoneme::solve::Setup;
use plectoneme::{Scene, SolveError, Start};

const TURNS: f64 = 25.0;

fn model(terms: Terms) -> Model {
    Model::new(Dna::default(), Conditions::default(), terms, 1.0).expect("default scene")
}

/// G at x = (τ, Lp, r, α, τ_h) in physical units (pN·nm, nm, nm, rad, pN·nm).
fn g<D: DualNum<f64> + Copy>(m: &Model, x: &SVector<D, 5>) -> Result<D, SolveError> {
    m.total(&coexistence::state(m, x)?)
}

/// The equilibrium at ΔLk = 25 of the full model, as the point where G and its derivatives are timed.
fn point(m: &Model) -> SVector<f64, 5> {
    let phase = coexistence_phase(m).expect("phase");
    let e = coexistence::solve(m, TURNS, coexistence::Start::Phase(phase), SqpOptions::default())
        .expect("equilibrium");
    let q: Vec<f64> = e.unknowns.iter().map(|(_, v)| *v).collect();
    assert_eq!(e.unknowns.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(), coexistence::UNKNOWNS);
    SVector::from_column_slice(&q)
}

fn free_energy_benches(c: &mut Criterion) {
    let full = model(Terms::default());
    let x = point(&full);
    let mut grp = c.benchmark_group("G (default scene, ΔLk = 25)");
    grp.bench_function("G f64", |b| b.iter(|| g(&full, black_box(&x))));
    grp.bench_function("G + gradient", |b| b.iter(|| gradient(|v| g(&full, &v), black_box(&x))));
    grp.bench_function("G + gradient + Hessian", |b| b.iter(|| hessian(|v| g(&full, &v), black_box(&x))));
    let all = Terms::default();
    let variants = [
        ("all terms", all),
        ("electrostatics only (entropy off)", all.with("entropy", false).expect("a term")),
        ("tails off", all.with("tails", false).expect("a term")),
        ("end loop off", all.with("end_loop", false).expect("a term")),
    ];
    for (name, terms) in variants {
        let m = model(terms);
        grp.bench_function(format!("G f64, {name}"), |b| b.iter(|| g(&m, black_box(&x))));
        grp.bench_function(format!("G + Hessian, {name}"), |b| {
            b.iter(|| hessian(|v| g(&m, &v), black_box(&x)))
        });
    }
    grp.finish();
}

fn equilibrium_benches(c: &mut Criterion) {
    let m = model(Terms::default());
    let opt = SqpOptions::default();
    let phase = coexistence_phase(&m).expect("phase");
    // warm: from the solution one curve step (40/200 turn) before
    let prev =
        coexistence::solve(&m, TURNS - 0.2, coexistence::Start::Phase(phase), opt).expect("previous").x;
    let prev: [f64; 5] = prev.as_slice().try_into().expect("5 unknowns");
    let mut grp = c.benchmark_group("equilibrium (coexistence, default scene, ΔLk = 25)");
    grp.bench_function("coexistence_phase", |b| b.iter(|| coexistence_phase(black_box(&m))));
    grp.bench_function("cold (the phase computed in the solve)", |b| {
        b.iter(|| {
            let m = black_box(&m);
            coexistence::solve(m, TURNS, coexistence::Start::Phase(coexistence_phase(m)?), opt)
        })
    });
    grp.bench_function("from the phase (Start::Phase)", |b| {
        b.iter(|| coexistence::solve(black_box(&m), TURNS, coexistence::Start::Phase(phase), opt))
    });
    grp.bench_function("warm (Start::Scaled, ΔLk − 0.2)", |b| {
        b.iter(|| coexistence::solve(black_box(&m), TURNS, coexistence::Start::Scaled(prev), opt))
    });
    let scene = Scene::default();
    grp.bench_function("plectoneme::minimize_free_energy (Scene::default(), Start::Cold)", |b| {
        b.iter(|| plectoneme::minimize_free_energy(black_box(&scene), TURNS, Start::Cold))
    });
    grp.finish();
}

fn curve_benches(c: &mut Criterion) {
    let turns: Vec<f64> = (0..200).map(|i| 40.0 * i as f64 / 199.0).collect();
    let mut grp = c.benchmark_group("200-point curve (default scene, 0..40 turns)");
    for (name, construction, closure) in [
        ("Coexistence", Construction::Coexistence, GluedClosure::FreeEnergy),
        ("Marko2007", Construction::Marko2007, GluedClosure::FreeEnergy),
        ("Glued (variational closure)", Construction::Glued, GluedClosure::Variational),
        ("Glued (minimum of G)", Construction::Glued, GluedClosure::FreeEnergy),
        ("Straight", Construction::Straight, GluedClosure::FreeEnergy),
    ] {
        let mut s = Setup::new(model(Terms::default()), construction).expect("setup");
        s.glued_closure = closure;
        grp.bench_function(name, |b| b.iter(|| compute(black_box(&s), &turns, &mut |_| {})));
    }
    grp.finish();
}

criterion_group! {
    name = thermal;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_millis(1500));
    targets = free_energy_benches, equilibrium_benches, curve_benches
}
criterion_main!(thermal);
