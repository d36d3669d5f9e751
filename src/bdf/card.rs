//! Typed field readers over a lexed card.
//!
//! Each reader names the field (`integer(3, "G1")`) so that an error says which field of
//! which card is wrong, what was expected and what was found.

use super::lexer::{Field, Lexer, RawCard};
use super::number::{Number, parse_number};
use crate::model::{Id, IdRange};

/// A field that does not hold what its card needs.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// Field index (0 = card name; 1–8 first line; 9–16 first continuation ...).
    pub index: usize,
    /// The field's name in the card's documentation (`G1`, `RHO`, ...).
    pub name: &'static str,
    /// What was expected and what was found.
    pub message: String,
    /// Byte offset of the field (or of the card, when the field is absent).
    pub offset: u32,
    /// Whether `offset` points into the file (false for replicated fields).
    pub in_file: bool,
}

/// A card with its file, ready for typed reads.
pub struct Card<'a> {
    raw: &'a RawCard,
    lexer: &'a Lexer<'a>,
}

/// Result of a field read.
pub type FieldResult<T> = Result<T, FieldError>;

impl<'a> Card<'a> {
    /// Wraps a lexed card.
    pub fn new(raw: &'a RawCard, lexer: &'a Lexer<'a>) -> Card<'a> {
        Card { raw, lexer }
    }

    /// Upper-case name.
    pub fn name(&self) -> &str {
        &self.raw.name
    }

    /// Number of fields (the name included; trailing blanks dropped).
    pub fn len(&self) -> usize {
        self.raw.fields.len()
    }

    /// True if the card has only its name.
    pub fn is_empty(&self) -> bool {
        self.raw.fields.len() <= 1
    }

    fn field(&self, i: usize) -> Option<Field> {
        self.raw.fields.get(i).copied()
    }

    /// Trimmed text of field `i` (empty if blank or absent).
    #[inline]
    pub fn text(&self, i: usize) -> &[u8] {
        match self.field(i) {
            Some(f) => self.lexer.text(self.raw, f),
            None => &[],
        }
    }

    /// Trimmed text of field `i` as a string (lossy for non-UTF-8).
    pub fn text_string(&self, i: usize) -> String {
        String::from_utf8_lossy(self.text(i)).into_owned()
    }

    /// True if field `i` is blank or absent.
    pub fn is_blank(&self, i: usize) -> bool {
        self.text(i).is_empty()
    }

    /// Every field after the name, as text (for writing back).
    pub fn raw_fields(&self) -> Vec<Box<str>> {
        (1..self.len())
            .map(|i| self.text_string(i).into_boxed_str())
            .collect()
    }

    /// An error about field `i`.
    pub fn error(&self, i: usize, name: &'static str, message: String) -> FieldError {
        let (offset, in_file) = match self.field(i) {
            Some(f) if !f.owned && f.end > f.start => (f.start, true),
            Some(f) if f.owned => (self.raw.start, false),
            _ => (self.raw.start, true),
        };
        // a fixed-format value written wider than its columns runs into the next field:
        // the two touch, with no blank between them
        let touches = |a: Option<Field>, b: Option<Field>| match (a, b) {
            (Some(a), Some(b)) => {
                !a.owned && !b.owned && a.end > a.start && b.end > b.start && a.end == b.start
            }
            _ => false,
        };
        let message = if i > 1 && touches(self.field(i - 1), self.field(i)) {
            format!(
                "{message} (field {} runs into it: is a value wider than its columns?)",
                i - 1
            )
        } else if touches(self.field(i), self.field(i + 1)) {
            format!(
                "{message} (it runs into field {}: is a value wider than its columns?)",
                i + 1
            )
        } else {
            message
        };
        FieldError {
            index: i,
            name,
            message,
            offset,
            in_file,
        }
    }

    fn found(&self, i: usize) -> String {
        let t = self.text(i);
        if t.is_empty() {
            "a blank field".to_string()
        } else {
            crate::source::quoted(t)
        }
    }

    /// Field `i` as a number, `None` if blank; an error if it is text.
    pub fn number(&self, i: usize, name: &'static str) -> FieldResult<Option<Number>> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        parse_number(t).map(Some).ok_or_else(|| {
            self.error(
                i,
                name,
                format!("expected a number, found {}", self.found(i)),
            )
        })
    }

    /// A required integer.
    pub fn integer(&self, i: usize, name: &'static str) -> FieldResult<i64> {
        match self.number(i, name) {
            Ok(Some(Number::Int(v))) => Ok(v),
            Ok(Some(Number::Real(_))) => Err(self.error(
                i,
                name,
                format!("expected an integer, found {}", self.found(i)),
            )),
            Ok(None) => Err(self.error(i, name, "expected an integer, found a blank field".into())),
            Err(_) => Err(self.error(
                i,
                name,
                format!("expected an integer, found {}", self.found(i)),
            )),
        }
    }

    /// An integer with a default for a blank field.
    pub fn integer_or(&self, i: usize, name: &'static str, default: i64) -> FieldResult<i64> {
        if self.is_blank(i) {
            Ok(default)
        } else {
            self.integer(i, name)
        }
    }

    /// A required id: an integer from 1 to 2³¹−1 (0 allowed when `zero_ok`).
    fn id_checked(&self, i: usize, name: &'static str, zero_ok: bool) -> FieldResult<Id> {
        let v = self.integer(i, name)?;
        let min = if zero_ok { 0 } else { 1 };
        if v < min || v > i32::MAX as i64 {
            let what = if zero_ok {
                "a non-negative id"
            } else {
                "a positive id"
            };
            return Err(self.error(i, name, format!("expected {what}, found {v}")));
        }
        Ok(v as Id)
    }

    /// A required positive id.
    #[inline]
    pub fn id(&self, i: usize, name: &'static str) -> FieldResult<Id> {
        match super::number::small_unsigned(self.text(i)) {
            Some(v) if v > 0 => Ok(v),
            _ => self.id_checked(i, name, false),
        }
    }

    /// A non-negative id, `default` when blank (0 meaning "none" or "basic").
    #[inline]
    pub fn id_or(&self, i: usize, name: &'static str, default: Id) -> FieldResult<Id> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(default);
        }
        match super::number::small_unsigned(t) {
            Some(v) => Ok(v),
            None => self.id_checked(i, name, true),
        }
    }

    /// A required real. An integer is an error, as in Nastran.
    #[inline]
    pub fn real(&self, i: usize, name: &'static str) -> FieldResult<f64> {
        if let Some(Number::Real(v)) = super::number::parse_number(self.text(i)) {
            return Ok(v);
        }
        self.real_slow(i, name)
    }

    #[cold]
    fn real_slow(&self, i: usize, name: &'static str) -> FieldResult<f64> {
        match self.number(i, name) {
            Ok(Some(Number::Real(v))) => Ok(v),
            Ok(Some(Number::Int(_))) => Err(self.error(
                i,
                name,
                format!(
                    "expected a real, found the integer {} (write it with a decimal point)",
                    self.found(i)
                ),
            )),
            Ok(None) => Err(self.error(i, name, "expected a real, found a blank field".into())),
            Err(_) => Err(self.error(i, name, format!("expected a real, found {}", self.found(i)))),
        }
    }

    /// A real with a default for a blank field.
    #[inline]
    pub fn real_or(&self, i: usize, name: &'static str, default: f64) -> FieldResult<f64> {
        if self.is_blank(i) {
            Ok(default)
        } else {
            self.real(i, name)
        }
    }

    /// A real, `None` when blank.
    pub fn real_opt(&self, i: usize, name: &'static str) -> FieldResult<Option<f64>> {
        if self.is_blank(i) {
            Ok(None)
        } else {
            self.real(i, name).map(Some)
        }
    }

    /// Text (upper case) or `None` when blank; an error if it is a number.
    pub fn string_opt(&self, i: usize, name: &'static str) -> FieldResult<Option<String>> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        if !t[0].is_ascii_alphabetic() {
            return Err(self.error(i, name, format!("expected a word, found {}", self.found(i))));
        }
        Ok(Some(String::from_utf8_lossy(t).to_ascii_uppercase()))
    }

    /// Component digits (`123456` style), `None` when blank.
    pub fn components_opt(&self, i: usize, name: &'static str) -> FieldResult<Option<String>> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        if !t.iter().all(|b| (b'0'..=b'6').contains(b)) {
            return Err(self.error(
                i,
                name,
                format!("expected component digits 1-6, found {}", self.found(i)),
            ));
        }
        Ok(Some(String::from_utf8_lossy(t).into_owned()))
    }

    /// A list of ids from field `first` on, with `THRU` ranges (`1 THRU 10`), as
    /// inclusive ranges (a single id is a range of one).
    pub fn id_list(&self, first: usize, name: &'static str) -> FieldResult<Vec<IdRange>> {
        let mut out: Vec<IdRange> = Vec::new();
        let mut i = first;
        while i < self.len() {
            if self.is_blank(i) {
                i += 1;
                continue;
            }
            if self.text(i).eq_ignore_ascii_case(b"THRU") {
                let Some(last) = out.last_mut().filter(|r| r.first == r.last) else {
                    return Err(self.error(i, name, "THRU with no single id before it".into()));
                };
                let hi = self.id(i + 1, name)?;
                if hi < last.first {
                    return Err(self.error(
                        i + 1,
                        name,
                        format!("THRU range ends at {hi}, below its start {}", last.first),
                    ));
                }
                last.last = hi;
                i += 2;
                continue;
            }
            let id = self.id(i, name)?;
            out.push(IdRange {
                first: id,
                last: id,
            });
            i += 1;
        }
        Ok(out)
    }
}
