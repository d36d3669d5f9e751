//! Pressures of the linear problem on the FEM mesh, and nodal force coefficients
//! (DESIGN.md §5, "Transfer coefficients").
//!
//! The boundary-value problem is solved on the hydro mesh ([`crate::bem`]); its source
//! strengths give the pressure anywhere in the fluid. This module evaluates that pressure
//! at the Gauss points of the wetted FEM outer shell ([`crate::hull`]) and integrates it
//! with the element shape functions into forces on the FEM nodes, per radiation mode,
//! frequency and heading: the *nodal force coefficients* ([`NodalCoefficients`]). At an
//! instant of a time-domain run, the nodal coefficients and the wave components and
//! velocity history give the nodal linear hydrodynamic loads.
//!
//! ## Conventions of the coefficients
//!
//! - Time dependence `exp(−iωt)` (crate convention); modes surge … yaw along the axes of
//!   the earth frame of the balanced position, about [`NodalCoefficients::reference_model`]
//!   (the CG for a model), rotations in rad.
//! - Forces are stored per node in the **model frame** (N per unit of the mode or of the
//!   wave amplitude). A level ship has model axes = earth axes; a heeled or trimmed one
//!   has the forces rotated back from the earth frame by the balanced position.
//! - Radiation is stored in real form: the radiation force on a node for a mode motion
//!   `x_j(t)` is `−a_nj(ω) ẍ_j − b_nj(ω) ẋ_j`, so that summed over the nodes, `a` and `b`
//!   give the columns of A(ω) and B(ω) integrated over the FEM mesh.
//! - Diffraction and Froude–Krylov (linear incident pressure on the mean wetted surface)
//!   are complex, per unit wave amplitude, with the wave phase referred to the origin of
//!   the earth frame (as [`crate::bem::results::HydroResults`]).
//!
//! ## Use
//!
//! [`transfer()`] takes the hull ([`crate::hull::extract_hull`]), the balanced floating
//! position, the BEM mesh the solution was computed on and the [`crate::bem::solve::Solution`]
//! (whose rotation centre, frequencies and headings it keeps) and returns a [`Transfer`]:
//! the [`NodalCoefficients`], the rigid-body coefficients integrated over the FEM mesh
//! ("struct") beside the solution's own ("hydro"), and the projection figures
//! ([`points`]). [`storage`] writes and reads the coefficients as a binary file
//! (`formats/transfer.md`); [`crate::report::vtu::write_projection_vtu`] draws the projection for ParaView.
//!
//! ```no_run
//! # fn f(hull: &seaload::hull::Hull, position: &seaload::hydrostatics::FloatingPosition,
//! #      mesh: &seaload::bem::mesh::BemMesh, solution: &seaload::bem::solve::Solution)
//! #      -> Result<(), Box<dyn std::error::Error>> {
//! use seaload::transfer::{TransferOptions, storage, transfer};
//! let t = transfer(hull, position, mesh, solution, &TransferOptions::default(), &|_, _| {})?;
//! for row in t.comparison() {
//!     println!("{} {:.2e}", row.name, row.rel);
//! }
//! let mut file = std::io::BufWriter::new(std::fs::File::create("ship.transfer.bin")?);
//! storage::write(&t.nodal, storage::Precision::F32, &mut file)?;
//! # Ok(()) }
//! ```

pub mod coefficients;
pub mod points;
pub mod reconstruct;
pub mod storage;

pub use coefficients::{
    ComparisonRow, RigidCoefficients, Transfer, TransferError, TransferOptions, compare, transfer,
};
pub use points::{ProjectionStats, WetPoint};

/// Complex amplitude type of the crate.
pub use crate::bem::kernel::C64;

use crate::bem::results::ComplexArray;
use crate::model::Id;

/// Forces on one node for the six rigid-body modes: `[mode][xyz]` (model frame).
pub type ModeForces = [[f64; 3]; 6];

/// Nodal force coefficients (module docs for the conventions).
///
/// Arrays over nodes are in the order of [`NodalCoefficients::nodes`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NodalCoefficients {
    /// Node ids of the wetted FEM nodes, ascending.
    pub nodes: Vec<Id>,
    /// Frequencies (rad/s), as in the hydro database.
    pub omega_rad_s: Vec<f64>,
    /// The wavenumber k (rad/m) of each frequency, as in the hydro database: the one the
    /// excitation's phases were made with. Empty (a file of format version 1): the
    /// excitation is interpolated between frequencies without a phase reference
    /// ([`crate::waves::excitation`]).
    pub wavenumber_rad_m: Vec<f64>,
    /// Headings (deg), as in the hydro database.
    pub heading_deg: Vec<f64>,
    /// The encounter frequencies (rad/s) of the radiation coefficients (`added_mass`,
    /// `damping`, the speed terms) when they are not `omega_rad_s`: the database's
    /// [`crate::bem::results::HydroResults::radiation_omega`] (a solve at speed that
    /// shared its grid with the wave pairs; in the file from version 3). Empty otherwise
    /// ([`NodalCoefficients::radiation_grid`]).
    pub radiation_omega_rad_s: Vec<f64>,
    /// Point about which the rotational modes act (m, model frame).
    pub reference_model: [f64; 3],
    /// The point (m, earth frame, horizontal) the excitation's phases are referred to
    /// while interpolating between frequencies and headings: `reference_model` in the
    /// earth frame of the balanced position, as [`NodalCoefficients::integrated`] gives
    /// it, so that the interpolated nodal forces sum to the interpolated rigid-body force.
    pub phase_reference_earth_m: [f64; 2],
    /// Node positions (m, model frame), in the order of `nodes` (added by the transfer:
    /// the lever arms of [`NodalCoefficients::resultant_model`]).
    pub positions_model: Vec<[f64; 3]>,
    /// Nodal added mass at infinite frequency `a_nj(∞)`: `[node][mode][xyz]` (N per m/s²
    /// or per rad/s²).
    pub added_mass_inf: Vec<ModeForces>,
    /// Nodal added mass `a_nj(ω)`: `[freq][node][mode][xyz]`, at the radiation grid's
    /// frequencies.
    pub added_mass: Vec<Vec<ModeForces>>,
    /// Nodal damping `b_nj(ω)`: `[freq][node][mode][xyz]` (N per m/s or per rad/s).
    pub damping: Vec<Vec<ModeForces>>,
    /// Nodal diffraction force per unit wave amplitude: `[freq][heading][node][xyz]` (N/m).
    pub diffraction: Vec<Vec<Vec<[C64; 3]>>>,
    /// Nodal Froude–Krylov force per unit wave amplitude (linear incident pressure on
    /// the mean wetted surface): `[freq][heading][node][xyz]` (N/m).
    pub froude_krylov: Vec<Vec<Vec<[C64; 3]>>>,
    /// At forward speed: the nodal radiation split by powers of the speed, as the
    /// database's [`crate::bem::results::SpeedTerms`] (in the file from version 3, formats/
    /// transfer.md; `None` at zero speed).
    pub speed: Option<NodalSpeedTerms>,
}

/// The nodal radiation coefficients at forward speed split by powers of U: per node the
/// counterpart of [`crate::bem::results::SpeedTerms`] (`[freq][node][mode][xyz]`, the
/// grid's encounter frequencies; `added_mass = u0 + U u1 + U² u2`, damping alike), so
/// that the load cases at speed can give each part the time domain's memory of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NodalSpeedTerms {
    /// U (m/s).
    pub speed_m_s: f64,
    /// Zero-speed added mass.
    pub added_mass_u0: Vec<Vec<ModeForces>>,
    /// Zero-speed damping.
    pub damping_u0: Vec<Vec<ModeForces>>,
    /// U¹ added mass per m/s.
    pub added_mass_u1: Vec<Vec<ModeForces>>,
    /// U¹ damping per m/s.
    pub damping_u1: Vec<Vec<ModeForces>>,
    /// U² added mass per (m/s)².
    pub added_mass_u2: Vec<Vec<ModeForces>>,
    /// U² damping per (m/s)².
    pub damping_u2: Vec<Vec<ModeForces>>,
    /// B₁(∞) per m/s, `[node][mode][xyz]`.
    pub damping_inf_u1: Vec<ModeForces>,
    /// `lim ω²A₂` per (m/s)², `[node][mode][xyz]`.
    pub force_inf_u2: Vec<ModeForces>,
}

impl NodalCoefficients {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The frequencies (rad/s) of `added_mass[w]`, `damping[w]` and the speed terms:
    /// `radiation_omega_rad_s`, or `omega_rad_s` when that is empty.
    pub fn radiation_grid(&self) -> &[f64] {
        crate::bem::results::radiation_grid_or(&self.radiation_omega_rad_s, &self.omega_rad_s)
    }

    /// Bytes the coefficient arrays take in memory (f64 and complex f64):
    /// `N·(8·6·3·(1 + 2·nw) + 16·3·2·nw·nb)` plus the ids and positions.
    pub fn memory_bytes(&self) -> u64 {
        let n = self.nodes.len() as u64;
        let nw = self.omega_rad_s.len() as u64;
        let nb = self.heading_deg.len() as u64;
        n * (4 + 24 + 8 * 18 * (1 + 2 * nw) + 16 * 3 * 2 * nw * nb)
    }

    /// The rigid-body coefficients of the FEM mesh rebuilt from the nodal ones: every
    /// nodal force summed with its moment about [`NodalCoefficients::reference_model`]
    /// ([`NodalCoefficients::resultant_model`]) and turned from the balanced model axes
    /// into the earth axes by `position` (the balanced floating position the transfer was
    /// made for). Equals [`Transfer::struct_coefficients`] to round-off (the elements are
    /// isoparametric), so it gives the same from a stored coefficient file.
    pub fn integrated(
        &self,
        position: &crate::hydrostatics::FloatingPosition,
    ) -> RigidCoefficients {
        let r = position.rotation();
        let r = r.matrix();
        let to_earth = |v: [C64; 6]| -> [C64; 6] {
            let mut out = [C64::new(0.0, 0.0); 6];
            for blk in [0, 3] {
                for i in 0..3 {
                    for j in 0..3 {
                        out[blk + i] += v[blk + j] * r[(i, j)];
                    }
                }
            }
            out
        };
        let real = |v: [f64; 6]| to_earth(v.map(|x| C64::new(x, 0.0))).map(|z| z.re);
        let nw = self.omega_rad_s.len();
        let nb = self.heading_deg.len();
        // the resultant of mode j's nodal forces is column j: [force][motion]
        let matrix = |column: &dyn Fn(usize) -> [f64; 6]| -> [[f64; 6]; 6] {
            let cols: [[f64; 6]; 6] = std::array::from_fn(column);
            std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
        };
        // the rigid-body matrix of one set of nodal mode forces, and of one per frequency
        let rigid = |per_node: &[ModeForces]| -> [[f64; 6]; 6] {
            matrix(&|i| real(self.resultant_model(|a| per_node[a][i])))
        };
        let per_frequency = |x: &[Vec<ModeForces>]| -> Vec<[[f64; 6]; 6]> {
            x.iter().map(|per_node| rigid(per_node)).collect()
        };
        let added_mass_inf = rigid(&self.added_mass_inf);
        let added_mass = per_frequency(&self.added_mass);
        let damping = per_frequency(&self.damping);
        let mut diffraction = ComplexArray::zeros(nw, nb);
        let mut froude_krylov = ComplexArray::zeros(nw, nb);
        for w in 0..nw {
            for b in 0..nb {
                let d = to_earth(self.resultant_model(|a| self.diffraction[w][b][a]));
                let h = to_earth(self.resultant_model(|a| self.froude_krylov[w][b][a]));
                for j in 0..6 {
                    diffraction.set(w, b, j, d[j]);
                    froude_krylov.set(w, b, j, h[j]);
                }
            }
        }
        let speed_terms = self
            .speed
            .as_ref()
            .map(|st| crate::bem::results::SpeedTerms {
                added_mass_u0: per_frequency(&st.added_mass_u0),
                damping_u0: per_frequency(&st.damping_u0),
                added_mass_u1: per_frequency(&st.added_mass_u1),
                damping_u1: per_frequency(&st.damping_u1),
                added_mass_u2: per_frequency(&st.added_mass_u2),
                damping_u2: per_frequency(&st.damping_u2),
                damping_inf_u1: rigid(&st.damping_inf_u1),
                force_inf_u2: rigid(&st.force_inf_u2),
            });
        let c = position.to_earth(&nalgebra::Point3::from(self.reference_model));
        RigidCoefficients {
            rotation_center: [c.x, c.y, c.z],
            omega: self.omega_rad_s.clone(),
            radiation_omega: self.radiation_omega_rad_s.clone(),
            wavenumber: self.wavenumber_rad_m.clone(),
            heading_deg: self.heading_deg.clone(),
            added_mass,
            damping,
            added_mass_inf,
            diffraction,
            froude_krylov,
            speed_m_s: self.speed.as_ref().map_or(0.0, |st| st.speed_m_s),
            speed_terms,
        }
    }

    /// The resultant `[F, M]` (model axes, moments about
    /// [`NodalCoefficients::reference_model`]) of nodal forces `force(node index)` (model
    /// frame): `F = Σ f_a`, `M = Σ (x_a − c) × f_a`.
    pub fn resultant_model<T, F>(&self, force: F) -> [T; 6]
    where
        T: Copy
            + Default
            + std::ops::Add<Output = T>
            + std::ops::Mul<f64, Output = T>
            + std::ops::Sub<Output = T>,
        F: Fn(usize) -> [T; 3],
    {
        let mut out = [T::default(); 6];
        let c = self.reference_model;
        for (a, p) in self.positions_model.iter().enumerate() {
            let f = force(a);
            let r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            out[0] = out[0] + f[0];
            out[1] = out[1] + f[1];
            out[2] = out[2] + f[2];
            out[3] = out[3] + (f[2] * r[1] - f[1] * r[2]);
            out[4] = out[4] + (f[0] * r[2] - f[2] * r[0]);
            out[5] = out[5] + (f[1] * r[0] - f[0] * r[1]);
        }
        out
    }
}
