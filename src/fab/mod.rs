//! Fabrication passes: from a sheet (the net) to a cut plan for one
//! machine profile. Kerf compensation, fold rendering (lines, scores or
//! perforations), engrave hatching, holding tabs, then the cut order and
//! the job statistics. The exporters draw the plan; nothing flows back.

pub mod drc;
pub mod kerf;
pub mod order;
pub mod profile;

use crate::geom::{Contour, Vertex};
use crate::sheet::{EdgeKind, Label, Layer, Sheet};
use kurbo::Point;
pub use profile::{FoldStyle, Profile};
use serde::Serialize;

/// What the tool does along a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Op {
    /// Cut through.
    Cut,
    /// Partial cut or crease line.
    Score,
    /// Surface mark.
    Engrave,
    /// Not made (information).
    Info,
}

/// A tool path: vertices with bulges (arcs), closed or open. For an open
/// path the last vertex's bulge is unused.
#[derive(Clone, Debug, PartialEq)]
pub struct FabPath {
    /// Vertices, mm.
    pub vertices: Vec<Vertex>,
    /// Whether the last vertex joins the first.
    pub closed: bool,
}

impl FabPath {
    /// A closed path from a contour.
    pub fn closed(c: Contour) -> FabPath {
        FabPath {
            vertices: c.vertices,
            closed: true,
        }
    }

    /// An open straight path.
    pub fn line(a: Point, b: Point) -> FabPath {
        FabPath {
            vertices: vec![Vertex { p: a, bulge: 0.0 }, Vertex { p: b, bulge: 0.0 }],
            closed: false,
        }
    }

    /// Whether it is one open straight segment (a LINE in DXF).
    pub fn is_straight_line(&self) -> bool {
        !self.closed && self.vertices.len() == 2 && self.vertices[0].bulge == 0.0
    }

    /// Where the tool enters.
    pub fn start(&self) -> Point {
        self.vertices[0].p
    }

    /// Where the tool leaves.
    pub fn end(&self) -> Point {
        if self.closed {
            self.vertices[0].p
        } else {
            self.vertices[self.vertices.len() - 1].p
        }
    }

    /// Length, mm (exact for arcs).
    pub fn length_mm(&self) -> f64 {
        let n = self.vertices.len();
        let segs = if self.closed { n } else { n.saturating_sub(1) };
        (0..segs)
            .map(|i| {
                crate::geom::Segment {
                    a: self.vertices[i].p,
                    b: self.vertices[(i + 1) % n].p,
                    bulge: self.vertices[i].bulge,
                }
                .length_mm()
            })
            .sum()
    }

    /// The same path run the other way.
    pub fn reversed(&self) -> FabPath {
        if self.closed {
            return FabPath::closed(
                Contour {
                    vertices: self.vertices.clone(),
                }
                .reversed(),
            );
        }
        let n = self.vertices.len();
        let mut v: Vec<Vertex> = Vec::with_capacity(n);
        for i in (0..n).rev() {
            let bulge = if i > 0 {
                -self.vertices[i - 1].bulge
            } else {
                0.0
            };
            v.push(Vertex {
                p: self.vertices[i].p,
                bulge,
            });
        }
        FabPath {
            vertices: v,
            closed: false,
        }
    }

    /// A closed path started at vertex `k`.
    pub fn rotated(&self, k: usize) -> FabPath {
        let mut v = self.vertices.clone();
        v.rotate_left(k);
        FabPath {
            vertices: v,
            closed: self.closed,
        }
    }
}

/// One path of the plan.
#[derive(Clone, Debug)]
pub struct Item {
    /// Layer it is drawn on.
    pub layer: Layer,
    /// What the tool does.
    pub op: Op,
    /// The path.
    pub path: FabPath,
    /// Part it belongs to.
    pub part: String,
    /// What it is: `outline`, `opening`, `hole:<name>`, `fold`,
    /// `perforation`, `mark:<name>`, `hatch`, `tab-gap`.
    pub what: String,
    /// Fold angle for fold lines and perforations, degrees.
    pub fold_deg: Option<f64>,
}

/// Job statistics of a plan.
#[derive(Clone, Debug, Default, Serialize)]
pub struct JobStats {
    /// Profile used.
    pub profile: String,
    /// Length cut through, mm.
    pub cut_length_mm: f64,
    /// Length scored, mm.
    pub score_length_mm: f64,
    /// Length engraved, mm.
    pub engrave_length_mm: f64,
    /// Tool-up travel in the planned order, mm.
    pub travel_length_mm: f64,
    /// Tool-up travel of a plain nearest-neighbour order, mm (baseline).
    pub travel_greedy_mm: f64,
    /// Tool-down events for cuts through.
    pub pierces: usize,
    /// Closed cut contours.
    pub closed_contours: usize,
    /// Estimated job time, s.
    pub job_time_s: f64,
}

/// The cut plan: paths in the order the tool runs them.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Paths, grouped by layer in document order, each group in cut order.
    pub items: Vec<Item>,
    /// Text (not cut).
    pub labels: Vec<Label>,
    /// Statistics.
    pub stats: JobStats,
}

/// A fabrication problem that stops the plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{part}: {message}")]
pub struct FabError {
    /// Part (component instance).
    pub part: String,
    /// What is wrong, with numbers.
    pub message: String,
}

/// Dashes along a - b: `margin` uncut at both ends; valleys are even
/// dashes, mountains alternate long and short dashes so they read apart.
pub fn perforation(a: Point, b: Point, profile: &Profile, mountain: bool) -> Vec<(Point, Point)> {
    let len = a.distance(b);
    let m = profile.perforation_margin_mm;
    let avail = len - 2.0 * m;
    if avail <= 0.0 {
        return Vec::new();
    }
    let (c, g) = (profile.perforation_cut_mm, profile.perforation_gap_mm);
    let pattern: Vec<f64> = if mountain { vec![c, c / 3.0] } else { vec![c] };
    // Count whole dashes that fit, then centre them.
    let mut dashes = Vec::new();
    let mut used = 0.0;
    let mut k = 0;
    loop {
        let d = pattern[k % pattern.len()];
        let need = if dashes.is_empty() { d } else { g + d };
        if used + need > avail + 1e-9 {
            break;
        }
        dashes.push(d);
        used += need;
        k += 1;
    }
    if dashes.is_empty() {
        // Shorter than one dash: one cut over the available length.
        dashes.push(avail);
        used = avail;
    }
    let dir = (b - a) / len;
    let mut s = m + (avail - used) / 2.0;
    let snap = |p: Point| Point::new(crate::geom::snap(p.x), crate::geom::snap(p.y));
    let mut out = Vec::new();
    for d in dashes {
        out.push((snap(a + dir * s), snap(a + dir * (s + d))));
        s += d + g;
    }
    out
}

/// Straight hatch lines inside a closed zone, `spacing` apart at 45°
/// (lyon's hatcher), snapped to 1 µm.
pub fn hatch(zone: &Contour, spacing: f64) -> Vec<(Point, Point)> {
    use lyon_algorithms::hatching::{
        HatchSegment, Hatcher, HatchingOptions, RegularHatchingPattern,
    };
    use lyon_algorithms::path::{math::point, Path};
    let pts = zone.flatten(0.01);
    if pts.len() < 3 {
        return Vec::new();
    }
    let mut b = Path::builder();
    b.begin(point(pts[0].x as f32, pts[0].y as f32));
    for p in &pts[1..] {
        b.line_to(point(p.x as f32, p.y as f32));
    }
    b.end(true);
    let path = b.build();
    let mut out = Vec::new();
    let opts = HatchingOptions::DEFAULT.with_angle(lyon_algorithms::geom::Angle::degrees(45.0));
    let r = |v: f32| (v as f64 * 1000.0).round() / 1000.0;
    Hatcher::new().hatch_path(
        path.iter(),
        &opts,
        &mut RegularHatchingPattern {
            interval: spacing as f32,
            callback: &mut |s: &HatchSegment| {
                out.push((
                    Point::new(r(s.a.position.x), r(s.a.position.y)),
                    Point::new(r(s.b.position.x), r(s.b.position.y)),
                ));
            },
        },
    );
    out
}

/// Splits a closed outline into open pieces with `n` gaps of `w` mm at the
/// middle of its `n` longest straight segments (holding tabs).
fn with_tabs(c: &Contour, n: usize, w: f64) -> Vec<FabPath> {
    let segs: Vec<crate::geom::Segment> = c.segments().collect();
    let mut idx: Vec<usize> = (0..segs.len())
        .filter(|&i| segs[i].is_line() && segs[i].length_mm() > 3.0 * w)
        .collect();
    idx.sort_by(|&a, &b| {
        segs[b]
            .length_mm()
            .total_cmp(&segs[a].length_mm())
            .then(a.cmp(&b))
    });
    idx.truncate(n);
    idx.sort();
    if idx.is_empty() {
        return vec![FabPath::closed(c.clone())];
    }
    // Walk the contour from just after the first gap.
    let mut pieces = Vec::new();
    let m = segs.len();
    let gap_points = |i: usize| {
        let s = &segs[i];
        let dir = (s.b - s.a).normalize();
        let mid = s.a.midpoint(s.b);
        (mid - dir * (w / 2.0), mid + dir * (w / 2.0))
    };
    for (k, &g) in idx.iter().enumerate() {
        let next = idx[(k + 1) % idx.len()];
        let (_, start) = gap_points(g);
        let (stop, _) = gap_points(next);
        let mut v = vec![Vertex {
            p: start,
            bulge: 0.0,
        }];
        let mut i = (g + 1) % m;
        while i != next {
            v.push(Vertex {
                p: segs[i].a,
                bulge: segs[i].bulge,
            });
            i = (i + 1) % m;
        }
        v.push(Vertex {
            p: segs[next].a,
            bulge: 0.0,
        });
        v.push(Vertex {
            p: stop,
            bulge: 0.0,
        });
        pieces.push(FabPath {
            vertices: v,
            closed: false,
        });
    }
    pieces
}

/// Builds the cut plan of a sheet under a profile.
pub fn plan(sheet: &Sheet, profile: &Profile) -> Result<Plan, FabError> {
    plan_many(&[sheet], profile)
}

/// The plan for `profile`, or, when that one cannot be made (a hole smaller
/// than the kerf), the plain profile's plan, which always can: with no kerf
/// and no tabs every contour is used as drawn.
pub fn plan_or_plain(sheet: &Sheet, profile: &Profile) -> Plan {
    plan(sheet, profile)
        .or_else(|_| plan(sheet, &Profile::default()))
        .unwrap_or_else(|_| Plan {
            items: Vec::new(),
            labels: sheet.labels.clone(),
            stats: JobStats::default(),
        })
}

/// Builds one plan for several sheets already placed on one stock sheet.
pub fn plan_many(sheets: &[&Sheet], profile: &Profile) -> Result<Plan, FabError> {
    let half = profile.kerf_mm / 2.0;
    let mut items: Vec<Item> = Vec::new();
    let mut labels = Vec::new();
    for sheet in sheets {
        let loops = sheet.boundary_loops();
        for c in &loops {
            // Boundary loops run with the material on their left.
            let what = if c.is_ccw() { "outline" } else { "opening" };
            let layer = if c.is_ccw() {
                Layer::CutOuter
            } else {
                Layer::CutInner
            };
            let part = sheet
                .faces
                .first()
                .map(|f| f.part.clone())
                .unwrap_or_default();
            let moved = kerf::offset_right(c, half).map_err(|e| FabError {
                part: part.clone(),
                message: format!(
                    "the {what} cannot take a kerf of {} mm: {e:?}",
                    profile.kerf_mm
                ),
            })?;
            let paths = if layer == Layer::CutOuter && profile.tabs > 0 {
                with_tabs(&moved, profile.tabs as usize, profile.tab_mm)
            } else {
                vec![FabPath::closed(moved)]
            };
            for path in paths {
                items.push(Item {
                    layer,
                    op: Op::Cut,
                    path,
                    part: part.clone(),
                    what: what.into(),
                    fold_deg: None,
                });
            }
        }
        for h in &sheet.holes {
            // Holes are stored counter-clockwise; the material is outside,
            // so run them clockwise and move right, into the hole.
            let moved = kerf::offset_right(&h.contour.reversed(), half).map_err(|e| FabError {
                part: h.part.clone(),
                message: match e {
                    kerf::OffsetError::Collapses { radius_mm } => format!(
                        "hole `{}` ({:.2} mm across) is too small for a kerf of {} mm",
                        h.name,
                        2.0 * radius_mm,
                        profile.kerf_mm
                    ),
                    kerf::OffsetError::Vanished => {
                        format!("hole `{}` vanishes under the kerf", h.name)
                    }
                },
            })?;
            items.push(Item {
                layer: Layer::CutInner,
                op: Op::Cut,
                path: FabPath::closed(moved),
                part: h.part.clone(),
                what: format!("hole:{}", h.name),
                fold_deg: None,
            });
        }
        let edges = sheet.classify_edges();
        for (i, fold) in sheet.folds.iter().enumerate() {
            if !edges.iter().any(|e| e.2 == EdgeKind::Fold(i)) {
                continue;
            }
            let layer = fold.layer();
            let mountain = layer == Layer::FoldMountain;
            match profile.style(fold.angle_deg) {
                FoldStyle::Line | FoldStyle::Score => items.push(Item {
                    layer,
                    op: if profile.style(fold.angle_deg) == FoldStyle::Score {
                        Op::Score
                    } else {
                        Op::Info
                    },
                    path: FabPath::line(fold.a, fold.b),
                    part: fold.part.clone(),
                    what: "fold".into(),
                    fold_deg: Some(fold.angle_deg),
                }),
                FoldStyle::Perforate => {
                    for (a, b) in perforation(fold.a, fold.b, profile, mountain) {
                        items.push(Item {
                            layer,
                            op: Op::Cut,
                            path: FabPath::line(a, b),
                            part: fold.part.clone(),
                            what: "perforation".into(),
                            fold_deg: Some(fold.angle_deg),
                        });
                    }
                }
            }
        }
        for m in &sheet.marks {
            items.push(Item {
                layer: Layer::Engrave,
                op: Op::Engrave,
                path: FabPath::closed(m.contour.clone()),
                part: m.part.clone(),
                what: format!("mark:{}", m.name),
                fold_deg: None,
            });
            if profile.hatch_mm > 0.0 {
                for (a, b) in hatch(&m.contour, profile.hatch_mm) {
                    items.push(Item {
                        layer: Layer::Engrave,
                        op: Op::Engrave,
                        path: FabPath::line(a, b),
                        part: m.part.clone(),
                        what: "hatch".into(),
                        fold_deg: None,
                    });
                }
            }
        }
        labels.extend(sheet.labels.iter().cloned());
    }
    let start = sheets
        .iter()
        .map(|s| s.bounding_box())
        .reduce(|a, b| a.union(b))
        .map_or(Point::ZERO, |r| Point::new(r.x0, r.y0));
    let (items, travel, greedy) = order::order(items, start);
    let mut stats = JobStats {
        profile: profile.name.clone(),
        travel_length_mm: travel,
        travel_greedy_mm: greedy,
        ..JobStats::default()
    };
    let mut time = travel / profile.travel_mm_per_s;
    for it in &items {
        let l = it.path.length_mm();
        match it.op {
            Op::Cut => {
                stats.cut_length_mm += l;
                stats.pierces += 1;
                if it.path.closed {
                    stats.closed_contours += 1;
                }
                time += l / profile.cut_mm_per_s + profile.pierce_s;
            }
            Op::Score => {
                stats.score_length_mm += l;
                time += l / profile.score_mm_per_s + profile.pierce_s;
            }
            Op::Engrave => {
                stats.engrave_length_mm += l;
                time += l / profile.engrave_mm_per_s + profile.pierce_s;
            }
            Op::Info => {}
        }
    }
    stats.job_time_s = time;
    Ok(Plan {
        items,
        labels,
        stats,
    })
}
