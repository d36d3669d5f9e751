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
//! element gets the same rule on the cells of a quadtree of its reference domain refined
//! towards the waterline ([`PointOptions::waterline_levels`]), so that the wet part is
//! integrated to the order of the rule except in a band of cells of size `2^−levels`
//! along the waterline. Elements wholly below (or above) the waterline keep the hull's Gauss points.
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
    /// Levels of the quadtree refinement of elements cut by the waterline (0: the hull's
    /// Gauss points with the dry ones dropped; default 3: cells down to 1/8 of the
    /// element along the waterline, some 10× the points of an uncut element).
    pub waterline_levels: usize,
}

impl Default for PointOptions {
    fn default() -> Self {
        PointOptions {
            waterline_levels: 3,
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
        let refined = if cut && options.waterline_levels > 0 {
            subdivided_rule(f, options.waterline_levels, &|p| position.to_earth(p).z)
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

/// A cell of the reference domain: a square `[c ± h]²` of the quadrilateral's
/// `[−1, 1]²`, or a triangle of the reference triangle (three vertices).
#[derive(Clone, Copy)]
enum Cell {
    Quad { c: [f64; 2], h: f64 },
    Tri { v: [[f64; 2]; 3] },
}

impl Cell {
    fn corners(&self) -> Vec<[f64; 2]> {
        match *self {
            Cell::Quad { c, h } => vec![
                [c[0] - h, c[1] - h],
                [c[0] + h, c[1] - h],
                [c[0] + h, c[1] + h],
                [c[0] - h, c[1] + h],
            ],
            Cell::Tri { v } => v.to_vec(),
        }
    }

    fn children(&self) -> [Cell; 4] {
        match *self {
            Cell::Quad { c, h } => {
                let g = 0.5 * h;
                [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sx, sy)| Cell::Quad {
                    c: [c[0] + sx * g, c[1] + sy * g],
                    h: g,
                })
            }
            Cell::Tri { v } => {
                let m = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                let (m01, m12, m20) = (m(v[0], v[1]), m(v[1], v[2]), m(v[2], v[0]));
                [
                    Cell::Tri {
                        v: [v[0], m01, m20],
                    },
                    Cell::Tri {
                        v: [m01, v[1], m12],
                    },
                    Cell::Tri {
                        v: [m20, m12, v[2]],
                    },
                    Cell::Tri { v: [m12, m20, m01] },
                ]
            }
        }
    }

    /// The base rule mapped onto the cell.
    fn rule(&self, base: &[QuadPoint], out: &mut Vec<QuadPoint>) {
        match *self {
            Cell::Quad { c, h } => out.extend(base.iter().map(|q| QuadPoint {
                xi: [c[0] + h * q.xi[0], c[1] + h * q.xi[1], 0.0],
                w: q.w * h * h,
            })),
            Cell::Tri { v } => {
                let (e1, e2) = (
                    [v[1][0] - v[0][0], v[1][1] - v[0][1]],
                    [v[2][0] - v[0][0], v[2][1] - v[0][1]],
                );
                let det = (e1[0] * e2[1] - e1[1] * e2[0]).abs();
                out.extend(base.iter().map(|q| QuadPoint {
                    xi: [
                        v[0][0] + q.xi[0] * e1[0] + q.xi[1] * e2[0],
                        v[0][1] + q.xi[0] * e1[1] + q.xi[1] * e2[1],
                        0.0,
                    ],
                    w: q.w * det,
                }))
            }
        }
    }
}

/// The face's own rule on the cells of a quadtree of its reference domain refined
/// `levels` times towards the waterline: a cell whose corners are all wet keeps the rule,
/// all dry is dropped, cut is split in four (at the last level its dry points are dropped
/// later). `None` when the face's geometry cannot be rebuilt (a quadratic element with
/// only some of its mid-side nodes, a rule the hull does not use).
fn subdivided_rule(
    f: &HullFace,
    levels: usize,
    z_earth: &dyn Fn(&Point3<f64>) -> f64,
) -> Option<Vec<RulePoint>> {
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
    let (base, root) = if k == 3 {
        (
            triangle_rule(n_gauss)?,
            Cell::Tri {
                v: [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            },
        )
    } else {
        let order = (1..=5).find(|o| o * o == n_gauss)?;
        (
            quad_rule(order)?,
            Cell::Quad {
                c: [0.0, 0.0],
                h: 1.0,
            },
        )
    };
    let total = geometry.nodes();
    let mut n = [0.0; 10];
    let mut d = [[0.0; 10]; 3];
    let map = |xi: [f64; 3], n: &mut [f64; 10], d: &mut [[f64; 10]; 3]| {
        geometry.eval(xi, n, d);
        let mut x = Vector3::zeros();
        for i in 0..total {
            x += n[i] * f.points_model[i].coords;
        }
        Point3::from(x)
    };
    let mut sub = Vec::new();
    let mut stack = vec![(root, 0usize)];
    while let Some((cell, level)) = stack.pop() {
        let wet: Vec<bool> = cell
            .corners()
            .iter()
            .map(|c| z_earth(&map([c[0], c[1], 0.0], &mut n, &mut d)) < 0.0)
            .collect();
        if wet.iter().all(|&w| !w) && level > 0 {
            continue;
        }
        if wet.iter().all(|&w| w) || level == levels {
            cell.rule(&base, &mut sub);
        } else {
            stack.extend(cell.children().map(|c| (c, level + 1)));
        }
    }
    let sign = if f.flipped { -1.0 } else { 1.0 };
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

#[cfg(test)]
mod cut_tests {
    use super::*;
    use crate::hull::GaussPoint;
    use nalgebra::Unit;

    /// A vertical 2 m × 2 m plate (x from 0 to 2, z from −1.3 to 0.7) as a CQUAD4 face
    /// with the hull's 2 × 2 rule, normal +y.
    fn plate() -> HullFace {
        let pts = [
            Point3::new(0.0, 0.0, -1.3),
            Point3::new(2.0, 0.0, -1.3),
            Point3::new(2.0, 0.0, 0.7),
            Point3::new(0.0, 0.0, 0.7),
        ];
        let rule = quad_rule(2).unwrap();
        let mut n = [0.0; 10];
        let mut d = [[0.0; 10]; 3];
        let gauss = rule
            .iter()
            .map(|q| {
                Geometry::Quad4.eval(q.xi, &mut n, &mut d);
                let x = (0..4).map(|i| pts[i].coords * n[i]).sum::<Vector3<f64>>();
                GaussPoint {
                    position_model: Point3::from(x),
                    normal_model: Unit::new_normalize(Vector3::new(0.0, -1.0, 0.0)),
                    weight_m2: q.w,
                    shape: n[..4].to_vec(),
                }
            })
            .collect();
        HullFace {
            element: 1,
            pid: 1,
            kind: ElementKind::Quad4,
            nodes: vec![1, 2, 3, 4],
            points_model: pts.to_vec(),
            flipped: false,
            gauss,
        }
    }

    /// The wet area (2 × 1.3 = 2.6 m²) and its first moment about z = 0 (∫ z dA =
    /// −2 · 1.3²/2 = −1.69 m³) of a plate cut by the waterline: the refined rule converges
    /// to them with the levels, the hull's own points (dry ones dropped) are far off.
    #[test]
    fn cut_element_integrates_the_wet_part() {
        let f = plate();
        let sums = |levels: usize| {
            let rule = subdivided_rule(&f, levels, &|p| p.z).unwrap();
            let wet: Vec<&RulePoint> = rule.iter().filter(|q| q.position_model.z < 0.0).collect();
            let area: f64 = wet.iter().map(|q| q.weight_m2).sum();
            let moment: f64 = wet.iter().map(|q| q.weight_m2 * q.position_model.z).sum();
            let shapes: f64 = wet
                .iter()
                .map(|q| q.weight_m2 * q.shape.iter().sum::<f64>())
                .sum();
            assert!((shapes - area).abs() < 1e-12);
            (area, moment)
        };
        let (a0, _) = sums(0);
        let (a4, m4) = sums(4);
        let (a6, m6) = sums(6);
        assert!((a0 - 2.6).abs() > 0.3, "{a0}");
        assert!(
            (a4 - 2.6).abs() < 0.05 && (m4 + 1.69).abs() < 0.02,
            "{a4} {m4}"
        );
        assert!(
            (a6 - 2.6).abs() < (a4 - 2.6).abs() && (a6 - 2.6).abs() < 0.01,
            "{a6}"
        );
        assert!((m6 + 1.69).abs() < 0.01, "{m6}");
        // the full element (every point, wet or dry) keeps the element's area
        let all: f64 = subdivided_rule(&f, 3, &|p| p.z - 10.0)
            .unwrap()
            .iter()
            .map(|q| q.weight_m2)
            .sum();
        assert!((all - 4.0).abs() < 1e-12, "{all}");
    }
}
