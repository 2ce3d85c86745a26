//! `armgym predict RUN_DIR [--target x,y,z|random] [--out DIR] [--seed S] [--sample]
//! [--actor auto|online|target]`: one episode of a trained run's policy towards one target, the
//! end-effector path, and its smoothing by a cubic B-spline as in the thesis's static-target
//! test (THESIS_CODE.md §2.4, §7.5).
//!
//! * The run is loaded exactly as `armgym eval` loads it (resolved `config.toml`, newest
//!   checkpoint = the final one of a finished run), and acts as `armgym eval` does: the
//!   policy's mean action by default, or with `--sample` as the thesis's scripts did, through
//!   SB3's `predict` with its default `deterministic=False` ([`armgym_rl::Agent::act_predict`]:
//!   a SAC policy samples, without exploration noise). DDPG and TD3 are deterministic either
//!   way; by default (`--actor auto`, as in `armgym eval`) the Polyak-averaged actor acts
//!   (DDPG's and TD3's target actor, SAC's averaged actor; a SAC run from before SAC kept one:
//!   its trained actor); `--actor online` makes the trained actor act (the thesis).
//! * Target: `--target x,y,z` (m); `--target random`, the first target of
//!   `armgym eval --seed S` (environment 0 of a batch seeded with S); without it, the thesis's
//!   static target, Target-box centre + (size_x/4, −size_y/4, 0). A target outside the task's
//!   Search box is an input error (the arm cannot move there: a commanded position outside it
//!   truncates the episode); one inside the Search box but outside the Target box is allowed
//!   with a warning on stderr and `"target_in_target_box": false` (the policy was trained on
//!   Target-box targets only).
//! * Path: the end-effector position (the achieved goal, in metres, f64) after reset and after
//!   every step until the episode is terminated or truncated.
//! * Smoothing: [`armgym_trajectory::smooth_path`], i.e.
//!   [`armgym_trajectory::BSpline::optimize_control_points`] with degree n = 3,
//!   M = 4 control points and chord-length knots, sampled at N = 100 parameters over the
//!   domain; Q₀ := P₀ and Q_{M−1} := P_last. The fit needs M < N_P and M > n (N_P: path points),
//!   so a path of 4 points is fitted with M = 3, n = 2, one of 3 points with M = 2, n = 1, and a
//!   2-point path is its own segment (degree 1, control points P₀ and P₁); the JSON's
//!   `"fallback"` says which (null for the thesis's fit).
//! * `mean_abs_position_error`: the mean, over the N = 100 spline samples, of each sample's
//!   distance to the path polyline (m); `max_abs_position_error` the largest. (The thesis
//!   defines an absolute position error only for its prediction test: the final distance to
//!   the target, here `final_distance`.)
//!
//! Files in `--out` (default `RUN_DIR/predict/`): `path.csv` (`step,x,y,z`), `bspline.csv`
//! (`i,u,x,y,z`, the 100 samples at parameter u) and `predict.svg` (x–y, x–z and y–z
//! projections of the path, the spline, its control polygon and the target, like the thesis's
//! Fig. B.1). JSON on stdout.

use crate::error::InputError;
use armgym_env::{Env, OBS_LEN};
use armgym_report::plot::{self, Mark, Panel, Series, View};
use armgym_trajectory::smoothing::{smooth_path, Smoothed, SAMPLES};
use nalgebra::Vector3;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `armgym predict`.
#[derive(clap::Args, Debug)]
pub struct PredictArgs {
    /// A run directory written by `armgym train`.
    pub run_dir: PathBuf,
    /// Target `x,y,z` in metres, or `random` (the first target of `armgym eval --seed S`);
    /// default: the thesis's static target, Target-box centre + (size_x/4, −size_y/4, 0).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub target: Option<String>,
    /// Output directory for path.csv, bspline.csv and predict.svg (default RUN_DIR/predict).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed of the environment's random stream (draws the target of `--target random`).
    #[arg(long, default_value_t = 12345)]
    pub seed: u64,
    /// How the policy acts: its mean action, or with `--sample` as the thesis (SAC samples).
    #[command(flatten)]
    pub actions: crate::actions_arg::ActionsArg,
    /// Which actor acts: `auto` (the run's policy: the Polyak-averaged actor, DDPG/TD3's target
    /// actor or SAC's averaged one), `online` (the trained actor, as the thesis) or `target`.
    #[arg(long, value_enum, default_value_t = crate::train_cmd::ActorArg::Auto)]
    pub actor: crate::train_cmd::ActorArg,
}

/// Which target the user asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
enum TargetChoice {
    Static,
    Random,
    Given([f64; 3]),
}

/// Parses `--target`: `x,y,z` (finite numbers, metres) or `random`.
fn parse_target(s: &str) -> Result<TargetChoice, InputError> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("random") {
        return Ok(TargetChoice::Random);
    }
    let bad = || {
        InputError(format!(
            "--target: expected x,y,z in metres (three comma-separated numbers) or `random`, \
             got {s:?}"
        ))
    };
    let parts: Vec<&str> = t.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut v = [0.0; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        *slot = p
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(bad)?;
    }
    Ok(TargetChoice::Given(v))
}

fn csv_path(path: &[[f64; 3]]) -> String {
    let mut s = String::from("step,x,y,z\n");
    for (i, p) in path.iter().enumerate() {
        s.push_str(&format!("{i},{},{},{}\n", p[0], p[1], p[2]));
    }
    s
}

fn csv_samples(samples: &[(f64, [f64; 3])]) -> String {
    let mut s = String::from("i,u,x,y,z\n");
    for (i, (u, p)) in samples.iter().enumerate() {
        s.push_str(&format!("{i},{u},{},{},{}\n", p[0], p[1], p[2]));
    }
    s
}

/// The three projections (x–y, x–z, y–z) of path, spline, control polygon and target.
fn render_svg(
    title: &str,
    path: &[[f64; 3]],
    smooth: &Smoothed,
    target: [f64; 3],
) -> anyhow::Result<String> {
    let axis = ["x", "y", "z"];
    let control: Vec<[f64; 3]> = smooth
        .spline
        .control_points()
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let proj = |pts: &[[f64; 3]], u: usize, v: usize| -> Vec<(f64, f64)> {
        pts.iter().map(|p| (p[u], p[v])).collect()
    };
    let curve: Vec<[f64; 3]> = smooth.samples.iter().map(|(_, p)| *p).collect();
    let panels: Vec<Panel> = [(0, 1), (0, 2), (1, 2)]
        .into_iter()
        .map(|(u, v)| {
            let mut p = Panel::new(
                format!("{}–{}", axis[u], axis[v]),
                format!("{} [m]", axis[u]),
                format!("{} [m]", axis[v]),
            );
            p.view = View::EqualAspect;
            p.legend = plot::LegendPosition::UpperLeft;
            p.series = vec![
                Series::new(
                    "control polygon",
                    proj(&control, u, v),
                    plot::GREY,
                    Mark::Dashed,
                ),
                Series::new(
                    "path (achieved goal)",
                    proj(path, u, v),
                    plot::BLUE,
                    Mark::LineDots,
                ),
                Series::new(
                    format!("B-spline (degree {})", smooth.spline.degree()),
                    proj(&curve, u, v),
                    plot::ORANGE,
                    Mark::Line,
                ),
                Series::new(
                    "target",
                    vec![(target[u], target[v])],
                    plot::RED,
                    Mark::Cross,
                ),
            ];
            p
        })
        .collect();
    Ok(plot::render(title, &panels, 3, (480, 500))?)
}

fn round6(v: f64) -> String {
    format!("{:.4}", v + 0.0)
}

/// A trained run's policy ready to act in its environment (as `armgym predict` and
/// `armgym view` load it): `run_dir` must be a directory; threads set from the run's
/// configuration; the agent's observation size checked against the environment's.
pub(crate) fn load_acting(
    run_dir: &std::path::Path,
    actor: crate::train_cmd::ActorArg,
) -> anyhow::Result<(
    Box<dyn armgym_rl::OffPolicyAlgorithm>,
    armgym_rl::ActorWeights,
    std::sync::Arc<armgym_env::EnvSpec>,
)> {
    if !run_dir.is_dir() {
        return Err(InputError(format!(
            "RUN_DIR {}: not a directory (expected a run directory written by armgym train)",
            run_dir.display()
        ))
        .into());
    }
    let (resolved, agent, acting) = crate::train_cmd::load(run_dir, actor)?;
    armgym_rl::run::set_threads(resolved.run.training.threads);
    let spec = armgym_rl::run::env_spec(&resolved).map_err(InputError)?;
    if agent.obs_dim() != OBS_LEN {
        anyhow::bail!(
            "{}: the agent expects observations of {} values, the environment gives {OBS_LEN}",
            run_dir.display(),
            agent.obs_dim()
        );
    }
    Ok((agent, acting, spec))
}

/// Runs the command.
pub fn run(args: &PredictArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let choice = match &args.target {
        Some(s) => parse_target(s)?,
        None => TargetChoice::Static,
    };
    let (mut agent, acting, spec) = load_acting(&args.run_dir, args.actor)?;
    let task = spec.task();
    let mut env = Env::new(spec.clone(), args.seed, 0);
    let (target, source) = match choice {
        TargetChoice::Static => (task.static_target(), "static"),
        TargetChoice::Random => (env.goal(), "random"),
        TargetChoice::Given(t) => (t, "argument"),
    };
    let tv = Vector3::from(target);
    let fmt_box = |b: &armgym_collision::Aabb| {
        format!(
            "[{}, {}] × [{}, {}] × [{}, {}]",
            b.min.x, b.max.x, b.min.y, b.max.y, b.min.z, b.max.z
        )
    };
    if !task.search.contains(&tv) {
        return Err(InputError(format!(
            "--target ({}, {}, {}) is outside the Search box {} of task {}: the arm cannot \
             move there",
            target[0],
            target[1],
            target[2],
            fmt_box(&task.search),
            task.name
        ))
        .into());
    }
    let in_target_box = task.target.contains(&tv);
    if !in_target_box {
        eprintln!(
            "armgym predict: warning: --target ({}, {}, {}) is outside the Target box {} of \
             task {} (the policy was trained on targets drawn from it)",
            target[0],
            target[1],
            target[2],
            fmt_box(&task.target),
            task.name
        );
    }

    let ep = armgym_rl::run_episode(
        agent.as_mut(),
        &mut env,
        target,
        args.actions.how().is_deterministic(),
    )?;
    let smooth =
        smooth_path(&ep.path).map_err(|e| anyhow::anyhow!("cannot smooth the path: {e}"))?;

    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| args.run_dir.join("predict"));
    let path_csv = dir.join("path.csv");
    let spline_csv = dir.join("bspline.csv");
    let svg_file = dir.join("predict.svg");
    crate::files::write_atomic(&path_csv, csv_path(&ep.path).as_bytes())?;
    crate::files::write_atomic(&spline_csv, csv_samples(&smooth.samples).as_bytes())?;
    let title = format!(
        "{} {} {}: target ({}, {}, {}) m, {} steps, {}",
        spec.robot().name(),
        task.name,
        agent.name(),
        round6(target[0]),
        round6(target[1]),
        round6(target[2]),
        ep.steps,
        if ep.success { "success" } else { "no success" }
    );
    let svg = render_svg(&title, &ep.path, &smooth, target)?;
    crate::files::write_atomic(&svg_file, svg.as_bytes())?;

    let control: Vec<Vec<f64>> = smooth
        .spline
        .control_points()
        .map(<[f64]>::to_vec)
        .collect();
    let json = serde_json::json!({
        "run_dir": args.run_dir.display().to_string(),
        "algorithm": agent.name(),
        "actor": acting.name(),
        "robot": spec.robot().name(),
        "task": task.name,
        "actions": args.actions.how().name(),
        "seed": args.seed,
        "target": target,
        "target_source": source,
        "target_in_target_box": in_target_box,
        "steps": ep.steps,
        "success": ep.success,
        "end_reason": ep.end_reason,
        "final_distance": ep.final_distance,
        "reward": ep.reward,
        "path": ep.path,
        "degree": smooth.spline.degree(),
        "num_control_points": smooth.spline.num_control_points(),
        "control_points": control,
        "knots": smooth.spline.knots(),
        "knot_method": "chord-length",
        "samples": SAMPLES,
        "fallback": smooth.fallback,
        "mean_abs_position_error": smooth.mean_error,
        "max_abs_position_error": smooth.max_error,
        "files": {
            "path_csv": path_csv.display().to_string(),
            "bspline_csv": spline_csv.display().to_string(),
            "svg": svg_file.display().to_string(),
        },
    });
    writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_parse_or_name_the_argument() {
        assert_eq!(
            parse_target(" 0.3, -0.1 ,0.1").unwrap(),
            TargetChoice::Given([0.3, -0.1, 0.1])
        );
        assert_eq!(parse_target("random").unwrap(), TargetChoice::Random);
        for bad in ["", "1,2", "1,2,3,4", "a,b,c", "1,2,inf", "1,,2"] {
            assert!(parse_target(bad).unwrap_err().0.starts_with("--target"));
        }
    }
}
