//! Time-domain checks (issue 9): frequency-domain RAO in the linear mode, free-decay
//! periods, still-water rest, convolution against state-space radiation, FEM Gauss points
//! against the triangulated surface, Taylor against exact head evaluation.
//!
//! The linear coefficients are synthetic ([`td_synthetic`]): rational memory functions,
//! so A(ω), B(ω) and the RAO are known independently of the time domain.

mod td_synthetic;

use std::f64::consts::PI;

use nalgebra::{Complex, Matrix3, Matrix6, Point3};
use seaload::fixture::{BargeParams, barge};
use seaload::hull::{HullOptions, Selection, extract_hull};
use seaload::hydrostatics::{BalanceOptions, Surface, TriSurface, balance};
use seaload::model::mass::mass_model;
use seaload::timedomain::{
    Constraint, FroudeKrylov, HeadMethod, IntegrationSurface, RadiationMethod, Ship,
    SimulationParams, TimeSeries, simulate,
};
use seaload::waves::{DiscretisationParams, Spectrum, Water, WaveField, irregular, regular};
use td_synthetic::Box6;

const RHO: f64 = 1025.0;
const G: f64 = 9.81;
const L: f64 = 60.0;
const B: f64 = 12.0;
const T: f64 = 3.0;

/// A box-barge-like rigid ship with analytic mass and stiffness (CG at earth x = 30 m to
/// exercise the phase reference).
fn synthetic_ship() -> (Ship, Matrix6<f64>) {
    let m = RHO * L * B * T;
    let ship = Ship {
        mass_kg: m,
        inertia_cg_body: Matrix3::from_diagonal(&nalgebra::Vector3::new(
            m * (0.35 * B).powi(2),
            m * 15.0f64.powi(2),
            m * 15.0f64.powi(2),
        )),
        cg_rest_earth: Point3::new(30.0, 0.0, -0.5),
    };
    let mut c = Matrix6::zeros();
    c[(2, 2)] = RHO * G * L * B;
    c[(3, 3)] = RHO * G * L * B * T * 1.5;
    c[(4, 4)] = RHO * G * B * L.powi(3) / 12.0;
    (ship, c)
}

fn calm() -> WaveField {
    WaveField::new(Vec::new(), Water::default())
}

fn linear_params(duration: f64) -> SimulationParams {
    SimulationParams {
        dt_s: 0.1,
        duration_s: duration,
        radiation: RadiationMethod::Convolution { memory_s: 25.0 },
        froude_krylov: FroudeKrylov::Linear,
        ..SimulationParams::default()
    }
}

/// Complex amplitude X of `x = Re(X e^{−iωt})` by least squares over the whole periods in
/// the last `span` seconds.
fn harmonic(ts: &TimeSeries, dof: usize, omega: f64, span: f64) -> Complex<f64> {
    let t_end = ts.samples.last().unwrap().t_s;
    let period = 2.0 * PI / omega;
    let span = (span / period).floor() * period;
    let (mut scc, mut sss, mut scs, mut sxc, mut sxs) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for s in ts.samples.iter().filter(|s| s.t_s >= t_end - span) {
        let (si, co) = (omega * s.t_s).sin_cos();
        let x = s.motion[dof];
        scc += co * co;
        sss += si * si;
        scs += co * si;
        sxc += x * co;
        sxs += x * si;
    }
    let det = scc * sss - scs * scs;
    let a = (sxc * sss - sxs * scs) / det;
    let b = (sxs * scc - sxc * scs) / det;
    Complex::new(a, b)
}

#[test]
fn linear_regular_waves_match_the_frequency_domain_rao() {
    let (ship, c) = synthetic_ship();
    let bx = Box6::new(L, B, T, &ship.mass_matrix(), &c, 0.25);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let m6 = ship.mass_matrix();
    let mut worst: f64 = 0.0;
    for omega in [1.0, 1.15, 1.3, 1.45, 1.6] {
        let train = regular(2.0, 2.0 * PI / omega, PI, 0.0).unwrap();
        let field = WaveField::new(train.components, Water::default());
        let ts = simulate(
            &ship,
            &hydro,
            &field,
            None,
            &linear_params(60.0),
            &mut |_| {},
        )
        .unwrap();
        let x = bx.froude_krylov(&ship.cg_rest_earth, omega, PI);
        let xd = Complex::from_polar(1.2f64, 0.0) * 0.0 + Complex::from_polar(0.2, PI / 3.0);
        for dof in [2, 4] {
            let (a, b) = bx.a_b(dof, omega);
            let h = Complex::new(
                c[(dof, dof)] - omega * omega * (m6[(dof, dof)] + a),
                -omega * b,
            );
            let rao = x[dof] * (1.0 + xd) / h;
            let got = harmonic(&ts, dof, omega, 25.0);
            let err = (got - rao).norm() / rao.norm();
            eprintln!(
                "ω {omega:.2} dof {dof}: TD |x| {:.5e} arg {:+.4}  FD |x| {:.5e} arg {:+.4}  rel {err:.2e}",
                got.norm(),
                got.arg(),
                rao.norm(),
                rao.arg()
            );
            worst = worst.max(err);
        }
    }
    assert!(
        worst < 0.01,
        "worst relative complex-amplitude error {worst:.3e}"
    );
}

/// Mean period from the upward zero crossings of `x` (linear interpolation).
fn crossing_period(ts: &TimeSeries, dof: usize) -> f64 {
    let mut ups = Vec::new();
    for w in ts.samples.windows(2) {
        let (a, b) = (w[0].motion[dof], w[1].motion[dof]);
        if a < 0.0 && b >= 0.0 {
            ups.push(w[0].t_s + (w[1].t_s - w[0].t_s) * (-a) / (b - a));
        }
    }
    assert!(ups.len() >= 4, "too few crossings");
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

/// A time step far beyond RK4's stability limit (ω dt ≈ 4.5 for heave, the limit is
/// 2.8): the heave grows by about 13 per step, and the run stops with `Diverged` naming
/// the time and the motion instead of writing NaN for the rest of it.
#[test]
fn a_diverging_run_stops_with_a_typed_error() {
    let (ship, c) = synthetic_ship();
    let m6 = ship.mass_matrix();
    let bx = Box6::new(L, B, T, &m6, &c, 0.02);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let mut p = linear_params(300.0);
    p.dt_s = 3.0;
    p.initial_motion[2] = 0.3;
    match simulate(&ship, &hydro, &calm(), None, &p, &mut |_| {}) {
        Err(e @ seaload::timedomain::TimeDomainError::Diverged { .. }) => {
            assert!(e.is_divergence());
            let seaload::timedomain::TimeDomainError::Diverged { t_s, what } = &e else {
                unreachable!()
            };
            assert!(*t_s > 0.0 && *t_s < 300.0, "{e}");
            assert!(what.contains('='), "{e}");
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
    // the same system with a stable step runs to the end
    p.dt_s = 0.1;
    p.duration_s = 20.0;
    assert!(simulate(&ship, &hydro, &calm(), None, &p, &mut |_| {}).is_ok());
}

/// A sea whose heading the database does not cover is refused, naming both: the
/// database of head seas (180°) was used for following seas (0°) before.
#[test]
fn a_heading_outside_the_database_is_refused() {
    let (ship, c) = synthetic_ship();
    let m6 = ship.mass_matrix();
    let bx = Box6::new(L, B, T, &m6, &c, 0.02);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let p = linear_params(5.0);
    let field = |heading: f64| {
        WaveField::new(
            regular(1.0, 8.0, heading, 0.0).unwrap().components,
            Water::default(),
        )
    };
    match simulate(&ship, &hydro, &field(0.0), None, &p, &mut |_| {}) {
        Err(seaload::timedomain::TimeDomainError::HeadingOutsideDatabase {
            heading_deg,
            headings_deg,
        }) => {
            assert_eq!(heading_deg, 0.0);
            assert_eq!(headings_deg, vec![180.0]);
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    // 180° and -180° are the database's heading
    assert!(simulate(&ship, &hydro, &field(PI), None, &p, &mut |_| {}).is_ok());
    assert!(simulate(&ship, &hydro, &field(-PI), None, &p, &mut |_| {}).is_ok());
}

/// A time step of 1e-300 s is refused with the setting named: the step count and the
/// convolution's history length had wrapped (a panic in the convolution).
#[test]
fn absurd_step_counts_are_refused_not_panicked() {
    let (ship, c) = synthetic_ship();
    let m6 = ship.mass_matrix();
    let bx = Box6::new(L, B, T, &m6, &c, 0.02);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let mut p = linear_params(5.0);
    p.dt_s = 1e-300;
    match simulate(&ship, &hydro, &calm(), None, &p, &mut |_| {}) {
        Err(seaload::timedomain::TimeDomainError::BadParameter { what, .. }) => {
            assert!(what.contains("steps"), "{what}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    let e = seaload::radiation::RadiationConvolution::new(1, 1e-300, 40.0, &[0.0], |_, _, _| 0.0)
        .unwrap_err();
    assert!(e.to_string().contains("history"), "{e}");
}

#[test]
fn free_decay_periods_equal_the_natural_periods() {
    let (ship, c) = synthetic_ship();
    let m6 = ship.mass_matrix();
    let bx = Box6::new(L, B, T, &m6, &c, 0.02);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    for (dof, x0) in [(2usize, 0.3), (4, 0.01)] {
        let mut p = linear_params(40.0);
        p.initial_motion[dof] = x0;
        let ts = simulate(&ship, &hydro, &calm(), None, &p, &mut |_| {}).unwrap();
        // natural frequency: ω² (M + A(ω)) = C by fixed point
        let mut w = (c[(dof, dof)] / (m6[(dof, dof)] + bx.a_inf[dof])).sqrt();
        for _ in 0..50 {
            w = (c[(dof, dof)] / (m6[(dof, dof)] + bx.a_b(dof, w).0)).sqrt();
        }
        let tn = 2.0 * PI / w;
        let td = crossing_period(&ts, dof);
        let err = (td - tn).abs() / tn;
        eprintln!("dof {dof}: decay period {td:.4} s, natural {tn:.4} s, rel {err:.2e}");
        assert!(err < 0.02, "dof {dof}: {td} vs {tn}");
    }
}

#[test]
fn convolution_and_state_space_give_the_same_motions() {
    let (ship, c) = synthetic_ship();
    let bx = Box6::new(L, B, T, &ship.mass_matrix(), &c, 0.25);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let sp = Spectrum::jonswap(3.0, 5.5, 3.3).unwrap();
    let train = irregular(
        &sp,
        PI,
        &DiscretisationParams {
            count: 40,
            ..DiscretisationParams::default()
        },
    )
    .unwrap();
    let field = WaveField::new(train.components, Water::default());
    let mut p = linear_params(100.0);
    let conv = simulate(&ship, &hydro, &field, None, &p, &mut |_| {}).unwrap();
    p.radiation = RadiationMethod::StateSpace(Default::default());
    let ss = simulate(&ship, &hydro, &field, None, &p, &mut |_| {}).unwrap();
    for dof in [2, 4] {
        let amp = conv
            .samples
            .iter()
            .map(|s| s.motion[dof].abs())
            .fold(0.0, f64::max);
        let diff = conv
            .samples
            .iter()
            .zip(&ss.samples)
            .map(|(a, b)| (a.motion[dof] - b.motion[dof]).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "dof {dof}: max |x| {amp:.4e}, max |conv − ss| {diff:.3e} ({:.3} %)",
            100.0 * diff / amp
        );
        assert!(diff < 0.02 * amp, "dof {dof}: {diff} vs {amp}");
    }
}

struct Barge {
    ship: Ship,
    c: Matrix6<f64>,
    hull_surface: IntegrationSurface,
    tri_surface: IntegrationSurface,
}

fn barge_setup() -> Barge {
    // 1.5 m elements: the 3 m waterline lies on element edges, 3,000 Gauss points
    let fx = barge(&BargeParams {
        element_size_m: 1.5,
        ..BargeParams::default()
    })
    .unwrap();
    let pids = fx.design.outer_shell_pids.clone();
    let hull = extract_hull(
        &fx.model,
        &HullOptions {
            selection: Selection::Pids(pids.clone()),
            ..HullOptions::default()
        },
    )
    .unwrap();
    let mass = mass_model(&fx.model).unwrap().properties();
    let tri = TriSurface::new(&Surface::from_shell_pids(&fx.model, &pids).unwrap()).unwrap();
    let bal = balance(&tri, &mass, &BalanceOptions::default()).unwrap();
    let pose = bal.position;
    let ship = Ship::from_mass(&mass, &pose);
    let c = Matrix6::from_fn(|i, j| bal.hydrostatic_stiffness[i][j]);
    Barge {
        ship,
        c,
        hull_surface: IntegrationSurface::from_hull(&hull, &pose, &mass.cg_model),
        tri_surface: IntegrationSurface::from_tri_surface(&tri, &pose, &mass.cg_model, 0),
    }
}

#[test]
fn balanced_barge_stays_at_rest_in_still_water() {
    let b = barge_setup();
    let bx = Box6::new(L, B, T, &b.ship.mass_matrix(), &b.c, 0.25);
    let hydro = bx.hydro(&b.ship.cg_rest_earth, &b.c, &[PI]);
    let p = SimulationParams {
        dt_s: 0.2,
        duration_s: 100.0,
        radiation: RadiationMethod::Convolution { memory_s: 10.0 },
        ..SimulationParams::default()
    };
    let ts = simulate(
        &b.ship,
        &hydro,
        &calm(),
        Some(&b.hull_surface),
        &p,
        &mut |_| {},
    )
    .unwrap();
    let s0 = ts.samples[0];
    let mut drift: f64 = 0.0;
    for s in &ts.samples {
        for d in 0..3 {
            drift = drift.max((s.motion[d] - s0.motion[d]).abs());
            drift = drift.max((s.motion[3 + d] - s0.motion[3 + d]).abs() * L / 2.0);
        }
    }
    eprintln!(
        "{} points, equilibrium offset {:?}, largest drift {drift:.3e} m",
        ts.stats.points, ts.stats.equilibrium_offset
    );
    assert!(drift < 1e-6, "drift {drift:e} m");
}

fn barge_wave_run(
    b: &Barge,
    surface: &IntegrationSurface,
    field: &WaveField,
    head: HeadMethod,
    duration: f64,
) -> TimeSeries {
    let bx = Box6::new(L, B, T, &b.ship.mass_matrix(), &b.c, 0.25);
    let hydro = bx.hydro(&b.ship.cg_rest_earth, &b.c, &[PI]);
    let p = SimulationParams {
        dt_s: 0.1,
        duration_s: duration,
        radiation: RadiationMethod::Convolution { memory_s: 20.0 },
        head_method: head,
        horizontal: [
            Constraint::Prescribed,
            Constraint::Prescribed,
            Constraint::Prescribed,
        ],
        ..SimulationParams::default()
    };
    simulate(&b.ship, &hydro, field, Some(surface), &p, &mut |_| {}).unwrap()
}

fn max_diff(a: &TimeSeries, b: &TimeSeries, dof: usize) -> (f64, f64) {
    let amp = a
        .samples
        .iter()
        .map(|s| (s.motion[dof] - a.samples[0].motion[dof]).abs())
        .fold(0.0, f64::max);
    let d = a
        .samples
        .iter()
        .zip(&b.samples)
        .map(|(x, y)| (x.motion[dof] - y.motion[dof]).abs())
        .fold(0.0, f64::max);
    (d, amp)
}

#[test]
fn struct_and_hydro_surfaces_give_the_same_motions() {
    let b = barge_setup();
    let train = regular(3.0, 7.0, PI, 0.0).unwrap();
    let field = WaveField::new(train.components, Water::default());
    let taylor = HeadMethod::Taylor {
        order: 3,
        spacing_m: 1.0,
        margin_m: 10.0,
    };
    let s = barge_wave_run(&b, &b.hull_surface, &field, taylor, 30.0);
    let h = barge_wave_run(&b, &b.tri_surface, &field, taylor, 30.0);
    eprintln!(
        "struct {} points, hydro {} points",
        s.stats.points, h.stats.points
    );
    for dof in [2, 4] {
        let (d, amp) = max_diff(&s, &h, dof);
        eprintln!(
            "dof {dof}: amplitude {amp:.4e}, max |struct − hydro| {d:.3e} ({:.3} %)",
            100.0 * d / amp
        );
        assert!(d < 0.03 * amp);
    }
}

#[test]
fn taylor_head_matches_exact_evaluation() {
    let b = barge_setup();
    let sp = Spectrum::jonswap(4.0, 7.0, 3.3).unwrap();
    let train = irregular(
        &sp,
        PI,
        &DiscretisationParams {
            count: 6,
            ..DiscretisationParams::default()
        },
    )
    .unwrap();
    let field = WaveField::new(train.components, Water::default());
    let surf = b.hull_surface.below(b.ship.cg_rest_earth.z, 6.0);
    let t = barge_wave_run(
        &b,
        &surf,
        &field,
        HeadMethod::Taylor {
            order: 3,
            spacing_m: 1.0,
            margin_m: 10.0,
        },
        20.0,
    );
    let e = barge_wave_run(&b, &surf, &field, HeadMethod::Exact, 20.0);
    for dof in [2, 4] {
        let (d, amp) = max_diff(&t, &e, dof);
        eprintln!(
            "dof {dof}: amplitude {amp:.4e}, max |taylor − exact| {d:.3e} ({:.3} %)",
            100.0 * d / amp
        );
        assert!(d < 0.005 * amp);
    }
}

#[test]
fn csv_has_the_design_columns() {
    let (ship, c) = synthetic_ship();
    let bx = Box6::new(L, B, T, &ship.mass_matrix(), &c, 0.25);
    let hydro = bx.hydro(&ship.cg_rest_earth, &c, &[PI]);
    let mut p = linear_params(1.0);
    p.initial_motion[2] = 0.1;
    let ts = simulate(&ship, &hydro, &calm(), None, &p, &mut |_| {}).unwrap();
    let mut out = Vec::new();
    ts.write_csv(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for want in [
        "t",
        "surge",
        "yaw",
        "v_heave",
        "a_pitch",
        "f_diffraction_surge",
        "f_froude_krylov_heave",
        "f_hydrostatic_roll",
        "f_radiation_pitch",
        "f_gravity_heave",
        "f_total_yaw",
    ] {
        assert!(head.contains(&want), "missing column {want}");
    }
    assert_eq!(text.lines().count(), ts.samples.len() + 1);
    // total = Σ components and equals the inertia force m a in heave (earth = body here)
    let s = ts.samples[5];
    let sum: f64 = [
        s.forces.diffraction,
        s.forces.froude_krylov,
        s.forces.hydrostatic,
        s.forces.radiation,
        s.forces.gravity,
        s.forces.viscous,
        s.forces.constraint,
    ]
    .iter()
    .map(|w| w[2])
    .sum();
    assert!((sum - s.forces.total[2]).abs() < 1e-6 * s.forces.gravity[2].abs());
    assert!(
        (s.forces.total[2] - ship.mass_kg * s.acceleration[2]).abs()
            < 1e-6 * s.forces.gravity[2].abs()
    );
}
