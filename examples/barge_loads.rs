//! The barge fixture through the library, from the configuration to the checked load
//! decks, with the files kept in memory: what a pre-processor plugin or a campaign
//! driver does with `seaload::pipeline`.
//!
//! ```text
//! cargo run --release --example barge_loads
//! ```

use seaload::pipeline::{
    ConfigSource, Job, MemorySink, Pipeline, Progress, Reporter, RunConfig, RunContext, Stage,
    Warning,
};

/// A small case: few panels and frequencies, 20 s of simulation.
const CONFIG: &str = r#"[model]
fixture = "barge"

[hydro]
omega = { min = 0.2, max = 1.8, count = 8 }
panels = 300

[sea]
hs = 6.0
tp = 10.0
components = 40

[simulation]
duration = 20.0
dt = 0.1
"#;

/// Prints a line per stage (the library itself never prints).
struct Lines;

impl Reporter for Lines {
    fn stage_started(&mut self, stage: Stage, index: usize, total: usize, what: &str) {
        println!("[{index}/{total}] {stage}: {what}");
    }
    fn progress(&mut self, _stage: Stage, _progress: &Progress) {}
    fn stage_finished(&mut self, _stage: Stage, line: &str, seconds: f64) {
        println!("      {line} ({seconds:.1} s)");
    }
    fn warning(&mut self, w: &Warning) {
        println!("      warning: {}", w.line());
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let source = ConfigSource {
        name: "barge (built into the example)".into(),
        text: CONFIG.into(),
        base: ".".into(),
    };
    let config = RunConfig::parse(CONFIG, &source.name)?;
    let job = Job::new(config, &source, RunContext::default())?;
    // no cache: the example solves every time
    let mut pipeline = Pipeline::new(MemorySink::default()).with_cache(seaload::pipeline::NoCache);
    let outcome = pipeline.run(&job, Stage::Check, &mut Lines)?;

    let balance = outcome.balance.as_ref().expect("balanced");
    println!(
        "waterline {:.3} m above the keel at the CG, GM_T {:.2} m",
        balance.z_waterline_at_cg, balance.gm_t
    );
    let hydro = outcome.hydro.as_ref().expect("solved");
    println!(
        "BEM: {} panels, {} frequencies",
        hydro.results.panels,
        hydro.results.omega.len()
    );
    for e in &outcome.events.as_ref().expect("events").cases {
        println!(
            "case {}: {}, midship VBM {:.3e} N·m",
            e.case.id, e.case.name, e.sections[9].vertical_bending_nm
        );
    }
    let check = outcome.check.as_ref().expect("checked");
    for c in &check.cases {
        println!(
            "{} case {}: imbalance {:.1e}, largest reaction ratio {:.1e}",
            c.deck, c.id, c.imbalance, c.max_reaction_ratio
        );
    }
    let files = &pipeline.sink().files;
    println!(
        "{} files in memory ({} bytes of loads.bdf); check {}",
        files.len(),
        files.get("loads.bdf").map_or(0, Vec::len),
        if check.pass { "passed" } else { "FAILED" }
    );
    if !check.pass {
        std::process::exit(1);
    }
    Ok(())
}
