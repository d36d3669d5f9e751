//! `seaload check MODEL LOADS`: equilibrium and support reactions of every load case.

use std::io::Write;
use std::path::PathBuf;

use super::{Cli, CliError, DeckArgs, Exit, write_json};
use seaload::loads::{
    CheckReport, Support, choose_support, read_load_cases, support_from_constraints, support_on,
};
use seaload::model::mass::mass_model;

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// The deck with the load cases: Nastran (SUBCASEs with LOAD = n, or the load sets of
    /// a bare bulk file) or INP (*STEP with *CLOAD and *DLOAD GRAV). It may include MODEL.
    #[arg(value_name = "LOADS")]
    loads: PathBuf,
    /// Print the result as JSON (SI units) on stdout.
    #[arg(long)]
    json: bool,
    /// Largest imbalance ratio and largest reaction ratio that pass.
    #[arg(long, value_name = "T", default_value_t = 1e-6)]
    tolerance: f64,
    /// The support's three grids A,B,C (A: 1 2 3, B: two, C: one component, see
    /// formats/loads.md) instead of the deck's own determinate set or the automatic choice.
    #[arg(long, value_name = "A,B,C")]
    support: Option<String>,
}

fn parse_support(text: &str) -> Result<[u32; 3], CliError> {
    let ids: Vec<&str> = text.split(',').map(str::trim).collect();
    let bad = || {
        CliError::input(format!(
            "error: --support: expected three grid ids A,B,C, found {text:?}"
        ))
    };
    if ids.len() != 3 {
        return Err(bad());
    }
    let mut out = [0u32; 3];
    for (i, s) in ids.iter().enumerate() {
        out[i] = s.parse().map_err(|_| bad())?;
    }
    Ok(out)
}

/// Runs `check`.
pub fn run(args: &CheckArgs, cli: &Cli) -> Result<Exit, CliError> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        return Err(CliError::input(format!(
            "error: --tolerance: expected a non-negative number, found {}",
            args.tolerance
        )));
    }
    let override_nodes = args.support.as_deref().map(parse_support).transpose()?;
    let model = args.deck.read()?;
    let mass = mass_model(&model)
        .map_err(|e| CliError::input(format!("error: {}: {e}", args.deck.model.display())))?;
    let opts = seaload::bdf::ReadOptions {
        units: model.units,
        symbols: std::env::vars().collect(),
        ..Default::default()
    };
    let read = read_load_cases(&args.loads, &model, &opts)
        .map_err(|e| CliError::input(format!("error: {e}")))?;
    let mut notes = read.notes.clone();
    let support_err =
        |e: seaload::loads::LoadsError| CliError::input(format!("error: --support: {e}"));
    let (support, source): (Support, String) = if let Some(nodes) = override_nodes {
        (
            support_on(&model, nodes).map_err(support_err)?,
            "--support".into(),
        )
    } else if let Some(list) = &read.support {
        match support_from_constraints(&model, list) {
            Ok(s) => (s, "deck".into()),
            Err(e) => {
                notes.push(format!("the deck's support is not used: {e}"));
                (
                    choose_support(&model).map_err(|e| CliError::input(format!("error: {e}")))?,
                    "automatic".into(),
                )
            }
        }
    } else {
        (
            choose_support(&model).map_err(|e| CliError::input(format!("error: {e}")))?,
            "automatic".into(),
        )
    };
    if read.cases.is_empty() {
        return Err(CliError::input(format!(
            "error: {}: no load case found",
            args.loads.display()
        )));
    }
    let report = CheckReport::new(
        &model,
        &mass,
        &read.cases,
        &support,
        &source,
        args.tolerance,
        (
            &args.deck.model.display().to_string(),
            &args.loads.display().to_string(),
        ),
        notes,
    )
    .map_err(|e| CliError::input(format!("error: {}: {e}", args.loads.display())))?;
    let pass = report.pass;
    let exit = if pass { Exit::Ok } else { Exit::CheckFailed };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(&mut out, &report)?;
        return Ok(exit);
    }
    if cli.quiet {
        return Ok(exit);
    }
    writeln!(
        out,
        "support ({}): {}  condition number {:.3e}",
        report.support.source,
        support.describe(),
        support.condition_number
    )?;
    writeln!(
        out,
        "{:>8}  {:>12}  {:>10}  {:>10}  {:>10}  result  name",
        "case", "load (N)", "imbalance", "max react.", "tolerance"
    )?;
    for c in &report.load_cases {
        writeln!(
            out,
            "{:>8}  {:>12.5e}  {:>10.3e}  {:>10.3e}  {:>10.1e}  {:<6}  {}",
            c.id,
            c.load_magnitude,
            c.imbalance_ratio,
            c.max_reaction_ratio,
            args.tolerance,
            if c.pass { "pass" } else { "FAIL" },
            c.name
        )?;
    }
    for n in &report.notes {
        writeln!(out, "note: {n}")?;
    }
    Ok(exit)
}
