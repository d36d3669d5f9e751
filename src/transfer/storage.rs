//! The binary file of the nodal force coefficients (`formats/transfer.md`, field by
//! field): a short JSON header (frequencies, headings, reference point, counts), then the
//! arrays of [`NodalCoefficients`] as little-endian numbers in f32 (default: half the
//! size, about 7 significant digits, enough for loads) or f64 (bit-exact round trip).
//!
//! Size, `N` nodes, `nw` frequencies, `nb` headings, `P` = 4 (f32) or 8 (f64) bytes:
//! `28 + H + 28·N + P·N·(18·(1 + 2·nw) + 12·nw·nb)` bytes (`H` the header's length):
//! 20,000 nodes × 40 frequencies × 8 headings is 424 MB in f32.

use std::io::{self, Read, Write};

use serde::{Deserialize, Serialize};

use crate::bem::kernel::C64;
use crate::transfer::NodalCoefficients;

/// The file's first eight bytes.
pub const MAGIC: &[u8; 8] = b"SLTRANSF";
/// The newest format version this code writes: 3, the coefficients at forward speed with
/// their split by powers of U ([`crate::transfer::NodalSpeedTerms`]). Coefficients at
/// zero speed are written as version 2, byte for byte as before. It reads versions 1
/// to 3 (version 1's header has neither the wavenumbers nor the phase reference: read as
/// empty and zero, i.e. the excitation interpolated without a phase reference).
pub const VERSION: u32 = 3;

/// The version of the file [`write()`] makes of `c`: 3 at speed, 2 otherwise.
pub fn version_of(c: &NodalCoefficients) -> u32 {
    if c.speed.is_some() { 3 } else { 2 }
}

/// Precision of the stored coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Precision {
    /// IEEE single (4 bytes a number).
    F32,
    /// IEEE double (8 bytes a number).
    F64,
}

impl Precision {
    /// Bytes of one number.
    pub fn bytes(self) -> u64 {
        match self {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

/// The JSON header (formats/transfer.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// `"seaload transfer coefficients"`.
    pub kind: String,
    /// Number of nodes `N`.
    pub nodes: usize,
    /// Frequencies (rad/s).
    pub omega_rad_s: Vec<f64>,
    /// Headings (deg).
    pub heading_deg: Vec<f64>,
    /// Rotation centre (m, model frame).
    pub reference_model: [f64; 3],
    /// Wavenumbers (rad/m) of the frequencies (version 2).
    #[serde(default)]
    pub wavenumber_rad_m: Vec<f64>,
    /// The excitation's phase reference point (m, earth frame, horizontal; version 2).
    #[serde(default)]
    pub phase_reference_earth_m: [f64; 2],
    /// Precision of the coefficient arrays.
    pub precision: Precision,
    /// Frame of the force vectors: `"model"`.
    pub frame: String,
    /// Forward speed U (m/s) of the coefficients (version 3; absent: zero speed). With a
    /// speed the arrays of its split by powers of U follow the excitation's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_s: Option<f64>,
    /// The encounter frequencies (rad/s) of the radiation arrays when they are not
    /// `omega_rad_s` (version 3, at speed; absent: the radiation is on `omega_rad_s`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub radiation_omega_rad_s: Vec<f64>,
}

/// What can go wrong reading or writing the file.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    /// Reading or writing failed (a short file is reported as truncated).
    #[error("{0}")]
    Io(#[from] io::Error),
    /// Not a transfer file.
    #[error("not a seaload transfer file (bad magic bytes)")]
    BadMagic,
    /// Another version of the format.
    #[error("transfer file version {found}, this seaload reads versions 1 to {VERSION}")]
    Version {
        /// The version in the file.
        found: u32,
    },
    /// The header is not the expected JSON, or its precision code disagrees.
    #[error("transfer file header: {0}")]
    Header(String),
    /// The file ends before the arrays the header announces.
    #[error("transfer file truncated: {what}")]
    Truncated {
        /// Which array was being read.
        what: &'static str,
    },
    /// The coefficients' arrays do not match their node, frequency and heading counts.
    #[error("inconsistent coefficients: {0}")]
    Inconsistent(String),
}

/// Size in bytes of the file [`write()`] produces, header included.
pub fn file_size(c: &NodalCoefficients, precision: Precision) -> u64 {
    header_bytes(c, precision).len() as u64 + 28 + data_bytes(c, precision)
}

fn data_bytes(c: &NodalCoefficients, precision: Precision) -> u64 {
    let n = c.nodes.len() as u64;
    let nw = c.omega_rad_s.len() as u64;
    let nb = c.heading_deg.len() as u64;
    // at speed: two ω = ∞ arrays and six per frequency, 18 numbers a node each
    let speed = if c.speed.is_some() {
        18 * (2 + 6 * nw)
    } else {
        0
    };
    28 * n + precision.bytes() * n * (18 * (1 + 2 * nw) + 12 * nw * nb + speed)
}

fn header_bytes(c: &NodalCoefficients, precision: Precision) -> Vec<u8> {
    let h = Header {
        kind: "seaload transfer coefficients".into(),
        nodes: c.nodes.len(),
        omega_rad_s: c.omega_rad_s.clone(),
        heading_deg: c.heading_deg.clone(),
        reference_model: c.reference_model,
        wavenumber_rad_m: c.wavenumber_rad_m.clone(),
        phase_reference_earth_m: c.phase_reference_earth_m,
        precision,
        frame: "model".into(),
        speed_m_s: c.speed.as_ref().map(|st| st.speed_m_s),
        radiation_omega_rad_s: c.radiation_omega_rad_s.clone(),
    };
    serde_json::to_vec(&h).unwrap_or_default()
}

fn check(c: &NodalCoefficients) -> Result<(), StorageError> {
    let (n, nw, nb) = (c.nodes.len(), c.omega_rad_s.len(), c.heading_deg.len());
    let bad = |what: &str| {
        Err(StorageError::Inconsistent(format!(
            "{what} does not match {n} nodes × {nw} frequencies × {nb} headings"
        )))
    };
    if c.positions_model.len() != n {
        return bad("positions_model");
    }
    if !c.wavenumber_rad_m.is_empty() && c.wavenumber_rad_m.len() != nw {
        return bad("wavenumber_rad_m");
    }
    if !c.radiation_omega_rad_s.is_empty()
        && (c.radiation_omega_rad_s.len() != nw || c.speed.is_none())
    {
        return bad(
            "radiation_omega_rad_s (a radiation grid of its own is written with speed terms only)",
        );
    }
    if c.added_mass_inf.len() != n {
        return bad("added_mass_inf");
    }
    if c.added_mass.len() != nw || c.added_mass.iter().any(|v| v.len() != n) {
        return bad("added_mass");
    }
    if c.damping.len() != nw || c.damping.iter().any(|v| v.len() != n) {
        return bad("damping");
    }
    for (what, a) in [
        ("diffraction", &c.diffraction),
        ("froude_krylov", &c.froude_krylov),
    ] {
        if a.len() != nw
            || a.iter()
                .any(|w| w.len() != nb || w.iter().any(|v| v.len() != n))
        {
            return bad(what);
        }
    }
    if let Some(st) = &c.speed {
        if !(st.speed_m_s.is_finite() && st.speed_m_s > 0.0) {
            return Err(StorageError::Inconsistent(format!(
                "forward speed {} m/s (positive with speed terms)",
                st.speed_m_s
            )));
        }
        if st.damping_inf_u1.len() != n || st.force_inf_u2.len() != n {
            return bad("the speed terms' limits");
        }
        for a in speed_tables(st) {
            if a.len() != nw || a.iter().any(|v| v.len() != n) {
                return bad("a speed term");
            }
        }
    }
    Ok(())
}

/// The per-frequency speed arrays in the file's order.
fn speed_tables(st: &crate::transfer::NodalSpeedTerms) -> [&Vec<Vec<[[f64; 3]; 6]>>; 6] {
    [
        &st.added_mass_u0,
        &st.damping_u0,
        &st.added_mass_u1,
        &st.damping_u1,
        &st.added_mass_u2,
        &st.damping_u2,
    ]
}

/// Write `c` (formats/transfer.md).
pub fn write(
    c: &NodalCoefficients,
    precision: Precision,
    out: &mut impl Write,
) -> Result<(), StorageError> {
    check(c)?;
    let header = header_bytes(c, precision);
    out.write_all(MAGIC)?;
    out.write_all(&version_of(c).to_le_bytes())?;
    out.write_all(&(precision.bytes() as u32).to_le_bytes())?;
    out.write_all(&(header.len() as u64).to_le_bytes())?;
    out.write_all(&header)?;
    // the header's length makes the arrays start anywhere: pad nothing, readers stream
    out.write_all(&0u32.to_le_bytes())?;
    for id in &c.nodes {
        out.write_all(&id.to_le_bytes())?;
    }
    for p in &c.positions_model {
        for v in p {
            out.write_all(&v.to_le_bytes())?;
        }
    }
    let real = |out: &mut dyn Write, v: f64| -> io::Result<()> {
        match precision {
            Precision::F32 => out.write_all(&(v as f32).to_le_bytes()),
            Precision::F64 => out.write_all(&v.to_le_bytes()),
        }
    };
    for m in &c.added_mass_inf {
        for v in m.iter().flatten() {
            real(out, *v)?;
        }
    }
    for a in [&c.added_mass, &c.damping] {
        for w in a {
            for m in w {
                for v in m.iter().flatten() {
                    real(out, *v)?;
                }
            }
        }
    }
    for a in [&c.diffraction, &c.froude_krylov] {
        for w in a {
            for b in w {
                for f in b {
                    for z in f {
                        real(out, z.re)?;
                        real(out, z.im)?;
                    }
                }
            }
        }
    }
    if let Some(st) = &c.speed {
        for m in st.damping_inf_u1.iter().chain(&st.force_inf_u2) {
            for v in m.iter().flatten() {
                real(out, *v)?;
            }
        }
        for a in speed_tables(st) {
            for w in a {
                for m in w {
                    for v in m.iter().flatten() {
                        real(out, *v)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// Reads the header of a transfer file (and checks magic and version).
fn read_header(input: &mut impl Read) -> Result<Header, StorageError> {
    let mut magic = [0u8; 8];
    read_exact(input, &mut magic, "magic")?;
    if &magic != MAGIC {
        return Err(StorageError::BadMagic);
    }
    let version = u32::from_le_bytes(take::<4>(input, "version")?);
    if !(1..=VERSION).contains(&version) {
        return Err(StorageError::Version { found: version });
    }
    let bytes = u32::from_le_bytes(take::<4>(input, "precision")?);
    let len = u64::from_le_bytes(take::<8>(input, "header length")?);
    if len > 1 << 30 {
        return Err(StorageError::Header(format!("header length {len} bytes")));
    }
    let mut text = Vec::new();
    input
        .take(len)
        .read_to_end(&mut text)
        .map_err(StorageError::Io)?;
    if text.len() as u64 != len {
        return Err(StorageError::Truncated { what: "header" });
    }
    let h: Header =
        serde_json::from_slice(&text).map_err(|e| StorageError::Header(e.to_string()))?;
    if h.precision.bytes() != bytes as u64 {
        return Err(StorageError::Header(format!(
            "precision code {bytes} disagrees with the header's {:?}",
            h.precision
        )));
    }
    let _pad = take::<4>(input, "padding")?;
    if version < 3 && h.speed_m_s.is_some() {
        return Err(StorageError::Header(format!(
            "a forward speed in a version {version} file (version 3 has one)"
        )));
    }
    if let Some(u) = h.speed_m_s
        && !(u.is_finite() && u > 0.0)
    {
        return Err(StorageError::Header(format!(
            "forward speed {u} m/s (positive, or no speed_m_s)"
        )));
    }
    Ok(h)
}

fn read_exact(
    input: &mut impl Read,
    buf: &mut [u8],
    what: &'static str,
) -> Result<(), StorageError> {
    input.read_exact(buf).map_err(|e| {
        if e.kind() == io::ErrorKind::UnexpectedEof {
            StorageError::Truncated { what }
        } else {
            StorageError::Io(e)
        }
    })
}

fn take<const N: usize>(
    input: &mut impl Read,
    what: &'static str,
) -> Result<[u8; N], StorageError> {
    let mut b = [0u8; N];
    read_exact(input, &mut b, what)?;
    Ok(b)
}

/// Read a file written by [`write()`]. Values stored in f32 come back as the nearest f64.
pub fn read(input: &mut impl Read) -> Result<NodalCoefficients, StorageError> {
    let h = read_header(input)?;
    let n = h.nodes;
    let nw = h.omega_rad_s.len();
    let nb = h.heading_deg.len();
    // refuse absurd counts before allocating (a corrupt header must not abort)
    let speed_values = if h.speed_m_s.is_some() {
        18 * (2 + 6 * nw as u128)
    } else {
        0
    };
    let values = (n as u128) * (18 * (1 + 2 * nw as u128) + 12 * (nw * nb) as u128 + speed_values);
    if values > 1 << 36 {
        return Err(StorageError::Header(format!(
            "{n} nodes × {nw} frequencies × {nb} headings is too large"
        )));
    }
    if !h.radiation_omega_rad_s.is_empty()
        && (h.radiation_omega_rad_s.len() != nw
            || h.speed_m_s.is_none()
            || h.radiation_omega_rad_s
                .iter()
                .any(|w| !(w.is_finite() && *w > 0.0)))
    {
        return Err(StorageError::Header(format!(
            "\"radiation_omega_rad_s\" must hold {nw} positive frequencies and come with a speed (it has {})",
            h.radiation_omega_rad_s.len()
        )));
    }
    if !h.wavenumber_rad_m.is_empty() && h.wavenumber_rad_m.len() != nw {
        return Err(StorageError::Header(format!(
            "{} wavenumbers for {nw} frequencies",
            h.wavenumber_rad_m.len()
        )));
    }
    let precision = h.precision;
    let mut nodes = Vec::with_capacity(n);
    for _ in 0..n {
        nodes.push(u32::from_le_bytes(take::<4>(input, "node ids")?));
    }
    let mut positions_model = Vec::with_capacity(n);
    for _ in 0..n {
        let mut p = [0.0; 3];
        for v in &mut p {
            *v = f64::from_le_bytes(take::<8>(input, "positions")?);
        }
        positions_model.push(p);
    }
    let mut r = Numbers { input, precision };
    let added_mass_inf = (0..n)
        .map(|_| r.modes("added_mass_inf"))
        .collect::<Result<Vec<_>, _>>()?;
    let added_mass = r.per_frequency(nw, n, "added_mass")?;
    let damping = r.per_frequency(nw, n, "damping")?;
    let diffraction = r.forces(nw, nb, n, "diffraction")?;
    let froude_krylov = r.forces(nw, nb, n, "froude_krylov")?;
    let speed = match h.speed_m_s {
        None => None,
        Some(u) => {
            let mut limits = |what| (0..n).map(|_| r.modes(what)).collect::<Result<Vec<_>, _>>();
            let damping_inf_u1 = limits("damping_inf_u1")?;
            let force_inf_u2 = limits("force_inf_u2")?;
            Some(crate::transfer::NodalSpeedTerms {
                speed_m_s: u,
                damping_inf_u1,
                force_inf_u2,
                added_mass_u0: r.per_frequency(nw, n, "added_mass_u0")?,
                damping_u0: r.per_frequency(nw, n, "damping_u0")?,
                added_mass_u1: r.per_frequency(nw, n, "added_mass_u1")?,
                damping_u1: r.per_frequency(nw, n, "damping_u1")?,
                added_mass_u2: r.per_frequency(nw, n, "added_mass_u2")?,
                damping_u2: r.per_frequency(nw, n, "damping_u2")?,
            })
        }
    };
    Ok(NodalCoefficients {
        nodes,
        omega_rad_s: h.omega_rad_s,
        wavenumber_rad_m: h.wavenumber_rad_m,
        heading_deg: h.heading_deg,
        radiation_omega_rad_s: h.radiation_omega_rad_s,
        reference_model: h.reference_model,
        phase_reference_earth_m: h.phase_reference_earth_m,
        positions_model,
        added_mass_inf,
        added_mass,
        damping,
        diffraction,
        froude_krylov,
        speed,
    })
}

/// The coefficient numbers of a file, in its precision.
struct Numbers<'a, R: Read> {
    input: &'a mut R,
    precision: Precision,
}

impl<R: Read> Numbers<'_, R> {
    fn real(&mut self, what: &'static str) -> Result<f64, StorageError> {
        Ok(match self.precision {
            Precision::F32 => f32::from_le_bytes(take::<4>(self.input, what)?) as f64,
            Precision::F64 => f64::from_le_bytes(take::<8>(self.input, what)?),
        })
    }

    fn modes(&mut self, what: &'static str) -> Result<[[f64; 3]; 6], StorageError> {
        let mut m = [[0.0; 3]; 6];
        for v in m.iter_mut().flatten() {
            *v = self.real(what)?;
        }
        Ok(m)
    }

    fn per_frequency(
        &mut self,
        nw: usize,
        n: usize,
        what: &'static str,
    ) -> Result<Vec<Vec<[[f64; 3]; 6]>>, StorageError> {
        (0..nw)
            .map(|_| (0..n).map(|_| self.modes(what)).collect())
            .collect()
    }

    fn forces(
        &mut self,
        nw: usize,
        nb: usize,
        n: usize,
        what: &'static str,
    ) -> Result<Vec<Vec<Vec<[C64; 3]>>>, StorageError> {
        let mut out = Vec::with_capacity(nw);
        for _ in 0..nw {
            let mut w = Vec::with_capacity(nb);
            for _ in 0..nb {
                let mut b = Vec::with_capacity(n);
                for _ in 0..n {
                    let mut f = [C64::new(0.0, 0.0); 3];
                    for z in &mut f {
                        let re = self.real(what)?;
                        let im = self.real(what)?;
                        *z = C64::new(re, im);
                    }
                    b.push(f);
                }
                w.push(b);
            }
            out.push(w);
        }
        Ok(out)
    }
}
