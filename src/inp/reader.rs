//! Reading an Abaqus / CalculiX input deck into the format-neutral model.
//!
//! The file (with its `*INCLUDE`s spliced in) is split into logical lines, grouped into
//! keyword blocks and read in order. `*PART` blocks are recorded and read once per
//! `*INSTANCE` that names them, with the instance's translation and rotation, node and
//! element ids offset so that they stay unique, and set names prefixed `instance.`.
//! Sections, masses and rigid bodies name sets and materials that may come later in the
//! deck, so they are resolved once everything is read. Step data is skipped (counted).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};

use super::lexer::{DataLine, Field, Keyword, Line, lines, normalise};
use crate::bdf::ReadOptions;
use crate::model::{
    CoordDef, CoordKind, CoordSystem, DeckFormat, Element, ElementCard, ElementData, ElementKind,
    Frame, Id, IdRange, LineData, Material, Model, NamedSet, Node, NodeIds, NsmCard, Orientation,
    PointMass, PointMassKind, Property, PropertyMass, RigidElement, Section, SectionPly, ShellData,
    ThetaOrMcid,
};
use crate::source::{Diagnostic, ReadError, SourceFile, Span};

/// What an element type is read as.
#[derive(Debug, Clone, Copy)]
enum TypeClass {
    /// A structural element of this kind, with this many nodes in the deck.
    Structural(ElementKind, ElementCard, usize),
    /// A MASS element (one node).
    Mass,
    /// A ROTARYI element (one node).
    Rotary,
}

/// The element types seaload reads, by Abaqus name.
fn element_type(t: &str) -> Option<TypeClass> {
    use ElementCard as C;
    use ElementKind as K;
    use TypeClass::Structural as S;
    Some(match t {
        "S3" | "S3R" | "S3RS" | "STRI3" | "M3D3" => S(K::Tria3, C::CTRIA3, 3),
        "S4" | "S4R" | "S4RS" | "S4R5" | "M3D4" | "M3D4R" => S(K::Quad4, C::CQUAD4, 4),
        "STRI65" | "S6" | "M3D6" => S(K::Tria6, C::CTRIA6, 6),
        "S8R" | "S8R5" | "S8" | "M3D8" | "M3D8R" => S(K::Quad8, C::CQUAD8, 8),
        "B31" | "B31H" | "B33" | "B33H" | "PIPE31" | "PIPE31H" => S(K::Beam, C::CBAR, 2),
        "B32" | "B32H" | "PIPE32" | "PIPE32H" => S(K::Beam, C::CBAR, 3),
        "T3D2" | "T3D2H" => S(K::Rod, C::CROD, 2),
        "T3D3" | "T3D3H" => S(K::Rod, C::CROD, 3),
        "C3D4" | "C3D4H" => S(K::Tetra4, C::CTETRA, 4),
        "C3D10" | "C3D10H" | "C3D10M" | "C3D10I" => S(K::Tetra10, C::CTETRA, 10),
        "C3D6" | "C3D6H" => S(K::Penta6, C::CPENTA, 6),
        "C3D15" | "C3D15H" => S(K::Penta15, C::CPENTA, 15),
        "C3D8" | "C3D8R" | "C3D8I" | "C3D8H" | "C3D8RH" => S(K::Hexa8, C::CHEXA, 8),
        "C3D20" | "C3D20R" | "C3D20H" | "C3D20RH" => S(K::Hexa20, C::CHEXA, 20),
        "MASS" => TypeClass::Mass,
        "ROTARYI" => TypeClass::Rotary,
        _ => return None,
    })
}

/// Abaqus node order → the model's (Nastran's) order for quadratic elements whose
/// mid-side numbering differs; other types keep their order. Three-node beams and rods
/// keep their two end nodes (the middle node carries no mass: see formats/inp.md).
fn reorder(kind: ElementKind, deck_nodes: usize, n: &[Id]) -> Vec<Id> {
    match (kind, deck_nodes) {
        (ElementKind::Hexa20, _) => {
            let mut v = n[..12].to_vec();
            v.extend_from_slice(&n[16..20]);
            v.extend_from_slice(&n[12..16]);
            v
        }
        (ElementKind::Penta15, _) => {
            let mut v = n[..9].to_vec();
            v.extend_from_slice(&n[12..15]);
            v.extend_from_slice(&n[9..12]);
            v
        }
        (ElementKind::Beam | ElementKind::Rod, 3) => vec![n[0], n[2]],
        _ => n.to_vec(),
    }
}

/// A rigid transformation of an instance: x ↦ R (x + t − a) + a.
#[derive(Debug, Clone, Copy)]
struct Placement {
    rotation: Matrix3<f64>,
    translation: Vector3<f64>,
    pivot: Vector3<f64>,
}

impl Placement {
    fn point(&self, x: Vector3<f64>) -> Vector3<f64> {
        self.rotation * (x + self.translation - self.pivot) + self.pivot
    }
    fn direction(&self, v: Vector3<f64>) -> Vector3<f64> {
        self.rotation * v
    }
}

/// Where definitions go: the deck itself, or one instance of a part.
#[derive(Debug, Clone, Default)]
struct Scope {
    /// `instance.` (upper case) or empty.
    prefix: String,
    node_offset: Id,
    element_offset: Id,
    placement: Option<Placement>,
}

/// A block resolved once the whole deck is read (a section, mass, non-structural mass,
/// rigid body or transform): it names sets and materials that may come later.
#[derive(Debug, Clone)]
struct Pending {
    keyword: Keyword,
    data: Vec<DataLine>,
    scope: Scope,
}

/// The reader's state while a deck is read.
struct Reader<'o> {
    opts: &'o ReadOptions,
    model: Model,
    errors: Vec<Diagnostic>,
    more: usize,
    /// Canonical paths of the files being spliced, outermost first.
    stack: Vec<PathBuf>,
    /// Node and element sets by upper-cased (prefixed) name, members sorted on finish.
    nsets: BTreeMap<String, Vec<Id>>,
    elsets: BTreeMap<String, Vec<Id>>,
    /// Names as first written, for the model's sets.
    set_names: HashMap<(bool, String), String>,
    set_order: Vec<(bool, String)>,
    /// Materials by upper-cased name.
    materials: HashMap<String, usize>,
    current_material: Option<usize>,
    /// The `*SYSTEM` in force for `*NODE` (a coordinate system id; 0 = none).
    system: Id,
    next_coord: Id,
    sections: Vec<Pending>,
    pending: Vec<Pending>,
    /// Mass and rotary-inertia elements: (id, node, is rotary, span, scope prefix).
    mass_elements: Vec<(Id, Id, bool, Span)>,
    /// Parts by upper-cased name: their keyword blocks.
    parts: HashMap<String, Vec<(Keyword, Vec<DataLine>)>>,
    /// Instances: upper-cased name → scope.
    instances: HashMap<String, Scope>,
    max_node: Id,
    max_element: Id,
}

/// Which parameter of a keyword an error is about, or which item of a data line.
enum At<'a> {
    Param(&'a str),
    Item(usize, &'a str),
}

impl Reader<'_> {
    fn error(&mut self, d: Diagnostic) {
        if self.errors.len() < self.opts.max_errors {
            self.errors.push(d);
        } else {
            self.more += 1;
        }
    }

    fn err(&mut self, span: Span, kw: &Keyword, at: At, message: String) {
        let mut d = Diagnostic::at(span, message).with_card(format!("*{}", kw.name));
        match at {
            At::Param(p) => d.message = format!("parameter {p}: {}", d.message),
            At::Item(i, n) => d.field = Some((i, n.to_string())),
        }
        self.error(d);
    }

    fn warn(&mut self, message: String) {
        self.model.warnings.push(message);
    }

    // ---- lines and includes ----

    /// Reads `path` and splices its includes, appending logical lines to `out`.
    fn collect(&mut self, path: &Path, include: Option<Span>, out: &mut Vec<Line>) {
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if self.stack.contains(&canonical) {
            let chain: Vec<String> = self
                .stack
                .iter()
                .chain(std::iter::once(&canonical))
                .map(|p| p.display().to_string())
                .collect();
            let msg = format!("*INCLUDE cycle: {}", chain.join(" -> "));
            match include {
                Some(sp) => self.error(Diagnostic::at(sp, msg).with_card("*INCLUDE")),
                None => self.error(Diagnostic::file(path, msg)),
            }
            return;
        }
        if self.stack.len() > self.opts.max_include_depth {
            if let Some(sp) = include {
                self.error(
                    Diagnostic::at(
                        sp,
                        format!(
                            "*INCLUDE nested deeper than {} files",
                            self.opts.max_include_depth
                        ),
                    )
                    .with_card("*INCLUDE"),
                );
            }
            return;
        }
        let meta = std::fs::metadata(path);
        let bytes = match meta {
            Ok(m) if !m.is_file() => Err(std::io::Error::other("not a regular file")),
            Ok(_) => std::fs::read(path),
            Err(e) => Err(e),
        };
        let bytes = match bytes {
            Ok(b) => b,
            Err(e) => {
                let msg = format!("cannot read {}: {e}", path.display());
                match include {
                    Some(sp) => self.error(Diagnostic::at(sp, msg).with_card("*INCLUDE")),
                    None => self.error(Diagnostic::file(path, msg)),
                }
                return;
            }
        };
        let id = self
            .model
            .sources
            .add(SourceFile::new(path.to_path_buf(), bytes));
        let file_lines = lines(self.model.sources.file(id).bytes(), id);
        self.stack.push(canonical);
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        for l in file_lines {
            match &l {
                Line::Keyword(k) if k.name == "INCLUDE" => match k.value("INPUT") {
                    Some(f) => {
                        let p = PathBuf::from(&f.text);
                        let p = if p.is_absolute() { p } else { dir.join(p) };
                        self.collect(&p, Some(f.span), out);
                    }
                    None => self.error(
                        Diagnostic::at(k.span, "*INCLUDE needs INPUT=file").with_card("*INCLUDE"),
                    ),
                },
                _ => out.push(l),
            }
        }
        self.stack.pop();
    }

    // ---- numbers ----

    fn id_at(&mut self, kw: &Keyword, d: &DataLine, i: usize, name: &str) -> Option<Id> {
        let f = d.fields.get(i)?;
        match parse_id(&f.text) {
            Ok(v) => Some(v),
            Err(m) => {
                self.err(f.span, kw, At::Item(i + 1, name), m);
                None
            }
        }
    }

    fn id_required(&mut self, kw: &Keyword, d: &DataLine, i: usize, name: &str) -> Option<Id> {
        match d.fields.get(i) {
            Some(f) if !f.text.is_empty() => self.id_at(kw, d, i, name),
            _ => {
                self.err(
                    d.span,
                    kw,
                    At::Item(i + 1, name),
                    "missing: expected a positive integer".into(),
                );
                None
            }
        }
    }

    /// A real at item `i`, `default` when absent or blank.
    fn real_or(
        &mut self,
        kw: &Keyword,
        d: &DataLine,
        i: usize,
        name: &str,
        default: f64,
    ) -> Option<f64> {
        match d.fields.get(i) {
            None => Some(default),
            Some(f) if f.text.is_empty() => Some(default),
            Some(f) => match parse_real(&f.text) {
                Some(v) => Some(v),
                None => {
                    let span = f.span;
                    let found = f.text.clone();
                    self.err(
                        span,
                        kw,
                        At::Item(i + 1, name),
                        format!(
                            "expected a real number, found {}",
                            crate::source::quoted(found.as_bytes())
                        ),
                    );
                    None
                }
            },
        }
    }

    fn real_required(&mut self, kw: &Keyword, d: &DataLine, i: usize, name: &str) -> Option<f64> {
        match d.fields.get(i) {
            Some(f) if !f.text.is_empty() => self.real_or(kw, d, i, name, 0.0),
            _ => {
                self.err(
                    d.span,
                    kw,
                    At::Item(i + 1, name),
                    "missing: expected a real number".into(),
                );
                None
            }
        }
    }

    fn param_real(&mut self, kw: &Keyword, key: &str) -> Option<Option<f64>> {
        let Some(f) = kw.value(key) else {
            return Some(None);
        };
        match parse_real(&f.text) {
            Some(v) => Some(Some(v)),
            None => {
                let (span, found) = (f.span, f.text.clone());
                self.err(
                    span,
                    kw,
                    At::Param(key),
                    format!(
                        "expected a real number, found {}",
                        crate::source::quoted(found.as_bytes())
                    ),
                );
                None
            }
        }
    }

    fn required_param<'k>(&mut self, kw: &'k Keyword, key: &str) -> Option<&'k Field> {
        let v = kw.value(key);
        if v.is_none() {
            self.err(
                kw.span,
                kw,
                At::Param(key),
                format!("*{} needs {key}=", kw.name),
            );
        }
        v
    }

    // ---- sets ----

    fn set_key(scope: &Scope, name: &str) -> String {
        format!("{}{}", scope.prefix, name.to_ascii_uppercase())
    }

    fn add_to_set(&mut self, nodes: bool, scope: &Scope, name: &str, ids: &[Id]) {
        let key = Self::set_key(scope, name);
        let written = format!("{}{}", scope.prefix, name);
        let map = if nodes {
            &mut self.nsets
        } else {
            &mut self.elsets
        };
        if !map.contains_key(&key) {
            self.set_order.push((nodes, key.clone()));
            self.set_names.insert((nodes, key.clone()), written);
        }
        map.entry(key).or_default().extend_from_slice(ids);
    }

    /// The members of a named set, looked up in `scope` first, then deck-wide.
    fn set_members(&self, nodes: bool, scope: &Scope, name: &str) -> Option<Vec<Id>> {
        let map = if nodes { &self.nsets } else { &self.elsets };
        map.get(&Self::set_key(scope, name))
            .or_else(|| map.get(&name.to_ascii_uppercase()))
            .cloned()
    }

    /// `*NSET` / `*ELSET`.
    fn read_set(&mut self, kw: &Keyword, data: &[DataLine], scope: &Scope, nodes: bool) {
        let key = if nodes { "NSET" } else { "ELSET" };
        let Some(name) = self.required_param(kw, key).map(|f| f.text.clone()) else {
            return;
        };
        // ids given relative to an instance
        let scope = match kw.value("INSTANCE") {
            Some(inst) => match self.instances.get(&inst.text.to_ascii_uppercase()) {
                Some(s) => Scope {
                    prefix: scope.prefix.clone(),
                    ..s.clone()
                },
                None => {
                    let (sp, t) = (inst.span, inst.text.clone());
                    self.err(sp, kw, At::Param("INSTANCE"), format!("no instance {t:?}"));
                    return;
                }
            },
            None => scope.clone(),
        };
        let offset = if nodes {
            scope.node_offset
        } else {
            scope.element_offset
        };
        let mut ids: Vec<Id> = Vec::new();
        // *NSET, ELSET=: the nodes of those elements
        if nodes && let Some(es) = kw.value("ELSET") {
            match self.set_members(false, &scope, &es.text) {
                Some(els) => {
                    for e in els {
                        if let Some(el) = self.model.elements.iter().find(|x| x.id == e) {
                            ids.extend(el.nodes.iter().copied().filter(|&n| n != 0));
                        }
                    }
                }
                None => {
                    let (sp, t) = (es.span, es.text.clone());
                    self.err(sp, kw, At::Param("ELSET"), format!("no element set {t:?}"));
                }
            }
        }
        let generate = kw.has("GENERATE");
        for d in data {
            if generate {
                let (Some(a), Some(b)) = (
                    self.id_required(kw, d, 0, "FIRST"),
                    self.id_required(kw, d, 1, "LAST"),
                ) else {
                    continue;
                };
                let step = match d.fields.get(2) {
                    Some(f) if !f.text.is_empty() => match self.id_at(kw, d, 2, "INCREMENT") {
                        Some(s) => s,
                        None => continue,
                    },
                    _ => 1,
                };
                if b < a {
                    self.err(
                        d.span,
                        kw,
                        At::Item(2, "LAST"),
                        format!("last {b} is below first {a}"),
                    );
                    continue;
                }
                if (b - a) / step > 50_000_000 {
                    self.err(
                        d.span,
                        kw,
                        At::Item(2, "LAST"),
                        "more than 50 million members".into(),
                    );
                    continue;
                }
                ids.extend((a..=b).step_by(step as usize).map(|i| i + offset));
                continue;
            }
            for (i, f) in d.fields.iter().enumerate() {
                if f.text.is_empty() {
                    continue;
                }
                if let Ok(id) = parse_id(&f.text) {
                    ids.push(id + offset);
                    continue;
                }
                // `instance.label` or a set name (possibly `instance.set`)
                if let Some((inst, rest)) = f.text.rsplit_once('.')
                    && let Ok(local) = parse_id(rest)
                {
                    match self.instances.get(&inst.to_ascii_uppercase()) {
                        Some(s) => {
                            let off = if nodes {
                                s.node_offset
                            } else {
                                s.element_offset
                            };
                            ids.push(local + off);
                        }
                        None => {
                            let t = f.text.clone();
                            self.err(
                                f.span,
                                kw,
                                At::Item(i + 1, "MEMBER"),
                                format!("no instance for {t:?}"),
                            )
                        }
                    }
                    continue;
                }
                match self.set_members(nodes, &scope, &f.text) {
                    Some(m) => ids.extend(m),
                    None => {
                        let t = f.text.clone();
                        self.err(
                            f.span,
                            kw,
                            At::Item(i + 1, "MEMBER"),
                            format!(
                                "expected an id or the name of a {} set, found {t:?}",
                                if nodes { "node" } else { "element" }
                            ),
                        )
                    }
                }
            }
        }
        self.add_to_set(nodes, &scope, &name, &ids);
    }

    // ---- nodes and elements ----

    fn new_coord(
        &mut self,
        kind: CoordKind,
        a: Vector3<f64>,
        b: Vector3<f64>,
        c: Vector3<f64>,
        span: Span,
    ) -> Id {
        self.next_coord += 1;
        let id = self.next_coord;
        self.model.coords.push(CoordSystem {
            id,
            kind,
            def: CoordDef::Points {
                rid: 0,
                a: a.into(),
                b: b.into(),
                c: c.into(),
            },
            frame: Frame::identity(),
            span,
        });
        id
    }

    fn read_system(&mut self, kw: &Keyword, data: &[DataLine], scope: &Scope) {
        self.system = 0;
        let Some(first) = data.first() else {
            return;
        };
        // the nine values may run over two lines
        let joined = DataLine {
            fields: data.iter().flat_map(|d| d.fields.iter().cloned()).collect(),
            span: first.span,
            continues: false,
        };
        let d = &joined;
        let mut v = [0.0; 9];
        for (i, x) in v.iter_mut().enumerate() {
            let Some(r) = self.real_or(kw, d, i, SYSTEM_ITEMS[i], 0.0) else {
                return;
            };
            *x = r;
        }
        // origin a, a point b on the local x axis, c in the local xy plane (defaults:
        // b on the global-parallel x axis, c on the y axis)
        let a = Vector3::new(v[0], v[1], v[2]);
        let mut b = Vector3::new(v[3], v[4], v[5]);
        let mut c = Vector3::new(v[6], v[7], v[8]);
        if d.fields.len() <= 3 {
            b = a + Vector3::x();
        }
        if d.fields.len() <= 6 {
            c = a + Vector3::y();
        }
        match local_axes(a, b, c) {
            Some((e1, _, e3)) => {
                let pl = |x: Vector3<f64>| scope.placement.map_or(x, |p| p.point(x));
                self.system = self.new_coord(
                    CoordKind::Rectangular,
                    pl(a),
                    pl(a + e3),
                    pl(a + e1),
                    kw.span,
                );
            }
            None => self.err(
                d.span,
                kw,
                At::Item(4, "X2"),
                "the three points are collinear".into(),
            ),
        }
    }

    fn read_nodes(&mut self, kw: &Keyword, data: &[DataLine], scope: &Scope) {
        let kind = match kw.value("SYSTEM").map(|f| normalise(&f.text)) {
            None => CoordKind::Rectangular,
            Some(s) if s == "R" => CoordKind::Rectangular,
            Some(s) if s == "C" => CoordKind::Cylindrical,
            Some(s) => {
                let sp = kw.value("SYSTEM").map_or(kw.span, |f| f.span);
                self.err(
                    sp,
                    kw,
                    At::Param("SYSTEM"),
                    format!(
                        "expected R or C, found {s:?} (spherical nodal coordinates are not read)"
                    ),
                );
                return;
            }
        };
        // nodes given in a local system: a coordinate system for them
        let cp = if kind == CoordKind::Rectangular && self.system == 0 {
            0
        } else {
            let (a, b, c) = match self.system {
                0 => (Vector3::zeros(), Vector3::z(), Vector3::x()),
                s => match &self.model.coords[(s - 1) as usize].def {
                    CoordDef::Points { a, b, c, .. } => ((*a).into(), (*b).into(), (*c).into()),
                    CoordDef::Grids { .. } => unreachable!("INP systems are defined by points"),
                },
            };
            let pl = |x: Vector3<f64>| {
                if self.system == 0 {
                    scope.placement.map_or(x, |p| p.point(x))
                } else {
                    x // already placed
                }
            };
            let (a, b, c) = (pl(a), pl(b), pl(c));
            if kind == CoordKind::Rectangular {
                self.system
            } else {
                self.new_coord(kind, a, b, c, kw.span)
            }
        };
        let mut ids = Vec::with_capacity(data.len());
        for d in data {
            let Some(local) = self.id_required(kw, d, 0, "NODE") else {
                continue;
            };
            let mut x = [0.0; 3];
            let mut ok = true;
            for (k, name) in ["X", "Y", "Z"].iter().enumerate() {
                match self.real_or(kw, d, k + 1, name, 0.0) {
                    Some(v) => x[k] = v,
                    None => ok = false,
                }
            }
            if !ok {
                continue;
            }
            if cp == 0
                && let Some(p) = scope.placement
            {
                x = p.point(Vector3::from(x)).into();
            }
            let id = local + scope.node_offset;
            self.max_node = self.max_node.max(id);
            self.model.nodes.push(Node {
                id,
                cp,
                x_input: x,
                cd: 0,
                position_model: Point3::from(x),
                span: d.span,
            });
            ids.push(id);
        }
        if let Some(n) = kw.value("NSET") {
            let name = n.text.clone();
            self.add_to_set(true, scope, &name, &ids);
        }
    }

    fn read_elements(&mut self, kw: &Keyword, data: &[DataLine], scope: &Scope) {
        let Some(tf) = self.required_param(kw, "TYPE") else {
            return;
        };
        let ty = normalise(&tf.text);
        let Some(class) = element_type(&ty) else {
            // count the elements, read nothing
            let n = data.iter().filter(|d| !d.continues).count().max(1);
            self.model
                .count_unsupported(format!("*ELEMENT TYPE={ty}"), n, kw.span);
            return;
        };
        let count = match class {
            TypeClass::Structural(_, _, n) => n,
            TypeClass::Mass | TypeClass::Rotary => 1,
        };
        let mut ids = Vec::new();
        let mut fields: Vec<Field> = Vec::new();
        let mut first: Option<&DataLine> = None;
        for d in data {
            if first.is_none() {
                first = Some(d);
            }
            fields.extend(d.fields.iter().cloned());
            if d.continues && fields.len() < count + 1 {
                continue;
            }
            let line = DataLine {
                fields: std::mem::take(&mut fields),
                span: first.take().map_or(d.span, |f| Span {
                    end: d.span.end,
                    ..f.span
                }),
                continues: false,
            };
            if let Some(id) = self.one_element(kw, &line, class, count, scope) {
                ids.push(id);
            }
        }
        if let Some(e) = kw.value("ELSET") {
            let name = e.text.clone();
            self.add_to_set(false, scope, &name, &ids);
        }
    }

    fn one_element(
        &mut self,
        kw: &Keyword,
        d: &DataLine,
        class: TypeClass,
        count: usize,
        scope: &Scope,
    ) -> Option<Id> {
        let local = self.id_required(kw, d, 0, "ELEMENT")?;
        let id = local + scope.element_offset;
        let given = d
            .fields
            .iter()
            .skip(1)
            .filter(|f| !f.text.is_empty())
            .count();
        // a beam may name an extra node: its first section axis points at it
        let orientation_node =
            matches!(class, TypeClass::Structural(ElementKind::Beam, _, 2)) && given == 3;
        if given != count && !orientation_node {
            self.err(
                d.span,
                kw,
                At::Item(2, "NODES"),
                format!(
                    "{} needs {count} nodes, found {given}",
                    kw.value("TYPE").map_or("", |f| &f.text)
                ),
            );
            return None;
        }
        let mut nodes = Vec::with_capacity(count);
        for i in 1..=count {
            nodes.push(self.id_at(kw, d, i, "NODE")? + scope.node_offset);
        }
        self.max_element = self.max_element.max(id);
        match class {
            TypeClass::Mass | TypeClass::Rotary => {
                self.mass_elements
                    .push((id, nodes[0], matches!(class, TypeClass::Rotary), d.span));
            }
            TypeClass::Structural(kind, card, n) => {
                let nodes = reorder(kind, n, &nodes);
                let data = if kind.is_shell() {
                    ElementData::Shell(ShellData {
                        theta_mcid: ThetaOrMcid::Theta(0.0),
                        zoffs: None,
                        tflag: 0,
                        thickness: None,
                    })
                } else if kind.is_line() {
                    let orientation = if orientation_node {
                        Orientation::Grid(self.id_at(kw, d, 3, "NODE")? + scope.node_offset)
                    } else {
                        Orientation::Vector(ABAQUS_DEFAULT_N1)
                    };
                    ElementData::Line(Box::new(LineData {
                        orientation,
                        offt: None,
                        pins: [0, 0],
                        offsets: [[0.0; 3]; 2],
                        scalar_points: [0, 0],
                        bend_geom: None,
                    }))
                } else {
                    ElementData::None
                };
                self.model.elements.push(Element {
                    id,
                    kind,
                    card,
                    pid: 0,
                    nodes: NodeIds::from_slice(&nodes),
                    data,
                    span: d.span,
                });
            }
        }
        Some(id)
    }

    // ---- materials ----

    fn read_material(&mut self, kw: &Keyword) {
        let Some(name) = self.required_param(kw, "NAME").map(|f| f.text.clone()) else {
            self.current_material = None;
            return;
        };
        let key = name.to_ascii_uppercase();
        if let Some(&i) = self.materials.get(&key) {
            let mut d = Diagnostic::at(kw.span, format!("duplicate material {name:?}"))
                .with_card("*MATERIAL");
            d.notes
                .push((self.model.materials[i].span, "first defined here".into()));
            self.error(d);
            self.current_material = None;
            return;
        }
        let id = self.model.materials.len() as Id + 1;
        self.materials.insert(key, self.model.materials.len());
        self.current_material = Some(self.model.materials.len());
        self.model.materials.push(Material {
            id,
            card: "MAT1",
            rho: 0.0,
            e: None,
            g: None,
            nu: None,
            name: Some(name.into()),
            raw: Vec::new(),
            span: kw.span,
        });
    }

    fn material_option(&mut self, kw: &Keyword, data: &[DataLine]) {
        let Some(m) = self.current_material else {
            self.err(
                kw.span,
                kw,
                At::Param("-"),
                "outside a *MATERIAL block".into(),
            );
            return;
        };
        let Some(d) = data.first() else {
            self.err(kw.span, kw, At::Item(1, "VALUE"), "no data line".into());
            return;
        };
        if data.len() > 1 {
            self.warn(format!(
                "*{} of material {}: temperature-dependent data, the first line is used",
                kw.name,
                self.model.materials[m].name.as_deref().unwrap_or("")
            ));
        }
        if kw.name == "DENSITY" {
            if let Some(rho) = self.real_required(kw, d, 0, "DENSITY") {
                self.model.materials[m].rho = rho;
            }
            return;
        }
        // *ELASTIC: isotropic E, ν; other types keep no elastic constants
        let ty = kw
            .value("TYPE")
            .map_or("ISOTROPIC".to_string(), |f| normalise(&f.text));
        if ty == "ISOTROPIC" || ty == "ISO" {
            let e = self.real_required(kw, d, 0, "E");
            let nu = self.real_or(kw, d, 1, "NU", 0.0);
            if let (Some(e), Some(nu)) = (e, nu) {
                let mat = &mut self.model.materials[m];
                mat.e = Some(e);
                mat.nu = Some(nu);
            }
        } else {
            self.model
                .count_unsupported(format!("*ELASTIC TYPE={ty}"), 1, kw.span);
            self.model.materials[m].card = "MAT8";
        }
    }

    // ---- blocks ----

    fn block(&mut self, kw: &Keyword, data: &[DataLine], scope: &Scope) {
        match kw.name.as_str() {
            "HEADING" | "PREPRINT" => {}
            "NODE" => self.read_nodes(kw, data, scope),
            "ELEMENT" => self.read_elements(kw, data, scope),
            "NSET" => self.read_set(kw, data, scope, true),
            "ELSET" => self.read_set(kw, data, scope, false),
            "SYSTEM" => self.read_system(kw, data, scope),
            "MATERIAL" => self.read_material(kw),
            "DENSITY" | "ELASTIC" => self.material_option(kw, data),
            "SHELL SECTION"
            | "SHELL GENERAL SECTION"
            | "MEMBRANE SECTION"
            | "BEAM SECTION"
            | "BEAM GENERAL SECTION"
            | "SOLID SECTION" => self.sections.push(Pending {
                keyword: kw.clone(),
                data: data.to_vec(),
                scope: scope.clone(),
            }),
            "MASS" | "ROTARY INERTIA" | "NONSTRUCTURAL MASS" | "RIGID BODY" | "MPC"
            | "TRANSFORM" => self.pending.push(Pending {
                keyword: kw.clone(),
                data: data.to_vec(),
                scope: scope.clone(),
            }),
            _ => self
                .model
                .count_unsupported(format!("*{}", kw.name), 1, kw.span),
        }
    }

    /// Reads the blocks of the deck in order: parts recorded, instances placed, steps
    /// skipped.
    fn run(&mut self, all: Vec<Line>) {
        let blocks = group(all);
        let top = Scope::default();
        let mut i = 0;
        let mut saw_assembly = false;
        let mut instanced: Vec<String> = Vec::new();
        while i < blocks.len() {
            let (kw, data) = &blocks[i];
            i += 1;
            match kw.name.as_str() {
                "STEP" => {
                    self.model.count_unsupported("*STEP".into(), 1, kw.span);
                    while i < blocks.len() && blocks[i].0.name != "END STEP" {
                        i += 1;
                    }
                    if i == blocks.len() {
                        self.err(kw.span, kw, At::Param("-"), "no *END STEP".into());
                    }
                    i += 1;
                }
                "PART" => {
                    let Some(name) = self.required_param(kw, "NAME").map(|f| f.text.clone()) else {
                        continue;
                    };
                    let start = i;
                    while i < blocks.len() && blocks[i].0.name != "END PART" {
                        i += 1;
                    }
                    if i == blocks.len() {
                        self.err(kw.span, kw, At::Param("-"), "no *END PART".into());
                    }
                    let body: Vec<_> = blocks[start..i.min(blocks.len())].to_vec();
                    i += 1;
                    if self.parts.insert(name.to_ascii_uppercase(), body).is_some() {
                        self.err(
                            kw.span,
                            kw,
                            At::Param("NAME"),
                            format!("duplicate part {name:?}"),
                        );
                    }
                }
                "ASSEMBLY" => saw_assembly = true,
                "END ASSEMBLY" | "END INSTANCE" => {}
                "INSTANCE" => {
                    if let Some(scope) = self.instance(kw, data) {
                        let part = kw.value("PART").map(|f| f.text.to_ascii_uppercase());
                        if let Some(p) = part {
                            instanced.push(p.clone());
                            let body = self.parts.get(&p).cloned().unwrap_or_default();
                            for (k, d) in &body {
                                self.block(k, d, &scope);
                            }
                        }
                        // model data written inside the instance block itself
                        while i < blocks.len() && blocks[i].0.name != "END INSTANCE" {
                            let (k, d) = &blocks[i];
                            self.block(k, d, &scope);
                            i += 1;
                        }
                        self.system = 0;
                    }
                }
                _ => self.block(kw, data, &top),
            }
        }
        // parts never instanced: a deck of parts without an assembly is read as if each
        // part were placed once where it is
        if !saw_assembly && !self.parts.is_empty() {
            let mut names: Vec<String> = self.parts.keys().cloned().collect();
            names.sort();
            for p in names {
                if instanced.contains(&p) {
                    continue;
                }
                self.warn(format!(
                    "part {p} is not instanced (the deck has no *ASSEMBLY): read once, in place, its ids and set names as written"
                ));
                let body = self.parts[&p].clone();
                for (k, d) in &body {
                    self.block(k, d, &top);
                }
            }
        }
    }

    /// `*INSTANCE, NAME=, PART=` with its translation and rotation lines: the scope of
    /// its definitions.
    fn instance(&mut self, kw: &Keyword, data: &[DataLine]) -> Option<Scope> {
        let name = self.required_param(kw, "NAME")?.text.clone();
        let part = self.required_param(kw, "PART")?;
        let (pspan, ptext) = (part.span, part.text.clone());
        if !self.parts.contains_key(&ptext.to_ascii_uppercase()) {
            self.err(pspan, kw, At::Param("PART"), format!("no part {ptext:?}"));
            return None;
        }
        let mut placement = None;
        if let Some(d) = data.first() {
            let t = Vector3::new(
                self.real_or(kw, d, 0, "TX", 0.0)?,
                self.real_or(kw, d, 1, "TY", 0.0)?,
                self.real_or(kw, d, 2, "TZ", 0.0)?,
            );
            let mut p = Placement {
                rotation: Matrix3::identity(),
                translation: t,
                pivot: Vector3::zeros(),
            };
            if let Some(d) = data.get(1) {
                let mut v = [0.0; 7];
                for (k, x) in v.iter_mut().enumerate() {
                    *x = self.real_or(kw, d, k, ROTATION_ITEMS[k], 0.0)?;
                }
                let a = Vector3::new(v[0], v[1], v[2]);
                let b = Vector3::new(v[3], v[4], v[5]);
                match Unit::try_new(b - a, 1e-300) {
                    Some(axis) => {
                        p.rotation = *Rotation3::from_axis_angle(&axis, v[6].to_radians()).matrix();
                        p.pivot = a;
                    }
                    None => {
                        self.err(
                            d.span,
                            kw,
                            At::Item(4, "B1"),
                            "the rotation axis has no length".into(),
                        );
                        return None;
                    }
                }
            }
            placement = Some(p);
        }
        let scope = Scope {
            prefix: format!("{}.", name.to_ascii_uppercase()),
            node_offset: self.max_node,
            element_offset: self.max_element,
            placement,
        };
        if self.max_node > 0 || self.max_element > 0 {
            self.warn(format!(
                "instance {name}: node ids offset by {}, element ids by {}, to keep them unique",
                self.max_node, self.max_element
            ));
        }
        if self
            .instances
            .insert(name.to_ascii_uppercase(), scope.clone())
            .is_some()
        {
            self.err(
                kw.span,
                kw,
                At::Param("NAME"),
                format!("duplicate instance {name:?}"),
            );
            return None;
        }
        Some(scope)
    }
}

const SYSTEM_ITEMS: [&str; 9] = ["XA", "YA", "ZA", "XB", "YB", "ZB", "XC", "YC", "ZC"];
const ROTATION_ITEMS: [&str; 7] = ["A1", "A2", "A3", "B1", "B2", "B3", "ANGLE"];
/// Abaqus's default first beam-section axis when none is given.
const ABAQUS_DEFAULT_N1: [f64; 3] = [0.0, 0.0, -1.0];

/// Orthonormal axes from an origin, a point on the local x axis and one in the xy plane.
fn local_axes(
    a: Vector3<f64>,
    b: Vector3<f64>,
    c: Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let e1 = (b - a).try_normalize(1e-300)?;
    let w = c - a;
    let e2 = (w - e1 * e1.dot(&w)).try_normalize(1e-12 * w.norm().max(1e-300))?;
    Some((e1, e2, e1.cross(&e2)))
}

/// Groups lines into (keyword, data lines) blocks; data before the first keyword is
/// dropped (it cannot mean anything).
fn group(all: Vec<Line>) -> Vec<(Keyword, Vec<DataLine>)> {
    let mut out: Vec<(Keyword, Vec<DataLine>)> = Vec::new();
    for l in all {
        match l {
            Line::Keyword(k) => out.push((k, Vec::new())),
            Line::Data(d) => {
                if let Some(last) = out.last_mut() {
                    last.1.push(d);
                }
            }
        }
    }
    out
}

/// A positive id (Abaqus labels).
fn parse_id(s: &str) -> Result<Id, String> {
    let t = s.trim();
    match t.parse::<i64>() {
        Ok(v) if v > 0 && v <= i64::from(i32::MAX) => Ok(v as Id),
        Ok(v) if v <= 0 => Err(format!("expected a positive integer, found {v}")),
        Ok(v) => Err(format!("id {v} is above 2147483647")),
        Err(_) => Err(format!(
            "expected a positive integer, found {}",
            crate::source::quoted(t.as_bytes())
        )),
    }
}

/// A real as Abaqus writes them (`1.`, `-.5`, `2.1E+11`, `2.1e11`, `1.5D3`).
fn parse_real(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() || t.len() > 64 {
        return None;
    }
    let v = t
        .parse::<f64>()
        .ok()
        .or_else(|| t.replace(['d', 'D'], "e").parse::<f64>().ok())?;
    // Rust accepts `inf` and `nan`: a deck value never means those
    v.is_finite().then_some(v)
}

/// Compresses sorted ids into ranges.
fn ranges(ids: &[Id]) -> Vec<IdRange> {
    let mut out: Vec<IdRange> = Vec::new();
    for &id in ids {
        match out.last_mut() {
            Some(r) if r.last.checked_add(1) == Some(id) => r.last = id,
            Some(r) if r.last == id => {}
            _ => out.push(IdRange {
                first: id,
                last: id,
            }),
        }
    }
    out
}

mod resolve;

fn reader(opts: &ReadOptions) -> Reader<'_> {
    Reader {
        opts,
        model: Model::new(DeckFormat::Inp, opts.units),
        errors: Vec::new(),
        more: 0,
        stack: Vec::new(),
        nsets: BTreeMap::new(),
        elsets: BTreeMap::new(),
        set_names: HashMap::new(),
        set_order: Vec::new(),
        materials: HashMap::new(),
        current_material: None,
        system: 0,
        next_coord: 0,
        sections: Vec::new(),
        pending: Vec::new(),
        mass_elements: Vec::new(),
        parts: HashMap::new(),
        instances: HashMap::new(),
        max_node: 0,
        max_element: 0,
    }
}

/// Reads an Abaqus / CalculiX deck (its `*INCLUDE`s too) into a model in SI, resolved
/// and checked.
pub fn read_inp(path: &Path, opts: &ReadOptions) -> Result<Model, ReadError> {
    let mut r = reader(opts);
    let mut all = Vec::new();
    r.collect(path, None, &mut all);
    if r.errors.is_empty() {
        r.run(all);
    }
    r.finish()
}

/// Reads a deck held in memory (tests, fuzzing); `*INCLUDE` paths are relative to the
/// current directory.
pub fn read_inp_bytes(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<Model, ReadError> {
    let mut r = reader(opts);
    let id = r
        .model
        .sources
        .add(SourceFile::new(PathBuf::from(name), bytes.to_vec()));
    let mut all = Vec::new();
    for l in lines(r.model.sources.file(id).bytes(), id) {
        match &l {
            Line::Keyword(k) if k.name == "INCLUDE" => match k.value("INPUT") {
                Some(f) => {
                    let p = PathBuf::from(&f.text);
                    r.collect(&p, Some(f.span), &mut all);
                }
                None => r.error(
                    Diagnostic::at(k.span, "*INCLUDE needs INPUT=file").with_card("*INCLUDE"),
                ),
            },
            _ => all.push(l),
        }
    }
    if r.errors.is_empty() {
        r.run(all);
    }
    r.finish()
}
