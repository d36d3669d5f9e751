//! `seaload info MODEL`: read a deck and summarise it.

use std::collections::BTreeMap;
use std::io::Write;

use serde::Serialize;

use super::{Cli, CliError, DeckArgs, Exit, MassArgs, write_json};
use seaload::model::mass::mass_model;

/// Arguments of `info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    #[command(flatten)]
    deck: DeckArgs,
    #[command(flatten)]
    mass: MassArgs,
    /// Print the summary as JSON (SI units) on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Counts {
    nodes: usize,
    elements: BTreeMap<String, usize>,
    properties: usize,
    materials: usize,
    point_masses: usize,
    coordinate_systems: usize,
}

#[derive(Serialize)]
struct MassJson {
    total: f64,
    cg: [f64; 3],
    inertia_cg: [[f64; 3]; 3],
    breakdown: BTreeMap<&'static str, f64>,
}

#[derive(Serialize)]
struct InfoJson {
    format: &'static str,
    units: String,
    files: Vec<String>,
    counts: Counts,
    unsupported: BTreeMap<String, usize>,
    /// `null` for a fragment read with `--partial`.
    mass: Option<MassJson>,
    warnings: Vec<String>,
}

/// Runs `info`.
pub fn run(args: &InfoArgs, cli: &Cli) -> Result<Exit, CliError> {
    let model = args.deck.read()?;
    if !args.deck.partial {
        args.mass.check(&model, &args.deck.model)?;
    }
    let masses =
        if args.deck.partial {
            None
        } else {
            Some(mass_model(&model).map_err(|e| {
                CliError::input(format!("error: {}: {e}", args.deck.model.display()))
            })?)
        };
    let mut warnings = model.warnings.clone();
    if let Some(m) = &masses {
        warnings.extend(m.warnings.iter().cloned());
    }
    let info = InfoJson {
        format: model.format.name(),
        units: model.units.to_string(),
        files: model
            .sources
            .files()
            .iter()
            .map(|f| f.path.display().to_string())
            .collect(),
        counts: Counts {
            nodes: model.nodes.len(),
            elements: model.element_counts(),
            properties: model.properties.len(),
            materials: model.materials.len(),
            point_masses: model.point_masses.len(),
            coordinate_systems: model.coords.len(),
        },
        unsupported: model.unsupported.clone(),
        mass: masses.as_ref().map(|mm| {
            let props = mm.properties();
            let i = props.inertia_cg_model;
            MassJson {
                total: props.total,
                cg: [props.cg_model.x, props.cg_model.y, props.cg_model.z],
                inertia_cg: [0, 1, 2].map(|r| [i[(r, 0)], i[(r, 1)], i[(r, 2)]]),
                breakdown: mm.breakdown.clone(),
            }
        }),
        warnings,
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(&mut out, &info)?;
        return Ok(Exit::Ok);
    }
    if cli.quiet {
        return Ok(Exit::Ok);
    }
    writeln!(
        out,
        "{} ({} deck, {} units, {} file(s))",
        args.deck.model.display(),
        info.format,
        info.units,
        info.files.len()
    )?;
    if cli.verbose > 0 {
        for f in &info.files {
            writeln!(out, "  file             {f}")?;
        }
    }
    writeln!(out, "  grids            {}", info.counts.nodes)?;
    let total: usize = info.counts.elements.values().sum();
    let list: Vec<String> = info
        .counts
        .elements
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    writeln!(out, "  elements         {total} ({})", list.join(", "))?;
    writeln!(out, "  properties       {}", info.counts.properties)?;
    writeln!(out, "  materials        {}", info.counts.materials)?;
    writeln!(out, "  coord. systems   {}", info.counts.coordinate_systems)?;
    if !info.unsupported.is_empty() {
        let list: Vec<String> = info
            .unsupported
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        writeln!(out, "  not supported    {}", list.join(", "))?;
    }
    let Some(m) = &info.mass else {
        writeln!(
            out,
            "mass             not computed for a fragment (--partial)"
        )?;
        for w in &info.warnings {
            writeln!(out, "warning: {w}")?;
        }
        return Ok(Exit::Ok);
    };
    writeln!(out, "mass (SI, of the nodal-mass model)")?;
    writeln!(out, "  total            {:.6e} kg", m.total)?;
    writeln!(
        out,
        "  centre of gravity ({:.6}, {:.6}, {:.6}) m",
        m.cg[0], m.cg[1], m.cg[2]
    )?;
    // products below round-off of the largest entry are shown as 0
    let big = m
        .inertia_cg
        .iter()
        .flatten()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let shown = |v: f64| if v.abs() <= 1e-12 * big { 0.0 } else { v };
    let i = &m.inertia_cg;
    writeln!(
        out,
        "  inertia about CG  Ixx {:.6e}  Iyy {:.6e}  Izz {:.6e} kg·m²",
        i[0][0], i[1][1], i[2][2]
    )?;
    writeln!(
        out,
        "                    Ixy {:.6e}  Ixz {:.6e}  Iyz {:.6e}",
        shown(i[0][1]),
        shown(i[0][2]),
        shown(i[1][2])
    )?;
    let parts: Vec<String> = m
        .breakdown
        .iter()
        .map(|(k, v)| format!("{k} {v:.6e}"))
        .collect();
    writeln!(out, "  by card           {}", parts.join(", "))?;
    for w in &info.warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(Exit::Ok)
}
