//! A small reader and writer for the numeric CSV files the commands exchange.
//!
//! The format is deliberately narrow, so that every deviation can be reported precisely:
//! a header row of column names, then one row of comma-separated numbers per line. Fields may
//! carry surrounding spaces; there is no quoting and `#` is not special (a `#` in a row is
//! simply not a number). Blank lines at the end of the file are ignored, a blank line followed
//! by more data is an error. `\r\n` line ends and a leading UTF-8 byte-order mark are accepted
//! because spreadsheets write them. Every value must be a finite number: NaN or infinity in a
//! joint vector or a pose is a mistake, not data.

use crate::error::InputError;
use armgym_kinematics::Robot;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// One data row and the (1-based) line it was read from, kept for later messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Line number in the file (the header is line 1).
    pub line: usize,
    /// The values, one per header column.
    pub values: Vec<f64>,
}

/// The data rows of a CSV file whose header matched.
#[derive(Clone, Debug)]
pub struct Table {
    /// The file, for messages about rows found wrong later (limits, quaternions).
    pub file: PathBuf,
    /// Data rows in file order.
    pub rows: Vec<Row>,
}

impl Table {
    /// An [`InputError`] about row `row` of this file.
    pub fn row_error(&self, row: &Row, message: impl std::fmt::Display) -> InputError {
        InputError(format!(
            "{}: line {}: {message}",
            self.file.display(),
            row.line
        ))
    }
}

/// The joint header `q1,…,qn`.
pub fn joint_header(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("q{i}")).collect()
}

/// The pose header `x,y,z,qw,qx,qy,qz` (position [m], unit quaternion w first).
pub fn pose_header() -> Vec<String> {
    ["x", "y", "z", "qw", "qx", "qy", "qz"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Reads `path` and checks it against `expected` (see [`parse`]).
pub fn read(path: &Path, expected: &[String]) -> Result<Table, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", path.display())))?;
    parse(&text, path, expected)
}

/// Reads a file of joint configurations for `robot`: header `q1,…,qn` with n the robot's joint
/// count. A header of the same form but another length gets a message that says so, because
/// "this file is for another robot" is the likely mistake.
pub fn read_joints(path: &Path, robot: &Robot) -> Result<Table, InputError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", path.display())))?;
    let expected = joint_header(robot.dof());
    if let Some(first) = strip_bom(&text).lines().next() {
        let got: Vec<&str> = first
            .trim_end_matches('\r')
            .split(',')
            .map(str::trim)
            .collect();
        if got.len() != expected.len() && got == joint_header(got.len()) {
            return Err(InputError(format!(
                "{}: line 1: header has {} joint columns (q1,…,q{}) but robot `{}` has {} joints \
                 (expected header `{}`)",
                path.display(),
                got.len(),
                got.len(),
                robot.name(),
                robot.dof(),
                expected.join(",")
            )));
        }
    }
    parse(&text, path, &expected)
}

fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Parses CSV text whose header must equal `expected` (fields compared after trimming spaces).
/// `file` is only used in messages, which all read `FILE: line N: …`.
pub fn parse(text: &str, file: &Path, expected: &[String]) -> Result<Table, InputError> {
    let err =
        |line: usize, msg: String| InputError(format!("{}: line {line}: {msg}", file.display()));
    let lines: Vec<&str> = strip_bom(text)
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    // Trailing blank lines (including the empty piece after a final newline) are not data.
    let used = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .map_or(0, |i| i + 1);
    let lines = &lines[..used];
    let Some(header) = lines.first() else {
        return Err(err(
            1,
            format!("empty file, expected header `{}`", expected.join(",")),
        ));
    };
    let got: Vec<&str> = header.split(',').map(str::trim).collect();
    if got != expected {
        return Err(err(
            1,
            format!(
                "expected header `{}`, got `{}`",
                expected.join(","),
                header.trim()
            ),
        ));
    }
    let mut rows = Vec::with_capacity(lines.len().saturating_sub(1));
    for (i, text) in lines.iter().enumerate().skip(1) {
        let line = i + 1;
        if text.trim().is_empty() {
            return Err(err(line, "blank line before the end of the data".into()));
        }
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != expected.len() {
            return Err(err(
                line,
                format!(
                    "expected {} values ({}), got {}",
                    expected.len(),
                    expected.join(","),
                    fields.len()
                ),
            ));
        }
        let mut values = Vec::with_capacity(fields.len());
        for (field, name) in fields.iter().zip(expected) {
            let v: f64 = field
                .parse()
                .map_err(|_| err(line, format!("column `{name}`: `{field}` is not a number")))?;
            if !v.is_finite() {
                return Err(err(
                    line,
                    format!("column `{name}`: `{field}` is not a finite number"),
                ));
            }
            values.push(v);
        }
        rows.push(Row { line, values });
    }
    Ok(Table {
        file: file.to_path_buf(),
        rows,
    })
}

/// Formats a float so that it parses back to the same `f64` (shortest round-trip digits),
/// switching to exponent notation for very small or large magnitudes so that values such as
/// an IK error of 1e-32 stay short. NaN and infinities print as `NaN`, `inf`, `-inf`.
pub fn fmt_f64(v: f64) -> String {
    format!("{v:?}")
}

/// Writes one CSV line of column names.
pub fn write_header(out: &mut dyn Write, names: &[String]) -> io::Result<()> {
    writeln!(out, "{}", names.join(","))
}

/// Writes one CSV line: the `prefix` fields as given, then the floats at full precision.
pub fn write_row(out: &mut dyn Write, prefix: &[String], values: &[f64]) -> io::Result<()> {
    let mut line = String::with_capacity(24 * (prefix.len() + values.len()));
    for field in prefix
        .iter()
        .cloned()
        .chain(values.iter().map(|&v| fmt_f64(v)))
    {
        if !line.is_empty() {
            line.push(',');
        }
        line.push_str(&field);
    }
    writeln!(out, "{line}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hdr() -> Vec<String> {
        joint_header(2)
    }

    fn parse_ok(text: &str) -> Table {
        match parse(text, Path::new("t.csv"), &hdr()) {
            Ok(t) => t,
            Err(e) => panic!("unexpected error: {e}"),
        }
    }

    fn parse_err(text: &str) -> String {
        match parse(text, Path::new("t.csv"), &hdr()) {
            Ok(_) => panic!("expected an error for {text:?}"),
            Err(e) => e.0,
        }
    }

    #[test]
    fn reads_rows_with_lines_spaces_crlf_and_trailing_blanks() {
        let t = parse_ok("\u{feff}q1, q2\r\n1, -2.5e-3\r\n 3 ,4\r\n\r\n  \n");
        assert_eq!(
            t.rows,
            vec![
                Row {
                    line: 2,
                    values: vec![1.0, -2.5e-3]
                },
                Row {
                    line: 3,
                    values: vec![3.0, 4.0]
                }
            ]
        );
        assert!(parse_ok("q1,q2").rows.is_empty());
    }

    #[test]
    fn reports_file_and_line() {
        assert!(parse_err("").starts_with("t.csv: line 1: empty file"));
        assert!(parse_err("q1,q3\n1,2").starts_with("t.csv: line 1: expected header `q1,q2`"));
        assert!(parse_err("q1,q2\n1,2\n1,x").starts_with("t.csv: line 3: column `q2`: `x`"));
        assert!(parse_err("q1,q2\n1,2,3").starts_with("t.csv: line 2: expected 2 values"));
        assert!(parse_err("q1,q2\n1,2\n\n3,4").starts_with("t.csv: line 3: blank line"));
        assert!(parse_err("q1,q2\n#1,2").contains("line 2"));
        assert!(parse_err("q1,q2\nnan,2").contains("not a finite number"));
        assert!(parse_err("q1,q2\n1,").contains("`` is not a number"));
    }

    #[test]
    fn floats_round_trip() {
        for v in [
            0.1,
            -1.0 / 3.0,
            1e-32,
            6.02e23,
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
        ] {
            let s = fmt_f64(v);
            assert_eq!(s.parse::<f64>().ok(), Some(v), "{s}");
        }
    }
}
