//! Evaluation cost of the curve types (run with `cargo bench -p armgym-trajectory`).

use std::hint::black_box;

use armgym_trajectory::{BSpline, Bezier, KnotMethod, Lspb, Profile, Quintic};
use criterion::{criterion_group, criterion_main, Criterion};

fn curves(c: &mut Criterion) {
    let pts: Vec<[f64; 3]> = (0..20)
        .map(|k| {
            let a = k as f64 * 0.3;
            [a.cos(), a.sin(), 0.1 * a]
        })
        .collect();
    let spline = BSpline::interpolate(&pts, 3, KnotMethod::ChordLength).expect("valid points");
    let mut out = [0.0; 3];

    c.bench_function("bspline cubic eval_into", |b| {
        let mut t = 0.0;
        b.iter(|| {
            t = (t + 0.618_033_988_749_895) % 1.0;
            spline
                .eval_into(black_box(t), &mut out)
                .expect("dimension 3");
            black_box(out)
        })
    });
    c.bench_function("bspline cubic first derivative", |b| {
        let mut t = 0.0;
        b.iter(|| {
            t = (t + 0.618_033_988_749_895) % 1.0;
            spline
                .eval_derivative_into(black_box(t), 1, &mut out)
                .expect("dimension 3");
            black_box(out)
        })
    });
    c.bench_function("bspline cubic Cox-de Boor (reference)", |b| {
        b.iter(|| black_box(spline.eval_cox_de_boor(black_box(0.37))))
    });
    c.bench_function("bspline interpolate 20 points", |b| {
        b.iter(|| BSpline::interpolate(black_box(&pts), 3, KnotMethod::ChordLength))
    });
    c.bench_function("bspline arc length", |b| {
        b.iter(|| black_box(&spline).arc_length())
    });

    let bez = Bezier::new(&pts[..6]).expect("valid points");
    c.bench_function("bezier quintic eval_into", |b| {
        b.iter(|| bez.eval_into(black_box(0.37), &mut out))
    });

    let lspb = Lspb::new(0.0, 1.0, 0.0, 0.1).expect("valid profile");
    let quintic = Quintic::rest_to_rest(0.0, 1.0, 0.0, 0.1).expect("valid profile");
    c.bench_function("lspb state", |b| b.iter(|| lspb.state(black_box(0.037))));
    c.bench_function("quintic state", |b| {
        b.iter(|| quintic.state(black_box(0.037)))
    });
}

criterion_group!(benches, curves);
criterion_main!(benches);
