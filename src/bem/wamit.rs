//! Export to, and import from, WAMIT's numeric output files `.1` (added mass and
//! damping), `.3` (excitation) and `.4` (RAOs), so that BEMRosetta, WEC-Sim's BEMIO,
//! OpenFAST or OrcaFlex can read a seaload database. The layout is in
//! `formats/hydro.md`; in short (WAMIT User Manual, "Output files", numeric output):
//!
//! - `.1`: `PER I J Ā_IJ B̄_IJ` with `Ā = A/(ρ L^k)`, `B̄ = B/(ρ ω L^k)`, `k = 3` for
//!   `I, J ≤ 3`, `5` for `I, J ≥ 4`, `4` otherwise; `PER = 2π/ω` (s), and the two limits
//!   `PER = −1` (infinite period, ω = 0) and `PER = 0` (zero period, ω = ∞) with `Ā` only.
//!   WAMIT's `A_IJ` is the force in direction `I` due to the motion of mode `J`: it is
//!   seaload's `added_mass[w][I−1][J−1]` (seaload uses WAMIT's index order).
//! - Forward speed: a database at speed has radiation coefficients per wave pair (at each
//!   pair's encounter frequency), which the `.1` layout (one matrix per period) has no
//!   place for; `seaload hydro --speed … --wamit` is refused, and these writers are for
//!   zero-speed databases ([`HydroResults::speed_m_s`] = 0).
//! - `.3`: `PER BETA I Mod Pha Re Im` of `X̄ = X/(ρ g a L^m)`, `m = 2` for forces (`I ≤ 3`),
//!   `3` for moments; `a` = 1 m the wave amplitude, `BETA` in degrees.
//! - `.4`: the same columns for the RAOs `ξ̄ = ξ/(a/L^n)`, `n = 0` for translations and
//!   `n = 1` for rotations.
//!
//! **Time convention.** WAMIT's complex amplitudes multiply `e^{+iωt}`, seaload's (and
//! Capytaine's) `e^{−iωt}`: the export writes the complex conjugate, `Re_W = Re`,
//! `Im_W = −Im`, and `Pha = atan2(Im_W, Re_W)` in degrees, so that the physical signal is
//! `|X| cos(ωt + Pha)`: a positive phase is a lead on the incident wave crest at the
//! origin. The import conjugates back. `L` is `ULEN` (m), 1 by default.
//!
//! Numbers are written with 7 significant digits (`E14.6`), so a round trip agrees to
//! about 5e-7 relative. Frequencies ω > 0 only go to `.3` and `.4`.

use std::io::Write;
use std::path::{Path, PathBuf};

use nalgebra::Complex;

use crate::bem::results::{ComplexArray, HydroResults};

/// Density, gravity and length scale of WAMIT's non-dimensional values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WamitScale {
    /// Water density ρ (kg/m³).
    pub rho: f64,
    /// Acceleration of gravity g (m/s²).
    pub g: f64,
    /// WAMIT's length scale `ULEN` (m), > 0.
    pub ulen: f64,
}

/// The contents of a WAMIT `.1`/`.3`/`.4` triple, dimensional (SI) and in seaload's
/// conventions (`exp(−iωt)`, `[w][i][j]` with `i` radiating).
#[derive(Debug, Clone, PartialEq)]
pub struct WamitData {
    /// Angular frequencies of the `.1` file (rad/s), in file order; `PER = −1` gives 0.
    pub omega: Vec<f64>,
    /// Added mass `[w][i][j]` per `omega` (kg, kg·m, kg·m²).
    pub added_mass: Vec<[[f64; 6]; 6]>,
    /// Damping `[w][i][j]` per `omega` (kg/s, …); zero for the ω = 0 limit.
    pub damping: Vec<[[f64; 6]; 6]>,
    /// Infinite-frequency added mass (`PER = 0`), when the file has it.
    pub added_mass_inf: Option<[[f64; 6]; 6]>,
    /// Frequencies of the `.3`/`.4` files (rad/s), in file order.
    pub wave_omega: Vec<f64>,
    /// Headings of the `.3`/`.4` files (degrees), in order of first appearance.
    pub heading_deg: Vec<f64>,
    /// Excitation `[w][b][dof]` per unit wave amplitude (N/m, N·m/m), when `.3` exists.
    pub excitation: Option<ComplexArray>,
    /// RAOs `[w][b][dof]` (m/m, rad/m), when `.4` exists.
    pub rao: Option<ComplexArray>,
}

/// What can go wrong reading WAMIT files.
#[derive(Debug, thiserror::Error)]
pub enum WamitError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The system error.
        source: std::io::Error,
    },
    /// A line that does not parse.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// Line (1-based).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// The hydrostatics file of a prefix: `PREFIX.hst`.
pub fn hst_path(prefix: &Path) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(".hst");
    PathBuf::from(s)
}

/// Power `k` of `L` in WAMIT's non-dimensional hydrostatic coefficient `C̄(I, J) =
/// C/(ρ g L^k)` (0-based `I`, `J`): 2 for two translations, 3 for a translation and a
/// rotation, 4 for two rotations.
fn k_hydrostatic(i: usize, j: usize) -> i32 {
    2 + i32::from(i >= 3) + i32::from(j >= 3)
}

/// Writes the `.hst` file, `I J C̄(I,J)` for the 36 pairs, from the database's
/// hydrostatic stiffness about its rotation centre (`results.hydrostatics`); nothing to
/// write (`Ok(false)`) for a database without hydrostatics. About the CG (seaload's
/// rotation centre for a model), the weight has no moment, so the matrix is the
/// buoyancy's restoring alone: OpenFAST adds the weight's own terms about its platform
/// reference point (zero when that point is the CG).
pub fn write_hst(results: &HydroResults, ulen: f64, out: &mut impl Write) -> std::io::Result<bool> {
    let Some(h) = &results.hydrostatics else {
        return Ok(false);
    };
    let rg = results.rho * results.g;
    for i in 0..6 {
        for j in 0..6 {
            let c = h.stiffness[i][j] / (rg * ulen.powi(k_hydrostatic(i, j)));
            writeln!(out, "{:>5} {:>5} {}", i + 1, j + 1, e14(c))?;
        }
    }
    Ok(true)
}

/// Reads a `.hst` file into the dimensional 6 × 6 stiffness (N/m, N, N·m/rad).
pub fn read_hst(path: &Path, scale: &WamitScale) -> Result<[[f64; 6]; 6], WamitError> {
    let text = read_text(path)?;
    let mut c = [[0.0; 6]; 6];
    for (line, v) in rows(path, &text, &[3])? {
        let (i, j) = (dof_index(path, line, v[0])?, dof_index(path, line, v[1])?);
        c[i][j] = v[2] * scale.rho * scale.g * scale.ulen.powi(k_hydrostatic(i, j));
    }
    Ok(c)
}

/// The three file names of a prefix: `PREFIX.1`, `PREFIX.3`, `PREFIX.4`.
pub fn paths(prefix: &Path) -> [PathBuf; 3] {
    let with = |ext: &str| {
        let mut s = prefix.as_os_str().to_owned();
        s.push(ext);
        PathBuf::from(s)
    };
    [with(".1"), with(".3"), with(".4")]
}

/// Power `k` of `L` in the non-dimensional added mass of WAMIT's pair `(I, J)` (0-based).
fn k_radiation(i: usize, j: usize) -> i32 {
    match (i < 3, j < 3) {
        (true, true) => 3,
        (false, false) => 5,
        _ => 4,
    }
}

/// Fortran-style `E14.6`: ` -1.234567E+03`.
fn e14(x: f64) -> String {
    let s = format!("{:.6E}", x);
    let (mantissa, exp) = s.split_once('E').expect("E format has an exponent");
    let e: i32 = exp.parse().expect("E format exponent is an integer");
    let sign = if e < 0 { '-' } else { '+' };
    format!("{:>14}", format!("{mantissa}E{sign}{:02}", e.abs()))
}

fn period(omega: f64) -> f64 {
    if omega == 0.0 {
        -1.0
    } else {
        2.0 * std::f64::consts::PI / omega
    }
}

/// Writes the `.1` file: the zero-frequency limit (`PER = −1`,
/// [`HydroResults::added_mass_zero`]) when the frequencies do not include ω = 0, `A(∞)`
/// (`PER = 0`), then every frequency of `results` in order (`PER = −1` for ω = 0, with
/// `Ā` only).
pub fn write_1(results: &HydroResults, ulen: f64, out: &mut impl Write) -> std::io::Result<()> {
    let rho = results.rho;
    let block = |out: &mut dyn Write,
                 per: f64,
                 omega: Option<f64>,
                 a: &[[f64; 6]; 6],
                 b: Option<&[[f64; 6]; 6]>|
     -> std::io::Result<()> {
        for wi in 0..6 {
            for wj in 0..6 {
                // WAMIT (I, J): force I due to mode J = seaload [I][J]
                let k = k_radiation(wi, wj);
                let scale = rho * ulen.powi(k);
                write!(
                    out,
                    "{} {:>5} {:>5} {}",
                    e14(per),
                    wi + 1,
                    wj + 1,
                    e14(a[wi][wj] / scale)
                )?;
                if let (Some(b), Some(w)) = (b, omega) {
                    write!(out, " {}", e14(b[wi][wj] / (scale * w)))?;
                }
                writeln!(out)?;
            }
        }
        Ok(())
    };
    // the zero-frequency limit first when it is not among the frequencies
    if let Some(a0) = results
        .added_mass_zero
        .as_ref()
        .filter(|_| !results.omega.contains(&0.0))
    {
        block(out, -1.0, None, a0, None)?;
    }
    block(out, 0.0, None, &results.added_mass_inf, None)?;
    for (w, &omega) in results.omega.iter().enumerate() {
        if omega == 0.0 {
            block(out, -1.0, None, &results.added_mass[w], None)?;
        } else {
            block(
                out,
                period(omega),
                Some(omega),
                &results.added_mass[w],
                Some(&results.damping[w]),
            )?;
        }
    }
    Ok(())
}

fn write_wave_file(
    results: &HydroResults,
    array: &ComplexArray,
    scale_of_dof: impl Fn(usize) -> f64,
    out: &mut impl Write,
) -> std::io::Result<()> {
    for (w, &omega) in results.omega.iter().enumerate() {
        if omega <= 0.0 {
            continue;
        }
        for (b, &beta) in results.heading_deg.iter().enumerate() {
            for dof in 0..6 {
                let x = array.get(w, b, dof).conj() / scale_of_dof(dof);
                let pha = x.im.atan2(x.re).to_degrees();
                writeln!(
                    out,
                    "{} {} {:>5} {} {} {} {}",
                    e14(period(omega)),
                    e14(beta),
                    dof + 1,
                    e14(x.norm()),
                    e14(pha),
                    e14(x.re),
                    e14(x.im)
                )?;
            }
        }
    }
    Ok(())
}

/// Writes the `.3` file (total excitation) for every frequency ω > 0 and heading.
pub fn write_3(results: &HydroResults, ulen: f64, out: &mut impl Write) -> std::io::Result<()> {
    let rg = results.rho * results.g;
    write_wave_file(
        results,
        &results.excitation,
        |dof| rg * ulen.powi(if dof < 3 { 2 } else { 3 }),
        out,
    )
}

/// Writes the `.4` file (RAOs) for every frequency ω > 0 and heading; nothing when the
/// results have no RAOs.
pub fn write_4(results: &HydroResults, ulen: f64, out: &mut impl Write) -> std::io::Result<()> {
    match &results.rao {
        Some(rao) => write_wave_file(
            results,
            rao,
            |dof| if dof < 3 { 1.0 } else { 1.0 / ulen },
            out,
        ),
        None => Ok(()),
    }
}

fn read_text(path: &Path) -> Result<String, WamitError> {
    std::fs::read_to_string(path).map_err(|source| WamitError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// The numeric lines of a file: `(line number, fields)`, blank lines skipped.
fn rows(path: &Path, text: &str, counts: &[usize]) -> Result<Vec<(usize, Vec<f64>)>, WamitError> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        let err = |message: String| WamitError::Parse {
            path: path.display().to_string(),
            line: n + 1,
            message,
        };
        if !counts.contains(&fields.len()) {
            return Err(err(format!(
                "expected {} numbers, found {}",
                counts
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(" or "),
                fields.len()
            )));
        }
        let mut v = Vec::with_capacity(fields.len());
        for (k, f) in fields.iter().enumerate() {
            let x: f64 = f
                .replace(['D', 'd'], "E")
                .parse()
                .map_err(|_| err(format!("field {}: \"{f}\" is not a number", k + 1)))?;
            v.push(x);
        }
        out.push((n + 1, v));
    }
    Ok(out)
}

fn dof_index(path: &Path, line: usize, x: f64) -> Result<usize, WamitError> {
    if x.fract() == 0.0 && (1.0..=6.0).contains(&x) {
        Ok(x as usize - 1)
    } else {
        Err(WamitError::Parse {
            path: path.display().to_string(),
            line,
            message: format!("mode index {x} is not 1 to 6 (only one rigid body is read)"),
        })
    }
}

fn omega_of_period(per: f64) -> f64 {
    2.0 * std::f64::consts::PI / per
}

/// Index of `x` in `list` (exact match: the values come from the same text), appended
/// when new.
fn index_of(list: &mut Vec<f64>, x: f64) -> usize {
    match list.iter().position(|&y| y == x) {
        Some(i) => i,
        None => {
            list.push(x);
            list.len() - 1
        }
    }
}

type WaveTable = (Vec<f64>, Vec<f64>, ComplexArray);

fn read_wave_file(
    path: &Path,
    scale_of_dof: impl Fn(usize) -> f64,
) -> Result<WaveTable, WamitError> {
    let text = read_text(path)?;
    let rows = rows(path, &text, &[7])?;
    let mut periods = Vec::new();
    let mut betas = Vec::new();
    let mut entries = Vec::with_capacity(rows.len());
    for (line, v) in &rows {
        if v[0] <= 0.0 {
            return Err(WamitError::Parse {
                path: path.display().to_string(),
                line: *line,
                message: format!("period {} s: excitation and RAOs need a period > 0", v[0]),
            });
        }
        let w = index_of(&mut periods, v[0]);
        let b = index_of(&mut betas, v[1]);
        let dof = dof_index(path, *line, v[2])?;
        entries.push((w, b, dof, Complex::new(v[5], v[6])));
    }
    let mut a = ComplexArray::zeros(periods.len(), betas.len());
    for (w, b, dof, x) in entries {
        a.set(w, b, dof, x.conj() * scale_of_dof(dof));
    }
    Ok((periods.into_iter().map(omega_of_period).collect(), betas, a))
}

/// Reads `PREFIX.1` (required), `PREFIX.3` and `PREFIX.4` (each optional) and makes the
/// values dimensional with `scale`.
pub fn read(prefix: &Path, scale: &WamitScale) -> Result<WamitData, WamitError> {
    let [p1, p3, p4] = paths(prefix);
    let text = read_text(&p1)?;
    let rows1 = rows(&p1, &text, &[4, 5])?;
    let mut periods: Vec<f64> = Vec::new();
    let mut added_mass: Vec<[[f64; 6]; 6]> = Vec::new();
    let mut damping: Vec<[[f64; 6]; 6]> = Vec::new();
    let mut added_mass_inf: Option<[[f64; 6]; 6]> = None;
    for (line, v) in &rows1 {
        let (per, wi, wj) = (
            v[0],
            dof_index(&p1, *line, v[1])?,
            dof_index(&p1, *line, v[2])?,
        );
        let s = scale.rho * scale.ulen.powi(k_radiation(wi, wj));
        if per == 0.0 {
            added_mass_inf.get_or_insert([[0.0; 6]; 6])[wi][wj] = v[3] * s;
            continue;
        }
        if per < 0.0 && per != -1.0 {
            return Err(WamitError::Parse {
                path: p1.display().to_string(),
                line: *line,
                message: format!("period {per} s: negative periods other than -1 are not WAMIT's"),
            });
        }
        let w = index_of(&mut periods, per);
        if w == added_mass.len() {
            added_mass.push([[0.0; 6]; 6]);
            damping.push([[0.0; 6]; 6]);
        }
        added_mass[w][wi][wj] = v[3] * s;
        if per > 0.0 {
            let Some(&b) = v.get(4) else {
                return Err(WamitError::Parse {
                    path: p1.display().to_string(),
                    line: *line,
                    message: format!("period {per} s: the damping column is missing"),
                });
            };
            damping[w][wi][wj] = b * s * omega_of_period(per);
        }
    }
    let omega = periods
        .iter()
        .map(|&p| if p < 0.0 { 0.0 } else { omega_of_period(p) })
        .collect();
    let rg = scale.rho * scale.g;
    let ulen = scale.ulen;
    let mut wave_omega = Vec::new();
    let mut heading_deg = Vec::new();
    let excitation = if p3.exists() {
        let (w, b, a) = read_wave_file(&p3, |dof| rg * ulen.powi(if dof < 3 { 2 } else { 3 }))?;
        wave_omega = w;
        heading_deg = b;
        Some(a)
    } else {
        None
    };
    let rao = if p4.exists() {
        let (w, b, a) = read_wave_file(&p4, |dof| if dof < 3 { 1.0 } else { 1.0 / ulen })?;
        if excitation.is_none() {
            wave_omega = w;
            heading_deg = b;
        }
        Some(a)
    } else {
        None
    };
    Ok(WamitData {
        omega,
        added_mass,
        damping,
        added_mass_inf,
        wave_omega,
        heading_deg,
        excitation,
        rao,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bem::database::tests::sample;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) + 1e-300
    }

    fn write_all(r: &HydroResults, prefix: &Path, ulen: f64) {
        let [p1, p3, p4] = paths(prefix);
        let mut f = std::fs::File::create(p1).unwrap();
        write_1(r, ulen, &mut f).unwrap();
        let mut f = std::fs::File::create(p3).unwrap();
        write_3(r, ulen, &mut f).unwrap();
        let mut f = std::fs::File::create(p4).unwrap();
        write_4(r, ulen, &mut f).unwrap();
    }

    #[test]
    fn e14_is_fortran_like() {
        assert_eq!(e14(1234.5678), "  1.234568E+03");
        assert_eq!(e14(-0.00012), " -1.200000E-04");
        assert_eq!(e14(0.0), "  0.000000E+00");
    }

    /// A database without ω = 0 but with A(0) writes it as the `PER = −1` block first,
    /// which reads back as the frequency 0 (OpenFAST's HydroDyn reads it the same way);
    /// the `.hst` file reads back to the stiffness, `C̄ = C/(ρ g L^k)` with k = 2, 3, 4.
    #[test]
    fn zero_frequency_block_and_hydrostatics_round_trip() {
        let mut r = sample();
        // drop ω = 0 from the frequencies, give A(0) of its own
        r.omega.remove(0);
        r.wavenumber.remove(0);
        let a0 = r.added_mass.remove(0);
        r.damping.remove(0);
        r.added_mass_zero = Some(a0);
        let mut f1 = Vec::new();
        write_1(&r, 2.0, &mut f1).unwrap();
        let text = String::from_utf8(f1.clone()).unwrap();
        let first: Vec<&str> = text.lines().next().unwrap().split_whitespace().collect();
        assert_eq!(first.len(), 4, "no damping column");
        assert_eq!(first[0].parse::<f64>().unwrap(), -1.0);
        let dir = std::env::temp_dir().join(format!("seaload-wamit-zero-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let prefix = dir.join("ship");
        std::fs::write(&paths(&prefix)[0], &f1).unwrap();
        let scale = WamitScale {
            rho: r.rho,
            g: r.g,
            ulen: 2.0,
        };
        let d = read(&prefix, &scale).unwrap();
        assert_eq!(d.omega[0], 0.0);
        assert_eq!(d.omega.len(), r.omega.len() + 1);
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(d.added_mass[0][i][j], a0[i][j]));
            }
        }
        let mut hst = Vec::new();
        assert!(write_hst(&r, 2.0, &mut hst).unwrap());
        let line33 = String::from_utf8(hst.clone())
            .unwrap()
            .lines()
            .nth(14)
            .unwrap()
            .to_string();
        let v: Vec<f64> = line33
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        let c = r.hydrostatics.as_ref().unwrap().stiffness;
        assert_eq!((v[0], v[1]), (3.0, 3.0));
        assert!(close(v[2], c[2][2] / (r.rho * r.g * 4.0)));
        std::fs::write(hst_path(&prefix), &hst).unwrap();
        let back = read_hst(&hst_path(&prefix), &scale).unwrap();
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(back[i][j], c[i][j]), "[{i}][{j}]");
            }
        }
        assert_eq!(
            (
                k_hydrostatic(2, 2),
                k_hydrostatic(2, 4),
                k_hydrostatic(3, 4)
            ),
            (2, 3, 4)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn write_read_round_trip() {
        let r = sample();
        let dir = std::env::temp_dir().join(format!("seaload-wamit-rt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let prefix = dir.join("ship");
        let ulen = 2.5;
        write_all(&r, &prefix, ulen);
        let d = read(
            &prefix,
            &WamitScale {
                rho: r.rho,
                g: r.g,
                ulen,
            },
        )
        .unwrap();
        assert_eq!(d.omega.len(), r.omega.len());
        for (a, b) in d.omega.iter().zip(&r.omega) {
            assert!(close(*a, *b), "{a} {b}");
        }
        for w in 0..r.omega.len() {
            for i in 0..6 {
                for j in 0..6 {
                    assert!(close(d.added_mass[w][i][j], r.added_mass[w][i][j]));
                    assert!(close(d.damping[w][i][j], r.damping[w][i][j]));
                }
            }
        }
        let inf = d.added_mass_inf.unwrap();
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(inf[i][j], r.added_mass_inf[i][j]));
            }
        }
        assert_eq!(d.heading_deg, r.heading_deg);
        // .3 and .4 hold the frequencies ω > 0 only: here results' w = 1, 2
        assert_eq!(d.wave_omega.len(), 2);
        let (x, rao) = (d.excitation.unwrap(), d.rao.unwrap());
        let r_rao = r.rao.as_ref().unwrap();
        for w in 0..2 {
            for b in 0..2 {
                for j in 0..6 {
                    let (e, f) = (x.get(w, b, j), r.excitation.get(w + 1, b, j));
                    assert!(close(e.re, f.re) && close(e.im, f.im), "{e} {f}");
                    let (e, f) = (rao.get(w, b, j), r_rao.get(w + 1, b, j));
                    assert!(close(e.re, f.re) && close(e.im, f.im), "{e} {f}");
                }
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// One entry of each file against values worked out by hand: ρ = 1000, g = 10,
    /// ULEN = 2, ω = 0.5 rad/s (PER = 4π s).
    #[test]
    fn one_entry_of_each_file_by_hand() {
        let mut r = sample();
        r.rho = 1000.0;
        r.g = 10.0;
        r.omega = vec![0.5];
        r.wavenumber = vec![0.025];
        r.heading_deg = vec![180.0];
        let mut a = [[0.0; 6]; 6];
        let mut b = [[0.0; 6]; 6];
        // force on pitch (i = 4) due to surge (j = 0): WAMIT's (I, J) = (5, 1), k = 4
        a[4][0] = 8000.0;
        b[4][0] = 4000.0;
        r.added_mass = vec![a];
        r.damping = vec![b];
        let mut x = ComplexArray::zeros(1, 1);
        x.set(0, 0, 2, Complex::new(3.0e4, -4.0e4));
        r.excitation = x;
        let mut rao = ComplexArray::zeros(1, 1);
        rao.set(0, 0, 4, Complex::new(0.1, 0.2));
        r.rao = Some(rao);
        let ulen = 2.0;
        let mut f1 = Vec::new();
        write_1(&r, ulen, &mut f1).unwrap();
        let mut f3 = Vec::new();
        write_3(&r, ulen, &mut f3).unwrap();
        let mut f4 = Vec::new();
        write_4(&r, ulen, &mut f4).unwrap();
        let find = |text: &[u8], key: &[f64]| -> Vec<f64> {
            std::str::from_utf8(text)
                .unwrap()
                .lines()
                .map(|l| {
                    l.split_whitespace()
                        .map(|f| f.parse::<f64>().unwrap())
                        .collect::<Vec<f64>>()
                })
                .find(|v| v.len() > key.len() && v.iter().zip(key).all(|(a, b)| close(*a, *b)))
                .unwrap()
        };
        let per = 4.0 * std::f64::consts::PI;
        // Ā = 8000/(1000·2⁴) = 0.5; B̄ = 4000/(1000·0.5·2⁴) = 0.5
        let l = find(&f1, &[per, 5.0, 1.0]);
        assert!(close(l[3], 0.5) && close(l[4], 0.5), "{l:?}");
        // the transposed pair is zero
        let l = find(&f1, &[per, 1.0, 5.0]);
        assert_eq!((l[3], l[4]), (0.0, 0.0));
        // X̄ = (3e4 − 4e4 i)/(1000·10·1·2²) = 0.75 − i; conjugated: 0.75 + i,
        // |X̄| = 1.25, Pha = atan2(1, 0.75) = 53.130102°
        let l = find(&f3, &[per, 180.0, 3.0]);
        assert!(
            close(l[3], 1.25) && close(l[4], 53.130102) && close(l[5], 0.75) && close(l[6], 1.0),
            "{l:?}"
        );
        // ξ̄ = (0.1 + 0.2i)·2 = 0.2 + 0.4i; conjugated 0.2 − 0.4i, |ξ̄| = 0.4472136,
        // Pha = −63.434949°
        let l = find(&f4, &[per, 180.0, 5.0]);
        assert!(
            close(l[3], 0.4472136)
                && close(l[4], -63.434949)
                && close(l[5], 0.2)
                && close(l[6], -0.4),
            "{l:?}"
        );
        // the A(∞) block comes first with PER = 0 and no damping column
        let first: Vec<&str> = std::str::from_utf8(&f1)
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .split_whitespace()
            .collect();
        assert_eq!(first.len(), 4);
        assert_eq!(first[0].parse::<f64>().unwrap(), 0.0);
    }

    /// WAMIT's limits (the `.pot` input: `PER = 0` infinite frequency, `PER < 0` infinite
    /// period; the `.1` output and its readers, e.g. OpenFAST's HydroDyn: `PER = −1` the
    /// zero-frequency limit, `PER = 0` the infinite-frequency one, both without a damping
    /// column). A file written by hand in that form reads with ω = 0 for `PER = −1` and
    /// `A(∞)` for `PER = 0`, and the writer puts A(∞) under `PER = 0` and the ω = 0
    /// limit under `PER = −1`.
    #[test]
    fn limits_follow_wamit_period_convention() {
        let dir = std::env::temp_dir().join(format!("seaload-wamit-per-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let prefix = dir.join("limits");
        let [p1, _, _] = paths(&prefix);
        std::fs::write(
            &p1,
            "  -1.000000E+00     3     3  8.000000E-01\n   0.000000E+00     3     3  5.000000E-01\n   6.283185E+00     3     3  6.000000E-01  1.000000E-01\n",
        )
        .unwrap();
        let scale = WamitScale {
            rho: 1000.0,
            g: 9.81,
            ulen: 1.0,
        };
        let d = read(&prefix, &scale).unwrap();
        assert_eq!(d.omega.len(), 2);
        assert_eq!(d.omega[0], 0.0);
        assert!(close(d.omega[1], 1.0));
        assert!(close(d.added_mass[0][2][2], 800.0));
        assert_eq!(d.damping[0][2][2], 0.0);
        assert!(close(d.added_mass[1][2][2], 600.0));
        assert!(close(d.damping[1][2][2], 100.0));
        assert!(close(d.added_mass_inf.unwrap()[2][2], 500.0));
        std::fs::remove_dir_all(&dir).unwrap();

        let mut r = sample();
        r.rho = 1000.0;
        r.omega = vec![0.0];
        let mut a0 = [[0.0; 6]; 6];
        a0[2][2] = 800.0;
        r.added_mass = vec![a0];
        r.damping = vec![[[0.0; 6]; 6]];
        r.added_mass_inf = [[0.0; 6]; 6];
        r.added_mass_inf[2][2] = 500.0;
        let mut f1 = Vec::new();
        write_1(&r, 1.0, &mut f1).unwrap();
        let heave: Vec<Vec<f64>> = std::str::from_utf8(&f1)
            .unwrap()
            .lines()
            .map(|l| l.split_whitespace().map(|f| f.parse().unwrap()).collect())
            .filter(|v: &Vec<f64>| v[1] == 3.0 && v[2] == 3.0)
            .collect();
        assert_eq!(heave.len(), 2);
        assert_eq!((heave[0][0], heave[0].len()), (0.0, 4));
        assert!(close(heave[0][3], 0.5));
        assert_eq!((heave[1][0], heave[1].len()), (-1.0, 4));
        assert!(close(heave[1][3], 0.8));
    }
}
