//! Panels: many copies of one or more designs on stock sheets, kept apart
//! by a clearance. Placement is rectangle bin packing (binpack2d's
//! MaxRects) of each sheet's bounding box plus the clearance; a design
//! that does not fit the stock is an error naming it. More copies than one
//! stock sheet holds go onto further sheets.

use crate::sheet::{Layer, Sheet};
use binpack2d::{bin_new, BinPacker, BinType, Dimension};
use kurbo::{Affine, Vec2};
use serde::Serialize;

/// Resolution of the packer, mm (it works on integers).
const GRID_MM: f64 = 0.1;

/// Where one copy went.
#[derive(Clone, Debug, Serialize)]
pub struct Placement {
    /// Design name.
    pub design: String,
    /// Copy number, from 1.
    pub copy: usize,
    /// Stock sheet number, from 1.
    pub stock: usize,
    /// Lower-left corner of the copy's bounding box on the stock, mm.
    pub at_mm: (f64, f64),
}

/// One stock sheet with the copies on it.
#[derive(Clone, Debug)]
pub struct Stock {
    /// The copies, moved into stock coordinates (origin at the stock's
    /// lower-left corner).
    pub sheets: Vec<Sheet>,
}

/// The result of placing copies.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Stock size, mm.
    pub stock_mm: (f64, f64),
    /// Stock sheets used.
    pub stocks: Vec<Stock>,
    /// Every copy's placement.
    pub placements: Vec<Placement>,
    /// Film area of all copies over the area of the stock sheets used.
    pub utilisation: f64,
}

/// Places `copies` of each design on stock sheets of `stock_mm`.
pub fn place(
    designs: &[Sheet],
    copies: usize,
    stock_mm: (f64, f64),
    clearance_mm: f64,
) -> Result<Panel, String> {
    let g = |v: f64| (v / GRID_MM).ceil() as i32;
    // Half the clearance around every part (the packer's padding), and
    // the bin is the stock less half the clearance at each edge, so parts
    // keep the whole clearance from each other and from the stock edge.
    let pad = g(clearance_mm / 2.0);
    let edge_mm = pad as f64 * GRID_MM;
    let fit = |v: f64| ((v - 2.0 * edge_mm) / GRID_MM + 1e-9).floor() as i32;
    let (sw, sh) = (fit(stock_mm.0), fit(stock_mm.1));
    let mut order: Vec<(usize, usize)> = Vec::new();
    for (d, _) in designs.iter().enumerate() {
        for c in 0..copies {
            order.push((d, c));
        }
    }
    // Largest first packs better; ties keep input order (deterministic).
    order.sort_by(|a, b| {
        let area = |i: usize| designs[i].bounding_box().area();
        area(b.0).total_cmp(&area(a.0)).then(a.cmp(b))
    });
    let mut bins: Vec<Box<dyn BinPacker>> = Vec::new();
    let mut stocks: Vec<Stock> = Vec::new();
    let mut placements = Vec::new();
    for (id, &(d, c)) in order.iter().enumerate() {
        let bb = designs[d].bounding_box();
        let dim = Dimension::with_id(id as isize, g(bb.width()), g(bb.height()), pad);
        let mut placed = None;
        for (k, bin) in bins.iter_mut().enumerate() {
            if let Some(r) = bin.insert(&dim) {
                placed = Some((k, r));
                break;
            }
        }
        if placed.is_none() {
            let mut bin = bin_new(BinType::MaxRects, sw, sh);
            match bin.insert(&dim) {
                Some(r) => {
                    bins.push(bin);
                    stocks.push(Stock { sheets: Vec::new() });
                    placed = Some((bins.len() - 1, r));
                }
                None => {
                    return Err(format!(
                        "{} is {:.1} × {:.1} mm with {clearance_mm} mm clearance; it does not fit the {} × {} mm stock",
                        designs[d].design,
                        bb.width(),
                        bb.height(),
                        stock_mm.0,
                        stock_mm.1
                    ))
                }
            }
        }
        let (k, r) = placed.expect("placed");
        let at = (
            edge_mm + r.x() as f64 * GRID_MM,
            edge_mm + r.y() as f64 * GRID_MM,
        );
        let mut copy =
            designs[d].transformed(Affine::translate(Vec2::new(at.0 - bb.x0, at.1 - bb.y0)));
        // Each copy keeps its engraved marks; the design's annotation
        // lines are replaced by the panel's own.
        copy.labels.retain(|l| l.layer != Layer::Annotate);
        stocks[k].sheets.push(copy);
        placements.push(Placement {
            design: designs[d].design.clone(),
            copy: c + 1,
            stock: k + 1,
            at_mm: at,
        });
    }
    let film: f64 = stocks
        .iter()
        .flat_map(|s| s.sheets.iter())
        .map(Sheet::area_mm2)
        .sum();
    let utilisation = film / (stocks.len().max(1) as f64 * stock_mm.0 * stock_mm.1);
    Ok(Panel {
        stock_mm,
        stocks,
        placements,
        utilisation,
    })
}

/// How copies are placed on the stock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Nest {
    /// Bounding boxes, rectangle bin packing (binpack2d MaxRects).
    Rect,
}

impl Nest {
    /// Parses `rect`.
    pub fn parse(s: &str) -> Option<Nest> {
        match s {
            "rect" => Some(Nest::Rect),
            _ => None,
        }
    }
}

/// A panel output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelFormat {
    /// `panel-N.svg`.
    Svg,
    /// `panel-N.dxf`.
    Dxf,
}

impl PanelFormat {
    /// File extension.
    pub fn ext(self) -> &'static str {
        match self {
            PanelFormat::Svg => "svg",
            PanelFormat::Dxf => "dxf",
        }
    }

    /// Parses `svg` or `dxf`.
    pub fn parse(s: &str) -> Option<PanelFormat> {
        [PanelFormat::Svg, PanelFormat::Dxf]
            .into_iter()
            .find(|f| f.ext() == s.trim())
    }
}

/// What to make of a panel.
#[derive(Clone, Debug)]
pub struct PanelOptions {
    /// Copies of each design.
    pub copies: usize,
    /// Stock sheet size (width, height), mm.
    pub stock_mm: (f64, f64),
    /// Clearance between parts and to the stock edge, mm.
    pub clearance_mm: f64,
    /// Placement method.
    pub nest: Nest,
    /// Machine profile of the cut plans.
    pub profile: crate::fab::Profile,
    /// Files per stock sheet.
    pub formats: Vec<PanelFormat>,
    /// DXF version.
    pub dxf_version: crate::export::dxf::Version,
}

/// One stock sheet in the panel report.
#[derive(Clone, Debug, Serialize)]
pub struct SheetReport {
    /// Stock sheet number, from 1.
    pub stock: usize,
    /// Copies on it.
    pub copies: usize,
    /// Film area over the stock area.
    pub utilisation: f64,
    /// Its cut plan's job statistics.
    pub job: crate::fab::JobStats,
}

/// The panel report (`panel.json`).
#[derive(Clone, Debug, Serialize)]
pub struct PanelReport {
    /// Stock size, mm.
    pub stock_mm: [f64; 2],
    /// Stock sheets used.
    pub stocks: usize,
    /// Lower bound on the stock sheets any placement needs: the total film
    /// area over the stock area, rounded up.
    pub area_bound_stocks: usize,
    /// Copies placed.
    pub copies: usize,
    /// Film area of all copies over the area of the stock sheets used.
    pub utilisation: f64,
    /// Clearance between parts and to the stock edge, mm.
    pub clearance_mm: f64,
    /// Placement method.
    pub nest: Nest,
    /// Totals over the sheets (each field the sum of the sheets').
    pub job: crate::fab::JobStats,
    /// Each stock sheet.
    pub sheets: Vec<SheetReport>,
    /// Where every copy went.
    pub placements: Vec<Placement>,
}

/// A panel that cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PanelError {
    /// A design does not fit the stock, or an option is out of range.
    #[error("{0}")]
    Placement(String),
    /// A cut plan cannot be made.
    #[error(transparent)]
    Fab(#[from] crate::fab::FabError),
    /// A file cannot be written.
    #[error(transparent)]
    Write(#[from] crate::error::Error),
}

/// The files of a panel and its report.
#[derive(Clone, Debug)]
pub struct PanelOutput {
    /// (file name, bytes): `panel-N.svg` / `panel-N.dxf` per stock sheet,
    /// then `panel.json`.
    pub files: Vec<(String, Vec<u8>)>,
    /// The report (also in `panel.json`).
    pub report: PanelReport,
}

/// Places copies of `designs` on stock sheets, plans each sheet's cut and
/// renders every file of the panel.
pub fn render(designs: &[Sheet], opts: &PanelOptions) -> Result<PanelOutput, PanelError> {
    use crate::export;
    let panel = match opts.nest {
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
                PanelFormat::Dxf => {
                    export::dxf::page_to_bytes(&plan, page, &name, opts.dxf_version)?
                }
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
