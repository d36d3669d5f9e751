//! From the bytes of one file to logical bulk-data cards.
//!
//! A card is a first line and its continuation lines. Each physical line is read in its
//! own format: free field when it holds a comma, otherwise fixed small field (8-column
//! fields) or, when its first field ends in or starts with `*`, large field (16-column
//! data fields). Tabs advance to the next multiple of 8 columns. Text after `$` is a
//! comment; columns past 80 are ignored. A line continues the card above when its first
//! field starts with `+` or `*`, or is blank; comment lines between them are skipped.
//!
//! Fields are numbered as in pyNastran: 0 is the card name, 1–8 the data fields of the
//! first line, 9–16 those of the first continuation, and so on (two large-field lines
//! make one small-field line). Fields are byte ranges into the file; the replication
//! shorthand (`=`, `==`, `*x`, `=n`) produces fields with text of their own.

use super::number::{Number, parse_number};

/// One field of a card: a trimmed byte range, in the file or in the card's own buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Field {
    /// First byte.
    pub start: u32,
    /// One past the last byte (`start == end` for a blank field).
    pub end: u32,
    /// True when the range is in [`RawCard::owned`] rather than in the file.
    pub owned: bool,
}

/// A logical card of one file.
#[derive(Debug, Clone, Default)]
pub struct RawCard {
    /// Fields, 0 = the name (without `*`).
    pub fields: Vec<Field>,
    /// Byte offset of the card's first line in the file.
    pub start: u32,
    /// Byte offset of the end of the card's last line.
    pub end: u32,
    /// Text of replicated fields.
    pub owned: Vec<u8>,
    /// Upper-case card name.
    pub name: String,
}

/// What the lexer found next in the bulk data.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A card (in the buffer passed in).
    Card,
    /// `INCLUDE 'path'`: the path text, and the byte range of the statement.
    Include {
        /// The path as written (quotes removed, split lines joined).
        path: String,
        /// First byte of the statement.
        start: u32,
        /// End of the statement.
        end: u32,
    },
    /// `ENDDATA`.
    EndData {
        /// Its byte offset.
        start: u32,
    },
    /// A `BEGIN ...` line inside bulk data: a part superelement or auxiliary model
    /// section starts (`part`), or a plain `BEGIN BULK` repeats.
    Begin {
        /// True for `BEGIN SUPER`, `BEGIN BULK SUPER=n`, `BEGIN AUXMODEL`, `BEGIN MODULE`.
        part: bool,
        /// Its byte offset.
        start: u32,
    },
}

/// A lexical error at a byte offset.
#[derive(Debug, Clone, PartialEq)]
pub struct LexError {
    /// Byte offset.
    pub offset: u32,
    /// What went wrong.
    pub message: String,
}

/// What a lexer carries from one chunk of a file to the next (replication).
#[derive(Debug, Default)]
pub struct LexState {
    last_repl: Vec<ReplField>,
}

/// Line-by-line reader over one file's bytes (or a chunk of them that ends at the start
/// of a card).
pub struct Lexer<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Increments of the last replication line, for `=n` repeats.
    last_repl: Vec<ReplField>,
    /// An `=n` repeat under way: its line and how many cards it has still to make (one
    /// per call, so that `=1000000` costs no memory).
    repeat: Option<(Line, usize)>,
    /// A line looked at but not consumed, with the offset after it.
    peeked: Option<(Line, usize)>,
}

#[derive(Debug, Clone)]
enum ReplField {
    Same,
    Blank,
    Incr(Number),
    Value(Vec<u8>),
}

/// One physical line: byte range without the line end.
#[derive(Debug, Clone, Copy)]
pub struct Line {
    /// First byte.
    pub start: usize,
    /// End of the content (before `\r\n`).
    pub end: usize,
    /// End of the text before a `$` comment (`end` when there is none).
    pub code_end: usize,
    /// True when the text before the comment holds a comma (free field).
    pub comma: bool,
}

fn trim(bytes: &[u8], mut s: usize, mut e: usize) -> (usize, usize) {
    // right-aligned fields start with runs of blanks: skip them eight at a time
    const BLANKS: u64 = u64::from_ne_bytes([b' '; 8]);
    while s + 8 <= e && u64::from_ne_bytes(bytes[s..s + 8].try_into().expect("8 bytes")) == BLANKS {
        s += 8;
    }
    while s < e && (bytes[s] == b' ' || bytes[s] == b'\t') {
        s += 1;
    }
    while e > s && (bytes[e - 1] == b' ' || bytes[e - 1] == b'\t' || bytes[e - 1] == b'\r') {
        e -= 1;
    }
    (s, e)
}

/// [`trim`] for a line known to hold no tab: blanks only (and a `\r` at the end).
fn trim_spaces(bytes: &[u8], mut s: usize, mut e: usize) -> (usize, usize) {
    while s < e && bytes[s] == b' ' {
        s += 1;
    }
    while e > s && (bytes[e - 1] == b' ' || bytes[e - 1] == b'\r') {
        e -= 1;
    }
    (s, e)
}

/// True if `b` starts with `word` case-insensitively.
fn starts_with_ci(b: &[u8], word: &[u8]) -> bool {
    b.len() >= word.len() && b[..word.len()].eq_ignore_ascii_case(word)
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Lexer<'a> {
        Lexer {
            bytes,
            pos: 0,
            last_repl: Vec::new(),
            repeat: None,
            peeked: None,
        }
    }

    /// A lexer over `bytes` that goes on from an earlier chunk's state.
    pub fn with_state(bytes: &'a [u8], state: LexState) -> Lexer<'a> {
        Lexer {
            bytes,
            pos: 0,
            last_repl: state.last_repl,
            repeat: None,
            peeked: None,
        }
    }

    /// The state to hand to the lexer of the next chunk.
    pub fn into_state(self) -> LexState {
        LexState {
            last_repl: self.last_repl,
        }
    }

    /// Makes `card` independent of this lexer's bytes (its fields get text of their own),
    /// so that the next chunk can replicate it.
    pub fn detach(&self, card: &mut RawCard) {
        if card.fields.iter().all(|f| f.owned || f.start == f.end) {
            return;
        }
        let mut owned = std::mem::take(&mut card.owned);
        for f in card.fields.iter_mut() {
            if !f.owned {
                let s = owned.len() as u32;
                owned.extend_from_slice(&self.bytes[f.start as usize..f.end as usize]);
                *f = Field {
                    start: s,
                    end: owned.len() as u32,
                    owned: true,
                };
            }
        }
        card.owned = owned;
    }

    /// The file's bytes.
    pub fn bytes(&self) -> &'a [u8] {
        self.bytes
    }

    /// The next physical line, comments included.
    pub fn next_line(&mut self) -> Option<Line> {
        if let Some((line, next)) = self.peeked.take() {
            self.pos = next;
            return Some(line);
        }
        let (line, next) = self.scan_line(self.pos)?;
        self.pos = next;
        Some(line)
    }

    /// The line starting at `start` and the offset of the next one.
    fn scan_line(&self, start: usize) -> Option<(Line, usize)> {
        let b = self.bytes;
        if start >= b.len() {
            return None;
        }
        // one scan for the line end, a comment and a comma (what makes it free field)
        let mut code_end = None;
        let mut comma = false;
        let mut at = start;
        let nl = loop {
            // after the first comma only the end and a comment matter
            let hit = if comma {
                memchr::memchr2(b'\n', b'$', &b[at..])
            } else {
                memchr::memchr3(b'\n', b'$', b',', &b[at..])
            };
            match hit {
                None => break None,
                Some(i) => {
                    let p = at + i;
                    match b[p] {
                        b'\n' => break Some(p),
                        b'$' => {
                            code_end = Some(p);
                            break memchr::memchr(b'\n', &b[p..]).map(|j| p + j);
                        }
                        _ => {
                            comma = true;
                            at = p + 1;
                        }
                    }
                }
            }
        };
        let (end, next) = match nl {
            Some(p) => (p, p + 1),
            None => (b.len(), b.len()),
        };
        let end = if end > start && b[end - 1] == b'\r' {
            end - 1
        } else {
            end
        };
        let code_end = code_end.map_or(end, |c| c.min(end));
        Some((
            Line {
                start,
                end,
                code_end,
                comma,
            },
            next,
        ))
    }

    /// The next line without consuming it.
    fn peek_line(&mut self) -> Option<Line> {
        if self.peeked.is_none() {
            self.peeked = self.scan_line(self.pos);
        }
        self.peeked.map(|p| p.0)
    }

    /// The content of a line before any `$` comment.
    fn content(&self, line: Line) -> Line {
        Line {
            end: line.code_end,
            ..line
        }
    }

    fn is_blank(&self, l: Line) -> bool {
        self.bytes[l.start..l.end]
            .iter()
            .all(|&b| b == b' ' || b == b'\t')
    }

    /// True if this content line continues the previous card.
    fn is_continuation(&self, l: Line) -> bool {
        let b = &self.bytes[l.start..l.end];
        match b.first() {
            Some(b'+') | Some(b'*') | Some(b',') => true,
            Some(_) => {
                // blank first field (8 columns, a tab counts to column 8)
                let mut col = 0;
                for &c in b {
                    match c {
                        b' ' => col += 1,
                        b'\t' => col = (col / 8 + 1) * 8,
                        _ => return false,
                    }
                    if col >= 8 {
                        return true;
                    }
                }
                false
            }
            None => false,
        }
    }

    /// Splits one content line into its marker/name field and data fields, appended to
    /// `out` (padded to whole logical lines). Returns the first field's range.
    fn split_line(&self, l: Line, out: &mut Vec<Field>) -> (usize, usize) {
        let b = self.bytes;
        let text = &b[l.start..l.end];
        let field = |(s, e): (usize, usize)| Field {
            start: s as u32,
            end: e as u32,
            owned: false,
        };
        // one scan finds what decides the format: a comma (free field) or a tab
        if l.comma {
            // free field: the head, then data fields straight into `out`
            let before = out.len();
            let first = memchr::memchr(b',', text).unwrap_or(text.len());
            let head = trim(b, l.start, l.start + first);
            let mut seg_start = l.start + first + 1;
            for (k, &ch) in text[first + 1..].iter().enumerate() {
                if ch == b',' {
                    let end = l.start + first + 1 + k;
                    out.push(field(trim(b, seg_start, end)));
                    seg_start = end + 1;
                }
            }
            out.push(field(trim(b, seg_start, l.end)));
            let large = b[head.0..head.1].contains(&b'*');
            let per_line = if large { 4 } else { 8 };
            // a line of exactly 10 fields (6 for large) ends with a continuation marker
            if out.len() - before == per_line + 1 {
                out.pop();
            }
            pad(out, before, per_line);
            return head;
        }
        let large = text[..text.len().min(8)].contains(&b'*');
        let (width, count) = if large { (16usize, 4usize) } else { (8, 8) };
        let before = out.len();
        if memchr::memchr(b'\t', text).is_none() {
            // no tabs: columns are bytes
            let end = text.len().min(72);
            out.resize(before + count, Field::default());
            // fields past the end of the line stay blank
            let used = (end.saturating_sub(8)).div_ceil(width).min(count);
            for (k, slot) in out[before..before + used].iter_mut().enumerate() {
                let s = 8 + k * width;
                let e = (s + width).min(end);
                let (s, e) = trim_spaces(b, l.start + s, l.start + e);
                if s != e {
                    *slot = field((s, e));
                }
            }
            return trim_spaces(b, l.start, l.start + text.len().min(8));
        }
        // tabs: assign bytes to columns
        let mut ranges = [(usize::MAX, 0usize); 9];
        let mut col = 0usize;
        for (i, &c) in text.iter().enumerate() {
            let this = col;
            col = if c == b'\t' {
                (col / 8 + 1) * 8
            } else {
                col + 1
            };
            if this >= 72 {
                break;
            }
            if c == b' ' || c == b'\t' {
                continue;
            }
            let f = if this < 8 { 0 } else { 1 + (this - 8) / width };
            let r = &mut ranges[f];
            if r.0 == usize::MAX {
                r.0 = l.start + i;
            }
            r.1 = l.start + i + 1;
        }
        for r in ranges.iter().skip(1).take(count) {
            out.push(if r.0 == usize::MAX {
                Field::default()
            } else {
                field(*r)
            });
        }
        pad(out, before, count);
        if ranges[0].0 == usize::MAX {
            (l.start, l.start)
        } else {
            ranges[0]
        }
    }

    /// Reads the next bulk-data item. Blank and comment lines are skipped. `None` at the
    /// end of the file.
    pub fn next_item(&mut self, card: &mut RawCard) -> Result<Option<Item>, LexError> {
        if self.repeat.is_some() {
            self.repeat_once(card)?;
            return Ok(Some(Item::Card));
        }
        loop {
            let Some(line) = self.next_line() else {
                return Ok(None);
            };
            let c = self.content(line);
            if self.is_blank(c) {
                continue;
            }
            let text = &self.bytes[c.start..c.end];
            let lead = text
                .iter()
                .position(|&b| b != b' ' && b != b'\t')
                .unwrap_or(0);
            let t = &text[lead..];
            let keyword = matches!(t[0].to_ascii_uppercase(), b'I' | b'E' | b'B');
            if keyword
                && starts_with_ci(t, b"INCLUDE")
                && t.get(7)
                    .is_none_or(|&b| b == b' ' || b == b'\t' || b == b'\'' || b == b'"')
            {
                return self.include(line, c.start + lead + 7).map(Some);
            }
            if keyword && starts_with_ci(t, b"ENDDATA") {
                return Ok(Some(Item::EndData {
                    start: (c.start + lead) as u32,
                }));
            }
            if keyword
                && starts_with_ci(t, b"BEGIN")
                && t.get(5).is_some_and(|&b| b == b' ' || b == b'\t')
            {
                let up = t.to_ascii_uppercase();
                let has = |w: &[u8]| up.windows(w.len()).any(|x| x == w);
                let part = has(b"SUPER")
                    || has(b"AUXMODEL")
                    || has(b"MODULE")
                    || has(b"TRMC")
                    || has(b"ARBMODEL");
                return Ok(Some(Item::Begin {
                    part,
                    start: (c.start + lead) as u32,
                }));
            }
            if text[0] == b'=' {
                self.replicate(c, card)?;
                return Ok(Some(Item::Card));
            }
            if self.is_continuation(c) {
                return Err(LexError {
                    offset: c.start as u32,
                    message: "continuation line with no card before it".into(),
                });
            }
            card.fields.clear();
            card.owned.clear();
            card.start = line.start as u32;
            card.fields.push(Field::default());
            let (hs, he) = self.split_line(c, &mut card.fields);
            // the name without the large-field star
            let mut name_end = he;
            while name_end > hs && self.bytes[name_end - 1] == b'*' {
                name_end -= 1;
            }
            card.fields[0] = Field {
                start: hs as u32,
                end: name_end as u32,
                owned: false,
            };
            card.name.clear();
            match std::str::from_utf8(&self.bytes[hs..name_end]) {
                Ok(n) => card.name.push_str(n),
                Err(_) => card
                    .name
                    .push_str(&String::from_utf8_lossy(&self.bytes[hs..name_end])),
            }
            card.name.make_ascii_uppercase();
            if !self.bytes[hs..name_end]
                .first()
                .is_some_and(|b| b.is_ascii_alphabetic())
            {
                return Err(LexError {
                    offset: hs as u32,
                    message: format!(
                        "expected a card name in field 1, found {}",
                        crate::source::quoted(&self.bytes[hs..he])
                    ),
                });
            }
            if let Some(gap) = self.bytes[hs..name_end]
                .iter()
                .position(|&b| b == b' ' || b == b'\t')
            {
                let first: String = self.bytes[hs..hs + gap]
                    .iter()
                    .map(|b| b.to_ascii_uppercase() as char)
                    .collect();
                if !super::cards::is_supported(&first) {
                    // a card seaload does not read, written in a form of its own (DEQATN
                    // holds an equation): only its name matters, for the count
                    card.name = first;
                    card.fields.truncate(1);
                    card.fields[0] = Field {
                        start: hs as u32,
                        end: (hs + gap) as u32,
                        owned: false,
                    };
                    self.skip_continuations(card);
                    return Ok(Some(Item::Card));
                }
                return Err(LexError {
                    offset: (hs + gap) as u32,
                    message: format!(
                        "field 1 {:?} holds more than a card name: fixed-format fields are 8 columns wide (or separate fields with commas)",
                        String::from_utf8_lossy(&self.bytes[hs..name_end])
                    ),
                });
            }
            card.end = line.end as u32;
            self.read_continuations(card);
            // drop trailing blanks
            while card.fields.len() > 1 && card.fields.last().is_some_and(|f| f.start == f.end) {
                card.fields.pop();
            }
            return Ok(Some(Item::Card));
        }
    }

    /// Skips the continuation lines of a card whose fields are not read.
    fn skip_continuations(&mut self, card: &mut RawCard) {
        let keep = std::mem::take(&mut card.fields);
        self.read_continuations(card);
        card.fields = keep;
    }

    /// Appends the continuation lines that follow to `card`.
    fn read_continuations(&mut self, card: &mut RawCard) {
        {
            while let Some(next) = self.peek_line() {
                let nc = self.content(next);
                if self.is_blank(nc) {
                    // a comment-only line between continuations is skipped; a truly empty
                    // line ends the card
                    if nc.end == next.end {
                        break;
                    }
                    self.next_line();
                    continue;
                }
                if !self.is_continuation(nc) {
                    break;
                }
                self.next_line();
                self.split_line(nc, &mut card.fields);
                card.end = next.end as u32;
            }
        }
    }

    fn include(&mut self, line: Line, after: usize) -> Result<Item, LexError> {
        let b = self.bytes;
        let (mut s, e) = trim(b, after, self.content(line).end.max(after));
        let start = line.start as u32;
        if s >= e {
            return Err(LexError {
                offset: after as u32,
                message: "INCLUDE without a file name".into(),
            });
        }
        let quote = b[s];
        if quote != b'\'' && quote != b'"' {
            let path = String::from_utf8_lossy(&b[s..e]).into_owned();
            return Ok(Item::Include {
                path,
                start,
                end: line.end as u32,
            });
        }
        s += 1;
        let mut path = Vec::new();
        let mut seg = (s, line.end);
        loop {
            let text = &b[seg.0..seg.1];
            if let Some(i) = text.iter().position(|&c| c == quote) {
                path.extend_from_slice(&text[..i]);
                break;
            }
            let (ts, te) = trim(b, seg.0, seg.1);
            path.extend_from_slice(&b[ts..te]);
            match self.next_line() {
                Some(l) => {
                    let (ts, te) = trim(b, l.start, l.end);
                    seg = (ts, te);
                }
                None => {
                    return Err(LexError {
                        offset: s as u32 - 1,
                        message:
                            "INCLUDE file name is not closed by a quote before the end of the file"
                                .into(),
                    });
                }
            }
        }
        Ok(Item::Include {
            path: String::from_utf8_lossy(&path).into_owned(),
            start,
            end: self.pos as u32,
        })
    }

    /// Text of field `f` of `card`.
    pub fn text<'c>(&'c self, card: &'c RawCard, f: Field) -> &'c [u8] {
        if f.owned {
            &card.owned[f.start as usize..f.end as usize]
        } else {
            &self.bytes[f.start as usize..f.end as usize]
        }
    }

    /// Nastran's replication: `=` same as above, `==` the rest the same, `*x` above plus x,
    /// `=n` repeat the last replication n times. The card buffer holds the card above.
    fn replicate(&mut self, c: Line, card: &mut RawCard) -> Result<(), LexError> {
        if card.fields.is_empty() {
            return Err(LexError {
                offset: c.start as u32,
                message: "replication line (=) with no card before it".into(),
            });
        }
        let text = &self.bytes[c.start..c.end];
        let (ts, te) = trim(self.bytes, c.start, c.end);
        let whole = &self.bytes[ts..te];
        let repeat: Option<usize> =
            if !text.contains(&b',') && whole.len() > 1 && whole[0] == b'=' && whole[1] != b'=' {
                let digits: Vec<u8> = whole[1..]
                    .iter()
                    .copied()
                    .filter(|b| *b != b'(' && *b != b')')
                    .collect();
                std::str::from_utf8(&digits)
                    .ok()
                    .and_then(|s| s.trim().parse().ok())
            } else {
                None
            };
        if let Some(n) = repeat {
            if n > 10_000_000 {
                return Err(LexError {
                    offset: c.start as u32,
                    message: format!(
                        "repeat line asks for {n} cards, more than the 10,000,000 seaload accepts"
                    ),
                });
            }
            if self.last_repl.is_empty() {
                return Err(LexError {
                    offset: c.start as u32,
                    message: "repeat line (=n) with no replication line before it".into(),
                });
            }
            self.repeat = Some((c, n.max(1)));
            return self.repeat_once(card);
        }
        let ops: Vec<ReplField> = {
            let mut fields = Vec::new();
            self.split_line(c, &mut fields);
            let mut ops = vec![ReplField::Same];
            let mut rest_same = false;
            for f in fields {
                let t = &self.bytes[f.start as usize..f.end as usize];
                let op = if rest_same || t == b"==" {
                    rest_same = true;
                    ReplField::Same
                } else if t.is_empty() {
                    ReplField::Blank
                } else if t == b"=" {
                    ReplField::Same
                } else if t[0] == b'*' {
                    let inner: Vec<u8> = t[1..]
                        .iter()
                        .copied()
                        .filter(|b| *b != b'(' && *b != b')')
                        .collect();
                    match parse_number(&inner) {
                        Some(n) => ReplField::Incr(n),
                        None => {
                            return Err(LexError {
                                offset: f.start,
                                message: format!(
                                    "replication increment {:?} is not a number",
                                    String::from_utf8_lossy(t)
                                ),
                            });
                        }
                    }
                } else {
                    ReplField::Value(t.to_vec())
                };
                ops.push(op);
            }
            if rest_same {
                while ops.len() < card.fields.len() {
                    ops.push(ReplField::Same);
                }
            }
            ops
        };
        self.apply_replication(card, &ops, c)?;
        self.last_repl = ops;
        Ok(())
    }

    /// Makes the next card of an `=n` repeat under way (the last replication applied
    /// once more to the card above).
    fn repeat_once(&mut self, card: &mut RawCard) -> Result<(), LexError> {
        let Some((line, left)) = self.repeat.take() else {
            return Ok(());
        };
        let ops = std::mem::take(&mut self.last_repl);
        let made = self.apply_replication(card, &ops, line);
        self.last_repl = ops;
        // a repeat that fails once fails every time: it stops at the first error
        if made.is_ok() && left > 1 {
            self.repeat = Some((line, left - 1));
        }
        made
    }

    fn apply_replication(
        &self,
        card: &mut RawCard,
        ops: &[ReplField],
        c: Line,
    ) -> Result<(), LexError> {
        let mut owned = Vec::new();
        let mut fields = Vec::new();
        for (i, op) in ops.iter().enumerate() {
            let prev: Vec<u8> = card
                .fields
                .get(i)
                .map(|&f| self.text(card, f).to_vec())
                .unwrap_or_default();
            let new: Vec<u8> = match op {
                ReplField::Same => prev,
                ReplField::Blank => Vec::new(),
                ReplField::Value(v) => v.clone(),
                ReplField::Incr(inc) => {
                    let base = if prev.is_empty() {
                        Some(Number::Int(0))
                    } else {
                        parse_number(&prev)
                    };
                    match (base, inc) {
                        (Some(Number::Int(a)), Number::Int(b)) => match a.checked_add(*b) {
                            Some(v) => v.to_string().into_bytes(),
                            None => {
                                return Err(LexError {
                                    offset: c.start as u32,
                                    message: format!(
                                        "replication increments field {i} beyond the integers ({a} + {b})"
                                    ),
                                });
                            }
                        },
                        (Some(Number::Real(a)), Number::Real(b)) => format_real(a + b),
                        (Some(Number::Real(a)), Number::Int(b)) => format_real(a + *b as f64),
                        (Some(Number::Int(a)), Number::Real(b)) => format_real(a as f64 + b),
                        (None, _) => {
                            return Err(LexError {
                                offset: c.start as u32,
                                message: format!(
                                    "replication increments field {i}, whose value above ({:?}) is not a number",
                                    String::from_utf8_lossy(&prev)
                                ),
                            });
                        }
                    }
                }
            };
            let s = owned.len() as u32;
            owned.extend_from_slice(&new);
            fields.push(Field {
                start: s,
                end: owned.len() as u32,
                owned: true,
            });
        }
        card.fields = fields;
        card.owned = owned;
        card.start = c.start as u32;
        card.end = c.end as u32;
        while card.fields.len() > 1 && card.fields.last().is_some_and(|f| f.start == f.end) {
            card.fields.pop();
        }
        Ok(())
    }
}

fn format_real(v: f64) -> Vec<u8> {
    let mut s = format!("{v:?}");
    if !s.contains('.') && !s.contains('e') {
        s.push('.');
    }
    s.into_bytes()
}

/// Pads the fields appended since `before` to a whole number of logical lines (8 data
/// fields; two large-field lines make one).
fn pad(out: &mut Vec<Field>, before: usize, per_line: usize) {
    let added = out.len() - before;
    let want = if added <= per_line {
        per_line
    } else {
        added.div_ceil(8) * 8
    };
    while out.len() - before < want {
        out.push(Field::default());
    }
}
