//! Criterion benchmarks of the hot paths: FK (fast and DH product), link frames, Jacobian,
//! singularity measures, and the LM solve of the environment-step case.

use armgym_kinematics::{
    fk, fk_dh, ik, jacobian, link_frames, link_frames_into, load_robot, random_configuration,
    singularity, Frames, IkOptions, Pose, Robot,
};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::{Translation3, Vector3};
use rand::{rngs::StdRng, Rng, SeedableRng};
use std::hint::black_box;
use std::path::Path;

fn robot(name: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../robots/{name}.toml"));
    match load_robot(&path) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

fn bench_fk(c: &mut Criterion) {
    for name in ["ur3", "irb14000_left"] {
        let r = robot(name);
        let mut rng = StdRng::seed_from_u64(1);
        let qs: Vec<_> = (0..1024)
            .map(|_| random_configuration(&r, &mut rng))
            .collect();
        let mut i = 0;
        let mut next = || {
            i = (i + 1) & 1023;
            &qs[i]
        };
        c.bench_function(&format!("{name}/fk"), |b| {
            b.iter(|| fk(&r, black_box(next())).ok())
        });
        c.bench_function(&format!("{name}/fk_dh"), |b| {
            b.iter(|| fk_dh(&r, black_box(next())).ok())
        });
        let mut frames = Frames::new();
        c.bench_function(&format!("{name}/link_frames_into"), |b| {
            b.iter(|| link_frames_into(&r, black_box(next()), black_box(&mut frames)).ok())
        });
        c.bench_function(&format!("{name}/link_frames"), |b| {
            b.iter(|| link_frames(&r, black_box(next())).ok())
        });
        c.bench_function(&format!("{name}/jacobian"), |b| {
            b.iter(|| jacobian(&r, black_box(next())).ok())
        });
        let jac = jacobian(&r, &qs[0]).ok();
        c.bench_function(&format!("{name}/singularity"), |b| {
            b.iter(|| jac.as_ref().map(|j| singularity(&r, black_box(j))))
        });
    }
}

/// The environment step: warm start at a configuration near home, target 0.04 m away (each
/// axis uniform in ±0.04) with the home orientation, LM to E < 1e-24.
fn bench_ik_step(c: &mut Criterion) {
    let r = robot("ur3");
    let Some(home) = r.home("e1").copied() else {
        return;
    };
    let Ok(home_pose) = fk(&r, &home) else { return };
    let mut rng = StdRng::seed_from_u64(2);
    let opts = IkOptions {
        tolerance: 1e-24,
        ..IkOptions::default()
    };
    c.bench_function("ur3/ik_lm_env_step", |b| {
        b.iter_batched(
            || {
                let d = Vector3::new(
                    rng.random_range(-0.04..0.04),
                    rng.random_range(-0.04..0.04),
                    rng.random_range(-0.04..0.04),
                );
                Pose::from_parts(
                    Translation3::from(home_pose.translation.vector + d),
                    home_pose.rotation,
                )
            },
            |target| ik(&r, &target, &home, &opts).ok(),
            BatchSize::SmallInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench_fk, bench_ik_step
}
criterion_main!(benches);
