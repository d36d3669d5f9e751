//! `seaload balance MODEL`: float the ship in still water with its own mass distribution
//! (sinkage, heel, trim) and report the hydrostatics there.

use std::io::Write;

use super::hull::{parse_selection, warning_line};
use super::{Cli, CliError, DeckArgs, Exit, MassArgs, WaterArgs, write_json};
use seaload::hull::HullOptions;
use seaload::hydrostatics::{BalanceError, BalanceOptions, balance};

/// Arguments of `balance`.
#[derive(Debug, clap::Args)]
pub struct BalanceArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// The outer shell: `auto` (the outer envelope), `pid:1,2,5-9` or `set:NAME`, as for
    /// `seaload hull`.
    #[arg(long, value_name = "SEL", default_value = "auto")]
    select: String,
    #[command(flatten)]
    water: WaterArgs,
    #[command(flatten)]
    mass: MassArgs,
    /// Newton iterations at most.
    #[arg(long, value_name = "N", default_value_t = 50)]
    max_iterations: usize,
    /// Print the result as JSON (SI units) on stdout.
    #[arg(long)]
    json: bool,
}

/// Runs `balance`.
pub fn run(args: &BalanceArgs, cli: &Cli) -> Result<Exit, CliError> {
    let selection =
        parse_selection(&args.select).map_err(|e| CliError::input(format!("error: {e}")))?;
    args.water.check()?;
    if args.max_iterations == 0 {
        return Err(CliError::input(
            "error: --max-iterations must be at least 1",
        ));
    }
    let file = args.deck.model.display();
    let ship = args.deck.ship(&HullOptions {
        selection,
        ..HullOptions::default()
    })?;
    args.mass.check(&ship.model, &args.deck.model)?;
    let (hull, mass, surface) = (&ship.hull, &ship.mass, &ship.surface);
    let options = BalanceOptions {
        rho_water_kg_m3: args.water.rho,
        g_m_s2: args.water.g,
        max_iterations: args.max_iterations,
        ..BalanceOptions::default()
    };
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for w in &hull.warnings {
            let line = warning_line(w.kind.name(), &w.message, &w.element_ids);
            writeln!(err, "warning: outer shell: {line}")?;
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let (result, exit) = match balance(surface, mass, &options) {
        Ok(r) => (r, Exit::Ok),
        Err(BalanceError::NoEquilibrium {
            iterations,
            force_rel,
            moment_rel,
            last,
        }) => {
            // the last iterate is still worth seeing (with `converged: false`)
            writeln!(
                err,
                "error: {file}: no equilibrium after {iterations} iterations: force residual \
                 {force_rel:.3e}, moment arm residual {moment_rel:.3e} (relative; tolerance 1e-9)"
            )?;
            (*last, Exit::CheckFailed)
        }
        Err(
            e @ (BalanceError::TooHeavy { .. }
            | BalanceError::Leak { .. }
            | BalanceError::BadInput { .. }),
        ) => {
            let exit = if matches!(e, BalanceError::BadInput { .. }) {
                Exit::BadInput
            } else {
                Exit::CheckFailed
            };
            return Err(CliError::new(format!("error: {file}: {e}"), exit));
        }
        Err(e) => return Err(CliError::input(format!("error: {file}: {e}"))),
    };
    if !cli.quiet {
        for w in &result.warnings {
            writeln!(err, "warning: {}", w)?;
        }
    }
    if args.json {
        write_json(&mut out, &result)?;
    } else if !cli.quiet || exit != Exit::Ok {
        writeln!(
            out,
            "{file}: still-water balance (rho {} kg/m3, g {} m/s2; outer shell {} elements, {})",
            args.water.rho,
            args.water.g,
            hull.faces.len(),
            if hull.closed { "closed" } else { "open" }
        )?;
        out.write_all(result.table().as_bytes())?;
        writeln!(
            out,
            "hydrostatic stiffness about the CG (earth axes; N/m, N/rad, N·m/m, N·m/rad):"
        )?;
        for row in &result.hydrostatic_stiffness {
            let cells: Vec<String> = row.iter().map(|c| format!("{c:>12.4e}")).collect();
            writeln!(out, "  {}", cells.join(" "))?;
        }
    }
    Ok(exit)
}
