//! Local search on one level: 2-opt and Or-opt moves from neighbour
//! lists, and entry re-picking on closed contours.

use super::grid::Grid;
use super::tour::Planner;
use super::{End, Unit, GAIN_MM, NEIGHBOURS, OR_RUN, ROUNDS};
use kurbo::Point;

impl Planner<'_> {
    pub(super) fn can_flip(&self, u: &Unit) -> bool {
        match u {
            Unit::Node { node, .. } => !self.nodes[*node].closed,
            Unit::Block { .. } => true,
        }
    }

    pub(super) fn flip(&self, u: &mut Unit) {
        match u {
            Unit::Node { node, e } => {
                if !self.nodes[*node].closed {
                    *e = 1 - *e;
                }
            }
            Unit::Block { e, .. } => *e = 1 - *e,
        }
    }

    /// Cost from `from` to whatever follows position `p`: the next unit's
    /// entry, or the level's end.
    pub(super) fn succ(&self, seq: &[Unit], p: usize, from: Point, end: &End) -> f64 {
        match seq.get(p + 1) {
            Some(u) => from.distance(self.entry(u)),
            None => end.cost(from),
        }
    }

    /// 2-opt and Or-opt moves from neighbour lists, and entry re-picking,
    /// on a level from `head` to `end`.
    pub(super) fn improve(&self, seq: &mut Vec<Unit>, head: Point, end: &End) {
        let n = seq.len();
        if n < 2 {
            self.repick(seq, head, end);
            return;
        }
        // Neighbour lists by unit identity (its index in `ids`).
        let reps: Vec<Vec<Point>> = seq.iter().map(|u| vec![self.rep(u)]).collect();
        let mut grid = Grid::new(&reps);
        for i in 0..n {
            grid.set(i, true);
        }
        let k = NEIGHBOURS.min(n - 1);
        let nbrs: Vec<Vec<usize>> = (0..n).map(|i| grid.k_nearest(reps[i][0], k, i)).collect();
        // The head is no unit: it has one more unit to list than a unit
        // (in a group of two, both: reversing the whole group is a move).
        let head_nbrs: Vec<usize> = grid.k_nearest(head, NEIGHBOURS.min(n), usize::MAX);
        // ids[p]: identity of the unit at position p; pos[id]: its position.
        let mut ids: Vec<usize> = (0..n).collect();
        let mut pos: Vec<usize> = (0..n).collect();
        let mut cands: Vec<usize> = Vec::with_capacity(2 * k + 1);
        for _ in 0..ROUNDS {
            let mut improved = false;
            // 2-opt: reverse seq[i..=j] (j == i flips one open path).
            let mut i = 0;
            while i < n {
                let x = self.exit_before(seq, i, head);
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
                    // Every candidate is a position (a neighbour's, one before
                    // it, or i itself), so j < n.
                    if j < i || (j == i && !self.can_flip(&seq[i])) {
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

    /// The cheapest place to move the run seq[i..=last] (entered at `ei`,
    /// left at `xl`, saving `gain` mm where it is) next to one of the
    /// units `near`, if the move saves more than [`GAIN_MM`]: (added cost
    /// mm, insertion index q, reversed). A reversed run enters at the last
    /// unit's exit and leaves at the first unit's entry (open paths flip;
    /// closed ones keep their vertex). `allowed(q, reversed)` may refuse a
    /// place (the precedence of a joined tour).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn best_insertion(
        &self,
        seq: &[Unit],
        pos: &[usize],
        near: impl Iterator<Item = usize>,
        (i, last): (usize, usize),
        head: Point,
        end: &End,
        (ei, xl): (Point, Point),
        gain: f64,
        allowed: impl Fn(usize, bool) -> bool,
    ) -> Option<(f64, usize, bool)> {
        let mut best: Option<(f64, usize, bool)> = None;
        for v in near {
            let p = pos[v];
            // Insert between positions q-1 and q (q in 0..=n), outside the run.
            for q in [p, p + 1] {
                if q >= i && q <= last + 1 {
                    continue;
                }
                let a = self.exit_before(seq, q, head);
                let to_b = |from: Point| match seq.get(q) {
                    Some(u) => from.distance(self.entry(u)),
                    None => end.cost(from),
                };
                let base = to_b(a);
                let fwd = a.distance(ei) + to_b(xl) - base;
                let rev = a.distance(xl) + to_b(ei) - base;
                for (cost, r) in [(fwd, false), (rev, true)] {
                    if gain - cost > GAIN_MM
                        && best.is_none_or(|(c, _, _)| cost < c)
                        && allowed(q, r)
                    {
                        best = Some((cost, q, r));
                    }
                }
            }
        }
        best
    }

    /// Tries to move seq[i..i+len] next to a neighbour; returns whether it
    /// moved.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn or_move(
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
        let x = self.exit_before(seq, i, head);
        let (ei, xl) = (self.entry(&seq[i]), self.exit(&seq[last]));
        let gain = x.distance(ei) + self.succ(seq, last, xl, end) - self.succ(seq, last, x, end);
        if gain <= GAIN_MM {
            return false;
        }
        let near = nbrs[ids[i]].iter().chain(nbrs[ids[last]].iter()).copied();
        let best = self.best_insertion(
            seq,
            pos,
            near,
            (i, last),
            head,
            end,
            (ei, xl),
            gain,
            |_, _| true,
        );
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
    pub(super) fn repick(&self, seq: &mut [Unit], head: Point, end: &End) -> bool {
        let mut changed = false;
        for p in 0..seq.len() {
            let prev = self.exit_before(seq, p, head);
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
}
