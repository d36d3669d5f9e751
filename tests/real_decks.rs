//! Every deck in ../shared/real-decks (decks written by others: pyNastran's example
//! models, MYSTRAN's validation decks) is read, and compared with the committed oracle
//! `tests/oracle/real_decks.json`, made by `tests/oracle/make_real_decks_oracle.py` from
//! pyNastran 1.4.1 (`read_bdf` + `mass_properties`) and MYSTRAN 18's grid-point weight
//! generator, plus an independent line scanner for card counts.
//!
//! ../shared sits beside the checkout in CI and on the developers' machines, not in a
//! user's clone. Where it is absent the test is reported as ignored, with that reason
//! (see build.rs); in CI (`CI` set) it always runs, and a missing folder fails it.

mod support;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use seaload::bdf::{ReadOptions, read_bdf};
use seaload::model::mass::mass_model;
use serde_json::Value;

fn shared() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/real-decks");
    assert!(
        p.is_dir(),
        "../shared/real-decks is missing beside the checkout: the real-deck tests must run in CI"
    );
    p
}

fn oracle() -> Value {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/oracle/real_decks.json"),
    )
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The INCLUDE symbols the Satellite decks use.
fn symbols(root: &Path) -> HashMap<String, String> {
    let sat = root.join("pynastran/Satellite_V02");
    let mut symbols = HashMap::new();
    symbols.insert(
        "Satellite_V02_bddm".to_string(),
        sat.join("BULK/MATERIAUX").display().to_string(),
    );
    symbols.insert(
        "Satellite_V02_BULK".to_string(),
        sat.join("BULK").display().to_string(),
    );
    symbols.insert(
        "Satellite_V02_INCLUDE".to_string(),
        sat.join("INCLUDE").display().to_string(),
    );
    symbols
}

/// A fragment on its own (pyNastran could not cross-reference it): references outside
/// it are warnings, and it is read with `partial`.
fn is_fragment(rel: &str, o: &Value) -> bool {
    o.get("mass_error")
        .is_some_and(|e| e.as_str().unwrap_or("").contains("cross reference"))
        && !rel.contains("dbxdra2")
        && !rel.contains("see103q4")
        && !rel.contains("d200obus")
}

/// Decks seaload must refuse, with the reason (a substring of the message).
const EXPECTED_ERRORS: &[(&str, &str, &str)] = &[
    (
        "pynastran/shock/shock_analysis.bdf",
        "cannot find \"geom.inc\"",
        "its INCLUDE files are not in the folder (pyNastran fails too)",
    ),
    (
        "pynastran/other/cqra00366.bdf",
        "PSHEAR field 1 (PID): expected an integer, found \"401     1       1.0     0.5\"",
        "a free-field line whose second field holds fixed-format text (pyNastran fails on this deck too)",
    ),
    (
        "pynastran/sol200/d200obus.bdf",
        "PSHEAR field 1 (PID): expected an integer",
        "the same PSHEAR line as cqra00366 (pyNastran reads the deck only with PSHEAR switched off)",
    ),
    (
        "pynastran/other/sdr11se_s2dclg.bdf",
        "GRID field 1 (ID): expected a positive id, found 80000000001",
        "superelement-qualified grid ids above 2^31−1, beyond seaload's 32-bit ids",
    ),
    (
        "pynastran/Satellite_V02/INCLUDE/Satellite_V02_Panneau_Etoile.dat",
        "cannot find",
        "an include fragment whose ../../ paths only work from its parent job deck",
    ),
    (
        "pynastran/Satellite_V02/INCLUDE/Satellite_V02_Panneau_Externe.dat",
        "cannot find",
        "as above",
    ),
    (
        "pynastran/Satellite_V02/INCLUDE/Satellite_V02_Tube_Cone.dat",
        "cannot find",
        "as above",
    ),
];

/// Per-type masses where seaload and pyNastran differ by design: (deck, card, relative
/// tolerance or `None` when not comparable, why). Each reason was checked on the deck.
const MASS_DIFFERENCES: &[(&str, &str, Option<f64>, &str)] = &[
    (
        "pynastran/other/randvar2.bdf",
        "CMASS2",
        None,
        "pyNastran counts scalar masses between two points or on scalar points; they add no rigid-body mass",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "CONM2",
        None,
        "pyNastran drops CONM2 inertia and misplaces offsets for CID > 0",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "CBAR",
        None,
        "bar 3403 has end offsets that make it 3 m long between its offset ends; pyNastran uses the 1 m between its grids",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "CQUAD8",
        Some(0.06),
        "corner thicknesses T1–T4 (one blank) are interpolated over the curved element; pyNastran takes the mean thickness times the corner-quad area",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "CQUAD4",
        Some(1e-4),
        "warped quads: pyNastran's area is half the cross product of the diagonals, seaload integrates the bilinear surface",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "CQUADR",
        Some(1e-3),
        "as CQUAD4, with corner thicknesses",
    ),
    (
        "pynastran/support_structure/W1000BOstat.dat",
        "CQUAD4",
        Some(1e-5),
        "warped quads (out-of-plane offset up to 0.16 of the diagonal): pyNastran's area is the projected one",
    ),
    (
        "pynastran/aero/freedlm/freedlm.bdf",
        "CQUAD4",
        Some(1e-4),
        "warped quads (up to 0.058 of the diagonal), as above",
    ),
    (
        "pynastran/msc/64_bit/d173.bdf",
        "CQUAD4",
        Some(1e-4),
        "warped quads (up to 0.011 of the diagonal), as above",
    ),
];

/// pyNastran weighs a CBEND along its chord and gives the pipe form of PBEND (FSI) no
/// area; seaload weighs it along its arc (see `api3_cbend_mass_by_hand`).
const CBEND_DIFFERENCES: &[&str] = &["pynastran/other/api3.bdf", "pynastran/other/randvar2.bdf"];

/// pyNastran (and MYSTRAN's weight generator, which agrees with it) put each
/// quadrilateral's mass at the average of its corners; seaload's lumping keeps the exact
/// first moment, i.e. the area centroid. For trapezoids and other non-parallelograms the
/// two differ, so centres of gravity of decks with quadrilaterals are compared to this
/// fraction of the model size. (seaload's exact CG is checked against analytic values in
/// tests/bdf_reader.rs.)
const CG_TOLERANCE_WITH_QUADS: f64 = 1e-4;

/// True when some quadrilateral is not a parallelogram (or is quadratic): there the
/// corner-average placement of pyNastran and MYSTRAN differs from the area centroid.
fn irregular_quads(model: &seaload::model::Model) -> bool {
    use seaload::model::ElementKind::*;
    let size = extent(model);
    model.elements.iter().any(|e| match e.kind {
        Quad8 => true,
        Quad4 | Shear => {
            let p: Vec<_> = e.nodes.iter().filter_map(|&n| model.position(n)).collect();
            p.len() == 4
                && (p[0].coords + p[2].coords - p[1].coords - p[3].coords).norm() > 1e-9 * size
        }
        _ => false,
    })
}

/// Frobenius norm of a 3×3 matrix given as JSON rows, and of its difference from `m / scale`.
fn inertia_diff(m: &nalgebra::Matrix3<f64>, j: &Value, scale: f64) -> (f64, f64) {
    let mut norm = 0.0;
    let mut diff = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            let v = j[r][c].as_f64().unwrap();
            norm += v * v;
            diff += (m[(r, c)] / scale - v).powi(2);
        }
    }
    (norm.sqrt(), diff.sqrt())
}

fn extent(model: &seaload::model::Model) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for n in &model.nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(n.position_model[k]);
            hi[k] = hi[k].max(n.position_model[k]);
        }
    }
    (0..3)
        .map(|k| (hi[k] - lo[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        .max(1e-300)
}

#[test]
#[cfg_attr(
    not(shared_decks),
    ignore = "../shared/real-decks is not beside this checkout"
)]
fn real_decks_read_and_match_the_oracle() {
    let root = shared();
    let oracle = oracle();
    let files = oracle["files"].as_object().unwrap();
    let symbols = symbols(&root);
    let mut failures = Vec::new();
    let mut report = Vec::new();
    let mut compared_mass = 0;
    let mut compared_mystran = 0;
    let mut compared_inertia = 0;
    for (rel, o) in files {
        let path = root.join(rel);
        // a fragment on its own: references outside it are warnings
        let partial = is_fragment(rel, o);
        let opts = ReadOptions {
            symbols: symbols.clone(),
            partial,
            ..Default::default()
        };
        let expected_error = EXPECTED_ERRORS.iter().find(|e| e.0 == rel);
        let model = match (read_bdf(&path, &opts), expected_error) {
            (Ok(m), None) => m,
            (Ok(_), Some(e)) => {
                failures.push(format!("{rel}: read, but an error was expected ({})", e.2));
                continue;
            }
            (Err(err), Some(e)) => {
                let text = err.to_string();
                if !text.contains(e.1) {
                    failures.push(format!(
                        "{rel}: expected an error containing {:?}, got:\n{text}",
                        e.1
                    ));
                }
                report.push(format!("{rel}: refused as expected ({})", e.2));
                continue;
            }
            (Err(err), None) => {
                failures.push(format!("{rel}: {err}"));
                continue;
            }
        };
        // counts: grids, and elements per supported type, against pyNastran
        if o.get("pynastran_error").is_some() {
            // pyNastran could not read it: the independent scanner's counts instead
            let scan = &o["scan_counts"]["counts"];
            let grids = scan["GRID"].as_u64().unwrap_or(0) as usize;
            if model.nodes.len() != grids {
                failures.push(format!(
                    "{rel}: {} grids, the scanner counts {grids}",
                    model.nodes.len()
                ));
            }
            for (k, v) in model.element_counts() {
                if scan[k.as_str()].as_u64() != Some(v as u64) {
                    failures.push(format!(
                        "{rel}: {v} {k}, the scanner counts {}",
                        scan[k.as_str()]
                    ));
                }
            }
        } else if !rel.contains("see103q4") {
            let nodes = o["nodes"].as_u64().unwrap_or(0) as usize;
            if model.nodes.len() != nodes {
                failures.push(format!(
                    "{rel}: {} grids, pyNastran {nodes}",
                    model.nodes.len()
                ));
            }
            let ours = model.element_counts();
            let mut theirs: BTreeMap<String, usize> = BTreeMap::new();
            for key in ["elements", "masses"] {
                if let Some(map) = o[key].as_object() {
                    for (k, v) in map {
                        theirs.insert(k.clone(), v.as_u64().unwrap() as usize);
                    }
                }
            }
            for (k, v) in &ours {
                if theirs.get(k) != Some(v) {
                    failures.push(format!("{rel}: {v} {k}, pyNastran {:?}", theirs.get(k)));
                }
            }
            for (k, v) in &theirs {
                if seaload::bdf::cards::is_supported(k) && !ours.contains_key(k) {
                    failures.push(format!("{rel}: pyNastran has {v} {k}, seaload none"));
                }
            }
        }
        // unsupported cards: counted and named, as the independent scanner counts them
        let scan = &o["scan_counts"]["counts"];
        for (name, n) in &model.unsupported {
            if name.contains("(in BEGIN SUPER)") {
                continue;
            }
            let s = scan[name.as_str()].as_u64().unwrap_or(0) as usize;
            if s != *n {
                failures.push(format!(
                    "{rel}: {n} unsupported {name}, the scanner counts {s}"
                ));
            }
        }
        if partial {
            report.push(format!(
                "{rel}: fragment, read with --partial; counts compared"
            ));
            continue;
        }
        let Ok(masses) = mass_model(&model) else {
            failures.push(format!("{rel}: mass failed"));
            continue;
        };
        let Some(by_type) = o["mass_by_type"].as_object() else {
            report.push(format!("{rel}: no pyNastran mass to compare"));
            continue;
        };
        // per card type, where both count it
        let wtmass = o["wtmass"].as_f64().unwrap_or(1.0);
        let mut all_supported = true;
        let mut tol = 1e-6f64;
        for (card, v) in by_type {
            let theirs = v.as_f64().unwrap() * wtmass;
            let ours = masses.breakdown.get(card.as_str()).copied().unwrap_or(0.0);
            let known = MASS_DIFFERENCES.iter().find(|d| d.0 == rel && d.1 == card);
            if card == "CBEND" && CBEND_DIFFERENCES.contains(&rel.as_str()) {
                // compared with a hand calculation instead
                all_supported = false;
                continue;
            }
            let card_tol = match known {
                Some((_, _, Some(t), _)) => *t,
                Some((_, _, None, _)) => {
                    all_supported &= theirs == 0.0;
                    continue;
                }
                None if !seaload::bdf::cards::is_supported(card) => {
                    all_supported &= theirs == 0.0;
                    continue;
                }
                None => 1e-6,
            };
            let rel_err = (ours - theirs).abs() / theirs.abs().max(1e-300);
            if theirs != 0.0 && rel_err > card_tol {
                failures.push(format!("{rel}: {card} mass {ours:.9e}, pyNastran {theirs:.9e} (rel. {rel_err:.1e} > {card_tol:.0e})"));
            }
            tol = tol.max(card_tol);
        }
        let props = masses.properties();
        let total = o["mass"].as_f64().unwrap_or(0.0);
        if all_supported && total > 0.0 {
            compared_mass += 1;
            let rel_err = (props.total - total).abs() / total;
            if rel_err > tol {
                failures.push(format!(
                    "{rel}: total mass {:.9e}, pyNastran {total:.9e}",
                    props.total
                ));
            }
            let cg: Vec<f64> = o["cg"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let d = ((props.cg_model.x - cg[0]).powi(2)
                + (props.cg_model.y - cg[1]).powi(2)
                + (props.cg_model.z - cg[2]).powi(2))
            .sqrt();
            let scale = extent(&model);
            report.push(format!(
                "{rel}: mass {:.6e} (rel. diff {rel_err:.1e}), CG offset {:.1e} of the model size",
                props.total,
                d / scale
            ));
            let cg_tol = if irregular_quads(&model) {
                CG_TOLERANCE_WITH_QUADS.max(tol)
            } else {
                tol
            };
            if d > cg_tol * scale {
                failures.push(format!(
                    "{rel}: CG {:?}, pyNastran {cg:?} ({:.1e} of the model size)",
                    props.cg_model,
                    d / scale
                ));
            }
        } else {
            report.push(if total > 0.0 {
                format!("{rel}: per-type masses compared; the total includes cards seaload does not read")
            } else {
                format!("{rel}: no mass in the deck")
            });
        }
        // MYSTRAN's weight generator (mass without WTMASS, 7 printed digits), except for
        // decks with PCOMP, whose mass MYSTRAN 18 does not form as Σ ρ t (see the oracle's
        // notes). MYSTRAN also lumps mass at the grids, so its inertia is comparable with
        // seaload's nodal-mass model where the lumpings coincide: triangles,
        // parallelogram quadrilaterals, bars and linear solids.
        if let Some(my) = o.get("mystran").filter(|m| m.get("mass").is_some()) {
            let my_mass = my["mass"].as_f64().unwrap();
            let pcomp = model.properties.iter().any(|p| p.card.starts_with("PCOMP"));
            if my_mass > 0.0 && all_supported && !pcomp {
                compared_mystran += 1;
                let ours = props.total / wtmass;
                if (ours - my_mass).abs() > tol.max(2e-6) * my_mass {
                    failures.push(format!("{rel}: mass {ours:.7e}, MYSTRAN {my_mass:.7e}"));
                }
                let irregular = irregular_quads(&model);
                let scale = extent(&model);
                let cg = &my["cg"];
                let d = (0..3)
                    .map(|k| (props.cg_model[k] - cg[k].as_f64().unwrap()).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let cg_tol = if irregular {
                    CG_TOLERANCE_WITH_QUADS
                } else {
                    2e-6
                };
                if d > cg_tol * scale {
                    failures.push(format!(
                        "{rel}: CG {:?}, MYSTRAN {cg} ({:.1e} of the model size)",
                        props.cg_model,
                        d / scale
                    ));
                }
                // CONM2 products of inertia: MYSTRAN adds +I21 where MSC's definition (and
                // seaload) has −I21; such decks are left out of the inertia comparison
                let conm2_products = model.point_masses.iter().any(|p| {
                    matches!(p.kind, seaload::model::PointMassKind::Conm2 { inertia, .. } if inertia[1] != 0.0 || inertia[3] != 0.0 || inertia[4] != 0.0)
                });
                let (norm, diff) = inertia_diff(&props.inertia_cg_model, &my["inertia_cg"], wtmass);
                let i_tol = if irregular { 1e-3 } else { 2e-6 };
                if !conm2_products && norm > 0.0 {
                    compared_inertia += 1;
                    report.push(format!(
                        "{rel}: inertia about the CG vs MYSTRAN: rel. diff {:.1e}",
                        diff / norm
                    ));
                    if diff > i_tol * norm {
                        failures.push(format!(
                            "{rel}: inertia differs from MYSTRAN's by {:.1e} (relative)",
                            diff / norm
                        ));
                    }
                }
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    eprintln!(
        "total mass and CG compared with pyNastran on {compared_mass} decks, mass and CG with MYSTRAN on {compared_mystran}, inertia with MYSTRAN on {compared_inertia}"
    );
    assert!(
        failures.is_empty(),
        "{} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(
        compared_mass >= 10,
        "too few decks compared: {compared_mass}"
    );
    assert!(
        compared_mystran >= 8 && compared_inertia >= 8,
        "too few MYSTRAN comparisons"
    );
}

/// Decks whose INP conversion must be refused, with why: INP cannot say what they hold
/// without changing the model, so the writer names the card (file:line:column) in
/// `InpReport::refused` and `seaload convert` writes nothing (exit 1). (deck, a
/// substring of a refusal, why.) Each was checked on the deck.
const INP_REFUSALS: &[(&str, &str, &str)] = &[
    (
        "pynastran/iSat/ISat_Launch_Sm_4pt.dat",
        "ISat_Launch_Sm_4pt.dat:17902:1: PSHELL 1: PSHELL with a bending (MID2), transverse-shear (MID3)",
        "honeycomb PSHELLs with 12I/T³ = 615…5794 and a core material for transverse shear (MID3); \
         INP's *SHELL SECTION has one material and the plate's own bending stiffness",
    ),
    (
        "pynastran/iSat/iSat_launch.inc",
        "iSat_launch.inc:",
        "as ISat_Launch_Sm_4pt.dat (7 such PSHELLs)",
    ),
    (
        "pynastran/other/randvar2.bdf",
        "randvar2.bdf:160:1: CONM1 2901: CONM1 mass matrices",
        "CONM1 mass matrices, CMASS2s, PSHELLs with 12I/T³ = 120, shell corner thicknesses that vary, \
         beam end offsets",
    ),
    (
        "pynastran/other/dbxdra2.bdf",
        "dbxdra2.bdf:193:1: PSHELL 3301",
        "PSHELLs with MID2 ≠ MID1 or 12I/T³ ≠ 1, corner thicknesses, beam end offsets",
    ),
    (
        "pynastran/Satellite_V02/BULK/CONM2/Satellite_V02_CONM2.blk",
        "Satellite_V02_CONM2.blk:35:1: CONM2 1675 on grid 651: point masses on a grid that is not in the deck",
        "a fragment: CONM2s on grids of other files",
    ),
];

/// Fragments whose INP conversion is refused because their sections name materials in
/// another file (an INP section must name a `*MATERIAL` of its deck for seaload's reader).
const INP_FRAGMENT_MATERIALS: &str = "sections naming a material that is not in the deck";

/// Every deck seaload reads converts BDF → BDF (large and small field) and BDF → INP,
/// and the deck read back has the same node, element and point-mass counts (less what
/// the INP writer added: CBEND arcs and tapered beams as several beams), total mass and
/// CG (1e-9 relative; a fragment's mass is compared where both weigh) — or, for INP,
/// the writer refuses, naming the card and where it is, for the reason listed in
/// `INP_REFUSALS`. This is the check `seaload convert` makes before it writes a file.
#[test]
#[cfg_attr(
    not(shared_decks),
    ignore = "../shared/real-decks is not beside this checkout"
)]
fn real_decks_convert_and_read_back_to_the_same_model() {
    use seaload::bdf::{FieldWidth, read_bdf_bytes, write_bdf};
    use seaload::deck::{
        READ_BACK_TOLERANCE, READ_BACK_TOLERANCE_SMALL_FIELD, ReadBackCheck, read_back_differences,
    };
    use seaload::inp::{InpOptions, read_inp_bytes, write_inp_with};

    let root = shared();
    let oracle = oracle();
    let files = oracle["files"].as_object().unwrap();
    let symbols = symbols(&root);
    let mut failures = Vec::new();
    let mut converted = 0;
    let mut to_inp = Vec::new();
    let mut refused = Vec::new();
    for (rel, o) in files {
        if EXPECTED_ERRORS.iter().any(|e| e.0 == rel) {
            continue;
        }
        let partial = is_fragment(rel, o);
        let opts = ReadOptions {
            symbols: symbols.clone(),
            partial,
            ..Default::default()
        };
        let model = match read_bdf(&root.join(rel), &opts) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!("{rel}: not read: {e}"));
                continue;
            }
        };
        let back_opts = ReadOptions {
            units: model.units,
            partial,
            ..Default::default()
        };
        converted += 1;
        for (width, tol) in [
            (FieldWidth::Large, READ_BACK_TOLERANCE),
            (FieldWidth::Small, READ_BACK_TOLERANCE_SMALL_FIELD),
        ] {
            let mut buf = Vec::new();
            write_bdf(&model, &mut buf, width).unwrap();
            let check = ReadBackCheck {
                partial,
                ..ReadBackCheck::new(tol)
            };
            match read_bdf_bytes("converted.bdf", &buf, &back_opts) {
                Ok(back) => {
                    let (diffs, w) = read_back_differences(&model, &back, &check);
                    if !diffs.is_empty() || w.is_err() {
                        failures.push(format!(
                            "{rel}: BDF → BDF ({width:?}) differs: {diffs:?} {w:?}"
                        ));
                    }
                }
                Err(e) => failures.push(format!(
                    "{rel}: BDF → BDF ({width:?}) does not read back:\n{e}"
                )),
            }
        }
        let mut buf = Vec::new();
        let report = write_inp_with(&model, &mut buf, InpOptions::default()).unwrap();
        let check = ReadBackCheck {
            partial,
            added_nodes: report.added_nodes,
            added_elements: report.added_elements,
            ..ReadBackCheck::new(READ_BACK_TOLERANCE)
        };
        let back = read_inp_bytes("converted.inp", &buf, &back_opts);
        let diffs = match &back {
            Ok(back) => read_back_differences(&model, back, &check).0,
            Err(e) => vec![format!("does not read back: {e}")],
        };
        let expected = INP_REFUSALS
            .iter()
            .find(|r| r.0 == rel)
            .map(|r| (r.1, r.2))
            .or_else(|| {
                // a fragment whose sections name materials of another file
                let outside = partial
                    && report
                        .refused
                        .iter()
                        .any(|r| r.contains(INP_FRAGMENT_MATERIALS));
                outside.then_some((
                    INP_FRAGMENT_MATERIALS,
                    "a fragment naming materials of another file",
                ))
            });
        match (report.refused.is_empty(), expected) {
            (true, None) if diffs.is_empty() => to_inp.push(format!(
                "{rel}{}",
                if report.added_elements > 0 {
                    format!(
                        " ({} nodes and {} elements added)",
                        report.added_nodes, report.added_elements
                    )
                } else {
                    String::new()
                }
            )),
            (true, None) => failures.push(format!(
                "{rel}: BDF → INP differs and the writer refused nothing: {diffs:?}; not carried: {:?}",
                report.lost
            )),
            (true, Some(r)) => failures.push(format!(
                "{rel}: BDF → INP is not refused, but a refusal is listed ({})",
                r.1
            )),
            (false, None) => failures.push(format!(
                "{rel}: BDF → INP refused: {:?}",
                report.refused
            )),
            (false, Some((needle, why))) => {
                if !report.refused.iter().any(|r| r.contains(needle)) {
                    failures.push(format!(
                        "{rel}: BDF → INP refused, but no refusal contains {needle:?}: {:?}",
                        report.refused
                    ));
                }
                refused.push(format!("{rel}: INP refused as expected ({why})"));
            }
        }
    }
    eprintln!("{}", refused.join("\n"));
    eprintln!(
        "converted to INP and read back the same:\n  {}",
        to_inp.join("\n  ")
    );
    eprintln!(
        "{converted} decks converted BDF → BDF and read back, {} of them BDF → INP too",
        to_inp.len()
    );
    assert!(
        failures.is_empty(),
        "{} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(converted >= 30, "too few decks converted: {converted}");
}

/// api3.bdf's two CBENDs by hand. Both join GA 6901 (0,0,0) to GB 6904 (1,1,0) with
/// GEOM 1 (the centre of curvature on the line from GA towards G0): 6901 towards G0 6903
/// (0,1,0), whose centre is (0,1,0); 6902 towards G0 6902 (1,0,0), centre (1,0,0). Both
/// are quarter circles of radius 1: length π/2, centroid at 2√2/π from the centre on the
/// bisector, i.e. (2/π, 1 − 2/π, 0) and (1 − 2/π, 2/π, 0). MAT1 1 has ρ = 2.038685;
/// PBEND 6901 has A = 1, PBEND 6902 is a pipe of mean radius 0.3285 and wall 0.4845,
/// area 2π·0.3285·0.4845. The deck's mass is pyNastran's without its CBEND mass (ρ·A·√2
/// of 6901 on the chord's midpoint (0.5, 0.5, 0); it gives the pipe no area) plus these
/// two arcs. Before CBEND was read, seaload's mass was 16 % short (15.116 of 18.0).
#[test]
#[cfg_attr(
    not(shared_decks),
    ignore = "../shared/real-decks is not beside this checkout"
)]
fn api3_cbend_mass_by_hand() {
    use std::f64::consts::PI;
    let rel = "pynastran/other/api3.bdf";
    let model = read_bdf(&shared().join(rel), &ReadOptions::default()).unwrap();
    let props = mass_model(&model).unwrap().properties();
    let oracle = oracle();
    let o = &oracle["files"][rel];
    let py_total = o["mass"].as_f64().unwrap();
    let py_cg: Vec<f64> = (0..3).map(|k| o["cg"][k].as_f64().unwrap()).collect();
    let py_bend = o["mass_by_type"]["CBEND"].as_f64().unwrap();
    let rho = 2.038685;
    assert!(
        (py_bend - rho * 2f64.sqrt()).abs() < 1e-9,
        "pyNastran's CBEND mass is ρ·A·√2"
    );
    let m1 = rho * 1.0 * PI / 2.0;
    let m2 = rho * (2.0 * PI * 0.3285 * 0.4845) * PI / 2.0;
    let c1 = [2.0 / PI, 1.0 - 2.0 / PI, 0.0];
    let c2 = [1.0 - 2.0 / PI, 2.0 / PI, 0.0];
    let total = py_total - py_bend + m1 + m2;
    let chord_mid = [0.5, 0.5, 0.0];
    let cg: Vec<f64> = (0..3)
        .map(|k| (py_total * py_cg[k] - py_bend * chord_mid[k] + m1 * c1[k] + m2 * c2[k]) / total)
        .collect();
    let rel_err = (props.total - total).abs() / total;
    eprintln!(
        "api3.bdf: mass {:.9} (by hand {total:.9}, rel. {rel_err:.1e}); pyNastran {py_total:.9}",
        props.total
    );
    assert!(rel_err < 1e-6, "mass {} vs {total} by hand", props.total);
    let d = (0..3)
        .map(|k| (props.cg_model[k] - cg[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        d < 1e-6,
        "CG {:?} vs {cg:?} by hand ({d:e})",
        props.cg_model
    );
    assert!(!model.unsupported.contains_key("CBEND"));
}

/// The real decks whose INP conversion needed CBEND arcs and CONRODs (api3.bdf: two
/// quarter-circle CBENDs, one a pipe; W1000BOstat.dat: a CONROD), written for CalculiX:
/// CalculiX's element mass (EMAS, point masses aside) is seaload's, to its seven printed
/// digits for api3 (21.52105 kg) and to 4e-6 for W1000BOstat, whose warped quads
/// CalculiX weighs by its expanded solids (formats/inp.md). Needs ../shared and
/// CalculiX (`SEALOAD_CCX` or `ccx`; a missing one fails in CI).
#[test]
#[cfg_attr(
    not(shared_decks),
    ignore = "../shared/real-decks is not beside this checkout"
)]
fn real_decks_with_cbends_and_conrods_weigh_the_same_in_calculix() {
    use seaload::inp::{InpOptions, write_inp_with};
    use support::solvers::{Solver, ccx_mass_only, run_dir, solver_or_skip};
    let Some(ccx) = solver_or_skip(
        Solver::Ccx,
        "real_decks_with_cbends_and_conrods_weigh_the_same_in_calculix",
    ) else {
        return;
    };
    let root = shared();
    for (rel, tol) in [
        ("pynastran/other/api3.bdf", 1e-6),
        ("pynastran/support_structure/W1000BOstat.dat", 1e-5),
    ] {
        let model = read_bdf(&root.join(rel), &ReadOptions::default()).unwrap();
        let masses = mass_model(&model).unwrap();
        let points: f64 = ["CONM2", "CONM1", "CMASS2"]
            .iter()
            .filter_map(|k| masses.breakdown.get(k))
            .sum();
        let ours = masses.properties().total - points;
        let name = rel.rsplit('/').next().unwrap().replace('.', "_");
        let dir = run_dir(&format!("real_ccx_{name}"));
        let inp = dir.join("deck.inp");
        let mut buf = Vec::new();
        let o = InpOptions {
            nsm_as_density: true,
            calculix: true,
        };
        let report = write_inp_with(&model, &mut buf, o).unwrap();
        assert!(report.refused.is_empty(), "{rel}: {:?}", report.refused);
        std::fs::write(&inp, &buf).unwrap();
        let theirs = ccx_mass_only(&ccx, &inp, &dir).unwrap();
        let rel_err = (theirs - ours).abs() / ours;
        eprintln!("{rel}: CalculiX element mass {theirs:e}, seaload {ours:e} (rel. {rel_err:.1e})");
        assert!(rel_err <= tol, "{rel}: CalculiX {theirs} vs seaload {ours}");
    }
}
