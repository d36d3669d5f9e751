//! End to end (issue 11): `seaload run` on a small configuration of the barge fixture in
//! an Hs = 8 m head sea, then MYSTRAN on `loads.bdf` and CalculiX on `loads.inp` exactly as
//! written; every event case's largest support reaction is below 1e-6 of its load
//! magnitude in both solvers, as `check.json` predicted.
//!
//! Needs MYSTRAN and CalculiX (`SEALOAD_MYSTRAN` / `SEALOAD_CCX`, else on PATH); without
//! them this test prints that it was not run and returns, except in CI, where it fails.

mod support;

use std::process::Command;

use serde_json::Value;
use support::solvers::{Solver, ccx_node_forces, mystran_spc_forces, run_dir, solver_or_skip};

/// The small barge run of these tests (Hs = 8 m head sea, 40 s) for the `[model]` line
/// `model` and the events `select`.
fn barge_config(model: &str, select: &str) -> String {
    format!(
        r#"[model]
{model}

[hydro]
omega = {{ min = 0.2, max = 1.8, count = 10 }}
panels = 300
cache = ""

[sea]
hs = 8.0
tp = 10.0
components = 40
ramp = 10.0

[simulation]
duration = 40.0
dt = 0.1
compare_linear = false
compare_surfaces = false

[events]
select = [{select}]
min_spacing = 3.0

[output]
plots = false
"#
    )
}

/// The largest support reaction of every case of `out_dir`'s decks, in MYSTRAN and
/// CalculiX as written, below 1e-6 of the case's load magnitude (from check.json).
fn decks_balance_in_the_solvers(
    out_dir: &std::path::Path,
    mystran: Option<std::path::PathBuf>,
    ccx: Option<std::path::PathBuf>,
    name: &str,
    cases: usize,
) {
    let check: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("check.json")).unwrap())
            .unwrap();
    assert_eq!(check["pass"], true);
    // the load magnitude of every case, from seaload's check of the BDF deck
    let bdf_check = &check["decks"][0];
    assert_eq!(bdf_check["loads"], "loads.bdf");
    let magnitudes: Vec<f64> = bdf_check["load_cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["load_magnitude"].as_f64().unwrap())
        .collect();
    assert_eq!(magnitudes.len(), cases);
    if let Some(exe) = mystran {
        let work = run_dir(&format!("{name}_mystran"));
        std::fs::copy(out_dir.join("loads.bdf"), work.join("loads.bdf")).unwrap();
        let cases = mystran_spc_forces(&exe, &work, "loads.bdf").unwrap();
        assert_eq!(cases.len(), magnitudes.len(), "MYSTRAN subcases");
        for (k, rows) in cases.iter().enumerate() {
            let max = rows
                .iter()
                .flat_map(|r| r.2.iter().map(|v| v.abs()))
                .fold(0.0f64, f64::max);
            let ratio = max / magnitudes[k];
            eprintln!(
                "{name}: MYSTRAN case {}: largest reaction / load {ratio:.3e}",
                k + 1
            );
            assert!(ratio < 1e-6, "MYSTRAN case {}: {ratio:e}", k + 1);
        }
    }
    if let Some(exe) = ccx {
        let work = run_dir(&format!("{name}_ccx"));
        std::fs::copy(out_dir.join("loads.inp"), work.join("job.inp")).unwrap();
        let steps = ccx_node_forces(&exe, &work, "SEALOAD_GROUND").unwrap();
        assert_eq!(steps.len(), magnitudes.len(), "CalculiX steps");
        for (k, rows) in steps.iter().enumerate() {
            let max = rows
                .iter()
                .flat_map(|r| r.1.iter().map(|v| v.abs()))
                .fold(0.0f64, f64::max);
            let ratio = max / magnitudes[k];
            eprintln!(
                "{name}: CalculiX case {}: largest reaction / load {ratio:.3e}",
                k + 1
            );
            assert!(ratio < 1e-6, "CalculiX case {}: {ratio:e}", k + 1);
        }
    }
}

/// A user's deck in several files, with executive and case control, its grids in an
/// include file in a subfolder (issue 24 item 1: `loads.bdf` included the main file,
/// and MYSTRAN, which reads one INCLUDE level, found no elements). With the default
/// `output.model = "auto"` both decks carry the model inline, copied by seaload's
/// writer, and run as written in MYSTRAN and CalculiX (copied alone into a fresh folder)
/// with reactions below 1e-6 of the loads.
#[test]
fn a_multi_file_deck_gives_decks_that_run_as_written() {
    let mystran = solver_or_skip(Solver::Mystran, "run_solvers");
    let ccx = solver_or_skip(Solver::Ccx, "run_solvers");
    if mystran.is_none() && ccx.is_none() {
        return;
    }
    let dir = run_dir("run_multi_file");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/barge.bdf"))
        .unwrap();
    let (mut main, mut grids) = (String::new(), String::new());
    let mut in_grid = false;
    for line in text.lines() {
        in_grid = line.starts_with("GRID") || (in_grid && line.starts_with('*'));
        let to = if in_grid { &mut grids } else { &mut main };
        if !in_grid && line.trim_end() == "ENDDATA" {
            to.push_str("INCLUDE 'mesh/grids.bdf'\n");
        }
        to.push_str(line);
        to.push('\n');
    }
    assert!(grids.lines().count() > 1000 && main.contains("INCLUDE"));
    std::fs::create_dir_all(dir.join("deck/mesh")).unwrap();
    std::fs::write(dir.join("deck/mesh/grids.bdf"), grids).unwrap();
    std::fs::write(
        dir.join("deck/barge.bdf"),
        format!("SOL 101\nCEND\nTITLE = the user's own analysis\nBEGIN BULK\n{main}"),
    )
    .unwrap();
    std::fs::write(
        dir.join("barge.toml"),
        barge_config(
            "path = \"deck/barge.bdf\"",
            "\"max:vbm@0.5\", \"min:vbm@0.5\"",
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(["run", "barge.toml", "-o", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "seaload run: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out_dir = dir.join("out");
    let deck = std::fs::read_to_string(out_dir.join("loads.bdf")).unwrap();
    assert!(!deck.contains("INCLUDE"), "the model inline");
    assert_eq!(
        deck.matches("CEND").count(),
        1,
        "the deck's own control only"
    );
    decks_balance_in_the_solvers(&out_dir, mystran, ccx, "run_multi_file", 2);

    // asked to include it, the run refuses: the main file has control sections
    let cfg = std::fs::read_to_string(dir.join("barge.toml")).unwrap();
    std::fs::write(
        dir.join("include.toml"),
        cfg.replace("plots = false", "plots = false\nmodel = \"include\""),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(["run", "include.toml", "-o", "inc"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("output.model = \"include\"") && err.contains("executive or case control"),
        "{err}"
    );
}

#[test]
fn run_decks_balance_in_mystran_and_calculix() {
    let mystran = solver_or_skip(Solver::Mystran, "run_solvers");
    let ccx = solver_or_skip(Solver::Ccx, "run_solvers");
    if mystran.is_none() && ccx.is_none() {
        return;
    }
    let dir = run_dir("run_end_to_end");
    let cfg = dir.join("barge.toml");
    std::fs::write(
        &cfg,
        barge_config(
            "fixture = \"barge\"",
            "\"max:vbm@0.5\", \"min:vbm@0.5\", \"max:heave\"",
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(["run", "barge.toml", "-o", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "seaload run: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    decks_balance_in_the_solvers(&dir.join("out"), mystran, ccx, "run_end_to_end", 3);
}
