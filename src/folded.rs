//! The folded state: faces as rigid plates on a spanning tree of folds.
//!
//! Face 0 stays in the sheet plane (z = 0, the sheet's top side facing +z).
//! Each other face is reached through one fold from a face already placed
//! and rotated about that fold line by its angle: valley folds lift the
//! child toward +z (the top sides come together), mountain folds lower it.
//! Film thickness is neglected (it is a tenth of a millimetre).

use crate::sheet::Sheet;
use glam::{DAffine3, DQuat, DVec3};
use kurbo::Point;
use std::collections::VecDeque;

/// Rigid transforms of every face from the flat sheet to the folded state.
#[derive(Clone, Debug)]
pub struct Folded {
    /// Transform of each face (sheet mm -> folded mm).
    pub transforms: Vec<DAffine3>,
    /// Faces not reached from face 0 (not connected by folds).
    pub unreached: Vec<usize>,
}

/// Lifts a flat point into 3D (z = 0).
#[must_use]
pub fn lift(p: Point) -> DVec3 {
    DVec3::new(p.x, p.y, 0.0)
}

impl Folded {
    /// Folds `sheet` along its fold angles.
    #[must_use]
    pub fn fold(sheet: &Sheet) -> Folded {
        let n = sheet.faces.len();
        let mut transforms: Vec<Option<DAffine3>> = vec![None; n];
        if n == 0 {
            return Folded {
                transforms: Vec::new(),
                unreached: Vec::new(),
            };
        }
        transforms[0] = Some(DAffine3::IDENTITY);
        let mut queue = VecDeque::from([0usize]);
        while let Some(f) = queue.pop_front() {
            let tf = transforms[f].expect("placed");
            for fold in &sheet.folds {
                let other = if fold.faces[0] == f {
                    fold.faces[1]
                } else if fold.faces[1] == f {
                    fold.faces[0]
                } else {
                    continue;
                };
                if transforms[other].is_some() {
                    continue;
                }
                transforms[other] = Some(tf * hinge(sheet, other, fold.a, fold.b, fold.angle_deg));
                queue.push_back(other);
            }
            for join in &sheet.flat_joins {
                let other = if join[0] == f {
                    join[1]
                } else if join[1] == f {
                    join[0]
                } else {
                    continue;
                };
                if transforms[other].is_none() {
                    transforms[other] = Some(tf);
                    queue.push_back(other);
                }
            }
        }
        let unreached = (0..n).filter(|&i| transforms[i].is_none()).collect();
        Folded {
            transforms: transforms
                .into_iter()
                .map(|t| t.unwrap_or(DAffine3::IDENTITY))
                .collect(),
            unreached,
        }
    }

    /// Folded position of a flat point on face `face`, mm.
    #[must_use]
    pub fn point(&self, face: usize, p: Point) -> DVec3 {
        self.transforms[face].transform_point3(lift(p))
    }

    /// Unit normal of face `face`'s top side in the folded state.
    #[must_use]
    pub fn normal(&self, face: usize) -> DVec3 {
        self.transforms[face]
            .transform_vector3(DVec3::Z)
            .normalize()
    }
}

/// Rotation of face `child` about the flat line a-b by `angle_deg`
/// (valley positive), in sheet coordinates.
fn hinge(sheet: &Sheet, child: usize, a: Point, b: Point, angle_deg: f64) -> DAffine3 {
    // Orient the axis so the child lies on its left: then a positive
    // right-handed rotation lifts the child toward +z.
    let c = centroid(&sheet.faces[child].outline);
    let d = b - a;
    let left = d.cross(c - a) > 0.0;
    let (a3, mut axis) = (lift(a), DVec3::new(d.x, d.y, 0.0).normalize());
    if !left {
        axis = -axis;
    }
    let rot = DQuat::from_axis_angle(axis, angle_deg.to_radians());
    DAffine3::from_translation(a3) * DAffine3::from_quat(rot) * DAffine3::from_translation(-a3)
}

fn centroid(c: &crate::geom::Contour) -> Point {
    let n = c.vertices.len() as f64;
    let (sx, sy) = c
        .vertices
        .iter()
        .fold((0.0, 0.0), |(x, y), v| (x + v.p.x, y + v.p.y));
    Point::new(sx / n, sy / n)
}
