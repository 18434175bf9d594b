//! Switch contacts in the folded states: which side of each face the
//! partner pad comes from, and whether (and over how much area) the two
//! pads meet face to face in each stable state.

use super::shape;
use crate::sheet::conductor::{Pad, Side};
use crate::states::StableState;
use glam::{DAffine3, DVec3};
use kurbo::Point;

/// Largest gap between two pads that still counts as touching, mm (film
/// thickness is neglected in the folded state; this absorbs the layout
/// grid and the flattening of arcs).
pub const CONTACT_GAP_MM: f64 = 0.3;

/// Two pads of one switch, in one stable state.
#[derive(Clone, Debug)]
pub struct Meeting {
    /// Largest distance of pad b from pad a's plane, mm.
    pub gap_mm: f64,
    /// Whether the faces are parallel and face each other.
    pub opposed: bool,
    /// Area pad b covers on pad a, seen in a's plane, mm².
    pub overlap_mm2: f64,
    /// Side of pad a's face that b lies on (+1 top, -1 back; 0 in plane).
    pub b_side_of_a: f64,
    /// Side of pad b's face that a lies on.
    pub a_side_of_b: f64,
}

impl Meeting {
    /// The pads lie on each other with area between them (sides aside).
    #[must_use]
    pub fn coincide(&self) -> bool {
        self.gap_mm <= CONTACT_GAP_MM && self.opposed && self.overlap_mm2 > 0.0
    }
}

fn to_local(t: &DAffine3, p: DVec3) -> DVec3 {
    t.inverse().transform_point3(p)
}

/// Signed mean height of `pts` above the plane of face transform `t`.
fn mean_height(t: &DAffine3, pts: &[DVec3]) -> (f64, f64) {
    let zs: Vec<f64> = pts.iter().map(|p| to_local(t, *p).z).collect();
    let max = zs.iter().fold(0.0f64, |m, z| m.max(z.abs()));
    (zs.iter().sum::<f64>() / zs.len().max(1) as f64, max)
}

/// How pads `a` and `b` lie in `state`.
#[must_use]
pub fn meeting(state: &StableState, a: &Pad, b: &Pad) -> Meeting {
    let (ta, tb) = (
        state.folded.transforms[a.face],
        state.folded.transforms[b.face],
    );
    let lift = |t: &DAffine3, p: Point| t.transform_point3(DVec3::new(p.x, p.y, 0.0));
    let pts = |p: &Pad, t: &DAffine3| -> Vec<DVec3> {
        p.outline
            .flatten(shape::TOL_MM)
            .iter()
            .map(|q| lift(t, *q))
            .collect()
    };
    let (pa, pb) = (pts(a, &ta), pts(b, &tb));
    let (b_mean, gap) = mean_height(&ta, &pb);
    let (a_mean, _) = mean_height(&tb, &pa);
    let na = ta.transform_vector3(DVec3::Z).normalize();
    let nb = tb.transform_vector3(DVec3::Z).normalize();
    // Pad b seen in a's flat frame: the area it covers there.
    let into_a = |p: Point| {
        let q = to_local(&ta, lift(&tb, p));
        Point::new(q.x, q.y)
    };
    let mut b_in_a = b.clone();
    b_in_a.outline = moved(&b.outline, &into_a);
    b_in_a.cutouts = b.cutouts.iter().map(|c| moved(c, &into_a)).collect();
    let overlap = shape::overlap_mm2(&shape::pad(a), &shape::pad(&b_in_a));
    Meeting {
        gap_mm: gap,
        opposed: na.dot(nb) < -0.99,
        overlap_mm2: overlap,
        b_side_of_a: sign(b_mean),
        a_side_of_b: sign(a_mean),
    }
}

fn sign(v: f64) -> f64 {
    if v.abs() <= CONTACT_GAP_MM / 2.0 {
        0.0
    } else {
        v.signum()
    }
}

fn moved(c: &crate::geom::Contour, t: &dyn Fn(Point) -> Point) -> crate::geom::Contour {
    // Flattened: a pad mirrored by a fold would turn its arcs the other way.
    let pts: Vec<Point> = c.flatten(shape::TOL_MM).into_iter().map(t).collect();
    let mut out = crate::geom::Contour::polygon(&pts);
    if !out.is_ccw() {
        out = out.reversed();
    }
    out
}

/// The side a height sign stands for.
#[must_use]
pub fn side_of(sign: f64) -> Option<Side> {
    if sign > 0.0 {
        Some(Side::Top)
    } else if sign < 0.0 {
        Some(Side::Back)
    } else {
        None
    }
}
