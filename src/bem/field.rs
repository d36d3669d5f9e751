//! Potential and pressure at any point of the fluid from the source strengths of a solve
//! (e.g. the Gauss points of the FEM hull, DESIGN.md §5).
//!
//! `φ(x) = Σ_b σ_b ∫_b G(x, ξ) dS` with the same Green function and the same integration
//! as the assembly (exact Rankine integrals near a panel, one-point wave term with the
//! free-surface logarithm integrated near the free surface). A point on a panel gets the
//! value on the panel (the single-layer potential is continuous). Pressures, positive in
//! compression, `exp(−iωt)` amplitudes:
//!
//! - radiation, per unit velocity of mode `i`: `p = iωρ φ_i` (Pa per m/s or per rad/s);
//! - diffraction, per unit wave amplitude: `p = iωρ φ_d` (Pa/m);
//! - incident wave: `p₀ = ρ g e^{kz} e^{ik(x cos β + y sin β)}` (Pa/m);
//!   the total wave pressure is `p₀ + p_d`.

use nalgebra::Point3;
use rayon::prelude::*;
use std::f64::consts::PI;

use crate::bem::green::rankine::{rankine_panel, rankine_panel_image};
use crate::bem::green::wave_deep::wave_deep;
use crate::bem::kernel::{C64, DeepWater, WaveGreen, surface_log_at, surface_log_integral};
use crate::bem::solve::SourceStrengths;

/// Potentials at some points for one frequency: `radiation[mode][point]` (m²/s per m/s),
/// `diffraction[heading][point]` (m²/s per m of wave amplitude).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPotentials {
    /// Radiation potentials per unit velocity of each mode.
    pub radiation: [Vec<C64>; 6],
    /// Diffraction potentials per unit wave amplitude for each heading.
    pub diffraction: Vec<Vec<C64>>,
}

/// Pressures at some points for one frequency, same layout as [`FieldPotentials`] (Pa
/// per unit velocity, Pa per unit wave amplitude), plus the incident-wave pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldPressures {
    /// `iωρ φ_i` per mode.
    pub radiation: [Vec<C64>; 6],
    /// `iωρ φ_d` per heading.
    pub diffraction: Vec<Vec<C64>>,
    /// `p₀` per heading.
    pub incident: Vec<Vec<C64>>,
}

impl SourceStrengths {
    /// The integral `∫_b G(x, ξ) dS` for every source panel `b` at the point `x` (earth
    /// frame, m, at or below z = 0) for wavenumber `k` (1/m; 0 for the ω → 0 limit).
    pub fn influence_row(&self, x: Point3<f64>, k: f64) -> Vec<C64> {
        let green = DeepWater {
            k,
            surface_log: self.surface_log,
        };
        let log = if k > 0.0 { green.surface_log() } else { None };
        self.panels
            .iter()
            .map(|p| {
                let r = rankine_panel(p, x).potential + rankine_panel_image(p, x).potential;
                let mut s = C64::new(r, 0.0);
                if k > 0.0 {
                    let (g, _) = green.eval(x, p.centroid);
                    s += g * p.area;
                    if let Some((c, kk)) = log {
                        let img = Point3::new(p.centroid.x, p.centroid.y, -p.centroid.z);
                        let lim = 7.0 * p.radius;
                        if (x - img).norm_squared() < lim * lim {
                            let (v, _) = surface_log_integral(p, x, c, kk);
                            s += v - surface_log_at(x, p.centroid, c, kk).0 * p.area;
                        }
                    }
                }
                -s / (4.0 * PI)
            })
            .collect()
    }

    /// Radiation and diffraction potentials at `points` for frequency index `iw`
    /// (in parallel, in the current rayon pool). At speed each set of sources is taken
    /// with the Green function of its own frequency (the radiation's
    /// `radiation_wavenumber[iw]`, each pair's `diffraction_wavenumber[iw][b]`, the
    /// conjugate problem's potential conjugated back); the potentials only, without
    /// their x-derivatives ([`SourceStrengths::point_potentials`] has those).
    pub fn field_potentials(&self, iw: usize, points: &[Point3<f64>]) -> FieldPotentials {
        let k = self.radiation_wavenumber[iw];
        let nb = self.diffraction[iw].len();
        let rows: Vec<([C64; 6], Vec<C64>)> = points
            .par_iter()
            .map(|&x| {
                let row = self.influence_row(x, k);
                let rad = std::array::from_fn(|m| dot(&row, &self.radiation[iw][m]));
                let dif = (0..nb)
                    .map(|b| {
                        let kp = self.diffraction_wavenumber[iw][b];
                        let v = if kp == k {
                            dot(&row, &self.diffraction[iw][b])
                        } else {
                            dot(&self.influence_row(x, kp), &self.diffraction[iw][b])
                        };
                        if self.encounter_omega[iw][b] < 0.0 {
                            v.conj()
                        } else {
                            v
                        }
                    })
                    .collect();
                (rad, dif)
            })
            .collect();
        FieldPotentials {
            radiation: std::array::from_fn(|m| rows.iter().map(|r| r.0[m]).collect()),
            diffraction: (0..nb)
                .map(|b| rows.iter().map(|r| r.1[b]).collect())
                .collect(),
        }
    }

    /// Pressures at `points` for frequency index `iw`, headings `headings_deg` (the
    /// headings of the solve, in order), density `rho` (kg/m³) and gravity `g` (m/s²).
    /// The zero-speed pressures `iωρφ`: at speed the pressure also has `U ∂φ/∂x`
    /// ([`SourceStrengths::point_potentials`], [`crate::transfer`]).
    pub fn field_pressure(
        &self,
        iw: usize,
        points: &[Point3<f64>],
        headings_deg: &[f64],
        rho: f64,
        g: f64,
    ) -> FieldPressures {
        let omega = self.omega[iw];
        let k = self.wavenumber[iw];
        let phi = self.field_potentials(iw, points);
        let f = C64::new(0.0, omega * rho);
        FieldPressures {
            radiation: phi
                .radiation
                .map(|v| v.into_iter().map(|p| f * p).collect()),
            diffraction: phi
                .diffraction
                .into_iter()
                .map(|v| v.into_iter().map(|p| f * p).collect())
                .collect(),
            incident: headings_deg
                .iter()
                .map(|b| {
                    let (c, s) = (b.to_radians().cos(), b.to_radians().sin());
                    points
                        .iter()
                        .map(|x| {
                            C64::from_polar(rho * g * (k * x.z).exp(), k * (x.x * c + x.y * s))
                        })
                        .collect()
                })
                .collect(),
        }
    }
}

fn dot(a: &[C64], b: &[C64]) -> C64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Potentials at one point for every frequency of a solve and for ω = ∞
/// ([`SourceStrengths::point_potentials`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PointPotentials {
    /// `radiation[w][mode]`: radiation potential per unit velocity of the mode (m²/s per
    /// m/s or per rad/s).
    pub radiation: Vec<[C64; 6]>,
    /// `diffraction[w][heading]`: diffraction potential per unit wave amplitude (m²/s per
    /// m).
    pub diffraction: Vec<Vec<C64>>,
    /// Radiation potential at ω = ∞ per unit velocity `[mode]` (real, m²/s per m/s).
    pub radiation_inf: [f64; 6],
    /// At forward speed ([`SourceStrengths::speed_m_s`] > 0; empty otherwise): `∂/∂x` of
    /// the radiation potentials `[w][mode]` (m/s per m/s), for the pressure's `U ∂φ/∂x`.
    pub radiation_dx: Vec<[C64; 6]>,
    /// At forward speed: `∂/∂x` of the diffraction potentials `[w][heading]` (1/s per m).
    pub diffraction_dx: Vec<Vec<C64>>,
    /// At forward speed: `∂/∂x` of the ω = ∞ radiation potentials `[mode]`.
    pub radiation_inf_dx: [f64; 6],
}

impl SourceStrengths {
    /// Every potential of the solve at the point `x` (earth frame, m, at or below z = 0):
    /// all frequencies, all modes and headings, and the ω = ∞ radiation potentials.
    ///
    /// The same Green function and integration as [`SourceStrengths::influence_row`]
    /// (exact Rankine integrals near a panel, multipole far away; one-point wave term with
    /// the free-surface logarithm integrated near the free surface when the solve did),
    /// but the ω-independent Rankine integrals `∫ 1/r` and `∫ 1/r₁` are computed once
    /// for all frequencies and for the ω = ∞ problem (`G = −(1/4π)(1/r − 1/r₁)`), which
    /// makes this the routine for many points and many frequencies (the FEM Gauss points,
    /// [`crate::transfer`]). Serial: callers parallelise over points.
    pub fn point_potentials(&self, x: Point3<f64>) -> PointPotentials {
        let n = self.panels.len();
        let speed = self.speed_m_s > 0.0;
        let mut direct = Vec::with_capacity(n);
        let mut image = Vec::with_capacity(n);
        // at speed, ∂/∂x of the Rankine integrals and of the near panels' log brackets
        let mut direct_dx = Vec::with_capacity(if speed { n } else { 0 });
        let mut image_dx = Vec::with_capacity(if speed { n } else { 0 });
        // the free-surface logarithm `c ln(k d)` with `c = −2k`: its integral over a near
        // panel minus its one-point value is `c (∫ ln d dS − A ln d_c)` (the `ln k` parts
        // cancel, the quadrature's weights summing to the area), so the bracket is
        // computed once for all frequencies: (panel, bracket, its x-derivative) for the
        // near panels
        let mut near_log: Vec<(usize, f64, f64)> = Vec::new();
        for (b, p) in self.panels.iter().enumerate() {
            let d = rankine_panel(p, x);
            let i = rankine_panel_image(p, x);
            direct.push(d.potential);
            image.push(i.potential);
            if speed {
                direct_dx.push(d.gradient.x);
                image_dx.push(i.gradient.x);
            }
            if self.surface_log {
                let img = Point3::new(p.centroid.x, p.centroid.y, -p.centroid.z);
                let lim = 7.0 * p.radius;
                if (x - img).norm_squared() < lim * lim {
                    let (v, gv) = surface_log_integral(p, x, 1.0, 1.0);
                    let (v1, g1) = surface_log_at(x, p.centroid, 1.0, 1.0);
                    near_log.push((b, v - v1 * p.area, gv.x - g1.x * p.area));
                }
            }
        }
        let c = -1.0 / (4.0 * PI);
        let mut radiation_inf = [0.0; 6];
        let mut radiation_inf_dx = [0.0; 6];
        for m in 0..6 {
            let s = &self.radiation_inf[m];
            radiation_inf[m] = c
                * (0..n.min(s.len()))
                    .map(|b| (direct[b] - image[b]) * s[b])
                    .sum::<f64>();
            if speed {
                radiation_inf_dx[m] = c
                    * (0..n.min(s.len()))
                        .map(|b| (direct_dx[b] - image_dx[b]) * s[b])
                        .sum::<f64>();
            }
        }
        let nw = self.omega.len();
        // the influence row (and its x-derivative) of the Green function of wavenumber k
        let rows = |k: f64, row: &mut Vec<C64>, row_dx: &mut Vec<C64>| {
            let green = DeepWater {
                k,
                surface_log: self.surface_log,
            };
            for (b, p) in self.panels.iter().enumerate() {
                let mut s = C64::new(direct[b] + image[b], 0.0);
                let mut sx = C64::new(0.0, 0.0);
                if speed {
                    sx = C64::new(direct_dx[b] + image_dx[b], 0.0);
                }
                if k > 0.0 {
                    let dx = x.x - p.centroid.x;
                    let rh = dx.hypot(x.y - p.centroid.y);
                    let w = wave_deep(rh, x.z + p.centroid.z, k);
                    s += w.g * p.area;
                    if speed && rh > 0.0 {
                        sx += w.dg_dr * (dx / rh) * p.area;
                    }
                }
                row[b] = s * c;
                if speed {
                    row_dx[b] = sx * c;
                }
            }
            if k > 0.0
                && let Some((cl, _)) = green.surface_log()
            {
                for &(b, bracket, bracket_dx) in &near_log {
                    row[b] += C64::new(c * cl * bracket, 0.0);
                    if speed {
                        row_dx[b] += C64::new(c * cl * bracket_dx, 0.0);
                    }
                }
            }
        };
        let mut row = vec![C64::new(0.0, 0.0); n];
        let mut row_dx = vec![C64::new(0.0, 0.0); if speed { n } else { 0 }];
        let mut pair_row = vec![C64::new(0.0, 0.0); if speed { n } else { 0 }];
        let mut pair_row_dx = vec![C64::new(0.0, 0.0); if speed { n } else { 0 }];
        let mut radiation = Vec::with_capacity(nw);
        let mut diffraction = Vec::with_capacity(nw);
        let mut radiation_dx = Vec::with_capacity(if speed { nw } else { 0 });
        let mut diffraction_dx = Vec::with_capacity(if speed { nw } else { 0 });
        for iw in 0..nw {
            let k = self.radiation_wavenumber[iw];
            rows(k, &mut row, &mut row_dx);
            radiation.push(std::array::from_fn(|m| dot(&row, &self.radiation[iw][m])));
            if !speed {
                diffraction.push(
                    self.diffraction[iw]
                        .iter()
                        .map(|src| dot(&row, src))
                        .collect(),
                );
                continue;
            }
            radiation_dx.push(std::array::from_fn(|m| {
                dot(&row_dx, &self.radiation[iw][m])
            }));
            // each pair's sources belong to the Green function of its |ω_e|; the
            // conjugate problem's (ω_e < 0) give the conjugate of the physical potential
            let mut d = Vec::with_capacity(self.diffraction[iw].len());
            let mut dd = Vec::with_capacity(self.diffraction[iw].len());
            for (ib, src) in self.diffraction[iw].iter().enumerate() {
                let kp = self.diffraction_wavenumber[iw][ib];
                let (r, rx) = if kp == k {
                    (&row, &row_dx)
                } else {
                    rows(kp, &mut pair_row, &mut pair_row_dx);
                    (&pair_row, &pair_row_dx)
                };
                let (mut v, mut vx) = (dot(r, src), dot(rx, src));
                if self.encounter_omega[iw][ib] < 0.0 {
                    v = v.conj();
                    vx = vx.conj();
                }
                d.push(v);
                dd.push(vx);
            }
            diffraction.push(d);
            diffraction_dx.push(dd);
        }
        PointPotentials {
            radiation,
            diffraction,
            radiation_inf,
            radiation_dx,
            diffraction_dx,
            radiation_inf_dx,
        }
    }
}
