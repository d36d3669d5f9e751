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
        r#"[model]
fixture = "barge"

[hydro]
omega = { min = 0.2, max = 1.8, count = 10 }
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
select = ["max:vbm@0.5", "min:vbm@0.5", "max:heave"]
min_spacing = 3.0

[output]
plots = false
"#,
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
    assert_eq!(magnitudes.len(), 3, "three events");
    if let Some(exe) = mystran {
        let work = run_dir("run_end_to_end_mystran");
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
                "MYSTRAN case {}: largest reaction / load {ratio:.3e}",
                k + 1
            );
            assert!(ratio < 1e-6, "MYSTRAN case {}: {ratio:e}", k + 1);
        }
    }
    if let Some(exe) = ccx {
        let work = run_dir("run_end_to_end_ccx");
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
                "CalculiX case {}: largest reaction / load {ratio:.3e}",
                k + 1
            );
            assert!(ratio < 1e-6, "CalculiX case {}: {ratio:e}", k + 1);
        }
    }
}
