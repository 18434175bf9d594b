//! Sweep tables as CSV: one line per point, whole or streamed.

use super::number::{num, opt};
use crate::study::{Row, Vary};
use std::fmt::Write as _;
use std::io::Write;

/// The CSV header line of a sweep.
pub(super) fn csv_header(vary: &[Vary]) -> String {
    let mut s = String::new();
    for v in vary {
        s.push_str(&v.key);
        s.push(',');
    }
    s.push_str("t_osc_s,oscillates,i_min_a,limit,t_osc_eq2_s,t_osc_leftover_s,stall_margin_n\n");
    s
}

/// Appends one sweep row as a CSV line.
pub(super) fn csv_row(s: &mut String, r: &Row) {
    for v in &r.values {
        num(s, *v);
        s.push(',');
    }
    opt(s, r.t_osc_s);
    let _ = write!(s, ",{},", r.oscillates);
    opt(s, r.i_min_a);
    let _ = write!(s, ",{},", r.limit.unwrap_or(""));
    opt(s, r.t_osc_eq2_s);
    s.push(',');
    opt(s, r.t_osc_leftover_s);
    s.push(',');
    opt(s, r.stall_margin_n);
    s.push('\n');
}

/// Sweep rows as CSV: the varied keys, then the prediction. Numbers are
/// written in full (shortest round-trip form).
#[must_use]
pub fn csv(vary: &[Vary], rows: &[Row]) -> String {
    let mut s = csv_header(vary);
    s.reserve(rows.len() * 80);
    for r in rows {
        csv_row(&mut s, r);
    }
    s
}

/// Rows formatted per block on all cores, written in order.
pub(super) const FORMAT_BLOCK: usize = 4096;

/// A sweep's CSV written as its rows arrive: the same bytes as [`csv()`],
/// in constant memory.
pub struct CsvStream<W: Write> {
    out: W,
}

impl<W: Write> CsvStream<W> {
    /// Starts the table on `out` (writes the header).
    pub fn new(mut out: W, vary: &[Vary]) -> std::io::Result<Self> {
        out.write_all(csv_header(vary).as_bytes())?;
        Ok(CsvStream { out })
    }

    /// Appends rows (formatted in parallel blocks, written in order).
    pub fn rows(&mut self, rows: &[Row]) -> std::io::Result<()> {
        use rayon::prelude::*;
        let blocks: Vec<String> = rows
            .par_chunks(FORMAT_BLOCK)
            .map(|c| {
                let mut s = String::with_capacity(c.len() * 90);
                for r in c {
                    csv_row(&mut s, r);
                }
                s
            })
            .collect();
        for b in blocks {
            self.out.write_all(b.as_bytes())?;
        }
        Ok(())
    }

    /// Ends the table and hands back the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}
