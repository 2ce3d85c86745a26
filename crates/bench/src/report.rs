//! What every benchmark report shares: statistics of timings and the machine's state.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Median of a list (the mean of the two middle values for an even count); NaN when empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The 1/5/15-minute load averages from /proc/loadavg (Linux), as written there.
pub fn load_average() -> Option<[String; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut fields = text.split_whitespace().map(str::to_string);
    Some([fields.next()?, fields.next()?, fields.next()?])
}

/// The CPU model from /proc/cpuinfo where there is one (Linux), for report headers.
pub fn cpu_model() -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    info.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

/// `YYYY-MM-DD HH:MM UTC` of now, from the Unix clock (civil-from-days, H. Hinnant), to date
/// a report without a date crate.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    civil_utc(secs)
}

/// `YYYY-MM-DD HH:MM UTC` of `secs` seconds after the Unix epoch.
pub fn civil_utc(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let (hh, mm) = ((secs % 86_400) / 3600, (secs % 3600) / 60);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {hh:02}:{mm:02} UTC")
}

/// The command line as a reader reruns it: `armgym` and the arguments (argv\[0\] is wherever
/// cargo put the binary).
pub fn command_line() -> String {
    std::iter::once("armgym".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Keeps the core busy for ~0.3 s before the first timing, so that it runs at the clock speed
/// the later measurements see (the first robot measured otherwise came out up to 1.5× slower).
/// Skipped when `enabled` is false (quick runs, where timings are only indicative).
pub fn spin_up(enabled: bool) {
    if !enabled {
        return;
    }
    let t0 = Instant::now();
    let mut x = 0.5f64;
    while t0.elapsed().as_millis() < 300 {
        for _ in 0..1000 {
            x = black_box(x.sin_cos().0 + 0.5);
        }
    }
    black_box(x);
}

/// The robots directory: `opt`, else `./robots`, else the one of the checkout this crate was
/// built from (so benches work from any directory).
pub fn robots_dir(opt: Option<&Path>) -> PathBuf {
    if let Some(d) = opt {
        return d.to_path_buf();
    }
    let local = PathBuf::from("robots");
    if local.is_dir() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_even_and_empty_lists() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(Vec::new()).is_nan());
    }

    #[test]
    fn civil_dates_of_known_instants() {
        assert_eq!(civil_utc(0), "1970-01-01 00:00 UTC");
        // 2000-02-29 12:34 UTC (a leap day of a century leap year) = 951 827 640 s (Python).
        assert_eq!(civil_utc(951_827_640), "2000-02-29 12:34 UTC");
        // 2027-01-01 00:00 UTC = 1 798 761 600 s (Python datetime).
        assert_eq!(civil_utc(1_798_761_600), "2027-01-01 00:00 UTC");
    }

    #[test]
    fn the_shipped_robots_directory_is_found() {
        assert!(robots_dir(None).join("ur3.toml").is_file());
        assert_eq!(robots_dir(Some(Path::new("x"))), PathBuf::from("x"));
    }
}
