//! Fabrication passes: from a sheet (the net) to a cut plan for one
//! machine profile. Kerf compensation, fold rendering (lines, scores or
//! perforations), engrave hatching, holding tabs, then the cut order and
//! the job statistics. The exporters draw the plan; nothing flows back.

pub mod drc;
pub mod kerf;
pub mod order;
mod path;
pub mod profile;

pub use crate::error::FabError;
use crate::geom::{Contour, Vertex};
use crate::sheet::{EdgeKind, Label, Layer, Sheet};
use kurbo::Point;
pub use path::FabPath;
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

/// What a path of the plan is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum What {
    /// A part's outer outline (counter-clockwise in the net).
    Outline,
    /// An opening in the sheet's outline (a clockwise boundary loop).
    Opening,
    /// A named hole of a part.
    Hole(String),
    /// A fold drawn as a line or scored.
    Fold,
    /// One dash of a perforated fold.
    Perforation,
    /// A named engrave zone's outline.
    Mark(String),
    /// A hatch line inside an engrave zone.
    Hatch,
    /// A copper pad (by name).
    Pad(String),
    /// A copper-tape or yarn route (by net).
    Route(String),
}

impl What {
    /// The feature's name when it has one (holes and marks).
    #[must_use]
    pub fn name(&self) -> Option<&str> {
        match self {
            What::Hole(n) | What::Mark(n) | What::Pad(n) | What::Route(n) => Some(n),
            _ => None,
        }
    }

    /// Whether the path must come out closed (a cut that frees material).
    #[must_use]
    pub fn frees_material(&self) -> bool {
        matches!(self, What::Outline | What::Opening | What::Hole(_))
    }
}

impl std::fmt::Display for What {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            What::Outline => f.write_str("outline"),
            What::Opening => f.write_str("opening"),
            What::Hole(n) => write!(f, "hole {n}"),
            What::Fold => f.write_str("fold"),
            What::Perforation => f.write_str("perforation"),
            What::Mark(n) => write!(f, "mark {n}"),
            What::Hatch => f.write_str("hatch"),
            What::Pad(n) => write!(f, "pad {n}"),
            What::Route(n) => write!(f, "route {n}"),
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
    /// What it is.
    pub what: What,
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
    /// Tool-up travel of the nearest-neighbour tour under the same
    /// precedence, before local search, mm (baseline).
    pub travel_greedy_mm: f64,
    /// Lower bound on the tool-up travel of any order, mm: a minimum
    /// spanning tree over the items' entry points and the start.
    pub travel_lower_bound_mm: f64,
    /// Items run after a closed cut contour that holds them (always 0).
    pub precedence_violations: usize,
    /// Tool-down events for cuts through.
    pub pierces: usize,
    /// Closed cut contours.
    pub closed_contours: usize,
    /// Estimated job time, s.
    pub job_time_s: f64,
}

impl JobStats {
    /// Adds another job's figures (a panel's sheets); the profile name is
    /// kept, or taken from `other` when empty.
    pub fn add(&mut self, other: &JobStats) {
        if self.profile.is_empty() {
            self.profile = other.profile.clone();
        }
        self.cut_length_mm += other.cut_length_mm;
        self.score_length_mm += other.score_length_mm;
        self.engrave_length_mm += other.engrave_length_mm;
        self.travel_length_mm += other.travel_length_mm;
        self.travel_greedy_mm += other.travel_greedy_mm;
        self.travel_lower_bound_mm += other.travel_lower_bound_mm;
        self.precedence_violations += other.precedence_violations;
        self.pierces += other.pierces;
        self.closed_contours += other.closed_contours;
        self.job_time_s += other.job_time_s;
    }
}

/// The cut plan: paths in the order the tool runs them.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Paths in the order the tool runs them: one tour over every part
    /// that keeps the cut precedence (see [`order`]), then the paths not
    /// made (folds drawn as lines) in [`LAYER_ORDER`].
    pub items: Vec<Item>,
    /// Text (not cut).
    pub labels: Vec<Label>,
    /// Statistics.
    pub stats: JobStats,
}

/// Dashes along a - b: `margin` uncut at both ends; valleys are even
/// dashes, mountains alternate long and short dashes so they read apart.
#[must_use]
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
#[must_use]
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
#[must_use]
pub fn plan_or_plain(sheet: &Sheet, profile: &Profile) -> Plan {
    plan(sheet, profile)
        .or_else(|_| plan(sheet, &Profile::default()))
        .unwrap_or_else(|_| Plan {
            items: Vec::new(),
            labels: sheet.labels.clone(),
            stats: JobStats::default(),
        })
}

/// Layers in document order: everything that marks the part (engrave,
/// folds) before anything that frees it, inner cuts before the outline,
/// information last. The cut plan lists items not made (folds drawn as
/// lines) in this order after its tour; the exporters draw one group per
/// layer in this order.
pub const LAYER_ORDER: [Layer; 7] = [
    Layer::Engrave,
    Layer::Conductor,
    Layer::FoldMountain,
    Layer::FoldValley,
    Layer::CutInner,
    Layer::CutOuter,
    Layer::Annotate,
];

/// The items of one sheet, its outlines cut as tab pieces, and its labels.
type SheetItems = (Vec<Item>, Vec<order::TabGroup>, Vec<Label>);

/// Builds one plan for several sheets already placed on one stock sheet.
pub fn plan_many(sheets: &[&Sheet], profile: &Profile) -> Result<Plan, FabError> {
    use rayon::prelude::*;
    // Sheets are independent: build their items on all cores, then join
    // them in sheet order (the result does not depend on the threads).
    let per_sheet: Vec<Result<SheetItems, FabError>> =
        sheets.par_iter().map(|s| sheet_items(s, profile)).collect();
    let mut items: Vec<Item> = Vec::new();
    let mut tabs: Vec<order::TabGroup> = Vec::new();
    let mut labels = Vec::new();
    for r in per_sheet {
        let (its, tbs, lbs) = r?;
        let base = items.len();
        tabs.extend(tbs.into_iter().map(|mut g| {
            for m in &mut g.members {
                *m += base;
            }
            g
        }));
        items.extend(its);
        labels.extend(lbs);
    }
    let start = sheets
        .iter()
        .map(|s| s.bounding_box())
        .reduce(|a, b| a.union(b))
        .map_or(Point::ZERO, |r| Point::new(r.x0, r.y0));
    let ordered = order::order(items, &tabs, start, profile.marks_first);
    let items = ordered.items;
    let travel = ordered.travel_mm;
    // Every field named: the lengths, counts and time are summed below.
    let mut stats = JobStats {
        profile: profile.name.clone(),
        cut_length_mm: 0.0,
        score_length_mm: 0.0,
        engrave_length_mm: 0.0,
        travel_length_mm: travel,
        travel_greedy_mm: ordered.greedy_mm,
        travel_lower_bound_mm: ordered.lower_bound_mm,
        precedence_violations: ordered.precedence_violations,
        pierces: 0,
        closed_contours: 0,
        job_time_s: 0.0,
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

/// The items of one sheet under a profile (see [`plan_many`]).
fn sheet_items(sheet: &Sheet, profile: &Profile) -> Result<SheetItems, FabError> {
    let half = profile.kerf_mm / 2.0;
    let mut items: Vec<Item> = Vec::new();
    let mut tabs: Vec<order::TabGroup> = Vec::new();
    let loops = sheet.boundary_loops();
    for c in &loops {
        // Boundary loops run with the material on their left.
        let what = if c.is_ccw() {
            What::Outline
        } else {
            What::Opening
        };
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
            vec![FabPath::closed(moved.clone())]
        };
        if paths.iter().any(|p| !p.closed) {
            // Pieces of one outline: the planner treats them as one contour.
            tabs.push(order::TabGroup {
                members: (items.len()..items.len() + paths.len()).collect(),
                contour: moved,
            });
        }
        for path in paths {
            items.push(Item {
                layer,
                op: Op::Cut,
                path,
                part: part.clone(),
                what: what.clone(),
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
            what: What::Hole(h.name.clone()),
            fold_deg: None,
        });
    }
    let edges = sheet.classify_edges();
    for (i, fold) in sheet.folds.iter().enumerate() {
        if !edges.iter().any(|e| e.2 == EdgeKind::Fold(i)) {
            continue;
        }
        // One rule for the layer, shared with every exporter.
        let layer = fold.layer();
        let mountain = layer == Layer::FoldMountain;
        let style = profile.style(fold.angle_deg);
        match style {
            FoldStyle::Line | FoldStyle::Score => items.push(Item {
                layer,
                op: if style == FoldStyle::Score {
                    Op::Score
                } else {
                    Op::Info
                },
                path: FabPath::line(fold.a, fold.b),
                part: fold.part.clone(),
                what: What::Fold,
                fold_deg: Some(fold.angle_deg),
            }),
            FoldStyle::Perforate => {
                for (a, b) in perforation(fold.a, fold.b, profile, mountain) {
                    items.push(Item {
                        layer,
                        op: Op::Cut,
                        path: FabPath::line(a, b),
                        part: fold.part.clone(),
                        what: What::Perforation,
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
            what: What::Mark(m.name.clone()),
            fold_deg: None,
        });
        if profile.hatch_mm > 0.0 {
            for (a, b) in hatch(&m.contour, profile.hatch_mm) {
                items.push(Item {
                    layer: Layer::Engrave,
                    op: Op::Engrave,
                    path: FabPath::line(a, b),
                    part: m.part.clone(),
                    what: What::Hatch,
                    fold_deg: None,
                });
            }
        }
    }
    items.extend(conductor_items(sheet, profile));
    Ok((items, tabs, sheet.labels.clone()))
}

/// The `CONDUCTOR` layer's paths: pads closed, routes open, engraved or
/// drawn as the profile says (none when it omits them).
fn conductor_items(sheet: &Sheet, profile: &Profile) -> Vec<Item> {
    let op = match profile.conductor {
        profile::ConductorMode::Engrave => Op::Engrave,
        profile::ConductorMode::Pen => Op::Info,
        profile::ConductorMode::Omit => return Vec::new(),
    };
    let item = |path: FabPath, part: &str, what: What| Item {
        layer: Layer::Conductor,
        op,
        path,
        part: part.to_string(),
        what,
        fold_deg: None,
    };
    let mut out = Vec::new();
    for p in &sheet.conductors.pads {
        for c in std::iter::once(&p.outline).chain(&p.cutouts) {
            out.push(item(
                FabPath::closed(c.clone()),
                &p.part,
                What::Pad(p.name.clone()),
            ));
        }
    }
    for r in &sheet.conductors.routes {
        let path = FabPath {
            vertices: r.points.iter().map(|&p| Vertex { p, bulge: 0.0 }).collect(),
            closed: false,
        };
        out.push(item(path, &r.part, What::Route(r.net.clone())));
    }
    out
}

#[cfg(test)]
mod tests;
