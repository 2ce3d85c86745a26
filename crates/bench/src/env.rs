//! The environment benchmark (`armgym bench env`): steps N reach environments with uniformly random actions on a chosen
//! number of threads, prints a JSON summary per configuration on stdout (one object per
//! line), and returns a Markdown report (`results/bench/env.md`): the speed beside the thesis's and other
//! implementations' figures, where one step's time goes, and the scripted proportional
//! controller's success rate on every robot.
//!
//! Without `--preset` and `--swept` it runs the standard set: the thesis's IK settings and the
//! fast preset, each without and with swept collision checks (8 samples). With either option it
//! runs that one configuration. All draws are seeded.

use crate::error::BenchError;
use crate::report::load_average as load_fields;
use crate::robots::THESIS_ROBOTS;
use armgym_collision::{check_configuration, informed_ik, CollisionScratch, InformedIkOptions};
use armgym_env::policy::{proportional, random_actions};
use armgym_env::rayon::ThreadPoolBuilder;
use armgym_env::{
    EndReason, Env, EnvConfig, EnvSpec, IkConfig, IkPreset, StepBatch, VecEnv, ACTION_LEN,
};
use armgym_kinematics::{fk, ik, jacobian, singularity, JointVector, Pose};
use nalgebra::{Translation3, Vector3};
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::fmt::Write as _;
use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Swept samples of the standard set's swept rows.
const SUITE_SWEPT: usize = 8;

/// Random-action steps per robot and task of the thesis-vs-fast comparison (at most
/// `--steps`).
const COMPARE_STEPS: usize = 5_000;

/// Settings of the environment benchmark (`armgym bench env`).
#[derive(Clone, Debug)]
pub struct EnvOptions {
    /// Robot: a file stem in the robots directory (`ur3`, `irb120`, …) or a robot file path.
    pub robot: String,
    /// Task of the robot file (`e1`, `e2`).
    pub task: String,
    /// Environments stepped together (at least 1).
    pub envs: usize,
    /// Environment steps in all (rounded up to a multiple of `envs`; at least 1).
    pub steps: usize,
    /// Threads (default: the machine's cores; at least 1).
    pub threads: Option<usize>,
    /// IK preset of a single run (with `swept` unset too: the standard set).
    pub preset: Option<IkPreset>,
    /// Swept collision samples per step of a single run (0 = off).
    pub swept: Option<usize>,
    /// Seed of the environments and the actions.
    pub seed: u64,
    /// Targets per robot for the proportional-controller table (0: skip it).
    pub controller_episodes: usize,
    /// Directory holding the robot files; see [`crate::robots_dir`].
    pub robots_dir: PathBuf,
}

/// One timed configuration's results.
struct Run {
    preset: IkPreset,
    swept: usize,
    steps: usize,
    seconds: f64,
    /// On-CPU and waiting-for-a-CPU seconds of this process's threads during the run.
    cpu: Option<(f64, f64)>,
    episodes: usize,
    successes: usize,
    length_sum: u64,
    ik_steps: usize,
    ik_iterations: u64,
    swept_failures: usize,
    reasons: [usize; EndReason::ALL.len()],
}

impl Run {
    fn steps_per_second(&self) -> f64 {
        self.steps as f64 / self.seconds
    }
    /// Steps per second of CPU time actually received: what the machine gives per core
    /// when nothing else runs (less the parallel overhead).
    fn steps_per_cpu_second(&self) -> Option<f64> {
        self.cpu
            .filter(|c| c.0 > 0.0)
            .map(|c| self.steps as f64 / c.0)
    }
    /// Share of the threads' time spent waiting for a CPU (other processes' load).
    fn wait_share(&self) -> Option<f64> {
        self.cpu
            .filter(|c| c.0 + c.1 > 0.0)
            .map(|c| c.1 / (c.0 + c.1))
    }
    fn success_rate(&self) -> f64 {
        self.successes as f64 / self.episodes.max(1) as f64
    }
    fn mean_length(&self) -> f64 {
        self.length_sum as f64 / self.episodes.max(1) as f64
    }
    fn mean_iterations(&self) -> f64 {
        self.ik_iterations as f64 / self.ik_steps.max(1) as f64
    }
}

/// Where one step's time goes, one thread [µs per call].
struct Breakdown {
    problems: usize,
    ik: f64,
    informed: f64,
    checks: f64,
    svd: f64,
    fk: f64,
    step: f64,
    iterations: f64,
}

/// One row of the controller table.
struct ControllerRow {
    label: &'static str,
    task: String,
    preset: IkPreset,
    episodes: usize,
    successes: usize,
    success_steps: u64,
    reasons: [usize; EndReason::ALL.len()],
}

fn robot_path(dir: &Path, robot: &str) -> PathBuf {
    if robot.ends_with(".toml") || robot.contains('/') {
        PathBuf::from(robot)
    } else {
        dir.join(format!("{robot}.toml"))
    }
}

fn config(task: &str, preset: IkPreset, swept: usize) -> EnvConfig {
    EnvConfig {
        ik: IkConfig::preset(preset),
        swept_samples: swept,
        ..EnvConfig::for_task(task)
    }
}

fn load_average() -> Option<String> {
    load_fields().map(|l| l.join(" "))
}

fn load_spec(file: &Path, cfg: EnvConfig) -> Result<Arc<EnvSpec>, BenchError> {
    EnvSpec::load(file, cfg)
        .map(Arc::new)
        .map_err(|e| BenchError::Input(e.to_string()))
}

/// Runs the benchmark: writes one JSON object per configuration to `out` (one line each, as
/// it finishes; progress on stderr) and returns the Markdown report.
///
/// # Errors
/// [`BenchError::Input`] for zero sizes or a robot file or task that does not load;
/// [`BenchError::Failed`] when the thread pool does not start or `out` cannot be written.
pub fn run(args: &EnvOptions, out: &mut dyn Write) -> Result<String, BenchError> {
    if args.envs == 0 || args.steps == 0 || args.threads == Some(0) {
        return Err(BenchError::Input(
            "--envs, --steps and --threads must be at least 1".into(),
        ));
    }
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let dir = &args.robots_dir;
    let file = robot_path(dir, &args.robot);
    let configs: Vec<(IkPreset, usize)> = match (args.preset, args.swept) {
        (None, None) => vec![
            (IkPreset::Thesis, 0),
            (IkPreset::Fast, 0),
            (IkPreset::Thesis, SUITE_SWEPT),
            (IkPreset::Fast, SUITE_SWEPT),
        ],
        (p, s) => vec![(p.unwrap_or(IkPreset::Thesis), s.unwrap_or(0))],
    };
    // Validate every configuration before timing any.
    let specs: Vec<Arc<EnvSpec>> = configs
        .iter()
        .map(|&(p, s)| load_spec(&file, config(&args.task, p, s)))
        .collect::<Result<_, _>>()?;
    let pool = ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| BenchError::Failed(format!("cannot start {threads} threads: {e}")))?;
    let load_start = load_average();
    let batch_steps = args.steps.div_ceil(args.envs);
    let mut runs = Vec::new();
    for spec in &specs {
        let cfg = spec.config();
        eprintln!(
            "bench env: {} {}, {} preset, swept {} …",
            spec.robot().name(),
            cfg.task,
            cfg.ik.preset.name(),
            cfg.swept_samples
        );
        let run = pool.install(|| time_run(spec, args.envs, batch_steps, args.seed))?;
        writeln!(out, "{}", json(&run, spec, args, threads, &load_start))?;
        out.flush()?;
        runs.push(run);
    }
    let load_end = load_average();
    eprintln!("bench env: breakdown (one thread) …");
    let breakdown = breakdown(&specs[0], args.seed, args.steps.min(20_000));
    let mut controller = Vec::new();
    let mut compare = Vec::new();
    if args.controller_episodes > 0 {
        eprintln!("bench env: proportional controller on every robot …");
        for (stem, label) in THESIS_ROBOTS.iter().map(|t| (t.file, t.name)) {
            for task in ["e1", "e2"] {
                for preset in [IkPreset::Thesis, IkPreset::Fast] {
                    let spec =
                        load_spec(&dir.join(format!("{stem}.toml")), config(task, preset, 0))?;
                    controller.push(controller_row(
                        &spec,
                        label,
                        args.controller_episodes,
                        args.seed,
                    ));
                }
            }
        }
        eprintln!("bench env: thesis vs fast preset on every robot …");
        for (stem, label) in THESIS_ROBOTS.iter().map(|t| (t.file, t.name)) {
            for task in ["e1", "e2"] {
                let file = dir.join(format!("{stem}.toml"));
                let a = load_spec(&file, config(task, IkPreset::Thesis, 0))?;
                let b = load_spec(&file, config(task, IkPreset::Fast, 0))?;
                compare.push(compare_presets(
                    &a,
                    &b,
                    label,
                    args.seed,
                    COMPARE_STEPS.min(args.steps),
                ));
            }
        }
    }
    let report = render(&Report {
        args,
        spec: &specs[0],
        threads,
        runs: &runs,
        breakdown: &breakdown,
        controller: &controller,
        compare: &compare,
        load: (&load_start, &load_end),
    });
    Ok(report)
}

fn time_run(
    spec: &Arc<EnvSpec>,
    n: usize,
    batch_steps: usize,
    seed: u64,
) -> Result<Run, BenchError> {
    let mut env = VecEnv::new(spec.clone(), n, seed);
    let mut batch = StepBatch::new(n);
    let mut actions = vec![0.0f32; n * ACTION_LEN];
    let mut rng = StdRng::seed_from_u64(seed ^ 0x5eed_ac71);
    let mut run = Run {
        preset: spec.config().ik.preset,
        swept: spec.config().swept_samples,
        steps: n * batch_steps,
        seconds: 0.0,
        cpu: None,
        episodes: 0,
        successes: 0,
        length_sum: 0,
        ik_steps: 0,
        ik_iterations: 0,
        swept_failures: 0,
        reasons: [0; EndReason::ALL.len()],
    };
    // A short warm-up (thread pool, caches), not counted.
    for _ in 0..batch_steps.min(20) {
        random_actions(&mut rng, &mut actions);
        env.step(&actions, &mut batch)?;
    }
    let mut env = VecEnv::new(spec.clone(), n, seed);
    let cpu0 = cpu_times();
    let t0 = Instant::now();
    for _ in 0..batch_steps {
        random_actions(&mut rng, &mut actions);
        env.step(&actions, &mut batch)?;
        for (k, info) in batch.info.iter().enumerate() {
            if info.ik_iterations > 0 || info.truncation.is_some_and(is_ik_reason) {
                run.ik_steps += 1;
                run.ik_iterations += u64::from(info.ik_iterations);
            }
            if let Some(r) = info.end_reason(batch.terminated[k]) {
                run.episodes += 1;
                run.successes += usize::from(info.is_success);
                run.length_sum += u64::from(info.episode_length);
                run.reasons[r as usize] += 1;
                run.swept_failures += usize::from(info.swept);
            }
        }
    }
    run.seconds = t0.elapsed().as_secs_f64();
    run.cpu = cpu0.zip(cpu_times()).map(|(a, b)| (b.0 - a.0, b.1 - a.1));
    Ok(run)
}

/// This thread's on-CPU seconds (Linux `/proc/thread-self/schedstat`).
fn thread_cpu() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

/// Times a single-threaded loop by the CPU time the thread received (so other processes'
/// load does not count), or by the wall clock where that is not available.
#[derive(Clone, Copy)]
struct Stopwatch {
    wall: Instant,
    cpu: Option<f64>,
}

impl Stopwatch {
    fn start() -> Stopwatch {
        Stopwatch {
            wall: Instant::now(),
            cpu: thread_cpu(),
        }
    }
    fn seconds(&self) -> f64 {
        match (self.cpu, thread_cpu()) {
            (Some(a), Some(b)) => b - a,
            _ => self.wall.elapsed().as_secs_f64(),
        }
    }
}

/// On-CPU and waiting-for-a-CPU seconds summed over this process's threads (Linux
/// `/proc/self/task/*/schedstat`), or `None` where that is not available.
fn cpu_times() -> Option<(f64, f64)> {
    let (mut run, mut wait) = (0u64, 0u64);
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(entry.ok()?.path().join("schedstat")).ok()?;
        let mut fields = text.split_whitespace();
        run += fields.next()?.parse::<u64>().ok()?;
        wait += fields.next()?.parse::<u64>().ok()?;
    }
    Some((run as f64 * 1e-9, wait as f64 * 1e-9))
}

fn is_ik_reason(r: EndReason) -> bool {
    !matches!(
        r,
        EndReason::OutsideSearch | EndReason::TimeLimit | EndReason::Success
    )
}

fn json(
    run: &Run,
    spec: &EnvSpec,
    args: &EnvOptions,
    threads: usize,
    load: &Option<String>,
) -> String {
    let reasons: serde_json::Map<String, serde_json::Value> = EndReason::ALL
        .iter()
        .map(|r| (r.name().to_string(), run.reasons[*r as usize].into()))
        .collect();
    serde_json::json!({
        "robot": spec.robot().name(),
        "env": spec.config().task,
        "envs": args.envs,
        "threads": threads,
        "preset": run.preset.name(),
        "swept": run.swept,
        "steps": run.steps,
        "seconds": run.seconds,
        "steps_per_second": run.steps_per_second(),
        "cpu_seconds": run.cpu.map(|c| c.0),
        "steps_per_cpu_second": run.steps_per_cpu_second(),
        "cpu_wait_share": run.wait_share(),
        "episodes": run.episodes,
        "success_rate": run.success_rate(),
        "mean_episode_length": run.mean_length(),
        "mean_ik_iterations": run.mean_iterations(),
        "swept_failures": run.swept_failures,
        "end_reasons": reasons,
        "load_average": load,
    })
    .to_string()
}

/// µs of thread CPU time per call of a pass over `calls` calls, the pass repeated until it has
/// run for at least 0.2 s of CPU time (the kernel's per-thread CPU clock read through
/// schedstat advances in scheduler ticks, so a pass of a few milliseconds alone reads as
/// zero or one tick).
fn per_call(calls: usize, mut pass: impl FnMut()) -> f64 {
    if calls == 0 {
        return 0.0;
    }
    let t = Stopwatch::start();
    let mut passes = 0usize;
    loop {
        pass();
        passes += 1;
        let s = t.seconds();
        if s >= 0.2 {
            return s * 1e6 / (calls * passes) as f64;
        }
    }
}

/// Replays the IK problems of a random-action run on one thread and times the parts of a step.
fn breakdown(spec: &Arc<EnvSpec>, seed: u64, steps: usize) -> Breakdown {
    // Collect the problems (start joints, commanded pose) of the steps that solve IK.
    let mut env = Env::new(spec.clone(), seed, 0);
    let mut rng = StdRng::seed_from_u64(seed ^ 0xb7ea_6d0e);
    let mut problems: Vec<(JointVector, Pose)> = Vec::with_capacity(steps);
    let mut actions = Vec::with_capacity(steps);
    let mut a = [0.0f32; ACTION_LEN];
    for _ in 0..steps {
        random_actions(&mut rng, &mut a);
        let q = JointVector::from_slice(env.joints()).unwrap_or(JointVector::zeros(0));
        let p = Vector3::from(env.position());
        let mut cmd = p;
        for i in 0..3 {
            cmd[i] += f64::from(a[i].clamp(-1.0, 1.0)) * spec.config().step_size;
        }
        if spec.task().search.contains(&cmd) {
            problems.push((
                q,
                Pose::from_parts(Translation3::from(cmd), *spec.home_rotation()),
            ));
        }
        actions.push(a);
        let s = env.step(a);
        if s.terminated || s.truncated {
            env.reset();
        }
    }
    let robot = spec.robot();
    let opts: InformedIkOptions = *spec.ik_options();
    let mut scratch = CollisionScratch::default();
    let mut iterations = 0usize;
    let mut solved = Vec::with_capacity(problems.len());
    for (q, target) in &problems {
        if let Ok(r) = ik(robot, target, q, &opts.ik) {
            iterations += r.iterations;
            solved.push(r.q);
        }
    }
    let t_ik = per_call(problems.len(), || {
        for (q, target) in &problems {
            black_box(ik(robot, target, q, &opts.ik).ok());
        }
    });
    let t_informed = per_call(problems.len(), || {
        for (q, target) in &problems {
            black_box(
                informed_ik(
                    robot,
                    spec.model(),
                    spec.obstacles(),
                    target,
                    q,
                    &opts,
                    &mut scratch,
                )
                .ok(),
            );
        }
    });
    let t_checks = per_call(solved.len(), || {
        for q in &solved {
            black_box(
                check_configuration(
                    robot,
                    spec.model(),
                    spec.obstacles(),
                    q,
                    &opts,
                    &mut scratch,
                )
                .ok(),
            );
        }
    });
    let t_svd = per_call(solved.len(), || {
        for q in &solved {
            if let Ok(j) = jacobian(robot, black_box(q)) {
                black_box(singularity(robot, &j));
            }
        }
    });
    let t_fk = per_call(solved.len(), || {
        for q in &solved {
            black_box(fk(robot, black_box(q)).ok());
        }
    });
    let t_step = per_call(actions.len(), || {
        let mut env = Env::new(spec.clone(), seed, 0);
        for a in &actions {
            let s = env.step(*a);
            if s.terminated || s.truncated {
                env.reset();
            }
        }
    });
    Breakdown {
        problems: problems.len(),
        ik: t_ik,
        informed: t_informed,
        checks: t_checks,
        svd: t_svd,
        fk: t_fk,
        step: t_step,
        iterations: iterations as f64 / problems.len().max(1) as f64,
    }
}

fn controller_row(
    spec: &Arc<EnvSpec>,
    label: &'static str,
    episodes: usize,
    seed: u64,
) -> ControllerRow {
    let mut row = ControllerRow {
        label,
        task: spec.config().task.clone(),
        preset: spec.config().ik.preset,
        episodes,
        successes: 0,
        success_steps: 0,
        reasons: [0; EndReason::ALL.len()],
    };
    let mut env = Env::new(spec.clone(), seed, 0);
    for _ in 0..episodes {
        let mut obs = env.reset();
        loop {
            let s = env.step(proportional(spec, &obs));
            obs = s.obs;
            if let Some(r) = s.info.end_reason(s.terminated) {
                row.reasons[r as usize] += 1;
                if r == EndReason::Success {
                    row.successes += 1;
                    row.success_steps += u64::from(s.info.episode_length);
                }
                break;
            }
        }
    }
    row
}

/// The thesis and the fast preset stepped in lockstep with the same random actions.
struct CompareRow {
    label: &'static str,
    task: String,
    steps: usize,
    /// Steps where the two differ in terminated, truncated or the truncation reason.
    different_outcome: usize,
    max_dp: f64,
    max_dq: f64,
}

fn compare_presets(
    a: &Arc<EnvSpec>,
    b: &Arc<EnvSpec>,
    label: &'static str,
    seed: u64,
    steps: usize,
) -> CompareRow {
    let mut ea = Env::new(a.clone(), seed, 0);
    let mut eb = Env::new(b.clone(), seed, 0);
    let mut rng = StdRng::seed_from_u64(seed ^ 0xc0_4a7e);
    let mut act = [0.0f32; ACTION_LEN];
    let mut row = CompareRow {
        label,
        task: a.config().task.clone(),
        steps,
        different_outcome: 0,
        max_dp: 0.0,
        max_dq: 0.0,
    };
    for _ in 0..steps {
        random_actions(&mut rng, &mut act);
        let (x, y) = (ea.step(act), eb.step(act));
        let same = x.terminated == y.terminated
            && x.truncated == y.truncated
            && x.info.truncation == y.info.truncation;
        row.different_outcome += usize::from(!same);
        let dp = (Vector3::from(ea.position()) - Vector3::from(eb.position())).norm();
        let dq = ea
            .joints()
            .iter()
            .zip(eb.joints())
            .map(|(u, v)| (u - v).abs())
            .fold(0.0, f64::max);
        row.max_dp = row.max_dp.max(dp);
        row.max_dq = row.max_dq.max(dq);
        if x.terminated || x.truncated || y.terminated || y.truncated {
            // Same stream, same draws: both start the same next episode.
            ea.reset();
            eb.reset();
        }
    }
    row
}

fn reasons_text(reasons: &[usize; EndReason::ALL.len()]) -> String {
    let parts: Vec<String> = EndReason::ALL
        .iter()
        .filter(|r| reasons[**r as usize] > 0)
        .map(|r| format!("{} {}", r.name(), reasons[*r as usize]))
        .collect();
    parts.join(", ")
}

/// Everything the report shows.
struct Report<'a> {
    args: &'a EnvOptions,
    spec: &'a EnvSpec,
    threads: usize,
    runs: &'a [Run],
    breakdown: &'a Breakdown,
    controller: &'a [ControllerRow],
    compare: &'a [CompareRow],
    /// Load average at the start and the end of the timed runs.
    load: (&'a Option<String>, &'a Option<String>),
}

fn render(r: &Report<'_>) -> String {
    let Report {
        args,
        spec,
        threads,
        runs,
        breakdown: b,
        controller,
        compare,
        load: (load_start, load_end),
    } = *r;
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let na = || "n/a".to_string();
    let mut s = String::new();
    let _ = writeln!(s, "# Environment benchmark (issue 4)\n");
    let _ = writeln!(
        s,
        "Command: `armgym bench env --robot {} --env {} --envs {} --steps {} --threads {threads}{}{} \
         --seed {}` (uniformly random actions, seeded; one JSON line per configuration on \
         stdout). Machine: {cores} cores; load average (1, 5, 15 min) {} at the start, {} at the \
         end of the timed runs. The machine is shared with other builds: figures are lower bounds \
         when the load is above 0.\n",
        args.robot,
        args.task,
        args.envs,
        args.steps,
        args.preset
            .map(|p| format!(" --preset {}", p.name()))
            .unwrap_or_default(),
        args.swept.map(|k| format!(" --swept {k}")).unwrap_or_default(),
        args.seed,
        load_start.clone().unwrap_or_else(na),
        load_end.clone().unwrap_or_else(na),
    );
    let _ = writeln!(
        s,
        "## Speed: {} {}, {} environments, {threads} threads\n",
        spec.robot().name(),
        spec.config().task,
        args.envs
    );
    let _ = writeln!(
        s,
        "IK presets: thesis = LM, 5 waypoints, 100 iterations, E < 1e-30; fast = 1 waypoint, \
         E < 1e-20; both reject singular (σ_min < 1e-10), self-colliding and obstacle-touching \
         solutions. Swept = collisions also checked at that many equally spaced times inside \
         each step's quintic joint motion. Episodes end by leaving the Search box most of the \
         time under random actions, so about one step in ten solves no IK. Wall-clock steps/s \
         depend on what else runs; steps per CPU-second count only the CPU time this process's \
         threads received (Linux schedstat), and the time they spent waiting for a CPU shows \
         how contended the machine was.\n"
    );
    let _ = writeln!(
        s,
        "| configuration | steps/s (wall clock) | steps per CPU-second | × {threads} threads (idle-machine estimate) | time waiting for a CPU | episodes | success | mean length | mean LM iterations per solved step | end reasons |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or_else(|| "n/a".into(), f);
    for r in runs {
        let _ = writeln!(
            s,
            "| {} preset{} | {:.0} | {} | {} | {} | {} | {:.2} % | {:.2} | {:.1} | {} |",
            r.preset.name(),
            if r.swept > 0 {
                format!(", swept {}", r.swept)
            } else {
                String::new()
            },
            r.steps_per_second(),
            opt(r.steps_per_cpu_second(), &|v| format!("{v:.0}")),
            opt(r.steps_per_cpu_second(), &|v| format!(
                "{:.0}",
                v * threads as f64
            )),
            opt(r.wait_share(), &|v| format!("{:.0} %", 100.0 * v)),
            r.episodes,
            100.0 * r.success_rate(),
            r.mean_length(),
            r.mean_iterations(),
            reasons_text(&r.reasons)
        );
    }
    let _ = writeln!(
        s,
        "\nFor scale (figures from issue 4 and THESIS_CODE.md, measured elsewhere or on this \
         machine as stated there):\n"
    );
    let _ = writeln!(s, "| implementation | steps/s |");
    let _ = writeln!(s, "|---|---:|");
    let _ = writeln!(
        s,
        "| the thesis's PyBullet gym (101 physics ticks with a sleep per action; a 100 000-step run took 5–7 h) | ≈ 4–6 |"
    );
    let _ = writeln!(
        s,
        "| numpy reimplementation of E1 UR3, these IK settings, no collision model (24.6 LM iterations per step, 2.1–2.5 ms per step) | ≈ 450 |"
    );
    let _ = writeln!(
        s,
        "| Gymnasium-Robotics FetchReach (per CPU-second) | ≈ 1 300 |"
    );
    let _ = writeln!(s, "| PyBullet PandaReach (panda-gym) | ≈ 870 |");
    let _ = writeln!(
        s,
        "\n## Where a step's time goes (one thread, {} {}, {} preset{})\n\n\
         The IK problems (start joints, commanded pose) of {} random-action steps that stayed in \
         the Search box, replayed one by one and timed by the CPU time the thread received; \
         \"whole step\" replays the same actions through the environment (including the steps \
         that leave the box and the resets).\n",
        spec.robot().name(),
        spec.config().task,
        spec.config().ik.preset.name(),
        if spec.config().swept_samples > 0 {
            format!(", swept {}", spec.config().swept_samples)
        } else {
            String::new()
        },
        b.problems
    );
    let _ = writeln!(s, "| part | µs of CPU time per call |");
    let _ = writeln!(s, "|---|---:|");
    let _ = writeln!(
        s,
        "| LM solve alone (waypoints, {:.1} iterations on average) | {:.2} |",
        b.iterations, b.ik
    );
    let _ = writeln!(
        s,
        "| one LM iteration (solve / iterations: link frames, pose error, Jacobian, 6×6 LDLᵀ solve) | {:.3} |",
        b.ik / b.iterations.max(1e-9)
    );
    let _ = writeln!(
        s,
        "| informed IK (solve + checks of the solution) | {:.2} |",
        b.informed
    );
    let _ = writeln!(
        s,
        "| checks alone: link frames, Jacobian, singularity bound, box placement, self-collision pairs, obstacle | {:.2} |",
        b.checks
    );
    let _ = writeln!(
        s,
        "| for comparison: a full SVD of J (what the Cholesky singularity bound avoids) | {:.2} |",
        b.svd
    );
    let _ = writeln!(s, "| FK of the new joints (observation) | {:.3} |", b.fk);
    let _ = writeln!(s, "| whole environment step | {:.2} |", b.step);
    if !controller.is_empty() {
        let _ = writeln!(
            s,
            "\n## Scripted proportional controller, every robot\n\n\
             a = clip((p_d − p) / step, −1, 1) from each episode's observation, {} random \
             targets per row (seed {}), default configuration with the preset named. The issue's \
             numpy version of E1 UR3 reached 100 % of 200 targets in 4.8 steps on average.\n",
            args.controller_episodes, args.seed
        );
        let _ = writeln!(
            s,
            "| robot | task | IK preset | targets | success | mean steps to success | end reasons |"
        );
        let _ = writeln!(s, "|---|---|---|---:|---:|---:|---|");
        for r in controller {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.1} % | {:.2} | {} |",
                r.label,
                r.task.to_uppercase(),
                r.preset.name(),
                r.episodes,
                100.0 * r.successes as f64 / r.episodes.max(1) as f64,
                r.success_steps as f64 / r.successes.max(1) as f64,
                reasons_text(&r.reasons)
            );
        }
    }
    if !compare.is_empty() {
        let _ = writeln!(
            s,
            "\n## Thesis vs fast preset, the same random actions\n\n\
             Each robot and task stepped with both presets in lockstep (uniformly random \
             actions, both reset together whenever either episode ends). A step's outcome is \
             its terminated and truncated flags and reason. From a warm start a 4 cm step has \
             one nearby solution; on the 7-joint arms the two solvers may drift apart in the \
             null space, which the joint column shows.\n"
        );
        let _ = writeln!(
            s,
            "| robot | task | steps | steps with a different outcome | max end-effector difference [m] | max joint difference [rad or m] |"
        );
        let _ = writeln!(s, "|---|---|---:|---:|---:|---:|");
        for r in compare {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.1e} | {:.1e} |",
                r.label,
                r.task.to_uppercase(),
                r.steps,
                r.different_outcome,
                r.max_dp,
                r.max_dq
            );
        }
    }
    s
}
