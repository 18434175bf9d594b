//! Local search over the whole joined tour, across parts, keeping the
//! precedence.
//!
//! The level-by-level tour keeps each part's work together: its contents,
//! then its outline. That is one valid scheme, not the only one: the head
//! may cut the contents of the next part before the outline of this one,
//! as long as every item still runs before every outline that holds it.
//! This pass runs Or-opt (runs of up to [`JOINED_RUN`] paths, either way,
//! a part's contents with its outline as it runs) and
//! 2-opt moves (reversals of up to [`MAX_REVERSAL`] paths) drawn from
//! neighbour lists over the joined tour, moves a closed path whole to
//! where any of its vertices is near (entered at the vertex that suits
//! the new place), and takes a move only when it
//! shortens the travel and breaks no precedence pair. A pair is checked by
//! positions: an item's outlines are the members of every container that
//! holds it, and a move can only break pairs it carries across each other.

use super::grid::Grid;
use super::tour::Planner;
use super::{Container, End, Node, Unit, GAIN_MM};
use kurbo::Point;

/// Neighbours per path in the search over the joined tour.
const NEIGHBOURS: usize = 8;

/// Longest reversal a 2-opt move makes: a reversal costs its length, and
/// longer ones almost never keep the precedence on a panel (1,000 rather
/// than 64 takes 0.5 % off the 50-copy panel's travel at no cost in time).
const MAX_REVERSAL: usize = 1000;
/// Longest run an Or-opt move over the joined tour carries: twice the
/// per-part search's, since a run may hold a part's last contents with
/// its outline (on 200 copies, 16 rather than 8 takes 0.8 % off the
/// travel for 25 % more of the search's instructions; 32 another 0.05 %
/// for 29 % more).
const JOINED_RUN: usize = 16;
/// Neighbours per vertex of a closed path where it may be moved to.
const WIDE: usize = 3;
/// Improvement rounds over the joined tour at most.
const GLOBAL_ROUNDS: usize = 5;

/// Which paths a round of the joined search looks at ("don't look
/// bits"): the first round looks at every path; each later one only at
/// the paths next to a leg that a move since the round before began
/// changed. A path whose legs did not change found no move last time and
/// seldom finds one now, so later rounds cost what changed rather than
/// the whole tour: on 200 copies the search runs 28 % fewer instructions
/// for 0.07 % more travel, and the rounds stop once nothing is awake.
pub(super) struct Awake {
    /// By node: looked at in this round.
    pub(super) now: Vec<bool>,
    /// By node: to be looked at in the next round.
    pub(super) next: Vec<bool>,
}

impl Awake {
    /// Every one of `nodes` paths awake for the first round.
    pub(super) fn all(nodes: usize) -> Awake {
        Awake {
            now: vec![true; nodes],
            next: vec![false; nodes],
        }
    }

    /// Wakes the two paths of the leg into position `p` of `seq` (the
    /// paths at `p - 1` and `p`, those that exist) for the rest of this
    /// round and the next.
    pub(super) fn wake(&mut self, seq: &[Unit], p: usize, node: &dyn Fn(&Unit) -> usize) {
        for u in &seq[p.saturating_sub(1)..(p + 1).min(seq.len())] {
            let k = node(u);
            self.now[k] = true;
            self.next[k] = true;
        }
    }

    /// Starts the next round; returns whether any path is awake in it.
    pub(super) fn turn(&mut self) -> bool {
        std::mem::swap(&mut self.now, &mut self.next);
        self.next.fill(false);
        self.now.contains(&true)
    }
}

/// The precedence pairs of the tour's nodes.
pub(super) struct Prec {
    /// `later[k]`: nodes of `k`'s phase that must run after node `k` (the
    /// members of every container that holds it, up the tree).
    pub(super) later: Vec<Vec<usize>>,
    /// `earlier[k]`: nodes of `k`'s phase that must run before node `k`
    /// (for a container member, everything it holds).
    pub(super) earlier: Vec<Vec<usize>>,
}

impl Prec {
    /// The pairs of `nodes` under `conts`, within each phase. A pair across
    /// phases is a mark held by an outline (containers are closed cuts),
    /// and every mark runs in the phase before every cut, so the phase
    /// order keeps it: the moves, which stay within a phase, never see it.
    pub(super) fn new(nodes: &[Node], conts: &[Container]) -> Prec {
        let mut later: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        let mut earlier: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
        for (k, n) in nodes.iter().enumerate() {
            let mut cs: Vec<usize> = n.holders.clone();
            let mut up = n.parent.or(n.member_of);
            while let Some(c) = up {
                cs.push(c);
                up = conts[c].parent;
            }
            if let Some(c) = n.member_of {
                cs.retain(|&x| x != c);
            }
            cs.sort_unstable();
            cs.dedup();
            for c in cs {
                for &m in &conts[c].members {
                    if m != k && nodes[m].phase == n.phase {
                        later[k].push(m);
                        earlier[m].push(k);
                    }
                }
            }
        }
        Prec { later, earlier }
    }
}

impl Planner<'_> {
    /// Or-opt and 2-opt over `seq` (nodes only, from `head` to a free end)
    /// keeping the precedence of `prec`.
    pub(super) fn improve_joined(&self, seq: &mut [Unit], head: Point, prec: &Prec) {
        let n = seq.len();
        if n < 3 {
            return;
        }
        let end = End { via: &[], to: None };
        let node = |u: &Unit| match *u {
            Unit::Node { node, .. } => node,
            Unit::Block { .. } => unreachable!("the joined tour holds paths only"),
        };
        // A closed path stands where it is entered (an outline's first
        // vertex may be a part's length away), an open one at its middle.
        let reps: Vec<(Point, usize)> = seq
            .iter()
            .map(|u| {
                let k = node(u);
                let p = if self.nodes[k].closed {
                    self.entry(u)
                } else {
                    self.rep(u)
                };
                (p, k)
            })
            .collect();
        let k = NEIGHBOURS.min(n - 1);
        // Neighbour lists by node.
        let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        let mut grid = Grid::new(&reps.iter().map(|r| vec![r.0]).collect::<Vec<_>>());
        for o in 0..reps.len() {
            grid.set(o, true);
        }
        for (o, r) in reps.iter().enumerate() {
            nbrs[r.1] = grid
                .k_nearest(r.0, k, o)
                .into_iter()
                .map(|q| reps[q].1)
                .collect();
        }
        // A closed path can be entered at any vertex: its candidate places
        // are near any of them, not only near where it is entered now (a
        // path of one vertex has no choice; Or-opt moves it).
        let mut wide: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        for (o, r) in reps.iter().enumerate() {
            let nd = &self.nodes[r.1];
            if !nd.closed || nd.pts.len() < 2 {
                continue;
            }
            let mut w: Vec<usize> = nd
                .pts
                .iter()
                .flat_map(|&p| grid.k_nearest(p, WIDE, o))
                .map(|q| reps[q].1)
                .collect();
            w.sort_unstable();
            w.dedup();
            wide[r.1] = w;
        }
        let mut pos: Vec<usize> = vec![usize::MAX; self.nodes.len()];
        for (p, u) in seq.iter().enumerate() {
            pos[node(u)] = p;
        }
        let mut awake = Awake::all(self.nodes.len());
        for round in 0..GLOBAL_ROUNDS {
            if round > 0 && !awake.turn() {
                break;
            }
            let mut improved = false;
            // 2-opt: reverse seq[i..=j] (j == i flips one open path).
            for i in 0..n {
                if !(awake.now[node(&seq[i])] || i > 0 && awake.now[node(&seq[i - 1])]) {
                    continue;
                }
                let x = if i == 0 { head } else { self.exit(&seq[i - 1]) };
                let ei = self.entry(&seq[i]);
                let mut cands: Vec<usize> = nbrs[node(&seq[i])]
                    .iter()
                    .map(|&v| pos[v])
                    .filter(|&p| p > 0)
                    .map(|p| p - 1)
                    .collect();
                if i > 0 {
                    cands.extend(nbrs[node(&seq[i - 1])].iter().map(|&v| pos[v]));
                }
                for j in cands {
                    if j <= i || j - i >= MAX_REVERSAL {
                        continue;
                    }
                    let xj = self.exit(&seq[j]);
                    let old = x.distance(ei) + self.succ(seq, j, xj, &end);
                    let new = x.distance(xj) + self.succ(seq, j, ei, &end);
                    if new < old - GAIN_MM && self.may_reverse(seq, &pos, i, j, prec, &node) {
                        seq[i..=j].reverse();
                        for p in i..=j {
                            self.flip(&mut seq[p]);
                            pos[node(&seq[p])] = p;
                        }
                        awake.wake(seq, i, &node);
                        awake.wake(seq, j + 1, &node);
                        improved = true;
                        break;
                    }
                }
            }
            // Or-opt: move a run of paths next to a neighbour, either way.
            for len in 1..=JOINED_RUN.min(n - 1) {
                let mut i = 0;
                while i + len <= n {
                    let look = awake.now[node(&seq[i])] || awake.now[node(&seq[i + len - 1])];
                    if look
                        && self.or_move_joined(
                            seq, &mut pos, &mut awake, &nbrs, i, len, head, prec, &node,
                        )
                    {
                        improved = true;
                    } else {
                        i += 1;
                    }
                }
            }
            // A closed path moved whole, entered at its best vertex there.
            for i in 0..n {
                let k = node(&seq[i]);
                if awake.now[k]
                    && !wide[k].is_empty()
                    && self.move_closed(seq, &mut pos, &mut awake, &wide[k], i, head, prec, &node)
                {
                    improved = true;
                }
            }
            if self.repick(seq, head, &end) {
                improved = true;
            }
            if !improved {
                break;
            }
        }
    }

    /// Whether reversing seq[i..=j] keeps every pair: no two paths of the
    /// span are a pair. The tour keeps every pair at all times, so what a
    /// path of the span must precede lies after it: past `j`, or in the
    /// span.
    fn may_reverse(
        &self,
        seq: &[Unit],
        pos: &[usize],
        i: usize,
        j: usize,
        prec: &Prec,
        node: &dyn Fn(&Unit) -> usize,
    ) -> bool {
        seq[i..=j]
            .iter()
            .all(|u| prec.later[node(u)].iter().all(|&m| pos[m] > j))
    }

    /// Tries to move seq[i..i+len] next to a neighbour, keeping the
    /// precedence; returns whether it moved.
    #[allow(clippy::too_many_arguments)]
    fn or_move_joined(
        &self,
        seq: &mut [Unit],
        pos: &mut [usize],
        awake: &mut Awake,
        nbrs: &[Vec<usize>],
        i: usize,
        len: usize,
        head: Point,
        prec: &Prec,
        node: &dyn Fn(&Unit) -> usize,
    ) -> bool {
        let end = End { via: &[], to: None };
        let last = i + len - 1;
        let (ei, xl) = (self.entry(&seq[i]), self.exit(&seq[last]));
        let gain = self.removal_gain(seq, i, last, head);
        if gain <= GAIN_MM {
            return false;
        }
        // A run that holds a pair may go in as it runs, not reversed.
        let near = nbrs[node(&seq[i])]
            .iter()
            .chain(nbrs[node(&seq[last])].iter())
            .copied();
        let best = self.best_insertion(
            seq,
            pos,
            near,
            (i, last),
            head,
            &end,
            (ei, xl),
            gain,
            |q, rev| Self::may_move(seq, pos, (i, last), q, rev, prec, node),
        );
        let Some((_, q, rev)) = best else {
            return false;
        };
        Self::place_run(seq, pos, awake, (i, last), q, node, |run| {
            if rev {
                run.reverse();
                for u in run {
                    self.flip(u);
                }
            }
        });
        true
    }

    /// Travel saved by taking seq[i..=last] out of the joined tour (the
    /// legs into and out of it, less the leg that replaces them), mm.
    fn removal_gain(&self, seq: &[Unit], i: usize, last: usize, head: Point) -> f64 {
        let end = End { via: &[], to: None };
        let x = if i == 0 { head } else { self.exit(&seq[i - 1]) };
        let (ei, xl) = (self.entry(&seq[i]), self.exit(&seq[last]));
        x.distance(ei) + self.succ(seq, last, xl, &end) - self.succ(seq, last, x, &end)
    }

    /// Moves the run seq[i..=last] to before position `q` (outside the
    /// run), lets `fix` change it in its new place (reverse it, pick its
    /// entry), renumbers `pos` over the stretch that moved, and wakes the
    /// paths at the legs that changed (both ends of the run in its new
    /// place, and the two paths it left).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn place_run(
        seq: &mut [Unit],
        pos: &mut [usize],
        awake: &mut Awake,
        (i, last): (usize, usize),
        q: usize,
        node: &dyn Fn(&Unit) -> usize,
        fix: impl FnOnce(&mut [Unit]),
    ) {
        let len = last + 1 - i;
        if q > last {
            seq[i..q].rotate_left(len);
        } else {
            seq[q..=last].rotate_right(len);
        }
        let at = if q > last { q - len } else { q };
        fix(&mut seq[at..at + len]);
        let (lo, hi) = (i.min(at), (last + 1).max(at + len));
        for (p, u) in seq.iter().enumerate().take(hi).skip(lo) {
            pos[node(u)] = p;
        }
        awake.wake(seq, at, node);
        awake.wake(seq, at + len, node);
        // Where the run was: the leg that closed the gap now leads into
        // `i` (forward move) or `last + 1` (backward move).
        awake.wake(seq, if q > last { i } else { last + 1 }, node);
    }

    /// Tries to move the closed path at seq[i] between two paths near any
    /// of its vertices (`near`), entered at the vertex that suits the new
    /// place best; returns whether it moved.
    #[allow(clippy::too_many_arguments)]
    fn move_closed(
        &self,
        seq: &mut [Unit],
        pos: &mut [usize],
        awake: &mut Awake,
        near: &[usize],
        i: usize,
        head: Point,
        prec: &Prec,
        node: &dyn Fn(&Unit) -> usize,
    ) -> bool {
        let end = End { via: &[], to: None };
        let pts = &self.nodes[node(&seq[i])].pts;
        let gain = self.removal_gain(seq, i, i, head);
        if gain <= GAIN_MM {
            return false;
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for &v in near {
            let p = pos[v];
            for q in [p, p + 1] {
                if q == i || q == i + 1 {
                    continue;
                }
                let a = if q == 0 { head } else { self.exit(&seq[q - 1]) };
                let b = seq.get(q).map(|u| self.entry(u));
                let to_b = |from: Point| b.map_or_else(|| end.cost(from), |b| from.distance(b));
                let base = to_b(a);
                let mut here: Option<(f64, usize)> = None;
                for (vi, &pt) in pts.iter().enumerate() {
                    let cost = a.distance(pt) + to_b(pt) - base;
                    if here.is_none_or(|(c, _)| cost < c) {
                        here = Some((cost, vi));
                    }
                }
                let Some((cost, vi)) = here else { continue };
                if gain - cost > GAIN_MM
                    && best.is_none_or(|(c, _, _)| cost < c)
                    && Self::may_move(seq, pos, (i, i), q, false, prec, node)
                {
                    best = Some((cost, q, vi));
                }
            }
        }
        let Some((_, q, vi)) = best else {
            return false;
        };
        Self::place_run(seq, pos, awake, (i, i), q, node, |run| {
            if let Unit::Node { e, .. } = &mut run[0] {
                *e = vi;
            }
        });
        true
    }

    /// Whether moving the run seq[i..=last] to before position `q`, the
    /// way it runs now or reversed (`rev`), keeps every pair. The tour
    /// keeps every pair at all times, so what a path of the run must
    /// precede lies after it, and what it must follow lies before it:
    /// moved forward past seq[last+1..q], none of the former may be there;
    /// moved back past seq[q..i], none of the latter. A pair with both
    /// paths in the run (a part's contents and its outline) keeps its
    /// order when the run goes in as it runs, and breaks when reversed.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn may_move(
        seq: &[Unit],
        pos: &[usize],
        (i, last): (usize, usize),
        q: usize,
        rev: bool,
        prec: &Prec,
        node: &dyn Fn(&Unit) -> usize,
    ) -> bool {
        let inside = |m: usize| !rev && (i..=last).contains(&pos[m]);
        seq[i..=last].iter().all(|u| {
            let k = node(u);
            if q > last {
                prec.later[k].iter().all(|&m| pos[m] >= q || inside(m))
            } else {
                prec.earlier[k].iter().all(|&m| pos[m] < q || inside(m))
            }
        })
    }
}

impl Planner<'_> {
    /// Nearest neighbour over every path of one phase at once, from `head`:
    /// a path becomes a candidate once everything that must run before it
    /// has run (an outline once its contents are cut), so the tour may
    /// finish a part's outline after starting on the next part's contents.
    pub(super) fn nearest_joined(
        &self,
        phase: u8,
        head: &mut Point,
        prec: &Prec,
        done: &mut [bool],
    ) -> Vec<Unit> {
        let mine = |k: usize| self.nodes[k].phase == phase;
        let mut waiting: Vec<usize> = (0..self.nodes.len())
            .map(|k| prec.earlier[k].iter().filter(|&&m| !done[m]).count())
            .collect();
        let owners: Vec<Vec<Point>> = (0..self.nodes.len())
            .map(|k| {
                if mine(k) && !done[k] {
                    self.nodes[k].pts.clone()
                } else {
                    Vec::new()
                }
            })
            .collect();
        let mut grid = Grid::new(&owners);
        for k in 0..self.nodes.len() {
            if mine(k) && !done[k] && waiting[k] == 0 {
                grid.set(k, true);
            }
        }
        let mut out = Vec::new();
        while let Some((k, e)) = grid.nearest(*head) {
            grid.set(k, false);
            done[k] = true;
            let u = Unit::Node { node: k, e };
            *head = self.exit(&u);
            out.push(u);
            for &m in &prec.later[k] {
                waiting[m] -= 1;
                if waiting[m] == 0 && mine(m) && !done[m] {
                    grid.set(m, true);
                }
            }
        }
        out
    }
}
