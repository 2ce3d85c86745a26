//! Training runs end to end: every shipped experiment resolves, a short run writes logs,
//! TensorBoard events and checkpoints, and a resumed run keeps its counters and restores the
//! agent exactly.

use std::path::{Path, PathBuf};

use armgym_rl::latest_checkpoint;
use armgym_rl::run::{self, Resolved};
use armgym_rl::schema::apply_override;
use armgym_rl::ReachVecEnv;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(name: &str, sets: &[String]) -> Resolved {
    let file = root().join("experiments").join(name);
    let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    for s in sets {
        apply_override(&mut doc, s).unwrap();
    }
    run::resolve(doc, &file).unwrap()
}

/// The resolved document (a run's `config.toml`) has every key written out, and reading it
/// back, as text, gives the same configuration and the same document.
fn assert_written_out(r: &Resolved, path: &Path) {
    let name = path.display();
    let doc = &r.document;
    let env = doc["environment"].as_table().unwrap();
    for key in [
        "task",
        "step_size",
        "max_steps",
        "obstacle_penalty",
        "success_distance",
        "terminate_on_success",
        "profile",
        "step_duration",
        "velocity",
        "swept_samples",
        "normalize_observations",
        "sphere_mode",
        "obstacle_margin",
    ] {
        assert!(env.contains_key(key), "{name}: environment.{key}");
    }
    let ik = env["ik"].as_table().unwrap();
    for key in [
        "preset",
        "waypoints",
        "max_iterations",
        "tolerance",
        "singular_threshold",
        "damping_bias",
    ] {
        assert!(ik.contains_key(key), "{name}: environment.ik.{key}");
    }
    let agent = doc["agent"].as_table().unwrap();
    for key in [
        "algorithm",
        "preset",
        "learning_rate",
        "gamma",
        "batch_size",
        "tau",
        "learning_starts",
        "buffer_size",
        "net_arch",
        "train_freq",
        "gradient_steps",
    ] {
        assert!(agent.contains_key(key), "{name}: agent.{key}");
    }
    for key in ["total_timesteps", "seed", "threads", "eval_every"] {
        assert!(doc["training"].get(key).is_some(), "{name}: training.{key}");
    }
    for key in ["dir", "tensorboard", "csv"] {
        assert!(doc["logging"].get(key).is_some(), "{name}: logging.{key}");
    }
    let text = toml::to_string(doc).unwrap();
    let again = run::resolve(toml::from_str(&text).unwrap(), path)
        .unwrap_or_else(|e| panic!("{name}: the written document: {e}"));
    assert_eq!(&again.document, doc, "{name}");
    assert_eq!(again.run, r.run, "{name}");
    assert_eq!(
        again.experiment.environment.explicit(),
        r.experiment.environment.explicit(),
        "{name}"
    );
    assert_eq!(
        again.experiment.environment.ik.options(),
        r.experiment.environment.ik.options(),
        "{name}"
    );
}

#[test]
fn every_experiment_file_resolves() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("experiments")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let doc: toml::Table =
                toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let r = run::resolve(doc, &path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            run::env_spec(&r).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_written_out(&r, &path);
            n += 1;
        }
    }
    assert!(n >= 22, "{n} experiment files");
    // An unknown key is named.
    let file = root().join("experiments/ur3_e1_td3.toml");
    let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    apply_override(&mut doc, "agent.gama=0.9").unwrap();
    let e = run::resolve(doc, &file).unwrap_err();
    assert!(e.contains("gama"), "{e}");
}

/// Each `*_utd2.toml` is its published experiment with one change, two gradient steps after
/// every environment step: setting those two keys on the published file gives the same
/// resolved document, and nothing else differs.
#[test]
fn the_utd2_experiments_differ_from_the_published_ones_only_in_the_update_schedule() {
    let mut n = 0;
    for base in ["ur3_e1_td3", "ur3_e2_ddpg"] {
        let utd2 = load(&format!("{base}_utd2.toml"), &[]);
        let published = load(&format!("{base}.toml"), &[]);
        assert_ne!(utd2.document, published.document, "{base}");
        let set = load(
            &format!("{base}.toml"),
            &[
                "agent.train_freq=[1, \"step\"]".to_string(),
                "agent.gradient_steps=2".to_string(),
            ],
        );
        assert_eq!(utd2.document, set.document, "{base}");
        assert_eq!(utd2.run, set.run, "{base}");
        n += 1;
    }
    assert_eq!(n, 2);
}

/// `ur3_e2_derived_ddpg.toml` is the published E2 DDPG experiment on the derived task, and
/// nothing else changed: the derived task brings its own collision rule (a terminal failure
/// that costs 1.0), which the thesis's E2 task does not have, and an experiment's own keys
/// override it.
#[test]
fn the_derived_e2_experiment_differs_from_the_published_one_only_in_the_task() {
    let derived = load("ur3_e2_derived_ddpg.toml", &[]);
    let published = load("ur3_e2_ddpg.toml", &[]);
    assert_ne!(derived.document, published.document);
    let set = load(
        "ur3_e2_ddpg.toml",
        &["environment.task=\"e2_derived\"".to_string()],
    );
    assert_eq!(derived.document, set.document);
    assert_eq!(derived.run, set.run);
    let rule = |r: &Resolved| {
        let s = run::env_spec(r).unwrap();
        (s.collision(), s.collision_penalty())
    };
    use armgym_env::EndRule::{Terminate, Truncate};
    assert_eq!(rule(&derived), (Terminate, 1.0));
    assert_eq!(rule(&published), (Truncate, 0.0));
    let thesis_rule = load(
        "ur3_e2_derived_ddpg.toml",
        &[
            "environment.collision=\"truncate\"".to_string(),
            "environment.collision_penalty=0.0".to_string(),
        ],
    );
    assert_eq!(rule(&thesis_rule), (Truncate, 0.0));
    // Written out, the overrides stay in `config.toml`, so the run rebuilds the same rule.
    let env = thesis_rule.document["environment"].as_table().unwrap();
    assert_eq!(env["collision"].as_str(), Some("truncate"));
    assert_eq!(env["collision_penalty"].as_float(), Some(0.0));
}

fn small(seed: u64) -> Vec<String> {
    [
        "training.total_timesteps=400".to_string(),
        format!("training.seed={seed}"),
        "training.checkpoint_every=200".into(),
        "training.eval_every=200".into(),
        "training.eval_episodes=4".into(),
        "training.log_interval=2".into(),
        "agent.batch_size=32".into(),
        "agent.net_arch={ hidden = [32, 32], activation = \"relu\" }".into(),
        "environment.ik.preset=\"fast\"".into(),
    ]
    .to_vec()
}

#[test]
fn checkpoint_and_resume_keep_the_counters_and_the_agent() {
    let dir = std::env::temp_dir().join(format!("armgym-train-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let resolved = load("ur3_e1_td3.toml", &small(1));
    let s = run::train(&resolved, &dir, false, false).unwrap();
    assert!(s.total_timesteps >= 400);
    assert!(dir.join("config.toml").is_file());
    let progress = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    assert!(progress.starts_with("time/total_timesteps"));
    assert!(progress.lines().count() > 2);
    assert!(
        std::fs::read_to_string(dir.join("eval.csv"))
            .unwrap()
            .lines()
            .count()
            >= 2
    );
    // TensorBoard events decode with the SB3 tags.
    let tb = std::fs::read_dir(dir.join("tensorboard"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let scalars = armgym_rl::read_tensorboard_scalars(&std::fs::read(tb.path()).unwrap()).unwrap();
    for tag in [
        "rollout/success_rate",
        "rollout/ep_rew_mean",
        "train/critic_loss",
        "train/learning_rate",
        "time/fps",
    ] {
        assert!(scalars.iter().any(|(_, t, _)| t == tag), "{tag}");
    }
    // Two checkpoints kept at most, the newest at the end.
    let ckpts = std::fs::read_dir(dir.join("checkpoints")).unwrap().count();
    assert!(ckpts <= 2);
    let last = latest_checkpoint(&dir).unwrap();
    let first_updates = s.n_updates;

    // The loaded agent acts exactly as the trained one did at the checkpoint: load twice
    // and compare, then compare with the agent restored by resume below.
    let (_, mut a) = run::load_run(&dir, armgym_rl::ActorWeights::Online).unwrap();
    let spec = run::env_spec(&resolved).unwrap();
    let env = ReachVecEnv::new(spec, 1, 0);
    let obs: Vec<f32> = (0..12 * 5).map(|i| (i as f32 * 0.37).sin() * 0.3).collect();
    let mut act1 = vec![0.0; 15];
    a.act(&obs, true, &mut act1).unwrap();
    let mut b = run::build_agent(&resolved, &env).unwrap();
    let mut fresh = vec![0.0; 15];
    b.act(&obs, true, &mut fresh).unwrap();
    assert_ne!(act1, fresh, "training changed the policy");
    b.load(&last.join("agent")).unwrap();
    let mut act2 = vec![0.0; 15];
    b.act(&obs, true, &mut act2).unwrap();
    assert_eq!(act1, act2);
    assert_eq!(b.n_updates(), first_updates);

    // The target actor: loaded from the checkpoint it differs from the trained actor (it
    // averages its recent weights), and the final policy folder holds the same weights.
    let (_, mut t) = run::load_run(&dir, armgym_rl::ActorWeights::Target).unwrap();
    let mut act_t = vec![0.0; 15];
    t.act(&obs, true, &mut act_t).unwrap();
    assert_ne!(act_t, act1, "the target actor lags the trained one");
    // The actor the run delivers (no choice given) is TD3's target actor, and says so; the
    // summary names it too.
    assert_eq!(s.policy_actor.as_deref(), Some("target"));
    let run::LoadedPolicy {
        agent: mut d,
        actor: which,
        choice,
        ..
    } = run::load_policy_run(&dir, None).unwrap();
    assert_eq!(which, armgym_rl::ActorWeights::Target);
    assert_eq!(
        choice,
        run::ActorChoice::Validated,
        "train wrote policy/delivered.json"
    );
    let mut act_d = vec![0.0; 15];
    d.act(&obs, true, &mut act_d).unwrap();
    assert_eq!(act_d, act_t);
    // Without the delivery file (a run trained before deliveries) the averaged actor acts by
    // default, loaded over the trained one's weights: the same actions as load_run(Target).
    let delivered = armgym_rl::delivery::delivery_file(&dir);
    let aside = dir.join("delivered.json.aside");
    std::fs::rename(&delivered, &aside).unwrap();
    let run::LoadedPolicy {
        agent: mut d,
        actor: which,
        choice,
        ..
    } = run::load_policy_run(&dir, None).unwrap();
    assert_eq!(
        (which, choice),
        (armgym_rl::ActorWeights::Target, run::ActorChoice::Averaged)
    );
    d.act(&obs, true, &mut act_d).unwrap();
    assert_eq!(act_d, act_t);
    std::fs::rename(&aside, &delivered).unwrap();
    let policy = dir.join(armgym_rl::POLICY_DIR);
    for (which, want) in [
        (armgym_rl::ActorWeights::Online, &act1),
        (armgym_rl::ActorWeights::Target, &act_t),
    ] {
        let mut c = run::build_agent(&resolved, &env).unwrap();
        c.load_policy(&policy, which).unwrap();
        let mut got = vec![0.0; 15];
        c.act(&obs, true, &mut got).unwrap();
        assert_eq!(&got, want, "{which:?}");
    }

    // Resume to 700 steps: the global step continues from the checkpoint.
    let mut doc = resolved.document.clone();
    apply_override(&mut doc, "training.total_timesteps=700").unwrap();
    let more = run::resolve(doc, &dir.join("config.toml")).unwrap();
    let s2 = run::train(&more, &dir, true, false).unwrap();
    assert!(s2.total_timesteps >= 700);
    assert!(s2.n_updates > first_updates);
    assert!(s2.rows > s.rows);
    let progress = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let steps: Vec<u64> = progress
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(steps.windows(2).all(|w| w[0] <= w[1]), "{steps:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// progress.csv and eval.csv of `dir` without the wall-clock columns (fps, time elapsed).
fn logs_without_times(dir: &Path) -> (Vec<String>, String) {
    let progress = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
    let rows = progress
        .lines()
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != 2 && *i != 3)
                .map(|(_, f)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    let eval = std::fs::read_to_string(dir.join("eval.csv")).unwrap();
    (rows, eval)
}

#[test]
fn a_run_resumed_from_a_checkpoint_with_its_buffer_is_the_uninterrupted_run() {
    // TD3 on one environment trained per episode, and SAC + HER on three environments
    // trained per step with three gradient steps (so checkpoints fall mid-episode for
    // most copies, and the hindsight bookkeeping of running episodes must survive).
    let cases = [
        ("ur3_e1_td3.toml", vec![]),
        (
            "ur3_e2_sac_her.toml",
            vec![
                "training.n_envs=3".to_string(),
                "agent.gradient_steps=3".into(),
            ],
        ),
    ];
    for (name, extra) in cases {
        let base = std::env::temp_dir().join(format!(
            "armgym-exact-resume-{}-{}",
            std::process::id(),
            name.trim_end_matches(".toml")
        ));
        let _ = std::fs::remove_dir_all(&base);
        let mut sets = small(3);
        sets.extend(extra.clone());
        sets.push("training.save_replay=true".into());
        sets.push("logging.tensorboard=false".into());
        let full = load(name, &sets);
        let whole = base.join("whole");
        let s_whole = run::train(&full, &whole, false, false).unwrap();

        // The same run stopped at 200 steps, then resumed to 400.
        let mut first = sets.clone();
        first.push("training.total_timesteps=200".into());
        let cut = base.join("cut");
        run::train(&load(name, &first), &cut, false, false).unwrap();
        let ckpt = latest_checkpoint(&cut).unwrap();
        assert!(ckpt.join("replay.bin").is_file(), "{name}");
        assert!(ckpt.join("env_state.json").is_file(), "{name}");
        let more = run::resolve(full.document.clone(), &cut.join("config.toml")).unwrap();
        let s_cut = run::train(&more, &cut, true, false).unwrap();

        assert_eq!(s_cut.total_timesteps, s_whole.total_timesteps, "{name}");
        assert_eq!(s_cut.n_updates, s_whole.n_updates, "{name}");
        assert_eq!(s_cut.rows, s_whole.rows, "{name}");
        assert_eq!(
            s_cut.first_step_at_criterion, s_whole.first_step_at_criterion,
            "{name}"
        );
        let (rows_whole, eval_whole) = logs_without_times(&whole);
        let (rows_cut, eval_cut) = logs_without_times(&cut);
        assert!(rows_whole.len() > 5, "{name}: {rows_whole:?}");
        assert_eq!(rows_cut, rows_whole, "{name}: progress.csv");
        assert_eq!(eval_cut, eval_whole, "{name}: eval.csv");

        // The final policies act identically, both actors.
        let spec = run::env_spec(&full).unwrap();
        let env = ReachVecEnv::new(spec, 1, 0);
        let obs: Vec<f32> = (0..12 * 5).map(|i| (i as f32 * 0.61).cos() * 0.3).collect();
        let policy = armgym_rl::POLICY_DIR;
        for which in [
            armgym_rl::ActorWeights::Online,
            armgym_rl::ActorWeights::Target,
        ] {
            let mut acts = Vec::new();
            for dir in [&whole, &cut] {
                let mut a = run::build_agent(&full, &env).unwrap();
                // Every agent keeps a Polyak-averaged actor (SAC: `actor_average_tau`).
                a.load_policy(&dir.join(policy), which).unwrap();
                let mut out = vec![0.0; 15];
                a.act(&obs, true, &mut out).unwrap();
                acts.push(out);
            }
            assert_eq!(acts[0], acts[1], "{name}: {which:?}");
        }
        let _ = std::fs::remove_dir_all(&base);
    }
}

#[test]
fn a_damaged_environment_state_is_an_error_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("armgym-bad-env-state-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sets = small(4);
    sets.push("training.total_timesteps=200".into());
    sets.push("training.save_replay=true".into());
    sets.push("logging.tensorboard=false".into());
    let r = load("ur3_e1_td3.toml", &sets);
    run::train(&r, &dir, false, false).unwrap();
    let ckpt = latest_checkpoint(&dir).unwrap();
    let file = ckpt.join("env_state.json");
    let text = std::fs::read_to_string(&file).unwrap();
    // Another robot's joint count.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["env"][0]["q"].as_array_mut().unwrap().push(0.0.into());
    std::fs::write(&file, v.to_string()).unwrap();
    let mut doc = r.document.clone();
    apply_override(&mut doc, "training.total_timesteps=300").unwrap();
    let more = run::resolve(doc, &dir.join("config.toml")).unwrap();
    let err = run::train(&more, &dir, true, false)
        .unwrap_err()
        .to_string();
    assert!(err.contains("env_state.json"), "{err}");
    assert!(err.contains("q"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `stop_at_criterion` ends the run at the first logged row at the criterion (here 0, so the
/// first row), after that round's updates; without it the same run trains its full length.
#[test]
fn stop_at_criterion_ends_the_run_at_the_first_row_at_the_criterion() {
    let run_with = |stop: bool| {
        let mut sets = small(3);
        sets.extend([
            "training.criterion=0.0".to_string(),
            "training.eval_every=0".into(),
            "training.checkpoint_every=0".into(),
            format!("training.stop_at_criterion={stop}"),
        ]);
        let resolved = load("ur3_e1_td3.toml", &sets);
        let dir =
            std::env::temp_dir().join(format!("armgym-rl-stop-{stop}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let s = run::train(&resolved, &dir, false, false).unwrap();
        let csv = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
        let rows: Vec<String> = csv.lines().skip(1).map(str::to_string).collect();
        (s, rows)
    };
    let (stopped, rows) = run_with(true);
    assert_eq!(stopped.rows, 1, "{rows:?}");
    assert_eq!(rows.len(), 1);
    let first: u64 = rows[0].split(',').next().unwrap().parse().unwrap();
    assert_eq!(stopped.first_step_at_criterion, Some(first));
    // The round that logged the row finishes (an episode, then its updates), nothing more.
    assert!(stopped.total_timesteps >= first && stopped.total_timesteps < 400);
    let (full, rows) = run_with(false);
    assert!(full.total_timesteps >= 400 && rows.len() > 1);
    assert_eq!(
        full.first_step_at_criterion,
        Some(first),
        "same run up to the stop"
    );
}
