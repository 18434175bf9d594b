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
    /// Counter-clockwise turn of the copy, degrees (0, 90, 180 or 270).
    pub rotation_deg: u32,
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

/// Most copies (of all designs together) one panel run places: enough for
/// a long production run, small enough to plan in seconds.
pub const MAX_COPIES: usize = 2_000;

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
            rotation_deg: 0,
        });
    }
    Ok(Panel::new(stock_mm, stocks, placements))
}

impl Panel {
    /// A panel of these stock sheets, its utilisation the film area of all
    /// copies over the area of the stock sheets used.
    fn new(stock_mm: (f64, f64), stocks: Vec<Stock>, placements: Vec<Placement>) -> Panel {
        let film: f64 = stocks
            .iter()
            .flat_map(|s| s.sheets.iter())
            .map(Sheet::area_mm2)
            .sum();
        let utilisation = film / (stocks.len().max(1) as f64 * stock_mm.0 * stock_mm.1);
        Panel {
            stock_mm,
            stocks,
            placements,
            utilisation,
        }
    }
}

/// How copies are placed on the stock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Nest {
    /// By the parts' outlines, rotated by quarter turns, into each other's
    /// cut-outs (see [`place_shapes`]).
    Shape,
    /// Bounding boxes, rectangle bin packing (binpack2d MaxRects).
    Rect,
}

impl Nest {
    /// Parses `shape` or `rect`.
    #[must_use]
    pub fn parse(s: &str) -> Option<Nest> {
        match s {
            "shape" => Some(Nest::Shape),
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
    #[must_use]
    pub fn ext(self) -> &'static str {
        match self {
            PanelFormat::Svg => "svg",
            PanelFormat::Dxf => "dxf",
        }
    }

    /// Parses `svg` or `dxf`.
    #[must_use]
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

/// True-shape placement on an occupancy raster.
///
/// Why not jagua-rs: its current release needs Rust 1.90 (cutfold
/// promises 1.88) and works on its own problem instances; and exact
/// polygon tests (i_overlay) per candidate position are too slow for a
/// bottom-left search over every position. Instead each part's film
/// (faces less holes and openings, so other parts can sit in its
/// cut-outs) is rasterised conservatively at [`CELL_MM`]: a cell is taken
/// when its centre lies within half the clearance plus half a cell
/// diagonal of the film. Two parts whose taken cells are disjoint are
/// therefore at least the clearance apart, and a border of half the
/// clearance is taken on the stock, so parts keep the whole clearance
/// from its edge. Placement is bottom-left fill: largest parts first,
/// each at the lowest, then leftmost, free position over the rotations
/// 0°, 90°, 180° and 270°, on the first stock sheet where it fits.
mod shape {
    use crate::sheet::Sheet;
    use kurbo::{Affine, Point, Vec2};

    /// Raster cell, mm.
    pub const CELL_MM: f64 = 0.5;

    /// A part rasterised in one rotation.
    pub struct Mask {
        /// The sheet rotated, with its raster origin at (0, 0).
        pub sheet: Sheet,
        /// Width and height, cells.
        pub w: usize,
        pub h: usize,
        /// Rows of bits, `words` u64 per row.
        words: usize,
        bits: Vec<u64>,
        /// Rows that hold cells, fullest first.
        rows: Vec<usize>,
    }

    impl Mask {
        /// Rasterises `sheet` turned by `quarter` quarter turns, taking
        /// cells within `r` mm of its film.
        pub fn new(sheet: &Sheet, quarter: u8, r: f64) -> Mask {
            let turned =
                sheet.transformed(Affine::rotate(quarter as f64 * std::f64::consts::FRAC_PI_2));
            let bb = turned.bounding_box();
            let pad = ((r + CELL_MM) / CELL_MM).ceil() * CELL_MM;
            // Move so that the raster origin is at (0, 0).
            let sheet = turned.transformed(Affine::translate(Vec2::new(pad - bb.x0, pad - bb.y0)));
            let w = ((bb.width() + 2.0 * pad) / CELL_MM).ceil() as usize;
            let h = ((bb.height() + 2.0 * pad) / CELL_MM).ceil() as usize;
            let words = w.div_ceil(64);
            let mut bits = vec![0u64; words * h];
            // Film boundary edges (outline loops, openings and holes).
            let loops = sheet.boundary_loops();
            let mut edges: Vec<(Point, Point, i32)> = Vec::new();
            for (c, sign) in loops
                .iter()
                .map(|c| (c, 1))
                .chain(sheet.holes.iter().map(|h| (&h.contour, -1)))
            {
                // Boundary loops run with the film on their left (outlines
                // counter-clockwise, openings clockwise); holes are stored
                // counter-clockwise, so they count against the film.
                let pts = c.flatten(0.05);
                for k in 0..pts.len() {
                    edges.push((pts[k], pts[(k + 1) % pts.len()], sign));
                }
            }
            let mut set = |x: usize, y: usize| bits[y * words + x / 64] |= 1 << (x % 64);
            // Inside: a scanline through each row's cell centres; the
            // winding number is positive inside the film.
            for y in 0..h {
                let yc = (y as f64 + 0.5) * CELL_MM;
                let mut xs: Vec<(f64, i32)> = edges
                    .iter()
                    .filter_map(|&(a, b, sign)| {
                        let up = a.y <= yc && b.y > yc;
                        let down = b.y <= yc && a.y > yc;
                        (up || down).then(|| {
                            let x = a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y);
                            (x, if up { sign } else { -sign })
                        })
                    })
                    .collect();
                xs.sort_by(|p, q| p.0.total_cmp(&q.0));
                let mut wind = 0;
                for k in 0..xs.len() {
                    wind += xs[k].1;
                    if wind > 0 && k + 1 < xs.len() {
                        let from = ((xs[k].0 / CELL_MM) - 0.5).ceil().max(0.0) as usize;
                        let to = ((xs[k + 1].0 / CELL_MM) - 0.5).floor().min(w as f64 - 1.0);
                        if to >= 0.0 {
                            for x in from..=to as usize {
                                set(x, y);
                            }
                        }
                    }
                }
            }
            // Near: every cell whose centre is within reach of an edge.
            let reach = r + CELL_MM * std::f64::consts::FRAC_1_SQRT_2;
            for &(a, b, _) in &edges {
                let cell = |v: f64| (v / CELL_MM - 0.5).max(0.0);
                let (x0, x1) = (
                    cell(a.x.min(b.x) - reach).floor(),
                    cell(a.x.max(b.x) + reach).ceil(),
                );
                let (y0, y1) = (
                    cell(a.y.min(b.y) - reach).floor(),
                    cell(a.y.max(b.y) + reach).ceil(),
                );
                for y in y0 as usize..=(y1 as usize).min(h - 1) {
                    for x in x0 as usize..=(x1 as usize).min(w - 1) {
                        let p = Point::new((x as f64 + 0.5) * CELL_MM, (y as f64 + 0.5) * CELL_MM);
                        if crate::geom::point_segment_distance(p, a, b) <= reach {
                            set(x, y);
                        }
                    }
                }
            }
            // Rows with most cells first: a collision shows at once.
            let mut rows: Vec<usize> = (0..h).collect();
            let count = |y: usize| -> u32 {
                bits[y * words..(y + 1) * words]
                    .iter()
                    .map(|v| v.count_ones())
                    .sum()
            };
            rows.sort_by_key(|&y| (std::cmp::Reverse(count(y)), y));
            rows.retain(|&y| count(y) > 0);
            Mask {
                sheet,
                w,
                h,
                words,
                bits,
                rows,
            }
        }
    }

    /// A stock sheet's occupancy.
    pub struct Grid {
        pub w: usize,
        pub h: usize,
        words: usize,
        bits: Vec<u64>,
    }

    impl Grid {
        /// A free stock of `w` × `h` mm with a taken border `edge_mm` wide.
        pub fn new(w_mm: f64, h_mm: f64, edge_mm: f64) -> Grid {
            let w = (w_mm / CELL_MM).floor() as usize;
            let h = (h_mm / CELL_MM).floor() as usize;
            // One spare word per row for shifted tests.
            let words = w.div_ceil(64) + 1;
            let mut g = Grid {
                w,
                h,
                words,
                bits: vec![0; words * h],
            };
            let e = (edge_mm / CELL_MM).ceil() as usize;
            for y in 0..h {
                for x in 0..w {
                    if x < e || y < e || x + e >= w || y + e >= h {
                        g.bits[y * words + x / 64] |= 1 << (x % 64);
                    }
                }
            }
            g
        }

        fn hits(&self, m: &Mask, i: usize, j: usize) -> bool {
            let (q0, off) = (i / 64, i % 64);
            for &r in &m.rows {
                let srow = &self.bits[(j + r) * self.words..(j + r + 1) * self.words];
                for k in 0..m.words {
                    let v = m.bits[r * m.words + k];
                    if v == 0 {
                        continue;
                    }
                    let q = q0 + k;
                    if srow[q] & (v << off) != 0 {
                        return true;
                    }
                    if off > 0 && srow[q + 1] & (v >> (64 - off)) != 0 {
                        return true;
                    }
                }
            }
            false
        }

        /// The lowest, then leftmost, free position (cells) for `m`.
        pub fn bottom_left(&self, m: &Mask) -> Option<(usize, usize)> {
            if m.w > self.w || m.h > self.h {
                return None;
            }
            for j in 0..=self.h - m.h {
                for i in 0..=self.w - m.w {
                    if !self.hits(m, i, j) {
                        return Some((i, j));
                    }
                }
            }
            None
        }

        /// Takes the cells of `m` at (i, j).
        pub fn take(&mut self, m: &Mask, i: usize, j: usize) {
            let (q0, off) = (i / 64, i % 64);
            for r in 0..m.h {
                for k in 0..m.words {
                    let v = m.bits[r * m.words + k];
                    let at = (j + r) * self.words + q0 + k;
                    self.bits[at] |= v << off;
                    if off > 0 {
                        self.bits[at + 1] |= v >> (64 - off);
                    }
                }
            }
        }
    }
}

/// Places `copies` of each design by their outlines (see [`shape`]).
pub fn place_shapes(
    designs: &[Sheet],
    copies: usize,
    stock_mm: (f64, f64),
    clearance_mm: f64,
) -> Result<Panel, String> {
    use shape::{Grid, Mask, CELL_MM};
    let r = clearance_mm / 2.0;
    let masks: Vec<Vec<Mask>> = designs
        .iter()
        .map(|d| (0..4u8).map(|q| Mask::new(d, q, r)).collect())
        .collect();
    let mut order: Vec<(usize, usize)> = Vec::new();
    for d in 0..designs.len() {
        for c in 0..copies {
            order.push((d, c));
        }
    }
    order.sort_by(|a, b| {
        let area = |i: usize| designs[i].area_mm2();
        area(b.0).total_cmp(&area(a.0)).then(a.cmp(b))
    });
    let mut grids: Vec<Grid> = Vec::new();
    let mut stocks: Vec<Stock> = Vec::new();
    let mut placements = Vec::new();
    for &(d, c) in &order {
        let best_on = |g: &Grid| {
            masks[d]
                .iter()
                .enumerate()
                .filter_map(|(q, m)| g.bottom_left(m).map(|(i, j)| (j, i, q)))
                .min()
        };
        let mut spot = None;
        for (k, g) in grids.iter().enumerate() {
            if let Some(s) = best_on(g) {
                spot = Some((k, s));
                break;
            }
        }
        if spot.is_none() {
            let g = Grid::new(stock_mm.0, stock_mm.1, r);
            match best_on(&g) {
                Some(s) => {
                    grids.push(g);
                    stocks.push(Stock { sheets: Vec::new() });
                    spot = Some((grids.len() - 1, s));
                }
                None => {
                    let bb = designs[d].bounding_box();
                    return Err(format!(
                        "{} is {:.1} × {:.1} mm with {clearance_mm} mm clearance; it does not fit the {} × {} mm stock in any rotation",
                        designs[d].design,
                        bb.width(),
                        bb.height(),
                        stock_mm.0,
                        stock_mm.1
                    ));
                }
            }
        }
        let (k, (j, i, q)) = spot.expect("placed");
        let m = &masks[d][q];
        grids[k].take(m, i, j);
        let t = Vec2::new(i as f64 * CELL_MM, j as f64 * CELL_MM);
        let mut copy = m.sheet.transformed(Affine::translate(t));
        copy.labels.retain(|l| l.layer != Layer::Annotate);
        let bb = copy.bounding_box();
        stocks[k].sheets.push(copy);
        placements.push(Placement {
            design: designs[d].design.clone(),
            copy: c + 1,
            stock: k + 1,
            at_mm: (bb.x0, bb.y0),
            rotation_deg: 90 * q as u32,
        });
    }
    Ok(Panel::new(stock_mm, stocks, placements))
}
