//! The recorder: every signal and the ground truth, per control tick, as columns.

use std::io::Write;

use crate::ground_truth::GroundTruth;

/// Ground-truth columns appended after the pipeline's signals (prefix `truth.`).
pub const TRUTH_COLUMNS: [&str; 17] = [
    "truth.roll",
    "truth.pitch",
    "truth.tilt",
    "truth.roll_rate",
    "truth.pitch_rate",
    "truth.com_x",
    "truth.com_y",
    "truth.com_z",
    "truth.com_vx",
    "truth.com_vy",
    "truth.com_vz",
    "truth.cop_x",
    "truth.cop_y",
    "truth.fallen",
    "truth.trunk_x",
    "truth.trunk_y",
    "truth.trunk_yaw",
];

/// A recorded time series: column names and one row per control tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeSeries {
    /// Column names; the first is `t` (s).
    pub columns: Vec<String>,
    /// Row-major values, `columns.len()` per row.
    pub values: Vec<f64>,
}

impl TimeSeries {
    /// An empty series with columns `t`, then `signals`, then [`TRUTH_COLUMNS`].
    pub fn new(signals: &[String], capacity_rows: usize) -> Self {
        let mut columns = Vec::with_capacity(Self::width_for(signals.len()));
        columns.push("t".to_string());
        columns.extend(signals.iter().cloned());
        columns.extend(TRUTH_COLUMNS.iter().map(|s| s.to_string()));
        let width = columns.len();
        Self {
            columns,
            values: Vec::with_capacity(width * capacity_rows),
        }
    }

    /// Columns of a series of `signals` signals: `t`, the signals and the truth.
    pub fn width_for(signals: usize) -> usize {
        1 + signals + TRUTH_COLUMNS.len()
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.values.len() / self.columns.len()
        }
    }

    /// Appends one row.
    pub fn push(&mut self, t: f64, signals: &[f64], truth: &GroundTruth) {
        self.values.push(t);
        self.values.extend_from_slice(signals);
        let cop = truth.cop.unwrap_or([f64::NAN; 2]);
        self.values.extend_from_slice(&[
            truth.roll,
            truth.pitch,
            truth.tilt,
            truth.roll_rate,
            truth.pitch_rate,
            truth.com[0],
            truth.com[1],
            truth.com[2],
            truth.com_velocity[0],
            truth.com_velocity[1],
            truth.com_velocity[2],
            cop[0],
            cop[1],
            f64::from(u8::from(truth.fallen)),
            truth.trunk_position[0],
            truth.trunk_position[1],
            truth.trunk_yaw,
        ]);
    }

    /// Index of a column by name.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// One column's values.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column_index(name)?;
        let w = self.columns.len();
        Some(self.values.iter().skip(i).step_by(w).copied().collect())
    }

    /// Writes the series as CSV with a header row. Non-finite values are written as
    /// `NaN`, `inf` or `-inf`.
    ///
    /// # Errors
    /// I/O errors of `out`.
    pub fn write_csv<W: Write>(&self, mut out: W) -> std::io::Result<()> {
        writeln!(out, "{}", self.columns.join(","))?;
        let w = self.columns.len().max(1);
        let mut line = String::new();
        for row in self.values.chunks(w) {
            line.clear();
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                use std::fmt::Write as _;
                let _ = write!(line, "{v}");
            }
            line.push('\n');
            out.write_all(line.as_bytes())?;
        }
        out.flush()
    }

    /// Reads a series written by [`TimeSeries::write_csv`]. It must have a `t` column
    /// (every written series has, and the time is what a recorded run is plotted
    /// against). Values may be non-finite, except the times (a written series' times
    /// always are finite; an infinite time would make the time axis of a plot endless).
    ///
    /// # Errors
    /// A message naming the row and column of the first malformed cell, or the header
    /// without a `t` column.
    pub fn read_csv(text: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        let header = lines.next().ok_or("empty file: no header row")?;
        let columns: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let Some(t_column) = columns.iter().position(|c| c == "t") else {
            return Err(format!(
                "row 1: no `t` column (the time, s) in the header: {}",
                crate::error::name_list(&columns, 8)
            ));
        };
        let mut values = Vec::new();
        for (r, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != columns.len() {
                return Err(format!(
                    "row {}: {} cells, header has {}",
                    r + 2,
                    cells.len(),
                    columns.len()
                ));
            }
            for (c, cell) in cells.iter().enumerate() {
                let v: f64 = cell.trim().parse().map_err(|_| {
                    format!(
                        "row {}, column `{}`: {:?} is not a number",
                        r + 2,
                        columns[c],
                        cell
                    )
                })?;
                if c == t_column && !v.is_finite() {
                    return Err(format!(
                        "row {}, column `t`: {cell:?} is not a finite time",
                        r + 2
                    ));
                }
                values.push(v);
            }
        }
        Ok(Self { columns, values })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip() {
        let mut ts = TimeSeries::new(&["a.x".to_string()], 2);
        ts.push(0.0, &[1.5], &GroundTruth::default());
        ts.push(0.012, &[f64::NAN], &GroundTruth::default());
        let mut buf = Vec::new();
        ts.write_csv(&mut buf).expect("write");
        let back = TimeSeries::read_csv(std::str::from_utf8(&buf).expect("utf8")).expect("read");
        assert_eq!(back.columns, ts.columns);
        assert_eq!(back.rows(), 2);
        assert_eq!(back.column("a.x").expect("col")[0], 1.5);
        assert!(back.column("a.x").expect("col")[1].is_nan());
    }

    #[test]
    fn a_series_without_a_time_column_is_refused() {
        let e = TimeSeries::read_csv("time,a.x\n0.0,1.0\n").expect_err("no t");
        assert_eq!(
            e,
            "row 1: no `t` column (the time, s) in the header: `time`, `a.x`"
        );
        let e = TimeSeries::read_csv("t,a.x\ninf,1.0\n").expect_err("infinite t");
        assert_eq!(e, "row 2, column `t`: \"inf\" is not a finite time");
    }
}
