//! A sweep run straight into its files.

use super::{CsvStream, JsonStream, SweepFormat, SweepSummary};
use crate::study::{Row, Vary};

/// Sweeps up to this many points keep every row for the plot.
const PLOT_ALL_POINTS: usize = 200_000;
/// Points per curve the plot keeps beyond that.
const PLOT_POINTS: usize = 2_000;

/// Runs a sweep and writes `{stem}.csv`, `.json` and `.svg` (those in
/// `formats`) into `dir` while the rows are computed: memory stays at one
/// chunk of rows whatever the sweep's size. The CSV and JSON are the same
/// bytes as [`csv()`](super::csv()) and [`json()`](super::json()) of the whole sweep. The plot keeps every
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
