//! Source files, byte spans and line/column lookup for messages.
//!
//! Readers keep byte offsets ([`Span`]); a line and column (1-based) are computed only
//! when a message is shown, from the file's line index.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Index of a file in a [`SourceMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct FileId(pub u32);

/// A byte range in one source file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// The file.
    pub file: FileId,
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// A span in `file` from `start` to `end` (bytes).
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span {
            file,
            start: start as u32,
            end: end as u32,
        }
    }
}

/// One source file: its path as given (or resolved from an INCLUDE) and, when a message
/// needs them, its bytes and line index.
///
/// A reader streams large files and does not keep their text: it is read again from
/// disk the first time a message asks for a line and column (decks read from memory
/// keep theirs).
#[derive(Debug, Default)]
pub struct SourceFile {
    /// Path as shown in messages.
    pub path: PathBuf,
    text: OnceLock<Vec<u8>>,
    line_starts: OnceLock<Vec<u32>>,
}

impl Clone for SourceFile {
    fn clone(&self) -> Self {
        let f = SourceFile {
            path: self.path.clone(),
            ..Default::default()
        };
        if let Some(t) = self.text.get() {
            let _ = f.text.set(t.clone());
        }
        f
    }
}

impl SourceFile {
    /// A file whose bytes are at hand.
    pub fn new(path: PathBuf, bytes: Vec<u8>) -> SourceFile {
        let f = SourceFile {
            path,
            ..Default::default()
        };
        let _ = f.text.set(bytes);
        f
    }

    /// A file that stays on disk until a message needs its text.
    pub fn on_disk(path: PathBuf) -> SourceFile {
        SourceFile {
            path,
            ..Default::default()
        }
    }

    /// The file's bytes (read from disk on first use; empty if it cannot be read).
    pub fn bytes(&self) -> &[u8] {
        self.text
            .get_or_init(|| std::fs::read(&self.path).unwrap_or_default())
    }

    fn starts(&self) -> &[u32] {
        self.line_starts.get_or_init(|| {
            let b = self.bytes();
            std::iter::once(0)
                .chain(memchr::memchr_iter(b'\n', b).map(|i| i as u32 + 1))
                .collect()
        })
    }

    /// 1-based line and column of byte `offset` (the column counts bytes).
    pub fn line_col(&self, offset: u32) -> (usize, usize) {
        let starts = self.starts();
        let line = match starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        (line + 1, (offset - starts[line]) as usize + 1)
    }

    /// The line holding byte `offset` as a message echoes it, and the caret's column in
    /// that echo ([`echo_line`]: cut to [`ECHO_CHARS`], control characters as `?`).
    pub fn echo(&self, offset: u32) -> (String, usize) {
        let (start, o) = self.line_start(offset);
        // the column in characters (the line's own column counts bytes)
        let col = String::from_utf8_lossy(&self.bytes()[start..o])
            .chars()
            .count()
            + 1;
        echo_line(&self.line_text(offset), col)
    }

    /// The start of the line holding byte `offset`, and the offset clamped to the file.
    fn line_start(&self, offset: u32) -> (usize, usize) {
        let bytes = self.bytes();
        let o = (offset as usize).min(bytes.len());
        let start = bytes[..o]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        (start, o)
    }

    /// The text of the line holding byte `offset`, without its line end.
    pub fn line_text(&self, offset: u32) -> String {
        let bytes = self.bytes();
        let (start, o) = self.line_start(offset);
        let end = bytes[o..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |p| o + p);
        let mut s = String::from_utf8_lossy(&bytes[start..end]).into_owned();
        if s.ends_with('\r') {
            s.pop();
        }
        s
    }
}

/// A field's text as a message quotes it: in quotes with control characters escaped,
/// cut after 60 characters with `…` (a field of a free-field line can be the whole of a
/// huge line).
pub fn quoted(text: &[u8]) -> String {
    let text = String::from_utf8_lossy(text);
    let mut chars = text.chars();
    let head: String = chars.by_ref().take(60).collect();
    if chars.next().is_some() {
        format!("{head:?}…")
    } else {
        format!("{head:?}")
    }
}

/// The most characters of a source line a message echoes ([`echo_line`]).
pub const ECHO_CHARS: usize = 100;

/// A source line as a message shows it, and the caret's 1-based column in it: at most
/// [`ECHO_CHARS`] characters around `col` (1-based, in characters) with `…` where the
/// line is cut (a one-line deck of a gigabyte is not echoed whole), control characters
/// shown as `?` and tabs as blanks (a binary deck's escape sequences are not sent to
/// the terminal), so that the caret under it stays in its column.
pub fn echo_line(line: &str, col: usize) -> (String, usize) {
    let chars: Vec<char> = line.chars().collect();
    let col = col.max(1).min(chars.len() + 1);
    let (start, end) = if chars.len() <= ECHO_CHARS {
        (0, chars.len())
    } else {
        let start = (col - 1)
            .saturating_sub(ECHO_CHARS / 3)
            .min(chars.len() - ECHO_CHARS);
        (start, start + ECHO_CHARS)
    };
    let mut out = String::new();
    if start > 0 {
        out.push('…');
    }
    for &c in &chars[start..end] {
        out.push(match c {
            '\t' => ' ',
            c if c.is_control() => '?',
            c => c,
        });
    }
    if end < chars.len() {
        out.push('…');
    }
    (out, col - start + usize::from(start > 0))
}

/// A resolved place in a file, for messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file's path.
    pub path: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (bytes).
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.path.display(), self.line, self.column)
    }
}

/// Every file read for one model (the main deck and its INCLUDEs).
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, file: SourceFile) -> FileId {
        self.files.push(file);
        FileId(self.files.len() as u32 - 1)
    }

    /// The file with id `id`.
    pub fn file(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// All files, in the order they were read.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// The path of file `id`.
    pub fn path(&self, id: FileId) -> &Path {
        &self.files[id.0 as usize].path
    }

    /// File, line and column of the start of `span`.
    pub fn location(&self, span: Span) -> Location {
        let f = self.file(span.file);
        let (line, column) = f.line_col(span.start);
        Location {
            path: f.path.clone(),
            line,
            column,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let mut map = SourceMap::new();
        let id = map.add(SourceFile::new("a.bdf".into(), b"ab\ncde\n\nf".to_vec()));
        let span = |s| Span::new(id, s, s + 1);
        assert_eq!(map.location(span(0)).to_string(), "a.bdf:1:1");
        assert_eq!(map.location(span(4)).to_string(), "a.bdf:2:2");
        assert_eq!(map.location(span(4)).to_string(), "a.bdf:2:2");
        assert_eq!(map.location(span(8)).to_string(), "a.bdf:4:1");
        assert_eq!(map.file(id).line_text(5), "cde");
        assert_eq!(quoted(b"1\x1b[31m"), "\"1\\u{1b}[31m\"");
        assert_eq!(quoted(&[b'x'; 1000]), format!("{:?}…", "x".repeat(60)));
        // control characters shown as `?`, long lines cut around the column
        assert_eq!(
            echo_line("GR\u{1b}[31mID\t1", 9),
            ("GR?[31mID 1".to_string(), 9)
        );
        let long = format!("{}X{}", "a".repeat(5000), "b".repeat(5000));
        let (shown, col) = echo_line(&long, 5001);
        assert_eq!(shown.chars().count(), ECHO_CHARS + 2);
        assert_eq!(shown.chars().nth(col - 1), Some('X'));
        assert!(shown.starts_with('…') && shown.ends_with('…'));
    }
}

/// A message about the input, with where it applies.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Where (absent for whole-file problems such as a file that cannot be read).
    pub span: Option<Span>,
    /// The file, when there is no span.
    pub path: Option<PathBuf>,
    /// Card or keyword name.
    pub card: Option<String>,
    /// Field index and name.
    pub field: Option<(usize, String)>,
    /// What was expected and what was found.
    pub message: String,
    /// Other places the message refers to (the first definition of a duplicate id ...).
    pub notes: Vec<(Span, String)>,
}

impl Diagnostic {
    /// A message at `span`.
    pub fn at(span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            span: Some(span),
            path: None,
            card: None,
            field: None,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// A message about a whole file.
    pub fn file(path: &Path, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            span: None,
            path: Some(path.to_path_buf()),
            card: None,
            field: None,
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// Names the card.
    pub fn with_card(mut self, card: impl Into<String>) -> Diagnostic {
        self.card = Some(card.into());
        self
    }

    /// Renders the message as `file:line:column: CARD field N (NAME): message`, with
    /// notes on the following lines.
    pub fn render(&self, sources: &SourceMap) -> String {
        let mut s = String::new();
        match (self.span, &self.path) {
            (Some(sp), _) => s.push_str(&sources.location(sp).to_string()),
            (None, Some(p)) => s.push_str(&p.display().to_string()),
            (None, None) => s.push_str("<input>"),
        }
        s.push_str(": ");
        if let Some(c) = &self.card {
            s.push_str(c);
            if let Some((i, n)) = &self.field {
                s.push_str(&format!(" field {i} ({n})"));
            }
            s.push_str(": ");
        }
        s.push_str(&self.message);
        for (sp, note) in &self.notes {
            s.push_str(&format!("\n  {}: note: {}", sources.location(*sp), note));
        }
        s
    }
}

/// Errors found while reading a model, with the files they point into.
#[derive(Debug, Clone)]
pub struct ReadError {
    /// The files read (for line and column).
    pub sources: SourceMap,
    /// One or more problems, in file order.
    pub diagnostics: Vec<Diagnostic>,
    /// How many further problems were found but not kept.
    pub more: usize,
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{}", d.render(&self.sources))?;
        }
        if self.more > 0 {
            write!(f, "\n... and {} more", self.more)?;
        }
        Ok(())
    }
}

impl std::error::Error for ReadError {}
