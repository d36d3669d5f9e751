//! Stages `model` and `balance`: the ship read, its outer shell and masses, floated.

use std::path::Path;

use super::config::Job;
use super::summary::{HullFigures, ModelFigures, WarningFigure};
use super::{ErrorKind, PipelineError, Run, Stage, Warning};
use crate::bdf::ReadOptions;
use crate::hull::{Hull, HullOptions, extract_hull};
use crate::hydrostatics::{BalanceOptions, BalanceResult, Surface, TriSurface, balance};
use crate::model::Model;
use crate::model::mass::{MassModel, MassProperties, mass_model};
use crate::units::UnitSystem;

/// A ship ready to float: the model, its outer shell, its masses and the shell as a
/// triangulated surface. `seaload hull`, `balance`, `mesh`, `hydro` and the pipeline
/// all start from one.
#[derive(Debug, Clone)]
pub struct ShipModel {
    /// `built-in frigate`, or the deck's path as given.
    pub name: String,
    /// The model (SI, resolved).
    pub model: Model,
    /// The outer shell with its Gauss points.
    pub hull: Hull,
    /// The nodal-mass model.
    pub masses: MassModel,
    /// Its totals (kg, model frame).
    pub mass: MassProperties,
    /// The outer shell triangulated, for hydrostatics and the mesher.
    pub surface: TriSurface,
}

impl ShipModel {
    /// The ship of `model` (called `name` in messages) with the outer shell of
    /// `hull_options`. Errors are those of stage `model`.
    pub fn new(
        model: Model,
        name: impl Into<String>,
        hull_options: &HullOptions,
    ) -> Result<ShipModel, PipelineError> {
        let name = name.into();
        let shell =
            |e: ErrorKind| PipelineError::new(Stage::Model, format!("{name}: outer shell"), e);
        let hull = extract_hull(&model, hull_options).map_err(|e| shell(e.into()))?;
        let masses =
            mass_model(&model).map_err(|e| PipelineError::new(Stage::Model, name.clone(), e))?;
        let mass = masses.properties();
        let surface = Surface::from_hull(&hull)
            .and_then(|s| TriSurface::new(&s))
            .map_err(|e| shell(e.into()))?;
        Ok(ShipModel {
            name,
            model,
            hull,
            masses,
            mass,
            surface,
        })
    }

    /// Reads the deck `path` (BDF, or INP by its extension) in `units`, with `symbols`
    /// for its INCLUDE paths, and makes the ship.
    pub fn read(
        path: &Path,
        units: UnitSystem,
        symbols: &std::collections::BTreeMap<String, String>,
        hull_options: &HullOptions,
    ) -> Result<ShipModel, PipelineError> {
        let opts = ReadOptions {
            units,
            symbols: symbols.clone().into_iter().collect(),
            ..Default::default()
        };
        let model = crate::deck::read_deck(path, &opts)
            .map_err(|e| PipelineError::new(Stage::Model, "", e))?;
        ShipModel::new(model, path.display().to_string(), hull_options)
    }

    /// The ship of a job: its deck, or the built-in fixture.
    pub fn of_job(job: &Job) -> Result<ShipModel, PipelineError> {
        let m = &job.config().model;
        match &m.path {
            Some(p) => {
                let ship = ShipModel::read(p, m.units, &job.context().symbols, job.hull_options())?;
                crate::model::mass::check_unread_mass(&ship.model, m.allow_unread_mass).map_err(
                    |e| {
                        // a located message names the card's file itself
                        let context = if e.located() { "" } else { ship.name.as_str() };
                        PipelineError::new(Stage::Model, context, e)
                    },
                )?;
                Ok(ship)
            }
            None => {
                let f = m
                    .fixture
                    .build_default()
                    .map_err(|e| PipelineError::new(Stage::Model, "built-in fixture", e))?;
                ShipModel::new(f.model, format!("built-in {}", f.name), job.hull_options())
            }
        }
    }

    /// The CG (m) in the earth frame of `balance`'s position, on y = 0 exactly when
    /// `symmetric` (the hydro mesh is a symmetric half) and the CG is there to round-off.
    pub fn cg_earth(&self, balance: &BalanceResult, symmetric: bool) -> nalgebra::Point3<f64> {
        let mut c = balance.position.to_earth(&self.mass.cg_model);
        if symmetric && c.y.abs() <= 1e-9 * c.coords.norm().max(1.0) {
            c.y = 0.0;
        }
        c
    }

    /// Floats the ship in still water of density `rho` (kg/m³) under gravity `g` (m/s²).
    pub fn balance(&self, rho: f64, g: f64) -> Result<BalanceResult, PipelineError> {
        balance(
            &self.surface,
            &self.mass,
            &BalanceOptions {
                rho_water_kg_m3: rho,
                g_m_s2: g,
                ..BalanceOptions::default()
            },
        )
        .map_err(|e| PipelineError::new(Stage::Balance, self.name.clone(), e))
    }
}

/// Stage `model`: the ship, `hull.vtu`.
pub(super) fn model(run: &mut Run<'_>) -> Result<ShipModel, PipelineError> {
    run.begin(Stage::Model, "read the deck, select the outer shell")?;
    let ship = ShipModel::of_job(run.job)?;
    // no output may replace a file the model (or the user's hydro mesh) was read from
    let inputs: Vec<std::path::PathBuf> = ship
        .model
        .sources
        .files()
        .iter()
        .map(|f| f.path.clone())
        .chain(run.job.config().hydro.mesh.clone())
        .collect();
    run.sink.protect(&inputs);
    // and none may lie in the output folder at all (with --force the folder may hold
    // anything; the model's own path is checked by the caller, its INCLUDEs here)
    let out_dir = run
        .sink
        .local_path("summary.json")
        .and_then(|p| p.parent().and_then(|d| std::fs::canonicalize(d).ok()));
    if let Some(dir) = out_dir
        && let Some(p) = inputs.iter().find(|p| {
            std::fs::canonicalize(p).is_ok_and(|c| c.parent().is_some_and(|d| d.starts_with(&dir)))
        })
    {
        return Err(PipelineError::new(
            Stage::Model,
            ship.name.clone(),
            ErrorKind::Input(format!(
                "{} is read by the run and lies in the output folder {}: choose another folder",
                p.display(),
                dir.display()
            )),
        ));
    }
    let hull = &ship.hull;
    run.write(
        Stage::Model,
        "hull.vtu",
        Box::new(|mut w| crate::report::vtu::write_hull_vtu(hull, &mut w)),
    )?;
    let area = hull.area_m2();
    let gauss: usize = hull.faces.iter().map(|f| f.gauss.len()).sum();
    let mut figures = Vec::new();
    for w in &hull.warnings {
        let warning = Warning {
            stage: Stage::Model,
            kind: w.kind.name().into(),
            element_ids: w.element_ids.clone(),
            node_ids: w.edges.iter().flatten().copied().collect(),
            message: w.message.clone(),
        };
        figures.push(WarningFigure::from(&warning));
        run.warn(warning);
    }
    let m = &ship.model;
    let mass = &ship.mass;
    run.summary.model = Some(ModelFigures {
        source: ship.name.clone(),
        nodes: m.nodes.len(),
        elements: m.elements.len(),
        mass_kg: mass.total,
        cg_model_m: [mass.cg_model.x, mass.cg_model.y, mass.cg_model.z],
        hull: HullFigures {
            elements: hull.faces.len(),
            area_m2: area,
            gauss_points: gauss,
            closed: hull.closed,
            warnings: figures,
        },
    });
    let line = format!(
        "{}: {} nodes, {} elements, {:.1} t; outer shell {} elements, {:.0} m², {gauss} Gauss points -> hull.vtu",
        ship.name,
        m.nodes.len(),
        m.elements.len(),
        mass.total / 1000.0,
        hull.faces.len(),
        area
    );
    run.end(&line)?;
    Ok(ship)
}

/// Stage `balance`: the still-water equilibrium.
pub(super) fn balance_stage(
    run: &mut Run<'_>,
    ship: &ShipModel,
) -> Result<BalanceResult, PipelineError> {
    run.begin(Stage::Balance, "float the ship in still water")?;
    let env = &run.job.config().environment;
    let balanced = ship.balance(env.rho, env.g)?;
    for w in &balanced.warnings {
        run.warn(Warning::new(Stage::Balance, w.kind(), w.to_string()));
    }
    let line = format!(
        "waterline at the CG {:.3} m, heel {:.3}°, trim {:.3}°, GM_T {:.2} m, GM_L {:.1} m, {} iterations",
        balanced.z_waterline_at_cg,
        balanced.heel_deg,
        balanced.trim_deg,
        balanced.gm_t,
        balanced.gm_l,
        balanced.iterations
    );
    // the hull in the earth frame, where the hydro mesh and the projection are
    run.write(
        Stage::Balance,
        "hull-earth.vtu",
        Box::new(|mut w| {
            crate::report::vtu::write_hull_vtu_earth(&ship.hull, &balanced.position, &mut w)
        }),
    )?;
    run.summary.balance = Some(balanced.clone());
    run.end(&format!("{line} -> hull-earth.vtu"))?;
    Ok(balanced)
}
