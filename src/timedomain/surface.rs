//! Integration surfaces and the nonlinear Froude–Krylov and hydrostatic pressure on them.
//!
//! ## Surfaces
//!
//! An [`IntegrationSurface`] is a list of points with outward unit normals and area
//! weights, in **body coordinates**: relative to the CG, in the axes fixed to the ship
//! that are parallel to the earth axes in the balanced position (module docs of
//! [`super`]). It is made from the FEM outer shell's Gauss points ("struct",
//! [`IntegrationSurface::from_hull`]), from the triangles of a
//! [`TriSurface`] ("hydro", one centroid point per triangle,
//! [`IntegrationSurface::from_tri_surface`]), or from any panels
//! ([`IntegrationSurface::from_points`]).
//!
//! ## Pressure (DESIGN §5)
//!
//! At a point of the instantaneous surface (earth position `x = x_G + R r`, normal `R n`)
//! with the linear head `h = Σ a_j e^{k_j min(z,0)} cos θ_j` (m, ramp included):
//! `p = ρ g (h − z)` where positive, else 0 (dry). It is split into the hydrostatic part
//! `p_hs = −ρ g z` and the Froude–Krylov part `p_FK = ρ g h` on the wetted points (so
//! `p_hs + p_FK = p` there). Forces `F = −Σ p R n w`, moments about the CG
//! `M = −Σ p (R r) × (R n) w` (earth axes). A point is wet or dry as a whole: the
//! waterline is resolved to the size of the surface's elements.
//!
//! ## Fast head at moving points ([`HeadMethod::Taylor`])
//!
//! For a long-crested sea (all components at one heading β) the head depends on
//! `ξ = x cos β + y sin β` and z only: `h = Re Σ_j c_j e^{k_j (z + iξ)} e^{−iω_j t}` with
//! `c_j = a_j e^{iφ_j}`. A grid of **anchor nodes** `(ξ_m, z_n)` with spacing s covers
//! the surface at rest (ξ range plus a margin each side, z from the lowest point minus
//! the margin up to 0). At an evaluation time t, with a reference translation
//! `(ξ_ref, z_ref)` of the ship (its CG displacement when the sums are made; the grid
//! moves with it), the complex sums at every node
//!
//! ```text
//! P_node,n(t) = Σ_j k_jⁿ c_j e^{k_j ((z_n + z_ref) + i(ξ_m + ξ_ref))} e^{−iω_j t},   n = 0 … N
//! ```
//!
//! cost one complex product and N + 1 multiply-adds per node and component (the spatial
//! factor of the nodes is computed once; the translation and time enter as one phasor
//! per component), and the head at a point's actual position follows from the Taylor
//! series of the exponential about its nearest node,
//!
//! ```text
//! h ≈ Re Σ_{n=0}^{N} wⁿ P_node,n / n!,   w = (min(z, 0) − z_n − z_ref) + i (ξ − ξ_m − ξ_ref),
//! ```
//!
//! `|w| ≤ s/√2` inside the grid, so the error of a component is at most
//! `(k s/√2)^{N+1}/(N+1)!` of its amplitude: 2·10⁻⁴ for N = 3, s = 1.5 m and a 25 m wave
//! (k = 0.25 rad/m), whatever the ship's motion. Points outside the grid use its
//! nearest boundary node (larger |w|). The sums are made twice per RK4 step (at
//! `t_n + Δt/2` and `t_n + Δt`, the latter reused for the next step's first stage), in
//! parallel over nodes (rayon); the point loop is parallel too.
//! Short-crested seas use [`HeadMethod::Exact`] (a cosine and an exponential per point,
//! component and stage).

use nalgebra::{Complex, Point3, Rotation3, Unit, Vector3};
use rayon::prelude::*;

use crate::hull::Hull;
use crate::hydromesh::HydroMesh;
use crate::hydrostatics::{FloatingPosition, TriSurface};
use crate::waves::WaveField;

use super::TimeDomainError;

/// Points, normals and weights to integrate the pressure on (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntegrationSurface {
    /// Positions relative to the CG (m, body axes).
    pub points_body: Vec<Vector3<f64>>,
    /// Outward unit normals (body axes).
    pub normals_body: Vec<Vector3<f64>>,
    /// Area weights (m²).
    pub weights_m2: Vec<f64>,
}

impl IntegrationSurface {
    /// Points given in the earth frame of the balanced position (m), with outward normals
    /// and areas (m²), and the CG there `cg_earth` (m).
    pub fn from_points(
        points_earth: &[Point3<f64>],
        normals_earth: &[Unit<Vector3<f64>>],
        weights_m2: &[f64],
        cg_earth: &Point3<f64>,
    ) -> Self {
        Self {
            points_body: points_earth.iter().map(|p| p - cg_earth).collect(),
            normals_body: normals_earth.iter().map(|n| n.into_inner()).collect(),
            weights_m2: weights_m2.to_vec(),
        }
    }

    /// The Gauss points of the FEM outer shell ("struct"), at the balanced position
    /// `pose` with the CG `cg_model` (m, model frame).
    pub fn from_hull(hull: &Hull, pose: &FloatingPosition, cg_model: &Point3<f64>) -> Self {
        let r = pose.rotation();
        let mut s = Self::default();
        for f in &hull.faces {
            for g in &f.gauss {
                s.points_body.push(r * (g.position_model - cg_model));
                s.normals_body.push(r * g.normal_model.into_inner());
                s.weights_m2.push(g.weight_m2);
            }
        }
        s
    }

    /// One point per triangle of `tri` (its centroid, "hydro"), subdivided `levels`
    /// times into four (`levels` = 0: the triangles themselves), at the balanced
    /// position `pose` with the CG `cg_model` (m, model frame).
    pub fn from_tri_surface(
        tri: &TriSurface,
        pose: &FloatingPosition,
        cg_model: &Point3<f64>,
        levels: usize,
    ) -> Self {
        let r = pose.rotation();
        let mut s = Self::default();
        let mut stack = Vec::new();
        for t in &tri.triangles {
            stack.clear();
            let v = t.map(|i| tri.points_model[i as usize]);
            stack.push((v, 0usize));
            while let Some((v, l)) = stack.pop() {
                if l < levels {
                    let m = |a: usize, b: usize| Point3::from((v[a].coords + v[b].coords) / 2.0);
                    let (m01, m12, m20) = (m(0, 1), m(1, 2), m(2, 0));
                    stack.push(([v[0], m01, m20], l + 1));
                    stack.push(([m01, v[1], m12], l + 1));
                    stack.push(([m20, m12, v[2]], l + 1));
                    stack.push(([m01, m12, m20], l + 1));
                    continue;
                }
                let a = (v[1] - v[0]).cross(&(v[2] - v[0])) / 2.0;
                let area = a.norm();
                if area <= 0.0 {
                    continue;
                }
                let c = Point3::from((v[0].coords + v[1].coords + v[2].coords) / 3.0);
                s.points_body.push(r * (c - cg_model));
                s.normals_body.push(r * (a / area));
                s.weights_m2.push(area);
            }
        }
        s
    }

    /// The panels of a hydro mesh ("hydro"): its wetted panels and, when it has them, its
    /// panels above the waterline ([`HydroMesh::dry_panels`]; without them the surface
    /// ends at the calm waterline and cannot get wet higher up). Each panel is split
    /// into `split × split` bilinear sub-panels (`split` ≥ 1), one point at the centre
    /// of each with its area and normal. The mesh is in the earth frame of the balanced
    /// position, where the CG is `cg_earth` (m); a half mesh (`symmetric_y`) is mirrored.
    pub fn from_hydro_mesh(mesh: &HydroMesh, cg_earth: &Point3<f64>, split: usize) -> Self {
        let split = split.max(1);
        let mut s = Self::default();
        let mut add = |c: [Point3<f64>; 4]| {
            for i in 0..split {
                for j in 0..split {
                    let (u, v) = (
                        (i as f64 + 0.5) / split as f64,
                        (j as f64 + 0.5) / split as f64,
                    );
                    let at = |u: f64, v: f64| {
                        c[0].coords * (1.0 - u) * (1.0 - v)
                            + c[1].coords * u * (1.0 - v)
                            + c[2].coords * u * v
                            + c[3].coords * (1.0 - u) * v
                    };
                    let du = (at(u + 1e-3, v) - at(u - 1e-3, v)) / 2e-3;
                    let dv = (at(u, v + 1e-3) - at(u, v - 1e-3)) / 2e-3;
                    let a = du.cross(&dv) / (split * split) as f64;
                    let area = a.norm();
                    if area <= 0.0 {
                        continue;
                    }
                    s.points_body.push(at(u, v) - cg_earth.coords);
                    s.normals_body.push(a / area);
                    s.weights_m2.push(area);
                }
            }
        };
        for p in mesh.panels.iter().chain(&mesh.dry_panels) {
            let c = mesh.corners(p);
            let quad = [c[0], c[1], c[2], c[3 % c.len()]];
            add(quad);
            if mesh.symmetric_y {
                // mirrored about y = 0, order reversed to keep the normal outward
                let m = |p: Point3<f64>| Point3::new(p.x, -p.y, p.z);
                add([m(quad[0]), m(quad[3]), m(quad[2]), m(quad[1])]);
            }
        }
        s
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.weights_m2.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.weights_m2.is_empty()
    }

    /// The same surface without the points higher than `z_max_m` (m) above the calm water
    /// in the balanced position (`cg_z_earth` the CG's earth z there): points that can
    /// never get wet cost time for nothing.
    pub fn below(&self, cg_z_earth: f64, z_max_m: f64) -> Self {
        let mut s = Self::default();
        for i in 0..self.len() {
            if self.points_body[i].z + cg_z_earth <= z_max_m {
                s.points_body.push(self.points_body[i]);
                s.normals_body.push(self.normals_body[i]);
                s.weights_m2.push(self.weights_m2[i]);
            }
        }
        s
    }
}

/// How the linear head of the incident wave is evaluated at the moving points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadMethod {
    /// Directly at every point, component and stage (exact; any sea).
    Exact,
    /// Anchored sums and a Taylor series of the given order N (1 to 6; module docs);
    /// long-crested seas only (falls back to `Exact` otherwise).
    Taylor {
        /// Order N of the series. 3 is a good default.
        order: usize,
        /// Grid spacing s (m), > 0. 1.5 m is a good default for ship-length waves.
        spacing_m: f64,
        /// Margin of the grid beyond the surface at rest (m), ≥ 0 (cover the motions).
        margin_m: f64,
    },
}

/// Force and moment about the CG, earth axes (N, N·m): `[Fx, Fy, Fz, Mx, My, Mz]`.
pub type Wrench = [f64; 6];

/// Hydrostatic and Froude–Krylov wrenches and the wetted count of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PressureForces {
    /// From `p_hs = −ρgz` on the wetted points (earth axes, about the CG).
    pub hydrostatic: Wrench,
    /// From `p_FK = ρgh` on the wetted points (earth axes, about the CG).
    pub froude_krylov: Wrench,
    /// Wetted points.
    pub wetted: usize,
}

/// 1/(n+1) for the Horner scheme of the Taylor series.
const INV: [f64; 7] = [1.0, 0.5, 1.0 / 3.0, 0.25, 0.2, 1.0 / 6.0, 1.0 / 7.0];

/// Taylor sums of one evaluation time.
#[derive(Debug, Clone)]
struct Sums {
    t_s: f64,
    xi_ref: f64,
    z_ref: f64,
    /// [i * (N+1) + n]
    p: Vec<Complex<f64>>,
}

/// Nodes along the heading and down of the Taylor grid over `[lo, hi]` (m, along the
/// heading) and down to `zlo` (m, earth), with `spacing_m` and `margin_m`.
fn grid_counts(lo: f64, hi: f64, zlo: f64, spacing_m: f64, margin_m: f64) -> (usize, usize) {
    let xi0 = lo - margin_m;
    let nxi = ((hi + margin_m - xi0) / spacing_m).ceil() as usize + 1;
    let nz = ((margin_m - zlo) / spacing_m).ceil() as usize + 1;
    (nxi, nz)
}

/// The number of nodes of the Taylor grid that [`PressureIntegrator::new`] lays for
/// `surface` at rest with its CG at `cg_rest_earth` under a long-crested sea of heading
/// `heading_rad` (0 for [`HeadMethod::Exact`], which lays none). Each node holds a
/// complex spatial factor per wave component (16 bytes). Saturates instead of
/// overflowing on an absurd spacing.
pub fn taylor_grid_nodes(
    surface: &IntegrationSurface,
    cg_rest_earth: &Point3<f64>,
    heading_rad: f64,
    method: HeadMethod,
) -> usize {
    let HeadMethod::Taylor {
        spacing_m,
        margin_m,
        ..
    } = method
    else {
        return 0;
    };
    if !(spacing_m > 0.0 && spacing_m.is_finite() && margin_m >= 0.0) {
        return 0;
    }
    let (cb, sb) = (heading_rad.cos(), heading_rad.sin());
    let (mut lo, mut hi, mut zlo) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for p in &surface.points_body {
        let x = cg_rest_earth + p;
        let xi = x.x * cb + x.y * sb;
        lo = lo.min(xi);
        hi = hi.max(xi);
        zlo = zlo.min(x.z);
    }
    if surface.is_empty() {
        (lo, hi) = (0.0, 0.0);
    }
    let (nxi, nz) = grid_counts(lo, hi, zlo, spacing_m, margin_m);
    nxi.saturating_mul(nz)
}

/// Evaluates [`PressureForces`] on a moving [`IntegrationSurface`] under a [`WaveField`].
#[derive(Debug, Clone)]
pub struct PressureIntegrator {
    surface: IntegrationSurface,
    field: WaveField,
    rho_g: f64,
    method: HeadMethod,
    /// body-axis unit wrench per point, `(−n w, −r × n w)`
    unit_body: Vec<Wrench>,
    /// long-crested heading (rad) when the Taylor method is used
    heading: f64,
    /// grid: first ξ, first z (lowest), spacing, counts
    grid_xi0: f64,
    grid_z0: f64,
    grid_s: f64,
    grid_nxi: usize,
    grid_nz: usize,
    /// components padded to a multiple of 4
    ncp: usize,
    /// spatial factors of the nodes [node * ncp + j], real and imaginary parts
    spatial_re: Vec<f64>,
    spatial_im: Vec<f64>,
    /// k_jⁿ, [n * ncp + j]
    kpow: Vec<f64>,
    cache: Vec<Sums>,
}

impl PressureIntegrator {
    /// An integrator of `surface` (body coordinates) whose CG rests at `cg_rest_earth`
    /// (m, earth frame), under `field`.
    pub fn new(
        surface: IntegrationSurface,
        field: WaveField,
        cg_rest_earth: &Point3<f64>,
        method: HeadMethod,
    ) -> Result<Self, TimeDomainError> {
        let w = field.water();
        let comps = field.components().to_vec();
        let heading = comps.first().map_or(0.0, |c| c.heading_rad);
        let long_crested = comps
            .iter()
            .all(|c| (c.heading_rad - heading).abs() < 1e-12);
        let method = match method {
            HeadMethod::Taylor {
                spacing_m,
                margin_m,
                ..
            } if !(spacing_m > 0.0 && spacing_m.is_finite() && margin_m >= 0.0) => {
                return Err(TimeDomainError::BadParameter {
                    what: "Taylor grid spacing (m, > 0) and margin (m, ≥ 0)",
                    value: spacing_m.min(margin_m),
                });
            }
            HeadMethod::Taylor { order, .. } if !(1..=6).contains(&order) => {
                return Err(TimeDomainError::BadParameter {
                    what: "Taylor order (1 to 6)",
                    value: order as f64,
                });
            }
            HeadMethod::Taylor { .. } if !long_crested || comps.is_empty() => HeadMethod::Exact,
            m => m,
        };
        let (cb, sb) = (heading.cos(), heading.sin());
        let unit_body = (0..surface.len())
            .map(|i| {
                let f = -surface.normals_body[i] * surface.weights_m2[i];
                let mm = surface.points_body[i].cross(&f);
                [f.x, f.y, f.z, mm.x, mm.y, mm.z]
            })
            .collect();
        let mut it = Self {
            unit_body,
            surface,
            field,
            rho_g: w.rho_kg_m3 * w.g_m_s2,
            method,
            heading,
            grid_xi0: 0.0,
            grid_z0: 0.0,
            grid_s: 1.0,
            grid_nxi: 0,
            grid_nz: 0,
            ncp: 0,
            spatial_re: Vec::new(),
            spatial_im: Vec::new(),
            kpow: Vec::new(),
            cache: Vec::new(),
        };
        if let HeadMethod::Taylor {
            spacing_m,
            margin_m,
            ..
        } = method
        {
            let k = it.field.wavenumbers().to_vec();
            let nc = k.len();
            let ncp = nc.div_ceil(4) * 4;
            let (mut lo, mut hi, mut zlo) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
            for p in &it.surface.points_body {
                let x = cg_rest_earth + p;
                let xi = x.x * cb + x.y * sb;
                lo = lo.min(xi);
                hi = hi.max(xi);
                zlo = zlo.min(x.z);
            }
            if it.surface.is_empty() {
                (lo, hi) = (0.0, 0.0);
            }
            let sp = spacing_m;
            it.grid_s = sp;
            it.grid_xi0 = lo - margin_m;
            (it.grid_nxi, it.grid_nz) = grid_counts(lo, hi, zlo, spacing_m, margin_m);
            it.grid_z0 = -((it.grid_nz - 1) as f64) * sp;
            it.ncp = ncp;
            let nodes = it.grid_nxi * it.grid_nz;
            it.spatial_re = vec![0.0; nodes * ncp];
            it.spatial_im = vec![0.0; nodes * ncp];
            for iz in 0..it.grid_nz {
                for ix in 0..it.grid_nxi {
                    let node = iz * it.grid_nxi + ix;
                    let xi = it.grid_xi0 + ix as f64 * sp;
                    let z = it.grid_z0 + iz as f64 * sp;
                    for j in 0..nc {
                        let c = &comps[j];
                        let v = Complex::from_polar(
                            c.amplitude_m * (k[j] * z).exp(),
                            k[j] * xi + c.phase_rad,
                        );
                        it.spatial_re[node * ncp + j] = v.re;
                        it.spatial_im[node * ncp + j] = v.im;
                    }
                }
            }
            let order = match method {
                HeadMethod::Taylor { order, .. } => order,
                HeadMethod::Exact => 0,
            };
            it.kpow = vec![0.0; (order + 1) * ncp];
            for j in 0..nc {
                let mut kp = 1.0;
                for n in 0..=order {
                    it.kpow[n * ncp + j] = kp;
                    kp *= k[j];
                }
            }
        }
        Ok(it)
    }

    /// The method in use (Taylor falls back to Exact for short-crested seas).
    pub fn method(&self) -> HeadMethod {
        self.method
    }

    /// The surface.
    pub fn surface(&self) -> &IntegrationSurface {
        &self.surface
    }

    fn sums(&mut self, t_s: f64, xi_ref: f64, z_ref: f64, order: usize) -> usize {
        if let Some(i) = self.cache.iter().position(|s| s.t_s == t_s) {
            return i;
        }
        let k = self.field.wavenumbers();
        let phase_omega = self.field.phase_omegas();
        let nc = k.len();
        let r = self.field.ramp_factor(t_s);
        let phasor: Vec<Complex<f64>> = (0..nc)
            .map(|j| {
                let e = k[j] * z_ref;
                Complex::from_polar(r * e.exp(), k[j] * xi_ref - phase_omega[j] * t_s)
            })
            .collect();
        let n1 = order + 1;
        let ncp = self.ncp;
        let mut tr = vec![0.0; ncp];
        let mut ti = vec![0.0; ncp];
        for j in 0..nc {
            tr[j] = phasor[j].re;
            ti[j] = phasor[j].im;
        }
        let nodes = self.grid_nxi * self.grid_nz;
        let mut p = vec![Complex::new(0.0, 0.0); nodes * n1];
        let args = KernelArgs {
            sre: &self.spatial_re,
            sim: &self.spatial_im,
            kpow: &self.kpow,
            tr: &tr,
            ti: &ti,
            ncp,
        };
        match n1 {
            2 => node_sums::<2>(&args, &mut p),
            3 => node_sums::<3>(&args, &mut p),
            4 => node_sums::<4>(&args, &mut p),
            5 => node_sums::<5>(&args, &mut p),
            6 => node_sums::<6>(&args, &mut p),
            _ => node_sums::<7>(&args, &mut p),
        }
        // keep the two most recent time levels
        if self.cache.len() >= 2 {
            self.cache.remove(0);
        }
        self.cache.push(Sums {
            t_s,
            xi_ref,
            z_ref,
            p,
        });
        self.cache.len() - 1
    }

    /// The pressure forces at time `t_s` (s) with the CG at `cg_earth` (m, earth frame)
    /// and the attitude `rot` (body → earth). `reference_displacement` (m, earth) is the
    /// translation used for new Taylor sums (the CG displacement from rest at the start of
    /// the step); sums already made for `t_s` are reused.
    pub fn forces(
        &mut self,
        t_s: f64,
        cg_earth: &Point3<f64>,
        rot: &Rotation3<f64>,
        reference_displacement: &Vector3<f64>,
    ) -> PressureForces {
        if let HeadMethod::Taylor { order, .. } = self.method {
            let (cb, sb) = (self.heading.cos(), self.heading.sin());
            let d = reference_displacement;
            self.sums(t_s, d.x * cb + d.y * sb, d.z, order);
        }
        let rg = self.rho_g;
        let surface = &self.surface;
        let m = rot.matrix();
        // per wet point: Σ p u_i with the body-axis unit wrench u_i = (−n w, −r × n w);
        // turned into earth axes once at the end (R r × R n = R (r × n))
        let units = &self.unit_body;
        let add = |acc: &mut (Wrench, Wrench, usize), i: usize, h: f64, z: f64| {
            if h - z <= 0.0 {
                return;
            }
            let u = &units[i];
            let (phs, pfk) = (-rg * z, rg * h);
            for d in 0..6 {
                acc.0[d] += phs * u[d];
                acc.1[d] += pfk * u[d];
            }
            acc.2 += 1;
        };
        let np = surface.len();
        let reduce = |a: (Wrench, Wrench, usize), b: (Wrench, Wrench, usize)| {
            let mut o = a;
            for d in 0..6 {
                o.0[d] += b.0[d];
                o.1[d] += b.1[d];
            }
            o.2 += b.2;
            o
        };
        let zero = || ([0.0; 6], [0.0; 6], 0usize);
        let (hs, fk, wet) = match self.method {
            HeadMethod::Exact => {
                let field = &self.field;
                let calm = field.components().is_empty();
                blocks(np, zero, reduce, |acc, i| {
                    let x = cg_earth + m * surface.points_body[i];
                    let h = if calm {
                        0.0
                    } else {
                        field.dynamic_pressure_at(&[x], t_s)[0] / rg
                    };
                    add(acc, i, h, x.z);
                })
            }
            HeadMethod::Taylor { order, .. } => {
                let (cb, sb) = (self.heading.cos(), self.heading.sin());
                let sums = self
                    .cache
                    .iter()
                    .find(|s| s.t_s == t_s)
                    .expect("sums made above");
                let n1 = order + 1;
                let (xi0, z0, gs) = (self.grid_xi0, self.grid_z0, self.grid_s);
                let (nxi, nz) = (self.grid_nxi, self.grid_nz);
                blocks(np, zero, reduce, |fold, i| {
                    let x = cg_earth + m * surface.points_body[i];
                    let xi = x.x * cb + x.y * sb - sums.xi_ref;
                    let z = x.z.min(0.0) - sums.z_ref;
                    let ix = (((xi - xi0) / gs + 0.5).floor().max(0.0) as usize).min(nxi - 1);
                    let iz = (((z - z0) / gs + 0.5).floor().max(0.0) as usize).min(nz - 1);
                    let node = iz * nxi + ix;
                    let w = Complex::new(z - (z0 + iz as f64 * gs), xi - (xi0 + ix as f64 * gs));
                    let p = &sums.p[node * n1..(node + 1) * n1];
                    // Horner: Σ wⁿ Pₙ / n!
                    let mut acc = p[order];
                    for n in (0..order).rev() {
                        acc = p[n] + acc * w * INV[n];
                    }
                    add(fold, i, acc.re, x.z);
                })
            }
        };
        let to_earth = |w: Wrench| -> Wrench {
            let f = m * Vector3::new(w[0], w[1], w[2]);
            let mm = m * Vector3::new(w[3], w[4], w[5]);
            [f.x, f.y, f.z, mm.x, mm.y, mm.z]
        };
        PressureForces {
            hydrostatic: to_earth(hs),
            froude_krylov: to_earth(fk),
            wetted: wet,
        }
    }
}

/// Sums `body` over `0..n` in parallel in fixed blocks, the block sums added in order:
/// the result does not depend on the thread count or on scheduling (a run is repeatable
/// bit for bit).
fn blocks<T: Send>(
    n: usize,
    zero: impl Fn() -> T + Sync,
    reduce: impl Fn(T, T) -> T,
    body: impl Fn(&mut T, usize) + Sync,
) -> T {
    const BLOCK: usize = 512;
    let parts: Vec<T> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| {
            let mut acc = zero();
            for i in b * BLOCK..((b + 1) * BLOCK).min(n) {
                body(&mut acc, i);
            }
            acc
        })
        .collect();
    parts.into_iter().fold(zero(), reduce)
}

struct KernelArgs<'a> {
    sre: &'a [f64],
    sim: &'a [f64],
    kpow: &'a [f64],
    tr: &'a [f64],
    ti: &'a [f64],
    ncp: usize,
}

/// `P_node,n = Σ_j k_jⁿ S_node,j T_j` for n < N1 at every node, into `p` ([node * N1 + n]).
fn node_sums<const N1: usize>(a: &KernelArgs<'_>, p: &mut [Complex<f64>]) {
    const BLOCK: usize = 16;
    let ncp = a.ncp;
    p.par_chunks_mut(N1 * BLOCK)
        .enumerate()
        .for_each(|(chunk, out)| {
            for (l, o) in out.chunks_mut(N1).enumerate() {
                let node = chunk * BLOCK + l;
                let sr = &a.sre[node * ncp..(node + 1) * ncp];
                let si = &a.sim[node * ncp..(node + 1) * ncp];
                let mut ar = [[0.0f64; 4]; N1];
                let mut ai = [[0.0f64; 4]; N1];
                for c in 0..ncp / 4 {
                    let j0 = 4 * c;
                    let mut re = [0.0f64; 4];
                    let mut im = [0.0f64; 4];
                    for lane in 0..4 {
                        let j = j0 + lane;
                        re[lane] = sr[j] * a.tr[j] - si[j] * a.ti[j];
                        im[lane] = sr[j] * a.ti[j] + si[j] * a.tr[j];
                    }
                    for n in 0..N1 {
                        let kp = &a.kpow[n * ncp + j0..n * ncp + j0 + 4];
                        for lane in 0..4 {
                            ar[n][lane] += kp[lane] * re[lane];
                            ai[n][lane] += kp[lane] * im[lane];
                        }
                    }
                }
                for n in 0..N1 {
                    o[n] = Complex::new(
                        (ar[n][0] + ar[n][1]) + (ar[n][2] + ar[n][3]),
                        (ai[n][0] + ai[n][1]) + (ai[n][2] + ai[n][3]),
                    );
                }
            }
        });
}
