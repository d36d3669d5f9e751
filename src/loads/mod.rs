//! Quasi-static load cases for the user's own FE model: nodal forces and moments,
//! gravity, a statically determinate support, the decks that carry them and the
//! equilibrium check.
//!
//! A [`LoadCase`] holds nodal loads in the model (basic) frame and a gravity vector in
//! the model frame. [`balanced_case`] builds one from a set of external nodal forces (the
//! hydrodynamic loads, later; a synthetic distribution in the tests): it solves the
//! rigid-body equation `M a = ΣF_ext + m g` with the 6×6 rigid-body mass matrix of the
//! same [`MassModel`] and adds the d'Alembert loads `−m_i a_i` of every mass, so that
//! the case balances by construction (DESIGN.md §5, "Loads").
//!
//! [`choose_support`] chooses the six constraints of a statically determinate 3-2-1 support,
//! [`write_bdf_deck`] and [`write_inp_deck`] write the decks (`formats/loads.md`), and
//! [`read_load_cases`] and [`check_case`] read the load cases of any deck back and compute
//! their resultants and the support reactions from equilibrium.
//!
//! ## Definitions used by the check
//!
//! - Applied force `F = Σ F_i + Σ_k m_k g` (N, model frame): the nodal forces plus gravity
//!   on every mass of the nodal-mass model (point masses at their own centre of gravity).
//! - Applied moment `M` about the centre of gravity of the mass model (N·m):
//!   `Σ (x_i − x_G) × F_i + Σ M_i + Σ_k (x_k − x_G) × m_k g`.
//! - Load magnitude `S = Σ |F_i| + Σ_k m_k |g|` (N), the sum of the magnitudes of every
//!   force applied (nodal moments are not in it).
//! - Imbalance ratio `max(|F| / S, |M| / (S L))` with `L` the largest side of the bounding
//!   box of the model's nodes (m).
//! - Reactions: the six support forces that balance `F`, `M` (N); the max reaction ratio
//!   is the largest of their magnitudes over `S`.

mod check;
mod deck_bdf;
mod deck_inp;
pub mod events;
pub mod hydro_case;
mod moments;
pub mod neutral_axis;
pub mod sections;
mod support;

use nalgebra::{Matrix3, Point3, Vector3, Vector6};

pub use check::{
    CaseReport, CheckFilesError, CheckFilesOptions, CheckReport, CheckedCase, CheckedFiles,
    DeckCases, Reaction, ReactionReport, SupportReport, Totals, check_case, check_deck_files,
    model_length_m, read_load_cases, totals,
};
pub use deck_bdf::{BdfDeckOptions, BdfDeckSets, BulkData, has_control_section, write_bdf_deck};
pub use deck_inp::{
    GRAVITY_SET, GROUND_SET, GroundNodes, InpDeckOptions, InpModelData, write_inp_deck,
};
pub use moments::{MomentCarry, carried_moments};
pub use support::{Constraint, Support, choose_support, support_from_constraints, support_on};

use crate::model::mass::MassModel;
use crate::model::{Id, Model};

/// A force and a moment applied at a grid, both in the model (basic) frame. The decks
/// write them in the grid's displacement frame (Nastran CD, INP `*TRANSFORM`) when it has
/// one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodalLoad {
    /// Grid id.
    pub node: Id,
    /// Force (N, model frame).
    pub force_model_n: Vector3<f64>,
    /// Moment (N·m, model frame).
    pub moment_model_nm: Vector3<f64>,
}

/// One quasi-static load case.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// Case number (the SUBCASE id in Nastran, the step's position in INP).
    pub id: Id,
    /// A label (Nastran LABEL, INP step name).
    pub name: String,
    /// The instant of the simulation it was taken at (s), if any.
    pub time_s: Option<f64>,
    /// Gravitational acceleration in the model (body) frame (m/s²), applied by the FE
    /// package to its own mass (GRAV, `*DLOAD ... GRAV`).
    pub gravity_model_m_s2: Vector3<f64>,
    /// Nodal loads, at most one per grid, sorted by grid id.
    pub nodal: Vec<NodalLoad>,
}

/// The rigid-body acceleration field of the ship: at a point `x` (m, model frame) the
/// acceleration is `a₀ + α × r + ω × (ω × r)` with `r = x − reference`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyMotion {
    /// The point `a₀` refers to (m, model frame).
    pub reference_model: Point3<f64>,
    /// Linear acceleration of the reference point `a₀` (m/s², model frame).
    pub acceleration_model_m_s2: Vector3<f64>,
    /// Angular acceleration α (rad/s², model frame).
    pub angular_acceleration_model_rad_s2: Vector3<f64>,
    /// Angular velocity ω (rad/s, model frame), for the centripetal terms.
    pub angular_velocity_model_rad_s: Vector3<f64>,
}

impl RigidBodyMotion {
    /// Acceleration (m/s², model frame) of the material point at `x_model` (m).
    pub fn acceleration_at(&self, x_model: Point3<f64>) -> Vector3<f64> {
        let r = x_model - self.reference_model;
        let w = self.angular_velocity_model_rad_s;
        self.acceleration_model_m_s2
            + self.angular_acceleration_model_rad_s2.cross(&r)
            + w.cross(&w.cross(&r))
    }
}

/// What goes wrong when building, writing or checking load cases.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadsError {
    /// A load names a grid the model does not have.
    #[error("load case {case}: grid {node} does not exist in the model")]
    MissingNode {
        /// Case id.
        case: Id,
        /// Grid id.
        node: Id,
    },
    /// The grid's displacement system is not in the model.
    #[error("grid {node}: its displacement coordinate system {cd} does not exist")]
    MissingFrame {
        /// Grid id.
        node: Id,
        /// Coordinate system id.
        cd: Id,
    },
    /// The rigid-body mass matrix cannot be inverted (no mass, or mass on a line).
    #[error("the 6×6 rigid-body mass matrix is singular (total mass {mass_kg} kg)")]
    SingularMass {
        /// Total mass (kg).
        mass_kg: f64,
    },
    /// The support cannot be made statically determinate.
    #[error("support: {0}")]
    Support(String),
    /// A deck could not be read as load cases: the message names file, line, column and
    /// field.
    #[error("{0}")]
    Deck(String),
    /// The nodal hydrodynamic coefficients do not fit (sizes, reference point).
    #[error("nodal coefficients: {0}")]
    Coefficients(String),
    /// An event cannot be selected or built (no such sample, a quantity that needs
    /// the ship's geometry, a bad specification).
    #[error("event: {0}")]
    Event(String),
    /// A value is not finite.
    #[error("load case {case}: {what} is not finite")]
    NotFinite {
        /// Case id.
        case: Id,
        /// Which value.
        what: String,
    },
}

/// Why a load deck could not be written.
#[derive(Debug, thiserror::Error)]
pub enum DeckWriteError {
    /// A case does not fit the model (a missing grid or frame, a value that is not
    /// finite, no support).
    #[error(transparent)]
    Invalid(#[from] LoadsError),
    /// Writing failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// The d'Alembert loads `−m a` of every mass of `mass` under the rigid-body `motion`,
/// one [`NodalLoad`] per grid (sorted by grid id), in the model frame:
///
/// - lumped nodal mass m at x: force `−m a(x)`;
/// - attached mass (CONM2, offset bar ends) of mass m at its centre of gravity c with
///   inertia I about c, carried by grid g: force `F = −m a(c)` and moment
///   `(c − x_g) × F − (I α + ω × I ω)` at the grid (N·m).
pub fn inertia_loads(
    model: &Model,
    mass: &MassModel,
    motion: &RigidBodyMotion,
) -> Result<Vec<NodalLoad>, LoadsError> {
    let mut out = Vec::with_capacity(mass.nodal.len() + mass.attached.len());
    for it in &mass.nodal {
        let f = -it.mass * motion.acceleration_at(it.position_model);
        out.push(NodalLoad {
            node: it.node,
            force_model_n: f,
            moment_model_nm: Vector3::zeros(),
        });
    }
    let alpha = motion.angular_acceleration_model_rad_s2;
    let w = motion.angular_velocity_model_rad_s;
    for it in &mass.attached {
        let grid = model.position(it.node).ok_or(LoadsError::MissingNode {
            case: 0,
            node: it.node,
        })?;
        let f = -it.mass * motion.acceleration_at(it.position_model);
        let i: &Matrix3<f64> = &it.inertia_model;
        let rotary = -(i * alpha + w.cross(&(i * w)));
        out.push(NodalLoad {
            node: it.node,
            force_model_n: f,
            moment_model_nm: (it.position_model - grid).cross(&f) + rotary,
        });
    }
    Ok(merge(out))
}

/// Sums loads on the same grid; the result is sorted by grid id.
pub fn merge(mut loads: Vec<NodalLoad>) -> Vec<NodalLoad> {
    loads.sort_by_key(|l| l.node);
    let mut out: Vec<NodalLoad> = Vec::with_capacity(loads.len());
    for l in loads {
        match out.last_mut() {
            Some(last) if last.node == l.node => {
                last.force_model_n += l.force_model_n;
                last.moment_model_nm += l.moment_model_nm;
            }
            _ => out.push(l),
        }
    }
    out
}

/// The rigid-body motion under which the external loads, gravity and the d'Alembert
/// loads balance: with the 6×6 rigid-body mass matrix `M` of `mass` about its centre of
/// gravity G, `M [a_G; α] = [ΣF + m g; Σ M_G − ω × I_G ω]`, `ΣF` and `Σ M_G` the
/// resultant of `external` (N, N·m about G), `g` the gravity (m/s², model frame) and ω
/// the angular velocity (rad/s).
pub fn balancing_motion(
    model: &Model,
    mass: &MassModel,
    external: &[NodalLoad],
    gravity_model_m_s2: Vector3<f64>,
    angular_velocity_model_rad_s: Vector3<f64>,
) -> Result<RigidBodyMotion, LoadsError> {
    let props = mass.properties();
    let cg = props.cg_model;
    let (force, moment) = resultant(model, external, &cg)?;
    let m6 = mass.rigid_body_matrix(cg);
    let inertia = m6.fixed_view::<3, 3>(3, 3).into_owned();
    let w = angular_velocity_model_rad_s;
    let rhs_f = force + props.total * gravity_model_m_s2;
    let rhs_m = moment - w.cross(&(inertia * w));
    let rhs = Vector6::new(rhs_f.x, rhs_f.y, rhs_f.z, rhs_m.x, rhs_m.y, rhs_m.z);
    let x = m6
        .lu()
        .solve(&rhs)
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .ok_or(LoadsError::SingularMass {
            mass_kg: props.total,
        })?;
    Ok(RigidBodyMotion {
        reference_model: cg,
        acceleration_model_m_s2: Vector3::new(x[0], x[1], x[2]),
        angular_acceleration_model_rad_s2: Vector3::new(x[3], x[4], x[5]),
        angular_velocity_model_rad_s: w,
    })
}

/// A load case that balances by construction: the `external` nodal loads, the
/// d'Alembert loads of the [`balancing_motion`] and gravity (as the case's GRAV). Also
/// returns the motion.
pub fn balanced_case(
    model: &Model,
    mass: &MassModel,
    id: Id,
    name: &str,
    external: &[NodalLoad],
    gravity_model_m_s2: Vector3<f64>,
    angular_velocity_model_rad_s: Vector3<f64>,
) -> Result<(LoadCase, RigidBodyMotion), LoadsError> {
    let motion = balancing_motion(
        model,
        mass,
        external,
        gravity_model_m_s2,
        angular_velocity_model_rad_s,
    )?;
    let mut all = inertia_loads(model, mass, &motion)?;
    all.extend_from_slice(external);
    let case = LoadCase {
        id,
        name: name.to_string(),
        time_s: None,
        gravity_model_m_s2,
        nodal: merge(all),
    };
    Ok((case, motion))
}

/// The same case with its gravity applied as nodal forces `m g` on every mass of `mass`
/// (point masses: the force at their own centre of gravity moved to the grid with its
/// moment) and no GRAV. For solvers whose own mass differs from seaload's (MYSTRAN's
/// projected warped quads, CalculiX's expanded curved shells: `formats/loads.md`), such
/// a deck balances on seaload's mass alone.
pub fn gravity_as_nodal_forces(
    model: &Model,
    mass: &MassModel,
    case: &LoadCase,
) -> Result<LoadCase, LoadsError> {
    let g = case.gravity_model_m_s2;
    let mut all = case.nodal.clone();
    for it in &mass.nodal {
        all.push(NodalLoad {
            node: it.node,
            force_model_n: it.mass * g,
            moment_model_nm: Vector3::zeros(),
        });
    }
    for it in &mass.attached {
        let grid = model.position(it.node).ok_or(LoadsError::MissingNode {
            case: case.id,
            node: it.node,
        })?;
        let f = it.mass * g;
        all.push(NodalLoad {
            node: it.node,
            force_model_n: f,
            moment_model_nm: (it.position_model - grid).cross(&f),
        });
    }
    Ok(LoadCase {
        gravity_model_m_s2: Vector3::zeros(),
        nodal: merge(all),
        ..case.clone()
    })
}

/// The load's force and moment in the grid's displacement frame (CD): the components a
/// deck writes with `CID = CD` (Nastran) or under `*TRANSFORM` (INP). Identity for CD = 0.
pub fn in_node_frame(
    model: &Model,
    load: &NodalLoad,
) -> Result<(Id, Vector3<f64>, Vector3<f64>), LoadsError> {
    let node = model.node(load.node).ok_or(LoadsError::MissingNode {
        case: 0,
        node: load.node,
    })?;
    if node.cd == 0 {
        return Ok((0, load.force_model_n, load.moment_model_nm));
    }
    let axes = node_axes(model, load.node)?;
    Ok((
        node.cd,
        axes.transpose() * load.force_model_n,
        axes.transpose() * load.moment_model_nm,
    ))
}

/// The axes (columns, model frame) of a grid's displacement frame at the grid.
pub fn node_axes(model: &Model, id: Id) -> Result<Matrix3<f64>, LoadsError> {
    let node = model
        .node(id)
        .ok_or(LoadsError::MissingNode { case: 0, node: id })?;
    if node.cd == 0 {
        return Ok(Matrix3::identity());
    }
    let c = model.coord(node.cd).ok_or(LoadsError::MissingFrame {
        node: id,
        cd: node.cd,
    })?;
    Ok(c.axes_at(node.position_model))
}

/// Checks that every value of `case` is finite and every grid exists.
pub(crate) fn validate_case(model: &Model, case: &LoadCase) -> Result<(), LoadsError> {
    if !case.gravity_model_m_s2.iter().all(|v| v.is_finite()) {
        return Err(LoadsError::NotFinite {
            case: case.id,
            what: "gravity".into(),
        });
    }
    for l in &case.nodal {
        if model.node(l.node).is_none() {
            return Err(LoadsError::MissingNode {
                case: case.id,
                node: l.node,
            });
        }
        if !(l.force_model_n.iter().all(|v| v.is_finite())
            && l.moment_model_nm.iter().all(|v| v.is_finite()))
        {
            return Err(LoadsError::NotFinite {
                case: case.id,
                what: format!("the load at grid {}", l.node),
            });
        }
    }
    Ok(())
}

/// Nastran large-field (16 columns) text of a real: ten or more significant digits,
/// always with a decimal point, `E` exponent as Nastran reads it (`-1.234567890E+5` is
/// written `-1.23456789E+5`). Fast: one formatting pass, no search.
pub(crate) fn real16(v: f64, out: &mut String) {
    use std::fmt::Write;
    if v == 0.0 || !v.is_finite() {
        out.push_str(if v == 0.0 { "0." } else { "NaN" });
        return;
    }
    let start = out.len();
    // sign + d + . + p digits + E + sign + up to 3 exponent digits ≤ 16
    let mut p = 10usize;
    loop {
        out.truncate(start);
        let _ = write!(out, "{v:.p$E}");
        // Rust writes 1.5E-7 / 1.5E7: keep it, Nastran reads both
        if out.len() - start <= 16 || p == 1 {
            break;
        }
        p -= out.len() - start - 16;
    }
}

/// An INP real: shortest round-trip text, 20 characters at most (ccx reads 20).
pub(crate) fn real_inp(v: f64, out: &mut String) {
    use std::fmt::Write;
    let v = if v == 0.0 { 0.0 } else { v };
    let _ = write!(out, "{v:.12E}");
}

/// Force and moment about `cg` (model frame) of nodal loads; a load on a node the
/// model does not have is an error.
pub(crate) fn resultant(
    model: &Model,
    loads: &[NodalLoad],
    cg: &Point3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>), LoadsError> {
    let mut f = Vector3::zeros();
    let mut m = Vector3::zeros();
    for l in loads {
        let p = model.position(l.node).ok_or(LoadsError::MissingNode {
            case: 0,
            node: l.node,
        })?;
        f += l.force_model_n;
        m += (p - cg).cross(&l.force_model_n) + l.moment_model_nm;
    }
    Ok((f, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real16_fits_and_reads_back() {
        for v in [
            1.0,
            -1.0,
            123456.789012345,
            -9.87654321e-300,
            3.3e300,
            -1e-7,
            0.1,
            2.0f64.sqrt() * 1e5,
        ] {
            let mut s = String::new();
            real16(v, &mut s);
            assert!(s.len() <= 16, "{s}");
            let back: f64 = s.parse().unwrap();
            assert!((back - v).abs() <= 1e-9 * v.abs(), "{v} {s}");
        }
    }
}
