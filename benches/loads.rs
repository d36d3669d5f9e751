//! Load-deck benchmark: 100 balanced load cases on the frigate fixture meshed to about
//! 50,000 grids, written as a Nastran deck (INCLUDE of the model) and as a CalculiX deck.
//!
//! ```text
//! cargo bench --bench loads -- --element-size 0.52   # 48,500 grids
//! cargo bench --bench loads -- --element-size 0.5
//! ```
//!
//! Timed: building the 100 cases (`balanced_case`), writing the BDF deck, writing the INP
//! deck (model data included by `*INCLUDE`), each once, one thread, to files in
//! `target/bench-loads/`. Then the same for 100 event cases (`event_load_case`: nodal
//! Froude–Krylov and hydrostatics on the hull's Gauss points at 100 instants of a
//! synthetic heave–pitch motion in a 40-component JONSWAP sea, Hs 10 m, d'Alembert loads,
//! GRAV) with their sectional loads at 21 stations.

use std::time::Instant;

use nalgebra::Vector3;
use seaload::fixture::{FrigateParams, frigate};
use seaload::loads::{
    BdfDeckOptions, BulkData, InpDeckOptions, InpModelData, NodalLoad, balanced_case,
    choose_support, write_bdf_deck, write_inp_deck,
};
use seaload::model::mass::mass_model;

fn main() {
    let mut h = 0.37;
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "--element-size") {
        h = args[i + 1].parse().expect("--element-size METRES");
    }
    let fx = frigate(&FrigateParams {
        element_size_m: h,
        ..Default::default()
    })
    .expect("frigate");
    let model = fx.model;
    let mass = mass_model(&model).expect("mass");
    let zmin = model
        .nodes
        .iter()
        .map(|n| n.position_model.z)
        .fold(f64::INFINITY, f64::min);
    let t = Instant::now();
    let mut cases = Vec::new();
    for k in 0..100u32 {
        let phase = f64::from(k) * 0.0628;
        let ext: Vec<NodalLoad> = model
            .nodes
            .iter()
            .filter(|n| n.position_model.z < zmin + 1.0)
            .map(|n| NodalLoad {
                node: n.id,
                force_model_n: Vector3::new(
                    0.0,
                    0.0,
                    1e4 * (1.0 + 0.3 * (n.position_model.x / 20.0 + phase).sin()),
                ),
                moment_model_nm: Vector3::zeros(),
            })
            .collect();
        let g = Vector3::new(0.0, 0.0, -9.81);
        let w = Vector3::new(0.01, 0.02, 0.0);
        cases.push(
            balanced_case(&model, &mass, k + 1, &format!("case {k}"), &ext, g, w)
                .expect("case")
                .0,
        );
    }
    let build = t.elapsed().as_secs_f64();
    let support = choose_support(&model).expect("support");
    let dir = std::path::Path::new("target/bench-loads");
    std::fs::create_dir_all(dir).unwrap();
    let t = Instant::now();
    let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join("loads.bdf")).unwrap());
    let opts = BdfDeckOptions {
        bulk: BulkData::Include("frigate.bdf"),
        inertia_relief: false,
        title: "bench",
        carry_moments: true,
    };
    write_bdf_deck(&model, &cases, Some(&support), &opts, &mut f).unwrap();
    drop(f);
    let bdf = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join("loads.inp")).unwrap());
    let opts = InpDeckOptions {
        model: InpModelData::Include("frigate.inp"),
        carry_moments: true,
    };
    write_inp_deck(&model, &cases, &support, &opts, &mut f).unwrap();
    drop(f);
    let inp = t.elapsed().as_secs_f64();
    let size = |n: &str| std::fs::metadata(dir.join(n)).map_or(0, |m| m.len()) as f64 / 1e6;
    println!(
        "frigate h = {h} m: {} grids, {} elements, {} nodal loads per case",
        model.nodes.len(),
        model.elements.len(),
        cases[0].nodal.len()
    );
    println!("build 100 cases      {build:8.2} s");
    events(&model, &mass, &support, dir);
    println!(
        "write BDF (100 cases) {bdf:8.2} s  {:.0} MB",
        size("loads.bdf")
    );
    println!(
        "write INP (100 cases) {inp:8.2} s  {:.0} MB",
        size("loads.inp")
    );
}

/// 100 event cases at instants of a synthetic motion, their sections, both decks.
fn events(
    model: &seaload::model::Model,
    mass: &seaload::model::mass::MassModel,
    support: &seaload::loads::Support,
    dir: &std::path::Path,
) {
    use seaload::hull::{HullOptions, extract_hull};
    use seaload::hydrostatics::{BalanceOptions, Surface, TriSurface, balance};
    use seaload::loads::hydro_case::{EventContext, event_load_case};
    use seaload::loads::sections::{sectional_loads, stations_at};
    use seaload::timedomain::{Sample, TimeSeries};
    use seaload::waves::{DiscretisationParams, Spectrum, Water, WaveField, irregular};
    let t = Instant::now();
    let hull = extract_hull(model, &HullOptions::default()).expect("hull");
    let props = mass.properties();
    let tri = TriSurface::new(&Surface::from_hull(&hull).expect("surface")).expect("tri");
    let pose = balance(&tri, &props, &BalanceOptions::default())
        .expect("balance")
        .position;
    let gauss: usize = hull.faces.iter().map(|f| f.gauss.len()).sum();
    let setup = t.elapsed().as_secs_f64();
    let sp = Spectrum::jonswap(10.0, 12.0, 3.3).expect("spectrum");
    let train = irregular(
        &sp,
        std::f64::consts::PI,
        &DiscretisationParams {
            count: 40,
            ..DiscretisationParams::default()
        },
    )
    .expect("waves");
    let field = WaveField::new(train.components, Water::default());
    let series = TimeSeries {
        samples: (0..100)
            .map(|k| {
                let t = 0.5 * f64::from(k);
                let w = 0.6;
                let mut s = Sample {
                    t_s: t,
                    ..Sample::default()
                };
                s.motion[2] = 1.5 * (w * t).sin();
                s.motion[4] = 0.04 * (w * t + 1.0).sin();
                s.velocity[2] = 1.5 * w * (w * t).cos();
                s.velocity[4] = 0.04 * w * (w * t + 1.0).cos();
                s.omega_body[1] = s.velocity[4];
                s
            })
            .collect(),
        ..TimeSeries::default()
    };
    let ctx = EventContext {
        model,
        mass,
        hull: &hull,
        pose: &pose,
        field: &field,
        nodal: None,
        radiation_window_s: 60.0,
        froude_krylov: seaload::timedomain::FroudeKrylov::Nonlinear,
    };
    let t = Instant::now();
    let cases: Vec<_> = (0..100)
        .map(|i| {
            event_load_case(&ctx, &series, i, i as u32 + 1, &format!("event {i}"))
                .expect("event case")
                .0
        })
        .collect();
    let build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let fractions: Vec<f64> = (0..=20).map(|i| f64::from(i) / 20.0).collect();
    let x = stations_at(&hull, &fractions).expect("stations");
    for c in &cases {
        sectional_loads(model, mass, c, &x, [props.cg_model.y, props.cg_model.z])
            .expect("sections");
    }
    let sections = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join("events.bdf")).unwrap());
    let opts = BdfDeckOptions {
        bulk: BulkData::Include("frigate.bdf"),
        inertia_relief: false,
        title: "bench events",
        carry_moments: true,
    };
    write_bdf_deck(model, &cases, Some(support), &opts, &mut f).unwrap();
    drop(f);
    let bdf = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join("events.inp")).unwrap());
    let opts = InpDeckOptions {
        model: InpModelData::Include("frigate.inp"),
        carry_moments: true,
    };
    write_inp_deck(model, &cases, support, &opts, &mut f).unwrap();
    drop(f);
    let inp = t.elapsed().as_secs_f64();
    let size = |n: &str| std::fs::metadata(dir.join(n)).map_or(0, |m| m.len()) as f64 / 1e6;
    println!(
        "events: hull {} faces, {gauss} Gauss points, {} nodal loads per case; hull + balance {setup:.2} s",
        hull.faces.len(),
        cases[0].nodal.len()
    );
    println!("build 100 event cases {build:8.2} s");
    println!("sections (21 stations) {sections:7.2} s");
    println!(
        "write BDF (100 events) {bdf:7.2} s  {:.0} MB",
        size("events.bdf")
    );
    println!(
        "write INP (100 events) {inp:7.2} s  {:.0} MB",
        size("events.inp")
    );
}
