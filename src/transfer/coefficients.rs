//! The transfer itself: pressures of a BEM solution at the wetted FEM Gauss points,
//! integrated with the shape functions into nodal force coefficients and with the
//! generalised normals into the rigid-body coefficients of the FEM mesh ("struct").
//!
//! For a Gauss point with weight `w`, outward normal `n` and shape values `N_a`, the
//! contribution to node `a` is, per unit velocity of mode `i` (radiation potential `φ_i`,
//! pressure `iωρφ_i`), `f_a = −iωρ φ_i N_a w n`, stored in real form as
//! `a_ai = −ρ Re(φ_i N_a w n)`, `b_ai = −ωρ Im(φ_i N_a w n)` (module docs of
//! [`crate::transfer`]); per unit wave amplitude `f_a = −p N_a w n` with
//! `p = iωρφ_d` (diffraction) or `p = p₀` (Froude–Krylov); and `a_ai(∞) = −ρ φ_i^∞ N_a w n`.
//! The rigid-body coefficients use the generalised normal `[n, (x − c) × n]` at the FEM
//! Gauss point `x` (earth frame) about the rotation centre `c`. Because the elements are
//! isoparametric (`Σ_a N_a x_a = x`, `Σ_a N_a = 1`), the nodal forces and their moments
//! `Σ_a (x_a − c) × f_a` sum to the rigid-body coefficients exactly (to round-off).

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::bem::kernel::C64;
use crate::bem::mesh::BemMesh;
use crate::bem::results::{ComplexArray, HydroResults};
use crate::bem::solve::{Solution, speed_force_parts};
use crate::hull::Hull;
use crate::hydrostatics::FloatingPosition;
use crate::model::Id;
use crate::transfer::NodalCoefficients;
use crate::transfer::points::{PointOptions, ProjectionStats, WetPoint, wetted_points};

/// Parameters of [`transfer`].
#[derive(Debug, Clone, PartialEq)]
pub struct TransferOptions {
    /// Worker threads (0: rayon's default).
    pub threads: usize,
    /// Faces evaluated per batch before their nodal forces are added up (bounds the
    /// memory of the element results: about `nw·(6 + 2·nb)·48` bytes per node of a face);
    /// ≥ 1, default 256.
    pub faces_per_batch: usize,
    /// The integration points (sub-cells of elements cut by the waterline).
    pub points: PointOptions,
    /// Stops the transfer between batches of faces ([`TransferError::Cancelled`]) once
    /// set.
    pub cancel: crate::cancel::CancelFlag,
}

impl Default for TransferOptions {
    fn default() -> Self {
        TransferOptions {
            threads: 0,
            faces_per_batch: 256,
            points: PointOptions::default(),
            cancel: crate::cancel::CancelFlag::default(),
        }
    }
}

/// What can stop a transfer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransferError {
    /// The caller asked the transfer to stop ([`TransferOptions::cancel`]).
    #[error("cancelled")]
    Cancelled,
    /// No Gauss point of the hull lies below the waterline.
    #[error("no Gauss point of the hull lies below the waterline ({gauss_points} points)")]
    NoWettedPoints {
        /// Gauss points of the hull.
        gauss_points: usize,
    },
    /// The hydro mesh has no hull panels.
    #[error("the hydro mesh has no hull panels")]
    EmptyMesh,
    /// The solution's arrays do not fit together (a hand-made or truncated solution).
    #[error("inconsistent BEM solution: {what}")]
    Inconsistent {
        /// What does not fit.
        what: String,
    },
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Threads(String),
}

/// Rigid-body coefficients of one integration surface, with the layout and conventions of
/// [`HydroResults`] (earth frame, about [`RigidCoefficients::rotation_center`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigidCoefficients {
    /// Rotation centre (m, earth frame).
    pub rotation_center: [f64; 3],
    /// Frequencies (rad/s).
    pub omega: Vec<f64>,
    /// The encounter frequencies (rad/s) of `added_mass`, `damping` and the speed terms
    /// when they are not `omega` ([`HydroResults::radiation_omega`]); empty otherwise
    /// ([`RigidCoefficients::radiation_grid`]).
    pub radiation_omega: Vec<f64>,
    /// The wavenumber k (rad/m) of each frequency, the one the excitation's phases were
    /// made with (empty: unknown, see [`crate::waves::excitation`]).
    pub wavenumber: Vec<f64>,
    /// Headings (deg).
    pub heading_deg: Vec<f64>,
    /// `A[w][i][j]` (kg, kg·m, kg·m²): force on `i` per unit acceleration of `j` (the
    /// database's order, [`crate::bem::results`]).
    pub added_mass: Vec<[[f64; 6]; 6]>,
    /// `B[w][i][j]` (kg/s, …), same order.
    pub damping: Vec<[[f64; 6]; 6]>,
    /// `A(∞)[i][j]`.
    pub added_mass_inf: [[f64; 6]; 6],
    /// Diffraction force per unit wave amplitude `[w][b][j]` (N/m, N·m/m).
    pub diffraction: ComplexArray,
    /// Froude–Krylov force per unit wave amplitude `[w][b][j]`.
    pub froude_krylov: ComplexArray,
    /// Forward speed U (m/s); 0 at zero speed.
    pub speed_m_s: f64,
    /// At speed, the U⁰, U¹, U² parts of the radiation coefficients on the grid
    /// ([`HydroResults::speed_terms`]'s layout and units): what the time domain builds its
    /// speed memories from ([`crate::timedomain::SpeedRadiation`]). `None` at zero speed.
    pub speed_terms: Option<crate::bem::results::SpeedTerms>,
}

impl RigidCoefficients {
    /// The hydro-mesh coefficients of a BEM database.
    pub fn from_results(r: &HydroResults) -> Self {
        RigidCoefficients {
            rotation_center: r.rotation_center,
            omega: r.omega.clone(),
            radiation_omega: r.radiation_omega.clone(),
            wavenumber: r.wavenumber.clone(),
            heading_deg: r.heading_deg.clone(),
            added_mass: r.added_mass.clone(),
            damping: r.damping.clone(),
            added_mass_inf: r.added_mass_inf,
            diffraction: r.diffraction.clone(),
            froude_krylov: r.froude_krylov.clone(),
            speed_m_s: r.speed_m_s,
            speed_terms: r.speed_terms.clone(),
        }
    }

    /// The frequencies (rad/s) of the radiation coefficients: `radiation_omega`, or
    /// `omega` when that is empty.
    pub fn radiation_grid(&self) -> &[f64] {
        crate::bem::results::radiation_grid_or(&self.radiation_omega, &self.omega)
    }

    /// Total excitation `[w][b][j]` = Froude–Krylov + diffraction.
    pub fn excitation(&self, w: usize, b: usize, j: usize) -> C64 {
        self.diffraction.get(w, b, j) + self.froude_krylov.get(w, b, j)
    }
}

/// One line of the comparison of the FEM-mesh ("struct") and hydro-mesh coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRow {
    /// `A33`, `B55`, `Ainf11`, `Fdiff3`, `Ffk1`, `Fexc5`, …
    pub name: String,
    /// Largest `|hydro|` over frequencies (and headings): the scale of the term.
    pub scale: f64,
    /// Largest `|struct − hydro|` over frequencies (and headings).
    pub max_diff: f64,
    /// `max_diff / scale` (0 when the scale is 0).
    pub rel: f64,
    /// False when the term is negligible: its scale is below 1e-3 of the largest term of
    /// the same kind and units (e.g. sway excitation in head seas); its `rel` means little.
    pub significant: bool,
}

/// The comparison table of every coefficient: diagonal terms of A, B and A(∞), and every
/// component of the diffraction, Froude–Krylov and total excitation forces (over all
/// headings).
pub fn compare(s: &RigidCoefficients, h: &RigidCoefficients) -> Vec<ComparisonRow> {
    let mut rows = Vec::new();
    let nw = s.omega.len().min(h.omega.len());
    let nb = s.heading_deg.len().min(h.heading_deg.len());
    // per family, (scale, max_diff) of the six dofs
    let mut families: Vec<(Vec<(f64, f64)>, String)> = Vec::new();
    let mut push = |family: &str, values: Vec<(f64, f64)>| {
        families.push((values, family.to_string()));
    };
    let diag = |f: &dyn Fn(usize, usize) -> (f64, f64)| -> Vec<(f64, f64)> {
        (0..6)
            .map(|i| {
                let mut scale = 0.0f64;
                let mut diff = 0.0f64;
                for w in 0..nw {
                    let (a, b) = f(w, i);
                    scale = nan_max(scale, b.abs());
                    diff = nan_max(diff, (a - b).abs());
                }
                (scale, diff)
            })
            .collect()
    };
    push(
        "A",
        diag(&|w, i| (s.added_mass[w][i][i], h.added_mass[w][i][i])),
    );
    push("B", diag(&|w, i| (s.damping[w][i][i], h.damping[w][i][i])));
    push(
        "Ainf",
        (0..6)
            .map(|i| {
                let b = h.added_mass_inf[i][i];
                (b.abs(), nan_max(0.0, (s.added_mass_inf[i][i] - b).abs()))
            })
            .collect(),
    );
    let force = |f: &dyn Fn(usize, usize, usize) -> (C64, C64)| -> Vec<(f64, f64)> {
        (0..6)
            .map(|j| {
                let mut scale = 0.0f64;
                let mut diff = 0.0f64;
                for w in 0..nw {
                    for b in 0..nb {
                        let (x, y) = f(w, b, j);
                        scale = nan_max(scale, y.norm());
                        diff = nan_max(diff, (x - y).norm());
                    }
                }
                (scale, diff)
            })
            .collect()
    };
    push(
        "Fdiff",
        force(&|w, b, j| (s.diffraction.get(w, b, j), h.diffraction.get(w, b, j))),
    );
    push(
        "Ffk",
        force(&|w, b, j| (s.froude_krylov.get(w, b, j), h.froude_krylov.get(w, b, j))),
    );
    push(
        "Fexc",
        force(&|w, b, j| (s.excitation(w, b, j), h.excitation(w, b, j))),
    );
    for (values, family) in families {
        let diagonal = matches!(family.as_str(), "A" | "B" | "Ainf");
        for (j, &(scale, diff)) in values.iter().enumerate() {
            // the largest term of the same units: translations with translations
            let group = if j < 3 { 0..3 } else { 3..6 };
            let top = values[group].iter().map(|v| v.0).fold(0.0, f64::max);
            let name = if diagonal {
                format!("{family}{}{}", j + 1, j + 1)
            } else {
                format!("{family}{}", j + 1)
            };
            rows.push(ComparisonRow {
                name,
                scale,
                max_diff: diff,
                rel: if scale > 0.0 || scale.is_nan() {
                    diff / scale
                } else {
                    diff
                },
                significant: scale > 1e-3 * top && scale > 0.0,
            });
        }
    }
    rows
}

/// The larger of two numbers, NaN if either is (a NaN must show in the comparison).
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Everything a transfer returns.
#[derive(Debug, Clone)]
pub struct Transfer {
    /// The nodal force coefficients (model frame).
    pub nodal: NodalCoefficients,
    /// Rigid-body coefficients integrated over the FEM mesh.
    pub struct_coefficients: RigidCoefficients,
    /// The BEM solution's own (hydro-mesh) coefficients, for comparison.
    pub hydro_coefficients: RigidCoefficients,
    /// The wetted Gauss points with their evaluation points.
    pub points: Vec<WetPoint>,
    /// Figures of the projection out of the hydro mesh.
    pub projection: ProjectionStats,
    /// Number of faces with at least one wetted Gauss point.
    pub wetted_faces: usize,
}

impl Transfer {
    /// [`compare`] of the struct and hydro coefficients.
    pub fn comparison(&self) -> Vec<ComparisonRow> {
        compare(&self.struct_coefficients, &self.hydro_coefficients)
    }
}

/// Results of one batch of faces: per face, its nodes and their contributions.
struct FaceOut {
    nodes: Vec<Id>,
    positions_model: Vec<Point3<f64>>,
    /// `[w][node][mode]` the vector `∫ φ_i N_a n dS` (model frame).
    rad: Vec<[C64; 3]>,
    /// At forward speed, `[w][node][mode]` the vector `∫ ∂φ_i/∂x N_a n dS` (empty at zero
    /// speed).
    rad_dx: Vec<[C64; 3]>,
    /// At forward speed, `[w][i][j]` `∫ ∂φ_i/∂x N_j dS`.
    rigid_rad_dx: Vec<[[C64; 6]; 6]>,
    /// `[w][b][node]` diffraction force.
    diff: Vec<[C64; 3]>,
    /// `[w][b][node]` Froude–Krylov force.
    fk: Vec<[C64; 3]>,
    /// `[node][mode]` `∫ φ_i^∞ N_a n dS`.
    inf: Vec<[f64; 3]>,
    /// At forward speed, `[node][mode]` `∫ ∂φ_i^∞/∂x N_a n dS` (empty at zero speed).
    inf_dx: Vec<[f64; 3]>,
    /// `[w][i][j]` `∫ φ_i N_j dS` with the earth generalised normal.
    rigid_rad: Vec<[[C64; 6]; 6]>,
    /// `[w][b][j]` rigid-body diffraction and Froude–Krylov forces.
    rigid_diff: Vec<[C64; 6]>,
    rigid_fk: Vec<[C64; 6]>,
    rigid_inf: [[f64; 6]; 6],
}

/// Pressures of `solution` at the wetted Gauss points of `hull` (floating at `position`,
/// the position the hydro mesh `mesh` was built for), integrated into nodal force
/// coefficients and into the FEM-mesh rigid-body coefficients.
///
/// The modes, the rotation centre, the frequencies and the headings are those of the
/// solution (`solution.results.rotation_center`, earth frame); the nodal coefficients'
/// [`NodalCoefficients::reference_model`] is that centre in the model frame. A Gauss
/// point inside the hydro mesh is moved out of it ([`crate::transfer::points`]); points
/// above the waterline (earth z ≥ 0) get no linear pressure. `progress(done, total)` is
/// called after each batch of faces. Parallel over the faces of a batch.
pub fn transfer(
    hull: &Hull,
    position: &FloatingPosition,
    mesh: &BemMesh,
    solution: &Solution,
    options: &TransferOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Transfer, TransferError> {
    let panels = mesh.full_hull();
    if panels.is_empty() {
        return Err(TransferError::EmptyMesh);
    }
    let r = &solution.results;
    let src = &solution.sources;
    let nw = r.omega.len();
    let nb = r.heading_deg.len();
    let np = src.panels.len();
    let bad = |what: String| Err(TransferError::Inconsistent { what });
    if src.omega.len() != nw
        || src.wavenumber.len() != nw
        || src.radiation_wavenumber.len() != nw
        || r.radiation_grid().len() != nw
    {
        return bad(format!(
            "{} frequencies in the results, {} in the source strengths",
            nw,
            src.omega.len()
        ));
    }
    if src.radiation.len() != nw
        || src.diffraction.len() != nw
        || src
            .radiation
            .iter()
            .any(|m| m.iter().any(|v| v.len() != np))
        || src
            .diffraction
            .iter()
            .any(|d| d.len() != nb || d.iter().any(|v| v.len() != np))
        || src.radiation_inf.iter().any(|v| v.len() != np)
    {
        return bad(format!(
            "source strengths do not match {np} panels × {nw} frequencies × {nb} headings"
        ));
    }
    if r.added_mass.len() != nw
        || r.damping.len() != nw
        || r.diffraction.re.len() != nw
        || r.froude_krylov.re.len() != nw
        || r.diffraction.re.iter().any(|v| v.len() != nb)
        || r.froude_krylov.re.iter().any(|v| v.len() != nb)
    {
        return bad(format!(
            "results arrays do not match {nw} frequencies × {nb} headings"
        ));
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if options.threads > 0 {
        pool = pool.num_threads(crate::bem::cpu::worker_threads(options.threads));
    }
    let pool = pool
        .build()
        .map_err(|e| TransferError::Threads(e.to_string()))?;
    pool.install(|| run(hull, position, &panels, solution, options, progress))
}

fn run(
    hull: &Hull,
    position: &FloatingPosition,
    panels: &[crate::bem::panel::Panel],
    solution: &Solution,
    options: &TransferOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Transfer, TransferError> {
    let r = &solution.results;
    let src = &solution.sources;
    let (nw, nb) = (r.omega.len(), r.heading_deg.len());
    let (rho, g) = (r.rho, r.g);
    let center_earth = Point3::from(r.rotation_center);
    let (points, projection) = wetted_points(hull, position, panels, &options.points);
    if points.is_empty() {
        return Err(TransferError::NoWettedPoints {
            gauss_points: projection.gauss_points,
        });
    }
    // wetted faces, each with the range of its points (points are in face order)
    let mut faces: Vec<(usize, std::ops::Range<usize>)> = Vec::new();
    for (k, p) in points.iter().enumerate() {
        match faces.last_mut() {
            Some((f, range)) if *f == p.face => range.end = k + 1,
            _ => faces.push((p.face, k..k + 1)),
        }
    }
    let mut node_ids: Vec<Id> = faces
        .iter()
        .flat_map(|(f, _)| hull.faces[*f].nodes.iter().copied())
        .collect();
    node_ids.sort_unstable();
    node_ids.dedup();
    let slot: HashMap<Id, usize> = node_ids
        .iter()
        .enumerate()
        .map(|(k, &id)| (id, k))
        .collect();
    let nn = node_ids.len();
    let zero3 = [[0.0; 3]; 6];
    let czero = C64::new(0.0, 0.0);
    let mut nodal = NodalCoefficients {
        nodes: node_ids.clone(),
        omega_rad_s: r.omega.clone(),
        wavenumber_rad_m: r.wavenumber.clone(),
        heading_deg: r.heading_deg.clone(),
        radiation_omega_rad_s: r.radiation_omega.clone(),
        reference_model: position.to_model(&center_earth).coords.into(),
        phase_reference_earth_m: [center_earth.x, center_earth.y],
        positions_model: vec![[0.0; 3]; nn],
        added_mass_inf: vec![zero3; nn],
        added_mass: vec![vec![zero3; nn]; nw],
        damping: vec![vec![zero3; nn]; nw],
        diffraction: vec![vec![vec![[czero; 3]; nn]; nb]; nw],
        froude_krylov: vec![vec![vec![[czero; 3]; nn]; nb]; nw],
        speed: None,
    };
    let mut speed_terms = (src.speed_m_s > 0.0).then(|| crate::transfer::NodalSpeedTerms {
        speed_m_s: src.speed_m_s,
        added_mass_u0: vec![vec![zero3; nn]; nw],
        damping_u0: vec![vec![zero3; nn]; nw],
        added_mass_u1: vec![vec![zero3; nn]; nw],
        damping_u1: vec![vec![zero3; nn]; nw],
        added_mass_u2: vec![vec![zero3; nn]; nw],
        damping_u2: vec![vec![zero3; nn]; nw],
        damping_inf_u1: vec![zero3; nn],
        force_inf_u2: vec![zero3; nn],
    });
    let mut rigid_rad = vec![[[czero; 6]; 6]; nw];
    let mut rigid_rad_dx = vec![[[czero; 6]; 6]; nw];
    let mut rigid_diff = vec![[czero; 6]; nw * nb];
    let mut rigid_fk = vec![[czero; 6]; nw * nb];
    let mut rigid_inf = [[0.0; 6]; 6];
    let headings: Vec<(f64, f64)> = r
        .heading_deg
        .iter()
        .map(|b| (b.to_radians().cos(), b.to_radians().sin()))
        .collect();

    // forward speed (formats/hydro.md §1.1): the pressure gains U ∂φ/∂x; the radiation
    // potentials are those of the radiation grid's (encounter) frequencies
    let radiation_omega = r.radiation_grid();
    let u = src.speed_m_s;
    let speed = u > 0.0;
    let batch = options.faces_per_batch.max(1);
    let total = faces.len();
    let mut done = 0;
    for chunk in faces.chunks(batch) {
        if options.cancel.is_cancelled() {
            return Err(TransferError::Cancelled);
        }
        let outs: Vec<FaceOut> = chunk
            .par_iter()
            .map(|(fi, range)| {
                let face = &hull.faces[*fi];
                let na = face.nodes.len();
                let mut o = FaceOut {
                    nodes: face.nodes.clone(),
                    positions_model: face.points_model.clone(),
                    rad: vec![[czero; 3]; nw * na * 6],
                    rad_dx: vec![[czero; 3]; if speed { nw * na * 6 } else { 0 }],
                    rigid_rad_dx: vec![[[czero; 6]; 6]; if speed { nw } else { 0 }],
                    diff: vec![[czero; 3]; nw * nb * na],
                    fk: vec![[czero; 3]; nw * nb * na],
                    inf: vec![[0.0; 3]; na * 6],
                    inf_dx: vec![[0.0; 3]; if speed { na * 6 } else { 0 }],
                    rigid_rad: vec![[[czero; 6]; 6]; nw],
                    rigid_diff: vec![[czero; 6]; nw * nb],
                    rigid_fk: vec![[czero; 6]; nw * nb],
                    rigid_inf: [[0.0; 6]; 6],
                };
                for p in &points[range.clone()] {
                    let n_model = p.normal_model;
                    let w = p.weight_m2;
                    let nvec = p.normal_earth;
                    let lever = p.position_earth - center_earth;
                    let m = lever.cross(&nvec);
                    let modes = [nvec.x, nvec.y, nvec.z, m.x, m.y, m.z];
                    let pot = src.point_potentials(p.evaluation_earth);
                    let x = p.evaluation_earth;
                    // shape-weighted normals of the nodes (model frame)
                    let wn: Vec<Vector3<f64>> = p.shape.iter().map(|s| n_model * (s * w)).collect();
                    for i in 0..6 {
                        let phi = pot.radiation_inf[i];
                        for a in 0..na {
                            let v = wn[a] * phi;
                            let e = &mut o.inf[a * 6 + i];
                            e[0] += v.x;
                            e[1] += v.y;
                            e[2] += v.z;
                        }
                        for j in 0..6 {
                            o.rigid_inf[i][j] += phi * modes[j] * w;
                        }
                        if speed {
                            let dphi = pot.radiation_inf_dx[i];
                            for a in 0..na {
                                let v = wn[a] * dphi;
                                let e = &mut o.inf_dx[a * 6 + i];
                                e[0] += v.x;
                                e[1] += v.y;
                                e[2] += v.z;
                            }
                        }
                    }
                    for iw in 0..nw {
                        let omega = r.omega[iw];
                        let k = src.wavenumber[iw];
                        for i in 0..6 {
                            let phi = pot.radiation[iw][i];
                            for a in 0..na {
                                let e = &mut o.rad[(iw * na + a) * 6 + i];
                                for c in 0..3 {
                                    e[c] += phi * wn[a][c];
                                }
                            }
                            for j in 0..6 {
                                o.rigid_rad[iw][i][j] += phi * (modes[j] * w);
                            }
                            if speed {
                                let dphi = pot.radiation_dx[iw][i];
                                for a in 0..na {
                                    let e = &mut o.rad_dx[(iw * na + a) * 6 + i];
                                    for c in 0..3 {
                                        e[c] += dphi * wn[a][c];
                                    }
                                }
                                for j in 0..6 {
                                    o.rigid_rad_dx[iw][i][j] += dphi * (modes[j] * w);
                                }
                            }
                        }
                        let f = C64::new(0.0, omega * rho);
                        for (ib, &(cb, sb)) in headings.iter().enumerate() {
                            // at speed p_d = ρ(iω_e φ_d + U ∂φ_d/∂x), ω_e the pair's
                            let pd = if speed {
                                C64::new(0.0, src.encounter_omega[iw][ib] * rho)
                                    * pot.diffraction[iw][ib]
                                    + rho * u * pot.diffraction_dx[iw][ib]
                            } else {
                                f * pot.diffraction[iw][ib]
                            };
                            let p0 = C64::from_polar(
                                rho * g * (k * x.z).exp(),
                                k * (x.x * cb + x.y * sb),
                            );
                            for a in 0..na {
                                let e = &mut o.diff[(iw * nb + ib) * na + a];
                                let h = &mut o.fk[(iw * nb + ib) * na + a];
                                for c in 0..3 {
                                    e[c] -= pd * wn[a][c];
                                    h[c] -= p0 * wn[a][c];
                                }
                            }
                            for j in 0..6 {
                                o.rigid_diff[iw * nb + ib][j] -= pd * (modes[j] * w);
                                o.rigid_fk[iw * nb + ib][j] -= p0 * (modes[j] * w);
                            }
                        }
                    }
                }
                o
            })
            .collect();
        for o in outs {
            let na = o.nodes.len();
            for (a, id) in o.nodes.iter().enumerate() {
                let s = slot[id];
                nodal.positions_model[s] = o.positions_model[a].coords.into();
                for i in 0..6 {
                    for c in 0..3 {
                        nodal.added_mass_inf[s][i][c] += -rho * o.inf[a * 6 + i][c];
                    }
                }
                if let Some(st) = speed_terms.as_mut() {
                    // the ω = ∞ limits of the U¹ and U² parts (I∞, X∞ real)
                    let real =
                        |list: &[[f64; 3]], k: usize, c: usize| C64::new(list[a * 6 + k][c], 0.0);
                    for j in 0..6 {
                        for c in 0..3 {
                            let [_, f1, f2] = speed_force_parts(
                                rho,
                                1.0,
                                j,
                                |k| real(&o.inf, k, c),
                                |k| real(&o.inf_dx, k, c),
                            );
                            st.damping_inf_u1[s][j][c] += f1.im;
                            st.force_inf_u2[s][j][c] += f2.re;
                        }
                    }
                }
                for iw in 0..nw {
                    let omega = radiation_omega[iw];
                    if speed {
                        // per unit motion of mode j at speed: F = −ρ[ω² I + iωU(C·I − X) +
                        // U² C·X] with I, X this node's vectors of the unit-velocity
                        // potentials and of their x-derivatives (A = Re F/ω², B = Im F/ω)
                        let at = |list: &[[C64; 3]], j: usize| list[(iw * na + a) * 6 + j];
                        let st = speed_terms.as_mut().expect("speed terms at speed");
                        let w2 = omega * omega;
                        for j in 0..6 {
                            for c in 0..3 {
                                let [f0, f1, f2] = speed_force_parts(
                                    rho,
                                    omega,
                                    j,
                                    |k| at(&o.rad, k)[c],
                                    |k| at(&o.rad_dx, k)[c],
                                );
                                let f = f0 + u * f1 + u * u * f2;
                                nodal.added_mass[iw][s][j][c] += f.re / w2;
                                nodal.damping[iw][s][j][c] += f.im / omega;
                                st.added_mass_u0[iw][s][j][c] += f0.re / w2;
                                st.damping_u0[iw][s][j][c] += f0.im / omega;
                                st.added_mass_u1[iw][s][j][c] += f1.re / w2;
                                st.damping_u1[iw][s][j][c] += f1.im / omega;
                                st.added_mass_u2[iw][s][j][c] += f2.re / w2;
                                st.damping_u2[iw][s][j][c] += f2.im / omega;
                            }
                        }
                    } else {
                        for i in 0..6 {
                            let v = o.rad[(iw * na + a) * 6 + i];
                            for c in 0..3 {
                                nodal.added_mass[iw][s][i][c] += -rho * v[c].re;
                                nodal.damping[iw][s][i][c] += -omega * rho * v[c].im;
                            }
                        }
                    }
                    for ib in 0..nb {
                        let d = o.diff[(iw * nb + ib) * na + a];
                        let h = o.fk[(iw * nb + ib) * na + a];
                        let td = &mut nodal.diffraction[iw][ib][s];
                        for c in 0..3 {
                            td[c] += d[c];
                        }
                        let th = &mut nodal.froude_krylov[iw][ib][s];
                        for c in 0..3 {
                            th[c] += h[c];
                        }
                    }
                }
            }
            for iw in 0..nw {
                for i in 0..6 {
                    for j in 0..6 {
                        rigid_rad[iw][i][j] += o.rigid_rad[iw][i][j];
                        if speed {
                            rigid_rad_dx[iw][i][j] += o.rigid_rad_dx[iw][i][j];
                        }
                    }
                }
            }
            for k in 0..nw * nb {
                for j in 0..6 {
                    rigid_diff[k][j] += o.rigid_diff[k][j];
                    rigid_fk[k][j] += o.rigid_fk[k][j];
                }
            }
            for i in 0..6 {
                for j in 0..6 {
                    rigid_inf[i][j] += o.rigid_inf[i][j];
                }
            }
        }
        done += chunk.len();
        progress(done, total);
    }

    let mut added_mass = vec![[[0.0; 6]; 6]; nw];
    let mut damping = vec![[[0.0; 6]; 6]; nw];
    for iw in 0..nw {
        let omega = radiation_omega[iw];
        for i in 0..6 {
            for j in 0..6 {
                if speed {
                    let [f0, f1, f2] = speed_force_parts(
                        rho,
                        omega,
                        j,
                        |k| rigid_rad[iw][k][i],
                        |k| rigid_rad_dx[iw][k][i],
                    );
                    let f = f0 + u * f1 + u * u * f2;
                    added_mass[iw][i][j] = f.re / (omega * omega);
                    damping[iw][i][j] = f.im / omega;
                } else {
                    // rigid_rad is [radiating][influenced]; the coefficients [force][motion]
                    added_mass[iw][i][j] = -rho * rigid_rad[iw][j][i].re;
                    damping[iw][i][j] = -omega * rho * rigid_rad[iw][j][i].im;
                }
            }
        }
    }
    let mut added_mass_inf = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            added_mass_inf[i][j] = -rho * rigid_inf[j][i];
        }
    }
    let mut diffraction = ComplexArray::zeros(nw, nb);
    let mut froude_krylov = ComplexArray::zeros(nw, nb);
    for iw in 0..nw {
        for ib in 0..nb {
            for j in 0..6 {
                diffraction.set(iw, ib, j, rigid_diff[iw * nb + ib][j]);
                froude_krylov.set(iw, ib, j, rigid_fk[iw * nb + ib][j]);
            }
        }
    }
    let mut struct_coefficients = RigidCoefficients {
        rotation_center: r.rotation_center,
        omega: r.omega.clone(),
        radiation_omega: r.radiation_omega.clone(),
        wavenumber: r.wavenumber.clone(),
        heading_deg: r.heading_deg.clone(),
        added_mass,
        damping,
        added_mass_inf,
        diffraction,
        froude_krylov,
        speed_m_s: u,
        speed_terms: None,
    };
    nodal.speed = speed_terms;
    // the speed parts of the FEM mesh's coefficients: the nodal ones summed, as
    // NodalCoefficients::integrated does from a stored file
    struct_coefficients.speed_terms = nodal.integrated(position).speed_terms;
    Ok(Transfer {
        nodal,
        struct_coefficients,
        hydro_coefficients: RigidCoefficients::from_results(r),
        points,
        projection,
        wetted_faces: faces.len(),
    })
}
