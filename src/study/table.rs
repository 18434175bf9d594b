//! Tables of sweeps and simulations as CSV and JSON.

use super::{Row, Vary};
use crate::model::simulate::Simulation;
use serde::Serialize;
use std::fmt::Write;

fn opt(s: &mut String, v: Option<f64>) {
    if let Some(x) = v {
        let _ = write!(s, "{x}");
    }
}

/// Sweep rows as CSV: the varied keys, then the prediction. Numbers are
/// written in full (shortest round-trip form).
#[must_use]
pub fn csv(vary: &[Vary], rows: &[Row]) -> String {
    let mut s = String::with_capacity(rows.len() * 80);
    for v in vary {
        s.push_str(&v.key);
        s.push(',');
    }
    s.push_str("t_osc_s,oscillates,i_min_a,limit,t_osc_eq2_s,t_osc_leftover_s,stall_margin_n\n");
    for r in rows {
        for v in &r.values {
            let _ = write!(s, "{v},");
        }
        opt(&mut s, r.t_osc_s);
        let _ = write!(s, ",{},", r.oscillates);
        opt(&mut s, r.i_min_a);
        let _ = write!(s, ",{},", r.limit.unwrap_or(""));
        opt(&mut s, r.t_osc_eq2_s);
        s.push(',');
        opt(&mut s, r.t_osc_leftover_s);
        s.push(',');
        opt(&mut s, r.stall_margin_n);
        s.push('\n');
    }
    s
}

/// Column-oriented sweep table (compact for large sweeps).
#[derive(Serialize)]
struct Columns<'a> {
    vary: &'a [Vary],
    points: usize,
    values: std::collections::BTreeMap<&'a str, Vec<f64>>,
    t_osc_s: Vec<Option<f64>>,
    oscillates: Vec<bool>,
    i_min_a: Vec<Option<f64>>,
    limit: Vec<Option<&'static str>>,
    t_osc_eq2_s: Vec<Option<f64>>,
    t_osc_leftover_s: Vec<Option<f64>>,
    stall_margin_n: Vec<Option<f64>>,
}

/// Sweep rows as column-oriented JSON.
#[must_use]
pub fn json(vary: &[Vary], rows: &[Row]) -> String {
    let c = Columns {
        vary,
        points: rows.len(),
        values: vary
            .iter()
            .enumerate()
            .map(|(k, v)| (v.key.as_str(), rows.iter().map(|r| r.values[k]).collect()))
            .collect(),
        t_osc_s: rows.iter().map(|r| r.t_osc_s).collect(),
        oscillates: rows.iter().map(|r| r.oscillates).collect(),
        i_min_a: rows.iter().map(|r| r.i_min_a).collect(),
        limit: rows.iter().map(|r| r.limit).collect(),
        t_osc_eq2_s: rows.iter().map(|r| r.t_osc_eq2_s).collect(),
        t_osc_leftover_s: rows.iter().map(|r| r.t_osc_leftover_s).collect(),
        stall_margin_n: rows.iter().map(|r| r.stall_margin_n).collect(),
    };
    let mut s = serde_json::to_string(&c).unwrap_or_default();
    s.push('\n');
    s
}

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
