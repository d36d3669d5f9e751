//! The finite-depth Green function at infinite frequency, for `A(∞)` in water of depth `h`.
//!
//! At ω = ∞ the free-surface condition becomes `φ = 0` on z = 0, and the sea bed keeps
//! `∂φ/∂z = 0` on z = −h. The Green function of that strip is
//!
//! ```text
//! G(x, ξ) = −(1/4π) [ 1/r − 1/r₁ + G_∞^h(R, z, ζ) ],
//! ```
//!
//! the assembly integrating `1/r − 1/r₁` over the panels and this module giving the rest,
//! the images about the sea bed and their repeated reflections, two representations:
//!
//! - **images** (`R < h`): with `ρ(s) = √(R² + s²)`,
//!   `G_∞^h = Σ_{m ≠ 0} (−1)^m [1/ρ(z − ζ − 2mh) − 1/ρ(z + ζ − 2mh)]`
//!   (the reflections of `ξ` about z = 0 and z = −h: `ζ + 2mh` with sign `(−1)^m`,
//!   `−ζ + 2mh` with sign `−(−1)^m`; m = 0 is `1/r − 1/r₁`). The terms `m` and `−m` cancel to
//!   `O(m⁻³)` and alternate; the sum is taken to `|m| = 48` and the last two partial sums
//!   averaged.
//! - **eigenfunctions** (`R ≥ h`): `1/r − 1/r₁ + G_∞^h = (4/h) Σ_{n≥1} sin λ_n z sin λ_n ζ
//!   K₀(λ_n R)`, `λ_n = (n − ½)π/h` (the modes with `sin λz = 0` at z = 0 and
//!   `cos λh = 0`, normalised by `∫ sin² = h/2`, and `2K₀` the 2-D Green function of
//!   `∇² − λ²` for `∇²G = −4πδ`); terms until `K₀(λ_n R)` falls below 10⁻¹⁶ of the first,
//!   then `1/r − 1/r₁` subtracted in closed form.
//!
//! The two agree to 10⁻⁷ of `1/h` at R = h, and the images meet the sea-bed condition to
//! 10⁻⁸ (the truncated sum leaves the last images unpaired; unit tests below).

use std::f64::consts::PI;

use super::finite_depth::{FiniteWaveTerm, bessel_k0_k1};
use nalgebra::Complex;

/// Image pairs summed on each side for `R < h`.
const IMAGE_PAIRS: i32 = 48;

/// `G_∞^h` and its derivatives `(∂_R, ∂_z, ∂_ζ)` (1/m, 1/m²) at horizontal distance
/// `r_h ≥ 0` (m) between a field point at height `z` and a source at `zeta` (m, both in
/// `[−h, 0]`, clamped), depth `depth_m > 0` (m). Real; returned as a [`FiniteWaveTerm`].
pub fn infinite_frequency_term(r_h: f64, z: f64, zeta: f64, depth_m: f64) -> FiniteWaveTerm {
    let h = depth_m;
    let z = z.clamp(-h, 0.0);
    let zeta = zeta.clamp(-h, 0.0);
    let [g, dr, dz, dzeta] = if r_h >= h {
        by_eigenfunctions(r_h, z, zeta, h)
    } else {
        by_images(r_h, z, zeta, h)
    };
    let c = |v: f64| Complex::new(v, 0.0);
    FiniteWaveTerm {
        g: c(g),
        dg_dr: c(dr),
        dg_dz: c(dz),
        dg_dzeta: c(dzeta),
    }
}

/// `(1/ρ(s), ∂_R, ∂_s)` of `1/√(R² + s²)`.
fn inv(r_h: f64, s: f64) -> (f64, f64, f64) {
    let rho = r_h.hypot(s);
    let i3 = 1.0 / (rho * rho * rho);
    (1.0 / rho, -r_h * i3, -s * i3)
}

fn by_images(r_h: f64, z: f64, zeta: f64, h: f64) -> [f64; 4] {
    let mut sum = [0.0; 4];
    let mut prev = sum;
    for m in 1..=IMAGE_PAIRS {
        prev = sum;
        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
        for mm in [m, -m] {
            let o = 2.0 * mm as f64 * h;
            let (a, ar, as_) = inv(r_h, z - zeta - o);
            let (b, br, bs) = inv(r_h, z + zeta - o);
            sum[0] += sign * (a - b);
            sum[1] += sign * (ar - br);
            sum[2] += sign * (as_ - bs);
            sum[3] += sign * (-as_ - bs);
        }
    }
    [0, 1, 2, 3].map(|i| 0.5 * (sum[i] + prev[i]))
}

fn by_eigenfunctions(r_h: f64, z: f64, zeta: f64, h: f64) -> [f64; 4] {
    let mut s = [0.0; 4];
    let mut first = 0.0;
    for n in 1..400 {
        let lam = (n as f64 - 0.5) * PI / h;
        let (k0, k1) = bessel_k0_k1(lam * r_h);
        if n == 1 {
            first = k0;
        } else if k0 < 1e-16 * first {
            break;
        }
        let (sz, cz) = (lam * z).sin_cos();
        let (sq, cq) = (lam * zeta).sin_cos();
        let f = 4.0 / h;
        s[0] += f * sz * sq * k0;
        s[1] -= f * sz * sq * lam * k1;
        s[2] += f * lam * cz * sq * k0;
        s[3] += f * lam * sz * cq * k0;
    }
    let (a, ar, az) = inv(r_h, z - zeta);
    let (b, br, bz) = inv(r_h, z + zeta);
    [
        s[0] - (a - b),
        s[1] - (ar - br),
        s[2] - (az - bz),
        s[3] - (-az - bz),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_and_eigenfunctions_agree_at_r_equal_h() {
        let h = 3.0;
        for &(z, zeta) in &[(-0.1, -0.2), (-1.0, -2.5), (-3.0, -0.01), (-1.5, -1.5)] {
            let a = by_images(h, z, zeta, h);
            let b = by_eigenfunctions(h, z, zeta, h);
            let scale = 1.0 / h;
            for i in 0..4 {
                assert!(
                    (a[i] - b[i]).abs() < 1e-7 * scale,
                    "{z} {zeta} {i}: {} vs {}",
                    a[i],
                    b[i]
                );
            }
        }
    }

    #[test]
    fn boundary_conditions_hold() {
        // φ = 0 on z = 0 for the whole function 1/r − 1/r₁ + G, ∂/∂z = 0 on z = −h
        let h = 2.0;
        for &(r, zeta) in &[(0.3, -0.5), (1.7, -1.9), (4.0, -0.2)] {
            let t = infinite_frequency_term(r, 0.0, zeta, h);
            let (a, _, _) = inv(r, -zeta);
            let (b, _, _) = inv(r, zeta);
            assert!((t.g.re + a - b).abs() < 1e-10, "{r} {zeta}: {}", t.g.re);
            let t = infinite_frequency_term(r, -h, zeta, h);
            let (_, _, az) = inv(r, -h - zeta);
            let (_, _, bz) = inv(r, -h + zeta);
            assert!(
                (t.dg_dz.re + az - bz).abs() < 1e-7,
                "{r} {zeta}: {}",
                t.dg_dz.re
            );
        }
    }

    #[test]
    fn derivatives_are_the_derivatives() {
        let h = 2.0;
        let e = 1e-6;
        for &(r, z, zeta) in &[(0.5, -0.3, -1.2), (2.5, -1.0, -0.4)] {
            let t = infinite_frequency_term(r, z, zeta, h);
            let fd = |f: &dyn Fn(f64) -> f64| (f(e) - f(-e)) / (2.0 * e);
            let dr = fd(&|d| infinite_frequency_term(r + d, z, zeta, h).g.re);
            let dz = fd(&|d| infinite_frequency_term(r, z + d, zeta, h).g.re);
            let dq = fd(&|d| infinite_frequency_term(r, z, zeta + d, h).g.re);
            assert!((dr - t.dg_dr.re).abs() < 1e-7, "{dr} {}", t.dg_dr.re);
            assert!((dz - t.dg_dz.re).abs() < 1e-7, "{dz} {}", t.dg_dz.re);
            assert!((dq - t.dg_dzeta.re).abs() < 1e-7, "{dq} {}", t.dg_dzeta.re);
        }
    }
}
