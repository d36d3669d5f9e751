//! Incident-wave field: elevation, pressure and Airy kinematics in deep water, evaluated
//! directly ([`WaveField`]) or by phase recurrences at fixed points ([`WaveStepper`]).
//!
//! ## Formulas (earth frame, z up, z = 0 the calm water; deep water `k = ω²/g`)
//!
//! With the phase `θ_j = k_j (x cos β_j + y sin β_j) − ω_j t + φ_j` and the ramp factor r(t):
//!
//! - elevation `η = r Σ a_j cos θ_j`;
//! - dynamic (linear incident) pressure `p_d = ρ g r Σ a_j e^{k_j z} cos θ_j` for z ≤ 0;
//! - total incident pressure (gauge, positive in compression), as in Tuitman et al. (2009)
//!   and DESIGN §5: `p = p_d − ρ g z` for z ≤ 0; for `0 < z ≤ η` the hydrostatic
//!   extension `p = ρ g (η − z)` (the pressure at z = 0 continued linearly up to the
//!   surface, no Wheeler stretching); `p = 0` where the formula gives a negative value
//!   (the point is dry: above the crest, or above the trough for z < 0). Note that
//!   `p_d(z = 0) = ρ g η`, so both branches join continuously at z = 0;
//! - velocity (Airy, deep water) `u = r Σ ω_j a_j e^{k_j z} cos θ_j (cos β_j, sin β_j)`,
//!   `w = r Σ ω_j a_j e^{k_j z} sin θ_j`;
//!   acceleration `u̇ = r Σ ω_j² a_j e^{k_j z} sin θ_j (cos β_j, sin β_j)`,
//!   `ẇ = −r Σ ω_j² a_j e^{k_j z} cos θ_j`; above z = 0 the kinematics are those at z = 0
//!   (constant extension, consistent with the hydrostatic pressure extension).
//!
//! ## Fast evaluation at fixed points: [`WaveStepper`]
//!
//! `Σ a_j e^{k_j z} cos θ_j = Re Σ_j S_ij T_j(t)` with the per-point spatial factor
//! `S_ij = a_j e^{k_j min(z_i, 0)} e^{i(k_j x'_ij + φ_j)}` (computed once) and the
//! per-component time phasor `T_j = e^{−iω_j t}`. A step multiplies `T_j` by the constant
//! `e^{−iω_j Δt}` (one complex product per component), and a point costs one complex
//! multiply-add per component, with no trigonometric call. The recurrence's round-off is
//! bounded by renormalising `|T_j| = 1` every `renormalise_every` steps and, optionally,
//! recomputing `T_j` exactly from `t = t0 + nΔt` every `resync_every` steps.

use std::f64::consts::PI;

use nalgebra::{Point2, Point3, Vector3};

use super::train::{Ramp, WaveComponent};

/// Density and gravity of the water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// Density ρ (kg/m³). Default 1025.
    pub rho_kg_m3: f64,
    /// Gravity g (m/s²). Default 9.81.
    pub g_m_s2: f64,
}

impl Default for Water {
    fn default() -> Self {
        Self {
            rho_kg_m3: 1025.0,
            g_m_s2: 9.81,
        }
    }
}

/// Velocity and acceleration of the water particles (earth frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Velocity (m/s).
    pub velocity_m_s: Vector3<f64>,
    /// Acceleration ∂u/∂t (m/s², linear theory: local = total).
    pub acceleration_m_s2: Vector3<f64>,
}

/// A deep-water linear wave field: components, water, optional ramp.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveField {
    components: Vec<WaveComponent>,
    /// k_j (rad/m)
    k: Vec<f64>,
    /// (k cos β, k sin β) (rad/m)
    kx: Vec<f64>,
    ky: Vec<f64>,
    /// The frequency of each component's phase in time (rad/s): ω_j in the earth frame,
    /// the encounter frequency `ω_j − k_j U cos β_j` in a frame moving at U along +x.
    phase_omega: Vec<f64>,
    /// The speed (m/s) along +x of the frame the field is seen from; 0 for the earth.
    frame_speed: f64,
    water: Water,
    ramp: Option<Ramp>,
}

impl WaveField {
    /// A field of `components` in water `water`, deep water (`k = ω²/g`), no ramp.
    pub fn new(components: Vec<WaveComponent>, water: Water) -> Self {
        let k: Vec<f64> = components
            .iter()
            .map(|c| c.omega * c.omega / water.g_m_s2)
            .collect();
        let kx = components
            .iter()
            .zip(&k)
            .map(|(c, k)| k * c.heading_rad.cos())
            .collect();
        let ky = components
            .iter()
            .zip(&k)
            .map(|(c, k)| k * c.heading_rad.sin())
            .collect();
        let phase_omega = components.iter().map(|c| c.omega).collect();
        Self {
            components,
            k,
            kx,
            ky,
            phase_omega,
            frame_speed: 0.0,
            water,
            ramp: None,
        }
    }

    /// The same waves seen from a frame moving at `speed_m_s` along +x whose origin is
    /// the earth's at t = 0 (the ship's mean position at forward speed): a point `x` of
    /// that frame is the earth point `x + U t`, so each component's phase turns at its
    /// encounter frequency `ω_j − k_j U cos β_j` while its amplitude, wavenumber and
    /// direction stay those of the earth (the Doppler shift, and nothing else).
    pub fn seen_moving_at(mut self, speed_m_s: f64) -> Self {
        self.frame_speed = speed_m_s;
        self.phase_omega = self
            .components
            .iter()
            .zip(&self.kx)
            .map(|(c, kx)| c.omega - kx * speed_m_s)
            .collect();
        self
    }

    /// The speed (m/s) of the frame the field is seen from ([`WaveField::seen_moving_at`]).
    pub fn frame_speed_m_s(&self) -> f64 {
        self.frame_speed
    }

    /// The frequency (rad/s) at which each component's phase turns in this frame: ω_j,
    /// or the encounter frequency in a moving frame.
    pub fn phase_omegas(&self) -> &[f64] {
        &self.phase_omega
    }

    /// The same field started with `ramp`.
    pub fn with_ramp(mut self, ramp: Ramp) -> Self {
        self.ramp = Some(ramp);
        self
    }

    /// The components.
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// Wavenumbers k_j = ω_j²/g (rad/m).
    pub fn wavenumbers(&self) -> &[f64] {
        &self.k
    }

    /// The water.
    pub fn water(&self) -> Water {
        self.water
    }

    /// Ramp factor at `t_s` (1 without a ramp).
    pub fn ramp_factor(&self, t_s: f64) -> f64 {
        self.ramp.map_or(1.0, |r| r.factor(t_s))
    }

    fn phase(&self, j: usize, x: f64, y: f64, t: f64) -> f64 {
        let c = &self.components[j];
        self.kx[j] * x + self.ky[j] * y - self.phase_omega[j] * t + c.phase_rad
    }

    /// Σ a_j e^{k_j min(z,0)} cos θ_j · r(t) (m): the pressure head of the linear wave.
    fn head(&self, x: f64, y: f64, z: f64, t: f64) -> f64 {
        let z = z.min(0.0);
        let mut s = 0.0;
        for j in 0..self.components.len() {
            s += self.components[j].amplitude_m
                * (self.k[j] * z).exp()
                * self.phase(j, x, y, t).cos();
        }
        s * self.ramp_factor(t)
    }

    /// Elevation η (m) at horizontal earth-frame points `points` (m) at time `t_s` (s).
    pub fn elevation(&self, points: &[Point2<f64>], t_s: f64) -> Vec<f64> {
        points
            .iter()
            .map(|p| self.head(p.x, p.y, 0.0, t_s))
            .collect()
    }

    /// Dynamic (linear incident) pressure p_d (Pa) at earth-frame points (m), time `t_s`
    /// (s); points above z = 0 get the value at z = 0 (ρ g η).
    pub fn dynamic_pressure_at(&self, points_earth: &[Point3<f64>], t_s: f64) -> Vec<f64> {
        let rg = self.water.rho_kg_m3 * self.water.g_m_s2;
        points_earth
            .iter()
            .map(|p| rg * self.head(p.x, p.y, p.z, t_s))
            .collect()
    }

    /// Total incident pressure p (Pa, gauge, hydrostatic part included, 0 where dry) at
    /// earth-frame points (m), time `t_s` (s); see the module docs.
    pub fn pressure_at(&self, points_earth: &[Point3<f64>], t_s: f64) -> Vec<f64> {
        let rg = self.water.rho_kg_m3 * self.water.g_m_s2;
        points_earth
            .iter()
            .map(|p| total_pressure(rg, self.head(p.x, p.y, p.z, t_s), p.z))
            .collect()
    }

    /// Airy velocity and acceleration at earth-frame points (m), time `t_s` (s).
    pub fn kinematics_at(&self, points_earth: &[Point3<f64>], t_s: f64) -> Vec<Kinematics> {
        let r = self.ramp_factor(t_s);
        points_earth
            .iter()
            .map(|p| {
                let z = p.z.min(0.0);
                let mut v = Vector3::zeros();
                let mut a = Vector3::zeros();
                for (j, c) in self.components.iter().enumerate() {
                    let e = c.amplitude_m * (self.k[j] * z).exp();
                    let (s, co) = self.phase(j, p.x, p.y, t_s).sin_cos();
                    let (cb, sb) = (c.heading_rad.cos(), c.heading_rad.sin());
                    let w = c.omega;
                    v += Vector3::new(w * e * co * cb, w * e * co * sb, w * e * s);
                    a += Vector3::new(w * w * e * s * cb, w * w * e * s * sb, -w * w * e * co);
                }
                Kinematics {
                    velocity_m_s: v * r,
                    acceleration_m_s2: a * r,
                }
            })
            .collect()
    }
}

/// Total pressure from the linear head `h` (m) at height `z` (m): `ρg(h − z)` below or
/// above z = 0 (above, h = η), clipped at 0 where dry.
#[inline]
fn total_pressure(rho_g: f64, head: f64, z: f64) -> f64 {
    (rho_g * (head - z)).max(0.0)
}

/// Parameters of a [`WaveStepper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperParams {
    /// Renormalise the phasors to |T_j| = 1 every this many steps (≥ 1). Default 64.
    pub renormalise_every: usize,
    /// Recompute the phasors exactly from the time every this many steps; `None` keeps the
    /// pure recurrence. Default `Some(4096)`.
    pub resync_every: Option<usize>,
}

impl Default for StepperParams {
    fn default() -> Self {
        Self {
            renormalise_every: 64,
            resync_every: Some(4096),
        }
    }
}

/// Evaluates a [`WaveField`] at points fixed in the earth frame, at `t0 + n Δt`, by phase
/// recurrences (module docs).
#[derive(Debug, Clone)]
pub struct WaveStepper {
    field: WaveField,
    n_points: usize,
    n_comp: usize,
    z: Vec<f64>,
    /// S_ij, point-major: [i * n_comp + j]
    s_re: Vec<f64>,
    s_im: Vec<f64>,
    /// T_j
    t_re: Vec<f64>,
    t_im: Vec<f64>,
    /// e^{−iω_j Δt}
    r_re: Vec<f64>,
    r_im: Vec<f64>,
    /// horizontal shift of all points applied with `shift_points` (m)
    shift: (f64, f64),
    t0: f64,
    dt: f64,
    step: u64,
    params: StepperParams,
}

impl WaveStepper {
    /// A stepper for `field` at the earth-frame points `points_earth` (m), starting at
    /// `t0_s` (s) with step `dt_s` (s).
    pub fn new(
        field: WaveField,
        points_earth: &[Point3<f64>],
        t0_s: f64,
        dt_s: f64,
        params: StepperParams,
    ) -> Self {
        let nc = field.components.len();
        let np = points_earth.len();
        let mut s_re = vec![0.0; np * nc];
        let mut s_im = vec![0.0; np * nc];
        for (i, p) in points_earth.iter().enumerate() {
            let z = p.z.min(0.0);
            for j in 0..nc {
                let c = &field.components[j];
                let mag = c.amplitude_m * (field.k[j] * z).exp();
                let (s, co) = (field.kx[j] * p.x + field.ky[j] * p.y + c.phase_rad).sin_cos();
                s_re[i * nc + j] = mag * co;
                s_im[i * nc + j] = mag * s;
            }
        }
        let (r_re, r_im) = field
            .phase_omega
            .iter()
            .map(|w| {
                let (s, co) = (-w * dt_s).sin_cos();
                (co, s)
            })
            .unzip();
        let mut st = Self {
            n_points: np,
            n_comp: nc,
            z: points_earth.iter().map(|p| p.z).collect(),
            s_re,
            s_im,
            t_re: vec![0.0; nc],
            t_im: vec![0.0; nc],
            r_re,
            r_im,
            shift: (0.0, 0.0),
            t0: t0_s,
            dt: dt_s,
            step: 0,
            params: StepperParams {
                renormalise_every: params.renormalise_every.max(1),
                ..params
            },
            field,
        };
        st.resync();
        st
    }

    /// The current time `t0 + n Δt` (s).
    pub fn time_s(&self) -> f64 {
        self.t0 + self.step as f64 * self.dt
    }

    /// Number of steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The field.
    pub fn field(&self) -> &WaveField {
        &self.field
    }

    /// Sets T_j exactly from the current time and shift.
    fn resync(&mut self) {
        let t = self.time_s();
        for j in 0..self.n_comp {
            let ph = -self.field.phase_omega[j] * t
                + self.field.kx[j] * self.shift.0
                + self.field.ky[j] * self.shift.1;
            let (s, co) = ph.sin_cos();
            self.t_re[j] = co;
            self.t_im[j] = s;
        }
    }

    /// Moves every point by `(dx_m, dy_m)` horizontally (earth frame, m): exact, and costs
    /// one complex product per component (a translation is a phase per component).
    pub fn shift_points(&mut self, dx_m: f64, dy_m: f64) {
        self.shift.0 += dx_m;
        self.shift.1 += dy_m;
        for j in 0..self.n_comp {
            let (s, co) = (self.field.kx[j] * dx_m + self.field.ky[j] * dy_m).sin_cos();
            let (a, b) = (self.t_re[j], self.t_im[j]);
            self.t_re[j] = a * co - b * s;
            self.t_im[j] = a * s + b * co;
        }
    }

    /// Advances the time by one step Δt.
    pub fn advance(&mut self) {
        self.step += 1;
        if let Some(m) = self.params.resync_every
            && self.step.is_multiple_of(m as u64)
        {
            self.resync();
            return;
        }
        for j in 0..self.n_comp {
            let (a, b) = (self.t_re[j], self.t_im[j]);
            let (c, d) = (self.r_re[j], self.r_im[j]);
            self.t_re[j] = a * c - b * d;
            self.t_im[j] = a * d + b * c;
        }
        if self
            .step
            .is_multiple_of(self.params.renormalise_every as u64)
        {
            for j in 0..self.n_comp {
                // one Newton step of 1/|T|: |T|² = 1 + ε, factor (3 − |T|²)/2
                let m2 = self.t_re[j] * self.t_re[j] + self.t_im[j] * self.t_im[j];
                let f = 0.5 * (3.0 - m2);
                self.t_re[j] *= f;
                self.t_im[j] *= f;
            }
        }
    }

    /// The linear head `r Σ a_j e^{k_j min(z,0)} cos θ_j` (m) at every point, into `out`;
    /// for points with z ≥ 0 this is the elevation η(x, y, t).
    pub fn heads_m(&self, out: &mut [f64]) {
        assert_eq!(out.len(), self.n_points, "one output per point");
        let r = self.field.ramp_factor(self.time_s());
        let nc = self.n_comp;
        for (i, o) in out.iter_mut().enumerate() {
            let sr = &self.s_re[i * nc..(i + 1) * nc];
            let si = &self.s_im[i * nc..(i + 1) * nc];
            let mut acc = [0.0f64; 4];
            let chunks = nc / 4;
            for c in 0..chunks {
                for l in 0..4 {
                    let j = 4 * c + l;
                    acc[l] += sr[j] * self.t_re[j] - si[j] * self.t_im[j];
                }
            }
            let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            for j in 4 * chunks..nc {
                s += sr[j] * self.t_re[j] - si[j] * self.t_im[j];
            }
            *o = r * s;
        }
    }

    /// Total incident pressure (Pa, hydrostatic included, 0 where dry) at every point, into
    /// `out`; the same formula as [`WaveField::pressure_at`].
    pub fn pressures_pa(&self, out: &mut [f64]) {
        self.heads_m(out);
        let rg = self.field.water.rho_kg_m3 * self.field.water.g_m_s2;
        for (o, &z) in out.iter_mut().zip(&self.z) {
            *o = total_pressure(rg, *o, z);
        }
    }
}

/// Deep-water wavelength λ = 2π g / ω² (m) of angular frequency `omega` (rad/s).
pub fn wavelength_m(omega: f64, g_m_s2: f64) -> f64 {
    2.0 * PI * g_m_s2 / (omega * omega)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::spectrum::Spectrum;
    use crate::waves::train::{DiscretisationParams, irregular, regular};

    fn sea() -> WaveField {
        let s = Spectrum::jonswap(8.0, 11.0, 3.3).unwrap();
        let t = irregular(&s, 150f64.to_radians(), &DiscretisationParams::default()).unwrap();
        WaveField::new(t.components, Water::default())
    }

    #[test]
    fn recurrence_equals_direct_evaluation_after_1e5_steps() {
        let f = sea();
        let pts = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(55.0, -7.0, -3.0),
            Point3::new(-80.0, 12.0, -12.0),
        ];
        let params = StepperParams {
            renormalise_every: 64,
            resync_every: None,
        };
        let dt = 0.05;
        let mut st = WaveStepper::new(f.clone(), &pts, 3.0, dt, params);
        for _ in 0..100_000 {
            st.advance();
        }
        let t = st.time_s();
        assert!((t - (3.0 + 100_000.0 * dt)).abs() < 1e-9);
        let mut h = vec![0.0; 3];
        st.heads_m(&mut h);
        let rg = 1025.0 * 9.81;
        let direct = f.dynamic_pressure_at(&pts, t);
        for i in 0..3 {
            assert!(
                (h[i] - direct[i] / rg).abs() < 1e-10,
                "{} vs {}",
                h[i],
                direct[i] / rg
            );
        }
    }

    #[test]
    fn long_record_has_zero_mean_and_variance_m0() {
        // 3 h at dt = 0.5 s at one point; the discretised band's variance Σa²/2 is the
        // record's variance up to cross terms of order m0/(T Δω) ≈ 1e-3 and the PM tail
        // above 3.5 ωp (0.8 %) against Hs²/16. Tolerance 3 %.
        let s = Spectrum::jonswap(8.0, 11.0, 3.3).unwrap();
        let t = irregular(&s, PI, &DiscretisationParams::default()).unwrap();
        let f = WaveField::new(t.components, Water::default());
        let mut st = WaveStepper::new(
            f,
            &[Point3::new(10.0, 0.0, 0.0)],
            0.0,
            0.5,
            StepperParams::default(),
        );
        let n = 21_600;
        let (mut s1, mut s2) = (0.0, 0.0);
        let mut h = [0.0];
        for _ in 0..n {
            st.heads_m(&mut h);
            s1 += h[0];
            s2 += h[0] * h[0];
            st.advance();
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        let m0 = s.moment(0);
        assert!(mean.abs() < 0.02 * m0.sqrt(), "mean {mean}");
        assert!((var / m0 - 1.0).abs() < 0.03, "variance {var} vs m0 {m0}");
    }

    #[test]
    fn regular_wave_obeys_the_deep_water_dispersion_relation() {
        let period = 9.0;
        let t = regular(2.0, period, 0.3, 0.4).unwrap();
        let f = WaveField::new(t.components, Water::default());
        // λ = g T²/2π and c = g T/2π (deep water): the crest moves by c·dt along β
        let lam = 9.81 * period * period / (2.0 * PI);
        let c = 9.81 * period / (2.0 * PI);
        let (cb, sb) = (0.3f64.cos(), 0.3f64.sin());
        let p0 = Point2::new(3.0, -2.0);
        let e0 = f.elevation(&[p0], 1.7)[0];
        let p1 = Point2::new(p0.x + lam * cb, p0.y + lam * sb);
        assert!((f.elevation(&[p1], 1.7)[0] - e0).abs() < 1e-9);
        let dt = 2.3;
        let p2 = Point2::new(p0.x + c * dt * cb, p0.y + c * dt * sb);
        assert!((f.elevation(&[p2], 1.7 + dt)[0] - e0).abs() < 1e-9);
        // half a wavelength later the sign flips; crests parallel to the heading normal
        let p3 = Point2::new(p0.x + 0.5 * lam * cb, p0.y + 0.5 * lam * sb);
        assert!((f.elevation(&[p3], 1.7)[0] + e0).abs() < 1e-9);
        let p4 = Point2::new(p0.x - 40.0 * sb, p0.y + 40.0 * cb);
        assert!((f.elevation(&[p4], 1.7)[0] - e0).abs() < 1e-9);
        assert!((wavelength_m(2.0 * PI / period, 9.81) - lam).abs() < 1e-9);
        // amplitude H/2
        let ts: Vec<f64> = (0..900).map(|i| i as f64 * 0.01).collect();
        let max = ts
            .iter()
            .map(|&t| f.elevation(&[p0], t)[0])
            .fold(f64::MIN, f64::max);
        assert!((max - 1.0).abs() < 1e-3);
    }

    #[test]
    fn pressure_at_calm_water_level_is_rho_g_eta() {
        let f = sea();
        let pts2: Vec<Point2<f64>> = (0..20).map(|i| Point2::new(i as f64 * 7.3, 2.0)).collect();
        let pts3: Vec<Point3<f64>> = pts2.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect();
        let eta = f.elevation(&pts2, 12.0);
        let pd = f.dynamic_pressure_at(&pts3, 12.0);
        let p = f.pressure_at(&pts3, 12.0);
        let rg = 1025.0 * 9.81;
        for i in 0..20 {
            assert!((pd[i] - rg * eta[i]).abs() < 1e-9 * rg);
            assert!((p[i] - (rg * eta[i]).max(0.0)).abs() < 1e-9 * rg);
        }
    }

    #[test]
    fn pressure_branches_regular_wave() {
        // a = 1 m, crest at x = 0, t = 0: below, e^{kz} decay plus hydrostatics; between
        // z = 0 and the crest, ρg(η − z); above the crest, 0; in the trough dry above η.
        let t = regular(2.0, 8.0, 0.0, 0.0).unwrap();
        let f = WaveField::new(t.components, Water::default());
        let k = (2.0 * PI / 8.0f64).powi(2) / 9.81;
        let rg = 1025.0 * 9.81;
        let p = f.pressure_at(
            &[
                Point3::new(0.0, 0.0, -5.0),
                Point3::new(0.0, 0.0, 0.4),
                Point3::new(0.0, 0.0, 1.2),
            ],
            0.0,
        );
        assert!((p[0] - rg * ((-5.0 * k).exp() + 5.0)).abs() < 1e-9 * rg);
        assert!((p[1] - rg * 0.6).abs() < 1e-9 * rg);
        assert_eq!(p[2], 0.0);
        let lam = 2.0 * PI / k;
        let trough = f.pressure_at(&[Point3::new(lam / 2.0, 0.0, -0.5)], 0.0)[0];
        assert_eq!(trough, 0.0);
    }

    #[test]
    fn stepper_pressure_matches_direct_total_pressure_and_shift() {
        let f = sea().with_ramp(Ramp { duration_s: 10.0 });
        let pts: Vec<Point3<f64>> = (0..30)
            .map(|i| Point3::new(i as f64 * 4.0 - 60.0, (i % 5) as f64, -(i % 7) as f64 + 1.5))
            .collect();
        let mut st = WaveStepper::new(f.clone(), &pts, 0.0, 0.1, StepperParams::default());
        let mut out = vec![0.0; pts.len()];
        for _ in 0..77 {
            st.advance();
        }
        st.pressures_pa(&mut out);
        let direct = f.pressure_at(&pts, st.time_s());
        for i in 0..pts.len() {
            assert!(
                (out[i] - direct[i]).abs() < 1e-8,
                "{i}: {} vs {}",
                out[i],
                direct[i]
            );
        }
        st.shift_points(3.5, -1.25);
        st.pressures_pa(&mut out);
        let moved: Vec<Point3<f64>> = pts
            .iter()
            .map(|p| p + Vector3::new(3.5, -1.25, 0.0))
            .collect();
        let direct = f.pressure_at(&moved, st.time_s());
        for i in 0..pts.len() {
            assert!((out[i] - direct[i]).abs() < 1e-8);
        }
    }

    #[test]
    fn airy_kinematics_are_derivatives_of_the_potential() {
        // independent check by finite differences of the elevation-consistent potential
        // φ = Σ (g a/ω) e^{kz} sin θ: u = ∂φ/∂x, w = ∂φ/∂z, accelerations = ∂/∂t of those.
        let f = sea();
        let g = 9.81;
        let phi = |x: f64, y: f64, z: f64, t: f64| {
            let mut s = 0.0;
            for (j, c) in f.components().iter().enumerate() {
                let k = f.wavenumbers()[j];
                let th = k * (x * c.heading_rad.cos() + y * c.heading_rad.sin()) - c.omega * t
                    + c.phase_rad;
                s += g * c.amplitude_m / c.omega * (k * z).exp() * th.sin();
            }
            s
        };
        let (x, y, z, t) = (5.0, -3.0, -4.0, 20.0);
        let h = 1e-4;
        let kin = f.kinematics_at(&[Point3::new(x, y, z)], t)[0];
        let u = (phi(x + h, y, z, t) - phi(x - h, y, z, t)) / (2.0 * h);
        let v = (phi(x, y + h, z, t) - phi(x, y - h, z, t)) / (2.0 * h);
        let w = (phi(x, y, z + h, t) - phi(x, y, z - h, t)) / (2.0 * h);
        let vel = kin.velocity_m_s;
        assert!((vel - Vector3::new(u, v, w)).norm() < 1e-6 * vel.norm().max(1.0));
        let k2 = f.kinematics_at(&[Point3::new(x, y, z)], t + h)[0];
        let k1 = f.kinematics_at(&[Point3::new(x, y, z)], t - h)[0];
        let acc = (k2.velocity_m_s - k1.velocity_m_s) / (2.0 * h);
        assert!((kin.acceleration_m_s2 - acc).norm() < 1e-6 * acc.norm().max(1.0));
        // and −(1/g) ∂φ/∂t at z = 0 is the elevation (the sign convention of η)
        let eta = f.elevation(&[Point2::new(x, y)], t)[0];
        let dphidt = (phi(x, y, 0.0, t + h) - phi(x, y, 0.0, t - h)) / (2.0 * h);
        assert!((eta + dphidt / g).abs() < 1e-6);
    }
}
