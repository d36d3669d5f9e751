//! Event load cases of a real Hs = 10 m head-sea run (60 s; BEM about the CG on ~300
//! panels; nonlinear Froude–Krylov and hydrostatics on the FEM Gauss points) in the real
//! solvers, on the barge, Wigley and frigate fixtures: MYSTRAN on the Nastran deck,
//! CalculiX on the Abaqus deck, several events in one deck each.
//!
//! Each deck holds: the cases at max/min VBM amidships and max heave force (gravity as
//! GRAV), the max-VBM case with its gravity as nodal forces on seaload's masses, and that
//! case with its largest nodal force removed (unbalanced). Checked: every case solves;
//! the largest support reaction of the balanced cases is below the tolerance of the
//! applied load magnitude; the unbalanced case's reactions are what `check_case`
//! predicted.
//!
//! GRAV acts on the solver's own mass, which is seaload's on flat shells (the barge: 1e-6)
//! but lighter on curved ones (MYSTRAN's flat projection of warped quads, CalculiX's
//! expanded shells, formats/solvers.md); with gravity as nodal forces every fixture
//! balances to 1e-6 in both solvers. MYSTRAN runs the curved fixtures with their quads
//! split in two flat triangles (tests/loads.rs: its warped QUAD4 misses moment
//! equilibrium).
//!
//! Needs MYSTRAN and CalculiX (`SEALOAD_MYSTRAN` / `SEALOAD_CCX`, else on PATH); without
//! them these tests print that they were not run and return, except in CI, where they fail.

mod support;

use seaload::loads::events::{EventOptions, EventSpec, select_events};
use seaload::loads::hydro_case::{EventContext, event_load_case};
use seaload::loads::*;
use support::hydro_run::{Run, head_sea_run_at, spread_coefficients};
use support::mesh::triangulated;
use support::solvers::{Solver, ccx_node_forces, mystran_spc_forces, run_dir, solver_or_skip};

/// The five cases of the deck (module docs) and the id of the unbalanced one.
fn cases(run: &Run, nodal: Option<&seaload::transfer::NodalCoefficients>) -> Vec<LoadCase> {
    let ctx = EventContext {
        model: &run.model,
        mass: &run.mass,
        hull: &run.hull,
        pose: &run.pose,
        field: &run.field,
        nodal,
        radiation_window_s: 60.0,
        froude_krylov: seaload::timedomain::FroudeKrylov::Nonlinear,
    };
    let specs: Vec<EventSpec> = ["max:vbm@0.5", "min:vbm@0.5", "max:heave"]
        .iter()
        .map(|s| EventSpec::parse(s).unwrap())
        .collect();
    let options = EventOptions {
        min_spacing_s: 4.0,
        after_s: 20.0,
        stride: 4,
    };
    let events = select_events(&run.series, &specs, &options, Some(&ctx)).unwrap();
    assert_eq!(events.len(), 3, "{}: {events:?}", run.name);
    let mut out = Vec::new();
    for (k, e) in events.iter().enumerate() {
        let (case, _) =
            event_load_case(&ctx, &run.series, e.index, k as u32 + 1, &e.label).unwrap();
        out.push(case);
    }
    let mut nodal = gravity_as_nodal_forces(&run.model, &run.mass, &out[0]).unwrap();
    nodal.id = 4;
    nodal.name = format!("{} gravity as forces", out[0].name);
    let support = choose_support(&run.model).unwrap();
    let sup = support.nodes();
    let mut bad = nodal.clone();
    bad.id = 5;
    bad.name = "unbalanced".into();
    let k = (0..bad.nodal.len())
        .filter(|&k| !sup.contains(&bad.nodal[k].node))
        .max_by(|&a, &b| {
            bad.nodal[a]
                .force_model_n
                .norm()
                .total_cmp(&bad.nodal[b].force_model_n.norm())
        })
        .unwrap();
    bad.nodal.remove(k);
    out.push(nodal);
    out.push(bad);
    out
}

type Reactions = Vec<((u32, u8), f64)>;

/// Solver reactions against `check`: balanced GRAV cases below `tol_grav`, the
/// nodal-gravity case below 1e-6, the unbalanced one minus the nodal-gravity one equal
/// to check's prediction to 1e-6 of its largest reaction.
fn compare(name: &str, solver: &str, predicted: &[CheckedCase], got: &[Reactions], tol_grav: f64) {
    assert_eq!(got.len(), predicted.len(), "{name} {solver}: cases");
    for (k, p) in predicted.iter().enumerate().take(4) {
        let s = p.totals.load_magnitude_n;
        let largest = got[k].iter().fold(0.0f64, |a, r| a.max(r.1.abs()));
        let tol = if k == 3 { 1e-6 } else { tol_grav };
        eprintln!(
            "{name} {solver}: case {} ({}): largest reaction {largest:.3e} N = {:.3e} of the load magnitude {s:.4e} N (check predicted {:.3e})",
            p.id,
            p.name,
            largest / s,
            p.max_reaction_ratio
        );
        assert!(p.max_reaction_ratio < 1e-9, "{name}: check");
        assert!(
            largest <= tol * s,
            "{name} {solver}: case {}: {:?}",
            p.id,
            got[k]
        );
    }
    let find =
        |case: &Reactions, key: (u32, u8)| case.iter().find(|x| x.0 == key).map_or(0.0, |x| x.1);
    let scale = predicted[4]
        .reactions
        .iter()
        .fold(0.0f64, |a, r| a.max(r.value_n.abs()));
    let mut worst: f64 = 0.0;
    for r in &predicted[4].reactions {
        let key = (r.node, r.dof);
        let d = find(&got[4], key) - find(&got[3], key);
        let p = r.value_n
            - predicted[3]
                .reactions
                .iter()
                .find(|q| (q.node, q.dof) == key)
                .unwrap()
                .value_n;
        worst = worst.max((d - p).abs() / scale);
    }
    eprintln!(
        "{name} {solver}: unbalanced case: max reaction ratio by check {:.3e}; solver vs check: worst difference {worst:.3e} of the largest reaction {scale:.4e} N",
        predicted[4].max_reaction_ratio
    );
    assert!(
        predicted[4].max_reaction_ratio > 1e-4,
        "{name}: caught by check"
    );
    assert!(
        worst <= 1e-6,
        "{name} {solver}: {:?} vs {:?}",
        got[4],
        predicted[4].reactions
    );
}

fn run_both(name: &str, tol_mystran: f64, tol_ccx: f64) {
    run_both_at(name, tol_mystran, tol_ccx, 0.0);
}

/// [`run_both`] at the forward speed `speed_m_s` (m/s), with the nodal coefficients
/// (spread from the database, its speed terms included) in the cases at speed.
fn run_both_at(name: &str, tol_mystran: f64, tol_ccx: f64, speed_m_s: f64) {
    // look for the solvers first: without them (outside CI) there is nothing to run
    let mystran = solver_or_skip(Solver::Mystran, "event_solvers");
    let ccx = solver_or_skip(Solver::Ccx, "event_solvers");
    if mystran.is_none() && ccx.is_none() {
        return;
    }
    let run = head_sea_run_at(name, 60.0, 300, speed_m_s);
    let coefficients = (speed_m_s > 0.0).then(|| spread_coefficients(&run));
    let cases = cases(&run, coefficients.as_ref());
    let name = &if speed_m_s > 0.0 {
        format!("{name}_at_speed")
    } else {
        name.to_string()
    };
    let model = &run.model;
    let support = choose_support(model).unwrap();
    eprintln!("{name}: support {}", support.describe());
    let length = model_length_m(model);
    let predicted: Vec<CheckedCase> = cases
        .iter()
        .map(|c| check_case(model, &run.mass, c, &support, length).unwrap())
        .collect();
    if let Some(exe) = mystran {
        let dir = run_dir(&format!("event_mystran_{name}"));
        let curved = !name.starts_with("barge");
        let mut f = std::fs::File::create(dir.join(format!("{name}.bdf"))).unwrap();
        let written = if curved {
            triangulated(model)
        } else {
            model.clone()
        };
        seaload::bdf::write_bdf(&written, &mut f, seaload::bdf::FieldWidth::Large).unwrap();
        drop(f);
        let inc = format!("{name}.bdf");
        let opts = BdfDeckOptions {
            bulk: BulkData::Include(&inc),
            inertia_relief: false,
            title: name,
            carry_moments: true,
        };
        let mut f = std::fs::File::create(dir.join("loads.bdf")).unwrap();
        write_bdf_deck(model, &cases, Some(&support), &opts, &mut f).unwrap();
        drop(f);
        let rows = mystran_spc_forces(&exe, &dir, "loads.bdf").unwrap();
        let got: Vec<Reactions> = rows
            .iter()
            .map(|case| {
                case.iter()
                    .flat_map(|&(g, cs, v)| {
                        assert_eq!(cs, 0);
                        (0..3).map(move |i| ((g, i as u8 + 1), v[i]))
                    })
                    .collect()
            })
            .collect();
        compare(name, "MYSTRAN", &predicted, &got, tol_mystran);
    }
    if let Some(exe) = ccx {
        let dir = run_dir(&format!("event_ccx_{name}"));
        let opts = InpDeckOptions {
            model: InpModelData::Whole(seaload::inp::InpOptions {
                nsm_as_density: true,
                calculix: true,
            }),
            carry_moments: true,
        };
        let mut f = std::fs::File::create(dir.join("job.inp")).unwrap();
        let ground = write_inp_deck(model, &cases, &support, &opts, &mut f).unwrap();
        drop(f);
        let rows = ccx_node_forces(&exe, &dir, GROUND_SET).unwrap();
        let got: Vec<Reactions> = rows
            .iter()
            .map(|step| {
                step.iter()
                    .map(|&(n, v)| {
                        let &(_, grid, dof) = ground.iter().find(|g| g.0 == n).unwrap();
                        ((grid, dof), v[dof as usize - 1])
                    })
                    .collect()
            })
            .collect();
        compare(name, "CalculiX", &predicted, &got, tol_ccx);
    }
}

#[test]
fn barge_event_cases_balance_in_mystran_and_calculix() {
    run_both("barge", 1e-6, 1e-6);
}

/// At 5 m/s (issue 19): the cases with the nodal diffraction at the encounter phases and
/// the radiation with the speed terms' memories balance in the solvers as at zero speed.
#[test]
fn barge_event_cases_at_speed_balance_in_mystran_and_calculix() {
    run_both_at("barge", 1e-6, 1e-6, 5.0);
}

#[test]
fn wigley_event_cases_balance_in_mystran_and_calculix() {
    run_both("wigley", 2e-5, 2e-4);
}

#[test]
fn frigate_event_cases_balance_in_mystran_and_calculix() {
    run_both("frigate", 2e-5, 2e-4);
}
