//! The kinematics benchmark (`armgym bench kinematics`): reproduces thesis Table 5.1 (FK timings) and Table 5.3 (IK along a
//! trapezoidal joint trajectory), adds the IK cost of one environment step, and writes the
//! results beside the thesis's figures as a Markdown report.
//!
//! Everything runs on one thread, with seeded random numbers, so two runs on one machine
//! differ only by timing noise.

use crate::error::BenchError;
use crate::report::{command_line, cpu_model, load_average, median, spin_up, utc_now};
use crate::robots::{ThesisRobot, THESIS_ROBOTS as ROBOTS};
use armgym_collision::{
    informed_ik, CollisionModel, CollisionScratch, InformedIkOptions, Obstacles,
    THESIS_SINGULAR_THRESHOLD,
};
use armgym_kinematics::{
    fk, fk_dh, ik, jacobian, link_frames, quaternion_wxyz, random_configuration, singularity,
    to_modified, to_standard, IkOptions, IkResult, IkStatus, JointKind, JointVector, Pose, Robot,
};
use nalgebra::{Translation3, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

/// Settings of the kinematics benchmark (`armgym bench kinematics`).
#[derive(Clone, Debug)]
pub struct KinematicsOptions {
    /// Random configurations per robot for the FK timings (thesis: 100 000).
    /// Default 100 000, or 500 when `quick`.
    pub samples: Option<usize>,
    /// Environment-step IK cases per robot and setting. Default 20 000, or 50 when `quick`.
    pub ik_cases: Option<usize>,
    /// Timed passes over the FK samples per function (interleaved across the functions); the
    /// median pass is reported. Default 11, or 1 when `quick`.
    pub repeats: Option<usize>,
    /// Seed of all random draws.
    pub seed: u64,
    /// Directory holding the robot files (ur3.toml, …); see [`crate::robots_dir`].
    pub robots_dir: PathBuf,
    /// Small sizes for smoke tests (500 samples, 50 IK cases, 1 pass); the timings are
    /// then only indicative.
    pub quick: bool,
}

/// Samples of the Table 5.3 trajectory: t = k/100 for k = 0..=100, the 101 samples of the
/// thesis script's `arange(0, 1 + 0.01, 0.01)` (the start and 100 via points after it).
const TRAJECTORY_SAMPLES: usize = 101;
/// Steps per environment episode (the thesis's TimeLimit, THESIS_CODE.md §1.1).
const EPISODE_STEPS: usize = 100;
/// Largest displacement per axis of one environment step [m] (`action_step_factor`).
const STEP_FACTOR: f64 = 0.04;

/// Effective sizes of a run.
struct Sizes {
    samples: usize,
    ik_cases: usize,
    repeats: usize,
}

/// Table 5.1 row: median ns per call, plus agreement of the fast path with the DH product.
struct FkRow {
    dof: usize,
    standard_ns: f64,
    modified_ns: f64,
    fast_ns: f64,
    link_frames_ns: f64,
    jacobian_ns: f64,
    /// Largest |Δp| [m] and largest rotation-matrix entry difference, fast vs standard DH,
    /// over all samples.
    max_dp: f64,
    max_dr: f64,
}

/// Table 5.3 row: means over the trajectory samples.
struct TrajRow {
    solves: usize,
    converged: usize,
    position: f64,
    quaternion: f64,
    angle: f64,
    big_e: f64,
    iterations: f64,
    /// Mean iterations of the converged solves alone.
    iterations_converged: f64,
    max_iterations: usize,
    /// Solves that did not converge: sample time, final E, and the smallest singular value of
    /// the Jacobian at the sample's own configuration q(t) (how close the path is to a
    /// singularity there).
    failures: Vec<(f64, f64, f64)>,
    /// Solves the informed checks accepted (converged, not singular, no self-collision).
    accepted: usize,
    /// Converged solves the informed checks rejected: sample time and reason.
    rejections: Vec<(f64, &'static str)>,
    /// Median of that smallest singular value over all samples.
    path_smin_median: f64,
}

/// Environment-step IK statistics for one setting.
struct StepRow {
    cases: usize,
    converged: usize,
    mean_iterations: f64,
    median_us: f64,
    p99_us: f64,
    solves_per_s: f64,
    /// Failed steps (each ends its episode), and how many of them ended blocked by a joint
    /// limit (`IkStatus::JointLimit`).
    resets: usize,
    limit_failures: usize,
    /// Largest smallest-singular-value of the Jacobian where a failed solve stopped (NaN when
    /// none failed), and the same measure at the home: shows whether failures stall near
    /// singularities.
    failed_smin_max: f64,
    home_smin: f64,
}

/// Runs the benchmark (progress on stderr) and returns the Markdown report.
///
/// # Errors
/// [`BenchError::Input`] for zero sizes or a robot file that does not load;
/// [`BenchError::Failed`] when a measurement fails.
pub fn run(opts: &KinematicsOptions) -> Result<String, BenchError> {
    let args = opts;
    let sizes = Sizes {
        samples: args
            .samples
            .unwrap_or(if args.quick { 500 } else { 100_000 }),
        ik_cases: args
            .ik_cases
            .unwrap_or(if args.quick { 50 } else { 20_000 }),
        repeats: args.repeats.unwrap_or(if args.quick { 1 } else { 11 }),
    };
    if sizes.samples == 0 || sizes.repeats == 0 {
        return Err(BenchError::Input(
            "--samples and --repeats must be at least 1".into(),
        ));
    }
    let dir = &args.robots_dir;
    let mut robots = Vec::with_capacity(ROBOTS.len());
    for t in &ROBOTS {
        robots.push(crate::load_robot_and_model(
            &dir.join(format!("{}.toml", t.file)),
        )?);
    }

    spin_up(sizes.repeats > 1);
    let mut fk_rows = Vec::new();
    let mut traj_rows = Vec::new();
    let mut step_rows = Vec::new();
    for (i, (t, (r, model))) in ROBOTS.iter().zip(&robots).enumerate() {
        eprintln!("bench kinematics: {} …", t.label);
        let seed = args.seed.wrapping_add(1000 * i as u64);
        fk_rows.push(fk_timings(r, &sizes, seed)?);
        traj_rows.push(trajectory_ik(t, r, model)?);
        let env = IkOptions {
            tolerance: 1e-24,
            ..IkOptions::default()
        };
        let thesis = IkOptions::thesis_env();
        step_rows.push([
            env_steps(t, r, &env, sizes.ik_cases, seed + 1)?,
            env_steps(t, r, &thesis, sizes.ik_cases, seed + 1)?,
        ]);
    }

    Ok(render(args, &sizes, dir, &fk_rows, &traj_rows, &step_rows)?)
}

/// One timed pass of `f` over all `qs`, in ns per call; every input and result goes through
/// `black_box` so that nothing is hoisted or dropped.
fn pass<T>(qs: &[JointVector], mut f: impl FnMut(&[f64]) -> T) -> f64 {
    let t0 = Instant::now();
    for q in qs {
        black_box(f(black_box(q)));
    }
    t0.elapsed().as_nanos() as f64 / qs.len() as f64
}

/// Median ns per call of each timer over `repeats` rounds, after one untimed warm-up round
/// (which pulls code and data into the caches, as the later rounds will find them).
///
/// Rounds interleave the timers (A B C … A B C …) instead of timing A `repeats` times, then
/// B: a burst of other load on the machine then slows one round of every timer rather than
/// every pass of one timer, and the median discards it.
fn interleaved_medians(timers: &mut [Box<dyn FnMut() -> f64 + '_>], repeats: usize) -> Vec<f64> {
    for t in timers.iter_mut() {
        t();
    }
    let mut samples = vec![Vec::with_capacity(repeats); timers.len()];
    for _ in 0..repeats {
        for (t, s) in timers.iter_mut().zip(samples.iter_mut()) {
            s.push(t());
        }
    }
    samples.into_iter().map(median).collect()
}

/// Table 5.1: standard-DH, modified-DH and fast FK, link frames and Jacobian, on
/// pre-generated random configurations within the limits.
fn fk_timings(robot: &Robot, sizes: &Sizes, seed: u64) -> Result<FkRow, BenchError> {
    let standard = to_standard(robot)?;
    let modified = to_modified(robot)?;
    let mut rng = StdRng::seed_from_u64(seed);
    let qs: Vec<JointVector> = (0..sizes.samples)
        .map(|_| random_configuration(robot, &mut rng))
        .collect();

    // Untimed check that the three paths compute the same pose, so the timings compare like
    // with like.
    let (mut max_dp, mut max_dr) = (0.0f64, 0.0f64);
    for q in &qs {
        let a = fk(robot, q)?;
        for b in [fk_dh(&standard, q)?, fk_dh(&modified, q)?] {
            max_dp = max_dp.max((a.translation.vector - b.translation.vector).norm());
            max_dr = max_dr.max((a.rotation.matrix() - b.rotation.matrix()).abs().max());
        }
    }

    // The per-call loop is monomorphised inside each boxed timer; only the call per pass
    // (100 000 calls) is dynamic.
    let mut timers: [Box<dyn FnMut() -> f64 + '_>; 5] = [
        Box::new(|| pass(&qs, |q| fk_dh(&standard, q))),
        Box::new(|| pass(&qs, |q| fk_dh(&modified, q))),
        Box::new(|| pass(&qs, |q| fk(robot, q))),
        Box::new(|| pass(&qs, |q| link_frames(robot, q))),
        Box::new(|| pass(&qs, |q| jacobian(robot, q))),
    ];
    let ns = interleaved_medians(&mut timers, sizes.repeats);
    Ok(FkRow {
        dof: robot.dof(),
        standard_ns: ns[0],
        modified_ns: ns[1],
        fast_ns: ns[2],
        link_frames_ns: ns[3],
        jacobian_ns: ns[4],
        max_dp,
        max_dr,
    })
}

/// Trapezoidal (LSPB) profile with null boundary velocities (THESIS_CODE.md §7.1): cruise
/// speed `v = 1.5·(s_f − s_0)/t_f`, blend time `T_a = (s_0 − s_f + v·t_f)/v = t_f/3`,
/// acceleration `a = v/T_a`. Written out here rather than taken from the trajectory crate so
/// that this bench reproduces the thesis script on its own.
fn lspb(s0: f64, sf: f64, tf: f64, t: f64) -> f64 {
    let v = 1.5 * (sf - s0) / tf;
    if v == 0.0 {
        return s0;
    }
    let ta = (s0 - sf + v * tf) / v;
    let a = v / ta;
    if t <= ta {
        s0 + 0.5 * a * t * t
    } else if t <= tf - ta {
        s0 - 0.5 * v * ta + v * t
    } else {
        sf - 0.5 * a * tf * tf + a * tf * t - 0.5 * a * t * t
    }
}

/// A joint vector from thesis units (degrees for revolute, metres for prismatic joints).
fn from_thesis_units(robot: &Robot, values: &[f64]) -> Result<JointVector, BenchError> {
    if values.len() != robot.dof() {
        return Err(BenchError::Failed(format!(
            "{}: test pair has {} values, the robot {} joints",
            robot.name(),
            values.len(),
            robot.dof()
        )));
    }
    let mut q = JointVector::zeros(robot.dof());
    for ((v, &x), j) in q.iter_mut().zip(values).zip(robot.joints()) {
        *v = match j.kind {
            JointKind::Revolute => x.to_radians(),
            JointKind::Prismatic => x,
        };
    }
    if !robot.within_limits(&q) {
        return Err(BenchError::Failed(format!(
            "{}: test configuration {values:?} is outside the joint limits",
            robot.name()
        )));
    }
    Ok(q)
}

/// Euclidean distance between the unit quaternions of two rotations, sign-aligned (the
/// thesis's orientation error).
fn quaternion_distance(a: &Pose, b: &Pose) -> f64 {
    let (qa, qb) = (quaternion_wxyz(a), quaternion_wxyz(b));
    let (mut minus, mut plus) = (0.0, 0.0);
    for k in 0..4 {
        minus += (qa[k] - qb[k]).powi(2);
        plus += (qa[k] + qb[k]).powi(2);
    }
    f64::sqrt(minus.min(plus))
}

/// Table 5.3: LM at every sample of the LSPB joint trajectory between the test pair, target
/// `fk(q(t))`, warm-started from the previous solution (the first from the initial
/// configuration); 1 waypoint, 500 iterations, E < 1e-30.
fn trajectory_ik(
    t: &ThesisRobot,
    robot: &Robot,
    model: &CollisionModel,
) -> Result<TrajRow, BenchError> {
    let q_init = from_thesis_units(robot, t.pair.0)?;
    let q_final = from_thesis_units(robot, t.pair.1)?;
    let opts = InformedIkOptions {
        ik: IkOptions {
            max_iterations: 500,
            tolerance: 1e-30,
            waypoints: 1,
            ..IkOptions::default()
        },
        singular_threshold: THESIS_SINGULAR_THRESHOLD,
        check_self_collision: true,
        check_obstacles: false,
    };
    let mut scratch = CollisionScratch::default();
    let no_obstacles = Obstacles::default();
    let mut q = q_init;
    let mut row = TrajRow {
        solves: 0,
        converged: 0,
        position: 0.0,
        quaternion: 0.0,
        angle: 0.0,
        big_e: 0.0,
        iterations: 0.0,
        iterations_converged: 0.0,
        max_iterations: 0,
        failures: Vec::new(),
        accepted: 0,
        rejections: Vec::new(),
        path_smin_median: f64::NAN,
    };
    let mut smins = Vec::with_capacity(TRAJECTORY_SAMPLES);
    for k in 0..TRAJECTORY_SAMPLES {
        let time = k as f64 / (TRAJECTORY_SAMPLES - 1) as f64;
        let mut qt = q_init;
        for ((v, &a), &b) in qt.iter_mut().zip(q_init.iter()).zip(q_final.iter()) {
            *v = lspb(a, b, 1.0, time);
        }
        let target = fk(robot, &qt)?;
        let smin = singularity(robot, &jacobian(robot, &qt)?).min_singular_value;
        smins.push(smin);
        let informed = informed_ik(
            robot,
            model,
            &no_obstacles,
            &target,
            &q,
            &opts,
            &mut scratch,
        )?;
        let r = informed.ik;
        row.accepted += usize::from(informed.success());
        if let (true, Some(f)) = (r.converged, informed.failure) {
            row.rejections.push((time, f.name()));
        }
        let reached = fk(robot, &r.q)?;
        row.solves += 1;
        row.converged += usize::from(r.converged);
        row.position += (target.translation.vector - reached.translation.vector).norm();
        row.quaternion += quaternion_distance(&target, &reached);
        row.angle += r.orientation_error;
        row.big_e += r.error;
        row.iterations += r.iterations as f64;
        if r.converged {
            row.iterations_converged += r.iterations as f64;
        } else {
            row.failures.push((time, r.error, smin));
        }
        row.max_iterations = row.max_iterations.max(r.iterations);
        q = r.q;
    }
    let n = row.solves as f64;
    row.position /= n;
    row.quaternion /= n;
    row.angle /= n;
    row.big_e /= n;
    row.iterations /= n;
    row.iterations_converged /= row.converged.max(1) as f64;
    row.path_smin_median = median(smins);
    Ok(row)
}

/// The IK of `cases` environment steps: episodes start at the `e1` home; each step asks for
/// the current end-effector position plus a displacement uniform in ±0.04 m per axis (redrawn
/// while it would leave the Search box, where the environment would not call IK), with the
/// home orientation, warm-started from the current joints. A converged step moves the arm
/// there; a failed one ends the episode (the environment truncates), as do 100 steps.
fn env_steps(
    t: &ThesisRobot,
    robot: &Robot,
    opts: &IkOptions,
    cases: usize,
    seed: u64,
) -> Result<StepRow, BenchError> {
    let home = *robot.home("e1").ok_or_else(|| {
        BenchError::Input(format!("{}: no `e1` home in the robot file", robot.name()))
    })?;
    let home_pose = fk(robot, &home)?;
    let (centre, size) = t.search;
    let lo = Vector3::from_fn(|k, _| centre[k] - 0.5 * size[k]);
    let hi = Vector3::from_fn(|k, _| centre[k] + 0.5 * size[k]);
    let inside = |p: &Vector3<f64>| (0..3).all(|k| p[k] >= lo[k] && p[k] <= hi[k]);

    let mut rng = StdRng::seed_from_u64(seed);
    let mut q = home;
    let mut p = home_pose.translation.vector;
    let mut step_in_episode = 0;
    let mut times_ns = Vec::with_capacity(cases);
    let (mut converged, mut iterations, mut resets, mut limit_failures) = (0, 0, 0, 0);
    let mut failed_smin_max = f64::NAN;
    while times_ns.len() < cases {
        let mut goal = None;
        for _ in 0..1000 {
            let d = Vector3::from_fn(|_, _| rng.random_range(-STEP_FACTOR..=STEP_FACTOR));
            if inside(&(p + d)) {
                goal = Some(p + d);
                break;
            }
        }
        let Some(goal) = goal else {
            return Err(BenchError::Failed(format!(
                "{}: no step from {p:?} stays inside the Search box",
                robot.name()
            )));
        };
        let target = Pose::from_parts(Translation3::from(goal), home_pose.rotation);
        let t0 = Instant::now();
        let r: IkResult = ik(robot, black_box(&target), black_box(&q), opts)?;
        times_ns.push(t0.elapsed().as_nanos() as f64);
        iterations += r.iterations;
        step_in_episode += 1;
        if r.converged {
            converged += 1;
            q = r.q;
            p = fk(robot, &q)?.translation.vector;
        }
        if !r.converged {
            resets += 1;
            limit_failures += usize::from(r.status == IkStatus::JointLimit);
            // Where the solver stopped, not where it started: a stall next to a singularity
            // shows up as a tiny σ_min there.
            let smin = singularity(robot, &jacobian(robot, &r.q)?).min_singular_value;
            failed_smin_max = if failed_smin_max.is_nan() {
                smin
            } else {
                failed_smin_max.max(smin)
            };
        }
        if !r.converged || step_in_episode == EPISODE_STEPS {
            q = home;
            p = home_pose.translation.vector;
            step_in_episode = 0;
        }
    }
    let total_s: f64 = times_ns.iter().sum::<f64>() * 1e-9;
    times_ns.sort_by(f64::total_cmp);
    let n = times_ns.len();
    let p99 = if n == 0 {
        f64::NAN
    } else {
        times_ns[((0.99 * n as f64).ceil() as usize).clamp(1, n) - 1]
    };
    Ok(StepRow {
        cases: n,
        converged,
        mean_iterations: iterations as f64 / n.max(1) as f64,
        median_us: median(times_ns) * 1e-3,
        p99_us: p99 * 1e-3,
        solves_per_s: n as f64 / total_s,
        resets,
        limit_failures,
        failed_smin_max,
        home_smin: singularity(robot, &jacobian(robot, &home)?).min_singular_value,
    })
}

/// Builds the Markdown report.
fn render(
    args: &KinematicsOptions,
    sizes: &Sizes,
    dir: &std::path::Path,
    fk_rows: &[FkRow],
    traj_rows: &[TrajRow],
    step_rows: &[[StepRow; 2]],
) -> Result<String, std::fmt::Error> {
    let mut s = String::new();
    let threads = std::thread::available_parallelism().map_or(0, |n| n.get());
    let profile = if cfg!(debug_assertions) {
        "debug (timings not representative)"
    } else {
        "release"
    };
    writeln!(s, "# Kinematics benchmark (thesis Tables 5.1 and 5.3)\n")?;
    writeln!(s, "- Command: `{}`", command_line())?;
    writeln!(s, "- Date: {}", utc_now())?;
    writeln!(
        s,
        "- Machine: {} {}, {} hardware threads available{}; build profile: {profile}",
        std::env::consts::OS,
        std::env::consts::ARCH,
        threads,
        cpu_model()
            .map(|m| format!(", CPU: {m}"))
            .unwrap_or_default()
    )?;
    if let Some(load) = load_average().map(|l| l.join(", ")) {
        // Other work on the machine shows up as timing noise; record how busy it was.
        writeln!(
            s,
            "- Load average at the end of the run (1, 5, 15 min): {load}"
        )?;
    }
    writeln!(
        s,
        "- Single-threaded measurement (one core, no parallelism), seed {}, robots from `{}`{}",
        args.seed,
        dir.display(),
        if args.quick {
            "; **quick mode**: small samples, indicative only"
        } else {
            ""
        }
    )?;
    writeln!(
        s,
        "- Thesis figures: Python (NumPy) on the author's machine; ours: Rust, `armgym-kinematics`.\n"
    )?;

    // Table 5.1
    writeln!(s, "## Table 5.1: forward kinematics\n")?;
    writeln!(
        s,
        "{} random configurations per robot, uniform within the joint limits, generated before \
         timing; each column is the median of {} timed passes over all of them (after one \
         warm-up pass; passes of the five functions interleaved), every result passed through `std::hint::black_box`. Standard = plain \
         product of standard-DH matrices (`fk_dh` of `to_standard`), modified = the same for \
         modified DH (`fk_dh` of `to_modified`), fast = `fk` (constant factors premultiplied, one \
         `sin_cos` per revolute joint; the thesis's \"simplified DH\" column is its closed-form \
         counterpart). Seconds are scaled to 100 000 calls.\n",
        sizes.samples, sizes.repeats
    )?;
    writeln!(
        s,
        "| robot | standard [s/10⁵] | thesis | modified [s/10⁵] | thesis | fast [s/10⁵] | thesis simplified | fast speed-up vs thesis simplified |"
    )?;
    writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|")?;
    for (t, r) in ROBOTS.iter().zip(fk_rows) {
        let per_1e5 = |ns: f64| ns * 1e5 * 1e-9;
        writeln!(
            s,
            "| {} | {:.5} | {:.2} | {:.5} | {:.2} | {:.5} | {:.2} | {:.0}× |",
            t.label,
            per_1e5(r.standard_ns),
            t.fk_seconds[0],
            per_1e5(r.modified_ns),
            t.fk_seconds[1],
            per_1e5(r.fast_ns),
            t.fk_seconds[2],
            t.fk_seconds[2] / per_1e5(r.fast_ns)
        )?;
    }
    writeln!(s, "\nPer call [ns], and agreement of the three FK paths:\n")?;
    writeln!(
        s,
        "| robot | DoF | standard fk_dh | modified fk_dh | fast fk | link_frames | jacobian | thesis simplified | max ‖Δp‖ fast vs DH [m] | max ‖ΔR‖∞ |"
    )?;
    writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")?;
    for (t, r) in ROBOTS.iter().zip(fk_rows) {
        writeln!(
            s,
            "| {} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.0} | {:.1e} | {:.1e} |",
            t.label,
            r.dof,
            r.standard_ns,
            r.modified_ns,
            r.fast_ns,
            r.link_frames_ns,
            r.jacobian_ns,
            t.fk_seconds[2] / 1e5 * 1e9,
            r.max_dp,
            r.max_dr
        )?;
    }

    // Table 5.3
    writeln!(
        s,
        "\n## Table 5.3: IK along a trapezoidal joint trajectory\n"
    )?;
    writeln!(
        s,
        "Per robot, the THESIS_CODE.md §5 test pair (initial → final; degrees, prismatic in \
         metres; IRB 14000 joint order J1, J2, J7, J3, J4, J5, J6). Joint trajectory: LSPB per \
         joint over [0, 1] s (v = 1.5·Δ/t_f, blend t_f/3), sampled at t = k/100, k = 0…100: \
         {TRAJECTORY_SAMPLES} samples, i.e. the start and 100 via points, as the thesis script's \
         dt = 0.01 grid. At every sample: target = fk(q(t)); informed LM (Sugihara damping, bias \
         1e-4), 1 waypoint, at most 500 iterations, converged when E < 1e-30, then the thesis's \
         checks on the solution: singular when σ_min(J) < 1e-10, self-collision on the robot \
         file's reduced pair list (**accepted** = converged and both checks passed); \
         warm-started from the previous solution (the first from the initial configuration, whose own sample then \
         takes 0 updates). Means over all {TRAJECTORY_SAMPLES} solves. Orientation error as in \
         the thesis: Euclidean distance between the sign-aligned unit quaternions of target and \
         reached pose; the rotation angle of R_d·Rᵀ is given too. **Iterations** count applied \
         updates; the thesis's counter may count one more per solve (the final check that \
         finds E below tolerance), so add up to 1 when comparing.\n"
    )?;
    writeln!(
        s,
        "| robot | converged | accepted | pos. error [m] | thesis | orient. error (quat.) | thesis | angle [rad] | E | thesis | iterations (mean) | thesis | mean of converged | max |"
    )?;
    writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    )?;
    for (t, r) in ROBOTS.iter().zip(traj_rows) {
        writeln!(
            s,
            "| {} | {}/{} | {} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.2} | {:.2} | {:.2} | {} |",
            t.label,
            r.converged,
            r.solves,
            r.accepted,
            r.position,
            t.ik_means[0],
            r.quaternion,
            t.ik_means[1],
            r.angle,
            r.big_e,
            t.ik_means[2],
            r.iterations,
            t.ik_means[3],
            r.iterations_converged,
            r.max_iterations
        )?;
    }
    for (t, r) in ROBOTS.iter().zip(traj_rows) {
        if !r.rejections.is_empty() {
            let list: Vec<String> = r
                .rejections
                .iter()
                .map(|(time, why)| format!("t = {time:.2} s ({why})"))
                .collect();
            writeln!(
                s,
                "\n{}: {} converged solves rejected by the informed checks: {}.",
                t.label,
                r.rejections.len(),
                list.join("; ")
            )?;
        }
        if r.failures.is_empty() {
            continue;
        }
        let list: Vec<String> = r
            .failures
            .iter()
            .map(|(time, e, smin)| {
                format!("t = {time:.2} s (E = {e:.1e}, σ_min(J(q(t))) = {smin:.1e})")
            })
            .collect();
        writeln!(
            s,
            "\n{}: {} of {} solves did not converge within 500 iterations: {}; median σ_min over the path: {:.1e}. A small σ_min means the path \
             passes close to a singularity, where the damped step shrinks and LM converges only \
             linearly.",
            t.label,
            r.failures.len(),
            r.solves,
            list.join("; "),
            r.path_smin_median
        )?;
    }

    // Environment steps
    writeln!(s, "\n## IK per environment step\n")?;
    writeln!(
        s,
        "{} solves per robot and setting. Episodes start at the `e1` home; each step targets the \
         current end-effector position plus a displacement uniform in ±{STEP_FACTOR} m per axis \
         (redrawn while it would leave the environment's Search box, THESIS_CODE.md §1.6, where \
         the environment would not call IK) with the home orientation, LM warm-started from the \
         current joints. A converged step moves the arm; a failed one ends the episode (as the \
         environment truncates), as do {EPISODE_STEPS} steps. Each solve is timed alone \
         (`Instant` around one `ik` call). Self-collision, singularity and obstacle checks of \
         the environment are not part of this measurement. solves/s = solves / summed solve time. Settings: **step** = 1 waypoint, \
         E < 1e-24, 100 iterations; **thesis env** = 5 waypoints, E < 1e-30, 100 iterations \
         per waypoint.\n",
        sizes.ik_cases
    )?;
    writeln!(
        s,
        "| robot | setting | converged | mean iterations | median [µs] | p99 [µs] | solves/s | failed steps (at a joint limit) |"
    )?;
    writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|")?;
    for (t, rows) in ROBOTS.iter().zip(step_rows) {
        for (name, r) in ["step", "thesis env"].iter().zip(rows) {
            writeln!(
                s,
                "| {} | {} | {:.2} % | {:.2} | {:.2} | {:.2} | {:.0} | {} ({}) |",
                t.label,
                name,
                100.0 * r.converged as f64 / r.cases.max(1) as f64,
                r.mean_iterations,
                r.median_us,
                r.p99_us,
                r.solves_per_s,
                r.resets,
                r.limit_failures
            )?;
        }
    }
    for (t, rows) in ROBOTS.iter().zip(step_rows) {
        for (name, r) in ["step", "thesis env"].iter().zip(rows) {
            if r.resets > 0 {
                writeln!(
                    s,
                    "\n{} ({name}): {} failed steps (no convergence within 100 iterations per \
                     waypoint); σ_min(J) where they stopped is at most {:.1e} (at the `e1` home: \
                     {:.1e}){}.",
                    t.label,
                    r.resets,
                    r.failed_smin_max,
                    r.home_smin,
                    // Only draw the conclusion the numbers support.
                    if r.failed_smin_max < 0.1 * r.home_smin {
                        ", i.e. they stall next to a singularity"
                    } else {
                        ""
                    }
                )?;
            }
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lspb_has_the_thesis_shape() {
        let (s0, sf) = (-1.2, 0.9);
        assert_eq!(lspb(s0, sf, 1.0, 0.0), s0);
        assert!((lspb(s0, sf, 1.0, 1.0) - sf).abs() < 1e-15);
        assert!((lspb(s0, sf, 1.0, 0.5) - 0.5 * (s0 + sf)).abs() < 1e-15);
        // Continuous at both blends, and cruising at 1.5·Δ/t_f in between.
        for tb in [1.0 / 3.0, 2.0 / 3.0] {
            let h = 1e-9;
            assert!((lspb(s0, sf, 1.0, tb - h) - lspb(s0, sf, 1.0, tb + h)).abs() < 1e-8);
        }
        let v = (lspb(s0, sf, 1.0, 0.6) - lspb(s0, sf, 1.0, 0.4)) / 0.2;
        assert!((v - 1.5 * (sf - s0)).abs() < 1e-12);
        // Monotone for a monotone move; constant for no move.
        let mut last = s0;
        for k in 0..=100 {
            let s = lspb(s0, sf, 1.0, k as f64 / 100.0);
            assert!(s >= last - 1e-15);
            last = s;
        }
        assert_eq!(lspb(0.3, 0.3, 1.0, 0.7), 0.3);
    }

    #[test]
    fn quaternion_distance_ignores_sign() {
        let a = Pose::identity();
        assert_eq!(quaternion_distance(&a, &a), 0.0);
        let b = armgym_kinematics::pose_from_rpy([0.0; 3], [0.0, 0.0, 0.1]);
        let d = quaternion_distance(&a, &b);
        assert!((d - 2.0 * (0.025f64).sin()).abs() < 1e-12, "{d}");
    }
}
