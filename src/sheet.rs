//! The flat sheet: a net of faces joined by folds, plus holes, engrave marks
//! and labels. Built by [`crate::compose::Assembly::build`]; read by the
//! fabrication passes and the exporters.
//!
//! Every edge of every face is either shared with exactly one other face
//! (a fold, or a flat join) or lies on the sheet boundary and is cut. The
//! boundary is chained from the unshared edges, so no segment is ever cut
//! twice.

pub mod conductor;

use crate::geom::{point_key, Contour, Segment};
use kurbo::Point;
use std::collections::BTreeMap;

/// An operation layer, in both SVG and DXF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Layer {
    /// Holes and slots: cut first.
    CutInner,
    /// The sheet's outline: cut last, so the part stays in place while inner
    /// cuts run.
    CutOuter,
    /// Mountain folds (fold angle < 0).
    FoldMountain,
    /// Valley folds (fold angle > 0).
    FoldValley,
    /// Marks the user must see on the part: glue zones, labels.
    Engrave,
    /// Where copper tape and conductive yarn go: pads and routes. Never
    /// cut; the profile engraves it, draws it with a pen or leaves it out.
    Conductor,
    /// Information only, never cut.
    Annotate,
}

impl Layer {
    /// All layers in document order.
    pub const ALL: [Layer; 7] = [
        Layer::CutInner,
        Layer::CutOuter,
        Layer::FoldMountain,
        Layer::FoldValley,
        Layer::Engrave,
        Layer::Conductor,
        Layer::Annotate,
    ];

    /// Layer name as it appears in SVG and DXF.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Layer::CutInner => "CUT_INNER",
            Layer::CutOuter => "CUT_OUTER",
            Layer::FoldMountain => "FOLD_MOUNTAIN",
            Layer::FoldValley => "FOLD_VALLEY",
            Layer::Engrave => "ENGRAVE",
            Layer::Conductor => "CONDUCTOR",
            Layer::Annotate => "ANNOTATE",
        }
    }

    /// Laser preset colour, `#RRGGBB`.
    #[must_use]
    pub fn rgb(self) -> &'static str {
        match self {
            Layer::CutOuter => "#FF0000",
            Layer::CutInner => "#FF00FF",
            Layer::FoldValley => "#0000FF",
            Layer::FoldMountain => "#00FF00",
            Layer::Engrave => "#000000",
            Layer::Conductor => "#FF8000",
            Layer::Annotate => "#FFFF00",
        }
    }

    /// AutoCAD colour index matching [`Layer::rgb`].
    #[must_use]
    pub fn aci(self) -> u8 {
        match self {
            Layer::CutOuter => 1,
            Layer::CutInner => 6,
            Layer::FoldValley => 5,
            Layer::FoldMountain => 3,
            Layer::Engrave => 7,
            Layer::Conductor => 30,
            Layer::Annotate => 2,
        }
    }
}

/// What a face does in the device, for the faces the build must find
/// (the beam and its clamps). Components mark them; nothing looks faces up
/// by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceRole {
    /// The bistable beam strip.
    Beam,
    /// The tab that clamps the beam's root end (its fold with the beam is
    /// the root clamp line).
    BeamRootTab,
    /// The wall the beam's far end is clamped to.
    FarClampWall,
}

/// Margin around the sheet on the page, mm.
pub const PAGE_MARGIN_MM: f64 = 5.0;

/// Width of one character of label text, as a fraction of its height
/// (generous for the sans-serif fonts cutters and viewers use).
pub const CHAR_WIDTH_EM: f64 = 0.6;

/// Rough extent of a label, mm.
#[must_use]
pub fn label_box(l: &Label) -> kurbo::Rect {
    let w = l.text.chars().count() as f64 * l.height_mm * CHAR_WIDTH_EM;
    kurbo::Rect::new(
        l.at.x,
        l.at.y - 0.3 * l.height_mm,
        l.at.x + w,
        l.at.y + l.height_mm,
    )
}

/// A rigid plate of the net.
#[derive(Clone, Debug)]
pub struct Face {
    /// Instance name of the part the face belongs to (e.g. `contact_right`).
    pub part: String,
    /// Face name within its part (e.g. `post`).
    pub name: String,
    /// Outline, counter-clockwise, mm.
    pub outline: Contour,
    /// Its role in the device, if the build needs to find it.
    pub role: Option<FaceRole>,
}

/// A fold between two faces.
#[derive(Clone, Debug)]
pub struct Fold {
    /// Fold line start, mm.
    pub a: Point,
    /// Fold line end, mm.
    pub b: Point,
    /// Fold angle in the assembled state, degrees: valley positive,
    /// mountain negative.
    pub angle_deg: f64,
    /// The two faces it joins (indices into [`Sheet::faces`]).
    pub faces: [usize; 2],
    /// Part that declared the fold (a join between parts names the child).
    pub part: String,
}

impl Fold {
    /// The crease's layer, the one source every exporter (SVG, DXF, FOLD)
    /// takes its assignment from: mountain below 0°, valley otherwise. A
    /// 0° crease (a flexible connector that rests flat) is a valley that
    /// is not folded, never a flat `F` edge.
    #[must_use]
    pub fn layer(&self) -> Layer {
        if self.angle_deg < 0.0 {
            Layer::FoldMountain
        } else {
            Layer::FoldValley
        }
    }
}

/// A hole or slot cut inside one face.
#[derive(Clone, Debug)]
pub struct Hole {
    /// Part instance name.
    pub part: String,
    /// What the hole is for (e.g. `tie`, `pass`).
    pub name: String,
    /// Face the hole lies in.
    pub face: usize,
    /// Contour, mm.
    pub contour: Contour,
}

/// A closed mark on the ENGRAVE layer (conductive pad, glue zone).
#[derive(Clone, Debug)]
pub struct Mark {
    /// Part instance name.
    pub part: String,
    /// What the zone is (e.g. `pad`, `glue`).
    pub name: String,
    /// Contour, mm.
    pub contour: Contour,
}

/// A line of text.
#[derive(Clone, Debug)]
pub struct Label {
    /// The text.
    pub text: String,
    /// Baseline start, mm.
    pub at: Point,
    /// Cap height, mm.
    pub height_mm: f64,
    /// Engrave (on the part) or annotate (never cut).
    pub layer: Layer,
}

/// A point the assembly refers to by name, such as an actuator tie point.
#[derive(Clone, Debug)]
pub struct Site {
    /// `part.site`, e.g. `frame.centre`.
    pub name: String,
    /// Face it lies on.
    pub face: usize,
    /// Position in the flat sheet, mm.
    pub at: Point,
}

/// The flat net.
#[derive(Clone, Debug, Default)]
pub struct Sheet {
    /// Design name (output file stem).
    pub design: String,
    /// Faces; face 0 is the root of the fold tree.
    pub faces: Vec<Face>,
    /// Folds between faces.
    pub folds: Vec<Fold>,
    /// Pairs of faces joined flat (same plate split for bookkeeping).
    pub flat_joins: Vec<[usize; 2]>,
    /// Holes and slots.
    pub holes: Vec<Hole>,
    /// Engrave zones.
    pub marks: Vec<Mark>,
    /// Text.
    pub labels: Vec<Label>,
    /// Named points.
    pub sites: Vec<Site>,
    /// Copper pads, routes and the loads between them.
    pub conductors: conductor::Conductors,
}

/// Where an edge of a face stands in the net.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EdgeKind {
    /// On the sheet boundary: cut.
    Boundary,
    /// Shared with another face along the fold with this index.
    Fold(usize),
    /// Shared with another face without a fold.
    Flat,
}

impl Sheet {
    /// Bounding box of all faces, mm.
    #[must_use]
    pub fn bounding_box(&self) -> kurbo::Rect {
        let mut it = self.faces.iter().map(|f| f.outline.bounding_box());
        let first = it.next().unwrap_or(kurbo::Rect::ZERO);
        it.fold(first, |a, b| a.union(b))
    }

    /// The sheet's size as every output states it: the cut extent and its
    /// text (the annotation below it, wrapped to the cut extent's width),
    /// plus [`PAGE_MARGIN_MM`] all round, in whole hundredths of a mm. The
    /// SVG and DXF pages, the JSON report, the design-rule check's stock
    /// test and the build sheet all use this one rectangle.
    #[must_use]
    pub fn page(&self) -> kurbo::Rect {
        let mut r = self.bounding_box();
        for l in &self.labels {
            r = r.union(label_box(l));
        }
        let r = r.inflate(PAGE_MARGIN_MM, PAGE_MARGIN_MM);
        // Whole hundredths of a millimetre keep the page size stable.
        let q = |v: f64, up: bool| {
            let s = v * 100.0;
            (if up { s.ceil() } else { s.floor() }) / 100.0
        };
        kurbo::Rect::new(q(r.x0, false), q(r.y0, false), q(r.x1, true), q(r.y1, true))
    }

    /// Classifies every face edge, in face order then edge order.
    #[must_use]
    pub fn classify_edges(&self) -> Vec<(usize, Segment, EdgeKind)> {
        // Edge key: the ordered pair of end-point keys.
        type Key = ((i64, i64), (i64, i64));
        let mut seen: BTreeMap<Key, usize> = BTreeMap::new();
        for (fi, f) in self.faces.iter().enumerate() {
            for s in f.outline.segments() {
                seen.insert((point_key(s.a), point_key(s.b)), fi);
            }
        }
        let mut fold_of: BTreeMap<Key, usize> = BTreeMap::new();
        for (i, fold) in self.folds.iter().enumerate() {
            let (ka, kb) = (point_key(fold.a), point_key(fold.b));
            fold_of.insert((ka, kb), i);
            fold_of.insert((kb, ka), i);
        }
        let mut out = Vec::new();
        for (fi, f) in self.faces.iter().enumerate() {
            for s in f.outline.segments() {
                let (ka, kb) = (point_key(s.a), point_key(s.b));
                let kind = match seen.get(&(kb, ka)) {
                    Some(&other) if other != fi && s.is_line() => match fold_of.get(&(ka, kb)) {
                        Some(&i) => EdgeKind::Fold(i),
                        None => EdgeKind::Flat,
                    },
                    _ => EdgeKind::Boundary,
                };
                out.push((fi, s, kind));
            }
        }
        out
    }

    /// The cut boundary of the net chained into closed loops.
    ///
    /// Loops that run counter-clockwise are outlines of a connected piece;
    /// clockwise loops are openings enclosed by faces (cut as inner contours).
    #[must_use]
    pub fn boundary_loops(&self) -> Vec<Contour> {
        self.boundary_chains().into_iter().map(|(c, _)| c).collect()
    }

    /// Like [`Sheet::boundary_loops`], with whether each chain really closed
    /// (an open chain is a defect: edges that do not meet).
    #[must_use]
    pub fn boundary_chains(&self) -> Vec<(Contour, bool)> {
        let edges: Vec<Segment> = self
            .classify_edges()
            .into_iter()
            .filter(|e| e.2 == EdgeKind::Boundary)
            .map(|e| e.1)
            .collect();
        // Start-point key -> edge indices (a vertex can start two boundary
        // edges where two pieces touch at a corner; take them in order).
        let mut by_start: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
        for (i, e) in edges.iter().enumerate() {
            by_start.entry(point_key(e.a)).or_default().push(i);
        }
        let mut used = vec![false; edges.len()];
        let mut loops = Vec::new();
        for start in 0..edges.len() {
            if used[start] {
                continue;
            }
            let mut contour = Contour {
                vertices: Vec::new(),
            };
            let mut i = start;
            let first = edges[start].a;
            let closed = loop {
                used[i] = true;
                let e = edges[i];
                contour.vertices.push(crate::geom::Vertex {
                    p: e.a,
                    bulge: e.bulge,
                });
                let next = by_start
                    .get(&point_key(e.b))
                    .and_then(|v| v.iter().copied().find(|&j| !used[j]));
                match next {
                    Some(j) => i = j,
                    None => break point_key(e.b) == point_key(first),
                }
            };
            merge_collinear(&mut contour);
            loops.push((contour, closed));
        }
        loops
    }

    /// The sheet moved by a rigid transform (for placing copies on a panel).
    #[must_use]
    pub fn transformed(&self, t: kurbo::Affine) -> Sheet {
        let tc = |c: &Contour| {
            let mut c = c.transformed(t);
            for v in &mut c.vertices {
                v.p = Point::new(crate::geom::snap(v.p.x), crate::geom::snap(v.p.y));
            }
            c
        };
        let tp = |p: Point| {
            let q = t * p;
            Point::new(crate::geom::snap(q.x), crate::geom::snap(q.y))
        };
        let mut s = self.clone();
        for f in &mut s.faces {
            f.outline = tc(&f.outline);
        }
        for f in &mut s.folds {
            f.a = tp(f.a);
            f.b = tp(f.b);
        }
        for h in &mut s.holes {
            h.contour = tc(&h.contour);
        }
        for m in &mut s.marks {
            m.contour = tc(&m.contour);
        }
        for l in &mut s.labels {
            l.at = tp(l.at);
        }
        for x in &mut s.sites {
            x.at = tp(x.at);
        }
        s.conductors = s.conductors.moved(&tp);
        s
    }

    /// Film area of the sheet: faces less holes, mm².
    #[must_use]
    pub fn area_mm2(&self) -> f64 {
        self.faces.iter().map(|f| f.outline.area_mm2()).sum::<f64>()
            - self.holes.iter().map(|h| h.contour.area_mm2()).sum::<f64>()
    }

    /// Index of the face of part `part` that has `role`.
    #[must_use]
    pub fn face_with_role(&self, part: &str, role: FaceRole) -> Option<usize> {
        self.faces
            .iter()
            .position(|f| f.part == part && f.role == Some(role))
    }

    /// Index of face `name` of part `part`.
    #[must_use]
    pub fn face_index(&self, part: &str, name: &str) -> Option<usize> {
        self.faces
            .iter()
            .position(|f| f.part == part && f.name == name)
    }

    /// A named site.
    #[must_use]
    pub fn site(&self, name: &str) -> Option<&Site> {
        self.sites.iter().find(|s| s.name == name)
    }
}

/// Removes vertices between two collinear straight segments (left by
/// T-junction splits), so a straight cut is one segment in the output.
fn merge_collinear(c: &mut Contour) {
    let mut changed = true;
    while changed && c.vertices.len() > 3 {
        changed = false;
        let n = c.vertices.len();
        for i in 0..n {
            let prev = c.vertices[(i + n - 1) % n];
            let cur = c.vertices[i];
            let next = c.vertices[(i + 1) % n];
            if prev.bulge != 0.0 || cur.bulge != 0.0 {
                continue;
            }
            let d1 = cur.p - prev.p;
            let d2 = next.p - cur.p;
            if d1.cross(d2).abs() < 1e-9 * d1.hypot().max(1.0) * d2.hypot().max(1.0)
                && d1.dot(d2) > 0.0
            {
                c.vertices.remove(i);
                changed = true;
                break;
            }
        }
    }
}

/// Small sheets for the unit tests of the passes that read sheets.
#[cfg(test)]
pub(crate) mod test_util {
    use super::{Face, Sheet};
    use crate::geom::Contour;
    use kurbo::Point;

    /// A sheet named `design` of these faces and nothing else.
    pub fn sheet_of(design: &str, faces: Vec<Face>) -> Sheet {
        Sheet {
            design: design.into(),
            faces,
            ..Sheet::default()
        }
    }

    /// A face of part `p` with this outline.
    pub fn face(name: &str, outline: Contour) -> Face {
        Face {
            part: "p".into(),
            name: name.into(),
            outline,
            role: None,
        }
    }

    /// A face of part `p` through these points (x, y in mm).
    pub fn face_through(name: &str, pts: &[(f64, f64)]) -> Face {
        let pts: Vec<Point> = pts.iter().map(|&(x, y)| Point::new(x, y)).collect();
        face(name, Contour::polygon(&pts))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn templates() -> Vec<Sheet> {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/templates");
        let mut paths: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        paths.sort();
        paths
            .iter()
            .map(|p| {
                let src = crate::input::Source::from_file(p.to_str().unwrap()).unwrap();
                let d = crate::input::load(&src, &[]).unwrap();
                crate::build::build(&d).unwrap().sheet
            })
            .collect()
    }

    #[test]
    fn every_template_sheet_is_a_valid_net() {
        let sheets = templates();
        assert_eq!(sheets.len(), 7);
        for s in &sheets {
            let name = &s.design;
            for f in &s.faces {
                assert!(
                    f.outline.is_ccw(),
                    "{name}: {}.{} is clockwise",
                    f.part,
                    f.name
                );
            }
            let edges = s.classify_edges();
            // Every fold is an edge of exactly its two faces.
            for (i, fold) in s.folds.iter().enumerate() {
                let on: Vec<usize> = edges
                    .iter()
                    .filter(|e| e.2 == EdgeKind::Fold(i))
                    .map(|e| e.0)
                    .collect();
                let mut want = fold.faces.to_vec();
                want.sort_unstable();
                let mut got = on.clone();
                got.sort_unstable();
                assert_eq!(got, want, "{name}: fold {i}");
            }
            // The cut boundary closes into loops, and there is one sheet.
            let chains = s.boundary_chains();
            assert!(chains.iter().all(|(_, closed)| *closed), "{name}");
            let outer = s.boundary_loops().iter().filter(|c| c.is_ccw()).count();
            assert_eq!(outer, 1, "{name}: one connected outline");
            assert!(s.area_mm2() > 0.0);
        }
    }

    #[test]
    fn moving_a_sheet_keeps_its_area_and_roles() {
        let s = &templates()[0];
        let t =
            s.transformed(kurbo::Affine::translate((100.0, -50.0)) * kurbo::Affine::rotate(1.0));
        assert!((t.area_mm2() - s.area_mm2()).abs() < 1e-3);
        assert_eq!(t.faces.len(), s.faces.len());
        for (a, b) in s.faces.iter().zip(&t.faces) {
            assert_eq!(a.role, b.role);
        }
        assert_eq!(
            s.face_with_role("frame", FaceRole::Beam),
            t.face_with_role("frame", FaceRole::Beam)
        );
    }
}
