//! Criterion benchmarks of the collision hot paths: a self-collision check (link frames,
//! placement, reduced pair list) per robot, all pairs for comparison, and one box–box test
//! against parry3d's general query.

use armgym_collision::parry::parry_intersects;
use armgym_collision::{obb_intersects, place_into, self_collision, CollisionModel, PlacedBoxes};
use armgym_kinematics::{link_frames_into, random_configuration, Frames, JointVector};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rand::{rngs::StdRng, SeedableRng};
use std::hint::black_box;
use std::path::PathBuf;

fn robot(name: &str) -> (armgym_kinematics::Robot, CollisionModel) {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots"))
        .join(format!("{name}.toml"));
    CollisionModel::load(&p).expect("shipped robot file")
}

fn checks(c: &mut Criterion) {
    for name in ["ur3", "irb14000_left"] {
        let (robot, model) = robot(name);
        let n = model.len();
        let all: Vec<[u16; 2]> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| [i as u16, j as u16]))
            .collect();
        let mut rng = StdRng::seed_from_u64(1);
        let qs: Vec<JointVector> = (0..1024)
            .map(|_| random_configuration(&robot, &mut rng))
            .collect();
        let mut frames = Frames::new();
        let mut placed = PlacedBoxes::new();
        let mut k = 0usize;
        c.bench_function(&format!("{name}/link_frames_into"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                link_frames_into(&robot, black_box(&qs[k]), &mut frames).ok()
            })
        });
        let _ = link_frames_into(&robot, &qs[0], &mut frames);
        c.bench_function(&format!("{name}/place_into"), |b| {
            b.iter(|| {
                place_into(&robot, &model, black_box(&frames), &mut placed);
                black_box(placed.len())
            })
        });
        c.bench_function(&format!("{name}/self_collision_reduced"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                let _ = link_frames_into(&robot, black_box(&qs[k]), &mut frames);
                place_into(&robot, &model, &frames, &mut placed);
                black_box(self_collision(&placed, &model.pairs))
            })
        });
        c.bench_function(&format!("{name}/scan_all_pairs"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                let _ = link_frames_into(&robot, black_box(&qs[k]), &mut frames);
                place_into(&robot, &model, &frames, &mut placed);
                let bx = placed.boxes();
                black_box(
                    all.iter()
                        .filter(|&&[i, j]| obb_intersects(&bx[i as usize], &bx[j as usize]))
                        .count(),
                )
            })
        });
        c.bench_function(&format!("{name}/scan_reduced_pairs"), |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                let _ = link_frames_into(&robot, black_box(&qs[k]), &mut frames);
                place_into(&robot, &model, &frames, &mut placed);
                let bx = placed.boxes();
                black_box(
                    model
                        .pairs
                        .iter()
                        .filter(|&&[i, j]| obb_intersects(&bx[i as usize], &bx[j as usize]))
                        .count(),
                )
            })
        });
    }
    let (robot, model) = robot("ur3");
    let q = robot
        .home("e1")
        .cloned()
        .unwrap_or_else(|| JointVector::zeros(robot.dof()));
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();
    let _ = link_frames_into(&robot, &q, &mut frames);
    place_into(&robot, &model, &frames, &mut placed);
    let (a, b) = (placed.boxes()[0], placed.boxes()[3]);
    c.bench_function("box_pair/sat", |bch| {
        bch.iter(|| obb_intersects(black_box(&a), black_box(&b)))
    });
    c.bench_function("box_pair/parry", |bch| {
        bch.iter_batched(
            || (a, b),
            |(a, b)| parry_intersects(&a, &b),
            BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, checks);
criterion_main!(benches);
