//! report.csv (one row per group, metric and thesis table) and runs.csv (one row per run and
//! metric): tidy tables for other tools.

use crate::report::thesis::Table;
use crate::report::Report;

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// A CSV field, quoted when it needs to be.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// report.csv.
pub fn report_csv(report: &Report) -> String {
    let mut out = String::from(
        "group,algorithm,robot,task,table,metric,n,censored,median,iqm,mean,ci_low,ci_high,thesis,verdict\n",
    );
    for g in &report.groups {
        let mut tables: Vec<Option<Table>> = g.training.iter().map(|(t, _)| Some(*t)).collect();
        if let Some((t, _)) = g.prediction {
            tables.push(Some(t));
        }
        for f in &g.figures {
            let mut rows: Vec<(Option<Table>, Option<f64>)> = tables
                .iter()
                .filter_map(|t| {
                    let t = (*t)?;
                    g.thesis(t, &f.key).map(|v| (Some(t), Some(v)))
                })
                .collect();
            if rows.is_empty() {
                rows.push((None, None));
            }
            for (t, thesis) in rows {
                let verdict = t.and_then(|t| g.verdict(t, &f.key));
                let e = &f.estimate;
                out.push_str(&format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    field(&g.group.name),
                    field(&g.group.algorithm),
                    g.group.row.robot,
                    g.group.row.task,
                    t.map(Table::number).unwrap_or(""),
                    f.key,
                    e.n,
                    f.censored,
                    num(e.median),
                    num(e.iqm),
                    num(e.mean),
                    num(e.lo),
                    num(e.hi),
                    thesis.map(num).unwrap_or_default(),
                    verdict.map(|v| v.word()).unwrap_or(""),
                ));
            }
        }
    }
    out
}

/// runs.csv.
pub fn runs_csv(report: &Report) -> String {
    let mut out = String::from("group,run_dir,seed,metric,value,censored\n");
    for g in &report.groups {
        for r in &g.group.runs {
            for (k, v) in &r.values {
                out.push_str(&format!(
                    "{},{},{},{k},{},{}\n",
                    field(&g.group.name),
                    field(&r.dir.display().to_string()),
                    r.seed,
                    num(v.x),
                    v.censored
                ));
            }
        }
    }
    out
}
