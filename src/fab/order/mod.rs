//! Cut order: one tour over every part on the sheet that keeps the cut
//! precedence.
//!
//! **Precedence.** Every item inside a closed cut contour (holes,
//! perforations, scores, engraving, whole parts placed in a cut-out) runs
//! before that contour, across layers, so nothing is cut, scored or marked
//! after the piece that holds it has been freed. With the profile's
//! `marks_first`, all engraving and scoring runs before any cut. Items that
//! the tool does not make ([`Op::Info`]) are not part of the tour; they
//! follow it in layer order.
//!
//! **Tour.** The closed cut contours form a containment tree (each item's
//! parent is the smallest closed cut contour around it). The tour is built
//! level by level: the children of a contour (leaf items, and nested
//! contours with their own contents as blocks) are ordered by nearest
//! neighbour from the head (a grid of entry points, `grid`), then
//! improved by 2-opt and Or-opt moves drawn from neighbour lists (the
//! nearest units by R-tree), and each closed contour's entry vertex is
//! re-picked between its neighbours. A level runs from the head towards
//! the next unit of the level above, so a part's contents end near where
//! the tour goes next; the contour itself is entered at its vertex that
//! costs least between the last content item and that target. The parts
//! of a level are ordered inside in parallel (rayon), each from the outline
//! vertex of the part before it nearest to where it starts; the result does
//! not depend on the threads. Moves only
//! reorder units of one level, so precedence holds by construction (and is
//! counted again at the end). Closed contours enter and leave at the same
//! vertex; open paths may run either way. Paths are oriented once, at the
//! end: the search works on vertex indices, not copies.
//!
//! **Across parts.** A second tour over every path at once: nearest
//! neighbour where a path is a candidate once all that must run before it
//! has run; Or-opt and 2-opt over the joined tour, checking the precedence
//! pairs a move carries across each other (`global`); then kicks (two
//! stretches swapped, the moves around them, kept only if shorter; a fixed
//! seed). The two tours and the bound are built on the cores at once; the
//! per-part tour is kept unless the joined one is shorter, and then gets
//! the moves and kicks across parts too (they take only gains; one
//! oscillator: 567.4 to 546.9 mm). The joined nearest-neighbour tour,
//! before its moves, is the report's baseline (`greedy_mm`).
//!
//! **Containment.** An item is under a closed cut contour when any of its
//! probe points (its first segment's midpoint and every vertex) lies
//! inside: one point can sit exactly on the contour's edge. The contours
//! whose boxes meet the item's box are the candidates (an R-tree); each
//! item is placed on its own, on all cores.
//!
//! **Lower bound.** Any order's travel is at least the weight of a minimum
//! spanning tree over the items and the start point, with the distance
//! between two items the shortest move between their entry points. That
//! tree is exact: Kruskal's algorithm over the Delaunay triangulation of
//! the entry points (delaunator), which contains the Euclidean minimum
//! spanning tree, with an item's own points joined at no cost.

use super::{FabPath, Item, Op};
use crate::geom::Contour;
use kurbo::{BezPath, Point, Rect, Shape};
use rstar::primitives::GeomWithData;
use rstar::RTree;

/// A closed outline cut as several open pieces (holding tabs).
#[derive(Clone, Debug)]
pub struct TabGroup {
    /// Indices of the pieces in the item list.
    pub members: Vec<usize>,
    /// The closed contour the pieces make up, mm.
    pub contour: Contour,
}

/// The ordered items and the figures of the order.
#[derive(Clone, Debug)]
pub struct Ordered {
    /// Items in the order the tool runs them (entry vertex first, open
    /// paths in the direction they are run), then the items not made.
    pub items: Vec<Item>,
    /// Tool-up travel of the order, mm.
    pub travel_mm: f64,
    /// Tool-up travel of the nearest-neighbour tour before local search,
    /// mm (a baseline; never shorter than `travel_mm`).
    pub greedy_mm: f64,
    /// Minimum-spanning-tree lower bound on the travel of any order, mm.
    pub lower_bound_mm: f64,
    /// Items run after a closed cut contour that holds them (always 0).
    pub precedence_violations: usize,
}

/// Neighbours per unit in the local search.
const NEIGHBOURS: usize = 8;
/// Longest run an Or-opt move carries (a perforated fold's dashes).
const OR_RUN: usize = 8;
/// Improvement rounds per level at most.
const ROUNDS: usize = 4;
/// Smallest accepted gain, mm.
const GAIN_MM: f64 = 1e-9;

fn arr(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

/// One item of the tour: its candidate entry points.
struct Node {
    /// Closed: every vertex (entry and exit); open: start and end.
    pts: Vec<Point>,
    closed: bool,
    /// 0 marks (engrave, score) when they run first, else 1.
    phase: u8,
    /// Container holding it (not counting its own group).
    parent: Option<usize>,
    /// Container it is a member of (closed cut contours, tab pieces).
    member_of: Option<usize>,
    /// Every container that holds any of its probe points (for a member,
    /// its container's), sorted: the precedence check counts against each.
    holders: Vec<usize>,
}

/// A closed cut contour: its members (one closed item or the tab pieces).
struct Container {
    members: Vec<usize>,
    path: BezPath,
    area: f64,
    bbox: Rect,
    parent: Option<usize>,
    /// Leaf nodes directly inside (not members of any container).
    leaves: Vec<usize>,
    /// Containers directly inside.
    inner: Vec<usize>,
}

/// A unit of one level: a node with its current entry choice, or a block
/// (a container whose contents and members are ordered recursively).
#[derive(Clone, Copy, Debug)]
enum Unit {
    Node {
        node: usize,
        e: usize,
    },
    /// A block runs from one of its two ends to the other (either way):
    /// its work's two entry points farthest apart, roughly, so a tour of
    /// blocks knows that crossing a part moves the head.
    Block {
        cont: usize,
        ends: [Point; 2],
        e: usize,
    },
}

/// What a level's last unit moves on to: through one of `via` (the entry
/// vertices of the closed contour that follows, if any) to `to`.
struct End<'a> {
    via: &'a [Point],
    to: Option<Point>,
}

impl End<'_> {
    /// Cost from `p` to the end, mm.
    fn cost(&self, p: Point) -> f64 {
        let leg = |q: Point| self.to.map_or(0.0, |t| q.distance(t));
        if self.via.is_empty() {
            leg(p)
        } else {
            self.via
                .iter()
                .map(|&v| p.distance(v) + leg(v))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

mod bound;
mod global;
mod grid;
mod local_search;
mod precedence;
#[cfg(test)]
mod tests;
mod tour;

use tour::Planner;

/// A point strictly inside an item's path's first segment (its midpoint;
/// for a closed path that is on its own boundary and inside anything
/// around it).
fn probe(p: &FabPath) -> Point {
    let n = p.vertices.len();
    if n == 1 {
        return p.vertices[0].p;
    }
    let s = crate::geom::Segment {
        a: p.vertices[0].p,
        b: p.vertices[1 % n].p,
        bulge: p.vertices[0].bulge,
    };
    match s.arc_center_radius() {
        // The arc's midpoint: along the bisector of the chord.
        Some((c, r)) => {
            let m = s.a.midpoint(s.b);
            let d = m - c;
            let len = d.hypot();
            if len < 1e-12 {
                // Half circle: the point a quarter turn from a.
                let v = s.a - c;
                let rot = if s.bulge > 0.0 {
                    kurbo::Vec2::new(-v.y, v.x)
                } else {
                    kurbo::Vec2::new(v.y, -v.x)
                };
                return c + rot;
            }
            let side = if s.bulge.abs() > 1.0 { -1.0 } else { 1.0 };
            c + d * (side * r / len)
        }
        _ => s.a.midpoint(s.b),
    }
}

/// The points that place an item in the containment tree: [`probe`] and
/// every vertex. One point is not enough: a perforation's dash can have its
/// midpoint exactly on the outline's edge at a notch (inside or outside
/// depending on where the contour starts) while its ends lie on the part;
/// any point strictly inside a contour puts the item under it.
fn probes(p: &FabPath) -> Vec<Point> {
    let mut out = Vec::with_capacity(p.vertices.len() + 1);
    out.push(probe(p));
    out.extend(p.vertices.iter().map(|v| v.p));
    out
}

/// The box around `pts`, closed, for the R-tree of containers.
fn points_box(pts: &[Point]) -> Option<rstar::AABB<[f64; 2]>> {
    let first = pts.first()?;
    let (mut lo, mut hi) = (arr(*first), arr(*first));
    for p in &pts[1..] {
        lo = [lo[0].min(p.x), lo[1].min(p.y)];
        hi = [hi[0].max(p.x), hi[1].max(p.y)];
    }
    Some(rstar::AABB::from_corners(lo, hi))
}

/// Orders `items` into one tour from `start` that keeps the cut
/// precedence (see the module docs). `tabs` lists outlines cut as open
/// pieces. With `marks_first`, engraving and scoring run before any cut.
pub fn order(items: Vec<Item>, tabs: &[TabGroup], start: Point, marks_first: bool) -> Ordered {
    // Items the tool makes; the rest follow in layer order.
    let made: Vec<usize> = (0..items.len())
        .filter(|&i| items[i].op != Op::Info)
        .collect();
    let mut node_of = vec![usize::MAX; items.len()];
    let mut nodes: Vec<Node> = Vec::with_capacity(made.len());
    for &i in &made {
        node_of[i] = nodes.len();
        let it = &items[i];
        let pts = if it.path.closed {
            it.path.vertices.iter().map(|v| v.p).collect()
        } else {
            vec![it.path.start(), it.path.end()]
        };
        nodes.push(Node {
            pts,
            closed: it.path.closed,
            phase: if marks_first && matches!(it.op, Op::Engrave | Op::Score) {
                0
            } else {
                1
            },
            parent: None,
            member_of: None,
            holders: Vec::new(),
        });
    }
    // Containers: closed cuts and tab groups.
    let mut conts: Vec<Container> = Vec::new();
    let mut add = |members: Vec<usize>, c: &Contour, nodes: &mut Vec<Node>| {
        let path = c.to_bez_path();
        let id = conts.len();
        for &m in &members {
            nodes[m].member_of = Some(id);
        }
        conts.push(Container {
            members,
            area: path.area().abs(),
            bbox: path.bounding_box(),
            path,
            parent: None,
            leaves: Vec::new(),
            inner: Vec::new(),
        });
    };
    for &i in &made {
        let it = &items[i];
        if it.op == Op::Cut && it.path.closed {
            let c = Contour {
                vertices: it.path.vertices.clone(),
            };
            add(vec![node_of[i]], &c, &mut nodes);
        }
    }
    for g in tabs {
        let members: Vec<usize> = g
            .members
            .iter()
            .map(|&i| node_of[i])
            .filter(|&n| n != usize::MAX)
            .collect();
        if !members.is_empty() {
            add(members, &g.contour, &mut nodes);
        }
    }
    // Containment: the smallest container around any of each node's probe
    // points (for a member, around its container's, larger than it).
    type Bx = GeomWithData<rstar::primitives::Rectangle<[f64; 2]>, usize>;
    let boxes: Vec<Bx> = conts
        .iter()
        .enumerate()
        .map(|(k, c)| {
            Bx::new(
                rstar::primitives::Rectangle::from_corners(
                    [c.bbox.x0, c.bbox.y0],
                    [c.bbox.x1, c.bbox.y1],
                ),
                k,
            )
        })
        .collect();
    let ctree = RTree::bulk_load(boxes);
    // Every container strictly around any of `pts` (for a container `own`,
    // larger than it), sorted.
    let holders_of = |pts: &[Point], own: Option<usize>| -> Vec<usize> {
        let conts = &conts;
        let ctree = &ctree;
        let own_area = own.map(|o| (conts[o].area, o));
        // The candidates first (the boxes that meet the points' box, then
        // the cheap filters), then one point inside is enough: the winding
        // test is the costly part.
        let Some(env) = points_box(pts) else {
            return Vec::new();
        };
        let mut out: Vec<usize> = ctree
            .locate_in_envelope_intersecting(env)
            .map(|b| b.data)
            .filter(|&k| Some(k) != own)
            .filter(|&k| own_area.is_none_or(|(a, o)| (conts[k].area, k) > (a, o)))
            .collect();
        out.sort_unstable();
        out.dedup();
        out.retain(|&k| {
            let c = &conts[k];
            // The box test closed on every side, as the R-tree's.
            let b = c.bbox;
            pts.iter().any(|&p| {
                (b.x0..=b.x1).contains(&p.x) && (b.y0..=b.y1).contains(&p.y) && c.path.contains(p)
            })
        });
        out
    };
    let smallest = |hs: &[usize]| -> Option<usize> {
        hs.iter()
            .copied()
            .min_by(|&a, &b| conts[a].area.total_cmp(&conts[b].area).then(a.cmp(&b)))
    };
    // Each item on its own, on all cores.
    use rayon::prelude::*;
    let leaf_holders: Vec<Option<Vec<usize>>> = made
        .par_iter()
        .enumerate()
        .map(|(k, &i)| {
            nodes[k]
                .member_of
                .is_none()
                .then(|| holders_of(&probes(&items[i].path), None))
        })
        .collect();
    for (k, hs) in leaf_holders.into_iter().enumerate() {
        if let Some(hs) = hs {
            nodes[k].parent = smallest(&hs);
            nodes[k].holders = hs;
        }
    }
    let cont_holders: Vec<Vec<usize>> = (0..conts.len())
        .into_par_iter()
        .map(|k| {
            let pts: Vec<Point> = conts[k]
                .members
                .iter()
                .flat_map(|&m| probes(&items[made[m]].path))
                .collect();
            holders_of(&pts, Some(k))
        })
        .collect();
    let cont_parents: Vec<Option<usize>> = cont_holders.iter().map(|hs| smallest(hs)).collect();
    for (k, hs) in cont_holders.iter().enumerate() {
        for &m in &conts[k].members {
            nodes[m].holders.clone_from(hs);
        }
    }
    for (c, p) in conts.iter_mut().zip(cont_parents) {
        c.parent = p;
    }
    for (k, n) in nodes.iter().enumerate() {
        if let (None, Some(p)) = (n.member_of, n.parent) {
            conts[p].leaves.push(k);
        }
    }
    for k in 0..conts.len() {
        if let Some(p) = conts[k].parent {
            conts[p].inner.push(k);
        }
        for &m in &conts[k].members.clone() {
            nodes[m].parent = conts[k].parent;
        }
    }
    let top_leaves: Vec<usize> = (0..nodes.len())
        .filter(|&k| nodes[k].member_of.is_none() && nodes[k].parent.is_none())
        .collect();
    let top_inner: Vec<usize> = (0..conts.len())
        .filter(|&k| conts[k].parent.is_none())
        .collect();
    let planner = Planner {
        nodes: &nodes,
        conts: &conts,
    };
    let prec = global::Prec::new(&nodes, &conts);
    let phases: &[u8] = if marks_first { &[0, 1] } else { &[1] };
    let as_pairs = |seq: &[Unit]| -> Vec<(usize, usize)> {
        seq.iter()
            .map(|u| match *u {
                Unit::Node { node, e } => (node, e),
                Unit::Block { .. } => unreachable!("a whole tour holds paths only"),
            })
            .collect()
    };
    let free = End { via: &[], to: None };
    // Each part's work together: contents, then outline.
    let per_part = || -> (Vec<Unit>, f64) {
        let mut out = Vec::with_capacity(nodes.len());
        let mut head = start;
        for &ph in phases {
            planner.level(&top_leaves, &top_inner, &[], ph, &mut head, None, &mut out);
        }
        let mut seq: Vec<Unit> = out
            .iter()
            .map(|&(node, e)| Unit::Node { node, e })
            .collect();
        // Parts were ordered from estimated starts: re-pick the entry
        // vertices along the joined tour (a linear pass).
        for _ in 0..2 {
            if !planner.repick(&mut seq, start, &free) {
                break;
            }
        }
        let t = planner.travel(&seq, start);
        (seq, t)
    };
    // Across parts: nearest neighbour over every path at once under the
    // precedence (its travel is the report's nearest-neighbour baseline),
    // then the moves over the joined tour.
    let joined = || -> (Vec<Unit>, f64, f64) {
        let mut done = vec![false; nodes.len()];
        let mut head = start;
        let mut seq: Vec<Unit> = Vec::new();
        let mut greedy = 0.0;
        for &ph in phases {
            // Each phase from where the one before ended.
            let h = head;
            let mut p = planner.nearest_joined(ph, &mut head, &prec, &mut done);
            greedy += planner.travel(&p, h);
            planner.improve_joined(&mut p, h, &prec);
            head = p.last().map_or(h, |u| planner.exit(u));
            seq.extend(p);
        }
        let t = planner.travel(&seq, start);
        (seq, t, greedy)
    };
    // Both on the cores at once, with the lower bound: the joined tour
    // (about half the work on a large sheet) on one, the per-part tour
    // and the bound on the other. The per-part tour is kept unless the
    // joined one is shorter, so the result does not depend on the threads.
    let ((joint, joint_mm, greedy_mm), (part, lower_bound_mm)) = rayon::join(joined, || {
        rayon::join(per_part, || bound::lower_bound(&nodes, start))
    });
    let (chosen, travel_mm) = if joint_mm < part.1 - GAIN_MM {
        (as_pairs(&joint), joint_mm)
    } else {
        // The per-part tour won: the moves across parts may still shorten
        // it (they take only gains, so it cannot get longer). Phase by
        // phase, as the joined tour: the per-part tour runs its phases in
        // turn.
        let phase = |u: &Unit| match *u {
            Unit::Node { node, .. } => nodes[node].phase,
            Unit::Block { .. } => unreachable!("a whole tour holds paths only"),
        };
        let mut seq = part.0;
        let mut head = start;
        for run in seq.chunk_by_mut(|a, b| phase(a) == phase(b)) {
            planner.improve_joined(run, head, &prec);
            head = run.last().map_or(head, |u| planner.exit(u));
        }
        let t = planner.travel(&seq, start);
        (as_pairs(&seq), t)
    };
    let precedence_violations = precedence::violations(&nodes, &conts, &chosen);
    // Orient the paths once, in the chosen order.
    let mut slots: Vec<Option<Item>> = items.into_iter().map(Some).collect();
    let mut out: Vec<Item> = Vec::with_capacity(slots.len());
    for &(node, e) in &chosen {
        let mut it = slots[made[node]].take().expect("each item once");
        if it.path.closed {
            if e != 0 {
                it.path = it.path.rotated(e);
            }
        } else if e == 1 {
            it.path = it.path.reversed();
        }
        out.push(it);
    }
    for layer in super::LAYER_ORDER {
        for s in slots.iter_mut() {
            if s.as_ref().is_some_and(|i| i.layer == layer) {
                out.extend(s.take());
            }
        }
    }
    out.extend(slots.into_iter().flatten());
    Ordered {
        items: out,
        travel_mm,
        greedy_mm,
        lower_bound_mm,
        precedence_violations,
    }
}
