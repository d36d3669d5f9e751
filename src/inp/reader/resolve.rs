//! After the whole deck is read: sections become properties, mass elements point masses,
//! `*NONSTRUCTURAL MASS` NSM cards, rigid bodies RBE2s, transforms nodal frames; then
//! the model is scaled, checked and resolved like a BDF model.

use super::*;

/// Abaqus beam-section library shapes as Nastran PBARL types and dimensions.
fn beam_shape(shape: &str, d: &[f64]) -> Option<(&'static str, Vec<f64>)> {
    let g = |i: usize| d.get(i).copied().unwrap_or(0.0);
    Some(match shape {
        // a (along 1), b (along 2)
        "RECT" => ("BAR", vec![g(0), g(1)]),
        "CIRC" => ("ROD", vec![g(0)]),
        // outer radius, wall thickness
        "PIPE" => ("TUBE", vec![g(0), g(0) - g(1)]),
        // a, b, then the walls from the +1 side counter-clockwise: t1 (+1), t2 (+2),
        // t3 (−1), t4 (−2); BOX1 takes top, bottom, left, right
        "BOX" => ("BOX1", vec![g(0), g(1), g(3), g(5), g(4), g(2)]),
        // l (origin to bottom), h, b1 (bottom flange), b2 (top), t1, t2, t3 (web)
        "I" => ("I", vec![g(1), g(2), g(3), g(6), g(4), g(5)]),
        // a, b, t1 (horizontal leg), t2 (vertical leg)
        "L" => ("L", vec![g(0), g(1), g(2), g(3)]),
        _ => return None,
    })
}

const SHAPE_DIMS: [(&str, usize); 6] = [
    ("RECT", 2),
    ("CIRC", 1),
    ("PIPE", 2),
    ("BOX", 6),
    ("I", 7),
    ("L", 4),
];

impl Reader<'_> {
    fn material_id(&mut self, kw: &Keyword, key: &str) -> Option<Id> {
        let f = self.required_param(kw, key)?;
        let (span, text) = (f.span, f.text.clone());
        match self.materials.get(&text.to_ascii_uppercase()) {
            Some(&i) => Some(self.model.materials[i].id),
            None => {
                self.err(span, kw, At::Param(key), format!("no material {text:?}"));
                None
            }
        }
    }

    fn elset_of(&mut self, kw: &Keyword, scope: &Scope) -> Option<(Vec<Id>, String)> {
        let f = self.required_param(kw, "ELSET")?;
        let (span, text) = (f.span, f.text.clone());
        match self.set_members(false, scope, &text) {
            Some(m) => {
                let written = self
                    .set_names
                    .get(&(false, Reader::set_key(scope, &text)))
                    .cloned()
                    .unwrap_or(text);
                Some((m, written))
            }
            None => {
                self.err(
                    span,
                    kw,
                    At::Param("ELSET"),
                    format!("no element set {text:?}"),
                );
                None
            }
        }
    }

    fn node_id(&mut self, kw: &Keyword, key: &str, f: &Field, scope: &Scope) -> Option<Id> {
        if let Ok(id) = parse_id(&f.text) {
            return Some(id + scope.node_offset);
        }
        if let Some((inst, rest)) = f.text.rsplit_once('.')
            && let Ok(local) = parse_id(rest)
            && let Some(s) = self.instances.get(&inst.to_ascii_uppercase())
        {
            return Some(local + s.node_offset);
        }
        // a node set of one node
        if let Some(m) = self.set_members(true, scope, &f.text)
            && m.len() == 1
        {
            return Some(m[0]);
        }
        let t = f.text.clone();
        self.err(
            f.span,
            kw,
            At::Param(key),
            format!("expected a node label, found {t:?}"),
        );
        None
    }

    /// One section keyword: a property, and the elements of its set pointed at it.
    fn section(&mut self, s: &Pending, element_slot: &HashMap<Id, usize>) {
        let kw = &s.keyword;
        let Some((members, set_name)) = self.elset_of(kw, &s.scope) else {
            return;
        };
        let first = s.data.first();
        let line_needed = |me: &mut Self| -> Option<&DataLine> {
            if first.is_none() {
                me.err(kw.span, kw, At::Item(1, "DATA"), "no data line".into());
            }
            first
        };
        let id = self.model.properties.len() as Id + 1;
        let name = Some(set_name.clone().into_boxed_str());
        let mut zoffs_factor = 0.0;
        let mut n1: Option<[f64; 3]> = None;
        let (card, section, mass): (&'static str, Section, Option<PropertyMass>) =
            match kw.name.as_str() {
                "SHELL SECTION" | "MEMBRANE SECTION" => {
                    let membrane = kw.name == "MEMBRANE SECTION";
                    if kw.has("COMPOSITE") {
                        let mut plies = Vec::new();
                        for d in &s.data {
                            let Some(t) = self.real_required(kw, d, 0, "THICKNESS") else {
                                return;
                            };
                            let Some(mf) = d.fields.get(2).filter(|f| !f.text.is_empty()) else {
                                self.err(d.span, kw, At::Item(3, "MATERIAL"), "missing".into());
                                return;
                            };
                            let (mspan, mtext) = (mf.span, mf.text.clone());
                            let Some(&mi) = self.materials.get(&mtext.to_ascii_uppercase()) else {
                                self.err(
                                    mspan,
                                    kw,
                                    At::Item(3, "MATERIAL"),
                                    format!("no material {mtext:?}"),
                                );
                                return;
                            };
                            // an orientation name instead of an angle: 0 (the name is not read)
                            let theta = d
                                .fields
                                .get(3)
                                .and_then(|f| parse_real(&f.text))
                                .unwrap_or(0.0);
                            plies.push(SectionPly {
                                mid: self.model.materials[mi].id,
                                t,
                                theta_deg: theta,
                            });
                        }
                        if plies.is_empty() {
                            self.err(kw.span, kw, At::Item(1, "THICKNESS"), "no plies".into());
                            return;
                        }
                        ("PCOMP", Section::Composite { plies, nsm: 0.0 }, None)
                    } else {
                        let Some(mid) = self.material_id(kw, "MATERIAL") else {
                            return;
                        };
                        let Some(d) = line_needed(self) else {
                            return;
                        };
                        let Some(t) = self.real_required(kw, d, 0, "THICKNESS") else {
                            return;
                        };
                        (
                            "PSHELL",
                            Section::Shell {
                                mid,
                                t,
                                nsm: 0.0,
                                membrane,
                            },
                            None,
                        )
                    }
                }
                "SHELL GENERAL SECTION" => {
                    let Some(d) = line_needed(self) else {
                        return;
                    };
                    let Some(t) = self.real_required(kw, d, 0, "THICKNESS") else {
                        return;
                    };
                    let Some(density) = self.param_real(kw, "DENSITY") else {
                        return;
                    };
                    match (density, kw.has("MATERIAL")) {
                        (None, true) => {
                            let Some(mid) = self.material_id(kw, "MATERIAL") else {
                                return;
                            };
                            (
                                "PSHELL",
                                Section::Shell {
                                    mid,
                                    t,
                                    nsm: 0.0,
                                    membrane: false,
                                },
                                None,
                            )
                        }
                        (rho, _) => (
                            "PSHELL",
                            Section::Other,
                            Some(PropertyMass::Area {
                                layers: Vec::new(),
                                nsm: rho.unwrap_or(0.0) * t,
                                element_thickness: false,
                            }),
                        ),
                    }
                }
                "BEAM SECTION" => {
                    let Some(mid) = self.material_id(kw, "MATERIAL") else {
                        return;
                    };
                    let Some(shape) = self
                        .required_param(kw, "SECTION")
                        .map(|f| normalise(&f.text))
                    else {
                        return;
                    };
                    let Some(d) = line_needed(self) else {
                        return;
                    };
                    let Some(section) = self.shape_section(kw, d, &shape, mid) else {
                        return;
                    };
                    if let Some(d2) = s.data.get(1) {
                        n1 = self.direction(kw, d2);
                    }
                    ("PBARL", section, None)
                }
                "BEAM GENERAL SECTION" => {
                    let shape = kw
                        .value("SECTION")
                        .map_or("GENERAL".to_string(), |f| normalise(&f.text));
                    let Some(density) = self.param_real(kw, "DENSITY") else {
                        return;
                    };
                    let Some(d) = line_needed(self) else {
                        return;
                    };
                    if let Some(d2) = s.data.get(1) {
                        n1 = self.direction(kw, d2);
                    }
                    let (e, g) = match s.data.get(2) {
                        Some(d3) => (
                            self.real_or(kw, d3, 0, "E", 0.0),
                            self.real_or(kw, d3, 1, "G", 0.0),
                        ),
                        None => (Some(0.0), Some(0.0)),
                    };
                    let (Some(e), Some(g)) = (e, g) else {
                        return;
                    };
                    // the section's own material
                    let mid = self.model.materials.len() as Id + 1;
                    self.model.materials.push(Material {
                        id: mid,
                        card: "MAT1",
                        rho: density.unwrap_or(0.0),
                        e: (e != 0.0).then_some(e),
                        g: (g != 0.0).then_some(g),
                        nu: (e != 0.0 && g != 0.0).then(|| e / (2.0 * g) - 1.0),
                        name: Some(format!("{set_name}-GENERAL").into()),
                        raw: Vec::new(),
                        span: kw.span,
                    });
                    if shape == "GENERAL" {
                        let mut v = [0.0; 5];
                        for (k, name) in ["A", "I11", "I12", "I22", "J"].iter().enumerate() {
                            let Some(x) = self.real_or(kw, d, k, name, 0.0) else {
                                return;
                            };
                            v[k] = x;
                        }
                        (
                            "PBAR",
                            // Abaqus's 1-axis is the element y axis: I11 = I2, I22 = I1
                            Section::BeamGeneral {
                                mid,
                                area: v[0],
                                i1: v[3],
                                i2: v[1],
                                i12: v[2],
                                j: v[4],
                                nsm: 0.0,
                            },
                            None,
                        )
                    } else {
                        let Some(section) = self.shape_section(kw, d, &shape, mid) else {
                            return;
                        };
                        ("PBARL", section, None)
                    }
                }
                _ => {
                    // *SOLID SECTION: trusses take an area, solids nothing
                    let Some(mid) = self.material_id(kw, "MATERIAL") else {
                        return;
                    };
                    let any_rod = members.iter().any(|e| {
                        element_slot
                            .get(e)
                            .is_some_and(|&i| self.model.elements[i].kind == ElementKind::Rod)
                    });
                    if any_rod {
                        let area = match first {
                            Some(d) => match self.real_or(kw, d, 0, "AREA", 1.0) {
                                Some(a) => a,
                                None => return,
                            },
                            None => 1.0,
                        };
                        (
                            "PROD",
                            Section::Rod {
                                mid,
                                area,
                                j: 0.0,
                                nsm: 0.0,
                            },
                            None,
                        )
                    } else {
                        ("PSOLID", Section::Solid { mid }, None)
                    }
                }
            };
        if kw.name == "SHELL SECTION" || kw.name == "SHELL GENERAL SECTION" {
            zoffs_factor = match kw.value("OFFSET").map(|f| normalise(&f.text)) {
                None => 0.0,
                Some(o) if o == "MID" || o == "MIDDLE SURFACE" => 0.0,
                Some(o) if o == "SPOS" || o == "TOP SURFACE" => 0.5,
                Some(o) if o == "SNEG" || o == "BOTTOM SURFACE" => -0.5,
                Some(o) => match parse_real(&o) {
                    Some(v) => v,
                    None => {
                        let sp = kw.value("OFFSET").map_or(kw.span, |f| f.span);
                        self.err(
                            sp,
                            kw,
                            At::Param("OFFSET"),
                            format!("expected SPOS, SNEG, MID or a number, found {o:?}"),
                        );
                        return;
                    }
                },
            };
        }
        let mut prop = match mass {
            Some(m) => Property {
                id,
                card,
                mass: m,
                materials: Vec::new(),
                section,
                name,
                raw: Vec::new(),
                span: kw.span,
            },
            None => match Property::from_section(id, card, section, name, kw.span) {
                Ok(p) => p,
                Err(m) => {
                    self.err(kw.span, kw, At::Param("SECTION"), m);
                    return;
                }
            },
        };
        prop.materials.retain(|&m| m != 0);
        let thickness = match &prop.section {
            Section::Shell { t, .. } => *t,
            Section::Composite { plies, .. } => plies.iter().map(|p| p.t).sum(),
            _ => 0.0,
        };
        let wants_shell = matches!(card, "PSHELL" | "PCOMP");
        let wants_line = matches!(card, "PBAR" | "PBARL" | "PROD");
        for e in &members {
            let Some(&i) = element_slot.get(e) else {
                // mass elements in a section set are not Abaqus's business either
                continue;
            };
            let el = &self.model.elements[i];
            let fits = if wants_shell {
                el.kind.is_shell()
            } else if wants_line {
                el.kind.is_line()
            } else {
                el.kind.is_solid() || (card == "PSOLID" && el.kind == ElementKind::Rod)
            };
            if card == "PSOLID" && el.kind == ElementKind::Rod {
                continue;
            }
            if !fits {
                let (eid, kind, espan) = (el.id, el.kind, el.span);
                let mut d = Diagnostic::at(
                    kw.span,
                    format!(
                        "element {eid} ({kind:?}) in set {set_name} cannot take a *{}",
                        kw.name
                    ),
                )
                .with_card(format!("*{}", kw.name));
                d.notes.push((espan, "the element".into()));
                self.error(d);
                continue;
            }
            if el.pid != 0 {
                let (eid, espan) = (el.id, el.span);
                let first_name = self
                    .model
                    .properties
                    .iter()
                    .find(|p| p.id == el.pid)
                    .and_then(|p| p.name.clone())
                    .unwrap_or_default();
                let mut d = Diagnostic::at(
                    kw.span,
                    format!("element {eid} already has a section (set {first_name})"),
                )
                .with_card(format!("*{}", kw.name));
                d.notes.push((espan, "the element".into()));
                self.error(d);
                continue;
            }
            let el = &mut self.model.elements[i];
            el.pid = id;
            match &mut el.data {
                ElementData::Shell(sd) if zoffs_factor != 0.0 => {
                    sd.zoffs = Some(zoffs_factor * thickness)
                }
                ElementData::Line(ld) if !matches!(ld.orientation, Orientation::Grid(_)) => {
                    if let Some(v) = n1 {
                        let v = s
                            .scope
                            .placement
                            .map_or(v, |p| p.direction(v.into()).into());
                        ld.orientation = Orientation::Vector(v);
                    }
                }
                _ => {}
            }
        }
        self.model.properties.push(prop);
    }

    /// A library shape's dimensions from data line `d`, as a Nastran PBARL section.
    fn shape_section(
        &mut self,
        kw: &Keyword,
        d: &DataLine,
        shape: &str,
        mid: Id,
    ) -> Option<Section> {
        let Some(&(_, n)) = SHAPE_DIMS.iter().find(|(s, _)| *s == shape) else {
            let sp = kw.value("SECTION").map_or(kw.span, |f| f.span);
            self.err(
                sp,
                kw,
                At::Param("SECTION"),
                format!("section {shape} is not read (RECT, CIRC, PIPE, BOX, I and L are)"),
            );
            return None;
        };
        let mut dims = Vec::with_capacity(n);
        for k in 0..n {
            // RECT with one dimension is a square, as CalculiX reads it (pendel.inp)
            let v = if shape == "RECT" && k == 1 {
                self.real_or(kw, d, k, "DIMENSION", dims[0])?
            } else {
                self.real_required(kw, d, k, "DIMENSION")?
            };
            dims.push(v);
        }
        let (ty, dims) = beam_shape(shape, &dims).expect("every shape of SHAPE_DIMS has a mapping");
        Some(Section::BeamShape {
            mid,
            shape: ty.into(),
            dims,
            nsm: 0.0,
        })
    }

    fn direction(&mut self, kw: &Keyword, d: &DataLine) -> Option<[f64; 3]> {
        if d.fields.iter().all(|f| f.text.is_empty()) {
            return None;
        }
        let mut v = [0.0; 3];
        for (k, name) in ["N1X", "N1Y", "N1Z"].iter().enumerate() {
            v[k] = self.real_or(kw, d, k, name, 0.0)?;
        }
        Some(v)
    }

    /// `*MASS` and `*ROTARY INERTIA` values on mass elements, then the point masses.
    fn point_masses(&mut self, pending: &[Pending]) {
        let mut mass: HashMap<Id, f64> = HashMap::new();
        let mut rotary: HashMap<Id, [f64; 6]> = HashMap::new();
        let kinds: HashMap<Id, bool> = self
            .mass_elements
            .iter()
            .map(|&(id, _, rot, _)| (id, rot))
            .collect();
        for p in pending {
            let kw = &p.keyword;
            let is_rot = kw.name == "ROTARY INERTIA";
            if kw.name != "MASS" && !is_rot {
                continue;
            }
            let Some((members, set_name)) = self.elset_of(kw, &p.scope) else {
                continue;
            };
            let Some(d) = p.data.first() else {
                self.err(kw.span, kw, At::Item(1, "VALUE"), "no data line".into());
                continue;
            };
            if is_rot {
                let mut v = [0.0; 6];
                let mut ok = true;
                for (k, name) in ["I11", "I22", "I33", "I12", "I13", "I23"]
                    .iter()
                    .enumerate()
                {
                    match self.real_or(kw, d, k, name, 0.0) {
                        Some(x) => v[k] = x,
                        None => ok = false,
                    }
                }
                if !ok {
                    continue;
                }
                if kw.has("ORIENTATION") {
                    self.warn(format!(
                        "*ROTARY INERTIA of {set_name}: ORIENTATION is not read; the values are taken in the global axes"
                    ));
                }
                for e in members {
                    if kinds.get(&e) == Some(&true) {
                        rotary.insert(e, v);
                    } else {
                        self.err(
                            kw.span,
                            kw,
                            At::Param("ELSET"),
                            format!("element {e} of {set_name} is not a ROTARYI element"),
                        );
                        break;
                    }
                }
            } else {
                let Some(m) = self.real_required(kw, d, 0, "MASS") else {
                    continue;
                };
                for e in members {
                    if kinds.get(&e) == Some(&false) {
                        mass.insert(e, m);
                    } else {
                        self.err(
                            kw.span,
                            kw,
                            At::Param("ELSET"),
                            format!("element {e} of {set_name} is not a MASS element"),
                        );
                        break;
                    }
                }
            }
        }
        let mut on_node: HashMap<Id, usize> = HashMap::new();
        let elements = std::mem::take(&mut self.mass_elements);
        let mut unset = 0;
        for &(id, node, _, span) in elements.iter().filter(|e| !e.2) {
            let m = mass.get(&id).copied().unwrap_or_else(|| {
                unset += 1;
                0.0
            });
            on_node.entry(node).or_insert(self.model.point_masses.len());
            self.model.point_masses.push(PointMass {
                id,
                node,
                kind: PointMassKind::Conm2 {
                    cid: 0,
                    mass: m,
                    offset: [0.0; 3],
                    inertia: [0.0; 6],
                },
                span,
            });
        }
        for &(id, node, _, span) in elements.iter().filter(|e| e.2) {
            let Some(v) = rotary.get(&id).copied() else {
                unset += 1;
                continue;
            };
            // Abaqus gives the tensor's components (I12 = −∫x1x2 dm); CONM2's I21 is
            // +∫x1x2 dm
            let nastran = [v[0], -v[3], v[1], -v[4], -v[5], v[2]];
            match on_node.remove(&node) {
                Some(slot) => {
                    if let PointMassKind::Conm2 { inertia, .. } =
                        &mut self.model.point_masses[slot].kind
                    {
                        *inertia = nastran;
                    }
                }
                None => self.model.point_masses.push(PointMass {
                    id,
                    node,
                    kind: PointMassKind::Conm2 {
                        cid: 0,
                        mass: 0.0,
                        offset: [0.0; 3],
                        inertia: nastran,
                    },
                    span,
                }),
            }
        }
        if unset > 0 {
            self.warn(format!(
                "{unset} MASS/ROTARYI elements have no *MASS or *ROTARY INERTIA value: they carry nothing"
            ));
        }
    }

    fn nonstructural(&mut self, p: &Pending, element_slot: &HashMap<Id, usize>) {
        let kw = &p.keyword;
        let Some((mut members, set_name)) = self.elset_of(kw, &p.scope) else {
            return;
        };
        let Some(units) = self.required_param(kw, "UNITS").map(|f| normalise(&f.text)) else {
            return;
        };
        let Some(d) = p.data.first() else {
            self.err(kw.span, kw, At::Item(1, "VALUE"), "no data line".into());
            return;
        };
        let Some(v) = self.real_required(kw, d, 0, "VALUE") else {
            return;
        };
        let card = match units.as_str() {
            "TOTAL MASS" => "NSML1",
            "MASS PER UNIT AREA" | "MASS PER AREA" | "MASS PER UNIT LENGTH" | "MASS PER LENGTH" => {
                "NSM1"
            }
            "MASS PER VOLUME" | "MASS PER UNIT VOLUME" => {
                self.warn(format!(
                    "*NONSTRUCTURAL MASS of {set_name}: UNITS=MASS PER VOLUME is not read (no mass added)"
                ));
                self.model.count_unsupported(
                    "*NONSTRUCTURAL MASS UNITS=MASS PER VOLUME".into(),
                    1,
                    kw.span,
                );
                return;
            }
            other => {
                let sp = kw.value("UNITS").map_or(kw.span, |f| f.span);
                self.err(
                    sp,
                    kw,
                    At::Param("UNITS"),
                    format!("expected TOTAL MASS, MASS PER UNIT AREA or MASS PER LENGTH, found {other:?}"),
                );
                return;
            }
        };
        if card == "NSML1" {
            let distribution = kw
                .value("DISTRIBUTION")
                .map_or("MASS PROPORTIONAL".to_string(), |f| normalise(&f.text));
            let pids: std::collections::BTreeSet<Id> = members
                .iter()
                .filter_map(|e| element_slot.get(e).map(|&i| self.model.elements[i].pid))
                .collect();
            if distribution == "MASS PROPORTIONAL" && pids.len() > 1 {
                self.warn(format!(
                    "*NONSTRUCTURAL MASS of {set_name}: the total is spread in proportion to area or length (as NSML1), not to structural mass as Abaqus does; the total is the same"
                ));
            }
        }
        members.sort_unstable();
        members.dedup();
        let entries = ranges(&members).into_iter().map(|r| (Some(r), v)).collect();
        self.model.nsm.push(NsmCard {
            sid: 1,
            card,
            target: "ELEMENT".into(),
            entries,
            span: kw.span,
        });
        self.model.nsm_set = Some(1);
    }

    fn rigid(&mut self, p: &Pending) {
        let kw = &p.keyword;
        let add = |me: &mut Self, gn: Id, gm: Vec<Id>, cm: &str| {
            me.max_element += 1;
            let id = me.max_element;
            let mut nodes = vec![gn];
            nodes.extend(gm);
            me.model.rigid.push(RigidElement {
                id,
                card: "RBE2",
                raw: Vec::new(),
                nodes,
                components: Some(cm.into()),
                span: kw.span,
            });
        };
        if kw.name == "MPC" {
            for d in &p.data {
                let Some(ty) = d.fields.first().map(|f| f.text.to_ascii_uppercase()) else {
                    continue;
                };
                let cm = match ty.as_str() {
                    "BEAM" | "TIE" => "123456",
                    "PIN" | "LINK" => "123",
                    _ => {
                        self.model
                            .count_unsupported(format!("*MPC {ty}"), 1, kw.span);
                        continue;
                    }
                };
                let mut ids = Vec::new();
                for f in &d.fields[1..] {
                    if f.text.is_empty() {
                        continue;
                    }
                    match self.node_id(kw, "NODE", f, &p.scope) {
                        Some(n) => ids.push(n),
                        None => return,
                    }
                }
                if ids.len() < 2 {
                    self.err(
                        d.span,
                        kw,
                        At::Item(2, "NODE"),
                        format!("MPC {ty} needs two nodes"),
                    );
                    continue;
                }
                // the first node follows the last
                let gn = *ids.last().expect("two nodes");
                add(self, gn, ids[..ids.len() - 1].to_vec(), cm);
            }
            return;
        }
        let Some(rf) = self.required_param(kw, "REF NODE").cloned() else {
            return;
        };
        let Some(r) = self.node_id(kw, "REF NODE", &rf, &p.scope) else {
            return;
        };
        let mut any = false;
        // CalculiX writes the tied nodes as NSET=
        for (key, cm) in [
            ("TIE NSET", "123456"),
            ("NSET", "123456"),
            ("PIN NSET", "123"),
        ] {
            if let Some(f) = kw.value(key) {
                any = true;
                let (span, text) = (f.span, f.text.clone());
                match self.set_members(true, &p.scope, &text) {
                    Some(mut m) => {
                        m.sort_unstable();
                        m.dedup();
                        m.retain(|&n| n != r);
                        add(self, r, m, cm);
                    }
                    None => self.err(span, kw, At::Param(key), format!("no node set {text:?}")),
                }
            }
        }
        if kw.has("ELSET") {
            self.model
                .count_unsupported("*RIGID BODY ELSET".into(), 1, kw.span);
        } else if !any {
            self.err(
                kw.span,
                kw,
                At::Param("TIE NSET"),
                "needs TIE NSET, PIN NSET or ELSET".into(),
            );
        }
    }

    fn transform(&mut self, p: &Pending) {
        let kw = &p.keyword;
        let Some(nf) = self.required_param(kw, "NSET").cloned() else {
            return;
        };
        let Some(members) = self.set_members(true, &p.scope, &nf.text) else {
            self.err(
                nf.span,
                kw,
                At::Param("NSET"),
                format!("no node set {:?}", nf.text),
            );
            return;
        };
        let ty = kw
            .value("TYPE")
            .map_or("R".to_string(), |f| f.text.to_ascii_uppercase());
        let Some(d) = p.data.first() else {
            self.err(kw.span, kw, At::Item(1, "XA"), "no data line".into());
            return;
        };
        let mut v = [0.0; 6];
        for (k, x) in v.iter_mut().enumerate() {
            let Some(r) = self.real_required(kw, d, k, SYSTEM_ITEMS[k]) else {
                return;
            };
            *x = r;
        }
        let pl = |x: Vector3<f64>| p.scope.placement.map_or(x, |q| q.point(x));
        let a = Vector3::new(v[0], v[1], v[2]);
        let b = Vector3::new(v[3], v[4], v[5]);
        let (kind, pa, pb, pc) = match ty.as_str() {
            "R" => {
                // a on the local x axis, b in the local xy plane, both from the origin
                let Some((e1, _, e3)) = local_axes(Vector3::zeros(), a, b) else {
                    self.err(
                        d.span,
                        kw,
                        At::Item(4, "XB"),
                        "the points are collinear with the origin".into(),
                    );
                    return;
                };
                (CoordKind::Rectangular, pl(Vector3::zeros()), pl(e3), pl(e1))
            }
            "C" | "S" => {
                // two points on the axis (C) or the centre and a point on the pole (S)
                let Some(axis) = (b - a).try_normalize(1e-300) else {
                    self.err(
                        d.span,
                        kw,
                        At::Item(4, "XB"),
                        "the two points coincide".into(),
                    );
                    return;
                };
                let helper = if axis.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                };
                let perp = (helper - axis * axis.dot(&helper)).normalize();
                let kind = if ty == "C" {
                    CoordKind::Cylindrical
                } else {
                    CoordKind::Spherical
                };
                (kind, pl(a), pl(a + axis), pl(a + perp))
            }
            other => {
                let sp = kw.value("TYPE").map_or(kw.span, |f| f.span);
                self.err(
                    sp,
                    kw,
                    At::Param("TYPE"),
                    format!("expected R, C or S, found {other:?}"),
                );
                return;
            }
        };
        let cid = self.new_coord(kind, pa, pb, pc, kw.span);
        let set: std::collections::HashSet<Id> = members.into_iter().collect();
        for n in &mut self.model.nodes {
            if set.contains(&n.id) {
                n.cd = cid;
            }
        }
    }

    /// A point mass on a node that nothing else uses, rigidly tied to exactly one other
    /// node, is a CONM2 on that node with an offset (how seaload writes one).
    fn fold_offset_masses(&mut self) {
        let mut uses: HashMap<Id, usize> = HashMap::new();
        for e in &self.model.elements {
            for &n in e.nodes.iter() {
                *uses.entry(n).or_insert(0) += 1;
            }
        }
        for r in &self.model.rigid {
            for &n in &r.nodes {
                *uses.entry(n).or_insert(0) += 1;
            }
        }
        for s in self.model.sets.iter().filter(|s| s.nodes) {
            for &n in &s.ids {
                *uses.entry(n).or_insert(0) += 1;
            }
        }
        let mass_nodes: std::collections::HashSet<Id> =
            self.model.point_masses.iter().map(|p| p.node).collect();
        let mut removed_nodes = std::collections::HashSet::new();
        let mut removed_rigid = Vec::new();
        for (ri, r) in self.model.rigid.iter().enumerate() {
            let [gn, gm] = r.nodes[..] else {
                continue;
            };
            if r.components.as_deref() != Some("123456")
                || !mass_nodes.contains(&gn)
                || uses.get(&gn) != Some(&1)
                || removed_nodes.contains(&gn)
            {
                continue;
            }
            let (Some(pr), Some(pg)) = (self.model.position(gn), self.model.position(gm)) else {
                continue;
            };
            let offset = pr - pg;
            for pm in self.model.point_masses.iter_mut().filter(|p| p.node == gn) {
                if let PointMassKind::Conm2 { cid, offset: o, .. } = &mut pm.kind
                    && *cid == 0
                {
                    pm.node = gm;
                    *o = offset.into();
                }
            }
            removed_nodes.insert(gn);
            removed_rigid.push(ri);
        }
        if removed_nodes.is_empty() {
            return;
        }
        let mut k = 0;
        self.model.rigid.retain(|_| {
            let keep = !removed_rigid.contains(&k);
            k += 1;
            keep
        });
        self.model.nodes.retain(|n| !removed_nodes.contains(&n.id));
        self.model.build_indices();
    }

    /// Resolves what needs the whole deck, then scales, checks and resolves the model.
    pub(super) fn finish(mut self) -> Result<Model, ReadError> {
        if self.errors.is_empty() {
            let element_slot: HashMap<Id, usize> = self
                .model
                .elements
                .iter()
                .enumerate()
                .map(|(i, e)| (e.id, i))
                .collect();
            let sections = std::mem::take(&mut self.sections);
            for s in &sections {
                self.section(s, &element_slot);
            }
            let pending = std::mem::take(&mut self.pending);
            self.point_masses(&pending);
            for p in &pending {
                match p.keyword.name.as_str() {
                    "NONSTRUCTURAL MASS" => self.nonstructural(p, &element_slot),
                    "RIGID BODY" | "MPC" => self.rigid(p),
                    "TRANSFORM" => self.transform(p),
                    _ => {}
                }
            }
            // elements without a section carry no mass
            let bare = self.model.elements.iter().filter(|e| e.pid == 0).count();
            if bare > 0 {
                let pid = self.model.properties.len() as Id + 1;
                self.model.foreign.insert(pid, "no section".into());
                for e in self.model.elements.iter_mut().filter(|e| e.pid == 0) {
                    e.pid = pid;
                }
                self.warn(format!(
                    "{bare} elements have no section: they carry no mass (written with property {pid})"
                ));
            }
            // named sets
            for (nodes, key) in std::mem::take(&mut self.set_order) {
                let map = if nodes {
                    &mut self.nsets
                } else {
                    &mut self.elsets
                };
                let mut ids = map.remove(&key).unwrap_or_default();
                ids.sort_unstable();
                ids.dedup();
                let name = self.set_names.remove(&(nodes, key.clone())).unwrap_or(key);
                self.model.sets.push(NamedSet {
                    name: name.into(),
                    nodes,
                    ids,
                });
            }
        }
        if self.errors.is_empty() {
            self.model.scale_to_si();
            let mut problems = self.model.check_references();
            problems.extend(self.model.resolve_geometry());
            if self.opts.partial {
                if !problems.is_empty() {
                    let first: Vec<String> = problems
                        .iter()
                        .take(3)
                        .map(|p| p.render(&self.model.sources))
                        .collect();
                    self.model.warnings.push(format!(
                        "{} references to definitions outside this fragment, the first: {}",
                        problems.len(),
                        first.join("; ")
                    ));
                }
                problems.clear();
            }
            for p in problems {
                self.error(p);
            }
            if self.errors.is_empty() {
                self.fold_offset_masses();
            }
        }
        if !self.errors.is_empty() {
            return Err(ReadError {
                sources: self.model.sources,
                diagnostics: self.errors,
                more: self.more,
            });
        }
        Ok(self.model)
    }
}
