//! Typed, format-neutral section definitions: what a property means structurally, so that
//! a deck can be written in another format (PSHELL ⇄ `*SHELL SECTION`, PBARL ⇄ `*BEAM
//! SECTION`, ...). Values are SI once the model is scaled.

use std::f64::consts::PI;

use crate::model::{Id, PropertyMass, Station};
use crate::units::SiFactors;

/// One ply of a laminate (thickness in m, angle in degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPly {
    /// Material.
    pub mid: Id,
    /// Thickness (m).
    pub t: f64,
    /// Fibre angle (degrees).
    pub theta_deg: f64,
}

/// The structural definition of a property.
#[derive(Debug, Clone, PartialEq)]
pub enum Section {
    /// Homogeneous shell (PSHELL with one material for membrane and bending, `*SHELL
    /// SECTION`), or a membrane (PSHELL without a bending material, `*MEMBRANE SECTION`).
    /// Reference-surface offsets are the elements' (`ShellData::zoffs`).
    Shell {
        /// Material.
        mid: Id,
        /// Thickness (m).
        t: f64,
        /// Non-structural mass per area (kg/m²).
        nsm: f64,
        /// True for a membrane (no bending stiffness).
        membrane: bool,
    },
    /// Laminate, plies listed from the bottom (PCOMP with every ply written out,
    /// `*SHELL SECTION, COMPOSITE`).
    Composite {
        /// Plies, bottom to top.
        plies: Vec<SectionPly>,
        /// Non-structural mass per area (kg/m²).
        nsm: f64,
    },
    /// Shear panel (PSHEAR).
    Shear {
        /// Material.
        mid: Id,
        /// Thickness (m).
        t: f64,
        /// Non-structural mass per area (kg/m²).
        nsm: f64,
    },
    /// Beam with its section constants given (PBAR, uniform PBEAM, `*BEAM GENERAL
    /// SECTION`). I1 and I2 are Nastran's: I1 about the element z axis (bending in plane
    /// 1), I2 about the element y axis.
    BeamGeneral {
        /// Material.
        mid: Id,
        /// Area (m²).
        area: f64,
        /// Second moment I1 (m⁴).
        i1: f64,
        /// Second moment I2 (m⁴).
        i2: f64,
        /// Product I12 (m⁴).
        i12: f64,
        /// Torsion constant (m⁴).
        j: f64,
        /// Non-structural mass per length (kg/m).
        nsm: f64,
    },
    /// Beam with a library shape (uniform PBARL/PBEAML, `*BEAM SECTION`), dimensions in
    /// Nastran's order for its TYPE (`BAR`, `BOX`, `ROD`, `TUBE`, `I`, `L`, ...).
    BeamShape {
        /// Material.
        mid: Id,
        /// Nastran section type.
        shape: Box<str>,
        /// DIM1… (m).
        dims: Vec<f64>,
        /// Non-structural mass per length (kg/m).
        nsm: f64,
    },
    /// Beam whose constants vary along it, linear between stations (PBEAM with
    /// stations that differ from end A).
    TaperedBeam {
        /// Material.
        mid: Id,
        /// Stations sorted by `x_rel`, end A first (at 0); at least two.
        stations: Vec<BeamStation>,
    },
    /// Axial rod (PROD, a truss `*SOLID SECTION`).
    Rod {
        /// Material.
        mid: Id,
        /// Area (m²).
        area: f64,
        /// Torsion constant (m⁴).
        j: f64,
        /// Non-structural mass per length (kg/m).
        nsm: f64,
    },
    /// Solid (PSOLID, `*SOLID SECTION`).
    Solid {
        /// Material.
        mid: Id,
    },
    /// Something seaload keeps only as the fields it was read from (tapered beams,
    /// PSHELL with several materials, ...): it cannot be written in another format.
    Other,
}

/// The constants of a beam at one station along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamStation {
    /// Position as a fraction of the length from end A.
    pub x_rel: f64,
    /// Area (m²).
    pub area: f64,
    /// Second moment I1 (m⁴).
    pub i1: f64,
    /// Second moment I2 (m⁴).
    pub i2: f64,
    /// Product I12 (m⁴).
    pub i12: f64,
    /// Torsion constant (m⁴).
    pub j: f64,
    /// Non-structural mass per length (kg/m).
    pub nsm: f64,
}

impl Section {
    /// Multiplies lengths, areas, second moments and masses by their SI factors.
    pub fn scale(&mut self, f: &SiFactors) {
        let l = f.length;
        let l4 = f.area() * f.area();
        match self {
            Section::Shell { t, nsm, .. } => {
                *t *= l;
                *nsm *= f.area_mass();
            }
            Section::Composite { plies, nsm } => {
                plies.iter_mut().for_each(|p| p.t *= l);
                *nsm *= f.area_mass();
            }
            Section::Shear { t, nsm, .. } => {
                *t *= l;
                *nsm *= f.area_mass();
            }
            Section::BeamGeneral {
                area,
                i1,
                i2,
                i12,
                j,
                nsm,
                ..
            } => {
                *area *= f.area();
                for v in [i1, i2, i12, j] {
                    *v *= l4;
                }
                *nsm *= f.line_mass();
            }
            Section::BeamShape { dims, nsm, .. } => {
                dims.iter_mut().for_each(|d| *d *= l);
                *nsm *= f.line_mass();
            }
            Section::TaperedBeam { stations, .. } => {
                for s in stations {
                    s.area *= f.area();
                    for v in [&mut s.i1, &mut s.i2, &mut s.i12, &mut s.j] {
                        *v *= l4;
                    }
                    s.nsm *= f.line_mass();
                }
            }
            Section::Rod { area, j, nsm, .. } => {
                *area *= f.area();
                *j *= l4;
                *nsm *= f.line_mass();
            }
            Section::Solid { .. } | Section::Other => {}
        }
    }

    /// The material(s) it names.
    pub fn materials(&self) -> Vec<Id> {
        match self {
            Section::Shell { mid, .. }
            | Section::Shear { mid, .. }
            | Section::BeamGeneral { mid, .. }
            | Section::BeamShape { mid, .. }
            | Section::Rod { mid, .. }
            | Section::TaperedBeam { mid, .. }
            | Section::Solid { mid } => vec![*mid],
            Section::Composite { plies, .. } => plies.iter().map(|p| p.mid).collect(),
            Section::Other => Vec::new(),
        }
    }
}

/// Cross-section area of a PBARL/PBEAML section (MSC's definitions of the DIMi).
pub fn section_area(section: &str, d: &[f64]) -> Option<f64> {
    let d = |i: usize| d.get(i - 1).copied().unwrap_or(0.0);
    Some(match section {
        "ROD" => PI * d(1) * d(1),
        "TUBE" => PI * (d(1) * d(1) - d(2) * d(2)),
        "TUBE2" => PI * (d(1) * d(1) - (d(1) - d(2)) * (d(1) - d(2))),
        "BAR" => d(1) * d(2),
        "BOX" => d(1) * d(2) - (d(1) - 2.0 * d(4)) * (d(2) - 2.0 * d(3)),
        "BOX1" => d(1) * (d(3) + d(4)) + (d(2) - d(3) - d(4)) * (d(5) + d(6)),
        "I" => d(2) * d(5) + d(3) * d(6) + (d(1) - d(5) - d(6)) * d(4),
        "I1" => d(2) * d(3) + (d(4) - d(3)) * (d(1) + d(2)),
        "CHAN" => 2.0 * d(1) * d(4) + (d(2) - 2.0 * d(4)) * d(3),
        "CHAN1" => d(2) * d(3) + (d(4) - d(3)) * (d(1) + d(2)),
        "CHAN2" => 2.0 * d(1) * d(3) + (d(4) - 2.0 * d(1)) * d(2),
        "T" | "T2" | "L" => d(1) * d(3) + (d(2) - d(3)) * d(4),
        "T1" => d(1) * d(3) + d(2) * d(4),
        "H" | "CROSS" => d(2) * d(3) + d(1) * d(4),
        "Z" => d(1) * (d(4) - d(3)) + d(4) * d(2),
        "HEXA" => d(3) * (d(2) - d(1)),
        _ => return None,
    })
}

impl Section {
    /// The mass rule of this section (what `Property::mass` holds), or `None` for
    /// [`Section::Other`]. A beam shape seaload has no area formula for is an error
    /// message naming the shape.
    pub fn mass_rule(&self) -> Result<PropertyMass, String> {
        let line = |mid: Id, area: f64, nsm: f64| PropertyMass::Line {
            mid,
            stations: vec![Station {
                x_rel: 0.0,
                area,
                nsm,
            }],
        };
        Ok(match self {
            Section::Shell { mid, t, nsm, .. } => PropertyMass::Area {
                layers: vec![(*mid, *t)],
                nsm: *nsm,
                element_thickness: true,
            },
            Section::Composite { plies, nsm } => PropertyMass::Area {
                layers: plies.iter().map(|p| (p.mid, p.t)).collect(),
                nsm: *nsm,
                element_thickness: false,
            },
            Section::Shear { mid, t, nsm } => PropertyMass::Area {
                layers: vec![(*mid, *t)],
                nsm: *nsm,
                element_thickness: false,
            },
            Section::BeamGeneral { mid, area, nsm, .. } | Section::Rod { mid, area, nsm, .. } => {
                line(*mid, *area, *nsm)
            }
            Section::BeamShape {
                mid,
                shape,
                dims,
                nsm,
            } => {
                let area = section_area(shape, dims)
                    .ok_or_else(|| format!("no area formula for beam section {shape}"))?;
                line(*mid, area, *nsm)
            }
            Section::TaperedBeam { mid, stations } => PropertyMass::Line {
                mid: *mid,
                stations: stations
                    .iter()
                    .map(|s| Station {
                        x_rel: s.x_rel,
                        area: s.area,
                        nsm: s.nsm,
                    })
                    .collect(),
            },
            Section::Solid { mid } => PropertyMass::Solid { mid: *mid },
            Section::Other => PropertyMass::None,
        })
    }
}
