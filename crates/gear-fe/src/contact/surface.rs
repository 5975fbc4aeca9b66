//! Loaded surfaces: chains of quadratic element edges on the boundary of an FE body,
//! where contact strips sit. A point is located on a surface by its edge, the edge's
//! natural coordinate and the arc length from the first node.

use crate::fe_error::{FeError, FeResult};
use crate::geometry::Vec2;
use crate::mesh::Mesh;

/// A chain of quadratic boundary edges (nodes 2e, 2e + 1, 2e + 2 form edge e).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSurface {
    pub nodes: Vec<u32>,
    points: Vec<Vec2>,
    /// Arc length at each corner node (index e for corner node 2e).
    corner_sigma: Vec<f64>,
    /// +1 if the body lies to the left of the direction of travel, -1 to the right.
    side: f64,
}

/// A point on a [`LoadSurface`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    pub edge: usize,
    /// Natural coordinate on the edge in [-1, 1].
    pub xi: f64,
    /// Arc length from the first node (m).
    pub sigma: f64,
    pub position: Vec2,
    /// Outward unit normal.
    pub normal: Vec2,
    /// Corner-to-corner arc length of the edge (the local element size).
    pub edge_length: f64,
}

const GAUSS5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Quadratic edge shape functions at xi.
pub fn edge_shape(xi: f64) -> [f64; 3] {
    [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)]
}

fn edge_shape_derivative(xi: f64) -> [f64; 3] {
    [xi - 0.5, -2.0 * xi, xi + 0.5]
}

impl LoadSurface {
    /// A surface through `nodes` (odd count >= 3) of `mesh`; the body side is found
    /// from the element that owns the first edge.
    pub fn new(mesh: &Mesh, nodes: Vec<u32>) -> FeResult<Self> {
        if nodes.len() < 3 || nodes.len() % 2 == 0 {
            return Err(FeError::Mesh(format!(
                "a loaded surface needs an odd number >= 3 of nodes (quadratic edges), got {}",
                nodes.len()
            )));
        }
        if let Some(&n) = nodes.iter().find(|&&n| n as usize >= mesh.n_nodes()) {
            return Err(FeError::Mesh(format!("surface node {n} does not exist")));
        }
        let points: Vec<Vec2> = nodes.iter().map(|&n| mesh.nodes[n as usize]).collect();
        let n_edges = (nodes.len() - 1) / 2;
        let mut corner_sigma = vec![0.0; n_edges + 1];
        let mut s = Self {
            nodes,
            points,
            corner_sigma: Vec::new(),
            side: 1.0,
        };
        for e in 0..n_edges {
            corner_sigma[e + 1] = corner_sigma[e] + s.arc(e, 1.0);
        }
        s.corner_sigma = corner_sigma;
        // Body side: the centroid of an element using the first edge's three nodes.
        let (a, b, c) = (s.nodes[0], s.nodes[1], s.nodes[2]);
        let owner = mesh
            .elements
            .iter()
            .position(|el| {
                let ids = el.node_ids();
                ids.contains(&a) && ids.contains(&b) && ids.contains(&c)
            })
            .ok_or_else(|| {
                FeError::Mesh(format!(
                    "surface nodes {a}, {b}, {c} are not an edge of any element"
                ))
            })?;
        let ids = mesh.elements[owner].node_ids();
        let centroid = ids
            .iter()
            .fold(Vec2::default(), |p, &n| p + mesh.nodes[n as usize])
            * (1.0 / ids.len() as f64);
        let t = s.tangent(0, 0.0);
        s.side = if t.cross(centroid - s.point(0, 0.0)) > 0.0 {
            1.0
        } else {
            -1.0
        };
        Ok(s)
    }

    /// Outward unit normal at surface node `k` (the mean of the adjacent edges' at a
    /// corner node).
    pub fn node_normal(&self, k: usize) -> Vec2 {
        let ne = self.n_edges();
        if k % 2 == 1 {
            return self.normal(k / 2, 0.0);
        }
        let e = k / 2;
        match (e > 0, e < ne) {
            (true, true) => (self.normal(e - 1, 1.0) + self.normal(e, -1.0)).normalized(),
            (true, false) => self.normal(e - 1, 1.0),
            _ => self.normal(e, -1.0),
        }
    }

    pub fn n_edges(&self) -> usize {
        (self.nodes.len() - 1) / 2
    }

    pub fn length(&self) -> f64 {
        *self.corner_sigma.last().unwrap()
    }

    /// Surface-local indices of the three nodes of edge `e`.
    pub fn edge_nodes(&self, e: usize) -> [usize; 3] {
        [2 * e, 2 * e + 1, 2 * e + 2]
    }

    pub fn point(&self, e: usize, xi: f64) -> Vec2 {
        let n = edge_shape(xi);
        let p = &self.points[2 * e..2 * e + 3];
        p[0] * n[0] + p[1] * n[1] + p[2] * n[2]
    }

    /// d point / d xi.
    fn tangent(&self, e: usize, xi: f64) -> Vec2 {
        let d = edge_shape_derivative(xi);
        let p = &self.points[2 * e..2 * e + 3];
        p[0] * d[0] + p[1] * d[1] + p[2] * d[2]
    }

    /// Arc length along edge `e` from xi = -1 to `xi`.
    fn arc(&self, e: usize, xi: f64) -> f64 {
        let half = 0.5 * (xi + 1.0);
        GAUSS5
            .iter()
            .map(|&(g, w)| {
                let x = -1.0 + half * (g + 1.0);
                w * half * self.tangent(e, x).norm()
            })
            .sum()
    }

    fn normal(&self, e: usize, xi: f64) -> Vec2 {
        // The body is on the `side` of the tangent: the outward normal points away.
        let t = self.tangent(e, xi).normalized();
        -t.perp() * self.side
    }

    fn surface_point(&self, e: usize, xi: f64) -> SurfacePoint {
        SurfacePoint {
            edge: e,
            xi,
            sigma: self.corner_sigma[e] + self.arc(e, xi),
            position: self.point(e, xi),
            normal: self.normal(e, xi),
            edge_length: self.corner_sigma[e + 1] - self.corner_sigma[e],
        }
    }

    /// The point of the surface nearest to `p` (Newton on each nearby edge).
    pub fn locate(&self, p: Vec2) -> SurfacePoint {
        let mut best: Option<(f64, usize, f64)> = None;
        for e in 0..self.n_edges() {
            // Quick reject: far from all three nodes of the edge.
            let q = &self.points[2 * e..2 * e + 3];
            let span = (q[2] - q[0]).norm();
            let near = q
                .iter()
                .map(|x| (*x - p).norm())
                .fold(f64::INFINITY, f64::min);
            if let Some((d, _, _)) = best {
                if near - span > d {
                    continue;
                }
            }
            let mut xi = 0.0;
            for _ in 0..30 {
                let r = self.point(e, xi) - p;
                let t = self.tangent(e, xi);
                // Second derivative of the quadratic edge is constant.
                let tt = q[0] - q[1] * 2.0 + q[2];
                let f = r.dot(t);
                let df = t.dot(t) + r.dot(tt);
                let step = f / df.max(1e-300);
                xi = (xi - step).clamp(-1.0, 1.0);
                if step.abs() < 1e-14 {
                    break;
                }
            }
            let d = (self.point(e, xi) - p).norm();
            if best.is_none_or(|(bd, _, _)| d < bd) {
                best = Some((d, e, xi));
            }
        }
        let (_, e, xi) = best.expect("a surface has at least one edge");
        self.surface_point(e, xi)
    }

    /// The point at arc length `sigma` (clamped to the surface).
    pub fn at_sigma(&self, sigma: f64) -> SurfacePoint {
        let s = sigma.clamp(0.0, self.length());
        let e = match self
            .corner_sigma
            .binary_search_by(|v| v.partial_cmp(&s).unwrap())
        {
            Ok(i) => i.min(self.n_edges() - 1),
            Err(i) => (i - 1).min(self.n_edges() - 1),
        };
        let target = s - self.corner_sigma[e];
        let mut xi = -1.0 + 2.0 * target / (self.corner_sigma[e + 1] - self.corner_sigma[e]);
        for _ in 0..30 {
            let f = self.arc(e, xi) - target;
            let step = f / self.tangent(e, xi).norm();
            xi = (xi - step).clamp(-1.0, 1.0);
            if step.abs() < 1e-14 {
                break;
            }
        }
        self.surface_point(e, xi)
    }
}
