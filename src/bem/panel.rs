//! Flat constant-strength panels of the hydrodynamic mesh.
//!
//! A [`Panel`] is a planar triangle or quadrilateral. Its vertices are given in order,
//! counter-clockwise seen from the side its normal points to; by the seaload convention
//! (lib.rs) that is out of the body, into the fluid. A warped quadrilateral is flattened:
//! its normal is the direction of the cross product of the diagonals,
//! `n = (v₂ − v₀) × (v₃ − v₁) / |…|`, and its vertices are projected along `n` onto the
//! plane through their mean. How far the given vertices were from that plane is kept in
//! [`Panel::warp`] so that a mesh check can report it. [`Panel::new_keeping`] flattens
//! onto a plane through one edge or one corner instead, which stays where it was: a
//! waterline edge or corner then stays on the calm water (projected onto the mean plane,
//! a waterline corner rises above z = 0 by up to the warp times the normal's vertical
//! component).
//!
//! All lengths are in the frame and unit of the input points (metres in the earth frame
//! for a hydro mesh).

use nalgebra::{Matrix3, Point3, Vector3};

/// What makes a polygon unusable as a panel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PanelError {
    /// Only triangles and quadrilaterals are panels.
    #[error("a panel has 3 or 4 vertices, not {count}")]
    VertexCount {
        /// Number of vertices given.
        count: usize,
    },
    /// The polygon has (almost) no area: collapsed or with repeated vertices.
    #[error("degenerate panel: area {area:e} for a size of {size:e}")]
    Degenerate {
        /// Area of the flattened polygon (length²).
        area: f64,
        /// Largest vertex distance from the mean of the vertices (length).
        size: f64,
    },
}

/// What a flattened quadrilateral keeps in place ([`Panel::new_keeping`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// The edge from corner `k` to corner `k + 1` (mod 4).
    Edge(usize),
    /// Corner `k` (and the opposite corner with it).
    Corner(usize),
}

/// A flat triangle or quadrilateral with its geometric data precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Vertices in order, flattened onto the panel plane; only the first
    /// [`Panel::vertex_count`] are meaningful (a triangle repeats its last vertex).
    vertices: [Point3<f64>; 4],
    /// 3 or 4.
    vertex_count: usize,
    /// Area centroid (length), on the panel plane.
    pub centroid: Point3<f64>,
    /// Unit normal; the vertices turn counter-clockwise about it.
    pub normal: Vector3<f64>,
    /// Area (length²).
    pub area: f64,
    /// Largest distance from the centroid to a vertex (length): the panel's radius.
    pub radius: f64,
    /// Second moment of area about the centroid, `∫ q qᵀ dS` with `q = x − centroid`
    /// (length⁴), a 3×3 tensor in the frame of the input points; used by the far-field
    /// (quadrupole) expansion of the Rankine integral.
    pub second_moment: Matrix3<f64>,
    /// Largest distance of an input vertex from the panel plane (length); zero for a
    /// triangle and for a planar quadrilateral.
    pub warp: f64,
}

impl Panel {
    /// A triangle from three vertices in order.
    pub fn triangle(a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> Result<Self, PanelError> {
        Self::new(&[a, b, c])
    }

    /// A quadrilateral from four vertices in order (flattened if warped).
    pub fn quad(
        a: Point3<f64>,
        b: Point3<f64>,
        c: Point3<f64>,
        d: Point3<f64>,
    ) -> Result<Self, PanelError> {
        Self::new(&[a, b, c, d])
    }

    /// A panel from 3 or 4 vertices in order. A quadrilateral whose last vertex repeats
    /// its first (as in GDF files for triangles) is a triangle.
    pub fn new(points: &[Point3<f64>]) -> Result<Self, PanelError> {
        Self::flattened(points, None)
    }

    /// A panel from 3 or 4 vertices in order, a warped quadrilateral flattened onto a
    /// plane through what `keep` names, which therefore does not move. [`Keep::Edge`]:
    /// the normal is the diagonals' one with its component along that edge removed, the
    /// plane through the edge. [`Keep::Corner`]: the diagonals' normal, the plane through
    /// that corner (and so through the opposite one). The other corners move along the
    /// normal by about twice what [`Panel::new`] would move them ([`Panel::warp`] tells
    /// how far). A triangle or a planar quadrilateral is the same as with
    /// [`Panel::new`].
    pub fn new_keeping(points: &[Point3<f64>], keep: Keep) -> Result<Self, PanelError> {
        Self::flattened(points, Some(keep))
    }

    fn flattened(points: &[Point3<f64>], keep: Option<Keep>) -> Result<Self, PanelError> {
        let count = points.len();
        let pts: Vec<Point3<f64>> =
            if count == 4 && (points[3] - points[0]).norm() <= 1e-14 * size_of(points) {
                points[..3].to_vec()
            } else {
                points.to_vec()
            };
        if !(3..=4).contains(&pts.len()) {
            return Err(PanelError::VertexCount { count });
        }
        let size = size_of(&pts);
        let cross = if pts.len() == 3 {
            (pts[1] - pts[0]).cross(&(pts[2] - pts[0]))
        } else {
            (pts[2] - pts[0]).cross(&(pts[3] - pts[1]))
        };
        let cross_norm = cross.norm();
        if cross_norm.is_nan() || cross_norm <= 1e-12 * size * size {
            return Err(PanelError::Degenerate {
                area: 0.5 * cross_norm,
                size,
            });
        }
        let mut normal = cross / cross_norm;
        let mut origin =
            Point3::from(pts.iter().map(|p| p.coords).sum::<Vector3<f64>>() / pts.len() as f64);
        match keep.filter(|_| pts.len() == 4) {
            Some(Keep::Edge(k)) => {
                let (a, b) = (pts[k % 4], pts[(k + 1) % 4]);
                let along = b - a;
                if along.norm() > 0.0 {
                    let e = along / along.norm();
                    let n = normal - normal.dot(&e) * e;
                    // unless the edge runs nearly along the diagonals' normal (a panel
                    // folded about it), where the mean plane is kept
                    if n.norm() > 1e-3 {
                        normal = n / n.norm();
                        origin = Point3::from((a.coords + b.coords) / 2.0);
                    }
                }
            }
            Some(Keep::Corner(k)) => origin = pts[k % 4],
            None => {}
        }
        let mut vertices = [origin; 4];
        let mut warp: f64 = 0.0;
        for (v, p) in vertices.iter_mut().zip(&pts) {
            let h = (p - origin).dot(&normal);
            warp = warp.max(h.abs());
            *v = p - h * normal;
        }
        let n = pts.len();
        if n == 3 {
            vertices[3] = vertices[2];
        }
        // fan of triangles (v0, vi, vi+1): signed areas, centroid, second moments
        let mut area = 0.0;
        let mut first = Vector3::zeros();
        for i in 1..n - 1 {
            let (a, b, c) = (vertices[0], vertices[i], vertices[i + 1]);
            let t = 0.5 * (b - a).cross(&(c - a)).dot(&normal);
            area += t;
            first += t * (a.coords + b.coords + c.coords) / 3.0;
        }
        if area.is_nan() || area <= 1e-12 * size * size {
            return Err(PanelError::Degenerate { area, size });
        }
        let centroid = Point3::from(first / area);
        // ∫_T q qᵀ dS = (A/12) (Σ qᵢqᵢᵀ + (Σ qᵢ)(Σ qᵢ)ᵀ) for a triangle with vertices qᵢ
        let mut second_moment = Matrix3::zeros();
        for i in 1..n - 1 {
            let q = [
                vertices[0] - centroid,
                vertices[i] - centroid,
                vertices[i + 1] - centroid,
            ];
            let t = 0.5 * (q[1] - q[0]).cross(&(q[2] - q[0])).dot(&normal);
            let s = q[0] + q[1] + q[2];
            let mut m = s * s.transpose();
            for qi in &q {
                m += qi * qi.transpose();
            }
            second_moment += m * (t / 12.0);
        }
        let radius = vertices[..n]
            .iter()
            .map(|v| (v - centroid).norm())
            .fold(0.0, f64::max);
        Ok(Panel {
            vertices,
            vertex_count: n,
            centroid,
            normal,
            area,
            radius,
            second_moment,
            warp,
        })
    }

    /// The (flattened) vertices in order.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices[..self.vertex_count]
    }

    /// 3 for a triangle, 4 for a quadrilateral.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// The mirror image of the panel about the plane z = 0 (the calm water plane of the
    /// earth frame): vertices `(x, y, −z)` taken in reverse order, so that the image
    /// keeps the counter-clockwise relation with its normal `(n_x, n_y, −n_z)`.
    pub fn mirrored_z(&self) -> Panel {
        let mirrored: Vec<Point3<f64>> = self
            .vertices()
            .iter()
            .rev()
            .map(|v| Point3::new(v.x, v.y, -v.z))
            .collect();
        Panel::new(&mirrored).expect("the mirror image of a valid panel is valid")
    }
}

/// Largest distance of the points from their mean.
fn size_of(points: &[Point3<f64>]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64;
    points
        .iter()
        .map(|p| (p.coords - mean).norm())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square_geometry() {
        let p = Panel::quad(
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(2.0, 0.0, -1.0),
            Point3::new(2.0, 2.0, -1.0),
            Point3::new(0.0, 2.0, -1.0),
        )
        .unwrap();
        assert!((p.area - 4.0).abs() < 1e-14);
        assert!((p.centroid - Point3::new(1.0, 1.0, -1.0)).norm() < 1e-14);
        assert!((p.normal - Vector3::z()).norm() < 1e-14);
        assert!((p.radius - 2f64.sqrt()).abs() < 1e-14);
        // square of side a: ∫x² dS = a⁴/12 about the centre
        let m = p.second_moment;
        assert!((m[(0, 0)] - 16.0 / 12.0).abs() < 1e-13);
        assert!((m[(1, 1)] - 16.0 / 12.0).abs() < 1e-13);
        assert!(m[(0, 1)].abs() < 1e-13 && m[(2, 2)].abs() < 1e-13);
        assert_eq!(p.warp, 0.0);
    }

    #[test]
    fn warped_quad_is_flattened_and_reports_warp() {
        let p = Panel::quad(
            Point3::new(0.0, 0.0, 0.1),
            Point3::new(1.0, 0.0, -0.1),
            Point3::new(1.0, 1.0, 0.1),
            Point3::new(0.0, 1.0, -0.1),
        )
        .unwrap();
        assert!((p.warp - 0.1).abs() < 1e-14);
        for v in p.vertices() {
            assert!((v - p.centroid).dot(&p.normal).abs() < 1e-14);
        }
    }

    #[test]
    fn a_kept_edge_does_not_move() {
        // a waterline quad warped by 0.1: on the mean plane one waterline corner rises
        let c = [
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(1.0, 0.2, -1.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        let mean = Panel::new(&c).unwrap();
        let top = mean.vertices().iter().map(|v| v.z).fold(f64::MIN, f64::max);
        assert!(top > 1e-3, "{top}");
        let kept = Panel::new_keeping(&c, Keep::Edge(3)).unwrap();
        assert!((kept.vertices()[3] - c[3]).norm() < 1e-15);
        assert!((kept.vertices()[0] - c[0]).norm() < 1e-15);
        for v in kept.vertices() {
            assert!((v - kept.centroid).dot(&kept.normal).abs() < 1e-14);
            assert!(v.z <= 1e-15, "{v}");
        }
        assert!(kept.normal.dot(&mean.normal) > 0.99);
        // the edge kept, the other corners move by about twice the warp (the normal turns)
        assert!(kept.warp > 1.9 * mean.warp && kept.warp <= 2.1 * mean.warp);
        // one corner kept: it and the opposite one stay
        let one = Panel::new_keeping(&c, Keep::Corner(0)).unwrap();
        assert!((one.vertices()[0] - c[0]).norm() < 1e-15);
        assert!((one.vertices()[2] - c[2]).norm() < 1e-15);
        assert!((one.normal - mean.normal).norm() < 1e-15);
        // a triangle is unchanged
        let t = [c[0], c[1], c[2]];
        assert_eq!(
            Panel::new_keeping(&t, Keep::Edge(0)).unwrap(),
            Panel::new(&t).unwrap()
        );
    }

    #[test]
    fn degenerate_and_wrong_count_are_errors() {
        let a = Point3::origin();
        let b = Point3::new(1.0, 0.0, 0.0);
        assert!(matches!(
            Panel::triangle(a, b, Point3::new(2.0, 0.0, 0.0)),
            Err(PanelError::Degenerate { .. })
        ));
        assert!(matches!(
            Panel::new(&[a, b]),
            Err(PanelError::VertexCount { count: 2 })
        ));
        // a GDF triangle: last vertex repeats the first
        let t = Panel::new(&[a, b, Point3::new(0.0, 1.0, 0.0), a]).unwrap();
        assert_eq!(t.vertex_count(), 3);
        assert!((t.area - 0.5).abs() < 1e-15);
    }

    #[test]
    fn mirror_keeps_orientation() {
        let p = Panel::triangle(
            Point3::new(0.0, 0.0, -1.0),
            Point3::new(1.0, 0.0, -1.5),
            Point3::new(0.0, 1.0, -1.2),
        )
        .unwrap();
        let m = p.mirrored_z();
        assert!((m.normal - Vector3::new(p.normal.x, p.normal.y, -p.normal.z)).norm() < 1e-14);
        assert!((m.area - p.area).abs() < 1e-14);
        assert!((m.centroid.z + p.centroid.z).abs() < 1e-14);
    }
}
