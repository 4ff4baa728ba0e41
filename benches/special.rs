//! Cost per call of the special functions and of the end-loop centreline, in f64 and in the dual types used
//! by the minimizer (gradient + Hessian over 7 variables). Run: `cargo bench --bench special`.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use num_dual::{Dual2SVec64, DualNum, HyperDualSVec64};
use plectoneme::rod::EndLoop;
use plectoneme::special::{BesselK, Elliptic, JacobiElliptic};

type H7 = HyperDualSVec64<7, 7>;
type D2v7 = Dual2SVec64<7>;

/// A value whose every derivative slot is seeded, so no dual part is trivially zero.
trait Seed: DualNum<f64> + Copy {
    fn seeded(x: f64) -> Self;
}
impl Seed for f64 {
    fn seeded(x: f64) -> Self {
        x
    }
}
impl Seed for H7 {
    fn seeded(x: f64) -> Self {
        let mut v = H7::from_re(x);
        v.eps1 = num_dual::Derivative::some(nalgebra::SVector::from([1.0; 7]));
        v.eps2 = num_dual::Derivative::some(nalgebra::SVector::from([1.0; 7]).transpose());
        v
    }
}
impl Seed for D2v7 {
    fn seeded(x: f64) -> Self {
        let mut v = D2v7::from_re(x);
        v.v1 = num_dual::Derivative::some(nalgebra::SVector::from([1.0; 7]).transpose());
        v
    }
}

fn bench_type<D: Seed>(c: &mut Criterion, name: &str) {
    let m1 = D::seeded(1e-3);
    let m = D::seeded(0.7);
    let u = D::seeded(1.3);
    let phi = D::seeded(1.1);
    let n = D::seeded(-0.6);
    let x = D::seeded(3.5);
    let mut g = c.benchmark_group(name);
    g.bench_function("ellip_k_comp", |b| b.iter(|| black_box(m1).ellip_k_comp()));
    g.bench_function("ellip_e_comp", |b| b.iter(|| black_box(m1).ellip_e_comp()));
    g.bench_function("ellip_pi_comp", |b| b.iter(|| black_box(n).ellip_pi_comp(black_box(m1))));
    g.bench_function("ellip_f", |b| b.iter(|| black_box(phi).ellip_f(black_box(m))));
    g.bench_function("ellip_e_inc", |b| b.iter(|| black_box(phi).ellip_e_inc(black_box(m))));
    g.bench_function("ellip_pi_inc", |b| b.iter(|| black_box(phi).ellip_pi_inc(black_box(n), black_box(m))));
    g.bench_function("jacobi", |b| b.iter(|| black_box(u).jacobi(black_box(m))));
    g.bench_function("jacobi_comp_m1_1e-30", |b| {
        b.iter(|| black_box(u * 10.0).jacobi_comp(black_box(D::seeded(1e-30))))
    });
    g.bench_function("jacobi_am", |b| b.iter(|| black_box(u).jacobi_am(black_box(m))));
    g.bench_function("bessel_k0", |b| b.iter(|| black_box(x).bessel_k0()));
    g.bench_function("bessel_k1", |b| b.iter(|| black_box(x).bessel_k1()));
    g.bench_function("bessel_k0_small", |b| b.iter(|| black_box(x * 0.3).bessel_k0()));
    let lp = EndLoop::new(D::seeded(2.0), D::from(205.0), D::seeded(30.0), D::seeded(0.05)).unwrap();
    let s = D::seeded(7.0);
    g.bench_function("end_loop_new", |b| {
        b.iter(|| EndLoop::new(D::seeded(2.0), D::from(205.0), black_box(D::seeded(30.0)), D::seeded(0.05)))
    });
    g.bench_function("end_loop_position", |b| b.iter(|| lp.position(black_box(s))));
    g.bench_function("end_loop_writhe", |b| b.iter(|| black_box(lp).writhe()));
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_type::<f64>(c, "f64");
    bench_type::<H7>(c, "HyperDualSVec64<7,7>");
    bench_type::<D2v7>(c, "Dual2SVec64<7>");
}

criterion_group! {
    name = special;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_millis(800));
    targets = benches
}
criterion_main!(special);
