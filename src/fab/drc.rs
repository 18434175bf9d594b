//! Design-rule check: what would make a sheet fail on the cutter or in the
//! hand. Each finding names the component and a location in mm; errors
//! stop a build, warnings go in the report.

use super::{Profile, What};
pub use crate::finding::{Finding, Rule, Severity};
use crate::geom::{point_segment_distance, Contour};
use crate::sheet::{EdgeKind, Sheet};
use kurbo::Point;
use width::{hole_width, narrowest_below};
#[cfg(test)]
use width::{narrowest, SAMPLE_MM};

mod width;

/// The design-rule check found errors: the sheet must not be cut.
#[derive(Clone, Debug, thiserror::Error)]
#[error(
    "{design}: the design-rule check found {} error(s) for the {profile} profile:\n  {}",
    errors.len(),
    errors.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  ")
)]
pub struct Failed {
    /// Design name.
    pub design: String,
    /// Profile name.
    pub profile: String,
    /// The error findings.
    pub errors: Vec<Finding>,
}

/// The cut plan and the findings when the design may be cut (warnings
/// only), else the error findings: the sheet's rules and the folded
/// device's (mechanics, assembly).
pub fn gate(
    built: &crate::build::Built,
    profile: &Profile,
    stock_mm: Option<(f64, f64)>,
) -> Result<(super::Plan, Vec<Finding>), Failed> {
    let sheet = &built.sheet;
    let (plan, findings) = check_built(built, profile, stock_mm);
    let errors: Vec<Finding> = findings
        .iter()
        .filter(|f| f.severity == Severity::Error)
        .cloned()
        .collect();
    match plan {
        Some(plan) if errors.is_empty() => Ok((plan, findings)),
        _ => Err(Failed {
            design: sheet.design.clone(),
            profile: profile.name.clone(),
            errors,
        }),
    }
}

/// Where the lines through a-b and c-d meet, as the parameters (t, u)
/// along each (0 at a or c, 1 at b or d); `None` when they are parallel.
fn seg_params(a: Point, b: Point, c: Point, d: Point) -> Option<(f64, f64)> {
    let r = b - a;
    let s = d - c;
    let den = r.cross(s);
    if den.abs() < 1e-12 {
        return None;
    }
    Some(((c - a).cross(s) / den, (c - a).cross(r) / den))
}

fn seg_intersect(a: Point, b: Point, c: Point, d: Point) -> Option<Point> {
    let (t, u) = seg_params(a, b, c, d)?;
    let eps = 1e-9;
    (t > eps && t < 1.0 - eps && u > eps && u < 1.0 - eps).then(|| a + (b - a) * t)
}

/// Whether the segment a-b runs through the inside of `hole` (its points
/// `pts`): it meets the hole's edges at some parameters along a-b (through
/// a vertex too, which a strict crossing test misses), and the middle of a
/// piece between two of them, or between an end and one, is inside.
fn runs_through(a: Point, b: Point, pts: &[Point], hole: &Contour) -> bool {
    let mut ts = vec![0.0, 1.0];
    for k in 0..pts.len() {
        if let Some((t, u)) = seg_params(a, b, pts[k], pts[(k + 1) % pts.len()]) {
            if (0.0..=1.0).contains(&t) && (-1e-9..=1.0 + 1e-9).contains(&u) {
                ts.push(t);
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.windows(2)
        .any(|w| w[1] - w[0] > 1e-9 && hole.contains(a.lerp(b, 0.5 * (w[0] + w[1]))))
}

fn self_intersection(c: &Contour) -> Option<Point> {
    let pts = c.flatten(0.01);
    let n = pts.len();
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        // Neighbours along the contour share an end, which never counts
        // as a crossing (seg_intersect wants both parameters inside), so
        // the first and last segments need no exception.
        for j in i + 2..n {
            if let Some(p) = seg_intersect(a, b, pts[j], pts[(j + 1) % n]) {
                return Some(p);
            }
        }
    }
    None
}

/// Runs every rule on a sheet for a profile; `stock_mm` is the stock sheet
/// size when known.
#[must_use]
pub fn check(sheet: &Sheet, profile: &Profile, stock_mm: Option<(f64, f64)>) -> Vec<Finding> {
    let mut out = Vec::new();
    let root = sheet
        .faces
        .first()
        .map(|f| f.part.clone())
        .unwrap_or_default();
    let pt = |p: Point| (p.x, p.y);
    for (c, closed) in sheet.boundary_chains() {
        let at = c.vertices.first().map_or(Point::ZERO, |v| v.p);
        if !closed {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::OpenContour,
                part: root.clone(),
                at_mm: pt(at),
                message: "a cut contour does not close: its edges do not meet".into(),
            });
            continue;
        }
        if let Some(p) = self_intersection(&c) {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::SelfIntersection,
                part: root.clone(),
                at_mm: pt(p),
                message: "a cut contour crosses itself".into(),
            });
        }
        // Only a feature under the profile's minimum is reported.
        if let Some((w, p)) = narrowest_below(&c, profile.min_feature_mm) {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::NarrowFeature,
                part: nearest_part(sheet, p),
                at_mm: pt(p),
                message: format!(
                    "a feature of the outline is {w:.3} mm across, narrower than the {} profile's minimum {} mm",
                    profile.name, profile.min_feature_mm
                ),
            });
        }
    }
    if let Some(o) = crate::compose::first_overlap(&sheet.faces) {
        out.push(Finding::overlap(&o));
    }
    for h in &sheet.holes {
        let at = h.contour.bounding_box().center();
        if let Some(p) = self_intersection(&h.contour) {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::SelfIntersection,
                part: h.part.clone(),
                at_mm: pt(p),
                message: format!("hole `{}` crosses itself", h.name),
            });
        }
        let w = hole_width(&h.contour);
        if w < profile.min_feature_mm {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::NarrowFeature,
                part: h.part.clone(),
                at_mm: pt(at),
                message: format!(
                    "hole `{}` is {w:.3} mm across, narrower than the {} profile's minimum {} mm",
                    h.name, profile.name, profile.min_feature_mm
                ),
            });
        } else if w <= profile.kerf_mm {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::Kerf,
                part: h.part.clone(),
                at_mm: pt(at),
                message: format!(
                    "hole `{}` is {w:.3} mm across, too small for a kerf of {} mm",
                    h.name, profile.kerf_mm
                ),
            });
        }
        // Material between the hole and its face's edge.
        let face = &sheet.faces[h.face];
        let bridge = min_distance(&h.contour, &face.outline);
        let inside = face.outline.contains(at);
        if !inside {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::HoleOutsideFace,
                part: h.part.clone(),
                at_mm: pt(at),
                message: format!("hole `{}` is not inside face {}", h.name, face.name),
            });
        } else if bridge < profile.min_feature_mm {
            out.push(Finding {
                severity: Severity::Warning,
                rule: Rule::ThinBridge,
                part: h.part.clone(),
                at_mm: pt(at),
                message: format!(
                    "only {bridge:.3} mm of film between hole `{}` and the edge of {}",
                    h.name, face.name
                ),
            });
        }
    }
    let edges = sheet.classify_edges();
    let boundary_pts: Vec<(Point, Point)> = edges
        .iter()
        .filter(|e| e.2 == EdgeKind::Boundary)
        .map(|e| (e.1.a, e.1.b))
        .collect();
    // Each hole flattened once; a fold whose box misses the hole's box
    // can neither cross it nor have its midpoint inside it.
    let hole_pts: Vec<(Vec<Point>, kurbo::Rect)> = sheet
        .holes
        .iter()
        .map(|h| {
            (
                h.contour.flatten(0.01),
                h.contour.bounding_box().inflate(1e-6, 1e-6),
            )
        })
        .collect();
    for (i, f) in sheet.folds.iter().enumerate() {
        let fold_box = kurbo::Rect::from_points(f.a, f.b);
        for (h, (pts, hole_box)) in sheet.holes.iter().zip(&hole_pts) {
            if !fold_box.overlaps(*hole_box) {
                continue;
            }
            let crosses = runs_through(f.a, f.b, pts, &h.contour);
            if crosses {
                out.push(Finding {
                    severity: Severity::Error,
                    rule: Rule::FoldCrossesHole,
                    part: f.part.clone(),
                    at_mm: pt(f.a.midpoint(f.b)),
                    message: format!(
                        "fold {i} ({:.0}°) crosses hole `{}` of {}",
                        f.angle_deg, h.name, h.part
                    ),
                });
            }
        }
        for end in [f.a, f.b] {
            let on_boundary = boundary_pts
                .iter()
                .any(|(a, b)| point_segment_distance(end, *a, *b) < 1e-6);
            let on_fold = sheet
                .folds
                .iter()
                .enumerate()
                .any(|(j, g)| j != i && point_segment_distance(end, g.a, g.b) < 1e-6);
            if !on_boundary && !on_fold {
                out.push(Finding {
                    severity: Severity::Error,
                    rule: Rule::FoldEnd,
                    part: f.part.clone(),
                    at_mm: pt(end),
                    message: format!(
                        "fold {i} ends inside the sheet, not on its edge or another fold"
                    ),
                });
            }
        }
    }
    if let Some((w, h)) = stock_mm {
        let bb = sheet.page();
        let fits = |a: f64, b: f64| a <= w + 1e-9 && b <= h + 1e-9;
        if !fits(bb.width(), bb.height()) && !fits(bb.height(), bb.width()) {
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::Stock,
                part: root.clone(),
                at_mm: (bb.x1, bb.y1),
                message: format!(
                    "the sheet is {:.1} × {:.1} mm; it does not fit the {w} × {h} mm stock",
                    bb.width(),
                    bb.height()
                ),
            });
        }
    }
    out
}

/// Every check for a sheet under a profile, and the cut plan when it can
/// be made (a plan that cannot, such as a hole smaller than the kerf, is
/// itself an error finding).
#[must_use]
pub fn check_all(
    sheet: &Sheet,
    profile: &Profile,
    stock_mm: Option<(f64, f64)>,
) -> (Option<super::Plan>, Vec<Finding>) {
    // The checks and the plan read the same sheet and nothing of each
    // other: one on each core.
    let (mut findings, plan) = rayon::join(
        || check(sheet, profile, stock_mm),
        || super::plan(sheet, profile),
    );
    match plan {
        Ok(plan) => {
            findings.extend(check_plan(&plan, profile));
            (Some(plan), findings)
        }
        Err(e) => {
            findings.push(Finding {
                severity: Severity::Error,
                rule: Rule::Kerf,
                part: e.part,
                at_mm: (0.0, 0.0),
                message: e.message,
            });
            (None, findings)
        }
    }
}

/// Checks a cut plan: every cut contour that should close does (holding
/// tabs and perforations are open on purpose).
#[must_use]
pub fn check_plan(plan: &super::Plan, profile: &Profile) -> Vec<Finding> {
    let mut out = Vec::new();
    for it in &plan.items {
        // An outline with holding tabs is cut open on purpose.
        let must_close =
            it.what.frees_material() && !(it.what == What::Outline && profile.tabs > 0);
        if must_close && !it.path.closed && it.path.start().distance(it.path.end()) > 1e-6 {
            let p = it.path.start();
            out.push(Finding {
                severity: Severity::Error,
                rule: Rule::OpenContour,
                part: it.part.clone(),
                at_mm: (p.x, p.y),
                message: format!(
                    "the {} does not close: its ends are {:.3} mm apart",
                    it.what,
                    it.path.start().distance(it.path.end())
                ),
            });
        }
    }
    out
}

fn min_distance(a: &Contour, b: &Contour) -> f64 {
    let pa = a.flatten(0.01);
    let pb = b.flatten(0.01);
    let mut best = f64::INFINITY;
    for p in &pa {
        for k in 0..pb.len() {
            best = best.min(point_segment_distance(*p, pb[k], pb[(k + 1) % pb.len()]));
        }
    }
    best
}

fn nearest_part(sheet: &Sheet, p: Point) -> String {
    let mut best = (f64::INFINITY, String::new());
    for f in &sheet.faces {
        let pts = f.outline.flatten(0.05);
        for k in 0..pts.len() {
            let d = point_segment_distance(p, pts[k], pts[(k + 1) % pts.len()]);
            if d < best.0 {
                best = (d, f.part.clone());
            }
        }
    }
    best.1
}

/// The sheet's checks plus the folded device's: the mechanics findings
/// (frame, posts, clamps) and the assembly findings of the build.
#[must_use]
pub fn check_design(
    built: &crate::build::Built,
    profile: &Profile,
    stock_mm: Option<(f64, f64)>,
) -> Vec<Finding> {
    let mut out = check(&built.sheet, profile, stock_mm);
    out.extend(device_findings(built, profile));
    out
}

/// [`check_all`] plus the folded device's findings (see [`check_design`]).
#[must_use]
pub fn check_built(
    built: &crate::build::Built,
    profile: &Profile,
    stock_mm: Option<(f64, f64)>,
) -> (Option<super::Plan>, Vec<Finding>) {
    let (plan, mut findings) = check_all(&built.sheet, profile, stock_mm);
    findings.extend(device_findings(built, profile));
    (plan, findings)
}

fn device_findings(built: &crate::build::Built, profile: &Profile) -> Vec<Finding> {
    let mut out = built.mechanics.findings.clone();
    out.extend(built.assembly.iter().cloned());
    out.extend(built.circuit_findings.iter().cloned());
    // Pads that meet must meet over enough copper for this way of making
    // them (tape cut by hand or by the machine).
    for c in &built.circuit.contacts {
        if c.meets_in.is_some() && c.overlap_mm2 < profile.pad_overlap_min_mm2 {
            out.push(Finding {
                severity: crate::finding::Severity::Error,
                rule: crate::finding::Rule::PadOverlap,
                part: c.pads[0].rsplit_once('.').map_or("", |p| p.0).to_string(),
                at_mm: c.at_mm,
                message: format!(
                    "pads {} and {} of switch {} meet over {:.1} mm², less than the {} profile's {:.1} mm²",
                    c.pads[0], c.pads[1], c.switch, c.overlap_mm2, profile.name, profile.pad_overlap_min_mm2
                ),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests;
