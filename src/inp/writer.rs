//! Writing a model as an Abaqus / CalculiX input deck (flat: no parts or instances).
//!
//! Values are written in the model's deck unit system. Elements are grouped by what
//! their section needs to say (property, shell offset, beam orientation, non-structural
//! mass); each group is an element set `<property name>` (with a suffix when a property
//! needs several) with one section keyword. Point masses are MASS and ROTARYI elements;
//! one with an offset sits on a node of its own, tied to its grid by `*RIGID BODY`.
//! What cannot be said in INP is returned in [`InpReport::lost`], never dropped silently.

use std::collections::{BTreeMap, HashMap};
use std::io::{self, Write};

use nalgebra::{Matrix3, Point3};

use crate::model::mass::{conm2_in_model, element_measure, nsm_per_element};
use crate::model::{
    CoordKind, ElementData, ElementKind, Id, Model, Orientation, PointMassKind, Property,
    PropertyMass, Section,
};

/// How to write.
#[derive(Debug, Clone, Copy, Default)]
pub struct InpOptions {
    /// Write non-structural mass as extra density of a copy of the section's material
    /// instead of `*NONSTRUCTURAL MASS` (which CalculiX ignores). The mass of every
    /// element is the same either way.
    pub nsm_as_density: bool,
    /// Write for CalculiX: non-structural mass as density, `*RIGID BODY, NSET=` (not
    /// `TIE NSET=`), and beam sections CalculiX has no shape for (I, L, general
    /// constants) as rectangles of the same area, so the mass is the same.
    pub calculix: bool,
}

/// What a written deck could not carry.
#[derive(Debug, Clone, Default)]
pub struct InpReport {
    /// One line per kind of loss, with a count.
    pub lost: Vec<String>,
}

/// Writes `model` as INP with the default options.
pub fn write_inp(model: &Model, out: &mut impl Write) -> io::Result<InpReport> {
    write_inp_with(model, out, InpOptions::default())
}

/// A real as INP text: the shortest form that reads back to the same double.
fn real(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v:?}")
}

/// A name INP can take: letters, digits and `_-.` kept, anything else `_`; it must not
/// start with a digit.
fn inp_name(s: &str) -> String {
    let mut n: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_-.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !n.starts_with(|c: char| c.is_ascii_alphabetic()) {
        n.insert(0, 'S');
    }
    n.truncate(80);
    n
}

/// Writes ids `per_line` to a line.
fn id_lines(out: &mut impl Write, ids: &[Id]) -> io::Result<()> {
    for chunk in ids.chunks(10) {
        let s: Vec<String> = chunk.iter().map(|i| i.to_string()).collect();
        writeln!(out, "{}", s.join(", "))?;
    }
    Ok(())
}

/// The key elements are grouped by: each group is one element set with one section.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct GroupKey {
    pid: Id,
    /// Shell offset (bits of the f64, m).
    zoffs: u64,
    /// Beam orientation vector (bits).
    n1: [u64; 3],
    /// Non-structural mass per measure from NSM cards (bits, kg/m² or kg/m).
    nsm: u64,
    /// Membrane: written as M3D elements.
    line: bool,
}

/// Writes `model` as INP.
pub fn write_inp_with(
    model: &Model,
    out: &mut impl Write,
    opts: InpOptions,
) -> io::Result<InpReport> {
    let opts = InpOptions {
        nsm_as_density: opts.nsm_as_density || opts.calculix,
        ..opts
    };
    // INP has no WTMASS: masses go out in the unit system's own mass unit, so that the
    // deck read back (WTMASS 1) has the model's mass. `model.si_factors()` would fold a
    // BDF's WTMASS in and divide it back out (32× or 386× too heavy for decks in lbm).
    let f = crate::units::SiFactors::new(model.units, 1.0);
    let l = f.length;
    let mut lost: BTreeMap<String, usize> = BTreeMap::new();
    let mut lose = |what: String| *lost.entry(what).or_insert(0) += 1;

    writeln!(
        out,
        "** written by seaload {} ({} units)",
        env!("CARGO_PKG_VERSION"),
        model.units
    )?;
    writeln!(out, "*HEADING")?;
    let src = model
        .sources
        .files()
        .first()
        .map_or(String::new(), |s| s.path.display().to_string());
    writeln!(out, "seaload: {src}")?;

    // ---- nodes (basic-frame positions), and the extra nodes of offset masses ----
    writeln!(out, "*NODE")?;
    for n in &model.nodes {
        let p = n.position_model;
        writeln!(
            out,
            "{}, {}, {}, {}",
            n.id,
            real(p.x / l),
            real(p.y / l),
            real(p.z / l)
        )?;
    }
    let mut next_node = model.nodes.iter().map(|n| n.id).max().unwrap_or(0);
    let mut next_element = model
        .elements
        .iter()
        .map(|e| e.id)
        .chain(model.point_masses.iter().map(|p| p.id))
        .chain(model.rigid.iter().map(|r| r.id))
        .max()
        .unwrap_or(0);
    // offset masses: (mass element id, new node, grid)
    struct Placed {
        id: Id,
        node: Id,
        grid: Id,
        mass: f64,
        inertia: Matrix3<f64>,
    }
    let mut placed: Vec<Placed> = Vec::new();
    for pm in &model.point_masses {
        let Some(grid) = model.position(pm.node) else {
            lose("point masses on a missing grid".to_string());
            continue;
        };
        match &pm.kind {
            PointMassKind::Conm2 {
                cid,
                mass,
                offset,
                inertia,
            } => {
                let (pos, inertia_model) = conm2_in_model(model, grid, *cid, offset, inertia);
                let node = if (pos - grid).norm() > 0.0 {
                    next_node += 1;
                    // a block of its own: the node is in no set
                    writeln!(out, "*NODE")?;
                    writeln!(
                        out,
                        "{}, {}, {}, {}",
                        next_node,
                        real(pos.x / l),
                        real(pos.y / l),
                        real(pos.z / l)
                    )?;
                    next_node
                } else {
                    pm.node
                };
                placed.push(Placed {
                    id: pm.id,
                    node,
                    grid: pm.node,
                    mass: *mass,
                    inertia: inertia_model,
                });
            }
            PointMassKind::Conm1 { .. } => lose("CONM1 mass matrices (no INP equivalent)".into()),
            PointMassKind::Cmass2 { .. } => lose("CMASS2 scalar masses".into()),
        }
    }

    // ---- structural elements, grouped ----
    let mut measure = HashMap::new();
    if model.nsm_set.is_some() {
        for e in &model.elements {
            if let Ok(Some(m)) = element_measure(model, e) {
                measure.insert(e.id, m);
            }
        }
    }
    let mut warnings = Vec::new();
    let extra = nsm_per_element(model, &measure, &mut warnings);
    let mut groups: BTreeMap<GroupKey, Vec<usize>> = BTreeMap::new();
    for (i, e) in model.elements.iter().enumerate() {
        let mut key = GroupKey {
            pid: e.pid,
            zoffs: 0,
            n1: [0; 3],
            nsm: extra.get(&e.id).copied().unwrap_or(0.0).to_bits(),
            line: e.kind.is_line(),
        };
        match &e.data {
            ElementData::Shell(s) => {
                key.zoffs = s.zoffs.unwrap_or(0.0).to_bits();
                if s.thickness
                    .as_ref()
                    .is_some_and(|t| t.iter().any(|x| x.is_some()))
                {
                    lose("shell corner thicknesses (the section's thickness is written)".into());
                }
            }
            ElementData::Line(d) => {
                let v = match d.orientation {
                    Orientation::Vector(v) => v,
                    Orientation::Grid(g0) => {
                        match (model.position(g0), model.position(e.nodes[0])) {
                            (Some(a), Some(b)) => (a - b).into(),
                            _ => [0.0, 0.0, -1.0],
                        }
                    }
                    Orientation::None => [0.0, 0.0, -1.0],
                };
                key.n1 = v.map(f64::to_bits);
                if d.offsets.iter().flatten().any(|&x| x != 0.0) {
                    lose("bar/beam end offsets (WA, WB)".into());
                }
                if d.pins != [0, 0] {
                    lose("bar/beam pin flags".into());
                }
            }
            ElementData::Conrod(_) => {}
            ElementData::None => {}
        }
        groups.entry(key).or_default().push(i);
    }
    let prop_of: HashMap<Id, &Property> = model.properties.iter().map(|p| (p.id, p)).collect();
    let mut group_names: Vec<(GroupKey, String)> = Vec::new();
    let mut per_prop: HashMap<Id, usize> = HashMap::new();
    for key in groups.keys() {
        let base = match prop_of.get(&key.pid).and_then(|p| p.name.as_deref()) {
            Some(n) => inp_name(n),
            None => format!("P{}", key.pid),
        };
        let k = per_prop.entry(key.pid).or_insert(0);
        *k += 1;
        let name = if *k == 1 { base } else { format!("{base}-{k}") };
        group_names.push((key.clone(), name));
    }
    for (key, name) in &group_names {
        let members = &groups[key];
        let membrane = matches!(
            prop_of.get(&key.pid).map(|p| &p.section),
            Some(Section::Shell { membrane: true, .. })
        );
        // one *ELEMENT block per Abaqus type
        let mut by_type: BTreeMap<&'static str, Vec<usize>> = BTreeMap::new();
        for &i in members {
            let e = &model.elements[i];
            let mut kind = e.kind;
            if e.nodes.contains(&0) {
                // a quadratic element without some mid-side nodes: its corners only
                kind = match kind {
                    ElementKind::Tria6 => ElementKind::Tria3,
                    ElementKind::Quad8 => ElementKind::Quad4,
                    ElementKind::Tetra10 => ElementKind::Tetra4,
                    ElementKind::Penta15 => ElementKind::Penta6,
                    ElementKind::Hexa20 => ElementKind::Hexa8,
                    k => k,
                };
                lose(
                    "quadratic elements missing mid-side nodes (written with their corners)".into(),
                );
            }
            let ty = match (kind, membrane) {
                (ElementKind::Tria3, false) => "S3",
                (ElementKind::Tria3, true) => "M3D3",
                (ElementKind::Quad4 | ElementKind::Shear, false) => "S4",
                (ElementKind::Quad4 | ElementKind::Shear, true) => "M3D4",
                (ElementKind::Tria6, false) => "STRI65",
                (ElementKind::Tria6, true) => "M3D6",
                (ElementKind::Quad8, false) => "S8R",
                (ElementKind::Quad8, true) => "M3D8",
                (ElementKind::Bar | ElementKind::Beam, _) => "B31",
                (ElementKind::Rod | ElementKind::Conrod, _) => "T3D2",
                (ElementKind::Tetra4, _) => "C3D4",
                (ElementKind::Tetra10, _) => "C3D10",
                (ElementKind::Penta6, _) => "C3D6",
                (ElementKind::Penta15, _) => "C3D15",
                (ElementKind::Hexa8, _) => "C3D8",
                (ElementKind::Hexa20, _) => "C3D20",
                (ElementKind::Pyram5 | ElementKind::Pyram13, _) => {
                    lose("pyramid elements (no INP equivalent)".into());
                    continue;
                }
            };
            by_type.entry(ty).or_default().push(i);
        }
        for (ty, list) in by_type {
            writeln!(out, "*ELEMENT, TYPE={ty}, ELSET={name}")?;
            for i in list {
                let e = &model.elements[i];
                let mut nodes: Vec<Id> = e.nodes.iter().copied().collect();
                if nodes.contains(&0) {
                    nodes.truncate(e.kind.corners());
                }
                let nodes = match e.kind {
                    _ if nodes.len() == e.kind.corners() && !e.kind.is_line() => nodes,
                    ElementKind::Hexa20 => {
                        let mut v = nodes[..12].to_vec();
                        v.extend_from_slice(&nodes[16..20]);
                        v.extend_from_slice(&nodes[12..16]);
                        v
                    }
                    ElementKind::Penta15 => {
                        let mut v = nodes[..9].to_vec();
                        v.extend_from_slice(&nodes[12..15]);
                        v.extend_from_slice(&nodes[9..12]);
                        v
                    }
                    k if k.is_line() => nodes[..2].to_vec(),
                    _ => nodes,
                };
                let mut fields = vec![e.id.to_string()];
                fields.extend(nodes.iter().map(|n| n.to_string()));
                // at most 16 entries on a line
                let mut lines = fields.chunks(15).peekable();
                while let Some(chunk) = lines.next() {
                    let tail = if lines.peek().is_some() { "," } else { "" };
                    writeln!(out, "{}{tail}", chunk.join(", "))?;
                }
            }
        }
    }

    // ---- named sets (from an INP deck) ----
    for s in &model.sets {
        let kw = if s.nodes {
            "NSET, NSET"
        } else {
            "ELSET, ELSET"
        };
        let name = inp_name(&s.name);
        if group_names
            .iter()
            .any(|(_, g)| g.eq_ignore_ascii_case(&name))
            && !s.nodes
        {
            // a section's own set is already written with its elements
            continue;
        }
        writeln!(out, "*{kw}={name}")?;
        id_lines(out, &s.ids)?;
    }

    // ---- materials ----
    let mat_name = |id: Id| -> String {
        match model.material(id).and_then(|m| m.name.as_deref()) {
            Some(n) => inp_name(n),
            None => format!("M{id}"),
        }
    };
    let write_material =
        |out: &mut dyn Write, name: &str, m: &crate::model::Material, rho: f64| -> io::Result<()> {
            writeln!(out, "*MATERIAL, NAME={name}")?;
            writeln!(out, "*DENSITY")?;
            writeln!(out, "{}", real(rho / f.density))?;
            let nu = m.nu.or_else(|| match (m.e, m.g) {
                (Some(e), Some(g)) if g != 0.0 => Some(e / (2.0 * g) - 1.0),
                _ => None,
            });
            let e = m.e.or(match (m.g, m.nu) {
                (Some(g), Some(nu)) => Some(2.0 * g * (1.0 + nu)),
                _ => None,
            });
            if let Some(e) = e {
                writeln!(out, "*ELASTIC")?;
                writeln!(out, "{}, {}", real(e / f.stress()), real(nu.unwrap_or(0.0)))?;
            }
            Ok(())
        };
    for m in &model.materials {
        if m.e.is_none() && m.g.is_none() {
            lose(format!(
                "elastic constants of {} materials (density written)",
                m.card
            ));
        }
        write_material(out, &mat_name(m.id), m, m.rho)?;
    }

    // ---- sections ----
    let mut copies = 0usize;
    let mut nsm_blocks: Vec<(String, &'static str, f64)> = Vec::new();
    for (key, name) in &group_names {
        let Some(p) = prop_of.get(&key.pid) else {
            lose("elements without a property".into());
            continue;
        };
        let extra_nsm = f64::from_bits(key.nsm);
        let zoffs = f64::from_bits(key.zoffs);
        let n1 = key.n1.map(f64::from_bits);
        // the material a section names, with non-structural mass folded in when asked
        let mut material_for = |out: &mut dyn Write,
                                mid: Id,
                                nsm: f64,
                                measure_per_length: f64|
         -> io::Result<String> {
            if !opts.nsm_as_density || nsm == 0.0 || measure_per_length <= 0.0 {
                return Ok(mat_name(mid));
            }
            let Some(m) = model.material(mid) else {
                return Ok(mat_name(mid));
            };
            copies += 1;
            let name = format!("{}-NSM{copies}", mat_name(mid));
            write_material(out, &name, m, m.rho + nsm / measure_per_length)?;
            Ok(name)
        };
        let mut nsm_keyword = |nsm: f64, units: &'static str| {
            if nsm != 0.0 {
                nsm_blocks.push((name.clone(), units, nsm));
            }
        };
        let n1_line = format!("{}, {}, {}", real(n1[0]), real(n1[1]), real(n1[2]));
        match &p.section {
            Section::Shell { mid, t, nsm, .. } | Section::Shear { mid, t, nsm } => {
                let total = nsm + extra_nsm;
                let kwname = if matches!(p.section, Section::Shell { membrane: true, .. }) {
                    "MEMBRANE SECTION"
                } else {
                    "SHELL SECTION"
                };
                let mname = material_for(out, *mid, total, *t)?;
                let offset = if zoffs != 0.0 && *t > 0.0 {
                    format!(", OFFSET={}", real(zoffs / t))
                } else {
                    String::new()
                };
                writeln!(out, "*{kwname}, ELSET={name}, MATERIAL={mname}{offset}")?;
                writeln!(out, "{}", real(t / l))?;
                if !opts.nsm_as_density {
                    nsm_keyword(total, "MASS PER UNIT AREA");
                }
            }
            Section::Composite { plies, nsm } => {
                writeln!(out, "*SHELL SECTION, ELSET={name}, COMPOSITE")?;
                for ply in plies {
                    writeln!(
                        out,
                        "{}, 3, {}, {}",
                        real(ply.t / l),
                        mat_name(ply.mid),
                        real(ply.theta_deg)
                    )?;
                }
                nsm_keyword(nsm + extra_nsm, "MASS PER UNIT AREA");
                if opts.nsm_as_density && nsm + extra_nsm != 0.0 {
                    lose("non-structural mass of laminates as density (written as *NONSTRUCTURAL MASS)".into());
                }
            }
            Section::BeamShape {
                mid,
                shape,
                dims,
                nsm,
            } => {
                let d = |i: usize| dims.get(i).copied().unwrap_or(0.0) / l;
                let abaqus: Option<(&str, Vec<f64>)> = match &**shape {
                    "BAR" => Some(("RECT", vec![d(0), d(1)])),
                    "ROD" => Some(("CIRC", vec![d(0)])),
                    "TUBE" => Some(("PIPE", vec![d(0), d(0) - d(1)])),
                    "BOX" => Some(("BOX", vec![d(0), d(1), d(3), d(2), d(3), d(2)])),
                    "BOX1" => Some(("BOX", vec![d(0), d(1), d(5), d(2), d(4), d(3)])),
                    "I" => Some(("I", vec![d(0) / 2.0, d(0), d(1), d(2), d(4), d(5), d(3)])),
                    "L" => Some(("L", vec![d(0), d(1), d(2), d(3)])),
                    _ => None,
                };
                let area = match &p.mass {
                    PropertyMass::Line { stations, .. } => stations[0].area,
                    _ => 0.0,
                };
                let total = nsm + extra_nsm;
                let mname = material_for(out, *mid, total, area)?;
                let abaqus = match abaqus {
                    // CalculiX knows these four shapes and no general section
                    ref a
                        if opts.calculix
                            && !matches!(a, Some(("RECT" | "CIRC" | "PIPE" | "BOX", _))) =>
                    {
                        lose(format!(
                            "beam shape {shape} for CalculiX (written as a square of the same area)"
                        ));
                        let side = area.sqrt() / l;
                        Some(("RECT", vec![side, side]))
                    }
                    other => other,
                };
                match abaqus {
                    Some((sec, v)) => {
                        writeln!(
                            out,
                            "*BEAM SECTION, ELSET={name}, MATERIAL={mname}, SECTION={sec}"
                        )?;
                        let s: Vec<String> = v.iter().map(|x| real(*x)).collect();
                        writeln!(out, "{}", s.join(", "))?;
                        writeln!(out, "{n1_line}")?;
                    }
                    None => {
                        // the area is what mass needs: a general section of that area
                        lose(format!(
                            "PBARL/PBEAML shape {shape} (written as a general section of the same area)"
                        ));
                        let m = model.material(*mid);
                        writeln!(
                            out,
                            "*BEAM GENERAL SECTION, ELSET={name}, SECTION=GENERAL, DENSITY={}",
                            real(m.map_or(0.0, |m| m.rho) / f.density)
                        )?;
                        writeln!(out, "{}, 0., 0., 0., 0.", real(area / f.area()))?;
                        writeln!(out, "{n1_line}")?;
                        let (e, g) =
                            m.map_or((0.0, 0.0), |m| (m.e.unwrap_or(0.0), m.g.unwrap_or(0.0)));
                        writeln!(out, "{}, {}", real(e / f.stress()), real(g / f.stress()))?;
                    }
                }
                if !opts.nsm_as_density {
                    nsm_keyword(total, "MASS PER LENGTH");
                }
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
                let l4 = f.area() * f.area();
                let m = model.material(*mid);
                let total = nsm + extra_nsm;
                if opts.calculix {
                    lose(
                        "general beam sections for CalculiX (written as squares of the same area)"
                            .into(),
                    );
                    let mname = material_for(out, *mid, total, *area)?;
                    let side = area.sqrt() / l;
                    writeln!(
                        out,
                        "*BEAM SECTION, ELSET={name}, MATERIAL={mname}, SECTION=RECT"
                    )?;
                    writeln!(out, "{}, {}", real(side), real(side))?;
                    writeln!(out, "{n1_line}")?;
                    continue;
                }
                let rho = m.map_or(0.0, |m| m.rho)
                    + if opts.nsm_as_density && *area > 0.0 {
                        total / area
                    } else {
                        0.0
                    };
                writeln!(
                    out,
                    "*BEAM GENERAL SECTION, ELSET={name}, SECTION=GENERAL, DENSITY={}",
                    real(rho / f.density)
                )?;
                // Abaqus's 1-axis is the element y axis: I11 = I2, I22 = I1
                writeln!(
                    out,
                    "{}, {}, {}, {}, {}",
                    real(area / f.area()),
                    real(i2 / l4),
                    real(i12 / l4),
                    real(i1 / l4),
                    real(j / l4)
                )?;
                writeln!(out, "{n1_line}")?;
                let (e, g) = m.map_or((0.0, 0.0), |m| {
                    let e = m.e.unwrap_or(0.0);
                    let g =
                        m.g.or_else(|| m.nu.map(|nu| e / (2.0 * (1.0 + nu))))
                            .unwrap_or(0.0);
                    (e, g)
                });
                writeln!(out, "{}, {}", real(e / f.stress()), real(g / f.stress()))?;
                if !opts.nsm_as_density || *area <= 0.0 {
                    nsm_keyword(total, "MASS PER LENGTH");
                }
            }
            Section::Rod { mid, area, nsm, .. } => {
                let total = nsm + extra_nsm;
                let mname = material_for(out, *mid, total, *area)?;
                writeln!(out, "*SOLID SECTION, ELSET={name}, MATERIAL={mname}")?;
                writeln!(out, "{}", real(area / f.area()))?;
                if !opts.nsm_as_density {
                    nsm_keyword(total, "MASS PER LENGTH");
                }
            }
            Section::Solid { mid } => {
                writeln!(
                    out,
                    "*SOLID SECTION, ELSET={name}, MATERIAL={}",
                    mat_name(*mid)
                )?;
            }
            Section::Other => {
                lose(format!(
                    "{} properties that seaload keeps only as fields (tapered beams, several shell materials, ...)",
                    p.card
                ));
            }
        }
    }
    let conrods = model
        .elements
        .iter()
        .filter(|e| matches!(e.data, ElementData::Conrod(_)))
        .count();
    if conrods > 0 {
        lose("CONROD sections".into());
    }
    for (name, units, v) in &nsm_blocks {
        let per = if units.ends_with("AREA") {
            f.area_mass()
        } else {
            f.line_mass()
        };
        writeln!(out, "*NONSTRUCTURAL MASS, ELSET={name}, UNITS={units}")?;
        writeln!(out, "{}", real(v / per))?;
    }

    // ---- point masses ----
    // CalculiX leaves the rotation of a rigid body tied to a single shell node
    // undetermined (it expands shells into solids), so an offset mass there loads the
    // structure with whatever the singular solve gives. For CalculiX the mass node is
    // tied to its grid and to the corner nodes of every element around it: the mass and
    // its position are the same, the ring of elements around the grid is made rigid.
    let rings: HashMap<Id, Vec<Id>> = if opts.calculix {
        let grids: std::collections::HashSet<Id> = placed
            .iter()
            .filter(|pl| pl.node != pl.grid)
            .map(|pl| pl.grid)
            .collect();
        let mut rings: HashMap<Id, Vec<Id>> = HashMap::new();
        for e in &model.elements {
            let corners = &e.nodes[..e.kind.corners().min(e.nodes.len())];
            for g in corners.iter().filter(|g| grids.contains(g)) {
                rings.entry(*g).or_default().extend(corners.iter().copied());
            }
        }
        for (g, ring) in rings.iter_mut() {
            ring.retain(|n| n != g && *n != 0);
            ring.sort_unstable();
            ring.dedup();
        }
        rings
    } else {
        HashMap::new()
    };
    if rings.values().any(|r| !r.is_empty()) {
        lose(
            "point-mass offsets for CalculiX: each mass node is tied to its grid and the \
             elements around it, which are made rigid (CalculiX cannot tie to one shell node)"
                .into(),
        );
    }
    for pl in &placed {
        if pl.mass != 0.0 {
            writeln!(out, "*ELEMENT, TYPE=MASS, ELSET=MASS-{}", pl.id)?;
            writeln!(out, "{}, {}", pl.id, pl.node)?;
            writeln!(out, "*MASS, ELSET=MASS-{}", pl.id)?;
            writeln!(out, "{}", real(pl.mass / f.mass))?;
        }
        let i = pl.inertia;
        if opts.calculix && i.iter().any(|&x| x != 0.0) {
            lose("rotary inertia of point masses for CalculiX (it has no ROTARYI element)".into());
        } else if i.iter().any(|&x| x != 0.0) {
            next_element += 1;
            writeln!(out, "*ELEMENT, TYPE=ROTARYI, ELSET=ROTARYI-{}", pl.id)?;
            writeln!(out, "{}, {}", next_element, pl.node)?;
            writeln!(out, "*ROTARY INERTIA, ELSET=ROTARYI-{}", pl.id)?;
            let s = [
                i[(0, 0)],
                i[(1, 1)],
                i[(2, 2)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 2)],
            ]
            .map(|x| real(x / f.inertia));
            writeln!(out, "{}", s.join(", "))?;
        }
        if pl.node != pl.grid {
            writeln!(out, "*NSET, NSET=TIE-{}", pl.id)?;
            let mut tied = vec![pl.grid];
            tied.extend(rings.get(&pl.grid).into_iter().flatten().copied());
            id_lines(out, &tied)?;
            let tie = if opts.calculix { "NSET" } else { "TIE NSET" };
            writeln!(
                out,
                "*RIGID BODY, REF NODE={}, {tie}=TIE-{}",
                pl.node, pl.id
            )?;
        }
    }

    // ---- rigid elements ----
    for r in &model.rigid {
        match (r.components.as_deref(), r.nodes.split_first()) {
            (Some(cm @ ("123456" | "123")), Some((gn, gm))) if !gm.is_empty() => {
                let key = match (cm, opts.calculix) {
                    ("123", false) => "PIN NSET",
                    (_, false) => "TIE NSET",
                    ("123", true) => {
                        lose("RBE2 with CM=123 for CalculiX (written as a full rigid tie)".into());
                        "NSET"
                    }
                    (_, true) => "NSET",
                };
                writeln!(out, "*NSET, NSET=RBE2-{}", r.id)?;
                id_lines(out, gm)?;
                if opts.calculix {
                    // CalculiX fails when the reference node is a shell node (it ties
                    // those to their expanded solids already): a new reference node at
                    // the independent grid, the grid tied with the rest
                    let Some(p) = model.position(*gn) else {
                        lose(format!("{} elements on a missing grid", r.card));
                        continue;
                    };
                    next_node += 1;
                    writeln!(out, "*NODE")?;
                    writeln!(
                        out,
                        "{}, {}, {}, {}",
                        next_node,
                        real(p.x / l),
                        real(p.y / l),
                        real(p.z / l)
                    )?;
                    writeln!(out, "*NSET, NSET=RBE2-{}", r.id)?;
                    writeln!(out, "{gn}")?;
                    writeln!(
                        out,
                        "*RIGID BODY, REF NODE={next_node}, {key}=RBE2-{}",
                        r.id
                    )?;
                } else {
                    writeln!(out, "*RIGID BODY, REF NODE={gn}, {key}=RBE2-{}", r.id)?;
                }
            }
            _ => lose(format!(
                "{} elements other than a full rigid tie (RBE2 CM=123456 or 123)",
                r.card
            )),
        }
    }

    // ---- nodal frames ----
    let mut by_cd: BTreeMap<Id, Vec<Id>> = BTreeMap::new();
    for n in model.nodes.iter().filter(|n| n.cd != 0) {
        by_cd.entry(n.cd).or_default().push(n.id);
    }
    for (cd, ids) in by_cd {
        let Some(c) = model.coord(cd) else {
            continue;
        };
        let fr = &c.frame;
        let o = fr.to_model(nalgebra::Vector3::zeros());
        let p = |v: nalgebra::Vector3<f64>| -> Point3<f64> { fr.to_model(v) };
        let (ty, a, b) = match c.kind {
            CoordKind::Rectangular => {
                let ex = p(nalgebra::Vector3::x()) - o;
                let ey = p(nalgebra::Vector3::y()) - o;
                ("R", ex, ey)
            }
            CoordKind::Cylindrical => ("C", o.coords, p(nalgebra::Vector3::z()).coords),
            CoordKind::Spherical => ("S", o.coords, p(nalgebra::Vector3::z()).coords),
        };
        let scale = if ty == "R" { 1.0 } else { 1.0 / l };
        writeln!(out, "*NSET, NSET=TRANSFORM-{cd}")?;
        id_lines(out, &ids)?;
        writeln!(out, "*TRANSFORM, NSET=TRANSFORM-{cd}, TYPE={ty}")?;
        writeln!(
            out,
            "{}, {}, {}, {}, {}, {}",
            real(a.x * scale),
            real(a.y * scale),
            real(a.z * scale),
            real(b.x * scale),
            real(b.y * scale),
            real(b.z * scale)
        )?;
    }

    // ---- what the model had but INP does not get ----
    if !model.loads.is_empty() {
        lost.insert(
            "constraint and load cards (SPC, FORCE, GRAV, ...) not written".to_string(),
            model.loads.len(),
        );
    }
    for (card, n) in &model.unsupported {
        lost.insert(format!("{card} (not read from the input)"), *n);
    }
    Ok(InpReport {
        lost: lost
            .into_iter()
            .map(|(what, n)| format!("{n} × {what}"))
            .collect(),
    })
}
