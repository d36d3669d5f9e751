//! Runs the two real FEM solvers, MYSTRAN and CalculiX, under a gravity load with a
//! statically determinate 3-2-1 support, and returns the total support reaction.
//!
//! The reaction of a statically determinate support balances the applied load exactly,
//! whatever the stiffness of the structure, so `reaction = −m·g` checks the mass a solver
//! sees in a deck against the mass seaload computes. What job decks are written, and why,
//! is in `formats/solvers.md`.
//!
//! Solvers are found by environment variable first (`SEALOAD_MYSTRAN`, `SEALOAD_CCX`),
//! then on `PATH` (`mystran`, `ccx`); see [`solver_or_skip`] for what a test does when one
//! is missing.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One supported node and the translations fixed there.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    /// Node (grid) id.
    pub node: u32,
    /// Position in the deck's units and basic frame (only CalculiX's job uses it, to place
    /// the ground node).
    pub position: [f64; 3],
    /// Fixed translations, 1 = x, 2 = y, 3 = z of the basic frame, ascending.
    pub components: Vec<u8>,
}

/// Picks a statically determinate 3-2-1 support among `nodes` (id, position): three
/// well separated, non-collinear nodes A, B, C. A is the node farthest from the centroid,
/// B the node farthest from A, C the node farthest from the line AB. A is fixed in x, y
/// and z; B in the two axes other than the one along which AB has its largest component;
/// C in the axis along which the normal AB × AC has its largest component. That removes
/// the six rigid-body motions and nothing more; rotations are left free.
///
/// Nodes are taken in id order, so the choice does not depend on the input order. Fails
/// when there are fewer than three distinct nodes or they all lie on one line.
pub fn choose_321(nodes: &[(u32, [f64; 3])]) -> Result<Vec<Fix>, String> {
    let mut sorted: Vec<(u32, [f64; 3])> = nodes.to_vec();
    sorted.sort_by_key(|n| n.0);
    sorted.dedup_by_key(|n| n.0);
    if sorted.len() < 3 {
        return Err(format!(
            "a 3-2-1 support needs three nodes, the model has {}",
            sorted.len()
        ));
    }
    let count = sorted.len() as f64;
    let mut centroid = [0.0; 3];
    for (_, p) in &sorted {
        for i in 0..3 {
            centroid[i] += p[i] / count;
        }
    }
    let farthest = |score: &dyn Fn(&[f64; 3]) -> f64| -> (u32, [f64; 3], f64) {
        let mut best = (sorted[0].0, sorted[0].1, f64::NEG_INFINITY);
        for &(id, p) in &sorted {
            let s = score(&p);
            if s > best.2 {
                best = (id, p, s);
            }
        }
        best
    };
    let (a_id, a, _) = farthest(&|p| norm(sub(*p, centroid)));
    let (b_id, b, ab_len) = farthest(&|p| norm(sub(*p, a)));
    let ab = sub(b, a);
    let (c_id, c, area) = farthest(&|p| norm(cross(ab, sub(*p, a))));
    if ab_len == 0.0 || area <= 1e-9 * ab_len * ab_len {
        return Err(
            "the nodes lie on one line: no 3-2-1 support removes the rotation about it".into(),
        );
    }
    let normal = cross(ab, sub(c, a));
    let along_ab = largest_axis(ab);
    let b_components: Vec<u8> = (0..3u8).filter(|&i| i != along_ab).map(|i| i + 1).collect();
    Ok(vec![
        Fix {
            node: a_id,
            position: a,
            components: vec![1, 2, 3],
        },
        Fix {
            node: b_id,
            position: b,
            components: b_components,
        },
        Fix {
            node: c_id,
            position: c,
            components: vec![largest_axis(normal) + 1],
        },
    ])
}

/// Node ids and positions (basic frame, m) of a Nastran deck read by seaload, keeping only
/// grids whose displacement system is the basic one: MYSTRAN applies SPC components and
/// prints SPC forces in a grid's CD system, so only those grids are fit to be supported.
pub fn bdf_nodes(path: &Path) -> Result<Vec<(u32, [f64; 3])>, String> {
    let model = seaload::bdf::read_bdf(path, &seaload::bdf::ReadOptions::default())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(model
        .nodes
        .iter()
        .filter(|n| n.cd == 0)
        .map(|n| {
            let p = n.position_model;
            (n.id, [p.x, p.y, p.z])
        })
        .collect())
}

/// A solver the harness can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// MYSTRAN (Nastran bulk data, SOL 101).
    Mystran,
    /// CalculiX `ccx` (Abaqus-style input).
    Ccx,
}

impl Solver {
    /// Environment variable naming the solver's executable.
    pub fn env_var(self) -> &'static str {
        match self {
            Solver::Mystran => "SEALOAD_MYSTRAN",
            Solver::Ccx => "SEALOAD_CCX",
        }
    }

    /// Program name looked up on `PATH`.
    pub fn program(self) -> &'static str {
        match self {
            Solver::Mystran => "mystran",
            Solver::Ccx => "ccx",
        }
    }
}

/// The solver's executable: `$SEALOAD_MYSTRAN` / `$SEALOAD_CCX` when set, otherwise
/// `mystran` / `ccx` on `PATH`. The error says why it was not found.
pub fn locate(solver: Solver) -> Result<PathBuf, String> {
    let var = solver.env_var();
    if let Some(value) = std::env::var_os(var) {
        let path = PathBuf::from(&value);
        return if is_executable(&path) {
            Ok(path)
        } else {
            Err(format!(
                "{var}={} is not an executable file",
                path.display()
            ))
        };
    }
    let program = solver.program();
    if let Some(paths) = std::env::var_os("PATH") {
        for dir in std::env::split_paths(&paths) {
            let candidate = dir.join(program);
            if is_executable(&candidate) {
                return Ok(candidate);
            }
        }
    }
    Err(format!("{var} is not set and `{program}` is not on PATH"))
}

/// The solver for test `test`, or `None` when it is missing and the test should return
/// without running. In CI (`CI` set) a missing solver panics instead, so that the test
/// fails rather than passing without having run; elsewhere one line saying that the test
/// was not run, and why, goes to standard error (shown with `--nocapture`).
pub fn solver_or_skip(solver: Solver, test: &str) -> Option<PathBuf> {
    match locate(solver) {
        Ok(path) => Some(path),
        Err(why) if std::env::var_os("CI").is_some() => {
            panic!("{test}: CI is set, so the solver must be present, but {why}")
        }
        Err(why) => {
            eprintln!(
                "{test}: not run: {why} (set {} to the solver's executable)",
                solver.env_var()
            );
            None
        }
    }
}

/// A fresh, empty working directory `target/solver-runs/<name>` (what an earlier run left
/// there is removed).
pub fn run_dir(name: &str) -> PathBuf {
    // CARGO_TARGET_TMPDIR is <target>/tmp for integration tests
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR has a parent")
        .to_path_buf();
    let dir = target.join("solver-runs").join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    }
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

// ---------------------------------------------------------------------------------------
// MYSTRAN

/// Set id of the harness's GRAV and SPC1 cards (`LOAD = 1`, `SPC = 1`).
const MYSTRAN_SID: &str = "1";

/// Cards whose second field is a load or constraint set id that would collide with the
/// harness's set 1.
const MYSTRAN_SET_CARDS: &[&str] = &[
    "GRAV", "LOAD", "FORCE", "FORCE1", "FORCE2", "MOMENT", "MOMENT1", "MOMENT2", "PLOAD", "PLOAD1",
    "PLOAD2", "PLOAD4", "RFORCE", "ACCEL", "ACCEL1", "SPC", "SPC1", "SPCADD", "SPCD",
];

/// Total SPC force (deck force units, basic frame) of MYSTRAN SOL 101 on the bulk data of
/// the Nastran deck `bulk` under the acceleration `g` (deck length/time² units, basic
/// frame; for gravity pointing down `[0, 0, -9.81]`), supported as `support` says.
///
/// The job deck `job.bdf` is written into `workdir` (see `formats/solvers.md`): case
/// control with `SPC = 1`, `LOAD = 1`, `SPCFORCES = ALL` (and the input's `NSM = n`),
/// the input's bulk data with its INCLUDE files inlined, GRAV and SPC1 cards. Fails when
/// MYSTRAN reports an error (it exits 0 after fatal errors), when the printed totals do
/// not match the sum of the printed SPC forces, or when AUTOSPC took a force (the deck then
/// has an unsupported, singular translation and the SPC total misses that force).
pub fn mystran_gravity(
    exe: &Path,
    bulk: &Path,
    support: &[Fix],
    g: [f64; 3],
    workdir: &Path,
) -> Result<[f64; 3], String> {
    let deck = read_nastran(bulk)?;
    let (magnitude, direction) = magnitude_direction(g)?;

    let mut job = String::new();
    job.push_str("SOL 101\nCEND\nTITLE = seaload solver harness: gravity on a 3-2-1 support\n");
    if let Some(nsm) = &deck.nsm {
        let _ = writeln!(job, "{nsm}");
    }
    let _ = writeln!(
        job,
        "SUBCASE 1\n  SPC = {MYSTRAN_SID}\n  LOAD = {MYSTRAN_SID}\n  SPCFORCES = ALL\nBEGIN BULK"
    );
    for line in &deck.bulk {
        job.push_str(line);
        job.push('\n');
    }
    // large field keeps ten significant digits; the continuation follows its parent
    // directly, as MYSTRAN requires
    let _ = writeln!(
        job,
        "{:<8}{:<16}{:<16}{:<16}{:<16}\n{:<8}{:<16}{:<16}",
        "GRAV*",
        MYSTRAN_SID,
        "0",
        nastran_real16(magnitude),
        nastran_real16(direction[0]),
        "*",
        nastran_real16(direction[1]),
        nastran_real16(direction[2]),
    );
    for fix in support {
        let components: String = fix.components.iter().map(|c| c.to_string()).collect();
        let _ = writeln!(
            job,
            "{:<8}{:<8}{:<8}{:<8}",
            "SPC1", MYSTRAN_SID, components, fix.node
        );
    }
    job.push_str("ENDDATA\n");

    std::fs::write(workdir.join("job.bdf"), &job)
        .map_err(|e| format!("{}: {e}", workdir.display()))?;
    let out = Command::new(exe)
        .arg("job.bdf")
        .current_dir(workdir)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let _ = std::fs::write(
        workdir.join("mystran.log"),
        [out.stdout.as_slice(), out.stderr.as_slice()].concat(),
    );
    let f06_path = workdir.join("job.F06");
    let f06 = std::fs::read_to_string(&f06_path).map_err(|e| {
        format!(
            "MYSTRAN wrote no F06 ({}: {e}); output:\n{stdout}",
            f06_path.display()
        )
    })?;
    parse_mystran_f06(&f06, &stdout, out.status.success()).map_err(|e| {
        format!(
            "MYSTRAN on {} (job in {}): {e}",
            bulk.display(),
            workdir.display()
        )
    })
}

/// The total SPC force of a MYSTRAN F06, after checking that the run went through.
fn parse_mystran_f06(f06: &str, stdout: &str, exit_ok: bool) -> Result<[f64; 3], String> {
    let errors: Vec<&str> = f06
        .lines()
        .filter(|l| {
            let t = l.trim_start();
            t.starts_with("*ERROR") || t.contains("FATAL")
        })
        .collect();
    if !errors.is_empty() || stdout.contains("FATAL") {
        let shown: Vec<&str> = errors.iter().take(10).copied().collect();
        return Err(format!(
            "fatal errors ({} in the F06):\n{}{}",
            errors.len(),
            shown.join("\n"),
            stdout
                .lines()
                .filter(|l| l.contains("FATAL"))
                .map(|l| format!("\n{}", l.trim()))
                .collect::<String>()
        ));
    }
    if !exit_ok {
        return Err("MYSTRAN exited with an error status".into());
    }
    if !f06.contains("MYSTRAN END") {
        return Err("the F06 does not end with MYSTRAN END: the run stopped early".into());
    }

    let numbers = |rest: &str| -> Result<Vec<f64>, String> {
        rest.split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .map_err(|_| format!("cannot read {t:?} as a number"))
            })
            .collect()
    };
    let mut totals = Vec::new();
    let mut autospc = Vec::new();
    for line in f06.lines() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix("SPC FORCE TOTALS:") {
            totals.push(numbers(rest)?);
        } else if let Some(rest) = t.strip_prefix("AUTOSPC FORCE TOTALS:") {
            autospc.push(numbers(rest)?);
        }
    }
    let total = match totals.as_slice() {
        [one] if one.len() == 6 => [one[0], one[1], one[2]],
        [] => return Err("no SPC FORCE TOTALS line in the F06".into()),
        _ => {
            return Err(format!(
                "{} SPC FORCE TOTALS lines in the F06, expected one",
                totals.len()
            ));
        }
    };

    // the table: rows "grid coord T1 T2 T3 R1 R2 R3" between the header and the dashes
    let mut sum = [0.0; 3];
    let mut largest: f64 = 0.0;
    let mut rows = 0usize;
    let mut in_table = false;
    for line in f06.lines() {
        if line.contains("S P C   F O R C E S") {
            in_table = true;
            continue;
        }
        if !in_table {
            continue;
        }
        let t = line.trim_start();
        if t.starts_with("---") || t.starts_with("MAX*") {
            break;
        }
        let fields: Vec<&str> = t.split_whitespace().collect();
        if fields.len() == 8
            && let (Ok(grid), Ok(coord)) = (fields[0].parse::<u32>(), fields[1].parse::<u32>())
        {
            if coord != 0 {
                return Err(format!(
                    "grid {grid} prints its SPC forces in coordinate system {coord}: the total mixes frames"
                ));
            }
            let v = numbers(&fields[2..5].join(" "))?;
            for i in 0..3 {
                sum[i] += v[i];
                largest = largest.max(v[i].abs());
            }
            rows += 1;
        }
    }
    if rows == 0 {
        return Err("no rows in the SPC force table".into());
    }
    // each printed value carries 7 significant digits
    let slack = rows as f64 * 1e-6 * largest + 1e-300;
    for i in 0..3 {
        if (sum[i] - total[i]).abs() > slack {
            return Err(format!(
                "SPC FORCE TOTALS component {} is {:e}, the table sums to {:e}",
                i + 1,
                total[i],
                sum[i]
            ));
        }
    }

    if let [auto] = autospc.as_slice() {
        let scale = norm(total).max(f64::MIN_POSITIVE);
        if auto.len() >= 3 && auto[..3].iter().any(|a| a.abs() > 1e-9 * scale) {
            return Err(format!(
                "AUTOSPC took translational forces {:?} (singular translations in the deck): \
                 they are missing from the SPC total",
                &auto[..3]
            ));
        }
    }
    Ok(total)
}

/// A Nastran deck's parts the MYSTRAN job keeps.
struct NastranDeck {
    /// The `NSM = n` case-control line, if any.
    nsm: Option<String>,
    /// Bulk data lines without comments, blank lines or ENDDATA, INCLUDEs inlined.
    bulk: Vec<String>,
}

/// Reads the bulk data of `path`: everything between BEGIN BULK (or the start, when there
/// is none) and ENDDATA, with INCLUDE files inlined (resolved against the including file's
/// directory, as seaload's reader does; MYSTRAN itself resolves them against its working
/// directory), comment and blank lines left out.
fn read_nastran(path: &Path) -> Result<NastranDeck, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let lines: Vec<&str> = text.lines().collect();
    let begin = lines.iter().position(|l| {
        let u = l.trim().to_ascii_uppercase();
        u.starts_with("BEGIN") && u.contains("BULK")
    });
    let mut nsm = None;
    if let Some(b) = begin {
        for l in &lines[..b] {
            let compact: String = l
                .split('$')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .collect();
            let compact = compact.to_ascii_uppercase();
            if let Some(set) = compact.strip_prefix("NSM=") {
                nsm = Some(format!("NSM = {set}"));
            }
        }
    }
    let start = begin.map_or(0, |b| b + 1);
    let mut bulk = Vec::new();
    let dir = path.parent().unwrap_or(Path::new("."));
    append_bulk(&lines[start..], dir, path, 0, &mut bulk)?;
    for line in &bulk {
        check_set_collision(line)?;
    }
    Ok(NastranDeck { nsm, bulk })
}

fn append_bulk(
    lines: &[&str],
    dir: &Path,
    file: &Path,
    depth: usize,
    out: &mut Vec<String>,
) -> Result<(), String> {
    if depth > 32 {
        return Err(format!(
            "{}: INCLUDE nested more than 32 deep",
            file.display()
        ));
    }
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim_end();
        i += 1;
        let upper = line.to_ascii_uppercase();
        if line.trim().is_empty() || line.starts_with('$') {
            continue;
        }
        if upper.trim_start().starts_with("ENDDATA") {
            break;
        }
        if upper.starts_with("INCLUDE") {
            // INCLUDE 'path', the quoted path possibly continued on following lines
            let mut spec = line["INCLUDE".len()..].trim().to_string();
            while spec.matches('\'').count() == 1 && i < lines.len() {
                spec.push_str(lines[i].trim());
                i += 1;
            }
            let name = spec.trim().trim_matches('\'').trim();
            if name.is_empty() {
                return Err(format!("{}: INCLUDE without a file name", file.display()));
            }
            let target = dir.join(name);
            let text = std::fs::read_to_string(&target)
                .map_err(|e| format!("{}: INCLUDE {}: {e}", file.display(), target.display()))?;
            let inner: Vec<&str> = text.lines().collect();
            let inner_dir = target.parent().unwrap_or(Path::new(".")).to_path_buf();
            append_bulk(&inner, &inner_dir, &target, depth + 1, out)?;
            continue;
        }
        out.push(line.to_string());
    }
    Ok(())
}

/// Refuses a bulk line that defines a load or constraint set with the harness's id.
fn check_set_collision(line: &str) -> Result<(), String> {
    let free = line.as_bytes()[..line.len().min(10)].contains(&b',');
    let (name, sid) = if free {
        let mut fields = line.split(',');
        let name = fields.next().unwrap_or("").trim().to_string();
        (name, fields.next().unwrap_or("").trim().to_string())
    } else {
        let name = field(line, 0, 8).trim().to_string();
        let width = if name.ends_with('*') { 16 } else { 8 };
        (name, field(line, 8, 8 + width).trim().to_string())
    };
    let name = name.trim_end_matches('*').to_ascii_uppercase();
    if MYSTRAN_SET_CARDS.contains(&name.as_str()) && sid == MYSTRAN_SID {
        return Err(format!(
            "the deck has its own {name} with set id {MYSTRAN_SID}, which the harness uses: {line:?}"
        ));
    }
    Ok(())
}

fn field(line: &str, from: usize, to: usize) -> &str {
    let end = to.min(line.len());
    if from >= end || !line.is_char_boundary(from) || !line.is_char_boundary(end) {
        return "";
    }
    &line[from..end]
}

/// A real in at most 16 characters, ten significant digits, Nastran exponent form.
fn nastran_real16(v: f64) -> String {
    if v == 0.0 {
        return "0.".into();
    }
    format!("{v:.9E}")
}

// ---------------------------------------------------------------------------------------
// CalculiX

/// Names of the sets the harness adds to a CalculiX job.
const CCX_GROUND: &str = "HARNESS_GROUND";
const CCX_GRAVITY: &str = "HARNESS_GRAVITY";

/// Total reaction force (deck force units, global frame) of CalculiX on the model data of
/// the input deck `inp` under the acceleration `g` (deck units, global frame), supported as
/// `support` says.
///
/// CalculiX's RF at a constrained node includes the load applied at that node, so the
/// structure is not constrained directly: each fixed component of a support node is tied
/// by a SPRING2 element (that one degree of freedom to the same one of a new ground node
/// at the same place) to a fully fixed ground node that carries no load, and the reaction
/// is the RF total of the ground nodes. Gravity goes on an element set of the model's own
/// elements (ccx 2.20 defines no EALL). See `formats/solvers.md`.
///
/// The model data is every line of `inp` (INCLUDEs inlined, resolved against the including
/// file's directory) up to its first `*STEP`. A model with its own `*BOUNDARY` or
/// `*TRANSFORM` is refused: its reactions would be missed, or the springs' degrees of
/// freedom would not be global.
pub fn ccx_gravity(
    exe: &Path,
    inp: &Path,
    support: &[Fix],
    g: [f64; 3],
    workdir: &Path,
) -> Result<[f64; 3], String> {
    let model = read_inp_model(inp)?;
    if model.element_ids.is_empty() {
        return Err(format!("{}: no elements", inp.display()));
    }
    let (magnitude, direction) = magnitude_direction(g)?;
    // the springs' stiffness only affects conditioning (the support is determinate):
    // about the model's Young's modulus times its size
    let extent = model.extent().max(f64::MIN_POSITIVE);
    let stiffness = if model.max_modulus > 0.0 {
        model.max_modulus * extent
    } else {
        1e9
    };

    let mut job = String::from("** seaload solver harness: gravity on a 3-2-1 support\n");
    for line in &model.lines {
        job.push_str(line);
        job.push('\n');
    }
    job.push_str("** ---- harness: ground nodes, support springs, gravity\n");
    let _ = writeln!(job, "*NODE, NSET={CCX_GROUND}");
    let mut ground = Vec::new();
    let mut next_node = model.max_node + 1;
    for fix in support {
        for &c in &fix.components {
            let p = fix.position;
            let _ = writeln!(
                job,
                "{next_node}, {}, {}, {}",
                ccx_real(p[0]),
                ccx_real(p[1]),
                ccx_real(p[2])
            );
            ground.push((fix.node, c, next_node));
            next_node += 1;
        }
    }
    let mut next_element = model.max_element + 1;
    for component in 1..=3u8 {
        let springs: Vec<_> = ground.iter().filter(|g| g.1 == component).collect();
        if springs.is_empty() {
            continue;
        }
        let _ = writeln!(
            job,
            "*ELEMENT, TYPE=SPRING2, ELSET=HARNESS_SPRING{component}"
        );
        for (node, _, ground_node) in springs {
            let _ = writeln!(job, "{next_element}, {node}, {ground_node}");
            next_element += 1;
        }
        let _ = writeln!(
            job,
            "*SPRING, ELSET=HARNESS_SPRING{component}\n{component}, {component}\n{}",
            ccx_real(stiffness)
        );
    }
    let _ = writeln!(job, "*BOUNDARY\n{CCX_GROUND}, 1, 3");
    let _ = writeln!(job, "*ELSET, ELSET={CCX_GRAVITY}");
    for chunk in model.element_ids.chunks(16) {
        let ids: Vec<String> = chunk.iter().map(u32::to_string).collect();
        let _ = writeln!(job, "{}", ids.join(", "));
    }
    let _ = writeln!(
        job,
        "*STEP\n*STATIC\n*DLOAD\n{CCX_GRAVITY}, GRAV, {}, {}, {}, {}\n\
         *NODE PRINT, NSET={CCX_GROUND}, TOTALS=YES\nRF\n\
         *EL PRINT, ELSET={CCX_GRAVITY}, TOTALS=ONLY\nEMAS\n*END STEP",
        ccx_real(magnitude),
        ccx_real(direction[0]),
        ccx_real(direction[1]),
        ccx_real(direction[2]),
    );

    std::fs::write(workdir.join("job.inp"), &job)
        .map_err(|e| format!("{}: {e}", workdir.display()))?;
    let (out, log) = run_ccx(exe, workdir)?;
    let context = || {
        format!(
            "CalculiX on {} (job in {})",
            inp.display(),
            workdir.display()
        )
    };
    let errors: Vec<&str> = log.lines().filter(|l| l.contains("*ERROR")).collect();
    if !out.status.success() || !errors.is_empty() {
        let tail: Vec<&str> = log
            .lines()
            .rev()
            .take(8)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        return Err(format!(
            "{}: exit status {:?}\n{}\n...\n{}",
            context(),
            out.status.code(),
            errors.join("\n"),
            tail.join("\n")
        ));
    }
    let dat = std::fs::read_to_string(workdir.join("job.dat"))
        .map_err(|e| format!("{}: no job.dat: {e}", context()))?;
    parse_ccx_totals(&dat, CCX_GROUND).map_err(|e| format!("{}: {e}\n{log}", context()))
}

/// The mass CalculiX gives the model's elements in the last [`ccx_gravity`] run in
/// `workdir` (kg in the deck's units): the `EMAS` total of the gravity element set, which
/// holds CalculiX's own mass of the shells, beams and solids (it leaves out MASS elements).
/// This is CalculiX's mass after its expansion of shells and beams into solids, so on
/// curved shells it differs from the mid-surface area times the thickness.
pub fn ccx_element_mass(workdir: &Path) -> Result<f64, String> {
    let dat = std::fs::read_to_string(workdir.join("job.dat"))
        .map_err(|e| format!("{}: no job.dat: {e}", workdir.display()))?;
    let header = format!("total mass for set {CCX_GRAVITY} and time");
    let mut lines = dat.lines();
    while let Some(line) = lines.next() {
        if line.trim_start().starts_with(&header) {
            let value = lines
                .by_ref()
                .find(|l| !l.trim().is_empty())
                .ok_or("nothing after the total mass header")?;
            return value
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("cannot read {value:?} as a mass"));
        }
    }
    Err(format!("{}/job.dat has no {header:?}", workdir.display()))
}

/// CalculiX's mass of the elements of `inp` (MASS elements aside), without a static
/// solution: the model data, an element set of its elements and a one-mode `*FREQUENCY`
/// step that prints `EMAS`, for models that no 3-2-1 support holds (several parts) or
/// that have their own `*TRANSFORM`s. Kilograms in the deck's units, to CalculiX's seven
/// printed digits.
pub fn ccx_mass_only(exe: &Path, inp: &Path, workdir: &Path) -> Result<f64, String> {
    let model = scan_inp_model(inp, false)?;
    let mut job = String::from("** seaload solver harness: element mass\n");
    for line in &model.lines {
        job.push_str(line);
        job.push('\n');
    }
    let _ = writeln!(job, "*ELSET, ELSET={CCX_GRAVITY}");
    for chunk in model.element_ids.chunks(16) {
        let ids: Vec<String> = chunk.iter().map(u32::to_string).collect();
        let _ = writeln!(job, "{}", ids.join(", "));
    }
    let _ = writeln!(
        job,
        "*STEP\n*FREQUENCY\n1\n*EL PRINT, ELSET={CCX_GRAVITY}, TOTALS=ONLY\nEMAS\n*END STEP"
    );
    std::fs::write(workdir.join("job.inp"), &job)
        .map_err(|e| format!("{}: {e}", workdir.display()))?;
    let (out, log) = run_ccx(exe, workdir)?;
    let errors: Vec<&str> = log.lines().filter(|l| l.contains("*ERROR")).collect();
    if !out.status.success() || !errors.is_empty() {
        return Err(format!(
            "CalculiX on {} (job in {}): exit status {:?}\n{}",
            inp.display(),
            workdir.display(),
            out.status.code(),
            errors.join("\n")
        ));
    }
    ccx_element_mass(workdir)
}

/// The `total force` line of `*NODE PRINT, TOTALS=YES` for node set `set` in a job.dat.
fn parse_ccx_totals(dat: &str, set: &str) -> Result<[f64; 3], String> {
    let header = format!("total force (fx,fy,fz) for set {set} and time");
    let mut lines = dat.lines();
    let mut found = Vec::new();
    while let Some(line) = lines.next() {
        if line.trim_start().starts_with(&header) {
            let values = lines
                .by_ref()
                .find(|l| !l.trim().is_empty())
                .ok_or("nothing after the total force header")?;
            let v: Vec<f64> = values
                .split_whitespace()
                .map(|t| {
                    t.parse::<f64>()
                        .map_err(|_| format!("cannot read {t:?} as a number"))
                })
                .collect::<Result<_, _>>()?;
            if v.len() != 3 {
                return Err(format!(
                    "total force line {values:?} has {} numbers",
                    v.len()
                ));
            }
            found.push([v[0], v[1], v[2]]);
        }
    }
    match found.as_slice() {
        [one] => Ok(*one),
        [] => Err(format!("no total force for set {set} in job.dat")),
        _ => Err(format!(
            "{} total force blocks for set {set}, expected one",
            found.len()
        )),
    }
}

/// What the CalculiX job needs from a model deck.
#[derive(Debug, Default)]
pub struct InpModel {
    /// Model-data lines (INCLUDEs inlined, up to the first `*STEP`).
    pub lines: Vec<String>,
    /// Nodes (id, position as written).
    pub nodes: Vec<(u32, [f64; 3])>,
    /// Ids of all elements, in deck order.
    pub element_ids: Vec<u32>,
    /// Largest node id.
    pub max_node: u32,
    /// Largest element id.
    pub max_element: u32,
    /// Largest first value of an `*ELASTIC` data line (Young's modulus, deck units).
    pub max_modulus: f64,
}

impl InpModel {
    /// Diagonal of the nodes' bounding box (deck length units).
    fn extent(&self) -> f64 {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (_, p) in &self.nodes {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        if self.nodes.is_empty() {
            0.0
        } else {
            norm(sub(hi, lo))
        }
    }
}

/// Node ids and positions (deck units) of an INP deck, for [`choose_321`]: the `*NODE`
/// blocks of the model data (a minimal scanner, not seaload's reader).
pub fn inp_nodes(path: &Path) -> Result<Vec<(u32, [f64; 3])>, String> {
    Ok(read_inp_model(path)?.nodes)
}

/// Scans the model data of an INP deck: the keyword lines and the data of `*NODE`,
/// `*ELEMENT` and `*ELASTIC`. Refuses `*BOUNDARY` and `*TRANSFORM` in the model data.
pub fn read_inp_model(path: &Path) -> Result<InpModel, String> {
    scan_inp_model(path, true)
}

/// As [`read_inp_model`], with the model's own `*BOUNDARY` and `*TRANSFORM` allowed
/// (`strict` false): for runs that do not sum reactions.
fn scan_inp_model(path: &Path, strict: bool) -> Result<InpModel, String> {
    let mut model = InpModel::default();
    let mut lines = Vec::new();
    inp_lines(path, 0, &mut lines)?;
    #[derive(PartialEq)]
    enum Block {
        Node,
        Element,
        Elastic,
        Other,
    }
    let mut block = Block::Other;
    let mut continued = false;
    for (file, number, line) in lines {
        let t = line.trim();
        if t.starts_with("**") || t.is_empty() {
            model.lines.push(line);
            continue;
        }
        if let Some(keyword_line) = t.strip_prefix('*') {
            let keyword = keyword_line
                .split(',')
                .next()
                .unwrap_or("")
                .trim()
                .to_ascii_uppercase();
            if keyword == "STEP" {
                break;
            }
            if strict && (keyword == "BOUNDARY" || keyword == "TRANSFORM") {
                return Err(format!(
                    "{}:{number}: the model has its own *{keyword}, which the harness cannot account for",
                    file.display()
                ));
            }
            block = match keyword.as_str() {
                "NODE" => Block::Node,
                "ELEMENT" => Block::Element,
                "ELASTIC" => Block::Elastic,
                _ => Block::Other,
            };
            continued = false;
            model.lines.push(line);
            continue;
        }
        let where_ = || format!("{}:{number}", file.display());
        let fields: Vec<&str> = t.split(',').map(str::trim).collect();
        match block {
            Block::Node => {
                let id: u32 = fields[0]
                    .parse()
                    .map_err(|_| format!("{}: bad node id {:?}", where_(), fields[0]))?;
                let mut p = [0.0; 3];
                for (i, coordinate) in p.iter_mut().enumerate() {
                    if let Some(f) = fields.get(i + 1).filter(|f| !f.is_empty()) {
                        *coordinate = parse_fortran_real(f)
                            .ok_or_else(|| format!("{}: bad coordinate {f:?}", where_()))?;
                    }
                }
                model.max_node = model.max_node.max(id);
                model.nodes.push((id, p));
            }
            Block::Element => {
                if !continued {
                    let id: u32 = fields[0]
                        .parse()
                        .map_err(|_| format!("{}: bad element id {:?}", where_(), fields[0]))?;
                    model.max_element = model.max_element.max(id);
                    model.element_ids.push(id);
                }
                continued = t.ends_with(',');
            }
            Block::Elastic => {
                if let Some(e) = parse_fortran_real(fields[0]) {
                    model.max_modulus = model.max_modulus.max(e.abs());
                }
                block = Block::Other;
            }
            Block::Other => {}
        }
        model.lines.push(line);
    }
    Ok(model)
}

/// The lines of an INP file with `*INCLUDE, INPUT=` inlined, each with its file and line.
fn inp_lines(
    path: &Path,
    depth: usize,
    out: &mut Vec<(PathBuf, usize, String)>,
) -> Result<(), String> {
    if depth > 32 {
        return Err(format!(
            "{}: *INCLUDE nested more than 32 deep",
            path.display()
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        let upper = t.to_ascii_uppercase();
        if upper.starts_with("*INCLUDE") {
            let input = t
                .split(',')
                .skip(1)
                .find_map(|p| {
                    let (k, v) = p.split_once('=')?;
                    k.trim()
                        .eq_ignore_ascii_case("INPUT")
                        .then(|| v.trim().trim_matches('"').to_string())
                })
                .ok_or_else(|| format!("{}:{}: *INCLUDE without INPUT=", path.display(), i + 1))?;
            inp_lines(&dir.join(input), depth + 1, out)?;
        } else {
            out.push((path.to_path_buf(), i + 1, line.trim_end().to_string()));
        }
    }
    Ok(())
}

/// A real as Fortran reads it (`1.5`, `2.1e11`, `2.1d11`, `.5`).
fn parse_fortran_real(s: &str) -> Option<f64> {
    s.replace(['d', 'D'], "e").parse().ok()
}

/// A real in at most 20 characters (ccx reads real fields as 20 characters), 14
/// significant digits.
fn ccx_real(v: f64) -> String {
    format!("{v:.13e}")
}

// ---------------------------------------------------------------------------------------
// small vector helpers

fn magnitude_direction(g: [f64; 3]) -> Result<(f64, [f64; 3]), String> {
    let m = norm(g);
    if !(m > 0.0 && m.is_finite()) {
        return Err(format!("the acceleration {g:?} has no direction"));
    }
    Ok((m, [g[0] / m, g[1] / m, g[2] / m]))
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Index (0, 1, 2) of the component with the largest magnitude (the first on a tie).
fn largest_axis(a: [f64; 3]) -> u8 {
    let mut best = 0;
    for i in 1..3 {
        if a[i].abs() > a[best].abs() {
            best = i;
        }
    }
    best as u8
}

fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

// ---------------------------------------------------------------------------------------
// Load decks written by seaload::loads (tests/loads.rs)

/// SPC force rows of one MYSTRAN subcase: (grid, coordinate system, T1, T2, T3).
pub type SpcRows = Vec<(u32, u32, [f64; 3])>;

/// RF rows of one CalculiX step: (node, fx, fy, fz).
pub type RfRows = Vec<(u32, [f64; 3])>;

/// Runs MYSTRAN on `deck` (a file in `workdir`, run there so that relative INCLUDEs
/// resolve) and returns, per subcase in F06 order, the rows of the `S P C   F O R C E S`
/// table: (grid, coordinate system, T1, T2, T3). Fails on fatal errors (MYSTRAN exits 0
/// after them), on a run that did not reach `MYSTRAN END`, and on an AUTOSPC force total
/// above round-off (1e-9 of the largest SPC force: a load went into an AUTOSPC'd degree of
/// freedom).
pub fn mystran_spc_forces(exe: &Path, workdir: &Path, deck: &str) -> Result<Vec<SpcRows>, String> {
    let out = Command::new(exe)
        .arg(deck)
        .current_dir(workdir)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let _ = std::fs::write(workdir.join("mystran.log"), &out.stdout);
    let stem = deck.rsplit_once('.').map_or(deck, |x| x.0);
    let f06 = std::fs::read_to_string(workdir.join(format!("{stem}.F06"))).map_err(|e| {
        format!(
            "MYSTRAN wrote no F06 in {}: {e}\n{stdout}",
            workdir.display()
        )
    })?;
    let errors: Vec<&str> = f06
        .lines()
        .filter(|l| l.trim_start().starts_with("*ERROR"))
        .collect();
    if !errors.is_empty() || stdout.contains("FATAL") || !f06.contains("MYSTRAN END") {
        return Err(format!(
            "MYSTRAN failed in {}: {}\n{stdout}",
            workdir.display(),
            errors.join("\n")
        ));
    }
    let mut cases: Vec<SpcRows> = Vec::new();
    // AUTOSPC force totals with the number of subcases seen before them
    let mut autospc: Vec<(usize, Vec<f64>, String)> = Vec::new();
    let mut in_table = false;
    for line in f06.lines() {
        let t = line.trim_start();
        if t.starts_with("OUTPUT FOR SUBCASE") {
            cases.push(Vec::new());
            in_table = false;
            continue;
        }
        if line.contains("S P C   F O R C E S") {
            in_table = true;
            continue;
        }
        if let Some(rest) = t.strip_prefix("AUTOSPC FORCE TOTALS:") {
            let v: Vec<f64> = rest
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            autospc.push((cases.len(), v, rest.to_string()));
        }
        if !in_table {
            continue;
        }
        if t.starts_with("---") {
            in_table = false;
            continue;
        }
        let f: Vec<&str> = t.split_whitespace().collect();
        if f.len() == 8
            && let (Ok(g), Ok(c)) = (f[0].parse::<u32>(), f[1].parse::<u32>())
        {
            let v: Vec<f64> = f[2..5]
                .iter()
                .map(|x| x.parse::<f64>().map_err(|_| format!("bad number {x:?}")))
                .collect::<Result<_, _>>()?;
            if let Some(last) = cases.last_mut() {
                last.push((g, c, [v[0], v[1], v[2]]));
            }
        }
    }
    // an AUTOSPC'd degree of freedom may take round-off, not a load: at most 1e-9 of the
    // largest SPC force of the run (N, or N·m per metre of the largest force)
    let largest = cases
        .iter()
        .flatten()
        .flat_map(|(_, _, v)| v.iter().map(|x| x.abs()))
        .fold(0.0f64, f64::max);
    for (_, v, rest) in &autospc {
        if v.iter().any(|x| x.abs() > 1e-9 * largest.max(1.0)) {
            return Err(format!("AUTOSPC took a force or moment: {rest}"));
        }
    }
    Ok(cases)
}

/// Runs CalculiX on `job.inp` in `workdir`: its exit status and its output (stdout then
/// stderr), which is also kept as `ccx.log` there.
fn run_ccx(exe: &Path, workdir: &Path) -> Result<(std::process::Output, String), String> {
    let out = Command::new(exe)
        .args(["-i", "job"])
        .current_dir(workdir)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let log = String::from_utf8_lossy(&[out.stdout.as_slice(), out.stderr.as_slice()].concat())
        .into_owned();
    let _ = std::fs::write(workdir.join("ccx.log"), &log);
    Ok((out, log))
}

/// Runs CalculiX on `job.inp` in `workdir` and returns, per step, the `*NODE PRINT` RF
/// rows of node set `set`: (node, fx, fy, fz).
pub fn ccx_node_forces(exe: &Path, workdir: &Path, set: &str) -> Result<Vec<RfRows>, String> {
    let (out, log) = run_ccx(exe, workdir)?;
    if !out.status.success() || log.contains("*ERROR") {
        return Err(format!(
            "CalculiX failed in {} ({:?}):\n{log}",
            workdir.display(),
            out.status.code()
        ));
    }
    let dat = std::fs::read_to_string(workdir.join("job.dat"))
        .map_err(|e| format!("{}: no job.dat: {e}", workdir.display()))?;
    let header = format!("forces (fx,fy,fz) for set {set} and time");
    let mut steps: Vec<RfRows> = Vec::new();
    let mut in_block = false;
    for line in dat.lines() {
        let t = line.trim();
        if t.starts_with(&header) {
            steps.push(Vec::new());
            in_block = true;
            continue;
        }
        if t.starts_with("total force") {
            in_block = false;
            continue;
        }
        if !in_block || t.is_empty() {
            continue;
        }
        let f: Vec<&str> = t.split_whitespace().collect();
        if f.len() == 4
            && let Ok(n) = f[0].parse::<u32>()
        {
            let v: Vec<f64> = f[1..]
                .iter()
                .map(|x| x.parse::<f64>().map_err(|_| format!("bad number {x:?}")))
                .collect::<Result<_, _>>()?;
            if let Some(last) = steps.last_mut() {
                last.push((n, [v[0], v[1], v[2]]));
            }
        } else {
            in_block = false;
        }
    }
    Ok(steps)
}
