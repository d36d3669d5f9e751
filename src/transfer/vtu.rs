//! The projection of the Gauss points out of the hydro mesh, for ParaView.

use std::io::{self, Write};

use crate::transfer::points::WetPoint;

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
