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
    let (sw, sh) = (g(stock_mm.0), g(stock_mm.1));
    // Half the clearance around every part; the stock edge keeps half too.
    let pad = g(clearance_mm / 2.0);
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
        let at = (r.x() as f64 * GRID_MM, r.y() as f64 * GRID_MM);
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
