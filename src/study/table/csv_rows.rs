//! Sweep tables as CSV: one line per point, whole or streamed.

use super::number::num;
use crate::study::{Row, Vary};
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

/// The last number written in each column, where its text lies in the
/// table: a sweep repeats many (the threshold at every point of a current
/// sweep, the reset margin past the stall), and copying the text is
/// cheaper than formatting the number again. Keyed by the bits, so the
/// bytes are the same either way. One `Repeats` serves one string: the
/// places are byte ranges of it.
#[derive(Default)]
pub(super) struct Repeats {
    /// By column: the number's bits and its text's range in the string.
    last: Vec<Option<(u64, std::ops::Range<usize>)>>,
}

impl Repeats {
    fn num(&mut self, s: &mut String, col: usize, v: f64) {
        if self.last.len() <= col {
            self.last.resize(col + 1, None);
        }
        let bits = v.to_bits();
        if let Some((b, at)) = &self.last[col] {
            if *b == bits {
                let at = at.clone();
                let start = s.len();
                s.extend_from_within(at);
                self.last[col] = Some((bits, start..s.len()));
                return;
            }
        }
        let start = s.len();
        num(s, v);
        self.last[col] = Some((bits, start..s.len()));
    }

    fn opt(&mut self, s: &mut String, col: usize, v: Option<f64>) {
        if let Some(x) = v {
            self.num(s, col, x);
        }
    }
}

/// Appends one sweep row as a CSV line.
pub(super) fn csv_row(s: &mut String, r: &Row, rep: &mut Repeats) {
    let n = r.values.len();
    for (col, v) in r.values.iter().enumerate() {
        rep.num(s, col, *v);
        s.push(',');
    }
    // Pushed rather than written with `write!`: the formatter's machinery
    // costs more than the text (the same bytes as `{}`).
    rep.opt(s, n, r.t_osc_s);
    s.push_str(if r.oscillates { ",true," } else { ",false," });
    rep.opt(s, n + 1, r.i_min_a);
    s.push(',');
    s.push_str(r.limit.unwrap_or(""));
    s.push(',');
    rep.opt(s, n + 2, r.t_osc_eq2_s);
    s.push(',');
    rep.opt(s, n + 3, r.t_osc_leftover_s);
    s.push(',');
    rep.opt(s, n + 4, r.stall_margin_n);
    s.push('\n');
}

/// Sweep rows as CSV: the varied keys, then the prediction. Numbers are
/// written in full (shortest round-trip form).
#[must_use]
pub fn csv(vary: &[Vary], rows: &[Row]) -> String {
    let mut s = csv_header(vary);
    s.reserve(rows.len() * 80);
    let mut rep = Repeats::default();
    for r in rows {
        csv_row(&mut s, r, &mut rep);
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
                let mut rep = Repeats::default();
                for r in c {
                    csv_row(&mut s, r, &mut rep);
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
