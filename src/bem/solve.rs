//! The frequency-domain solve: per frequency one assembly and, per system, one solve of
//! all right-hand sides (6 radiation modes, every heading's diffraction) at once: a dense
//! LU (faer, in place), or GMRES on large systems without lid ([`LinearSolver`]); then the
//! forces, `A(∞)`, and the RAOs.
//!
//! ## Problems solved (conventions of lib.rs, `exp(−iωt)`)
//!
//! - **Radiation**, mode `i` at unit velocity: `∂φ_i/∂n = n_i` on the hull (the
//!   generalised normal, [`crate::bem::assembly::mode_normals`]), 0 on the lid. The
//!   pressure `p = iωρφ_i` gives `F_j = −∫ p n_j dS = −iωρ I_ij`, `I_ij = ∫ φ_i n_j dS`, so
//!   with `F = (iωA − B)·(velocity)`: `A_ij = −ρ Re I_ij`, `B_ij = −ωρ Im I_ij`.
//! - **Diffraction**, heading β: incident potential
//!   `φ₀ = −(i g/ω) e^{kz} e^{ik(x cosβ + y sinβ)}` (unit amplitude), `∂φ_d/∂n = −∂φ₀/∂n`,
//!   `F_d = −iωρ ∫ φ_d n dS`; Froude–Krylov `F_FK = −∫ p₀ n dS`, `p₀ = iωρφ₀`.
//! - **Lid** (irregular frequencies, the extended boundary condition as Capytaine applies
//!   it): lid panels on z = 0 carry sources like the hull and their collocation rows
//!   impose `∂φ/∂n = 0` on the interior side of the lid: normal down, jump term `1` (the
//!   source and its free-surface image coincide; [`crate::bem::assembly`]), the wave
//!   term's logarithm integrated over the panel; the right-hand sides are 0 there and the
//!   forces integrate the hull only. On a 16 × 8 × 4 box barge the spike at the first
//!   irregular frequency (`ω² = gκ coth κT`, `κ = π√(1/L² + 1/B²)`) is gone and the
//!   results with a lid match Capytaine's with the same lid to 8e-4; lid on and off differ
//!   by the discretisation error of the two integral equations (first order in the panel
//!   size, as much in Capytaine: B11 at 3.5 rad/s 4.2 % on that mesh, 2.4 % with the panels
//!   halved; tests/bem.rs).
//! - **Symmetry** (port/starboard, rotation centre on y = 0): surge, heave, pitch are
//!   symmetric problems, sway, roll, yaw antisymmetric; the diffraction condition is split
//!   into its symmetric and antisymmetric parts `u± = (u(x) ± u(x'))/2`, `σ = σ⁺ + σ⁻` on
//!   the half `y ≥ 0` and `σ⁺ − σ⁻` on its image.
//! - **Limits**: ω = 0 in the frequency list is the limit ω → 0 (`G = −(1/4π)(1/r + 1/r₁)`,
//!   B = 0, diffraction 0; deep water only); `A(∞)` is solved with
//!   `G = −(1/4π)(1/r − 1/r₁)` in deep water, with the sea-bed images added in finite
//!   depth ([`crate::bem::green::finite_depth_limit`]).
//! - **Finite depth** ([`SolveOptions::depth`]): `k₀` from `ω² = g k₀ tanh k₀h`, the
//!   Green function of [`crate::bem::green::finite_depth`] (its free-surface logarithm
//!   integrated like the deep one, the sea-bed image by one point per panel), the incident
//!   wave `φ₀ = −(ig/ω) cosh k₀(z+h)/cosh k₀h e^{ik₀(x cosβ + y sinβ)}` in the
//!   Froude–Krylov force and the diffraction condition. Above `k₀h = 100`
//!   ([`crate::bem::green::finite_depth::MAX_KH`]) the deep function is used; below
//!   `k₀h = 0.01` the solve fails. The body must lie above the sea bed. Checked against
//!   Capytaine on a truncated cylinder down to kh = 0.1 and against the deep solve
//!   (tests/bem.rs).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::linalg::lu::partial_pivoting::solve::{
    solve_in_place, solve_in_place_scratch, solve_transpose_in_place,
    solve_transpose_in_place_scratch,
};
use faer::{Mat, Par, c32};
use nalgebra::{Matrix6, Point3, Vector6};

use crate::bem::assembly::{
    Geometry, Projections, RankineCache, Surface, assemble_into_with, rankine_cache,
};
use crate::bem::checks::{Warning, check};
use crate::bem::cpu::ClearVectorState;
use crate::bem::green::finite_depth::{FiniteDepth, MAX_KH, wavenumber as wavenumber_of};
use crate::bem::green::rankine::RankineOptions;
use crate::bem::kernel::{C64, DeepWater, FiniteDepthInfinite, FiniteDepthWater};
use crate::bem::mesh::BemMesh;
use crate::bem::panel::Panel;
use crate::bem::results::{ComplexArray, HydroResults, Hydrostatics, SpeedTerms};

/// Whether to keep the ω-independent Rankine matrices between frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RankineStorage {
    /// Keep them when the total stays within [`SolveOptions::memory_limit_bytes`].
    Auto,
    /// Always keep them (8·N² bytes, 4·N² with symmetry).
    Cache,
    /// Recompute them at every frequency.
    Recompute,
}

/// Parameters of a solve.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Water density (kg/m³), > 0.
    pub rho: f64,
    /// Acceleration of gravity (m/s²), > 0.
    pub g: f64,
    /// Rotation centre of the modes, earth frame (m); on y = 0 for a symmetric mesh.
    pub rotation_center: Point3<f64>,
    /// Angular frequencies (rad/s), finite and ≥ 0 (0: the ω → 0 limit).
    pub omegas: Vec<f64>,
    /// Headings (degrees, from +x towards +y).
    pub headings_deg: Vec<f64>,
    /// Worker threads for assembly and LU (0: rayon's default).
    pub threads: usize,
    /// Stops the solve between frequencies ([`SolveError::Cancelled`]) once set.
    pub cancel: crate::cancel::CancelFlag,
    /// Integrate the free-surface logarithm of the wave term over near panels (default
    /// true; needed with a lid). False is the plain one-point rule of Capytaine.
    pub surface_log: bool,
    /// Rankine-matrix storage policy.
    pub rankine_storage: RankineStorage,
    /// Memory the dense matrices may take (bytes); a larger need is a warning.
    pub memory_limit_bytes: u64,
    /// Options of the Rankine integrals (exact within 7 radii, multipole beyond).
    pub rankine: RankineOptions,
    /// Precision of the LU (default [`Precision::Mixed`]).
    pub precision: Precision,
    /// Water depth (m), finite and > 0; `None` (the default) for deep water.
    pub depth: Option<f64>,
    /// Linear solver of the systems (default [`LinearSolver::Auto`]).
    pub linear_solver: LinearSolver,
    /// Also solve the zero-frequency limit (φ's image of sign +1 in z = 0, deep water
    /// only) for [`HydroResults::added_mass_zero`], the `PER = −1` block of the WAMIT
    /// `.1` file that OpenFAST's HydroDyn needs: one more system, as A(∞). Default false;
    /// ignored in finite depth (whose ω → 0 limit is not implemented) and when ω = 0 is
    /// among the frequencies (its added mass is taken).
    pub zero_frequency_limit: bool,
    /// Forward speed U (m/s, ≥ 0) of the ship along +x: the encounter-frequency approach
    /// ([`crate::bem::results`]). Default 0; U = 0 is the zero-speed solve, unchanged.
    pub speed_m_s: f64,
    /// At speed, solve the radiation at the wave pairs' encounter frequencies instead of
    /// the grid's, when that is possible: one heading whose encounter frequencies are
    /// positive and increasing along the grid ([`shares_encounter_grid`]; head and bow
    /// seas, and following seas below `ω = g/(2U cos β)`). Each solve then serves a pair's
    /// diffraction and the radiation at its `|ω_e|`: one solve per frequency instead of
    /// two, and the radiation covers every pair's encounter frequency. The database then
    /// says where its radiation coefficients are ([`HydroResults::radiation_omega`]).
    /// Default false (the radiation on the grid itself); ignored where not possible.
    pub encounter_radiation_grid: bool,
}

/// Whether a solve at `speed_m_s` of the frequencies `omegas` (rad/s) and headings
/// `headings_deg` can take the pairs' encounter frequencies as its radiation grid
/// ([`SolveOptions::encounter_radiation_grid`]): a positive speed, one heading, and the
/// encounter frequencies of the grid positive and strictly increasing.
pub fn shares_encounter_grid(
    omegas: &[f64],
    headings_deg: &[f64],
    speed_m_s: f64,
    g: f64,
    depth: Option<f64>,
) -> bool {
    let [b] = headings_deg else {
        return false;
    };
    if speed_m_s.is_nan() || speed_m_s <= 0.0 || omegas.is_empty() {
        return false;
    }
    let we: Vec<f64> = omegas
        .iter()
        .map(|&w| {
            let k = incident_wavenumber(w, g, depth).0;
            encounter_omega(w, k, speed_m_s, b.to_radians())
        })
        .collect();
    we[0] > 0.0 && we.windows(2).all(|p| p[1] > p[0] * (1.0 + SAME_FREQUENCY))
}

/// The encounter frequency `ω_e = ω − k U cos β` (rad/s, signed) of a wave of angular
/// frequency `omega` (rad/s) and wavenumber `k` (1/m) propagating towards `beta_rad`
/// (seaload's heading, 180° = head seas) for a ship moving along +x at `speed_m_s`.
pub fn encounter_omega(omega: f64, k: f64, speed_m_s: f64, beta_rad: f64) -> f64 {
    if speed_m_s == 0.0 {
        omega
    } else {
        omega - k * speed_m_s * beta_rad.cos()
    }
}

/// The wavenumber (1/m) of the incident wave at `omega` (rad/s): `ω²/g` in deep water, the
/// root `k₀` of `ω² = g k₀ tanh k₀h` in water of depth `h`, and (as the solve does) with
/// the vertical profile of finite depth only while `k₀h ≤ MAX_KH`.
fn incident_wavenumber(omega: f64, g: f64, depth: Option<f64>) -> (f64, Option<f64>) {
    let nu = omega * omega / g;
    match depth {
        Some(h) if omega > 0.0 && wavenumber_of(nu, h) * h <= MAX_KH => {
            (wavenumber_of(nu, h), Some(h))
        }
        _ => (nu, None),
    }
}

/// A 6×6 coefficient matrix, `[i][j]`.
type Matrix6x6 = [[f64; 6]; 6];

/// Relative tolerance within which two encounter frequencies are one solve.
const SAME_FREQUENCY: f64 = 1e-12;

/// The speed terms of the radiation potentials: the potential of unit motion in mode `j`
/// at speed U is `ψ_j = −iω_e ψ⁰_j + U Σ_k SPEED_MODES[j][k] ψ⁰_k`, `ψ⁰_k` the potential of
/// unit velocity (`∂ψ⁰_k/∂n = n_k`): the body condition `∂ψ_j/∂n = −iω_e n_j − U (∂d_j/∂x)·n`
/// with `d_j` the displacement field of mode j, `(∂d/∂x)·n = −n_z` for pitch (heave's
/// normal) and `n_y` for yaw (sway's).
const SPEED_MODES: [(usize, usize, f64); 2] = [(4, 2, 1.0), (5, 1, -1.0)];

/// The radiation force of unit motion of mode `j` at `omega` (rad/s) on one force
/// component, split by powers of the speed, `[F₀, F₁ per m/s, F₂ per (m/s)²]`, from that
/// component of the integrals of the unit-velocity potentials `i_of(k)` (`∫ψ⁰_k n dS`, or a
/// node's share of it) and of their x-derivatives `x_of(k)`, with the pressure
/// `p = ρ(iω_e ψ + U ∂ψ/∂x)`: `F = −ρ[ω² I_j + iωU ((C·I)_j − X_j) + U² (C·X)_j]`,
/// `(C·I)_j = Σ_k C_jk I_k` ([`SPEED_MODES`]). The one formula of the BEM's coefficients
/// and of the transfer's nodal ones.
pub(crate) fn speed_force_parts(
    rho: f64,
    omega: f64,
    j: usize,
    i_of: impl Fn(usize) -> C64,
    x_of: impl Fn(usize) -> C64,
) -> [C64; 3] {
    let (mut ci, mut cx) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for &(_, k, c) in SPEED_MODES.iter().filter(|m| m.0 == j) {
        ci += c * i_of(k);
        cx += c * x_of(k);
    }
    [
        -rho * omega * omega * i_of(j),
        -rho * C64::new(0.0, omega) * (ci - x_of(j)),
        -rho * cx,
    ]
}

/// The radiation force `F[i][j]` on mode `i` per unit motion of mode `j` at `omega`
/// (rad/s) split by powers of the speed ([`speed_force_parts`]), from the integrals
/// `I[j][i] = ∫ψ⁰_j n_i dS` and `X[j][i] = ∫∂ψ⁰_j/∂x n_i dS` (radiating, influenced).
fn radiation_force_parts(
    rho: f64,
    omega: f64,
    i_int: &[[C64; 6]; 6],
    x_int: &[[C64; 6]; 6],
) -> [[[C64; 6]; 6]; 3] {
    let mut out = [[[C64::new(0.0, 0.0); 6]; 6]; 3];
    for i in 0..6 {
        for j in 0..6 {
            let f = speed_force_parts(rho, omega, j, |k| i_int[k][i], |k| x_int[k][i]);
            for (part, v) in out.iter_mut().zip(f) {
                part[i][j] = v;
            }
        }
    }
    out
}

/// [`radiation_force_parts`] summed at speed `u` (m/s).
fn radiation_force_at_speed(
    rho: f64,
    omega: f64,
    u: f64,
    i_int: &[[C64; 6]; 6],
    x_int: &[[C64; 6]; 6],
) -> [[C64; 6]; 6] {
    let [f0, f1, f2] = radiation_force_parts(rho, omega, i_int, x_int);
    std::array::from_fn(|i| std::array::from_fn(|j| f0[i][j] + u * f1[i][j] + u * u * f2[i][j]))
}

/// `(Re F/ω², Im F/ω)`: added mass and damping of a radiation force per unit motion.
fn coefficients_of(f: &[[C64; 6]; 6], omega: f64) -> ([[f64; 6]; 6], [[f64; 6]; 6]) {
    (
        std::array::from_fn(|i| std::array::from_fn(|j| f[i][j].re / (omega * omega))),
        std::array::from_fn(|i| std::array::from_fn(|j| f[i][j].im / omega)),
    )
}

/// How the dense systems are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearSolver {
    /// GMRES ([`crate::bem::gmres`]) on systems of at least [`GMRES_MIN_UNKNOWNS`]
    /// unknowns without lid, to the residual the LU's refinement reaches (10⁻¹⁰), falling
    /// back to the LU when it does not converge within about the cost of the LU (the LU
    /// then also takes the remaining frequencies of that symmetry class: the higher
    /// frequencies converge more slowly). The LU ([`Precision`]) on smaller systems and
    /// on systems with lid rows. Measured: GMRES converges in 8–9 iterations on the
    /// benchmark hemispheres, in 18–38 on the frigate fixture without lid (3082 panels,
    /// 1541 unknowns a system, where about 15 break even with the LU), and in 23–55 with
    /// its lid (2551 unknowns), never paying there.
    Auto,
    /// Always the LU.
    Lu,
}

/// Systems from this size on are solved by GMRES under [`LinearSolver::Auto`]. Measured
/// on the benchmark hemispheres (`cargo bench --bench bem -- --breakdown`): GMRES takes 8–9
/// iterations to 10⁻¹¹, 0.034 s for 1500 unknowns against 0.065–0.095 s for the mixed LU,
/// 0.22 s for 3000 against 0.45–0.73 s; near 1000 unknowns the two cost about the same.
pub const GMRES_MIN_UNKNOWNS: usize = 1000;

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            rho: 1025.0,
            g: 9.81,
            rotation_center: Point3::origin(),
            omegas: Vec::new(),
            headings_deg: vec![180.0],
            threads: 0,
            cancel: crate::cancel::CancelFlag::default(),
            surface_log: true,
            rankine_storage: RankineStorage::Auto,
            memory_limit_bytes: 16 << 30,
            rankine: RankineOptions::default(),
            precision: Precision::Mixed,
            depth: None,
            linear_solver: LinearSolver::Auto,
            zero_frequency_limit: false,
            speed_m_s: 0.0,
            encounter_radiation_grid: false,
        }
    }
}

/// The body's own dynamics for the RAOs, about the rotation centre.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDynamics {
    /// Rigid-body mass matrix (kg, kg·m, kg·m²).
    pub mass_matrix: [[f64; 6]; 6],
    /// Hydrostatic (and any other linear) restoring matrix (N/m, N, N·m/rad).
    pub stiffness: [[f64; 6]; 6],
    /// External linear damping added to B (kg/s, …), e.g. a roll damping.
    pub external_damping: [[f64; 6]; 6],
    /// Hydrostatics to copy into the results.
    pub hydrostatics: Option<Hydrostatics>,
}

impl BodyDynamics {
    /// The dynamics of a ship floating at its balanced position, about its CG: the 6×6
    /// mass matrix of its nodal-mass model turned into earth axes (`diag(R, R) M diag(R,
    /// R)ᵀ`, R the balanced rotation), the balance's hydrostatic stiffness and
    /// hydrostatics, no external damping.
    pub fn floating(
        masses: &crate::model::mass::MassModel,
        balance: &crate::hydrostatics::BalanceResult,
    ) -> BodyDynamics {
        let cg_model = masses.properties().cg_model;
        let r = *balance.position.rotation().matrix();
        let mut t = Matrix6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        let m = t * masses.rigid_body_matrix(cg_model) * t.transpose();
        let h = &balance.hydrostatics;
        BodyDynamics {
            mass_matrix: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            stiffness: balance.hydrostatic_stiffness,
            external_damping: [[0.0; 6]; 6],
            hydrostatics: Some(Hydrostatics {
                volume: h.volume_m3,
                cob: h.cob_earth.coords.into(),
                waterplane_area: h.waterplane_area_m2,
                stiffness: balance.hydrostatic_stiffness,
            }),
        }
    }
}

/// What can stop a solve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The caller asked the solve to stop ([`SolveOptions::cancel`]).
    #[error("cancelled")]
    Cancelled,
    /// No hull panels.
    #[error("the mesh has no hull panels")]
    EmptyMesh,
    /// A panel the solver cannot take (above the water, repeated).
    #[error(transparent)]
    Panel(#[from] crate::bem::mesh::MeshPanelError),
    /// A frequency that is negative, infinite or NaN.
    #[error("invalid angular frequency {omega} rad/s (must be finite and >= 0)")]
    InvalidOmega {
        /// The value given.
        omega: f64,
    },
    /// Symmetry needs the rotation centre in the plane of symmetry.
    #[error("port/starboard symmetry needs the rotation centre on y = 0, not y = {y} m")]
    CenterOffSymmetryPlane {
        /// The y of the rotation centre (m).
        y: f64,
    },
    /// The LU met a zero pivot.
    #[error("singular BEM system at omega = {omega} rad/s ({})", if cause.is_empty() { "overlapping panels?" } else { cause.as_str() })]
    Singular {
        /// The frequency (rad/s; infinite for the A(∞) problem).
        omega: f64,
        /// What the mesh checks found wrong before the solve ([`crate::bem::checks`]:
        /// inward normals, normals that disagree), or empty.
        cause: String,
    },
    /// A water depth that is not positive and finite.
    #[error("invalid water depth {depth} m (must be finite and > 0)")]
    InvalidDepth {
        /// The value given.
        depth: f64,
    },
    /// The mesh reaches below the sea bed.
    #[error("the mesh reaches z = {z} m, below the sea bed at z = -{depth} m")]
    BelowSeaBed {
        /// The lowest vertex height (m).
        z: f64,
        /// The depth (m).
        depth: f64,
    },
    /// The finite-depth Green function cannot be set up at this frequency (k₀h outside
    /// its range, or ω = 0, whose finite-depth limit is not implemented).
    #[error("finite depth {depth} m at omega = {omega} rad/s: {reason}")]
    FiniteDepth {
        /// The frequency (rad/s).
        omega: f64,
        /// The depth (m).
        depth: f64,
        /// Why.
        reason: String,
    },
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Threads(String),
    /// A forward speed that is negative or not finite.
    #[error(
        "invalid forward speed {speed_m_s} m/s (must be finite and >= 0; a ship going astern is not modelled)"
    )]
    InvalidSpeed {
        /// The value given (m/s).
        speed_m_s: f64,
    },
    /// A frequency that cannot be solved at forward speed: ω = 0, or a wave pair whose
    /// encounter frequency is zero (the ship riding with the wave: no radiation problem).
    #[error("at forward speed {speed_m_s} m/s, omega = {omega} rad/s{}: {reason}", heading_deg.map_or(String::new(), |b| format!(", heading {b} deg")))]
    Encounter {
        /// The absolute frequency (rad/s).
        omega: f64,
        /// The heading (degrees), when a pair.
        heading_deg: Option<f64>,
        /// The speed (m/s).
        speed_m_s: f64,
        /// Why.
        reason: String,
    },
    /// The dense matrices and stored source strengths would not fit in the memory that
    /// is available ([`memory_needed_bytes`], [`crate::bem::cpu::available_memory_bytes`]).
    #[error(
        "the BEM needs about {:.1} GB for {unknowns} unknowns (dense matrices and source strengths), {:.1} GB of memory is available: use fewer panels",
        *needed_bytes as f64 / 1e9,
        *available_bytes as f64 / 1e9
    )]
    NotEnoughMemory {
        /// Panels solved for (hull and lid, the half of a symmetric mesh).
        unknowns: usize,
        /// The estimate (bytes).
        needed_bytes: u64,
        /// What the machine has free (bytes).
        available_bytes: u64,
    },
}

/// The memory (bytes) a solve needs besides the Rankine cache: `systems` complex f64
/// matrices of `unknowns`² entries (16 bytes), the complex f32 copy of the mixed LU (8
/// bytes an entry, when `precision` is mixed and the system large enough), and the
/// stored source strengths of every problem on the whole body (`whole_panels`: twice the
/// unknowns of a symmetric mesh) for the `frequencies` and the A(∞) problem: six
/// radiation problems and one diffraction problem per heading, 16 bytes each. Saturates
/// instead of overflowing.
pub fn memory_needed_bytes(
    unknowns: usize,
    systems: usize,
    whole_panels: usize,
    frequencies: usize,
    headings: usize,
    precision: Precision,
) -> u64 {
    let n = unknowns as u128;
    let mut bytes = 16 * n * n * systems as u128;
    if precision == Precision::Mixed && unknowns >= MIXED_MIN_UNKNOWNS {
        bytes += 8 * n * n;
    }
    bytes += 16 * whole_panels as u128 * (6 + headings as u128) * (frequencies as u128 + 1);
    u64::try_from(bytes).unwrap_or(u64::MAX)
}

/// Source strengths of every solved problem, on every panel of the whole body, so that
/// the potential and the pressure can be evaluated anywhere in the fluid
/// ([`crate::bem::field`]).
#[derive(Debug, Clone)]
pub struct SourceStrengths {
    /// The source panels of the whole body: hull and lid of the (half) mesh, then their
    /// mirror images with symmetry.
    pub panels: Vec<Panel>,
    /// Number of hull panels among the first half (with symmetry) or all.
    pub n_hull: usize,
    /// Angular frequencies (rad/s), as in the results.
    pub omega: Vec<f64>,
    /// Wavenumbers (1/m), as in the results: the incident wave's.
    pub wavenumber: Vec<f64>,
    /// The wavenumber (1/m) of the Green function of each radiation source set `[w]`
    /// (`wavenumber` but where the radiation is at the pairs' encounter frequencies, whose
    /// frequencies the results hold: [`HydroResults::radiation_grid`]).
    pub radiation_wavenumber: Vec<f64>,
    /// Radiation sources `[w][mode][panel]` per unit velocity of the mode (m/s per m/s).
    pub radiation: Vec<[Vec<C64>; 6]>,
    /// Diffraction sources `[w][heading][panel]` per unit wave amplitude.
    pub diffraction: Vec<Vec<Vec<C64>>>,
    /// Radiation sources at ω = ∞ `[mode][panel]` (real).
    pub radiation_inf: [Vec<f64>; 6],
    /// Whether the free-surface logarithm is integrated over near panels.
    pub surface_log: bool,
    /// Water depth (m) of the solve, `None` for deep water. With a depth, `wavenumber`
    /// holds `k₀` of `ω² = g k₀ tanh k₀h`, and the sources belong to the finite-depth
    /// Green function: [`crate::bem::field`] evaluates the deep-water one and is not yet
    /// valid for them.
    pub depth: Option<f64>,
    /// Forward speed (m/s) of the solve. At speed the radiation sources `[w]` are those at
    /// the encounter frequency of the results' radiation grid (per unit velocity, without
    /// the speed terms) and the diffraction sources `[w][b]` belong to the Green function of the pair's
    /// `|ω_e|` (wavenumber in `diffraction_wavenumber`), conjugated where `ω_e < 0`.
    pub speed_m_s: f64,
    /// The wavenumber (1/m) of the Green function of each diffraction source set `[w][b]`
    /// (= `wavenumber[w]` at zero speed).
    pub diffraction_wavenumber: Vec<Vec<f64>>,
    /// The encounter frequency (rad/s, signed) of each pair `[w][b]` (`omega[w]` at zero
    /// speed); where it is negative the diffraction sources are those of the conjugate
    /// problem.
    pub encounter_omega: Vec<Vec<f64>>,
}

/// Everything a solve returns.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The database (DESIGN.md §4 keys).
    pub results: HydroResults,
    /// The source strengths of every problem.
    pub sources: SourceStrengths,
    /// The checks made before solving.
    pub warnings: Vec<Warning>,
    /// Bytes of the dense matrices (system matrices and Rankine cache) at the peak.
    pub matrix_bytes: u64,
    /// How the systems were solved.
    pub linear_solves: LinearSolveStats,
}

/// How many systems (one per frequency and symmetry class, and the `A(∞)` ones) each
/// linear solver took.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinearSolveStats {
    /// Systems solved by GMRES.
    pub gmres: usize,
    /// Fewest and most GMRES iterations of those (0, 0 without any).
    pub gmres_iterations: (usize, usize),
    /// Systems solved by an LU (including GMRES's fallbacks).
    pub lu: usize,
    /// Of those, the systems GMRES gave up on.
    pub gmres_fallbacks: usize,
}

impl LinearSolveStats {
    fn add(&mut self, solver: Solved) {
        match solver {
            Solved::Gmres(it) => {
                self.gmres_iterations = if self.gmres == 0 {
                    (it, it)
                } else {
                    (
                        self.gmres_iterations.0.min(it),
                        self.gmres_iterations.1.max(it),
                    )
                };
                self.gmres += 1;
            }
            Solved::Lu { after_gmres } => {
                self.lu += 1;
                self.gmres_fallbacks += usize::from(after_gmres);
            }
        }
    }
}

/// How one system was solved.
#[derive(Debug, Clone, Copy)]
enum Solved {
    Gmres(usize),
    Lu { after_gmres: bool },
}

/// The panels most likely to make a BEM system singular, for its error: pairs whose
/// centres nearly coincide (within 1e-3 of the smaller panel's radius: overlapping or
/// folded panels, whose influence rows are nearly equal), and the thinnest panels (area
/// over radius² below 1e-4: slivers); at most 5 of each, with their centres (earth frame)
/// and 1-based numbers in the mesh's hull panels.
fn suspect_panels(mesh: &BemMesh) -> Option<String> {
    let hull = &mesh.hull;
    let at = |k: usize| {
        let c = hull[k].centroid;
        format!("panel {} at ({:.3}, {:.3}, {:.3}) m", k + 1, c.x, c.y, c.z)
    };
    let mut order: Vec<usize> = (0..hull.len()).collect();
    order.sort_by(|&a, &b| hull[a].centroid.x.total_cmp(&hull[b].centroid.x));
    let mut pairs = Vec::new();
    'outer: for (i, &a) in order.iter().enumerate() {
        for &b in &order[i + 1..] {
            let close = 1e-3 * hull[a].radius.min(hull[b].radius);
            if hull[b].centroid.x - hull[a].centroid.x > close {
                break;
            }
            if (hull[b].centroid - hull[a].centroid).norm() <= close {
                pairs.push(format!("{} and {} coincide", at(a.min(b)), at(a.max(b))));
                if pairs.len() == 5 {
                    break 'outer;
                }
            }
        }
    }
    let mut thin: Vec<(f64, usize)> = hull
        .iter()
        .enumerate()
        .map(|(k, p)| (p.area / (p.radius * p.radius).max(f64::MIN_POSITIVE), k))
        .filter(|(r, _)| *r < 1e-4)
        .collect();
    thin.sort_by(|a, b| a.0.total_cmp(&b.0));
    let slivers: Vec<String> = thin
        .iter()
        .take(5)
        .map(|(r, k)| {
            format!(
                "{} is a sliver (area {r:.1e} of its radius squared)",
                at(*k)
            )
        })
        .collect();
    let all: Vec<String> = pairs.into_iter().chain(slivers).collect();
    (!all.is_empty()).then(|| format!("suspect panels: {}", all.join(", ")))
}

/// Modes of the symmetric (`s = +1`) and antisymmetric systems.
const EVEN: [usize; 3] = [0, 2, 4];
const ODD: [usize; 3] = [1, 3, 5];

/// Solve the radiation and diffraction problems of `mesh` at every frequency of
/// `options`, with `A(∞)`. `progress(done, total)` is called after each frequency
/// (`total` = frequencies + 1 for `A(∞)`). With `dynamics`, the RAOs are computed.
/// A mesh with panels above the water or a repeated panel is refused before anything
/// else ([`crate::bem::mesh::mesh_defects`]).
pub fn solve(
    mesh: &BemMesh,
    options: &SolveOptions,
    dynamics: Option<&BodyDynamics>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Solution, SolveError> {
    if mesh.hull.is_empty() {
        return Err(SolveError::EmptyMesh);
    }
    crate::bem::mesh::mesh_defects(mesh)?;
    for &w in &options.omegas {
        if !w.is_finite() || w < 0.0 {
            return Err(SolveError::InvalidOmega { omega: w });
        }
    }
    let u = options.speed_m_s;
    if !(u.is_finite() && u >= 0.0) {
        return Err(SolveError::InvalidSpeed { speed_m_s: u });
    }
    if u > 0.0 {
        for &w in &options.omegas {
            let encounter = |reason: &str, heading_deg| SolveError::Encounter {
                omega: w,
                heading_deg,
                speed_m_s: u,
                reason: reason.into(),
            };
            if w == 0.0 {
                return Err(encounter(
                    "the omega -> 0 limit is zero-speed only (the speed terms grow as 1/omega_e^2)",
                    None,
                ));
            }
            let k = incident_wavenumber(w, options.g, options.depth).0;
            for &b in &options.headings_deg {
                let we = encounter_omega(w, k, u, b.to_radians());
                if we.abs() <= 1e-9 * w {
                    return Err(encounter(
                        &format!(
                            "the encounter frequency is {we:.3e} rad/s: the ship rides with the wave and no radiation problem exists; leave this frequency out"
                        ),
                        Some(b),
                    ));
                }
            }
        }
    }
    if let Some(h) = options.depth {
        if !(h.is_finite() && h > 0.0) {
            return Err(SolveError::InvalidDepth { depth: h });
        }
        let lowest = mesh
            .hull
            .iter()
            .flat_map(|p| p.vertices().iter().map(|v| v.z))
            .fold(f64::INFINITY, f64::min);
        if lowest < -h {
            return Err(SolveError::BelowSeaBed {
                z: lowest,
                depth: h,
            });
        }
        if let Some(&w) = options.omegas.iter().find(|&&w| w == 0.0) {
            return Err(SolveError::FiniteDepth {
                omega: w,
                depth: h,
                reason: "the omega -> 0 limit is not implemented in finite depth".into(),
            });
        }
    }
    let geo = Geometry::new(mesh, options.rotation_center, options.rankine);
    if geo.symmetric() && options.rotation_center.y.abs() > 1e-12 {
        return Err(SolveError::CenterOffSymmetryPlane {
            y: options.rotation_center.y,
        });
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if options.threads > 0 {
        pool = pool.num_threads(crate::bem::cpu::worker_threads(options.threads));
    }
    let pool = pool
        .build()
        .map_err(|e| SolveError::Threads(e.to_string()))?;
    let threads = pool.current_num_threads();
    let n = geo.len();
    let ns = geo.signs().len();
    // complex f64 systems (16 bytes an entry) and, for mixed precision, one f32 copy (8)
    // shared by the systems in turn; in u128 so that no mesh overflows the count
    let n2 = (n as u128) * (n as u128);
    let copy = options.precision == Precision::Mixed && n >= MIXED_MIN_UNKNOWNS;
    let saturate = |b: u128| u64::try_from(b).unwrap_or(u64::MAX);
    let system_bytes = saturate(16 * n2 * ns as u128 + if copy { 8 * n2 } else { 0 });
    let cache_bytes = saturate(8 * n2 * ns as u128);
    // refuse before allocating what the machine does not have (faer aborts otherwise)
    let needed = memory_needed_bytes(
        n,
        ns,
        mesh.hull.len() * if geo.symmetric() { 2 } else { 1 },
        options.omegas.len(),
        options.headings_deg.len(),
        options.precision,
    );
    let available = crate::bem::cpu::available_memory_bytes();
    let use_cache = match options.rankine_storage {
        RankineStorage::Cache => true,
        RankineStorage::Recompute => false,
        RankineStorage::Auto => {
            system_bytes.saturating_add(cache_bytes) <= options.memory_limit_bytes
                && available.is_none_or(|a| needed.saturating_add(cache_bytes) <= a)
        }
    };
    let matrix_bytes = system_bytes.saturating_add(if use_cache { cache_bytes } else { 0 });
    let needed = needed.saturating_add(if use_cache { cache_bytes } else { 0 });
    if let Some(available) = available.filter(|&a| needed > a) {
        return Err(SolveError::NotEnoughMemory {
            unknowns: n,
            needed_bytes: needed,
            available_bytes: available,
        });
    }
    let warnings = check(mesh, options, system_bytes);

    pool.install(|| {
        let cache = use_cache.then(|| rankine_cache(&geo));
        solve_all(
            &geo,
            mesh,
            options,
            dynamics,
            progress,
            cache.as_ref(),
            threads,
        )
    })
    .map_err(|e| match e {
        SolveError::Singular { omega, .. } => SolveError::Singular {
            omega,
            cause: warnings
                .iter()
                .filter(|w| {
                    matches!(
                        w,
                        Warning::NonPositiveVolume { .. } | Warning::InconsistentNormals { .. }
                    )
                })
                .map(|w| w.to_string())
                .chain(suspect_panels(mesh))
                .collect::<Vec<_>>()
                .join("; "),
        },
        e => e,
    })
    .map(|(results, sources, linear_solves)| Solution {
        results,
        sources,
        warnings,
        matrix_bytes,
        linear_solves,
    })
}

fn solve_all(
    geo: &Geometry,
    mesh: &BemMesh,
    options: &SolveOptions,
    dynamics: Option<&BodyDynamics>,
    progress: &(dyn Fn(usize, usize) + Sync),
    cache: Option<&RankineCache>,
    threads: usize,
) -> Result<(HydroResults, SourceStrengths, LinearSolveStats), SolveError> {
    let nw = options.omegas.len();
    let nb = options.headings_deg.len();
    let (rho, g) = (options.rho, options.g);
    let u = options.speed_m_s;
    let with_x = u > 0.0;
    let zero6 = [[0.0; 6]; 6];
    let mut added_mass = vec![zero6; nw];
    let mut damping = vec![zero6; nw];
    let mut added_mass_encounter = vec![vec![zero6; nb]; nw];
    let mut damping_encounter = vec![vec![zero6; nb]; nw];
    let mut fk = ComplexArray::zeros(nw, nb);
    let mut diff = ComplexArray::zeros(nw, nb);
    let mut exc = ComplexArray::zeros(nw, nb);
    let mut src_rad: Vec<[Vec<C64>; 6]> = (0..nw)
        .map(|_| std::array::from_fn(|_| Vec::new()))
        .collect();
    let mut src_diff: Vec<Vec<Vec<C64>>> = vec![vec![Vec::new(); nb]; nw];
    let mut diffraction_wavenumber = vec![vec![0.0; nb]; nw];
    let mut wavenumber = vec![0.0; nw];
    // the encounter frequency and Green wavenumber of each radiation solve `[w]`
    let mut radiation_omega = options.omegas.clone();
    let mut radiation_wavenumber = vec![0.0; nw];
    let shared = with_x
        && options.encounter_radiation_grid
        && shares_encounter_grid(&options.omegas, &options.headings_deg, u, g, options.depth);
    // at speed, the (A, B) of the U⁰, U¹, U² parts on the grid
    let mut speed_parts = (
        vec![(zero6, zero6); if with_x { nw } else { 0 }],
        vec![(zero6, zero6); if with_x { nw } else { 0 }],
        vec![(zero6, zero6); if with_x { nw } else { 0 }],
    );
    let par = if threads > 1 {
        Par::rayon(threads)
    } else {
        Par::Seq
    };
    let depth = options.depth;

    // the solves: one per frequency of the grid (the radiation grid, in the encounter
    // frequency at speed) and, at speed, one per other |ω_e| of a wave pair
    struct Job {
        omega: f64,
        grid: Option<usize>,
        pairs: Vec<(usize, usize)>,
    }
    let mut encounter = vec![vec![0.0; nb]; nw];
    let mut jobs: Vec<Job> = options
        .omegas
        .iter()
        .enumerate()
        .map(|(iw, &w)| Job {
            omega: w,
            grid: Some(iw),
            pairs: if with_x {
                Vec::new()
            } else {
                (0..nb).map(|ib| (iw, ib)).collect()
            },
        })
        .collect();
    for (iw, &w) in options.omegas.iter().enumerate() {
        let k = incident_wavenumber(w, g, depth).0;
        for (ib, &b) in options.headings_deg.iter().enumerate() {
            let we = encounter_omega(w, k, u, b.to_radians());
            encounter[iw][ib] = we;
            if shared {
                // the one pair of this frequency is solved with its radiation
                let job = &mut jobs[iw];
                job.omega = we;
                job.pairs.push((iw, ib));
                radiation_omega[iw] = we;
                continue;
            }
            if !with_x {
                continue;
            }
            let target = we.abs();
            match jobs
                .iter_mut()
                .find(|j| (j.omega - target).abs() <= SAME_FREQUENCY * target)
            {
                Some(j) => j.pairs.push((iw, ib)),
                None => jobs.push(Job {
                    omega: target,
                    grid: None,
                    pairs: vec![(iw, ib)],
                }),
            }
        }
    }
    let total = jobs.len() + 1;

    let mut work = Workspace::new(geo.len(), geo.signs().len(), options.precision);
    let mut stats = LinearSolveStats::default();
    for (done, job) in jobs.iter().enumerate() {
        if options.cancel.is_cancelled() {
            return Err(SolveError::Cancelled);
        }
        let omega = job.omega;
        let nu = omega * omega / g;
        let deep = DeepWater {
            k: nu,
            surface_log: options.surface_log,
        };
        // finite depth: the tabulated function while k₀h ≤ MAX_KH, deep water beyond
        // (k₀ = ν to e^{−2·MAX_KH} there)
        let finite = match depth {
            Some(h) if omega > 0.0 && wavenumber_of(nu, h) * h <= MAX_KH => Some(
                FiniteDepth::new(omega, h, g)
                    .map(|green| FiniteDepthWater {
                        green,
                        surface_log: options.surface_log,
                    })
                    .map_err(|e| SolveError::FiniteDepth {
                        omega,
                        depth: h,
                        reason: e.to_string(),
                    })?,
            ),
            _ => None,
        };
        let k = finite.as_ref().map_or(nu, |f| f.green.k0());
        // the vertical profile of the incident wave: finite depth only with the finite
        // Green function
        let profile_depth = finite.as_ref().map(|f| f.green.depth());
        if let Some(iw) = job.grid {
            radiation_wavenumber[iw] = k;
            // the incident wave's, when the solve is at the pair's encounter frequency
            wavenumber[iw] = if shared {
                incident_wavenumber(options.omegas[iw], g, depth).0
            } else {
                k
            };
        }
        let surface = match (&finite, omega > 0.0) {
            (Some(f), _) => Surface::Wave(f),
            (None, true) => Surface::Wave(&deep),
            (None, false) => Surface::Limit { image_sign: 1.0 },
        };
        // the incident waves at their absolute frequency and wavenumber; at zero speed
        // those of this solve
        let waves: Vec<Incident> = job
            .pairs
            .iter()
            .map(|&(iw, ib)| Incident {
                omega: options.omegas[iw],
                k: if with_x {
                    incident_wavenumber(options.omegas[iw], g, depth)
                } else {
                    (k, profile_depth)
                },
                beta: options.headings_deg[ib].to_radians(),
                conjugate: encounter[iw][ib] < 0.0,
            })
            .collect();
        let proj = assemble_into_with(geo, surface, cache, &mut work.k, with_x);
        let out = solve_systems(
            geo,
            &mut work,
            proj,
            omega,
            g,
            &waves,
            par,
            options.linear_solver,
        )?;
        out.solved.iter().for_each(|&x| stats.add(x));
        let mut am = zero6;
        let mut bd = zero6;
        if with_x {
            let f =
                radiation_force_at_speed(rho, omega, u, &out.rad_integrals, &out.rad_x_integrals);
            (am, bd) = coefficients_of(&f, omega);
            if let Some(iw) = job.grid {
                let parts =
                    radiation_force_parts(rho, omega, &out.rad_integrals, &out.rad_x_integrals);
                let coef = parts.map(|f| coefficients_of(&f, omega));
                speed_parts.0[iw] = coef[0];
                speed_parts.1[iw] = coef[1];
                speed_parts.2[iw] = coef[2];
            }
        } else {
            // [force][motion]: the integrals are [radiating][influenced]
            for i in 0..6 {
                for j in 0..6 {
                    am[i][j] = -rho * out.rad_integrals[j][i].re;
                    bd[i][j] = -omega * rho * out.rad_integrals[j][i].im;
                }
            }
        }
        let SystemOutput {
            rad_sources,
            diff_sources,
            diff_integrals,
            diff_x_integrals,
            ..
        } = out;
        for (p, (&(iw, ib), wave)) in job.pairs.iter().zip(&waves).enumerate() {
            added_mass_encounter[iw][ib] = am;
            damping_encounter[iw][ib] = bd;
            let f = froude_krylov(geo, rho, g, wave.k, wave.beta);
            for j in 0..6 {
                // p = ρ(iω_e φ_d + U ∂φ_d/∂x), F = −∫ p n dS; back from the conjugate problem
                let mut d = C64::new(0.0, -omega * rho) * diff_integrals[p][j];
                if with_x {
                    d -= rho * u * diff_x_integrals[p][j];
                }
                if wave.conjugate {
                    d = d.conj();
                }
                fk.set(iw, ib, j, f[j]);
                diff.set(iw, ib, j, d);
                exc.set(iw, ib, j, f[j] + d);
            }
            diffraction_wavenumber[iw][ib] = k;
        }
        for (p, v) in diff_sources.into_iter().enumerate() {
            let (iw, ib) = job.pairs[p];
            src_diff[iw][ib] = v;
        }
        if let Some(iw) = job.grid {
            added_mass[iw] = am;
            damping[iw] = bd;
            src_rad[iw] = rad_sources;
        }
        progress(done + 1, total);
    }

    if options.cancel.is_cancelled() {
        return Err(SolveError::Cancelled);
    }
    // A(∞): φ = 0 on z = 0, and with a sea bed its images; a system of its own for GMRES
    work.gmres_allowed.fill(true);
    let bed = depth.map(|h| FiniteDepthInfinite { depth_m: h });
    let surface = match &bed {
        Some(b) => Surface::Wave(b),
        None => Surface::Limit { image_sign: -1.0 },
    };
    let proj = assemble_into_with(geo, surface, None, &mut work.k, with_x);
    let out = solve_systems(
        geo,
        &mut work,
        proj,
        f64::INFINITY,
        g,
        &[],
        par,
        options.linear_solver,
    )?;
    out.solved.iter().for_each(|&x| stats.add(x));
    let mut added_mass_inf = zero6;
    let mut damping_inf = zero6;
    for i in 0..6 {
        for j in 0..6 {
            added_mass_inf[i][j] = -rho * out.rad_integrals[j][i].re;
        }
    }
    let mut speed_inf = (zero6, zero6);
    if with_x {
        // B(∞) = lim Im F/ω = −ρU Re(C·I − X) (the U¹ part of F over ω; I, X real at ∞)
        // and lim ω²A₂ = −ρ Re(C·X) (the U² part, ω-independent)
        let [_, f1, f2] = radiation_force_parts(rho, 1.0, &out.rad_integrals, &out.rad_x_integrals);
        for i in 0..6 {
            for j in 0..6 {
                speed_inf.0[i][j] = f1[i][j].im;
                speed_inf.1[i][j] = f2[i][j].re;
                damping_inf[i][j] = u * f1[i][j].im;
            }
        }
    }
    let speed_terms = with_x.then(|| {
        let split =
            |v: &[(Matrix6x6, Matrix6x6)]| -> (Vec<_>, Vec<_>) { v.iter().copied().unzip() };
        let (a0, b0) = split(&speed_parts.0);
        let (a1, b1) = split(&speed_parts.1);
        let (a2, b2) = split(&speed_parts.2);
        SpeedTerms {
            added_mass_u0: a0,
            damping_u0: b0,
            added_mass_u1: a1,
            damping_u1: b1,
            added_mass_u2: a2,
            damping_u2: b2,
            damping_inf_u1: speed_inf.0,
            force_inf_u2: speed_inf.1,
        }
    });
    let radiation_inf = out.rad_sources.map(|v| v.iter().map(|c| c.re).collect());

    // A(0), deep water: the image of sign +1 in z = 0 (∂φ/∂z = 0 there); zero speed
    let zero_index = options.omegas.iter().position(|&w| w == 0.0);
    let added_mass_zero = match zero_index {
        Some(w) => Some(added_mass[w]),
        None if options.zero_frequency_limit && depth.is_none() => {
            work.gmres_allowed.fill(true);
            let proj = assemble_into_with(
                geo,
                Surface::Limit { image_sign: 1.0 },
                cache,
                &mut work.k,
                false,
            );
            let out = solve_systems(
                geo,
                &mut work,
                proj,
                0.0,
                g,
                &[],
                par,
                options.linear_solver,
            )?;
            out.solved.iter().for_each(|&x| stats.add(x));
            Some(std::array::from_fn(|i| {
                std::array::from_fn(|j| -rho * out.rad_integrals[j][i].re)
            }))
        }
        None => None,
    };
    progress(total, total);

    let rao = dynamics.map(|d| {
        let mut rao = ComplexArray::zeros(nw, nb);
        for iw in 0..nw {
            for ib in 0..nb {
                let we = encounter[iw][ib];
                let (a_e, b_e) = (&added_mass_encounter[iw][ib], &damping_encounter[iw][ib]);
                let mut m = Matrix6::<C64>::zeros();
                for i in 0..6 {
                    for j in 0..6 {
                        // equation of dof i: Σ_j (…)_ij X_j, A[i][j] the force on i due to j
                        let a = d.mass_matrix[i][j] + a_e[i][j];
                        let b = b_e[i][j] + d.external_damping[i][j];
                        m[(i, j)] = C64::new(-we * we * a + d.stiffness[i][j], -we * b);
                    }
                }
                let f = Vector6::from_fn(|j, _| exc.get(iw, ib, j));
                if let Some(x) = m.lu().solve(&f) {
                    for j in 0..6 {
                        rao.set(iw, ib, j, x[j]);
                    }
                }
            }
        }
        rao
    });

    let c = options.rotation_center;
    let results = HydroResults {
        added_mass_zero,
        rho,
        g,
        depth,
        rotation_center: [c.x, c.y, c.z],
        panels: mesh.hull_panel_count(),
        lid_panels: mesh.unknowns() - mesh.hull_panel_count(),
        symmetry: geo.symmetric(),
        omega: options.omegas.clone(),
        wavenumber: wavenumber.clone(),
        heading_deg: options.headings_deg.clone(),
        speed_m_s: u,
        radiation_omega: if shared { radiation_omega } else { Vec::new() },
        added_mass,
        damping,
        added_mass_inf,
        damping_inf,
        encounter_omega: encounter,
        added_mass_encounter,
        damping_encounter,
        speed_terms,
        excitation: exc,
        froude_krylov: fk,
        diffraction: diff,
        hydrostatics: dynamics.and_then(|d| d.hydrostatics.clone()),
        mass_matrix: dynamics.map(|d| d.mass_matrix),
        rao,
    };
    let mut panels = geo.panels.clone();
    panels.extend(geo.mirrors.iter().cloned());
    let sources = SourceStrengths {
        panels,
        n_hull: geo.n_hull,
        omega: options.omegas.clone(),
        wavenumber,
        radiation_wavenumber,
        radiation: src_rad,
        diffraction: src_diff,
        radiation_inf,
        surface_log: options.surface_log,
        depth,
        speed_m_s: u,
        diffraction_wavenumber,
        encounter_omega: results.encounter_omega.clone(),
    };
    Ok((results, sources, stats))
}

/// The vertical profile of the incident wave and its z-derivative at height `z` (m):
/// `e^{kz}` in deep water (`depth` None), `cosh k(z+h)/cosh kh` in water of depth `h`
/// (written with `e^{−2k(z+h)}` so that nothing overflows).
pub fn wave_profile(k: f64, z: f64, depth: Option<f64>) -> (f64, f64) {
    let e = (k * z).exp();
    match depth {
        None => (e, k * e),
        Some(h) => {
            let zb = (-2.0 * k * (z + h)).exp();
            let d = 1.0 + (-2.0 * k * h).exp();
            (e * (1.0 + zb) / d, k * e * (1.0 - zb) / d)
        }
    }
}

/// Froude–Krylov force per unit amplitude: `−Σ p₀ n_j A` over the hull panels (both
/// halves), `p₀ = ρ g f(z) e^{ik(x cosβ + y sinβ)}`, `f` of [`wave_profile`].
fn froude_krylov(
    geo: &Geometry,
    rho: f64,
    g: f64,
    (k, depth): (f64, Option<f64>),
    beta: f64,
) -> [C64; 6] {
    let mut f = [C64::new(0.0, 0.0); 6];
    let mut add = |p: &Panel, modes: &[f64; 6]| {
        let c = p.centroid;
        let p0 = C64::from_polar(
            rho * g * wave_profile(k, c.z, depth).0,
            k * (c.x * beta.cos() + c.y * beta.sin()),
        );
        for j in 0..6 {
            f[j] -= p0 * modes[j] * p.area;
        }
    };
    for a in 0..geo.n_hull {
        add(&geo.panels[a], &geo.modes[a]);
        if geo.symmetric() {
            let m = &geo.mirrors[a];
            let modes = mirrored_modes(&geo.modes[a]);
            add(m, &modes);
        }
    }
    f
}

/// Generalised normals at the mirror image of a point: even modes keep their value, odd
/// modes change sign (rotation centre on y = 0).
fn mirrored_modes(m: &[f64; 6]) -> [f64; 6] {
    [m[0], -m[1], m[2], -m[3], m[4], -m[5]]
}

/// `−∂φ₀/∂n` at a point with normal `n` (unit amplitude, heading β), the incident
/// potential `φ₀ = −(ig/ω) f(z) e^{ik(x cosβ + y sinβ)}` with `f` of [`wave_profile`].
fn diffraction_bc(p: &Panel, g: f64, omega: f64, (k, depth): (f64, Option<f64>), beta: f64) -> C64 {
    let c = p.centroid;
    let (cb, sb) = (beta.cos(), beta.sin());
    let (f, df) = wave_profile(k, c.z, depth);
    let phase = C64::new(0.0, -g / omega) * C64::from_polar(1.0, k * (c.x * cb + c.y * sb));
    let dn = C64::new(0.0, k * (cb * p.normal.x + sb * p.normal.y)) * f + df * p.normal.z;
    -(phase * dn)
}

struct SystemOutput {
    solved: Vec<Solved>,
    rad_integrals: [[C64; 6]; 6],
    /// `∫ ∂ψ_r/∂x n_m dS` `[r][m]` (zero unless the x projections were assembled).
    rad_x_integrals: [[C64; 6]; 6],
    diff_integrals: Vec<[C64; 6]>,
    diff_x_integrals: Vec<[C64; 6]>,
    rad_sources: [Vec<C64>; 6],
    diff_sources: Vec<Vec<C64>>,
}

/// The incident wave of one diffraction problem: absolute frequency (rad/s), wavenumber
/// and the depth of its vertical profile, direction of propagation (rad), and whether the
/// problem is solved conjugated (a negative encounter frequency, solved at `|ω_e|`).
#[derive(Clone, Copy)]
struct Incident {
    omega: f64,
    k: (f64, Option<f64>),
    beta: f64,
    conjugate: bool,
}

impl Incident {
    fn bc(&self, p: &Panel, g: f64) -> C64 {
        let v = diffraction_bc(p, g, self.omega, self.k, self.beta);
        if self.conjugate { v.conj() } else { v }
    }
}

#[allow(clippy::too_many_arguments)]
fn solve_systems(
    geo: &Geometry,
    work: &mut Workspace,
    proj: Projections,
    omega: f64,
    g: f64,
    waves: &[Incident],
    par: Par,
    linear_solver: LinearSolver,
) -> Result<SystemOutput, SolveError> {
    let n = geo.len();
    let nh = geo.n_hull;
    let sym = geo.symmetric();
    let nfull = if sym { 2 * n } else { n };
    let zero = C64::new(0.0, 0.0);
    let with_diffraction = omega.is_finite() && omega > 0.0;
    let nb = if with_diffraction { waves.len() } else { 0 };
    // diffraction condition on the half and on its image
    let bc: Vec<(Vec<C64>, Vec<C64>)> = (0..nb)
        .map(|ib| {
            let wave = &waves[ib];
            let direct = (0..n)
                .map(|a| {
                    if a < nh {
                        wave.bc(&geo.panels[a], g)
                    } else {
                        zero
                    }
                })
                .collect();
            let image = if sym {
                (0..n)
                    .map(|a| {
                        if a < nh {
                            wave.bc(&geo.mirrors[a], g)
                        } else {
                            zero
                        }
                    })
                    .collect()
            } else {
                Vec::new()
            };
            (direct, image)
        })
        .collect();

    let mut rad_integrals = [[zero; 6]; 6];
    let mut rad_x_integrals = [[zero; 6]; 6];
    let mut diff_integrals = vec![[zero; 6]; waves.len()];
    let mut diff_x_integrals = vec![[zero; 6]; waves.len()];
    let mut rad_sources: [Vec<C64>; 6] = std::array::from_fn(|_| vec![zero; nfull]);
    let mut diff_sources = vec![vec![zero; nfull]; waves.len()];
    let factor = if sym { 2.0 } else { 1.0 };
    let Projections { y: ys, yx: yxs } = proj;
    let mut yxs = yxs.into_iter();

    let Workspace {
        k: mats,
        k32,
        gmres_allowed,
    } = work;
    let mut solved = Vec::new();
    for (si, (k_mat, y)) in mats.iter_mut().zip(ys).enumerate() {
        let yx = yxs.next();
        let modes: Vec<usize> = if !sym {
            (0..6).collect()
        } else if si == 0 {
            EVEN.to_vec()
        } else {
            ODD.to_vec()
        };
        let s = if si == 0 { 1.0 } else { -1.0 };
        let nrhs = modes.len() + nb;
        let mut rhs = Mat::<C64>::zeros(n, nrhs);
        for (c, &m) in modes.iter().enumerate() {
            for a in 0..nh {
                rhs[(a, c)] = C64::new(geo.modes[a][m], 0.0);
            }
        }
        for (ib, (d, im)) in bc.iter().enumerate() {
            for a in 0..n {
                rhs[(a, modes.len() + ib)] = if sym { (d[a] + s * im[a]) * 0.5 } else { d[a] };
            }
        }
        // GMRES where it pays: large systems without lid rows (LinearSolver::Auto); after
        // a give-up, the LU for the rest of this system's frequencies
        let tried = linear_solver == LinearSolver::Auto
            && n >= GMRES_MIN_UNKNOWNS
            && nh == n
            && gmres_allowed[si];
        match tried.then(|| gmres_solve(k_mat, Storage::Transposed, &mut rhs, par).ok()) {
            Some(Some(it)) => solved.push(Solved::Gmres(it)),
            gave_up => {
                gmres_allowed[si] &= gave_up.is_none();
                // the mixed LU where the workspace has the f32 copy (Precision::Mixed and
                // not a small system), the f64 LU otherwise or when the refinement fails
                let mixed = k32.as_mut().is_some_and(|k32| {
                    lu_solve_mixed_with(k_mat, Storage::Transposed, k32, &mut rhs, par).is_ok()
                });
                if !mixed {
                    lu_solve_stored(k_mat, Storage::Transposed, &mut rhs, par).map_err(|_| {
                        SolveError::Singular {
                            omega,
                            cause: String::new(),
                        }
                    })?;
                }
                solved.push(Solved::Lu { after_gmres: tried });
            }
        }
        let project = |w: &[[C64; 6]], c: usize, m: usize| -> C64 {
            let mut acc = zero;
            for b in 0..n {
                acc += w[b][m] * rhs[(b, c)];
            }
            acc * factor
        };
        // forces: I_m = factor Σ_b Y_bm σ_b, for the modes of this parity
        for (c, &r) in modes.iter().enumerate() {
            for &m in &modes {
                rad_integrals[r][m] = project(&y, c, m);
                if let Some(yx) = &yx {
                    rad_x_integrals[r][m] = project(yx, c, m);
                }
            }
            for b in 0..n {
                rad_sources[r][b] = rhs[(b, c)];
                if sym {
                    rad_sources[r][n + b] = rhs[(b, c)] * s;
                }
            }
        }
        for ib in 0..nb {
            let c = modes.len() + ib;
            for &m in &modes {
                diff_integrals[ib][m] = project(&y, c, m);
                if let Some(yx) = &yx {
                    diff_x_integrals[ib][m] = project(yx, c, m);
                }
            }
            for b in 0..n {
                diff_sources[ib][b] += rhs[(b, c)];
                if sym {
                    diff_sources[ib][n + b] += rhs[(b, c)] * s;
                }
            }
        }
    }
    Ok(SystemOutput {
        solved,
        rad_integrals,
        rad_x_integrals,
        diff_integrals,
        diff_x_integrals,
        rad_sources,
        diff_sources,
    })
}

/// The dense solve failed: a zero or non-finite pivot, or (mixed precision) a refinement
/// that did not reach its tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("dense LU solve failed (zero pivot or no convergence of the refinement)")]
pub struct LuFailed;

/// Precision of the dense factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// LU in complex f64, in place (16·N² bytes per system).
    Double,
    /// LU of a complex f32 copy, then iterative refinement with the f64 matrix until every
    /// right-hand side's residual is below 1e-10 of its norm (up to 10 steps; the solve
    /// fails over to [`Precision::Double`] if it does not converge). About twice as fast
    /// for large N; adds 8·n² bytes for one f32 copy of an n × n system.
    Mixed,
}

/// Systems smaller than this are factorised in f64 whatever [`Precision`] says: the f64
/// LU is cheap there and the f32 copy gains nothing.
const MIXED_MIN_UNKNOWNS: usize = 256;

/// The matrices of a solve, allocated once for all its frequencies: the system matrices
/// (one per symmetry class) and, for the mixed-precision LU, the complex f32 copy that is
/// factorised (one, reused by the systems in turn).
struct Workspace {
    /// `(K^s)ᵀ` of each system ([`assemble_into`], [`Storage::Transposed`]).
    k: Vec<Mat<C64>>,
    k32: Option<Mat<c32>>,
    /// Per system: GMRES has not given up on it yet in this solve (after a give-up the
    /// higher frequencies, harder still, go straight to the LU).
    gmres_allowed: Vec<bool>,
}

impl Workspace {
    fn new(n: usize, systems: usize, precision: Precision) -> Self {
        let mixed = precision == Precision::Mixed && n >= MIXED_MIN_UNKNOWNS;
        Workspace {
            k: (0..systems).map(|_| Mat::zeros(n, n)).collect(),
            k32: mixed.then(|| Mat::zeros(n, n)),
            gmres_allowed: vec![true; systems],
        }
    }
}

/// [`crate::bem::gmres::gmres`] to a true residual of 10⁻¹⁰ of each right-hand side (as
/// the refinement of [`lu_solve_mixed`]), with at most N/100 iterations (between 10 and
/// 60: about what the mixed LU of N unknowns costs, [`GMRES_MIN_UNKNOWNS`]). `rhs` is
/// unchanged on `Err`.
fn gmres_solve(
    k: &Mat<C64>,
    storage: Storage,
    rhs: &mut Mat<C64>,
    par: Par,
) -> Result<usize, crate::bem::gmres::NotConverged> {
    let max_iter = (k.nrows() / 100).clamp(10, 60);
    crate::bem::gmres::gmres(storage.view(k), rhs, 1e-11, max_iter, par)
}

/// How a system matrix is held: `K` itself, or its transpose (column-major `Kᵀ`, i.e.
/// `K` row by row), which is what the assembly writes. faer's product of a row-major
/// matrix with a few columns streams it near the memory bandwidth, 1.5–2× the speed of
/// the column-major product (3000 × 3000 by 3000 × 7 on this machine: 10–14 ms against
/// 21 ms, `cargo bench --bench bem -- --breakdown`): it is the cost of a GMRES iteration
/// and of a refinement step. The LU factorises the storage and solves with its
/// transpose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Storage {
    Direct,
    Transposed,
}

impl Storage {
    /// `K` as a view of the stored matrix.
    fn view(self, m: &Mat<C64>) -> faer::MatRef<'_, C64> {
        match self {
            Storage::Direct => m.as_ref(),
            Storage::Transposed => m.as_ref().transpose(),
        }
    }
}

/// Solve `k x = rhs` by a complex f32 LU and refinement in f64 (see [`Precision::Mixed`]);
/// `rhs` is overwritten with `x`. Returns the number of refinement steps, or `Err` when
/// it did not reach the tolerance (then `k` and `rhs` are unchanged).
pub fn lu_solve_mixed(k: &Mat<C64>, rhs: &mut Mat<C64>, par: Par) -> Result<usize, LuFailed> {
    let mut k32 = Mat::<c32>::zeros(k.nrows(), k.nrows());
    lu_solve_mixed_with(k, Storage::Direct, &mut k32, rhs, par)
}

/// [`lu_solve_mixed`] of the system held in `k` as `storage` says, factorising in `k32`,
/// a caller-owned N × N buffer (overwritten).
fn lu_solve_mixed_with(
    k: &Mat<C64>,
    storage: Storage,
    k32: &mut Mat<c32>,
    rhs: &mut Mat<C64>,
    par: Par,
) -> Result<usize, LuFailed> {
    use faer::linalg::matmul::matmul;
    let _clear = ClearVectorState(par);
    let n = k.nrows();
    let nrhs = rhs.ncols();
    assert!(k.ncols() == n && k32.nrows() == n && k32.ncols() == n && rhs.nrows() == n);
    for j in 0..n {
        for (d, v) in k32.col_mut(j).iter_mut().zip(k.col(j).iter()) {
            *d = c32::new(v.re as f32, v.im as f32);
        }
    }
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let params = Default::default();
    let mut buf = MemBuffer::new(
        lu_in_place_scratch::<usize, c32>(n, n, par, params)
            .or(solve_in_place_scratch::<usize, c32>(n, nrhs, par))
            .or(solve_transpose_in_place_scratch::<usize, c32>(n, nrhs, par)),
    );
    let stack = MemStack::new(&mut buf);
    let (_, p) = lu_in_place(k32.as_mut(), &mut perm, &mut perm_inv, par, stack, params);
    for i in 0..n {
        let d = k32[(i, i)];
        if !(d.re.is_finite() && d.im.is_finite()) || d.norm() == 0.0 {
            return Err(LuFailed);
        }
    }
    let b = rhs.clone();
    let bnorm: Vec<f64> = (0..nrhs)
        .map(|c| {
            (0..n)
                .map(|i| b[(i, c)].norm_sqr())
                .sum::<f64>()
                .sqrt()
                .max(1e-300)
        })
        .collect();
    let mut x = Mat::<C64>::zeros(n, nrhs);
    let mut r = b.clone();
    for step in 0..10 {
        let mut d = Mat::<c32>::from_fn(n, nrhs, |i, j| {
            let v = r[(i, j)];
            c32::new(v.re as f32, v.im as f32)
        });
        match storage {
            Storage::Direct => {
                solve_in_place(k32.as_ref(), k32.as_ref(), p, d.as_mut(), par, stack)
            }
            Storage::Transposed => {
                solve_transpose_in_place(k32.as_ref(), k32.as_ref(), p, d.as_mut(), par, stack)
            }
        }
        for j in 0..nrhs {
            for i in 0..n {
                let v = d[(i, j)];
                x[(i, j)] += C64::new(v.re as f64, v.im as f64);
            }
        }
        r.copy_from(&b);
        matmul(
            r.as_mut(),
            faer::Accum::Add,
            storage.view(k),
            x.as_ref(),
            C64::new(-1.0, 0.0),
            par,
        );
        let worst = (0..nrhs)
            .map(|c| (0..n).map(|i| r[(i, c)].norm_sqr()).sum::<f64>().sqrt() / bnorm[c])
            .fold(0.0, f64::max);
        if worst < 1e-10 {
            rhs.copy_from(&x);
            return Ok(step + 1);
        }
    }
    Err(LuFailed)
}

/// LU-factorise `k` in place (partial pivoting) and overwrite `rhs` with `k⁻¹ rhs`.
/// Fails on a zero or non-finite pivot.
pub fn lu_solve(k: &mut Mat<C64>, rhs: &mut Mat<C64>, par: Par) -> Result<(), LuFailed> {
    lu_solve_stored(k, Storage::Direct, rhs, par)
}

/// [`lu_solve`] of the system held in `k` as `storage` says.
fn lu_solve_stored(
    k: &mut Mat<C64>,
    storage: Storage,
    rhs: &mut Mat<C64>,
    par: Par,
) -> Result<(), LuFailed> {
    let _clear = ClearVectorState(par);
    let n = k.nrows();
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let params = Default::default();
    let mut buf = MemBuffer::new(
        lu_in_place_scratch::<usize, C64>(n, n, par, params)
            .or(solve_in_place_scratch::<usize, C64>(n, rhs.ncols(), par))
            .or(solve_transpose_in_place_scratch::<usize, C64>(
                n,
                rhs.ncols(),
                par,
            )),
    );
    let stack = MemStack::new(&mut buf);
    let (_, p) = lu_in_place(k.as_mut(), &mut perm, &mut perm_inv, par, stack, params);
    for i in 0..n {
        let d = k[(i, i)];
        if !(d.re.is_finite() && d.im.is_finite()) || d.norm() == 0.0 {
            return Err(LuFailed);
        }
    }
    match storage {
        Storage::Direct => solve_in_place(k.as_ref(), k.as_ref(), p, rhs.as_mut(), par, stack),
        Storage::Transposed => {
            solve_transpose_in_place(k.as_ref(), k.as_ref(), p, rhs.as_mut(), par, stack)
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bem::panel::Panel;

    fn quad(x: f64, y: f64, z: f64, dx: f64, dy: f64) -> Panel {
        Panel::quad(
            Point3::new(x, y, z),
            Point3::new(x + dx, y, z),
            Point3::new(x + dx, y + dy, z),
            Point3::new(x, y + dy, z),
        )
        .unwrap()
    }

    #[test]
    fn a_singular_system_names_coincident_panels_and_slivers() {
        let mut hull: Vec<Panel> = (0..6)
            .map(|k| quad(k as f64, 0.0, -1.0, 1.0, 1.0))
            .collect();
        // panel 7 lies on panel 3 (shifted by 1e-5 m), panel 8 is 1 m × 10 µm
        hull.push(quad(2.0 + 1e-5, 0.0, -1.0, 1.0, 1.0));
        hull.push(quad(10.0, 0.0, -1.0, 1.0, 1e-5));
        let text = suspect_panels(&BemMesh::new(hull)).expect("suspects");
        assert!(
            text.contains("panel 3 at (2.500, 0.500, -1.000) m and panel 7 at"),
            "{text}"
        );
        assert!(
            text.contains("panel 8 at (10.500, 0.000, -1.000) m is a sliver"),
            "{text}"
        );
        let clean: Vec<Panel> = (0..6)
            .map(|k| quad(k as f64, 0.0, -1.0, 1.0, 1.0))
            .collect();
        assert_eq!(suspect_panels(&BemMesh::new(clean)), None);
    }
}
