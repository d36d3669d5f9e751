//! The format-neutral finite-element model every later stage works on.
//!
//! Readers (`bdf`, later `inp`) fill a [`Model`]; its physical values are SI (m, kg, s, N)
//! once [`Model::scale_to_si`] has run, which the readers do before returning. Node
//! positions are kept both as given (in their input coordinate system, for writing
//! back) and resolved into the basic (model) frame.

mod check;
pub mod coord;
pub mod mass;
pub mod section;
pub mod shape;

use std::collections::{BTreeMap, HashMap};

use nalgebra::Point3;

pub use coord::{CoordDef, CoordKind, CoordSystem, Frame};
pub use section::{BeamStation, Section, SectionPly};

use crate::source::{SourceMap, Span};
use crate::units::{SiFactors, UnitSystem};

/// An entity id as in the deck (grid, element, property, material, coordinate system).
pub type Id = u32;

/// The file format a model was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeckFormat {
    /// Nastran bulk data.
    Bdf,
    /// Abaqus / CalculiX input.
    Inp,
}

impl DeckFormat {
    /// Lower-case name (`bdf`, `inp`).
    pub fn name(self) -> &'static str {
        match self {
            DeckFormat::Bdf => "bdf",
            DeckFormat::Inp => "inp",
        }
    }
}

/// A grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Grid id.
    pub id: Id,
    /// Input coordinate system (0 = basic).
    pub cp: Id,
    /// Coordinates as given in `cp` (lengths in m after scaling; angles in degrees).
    pub x_input: [f64; 3],
    /// Displacement (output) coordinate system; loads at this node are given in it.
    pub cd: Id,
    /// Position in the basic (model) frame, m (valid once the model is resolved).
    pub position_model: Point3<f64>,
    /// Where the card is.
    pub span: Span,
}

/// Element type, format-neutral.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementKind {
    /// 3-node shell.
    Tria3,
    /// 6-node shell (corners, then mid-sides 1-2, 2-3, 3-1).
    Tria6,
    /// 4-node shell.
    Quad4,
    /// 8-node shell (corners, then mid-sides 1-2, 2-3, 3-4, 4-1).
    Quad8,
    /// 4-node shear panel.
    Shear,
    /// 2-node bar (CBAR).
    Bar,
    /// 2-node beam (CBEAM).
    Beam,
    /// 2-node rod with a property (CROD).
    Rod,
    /// 2-node rod with its own section (CONROD).
    Conrod,
    /// 4-node tetrahedron.
    Tetra4,
    /// 10-node tetrahedron.
    Tetra10,
    /// 5-node pyramid.
    Pyram5,
    /// 13-node pyramid.
    Pyram13,
    /// 6-node pentahedron (wedge).
    Penta6,
    /// 15-node pentahedron.
    Penta15,
    /// 8-node hexahedron.
    Hexa8,
    /// 20-node hexahedron.
    Hexa20,
}

impl ElementKind {
    /// True for shell-like surface elements.
    pub fn is_shell(self) -> bool {
        matches!(
            self,
            ElementKind::Tria3
                | ElementKind::Tria6
                | ElementKind::Quad4
                | ElementKind::Quad8
                | ElementKind::Shear
        )
    }

    /// True for two-node line elements.
    pub fn is_line(self) -> bool {
        matches!(
            self,
            ElementKind::Bar | ElementKind::Beam | ElementKind::Rod | ElementKind::Conrod
        )
    }

    /// True for volume elements.
    pub fn is_solid(self) -> bool {
        !self.is_shell() && !self.is_line()
    }

    /// Number of corner nodes (the straight-edged geometry).
    pub fn corners(self) -> usize {
        use ElementKind::*;
        match self {
            Tria3 | Tria6 => 3,
            Quad4 | Quad8 | Shear | Tetra4 | Tetra10 => 4,
            Bar | Beam | Rod | Conrod => 2,
            Pyram5 | Pyram13 => 5,
            Penta6 | Penta15 => 6,
            Hexa8 | Hexa20 => 8,
        }
    }
}

/// The card an element was read from (kept so that it is written back the same way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[allow(missing_docs)]
pub enum ElementCard {
    CQUAD4,
    CQUADR,
    CTRIA3,
    CTRIAR,
    CQUAD8,
    CTRIA6,
    CSHEAR,
    CBAR,
    CBEAM,
    CBEND,
    CROD,
    CONROD,
    CHEXA,
    CPENTA,
    CTETRA,
    CPYRAM,
}

impl ElementCard {
    /// The card name.
    pub fn name(self) -> &'static str {
        use ElementCard::*;
        match self {
            CQUAD4 => "CQUAD4",
            CQUADR => "CQUADR",
            CTRIA3 => "CTRIA3",
            CTRIAR => "CTRIAR",
            CQUAD8 => "CQUAD8",
            CTRIA6 => "CTRIA6",
            CSHEAR => "CSHEAR",
            CBAR => "CBAR",
            CBEAM => "CBEAM",
            CBEND => "CBEND",
            CROD => "CROD",
            CONROD => "CONROD",
            CHEXA => "CHEXA",
            CPENTA => "CPENTA",
            CTETRA => "CTETRA",
            CPYRAM => "CPYRAM",
        }
    }
}

/// Material orientation of a shell: an angle or a material coordinate system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThetaOrMcid {
    /// Angle in degrees.
    Theta(f64),
    /// Coordinate system id.
    Mcid(Id),
}

/// Shell element data beyond the connectivity.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellData {
    /// Material orientation.
    pub theta_mcid: ThetaOrMcid,
    /// Offset of the reference plane (m), `None` when blank.
    pub zoffs: Option<f64>,
    /// TFLAG: 0 thicknesses are values, 1 they are factors of the property's thickness.
    pub tflag: u8,
    /// Thickness at each corner (m or factor), `None` for "use the property's".
    pub thickness: Option<Box<[Option<f64>; 4]>>,
}

/// Orientation of a bar or beam: a vector or a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// Vector X1, X2, X3 (in the displacement system of end A, per OFFT).
    Vector([f64; 3]),
    /// Grid G0 (the vector from end A to G0).
    Grid(Id),
    /// Not given (CROD-like use).
    None,
}

/// Bar/beam data beyond the connectivity.
#[derive(Debug, Clone, PartialEq)]
pub struct LineData {
    /// Orientation vector or grid.
    pub orientation: Orientation,
    /// OFFT (`GGG` default) or, for CBEAM, BIT: kept as text.
    pub offt: Option<Box<str>>,
    /// Pin flags at A and B (0 = none).
    pub pins: [u32; 2],
    /// Offset vectors at A and B (m), in the frame that OFFT names (default: the
    /// displacement system of the grid).
    pub offsets: [[f64; 3]; 2],
    /// CBEAM scalar points SA, SB (0 = none).
    pub scalar_points: [Id; 2],
    /// CBEND: the geometry option GEOM (1–4) by which the arc follows from GA, GB, the
    /// orientation and the PBEND's RB or THETAB; `None` for straight elements.
    pub bend_geom: Option<u8>,
}

/// An element card seaload does not read, kept for the check that no mass goes unread.
#[derive(Debug, Clone, PartialEq)]
pub struct UnreadElement {
    /// Card name.
    pub card: String,
    /// The property (or, when `by_material`, the material) it names.
    pub reference: Id,
    /// True when the card names a material directly (CTRIAX6).
    pub by_material: bool,
    /// Where the card is.
    pub span: Span,
}

/// What a PBEND says about the arc of its CBENDs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendArc {
    /// RB, the bend radius of the line of centroids (m), if given.
    pub radius: Option<f64>,
    /// THETAB, the arc angle of the element (degrees), if given.
    pub angle_deg: Option<f64>,
}

/// CONROD's own section.
#[derive(Debug, Clone, PartialEq)]
pub struct ConrodData {
    /// Material id.
    pub mid: Id,
    /// Area (m²).
    pub area: f64,
    /// Torsion constant (m⁴).
    pub j: f64,
    /// Torsional stress coefficient (m).
    pub c: f64,
    /// Non-structural mass per length (kg/m).
    pub nsm: f64,
}

/// Element data that depends on the element family.
#[derive(Debug, Clone, PartialEq)]
pub enum ElementData {
    /// Nothing beyond nodes (solids, CSHEAR, CROD).
    None,
    /// Shell orientation, offset and thicknesses.
    Shell(ShellData),
    /// Bar or beam orientation, pins and offsets.
    Line(Box<LineData>),
    /// CONROD section.
    Conrod(Box<ConrodData>),
}

/// The node ids of an element: inline up to ten (every element but the quadratic
/// pentahedra, pyramids and hexahedra), so that reading a million elements does not
/// allocate a million times. Dereferences to `&[Id]`.
#[derive(Clone)]
pub enum NodeIds {
    /// Up to ten ids.
    Inline {
        /// How many of `ids` are used.
        len: u8,
        /// The ids.
        ids: [Id; 10],
    },
    /// More than ten.
    Heap(Box<[Id]>),
}

impl NodeIds {
    /// Copies `ids`.
    pub fn from_slice(ids: &[Id]) -> NodeIds {
        if ids.len() <= 10 {
            let mut a = [0; 10];
            a[..ids.len()].copy_from_slice(ids);
            NodeIds::Inline {
                len: ids.len() as u8,
                ids: a,
            }
        } else {
            NodeIds::Heap(ids.into())
        }
    }
}

impl std::ops::Deref for NodeIds {
    type Target = [Id];
    fn deref(&self) -> &[Id] {
        match self {
            NodeIds::Inline { len, ids } => &ids[..*len as usize],
            NodeIds::Heap(b) => b,
        }
    }
}

impl<'a> IntoIterator for &'a NodeIds {
    type Item = &'a Id;
    type IntoIter = std::slice::Iter<'a, Id>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl PartialEq for NodeIds {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl std::fmt::Debug for NodeIds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// One element.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Element id.
    pub id: Id,
    /// Element type.
    pub kind: ElementKind,
    /// The card it came from.
    pub card: ElementCard,
    /// Property id (0 for CONROD).
    pub pid: Id,
    /// Node ids in card order; 0 marks an omitted mid-side node.
    pub nodes: NodeIds,
    /// Family-specific data.
    pub data: ElementData,
    /// Where the card is.
    pub span: Span,
}

/// A ply of a composite shell.
#[derive(Debug, Clone, PartialEq)]
pub struct Ply {
    /// Global ply id (PCOMPG), else 0.
    pub global_id: Id,
    /// Material.
    pub mid: Id,
    /// Thickness (m).
    pub t: f64,
    /// Orientation (degrees).
    pub theta: f64,
    /// Stress output request (`YES`/`NO`), as given.
    pub sout: Option<Box<str>>,
}

/// A beam cross-section station (for mass: area and non-structural mass).
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Position along the element as a fraction of its length (0 = end A).
    pub x_rel: f64,
    /// Area (m²).
    pub area: f64,
    /// Non-structural mass per length (kg/m).
    pub nsm: f64,
}

/// How a property contributes mass.
#[derive(Debug, Clone, PartialEq)]
pub enum PropertyMass {
    /// Shell: mass per area = Σ ρ(mid)·t + nsm. One layer for PSHELL/PSHEAR, one per ply
    /// for PCOMP/PCOMPG (a symmetric laminate lists each ply twice).
    Area {
        /// (material, thickness m) per layer.
        layers: Vec<(Id, f64)>,
        /// Non-structural mass per area (kg/m²).
        nsm: f64,
        /// True when element corner thicknesses may replace the layer thickness (PSHELL).
        element_thickness: bool,
    },
    /// Line: mass per length = ρ(mid)·A(x) + nsm(x), linear between stations.
    Line {
        /// Material.
        mid: Id,
        /// Stations, sorted by `x_rel`, at least one.
        stations: Vec<Station>,
    },
    /// Solid: density of `mid`.
    Solid {
        /// Material.
        mid: Id,
    },
    /// A property seaload reads but that holds no mass information it uses.
    None,
}

/// One property card.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// Property id.
    pub id: Id,
    /// Card name (`PSHELL`, `PCOMP`, `PBARL`, ...).
    pub card: &'static str,
    /// Mass rule.
    pub mass: PropertyMass,
    /// Materials it names (for reference checks).
    pub materials: Vec<Id>,
    /// What it is structurally, for writing in another format.
    pub section: Section,
    /// Its name: the element set of an INP section (`None` for BDF properties).
    pub name: Option<Box<str>>,
    /// The card's fields as written in the deck (deck units), for writing back; empty
    /// when the property did not come from a BDF card (then `section` is written).
    pub raw: Vec<Box<str>>,
    /// Where the card is.
    pub span: Span,
}

impl Property {
    /// A property defined by its section alone (no BDF fields): mass rule and materials
    /// derived from it. `card` is the Nastran card it is written as.
    pub fn from_section(
        id: Id,
        card: &'static str,
        section: Section,
        name: Option<Box<str>>,
        span: Span,
    ) -> Result<Property, String> {
        Ok(Property {
            id,
            card,
            mass: section.mass_rule()?,
            materials: section.materials(),
            section,
            name,
            raw: Vec::new(),
            span,
        })
    }
}

/// A named set of nodes or elements (INP `*NSET`/`*ELSET`), ids sorted and unique.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedSet {
    /// Name as written (INP names are case-insensitive; compare upper-cased).
    pub name: Box<str>,
    /// Node set (true) or element set.
    pub nodes: bool,
    /// Member ids.
    pub ids: Vec<Id>,
}

/// One material card.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Material id.
    pub id: Id,
    /// Card name (`MAT1`, `MAT8`, ...).
    pub card: &'static str,
    /// Mass density (kg/m³ after scaling, WTMASS included); 0 when blank.
    pub rho: f64,
    /// Young's modulus (Pa), MAT1 only.
    pub e: Option<f64>,
    /// Shear modulus (Pa), MAT1 only.
    pub g: Option<f64>,
    /// Poisson's ratio, MAT1 only.
    pub nu: Option<f64>,
    /// Its name (INP `*MATERIAL, NAME=`; `None` for BDF materials).
    pub name: Option<Box<str>>,
    /// The card's fields as written in the deck (deck units), for writing back.
    pub raw: Vec<Box<str>>,
    /// Where the card is.
    pub span: Span,
}

/// A concentrated mass element.
#[derive(Debug, Clone, PartialEq)]
pub enum PointMassKind {
    /// CONM2: mass with an offset and an inertia about its own centre of gravity.
    Conm2 {
        /// CID: -1 offset is the absolute position in basic, 0 offset in basic, >0 in CID.
        cid: i64,
        /// Mass (kg).
        mass: f64,
        /// Offset X1, X2, X3 (m), see `cid`.
        offset: [f64; 3],
        /// I11, I21, I22, I31, I32, I33 (kg·m²) about the mass's own CG, in CID (basic
        /// when `cid` ≤ 0). Nastran's sign: the inertia tensor has −I21, −I31, −I32 off the
        /// diagonal.
        inertia: [f64; 6],
    },
    /// CONM1: a 6×6 mass matrix at the grid (lower triangle by rows, M11, M21, M22, ...),
    /// in CID (kg, kg·m, kg·m²).
    Conm1 {
        /// Coordinate system of the matrix (0 = basic).
        cid: Id,
        /// Lower triangle, 21 values.
        m: Box<[f64; 21]>,
    },
    /// CMASS2: a scalar mass between components of two grids (either may be absent).
    Cmass2 {
        /// Mass (kg).
        mass: f64,
        /// Component of `node` (1-6, 0 for a scalar point).
        c1: u8,
        /// Second grid (0 = grounded).
        g2: Id,
        /// Its component.
        c2: u8,
    },
}

/// A concentrated mass on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// Element id.
    pub id: Id,
    /// The grid it is attached to (G1 for CMASS2; 0 when absent).
    pub node: Id,
    /// The mass definition.
    pub kind: PointMassKind,
    /// Where the card is.
    pub span: Span,
}

/// A non-structural-mass card (NSM, NSM1, NSML, NSML1).
#[derive(Debug, Clone, PartialEq)]
pub struct NsmCard {
    /// Set id (selected by case control `NSM = SID`).
    pub sid: Id,
    /// Card name.
    pub card: &'static str,
    /// What the ids name: `PSHELL`, `PCOMP`, `PBAR`, `PBARL`, `PBEAM`, `PBEAML`, `PROD`,
    /// `PSHEAR`, `ELEMENT`, `CONROD`, or an element card name.
    pub target: Box<str>,
    /// (ids, value) pairs; `None` means ALL. Value per area (kg/m²) or per length (kg/m)
    /// for NSM/NSM1, total mass (kg) spread over the set for NSML/NSML1.
    pub entries: Vec<(Option<IdRange>, f64)>,
    /// Where the card is.
    pub span: Span,
}

/// A single-point constraint or load card kept for writing back.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadCard {
    /// SPC: (grid, components, enforced value) triples.
    Spc {
        /// Set id.
        sid: Id,
        /// (grid, components as digits, enforced value in the deck's units: it is not
        /// scaled, since one value may hold for translations and rotations at once).
        entries: Vec<(Id, Box<str>, f64)>,
    },
    /// SPC1: components on a list of grids.
    Spc1 {
        /// Set id.
        sid: Id,
        /// Components as digits.
        components: Box<str>,
        /// Grids, as inclusive ranges (`G1 THRU G2`: the grids in it need not exist).
        grids: Vec<IdRange>,
    },
    /// FORCE (N) or MOMENT (N·m): `f * n` in CID at grid `g`.
    Force {
        /// True for MOMENT.
        moment: bool,
        /// Set id.
        sid: Id,
        /// Grid.
        g: Id,
        /// Coordinate system.
        cid: Id,
        /// Scale (N or N·m).
        f: f64,
        /// Direction components.
        n: [f64; 3],
        /// Where the card is.
        span: Span,
    },
    /// GRAV: acceleration `a * n` in CID (m/s²).
    Grav {
        /// Set id.
        sid: Id,
        /// Coordinate system.
        cid: Id,
        /// Scale (m/s²).
        a: f64,
        /// Direction.
        n: [f64; 3],
        /// MB flag.
        mb: i64,
    },
    /// LOAD: combination S·Σ Si·Li.
    Load {
        /// Set id.
        sid: Id,
        /// Overall scale.
        s: f64,
        /// (scale, load set) pairs.
        terms: Vec<(f64, Id)>,
    },
}

/// A rigid element kept for writing back.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidElement {
    /// Element id.
    pub id: Id,
    /// Card name (`RBE2`, `RBE3`).
    pub card: &'static str,
    /// The card's fields as written in the deck (empty when not read from a BDF card).
    pub raw: Vec<Box<str>>,
    /// Grids it names: for RBE2 the independent grid GN first, then the dependent ones;
    /// for RBE3 the reference grid.
    pub nodes: Vec<Id>,
    /// RBE2: the dependent components CM as digits (`123456` for a rigid tie).
    pub components: Option<Box<str>>,
    /// Where the card is.
    pub span: Span,
}

/// PARAM values seaload uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// PARAM,WTMASS (default 1).
    pub wtmass: f64,
    /// PARAM,GRDPNT (reference grid of the weight generator; `None` when absent).
    pub grdpnt: Option<i64>,
    /// Every PARAM as read (name → fields), for writing back.
    pub raw: BTreeMap<String, Vec<Box<str>>>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            wtmass: 1.0,
            grdpnt: None,
            raw: BTreeMap::new(),
        }
    }
}

/// Id → position in a vector: a direct table when the ids are dense enough (the usual
/// case: at most four slots per item), a hash map otherwise.
#[derive(Debug, Clone)]
enum IdIndex {
    Dense(Vec<u32>),
    Sparse(HashMap<Id, u32>),
}

impl Default for IdIndex {
    fn default() -> Self {
        IdIndex::Dense(Vec::new())
    }
}

impl IdIndex {
    const NONE: u32 = u32::MAX;

    /// Indexes `ids` (positions in their vector); repeated ids go to `dups` as
    /// (kind, id, every position), the first position being the one indexed.
    fn build(
        ids: &[Id],
        kind: &'static str,
        dups: &mut Vec<(&'static str, Id, Vec<usize>)>,
    ) -> IdIndex {
        let mut extra: BTreeMap<Id, Vec<usize>> = BTreeMap::new();
        let max = ids.iter().copied().max().unwrap_or(0) as usize;
        let index = if max <= 4 * ids.len() + 1024 {
            let mut table = vec![Self::NONE; max + 1];
            for (i, &id) in ids.iter().enumerate() {
                let slot = &mut table[id as usize];
                if *slot == Self::NONE {
                    *slot = i as u32;
                } else {
                    extra
                        .entry(id)
                        .or_insert_with(|| vec![*slot as usize])
                        .push(i);
                }
            }
            IdIndex::Dense(table)
        } else {
            let mut map: HashMap<Id, u32> = HashMap::with_capacity(ids.len());
            for (i, &id) in ids.iter().enumerate() {
                if let Some(&first) = map.get(&id) {
                    extra
                        .entry(id)
                        .or_insert_with(|| vec![first as usize])
                        .push(i);
                } else {
                    map.insert(id, i as u32);
                }
            }
            IdIndex::Sparse(map)
        };
        dups.extend(extra.into_iter().map(|(k, v)| (kind, k, v)));
        index
    }

    fn get(&self, id: Id) -> Option<usize> {
        match self {
            IdIndex::Dense(t) => t
                .get(id as usize)
                .copied()
                .filter(|&i| i != Self::NONE)
                .map(|i| i as usize),
            IdIndex::Sparse(m) => m.get(&id).map(|&i| i as usize),
        }
    }
}

/// An inclusive range of ids (`first THRU last`; a single id when equal).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IdRange {
    /// First id.
    pub first: Id,
    /// Last id (≥ `first`).
    pub last: Id,
}

impl IdRange {
    /// True if `id` is in the range.
    pub fn contains(&self, id: Id) -> bool {
        self.first <= id && id <= self.last
    }

    /// True for a single id.
    pub fn is_single(&self) -> bool {
        self.first == self.last
    }
}

/// A format-neutral structural model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Format it was read from.
    pub format: DeckFormat,
    /// The deck's unit system (values here are SI).
    pub units: UnitSystem,
    /// The files read.
    pub sources: SourceMap,
    /// Grid points, in reading order.
    pub nodes: Vec<Node>,
    /// Coordinate systems (not the basic one).
    pub coords: Vec<CoordSystem>,
    /// Elements, in reading order.
    pub elements: Vec<Element>,
    /// Properties.
    pub properties: Vec<Property>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Concentrated masses.
    pub point_masses: Vec<PointMass>,
    /// Non-structural-mass cards.
    pub nsm: Vec<NsmCard>,
    /// The NSM set selected by case control (`NSM = n`), if any.
    pub nsm_set: Option<Id>,
    /// Constraints and loads.
    pub loads: Vec<LoadCard>,
    /// Rigid elements.
    pub rigid: Vec<RigidElement>,
    /// PARAMs.
    pub params: Params,
    /// Cards read but not supported: name → count.
    pub unsupported: BTreeMap<String, usize>,
    /// Where the first card of each name in [`Model::unsupported`] is (when the reader
    /// knew: [`Model::count_unsupported`]).
    pub unsupported_at: BTreeMap<String, Span>,
    /// Facts worth a user's attention that are not errors.
    pub warnings: Vec<String>,
    /// Ids of property and material cards that seaload does not read (id → card name):
    /// elements naming them are kept, with a warning, and carry no mass.
    pub foreign: BTreeMap<Id, String>,
    /// Those property and material cards as read (name, fields after the name), so that
    /// a BDF written from the model still holds what its elements name.
    pub foreign_cards: Vec<(String, Vec<Box<str>>)>,
    /// Scalar points (SPOINT), as ranges: scalar masses on them add no rigid-body mass.
    pub scalar_points: Vec<IdRange>,
    /// Named node and element sets (INP `*NSET`/`*ELSET`).
    pub sets: Vec<NamedSet>,
    /// PBEND arcs by property id (RB, THETAB), for the length of CBEND elements.
    pub bend_arcs: BTreeMap<Id, BendArc>,
    /// Element cards seaload does not read but that carry mass through the property or
    /// material they name (CTUBE, CQUADX, CTRIAX6, ...): what [`mass::unread_mass`]
    /// checks.
    pub unread_elements: Vec<UnreadElement>,
    node_index: IdIndex,
    element_index: IdIndex,
    property_index: IdIndex,
    material_index: IdIndex,
    coord_index: IdIndex,
}

impl Model {
    /// An empty model.
    pub fn new(format: DeckFormat, units: UnitSystem) -> Model {
        Model {
            format,
            units,
            sources: SourceMap::new(),
            nodes: Vec::new(),
            coords: Vec::new(),
            elements: Vec::new(),
            properties: Vec::new(),
            materials: Vec::new(),
            point_masses: Vec::new(),
            nsm: Vec::new(),
            nsm_set: None,
            loads: Vec::new(),
            rigid: Vec::new(),
            params: Params::default(),
            unsupported: BTreeMap::new(),
            unsupported_at: BTreeMap::new(),
            warnings: Vec::new(),
            foreign: BTreeMap::new(),
            foreign_cards: Vec::new(),
            scalar_points: Default::default(),
            sets: Vec::new(),
            bend_arcs: BTreeMap::new(),
            unread_elements: Vec::new(),
            node_index: IdIndex::default(),
            element_index: IdIndex::default(),
            property_index: IdIndex::default(),
            material_index: IdIndex::default(),
            coord_index: IdIndex::default(),
        }
    }

    /// Counts `n` unsupported cards named `name`, the first of them at `span`.
    pub fn count_unsupported(&mut self, name: String, n: usize, span: Span) {
        self.unsupported_at.entry(name.clone()).or_insert(span);
        *self.unsupported.entry(name).or_insert(0) += n;
    }

    /// Rebuilds the id → index maps. Returns the ids that occur more than once per
    /// kind, as (kind, id, indices).
    pub fn build_indices(&mut self) -> Vec<(&'static str, Id, Vec<usize>)> {
        let mut dups = Vec::new();
        let ids: Vec<Id> = self.nodes.iter().map(|n| n.id).collect();
        self.node_index = IdIndex::build(&ids, "GRID", &mut dups);
        let ids: Vec<Id> = self.elements.iter().map(|e| e.id).collect();
        self.element_index = IdIndex::build(&ids, "element", &mut dups);
        let ids: Vec<Id> = self.properties.iter().map(|p| p.id).collect();
        self.property_index = IdIndex::build(&ids, "property", &mut dups);
        let ids: Vec<Id> = self.materials.iter().map(|m| m.id).collect();
        self.material_index = IdIndex::build(&ids, "material", &mut dups);
        let ids: Vec<Id> = self.coords.iter().map(|c| c.id).collect();
        self.coord_index = IdIndex::build(&ids, "coordinate system", &mut dups);
        dups
    }

    /// Position of node `id` in [`Model::nodes`].
    pub fn node_slot(&self, id: Id) -> Option<usize> {
        self.node_index.get(id)
    }

    /// Position of coordinate system `id` in [`Model::coords`].
    pub fn coord_slot(&self, id: Id) -> Option<usize> {
        self.coord_index.get(id)
    }

    /// The node with id `id`.
    pub fn node(&self, id: Id) -> Option<&Node> {
        self.node_index.get(id).map(|i| &self.nodes[i])
    }

    /// The element with id `id`.
    pub fn element(&self, id: Id) -> Option<&Element> {
        self.element_index.get(id).map(|i| &self.elements[i])
    }

    /// The property with id `id`.
    pub fn property(&self, id: Id) -> Option<&Property> {
        self.property_index.get(id).map(|i| &self.properties[i])
    }

    /// The material with id `id`.
    pub fn material(&self, id: Id) -> Option<&Material> {
        self.material_index.get(id).map(|i| &self.materials[i])
    }

    /// The coordinate system with id `id` (`None` for 0, the basic system).
    pub fn coord(&self, id: Id) -> Option<&CoordSystem> {
        self.coord_index.get(id).map(|i| &self.coords[i])
    }

    /// Number of elements per type name (card names, e.g. `CQUAD4`), concentrated
    /// masses included.
    pub fn element_counts(&self) -> BTreeMap<String, usize> {
        let mut counts = BTreeMap::new();
        for e in &self.elements {
            *counts.entry(e.card.name().to_string()).or_insert(0) += 1;
        }
        for m in &self.point_masses {
            let name = match m.kind {
                PointMassKind::Conm2 { .. } => "CONM2",
                PointMassKind::Conm1 { .. } => "CONM1",
                PointMassKind::Cmass2 { .. } => "CMASS2",
            };
            *counts.entry(name.to_string()).or_insert(0) += 1;
        }
        counts
    }

    /// Position (m, basic frame) of node `id`, or `None` if there is no such node.
    pub fn position(&self, id: Id) -> Option<Point3<f64>> {
        self.node(id).map(|n| n.position_model)
    }

    /// Multiplies every dimensional value by the SI value of its deck unit, and every mass
    /// input by `wtmass` too. Readers call this once, after reading all cards in deck units.
    pub fn scale_to_si(&mut self) {
        let f = self.si_factors();
        if f.is_identity() {
            return;
        }
        let l = f.length;
        let scale3 = |x: &mut [f64; 3]| x.iter_mut().for_each(|v| *v *= l);
        let kinds: HashMap<Id, CoordKind> = self.coords.iter().map(|c| (c.id, c.kind)).collect();
        let kind = |id: &Id| kinds.get(id).copied().unwrap_or(CoordKind::Rectangular);
        for n in &mut self.nodes {
            let k = kind(&n.cp);
            for (i, v) in n.x_input.iter_mut().enumerate() {
                *v *= k.coordinate_factor(i, l);
            }
        }
        for c in &mut self.coords {
            if let CoordDef::Points { rid, a, b, c: cc } = &mut c.def {
                let k = kind(rid);
                for p in [a, b, cc] {
                    for (i, v) in p.iter_mut().enumerate() {
                        *v *= k.coordinate_factor(i, l);
                    }
                }
            }
        }
        for e in &mut self.elements {
            match &mut e.data {
                ElementData::Shell(s) => {
                    if let Some(z) = &mut s.zoffs {
                        *z *= l;
                    }
                    if s.tflag == 0
                        && let Some(t) = &mut s.thickness
                    {
                        t.iter_mut().flatten().for_each(|v| *v *= l);
                    }
                }
                ElementData::Line(d) => {
                    if let Orientation::Vector(v) = &mut d.orientation {
                        // a direction: no unit, but keep its magnitude meaningful in m
                        scale3(v);
                    }
                    scale3(&mut d.offsets[0]);
                    scale3(&mut d.offsets[1]);
                }
                ElementData::Conrod(c) => {
                    c.area *= f.area();
                    c.j *= f.area() * f.area();
                    c.c *= l;
                    c.nsm *= f.line_mass();
                }
                ElementData::None => {}
            }
        }
        for p in &mut self.properties {
            p.section.scale(&f);
            match &mut p.mass {
                PropertyMass::Area { layers, nsm, .. } => {
                    layers.iter_mut().for_each(|(_, t)| *t *= l);
                    *nsm *= f.area_mass();
                }
                PropertyMass::Line { stations, .. } => {
                    for s in stations {
                        s.area *= f.area();
                        s.nsm *= f.line_mass();
                    }
                }
                PropertyMass::Solid { .. } | PropertyMass::None => {}
            }
        }
        for arc in self.bend_arcs.values_mut() {
            if let Some(r) = &mut arc.radius {
                *r *= l;
            }
        }
        for mat in &mut self.materials {
            mat.rho *= f.density;
            for v in [&mut mat.e, &mut mat.g].into_iter().flatten() {
                *v *= f.stress();
            }
        }
        for pm in &mut self.point_masses {
            match &mut pm.kind {
                PointMassKind::Conm2 {
                    mass,
                    offset,
                    inertia,
                    ..
                } => {
                    *mass *= f.mass;
                    scale3(offset);
                    inertia.iter_mut().for_each(|v| *v *= f.inertia);
                }
                PointMassKind::Conm1 { m, .. } => {
                    for (k, (r, c)) in lower_triangle_6().enumerate() {
                        m[k] *= f.mass_matrix(r, c);
                    }
                }
                PointMassKind::Cmass2 { mass, c1, .. } => {
                    *mass *= if *c1 >= 4 { f.inertia } else { f.mass }
                }
            }
        }
        for n in &mut self.nsm {
            let per = n.unit(&f);
            n.entries.iter_mut().for_each(|(_, v)| *v *= per);
        }
        for ld in &mut self.loads {
            match ld {
                LoadCard::Spc { .. } | LoadCard::Spc1 { .. } | LoadCard::Load { .. } => {}
                LoadCard::Force { moment, f: v, .. } => {
                    *v *= if *moment { f.moment() } else { f.force }
                }
                LoadCard::Grav { a, .. } => *a *= f.acceleration,
            }
        }
    }

    /// The SI factors of the deck's units with its WTMASS.
    pub fn si_factors(&self) -> SiFactors {
        SiFactors::new(self.units, self.params.wtmass)
    }
}

/// (row, column) of the 21 entries of a symmetric 6×6 matrix's lower triangle, by rows
/// (CONM1's order: M11, M21, M22, M31, ...).
pub fn lower_triangle_6() -> impl Iterator<Item = (usize, usize)> {
    (0..6).flat_map(|r| (0..=r).map(move |c| (r, c)))
}

impl NsmCard {
    /// The SI value of one deck unit of this card's values: a mass (NSML, NSML1), a mass
    /// per length (line properties and elements) or a mass per area.
    pub fn unit(&self, f: &SiFactors) -> f64 {
        if self.card.starts_with("NSML") {
            f.mass
        } else if matches!(
            &*self.target,
            "PBAR" | "PBARL" | "PBEAM" | "PBEAML" | "PROD" | "CONROD" | "CBAR" | "CBEAM" | "CROD"
        ) {
            f.line_mass()
        } else {
            f.area_mass()
        }
    }
}
