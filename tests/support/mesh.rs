//! Model and mesh edits shared by the tests.

use seaload::model::Model;

/// `model` with every CQUAD4 split along its 1–3 diagonal into two CTRIA3 (new ids above
/// the largest element id): flat elements, whatever the warp of the quads.
pub fn triangulated(model: &Model) -> Model {
    use seaload::model::{ElementCard, ElementKind, NodeIds};
    let mut out = model.clone();
    let mut next = model.elements.iter().map(|e| e.id).max().unwrap_or(0);
    let mut elements = Vec::with_capacity(model.elements.len() * 2);
    for e in &model.elements {
        if e.kind != ElementKind::Quad4 {
            elements.push(e.clone());
            continue;
        }
        let n = &e.nodes;
        for (id, corners) in [(e.id, [n[0], n[1], n[2]]), (0, [n[0], n[2], n[3]])] {
            let mut t = e.clone();
            t.id = if id == 0 {
                next += 1;
                next
            } else {
                id
            };
            t.kind = ElementKind::Tria3;
            t.card = ElementCard::CTRIA3;
            t.nodes = NodeIds::from_slice(&corners);
            elements.push(t);
        }
    }
    out.elements = elements;
    out.build_indices();
    out
}

/// The hull panels of a hydro mesh as seaload's BEM solves them: each warped
/// quadrilateral flattened as `BemMesh::from_hydro_mesh` does, so that another code
/// reading the file (Capytaine, for the oracle meshes) solves the same planar panels.
pub fn flat_hull(m: &seaload::hydromesh::HydroMesh) -> seaload::hydromesh::HydroMesh {
    use seaload::bem::mesh::{BemMesh, Symmetry as BemSymmetry};
    let bem = BemMesh::from_hydro_mesh(m, false, true, &nalgebra::Point3::origin()).unwrap();
    let mut out = seaload::hydromesh::HydroMesh {
        vertices_earth: Vec::new(),
        panels: Vec::new(),
        lid_panels: Vec::new(),
        dry_panels: Vec::new(),
        symmetric_y: bem.symmetry == BemSymmetry::PortStarboard,
    };
    assert_eq!(out.symmetric_y, m.symmetric_y);
    for p in &bem.hull {
        let v = &p.vertices()[..p.vertex_count()];
        let first = out.vertices_earth.len() as u32;
        out.vertices_earth.extend_from_slice(v);
        let id = |k: usize| first + k.min(v.len() - 1) as u32;
        out.panels.push([id(0), id(1), id(2), id(3)]);
    }
    out
}

/// The closed hull surface of a fixture (its outer shell and weather deck), triangulated:
/// what the mesher cuts into sections.
pub fn fixture_surface(f: &seaload::fixture::Fixture) -> seaload::hydrostatics::TriSurface {
    let pids: Vec<u32> = f
        .design
        .outer_shell_pids
        .iter()
        .chain(&f.design.weather_deck_pids)
        .copied()
        .collect();
    let surface = seaload::hydrostatics::Surface::from_shell_pids(&f.model, &pids).unwrap();
    seaload::hydrostatics::TriSurface::new(&surface).unwrap()
}
