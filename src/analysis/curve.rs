//! Reading a two-column curve (x, y) out of a table file: mcdem's CSV (header row, commas),
//! LIGGGHTS' `fix ave/time` output (`#` comment lines, the last of which names the columns) or
//! `fix print` / whitespace tables (an optional header line).

use std::path::Path;

/// A table read from a file: column names and rows of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, from the header line (or `1`, `2`, … when the file has none).
    pub columns: Vec<String>,
    /// The rows, each with one number per column.
    pub rows: Vec<Vec<f64>>,
}

/// A curve y(x) in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Abscissae, in file order.
    pub x: Vec<f64>,
    /// Ordinates, one per x.
    pub y: Vec<f64>,
}

fn split(line: &str) -> Vec<&str> {
    if line.contains(',') {
        line.split(',').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

impl Table {
    /// Parse a table's text; `origin` names the file in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Table, String> {
        let mut columns: Vec<String> = Vec::new();
        let mut rows = Vec::new();
        let mut last_comment: Option<String> = None;
        for (k, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(comment) = line.strip_prefix('#') {
                last_comment = Some(comment.trim().to_string());
                continue;
            }
            let fields = split(line);
            let numbers: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
            match numbers {
                Ok(values) => {
                    if columns.is_empty() {
                        // LIGGGHTS ave/time: the last comment line names the columns.
                        columns = match &last_comment {
                            Some(c) if split(c).len() == values.len() => {
                                split(c).iter().map(|s| s.to_string()).collect()
                            }
                            _ => (1..=values.len()).map(|i| i.to_string()).collect(),
                        };
                    }
                    if values.len() != columns.len() {
                        return Err(format!(
                            "{origin}:{}: {} values where the header has {} columns",
                            k + 1,
                            values.len(),
                            columns.len()
                        ));
                    }
                    rows.push(values);
                }
                Err(_) if columns.is_empty() && rows.is_empty() => {
                    columns = fields.iter().map(|s| s.to_string()).collect();
                }
                Err(_) => {
                    return Err(format!(
                        "{origin}:{}: not a row of numbers: '{line}'",
                        k + 1
                    ));
                }
            }
        }
        if rows.is_empty() {
            return Err(format!("{origin}: no data rows"));
        }
        Ok(Table { columns, rows })
    }

    /// Read a table file.
    pub fn load(path: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Table::parse(&text, &path.display().to_string())
    }

    /// The index of a column given by name or by 1-based number.
    pub fn column(&self, key: &str, origin: &str) -> Result<usize, String> {
        if let Some(i) = self.columns.iter().position(|c| c == key) {
            return Ok(i);
        }
        if let Ok(n) = key.parse::<usize>() {
            if (1..=self.columns.len()).contains(&n) {
                return Ok(n - 1);
            }
        }
        Err(format!(
            "{origin}: no column '{key}' (columns: {})",
            self.columns.join(", ")
        ))
    }

    /// The curve of columns `x` and `y` (names or 1-based numbers).
    pub fn curve(&self, x: &str, y: &str, origin: &str) -> Result<Curve, String> {
        let (i, j) = (self.column(x, origin)?, self.column(y, origin)?);
        let curve = Curve {
            x: self.rows.iter().map(|r| r[i]).collect(),
            y: self.rows.iter().map(|r| r[j]).collect(),
        };
        for (name, c, values) in [(x, i, &curve.x), (y, j, &curve.y)] {
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "{origin}: column {}, data row {}: {} is not a finite number",
                    self.columns.get(c).map_or(name, String::as_str),
                    k + 1,
                    values[k]
                ));
            }
        }
        Ok(curve)
    }
}

impl Curve {
    /// Split at the largest x into the loading part (up to and including it) and the unloading
    /// part (from it on). A monotonic curve has an empty unloading part.
    pub fn split_at_peak(&self) -> (Curve, Curve) {
        let peak = (0..self.x.len())
            .max_by(|&a, &b| self.x[a].total_cmp(&self.x[b]))
            .unwrap_or(0);
        let part = |r: std::ops::Range<usize>| Curve {
            x: self.x[r.clone()].to_vec(),
            y: self.y[r].to_vec(),
        };
        let unloading = if peak + 1 < self.x.len() {
            part(peak..self.x.len())
        } else {
            Curve {
                x: vec![],
                y: vec![],
            }
        };
        (part(0..peak + 1), unloading)
    }

    /// Linear interpolation at `x` of a branch whose x is monotonic (either direction);
    /// `None` outside its range.
    pub fn interpolate(&self, x: f64) -> Option<f64> {
        let n = self.x.len();
        if n == 0 {
            return None;
        }
        if n == 1 {
            return (self.x[0] == x).then_some(self.y[0]);
        }
        let increasing = self.x[n - 1] >= self.x[0];
        let key = |k: usize| if increasing { self.x[k] } else { -self.x[k] };
        let target = if increasing { x } else { -x };
        if target < key(0) || target > key(n - 1) {
            return None;
        }
        // First index whose key is ≥ target (keys non-decreasing).
        let hi = (0..n)
            .collect::<Vec<_>>()
            .partition_point(|&k| key(k) < target)
            .min(n - 1);
        if hi == 0 {
            return Some(self.y[0]);
        }
        let lo = hi - 1;
        let (x0, x1) = (self.x[lo], self.x[hi]);
        if x1 == x0 {
            return Some(self.y[hi]);
        }
        let t = (x - x0) / (x1 - x0);
        Some(self.y[lo] + t * (self.y[hi] - self.y[lo]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_liggghts_ave_time_files() {
        let text = "# Time-averaged data for fix out\n# TimeStep v_strain v_stress\n0 0 0\n100 0.01 2.5e5\n";
        let t = Table::parse(text, "ave.txt").unwrap();
        assert_eq!(t.columns, ["TimeStep", "v_strain", "v_stress"]);
        let c = t.curve("v_strain", "v_stress", "ave.txt").unwrap();
        assert_eq!(c.y, [0.0, 2.5e5]);
        assert_eq!(t.curve("2", "3", "ave.txt").unwrap(), c);
        assert!(t
            .curve("strain", "3", "ave.txt")
            .unwrap_err()
            .contains("columns: TimeStep"));
    }

    #[test]
    fn reads_csv_with_header_and_plain_print_output() {
        let t = Table::parse("time,strain,stress\n0,0,1\n1,0.5,2\n", "a.csv").unwrap();
        assert_eq!(t.columns, ["time", "strain", "stress"]);
        let p = Table::parse("0 1.0 2.0\n1 1.5 2.5\n", "print.txt").unwrap();
        assert_eq!(p.columns, ["1", "2", "3"]);
        assert!(Table::parse("# only comments\n", "e.txt")
            .unwrap_err()
            .contains("no data"));
        assert!(Table::parse("a,b\n1,2\n3\n", "r.csv")
            .unwrap_err()
            .contains("r.csv:3"));
    }

    #[test]
    fn a_non_finite_value_names_its_column_and_row() {
        let t = Table::parse("strain,stress,other\n0,0,nan\n0.1,inf,1\n", "n.csv").unwrap();
        // A column the curve does not use may hold anything.
        let e = t.curve("strain", "stress", "n.csv").unwrap_err();
        assert_eq!(
            e,
            "n.csv: column stress, data row 2: inf is not a finite number"
        );
        let e = t.curve("1", "3", "n.csv").unwrap_err();
        assert!(e.contains("column other, data row 1: NaN"), "{e}");
    }

    #[test]
    fn splits_loading_and_unloading() {
        let c = Curve {
            x: vec![0.0, 1.0, 2.0, 1.5, 1.0],
            y: vec![0.0, 1.0, 3.0, 1.0, 0.0],
        };
        let (l, u) = c.split_at_peak();
        assert_eq!(l.x, [0.0, 1.0, 2.0]);
        assert_eq!(u.x, [2.0, 1.5, 1.0]);
        assert_eq!(u.interpolate(1.25), Some(0.5));
        assert_eq!(l.interpolate(1.5), Some(2.0));
        assert_eq!(l.interpolate(2.5), None);
    }
}
