//! Time per solve of the zero-temperature glued plectoneme: the paper's closures (Newton on the five glued
//! equations, `glued::closures::solve`: balance, corrected eq 17; variational, corrected eq 25) and the minimum
//! of G over the whole glued family (`glued::minimize`: SQP, exact Hessian), at F = 1 pN, L = 1000 nm,
//! Kb = 205, Kt = 431 pN·nm², ΔLk = 4.5 and 8.6 (past the fold, where the minimum has m > 0).
//! Run: `cargo bench --bench solvers`.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use plectoneme::constructions::glued::{self, closures};
use plectoneme::constructions::GluedClosure;
use plectoneme::model::Model;
use plectoneme::numerics::SqpOptions;
use plectoneme::params::Dna;

fn benches(c: &mut Criterion) {
    let dna = Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 };
    let m = Model::elastic(dna, 1.0).unwrap();
    let mut g = c.benchmark_group("glued F=1pN L=1000nm");
    g.bench_function("balance (Newton), ΔLk = 4.5", |b| {
        b.iter(|| closures::solve(black_box(&m), 4.5, GluedClosure::Balance))
    });
    g.bench_function("variational (Newton), ΔLk = 8.6", |b| {
        b.iter(|| closures::solve(black_box(&m), 8.6, GluedClosure::Variational))
    });
    for turns in [4.5, 8.6] {
        // each must solve: a bench of an error path would time the wrong thing
        glued::minimize(&m, turns, None, SqpOptions::default()).expect("a minimum of G");
        g.bench_function(format!("minimum of G (glued::minimize, SQP), ΔLk = {turns}"), |b| {
            b.iter(|| glued::minimize(black_box(&m), turns, None, SqpOptions::default()))
        });
    }
    g.finish();
}

criterion_group! {
    name = solvers;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = benches
}
criterion_main!(solvers);
