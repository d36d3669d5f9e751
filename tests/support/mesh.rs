//! Model edits shared by the solver tests.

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
