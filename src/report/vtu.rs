//! ASCII VTK XML unstructured grids (`.vtu`) for ParaView, written by hand (no
//! dependency): [`write_hull_vtu`] writes a [`Hull`], [`write_mesh_vtu`] a
//! [`HydroMesh`], [`write_projection_vtu`] the transfer's wetted Gauss points. The layouts, field by field, are in `formats/vtu.md` and
//! `formats/mesh.md`.

use std::collections::HashMap;
use std::io::{self, Write};

use crate::hull::Hull;
use crate::hydromesh::HydroMesh;
use crate::model::{ElementKind, Id};
use crate::transfer::points::WetPoint;

/// VTK cell type numbers.
const VTK_TRIANGLE: u8 = 5;
const VTK_QUAD: u8 = 9;
const VTK_QUADRATIC_TRIANGLE: u8 = 22;
const VTK_QUADRATIC_QUAD: u8 = 23;

/// The VTK cell type of a hull face with `nodes` nodes.
fn cell_type(kind: ElementKind, nodes: usize) -> u8 {
    match (kind.corners(), nodes) {
        (3, 6) => VTK_QUADRATIC_TRIANGLE,
        (3, _) => VTK_TRIANGLE,
        (_, 8) => VTK_QUADRATIC_QUAD,
        _ => VTK_QUAD,
    }
}

/// Writes the hull's faces as an UnstructuredGrid: one point per node used (model frame,
/// m), one cell per face with its nodes in outward order (so that ParaView's own normals
/// point out of the ship; quadratic cells for complete CQUAD8/CTRIA6, linear cells when a
/// mid-side node is omitted), point data `node_id`, cell data `element_id`, `pid`,
/// `flipped` (1 when the outward normal is opposite to the element's own), `area` (m²) and
/// `normal` (the area-weighted mean outward unit normal).
pub fn write_hull_vtu(hull: &Hull, out: &mut impl Write) -> io::Result<()> {
    write_hull_vtu_in(hull, None, out)
}

/// [`write_hull_vtu`] with the points and normals in the earth frame of the floating
/// position `position` (z = 0 on the calm water): the frame of the hydro mesh and of the
/// transfer's projection (`transfer-projection.vtu`), so that the three overlay in
/// ParaView.
pub fn write_hull_vtu_earth(
    hull: &Hull,
    position: &crate::hydrostatics::FloatingPosition,
    out: &mut impl Write,
) -> io::Result<()> {
    write_hull_vtu_in(hull, Some(position), out)
}

fn write_hull_vtu_in(
    hull: &Hull,
    position: Option<&crate::hydrostatics::FloatingPosition>,
    out: &mut impl Write,
) -> io::Result<()> {
    // points in order of first use
    let mut slot: HashMap<Id, usize> = HashMap::new();
    let mut points = Vec::new();
    let mut ids: Vec<Id> = Vec::new();
    let mut connectivity: Vec<usize> = Vec::new();
    let mut offsets = Vec::with_capacity(hull.faces.len());
    let mut types = Vec::with_capacity(hull.faces.len());
    for f in &hull.faces {
        let order = Hull::outward_node_order(f);
        let quadratic = f.nodes.len() == 2 * f.corners();
        let used = if quadratic {
            &order[..]
        } else {
            &order[..f.corners()]
        };
        for &i in used {
            let s = *slot.entry(f.nodes[i]).or_insert_with(|| {
                points.push(f.points_model[i]);
                ids.push(f.nodes[i]);
                points.len() - 1
            });
            connectivity.push(s);
        }
        offsets.push(connectivity.len());
        types.push(cell_type(f.kind, used.len()));
    }
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )?;
    writeln!(out, "  <UnstructuredGrid>")?;
    writeln!(
        out,
        r#"    <Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
        points.len(),
        hull.faces.len()
    )?;
    writeln!(out, r#"      <PointData Scalars="node_id">"#)?;
    array(out, "Int64", "node_id", 1, ids.iter())?;
    writeln!(out, "      </PointData>")?;
    writeln!(
        out,
        r#"      <CellData Scalars="element_id" Normals="normal">"#
    )?;
    array(
        out,
        "Int64",
        "element_id",
        1,
        hull.faces.iter().map(|f| f.element),
    )?;
    array(out, "Int64", "pid", 1, hull.faces.iter().map(|f| f.pid))?;
    array(
        out,
        "UInt8",
        "flipped",
        1,
        hull.faces.iter().map(|f| u8::from(f.flipped)),
    )?;
    array(
        out,
        "Float64",
        "area",
        1,
        hull.faces.iter().map(|f| f.area_m2()),
    )?;
    let normals: Vec<f64> = hull
        .faces
        .iter()
        .flat_map(|f| {
            let n = f.mean_normal_model();
            let n = position.map_or(n, |p| p.rotation() * n);
            [n.x, n.y, n.z]
        })
        .collect();
    array(out, "Float64", "normal", 3, normals.iter())?;
    writeln!(out, "      </CellData>")?;
    writeln!(out, "      <Points>")?;
    let xyz: Vec<f64> = points
        .iter()
        .map(|p| position.map_or(*p, |pose| pose.to_earth(p)))
        .flat_map(|p| [p.x, p.y, p.z])
        .collect();
    array(out, "Float64", "position", 3, xyz.iter())?;
    writeln!(out, "      </Points>")?;
    writeln!(out, "      <Cells>")?;
    array(out, "Int64", "connectivity", 1, connectivity.iter())?;
    array(out, "Int64", "offsets", 1, offsets.iter())?;
    array(out, "UInt8", "types", 1, types.iter())?;
    writeln!(out, "      </Cells>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </UnstructuredGrid>")?;
    writeln!(out, "</VTKFile>")
}

/// Writes a hydro mesh as an UnstructuredGrid, always as the whole body (a half mesh is
/// mirrored about y = 0): points in the earth frame (m), one cell per panel (VTK_QUAD, or
/// VTK_TRIANGLE for a triangle) with its corners in the mesh's outward order, hull panels
/// first, then the panels above the waterline, then lid panels; cell data `lid` (1 on the
/// lid), `mirrored` (1 on the mirrored half), `dry` (1 above the waterline), `area` (m²)
/// and `normal` (unit, right-hand: out of the body on the hull, down on the lid).
pub fn write_mesh_vtu(mesh: &HydroMesh, out: &mut impl Write) -> io::Result<()> {
    let full = mesh.full();
    // full(): own panels, then the mirrored half's, in each list
    let own = |list: &[[u32; 4]], full_list: &[[u32; 4]]| list.len() < full_list.len();
    let mirrored_from = |n: usize, mirrored: bool| move |i: usize| u8::from(mirrored && i >= n);
    // (panel, lid, mirrored, dry)
    let mut cells: Vec<(&[u32; 4], u8, u8, u8)> = Vec::new();
    for (list, full_list, lid, dry) in [
        (&mesh.panels, &full.panels, 0u8, 0u8),
        (&mesh.dry_panels, &full.dry_panels, 0, 1),
        (&mesh.lid_panels, &full.lid_panels, 1, 0),
    ] {
        let m = mirrored_from(list.len(), own(list, full_list));
        cells.extend(
            full_list
                .iter()
                .enumerate()
                .map(|(i, p)| (p, lid, m(i), dry)),
        );
    }
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(cells.len());
    let mut types = Vec::with_capacity(cells.len());
    for (p, ..) in &cells {
        let k = if HydroMesh::is_triangle(p) { 3 } else { 4 };
        connectivity.extend(p[..k].iter().copied());
        offsets.push(connectivity.len());
        types.push(if k == 3 { VTK_TRIANGLE } else { VTK_QUAD });
    }
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )?;
    writeln!(out, "  <UnstructuredGrid>")?;
    writeln!(
        out,
        r#"    <Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
        full.vertices_earth.len(),
        cells.len()
    )?;
    writeln!(out, r#"      <CellData Scalars="lid" Normals="normal">"#)?;
    array(out, "UInt8", "lid", 1, cells.iter().map(|c| c.1))?;
    array(out, "UInt8", "mirrored", 1, cells.iter().map(|c| c.2))?;
    array(out, "UInt8", "dry", 1, cells.iter().map(|c| c.3))?;
    array(
        out,
        "Float64",
        "area",
        1,
        cells.iter().map(|c| full.area_vector(c.0).norm()),
    )?;
    let normals: Vec<f64> = cells
        .iter()
        .flat_map(|c| {
            let a = full.area_vector(c.0);
            let n = if a.norm() > 0.0 { a.normalize() } else { a };
            [n.x, n.y, n.z]
        })
        .collect();
    array(out, "Float64", "normal", 3, normals.iter())?;
    writeln!(out, "      </CellData>")?;
    writeln!(out, "      <Points>")?;
    let xyz: Vec<f64> = full
        .vertices_earth
        .iter()
        .flat_map(|p| [p.x, p.y, p.z])
        .collect();
    array(out, "Float64", "position", 3, xyz.iter())?;
    writeln!(out, "      </Points>")?;
    writeln!(out, "      <Cells>")?;
    array(out, "Int64", "connectivity", 1, connectivity.iter())?;
    array(out, "Int64", "offsets", 1, offsets.iter())?;
    array(out, "UInt8", "types", 1, types.iter())?;
    writeln!(out, "      </Cells>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </UnstructuredGrid>")?;
    writeln!(out, "</VTKFile>")
}

/// One ASCII DataArray, `components` values per tuple, one tuple per line.
fn array<T: std::fmt::Display>(
    out: &mut impl Write,
    ty: &str,
    name: &str,
    components: usize,
    values: impl Iterator<Item = T>,
) -> io::Result<()> {
    let nc = if components > 1 {
        format!(r#" NumberOfComponents="{components}""#)
    } else {
        String::new()
    };
    writeln!(
        out,
        r#"        <DataArray type="{ty}" Name="{name}"{nc} format="ascii">"#
    )?;
    let mut line = String::new();
    for (i, v) in values.enumerate() {
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&v.to_string());
        if (i + 1) % components.max(if components == 1 { 12 } else { components }) == 0 {
            writeln!(out, "          {line}")?;
            line.clear();
        }
    }
    if !line.is_empty() {
        writeln!(out, "          {line}")?;
    }
    writeln!(out, "        </DataArray>")
}

/// Writes the wetted Gauss points as a VTK UnstructuredGrid of vertex cells (earth frame,
/// m, at the Gauss points), with point data `moved` (the translation to the evaluation
/// point, m, a vector: show it with ParaView's Glyph filter), `distance` (its length, m),
/// `normal` (the FEM outward normal) and `face` (the index of the face in the hull).
pub fn write_projection_vtu(points: &[WetPoint], out: &mut impl Write) -> io::Result<()> {
    let n = points.len();
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">"#
    )?;
    writeln!(out, "<UnstructuredGrid>")?;
    writeln!(out, r#"<Piece NumberOfPoints="{n}" NumberOfCells="{n}">"#)?;
    writeln!(out, "<Points>")?;
    writeln!(
        out,
        r#"<DataArray type="Float64" NumberOfComponents="3" format="ascii">"#
    )?;
    for p in points {
        let x = p.position_earth;
        writeln!(out, "{:e} {:e} {:e}", x.x, x.y, x.z)?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(out, "</Points>")?;
    writeln!(out, "<Cells>")?;
    writeln!(
        out,
        r#"<DataArray type="Int64" Name="connectivity" format="ascii">"#
    )?;
    for k in 0..n {
        writeln!(out, "{k}")?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(
        out,
        r#"<DataArray type="Int64" Name="offsets" format="ascii">"#
    )?;
    for k in 0..n {
        writeln!(out, "{}", k + 1)?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(
        out,
        r#"<DataArray type="UInt8" Name="types" format="ascii">"#
    )?;
    for _ in 0..n {
        writeln!(out, "1")?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(out, "</Cells>")?;
    writeln!(out, r#"<PointData Vectors="moved">"#)?;
    writeln!(
        out,
        r#"<DataArray type="Float64" Name="moved" NumberOfComponents="3" format="ascii">"#
    )?;
    for p in points {
        let v = p.moved_earth();
        writeln!(out, "{:e} {:e} {:e}", v.x, v.y, v.z)?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(
        out,
        r#"<DataArray type="Float64" Name="distance" format="ascii">"#
    )?;
    for p in points {
        writeln!(out, "{:e}", p.moved_earth().norm())?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(
        out,
        r#"<DataArray type="Float64" Name="normal" NumberOfComponents="3" format="ascii">"#
    )?;
    for p in points {
        let v = p.normal_earth;
        writeln!(out, "{:e} {:e} {:e}", v.x, v.y, v.z)?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(
        out,
        r#"<DataArray type="Int64" Name="face" format="ascii">"#
    )?;
    for p in points {
        writeln!(out, "{}", p.face)?;
    }
    writeln!(out, "</DataArray>")?;
    writeln!(out, "</PointData>")?;
    writeln!(out, "</Piece>")?;
    writeln!(out, "</UnstructuredGrid>")?;
    writeln!(out, "</VTKFile>")?;
    Ok(())
}
