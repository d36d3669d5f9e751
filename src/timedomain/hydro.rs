//! The linear frequency-domain input of the time-domain simulation.

use nalgebra::{Complex, Matrix6, Vector6};

use super::TimeDomainError;

/// Complex number (time dependence `exp(−iωt)`).
pub type C64 = Complex<f64>;

/// Linear hydrodynamic coefficients from the frequency domain, as the time domain uses
/// them ([`LinearHydro::from_results`] takes them from a BEM database).
///
/// **Frames and reference.** Rows and columns are surge, sway, heave, roll, pitch, yaw
/// about the centre of gravity, in earth-fixed axes parallel to the earth frame through
/// the CG in its balanced (mean) position. Forces in N, moments in N·m; motions in m and
/// rad.
///
/// **Excitation phase.** `diffraction[w][b][dof]` and `froude_krylov[w][b][dof]` are per
/// unit wave amplitude (N/m, N·m/m) for the incident wave `η = Re(e^{i(k(x cos β + y sin
/// β) − ωt)})` of frequency `omega_rad_s[w]` and heading `heading_rad[b]`: the wave phase
/// is zero at the origin of the earth frame at t = 0 (not at the CG), and the force is
/// `Re(X e^{−iωt})` (DESIGN §3).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearHydro {
    /// Frequencies ω (rad/s), increasing, > 0: those of the excitation tables.
    pub omega_rad_s: Vec<f64>,
    /// The frequencies (rad/s, increasing, > 0) of `added_mass`, `damping` and the speed
    /// memories: `omega_rad_s` at zero speed; at speed the encounter frequencies of the
    /// radiation grid ([`crate::bem::results::HydroResults::radiation_grid`]), which need
    /// not be the excitation's. One per frequency of `omega_rad_s`.
    pub radiation_omega_rad_s: Vec<f64>,
    /// Wave headings β (rad), increasing (one is enough for long-crested seas).
    pub heading_rad: Vec<f64>,
    /// Added mass A(ω) per frequency of `radiation_omega_rad_s` (kg, kg·m, kg·m²).
    pub added_mass: Vec<Matrix6<f64>>,
    /// Radiation damping B(ω) per frequency (kg/s, kg·m/s, kg·m²/s), positive semidefinite.
    pub damping: Vec<Matrix6<f64>>,
    /// Infinite-frequency added mass A(∞).
    pub added_mass_inf: Matrix6<f64>,
    /// Diffraction force per unit amplitude `[w][b][dof]` (see the phase reference above).
    pub diffraction: Vec<Vec<[C64; 6]>>,
    /// Froude–Krylov force per unit amplitude `[w][b][dof]` (used by the linear mode).
    pub froude_krylov: Vec<Vec<[C64; 6]>>,
    /// The wavenumber k (rad/m) the excitation's phases were made with, per frequency
    /// (the database's: finite depth included). Empty: the excitation is interpolated
    /// without a phase reference (less accurate between
    /// the frequencies, see [`crate::waves::excitation`]).
    pub wavenumber_rad_m: Vec<f64>,
    /// The point (m, earth frame, horizontal) the excitation's phases are referred to
    /// while interpolating between frequencies and headings: the CG.
    pub phase_reference_earth_m: [f64; 2],
    /// Hydrostatic stiffness C about the CG (N/m, N/rad, N·m/m, N·m/rad), e.g.
    /// [`crate::hydrostatics::BalanceResult::hydrostatic_stiffness`]; gravity's restoring
    /// moment included (the `ρgV(z_B − z_G)` terms).
    pub hydrostatic_stiffness: Matrix6<f64>,
    /// Forward speed: the parts of the radiation force the speed adds, each with its own
    /// memory (`None` at zero speed). `added_mass` and `damping` are then those at the
    /// speed, at the encounter frequencies `radiation_omega_rad_s`.
    pub speed: Option<SpeedRadiation>,
}

/// The radiation at forward speed U, split as the time domain integrates it (issue 19;
/// formats/hydro.md §1.1). With `A = A₀ + U A₁ + U² A₂` (and B alike) on the grid of
/// encounter frequencies and the radiation force per unit displacement
/// `H(ω) = ω²A + iωB`:
///
/// - U⁰: the zero-speed memory, K₀ from B₀ (cosine transform, with its tail).
/// - U¹ acts on the velocity ν: `−U B₁(∞) ν − U ∫k₁(t−τ) ν(τ) dτ` with
///   `k̂₁ = (B₁ − B₁(∞)) − iωA₁` the transform of a causal function of the zero-speed
///   potentials; k₁ from its imaginary part `−ωA₁ = −ρ Im(C·I − X)`, which falls as fast as
///   the waves the hull makes, where `B₁ − B₁(∞)` falls only like an added mass and would
///   be cut at the last frequency.
/// - U² acts on the displacement ξ: `Z(ω) = U² (ω² A₂ + iω B₂)` (its added mass grows as
///   1/ω² at low frequency: no velocity kernel has it), force `Z∞ ξ + ∫z(t−τ) ξ(τ) dτ`
///   with `Z∞ = U² lim ω²A₂` and z from the imaginary part `U² ω B₂`.
///
/// In regular waves the motions then settle to the RAO of the coefficients at speed
/// (tests/timedomain_bem.rs).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedRadiation {
    /// U (m/s).
    pub speed_m_s: f64,
    /// A₀(ω) per frequency: the zero-speed added mass (for the damping tails).
    pub added_mass_u0: Vec<Matrix6<f64>>,
    /// B₀(ω) per frequency: the zero-speed damping, the U⁰ memory.
    pub damping_u0: Vec<Matrix6<f64>>,
    /// `−U ω A₁(ω)` per frequency: the imaginary part of the U¹ velocity memory's
    /// transform (kg/s, …).
    pub velocity_memory_im: Vec<Matrix6<f64>>,
    /// `B∞(U) = U B₁(∞)`: the damping that stays at infinite frequency.
    pub damping_inf: Matrix6<f64>,
    /// `U² ω B₂(ω)` per frequency: the imaginary part of the displacement memory's
    /// transform (N/m, N, N·m/rad).
    pub displacement_memory_im: Vec<Matrix6<f64>>,
    /// `Z∞ = U² lim ω²A₂`: the radiation force per unit displacement at infinite frequency.
    pub displacement_inf: Matrix6<f64>,
}

impl SpeedRadiation {
    /// The split of a database at speed (`results.speed_terms`); `None` at zero speed.
    pub fn from_results(results: &crate::bem::results::HydroResults) -> Option<Self> {
        Self::from_terms(
            results.speed_m_s,
            results.radiation_grid(),
            results.speed_terms.as_ref()?,
        )
    }

    /// The split at speed `u` (m/s) of the speed terms `st` on the frequencies `omega`
    /// (rad/s, the radiation grid; a database's or the FEM mesh's,
    /// [`crate::transfer::RigidCoefficients`]);
    /// `None` when `u` is not positive.
    pub fn from_terms(u: f64, omega: &[f64], st: &crate::bem::results::SpeedTerms) -> Option<Self> {
        if u.is_nan() || u <= 0.0 {
            return None;
        }
        let m6 = |m: &[[f64; 6]; 6]| Matrix6::from_fn(|i, j| m[i][j]);
        Some(SpeedRadiation {
            speed_m_s: u,
            added_mass_u0: st.added_mass_u0.iter().map(m6).collect(),
            damping_u0: st.damping_u0.iter().map(m6).collect(),
            velocity_memory_im: st
                .added_mass_u1
                .iter()
                .zip(omega)
                .map(|(a1, w)| m6(a1) * (-u * w))
                .collect(),
            damping_inf: m6(&st.damping_inf_u1) * u,
            displacement_memory_im: st
                .damping_u2
                .iter()
                .zip(omega)
                .map(|(b2, w)| m6(b2) * (u * u * w))
                .collect(),
            displacement_inf: m6(&st.force_inf_u2) * (u * u),
        })
    }
}

impl LinearHydro {
    /// The coefficients of a BEM database `results` (solved about the CG: its
    /// `rotation_center` must be the centre of gravity of the balanced ship in the earth
    /// frame), with the hydrostatic stiffness `stiffness` about the CG (gravity's
    /// restoring terms included, e.g. [`crate::hydrostatics::BalanceResult`]'s).
    ///
    /// Headings are sorted into increasing radians (the database keeps the user's order);
    /// a repeated heading is an error, as are fewer than two frequencies.
    pub fn from_results(
        results: &crate::bem::results::HydroResults,
        stiffness: &Matrix6<f64>,
    ) -> Result<Self, TimeDomainError> {
        Self::from_rigid(
            &crate::transfer::RigidCoefficients::from_results(results),
            stiffness,
        )
    }

    /// The forward speed U (m/s), 0 without [`LinearHydro::speed`].
    pub fn speed_m_s(&self) -> f64 {
        self.speed.as_ref().map_or(0.0, |s| s.speed_m_s)
    }

    /// The encounter frequency (rad/s, signed) of a wave of frequency `omega`,
    /// wavenumber `wavenumber` and heading `heading` (rad) at this hydro's speed.
    pub fn encounter_omega(&self, omega: f64, wavenumber: f64, heading: f64) -> f64 {
        crate::bem::solve::encounter_omega(omega, wavenumber, self.speed_m_s(), heading)
    }

    /// The coefficients of one integration surface, e.g. those of the FEM mesh
    /// ([`crate::transfer::NodalCoefficients::integrated`], "struct"), so that a
    /// simulation on the FEM outer shell uses the linear forces its nodal loads sum to;
    /// otherwise as [`LinearHydro::from_results`] (about the CG, earth axes).
    pub fn from_rigid(
        c: &crate::transfer::RigidCoefficients,
        stiffness: &Matrix6<f64>,
    ) -> Result<Self, TimeDomainError> {
        let m6 = |m: &[[f64; 6]; 6]| Matrix6::from_fn(|i, j| m[i][j]);
        let mut order: Vec<usize> = (0..c.heading_deg.len()).collect();
        order.sort_by(|&a, &b| c.heading_deg[a].total_cmp(&c.heading_deg[b]));
        let table = |x: &crate::bem::results::ComplexArray| -> Vec<Vec<[C64; 6]>> {
            (0..c.omega.len())
                .map(|w| {
                    order
                        .iter()
                        .map(|&b| std::array::from_fn(|d| x.get(w, b, d)))
                        .collect()
                })
                .collect()
        };
        let speed = c
            .speed_terms
            .as_ref()
            .and_then(|st| SpeedRadiation::from_terms(c.speed_m_s, c.radiation_grid(), st));
        let hydro = LinearHydro {
            omega_rad_s: c.omega.clone(),
            radiation_omega_rad_s: c.radiation_grid().to_vec(),
            heading_rad: order
                .iter()
                .map(|&b| c.heading_deg[b].to_radians())
                .collect(),
            added_mass: c.added_mass.iter().map(m6).collect(),
            damping: c.damping.iter().map(m6).collect(),
            added_mass_inf: m6(&c.added_mass_inf),
            diffraction: table(&c.diffraction),
            froude_krylov: table(&c.froude_krylov),
            wavenumber_rad_m: c.wavenumber.clone(),
            phase_reference_earth_m: [c.rotation_center[0], c.rotation_center[1]],
            hydrostatic_stiffness: *stiffness,
            speed,
        };
        hydro.validate()?;
        Ok(hydro)
    }

    /// Per mode (surge … yaw) the exponent n of the damping tail `B ~ ω⁻ⁿ` beyond the
    /// last frequency that the retardation functions of every coupling `B_ij` of motion
    /// mode j use ([`crate::radiation::Tail::anchored`]): chosen on the diagonal coupling
    /// so that Ogilvie's added mass matches `added_mass`
    /// ([`crate::radiation::matched_tail_exponent`]); 2 for a mode without damping.
    /// `None` (no tail: the kernels cut at the last frequency) when the diagonal's last
    /// three damping values are not all positive, e.g. an irregular frequency's spike at
    /// the end of the table, which a tail would carry to infinity.
    pub fn tail_exponents(&self) -> [Option<f64>; 6] {
        // at speed, the zero-speed parts: the speed terms have no such tail
        let (am, bm) = match &self.speed {
            Some(s) => (&s.added_mass_u0, &s.damping_u0),
            None => (&self.added_mass, &self.damping),
        };
        std::array::from_fn(|i| {
            let b: Vec<f64> = bm.iter().map(|m| m[(i, i)]).collect();
            let a: Vec<f64> = am.iter().map(|m| m[(i, i)]).collect();
            if b.iter().all(|&x| x == 0.0) {
                Some(2.0)
            } else if b.len() < 3 || b[b.len() - 3..].iter().any(|&x| x.is_nan() || x <= 0.0) {
                None
            } else {
                Some(crate::radiation::matched_tail_exponent(
                    &self.radiation_omega_rad_s,
                    &b,
                    &a,
                    self.added_mass_inf[(i, i)],
                ))
            }
        })
    }

    /// Checks the sizes and values.
    pub fn validate(&self) -> Result<(), TimeDomainError> {
        let nw = self.omega_rad_s.len();
        let nb = self.heading_rad.len();
        let bad = |what: &'static str| TimeDomainError::BadHydro { what };
        if nw < 2 {
            return Err(bad("at least two frequencies"));
        }
        if nb == 0 {
            return Err(bad("at least one heading"));
        }
        if self.omega_rad_s.windows(2).any(|w| w[1] <= w[0]) || self.omega_rad_s[0] <= 0.0 {
            return Err(bad("frequencies positive and increasing"));
        }
        if self.heading_rad.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("headings increasing"));
        }
        let rw = &self.radiation_omega_rad_s;
        if rw.len() != nw || rw.windows(2).any(|w| w[1] <= w[0]) || rw[0].is_nan() || rw[0] <= 0.0 {
            return Err(bad(
                "one radiation frequency per frequency, positive and increasing",
            ));
        }
        if self.speed.is_none() && rw != &self.omega_rad_s {
            return Err(bad(
                "the radiation frequencies those of the excitation at zero speed",
            ));
        }
        if self.added_mass.len() != nw || self.damping.len() != nw {
            return Err(bad("one added-mass and damping matrix per frequency"));
        }
        for x in [&self.diffraction, &self.froude_krylov] {
            if x.len() != nw || x.iter().any(|r| r.len() != nb) {
                return Err(bad("excitation [frequency][heading][dof]"));
            }
        }
        let k = &self.wavenumber_rad_m;
        if !k.is_empty() && (k.len() != nw || k.iter().any(|k| !(k.is_finite() && *k > 0.0))) {
            return Err(bad("one positive wavenumber per frequency (or none)"));
        }
        if self.phase_reference_earth_m.iter().any(|x| !x.is_finite()) {
            return Err(bad("a finite phase reference point"));
        }
        if let Some(s) = &self.speed {
            if !(s.speed_m_s.is_finite() && s.speed_m_s > 0.0) {
                return Err(bad("a positive forward speed"));
            }
            if [
                &s.added_mass_u0,
                &s.damping_u0,
                &s.velocity_memory_im,
                &s.displacement_memory_im,
            ]
            .iter()
            .any(|v| v.len() != nw)
            {
                return Err(bad("one speed-term matrix per frequency"));
            }
        }
        Ok(())
    }

    /// An excitation table of this hydro (`diffraction` or `froude_krylov`, or another
    /// table on the same grid) for the wave of frequency `omega` (rad/s), wavenumber
    /// `wavenumber` (rad/m) and heading `heading` (rad): bilinear in ω and β with the
    /// phases referred to [`LinearHydro::phase_reference_earth_m`]
    /// ([`crate::waves::excitation`]), clamped at the ends of the frequencies (zero above
    /// the highest frequency would be equally defensible; clamping keeps a regular wave
    /// just outside the grid usable).
    pub fn excitation_at(
        &self,
        table: &[Vec<[C64; 6]>],
        omega: f64,
        wavenumber: f64,
        heading: f64,
    ) -> [C64; 6] {
        let grid = crate::waves::excitation::ExcitationGrid {
            omega_rad_s: &self.omega_rad_s,
            wavenumber_rad_m: &self.wavenumber_rad_m,
            heading_rad: &self.heading_rad,
            reference_earth_m: self.phase_reference_earth_m,
        };
        let mut out = [C64::new(0.0, 0.0); 6];
        for (w, b, weight) in grid.corners(omega, wavenumber, heading) {
            if weight == C64::new(0.0, 0.0) {
                continue;
            }
            for (o, x) in out.iter_mut().zip(&table[w][b]) {
                *o += x * weight;
            }
        }
        out
    }

    /// A(ω) and B(ω) at the (encounter) frequency `omega` (rad/s), linearly interpolated
    /// on the radiation grid, clamped at its ends.
    pub fn coefficients_at(&self, omega: f64) -> (Matrix6<f64>, Matrix6<f64>) {
        let (i, f) = bracket(&self.radiation_omega_rad_s, omega);
        let j = (i + 1).min(self.radiation_omega_rad_s.len() - 1);
        (
            self.added_mass[i] * (1.0 - f) + self.added_mass[j] * f,
            self.damping[i] * (1.0 - f) + self.damping[j] * f,
        )
    }

    /// The frequency-domain response (RAO) of the CG per unit wave amplitude (m/m,
    /// rad/m) to the wave of frequency `omega` (rad/s), wavenumber `wavenumber` (rad/m,
    /// `ω²/g` in deep water) and heading `heading` (rad) for the rigid-body mass matrix
    /// `mass` about the CG: `[−ω²(M + A(ω)) − iωB(ω) + C] ξ = X_FK + X_diff`, with the
    /// coefficients interpolated as above. At speed ω is the encounter frequency `ω_e` in
    /// the matrix (the coefficients at `|ω_e|`) and the excitation that of the absolute ω:
    /// `Re(ξ e^{−iω_e t})` on the moving ship. `None` when the matrix is singular.
    pub fn rao(
        &self,
        mass: &Matrix6<f64>,
        omega: f64,
        wavenumber: f64,
        heading: f64,
    ) -> Option<[C64; 6]> {
        let we = self.encounter_omega(omega, wavenumber, heading);
        let (a, b) = self.coefficients_at(we.abs());
        let xd = self.excitation_at(&self.diffraction, omega, wavenumber, heading);
        let xf = self.excitation_at(&self.froude_krylov, omega, wavenumber, heading);
        let h = (mass + a).map(|v| C64::new(-we * we * v, 0.0))
            + b.map(|v| C64::new(0.0, -we * v))
            + self.hydrostatic_stiffness.map(|v| C64::new(v, 0.0));
        let x = Vector6::from_fn(|d, _| xd[d] + xf[d]);
        let s = h.lu().solve(&x)?;
        Some([s[0], s[1], s[2], s[3], s[4], s[5]])
    }
}

pub(crate) use crate::waves::excitation::bracket;
