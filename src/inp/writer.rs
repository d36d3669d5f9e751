//! Writing a model as an Abaqus / CalculiX input deck (flat: no parts or instances).
//!
//! Values are written in the model's deck unit system. Elements are grouped by what
//! their section needs to say (property, shell offset, beam orientation, non-structural
//! mass); each group is an element set `<property name>` (with a suffix when a property
//! needs several) with one section keyword. Point masses are MASS and ROTARYI elements;
//! one with an offset sits on a node of its own, tied to its grid by `*RIGID BODY`.
//! What is left out is returned in [`InpReport::lost`], never dropped silently; what
//! INP cannot say without changing the model (its mass or where it lies) is named, with
//! the card's place, in [`InpReport::refused`].

use std::collections::{BTreeMap, HashMap};
use std::io::{self, Write};

use nalgebra::{Matrix3, Point3};

use crate::model::mass::{
    BendArcGeometry, bend_arc, conm2_in_model, element_measure, nsm_per_element,
};
use crate::model::{
    BeamStation, CoordKind, ElementCard, ElementData, ElementKind, Id, Model, Orientation,
    PointMassKind, Property, PropertyMass, Section,
};
use crate::source::Span;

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
    /// What the deck leaves out without changing the model's nodes, elements, mass or
    /// its centre (loads, cards seaload does not read, stiffness INP cannot say, ...):
    /// one line per kind, with a count.
    pub lost: Vec<String>,
    /// What INP cannot say without changing the model (CONM1, end offsets, PSHELLs with
    /// several materials, ...): one line per kind, naming the first card's file, line
    /// and column, and how many there are. A deck with any does not hold the model;
    /// `seaload convert` refuses to write it.
    pub refused: Vec<String>,
    /// Nodes the deck has beyond the model's, which a reader keeps: the inner nodes of
    /// CBEND arcs and tapered beams written as several straight beams, and, for
    /// CalculiX, the reference nodes of rigid ties and the nodes of offset masses tied
    /// to the elements around their grid.
    pub added_nodes: usize,
    /// Elements the deck has beyond the model's, for the same reason.
    pub added_elements: usize,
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

/// CalculiX 2.20 stops at a number of more than 20 characters ("*ERROR reading *NODE.
/// Card image: 2,1.,1.0820247098308755E-6,0.").
const CALCULIX_NUMBER_CHARS: usize = 20;

/// One `*NODE` data line: id and the position divided by the length unit `l`.
fn node_line(out: &mut impl Write, id: Id, p: &Point3<f64>, l: f64) -> std::io::Result<()> {
    writeln!(
        out,
        "{id}, {}, {}, {}",
        real(p.x / l),
        real(p.y / l),
        real(p.z / l)
    )
}

/// [`real`] in at most `width` characters: the shortest text that reads back to the
/// same double when it fits, else the most significant digits that fit (13 or more
/// for any double in 20 characters: a relative change below 1e-12).
fn real_within(v: f64, width: usize) -> String {
    let text = real(v);
    if text.len() <= width {
        return text;
    }
    (0..17)
        .rev()
        .map(|digits| format!("{v:.digits$e}"))
        // (rounded up, the largest doubles would read back as infinity)
        .find(|t| t.len() <= width && t.parse::<f64>().is_ok_and(f64::is_finite))
        .unwrap_or(text)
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
    /// A section of the writer's own ([`OwnSections`], from 1), 0 for the property's.
    own: u32,
    /// Shell offset (bits of the f64, m).
    zoffs: u64,
    /// Beam orientation vector (bits).
    n1: [u64; 3],
    /// Non-structural mass per measure from NSM cards (bits, kg/m² or kg/m).
    nsm: u64,
    /// A line element.
    line: bool,
}

/// What the writer says about the deck it writes: kept in two lists, what it leaves out
/// without changing the model and what it cannot say without changing it.
#[derive(Default)]
struct Notes {
    lost: BTreeMap<String, usize>,
    /// why → (count, the first card's place, the first card's label)
    refused: BTreeMap<String, (usize, Option<Span>, String)>,
}

impl Notes {
    fn lose(&mut self, what: String) {
        *self.lost.entry(what).or_insert(0) += 1;
    }

    /// `label` (card and id, as `CONM1 2901`) at `span` cannot be said in INP: `why`.
    fn refuse(&mut self, span: Option<Span>, label: String, why: String) {
        let e = self.refused.entry(why).or_insert((0, span, label));
        e.0 += 1;
    }
}

/// `file:line:column: ` of `span` in the model's sources, or nothing when the span is
/// not in them (a model built in memory).
fn place(model: &Model, span: Option<Span>) -> String {
    match span {
        Some(s) if (s.file.0 as usize) < model.sources.files().len() => {
            format!("{}: ", model.sources.location(s))
        }
        _ => String::new(),
    }
}

/// Largest segment angle of a CBEND written as a chain of straight beams (rad).
const ARC_SEGMENT_RAD: f64 = 15.0 * std::f64::consts::PI / 180.0;

/// The same for CalculiX (rad). CalculiX 2.20 expands a beam into a brick and, where
/// two beams meet at less than about 20° (measured: 19° averaged, 20° not), averages
/// their section directions at the joint, which tilts the bricks' end faces and makes
/// its mass of the pair short by about 1 − cos(kink/2) (0.43 % at 15°). Segments of up
/// to 45° keep the chain's own joints apart (at least 20° in arcs of 40° and more).
const ARC_SEGMENT_RAD_CALCULIX: f64 = 45.0 * std::f64::consts::PI / 180.0;

/// A CBEND arc as a chain of `n` straight segments with the arc's mass and centre of
/// gravity: the ends at GA and GB, the inner points at equal angles at `s` times the
/// radius from the centre, `s` chosen so that the chain's centroid (its segments
/// weighed by their length) is the arc's (s = 1.0065 for a quarter circle in six
/// segments, 1.094 in two). Returns the inner points and arc length / chain length
/// (0.9974 and 0.9747 there: the chain, bowed out, is a little longer than the arc),
/// by which the mass per length of the segments is multiplied.
fn arc_chain(arc: &BendArcGeometry, n: usize) -> (Vec<Point3<f64>>, f64) {
    let alpha = arc.half_angle;
    let theta = |k: usize| -alpha + 2.0 * alpha * k as f64 / n as f64;
    let chain = |s: f64| -> Vec<Point3<f64>> {
        (0..=n)
            .map(|k| arc.point(theta(k), if k == 0 || k == n { 1.0 } else { s }))
            .collect()
    };
    // (length, centroid distance from the centre along the bisector)
    let measure = |p: &[Point3<f64>]| -> (f64, f64) {
        let (mut len, mut first) = (0.0, 0.0);
        for w in p.windows(2) {
            let h = (w[1] - w[0]).norm();
            len += h;
            first += h * ((w[0].coords + w[1].coords) * 0.5 - arc.centre.coords).dot(&arc.bulge);
        }
        (len, first / len)
    };
    let target = arc.radius * alpha.sin() / alpha;
    // the centroid moves out as the inner points do: bisection on s
    let (mut lo, mut hi) = (1.0, 1.0);
    while measure(&chain(hi)).1 < target {
        hi *= 1.5;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if measure(&chain(mid)).1 < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let s = 0.5 * (lo + hi);
    let points = chain(s);
    let (len, _) = measure(&points);
    (points[1..n].to_vec(), arc.length() / len)
}

/// ∫ f and ∫ x f over [lo, hi] of the piecewise-linear `f` through `points` (x, f(x)),
/// sorted by x and constant beyond the first and the last; at least one point.
fn integrate(points: &[(f64, f64)], lo: f64, hi: f64) -> (f64, f64) {
    let mut pts = points.to_vec();
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    if first.0 > lo {
        pts.insert(0, (lo, first.1));
    }
    if last.0 < hi {
        pts.push((hi, last.1));
    }
    let (mut m0, mut m1) = (0.0, 0.0);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (x0, x1) = (a.0.max(lo), b.0.min(hi));
        if x1 <= x0 {
            continue;
        }
        let at = |x: f64| a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0);
        let (f0, f1) = (at(x0), at(x1));
        let h = x1 - x0;
        m0 += 0.5 * h * (f0 + f1);
        // ∫ x f over the piece, f linear: h/6 (x0 (2 f0 + f1) + x1 (f0 + 2 f1))
        m1 += h / 6.0 * (x0 * (2.0 * f0 + f1) + x1 * (f0 + 2.0 * f1));
    }
    (m0, m1)
}

/// Two uniform halves that carry a tapered beam's mass and its first moment exactly: a
/// piecewise-linear f(s) over s ∈ [0, 1] (area or non-structural mass) becomes f₁ on
/// the first half and f₂ on the second, with f₁ + f₂ = 2∫f and f₁/4 + 3f₂/4 = 2∫s f,
/// i.e. f₁ = 3∫f − 4∫s f, f₂ = 4∫s f − ∫f (for a linear f, its values at 1/6 and 5/6).
/// The second moments and torsion constant of each half are their mean over it.
/// `None` when a half would need a negative area or mass: the mass is too concentrated
/// near one end for two halves.
fn tapered_halves(stations: &[BeamStation]) -> Option<[BeamStation; 2]> {
    let profile = |f: fn(&BeamStation) -> f64| -> Vec<(f64, f64)> {
        stations.iter().map(|s| (s.x_rel, f(s))).collect()
    };
    let halves = |f: fn(&BeamStation) -> f64| -> (f64, f64) {
        let (m, s) = integrate(&profile(f), 0.0, 1.0);
        (3.0 * m - 4.0 * s, 4.0 * s - m)
    };
    let mean = |f: fn(&BeamStation) -> f64, lo: f64| -> f64 {
        2.0 * integrate(&profile(f), lo, lo + 0.5).0
    };
    let (a1, a2) = halves(|s| s.area);
    let (n1, n2) = halves(|s| s.nsm);
    if a1 < 0.0 || a2 < 0.0 || n1 < 0.0 || n2 < 0.0 {
        return None;
    }
    let half = |lo: f64, area: f64, nsm: f64| BeamStation {
        x_rel: 0.0,
        area,
        i1: mean(|s| s.i1, lo),
        i2: mean(|s| s.i2, lo),
        i12: mean(|s| s.i12, lo),
        j: mean(|s| s.j, lo),
        nsm,
    };
    Some([half(0.0, a1, n1), half(0.5, a2, n2)])
}

/// One element as written: a model element, or a piece of one (a CBEND arc or a
/// tapered beam written as several straight beams).
struct Piece {
    id: Id,
    kind: ElementKind,
    nodes: Vec<Id>,
    key: GroupKey,
}

/// Sections the writer makes for elements that carry their own (CONROD, a piece of a
/// CBEND arc or of a tapered beam, a shell of its own uniform thickness): properties
/// that are not in the model, one per distinct section.
#[derive(Default)]
struct OwnSections {
    list: Vec<Property>,
    /// Whether the section's non-structural mass goes into its density (a CBEND
    /// chain's, which may be negative: the chain can be longer than its arc).
    fold_nsm: Vec<bool>,
    index: HashMap<String, u32>,
}

impl OwnSections {
    /// The number (from 1) of the section `card` `section` named `name`, made once.
    fn get(&mut self, card: &'static str, section: Section, name: String, span: Span) -> u32 {
        self.get_with(card, section, name, span, false)
    }

    /// As [`OwnSections::get`]; `fold_nsm`: its non-structural mass is always written
    /// as density (when it has an area).
    fn get_with(
        &mut self,
        card: &'static str,
        section: Section,
        name: String,
        span: Span,
        fold_nsm: bool,
    ) -> u32 {
        let key = format!("{card} {fold_nsm} {section:?}");
        if let Some(&k) = self.index.get(&key) {
            return k;
        }
        let mass = section.mass_rule().unwrap_or(PropertyMass::None);
        self.list.push(Property {
            id: 0,
            card,
            mass,
            materials: section.materials(),
            section,
            name: Some(name.into()),
            raw: Vec::new(),
            span,
        });
        self.fold_nsm.push(fold_nsm);
        let k = self.list.len() as u32;
        self.index.insert(key, k);
        k
    }
}

/// The name of the element sets of property `p` (id `pid`): its INP name, or `P<pid>`.
fn group_base(p: &Property, pid: Id) -> String {
    match p.name.as_deref() {
        Some(n) => inp_name(n),
        None => format!("P{pid}"),
    }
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
    let mut notes = Notes::default();
    let width = if opts.calculix {
        CALCULIX_NUMBER_CHARS
    } else {
        usize::MAX
    };
    let real = |v: f64| real_within(v, width);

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
        node_line(out, n.id, &n.position_model, l)?;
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
        let (cid, mass, offset, inertia) = match &pm.kind {
            PointMassKind::Conm2 {
                cid,
                mass,
                offset,
                inertia,
            } => (*cid, *mass, offset, inertia),
            PointMassKind::Conm1 { .. } => {
                notes.refuse(
                    Some(pm.span),
                    format!("CONM1 {}", pm.id),
                    "CONM1 mass matrices (INP has no element for a 6×6 mass matrix)".into(),
                );
                continue;
            }
            PointMassKind::Cmass2 { .. } => {
                notes.refuse(
                    Some(pm.span),
                    format!("CMASS2 {}", pm.id),
                    "CMASS2 scalar masses (INP's MASS element is the same in every direction)"
                        .into(),
                );
                continue;
            }
        };
        let Some(grid) = model.position(pm.node) else {
            notes.refuse(
                Some(pm.span),
                format!("CONM2 {} on grid {}", pm.id, pm.node),
                "point masses on a grid that is not in the deck (INP needs the node)".into(),
            );
            continue;
        };
        let (pos, inertia_model) = conm2_in_model(model, grid, cid, offset, inertia);
        let node = if (pos - grid).norm() > 0.0 {
            next_node += 1;
            // a block of its own: the node is in no set
            writeln!(out, "*NODE")?;
            node_line(out, next_node, &pos, l)?;
            next_node
        } else {
            pm.node
        };
        placed.push(Placed {
            id: pm.id,
            node,
            grid: pm.node,
            mass,
            inertia: inertia_model,
        });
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
    let prop_of: HashMap<Id, &Property> = model.properties.iter().map(|p| (p.id, p)).collect();
    let rho = |mid: Id| model.material(mid).map_or(0.0, |m| m.rho);
    let mut own = OwnSections::default();
    // the nodes of CBEND arcs and tapered beams written as several beams
    let mut added_nodes: Vec<(Id, Point3<f64>)> = Vec::new();
    // other nodes of the writer's own that a reader keeps (CalculiX's reference nodes)
    let mut kept_nodes = 0usize;
    let mut added_elements = 0usize;
    let mut halves_of: HashMap<Id, Option<[u32; 2]>> = HashMap::new();
    let mut pieces: Vec<Piece> = Vec::with_capacity(model.elements.len());
    for e in &model.elements {
        let prop = prop_of.get(&e.pid).copied();
        let mut key = GroupKey {
            pid: e.pid,
            own: 0,
            zoffs: 0,
            n1: [0; 3],
            nsm: extra.get(&e.id).copied().unwrap_or(0.0).to_bits(),
            line: e.kind.is_line(),
        };
        let label = || format!("{} {}", e.card.name(), e.id);
        match &e.data {
            ElementData::Shell(s) => {
                key.zoffs = s.zoffs.unwrap_or(0.0).to_bits();
                let corners = e.kind.corners().min(4);
                let given = s
                    .thickness
                    .as_ref()
                    .filter(|t| t.iter().take(corners).any(|x| x.is_some()));
                match (given, prop) {
                    (None, _) => {}
                    (
                        Some(t),
                        Some(
                            p @ Property {
                                section:
                                    Section::Shell {
                                        mid,
                                        t: base,
                                        nsm,
                                        membrane,
                                    },
                                ..
                            },
                        ),
                    ) => {
                        let (mid, base, nsm, membrane) = (*mid, *base, *nsm, *membrane);
                        // the corner thicknesses (factors of the section's with TFLAG 1)
                        let tk: Vec<f64> = t
                            .iter()
                            .take(corners)
                            .map(|x| match x {
                                Some(v) if s.tflag == 1 => v * base,
                                Some(v) => *v,
                                None => base,
                            })
                            .collect();
                        let uniform = tk.iter().all(|&x| x == tk[0]);
                        if uniform && tk[0] != base {
                            // one thickness over the element: a section of its own
                            let name = format!("{}-T", group_base(p, e.pid));
                            let section = Section::Shell {
                                mid,
                                t: tk[0],
                                nsm,
                                membrane,
                            };
                            key.own = own.get(p.card, section, name, p.span);
                        } else if !uniform {
                            notes.refuse(
                                Some(e.span),
                                label(),
                                "shell corner thicknesses that vary over the element (an INP \
                                 section has one thickness; the mass and its centre would move)"
                                    .into(),
                            );
                        }
                    }
                    (Some(_), _) => notes.lose(
                        "shell corner thicknesses of elements whose property ignores them".into(),
                    ),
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
                    notes.refuse(
                        Some(e.span),
                        label(),
                        "bar and beam end offsets WA, WB (B31 has none; the beam's mass lies \
                         between its offset ends)"
                            .into(),
                    );
                }
                if d.pins != [0, 0] {
                    notes.lose("bar/beam pin flags".into());
                }
            }
            ElementData::Conrod(c) => {
                let section = Section::Rod {
                    mid: c.mid,
                    area: c.area,
                    j: c.j,
                    nsm: c.nsm,
                };
                key.own = own.get("PROD", section, "CONROD".into(), e.span);
            }
            ElementData::None => {}
        }
        // a CBEND along its arc: a chain of straight beams with the arc's mass and CG
        if e.card == ElementCard::CBEND
            && let Some(p) = prop
            && let (Some(a), Some(b)) = (model.position(e.nodes[0]), model.position(e.nodes[1]))
            && let Ok(Some(arc)) = bend_arc(model, e, a, b)
        {
            let segment = if opts.calculix {
                ARC_SEGMENT_RAD_CALCULIX
            } else {
                ARC_SEGMENT_RAD
            };
            // (a 90° arc in six 15° segments, not seven by rounding)
            let n = ((2.0 * arc.half_angle / segment - 1e-9).ceil() as usize).max(2);
            let (inner, ratio) = arc_chain(&arc, n);
            let extra_nsm = f64::from_bits(key.nsm);
            // the chain's length is not the arc's: the difference in mass per length
            // goes to the section's non-structural mass, written as density
            let heavier = |mid: Id, area: f64, nsm: f64| {
                (ratio - 1.0) * rho(mid) * area + ratio * (nsm + extra_nsm)
            };
            let section = match &p.section {
                // n1 is the arc's normal: Abaqus's 1-axis is the element z axis of the
                // bend, about which I1 (in-plane bending) acts, so I11 = I1, I22 = I2
                // (the writer puts I2 in I11: the two swapped)
                &Section::BeamGeneral {
                    mid,
                    area,
                    i1,
                    i2,
                    i12,
                    j,
                    nsm,
                } => Some(Section::BeamGeneral {
                    mid,
                    area,
                    i1: i2,
                    i2: i1,
                    i12,
                    j,
                    nsm: heavier(mid, area, nsm),
                }),
                Section::BeamShape {
                    mid,
                    shape,
                    dims,
                    nsm,
                } => crate::model::section::section_area(shape, dims).map(|area| {
                    Section::BeamShape {
                        mid: *mid,
                        shape: shape.clone(),
                        dims: dims.clone(),
                        nsm: heavier(*mid, area, *nsm),
                    }
                }),
                _ => None,
            };
            if let Some(section) = section {
                let k = own.get_with(p.card, section, format!("CBEND-{}", e.id), p.span, true);
                let key = GroupKey {
                    own: k,
                    nsm: 0f64.to_bits(),
                    n1: [arc.normal().x, arc.normal().y, arc.normal().z].map(f64::to_bits),
                    ..key
                };
                let mut chain = vec![e.nodes[0]];
                for q in inner {
                    next_node += 1;
                    added_nodes.push((next_node, q));
                    chain.push(next_node);
                }
                chain.push(e.nodes[1]);
                for (i, w) in chain.windows(2).enumerate() {
                    let id = if i == 0 {
                        e.id
                    } else {
                        next_element += 1;
                        added_elements += 1;
                        next_element
                    };
                    pieces.push(Piece {
                        id,
                        kind: ElementKind::Beam,
                        nodes: w.to_vec(),
                        key: key.clone(),
                    });
                }
                notes.lose(format!(
                    "CBEND arcs written as chains of straight B31 beams (at most {}° each), \
                     their inner nodes placed and their mass per length set so that each \
                     chain has its arc's mass and centre of gravity",
                    segment.to_degrees().round()
                ));
                continue;
            }
        }
        // a tapered beam: its mean section when its mass per length is uniform, else two
        // uniform halves with its mass and first moment
        if let Some(p) = prop
            && let Section::TaperedBeam { mid, stations } = &p.section
            && e.kind.is_line()
        {
            let uniform = stations
                .iter()
                .all(|s| s.area == stations[0].area && s.nsm == stations[0].nsm);
            let mean = |f: fn(&BeamStation) -> f64| -> f64 {
                let pts: Vec<(f64, f64)> = stations.iter().map(|s| (s.x_rel, f(s))).collect();
                integrate(&pts, 0.0, 1.0).0
            };
            if uniform {
                let section = Section::BeamGeneral {
                    mid: *mid,
                    area: stations[0].area,
                    i1: mean(|s| s.i1),
                    i2: mean(|s| s.i2),
                    i12: mean(|s| s.i12),
                    j: mean(|s| s.j),
                    nsm: stations[0].nsm,
                };
                let name = format!("{}-MEAN", group_base(p, e.pid));
                key.own = own.get(p.card, section, name, p.span);
                notes.lose(format!(
                    "beams whose {} has second moments or a torsion constant that vary along \
                     them but not their mass per length (written with their mean over the \
                     length)",
                    p.card
                ));
            } else {
                let halves = *halves_of.entry(p.id).or_insert_with(|| {
                    tapered_halves(stations).map(|h| {
                        let base = group_base(p, e.pid);
                        let half = |s: &BeamStation| Section::BeamGeneral {
                            mid: *mid,
                            area: s.area,
                            i1: s.i1,
                            i2: s.i2,
                            i12: s.i12,
                            j: s.j,
                            nsm: s.nsm,
                        };
                        [
                            own.get(p.card, half(&h[0]), format!("{base}-A"), p.span),
                            own.get(p.card, half(&h[1]), format!("{base}-B"), p.span),
                        ]
                    })
                });
                match (
                    halves,
                    model.position(e.nodes[0]),
                    model.position(e.nodes[1]),
                ) {
                    (Some([ka, kb]), Some(a), Some(b)) => {
                        next_node += 1;
                        added_nodes.push((next_node, a + (b - a) * 0.5));
                        next_element += 1;
                        added_elements += 1;
                        for (id, nodes, own_k) in [
                            (e.id, vec![e.nodes[0], next_node], ka),
                            (next_element, vec![next_node, e.nodes[1]], kb),
                        ] {
                            pieces.push(Piece {
                                id,
                                kind: e.kind,
                                nodes,
                                key: GroupKey {
                                    own: own_k,
                                    ..key.clone()
                                },
                            });
                        }
                        notes.lose(format!(
                            "tapered {} beams written as two uniform B31 halves with the \
                             beam's mass and centre of gravity (the stiffness of each half is \
                             its mean)",
                            p.card
                        ));
                        continue;
                    }
                    (None, ..) => notes.refuse(
                        Some(p.span),
                        format!("{} {}", p.card, p.id),
                        "tapered beams whose mass is too concentrated at one end for two \
                         uniform halves to keep its centre of gravity"
                            .into(),
                    ),
                    _ => {}
                }
            }
        }
        pieces.push(Piece {
            id: e.id,
            kind: e.kind,
            nodes: e.nodes.to_vec(),
            key,
        });
    }
    if !added_nodes.is_empty() {
        // a block of their own: in no set
        writeln!(out, "*NODE")?;
        for (id, p) in &added_nodes {
            node_line(out, *id, p, l)?;
        }
    }
    let section_of = |key: &GroupKey| -> Option<&Property> {
        if key.own > 0 {
            own.list.get(key.own as usize - 1)
        } else {
            prop_of.get(&key.pid).copied()
        }
    };
    let mut groups: BTreeMap<GroupKey, Vec<usize>> = BTreeMap::new();
    for (i, piece) in pieces.iter().enumerate() {
        groups.entry(piece.key.clone()).or_default().push(i);
    }
    let mut group_names: Vec<(GroupKey, String)> = Vec::new();
    let mut per_name: HashMap<String, usize> = HashMap::new();
    for key in groups.keys() {
        let base = match section_of(key) {
            Some(p) => group_base(p, key.pid),
            None => format!("P{}", key.pid),
        };
        let k = per_name.entry(base.to_ascii_uppercase()).or_insert(0);
        *k += 1;
        let name = if *k == 1 { base } else { format!("{base}-{k}") };
        group_names.push((key.clone(), name));
    }
    for (key, name) in &group_names {
        let members = &groups[key];
        let membrane = matches!(
            section_of(key).map(|p| &p.section),
            Some(Section::Shell { membrane: true, .. })
        );
        // one *ELEMENT block per Abaqus type
        let mut by_type: BTreeMap<&'static str, Vec<usize>> = BTreeMap::new();
        for &i in members {
            let e = &pieces[i];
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
                notes.lose(
                    "quadratic elements missing mid-side nodes (written with their corners)".into(),
                );
            }
            let ty = match (kind, membrane) {
                (ElementKind::Tria3, false) => "S3",
                (ElementKind::Tria3, true) => "M3D3",
                (ElementKind::Quad4 | ElementKind::Shear, false) => "S4",
                (ElementKind::Quad4 | ElementKind::Shear, true) => "M3D4",
                // CalculiX knows the 6-node triangular shell as S6 only
                (ElementKind::Tria6, false) if opts.calculix => "S6",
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
                    let card = model.element(e.id);
                    notes.refuse(
                        card.map(|m| m.span),
                        format!("{} {}", card.map_or("element", |m| m.card.name()), e.id),
                        "pyramid elements (INP has no pyramid)".into(),
                    );
                    continue;
                }
            };
            by_type.entry(ty).or_default().push(i);
        }
        for (ty, list) in by_type {
            writeln!(out, "*ELEMENT, TYPE={ty}, ELSET={name}")?;
            for i in list {
                let e = &pieces[i];
                let mut nodes = e.nodes.clone();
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
            notes.lose(format!(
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
        let Some(p) = section_of(key) else {
            notes.lose(
                "elements without a section: their property is not in the deck or is a card \
                 seaload does not read (written without one; they carry no mass)"
                    .into(),
            );
            continue;
        };
        if let Some(mid) = p
            .section
            .materials()
            .into_iter()
            .find(|&m| model.material(m).is_none())
        {
            notes.refuse(
                Some(p.span),
                format!("{} {}", p.card, if p.id > 0 { p.id } else { key.pid }),
                format!(
                    "sections naming a material that is not in the deck or that seaload does \
                     not read (material {mid}: an INP section must name a *MATERIAL of the deck)"
                ),
            );
            continue;
        }
        let extra_nsm = f64::from_bits(key.nsm);
        let nsm_as_density =
            opts.nsm_as_density || (key.own > 0 && own.fold_nsm[key.own as usize - 1]);
        let zoffs = f64::from_bits(key.zoffs);
        let n1 = key.n1.map(f64::from_bits);
        // the material a section names, with non-structural mass folded in when asked
        // and possible (a thickness or an area to divide it by); true when folded
        let mut material_for = |out: &mut dyn Write,
                                mid: Id,
                                nsm: f64,
                                measure_per_length: f64|
         -> io::Result<(String, bool)> {
            if !nsm_as_density || nsm == 0.0 || measure_per_length <= 0.0 {
                return Ok((mat_name(mid), nsm == 0.0));
            }
            let Some(m) = model.material(mid) else {
                return Ok((mat_name(mid), false));
            };
            copies += 1;
            let name = format!("{}-NSM{copies}", mat_name(mid));
            write_material(out, &name, m, m.rho + nsm / measure_per_length)?;
            Ok((name, true))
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
                let (mname, folded) = material_for(out, *mid, total, *t)?;
                let offset = if zoffs != 0.0 && *t > 0.0 {
                    format!(", OFFSET={}", real(zoffs / t))
                } else {
                    String::new()
                };
                writeln!(out, "*{kwname}, ELSET={name}, MATERIAL={mname}{offset}")?;
                writeln!(out, "{}", real(t / l))?;
                if !folded {
                    nsm_keyword(total, "MASS PER UNIT AREA");
                }
            }
            Section::Composite { plies, nsm } => {
                writeln!(out, "*SHELL SECTION, ELSET={name}, COMPOSITE")?;
                for ply in plies {
                    // CalculiX takes an orientation's name there, not an angle
                    let angle = if opts.calculix {
                        if ply.theta_deg != 0.0 {
                            notes.lose(
                                "ply angles of laminates for CalculiX, which takes an \
                                 orientation's name there (the plies written at 0°)"
                                    .into(),
                            );
                        }
                        String::new()
                    } else {
                        real(ply.theta_deg)
                    };
                    writeln!(
                        out,
                        "{}, 3, {}, {angle}",
                        real(ply.t / l),
                        mat_name(ply.mid),
                    )?;
                }
                nsm_keyword(nsm + extra_nsm, "MASS PER UNIT AREA");
                if nsm_as_density && nsm + extra_nsm != 0.0 {
                    notes.lose("non-structural mass of laminates as density (written as *NONSTRUCTURAL MASS)".into());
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
                let abaqus = match abaqus {
                    // CalculiX 2.20's B31 takes a RECT section only (CIRC, PIPE and BOX
                    // need B32R: it stops with an error) and no general section
                    ref a if opts.calculix && !matches!(a, Some(("RECT", _))) => {
                        notes.lose(format!(
                            "beam shape {shape} for CalculiX, whose B31 takes RECT sections only \
                             (written as a square of the same area)"
                        ));
                        let side = area.sqrt() / l;
                        Some(("RECT", vec![side, side]))
                    }
                    other => other,
                };
                let (mname, folded) = match &abaqus {
                    Some(_) => material_for(out, *mid, total, area)?,
                    // a general section of its own density, below
                    None => (String::new(), nsm_as_density && area > 0.0),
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
                        notes.lose(format!(
                            "PBARL/PBEAML shape {shape} (written as a general section of the same area)"
                        ));
                        let m = model.material(*mid);
                        let rho = m.map_or(0.0, |m| m.rho)
                            + if nsm_as_density && area > 0.0 {
                                total / area
                            } else {
                                0.0
                            };
                        writeln!(
                            out,
                            "*BEAM GENERAL SECTION, ELSET={name}, SECTION=GENERAL, DENSITY={}",
                            real(rho / f.density)
                        )?;
                        writeln!(out, "{}, 0., 0., 0., 0.", real(area / f.area()))?;
                        writeln!(out, "{n1_line}")?;
                        let (e, g) =
                            m.map_or((0.0, 0.0), |m| (m.e.unwrap_or(0.0), m.g.unwrap_or(0.0)));
                        writeln!(out, "{}, {}", real(e / f.stress()), real(g / f.stress()))?;
                    }
                }
                if !folded {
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
                    notes.lose(
                        "general beam sections for CalculiX (written as squares of the same area)"
                            .into(),
                    );
                    let (mname, folded) = material_for(out, *mid, total, *area)?;
                    let side = area.sqrt() / l;
                    writeln!(
                        out,
                        "*BEAM SECTION, ELSET={name}, MATERIAL={mname}, SECTION=RECT"
                    )?;
                    writeln!(out, "{}, {}", real(side), real(side))?;
                    writeln!(out, "{n1_line}")?;
                    if !folded {
                        nsm_keyword(total, "MASS PER LENGTH");
                    }
                    continue;
                }
                let rho = m.map_or(0.0, |m| m.rho)
                    + if nsm_as_density && *area > 0.0 {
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
                if !nsm_as_density || *area <= 0.0 {
                    nsm_keyword(total, "MASS PER LENGTH");
                }
            }
            Section::Rod { mid, area, nsm, .. } => {
                let total = nsm + extra_nsm;
                let (mname, folded) = material_for(out, *mid, total, *area)?;
                writeln!(out, "*SOLID SECTION, ELSET={name}, MATERIAL={mname}")?;
                writeln!(out, "{}", real(area / f.area()))?;
                if !folded {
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
            // refused where its elements were grouped
            Section::TaperedBeam { .. } => {}
            Section::Other => {
                let why = match p.card {
                    "PSHELL" => {
                        "PSHELL with a bending (MID2), transverse-shear (MID3) or coupling \
                                 (MID4) material other than its membrane material MID1, or with \
                                 12I/T³ other than 1 (INP's *SHELL SECTION has one material for \
                                 all of them and the plate's own bending stiffness)"
                            .to_string()
                    }
                    "PCOMP" | "PCOMPG" => format!(
                        "{} laminates with LAM = MEM, BEND, SMEAR or SMCORE (an INP composite \
                         section has no such option)",
                        p.card
                    ),
                    "PBEAML" => {
                        "tapered PBEAML (INP's library beam sections do not taper)".to_string()
                    }
                    card => format!("{card} properties seaload keeps only as fields"),
                };
                notes.refuse(Some(p.span), format!("{} {}", p.card, p.id), why);
            }
        }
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
        notes.lose(
            "point-mass offsets for CalculiX: each mass node is tied to its grid and the \
             elements around it, which are made rigid (CalculiX cannot tie to one shell node)"
                .into(),
        );
    }
    // the nodes an offset mass is tied to: its grid, and for CalculiX the ring around it
    let tied_of = |pl: &Placed| -> Vec<Id> {
        let mut t = vec![pl.grid];
        t.extend(rings.get(&pl.grid).into_iter().flatten().copied());
        t
    };
    // a node may be in one rigid body only (CalculiX and Abaqus): offset masses whose
    // ties share a node (two on one grid, neighbouring grids whose rings overlap) are
    // tied as one rigid body, written with the first of them
    let mut group_first: Vec<usize> = (0..placed.len()).collect();
    {
        let root = |g: &mut Vec<usize>, mut i: usize| {
            while g[i] != i {
                g[i] = g[g[i]];
                i = g[i];
            }
            i
        };
        let mut owner: HashMap<Id, usize> = HashMap::new();
        for (k, pl) in placed.iter().enumerate() {
            if pl.node == pl.grid {
                continue;
            }
            for n in tied_of(pl) {
                match owner.get(&n) {
                    Some(&o) => {
                        let (a, b) = (root(&mut group_first, o), root(&mut group_first, k));
                        group_first[a.max(b)] = a.min(b);
                    }
                    None => {
                        owner.insert(n, k);
                    }
                }
            }
        }
        for k in 0..placed.len() {
            group_first[k] = root(&mut group_first, k);
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, pl) in placed.iter().enumerate() {
        if pl.node != pl.grid {
            groups.entry(group_first[k]).or_default().push(k);
        }
    }
    for (k, pl) in placed.iter().enumerate() {
        if pl.mass != 0.0 {
            writeln!(out, "*ELEMENT, TYPE=MASS, ELSET=MASS-{}", pl.id)?;
            writeln!(out, "{}, {}", pl.id, pl.node)?;
            writeln!(out, "*MASS, ELSET=MASS-{}", pl.id)?;
            writeln!(out, "{}", real(pl.mass / f.mass))?;
        }
        let i = pl.inertia;
        if opts.calculix && i.iter().any(|&x| x != 0.0) {
            notes.lose(
                "rotary inertia of point masses for CalculiX (it has no ROTARYI element)".into(),
            );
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
        if pl.node != pl.grid && group_first[k] == k {
            writeln!(out, "*NSET, NSET=TIE-{}", pl.id)?;
            let members = &groups[&k];
            let mut tied = tied_of(pl);
            if members.len() > 1 {
                // one rigid body for the offset masses whose ties share a node: their
                // grids and rings, then the other mass nodes, each node once
                let mut seen: std::collections::HashSet<Id> = tied.iter().copied().collect();
                for &m in &members[1..] {
                    for n in tied_of(&placed[m]).into_iter().chain([placed[m].node]) {
                        if seen.insert(n) {
                            tied.push(n);
                        }
                    }
                }
                // every mass node of the group stays a node when read back
                kept_nodes += members.len();
            } else if tied.len() > 1 {
                // tied to more than its grid, the mass node stays a node when read
                // back (its mass and where it is are the same)
                kept_nodes += 1;
            }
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
                        notes.lose(
                            "RBE2 with CM=123 for CalculiX (written as a full rigid tie)".into(),
                        );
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
                        notes.lose(format!("{} elements on a missing grid", r.card));
                        continue;
                    };
                    next_node += 1;
                    kept_nodes += 1;
                    writeln!(out, "*NODE")?;
                    node_line(out, next_node, &p, l)?;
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
            _ => notes.lose(format!(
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
    let Notes { mut lost, refused } = notes;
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
        refused: refused
            .into_iter()
            .map(|(why, (n, span, label))| {
                let more = if n > 1 {
                    format!(" ({n} such cards; this is the first)")
                } else {
                    String::new()
                };
                format!("{}{label}: {why}{more}", place(model, span))
            })
            .collect(),
        added_nodes: added_nodes.len() + kept_nodes,
        added_elements,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For CalculiX, every number fits in its 20 characters and reads back within 1e-12.
    #[test]
    fn calculix_numbers_fit_in_twenty_characters() {
        for v in [
            1.0820247098308755e-6,
            -1.0820247098308755e-16,
            0.1 + 0.2,
            1e300 / 3.0,
            f64::MAX,
            -f64::MIN_POSITIVE,
            -7.85e-9,
        ] {
            let t = real_within(v, CALCULIX_NUMBER_CHARS);
            assert!(t.len() <= CALCULIX_NUMBER_CHARS, "{v}: {t}");
            let back: f64 = t.parse().unwrap();
            assert!((back - v).abs() <= 1e-12 * v.abs(), "{v} → {t}");
        }
        // what fits keeps the shortest exact text
        assert_eq!(real_within(0.5, CALCULIX_NUMBER_CHARS), "0.5");
        assert_eq!(real_within(-7.85e-9, CALCULIX_NUMBER_CHARS), "-7.85e-9");
        assert_eq!(
            real_within(0.1 + 0.2, CALCULIX_NUMBER_CHARS),
            "0.30000000000000004"
        );
    }
}
