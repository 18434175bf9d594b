//! Assembly checks on the folded state: parts that pass through a slot fit
//! it at their widest section, and parts the template places as a
//! left/right pair come out as mirror images.
//!
//! Findings use the DRC's [`Finding`] so `cutfold check` reports them with
//! the sheet's own.

use crate::finding::{Finding, Rule, Severity};
use crate::folded::Folded;
use crate::sheet::Sheet;
use glam::DVec3;
use std::collections::BTreeMap;

/// Clearance a part needs on each side of its widest section to pass a
/// slot by hand, mm.
pub const SLOT_CLEARANCE_MM: f64 = 0.5;

/// How far mirrored parts may differ, mm.
pub const SYMMETRY_TOLERANCE_MM: f64 = 0.05;

/// Every assembly check. `parts`: each part's resolved parameters (from
/// [`crate::build::Built::parts`]).
#[must_use]
pub fn check(
    sheet: &Sheet,
    folded: &Folded,
    parts: &BTreeMap<String, serde_json::Value>,
) -> Vec<Finding> {
    let mut out = slot_fit(sheet, folded);
    out.extend(symmetry(sheet, folded, parts));
    out
}

fn face_points(sheet: &Sheet, folded: &Folded, face: usize) -> Vec<DVec3> {
    sheet.faces[face]
        .outline
        .flatten(0.05)
        .into_iter()
        .map(|p| folded.point(face, p))
        .collect()
}

/// Slots (holes named `*slot*`) and the parts whose faces cross them.
pub fn slot_fit(sheet: &Sheet, folded: &Folded) -> Vec<Finding> {
    let mut out = Vec::new();
    for hole in sheet.holes.iter().filter(|h| h.name.contains("slot")) {
        let pts: Vec<DVec3> = hole
            .contour
            .flatten(0.01)
            .into_iter()
            .map(|p| folded.point(hole.face, p))
            .collect();
        if pts.len() < 3 {
            continue;
        }
        let n = folded.normal(hole.face);
        let centre = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
        // Long axis: the farthest point from the centre.
        let far = pts
            .iter()
            .copied()
            .max_by(|a, b| a.distance(centre).total_cmp(&b.distance(centre)))
            .unwrap_or(centre);
        let u = (far - centre).reject_from(n).normalize_or_zero();
        if u == DVec3::ZERO {
            continue;
        }
        let v = n.cross(u);
        let ext = |d: DVec3| {
            let s: Vec<f64> = pts.iter().map(|p| (*p - centre).dot(d)).collect();
            s.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - s.iter().cloned().fold(f64::INFINITY, f64::min)
        };
        let (len, wid) = (ext(u), ext(v));
        // Parts whose faces cross the slot's plane inside the slot.
        let mut widest: BTreeMap<&str, (f64, &str)> = BTreeMap::new();
        for (i, f) in sheet.faces.iter().enumerate() {
            if f.part == hole.part {
                continue;
            }
            let fp = face_points(sheet, folded, i);
            let mut through = false;
            for k in 0..fp.len() {
                let (p, q) = (fp[k], fp[(k + 1) % fp.len()]);
                let (da, db) = ((p - centre).dot(n), (q - centre).dot(n));
                if da * db < 0.0 {
                    let x = p + (q - p) * (da / (da - db));
                    let (a, b) = ((x - centre).dot(u), (x - centre).dot(v));
                    if a.abs() <= len / 2.0 + 1.0 && b.abs() <= wid / 2.0 + 1.0 {
                        through = true;
                    }
                }
            }
            if !through {
                continue;
            }
            // The whole part goes through: its widest face along the slot.
            for (k, g) in sheet.faces.iter().enumerate() {
                if g.part != f.part {
                    continue;
                }
                let gp = face_points(sheet, folded, k);
                let s: Vec<f64> = gp.iter().map(|p| p.dot(u)).collect();
                let e = s.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - s.iter().cloned().fold(f64::INFINITY, f64::min);
                let entry = widest.entry(&f.part).or_insert((0.0, ""));
                if e > entry.0 {
                    *entry = (e, &g.name);
                }
            }
        }
        for (part, (w, face)) in widest {
            let need = w + 2.0 * SLOT_CLEARANCE_MM;
            if need > len + 1e-9 {
                out.push(Finding {
                    severity: Severity::Error,
                    rule: Rule::SlotFit,
                    part: part.to_string(),
                    at_mm: (centre.x, centre.y),
                    message: format!(
                        "its widest section ({w:.2} mm, face {face}) does not pass {}'s {len:.2} mm {}: the slot needs {need:.2} mm ({SLOT_CLEARANCE_MM} mm clearance each side)",
                        hole.part, hole.name
                    ),
                });
            }
        }
    }
    out
}

/// Folded bounding box of a part.
fn part_box(sheet: &Sheet, folded: &Folded, part: &str) -> Option<(DVec3, DVec3)> {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let mut any = false;
    for (i, f) in sheet.faces.iter().enumerate() {
        if f.part != part {
            continue;
        }
        for p in face_points(sheet, folded, i) {
            lo = lo.min(p);
            hi = hi.max(p);
            any = true;
        }
    }
    any.then_some((lo, hi))
}

/// Pairs `X_left` / `X_right` (or `X_left_Y` / `X_right_Y`) with the same
/// parameters (switch number and box side aside) must mirror each other
/// about the base's mid-plane x = const.
#[must_use]
pub fn symmetry(
    sheet: &Sheet,
    folded: &Folded,
    parts: &BTreeMap<String, serde_json::Value>,
) -> Vec<Finding> {
    let mut out = Vec::new();
    // Each pair mirrors about the base of its own device: in a design of
    // several devices (included templates), the base nearest the pair in
    // the include tree (its own include's, else the one it hangs on).
    let mid_of = |name: &str| -> Option<f64> {
        let prefix = name.rfind('.').map_or("", |i| &name[..=i]);
        let base = (0..sheet.faces.len())
            .filter(|&i| sheet.faces[i].name == "base" && sheet.faces[i].part.starts_with(prefix))
            .min_by_key(|&i| sheet.faces[i].part.matches('.').count())?;
        let (bx0, bx1) = face_points(sheet, folded, base)
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.x), b.max(p.x))
            });
        Some((bx0 + bx1) / 2.0)
    };
    let strip = |v: &serde_json::Value| {
        let mut v = v.clone();
        if let serde_json::Value::Object(m) = &mut v {
            m.remove("switch");
            m.remove("box_side");
        }
        v
    };
    for (name, params) in parts {
        if !name.contains("left") {
            continue;
        }
        let other = name.replacen("left", "right", 1);
        let Some(op) = parts.get(&other) else {
            continue;
        };
        if strip(params) != strip(op) {
            continue;
        }
        let Some(mid) = mid_of(name) else {
            continue;
        };
        let (Some((l0, l1)), Some((r0, r1))) = (
            part_box(sheet, folded, name),
            part_box(sheet, folded, &other),
        ) else {
            continue;
        };
        // Mirror the right part's box about x = mid.
        let (m0, m1) = (
            DVec3::new(2.0 * mid - r1.x, r0.y, r0.z),
            DVec3::new(2.0 * mid - r0.x, r1.y, r1.z),
        );
        let off = (l0 - m0).abs().max((l1 - m1).abs()).max_element();
        if off > SYMMETRY_TOLERANCE_MM {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::Symmetry,
                part: other.clone(),
                at_mm: (r0.x, r0.y),
                message: format!(
                    "{other} is not the mirror image of {name} about the body's centre x = {mid:.2} mm: their folded extents differ by {off:.2} mm"
                ),
            });
        }
    }
    out
}
