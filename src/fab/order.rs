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
//! neighbour from the head (an R-tree of entry points, rstar), then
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

type Pt = GeomWithData<[f64; 2], usize>;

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

struct Planner<'a> {
    nodes: &'a [Node],
    conts: &'a [Container],
}

impl Planner<'_> {
    fn entry(&self, u: &Unit) -> Point {
        match *u {
            Unit::Node { node, e } => self.nodes[node].pts[e],
            Unit::Block { ends, e, .. } => ends[e],
        }
    }

    fn exit(&self, u: &Unit) -> Point {
        match *u {
            Unit::Node { node, e } => {
                let n = &self.nodes[node];
                if n.closed {
                    n.pts[e]
                } else {
                    n.pts[1 - e]
                }
            }
            Unit::Block { ends, e, .. } => ends[1 - e],
        }
    }

    /// A point standing for the unit in neighbour lists.
    fn rep(&self, u: &Unit) -> Point {
        match *u {
            Unit::Node { node, .. } => {
                let n = &self.nodes[node];
                if n.closed {
                    n.pts[0]
                } else {
                    n.pts[0].midpoint(n.pts[1])
                }
            }
            Unit::Block { ends, .. } => ends[0].midpoint(ends[1]),
        }
    }

    /// The two ends of container `c`'s work in `phase`: the entry point
    /// farthest from its box's centre, and the one farthest from that.
    fn ends(&self, c: usize, phase: u8) -> [Point; 2] {
        let centre = self.conts[c].bbox.center();
        let mut pts: Vec<Point> = Vec::new();
        let mut stack = vec![c];
        while let Some(k) = stack.pop() {
            let k = &self.conts[k];
            for &n in k.members.iter().chain(k.leaves.iter()) {
                if self.nodes[n].phase == phase {
                    pts.extend(self.nodes[n].pts.iter().copied());
                }
            }
            stack.extend(k.inner.iter().copied());
        }
        let far = |from: Point| {
            pts.iter()
                .copied()
                .max_by(|a, b| a.distance(from).total_cmp(&b.distance(from)))
                .unwrap_or(centre)
        };
        let a = far(centre);
        [a, far(a)]
    }

    /// Whether a container has anything to run in `phase`.
    fn has_work(&self, c: usize, phase: u8) -> bool {
        let k = &self.conts[c];
        k.members.iter().any(|&m| self.nodes[m].phase == phase)
            || k.leaves.iter().any(|&m| self.nodes[m].phase == phase)
            || k.inner.iter().any(|&i| self.has_work(i, phase))
    }

    /// Whether a container has contents (other than its members) in `phase`.
    fn has_contents(&self, c: usize, phase: u8) -> bool {
        let k = &self.conts[c];
        k.leaves.iter().any(|&m| self.nodes[m].phase == phase)
            || k.inner.iter().any(|&i| self.has_work(i, phase))
    }

    /// The units of one level: leaf nodes, and inner containers (members
    /// only when they hold nothing, else as blocks).
    fn units(&self, leaves: &[usize], inner: &[usize], phase: u8) -> Vec<Unit> {
        let mut out: Vec<Unit> = leaves
            .iter()
            .filter(|&&n| self.nodes[n].phase == phase)
            .map(|&node| Unit::Node { node, e: 0 })
            .collect();
        for &c in inner {
            if self.has_contents(c, phase) {
                out.push(Unit::Block {
                    cont: c,
                    ends: self.ends(c, phase),
                    e: 0,
                });
            } else {
                for &m in &self.conts[c].members {
                    if self.nodes[m].phase == phase {
                        out.push(Unit::Node { node: m, e: 0 });
                    }
                }
            }
        }
        out
    }

    /// Nearest neighbour from `head` over an R-tree of every unit's entry
    /// points; sets each unit's entry.
    fn nearest_neighbour(&self, mut units: Vec<Unit>, head: Point) -> Vec<Unit> {
        let mut pts: Vec<Pt> = Vec::new();
        for (i, u) in units.iter().enumerate() {
            match *u {
                Unit::Node { node, .. } => {
                    let n = &self.nodes[node];
                    for (k, p) in n.pts.iter().enumerate() {
                        pts.push(Pt::new(arr(*p), pack(i, k)));
                    }
                }
                Unit::Block { ends, .. } => {
                    pts.push(Pt::new(arr(ends[0]), pack(i, 0)));
                    pts.push(Pt::new(arr(ends[1]), pack(i, 1)));
                }
            }
        }
        let mut tree = RTree::bulk_load(pts);
        let mut out = Vec::with_capacity(units.len());
        let mut h = head;
        while let Some(best) = tree.nearest_neighbor(arr(h)).copied() {
            let (i, k) = unpack(best.data);
            match &mut units[i] {
                Unit::Node { node, e } => {
                    *e = k;
                    let n = &self.nodes[*node];
                    for (j, p) in n.pts.iter().enumerate() {
                        tree.remove(&Pt::new(arr(*p), pack(i, j)));
                    }
                }
                Unit::Block { ends, e, .. } => {
                    *e = k;
                    tree.remove(&Pt::new(arr(ends[0]), pack(i, 0)));
                    tree.remove(&Pt::new(arr(ends[1]), pack(i, 1)));
                }
            }
            h = self.exit(&units[i]);
            out.push(units[i]);
        }
        out
    }

    fn can_flip(&self, u: &Unit) -> bool {
        match u {
            Unit::Node { node, .. } => !self.nodes[*node].closed,
            Unit::Block { .. } => true,
        }
    }

    fn flip(&self, u: &mut Unit) {
        match u {
            Unit::Node { node, e } => {
                if !self.nodes[*node].closed {
                    *e = 1 - *e;
                }
            }
            Unit::Block { e, .. } => *e = 1 - *e,
        }
    }

    /// Travel of a level's sequence from `head`, with the cost of its end.
    fn travel(&self, seq: &[Unit], head: Point, end: &End) -> f64 {
        let mut h = head;
        let mut t = 0.0;
        for u in seq {
            t += h.distance(self.entry(u));
            h = self.exit(u);
        }
        t + end.cost(h)
    }

    /// Cost from `from` to whatever follows position `p`: the next unit's
    /// entry, or the level's end.
    fn succ(&self, seq: &[Unit], p: usize, from: Point, end: &End) -> f64 {
        match seq.get(p + 1) {
            Some(u) => from.distance(self.entry(u)),
            None => end.cost(from),
        }
    }

    /// 2-opt and Or-opt moves from neighbour lists, and entry re-picking,
    /// on a level from `head` to `end`.
    fn improve(&self, seq: &mut Vec<Unit>, head: Point, end: &End) {
        let n = seq.len();
        if n < 2 {
            self.repick(seq, head, end);
            return;
        }
        // Neighbour lists by unit identity (its index in `ids`).
        let reps: Vec<Pt> = seq
            .iter()
            .enumerate()
            .map(|(i, u)| Pt::new(arr(self.rep(u)), i))
            .collect();
        let tree = RTree::bulk_load(reps.clone());
        let k = NEIGHBOURS.min(n - 1);
        let nbrs: Vec<Vec<usize>> = reps
            .iter()
            .map(|r| {
                tree.nearest_neighbor_iter(*r.geom())
                    .filter(|q| q.data != r.data)
                    .take(k)
                    .map(|q| q.data)
                    .collect()
            })
            .collect();
        let head_nbrs: Vec<usize> = tree
            .nearest_neighbor_iter(arr(head))
            .take(k)
            .map(|q| q.data)
            .collect();
        // ids[p]: identity of the unit at position p; pos[id]: its position.
        let mut ids: Vec<usize> = (0..n).collect();
        let mut pos: Vec<usize> = (0..n).collect();
        let mut cands: Vec<usize> = Vec::with_capacity(2 * k + 1);
        for _ in 0..ROUNDS {
            let mut improved = false;
            // 2-opt: reverse seq[i..=j] (j == i flips one open path).
            let mut i = 0;
            while i < n {
                let x = if i == 0 { head } else { self.exit(&seq[i - 1]) };
                let from_prev = if i == 0 {
                    &head_nbrs
                } else {
                    &nbrs[ids[i - 1]]
                };
                cands.clear();
                cands.extend(from_prev.iter().map(|&v| pos[v]));
                cands.extend(
                    nbrs[ids[i]]
                        .iter()
                        .map(|&v| pos[v])
                        .filter(|&p| p > 0)
                        .map(|p| p - 1),
                );
                cands.push(i);
                let mut moved = false;
                let ei = self.entry(&seq[i]);
                for &j in &cands {
                    if j < i || j >= n || (j == i && !self.can_flip(&seq[i])) {
                        continue;
                    }
                    let xj = self.exit(&seq[j]);
                    let old = x.distance(ei) + self.succ(seq, j, xj, end);
                    let new = x.distance(xj) + self.succ(seq, j, ei, end);
                    if new < old - GAIN_MM {
                        seq[i..=j].reverse();
                        ids[i..=j].reverse();
                        for p in i..=j {
                            self.flip(&mut seq[p]);
                            pos[ids[p]] = p;
                        }
                        improved = true;
                        moved = true;
                        break;
                    }
                }
                if !moved {
                    i += 1;
                }
            }
            // Or-opt: move a run of units elsewhere, either way.
            for len in 1..=OR_RUN.min(n - 1) {
                let mut i = 0;
                while i + len <= n {
                    if self.or_move(seq, &mut ids, &mut pos, &nbrs, i, len, head, end) {
                        improved = true;
                    } else {
                        i += 1;
                    }
                }
            }
            if self.repick(seq, head, end) {
                improved = true;
            }
            if !improved {
                break;
            }
        }
    }

    /// Tries to move seq[i..i+len] next to a neighbour; returns whether it
    /// moved.
    #[allow(clippy::too_many_arguments)]
    fn or_move(
        &self,
        seq: &mut Vec<Unit>,
        ids: &mut Vec<usize>,
        pos: &mut [usize],
        nbrs: &[Vec<usize>],
        i: usize,
        len: usize,
        head: Point,
        end: &End,
    ) -> bool {
        let n = seq.len();
        let last = i + len - 1;
        let x = if i == 0 { head } else { self.exit(&seq[i - 1]) };
        let (ei, xl) = (self.entry(&seq[i]), self.exit(&seq[last]));
        let gain = x.distance(ei) + self.succ(seq, last, xl, end) - self.succ(seq, last, x, end);
        if gain <= GAIN_MM {
            return false;
        }
        // Reversed run: enters at the last unit's exit, leaves at the first
        // unit's entry (open paths flip; closed ones keep their vertex).
        let mut best: Option<(f64, usize, bool)> = None;
        for &v in nbrs[ids[i]].iter().chain(nbrs[ids[last]].iter()) {
            let p = pos[v];
            // Insert between positions q-1 and q (q in 0..=n), outside the run.
            for q in [p, p + 1] {
                if q >= i && q <= last + 1 {
                    continue;
                }
                let a = if q == 0 { head } else { self.exit(&seq[q - 1]) };
                let to_b = |from: Point| match seq.get(q) {
                    Some(u) => from.distance(self.entry(u)),
                    None => end.cost(from),
                };
                let base = to_b(a);
                let fwd = a.distance(ei) + to_b(xl) - base;
                let rev = a.distance(xl) + to_b(ei) - base;
                for (cost, r) in [(fwd, false), (rev, true)] {
                    if gain - cost > GAIN_MM && best.is_none_or(|(c, _, _)| cost < c) {
                        best = Some((cost, q, r));
                    }
                }
            }
        }
        let Some((_, q, rev)) = best else {
            return false;
        };
        let mut run: Vec<Unit> = seq.drain(i..=last).collect();
        let mut run_ids: Vec<usize> = ids.drain(i..=last).collect();
        if rev {
            run.reverse();
            run_ids.reverse();
            for u in &mut run {
                self.flip(u);
            }
        }
        let at = if q > last { q - len } else { q };
        seq.splice(at..at, run);
        ids.splice(at..at, run_ids);
        let (lo, hi) = (i.min(at), (last + 1).max(at + len));
        for p in lo..hi.min(n) {
            pos[ids[p]] = p;
        }
        true
    }

    /// Re-picks each closed node's entry vertex between its neighbours.
    fn repick(&self, seq: &mut [Unit], head: Point, end: &End) -> bool {
        let mut changed = false;
        for p in 0..seq.len() {
            let prev = if p == 0 { head } else { self.exit(&seq[p - 1]) };
            let next = seq.get(p + 1).map(|u| self.entry(u));
            if let Unit::Node { node, e } = &mut seq[p] {
                let n = &self.nodes[*node];
                if !n.closed {
                    continue;
                }
                let cost = |q: Point| {
                    prev.distance(q)
                        + match next {
                            Some(x) => q.distance(x),
                            None => end.cost(q),
                        }
                };
                let mut best = (cost(n.pts[*e]), *e);
                for (k, &q) in n.pts.iter().enumerate() {
                    let c = cost(q);
                    if c < best.0 - GAIN_MM {
                        best = (c, k);
                    }
                }
                if best.1 != *e {
                    *e = best.1;
                    changed = true;
                }
            }
        }
        changed
    }

    /// Orders a level (the contents of a container, or the whole sheet)
    /// and appends the chosen (node, entry) pairs to `out`; `members` run
    /// last, from the head towards `target`.
    #[allow(clippy::too_many_arguments)]
    fn level(
        &self,
        leaves: &[usize],
        inner: &[usize],
        members: &[usize],
        phase: u8,
        head: &mut Point,
        target: Option<Point>,
        search: bool,
        out: &mut Vec<(usize, usize)>,
    ) {
        let units = self.units(leaves, inner, phase);
        let members: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&m| self.nodes[m].phase == phase)
            .collect();
        // The contents end where the members start best: through one
        // vertex of the closed contour that follows, on to the target.
        let via: Vec<Point> = members
            .iter()
            .flat_map(|&m| self.nodes[m].pts.iter().copied())
            .collect();
        let end = End {
            via: &via,
            to: target,
        };
        let mut seq = self.nearest_neighbour(units, *head);
        if search {
            self.improve(&mut seq, *head, &end);
        }
        // Blocks are ordered inside independently: each from where the
        // unit before it leaves (its end, for a block) to where the next
        // one starts, on all cores; the pieces join in tour order.
        let blocks = seq
            .iter()
            .filter(|u| matches!(u, Unit::Block { .. }))
            .count();
        let expand = |k: usize, from: Point| -> (Vec<(usize, usize)>, Point) {
            let mut local = Vec::new();
            let mut h = from;
            match seq[k] {
                Unit::Node { node, e } => {
                    local.push((node, e));
                    h = self.exit(&seq[k]);
                }
                Unit::Block { cont, .. } => {
                    let next = seq.get(k + 1).map(|u| self.entry(u)).or(target);
                    let c = &self.conts[cont];
                    self.level(
                        &c.leaves, &c.inner, &c.members, phase, &mut h, next, search, &mut local,
                    );
                }
            }
            (local, h)
        };
        if blocks >= 2 {
            use rayon::prelude::*;
            let parts: Vec<(Vec<(usize, usize)>, Point)> = (0..seq.len())
                .into_par_iter()
                .map(|k| {
                    // A block before this one leaves through its outline,
                    // at about the vertex nearest to where this one starts.
                    let from = match k.checked_sub(1).map(|p| seq[p]) {
                        None => *head,
                        Some(Unit::Block { cont, .. }) => {
                            let to = self.entry(&seq[k]);
                            self.conts[cont]
                                .members
                                .iter()
                                .flat_map(|&m| self.nodes[m].pts.iter().copied())
                                .min_by(|a, b| a.distance(to).total_cmp(&b.distance(to)))
                                .unwrap_or_else(|| self.exit(&seq[k - 1]))
                        }
                        Some(u) => self.exit(&u),
                    };
                    expand(k, from)
                })
                .collect();
            for (local, h) in parts {
                out.extend(local);
                *head = h;
            }
        } else {
            for k in 0..seq.len() {
                let (local, h) = expand(k, *head);
                out.extend(local);
                *head = h;
            }
        }
        if members.is_empty() {
            return;
        }
        let units: Vec<Unit> = members
            .iter()
            .map(|&node| Unit::Node { node, e: 0 })
            .collect();
        let mut seq = self.nearest_neighbour(units, *head);
        if search || seq.len() == 1 {
            let end = End {
                via: &[],
                to: target,
            };
            self.improve(&mut seq, *head, &end);
        }
        for u in &seq {
            if let Unit::Node { node, e } = *u {
                out.push((node, e));
            }
            *head = self.exit(u);
        }
    }
}

fn pack(i: usize, k: usize) -> usize {
    (i << 20) | k
}

fn unpack(v: usize) -> (usize, usize) {
    (v >> 20, v & ((1 << 20) - 1))
}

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
        Some((c, r)) if s.bulge != 0.0 => {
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
    // Containment: the smallest container around each node's probe point
    // (for a member, around its container's, larger than it).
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
    let smallest_around = |p: Point, own: Option<usize>| -> Option<usize> {
        let own_area = own.map(|o| (conts[o].area, o));
        ctree
            .locate_all_at_point(arr(p))
            .map(|b| b.data)
            .filter(|&k| Some(k) != own)
            .filter(|&k| own_area.is_none_or(|(a, o)| (conts[k].area, k) > (a, o)))
            .filter(|&k| conts[k].path.contains(p))
            .min_by(|&a, &b| conts[a].area.total_cmp(&conts[b].area).then(a.cmp(&b)))
    };
    for (k, &i) in made.iter().enumerate() {
        let own = nodes[k].member_of;
        if own.is_none() {
            nodes[k].parent = smallest_around(probe(&items[i].path), None);
        }
    }
    let cont_parents: Vec<Option<usize>> = (0..conts.len())
        .map(|k| smallest_around(probe(&items[made[conts[k].members[0]]].path), Some(k)))
        .collect();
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
    let run = |search: bool| -> (Vec<(usize, usize)>, f64) {
        let mut out = Vec::with_capacity(nodes.len());
        let mut head = start;
        let phases: &[u8] = if marks_first { &[0, 1] } else { &[1] };
        for &ph in phases {
            planner.level(
                &top_leaves,
                &top_inner,
                &[],
                ph,
                &mut head,
                None,
                search,
                &mut out,
            );
        }
        let mut seq: Vec<Unit> = out
            .iter()
            .map(|&(node, e)| Unit::Node { node, e })
            .collect();
        let free = End { via: &[], to: None };
        if search {
            // Parts were ordered from estimated starts: re-pick the entry
            // vertices along the joined tour (a linear pass).
            for _ in 0..2 {
                if !planner.repick(&mut seq, start, &free) {
                    break;
                }
            }
        }
        let t = planner.travel(&seq, start, &free);
        let out = seq
            .iter()
            .map(|u| match *u {
                Unit::Node { node, e } => (node, e),
                Unit::Block { .. } => unreachable!("the joined tour holds paths only"),
            })
            .collect();
        (out, t)
    };
    let (greedy, greedy_mm) = run(false);
    let (best, travel_mm) = run(true);
    let (chosen, travel_mm) = if travel_mm <= greedy_mm {
        (best, travel_mm)
    } else {
        (greedy, greedy_mm)
    };
    let precedence_violations = violations(&nodes, &conts, &chosen);
    let lower_bound_mm = lower_bound(&nodes, start);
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

/// Items run after the closed cut contour (or any piece of it) that holds
/// them, checked on the final order.
fn violations(nodes: &[Node], conts: &[Container], seq: &[(usize, usize)]) -> usize {
    let mut at = vec![usize::MAX; nodes.len()];
    for (p, &(n, _)) in seq.iter().enumerate() {
        at[n] = p;
    }
    // The first position of each container's members.
    let first: Vec<usize> = conts
        .iter()
        .map(|c| c.members.iter().map(|&m| at[m]).min().unwrap_or(usize::MAX))
        .collect();
    let mut bad = 0;
    for (k, n) in nodes.iter().enumerate() {
        // Every container above, not just the nearest.
        let mut up = n.parent;
        while let Some(c) = up {
            if at[k] > first[c] {
                bad += 1;
                break;
            }
            up = conts[c].parent;
        }
    }
    bad
}

/// Minimum-spanning-tree lower bound on the travel of any order from
/// `start` (module docs): Kruskal over the Delaunay edges of the entry
/// points, an item's own points joined at no cost.
fn lower_bound(nodes: &[Node], start: Point) -> f64 {
    // Unique points (exactly equal points join their items at no cost).
    let mut pts: Vec<(Point, usize)> = vec![(start, nodes.len())];
    for (k, n) in nodes.iter().enumerate() {
        pts.extend(n.pts.iter().map(|&p| (p, k)));
    }
    let mut uf = UnionFind::new(nodes.len() + 1);
    pts.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
    let mut uniq: Vec<(Point, usize)> = Vec::with_capacity(pts.len());
    for (p, k) in pts {
        match uniq.last() {
            Some(&(q, j)) if q == p => {
                uf.union(j, k);
            }
            _ => uniq.push((p, k)),
        }
    }
    let coords: Vec<delaunator::Point> = uniq
        .iter()
        .map(|(p, _)| delaunator::Point { x: p.x, y: p.y })
        .collect();
    let tri = delaunator::triangulate(&coords);
    let mut edges: Vec<(f64, usize, usize)> = Vec::new();
    if tri.triangles.is_empty() {
        // Collinear (or one) point(s): the sorted chain is the tree.
        for w in 0..uniq.len().saturating_sub(1) {
            edges.push((uniq[w].0.distance(uniq[w + 1].0), w, w + 1));
        }
    } else {
        for (e, &a) in tri.triangles.iter().enumerate() {
            let b = tri.triangles[delaunator::next_halfedge(e)];
            // Each undirected edge once.
            if a < b || tri.halfedges[e] == delaunator::EMPTY {
                edges.push((uniq[a].0.distance(uniq[b].0), a, b));
            }
        }
    }
    edges.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    for (d, a, b) in edges {
        if uf.union(uniq[a].1, uniq[b].1) {
            total += d;
        }
    }
    total
}

/// Disjoint sets for Kruskal (path halving, union by size); a few lines,
/// not worth a crate.
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind {
            parent: (0..n).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) -> bool {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return false;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fab::Item;
    use crate::sheet::Layer;

    fn item(path: FabPath, layer: Layer) -> Item {
        Item {
            layer,
            op: Op::Cut,
            path,
            part: "p".into(),
            what: crate::fab::What::Outline,
            fold_deg: None,
        }
    }

    #[test]
    fn holes_come_before_the_outline_around_them_and_the_bound_holds() {
        // Two squares side by side, each with two holes.
        let mut items = Vec::new();
        for k in 0..2 {
            let x = 30.0 * k as f64;
            items.push(item(
                FabPath::closed(Contour::rect(x, 0.0, 20.0, 20.0)),
                Layer::CutOuter,
            ));
            for h in [4.0, 12.0] {
                items.push(item(
                    FabPath::closed(Contour::rect(x + h, 8.0, 3.0, 3.0)),
                    Layer::CutInner,
                ));
            }
        }
        let o = order(items, &[], Point::ZERO, false);
        assert_eq!(o.precedence_violations, 0);
        let outline_at: Vec<usize> = (0..o.items.len())
            .filter(|&i| o.items[i].layer == Layer::CutOuter)
            .collect();
        // One square's holes, its outline, the other's holes, its outline.
        assert_eq!(outline_at, vec![2, 5]);
        assert!(o.lower_bound_mm > 0.0 && o.lower_bound_mm <= o.travel_mm + 1e-9);
        assert!(o.travel_mm <= o.greedy_mm + 1e-9);
    }

    #[test]
    fn the_bound_is_the_spanning_tree_of_points_in_a_row() {
        // Five short lines along x, 10 mm apart end to start: the bound is
        // the four 8 mm gaps plus the 1 mm from the start point.
        let items: Vec<Item> = (0..5)
            .map(|k| {
                let x = 1.0 + 10.0 * k as f64;
                item(
                    FabPath::line(Point::new(x, 0.0), Point::new(x + 2.0, 0.0)),
                    Layer::FoldValley,
                )
            })
            .collect();
        let o = order(items, &[], Point::ZERO, false);
        assert!(
            (o.lower_bound_mm - 33.0).abs() < 1e-9,
            "{}",
            o.lower_bound_mm
        );
        assert!((o.travel_mm - 33.0).abs() < 1e-9, "{}", o.travel_mm);
    }
}
