//! The collision benchmark (`armgym bench collision`): reproduces thesis Table 5.2 (colliders, all pairs, pairs kept per
//! robot) with the time of a self-collision check on all pairs against the reduced list, and
//! returns the report beside the thesis's figures.
//!
//! One thread, seeded draws: two runs on one machine differ only by timing noise.

use crate::error::BenchError;
use crate::report::median;
use crate::robots::THESIS_ROBOTS;
use armgym_collision::parry::parry_intersects;
use armgym_collision::{
    obb_intersects, place_into, reduce_pairs, self_collision, CollisionModel, PlacedBoxes,
};
use armgym_kinematics::{link_frames_into, random_configuration, Frames, JointVector, Robot};
use rand::{rngs::StdRng, SeedableRng};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

/// Settings of the collision benchmark (`armgym bench collision`).
#[derive(Clone, Debug)]
pub struct CollisionOptions {
    /// Random configurations of the fresh pair reduction per robot (the thesis: 100 000).
    pub reduce_samples: usize,
    /// Random configurations timed per robot.
    pub samples: usize,
    /// Timed passes (interleaved across the variants); the median is reported.
    pub repeats: usize,
    /// Seed of all draws.
    pub seed: u64,
    /// Directory holding the robot files; see [`crate::robots_dir`].
    pub robots_dir: PathBuf,
    /// Small sizes for smoke tests (2 000 reduction samples, 500 timed, 1 pass).
    pub quick: bool,
}

struct Row {
    label: &'static str,
    thesis: [usize; 4],
    colliders: usize,
    fixed: usize,
    all_pairs: usize,
    candidates: usize,
    stored: usize,
    fresh_kept: usize,
    fresh_equal: bool,
    always: Vec<[u16; 2]>,
    colliding_share: f64,
    // ns per call
    place: f64,
    scan_all: f64,
    scan_candidates: f64,
    scan_reduced: f64,
    check_reduced: f64,
    sat_pair: f64,
    parry_pair: f64,
    parry_disagree: usize,
}

/// Runs the benchmark (progress on stderr) and returns the Markdown report.
///
/// # Errors
/// [`BenchError::Input`] for zero sizes or a robot file that does not load.
pub fn run(args: &CollisionOptions) -> Result<String, BenchError> {
    let (reduce_samples, samples, repeats) = if args.quick {
        (2_000, 500, 1)
    } else {
        (args.reduce_samples, args.samples, args.repeats)
    };
    if reduce_samples == 0 || samples == 0 || repeats == 0 {
        return Err(BenchError::Input(
            "--reduce-samples, --samples and --repeats must be at least 1".into(),
        ));
    }
    let dir = &args.robots_dir;
    let mut rows = Vec::new();
    for (k, (file, label, thesis)) in THESIS_ROBOTS
        .iter()
        .map(|t| (t.file, t.label, &t.collision))
        .enumerate()
    {
        eprintln!("bench collision: {label} …");
        let (robot, model) = crate::load_robot_and_model(&dir.join(format!("{file}.toml")))?;
        let seed = args.seed.wrapping_add(1000 * k as u64);
        rows.push(bench_robot(
            &robot,
            &model,
            label,
            *thesis,
            reduce_samples,
            samples,
            repeats,
            seed,
        ));
    }
    Ok(render(&rows, reduce_samples, samples, repeats, args.seed))
}

#[allow(clippy::too_many_arguments)]
fn bench_robot(
    robot: &Robot,
    model: &CollisionModel,
    label: &'static str,
    thesis: [usize; 4],
    reduce_samples: usize,
    samples: usize,
    repeats: usize,
    seed: u64,
) -> Row {
    let fresh = reduce_pairs(
        robot,
        model,
        reduce_samples,
        &mut StdRng::seed_from_u64(seed),
    );
    let mut stored = model.pairs.clone();
    stored.sort_unstable();
    let n = model.len();
    let all: Vec<[u16; 2]> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i as u16, j as u16]))
        .collect();
    let candidates = model.candidate_pairs();

    let mut rng = StdRng::seed_from_u64(seed + 1);
    let qs: Vec<JointVector> = (0..samples)
        .map(|_| random_configuration(robot, &mut rng))
        .collect();
    let mut frames = Frames::new();
    let mut placed = PlacedBoxes::new();

    // Share of samples in self-collision, and SAT vs parry on the reduced pairs' boxes.
    let mut colliding = 0usize;
    let mut box_pairs = Vec::new();
    for q in &qs {
        let _ = link_frames_into(robot, q, &mut frames);
        place_into(robot, model, &frames, &mut placed);
        colliding += usize::from(self_collision(&placed, &model.pairs).is_some());
        for &[i, j] in &model.pairs {
            box_pairs.push((placed.boxes()[i as usize], placed.boxes()[j as usize]));
        }
    }
    let parry_disagree = box_pairs
        .iter()
        .filter(|(a, b)| obb_intersects(a, b) != parry_intersects(a, b))
        .count();

    let scan = |pairs: &[[u16; 2]], frames: &mut Frames, placed: &mut PlacedBoxes| -> f64 {
        let t0 = Instant::now();
        for q in &qs {
            let _ = link_frames_into(robot, black_box(q), frames);
            place_into(robot, model, frames, placed);
            let b = placed.boxes();
            let hits = pairs
                .iter()
                .filter(|&&[i, j]| obb_intersects(&b[i as usize], &b[j as usize]))
                .count();
            black_box(hits);
        }
        t0.elapsed().as_nanos() as f64 / qs.len() as f64
    };
    let mut t_place = Vec::new();
    let mut t_all = Vec::new();
    let mut t_cand = Vec::new();
    let mut t_red = Vec::new();
    let mut t_check = Vec::new();
    let mut t_sat = Vec::new();
    let mut t_parry = Vec::new();
    for round in 0..=repeats {
        let tp = scan(&[], &mut frames, &mut placed);
        let ta = scan(&all, &mut frames, &mut placed);
        let tc = scan(&candidates, &mut frames, &mut placed);
        let tr = scan(&model.pairs, &mut frames, &mut placed);
        let t0 = Instant::now();
        for q in &qs {
            let _ = link_frames_into(robot, black_box(q), &mut frames);
            place_into(robot, model, &frames, &mut placed);
            black_box(self_collision(&placed, &model.pairs));
        }
        let tk = t0.elapsed().as_nanos() as f64 / qs.len() as f64;
        let t0 = Instant::now();
        for (a, b) in &box_pairs {
            black_box(obb_intersects(black_box(a), black_box(b)));
        }
        let ts = t0.elapsed().as_nanos() as f64 / box_pairs.len().max(1) as f64;
        let t0 = Instant::now();
        for (a, b) in box_pairs.iter().take(20_000) {
            black_box(parry_intersects(black_box(a), black_box(b)));
        }
        let tpy = t0.elapsed().as_nanos() as f64 / box_pairs.len().clamp(1, 20_000) as f64;
        if round > 0 {
            // Round 0 warms the caches and is not counted.
            t_place.push(tp);
            t_all.push(ta);
            t_cand.push(tc);
            t_red.push(tr);
            t_check.push(tk);
            t_sat.push(ts);
            t_parry.push(tpy);
        }
    }
    Row {
        label,
        thesis,
        colliders: n,
        fixed: model.fixed_count(),
        all_pairs: model.all_pair_count(),
        candidates: candidates.len(),
        stored: model.pairs.len(),
        fresh_kept: fresh.kept.len(),
        fresh_equal: fresh.kept == stored,
        always: fresh.always,
        colliding_share: colliding as f64 / qs.len() as f64,
        place: median(t_place),
        scan_all: median(t_all),
        scan_candidates: median(t_cand),
        scan_reduced: median(t_red),
        check_reduced: median(t_check),
        sat_pair: median(t_sat),
        parry_pair: median(t_parry),
        parry_disagree,
    }
}

fn render(
    rows: &[Row],
    reduce_samples: usize,
    samples: usize,
    repeats: usize,
    seed: u64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Collision benchmark (thesis Table 5.2)\n");
    let _ = writeln!(
        s,
        "Command: `armgym bench collision` (reduction on {reduce_samples} random configurations \
         per robot, timings on {samples} random configurations, median of {repeats} \
         interleaved passes, seed {seed}, one thread).\n"
    );
    let _ = writeln!(
        s,
        "## Colliders and pairs\n\nFixed = colliders in the world or base frame; moving = on a \
         joint's link frame. The thesis counts the IRB 120 base on the linear axis's carriage \
         as a base collider; here it moves with the carriage (joint 1). Candidates = pairs \
         with j − i > 2 (neighbours and second neighbours excluded). Stored = the list in the \
         robot file. Fresh = a new reduction with this run's seed (pairs overlapping in some, \
         not all, samples); by construction = pairs overlapping in every sample, dropped.\n"
    );
    let _ = writeln!(
        s,
        "| robot | fixed | thesis | moving | thesis | all pairs | thesis | candidates | stored | thesis kept | fresh kept | fresh = stored | by construction | samples in self-collision |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|---|---:|"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:?} | {:.1} % |",
            r.label,
            r.fixed,
            r.thesis[0],
            r.colliders - r.fixed,
            r.thesis[1],
            r.all_pairs,
            r.thesis[2],
            r.candidates,
            r.stored,
            r.thesis[3],
            r.fresh_kept,
            if r.fresh_equal { "yes" } else { "no" },
            r.always,
            100.0 * r.colliding_share
        );
    }
    let _ = writeln!(
        s,
        "\n## Time per self-collision check [ns]\n\nEach check: link frames + placing every \
         box + testing the pairs. \"Scan\" tests every pair of the list (the cost of a full \
         report); \"check\" stops at the first overlapping pair (what an environment step \
         needs). Per pair: the box–box separating-axis test against parry3d's general \
         `intersection_test` (f32) on the reduced pairs' boxes of the timed configurations; \
         disagreements counts pairs where the two answers differ (touching boxes, within f32 \
         rounding).\n"
    );
    let _ = writeln!(
        s,
        "| robot | frames + place | scan all C(n,2) | scan candidates | scan reduced | check reduced | all / reduced | SAT per pair | parry per pair | disagreements |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.2}× | {:.1} | {:.1} | {} |",
            r.label,
            r.place,
            r.scan_all,
            r.scan_candidates,
            r.scan_reduced,
            r.check_reduced,
            r.scan_all / r.scan_reduced,
            r.sat_pair,
            r.parry_pair,
            r.parry_disagree
        );
    }
    s
}
