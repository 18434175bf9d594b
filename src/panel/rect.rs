//! Rectangle placement: binpack2d's MaxRects over each sheet's bounding
//! box plus the clearance.

use super::{Panel, Placement, Stock};
use crate::sheet::{Layer, Sheet};
use binpack2d::{bin_new, BinPacker, BinType, Dimension};
use kurbo::{Affine, Vec2};

/// Resolution of the packer, mm (it works on integers).
const GRID_MM: f64 = 0.1;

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
