//! Times the fast forward kinematics of a robot file in a tight loop.
//!
//! `cargo run --release --example fk_loop -- robots/ur3.toml [calls]`
use armgym_kinematics::{fk, link_frames, load_robot, random_configuration};
use rand::{rngs::StdRng, SeedableRng};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "robots/ur3.toml".into());
    let calls: usize = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let robot = match load_robot(std::path::Path::new(&path)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut rng = StdRng::seed_from_u64(0);
    let qs: Vec<_> = (0..1024)
        .map(|_| random_configuration(&robot, &mut rng))
        .collect();
    for (label, frames) in [("fk", false), ("link_frames", true)] {
        let t = Instant::now();
        let mut acc = 0.0;
        for i in 0..calls {
            let q = black_box(&qs[i & 1023]);
            acc += if frames {
                link_frames(&robot, q)
                    .map(|f| f.ee().translation.x)
                    .unwrap_or(0.0)
            } else {
                fk(&robot, q).map(|p| p.translation.x).unwrap_or(0.0)
            };
        }
        let ns = t.elapsed().as_nanos() as f64 / calls as f64;
        println!(
            "{} {label}: {ns:.1} ns per call (checksum {acc:.6})",
            robot.name()
        );
    }
}
