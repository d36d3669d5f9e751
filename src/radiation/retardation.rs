//! Retardation functions from damping (Ogilvie 1964), and added mass rebuilt from them.
//!
//! ```text
//! K(t) = (2/π) ∫₀^∞ (B(ω) − B(∞)) cos(ωt) dω                       (Ogilvie 1964)
//! A(ω) = A(∞) − (1/ω) ∫₀^∞ K(t) sin(ωt) dt
//! ```
//!
//! (Cummins' equation; in the frequency domain `K(jω) = B(ω) − B(∞) + jω (A(ω) − A(∞))`,
//! Perez and Fossen 2008.)
//!
//! ## Quadrature
//!
//! Between data points `B(ω)` is taken linear and each segment's `∫ B cos ωt dω` is
//! integrated exactly (Filon's idea for linear pieces, written with `sinc` so that small
//! `ωt` loses no digits): the grid may be non-uniform and `t` large without aliasing. Below
//! the first frequency B is taken linear from 0 at ω = 0 (radiation damping vanishes at
//! zero frequency).
//!
//! ## Tail beyond the last frequency Ω
//!
//! [`Tail::PowerLaw`] continues `B ≈ c ω⁻ⁿ` from the last point (c so that B is
//! continuous at Ω) and samples it on a geometric grid from Ω to `F·Ω` (ratio 1.02),
//! integrated like the data. The default exponent is n = 2, the asymptote of any
//! retardation function with finite `K(0)` and `K'(0) ≠ 0` (a rational `K(s)` of relative
//! degree 1 has `B = −K'(0)/ω² + O(ω⁻⁴)`): on a two-mode test system with data up to
//! 5 rad/s it gives K(0) to 0.1 %, where a local log–log fit of n through the last points
//! (`exponent: None`; least squares, n clamped to 1.5 … 8) gave 1 % because the
//! `ω⁻⁴` term still steepens the data there. What is left beyond `F·Ω` is dropped, its size
//! bounded for every t by `|ΔK| ≤ (2/π) c (FΩ)^{1−n}/(n − 1)`, reported as
//! [`Retardation::truncation_bound`]. A rational `K(s)` of relative degree 1 has
//! `B ~ ω⁻²`; BEM damping usually decays at least as fast. If the last points are not
//! positive and decreasing the fit is refused and the data are truncated at Ω
//! ([`Tail::Truncate`]); the bound is then `(2/π) Ω B(Ω)` (the B ~ ω⁻² integral from Ω),
//! a crude estimate.

//!
//! ## Choosing the exponent from the added mass
//!
//! BEM damping of a ship falls much faster than `ω⁻²` past the last frequency a mesh
//! resolves (the waves a hull makes fade like `e^{−2kT}`), and n = 2 then puts damping
//! where there is none: on a Wigley hull solved to 2.5 rad/s it lifts Ogilvie's heave
//! added mass 1.3 % above the BEM's. [`matched_tail_exponent`] picks, per mode, the
//! exponent in 2 … 8 whose rebuilt `A(ω)` agrees best (least squares) with the given
//! `A(ω)` over the upper half of the frequencies, i.e. it lets the added mass, which
//! Kramers–Kronig ties to the damping beyond Ω, say how fast that damping falls. On data
//! from a rational K (consistent by construction) it stays near 2 (unit test); on the
//! Wigley it picks 8 for heave and 5.5 for pitch, and Ogilvie's A is then within 0.4 % of
//! the BEM's at 1.3–1.7 rad/s (tests/timedomain_bem.rs).

use std::f64::consts::PI;

use super::RadiationError;

/// The tail exponent n (2 … 8, steps of 0.25) of `B ≈ c ω⁻ⁿ` beyond the last frequency
/// whose Ogilvie added mass `A(∞) − (1/ω) ∫₀^T K sin ωt dt` (T = 40 s, K sampled every
/// 0.1 s) matches `added_mass` best in least squares over the upper half of `omega`
/// (module docs). Damping and added mass of one coupling (usually a diagonal one) at the
/// increasing frequencies `omega` (rad/s); `added_mass_inf` = A(∞). Returns 2 when the
/// data do not allow a tail (last values not positive) or are invalid.
pub fn matched_tail_exponent(
    omega: &[f64],
    damping: &[f64],
    added_mass: &[f64],
    added_mass_inf: f64,
) -> f64 {
    if omega.len() < 4 || added_mass.len() != omega.len() {
        return 2.0;
    }
    let times: Vec<f64> = (0..=400).map(|i| i as f64 * 0.1).collect();
    let upper = &omega[omega.len() / 2..];
    let target = &added_mass[omega.len() / 2..];
    let mut best = (f64::INFINITY, 2.0);
    for step in 0..=24 {
        let n = 2.0 + 0.25 * step as f64;
        let Ok(r) = Retardation::from_damping(omega, damping, 0.0, Tail::fixed(n)) else {
            return 2.0;
        };
        if r.tail_exponent().is_none() {
            return 2.0;
        }
        let k = r.sample(&times);
        let a = added_mass_from_retardation(&times, &k, added_mass_inf, upper);
        let err: f64 = a.iter().zip(target).map(|(x, y)| (x - y) * (x - y)).sum();
        if err < best.0 {
            best = (err, n);
        }
    }
    best.1
}

/// How B(ω) is continued beyond the last frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tail {
    /// Continue with `c ω⁻ⁿ` from the last value up to `extension` × Ω (> 1).
    PowerLaw {
        /// The exponent n (> 1); `None` fits it to the last `points` values.
        exponent: Option<f64>,
        /// Number of last data points in the fit of n (≥ 2).
        points: usize,
        /// Extension factor F of the frequency range.
        extension: f64,
    },
    /// `c ω⁻ⁿ` with the exponent n (> 1) given, anchored on the last value whatever its
    /// sign (a coupling's damping may be negative), up to `extension` × Ω (> 1).
    Anchored {
        /// The exponent n.
        exponent: f64,
        /// Extension factor F of the frequency range.
        extension: f64,
    },
    /// No continuation: B = 0 beyond Ω.
    Truncate,
}

impl Tail {
    /// `c ω⁻ⁿ` with the exponent n given, from the last value (the last 3 must be
    /// positive) up to 1000 Ω: the tail of the simulation's retardation functions, n from
    /// [`matched_tail_exponent`].
    pub fn fixed(exponent: f64) -> Self {
        Tail::PowerLaw {
            exponent: Some(exponent),
            points: 3,
            extension: 1000.0,
        }
    }
}

impl Tail {
    /// [`Tail::Anchored`] with the exponent n up to 1000 Ω: the tail of every coupling of
    /// a mode in the simulation's retardation functions and in the load cases' nodal
    /// memory, n from [`matched_tail_exponent`] of the mode's diagonal.
    pub fn anchored(exponent: f64) -> Self {
        Tail::Anchored {
            exponent,
            extension: 1000.0,
        }
    }
}

impl Default for Tail {
    fn default() -> Self {
        Tail::PowerLaw {
            exponent: Some(2.0),
            points: 3,
            extension: 1000.0,
        }
    }
}

/// `sin x / x`.
#[inline]
pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// `(sin x − x cos x) / x³`, → 1/3 at 0.
#[inline]
pub(crate) fn g3(x: f64) -> f64 {
    if x.abs() < 0.1 {
        let x2 = x * x;
        1.0 / 3.0 - x2 / 30.0 + x2 * x2 / 840.0 - x2 * x2 * x2 / 45360.0
    } else {
        (x.sin() - x * x.cos()) / (x * x * x)
    }
}

/// `(sinc x, g3 x)` from one `sin_cos` (the two functions above, same branches).
#[inline]
fn sinc_g3(x: f64) -> (f64, f64) {
    if x.abs() < 0.1 {
        (sinc(x), g3(x))
    } else {
        let (s, c) = x.sin_cos();
        (s / x, (s - x * c) / (x * x * x))
    }
}

/// `∫ y(x) cos(λx) dx` (or `sin`) over the piecewise-linear interpolant of `(x, y)`, exact.
pub(crate) fn filon_linear(x: &[f64], y: &[f64], lambda: f64, cosine: bool) -> f64 {
    let mut s = 0.0;
    for i in 0..x.len().saturating_sub(1) {
        let h = x[i + 1] - x[i];
        let c = 0.5 * h;
        let m = 0.5 * (x[i] + x[i + 1]);
        let ym = 0.5 * (y[i] + y[i + 1]);
        let slope = (y[i + 1] - y[i]) / h;
        let (sm, cm) = (m * lambda).sin_cos();
        let odd = 2.0 * c * c * c * lambda * g3(c * lambda);
        if cosine {
            s += ym * h * cm * sinc(c * lambda) - slope * sm * odd;
        } else {
            s += ym * h * sm * sinc(c * lambda) + slope * cm * odd;
        }
    }
    s
}

/// [`filon_linear`] of several ordinates `ys[j]` on the same abscissae at once: the
/// trigonometric factors of each interval, which are most of the cost, are computed once
/// for all of them. `out[j]` receives the integral of `ys[j]`; the results are those of
/// [`filon_linear`] to rounding.
pub(crate) fn filon_linear_many(
    x: &[f64],
    ys: &[Vec<f64>],
    lambda: f64,
    cosine: bool,
    out: &mut [f64],
) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for i in 0..x.len().saturating_sub(1) {
        let h = x[i + 1] - x[i];
        let c = 0.5 * h;
        let m = 0.5 * (x[i] + x[i + 1]);
        let (sm, cm) = (m * lambda).sin_cos();
        let (sc, g) = sinc_g3(c * lambda);
        let odd = 2.0 * c * c * c * lambda * g;
        let even = h * sc;
        for (o, y) in out.iter_mut().zip(ys) {
            let ym = 0.5 * (y[i] + y[i + 1]);
            let slope = (y[i + 1] - y[i]) / h;
            *o += if cosine {
                ym * even * cm - slope * sm * odd
            } else {
                ym * even * sm + slope * cm * odd
            };
        }
    }
}

/// `out[i] = ∫ φ_i(x) cos(λx) dx` (`cosine`) or `∫ φ_i(x) sin(λx) dx` for the
/// piecewise-linear hat functions `φ_i` of the nodes `x` (1 at `x_i`, 0 at the other
/// nodes; half hats at the ends), `out.len() = x.len()`: each interval's factors
/// computed once for the two hats it carries. Equal to [`filon_linear`] of `y = e_i` to
/// rounding. The cosine hats make the kernels of the damping
/// ([`Retardation::from_damping`]), the sine hats those of an imaginary part
/// ([`Retardation::from_imaginary_part`]): `(2/π) Σ_i v_i out[i]`.
pub(crate) fn filon_hats(x: &[f64], lambda: f64, cosine: bool, out: &mut [f64]) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for i in 0..x.len().saturating_sub(1) {
        let h = x[i + 1] - x[i];
        let c = 0.5 * h;
        let (sm, cm) = ((0.5 * (x[i] + x[i + 1])) * lambda).sin_cos();
        let (sc, g) = sinc_g3(c * lambda);
        // y from 1 to 0 (hat i) and from 0 to 1 (hat i + 1): ym = ½, slope ∓1/h; the
        // products in the order they had in the cosine-only version, bit for bit
        let (t_even, t_odd, sign) = if cosine {
            (cm, sm, 1.0)
        } else {
            (sm, cm, -1.0)
        };
        let even = 0.5 * h * t_even * sc;
        let odd = sign * (t_odd * 2.0 * c * c * c * lambda * g / h);
        out[i] += even + odd;
        out[i + 1] += even - odd;
    }
}

/// A retardation function K(t) of one coupling, from its damping.
#[derive(Debug, Clone, PartialEq)]
pub struct Retardation {
    /// Frequencies (rad/s) of the integrand, from 0, data then tail.
    omega: Vec<f64>,
    /// B − B(∞) at those frequencies (units of B).
    b: Vec<f64>,
    /// Fitted tail exponent n, `None` when truncated.
    tail_exponent: Option<f64>,
    truncation_bound: f64,
    /// The kernel is the cosine transform of `b` (a real part, e.g. damping); `false`:
    /// the sine transform of an imaginary part ([`Retardation::from_imaginary_part`]).
    cosine: bool,
}

impl Retardation {
    /// K(t) of the damping `b` (e.g. N·s/m) given at increasing frequencies `omega`
    /// (rad/s, > 0, possibly non-uniform), with `b_inf` = B(∞) (usually 0).
    pub fn from_damping(
        omega: &[f64],
        b: &[f64],
        b_inf: f64,
        tail: Tail,
    ) -> Result<Self, RadiationError> {
        if omega.len() != b.len() || omega.len() < 2 {
            return Err(RadiationError::BadData {
                what: "frequency and damping arrays (same length ≥ 2)",
                index: omega.len().min(b.len()),
            });
        }
        for i in 0..omega.len() {
            let ok = omega[i].is_finite()
                && omega[i] > 0.0
                && b[i].is_finite()
                && (i == 0 || omega[i] > omega[i - 1]);
            if !ok {
                return Err(RadiationError::BadData {
                    what: "frequencies positive and increasing, damping finite",
                    index: i,
                });
            }
        }
        let mut w = Vec::with_capacity(omega.len() + 200);
        let mut v = Vec::with_capacity(omega.len() + 200);
        w.push(0.0);
        v.push(0.0);
        w.extend_from_slice(omega);
        v.extend(b.iter().map(|x| x - b_inf));
        let last_w = *omega.last().unwrap();
        let last_b = *v.last().unwrap();
        let mut tail_exponent = None;
        let mut bound = 2.0 / PI * last_w * last_b.abs();
        // the tail's exponent and extension: given (Anchored, any sign of the last
        // value), or fitted or given (PowerLaw, the last values positive)
        let law = match tail {
            Tail::Anchored {
                exponent,
                extension,
            } => Some((exponent, extension)),
            Tail::PowerLaw {
                exponent,
                points,
                extension,
            } => {
                let p = points.clamp(2, omega.len());
                let tail_w = &w[w.len() - p..];
                let tail_b = &v[v.len() - p..];
                tail_b.iter().all(|&x| x > 0.0).then(|| {
                    // least squares of ln b = ln c − n ln ω
                    let lx: Vec<f64> = tail_w.iter().map(|x| x.ln()).collect();
                    let ly: Vec<f64> = tail_b.iter().map(|x| x.ln()).collect();
                    let mx = lx.iter().sum::<f64>() / p as f64;
                    let my = ly.iter().sum::<f64>() / p as f64;
                    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
                    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
                    let n = exponent.unwrap_or_else(|| (-sxy / sxx).clamp(1.5, 8.0));
                    (n, extension)
                })
            }
            Tail::Truncate => None,
        };
        if let Some((n, extension)) = law
            && n.is_finite()
            && n > 1.0
            && extension > 1.0
        {
            // anchor the law on the last point so B stays continuous
            let c = last_b * last_w.powf(n);
            let w_end = extension * last_w;
            let mut x = last_w;
            while x < w_end {
                x = (x * 1.02).min(w_end);
                w.push(x);
                v.push(c * x.powf(-n));
            }
            tail_exponent = Some(n);
            bound = 2.0 / PI * c.abs() * w_end.powf(1.0 - n) / (n - 1.0);
        }
        Ok(Self {
            omega: w,
            b: v,
            tail_exponent,
            truncation_bound: bound,
            cosine: true,
        })
    }

    /// The causal kernel `k(t) = (2/π)∫₀^∞ Im F(ω) sin ωt dω` of a causal transfer
    /// function `F(ω) = ∫₀^∞ k(t) e^{iωt} dt` from its imaginary part `im` at `omega`
    /// (rad/s, > 0, increasing; 0 at ω = 0, where an imaginary part vanishes), cut at
    /// the last frequency. For the speed terms of the radiation force, whose imaginary
    /// parts fall as fast as the waves a hull makes while their real parts fall like an
    /// added mass: the kernel from the fast-falling part, its real part then follows
    /// (Kramers–Kronig) without the truncation of a slowly falling one.
    pub fn from_imaginary_part(omega: &[f64], im: &[f64]) -> Result<Self, RadiationError> {
        let mut r = Self::from_damping(omega, im, 0.0, Tail::Truncate)?;
        r.cosine = false;
        Ok(r)
    }

    /// K(t) at time `t_s` (s), in units of B per second (e.g. N/m).
    pub fn eval(&self, t_s: f64) -> f64 {
        2.0 / PI * filon_linear(&self.omega, &self.b, t_s, self.cosine)
    }

    /// K at each of `times_s` (s).
    pub fn sample(&self, times_s: &[f64]) -> Vec<f64> {
        times_s.iter().map(|&t| self.eval(t)).collect()
    }

    /// The fitted tail exponent n of `B ~ c ω⁻ⁿ`, `None` when the data were truncated.
    pub fn tail_exponent(&self) -> Option<f64> {
        self.tail_exponent
    }

    /// Upper bound of |K(t)| error from the damping left out beyond the integrated range
    /// (units of K); see the module docs.
    pub fn truncation_bound(&self) -> f64 {
        self.truncation_bound
    }
}

/// Added mass rebuilt from a retardation function, `A(ω) = A(∞) − (1/ω) ∫₀^T K(t) sin ωt dt`,
/// with K given at increasing times `times_s` (s, from 0) as `k`, piecewise linear and zero
/// after the last time T (choose T where K has decayed); at each of `omega` (rad/s, > 0).
pub fn added_mass_from_retardation(
    times_s: &[f64],
    k: &[f64],
    a_inf: f64,
    omega: &[f64],
) -> Vec<f64> {
    omega
        .iter()
        .map(|&w| a_inf - filon_linear(times_s, k, w, false) / w)
        .collect()
}

/// Damping rebuilt from a retardation function, `B(ω) − B(∞) = ∫₀^T K(t) cos ωt dt`.
pub fn damping_from_retardation(times_s: &[f64], k: &[f64], omega: &[f64]) -> Vec<f64> {
    omega
        .iter()
        .map(|&w| filon_linear(times_s, k, w, true))
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::Complex;

    /// The sine transform of an imaginary part rebuilds a causal kernel: `k(t) = e^{−t}`
    /// has `F(ω) = ∫₀^∞ e^{−t} e^{iωt} dt = 1/(1 − iω)`, `Im F = ω/(1 + ω²)`, which falls
    /// only as 1/ω: cut at ω = 400 the kernel is within 1e-2 of e^{−t} for t ≥ 0.2 s.
    #[test]
    fn kernel_from_an_imaginary_part() {
        let omega: Vec<f64> = (1..=8000).map(|i| i as f64 * 0.05).collect();
        let im: Vec<f64> = omega.iter().map(|w| w / (1.0 + w * w)).collect();
        let k = Retardation::from_imaginary_part(&omega, &im).unwrap();
        for t in [0.2f64, 0.5, 1.0, 2.0, 4.0] {
            let want = (-t).exp();
            assert!(
                (k.eval(t) - want).abs() < 1e-2,
                "t {t}: {} vs {want}",
                k.eval(t)
            );
        }
        // the cosine transform of the same numbers is another function altogether
        let c = Retardation::from_damping(&omega, &im, 0.0, Tail::Truncate).unwrap();
        assert!((c.eval(1.0) - (-1.0f64).exp()).abs() > 0.1);
    }

    /// A sum of modes `r s / (s² + 2ζω s + ω²)`: stable, relative degree 1, zero at s = 0,
    /// and passive (Re K(jω) ≥ 0).
    pub(crate) struct Modes(pub Vec<(f64, f64, f64)>); // (r, ωn, ζ)

    impl Modes {
        pub(crate) fn freq(&self, w: f64) -> Complex<f64> {
            let s = Complex::new(0.0, w);
            self.0
                .iter()
                .map(|&(r, wn, z)| s * r / (s * s + s * (2.0 * z * wn) + wn * wn))
                .sum()
        }
        pub(crate) fn impulse(&self, t: f64) -> f64 {
            self.0
                .iter()
                .map(|&(r, wn, z)| {
                    let sg = z * wn;
                    let wd = wn * (1.0 - z * z).sqrt();
                    r * (-sg * t).exp() * ((wd * t).cos() - sg / wd * (wd * t).sin())
                })
                .sum()
        }
    }

    pub(crate) fn two_modes() -> Modes {
        Modes(vec![(1.0, 0.8, 0.3), (0.5, 1.6, 0.4)])
    }

    #[test]
    fn filon_is_exact_for_linear_pieces() {
        // ∫₀^π x cos(3x) dx = [x sin 3x/3 + cos 3x/9]₀^π = −2/9
        let x = [0.0, 1.0, 2.0, PI];
        let y = x;
        assert!((filon_linear(&x, &y, 3.0, true) + 2.0 / 9.0).abs() < 1e-14);
        // ∫₀^π x sin(3x) dx = [−x cos 3x/3 + sin 3x/9]₀^π = π/3
        assert!((filon_linear(&x, &y, 3.0, false) - PI / 3.0).abs() < 1e-14);
        // small λ: ∫₀^π x dx
        assert!((filon_linear(&x, &y, 1e-9, true) - PI * PI / 2.0).abs() < 1e-12);
        // the hat functions of the nodes
        let xs = [0.0, 0.4, 1.1, 2.0, 3.5];
        for lambda in [0.0, 1e-7, 0.8, 3.0, 40.0] {
            for cosine in [true, false] {
                let mut hats = [0.0; 5];
                filon_hats(&xs, lambda, cosine, &mut hats);
                for (i, h) in hats.iter().enumerate() {
                    let mut e = [0.0; 5];
                    e[i] = 1.0;
                    let one = filon_linear(&xs, &e, lambda, cosine);
                    assert!(
                        (h - one).abs() <= 1e-13 * (1.0 + one.abs()),
                        "{i} {lambda} {cosine}: {h} {one}"
                    );
                }
            }
        }
        // several ordinates at once: the same integrals
        let ys = vec![
            y.to_vec(),
            x.iter().map(|v| v * v - 1.0).collect::<Vec<f64>>(),
        ];
        for (lambda, cosine) in [(3.0, true), (3.0, false), (0.37, true), (1e-9, false)] {
            let mut out = [0.0; 2];
            filon_linear_many(&x, &ys, lambda, cosine, &mut out);
            for (o, y) in out.iter().zip(&ys) {
                let one = filon_linear(&x, y, lambda, cosine);
                assert!((o - one).abs() <= 1e-13 * (1.0 + one.abs()), "{o} {one}");
            }
        }
    }

    #[test]
    fn ogilvie_retardation_of_a_known_system() {
        let m = two_modes();
        // non-uniform grid 0.05 … 6 rad/s, denser at the peaks
        let omega: Vec<f64> = (0..160)
            .map(|i| 0.05 * (1.0f64 + i as f64 * 0.0302).powi(3))
            .collect();
        assert!(*omega.last().unwrap() > 5.0);
        let b: Vec<f64> = omega.iter().map(|&w| m.freq(w).re).collect();
        let r = Retardation::from_damping(&omega, &b, 0.0, Tail::default()).unwrap();
        assert_eq!(r.tail_exponent(), Some(2.0));
        let fitted = Tail::PowerLaw {
            exponent: None,
            points: 3,
            extension: 1000.0,
        };
        let n = Retardation::from_damping(&omega, &b, 0.0, fitted)
            .unwrap()
            .tail_exponent()
            .unwrap();
        assert!((n - 2.0).abs() < 0.3, "fitted tail exponent {n}");
        let k0 = m.impulse(0.0);
        for i in 0..200 {
            let t = i as f64 * 0.1;
            let err = (r.eval(t) - m.impulse(t)).abs();
            assert!(err < 5e-3 * k0, "t {t}: {} vs {}", r.eval(t), m.impulse(t));
        }
        assert!(r.truncation_bound() < 5e-3 * k0);
    }

    #[test]
    fn added_mass_rebuilt_from_ogilvie_matches_to_well_under_2_percent() {
        let m = two_modes();
        let a_inf = 2.0;
        let omega: Vec<f64> = (1..=120).map(|i| i as f64 * 0.05).collect();
        let b: Vec<f64> = omega.iter().map(|&w| m.freq(w).re).collect();
        let a: Vec<f64> = omega.iter().map(|&w| a_inf + m.freq(w).im / w).collect();
        let r = Retardation::from_damping(&omega, &b, 0.0, Tail::default()).unwrap();
        let times: Vec<f64> = (0..=1200).map(|i| i as f64 * 0.05).collect();
        let k = r.sample(&times);
        let a_re = added_mass_from_retardation(&times, &k, a_inf, &omega);
        let b_re = damping_from_retardation(&times, &k, &omega);
        let scale = a.iter().map(|x| (x - a_inf).abs()).fold(0.0, f64::max);
        let bmax = b.iter().cloned().fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for i in 0..omega.len() {
            worst = worst.max((a_re[i] - a[i]).abs() / scale);
            // relative to A itself (the issue's check): 2 %
            assert!(((a_re[i] - a[i]) / a[i]).abs() < 0.02);
            assert!((b_re[i] - b[i]).abs() < 0.01 * bmax, "B at {}", omega[i]);
        }
        // against the radiation part A − A∞ alone, 1 %
        assert!(worst < 0.01, "worst {worst}");
    }

    #[test]
    fn the_matched_tail_of_consistent_data_is_near_the_rational_asymptote() {
        // data of a rational K (relative degree 1: B ~ ω⁻² far out) cut at 3 rad/s,
        // where B still falls faster than ω⁻²: the added mass asks for n close to 2, and
        // with that tail A(ω) is rebuilt to 1 % of A − A∞
        let m = two_modes();
        let a_inf = 2.0;
        let omega: Vec<f64> = (1..=60).map(|i| i as f64 * 0.05).collect();
        let b: Vec<f64> = omega.iter().map(|&w| m.freq(w).re).collect();
        let a: Vec<f64> = omega.iter().map(|&w| a_inf + m.freq(w).im / w).collect();
        let n = matched_tail_exponent(&omega, &b, &a, a_inf);
        assert!((2.0..=3.0).contains(&n), "matched exponent {n}");
        let r = Retardation::from_damping(&omega, &b, 0.0, Tail::fixed(n)).unwrap();
        let times: Vec<f64> = (0..=1200).map(|i| i as f64 * 0.05).collect();
        let a_re = added_mass_from_retardation(&times, &r.sample(&times), a_inf, &omega);
        let scale = a.iter().map(|x| (x - a_inf).abs()).fold(0.0, f64::max);
        for i in 10..omega.len() {
            assert!(
                (a_re[i] - a[i]).abs() < 0.01 * scale,
                "ω {}: {} vs {}",
                omega[i],
                a_re[i],
                a[i]
            );
        }
        // no tail possible (last damping not positive): 2, harmless
        let mut b0 = b.clone();
        *b0.last_mut().unwrap() = 0.0;
        assert_eq!(matched_tail_exponent(&omega, &b0, &a, a_inf), 2.0);
    }

    #[test]
    fn bad_grids_are_refused_with_the_index() {
        let e = Retardation::from_damping(&[0.1, 0.3, 0.2], &[1.0, 1.0, 1.0], 0.0, Tail::Truncate);
        assert_eq!(
            e,
            Err(RadiationError::BadData {
                what: "frequencies positive and increasing, damping finite",
                index: 2
            })
        );
    }
}
