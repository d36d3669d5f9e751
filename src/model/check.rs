//! Resolution of coordinate systems and node positions, and reference checks: what a
//! reader runs once every card is in.

use std::collections::HashMap;

use nalgebra::Point3;

use super::{CoordDef, Frame, Id, LoadCard, Model, PointMassKind, PropertyMass};
use crate::source::{Diagnostic, Span};

impl Model {
    /// Resolves every coordinate system and node position into the basic frame
    /// (CORD2 chains through their reference systems, CORD1 through their grids, whose
    /// positions may themselves need systems). Problems: missing references, cycles,
    /// degenerate definitions.
    pub fn resolve_geometry(&mut self) -> Vec<Diagnostic> {
        let mut problems = Vec::new();
        let mut done_coord: HashMap<Id, usize> = HashMap::new();
        if self
            .node_slot(self.nodes.first().map_or(0, |n| n.id))
            .is_none()
            && !self.nodes.is_empty()
        {
            // indices not built yet (duplicates are check_references' business)
            self.build_indices();
        }
        let mut node_done = vec![false; self.nodes.len()];
        // nodes in basic first
        for (i, n) in self.nodes.iter_mut().enumerate() {
            if n.cp == 0 {
                n.position_model = Point3::new(n.x_input[0], n.x_input[1], n.x_input[2]);
                node_done[i] = true;
            }
        }
        let mut pending_coords: Vec<usize> = (0..self.coords.len()).collect();
        let mut pending_nodes: Vec<usize> =
            (0..self.nodes.len()).filter(|&i| !node_done[i]).collect();
        loop {
            let mut progress = false;
            let mut still = Vec::new();
            for &ci in &pending_coords {
                let c = &self.coords[ci];
                let points = match &c.def {
                    CoordDef::Points { rid, a, b, c: cc } => {
                        if *rid == 0 {
                            Some([*a, *b, *cc].map(|p| Point3::new(p[0], p[1], p[2])))
                        } else if let Some(&ri) = done_coord.get(rid) {
                            let r = &self.coords[ri];
                            Some([*a, *b, *cc].map(|p| r.point_to_model(p)))
                        } else if self.coord_slot(*rid).is_none() {
                            problems.push(
                                Diagnostic::at(c.span, format!("coordinate system {} refers to system {rid} (RID), which does not exist", c.id))
                                    .with_card(format!("CORD2{}", c.kind.letter())),
                            );
                            continue;
                        } else {
                            None
                        }
                    }
                    CoordDef::Grids { g } => {
                        let mut pts = [Point3::origin(); 3];
                        let mut ready = true;
                        let mut missing = None;
                        for (k, gid) in g.iter().enumerate() {
                            match self.node_slot(*gid) {
                                Some(ni) if node_done[ni] => pts[k] = self.nodes[ni].position_model,
                                Some(_) => ready = false,
                                None => missing = Some(*gid),
                            }
                        }
                        if let Some(gid) = missing {
                            problems.push(
                                Diagnostic::at(c.span, format!("coordinate system {} is defined by grid {gid}, which does not exist", c.id))
                                    .with_card(format!("CORD1{}", c.kind.letter())),
                            );
                            continue;
                        }
                        ready.then_some(pts)
                    }
                };
                match points {
                    Some([a, b, cc]) => {
                        match Frame::from_points(a, b, cc) {
                            Some(f) => self.coords[ci].frame = f,
                            None => problems.push(
                                Diagnostic::at(c.span, format!("coordinate system {}: its three points are collinear or coincide", c.id))
                                    .with_card(match c.def {
                                        CoordDef::Points { .. } => format!("CORD2{}", c.kind.letter()),
                                        CoordDef::Grids { .. } => format!("CORD1{}", c.kind.letter()),
                                    }),
                            ),
                        }
                        done_coord.insert(self.coords[ci].id, ci);
                        progress = true;
                    }
                    None => still.push(ci),
                }
            }
            pending_coords = still;
            let mut still = Vec::new();
            for &ni in &pending_nodes {
                let cp = self.nodes[ni].cp;
                if let Some(&ci) = done_coord.get(&cp) {
                    let p = self.coords[ci].point_to_model(self.nodes[ni].x_input);
                    self.nodes[ni].position_model = p;
                    node_done[ni] = true;
                    progress = true;
                } else if self.coord_slot(cp).is_none() {
                    let n = &self.nodes[ni];
                    problems.push(
                        Diagnostic::at(n.span, format!("grid {} is given in coordinate system {cp} (CP), which does not exist", n.id))
                            .with_card("GRID"),
                    );
                    node_done[ni] = true;
                } else {
                    still.push(ni);
                }
            }
            pending_nodes = still;
            if !progress {
                break;
            }
        }
        for &ci in &pending_coords {
            let c = &self.coords[ci];
            let mut d = Diagnostic::at(
                c.span,
                format!("coordinate system {} cannot be resolved: its definition refers back to itself through other systems or grids", c.id),
            )
            .with_card(match c.def {
                CoordDef::Points { .. } => format!("CORD2{}", c.kind.letter()),
                CoordDef::Grids { .. } => format!("CORD1{}", c.kind.letter()),
            });
            for &other in pending_coords.iter().filter(|&&o| o != ci).take(5) {
                d.notes.push((
                    self.coords[other].span,
                    format!("system {} is part of the cycle", self.coords[other].id),
                ));
            }
            problems.push(d);
        }
        problems
    }

    /// Duplicate ids and references to missing grids, properties, materials and
    /// coordinate systems: one diagnostic per offending card.
    pub fn check_references(&mut self) -> Vec<Diagnostic> {
        let mut problems = Vec::new();
        for (kind, id, at) in self.build_indices() {
            let span_of = |i: usize| -> Span {
                match kind {
                    "GRID" => self.nodes[i].span,
                    "element" => self.elements[i].span,
                    "property" => self.properties[i].span,
                    "material" => self.materials[i].span,
                    _ => self.coords[i].span,
                }
            };
            let first = span_of(at[0]);
            for &i in &at[1..] {
                let mut d = Diagnostic::at(span_of(i), format!("duplicate {kind} id {id}"));
                d.notes.push((first, "first defined here".into()));
                problems.push(d);
            }
        }
        let mut seen_masses: HashMap<Id, Span> = HashMap::new();
        for pm in &self.point_masses {
            if let Some(&first) = seen_masses.get(&pm.id) {
                let mut d = Diagnostic::at(pm.span, format!("duplicate element id {}", pm.id));
                d.notes.push((first, "first defined here".into()));
                problems.push(d);
            } else if let Some(e) = self.element(pm.id) {
                let mut d = Diagnostic::at(
                    pm.span,
                    format!(
                        "duplicate element id {} (a mass element and a {})",
                        pm.id,
                        e.card.name()
                    ),
                );
                d.notes.push((e.span, "first defined here".into()));
                problems.push(d);
            } else {
                seen_masses.insert(pm.id, pm.span);
            }
        }
        for n in &self.nodes {
            if n.cd != 0 && self.coord(n.cd).is_none() {
                problems.push(
                    Diagnostic::at(
                        n.span,
                        format!(
                            "grid {}: displacement system {} (CD) does not exist",
                            n.id, n.cd
                        ),
                    )
                    .with_card("GRID"),
                );
            }
        }
        let mut foreign_refs: Vec<(&str, Id, Id)> = Vec::new();
        for e in &self.elements {
            let name = e.card.name();
            for (k, &g) in e.nodes.iter().enumerate() {
                if g != 0 && self.node(g).is_none() {
                    problems.push(
                        Diagnostic::at(
                            e.span,
                            format!(
                                "element {} names grid {g} (G{}), which does not exist",
                                e.id,
                                k + 1
                            ),
                        )
                        .with_card(name),
                    );
                }
            }
            if let super::ElementData::Line(d) = &e.data
                && let super::Orientation::Grid(g) = d.orientation
                && self.node(g).is_none()
            {
                problems.push(
                    Diagnostic::at(
                        e.span,
                        format!(
                            "element {} names orientation grid {g} (G0), which does not exist",
                            e.id
                        ),
                    )
                    .with_card(name),
                );
            }
            if let super::ElementData::Conrod(c) = &e.data {
                if self.material(c.mid).is_none() {
                    problems.push(
                        Diagnostic::at(
                            e.span,
                            format!(
                                "element {} names material {}, which does not exist",
                                e.id, c.mid
                            ),
                        )
                        .with_card(name),
                    );
                }
                continue;
            }
            match self.property(e.pid) {
                None if self.foreign.contains_key(&e.pid) => {
                    foreign_refs.push((e.card.name(), e.id, e.pid))
                }
                None => problems.push(
                    Diagnostic::at(
                        e.span,
                        format!(
                            "element {} names property {}, which does not exist",
                            e.id, e.pid
                        ),
                    )
                    .with_card(name),
                ),
                Some(p) => {
                    let fits = match &p.mass {
                        PropertyMass::Area { .. } => e.kind.is_shell(),
                        PropertyMass::Line { .. } => e.kind.is_line(),
                        PropertyMass::Solid { .. } => e.kind.is_solid(),
                        PropertyMass::None => true,
                    };
                    let shear_ok = (e.kind == super::ElementKind::Shear) == (p.card == "PSHEAR")
                        || !e.kind.is_shell();
                    let rod_ok = !(e.kind == super::ElementKind::Rod && p.card != "PROD");
                    // a CBEND needs a PBEND, and a PBEND serves only CBENDs
                    let bend_ok = (e.card == super::ElementCard::CBEND) == (p.card == "PBEND")
                        || !e.kind.is_line();
                    if !fits || !shear_ok || !rod_ok || !bend_ok {
                        let mut d = Diagnostic::at(
                            e.span,
                            format!(
                                "element {} names property {}, a {}, which does not fit a {name}",
                                e.id, p.id, p.card
                            ),
                        )
                        .with_card(name);
                        d.notes.push((p.span, "the property".into()));
                        problems.push(d);
                    }
                }
            }
        }
        if !foreign_refs.is_empty() {
            let list: Vec<String> = foreign_refs
                .iter()
                .take(5)
                .map(|(c, e, p)| format!("{c} {e} → {} {p}", self.foreign[p]))
                .collect();
            self.warnings.push(format!(
                "{} elements name properties seaload does not read and carry no mass ({}{})",
                foreign_refs.len(),
                list.join(", "),
                if foreign_refs.len() > 5 { ", ..." } else { "" }
            ));
        }
        for p in &self.properties {
            for &mid in &p.materials {
                if self.material(mid).is_none() && self.foreign.contains_key(&mid) {
                    self.warnings.push(format!("{} {} names material {mid}, a {} that seaload does not read: its density is taken as 0", p.card, p.id, self.foreign[&mid]));
                } else if self.material(mid).is_none() {
                    problems.push(
                        Diagnostic::at(
                            p.span,
                            format!(
                                "property {} names material {mid}, which does not exist",
                                p.id
                            ),
                        )
                        .with_card(p.card),
                    );
                }
            }
        }
        for pm in &self.point_masses {
            let card = match pm.kind {
                PointMassKind::Conm2 { .. } => "CONM2",
                PointMassKind::Conm1 { .. } => "CONM1",
                PointMassKind::Cmass2 { .. } => "CMASS2",
            };
            let mut grids = vec![pm.node];
            if let PointMassKind::Cmass2 { g2, .. } = pm.kind {
                grids.push(g2);
            }
            for g in grids {
                if g != 0
                    && self.node(g).is_none()
                    && !self.scalar_points.iter().any(|r| r.contains(g))
                {
                    problems.push(
                        Diagnostic::at(
                            pm.span,
                            format!(
                                "mass element {} is on grid {g}, which does not exist",
                                pm.id
                            ),
                        )
                        .with_card(card),
                    );
                }
            }
            let cid = match pm.kind {
                PointMassKind::Conm2 { cid, .. } if cid > 0 => cid as Id,
                PointMassKind::Conm1 { cid, .. } => cid,
                _ => 0,
            };
            if cid != 0 && self.coord(cid).is_none() {
                problems.push(Diagnostic::at(pm.span, format!("mass element {} is given in coordinate system {cid}, which does not exist", pm.id)).with_card(card));
            }
        }
        let mut missing_load_grids = Vec::new();
        for ld in &self.loads {
            let (card, grids): (&str, Vec<Id>) = match ld {
                LoadCard::Spc { entries, .. } => ("SPC", entries.iter().map(|e| e.0).collect()),
                // a THRU range need not name existing grids (Nastran's rule)
                LoadCard::Spc1 { grids, .. } => (
                    "SPC1",
                    grids
                        .iter()
                        .filter(|r| r.is_single())
                        .map(|r| r.first)
                        .collect(),
                ),
                LoadCard::Force { moment, g, .. } => {
                    (if *moment { "MOMENT" } else { "FORCE" }, vec![*g])
                }
                _ => continue,
            };
            for g in grids {
                if self.node(g).is_none() {
                    missing_load_grids.push((card, g));
                }
            }
        }
        for r in &self.rigid {
            for &g in &r.nodes {
                if self.node(g).is_none() {
                    problems.push(
                        Diagnostic::at(
                            r.span,
                            format!(
                                "rigid element {} names grid {g}, which does not exist",
                                r.id
                            ),
                        )
                        .with_card(r.card),
                    );
                }
            }
        }
        if !missing_load_grids.is_empty() {
            // loads and constraints carry no span of their own: one summary warning
            let list: Vec<String> = missing_load_grids
                .iter()
                .take(10)
                .map(|(c, g)| format!("{c} on grid {g}"))
                .collect();
            self.warnings.push(format!(
                "{} constraint/load entries name grids that do not exist ({}{})",
                missing_load_grids.len(),
                list.join(", "),
                if missing_load_grids.len() > 10 {
                    ", ..."
                } else {
                    ""
                }
            ));
        }
        problems
    }
}
