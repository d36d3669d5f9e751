//! The command line: exit codes, messages of the malformed-deck corpus, JSON of `info`,
//! and the committed man pages.

use std::path::{Path, PathBuf};
use std::process::Command;

fn seaload() -> Command {
    Command::new(env!("CARGO_BIN_EXE_seaload"))
}

/// Runs seaload with `args`, asserts success and returns its JSON output.
fn json(args: &[&std::ffi::OsStr]) -> serde_json::Value {
    let out = seaload().current_dir(root()).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn info_json_on_the_demo_deck() {
    let v = json(&[
        "info".as_ref(),
        "--json".as_ref(),
        "fixtures/demo.bdf".as_ref(),
    ]);
    assert_eq!(v["format"], "bdf");
    assert_eq!(v["units"], "m-kg-s");
    assert_eq!(v["counts"]["nodes"], 19);
    assert_eq!(v["counts"]["elements"]["CQUAD4"], 10);
    assert_eq!(v["counts"]["elements"]["CBAR"], 10);
    // the deck's header works the figures out: 3140 + 1570 + 500 kg, CG (5.095969, 2, 0.095969)
    let total = v["mass"]["total"].as_f64().unwrap();
    assert!((total - 5210.0).abs() < 1e-9, "{total}");
    let cg: Vec<f64> = v["mass"]["cg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!((cg[0] - (4710.0 * 5.0 + 500.0 * 6.0) / 5210.0).abs() < 1e-12);
    assert!((cg[2] - 500.0 / 5210.0).abs() < 1e-12);
    assert!(v["mass"]["inertia_cg"][2][2].as_f64().unwrap() > 0.0);
    assert!(v["unsupported"].as_object().unwrap().is_empty());
}

#[test]
fn units_flag_scales_to_si() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let deck = dir.join("mm.bdf");
    // 1000 mm bar, 100 mm² steel (7.85e-9 t/mm³): 0.785 kg at x = 0.5 m
    std::fs::write(&deck, "GRID,1,,0.,0.,0.\nGRID,2,,1000.,0.,0.\nCROD,1,1,1,2\nPROD,1,1,100.\nMAT1,1,2.1+5,,.3,7.85-9\n").unwrap();
    let v = json(&[
        "info".as_ref(),
        "--json".as_ref(),
        "--units".as_ref(),
        "mm-t-s".as_ref(),
        deck.as_os_str(),
    ]);
    assert!((v["mass"]["total"].as_f64().unwrap() - 0.785).abs() < 1e-12);
    assert!((v["mass"]["cg"][0].as_f64().unwrap() - 0.5).abs() < 1e-12);
    let out = seaload()
        .args(["info", "--units", "furlongs"])
        .arg(&deck)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown unit system"));
}

#[test]
fn bad_usage_and_missing_files_exit_2() {
    let out = seaload()
        .args(["info", "no/such/deck.bdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no/such/deck.bdf") && err.contains("No such file"),
        "{err}"
    );
    let out = seaload().args(["info"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = seaload().arg("--help").output().unwrap();
    assert_eq!(out.status.code(), Some(0));
}

/// Every deck in fixtures/malformed starts with `$ expect: MESSAGE`: reading it must fail
/// with exit code 2 and a message starting with `error: MESSAGE` (path, line, column,
/// card, field). Every run configuration there (`.toml`) starts with `# expect: MESSAGE`:
/// `seaload run` must refuse it so, before the BEM.
#[test]
fn malformed_decks_give_their_messages() {
    let dir = root().join("fixtures/malformed");
    let out_dir = std::env::temp_dir().join(format!("seaload-malformed-{}", std::process::id()));
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| {
                l.strip_prefix("$ expect: ")
                    .or_else(|| l.strip_prefix("** expect: "))
                    .or_else(|| l.strip_prefix("# expect: "))
            })
            .unwrap_or_else(|| panic!("{path:?} has no $ expect line"));
        let mut command = seaload();
        command.current_dir(&dir);
        if path.extension().is_some_and(|e| e == "toml") {
            command.args(["--quiet", "run", "-o"]).arg(&out_dir);
        } else {
            command.arg("info");
        }
        let out = command.arg(path.file_name().unwrap()).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{path:?}: {err}");
        assert!(
            err.contains(&format!("error: {expect}")),
            "{path:?}: expected {expect:?}, got:\n{err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        n += 1;
    }
    std::fs::remove_dir_all(&out_dir).ok();
    assert!(n >= 20);
}

#[test]
fn man_pages_are_up_to_date() {
    let tmp = std::env::temp_dir().join(format!("seaload-man-{}", std::process::id()));
    let out = seaload().arg("man").arg(&tmp).output().unwrap();
    assert!(out.status.success());
    for entry in std::fs::read_dir(&tmp).unwrap() {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap();
        let committed = std::fs::read(root().join("man").join(name)).unwrap_or_default();
        assert!(
            committed == std::fs::read(&p).unwrap(),
            "man/{} is stale: regenerate with `cargo run -- man man`",
            Path::new(name).display()
        );
    }
}

#[test]
fn partial_fragments_are_counted_without_mass() {
    // the demo's include file holds grids only; elements naming them would be dangling
    let dir = std::env::temp_dir().join(format!("seaload-partial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let frag = dir.join("frag.bdf");
    std::fs::write(&frag, "CQUAD4,1,7,1,2,3,4\nCTRIA3,2,7,1,2,3\n").unwrap();
    let out = seaload()
        .args(["info", "--json"])
        .arg(&frag)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "without --partial the dangling grids are errors"
    );
    let v = json(&[
        "info".as_ref(),
        "--json".as_ref(),
        "--partial".as_ref(),
        frag.as_os_str(),
    ]);
    assert_eq!(v["counts"]["elements"]["CQUAD4"], 1);
    assert!(v["mass"].is_null());
    let w = v["warnings"][0].as_str().unwrap();
    assert!(
        w.starts_with("9 references to cards outside this fragment"),
        "{w}"
    );
}

/// `convert` writes the other format, which reads back with the same mass; it refuses to
/// write over its input and unknown extensions (exit 2), and lists what it cannot carry.
#[test]
fn convert_bdf_to_inp_and_back() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let inp = dir.join("demo.inp");
    let out = seaload()
        .current_dir(root())
        .args(["convert", "fixtures/demo.bdf"])
        .arg(&inp)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = json(&[
        "info".as_ref(),
        "--json".as_ref(),
        "fixtures/demo.bdf".as_ref(),
    ]);
    let b = json(&["info".as_ref(), "--json".as_ref(), inp.as_os_str()]);
    assert_eq!(b["format"], "inp");
    assert_eq!(a["counts"]["nodes"], b["counts"]["nodes"]);
    let (ma, mb) = (
        a["mass"]["total"].as_f64().unwrap(),
        b["mass"]["total"].as_f64().unwrap(),
    );
    assert!((ma - mb).abs() <= 1e-9 * ma, "{ma} vs {mb}");
    for k in 0..3 {
        let (x, y) = (
            a["mass"]["cg"][k].as_f64().unwrap(),
            b["mass"]["cg"][k].as_f64().unwrap(),
        );
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()));
    }
    // over its own input: refused, the input untouched
    let before = std::fs::read(&inp).unwrap();
    let out = seaload()
        .args(["convert"])
        .arg(&inp)
        .arg(&inp)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not overwritten"));
    assert_eq!(std::fs::read(&inp).unwrap(), before);
    // an extension that names no format
    let out = seaload()
        .current_dir(root())
        .args(["convert", "fixtures/demo.bdf"])
        .arg(dir.join("demo.txt"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // all_cards holds what INP cannot say (CONM1, pyramids, offsets): convert refuses (a
    // failed check, exit 1), names each card with its place, what differs when read
    // back, and leaves no file
    let out = seaload()
        .current_dir(root())
        .args(["convert", "fixtures/all_cards.bdf"])
        .arg(dir.join("all.inp"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("would not hold the same model")
            && err.contains("total mass")
            && err.contains("fixtures/all_cards.bdf:84:1: CONM1 902: CONM1 mass matrices"),
        "{err}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "demo.inp")
        .collect();
    assert!(left.is_empty(), "files left: {left:?}");
    // the same deck converts to BDF, which reads back to the same model
    let out = seaload()
        .current_dir(root())
        .args(["convert", "fixtures/all_cards.bdf"])
        .arg(dir.join("all.bdf"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hull_json_vtu_and_errors() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-hull-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let deck = dir.join("barge.bdf");
    std::fs::copy(root().join("fixtures/barge.bdf"), &deck).unwrap();
    let before = std::fs::read(&deck).unwrap();
    let vtu = dir.join("hull.vtu");
    let v = json(&[
        "hull".as_ref(),
        "--json".as_ref(),
        deck.as_os_str(),
        "-o".as_ref(),
        vtu.as_os_str(),
    ]);
    for key in [
        "elements", "area", "closed", "flipped", "warnings", "volume", "by_pid",
    ] {
        assert!(v.get(key).is_some(), "no {key} in {v}");
    }
    let n = v["elements"].as_u64().unwrap() as usize;
    assert!(n > 0);
    assert_eq!(v["closed"], true);
    assert_eq!(v["flipped"], 0);
    assert!(v["warnings"].as_array().unwrap().is_empty());
    // the committed barge: 60 × 12 × 6 m box, area 2(LB + LD + BD)
    let area = v["area"].as_f64().unwrap();
    assert!((area - 2304.0).abs() < 1e-9, "{area}");
    assert_eq!(std::fs::read(&deck).unwrap(), before, "the input changed");
    // the .vtu: one cell per element, matching array lengths, balanced tags
    let text = std::fs::read_to_string(&vtu).unwrap();
    assert!(text.starts_with("<?xml"));
    assert!(text.contains(&format!("NumberOfCells=\"{n}\"")));
    let arrays = |name: &str| -> Vec<f64> {
        let start = text
            .find(&format!("Name=\"{name}\""))
            .unwrap_or_else(|| panic!("no {name}"));
        let body = &text[start..];
        let open = body.find('>').unwrap() + 1;
        let close = body.find("</DataArray>").unwrap();
        body[open..close]
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect()
    };
    assert_eq!(arrays("element_id").len(), n);
    assert_eq!(arrays("pid").len(), n);
    assert_eq!(arrays("flipped").len(), n);
    assert_eq!(arrays("normal").len(), 3 * n);
    assert_eq!(arrays("types").len(), n);
    let offsets = arrays("offsets");
    let points = arrays("position").len() / 3;
    let conn = arrays("connectivity");
    assert_eq!(*offsets.last().unwrap() as usize, conn.len());
    assert!(conn.iter().all(|&c| (c as usize) < points));
    assert_eq!(arrays("node_id").len(), points);
    for tag in [
        "VTKFile",
        "UnstructuredGrid",
        "Piece",
        "CellData",
        "Points",
        "Cells",
    ] {
        assert_eq!(
            text.matches(&format!("<{tag}")).count(),
            text.matches(&format!("</{tag}>")).count(),
            "{tag}"
        );
    }
    // unknown property, unknown set, bad selection: exit 2 with a message
    for (sel, msg) in [
        ("pid:999", "no property with id 999"),
        ("set:KEEL", "no set or property named"),
        ("pids:1", "use auto, pid:"),
    ] {
        let out = seaload()
            .args(["hull", "--select", sel])
            .arg(&deck)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{sel}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{sel}: {err}");
    }
    // the output never replaces the input
    let out = seaload()
        .args(["hull", "-o"])
        .arg(&deck)
        .arg(&deck)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&deck).unwrap(), before);
    // the table names the figures
    let out = seaload().arg("hull").arg(&deck).output().unwrap();
    assert!(out.status.success());
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("closed        yes") && table.contains("area"),
        "{table}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A reader that closes stdout early (`seaload info --json | head -1`) is not an error: the
/// command exits 0 and prints nothing on stderr. The read end of the pipe is closed right
/// after the start, long before the deck is read, so the first write meets a closed pipe.
#[test]
fn closed_stdout_is_not_an_error() {
    use std::process::Stdio;
    for command in ["info", "hull"] {
        let mut child = seaload()
            .args([command, "--json"])
            .arg(root().join("fixtures/frigate.bdf"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{command}");
        assert!(
            out.stderr.is_empty(),
            "{command}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `balance` on the committed barge (a 60 × 12 × 6 m box) against the box's analytic
/// hydrostatics, and its exit codes: 1 when the ship cannot float, 2 for bad input.
#[test]
fn balance_json_on_the_barge_and_its_exit_codes() {
    let deck = root().join("fixtures/barge.bdf");
    let v = json(&["balance".as_ref(), "--json".as_ref(), deck.as_os_str()]);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let mut want = vec![
        "converged",
        "iterations",
        "z_waterline_at_cg",
        "heel_deg",
        "trim_deg",
        "mass",
        "cg",
        "volume",
        "cob",
        "waterplane_area",
        "gm_t",
        "gm_l",
        "residual",
        "hydrostatic_stiffness",
    ];
    want.sort_unstable();
    let mut keys_sorted = keys.clone();
    keys_sorted.sort_unstable();
    assert_eq!(keys_sorted, want);
    let num = |k: &str| v[k].as_f64().unwrap();
    let (l, b, rho, g) = (60.0, 12.0, 1025.0, 9.81);
    let draft = num("mass") / (rho * l * b);
    let kg = v["cg"][2].as_f64().unwrap();
    let gm_t = draft / 2.0 + b * b / (12.0 * draft) - kg;
    let gm_l = draft / 2.0 + l * l / (12.0 * draft) - kg;
    let close = |got: f64, want: f64| (got - want).abs() <= 1e-10 * want.abs().max(1.0);
    assert_eq!(v["converged"], true);
    assert!(close(num("z_waterline_at_cg"), draft), "{v}");
    assert!(close(num("gm_t"), gm_t), "GM_T {} vs {gm_t}", num("gm_t"));
    assert!(close(num("gm_l"), gm_l), "GM_L {} vs {gm_l}", num("gm_l"));
    assert!(close(num("waterplane_area"), l * b));
    let c33 = v["hydrostatic_stiffness"][2][2].as_f64().unwrap();
    assert!(close(c33, rho * g * l * b), "C33 {c33}");

    // water too light to carry it: exit 1, and the message says why
    let out = seaload()
        .args(["balance", "--rho", "100"])
        .arg(&deck)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("too heavy to float"), "{err}");
    // bad input: exit 2
    for bad in [["--rho", "-1"], ["--select", "pid:999"]] {
        let out = seaload()
            .arg("balance")
            .args(bad)
            .arg(&deck)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: "));
    }
}

#[test]
fn mesh_writes_each_format_and_checks_its_arguments() {
    let dir = std::env::temp_dir().join(format!("seaload-mesh-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let deck = root().join("fixtures/barge.bdf");
    let out_gdf = dir.join("barge.gdf");
    let v = json(&[
        "mesh".as_ref(),
        deck.as_os_str(),
        "-o".as_ref(),
        out_gdf.as_os_str(),
        "--panels".as_ref(),
        "400".as_ref(),
        "--lid".as_ref(),
        "--json".as_ref(),
    ]);
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    let mut want = vec![
        "panels",
        "triangles",
        "lid_panels",
        "volume",
        "hull_volume",
        "volume_error_rel",
        "waterplane_area",
        "hull_waterplane_area",
        "waterplane_area_error_rel",
        "target_panel_size",
        "max_panel_size",
        "aspect_ratio_max",
        "aspect_ratio_mean",
        "warp_max",
        "sections",
        "knuckles",
        "symmetric",
        "lid_depth",
        "warnings",
        "position",
        "output",
        "lid_output",
        "dry_panels",
        "dry_output",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(v["symmetric"], true);
    assert!(v["volume_error_rel"].as_f64().unwrap().abs() < 1e-10, "{v}");
    let volume = v["volume"].as_f64().unwrap();
    // each format, read back by seaload's reader
    for ext in ["gdf", "dat", "stl"] {
        let path = dir.join(format!("m.{ext}"));
        let out = seaload()
            .arg("mesh")
            .arg(&deck)
            .arg("-o")
            .arg(&path)
            .args(["--panels", "400", "--lid", "--above-waterline", "--quiet"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let m = seaload::hydromesh::read_mesh(&path).unwrap();
        assert!((m.volume_m3() - volume).abs() < 1e-9 * volume, "{ext}");
        if ext == "stl" {
            assert!(!m.lid_panels.is_empty());
            assert!(!m.dry_panels.is_empty());
            assert!(m.vertices_earth.iter().any(|p| p.z > 0.0));
        } else {
            // the main file holds the wetted hull only; the dry panels a file of their own
            assert!(m.vertices_earth.iter().all(|p| p.z <= 0.0), "{ext}");
            let dry = seaload::hydromesh::read_mesh(&dir.join(format!("m_dry.{ext}"))).unwrap();
            assert!(!dry.panels.is_empty());
            assert!(dry.vertices_earth.iter().all(|p| p.z >= 0.0));
            assert!(dry.vertices_earth.iter().any(|p| p.z > 1.0));
            assert!(m.symmetric_y);
            let lid = seaload::hydromesh::read_mesh(&dir.join(format!("m_lid.{ext}"))).unwrap();
            assert!(!lid.panels.is_empty());
            assert!(lid.vertices_earth.iter().all(|p| p.z < 0.0));
        }
    }
    let vtu = dir.join("m.vtu");
    let out = seaload()
        .arg("mesh")
        .arg(&deck)
        .arg("-o")
        .arg(&vtu)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = std::fs::read_to_string(&vtu).unwrap();
    assert!(text.contains(r#"Name="lid""#) && text.contains("</VTKFile>"));
    // no temporary files left behind
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp"), "{name}");
    }

    // a set of files is written whole or not at all: the lid's path is a directory, so
    // the main file is not written either
    std::fs::create_dir_all(dir.join("pair_lid.gdf")).unwrap();
    let out = seaload()
        .arg("mesh")
        .arg(&deck)
        .arg("-o")
        .arg(dir.join("pair.gdf"))
        .args(["--panels", "400", "--lid", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("pair_lid.gdf"));
    assert!(!dir.join("pair.gdf").exists());
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp"), "{name}");
    }

    // --check: the barge's own mesh fits the barge; the Wigley hull's mesh does not,
    // and the failure names panels
    let own = seaload()
        .arg("mesh")
        .arg(&deck)
        .arg("--check")
        .arg(&out_gdf)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&own.stdout);
    assert!(
        own.status.success(),
        "{}",
        String::from_utf8_lossy(&own.stderr)
    );
    assert!(text.contains("fits the outer shell of"), "{text}");
    let wigley_gdf = dir.join("wigley.gdf");
    let out = seaload()
        .arg("mesh")
        .arg(root().join("fixtures/wigley.bdf"))
        .arg("-o")
        .arg(&wigley_gdf)
        .args(["--panels", "300", "--quiet"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let other = seaload()
        .arg("mesh")
        .arg(&deck)
        .arg("--check")
        .arg(&wigley_gdf)
        .output()
        .unwrap();
    assert_eq!(other.status.code(), Some(2));
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(err.contains("wigley.gdf") && err.contains("panel"), "{err}");
    // -o and --check together, or neither: a usage error
    for args in [vec!["--check", "a.gdf", "-o", "b.gdf"], vec![]] {
        let out = seaload()
            .arg("mesh")
            .arg(&deck)
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }

    // bad extension, bad flags: exit 2, nothing written
    let bad: Vec<Vec<&str>> = vec![
        vec!["-o", "x.obj"],
        vec!["-o", "x.gdf", "--panels", "0"],
        vec!["-o", "x.gdf", "--omega-max", "-1"],
        vec!["-o", "x.gdf", "--panels", "10", "--omega-max", "1"],
        vec!["-o", "x.gdf", "--symmetry", "half"],
        vec!["-o", "x.gdf", "--sections", "1"],
        vec!["-o", "x.gdf", "--knuckle-angle", "120"],
        vec!["-o", "x.gdf", "--lid-depth", "0.1"],
        vec!["-o", "no-such-dir/x.gdf"],
    ];
    for args in bad {
        let out = seaload()
            .current_dir(&dir)
            .arg("mesh")
            .arg(&deck)
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            !dir.join("x.gdf").exists() && !dir.join("x.obj").exists(),
            "{args:?}"
        );
    }
    // the input is never overwritten (a Nastran .dat deck and a Nemoh .dat output)
    let input = dir.join("barge.dat");
    std::fs::copy(&deck, &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let out = seaload()
        .arg("mesh")
        .arg(&input)
        .arg("-o")
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refusing to overwrite"));
    assert_eq!(std::fs::read(&input).unwrap(), before);
    // a table without --json
    let out = seaload()
        .arg("mesh")
        .arg(&deck)
        .arg("-o")
        .arg(&out_gdf)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("volume") && text.contains("half mesh"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Cards that carry mass but that seaload does not read (a CTUBE whose PTUBE has a
/// dense material, a CMASS1) stop `info`, `balance`, `mesh`, `hydro` and `run` with exit
/// 2, naming them and the file and line of the first of each, unless told to go on
/// (`--allow-unread-mass`, `model.allow_unread_mass = true`).
#[test]
fn unread_mass_stops_info_and_run_unless_allowed() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-unread-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let barge = std::fs::read_to_string(root().join("fixtures/barge.bdf")).unwrap();
    let extra = "CTUBE   990001  990001  1       2\n\
PTUBE   990001  990001  .1      .01\n\
MAT1    990001  2.1+11          .3      7850.\n\
CMASS1  990002  990002  1       3\n\
PMASS   990002  1000.\n\
ENDDATA\n";
    let deck = barge.replace("ENDDATA\n", extra);
    assert_ne!(deck, barge);
    let path = dir.join("barge-tube.bdf");
    std::fs::write(&path, &deck).unwrap();
    // the message starts at the first such card, and names each kind's first
    let line_of = |card: &str| deck.lines().position(|l| l.starts_with(card)).unwrap() + 1;
    let (tube, cmass) = (line_of("CTUBE"), line_of("CMASS1"));
    let out = seaload().arg("info").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    let at = |line: usize| format!("{}:{line}:1", path.display());
    assert!(
        err.starts_with(&format!("error: {}: cards that carry mass", at(tube)))
            && err.contains(&format!("the first at {}", at(cmass)))
            && err.contains("1 × CTUBE")
            && err.contains("PTUBE 990001")
            && err.contains("1 × CMASS1")
            && err.contains("--allow-unread-mass"),
        "{err}"
    );
    let out = seaload()
        .args(["info", "--allow-unread-mass"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = seaload().arg("balance").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 × CTUBE"));
    // an INP keyword is placed at its line
    let inp = dir.join("barge-nsm.inp");
    let out = seaload()
        .args(["--quiet", "convert"])
        .arg(root().join("fixtures/barge.bdf"))
        .arg(&inp)
        .output()
        .unwrap();
    assert!(out.status.success());
    let mut text = std::fs::read_to_string(&inp).unwrap();
    let nsm_line = text.lines().count() + 1;
    text.push_str("*NONSTRUCTURAL MASS, ELSET=P1, UNITS=MASS PER VOLUME\n10.0\n");
    std::fs::write(&inp, text).unwrap();
    let out = seaload().arg("info").arg(&inp).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!(
            "{}:{nsm_line}:1: cards that carry mass",
            inp.display()
        )),
        "{err}"
    );
    // mesh and hydro float the ship on its mass too
    let gdf = dir.join("m.gdf");
    let commands: [Vec<std::ffi::OsString>; 2] = [
        vec!["mesh".into(), path.clone().into(), "-o".into(), gdf.into()],
        ["hydro", "--omega", "0.6", "--panels", "100"]
            .iter()
            .map(Into::into)
            .chain([path.clone().into()])
            .collect(),
    ];
    for args in &commands {
        let out = seaload().arg("--quiet").args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&at(tube)) && err.contains("--allow-unread-mass"),
            "{args:?}: {err}"
        );
        let out = seaload()
            .arg("--quiet")
            .args(args)
            .arg("--allow-unread-mass")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // check applies gravity to the model's mass: the same refusal
    let out = seaload()
        .args(["--quiet", "check"])
        .arg(&path)
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "check: {err}");
    assert!(
        err.contains(&at(tube)) && err.contains("--allow-unread-mass"),
        "check: {err}"
    );
    // the run stops at stage model; with the key it goes past it
    for (allow, code) in [(false, 2), (true, 0)] {
        let cfg = dir.join(format!("run-{allow}.toml"));
        std::fs::write(
            &cfg,
            format!("[model]\npath = \"barge-tube.bdf\"\nallow_unread_mass = {allow}\n"),
        )
        .unwrap();
        let out = seaload()
            .args(["--quiet", "--no-progress", "run"])
            .arg(&cfg)
            .arg("-o")
            .arg(dir.join(format!("out-{allow}")))
            .args(["--until", "model"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{err}");
        if !allow {
            assert!(
                err.contains("1 × CTUBE") && err.contains("model") && err.contains(&at(tube)),
                "{err}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `convert` does not drop mass it cannot read: a deck with a CTUBE of a dense material
/// and a CMASS1 converts to neither format (exit 1, no file, the cards named) unless
/// `--allow-unread-mass` is given. Before, BDF → BDF dropped both and exited 0, and
/// `info` on the output then reported a mass short of theirs without a word.
#[test]
fn convert_refuses_to_drop_unread_mass_unless_allowed() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-conv-unread-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let barge = std::fs::read_to_string(root().join("fixtures/barge.bdf")).unwrap();
    let extra = "CTUBE   990001  990001  1       2\n\
PTUBE   990001  990001  .1      .01\n\
MAT1    990001  2.1+11          .3      7850.\n\
CMASS1  990002  990002  1       3\n\
PMASS   990002  1000.\n\
ENDDATA\n";
    let path = dir.join("barge-tube.bdf");
    std::fs::write(&path, barge.replace("ENDDATA\n", extra)).unwrap();
    for out_name in ["out.bdf", "out.inp"] {
        let target = dir.join(out_name);
        let out = seaload()
            .arg("convert")
            .arg(&path)
            .arg(&target)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{out_name}: {err}");
        assert!(
            err.contains("barge-tube.bdf")
                && err.contains("1 × CTUBE")
                && err.contains("1 × CMASS1")
                && err.contains("--allow-unread-mass"),
            "{err}"
        );
        assert!(!target.exists(), "{out_name} was written");
        let out = seaload()
            .args(["convert", "--allow-unread-mass"])
            .arg(&path)
            .arg(&target)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{out_name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(target.exists());
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// An INP element without a section converts to INP (it carries no mass either way) but
/// not to a whole BDF, where an element must name a property: `convert` refuses (exit 1,
/// no file) naming the element's line, and with `--partial` writes the fragment. Before,
/// the BDF was refused by seaload's own reader ("element 1 names property 1, which does
/// not exist", pointing into the output) — pyNastran's test_xform.inp has 700 such beams.
#[test]
fn inp_elements_without_a_section_convert_to_bdf_only_as_a_fragment() {
    let dir = std::env::temp_dir().join(format!("seaload-cli-bare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let inp = dir.join("bare.inp");
    std::fs::write(
        &inp,
        "*NODE\n1, 0., 0., 0.\n2, 1., 0., 0.\n3, 1., 1., 0.\n\
         *ELEMENT, TYPE=B31, ELSET=FRAME\n1, 1, 2\n2, 2, 3\n\
         *ELEMENT, TYPE=MASS, ELSET=M\n3, 3\n*MASS, ELSET=M\n10.\n",
    )
    .unwrap();
    let bdf = dir.join("bare.bdf");
    let out = seaload()
        .arg("convert")
        .arg(&inp)
        .arg(&bdf)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("bare.inp:6:1: CBAR 1: 2 elements have no section")
            && err.contains("--partial"),
        "{err}"
    );
    assert!(!bdf.exists());
    let out = seaload()
        .args(["convert", "--partial"])
        .arg(&inp)
        .arg(&bdf)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = seaload()
        .arg("convert")
        .arg(&inp)
        .arg(dir.join("back.inp"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Messages (issue 24 item 15): a binary deck's escape sequences are not echoed raw, a
/// huge one-line deck is not echoed whole, a FORCE on a missing grid and a *CLOAD on a
/// missing node are reported at their own lines, and a single plate is said to enclose
/// no volume.
#[test]
fn messages_echo_safely_and_name_the_line() {
    let dir = std::env::temp_dir().join(format!("seaload-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| seaload().current_dir(&dir).args(args).output().unwrap();

    std::fs::write(
        dir.join("esc.bdf"),
        b"GRID    1\x1b[31m       0.      0.      0.\n",
    )
    .unwrap();
    let out = run(&["info", "esc.bdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        !out.stderr.contains(&0x1b),
        "{:?}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("esc.bdf:1:9") && err.contains("| GRID    1?[31m"),
        "{err}"
    );

    let long = format!(
        "GRID    1       0.      0.      0.{}\n",
        "x".repeat(2_000_000)
    );
    std::fs::write(dir.join("long.bdf"), long).unwrap();
    let free = format!("GRID,1,,0.,0.,0.{}\n", "1".repeat(2_000_000));
    std::fs::write(dir.join("free.bdf"), free).unwrap();
    for deck in ["long.bdf", "free.bdf"] {
        let out = run(&["info", deck]);
        assert_eq!(out.status.code(), Some(2), "{deck}");
        assert!(
            out.stderr.len() < 1000,
            "{deck}: {} bytes",
            out.stderr.len()
        );
    }

    std::fs::write(
        dir.join("m.bdf"),
        "GRID    1               0.      0.      0.\nGRID    2               1.      0.      0.\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("l.bdf"),
        "$ loads\nFORCE   1       2       0       1.0     1.      0.      0.\nFORCE   1       99      0       1.0     1.      0.      0.\n",
    )
    .unwrap();
    // a bad input (exit 2) whose message has every one of `needles`
    let refused = |args: &[&str], needles: &[&str]| {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(needles.iter().all(|n| err.contains(n)), "{err}");
    };
    refused(&["check", "m.bdf", "l.bdf"], &["l.bdf:3:1", "grid 99"]);

    std::fs::write(dir.join("m.inp"), "*NODE\n1, 0., 0., 0.\n2, 1., 0., 0.\n").unwrap();
    std::fs::write(
        dir.join("l.inp"),
        "*STEP\n*STATIC\n*CLOAD\n1, 1, 5.\n99, 3, 5.\n*END STEP\n",
    )
    .unwrap();
    refused(&["check", "m.inp", "l.inp"], &["l.inp:5:1", "node 99"]);

    // a single plate: no volume to float on, said as such (it was "too heavy to float
    // (OpenEdge { element: 1 })", exit 1)
    std::fs::write(
        dir.join("plate.bdf"),
        "GRID    1               0.      0.      0.\nGRID    2               10.     0.      0.\n\
         GRID    3               10.     10.     0.\nGRID    4               0.      10.     0.\n\
         CQUAD4  1       1       1       2       3       4\nPSHELL  1       1       .01\n\
         MAT1    1       2.1+11          .3      7850.\n",
    )
    .unwrap();
    let out = run(&["balance", "plate.bdf"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("encloses no volume") && err.contains("element 1") && !err.contains('{'),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
