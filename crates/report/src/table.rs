//! A run's CSV log as numbers by column name.

/// A CSV file with a header row, as numbers by column name (empty or non-numeric cells are
/// `None`): the trainer's `progress.csv` and `eval.csv`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, one value per column (a short row has fewer).
    pub rows: Vec<Vec<Option<f64>>>,
}

impl Table {
    /// Parses CSV text: comma-separated, no quoting (the trainer's logs), cells trimmed, blank
    /// lines skipped. Never fails: an empty text gives an empty table.
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .map(|h| h.split(',').map(|c| c.trim().to_string()).collect())
            .unwrap_or_default();
        let rows = lines
            .map(|l| l.split(',').map(|c| c.trim().parse::<f64>().ok()).collect())
            .collect();
        Self { header, rows }
    }

    /// Index of column `name`, if present.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The `(x, y)` pairs of columns `x` and `y` in row order, over the rows where both are
    /// numbers; empty when either column is missing.
    pub fn xy(&self, x: &str, y: &str) -> Vec<(f64, f64)> {
        let (Some(i), Some(j)) = (self.column(x), self.column(y)) else {
            return Vec::new();
        };
        self.rows
            .iter()
            .filter_map(|r| Some((r.get(i).copied()??, r.get(j).copied()??)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_pair_up_where_both_are_numbers() {
        let t = Table::parse("a, b ,c\n1,2,3\n\n4,,6\n7,x,9\n10,11\n");
        assert_eq!(t.header, ["a", "b", "c"]);
        assert_eq!(t.rows.len(), 4);
        assert_eq!(t.xy("a", "b"), vec![(1.0, 2.0), (10.0, 11.0)]);
        assert_eq!(t.xy("c", "a"), vec![(3.0, 1.0), (6.0, 4.0), (9.0, 7.0)]);
        assert!(t.xy("a", "missing").is_empty());
        assert_eq!(t.column("c"), Some(2));
    }

    #[test]
    fn empty_text_is_an_empty_table() {
        assert_eq!(Table::parse(""), Table::default());
        assert!(Table::parse("\n \n").xy("a", "a").is_empty());
    }
}
