//! Events of a real Hs = 10 m head-sea run on the barge fixture (BEM about the CG,
//! nonlinear Froude–Krylov on the FEM Gauss points, 80 s), and the balanced load cases
//! built at them: balance, agreement of the summed nodal forces with the simulation,
//! sectional loads, the reconstruction from nodal coefficients whose sums are the
//! rigid-body database.

mod support;

use std::sync::OnceLock;

use seaload::loads::events::{EventOptions, EventSpec, Quantity, quantity_history, select_events};
use seaload::loads::hydro_case::{EventContext, event_load_case};
use seaload::loads::sections::{sectional_loads, stations_at, write_sections_csv};
use seaload::loads::{LoadCase, check_case, choose_support, model_length_m};
use seaload::transfer::NodalCoefficients;
use support::hydro_run::{Run, head_sea_run, spread_coefficients};

fn barge() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| head_sea_run("barge", 80.0, 300))
}

fn context<'a>(run: &'a Run, nodal: Option<&'a NodalCoefficients>) -> EventContext<'a> {
    EventContext {
        model: &run.model,
        mass: &run.mass,
        hull: &run.hull,
        pose: &run.pose,
        field: &run.field,
        nodal,
        radiation_window_s: 30.0,
        froude_krylov: seaload::timedomain::FroudeKrylov::Nonlinear,
    }
}

fn specs() -> Vec<EventSpec> {
    [
        "max:vbm@0.5",
        "min:vbm@0.5",
        "max:heave",
        "min:pitch",
        "max:relmotion@59,0,3",
        "time:70",
    ]
    .iter()
    .map(|s| EventSpec::parse(s).unwrap())
    .collect()
}

const OPTIONS: EventOptions = EventOptions {
    min_spacing_s: 4.0,
    after_s: 20.0,
    stride: 3,
};

fn ratio(case: &LoadCase, run: &Run) -> (f64, f64, f64) {
    let support = choose_support(&run.model).unwrap();
    let c = check_case(
        &run.model,
        &run.mass,
        case,
        &support,
        model_length_m(&run.model),
    )
    .unwrap();
    (
        c.force_imbalance_ratio,
        c.moment_imbalance_ratio,
        c.max_reaction_ratio,
    )
}

#[test]
fn events_are_spaced_extremes_and_their_cases_balance() {
    let run = barge();
    let ctx = context(run, None);
    let events = select_events(&run.series, &specs(), &OPTIONS, Some(&ctx)).unwrap();
    assert_eq!(events.len(), 6, "{events:?}");
    for (i, a) in events.iter().enumerate() {
        // the extremes keep 4 s from each other; an explicit time keeps none away
        for b in events[i + 1..].iter().filter(|b| b.value.is_some()) {
            if a.value.is_some() {
                assert!((a.time_s - b.time_s).abs() >= 4.0 - 1e-9, "{a:?} {b:?}");
            }
        }
        if a.value.is_some() {
            assert!(a.time_s >= 20.0);
        }
    }
    assert!((events[5].time_s - 70.0).abs() < 1e-9);
    // the heave maximum is the largest of every sample after 20 s that is 4 s away from
    // the other extremes
    let idx: Vec<usize> = (200..run.series.samples.len())
        .filter(|&i| {
            let t = run.series.samples[i].t_s;
            events
                .iter()
                .enumerate()
                .all(|(k, e)| k == 2 || e.value.is_none() || (e.time_s - t).abs() >= 4.0)
        })
        .collect();
    let heave = quantity_history(&run.series, &Quantity::HeaveForce, &idx, None).unwrap();
    let best = heave.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(events[2].value, Some(best));
    let x = stations_at(&run.hull, &[0.5]).unwrap()[0];
    let cg = run.mass.properties().cg_model;
    let mut rows = Vec::new();
    for (k, e) in events.iter().enumerate() {
        let (case, diag) =
            event_load_case(&ctx, &run.series, e.index, k as u32 + 1, &e.label).unwrap();
        let (fr, mr, rr) = ratio(&case, run);
        eprintln!(
            "{} t = {:.1} s: |ΣF|/Σ|F| {fr:.2e}, |ΣM|/(Σ|F| L) {mr:.2e}, max reaction ratio {rr:.2e}",
            e.label, e.time_s
        );
        assert!(fr < 1e-9 && mr < 1e-9 && rr < 1e-9, "{}", e.label);
        // nodal FK and hydrostatics against the simulation's (Taylor head there, exact here)
        for c in &diag.components {
            let (df, dm) = c.relative();
            eprintln!(
                "  {:<14} force diff {df:.2e}, moment diff {dm:.2e}   (Δ = {:?})",
                c.name,
                c.difference().map(|v| (v * 1e3).round() / 1e3)
            );
            if c.name != "hydrodynamic" {
                assert!(df < 2e-3, "{}: {} force {df}", e.label, c.name);
            }
        }
        let hydro = diag.components.last().unwrap();
        assert!(hydro.relative().0 < 1e-2);
        // the VBM event's value is its case's sectional moment
        let s = sectional_loads(&run.model, &run.mass, &case, &[x], [cg.y, cg.z]).unwrap();
        if k < 2 {
            let v = e.value.unwrap();
            assert!(
                (s[0].vertical_bending_nm - v).abs() <= 1e-9 * v.abs(),
                "{} vs {v}",
                s[0].vertical_bending_nm
            );
        }
        rows.push((case, s));
    }
    // sagging and hogging both occur in Hs = 10 m on a 60 m barge
    assert!(events[0].value.unwrap() > events[1].value.unwrap());
    let mut csv = Vec::new();
    let r: Vec<(&LoadCase, &[_])> = rows.iter().map(|(c, s)| (c, &s[..])).collect();
    write_sections_csv(&r, &mut csv).unwrap();
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 7);
}

#[test]
fn sectional_loads_vanish_beyond_the_ends_and_are_continuous() {
    let run = barge();
    let ctx = context(run, None);
    let (case, _) = event_load_case(&ctx, &run.series, 500, 1, "t50").unwrap();
    let cg = run.mass.properties().cg_model;
    let fractions: Vec<f64> = (0..=40).map(|i| -0.05 + 1.1 * i as f64 / 40.0).collect();
    let x = stations_at(&run.hull, &fractions).unwrap();
    let s = sectional_loads(&run.model, &run.mass, &case, &x, [cg.y, cg.z]).unwrap();
    let weight = run.mass.properties().total * 9.81;
    let length = model_length_m(&run.model);
    let peak = s
        .iter()
        .map(|v| v.vertical_bending_nm.abs())
        .fold(0.0, f64::max);
    eprintln!(
        "t = 50 s: peak |VBM| {peak:.4e} N·m, aft end VBM {:.3e}, shear {:.3e} N",
        s[0].vertical_bending_nm, s[0].shear_z_n
    );
    for k in [0, 40] {
        assert!(s[k].shear_z_n.abs() < 1e-9 * weight, "{:?}", s[k]);
        assert!(s[k].vertical_bending_nm.abs() < 1e-9 * weight * length);
        assert!(s[k].torsion_nm.abs() < 1e-9 * weight * length);
    }
    assert!(peak > 1e-4 * weight * length);
}

#[test]
fn an_unbalanced_event_case_is_caught_by_check() {
    let run = barge();
    let ctx = context(run, None);
    let (mut case, _) = event_load_case(&ctx, &run.series, 400, 1, "t40").unwrap();
    let support = choose_support(&run.model).unwrap();
    let nodes = support.nodes();
    let k = (0..case.nodal.len())
        .filter(|&k| !nodes.contains(&case.nodal[k].node))
        .max_by(|&a, &b| {
            case.nodal[a]
                .force_model_n
                .norm()
                .total_cmp(&case.nodal[b].force_model_n.norm())
        })
        .unwrap();
    let removed = case.nodal.remove(k);
    let (fr, _, rr) = ratio(&case, run);
    eprintln!(
        "removed {:.3e} N at grid {}: force imbalance {fr:.3e}, max reaction ratio {rr:.3e}",
        removed.force_model_n.norm(),
        removed.node
    );
    assert!(fr > 1e-5 && rr > 1e-5);
}

#[test]
fn nodal_coefficients_reproduce_the_simulation_forces() {
    let run = barge();
    let coef = spread_coefficients(run);
    let ctx = context(run, Some(&coef));
    for index in [450, 650, 800] {
        let (case, diag) = event_load_case(&ctx, &run.series, index, 1, "coef").unwrap();
        let (fr, mr, _) = ratio(&case, run);
        eprintln!(
            "t = {:.1} s (history {:.0} s): |ΣF|/Σ|F| {fr:.2e}, moment {mr:.2e}",
            diag.time_s, diag.radiation_window_s
        );
        assert!(fr < 1e-9 && mr < 1e-9);
        for c in &diag.components {
            let (df, dm) = c.relative();
            eprintln!(
                "  {:<14} force diff {df:.2e}, moment diff {dm:.2e}   nodal {:?}\n  {:<14} simulation {:?}",
                c.name,
                c.nodal.map(|v| v.round()),
                "",
                c.simulation.map(|v| v.round())
            );
            match c.name {
                // the same coefficients, interpolation and phase as the simulation; the
                // forces turn with the ship as the simulation's wrench does, but act at
                // the nodes' positions: the moment differs at second order (pitch angle
                // × force × lever arm)
                "diffraction" => assert!(df < 1e-6 && dm < 0.1, "{df} {dm}"),
                // 2e-5 to 8e-5 (force) and 3e-4 to 3.4e-3 (moment): it was 3e-3 to 5e-3
                // in force while the simulation and the nodal memory chose their damping
                // tails by different rules
                "hydrodynamic" => assert!(df < 1e-3 && dm < 1e-2, "{df} {dm}"),
                _ => {}
            }
        }
        let a = diag.acceleration;
        let b = diag.simulation_acceleration;
        eprintln!("  acceleration solved {a:.4?}\n  simulation         {b:.4?}");
        // heave and pitch acceleration: every force of the simulation is in the case,
        // the radiation memory by the same kernels over the simulation's 30 s memory
        // (measured within 0.2 %; it was up to 20 % while the damping tails differed)
        for d in [2, 4] {
            assert!(
                (a[d] - b[d]).abs() < 0.01 * b[d].abs(),
                "dof {d}: {} vs {}",
                a[d],
                b[d]
            );
        }
    }
}

/// `simulation.froude_krylov = "linear"` reaches the load case: the Froude–Krylov force
/// comes from the same nodal table as the simulation's linear force (their sums agree to
/// round-off), and the hydrostatic pressure is taken on the surface wetted at rest, whose
/// sum is the simulation's `buoyancy − C ξ` to first order in the motion. Before, the
/// case took the nonlinear pressure on the instantaneous wetted surface whatever the run.
#[test]
fn a_linear_run_gives_linear_load_cases() {
    use seaload::timedomain::{FroudeKrylov, RadiationMethod, Ship, SimulationParams, simulate};
    let run = barge();
    let props = run.mass.properties();
    let ship = Ship::from_mass(&props, &run.pose);
    let params = SimulationParams {
        dt_s: run.dt_s,
        duration_s: 80.0,
        radiation: RadiationMethod::Convolution { memory_s: 30.0 },
        froude_krylov: FroudeKrylov::Linear,
        ..SimulationParams::default()
    };
    let series = simulate(&ship, &run.hydro, &run.field, None, &params, &mut |_| {}).unwrap();
    let coef = spread_coefficients(run);
    let ctx = EventContext {
        froude_krylov: FroudeKrylov::Linear,
        ..context(run, Some(&coef))
    };
    let nonlinear_ctx = context(run, Some(&coef));
    for index in [450, 650, 800] {
        let (case, diag) = event_load_case(&ctx, &series, index, 1, "linear").unwrap();
        let (fr, mr, _) = ratio(&case, run);
        assert!(fr < 1e-9 && mr < 1e-9, "balance {fr} {mr}");
        let (_, old) = event_load_case(&nonlinear_ctx, &series, index, 1, "old").unwrap();
        let row = |d: &seaload::loads::hydro_case::EventDiagnostics, name: &str| {
            *d.components.iter().find(|c| c.name == name).unwrap()
        };
        let fk = row(&diag, "froude_krylov");
        let hs = row(&diag, "hydrostatic");
        let (fk_f, _) = fk.relative();
        let (old_fk_f, _) = row(&old, "froude_krylov").relative();
        // the hydrostatic force against the simulation's, over the buoyancy's
        let buoyancy = hs.simulation[2].abs();
        let dz = (hs.nodal[2] - hs.simulation[2]).abs() / buoyancy;
        let heave = series.samples[index].motion[2];
        let pitch = series.samples[index].motion[4];
        eprintln!(
            "t = {:.1} s (heave {heave:.2} m, pitch {pitch:.4} rad): Froude–Krylov {fk_f:.2e} \
             (nonlinear pressure: {old_fk_f:.2e}), hydrostatic Fz {dz:.2e} of the buoyancy",
            diag.time_s
        );
        assert!(fk_f < 1e-6, "Froude–Krylov {fk_f}");
        assert!(
            old_fk_f > 1e-3,
            "the nonlinear pressure differs: {old_fk_f}"
        );
        // second order in the motion: 1.2e-5 at t = 45 s (heave 1.1 m, pitch 0.013 rad);
        // 1.1e-2 at t = 65 s, where the barge has risen 3.7 m (more than its 3 m draft)
        // at a pitch of 0.07 rad, far outside linear theory
        let bound = if heave.abs() < 1.5 { 1e-3 } else { 3e-2 };
        assert!(dz < bound, "hydrostatic {dz}");
    }
}

/// At forward speed (5 m/s, head seas; the BEM at speed, the waves seen from the moving
/// ship, issue 19) the event cases balance as at zero speed, and the nodal coefficients'
/// sums give the simulation's forces: the diffraction with its phases turning at the
/// encounter frequencies, the radiation with the speed terms' memories of the velocity
/// and of the displacement. Without those memories the radiation is 0.19 to 1.2 of its
/// force off. The database as `seaload run` solves it at speed: the radiation at the
/// waves' encounter frequencies (a grid of its own, 0.22 … 4.04 rad/s, not uniform), which
/// the nodal memories and the simulation's both follow.
#[test]
fn event_cases_at_speed_balance_and_reproduce_the_simulation_forces() {
    let run = support::hydro_run::head_sea_run_on("barge", 80.0, 300, 5.0, true);
    let coef = spread_coefficients(&run);
    assert!(coef.speed.is_some());
    assert_eq!(coef.radiation_omega_rad_s.len(), coef.omega_rad_s.len());
    let ctx = context(&run, Some(&coef));
    // the same coefficients with the speed parts of the memory zeroed
    let zero_speed_memory = {
        let st = coef.speed.as_ref().unwrap();
        let zero = |x: &Vec<Vec<seaload::transfer::ModeForces>>| {
            vec![vec![[[0.0; 3]; 6]; x[0].len()]; x.len()]
        };
        NodalCoefficients {
            speed: Some(seaload::transfer::NodalSpeedTerms {
                added_mass_u1: zero(&st.added_mass_u1),
                damping_u1: zero(&st.damping_u1),
                added_mass_u2: zero(&st.added_mass_u2),
                damping_u2: zero(&st.damping_u2),
                damping_inf_u1: vec![[[0.0; 3]; 6]; st.damping_inf_u1.len()],
                force_inf_u2: vec![[[0.0; 3]; 6]; st.force_inf_u2.len()],
                ..st.clone()
            }),
            ..coef.clone()
        }
    };
    for index in [450, 650, 800] {
        let (case, diag) = event_load_case(&ctx, &run.series, index, 1, "speed").unwrap();
        let (fr, mr, _) = ratio(&case, &run);
        assert!(fr < 1e-9 && mr < 1e-9, "balance {fr} {mr}");
        let row = |d: &seaload::loads::hydro_case::EventDiagnostics, name: &str| {
            *d.components.iter().find(|c| c.name == name).unwrap()
        };
        let (df, dm) = row(&diag, "diffraction").relative();
        let (rf, rm) = row(&diag, "radiation").relative();
        let (hf, hm) = diag.hydrodynamic_agreement().unwrap();
        let (_, without) = event_load_case(
            &EventContext {
                nodal: Some(&zero_speed_memory),
                ..ctx
            },
            &run.series,
            index,
            1,
            "no speed terms",
        )
        .unwrap();
        let (wf, wm) = row(&without, "radiation").relative();
        eprintln!(
            "t = {:.1} s: diffraction {df:.2e}/{dm:.2e}, radiation {rf:.2e}/{rm:.2e} \
             (without the speed terms {wf:.2e}/{wm:.2e}), hydrodynamic {hf:.2e}/{hm:.2e}",
            diag.time_s
        );
        // the diffraction's moment differs at second order, as at zero speed (forces
        // at the nodes turning with the ship against the simulation's wrench); measured
        // 2e-3 to 0.10 here
        assert!(df < 1e-6 && dm < 0.15, "diffraction {df} {dm}");
        // measured: radiation 1.6e-3 to 7.8e-3 of its force, 1e-2 without the speed
        // terms' memories 0.19 to 1.2; the hydrodynamic total 8e-5 to 8e-4 (force) and
        // 6e-4 to 2e-3 (moment)
        assert!(rf < 2e-2, "radiation {rf}");
        assert!(wf > 10.0 * rf, "the speed terms matter: {wf} vs {rf}");
        assert!(hf < 2e-3 && hm < 5e-3, "hydrodynamic {hf} {hm}");
    }
}
