//! Results of a frequency-domain solve, with the JSON key names of DESIGN.md §4.
//!
//! Conventions (lib.rs): SI units; earth frame (z up, z = 0 the calm water); time
//! dependence `exp(−iωt)`, a complex amplitude `X` meaning `Re(X e^{−iωt})`; degrees of
//! freedom ordered surge, sway, heave, roll, pitch, yaw, rotations in rad about
//! [`HydroResults::rotation_center`], moments in N·m about it.
//!
//! **Index convention (WAMIT's and the textbooks'):** `added_mass[w][i][j]` and
//! `damping[w][i][j]` are the force on degree of freedom `i` due to the motion of degree of
//! freedom `j`: the radiation force on `i` is `F_i = Σ_j (ω² A_ij + iω B_ij) X_j` for a
//! motion `X_j` (per unit of motion: kg, kg·m, kg·m²; B in kg/s, kg·m/s, kg·m²/s). At zero
//! speed both are symmetric up to the discretisation; at forward speed they are not. The
//! database file says `"index_order": "force,motion"` (version 2); version-1 files, written
//! in Capytaine's order (`[motion][force]`), are transposed when read.
//!
//! **Forward speed** ([`HydroResults::speed_m_s`] = U, the ship moving along +x): the
//! encounter frequency of the pair (ω, β) is `ω_e = ω − k U cos β`. The radiation
//! coefficients depend on `|ω_e|` and U only; `added_mass[w]`, `damping[w]` are those at
//! `ω_e = omega[w]` (a grid in the encounter frequency, for the time domain; or at
//! `radiation_omega[w]`, the pairs' own encounter frequencies, when the solve shared
//! them, [`HydroResults::radiation_grid`]), and
//! `added_mass_encounter[w][b]`, `damping_encounter[w][b]` those at the encounter frequency
//! of the pair (w, b). The excitation is indexed by the absolute ω: the force
//! `Re(F e^{−iω_e t})` on the ship per unit amplitude of the wave
//! `η = Re(e^{i(k x cos β + k y sin β − ω t)})` at the moving origin (`x = U t` in the earth
//! frame): the incident wave and Froude–Krylov at the absolute (ω, k), the diffraction
//! solved at `|ω_e|`.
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
    /// Forward speed U (m/s) along +x; 0 for the zero-speed problem (and in files written
    /// before it existed).
    #[serde(default)]
    pub speed_m_s: f64,
    /// The encounter frequencies (rad/s, positive, increasing) of the radiation
    /// coefficients when they are not `omega`: `added_mass[w]`, `damping[w]` and the
    /// `speed_terms` are then at `radiation_omega[w]`, the encounter frequency of the pair
    /// `(w, 0)`. Filled by a solve at speed whose one heading has encounter frequencies
    /// increasing along the grid, when asked to share each solve between that pair's
    /// diffraction and the radiation
    /// ([`crate::bem::solve::SolveOptions::encounter_radiation_grid`]: one solve per
    /// frequency instead of two); empty otherwise, the radiation grid being `omega`
    /// itself ([`HydroResults::radiation_grid`]). Written as version 3 of the file.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub radiation_omega: Vec<f64>,
    /// Added mass `A[w][i][j]` (kg, kg·m, kg·m²): force on `i` due to the motion of `j`, at
    /// the encounter frequency `radiation_grid()[w]` and the speed.
    pub added_mass: Vec<[[f64; 6]; 6]>,
    /// Radiation damping `B[w][i][j]` (kg/s, kg·m/s, kg·m²/s), same order; positive
    /// semidefinite at zero speed.
    pub damping: Vec<[[f64; 6]; 6]>,
    /// Infinite-frequency added mass, solved directly with `G = −(1/4π)(1/r − 1/r₁)`
    /// (independent of the speed).
    pub added_mass_inf: [[f64; 6]; 6],
    /// Infinite-frequency damping at the speed, `B(∞) = −ρU Re(C·I∞ − X∞)` (the speed
    /// terms that stay finite as ω → ∞); zero at U = 0.
    #[serde(default)]
    pub damping_inf: [[f64; 6]; 6],
    /// Encounter frequency `ω_e = ω − kU cos β` (rad/s) of each pair `[w][b]`, signed
    /// (negative where the ship overtakes the waves). Filled with `omega[w]` at zero speed.
    #[serde(default)]
    pub encounter_omega: Vec<Vec<f64>>,
    /// Added mass at the encounter frequency of each pair, `[w][b][i][j]` (force, motion).
    #[serde(default)]
    pub added_mass_encounter: Vec<Vec<[[f64; 6]; 6]>>,
    /// Damping at the encounter frequency of each pair, `[w][b][i][j]` (force, motion).
    #[serde(default)]
    pub damping_encounter: Vec<Vec<[[f64; 6]; 6]>>,
    /// At speed: the radiation coefficients on the grid split by powers of the speed, so
    /// that `A(ω_e, U') = A₀ + U' A₁ + U'² A₂` for any speed U' (and B alike) without a
    /// new solve, and the time domain can give each part its own memory; absent at zero
    /// speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_terms: Option<SpeedTerms>,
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
    /// `(−ω_e²(M + A_e) − iω_e(B_e + B_ext) + C) X = F_exc` with the coefficients at the
    /// pair's encounter frequency `ω_e` (= ω at zero speed); `Re(X e^{−iω_e t})` at the
    /// moving ship.
    pub rao: Option<ComplexArray>,
}

/// The radiation coefficients on the radiation grid ([`HydroResults::radiation_grid`], the
/// encounter frequency) split by
/// powers of the speed U, `[w][i][j]` = force on `i` due to the motion of `j`. From the
/// radiation force of unit motion `F = −ρ[ω² I + iωU (C·I − X) + U² C·X]`
/// ([`crate::bem::results`]' module docs, formats/hydro.md §1.1):
/// `A = Re F/ω²`, `B = Im F/ω`, each part the coefficient of its power of U.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedTerms {
    /// U⁰: the zero-speed added mass A₀(ω) (kg, kg·m, kg·m²).
    pub added_mass_u0: Vec<[[f64; 6]; 6]>,
    /// U⁰: the zero-speed damping B₀(ω) (kg/s, …).
    pub damping_u0: Vec<[[f64; 6]; 6]>,
    /// U¹: A₁(ω) per m/s (kg·s/m, …): `ρ Im(C·I − X)/ω`.
    pub added_mass_u1: Vec<[[f64; 6]; 6]>,
    /// U¹: B₁(ω) per m/s (kg/m, …): `−ρ Re(C·I − X)`.
    pub damping_u1: Vec<[[f64; 6]; 6]>,
    /// U²: A₂(ω) per (m/s)² (kg·s²/m², …): `−ρ Re(C·X)/ω²`.
    pub added_mass_u2: Vec<[[f64; 6]; 6]>,
    /// U²: B₂(ω) per (m/s)² (kg·s/m², …): `−ρ Im(C·X)/ω`.
    pub damping_u2: Vec<[[f64; 6]; 6]>,
    /// B₁(∞) per m/s: `damping_inf` = U B₁(∞).
    pub damping_inf_u1: [[f64; 6]; 6],
    /// `lim ω² A₂(ω)` as ω → ∞ per (m/s)² (N/m per (m/s)², …): the U² part of the
    /// radiation force that is proportional to the displacement at high frequency,
    /// `−ρ Re(C·X∞)`.
    pub force_inf_u2: [[f64; 6]; 6],
}

/// A radiation grid stored as "empty: the same as `omega`": `own`, or `omega` when `own`
/// is empty (the one rule of [`HydroResults::radiation_grid`] and its counterparts on the
/// FEM mesh's and the nodal coefficients).
pub fn radiation_grid_or<'a>(own: &'a [f64], omega: &'a [f64]) -> &'a [f64] {
    if own.is_empty() { omega } else { own }
}

impl HydroResults {
    /// The encounter frequencies (rad/s) of `added_mass[w]`, `damping[w]` and the speed
    /// terms: `radiation_omega` when the solve shared its grid with the pairs, `omega`
    /// otherwise.
    pub fn radiation_grid(&self) -> &[f64] {
        radiation_grid_or(&self.radiation_omega, &self.omega)
    }

    /// Fill the per-pair encounter arrays of a zero-speed database that lacks them (files
    /// written before they existed): `ω_e = ω`, the coefficients those of the frequency.
    pub fn fill_zero_speed_encounter(&mut self) {
        let nb = self.heading_deg.len();
        if self.encounter_omega.len() == self.omega.len() || self.speed_m_s != 0.0 {
            return;
        }
        self.encounter_omega = self.omega.iter().map(|&w| vec![w; nb]).collect();
        self.added_mass_encounter = self.added_mass.iter().map(|a| vec![*a; nb]).collect();
        self.damping_encounter = self.damping.iter().map(|b| vec![*b; nb]).collect();
    }

    /// The database in the index order of version 1 files (`[motion][force]`) turned to
    /// this one's (`[force][motion]`), and back: every radiation matrix transposed.
    pub fn transpose_radiation(&mut self) {
        let t = |m: &mut [[f64; 6]; 6]| {
            for i in 0..6 {
                for j in 0..i {
                    let x = m[i][j];
                    m[i][j] = m[j][i];
                    m[j][i] = x;
                }
            }
        };
        self.added_mass.iter_mut().for_each(t);
        self.damping.iter_mut().for_each(t);
        t(&mut self.added_mass_inf);
        t(&mut self.damping_inf);
        if let Some(st) = self.speed_terms.as_mut() {
            for list in [
                &mut st.added_mass_u0,
                &mut st.damping_u0,
                &mut st.added_mass_u1,
                &mut st.damping_u1,
                &mut st.added_mass_u2,
                &mut st.damping_u2,
            ] {
                list.iter_mut().for_each(t);
            }
            t(&mut st.damping_inf_u1);
            t(&mut st.force_inf_u2);
        }
        if let Some(a) = self.added_mass_zero.as_mut() {
            t(a);
        }
        for row in self
            .added_mass_encounter
            .iter_mut()
            .chain(self.damping_encounter.iter_mut())
        {
            row.iter_mut().for_each(t);
        }
    }
}
