//! The Python package's tests (python/tests, pytest) from `cargo test`.
//!
//! They run in the project's venv, `target/python-venv`, which `scripts/python-env`
//! makes: it builds the extension module (python/, PyO3 + maturin) and installs it there
//! with pytest and pyNastran. `.ci/run` calls that script before `cargo test`. Without the
//! venv this test prints that the Python tests were not run and how to run them, and
//! returns; with `CI` set it fails instead. A venv whose module is older than the
//! library's or the package's sources fails too (its results would be of other code):
//! run `scripts/python-env` again.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The newest modification time of the files under `dir` (recursively) whose name ends
/// with one of `extensions`.
fn newest(dir: &Path, extensions: &[&str], out: &mut Option<(SystemTime, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let Ok(kind) = e.file_type() else { continue };
        if kind.is_dir() {
            if p.file_name().is_some_and(|n| n == "__pycache__") {
                continue;
            }
            newest(&p, extensions, out);
        } else if extensions.iter().any(|x| p.to_string_lossy().ends_with(x))
            && let Ok(t) = e.metadata().and_then(|m| m.modified())
            && out.as_ref().is_none_or(|(best, _)| t > *best)
        {
            *out = Some((t, p));
        }
    }
}

/// The installed extension module of the venv, if any.
fn installed_module(venv: &Path) -> Option<PathBuf> {
    let lib = venv.join("lib");
    for py in std::fs::read_dir(lib).ok()?.flatten() {
        let pkg = py.path().join("site-packages").join("seaload");
        for f in std::fs::read_dir(&pkg).into_iter().flatten().flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if name.starts_with("_seaload") && (name.ends_with(".so") || name.ends_with(".pyd")) {
                return Some(f.path());
            }
        }
    }
    None
}

#[test]
fn python_package_tests() {
    let root = root();
    let venv = root.join("target/python-venv");
    let python = venv.join("bin/python");
    let in_ci = std::env::var_os("CI").is_some();
    if !python.is_file() {
        let why = format!(
            "the Python tests were not run: no venv at {} (make it with scripts/python-env)",
            venv.display()
        );
        assert!(!in_ci, "{why}; CI runs .ci/run, which makes it");
        eprintln!("{why}");
        return;
    }
    let module = installed_module(&venv).unwrap_or_else(|| {
        panic!(
            "{} has no seaload extension module: run scripts/python-env",
            venv.display()
        )
    });
    let built = std::fs::metadata(&module)
        .and_then(|m| m.modified())
        .expect("the module's time");
    let mut source = None;
    newest(&root.join("src"), &[".rs"], &mut source);
    newest(&root.join("python/src"), &[".rs"], &mut source);
    newest(&root.join("python/seaload"), &[".py"], &mut source);
    if let Some((t, p)) = &source {
        assert!(
            *t <= built,
            "the venv's seaload module ({}) is older than {}: run scripts/python-env again",
            module.display(),
            p.display()
        );
    }
    let out = Command::new(&python)
        .args([
            "-m",
            "pytest",
            "python/tests",
            "-q",
            "-p",
            "no:cacheprovider",
        ])
        .current_dir(&root)
        .output()
        .expect("pytest runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the Python tests failed:\n{stdout}\n{stderr}"
    );
    // pytest's last line: `N passed in T s` (a skip would be a test not run: none expected)
    let last = stdout
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("");
    assert!(
        last.contains("passed") && !last.contains("skipped"),
        "pytest: {last}"
    );
    eprintln!("python/tests: {last}");
}
