//! Panels: many copies of one or more designs on stock sheets, kept apart
//! by a clearance. Placement is by the parts' outlines ([`place_shapes`],
//! `raster` and `shape`) or rectangle bin packing of bounding boxes
//! ([`place`], `rect`); a design that does not fit the stock is an error
//! naming it. More copies than one stock sheet holds go onto further
//! sheets. `render` plans each sheet's cut and writes the files and the
//! report.

use crate::sheet::Sheet;
use serde::Serialize;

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

mod raster;
mod rect;
mod render;
mod shape;
#[cfg(test)]
mod tests;

pub use rect::place;
pub use render::{render, stale_files};
pub use shape::{place_shapes, SEARCH_BUDGET};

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
