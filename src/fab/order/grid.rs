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
        // A float-to-integer cast saturates (below 0 and NaN give 0), so a
        // query off the grid lands in its nearest edge cell.
        let f = |v: f64, o: f64, n: usize| -> usize {
            (((v - o) / self.cell_mm).floor() as usize).min(n - 1)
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

    /// Ring search from `q`: every point of an owner that is on, ring by
    /// ring of cells around `q`'s cell (`visit(state, point, owner)`),
    /// until `enough(state, d²)` says so, `d²` being the squared distance
    /// every point beyond the ring is at least, mm².
    fn search<S>(
        &self,
        q: Point,
        state: &mut S,
        visit: impl Fn(&mut S, u32, usize),
        enough: impl Fn(&S, f64) -> bool,
    ) {
        let (cx, cy) = self.cell_of(q);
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
                            let o = self.owner[i as usize] as usize;
                            if self.on[o] {
                                visit(state, i, o);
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
            if enough(state, bound * bound) {
                break;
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
        let mut best: Option<(f64, u32)> = None;
        self.search(
            q,
            &mut best,
            |best, i, _| {
                let d = self.pts[i as usize].distance_squared(q);
                if best.is_none_or(|(bd, bi)| d < bd || (d == bd && i < bi)) {
                    *best = Some((d, i));
                }
            },
            |best, bound_sq| best.is_some_and(|(d, _)| d <= bound_sq),
        );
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
        if k == 0 {
            return Vec::new();
        }
        // (squared distance, point, owner), sorted; at most k, one per owner.
        let mut best: Vec<(f64, u32, usize)> = Vec::with_capacity(k + 1);
        self.search(
            q,
            &mut best,
            |best, i, o| {
                if o == skip {
                    return;
                }
                let key = (self.pts[i as usize].distance_squared(q), i);
                if let Some(at) = best.iter().position(|b| b.2 == o) {
                    if key >= (best[at].0, best[at].1) {
                        return;
                    }
                    best.remove(at);
                } else if best.len() == k && key >= (best[k - 1].0, best[k - 1].1) {
                    return;
                }
                let at = best.partition_point(|b| (b.0, b.1) < key);
                best.insert(at, (key.0, key.1, o));
                best.truncate(k);
            },
            |best, bound_sq| best.len() == k && best[k - 1].0 <= bound_sq,
        );
        best.into_iter().map(|b| b.2).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Grid;
    use kurbo::Point;

    /// Seeded xorshift: numbers in `0..scale` in steps of `scale / 10_000`.
    fn rng(seed: u64, scale: f64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 10_000) as f64 * scale / 10_000.0
        }
    }

    /// Brute force: the point of an owner that is on nearest to `q`, ties
    /// to the lower point number.
    fn scan_nearest(owners: &[Vec<Point>], on: &[bool], q: Point) -> Option<(usize, usize)> {
        let mut want: Option<(f64, usize, usize)> = None;
        for (o, ps) in owners.iter().enumerate() {
            for (k, p) in ps.iter().enumerate() {
                let d = p.distance_squared(q);
                if on[o] && want.is_none_or(|(wd, _, _)| d < wd) {
                    want = Some((d, o, k));
                }
            }
        }
        want.map(|(_, o, k)| (o, k))
    }

    /// Brute force: the `k` owners on nearest to `q` by their nearest
    /// points, ties to the lower point number, `skip` left out.
    fn scan_k_nearest(
        owners: &[Vec<Point>],
        on: &[bool],
        q: Point,
        k: usize,
        skip: usize,
    ) -> Vec<usize> {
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
            if let Some((d, i)) = mine.filter(|_| o != skip && on[o]) {
                want.push((d, i, o));
            }
        }
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        want.iter().take(k).map(|w| w.2).collect()
    }

    /// Queries around a cloud: its middle, beyond each side and each
    /// corner by `out` mm, and on one of its points.
    fn queries(owners: &[Vec<Point>], out: f64) -> Vec<Point> {
        let all = owners.iter().flatten();
        let x0 = all.clone().map(|p| p.x).fold(f64::MAX, f64::min);
        let x1 = all.clone().map(|p| p.x).fold(f64::MIN, f64::max);
        let y0 = all.clone().map(|p| p.y).fold(f64::MAX, f64::min);
        let y1 = all.map(|p| p.y).fold(f64::MIN, f64::max);
        let (mx, my) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let mut qs = vec![Point::new(mx, my), owners[owners.len() / 2][0]];
        for x in [x0 - out, mx, x1 + out] {
            for y in [y0 - out, my, y1 + out] {
                if (x, y) != (mx, my) {
                    qs.push(Point::new(x, y));
                }
            }
        }
        qs
    }

    /// From every query: the k nearest owners for several k, and then
    /// nearest neighbour from the query, each owner taken switched off,
    /// until none is left; each answer equal to the scan of every point.
    fn check_cloud(name: &str, owners: &[Vec<Point>], out: f64) {
        let mut g = Grid::new(owners);
        for q in queries(owners, out) {
            let mut on: Vec<bool> = (0..owners.len()).map(|o| o % 7 != 3).collect();
            for (o, &b) in on.iter().enumerate() {
                g.set(o, b);
            }
            for k in [1, 2, 8, 12, owners.len() + 5] {
                let skip = owners.len() / 3;
                let got = g.k_nearest(q, k, skip);
                assert_eq!(
                    got,
                    scan_k_nearest(owners, &on, q, k, skip),
                    "{name}: k = {k} from {q:?}"
                );
            }
            // And from points of the cloud itself.
            for p in owners.iter().step_by(5).map(|ps| ps[ps.len() - 1]) {
                for k in [1, 3, 8] {
                    let skip = owners.len() / 3;
                    let got = g.k_nearest(p, k, skip);
                    assert_eq!(
                        got,
                        scan_k_nearest(owners, &on, p, k, skip),
                        "{name}: k = {k} from {p:?}"
                    );
                }
            }
            let mut at = q;
            let mut taken = 0;
            while let Some((o, k)) = g.nearest(at) {
                assert_eq!(
                    Some((o, k)),
                    scan_nearest(owners, &on, at),
                    "{name}: step {taken} from {q:?}"
                );
                g.set(o, false);
                on[o] = false;
                at = owners[o][k];
                taken += 1;
            }
            assert!(on.iter().all(|&b| !b), "{name}: every owner taken");
            assert_eq!(taken, (0..owners.len()).filter(|o| o % 7 != 3).count());
        }
    }

    /// Clusters, a far outlier, points in common and a duplicate.
    #[test]
    fn nearest_equals_the_scan_of_every_point() {
        let mut rnd = rng(0x2545_f491_4f6c_dd1d, 100.0);
        let mut owners: Vec<Vec<Point>> = (0..300)
            .map(|k| {
                (0..1 + k % 4)
                    .map(|_| Point::new(rnd(), rnd() * 0.3))
                    .collect()
            })
            .collect();
        owners.push(vec![Point::new(900.0, -400.0)]);
        owners.push(vec![owners[0][0]]);
        check_cloud("clusters", &owners, 40.0);
        // Back on: found again from anywhere.
        let mut g = Grid::new(&owners);
        g.set(owners.len() - 2, true);
        assert_eq!(g.nearest(Point::new(0.0, 0.0)), Some((owners.len() - 2, 0)));
    }

    /// Cells under 1 mm (400 points in 10 × 10 mm), so a search that stops
    /// a ring too early, or measures rings in the wrong unit, shows.
    #[test]
    fn a_dense_cloud_with_cells_under_a_millimetre() {
        let mut rnd = rng(0x9e37_79b9_7f4a_7c15, 10.0);
        let owners: Vec<Vec<Point>> = (0..200)
            .map(|k| (0..1 + k % 3).map(|_| Point::new(rnd(), rnd())).collect())
            .collect();
        check_cloud("dense", &owners, 3.0);
    }

    /// A cloud far from the origin, so cells are counted from the cloud's
    /// corner and not from (0, 0).
    #[test]
    fn a_cloud_far_from_the_origin() {
        let mut rnd = rng(0x1234_5678_9abc_def1, 100.0);
        let owners: Vec<Vec<Point>> = (0..150)
            .map(|k| {
                (0..1 + k % 2)
                    .map(|_| Point::new(5000.0 + rnd(), -3000.0 + rnd() * 0.5))
                    .collect()
            })
            .collect();
        check_cloud("far", &owners, 25.0);
    }

    /// Every point on one line, across and along: a grid one cell thick.
    #[test]
    fn points_on_a_line() {
        let mut rnd = rng(0x0bad_cafe_f00d_d00d, 80.0);
        let row: Vec<Vec<Point>> = (0..120).map(|_| vec![Point::new(rnd(), 7.0)]).collect();
        check_cloud("row", &row, 10.0);
        let column: Vec<Vec<Point>> = (0..120).map(|_| vec![Point::new(-2.0, rnd())]).collect();
        check_cloud("column", &column, 10.0);
    }

    /// Two points as far from the query, the lower-numbered one in a cell
    /// the search reaches later: the lower number still wins.
    #[test]
    fn ties_go_to_the_lower_point_number() {
        let mut owners: Vec<Vec<Point>> = (0..40)
            .map(|k| {
                vec![Point::new(
                    (k % 8) as f64 * 10.0,
                    (k / 8) as f64 * 10.0 + 60.0,
                )]
            })
            .collect();
        // Owner 0 above the query, owner 1 below it, 20 mm each way.
        owners[0] = vec![Point::new(35.0, 45.0)];
        owners[1] = vec![Point::new(35.0, 5.0)];
        let q = Point::new(35.0, 25.0);
        let mut g = Grid::new(&owners);
        for o in 0..owners.len() {
            g.set(o, true);
        }
        assert_eq!(g.nearest(q), Some((0, 0)));
        assert_eq!(g.k_nearest(q, 2, 99), vec![0, 1]);
        assert_eq!(g.k_nearest(q, 1, 99), vec![0]);
    }

    #[test]
    fn an_empty_grid_has_no_nearest_point() {
        let g = Grid::new(&[]);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), None);
        assert_eq!(g.k_nearest(Point::new(1.0, 2.0), 3, 0), Vec::<usize>::new());
        let mut g = Grid::new(&[vec![Point::new(3.0, 3.0)]]);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), None);
        g.set(0, true);
        assert_eq!(g.nearest(Point::new(1.0, 2.0)), Some((0, 0)));
        assert_eq!(g.k_nearest(Point::new(1.0, 2.0), 0, 5), Vec::<usize>::new());
        assert_eq!(g.k_nearest(Point::new(1.0, 2.0), 2, 5), vec![0]);
        assert_eq!(g.k_nearest(Point::new(1.0, 2.0), 2, 0), Vec::<usize>::new());
    }
}
