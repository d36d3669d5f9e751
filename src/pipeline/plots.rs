//! Stage `plots`: the figures of a run (PNG), as formats/run.md lists them.

use super::summary::PlotsFigures;
use super::{EventsOutput, PipelineError, Run, Stage, TimeDomainOutput};
use crate::bem::results::HydroResults;
use crate::report::plot::{LinePlot, Series};

/// Renders `plot` into `plots/NAME` (not at all when the sink keeps no files).
fn png(run: &mut Run<'_>, name: &str, plot: &LinePlot) -> Result<String, PipelineError> {
    let file = format!("plots/{name}");
    if run.sink.keeps_files() {
        let bytes = plot
            .to_png()
            .map_err(|e| PipelineError::new(Stage::Plots, name, e))?;
        run.sink
            .write_bytes(&file, &bytes)
            .map_err(|e| PipelineError::new(Stage::Plots, "", e))?;
    }
    Ok(file)
}

/// A quantity of a time-series sample (for the plots).
type SampleValue = dyn Fn(&crate::timedomain::Sample) -> f64;

pub(super) fn plots(
    run: &mut Run<'_>,
    results: &HydroResults,
    td: &TimeDomainOutput,
    ev: &EventsOutput,
) -> Result<Vec<String>, PipelineError> {
    run.begin(Stage::Plots, "figures")?;
    let runs = &td.runs;
    let mut written = Vec::new();
    let main = &runs[0];
    let t = main.series.column(|s| s.t_s);
    let curve = |name: &str, v: Vec<f64>| Series::new(name, t.iter().copied().zip(v).collect());
    let s = &main.series;
    let heave = LinePlot {
        title: "Heave force components (body frame)".into(),
        x_label: "t (s)".into(),
        y_label: "F_z (N)".into(),
        series: vec![
            curve("diffraction", s.column(|x| x.forces.diffraction[2])),
            curve("Froude–Krylov", s.column(|x| x.forces.froude_krylov[2])),
            curve(
                "hydrostatic + gravity",
                s.column(|x| x.forces.hydrostatic[2] + x.forces.gravity[2]),
            ),
            curve("radiation", s.column(|x| x.forces.radiation[2])),
        ],
    };
    written.push(png(run, "heave-force-components.png", &heave)?);
    // one curve per run of a quantity of its samples
    let per_run =
        |title: &str, unit: &str, f: &dyn Fn(&crate::timedomain::Sample) -> f64| LinePlot {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series: runs
                .iter()
                .map(|r| {
                    let points = r.series.samples.iter().map(|x| (x.t_s, f(x))).collect();
                    Series::new(r.label.clone(), points)
                })
                .collect(),
        };
    let plots: [(&str, &str, &str, &SampleValue); 4] = [
        (
            "total-heave-force.png",
            "Total heave force",
            "F_z (N)",
            &|x| x.forces.total[2],
        ),
        (
            "total-pitch-moment.png",
            "Total pitch moment",
            "M_y (N·m)",
            &|x| x.forces.total[4],
        ),
        ("heave-motion.png", "Heave of the CG", "heave (m)", &|x| {
            x.motion[2]
        }),
        ("pitch-motion.png", "Pitch", "pitch (deg)", &|x| {
            x.motion[4].to_degrees()
        }),
    ];
    for (file, title, unit, f) in plots {
        written.push(png(run, file, &per_run(title, unit, f))?);
    }
    if let Some(rao) = &results.rao {
        for (b, beta) in results.heading_deg.iter().enumerate() {
            let p = LinePlot {
                title: format!("RAOs, heading {beta}°"),
                x_label: "ω (rad/s)".into(),
                y_label: "|heave| (m/m), |pitch| (deg/m)".into(),
                series: vec![
                    Series::new(
                        "heave",
                        results
                            .omega
                            .iter()
                            .enumerate()
                            .map(|(w, om)| (*om, rao.get(w, b, 2).norm()))
                            .collect(),
                    ),
                    Series::new(
                        "pitch",
                        results
                            .omega
                            .iter()
                            .enumerate()
                            .map(|(w, om)| (*om, rao.get(w, b, 4).norm().to_degrees()))
                            .collect(),
                    ),
                ],
            };
            // named by the heading in degrees (180 for head seas), not by its index
            written.push(png(run, &format!("rao-heading-{beta}.png"), &p)?);
        }
    }
    let events = &ev.cases;
    // hydrodynamic heave force and pitch moment: hydro-mesh and FEM-shell seakeeping and
    // the summed nodal loads ("struct FEM"), as the method's own figures compare them
    let hydrodynamic = |x: &crate::timedomain::Sample, d: usize| {
        let f = &x.forces;
        f.diffraction[d] + f.froude_krylov[d] + f.hydrostatic[d] + f.radiation[d]
    };
    for (file, title, unit, dof) in [
        (
            "compare-heave-force.png",
            "Hydrodynamic heave force (body axes)",
            "F_z (N)",
            2usize,
        ),
        (
            "compare-pitch-moment.png",
            "Hydrodynamic pitch moment about the CG (body axes)",
            "M_y (N·m)",
            4,
        ),
    ] {
        let mut series: Vec<Series> = runs
            .iter()
            .filter(|r| r.label.ends_with("nonlinear"))
            .map(|r| {
                let name = if r.label.starts_with("hydro") {
                    "hydro seakeeping"
                } else {
                    "struct seakeeping"
                };
                Series::new(
                    name,
                    r.series
                        .samples
                        .iter()
                        .map(|x| (x.t_s, hydrodynamic(x, dof)))
                        .collect(),
                )
            })
            .collect();
        let mut fem = Series::new(
            "struct FEM (summed nodal loads)",
            ev.fem.iter().map(|(t, w)| (*t, w[dof])).collect(),
        );
        fem.dashed = true;
        series.push(fem);
        let p = LinePlot {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series,
        };
        written.push(png(run, file, &p)?);
    }
    if !events.is_empty() {
        for (file, title, unit, pick) in [
            (
                "sections-vbm.png",
                "Vertical bending moment along the hull (positive hogging)",
                "VBM (N·m)",
                0usize,
            ),
            (
                "sections-shear.png",
                "Vertical shear force along the hull",
                "Q_z (N)",
                1,
            ),
        ] {
            let p = LinePlot {
                title: title.into(),
                x_label: "x (m, model frame)".into(),
                y_label: unit.into(),
                series: events
                    .iter()
                    .map(|e| {
                        Series::new(
                            format!("case {}: {}", e.case.id, e.case.name),
                            e.sections
                                .iter()
                                .map(|s| {
                                    (
                                        s.x_m,
                                        if pick == 0 {
                                            s.vertical_bending_nm
                                        } else {
                                            s.shear_z_n
                                        },
                                    )
                                })
                                .collect(),
                        )
                    })
                    .collect(),
            };
            written.push(png(run, file, &p)?);
        }
    }
    let line = format!("{} PNG files in plots/", written.len());
    run.summary.plots = Some(PlotsFigures {
        files: written.clone(),
    });
    run.end(&line)?;
    Ok(written)
}
