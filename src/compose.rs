//! Composition: parts join at named ports with a fold of a given angle, the
//! way a robot compiler composes components; the result is one flat net.
//!
//! A [`Part`] is built in its own frame. A [`Port`] is an edge of one of its
//! faces, oriented counter-clockwise along that face. Attaching a child part
//! moves it rigidly so that its port lies on the parent's port, running the
//! other way, centred on it (plus an offset along it), and records a fold
//! along the overlap of the two edges.

use crate::error::{BuildError, Overlap};
use crate::geom::{Contour, EPS_MM};
use crate::sheet::{Face, FaceRole, Fold, Hole, Label, Mark, Sheet, Site};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::relate::FloatPredicateOverlay;
use i_overlay::float::single::SingleFloatOverlay;
use kurbo::{Affine, Point, Vec2};

/// A named edge of a part's face where another part can attach.
#[derive(Clone, Debug)]
pub struct Port {
    /// Port name, e.g. `hinge`.
    pub name: String,
    /// Face index within the part.
    pub face: usize,
    /// Start of the edge (counter-clockwise along the face), mm.
    pub a: Point,
    /// End of the edge, mm.
    pub b: Point,
}

impl Port {
    /// Edge length, mm.
    #[must_use]
    pub fn length_mm(&self) -> f64 {
        self.a.distance(self.b)
    }
}

/// A fold inside one part, between two of its faces.
#[derive(Clone, Debug)]
pub struct PartFold {
    /// Face indices within the part.
    pub faces: [usize; 2],
    /// Fold line, mm.
    pub a: Point,
    /// Fold line end, mm.
    pub b: Point,
    /// Fold angle, degrees (valley positive).
    pub angle_deg: f64,
}

/// One component's geometry in its own frame, before placement.
#[derive(Clone, Debug, Default)]
pub struct Part {
    /// Face names and outlines (counter-clockwise).
    pub faces: Vec<(String, Contour)>,
    /// Folds between the part's own faces.
    pub folds: Vec<PartFold>,
    /// Holes: (name, face index, contour).
    pub holes: Vec<(String, usize, Contour)>,
    /// Engrave zones: (name, contour).
    pub marks: Vec<(String, Contour)>,
    /// Engraved text: (text, centre of its box, height mm). Centred so the
    /// text stays on its spot whatever way the part is turned (text itself
    /// is never rotated).
    pub labels: Vec<(String, Point, f64)>,
    /// Ports.
    pub ports: Vec<Port>,
    /// Named points: (name, face index, position).
    pub sites: Vec<(String, usize, Point)>,
    /// Roles of faces the build must find: (face index, role).
    pub roles: Vec<(usize, FaceRole)>,
    /// Copper pads and routes (face indices within the part).
    pub conductors: crate::sheet::conductor::Conductors,
}

impl Part {
    /// Adds a face and returns its index.
    pub fn face(&mut self, name: &str, outline: Contour) -> usize {
        // Not asserted: parameter values a component's checks let through
        // can still turn a face inside out, and the build reports that as
        // a parameter error (see `Part::inside_out_face`).
        self.faces.push((name.to_string(), outline));
        self.faces.len() - 1
    }

    /// The first face that is not counter-clockwise with a positive area
    /// (turned inside out or collapsed by its parameters), if any.
    #[must_use]
    pub fn inside_out_face(&self) -> Option<&str> {
        self.faces
            .iter()
            .find(|(_, c)| !c.is_ccw())
            .map(|(n, _)| n.as_str())
    }

    /// Marks face `face` with a role the build looks for.
    pub fn role(&mut self, face: usize, role: FaceRole) {
        self.roles.push((face, role));
    }

    /// Adds a port on face `face` from `a` to `b`.
    pub fn port(&mut self, name: &str, face: usize, a: Point, b: Point) {
        self.ports.push(Port {
            name: name.to_string(),
            face,
            a,
            b,
        });
    }

    /// Adds a fold between two faces of this part.
    pub fn fold(&mut self, faces: [usize; 2], a: Point, b: Point, angle_deg: f64) {
        self.folds.push(PartFold {
            faces,
            a,
            b,
            angle_deg,
        });
    }

    fn transformed(&self, t: Affine) -> Part {
        // Snap every moved point so rotation noise never reaches a file.
        let t = |p: Point| snap_point(t * p);
        let tc = |c: &Contour| {
            let mut c = c.clone();
            for v in &mut c.vertices {
                v.p = t(v.p);
            }
            c
        };
        Part {
            faces: self.faces.iter().map(|(n, c)| (n.clone(), tc(c))).collect(),
            folds: self
                .folds
                .iter()
                .map(|f| PartFold {
                    a: t(f.a),
                    b: t(f.b),
                    ..f.clone()
                })
                .collect(),
            holes: self
                .holes
                .iter()
                .map(|(n, f, c)| (n.clone(), *f, tc(c)))
                .collect(),
            marks: self.marks.iter().map(|(n, c)| (n.clone(), tc(c))).collect(),
            labels: self
                .labels
                .iter()
                .map(|(s, p, h)| (s.clone(), t(*p), *h))
                .collect(),
            roles: self.roles.clone(),
            ports: self
                .ports
                .iter()
                .map(|p| Port {
                    a: t(p.a),
                    b: t(p.b),
                    ..p.clone()
                })
                .collect(),
            sites: self
                .sites
                .iter()
                .map(|(n, f, p)| (n.clone(), *f, t(*p)))
                .collect(),
            conductors: self.conductors.moved(&t),
        }
    }
}

struct Placed {
    name: String,
    part: Part,
    /// Index of the part's first face in the sheet.
    first_face: usize,
}

/// A fold between two placed parts.
struct Join {
    parent_face: usize,
    child_face: usize,
    a: Point,
    b: Point,
    angle_deg: f64,
    child: String,
}

/// Parts placed so far and the folds that join them.
///
/// ```
/// use cutfold::compose::{Assembly, Part};
/// use cutfold::geom::Contour;
/// use kurbo::Point;
/// let mut plate = Part::default();
/// let f = plate.face("plate", Contour::rect(0.0, 0.0, 20.0, 10.0));
/// plate.port("top", f, Point::new(20.0, 10.0), Point::new(0.0, 10.0));
/// let mut flap = Part::default();
/// let g = flap.face("flap", Contour::rect(0.0, 0.0, 8.0, 5.0));
/// flap.port("hinge", g, Point::new(0.0, 0.0), Point::new(8.0, 0.0));
/// let mut asm = Assembly::new("plate", plate);
/// asm.attach("plate", "top", "flap", flap, "hinge", 90.0, 0.0).unwrap();
/// let sheet = asm.build("demo").unwrap();
/// assert_eq!(sheet.folds.len(), 1);
/// assert_eq!(sheet.boundary_loops().len(), 1);
/// ```
pub struct Assembly {
    placed: Vec<Placed>,
    joins: Vec<Join>,
    face_count: usize,
}

impl Assembly {
    /// Starts an assembly with its root part, left where it was built.
    #[must_use]
    pub fn new(name: &str, root: Part) -> Assembly {
        let n = root.faces.len();
        Assembly {
            placed: vec![Placed {
                name: name.to_string(),
                part: root,
                first_face: 0,
            }],
            joins: Vec::new(),
            face_count: n,
        }
    }

    /// Names of the parts placed so far.
    #[must_use]
    pub fn part_names(&self) -> Vec<&str> {
        self.placed.iter().map(|p| p.name.as_str()).collect()
    }

    fn find(&self, part: &str) -> Result<&Placed, BuildError> {
        self.placed
            .iter()
            .find(|p| p.name == part)
            .ok_or_else(|| BuildError::UnknownPart(part.to_string()))
    }

    /// The port `port` of the placed part `part`, in sheet coordinates.
    pub fn port(&self, part: &str, port: &str) -> Result<Port, BuildError> {
        let placed = self.find(part)?;
        placed
            .part
            .ports
            .iter()
            .find(|p| p.name == port)
            .cloned()
            .ok_or_else(|| BuildError::UnknownPort {
                part: part.to_string(),
                port: port.to_string(),
                known: placed.part.ports.iter().map(|p| p.name.clone()).collect(),
            })
    }

    /// Attaches `child` (named `name`) by its port `child_port` to the port
    /// `parent_port` of the placed part `parent`, with a fold of `angle_deg`
    /// (valley positive). `offset_mm` moves the child along the parent's port
    /// from its centred position.
    #[allow(clippy::too_many_arguments)]
    pub fn attach(
        &mut self,
        parent: &str,
        parent_port: &str,
        name: &str,
        child: Part,
        child_port: &str,
        angle_deg: f64,
        offset_mm: f64,
    ) -> Result<(), BuildError> {
        if self.placed.iter().any(|p| p.name == name) {
            return Err(BuildError::DuplicatePart(name.to_string()));
        }
        let pp = self.port(parent, parent_port)?;
        let parent_first = self.find(parent)?.first_face;
        let cp = child
            .ports
            .iter()
            .find(|p| p.name == child_port)
            .cloned()
            .ok_or_else(|| BuildError::UnknownPort {
                part: name.to_string(),
                port: child_port.to_string(),
                known: child.ports.iter().map(|p| p.name.clone()).collect(),
            })?;
        // Child edge must run against the parent edge: c->d along b->a.
        let parent_dir = pp.b - pp.a;
        let child_dir = cp.b - cp.a;
        let rot = (-parent_dir).atan2() - child_dir.atan2();
        let r = Affine::rotate(rot);
        let child_mid = r * cp.a.midpoint(cp.b);
        let along = parent_dir.normalize();
        let target = pp.a.midpoint(pp.b) + along * offset_mm;
        let t = Affine::translate(target - child_mid) * r;
        let placed = child.transformed(t);
        let cp = &placed.ports.iter().find(|p| p.name == child_port).unwrap();
        // The fold is the overlap of the two collinear edges.
        let len = parent_dir.hypot();
        let proj = |p: Point| (p - pp.a).dot(along);
        let (s0, s1) = {
            let (u, v) = (proj(cp.a), proj(cp.b));
            (u.min(v).max(0.0), u.max(v).min(len))
        };
        if s1 - s0 < EPS_MM {
            return Err(BuildError::PortsDoNotMeet {
                parent: format!("{parent}.{parent_port}"),
                child: format!("{name}.{child_port}"),
            });
        }
        let a = pp.a + along * s1;
        let b = pp.a + along * s0;
        self.joins.push(Join {
            parent_face: parent_first + pp.face,
            child_face: self.face_count + cp.face,
            // Oriented along the parent's edge.
            a: snap_point(b),
            b: snap_point(a),
            angle_deg,
            child: name.to_string(),
        });
        let n = placed.faces.len();
        self.placed.push(Placed {
            name: name.to_string(),
            part: placed,
            first_face: self.face_count,
        });
        self.face_count += n;
        Ok(())
    }

    /// Sites of every placed part in sheet coordinates (`part.site`).
    #[must_use]
    pub fn sites(&self) -> Vec<Site> {
        let mut out = Vec::new();
        for p in &self.placed {
            for (n, f, at) in &p.part.sites {
                out.push(Site {
                    name: format!("{}.{}", p.name, n),
                    face: p.first_face + f,
                    at: *at,
                });
            }
        }
        out
    }

    /// Adds a hole on the face that holds site `site` (used by parts that
    /// decorate others, like actuator anchors).
    pub fn add_hole_at_site(
        &mut self,
        name: &str,
        site: &str,
        contour_at: impl Fn(Point) -> Contour,
    ) -> Result<(), BuildError> {
        let s = self
            .sites()
            .into_iter()
            .find(|s| s.name == site)
            .ok_or_else(|| BuildError::UnknownSite(site.to_string()))?;
        let (pi, local_face) = self
            .placed
            .iter()
            .enumerate()
            .find_map(|(i, p)| {
                let n = p.part.faces.len();
                (s.face >= p.first_face && s.face < p.first_face + n)
                    .then_some((i, s.face - p.first_face))
            })
            .expect("site face belongs to a part");
        self.placed[pi]
            .part
            .holes
            .push((name.to_string(), local_face, contour_at(s.at)));
        Ok(())
    }

    /// Finishes the net: splits edges at T-junctions, checks that no two
    /// faces overlap and that every fold is an edge of both its faces.
    pub fn build(self, design: &str) -> Result<Sheet, BuildError> {
        let mut sheet = Sheet {
            design: design.to_string(),
            ..Sheet::default()
        };
        for p in &self.placed {
            for (i, (name, c)) in p.part.faces.iter().enumerate() {
                let role = p.part.roles.iter().find(|(f, _)| *f == i).map(|r| r.1);
                sheet.faces.push(Face {
                    part: p.name.clone(),
                    name: name.clone(),
                    outline: c.clone(),
                    role,
                });
            }
        }
        let mut folds: Vec<Fold> = Vec::new();
        for p in &self.placed {
            for f in &p.part.folds {
                folds.push(Fold {
                    a: snap_point(f.a),
                    b: snap_point(f.b),
                    angle_deg: f.angle_deg,
                    faces: [p.first_face + f.faces[0], p.first_face + f.faces[1]],
                    part: p.name.clone(),
                });
            }
        }
        for j in &self.joins {
            folds.push(Fold {
                a: j.a,
                b: j.b,
                angle_deg: j.angle_deg,
                faces: [j.parent_face, j.child_face],
                part: j.child.clone(),
            });
        }
        // Snap all vertices to the output grid so shared edges match exactly.
        for f in &mut sheet.faces {
            for v in &mut f.outline.vertices {
                v.p = snap_point(v.p);
            }
        }
        // T-junctions: fold end points split the edges they land on.
        for fold in &folds {
            for &fi in &fold.faces {
                sheet.faces[fi].outline.insert_on_edge(fold.a);
                sheet.faces[fi].outline.insert_on_edge(fold.b);
            }
        }
        check_overlaps(&sheet.faces)?;
        sheet.folds = folds;
        // Every fold must now be an edge of both faces.
        for (i, fold) in sheet.folds.iter().enumerate() {
            for &fi in &fold.faces {
                let has = sheet.faces[fi].outline.segments().any(|s| {
                    (s.a.distance(fold.a) < EPS_MM && s.b.distance(fold.b) < EPS_MM)
                        || (s.a.distance(fold.b) < EPS_MM && s.b.distance(fold.a) < EPS_MM)
                });
                if !has {
                    return Err(BuildError::FoldNotOnEdge {
                        part: fold.part.clone(),
                        face: format!("{}.{}", sheet.faces[fi].part, sheet.faces[fi].name),
                        index: i,
                    });
                }
            }
        }
        sheet.sites = self.sites();
        for p in &self.placed {
            for (name, f, c) in &p.part.holes {
                sheet.holes.push(Hole {
                    part: p.name.clone(),
                    name: name.clone(),
                    face: p.first_face + f,
                    contour: c.clone(),
                });
            }
            for (name, c) in &p.part.marks {
                sheet.marks.push(Mark {
                    part: p.name.clone(),
                    name: name.clone(),
                    contour: c.clone(),
                });
            }
            sheet
                .conductors
                .extend(p.part.conductors.placed(&p.name, p.first_face));
            for (text, centre, h) in &p.part.labels {
                let w = text.chars().count() as f64 * h * 0.6;
                sheet.labels.push(Label {
                    text: text.clone(),
                    at: snap_point(*centre - Vec2::new(w / 2.0, h / 2.0)),
                    height_mm: *h,
                    layer: crate::sheet::Layer::Engrave,
                });
            }
        }
        Ok(sheet)
    }
}

fn snap_point(p: Point) -> Point {
    Point::new(crate::geom::snap(p.x), crate::geom::snap(p.y))
}

/// Flattening tolerance for overlap tests, mm.
const OVERLAP_TOL_MM: f64 = 0.01;
/// Smallest overlap reported, mm² (below the flattening noise).
const MIN_OVERLAP_MM2: f64 = 0.01;

/// Fails with the names of the first two faces whose interiors overlap.
pub fn check_overlaps(faces: &[Face]) -> Result<(), BuildError> {
    match first_overlap(faces) {
        Some(o) => Err(BuildError::Overlap(o)),
        None => Ok(()),
    }
}

/// The first two faces (in face order) whose interiors overlap.
#[must_use]
pub fn first_overlap(faces: &[Face]) -> Option<Overlap> {
    let polys: Vec<Vec<[f64; 2]>> = faces
        .iter()
        .map(|f| {
            f.outline
                .flatten(OVERLAP_TOL_MM)
                .iter()
                .map(|p| [p.x, p.y])
                .collect()
        })
        .collect();
    let boxes: Vec<kurbo::Rect> = faces.iter().map(|f| f.outline.bounding_box()).collect();
    for i in 0..faces.len() {
        for j in (i + 1)..faces.len() {
            let bi = boxes[i].inset(-EPS_MM);
            if bi.intersect(boxes[j]).area() <= 0.0 {
                continue;
            }
            let mut rel = FloatPredicateOverlay::with_subj_and_clip(&polys[i], &polys[j]);
            if !rel.interiors_intersect() {
                continue;
            }
            let shapes = polys[i].overlay(&polys[j], OverlayRule::Intersect, FillRule::NonZero);
            let area: f64 = shapes
                .iter()
                .flat_map(|s| s.iter())
                .map(|c| {
                    let pts: Vec<Point> = c.iter().map(|p| Point::new(p[0], p[1])).collect();
                    Contour::polygon(&pts).signed_area_mm2()
                })
                .sum::<f64>()
                .abs();
            if area < MIN_OVERLAP_MM2 {
                continue;
            }
            let c = boxes[i].intersect(boxes[j]).center();
            return Some(Overlap {
                a: format!("{}.{}", faces[i].part, faces[i].name),
                b: format!("{}.{}", faces[j].part, faces[j].name),
                area_mm2: area,
                at_mm: (c.x, c.y),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests;
