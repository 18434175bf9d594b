//! Tables of sweeps and simulations as CSV and JSON.

mod csv_rows;
mod json_columns;
mod number;
mod stream;
#[cfg(test)]
mod tests;

pub use csv_rows::{csv, CsvStream};
pub use json_columns::{json, JsonStream};
pub use stream::write_sweep;

use crate::model::simulate::Simulation;

/// Simulation trace as CSV.
#[must_use]
pub fn trace_csv(sim: &Simulation) -> String {
    let mut s = String::from("t_s,w_mm,theta1_c,theta2_c,contact1_closed,contact2_closed\n");
    for p in &sim.trace {
        s.push_str(&format!(
            "{:.6},{:.6},{:.6},{:.6},{},{}\n",
            p.t_s, p.w_mm, p.theta_c[0], p.theta_c[1], p.closed[0] as u8, p.closed[1] as u8
        ));
    }
    s
}

/// A sweep output file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweepFormat {
    /// `{stem}.csv`: one line per point.
    Csv,
    /// `{stem}.json`: column-oriented.
    Json,
    /// `{stem}.svg`: plot of T_osc.
    Svg,
}

impl SweepFormat {
    /// Every format, in the order they are written.
    pub const ALL: [SweepFormat; 3] = [SweepFormat::Csv, SweepFormat::Json, SweepFormat::Svg];

    /// File extension.
    #[must_use]
    pub fn ext(self) -> &'static str {
        match self {
            SweepFormat::Csv => "csv",
            SweepFormat::Json => "json",
            SweepFormat::Svg => "svg",
        }
    }

    /// Parses `csv`, `json` or `svg`.
    #[must_use]
    pub fn parse(s: &str) -> Option<SweepFormat> {
        SweepFormat::ALL.into_iter().find(|f| f.ext() == s.trim())
    }
}

/// What a streamed sweep wrote and found.
#[derive(Clone, Debug, Default)]
pub struct SweepSummary {
    /// Points evaluated.
    pub points: usize,
    /// Points that oscillate.
    pub oscillating: usize,
    /// First and last oscillating value of the first key (1-D sweeps).
    pub oscillating_range: Option<(f64, f64)>,
    /// Files written, in order.
    pub files: Vec<std::path::PathBuf>,
}
