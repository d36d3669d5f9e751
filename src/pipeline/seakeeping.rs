//! Stage `timedomain`: seakeeping in the extreme sea, the main run and the comparisons
//! asked for.

use std::collections::BTreeMap;

use nalgebra::Matrix6;

use super::config::{Horizontal, RadiationChoice, SeaKind, SurfaceChoice};
use super::summary::{MinMax, RunFigures, TimeDomainFigures};
use super::{ErrorKind, MeshOutput, PipelineError, Progress, Run, ShipModel, Stage};
use crate::bem::results::HydroResults;
use crate::hydrostatics::BalanceResult;
use crate::timedomain::{
    Constraint, FroudeKrylov, IntegrationSurface, LinearHydro, RadiationMethod, Ship,
    SimulationParams, TimeSeries, estimate, simulate,
};
use crate::transfer::NodalCoefficients;
use crate::waves::{DiscretisationParams, Ramp, Water, WaveField, irregular, regular};

/// One time-domain run and what it was.
#[derive(Debug, Clone)]
pub struct TdRun {
    /// `struct nonlinear`, `struct linear`, `hydro nonlinear`, ...
    pub label: String,
    /// Its surface.
    pub surface: SurfaceChoice,
    /// Its Froude–Krylov and hydrostatic forces.
    pub froude_krylov: FroudeKrylov,
    /// The CSV file it went to.
    pub file: String,
    /// The samples.
    pub series: TimeSeries,
}

/// Stage `timedomain`'s output: the runs (the main one first) and the sea.
#[derive(Debug, Clone)]
pub struct TimeDomainOutput {
    /// The runs, the main one first.
    pub runs: Vec<TdRun>,
    /// The sea, with its ramp.
    pub field: WaveField,
}

impl TimeDomainOutput {
    /// The run on the FEM shell that the events are taken from: the one with the main
    /// Froude–Krylov choice, else any on the shell.
    pub fn struct_run(&self, froude_krylov: FroudeKrylov) -> Option<&TdRun> {
        let on_struct = |r: &&TdRun| r.surface == SurfaceChoice::Struct;
        self.runs
            .iter()
            .filter(on_struct)
            .find(|r| r.froude_krylov == froude_krylov)
            .or_else(|| self.runs.iter().find(on_struct))
    }
}

fn mat6(a: &[[f64; 6]; 6]) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| a[i][j])
}

/// Before the BEM: what the time-domain runs will hold in memory and compute, estimated
/// from the settings, the FEM shell's Gauss points and the ship's extent
/// ([`crate::timedomain::estimate`]), so that a run that cannot fit in the memory
/// available, or would run for weeks ([`super::config::limits::MAX_TD_TERMS`]), is
/// refused now, naming the settings, rather than after the BEM and the transfer. Every
/// run's samples are kept (the events are taken from them); one wave grid at a time.
pub(super) fn preflight(
    run: &Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
) -> Result<(), PipelineError> {
    use super::config::limits::MAX_TD_TERMS;
    let c = run.job.config();
    let (sim, sea) = (&c.simulation, &c.sea);
    let components = if sea.kind == SeaKind::Regular {
        1
    } else {
        sea.components
    };
    let pose = &balance.position;
    let surface = IntegrationSurface::from_hull(&ship.hull, pose, &ship.mass.cg_model);
    let cg = Ship::from_mass(&ship.mass, pose).cg_rest_earth;
    // the main run, the other Froude–Krylov mode, the other surface (about as many
    // points as the shell's)
    let mut modes = vec![sim.froude_krylov];
    if sim.compare_linear {
        modes.push(sim.froude_krylov.other());
    }
    if sim.compare_surfaces {
        modes.push(sim.froude_krylov);
    }
    let runs: Vec<_> = modes
        .iter()
        .map(|&fk| {
            let params = SimulationParams {
                dt_s: sim.dt,
                duration_s: sim.duration,
                froude_krylov: fk,
                ..SimulationParams::default()
            };
            estimate(
                components,
                true,
                sea.heading_deg.to_radians(),
                Some(&surface),
                &cg,
                &params,
            )
        })
        .collect();
    let samples: f64 = runs.iter().map(|r| r.samples_bytes).sum();
    let grid = runs.iter().map(|r| r.grid_bytes).fold(0.0, f64::max);
    let terms: f64 = runs.iter().map(|r| r.component_terms).sum();
    let nodes = runs.iter().map(|r| r.grid_nodes).max().unwrap_or(0);
    let steps = runs.first().map_or(0.0, |r| r.steps);
    let what = format!(
        "{} runs of {steps:.0} steps over {} Gauss points, {components} wave components on a wave grid of {nodes} nodes",
        runs.len(),
        surface.len()
    );
    let cut = "shorten simulation.duration, lengthen simulation.dt, lower sea.components or drop the comparison runs (simulation.compare_linear, simulation.compare_surfaces)";
    let steps_keys = ["simulation.duration", "simulation.dt"];
    let refuse = |keys: &[&str], message: String| {
        PipelineError::new(
            Stage::TimeDomain,
            "",
            ErrorKind::Config(run.job.problem(keys, message)),
        )
    };
    let available = crate::bem::cpu::available_memory_bytes();
    if let Some(a) = available.filter(|&a| samples + grid > a as f64) {
        let keys: &[&str] = if samples >= grid {
            &steps_keys
        } else {
            &["sea.components"]
        };
        return Err(refuse(
            keys,
            format!(
                "the time domain needs about {:.1} GB of memory ({what}), {:.1} GB is available: {cut}",
                (samples + grid) / 1e9,
                a as f64 / 1e9
            ),
        ));
    }
    if terms > MAX_TD_TERMS {
        return Err(refuse(
            &steps_keys,
            format!(
                "the time domain needs about {terms:.1e} wave-component terms ({what}), more than the {MAX_TD_TERMS:.0e} allowed (weeks of computing): {cut}"
            ),
        ));
    }
    Ok(())
}

/// Stage `timedomain`: the runs, `timeseries*.csv`.
pub(super) fn time_domain(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
    mesh: &MeshOutput,
    results: &HydroResults,
    nodal: &NodalCoefficients,
) -> Result<TimeDomainOutput, PipelineError> {
    run.begin(Stage::TimeDomain, "seakeeping in the extreme sea")?;
    let c = run.job.config();
    let sim = &c.simulation;
    let sea = &c.sea;
    let err = |what: &str, e: ErrorKind| PipelineError::new(Stage::TimeDomain, what, e);
    let stiffness = mat6(&balance.hydrostatic_stiffness);
    let hydro = LinearHydro::from_results(results, &stiffness)
        .map_err(|e| err("hydro database", e.into()))?;
    let pose = &balance.position;
    // a run on the FEM shell takes the linear forces its nodal loads sum to: the
    // coefficients integrated over the FEM mesh (the transfer's), so that the event load
    // cases reproduce the simulation's forces; a run on the hydro mesh takes the BEM's
    let struct_hydro = LinearHydro::from_rigid(&nodal.integrated(pose), &stiffness)
        .map_err(|e| err("transfer coefficients", e.into()))?;
    let body = Ship::from_mass(&ship.mass, pose);
    let heading = sea.heading_deg.to_radians();
    let spectrum = run.job.spectrum().map_err(|e| err("sea", e.into()))?;
    let train = match spectrum {
        None => regular(sea.hs, sea.tp, heading, 0.0).map_err(|e| err("sea", e.into()))?,
        Some(spectrum) => {
            debug_assert!(sea.kind != SeaKind::Regular);
            let w_max = results.omega.last().copied().unwrap_or(2.0);
            let wp = spectrum.omega_peak();
            irregular(
                &spectrum,
                heading,
                &DiscretisationParams {
                    count: sea.components,
                    omega_min: Some((0.5 * wp).max(results.omega[0])),
                    omega_max: Some((3.5 * wp).min(w_max)),
                    seed: sea.seed,
                    ..DiscretisationParams::default()
                },
            )
            .map_err(|e| err("sea", e.into()))?
        }
    };
    let water = Water {
        rho_kg_m3: c.environment.rho,
        g_m_s2: c.environment.g,
    };
    // at forward speed the waves are seen from the ship's mean position moving at the
    // database's speed: each component's phase turns at its encounter frequency
    let speed_m_s = results.speed_m_s;
    let mut field = WaveField::new(train.components.clone(), water).seen_moving_at(speed_m_s);
    if sea.ramp > 0.0 {
        field = field.with_ramp(Ramp {
            duration_s: sea.ramp,
        });
    }
    let max_encounter = field
        .phase_omegas()
        .iter()
        .fold(0.0f64, |m, w| m.max(w.abs()));
    // the radiation's highest (encounter) frequency: the grid's, or at speed the pairs'
    let grid_max = results.radiation_grid().last().copied().unwrap_or(0.0);
    let mut warnings = Vec::new();
    if speed_m_s > 0.0 && sim.horizontal == Horizontal::Free {
        let w = super::Warning::new(
            Stage::TimeDomain,
            "free_surge_at_speed",
            format!(
                "simulation.horizontal = \"free\" at {} kn: nothing holds the ship at its speed (no thrust), so the mean surge drifts away from the speed the coefficients are for; \"prescribed\" keeps surge, sway and yaw at their frequency-domain responses",
                sim.speed_kn
            ),
        );
        warnings.push(super::summary::WarningFigure::from(&w));
        run.warn(w);
    }
    if max_encounter > grid_max * (1.0 + 1e-9) {
        let w = super::Warning::new(
            Stage::TimeDomain,
            "encounter_beyond_grid",
            format!(
                "at {} kn the sea's encounter frequencies reach {max_encounter:.3} rad/s, beyond the highest frequency of the database's radiation coefficients, {grid_max:.3} rad/s: the radiation coefficients are held at their last values there and the memory kernels cut; raise hydro.omega.max",
                sim.speed_kn
            ),
        );
        warnings.push(super::summary::WarningFigure::from(&w));
        run.warn(w);
    }
    let on_struct = IntegrationSurface::from_hull(&ship.hull, pose, &ship.mass.cg_model);
    let on_hydro = (sim.surface == SurfaceChoice::Hydro || sim.compare_surfaces).then(|| {
        IntegrationSurface::from_hydro_mesh(
            &mesh.mesh,
            &ship.cg_earth(balance, mesh.mesh.symmetric_y),
            2,
        )
    });
    let radiation = match sim.radiation {
        RadiationChoice::StateSpace => RadiationMethod::StateSpace(Default::default()),
        RadiationChoice::Convolution => RadiationMethod::Convolution {
            memory_s: sim.memory,
        },
    };
    let mut plan = vec![(sim.surface, sim.froude_krylov)];
    if sim.compare_linear {
        plan.push((sim.surface, sim.froude_krylov.other()));
    }
    if sim.compare_surfaces {
        plan.push((sim.surface.other(), sim.froude_krylov));
    }
    let mut runs: Vec<TdRun> = Vec::new();
    let mut figures = BTreeMap::new();
    for (k, (surface_choice, fk)) in plan.into_iter().enumerate() {
        if k > 0 && run.reporter.cancelled() {
            return Err(err("", ErrorKind::Cancelled));
        }
        let label = format!("{} {}", surface_choice.name(), fk.name());
        let (surface, coefficients, coefficients_name) = match (surface_choice, &on_hydro) {
            (SurfaceChoice::Hydro, Some(h)) => (h, &hydro, "hydro mesh (BEM)"),
            _ => (&on_struct, &struct_hydro, "FEM mesh (transfer)"),
        };
        let params = SimulationParams {
            dt_s: sim.dt,
            duration_s: sim.duration,
            radiation: radiation.clone(),
            froude_krylov: fk,
            roll_damping_linear: sim.roll_damping_linear,
            roll_damping_quadratic: sim.roll_damping_quadratic,
            horizontal: match sim.horizontal {
                Horizontal::Free => [Constraint::Free; 3],
                Horizontal::Prescribed => [Constraint::Prescribed; 3],
            },
            cancel: run.cancel.clone(),
            ..SimulationParams::default()
        };
        let reporter = &mut *run.reporter;
        let mut progress = |p: &crate::timedomain::Progress| {
            let speed = if p.wall_s > 0.0 {
                p.t_s / p.wall_s
            } else {
                0.0
            };
            reporter.progress(
                Stage::TimeDomain,
                &Progress {
                    done: (p.t_s * 10.0).round() as u64,
                    total: (p.duration_s * 10.0).round() as u64,
                    unit: "0.1 s simulated",
                    message: format!(
                        "timedomain ({label}): t = {:.1} / {:.0} s, {speed:.1}× real time",
                        p.t_s, p.duration_s
                    ),
                },
            );
        };
        let series = simulate(
            &body,
            coefficients,
            &field,
            Some(surface),
            &params,
            &mut progress,
        )
        .map_err(|e| err(&format!("{label} run"), e.into()))?;
        let stat = |dof: usize| {
            let v = series.column(|s| s.motion[dof]);
            let (min, max) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            MinMax { min, max }
        };
        let file = if k == 0 {
            "timeseries.csv".to_string()
        } else {
            format!("timeseries-{}.csv", label.replace(' ', "-"))
        };
        run.write(
            Stage::TimeDomain,
            &file,
            Box::new(|mut w| series.write_csv(&mut w)),
        )?;
        figures.insert(
            label.clone(),
            RunFigures {
                file: file.clone(),
                linear_coefficients: coefficients_name.into(),
                radiation_tail_exponents: series.stats.tail_exponents,
                convolution_couplings: series.stats.convolution_couplings.clone(),
                steps: series.stats.steps,
                points: series.stats.points,
                equilibrium_offset: series.stats.equilibrium_offset,
                heave_m: stat(2),
                roll_rad: stat(3),
                pitch_rad: stat(4),
            },
        );
        run.summary.timings_s.stages.insert(
            format!("timedomain {label} (x real time)"),
            super::round3(series.stats.speed),
        );
        runs.push(TdRun {
            label,
            surface: surface_choice,
            froude_krylov: fk,
            file,
            series,
        });
    }
    run.summary.timedomain = Some(TimeDomainFigures {
        runs: figures,
        main: runs[0].label.clone(),
        wave_components: train.components.len(),
        nominal_repeat_period_s: train
            .nominal_repeat_period_s
            .is_finite()
            .then_some(train.nominal_repeat_period_s),
        speed_kn: sim.speed_kn,
        speed_m_s,
        max_encounter_omega_rad_s: max_encounter,
        warnings,
    });
    let line = format!(
        "{} run(s) of {} s at dt {} s{}, {} wave components, {} Gauss points, main run {:.1}× real time -> {}",
        runs.len(),
        sim.duration,
        sim.dt,
        if sim.speed_kn > 0.0 {
            format!(" at {} kn", sim.speed_kn)
        } else {
            String::new()
        },
        train.components.len(),
        on_struct.len(),
        runs[0].series.stats.speed,
        runs.iter()
            .map(|r| r.file.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    run.end(&line)?;
    Ok(TimeDomainOutput { runs, field })
}
