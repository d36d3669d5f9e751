//! A real head-sea run on a committed fixture with library calls only: read the deck,
//! select the hull, float it, mesh it coarsely, solve the BEM problem about the CG,
//! simulate an irregular sea with nonlinear Froude–Krylov on the FEM Gauss points.
//! Shared by tests/events.rs and tests/event_solvers.rs.

use std::path::Path;

use nalgebra::{Matrix6, Point3, Vector3};
use seaload::bdf::{ReadOptions, read_bdf};
use seaload::bem::mesh::BemMesh;
use seaload::bem::results::HydroResults;
use seaload::bem::solve::{SolveOptions, solve};
use seaload::hull::{Hull, HullOptions, Selection, extract_hull};
use seaload::hydromesh::{MeshOptions, PanelSize, build_mesh};
use seaload::hydrostatics::{BalanceOptions, FloatingPosition, Surface, TriSurface, balance};
use seaload::model::Model;
use seaload::model::mass::{MassModel, mass_model};
use seaload::timedomain::{
    IntegrationSurface, LinearHydro, RadiationMethod, Ship, SimulationParams, TimeSeries, simulate,
};
use seaload::transfer::{C64, ModeForces, NodalCoefficients, NodalSpeedTerms};
use seaload::waves::{DiscretisationParams, Ramp, Spectrum, Water, WaveField, irregular};

/// Everything a test needs from one run.
pub struct Run {
    pub name: String,
    pub model: Model,
    pub mass: MassModel,
    pub hull: Hull,
    pub pose: FloatingPosition,
    pub field: WaveField,
    pub results: HydroResults,
    pub hydro: LinearHydro,
    pub series: TimeSeries,
    pub dt_s: f64,
}

/// Sea and run parameters of the event tests: JONSWAP Hs 10 m, Tp 12 s, γ 3.3, head seas,
/// 40 components, a 10 s ramp; `duration_s` at Δt = 0.1 s; BEM on about `panels`
/// panels at 12 frequencies from 0.2 to 2 rad/s.
pub fn head_sea_run(name: &str, duration_s: f64, panels: usize) -> Run {
    head_sea_run_at(name, duration_s, panels, 0.0)
}

/// [`head_sea_run`] at the forward speed `speed_m_s` (m/s): the BEM at speed, the waves
/// seen from the moving ship. At speed surge, sway and yaw are prescribed (the
/// frequency-domain response), as `seaload run` does by default: free, the barge has
/// nothing to keep its speed and these seas slow it by 4 m/s within 45 s, far from the
/// constant speed its coefficients are for.
pub fn head_sea_run_at(name: &str, duration_s: f64, panels: usize, speed_m_s: f64) -> Run {
    head_sea_run_on(name, duration_s, panels, speed_m_s, false)
}

/// [`head_sea_run_at`] with, for `encounter_grid`, the radiation solved at the waves'
/// encounter frequencies (`SolveOptions::encounter_radiation_grid`, one solve per
/// frequency, as `seaload run` solves at speed).
pub fn head_sea_run_on(
    name: &str,
    duration_s: f64,
    panels: usize,
    speed_m_s: f64,
    encounter_grid: bool,
) -> Run {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fixtures/{name}.bdf"));
    let model = read_bdf(&path, &ReadOptions::default()).unwrap();
    let hull = extract_hull(
        &model,
        &HullOptions {
            selection: Selection::Auto,
            ..HullOptions::default()
        },
    )
    .unwrap();
    let mass = mass_model(&model).unwrap();
    let props = mass.properties();
    let tri = TriSurface::new(&Surface::from_hull(&hull).unwrap()).unwrap();
    let bal = balance(&tri, &props, &BalanceOptions::default()).unwrap();
    assert!(bal.converged, "{name}: balance");
    let pose = bal.position;
    let built = build_mesh(
        &tri,
        &pose,
        &MeshOptions {
            size: PanelSize::Panels(panels),
            lid: false,
            // coarse on purpose (the decks' balance is the subject, not the mesh)
            max_volume_error_rel: f64::INFINITY,
            ..MeshOptions::default()
        },
    )
    .unwrap();
    // the solver's mesh as the pipeline makes it: warped waterline quads flattened about
    // their waterline edge, the checks before the solve, the whole body
    let bem = BemMesh::from_hydro_mesh(&built.mesh, false, false, &Point3::origin()).unwrap();
    let cg_earth = pose.to_earth(&props.cg_model);
    let omegas: Vec<f64> = (0..12).map(|i| 0.2 + 1.8 * i as f64 / 11.0).collect();
    let sol = solve(
        &bem,
        &SolveOptions {
            rotation_center: cg_earth,
            omegas,
            headings_deg: vec![180.0],
            speed_m_s,
            encounter_radiation_grid: encounter_grid,
            ..SolveOptions::default()
        },
        None,
        &|_, _| {},
    )
    .unwrap();
    let stiffness = Matrix6::from_fn(|i, j| bal.hydrostatic_stiffness[i][j]);
    let hydro = LinearHydro::from_results(&sol.results, &stiffness).unwrap();
    let sp = Spectrum::jonswap(10.0, 12.0, 3.3).unwrap();
    let train = irregular(
        &sp,
        std::f64::consts::PI,
        &DiscretisationParams {
            count: 40,
            ..DiscretisationParams::default()
        },
    )
    .unwrap();
    let field = WaveField::new(train.components, Water::default())
        .with_ramp(Ramp { duration_s: 10.0 })
        .seen_moving_at(speed_m_s);
    let ship = Ship::from_mass(&props, &pose);
    let surface = IntegrationSurface::from_hull(&hull, &pose, &props.cg_model);
    let dt = 0.1;
    let params = SimulationParams {
        dt_s: dt,
        duration_s,
        radiation: RadiationMethod::Convolution { memory_s: 30.0 },
        horizontal: if speed_m_s > 0.0 {
            [seaload::timedomain::Constraint::Prescribed; 3]
        } else {
            [seaload::timedomain::Constraint::Free; 3]
        },
        ..SimulationParams::default()
    };
    let series = simulate(&ship, &hydro, &field, Some(&surface), &params, &mut |_| {}).unwrap();
    Run {
        name: name.to_string(),
        model,
        mass,
        hull,
        pose,
        field,
        results: sol.results,
        hydro,
        series,
        dt_s: dt,
    }
}

/// Nodal coefficients whose sums over the nodes are exactly the run's rigid-body
/// database (A(ω), B(ω), A∞, diffraction, Froude–Krylov about the CG): each rigid-body
/// wrench is spread over a few well separated hull nodes by the least-norm set of nodal
/// forces with that resultant. Not a pressure transfer, but a known set of nodal
/// coefficients to test the reconstruction and the event case against the simulation.
pub fn spread_coefficients(run: &Run) -> NodalCoefficients {
    let cg = run.mass.properties().cg_model;
    let r0 = *run.pose.rotation().matrix();
    // hull nodes: the extremes in x, y, z and some in between
    let mut ids: Vec<u32> = run
        .hull
        .faces
        .iter()
        .flat_map(|f| f.nodes.iter().copied())
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let pos = |n: u32| run.model.position(n).unwrap();
    let pick = |key: &dyn Fn(&Point3<f64>) -> f64| {
        *ids.iter()
            .max_by(|&&a, &&b| key(&pos(a)).total_cmp(&key(&pos(b))))
            .unwrap()
    };
    let mut nodes = vec![
        pick(&|p| p.x),
        pick(&|p| -p.x),
        pick(&|p| p.y + 0.1 * p.x),
        pick(&|p| -p.y + 0.1 * p.x),
        pick(&|p| p.y - 0.1 * p.x),
        pick(&|p| -p.y - 0.1 * p.x),
        pick(&|p| -p.z + 0.01 * p.x),
        pick(&|p| -p.z - 0.01 * p.x),
    ];
    nodes.sort_unstable();
    nodes.dedup();
    let n = nodes.len();
    // A (6 × 3n): rows Σ f and Σ r × f about the CG (model frame)
    let mut a = nalgebra::DMatrix::<f64>::zeros(6, 3 * n);
    for (k, &id) in nodes.iter().enumerate() {
        let r: Vector3<f64> = pos(id) - cg;
        for d in 0..3 {
            a[(d, 3 * k + d)] = 1.0;
        }
        let skew = nalgebra::Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0);
        for i in 0..3 {
            for j in 0..3 {
                a[(3 + i, 3 * k + j)] = skew[(i, j)];
            }
        }
    }
    let d = a.transpose() * (&a * a.transpose()).try_inverse().unwrap();
    // earth wrench → model wrench → nodal forces
    let spread = |w_earth: [f64; 6]| -> Vec<[f64; 3]> {
        let f = r0.transpose() * Vector3::new(w_earth[0], w_earth[1], w_earth[2]);
        let m = r0.transpose() * Vector3::new(w_earth[3], w_earth[4], w_earth[5]);
        let x = &d * nalgebra::DVector::from_row_slice(&[f.x, f.y, f.z, m.x, m.y, m.z]);
        (0..n)
            .map(|k| [x[3 * k], x[3 * k + 1], x[3 * k + 2]])
            .collect()
    };
    let matrix = |m: &[[f64; 6]; 6]| -> Vec<ModeForces> {
        let mut out = vec![[[0.0; 3]; 6]; n];
        for j in 0..6 {
            let col: [f64; 6] = std::array::from_fn(|i| m[i][j]);
            for (k, f) in spread(col).into_iter().enumerate() {
                out[k][j] = f;
            }
        }
        out
    };
    let res = &run.results;
    let nw = res.omega.len();
    let nb = res.heading_deg.len();
    let exc = |t: &seaload::bem::results::ComplexArray| -> Vec<Vec<Vec<[C64; 3]>>> {
        (0..nw)
            .map(|w| {
                (0..nb)
                    .map(|b| {
                        let re = spread(std::array::from_fn(|i| t.get(w, b, i).re));
                        let im = spread(std::array::from_fn(|i| t.get(w, b, i).im));
                        re.iter()
                            .zip(&im)
                            .map(|(r, i)| std::array::from_fn(|c| C64::new(r[c], i[c])))
                            .collect()
                    })
                    .collect()
            })
            .collect()
    };
    let positions_model = nodes
        .iter()
        .map(|&n| {
            let p = pos(n);
            [p.x, p.y, p.z]
        })
        .collect();
    NodalCoefficients {
        nodes,
        positions_model,
        omega_rad_s: res.omega.clone(),
        radiation_omega_rad_s: res.radiation_omega.clone(),
        wavenumber_rad_m: res.wavenumber.clone(),
        heading_deg: res.heading_deg.clone(),
        reference_model: [cg.x, cg.y, cg.z],
        phase_reference_earth_m: [res.rotation_center[0], res.rotation_center[1]],
        added_mass_inf: matrix(&res.added_mass_inf),
        added_mass: res.added_mass.iter().map(matrix).collect(),
        damping: res.damping.iter().map(matrix).collect(),
        diffraction: exc(&res.diffraction),
        froude_krylov: exc(&res.froude_krylov),
        speed: res.speed_terms.as_ref().map(|st| {
            let per = |x: &Vec<[[f64; 6]; 6]>| x.iter().map(matrix).collect();
            NodalSpeedTerms {
                speed_m_s: res.speed_m_s,
                added_mass_u0: per(&st.added_mass_u0),
                damping_u0: per(&st.damping_u0),
                added_mass_u1: per(&st.added_mass_u1),
                damping_u1: per(&st.damping_u1),
                added_mass_u2: per(&st.added_mass_u2),
                damping_u2: per(&st.damping_u2),
                damping_inf_u1: matrix(&st.damping_inf_u1),
                force_inf_u2: matrix(&st.force_inf_u2),
            }
        }),
    }
}
