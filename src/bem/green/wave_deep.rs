//! The wave part of the deep-water free-surface Green function, for `exp(−iωt)`.
//!
//! ## Definition and conventions
//!
//! seaload's deep-water Green function is (DESIGN.md §5; the same as Capytaine's
//! "low-frequency variant", `−4πG = 1/r + 1/r₁ + k𝒢⁺(kR_h, k(z+ζ))`, in its theory manual):
//!
//! ```text
//! G(x, ξ) = −(1/4π) [ 1/r + 1/r₁ + G_w ],
//! G_w(r_h, z+ζ; k) = 2k [ F(R, Z) + iπ e^Z J₀(R) ],
//! F(R, Z) = PV ∫₀^∞ e^{μZ} J₀(μR) / (μ − 1) dμ,
//! ```
//!
//! with `r_h` the horizontal distance between `x` and `ξ` (m), `z + ζ ≤ 0` the sum of their
//! vertical coordinates (m, z up, z = 0 the calm water), `k = ω²/g` (1/m), and the
//! dimensionless `R = k r_h ≥ 0`, `Z = k(z + ζ) ≤ 0`. The imaginary part makes the waves
//! outgoing for `exp(−iωt)`: far away `G_w ~ 2πik e^Z H₀⁽¹⁾(R)`, `H₀⁽¹⁾ = J₀ + iY₀`. The
//! derivatives (1/m²) are
//!
//! ```text
//! ∂G_w/∂r_h     = 2k² [ F_R − iπ e^Z J₁(R) ],
//! ∂G_w/∂(z+ζ)   = 2k² [ F + 1/ρ + iπ e^Z J₀(R) ],   ρ = √(R² + Z²),
//! ```
//!
//! the second because `(∂_Z − 1)F = ∫ e^{μZ} J₀(μR) dμ = 1/ρ` (Lipschitz's integral). For a
//! field point `x` and a source `ξ`, `∂/∂x_z = ∂/∂ζ = ∂/∂(z+ζ)` and `∂/∂x_{x,y}` follow from
//! `∂r_h/∂x = (x − ξ)_h / r_h`.
//!
//! ## Evaluation
//!
//! The imaginary part is evaluated in closed form, `J₀` and `J₁` from the table of
//! [`special::j0_j1_tabulated`] (1.6·10⁻¹⁰ absolute, the accuracy of the series).
//! The real part `F` and `F_R`:
//!
//! - **Exact one-dimensional form** (used to build the table). Integrating the ODE
//!   `(∂_Z − 1)F = 1/ρ` down from `Z = 0`, where `F(R, 0) = −(π/2)[H₀(R) + Y₀(R)]` (Struve
//!   and Bessel), and taking the singular parts out in closed form, with `σ(s) = √(R² + s²)`
//!   and `q(s) = e^{−s} − 1 + s ≥ 0`:
//!
//!   ```text
//!   F   = T_A − e^Z [ ln(ρ − Z) + ρ − R ],
//!   T_A = e^Z [ −(π/2)H₀(R) − ((π/2)Y₀(R) − ln R) − ∫_Z^0 q(s)/σ ds ],
//!   F_R = T_B − e^Z [ R/(ρ(ρ − Z)) + R/ρ ],
//!   T_B = e^Z [ (π/2)H₁(R) + ((π/2)Y₁(R) + 1/R) + ∫_Z^0 q(s) R/σ³ ds ].
//!   ```
//!
//!   `T_A` and `T_B` are bounded and continuous, the logarithmic singularity of `F` and
//!   the `1/ρ` one of `F_R` at `R = Z = 0` being in the closed-form terms.
//! - **Table** of `T_A`, `T_B` for `R ∈ [0, 20]`, `−Z ∈ [0, 20]`, built once per process
//!   ([`std::sync::OnceLock`], 0.05 s in release, under 1 s in debug builds) on a grid uniform in
//!   `u = φ⁻¹(R)`, `φ(u) = u²/(1 + u)` (nodes dense near 0, spacing → `Δu` far), the same in
//!   `Z`; the column integrals are accumulated interval by interval with 16-point
//!   Gauss–Legendre. Interpolation: tensor 4-point Lagrange (cubic) in `u`.
//! - **Asymptotic expansion** outside the table (then `ρ ≥ 20`):
//!   `F ≈ −π e^Z Y₀(R) − Σ_m m! P_m(−Z/ρ)/ρ^{m+1}`,
//!   `F_R ≈ π e^Z Y₁(R) + Σ_m m! (R/ρ) P′_{m+1}(−Z/ρ)/ρ^{m+2}`, summed to the smallest
//!   term (`m ≈ ρ`, relative size ~10⁻⁹ at ρ = 20); the oscillatory term is left out for
//!   `R < 1` (there `e^Z < 2·10⁻⁹` and `Y₀, Y₁` are singular).
//!
//! ## Accuracy (measured)
//!
//! Against a direct numerical integration of the defining Bessel integral along the real
//! axis (a different method: tests/green.rs), with errors relative to the modulus of the
//! complex quantity (`|G_w|` for `G_w`; the modulus of the complex gradient
//! `|(∂G_w/∂R, ∂G_w/∂Z)|` for each derivative, which stays away from zero where a single
//! component crosses it):
//!
//! | sweep | points | `G_w` | `∂G_w/∂R` | `∂G_w/∂Z` |
//! |---|---:|---:|---:|---:|
//! | `cargo test --test green wave_term_matches` (R to 66, Z to −45, table edges, near 0) | 353 | 3.5·10⁻⁵ | 8.4·10⁻⁶ | 2.3·10⁻⁵ |
//! | `cargo test --release --test green -- --ignored wave_term_dense_sweep` (60 × 60 over [0, 30] × [−30, 0]) | 3,599 | 3.3·10⁻⁵ | 1.0·10⁻⁵ | 2.2·10⁻⁵ |
//!
//! The worst points are near the free surface (`Z ≈ −10⁻³`) at large `R` inside the table
//! (cubic interpolation of the oscillation); the table against the exact one-dimensional
//! form gives the same figure (unit test `table_matches_direct_form`, 2.1·10⁻⁵), and the
//! asymptotic expansion meets the exact form to 10⁻⁷ absolute at the table edges.
//!
//! At `R = Z = 0` the function is singular (`F ≈ −ln(ρ − Z)`): the result is infinite
//! there; callers never evaluate it at `ρ = 0` (collocation points lie below z = 0).

use std::f64::consts::PI;
use std::sync::OnceLock;

use nalgebra::{Complex, Point3, Vector3};

use super::special;

/// Worst relative errors measured over the test sweep (see the module docs): of `G_w`,
/// of `∂G_w/∂r_h` and of `∂G_w/∂(z+ζ)`, each relative to the modulus of the complex
/// function or gradient.
pub const MEASURED_MAX_RELATIVE_ERROR: [f64; 3] = [3.5e-5, 8.5e-6, 2.3e-5];

/// The wave term and its derivatives, complex amplitudes for `exp(−iωt)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveTerm {
    /// `G_w` (1/m).
    pub g: Complex<f64>,
    /// `∂G_w/∂r_h`, the derivative with respect to the horizontal distance (1/m²).
    pub dg_dr: Complex<f64>,
    /// `∂G_w/∂(z+ζ)`, the derivative with respect to the sum of the vertical
    /// coordinates (1/m²); equal to `∂G_w/∂z` of the field point.
    pub dg_dz: Complex<f64>,
}

/// The real, principal-value part in dimensionless variables: `F(R, Z)` and its partial
/// derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// `F(R, Z) = PV ∫₀^∞ e^{μZ} J₀(μR)/(μ − 1) dμ`.
    pub f: f64,
    /// `∂F/∂R`.
    pub f_r: f64,
    /// `∂F/∂Z = F + 1/ρ`.
    pub f_z: f64,
}

/// The deep-water wave term `G_w` at horizontal distance `r_h ≥ 0` (m) and vertical sum
/// `z_sum = z + ζ ≤ 0` (m) for the wavenumber `k > 0` (1/m), with its derivatives.
/// A positive `z_sum` (a point slightly above the calm water by round-off) is taken as 0.
/// At `r_h = z_sum = 0` the real part is singular (infinite). `k = 0` is the ω → 0 limit,
/// where `G_w → 0` like `k ln k`: solve that case without the wave term.
pub fn wave_deep(r_h: f64, z_sum: f64, k: f64) -> WaveTerm {
    let r = k * r_h;
    let z = (k * z_sum).min(0.0);
    let ez = z.exp();
    let (red, (j0, j1)) = if r <= TABLE_LIMIT && -z <= TABLE_LIMIT {
        (reduced_with_exp(r, z, ez), special::j0_j1_tabulated(r))
    } else {
        // the far field: the four Bessel functions of one argument together
        let (j0, j1, y0, y1) = if r >= 1.0 {
            special::j0_j1_y0_y1(r)
        } else {
            let (j0, j1) = special::j0_j1_tabulated(r);
            (j0, j1, 0.0, 0.0)
        };
        (asymptotic_with(r, z, ez, y0, y1), (j0, j1))
    };
    let im0 = PI * ez * j0;
    let k2 = 2.0 * k * k;
    WaveTerm {
        g: Complex::new(2.0 * k * red.f, 2.0 * k * im0),
        dg_dr: Complex::new(k2 * red.f_r, -k2 * PI * ez * j1),
        dg_dz: Complex::new(k2 * red.f_z, k2 * im0),
    }
}

/// The wave term between a field point `x` and a source point `xi` (earth frame, m, both
/// at or below z = 0) for the wavenumber `k` (1/m): `G_w` (1/m) and its gradient with
/// respect to `x` (1/m²), `∇ₓG_w = ∂G_w/∂r_h (x − ξ)_h / r_h + ∂G_w/∂(z+ζ) e_z` (the
/// horizontal part is zero when `r_h = 0`). `G_w` is symmetric in `x` and `ξ`.
pub fn wave_deep_at(
    x: Point3<f64>,
    xi: Point3<f64>,
    k: f64,
) -> (Complex<f64>, Vector3<Complex<f64>>) {
    let dx = x.x - xi.x;
    let dy = x.y - xi.y;
    let r_h = (dx * dx + dy * dy).sqrt();
    let w = wave_deep(r_h, x.z + xi.z, k);
    let (cx, cy) = if r_h > 0.0 {
        (w.dg_dr * (dx / r_h), w.dg_dr * (dy / r_h))
    } else {
        (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0))
    };
    (w.g, Vector3::new(cx, cy, w.dg_dz))
}

/// `F`, `F_R`, `F_Z` at `R ≥ 0`, `Z ≤ 0` (dimensionless): the table inside
/// `R, −Z ≤ 20`, the asymptotic expansion beyond.
pub fn wave_reduced(r: f64, z: f64) -> Reduced {
    reduced_with_exp(r, z, z.exp())
}

/// [`wave_reduced`] given `ez = e^Z` (computed once by the callers that need it too).
fn reduced_with_exp(r: f64, z: f64, ez: f64) -> Reduced {
    let a = -z;
    if r <= TABLE_LIMIT && a <= TABLE_LIMIT {
        let t = table();
        let (ta, tb) = t.interpolate(r, a);
        finish(r, z, ez, ta, tb)
    } else {
        asymptotic(r, z, ez)
    }
}

/// `F`, `F_R`, `F_Z` by the exact one-dimensional form (slow: a few hundred
/// exponentials), for tests and for building the table.
pub fn wave_reduced_direct(r: f64, z: f64) -> Reduced {
    let gl = gauss_legendre_16();
    let a = -z;
    let (ta0, tb0) = surface_parts(r);
    // intervals graded like the table axis, finer
    let du = 0.02;
    let (mut ia, mut ib) = (0.0, 0.0);
    let mut lo = 0.0;
    let mut j = 1;
    while lo < a {
        let hi = axis_map(j as f64 * du).min(a);
        let (pa, pb) = column_piece(r, lo, hi, gl);
        ia += pa;
        ib += pb;
        lo = hi;
        j += 1;
    }
    let ez = z.exp();
    finish(r, z, ez, ez * (ta0 - ia), ez * (tb0 + ib))
}

/// Edge of the table in `R` and `−Z`.
const TABLE_LIMIT: f64 = 20.0;
/// Node spacing of the table in the mapped coordinate `u`.
const TABLE_STEP: f64 = 0.06;

/// `φ(u) = u²/(1+u)`: the table axis map.
fn axis_map(u: f64) -> f64 {
    u * u / (1.0 + u)
}

/// `φ⁻¹(v) = (v + √(v² + 4v))/2`.
fn axis_unmap(v: f64) -> f64 {
    0.5 * (v + (v * (v + 4.0)).sqrt())
}

/// `F` and its derivatives from the tabulated (or directly computed) bounded parts,
/// `ez = e^Z`.
fn finish(r: f64, z: f64, ez: f64, ta: f64, tb: f64) -> Reduced {
    let a = -z;
    // table region, R and −Z ≤ 20: the squares cannot overflow
    let rho = (r * r + z * z).sqrt();
    let inv_rho = 1.0 / rho;
    let f = ta - ez * ((rho + a).ln() + rho - r);
    let f_r = if r == 0.0 {
        0.0
    } else {
        tb - ez * r * inv_rho * (1.0 / (rho + a) + 1.0)
    };
    Reduced {
        f,
        f_r,
        f_z: f + inv_rho,
    }
}

/// The `Z = 0` values of the bounded parts without their integrals:
/// `−(π/2)H₀ − ((π/2)Y₀ − ln R)` and `(π/2)H₁ + ((π/2)Y₁ + 1/R)`.
fn surface_parts(r: f64) -> (f64, f64) {
    let half_pi = 0.5 * PI;
    (
        -half_pi * special::struve_h0(r) - special::y0_regular(r),
        half_pi * special::struve_h1(r) + special::y1_regular(r),
    )
}

/// `∫_{−hi}^{−lo} q(s)/σ ds` and `∫ q(s) R/σ³ ds` (two Gauss–Legendre halves).
fn column_piece(r: f64, lo: f64, hi: f64, gl: &([f64; 16], [f64; 16])) -> (f64, f64) {
    let (mut sa, mut sb) = (0.0, 0.0);
    let mid = 0.5 * (lo + hi);
    for (x0, x1) in [(lo, mid), (mid, hi)] {
        let c = 0.5 * (x0 + x1);
        let h = 0.5 * (x1 - x0);
        for (t, w) in gl.0.iter().zip(&gl.1) {
            let a = c + h * t; // a = −s > 0
            let q = a.exp_m1() - a; // e^{−s} − 1 + s with s = −a
            let sig2 = r * r + a * a;
            let sig = sig2.sqrt();
            sa += w * h * q / sig;
            sb += w * h * q * r / (sig2 * sig);
        }
    }
    (sa, sb)
}

/// 16-point Gauss–Legendre nodes and weights on [−1, 1] (Newton on P₁₆, computed once).
fn gauss_legendre_16() -> &'static ([f64; 16], [f64; 16]) {
    static GL: OnceLock<([f64; 16], [f64; 16])> = OnceLock::new();
    GL.get_or_init(|| {
        let n = 16;
        let mut x = [0.0; 16];
        let mut w = [0.0; 16];
        for i in 0..n {
            let mut t = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre_with_derivative(n, t);
                let dt = p / dp;
                t -= dt;
                if dt.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre_with_derivative(n, t);
            x[i] = t;
            w[i] = 2.0 / ((1.0 - t * t) * dp * dp);
        }
        (x, w)
    })
}

/// `(P_n(t), P_n′(t))` by the three-term recurrence.
fn legendre_with_derivative(n: usize, t: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, t);
    for m in 1..n {
        let mf = m as f64;
        let p2 = ((2.0 * mf + 1.0) * t * p1 - mf * p0) / (mf + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (t * p1 - p0) / (t * t - 1.0);
    (p1, dp)
}

/// Asymptotic expansion for large `ρ` (module docs).
fn asymptotic(r: f64, z: f64, ez: f64) -> Reduced {
    let (y0, y1) = if r >= 1.0 {
        (special::y0(r), special::y1(r))
    } else {
        (0.0, 0.0)
    };
    asymptotic_with(r, z, ez, y0, y1)
}

/// [`asymptotic`] given `Y₀(R)` and `Y₁(R)` (used only where `R ≥ 1`).
fn asymptotic_with(r: f64, z: f64, ez: f64, y0: f64, y1: f64) -> Reduced {
    let rho = r.hypot(z);
    let c = -z / rho;
    let sin = r / rho;
    // Σ m! P_m(c)/ρ^{m+1} and Σ m! sin P'_{m+1}(c)/ρ^{m+2}
    let (mut p_prev, mut p) = (0.0, 1.0); // P_{m−1}, P_m
    let (mut dp_prev, mut dp) = (0.0, 0.0); // P'_{m−1}, P'_m
    let mut fac = 1.0 / rho; // m!/ρ^{m+1}
    let mut s = 0.0;
    let mut sr = 0.0;
    // P'_1 = 1, P'_0 = 0; recurrence P'_{m+1} = P'_{m−1} + (2m+1) P_m
    let mut m = 0usize;
    loop {
        let mf = m as f64;
        // P'_{m+1}
        let dp_next = dp_prev + (2.0 * mf + 1.0) * p;
        s += fac * p;
        sr += fac * sin * dp_next / rho;
        // advance
        let next_fac = fac * (mf + 1.0) / rho;
        if next_fac >= fac || next_fac < 1e-14 * s.abs() || m > 60 {
            break;
        }
        let p_next = ((2.0 * mf + 1.0) * c * p - mf * p_prev) / (mf + 1.0);
        p_prev = p;
        p = p_next;
        dp_prev = dp;
        dp = dp_next;
        fac = next_fac;
        m += 1;
    }
    let (mut f, mut f_r) = (-s, sr);
    if r >= 1.0 {
        f -= PI * ez * y0;
        f_r += PI * ez * y1;
    }
    Reduced {
        f,
        f_r,
        f_z: f + 1.0 / rho,
    }
}

/// The table of the bounded parts `T_A`, `T_B` (module docs).
struct Table {
    /// Nodes per axis.
    n: usize,
    /// `[T_A, T_B]` at `(R_i, −Z_j)`, index `i n + j` (interleaved: one interpolation
    /// reads both from the same cache lines).
    ab: Vec<[f64; 2]>,
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(Table::build)
}

impl Table {
    fn build() -> Table {
        let gl = gauss_legendre_16();
        let n = (axis_unmap(TABLE_LIMIT) / TABLE_STEP).ceil() as usize + 3;
        let nodes: Vec<f64> = (0..n).map(|j| axis_map(j as f64 * TABLE_STEP)).collect();
        let mut ab = vec![[0.0; 2]; n * n];
        for i in 0..n {
            let r = nodes[i];
            let (a0, b0) = surface_parts(r);
            let (mut ia, mut ib) = (0.0, 0.0);
            for j in 0..n {
                if j > 0 {
                    let (pa, pb) = column_piece(r, nodes[j - 1], nodes[j], gl);
                    ia += pa;
                    ib += pb;
                }
                let ez = (-nodes[j]).exp();
                ab[i * n + j] = [ez * (a0 - ia), ez * (b0 + ib)];
            }
        }
        Table { n, ab }
    }

    /// Cubic Lagrange interpolation of `(T_A, T_B)` at `R`, `a = −Z`.
    fn interpolate(&self, r: f64, a: f64) -> (f64, f64) {
        let (i, wx) = stencil(axis_unmap(r) * (1.0 / TABLE_STEP), self.n);
        let (j, wy) = stencil(axis_unmap(a) * (1.0 / TABLE_STEP), self.n);
        let (mut sa, mut sb) = (0.0, 0.0);
        for (di, wxi) in wx.iter().enumerate() {
            let row = (i + di) * self.n + j;
            let cells = &self.ab[row..row + 4];
            let (mut ca, mut cb) = (0.0, 0.0);
            for dj in 0..4 {
                ca += wy[dj] * cells[dj][0];
                cb += wy[dj] * cells[dj][1];
            }
            sa += wxi * ca;
            sb += wxi * cb;
        }
        (sa, sb)
    }
}

/// First node and the 4 cubic Lagrange weights for the fractional index `x ≥ 0`.
fn stencil(x: f64, n: usize) -> (usize, [f64; 4]) {
    // truncation is the floor for x ≥ 0 (and without a libm call)
    let i = (x as usize).clamp(1, n - 3);
    let t = x - i as f64;
    let (tm1, tm2, tp1) = (t - 1.0, t - 2.0, t + 1.0);
    const SIXTH: f64 = 1.0 / 6.0;
    let w = [
        -t * tm1 * tm2 * SIXTH,
        0.5 * tp1 * tm1 * tm2,
        -0.5 * tp1 * t * tm2,
        tp1 * t * tm1 * SIXTH,
    ];
    (i - 1, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surface_closed_form_at_z0() {
        // F(R, 0) = −(π/2)(H₀ + Y₀); F_R(R, 0) = −1 + (π/2)(H₁ + Y₁)
        for r in [0.01, 0.3, 1.0, 4.0, 11.0, 19.0] {
            let d = wave_reduced_direct(r, 0.0);
            let f = -0.5 * PI * (special::struve_h0(r) + special::y0(r));
            let fr = -1.0 + 0.5 * PI * (special::struve_h1(r) + special::y1(r));
            assert!((d.f - f).abs() < 1e-9 * (1.0 + f.abs()), "{r}: {} {f}", d.f);
            assert!(
                (d.f_r - fr).abs() < 1e-9 * (1.0 + fr.abs()),
                "{r}: {} {fr}",
                d.f_r
            );
        }
    }

    #[test]
    fn axis_at_r0_is_exponential_integral() {
        // F(0, −a) = −e^{−a} Ei(a); Ei(1) = 1.8951178163559368, Ei(5) = 40.185275355803177
        for (a, ei) in [(1.0, 1.895_117_816_355_936_8), (5.0, 40.185_275_355_803_18)] {
            let a: f64 = a;
            let d = wave_reduced_direct(0.0, -a);
            let want = -(-a).exp() * ei;
            assert!((d.f - want).abs() < 1e-12, "{a}: {} {want}", d.f);
            assert_eq!(d.f_r, 0.0);
        }
    }

    #[test]
    fn table_matches_direct_form() {
        let mut worst = 0.0f64;
        for i in 0..37 {
            for j in 0..37 {
                let r = 20.0 * (i as f64 / 36.0).powi(2) + 0.0137;
                let z = -(20.0 * (j as f64 / 36.0).powi(2) + 0.0071);
                if r > 20.0 || z < -20.0 {
                    continue;
                }
                let t = wave_reduced(r, z);
                let d = wave_reduced_direct(r, z);
                let ez = z.exp();
                let scale = (d.f.powi(2) + (PI * ez * special::j0(r)).powi(2)).sqrt();
                let gscale = (d.f_r.powi(2) + d.f_z.powi(2)).sqrt();
                worst = worst.max((t.f - d.f).abs() / scale);
                worst = worst.max((t.f_r - d.f_r).abs() / gscale);
            }
        }
        eprintln!("table vs direct: worst relative error {worst:e}");
        assert!(worst < 5e-5, "{worst}");
    }

    #[test]
    fn asymptotic_matches_direct_at_the_table_edge() {
        for (r, z) in [
            (20.0, -0.5),
            (20.0, -5.0),
            (15.0, -20.0),
            (5.0, -20.0),
            (0.5, -20.0),
            (20.0, 0.0),
        ] {
            let a = asymptotic(r, z, z.exp());
            let d = wave_reduced_direct(r, z);
            assert!((a.f - d.f).abs() < 1e-7, "F {r},{z}: {} {}", a.f, d.f);
            assert!(
                (a.f_r - d.f_r).abs() < 1e-7,
                "F_R {r},{z}: {} {}",
                a.f_r,
                d.f_r
            );
        }
    }
}
