//! Faces passing through each other in a stable state, found with parry3d
//! on the faces thickened to the film.
//!
//! Each face's triangles, shrunk by [`EDGE_MARGIN_MM`] at their edges so
//! faces that only meet along a crease, a box corner or a glued edge do
//! not count, are thickened to the film: two triangles collide when
//! parry3d's distance between them is below the film thickness (each
//! extends half of it either side).
//! Faces that share a fold, and faces lying in one plane (laminated,
//! glued or closed flaps: layers the folded model stacks at zero
//! thickness), are not tested against each other.

use crate::finding::{Finding, Rule, Severity};
use crate::sheet::Sheet;
use crate::states::StableState;
use glam::DVec3;
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::{Pose, Vector};
use parry3d::shape::Triangle;

/// Distance each prism stops short of its triangle's edges, mm.
pub const EDGE_MARGIN_MM: f64 = 0.2;

struct Prism {
    shape: Triangle,
    aabb: Aabb,
    /// Unit normal and offset of its triangle's plane.
    plane: (DVec3, f64),
}

/// Whether two planes coincide (either orientation).
fn coplanar(a: (DVec3, f64), b: (DVec3, f64)) -> bool {
    let c = a.0.dot(b.0);
    ((c - 1.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-3)
        || ((c + 1.0).abs() < 1e-6 && (a.1 + b.1).abs() < 1e-3)
}

fn prisms(verts: &[DVec3], tris: &[[u32; 3]], thickness_mm: f64) -> Vec<Prism> {
    let mut out = Vec::new();
    for t in tris {
        let [a, b, c] = t.map(|i| verts[i as usize]);
        let n = (b - a).cross(c - a);
        if n.length() < 1e-9 {
            continue;
        }
        let n = n.normalize();
        // Shrink toward the incentre by the margin.
        let (la, lb, lc) = ((b - c).length(), (c - a).length(), (a - b).length());
        let per = la + lb + lc;
        let inc = (a * la + b * lb + c * lc) / per;
        let r = (b - a).cross(c - a).length() / per;
        if r <= EDGE_MARGIN_MM {
            continue;
        }
        let k = (r - EDGE_MARGIN_MM) / r;
        let v = |p: DVec3| {
            let q = inc + (p - inc) * k;
            Vector::new(q.x as f32, q.y as f32, q.z as f32)
        };
        let shape = Triangle::new(v(a), v(b), v(c));
        let pad = Vector::splat((thickness_mm / 2.0) as f32);
        let aabb = Aabb::from_points([shape.a, shape.b, shape.c]);
        out.push(Prism {
            shape,
            aabb: Aabb::new(aabb.mins - pad, aabb.maxs + pad),
            plane: (n, n.dot(a)),
        });
    }
    out
}

/// Unit normal and plane offset of a face, when it is planar.
fn plane(verts: &[DVec3], tris: &[[u32; 3]]) -> Option<(DVec3, f64)> {
    let t = tris.first()?;
    let [a, b, c] = t.map(|i| verts[i as usize]);
    let n = (b - a).cross(c - a).normalize_or_zero();
    if n == DVec3::ZERO || verts.iter().any(|p| (*p - a).dot(n).abs() > 1e-6) {
        return None;
    }
    Some((n, n.dot(a)))
}

/// Faces that interpenetrate in any of `states`. `sheet` gives which
/// faces share a fold.
#[must_use]
pub fn check(sheet: &Sheet, states: &[StableState], thickness_mm: f64) -> Vec<Finding> {
    let mut adjacent = std::collections::BTreeSet::new();
    for f in &sheet.folds {
        adjacent.insert((f.faces[0].min(f.faces[1]), f.faces[0].max(f.faces[1])));
    }
    for j in &sheet.flat_joins {
        adjacent.insert((j[0].min(j[1]), j[0].max(j[1])));
    }
    let mut out = Vec::new();
    let id = Pose::IDENTITY;
    for st in states {
        let solids: Vec<Vec<Prism>> = st
            .faces
            .iter()
            .map(|f| prisms(&f.vertices, &f.triangles, thickness_mm))
            .collect();
        let planes: Vec<Option<(DVec3, f64)>> = st
            .faces
            .iter()
            .map(|f| plane(&f.vertices, &f.triangles))
            .collect();
        let boxes: Vec<Option<Aabb>> = solids
            .iter()
            .map(|ps| ps.iter().map(|p| p.aabb).reduce(|a, b| a.merged(&b)))
            .collect();
        // Faces stacked on a neighbour's plane (laminations, glued tabs,
        // a closed flap) meet that neighbour's other neighbours at a hinge
        // by design.
        let n = st.faces.len();
        let mut near = vec![vec![false; n]; n];
        for &(a, b) in &adjacent {
            if a >= n || b >= n {
                continue;
            }
            near[a][b] = true;
            near[b][a] = true;
            for k in 0..n {
                for (x, y) in [(a, b), (b, a)] {
                    if let (Some(px), Some(pk)) = (planes[x], planes[k]) {
                        if k != y && coplanar(px, pk) {
                            near[y][k] = true;
                            near[k][y] = true;
                        }
                    }
                }
            }
        }
        for i in 0..n {
            for j in i + 1..n {
                if near[i][j] {
                    continue;
                }
                let (Some(bi), Some(bj)) = (boxes[i], boxes[j]) else {
                    continue;
                };
                if !bi.intersects(&bj) {
                    continue;
                }
                if let (Some(pi), Some(pj)) = (planes[i], planes[j]) {
                    if coplanar(pi, pj) {
                        continue;
                    }
                }
                let hit = solids[i].iter().any(|a| {
                    solids[j].iter().any(|b| {
                        a.aabb.intersects(&b.aabb)
                            && !coplanar(a.plane, b.plane)
                            && parry3d::query::distance(&id, &a.shape, &id, &b.shape)
                                .is_ok_and(|r| (r.distance as f64) < thickness_mm)
                    })
                });
                if hit {
                    let (fa, fb) = (&st.faces[i], &st.faces[j]);
                    let c = fa.vertices.iter().copied().sum::<DVec3>() / fa.vertices.len() as f64;
                    out.push(Finding {
                        severity: Severity::Error,
                        rule: Rule::Collision,
                        part: fa.part.clone(),
                        at_mm: (c.x, c.y),
                        message: format!(
                            "{}.{} passes through {}.{} once folded ({})",
                            fa.part, fa.face, fb.part, fb.face, st.name
                        ),
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.message.cmp(&b.message));
    out.dedup_by(|a, b| a.message == b.message);
    out
}
