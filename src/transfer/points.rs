//! The wetted Gauss points of the FEM hull in the earth frame of the balanced position, and
//! their projection out of the hydro mesh.
//!
//! The FEM shell and the hydro panels describe the same surface with different facets: on
//! a curved part of the hull, a Gauss point of a FEM element lies up to the sagitta of the
//! panels inside the body the hydro mesh closes, where the potential of the source
//! distribution has no meaning as the flow's. Such a point is moved to the nearest point
//! of the nearest hydro panel, a hair outside it (along that panel's normal by
//! [`OUTSIDE_OFFSET`] times its radius). So is a point that lies on the hydro surface or
//! closer to it than that offset (the FEM and hydro surfaces coincide on flat plates):
//! the flat-panel integrals of the Rankine term are singular in the plane of a panel on
//! the lines of its edges, where FEM Gauss points of a structured mesh often fall. "Inside" is decided by the nearest panel: the
//! point lies behind it (`(x − q)·n < 0`, `q` its nearest point on that panel, `n` the
//! panel's outward normal).
//!
//! An element cut by the waterline would be integrated badly by its own Gauss rule with
//! the dry points dropped (the integrand jumps to zero inside the element): such an
//! element gets the same rule on each of `s × s` sub-cells of its reference domain
//! ([`PointOptions::waterline_subdivisions`]), its dry sub-points dropped, so that the
//! error of the cut falls as `1/s` and the wet part is integrated to the order of the
//! rule. Elements wholly below (or above) the waterline keep the hull's Gauss points.
//!
//! Only the evaluation point moves. The lever arm of the moments, the normal and the
//! weight stay those of the FEM Gauss point, so that nodal forces and the rigid-body
//! coefficients integrated over the FEM mesh are the same integral.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::bem::panel::Panel;
use crate::hull::{Hull, HullFace, quad_rule, triangle_rule};
use crate::hydrostatics::FloatingPosition;
use crate::model::ElementKind;
use crate::model::shape::{Geometry, QuadPoint};

/// How far outside the panel a moved point is put, as a fraction of the panel's radius.
pub const OUTSIDE_OFFSET: f64 = 1e-6;

/// Options of [`wetted_points`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PointOptions {
    /// Sub-cells per direction of the reference domain for elements cut by the waterline
    /// (1: the hull's Gauss points with the dry ones dropped; default 8).
    pub waterline_subdivisions: usize,
}

impl Default for PointOptions {
    fn default() -> Self {
        PointOptions {
            waterline_subdivisions: 8,
        }
    }
}

/// One wetted integration point.
#[derive(Debug, Clone, PartialEq)]
pub struct WetPoint {
    /// Index of the face in [`Hull::faces`].
    pub face: usize,
    /// Index of the Gauss point in that face's [`crate::hull::HullFace::gauss`], or
    /// `None` for a point of the sub-cell rule of an element cut by the waterline.
    pub gauss: Option<usize>,
    /// Outward unit normal at the point (model frame).
    pub normal_model: Vector3<f64>,
    /// Shape-function values at the point, in the order of the face's nodes.
    pub shape: Vec<f64>,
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

/// A point of an integration rule on a face before the waterline test (model frame).
struct RulePoint {
    gauss: Option<usize>,
    position_model: Point3<f64>,
    normal_model: Vector3<f64>,
    weight_m2: f64,
    shape: Vec<f64>,
}

/// The wetted integration points of `hull` at `position` (below z = 0 of the earth
/// frame), each one inside the body of `panels` (the hydro mesh's hull panels of the
/// whole body, earth frame, normals out) moved out of it. Parallel over the points
/// (current rayon pool).
pub fn wetted_points(
    hull: &Hull,
    position: &FloatingPosition,
    panels: &[Panel],
    options: &PointOptions,
) -> (Vec<WetPoint>, ProjectionStats) {
    let rotation = position.rotation();
    let mut raw = Vec::new();
    let mut count = 0;
    for (fi, f) in hull.faces.iter().enumerate() {
        count += f.gauss.len();
        let z: Vec<f64> = f
            .points_model
            .iter()
            .map(|p| position.to_earth(p).z)
            .collect();
        let cut = z.iter().any(|&z| z < 0.0) && z.iter().any(|&z| z > 0.0);
        let refined = if cut && options.waterline_subdivisions > 1 {
            subdivided_rule(f, options.waterline_subdivisions)
        } else {
            None
        };
        let rule = refined.unwrap_or_else(|| {
            f.gauss
                .iter()
                .enumerate()
                .map(|(gi, g)| RulePoint {
                    gauss: Some(gi),
                    position_model: g.position_model,
                    normal_model: g.normal_model.into_inner(),
                    weight_m2: g.weight_m2,
                    shape: g.shape.clone(),
                })
                .collect()
        });
        for q in rule {
            let x = position.to_earth(&q.position_model);
            if x.z < 0.0 {
                raw.push((fi, q, x));
            }
        }
    }
    let points: Vec<WetPoint> = raw
        .into_par_iter()
        .map(|(face, q, x)| {
            let evaluation_earth = match nearest(panels, x) {
                Some((q, p)) if (x - q).dot(&p.normal) < OUTSIDE_OFFSET * p.radius => {
                    q + p.normal * (OUTSIDE_OFFSET * p.radius)
                }
                _ => x,
            };
            WetPoint {
                face,
                gauss: q.gauss,
                normal_earth: rotation * q.normal_model,
                normal_model: q.normal_model,
                shape: q.shape,
                position_earth: x,
                evaluation_earth,
                weight_m2: q.weight_m2,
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

/// The face's own rule repeated on `s × s` sub-cells of its reference domain, or `None`
/// when the face's geometry cannot be rebuilt (a quadratic element with only some of its
/// mid-side nodes, a rule the hull does not use).
fn subdivided_rule(f: &HullFace, s: usize) -> Option<Vec<RulePoint>> {
    let k = f.corners();
    let full = match f.kind {
        ElementKind::Shear => Geometry::Quad4,
        kind => Geometry::of(kind)?,
    };
    // all mid-side nodes present: the element's own geometry; none: the linear one,
    // whose shape functions are the quadratic ones with the omitted mid-side values
    // split between their corners (what the hull does)
    let geometry = if f.nodes.len() == full.nodes() {
        full
    } else if f.nodes.len() == k {
        if k == 3 {
            Geometry::Tri3
        } else {
            Geometry::Quad4
        }
    } else {
        return None;
    };
    let n_gauss = f.gauss.len();
    let sub: Vec<QuadPoint> = if k == 3 {
        let base = triangle_rule(n_gauss)?;
        let h = 1.0 / s as f64;
        let mut v = Vec::with_capacity(base.len() * s * s);
        for i in 0..s {
            for j in 0..s - i {
                let (x0, y0) = (i as f64 * h, j as f64 * h);
                // lower triangle (x0, y0), (x0 + h, y0), (x0, y0 + h)
                for q in &base {
                    v.push(QuadPoint {
                        xi: [x0 + h * q.xi[0], y0 + h * q.xi[1], 0.0],
                        w: q.w * h * h,
                    });
                }
                // upper triangle (x0 + h, y0), (x0 + h, y0 + h), (x0, y0 + h)
                if i + j + 1 < s {
                    for q in &base {
                        v.push(QuadPoint {
                            xi: [x0 + h - h * q.xi[1], y0 + h * q.xi[0] + h * q.xi[1], 0.0],
                            w: q.w * h * h,
                        });
                    }
                }
            }
        }
        v
    } else {
        let order = (1..=5).find(|o| o * o == n_gauss)?;
        let base = quad_rule(order)?;
        let h = 2.0 / s as f64;
        let mut v = Vec::with_capacity(base.len() * s * s);
        for i in 0..s {
            for j in 0..s {
                let (cx, cy) = (-1.0 + h * (i as f64 + 0.5), -1.0 + h * (j as f64 + 0.5));
                for q in &base {
                    v.push(QuadPoint {
                        xi: [cx + 0.5 * h * q.xi[0], cy + 0.5 * h * q.xi[1], 0.0],
                        w: q.w * 0.25 * h * h,
                    });
                }
            }
        }
        v
    };
    let sign = if f.flipped { -1.0 } else { 1.0 };
    let total = geometry.nodes();
    let mut n = [0.0; 10];
    let mut d = [[0.0; 10]; 3];
    let mut out = Vec::with_capacity(sub.len());
    for q in sub {
        geometry.eval(q.xi, &mut n, &mut d);
        let mut x = Vector3::zeros();
        let mut a = Vector3::zeros();
        let mut b = Vector3::zeros();
        for i in 0..total {
            x += n[i] * f.points_model[i].coords;
            a += d[0][i] * f.points_model[i].coords;
            b += d[1][i] * f.points_model[i].coords;
        }
        let c = a.cross(&b);
        let j = c.norm();
        if j == 0.0 {
            continue;
        }
        out.push(RulePoint {
            gauss: None,
            position_model: Point3::from(x),
            normal_model: sign * c / j,
            weight_m2: j * q.w,
            shape: n[..total].to_vec(),
        });
    }
    Some(out)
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
