//! The tour of one level: units, their entry points, nearest neighbour
//! over a grid of entry points, and the recursion into blocks.

use super::grid::Grid;
use super::{Container, End, Node, Unit};
use kurbo::Point;

pub(super) struct Planner<'a> {
    pub(super) nodes: &'a [Node],
    pub(super) conts: &'a [Container],
}

impl Planner<'_> {
    pub(super) fn entry(&self, u: &Unit) -> Point {
        match *u {
            Unit::Node { node, e } => self.nodes[node].pts[e],
            Unit::Block { ends, e, .. } => ends[e],
        }
    }

    pub(super) fn exit(&self, u: &Unit) -> Point {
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

    /// Where a tour starting at `head` stands before position `i` of
    /// `seq`: the exit of the unit before it, or `head` at the start.
    pub(super) fn exit_before(&self, seq: &[Unit], i: usize, head: Point) -> Point {
        if i == 0 {
            head
        } else {
            self.exit(&seq[i - 1])
        }
    }

    /// A point standing for the unit in neighbour lists.
    pub(super) fn rep(&self, u: &Unit) -> Point {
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
    pub(super) fn ends(&self, c: usize, phase: u8) -> [Point; 2] {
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
    pub(super) fn has_work(&self, c: usize, phase: u8) -> bool {
        let k = &self.conts[c];
        k.members.iter().any(|&m| self.nodes[m].phase == phase)
            || k.leaves.iter().any(|&m| self.nodes[m].phase == phase)
            || k.inner.iter().any(|&i| self.has_work(i, phase))
    }

    /// Whether a container has contents (other than its members) in `phase`.
    pub(super) fn has_contents(&self, c: usize, phase: u8) -> bool {
        let k = &self.conts[c];
        k.leaves.iter().any(|&m| self.nodes[m].phase == phase)
            || k.inner.iter().any(|&i| self.has_work(i, phase))
    }

    /// The units of one level: leaf nodes, and inner containers (members
    /// only when they hold nothing, else as blocks).
    pub(super) fn units(&self, leaves: &[usize], inner: &[usize], phase: u8) -> Vec<Unit> {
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

    /// Nearest neighbour from `head` over a grid of every unit's entry
    /// points; sets each unit's entry.
    pub(super) fn nearest_neighbour(&self, mut units: Vec<Unit>, head: Point) -> Vec<Unit> {
        let owners: Vec<Vec<Point>> = units
            .iter()
            .map(|u| match *u {
                Unit::Node { node, .. } => self.nodes[node].pts.clone(),
                Unit::Block { ends, .. } => ends.to_vec(),
            })
            .collect();
        let mut grid = Grid::new(&owners);
        for i in 0..units.len() {
            grid.set(i, true);
        }
        let mut out = Vec::with_capacity(units.len());
        let mut h = head;
        while let Some((i, k)) = grid.nearest(h) {
            match &mut units[i] {
                Unit::Node { e, .. } | Unit::Block { e, .. } => *e = k,
            }
            grid.set(i, false);
            h = self.exit(&units[i]);
            out.push(units[i]);
        }
        out
    }

    /// Tool-up travel of a whole tour from `head`, ending where its last
    /// unit leaves, mm.
    pub(super) fn travel(&self, seq: &[Unit], head: Point) -> f64 {
        let mut h = head;
        let mut t = 0.0;
        for u in seq {
            t += h.distance(self.entry(u));
            h = self.exit(u);
        }
        t
    }

    /// Orders a level (the contents of a container, or the whole sheet)
    /// and appends the chosen (node, entry) pairs to `out`; `members` run
    /// last, from the head towards `target`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn level(
        &self,
        leaves: &[usize],
        inner: &[usize],
        members: &[usize],
        phase: u8,
        head: &mut Point,
        target: Option<Point>,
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
        self.improve(&mut seq, *head, &end);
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
                        &c.leaves, &c.inner, &c.members, phase, &mut h, next, &mut local,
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
                                .expect("a container has a member")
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
        let end = End {
            via: &[],
            to: target,
        };
        self.improve(&mut seq, *head, &end);
        for u in &seq {
            if let Unit::Node { node, e } = *u {
                out.push((node, e));
            }
            *head = self.exit(u);
        }
    }
}
