//! `seaload convert IN OUT`: a deck from one format into the other (or the same one).

use std::io::Write;
use std::path::PathBuf;

use super::{Cli, CliError, DeckArgs, Exit, write_atomically};

use seaload::bdf::{FieldWidth, ReadOptions, read_bdf_bytes, write_bdf};
use seaload::deck::{
    READ_BACK_TOLERANCE, READ_BACK_TOLERANCE_SMALL_FIELD, ReadBackCheck, format_of,
    read_back_differences,
};
use seaload::inp::{InpOptions, read_inp_bytes, write_inp_with};
use seaload::model::DeckFormat;
use seaload::model::mass::check_unread_mass;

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
    /// Convert even though cards that carry mass are not read (and so not written):
    /// the output then weighs less than the input. Without it the conversion is refused
    /// (exit 1) and names them.
    #[arg(long)]
    allow_unread_mass: bool,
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
    // mass that seaload does not read is not written either
    if let Err(e) = check_unread_mass(&model, args.allow_unread_mass) {
        return Err(CliError::new(
            format!(
                "error: {}: {e}; the converted deck would not have them either, so it was not \
                 written; --allow-unread-mass converts without them",
                args.deck.model.display()
            ),
            Exit::CheckFailed,
        ));
    }
    let mut lost: Vec<String> = Vec::new();
    let mut refused: Vec<String> = Vec::new();
    let mut check = ReadBackCheck {
        partial: args.deck.partial,
        ..ReadBackCheck::new(if format == DeckFormat::Bdf && args.small_field {
            READ_BACK_TOLERANCE_SMALL_FIELD
        } else {
            READ_BACK_TOLERANCE
        })
    };
    // the deck is written into memory, read back and compared with the model before it
    // goes to disk (atomically): a conversion that would not read back to the same model
    // leaves no file
    let mut bytes: Vec<u8> = Vec::new();
    match format {
        DeckFormat::Inp => {
            let opts = InpOptions {
                nsm_as_density: args.nsm_as_density,
                calculix: args.calculix,
            };
            let report = write_inp_with(&model, &mut bytes, opts)?;
            lost = report.lost;
            refused = report.refused;
            check.added_nodes = report.added_nodes;
            check.added_elements = report.added_elements;
        }
        DeckFormat::Bdf => {
            let width = if args.small_field {
                FieldWidth::Small
            } else {
                FieldWidth::Large
            };
            write_bdf(&model, &mut bytes, width)?;
            // elements without a section (from an INP deck) name a property that the
            // BDF does not define: a fragment's business, not a whole deck's
            let written = |pid: u32| {
                model.foreign_cards.iter().any(|(_, raw)| {
                    raw.first().and_then(|f| f.trim().parse::<u32>().ok()) == Some(pid)
                })
            };
            let bare: Vec<&seaload::model::Element> = model
                .elements
                .iter()
                .filter(|e| {
                    model.foreign.contains_key(&e.pid)
                        && model.property(e.pid).is_none()
                        && !written(e.pid)
                })
                .collect();
            if let Some(first) = bare.first() {
                let (card, id, n, pid) = (first.card.name(), first.id, bare.len(), first.pid);
                if args.deck.partial {
                    lost.push(format!(
                        "{n} × elements without a section (the first {card} {id}), written \
                         naming property {pid}, which the fragment does not define"
                    ));
                } else {
                    refused.push(format!(
                        "{}: {card} {id}: {n} elements have no section, and a Nastran element \
                         must name a property (the BDF would name property {pid}, which it \
                         does not define); give them a section, or convert with --partial to \
                         write a fragment",
                        model.sources.location(first.span)
                    ));
                }
            }
            let sets = model.sets.len();
            if sets > 0 {
                lost.push(format!(
                    "{sets} × named node/element sets (bulk data has no named sets)"
                ));
            }
            for (card, n) in &model.unsupported {
                // unread property and material cards are written back as read
                let kept = model.foreign_cards.iter().filter(|c| c.0 == *card).count();
                if kept < *n {
                    lost.push(format!("{} × {card} (not read from the input)", n - kept));
                }
            }
        }
    }
    verify_read_back(args, &model, format, &bytes, &lost, &refused, &check)?;
    write_atomically(&args.out, |w| w.write_all(&bytes))?;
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

/// Reads the written deck back (from memory, with the input's units) and compares it
/// with the model converted: counts, mass and CG ([`read_back_differences`]). What the
/// writer could not say without changing the model (`refused`), a difference, or a
/// deck that does not read, is a failed check (exit 1) naming the cards, what differs
/// and what the output format could not carry.
fn verify_read_back(
    args: &ConvertArgs,
    model: &seaload::model::Model,
    format: DeckFormat,
    bytes: &[u8],
    lost: &[String],
    refused: &[String],
    check: &ReadBackCheck,
) -> Result<(), CliError> {
    let units: seaload::units::UnitSystem = args
        .deck
        .units
        .parse()
        .map_err(|e| CliError::input(format!("error: --units: {e}")))?;
    let opts = ReadOptions {
        units,
        partial: args.deck.partial,
        ..Default::default()
    };
    let name = args.out.display().to_string();
    let back = match format {
        DeckFormat::Inp => read_inp_bytes(&name, bytes, &opts),
        DeckFormat::Bdf => read_bdf_bytes(&name, bytes, &opts),
    };
    let listed = || {
        let mut s = String::new();
        if !refused.is_empty() {
            s.push_str(&format!(
                "\nwhat the output format cannot say without changing the model:\n  {}",
                refused.join("\n  ")
            ));
        }
        if !lost.is_empty() {
            s.push_str(&format!(
                "\nwhat it leaves out as well:\n  {}",
                lost.join("\n  ")
            ));
        }
        s
    };
    let (diffs, weighed) = match &back {
        Ok(m) => read_back_differences(model, m, check),
        Err(_) => (Vec::new(), Ok(())),
    };
    if !refused.is_empty() {
        let differs = match &back {
            Err(_) => "; it does not read back either".to_string(),
            Ok(_) if !diffs.is_empty() => format!(
                "; read back, it differs (tolerance {:e}):\n  {}",
                check.tolerance,
                diffs.join("\n  ")
            ),
            Ok(_) => String::new(),
        };
        return Err(CliError::new(
            format!(
                "error: {}: the converted deck would not hold the same model, so it was not written{differs}{}",
                args.out.display(),
                listed()
            ),
            Exit::CheckFailed,
        ));
    }
    if let Err(e) = &back {
        return Err(CliError::new(
            format!(
                "error: {}: the converted deck does not read back, so it was not written:\n{}{}",
                args.out.display(),
                super::render_read_error(e),
                listed()
            ),
            Exit::CheckFailed,
        ));
    }
    if !diffs.is_empty() {
        return Err(CliError::new(
            format!(
                "error: {}: the converted deck does not read back to the same model (tolerance {:e}), so it was not written:\n  {}{}",
                args.out.display(),
                check.tolerance,
                diffs.join("\n  "),
                listed()
            ),
            Exit::CheckFailed,
        ));
    }
    if let Err(e) = weighed {
        return Err(CliError::input(format!(
            "error: {}: the model cannot be weighed ({e}), so its conversion cannot be checked",
            args.deck.model.display()
        )));
    }
    Ok(())
}
