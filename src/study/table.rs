//! Tables of sweeps and simulations as CSV and JSON.

use super::{Row, Vary};
use crate::model::simulate::Simulation;
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write;

fn opt(s: &mut String, v: Option<f64>) {
    if let Some(x) = v {
        num(s, x);
    }
}

/// Whether no two shortest decimal forms of `v` are equally close to it
/// (then every correct shortest formatter writes the same digits). A tie
/// needs the exact decimal expansion to be at most 18 digits long: an
/// integer of 18 or more digits, or m·2^-k with m·5^k below 10^18.
fn tie_free(v: f64) -> bool {
    let bits = v.abs().to_bits();
    let (exp, frac) = ((bits >> 52) as i64, bits & ((1 << 52) - 1));
    let (mut m, mut e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    };
    if m == 0 {
        return true;
    }
    let z = m.trailing_zeros();
    m >>= z;
    e += z as i64;
    if e >= 0 {
        // An integer: exact digits are its own.
        return v.abs() < 1e17;
    }
    let k = (-e) as u32;
    if k > 26 {
        return true;
    }
    (m as u128) * 5u128.pow(k) >= 1_000_000_000_000_000_000
}

/// Appends `v` exactly as `format!("{v}")` would (shortest round-trip
/// digits, never an exponent), through ryu: the standard formatter is the
/// slowest part of a million-row table. ryu gives the same shortest
/// digits; only its notation differs (`1.0`, `1e-7`), which is rewritten
/// here (tested against the standard formatter).
fn num(s: &mut String, v: f64) {
    if !v.is_finite() || !tie_free(v) {
        let _ = write!(s, "{v}");
        return;
    }
    let mut b = ryu::Buffer::new();
    let r = b.format_finite(v);
    let Some(e) = r.find('e') else {
        s.push_str(r.strip_suffix(".0").unwrap_or(r));
        return;
    };
    let exp: i32 = r[e + 1..].parse().unwrap_or(0);
    let mant = &r[..e];
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let digits: String = int.chars().chain(frac.chars()).collect();
    // The decimal point sits after `point` digits.
    let point = int.len() as i32 + exp;
    if neg {
        s.push('-');
    }
    if point <= 0 {
        s.push_str("0.");
        s.extend(std::iter::repeat_n('0', (-point) as usize));
        s.push_str(&digits);
    } else if point as usize >= digits.len() {
        s.push_str(&digits);
        s.extend(std::iter::repeat_n('0', point as usize - digits.len()));
    } else {
        s.push_str(&digits[..point as usize]);
        s.push('.');
        s.push_str(&digits[point as usize..]);
    }
}

/// The CSV header line of a sweep.
fn csv_header(vary: &[Vary]) -> String {
    let mut s = String::new();
    for v in vary {
        s.push_str(&v.key);
        s.push(',');
    }
    s.push_str("t_osc_s,oscillates,i_min_a,limit,t_osc_eq2_s,t_osc_leftover_s,stall_margin_n\n");
    s
}

/// Appends one sweep row as a CSV line.
fn csv_row(s: &mut String, r: &Row) {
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
const FORMAT_BLOCK: usize = 4096;

/// A sweep's CSV written as its rows arrive: the same bytes as [`csv`],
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

/// The columns of the JSON sweep table, in the order they are written.
const JSON_COLUMNS: [&str; 7] = [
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

/// Sweeps up to this many points keep every row for the plot.
const PLOT_ALL_POINTS: usize = 200_000;
/// Points per curve the plot keeps beyond that.
const PLOT_POINTS: usize = 2_000;

/// Runs a sweep and writes `{stem}.csv`, `.json` and `.svg` (those in
/// `formats`) into `dir` while the rows are computed: memory stays at one
/// chunk of rows whatever the sweep's size. The CSV and JSON are the same
/// bytes as [`csv`] and [`json`] of the whole sweep. The plot keeps every
/// row up to 200,000 points; beyond, 2,000 points per curve plus every
/// point where oscillation starts or stops; `plot` draws it (the caller
/// passes [`crate::plot::sweep_svg`]: plots are a layer above studies).
/// Each file appears complete or not at all (written beside, then
/// renamed).
pub fn write_sweep(
    study: &crate::study::Study,
    vary: &[Vary],
    dir: &std::path::Path,
    stem: &str,
    formats: &[SweepFormat],
    progress: &dyn Fn(usize),
    plot: &dyn Fn(&[Vary], &[Row]) -> String,
) -> Result<SweepSummary, crate::error::Error> {
    use std::io::BufWriter;
    let werr = |path: &std::path::Path| {
        let path = path.display().to_string();
        move |source: std::io::Error| crate::error::Error::Write {
            path: path.clone(),
            source,
        }
    };
    let want = |f: SweepFormat| formats.contains(&f);
    crate::study::check_sweep(study, vary)?;
    std::fs::create_dir_all(dir).map_err(werr(dir))?;
    let final_path = |f: SweepFormat| dir.join(format!("{stem}.{}", f.ext()));
    let tmp_path =
        |f: SweepFormat| dir.join(format!(".{stem}.{}.tmp-{}", f.ext(), std::process::id()));
    let mut csv_out = if want(SweepFormat::Csv) {
        let p = tmp_path(SweepFormat::Csv);
        let f = std::fs::File::create(&p).map_err(werr(&p))?;
        Some(CsvStream::new(BufWriter::with_capacity(1 << 20, f), vary).map_err(werr(&p))?)
    } else {
        None
    };
    let mut json_out = if want(SweepFormat::Json) {
        Some(JsonStream::new(dir, stem, vary).map_err(werr(dir))?)
    } else {
        None
    };
    let dims: Vec<usize> = vary.iter().map(Vary::count).collect();
    let total: usize = dims.iter().product();
    let inner = if dims.len() > 1 { dims[1] } else { 1 };
    let keep_all = total <= PLOT_ALL_POINTS;
    let stride0 = dims[0].div_ceil(PLOT_POINTS).max(1);
    // The plot draws at most 8 curves of the second key (see plot.rs).
    let stride1 = inner.div_ceil(8).max(1);
    let mut plot_rows: Vec<Row> = Vec::new();
    let mut was_oscillating: Vec<Option<bool>> = vec![None; inner];
    let mut summary = SweepSummary::default();
    let mut first_last: Option<(f64, f64)> = None;
    let mut n = 0usize;
    let result = crate::study::sweep_chunks(study, vary, progress, &mut |rows| {
        if let Some(c) = csv_out.as_mut() {
            c.rows(rows).map_err(werr(&tmp_path(SweepFormat::Csv)))?;
        }
        if let Some(j) = json_out.as_mut() {
            j.rows(rows).map_err(werr(dir))?;
        }
        for r in rows {
            if r.oscillates {
                summary.oscillating += 1;
                let v = r.values[0];
                first_last = Some(first_last.map_or((v, v), |(a, _)| (a, v)));
            }
            if want(SweepFormat::Svg) {
                let (k0, k1) = (n / inner, n % inner);
                let edge = was_oscillating[k1].is_some_and(|w| w != r.oscillates);
                if keep_all
                    || (k1 % stride1 == 0 && (k0 % stride0 == 0 || k0 + 1 == dims[0] || edge))
                {
                    plot_rows.push(r.clone());
                }
                was_oscillating[k1] = Some(r.oscillates);
            }
            n += 1;
        }
        Ok(())
    });
    let cleanup = || {
        for f in SweepFormat::ALL {
            let _ = std::fs::remove_file(tmp_path(f));
        }
    };
    if let Err(e) = result {
        cleanup();
        if let Some(j) = json_out {
            // Removes its column files.
            let _ = j.finish(&mut std::io::sink());
        }
        return Err(e);
    }
    summary.points = n;
    summary.oscillating_range = first_last;
    let commit = |f: SweepFormat| -> Result<std::path::PathBuf, crate::error::Error> {
        let to = final_path(f);
        std::fs::rename(tmp_path(f), &to).map_err(werr(&to))?;
        Ok(to)
    };
    if let Some(c) = csv_out {
        c.finish().map_err(werr(&tmp_path(SweepFormat::Csv)))?;
        summary.files.push(commit(SweepFormat::Csv)?);
    }
    if let Some(j) = json_out {
        let p = tmp_path(SweepFormat::Json);
        let f = std::fs::File::create(&p).map_err(werr(&p))?;
        let mut w = BufWriter::with_capacity(1 << 20, f);
        j.finish(&mut w).map_err(werr(&p))?;
        drop(w);
        summary.files.push(commit(SweepFormat::Json)?);
    }
    if want(SweepFormat::Svg) {
        let svg = plot(vary, &plot_rows);
        let to = final_path(SweepFormat::Svg);
        crate::export::write_atomic(&to, svg.as_bytes())?;
        summary.files.push(to);
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::Source;
    use crate::study::{sweep, Study};

    #[test]
    fn numbers_read_as_the_standard_formatter_writes_them() {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let check = |v: f64| {
            let mut s = String::new();
            num(&mut s, v);
            assert_eq!(s, format!("{v}"), "{v:e}");
        };
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            1e-7,
            1.5e-7,
            123456.0,
            1e15,
            1e16,
            1.25e17,
            1e21,
            1e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.1 + 0.2,
            -2.5e-5,
            0.538907886,
        ] {
            check(v);
        }
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                check(v);
            }
            // Sweep-sized values too, and values with short expansions
            // (where two shortest forms can tie).
            check((x >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 1.0);
            check((x >> 40) as f64 / (1u64 << (x % 40)) as f64);
            check(-((x >> 20) as f64) * 0.25);
        }
    }

    #[test]
    fn streamed_tables_are_the_same_bytes_as_the_whole_ones() {
        let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
        let vary = vec![
            Vary::parse("supply.current_a=0.5:0.7:0.02").unwrap(),
            Vary::parse("actuator.length_mm=60:70:5").unwrap(),
        ];
        let rows = sweep(&st, &vary, &|_| {}).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let s = write_sweep(
            &st,
            &vary,
            dir.path(),
            "t",
            &SweepFormat::ALL,
            &|_| {},
            &crate::plot::sweep_svg,
        )
        .unwrap();
        assert_eq!(s.points, 11 * 3);
        assert_eq!(s.oscillating, rows.iter().filter(|r| r.oscillates).count());
        assert!(s.oscillating > 0 && s.oscillating < s.points);
        let read = |e: &str| std::fs::read_to_string(dir.path().join(format!("t.{e}"))).unwrap();
        assert_eq!(read("csv"), csv(&vary, &rows));
        assert_eq!(read("json"), json(&vary, &rows));
        assert_eq!(read("svg"), crate::plot::sweep_svg(&vary, &rows));
        // Only the three files are left.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
    }
}
