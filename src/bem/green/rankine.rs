//! Integrals of `1/r` over a flat panel and their gradient with respect to the field point.
//!
//! For a panel `S` and a field point `x`, with `r = |x − ξ|`, `ξ ∈ S`:
//!
//! ```text
//! Φ(x) = ∫_S dS_ξ / r          (length)
//! ∇Φ(x) = ∫_S (ξ − x) / r³ dS_ξ (dimensionless)
//! ```
//!
//! ## Exact method (Hess & Smith 1964; Newman 1986)
//!
//! Let `n` be the panel normal (the vertices turn counter-clockwise about it), `z = (x − c)·n`
//! the signed height of `x` over the panel plane, and for each edge `i` from `aᵢ` to `bᵢ`
//! (length `dᵢ`, unit direction `eᵢ`, in-plane outward normal `mᵢ = eᵢ × n`):
//!
//! - `hᵢ = (aᵢ − x)·mᵢ`, the in-plane distance from the projection of `x` to the edge
//!   line, positive when the projection is on the panel side;
//! - `Lᵢ = ∫_edge ds / r = ln((rₐ + r_b + dᵢ)/(rₐ + r_b − dᵢ))`, evaluated in the
//!   cancellation-free form `asinh(s_b/ρ) − asinh(s_a/ρ)` with `s` the coordinate along the
//!   edge from the foot of the perpendicular and `ρ` the distance from `x` to the edge line;
//! - `Ω = ∫_S z / r³ dS`, the solid angle of the panel seen from `x`, signed like `z`
//!   (Van Oosterom & Strackee's formula on a fan of triangles).
//!
//! Then `Φ = Σᵢ hᵢ Lᵢ − z Ω` and `∇Φ = −Σᵢ mᵢ Lᵢ − Ω n`. The in-plane part of the gradient
//! follows from the divergence theorem in the panel plane, the normal part from
//! `∂(1/r)/∂z = −z/r³`.
//!
//! ## On the panel (self term): principal value
//!
//! `Φ` is continuous across the panel, its normal derivative is not: as `x` approaches an
//! interior point of the panel from the side the normal points to, `n·∇Φ → −2π`; from the
//! other side, `+2π`. **For a point in the panel plane (|z| ≤ 10⁻¹⁰ panel radius) this
//! module returns the principal value, `n·∇Φ = 0`** (Ω is set to 0 there). The assembly
//! adds the jump explicitly: with `G = −1/(4πr)`, the limit from the fluid side is
//! `∂/∂n ∫G = −(1/4π)(0 − 2π) = +½`, the `½ δᵢⱼ` of `K σ = u_n` (DESIGN.md §5).
//! In the plane outside the panel Ω = 0 is the true value and there is no jump.
//! Exactly on an edge line inside the edge segment, `Lᵢ` is infinite: `Φ` stays finite
//! (`hᵢ = 0`, the term is dropped) but the in-plane gradient is logarithmically singular;
//! the returned gradient leaves that edge's term out. Centroids never lie on their own
//! edges, so collocation does not meet this case.
//!
//! ## Far away: multipole expansion
//!
//! With `R = x − c` (`c` the centroid), `r = |R|`, `M = ∫ q qᵀ dS` the panel's second moment
//! about its centroid (the first moment vanishes there):
//!
//! ```text
//! Φ ≈ A / r                                   (monopole, one-point rule)
//!   + (3 RᵀMR − r² tr M) / (2 r⁵)             (quadrupole)
//! ```
//!
//! [`rankine_panel`] uses the exact formulas when `r < 7 · radius` (the criterion of
//! Capytaine) and the monopole plus quadrupole beyond. The neglected terms are of relative
//! order `(radius/r)²` for the monopole and `(radius/r)³`–`(radius/r)⁴` for the
//! quadrupole. Measured at 7 radii over 40 directions for a square and a skewed quad
//! (test `far_field_switch_error`), worst relative error on Φ and on |∇Φ|:
//! monopole 3.1·10⁻³ and 9.7·10⁻³, monopole + quadrupole 5.1·10⁻⁵ and 2.2·10⁻⁴.
//!
//! ## The image term
//!
//! `∫_S dS / r'` with `r' = |x − ξ'|`, `ξ' = (ξ_x, ξ_y, −ξ_z)` the image of `ξ` about the
//! calm water plane z = 0, equals `Φ` of the mirrored panel ([`Panel::mirrored_z`]) at
//! `x`; [`rankine_panel_image`] computes it without building that panel, as `Φ` of the
//! panel at the mirrored point, the gradient mirrored back.

use nalgebra::{Point3, Vector3};

use crate::bem::panel::Panel;

/// `∫_S dS / r` over a panel and its gradient with respect to the field point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankineIntegral {
    /// `Φ = ∫_S dS / r` (length).
    pub potential: f64,
    /// `∇ₓΦ = ∫_S (ξ − x)/r³ dS` (dimensionless), in the frame of the panel's points.
    pub gradient: Vector3<f64>,
}

/// Which far-field expansion to use beyond the switch distance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FarField {
    /// One-point rule `A/r` (what Capytaine does).
    Monopole,
    /// Monopole plus the quadrupole term of the second moment of area.
    Quadrupole,
}

/// When to switch from the exact integral to the multipole expansion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankineOptions {
    /// Exact integration while `|x − centroid| < far_ratio · radius`; must be ≥ 1
    /// (default 7, as Capytaine).
    pub far_ratio: f64,
    /// Expansion used beyond (default [`FarField::Quadrupole`]).
    pub far_field: FarField,
}

impl Default for RankineOptions {
    fn default() -> Self {
        RankineOptions {
            far_ratio: 7.0,
            far_field: FarField::Quadrupole,
        }
    }
}

/// Distance below which a field point counts as lying in the panel plane, as a fraction
/// of the panel radius.
pub const IN_PLANE_TOLERANCE: f64 = 1e-10;

/// `∫_S dS/r` and its gradient with the default switch: exact within 7 panel radii of
/// the centroid, monopole + quadrupole beyond. On the panel the normal derivative is the
/// principal value (see the module docs).
pub fn rankine_panel(panel: &Panel, x: Point3<f64>) -> RankineIntegral {
    rankine_panel_with(panel, x, &RankineOptions::default())
}

/// [`rankine_panel`] with an explicit switch criterion.
pub fn rankine_panel_with(
    panel: &Panel,
    x: Point3<f64>,
    options: &RankineOptions,
) -> RankineIntegral {
    let d2 = (x - panel.centroid).norm_squared();
    let limit = options.far_ratio * panel.radius;
    if d2 < limit * limit {
        rankine_exact(panel, x)
    } else {
        rankine_far(panel, x, options.far_field)
    }
}

/// `∫_S dS/r'` over the image of the panel about z = 0 and its gradient with respect to
/// the field point `x` (the mirrored 1/r' term of the Green function).
pub fn rankine_panel_image(panel: &Panel, x: Point3<f64>) -> RankineIntegral {
    rankine_panel_image_with(panel, x, &RankineOptions::default())
}

/// [`rankine_panel_image`] with an explicit switch criterion.
pub fn rankine_panel_image_with(
    panel: &Panel,
    x: Point3<f64>,
    options: &RankineOptions,
) -> RankineIntegral {
    // ∫ 1/|x − ξ'| dS = ∫ 1/|x' − ξ| dS, x' the image of x; ∇ₓ = mirror of ∇ at x'
    let image = Point3::new(x.x, x.y, -x.z);
    let mut r = rankine_panel_with(panel, image, options);
    r.gradient.z = -r.gradient.z;
    r
}

/// The multipole expansion alone (valid far from the panel).
pub fn rankine_far(panel: &Panel, x: Point3<f64>, order: FarField) -> RankineIntegral {
    let rv = x - panel.centroid;
    let r2 = rv.norm_squared();
    let r = r2.sqrt();
    let inv_r3 = 1.0 / (r2 * r);
    let mut potential = panel.area / r;
    let mut gradient = -panel.area * inv_r3 * rv;
    if order == FarField::Quadrupole {
        let m = &panel.second_moment;
        let mr = m * rv;
        let rmr = rv.dot(&mr);
        let tr = m.trace();
        let inv_r5 = inv_r3 / r2;
        let q = 3.0 * rmr - r2 * tr;
        potential += 0.5 * q * inv_r5;
        gradient += (3.0 * mr - tr * rv) * inv_r5 - (2.5 * q * inv_r5 / r2) * rv;
    }
    RankineIntegral {
        potential,
        gradient,
    }
}

/// The exact integral (Hess–Smith / Newman edge formulas) at any distance.
pub fn rankine_exact(panel: &Panel, x: Point3<f64>) -> RankineIntegral {
    let n = panel.normal;
    let verts = panel.vertices();
    let nv = verts.len();
    let tol = IN_PLANE_TOLERANCE * panel.radius;
    let z_raw = (x - panel.centroid).dot(&n);
    let in_plane = z_raw.abs() <= tol;
    let z = if in_plane { 0.0 } else { z_raw };

    let mut sum_hl = 0.0;
    let mut grad_plane = Vector3::zeros();
    for i in 0..nv {
        let a = verts[i];
        let b = verts[(i + 1) % nv];
        let e = b - a;
        let d = e.norm();
        let eh = e / d;
        let m = eh.cross(&n);
        let xa = a - x;
        let h = xa.dot(&m);
        let sa = xa.dot(&eh);
        let sb = sa + d;
        // squared distance from x to the edge line (in-plane part and height)
        let rho2 = {
            let c = (x - a).cross(&eh);
            c.norm_squared()
        };
        let ra = xa.norm();
        let rb = (b - x).norm();
        // x on a vertex of the edge: h = 0 there, so nothing for Φ, and the gradient
        // term is singular as on the segment below (without this, 0 · ∞ = NaN)
        let at_vertex = if sa >= 0.0 { ra + sa } else { rb - sb } <= f64::MIN_POSITIVE;
        let l = if at_vertex {
            continue;
        } else if sa >= 0.0 {
            ((rb + sb) / (ra + sa)).ln()
        } else if sb <= 0.0 {
            ((ra - sa) / (rb - sb)).ln()
        } else if rho2 > (tol * tol).max(f64::MIN_POSITIVE) {
            ((rb + sb) * (ra - sa) / rho2).ln()
        } else {
            // on the edge segment itself: Φ's term has h = 0; the gradient term is singular
            continue;
        };
        sum_hl += h * l;
        grad_plane -= m * l;
    }

    let omega = if in_plane { 0.0 } else { solid_angle(verts, x) };
    RankineIntegral {
        potential: sum_hl - z * omega,
        gradient: grad_plane - omega * n,
    }
}

/// Solid angle `∫_S z/r³ dS` of a planar polygon (vertices counter-clockwise about its
/// normal `n`) seen from `x`, positive when `x` is on the side `n` points to; by Van
/// Oosterom & Strackee's formula `tan(Ω_T/2) = q₁·(q₂×q₃) / (q₁q₂q₃ + (q₁·q₂)q₃ + (q₁·q₃)q₂
/// + (q₂·q₃)q₁)` for each triangle of the fan from vertex 0, `qᵢ = vᵢ − x`. The triple
/// product is `−2A z` for such a triangle, hence the sign flip.
fn solid_angle(verts: &[Point3<f64>], x: Point3<f64>) -> f64 {
    let q0 = verts[0] - x;
    let l0 = q0.norm();
    let mut omega = 0.0;
    for i in 1..verts.len() - 1 {
        let q1 = verts[i] - x;
        let q2 = verts[i + 1] - x;
        let (l1, l2) = (q1.norm(), q2.norm());
        let num = q0.dot(&q1.cross(&q2));
        let den = l0 * l1 * l2 + q0.dot(&q1) * l2 + q0.dot(&q2) * l1 + q1.dot(&q2) * l0;
        omega -= 2.0 * num.atan2(den);
    }
    omega
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};

    /// Reference: adaptive 7-point (degree 5, Radon) cubature on triangles, refined by
    /// splitting into 4 until parent and children agree. Returns [Φ, ∇Φx, ∇Φy, ∇Φz].
    fn reference(panel: &Panel, x: Point3<f64>) -> [f64; 4] {
        let v = panel.vertices();
        let mut out = [0.0; 4];
        for i in 1..v.len() - 1 {
            let tri = [v[0], v[i], v[i + 1]];
            let whole = radon(&tri, x);
            let scale = whole[0].abs() + whole[1..].iter().map(|w| w.abs()).sum::<f64>();
            let r = adapt(&tri, x, whole, 1e-11 * scale, 0);
            for k in 0..4 {
                out[k] += r[k];
            }
        }
        out
    }

    fn integrand(p: Point3<f64>, x: Point3<f64>) -> [f64; 4] {
        let d = p - x;
        let r = d.norm();
        let r3 = r * r * r;
        [1.0 / r, d.x / r3, d.y / r3, d.z / r3]
    }

    fn radon(t: &[Point3<f64>; 3], x: Point3<f64>) -> [f64; 4] {
        let s15 = 15f64.sqrt();
        let (a1, b1) = ((6.0 - s15) / 21.0, (9.0 + 2.0 * s15) / 21.0);
        let (a2, b2) = ((6.0 + s15) / 21.0, (9.0 - 2.0 * s15) / 21.0);
        let (w1, w2) = ((155.0 - s15) / 1200.0, (155.0 + s15) / 1200.0);
        let bary: [([f64; 3], f64); 7] = [
            ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 9.0 / 40.0),
            ([b1, a1, a1], w1),
            ([a1, b1, a1], w1),
            ([a1, a1, b1], w1),
            ([b2, a2, a2], w2),
            ([a2, b2, a2], w2),
            ([a2, a2, b2], w2),
        ];
        let area = 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
        let mut s = [0.0; 4];
        for (l, w) in bary {
            let p = Point3::from(l[0] * t[0].coords + l[1] * t[1].coords + l[2] * t[2].coords);
            let f = integrand(p, x);
            for k in 0..4 {
                s[k] += w * area * f[k];
            }
        }
        s
    }

    fn adapt(
        t: &[Point3<f64>; 3],
        x: Point3<f64>,
        whole: [f64; 4],
        tol: f64,
        depth: u32,
    ) -> [f64; 4] {
        let m01 = nalgebra::center(&t[0], &t[1]);
        let m12 = nalgebra::center(&t[1], &t[2]);
        let m20 = nalgebra::center(&t[2], &t[0]);
        let kids = [
            [t[0], m01, m20],
            [m01, t[1], m12],
            [m20, m12, t[2]],
            [m01, m12, m20],
        ];
        let parts: Vec<[f64; 4]> = kids.iter().map(|k| radon(k, x)).collect();
        let mut sum = [0.0; 4];
        for p in &parts {
            for k in 0..4 {
                sum[k] += p[k];
            }
        }
        let err = (0..4)
            .map(|k| (sum[k] - whole[k]).abs())
            .fold(0.0, f64::max);
        if err < tol || depth >= 9 {
            return sum;
        }
        let mut out = [0.0; 4];
        for (k, kid) in kids.iter().enumerate() {
            let r = adapt(kid, x, parts[k], tol / 2.0, depth + 1);
            for c in 0..4 {
                out[c] += r[c];
            }
        }
        out
    }

    fn skew_quad() -> Panel {
        Panel::quad(
            Point3::new(0.1, -0.2, -1.0),
            Point3::new(1.3, 0.1, -1.2),
            Point3::new(1.1, 0.9, -1.1),
            Point3::new(-0.1, 0.8, -0.95),
        )
        .unwrap()
    }

    fn triangle() -> Panel {
        Panel::triangle(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.2, 0.3),
            Point3::new(0.3, 0.9, -0.2),
        )
        .unwrap()
    }

    /// Points around a panel: far, near (0.01–1 panel size) above interior, edges and
    /// vertices, and in the plane outside.
    fn probe_points(p: &Panel) -> Vec<Point3<f64>> {
        let c = p.centroid;
        let n = p.normal;
        let v = p.vertices();
        let size = p.radius;
        let mut pts = vec![
            c + 3.0 * size * n,
            c - 6.5 * size * n + 2.0 * size * (v[1] - c),
        ];
        for h in [0.01, 0.05, 0.2, 1.0] {
            pts.push(c + h * size * n);
            pts.push(c - h * size * n);
            pts.push(v[1] + h * size * n); // above a vertex
            let mid = nalgebra::center(&v[0], &v[1]);
            pts.push(mid - h * size * n); // below an edge midpoint
            pts.push(mid + 0.3 * (c - mid) + h * size * n); // above, near an edge
        }
        // in the plane, outside: beyond an edge and beyond a vertex
        let mid = nalgebra::center(&v[1], &v[2]);
        pts.push(mid + 0.05 * (mid - c));
        pts.push(mid + 1.0 * (mid - c));
        pts.push(v[0] + 0.02 * (v[0] - c));
        pts
    }

    fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * scale
    }

    #[test]
    fn exact_matches_adaptive_cubature() {
        for p in [skew_quad(), triangle()] {
            for x in probe_points(&p) {
                let e = rankine_exact(&p, x);
                let r = reference(&p, x);
                let gscale = e.gradient.norm().max(1e-3);
                assert!(
                    close(e.potential, r[0], r[0].abs(), 1e-10),
                    "Φ at {x}: {} vs {}",
                    e.potential,
                    r[0]
                );
                for k in 0..3 {
                    assert!(
                        close(e.gradient[k], r[k + 1], gscale, 1e-9),
                        "∇Φ[{k}] at {x}: {} vs {}",
                        e.gradient[k],
                        r[k + 1]
                    );
                }
            }
        }
    }

    /// Field points on a vertex or on the line of an edge (where the edge formulas meet
    /// 0/0): a finite potential equal to the limit from nearby points, no NaN.
    #[test]
    fn points_on_vertices_and_edge_lines() {
        for p in [skew_quad(), triangle()] {
            let v = p.vertices().to_vec();
            let c = p.centroid;
            let size = p.radius;
            let (v0, v1) = (v[0], v[1]);
            let e = (v1 - v0).normalize();
            for x in [
                v0,
                v1,
                v1 + 0.4 * size * e, // on the edge line, beyond v1
                v0 - 0.4 * size * e, // on the edge line, before v0
                v0 + 0.8 * size * p.normal,
            ] {
                let r = rankine_exact(&p, x);
                assert!(r.potential.is_finite(), "Φ at {x}: {}", r.potential);
                // the potential is continuous: compare with a point 1e-7 towards the centroid
                let near = rankine_exact(&p, x + 1e-7 * (c - x));
                assert!(
                    (r.potential - near.potential).abs() < 1e-5 * size,
                    "Φ at {x}: {} vs {} nearby",
                    r.potential,
                    near.potential
                );
                // the gradient is singular on the edge line (log): only no NaN
                assert!(!r.gradient.iter().any(|g| g.is_nan()), "∇Φ at {x}");
            }
        }
    }

    #[test]
    fn self_term_square_and_equilateral_closed_forms() {
        // square of side a, at its centre: 8 right triangles from the centre to the
        // half-edges, each ∫₀^{π/4} (a/2)/cos φ dφ = (a/2) ln(1 + √2): Φ = 4a ln(1 + √2)
        let a = 1.7;
        let sq = Panel::quad(
            Point3::new(0.0, 0.0, -2.0),
            Point3::new(a, 0.0, -2.0),
            Point3::new(a, a, -2.0),
            Point3::new(0.0, a, -2.0),
        )
        .unwrap();
        let s = rankine_exact(&sq, sq.centroid);
        assert!((s.potential - 4.0 * a * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-13);
        assert!(s.gradient.norm() < 1e-13, "{}", s.gradient);
        // equilateral triangle of side a, at its centroid: 6 halves of 60° at distance
        // a/(2√3) from the edges: Φ = 6 (a/(2√3)) ln(sec 60° + tan 60°) = √3 a ln(2 + √3)
        let tri = Panel::triangle(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(a, 0.0, 0.0),
            Point3::new(0.5 * a, 0.5 * 3f64.sqrt() * a, 0.0),
        )
        .unwrap();
        let t = rankine_exact(&tri, tri.centroid);
        assert!((t.potential - 3f64.sqrt() * a * (2.0 + 3f64.sqrt()).ln()).abs() < 1e-13);
        assert!(t.gradient.norm() < 1e-13);
    }

    #[test]
    fn normal_derivative_jumps_by_4pi_across_the_panel() {
        let p = skew_quad();
        let x0 = p.centroid + 0.1 * (p.vertices()[2] - p.centroid);
        let pv = rankine_exact(&p, x0).gradient.dot(&p.normal);
        assert!(pv.abs() < 1e-14, "{pv}");
        let eps = 1e-7 * p.radius;
        let up = rankine_exact(&p, x0 + eps * p.normal)
            .gradient
            .dot(&p.normal);
        let down = rankine_exact(&p, x0 - eps * p.normal)
            .gradient
            .dot(&p.normal);
        let two_pi = 2.0 * std::f64::consts::PI;
        assert!((up + two_pi).abs() < 1e-5, "{up}");
        assert!((down - two_pi).abs() < 1e-5, "{down}");
        // Φ is continuous
        let phi = rankine_exact(&p, x0).potential;
        assert!((rankine_exact(&p, x0 + eps * p.normal).potential - phi).abs() < 1e-6);
    }

    #[test]
    fn gradient_matches_finite_differences() {
        for p in [skew_quad(), triangle()] {
            for x in probe_points(&p) {
                let g = rankine_exact(&p, x).gradient;
                let h = 1e-6 * p.radius;
                for k in 0..3 {
                    let mut dx = Vector3::zeros();
                    dx[k] = h;
                    let fd = (rankine_exact(&p, x + dx).potential
                        - rankine_exact(&p, x - dx).potential)
                        / (2.0 * h);
                    // a central difference across the panel plane straddles the PV jump
                    let z = (x - p.centroid).dot(&p.normal);
                    if z.abs() < 2.0 * h {
                        continue;
                    }
                    assert!(
                        (fd - g[k]).abs() < 1e-6 * g.norm().max(1.0),
                        "k={k} x={x}: fd {fd} vs {}",
                        g[k]
                    );
                }
            }
        }
    }

    #[test]
    fn invariant_under_rotation_and_translation() {
        let p = skew_quad();
        let rot =
            Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, -1.0, 0.7)), 1.234);
        let shift = Vector3::new(5.0, -3.0, 2.0);
        let moved: Vec<Point3<f64>> = p.vertices().iter().map(|v| rot * v + shift).collect();
        let q = Panel::new(&moved).unwrap();
        for x in probe_points(&p) {
            let a = rankine_exact(&p, x);
            let b = rankine_exact(&q, rot * x + shift);
            assert!((a.potential - b.potential).abs() < 1e-12 * a.potential.abs());
            assert!((rot * a.gradient - b.gradient).norm() < 1e-11 * a.gradient.norm().max(1.0));
        }
        // reversing the vertex order flips the normal but not the integral
        let rev: Vec<Point3<f64>> = p.vertices().iter().rev().copied().collect();
        let r = Panel::new(&rev).unwrap();
        for x in probe_points(&p) {
            let a = rankine_exact(&p, x);
            let b = rankine_exact(&r, x);
            assert!((a.potential - b.potential).abs() < 1e-12 * a.potential.abs());
            if (x - p.centroid).dot(&p.normal).abs() > 1e-9 {
                assert!((a.gradient - b.gradient).norm() < 1e-11 * a.gradient.norm().max(1.0));
            }
        }
    }

    #[test]
    fn quad_is_sum_of_its_triangles() {
        let p = skew_quad();
        let v = p.vertices();
        let t1 = Panel::triangle(v[0], v[1], v[2]).unwrap();
        let t2 = Panel::triangle(v[0], v[2], v[3]).unwrap();
        for x in probe_points(&p) {
            let a = rankine_exact(&p, x);
            let b = rankine_exact(&t1, x);
            let c = rankine_exact(&t2, x);
            assert!((a.potential - b.potential - c.potential).abs() < 1e-12 * a.potential.abs());
            // on the shared diagonal the triangles' edge terms are singular: skip those points
            let z = (x - p.centroid).dot(&p.normal);
            if z.abs() > 1e-9 {
                assert!(
                    (a.gradient - b.gradient - c.gradient).norm()
                        < 1e-10 * a.gradient.norm().max(1.0)
                );
            }
        }
    }

    #[test]
    fn image_term_is_the_mirrored_panel() {
        let p = skew_quad();
        let m = p.mirrored_z();
        for x in probe_points(&p) {
            let exact = RankineOptions {
                far_ratio: f64::INFINITY,
                ..RankineOptions::default()
            };
            let a = rankine_panel_image_with(&p, x, &exact);
            let b = rankine_exact(&m, x);
            assert!((a.potential - b.potential).abs() < 1e-12 * a.potential.abs());
            assert!((a.gradient - b.gradient).norm() < 1e-11 * a.gradient.norm().max(1.0));
            let r = {
                let mut s = [0.0; 4];
                let mr = reference(&m, x);
                s.copy_from_slice(&mr);
                s
            };
            assert!((a.potential - r[0]).abs() < 1e-9 * r[0].abs());
        }
    }

    /// Relative error of the far-field expansions against the exact integral at the
    /// switch distance (7 radii), over many directions; also the continuity of
    /// `rankine_panel` across the switch.
    #[test]
    fn far_field_switch_error() {
        let sq = Panel::quad(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        )
        .unwrap();
        let skew = skew_quad();
        let mut worst = [[0.0f64; 2]; 2]; // [monopole, quadrupole] × [Φ, |∇Φ|]
        for p in [&sq, &skew] {
            for i in 0..40 {
                // directions on a spiral over the sphere
                let t = (i as f64 + 0.5) / 40.0;
                let polar = (1.0 - 2.0 * t).acos();
                let az = 2.399_963 * i as f64;
                let dir = Vector3::new(polar.sin() * az.cos(), polar.sin() * az.sin(), polar.cos());
                let x = p.centroid + 7.0 * p.radius * dir;
                let e = rankine_exact(p, x);
                for (k, order) in [FarField::Monopole, FarField::Quadrupole]
                    .into_iter()
                    .enumerate()
                {
                    let f = rankine_far(p, x, order);
                    worst[k][0] = worst[k][0].max((f.potential - e.potential).abs() / e.potential);
                    worst[k][1] =
                        worst[k][1].max((f.gradient - e.gradient).norm() / e.gradient.norm());
                }
            }
        }
        // figures quoted in the module docs
        eprintln!(
            "far field at 7 radii, worst relative error [Φ, |∇Φ|]: monopole {:?}, quadrupole {:?}",
            worst[0], worst[1]
        );
        assert!(
            worst[0][0] < 3.2e-3 && worst[0][1] < 1.0e-2,
            "monopole {:?}",
            worst[0]
        );
        assert!(
            worst[1][0] < 6e-5 && worst[1][1] < 2.5e-4,
            "quadrupole {:?}",
            worst[1]
        );
        assert!(worst[1][0] < worst[0][0] / 5.0);
        // switch: just inside and just outside 7 radii differ by the expansion error only
        let p = &skew;
        let dir = Vector3::new(0.3, 0.4, 0.866).normalize();
        let inside = rankine_panel(p, p.centroid + 6.999_999 * p.radius * dir);
        let outside = rankine_panel(p, p.centroid + 7.000_001 * p.radius * dir);
        assert!((inside.potential - outside.potential).abs() < 1.5e-4 * inside.potential);
    }
}
