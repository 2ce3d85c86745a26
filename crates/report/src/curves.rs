//! The learning curves of a run directory: success rate, mean reward, mean episode length.
//!
//! The curves come from the run's `progress.csv` (one row every `log_interval` episodes, SB3's
//! quantities: `rollout/success_rate`, `rollout/ep_rew_mean` and `rollout/ep_len_mean` are
//! already means over the last 100 episodes, THESIS_CODE.md §2.2) and, when the run evaluated,
//! `eval.csv` (`eval/success_rate`, `eval/mean_reward`, `eval/mean_ep_length`), both against
//! `time/total_timesteps`. The success panel carries the run's success criterion, when given, as
//! a dashed line.

use crate::plot::{self, LegendPosition, Mark, Panel, Series};
use crate::{ReportError, Table};
use std::path::Path;

/// Column of the time step in the trainer's logs.
pub const TIME_STEPS: &str = "time/total_timesteps";

/// The learning-curve panels of a run's logs: success rate (with the `criterion` line and the
/// evaluations), mean episode reward, mean episode length, each against the time step.
/// Missing columns give empty series.
pub fn curve_panels(progress: &Table, eval: Option<&Table>, criterion: Option<f64>) -> Vec<Panel> {
    const X: &str = TIME_STEPS;
    let x_label = "time step";
    let mut success = Panel::new("success rate", x_label, "success rate");
    success.y_at_least = Some((0.0, 1.0));
    let rate = progress.xy(X, "rollout/success_rate");
    let x_end = |pts: &[(f64, f64)]| pts.iter().map(|p| p.0).fold(f64::NAN, f64::max);
    let (first_x, last_x) = (
        rate.first().map_or(0.0, |p| p.0),
        x_end(&rate).max(eval.map_or(f64::NAN, |e| x_end(&e.xy(X, "eval/success_rate")))),
    );
    success.series.push(Series::new(
        "rollout/success_rate (last 100 episodes)",
        rate,
        plot::BLUE,
        Mark::Line,
    ));
    if let Some(c) = criterion {
        let end = if last_x.is_finite() {
            last_x
        } else {
            first_x + 1.0
        };
        success.series.push(Series::new(
            format!("criterion {c}"),
            vec![(first_x.min(end), c), (end, c)],
            plot::GREY,
            Mark::Dashed,
        ));
    }
    let mut reward = Panel::new("mean episode reward", x_label, "reward");
    reward.series.push(Series::new(
        "rollout/ep_rew_mean",
        progress.xy(X, "rollout/ep_rew_mean"),
        plot::BLUE,
        Mark::Line,
    ));
    let mut length = Panel::new("mean episode length", x_label, "steps");
    length.legend = LegendPosition::UpperRight;
    length.series.push(Series::new(
        "rollout/ep_len_mean",
        progress.xy(X, "rollout/ep_len_mean"),
        plot::BLUE,
        Mark::Line,
    ));
    if let Some(e) = eval {
        for (panel, col) in [
            (&mut success, "eval/success_rate"),
            (&mut reward, "eval/mean_reward"),
            (&mut length, "eval/mean_ep_length"),
        ] {
            let pts = e.xy(X, col);
            if !pts.is_empty() {
                panel
                    .series
                    .push(Series::new(col, pts, plot::ORANGE, Mark::LineDots));
            }
        }
    }
    vec![success, reward, length]
}

/// Reads `RUN_DIR/progress.csv` (and `eval.csv` when present) and returns the learning-curve
/// SVG titled with the run directory; `criterion` is the run's success criterion (see
/// [`curve_panels`]).
///
/// # Errors
/// [`ReportError::Read`] when `progress.csv` cannot be read, [`ReportError::NoData`] when it has
/// no rows with `time/total_timesteps`; [`ReportError::Draw`].
pub fn curves_svg(run_dir: &Path, criterion: Option<f64>) -> Result<String, ReportError> {
    let file = run_dir.join("progress.csv");
    let text = std::fs::read_to_string(&file).map_err(|source| ReportError::Read {
        file: file.clone(),
        source,
    })?;
    let progress = Table::parse(&text);
    if progress.xy(TIME_STEPS, TIME_STEPS).is_empty() {
        return Err(ReportError::NoData {
            file,
            what: format!("no rows with a {TIME_STEPS} column"),
        });
    }
    let eval = std::fs::read_to_string(run_dir.join("eval.csv"))
        .ok()
        .map(|t| Table::parse(&t));
    let panels = curve_panels(&progress, eval.as_ref(), criterion);
    plot::render(
        &format!("learning curves: {}", run_dir.display()),
        &panels,
        3,
        (520, 420),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROGRESS: &str = "time/total_timesteps,rollout/success_rate,rollout/ep_rew_mean,\
                            rollout/ep_len_mean\n100,0.0,-40,50\n200,0.5,-20,30\n300,1.0,-5,10\n";

    #[test]
    fn panels_carry_the_columns_and_the_criterion_to_the_last_step() {
        let progress = Table::parse(PROGRESS);
        let eval = Table::parse("time/total_timesteps,eval/success_rate\n400,0.9\n");
        let panels = curve_panels(&progress, Some(&eval), Some(0.98));
        assert_eq!(panels.len(), 3);
        let success = &panels[0];
        assert_eq!(
            success.series[0].points,
            vec![(100.0, 0.0), (200.0, 0.5), (300.0, 1.0)]
        );
        assert_eq!(success.series[1].points, vec![(100.0, 0.98), (400.0, 0.98)]);
        assert_eq!(success.series[2].points, vec![(400.0, 0.9)]);
        assert_eq!(panels[1].series[0].points[2], (300.0, -5.0));
        assert_eq!(panels[2].series.len(), 1, "no eval length column");
    }

    #[test]
    fn a_run_directory_without_rows_is_named() {
        let dir = std::env::temp_dir().join(format!("armgym-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = curves_svg(&dir, None).unwrap_err();
        assert!(matches!(missing, ReportError::Read { .. }) && missing.is_input());
        std::fs::write(dir.join("progress.csv"), "a,b\n1,2\n").unwrap();
        let empty = curves_svg(&dir, None).unwrap_err();
        assert!(empty
            .to_string()
            .contains("progress.csv: no rows with a time/total_timesteps"));
        std::fs::write(dir.join("progress.csv"), PROGRESS).unwrap();
        let svg = curves_svg(&dir, Some(0.8)).unwrap();
        assert!(svg.contains("criterion 0.8") && svg.contains("learning curves: "));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
