//! Time-domain seakeeping: Cummins' equation with nonlinear Froude–Krylov and
//! hydrostatic forces on the FEM outer shell, linear radiation and diffraction from the
//! frequency domain (Tuitman, Sireta, Malenica and Bosman 2009), fixed-step RK4.
//!
//! ## Frames
//!
//! - **Earth frame**: z up, z = 0 the calm water (DESIGN §3).
//! - **Body frame**: fixed to the ship, origin at the CG, axes parallel to the earth axes
//!   when the ship is in its balanced position (the model axes turned by the balance
//!   heel and trim; the model axes themselves for a level ship). [`IntegrationSurface`]
//!   points and the inertia tensor of [`Ship`] are in these axes.
//! - **Motions** (the state and the CSV): the CG displacement from its balanced position
//!   `p = (surge, sway, heave)` in the earth frame (m) and the Euler angles
//!   `Θ = (roll, pitch, yaw)` (rad) of the body frame, `R = R_z(ψ) R_y(θ) R_x(φ)` (body →
//!   earth; [`frames`], which matches [`crate::hydrostatics::FloatingPosition`]'s
//!   `R_y(trim) R_x(heel)` at yaw 0).
//!
//! ## Equation of motion
//!
//! The state is `(p, Θ, u = ṗ, ω_b)` with ω_b the angular velocity in body axes, plus the
//! radiation state-space states. Newton for the CG in the earth frame and Euler's
//! equation about the CG in body axes, written in earth axes, with the linear
//! coefficients acting on the earth-frame 6-velocity `ν = (u, R ω_b)`:
//!
//! ```text
//! ṗ = u,   Θ̇ = T(Θ) ω_b,
//! m u̇ + A∞_tt u̇ + A∞_tr R ω̇_b                   = F
//! R I_b ω̇_b + A∞_rt u̇ + A∞_rr R ω̇_b            = M − R (ω_b × I_b ω_b)
//! (F, M) = F_diff + F_FK + F_hs + F_grav + F_visc + F_constraint − μ,   μ = ∫ K(t−τ) ν(τ) dτ
//! ```
//!
//! (forces in earth axes, moments about the CG). So `(M + A∞) ν̇ + μ = F` holds in the
//! earth (mean-position) frame for small angles, and the coefficients are rotated
//! exactly for large ones: A∞ and K act on `ν` (whose angular part is `ω_e = R ω_b`, with
//! `ω̇_e = R ω̇_b`), and their forces are earth-axis forces, turned into body axes
//! (`F_b = Rᵀ F_e`) for the output. One 6×6 LU per stage. The radiation memory is either
//! the convolution of Ogilvie's K(t) with the history of ν, consistent at the RK4 stages
//! ([`crate::radiation::RadiationConvolution`]), or the per-coupling state-space models
//! of [`crate::radiation::statespace`] whose states are integrated with the motion
//! ([`RadiationMethod`]).
//!
//! ## Forces
//!
//! - **Gravity** `(0, 0, −m g)`, no moment about the CG.
//! - **Froude–Krylov and hydrostatics**, [`FroudeKrylov::Nonlinear`]: the incident-wave
//!   pressure with its hydrostatic extension above z = 0, integrated on the
//!   instantaneous wetted [`IntegrationSurface`] ([`surface`]; its head is evaluated by a
//!   Taylor series about anchored sums, or exactly). [`FroudeKrylov::Linear`]: the
//!   buoyancy at rest minus `C ξ` with `ξ = (p, Θ)` and the linear Froude–Krylov force of
//!   [`LinearHydro`].
//! - **Diffraction** `Re Σ_j a_j e^{iφ_j} X_diff(ω_j, β_j) e^{i k_j (x cos β_j + y sin β_j)} e^{−iω_j t}`
//!   with `(x, y)` the horizontal displacement of the CG from its mean position: the
//!   phase of each wave component at the ship's position (the coefficients' phase is
//!   referred to the earth origin); the same for the linear Froude–Krylov force.
//! - **Radiation** (output): `−A∞ ν̇ − μ`.
//! - **Forward speed** (a database at speed U, [`hydro::SpeedRadiation`]): the frame
//!   moves with the ship's mean position along +x; the waves are seen from it
//!   ([`crate::waves::WaveField::seen_moving_at`]: each component's phase turns at its
//!   encounter frequency, amplitude, wavenumber and direction stay the earth's), so the
//!   nonlinear Froude–Krylov and hydrostatic pressures and the excitation phases are
//!   taken at the moving ship; μ gains the speed terms: `U B₁(∞) ν`, the U¹ memory of
//!   ν and the U² memory of the displacement ξ = (p, Θ) with its limit `Z∞ ξ`, each
//!   kernel from the imaginary part of its transform.
//! - **Viscous roll damping** (optional): `−b₁ p − b₂ |p| p` about the body x axis.
//! - **Surge, sway, yaw** ([`Constraint`]): free, a soft spring to the mean position, or
//!   prescribed from their frequency-domain response by a Lagrange multiplier (the
//!   multiplier is the constraint force of the output).
//!
//! ## Output
//!
//! [`TimeSeries`]: per step the motions, their first and second derivatives, the body
//! angular velocity and acceleration (kept for the load transfer) and every force
//! component in body axes; [`TimeSeries::write_csv`] writes DESIGN §4's columns.

pub mod frames;
pub mod hydro;
pub mod output;
pub mod sim;
pub mod surface;

pub use hydro::{LinearHydro, SpeedRadiation};
pub use output::{ForceSample, RunStats, Sample, TimeSeries};
pub use sim::{
    Constraint, FroudeKrylov, Progress, RadiationMethod, RunEstimate, Ship, SimulationParams,
    check_mass_matrix, estimate, simulate,
};
pub use surface::{
    HeadMethod, IntegrationSurface, PressureForces, PressureIntegrator, taylor_grid_nodes,
};

/// Errors of the time-domain simulation, with the facts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeDomainError {
    /// The caller asked the run to stop ([`sim::SimulationParams::cancel`]).
    #[error("cancelled")]
    Cancelled,
    /// The linear coefficients are inconsistent.
    #[error("linear hydrodynamic data: {what}")]
    BadHydro {
        /// What is wrong.
        what: &'static str,
    },
    /// A parameter is out of range.
    #[error("{what} out of range: {value}")]
    BadParameter {
        /// Which (with its unit).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The nonlinear mode needs an integration surface.
    #[error("the nonlinear Froude–Krylov mode needs an integration surface")]
    NoSurface,
    /// The radiation memory could not be built.
    #[error(transparent)]
    Radiation(#[from] crate::radiation::RadiationError),
    /// The motion blew up: a state became NaN or infinite, or a motion left every
    /// physical bound (a translation of more than 1000 km, an Euler angle of more than 10
    /// turns), so that the rest of the run would be meaningless. The run stops there.
    #[error(
        "the simulation diverged at t = {t_s} s: {what} (time step too long for the system, \
         or a sea or a mass that the linear model cannot carry)"
    )]
    Diverged {
        /// Time of the first bad step (s).
        t_s: f64,
        /// What went wrong (`heave = NaN`, `roll = 1.2e4 rad`).
        what: String,
    },
    /// A wave's heading lies outside the database's headings (which are interpolated,
    /// never extrapolated).
    #[error(
        "a wave heading of {heading_deg}° lies outside the database's headings {headings_deg:?} \
         (deg): add it to the database"
    )]
    HeadingOutsideDatabase {
        /// The wave's heading (deg).
        heading_deg: f64,
        /// The database's headings (deg, sorted).
        headings_deg: Vec<f64>,
    },
    /// The rigid-body system `M + A∞` cannot be solved for the accelerations.
    #[error(
        "the rigid-body system M + A∞ is {what} (smallest eigenvalue of its symmetric part \
         {eigenvalue:.3e} against the largest {largest:.3e}, along {dofs}): check the masses \
         and inertias of the model"
    )]
    MassMatrix {
        /// `singular` or `indefinite`.
        what: &'static str,
        /// The smallest eigenvalue of the symmetric part (kg, kg·m²).
        eigenvalue: f64,
        /// The largest.
        largest: f64,
        /// The dofs its eigenvector lives on (`heave, pitch`).
        dofs: String,
    },
    /// The stored samples and the wave grid would not fit in the memory that is
    /// available ([`sim::estimate`], [`crate::bem::cpu::available_memory_bytes`]).
    #[error(
        "the time domain needs about {:.1} GB ({steps} steps stored, a wave grid of {grid_nodes} nodes × {components} components), {:.1} GB of memory is available: a shorter duration, a longer time step or fewer wave components",
        *needed_bytes as f64 / 1e9,
        *available_bytes as f64 / 1e9
    )]
    NotEnoughMemory {
        /// Time steps of the run.
        steps: usize,
        /// Wave components.
        components: usize,
        /// Nodes of the Taylor grid (0 without one).
        grid_nodes: usize,
        /// The estimate (bytes).
        needed_bytes: u64,
        /// What the machine has free (bytes).
        available_bytes: u64,
    },
}

impl TimeDomainError {
    /// Whether the run diverged (a result that does not pass, rather than bad input).
    pub fn is_divergence(&self) -> bool {
        matches!(self, TimeDomainError::Diverged { .. })
    }
}
