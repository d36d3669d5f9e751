//! Time-domain checks of issue 9 with coefficients from seaload's own BEM solve of the
//! fixtures (tests/timedomain.rs does the same checks with synthetic coefficients whose
//! memory functions are known in closed form):
//!
//! - linear mode, regular waves at 5 frequencies around the heave resonance halfway
//!   between the database's frequencies: the steady-state heave and pitch equal the
//!   RAO of a BEM solve at that frequency to 1 %;
//! - free decay in heave and pitch: the period equals the natural period from M, A(ω)
//!   and C to 2 %;
//! - still water: the balanced ship stays at rest (nonlinear mode on the FEM Gauss
//!   points, drift below 1e-6 m over 100 s);
//! - FEM outer shell ("struct") against the hydro mesh ("hydro") as integration
//!   surface: motions within 3 %;
//! - nonlinear against linear Froude–Krylov in a 10 m wave: the nonlinear heave force is
//!   asymmetric (crest against trough), the linear one is not;
//! - convolution against Perez–Fossen state-space radiation in an irregular head sea:
//!   the same heave and pitch within 2 % of their largest amplitude.

use std::f64::consts::PI;

use nalgebra::{Complex, Matrix6};
use seaload::bem::mesh::{BemMesh, Symmetry};
use seaload::bem::panel::Panel;
use seaload::bem::solve::{BodyDynamics, SolveOptions, solve};
use seaload::fixture::{Fixture, FrigateParams, WigleyParams, frigate, wigley};
use seaload::hull::{Hull, HullOptions, extract_hull};
use seaload::hydromesh::{HydroMesh, MeshOptions, PanelSize, build_mesh};
use seaload::hydrostatics::{BalanceOptions, BalanceResult, Surface, TriSurface, balance};
use seaload::model::mass::{MassProperties, mass_model};
use seaload::timedomain::{
    Constraint, FroudeKrylov, IntegrationSurface, LinearHydro, RadiationMethod, Ship,
    SimulationParams, TimeSeries, simulate,
};
use seaload::waves::{DiscretisationParams, Spectrum, Water, WaveField, irregular, regular};

struct Setup {
    hull: Hull,
    mass: MassProperties,
    balanced: BalanceResult,
    mesh: HydroMesh,
    ship: Ship,
    hydro: LinearHydro,
    /// The panels, options and body of the solve, to solve again at other frequencies.
    bem: BemMesh,
    options: SolveOptions,
    dynamics: BodyDynamics,
}

fn setup(f: Fixture, panels: usize, omegas: Vec<f64>, above_waterline: bool) -> Setup {
    setup_at_speed(f, panels, omegas, above_waterline, 0.0, false)
}

/// [`setup`] with the database solved at forward speed `speed_m_s` (head seas); with
/// `encounter_grid` the radiation at the waves' encounter frequencies, one solve per
/// frequency (`SolveOptions::encounter_radiation_grid`, as `seaload run` solves).
fn setup_at_speed(
    f: Fixture,
    panels: usize,
    omegas: Vec<f64>,
    above_waterline: bool,
    speed_m_s: f64,
    encounter_grid: bool,
) -> Setup {
    let hull = extract_hull(&f.model, &HullOptions::default()).unwrap();
    let masses = mass_model(&f.model).unwrap();
    let mass = masses.properties();
    let tri = TriSurface::new(&Surface::from_hull(&hull).unwrap()).unwrap();
    let balanced = balance(&tri, &mass, &BalanceOptions::default()).unwrap();
    let pose = balanced.position;
    let built = build_mesh(
        &tri,
        &pose,
        &MeshOptions {
            size: PanelSize::Panels(panels),
            above_waterline,
            // the default of `seaload hydro` for ship meshes: without it the Wigley's
            // first irregular frequency (about 1.9 rad/s) spoils B(ω) and with it the
            // retardation functions
            lid: true,
            ..MeshOptions::default()
        },
    )
    .unwrap();
    let mesh = built.mesh;
    assert!(mesh.symmetric_y);
    let panel = |p: &[u32; 4]| Panel::new(&mesh.corners(p)).unwrap();
    let lid_panel = |p: &[u32; 4]| {
        let mut c = mesh.corners(p);
        c.iter_mut().for_each(|x| x.z = 0.0);
        Panel::new(&c).unwrap()
    };
    let bem = BemMesh {
        hull: mesh.panels.iter().map(panel).collect(),
        lid: mesh.lid_panels.iter().map(lid_panel).collect(),
        symmetry: Symmetry::PortStarboard,
    };
    let mut cg = pose.to_earth(&mass.cg_model);
    cg.y = 0.0;
    let r = pose.rotation();
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(r.matrix());
    let m_earth = t * masses.rigid_body_matrix(mass.cg_model) * t.transpose();
    let arr = |m: &Matrix6<f64>| std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    let options = SolveOptions {
        rho: 1025.0,
        g: 9.81,
        rotation_center: cg,
        omegas,
        headings_deg: vec![180.0],
        speed_m_s,
        encounter_radiation_grid: encounter_grid,
        ..SolveOptions::default()
    };
    let dynamics = BodyDynamics {
        mass_matrix: arr(&m_earth),
        stiffness: balanced.hydrostatic_stiffness,
        external_damping: [[0.0; 6]; 6],
        hydrostatics: None,
    };
    let sol = solve(&bem, &options, Some(&dynamics), &|_, _| {}).unwrap();
    let c = Matrix6::from_fn(|i, j| balanced.hydrostatic_stiffness[i][j]);
    let hydro = LinearHydro::from_results(&sol.results, &c).unwrap();
    let ship = Ship::from_mass(&mass, &pose);
    Setup {
        hull,
        mass,
        balanced,
        mesh,
        ship,
        hydro,
        bem,
        options,
        dynamics,
    }
}

fn omegas(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The Wigley solved once per test binary (per `above_waterline`): 1000 hull panels
/// (about 1.9 m, λ/8 at 2.5 rad/s is 1.2 m: the highest frequencies are the least
/// resolved), lid, 25 frequencies 0.1 … 2.5 rad/s. Beyond about 2.6 rad/s neither the
/// plain nor the lidded solve of this mesh is clean (the lid leaves residual
/// irregular-frequency spikes at 2.8 and 3.1 rad/s), and bad damping there spoils the
/// retardation functions at every frequency, so the data stop at 2.5 rad/s and the
/// fitted tail continues them.
fn wigley_setup(above_waterline: bool) -> &'static Setup {
    static BELOW: std::sync::OnceLock<Setup> = std::sync::OnceLock::new();
    static ABOVE: std::sync::OnceLock<Setup> = std::sync::OnceLock::new();
    let make = || {
        let f = wigley(&WigleyParams::default()).unwrap();
        setup(f, 1000, omegas(0.1, 2.5, 25), above_waterline)
    };
    if above_waterline {
        ABOVE.get_or_init(make)
    } else {
        BELOW.get_or_init(make)
    }
}

/// Surge, sway and yaw held by their frequency-domain responses, so that the ship does
/// not drift (as the method does).
fn fixed_horizontal(mut p: SimulationParams) -> SimulationParams {
    p.horizontal = [Constraint::Prescribed; 3];
    p
}

/// Complex amplitude X of `x = Re(X e^{−iωt})` by least squares over the whole periods in
/// the last `span` seconds.
fn harmonic(
    ts: &TimeSeries,
    f: impl Fn(&seaload::timedomain::Sample) -> f64,
    omega: f64,
    span: f64,
) -> Complex<f64> {
    let t_end = ts.samples.last().unwrap().t_s;
    let period = 2.0 * PI / omega;
    let span = (span / period).floor() * period;
    let (mut scc, mut sss, mut scs, mut sxc, mut sxs) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for s in ts.samples.iter().filter(|s| s.t_s >= t_end - span) {
        let (si, co) = (omega * s.t_s).sin_cos();
        let x = f(s);
        scc += co * co;
        sss += si * si;
        scs += co * si;
        sxc += x * co;
        sxs += x * si;
    }
    let det = scc * sss - scs * scs;
    Complex::new((sxc * sss - sxs * scs) / det, (sxs * scc - sxc * scs) / det)
}

/// Regular head waves halfway between the database's frequencies (0.1 rad/s apart),
/// linear mode: the steady-state heave and pitch equal the
/// RAO of a BEM solve *at that frequency* to 1 %, and so does the RAO the simulation
/// interpolates from the database (issue 24, item 17: with the excitation interpolated
/// in real and imaginary parts with its phase at the earth origin, 40 m from the CG, the
/// motions were 9 % low halfway between two frequencies).
#[test]
fn regular_waves_between_the_frequencies_match_the_rao_solved_there() {
    // a database 0.05 rad/s apart (the default run's is 0.046 rad/s)
    let f = wigley(&WigleyParams::default()).unwrap();
    let s = &setup(f, 1000, omegas(0.1, 2.5, 49), false);
    let m6 = s.ship.mass_matrix();
    // halfway between the frequencies 0.5 … 1.0 rad/s: λ/L = 2.5 … 0.6 (λ/L = 0.5 and
    // 1 are where the probe found 10 % and 8 % on the barge). Above 1 rad/s the
    // Wigley's RAOs wave with the hull-length cancellation (period about 0.5 rad/s in ω)
    // and a 0.1 rad/s grid does not resolve them, whatever the interpolation.
    let grid = &s.hydro.omega_rad_s;
    let test_omegas: Vec<f64> = grid
        .windows(2)
        .map(|w| 0.5 * (w[0] + w[1]))
        .filter(|w| (0.5..1.2).contains(w))
        .collect();
    assert_eq!(test_omegas.len(), 14);
    let direct = solve(
        &s.bem,
        &SolveOptions {
            omegas: test_omegas.clone(),
            ..s.options.clone()
        },
        Some(&s.dynamics),
        &|_, _| {},
    )
    .unwrap();
    let direct_rao = direct.results.rao.as_ref().unwrap();
    let mut worst_td = [0.0f64; 6];
    let mut worst_fd = [0.0f64; 6];
    let mut worst_before = [0.0f64; 6];
    for (w, &omega) in test_omegas.iter().enumerate() {
        // height 2 m: unit amplitude, as the RAO
        let train = regular(2.0, 2.0 * PI / omega, PI, 0.0).unwrap();
        let field = WaveField::new(train.components, Water::default());
        let p = fixed_horizontal(SimulationParams {
            dt_s: 0.05,
            duration_s: 120.0,
            radiation: RadiationMethod::Convolution { memory_s: 40.0 },
            froude_krylov: FroudeKrylov::Linear,
            ..SimulationParams::default()
        });
        let ts = simulate(&s.ship, &s.hydro, &field, None, &p, &mut |_| {}).unwrap();
        let interpolated = s.hydro.rao(&m6, omega, omega * omega / 9.81, PI).unwrap();
        let before = rao_interpolated_as_before(&s.hydro, &m6, omega);
        for dof in [2usize, 4] {
            let reference = direct_rao.get(w, 0, dof);
            let got = harmonic(&ts, |x| x.motion[dof], omega, 40.0);
            let err_td = (got - reference).norm() / reference.norm();
            let err_fd = (interpolated[dof] - reference).norm() / reference.norm();
            let err_before = (before[dof] - reference).norm() / reference.norm();
            eprintln!(
                "ω {omega:.3} dof {dof}: TD |x| {:.5e} arg {:+.4}, RAO solved at ω |x| {:.5e} arg {:+.4}, interpolated |x| {:.5e}, as before |x| {:.5e}; rel TD {err_td:.2e}, interpolated {err_fd:.2e}, as before {err_before:.2e}",
                got.norm(),
                got.arg(),
                reference.norm(),
                reference.arg(),
                interpolated[dof].norm(),
                before[dof].norm(),
            );
            worst_before[dof] = worst_before[dof].max(err_before);
            worst_td[dof] = worst_td[dof].max(err_td);
            worst_fd[dof] = worst_fd[dof].max(err_fd);
        }
    }
    eprintln!(
        "worst: TD heave {:.3e}, pitch {:.3e}; interpolated RAO heave {:.3e}, pitch {:.3e}; as before heave {:.3e}, pitch {:.3e}",
        worst_td[2], worst_td[4], worst_fd[2], worst_fd[4], worst_before[2], worst_before[4]
    );
    // the test tells the two rules apart: the old one is off by more than 1 %
    assert!(worst_before[2].max(worst_before[4]) > 0.01);
    for dof in [2usize, 4] {
        assert!(
            worst_td[dof] < 0.01,
            "dof {dof}: time domain against the RAO solved at the frequency: {:.3e}",
            worst_td[dof]
        );
        assert!(
            worst_fd[dof] < 0.01,
            "dof {dof}: interpolated RAO against the RAO solved at the frequency: {:.3e}",
            worst_fd[dof]
        );
    }
}

/// Forward speed (issue 19): regular head waves met by the Wigley at Fn 0.2, linear
/// mode, radiation with its speed terms (the velocity memory of `B₀ + U(B₁ − B₁(∞))`,
/// `B∞(U)`, and the U² part as a memory of the displacement): in the frame moving with
/// the ship the motions settle at the encounter frequency to the RAO of a BEM solve at
/// speed *at that wave frequency*, heave and pitch within 2 %.
#[test]
fn regular_head_waves_at_speed_settle_to_the_rao_at_speed() {
    settle_to_the_rao_at_speed(false);
}

/// As [`regular_head_waves_at_speed_settle_to_the_rao_at_speed`], with the radiation
/// solved at the grid waves' encounter frequencies (one solve per frequency, as `seaload
/// run` solves): the radiation grid is then 0.1 … 6.5 rad/s, not uniform, and the
/// memories are built on it. Its spacing is the grid's times `1 + 2ωU/g` in head seas, so
/// the grid has 49 frequencies (as many solves as the other test's 25 × 2), which keep
/// the spacing in ω_e up to 1.3 rad/s within the other test's 0.1 rad/s. (On that test's
/// 25 the spacing at ω_e 1.3 is 0.21 rad/s: the interpolated coefficients put the RAO
/// 3.7 % off there and the time domain 2.4 %.) Same tolerance.
#[test]
fn regular_head_waves_at_speed_settle_to_the_rao_on_the_encounter_grid() {
    settle_to_the_rao_at_speed(true);
}

fn settle_to_the_rao_at_speed(encounter_grid: bool) {
    let f = wigley(&WigleyParams::default()).unwrap();
    let u = 0.2 * (9.81f64 * 100.0).sqrt();
    let n = if encounter_grid { 49 } else { 25 };
    let s = &setup_at_speed(f, 1000, omegas(0.1, 2.5, n), false, u, encounter_grid);
    assert!(s.hydro.speed.is_some());
    assert_eq!(
        s.hydro.radiation_omega_rad_s != s.hydro.omega_rad_s,
        encounter_grid
    );
    // head seas ω 0.45 … 0.85 rad/s (λ/L 3 … 0.85): ω_e 0.58 … 1.31 rad/s, inside the
    // grid of encounter frequencies and between its points
    let test_omegas = vec![0.45, 0.55, 0.65, 0.75, 0.85];
    // the reference: the RAO of a solve at these waves, radiation at their ω_e
    let direct = solve(
        &s.bem,
        &SolveOptions {
            omegas: test_omegas.clone(),
            encounter_radiation_grid: false,
            ..s.options.clone()
        },
        Some(&s.dynamics),
        &|_, _| {},
    )
    .unwrap();
    let direct_rao = direct.results.rao.as_ref().unwrap();
    let mut worst = [0.0f64; 6];
    for (w, &omega) in test_omegas.iter().enumerate() {
        let we = direct.results.encounter_omega[w][0];
        assert!((we - (omega + omega * omega / 9.81 * u)).abs() < 1e-12);
        let train = regular(2.0, 2.0 * PI / omega, PI, 0.0).unwrap();
        let field = WaveField::new(train.components, Water::default()).seen_moving_at(u);
        let p = fixed_horizontal(SimulationParams {
            dt_s: 0.05,
            duration_s: 160.0,
            radiation: RadiationMethod::Convolution { memory_s: 60.0 },
            froude_krylov: FroudeKrylov::Linear,
            ..SimulationParams::default()
        });
        let ts = simulate(&s.ship, &s.hydro, &field, None, &p, &mut |_| {}).unwrap();
        let m6 = s.ship.mass_matrix();
        let interpolated = s.hydro.rao(&m6, omega, omega * omega / 9.81, PI).unwrap();
        for dof in [2usize, 4] {
            let reference = direct_rao.get(w, 0, dof);
            let got = harmonic(&ts, |x| x.motion[dof], we, 60.0);
            let err = (got - reference).norm() / reference.norm();
            let err_fd = (interpolated[dof] - reference).norm() / reference.norm();
            let err_td_fd = (got - interpolated[dof]).norm() / reference.norm();
            eprintln!(
                "U {u:.2} ω {omega:.3} ω_e {we:.3} dof {dof}: TD |x| {:.5e} arg {:+.4}, RAO at speed |x| {:.5e} arg {:+.4}; rel {err:.2e}; interpolated RAO {err_fd:.2e}, TD vs interpolated {err_td_fd:.2e}",
                got.norm(),
                got.arg(),
                reference.norm(),
                reference.arg(),
            );
            worst[dof] = worst[dof].max(err);
        }
    }
    eprintln!(
        "worst at speed: heave {:.3e}, pitch {:.3e}",
        worst[2], worst[4]
    );
    for dof in [2usize, 4] {
        assert!(
            worst[dof] < 0.02,
            "dof {dof}: time domain at speed against the RAO at speed: {:.3e}",
            worst[dof]
        );
    }
}

/// Forward speed, nonlinear mode: the Froude–Krylov and hydrostatic pressures on the
/// FEM outer shell, taken from the waves seen from the moving ship (their phases turn at
/// the encounter frequency, also in the Taylor grid of the heads), give in a low head
/// wave the motions of the linear mode (the database's Froude–Krylov force), heave and
/// pitch within 3 % at the encounter frequency, as at zero speed (FEM shell against hydro
/// mesh). Had the pressures turned at the wave's own frequency, the nonlinear motions
/// would not be at ω_e at all. The database as `seaload run` solves it: the radiation at
/// the waves' encounter frequencies.
#[test]
fn nonlinear_mode_at_speed_meets_the_waves_at_the_encounter_frequency() {
    let f = wigley(&WigleyParams::default()).unwrap();
    let u = 0.2 * (9.81f64 * 100.0).sqrt();
    let s = &setup_at_speed(f, 1000, omegas(0.1, 2.5, 25), false, u, true);
    let surface = IntegrationSurface::from_hull(&s.hull, &s.balanced.position, &s.mass.cg_model);
    let omega = 0.65;
    let we = omega + omega * omega / 9.81 * u;
    let train = regular(0.2, 2.0 * PI / omega, PI, 0.0).unwrap();
    let field = WaveField::new(train.components, Water::default())
        .with_ramp(seaload::waves::Ramp { duration_s: 20.0 })
        .seen_moving_at(u);
    let mut amplitudes = Vec::new();
    for fk in [FroudeKrylov::Linear, FroudeKrylov::Nonlinear] {
        let p = fixed_horizontal(SimulationParams {
            dt_s: 0.05,
            duration_s: 140.0,
            froude_krylov: fk,
            radiation: RadiationMethod::Convolution { memory_s: 60.0 },
            ..SimulationParams::default()
        });
        let ts = simulate(&s.ship, &s.hydro, &field, Some(&surface), &p, &mut |_| {}).unwrap();
        let heave = harmonic(&ts, |x| x.motion[2], we, 60.0);
        let pitch = harmonic(&ts, |x| x.motion[4], we, 60.0);
        eprintln!(
            "{fk:?} at U {u:.2}: heave {:.4e} m, pitch {:.4e} rad at omega_e {we:.3}",
            heave.norm(),
            pitch.norm()
        );
        amplitudes.push((heave, pitch));
    }
    let (l, n) = (amplitudes[0], amplitudes[1]);
    let eh = (n.0 - l.0).norm() / l.0.norm();
    let ep = (n.1 - l.1).norm() / l.1.norm();
    eprintln!("nonlinear against linear at speed: heave {eh:.2e}, pitch {ep:.2e}");
    assert!(eh < 0.03 && ep < 0.03, "heave {eh}, pitch {ep}");
}

/// The RAO with the excitation interpolated as seaload did before issue 24 item 17:
/// real and imaginary parts linear in ω, the phase at the earth origin (one heading).
fn rao_interpolated_as_before(h: &LinearHydro, m6: &Matrix6<f64>, omega: f64) -> [Complex<f64>; 6] {
    let g = &h.omega_rad_s;
    let i = g.partition_point(|&w| w <= omega) - 1;
    let f = (omega - g[i]) / (g[i + 1] - g[i]);
    let x = |w: usize, d: usize| h.diffraction[w][0][d] + h.froude_krylov[w][0][d];
    let (a, b) = h.coefficients_at(omega);
    let m = (m6 + a).map(|v| Complex::new(-omega * omega * v, 0.0))
        + b.map(|v| Complex::new(0.0, -omega * v))
        + h.hydrostatic_stiffness.map(|v| Complex::new(v, 0.0));
    let rhs = nalgebra::Vector6::from_fn(|d, _| x(i, d) * (1.0 - f) + x(i + 1, d) * f);
    let s = m.lu().solve(&rhs).unwrap();
    std::array::from_fn(|d| s[d])
}

/// Mean period from the upward zero crossings of the motion `dof`.
fn crossing_period(ts: &TimeSeries, dof: usize) -> f64 {
    let mut ups = Vec::new();
    for w in ts.samples.windows(2) {
        let (a, b) = (w[0].motion[dof], w[1].motion[dof]);
        if a < 0.0 && b >= 0.0 {
            ups.push(w[0].t_s + (w[1].t_s - w[0].t_s) * (-a) / (b - a));
        }
    }
    assert!(ups.len() >= 3, "too few crossings: {}", ups.len());
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

/// The frequency of the free oscillation of mode `dof` alone: the root ω = ω_r − iγ of
/// `Z(ω) = C − ω²(M + A(ω)) − iωB(ω)` (x ∝ e^{−iωt}). A and B are known on the real axis
/// only: Z is continued off it by its Taylor series to second order about the real
/// part, derivatives by central differences, and the expansion point moved to the root's
/// real part until it settles. With the heave damping of a ship (ζ ≈ 0.15) the root's
/// real part differs from the undamped `√(C/(M + A))` by a few per cent, which is what the
/// free decay shows.
fn damped_natural_frequency(hydro: &LinearHydro, m6: &Matrix6<f64>, dof: usize) -> f64 {
    let z = |w: f64| {
        let (a, b) = hydro.coefficients_at(w);
        Complex::new(
            hydro.hydrostatic_stiffness[(dof, dof)] - w * w * (m6[(dof, dof)] + a[(dof, dof)]),
            -w * b[(dof, dof)],
        )
    };
    let mut wr = (hydro.hydrostatic_stiffness[(dof, dof)]
        / (m6[(dof, dof)] + hydro.added_mass_inf[(dof, dof)]))
        .sqrt();
    for _ in 0..60 {
        let h = 0.05;
        let (z0, zp, zm) = (z(wr), z(wr + h), z(wr - h));
        let d1 = (zp - zm) / (2.0 * h);
        let d2 = (zp - 2.0 * z0 + zm) / (h * h);
        // z0 + d1 δ + d2 δ²/2 = 0, the root nearest δ = 0
        let disc = (d1 * d1 - 2.0 * d2 * z0).sqrt();
        let (r1, r2) = ((-d1 + disc) / d2, (-d1 - disc) / d2);
        let delta = if d2.norm() < 1e-300 {
            -z0 / d1
        } else if r1.norm() < r2.norm() {
            r1
        } else {
            r2
        };
        wr += 0.5 * delta.re;
    }
    wr
}

#[test]
fn free_decay_periods_equal_the_bem_natural_periods() {
    let s = wigley_setup(false);
    let m6 = s.ship.mass_matrix();
    let calm = WaveField::new(Vec::new(), Water::default());
    for (dof, x0) in [(2usize, 0.2), (4, 0.005)] {
        let mut p = fixed_horizontal(SimulationParams {
            dt_s: 0.05,
            duration_s: 40.0,
            radiation: RadiationMethod::Convolution { memory_s: 40.0 },
            froude_krylov: FroudeKrylov::Linear,
            ..SimulationParams::default()
        });
        p.initial_motion[dof] = x0;
        let ts = simulate(&s.ship, &s.hydro, &calm, None, &p, &mut |_| {}).unwrap();
        let w = damped_natural_frequency(&s.hydro, &m6, dof);
        let tn = 2.0 * PI / w;
        let td = crossing_period(&ts, dof);
        let err = (td - tn).abs() / tn;
        let (a, b) = s.hydro.coefficients_at(w);
        eprintln!(
            "dof {dof}: decay period {td:.4} s, damped natural period {tn:.4} s, rel {err:.2e}; A {:.4e} B {:.4e} M {:.4e} zeta {:.3}",
            a[(dof, dof)],
            b[(dof, dof)],
            m6[(dof, dof)],
            b[(dof, dof)] / (2.0 * w * (m6[(dof, dof)] + a[(dof, dof)]))
        );
        assert!(err < 0.02, "dof {dof}: {td} vs {tn}");
    }
}

#[test]
fn balanced_ship_stays_at_rest_on_its_gauss_points() {
    let s = wigley_setup(false);
    let surface = IntegrationSurface::from_hull(&s.hull, &s.balanced.position, &s.mass.cg_model);
    let calm = WaveField::new(Vec::new(), Water::default());
    let p = SimulationParams {
        dt_s: 0.1,
        duration_s: 100.0,
        froude_krylov: FroudeKrylov::Nonlinear,
        ..SimulationParams::default()
    };
    let ts = simulate(&s.ship, &s.hydro, &calm, Some(&surface), &p, &mut |_| {}).unwrap();
    let drift = ts
        .samples
        .iter()
        .map(|x| x.motion[..3].iter().map(|v| v.abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    let rot = ts
        .samples
        .iter()
        .map(|x| x.motion[3..].iter().map(|v| v.abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    eprintln!(
        "{} Gauss points: max drift {drift:.3e} m, max rotation {rot:.3e} rad over 100 s",
        surface.len()
    );
    assert!(drift < 1e-6 && rot < 1e-7);
}

#[test]
fn struct_and_hydro_mesh_surfaces_give_the_same_motions() {
    let s = wigley_setup(true);
    assert!(!s.mesh.dry_panels.is_empty());
    let pose = s.balanced.position;
    let mut cg = pose.to_earth(&s.mass.cg_model);
    cg.y = 0.0;
    let on_struct = IntegrationSurface::from_hull(&s.hull, &pose, &s.mass.cg_model);
    let on_hydro = IntegrationSurface::from_hydro_mesh(&s.mesh, &cg, 3);
    let train = regular(3.0, 8.0, PI, 0.0).unwrap();
    let field = WaveField::new(train.components, Water::default());
    let p = fixed_horizontal(SimulationParams {
        dt_s: 0.05,
        duration_s: 60.0,
        froude_krylov: FroudeKrylov::Nonlinear,
        ..SimulationParams::default()
    });
    let a = simulate(&s.ship, &s.hydro, &field, Some(&on_struct), &p, &mut |_| {}).unwrap();
    let b = simulate(&s.ship, &s.hydro, &field, Some(&on_hydro), &p, &mut |_| {}).unwrap();
    // each surface floats at its own still-water equilibrium (the hydro mesh's volume
    // differs a little from the FEM hull's): motions are compared about it
    for dof in [2usize, 4] {
        let (oa, ob) = (
            a.stats.equilibrium_offset[dof - 2],
            b.stats.equilibrium_offset[dof - 2],
        );
        let amp = a
            .samples
            .iter()
            .map(|x| (x.motion[dof] - oa).abs())
            .fold(0.0, f64::max);
        let d = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| ((x.motion[dof] - oa) - (y.motion[dof] - ob)).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "equilibrium offsets struct {:?} hydro {:?}",
            a.stats.equilibrium_offset, b.stats.equilibrium_offset
        );
        eprintln!(
            "dof {dof}: struct {} points, hydro {} points; amplitude {amp:.4e}, max difference {d:.3e} ({:.2} %)",
            on_struct.len(),
            on_hydro.len(),
            100.0 * d / amp
        );
        assert!(d < 0.03 * amp, "dof {dof}: {d} of {amp}");
    }
}

#[test]
fn nonlinear_froude_krylov_is_asymmetric_in_a_steep_wave() {
    let f = frigate(&FrigateParams::default()).unwrap();
    let s = setup(f, 600, omegas(0.2, 2.0, 14), false);
    let surface = IntegrationSurface::from_hull(&s.hull, &s.balanced.position, &s.mass.cg_model);
    // a 10 m high wave about the ship's length (head seas), ramped up over 20 s
    let period = 10.0;
    let omega = 2.0 * PI / period;
    let train = regular(10.0, period, PI, 0.0).unwrap();
    let field = WaveField::new(train.components, Water::default())
        .with_ramp(seaload::waves::Ramp { duration_s: 20.0 });
    let mut ratios = Vec::new();
    for fk in [FroudeKrylov::Linear, FroudeKrylov::Nonlinear] {
        // surge held by a stiff spring (10 rad/s): a free surge of metres would modulate
        // the phase of the wave force at the ship, a second harmonic of its own
        let m = s.ship.mass_kg;
        let p = SimulationParams {
            dt_s: 0.05,
            duration_s: 100.0,
            froude_krylov: fk,
            horizontal: [
                Constraint::Spring {
                    stiffness: 100.0 * m,
                    damping: 10.0 * m,
                },
                Constraint::Prescribed,
                Constraint::Prescribed,
            ],
            ..SimulationParams::default()
        };
        let ts = simulate(&s.ship, &s.hydro, &field, Some(&surface), &p, &mut |_| {}).unwrap();
        // the wave and hydrostatic vertical force on the hull, in earth axes (in body
        // axes the pitch turns the large surge force and the mean buoyancy into second
        // harmonics of their own): second harmonic against the first over the last 40 s
        let force = |x: &seaload::timedomain::Sample| {
            let r = seaload::timedomain::frames::rotation(&nalgebra::Vector3::new(
                x.motion[3],
                x.motion[4],
                x.motion[5],
            ));
            let f = &x.forces;
            let body = nalgebra::Vector3::from_fn(|i, _| f.froude_krylov[i] + f.hydrostatic[i]);
            (r * body).z
        };
        let h1 = harmonic(&ts, force, omega, 40.0).norm();
        let h2 = harmonic(&ts, force, 2.0 * omega, 40.0).norm();
        eprintln!(
            "{fk:?}: vertical force (FK + hydrostatic, earth axes) first harmonic {h1:.4e} N, second {h2:.4e} N, ratio {:.4}",
            h2 / h1
        );
        if std::env::var_os("SEALOAD_DEBUG").is_some() {
            for x in ts.samples.iter().filter(|x| x.t_s > 89.0).step_by(10) {
                eprintln!(
                    "t {:.2} heave {:+.4e} pitch {:+.4e} fk {:+.4e} hs {:+.4e} grav {:+.4e} diff {:+.4e} rad {:+.4e} tot {:+.4e}",
                    x.t_s,
                    x.motion[2],
                    x.motion[4],
                    x.forces.froude_krylov[2],
                    x.forces.hydrostatic[2],
                    x.forces.gravity[2],
                    x.forces.diffraction[2],
                    x.forces.radiation[2],
                    x.forces.total[2]
                );
            }
        }
        ratios.push(h2 / h1);
    }
    assert!(ratios[0] < 0.05, "linear: {}", ratios[0]);
    assert!(ratios[1] > 5.0 * ratios[0], "nonlinear: {}", ratios[1]);
}

#[test]
fn ogilvie_added_mass_from_the_bem_damping_matches_the_bem_added_mass() {
    use seaload::radiation::{Retardation, Tail, added_mass_from_retardation};
    let s = wigley_setup(false);
    let h = &s.hydro;
    let times: Vec<f64> = (0..=1200).map(|i| i as f64 * 0.05).collect();
    let mut worst: f64 = 0.0;
    for dof in [2usize, 4] {
        let b: Vec<f64> = h.damping.iter().map(|m| m[(dof, dof)]).collect();
        // the simulation's own retardation functions: the damping tail whose exponent
        // the added mass chooses (`LinearHydro::tail_exponents`)
        let n = h.tail_exponents()[dof].expect("a tail for this hull's heave and pitch");
        eprintln!("dof {dof}: tail exponent {n}");
        let k = Retardation::from_damping(&h.omega_rad_s, &b, 0.0, Tail::anchored(n))
            .unwrap()
            .sample(&times);
        let a =
            added_mass_from_retardation(&times, &k, h.added_mass_inf[(dof, dof)], &h.omega_rad_s);
        // the scale of the frequency-dependent part: A(ω) − A(∞) at its largest
        let scale = h
            .added_mass
            .iter()
            .map(|m| m[(dof, dof)])
            .fold(0.0f64, |x, v| x.max(v.abs()));
        for (w, omega) in h.omega_rad_s.iter().enumerate() {
            let bem = h.added_mass[w][(dof, dof)];
            let err = (a[w] - bem).abs() / scale;
            if std::env::var_os("SEALOAD_DEBUG").is_some() || (0.9..=1.7).contains(omega) {
                eprintln!(
                    "dof {dof} ω {omega:.2}: BEM A {bem:.5e}, Ogilvie A {:.5e}, rel {err:.2e}",
                    a[w]
                );
            }
            // below 0.3 rad/s the damping is hardly resolved; near the top the data
            // end and the tail takes over
            if (0.3..=1.8).contains(omega) {
                worst = worst.max(err);
            }
        }
    }
    eprintln!("worst difference (0.3 ≤ ω ≤ 1.8 rad/s) relative to max |A|: {worst:.3e}");
    assert!(worst < 0.02, "{worst}");
}

/// Fit targets of the state-space models here: R² 0.995 of A, B and K(t), tighter than
/// the default 0.99 (as the synthetic test in src/radiation/statespace.rs does). The
/// sway–roll coupling misses them up to order 12 (R² of A 0.93) and keeps the
/// convolution; it is not excited in head seas.
fn fit_params() -> seaload::radiation::statespace::FitParams {
    seaload::radiation::statespace::FitParams {
        r2_frequency: 0.995,
        r2_impulse: 0.995,
        ..Default::default()
    }
}

#[test]
fn convolution_and_state_space_give_the_same_motions_with_bem_coefficients() {
    let s = wigley_setup(false);
    {
        use nalgebra::DMatrix;
        use seaload::radiation::statespace::identify_matrix;
        let h = &s.hydro;
        let d = |m: &Matrix6<f64>| DMatrix::from_fn(6, 6, |i, j| m[(i, j)]);
        let am: Vec<_> = h.added_mass.iter().map(d).collect();
        let bm: Vec<_> = h.damping.iter().map(d).collect();
        for cf in identify_matrix(
            &h.omega_rad_s,
            &am,
            &bm,
            &d(&h.added_mass_inf),
            &fit_params(),
        ) {
            let bmax = bm.iter().map(|m| m[(cf.i, cf.j)].abs()).fold(0.0, f64::max);
            match &cf.fit {
                None => {}
                Some(Ok(f)) => eprintln!(
                    "({}, {}): |B|max {bmax:.3e} order {} R² A {:.4} B {:.4} K {:.4}",
                    cf.i,
                    cf.j,
                    f.model.order(),
                    f.report.quality.r2_a,
                    f.report.quality.r2_b,
                    f.report.quality.r2_k
                ),
                Some(Err(e)) => eprintln!("({}, {}): |B|max {bmax:.3e} {e}", cf.i, cf.j),
            }
        }
    }
    let sp = Spectrum::jonswap(3.0, 6.0, 3.3).unwrap();
    let train = irregular(
        &sp,
        PI,
        &DiscretisationParams {
            count: 60,
            omega_min: Some(0.5),
            omega_max: Some(2.4),
            seed: 7,
            ..DiscretisationParams::default()
        },
    )
    .unwrap();
    let field = WaveField::new(train.components, Water::default());
    let mut p = fixed_horizontal(SimulationParams {
        dt_s: 0.05,
        duration_s: 150.0,
        radiation: RadiationMethod::Convolution { memory_s: 40.0 },
        froude_krylov: FroudeKrylov::Linear,
        ..SimulationParams::default()
    });
    let conv = simulate(&s.ship, &s.hydro, &field, None, &p, &mut |_| {}).unwrap();
    p.radiation = RadiationMethod::StateSpace(fit_params());
    let ss = simulate(&s.ship, &s.hydro, &field, None, &p, &mut |_| {}).unwrap();
    eprintln!(
        "couplings kept on the convolution: {:?}",
        ss.stats.convolution_couplings
    );
    for dof in [2usize, 4] {
        let amp = conv
            .samples
            .iter()
            .map(|x| x.motion[dof].abs())
            .fold(0.0, f64::max);
        let diff = conv
            .samples
            .iter()
            .zip(&ss.samples)
            .map(|(a, b)| (a.motion[dof] - b.motion[dof]).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "dof {dof}: max |x| {amp:.4e}, max |convolution − state space| {diff:.3e} ({:.3} %)",
            100.0 * diff / amp
        );
        assert!(diff < 0.02 * amp, "dof {dof}: {diff} vs {amp}");
    }
}
