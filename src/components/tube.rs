//! Box tubes: the folded closed sections that stiffen the frame's walls.
//! A wall gets a side, a back, a second side and a locking tab hanging off
//! one edge; folded round, they close the wall into a rectangular tube
//! that bends far less than the single plate (see docs/mechanics.md).

use crate::compose::Part;
use crate::geom::Contour;
use kurbo::Point;

/// Width of the locking tabs that close boxes and hold the tie, mm.
pub const LOCK_TAB_MM: f64 = 4.0;

/// Gap between a wall box's panels and the base edge in the flat, mm
/// (wider than any profile's smallest feature).
pub const BOX_RELIEF_MM: f64 = 1.0;

/// A wall's box tube: side, back, side, locking tab, hanging off the wall
/// edge at flat x = `x_edge` (between flat y `ya`..`yb`), laid out toward
/// `dir` (-1: left, +1: right). Faces are named `{wall}_side_a`,
/// `{wall}_back`, `{wall}_side_b`, `{wall}_lock`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn box_chain(
    p: &mut Part,
    wall: &str,
    wall_face: usize,
    x_edge: f64,
    ya: f64,
    yb: f64,
    dir: f64,
    ww: f64,
    d: f64,
) {
    // The panels stop short of the base edge so they cut free of it.
    let (ya, yb) = if ya.abs() < yb.abs() {
        (ya + BOX_RELIEF_MM, yb)
    } else {
        (ya, yb - BOX_RELIEF_MM)
    };
    let h = yb - ya;
    let widths = [
        ("side_a", d),
        ("back", ww),
        ("side_b", d),
        ("lock", LOCK_TAB_MM),
    ];
    let mut prev = wall_face;
    let mut x = x_edge;
    for (name, w) in widths {
        let x1 = x + dir * w;
        let f = p.face(
            &format!("{wall}_{name}"),
            Contour::rect(x.min(x1), ya, w, h),
        );
        // Axis oriented so each panel turns the same way round the tube.
        let (a, b) = if dir < 0.0 {
            (Point::new(x, ya), Point::new(x, yb))
        } else {
            (Point::new(x, yb), Point::new(x, ya))
        };
        p.fold([prev, f], a, b, -90.0);
        prev = f;
        x = x1;
    }
}
