//! `seaload convert IN OUT`: a deck from one format into the other (or the same one).

use std::io::Write;
use std::path::PathBuf;

use super::{Cli, CliError, DeckArgs, Exit, write_atomically};
use seaload::bdf::{FieldWidth, write_bdf};
use seaload::deck::format_of;
use seaload::inp::{InpOptions, write_inp_with};
use seaload::model::DeckFormat;

/// Arguments of `convert`.
#[derive(Debug, clap::Args)]
pub struct ConvertArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// The deck to write: Nastran (.bdf, .dat, .nas, .bulk, .blk) or Abaqus (.inp),
    /// by its extension, in the input's unit system.
    #[arg(value_name = "OUT")]
    out: PathBuf,
    /// INP output: non-structural mass as extra density of a copy of each section's
    /// material instead of *NONSTRUCTURAL MASS; the mass is the same.
    #[arg(long)]
    nsm_as_density: bool,
    /// INP output for CalculiX: non-structural mass as density, *RIGID BODY with NSET=,
    /// beam shapes CalculiX lacks as squares of the same area.
    #[arg(long)]
    calculix: bool,
    /// BDF output in small (8-column) fields instead of large (16-column) ones; reals
    /// then keep fewer digits.
    #[arg(long)]
    small_field: bool,
}

/// Runs `convert`.
pub fn run(args: &ConvertArgs, cli: &Cli) -> Result<Exit, CliError> {
    let Some(format) = format_of(&args.out) else {
        return Err(CliError::input(format!(
            "error: {}: the output's extension must be .bdf, .dat, .nas, .bulk, .blk or .inp",
            args.out.display()
        )));
    };
    let model = args.deck.read()?;
    // never write over a file that was read
    let out_canon = std::fs::canonicalize(&args.out).ok();
    for f in model.sources.files() {
        if out_canon.is_some() && std::fs::canonicalize(&f.path).ok() == out_canon {
            return Err(CliError::input(format!(
                "error: {}: is an input of this conversion; it is not overwritten",
                args.out.display()
            )));
        }
    }
    let mut lost: Vec<String> = Vec::new();
    match format {
        DeckFormat::Inp => {
            let opts = InpOptions {
                nsm_as_density: args.nsm_as_density,
                calculix: args.calculix,
            };
            let mut report = None;
            write_atomically(&args.out, |mut w| {
                report = Some(write_inp_with(&model, &mut w, opts)?);
                Ok(())
            })?;
            lost = report.map(|r| r.lost).unwrap_or_default();
        }
        DeckFormat::Bdf => {
            let width = if args.small_field {
                FieldWidth::Small
            } else {
                FieldWidth::Large
            };
            write_atomically(&args.out, |mut w| write_bdf(&model, &mut w, width))?;
            let bare: usize = model
                .elements
                .iter()
                .filter(|e| model.foreign.contains_key(&e.pid) && model.property(e.pid).is_none())
                .count();
            if bare > 0 {
                lost.push(format!(
                    "{bare} × elements without a section (written naming a property that is not in the deck)"
                ));
            }
            let sets = model.sets.len();
            if sets > 0 {
                lost.push(format!(
                    "{sets} × named node/element sets (bulk data has no named sets)"
                ));
            }
            for (card, n) in &model.unsupported {
                lost.push(format!("{n} × {card} (not read from the input)"));
            }
        }
    }
    if !cli.quiet {
        let mut err = std::io::stderr().lock();
        writeln!(
            err,
            "wrote {} ({} nodes, {} elements, {} point masses)",
            args.out.display(),
            model.nodes.len(),
            model.elements.len(),
            model.point_masses.len()
        )?;
        if !lost.is_empty() {
            writeln!(err, "not carried over:")?;
            for l in &lost {
                writeln!(err, "  {l}")?;
            }
        }
        for w in &model.warnings {
            writeln!(err, "warning: {w}")?;
        }
    }
    Ok(Exit::Ok)
}
