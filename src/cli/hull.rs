//! `seaload hull MODEL`: select the outer shell, orient it out of the ship, report it and
//! optionally write it as `.vtu` for ParaView.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use serde::Serialize;

use super::{Cli, CliError, DeckArgs, Exit, write_atomically, write_json};
use seaload::hull::{HullOptions, Selection, extract_hull};
use seaload::model::Id;

/// Arguments of `hull`.
#[derive(Debug, clap::Args)]
pub struct HullArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// Which shell elements: `auto` (the outer envelope), `pid:1,2,5-9` (property ids) or
    /// `set:NAME` (an element or node set, or the properties of that name).
    #[arg(long, value_name = "SEL", default_value = "auto")]
    select: String,
    /// Write the selected, oriented elements as a VTK unstructured grid (.vtu).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Gauss points per direction on quadrilaterals (1 to 5).
    #[arg(long, value_name = "N", default_value_t = 2)]
    quad_order: usize,
    /// Gauss points on triangles (1, 3, 6 or 7).
    #[arg(long, value_name = "N", default_value_t = 3)]
    tri_points: usize,
    /// Print the summary as JSON (SI units) on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct WarningJson {
    kind: &'static str,
    element_ids: Vec<Id>,
    edges: Vec<[Id; 2]>,
    message: String,
}

#[derive(Serialize)]
struct PidJson {
    pid: Id,
    elements: usize,
    area: f64,
    flipped: usize,
}

#[derive(Serialize)]
struct HullJson {
    selection: String,
    elements: usize,
    area: f64,
    closed: bool,
    /// Enclosed volume (m³) by the divergence theorem; `null` when open.
    volume: Option<f64>,
    flipped: usize,
    gauss_points: usize,
    by_pid: Vec<PidJson>,
    warnings: Vec<WarningJson>,
    output: Option<String>,
}

/// Parses `auto`, `pid:LIST` or `set:NAME` (`Selection`'s `FromStr`), the message naming
/// `--select`.
pub(super) fn parse_selection(s: &str) -> Result<Selection, String> {
    s.parse()
        .map_err(|e: seaload::hull::SelectionError| format!("--select {}: {}", e.text, e.why))
}

/// Runs `hull`.
pub fn run(args: &HullArgs, cli: &Cli) -> Result<Exit, CliError> {
    let selection =
        parse_selection(&args.select).map_err(|e| CliError::input(format!("error: {e}")))?;
    if let Some(out) = &args.output {
        if out.extension().and_then(|e| e.to_str()) != Some("vtu") {
            return Err(CliError::input(format!(
                "error: {}: the hull is written as VTK XML: give a .vtu file",
                out.display()
            )));
        }
        let same = match (
            std::fs::canonicalize(out),
            std::fs::canonicalize(&args.deck.model),
        ) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        if same {
            return Err(CliError::input(format!(
                "error: {}: refusing to overwrite the input deck",
                out.display()
            )));
        }
    }
    let model = args.deck.read()?;
    let options = HullOptions {
        selection,
        quad_order: args.quad_order,
        tri_points: args.tri_points,
    };
    let hull = extract_hull(&model, &options)
        .map_err(|e| CliError::input(format!("error: {}: {e}", args.deck.model.display())))?;
    if let Some(out) = &args.output {
        write_atomically(out, |mut w| {
            seaload::report::vtu::write_hull_vtu(&hull, &mut w)
        })?;
    }
    let mut by_pid: BTreeMap<Id, PidJson> = BTreeMap::new();
    for f in &hull.faces {
        let p = by_pid.entry(f.pid).or_insert(PidJson {
            pid: f.pid,
            elements: 0,
            area: 0.0,
            flipped: 0,
        });
        p.elements += 1;
        p.area += f.area_m2();
        p.flipped += usize::from(f.flipped);
    }
    let summary = HullJson {
        selection: args.select.clone(),
        elements: hull.faces.len(),
        area: hull.area_m2(),
        closed: hull.closed,
        volume: hull.closed.then(|| hull.volume_m3()),
        flipped: hull.flipped_count(),
        gauss_points: hull.faces.iter().map(|f| f.gauss.len()).sum(),
        by_pid: by_pid.into_values().collect(),
        warnings: hull
            .warnings
            .iter()
            .map(|w| WarningJson {
                kind: w.kind.name(),
                element_ids: w.element_ids.clone(),
                edges: w.edges.clone(),
                message: w.message.clone(),
            })
            .collect(),
        output: args.output.as_ref().map(|p| p.display().to_string()),
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(&mut out, &summary)?;
        return Ok(Exit::Ok);
    }
    if cli.quiet {
        return Ok(Exit::Ok);
    }
    writeln!(
        out,
        "{}: hull by --select {}",
        args.deck.model.display(),
        summary.selection
    )?;
    writeln!(out, "  elements      {}", summary.elements)?;
    writeln!(out, "  area          {:.3} m²", summary.area)?;
    writeln!(
        out,
        "  closed        {}",
        if summary.closed { "yes" } else { "no" }
    )?;
    if let Some(v) = summary.volume {
        writeln!(
            out,
            "  volume        {v:.3} m³ (enclosed, divergence theorem)"
        )?;
    }
    writeln!(
        out,
        "  flipped       {} (outward normal opposite to the element's own)",
        summary.flipped
    )?;
    writeln!(out, "  gauss points  {}", summary.gauss_points)?;
    writeln!(
        out,
        "  {:>8} {:>9} {:>14} {:>8}",
        "PID", "elements", "area m²", "flipped"
    )?;
    for p in &summary.by_pid {
        writeln!(
            out,
            "  {:>8} {:>9} {:>14.3} {:>8}",
            p.pid, p.elements, p.area, p.flipped
        )?;
    }
    if let Some(o) = &summary.output {
        writeln!(out, "  written       {o}")?;
    }
    for w in &summary.warnings {
        writeln!(
            out,
            "warning: {}",
            warning_line(w.kind, &w.message, &w.element_ids)
        )?;
    }
    Ok(Exit::Ok)
}

/// `kind: message (elements 1 2 3 ...)`, at most ten ids shown.
pub(super) fn warning_line(kind: &str, message: &str, element_ids: &[Id]) -> String {
    let shown: Vec<String> = element_ids.iter().take(10).map(|i| i.to_string()).collect();
    format!(
        "{kind}: {message} (elements {}{})",
        shown.join(" "),
        if element_ids.len() > 10 { " ..." } else { "" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selections_parse() {
        assert_eq!(parse_selection("auto"), Ok(Selection::Auto));
        assert_eq!(
            parse_selection("pid:3, 1,5-7"),
            Ok(Selection::Pids(vec![1, 3, 5, 6, 7]))
        );
        assert_eq!(
            parse_selection("set:HULL"),
            Ok(Selection::Set("HULL".into()))
        );
        for bad in ["pid:", "pid:1,x", "pid:7-5", "set:", "hull"] {
            assert!(parse_selection(bad).is_err(), "{bad}");
        }
    }
}
