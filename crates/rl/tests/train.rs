//! Training runs end to end: every shipped experiment resolves, a short run writes logs,
//! TensorBoard events and checkpoints, and a resumed run keeps its counters and restores the
//! agent exactly.

use std::path::{Path, PathBuf};

use armgym_rl::reach::ReachVecEnv;
use armgym_rl::run::{self, Resolved};
use armgym_rl::schema::apply_override;
use armgym_rl::trainer::latest_checkpoint;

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
    let scalars = armgym_rl::tensorboard::read_scalars(&std::fs::read(tb.path()).unwrap()).unwrap();
    for tag in [
        "rollout/success_rate",
        "rollout/ep_rew_mean",
        "train/critic_loss",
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
    let policy = dir.join(armgym_rl::trainer::POLICY_DIR);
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
