//! The learning-rate schedule reaches every optimizer: with `"linear"` at progress p an agent
//! trains exactly as one with the rate · p held constant (actor, critics and SAC's temperature
//! alike), and at the end of a run (p = 0) it no longer changes.

use armgym_rl::OffPolicyAlgorithm;
use armgym_rl::{
    default_device, rng_from_seed, Batch, Ddpg, DdpgConfig, LrSchedule, NetArch, Sac, SacConfig,
    Td3, Td3Config,
};

const OBS: usize = 4;
const ACT: usize = 2;

fn batch(seed: u64) -> Batch {
    let mut b = Batch::new(32, OBS, ACT);
    let mut rng = rng_from_seed(seed);
    for v in [&mut b.obs, &mut b.next_obs, &mut b.actions, &mut b.rewards] {
        armgym_rl::fill_uniform(&mut rng, v);
    }
    b
}

/// An agent of `algorithm` with the given rate and schedule (small networks, seed 5).
fn agent(algorithm: &str, lr: f64, schedule: LrSchedule) -> Box<dyn OffPolicyAlgorithm> {
    let net = NetArch::relu(&[16, 16]);
    let d = default_device();
    match algorithm {
        "td3" => Box::new(
            Td3::new(
                Td3Config {
                    learning_rate: lr,
                    learning_rate_schedule: schedule,
                    net_arch: net,
                    policy_delay: 1,
                    ..Td3Config::default()
                },
                OBS,
                ACT,
                5,
                &d,
            )
            .unwrap(),
        ),
        "ddpg" => Box::new(
            Ddpg::new(
                DdpgConfig {
                    learning_rate: lr,
                    learning_rate_schedule: schedule,
                    net_arch: net,
                    ..DdpgConfig::default()
                },
                OBS,
                ACT,
                5,
                &d,
            )
            .unwrap(),
        ),
        _ => Box::new(
            Sac::new(
                SacConfig {
                    learning_rate: lr,
                    learning_rate_schedule: schedule,
                    net_arch: net,
                    ..SacConfig::default()
                },
                OBS,
                ACT,
                5,
                &d,
            )
            .unwrap(),
        ),
    }
}

/// Losses of six updates on two batches, then the deterministic actions on a few states.
fn train(a: &mut dyn OffPolicyAlgorithm, progress: Option<f64>) -> (Vec<String>, Vec<f32>) {
    if let Some(p) = progress {
        a.set_progress_remaining(p);
    }
    let (b1, b2) = (batch(1), batch(2));
    let losses = (0..6)
        .map(|i| {
            format!(
                "{:?}",
                a.update(if i % 2 == 0 { &b1 } else { &b2 }).unwrap()
            )
        })
        .collect();
    (losses, actions(a))
}

fn actions(a: &mut dyn OffPolicyAlgorithm) -> Vec<f32> {
    let obs: Vec<f32> = (0..3 * OBS).map(|i| (i as f32 * 0.7).sin()).collect();
    let mut out = vec![0.0; 3 * ACT];
    a.act(&obs, true, &mut out).unwrap();
    out
}

#[test]
fn linear_at_progress_p_is_the_constant_rate_times_p() {
    for alg in ["td3", "ddpg", "sac"] {
        // 1e-3 · 0.5 is exactly 5e-4 in f64 (a power of two), so the runs must be identical.
        let mut linear = agent(alg, 1e-3, LrSchedule::Linear);
        let mut constant = agent(alg, 5e-4, LrSchedule::Constant);
        let mut full = agent(alg, 1e-3, LrSchedule::Constant);
        let a = train(linear.as_mut(), Some(0.5));
        let b = train(constant.as_mut(), Some(0.5));
        let c = train(full.as_mut(), Some(0.5));
        assert_eq!(a, b, "{alg}: linear at 0.5 and constant 5e-4");
        assert_ne!(
            a.1, c.1,
            "{alg}: the constant schedule ignores the progress"
        );
    }
}

#[test]
fn at_the_end_of_a_linear_run_nothing_moves() {
    for alg in ["td3", "ddpg", "sac"] {
        let mut a = agent(alg, 1e-3, LrSchedule::Linear);
        let before = actions(a.as_mut());
        let (_, after) = train(a.as_mut(), Some(0.0));
        assert_eq!(before, after, "{alg}: lr 0 at progress 0");
        assert_eq!(a.learning_rate(), 0.0, "{alg}");
        a.set_progress_remaining(0.25);
        assert_eq!(a.learning_rate(), 2.5e-4, "{alg}");
        assert_eq!(a.n_updates(), 6, "{alg}: the updates still count");
        // Before any progress is reported, the full rate applies.
        let mut fresh = agent(alg, 1e-3, LrSchedule::Linear);
        let mut constant = agent(alg, 1e-3, LrSchedule::Constant);
        assert_eq!(fresh.learning_rate(), 1e-3, "{alg}");
        constant.set_progress_remaining(0.25);
        assert_eq!(constant.learning_rate(), 1e-3, "{alg}");
        assert_eq!(
            train(fresh.as_mut(), None),
            train(constant.as_mut(), None),
            "{alg}"
        );
    }
}
