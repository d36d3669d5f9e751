//! Nodal linear hydrodynamic loads at one instant from the [`NodalCoefficients`]
//! (DESIGN.md §5, "Loads"): diffraction (and linear Froude–Krylov) from the wave
//! components, the radiation memory from a Fourier transform of the velocity history,
//! and the infinite-frequency added-mass force.
//!
//! Everything here takes plain numbers (wave terms, velocity samples): this module sits
//! below [`crate::timedomain`] in the crate's dependency order.
//!
//! ## Formulas
//!
//! With the coefficients' conventions ([`super`] module docs; forces per node in the
//! model frame of the balanced position, modes along the earth axes about
//! [`NodalCoefficients::reference_model`]):
//!
//! - **Excitation** (diffraction or linear Froude–Krylov) at time t with the CG displaced
//!   horizontally by `(x, y)` (m, earth):
//!   `f_n(t) = Re Σ_j X_n(ω_j, β_j) c_j r e^{i(k_j (x cos β_j + y sin β_j) − ω_j t)}`,
//!   `c_j = a_j e^{iφ_j}` and `r` the ramp factor, `X_n` interpolated linearly in ω and β
//!   with the phases referred to [`NodalCoefficients::phase_reference_earth_m`]
//!   ([`crate::waves::excitation`]), clamped at the ends of the tables: the same rule as
//!   [`crate::timedomain::LinearHydro::excitation_at`], so that summed over the nodes it
//!   gives the rigid-body force the simulation uses for the summed coefficients.
//! - **Radiation memory**: the velocity history `ν(τ)` (six modes, equally spaced samples,
//!   the last one at the instant) is written as the discrete Fourier series
//!   `ν(t_k) = Re Σ_m V_m e^{−iω_m t_k}`, `ω_m = 2π m / (N Δt)`, `m = 0 … ⌊N/2⌋`, which
//!   reproduces every sample exactly; each harmonic gets the frequency-domain force
//!   `−(a_n(ω_m) − a_n(∞)) ν̇ − b_n(ω_m) ν`, i.e. the complex factor
//!   `iω_m (a_n − a_n(∞)) − b_n`, and the series is summed at the last sample.
//!   `a_n(ω)` and `b_n(ω)` are interpolated linearly; below the lowest frequency of the
//!   table `a_n − a_n(∞)` is held and `b_n` goes linearly to zero at ω = 0; above the
//!   highest frequency both memory terms are zero (the table says nothing there).
//!   The series treats the window as one period: a window that does not end where it
//!   starts leaks into neighbouring frequencies, so use a window several times the
//!   longest natural period.
//! - **Radiation memory by convolution** ([`nodal_radiation_convolution`], what the load
//!   cases use): `f_n(t) = −Σ_j ∫₀^T K_nj(τ) ν_j(t − τ) dτ` with the nodal retardation
//!   function `K_nj(τ) = (2/π) ∫₀^∞ b_nj(ω) cos ωτ dω` of the nodal damping, built as the
//!   simulation builds its K(t) ([`crate::radiation::Retardation`]: b piecewise linear
//!   from 0 at ω = 0 through the table, then `b(Ω)(Ω/ω)^n_j` up to 1000 Ω with the
//!   simulation's tail exponent of mode j, [`crate::timedomain::RunStats::tail_exponents`])
//!   and the trapezoidal rule over the history samples. K is linear in b, so it is
//!   written as `Σ_m b_nj(ω_m) g_m(τ)` with the kernels `g_m` of unit hats (the last one
//!   with the tail), and the convolutions `C_jm = ∫ g_m(τ) ν_j(t − τ) dτ` are made once
//!   per instant: summed over the nodes this is the simulation's own memory force for
//!   the summed damping. A mode whose tail is `None` (its diagonal damping not positive
//!   at the last three frequencies) has none, in both.
//! - **Infinite-frequency added mass**: `f_n = −Σ_j a_nj(∞) ν̇_j`.

use super::{C64, NodalCoefficients};

/// One wave component for [`nodal_excitation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveTerm {
    /// Circular frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Heading β (rad), direction of propagation from +x towards +y.
    pub heading_rad: f64,
    /// Wavenumber k (rad/m).
    pub wavenumber_rad_m: f64,
    /// Complex amplitude `a e^{iφ}` (m), the phase at the earth origin at t = 0.
    pub amplitude_m: C64,
    /// The frequency (rad/s) the wave's phase turns at in the coefficients' frame: ω at
    /// zero speed, the encounter frequency `ω − kU cos β` in the frame moving with the
    /// ship at speed U ([`crate::waves::WaveField::phase_omegas`]). The tables are
    /// looked up at the absolute ω.
    pub phase_omega_rad_s: f64,
}

/// Which excitation table of the coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Excitation {
    /// [`NodalCoefficients::diffraction`].
    Diffraction,
    /// [`NodalCoefficients::froude_krylov`].
    FroudeKrylov,
}

/// What is wrong with the inputs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReconstructError {
    /// An array of the coefficients does not have the size the node, frequency or
    /// heading lists give it.
    #[error("nodal coefficients: {what} has {found} entries, {expected} expected")]
    Shape {
        /// Which array.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The length expected.
        expected: usize,
    },
    /// A wave's heading lies outside the coefficients' headings (interpolated, never
    /// extrapolated).
    #[error(
        "a wave heading of {heading_deg}° lies outside the coefficients' headings {headings_deg:?} (deg)"
    )]
    HeadingOutside {
        /// The wave's heading (deg).
        heading_deg: f64,
        /// The coefficients' headings (deg, sorted).
        headings_deg: Vec<f64>,
    },
    /// Frequencies not increasing, a heading repeated, a value not finite.
    #[error("{what}: {value}")]
    BadValue {
        /// What, with its unit.
        what: &'static str,
        /// The value.
        value: f64,
    },
}

fn shape(what: &'static str, found: usize, expected: usize) -> Result<(), ReconstructError> {
    if found == expected {
        Ok(())
    } else {
        Err(ReconstructError::Shape {
            what,
            found,
            expected,
        })
    }
}

/// Checks the sizes of every array against `nodes`, `omega_rad_s` and `heading_deg`, and
/// that the frequencies increase.
pub fn validate(c: &NodalCoefficients) -> Result<(), ReconstructError> {
    let (nn, nw, nb) = (c.nodes.len(), c.omega_rad_s.len(), c.heading_deg.len());
    shape("added_mass_inf", c.added_mass_inf.len(), nn)?;
    shape("added_mass (frequencies)", c.added_mass.len(), nw)?;
    shape("damping (frequencies)", c.damping.len(), nw)?;
    for w in 0..nw {
        shape("added_mass (nodes)", c.added_mass[w].len(), nn)?;
        shape("damping (nodes)", c.damping[w].len(), nn)?;
    }
    for (what, t) in [
        ("diffraction", &c.diffraction),
        ("froude_krylov", &c.froude_krylov),
    ] {
        // an excitation table may be left empty (not computed)
        if t.is_empty() {
            continue;
        }
        shape(what, t.len(), nw)?;
        for per_w in t {
            shape(what, per_w.len(), nb)?;
            for per_b in per_w {
                shape(what, per_b.len(), nn)?;
            }
        }
    }
    if let Some(st) = &c.speed {
        for (what, t) in [
            ("speed terms: added_mass_u0", &st.added_mass_u0),
            ("speed terms: damping_u0", &st.damping_u0),
            ("speed terms: added_mass_u1", &st.added_mass_u1),
            ("speed terms: damping_u1", &st.damping_u1),
            ("speed terms: added_mass_u2", &st.added_mass_u2),
            ("speed terms: damping_u2", &st.damping_u2),
        ] {
            shape(what, t.len(), nw)?;
            for per_w in t {
                shape(what, per_w.len(), nn)?;
            }
        }
        shape("speed terms: damping_inf_u1", st.damping_inf_u1.len(), nn)?;
        shape("speed terms: force_inf_u2", st.force_inf_u2.len(), nn)?;
        if !(st.speed_m_s.is_finite() && st.speed_m_s >= 0.0) {
            return Err(ReconstructError::BadValue {
                what: "forward speed (m/s)",
                value: st.speed_m_s,
            });
        }
    }
    if !c.radiation_omega_rad_s.is_empty() {
        shape("radiation_omega_rad_s", c.radiation_omega_rad_s.len(), nw)?;
    }
    for w in c
        .omega_rad_s
        .windows(2)
        .chain(c.radiation_omega_rad_s.windows(2))
    {
        if w[1].is_nan() || w[1] <= w[0] {
            return Err(ReconstructError::BadValue {
                what: "frequencies (rad/s) must increase",
                value: w[1],
            });
        }
    }
    if let Some(&w) = c
        .omega_rad_s
        .iter()
        .chain(&c.radiation_omega_rad_s)
        .find(|w| !w.is_finite())
    {
        return Err(ReconstructError::BadValue {
            what: "frequency (rad/s)",
            value: w,
        });
    }
    Ok(())
}

use crate::waves::excitation::bracket;

/// The headings sorted (rad) and the position of each in the coefficient arrays.
fn sorted_headings(c: &NodalCoefficients) -> Result<(Vec<f64>, Vec<usize>), ReconstructError> {
    let mut order: Vec<usize> = (0..c.heading_deg.len()).collect();
    order.sort_by(|&a, &b| c.heading_deg[a].total_cmp(&c.heading_deg[b]));
    let rad: Vec<f64> = order
        .iter()
        .map(|&b| c.heading_deg[b].to_radians())
        .collect();
    for w in rad.windows(2) {
        if w[1] == w[0] {
            return Err(ReconstructError::BadValue {
                what: "heading repeated (deg)",
                value: w[0].to_degrees(),
            });
        }
    }
    Ok((rad, order))
}

/// The nodal excitation force (N, model frame, in the order of
/// [`NodalCoefficients::nodes`]) of the wave `terms` at time `t_s` (s), with the ramp
/// factor `ramp` and the CG's horizontal displacement `displacement_earth_m` (m) from its
/// mean position (module docs). An empty table gives zero forces.
pub fn nodal_excitation(
    c: &NodalCoefficients,
    which: Excitation,
    terms: &[WaveTerm],
    t_s: f64,
    ramp: f64,
    displacement_earth_m: [f64; 2],
) -> Result<Vec<[f64; 3]>, ReconstructError> {
    validate(c)?;
    let table = match which {
        Excitation::Diffraction => &c.diffraction,
        Excitation::FroudeKrylov => &c.froude_krylov,
    };
    let nn = c.nodes.len();
    let mut out = vec![[0.0; 3]; nn];
    if table.is_empty() || c.heading_deg.is_empty() || c.omega_rad_s.is_empty() {
        return Ok(out);
    }
    let (grid_b, order) = sorted_headings(c)?;
    let grid = crate::waves::excitation::ExcitationGrid {
        omega_rad_s: &c.omega_rad_s,
        wavenumber_rad_m: &c.wavenumber_rad_m,
        heading_rad: &grid_b,
        reference_earth_m: c.phase_reference_earth_m,
    };
    for t in terms {
        if !crate::waves::heading::heading_covered(t.heading_rad, &grid_b) {
            return Err(ReconstructError::HeadingOutside {
                heading_deg: t.heading_rad.to_degrees(),
                headings_deg: grid_b.iter().map(|b| b.to_degrees()).collect(),
            });
        }
        let phase = t.wavenumber_rad_m
            * (displacement_earth_m[0] * t.heading_rad.cos()
                + displacement_earth_m[1] * t.heading_rad.sin())
            - t.phase_omega_rad_s * t_s;
        let ph = t.amplitude_m * C64::from_polar(ramp, phase);
        // the four table entries around the wave and their weights
        let corners = grid
            .corners(t.omega_rad_s, t.wavenumber_rad_m, t.heading_rad)
            .map(|(w, b, weight)| (w, order[b], weight));
        for (w, b, weight) in corners {
            if weight == C64::new(0.0, 0.0) {
                continue;
            }
            let f = ph * weight;
            for (o, x) in out.iter_mut().zip(&table[w][b]) {
                for d in 0..3 {
                    o[d] += (x[d] * f).re;
                }
            }
        }
    }
    Ok(out)
}

/// The nodal force of the infinite-frequency added mass, `−Σ_j a_nj(∞) ν̇_j` (N, model
/// frame), for the modal acceleration `acceleration` (m/s², rad/s²; earth axes about the
/// reference point).
pub fn nodal_added_mass_inf(c: &NodalCoefficients, acceleration: &[f64; 6]) -> Vec<[f64; 3]> {
    c.added_mass_inf
        .iter()
        .map(|a| {
            let mut f = [0.0; 3];
            for (j, col) in a.iter().enumerate() {
                for d in 0..3 {
                    f[d] -= col[d] * acceleration[j];
                }
            }
            f
        })
        .collect()
}

/// The Fourier series of a velocity history: `(ω_m, V_m)` with
/// `ν(t_k) = Re Σ_m V_m e^{−iω_m (t_k − t_last)}` (phases referred to the last sample).
pub fn velocity_harmonics(
    velocity_history: &[[f64; 6]],
    dt_s: f64,
) -> Result<Vec<(f64, [C64; 6])>, ReconstructError> {
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(ReconstructError::BadValue {
            what: "time step (s) of the velocity history",
            value: dt_s,
        });
    }
    let n = velocity_history.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    if let Some(v) = velocity_history.iter().flatten().find(|v| !v.is_finite()) {
        return Err(ReconstructError::BadValue {
            what: "velocity history (m/s, rad/s)",
            value: *v,
        });
    }
    let mut out = Vec::with_capacity(n / 2 + 1);
    let base = std::f64::consts::TAU / n as f64;
    for m in 0..=n / 2 {
        let weight = if m == 0 || 2 * m == n { 1.0 } else { 2.0 } / n as f64;
        let mut v = [C64::new(0.0, 0.0); 6];
        // t_k − t_last = (k − (n − 1)) Δt; the phase m k / n reduced modulo n first
        for (k, s) in velocity_history.iter().enumerate() {
            let arg = base * ((m * k) % n) as f64 - base * ((m * (n - 1)) % n) as f64;
            let e = C64::from_polar(weight, arg);
            for d in 0..6 {
                v[d] += e * s[d];
            }
        }
        out.push((base * m as f64 / dt_s, v));
    }
    Ok(out)
}

/// The nodal radiation-memory force at the last sample of `velocity_history` (six modal
/// velocities per sample, m/s and rad/s, earth axes about the reference point, spaced
/// `dt_s` s): module docs. The infinite-frequency part is [`nodal_added_mass_inf`].
pub fn nodal_radiation_memory(
    c: &NodalCoefficients,
    velocity_history: &[[f64; 6]],
    dt_s: f64,
) -> Result<Vec<[f64; 3]>, ReconstructError> {
    validate(c)?;
    let harmonics = velocity_harmonics(velocity_history, dt_s)?;
    let nn = c.nodes.len();
    let mut out = vec![[0.0; 3]; nn];
    let grid = c.radiation_grid();
    if grid.is_empty() {
        return Ok(out);
    }
    let (lo, hi) = (grid[0], grid[grid.len() - 1]);
    for (w, v) in harmonics {
        if w > hi {
            continue;
        }
        // (index, fraction, scale of b)
        let (i, f, bscale) = if w < lo {
            (0, 0.0, if lo > 0.0 { w / lo } else { 0.0 })
        } else {
            let (i, f) = bracket(grid, w);
            (i, f, 1.0)
        };
        let j = (i + 1).min(grid.len() - 1);
        for (n, o) in out.iter_mut().enumerate() {
            let ainf = &c.added_mass_inf[n];
            let (a0, a1) = (&c.added_mass[i][n], &c.added_mass[j][n]);
            let (b0, b1) = (&c.damping[i][n], &c.damping[j][n]);
            for mode in 0..6 {
                if v[mode] == C64::new(0.0, 0.0) {
                    continue;
                }
                for d in 0..3 {
                    let a = a0[mode][d] * (1.0 - f) + a1[mode][d] * f - ainf[mode][d];
                    let b = (b0[mode][d] * (1.0 - f) + b1[mode][d] * f) * bscale;
                    o[d] += (C64::new(-b, w * a) * v[mode]).re;
                }
            }
        }
    }
    Ok(out)
}

/// The nodal radiation-memory force at the last sample of `velocity_history` by
/// convolution with the nodal retardation functions (module docs; same inputs as
/// [`nodal_radiation_memory`]): the whole history given is the memory.
pub fn nodal_radiation_convolution(
    c: &NodalCoefficients,
    velocity_history: &[[f64; 6]],
    dt_s: f64,
    tail_exponents: &[Option<f64>; 6],
) -> Result<Vec<[f64; 3]>, ReconstructError> {
    validate(c)?;
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(ReconstructError::BadValue {
            what: "time step (s)",
            value: dt_s,
        });
    }
    if let Some(v) = velocity_history.iter().flatten().find(|v| !v.is_finite()) {
        return Err(ReconstructError::BadValue {
            what: "velocity history (m/s, rad/s)",
            value: *v,
        });
    }
    let nn = c.nodes.len();
    let mut out = vec![[0.0; 3]; nn];
    let nw = c.omega_rad_s.len();
    let nh = velocity_history.len();
    if nw == 0 || nh < 2 {
        return Ok(out);
    }
    for (j, n) in tail_exponents.iter().enumerate() {
        if n.is_some_and(|n| !(n.is_finite() && n > 1.0)) {
            return Err(ReconstructError::BadValue {
                what: "tail exponent (mode index)",
                value: j as f64,
            });
        }
    }
    // the frequency grid from 0, and the tails of the last hat per mode (the
    // simulation's: b(Ω)(Ω/ω)^n_j on a geometric grid up to 1000 Ω)
    let mut grid = Vec::with_capacity(nw + 1);
    grid.push(0.0);
    grid.extend_from_slice(c.radiation_grid());
    let last = *grid.last().unwrap_or(&0.0);
    let mut tail_w = vec![last];
    let mut x = last;
    while x < 1000.0 * last {
        x = (x * 1.02).min(1000.0 * last);
        tail_w.push(x);
    }
    let tail_b: Vec<Vec<f64>> = tail_exponents
        .iter()
        .map(|n| match n {
            Some(n) => tail_w.iter().map(|&w| (last / w).powf(*n)).collect(),
            None => vec![0.0; tail_w.len()],
        })
        .collect();
    // C[m][j] = ∫ g_mj(τ) ν_j(t − τ) dτ, trapezoid over the samples, τ_k = k Δt
    let two_pi = 2.0 / std::f64::consts::PI;
    let mut conv = vec![[0.0f64; 6]; nw];
    let mut tail = [0.0f64; 6];
    let mut hats = vec![0.0f64; grid.len()];
    for k in 0..nh {
        let tau = k as f64 * dt_s;
        let weight = if k == 0 || k == nh - 1 { 0.5 } else { 1.0 } * dt_s;
        let v = &velocity_history[nh - 1 - k];
        // the six modes' tails share their (~350) intervals: one set of sines for all
        crate::radiation::retardation::filon_linear_many(&tail_w, &tail_b, tau, true, &mut tail);
        crate::radiation::retardation::filon_hats(&grid, tau, true, &mut hats);
        for m in 0..nw {
            // the hat at grid index m + 1 (grid[0] = 0 carries no value)
            let i = m + 1;
            let g = hats[i];
            if i == grid.len() - 1 {
                for j in 0..6 {
                    conv[m][j] += two_pi * (g + tail[j]) * weight * v[j];
                }
            } else {
                let g = two_pi * g * weight;
                for j in 0..6 {
                    conv[m][j] += g * v[j];
                }
            }
        }
    }
    // at speed the memory of the velocity is the zero-speed damping's (the speed parts
    // are nodal_speed_radiation's)
    let damping = c.speed.as_ref().map_or(&c.damping, |st| &st.damping_u0);
    for (n, o) in out.iter_mut().enumerate() {
        for (m, cm) in conv.iter().enumerate() {
            let b = &damping[m][n];
            for j in 0..6 {
                if cm[j] == 0.0 {
                    continue;
                }
                for d in 0..3 {
                    o[d] -= b[j][d] * cm[j];
                }
            }
        }
    }
    Ok(out)
}

/// The nodal radiation force that forward speed adds (zero without
/// [`NodalCoefficients::speed`]) at the last sample of `velocity_history` (m/s, rad/s) and
/// `displacement_history` (the CG's displacement and rotation `(p, Θ)`, m and rad), both
/// earth axes about the reference point, spaced `dt_s` s: per node the time domain's
/// speed terms ([`crate::timedomain::SpeedRadiation`]) of its own coefficients,
///
/// `f_n = −U B₁ₙ(∞) ν − U ∫k₁ₙ(τ) ν(t − τ) dτ + U² Z₂ₙ(∞) ξ + ∫zₙ(τ) ξ(t − τ) dτ`,
///
/// with `k₁ₙ` the sine transform of `−ω A₁ₙ(ω)`, `zₙ` that of `U² ω B₂ₙ(ω)` (both
/// piecewise linear from 0 at ω = 0 through the table and cut at the last frequency,
/// as [`crate::radiation::Retardation::from_imaginary_part`]), `Z₂ₙ(∞)` the nodal
/// `force_inf_u2`, and the trapezoidal rule over the samples. The kernels are linear in
/// the tables, so they are written over sine hats and the convolutions made once per
/// instant, as [`nodal_radiation_convolution`]: summed over the nodes this is the
/// simulation's speed force of the summed coefficients.
pub fn nodal_speed_radiation(
    c: &NodalCoefficients,
    velocity_history: &[[f64; 6]],
    displacement_history: &[[f64; 6]],
    dt_s: f64,
) -> Result<Vec<[f64; 3]>, ReconstructError> {
    validate(c)?;
    let nn = c.nodes.len();
    let mut out = vec![[0.0; 3]; nn];
    let Some(st) = &c.speed else {
        return Ok(out);
    };
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(ReconstructError::BadValue {
            what: "time step (s)",
            value: dt_s,
        });
    }
    shape(
        "displacement history (samples)",
        displacement_history.len(),
        velocity_history.len(),
    )?;
    if let Some(v) = velocity_history
        .iter()
        .chain(displacement_history)
        .flatten()
        .find(|v| !v.is_finite())
    {
        return Err(ReconstructError::BadValue {
            what: "velocity or displacement history (m/s, rad/s, m, rad)",
            value: *v,
        });
    }
    let (u, nw, nh) = (st.speed_m_s, c.omega_rad_s.len(), velocity_history.len());
    if nh == 0 || u == 0.0 {
        return Ok(out);
    }
    let (nu, xi) = (&velocity_history[nh - 1], &displacement_history[nh - 1]);
    // the instantaneous parts
    for (n, o) in out.iter_mut().enumerate() {
        for j in 0..6 {
            for d in 0..3 {
                o[d] += -u * st.damping_inf_u1[n][j][d] * nu[j]
                    + u * u * st.force_inf_u2[n][j][d] * xi[j];
            }
        }
    }
    if nw == 0 || nh < 2 {
        return Ok(out);
    }
    // Cv[m][j] = (2/π) ∫ s_m(τ) ν_j(t − τ) dτ and Cx alike for ξ, s_m the sine hat at
    // grid index m + 1 (grid[0] = 0 carries no value)
    let mut grid = Vec::with_capacity(nw + 1);
    grid.push(0.0);
    grid.extend_from_slice(c.radiation_grid());
    let two_pi = 2.0 / std::f64::consts::PI;
    let mut cv = vec![[0.0f64; 6]; nw];
    let mut cx = vec![[0.0f64; 6]; nw];
    let mut hats = vec![0.0f64; grid.len()];
    for k in 0..nh {
        let tau = k as f64 * dt_s;
        let weight = two_pi * if k == 0 || k == nh - 1 { 0.5 } else { 1.0 } * dt_s;
        let (v, x) = (
            &velocity_history[nh - 1 - k],
            &displacement_history[nh - 1 - k],
        );
        crate::radiation::retardation::filon_hats(&grid, tau, false, &mut hats);
        for m in 0..nw {
            let g = hats[m + 1] * weight;
            for j in 0..6 {
                cv[m][j] += g * v[j];
                cx[m][j] += g * x[j];
            }
        }
    }
    let radiation_grid = c.radiation_grid();
    for (n, o) in out.iter_mut().enumerate() {
        for (m, &w) in radiation_grid.iter().enumerate() {
            let (a1, b2) = (&st.added_mass_u1[m][n], &st.damping_u2[m][n]);
            for j in 0..6 {
                // −U ∫k₁ν with k₁ from −ωA₁; +∫zξ with z from U²ωB₂
                let (fv, fx) = (u * w * cv[m][j], u * u * w * cx[m][j]);
                for d in 0..3 {
                    o[d] += a1[j][d] * fv + b2[j][d] * fx;
                }
            }
        }
    }
    Ok(out)
}

/// The resultant `[Fx, Fy, Fz, Mx, My, Mz]` (N, N·m, model frame) of nodal forces at
/// `positions_model` (m, in the order of the forces) about `about_model` (m).
pub fn resultant(
    forces: &[[f64; 3]],
    positions_model: &[[f64; 3]],
    about_model: [f64; 3],
) -> [f64; 6] {
    let mut r = [0.0; 6];
    for (f, p) in forces.iter().zip(positions_model) {
        let x = [
            p[0] - about_model[0],
            p[1] - about_model[1],
            p[2] - about_model[2],
        ];
        r[0] += f[0];
        r[1] += f[1];
        r[2] += f[2];
        r[3] += x[1] * f[2] - x[2] * f[1];
        r[4] += x[2] * f[0] - x[0] * f[2];
        r[5] += x[0] * f[1] - x[1] * f[0];
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transfer::ModeForces;

    /// Three nodes, three frequencies, two headings, every coefficient different.
    fn coefficients() -> NodalCoefficients {
        let nodes = vec![3, 7, 9];
        let omega = vec![0.4, 0.8, 1.5];
        let heading = vec![180.0, 90.0];
        let mf = |s: f64| -> ModeForces {
            std::array::from_fn(|j| {
                std::array::from_fn(|d| {
                    s * (1.0 + j as f64) + 0.1 * d as f64 - 0.3 * (j * d) as f64
                })
            })
        };
        let added_mass_inf = (0..3).map(|n| mf(100.0 + n as f64)).collect();
        let added_mass = (0..3)
            .map(|w| {
                (0..3)
                    .map(|n| mf(120.0 + 7.0 * w as f64 + n as f64))
                    .collect()
            })
            .collect();
        let damping = (0..3)
            .map(|w| {
                (0..3)
                    .map(|n| mf(30.0 + 11.0 * w as f64 - 2.0 * n as f64))
                    .collect()
            })
            .collect();
        let exc = |s: f64| -> Vec<Vec<Vec<[C64; 3]>>> {
            (0..3)
                .map(|w| {
                    (0..2)
                        .map(|b| {
                            (0..3)
                                .map(|n| {
                                    std::array::from_fn(|d| {
                                        C64::new(
                                            s * (1.0 + w as f64) + b as f64 + d as f64,
                                            s * 0.5 - n as f64 + 0.2 * (w * d) as f64,
                                        )
                                    })
                                })
                                .collect()
                        })
                        .collect()
                })
                .collect()
        };
        NodalCoefficients {
            positions_model: nodes.iter().map(|&n| [n as f64, 0.0, 0.0]).collect(),
            nodes,
            wavenumber_rad_m: omega.iter().map(|w| w * w / 9.81).collect(),
            omega_rad_s: omega,
            radiation_omega_rad_s: Vec::new(),
            heading_deg: heading,
            reference_model: [0.0; 3],
            phase_reference_earth_m: [0.0; 2],
            added_mass_inf,
            added_mass,
            damping,
            diffraction: exc(1000.0),
            froude_krylov: exc(-300.0),
            speed: None,
        }
    }

    #[test]
    fn excitation_at_table_points_is_the_table() {
        let c = coefficients();
        let a = C64::from_polar(1.5, 0.7);
        let term = WaveTerm {
            omega_rad_s: 0.8,
            heading_rad: 90f64.to_radians(),
            wavenumber_rad_m: 0.8 * 0.8 / 9.81,
            amplitude_m: a,
            phase_omega_rad_s: 0.8,
        };
        let t = 3.0;
        let f = nodal_excitation(&c, Excitation::Diffraction, &[term], t, 1.0, [0.0, 0.0]).unwrap();
        for n in 0..3 {
            for d in 0..3 {
                let expect = (c.diffraction[1][1][n][d] * a * C64::from_polar(1.0, -0.8 * t)).re;
                assert!((f[n][d] - expect).abs() < 1e-9 * expect.abs().max(1.0));
            }
        }
    }

    /// Between the frequencies and headings, the nodal forces summed over the nodes are
    /// the rigid-body force that [`crate::timedomain::LinearHydro`] interpolates from the
    /// summed coefficients: the same phase reference, the same weights.
    #[test]
    fn nodal_sum_between_the_grid_points_is_the_rigid_interpolation() {
        let mut c = coefficients();
        let position = crate::hydrostatics::FloatingPosition::level(2.0);
        c.reference_model = [5.0, 0.5, 2.5];
        let r = position.to_earth(&nalgebra::Point3::from(c.reference_model));
        c.phase_reference_earth_m = [r.x, r.y];
        let hydro = crate::timedomain::LinearHydro::from_rigid(
            &c.integrated(&position),
            &nalgebra::Matrix6::zeros(),
        )
        .unwrap();
        assert_eq!(hydro.phase_reference_earth_m, c.phase_reference_earth_m);
        let (omega, heading) = (1.1, 2.2);
        let k = omega * omega / 9.81;
        let a = C64::from_polar(1.0, 0.3);
        let term = WaveTerm {
            omega_rad_s: omega,
            heading_rad: heading,
            wavenumber_rad_m: k,
            amplitude_m: a,
            phase_omega_rad_s: omega,
        };
        let t = 0.0;
        let rigid = hydro.excitation_at(&hydro.diffraction, omega, k, heading);
        for phase in [0.0, std::f64::consts::FRAC_PI_2] {
            let term = WaveTerm {
                amplitude_m: a * C64::from_polar(1.0, phase),
                ..term
            };
            let f =
                nodal_excitation(&c, Excitation::Diffraction, &[term], t, 1.0, [0.0; 2]).unwrap();
            let sum = c.resultant_model(|n| f[n]);
            for d in 0..6 {
                let expect = (rigid[d] * term.amplitude_m).re;
                assert!(
                    (sum[d] - expect).abs() < 1e-9 * rigid[d].norm(),
                    "dof {d}: nodes {} rigid {expect}",
                    sum[d]
                );
            }
        }
    }

    #[test]
    fn harmonic_velocity_gives_minus_a_acc_minus_b_vel() {
        let c = coefficients();
        let dt = 0.05;
        let n = 2000; // window 100 s
        let m = 19; // ω = 2π 19 / 100 = 1.194 rad/s, between the 2nd and 3rd frequency
        let w = std::f64::consts::TAU * m as f64 / (n as f64 * dt);
        let amp = [0.3, -0.1, 0.5, 0.02, -0.04, 0.01];
        let ph = [0.1, 1.0, 2.0, -0.5, 0.3, 1.7];
        let hist: Vec<[f64; 6]> = (0..n)
            .map(|k| std::array::from_fn(|j| amp[j] * (w * k as f64 * dt + ph[j]).cos()))
            .collect();
        let t = (n - 1) as f64 * dt;
        let acc: [f64; 6] = std::array::from_fn(|j| -amp[j] * w * (w * t + ph[j]).sin());
        let vel = hist[n - 1];
        let mem = nodal_radiation_memory(&c, &hist, dt).unwrap();
        let inf = nodal_added_mass_inf(&c, &acc);
        let f = (w - 0.8) / (1.5 - 0.8);
        for node in 0..3 {
            for d in 0..3 {
                let mut expect = 0.0;
                for j in 0..6 {
                    let a =
                        c.added_mass[1][node][j][d] * (1.0 - f) + c.added_mass[2][node][j][d] * f;
                    let b = c.damping[1][node][j][d] * (1.0 - f) + c.damping[2][node][j][d] * f;
                    expect -= a * acc[j] + b * vel[j];
                }
                let got = mem[node][d] + inf[node][d];
                assert!(
                    (got - expect).abs() < 1e-9 * expect.abs().max(1.0),
                    "{got} {expect}"
                );
            }
        }
    }

    #[test]
    fn fourier_series_reproduces_the_last_sample() {
        let hist: Vec<[f64; 6]> = (0..101)
            .map(|k| std::array::from_fn(|j| ((k * (j + 3)) as f64 * 0.37).sin() + 0.1 * j as f64))
            .collect();
        let h = velocity_harmonics(&hist, 0.1).unwrap();
        for j in 0..6 {
            let s: f64 = h.iter().map(|(_, v)| v[j].re).sum();
            assert!((s - hist[100][j]).abs() < 1e-10, "{s} {}", hist[100][j]);
        }
    }

    /// Summed over the nodes, the convolution is the memory force of the summed damping
    /// through [`crate::radiation::Retardation`] (the simulation's K(t), default tail)
    /// and a trapezoidal convolution: an independent evaluation of the same integral.
    #[test]
    fn convolution_summed_over_nodes_is_the_rigid_memory() {
        use crate::radiation::{Retardation, Tail};
        let omega: Vec<f64> = (1..=12).map(|i| 0.15 * i as f64).collect();
        // two nodes, z forces for heave (mode 2) and pitch (mode 4), positive damping
        let bz = |w: f64, node: usize| (1.0 + node as f64) * 1e5 * w * (-0.8 * w).exp();
        let mut damping = Vec::new();
        for &w in &omega {
            let mut per = Vec::new();
            for node in 0..2 {
                let mut f = [[0.0; 3]; 6];
                f[2][2] = bz(w, node);
                // a negative coupling keeps its tail, anchored on its last value
                f[4][2] = -0.3 * bz(w, node);
                // a mode without a tail
                f[0][2] = 0.5 * bz(w, node);
                per.push(f);
            }
            damping.push(per);
        }
        let zero = vec![vec![[[0.0; 3]; 6]; 2]; omega.len()];
        let c = NodalCoefficients {
            nodes: vec![1, 2],
            positions_model: vec![[0.0; 3], [10.0, 0.0, 0.0]],
            omega_rad_s: omega.clone(),
            radiation_omega_rad_s: Vec::new(),
            wavenumber_rad_m: Vec::new(),
            heading_deg: vec![180.0],
            reference_model: [0.0; 3],
            phase_reference_earth_m: [0.0; 2],
            added_mass_inf: vec![[[0.0; 3]; 6]; 2],
            added_mass: zero,
            damping,
            diffraction: vec![vec![vec![[C64::new(0.0, 0.0); 3]; 2]; 1]; omega.len()],
            froude_krylov: vec![vec![vec![[C64::new(0.0, 0.0); 3]; 2]; 1]; omega.len()],
            speed: None,
        };
        let dt = 0.05;
        let n = 600;
        let hist: Vec<[f64; 6]> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                let mut v = [0.0; 6];
                v[2] = (0.7 * t).sin() + 0.3 * (1.9 * t).cos();
                v[4] = 0.01 * (0.5 * t).cos();
                v[0] = 0.2 * (0.3 * t).sin();
                v
            })
            .collect();
        // a different tail per mode, as the simulation may choose
        let tails = [None, Some(2.0), Some(3.5), Some(2.0), Some(6.25), Some(2.0)];
        let f = nodal_radiation_convolution(&c, &hist, dt, &tails).unwrap();
        let total: f64 = f.iter().map(|x| x[2]).sum();
        // rigid: B_z,heave = Σ_n b, B_z,pitch = −0.3 Σ_n b, B_z,surge = 0.5 Σ_n b
        let rigid = |scale: f64, n: Option<f64>| {
            let b: Vec<f64> = omega
                .iter()
                .map(|&w| scale * (bz(w, 0) + bz(w, 1)))
                .collect();
            let tail = n.map_or(Tail::Truncate, Tail::anchored);
            Retardation::from_damping(&omega, &b, 0.0, tail).unwrap()
        };
        let (kh, kp, ks) = (
            rigid(1.0, tails[2]),
            rigid(-0.3, tails[4]),
            rigid(0.5, tails[0]),
        );
        let mut expect = 0.0;
        for k in 0..n {
            let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 } * dt;
            let tau = k as f64 * dt;
            let v = &hist[n - 1 - k];
            expect -= w * (kh.eval(tau) * v[2] + kp.eval(tau) * v[4] + ks.eval(tau) * v[0]);
        }
        let rel = (total - expect).abs() / expect.abs();
        assert!(rel < 1e-10, "{total} vs {expect}: {rel:e}");
    }

    /// Summed over the nodes, the speed force is the simulation's for the summed speed
    /// terms: `−U B₁(∞) ν + U² Z₂(∞) ξ` and the memories of kernels made by
    /// [`crate::radiation::Retardation::from_imaginary_part`] from `−UωA₁` and `U²ωB₂`,
    /// convolved by the trapezoidal rule: an independent evaluation of the same integrals.
    #[test]
    fn speed_force_summed_over_nodes_is_the_rigid_one() {
        use crate::radiation::Retardation;
        use crate::transfer::NodalSpeedTerms;
        let omega: Vec<f64> = (1..=10).map(|i| 0.2 * i as f64).collect();
        let u = 4.0;
        // two nodes; heave (mode 2) and pitch (mode 4) motions giving z forces
        let a1 = |w: f64, node: usize| (1.0 + node as f64) * 3e3 * (-0.5 * w).exp() / w;
        let b2 = |w: f64, node: usize| (2.0 - node as f64) * 40.0 * w * (-w).exp();
        let per = |f: &dyn Fn(f64, usize) -> f64| -> Vec<Vec<ModeForces>> {
            omega
                .iter()
                .map(|&w| {
                    (0..2)
                        .map(|node| {
                            let mut m = [[0.0; 3]; 6];
                            m[4][2] = f(w, node);
                            m[2][2] = -0.2 * f(w, node);
                            m
                        })
                        .collect()
                })
                .collect()
        };
        let zero = vec![vec![[[0.0; 3]; 6]; 2]; omega.len()];
        let inf = |s: f64| -> Vec<ModeForces> {
            (0..2)
                .map(|node| {
                    let mut m = [[0.0; 3]; 6];
                    m[4][2] = s * (1.0 + node as f64);
                    m
                })
                .collect()
        };
        let c = NodalCoefficients {
            nodes: vec![1, 2],
            positions_model: vec![[0.0; 3], [10.0, 0.0, 0.0]],
            omega_rad_s: omega.clone(),
            radiation_omega_rad_s: Vec::new(),
            wavenumber_rad_m: Vec::new(),
            heading_deg: vec![180.0],
            reference_model: [0.0; 3],
            phase_reference_earth_m: [0.0; 2],
            added_mass_inf: vec![[[0.0; 3]; 6]; 2],
            added_mass: zero.clone(),
            damping: zero.clone(),
            diffraction: Vec::new(),
            froude_krylov: Vec::new(),
            speed: Some(NodalSpeedTerms {
                speed_m_s: u,
                added_mass_u0: zero.clone(),
                damping_u0: zero.clone(),
                added_mass_u1: per(&a1),
                damping_u1: zero.clone(),
                added_mass_u2: zero.clone(),
                damping_u2: per(&b2),
                damping_inf_u1: inf(700.0),
                force_inf_u2: inf(-90.0),
            }),
        };
        let (dt, n) = (0.05, 500);
        let signal = |k: usize, a: f64, b: f64| {
            let t = k as f64 * dt;
            a * (0.8 * t).sin() + b * (1.7 * t + 0.4).cos()
        };
        let mut vel = vec![[0.0; 6]; n];
        let mut disp = vec![[0.0; 6]; n];
        for k in 0..n {
            vel[k][2] = signal(k, 0.5, 0.2);
            vel[k][4] = signal(k, 0.02, -0.01);
            disp[k][2] = signal(k, -0.3, 0.1);
            disp[k][4] = signal(k, 0.01, 0.004);
        }
        let f = nodal_speed_radiation(&c, &vel, &disp, dt).unwrap();
        let total: f64 = f.iter().map(|x| x[2]).sum();
        // rigid: z force per unit pitch (mode 4) and heave (−0.2 of it)
        let mut expect = 0.0;
        for (mode, scale) in [(4usize, 1.0), (2, -0.2)] {
            let vim: Vec<f64> = omega
                .iter()
                .map(|&w| -u * w * scale * (a1(w, 0) + a1(w, 1)))
                .collect();
            let zim: Vec<f64> = omega
                .iter()
                .map(|&w| u * u * w * scale * (b2(w, 0) + b2(w, 1)))
                .collect();
            let kv = Retardation::from_imaginary_part(&omega, &vim).unwrap();
            let kz = Retardation::from_imaginary_part(&omega, &zim).unwrap();
            for k in 0..n {
                let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 } * dt;
                let tau = k as f64 * dt;
                expect += w
                    * (-kv.eval(tau) * vel[n - 1 - k][mode] + kz.eval(tau) * disp[n - 1 - k][mode]);
            }
        }
        // the limits: pitch only, 700 and −90 at node 0, twice that at node 1
        expect += -u * 2100.0 * vel[n - 1][4] + u * u * (-270.0) * disp[n - 1][4];
        let rel = (total - expect).abs() / expect.abs();
        assert!(rel < 1e-10, "{total} vs {expect}: {rel:e}");
        // without speed terms, nothing
        let none = NodalCoefficients {
            speed: None,
            ..c.clone()
        };
        let f = nodal_speed_radiation(&none, &vel, &disp, dt).unwrap();
        assert!(f.iter().flatten().all(|&x| x == 0.0));
        // a displacement history of another length is an error
        assert!(nodal_speed_radiation(&c, &vel, &disp[1..], dt).is_err());
    }

    #[test]
    fn wrong_shapes_are_errors() {
        let mut c = coefficients();
        c.damping[2].pop();
        assert!(matches!(validate(&c), Err(ReconstructError::Shape { .. })));
        assert!(nodal_radiation_memory(&c, &[[0.0; 6]], 0.1).is_err());
        assert!(velocity_harmonics(&[[0.0; 6]], 0.0).is_err());
        assert!(velocity_harmonics(&[[f64::NAN; 6]], 0.1).is_err());
    }
}
