//! The example of the library (`examples/barge_loads.rs`) runs: the barge through
//! `seaload::pipeline` to its checked load decks, files in memory.

use std::process::Command;

#[test]
fn the_barge_example_runs_to_its_checked_decks() {
    // cargo builds the examples with the tests: target/PROFILE/examples/ beside deps/
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let example = profile_dir
        .join("examples")
        .join(format!("barge_loads{}", std::env::consts::EXE_SUFFIX));
    assert!(
        example.is_file(),
        "{} not built (cargo test builds the examples)",
        example.display()
    );
    let out = Command::new(&example).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("[9/9] check"), "{stdout}");
    assert!(stdout.contains("check passed"), "{stdout}");
    // the cases balance in the decks read back
    let imbalances: Vec<f64> = stdout
        .lines()
        .filter_map(|l| l.split("imbalance ").nth(1))
        .filter_map(|t| t.split(',').next())
        .map(|t| t.parse().unwrap())
        .collect();
    assert!(!imbalances.is_empty(), "{stdout}");
    assert!(imbalances.iter().all(|x| *x <= 1e-6), "{imbalances:?}");
}
