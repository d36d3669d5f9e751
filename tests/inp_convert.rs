//! The INP reader and BDF ⇄ INP conversion: round trips keep mass, CG and inertia to
//! 1e-9 relative and the node/element counts exactly; converted decks run in the real
//! solvers (the INP in CalculiX, the BDF in MYSTRAN) under gravity on a 3-2-1 support,
//! and the total reaction equals the weight seaload computes.
//!
//! The solver tests need MYSTRAN and CalculiX (`SEALOAD_MYSTRAN` / `SEALOAD_CCX`, else
//! `mystran` / `ccx` on PATH). When one is missing they print that they were not run and
//! return; when `CI` is set they fail instead. `.ci/run` installs both.

mod support;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use seaload::bdf::{FieldWidth, ReadOptions, read_bdf, read_bdf_bytes, write_bdf};
use seaload::inp::{InpOptions, read_inp, read_inp_bytes, write_inp_with};
use seaload::model::Model;
use seaload::model::mass::{MassProperties, mass_model};
use seaload::units::UnitSystem;
use support::solvers::{Solver, ccx_gravity, choose_321, mystran_gravity, run_dir, solver_or_skip};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

fn opts(units: UnitSystem) -> ReadOptions {
    ReadOptions {
        units,
        ..Default::default()
    }
}

fn to_inp(m: &Model, nsm_as_density: bool) -> Vec<u8> {
    let mut buf = Vec::new();
    let o = InpOptions {
        nsm_as_density,
        calculix: false,
    };
    write_inp_with(m, &mut buf, o).unwrap();
    buf
}

fn to_calculix(m: &Model) -> Vec<u8> {
    let mut buf = Vec::new();
    let o = InpOptions {
        nsm_as_density: true,
        calculix: true,
    };
    write_inp_with(m, &mut buf, o).unwrap();
    buf
}

fn read_inp_text(buf: &[u8], units: UnitSystem) -> Model {
    match read_inp_bytes("converted.inp", buf, &opts(units)) {
        Ok(m) => m,
        Err(e) => panic!("{e}\n{}", String::from_utf8_lossy(buf)),
    }
}

fn to_bdf(m: &Model) -> Model {
    let mut buf = Vec::new();
    write_bdf(m, &mut buf, FieldWidth::Large).unwrap();
    match read_bdf_bytes("converted.bdf", &buf, &opts(m.units)) {
        Ok(m) => m,
        Err(e) => panic!("{e}\n{}", String::from_utf8_lossy(&buf)),
    }
}

fn mass(m: &Model) -> MassProperties {
    mass_model(m).unwrap().properties()
}

fn assert_same_mass(a: &MassProperties, b: &MassProperties, tol: f64, what: &str) {
    let rel = (a.total - b.total).abs() / a.total;
    assert!(
        rel <= tol,
        "{what}: mass {} vs {} ({rel:e})",
        a.total,
        b.total
    );
    let size = a.cg_model.coords.norm().max(1.0);
    let d = (a.cg_model - b.cg_model).norm() / size;
    assert!(
        d <= tol,
        "{what}: CG {} vs {} ({d:e})",
        a.cg_model,
        b.cg_model
    );
    let di = (a.inertia_cg_model - b.inertia_cg_model).norm() / a.inertia_cg_model.norm();
    assert!(
        di <= tol,
        "{what}: inertia {} vs {} ({di:e})",
        a.inertia_cg_model,
        b.inertia_cg_model
    );
}

fn counts(m: &Model) -> (usize, std::collections::BTreeMap<String, usize>, usize) {
    (m.nodes.len(), m.element_counts(), m.point_masses.len())
}

/// A deck with what conversion must carry: shells of two properties with offsets and
/// non-structural mass (PSHELL NSM and an NSM1 card), beams of a library shape and of
/// general constants with orientation vectors, a rod, CONM2s with and without offset and
/// inertia, an RBE2, a nodal frame.
const CARRY: &str = "\
SOL 101
CEND
NSM = 7
BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
GRID,3,,4.,0.,0.
GRID,4,,0.,3.,0.
GRID,5,,2.,3.,0.5
GRID,6,,4.,3.,0.
GRID,7,,0.,0.,2.
GRID,8,,4.,0.,2.,2
CORD2R,2,,0.,0.,0.,0.,0.,1.,
,0.7071068,0.7071068,0.
CQUAD4,1,1,1,2,5,4
CQUAD4,2,1,2,3,6,5,,0.005
CTRIA3,3,2,1,2,7
CTRIA3,4,2,2,8,7
PSHELL,1,1,0.012,1,,1,,3.5
PSHELL,2,1,0.008,1,,1
CBAR,10,3,4,5,0.,0.,1.
CBAR,11,3,5,6,0.,0.,1.
PBARL,3,1,,I
,0.3,0.15,0.15,0.01,0.012,0.012
CBAR,12,4,1,4,1.,0.,0.
PBAR,4,1,0.004,2.e-6,3.e-6,1.e-7,2.0
CROD,13,5,7,8
PROD,5,1,0.001
MAT1,1,2.1+11,,0.3,7850.
CONM2,20,5,,250.,0.,0.,1.5
,10.,1.,20.,2.,3.,30.
CONM2,21,3,,80.
RBE2,30,6,123456,3
NSM1,7,ELEMENT,1.5,1,THRU,3
ENDDATA
";

#[test]
fn bdf_inp_bdf_round_trip_keeps_mass_and_counts() {
    for units in [UnitSystem::M_KG_S, UnitSystem::MM_T_S] {
        let text = if units == UnitSystem::M_KG_S {
            CARRY.to_string()
        } else {
            // the same structure in mm-t-s
            CARRY
                .replace("2.1+11", "2.1+5")
                .replace(",7850.", ",7.85-9")
        };
        let a = read_bdf_bytes("carry.bdf", text.as_bytes(), &opts(units)).unwrap();
        // in mm the lengths are 1000 times smaller in SI: compare like with like
        for nsm_as_density in [false, true] {
            let inp = to_inp(&a, nsm_as_density);
            let b = read_inp_text(&inp, units);
            let c = to_bdf(&b);
            let ma = mass(&a);
            assert_same_mass(&ma, &mass(&b), 1e-9, "BDF → INP");
            assert_same_mass(&ma, &mass(&c), 1e-9, "BDF → INP → BDF");
            assert_eq!(counts(&a), counts(&b), "BDF → INP counts");
            assert_eq!(counts(&a), counts(&c), "BDF → INP → BDF counts");
            // the offset CONM2 comes back as one, on its grid
            let pm = c.point_masses.iter().find(|p| p.id == 20).unwrap();
            assert_eq!(pm.node, 5);
            // nodal frames survive
            assert_ne!(c.node(8).unwrap().cd, 0);
        }
    }
}

#[test]
fn fixtures_round_trip() {
    for name in ["demo.bdf", "all_cards.bdf"] {
        let a = read_bdf(&fixture(name), &ReadOptions::default()).unwrap();
        let b = read_inp_text(&to_inp(&a, false), a.units);
        if name == "demo.bdf" {
            let c = to_bdf(&b);
            let (ma, mc) = (mass(&a), mass(&c));
            assert_same_mass(&ma, &mass(&b), 1e-9, name);
            assert_same_mass(&ma, &mc, 1e-9, name);
            assert_eq!(counts(&a), counts(&c), "{name}");
            // the CalculiX flavour has no rotary inertia, the same mass and CG
            let mx = mass(&read_inp_text(&to_calculix(&a), a.units));
            assert!((mx.total - ma.total).abs() <= 1e-9 * ma.total);
            assert!((mx.cg_model - ma.cg_model).norm() <= 1e-9 * ma.cg_model.coords.norm());
        } else {
            // all_cards has what INP cannot say (offsets, CONM1, CMASS2, pyramids): the
            // writer refuses it, naming each card kind with its file, line and column
            let mut buf = Vec::new();
            let report = write_inp_with(&a, &mut buf, InpOptions::default()).unwrap();
            for needle in [
                "all_cards.bdf:84:1: CONM1 902: CONM1 mass matrices",
                "all_cards.bdf:59:1: CPYRAM 17: pyramid elements",
                "all_cards.bdf:87:1: CMASS2 903: CMASS2 scalar masses",
                "all_cards.bdf:47:1: CBAR 8: bar and beam end offsets",
            ] {
                assert!(
                    report.refused.iter().any(|l| l.contains(needle)),
                    "{needle:?} not in {:#?}",
                    report.refused
                );
            }
        }
    }
}

/// Every deck in ../shared/real-decks/pynastran_abaqus is read; counts against an
/// independent count of the data lines, and pyNastran 1.4.1's Abaqus reader for nodes.
#[test]
#[cfg_attr(
    not(shared_decks),
    ignore = "needs ../shared/real-decks (laid beside the checkout in CI); not run here"
)]
fn real_abaqus_decks_are_read() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/real-decks/pynastran_abaqus");
    assert!(dir.is_dir(), "{} is missing", dir.display());
    // (file, nodes (pyNastran 1.4.1 where it agrees with a count of *NODE data lines),
    //  elements by kind, unsupported keywords that must be named)
    type Expected<'a> = (&'a str, usize, &'a [(&'a str, usize)], &'a [&'a str]);
    let expected: [Expected; 6] = [
        ("b31h.inp", 21, &[("CBAR", 20)], &["*STEP"]),
        (
            "force_cquad4.inp",
            4,
            &[("CQUAD4", 1)],
            &["*STEP", "*EXPANSION"],
        ),
        ("grav_chexa8.inp", 8, &[("CHEXA", 1)], &["*STEP"]),
        (
            "in.inp",
            341,
            &[("CQUAD8", 100)],
            &["*STEP", "*ORIENTATION"],
        ),
        (
            "single_block.inp",
            16,
            &[("CHEXA", 2)],
            &["*STEP", "*USER MATERIAL"],
        ),
        // pyNastran reports 701 nodes: the file has 702 *NODE data lines
        ("test_xform.inp", 702, &[("CBAR", 700)], &["*STEP"]),
    ];
    for (file, nodes, elements, unsupported) in expected {
        let m = match read_inp(&dir.join(file), &ReadOptions::default()) {
            Ok(m) => m,
            Err(e) => panic!("{file}: {e}"),
        };
        assert_eq!(m.nodes.len(), nodes, "{file} nodes");
        for (kind, n) in elements {
            assert_eq!(m.element_counts().get(*kind), Some(n), "{file} {kind}");
        }
        for u in unsupported {
            assert!(
                m.unsupported.contains_key(*u),
                "{file}: {u} not named: {:?}",
                m.unsupported
            );
        }
        mass_model(&m).unwrap();
    }
    // single_block: two instances, the second translated by 2 in x; 8 + 8 nodes
    let m = read_inp(&dir.join("single_block.inp"), &ReadOptions::default()).unwrap();
    let xs: Vec<f64> = m.nodes.iter().map(|n| n.position_model.x).collect();
    let max = xs.iter().cloned().fold(f64::MIN, f64::max);
    assert!((max - 3.0).abs() < 1e-12, "max x {max}");
    // test_xform: the nodes given in a cylindrical *SYSTEM land where the cartesian ones
    // they connect to are (element 700's two nodes are 0.1 mm–1 m apart, not kilometres)
    let m = read_inp(&dir.join("test_xform.inp"), &ReadOptions::default()).unwrap();
    let n = m.node(241).unwrap();
    assert!(n.cp != 0);
    assert!(n.position_model.coords.norm() < 1e4, "{}", n.position_model);
    assert!(
        m.nodes.iter().any(|n| n.cd != 0),
        "*TRANSFORM gives nodal frames"
    );
}

fn weight_error(reaction: [f64; 3], mass_kg: f64, g: [f64; 3]) -> f64 {
    let w = Vector3::from(g) * mass_kg;
    (Vector3::from(reaction) + w).norm() / w.norm()
}

/// The converted CARRY deck (shells, beams, a rod, offset masses on *RIGID BODY, NSM as
/// density) in CalculiX, and converted back to BDF in MYSTRAN: the total reaction equals
/// seaload's weight.
#[test]
fn converted_decks_run_in_calculix_and_mystran() {
    let a = read_bdf_bytes("carry.bdf", CARRY.as_bytes(), &ReadOptions::default()).unwrap();
    let g = [0.0, 0.0, -9.81];
    let nodes: Vec<(u32, [f64; 3])> = a
        .nodes
        .iter()
        .map(|n| (n.id, n.position_model.into()))
        .collect();
    let support = choose_321(&nodes).unwrap();
    if let Some(ccx) = solver_or_skip(Solver::Ccx, "converted_decks_run_in_calculix_and_mystran") {
        let dir = run_dir("inp_convert_ccx");
        let inp = dir.join("carry.inp");
        // the harness supports in the basic frame: no nodal frames here. CalculiX 2.20
        // finds the system singular with a truss or a *RIGID BODY between shell nodes
        // (it expands shells into solids and ties the nodes through knots), so those are
        // left out of its deck; the offset masses' ties (one shell node each) stay. Its
        // quad 1 is made flat: CalculiX weighs the expanded solid of a strongly warped
        // quad (0.5 m out of plane over 2 m × 3 m) 0.4 % off the bilinear surface's
        // ρ·t·area, which seaload and MYSTRAN both use.
        let text: String = CARRY
            .lines()
            .filter(|l| !l.starts_with("CROD") && !l.starts_with("PROD") && !l.starts_with("RBE2"))
            .map(|l| {
                format!(
                    "{}\n",
                    if l == "GRID,5,,2.,3.,0.5" {
                        "GRID,5,,2.,3.,0."
                    } else {
                        l
                    }
                )
            })
            .collect();
        let mut basic =
            read_bdf_bytes("carry_ccx.bdf", text.as_bytes(), &ReadOptions::default()).unwrap();
        basic.nodes.iter_mut().for_each(|n| n.cd = 0);
        let total = mass(&basic).total;
        std::fs::write(&inp, to_calculix(&basic)).unwrap();
        let r = ccx_gravity(&ccx, &inp, &support, g, &dir).unwrap();
        let err = weight_error(r, total, g);
        assert!(
            err < 1e-6,
            "CalculiX reaction {r:?} vs weight {} ({err:e})",
            total * 9.81
        );
    }
    if let Some(mystran) = solver_or_skip(
        Solver::Mystran,
        "converted_decks_run_in_calculix_and_mystran",
    ) {
        let dir = run_dir("inp_convert_mystran");
        // BDF → INP → BDF, NSM folded into densities (MYSTRAN ignores NSM1)
        // MYSTRAN prints no SPC force totals when grids have output frames: none here.
        // Quad 1 flat, as for CalculiX: MYSTRAN weighs the warped quad 0.2 % under
        // ρ·t·area of its bilinear surface (it appears to use a projected area)
        let text = CARRY.replace("GRID,5,,2.,3.,0.5", "GRID,5,,2.,3.,0.");
        let mut basic =
            read_bdf_bytes("flat.bdf", text.as_bytes(), &ReadOptions::default()).unwrap();
        basic.nodes.iter_mut().for_each(|n| n.cd = 0);
        let total = mass(&basic).total;
        let b = read_inp_text(&to_inp(&basic, true), a.units);
        let bdf = dir.join("carry.bdf");
        let mut buf = Vec::new();
        write_bdf(&b, &mut buf, FieldWidth::Large).unwrap();
        std::fs::write(&bdf, buf).unwrap();
        let r = mystran_gravity(&mystran, &bdf, &support, g, &dir).unwrap();
        let err = weight_error(r, total, g);
        assert!(
            err < 1e-6,
            "MYSTRAN reaction {r:?} vs weight {} ({err:e})",
            total * 9.81
        );
    }
}

/// A deck in inches whose masses are entered in lbm (`PARAM,WTMASS,0.00259`): seaload
/// reads its masses times WTMASS (in lbf·s²/in), and the INP it converts to, which has
/// no WTMASS, must weigh the same. Before the fix the INP carried the raw lbm values and
/// weighed 1/0.00259 = 386 times too much.
#[test]
fn wtmass_deck_converts_to_inp_with_the_same_mass() {
    const WTMASS: &str = "\
BEGIN BULK
PARAM,WTMASS,0.00259
GRID,1,,0.,0.,0.
GRID,2,,40.,0.,0.
GRID,3,,40.,30.,0.
GRID,4,,0.,30.,0.
GRID,5,,0.,0.,20.
CQUAD4,1,1,1,2,3,4
PSHELL,1,1,0.25,1,,1,,0.001
MAT1,1,3.0+7,,0.3,0.283
CBAR,2,2,1,5,1.,0.,0.
PBAR,2,1,2.0,1.,1.,1.,0.01
CONM2,3,3,,100.,0.,0.,5.
,10.,0.,10.,0.,0.,10.
ENDDATA
";
    let units = UnitSystem::IN_LBF_S;
    let a = read_bdf_bytes("wtmass.bdf", WTMASS.as_bytes(), &opts(units)).unwrap();
    // the expected mass by hand, in lbm, then × WTMASS and the SI value of lbf·s²/in:
    // plate 40·30·(0.283·0.25 + 0.001) = 86.1, bar 20·(0.283·2 + 0.01) = 11.52, CONM2 100
    let lbm = 40.0 * 30.0 * (0.283 * 0.25 + 0.001) + 20.0 * (0.283 * 2.0 + 0.01) + 100.0;
    let expected = lbm * 0.00259 * units.mass_kg;
    let ma = mass(&a);
    assert!(
        (ma.total - expected).abs() <= 1e-12 * expected,
        "BDF mass {} kg, by hand {expected} kg",
        ma.total
    );
    for nsm_as_density in [false, true] {
        let b = read_inp_text(&to_inp(&a, nsm_as_density), units);
        assert_same_mass(&ma, &mass(&b), 1e-9, "WTMASS BDF → INP");
        assert_eq!(counts(&a), counts(&b));
    }
    let b = read_inp_text(&to_calculix(&a), units);
    let mb = mass(&b);
    assert!((mb.total - ma.total).abs() <= 1e-9 * ma.total);
}

/// Keywords with their blanks left out or doubled (`*ENDSTEP`, `*SHELLSECTION`,
/// `*Beam  Section`), as CalculiX's test decks write them (pendel.inp, swing.inp), and a
/// rectangular beam section with one dimension, which CalculiX reads as a square.
#[test]
fn keywords_ignore_blanks_and_rect_with_one_dimension_is_a_square() {
    const DECK: &str = "\
*NODE
1, 0., 0., 0.
2, 2., 0., 0.
3, 2., 3., 0.
4, 0., 3., 0.
*ELEMENT, TYPE=B31, ELSET=BEAM
10, 1, 2
*ELEMENT, TYPE=S4, ELSET=PLATE
20, 1, 2, 3, 4
*MATERIAL, NAME=EL
*DENSITY
7800.
*ELASTIC
2.1E11, 0.3
*Beam  Section, ELSET=BEAM, MATERIAL=EL, SECTION=RECT
0.1
0., 0., 1.
*SHELLSECTION, ELSET=PLATE, MATERIAL=EL, OFFSET=TOPSURFACE
0.01
*STEP
*STATIC
*CLOAD
2, 3, 1.
*ENDSTEP
*STEP
*STATIC
*End   Step
";
    let m = read_inp_text(DECK.as_bytes(), UnitSystem::M_KG_S);
    // beam: 7800 · 0.1² · 2 = 156; plate: 7800 · 0.01 · 6 = 468
    let total = mass(&m).total;
    assert!(
        (total - (156.0 + 468.0)).abs() <= 1e-9 * total,
        "mass {total}"
    );
    // the offset is read from the blank-free value: half the thickness
    let plate = m.elements.iter().find(|e| e.id == 20).unwrap();
    match &plate.data {
        seaload::model::ElementData::Shell(s) => assert_eq!(s.zoffs, Some(0.005)),
        other => panic!("{other:?}"),
    }
    assert_eq!(m.unsupported.get("*STEP"), Some(&2), "{:?}", m.unsupported);
}

/// Line elements INP has no card for, and a shell of its own thickness (GA (0,0,0),
/// GB (2,0,0) for the bends, as in tests/bdf_reader.rs `cbend_mass_along_its_arc`):
/// four CBENDs (GEOM 1–4; a general PBEND, a pipe with NSM, one with THETAB), a CONROD
/// with its own area and NSM, a PBEAM whose area and NSM taper (mass per length 10.1 +
/// 10.2 s over its 2 m), a PBEAM whose second moments taper but not its mass, and a
/// CQUAD4 whose corner thicknesses are all 0.02 (its PSHELL says 0.01).
const LINES: &str = "\
BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
GRID,3,,1.,1.,0.
GRID,4,,0.,0.,2.
GRID,5,,2.,0.,2.
CBEND,1,1,1,2,1.,1.,0.,2
CBEND,2,2,1,2,0.,0.,1.,3
CBEND,3,3,1,2,0.,-1.,0.,4
CBEND,4,1,1,2,3,,,1
PBEND,1,1,0.01,1.e-6,1.e-6,2.e-6
PBEND,2,1,1,0.05,0.01,,1.0
,,,0.5
PBEND,3,1,0.02,1.e-6,1.e-6,2.e-6,,60.
,,,,,,,,
,,,0.2
CONROD,10,2,4,1,0.003,1.e-7,,0.25
CBAR,11,11,1,4,1.,0.,0.
PBEAM,11,1,0.01,1.e-5,2.e-5,,3.e-5,0.1
,,,,,,,,
,NO,1.,0.02,3.e-5,4.e-5,,5.e-5,0.3
CBAR,12,12,4,5,0.,1.,0.
PBEAM,12,1,0.01,1.e-5,2.e-5,,3.e-5
,,,,,,,,
,NO,1.,0.01,3.e-5,4.e-5,,5.e-5
CQUAD4,20,20,1,2,5,4
,,,0.02,0.02,0.02,0.02
PSHELL,20,1,0.01,1
MAT1,1,2.1+11,,0.3,1000.
ENDDATA
";

/// The mass of LINES by hand: (kg, centroid).
fn lines_by_hand() -> Vec<(f64, [f64; 3])> {
    use std::f64::consts::PI;
    let s2 = 2f64.sqrt();
    // the tapered bar: ∫ μ = 2 (10.1 + 10.2/2), ∫ s μ = 2 (10.1/2 + 10.2/3)
    let (m0, m1) = (2.0 * (10.1 + 5.1), 2.0 * (10.1 / 2.0 + 10.2 / 3.0));
    vec![
        (10.0 * s2 * PI / 2.0, [1.0, 4.0 / PI - 1.0, 0.0]),
        ((PI + 0.5) * PI, [1.0, 0.0, 2.0 / PI]),
        (
            20.2 * 2.0 * PI / 3.0,
            [1.0, -2.0 * (3.0 / PI - 3f64.sqrt() / 2.0), 0.0],
        ),
        (10.0 * s2 * PI / 2.0, [1.0, -(4.0 / PI - 1.0), 0.0]),
        (3.25 * 2.0 * s2, [1.0, 0.0, 1.0]),
        (m0, [0.0, 0.0, 2.0 * m1 / m0]),
        (20.0, [1.0, 0.0, 2.0]),
        (1000.0 * 0.02 * 4.0, [1.0, 0.0, 1.0]),
    ]
}

fn mass_and_cg(parts: &[(f64, [f64; 3])]) -> (f64, [f64; 3]) {
    let total: f64 = parts.iter().map(|p| p.0).sum();
    let cg = [0, 1, 2].map(|k| parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / total);
    (total, cg)
}

/// CONROD, CBEND arcs, tapered beams and uniform corner thicknesses go into INP with the
/// model's mass and CG (1e-9; here 1e-12 of the mass by hand): a CONROD as a truss with a
/// section of its own, each CBEND as a chain of straight B31 beams whose inner nodes sit
/// where the chain's centroid is the arc's and whose mass per length makes up the
/// difference in length, the tapered beam as two uniform halves with its mass and first
/// moment, the beam tapered in stiffness only as its mean section, the quad with a
/// section of its own thickness. Before, the writer left CONROD and PBEND sections out
/// (14 % of this deck's mass) and wrote PBEAMs with stations and corner thicknesses as
/// if they were not there.
#[test]
fn conrod_cbend_tapered_beams_and_corner_thickness_keep_their_mass_in_inp() {
    let a = read_bdf_bytes("lines.bdf", LINES.as_bytes(), &ReadOptions::default()).unwrap();
    let (total, cg) = mass_and_cg(&lines_by_hand());
    let ma = mass(&a);
    assert!(
        (ma.total - total).abs() <= 1e-12 * total,
        "{} vs {total}",
        ma.total
    );
    for nsm_as_density in [false, true] {
        let mut buf = Vec::new();
        let o = InpOptions {
            nsm_as_density,
            calculix: false,
        };
        let report = write_inp_with(&a, &mut buf, o).unwrap();
        assert!(report.refused.is_empty(), "{:?}", report.refused);
        let b = read_inp_text(&buf, a.units);
        let mb = mass(&b);
        let rel = (mb.total - total).abs() / total;
        let d = (0..3)
            .map(|k| (mb.cg_model[k] - cg[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        eprintln!(
            "LINES → INP (nsm_as_density {nsm_as_density}): mass {} (by hand {total}, rel. {rel:.1e}), CG off by {d:.1e} m; {} nodes and {} elements added",
            mb.total, report.added_nodes, report.added_elements
        );
        assert!(rel <= 1e-12, "mass {} vs {total} by hand", mb.total);
        assert!(d <= 1e-12, "CG {} vs {cg:?} by hand", mb.cg_model);
        // 90°, 180°, 60° and 90° arcs in segments of at most 15°: 6, 12, 4 and 6; the
        // tapered bar in two
        assert_eq!(report.added_elements, 5 + 11 + 3 + 5 + 1);
        assert_eq!(report.added_nodes, report.added_elements);
        assert_eq!(b.nodes.len(), a.nodes.len() + report.added_nodes);
        assert_eq!(b.elements.len(), a.elements.len() + report.added_elements);
        // the CONROD is a rod of its own section; no negative non-structural mass
        let rod = b.element(10).unwrap();
        assert_eq!(rod.kind, seaload::model::ElementKind::Rod);
        let text = String::from_utf8_lossy(&buf);
        for block in text.split("*NONSTRUCTURAL MASS").skip(1) {
            let v: f64 = block.lines().nth(1).unwrap().trim().parse().unwrap();
            assert!(v >= 0.0, "negative NSM {v}");
        }
        assert!(
            report
                .lost
                .iter()
                .any(|l| l.contains("CBEND arcs written as chains")),
            "{:?}",
            report.lost
        );
        // back to BDF: the same mass and CG again
        let c = to_bdf(&b);
        let mc = mass(&c);
        assert!((mc.total - total).abs() <= 1e-12 * total);
        assert!((mc.cg_model - ma.cg_model).norm() <= 1e-12);
    }
}

/// Runs `bdf` converted for CalculiX under gravity on a 3-2-1 support of the nodes its
/// elements use: CalculiX's element mass (EMAS) and the reaction against seaload's mass.
fn calculix_weighs(ccx: &Path, name: &str, bdf: &str) -> (f64, f64, f64) {
    let a = read_bdf_bytes("ccx.bdf", bdf.as_bytes(), &ReadOptions::default()).unwrap();
    let total = mass(&a).total;
    let dir = run_dir(name);
    let inp = dir.join(format!("{name}.inp"));
    let mut buf = Vec::new();
    let o = InpOptions {
        nsm_as_density: true,
        calculix: true,
    };
    let report = write_inp_with(&a, &mut buf, o).unwrap();
    assert!(report.refused.is_empty(), "{:?}", report.refused);
    std::fs::write(&inp, &buf).unwrap();
    // the support on the structure's nodes (a grid that only orients is not one)
    let nodes: Vec<(u32, [f64; 3])> = a
        .nodes
        .iter()
        .filter(|n| a.elements.iter().any(|e| e.nodes.contains(&n.id)))
        .map(|n| (n.id, n.position_model.into()))
        .collect();
    let support = choose_321(&nodes).unwrap();
    let g = [0.0, 0.0, -9.81];
    let r = ccx_gravity(ccx, &inp, &support, g, &dir).unwrap();
    let theirs = support::solvers::ccx_element_mass(&dir).unwrap();
    (total, theirs, weight_error(r, total, g))
}

/// LINES written for CalculiX and run under gravity: its own element mass (EMAS, printed
/// to 7 digits) of the CBEND chains and the tapered halves is seaload's, and the
/// reaction is their weight. The CBEND chains are written in segments of up to 45° for
/// CalculiX: with 15° segments it averaged the section directions at the joints and
/// weighed the chains 0.75 % light (22.04 kg of 22.21 for CBEND 1). The quad and the
/// CONROD are left out of that deck (CalculiX 2.20 mishandles a truss joined to shell
/// or beam nodes: the reaction came out 6 % short with the CONROD joined to the beams)
/// and the CONROD is run on its own, in a tetrahedron of CONRODs.
#[test]
fn conrod_cbend_and_tapered_beams_weigh_the_same_in_calculix() {
    let Some(ccx) = solver_or_skip(
        Solver::Ccx,
        "conrod_cbend_and_tapered_beams_weigh_the_same_in_calculix",
    ) else {
        return;
    };
    let beams: String = LINES
        .lines()
        .filter(|l| {
            !l.starts_with("CQUAD4") && !l.starts_with(",,,0.02") && !l.starts_with("CONROD")
        })
        .map(|l| format!("{l}\n"))
        .collect();
    const TRUSSES: &str = "\
BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
GRID,3,,0.,3.,0.
GRID,4,,0.,0.,1.5
CONROD,1,1,2,1,0.003,,,0.25
CONROD,2,2,3,1,0.003,,,0.25
CONROD,3,3,1,1,0.003,,,0.25
CONROD,4,1,4,1,0.002
CONROD,5,2,4,1,0.002
CONROD,6,3,4,1,0.002,,,1.5
MAT1,1,2.1+11,,0.3,1000.
ENDDATA
";
    for (name, deck) in [("lines_beams", beams.as_str()), ("conrods", TRUSSES)] {
        let (ours, theirs, err) = calculix_weighs(&ccx, name, deck);
        eprintln!(
            "{name}: CalculiX element mass {theirs} kg, seaload {ours} kg (rel. {:.1e}); reaction vs weight {err:.1e}",
            (theirs - ours).abs() / ours
        );
        assert!(
            (theirs - ours).abs() <= 1e-6 * ours,
            "{name}: CalculiX element mass {theirs} vs seaload {ours}"
        );
        assert!(err < 1e-6, "{name}: CalculiX reaction vs weight {err:e}");
    }
}
