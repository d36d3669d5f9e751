//! The integrator: state, right-hand side, RK4 (module docs of [`super`]).

use std::time::Instant;

use nalgebra::{Complex, DMatrix, DVector, Matrix3, Matrix6, Point3, Vector3};

use crate::hydrostatics::FloatingPosition;
use crate::model::mass::MassProperties;
use crate::radiation::statespace::{FitParams, StateSpace, identify_matrix};
use crate::radiation::{RadiationConvolution, Retardation, Stage, Tail};
use crate::waves::WaveField;

use super::TimeDomainError;
use super::frames::{euler_rate_matrix, rotation};
use super::hydro::{C64, LinearHydro};
use super::output::{ForceSample, RunStats, Sample, TimeSeries};
use super::surface::{
    HeadMethod, IntegrationSurface, PressureIntegrator, Wrench, taylor_grid_nodes,
};

/// The rigid ship: mass, inertia and resting CG.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ship {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Inertia tensor about the CG (kg·m², body axes).
    pub inertia_cg_body: Matrix3<f64>,
    /// CG in the balanced position (m, earth frame).
    pub cg_rest_earth: Point3<f64>,
}

impl Ship {
    /// From mass properties (model frame) and the balanced position: the body axes are
    /// the model axes turned by the balance heel and trim, `I_body = R I_model Rᵀ`.
    pub fn from_mass(mass: &MassProperties, pose: &FloatingPosition) -> Self {
        let r = pose.rotation();
        Self {
            mass_kg: mass.total,
            inertia_cg_body: r.matrix() * mass.inertia_cg_model * r.matrix().transpose(),
            cg_rest_earth: pose.to_earth(&mass.cg_model),
        }
    }

    /// The 6×6 rigid-body mass matrix about the CG (kg, kg·m²).
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        for d in 0..3 {
            m[(d, d)] = self.mass_kg;
        }
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.inertia_cg_body);
        m
    }
}

/// How the radiation memory `μ(t) = ∫ K(t − τ) ν(τ) dτ` is computed.
#[derive(Debug, Clone, PartialEq)]
pub enum RadiationMethod {
    /// Convolution of Ogilvie's K(t) (power-law tail) with the velocity history.
    Convolution {
        /// Memory length T_K (s), ≥ Δt; 30–60 s for a ship.
        memory_s: f64,
    },
    /// State-space models identified per coupling (Perez and Fossen), their states
    /// integrated with the motions.
    StateSpace(FitParams),
}

/// How the Froude–Krylov and hydrostatic forces are computed (`simulation.froude_krylov`
/// of a run: `linear`, `nonlinear`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum FroudeKrylov {
    /// Linear: buoyancy at rest − C ξ, and `LinearHydro::froude_krylov` at the ship's
    /// position.
    Linear,
    /// Incident pressure on the instantaneous wetted integration surface.
    Nonlinear,
}

impl FroudeKrylov {
    /// `linear` or `nonlinear`.
    pub fn name(self) -> &'static str {
        match self {
            FroudeKrylov::Linear => "linear",
            FroudeKrylov::Nonlinear => "nonlinear",
        }
    }

    /// The other mode.
    pub fn other(self) -> FroudeKrylov {
        match self {
            FroudeKrylov::Linear => FroudeKrylov::Nonlinear,
            FroudeKrylov::Nonlinear => FroudeKrylov::Linear,
        }
    }
}

/// Treatment of a horizontal mode (surge, sway, yaw).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constraint {
    /// Free.
    Free,
    /// A soft spring to the mean position: force `−k x − c ẋ` (earth axes; N/m and N·s/m,
    /// or N·m/rad and N·m·s/rad for yaw).
    Spring {
        /// Stiffness k.
        stiffness: f64,
        /// Damping c.
        damping: f64,
    },
    /// The motion is imposed as the frequency-domain response `Re Σ c_j RAO(ω_j) e^{−iω_j t}`
    /// (times the ramp) by a Lagrange multiplier on the acceleration, with a Baumgarte
    /// correction `a = a_p + 2ζω_c (v_p − v) + ω_c² (x_p − x)`, ω_c = 1 rad/s, ζ = 1, so
    /// that the integrated motion does not drift from the prescribed one.
    Prescribed,
}

/// Parameters of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationParams {
    /// Time step Δt (s), > 0. Default 0.05.
    pub dt_s: f64,
    /// Duration (s), ≥ 0. Default 200.
    pub duration_s: f64,
    /// Radiation memory. Default convolution with 40 s.
    pub radiation: RadiationMethod,
    /// Froude–Krylov and hydrostatics. Default nonlinear.
    pub froude_krylov: FroudeKrylov,
    /// Head evaluation at the moving points. Default Taylor of order 3 on a 1.5 m grid with
    /// a 10 m margin.
    pub head_method: HeadMethod,
    /// Surge, sway and yaw treatment. Default free.
    pub horizontal: [Constraint; 3],
    /// Linear roll damping (N·m·s/rad), ≥ 0, on the body roll rate. Default 0.
    pub roll_damping_linear: f64,
    /// Quadratic roll damping (N·m·s²/rad²), ≥ 0: moment `−b₂ |p| p`. Default 0.
    pub roll_damping_quadratic: f64,
    /// Nonlinear mode: first find the still-water equilibrium of the integration surface
    /// itself (Newton on heave, roll, pitch with C as the Jacobian), so that a ship
    /// balanced with the exactly clipped hull starts at rest on its Gauss points. Default
    /// true.
    pub equilibrium: bool,
    /// Initial displacement from the start position (m, rad; Euler angles). Default 0.
    pub initial_motion: [f64; 6],
    /// Initial velocity (m/s; Euler rates rad/s). Default 0.
    pub initial_velocity: [f64; 6],
    /// Points higher than this above the calm water at rest are dropped (never wet), m.
    /// Default +∞ (keep all).
    pub dry_above_m: f64,
    /// Call the progress callback every this many steps (≥ 1). Default 20.
    pub progress_every: usize,
    /// Stops the run between steps ([`TimeDomainError::Cancelled`]) once set.
    pub cancel: crate::cancel::CancelFlag,
}

impl Default for SimulationParams {
    fn default() -> Self {
        Self {
            dt_s: 0.05,
            duration_s: 200.0,
            radiation: RadiationMethod::Convolution { memory_s: 40.0 },
            froude_krylov: FroudeKrylov::Nonlinear,
            head_method: HeadMethod::Taylor {
                order: 3,
                spacing_m: 1.5,
                margin_m: 10.0,
            },
            horizontal: [Constraint::Free; 3],
            roll_damping_linear: 0.0,
            roll_damping_quadratic: 0.0,
            equilibrium: true,
            initial_motion: [0.0; 6],
            initial_velocity: [0.0; 6],
            dry_above_m: f64::INFINITY,
            progress_every: 20,
            cancel: crate::cancel::CancelFlag::default(),
        }
    }
}

/// What one run of [`simulate`] holds in memory and how much wave arithmetic it does,
/// estimated before it starts ([`estimate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEstimate {
    /// Time steps (duration over Δt).
    pub steps: f64,
    /// Wave components.
    pub components: usize,
    /// Integration points (0 in the linear mode).
    pub points: usize,
    /// Nodes of the Taylor grid (0 for the exact head or the linear mode).
    pub grid_nodes: usize,
    /// Bytes of the stored samples: one [`Sample`] per step.
    pub samples_bytes: f64,
    /// Bytes of the wave grid: a complex spatial factor (16 bytes) per node and
    /// component.
    pub grid_bytes: f64,
    /// Wave-component terms evaluated over the run (multiply-adds of a component at a
    /// point or node): per step the excitation's 4 Runge–Kutta stages × components and,
    /// nonlinear, the heads: exact 4 × points × components; Taylor of order N, 2 new
    /// time levels × nodes × components × (N + 1), plus 4 × points × (N + 1).
    pub component_terms: f64,
}

impl RunEstimate {
    /// The memory the run needs (bytes): the samples and the grid, saturating.
    pub fn bytes(&self) -> u64 {
        let b = self.samples_bytes + self.grid_bytes;
        if b >= u64::MAX as f64 {
            u64::MAX
        } else {
            b as u64
        }
    }
}

/// The cost of a run of [`simulate`] with `params` under `components` wave components
/// (all at `heading_rad` when `long_crested`), on `surface` (nonlinear mode) with the CG
/// at rest at `cg_rest_earth` (m, earth frame). Counts in f64 so that no setting
/// overflows them.
pub fn estimate(
    components: usize,
    long_crested: bool,
    heading_rad: f64,
    surface: Option<&IntegrationSurface>,
    cg_rest_earth: &Point3<f64>,
    params: &SimulationParams,
) -> RunEstimate {
    let steps = (params.duration_s / params.dt_s).round();
    let steps = if steps.is_finite() {
        steps.max(0.0)
    } else {
        f64::MAX
    };
    let nc = components as f64;
    let nonlinear = params.froude_krylov == FroudeKrylov::Nonlinear;
    let points = surface.filter(|_| nonlinear).map_or(0, |s| s.len());
    let method = match params.head_method {
        HeadMethod::Taylor { .. } if !long_crested || components == 0 => HeadMethod::Exact,
        m => m,
    };
    let grid_nodes = surface.filter(|_| nonlinear).map_or(0, |s| {
        taylor_grid_nodes(s, cg_rest_earth, heading_rad, method)
    });
    let (g, p) = (grid_nodes as f64, points as f64);
    let heads = match method {
        _ if !nonlinear => 0.0,
        HeadMethod::Exact => 4.0 * p * nc,
        HeadMethod::Taylor { order, .. } => {
            let n1 = order as f64 + 1.0;
            2.0 * g * nc * n1 + 4.0 * p * n1
        }
    };
    RunEstimate {
        steps,
        components,
        points,
        grid_nodes,
        samples_bytes: (steps + 1.0) * std::mem::size_of::<Sample>() as f64,
        // re and im, components padded to a multiple of 4
        grid_bytes: 16.0 * g * (components.div_ceil(4) * 4) as f64,
        component_terms: steps * (4.0 * nc + heads),
    }
}

/// Progress of a run, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time (s).
    pub t_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Wall-clock time so far (s).
    pub wall_s: f64,
}

struct Radiation {
    conv: Option<RadiationConvolution>,
    /// At forward speed: the memory of the displacement (the U² part) and the
    /// instantaneous speed terms `B∞(U)` (on ν) and `Z∞` (on ξ).
    speed: Option<SpeedMemory>,
    /// (force mode i, motion mode j, model, first state)
    ss: Vec<(usize, usize, StateSpace, usize)>,
    ss_states: usize,
}

struct Excitation {
    /// per component: c_j = a_j e^{iφ_j}, ω_j, (kx, ky), X_diff, X_FK, RAO
    c: Vec<C64>,
    omega: Vec<f64>,
    kx: Vec<f64>,
    ky: Vec<f64>,
    diff: Vec<[C64; 6]>,
    fk: Vec<[C64; 6]>,
    rao: Vec<[C64; 6]>,
}

/// The speed terms of the radiation force in the time domain
/// ([`crate::timedomain::hydro::SpeedRadiation`]).
struct SpeedMemory {
    damping_inf: Matrix6<f64>,
    displacement_inf: Matrix6<f64>,
    displacement: RadiationConvolution,
}

/// The displacement the speed terms act on: the CG's `(p, Θ)` (m, rad).
fn displacement_of(y: &[f64]) -> [f64; 6] {
    [y[0], y[1], y[2], y[3], y[4], y[5]]
}

impl Excitation {
    /// Re Σ X_j c_j r e^{i(k·p − ω t)} for the table picked by `which`.
    fn force(&self, which: &[[C64; 6]], t: f64, ramp: f64, p: &Vector3<f64>) -> Wrench {
        let mut out = [0.0; 6];
        for j in 0..self.c.len() {
            let ph = self.c[j]
                * Complex::from_polar(
                    ramp,
                    self.kx[j] * p.x + self.ky[j] * p.y - self.omega[j] * t,
                );
            for d in 0..6 {
                out[d] += (which[j][d] * ph).re;
            }
        }
        out
    }

    /// Prescribed motion, velocity and acceleration of mode `d` (earth-fixed phase).
    fn prescribed(&self, d: usize, t: f64, ramp: f64) -> (f64, f64, f64) {
        let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
        for j in 0..self.c.len() {
            let w = self.omega[j];
            let z = self.rao[j][d] * self.c[j] * Complex::from_polar(ramp, -w * t);
            x += z.re;
            v += (z * Complex::new(0.0, -w)).re;
            a += (z * (-w * w)).re;
        }
        (x, v, a)
    }
}

struct Rhs<'a> {
    ship: &'a Ship,
    hydro: &'a LinearHydro,
    params: &'a SimulationParams,
    field: &'a WaveField,
    exc: Excitation,
    rad: Radiation,
    pressure: Option<PressureIntegrator>,
    g: f64,
    evaluations: usize,
}

const NS: usize = 12;

fn v3(y: &[f64], o: usize) -> Vector3<f64> {
    Vector3::new(y[o], y[o + 1], y[o + 2])
}

fn add(a: &mut Wrench, b: &Wrench) {
    for d in 0..6 {
        a[d] += b[d];
    }
}

fn to_body(r: &Matrix3<f64>, w: &Wrench) -> Wrench {
    let f = r.transpose() * v3(w, 0);
    let m = r.transpose() * v3(w, 3);
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

impl Rhs<'_> {
    /// dy/dt at time t, stage, with the reference displacement for Taylor sums; fills
    /// `sample` when given.
    fn eval(
        &mut self,
        t: f64,
        stage: Stage,
        y: &[f64],
        reference: &Vector3<f64>,
        dy: &mut [f64],
        sample: Option<&mut Sample>,
    ) {
        self.evaluations += 1;
        let ship = self.ship;
        let m = ship.mass_kg;
        let p = v3(y, 0);
        let th = v3(y, 3);
        let u = v3(y, 6);
        let w_b = v3(y, 9);
        let rot = rotation(&th);
        let r = *rot.matrix();
        let w_e = r * w_b;
        let nu = [u.x, u.y, u.z, w_e.x, w_e.y, w_e.z];
        let ramp = self.field.ramp_factor(t);

        // radiation memory μ (earth)
        let mut mu = [0.0; 6];
        if let Some(c) = &self.rad.conv {
            c.force(stage, &nu, &mut mu);
        }
        if let Some(sp) = &self.rad.speed {
            // −μ gains −B∞(U) ν + Z∞ ξ + ∫z ξ
            let xi = displacement_of(y);
            let mut mx = [0.0; 6];
            sp.displacement.force(stage, &xi, &mut mx);
            for i in 0..6 {
                let mut acc = -mx[i];
                for j in 0..6 {
                    acc += sp.damping_inf[(i, j)] * nu[j] - sp.displacement_inf[(i, j)] * xi[j];
                }
                mu[i] += acc;
            }
        }
        for (i, j, s, o) in &self.rad.ss {
            let z = &y[NS + o..NS + o + s.order()];
            let mut acc = 0.0;
            for k in 0..s.order() {
                acc += s.c[k] * z[k];
            }
            mu[*i] += acc;
            let _ = j;
        }
        let mut fs = ForceSample {
            gravity: [0.0, 0.0, -m * self.g, 0.0, 0.0, 0.0],
            diffraction: self.exc.force(&self.exc.diff, t, ramp, &p),
            ..ForceSample::default()
        };
        let mut wetted = 0;
        match self.params.froude_krylov {
            FroudeKrylov::Linear => {
                let xi = nalgebra::Vector6::new(p.x, p.y, p.z, th.x, th.y, th.z);
                let c = self.hydro.hydrostatic_stiffness * xi;
                fs.hydrostatic = [-c[0], -c[1], m * self.g - c[2], -c[3], -c[4], -c[5]];
                fs.froude_krylov = self.exc.force(&self.exc.fk, t, ramp, &p);
            }
            FroudeKrylov::Nonlinear => {
                let pi = self
                    .pressure
                    .as_mut()
                    .expect("surface in the nonlinear mode");
                let cg = ship.cg_rest_earth + p;
                let pf = pi.forces(t, &cg, &rot, reference);
                fs.hydrostatic = pf.hydrostatic;
                fs.froude_krylov = pf.froude_krylov;
                wetted = pf.wetted;
            }
        }
        // viscous roll damping on the body roll rate, moment in body axes → earth
        let pr = w_b.x;
        let mx = -self.params.roll_damping_linear * pr
            - self.params.roll_damping_quadratic * pr.abs() * pr;
        let mv = r * Vector3::new(mx, 0.0, 0.0);
        fs.viscous = [0.0, 0.0, 0.0, mv.x, mv.y, mv.z];
        // springs and prescribed modes
        let modes = [0usize, 1, 5];
        let pos = [p.x, p.y, th.z];
        let vel = [u.x, u.y, w_e.z];
        let mut prescribed = Vec::new();
        for (k, c) in self.params.horizontal.iter().enumerate() {
            match *c {
                Constraint::Free => {}
                Constraint::Spring { stiffness, damping } => {
                    fs.constraint[modes[k]] -= stiffness * pos[k] + damping * vel[k];
                }
                Constraint::Prescribed => {
                    let (xp, vp, ap) = self.exc.prescribed(modes[k], t, ramp);
                    let a = ap + 2.0 * (vp - vel[k]) + (xp - pos[k]);
                    prescribed.push((modes[k], a));
                }
            }
        }
        let mut rhs = [0.0; 6];
        for w in [
            &fs.gravity,
            &fs.diffraction,
            &fs.hydrostatic,
            &fs.froude_krylov,
            &fs.viscous,
            &fs.constraint,
        ] {
            add(&mut rhs, w);
        }
        for d in 0..6 {
            rhs[d] -= mu[d];
        }
        let ib = ship.inertia_cg_body;
        let gyro = r * w_b.cross(&(ib * w_b));
        for d in 0..3 {
            rhs[3 + d] -= gyro[d];
        }
        // L [u̇; ω̇_b] = rhs (+ E λ)
        let a = &self.hydro.added_mass_inf;
        let nc = prescribed.len();
        let n = 6 + nc;
        let mut l = DMatrix::<f64>::zeros(n, n);
        let a11 = a.fixed_view::<3, 3>(0, 0);
        let a12 = a.fixed_view::<3, 3>(0, 3) * r;
        let a21 = a.fixed_view::<3, 3>(3, 0);
        let a22 = r * ib + a.fixed_view::<3, 3>(3, 3) * r;
        for i in 0..3 {
            for j in 0..3 {
                l[(i, j)] = a11[(i, j)] + if i == j { m } else { 0.0 };
                l[(i, 3 + j)] = a12[(i, j)];
                l[(3 + i, j)] = a21[(i, j)];
                l[(3 + i, 3 + j)] = a22[(i, j)];
            }
        }
        let mut b = DVector::<f64>::zeros(n);
        for d in 0..6 {
            b[d] = rhs[d];
        }
        for (c, &(mode, acc)) in prescribed.iter().enumerate() {
            l[(mode, 6 + c)] = -1.0;
            if mode < 3 {
                l[(6 + c, mode)] = 1.0;
            } else {
                for j in 0..3 {
                    l[(6 + c, 3 + j)] = r[(mode - 3, j)];
                }
            }
            b[6 + c] = acc;
        }
        let x = l.lu().solve(&b).expect("(M + A∞) is positive definite");
        let ud = Vector3::new(x[0], x[1], x[2]);
        let wd = Vector3::new(x[3], x[4], x[5]);
        let tm = euler_rate_matrix(&th);
        let thd = tm * w_b;
        for d in 0..3 {
            dy[d] = u[d];
            dy[3 + d] = thd[d];
            dy[6 + d] = ud[d];
            dy[9 + d] = wd[d];
        }
        for (_, j, s, o) in &self.rad.ss {
            let z = &y[NS + o..NS + o + s.order()];
            let zd = &s.a * DVector::from_column_slice(z);
            for k in 0..s.order() {
                dy[NS + o + k] = zd[k] + s.b[k] * nu[*j];
            }
        }
        if let Some(sample) = sample {
            for (c, &(mode, _)) in prescribed.iter().enumerate() {
                fs.constraint[mode] += x[6 + c];
            }
            let wde = r * wd;
            let nud = [ud.x, ud.y, ud.z, wde.x, wde.y, wde.z];
            let anu = a * nalgebra::Vector6::from_column_slice(&nud);
            for d in 0..6 {
                fs.radiation[d] = -anu[d] - mu[d];
            }
            let mut total = [0.0; 6];
            for w in [
                &fs.gravity,
                &fs.diffraction,
                &fs.hydrostatic,
                &fs.froude_krylov,
                &fs.viscous,
                &fs.constraint,
                &fs.radiation,
            ] {
                add(&mut total, w);
            }
            fs.total = total;
            let h = 1e-6;
            let tdot = (euler_rate_matrix(&(th + h * thd)) - euler_rate_matrix(&(th - h * thd)))
                / (2.0 * h);
            let thdd = tdot * w_b + tm * wd;
            let body = |w: &Wrench| to_body(&r, w);
            *sample = Sample {
                t_s: t,
                motion: [p.x, p.y, p.z, th.x, th.y, th.z],
                velocity: [u.x, u.y, u.z, thd.x, thd.y, thd.z],
                acceleration: [ud.x, ud.y, ud.z, thdd.x, thdd.y, thdd.z],
                omega_body: [w_b.x, w_b.y, w_b.z],
                omega_dot_body: [wd.x, wd.y, wd.z],
                forces: ForceSample {
                    diffraction: body(&fs.diffraction),
                    froude_krylov: body(&fs.froude_krylov),
                    hydrostatic: body(&fs.hydrostatic),
                    radiation: body(&fs.radiation),
                    gravity: body(&fs.gravity),
                    viscous: body(&fs.viscous),
                    constraint: body(&fs.constraint),
                    total: body(&fs.total),
                },
                wetted_points: wetted,
                eta_cg_m: self.field.elevation(
                    &[nalgebra::Point2::new(
                        ship.cg_rest_earth.x + p.x,
                        ship.cg_rest_earth.y + p.y,
                    )],
                    t,
                )[0],
            };
        }
    }
}

fn check(what: &'static str, value: f64, ok: bool) -> Result<(), TimeDomainError> {
    if ok {
        Ok(())
    } else {
        Err(TimeDomainError::BadParameter { what, value })
    }
}

/// Still-water wrench (earth, about the CG) of pressure `max(−ρgz, 0)` plus gravity.
fn still_water(
    ship: &Ship,
    s: &IntegrationSurface,
    rho_g: f64,
    g: f64,
    dz: f64,
    th: &Vector3<f64>,
) -> [f64; 3] {
    let r = rotation(th);
    // [heave force, roll moment, pitch moment]
    let mut f = [-ship.mass_kg * g, 0.0, 0.0];
    for i in 0..s.len() {
        let rr = r * s.points_body[i];
        let z = ship.cg_rest_earth.z + dz + rr.z;
        if z >= 0.0 {
            continue;
        }
        let fo = -(r * s.normals_body[i]) * (-rho_g * z) * s.weights_m2[i];
        let mo = rr.cross(&fo);
        f[0] += fo.z;
        f[1] += mo.x;
        f[2] += mo.y;
    }
    f
}

/// Largest translation (m) and Euler angle (rad) a run may reach before it counts as
/// diverged: far past anything physical, so that only a blow-up trips them.
const DIVERGED_TRANSLATION_M: f64 = 1e6;
const DIVERGED_ANGLE_RAD: f64 = 20.0 * std::f64::consts::PI;

/// Why the state `y` (motions first) is no longer a motion: a value that is not finite,
/// or a translation or angle past [`DIVERGED_TRANSLATION_M`] / [`DIVERGED_ANGLE_RAD`].
fn diverged(y: &[f64]) -> Option<String> {
    const NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    if let Some(i) = y.iter().position(|x| !x.is_finite()) {
        return Some(match NAMES.get(i) {
            Some(name) => format!("{name} = {}", y[i]),
            None => format!("state {i} (a velocity or a radiation state) = {}", y[i]),
        });
    }
    (0..6).find_map(|d| {
        let (limit, unit) = if d < 3 {
            (DIVERGED_TRANSLATION_M, "m")
        } else {
            (DIVERGED_ANGLE_RAD, "rad")
        };
        (y[d].abs() > limit).then(|| format!("{} = {:.3e} {unit}", NAMES[d], y[d]))
    })
}

/// Checks that `m` (the rigid-body mass matrix plus A∞, at rest) can be solved for the
/// accelerations: the symmetric part positive definite, its smallest eigenvalue above
/// 1e-10 of the largest.
pub fn check_mass_matrix(m: &Matrix6<f64>) -> Result<(), TimeDomainError> {
    const NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    if m.iter().any(|x| !x.is_finite()) {
        return Err(TimeDomainError::MassMatrix {
            what: "not finite",
            eigenvalue: f64::NAN,
            largest: f64::NAN,
            dofs: "every dof".into(),
        });
    }
    let sym = (m + m.transpose()) * 0.5;
    let eig = sym.symmetric_eigen();
    let (k, low) =
        eig.eigenvalues
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |a, (i, v)| if v < a.1 { (i, v) } else { a },
            );
    let largest = eig.eigenvalues.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if low > 1e-10 * largest {
        return Ok(());
    }
    let v = eig.eigenvectors.column(k);
    let peak = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let dofs: Vec<&str> = (0..6)
        .filter(|&i| v[i].abs() >= 0.1 * peak)
        .map(|i| NAMES[i])
        .collect();
    Err(TimeDomainError::MassMatrix {
        what: if low < -1e-10 * largest {
            "indefinite"
        } else {
            "singular"
        },
        eigenvalue: low,
        largest,
        dofs: dofs.join(", "),
    })
}

/// Runs the time-domain simulation of `ship` in `field` (module docs of [`super`]).
/// `surface` is needed in the nonlinear mode. `progress` is called every
/// `params.progress_every` steps.
pub fn simulate(
    ship: &Ship,
    hydro: &LinearHydro,
    field: &WaveField,
    surface: Option<&IntegrationSurface>,
    params: &SimulationParams,
    progress: &mut dyn FnMut(&Progress),
) -> Result<TimeSeries, TimeDomainError> {
    hydro.validate()?;
    check(
        "time step (s)",
        params.dt_s,
        params.dt_s.is_finite() && params.dt_s > 0.0,
    )?;
    check(
        "duration (s)",
        params.duration_s,
        params.duration_s.is_finite() && params.duration_s >= 0.0,
    )?;
    check("mass (kg)", ship.mass_kg, ship.mass_kg > 0.0)?;
    // every step is stored: more than 1e8 would not fit in memory (and a Δt of 1e-300
    // would wrap the count)
    check(
        "duration over time step (at most 1e8 steps)",
        params.duration_s / params.dt_s,
        params.duration_s / params.dt_s <= 1e8,
    )?;
    check(
        "roll damping",
        params
            .roll_damping_linear
            .min(params.roll_damping_quadratic),
        params.roll_damping_linear >= 0.0 && params.roll_damping_quadratic >= 0.0,
    )?;
    // refuse before allocating what the machine does not have
    let comps = field.components();
    let heading = comps.first().map_or(0.0, |c| c.heading_rad);
    let long_crested = comps
        .iter()
        .all(|c| (c.heading_rad - heading).abs() < 1e-12);
    let cost = estimate(
        comps.len(),
        long_crested,
        heading,
        surface,
        &ship.cg_rest_earth,
        params,
    );
    if let Some(available) = crate::bem::cpu::available_memory_bytes()
        && cost.bytes() > available
    {
        return Err(TimeDomainError::NotEnoughMemory {
            steps: cost.steps as usize,
            components: cost.components,
            grid_nodes: cost.grid_nodes,
            needed_bytes: cost.bytes(),
            available_bytes: available,
        });
    }
    let u = hydro.speed_m_s();
    if field.frame_speed_m_s() != u {
        return Err(TimeDomainError::BadParameter {
            what: "wave field's frame speed (m/s): the waves must be seen from the ship's mean position moving at the database's speed (WaveField::seen_moving_at)",
            value: field.frame_speed_m_s(),
        });
    }
    if u > 0.0 && matches!(params.radiation, RadiationMethod::StateSpace(_)) {
        return Err(TimeDomainError::BadHydro {
            what: "the state-space radiation models are zero-speed only: use the convolution at forward speed",
        });
    }
    let water = field.water();
    let g = water.g_m_s2;
    let rho_g = water.rho_kg_m3 * g;
    let dt = params.dt_s;
    let steps = (params.duration_s / dt).round() as usize;

    // excitation per wave component
    let mass6 = ship.mass_matrix();
    check_mass_matrix(&(mass6 + hydro.added_mass_inf))?;
    let mut exc = Excitation {
        c: Vec::new(),
        omega: Vec::new(),
        kx: Vec::new(),
        ky: Vec::new(),
        diff: Vec::new(),
        fk: Vec::new(),
        rao: Vec::new(),
    };
    let need_rao = params.horizontal.contains(&Constraint::Prescribed);
    if let Some(c) = field
        .components()
        .iter()
        .find(|c| !crate::waves::heading::heading_covered(c.heading_rad, &hydro.heading_rad))
    {
        return Err(TimeDomainError::HeadingOutsideDatabase {
            heading_deg: c.heading_rad.to_degrees(),
            headings_deg: hydro.heading_rad.iter().map(|b| b.to_degrees()).collect(),
        });
    }
    for (j, c) in field.components().iter().enumerate() {
        let k = field.wavenumbers()[j];
        exc.c.push(Complex::from_polar(c.amplitude_m, c.phase_rad));
        // the phase turns at the encounter frequency in the ship's moving frame
        exc.omega.push(field.phase_omegas()[j]);
        exc.kx.push(k * c.heading_rad.cos());
        exc.ky.push(k * c.heading_rad.sin());
        let at = |t: &[Vec<[C64; 6]>]| hydro.excitation_at(t, c.omega, k, c.heading_rad);
        exc.diff.push(at(&hydro.diffraction));
        exc.fk.push(at(&hydro.froude_krylov));
        let rao = if need_rao {
            hydro
                .rao(&mass6, c.omega, k, c.heading_rad)
                .ok_or(TimeDomainError::BadHydro {
                    what: "singular frequency-domain matrix",
                })?
        } else {
            [Complex::new(0.0, 0.0); 6]
        };
        exc.rao.push(rao);
    }

    // initial state
    let mut y = vec![0.0; NS];
    let mut offset = [0.0; 3];
    let pressure = match params.froude_krylov {
        FroudeKrylov::Linear => None,
        FroudeKrylov::Nonlinear => {
            let s = surface.ok_or(TimeDomainError::NoSurface)?;
            let s = s.below(ship.cg_rest_earth.z, params.dry_above_m);
            if params.equilibrium {
                let c = hydro.hydrostatic_stiffness;
                let csub = nalgebra::Matrix3::from_fn(|i, j| c[(2 + i, 2 + j)]);
                let inv = csub.try_inverse().ok_or(TimeDomainError::BadHydro {
                    what: "hydrostatic stiffness (heave, roll, pitch) singular",
                })?;
                let mut q = Vector3::zeros();
                for _ in 0..40 {
                    let th = Vector3::new(q.y, q.z, 0.0);
                    let f = still_water(ship, &s, rho_g, g, q.x, &th);
                    let res = Vector3::new(f[0], f[1], f[2]);
                    let dq = inv * res;
                    q += dq;
                    if dq.x.abs() < 1e-13 && dq.y.abs() < 1e-14 && dq.z.abs() < 1e-14 {
                        break;
                    }
                }
                offset = [q.x, q.y, q.z];
                y[2] = q.x;
                y[3] = q.y;
                y[4] = q.z;
            }
            Some(PressureIntegrator::new(
                s,
                field.clone(),
                &ship.cg_rest_earth,
                params.head_method,
            )?)
        }
    };
    for d in 0..6 {
        y[d] += params.initial_motion[d];
    }
    y[6..9].copy_from_slice(&params.initial_velocity[..3]);
    let th0 = v3(&y, 3);
    let w0 = euler_rate_matrix(&th0)
        .try_inverse()
        .ok_or(TimeDomainError::BadParameter {
            what: "initial pitch (rad)",
            value: th0.y,
        })?
        * Vector3::new(
            params.initial_velocity[3],
            params.initial_velocity[4],
            params.initial_velocity[5],
        );
    y[9] = w0.x;
    y[10] = w0.y;
    y[11] = w0.z;
    let nu_of = |y: &[f64]| -> [f64; 6] {
        let we = rotation(&v3(y, 3)) * v3(y, 9);
        [y[6], y[7], y[8], we.x, we.y, we.z]
    };

    // radiation
    let mut rad = Radiation {
        conv: None,
        speed: None,
        ss: Vec::new(),
        ss_states: 0,
    };
    // the damping of the velocity memory: at speed the zero-speed B₀ (the U¹ part's
    // memory is added below from its imaginary part)
    let memory_damping = hydro
        .speed
        .as_ref()
        .map_or(&hydro.damping, |s| &s.damping_u0);
    let zero = |i: usize, j: usize| memory_damping.iter().all(|b| b[(i, j)] == 0.0);
    let mut tail_exponents = None;
    let mut convolution_couplings = Vec::new();
    // the couplings whose memory is a convolution, and its length
    let (convolved, memory_s) = match &params.radiation {
        RadiationMethod::Convolution { memory_s } => {
            let all = (0..36)
                .map(|k| (k / 6, k % 6))
                .filter(|&(i, j)| !zero(i, j))
                .collect();
            (all, *memory_s)
        }
        RadiationMethod::StateSpace(fp) => {
            let am: Vec<DMatrix<f64>> = hydro
                .added_mass
                .iter()
                .map(|m| DMatrix::from_fn(6, 6, |i, j| m[(i, j)]))
                .collect();
            let bm: Vec<DMatrix<f64>> = hydro
                .damping
                .iter()
                .map(|m| DMatrix::from_fn(6, 6, |i, j| m[(i, j)]))
                .collect();
            let ainf = DMatrix::from_fn(6, 6, |i, j| hydro.added_mass_inf[(i, j)]);
            // a coupling whose fit misses the targets keeps the convolution (reported in
            // RunStats::convolution_couplings) rather than stopping the run
            let mut fallback = Vec::new();
            for cf in identify_matrix(&hydro.radiation_omega_rad_s, &am, &bm, &ainf, fp) {
                match cf.fit {
                    None => {}
                    Some(Ok(fit)) => {
                        let n = fit.model.order();
                        rad.ss.push((cf.i, cf.j, fit.model, rad.ss_states));
                        rad.ss_states += n;
                    }
                    Some(Err(crate::radiation::RadiationError::NoFit { .. })) => {
                        fallback.push((cf.i, cf.j));
                    }
                    Some(Err(e)) => return Err(e.into()),
                }
            }
            convolution_couplings = fallback.clone();
            (fallback, fp.impulse_horizon_s.max(dt))
        }
    };
    let convolution = matches!(params.radiation, RadiationMethod::Convolution { .. });
    if convolution || !convolved.is_empty() {
        // every coupling B_ij with the damping tail of its motion mode j (anchored on
        // its last value, or none): the rule the nodal memory of the load cases can
        // follow too (a nodal force belongs to no force mode), so that summed over the
        // nodes it is this memory. Before, each coupling kept its own tail only when
        // its last three values were positive, which the nodal memory could not know:
        // the coarse barge's heave memory was 37 % off the nodal one's
        let tails = hydro.tail_exponents();
        tail_exponents = Some(tails);
        let mut kernels: Vec<Option<Retardation>> = vec![None; 36];
        for &(i, j) in &convolved {
            let b: Vec<f64> = memory_damping.iter().map(|m| m[(i, j)]).collect();
            kernels[i * 6 + j] = Some(Retardation::from_damping(
                &hydro.radiation_omega_rad_s,
                &b,
                0.0,
                tails[j].map_or(Tail::Truncate, Tail::anchored),
            )?);
        }
        let mut speed_kernels: Vec<Option<Retardation>> = vec![None; 36];
        if let Some(sp) = &hydro.speed {
            for (k, kernel) in speed_kernels.iter_mut().enumerate() {
                let v: Vec<f64> = sp
                    .velocity_memory_im
                    .iter()
                    .map(|m| m[(k / 6, k % 6)])
                    .collect();
                if v.iter().any(|&x| x != 0.0) {
                    *kernel = Some(Retardation::from_imaginary_part(
                        &hydro.radiation_omega_rad_s,
                        &v,
                    )?);
                }
            }
        }
        let eval = |list: &[Option<Retardation>], k: usize, t: f64| {
            list[k].as_ref().map_or(0.0, |r| r.eval(t))
        };
        rad.conv = Some(RadiationConvolution::new(
            6,
            dt,
            memory_s,
            &nu_of(&y),
            |i, j, t| eval(&kernels, i * 6 + j, t) + eval(&speed_kernels, i * 6 + j, t),
        )?);
    }
    if let Some(sp) = &hydro.speed {
        // the U² part's memory of the displacement, from its imaginary part
        let mut kernels: Vec<Option<Retardation>> = vec![None; 36];
        for (k, kernel) in kernels.iter_mut().enumerate() {
            let v: Vec<f64> = sp
                .displacement_memory_im
                .iter()
                .map(|m| m[(k / 6, k % 6)])
                .collect();
            if v.iter().any(|&x| x != 0.0) {
                *kernel = Some(Retardation::from_imaginary_part(
                    &hydro.radiation_omega_rad_s,
                    &v,
                )?);
            }
        }
        rad.speed = Some(SpeedMemory {
            damping_inf: sp.damping_inf,
            displacement_inf: sp.displacement_inf,
            displacement: RadiationConvolution::new(
                6,
                dt,
                memory_s,
                &displacement_of(&y),
                |i, j, t| kernels[i * 6 + j].as_ref().map_or(0.0, |k| k.eval(t)),
            )?,
        });
    }
    y.resize(NS + rad.ss_states, 0.0);

    let mut rhs = Rhs {
        ship,
        hydro,
        params,
        field,
        exc,
        rad,
        pressure,
        g,
        evaluations: 0,
    };
    let n = y.len();
    let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut tmp = vec![0.0; n];
    let mut samples = Vec::with_capacity(steps + 1);
    let start = Instant::now();
    let half = 0.5 * dt;
    let every = params.progress_every.max(1);
    for step in 0..=steps {
        if params.cancel.is_cancelled() {
            return Err(TimeDomainError::Cancelled);
        }
        let t = (2 * step) as f64 * half;
        let reference = v3(&y, 0);
        let mut sample = Sample::default();
        rhs.eval(t, Stage::Start, &y, &reference, &mut k1, Some(&mut sample));
        samples.push(sample);
        if step == steps {
            break;
        }
        let th = (2 * step + 1) as f64 * half;
        let te = (2 * step + 2) as f64 * half;
        for i in 0..n {
            tmp[i] = y[i] + half * k1[i];
        }
        rhs.eval(th, Stage::Half, &tmp, &reference, &mut k2, None);
        for i in 0..n {
            tmp[i] = y[i] + half * k2[i];
        }
        rhs.eval(th, Stage::Half, &tmp, &reference, &mut k3, None);
        for i in 0..n {
            tmp[i] = y[i] + dt * k3[i];
        }
        rhs.eval(te, Stage::End, &tmp, &reference, &mut k4, None);
        for i in 0..n {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        if let Some(what) = diverged(&y) {
            return Err(TimeDomainError::Diverged { t_s: te, what });
        }
        if let Some(c) = &mut rhs.rad.conv {
            c.push(&nu_of(&y));
        }
        if let Some(sp) = &mut rhs.rad.speed {
            sp.displacement.push(&displacement_of(&y));
        }
        if (step + 1) % every == 0 {
            progress(&Progress {
                t_s: te,
                duration_s: params.duration_s,
                wall_s: start.elapsed().as_secs_f64(),
            });
        }
    }
    let wall = start.elapsed().as_secs_f64();
    Ok(TimeSeries {
        samples,
        stats: RunStats {
            steps,
            evaluations: rhs.evaluations,
            wall_s: wall,
            speed: if wall > 0.0 {
                params.duration_s / wall
            } else {
                f64::INFINITY
            },
            points: rhs.pressure.as_ref().map_or(0, |p| p.surface().len()),
            equilibrium_offset: offset,
            tail_exponents,
            frame_speed_m_s: field.frame_speed_m_s(),
            convolution_couplings,
        },
    })
}
