//! `seaload hydro MODEL` / `seaload hydro --mesh FILE`: the frequency-domain radiation and
//! diffraction database (DESIGN.md §4), written as a versioned JSON file (`-o`,
//! formats/hydro.md) and optionally exported in WAMIT's `.1`/`.3`/`.4` formats.
//!
//! Two stages: the clap struct holds what was typed; [`resolve`] checks every flag and
//! builds the [`Job`]; [`run`] reads, floats, meshes, solves and writes.

use std::io::{IsTerminal, Write};
use std::path::Path;

use nalgebra::Point3;

use super::hull::warning_line;
use super::{Cli, CliError, DeckArgs, Exit, MassArgs, write_atomically};
use seaload::bem::mesh::BemMesh;
use seaload::bem::results::HydroResults;
use seaload::bem::solve::{BodyDynamics, SolveOptions, solve};
use seaload::bem::{database, wamit};
use seaload::hull::{Hull, HullOptions, Selection};
use seaload::hydromesh::{MeshOptions, PanelSize, Symmetry as MeshSymmetry, build_mesh, read_mesh};
use seaload::hydrostatics::FloatingPosition;
use seaload::report::vtu::write_projection_vtu;
use seaload::transfer::{Transfer, TransferOptions, storage, transfer};

mod args;

pub use args::HydroArgs;
use args::{Job, Source, TransferJob, bad, resolve};

struct Prepared {
    mesh: BemMesh,
    /// A model's hull and balanced position (for the transfer).
    fem: Option<(Hull, FloatingPosition)>,
    center: Point3<f64>,
    dynamics: Option<BodyDynamics>,
    name: String,
    notes: Vec<String>,
}

fn prepare_model(
    deck: &DeckArgs,
    selection: Selection,
    size: PanelSize,
    mass: MassArgs,
    job: &Job,
    quiet: bool,
) -> Result<Prepared, CliError> {
    let file = deck.model.display().to_string();
    // the same Gauss rules as `seaload run`'s `model.gauss_order`
    let ship = deck.ship(&HullOptions::with_gauss_order(selection, job.gauss))?;
    // floated, and its RAOs made, with its mass: not with one short of unread cards
    mass.check(&ship.model, &deck.model)?;
    let hull = &ship.hull;
    let mut notes = Vec::new();
    if !quiet {
        for w in &hull.warnings {
            notes.push(format!(
                "outer shell: {}",
                warning_line(w.kind.name(), &w.message, &w.element_ids)
            ));
        }
    }
    let balanced = ship
        .balance(job.rho, job.g)
        .map_err(|e| super::balance_failure(&file, &e))?;
    let built = build_mesh(
        &ship.surface,
        &balanced.position,
        &MeshOptions {
            size,
            sections: None,
            lid: job.lid,
            lid_depth_m: None,
            knuckle_angle_deg: 5.0,
            symmetry: if job.symmetry {
                MeshSymmetry::Auto
            } else {
                MeshSymmetry::None
            },
            max_volume_error_rel: job.max_volume_error,
            ..MeshOptions::default()
        },
    )
    .map_err(|e| CliError::input(format!("error: {file}: mesh: {e}")))?;
    for w in &built.quality.warnings {
        notes.push(format!("mesh: {w}"));
    }
    let position = balanced.position;
    // a half mesh is only built for an upright, symmetric ship: its CG is on y = 0 up to
    // round-off, which the symmetric solve needs exactly
    let cg_earth = ship.cg_earth(&balanced, built.mesh.symmetric_y);
    let center = job.rotation_center.unwrap_or(cg_earth);
    if center != cg_earth {
        // the stiffness from the balance is about the CG: RAOs about another point would
        // need it moved, which is not done here
        return Err(bad(
            "--rotation-center",
            &format!("{},{},{}", center.x, center.y, center.z),
            "for a model the rotation centre is its CG (moving the hydrostatic stiffness \
             is not implemented); leave the flag out",
        ));
    }
    let mesh = BemMesh::from_hydro_mesh(&built.mesh, true, job.symmetry, &center)
        .map_err(|e| CliError::input(format!("error: {file}: {e}")))?;
    let dynamics = BodyDynamics::floating(&ship.masses, &balanced);
    Ok(Prepared {
        mesh,
        fem: Some((hull.clone(), position)),
        center,
        dynamics: Some(dynamics),
        name: file,
        notes,
    })
}

fn prepare_mesh(path: &Path, job: &Job) -> Result<Prepared, CliError> {
    let name = path.display().to_string();
    let mut mesh = read_mesh(path).map_err(|e| CliError::input(format!("error: {e}")))?;
    let mut notes = Vec::new();
    if !job.lid {
        mesh.lid_panels.clear();
    } else {
        let sibling = super::side_path(path, "lid");
        if mesh.lid_panels.is_empty() && sibling.is_file() {
            let lid = read_mesh(&sibling).map_err(|e| CliError::input(format!("error: {e}")))?;
            if lid.symmetric_y != mesh.symmetric_y {
                return Err(CliError::input(format!(
                    "error: {}: the lid's symmetry (ISY) differs from {name}'s",
                    sibling.display()
                )));
            }
            let offset = mesh.vertices_earth.len() as u32;
            mesh.vertices_earth.extend(lid.vertices_earth);
            mesh.lid_panels
                .extend(lid.panels.iter().map(|p| p.map(|i| i + offset)));
            notes.push(format!(
                "lid: {} panels from {}",
                lid.panels.len(),
                sibling.display()
            ));
        }
    }
    let center = job.rotation_center.unwrap_or_else(Point3::origin);
    let bem = BemMesh::from_hydro_mesh(&mesh, true, job.symmetry, &center)
        .map_err(|e| CliError::input(format!("error: {name}: {e}")))?;
    Ok(Prepared {
        mesh: bem,
        fem: None,
        center,
        dynamics: None,
        name,
        notes,
    })
}

pub(super) fn progress_reporter(show: bool) -> Option<indicatif::ProgressBar> {
    if !show || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:30}] {pos}/{len} problems, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_message("hydro: solving");
    Some(bar)
}

/// Runs `hydro`.
pub fn run(args: &HydroArgs, cli: &Cli) -> Result<Exit, CliError> {
    let job = resolve(args)?;
    let prepared = match &job.source {
        Source::Model {
            deck,
            selection,
            size,
            mass,
        } => prepare_model(deck, selection.clone(), *size, *mass, &job, cli.quiet)?,
        Source::Mesh(path) => prepare_mesh(path, &job)?,
    };
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for n in &prepared.notes {
            writeln!(err, "warning: {n}")?;
        }
    }
    drop(err);
    let options = SolveOptions {
        rho: job.rho,
        g: job.g,
        rotation_center: prepared.center,
        omegas: job.omegas.clone(),
        headings_deg: job.headings_deg.clone(),
        threads: cli.threads.unwrap_or(0),
        depth: job.depth,
        speed_m_s: job.speed_m_s,
        encounter_radiation_grid: job.encounter_grid,
        linear_solver: job.linear_solver,
        // the PER = −1 block of the WAMIT .1 file (deep water)
        zero_frequency_limit: job.wamit.is_some(),
        ..SolveOptions::default()
    };
    let bar = progress_reporter(!cli.quiet && !cli.no_progress);
    let report = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let started = std::time::Instant::now();
    let solution = solve(
        &prepared.mesh,
        &options,
        prepared.dynamics.as_ref(),
        &report,
    )
    .map_err(|e| CliError::input(format!("error: {}: solve: {e}", prepared.name)))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for w in &solution.warnings {
            writeln!(err, "warning: hydro: {w}")?;
        }
        if job.encounter_grid && solution.results.radiation_omega.is_empty() {
            writeln!(
                err,
                "warning: hydro: --encounter-grid not taken: it needs a forward speed, one heading, and encounter frequencies that increase along --omega (following seas: below omega = g/(2U cos beta)); the radiation is on the --omega grid"
            )?;
        }
    }
    if cli.verbose > 0 && !cli.quiet {
        let s = &solution.linear_solves;
        writeln!(
            err,
            "hydro: linear solves: {} by GMRES ({}–{} iterations), {} by LU ({} after GMRES gave up)",
            s.gmres, s.gmres_iterations.0, s.gmres_iterations.1, s.lu, s.gmres_fallbacks
        )?;
    }
    drop(err);
    let transferred = match (&job.transfer, &prepared.fem) {
        (Some(tj), Some((hull, position))) => {
            let bar = progress_reporter(!cli.quiet && !cli.no_progress);
            if let Some(b) = &bar {
                b.set_message("transfer: faces");
            }
            let report = |done: usize, total: usize| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            };
            let started = std::time::Instant::now();
            let t = transfer(
                hull,
                position,
                &prepared.mesh,
                &solution,
                &TransferOptions {
                    threads: cli.threads.unwrap_or(0),
                    ..TransferOptions::default()
                },
                &report,
            )
            .map_err(|e| CliError::input(format!("error: {}: transfer: {e}", prepared.name)))?;
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let seconds = started.elapsed().as_secs_f64();
            if let Some(path) = &tj.output {
                write_atomically(path, |mut w| {
                    storage::write(&t.nodal, tj.precision, &mut w).map_err(std::io::Error::other)
                })?;
            }
            if let Some(path) = &tj.vtu {
                write_atomically(path, |mut w| write_projection_vtu(&t.points, &mut w))?;
            }
            Some((t, seconds))
        }
        _ => None,
    };
    let results = &solution.results;
    if let Some(path) = &job.output {
        write_atomically(path, |mut w| database::write(results, &mut w))?;
    }
    if let Some((prefix, ulen)) = &job.wamit {
        let [p1, p3, p4] = wamit::paths(prefix);
        write_atomically(&p1, |mut w| wamit::write_1(results, *ulen, &mut w))?;
        write_atomically(&p3, |mut w| wamit::write_3(results, *ulen, &mut w))?;
        if results.rao.is_some() {
            write_atomically(&p4, |mut w| wamit::write_4(results, *ulen, &mut w))?;
        }
        if results.hydrostatics.is_some() {
            write_atomically(&wamit::hst_path(prefix), |mut w| {
                wamit::write_hst(results, *ulen, &mut w).map(|_| ())
            })?;
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        // the database file's own form: format, version and index order say what it is
        seaload::bem::database::write(results, &mut out)?;
    } else if !cli.quiet {
        summary(&mut out, &prepared.name, results, &job, elapsed)?;
        if let (Some((t, seconds)), Some(tj)) = (&transferred, &job.transfer) {
            transfer_summary(&mut out, t, tj, *seconds)?;
        }
    }
    Ok(Exit::Ok)
}

fn transfer_summary(
    out: &mut impl Write,
    t: &Transfer,
    tj: &TransferJob,
    seconds: f64,
) -> Result<(), CliError> {
    let p = &t.projection;
    writeln!(
        out,
        "transfer: {} wetted of {} Gauss points on {} elements, {} nodes, {seconds:.1} s",
        p.wetted,
        p.gauss_points,
        t.wetted_faces,
        t.nodal.nodes.len()
    )?;
    writeln!(
        out,
        "projection out of the hydro mesh: {} points moved, max {:.3e} m, mean {:.3e} m (over moved), {:.3e} m (over wetted)",
        p.moved, p.max_m, p.mean_moved_m, p.mean_wetted_m
    )?;
    writeln!(
        out,
        "nodal coefficients: {:.1} MB in memory, {:.1} MB on file ({:?})",
        t.nodal.memory_bytes() as f64 / 1e6,
        storage::file_size(&t.nodal, tj.precision) as f64 / 1e6,
        tj.precision
    )?;
    writeln!(
        out,
        "{:>8} {:>12} {:>12} {:>10}   struct (FEM mesh) vs hydro (panel mesh), over all ω and headings",
        "coef", "|hydro| max", "|diff| max", "rel"
    )?;
    for r in t.comparison() {
        writeln!(
            out,
            "{:>8} {:>12.4e} {:>12.4e} {:>10.2e}{}",
            r.name,
            r.scale,
            r.max_diff,
            r.rel,
            if r.significant {
                ""
            } else {
                "   (negligible term)"
            }
        )?;
    }
    if let Some(path) = &tj.output {
        writeln!(out, "nodal coefficients -> {}", path.display())?;
    }
    if let Some(path) = &tj.vtu {
        writeln!(out, "projection -> {}", path.display())?;
    }
    Ok(())
}

fn summary(
    out: &mut impl Write,
    name: &str,
    r: &HydroResults,
    job: &Job,
    seconds: f64,
) -> Result<(), CliError> {
    writeln!(
        out,
        "{name}: {} hull panels{}{}, {} frequencies × {} headings, rotation centre ({:.4}, {:.4}, {:.4}) m, {seconds:.1} s",
        r.panels,
        if r.lid_panels > 0 {
            format!(" + {} lid", r.lid_panels)
        } else {
            String::new()
        },
        if r.symmetry { ", symmetric" } else { "" },
        r.omega.len(),
        r.heading_deg.len(),
        r.rotation_center[0],
        r.rotation_center[1],
        r.rotation_center[2],
    )?;
    if r.speed_m_s > 0.0 {
        writeln!(
            out,
            "forward speed {:.3} m/s ({:.2} kn): A and B below at the encounter frequency{}; per heading in the database's added_mass_encounter",
            r.speed_m_s,
            r.speed_m_s / seaload::units::KNOT_M_S,
            if r.radiation_omega.is_empty() {
                " omega"
            } else {
                " omega_e of each frequency's wave (the database's radiation_omega)"
            }
        )?;
    }
    writeln!(
        out,
        "{:>10} {:>12} {:>12} {:>12} {:>12}",
        "omega", "A33", "B33", "A55", "B55"
    )?;
    for (w, omega) in r.radiation_grid().iter().enumerate() {
        writeln!(
            out,
            "{omega:>10.4} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
            r.added_mass[w][2][2], r.damping[w][2][2], r.added_mass[w][4][4], r.damping[w][4][4]
        )?;
    }
    if let Some(p) = &job.output {
        writeln!(out, "database -> {}", p.display())?;
    }
    if let Some((prefix, ulen)) = &job.wamit {
        writeln!(
            out,
            "WAMIT (ULEN {ulen} m) -> {}.1, .3{}{}",
            prefix.display(),
            if r.rao.is_some() { ", .4" } else { "" },
            if r.hydrostatics.is_some() {
                ", .hst"
            } else {
                ""
            }
        )?;
    }
    Ok(())
}
