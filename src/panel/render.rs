//! A panel's files: each sheet's cut plan rendered as SVG and DXF, and
//! the report.

use super::{
    place, place_shapes, Nest, PanelError, PanelFormat, PanelOptions, PanelOutput, PanelReport,
    SheetReport,
};
use crate::sheet::Sheet;

/// Places copies of `designs` on stock sheets, plans each sheet's cut and
/// renders every file of the panel.
pub fn render(designs: &[Sheet], opts: &PanelOptions) -> Result<PanelOutput, PanelError> {
    use crate::export;
    let panel = match opts.nest {
        Nest::Shape => place_shapes(designs, opts.copies, opts.stock_mm, opts.clearance_mm),
        Nest::Rect => place(designs, opts.copies, opts.stock_mm, opts.clearance_mm),
    }
    .map_err(PanelError::Placement)?;
    let (w, h) = opts.stock_mm;
    let page = export::Page {
        rect: kurbo::Rect::new(0.0, 0.0, w, h),
    };
    let eopts = export::Options {
        profile: opts.profile.clone(),
        ..Default::default()
    };
    let mut files = Vec::new();
    let mut total = crate::fab::JobStats {
        profile: opts.profile.name.clone(),
        ..Default::default()
    };
    let mut sheets = Vec::new();
    for (k, st) in panel.stocks.iter().enumerate() {
        let refs: Vec<&Sheet> = st.sheets.iter().collect();
        let plan = crate::fab::plan_many(&refs, &opts.profile)?;
        for f in &opts.formats {
            let name = format!("panel-{}.{}", k + 1, f.ext());
            let bytes = match f {
                PanelFormat::Svg => {
                    let title = format!(
                        "panel {} of {} - cutfold {}",
                        k + 1,
                        panel.stocks.len(),
                        env!("CARGO_PKG_VERSION")
                    );
                    let meta = serde_json::json!({"stock": k + 1, "job": plan.stats}).to_string();
                    export::svg::render(&plan, page, &title, &meta, &eopts).into_bytes()
                }
                PanelFormat::Dxf => export::dxf::page_to_bytes(
                    &plan,
                    page,
                    &name,
                    opts.dxf_version,
                    export::curves::Curves::default_for(opts.dxf_version),
                )?,
            };
            files.push((name, bytes));
        }
        total.add(&plan.stats);
        let film: f64 = st.sheets.iter().map(Sheet::area_mm2).sum();
        sheets.push(SheetReport {
            stock: k + 1,
            copies: st.sheets.len(),
            utilisation: film / (w * h),
            job: plan.stats,
        });
    }
    let film: f64 = designs.iter().map(Sheet::area_mm2).sum::<f64>() * opts.copies as f64;
    let report = PanelReport {
        stock_mm: [w, h],
        stocks: panel.stocks.len(),
        area_bound_stocks: (film / (w * h) - 1e-9).ceil().max(1.0) as usize,
        copies: panel.placements.len(),
        utilisation: panel.utilisation,
        clearance_mm: opts.clearance_mm,
        nest: opts.nest,
        job: total,
        sheets,
        placements: panel.placements,
    };
    let value = serde_json::to_value(&report).unwrap_or_default();
    let text = serde_json::to_string_pretty(&export::json::round(value)).unwrap_or_default() + "\n";
    files.push(("panel.json".to_string(), text.into_bytes()));
    Ok(PanelOutput { files, report })
}

/// Sheet files of an earlier, larger panel in `dir`: `panel-N.svg` and
/// `panel-N.dxf` with N above `stocks` (to remove, so a folder never mixes
/// two panels).
#[must_use]
pub fn stale_files(dir: &std::path::Path, stocks: usize) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<std::path::PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let Some(rest) = name.strip_prefix("panel-") else {
                return false;
            };
            let Some((n, ext)) = rest.split_once('.') else {
                return false;
            };
            matches!(ext, "svg" | "dxf") && n.parse::<usize>().is_ok_and(|n| n > stocks)
        })
        .collect();
    out.sort();
    out
}
