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
//!
//! After the rounds, kicks leave the local optimum they end in
//! ([`Search::kicks`]): each swaps two short stretches of the tour, the
//! moves then run around what changed, and the kick is kept only if the
//! tour ends shorter, else taken back.

use super::grid::Grid;
use super::tour::Planner;
use super::{Container, End, Node, Unit, GAIN_MM};
use kurbo::Point;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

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
/// Longest stretch a kick swaps (30 rather than 15 takes 1.3 % off the
/// 50-copy panel's travel for a third more time; 50 no more).
const KICK_STRETCH: usize = 30;
/// One kick per this many paths of the joined tour, up to
/// [`KICKS_MAX`]. On the 50-copy panel (7,400 paths) a kick every 4
/// paths takes 2.9 % off the travel, every 2 paths 3.5 %, every path
/// 4.0 %, two a path 4.5 %, each step doubling the time the kicks take.
const KICK_EVERY: usize = 2;
/// Kicks on a small sheet: this many per path, up to [`SMALL_KICKS`].
/// They are cheap there and the tour is short, so each counts: one
/// oscillator (148 paths) plans 556.4 mm with one kick for two paths,
/// 549.7 mm with 500 kicks, 546.9 mm with 740 (5 a path) and no less with
/// 2,000.
const SMALL_KICKS_PER_PATH: usize = 5;
/// Kicks on a small sheet at most (more than [`KICK_EVERY`] gives from
/// 2,000 paths on).
const SMALL_KICKS: usize = 1000;
/// Kicks on a large sheet at most, so that the time they take stops
/// growing with the sheet.
const KICKS_MAX: usize = 4000;
/// Paths per piece of the tour that the kicks work on at once, at most.
/// A piece's moves stay in it, which costs travel where the tour passes
/// one place twice: the 50-copy panel (7,400 paths) in one piece ends at
/// 27.71 m, in two at 27.78 m, in four at 27.97 m; 50 copies in a grid
/// lose nothing (31.01 to 31.06 m in two pieces, at half the time).
const PIECE: usize = 8000;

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
    /// By node: to be looked at in the next round (after the rounds:
    /// waiting in `queue`).
    pub(super) next: Vec<bool>,
    /// The nodes woken since the round began, each once.
    pub(super) queue: Vec<usize>,
}

impl Awake {
    /// Every one of `nodes` paths awake for the first round.
    pub(super) fn all(nodes: usize) -> Awake {
        Awake {
            now: vec![true; nodes],
            next: vec![false; nodes],
            queue: Vec::new(),
        }
    }

    /// Wakes the two paths of the leg into position `p` of `seq` (the
    /// paths at `p - 1` and `p`, those that exist) for the rest of this
    /// round and the next.
    pub(super) fn wake(&mut self, seq: &[Unit], p: usize, node: &dyn Fn(&Unit) -> usize) {
        for u in &seq[p.saturating_sub(1)..(p + 1).min(seq.len())] {
            let k = node(u);
            self.now[k] = true;
            if !self.next[k] {
                self.next[k] = true;
                self.queue.push(k);
            }
        }
    }

    /// Starts the next round; returns whether any path is awake in it.
    pub(super) fn turn(&mut self) -> bool {
        std::mem::swap(&mut self.now, &mut self.next);
        self.next.fill(false);
        self.queue.clear();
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

/// What the search changed since a kick, so that a kick that does not
/// pay can be taken back: each stretch of the tour as it was before a
/// move rewrote it, in the order of the moves.
#[derive(Default)]
pub(super) struct Undo {
    /// Whether moves are recorded (only while a kick is on trial).
    pub(super) on: bool,
    /// (first position, the stretch as it was).
    pub(super) saved: Vec<(usize, Vec<Unit>)>,
}

/// The node of a unit of the joined tour.
fn node(u: &Unit) -> usize {
    match *u {
        Unit::Node { node, .. } => node,
        Unit::Block { .. } => unreachable!("the joined tour holds paths only"),
    }
}

/// The search over one joined tour: the tour, where each path stands in
/// it, the neighbour lists, and which paths are awake.
pub(super) struct Search<'s, 'p> {
    pl: &'s Planner<'p>,
    prec: &'s Prec,
    head: Point,
    /// Where the tour goes after its last path (the entry of the path
    /// that follows this piece of a longer tour), or `None`: a free end.
    tail: Option<Point>,
    pub(super) seq: &'s mut [Unit],
    /// By node: its position in `seq` (`usize::MAX` for a node outside
    /// it).
    pub(super) pos: Vec<usize>,
    /// By node: the nearest paths.
    nbrs: Vec<Vec<usize>>,
    /// By node of a closed path: the paths near any of its vertices.
    wide: Vec<Vec<usize>>,
    pub(super) awake: Awake,
    pub(super) undo: Undo,
}

impl Planner<'_> {
    /// Or-opt and 2-opt over `seq` (nodes only, from `head` to a free end)
    /// keeping the precedence of `prec`, then kicks ([`kicks_for`]), each
    /// kept only if the search after it ends shorter.
    pub(super) fn improve_joined(&self, seq: &mut [Unit], head: Point, prec: &Prec) {
        if seq.len() < 3 {
            return;
        }
        Search::new(self, prec, head, None, seq).rounds();
        self.kick_pieces(seq, head, prec, PIECE);
    }

    /// The kicks on pieces of the tour at once, on all cores: pieces of
    /// at most `piece` paths ([`PIECE`]), with one path pinned between each two. A
    /// piece runs from the pinned path before it (or the head) to the
    /// entry of the one after it (or a free end), so the moves in a piece
    /// see every leg they change, and the pieces never touch. The pieces
    /// depend on the tour's length alone, so the result does not depend on
    /// the threads. A pair across pieces keeps its order, since no path
    /// leaves its piece; a move in a piece that would carry a path back
    /// past what it must follow in an earlier piece is refused, as that
    /// path's position there is unknown.
    pub(super) fn kick_pieces(&self, seq: &mut [Unit], head: Point, prec: &Prec, piece: usize) {
        use rayon::prelude::*;
        let n = seq.len();
        let pieces = n.div_ceil(piece).max(1);
        let kicks = kicks_for(n) / pieces;
        let len = n.div_ceil(pieces);
        let mut work: Vec<(&mut [Unit], Point, Option<Point>)> = Vec::with_capacity(pieces);
        let (mut rest, mut from) = (seq, head);
        while rest.len() > len {
            let (piece, after) = rest.split_at_mut(len - 1);
            let (pin, after) = after.split_at_mut(1);
            work.push((piece, from, Some(self.entry(&pin[0]))));
            from = self.exit(&pin[0]);
            rest = after;
        }
        work.push((rest, from, None));
        work.into_par_iter().for_each(|(piece, from, tail)| {
            if piece.len() >= 3 {
                Search::new(self, prec, from, tail, piece).kicks(kicks);
            }
        });
    }
}

/// Kicks for a joined tour of `n` paths.
pub(super) fn kicks_for(n: usize) -> usize {
    (n / KICK_EVERY)
        .max((n * SMALL_KICKS_PER_PATH).min(SMALL_KICKS))
        .min(KICKS_MAX)
}

impl<'s, 'p> Search<'s, 'p> {
    pub(super) fn new(
        pl: &'s Planner<'p>,
        prec: &'s Prec,
        head: Point,
        tail: Option<Point>,
        seq: &'s mut [Unit],
    ) -> Self {
        let n = seq.len();
        // A closed path stands where it is entered (an outline's first
        // vertex may be a part's length away), an open one at its middle.
        let reps: Vec<(Point, usize)> = seq
            .iter()
            .map(|u| {
                let k = node(u);
                let p = if pl.nodes[k].closed {
                    pl.entry(u)
                } else {
                    pl.rep(u)
                };
                (p, k)
            })
            .collect();
        let k = NEIGHBOURS.min(n - 1);
        // Neighbour lists by node.
        let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); pl.nodes.len()];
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
        let mut wide: Vec<Vec<usize>> = vec![Vec::new(); pl.nodes.len()];
        for (o, r) in reps.iter().enumerate() {
            let nd = &pl.nodes[r.1];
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
        let mut pos: Vec<usize> = vec![usize::MAX; pl.nodes.len()];
        for (p, u) in seq.iter().enumerate() {
            pos[node(u)] = p;
        }
        Search {
            pl,
            prec,
            head,
            tail,
            seq,
            pos,
            nbrs,
            wide,
            awake: Awake::all(pl.nodes.len()),
            undo: Undo::default(),
        }
    }

    /// What the tour's last path moves on to.
    fn end(&self) -> End<'static> {
        End {
            via: &[],
            to: self.tail,
        }
    }

    /// Rounds over the tour until no move pays: 2-opt, Or-opt, closed
    /// paths moved whole, entries re-picked.
    pub(super) fn rounds(&mut self) {
        let n = self.seq.len();
        let end = self.end();
        for round in 0..GLOBAL_ROUNDS {
            if round > 0 && !self.awake.turn() {
                break;
            }
            let mut improved = false;
            // 2-opt: reverse seq[i..=j].
            for i in 0..n {
                let now = &self.awake.now;
                if (now[node(&self.seq[i])] || i > 0 && now[node(&self.seq[i - 1])])
                    && self.two_opt(i) > 0.0
                {
                    improved = true;
                }
            }
            // Or-opt: move a run of paths next to a neighbour, either way.
            for len in 1..=JOINED_RUN.min(n - 1) {
                let mut i = 0;
                while i + len <= n {
                    let now = &self.awake.now;
                    let look = now[node(&self.seq[i])] || now[node(&self.seq[i + len - 1])];
                    if look && self.or_move(i, len) > 0.0 {
                        improved = true;
                    } else {
                        i += 1;
                    }
                }
            }
            // A closed path moved whole, entered at its best vertex there.
            for i in 0..n {
                let k = node(&self.seq[i]);
                if self.awake.now[k] && self.move_closed(i) > 0.0 {
                    improved = true;
                }
            }
            if self.pl.repick(self.seq, self.head, &end) {
                improved = true;
            }
            if !improved {
                break;
            }
        }
    }

    /// Iterated local search: `count` kicks, each swapping two short
    /// stretches of the tour that lie next to each other (a double
    /// bridge: 2-opt cannot undo it, Or-opt only a stretch of 16 or
    /// less), then the moves around its legs until none pays. Kept only if
    /// the tour ends shorter, else taken back, so the travel never grows.
    /// The kicks are drawn from a fixed seed: the same tour gives the same
    /// result.
    pub(super) fn kicks(&mut self, count: usize) {
        let n = self.seq.len();
        // Two stretches and at least as much again around them.
        let stretch = KICK_STRETCH.min(n / 4);
        if stretch == 0 {
            return;
        }
        self.awake.next.fill(false);
        self.awake.queue.clear();
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        for _ in 0..count {
            let l1 = rng.random_range(1..=stretch);
            let l2 = rng.random_range(1..=stretch);
            let a = rng.random_range(0..=n - l1 - l2);
            self.undo.on = true;
            self.undo.saved.clear();
            if let Some(added) = self.kick(a, l1, l2) {
                let gain = self.descend();
                if added - gain >= -GAIN_MM {
                    self.take_back();
                }
            }
            self.undo.on = false;
        }
    }

    /// Swaps seq[a..a+l1] with the `l2` paths after it, unless that
    /// breaks a pair (nothing of the first stretch may have to precede
    /// anything of the second), and wakes the paths of the three legs it
    /// changed. Returns the travel the swap adds, mm (`None`: refused).
    pub(super) fn kick(&mut self, a: usize, l1: usize, l2: usize) -> Option<f64> {
        let (b, c) = (a + l1, a + l1 + l2);
        let (pl, prec, pos, seq) = (self.pl, self.prec, &self.pos, &*self.seq);
        let keeps = seq[a..b].iter().all(|u| {
            prec.later[node(u)]
                .iter()
                .all(|&m| !(b..c).contains(&pos[m]))
        });
        if !keeps {
            return None;
        }
        let x = pl.exit_before(seq, a, self.head);
        let end = self.end();
        let to_c = |from: Point| {
            seq.get(c)
                .map_or_else(|| end.cost(from), |u| from.distance(pl.entry(u)))
        };
        let (xb, xc) = (pl.exit(&seq[b - 1]), pl.exit(&seq[c - 1]));
        let (ea, eb) = (pl.entry(&seq[a]), pl.entry(&seq[b]));
        let old = x.distance(ea) + xb.distance(eb) + to_c(xc);
        let new = x.distance(eb) + xc.distance(ea) + to_c(xb);
        self.save(a, c);
        self.seq[a..c].rotate_left(l1);
        self.renumber(a, c);
        for p in [a, a + l2, c] {
            self.awake.wake(self.seq, p, &node);
        }
        Some(new - old)
    }

    /// The moves around every awake path, one path at a time, until none
    /// is awake; returns the travel they saved, mm.
    pub(super) fn descend(&mut self) -> f64 {
        let mut total = 0.0;
        while let Some(k) = self.awake.queue.pop() {
            self.awake.next[k] = false;
            loop {
                let g = self.improve_at(self.pos[k]);
                if g <= 0.0 {
                    break;
                }
                total += g;
            }
        }
        total
    }

    /// The first move that pays at the path in position `p`: a reversal
    /// starting at either of its legs, a run starting or ending there
    /// moved, the path moved whole, its entry re-picked. Returns the
    /// travel saved, mm (0 if none).
    fn improve_at(&mut self, p: usize) -> f64 {
        let n = self.seq.len();
        for i in [p, p + 1] {
            if i < n {
                let g = self.two_opt(i);
                if g > 0.0 {
                    return g;
                }
            }
        }
        for len in 1..=JOINED_RUN.min(n - 1) {
            if p + len <= n {
                let g = self.or_move(p, len);
                if g > 0.0 {
                    return g;
                }
            }
            if len > 1 && p + 1 >= len {
                let g = self.or_move(p + 1 - len, len);
                if g > 0.0 {
                    return g;
                }
            }
        }
        let g = self.move_closed(p);
        if g > 0.0 {
            return g;
        }
        self.repick_at(p)
    }

    /// Moves the run seq[i..=last] to before position `q` with
    /// [`Planner::place_run`], recording first the stretch it rewrites.
    fn move_run(&mut self, (i, last): (usize, usize), q: usize, fix: impl FnOnce(&mut [Unit])) {
        self.save(i.min(q), (last + 1).max(q));
        Planner::place_run(
            self.seq,
            &mut self.pos,
            &mut self.awake,
            (i, last),
            q,
            &node,
            fix,
        );
    }

    /// Sets the positions of the paths in seq[lo..hi].
    fn renumber(&mut self, lo: usize, hi: usize) {
        for p in lo..hi {
            self.pos[node(&self.seq[p])] = p;
        }
    }

    /// Records seq[lo..hi] before a move rewrites it (while a kick is on
    /// trial).
    fn save(&mut self, lo: usize, hi: usize) {
        if self.undo.on {
            self.undo.saved.push((lo, self.seq[lo..hi].to_vec()));
        }
    }

    /// Takes back every move since the kick, last first.
    pub(super) fn take_back(&mut self) {
        while let Some((lo, run)) = self.undo.saved.pop() {
            let hi = lo + run.len();
            self.seq[lo..hi].copy_from_slice(&run);
            self.renumber(lo, hi);
        }
    }

    /// The first 2-opt move that pays from the leg into position `i`:
    /// reverse seq[i..=j] for a `j` whose path's successor is near
    /// seq[i], or whose path is near seq[i-1]. Returns the travel saved.
    fn two_opt(&mut self, i: usize) -> f64 {
        let (pl, seq, pos) = (self.pl, &*self.seq, &self.pos);
        let end = self.end();
        let x = pl.exit_before(seq, i, self.head);
        let ei = pl.entry(&seq[i]);
        // Where seq[i]'s neighbours stand, one back (the reversal then
        // ends before them), and where seq[i-1]'s stand.
        let from_next = self.nbrs[node(&seq[i])]
            .iter()
            .map(|&v| pos[v])
            .filter(|&p| p > 0)
            .map(|p| p - 1);
        let from_prev = match i {
            0 => &[][..],
            _ => &self.nbrs[node(&seq[i - 1])][..],
        };
        let cands = from_next.chain(from_prev.iter().map(|&v| pos[v]));
        for j in cands {
            if j <= i || j - i >= MAX_REVERSAL {
                continue;
            }
            let xj = pl.exit(&seq[j]);
            let old = x.distance(ei) + pl.succ(seq, j, xj, &end);
            let new = x.distance(xj) + pl.succ(seq, j, ei, &end);
            if new < old - GAIN_MM && self.may_reverse(i, j) {
                self.save(i, j + 1);
                self.seq[i..=j].reverse();
                for p in i..=j {
                    pl.flip(&mut self.seq[p]);
                    self.pos[node(&self.seq[p])] = p;
                }
                self.awake.wake(self.seq, i, &node);
                self.awake.wake(self.seq, j + 1, &node);
                return old - new;
            }
        }
        0.0
    }

    /// Whether reversing seq[i..=j] keeps every pair: no two paths of the
    /// span are a pair. The tour keeps every pair at all times, so what a
    /// path of the span must precede lies after it: past `j`, or in the
    /// span.
    fn may_reverse(&self, i: usize, j: usize) -> bool {
        self.seq[i..=j]
            .iter()
            .all(|u| self.prec.later[node(u)].iter().all(|&m| self.pos[m] > j))
    }

    /// Tries to move seq[i..i+len] next to a neighbour, keeping the
    /// precedence; returns the travel saved, mm (0 if it did not move).
    fn or_move(&mut self, i: usize, len: usize) -> f64 {
        let end = self.end();
        let (pl, seq, pos, prec) = (self.pl, &*self.seq, &self.pos, self.prec);
        let last = i + len - 1;
        let (ei, xl) = (pl.entry(&seq[i]), pl.exit(&seq[last]));
        let gain = self.removal_gain(i, last);
        if gain <= GAIN_MM {
            return 0.0;
        }
        // A run that holds a pair may go in as it runs, not reversed.
        let near = self.nbrs[node(&seq[i])]
            .iter()
            .chain(self.nbrs[node(&seq[last])].iter())
            .copied();
        let best = pl.best_insertion(
            seq,
            pos,
            near,
            (i, last),
            self.head,
            &end,
            (ei, xl),
            gain,
            |q, rev| Planner::may_move(seq, pos, (i, last), q, rev, prec, &node),
        );
        let Some((cost, q, rev)) = best else {
            return 0.0;
        };
        self.move_run((i, last), q, |run| {
            if rev {
                run.reverse();
                for u in run {
                    pl.flip(u);
                }
            }
        });
        gain - cost
    }

    /// Travel saved by taking seq[i..=last] out of the joined tour (the
    /// legs into and out of it, less the leg that replaces them), mm.
    fn removal_gain(&self, i: usize, last: usize) -> f64 {
        let (pl, seq) = (self.pl, &*self.seq);
        let end = self.end();
        let x = pl.exit_before(seq, i, self.head);
        let (ei, xl) = (pl.entry(&seq[i]), pl.exit(&seq[last]));
        x.distance(ei) + pl.succ(seq, last, xl, &end) - pl.succ(seq, last, x, &end)
    }

    /// Tries to move the closed path at seq[i] between two paths near any
    /// of its vertices, entered at the vertex that suits the new place
    /// best; returns the travel saved, mm (0 if it did not move).
    fn move_closed(&mut self, i: usize) -> f64 {
        let (pl, seq, pos, prec) = (self.pl, &*self.seq, &self.pos, self.prec);
        let near = &self.wide[node(&seq[i])];
        if near.is_empty() {
            return 0.0;
        }
        let end = self.end();
        let pts = &pl.nodes[node(&seq[i])].pts;
        let gain = self.removal_gain(i, i);
        if gain <= GAIN_MM {
            return 0.0;
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for &v in near {
            let p = pos[v];
            for q in [p, p + 1] {
                if q == i || q == i + 1 {
                    continue;
                }
                let a = pl.exit_before(seq, q, self.head);
                let b = seq.get(q).map(|u| pl.entry(u));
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
                    && Planner::may_move(seq, pos, (i, i), q, false, prec, &node)
                {
                    best = Some((cost, q, vi));
                }
            }
        }
        let Some((cost, q, vi)) = best else {
            return 0.0;
        };
        self.move_run((i, i), q, |run| {
            if let Unit::Node { e, .. } = &mut run[0] {
                *e = vi;
            }
        });
        gain - cost
    }

    /// Re-picks the entry of the closed path at seq[p] between its
    /// neighbours; returns the travel saved, mm (0 if it kept its entry).
    fn repick_at(&mut self, p: usize) -> f64 {
        let (pl, seq) = (self.pl, &*self.seq);
        let Unit::Node { node: k, e } = seq[p] else {
            return 0.0;
        };
        let nd = &pl.nodes[k];
        if !nd.closed {
            return 0.0;
        }
        let prev = pl.exit_before(seq, p, self.head);
        let next = seq.get(p + 1).map(|u| pl.entry(u));
        let end = self.end();
        let cost =
            |q: Point| prev.distance(q) + next.map_or_else(|| end.cost(q), |x| q.distance(x));
        let mut best = (cost(nd.pts[e]), e);
        let was = best.0;
        for (v, &q) in nd.pts.iter().enumerate() {
            let c = cost(q);
            if c < best.0 - GAIN_MM {
                best = (c, v);
            }
        }
        if best.1 == e {
            return 0.0;
        }
        self.save(p, p + 1);
        self.seq[p] = Unit::Node { node: k, e: best.1 };
        self.awake.wake(self.seq, p, &node);
        self.awake.wake(self.seq, p + 1, &node);
        was - best.0
    }
}

impl Planner<'_> {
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
