//! Cut order within each layer group (document order: engrave, folds,
//! inner cuts, outline, annotations), so every hole is cut before the
//! outline around it and the part never moves before its holes are done.
//!
//! Within a group: nearest neighbour from the current head position, then
//! 2-opt (reverse a run when that shortens travel; open paths flip, closed
//! contours enter and leave at the same vertex), then each closed contour's
//! entry vertex is re-picked to shorten its two travel moves. Every step
//! only accepts improvements, so travel is never longer than the plain
//! nearest-neighbour order, which is also returned as a baseline.

use super::LAYER_ORDER;
use super::{FabPath, Item};
use kurbo::Point;

fn nearest_vertex(p: &FabPath, from: Point) -> usize {
    let mut best = (f64::INFINITY, 0);
    for (k, v) in p.vertices.iter().enumerate() {
        let d = v.p.distance(from);
        if d < best.0 - 1e-12 {
            best = (d, k);
        }
    }
    best.1
}

/// Orients `p` to start as near `from` as possible; returns the entry
/// distance.
fn enter(p: &FabPath, from: Point) -> (FabPath, f64) {
    if p.closed {
        let k = nearest_vertex(p, from);
        let q = p.rotated(k);
        let d = q.start().distance(from);
        (q, d)
    } else {
        let (da, db) = (p.start().distance(from), p.end().distance(from));
        if db < da - 1e-12 {
            (p.reversed(), db)
        } else {
            (p.clone(), da)
        }
    }
}

/// Greedy nearest neighbour from `head`: (ordered items, travel, new head).
fn greedy(mut left: Vec<Item>, mut head: Point) -> (Vec<Item>, f64, Point) {
    let mut out = Vec::with_capacity(left.len());
    let mut travel = 0.0;
    while !left.is_empty() {
        let mut best = (f64::INFINITY, 0usize);
        for (i, it) in left.iter().enumerate() {
            let d = enter(&it.path, head).1;
            if d < best.0 - 1e-12 {
                best = (d, i);
            }
        }
        let mut it = left.remove(best.1);
        let (p, d) = enter(&it.path, head);
        it.path = p;
        travel += d;
        head = it.path.end();
        out.push(it);
    }
    (out, travel, head)
}

fn travel_of(items: &[Item], head: Point) -> f64 {
    let mut h = head;
    let mut t = 0.0;
    for it in items {
        t += h.distance(it.path.start());
        h = it.path.end();
    }
    t
}

/// 2-opt over the sequence starting from `head`.
fn two_opt(items: &mut [Item], head: Point) {
    let n = items.len();
    if n < 3 {
        return;
    }
    let mut improved = true;
    let mut rounds = 0;
    while improved && rounds < 50 {
        improved = false;
        rounds += 1;
        for i in 0..n - 1 {
            let before = if i == 0 {
                head
            } else {
                items[i - 1].path.end()
            };
            for j in i + 1..n {
                let s_i = items[i].path.start();
                let e_j = items[j].path.end();
                let old = before.distance(s_i)
                    + if j + 1 < n {
                        e_j.distance(items[j + 1].path.start())
                    } else {
                        0.0
                    };
                let new = before.distance(e_j)
                    + if j + 1 < n {
                        s_i.distance(items[j + 1].path.start())
                    } else {
                        0.0
                    };
                if new < old - 1e-9 {
                    items[i..=j].reverse();
                    for it in &mut items[i..=j] {
                        if !it.path.closed {
                            it.path = it.path.reversed();
                        }
                    }
                    improved = true;
                }
            }
        }
    }
}

/// Re-picks each closed contour's entry vertex between its neighbours.
fn repick(items: &mut [Item], head: Point) {
    for i in 0..items.len() {
        if !items[i].path.closed {
            continue;
        }
        let prev = if i == 0 {
            head
        } else {
            items[i - 1].path.end()
        };
        let next = items.get(i + 1).map(|n| n.path.start());
        let cost = |p: Point| prev.distance(p) + next.map_or(0.0, |q| p.distance(q));
        let cur = cost(items[i].path.start());
        let mut best = (cur, 0usize);
        for (k, v) in items[i].path.vertices.iter().enumerate() {
            let c = cost(v.p);
            if c < best.0 - 1e-9 {
                best = (c, k);
            }
        }
        if best.1 != 0 {
            items[i].path = items[i].path.rotated(best.1);
        }
    }
}

/// Orders items group by group: (items, travel, greedy baseline travel).
#[must_use]
pub fn order(items: Vec<Item>, start: Point) -> (Vec<Item>, f64, f64) {
    let mut head = start;
    let mut greedy_head = start;
    let mut out = Vec::with_capacity(items.len());
    let mut plain = Vec::with_capacity(items.len());
    let (mut travel, mut baseline) = (0.0, 0.0);
    for layer in LAYER_ORDER {
        let group: Vec<Item> = items.iter().filter(|i| i.layer == layer).cloned().collect();
        if group.is_empty() {
            continue;
        }
        let (g_items, g_travel, g_head) = greedy(group, greedy_head);
        baseline += g_travel;
        greedy_head = g_head;
        let (mut mine, _, _) = greedy(g_items.clone(), head);
        plain.extend(g_items);
        two_opt(&mut mine, head);
        repick(&mut mine, head);
        let t = travel_of(&mine, head);
        travel += t;
        head = mine.last().map_or(head, |i| i.path.end());
        out.extend(mine);
    }
    // Groups start where the previous one ended, so improvements can move
    // later groups' starts; never return worse than the baseline.
    if travel > baseline {
        return (plain, baseline, baseline);
    }
    (out, travel, baseline)
}
