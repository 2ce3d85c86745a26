//! Expands a sweep file into its runs and prints each run's directory, state and overrides,
//! then, over the runs already complete, the interquartile mean and 95 % bootstrap interval of
//! the share of logged rows at the criterion.
//!
//! cargo run --release -p armgym-sweep --example expand -- sweeps/smoke.toml

use armgym_sweep::report::stats::Estimate;
use armgym_sweep::state;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "sweeps/smoke.toml".into());
    let spec = armgym_sweep::spec::read(std::path::Path::new(&file))?;
    let runs = armgym_sweep::expand(&spec)?;
    for r in &runs {
        println!(
            "{:>3} {:<8} {}  {}",
            r.index,
            state::inspect(r).word(),
            r.dir.display(),
            r.overrides.join(" ")
        );
    }
    let shares: Vec<f64> = runs
        .iter()
        .filter_map(|r| state::read_summary(&r.dir, r.total_timesteps(), r.stops_at_criterion()))
        .map(|s| s.fraction_at_criterion)
        .collect();
    if shares.is_empty() {
        println!("no run complete yet");
    } else {
        let e = Estimate::of(&shares);
        println!(
            "share of rows at the criterion over {} runs: IQM {:.4}, 95 % interval [{:.4}, {:.4}]",
            e.n, e.iqm, e.lo, e.hi
        );
    }
    Ok(())
}
