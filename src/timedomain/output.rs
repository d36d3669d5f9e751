//! The time series of a run and its CSV form (DESIGN §4).

use std::io::{self, Write};

use super::surface::Wrench;

/// The force components of one instant, body axes about the CG (N, N·m):
/// `[Fx, Fy, Fz, Mx, My, Mz]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ForceSample {
    /// Diffraction (linear, from the frequency domain).
    pub diffraction: Wrench,
    /// Froude–Krylov (incident-wave pressure, nonlinear or linear).
    pub froude_krylov: Wrench,
    /// Hydrostatic (−ρgz on the wetted surface; or buoyancy at rest − C ξ when linear).
    pub hydrostatic: Wrench,
    /// Radiation: `−A∞ ν̇ − μ` (infinite-frequency added mass and memory).
    pub radiation: Wrench,
    /// Gravity (−m g along earth z).
    pub gravity: Wrench,
    /// External viscous roll damping.
    pub viscous: Wrench,
    /// Constraint forces (prescribed surge, sway, yaw; soft springs).
    pub constraint: Wrench,
    /// The sum of the components (= rigid-body inertia force `M a` + gyroscopic term).
    pub total: Wrench,
}

impl ForceSample {
    /// The components with their CSV names, in the order of the columns.
    pub fn named(&self) -> [(&'static str, &Wrench); 8] {
        [
            ("diffraction", &self.diffraction),
            ("froude_krylov", &self.froude_krylov),
            ("hydrostatic", &self.hydrostatic),
            ("radiation", &self.radiation),
            ("gravity", &self.gravity),
            ("total", &self.total),
            ("viscous", &self.viscous),
            ("constraint", &self.constraint),
        ]
    }
}

/// Mode names in order.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// One row of the time series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time (s).
    pub t_s: f64,
    /// CG displacement from the balanced position (m, earth frame) and Euler angles (rad).
    pub motion: [f64; 6],
    /// Their time derivatives (m/s, rad/s).
    pub velocity: [f64; 6],
    /// Their second time derivatives (m/s², rad/s²).
    pub acceleration: [f64; 6],
    /// Angular velocity in body axes (rad/s) (for the load transfer).
    pub omega_body: [f64; 3],
    /// Angular acceleration in body axes (rad/s²).
    pub omega_dot_body: [f64; 3],
    /// Force components (body axes, about the CG).
    pub forces: ForceSample,
    /// Wetted integration points (0 in the linear mode).
    pub wetted_points: usize,
    /// Incident-wave elevation at the CG's horizontal position (m).
    pub eta_cg_m: f64,
}

/// Statistics of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunStats {
    /// Steps taken.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Wall-clock time of the time stepping (s).
    pub wall_s: f64,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// Integration points used (after dropping those that never get wet).
    pub points: usize,
    /// Equilibrium offset found before the run (heave m, roll rad, pitch rad).
    pub equilibrium_offset: [f64; 3],
    /// With convolution radiation: the exponent n of the damping tail `B ~ ω⁻ⁿ` beyond
    /// the last frequency per mode (surge … yaw; [`super::LinearHydro::tail_exponents`]),
    /// used for every coupling `B_ij` of motion mode j (`None`: no tail), so that the
    /// nodal memory forces of
    /// [`crate::transfer::reconstruct::nodal_radiation_convolution`] can use the same.
    pub tail_exponents: Option<[Option<f64>; 6]>,
    /// With state-space radiation: the couplings (row, column) whose fit missed the
    /// targets of [`crate::radiation::statespace::FitParams`] up to its highest order
    /// and kept the convolution of their retardation function (memory = the fit's
    /// impulse horizon). Empty otherwise.
    pub convolution_couplings: Vec<(usize, usize)>,
    /// The forward speed U (m/s) of the frame the motions are in (the ship's mean
    /// position, x₀ + U t; [`crate::waves::WaveField::seen_moving_at`]); 0 at zero speed.
    pub frame_speed_m_s: f64,
}

/// A simulation's time series: one [`Sample`] per step, from t = 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeSeries {
    /// The samples.
    pub samples: Vec<Sample>,
    /// How the run went.
    pub stats: RunStats,
}

impl TimeSeries {
    /// One column: `f` of every sample.
    pub fn column(&self, f: impl Fn(&Sample) -> f64) -> Vec<f64> {
        self.samples.iter().map(f).collect()
    }

    /// Writes the CSV of DESIGN §4: `t`, `surge … yaw`, `v_surge …`, `a_surge …`,
    /// `f_<component>_<dof>` for diffraction, froude_krylov, hydrostatic, radiation,
    /// gravity, total, then the further columns `f_viscous_*`, `f_constraint_*`,
    /// `w_x_body … `, `dw_x_body …`, `wetted_points`, `eta_cg`, and `speed_m_s`, the
    /// forward speed of the frame the motions are in ([`RunStats::frame_speed_m_s`]).
    pub fn write_csv(&self, out: &mut impl Write) -> io::Result<()> {
        let mut head = vec!["t".to_string()];
        for p in ["", "v_", "a_"] {
            head.extend(DOF_NAMES.iter().map(|d| format!("{p}{d}")));
        }
        for (name, _) in ForceSample::default().named() {
            head.extend(DOF_NAMES.iter().map(|d| format!("f_{name}_{d}")));
        }
        for p in ["w", "dw"] {
            head.extend(["x", "y", "z"].iter().map(|a| format!("{p}_{a}_body")));
        }
        head.push("wetted_points".into());
        head.push("eta_cg".into());
        head.push("speed_m_s".into());
        writeln!(out, "{}", head.join(","))?;
        for s in &self.samples {
            let mut row: Vec<String> = vec![format!("{}", s.t_s)];
            for v in [&s.motion, &s.velocity, &s.acceleration] {
                row.extend(v.iter().map(|x| format!("{x:.9e}")));
            }
            for (_, w) in s.forces.named() {
                row.extend(w.iter().map(|x| format!("{x:.9e}")));
            }
            for v in [&s.omega_body, &s.omega_dot_body] {
                row.extend(v.iter().map(|x| format!("{x:.9e}")));
            }
            row.push(s.wetted_points.to_string());
            row.push(format!("{:.9e}", s.eta_cg_m));
            row.push(format!("{}", self.stats.frame_speed_m_s));
            writeln!(out, "{}", row.join(","))?;
        }
        Ok(())
    }
}
