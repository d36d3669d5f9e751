//! Tells the real-deck tests whether `../shared/real-decks` is beside this checkout.
//! It is on the developers' machines and in CI, not in a user's clone: there the tests
//! that read it are marked ignored, with the reason, rather than passed. In CI (`CI`
//! set) they always run, so that a missing folder fails them.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(shared_decks)");
    println!("cargo::rerun-if-env-changed=CI");
    println!("cargo::rerun-if-changed=../shared/real-decks");
    let present = std::path::Path::new("../shared/real-decks").is_dir();
    if present || std::env::var_os("CI").is_some() {
        println!("cargo::rustc-cfg=shared_decks");
    }
}
