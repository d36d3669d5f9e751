//! Stages `mesh`, `hydro` and `transfer`: the frequency domain, with the BEM database
//! and the transfer looked up in the cache by content hash.

use std::sync::Mutex;

use nalgebra::Point3;

use super::cache::{Fnv, Lookup};
use super::config::SurfaceChoice;
use super::summary::{
    ComparisonFigure, HydroCacheFigure, HydroFigures, MeshFigures, ProjectionFigure,
    TransferCacheFigure, TransferCoreFigures, TransferFigures, WarningFigure,
};
use super::{ErrorKind, PipelineError, Run, ShipModel, Stage, Warning};
use crate::bem::database;
use crate::bem::mesh::{BemMesh, Symmetry as BemSymmetry};
use crate::bem::results::HydroResults;
use crate::bem::solve::{BodyDynamics, Solution, SolveOptions, solve};
use crate::bem::wamit;
use crate::hydromesh::{
    MeshFormat, MeshOptions, MeshResult, PanelSize, Symmetry, UserMeshOptions, build_mesh,
    check_user_mesh, read_mesh, write_mesh,
};
use crate::hydrostatics::BalanceResult;
use crate::transfer::storage::{self, Precision};
use crate::transfer::{NodalCoefficients, TransferOptions, transfer};

/// Stage `mesh`'s output: the hydro mesh, its figures and the position it was built at.
pub type MeshOutput = MeshResult;

/// Stage `hydro`'s output.
#[derive(Debug, Clone)]
pub struct HydroOutput {
    /// The frequency-domain database.
    pub results: HydroResults,
    /// The solver's mesh.
    pub bem: BemMesh,
    /// The rotation centre (m, earth frame of the balanced position): the CG.
    pub center_earth_m: Point3<f64>,
    /// Whether the database (and the transfer) came from the cache.
    pub from_cache: bool,
    /// The database's name in the cache.
    pub cache_key: String,
}

/// What the transfer starts from: a fresh solution, or the cache's coefficients.
pub(super) enum Solved {
    Fresh(Box<Solution>, CacheNames),
    Cached(Box<CachedTransfer>),
}

/// A transfer from the cache.
pub(super) struct CachedTransfer {
    nodal: NodalCoefficients,
    figures: TransferCoreFigures,
    projection_vtu: Vec<u8>,
}

/// Cache names of a solve and of its transfer.
#[derive(Clone)]
pub(super) struct CacheNames {
    database: String,
    transfer: String,
    figures: String,
    projection: String,
}

/// The summary's `mesh` of `built`.
fn mesh_figures(built: &MeshResult, warnings: Vec<WarningFigure>) -> MeshFigures {
    let q = &built.quality;
    MeshFigures {
        panels: q.panels,
        lid_panels: q.lid_panels,
        dry_panels: q.dry_panels,
        symmetric: built.mesh.symmetric_y,
        volume_m3: q.volume,
        volume_error_rel: q.volume_error_rel,
        waterplane_area_error_rel: q.waterplane_area_error_rel,
        max_panel_size_m: q.max_panel_size,
        warnings,
    }
}

/// Stage `mesh` with `hydro.mesh`: the user's mesh, checked against the FEM hull, and
/// written back as `hydro-mesh.gdf`.
fn user_mesh(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
    path: &std::path::Path,
) -> Result<MeshOutput, PipelineError> {
    run.begin(
        Stage::Mesh,
        "the hydro mesh of hydro.mesh, checked against the FEM hull",
    )?;
    let c = run.job.config();
    let err = |e: ErrorKind| PipelineError::new(Stage::Mesh, path.display().to_string(), e);
    let mesh = read_mesh(path).map_err(|e| err(e.into()))?;
    let built = check_user_mesh(
        &ship.surface,
        &balance.position,
        mesh,
        &UserMeshOptions {
            max_volume_error_rel: c.hydro.max_volume_error,
            ..UserMeshOptions::default()
        },
    )
    .map_err(|e| err(e.into()))?;
    let g = c.environment.g;
    let title = format!(
        "seaload hydro mesh of {} (from {})",
        ship.name,
        path.display()
    );
    run.write(
        Stage::Mesh,
        "hydro-mesh.gdf",
        Box::new(|mut w| write_mesh(&built.mesh, MeshFormat::Gdf, &title, g, &mut w)),
    )?;
    let q = &built.quality;
    let mut warnings = Vec::new();
    let mut warn = |kind: &str, message: String| {
        let w = Warning::new(Stage::Mesh, kind, message);
        warnings.push(WarningFigure::from(&w));
        w
    };
    let mut said = Vec::new();
    if c.hydro.lid && built.mesh.lid_panels.is_empty() {
        said.push(warn(
            "no_lid",
            format!(
                "{} has no lid panels (an STL solid named `lid` gives them): the BEM may show irregular frequencies",
                path.display()
            ),
        ));
    }
    let hydro_surface =
        c.simulation.surface == SurfaceChoice::Hydro || c.simulation.compare_surfaces;
    if hydro_surface && built.mesh.dry_panels.is_empty() {
        said.push(warn(
            "no_dry_panels",
            "the mesh has no panels above the waterline (an STL solid named `dry` gives them): the time domain on the hydro mesh sees no water above z = 0"
                .into(),
        ));
    }
    for w in said {
        run.warn(w);
    }
    run.summary.mesh = Some(mesh_figures(&built, warnings));
    let line = format!(
        "{} panels{} from {}, on the FEM hull, volume {:.1} m³ ({:+.2e} against it), waterplane {:+.2e} -> hydro-mesh.gdf",
        q.panels,
        if built.mesh.symmetric_y {
            " (half, symmetric)"
        } else {
            ""
        },
        path.display(),
        q.volume,
        q.volume_error_rel,
        q.waterplane_area_error_rel
    );
    run.end(&line)?;
    Ok(built)
}

/// Stage `mesh`: the hydro mesh, `hydro-mesh.gdf`.
pub(super) fn mesh(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
) -> Result<MeshOutput, PipelineError> {
    let c = run.job.config();
    if let Some(path) = &c.hydro.mesh {
        return user_mesh(run, ship, balance, path);
    }
    run.begin(Stage::Mesh, "hydro mesh from transverse sections")?;
    let built = build_mesh(
        &ship.surface,
        &balance.position,
        &MeshOptions {
            size: PanelSize::Panels(c.hydro.panels),
            lid: c.hydro.lid,
            knuckle_angle_deg: 5.0,
            symmetry: Symmetry::Auto,
            above_waterline: c.simulation.surface == SurfaceChoice::Hydro
                || c.simulation.compare_surfaces,
            max_volume_error_rel: c.hydro.max_volume_error,
            ..MeshOptions::default()
        },
    )
    .map_err(|e| PipelineError::new(Stage::Mesh, ship.name.clone(), e))?;
    let g = c.environment.g;
    let title = format!("seaload hydro mesh of {}", ship.name);
    run.write(
        Stage::Mesh,
        "hydro-mesh.gdf",
        Box::new(|mut w| write_mesh(&built.mesh, MeshFormat::Gdf, &title, g, &mut w)),
    )?;
    let q = &built.quality;
    let mut warnings = Vec::new();
    for w in &q.warnings {
        let warning = Warning {
            stage: Stage::Mesh,
            kind: w.kind.name().into(),
            element_ids: w.element_ids.clone(),
            node_ids: Vec::new(),
            message: w.message.clone(),
        };
        warnings.push(WarningFigure::from(&warning));
        run.warn(warning);
    }
    run.summary.mesh = Some(mesh_figures(&built, warnings));
    let line = format!(
        "{} panels{}{}, volume {:.1} m³ ({:+.2e} against the FEM hull) -> hydro-mesh.gdf",
        q.panels,
        if built.mesh.symmetric_y {
            " (half, symmetric)"
        } else {
            ""
        },
        if q.lid_panels > 0 {
            format!(", {} lid", q.lid_panels)
        } else {
            String::new()
        },
        q.volume,
        q.volume_error_rel
    );
    run.end(&line)?;
    Ok(built)
}

/// The content hashes: every input of the solve (the database's key), then the hull's
/// Gauss points too (the transfer's).
fn cache_names(
    ship: &ShipModel,
    bem: &BemMesh,
    options: &SolveOptions,
    dynamics: &BodyDynamics,
) -> CacheNames {
    let mut hash = Fnv::new();
    hash.bytes(env!("CARGO_PKG_VERSION").as_bytes());
    for p in bem.hull.iter().chain(&bem.lid) {
        for v in p.vertices() {
            hash.f64(v.x);
            hash.f64(v.y);
            hash.f64(v.z);
        }
    }
    for n in [
        bem.hull.len(),
        bem.lid.len(),
        usize::from(matches!(bem.symmetry, BemSymmetry::PortStarboard)),
        usize::from(options.zero_frequency_limit),
    ] {
        hash.count(n);
    }
    let c = &options.rotation_center;
    for x in [options.rho, options.g, c.x, c.y, c.z]
        .into_iter()
        .chain(options.omegas.iter().copied())
        .chain(options.headings_deg.iter().copied())
        .chain(dynamics.mass_matrix.iter().flatten().copied())
        .chain(dynamics.stiffness.iter().flatten().copied())
    {
        hash.f64(x);
    }
    // at zero speed the names are those of the solves before forward speed
    if options.speed_m_s != 0.0 {
        hash.bytes(b"speed");
        hash.f64(options.speed_m_s);
        if options.encounter_radiation_grid {
            hash.bytes(b"encounter radiation grid");
        }
    }
    let database = format!("hydro-{:016x}.json", hash.0);
    // a new transfer format (version 2: the excitation's phase reference) is a new entry
    hash.count(crate::transfer::storage::VERSION as usize);
    for face in &ship.hull.faces {
        hash.bytes(&face.element.to_le_bytes());
        for g in &face.gauss {
            hash.f64(g.position_model.x);
            hash.f64(g.position_model.y);
            hash.f64(g.position_model.z);
            hash.f64(g.weight_m2);
        }
    }
    let t = format!("transfer-{:016x}", hash.0);
    CacheNames {
        database,
        transfer: format!("{t}.bin"),
        figures: format!("{t}.json"),
        projection: format!("{t}.vtu"),
    }
}

/// Stage `hydro`: the database (solved or from the cache), `hydro.json`, `hydro.1/.3/.4/.hst`.
pub(super) fn hydro(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
    mesh: &MeshOutput,
) -> Result<(HydroOutput, Solved), PipelineError> {
    run.begin(Stage::Hydro, "radiation and diffraction (BEM)")?;
    let c = run.job.config();
    let err = |e: ErrorKind| PipelineError::new(Stage::Hydro, ship.name.clone(), e);
    let center = ship.cg_earth(balance, mesh.mesh.symmetric_y);
    let bem =
        BemMesh::from_hydro_mesh(&mesh.mesh, true, true, &center).map_err(|e| err(e.into()))?;
    let dynamics = BodyDynamics::floating(&ship.masses, balance);
    let speed_kn = c.simulation.speed_kn;
    let options = SolveOptions {
        rho: c.environment.rho,
        g: c.environment.g,
        rotation_center: center,
        omegas: c.hydro.omega.values(),
        headings_deg: c.hydro.headings_deg.clone(),
        threads: run.job.context().threads,
        // A(0) for hydro.1's PER = −1 block (OpenFAST's HydroDyn needs it); WAMIT's
        // files are written at zero speed only
        zero_frequency_limit: speed_kn == 0.0,
        speed_m_s: speed_kn * crate::units::KNOT_M_S,
        // at speed with one heading, one solve per frequency serves the wave's
        // diffraction and the radiation at its encounter frequency (where possible)
        encounter_radiation_grid: true,
        cancel: run.cancel.clone(),
        ..SolveOptions::default()
    };
    let options_at = |speed_kn: f64| SolveOptions {
        zero_frequency_limit: speed_kn == 0.0,
        speed_m_s: speed_kn * crate::units::KNOT_M_S,
        ..options.clone()
    };
    let names = cache_names(ship, &bem, &options, &dynamics);
    let cached = lookup(run, &names);
    let (results, solved, solver_warnings) = match cached {
        Some((results, solved)) => (results, solved, Vec::new()),
        None => {
            let sol = {
                let shared: Mutex<&mut dyn super::Reporter> = Mutex::new(&mut *run.reporter);
                let progress =
                    super::progress_fn(&shared, Stage::Hydro, "problems", "hydro: solving");
                solve(&bem, &options, Some(&dynamics), &progress).map_err(|e| err(e.into()))?
            };
            let mut bytes = Vec::new();
            if database::write(&sol.results, &mut bytes).is_ok() {
                run.cache.store(&names.database, &bytes);
            }
            let w: Vec<Warning> = sol
                .warnings
                .iter()
                .map(|w| Warning::new(Stage::Hydro, w.kind(), w.to_string()))
                .collect();
            (
                sol.results.clone(),
                Solved::Fresh(Box::new(sol), names.clone()),
                w,
            )
        }
    };
    let from_cache = matches!(solved, Solved::Cached(_));
    run.write(
        Stage::Hydro,
        "hydro.json",
        Box::new(|mut w| database::write(&results, &mut w)),
    )?;
    // WAMIT's .1/.3/.4 have one matrix per period, not one per heading's encounter
    // frequency: at speed hydro.json alone holds the database (as `seaload hydro`)
    let wamit_files = results.speed_m_s == 0.0;
    if wamit_files {
        run.write(
            Stage::Hydro,
            "hydro.1",
            Box::new(|mut w| wamit::write_1(&results, 1.0, &mut w)),
        )?;
        run.write(
            Stage::Hydro,
            "hydro.3",
            Box::new(|mut w| wamit::write_3(&results, 1.0, &mut w)),
        )?;
    }
    if wamit_files && results.rao.is_some() {
        run.write(
            Stage::Hydro,
            "hydro.4",
            Box::new(|mut w| wamit::write_4(&results, 1.0, &mut w)),
        )?;
    }
    if results.hydrostatics.is_some() {
        run.write(
            Stage::Hydro,
            "hydro.hst",
            Box::new(|mut w| wamit::write_hst(&results, 1.0, &mut w).map(|_| ())),
        )?;
    }
    let mut warnings = Vec::new();
    for w in solver_warnings {
        warnings.push(WarningFigure::from(&w));
        run.warn(w);
    }
    // the other speeds of hydro.speeds_kn: their databases only (solved or cached)
    let mut other_speeds = Vec::new();
    for &other in c.hydro.speeds_kn.iter().filter(|&&v| v != speed_kn) {
        if run.reporter.cancelled() {
            return Err(err(ErrorKind::Cancelled));
        }
        let options = options_at(other);
        let key = cache_names(ship, &bem, &options, &dynamics).database;
        let cached = cache_entry(run, &key)
            .and_then(|b| database::from_str(&String::from_utf8_lossy(&b), &key).ok());
        let hit = cached.is_some();
        let db = match cached {
            Some(db) => db,
            None => {
                let sol = {
                    let shared: Mutex<&mut dyn super::Reporter> = Mutex::new(&mut *run.reporter);
                    let what = format!("hydro: solving at {other} kn");
                    let progress = super::progress_fn(&shared, Stage::Hydro, "problems", &what);
                    solve(&bem, &options, Some(&dynamics), &progress).map_err(|e| {
                        PipelineError::new(
                            Stage::Hydro,
                            format!("{} at {other} kn (hydro.speeds_kn)", ship.name),
                            ErrorKind::from(e),
                        )
                    })?
                };
                for w in &sol.warnings {
                    let w = Warning::new(Stage::Hydro, w.kind(), format!("at {other} kn: {w}"));
                    warnings.push(WarningFigure::from(&w));
                    run.warn(w);
                }
                let mut bytes = Vec::new();
                if database::write(&sol.results, &mut bytes).is_ok() {
                    run.cache.store(&key, &bytes);
                }
                sol.results
            }
        };
        let file = format!("hydro-{other}kn.json");
        run.write(
            Stage::Hydro,
            &file,
            Box::new(|mut w| database::write(&db, &mut w)),
        )?;
        other_speeds.push(super::summary::SpeedDatabaseFigure {
            speed_kn: other,
            file,
            cache: HydroCacheFigure { key, hit },
        });
    }
    run.summary.hydro = Some(HydroFigures {
        panels: results.panels,
        lid_panels: results.lid_panels,
        symmetry: results.symmetry,
        frequencies: results.omega.len(),
        headings_deg: results.heading_deg.clone(),
        rotation_center_earth_m: results.rotation_center,
        cache: HydroCacheFigure {
            key: names.database.clone(),
            hit: from_cache,
        },
        warnings,
        speed_kn,
        speed_m_s: results.speed_m_s,
        other_speeds: other_speeds.clone(),
        radiation_omega_rad_s: match results.radiation_omega.as_slice() {
            [first, .., last] => Some([*first, *last]),
            _ => None,
        },
    });
    let mut files = vec!["hydro.json".to_string()];
    files.extend(other_speeds.iter().map(|o| o.file.clone()));
    files.push(if wamit_files {
        "hydro.1/.3/.4/.hst".into()
    } else {
        "hydro.hst".into()
    });
    let line = format!(
        "{} panels, {} frequencies × {} headings{}{} -> {}",
        results.panels,
        results.omega.len(),
        results.heading_deg.len(),
        if speed_kn > 0.0 {
            format!(" at {speed_kn} kn")
        } else {
            String::new()
        },
        if from_cache { " (from the cache)" } else { "" },
        files.join(", ")
    );
    run.end(&line)?;
    Ok((
        HydroOutput {
            results,
            bem,
            center_earth_m: center,
            from_cache,
            cache_key: names.database,
        },
        solved,
    ))
}

/// The cache's entry `name`, verified; a corrupt entry is a warning (and `None`: it is
/// solved again).
fn cache_entry(run: &mut Run<'_>, name: &str) -> Option<Vec<u8>> {
    match run.cache.load(name) {
        Lookup::Hit(b) => Some(b),
        Lookup::Miss => None,
        Lookup::Corrupt(why) => {
            run.warn(Warning::new(
                Stage::Hydro,
                "cache_corrupt",
                format!("{why}: solved again"),
            ));
            None
        }
    }
}

/// The database and the transfer from the cache: all four entries, verified, or
/// nothing (a corrupt entry is a warning and the solve is done again).
fn lookup(run: &mut Run<'_>, names: &CacheNames) -> Option<(HydroResults, Solved)> {
    let db = cache_entry(run, &names.database)?;
    let results = database::from_str(&String::from_utf8_lossy(&db), &names.database).ok()?;
    let nodal = storage::read(&mut cache_entry(run, &names.transfer)?.as_slice()).ok()?;
    let figures: TransferCoreFigures =
        serde_json::from_slice(&cache_entry(run, &names.figures)?).ok()?;
    let projection_vtu = cache_entry(run, &names.projection)?;
    Some((
        results,
        Solved::Cached(Box::new(CachedTransfer {
            nodal,
            figures,
            projection_vtu,
        })),
    ))
}

/// Stage `transfer`: the nodal force coefficients, `transfer.bin`,
/// `transfer-projection.vtu`.
pub(super) fn transfer_stage(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
    hydro: &HydroOutput,
    solved: Solved,
) -> Result<NodalCoefficients, PipelineError> {
    run.begin(
        Stage::Transfer,
        "pressures at the FEM Gauss points, nodal force coefficients",
    )?;
    let (nodal, core, projection_vtu, hit) = match solved {
        Solved::Cached(c) => {
            let c = *c;
            (c.nodal, c.figures, c.projection_vtu, true)
        }
        Solved::Fresh(solution, names) => {
            let threads = run.job.context().threads;
            let t = {
                let shared: Mutex<&mut dyn super::Reporter> = Mutex::new(&mut *run.reporter);
                let progress = super::progress_fn(&shared, Stage::Transfer, "faces", "transfer");
                transfer(
                    &ship.hull,
                    &balance.position,
                    &hydro.bem,
                    &solution,
                    &TransferOptions {
                        threads,
                        cancel: run.cancel.clone(),
                        ..TransferOptions::default()
                    },
                    &progress,
                )
                .map_err(|e| PipelineError::new(Stage::Transfer, ship.name.clone(), e))?
            };
            let comparison = t.comparison();
            let worst = comparison
                .iter()
                .filter(|r| r.significant)
                .map(|r| r.rel)
                .fold(0.0f64, f64::max);
            let p = &t.projection;
            let core = TransferCoreFigures {
                wetted_points: p.wetted,
                gauss_points: p.gauss_points,
                wetted_faces: t.wetted_faces,
                projection: ProjectionFigure {
                    moved: p.moved,
                    max_m: p.max_m,
                    mean_moved_m: p.mean_moved_m,
                },
                struct_vs_hydro: comparison
                    .into_iter()
                    .map(|r| ComparisonFigure {
                        coefficient: r.name,
                        scale: r.scale,
                        max_diff: r.max_diff,
                        rel: r.rel,
                        significant: r.significant,
                    })
                    .collect(),
                worst_significant_rel: worst,
            };
            let mut vtu = Vec::new();
            crate::report::vtu::write_projection_vtu(&t.points, &mut vtu).map_err(|e| {
                PipelineError::new(
                    Stage::Transfer,
                    "transfer-projection.vtu",
                    ErrorKind::Input(e.to_string()),
                )
            })?;
            let mut bin = Vec::new();
            if storage::write(&t.nodal, Precision::F64, &mut bin).is_ok() {
                run.cache.store(&names.transfer, &bin);
            }
            if let Ok(json) = serde_json::to_vec(&core) {
                run.cache.store(&names.figures, &json);
            }
            run.cache.store(&names.projection, &vtu);
            (t.nodal, core, vtu, false)
        }
    };
    run.write(
        Stage::Transfer,
        "transfer-projection.vtu",
        Box::new(|w| w.write_all(&projection_vtu)),
    )?;
    run.write(
        Stage::Transfer,
        "transfer.bin",
        Box::new(|mut w| {
            storage::write(&nodal, Precision::F32, &mut w).map_err(std::io::Error::other)
        }),
    )?;
    let line = if hit {
        format!(
            "{} wetted nodes (from the cache) -> transfer.bin, transfer-projection.vtu",
            nodal.nodes.len()
        )
    } else {
        format!(
            "{} wetted points on {} elements ({} moved out of the hydro mesh, at most {:.1} mm), {} nodes; struct vs hydro coefficients within {:.2} % -> transfer.bin, transfer-projection.vtu",
            core.wetted_points,
            core.wetted_faces,
            core.projection.moved,
            1e3 * core.projection.max_m,
            nodal.nodes.len(),
            100.0 * core.worst_significant_rel
        )
    };
    run.summary.transfer = Some(TransferFigures {
        core,
        nodes: nodal.nodes.len(),
        memory_bytes: nodal.memory_bytes(),
        file_bytes: storage::file_size(&nodal, Precision::F32),
        cache: TransferCacheFigure { hit },
    });
    run.end(&line)?;
    Ok(nodal)
}
