//! The frequency-dependent (wave) part of the Green function as seen by the assembly,
//! behind a trait so that a second Green function (finite depth) can be plugged in.
//!
//! The assembly writes the Green function as
//!
//! ```text
//! G(x, ξ) = −(1/4π) [ 1/r + 1/r₁ + G_w(x, ξ) ]
//! ```
//!
//! and integrates `1/r` and `1/r₁` exactly over near panels itself
//! ([`crate::bem::green::rankine`]). A [`WaveGreen`] supplies `G_w` and its gradient with
//! respect to the field point, evaluated between two points (one-point quadrature over
//! the source panel), and, optionally, the coefficient of a logarithmic singularity at
//! the free surface that the assembly then integrates over near panels (see
//! [`surface_log_integral`]).
//!
//! ## The free-surface logarithm
//!
//! In deep water (see [`crate::bem::green::wave_deep`]) `G_w = 2k[F + iπ e^Z J₀(R)]` with
//! `F = T_A − e^Z [ln(ρ − Z) + ρ − R]`, `ρ − Z = k (r₁ − (z + ζ))`, `r₁` the distance from
//! `x` to the image `ξ' = (ξ_x, ξ_y, −ξ_z)`. So
//!
//! ```text
//! G_w = G_s + (smooth),   G_s = c · ln(k (r₁ − s)),   s = z + ζ ≤ 0,   c = −2k,
//! ∇ₓG_s = c [ (x − ξ)_h / (r₁ (r₁ − s))  −  e_z / r₁ ]
//! ```
//!
//! (`∂_s ln(r₁ − s) = −1/r₁`). `G_s` is singular where `x` meets the image of a source
//! point: for panels on or near z = 0 (a lid, waterline panels with themselves and their
//! neighbours) the one-point rule is poor. The assembly then takes the one-point rule for
//! `G_w − G_s` only and integrates `G_s` over the panel: its vertical gradient exactly as
//! `−c ∫ dS/r₁` (the Rankine image integral), its value and horizontal gradient with a
//! Duffy-type fan quadrature centred on the projection of the image of `x` on the panel
//! plane ([`surface_log_integral`]).

use nalgebra::{Complex, Point3, Vector3};

use crate::bem::green::finite_depth::FiniteDepth;
use crate::bem::green::finite_depth_limit::infinite_frequency_term;
use crate::bem::green::wave_deep::wave_deep_at;
use crate::bem::panel::Panel;

/// Complex number of the assembly (`exp(−iωt)` amplitudes).
pub type C64 = Complex<f64>;

/// The wave part `G_w` of a free-surface Green function for one frequency.
pub trait WaveGreen: Sync {
    /// `G_w(x, ξ)` (1/m) and its gradient with respect to the field point `x` (1/m²),
    /// both points in the earth frame (m) at or below z = 0. Must be symmetric in the two
    /// points: `G_w(x, ξ) = G_w(ξ, x)`; the assembly evaluates each pair once.
    fn eval(&self, x: Point3<f64>, xi: Point3<f64>) -> (C64, Vector3<C64>);

    /// Coefficient `c` (1/m) of the free-surface logarithm `c · ln(k(r₁ − (z+ζ)))` contained
    /// in `G_w` that the assembly must integrate over near panels, and the wavenumber `k`
    /// used inside the logarithm (1/m). `None`: nothing to integrate specially.
    fn surface_log(&self) -> Option<(f64, f64)> {
        None
    }

    /// `(G_w, ∂G_w/∂r_h, ∂G_w/∂z, ∂G_w/∂ζ)` for a pair of points at horizontal distance
    /// `r_h` (m), `z` the field point's height and `zeta` the source's (m). `G_w` being
    /// symmetric, these serve both orders of the pair (the horizontal direction changes
    /// sign, `∂/∂ζ` becomes the field point's derivative), so the assembly evaluates each
    /// unordered pair once. The default derives them from [`WaveGreen::eval`] (twice).
    fn eval_radial(&self, r_h: f64, z: f64, zeta: f64) -> (C64, C64, C64, C64) {
        let x = Point3::new(r_h, 0.0, z);
        let xi = Point3::new(0.0, 0.0, zeta);
        let (g, grad) = self.eval(x, xi);
        let (_, grad_back) = self.eval(xi, x);
        (g, grad.x, grad.z, grad_back.z)
    }

    /// The sign `s_i` of the free-surface image `1/r₁` that goes with this wave term: +1
    /// at finite frequency (the default), −1 for an infinite-frequency term.
    fn image_sign(&self) -> f64 {
        1.0
    }
}

/// Deep-water wave term ([`crate::bem::green::wave_deep`]) at wavenumber `k = ω²/g` (1/m).
#[derive(Debug, Clone, Copy)]
pub struct DeepWater {
    /// Wavenumber (1/m), > 0.
    pub k: f64,
    /// Integrate the free-surface logarithm over near panels (default true); false gives
    /// the plain one-point rule (as Capytaine's defaults).
    pub surface_log: bool,
}

impl WaveGreen for DeepWater {
    fn eval(&self, x: Point3<f64>, xi: Point3<f64>) -> (C64, Vector3<C64>) {
        wave_deep_at(x, xi, self.k)
    }

    fn surface_log(&self) -> Option<(f64, f64)> {
        self.surface_log.then_some((-2.0 * self.k, self.k))
    }

    fn eval_radial(&self, r_h: f64, z: f64, zeta: f64) -> (C64, C64, C64, C64) {
        let w = crate::bem::green::wave_deep::wave_deep(r_h, z + zeta, self.k);
        (w.g, w.dg_dr, w.dg_dz, w.dg_dz)
    }
}

/// Finite-depth wave term ([`crate::bem::green::finite_depth`]) for one frequency and
/// depth. It contains the deep-water term of wavenumber `ν = ω²/g` and so its
/// free-surface logarithm, `c = −2ν` (integrated over near panels like the deep one),
/// and the sea-bed image `1/r₂`, taken with one point per panel (panels close to the sea
/// bed compared with their size are not treated specially).
#[derive(Debug, Clone)]
pub struct FiniteDepthWater {
    /// The tabulated wave term.
    pub green: FiniteDepth,
    /// Integrate the free-surface logarithm over near panels (as [`DeepWater`]).
    pub surface_log: bool,
}

impl WaveGreen for FiniteDepthWater {
    fn eval(&self, x: Point3<f64>, xi: Point3<f64>) -> (C64, Vector3<C64>) {
        self.green.wave_term_at(x, xi)
    }

    fn surface_log(&self) -> Option<(f64, f64)> {
        let nu = self.green.nu();
        self.surface_log.then_some((-2.0 * nu, nu))
    }

    fn eval_radial(&self, r_h: f64, z: f64, zeta: f64) -> (C64, C64, C64, C64) {
        let w = self.green.wave_term(r_h, z, zeta);
        (w.g, w.dg_dr, w.dg_dz, w.dg_dzeta)
    }
}

/// The infinite-frequency term of water of depth `depth_m` (m): the sea-bed images of
/// [`crate::bem::green::finite_depth_limit`], with the free-surface image sign −1.
#[derive(Debug, Clone, Copy)]
pub struct FiniteDepthInfinite {
    /// Depth (m), > 0.
    pub depth_m: f64,
}

impl WaveGreen for FiniteDepthInfinite {
    fn eval(&self, x: Point3<f64>, xi: Point3<f64>) -> (C64, Vector3<C64>) {
        let dx = x.x - xi.x;
        let dy = x.y - xi.y;
        let rh = dx.hypot(dy);
        let w = infinite_frequency_term(rh, x.z, xi.z, self.depth_m);
        let (cx, cy) = if rh > 0.0 {
            (w.dg_dr * (dx / rh), w.dg_dr * (dy / rh))
        } else {
            (C64::new(0.0, 0.0), C64::new(0.0, 0.0))
        };
        (w.g, Vector3::new(cx, cy, w.dg_dz))
    }

    fn eval_radial(&self, r_h: f64, z: f64, zeta: f64) -> (C64, C64, C64, C64) {
        let w = infinite_frequency_term(r_h, z, zeta, self.depth_m);
        (w.g, w.dg_dr, w.dg_dz, w.dg_dzeta)
    }

    fn image_sign(&self) -> f64 {
        -1.0
    }
}

/// `G_s = c ln(k(r₁ − s))` and its gradient with respect to `x` between two points (see
/// the module docs); `c`, `k` from [`WaveGreen::surface_log`].
pub fn surface_log_at(x: Point3<f64>, xi: Point3<f64>, c: f64, k: f64) -> (f64, Vector3<f64>) {
    let s = (x.z + xi.z).min(0.0);
    let dx = x.x - xi.x;
    let dy = x.y - xi.y;
    let r1 = (dx * dx + dy * dy + s * s).sqrt();
    let d = r1 - s;
    let g = c * (k * d).ln();
    let h = c / (r1 * d);
    (g, Vector3::new(h * dx, h * dy, -c / r1))
}

/// 8-point Gauss–Legendre nodes and weights on [0, 1].
#[allow(clippy::excessive_precision)]
const GL8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_180_99),
    (0.591_717_321_247_824_9, 0.181_341_891_689_180_99),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// `∫_panel G_s(x, ξ) dS_ξ` (1/m · m²) and the horizontal part of `∫ ∇ₓG_s dS` (m⁰), by a
/// fan of triangles from `p`, the projection of the image `x' = (x, y, −z)` on the panel
/// plane, with a Duffy map `ξ = p + u (a + t(b − a) − p)` (Jacobian `2·area·u`, which
/// cancels the near-singular behaviour at `p`) and 8 × 8 Gauss points per triangle. The
/// triangles carry signed areas, so `p` may lie outside the panel. The vertical part of
/// the gradient is left to the caller, who has it exactly as `−c ∫ dS/r₁`.
pub fn surface_log_integral(panel: &Panel, x: Point3<f64>, c: f64, k: f64) -> (f64, Vector3<f64>) {
    let image = Point3::new(x.x, x.y, -x.z);
    let n = panel.normal;
    let p = image - (image - panel.centroid).dot(&n) * n;
    let verts = panel.vertices();
    let nv = verts.len();
    let mut value = 0.0;
    let mut grad_h = Vector3::zeros();
    for e in 0..nv {
        let a = verts[e];
        let b = verts[(e + 1) % nv];
        let area2 = (a - p).cross(&(b - p)).dot(&n); // twice the signed area
        if area2.abs() <= 1e-14 * panel.area {
            continue;
        }
        for &(u, wu) in &GL8 {
            for &(t, wt) in &GL8 {
                let q = p + u * ((a - p) + t * (b - a));
                let (g, grad) = surface_log_at(x, q, c, k);
                let w = wu * wt * area2 * u;
                value += w * g;
                grad_h += w * Vector3::new(grad.x, grad.y, 0.0);
            }
        }
    }
    (value, grad_h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lid_square(h: f64, depth: f64) -> Panel {
        Panel::quad(
            Point3::new(-h, -h, -depth),
            Point3::new(h, -h, -depth),
            Point3::new(h, h, -depth),
            Point3::new(-h, h, -depth),
        )
        .unwrap()
    }

    /// Brute force: midpoint rule on a fine grid of the square.
    fn brute(h: f64, depth: f64, x: Point3<f64>, c: f64, k: f64, m: usize) -> (f64, Vector3<f64>) {
        let d = 2.0 * h / m as f64;
        let mut v = 0.0;
        let mut g = Vector3::zeros();
        for i in 0..m {
            for j in 0..m {
                let q = Point3::new(-h + (i as f64 + 0.5) * d, -h + (j as f64 + 0.5) * d, -depth);
                let (a, b) = surface_log_at(x, q, c, k);
                v += a * d * d;
                g += b * d * d;
            }
        }
        (v, g)
    }

    #[test]
    fn log_integral_on_a_lid_panel_matches_brute_force() {
        let (h, depth, k) = (0.1, 0.01, 1.3);
        let c = -2.0 * k;
        let p = lid_square(h, depth);
        for x in [
            Point3::new(0.0, 0.0, -depth),
            Point3::new(0.03, -0.02, -depth),
            Point3::new(0.15, 0.05, -0.02),
        ] {
            let (v, g) = surface_log_integral(&p, x, c, k);
            let (vb, gb) = brute(h, depth, x, c, k, 1200);
            assert!((v - vb).abs() < 2e-4 * vb.abs(), "{v} vs {vb}");
            assert!(
                (g.x - gb.x).abs() < 2e-3 * (gb.norm() + 1e-3),
                "{g} vs {gb}"
            );
            assert!(
                (g.y - gb.y).abs() < 2e-3 * (gb.norm() + 1e-3),
                "{g} vs {gb}"
            );
        }
        // the one-point rule is far off on the panel itself: the point of the correction
        let x = Point3::new(0.0, 0.0, -depth);
        let one_point = surface_log_at(x, p.centroid, c, k).0 * p.area;
        let (v, _) = surface_log_integral(&p, x, c, k);
        assert!((one_point - v).abs() > 0.2 * v.abs());
    }

    #[test]
    fn surface_log_gradient_is_the_derivative() {
        let (c, k) = (-2.0, 1.0);
        let x = Point3::new(0.1, -0.2, -0.05);
        let xi = Point3::new(-0.05, 0.1, -0.1);
        let (_, g) = surface_log_at(x, xi, c, k);
        let e = 1e-6;
        for d in 0..3 {
            let mut xp = x;
            let mut xm = x;
            xp[d] += e;
            xm[d] -= e;
            let fd = (surface_log_at(xp, xi, c, k).0 - surface_log_at(xm, xi, c, k).0) / (2.0 * e);
            assert!((fd - g[d]).abs() < 1e-6, "{d}: {fd} vs {}", g[d]);
        }
    }
}
