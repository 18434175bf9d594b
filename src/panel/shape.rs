//! True-shape placement: bottom-left fill on occupancy rasters (see
//! [`super::raster`]).

use super::raster::{Grid, Mask, CELL_MM};
use super::{Panel, Placement, Stock};
use crate::sheet::{Layer, Sheet};
use kurbo::{Affine, Vec2};

/// Places `copies` of each design by their outlines: each part's film
/// (less its holes and openings, so other parts can sit in its cut-outs)
/// rasterised conservatively at 0.5 mm, then bottom-left fill, largest
/// parts first, over the rotations 0°, 90°, 180° and 270°, on the first
/// stock sheet where the part fits. Parts keep `clearance_mm` from each
/// other and from the stock edge.
pub fn place_shapes(
    designs: &[Sheet],
    copies: usize,
    stock_mm: (f64, f64),
    clearance_mm: f64,
) -> Result<Panel, String> {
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
