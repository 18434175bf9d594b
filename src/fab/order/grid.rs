//! Nearest point among the ones still waiting: a uniform grid of cells.
//!
//! Nearest neighbour takes a point and drops every point of its owner
//! (a path's vertices, a block's two ends) at each step. An R-tree
//! rebalances on each removal, which was most of the planning time on a
//! large sheet; here a point is registered once, and an owner is switched
//! on and off in constant time (a count per cell keeps empty cells out of
//! the search). Written here because the spatial crates at hand (rstar,
//! kiddo) rebuild or rebalance on removal.

use kurbo::Point;

/// Points grouped by owner, indexed by cell, each owner on or off.
pub(super) struct Grid {
    origin: Point,
    /// Cell side, mm.
    cell_mm: f64,
    nx: usize,
    ny: usize,
    /// Points of cell `c`: `ids[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    ids: Vec<u32>,
    /// Points that are on, per cell.
    live: Vec<u32>,
    /// Per point: position, owner, index within the owner, cell.
    pts: Vec<Point>,
    owner: Vec<u32>,
    index: Vec<u32>,
    cell: Vec<u32>,
    /// Per owner: its first point (an owner's points are consecutive) and
    /// whether it is on.
    first: Vec<u32>,
    on: Vec<bool>,
    /// Owners on.
    live_owners: usize,
}

impl Grid {
    /// A grid over `owners`' points (owner `o` has the points
    /// `owners[o]`), every owner off. About two points a cell.
    pub(super) fn new(owners: &[Vec<Point>]) -> Grid {
        let mut first = Vec::with_capacity(owners.len() + 1);
        let mut pts = Vec::new();
        let mut owner = Vec::new();
        let mut index = Vec::new();
        for (o, ps) in owners.iter().enumerate() {
            first.push(pts.len() as u32);
            for (k, &p) in ps.iter().enumerate() {
                pts.push(p);
                owner.push(o as u32);
                index.push(k as u32);
            }
        }
        first.push(pts.len() as u32);
        let n = pts.len().max(1);
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in &pts {
            x0 = x0.min(p.x);
            y0 = y0.min(p.y);
            x1 = x1.max(p.x);
            y1 = y1.max(p.y);
        }
        if pts.is_empty() {
            (x0, y0, x1, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (w, h) = ((x1 - x0).max(1e-6), (y1 - y0).max(1e-6));
        // Cells of about two points each, no thinner than the sheet allows.
        let cell_mm = ((w * h * 2.0) / n as f64)
            .sqrt()
            .max(w.max(h) / n as f64)
            .max(1e-6);
        let nx = ((w / cell_mm).floor() as usize + 1).min(n + 1);
        let ny = ((h / cell_mm).floor() as usize + 1).min(n + 1);
        let origin = Point::new(x0, y0);
        let mut g = Grid {
            origin,
            cell_mm,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            ids: vec![0; pts.len()],
            live: vec![0; nx * ny],
            cell: vec![0; pts.len()],
            pts,
            owner,
            index,
            first,
            on: vec![false; owners.len()],
            live_owners: 0,
        };
        // Counting sort of the points by cell.
        for i in 0..g.pts.len() {
            let (cx, cy) = g.cell_of(g.pts[i]);
            let c = cy * nx + cx;
            g.cell[i] = c as u32;
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for i in 0..g.pts.len() {
            let c = g.cell[i] as usize;
            g.ids[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        g
    }

    fn cell_of(&self, p: Point) -> (usize, usize) {
        let f = |v: f64, o: f64, n: usize| -> usize {
            let k = ((v - o) / self.cell_mm).floor();
            if k.is_nan() || k < 0.0 {
                0
            } else {
                (k as usize).min(n - 1)
            }
        };
        (
            f(p.x, self.origin.x, self.nx),
            f(p.y, self.origin.y, self.ny),
        )
    }

    /// Switches owner `o` on or off.
    pub(super) fn set(&mut self, o: usize, on: bool) {
        if self.on[o] == on {
            return;
        }
        self.on[o] = on;
        if on {
            self.live_owners += 1;
        } else {
            self.live_owners -= 1;
        }
        for i in self.first[o]..self.first[o + 1] {
            let c = self.cell[i as usize] as usize;
            if on {
                self.live[c] += 1;
            } else {
                self.live[c] -= 1;
            }
        }
    }

    /// The point of an owner that is on nearest to `q`, as (owner, index
    /// within the owner); ties go to the lower point number, so the answer
    /// does not depend on the search order.
    pub(super) fn nearest(&self, q: Point) -> Option<(usize, usize)> {
        if self.live_owners == 0 {
            return None;
        }
        let (cx, cy) = self.cell_of(q);
        let mut best: Option<(f64, u32)> = None;
        let reach = self.nx.max(self.ny);
        for r in 0..=reach {
            // The cells at Chebyshev distance r from (cx, cy).
            let (lo_y, hi_y) = (cy as isize - r as isize, cy + r);
            let (lo_x, hi_x) = (cx as isize - r as isize, cx + r);
            for y in lo_y.max(0) as usize..=hi_y.min(self.ny - 1) {
                let edge_row = y as isize == lo_y || y == hi_y;
                let mut x = lo_x.max(0) as usize;
                while x <= hi_x.min(self.nx - 1) {
                    let c = y * self.nx + x;
                    if self.live[c] > 0 {
                        for &i in &self.ids[self.start[c] as usize..self.start[c + 1] as usize] {
                            if !self.on[self.owner[i as usize] as usize] {
                                continue;
                            }
                            let d = self.pts[i as usize].distance_squared(q);
                            if best.is_none_or(|(bd, bi)| d < bd || (d == bd && i < bi)) {
                                best = Some((d, i));
                            }
                        }
                    }
                    // Inside the ring only its two side cells count.
                    if edge_row || x == hi_x {
                        x += 1;
                    } else {
                        x = hi_x.min(self.nx - 1).max(x + 1);
                    }
                }
            }
            // Every point beyond ring r is at least r cells away.
            let bound = r as f64 * self.cell_mm;
            if best.is_some_and(|(d, _)| d <= bound * bound) {
                break;
            }
        }
        best.map(|(_, i)| {
            (
                self.owner[i as usize] as usize,
                self.index[i as usize] as usize,
            )
        })
    }

    /// The `k` owners that are on nearest to `q` (each by its nearest
    /// point), nearest first, leaving out `skip`; ties go to the lower
    /// point number.
    pub(super) fn k_nearest(&self, q: Point, k: usize, skip: usize) -> Vec<usize> {
        // (squared distance, point, owner), sorted; at most k, one per owner.
        let mut best: Vec<(f64, u32, usize)> = Vec::with_capacity(k + 1);
        if k == 0 {
            return Vec::new();
        }
        let (cx, cy) = self.cell_of(q);
        let reach = self.nx.max(self.ny);
        for r in 0..=reach {
            let (lo_y, hi_y) = (cy as isize - r as isize, cy + r);
            let (lo_x, hi_x) = (cx as isize - r as isize, cx + r);
            for y in lo_y.max(0) as usize..=hi_y.min(self.ny - 1) {
                let edge_row = y as isize == lo_y || y == hi_y;
                let mut x = lo_x.max(0) as usize;
                while x <= hi_x.min(self.nx - 1) {
                    let c = y * self.nx + x;
                    if self.live[c] > 0 {
                        for &i in &self.ids[self.start[c] as usize..self.start[c + 1] as usize] {
                            let o = self.owner[i as usize] as usize;
                            if o == skip || !self.on[o] {
                                continue;
                            }
                            let key = (self.pts[i as usize].distance_squared(q), i);
                            if let Some(at) = best.iter().position(|b| b.2 == o) {
                                if key >= (best[at].0, best[at].1) {
                                    continue;
                                }
                                best.remove(at);
                            } else if best.len() == k && key >= (best[k - 1].0, best[k - 1].1) {
                                continue;
                            }
                            let at = best.partition_point(|b| (b.0, b.1) < key);
                            best.insert(at, (key.0, key.1, o));
                            best.truncate(k);
                        }
                    }
                    if edge_row || x == hi_x {
                        x += 1;
                    } else {
                        x = hi_x.min(self.nx - 1).max(x + 1);
                    }
                }
            }
            let bound = r as f64 * self.cell_mm;
            if best.len() == k && best[k - 1].0 <= bound * bound {
                break;
            }
        }
        best.into_iter().map(|b| b.2).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Grid;
    use kurbo::Point;

    /// The grid's answer is the brute-force nearest point among the owners
    /// on, with ties to the lower point number, as owners go off one by one.
    #[test]
    fn nearest_equals_the_scan_of_every_point() {
        let mut s: u64 = 0x2545_f491_4f6c_dd1d;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 10_000) as f64 / 100.0
        };
        // Clusters and a far outlier, points in common, a duplicate.
        let mut owners: Vec<Vec<Point>> = (0..300)
            .map(|k| {
                let n = 1 + k % 4;
                (0..n).map(|_| Point::new(rnd(), rnd() * 0.3)).collect()
            })
            .collect();
        owners.push(vec![Point::new(900.0, -400.0)]);
        owners.push(vec![owners[0][0]]);
        let mut g = Grid::new(&owners);
        let mut on = vec![true; owners.len()];
        for o in 0..owners.len() {
            g.set(o, true);
        }
        let mut q = Point::new(-5.0, 3.0);
        let mut taken = 0;
        while let Some((o, k)) = g.nearest(q) {
            let mut want: Option<(f64, usize, usize)> = None;
            let mut id = 0;
            for (oo, ps) in owners.iter().enumerate() {
                for (kk, p) in ps.iter().enumerate() {
                    let d = p.distance_squared(q);
                    if on[oo] && want.is_none_or(|(wd, _, _)| d < wd) {
                        want = Some((d, oo, kk));
                    }
                    id += 1;
                }
            }
            assert!(id > 0);
            let (wd, wo, wk) = want.expect("an owner is on");
            assert_eq!(owners[o][k].distance_squared(q), wd, "step {taken}");
            assert_eq!((o, k), (wo, wk), "step {taken}: ties go to the first point");
            g.set(o, false);
            on[o] = false;
            q = owners[o][k];
            taken += 1;
        }
        assert_eq!(taken, owners.len());
        assert!(on.iter().all(|&b| !b));
        // Back on: found again from anywhere.
        g.set(owners.len() - 2, true);
        assert_eq!(g.nearest(Point::new(0.0, 0.0)), Some((owners.len() - 2, 0)));
    }

    /// The k nearest owners equal a sort of every owner by its nearest
    /// point, ties to the lower point number, the skipped owner left out.
    #[test]
    fn k_nearest_equals_the_sorted_scan() {
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 4_000) as f64 / 40.0
        };
        let owners: Vec<Vec<Point>> = (0..200)
            .map(|k| (0..1 + k % 3).map(|_| Point::new(rnd(), rnd())).collect())
            .collect();
        let mut g = Grid::new(&owners);
        for o in 0..owners.len() {
            g.set(o, o % 7 != 3);
        }
        for (qi, q) in [
            Point::new(50.0, 50.0),
            Point::new(-30.0, 120.0),
            owners[5][0],
        ]
        .into_iter()
        .enumerate()
        {
            for k in [1, 8, 12, 500] {
                let mut want: Vec<(f64, usize, usize)> = Vec::new();
                let mut id = 0;
                for (o, ps) in owners.iter().enumerate() {
                    let mut mine: Option<(f64, usize)> = None;
                    for p in ps {
                        let d = p.distance_squared(q);
                        if mine.is_none_or(|(md, _)| d < md) {
                            mine = Some((d, id));
                        }
                        id += 1;
                    }
                    if o != 5 && o % 7 != 3 {
                        let (d, i) = mine.expect("every owner has a point");
                        want.push((d, i, o));
                    }
                }
                want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let want: Vec<usize> = want.iter().take(k).map(|w| w.2).collect();
                assert_eq!(g.k_nearest(q, k, 5), want, "query {qi}, k = {k}");
            }
        }
    }

    #[test]
    fn an_empty_grid_has_no_nearest_point() {
        let g = Grid::new(&[]);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), None);
        let mut g = Grid::new(&[vec![Point::new(3.0, 3.0)]]);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), None);
        g.set(0, true);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), Some((0, 0)));
    }
}
