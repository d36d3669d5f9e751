//! Where a run's files go: an [`OutputSink`]. The command line writes them into the
//! output folder ([`DirSink`], each file through a temporary file renamed into place,
//! so that a stopped run never leaves a half-written file); a library user may keep them
//! in memory ([`MemorySink`]) or not at all ([`NullSink`]): the typed results of every
//! stage are in the [`super::RunOutcome`] whatever the sink.
//!
//! File names are relative to the output folder, with `/` as the separator
//! (`plots/heave-motion.png`).

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writes the bytes of one file into a writer.
pub type FileWriter<'a> = Box<dyn FnOnce(&mut dyn Write) -> io::Result<()> + 'a>;

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct WriteError {
    /// The file (in the output folder, or the folder itself).
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: io::Error,
}

/// Where the files of a run go.
pub trait OutputSink {
    /// Whether files are kept at all: a stage skips the work of rendering a file that
    /// nobody keeps (the plots) when this is false.
    fn keeps_files(&self) -> bool {
        true
    }

    /// Where the file `name` is on disk once written, for a sink that keeps files in a
    /// folder (the check reads the decks back from there).
    fn local_path(&self, _name: &str) -> Option<PathBuf> {
        None
    }

    /// Files the run read (the deck and its INCLUDEs): a sink that writes into a folder
    /// must never replace one of them, whatever name it has there.
    fn protect(&mut self, _inputs: &[PathBuf]) {}

    /// Writes the files `files` (name, writer) as one set: all of them or none (for a
    /// mesh and its lid, say).
    fn write_set(&mut self, files: Vec<(&str, FileWriter<'_>)>) -> Result<(), WriteError>;

    /// Writes one file.
    fn write(&mut self, name: &str, writer: FileWriter<'_>) -> Result<(), WriteError> {
        self.write_set(vec![(name, writer)])
    }

    /// Writes one file from bytes.
    fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), WriteError> {
        self.write(name, Box::new(move |w| w.write_all(bytes)))
    }
}

/// Files written into a folder, each atomically ([`write_all_atomically`]).
#[derive(Debug, Clone)]
pub struct DirSink {
    dir: PathBuf,
    /// Canonical paths of the run's inputs ([`OutputSink::protect`]).
    inputs: Vec<PathBuf>,
}

impl DirSink {
    /// A sink writing into `dir`, which must exist.
    pub fn new(dir: impl Into<PathBuf>) -> DirSink {
        DirSink {
            dir: dir.into(),
            inputs: Vec::new(),
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// A sink writing into the output folder of `job` ([`super::Job::output_dir`]) after
    /// the checks of `seaload run`: the folder is not a file and does not hold the model;
    /// it is made when missing; one with files in it is refused unless `overwrite`
    /// (which replaces the run's own files, never an input); temporaries left there by
    /// a killed run are removed.
    pub fn prepare(job: &super::Job, overwrite: bool) -> Result<DirSink, OutputDirError> {
        let dir = job.output_dir().to_path_buf();
        if let Some(p) = &job.config().model.path
            && (p.starts_with(&dir) || holds(&dir, p))
        {
            return Err(OutputDirError::HoldsModel {
                model: p.clone(),
                dir,
            });
        }
        let io = |source| OutputDirError::Io {
            dir: dir.clone(),
            source,
        };
        if dir.exists() {
            if !dir.is_dir() {
                return Err(OutputDirError::NotAFolder(dir));
            }
            let has_files = std::fs::read_dir(&dir).map_err(io)?.next().is_some();
            if has_files && !overwrite {
                return Err(OutputDirError::NotEmpty(dir));
            }
        }
        std::fs::create_dir_all(&dir).map_err(io)?;
        super::cache::remove_stale_temporaries(&dir);
        Ok(DirSink::new(dir))
    }
}

/// Whether `file`'s folder is `dir` or lies in it (both as they are on disk).
fn holds(dir: &Path, file: &Path) -> bool {
    match (
        file.parent().and_then(|p| std::fs::canonicalize(p).ok()),
        std::fs::canonicalize(dir),
    ) {
        (Some(a), Ok(b)) => a.starts_with(b),
        _ => false,
    }
}

/// Why [`DirSink::prepare`] refused an output folder.
#[derive(Debug, thiserror::Error)]
pub enum OutputDirError {
    /// The model deck is in the folder.
    #[error("the model {} lies in the output folder {}; choose another folder", model.display(), dir.display())]
    HoldsModel {
        /// The deck.
        model: PathBuf,
        /// The folder.
        dir: PathBuf,
    },
    /// A file of that name is in the way.
    #[error("{}: exists and is not a folder", .0.display())]
    NotAFolder(PathBuf),
    /// The folder has files in it and overwriting was not asked for.
    #[error("{}: the output folder has files in it", .0.display())]
    NotEmpty(PathBuf),
    /// The folder cannot be read or made.
    #[error("{}: {source}", dir.display())]
    Io {
        /// The folder.
        dir: PathBuf,
        /// Why.
        source: io::Error,
    },
}

impl OutputSink for DirSink {
    fn local_path(&self, name: &str) -> Option<PathBuf> {
        Some(self.dir.join(name))
    }

    fn protect(&mut self, inputs: &[PathBuf]) {
        self.inputs
            .extend(inputs.iter().filter_map(|p| std::fs::canonicalize(p).ok()));
    }

    fn write_set(&mut self, files: Vec<(&str, FileWriter<'_>)>) -> Result<(), WriteError> {
        let mut paths = Vec::with_capacity(files.len());
        for (name, _) in &files {
            let path = self.dir.join(name);
            if let Ok(c) = std::fs::canonicalize(&path)
                && self.inputs.contains(&c)
            {
                return Err(WriteError {
                    path,
                    source: io::Error::other(
                        "is a file the run read (the deck or one of its INCLUDEs): not \
                         overwritten; choose another output folder",
                    ),
                });
            }
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(|source| WriteError {
                    path: parent.to_path_buf(),
                    source,
                })?;
            }
            paths.push(path);
        }
        let set: Vec<(&Path, FileWriter<'_>)> = paths
            .iter()
            .map(PathBuf::as_path)
            .zip(files.into_iter().map(|(_, w)| w))
            .collect();
        write_all_atomically(set)
    }
}

/// Files kept in memory, by name.
#[derive(Debug, Clone, Default)]
pub struct MemorySink {
    /// The files written, by name.
    pub files: BTreeMap<String, Vec<u8>>,
}

impl OutputSink for MemorySink {
    fn write_set(&mut self, files: Vec<(&str, FileWriter<'_>)>) -> Result<(), WriteError> {
        let mut done = Vec::with_capacity(files.len());
        for (name, write) in files {
            let mut bytes = Vec::new();
            write(&mut bytes).map_err(|source| WriteError {
                path: PathBuf::from(name),
                source,
            })?;
            done.push((name.to_string(), bytes));
        }
        self.files.extend(done);
        Ok(())
    }
}

/// Files dropped: the typed results are all a caller wants.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullSink;

impl OutputSink for NullSink {
    fn keeps_files(&self) -> bool {
        false
    }

    fn write_set(&mut self, _files: Vec<(&str, FileWriter<'_>)>) -> Result<(), WriteError> {
        Ok(())
    }
}

/// Writes through a temporary file next to `path`, renamed into place once complete, so
/// that no half-written file is left behind.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), WriteError> {
    write_all_atomically(vec![(path, Box::new(write))])
}

/// Writes a set of files that belong together (a mesh and its lid): each through a
/// temporary file next to it; only when every one is complete are they renamed into
/// place, so that a failure leaves none of them new (the old files, if any, stay as they
/// were). A failure of a rename itself (after the writes succeeded) can still leave the
/// set partly renamed: the error names the file.
pub fn write_all_atomically(files: Vec<(&Path, FileWriter<'_>)>) -> Result<(), WriteError> {
    let mut done: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let cleanup = |done: &[(PathBuf, &Path)]| {
        for (tmp, _) in done {
            let _ = std::fs::remove_file(tmp);
        }
    };
    for (k, (path, write)) in files.into_iter().enumerate() {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if path.is_dir() {
            cleanup(&done);
            return Err(WriteError {
                path: path.to_path_buf(),
                source: io::Error::other("is a directory"),
            });
        }
        let tmp = dir.join(format!(".{name}.seaload-{}-{k}.tmp", std::process::id()));
        let result = (|| -> io::Result<()> {
            let file = std::fs::File::create(&tmp)?;
            let mut w = io::BufWriter::new(file);
            write(&mut w)?;
            w.flush()?;
            w.into_inner().map_err(|e| e.into_error())?.sync_all()
        })();
        if let Err(source) = result {
            let _ = std::fs::remove_file(&tmp);
            cleanup(&done);
            return Err(WriteError {
                path: path.to_path_buf(),
                source,
            });
        }
        done.push((tmp, path));
    }
    for (i, (tmp, path)) in done.iter().enumerate() {
        if let Err(source) = std::fs::rename(tmp, path) {
            cleanup(&done[i..]);
            return Err(WriteError {
                path: path.to_path_buf(),
                source,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_set_leaves_no_file() {
        let dir = std::env::temp_dir().join(format!("seaload-sink-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut sink = DirSink::new(&dir);
        let e = sink
            .write_set(vec![
                ("a.txt", Box::new(|w: &mut dyn Write| w.write_all(b"a"))),
                (
                    "b.txt",
                    Box::new(|_: &mut dyn Write| Err(io::Error::other("disk full"))),
                ),
            ])
            .unwrap_err();
        assert!(e.to_string().contains("b.txt") && e.to_string().contains("disk full"));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        sink.write_bytes("plots/x.png", b"png").unwrap();
        assert_eq!(std::fs::read(dir.join("plots/x.png")).unwrap(), b"png");
        let mut mem = MemorySink::default();
        mem.write_bytes("x", b"1").unwrap();
        assert_eq!(mem.files["x"], b"1");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[cfg(unix)]
    #[test]
    fn an_input_is_never_replaced_even_through_a_link() {
        let dir = std::env::temp_dir().join(format!("seaload-sink-in-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("out")).unwrap();
        let input = dir.join("ship.bdf");
        std::fs::write(&input, b"GRID,1\n").unwrap();
        std::os::unix::fs::symlink(&input, dir.join("out/loads.bdf")).unwrap();
        let mut sink = DirSink::new(dir.join("out"));
        sink.protect(std::slice::from_ref(&input));
        let e = sink.write_bytes("loads.bdf", b"new").unwrap_err();
        assert!(e.to_string().contains("the run read"), "{e}");
        assert_eq!(std::fs::read(&input).unwrap(), b"GRID,1\n");
        // other names are written as ever
        sink.write_bytes("check.json", b"{}").unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }
}
