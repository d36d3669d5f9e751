//! Reading a Nastran deck: sections, INCLUDE, cards, then resolution and checks.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::card::Card;
use super::cards::read_card;
use super::lexer::{Item, LexState, Lexer, RawCard};
use crate::model::{DeckFormat, Model};
use crate::source::{Diagnostic, FileId, ReadError, SourceFile, Span};
use crate::units::UnitSystem;

/// How to read a deck.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    /// The deck's unit system.
    pub units: UnitSystem,
    /// Logical symbols and variables for INCLUDE paths (`SYMBOL:file`, `$VAR/file`):
    /// name → directory. The CLI fills it from the environment.
    pub symbols: HashMap<String, String>,
    /// Deepest INCLUDE nesting allowed.
    pub max_include_depth: usize,
    /// Problems kept before the rest are only counted.
    pub max_errors: usize,
    /// Read a fragment of a model (an include file on its own): references to grids,
    /// properties, materials or systems that are not in it are warnings, not errors, and
    /// node positions that cannot be resolved stay at the origin.
    pub partial: bool,
    /// Bytes read at a time: files are streamed in chunks that end where a card starts,
    /// so a deck is never held in memory whole (default 4 MiB).
    pub chunk_bytes: usize,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            units: UnitSystem::M_KG_S,
            symbols: HashMap::new(),
            max_include_depth: 32,
            max_errors: 100,
            partial: false,
            chunk_bytes: 4 << 20,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Section {
    Executive,
    Case,
    Bulk,
}

struct Reader<'o> {
    opts: &'o ReadOptions,
    model: Model,
    errors: Vec<Diagnostic>,
    more: usize,
    section: Section,
    /// Canonical paths of the files being read, outermost first, with the INCLUDE span.
    stack: Vec<PathBuf>,
    ended: bool,
    /// Inside a part superelement or auxiliary model section (its cards are counted only).
    in_part: bool,
    /// Directory of the main deck (Nastran resolves relative INCLUDEs from the job's
    /// directory; seaload tries the including file's directory first).
    main_dir: PathBuf,
}

impl Reader<'_> {
    fn error(&mut self, d: Diagnostic) {
        if self.errors.len() < self.opts.max_errors {
            self.errors.push(d);
        } else {
            self.more += 1;
        }
    }

    /// Reads one file; `include` is the span of the INCLUDE statement that named it.
    fn read_file(&mut self, path: &Path, include: Option<Span>) {
        let file = match std::fs::File::open(path) {
            Ok(f) => f,
            Err(e) => {
                let msg = format!("cannot read {}: {e}", path.display());
                match include {
                    Some(sp) => self.error(Diagnostic::at(sp, msg).with_card("INCLUDE")),
                    None => self.error(Diagnostic::file(path, e.to_string())),
                }
                return;
            }
        };
        if !file.metadata().is_ok_and(|m| m.is_file()) {
            let msg = format!("{} is not a regular file", path.display());
            match include {
                Some(sp) => self.error(Diagnostic::at(sp, msg).with_card("INCLUDE")),
                None => self.error(Diagnostic::file(path, msg)),
            }
            return;
        }
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if self.stack.contains(&canonical) {
            let chain: Vec<String> = self
                .stack
                .iter()
                .chain(std::iter::once(&canonical))
                .map(|p| p.display().to_string())
                .collect();
            if let Some(sp) = include {
                self.error(
                    Diagnostic::at(sp, format!("INCLUDE cycle: {}", chain.join(" -> ")))
                        .with_card("INCLUDE"),
                );
            }
            return;
        }
        if self.stack.len() > self.opts.max_include_depth {
            if let Some(sp) = include {
                self.error(
                    Diagnostic::at(
                        sp,
                        format!(
                            "INCLUDE nesting deeper than {} files",
                            self.opts.max_include_depth
                        ),
                    )
                    .with_card("INCLUDE"),
                );
            }
            return;
        }
        self.stack.push(canonical);
        let id = self
            .model
            .sources
            .add(SourceFile::on_disk(path.to_path_buf()));
        if include.is_none() && !starts_with_executive_control(path) {
            // a bare bulk-data file (an include fragment or a punch file)
            self.section = Section::Bulk;
        }
        if let Err(e) = self.read_stream(file, id, path) {
            let msg = format!("cannot read {}: {e}", path.display());
            self.error(Diagnostic::file(path, msg));
        }
        self.stack.pop();
    }

    /// Reads a file in chunks that end where a card starts, so that a large deck is
    /// never held in memory whole.
    fn read_stream(
        &mut self,
        mut file: std::fs::File,
        id: FileId,
        path: &Path,
    ) -> std::io::Result<()> {
        use std::io::Read;
        let chunk = self.opts.chunk_bytes.max(1);
        let mut buf: Vec<u8> = Vec::new();
        let mut base = 0usize;
        let mut eof = false;
        let mut state = LexState::default();
        let mut raw = RawCard::default();
        while !self.ended {
            // fill up to a chunk (more if no card starts in it)
            let mut want = chunk;
            let cut = loop {
                if !eof && buf.len() < want {
                    let ask = (want - buf.len()) as u64;
                    let n = (&mut file).take(ask).read_to_end(&mut buf)?;
                    eof = (n as u64) < ask;
                }
                if eof {
                    break buf.len();
                }
                match last_card_start(&buf) {
                    Some(c) => break c,
                    None => want = buf.len() * 2 + chunk,
                }
            };
            if cut == 0 {
                break;
            }
            if base + cut > u32::MAX as usize {
                let msg = format!(
                    "{} is larger than 4 GiB, beyond what seaload reads",
                    path.display()
                );
                self.error(Diagnostic::file(path, msg));
                return Ok(());
            }
            state = self.read_chunk(&buf[..cut], base, id, path, state, &mut raw);
            buf.drain(..cut);
            base += cut;
            if eof && buf.is_empty() {
                break;
            }
        }
        Ok(())
    }

    /// Reads one chunk of a file (`base`: its offset in the file), carrying the lexer's
    /// state and the last card over from the chunk before.
    fn read_chunk(
        &mut self,
        bytes: &[u8],
        base: usize,
        id: FileId,
        path: &Path,
        state: LexState,
        raw: &mut RawCard,
    ) -> LexState {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut lexer = Lexer::with_state(bytes, state);
        let at = |a: usize, b: usize| Span::new(id, base + a, base + b);
        while !self.ended {
            if self.section != Section::Bulk {
                let Some(line) = lexer.next_line() else { break };
                let text = &bytes[line.start..line.end];
                let content = match text.iter().position(|&b| b == b'$') {
                    Some(i) => &text[..i],
                    None => text,
                };
                let upper = String::from_utf8_lossy(content).trim().to_ascii_uppercase();
                if upper.starts_with("INCLUDE") {
                    let text = String::from_utf8_lossy(content);
                    let original = text
                        .trim()
                        .get("INCLUDE".len()..)
                        .unwrap_or("")
                        .trim()
                        .trim_matches(['\'', '"'])
                        .to_string();
                    self.include(&original, &dir, at(line.start, line.end));
                    continue;
                }
                if self.section == Section::Executive && upper.starts_with("CEND") {
                    self.section = Section::Case;
                } else if upper.starts_with("BEGIN")
                    && (upper.contains("BULK") || upper.contains("SUPER"))
                {
                    self.section = Section::Bulk;
                } else if self.section == Section::Case
                    && self.model.nsm_set.is_none()
                    && let Some(v) = upper.strip_prefix("NSM")
                {
                    let v = v.trim_start();
                    if let Some(v) = v.strip_prefix('=')
                        && let Ok(n) = v.trim().parse::<u32>()
                    {
                        self.model.nsm_set = Some(n);
                    }
                }
                continue;
            }
            match lexer.next_item(raw) {
                Ok(None) => break,
                Ok(Some(Item::Card)) if self.in_part => {
                    let span = at(raw.start as usize, raw.end as usize);
                    self.model
                        .count_unsupported(format!("{} (in BEGIN SUPER)", raw.name), 1, span);
                }
                Ok(Some(Item::Card)) => {
                    let card = Card::new(raw, &lexer);
                    let span = at(raw.start as usize, raw.end as usize);
                    match read_card(&card, span, &mut self.model) {
                        Ok(true) => {}
                        Ok(false) => {
                            let name = card.name();
                            if (name.starts_with('P') || name.starts_with("MAT"))
                                && let Ok(pid) = card.id(1, "ID")
                            {
                                self.model.foreign.insert(pid, name.to_string());
                                self.model
                                    .foreign_cards
                                    .push((name.to_string(), card.raw_fields()));
                            }
                            if let Some((field, by_material)) =
                                crate::bdf::cards::unread_mass_reference(name)
                                && let Ok(reference) = card.id(field, "PID")
                            {
                                self.model
                                    .unread_elements
                                    .push(crate::model::UnreadElement {
                                        card: name.to_string(),
                                        reference,
                                        by_material,
                                        span,
                                    });
                            }
                            self.model.count_unsupported(name.to_string(), 1, span)
                        }
                        Err(fe) => {
                            let off = if fe.in_file { fe.offset } else { raw.start } as usize;
                            let mut d =
                                Diagnostic::at(at(off, off + 1), fe.message).with_card(card.name());
                            d.field = Some((fe.index, fe.name.to_string()));
                            self.error(d);
                        }
                    }
                }
                Ok(Some(Item::Include { path, start, end })) => {
                    self.include(&path, &dir, at(start as usize, end as usize));
                }
                Ok(Some(Item::EndData { .. })) => self.ended = true,
                Ok(Some(Item::Begin { part, start })) => {
                    if part && !self.in_part {
                        let loc = self
                            .model
                            .sources
                            .location(at(start as usize, start as usize + 1));
                        self.model.warnings.push(format!(
                            "{loc}: the cards after this BEGIN line belong to a part superelement or auxiliary model; they are counted, not read"
                        ));
                    }
                    self.in_part = part;
                }
                Err(e) => self.error(Diagnostic::at(
                    at(e.offset as usize, e.offset as usize + 1),
                    e.message,
                )),
            }
        }
        lexer.detach(raw);
        lexer.into_state()
    }

    fn include(&mut self, written: &str, dir: &Path, span: Span) {
        match resolve_include(written, dir, &self.opts.symbols) {
            Ok(p) => {
                if !p.exists() && Path::new(written.trim()).is_relative() {
                    // Nastran's rule: relative to the directory the job runs in (the main deck's)
                    if let Ok(alt) =
                        resolve_include(written, &self.main_dir.clone(), &self.opts.symbols)
                        && alt.exists()
                    {
                        return self.read_file(&alt, Some(span));
                    }
                    let msg = format!(
                        "cannot find {:?}: neither {} (next to the including file) nor {} (next to the main deck) exists",
                        written.trim(),
                        p.display(),
                        self.main_dir.join(written.trim()).display()
                    );
                    return self.error(Diagnostic::at(span, msg).with_card("INCLUDE"));
                }
                self.read_file(&p, Some(span))
            }
            Err(msg) => self.error(Diagnostic::at(span, msg).with_card("INCLUDE")),
        }
    }
}

/// The offset of the last line of `buf` that surely starts a card (a letter in column 1,
/// after a line without a quote, which might open an INCLUDE path running on), or `None`.
fn last_card_start(buf: &[u8]) -> Option<usize> {
    let mut end = buf.len();
    while let Some(nl) = memchr::memrchr(b'\n', &buf[..end]) {
        let next = nl + 1;
        if next < buf.len() && buf[next].is_ascii_alphabetic() {
            let line_start = memchr::memrchr(b'\n', &buf[..nl]).map_or(0, |p| p + 1);
            let line = &buf[line_start..nl];
            if memchr::memchr2(b'\'', b'"', line).is_none() && next > 0 {
                return Some(next);
            }
        }
        end = nl;
    }
    None
}

/// What one line says about where a file starts: `Some(true)` executive control
/// (`CEND`, `BEGIN BULK`, `BEGIN SUPER`), `Some(false)` bulk data (a card seaload reads,
/// other than PARAM, and no `=` as case control would have), `None` undecided.
fn section_hint(line: &[u8]) -> Option<bool> {
    let code = match memchr::memchr(b'$', line) {
        Some(i) => &line[..i],
        None => line,
    };
    let t: Vec<u8> = code
        .iter()
        .skip_while(|b| **b == b' ' || **b == b'\t')
        .take(16)
        .map(|b| b.to_ascii_uppercase())
        .collect();
    if t.starts_with(b"CEND") {
        return Some(true);
    }
    if t.starts_with(b"BEGIN")
        && (t.windows(4).any(|w| w == b"BULK") || t.windows(5).any(|w| w == b"SUPER"))
    {
        return Some(true);
    }
    let name_len = t
        .iter()
        .position(|b| !b.is_ascii_alphanumeric())
        .unwrap_or(t.len());
    let name = std::str::from_utf8(&t[..name_len]).unwrap_or("");
    if name != "PARAM" && super::cards::is_supported(name) && memchr::memchr(b'=', code).is_none() {
        return Some(false);
    }
    None
}

/// True if `bytes` begins with executive control (see [`section_hint`]).
fn has_bulk_marker(bytes: &[u8]) -> bool {
    bytes
        .split(|&b| b == b'\n')
        .find_map(section_hint)
        .unwrap_or(false)
}

/// The same for a file on disk, read line by line only until the first hint.
fn starts_with_executive_control(path: &Path) -> bool {
    use std::io::BufRead;
    let Ok(f) = std::fs::File::open(path) else {
        return false;
    };
    let mut r = std::io::BufReader::new(f);
    let mut line = Vec::new();
    loop {
        line.clear();
        match r.read_until(b'\n', &mut line) {
            Ok(0) | Err(_) => return false,
            Ok(_) => {
                if let Some(h) = section_hint(&line) {
                    return h;
                }
            }
        }
    }
}

/// Turns an INCLUDE path into a file path: logical symbols (`SYMBOL:rest`) and
/// variables (`$VAR`, `${VAR}`) from `symbols`, relative paths from the including
/// file's directory.
pub fn resolve_include(
    written: &str,
    dir: &Path,
    symbols: &HashMap<String, String>,
) -> Result<PathBuf, String> {
    let mut s = written.trim().to_string();
    if s.is_empty() {
        return Err("INCLUDE without a file name".into());
    }
    // $VAR and ${VAR}
    while let Some(pos) = s.find('$') {
        let rest = &s[pos + 1..];
        let (name, len) = if let Some(r) = rest.strip_prefix('{') {
            match r.find('}') {
                Some(e) => (r[..e].to_string(), e + 3),
                None => return Err(format!("INCLUDE path {written:?}: unclosed ${{")),
            }
        } else {
            let e = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            (rest[..e].to_string(), e + 1)
        };
        let Some(value) = symbols.get(&name) else {
            return Err(format!(
                "INCLUDE path {written:?} uses the variable {name}, which is not set"
            ));
        };
        s.replace_range(pos..pos + len, value);
    }
    // SYMBOL:rest (not a Windows drive letter)
    if let Some(colon) = s.find(':') {
        let sym = &s[..colon];
        if sym.len() > 1 && sym.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            let found = symbols.get(sym).or_else(|| {
                symbols
                    .iter()
                    .find(|(k, _)| k.eq_ignore_ascii_case(sym))
                    .map(|(_, v)| v)
            });
            let Some(base) = found else {
                return Err(format!(
                    "INCLUDE path {written:?} uses the logical symbol {sym}, which is not defined (set the environment variable {sym} to its directory)"
                ));
            };
            let rest = s[colon + 1..].to_string();
            s = Path::new(base).join(rest).display().to_string();
        }
    }
    let p = PathBuf::from(&s);
    Ok(if p.is_absolute() { p } else { dir.join(p) })
}

fn reader(opts: &ReadOptions, main_dir: PathBuf) -> Reader<'_> {
    Reader {
        opts,
        model: Model::new(DeckFormat::Bdf, opts.units),
        errors: Vec::new(),
        more: 0,
        section: Section::Executive,
        stack: Vec::new(),
        ended: false,
        in_part: false,
        main_dir,
    }
}

/// After all cards: scale to SI, check references, resolve positions.
fn finish(mut r: Reader) -> Result<Model, ReadError> {
    if r.errors.is_empty() {
        r.model.scale_to_si();
        let mut problems = r.model.check_references();
        problems.extend(r.model.resolve_geometry());
        if r.opts.partial {
            // a fragment: what it refers to outside itself, summed up
            if !problems.is_empty() {
                let first: Vec<String> = problems
                    .iter()
                    .take(3)
                    .map(|p| p.render(&r.model.sources))
                    .collect();
                r.model.warnings.push(format!(
                    "{} references to cards outside this fragment, the first: {}{}",
                    problems.len(),
                    first.join("; "),
                    if problems.len() > 3 { "; ..." } else { "" }
                ));
            }
            problems.clear();
        }
        for p in problems {
            r.error(p);
        }
    }
    if !r.errors.is_empty() {
        return Err(ReadError {
            sources: r.model.sources,
            diagnostics: r.errors,
            more: r.more,
        });
    }
    Ok(r.model)
}

/// Reads a Nastran deck (its INCLUDEs too) into a model in SI, resolved and checked.
pub fn read_bdf(path: &Path, opts: &ReadOptions) -> Result<Model, ReadError> {
    let mut r = reader(
        opts,
        path.parent().map(Path::to_path_buf).unwrap_or_default(),
    );
    r.read_file(path, None);
    finish(r)
}

/// Reads a deck held in memory (tests, fuzzing). `name` is used in messages; INCLUDE
/// paths are relative to the current directory.
pub fn read_bdf_bytes(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<Model, ReadError> {
    let mut r = reader(opts, PathBuf::new());
    if !has_bulk_marker(bytes) {
        r.section = Section::Bulk;
    }
    let id = r
        .model
        .sources
        .add(SourceFile::new(PathBuf::from(name), bytes.to_vec()));
    let mut raw = RawCard::default();
    r.read_chunk(bytes, 0, id, Path::new(name), LexState::default(), &mut raw);
    finish(r)
}
