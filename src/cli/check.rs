//! `seaload check MODEL LOADS`: equilibrium and support reactions of every load case.

use std::io::Write;
use std::path::PathBuf;

use super::{Cli, CliError, DeckArgs, Exit, MassArgs, write_json};
use seaload::loads::sections::{
    STATION_FRACTIONS, SectionLoads, SectionsDifference, compare_sections, read_sections_csv,
    sectional_loads, write_sections_csv,
};
use seaload::loads::{CheckFilesError, CheckFilesOptions, CheckedFiles, check_deck_files};

/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    #[command(flatten)]
    deck: DeckArgs,
    #[command(flatten)]
    mass: MassArgs,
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
    /// Also compute each case's sectional loads (forces and moments on the part forward
    /// of transverse cuts, formats/loads.md): at every 5 % of the length of the model's
    /// shells (their nodes' x extent) unless --stations, about (x, y_G, z_G) unless
    /// --moment-z.
    #[arg(long)]
    sections: bool,
    /// The stations of --sections (m, model x), comma-separated.
    #[arg(
        long,
        value_name = "X,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    stations: Option<Vec<f64>>,
    /// The height of the moments' reference point of --sections (m, model z; default
    /// the centre of gravity's).
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    moment_z: Option<f64>,
    /// Write the sectional loads to FILE in the format of a run's sections.csv (implies
    /// --sections).
    #[arg(long, value_name = "FILE")]
    sections_csv: Option<PathBuf>,
    /// Compare each case's sectional loads with those of a sections file (a run's
    /// sections.csv), case by case by id, at its stations and about its moment
    /// reference: a difference above --tolerance of the largest value of its kind
    /// (forces, moments) fails the check (implies --sections).
    #[arg(long, value_name = "FILE")]
    compare_sections: Option<PathBuf>,
}

/// The sectional loads of one case, and how they compare with the sections file.
#[derive(Debug, serde::Serialize)]
struct CaseSections {
    id: u32,
    name: String,
    stations: Vec<SectionLoads>,
    #[serde(skip_serializing_if = "Option::is_none")]
    against_file: Option<SectionsDifference>,
    pass: bool,
}

/// The stations and moment reference of `--sections`, or of the file compared with.
fn section_cases(
    args: &CheckArgs,
    model: &seaload::model::Model,
    mass: &seaload::model::mass::MassModel,
    cases: &[seaload::loads::LoadCase],
) -> Result<Vec<CaseSections>, CliError> {
    let cg = mass.properties().cg_model;
    let z_ref = args.moment_z.unwrap_or(cg.z);
    if let Some(z) = args.moment_z
        && !z.is_finite()
    {
        return Err(CliError::input(format!(
            "error: --moment-z: expected a finite height, found {z}"
        )));
    }
    let bad = |e: seaload::loads::LoadsError| CliError::input(format!("error: {e}"));
    let mut out = Vec::new();
    if let Some(file) = &args.compare_sections {
        let (expected, with_reference) = read_sections_csv(file).map_err(bad)?;
        if expected.is_empty() {
            return Err(CliError::input(format!(
                "error: {}: no sectional loads in the file",
                file.display()
            )));
        }
        for e in &expected {
            let Some(case) = cases.iter().find(|c| c.id == e.case) else {
                return Err(CliError::input(format!(
                    "error: {}: case {} ({}) is not in {}",
                    file.display(),
                    e.case,
                    e.name,
                    args.loads.display()
                )));
            };
            let stations: Vec<f64> = e.sections.iter().map(|s| s.x_m).collect();
            // the file's own reference; an older file without one was cut about the CG
            // (or the --moment-z it was run with)
            let axis = match e.sections.first() {
                Some(s) if with_reference => [s.y_ref_m, s.z_ref_m],
                _ => [cg.y, z_ref],
            };
            let cut = sectional_loads(model, mass, case, &stations, axis).map_err(bad)?;
            let diff = compare_sections(&e.sections, &cut).map_err(bad)?;
            out.push(CaseSections {
                id: case.id,
                name: case.name.clone(),
                stations: cut,
                pass: diff.ratio <= args.tolerance,
                against_file: Some(diff),
            });
        }
        return Ok(out);
    }
    let stations = match &args.stations {
        Some(list) => {
            if let Some(x) = list.iter().find(|x| !x.is_finite()) {
                return Err(CliError::input(format!(
                    "error: --stations: expected finite x positions, found {x}"
                )));
            }
            list.clone()
        }
        None => {
            let (lo, hi) = shell_x_extent(model);
            if !(lo.is_finite() && hi > lo) {
                return Err(CliError::input(format!(
                    "error: {}: the model has no length to place stations along: give \
                     --stations",
                    args.deck.model.display()
                )));
            }
            STATION_FRACTIONS
                .iter()
                .map(|f| lo + f * (hi - lo))
                .collect()
        }
    };
    for case in cases {
        let cut = sectional_loads(model, mass, case, &stations, [cg.y, z_ref]).map_err(bad)?;
        out.push(CaseSections {
            id: case.id,
            name: case.name.clone(),
            stations: cut,
            against_file: None,
            pass: true,
        });
    }
    Ok(out)
}

/// The x extent of the nodes of the model's shell elements (of every node when it has
/// no shells), m.
fn shell_x_extent(model: &seaload::model::Model) -> (f64, f64) {
    let fold = |(a, b): (f64, f64), x: f64| (a.min(x), b.max(x));
    let empty = (f64::INFINITY, f64::NEG_INFINITY);
    let shells = model
        .elements
        .iter()
        .filter(|e| e.kind.is_shell())
        .flat_map(|e| e.nodes.iter())
        .filter_map(|&n| model.position(n))
        .map(|p| p.x)
        .fold(empty, fold);
    if shells.0.is_finite() {
        return shells;
    }
    model
        .nodes
        .iter()
        .map(|n| n.position_model.x)
        .fold(empty, fold)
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
        // named as the flag it came from (the library would say `tolerance`)
        return Err(CliError::input(format!(
            "error: --tolerance: expected a non-negative number, found {}",
            args.tolerance
        )));
    }
    let override_nodes = args.support.as_deref().map(parse_support).transpose()?;
    let want_sections =
        args.sections || args.sections_csv.is_some() || args.compare_sections.is_some();
    if !want_sections && (args.stations.is_some() || args.moment_z.is_some()) {
        return Err(CliError::input(
            "error: --stations and --moment-z go with --sections",
        ));
    }
    if args.compare_sections.is_some() && args.stations.is_some() {
        return Err(CliError::input(
            "error: --stations: --compare-sections takes the stations of its file",
        ));
    }
    let units: seaload::units::UnitSystem = args
        .deck
        .units
        .parse()
        .map_err(|e| CliError::input(format!("error: --units: {e}")))?;
    let options = CheckFilesOptions {
        read: seaload::bdf::ReadOptions {
            units,
            symbols: std::env::vars().collect(),
            partial: args.deck.partial,
            ..Default::default()
        },
        tolerance: args.tolerance,
        allow_unread_mass: args.mass.allow_unread_mass,
        support: override_nodes,
    };
    let checked = check_deck_files(&args.deck.model, &args.loads, &options).map_err(|e| {
        CliError::input(match e {
            CheckFilesError::Read(e) => super::render_read_error(&e),
            CheckFilesError::UnreadMass { .. } => {
                format!("error: {e}; --allow-unread-mass goes on without it")
            }
            CheckFilesError::Support(e) => format!("error: --support: {e}"),
            e => format!("error: {e}"),
        })
    })?;
    let CheckedFiles {
        model,
        mass,
        cases,
        report,
        support,
    } = checked;
    // the CSV never goes over a file this command reads
    if let Some(out) = &args.sections_csv {
        let inputs = model
            .sources
            .files()
            .iter()
            .map(|f| f.path.clone())
            .chain([args.loads.clone()])
            .chain(args.compare_sections.clone());
        let out_canon = std::fs::canonicalize(out).ok();
        for p in inputs {
            if out_canon.is_some() && std::fs::canonicalize(&p).ok() == out_canon {
                return Err(CliError::input(format!(
                    "error: --sections-csv {}: is an input of this check; it is not overwritten",
                    out.display()
                )));
            }
        }
    }
    let sections = if want_sections {
        section_cases(args, &model, &mass, &cases)?
    } else {
        Vec::new()
    };
    if let Some(path) = &args.sections_csv {
        let rows: Vec<(&seaload::loads::LoadCase, &[SectionLoads])> = sections
            .iter()
            .filter_map(|s| {
                let case = cases.iter().find(|c| c.id == s.id)?;
                Some((case, s.stations.as_slice()))
            })
            .collect();
        super::write_atomically(path, |mut w| write_sections_csv(&rows, &mut w))?;
    }
    let pass = report.pass && sections.iter().all(|s| s.pass);
    let exit = if pass { Exit::Ok } else { Exit::CheckFailed };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let mut value = serde_json::to_value(&report).map_err(std::io::Error::other)?;
        if want_sections && let Some(map) = value.as_object_mut() {
            map.insert(
                "sections".into(),
                serde_json::to_value(&sections).map_err(std::io::Error::other)?,
            );
            map.insert("pass".into(), pass.into());
        }
        write_json(&mut out, &value)?;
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
    for c in &sections {
        let (y, z) = c
            .stations
            .first()
            .map_or((0.0, 0.0), |s| (s.y_ref_m, s.z_ref_m));
        writeln!(
            out,
            "\nsections of case {} ({}), moments about (x, {y:.3}, {z:.3}) m, SI units:",
            c.id, c.name
        )?;
        writeln!(
            out,
            "{:>10}  {:>12}  {:>12}  {:>12}  {:>12}  {:>12}  {:>12}",
            "x (m)", "axial", "shear y", "shear z", "torsion", "vert. bend.", "hor. bend."
        )?;
        for s in &c.stations {
            writeln!(
                out,
                "{:>10.3}  {:>12.4e}  {:>12.4e}  {:>12.4e}  {:>12.4e}  {:>12.4e}  {:>12.4e}",
                s.x_m,
                s.axial_n,
                s.shear_y_n,
                s.shear_z_n,
                s.torsion_nm,
                s.vertical_bending_nm,
                s.horizontal_bending_nm
            )?;
        }
        if let Some(d) = &c.against_file {
            writeln!(
                out,
                "against {}: largest difference {:.3e} of the largest value of its kind \
                 ({} at x = {} m: {:.4e}), tolerance {:.1e}: {}",
                args.compare_sections
                    .as_deref()
                    .map_or(String::new(), |p| p.display().to_string()),
                d.ratio,
                d.component,
                d.x_m,
                d.difference,
                args.tolerance,
                if c.pass { "pass" } else { "FAIL" }
            )?;
        }
    }
    Ok(exit)
}
