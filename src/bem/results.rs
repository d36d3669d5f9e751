//! Results of a frequency-domain solve, with the JSON key names of DESIGN.md §4.
//!
//! Conventions (lib.rs): SI units; earth frame (z up, z = 0 the calm water); time
//! dependence `exp(−iωt)`, a complex amplitude `X` meaning `Re(X e^{−iωt})`; degrees of
//! freedom ordered surge, sway, heave, roll, pitch, yaw, rotations in rad about
//! [`HydroResults::rotation_center`], moments in N·m about it.
//!
//! **Index convention (the same as Capytaine's):** `added_mass[w][i][j]` and
//! `damping[w][i][j]` are the force on degree of freedom `j` due to the motion of degree of
//! freedom `i` (`i` radiating, `j` influenced): the radiation force on `j` is
//! `F_j = Σ_i (ω² A_ij + iω B_ij) X_i` for a motion `X_i` (per unit of motion: kg, kg·m,
//! kg·m²; B in kg/s, kg·m/s, kg·m²/s). Both are symmetric up to the discretisation.
//!
//! Excitation arrays are indexed `[w][b][j]`: frequency, heading, degree of freedom, per
//! unit wave amplitude (N/m, N·m/m), for the incident wave
//! `η = Re(e^{i(k(x cos β + y sin β) − ωt)})` (β = `heading_deg`, 180° = head seas).

use serde::{Deserialize, Serialize};

/// Real and imaginary parts of a complex array, serialised as `{"re": …, "im": …}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComplexArray {
    /// Real parts, `[w][b][6]`.
    pub re: Vec<Vec<[f64; 6]>>,
    /// Imaginary parts, `[w][b][6]`.
    pub im: Vec<Vec<[f64; 6]>>,
}

impl ComplexArray {
    /// An array of zeros of `nw` frequencies × `nb` headings.
    pub fn zeros(nw: usize, nb: usize) -> Self {
        ComplexArray {
            re: vec![vec![[0.0; 6]; nb]; nw],
            im: vec![vec![[0.0; 6]; nb]; nw],
        }
    }

    /// Element `[w][b][j]` as a complex number.
    pub fn get(&self, w: usize, b: usize, j: usize) -> nalgebra::Complex<f64> {
        nalgebra::Complex::new(self.re[w][b][j], self.im[w][b][j])
    }

    /// Set element `[w][b][j]`.
    pub fn set(&mut self, w: usize, b: usize, j: usize, v: nalgebra::Complex<f64>) {
        self.re[w][b][j] = v.re;
        self.im[w][b][j] = v.im;
    }
}

/// Hydrostatic data of the floating body (filled by the caller, e.g. from
/// [`crate::hydrostatics`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hydrostatics {
    /// Displaced volume (m³).
    pub volume: f64,
    /// Centre of buoyancy, earth frame (m).
    pub cob: [f64; 3],
    /// Waterplane area (m²).
    pub waterplane_area: f64,
    /// 6×6 hydrostatic restoring matrix about the rotation centre (N/m, N, N·m/rad).
    pub stiffness: [[f64; 6]; 6],
}

/// The frequency-domain hydrodynamic database of one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HydroResults {
    /// Water density (kg/m³).
    pub rho: f64,
    /// Acceleration of gravity (m/s²).
    pub g: f64,
    /// Water depth (m); `None` (JSON `null`) for infinite depth.
    pub depth: Option<f64>,
    /// Point about which rotations and moments are taken, earth frame (m).
    pub rotation_center: [f64; 3],
    /// Number of hull panels of the whole body (with symmetry both halves are counted;
    /// lid panels are not).
    pub panels: usize,
    /// Number of lid panels of the whole body (0 without lid).
    pub lid_panels: usize,
    /// Whether the solve used port/starboard symmetry.
    pub symmetry: bool,
    /// Angular frequencies (rad/s); 0 means the ω → 0 limit.
    pub omega: Vec<f64>,
    /// Wavenumbers (1/m), one per frequency: `k = ω²/g` in deep water, the root `k₀` of
    /// `ω² = g k₀ tanh k₀h` in water of depth `h`.
    pub wavenumber: Vec<f64>,
    /// Wave headings (degrees, from +x towards +y; 180 = head seas).
    pub heading_deg: Vec<f64>,
    /// Added mass `A[w][i][j]` (kg, kg·m, kg·m²), `i` radiating, `j` influenced.
    pub added_mass: Vec<[[f64; 6]; 6]>,
    /// Radiation damping `B[w][i][j]` (kg/s, kg·m/s, kg·m²/s), positive semidefinite.
    pub damping: Vec<[[f64; 6]; 6]>,
    /// Infinite-frequency added mass, solved directly with `G = −(1/4π)(1/r − 1/r₁)`.
    pub added_mass_inf: [[f64; 6]; 6],
    /// Zero-frequency added mass A(0) (same index order), solved with `G = −(1/4π)(1/r +
    /// 1/r₁)` when asked for ([`crate::bem::solve::SolveOptions::zero_frequency_limit`],
    /// deep water) or taken from ω = 0 among the frequencies; absent otherwise (and from
    /// databases written before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub added_mass_zero: Option<[[f64; 6]; 6]>,
    /// Total excitation = Froude–Krylov + diffraction, per unit wave amplitude.
    pub excitation: ComplexArray,
    /// Froude–Krylov force: the incident-wave pressure `p₀ = ρ g e^{kz} e^{ik(x cosβ + y sinβ)}`
    /// integrated, `F = −∫ p₀ n dS`.
    pub froude_krylov: ComplexArray,
    /// Diffraction force: `F = −∫ iωρ φ_d n dS` with `∂φ_d/∂n = −∂φ₀/∂n`.
    pub diffraction: ComplexArray,
    /// Hydrostatics, when the caller provides them.
    pub hydrostatics: Option<Hydrostatics>,
    /// Rigid-body 6×6 mass matrix about the rotation centre (kg, kg·m, kg·m²), when given.
    pub mass_matrix: Option<[[f64; 6]; 6]>,
    /// Response amplitude operators `[w][b][j]` (m/m, rad/m) of the motion about the
    /// rotation centre, when the mass matrix and the stiffness were given:
    /// `(−ω²(M + Aᵀ) − iω(Bᵀ + B_ext) + C) X = F_exc`.
    pub rao: Option<ComplexArray>,
}
