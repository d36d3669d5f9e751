//! Mesh files: WAMIT low-order GDF (`.gdf`), Nemoh (`.dat`) and ASCII STL (`.stl`),
//! written and read. The layouts, field by field, are in `formats/mesh.md`.
//!
//! Numbers are written in Rust's shortest round-trip form (`1.25e0`), so a written mesh
//! reads back bit for bit. GDF and Nemoh files hold the wetted hull panels only (a lid
//! or the panels above the waterline go in files of their own, see
//! [`HydroMesh::lid_only`] and [`HydroMesh::dry_only`]; Nemoh's node list holds the
//! vertices those panels use); STL holds a `solid hull` and, when there is a lid or
//! there are panels above the waterline, a `solid lid` and a `solid dry`, always as the
//! whole body (STL has no symmetry flag).

use std::collections::HashMap;
use std::fmt;
use std::io::{self, Write};
use std::path::Path;

use nalgebra::Point3;

use super::HydroMesh;

/// The mesh file formats, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// WAMIT low-order geometric data file (`.gdf`).
    Gdf,
    /// Nemoh mesh (`.dat`).
    Nemoh,
    /// ASCII STL (`.stl`).
    Stl,
}

impl MeshFormat {
    /// The format of a path by its extension (case-insensitive).
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gdf" => Some(MeshFormat::Gdf),
            "dat" => Some(MeshFormat::Nemoh),
            "stl" => Some(MeshFormat::Stl),
            _ => None,
        }
    }
}

impl HydroMesh {
    /// The lid as a mesh of its own: its panels as `panels` (normals down), same
    /// vertices and symmetry.
    pub fn lid_only(&self) -> HydroMesh {
        HydroMesh {
            vertices_earth: self.vertices_earth.clone(),
            panels: self.lid_panels.clone(),
            lid_panels: Vec::new(),
            dry_panels: Vec::new(),
            symmetric_y: self.symmetric_y,
        }
        .compacted()
    }

    /// The panels above the waterline as a mesh of their own: as `panels` (normals out),
    /// same vertices and symmetry.
    pub fn dry_only(&self) -> HydroMesh {
        HydroMesh {
            vertices_earth: self.vertices_earth.clone(),
            panels: self.dry_panels.clone(),
            lid_panels: Vec::new(),
            dry_panels: Vec::new(),
            symmetric_y: self.symmetric_y,
        }
        .compacted()
    }

    /// The same mesh with only the vertices its panels (hull, lid and dry) use, in order
    /// of first use.
    pub fn compacted(&self) -> HydroMesh {
        let mut map = vec![u32::MAX; self.vertices_earth.len()];
        let mut vertices = Vec::new();
        let mut renumber = |list: &[[u32; 4]]| -> Vec<[u32; 4]> {
            list.iter()
                .map(|p| {
                    p.map(|i| {
                        if map[i as usize] == u32::MAX {
                            map[i as usize] = vertices.len() as u32;
                            vertices.push(self.vertices_earth[i as usize]);
                        }
                        map[i as usize]
                    })
                })
                .collect()
        };
        let panels = renumber(&self.panels);
        let lid_panels = renumber(&self.lid_panels);
        let dry_panels = renumber(&self.dry_panels);
        HydroMesh {
            vertices_earth: vertices,
            panels,
            lid_panels,
            dry_panels,
            symmetric_y: self.symmetric_y,
        }
    }
}

fn xyz(out: &mut impl Write, p: &Point3<f64>) -> io::Result<()> {
    writeln!(out, "  {:e} {:e} {:e}", p.x, p.y, p.z)
}

/// Writes the hull panels of `mesh` in `format`; `title` goes in the header where the
/// format has one, `g_m_s2` in the GDF's GRAV field.
pub fn write_mesh(
    mesh: &HydroMesh,
    format: MeshFormat,
    title: &str,
    g_m_s2: f64,
    out: &mut impl Write,
) -> io::Result<()> {
    let title: String = title.chars().filter(|c| *c != '\n' && *c != '\r').collect();
    match format {
        MeshFormat::Gdf => {
            writeln!(out, "{title}")?;
            writeln!(out, "1.0 {g_m_s2:e}   ULEN GRAV")?;
            writeln!(out, "0 {}   ISX ISY", u8::from(mesh.symmetric_y))?;
            writeln!(out, "{}   NPAN", mesh.panels.len())?;
            for p in &mesh.panels {
                for &i in p {
                    xyz(out, &mesh.vertices_earth[i as usize])?;
                }
            }
            Ok(())
        }
        MeshFormat::Nemoh => {
            // the hull panels' own vertices only
            let mesh = &HydroMesh {
                lid_panels: Vec::new(),
                dry_panels: Vec::new(),
                ..mesh.clone()
            }
            .compacted();
            writeln!(out, "2 {}", u8::from(mesh.symmetric_y))?;
            for (i, p) in mesh.vertices_earth.iter().enumerate() {
                writeln!(out, "{} {:e} {:e} {:e}", i + 1, p.x, p.y, p.z)?;
            }
            writeln!(out, "0 0. 0. 0.")?;
            for p in &mesh.panels {
                writeln!(out, "{} {} {} {}", p[0] + 1, p[1] + 1, p[2] + 1, p[3] + 1)?;
            }
            writeln!(out, "0 0 0 0")
        }
        MeshFormat::Stl => {
            let full = mesh.full();
            for (name, panels) in [
                ("hull", &full.panels),
                ("lid", &full.lid_panels),
                ("dry", &full.dry_panels),
            ] {
                if name != "hull" && panels.is_empty() {
                    continue;
                }
                writeln!(out, "solid {name}")?;
                for p in panels {
                    let c = full.corners(p);
                    let tris: &[[usize; 3]] = if c.len() == 3 {
                        &[[0, 1, 2]]
                    } else {
                        &[[0, 1, 2], [0, 2, 3]]
                    };
                    for t in tris {
                        let [a, b, d] = t.map(|k| c[k]);
                        let n = (b - a).cross(&(d - a));
                        let n = if n.norm() > 0.0 { n.normalize() } else { n };
                        writeln!(out, "  facet normal {:e} {:e} {:e}", n.x, n.y, n.z)?;
                        writeln!(out, "    outer loop")?;
                        for q in [a, b, d] {
                            writeln!(out, "      vertex {:e} {:e} {:e}", q.x, q.y, q.z)?;
                        }
                        writeln!(out, "    endloop")?;
                        writeln!(out, "  endfacet")?;
                    }
                }
                writeln!(out, "endsolid {name}")?;
            }
            Ok(())
        }
    }
}

/// A mesh file that cannot be read: the file, the 1-based line and column (0 when the
/// problem is not at one place) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshFileError {
    /// The file, as given.
    pub path: String,
    /// Line (1-based; 0 for the whole file).
    pub line: usize,
    /// Column (1-based; 0 for the whole line).
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MeshFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (0, _) => write!(f, "{}: {}", self.path, self.message),
            (l, 0) => write!(f, "{}:{l}: {}", self.path, self.message),
            (l, c) => write!(f, "{}:{l}:{c}: {}", self.path, self.message),
        }
    }
}

impl std::error::Error for MeshFileError {}

/// A whitespace-separated token with its 1-based line and column.
struct Tok<'a> {
    text: &'a str,
    line: usize,
    col: usize,
}

struct Reader<'a> {
    path: String,
    lines: Vec<&'a str>,
    toks: Vec<Tok<'a>>,
    pos: usize,
}

impl<'a> Reader<'a> {
    fn new(path: &Path, text: &'a str) -> Reader<'a> {
        Reader {
            path: path.display().to_string(),
            lines: text.lines().collect(),
            toks: Vec::new(),
            pos: 0,
        }
    }
    fn err(&self, line: usize, col: usize, message: impl Into<String>) -> MeshFileError {
        MeshFileError {
            path: self.path.clone(),
            line,
            column: col,
            message: message.into(),
        }
    }
    /// Tokens of the lines from `first` (0-based) on.
    fn tokenize_from(&mut self, first: usize) {
        self.toks.clear();
        self.pos = 0;
        for (i, l) in self.lines.iter().enumerate().skip(first) {
            let mut start = None;
            for (k, ch) in l.char_indices().chain(std::iter::once((l.len(), ' '))) {
                let sep = ch.is_whitespace() || ch == ',';
                match (start, sep) {
                    (None, false) => start = Some(k),
                    (Some(s), true) => {
                        self.toks.push(Tok {
                            text: &l[s..k],
                            line: i + 1,
                            col: s + 1,
                        });
                        start = None;
                    }
                    _ => {}
                }
            }
        }
    }
    fn eof_err(&self, what: &str) -> MeshFileError {
        self.err(
            self.lines.len(),
            0,
            format!("the file ends where {what} was expected"),
        )
    }
    fn number(&mut self, what: &str) -> Result<f64, MeshFileError> {
        let t = self.toks.get(self.pos).ok_or_else(|| self.eof_err(what))?;
        self.pos += 1;
        let v: f64 = t.text.replace(['d', 'D'], "e").parse().map_err(|_| {
            self.err(
                t.line,
                t.col,
                format!("{what}: expected a number, found {:?}", t.text),
            )
        })?;
        if !v.is_finite() {
            return Err(self.err(t.line, t.col, format!("{what}: {v} is not finite")));
        }
        Ok(v)
    }
    fn integer(&mut self, what: &str) -> Result<(i64, usize, usize), MeshFileError> {
        let t = self.toks.get(self.pos).ok_or_else(|| self.eof_err(what))?;
        self.pos += 1;
        let v: i64 = t.text.parse().map_err(|_| {
            self.err(
                t.line,
                t.col,
                format!("{what}: expected an integer, found {:?}", t.text),
            )
        })?;
        Ok((v, t.line, t.col))
    }
    /// The first `n` tokens of line `i` (0-based) as text with their columns.
    fn line_tokens(&self, i: usize) -> Vec<(usize, &'a str)> {
        let Some(l) = self.lines.get(i) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let mut start = None;
        for (k, ch) in l.char_indices().chain(std::iter::once((l.len(), ' '))) {
            let sep = ch.is_whitespace() || ch == ',';
            match (start, sep) {
                (None, false) => start = Some(k),
                (Some(s), true) => {
                    out.push((s + 1, &l[s..k]));
                    start = None;
                }
                _ => {}
            }
        }
        out
    }
}

/// Builds shared vertices from panel corner coordinates (equal coordinates, one vertex).
#[derive(Default)]
struct Welder {
    index: HashMap<[u64; 3], u32>,
    vertices: Vec<Point3<f64>>,
}

impl Welder {
    fn id(&mut self, p: Point3<f64>) -> u32 {
        // +0.0 and −0.0 are the same point
        let key = [p.x + 0.0, p.y + 0.0, p.z + 0.0].map(f64::to_bits);
        *self.index.entry(key).or_insert_with(|| {
            self.vertices.push(p);
            (self.vertices.len() - 1) as u32
        })
    }
}

/// Panels as read, each with the line and column (1-based) it starts at, checked by
/// [`PanelList::finish`]: a panel with fewer than three distinct corners, one of zero area
/// or one that repeats another's corners is an error at its line (a duplicated panel
/// counts twice in every integral: twice the added mass, silently).
#[derive(Default)]
struct PanelList {
    panels: Vec<[u32; 4]>,
    lines: Vec<(usize, usize)>,
}

impl PanelList {
    /// Adds the panel of corners `c` read from `at` (line, column).
    fn push(&mut self, r: &Reader, c: [u32; 4], at: (usize, usize)) -> Result<(), MeshFileError> {
        let p = panel(c).ok_or_else(|| {
            r.err(
                at.0,
                at.1,
                format!(
                    "panel {} has fewer than three distinct corners",
                    self.panels.len() + 1
                ),
            )
        })?;
        self.panels.push(p);
        self.lines.push(at);
        Ok(())
    }

    /// The panels, every one of positive area and none repeated.
    fn finish(self, r: &Reader, vertices: &[Point3<f64>]) -> Result<Vec<[u32; 4]>, MeshFileError> {
        let scale = vertices
            .iter()
            .map(|p| p.coords.norm())
            .fold(1.0f64, f64::max);
        let mut seen: HashMap<Vec<u32>, usize> = HashMap::new();
        for (k, p) in self.panels.iter().enumerate() {
            let c = p.map(|i| vertices[i as usize]);
            let area = 0.5 * (c[2] - c[0]).cross(&(c[3] - c[1])).norm();
            if area.is_nan() || area <= 1e-14 * scale * scale {
                return Err(r.err(
                    self.lines[k].0,
                    self.lines[k].1,
                    format!("panel {} has zero area (its corners are on a line)", k + 1),
                ));
            }
            let mut key: Vec<u32> = p.to_vec();
            key.sort_unstable();
            key.dedup();
            if let Some(first) = seen.insert(key, k) {
                return Err(r.err(
                    self.lines[k].0,
                    self.lines[k].1,
                    format!(
                        "panel {} has the corners of panel {} (line {}): a panel given twice \
                         counts twice in every integral",
                        k + 1,
                        first + 1,
                        self.lines[first].0
                    ),
                ));
            }
        }
        Ok(self.panels)
    }
}

/// A panel from its corner ids: four distinct corners, or a triangle (one corner
/// repeated, stored last); `None` when fewer than three corners are distinct.
fn panel(c: [u32; 4]) -> Option<[u32; 4]> {
    let mut d: Vec<u32> = Vec::with_capacity(4);
    for k in 0..4 {
        if c[k] != c[(k + 1) % 4] {
            d.push(c[k]);
        }
    }
    match d.len() {
        4 => Some(c),
        3 => Some([d[0], d[1], d[2], d[2]]),
        _ => None,
    }
}

/// Reads a mesh file (format by extension): GDF (ULEN applied, ISX = 1 expanded into the
/// whole body mirrored about x = 0, ISY = 1 kept as [`HydroMesh::symmetric_y`]), Nemoh
/// (its symmetry flag kept) or ASCII STL (a solid named `lid` goes to the lid panels).
pub fn read_mesh(path: &Path) -> Result<HydroMesh, MeshFileError> {
    let whole = |message: String| MeshFileError {
        path: path.display().to_string(),
        line: 0,
        column: 0,
        message,
    };
    let format = MeshFormat::from_path(path).ok_or_else(|| {
        whole("unknown mesh extension: use .gdf (WAMIT), .dat (Nemoh) or .stl".into())
    })?;
    let text = std::fs::read_to_string(path).map_err(|e| whole(e.to_string()))?;
    let mut r = Reader::new(path, &text);
    match format {
        MeshFormat::Gdf => read_gdf(&mut r),
        MeshFormat::Nemoh => read_nemoh(&mut r),
        MeshFormat::Stl => read_stl(&mut r),
    }
}

fn read_gdf(r: &mut Reader) -> Result<HydroMesh, MeshFileError> {
    if r.lines.len() < 4 {
        return Err(r.err(
            r.lines.len().max(1),
            0,
            "a GDF file starts with 4 header lines (title; ULEN GRAV; ISX ISY; NPAN)",
        ));
    }
    let field =
        |r: &Reader, line: usize, k: usize, what: &str| -> Result<(usize, String), MeshFileError> {
            let toks = r.line_tokens(line);
            toks.get(k)
                .map(|(c, t)| (*c, t.to_string()))
                .ok_or_else(|| r.err(line + 1, 0, format!("{what} is missing")))
        };
    let num = |r: &Reader, line: usize, k: usize, what: &str| -> Result<f64, MeshFileError> {
        let (col, t) = field(r, line, k, what)?;
        t.replace(['d', 'D'], "e")
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                r.err(
                    line + 1,
                    col,
                    format!("{what}: expected a number, found {t:?}"),
                )
            })
    };
    let int =
        |r: &Reader, line: usize, k: usize, what: &str| -> Result<(usize, i64), MeshFileError> {
            let (col, t) = field(r, line, k, what)?;
            t.parse::<i64>().map(|v| (col, v)).map_err(|_| {
                r.err(
                    line + 1,
                    col,
                    format!("{what}: expected an integer, found {t:?}"),
                )
            })
        };
    let ulen = num(r, 1, 0, "ULEN")?;
    if ulen <= 0.0 {
        let (col, _) = field(r, 1, 0, "ULEN")?;
        return Err(r.err(2, col, format!("ULEN {ulen}: must be positive")));
    }
    num(r, 1, 1, "GRAV")?;
    let mut flags = [false; 2];
    for (k, name) in ["ISX", "ISY"].iter().enumerate() {
        let (col, v) = int(r, 2, k, name)?;
        if v != 0 && v != 1 {
            return Err(r.err(3, col, format!("{name} {v}: must be 0 or 1")));
        }
        flags[k] = v == 1;
    }
    let (col, npan) = int(r, 3, 0, "NPAN")?;
    if npan < 0 {
        return Err(r.err(4, col, format!("NPAN {npan}: must not be negative")));
    }
    r.tokenize_from(4);
    let mut w = Welder::default();
    let mut panels = PanelList::default();
    for k in 0..npan as usize {
        let at = r.toks.get(r.pos).map_or((0, 0), |t| (t.line, t.col));
        let mut c = [0u32; 4];
        for (j, slot) in c.iter_mut().enumerate() {
            let what = format!("panel {} vertex {} ", k + 1, j + 1);
            let x = r.number(&format!("{what}x"))?;
            let y = r.number(&format!("{what}y"))?;
            let z = r.number(&format!("{what}z"))?;
            *slot = w.id(Point3::new(x * ulen, y * ulen, z * ulen));
        }
        panels.push(r, c, at)?;
    }
    let panels = panels.finish(r, &w.vertices)?;
    if let Some(t) = r.toks.get(r.pos) {
        return Err(r.err(
            t.line,
            t.col,
            format!("more numbers than the NPAN = {npan} panels hold"),
        ));
    }
    let mut mesh = HydroMesh {
        vertices_earth: w.vertices,
        panels,
        lid_panels: Vec::new(),
        dry_panels: Vec::new(),
        symmetric_y: flags[1],
    };
    if flags[0] {
        // mirror about x = 0 into the whole body, reversed corners keep the normals out
        let n = mesh.vertices_earth.len() as u32;
        let mirrored: Vec<Point3<f64>> = mesh
            .vertices_earth
            .iter()
            .map(|p| Point3::new(-p.x, p.y, p.z))
            .collect();
        mesh.vertices_earth.extend(mirrored);
        let extra: Vec<[u32; 4]> = mesh
            .panels
            .iter()
            .map(|p| {
                if HydroMesh::is_triangle(p) {
                    [p[0] + n, p[2] + n, p[1] + n, p[1] + n]
                } else {
                    [p[0] + n, p[3] + n, p[2] + n, p[1] + n]
                }
            })
            .collect();
        mesh.panels.extend(extra);
    }
    Ok(mesh)
}

fn read_nemoh(r: &mut Reader) -> Result<HydroMesh, MeshFileError> {
    r.tokenize_from(0);
    let (two, line, col) = r.integer("the header's first number (2)")?;
    if two != 2 {
        return Err(r.err(
            line,
            col,
            format!("a Nemoh mesh starts with 2, found {two}"),
        ));
    }
    let (isym, line, col) = r.integer("the symmetry flag")?;
    if isym != 0 && isym != 1 {
        return Err(r.err(line, col, format!("symmetry flag {isym}: must be 0 or 1")));
    }
    let mut ids: HashMap<i64, u32> = HashMap::new();
    let mut vertices = Vec::new();
    loop {
        let (id, line, col) = r.integer("a node number (0 ends the nodes)")?;
        let x = r.number("node x")?;
        let y = r.number("node y")?;
        let z = r.number("node z")?;
        if id == 0 {
            break;
        }
        if ids.insert(id, vertices.len() as u32).is_some() {
            return Err(r.err(line, col, format!("node {id} is defined twice")));
        }
        vertices.push(Point3::new(x, y, z));
    }
    let mut panels = PanelList::default();
    loop {
        let mut read = [(0i64, 0usize, 0usize); 4];
        for slot in read.iter_mut() {
            *slot = r.integer("a panel's node number (0 0 0 0 ends the panels)")?;
        }
        if read.iter().all(|t| t.0 == 0) {
            break;
        }
        let mut c = [0u32; 4];
        for (slot, &(id, line, col)) in c.iter_mut().zip(&read) {
            *slot = *ids.get(&id).ok_or_else(|| {
                r.err(
                    line,
                    col,
                    if id == 0 {
                        "node 0 in a panel: only 0 0 0 0 ends the panels".to_string()
                    } else {
                        format!("panel names node {id}, which is not defined")
                    },
                )
            })?;
        }
        panels.push(r, c, (read[0].1, read[0].2))?;
    }
    let panels = panels.finish(r, &vertices)?;
    Ok(HydroMesh {
        vertices_earth: vertices,
        panels,
        lid_panels: Vec::new(),
        dry_panels: Vec::new(),
        symmetric_y: isym == 1,
    })
}

fn read_stl(r: &mut Reader) -> Result<HydroMesh, MeshFileError> {
    r.tokenize_from(0);
    let mut w = Welder::default();
    let mut hull = PanelList::default();
    let mut lid = PanelList::default();
    let mut dry = PanelList::default();
    let expect = |r: &mut Reader, word: &str| -> Result<(), MeshFileError> {
        match r.toks.get(r.pos) {
            Some(t) if t.text.eq_ignore_ascii_case(word) => {
                r.pos += 1;
                Ok(())
            }
            Some(t) => Err(r.err(
                t.line,
                t.col,
                format!("expected {word:?}, found {:?}", t.text),
            )),
            None => Err(r.eof_err(&format!("{word:?}"))),
        }
    };
    if r.toks.is_empty() {
        return Err(r.err(0, 0, "the file is empty"));
    }
    while r.pos < r.toks.len() {
        expect(r, "solid")?;
        let line = r.toks[r.pos - 1].line;
        let mut name = String::new();
        while r.pos < r.toks.len() && r.toks[r.pos].line == line {
            name.push_str(r.toks[r.pos].text);
            r.pos += 1;
        }
        let is_lid = name.eq_ignore_ascii_case("lid");
        let is_dry = name.eq_ignore_ascii_case("dry");
        loop {
            match r.toks.get(r.pos) {
                Some(t) if t.text.eq_ignore_ascii_case("endsolid") => {
                    let line = t.line;
                    r.pos += 1;
                    while r.pos < r.toks.len() && r.toks[r.pos].line == line {
                        r.pos += 1;
                    }
                    break;
                }
                Some(_) => {}
                None => return Err(r.eof_err("\"endsolid\"")),
            }
            let facet_at = r.toks.get(r.pos).map_or((0, 0), |t| (t.line, t.col));
            expect(r, "facet")?;
            expect(r, "normal")?;
            for _ in 0..3 {
                r.number("facet normal component")?;
            }
            expect(r, "outer")?;
            expect(r, "loop")?;
            let mut c = [0u32; 4];
            for k in 0..3 {
                expect(r, "vertex")?;
                let x = r.number("vertex x")?;
                let y = r.number("vertex y")?;
                let z = r.number("vertex z")?;
                c[k] = w.id(Point3::new(x, y, z));
            }
            c[3] = c[2];
            expect(r, "endloop")?;
            expect(r, "endfacet")?;
            let list = if is_lid {
                &mut lid
            } else if is_dry {
                &mut dry
            } else {
                &mut hull
            };
            list.push(r, c, facet_at)?;
        }
    }
    let (hull, lid, dry) = (
        hull.finish(r, &w.vertices)?,
        lid.finish(r, &w.vertices)?,
        dry.finish(r, &w.vertices)?,
    );
    Ok(HydroMesh {
        vertices_earth: w.vertices,
        panels: hull,
        lid_panels: lid,
        dry_panels: dry,
        symmetric_y: false,
    })
}
