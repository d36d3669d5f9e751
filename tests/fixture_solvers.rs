//! The committed fixture decks (fixtures/barge.bdf, wigley.bdf, frigate.bdf) in the real
//! solvers under gravity on a 3-2-1 support: MYSTRAN on the BDF, CalculiX on the INP that
//! `seaload fixture … --calculix` writes. The total reaction equals the designed weight
//! (the `$ design mass_kg` of the header) and seaload's own mass.
//!
//! Needs MYSTRAN and CalculiX (`SEALOAD_MYSTRAN` / `SEALOAD_CCX`, else on PATH); without
//! them these tests print that they were not run and return, except in CI, where they fail.

mod support;

use std::path::Path;

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};
use seaload::bdf::{ReadOptions, read_bdf};
use seaload::inp::{InpOptions, write_inp_with};
use seaload::model::mass::{element_measure, mass_model, nsm_per_element};
use seaload::model::{ElementKind, Model, Section};
use support::solvers::{
    Solver, ccx_element_mass, ccx_gravity, choose_321, mystran_gravity, run_dir, solver_or_skip,
};

fn designed_mass(text: &str) -> f64 {
    seaload::fixture::read_header(text)
        .into_iter()
        .find(|(k, _)| k == "mass_kg")
        .map(|(_, v)| v.parse().unwrap())
        .expect("header has mass_kg")
}

fn error(r: [f64; 3], mass: f64, g: [f64; 3]) -> f64 {
    let w = Vector3::from(g) * mass;
    (Vector3::from(r) + w).norm() / w.norm()
}

/// The mass MYSTRAN gives the model: seaload's mass with each CQUAD4 weighed by the
/// area MYSTRAN gives it instead of seaload's. MYSTRAN's QUAD4 lives in the element's mean
/// plane, so its area is the area of the quad projected on that plane, half the norm of
/// the cross product of the diagonals; seaload integrates the bilinear (warped) surface.
/// The two agree for flat quads and differ at second order in the warp.
fn mystran_mass(model: &Model) -> (f64, f64) {
    let mass = mass_model(model).unwrap();
    let mut measure = HashMap::new();
    for e in &model.elements {
        if let Some(m) = element_measure(model, e).unwrap() {
            measure.insert(e.id, m);
        }
    }
    let nsm_cards = nsm_per_element(model, &measure, &mut Vec::new());
    let mut warp = 0.0;
    for e in model
        .elements
        .iter()
        .filter(|e| e.kind == ElementKind::Quad4)
    {
        let prop = model.property(e.pid).unwrap();
        let Section::Shell { mid, t, nsm, .. } = prop.section else {
            panic!("CQUAD4 {} has no PSHELL", e.id)
        };
        let rho = model.material(mid).unwrap().rho;
        let per_area = rho * t + nsm + nsm_cards.get(&e.id).copied().unwrap_or(0.0);
        let p: Vec<Point3<f64>> = e
            .nodes
            .iter()
            .map(|&n| model.position(n).unwrap())
            .collect();
        let projected = 0.5 * (p[2] - p[0]).cross(&(p[3] - p[1])).norm();
        warp += (projected - measure[&e.id]) * per_area;
    }
    (mass.properties().total + warp, warp)
}

/// Structural (element) mass: all but the point masses.
fn element_mass(model: &Model) -> f64 {
    let mass = mass_model(model).unwrap();
    mass.breakdown
        .iter()
        .filter(|(card, _)| !card.starts_with("CONM"))
        .map(|(_, m)| m)
        .sum()
}

fn check(name: &str, mystran: bool, ccx: bool) {
    let g = [0.0, 0.0, -9.81];
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fixtures/{name}.bdf"));
    let text = std::fs::read_to_string(&path).unwrap();
    let design = designed_mass(&text);
    let model = read_bdf(&path, &ReadOptions::default()).unwrap();
    let ours = mass_model(&model).unwrap().properties().total;
    assert!(
        (ours - design).abs() <= 1e-6 * design,
        "{name}: {ours} vs {design}"
    );
    let nodes: Vec<(u32, [f64; 3])> = model
        .nodes
        .iter()
        .map(|n| (n.id, n.position_model.into()))
        .collect();
    let support = choose_321(&nodes).unwrap();
    if !mystran {
    } else if let Some(exe) = solver_or_skip(Solver::Mystran, "fixture_solvers") {
        let dir = run_dir(&format!("fixture_mystran_{name}"));
        let r = mystran_gravity(&exe, &path, &support, g, &dir).unwrap();
        let (expected, warp) = mystran_mass(&model);
        eprintln!(
            "{name}: MYSTRAN weighs {:e} kg; seaload {design:e} kg, {warp:e} kg of it \
             from MYSTRAN's flat QUAD4 area",
            r[2] / 9.81
        );
        // the warp correction is small: the fixtures' quads are nearly flat
        assert!(warp.abs() < 1e-4 * design, "{name}: warp correction {warp}");
        let e = error(r, expected, g);
        assert!(
            e < 5e-7,
            "{name}: MYSTRAN reaction {r:?} vs weight {} ({e:e})",
            expected * 9.81
        );
    }
    if !ccx {
    } else if let Some(exe) = solver_or_skip(Solver::Ccx, "fixture_solvers") {
        let dir = run_dir(&format!("fixture_ccx_{name}"));
        let inp = dir.join(format!("{name}.inp"));
        let mut buf = Vec::new();
        let opts = InpOptions {
            nsm_as_density: true,
            calculix: true,
        };
        write_inp_with(&model, &mut buf, opts).unwrap();
        std::fs::write(&inp, buf).unwrap();
        let r = ccx_gravity(&exe, &inp, &support, g, &dir).unwrap();
        let theirs = ccx_element_mass(&dir).unwrap();
        let structure = element_mass(&model);
        let points = ours - structure;
        eprintln!(
            "{name}: CalculiX weighs {:e} kg; its element mass {theirs:e} kg, seaload's \
             {structure:e} kg",
            r[2] / 9.81
        );
        // the load path: CalculiX's reaction is the weight of its own element mass and
        // of every point mass (offset ones through their ties)
        let e = error(r, theirs + points, g);
        assert!(
            e < 1e-6,
            "{name}: CalculiX reaction {r:?} vs the weight of its own mass {} ({e:e})",
            (theirs + points) * 9.81
        );
        // the deck: CalculiX's element mass is seaload's, exactly on flat shells; on a
        // curved hull CalculiX expands each shell along averaged nodal normals, which
        // tilts the thickness by the angle between neighbouring elements and changes
        // the volume at that order (a few 1e-4 of the structure for these meshes)
        let tol = if name == "barge" { 1e-6 } else { 2e-3 };
        assert!(
            (theirs - structure).abs() <= tol * structure,
            "{name}: CalculiX element mass {theirs} vs seaload's {structure}"
        );
    }
}

#[test]
fn fixtures_weigh_their_design_mass_in_mystran() {
    for name in ["barge", "wigley", "frigate", "containership"] {
        check(name, true, false);
    }
}

#[test]
fn fixtures_weigh_their_design_mass_in_calculix() {
    for name in ["barge", "wigley", "frigate", "containership"] {
        check(name, false, true);
    }
}
