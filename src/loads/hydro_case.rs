//! The balanced load case at an instant of a time-domain run (DESIGN.md §5, "Loads").
//!
//! At sample `i` of a [`TimeSeries`] the ship is at its instantaneous position: CG at
//! `x_G = x_G,rest + p` (earth), attitude `R = R(Θ)` (body → earth), body axes the model
//! axes turned by the balanced position `R₀` ([`crate::timedomain`] module docs). A model
//! point `x` is at `x_G + R R₀ (x − x_G,model)`; `Q = R R₀` turns model axes into earth
//! axes.
//!
//! Nodal loads, all in the model frame:
//!
//! - **Froude–Krylov and hydrostatic**, as the simulation's [`FroudeKrylov`] mode:
//!   - nonlinear: at every Gauss point of the hull (the points of
//!     [`crate::timedomain::IntegrationSurface::from_hull`]) at its instantaneous earth
//!     position, the head `h` of the incident wave ([`WaveField::dynamic_pressure_at`]
//!     / ρg, ramp included) and, where `h − z > 0`, `p_hs = −ρ g z` and `p_FK = ρ g h`
//!     (the simulation's formula); the force `−p n w` (n the outward normal in the model
//!     frame, w the weight) goes to the element's nodes with the shape functions `N_i`.
//!     The simulation evaluates the head by a Taylor series (error ≲ 2·10⁻⁴ of a wave
//!     amplitude); this module evaluates it exactly.
//!   - linear: on the Gauss points wet at rest (earth z < 0 in the balanced position),
//!     whatever the wave and the motion: `p_hs = −ρ g z` with z the point's instantaneous
//!     height (no clipping: linear theory's pressure, negative where the point has come
//!     out of the water), force `−p n w` as above, whose sum is the simulation's
//!     `buoyancy − C ξ` to first order in the motion; the Froude–Krylov force from the
//!     nodal Froude–Krylov coefficients exactly as the diffraction below (the
//!     simulation's linear Froude–Krylov force is the same table, so their sums agree).
//!     Without nodal coefficients the linear Froude–Krylov pressure is the incident
//!     pressure at the point's rest position moved by the ship's horizontal drift.
//! - **Linear parts** (only with [`NodalCoefficients`]): diffraction from the wave
//!   components with the phase at the ship's position, radiation memory by convolution of
//!   the nodal retardation functions with the earth-axis velocity history
//!   `ν = (u, R ω_b)` over the last [`EventContext::radiation_window_s`] seconds (use the
//!   simulation's memory length), and the infinite-frequency added-mass
//!   force `−a_n(∞) ν̇` ([`crate::transfer::reconstruct`]). The coefficients act in the
//!   earth frame as in the simulation: a coefficient force `f` (balanced model frame) is
//!   `R₀ f` in the earth frame and `Qᵀ R₀ f` in the instantaneous model frame.
//! - **At forward speed** (coefficients with [`NodalCoefficients::speed`], the field
//!   [`WaveField::seen_moving_at`] the same speed, else an error): the diffraction's phases
//!   turn at the encounter frequencies, and the radiation adds the speed terms of
//!   [`crate::transfer::reconstruct::nodal_speed_radiation`] on the velocity history and
//!   on the CG's displacement history `(p, Θ)` over the same window, the zero-speed
//!   memory then being that of the zero-speed damping: the simulation's
//!   [`crate::timedomain::SpeedRadiation`] node by node.
//! - **Acceleration**: `(M + A∞) [a_G; α] = [ΣF + m g; ΣM_G − ω × I ω]` in model axes about
//!   the CG, M from the same [`MassModel`] as the d'Alembert loads and A∞ the
//!   infinite-frequency added mass of the nodal coefficients (zero without them), so that
//!   the nodal A∞ forces `−a_n(∞) ν̇` and the d'Alembert loads `−m_i a_i` balance the rest
//!   exactly.
//! - **Gravity** `Qᵀ (0, 0, −g)` as the case's GRAV.
//!
//! [`EventDiagnostics`] compares every summed component with the simulation's force at
//! that sample (body axes, about the CG).

use nalgebra::{Matrix3, Matrix6, Point3, Rotation3, Vector3, Vector6};

use super::{LoadCase, LoadsError, NodalLoad, RigidBodyMotion, inertia_loads, merge, resultant};
use crate::hull::Hull;
use crate::hydrostatics::FloatingPosition;
use crate::model::mass::MassModel;
use crate::model::{Id, Model};
use crate::timedomain::frames::rotation;
use crate::timedomain::surface::Wrench;
use crate::timedomain::{FroudeKrylov, Sample, TimeSeries};
use crate::transfer::NodalCoefficients;
use crate::transfer::reconstruct::{self, Excitation, WaveTerm};
use crate::waves::WaveField;

/// What the event load cases of one run are built from.
#[derive(Debug, Clone, Copy)]
pub struct EventContext<'a> {
    /// The FE model (SI).
    pub model: &'a Model,
    /// Its nodal masses: the simulation's mass matrix must be made of these.
    pub mass: &'a MassModel,
    /// The wetted outer shell with its Gauss points (those of the simulation's surface).
    pub hull: &'a Hull,
    /// The balanced position the simulation starts from.
    pub pose: &'a FloatingPosition,
    /// The sea of the simulation (same components, ramp and water).
    pub field: &'a WaveField,
    /// Nodal diffraction, radiation and A∞ coefficients; `None` leaves those parts out.
    pub nodal: Option<&'a NodalCoefficients>,
    /// Length of the velocity history given to the radiation memory (s), > 0; the
    /// history from t = 0 is used when it is shorter. The simulation's memory length
    /// (`RadiationMethod::Convolution::memory_s`), so that the memory is the same.
    pub radiation_window_s: f64,
    /// The simulation's Froude–Krylov and hydrostatic model: nonlinear (the pressure on
    /// the instantaneous wetted surface) or linear (on the surface wetted at rest; module
    /// docs).
    pub froude_krylov: FroudeKrylov,
}

/// One force component summed over the nodes against the simulation's, body axes about
/// the CG (N, N·m): `[Fx, Fy, Fz, Mx, My, Mz]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComponentCheck {
    /// Component name as in the time-series CSV (`froude_krylov`, `hydrostatic`, ...).
    pub name: &'static str,
    /// The nodal loads' resultant.
    pub nodal: Wrench,
    /// The simulation's value at that sample.
    pub simulation: Wrench,
}

impl ComponentCheck {
    /// `nodal − simulation` per component.
    pub fn difference(&self) -> Wrench {
        std::array::from_fn(|d| self.nodal[d] - self.simulation[d])
    }

    /// `(|ΔF| / |F_sim|, |ΔM| / |M_sim|)`: the force and moment differences relative
    /// to the simulation's force and moment magnitudes (∞ when those are zero and the
    /// difference is not).
    pub fn relative(&self) -> (f64, f64) {
        let d = self.difference();
        let n = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let r = |a: f64, b: f64| if a == 0.0 { 0.0 } else { a / b };
        (
            r(n(&d[..3]), n(&self.simulation[..3])),
            r(n(&d[3..]), n(&self.simulation[3..])),
        )
    }
}

/// How an event case compares with the simulation at its sample.
#[derive(Debug, Clone, PartialEq)]
pub struct EventDiagnostics {
    /// Sample index.
    pub index: usize,
    /// Its time (s).
    pub time_s: f64,
    /// Wetted Gauss points.
    pub wetted_points: usize,
    /// Per component: `froude_krylov`, `hydrostatic`, `gravity`, and with coefficients
    /// `diffraction` and `radiation` (memory + A∞ with the solved acceleration); last
    /// `hydrodynamic`, the sum of the hydrodynamic components present.
    pub components: Vec<ComponentCheck>,
    /// The solved rigid-body acceleration: CG acceleration (m/s², earth axes) and angular
    /// acceleration (rad/s², body axes), against the simulation's (same axes).
    pub acceleration: [f64; 6],
    /// The simulation's acceleration at the sample, same layout.
    pub simulation_acceleration: [f64; 6],
    /// Velocity history used by the radiation memory (s); 0 without coefficients.
    pub radiation_window_s: f64,
}

impl EventDiagnostics {
    /// How well the summed nodal hydrodynamic load reproduces the simulation's at this
    /// sample: `(|ΔF| / |F|, |ΔM| / M_scale)` of the `hydrodynamic` row, with `F` the
    /// simulation's hydrodynamic force and `M_scale` the largest moment magnitude among
    /// the simulation's hydrodynamic components (Froude–Krylov, hydrostatic, diffraction,
    /// radiation). The total moment about the CG of a floating ship nearly cancels
    /// (buoyancy stands under the CG), so a difference relative to it says little; the
    /// components' moments are the scale the loads act on. `None` without that row.
    pub fn hydrodynamic_agreement(&self) -> Option<(f64, f64)> {
        let total = self.components.iter().find(|c| c.name == "hydrodynamic")?;
        let n = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let d = total.difference();
        let m_scale = self
            .components
            .iter()
            .filter(|c| c.name != "hydrodynamic" && c.name != "gravity")
            .map(|c| n(&c.simulation[3..]))
            .fold(0.0f64, f64::max);
        let rel = |a: f64, b: f64| if a == 0.0 { 0.0 } else { a / b };
        Some((
            rel(n(&d[..3]), n(&total.simulation[..3])),
            rel(n(&d[3..]), m_scale),
        ))
    }
}

/// A precomputed Gauss point.
struct Point {
    /// CG-relative position (m, model axes)
    r_model: Vector3<f64>,
    /// −n w (m², model frame)
    area_model: Vector3<f64>,
    face: usize,
    gauss: usize,
}

fn points(hull: &Hull, cg: &Point3<f64>) -> Vec<Point> {
    let mut out = Vec::new();
    for (fi, f) in hull.faces.iter().enumerate() {
        for (gi, g) in f.gauss.iter().enumerate() {
            out.push(Point {
                r_model: g.position_model - cg,
                area_model: -g.normal_model.into_inner() * g.weight_m2,
                face: fi,
                gauss: gi,
            });
        }
    }
    out
}

/// The instantaneous frames of a sample.
struct Frames {
    /// model axes → earth axes
    q: Matrix3<f64>,
    /// balanced model axes → earth (the coefficients' rotation)
    r0: Matrix3<f64>,
    cg_earth: Point3<f64>,
    /// the CG in the balanced position (earth)
    cg_rest_earth: Point3<f64>,
}

fn frames(pose: &FloatingPosition, cg_model: &Point3<f64>, s: &Sample) -> Frames {
    let r0: Rotation3<f64> = pose.rotation();
    let r = rotation(&Vector3::new(s.motion[3], s.motion[4], s.motion[5]));
    let cg_rest = pose.to_earth(cg_model);
    Frames {
        q: r.matrix() * r0.matrix(),
        r0: *r0.matrix(),
        cg_earth: cg_rest + Vector3::new(s.motion[0], s.motion[1], s.motion[2]),
        cg_rest_earth: cg_rest,
    }
}

/// Froude–Krylov and hydrostatic nodal forces (model frame) at a sample: per hull node
/// (face, local node) accumulated into `fk`, `hs` keyed by node id; returns wetted count.
///
/// In the linear mode the points are those wet at rest, and with `fk_from_coefficients`
/// no Froude–Krylov pressure is applied here (the nodal coefficients give it).
fn pressure_loads(
    ctx: &EventContext,
    pts: &[Point],
    fr: &Frames,
    t_s: f64,
    fk_from_coefficients: bool,
    fk: &mut Vec<NodalLoad>,
    hs: &mut Vec<NodalLoad>,
) -> usize {
    let w = ctx.field.water();
    let rg = w.rho_kg_m3 * w.g_m_s2;
    let earth: Vec<Point3<f64>> = pts.iter().map(|p| fr.cg_earth + fr.q * p.r_model).collect();
    let pd: Vec<f64> =
        if ctx.field.components().is_empty() || ctx.froude_krylov == FroudeKrylov::Linear {
            vec![0.0; earth.len()]
        } else {
            use rayon::prelude::*;
            earth
                .par_chunks(1024)
                .flat_map_iter(|c| ctx.field.dynamic_pressure_at(c, t_s))
                .collect()
        };
    let linear = ctx.froude_krylov == FroudeKrylov::Linear;
    // linear: the points wet at rest, and (without nodal coefficients) the incident
    // pressure at their rest position carried by the ship's horizontal drift
    let rest: Vec<Point3<f64>> = if linear {
        pts.iter()
            .map(|p| fr.cg_rest_earth + fr.r0 * p.r_model)
            .collect()
    } else {
        Vec::new()
    };
    let pd: Vec<f64> = if linear {
        let drift = fr.cg_earth - fr.cg_rest_earth;
        let at: Vec<Point3<f64>> = rest
            .iter()
            .map(|p| Point3::new(p.x + drift.x, p.y + drift.y, p.z))
            .collect();
        if fk_from_coefficients || ctx.field.components().is_empty() {
            vec![0.0; at.len()]
        } else {
            use rayon::prelude::*;
            at.par_chunks(1024)
                .flat_map_iter(|c| ctx.field.dynamic_pressure_at(c, t_s))
                .collect()
        }
    } else {
        pd
    };
    let mut wet = 0;
    for (k, p) in pts.iter().enumerate() {
        let h = pd[k] / rg;
        let z = earth[k].z;
        if linear {
            if rest[k].z >= 0.0 {
                continue;
            }
        } else if h - z <= 0.0 {
            continue;
        }
        wet += 1;
        let face = &ctx.hull.faces[p.face];
        let g = &face.gauss[p.gauss];
        for (i, &node) in face.nodes.iter().enumerate() {
            let n = g.shape[i];
            if n == 0.0 {
                continue;
            }
            hs.push(NodalLoad {
                node,
                force_model_n: p.area_model * (-rg * z * n),
                moment_model_nm: Vector3::zeros(),
            });
            fk.push(NodalLoad {
                node,
                force_model_n: p.area_model * (rg * h * n),
                moment_model_nm: Vector3::zeros(),
            });
        }
    }
    wet
}

fn wrench_body(r0: &Matrix3<f64>, fm: (Vector3<f64>, Vector3<f64>)) -> Wrench {
    let f = r0 * fm.0;
    let m = r0 * fm.1;
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

fn coef_err(e: reconstruct::ReconstructError) -> LoadsError {
    LoadsError::Coefficients(e.to_string())
}

/// Nodal forces from coefficient-ordered arrays, turned by `t` (balanced model → current
/// model).
fn coefficient_loads(c: &NodalCoefficients, f: &[[f64; 3]], t: &Matrix3<f64>) -> Vec<NodalLoad> {
    c.nodes
        .iter()
        .zip(f)
        .map(|(&node, v)| NodalLoad {
            node,
            force_model_n: t * Vector3::from(*v),
            moment_model_nm: Vector3::zeros(),
        })
        .collect()
}

/// The balanced load case at sample `index` of `series` (module docs), numbered `id` and
/// named `name`, with how it compares with the simulation.
pub fn event_load_case(
    ctx: &EventContext,
    series: &TimeSeries,
    index: usize,
    id: Id,
    name: &str,
) -> Result<(LoadCase, EventDiagnostics), LoadsError> {
    let s = series.samples.get(index).ok_or(LoadsError::Event(format!(
        "sample {index} is beyond the time series ({} samples)",
        series.samples.len()
    )))?;
    let model = ctx.model;
    let props = ctx.mass.properties();
    let cg = props.cg_model;
    let fr = frames(ctx.pose, &cg, s);
    let t_s = s.t_s;
    let pts = points(ctx.hull, &cg);
    let (mut fk, mut hs) = (Vec::new(), Vec::new());
    let linear = ctx.froude_krylov == FroudeKrylov::Linear;
    let fk_from_coefficients = linear && ctx.nodal.is_some();
    let wet = pressure_loads(ctx, &pts, &fr, t_s, fk_from_coefficients, &mut fk, &mut hs);
    let (mut fk, hs) = (merge(fk), merge(hs));
    let g = ctx.field.water().g_m_s2;
    let gravity_model = fr.q.transpose() * Vector3::new(0.0, 0.0, -g);
    let omega_model = fr.r0.transpose() * Vector3::from(s.omega_body);

    // linear parts
    let coef_to_model = fr.q.transpose() * fr.r0;
    let mut diffraction = Vec::new();
    let mut memory = Vec::new();
    let mut window = 0.0;
    let mut added = Matrix6::zeros();
    let mut ainf_maps: Vec<(Id, nalgebra::Matrix3x6<f64>)> = Vec::new();
    if let Some(c) = ctx.nodal {
        reconstruct::validate(c).map_err(coef_err)?;
        let scale = super::model_length_m(model).max(1.0);
        if (Point3::from(c.reference_model) - cg).norm() > 1e-6 * scale {
            return Err(LoadsError::Coefficients(format!(
                "the coefficients' reference point {:?} is not the centre of gravity {:?}",
                c.reference_model,
                [cg.x, cg.y, cg.z]
            )));
        }
        let field = ctx.field;
        let speed = c.speed.as_ref().map_or(0.0, |st| st.speed_m_s);
        if field.frame_speed_m_s() != speed {
            return Err(LoadsError::Coefficients(format!(
                "the coefficients are for a forward speed of {speed} m/s but the waves are seen from a frame moving at {} m/s",
                field.frame_speed_m_s()
            )));
        }
        let terms: Vec<WaveTerm> = field
            .components()
            .iter()
            .zip(field.wavenumbers())
            .zip(field.phase_omegas())
            .map(|((w, &k), &phase_omega)| WaveTerm {
                omega_rad_s: w.omega,
                heading_rad: w.heading_rad,
                wavenumber_rad_m: k,
                amplitude_m: nalgebra::Complex::from_polar(w.amplitude_m, w.phase_rad),
                phase_omega_rad_s: phase_omega,
            })
            .collect();
        let f = reconstruct::nodal_excitation(
            c,
            Excitation::Diffraction,
            &terms,
            t_s,
            field.ramp_factor(t_s),
            [s.motion[0], s.motion[1]],
        )
        .map_err(coef_err)?;
        diffraction = coefficient_loads(c, &f, &coef_to_model);
        if fk_from_coefficients {
            let f = reconstruct::nodal_excitation(
                c,
                Excitation::FroudeKrylov,
                &terms,
                t_s,
                field.ramp_factor(t_s),
                [s.motion[0], s.motion[1]],
            )
            .map_err(coef_err)?;
            fk = coefficient_loads(c, &f, &coef_to_model);
        }
        // velocity history (earth axes), the last sample at the event
        let dt = if series.samples.len() > 1 {
            series.samples[1].t_s - series.samples[0].t_s
        } else {
            1.0
        };
        if ctx.radiation_window_s.is_nan() || ctx.radiation_window_s <= 0.0 {
            return Err(LoadsError::Event(format!(
                "radiation window {} s is not positive",
                ctx.radiation_window_s
            )));
        }
        let n = ((ctx.radiation_window_s / dt).round() as usize).clamp(1, index + 1);
        window = n as f64 * dt;
        let hist: Vec<[f64; 6]> = series.samples[index + 1 - n..=index]
            .iter()
            .map(|x| {
                let r = rotation(&Vector3::new(x.motion[3], x.motion[4], x.motion[5]));
                let we = r * Vector3::from(x.omega_body);
                [
                    x.velocity[0],
                    x.velocity[1],
                    x.velocity[2],
                    we.x,
                    we.y,
                    we.z,
                ]
            })
            .collect();
        let tails = series.stats.tail_exponents.unwrap_or([Some(2.0); 6]);
        let mut f =
            reconstruct::nodal_radiation_convolution(c, &hist, dt, &tails).map_err(coef_err)?;
        if c.speed.is_some() {
            // at speed: the speed terms on the velocity and on the CG's displacement
            let displacement: Vec<[f64; 6]> = series.samples[index + 1 - n..=index]
                .iter()
                .map(|x| x.motion)
                .collect();
            let g = reconstruct::nodal_speed_radiation(c, &hist, &displacement, dt)
                .map_err(coef_err)?;
            for (o, x) in f.iter_mut().zip(&g) {
                for d in 0..3 {
                    o[d] += x[d];
                }
            }
        }
        memory = coefficient_loads(c, &f, &coef_to_model);
        // A∞: f_n (current model) = −Qᵀ R₀ A_n blkdiag(Q, Q) a_model
        let mut q6 = Matrix6::zeros();
        q6.fixed_view_mut::<3, 3>(0, 0).copy_from(&fr.q);
        q6.fixed_view_mut::<3, 3>(3, 3).copy_from(&fr.q);
        for (n, a) in c.nodes.iter().zip(&c.added_mass_inf) {
            let an = nalgebra::Matrix3x6::from_fn(|d, j| a[j][d]);
            let t = -(coef_to_model * an * q6);
            let p = model
                .position(*n)
                .ok_or(LoadsError::MissingNode { case: id, node: *n })?;
            let r = p - cg;
            let skew = Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0);
            // resultant of the A∞ forces = −added · a
            let st = skew * t;
            for i in 0..3 {
                for j in 0..6 {
                    added[(i, j)] -= t[(i, j)];
                    added[(3 + i, j)] -= st[(i, j)];
                }
            }
            ainf_maps.push((*n, t));
        }
    }

    // rigid-body acceleration
    let mut external: Vec<NodalLoad> = Vec::with_capacity(fk.len() + hs.len());
    external.extend_from_slice(&fk);
    external.extend_from_slice(&hs);
    external.extend_from_slice(&diffraction);
    external.extend_from_slice(&memory);
    let (fsum, msum) = resultant(model, &external, &cg)?;
    let m6 = ctx.mass.rigid_body_matrix(cg);
    let inertia = m6.fixed_view::<3, 3>(3, 3).into_owned();
    let rhs_f = fsum + props.total * gravity_model;
    let rhs_m = msum - omega_model.cross(&(inertia * omega_model));
    let rhs = Vector6::new(rhs_f.x, rhs_f.y, rhs_f.z, rhs_m.x, rhs_m.y, rhs_m.z);
    let x = (m6 + added)
        .lu()
        .solve(&rhs)
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .ok_or(LoadsError::SingularMass {
            mass_kg: props.total,
        })?;
    let motion = RigidBodyMotion {
        reference_model: cg,
        acceleration_model_m_s2: Vector3::new(x[0], x[1], x[2]),
        angular_acceleration_model_rad_s2: Vector3::new(x[3], x[4], x[5]),
        angular_velocity_model_rad_s: omega_model,
    };
    let ainf: Vec<NodalLoad> = ainf_maps
        .iter()
        .map(|(n, t)| NodalLoad {
            node: *n,
            force_model_n: t * x,
            moment_model_nm: Vector3::zeros(),
        })
        .collect();
    let mut all = inertia_loads(model, ctx.mass, &motion)?;
    all.extend_from_slice(&external);
    all.extend_from_slice(&ainf);
    let case = LoadCase {
        id,
        name: name.to_string(),
        time_s: Some(t_s),
        gravity_model_m_s2: gravity_model,
        nodal: merge(all),
    };

    // diagnostics (body axes = R₀ model axes)
    let body = |loads: &[NodalLoad]| -> Result<Wrench, LoadsError> {
        Ok(wrench_body(&fr.r0, resultant(model, loads, &cg)?))
    };
    let sim = &s.forces;
    let mut components = vec![
        ComponentCheck {
            name: "froude_krylov",
            nodal: body(&fk)?,
            simulation: sim.froude_krylov,
        },
        ComponentCheck {
            name: "hydrostatic",
            nodal: body(&hs)?,
            simulation: sim.hydrostatic,
        },
        ComponentCheck {
            name: "gravity",
            nodal: wrench_body(&fr.r0, (props.total * gravity_model, Vector3::zeros())),
            simulation: sim.gravity,
        },
    ];
    let mut hydro_nodal = [0.0; 6];
    let mut hydro_sim = [0.0; 6];
    let mut add = |c: &ComponentCheck| {
        for d in 0..6 {
            hydro_nodal[d] += c.nodal[d];
            hydro_sim[d] += c.simulation[d];
        }
    };
    add(&components[0]);
    add(&components[1]);
    if ctx.nodal.is_some() {
        let mut rad = memory.clone();
        rad.extend_from_slice(&ainf);
        let extra = [
            ComponentCheck {
                name: "diffraction",
                nodal: body(&diffraction)?,
                simulation: sim.diffraction,
            },
            ComponentCheck {
                name: "radiation",
                nodal: body(&rad)?,
                simulation: sim.radiation,
            },
        ];
        for c in extra {
            add(&c);
            components.push(c);
        }
    }
    components.push(ComponentCheck {
        name: "hydrodynamic",
        nodal: hydro_nodal,
        simulation: hydro_sim,
    });
    let a_e = fr.q * motion.acceleration_model_m_s2;
    let al_b = fr.r0 * motion.angular_acceleration_model_rad_s2;
    let diag = EventDiagnostics {
        index,
        time_s: t_s,
        wetted_points: wet,
        components,
        acceleration: [a_e.x, a_e.y, a_e.z, al_b.x, al_b.y, al_b.z],
        simulation_acceleration: [
            s.acceleration[0],
            s.acceleration[1],
            s.acceleration[2],
            s.omega_dot_body[0],
            s.omega_dot_body[1],
            s.omega_dot_body[2],
        ],
        radiation_window_s: window,
    };
    Ok((case, diag))
}
