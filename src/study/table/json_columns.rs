//! Sweep tables as column-oriented JSON, whole or streamed through one
//! temporary file per column.

use crate::study::{Row, Vary};
use serde::Serialize;
use std::io::Write;

/// The columns of the JSON sweep table, in the order they are written.
pub(super) const JSON_COLUMNS: [&str; 7] = [
    "t_osc_s",
    "oscillates",
    "i_min_a",
    "limit",
    "t_osc_eq2_s",
    "t_osc_leftover_s",
    "stall_margin_n",
];

/// A sweep's column-oriented JSON written as its rows arrive: each column
/// goes to its own temporary file beside the output, and [`finish`]
/// joins them. The same bytes as [`json`], in constant memory.
///
/// [`finish`]: JsonStream::finish
pub struct JsonStream {
    vary: Vec<Vary>,
    /// Varied keys as written (sorted, one per key) and the value index.
    keys: Vec<(String, usize)>,
    /// Temporary files: one per key, then one per [`JSON_COLUMNS`] entry.
    cols: Vec<(std::path::PathBuf, std::io::BufWriter<std::fs::File>)>,
    points: usize,
}

impl JsonStream {
    /// Opens the column files in `dir` (names start with `.{stem}`).
    pub fn new(dir: &std::path::Path, stem: &str, vary: &[Vary]) -> std::io::Result<Self> {
        // The keys as a map holds them: sorted, the last of equal keys.
        let map: std::collections::BTreeMap<&str, usize> = vary
            .iter()
            .enumerate()
            .map(|(k, v)| (v.key.as_str(), k))
            .collect();
        let keys: Vec<(String, usize)> = map.into_iter().map(|(k, i)| (k.to_string(), i)).collect();
        std::fs::create_dir_all(dir)?;
        let mut cols = Vec::new();
        for k in 0..keys.len() + JSON_COLUMNS.len() {
            let path = dir.join(format!(".{stem}.col{k}.tmp-{}", std::process::id()));
            let f = std::fs::File::create(&path)?;
            cols.push((path, std::io::BufWriter::with_capacity(1 << 16, f)));
        }
        Ok(JsonStream {
            vary: vary.to_vec(),
            keys,
            cols,
            points: 0,
        })
    }

    /// Appends rows to every column.
    pub fn rows(&mut self, rows: &[Row]) -> std::io::Result<()> {
        let nk = self.keys.len();
        for r in rows {
            let sep = self.points > 0;
            for (c, (_, w)) in self.cols.iter_mut().enumerate() {
                if sep {
                    w.write_all(b",")?;
                }
                let res = if c < nk {
                    serde_json::to_writer(&mut *w, &r.values[self.keys[c].1])
                } else {
                    match c - nk {
                        0 => serde_json::to_writer(&mut *w, &r.t_osc_s),
                        1 => serde_json::to_writer(&mut *w, &r.oscillates),
                        2 => serde_json::to_writer(&mut *w, &r.i_min_a),
                        3 => serde_json::to_writer(&mut *w, &r.limit),
                        4 => serde_json::to_writer(&mut *w, &r.t_osc_eq2_s),
                        5 => serde_json::to_writer(&mut *w, &r.t_osc_leftover_s),
                        _ => serde_json::to_writer(&mut *w, &r.stall_margin_n),
                    }
                };
                res.map_err(std::io::Error::other)?;
            }
            self.points += 1;
        }
        Ok(())
    }

    /// Writes the whole table to `out` and removes the column files.
    pub fn finish(self, out: &mut impl Write) -> std::io::Result<()> {
        let JsonStream {
            vary,
            keys,
            cols,
            points,
        } = self;
        let mut paths = Vec::new();
        for (path, w) in cols {
            w.into_inner().map_err(|e| e.into_error())?;
            paths.push(path);
        }
        let result = (|| {
            out.write_all(b"{\"vary\":")?;
            serde_json::to_writer(&mut *out, &vary).map_err(std::io::Error::other)?;
            write!(out, ",\"points\":{points},\"values\":{{")?;
            for (c, path) in paths.iter().enumerate() {
                if c < keys.len() {
                    if c > 0 {
                        out.write_all(b",")?;
                    }
                    serde_json::to_writer(&mut *out, &keys[c].0).map_err(std::io::Error::other)?;
                    out.write_all(b":[")?;
                } else {
                    if c == keys.len() {
                        out.write_all(b"}")?;
                    }
                    write!(out, ",\"{}\":[", JSON_COLUMNS[c - keys.len()])?;
                }
                std::io::copy(&mut std::fs::File::open(path)?, out)?;
                out.write_all(b"]")?;
            }
            if keys.is_empty() {
                out.write_all(b"}")?;
            }
            out.write_all(b"}\n")?;
            out.flush()
        })();
        for p in &paths {
            let _ = std::fs::remove_file(p);
        }
        result
    }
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
