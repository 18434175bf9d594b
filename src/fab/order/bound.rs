//! The minimum-spanning-tree lower bound on the travel of any order.

use super::Node;
use kurbo::Point;

/// Minimum-spanning-tree lower bound on the travel of any order from
/// `start` (module docs): Kruskal over the Delaunay edges of the entry
/// points, an item's own points joined at no cost.
pub(super) fn lower_bound(nodes: &[Node], start: Point) -> f64 {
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
