//! Load cases: the balanced inertia case against analytic values, the support choice,
//! loads in nodal frames, `seaload check`, and the decks in the real solvers (MYSTRAN on
//! the BDF, CalculiX on the INP) on the barge, Wigley and frigate fixtures.
//!
//! The solver tests need MYSTRAN and CalculiX (`SEALOAD_MYSTRAN` / `SEALOAD_CCX`, else on
//! PATH); without them they print that they were not run, except in CI, where they fail.

mod support;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use seaload::bdf::{ReadOptions, read_bdf};
use seaload::loads::*;
use seaload::model::Model;
use seaload::model::mass::{MassModel, mass_model};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fixtures/{name}.bdf"))
}

/// A pressure-like distribution on the bottom: on every grid within 1 m of the lowest
/// one, an upward force ρ g (T − z) × 4 m² with a longitudinal wave on it, a small side
/// force and a moment-free distribution.
fn bottom_loads(model: &Model) -> Vec<NodalLoad> {
    let zmin = model
        .nodes
        .iter()
        .map(|n| n.position_model.z)
        .fold(f64::INFINITY, f64::min);
    let xmax = model
        .nodes
        .iter()
        .map(|n| n.position_model.x)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut out = Vec::new();
    for n in &model.nodes {
        let p = n.position_model;
        if p.z > zmin + 1.0 {
            continue;
        }
        let depth = 4.0 - (p.z - zmin);
        let wave = 1.0 + 0.3 * (2.0 * std::f64::consts::PI * p.x / xmax).sin();
        let fz = 1025.0 * 9.81 * depth * 4.0 * wave;
        out.push(NodalLoad {
            node: n.id,
            force_model_n: Vector3::new(0.02 * fz, 0.05 * fz * (p.y + 1.0).signum(), fz),
            moment_model_nm: Vector3::zeros(),
        });
    }
    out
}

fn synthetic(model: &Model, mass: &MassModel) -> LoadCase {
    let ext = bottom_loads(model);
    balanced_case(
        model,
        mass,
        1,
        "synthetic",
        &ext,
        Vector3::new(0.0, 0.0, -9.81),
        Vector3::new(0.02, 0.05, 0.01),
    )
    .unwrap()
    .0
}

fn load(name: &str) -> (Model, MassModel) {
    let model = read_bdf(&fixture(name), &ReadOptions::default()).unwrap();
    let mass = mass_model(&model).unwrap();
    (model, mass)
}

#[test]
fn uniform_lift_gives_the_analytic_heave_acceleration() {
    // equal upward forces on every bottom grid, symmetric about the CG only in y: the
    // vertical acceleration is (F − m g) / m whatever the rotation
    let (model, mass) = load("barge");
    let m = mass.properties().total;
    let ext: Vec<NodalLoad> = bottom_loads(&model)
        .into_iter()
        .map(|l| NodalLoad {
            force_model_n: Vector3::new(0.0, 0.0, 1.0e5),
            ..l
        })
        .collect();
    let total = 1.0e5 * ext.len() as f64;
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (case, motion) =
        balanced_case(&model, &mass, 1, "lift", &ext, g, Vector3::zeros()).unwrap();
    let expected = (total - m * 9.81) / m;
    let a = motion.acceleration_model_m_s2;
    assert!(
        (a.z - expected).abs() <= 1e-12 * expected.abs(),
        "{a} vs {expected}"
    );
    assert!(a.x.abs() < 1e-12 && a.y.abs() < 1e-9, "{a}");
    let t = totals(&model, &mass, &case).unwrap();
    assert!(
        t.force_model_n.norm() <= 1e-12 * t.load_magnitude_n,
        "{:?}",
        t.force_model_n
    );
    assert!(t.moment_cg_model_nm.norm() <= 1e-12 * t.load_magnitude_n * 60.0);
}

#[test]
fn inertia_loads_sum_to_m_a_and_i_alpha() {
    // frigate: lumped masses and CONM2s with offsets and own inertia
    let (model, mass) = load("frigate");
    let props = mass.properties();
    assert!(!mass.attached.is_empty());
    let cg = props.cg_model;
    let a0 = Vector3::new(0.3, -0.2, 1.1);
    let alpha = Vector3::new(0.01, -0.03, 0.02);
    let motion = RigidBodyMotion {
        reference_model: cg,
        acceleration_model_m_s2: a0,
        angular_acceleration_model_rad_s2: alpha,
        angular_velocity_model_rad_s: Vector3::zeros(),
    };
    let loads = inertia_loads(&model, &mass, &motion).unwrap();
    let mut f = Vector3::zeros();
    let mut mo = Vector3::zeros();
    for l in &loads {
        let p = model.position(l.node).unwrap();
        f += l.force_model_n;
        mo += (p - cg).cross(&l.force_model_n) + l.moment_model_nm;
    }
    let ef = -props.total * a0;
    let em = -(props.inertia_cg_model * alpha);
    assert!((f - ef).norm() <= 1e-9 * ef.norm(), "{f} vs {ef}");
    assert!((mo - em).norm() <= 1e-9 * em.norm(), "{mo} vs {em}");
    // with ω only: zero force about the CG, moment −ω × I ω
    let w = Vector3::new(0.05, 0.1, -0.02);
    let spin = RigidBodyMotion {
        acceleration_model_m_s2: Vector3::zeros(),
        angular_acceleration_model_rad_s2: Vector3::zeros(),
        angular_velocity_model_rad_s: w,
        ..motion
    };
    let loads = inertia_loads(&model, &mass, &spin).unwrap();
    let mut f = Vector3::zeros();
    let mut mo = Vector3::zeros();
    for l in &loads {
        let p = model.position(l.node).unwrap();
        f += l.force_model_n;
        mo += (p - cg).cross(&l.force_model_n) + l.moment_model_nm;
    }
    let i = props.inertia_cg_model;
    let em = -w.cross(&(i * w));
    assert!(
        f.norm() <= 1e-9 * props.total * w.norm_squared() * 100.0,
        "{f}"
    );
    assert!((mo - em).norm() <= 1e-8 * em.norm(), "{mo} vs {em}");
}

#[test]
fn carried_moments_keep_the_resultant() {
    let (model, mass) = load("frigate");
    let case = synthetic(&model, &mass);
    assert!(case.nodal.iter().any(|l| l.moment_model_nm.norm() > 0.0));
    let (conv, carry) = carried_moments(&model, &case).unwrap();
    // the frigate's point masses hang on grids stiff in every rotation (beams or plate
    // junctions): every moment stays a moment, no force is added
    assert!(carry.kept > 0 && carry.unsupported == 0, "{carry:?}");
    assert_eq!(carry.spread + carry.drilling_spread, 0, "{carry:?}");
    assert_eq!(conv.nodal.len(), case.nodal.len());
    let a = totals(&model, &mass, &case).unwrap();
    let b = totals(&model, &mass, &conv).unwrap();
    let s = a.load_magnitude_n;
    assert!((a.force_model_n - b.force_model_n).norm() <= 1e-12 * s);
    assert!((a.moment_cg_model_nm - b.moment_cg_model_nm).norm() <= 1e-12 * s * 120.0);
}

#[test]
fn automatic_support_is_a_bottom_3_2_1() {
    let (model, _) = load("barge");
    let s = choose_support(&model).unwrap();
    let nodes = s.nodes();
    assert_eq!(nodes.len(), 3);
    let p: Vec<_> = nodes.iter().map(|&n| model.position(n).unwrap()).collect();
    // A aft and B forward on the centreline of the bottom, C off it; components 123/23/3
    assert!(p[0].x < 5.0 && p[1].x > 55.0, "{p:?}");
    assert!(p[0].y.abs() < 1e-9 && p[1].y.abs() < 1e-9, "{p:?}");
    assert!(p[2].y.abs() > 4.0, "{p:?}");
    assert!(p.iter().all(|q| q.z < 1.6), "{p:?}");
    let dofs: Vec<u8> = s.constraints.iter().map(|c| c.dof).collect();
    assert_eq!(dofs, vec![1, 2, 3, 2, 3, 3]);
    assert!(s.condition_number < 100.0, "{}", s.condition_number);
    // a pure force at the CG is carried in proportion to the lever arms: vertical
    // reactions of a weight W at the CG sum to W
    let r = s.reactions(
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::zeros(),
        nalgebra::Point3::new(30.0, 0.0, 2.0),
    );
    let vertical: f64 = s
        .constraints
        .iter()
        .zip(r)
        .filter(|(c, _)| c.dof == 3)
        .map(|(_, v)| v)
        .sum();
    assert!((vertical - 1.0).abs() < 1e-12, "{r:?}");
}

#[test]
fn collinear_support_is_refused() {
    let (model, _) = load("barge");
    // three grids on the keel line y = 0, z = 0
    let keel: Vec<u32> = model
        .nodes
        .iter()
        .filter(|n| n.position_model.y == 0.0 && n.position_model.z == 0.0)
        .map(|n| n.id)
        .take(3)
        .collect();
    let e = support_on(&model, [keel[0], keel[1], keel[2]]).unwrap_err();
    assert!(e.to_string().contains("collinear"), "{e}");
    assert!(support_on(&model, [keel[0], keel[0], keel[1]]).is_err());
    assert!(support_on(&model, [keel[0], keel[1], 99_999_999]).is_err());
}

const CD_DECK: &str = "\
CORD2R  7       0       0.      0.      0.      0.      0.      1.
        0.      1.      0.
GRID    1               0.      0.      0.      7
GRID    2               1.      0.      0.
GRID    3               0.      1.      0.
MAT1    1       2.1+11          0.3     7850.
PSHELL  1       1       0.01
CTRIA3  1       1       1       2       3
ENDDATA
";

#[test]
fn loads_on_grids_with_a_cd_frame_are_written_in_that_frame() {
    // CORD2R 7: local x = basic y, local y = −basic x, local z = basic z
    let dir = std::env::temp_dir().join(format!("seaload-loads-cd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model_path = dir.join("cd.bdf");
    std::fs::write(&model_path, CD_DECK).unwrap();
    let model = read_bdf(&model_path, &ReadOptions::default()).unwrap();
    let case = LoadCase {
        id: 1,
        name: "cd".into(),
        time_s: None,
        gravity_model_m_s2: Vector3::zeros(),
        nodal: vec![NodalLoad {
            node: 1,
            force_model_n: Vector3::new(1.0, 2.0, 3.0),
            moment_model_nm: Vector3::new(0.0, 5.0, 0.0),
        }],
    };
    let (cid, f, m) = in_node_frame(&model, &case.nodal[0]).unwrap();
    assert_eq!(cid, 7);
    assert!((f - Vector3::new(2.0, -1.0, 3.0)).norm() < 1e-12, "{f}");
    assert!((m - Vector3::new(5.0, 0.0, 0.0)).norm() < 1e-12, "{m}");
    let support =
        support_from_constraints(&model, &[(2, 1), (2, 2), (2, 3), (3, 1), (3, 3), (1, 3)])
            .unwrap();
    let mut bdf = Vec::new();
    let opts = BdfDeckOptions {
        bulk: BulkData::Include("cd.bdf"),
        inertia_relief: false,
        title: "cd",
        carry_moments: false,
    };
    write_bdf_deck(
        &model,
        std::slice::from_ref(&case),
        Some(&support),
        &opts,
        &mut bdf,
    )
    .unwrap();
    let text = String::from_utf8(bdf).unwrap();
    assert!(
        text.contains("FORCE*              1002               1               7             1.0"),
        "{text}"
    );
    std::fs::write(dir.join("loads.bdf"), &text).unwrap();
    // read back through seaload's BDF reader, which applies CID itself
    let back = read_load_cases(&dir.join("loads.bdf"), &model, &ReadOptions::default()).unwrap();
    let l = back.cases[0].nodal[0];
    assert!(
        (l.force_model_n - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-9,
        "{l:?}"
    );
    assert!(
        (l.moment_model_nm - Vector3::new(0.0, 5.0, 0.0)).norm() < 1e-9,
        "{l:?}"
    );
    assert_eq!(back.support.as_ref().map(Vec::len), Some(6));
    // INP: *TRANSFORM of the written model applies to *CLOAD; read back with seaload's INP reader
    let mut inp = Vec::new();
    let iopts = InpDeckOptions {
        model: InpModelData::Whole(seaload::inp::InpOptions::default()),
        carry_moments: false,
    };
    write_inp_deck(
        &model,
        std::slice::from_ref(&case),
        &support,
        &iopts,
        &mut inp,
    )
    .unwrap();
    std::fs::write(dir.join("loads.inp"), &inp).unwrap();
    let inp_model =
        seaload::inp::read_inp(&dir.join("loads.inp"), &ReadOptions::default()).unwrap();
    let back =
        read_load_cases(&dir.join("loads.inp"), &inp_model, &ReadOptions::default()).unwrap();
    let l = back.cases[0].nodal[0];
    assert!(
        (l.force_model_n - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-9,
        "{l:?}"
    );
    assert!(
        (l.moment_model_nm - Vector3::new(0.0, 5.0, 0.0)).norm() < 1e-9,
        "{l:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

// ---------------------------------------------------------------------------------------
// seaload check

fn seaload(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A balanced case and the same case with its largest bottom force removed (not at a
/// support grid).
fn balanced_and_unbalanced(
    model: &Model,
    mass: &MassModel,
    support: &Support,
) -> (LoadCase, LoadCase, NodalLoad) {
    let case = synthetic(model, mass);
    let mut bad = case.clone();
    bad.id = 2;
    bad.name = "unbalanced".into();
    let sup = support.nodes();
    let k = (0..bad.nodal.len())
        .filter(|&k| !sup.contains(&bad.nodal[k].node))
        .max_by(|&a, &b| {
            bad.nodal[a]
                .force_model_n
                .norm()
                .total_cmp(&bad.nodal[b].force_model_n.norm())
        })
        .unwrap();
    let removed = bad.nodal.remove(k);
    (case, bad, removed)
}

#[test]
fn check_passes_a_balanced_deck_and_fails_an_unbalanced_one() {
    let (model, mass) = load("barge");
    let support = choose_support(&model).unwrap();
    let (good, bad, removed) = balanced_and_unbalanced(&model, &mass, &support);
    let dir = std::env::temp_dir().join(format!("seaload-loads-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = dir.join("barge.bdf");
    std::fs::copy(fixture("barge"), &m).unwrap();
    let write = |cases: &[LoadCase], name: &str| {
        let mut f = std::fs::File::create(dir.join(name)).unwrap();
        let opts = BdfDeckOptions {
            bulk: BulkData::Include("barge.bdf"),
            inertia_relief: false,
            title: "t",
            carry_moments: true,
        };
        write_bdf_deck(&model, cases, Some(&support), &opts, &mut f).unwrap();
    };
    write(std::slice::from_ref(&good), "good.bdf");
    write(&[good.clone(), bad.clone()], "bad.bdf");
    let (code, out, err) = seaload(&[
        "check",
        m.to_str().unwrap(),
        dir.join("good.bdf").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["pass"], true);
    assert_eq!(j["support"]["source"], "deck");
    assert!(j["load_cases"][0]["imbalance_ratio"].as_f64().unwrap() < 1e-10);
    let (code, out, _) = seaload(&[
        "check",
        m.to_str().unwrap(),
        dir.join("bad.bdf").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 1, "{out}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &j["load_cases"][1];
    assert_eq!(c["pass"], false);
    // the missing force is what the supports take: its sum over the reactions
    let f = removed.force_model_n;
    let applied: Vec<f64> = (0..3)
        .map(|i| c["applied_force"][i].as_f64().unwrap())
        .collect();
    for i in 0..3 {
        assert!(
            (applied[i] + f[i]).abs() <= 1e-6 * f.norm(),
            "{applied:?} {f}"
        );
    }
    // bad input: exit 2 naming the file and line
    std::fs::write(
        dir.join("broken.bdf"),
        "SOL 101\nCEND\nSUBCASE 1\n  LOAD = x1\nBEGIN BULK\nENDDATA\n",
    )
    .unwrap();
    let (code, _, err) = seaload(&[
        "check",
        m.to_str().unwrap(),
        dir.join("broken.bdf").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("broken.bdf:4:10") && err.contains("LOAD"),
        "{err}"
    );
    let (code, _, err) = seaload(&[
        "check",
        m.to_str().unwrap(),
        dir.join("good.bdf").to_str().unwrap(),
        "--support",
        "1,2",
    ]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

// ---------------------------------------------------------------------------------------
// real solvers

use support::mesh::triangulated;
use support::solvers::{Solver, ccx_node_forces, mystran_spc_forces, run_dir, solver_or_skip};

/// Reactions from a solver, keyed (grid, component), against what `check` predicts.
fn compare(
    name: &str,
    solver: &str,
    predicted: &[CheckedCase],
    got: &[Vec<((u32, u8), f64)>],
    tol_balanced: f64,
) {
    assert_eq!(got.len(), predicted.len(), "{name} {solver}: cases");
    let s = predicted[0].totals.load_magnitude_n;
    let largest = got[0].iter().fold(0.0f64, |a, r| a.max(r.1.abs()));
    eprintln!(
        "{name} {solver}: balanced case, largest reaction {largest:.3e} N = {:.3e} of the load magnitude {s:.4e} N",
        largest / s
    );
    assert!(largest <= tol_balanced * s, "{name} {solver}: {:?}", got[0]);
    // the unbalanced case minus the balanced one: the removed force alone, which the
    // solver's own mass does not touch
    let mut worst: f64 = 0.0;
    let scale = predicted[1]
        .reactions
        .iter()
        .fold(0.0f64, |a, r| a.max(r.value_n.abs()));
    for r in &predicted[1].reactions {
        let find = |case: &Vec<((u32, u8), f64)>| {
            case.iter()
                .find(|x| x.0 == (r.node, r.dof))
                .map_or(0.0, |x| x.1)
        };
        let d = find(&got[1]) - find(&got[0]);
        let p = r.value_n
            - predicted[0]
                .reactions
                .iter()
                .find(|q| (q.node, q.dof) == (r.node, r.dof))
                .unwrap()
                .value_n;
        worst = worst.max((d - p).abs() / scale);
    }
    eprintln!(
        "{name} {solver}: unbalanced case, reactions vs check: worst difference {worst:.3e} of the largest reaction {scale:.4e} N"
    );
    assert!(
        predicted[1].max_reaction_ratio > 1e-4,
        "{name}: the unbalanced case is caught by check"
    );
    assert!(
        worst <= 1e-6,
        "{name} {solver}: {:?} vs {:?}",
        got[1],
        predicted[1].reactions
    );
}

fn solver_case(name: &str, mystran: bool, tol_mystran: f64, tol_ccx: f64) {
    solver_case_with(name, mystran, tol_mystran, tol_ccx, false)
}

/// With `triangulate`, MYSTRAN runs on the fixture with its quads split into triangles
/// (see the curved-fixture tests below).
fn solver_case_with(name: &str, mystran: bool, tol_mystran: f64, tol_ccx: f64, triangulate: bool) {
    solver_case_full(
        name,
        mystran,
        tol_mystran,
        tol_ccx,
        triangulate,
        false,
        true,
    )
}

/// A grid of the fixture's flat bottom plating away from any junction (only coplanar
/// shells around it, no beam: on the barge, the centre line between the longitudinals),
/// near a quarter of the length.
fn flat_plate_grid(model: &Model) -> u32 {
    use std::collections::HashMap;
    let zmin = model
        .nodes
        .iter()
        .map(|n| n.position_model.z)
        .fold(f64::INFINITY, f64::min);
    let (x0, x1) = model
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), n| {
            (a.min(n.position_model.x), b.max(n.position_model.x))
        });
    let mut flat: HashMap<u32, (bool, usize)> = HashMap::new();
    for e in &model.elements {
        let on_bottom = e
            .nodes
            .iter()
            .all(|&n| model.position(n).is_some_and(|p| (p.z - zmin).abs() < 1e-9));
        for &n in e.nodes.iter() {
            let v = flat.entry(n).or_insert((true, 0));
            v.0 &= e.kind.is_shell() && on_bottom;
            v.1 += 1;
        }
    }
    let pick = |fx: f64| {
        let target = x0 + fx * (x1 - x0);
        flat.iter()
            .filter(|(_, v)| v.0 && v.1 >= 4)
            .map(|(&n, _)| n)
            .min_by(|&a, &b| {
                let d = |n: u32| (model.position(n).unwrap().x - target).abs();
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            })
            .expect("a grid of flat plating")
    };
    pick(0.25)
}

/// `with_plate_moments`: both cases also carry a moment with all three components on a
/// flat bottom grid and its opposite on a grid of a longitudinal (a CBAR, stiff in every
/// rotation), so that the case stays balanced and a drilling moment (about the plating's
/// normal) and two bending ones reach the solver where only the plating can take them: a
/// moment the solver loses there shows in the support reactions. `carry`: the writers'
/// `carry_moments`.
fn solver_case_full(
    name: &str,
    mystran: bool,
    tol_mystran: f64,
    tol_ccx: f64,
    triangulate: bool,
    with_plate_moments: bool,
    carry: bool,
) {
    let (model, mass) = load(name);
    let support = choose_support(&model).unwrap();
    let (mut good, mut bad, _) = balanced_and_unbalanced(&model, &mass, &support);
    if with_plate_moments {
        let p = flat_plate_grid(&model);
        let q = model
            .elements
            .iter()
            .find(|e| e.kind == seaload::model::ElementKind::Bar)
            .map(|e| e.nodes[0])
            .expect("a CBAR");
        let m = Vector3::new(2.0e5, -3.0e5, 4.0e5);
        for case in [&mut good, &mut bad] {
            for (node, sign) in [(p, 1.0), (q, -1.0)] {
                case.nodal.push(NodalLoad {
                    node,
                    force_model_n: Vector3::zeros(),
                    moment_model_nm: m * sign,
                });
            }
            case.nodal = merge(std::mem::take(&mut case.nodal));
        }
    }
    let cases = [good, bad];
    let length = model_length_m(&model);
    let predicted: Vec<CheckedCase> = cases
        .iter()
        .map(|c| check_case(&model, &mass, c, &support, length).unwrap())
        .collect();
    assert!(predicted[0].imbalance_ratio < 1e-12 && predicted[0].max_reaction_ratio < 1e-12);
    // a folder of its own for every variant: the tests run side by side
    let variant = format!(
        "{}{}{}",
        if triangulate { "_triangles" } else { "" },
        if with_plate_moments {
            "_plate_moments"
        } else {
            ""
        },
        if carry { "" } else { "_uncarried" }
    );
    if mystran {
        let Some(exe) = solver_or_skip(Solver::Mystran, "loads") else {
            return;
        };
        let dir = run_dir(&format!("loads_mystran_{name}{variant}"));
        if triangulate {
            let mut f = std::fs::File::create(dir.join(format!("{name}.bdf"))).unwrap();
            seaload::bdf::write_bdf(
                &triangulated(&model),
                &mut f,
                seaload::bdf::FieldWidth::Large,
            )
            .unwrap();
        } else {
            std::fs::copy(fixture(name), dir.join(format!("{name}.bdf"))).unwrap();
        }
        let inc = format!("{name}.bdf");
        let opts = BdfDeckOptions {
            bulk: BulkData::Include(&inc),
            inertia_relief: false,
            title: name,
            carry_moments: carry,
        };
        let mut f = std::fs::File::create(dir.join("loads.bdf")).unwrap();
        write_bdf_deck(&model, &cases, Some(&support), &opts, &mut f).unwrap();
        drop(f);
        let rows = mystran_spc_forces(&exe, &dir, "loads.bdf").unwrap();
        let got: Vec<Vec<((u32, u8), f64)>> = rows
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
    } else {
        let Some(exe) = solver_or_skip(Solver::Ccx, "loads") else {
            return;
        };
        let dir = run_dir(&format!("loads_ccx_{name}{variant}"));
        let opts = InpDeckOptions {
            model: InpModelData::Whole(seaload::inp::InpOptions {
                nsm_as_density: true,
                calculix: true,
            }),
            carry_moments: carry,
        };
        let mut f = std::fs::File::create(dir.join("job.inp")).unwrap();
        let ground = write_inp_deck(&model, &cases, &support, &opts, &mut f).unwrap();
        drop(f);
        let rows = ccx_node_forces(&exe, &dir, GROUND_SET).unwrap();
        // RF of a ground node, along its spring's component, is the support reaction on
        // the structure (sign as check's)
        let got: Vec<Vec<((u32, u8), f64)>> = rows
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

// flat shells: the solvers' mass is seaload's, the balance is to round-off
#[test]
fn barge_cases_balance_in_mystran() {
    solver_case("barge", true, 1e-6, 1e-6);
}

#[test]
fn barge_cases_balance_in_calculix() {
    solver_case("barge", false, 1e-6, 1e-6);
}

// a moment on a flat plate: its two bending components go to the grid's rotations as
// MOMENT / *CLOAD 4-5, its drilling one (about the plating's normal) is spread as forces
// over the grid's shells (formats/loads.md, "Nodal moments")
#[test]
fn moments_on_a_flat_plate_balance_in_mystran() {
    solver_case_full("barge", true, 1e-6, 1e-6, false, true, true);
}

#[test]
fn moments_on_a_flat_plate_balance_in_calculix() {
    solver_case_full("barge", false, 1e-6, 1e-6, false, true, true);
}

/// The text of a caught panic.
fn panic_message(e: Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

/// Why the drilling moment is spread: written as a MOMENT card, MYSTRAN's AUTOSPC takes
/// it off the flat plating (the harness reads the AUTOSPC forces: the whole M_z = 4e5 N·m
/// is there, none reaches the structure). If a later MYSTRAN carries drilling moments,
/// this fails and the spread is no longer needed for it.
#[test]
fn mystran_loses_a_drilling_moment_written_as_a_moment() {
    if solver_or_skip(Solver::Mystran, "loads").is_none() {
        return;
    }
    let result = std::panic::catch_unwind(|| {
        solver_case_full("barge", true, 1e-6, 1e-6, false, true, false)
    });
    let message = match result {
        Ok(()) => panic!("MYSTRAN now carries a drilling moment on flat plating: see above"),
        Err(e) => panic_message(e),
    };
    assert!(
        message.contains("AUTOSPC took a force or moment") && message.contains("4.000000E+05"),
        "failed for another reason: {message}"
    );
}

// curved shells: MYSTRAN weighs warped quads by their projected area (≈1e-5 lighter),
// CalculiX's expanded shells are 5e-4..1.5e-3 lighter (formats/solvers.md): GRAV on the
// solver's mass leaves that difference of the weight to the supports.
//
// MYSTRAN's warped CQUAD4 does not keep moment equilibrium: on the Wigley hull and the
// frigate the total of its support reactions is the load's, but their split between the
// supports is off by 5.7e-4 (Wigley) and 5.1e-5 (frigate) of the largest reaction, and
// PARAM,K6ROT makes it worse; a rigid rotation is not free for a warped QUAD4 there. With
// the same quads split into two flat CTRIA3 each, MYSTRAN's reactions are the statics of
// the load to 1e-6. So on the curved fixtures MYSTRAN runs the triangulated deck.
#[test]
fn wigley_cases_balance_in_mystran() {
    solver_case_with("wigley", true, 2e-5, 0.0, true);
}

#[test]
fn wigley_cases_balance_in_calculix() {
    solver_case("wigley", false, 0.0, 2e-3);
}

#[test]
fn frigate_cases_balance_in_mystran() {
    solver_case_with("frigate", true, 2e-5, 0.0, true);
}

#[test]
fn frigate_cases_balance_in_calculix() {
    solver_case("frigate", false, 0.0, 2e-3);
}

/// The evidence for the triangulated MYSTRAN decks above: on the Wigley hull's own warped
/// quads MYSTRAN's reactions to a single force miss its statics by more than 1e-4, while
/// their total is right. If a later MYSTRAN fixes its QUAD4 this fails, and the curved
/// fixtures can run on their own quads.
#[test]
fn mystran_warped_quads_miss_moment_equilibrium() {
    let result = std::panic::catch_unwind(|| solver_case("wigley", true, 2e-5, 0.0));
    if solver_or_skip(Solver::Mystran, "loads").is_none() {
        return;
    }
    let message = match result {
        Ok(()) => panic!("MYSTRAN now balances the Wigley hull's warped quads: see above"),
        Err(e) => panic_message(e),
    };
    assert!(
        message.contains("wigley MYSTRAN"),
        "failed for another reason: {message}"
    );
}
