//! Writing a model as Nastran bulk data, in small (8-column) or large (16-column) field.
//! When case control selected a non-structural-mass set, the output starts with
//! `CEND`, `NSM = n`, `BEGIN BULK` so that the selection survives.
//!
//! Values are written in the model's deck unit system (the inverse of the reader's
//! scaling). Each real is written in the most precise form that fits its field: the
//! shortest text that reads back to the same double when it fits, otherwise the
//! rounded form with the most significant digits (`1.23456-7` style exponents).
//! Properties, materials and rigid elements read from a BDF are written from their fields
//! as read (exactly what the deck said); those from elsewhere (an INP deck, a generated
//! model) from their typed definition: PSHELL/PCOMP/PSHEAR/PBAR/PBARL/PROD/PSOLID, MAT1,
//! RBE2. A property's or material's name goes in a comment line before it.

use std::io::{self, Write};

use crate::model::{
    CoordDef, CoordKind, ElementData, IdRange, LoadCard, Model, Orientation, PointMassKind,
    Property, Section, ThetaOrMcid, lower_triangle_6,
};
use crate::units::SiFactors;

/// Field width of the written deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldWidth {
    /// 8-column fields, 8 per line.
    Small,
    /// 16-column fields, 4 per line (`*` cards).
    Large,
}

impl FieldWidth {
    /// Columns per data field.
    pub fn columns(self) -> usize {
        match self {
            FieldWidth::Small => 8,
            FieldWidth::Large => 16,
        }
    }
}

/// Nastran text of a real in at most `width` characters (8 or 16), always with a decimal
/// point or an exponent so that it reads back as a real.
pub fn format_real(v: f64, width: usize) -> String {
    if v == 0.0 {
        return "0.".to_string();
    }
    if !v.is_finite() {
        // not representable; the caller's data is broken, write something a reader rejects
        return "NaN".to_string();
    }
    let shortest = nastran_form(&format!("{v:e}"));
    let fixed = compact_fixed(&format!("{v}"));
    let exact = [fixed, shortest]
        .into_iter()
        .filter(|s| s.len() <= width)
        .min_by_key(|s| s.len());
    if let Some(s) = exact {
        return s;
    }
    // reduce precision until a form fits; keep the most accurate one
    let mut best: Option<(f64, String)> = None;
    for digits in (0..17).rev() {
        let rust_e = format!("{v:.digits$e}");
        let e = nastran_form(&rust_e);
        let shifted = shifted_form(&rust_e);
        let f_digits = digits.saturating_sub(v.abs().log10().floor().max(0.0) as usize);
        let f = compact_fixed(&format!("{v:.f_digits$}"));
        for cand in [e, shifted, f] {
            if cand.len() <= width
                && let Some(parsed) = super::number::parse_number(cand.as_bytes())
            {
                let back = match parsed {
                    super::number::Number::Real(x) => x,
                    super::number::Number::Int(i) => i as f64,
                };
                let err = (back - v).abs();
                if back != 0.0 && best.as_ref().is_none_or(|b| err < b.0) {
                    best = Some((err, cand));
                }
            }
        }
        if best.is_some() && digits < 3 {
            break;
        }
    }
    best.map(|b| b.1).unwrap_or_else(|| "0.".to_string())
}

/// `1.4539e-10` → `.14539-9`: one character shorter than `1.4539-10`.
fn shifted_form(rust_exp: &str) -> String {
    let (m, e) = rust_exp.split_once('e').unwrap_or((rust_exp, "0"));
    let exp: i32 = e.parse::<i32>().unwrap_or(0) + 1;
    let (sign, digits) = if let Some(r) = m.strip_prefix('-') {
        ("-", r)
    } else {
        ("", m)
    };
    let digits: String = digits.chars().filter(|c| *c != '.').collect();
    let digits = digits.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    if exp == 0 {
        return format!("{sign}.{digits}");
    }
    format!(
        "{sign}.{digits}{}{}",
        if exp < 0 { '-' } else { '+' },
        exp.abs()
    )
}

/// `1.5e-7` → `1.5-7`, `1e5` → `1.+5`, `-2.5e0` → `-2.5`.
fn nastran_form(rust_exp: &str) -> String {
    let (m, e) = rust_exp.split_once('e').unwrap_or((rust_exp, "0"));
    let exp: i32 = e.parse().unwrap_or(0);
    let mut m = m.to_string();
    if !m.contains('.') {
        m.push('.');
    }
    if exp == 0 {
        return compact_fixed(&m);
    }
    let m = if let Some(r) = m.strip_prefix("0.") {
        format!(".{r}")
    } else {
        m
    };
    format!("{m}{}{}", if exp < 0 { '-' } else { '+' }, exp.abs())
}

/// `0.25` → `.25`, `-0.5` → `-.5`, `100` → `100.`, `2.50` → `2.5`.
fn compact_fixed(s: &str) -> String {
    let mut s = s.to_string();
    if !s.contains('.') {
        s.push('.');
    } else {
        while s.ends_with('0') {
            s.pop();
        }
    }
    if let Some(r) = s.strip_prefix("0.") {
        s = format!(".{r}");
    } else if let Some(r) = s.strip_prefix("-0.") {
        s = format!("-.{r}");
    }
    if s == "." || s == "-." {
        "0.".to_string()
    } else {
        s
    }
}

/// One card being written.
struct CardOut {
    fields: Vec<String>,
}

impl CardOut {
    fn new() -> CardOut {
        CardOut {
            fields: Vec::with_capacity(16),
        }
    }
    fn int(&mut self, v: i64) -> &mut Self {
        self.fields.push(v.to_string());
        self
    }
    fn int_or_blank(&mut self, v: i64, blank: i64) -> &mut Self {
        self.fields.push(if v == blank {
            String::new()
        } else {
            v.to_string()
        });
        self
    }
    fn real(&mut self, v: f64, width: usize) -> &mut Self {
        self.fields.push(format_real(v, width));
        self
    }
    fn real_opt(&mut self, v: Option<f64>, width: usize) -> &mut Self {
        self.fields
            .push(v.map(|x| format_real(x, width)).unwrap_or_default());
        self
    }
    fn real_or_blank(&mut self, v: f64, width: usize) -> &mut Self {
        if v == 0.0 {
            self.blank()
        } else {
            self.real(v, width)
        }
    }
    fn text(&mut self, s: &str) -> &mut Self {
        self.fields.push(s.to_string());
        self
    }
    fn blank(&mut self) -> &mut Self {
        self.fields.push(String::new());
        self
    }
    /// Pads to the next logical line (field 9, 17, ...).
    fn next_line(&mut self) -> &mut Self {
        while !self.fields.len().is_multiple_of(8) {
            self.fields.push(String::new());
        }
        self
    }
}

fn too_wide(name: &str, field: &str, width: usize) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!(
            "{name}: value {field:?} does not fit in {width} columns; write the deck in large field"
        ),
    )
}

/// Writes a raw field (as read) into `width` columns, re-formatting numbers that are too
/// long for it.
fn fit_raw(name: &str, raw: &str, width: usize) -> io::Result<String> {
    if raw.len() <= width {
        return Ok(raw.to_string());
    }
    match super::number::parse_number(raw.as_bytes()) {
        Some(super::number::Number::Real(v)) => Ok(format_real(v, width)),
        _ => Err(too_wide(name, raw, width)),
    }
}

fn emit(out: &mut impl Write, name: &str, fields: &[String], w: FieldWidth) -> io::Result<()> {
    let mut n = fields.len();
    while n > 0 && fields[n - 1].is_empty() {
        n -= 1;
    }
    let fields = &fields[..n];
    let cols = w.columns();
    for f in fields {
        if f.len() > cols {
            return Err(too_wide(name, f, cols));
        }
    }
    let per_line = if w == FieldWidth::Small { 8 } else { 4 };
    let mut line = String::with_capacity(80);
    match w {
        FieldWidth::Small => line.push_str(&format!("{name:<8}")),
        FieldWidth::Large => line.push_str(&format!("{:<8}", format!("{name}*"))),
    }
    let mut in_line = 0;
    for f in fields {
        if in_line == per_line {
            writeln!(out, "{}", line.trim_end())?;
            line.clear();
            line.push_str(if w == FieldWidth::Small {
                "+       "
            } else {
                "*       "
            });
            in_line = 0;
        }
        // numbers right-aligned, text left-aligned
        if f.starts_with(|c: char| c.is_ascii_alphabetic()) {
            line.push_str(&format!("{f:<cols$}"));
        } else {
            line.push_str(&format!("{f:>cols$}"));
        }
        in_line += 1;
    }
    writeln!(out, "{}", line.trim_end())
}

/// The fields of the cards that carry `ids` after the fields of `head`: the single ids
/// on one card, then one card per `THRU` range (Nastran's alternate form allows one).
fn id_list_cards(head: &CardOut, ids: &[IdRange]) -> Vec<Vec<String>> {
    let mut cards = Vec::new();
    let singles: Vec<&IdRange> = ids.iter().filter(|r| r.is_single()).collect();
    if !singles.is_empty() {
        let mut c = CardOut {
            fields: head.fields.clone(),
        };
        for r in singles {
            c.int(r.first as i64);
        }
        cards.push(c.fields);
    }
    for r in ids.iter().filter(|r| !r.is_single()) {
        let mut c = CardOut {
            fields: head.fields.clone(),
        };
        c.int(r.first as i64).text("THRU").int(r.last as i64);
        cards.push(c.fields);
    }
    cards
}

/// Writes the bulk data of `model` (ending in ENDDATA) in its own unit system.
pub fn write_bdf(model: &Model, out: &mut impl Write, w: FieldWidth) -> io::Result<()> {
    let u = model.units;
    let f = model.si_factors();
    let l = f.length;
    let cw = w.columns();
    let pos_out = |cp: u32, x: [f64; 3]| -> [f64; 3] {
        let kind = model.coord(cp).map_or(CoordKind::Rectangular, |c| c.kind);
        [0, 1, 2].map(|i| x[i] / kind.coordinate_factor(i, l))
    };

    writeln!(
        out,
        "$ written by seaload {} ({} units)",
        env!("CARGO_PKG_VERSION"),
        u
    )?;
    if let Some(sid) = model.nsm_set {
        // the one piece of case control the model keeps: which NSM set is active
        writeln!(out, "CEND\nNSM = {sid}\nBEGIN BULK")?;
    }
    for (name, values) in &model.params.raw {
        let mut c = CardOut::new();
        c.text(name);
        for v in values {
            c.fields.push(fit_raw("PARAM", v, cw)?);
        }
        emit(out, "PARAM", &c.fields, w)?;
    }
    for cs in &model.coords {
        let mut c = CardOut::new();
        c.int(cs.id as i64);
        match &cs.def {
            CoordDef::Points { rid, a, b, c: cc } => {
                c.int_or_blank(*rid as i64, 0);
                let k = *rid;
                for p in [a, b] {
                    for v in pos_out(k, *p) {
                        c.real(v, cw);
                    }
                }
                for v in pos_out(k, *cc) {
                    c.real(v, cw);
                }
                emit(out, &format!("CORD2{}", cs.kind.letter()), &c.fields, w)?;
            }
            CoordDef::Grids { g } => {
                for x in g {
                    c.int(*x as i64);
                }
                emit(out, &format!("CORD1{}", cs.kind.letter()), &c.fields, w)?;
            }
        }
    }
    for n in &model.nodes {
        let mut c = CardOut::new();
        c.int(n.id as i64).int_or_blank(n.cp as i64, 0);
        for v in pos_out(n.cp, n.x_input) {
            c.real(v, cw);
        }
        c.int_or_blank(n.cd as i64, 0);
        emit(out, "GRID", &c.fields, w)?;
    }
    for fields in id_list_cards(&CardOut::new(), &model.scalar_points) {
        emit(out, "SPOINT", &fields, w)?;
    }
    for e in &model.elements {
        let mut c = CardOut::new();
        let name = e.card.name();
        c.int(e.id as i64);
        match &e.data {
            ElementData::Shell(s) => {
                c.int(e.pid as i64);
                let corners = e.kind.corners();
                let theta = |c: &mut CardOut| {
                    match s.theta_mcid {
                        ThetaOrMcid::Theta(0.0) => c.blank(),
                        ThetaOrMcid::Theta(t) => c.real(t, cw),
                        ThetaOrMcid::Mcid(m) => c.int(m as i64),
                    };
                };
                let t_scale = if s.tflag == 1 { 1.0 } else { l };
                let thick = |c: &mut CardOut, n: usize| {
                    for k in 0..n {
                        c.real_opt(
                            s.thickness.as_ref().and_then(|t| t[k]).map(|v| v / t_scale),
                            cw,
                        );
                    }
                };
                match e.card {
                    crate::model::ElementCard::CQUAD8 => {
                        for g in &e.nodes {
                            c.int_or_blank(*g as i64, 0);
                        }
                        while c.fields.len() < 10 {
                            c.blank();
                        }
                        thick(&mut c, 4);
                        theta(&mut c);
                        c.real_opt(s.zoffs.map(|z| z / l), cw);
                        c.int_or_blank(s.tflag as i64, 0);
                    }
                    crate::model::ElementCard::CTRIA6 => {
                        for g in &e.nodes {
                            c.int_or_blank(*g as i64, 0);
                        }
                        while c.fields.len() < 8 {
                            c.blank();
                        }
                        theta(&mut c);
                        c.real_opt(s.zoffs.map(|z| z / l), cw);
                        thick(&mut c, 3);
                        c.int_or_blank(s.tflag as i64, 0);
                    }
                    _ => {
                        for g in &e.nodes[..corners] {
                            c.int(*g as i64);
                        }
                        theta(&mut c);
                        c.real_opt(s.zoffs.map(|z| z / l), cw);
                        if s.thickness.is_some() || s.tflag != 0 {
                            // line 2: blank, TFLAG, T1 … (fields 9, 10, 11 …) for both
                            c.next_line().blank();
                            c.int_or_blank(s.tflag as i64, 0);
                            thick(&mut c, corners);
                        }
                    }
                }
            }
            ElementData::Line(d) => {
                c.int(e.pid as i64)
                    .int(e.nodes[0] as i64)
                    .int(e.nodes[1] as i64);
                match d.orientation {
                    Orientation::Vector(v) => {
                        for x in v {
                            c.real(x / l, cw);
                        }
                    }
                    Orientation::Grid(g) => {
                        c.int(g as i64).blank().blank();
                    }
                    Orientation::None => {
                        c.blank().blank().blank();
                    }
                }
                match (&d.offt, d.bend_geom) {
                    // CBEND: field 8 is GEOM
                    (_, Some(g)) => c.int(g as i64),
                    (Some(o), None) => c.text(o),
                    (None, None) => c.blank(),
                };
                let has_more =
                    d.pins != [0, 0] || d.offsets != [[0.0; 3]; 2] || d.scalar_points != [0, 0];
                if has_more {
                    c.next_line();
                    c.int_or_blank(d.pins[0] as i64, 0)
                        .int_or_blank(d.pins[1] as i64, 0);
                    for end in d.offsets {
                        for x in end {
                            if x == 0.0 {
                                c.blank()
                            } else {
                                c.real(x / l, cw)
                            };
                        }
                    }
                    if d.scalar_points != [0, 0] {
                        c.int_or_blank(d.scalar_points[0] as i64, 0)
                            .int_or_blank(d.scalar_points[1] as i64, 0);
                    }
                }
            }
            ElementData::Conrod(d) => {
                c.int(e.nodes[0] as i64)
                    .int(e.nodes[1] as i64)
                    .int(d.mid as i64);
                c.real(d.area / f.area(), cw)
                    .real(d.j / (f.area() * f.area()), cw)
                    .real(d.c / l, cw)
                    .real(d.nsm / f.line_mass(), cw);
            }
            ElementData::None => {
                c.int(e.pid as i64);
                for g in &e.nodes {
                    c.int_or_blank(*g as i64, 0);
                }
            }
        }
        emit(out, name, &c.fields, w)?;
    }
    for p in &model.properties {
        if let Some(name) = &p.name {
            writeln!(out, "$ {} {}: {}", p.card, p.id, name)?;
        }
        if p.raw.is_empty() {
            let (card, fields) = property_fields(p, &f, cw)?;
            emit(out, card, &fields, w)?;
        } else {
            let fields: io::Result<Vec<String>> =
                p.raw.iter().map(|f| fit_raw(p.card, f, cw)).collect();
            emit(out, p.card, &fields?, w)?;
        }
    }
    for m in &model.materials {
        if let Some(name) = &m.name {
            writeln!(out, "$ {} {}: {}", m.card, m.id, name)?;
        }
        if m.raw.is_empty() {
            let mut c = CardOut::new();
            c.int(m.id as i64)
                .real_opt(m.e.map(|v| v / f.stress()), cw)
                .real_opt(m.g.map(|v| v / f.stress()), cw)
                .real_opt(m.nu, cw)
                .real(m.rho / f.density, cw);
            emit(out, "MAT1", &c.fields, w)?;
        } else {
            let fields: io::Result<Vec<String>> =
                m.raw.iter().map(|f| fit_raw(m.card, f, cw)).collect();
            emit(out, m.card, &fields?, w)?;
        }
    }
    // property and material cards seaload does not read, as read: elements name them
    for (card, raw) in &model.foreign_cards {
        let fields: io::Result<Vec<String>> = raw.iter().map(|f| fit_raw(card, f, cw)).collect();
        emit(out, card, &fields?, w)?;
    }
    for pm in &model.point_masses {
        let mut c = CardOut::new();
        c.int(pm.id as i64);
        match &pm.kind {
            PointMassKind::Conm2 {
                cid,
                mass: mm,
                offset,
                inertia: i,
            } => {
                c.int(pm.node as i64)
                    .int_or_blank(*cid, 0)
                    .real(mm / f.mass, cw);
                for x in offset {
                    if *x == 0.0 {
                        c.blank()
                    } else {
                        c.real(x / l, cw)
                    };
                }
                if i.iter().any(|v| *v != 0.0) {
                    c.next_line();
                    for v in i {
                        c.real(v / f.inertia, cw);
                    }
                }
                emit(out, "CONM2", &c.fields, w)?;
            }
            PointMassKind::Conm1 { cid, m } => {
                c.int(pm.node as i64).int_or_blank(*cid as i64, 0);
                for (k, (r, col)) in lower_triangle_6().enumerate() {
                    c.real(m[k] / f.mass_matrix(r, col), cw);
                }
                emit(out, "CONM1", &c.fields, w)?;
            }
            PointMassKind::Cmass2 {
                mass: mm,
                c1,
                g2,
                c2,
            } => {
                let unit = if *c1 >= 4 { f.inertia } else { f.mass };
                c.real(mm / unit, cw)
                    .int_or_blank(pm.node as i64, 0)
                    .int_or_blank(*c1 as i64, 0);
                c.int_or_blank(*g2 as i64, 0).int_or_blank(*c2 as i64, 0);
                emit(out, "CMASS2", &c.fields, w)?;
            }
        }
    }
    for n in &model.nsm {
        let per = n.unit(&f);
        let mut c = CardOut::new();
        c.int(n.sid as i64).text(&n.target);
        if n.card == "NSM" || n.card == "NSML" {
            for (ids, v) in &n.entries {
                c.int(ids.map_or(0, |r| r.first) as i64).real(v / per, cw);
            }
            emit(out, n.card, &c.fields, w)?;
        } else {
            c.real(n.entries.first().map_or(0.0, |e| e.1) / per, cw);
            if n.entries.iter().any(|e| e.0.is_none()) {
                c.text("ALL");
                emit(out, n.card, &c.fields, w)?;
            } else {
                let ranges: Vec<IdRange> = n.entries.iter().filter_map(|e| e.0).collect();
                for fields in id_list_cards(&c, &ranges) {
                    emit(out, n.card, &fields, w)?;
                }
            }
        }
    }
    for ld in &model.loads {
        let mut c = CardOut::new();
        let name = match ld {
            LoadCard::Spc { sid, entries } => {
                c.int(*sid as i64);
                for (g, comp, d) in entries {
                    c.int(*g as i64).text(comp).real(*d, cw);
                }
                "SPC"
            }
            LoadCard::Spc1 {
                sid,
                components,
                grids,
            } => {
                c.int(*sid as i64).text(components);
                for fields in id_list_cards(&c, grids) {
                    emit(out, "SPC1", &fields, w)?;
                }
                continue;
            }
            LoadCard::Force {
                moment,
                sid,
                g,
                cid,
                f: fv,
                n,
                ..
            } => {
                c.int(*sid as i64)
                    .int(*g as i64)
                    .int_or_blank(*cid as i64, 0);
                c.real(fv / if *moment { f.moment() } else { f.force }, cw);
                for x in n {
                    c.real(*x, cw);
                }
                if *moment { "MOMENT" } else { "FORCE" }
            }
            LoadCard::Grav { sid, cid, a, n, mb } => {
                c.int(*sid as i64)
                    .int_or_blank(*cid as i64, 0)
                    .real(a / f.acceleration, cw);
                for x in n {
                    c.real(*x, cw);
                }
                c.int_or_blank(*mb, 0);
                "GRAV"
            }
            LoadCard::Load { sid, s, terms } => {
                c.int(*sid as i64).real(*s, cw);
                for (si, li) in terms {
                    c.real(*si, cw).int(*li as i64);
                }
                "LOAD"
            }
        };
        // component strings are digits: right-aligned like numbers
        emit(out, name, &c.fields, w)?;
    }
    for r in &model.rigid {
        if r.raw.is_empty() {
            let (Some(cm), Some((gn, gm))) = (&r.components, r.nodes.split_first()) else {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("{} {} has no fields to write", r.card, r.id),
                ));
            };
            let mut c = CardOut::new();
            c.int(r.id as i64).int(*gn as i64).text(cm);
            for g in gm {
                c.int(*g as i64);
            }
            emit(out, "RBE2", &c.fields, w)?;
        } else {
            let fields: io::Result<Vec<String>> =
                r.raw.iter().map(|f| fit_raw(r.card, f, cw)).collect();
            emit(out, r.card, &fields?, w)?;
        }
    }
    writeln!(out, "ENDDATA")
}

/// The card and fields (from field 1) of a property known only by its section.
fn property_fields(
    p: &Property,
    f: &SiFactors,
    cw: usize,
) -> io::Result<(&'static str, Vec<String>)> {
    let l = f.length;
    let l4 = f.area() * f.area();
    let mut c = CardOut::new();
    c.int(p.id as i64);
    let card = match &p.section {
        Section::Shell {
            mid,
            t,
            nsm,
            membrane,
        } => {
            c.int(*mid as i64).real(t / l, cw);
            if *membrane {
                c.blank().blank().blank();
            } else {
                c.int(*mid as i64).blank().int(*mid as i64);
            }
            c.blank().real_or_blank(nsm / f.area_mass(), cw);
            "PSHELL"
        }
        Section::Composite { plies, nsm } => {
            c.blank().real_or_blank(nsm / f.area_mass(), cw);
            c.next_line();
            for ply in plies {
                c.int(ply.mid as i64)
                    .real(ply.t / l, cw)
                    .real(ply.theta_deg, cw)
                    .blank();
            }
            "PCOMP"
        }
        Section::Shear { mid, t, nsm } => {
            c.int(*mid as i64)
                .real(t / l, cw)
                .real_or_blank(nsm / f.area_mass(), cw);
            "PSHEAR"
        }
        Section::BeamGeneral {
            mid,
            area,
            i1,
            i2,
            i12,
            j,
            nsm,
        } => {
            c.int(*mid as i64)
                .real(area / f.area(), cw)
                .real(i1 / l4, cw)
                .real(i2 / l4, cw)
                .real(j / l4, cw)
                .real_or_blank(nsm / f.line_mass(), cw);
            if *i12 != 0.0 {
                c.next_line();
                for _ in 0..10 {
                    c.blank();
                }
                c.real(i12 / l4, cw);
            }
            "PBAR"
        }
        Section::BeamShape {
            mid,
            shape,
            dims,
            nsm,
        } => {
            c.int(*mid as i64).blank().text(shape).next_line();
            for d in dims {
                c.real(d / l, cw);
            }
            c.real_or_blank(nsm / f.line_mass(), cw);
            "PBARL"
        }
        Section::TaperedBeam { mid, stations } => {
            // end A, its (blank) stress points, then each further station with SO = NO
            let beam = |c: &mut CardOut, s: &crate::model::BeamStation| {
                c.real(s.area / f.area(), cw)
                    .real(s.i1 / l4, cw)
                    .real(s.i2 / l4, cw)
                    .real(s.i12 / l4, cw)
                    .real(s.j / l4, cw)
                    .real(s.nsm / f.line_mass(), cw);
            };
            c.int(*mid as i64);
            beam(&mut c, &stations[0]);
            c.next_line();
            for _ in 0..8 {
                c.blank();
            }
            for s in &stations[1..] {
                c.text("NO").real(s.x_rel, cw);
                beam(&mut c, s);
            }
            "PBEAM"
        }
        Section::Rod { mid, area, j, nsm } => {
            c.int(*mid as i64)
                .real(area / f.area(), cw)
                .real_or_blank(j / l4, cw)
                .blank()
                .real_or_blank(nsm / f.line_mass(), cw);
            "PROD"
        }
        Section::Solid { mid } => {
            c.int(*mid as i64);
            "PSOLID"
        }
        Section::Other => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "property {} ({}) cannot be written as a Nastran card",
                    p.id, p.card
                ),
            ));
        }
    };
    Ok((card, c.fields))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bdf::number::{Number, parse_number};
    use proptest::prelude::*;

    fn back(s: &str) -> f64 {
        match parse_number(s.as_bytes()) {
            Some(Number::Real(v)) => v,
            other => panic!("{s:?} read back as {other:?}"),
        }
    }

    #[test]
    fn typical_values() {
        assert_eq!(format_real(0.1, 8), ".1");
        assert_eq!(format_real(100.0, 8), "100.");
        assert_eq!(format_real(-2.5e-7, 8), "-2.5-7");
        assert_eq!(format_real(7.85e-9, 8), "7.85-9");
        assert_eq!(back(&format_real(210000.0, 8)), 210000.0);
        assert_eq!(back(&format_real(1.0 / 3.0, 8)), 0.3333333);
        assert_eq!(format_real(-1.4539520447e-10, 8), "-.1454-9");
        assert_eq!(format_real(1.0 / 3.0, 16).len(), 16);
    }

    proptest! {
        #[test]
        fn reals_fit_and_read_back_within_their_width(mant in -1.0f64..1.0, exp in -30i32..30) {
            let v = mant * 10f64.powi(exp);
            // the worst case of 8 columns is a negative value with a two-digit negative
            // exponent: "-1.45-11" keeps 3 digits (no text of 8 characters does better);
            // 16 columns keep at least 11
            for (width, rel) in [(8usize, 5e-3), (16, 1e-10)] {
                let s = format_real(v, width);
                prop_assert!(s.len() <= width, "{v} -> {s:?}");
                let b = back(&s);
                prop_assert!((b - v).abs() <= rel * v.abs() + f64::MIN_POSITIVE, "{v} -> {s:?} -> {b}");
            }
        }

        #[test]
        fn exact_when_shortest_text_fits(v in -9999.0f64..9999.0) {
            let v = (v * 100.0).round() / 100.0; // at most "-9999.99": 8 characters
            let s = format_real(v, 8);
            prop_assert_eq!(back(&s), v);
        }
    }
}
