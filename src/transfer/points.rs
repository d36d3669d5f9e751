//! The wetted Gauss points of the FEM hull in the earth frame of the balanced position, and
//! their projection out of the hydro mesh.
//!
//! The FEM shell and the hydro panels describe the same surface with different facets: on
//! a curved part of the hull, a Gauss point of a FEM element lies up to the sagitta of the
//! panels inside the body the hydro mesh closes, where the potential of the source
//! distribution has no meaning as the flow's. Such a point is moved to the nearest point
//! of the nearest hydro panel, a hair outside it (along that panel's normal by
//! [`OUTSIDE_OFFSET`] times its radius). "Inside" is decided by the nearest panel: the
//! point lies behind it (`(x − q)·n < 0`, `q` its nearest point on that panel, `n` the
//! panel's outward normal).
//!
//! Only the evaluation point moves. The lever arm of the moments, the normal and the
//! weight stay those of the FEM Gauss point, so that nodal forces and the rigid-body
//! coefficients integrated over the FEM mesh are the same integral.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::bem::panel::Panel;
use crate::hull::Hull;
use crate::hydrostatics::FloatingPosition;

/// How far outside the panel a moved point is put, as a fraction of the panel's radius.
pub const OUTSIDE_OFFSET: f64 = 1e-6;

/// One wetted Gauss point.
#[derive(Debug, Clone, PartialEq)]
pub struct WetPoint {
    /// Index of the face in [`Hull::faces`].
    pub face: usize,
    /// Index of the Gauss point in that face's [`crate::hull::HullFace::gauss`].
    pub gauss: usize,
    /// The Gauss point (m, earth frame of the balanced position).
    pub position_earth: Point3<f64>,
    /// Where the pressure is evaluated (m, earth frame): the Gauss point, or its
    /// projection just outside the nearest hydro panel.
    pub evaluation_earth: Point3<f64>,
    /// Outward unit normal of the FEM surface at the Gauss point (earth frame).
    pub normal_earth: Vector3<f64>,
    /// Gauss weight (m²).
    pub weight_m2: f64,
}

impl WetPoint {
    /// The translation from the Gauss point to the evaluation point (m, earth frame).
    pub fn moved_earth(&self) -> Vector3<f64> {
        self.evaluation_earth - self.position_earth
    }
}

/// Figures of the projection.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ProjectionStats {
    /// Gauss points of the hull.
    pub gauss_points: usize,
    /// Gauss points below the balanced waterline (earth z < 0): the ones with pressure.
    pub wetted: usize,
    /// Wetted points found inside the hydro mesh and moved.
    pub moved: usize,
    /// Largest translation (m).
    pub max_m: f64,
    /// Mean translation over the moved points (m; 0 when none moved).
    pub mean_moved_m: f64,
    /// Mean translation over all wetted points (m).
    pub mean_wetted_m: f64,
}

/// The wetted Gauss points of `hull` at `position` (below z = 0 of the earth frame), each
/// one inside the body of `panels` (the hydro mesh's hull panels of the whole body, earth
/// frame, normals out) moved out of it. Parallel over the points (current rayon pool).
pub fn wetted_points(
    hull: &Hull,
    position: &FloatingPosition,
    panels: &[Panel],
) -> (Vec<WetPoint>, ProjectionStats) {
    let rotation = position.rotation();
    let mut raw = Vec::new();
    let mut count = 0;
    for (fi, f) in hull.faces.iter().enumerate() {
        for (gi, g) in f.gauss.iter().enumerate() {
            count += 1;
            let x = position.to_earth(&g.position_model);
            if x.z < 0.0 {
                raw.push((
                    fi,
                    gi,
                    x,
                    rotation * g.normal_model.into_inner(),
                    g.weight_m2,
                ));
            }
        }
    }
    let points: Vec<WetPoint> = raw
        .into_par_iter()
        .map(|(face, gauss, x, normal_earth, weight_m2)| {
            let evaluation_earth = match nearest(panels, x) {
                Some((q, p)) if (x - q).dot(&p.normal) < 0.0 => {
                    q + p.normal * (OUTSIDE_OFFSET * p.radius)
                }
                _ => x,
            };
            WetPoint {
                face,
                gauss,
                position_earth: x,
                evaluation_earth,
                normal_earth,
                weight_m2,
            }
        })
        .collect();
    let mut stats = ProjectionStats {
        gauss_points: count,
        wetted: points.len(),
        ..ProjectionStats::default()
    };
    let mut sum = 0.0;
    for p in &points {
        let d = p.moved_earth().norm();
        if d > 0.0 {
            stats.moved += 1;
            sum += d;
            stats.max_m = stats.max_m.max(d);
        }
    }
    if stats.moved > 0 {
        stats.mean_moved_m = sum / stats.moved as f64;
    }
    if stats.wetted > 0 {
        stats.mean_wetted_m = sum / stats.wetted as f64;
    }
    (points, stats)
}

/// The nearest point of the nearest panel to `x`, and that panel.
pub fn nearest(panels: &[Panel], x: Point3<f64>) -> Option<(Point3<f64>, &Panel)> {
    let mut best: Option<(f64, Point3<f64>, &Panel)> = None;
    for p in panels {
        // the panel lies within its radius of its centroid: skip it when it cannot win
        let bound = (x - p.centroid).norm() - p.radius;
        if let Some((d, _, _)) = best
            && bound > d
        {
            continue;
        }
        let q = closest_on_panel(p, x);
        let d = (x - q).norm();
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, q, p));
        }
    }
    best.map(|(_, q, p)| (q, p))
}

/// The point of the (flat, convex) panel nearest to `x`.
pub fn closest_on_panel(p: &Panel, x: Point3<f64>) -> Point3<f64> {
    let n = p.normal;
    let proj = x - (x - p.centroid).dot(&n) * n;
    let v = p.vertices();
    let k = v.len();
    let inside = (0..k).all(|i| {
        let a = v[i];
        let b = v[(i + 1) % k];
        (b - a).cross(&(proj - a)).dot(&n) >= 0.0
    });
    if inside {
        return proj;
    }
    let mut best = v[0];
    let mut bd = f64::INFINITY;
    for i in 0..k {
        let a = v[i];
        let b = v[(i + 1) % k];
        let ab = b - a;
        let l2 = ab.norm_squared();
        let t = if l2 > 0.0 {
            ((x - a).dot(&ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + ab * t;
        let d = (x - q).norm_squared();
        if d < bd {
            bd = d;
            best = q;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_inside_edge_and_corner() {
        let p = Panel::quad(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        )
        .unwrap();
        let q = closest_on_panel(&p, Point3::new(0.3, 0.4, -2.0));
        assert!((q - Point3::new(0.3, 0.4, 0.0)).norm() < 1e-15);
        let q = closest_on_panel(&p, Point3::new(1.5, 0.4, 1.0));
        assert!((q - Point3::new(1.0, 0.4, 0.0)).norm() < 1e-15);
        let q = closest_on_panel(&p, Point3::new(-1.0, -2.0, 0.5));
        assert!((q - Point3::new(0.0, 0.0, 0.0)).norm() < 1e-15);
    }
}
