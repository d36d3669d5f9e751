//! The cache of expensive results: the BEM database and the nodal force coefficients
//! (with the transfer's figures and projection), under names made of a content hash of
//! everything they depend on (formats/run.md, "The BEM cache").
//!
//! A [`DirCache`] keeps each entry as a file with a checksum beside it (`NAME.fnv`: the
//! FNV-1a hash and length of the bytes); an entry whose bytes do not match its checksum
//! is reported ([`Lookup::Corrupt`]) and computed again, never used. Stale temporary
//! files of a killed run are removed when the cache is opened.

use std::path::{Path, PathBuf};

/// FNV-1a, 64 bit: the content hash of the cache keys and the checksum of its entries
/// (not a security hash: it guards against accidents, not against an adversary).
#[derive(Debug, Clone, Copy)]
pub struct Fnv(pub u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv::new()
    }
}

impl Fnv {
    /// The empty hash.
    pub fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    /// Adds bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    /// Adds a number by its bits.
    pub fn f64(&mut self, x: f64) {
        self.bytes(&x.to_bits().to_le_bytes());
    }
    /// Adds a count.
    pub fn count(&mut self, n: usize) {
        self.bytes(&(n as u64).to_le_bytes());
    }
    /// The hash of `b`.
    pub fn of(b: &[u8]) -> u64 {
        let mut h = Fnv::new();
        h.bytes(b);
        h.0
    }
}

/// What a cache lookup found.
#[derive(Debug, Clone, PartialEq)]
pub enum Lookup {
    /// The entry, verified.
    Hit(Vec<u8>),
    /// No such entry.
    Miss,
    /// An entry whose bytes do not match its checksum (or that cannot be read): why.
    Corrupt(String),
}

/// A store of cache entries by name. Storing is best effort: a cache that cannot be
/// written is not an error of the run.
pub trait Cache {
    /// The entry `name`.
    fn load(&self, name: &str) -> Lookup;
    /// Stores `bytes` as `name`; returns false when it could not.
    fn store(&self, name: &str, bytes: &[u8]) -> bool;
}

/// No cache: every lookup misses, nothing is kept.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoCache;

impl Cache for NoCache {
    fn load(&self, _name: &str) -> Lookup {
        Lookup::Miss
    }
    fn store(&self, _name: &str, _bytes: &[u8]) -> bool {
        false
    }
}

/// Entries as files in a folder, each with its checksum file.
#[derive(Debug, Clone)]
pub struct DirCache {
    dir: PathBuf,
}

impl DirCache {
    /// The cache in `dir` (made when the first entry is stored). Temporary files left by
    /// a killed run (`.NAME.seaload-PID-K.tmp` of a process that no longer runs) are
    /// removed.
    pub fn new(dir: impl Into<PathBuf>) -> DirCache {
        let dir = dir.into();
        remove_stale_temporaries(&dir);
        DirCache { dir }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn checksum_path(&self, name: &str) -> PathBuf {
        self.dir.join(format!("{name}.fnv"))
    }
}

/// `hash length` of `bytes`, the text of a checksum file.
fn checksum_text(bytes: &[u8]) -> String {
    format!("fnv1a64 {:016x} {}\n", Fnv::of(bytes), bytes.len())
}

impl Cache for DirCache {
    fn load(&self, name: &str) -> Lookup {
        let path = self.dir.join(name);
        if !path.is_file() {
            return Lookup::Miss;
        }
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) => return Lookup::Corrupt(format!("{}: {e}", path.display())),
        };
        match std::fs::read_to_string(self.checksum_path(name)) {
            Ok(sum) if sum == checksum_text(&bytes) => Lookup::Hit(bytes),
            Ok(_) => Lookup::Corrupt(format!(
                "{}: its bytes do not match its checksum ({name}.fnv)",
                path.display()
            )),
            // an entry of an earlier version, without its checksum: not trusted, not
            // worth a warning
            Err(_) => Lookup::Miss,
        }
    }

    fn store(&self, name: &str, bytes: &[u8]) -> bool {
        if std::fs::create_dir_all(&self.dir).is_err() {
            return false;
        }
        let path = self.dir.join(name);
        let sum = self.checksum_path(name);
        let text = checksum_text(bytes);
        super::sink::write_all_atomically(vec![
            (path.as_path(), Box::new(move |w| w.write_all(bytes))),
            (
                sum.as_path(),
                Box::new(move |w| w.write_all(text.as_bytes())),
            ),
        ])
        .is_ok()
    }
}

/// Removes `.NAME.seaload-PID-K.tmp` files in `dir` whose process is gone (on Linux, no
/// `/proc/PID`; elsewhere only files older than a day).
pub fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        let gone = if Path::new("/proc/self").exists() {
            pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists()
        } else {
            e.metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 86_400)
        };
        if gone {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// The process id in a temporary file name `.NAME.seaload-PID-K.tmp`.
fn temporary_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (_, tail) = rest.rsplit_once(".seaload-")?;
    let (pid, k) = tail.split_once('-')?;
    k.parse::<usize>().ok()?;
    pid.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_verified() {
        let dir = std::env::temp_dir().join(format!("seaload-cache-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let c = DirCache::new(&dir);
        assert_eq!(c.load("a.json"), Lookup::Miss);
        assert!(c.store("a.json", b"{\"x\": 1}"));
        assert_eq!(c.load("a.json"), Lookup::Hit(b"{\"x\": 1}".to_vec()));
        // a changed byte is found
        std::fs::write(dir.join("a.json"), b"{\"x\": 2}").unwrap();
        assert!(matches!(c.load("a.json"), Lookup::Corrupt(m) if m.contains("checksum")));
        // an entry without its checksum (an earlier version's) is not used, quietly
        std::fs::remove_file(dir.join("a.json.fnv")).unwrap();
        assert_eq!(c.load("a.json"), Lookup::Miss);
        // a stale temporary of a dead process goes, a live one's stays
        let dead = dir.join(".b.json.seaload-4000000000-0.tmp");
        let live = dir.join(format!(".b.json.seaload-{}-0.tmp", std::process::id()));
        std::fs::write(&dead, b"x").unwrap();
        std::fs::write(&live, b"x").unwrap();
        let _ = DirCache::new(&dir);
        assert!(!dead.exists() && live.exists());
        assert_eq!(temporary_pid(".hydro-1.json.seaload-12-3.tmp"), Some(12));
        assert_eq!(temporary_pid("hydro.json"), None);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
