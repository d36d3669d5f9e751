//! Synthetic but physically consistent linear hydrodynamics of a box-like ship for the
//! time-domain tests and benchmark (`mod td_synthetic;`).
//!
//! - Radiation: per diagonal mode a rational memory `K(s) = r s / (s² + 2ζω_K s + ω_K²)`
//!   (stable, passive, zero at s = 0), so `B(ω) = Re K(iω)` and
//!   `A(ω) = A∞ + Im K(iω)/ω` exactly, and the frequency-domain RAO is computable
//!   independently of the time domain.
//! - Froude–Krylov: the linear incident pressure `ρ g e^{−kT}` on a rectangular
//!   waterplane of length L and beam B under the CG (strip-like), heave force and pitch
//!   moment `M_y = −∫ s F_z(s) ds`; diffraction = 0.2 e^{iπ/3} × Froude–Krylov.
//! - Phases referred to the earth origin (the CG's earth x, y enter as a phase).
#![allow(dead_code)]

use nalgebra::{Complex, Matrix6, Point3};
use seaload::timedomain::LinearHydro;

/// A rational memory mode (r, ω_K, ζ).
#[derive(Debug, Clone, Copy)]
pub struct Mode {
    pub r: f64,
    pub wk: f64,
    pub zeta: f64,
}

impl Mode {
    pub fn k(&self, w: f64) -> Complex<f64> {
        let s = Complex::new(0.0, w);
        s * self.r / (s * s + s * (2.0 * self.zeta * self.wk) + self.wk * self.wk)
    }
}

pub struct Box6 {
    pub length_m: f64,
    pub beam_m: f64,
    pub draft_m: f64,
    pub rho: f64,
    pub g: f64,
    /// A∞ diagonal.
    pub a_inf: [f64; 6],
    /// Memory mode per dof (None: no radiation damping).
    pub modes: [Option<Mode>; 6],
}

/// Frequencies 0.05 … 6 rad/s.
pub fn grid() -> Vec<f64> {
    (1..=120).map(|i| i as f64 * 0.05).collect()
}

impl Box6 {
    /// The box with A∞ and damping scaled from the mass matrix and stiffness: heave and
    /// pitch damping peaks `fraction` of critical, roll 2 % of critical.
    pub fn new(
        l: f64,
        b: f64,
        t: f64,
        mass: &Matrix6<f64>,
        c: &Matrix6<f64>,
        fraction: f64,
    ) -> Self {
        let a_inf = [
            0.05 * mass[(0, 0)],
            0.3 * mass[(1, 1)],
            0.8 * mass[(2, 2)],
            0.2 * mass[(3, 3)],
            0.8 * mass[(4, 4)],
            0.3 * mass[(5, 5)],
        ];
        let mode = |d: usize, frac: f64, wk: f64| {
            let crit = 2.0 * (c[(d, d)] * (mass[(d, d)] + a_inf[d])).sqrt();
            let zeta = 0.5;
            Some(Mode {
                r: frac * crit * 2.0 * zeta * wk,
                wk,
                zeta,
            })
        };
        Box6 {
            length_m: l,
            beam_m: b,
            draft_m: t,
            rho: 1025.0,
            g: 9.81,
            a_inf,
            modes: [
                None,
                None,
                mode(2, fraction, 1.2),
                mode(3, 0.02, 0.8),
                mode(4, fraction, 1.1),
                None,
            ],
        }
    }

    /// FK force per unit amplitude at the CG `cg_earth` for ω, β.
    pub fn froude_krylov(&self, cg_earth: &Point3<f64>, w: f64, beta: f64) -> [Complex<f64>; 6] {
        let k = w * w / self.g;
        let n = 400;
        let (l, b) = (self.length_m, self.beam_m);
        let ky = k * beta.sin();
        let width = if (ky * b / 2.0).abs() < 1e-12 {
            b
        } else {
            2.0 * (ky * b / 2.0).sin() / ky
        };
        let mut f3 = Complex::new(0.0, 0.0);
        let mut m5 = Complex::new(0.0, 0.0);
        for i in 0..n {
            let s = -l / 2.0 + (i as f64 + 0.5) * l / n as f64;
            let x = cg_earth.x + s;
            let ph = Complex::from_polar(1.0, k * (x * beta.cos() + cg_earth.y * beta.sin()));
            let df = ph * (self.rho * self.g * (-k * self.draft_m).exp() * width * l / n as f64);
            f3 += df;
            m5 -= df * s;
        }
        let z = Complex::new(0.0, 0.0);
        [z, z, f3, z, m5, z]
    }

    /// The LinearHydro for head-sea and any headings in `headings`.
    pub fn hydro(&self, cg_earth: &Point3<f64>, c: &Matrix6<f64>, headings: &[f64]) -> LinearHydro {
        let omega = grid();
        let mut am = Vec::new();
        let mut bm = Vec::new();
        let mut fk = Vec::new();
        let mut diff = Vec::new();
        let rot = Complex::from_polar(0.2, std::f64::consts::PI / 3.0);
        for &w in &omega {
            let mut a = Matrix6::zeros();
            let mut b = Matrix6::zeros();
            for d in 0..6 {
                a[(d, d)] = self.a_inf[d];
                if let Some(m) = self.modes[d] {
                    let kk = m.k(w);
                    a[(d, d)] += kk.im / w;
                    b[(d, d)] = kk.re;
                }
            }
            am.push(a);
            bm.push(b);
            let f: Vec<[Complex<f64>; 6]> = headings
                .iter()
                .map(|&h| self.froude_krylov(cg_earth, w, h))
                .collect();
            diff.push(f.iter().map(|x| x.map(|v| v * rot)).collect());
            fk.push(f);
        }
        LinearHydro {
            radiation_omega_rad_s: omega.clone(),
            omega_rad_s: omega,
            heading_rad: headings.to_vec(),
            added_mass: am,
            damping: bm,
            added_mass_inf: Matrix6::from_diagonal(&nalgebra::Vector6::from_column_slice(
                &self.a_inf,
            )),
            diffraction: diff,
            froude_krylov: fk,
            wavenumber_rad_m: grid().iter().map(|w| w * w / self.g).collect(),
            phase_reference_earth_m: [cg_earth.x, cg_earth.y],
            hydrostatic_stiffness: *c,
            speed: None,
        }
    }

    /// Exact A(ω), B(ω) of a diagonal mode.
    pub fn a_b(&self, d: usize, w: f64) -> (f64, f64) {
        match self.modes[d] {
            Some(m) => {
                let k = m.k(w);
                (self.a_inf[d] + k.im / w, k.re)
            }
            None => (self.a_inf[d], 0.0),
        }
    }
}
