//! Splitting an Abaqus input file into keyword lines and data lines.
//!
//! A line starting with `**` is a comment; one starting with `*` is a keyword line, and a
//! keyword line ending with a comma continues on the next line. Other non-blank lines are
//! data lines: fields separated by commas, blanks around them ignored. Keywords and
//! parameter names are case-insensitive (kept upper-cased here, inner blanks single);
//! parameter values are kept as written, without surrounding quotes.

use crate::source::{FileId, Span};

/// A field of a data line or a parameter value.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The text, blanks trimmed, quotes removed.
    pub text: String,
    /// Where it is.
    pub span: Span,
}

/// `KEY` or `KEY=value` on a keyword line.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Upper-cased name, inner blanks single (`REF NODE`).
    pub key: String,
    /// The value as written, if any.
    pub value: Option<Field>,
    /// Where the parameter is.
    pub span: Span,
}

/// A keyword line with its parameters (continuation lines joined).
#[derive(Debug, Clone, PartialEq)]
pub struct Keyword {
    /// Upper-cased keyword without the star, inner blanks single (`SHELL SECTION`).
    pub name: String,
    /// Parameters in order.
    pub params: Vec<Param>,
    /// The keyword itself.
    pub span: Span,
}

impl Keyword {
    /// The parameter `key` (upper case), if present.
    pub fn param(&self, key: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.key == key)
    }

    /// The value of `key`, if present with a value.
    pub fn value(&self, key: &str) -> Option<&Field> {
        self.param(key).and_then(|p| p.value.as_ref())
    }

    /// True if the parameter is present (with or without a value).
    pub fn has(&self, key: &str) -> bool {
        self.param(key).is_some()
    }
}

/// A data line.
#[derive(Debug, Clone, PartialEq)]
pub struct DataLine {
    /// Its fields (empty ones kept as empty text).
    pub fields: Vec<Field>,
    /// The whole line.
    pub span: Span,
    /// True if it ended with a comma (an element's node list continues on the next line).
    pub continues: bool,
}

/// One logical line.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    /// A keyword line.
    Keyword(Keyword),
    /// A data line.
    Data(DataLine),
}

/// The keywords, parameter names and parameter values of more than one word that the
/// reader knows, as it spells them.
const SPACED: &[&str] = &[
    "BEAM GENERAL SECTION",
    "BEAM SECTION",
    "BOTTOM SURFACE",
    "END ASSEMBLY",
    "END INSTANCE",
    "END PART",
    "END STEP",
    "MASS PER AREA",
    "MASS PER LENGTH",
    "MASS PER UNIT AREA",
    "MASS PER UNIT LENGTH",
    "MASS PER UNIT VOLUME",
    "MASS PER VOLUME",
    "MASS PROPORTIONAL",
    "MEMBRANE SECTION",
    "MIDDLE SURFACE",
    "NONSTRUCTURAL MASS",
    "PIN NSET",
    "REF NODE",
    "RIGID BODY",
    "ROTARY INERTIA",
    "SHELL GENERAL SECTION",
    "SHELL SECTION",
    "SOLID SECTION",
    "TIE NSET",
    "TOP SURFACE",
    "TOTAL MASS",
];

/// Normalises a keyword, parameter name or parameter value: upper case, and blanks do
/// not matter (Abaqus ignores them): `*ENDSTEP`, `*End Step` and `*END  STEP` are all
/// `END STEP`, `REFNODE` is `REF NODE`. A name the reader does not know keeps its words
/// with single blanks between them (as `seaload info` lists it).
pub fn normalise(s: &str) -> String {
    let squeezed: String = s
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| c.to_ascii_uppercase())
        .collect();
    if let Some(known) = SPACED
        .iter()
        .find(|k| k.bytes().filter(|b| *b != b' ').eq(squeezed.bytes()))
    {
        return (*known).to_string();
    }
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_ascii_uppercase()
}

/// Splits `text` (starting at byte `base` of its file) at commas outside double quotes,
/// giving each piece trimmed, unquoted, with its span.
fn split_fields(text: &str, base: usize, file: FileId) -> Vec<Field> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut start = 0;
    let mut quoted = false;
    for i in 0..=bytes.len() {
        let end = i == bytes.len();
        if !end && bytes[i] == b'"' {
            quoted = !quoted;
        }
        if end || (bytes[i] == b',' && !quoted) {
            let raw = &text[start..i];
            let lead = raw.len() - raw.trim_start().len();
            let t = raw.trim();
            let (s, e) = (base + start + lead, base + start + lead + t.len());
            let t = t
                .strip_prefix('"')
                .and_then(|x| x.strip_suffix('"'))
                .unwrap_or(t);
            out.push(Field {
                text: t.to_string(),
                span: Span::new(file, s, e.max(s)),
            });
            start = i + 1;
        }
    }
    out
}

fn parse_params(fields: Vec<Field>, file: FileId) -> Vec<Param> {
    fields
        .into_iter()
        .filter(|f| !f.text.is_empty())
        .map(|f| match f.text.find('=') {
            Some(eq) => {
                let key = normalise(&f.text[..eq]);
                let v = &f.text[eq + 1..];
                let lead = v.len() - v.trim_start().len();
                let vt = v.trim();
                let vs = f.span.start as usize + eq + 1 + lead;
                let vt = vt
                    .strip_prefix('"')
                    .and_then(|x| x.strip_suffix('"'))
                    .unwrap_or(vt);
                Param {
                    key,
                    value: Some(Field {
                        text: vt.to_string(),
                        span: Span::new(file, vs, vs + vt.len()),
                    }),
                    span: f.span,
                }
            }
            None => Param {
                key: normalise(&f.text),
                value: None,
                span: f.span,
            },
        })
        .collect()
}

/// The logical lines of a file.
pub fn lines(bytes: &[u8], file: FileId) -> Vec<Line> {
    let text = String::from_utf8_lossy(bytes);
    let mut out: Vec<Line> = Vec::new();
    let mut pos = 0usize;
    // a keyword line that ended with a comma: its parameters continue
    let mut open_keyword = false;
    for raw in text.split_inclusive('\n') {
        let base = pos;
        pos += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let trimmed = line.trim_start();
        if trimmed.starts_with("**") {
            continue;
        }
        if trimmed.trim().is_empty() {
            open_keyword = false;
            continue;
        }
        let lead = line.len() - trimmed.len();
        if open_keyword && !trimmed.starts_with('*') {
            let fields = split_fields(line, base, file);
            open_keyword = line.trim_end().ends_with(',');
            if let Some(Line::Keyword(k)) = out.last_mut() {
                k.params.extend(parse_params(fields, file));
            }
            continue;
        }
        if let Some(rest) = trimmed.strip_prefix('*') {
            let start = base + lead + 1;
            let (name_part, params_part, params_at) = match rest.find(',') {
                Some(c) => (&rest[..c], &rest[c + 1..], start + c + 1),
                None => (rest, "", start + rest.len()),
            };
            let name = normalise(name_part);
            let params = if params_part.is_empty() {
                Vec::new()
            } else {
                parse_params(split_fields(params_part, params_at, file), file)
            };
            open_keyword = rest.trim_end().ends_with(',');
            out.push(Line::Keyword(Keyword {
                name,
                params,
                span: Span::new(file, base + lead, start + name_part.trim_end().len()),
            }));
        } else {
            open_keyword = false;
            let mut fields = split_fields(line, base, file);
            let continues = line.trim_end().ends_with(',');
            if continues {
                fields.pop();
            }
            out.push(Line::Data(DataLine {
                fields,
                span: Span::new(file, base + lead, base + line.len()),
                continues,
            }));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kw(l: &Line) -> &Keyword {
        match l {
            Line::Keyword(k) => k,
            _ => panic!("not a keyword: {l:?}"),
        }
    }

    #[test]
    fn keywords_params_continuations_and_comments() {
        let text = b"** a comment\n*Element, type=S4R,\n  ELSET=\"Hull plates\"\n1, 1, 2,\n 3, 4\n*heading\n";
        let ls = lines(text, FileId(0));
        assert_eq!(ls.len(), 4);
        let k = kw(&ls[0]);
        assert_eq!(k.name, "ELEMENT");
        assert_eq!(k.value("TYPE").unwrap().text, "S4R");
        assert_eq!(k.value("ELSET").unwrap().text, "Hull plates");
        match &ls[1] {
            Line::Data(d) => {
                assert!(d.continues);
                assert_eq!(d.fields.len(), 3);
                assert_eq!(d.fields[2].text, "2");
                assert_eq!(
                    d.fields[2].span.start as usize,
                    text.iter().position(|&b| b == b'2').unwrap()
                );
            }
            _ => panic!(),
        }
        assert_eq!(kw(&ls[3]).name, "HEADING");
    }

    #[test]
    fn spaced_names_and_valueless_params() {
        let ls = lines(
            b"*Rigid  Body, ref node = 7, tie nset=T\n*NSET, NSET=A, GENERATE\n",
            FileId(0),
        );
        let k = kw(&ls[0]);
        assert_eq!(k.name, "RIGID BODY");
        assert_eq!(k.value("REF NODE").unwrap().text, "7");
        assert!(kw(&ls[1]).has("GENERATE"));
    }
}
