//! `progress.csv` and `eval.csv`: a header, then one appended row per write, so that a run
//! killed while appending leaves at most one partial row — which [`truncate_csv`] drops when
//! the run resumes.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::Result;

/// A CSV file that rows are appended to.
pub(crate) struct CsvLog {
    path: PathBuf,
    file: File,
}

impl CsvLog {
    /// Opens `path` for appending, writing `header` first when the file is new.
    pub fn open(path: PathBuf, header: &str) -> std::io::Result<Self> {
        let exists = path.is_file();
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)?;
        if !exists {
            writeln!(file, "{header}")?;
        }
        Ok(Self { path, file })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one row (`line` ends in a newline) in one write.
    pub fn append(&mut self, line: &str) -> std::io::Result<()> {
        self.file.write_all(line.as_bytes())
    }

    /// Makes the rows written so far durable.
    pub fn sync(&mut self) -> std::io::Result<()> {
        self.file.sync_data()
    }
}

/// Keeps the header and the complete rows whose first field is at most `step`. A row is
/// complete when it ends in a newline and has the header's number of fields: a run killed
/// while appending leaves at most one row that is not. A missing file is left missing.
pub(crate) fn truncate_csv(path: &Path, step: u64) -> Result<()> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let mut out = String::new();
    let mut fields = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let Some(line) = line.strip_suffix('\n') else {
            continue;
        };
        let n = line.split(',').count();
        let keep = if i == 0 {
            fields = n;
            true
        } else {
            n == fields
                && line
                    .split(',')
                    .next()
                    .and_then(|s| s.parse::<u64>().ok())
                    .is_some_and(|s| s <= step)
        };
        if keep {
            out.push_str(line);
            out.push('\n');
        }
    }
    crate::record::write_atomic(path, out.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncation_keeps_complete_rows_up_to_the_step() {
        let path = std::env::temp_dir().join(format!("armgym-trunc-{}.csv", std::process::id()));
        // Rows after the checkpoint at 20, a wrong-width row, and a row cut by a kill whose
        // first field ("1" of "100") would otherwise read as an early step.
        std::fs::write(&path, "step,a,b\n10,1,2\n20,3,4\n30,5,6\n15,7\n1").unwrap();
        truncate_csv(&path, 20).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,a,b\n10,1,2\n20,3,4\n"
        );
        std::fs::write(&path, "step,a,b\n10,1,2\n20,3").unwrap();
        truncate_csv(&path, 20).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "step,a,b\n10,1,2\n"
        );
        std::fs::remove_file(&path).ok();
    }
}
