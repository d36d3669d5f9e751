//! Integration tests of the Green-function pieces (`seaload::bem::green`): the deep-water
//! wave term against a direct numerical integration of its defining Bessel integral, its
//! derivatives, limits and closed-form imaginary part; the public Rankine API on a panel.
//!
//! The reference integrator below is deliberately a different method from the library's
//! (which integrates an ODE in Z from the closed form at Z = 0 and tabulates): it integrates
//! `PV ∫₀^∞ e^{μZ} J_n(μR)/(μ − 1) dμ` along the real axis, with the pole subtracted on
//! [0, 2], composite 16-point Gauss–Legendre, and the oscillatory tail summed over
//! half-periods with repeated averaging of the partial sums. It uses the library's J₀, J₁,
//! which are checked separately against 30-digit values.

use std::f64::consts::PI;

use nalgebra::{Complex, Point3, Vector3};
use seaload::bem::green::rankine::{rankine_panel, rankine_panel_image};
use seaload::bem::green::special::{j0, j1, y0};
use seaload::bem::green::wave_deep::{
    MEASURED_MAX_RELATIVE_ERROR, wave_deep, wave_reduced, wave_reduced_direct,
};
use seaload::bem::panel::Panel;

/// 16-point Gauss–Legendre on [−1, 1] by Newton iteration.
fn gauss16() -> ([f64; 16], [f64; 16]) {
    let n = 16;
    let mut x = [0.0; 16];
    let mut w = [0.0; 16];
    for i in 0..n {
        let mut t = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..60 {
            let (mut p0, mut p1) = (1.0, t);
            for m in 1..n {
                let mf = m as f64;
                let p2 = ((2.0 * mf + 1.0) * t * p1 - mf * p0) / (mf + 1.0);
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
            t -= p1 / dp;
        }
        x[i] = t;
        w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

fn gl(f: &dyn Fn(f64) -> f64, a: f64, b: f64, g: &([f64; 16], [f64; 16])) -> f64 {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    g.0.iter()
        .zip(&g.1)
        .map(|(t, w)| w * h * f(c + h * t))
        .sum()
}

/// `PV ∫₀^∞ e^{μZ} J_n(μR)/(μ − 1) dμ`, n = 0 or 1.
fn reference_pv(r: f64, z: f64, order: u32, g: &([f64; 16], [f64; 16])) -> f64 {
    let bessel = |x: f64| if order == 0 { j0(x) } else { j1(x) };
    let f = |t: f64| (t * z).exp() * bessel(t * r);
    let f1 = f(1.0);
    // [0, 2] with the pole subtracted (PV ∫₀² dμ/(μ − 1) = 0); panels symmetric about 1
    let panels = (2.0 * (r.max(1.0) * 2.0 + 8.0)).ceil() as usize;
    let h = 2.0 / panels as f64;
    let mut near = 0.0;
    for p in 0..panels {
        let (a, b) = (p as f64 * h, (p + 1) as f64 * h);
        near += gl(&|t| (f(t) - f1) / (t - 1.0), a, b, g);
    }
    // tail [2, ∞): widths growing geometrically up to a half period π/R
    let half = if r > 0.0 { PI / r } else { f64::INFINITY };
    let integrand = |t: f64| f(t) / (t - 1.0);
    let mut t: f64 = 2.0;
    let mut partial = Vec::new();
    let mut sum = 0.0;
    for _ in 0..4000 {
        let w = (0.5 * t).min(half);
        let piece = gl(&integrand, t, t + w, g);
        sum += piece;
        t += w;
        if w >= half {
            partial.push(sum);
        }
        // exponential decay done
        if (t * z).exp() / t < 1e-18 {
            return near + sum;
        }
        if partial.len() >= 160 {
            break;
        }
    }
    if partial.is_empty() {
        return near + sum;
    }
    // repeated averaging of the half-period partial sums (alternating tail)
    let mut s = partial[partial.len() - 40..].to_vec();
    for _ in 0..20 {
        s = s.windows(2).map(|p| 0.5 * (p[0] + p[1])).collect();
    }
    near + s[s.len() - 1]
}

/// Reference F, F_R, F_Z: F_R = −(1 + Z/ρ)/R − PV∫ e^{μZ}J₁(μR)/(μ−1) (from
/// μ/(μ−1) = 1 + 1/(μ−1) and ∫ e^{μZ}J₁(μR)dμ = (1 + Z/ρ)/R), F_Z = F + 1/ρ likewise.
fn reference(r: f64, z: f64, g: &([f64; 16], [f64; 16])) -> (f64, f64, f64) {
    let rho = r.hypot(z);
    let f = reference_pv(r, z, 0, g);
    let f_r = if r == 0.0 {
        0.0
    } else {
        -(1.0 + z / rho) / r - reference_pv(r, z, 1, g)
    };
    (f, f_r, f + 1.0 / rho)
}

fn sweep_points() -> Vec<(f64, f64)> {
    let rs: [f64; 21] = [
        0.0, 1e-6, 1e-3, 0.02, 0.1, 0.37, 0.9, 1.6, 2.405, 3.7, 5.52, 7.9, 11.0, 14.93, 18.7,
        19.95, 20.05, 23.0, 31.0, 47.0, 66.0,
    ];
    let zs: [f64; 14] = [
        0.0, -1e-6, -1e-3, -0.03, -0.2, -0.7, -1.5, -3.1, -6.0, -11.0, -19.95, -20.05, -27.0, -45.0,
    ];
    let mut pts = Vec::new();
    for &r in &rs {
        for &z in &zs {
            if r.hypot(z) > 1e-9 {
                pts.push((r, z));
            }
        }
    }
    // a pseudo-random scatter over the table interior and its edges
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..60 {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (s >> 11) as f64 / (1u64 << 53) as f64;
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let v = (s >> 11) as f64 / (1u64 << 53) as f64;
        pts.push((24.0 * u, -24.0 * v * v));
    }
    pts
}

/// The 1e-4 accuracy requirement of issue 7 over the whole (R, Z) range, relative to the
/// modulus of the complex wave term (for G_w) and of the complex gradient (for its
/// derivatives); the figures go to the module docs of `wave_deep`.
#[test]
fn wave_term_matches_direct_integration_to_1e4() {
    let g = gauss16();
    let mut worst = [0.0f64; 3];
    let mut at = [(0.0, 0.0); 3];
    let pts = sweep_points();
    for &(r, z) in &pts {
        let (f, f_r, f_z) = reference(r, z, &g);
        let t = wave_reduced(r, z);
        let ez = z.exp();
        let g_mod = Complex::new(f, PI * ez * j0(r)).norm();
        let grad_mod = (Complex::new(f_r, -PI * ez * j1(r)).norm_sqr()
            + Complex::new(f_z, PI * ez * j0(r)).norm_sqr())
        .sqrt();
        let e = [
            (t.f - f).abs() / g_mod,
            (t.f_r - f_r).abs() / grad_mod,
            (t.f_z - f_z).abs() / grad_mod,
        ];
        for k in 0..3 {
            if e[k] > worst[k] {
                worst[k] = e[k];
                at[k] = (r, z);
            }
        }
    }
    eprintln!(
        "wave term over {} points: worst relative error G {:.2e} at {:?}, dG/dR {:.2e} at {:?}, dG/dZ {:.2e} at {:?}",
        pts.len(),
        worst[0],
        at[0],
        worst[1],
        at[1],
        worst[2],
        at[2]
    );
    for k in 0..3 {
        assert!(
            worst[k] < 1e-4,
            "component {k}: {:e} at {:?}",
            worst[k],
            at[k]
        );
        assert!(worst[k] <= MEASURED_MAX_RELATIVE_ERROR[k] * 1.01 + 1e-12);
    }
}

/// The table's derivatives against central differences of the exact one-dimensional form
/// (the cubic interpolant itself is only continuous across cells, so its own difference
/// quotient is not what the library returns: F_R is tabulated, F_Z = F + 1/ρ).
#[test]
fn derivatives_match_finite_differences() {
    for &(r, z) in &[
        (0.3, -0.2),
        (2.0, -1.0),
        (7.5, -0.05),
        (19.99, -3.0),
        (25.0, -0.4),
        (4.0, -25.0),
        (0.05, -0.001),
    ] {
        let t = wave_reduced(r, z);
        // h balances truncation (h²) against the ~1e-9 absolute noise of the Struve series
        // near R = 20 (A&S 12.1.3 loses digits to cancellation there)
        let h = 1e-3 * r.hypot(z).min(1.0);
        let f = |r: f64, z: f64| wave_reduced_direct(r, z).f;
        let dr = (f(r + h, z) - f(r - h, z)) / (2.0 * h);
        let dz = (f(r, z + h) - f(r, z - h)) / (2.0 * h);
        let scale = t.f_r.hypot(t.f_z).max(1e-3);
        assert!(
            (dr - t.f_r).abs() < 1e-4 * scale,
            "({r},{z}) F_R {} fd {dr}",
            t.f_r
        );
        assert!(
            (dz - t.f_z).abs() < 1e-4 * scale,
            "({r},{z}) F_Z {} fd {dz}",
            t.f_z
        );
    }
}

/// A denser sweep (60 × 60 points over R ∈ [0, 30], Z ∈ [−30, 0], graded towards 0),
/// slow in debug builds: `cargo test --release --test green -- --ignored --nocapture`.
#[test]
#[ignore = "dense sweep, about 3,600 reference integrations; run in release, figure in wave_deep docs"]
fn wave_term_dense_sweep() {
    let g = gauss16();
    let mut worst = [0.0f64; 3];
    let n = 60;
    for i in 0..n {
        for j in 0..n {
            let r = 30.0 * (i as f64 / (n - 1) as f64).powi(2);
            let z = -30.0 * (j as f64 / (n - 1) as f64).powi(3);
            if r.hypot(z) < 1e-9 {
                continue;
            }
            let (f, f_r, f_z) = reference(r, z, &g);
            let t = wave_reduced(r, z);
            let ez = z.exp();
            let g_mod = Complex::new(f, PI * ez * j0(r)).norm();
            let grad_mod = (Complex::new(f_r, -PI * ez * j1(r)).norm_sqr()
                + Complex::new(f_z, PI * ez * j0(r)).norm_sqr())
            .sqrt();
            worst[0] = worst[0].max((t.f - f).abs() / g_mod);
            worst[1] = worst[1].max((t.f_r - f_r).abs() / grad_mod);
            worst[2] = worst[2].max((t.f_z - f_z).abs() / grad_mod);
        }
    }
    eprintln!(
        "dense sweep: worst relative error G {:.2e}, dG/dR {:.2e}, dG/dZ {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w < 1e-4), "{worst:?}");
}

#[test]
fn dimensional_form_scaling_and_imaginary_part() {
    let k = 0.37;
    for &(rh, zs) in &[(0.5, -0.3), (10.0, -2.0), (80.0, -0.1), (3.0, -60.0)] {
        let w = wave_deep(rh, zs, k);
        let (r, z) = (k * rh, k * zs);
        let red = wave_reduced(r, z);
        // imaginary parts: 2πk e^Z J₀(R), −2πk² e^Z J₁(R), 2πk² e^Z J₀(R), with J₀ and J₁
        // from a table accurate to 2e-10 absolute (special::j0_j1_tabulated)
        let ez = z.exp();
        let tol = 2.0 * PI * k * ez * 2e-10;
        assert!((w.g.im - 2.0 * PI * k * ez * j0(r)).abs() < tol);
        assert!((w.dg_dr.im + 2.0 * PI * k * k * ez * j1(r)).abs() < k * tol);
        assert!((w.dg_dz.im - 2.0 * PI * k * k * ez * j0(r)).abs() < k * tol);
        assert!((w.g.re - 2.0 * k * red.f).abs() < 1e-15);
        // dimensional derivatives against finite differences of the complex term
        let h = 1e-6;
        let fd_r = (wave_deep(rh + h, zs, k).g - wave_deep(rh - h, zs, k).g) / (2.0 * h);
        let fd_z = (wave_deep(rh, zs + h, k).g - wave_deep(rh, zs - h, k).g) / (2.0 * h);
        let scale = (w.dg_dr.norm_sqr() + w.dg_dz.norm_sqr()).sqrt();
        assert!((fd_r - w.dg_dr).norm() < 2e-4 * scale, "{fd_r} {}", w.dg_dr);
        assert!((fd_z - w.dg_dz).norm() < 2e-4 * scale, "{fd_z} {}", w.dg_dz);
    }
}

#[test]
fn limits_far_field_and_deep_decay() {
    // R → ∞: G_w/(2k) → iπ e^Z H₀⁽¹⁾(R) with H₀⁽¹⁾ = J₀ + iY₀, up to −1/ρ + O(ρ⁻³)
    for &(r, z) in &[(50.0, -0.5), (200.0, -1.0), (1000.0, 0.0)] {
        let red = wave_reduced(r, z);
        let ez = z.exp();
        let outgoing = Complex::new(0.0, PI * ez) * Complex::new(j0(r), y0(r));
        let got = Complex::new(red.f, PI * ez * j0(r));
        let rho = r.hypot(z);
        assert!(
            (got - outgoing + 1.0 / rho).norm() < 2.0 / (rho * rho),
            "{r} {z}"
        );
    }
    // Z → −∞ at R = 0: F(0, −a) = −e^{−a} Ei(a) ~ −(1/a)(1 + 1/a + 2/a² + …)
    for a in [30.0, 100.0, 1000.0] {
        let f = wave_reduced(0.0, -a).f;
        let series = -(1.0 + 1.0 / a + 2.0 / (a * a) + 6.0 / (a * a * a)) / a;
        assert!((f - series).abs() < 30.0 / a.powi(5), "{a}: {f} {series}");
    }
    // the imaginary part and the oscillatory real part vanish like e^Z
    let deep = wave_deep(5.0, -50.0, 1.0);
    assert!(deep.g.im.abs() < 1e-20);
}

#[test]
fn rankine_api_on_a_waterline_panel() {
    // a vertical panel touching z = 0: its image shares the waterline edge
    let p = Panel::quad(
        Point3::new(0.0, 0.0, -1.0),
        Point3::new(1.0, 0.0, -1.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 0.0, 0.0),
    )
    .unwrap();
    let direct = rankine_panel(&p, p.centroid);
    let image = rankine_panel_image(&p, p.centroid);
    // the image panel is the square [0,1]×{0}×[0,1]: centroid at distance 1 from it,
    // in its plane, below its lower edge; both values finite and positive
    assert!(direct.potential > image.potential && image.potential > 0.0);
    // symmetry about the vertical plane x = 0.5: no x component for either
    assert!(direct.gradient.x.abs() < 1e-12 && image.gradient.x.abs() < 1e-12);
    // the image pulls the field point up (towards z > 0): ∫(ξ' − x)/r'³ has z > 0
    assert!(image.gradient.z > 0.0);
}

/// On a closed polyhedron with outward normals, the solid angles of all other panels seen
/// from a panel centroid add up to −2π (the point sees the inside half of space), so that
/// `Σⱼ nⱼ·∇Φⱼ(xᵢ) = −Σⱼ Ωⱼ = 2π` with the principal value 0 for the panel itself: the
/// identity behind `½ + Σⱼ K_ij = 1`-type checks of the assembly. Exact integrals give it
/// to round-off; the default far-field switch to the error of the expansion.
#[test]
fn closed_surface_solid_angle_identity() {
    // cube [−1, 1]³ with 4 × 4 panels a face, outward normals
    let n = 4;
    let mut panels = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..n {
                for j in 0..n {
                    let a = -1.0 + 2.0 * i as f64 / n as f64;
                    let b = -1.0 + 2.0 * j as f64 / n as f64;
                    let h = 2.0 / n as f64;
                    let corner = |u: f64, v: f64| {
                        let mut p = [0.0; 3];
                        p[axis] = sign;
                        p[(axis + 1) % 3] = u;
                        p[(axis + 2) % 3] = v;
                        Point3::new(p[0], p[1], p[2])
                    };
                    let mut q = vec![
                        corner(a, b),
                        corner(a + h, b),
                        corner(a + h, b + h),
                        corner(a, b + h),
                    ];
                    if sign < 0.0 {
                        q.reverse();
                    }
                    panels.push(Panel::new(&q).unwrap());
                }
            }
        }
    }
    for p in &panels {
        let outward = p.centroid.coords.dot(&p.normal);
        assert!(outward > 0.0);
    }
    let mut worst_exact = 0.0f64;
    let mut worst_default = 0.0f64;
    for pi in &panels {
        let x = pi.centroid;
        let exact: f64 = panels
            .iter()
            .map(|pj| {
                pj.normal
                    .dot(&seaload::bem::green::rankine::rankine_exact(pj, x).gradient)
            })
            .sum();
        let default: f64 = panels
            .iter()
            .map(|pj| pj.normal.dot(&rankine_panel(pj, x).gradient))
            .sum();
        worst_exact = worst_exact.max((exact - 2.0 * PI).abs());
        worst_default = worst_default.max((default - 2.0 * PI).abs());
    }
    assert!(worst_exact < 1e-12, "{worst_exact}");
    assert!(worst_default < 1e-3, "{worst_default}");
}

/// The 3-D form: symmetric in the two points, and its gradient against central
/// differences in x, y and z.
#[test]
fn wave_term_between_points() {
    use seaload::bem::green::wave_deep::wave_deep_at;
    let k = 0.8;
    let x = Point3::new(1.3, -0.4, -0.7);
    let xi = Point3::new(-2.1, 0.9, -1.9);
    let (g, grad) = wave_deep_at(x, xi, k);
    let (g_swapped, _) = wave_deep_at(xi, x, k);
    assert!((g - g_swapped).norm() < 1e-15 * g.norm());
    let h = 1e-5;
    for c in 0..3 {
        let mut d = Vector3::zeros();
        d[c] = h;
        let fd = (wave_deep_at(x + d, xi, k).0 - wave_deep_at(x - d, xi, k).0) / (2.0 * h);
        assert!(
            (fd - grad[c]).norm() < 1e-4 * grad.norm(),
            "{c}: {fd} {}",
            grad[c]
        );
    }
    // vertically above each other: no horizontal gradient
    let (_, g0) = wave_deep_at(Point3::new(0.0, 0.0, -1.0), Point3::new(0.0, 0.0, -2.0), k);
    assert_eq!(g0.x.norm() + g0.y.norm(), 0.0);
}
