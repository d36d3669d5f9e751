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

pub mod reconstruct;

/// Complex amplitude type of the crate.
pub use crate::bem::kernel::C64;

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
    /// Headings (deg), as in the hydro database.
    pub heading_deg: Vec<f64>,
    /// Point about which the rotational modes act (m, model frame).
    pub reference_model: [f64; 3],
    /// Nodal added mass at infinite frequency `a_nj(∞)`: `[node][mode][xyz]` (N per m/s²
    /// or per rad/s²).
    pub added_mass_inf: Vec<ModeForces>,
    /// Nodal added mass `a_nj(ω)`: `[freq][node][mode][xyz]`.
    pub added_mass: Vec<Vec<ModeForces>>,
    /// Nodal damping `b_nj(ω)`: `[freq][node][mode][xyz]` (N per m/s or per rad/s).
    pub damping: Vec<Vec<ModeForces>>,
    /// Nodal diffraction force per unit wave amplitude: `[freq][heading][node][xyz]` (N/m).
    pub diffraction: Vec<Vec<Vec<[C64; 3]>>>,
    /// Nodal Froude–Krylov force per unit wave amplitude (linear incident pressure on
    /// the mean wetted surface): `[freq][heading][node][xyz]` (N/m).
    pub froude_krylov: Vec<Vec<Vec<[C64; 3]>>>,
}
