//! `--status`: where every run of a sweep stands, read from the run directories.

use crate::expand::Run;
use crate::state::{self, RunState};

/// One row per run (`index state step/total label`), then the counts per state.
pub fn status_table(runs: &[Run]) -> String {
    let mut out = String::new();
    let mut counts = std::collections::BTreeMap::<&str, usize>::new();
    for r in runs {
        let st = state::inspect(r);
        let busy = crate::lock::lock_path(&r.dir).is_file()
            && crate::lock::try_lock(&r.dir).ok().flatten().is_none();
        let word = if busy && st != RunState::Done {
            "running"
        } else {
            st.word()
        };
        *counts.entry(word).or_default() += 1;
        let step = if st == RunState::Done {
            // A run that stopped at its criterion shows where it stopped.
            state::read_summary(&r.dir, r.total_timesteps(), r.stops_at_criterion())
                .map_or(r.total_timesteps(), |s| {
                    s.total_timesteps.min(r.total_timesteps())
                })
        } else {
            state::logged_step(&r.dir).min(r.total_timesteps())
        };
        let extra = match &st {
            RunState::Failed(f) => format!(
                "  ({} exit {:?} signal {:?}: {})",
                f.stage,
                f.exit_code,
                f.signal,
                f.stderr_tail.lines().last().unwrap_or("")
            ),
            _ => String::new(),
        };
        out.push_str(&format!(
            "{:>4} {:<8} {:>8}/{:<8} {}{extra}\n",
            r.index,
            word,
            step,
            r.total_timesteps(),
            r.dir.display()
        ));
    }
    let summary: Vec<String> = counts.iter().map(|(k, v)| format!("{k} {v}")).collect();
    out.push_str(&format!("{} runs: {}\n", runs.len(), summary.join(", ")));
    out
}
