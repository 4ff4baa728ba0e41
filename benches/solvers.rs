//! Time per solve of the glued plectoneme: balance (Newton, corrected eq 17), variational (Newton, corrected
//! eq 25) and `minimize_free_energy` (SQP, exact Hessian). Run: `cargo bench --bench solvers`.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use plectoneme::energy::Terms;
use plectoneme::params::Dna;
use plectoneme::plectoneme::glued::{solve, GluedMethod, GluedScene};
use plectoneme::solve::SqpOptions;

fn benches(c: &mut Criterion) {
    let dna = Dna { length_nm: 1000.0, bend_modulus_pn_nm2: 205.0, twist_modulus_pn_nm2: 431.0 };
    let scene = GluedScene::new(dna, 1.0, 4.5).unwrap();
    let vscene = GluedScene::new(dna, 1.0, 8.6).unwrap();
    let mut g = c.benchmark_group("glued F=1pN L=1000nm");
    g.bench_function("balance (Newton)", |b| b.iter(|| solve(black_box(&scene), GluedMethod::Balance)));
    g.bench_function("variational (Newton)", |b| {
        b.iter(|| solve(black_box(&vscene), GluedMethod::Variational))
    });
    g.bench_function("minimize_free_energy (SQP)", |b| {
        b.iter(|| {
            plectoneme::minimize_free_energy(black_box(&scene), Terms::default(), SqpOptions::default())
        })
    });
    g.finish();
}

criterion_group! {
    name = solvers;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = benches
}
criterion_main!(solvers);
