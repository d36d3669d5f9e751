//! Still-water equilibrium: Newton iteration with a line search on (sinkage, heel, trim).

use nalgebra::{Matrix3, Matrix3x4, Matrix4x3, Point3, Vector3};
use serde::Serialize;

use super::integrate::{Hydrostatics, hydrostatics_at};
use super::pose::FloatingPosition;
use super::surface::{Surface, SurfaceError, TriSurface};
use crate::model::mass::{MassError, MassProperties, mass_model};
use crate::model::{Id, Model};

/// Settings of [`balance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceOptions {
    /// Water density (kg/m³), > 0. Default 1025.
    pub rho_water_kg_m3: f64,
    /// Acceleration of gravity (m/s²), > 0. Default 9.81.
    pub g_m_s2: f64,
    /// Newton iterations at most (each with its line search), ≥ 1. Default 50.
    pub max_iterations: usize,
    /// Converged when `|ρV − m| / m` is at most this, > 0. Default 1e-9.
    pub force_tol_rel: f64,
    /// Converged when the horizontal distance between the centre of buoyancy and the CG,
    /// divided by the surface's length along model x, is at most this, > 0. Default 1e-9.
    pub moment_tol_rel: f64,
    /// Where to start; `None`: level, at the draft where the displacement equals the mass.
    pub initial: Option<FloatingPosition>,
}

impl Default for BalanceOptions {
    fn default() -> Self {
        BalanceOptions {
            rho_water_kg_m3: 1025.0,
            g_m_s2: 9.81,
            max_iterations: 50,
            force_tol_rel: 1e-9,
            moment_tol_rel: 1e-9,
            initial: None,
        }
    }
}

/// The residual of the equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Residual {
    /// `|ρV − m| / m`: buoyancy minus weight over the weight.
    pub force_rel: f64,
    /// Horizontal distance between the centre of buoyancy and the CG (earth frame) over
    /// the surface's length along model x.
    pub moment_rel: f64,
}

/// Something worth knowing about an equilibrium that is not an error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum BalanceWarning {
    /// The transverse metacentric height is negative (m): the equilibrium found is
    /// unstable in roll.
    NegativeGmT {
        /// GM_T (m).
        gm_t_m: f64,
    },
    /// The longitudinal metacentric height is negative (m).
    NegativeGmL {
        /// GM_L (m).
        gm_l_m: f64,
    },
}

impl BalanceWarning {
    /// A short machine-readable name.
    pub fn kind(&self) -> &'static str {
        match self {
            BalanceWarning::NegativeGmT { .. } => "negative_gm_t",
            BalanceWarning::NegativeGmL { .. } => "negative_gm_l",
        }
    }
}

impl std::fmt::Display for BalanceWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BalanceWarning::NegativeGmT { gm_t_m } => write!(
                f,
                "GM_T = {gm_t_m:.4} m is negative: the equilibrium found is unstable in roll"
            ),
            BalanceWarning::NegativeGmL { gm_l_m } => write!(
                f,
                "GM_L = {gm_l_m:.4} m is negative: the equilibrium found is unstable in pitch"
            ),
        }
    }
}

/// The still-water equilibrium. Serialised (for `seaload balance --json`) with exactly
/// the fields below that are not marked "not serialised".
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BalanceResult {
    /// The residual is within the tolerances.
    pub converged: bool,
    /// Newton steps taken.
    pub iterations: usize,
    /// The calm waterline's z in the model frame at the CG's model x and y (m): the draft
    /// at the CG, measured along the model z axis from model z = 0 (the keel baseline of
    /// a deck with its keel at z = 0). See [`FloatingPosition::waterline_z_model`].
    pub z_waterline_at_cg: f64,
    /// Heel (degrees), positive starboard down.
    pub heel_deg: f64,
    /// Trim (degrees), positive bow down.
    pub trim_deg: f64,
    /// Mass of the nodal-mass model (kg).
    pub mass: f64,
    /// Centre of gravity (m, model frame).
    pub cg: [f64; 3],
    /// Displaced volume (m³).
    pub volume: f64,
    /// Centre of buoyancy (m, model frame).
    pub cob: [f64; 3],
    /// Waterplane area (m², in the calm water plane).
    pub waterplane_area: f64,
    /// Transverse metacentric height `C44 / (ρ g V)` (m): about the earth x axis through
    /// the CG.
    pub gm_t: f64,
    /// Longitudinal metacentric height `C55 / (ρ g V)` (m): about the earth y axis
    /// through the CG.
    pub gm_l: f64,
    /// Residual at the position returned.
    pub residual: Residual,
    /// Hydrostatic stiffness about the CG, rows and columns surge, sway, heave, roll,
    /// pitch, yaw, in earth-aligned axes through the CG (N/m, N/rad, N·m/m, N·m/rad);
    /// [`Hydrostatics::stiffness_about`] gives the terms (Capytaine's convention).
    pub hydrostatic_stiffness: [[f64; 6]; 6],
    /// The floating position (not serialised).
    #[serde(skip)]
    pub position: FloatingPosition,
    /// The hydrostatics at that position in the earth frame (not serialised).
    #[serde(skip)]
    pub hydrostatics: Hydrostatics,
    /// Remarks (not serialised): negative GM.
    #[serde(skip)]
    pub warnings: Vec<BalanceWarning>,
}

/// What stops the water level from rising further in [`BalanceError::TooHeavy`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freeboard {
    /// The top of the modelled envelope (the deck of a closed surface).
    TopOfSurface,
    /// An open edge of the envelope (an open deck edge): water would pour in there.
    OpenEdge {
        /// An element on that edge.
        element: Id,
    },
}

impl std::fmt::Display for Freeboard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Freeboard::TopOfSurface => f.write_str("the top of the modelled surface"),
            Freeboard::OpenEdge { element } => write!(
                f,
                "an open edge of the surface at element {element}, where water would pour in"
            ),
        }
    }
}

/// Why there is no balanced position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BalanceError {
    /// The surface is unusable.
    #[error(transparent)]
    Surface(#[from] SurfaceError),
    /// The mass model could not be built.
    #[error(transparent)]
    Mass(#[from] MassError),
    /// The mass is not positive or a setting is out of range.
    #[error("{what} = {value}: must be a positive number")]
    BadInput {
        /// Which input.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// Even with the water at the limit of the modelled freeboard (level) the buoyancy
    /// is less than the weight.
    #[error(
        "too heavy to float with the modelled freeboard: mass {mass_kg:.6e} kg, but at most {max_displacement_kg:.6e} kg displaced level with the water at model z = {limit_z_model_m:.4} m ({limit})"
    )]
    TooHeavy {
        /// Mass (kg).
        mass_kg: f64,
        /// ρV with the water level at the limit (kg).
        max_displacement_kg: f64,
        /// The limiting water level (m, model z, level).
        limit_z_model_m: f64,
        /// What limits it.
        limit: Freeboard,
    },
    /// The surface encloses no volume below its freeboard: a single plate, or an open
    /// surface (not an envelope of the ship).
    #[error(
        "the outer shell encloses no volume below {limit} (model z = {limit_z_model_m:.4} m): a single plate or an open surface cannot float; select the ship's whole envelope (hull and deck)"
    )]
    NoVolume {
        /// The limiting water level (m, model z, level).
        limit_z_model_m: f64,
        /// What limits it.
        limit: Freeboard,
    },
    /// The iteration did not reach the tolerances.
    #[error(
        "no equilibrium after {iterations} iterations: force residual {force_rel:.3e}, moment arm residual {moment_rel:.3e} (relative)"
    )]
    NoEquilibrium {
        /// Newton steps taken.
        iterations: usize,
        /// Last `|ρV − m| / m`.
        force_rel: f64,
        /// Last relative moment arm.
        moment_rel: f64,
        /// The last position and its hydrostatics (`converged` false).
        last: Box<BalanceResult>,
    },
    /// Open edges of the envelope are below the waterline at the position found: the
    /// envelope leaks (or the deck is immersed at an open deck edge).
    #[error(
        "the envelope leaks below the waterline: {edges} open edges under water, the deepest {depth_m:.4} m deep at element {element}"
    )]
    Leak {
        /// Open edges under water.
        edges: usize,
        /// Depth of the deepest (m).
        depth_m: f64,
        /// An element on it.
        element: Id,
    },
}

/// One evaluation: hydrostatics about the CG and the residual.
struct State {
    pose: FloatingPosition,
    cg_earth: Point3<f64>,
    h: Hydrostatics,
    /// (ρgV − mg)/(mg), M_x/(mgL), M_y/(mgL)
    f: Vector3<f64>,
}

struct Problem<'a> {
    tri: &'a TriSurface,
    mass: f64,
    cg_model: Point3<f64>,
    rho: f64,
    g: f64,
    length: f64,
}

impl Problem<'_> {
    fn eval(&self, pose: FloatingPosition) -> State {
        let cg_earth = pose.to_earth(&self.cg_model);
        let h = hydrostatics_at(self.tri, &pose, &cg_earth);
        let w = self.mass * self.g;
        let b = self.rho * self.g * h.volume_m3;
        let dx = h.cob_earth.x - cg_earth.x;
        let dy = h.cob_earth.y - cg_earth.y;
        let f = Vector3::new(
            (b - w) / w,
            b * dy / (w * self.length),
            -b * dx / (w * self.length),
        );
        State {
            pose,
            cg_earth,
            h,
            f,
        }
    }

    fn residual(&self, s: &State) -> Residual {
        let dx = s.h.cob_earth.x - s.cg_earth.x;
        let dy = s.h.cob_earth.y - s.cg_earth.y;
        Residual {
            force_rel: (self.rho * s.h.volume_m3 - self.mass).abs() / self.mass,
            moment_rel: dx.hypot(dy) / self.length,
        }
    }

    /// d f / d (sinkage, heel, trim) from the hydrostatic stiffness.
    fn jacobian(&self, s: &State) -> Matrix3<f64> {
        let c =
            s.h.stiffness_about(&s.cg_earth, self.mass, self.rho, self.g);
        // rows heave, roll, pitch; columns heave, roll, pitch, yaw motions about the CG
        let c34 = Matrix3x4::from_fn(|i, j| c[(2 + i, 2 + j)]);
        let (st, ct) = s.pose.trim_rad.sin_cos();
        // CG relative to the model origin (earth axes)
        let d = s.cg_earth.coords - Vector3::new(0.0, 0.0, -s.pose.sinkage_m);
        // (t_z, ω_x, ω_y, ω_z) per unit (sinkage, heel, trim)
        let t = Matrix4x3::new(
            -1.0,
            ct * d.y,
            -d.x,
            0.0,
            ct,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            -st,
            0.0,
        );
        let w = self.mass * self.g;
        let scale = Matrix3::from_diagonal(&Vector3::new(
            1.0 / w,
            1.0 / (w * self.length),
            1.0 / (w * self.length),
        ));
        -(scale * c34 * t)
    }

    fn fd_jacobian(&self, s: &State) -> Matrix3<f64> {
        let steps = [1e-6 * self.length, 1e-7, 1e-7];
        let mut j = Matrix3::zeros();
        for k in 0..3 {
            let mut q = pose_vec(&s.pose);
            q[k] += steps[k];
            let fp = self.eval(vec_pose(&q)).f;
            q[k] -= 2.0 * steps[k];
            let fm = self.eval(vec_pose(&q)).f;
            j.set_column(k, &((fp - fm) / (2.0 * steps[k])));
        }
        j
    }

    /// Level draft with ρV = m, by safeguarded Newton on [lo, hi] (model z).
    fn level_draft(&self, lo: f64, hi: f64) -> f64 {
        let (mut a, mut b) = (lo, hi);
        let mut z = 0.5 * (a + b);
        for _ in 0..100 {
            let s = self.eval(FloatingPosition::level(z));
            let r = self.rho * s.h.volume_m3 - self.mass;
            if r.abs() <= 1e-14 * self.mass {
                return z;
            }
            if r < 0.0 {
                a = z;
            } else {
                b = z;
            }
            let slope = self.rho * s.h.waterplane_area_m2;
            let mut next = if slope > 0.0 { z - r / slope } else { f64::NAN };
            if !(next > a && next < b) {
                next = 0.5 * (a + b);
            }
            if (next - z).abs() <= 1e-15 * self.length.max(1.0) {
                return next;
            }
            z = next;
        }
        z
    }

    fn result(&self, s: &State, converged: bool, iterations: usize) -> BalanceResult {
        let c =
            s.h.stiffness_about(&s.cg_earth, self.mass, self.rho, self.g);
        let rgv = self.rho * self.g * s.h.volume_m3;
        let (gm_t, gm_l) = if rgv > 0.0 {
            (c[(3, 3)] / rgv, c[(4, 4)] / rgv)
        } else {
            (f64::NAN, f64::NAN)
        };
        let mut warnings = Vec::new();
        if gm_t < 0.0 {
            warnings.push(BalanceWarning::NegativeGmT { gm_t_m: gm_t });
        }
        if gm_l < 0.0 {
            warnings.push(BalanceWarning::NegativeGmL { gm_l_m: gm_l });
        }
        let cob = s.pose.to_model(&s.h.cob_earth);
        let mut k = [[0.0; 6]; 6];
        for (i, row) in k.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = c[(i, j)];
            }
        }
        BalanceResult {
            converged,
            iterations,
            z_waterline_at_cg: s.pose.waterline_z_model(self.cg_model.x, self.cg_model.y),
            heel_deg: s.pose.heel_rad.to_degrees(),
            trim_deg: s.pose.trim_rad.to_degrees(),
            mass: self.mass,
            cg: [self.cg_model.x, self.cg_model.y, self.cg_model.z],
            volume: s.h.volume_m3,
            cob: [cob.x, cob.y, cob.z],
            waterplane_area: s.h.waterplane_area_m2,
            gm_t,
            gm_l,
            residual: self.residual(s),
            hydrostatic_stiffness: k,
            position: s.pose,
            hydrostatics: s.h,
            warnings,
        }
    }
}

fn pose_vec(p: &FloatingPosition) -> Vector3<f64> {
    Vector3::new(p.sinkage_m, p.heel_rad, p.trim_rad)
}

fn vec_pose(q: &Vector3<f64>) -> FloatingPosition {
    FloatingPosition {
        sinkage_m: q[0],
        heel_rad: q[1],
        trim_rad: q[2],
    }
}

/// Floats `surface` with the mass and CG of `model`'s nodal-mass model
/// ([`mass_model`]).
pub fn balance_model(
    model: &Model,
    surface: &Surface,
    options: &BalanceOptions,
) -> Result<BalanceResult, BalanceError> {
    let mass = mass_model(model)?.properties();
    balance(&TriSurface::new(surface)?, &mass, options)
}

/// The still-water equilibrium of a ship of `mass` (total and CG; the inertia is not
/// used) whose envelope is `tri`.
///
/// Starting from `options.initial` or from the level draft with ρV = m, Newton steps on
/// (sinkage, heel, trim) use the analytic Jacobian from the hydrostatic stiffness about
/// the CG (the exact derivative of the clipped-polyhedron integrals where they are
/// smooth), with a backtracking line search on the residual norm; when the line search
/// fails the Jacobian is taken by central differences once. The residual is buoyancy
/// minus weight over the weight and the roll and pitch moments of the buoyancy about the
/// CG over weight × length; converged when [`Residual`] is within the tolerances.
///
/// Errors: [`BalanceError::TooHeavy`] before iterating (checked level at the limit of
/// the freeboard), [`BalanceError::Leak`] when open edges are under water at the position
/// found, [`BalanceError::NoEquilibrium`] otherwise. A negative GM is a warning in the
/// result.
pub fn balance(
    tri: &TriSurface,
    mass: &MassProperties,
    options: &BalanceOptions,
) -> Result<BalanceResult, BalanceError> {
    for (what, value) in [
        ("mass_kg", mass.total),
        ("rho_water_kg_m3", options.rho_water_kg_m3),
        ("g_m_s2", options.g_m_s2),
        ("force_tol_rel", options.force_tol_rel),
        ("moment_tol_rel", options.moment_tol_rel),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(BalanceError::BadInput { what, value });
        }
    }
    let p = Problem {
        tri,
        mass: mass.total,
        cg_model: mass.cg_model,
        rho: options.rho_water_kg_m3,
        g: options.g_m_s2,
        length: tri.length_x_m(),
    };
    // the freeboard: the top of the surface, or the lowest open edge point
    let (z_min, z_max) = tri.z_range_model_m();
    let mut limit = (z_max, Freeboard::TopOfSurface);
    for &([a, b], element) in tri.open_edges() {
        let z = tri.points_model[a as usize]
            .z
            .min(tri.points_model[b as usize].z);
        if z <= limit.0 && !matches!(limit.1, Freeboard::OpenEdge { .. }) || z < limit.0 {
            limit = (z, Freeboard::OpenEdge { element });
        }
    }
    let top = p.eval(FloatingPosition::level(limit.0));
    if top.h.volume_m3 <= 1e-9 * tri.length_x_m().powi(3) {
        return Err(BalanceError::NoVolume {
            limit_z_model_m: limit.0,
            limit: limit.1,
        });
    }
    if p.rho * top.h.volume_m3 < p.mass {
        return Err(BalanceError::TooHeavy {
            mass_kg: p.mass,
            max_displacement_kg: p.rho * top.h.volume_m3,
            limit_z_model_m: limit.0,
            limit: limit.1,
        });
    }
    let start = options
        .initial
        .unwrap_or_else(|| FloatingPosition::level(p.level_draft(z_min, limit.0)));
    let mut s = p.eval(start);
    let mut iterations = 0;
    let done = |s: &State| {
        let r = p.residual(s);
        r.force_rel <= options.force_tol_rel && r.moment_rel <= options.moment_tol_rel
    };
    let mut converged = done(&s);
    while !converged && iterations < options.max_iterations {
        let norm0 = s.f.norm();
        let mut next = None;
        for use_fd in [false, true] {
            let j = if use_fd {
                p.fd_jacobian(&s)
            } else {
                p.jacobian(&s)
            };
            let Some(step) = j.lu().solve(&(-s.f)) else {
                continue;
            };
            if !step.iter().all(|v| v.is_finite()) {
                continue;
            }
            let q0 = pose_vec(&s.pose);
            let mut alpha = 1.0;
            while alpha > 1e-4 {
                let trial = p.eval(vec_pose(&(q0 + alpha * step)));
                if trial.f.norm() < (1.0 - 1e-4 * alpha) * norm0 {
                    next = Some(trial);
                    break;
                }
                alpha *= 0.5;
            }
            if next.is_some() {
                break;
            }
        }
        let Some(n) = next else {
            break;
        };
        s = n;
        iterations += 1;
        converged = done(&s);
    }
    if let Some(l) = s.h.leak {
        return Err(BalanceError::Leak {
            edges: l.edges,
            depth_m: l.depth_m,
            element: l.element,
        });
    }
    let result = p.result(&s, converged, iterations);
    if converged {
        Ok(result)
    } else {
        Err(BalanceError::NoEquilibrium {
            iterations,
            force_rel: result.residual.force_rel,
            moment_rel: result.residual.moment_rel,
            last: Box::new(result),
        })
    }
}

impl BalanceResult {
    /// A plain-text table of the result (for a terminal), units in the labels.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let row = |s: &mut String, k: &str, v: String| s.push_str(&format!("{k:<28} {v}\n"));
        row(&mut s, "converged", self.converged.to_string());
        row(&mut s, "iterations", self.iterations.to_string());
        row(&mut s, "mass (kg)", format!("{:.6e}", self.mass));
        row(
            &mut s,
            "CG (m, model)",
            format!("{:.4} {:.4} {:.4}", self.cg[0], self.cg[1], self.cg[2]),
        );
        row(
            &mut s,
            "waterline z at CG (m)",
            format!("{:.4}", self.z_waterline_at_cg),
        );
        row(&mut s, "heel (deg)", format!("{:.4}", self.heel_deg));
        row(&mut s, "trim (deg)", format!("{:.4}", self.trim_deg));
        row(&mut s, "volume (m3)", format!("{:.4}", self.volume));
        row(
            &mut s,
            "COB (m, model)",
            format!("{:.4} {:.4} {:.4}", self.cob[0], self.cob[1], self.cob[2]),
        );
        row(
            &mut s,
            "waterplane area (m2)",
            format!("{:.4}", self.waterplane_area),
        );
        row(&mut s, "GM_T (m)", format!("{:.4}", self.gm_t));
        row(&mut s, "GM_L (m)", format!("{:.4}", self.gm_l));
        row(
            &mut s,
            "residual force, moment",
            format!(
                "{:.2e} {:.2e}",
                self.residual.force_rel, self.residual.moment_rel
            ),
        );
        s
    }
}
