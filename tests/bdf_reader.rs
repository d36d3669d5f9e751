//! Integration tests of the BDF reader: formats, numbers, INCLUDE, errors, units, mass,
//! and the read → write → read round trip. Expected values are worked out by hand in
//! the comments.

use std::path::Path;

use approx::assert_relative_eq;
use seaload::bdf::{FieldWidth, ReadOptions, read_bdf, read_bdf_bytes, write_bdf};
use seaload::model::mass::mass_model;
use seaload::model::{ElementKind, Model};
use seaload::units::UnitSystem;

fn read(text: &str) -> Model {
    match read_bdf_bytes("test.bdf", text.as_bytes(), &ReadOptions::default()) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

fn error(text: &str) -> String {
    match read_bdf_bytes("test.bdf", text.as_bytes(), &ReadOptions::default()) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

const PLATE_TAIL: &str =
    "PSHELL  1       1       .01\nMAT1    1       2.1+11          .3      7850.\n";

#[test]
fn small_large_free_and_tab_formats_give_the_same_grid() {
    let decks = [
        "GRID    7       0       1.5     -2.     3.25\n",
        "GRID*   7               0               1.5             -2.\n*       3.25\n",
        "GRID,7,0,1.5,-2.,3.25\n",
        "grid\t7\t0\t1.5\t-2.\t3.25\n",
        "GRID*,7,0,1.5,-2.\n*,3.25\n",
    ];
    for d in decks {
        let m = read(d);
        let p = m.node(7).unwrap().position_model;
        assert_eq!([p.x, p.y, p.z], [1.5, -2.0, 3.25], "{d:?}");
    }
}

#[test]
fn continuation_by_marker_by_blank_field_and_free_long_line() {
    // CORD2R origin (1,0,0), z axis towards (1,0,1), xz plane through (2,0,0): a shift by 1 in x
    let decks = [
        "CORD2R  3               1.      0.      0.      1.      0.      1.      +C1\n+C1     2.      0.      0.\nGRID    1       3       1.      2.      3.\n",
        "CORD2R  3               1.      0.      0.      1.      0.      1.\n        2.      0.      0.\nGRID    1       3       1.      2.      3.\n",
        "CORD2R,3,,1.,0.,0.,1.,0.,1.,2.,0.,0.\nGRID,1,3,1.,2.,3.\n",
        "CORD2R,3,,1.,0.,0.,1.,0.,1.\n$ a comment between continuation lines\n,2.,0.,0.\nGRID,1,3,1.,2.,3.\n",
    ];
    for d in decks {
        let m = read(d);
        let p = m.node(1).unwrap().position_model;
        assert_relative_eq!(p.x, 2.0, epsilon = 1e-12);
        assert_relative_eq!(p.y, 2.0, epsilon = 1e-12);
        assert_relative_eq!(p.z, 3.0, epsilon = 1e-12);
    }
}

#[test]
fn executive_and_case_control_are_skipped_and_enddata_ends() {
    let m = read(
        "SOL 101\nCEND\nTITLE = x\nSUBCASE 1\n  LOAD = 1\nBEGIN BULK\nGRID    1       0       0.      0.      0.\nGRID,2\nENDDATA\nGRID,3\n",
    );
    assert_eq!(m.nodes.len(), 2);
    let e = error("GRID 1 0 0. 0. 0.\n");
    assert!(
        e.contains("test.bdf:1:5: field 1 \"GRID 1 0\" holds more than a card name"),
        "{e}"
    );
}

#[test]
fn nastran_numbers() {
    let m = read("GRID,1,,1.-3,.5,7.\nGRID,2,,1+5,1.0D+01,-2.5E-1\n");
    let a = m.node(1).unwrap().position_model;
    let b = m.node(2).unwrap().position_model;
    assert_eq!([a.x, a.y, a.z], [1e-3, 0.5, 7.0]);
    assert_eq!([b.x, b.y, b.z], [1e5, 10.0, -0.25]);
}

#[test]
fn integer_in_a_real_field_is_an_error_with_line_and_column() {
    let e = error("$ header\nGRID    1               10      0.      0.\n");
    assert!(
        e.starts_with(
            "test.bdf:2:25: GRID field 3 (X1): expected a real, found the integer \"10\""
        ),
        "{e}"
    );
    let e = error("CQUAD4  1       1       1       1.5     3       4\n");
    assert!(
        e.contains("test.bdf:1:33: CQUAD4 field 4 (G2): expected an integer, found \"1.5\""),
        "{e}"
    );
}

#[test]
fn duplicates_and_missing_references_are_all_reported() {
    let e = error(&format!(
        "GRID,1,,0.,0.,0.\nGRID,1,,1.,0.,0.\nGRID,1,,2.,0.,0.\nCQUAD4,5,1,1,2,3,4\nCTRIA3,6,9,1,1,1\n{PLATE_TAIL}PSHELL,2,77,.1\n"
    ));
    // both later GRID 1 cards, with the first one noted
    assert_eq!(e.matches("duplicate GRID id 1").count(), 2, "{e}");
    assert!(
        e.contains("test.bdf:2:1: duplicate GRID id 1\n  test.bdf:1:1: note: first defined here"),
        "{e}"
    );
    for missing in ["grid 2 (G2)", "grid 3 (G3)", "grid 4 (G4)"] {
        assert!(
            e.contains(&format!(
                "test.bdf:4:1: CQUAD4: element 5 names {missing}, which does not exist"
            )),
            "{e}"
        );
    }
    assert!(
        e.contains("test.bdf:5:1: CTRIA3: element 6 names property 9, which does not exist"),
        "{e}"
    );
    assert!(
        e.contains("PSHELL: property 2 names material 77, which does not exist"),
        "{e}"
    );
}

#[test]
fn replication_shorthand() {
    let m = read("GRID, 1,, 0.0, 0.0, 0.0\n=,*1,,*.5,==\n=3\n");
    assert_eq!(m.nodes.len(), 5);
    let p = m.node(5).unwrap().position_model;
    assert_relative_eq!(p.x, 2.0, epsilon = 1e-12);
}

#[test]
fn include_relative_quoted_split_and_cycles() {
    let dir = tempdir("include");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("main.bdf"),
        "BEGIN BULK\nINCLUDE 'sub/\n  part.bdf'\nENDDATA\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/part.bdf"),
        "GRID,1,,0.,0.,0.\ninclude leaf.bdf\n",
    )
    .unwrap();
    std::fs::write(dir.join("sub/leaf.bdf"), "GRID,2,,1.,0.,0.\n").unwrap();
    let m = read_bdf(&dir.join("main.bdf"), &ReadOptions::default()).unwrap();
    assert_eq!(m.nodes.len(), 2);
    assert_eq!(m.sources.files().len(), 3);

    std::fs::write(dir.join("a.bdf"), "GRID,1,,0.,0.,0.\nINCLUDE 'b.bdf'\n").unwrap();
    std::fs::write(dir.join("b.bdf"), "INCLUDE 'a.bdf'\n").unwrap();
    let e = read_bdf(&dir.join("a.bdf"), &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("b.bdf:1:1: INCLUDE: INCLUDE cycle:"), "{e}");

    std::fs::write(dir.join("deep.bdf"), "INCLUDE 'deep2.bdf'\n").unwrap();
    std::fs::write(dir.join("deep2.bdf"), "INCLUDE 'deep3.bdf'\n").unwrap();
    std::fs::write(dir.join("deep3.bdf"), "GRID,1\n").unwrap();
    let opts = ReadOptions {
        max_include_depth: 1,
        ..Default::default()
    };
    let e = read_bdf(&dir.join("deep.bdf"), &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("INCLUDE nesting deeper than 1 files"), "{e}");

    std::fs::write(dir.join("missing.bdf"), "INCLUDE 'nowhere.bdf'\n").unwrap();
    let e = read_bdf(&dir.join("missing.bdf"), &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing.bdf:1:1: INCLUDE: cannot find \"nowhere.bdf\""),
        "{e}"
    );

    // devices and directories are refused (an INCLUDE of /dev/zero would never end)
    std::fs::write(dir.join("dev.bdf"), "INCLUDE '/dev/zero'\nINCLUDE 'sub'\n").unwrap();
    let e = read_bdf(&dir.join("dev.bdf"), &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("dev.bdf:1:1: INCLUDE: /dev/zero is not a regular file"),
        "{e}"
    );
    assert!(
        e.contains("dev.bdf:2:1: INCLUDE:") && e.contains("sub is not a regular file"),
        "{e}"
    );

    // a logical symbol, resolved from the options (the CLI fills them from the environment)
    std::fs::write(dir.join("sym.bdf"), "INCLUDE 'PARTS:leaf.bdf'\n").unwrap();
    let mut opts = ReadOptions::default();
    opts.symbols
        .insert("PARTS".into(), dir.join("sub").display().to_string());
    assert_eq!(
        read_bdf(&dir.join("sym.bdf"), &opts).unwrap().nodes.len(),
        1
    );
}

#[test]
fn unsupported_cards_are_counted_by_name() {
    let m = read("GRID,1,,0.,0.,0.\nCELAS2,1,1.,1,1\nCELAS2,2,1.,1,2\nEIGRL,1,,,5\n");
    assert_eq!(m.unsupported.get("CELAS2"), Some(&2));
    assert_eq!(m.unsupported.get("EIGRL"), Some(&1));
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("seaload-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 2 × 1 m plate of 4 quads, 10 mm steel, in the given units (lengths scaled by `l`,
/// density by `rho`).
fn plate(l: f64, rho: f64, extra: &str) -> String {
    let mut s = String::new();
    let mut id = 1;
    for j in 0..3 {
        for i in 0..3 {
            s.push_str(&format!(
                "GRID,{id},,{:?},{:?},0.\n",
                i as f64 * 1.0 * l,
                j as f64 * 0.5 * l
            ));
            id += 1;
        }
    }
    let mut e = 1;
    for j in 0..2 {
        for i in 0..2 {
            let n1 = j * 3 + i + 1;
            s.push_str(&format!(
                "CQUAD4,{e},1,{},{},{},{}\n",
                n1,
                n1 + 1,
                n1 + 4,
                n1 + 3
            ));
            e += 1;
        }
    }
    s.push_str(&format!(
        "PSHELL,1,1,{:?}\nMAT1,1,2.1+11,,.3,{:?}\n{extra}",
        0.01 * l,
        rho
    ));
    s
}

#[test]
fn shell_mass_is_rho_t_area_and_cg_is_the_centroid() {
    let m = read(&plate(1.0, 7850.0, ""));
    let p = mass_model(&m).unwrap().properties();
    // 7850 kg/m³ · 0.01 m · 2 m² = 157 kg at (1, 0.5, 0)
    assert_relative_eq!(p.total, 157.0, max_relative = 1e-14);
    assert_relative_eq!(p.cg_model.x, 1.0, max_relative = 1e-14);
    assert_relative_eq!(p.cg_model.y, 0.5, max_relative = 1e-14);
}

#[test]
fn units_and_wtmass_are_honoured() {
    // the same plate in mm-t-s: ρ = 7.85e-9 t/mm³
    let text = plate(1000.0, 7.85e-9, "");
    let opts = ReadOptions {
        units: UnitSystem::MM_T_S,
        ..Default::default()
    };
    let m = read_bdf_bytes("mm.bdf", text.as_bytes(), &opts).unwrap();
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 157.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.x, 1.0, max_relative = 1e-12);
    // densities entered in a weight unit, scaled by WTMASS
    let m = read(&plate(
        1.0,
        7850.0 * 9.81,
        "PARAM,WTMASS,0.10193679918450561\n",
    ));
    assert_relative_eq!(
        mass_model(&m).unwrap().properties().total,
        157.0,
        max_relative = 1e-12
    );
}

#[test]
fn conm2_offset_cid_and_inertia() {
    // CID 4 is rotated 90° about z: its x is the basic y. Offset (1, 0, 0) in CID 4 → (0, 1, 0).
    let m = read(
        "GRID,1,,2.,0.,0.\nCORD2R,4,,0.,0.,0.,0.,0.,1.,0.,1.,0.\n\
         CONM2,10,1,4,3.,1.,0.,0.,,10.,,20.,,,30.\n",
    );
    let mm = mass_model(&m).unwrap();
    let p = mm.properties();
    assert_relative_eq!(p.total, 3.0);
    assert_relative_eq!(p.cg_model.x, 2.0, epsilon = 1e-12);
    assert_relative_eq!(p.cg_model.y, 1.0, epsilon = 1e-12);
    // inertia I11 = 10 about CID-x (basic y), I22 = 20 about CID-y (basic −x)
    assert_relative_eq!(p.inertia_cg_model[(1, 1)], 10.0, epsilon = 1e-9);
    assert_relative_eq!(p.inertia_cg_model[(0, 0)], 20.0, epsilon = 1e-9);
    assert_relative_eq!(p.inertia_cg_model[(2, 2)], 30.0, epsilon = 1e-9);
    // rigid-body matrix about the origin: coupling m [r]× with r = (2, 1, 0)
    let m6 = mm.rigid_body_matrix(nalgebra::Point3::origin());
    assert_relative_eq!(m6[(5, 1)], 3.0 * 2.0, epsilon = 1e-12); // yaw from sway: m·x
    assert_relative_eq!(m6[(5, 0)], -3.0 * 1.0, epsilon = 1e-12); // yaw from surge: −m·y
}

#[test]
fn bars_with_pbarl_and_offsets() {
    // a 2 m BAR 0.1 × 0.2 steel: 7850 · 0.02 · 2 = 314 kg, offset 0.5 m up at both ends
    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\nCBAR,1,1,1,2,0.,0.,1.,,,,0.,0.,.5,0.,0.,.5\n\
         PBARL,1,1,,BAR,,,,,.1,.2\nMAT1,1,2.1+11,,.3,7850.\n",
    );
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 314.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.z, 0.5, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.x, 1.0, max_relative = 1e-12);
}

#[test]
fn solids_and_composites() {
    // unit cube of CHEXA, ρ = 2: 2 kg at (0.5, 0.5, 0.5); a tetra of volume 1/6 beside it
    let mut s = String::new();
    let corners = [
        (0., 0., 0.),
        (1., 0., 0.),
        (1., 1., 0.),
        (0., 1., 0.),
        (0., 0., 1.),
        (1., 0., 1.),
        (1., 1., 1.),
        (0., 1., 1.),
    ];
    for (i, c) in corners.iter().enumerate() {
        s.push_str(&format!("GRID,{},,{:?},{:?},{:?}\n", i + 1, c.0, c.1, c.2));
    }
    s.push_str("CHEXA,1,1,1,2,3,4,5,6,7,8\nPSOLID,1,1\nMAT1,1,1.+9,,.3,2.\n");
    let m = read(&s);
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 2.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.z, 0.5, max_relative = 1e-12);
    // inertia of the 8 corner masses (0.25 kg each at ±0.5): Σ m (y² + z²) = 8 · 0.25 · 0.5
    assert_relative_eq!(p.inertia_cg_model[(0, 0)], 1.0, max_relative = 1e-12);

    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,0.,1.,0.\nCTRIA3,1,5,1,2,3\n\
         PCOMP,5,,.5,,,,,SYM\n,1,.1,0.,,2,.2,45.\nMAT8,1,1.+9,1.+9,.3,1.+8,,,1000.\nMAT8,2,1.+9,1.+9,.3,1.+8,,,500.\n",
    );
    // symmetric laminate: 2·(1000·0.1 + 500·0.2) + 0.5 = 400.5 kg/m², area 0.5
    assert_relative_eq!(
        mass_model(&m).unwrap().properties().total,
        200.25,
        max_relative = 1e-12
    );
}

#[test]
fn element_kinds_from_grid_count() {
    let mut s = String::new();
    for i in 1..=10 {
        s.push_str(&format!(
            "GRID,{i},,{:?},{:?},{:?}\n",
            (i % 2) as f64,
            (i % 3) as f64,
            (i / 4) as f64
        ));
    }
    s.push_str(
        "CTETRA,1,1,1,2,3,4\nCTETRA,2,1,1,2,3,4,5,6,7,8\n,9,10\nPSOLID,1,1\nMAT1,1,1.+9,,.3,1.\n",
    );
    let m = read(&s);
    assert_eq!(m.element(1).unwrap().kind, ElementKind::Tetra4);
    assert_eq!(m.element(2).unwrap().kind, ElementKind::Tetra10);
}

fn round_trip(m: &Model, width: FieldWidth) -> Model {
    let mut buf = Vec::new();
    write_bdf(m, &mut buf, width).unwrap();
    let opts = ReadOptions {
        units: m.units,
        ..Default::default()
    };
    match read_bdf_bytes("written.bdf", &buf, &opts) {
        Ok(m) => m,
        Err(e) => panic!("{e}\n{}", String::from_utf8_lossy(&buf)),
    }
}

fn assert_same(a: &Model, b: &Model, tol: f64) {
    assert_eq!(a.nodes.len(), b.nodes.len());
    assert_eq!(a.element_counts(), b.element_counts());
    assert_eq!(a.properties.len(), b.properties.len());
    assert_eq!(a.materials.len(), b.materials.len());
    for n in &a.nodes {
        let m = b.node(n.id).unwrap();
        assert_eq!((n.cp, n.cd), (m.cp, m.cd));
        assert!(
            (n.position_model - m.position_model).norm()
                <= tol * (1.0 + n.position_model.coords.norm()),
            "grid {}",
            n.id
        );
    }
    for e in &a.elements {
        let f = b.element(e.id).unwrap();
        assert_eq!(
            (e.kind, e.pid, &e.nodes),
            (f.kind, f.pid, &f.nodes),
            "element {}",
            e.id
        );
    }
    let pa = mass_model(a).unwrap().properties();
    let pb = mass_model(b).unwrap().properties();
    assert_relative_eq!(pa.total, pb.total, max_relative = tol);
    assert!((pa.cg_model - pb.cg_model).norm() <= tol * (1.0 + pa.cg_model.coords.norm()));
    assert!((pa.inertia_cg_model - pb.inertia_cg_model).norm() <= tol * pa.inertia_cg_model.norm());
}

/// Every typed part of two models, spans left out.
fn assert_identical(a: &Model, b: &Model) {
    fn strip<T: Clone>(v: &[T], f: impl Fn(&mut T)) -> Vec<T> {
        v.iter()
            .cloned()
            .map(|mut x| {
                f(&mut x);
                x
            })
            .collect()
    }
    let span = seaload::source::Span::default();
    macro_rules! same_without_spans {
        ($($field:ident),*) => {$(
            assert_eq!(
                strip(&a.$field, |x| x.span = span),
                strip(&b.$field, |x| x.span = span),
                stringify!($field)
            );
        )*};
    }
    same_without_spans!(
        nodes,
        elements,
        coords,
        point_masses,
        nsm,
        properties,
        materials,
        rigid
    );
    let loads = |m: &seaload::model::Model| -> Vec<seaload::model::LoadCard> {
        m.loads
            .iter()
            .cloned()
            .map(|mut l| {
                if let seaload::model::LoadCard::Force { span: s, .. } = &mut l {
                    *s = span;
                }
                l
            })
            .collect()
    };
    assert_eq!(loads(a), loads(b));
    assert_eq!(a.params, b.params);
    assert_eq!(a.nsm_set, b.nsm_set);
    assert_eq!(a.scalar_points, b.scalar_points);
}

#[test]
fn every_card_survives_a_round_trip() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/all_cards.bdf");
    let m = read_bdf(&fixture, &ReadOptions::default()).unwrap();
    assert!(m.unsupported.is_empty(), "{:?}", m.unsupported);
    assert_eq!(m.element_counts().len(), 18);
    for width in [FieldWidth::Small, FieldWidth::Large] {
        let back = round_trip(&m, width);
        assert_identical(&m, &back);
        assert_same(&m, &back, 1e-12);
    }
    // in other unit systems every value is scaled on reading and back on writing
    for units in [UnitSystem::MM_T_S, UnitSystem::IN_LBF_S] {
        let m = read_bdf(
            &fixture,
            &ReadOptions {
                units,
                ..Default::default()
            },
        )
        .unwrap();
        assert_same(&m, &round_trip(&m, FieldWidth::Large), 1e-12);
    }
}

#[test]
fn write_then_read_gives_the_same_model() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/demo.bdf");
    let m = read_bdf(&fixture, &ReadOptions::default()).unwrap();
    for width in [FieldWidth::Small, FieldWidth::Large] {
        let back = round_trip(&m, width);
        assert_same(&m, &back, 1e-12);
        // and a second round trip changes nothing
        assert_same(&back, &round_trip(&back, width), 1e-12);
    }
    // mm-t-s units survive too
    let text = plate(1000.0, 7.85e-9, "CONM2,9,5,,1.5-3,0.,0.,250.\n");
    let opts = ReadOptions {
        units: UnitSystem::MM_T_S,
        ..Default::default()
    };
    let m = read_bdf_bytes("mm.bdf", text.as_bytes(), &opts).unwrap();
    assert_same(&m, &round_trip(&m, FieldWidth::Large), 1e-12);
}

#[test]
fn non_structural_mass_sets() {
    // two 1 × 1 m plates (PSHELL 1 and 2) with no structural mass (ρ = 0)
    let base = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\nGRID,5,,2.,0.,0.\nGRID,6,,2.,1.,0.\n\
                CQUAD4,1,1,1,2,3,4\nCQUAD4,2,2,2,5,6,3\nPSHELL,1,1,.01\nPSHELL,2,1,.01\nMAT1,1,2.1+11,,.3,0.\n";
    let total = |cards: &str, case: &str| {
        let text = format!("SOL 101\nCEND\n{case}BEGIN BULK\n{base}{cards}");
        let m = read(&text);
        let mm = mass_model(&m).unwrap();
        (mm.properties(), mm.warnings)
    };
    // NSM by property: 3 kg/m² on plate 1 only, at its centre
    let (p, _) = total("NSM,5,PSHELL,1,3.\n", "NSM = 5\n");
    assert_relative_eq!(p.total, 3.0, max_relative = 1e-14);
    assert_relative_eq!(p.cg_model.x, 0.5, max_relative = 1e-14);
    // NSM1 on ALL shells of a property type
    let (p, _) = total("NSM1,5,PSHELL,2.,ALL\n", "NSM = 5\n");
    assert_relative_eq!(p.total, 4.0, max_relative = 1e-14);
    // NSML1: 10 kg spread over elements 1 and 2 in proportion to their areas
    let (p, _) = total("NSML1,5,ELEMENT,10.,1,THRU,2\n", "NSM = 5\n");
    assert_relative_eq!(p.total, 10.0, max_relative = 1e-14);
    assert_relative_eq!(p.cg_model.x, 1.0, max_relative = 1e-14);
    // a set that case control does not select is ignored, and said so
    let (p, w) = total("NSM,5,PSHELL,1,3.\n", "");
    assert_eq!(p.total, 0.0);
    assert!(
        w.iter().any(|w| w.contains("not selected by case control")),
        "{w:?}"
    );
}

#[test]
fn tapered_beam_mass_and_centre() {
    // PBEAM with A = 0.02 at end A and 0.01 at end B over 3 m, ρ = 1000:
    // mass = ρ L (Aa + Ab)/2 = 45 kg; x_cg = L (Aa + 2 Ab) / (3 (Aa + Ab)) = 4/3 m
    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,3.,0.,0.\nCBEAM,1,1,1,2,0.,0.,1.\n\
         PBEAM,1,1,.02,1.-5,1.-5,,2.-5\n,NO,1.,.01\nMAT1,1,2.1+11,,.3,1000.\n",
    );
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 45.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.x, 4.0 / 3.0, max_relative = 1e-12);
}

#[test]
fn quadratic_shell_lumping_stays_positive_and_exact() {
    // a unit-square CQUAD8, 10 mm steel: 78.5 kg at the centre; the row sum would give
    // negative corners (−1/12 of the mass each)
    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\n\
         GRID,5,,.5,0.,0.\nGRID,6,,1.,.5,0.\nGRID,7,,.5,1.,0.\nGRID,8,,0.,.5,0.\n\
         CQUAD8,1,1,1,2,3,4,5,6\n,7,8\nPSHELL,1,1,.01\nMAT1,1,2.1+11,,.3,7850.\n",
    );
    let mm = mass_model(&m).unwrap();
    assert!(mm.nodal.iter().all(|n| n.mass >= 0.0), "{:?}", mm.nodal);
    let p = mm.properties();
    assert_relative_eq!(p.total, 78.5, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.x, 0.5, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.y, 0.5, max_relative = 1e-12);
}

#[test]
fn coordinate_system_chains_and_spherical_grids() {
    // CORD2C 1 about basic z; CORD2R 2 given in system 1: origin at r = 2, θ = 90° (basic
    // (0, 2, 0)), z along basic z, its xz point at r = 3, θ = 90° (basic (0, 3, 0)), so its
    // x axis is basic y and its grid at x = 1 is basic (0, 3, 0).
    // CORD2S 3 at the basic origin: R = 2, θ = 90°, φ = 90° is basic (0, 2, 0).
    let m = read(
        "CORD2C,1,,0.,0.,0.,0.,0.,1.,1.,0.,0.\nCORD2R,2,1,2.,90.,0.,2.,90.,1.,3.,90.,0.\n\
         CORD2S,3,,0.,0.,0.,0.,0.,1.,1.,0.,0.\n\
         GRID,1,2,1.,0.,0.\nGRID,2,3,2.,90.,90.\nGRID,3,1,1.,180.,5.\n",
    );
    let p = m.node(1).unwrap().position_model;
    assert_relative_eq!(p.x, 0.0, epsilon = 1e-12);
    assert_relative_eq!(p.y, 3.0, epsilon = 1e-12);
    let q = m.node(2).unwrap().position_model;
    assert_relative_eq!(q.y, 2.0, epsilon = 1e-12);
    assert_relative_eq!(q.x, 0.0, epsilon = 1e-12);
    assert_relative_eq!(q.z, 0.0, epsilon = 1e-12);
    let r = m.node(3).unwrap().position_model;
    assert_relative_eq!(r.x, -1.0, epsilon = 1e-12);
    assert_relative_eq!(r.z, 5.0, epsilon = 1e-12);
    // a CORD1R through grids in another system
    let m = read(
        "GRID,1,,1.,1.,1.\nGRID,2,,1.,1.,2.\nGRID,3,,2.,1.,1.\nCORD1R,7,1,2,3\nGRID,4,7,1.,0.,0.\n",
    );
    let p = m.node(4).unwrap().position_model;
    assert_relative_eq!(p.x, 2.0, epsilon = 1e-12);
    assert_relative_eq!(p.y, 1.0, epsilon = 1e-12);
}

#[test]
fn wtmass_scales_concentrated_mass_and_inertia_too() {
    let m = read("PARAM,WTMASS,.5\nGRID,1,,0.,0.,0.\nCONM2,1,1,,10.,,,,,4.,,4.,,,4.\n");
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 5.0);
    assert_relative_eq!(p.inertia_cg_model[(0, 0)], 2.0);
}

#[test]
fn conm1_point_mass_with_offset() {
    // a 2 kg point mass 0.5 m above its grid, written as a CONM1 about the grid:
    // M11 = M22 = M33 = 2, coupling M42 = −m z = −1 (roll from sway) and M51 = m z = 1,
    // M44 = M55 = m z² = 0.5
    let m = read("GRID,1,,0.,0.,0.\nCONM1,1,1,,2.,,2.,,,\n,2.,,-1.,,.5,1.,,\n,,.5\n");
    let mm = mass_model(&m).unwrap();
    assert!(mm.warnings.is_empty(), "{:?}", mm.warnings);
    let p = mm.properties();
    assert_relative_eq!(p.total, 2.0);
    assert_relative_eq!(p.cg_model.z, 0.5, epsilon = 1e-12);
    assert!(p.inertia_cg_model.norm() < 1e-12);
}

#[test]
fn streaming_in_small_chunks_gives_the_same_model() {
    // chunks of a few bytes force a cut before nearly every card, replication and
    // continuation lines included, and errors keep their file positions
    for name in ["fixtures/all_cards.bdf", "fixtures/demo.bdf"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let whole = read_bdf(&path, &ReadOptions::default()).unwrap();
        for chunk in [1, 7, 64, 300] {
            let opts = ReadOptions {
                chunk_bytes: chunk,
                ..Default::default()
            };
            let streamed = read_bdf(&path, &opts).unwrap();
            assert_identical(&whole, &streamed);
        }
    }
    let dir = tempdir("chunks");
    let deck = dir.join("bad.bdf");
    std::fs::write(&deck, "GRID,1,,0.,0.,0.\nGRID,2,,0.,0.,0.\n$ comment\nGRID    3               10      0.      0.\n").unwrap();
    for chunk in [1, 5, 40] {
        let opts = ReadOptions {
            chunk_bytes: chunk,
            ..Default::default()
        };
        let e = read_bdf(&deck, &opts).unwrap_err().to_string();
        assert!(
            e.contains("bad.bdf:4:25: GRID field 3 (X1)"),
            "{chunk}: {e}"
        );
    }
}

#[test]
fn long_repeats_are_made_one_card_at_a_time() {
    // 200,000 grids from three lines; an absurd count is refused
    let m = read("GRID,1,,0.,0.,0.\n=,*1,,*1.,==\n=199998\n");
    assert_eq!(m.nodes.len(), 200_000);
    assert_eq!(m.node(200_000).unwrap().position_model.x, 199_999.0);
    let e = error("GRID,1,,0.,0.,0.\n=,*1,,*1.,==\n=99999999999\n");
    assert!(
        e.contains("test.bdf:3:1: repeat line asks for 99999999999 cards"),
        "{e}"
    );
}

#[test]
fn pyramids_wedges_and_quadratic_tetrahedra() {
    // unit-square base at z = 0, apex (0.5, 0.5, 1): V = 1/3, centroid z = 1/4; ρ = 3
    let base = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\nGRID,5,,.5,.5,1.\n\
                PSOLID,1,1\nMAT1,1,1.+9,,.3,3.\n";
    let m = read(&format!("{base}CPYRAM,1,1,1,2,3,4,5\n"));
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 1.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.z, 0.25, max_relative = 1e-12);
    // a wedge of half the unit cube: V = 1/2, centroid (2/3, 1/3, 1/2) for this triangle
    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,0.,1.\nGRID,5,,1.,0.,1.\nGRID,6,,1.,1.,1.\n\
         CPENTA,1,1,1,2,3,4,5,6\nPSOLID,1,1\nMAT1,1,1.+9,,.3,2.\n",
    );
    let p = mass_model(&m).unwrap().properties();
    assert_relative_eq!(p.total, 1.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.x, 2.0 / 3.0, max_relative = 1e-12);
    assert_relative_eq!(p.cg_model.y, 1.0 / 3.0, max_relative = 1e-12);
    // a straight-edged 10-node tetrahedron: V = 1/6, centroid (1/4, 1/4, 1/4); the row sum
    // would give negative corners, the lumping stays non-negative
    let m = read(
        "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,0.,1.,0.\nGRID,4,,0.,0.,1.\n\
         GRID,5,,.5,0.,0.\nGRID,6,,.5,.5,0.\nGRID,7,,0.,.5,0.\nGRID,8,,0.,0.,.5\nGRID,9,,.5,0.,.5\nGRID,10,,0.,.5,.5\n\
         CTETRA,1,1,1,2,3,4,5,6,7,8\n,9,10\nPSOLID,1,1\nMAT1,1,1.+9,,.3,6.\n",
    );
    let mm = mass_model(&m).unwrap();
    assert!(
        mm.nodal.iter().all(|n| n.mass >= 0.0) && mm.warnings.is_empty(),
        "{:?} {:?}",
        mm.nodal,
        mm.warnings
    );
    let p = mm.properties();
    assert_relative_eq!(p.total, 1.0, max_relative = 1e-12);
    for k in 0..3 {
        assert_relative_eq!(p.cg_model[k], 0.25, max_relative = 1e-12);
    }
}

/// Properties, materials and RBE2s that did not come from BDF cards (an INP deck, a
/// generated model) are written from their typed sections and read back the same.
#[test]
fn typed_sections_are_written_when_there_are_no_fields() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/all_cards.bdf");
    for units in [UnitSystem::M_KG_S, UnitSystem::MM_T_S] {
        let opts = ReadOptions {
            units,
            ..Default::default()
        };
        let m = read_bdf(&fixture, &opts).unwrap();
        let mut typed = m.clone();
        // only what has a typed meaning loses its fields
        typed
            .properties
            .iter_mut()
            .filter(|p| p.section != seaload::model::Section::Other)
            .for_each(|p| p.raw.clear());
        typed
            .materials
            .iter_mut()
            .filter(|m| m.card == "MAT1")
            .for_each(|m| m.raw.clear());
        typed
            .rigid
            .iter_mut()
            .filter(|r| r.components.is_some())
            .for_each(|r| r.raw.clear());
        let stripped = typed.properties.iter().filter(|p| p.raw.is_empty()).count();
        assert!(
            stripped >= 6,
            "only {stripped} typed properties in the fixture"
        );
        for width in [FieldWidth::Small, FieldWidth::Large] {
            let back = round_trip(&typed, width);
            assert_same(&m, &back, 1e-12);
            for (p, q) in m.properties.iter().zip(&back.properties) {
                if p.section != seaload::model::Section::Other {
                    assert_eq!(p.section, q.section, "property {}", p.id);
                }
            }
        }
    }
}

/// CBEND mass along its arc, one element per GEOM option, between GA (0,0,0) and GB
/// (2,0,0) (chord 2), by hand (a circular arc of radius r and half-angle α: length 2rα,
/// centroid r·sin α/α from the centre, i.e. r(sin α/α − cos α) off the chord's midpoint,
/// towards the bulge):
/// 1. GEOM 2, v = (1,1,0): tangent at A at 45° to the chord, α = 45°, r = √2, bulging to
///    +y; PBEND 1 A = 0.01: m = 1000·0.01·√2·π/2, shift 4/π − 1.
/// 2. GEOM 3, v = (0,0,1), PBEND 2 a pipe RM 0.05, T 0.01 (A = 2π·0.05·0.01) with NSM
///    0.5 and RB = 1: a half circle bulging to +z, m = (1000·π·1e-3 + 0.5)·π, shift 2/π.
/// 3. GEOM 4, v = (0,−1,0), PBEND 3 A = 0.02, NSM 0.2, THETAB = 60°: α = 30°, r = 2,
///    length 2π/3, bulging to −y, shift 2(3/π − √3/2).
/// 4. GEOM 1 towards G0 (1,1,0): centre (1,1,0), r = √2, α = 45°, bulging away from the
///    centre (−y): as 1 mirrored.
#[test]
fn cbend_mass_along_its_arc() {
    use std::f64::consts::PI;
    let m = read(
        "BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
GRID,3,,1.,1.,0.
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
MAT1,1,2.1+11,,0.3,1000.
ENDDATA
",
    );
    assert!(m.unsupported.is_empty(), "{:?}", m.unsupported);
    let masses = mass_model(&m).unwrap();
    assert!(masses.warnings.is_empty(), "{:?}", masses.warnings);
    let s2 = 2f64.sqrt();
    let parts = [
        (10.0 * s2 * PI / 2.0, [1.0, 4.0 / PI - 1.0, 0.0]),
        ((PI + 0.5) * PI, [1.0, 0.0, 2.0 / PI]),
        (
            20.2 * 2.0 * PI / 3.0,
            [1.0, -2.0 * (3.0 / PI - 3f64.sqrt() / 2.0), 0.0],
        ),
        (10.0 * s2 * PI / 2.0, [1.0, -(4.0 / PI - 1.0), 0.0]),
    ];
    let total: f64 = parts.iter().map(|p| p.0).sum();
    let props = masses.properties();
    assert_relative_eq!(props.total, total, max_relative = 1e-12);
    assert_relative_eq!(masses.breakdown["CBEND"], total, max_relative = 1e-12);
    for k in 0..3 {
        let cg = parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / total;
        assert_relative_eq!(props.cg_model[k], cg, epsilon = 1e-12);
    }
    // written and read back: the same mass
    let mut buf = Vec::new();
    write_bdf(&m, &mut buf, FieldWidth::Large).unwrap();
    let back = read_bdf_bytes("back.bdf", &buf, &ReadOptions::default()).unwrap();
    assert_relative_eq!(
        mass_model(&back).unwrap().properties().total,
        total,
        max_relative = 1e-12
    );
    // GEOM 3 without RB: the straight length, with a warning naming the element
    let m = read(
        "BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
CBEND,7,1,1,2,0.,1.,0.,3
PBEND,1,1,0.01,1.e-6,1.e-6,2.e-6
MAT1,1,2.1+11,,0.3,1000.
ENDDATA
",
    );
    let masses = mass_model(&m).unwrap();
    assert_relative_eq!(masses.properties().total, 20.0, max_relative = 1e-12);
    assert!(
        masses
            .warnings
            .iter()
            .any(|w| w.contains("CBEND 7") && w.contains("RB")),
        "{:?}",
        masses.warnings
    );
    // a GEOM outside 1–4 is an error naming the field
    let e = error(
        "BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,2.,0.,0.
CBEND,7,1,1,2,0.,1.,0.,5
PBEND,1,1,0.01,1.e-6,1.e-6,2.e-6
MAT1,1,2.1+11,,0.3,1000.
ENDDATA
",
    );
    assert!(e.contains("CBEND field 8 (GEOM)"), "{e}");
}
