//! Reading a Nastran deck: sections, INCLUDE, cards, then resolution and checks.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::card::Card;
use super::cards::read_card;
use super::lexer::{Item, Lexer, RawCard};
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
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            units: UnitSystem::M_KG_S,
            symbols: HashMap::new(),
            max_include_depth: 32,
            max_errors: 100,
            partial: false,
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
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => {
                let msg = format!("cannot read {}: {e}", path.display());
                match include {
                    Some(sp) => self.error(Diagnostic::at(sp, msg).with_card("INCLUDE")),
                    None => self.error(Diagnostic::file(path, e.to_string())),
                }
                return;
            }
        };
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
            .add(SourceFile::new(path.to_path_buf(), Vec::new()));
        if include.is_none() && !has_bulk_marker(&bytes) {
            // a bare bulk-data file (an include fragment or a punch file)
            self.section = Section::Bulk;
        }
        self.read_bytes(&bytes, id, path);
        self.model.sources.set_bytes(id, bytes);
        self.stack.pop();
    }

    fn read_bytes(&mut self, bytes: &[u8], id: FileId, path: &Path) {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut lexer = Lexer::new(bytes);
        let mut raw = RawCard::default();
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
                    let span = Span::new(id, line.start, line.end);
                    self.include(&original, &dir, span);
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
            match lexer.next_item(&mut raw) {
                Ok(None) => break,
                Ok(Some(Item::Card)) if self.in_part => {
                    *self
                        .model
                        .unsupported
                        .entry(format!("{} (in BEGIN SUPER)", raw.name))
                        .or_insert(0) += 1;
                }
                Ok(Some(Item::Card)) => {
                    let card = Card::new(&raw, &lexer);
                    let span = Span::new(id, raw.start as usize, raw.end as usize);
                    match read_card(&card, span, &mut self.model) {
                        Ok(true) => {}
                        Ok(false) => {
                            let name = card.name();
                            if (name.starts_with('P') || name.starts_with("MAT"))
                                && let Ok(pid) = card.id(1, "ID")
                            {
                                self.model.foreign.insert(pid, name.to_string());
                            }
                            *self.model.unsupported.entry(name.to_string()).or_insert(0) += 1
                        }
                        Err(fe) => {
                            let at = if fe.in_file { fe.offset } else { raw.start };
                            let mut d = Diagnostic::at(
                                Span::new(id, at as usize, at as usize + 1),
                                fe.message,
                            )
                            .with_card(card.name());
                            d.field = Some((fe.index, fe.name.to_string()));
                            self.error(d);
                        }
                    }
                }
                Ok(Some(Item::Include { path, start, end })) => {
                    self.include(&path, &dir, Span::new(id, start as usize, end as usize));
                }
                Ok(Some(Item::EndData { .. })) => self.ended = true,
                Ok(Some(Item::Begin { part, start })) => {
                    if part && !self.in_part {
                        let line = bytes[..start as usize]
                            .iter()
                            .filter(|&&b| b == b'\n')
                            .count()
                            + 1;
                        self.model.warnings.push(format!(
                            "{}:{line}: the cards after this BEGIN line belong to a part superelement or auxiliary model; they are counted, not read",
                            path.display()
                        ));
                    }
                    self.in_part = part;
                }
                Err(e) => self.error(Diagnostic::at(
                    Span::new(id, e.offset as usize, e.offset as usize + 1),
                    e.message,
                )),
            }
        }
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

/// True if the file has a `BEGIN BULK` (or `BEGIN SUPER`) line, so it starts with
/// executive control.
fn has_bulk_marker(bytes: &[u8]) -> bool {
    bytes.split(|&b| b == b'\n').any(|l| {
        let t: Vec<u8> = l
            .iter()
            .skip_while(|b| **b == b' ' || **b == b'\t')
            .take(12)
            .map(|b| b.to_ascii_uppercase())
            .collect();
        t.starts_with(b"BEGIN")
            && (t.windows(4).any(|w| w == b"BULK") || t.windows(5).any(|w| w == b"SUPER"))
    })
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
        let problems = r.model.check_references();
        let mut problems = if r.opts.partial {
            for p in problems {
                let text = p.render(&r.model.sources);
                r.model.warnings.push(text);
            }
            Vec::new()
        } else {
            problems
        };
        if problems.is_empty() {
            let geometry = r.model.resolve_geometry();
            if r.opts.partial {
                let texts: Vec<String> = geometry
                    .iter()
                    .map(|p| p.render(&r.model.sources))
                    .collect();
                r.model.warnings.extend(texts);
            } else {
                problems.extend(geometry);
            }
        }
        for p in problems {
            r.error(p);
        }
    }
    if !r.errors.is_empty() {
        r.model.sources.index_lines();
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
        .add(SourceFile::new(PathBuf::from(name), Vec::new()));
    r.read_bytes(bytes, id, Path::new(name));
    r.model.sources.set_bytes(id, bytes.to_vec());
    finish(r)
}
