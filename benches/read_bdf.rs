//! Reading benchmark: `seaload::bdf::read_bdf` on a generated deck of about one million
//! cards (a flat plate, 708 x 708 GRID + 707 x 707 CQUAD4, one MAT1, one PSHELL), in
//! small field, large field and free field.
//!
//! ```text
//! cargo bench --bench read_bdf                      # generate the decks if missing, time all three
//! cargo bench --bench read_bdf -- --gen-only        # only generate, print the paths
//! cargo bench --bench read_bdf -- --once PATH       # read PATH once (for /usr/bin/time -v)
//! cargo bench --bench read_bdf -- --grid 159        # a smaller plate (159 x 159 grids, ~50k cards)
//! cargo bench --bench read_bdf -- --runs 5          # best of 5 timed runs (default 3, after one warm-up)
//! cargo bench --bench read_bdf -- --sizes          # print size_of Node / Element and stop
//! cargo bench --bench read_bdf -- --dir DIR         # where the decks go (default target/bench-decks)
//! ```
//!
//! Decks are written once, deterministically, and reused when present. Each timed
//! run is one `read_bdf` call on one thread (the reader is single-threaded); the
//! best of the runs is reported. With `--json`, one JSON object per deck is printed
//! on a line starting with `#json `, for `benches/run_read_benchmark.sh`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use seaload::bdf::{ReadOptions, read_bdf};

/// Bumped whenever the generated text changes, so old decks are not reused.
const DECK_VERSION: u32 = 1;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Format {
    Small,
    Large,
    Free,
}

impl Format {
    const ALL: [Format; 3] = [Format::Small, Format::Large, Format::Free];

    fn name(self) -> &'static str {
        match self {
            Format::Small => "small",
            Format::Large => "large",
            Format::Free => "free",
        }
    }
}

/// Grid spacing and plate placement: coordinates with realistic digits.
// an arbitrary spacing with eight digits (that it is close to √½ does not matter)
#[allow(clippy::approx_constant)]
const DX: f64 = 0.707_106_78;
const X0: f64 = 0.123_456_7;
const Y0: f64 = 0.567_891_2;

fn coords(i: usize, j: usize) -> (f64, f64, f64) {
    let x = X0 + i as f64 * DX;
    let y = Y0 + j as f64 * DX;
    // a tilted plane: still flat, but z has digits too
    let z = 1.5 + 0.05 * x + 0.03 * y;
    (x, y, z)
}

/// Writes `s` right-justified in a field of `w` columns.
fn field(out: &mut Vec<u8>, s: &str, w: usize) {
    assert!(s.len() <= w, "{s:?} does not fit in {w} columns");
    out.extend(std::iter::repeat_n(b' ', w - s.len()));
    out.extend_from_slice(s.as_bytes());
}

/// Writes `s` left-justified in a field of `w` columns (card names).
fn field_left(out: &mut Vec<u8>, s: &str, w: usize) {
    assert!(s.len() <= w, "{s:?} does not fit in {w} columns");
    out.extend_from_slice(s.as_bytes());
    out.extend(std::iter::repeat_n(b' ', w - s.len()));
}

/// Writes one deck of an `n` x `n` grid plate to `path` in `fmt`.
fn write_deck(path: &Path, fmt: Format, n: usize) -> std::io::Result<()> {
    let tmp = path.with_extension("tmp");
    let mut w = BufWriter::with_capacity(1 << 20, File::create(&tmp)?);
    let ne = n - 1;
    writeln!(
        w,
        "$ seaload read benchmark deck v{DECK_VERSION}: flat plate, {n} x {n} GRID, {ne} x {ne} CQUAD4, {} field",
        fmt.name()
    )?;
    writeln!(w, "SOL 101")?;
    writeln!(w, "CEND")?;
    writeln!(w, "TITLE = SEALOAD READ BENCHMARK")?;
    writeln!(w, "BEGIN BULK")?;
    let mut line = Vec::with_capacity(128);
    // material and property
    // (name, fields): MAT1 MID E G NU RHO, PSHELL PID MID1 T MID2
    let head: [(&str, &[&str]); 2] = [
        ("MAT1", &["1", "2.1+11", "", ".3", "7850."]),
        ("PSHELL", &["1", "1", ".002", "1"]),
    ];
    for (name, fields) in head {
        line.clear();
        match fmt {
            Format::Small => {
                field_left(&mut line, name, 8);
                for f in fields {
                    field(&mut line, f, 8);
                }
            }
            Format::Large => {
                field_left(&mut line, &format!("{name}*"), 8);
                for (k, f) in fields.iter().enumerate() {
                    if k == 4 {
                        line.extend_from_slice(b"\n*       ");
                    }
                    field(&mut line, f, 16);
                }
            }
            Format::Free => {
                line.extend_from_slice(name.as_bytes());
                for f in fields {
                    line.push(b',');
                    line.extend_from_slice(f.as_bytes());
                }
            }
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    let nid = |i: usize, j: usize| j * n + i + 1;
    for j in 0..n {
        for i in 0..n {
            let (x, y, z) = coords(i, j);
            let id = nid(i, j);
            line.clear();
            match fmt {
                Format::Small => {
                    line.extend_from_slice(b"GRID    ");
                    field(&mut line, &id.to_string(), 8);
                    field(&mut line, "", 8);
                    field(&mut line, &format!("{x:.4}"), 8);
                    field(&mut line, &format!("{y:.4}"), 8);
                    field(&mut line, &format!("{z:.4}"), 8);
                    line.push(b'\n');
                }
                Format::Large => {
                    line.extend_from_slice(b"GRID*   ");
                    field(&mut line, &id.to_string(), 16);
                    field(&mut line, "", 16);
                    field(&mut line, &format!("{x:.9}"), 16);
                    field(&mut line, &format!("{y:.9}"), 16);
                    line.extend_from_slice(b"\n*       ");
                    field(&mut line, &format!("{z:.9}"), 16);
                    line.push(b'\n');
                }
                Format::Free => {
                    line.extend_from_slice(format!("GRID,{id},,{x:.6},{y:.6},{z:.6}\n").as_bytes());
                }
            }
            w.write_all(&line)?;
        }
    }
    for j in 0..ne {
        for i in 0..ne {
            let eid = j * ne + i + 1;
            let g = [nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)];
            line.clear();
            match fmt {
                Format::Small => {
                    line.extend_from_slice(b"CQUAD4  ");
                    field(&mut line, &eid.to_string(), 8);
                    field(&mut line, "1", 8);
                    for gi in g {
                        field(&mut line, &gi.to_string(), 8);
                    }
                    line.push(b'\n');
                }
                Format::Large => {
                    line.extend_from_slice(b"CQUAD4* ");
                    field(&mut line, &eid.to_string(), 16);
                    field(&mut line, "1", 16);
                    field(&mut line, &g[0].to_string(), 16);
                    field(&mut line, &g[1].to_string(), 16);
                    line.extend_from_slice(b"\n*       ");
                    field(&mut line, &g[2].to_string(), 16);
                    field(&mut line, &g[3].to_string(), 16);
                    line.push(b'\n');
                }
                Format::Free => {
                    line.extend_from_slice(
                        format!("CQUAD4,{eid},1,{},{},{},{}\n", g[0], g[1], g[2], g[3]).as_bytes(),
                    );
                }
            }
            w.write_all(&line)?;
        }
    }
    writeln!(w, "ENDDATA")?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
    std::fs::rename(&tmp, path)
}

fn deck_path(dir: &Path, fmt: Format, n: usize) -> PathBuf {
    dir.join(format!("plate{n}_{}_v{DECK_VERSION}.bdf", fmt.name()))
}

/// The deck's path, written first if it is missing.
fn ensure_deck(dir: &Path, fmt: Format, n: usize) -> PathBuf {
    let p = deck_path(dir, fmt, n);
    if !p.exists() {
        std::fs::create_dir_all(dir).expect("create the deck directory");
        let t = Instant::now();
        write_deck(&p, fmt, n).unwrap_or_else(|e| panic!("writing {}: {e}", p.display()));
        eprintln!(
            "generated {} in {:.1} s",
            p.display(),
            t.elapsed().as_secs_f64()
        );
    }
    p
}

fn count_lines(path: &Path) -> usize {
    let b = std::fs::read(path).expect("read deck");
    b.iter().filter(|&&c| c == b'\n').count()
}

/// One read; returns (seconds, nodes, elements).
fn read_once(path: &Path) -> (f64, usize, usize) {
    let opts = ReadOptions::default();
    let t = Instant::now();
    let model = match read_bdf(path, &opts) {
        Ok(m) => m,
        Err(e) => {
            eprintln!(
                "{}: read failed: {} problem(s)",
                path.display(),
                e.diagnostics.len() + e.more
            );
            for d in e.diagnostics.iter().take(5) {
                eprintln!("  {d:?}");
            }
            std::process::exit(1);
        }
    };
    let s = t.elapsed().as_secs_f64();
    let r = (s, model.nodes.len(), model.elements.len());
    drop(model);
    r
}

/// Peak resident set of this process in kB, from /proc (Linux).
fn vm_hwm_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let l = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    l.split_whitespace().nth(1)?.parse().ok()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut once: Option<PathBuf> = None;
    let mut gen_only = false;
    let mut json = false;
    let mut runs = 3usize;
    let mut n = 708usize;
    let mut dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("bench-decks");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--once" => once = Some(PathBuf::from(args.next().expect("--once PATH"))),
            "--gen-only" => gen_only = true,
            "--json" => json = true,
            "--sizes" => {
                // in-memory sizes, for the memory budget
                use std::mem::size_of;
                println!(
                    "size_of Node {} Element {}",
                    size_of::<seaload::model::Node>(),
                    size_of::<seaload::model::Element>()
                );
                return;
            }
            "--runs" => runs = args.next().and_then(|v| v.parse().ok()).expect("--runs N"),
            "--grid" => {
                n = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&v| v >= 2)
                    .expect("--grid N (N >= 2)")
            }
            "--dir" => dir = PathBuf::from(args.next().expect("--dir DIR")),
            // cargo bench passes --bench; libtest-style filters are ignored
            _ => {}
        }
    }

    if let Some(p) = once {
        let (s, nodes, elems) = read_once(&p);
        let bytes = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        let hwm = vm_hwm_kb().unwrap_or(0);
        println!(
            "{}: {nodes} nodes, {elems} elements, {:.3} s, {:.1} MB/s, VmHWM {:.1} MB ({:.2} x file)",
            p.display(),
            s,
            bytes as f64 / 1e6 / s,
            hwm as f64 * 1024.0 / 1e6,
            hwm as f64 * 1024.0 / bytes as f64
        );
        return;
    }

    let decks: Vec<(Format, PathBuf)> = Format::ALL
        .iter()
        .map(|&f| (f, ensure_deck(&dir, f, n)))
        .collect();
    if gen_only {
        for (f, p) in &decks {
            println!("{} {}", f.name(), p.display());
        }
        return;
    }

    println!("read_bdf, {n} x {n} grid plate, best of {runs} after a warm-up, one thread");
    println!(
        "{:<6} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10}",
        "format", "MB", "lines", "nodes", "elements", "best s", "MB/s"
    );
    for (f, p) in &decks {
        let bytes = std::fs::metadata(p).expect("stat deck").len();
        let lines = count_lines(p);
        let (_, nodes, elems) = read_once(p); // warm-up (page cache, allocator)
        let mut times = Vec::with_capacity(runs);
        for _ in 0..runs {
            times.push(read_once(p).0);
        }
        let best = times.iter().cloned().fold(f64::INFINITY, f64::min);
        let mbs = bytes as f64 / 1e6 / best;
        println!(
            "{:<6} {:>9.1} {:>9} {:>9} {:>9} {:>10.3} {:>10.1}",
            f.name(),
            bytes as f64 / 1e6,
            lines,
            nodes,
            elems,
            best,
            mbs
        );
        if json {
            let all: Vec<String> = times.iter().map(|t| format!("{t:.4}")).collect();
            println!(
                "#json {{\"format\":\"{}\",\"path\":\"{}\",\"bytes\":{bytes},\"lines\":{lines},\"nodes\":{nodes},\"elements\":{elems},\"best_s\":{best:.4},\"runs_s\":[{}],\"mb_s\":{mbs:.2}}}",
                f.name(),
                p.display(),
                all.join(",")
            );
        }
    }
}
