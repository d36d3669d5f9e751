//! The hydrodynamic database file: [`HydroResults`] as self-describing, versioned JSON
//! (documented field by field in `formats/hydro.md`).
//!
//! ```text
//! {"format": "seaload-hydro", "version": 2, "index_order": "force,motion",
//!  "conventions": {…}, "units": {…},
//!  "rho": …, "g": …, …every field of HydroResults…}
//! ```
//!
//! `conventions` and `units` are descriptive strings for a human or another program; the
//! reader checks `format` and `version` and reads the [`HydroResults`] fields, checking
//! that the array sizes agree with `omega` and `heading_deg`. Version 1 (before forward
//! speed: radiation matrices in Capytaine's order `[motion][force]`, no encounter arrays)
//! is still read: its matrices are transposed and the encounter arrays filled. Version 3
//! is version 2 with `radiation_omega` (a database at speed whose radiation coefficients
//! are at the wave pairs' encounter frequencies): written only then, so that a reader of
//! version 2 cannot take those coefficients to be at `omega`.

use std::io::{Read, Write};
use std::path::Path;

use serde::Serialize;

use crate::bem::results::{ComplexArray, HydroResults};

/// The value of the `format` key.
pub const FORMAT: &str = "seaload-hydro";
/// The newest version this code writes: 3, a database at speed whose radiation
/// coefficients are on a grid of their own ([`HydroResults::radiation_omega`]); every
/// other database is written as version 2, as before. It reads versions 1 to 3.
pub const VERSION: u64 = 3;

/// The version of the file [`write`](fn@write) makes of `results`: 3 when the radiation
/// has a grid of its own, 2 otherwise.
pub fn version_of(results: &HydroResults) -> u64 {
    if results.radiation_omega.is_empty() {
        2
    } else {
        3
    }
}
/// The value of `index_order`: `[i][j]` is the force on `i` due to the motion of `j`.
pub const INDEX_ORDER: &str = "force,motion";

/// What can go wrong reading a database file.
#[derive(Debug, thiserror::Error)]
pub enum DatabaseError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The system error.
        source: std::io::Error,
    },
    /// Not valid JSON, or a field of the wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Json {
        /// The file.
        path: String,
        /// Line (1-based; 0 when unknown).
        line: usize,
        /// Column (1-based; 0 when unknown).
        column: usize,
        /// What serde_json said.
        message: String,
    },
    /// The `format` key is missing or is not `seaload-hydro`.
    #[error(
        "{path}: not a seaload hydrodynamic database (\"format\" is {found}, expected \"{FORMAT}\")"
    )]
    NotADatabase {
        /// The file.
        path: String,
        /// What was found (JSON text, `missing` when absent).
        found: String,
    },
    /// A version this code does not read.
    #[error(
        "{path}: database version {found} is not supported (this seaload reads versions 1 to {VERSION})"
    )]
    Version {
        /// The file.
        path: String,
        /// The version in the file (JSON text).
        found: String,
    },
    /// The arrays do not agree with each other.
    #[error("{path}: {message}")]
    Inconsistent {
        /// The file.
        path: String,
        /// Which array and which sizes.
        message: String,
    },
}

/// `conventions.forward_speed` of a version-3 file (the radiation on a grid of its own).
const FORWARD_SPEED_OWN_GRID: &str = "the ship moves along +x at speed_m_s; encounter_omega[w][b] = omega - k U cos(beta); added_mass[w], damping[w] and speed_terms at the encounter frequency radiation_omega[w] = encounter_omega[w][0]; added_mass_encounter[w][b], damping_encounter[w][b] at the pair's encounter frequency; excitation and rao indexed by the absolute omega, Re(X exp(-i omega_e t)) at the moving ship";

/// Descriptive strings written under `"conventions"`.
#[derive(Serialize, Clone, Copy)]
struct Conventions {
    time_dependence: &'static str,
    frame: &'static str,
    dofs: &'static str,
    rotation_center: &'static str,
    wave: &'static str,
    heading: &'static str,
    radiation_index: &'static str,
    excitation: &'static str,
    rao: &'static str,
    forward_speed: &'static str,
}

const CONVENTIONS: Conventions = Conventions {
    time_dependence: "exp(-i omega t): a complex amplitude X means Re(X exp(-i omega t)) (Capytaine's convention; WAMIT's is the complex conjugate)",
    frame: "earth frame: z up, z = 0 the calm water; x, y those of the model frame moved with the floating position",
    dofs: "surge, sway, heave, roll, pitch, yaw; rotations in rad, moments about rotation_center",
    rotation_center: "point (earth frame) about which rotations and moments are taken: the CG for a model",
    wave: "incident elevation eta = Re(a exp(i(k(x cos beta + y sin beta) - omega t))), a = 1 m, deep water k = omega^2/g",
    heading: "beta = direction of propagation, degrees from +x towards +y; 180 = head seas",
    radiation_index: "added_mass[w][i][j], damping[w][i][j]: force on dof i due to the motion of dof j (WAMIT's order; see index_order)",
    excitation: "excitation = froude_krylov + diffraction, [w][b][dof], per unit wave amplitude",
    rao: "rao[w][b][dof]: motion of the rotation centre per unit wave amplitude (m/m, rad/m)",
    forward_speed: "the ship moves along +x at speed_m_s; encounter_omega[w][b] = omega - k U cos(beta); added_mass[w], damping[w] at the encounter frequency omega[w]; added_mass_encounter[w][b], damping_encounter[w][b] at the pair's encounter frequency; excitation and rao indexed by the absolute omega, Re(X exp(-i omega_e t)) at the moving ship",
};

/// Descriptive strings written under `"units"`.
#[derive(Serialize)]
struct Units {
    rho: &'static str,
    g: &'static str,
    depth: &'static str,
    rotation_center: &'static str,
    omega: &'static str,
    wavenumber: &'static str,
    heading_deg: &'static str,
    added_mass: &'static str,
    damping: &'static str,
    excitation: &'static str,
    stiffness: &'static str,
    mass_matrix: &'static str,
    rao: &'static str,
}

const UNITS: Units = Units {
    rho: "kg/m^3",
    g: "m/s^2",
    depth: "m (null: infinite)",
    rotation_center: "m",
    omega: "rad/s",
    wavenumber: "1/m",
    heading_deg: "deg",
    added_mass: "kg, kg m, kg m^2 (translation-translation, mixed, rotation-rotation)",
    damping: "kg/s, kg m/s, kg m^2/s",
    excitation: "N/m (forces), N m/m (moments)",
    stiffness: "N/m, N/rad, N m/m, N m/rad",
    mass_matrix: "kg, kg m, kg m^2",
    rao: "m/m (translations), rad/m (rotations)",
};

#[derive(Serialize)]
struct FileOut<'a> {
    format: &'static str,
    version: u64,
    index_order: &'static str,
    conventions: Conventions,
    units: Units,
    #[serde(flatten)]
    results: &'a HydroResults,
}

/// Writes `results` as a database file (pretty JSON and a final newline) to `out`.
pub fn write(results: &HydroResults, out: &mut impl Write) -> std::io::Result<()> {
    let version = version_of(results);
    let file = FileOut {
        format: FORMAT,
        version,
        index_order: INDEX_ORDER,
        conventions: if version == 3 {
            Conventions {
                forward_speed: FORWARD_SPEED_OWN_GRID,
                ..CONVENTIONS
            }
        } else {
            CONVENTIONS
        },
        units: UNITS,
        results,
    };
    serde_json::to_writer_pretty(&mut *out, &file).map_err(std::io::Error::other)?;
    writeln!(out)
}

/// Reads a database file written by [`write`](fn@write).
pub fn read(path: &Path) -> Result<HydroResults, DatabaseError> {
    let name = path.display().to_string();
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(|source| DatabaseError::Io {
            path: name.clone(),
            source,
        })?;
    from_str(&text, &name)
}

/// Reads a database from its JSON text; `name` is the file name used in errors.
pub fn from_str(text: &str, name: &str) -> Result<HydroResults, DatabaseError> {
    let json_err = |e: serde_json::Error| DatabaseError::Json {
        path: name.to_string(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    };
    let value: serde_json::Value = serde_json::from_str(text).map_err(json_err)?;
    match value.get("format") {
        Some(serde_json::Value::String(s)) if s == FORMAT => {}
        other => {
            return Err(DatabaseError::NotADatabase {
                path: name.to_string(),
                found: other.map_or("missing".to_string(), |v| v.to_string()),
            });
        }
    }
    let version = match value.get("version") {
        Some(v) if matches!(v.as_u64(), Some(1..=VERSION)) => v.as_u64(),
        other => {
            return Err(DatabaseError::Version {
                path: name.to_string(),
                found: other.map_or("missing".to_string(), |v| v.to_string()),
            });
        }
    };
    if version != Some(1) {
        match value.get("index_order") {
            Some(serde_json::Value::String(s)) if s == INDEX_ORDER => {}
            other => {
                return Err(DatabaseError::Inconsistent {
                    path: name.to_string(),
                    message: format!(
                        "\"index_order\" is {}, expected \"{INDEX_ORDER}\"",
                        other.map_or("missing".to_string(), |v| v.to_string())
                    ),
                });
            }
        }
    }
    // Re-parse the text (not the Value) so that type errors keep their line and column.
    let mut results: HydroResults = serde_json::from_str(text).map_err(json_err)?;
    if version == Some(1) {
        // Capytaine's order [motion][force] then, zero speed, no encounter arrays
        results.transpose_radiation();
        results.speed_m_s = 0.0;
    }
    results.fill_zero_speed_encounter();
    let own_grid = !results.radiation_omega.is_empty();
    if own_grid != (version == Some(3)) {
        return Err(DatabaseError::Inconsistent {
            path: name.to_string(),
            message: if own_grid {
                format!(
                    "\"radiation_omega\" is given in a version {} file (it belongs to version 3)",
                    version.unwrap_or(0)
                )
            } else {
                "a version 3 file without \"radiation_omega\"".to_string()
            },
        });
    }
    check_sizes(&results).map_err(|message| DatabaseError::Inconsistent {
        path: name.to_string(),
        message,
    })?;
    Ok(results)
}

fn check_sizes(r: &HydroResults) -> Result<(), String> {
    let nw = r.omega.len();
    let nb = r.heading_deg.len();
    let per_w = [
        ("wavenumber", r.wavenumber.len()),
        ("added_mass", r.added_mass.len()),
        ("damping", r.damping.len()),
    ];
    for (key, n) in per_w {
        if n != nw {
            return Err(format!(
                "\"{key}\" has {n} frequencies but \"omega\" has {nw}"
            ));
        }
    }
    let per_pair = [
        (
            "encounter_omega",
            r.encounter_omega.iter().map(Vec::len).collect::<Vec<_>>(),
        ),
        (
            "added_mass_encounter",
            r.added_mass_encounter.iter().map(Vec::len).collect(),
        ),
        (
            "damping_encounter",
            r.damping_encounter.iter().map(Vec::len).collect(),
        ),
    ];
    for (key, rows) in per_pair {
        if rows.len() != nw {
            return Err(format!(
                "\"{key}\" has {} frequencies but \"omega\" has {nw}",
                rows.len()
            ));
        }
        if let Some((w, n)) = rows.iter().enumerate().find(|(_, n)| **n != nb) {
            return Err(format!(
                "\"{key}[{w}]\" has {n} headings but \"heading_deg\" has {nb}"
            ));
        }
    }
    if !r.radiation_omega.is_empty() {
        let rw = &r.radiation_omega;
        if rw.len() != nw {
            return Err(format!(
                "\"radiation_omega\" has {} frequencies but \"omega\" has {nw}",
                rw.len()
            ));
        }
        if rw.iter().any(|w| !(w.is_finite() && *w > 0.0)) || rw.windows(2).any(|p| p[1] <= p[0]) {
            return Err("\"radiation_omega\" must be positive and increasing".to_string());
        }
        if r.speed_m_s <= 0.0 {
            return Err("\"radiation_omega\" is given at zero speed".to_string());
        }
    }
    if let Some(st) = &r.speed_terms {
        for (key, n) in [
            ("speed_terms.added_mass_u0", st.added_mass_u0.len()),
            ("speed_terms.damping_u0", st.damping_u0.len()),
            ("speed_terms.added_mass_u1", st.added_mass_u1.len()),
            ("speed_terms.damping_u1", st.damping_u1.len()),
            ("speed_terms.added_mass_u2", st.added_mass_u2.len()),
            ("speed_terms.damping_u2", st.damping_u2.len()),
        ] {
            if n != nw {
                return Err(format!(
                    "\"{key}\" has {n} frequencies but \"omega\" has {nw}"
                ));
            }
        }
    }
    if !(r.speed_m_s.is_finite() && r.speed_m_s >= 0.0) {
        return Err(format!(
            "\"speed_m_s\" is {}: a speed >= 0 is expected",
            r.speed_m_s
        ));
    }
    let mut arrays: Vec<(&str, &ComplexArray)> = vec![
        ("excitation", &r.excitation),
        ("froude_krylov", &r.froude_krylov),
        ("diffraction", &r.diffraction),
    ];
    if let Some(rao) = &r.rao {
        arrays.push(("rao", rao));
    }
    for (key, a) in arrays {
        for (part, v) in [("re", &a.re), ("im", &a.im)] {
            if v.len() != nw {
                return Err(format!(
                    "\"{key}.{part}\" has {} frequencies but \"omega\" has {nw}",
                    v.len()
                ));
            }
            if let Some((w, row)) = v.iter().enumerate().find(|(_, row)| row.len() != nb) {
                return Err(format!(
                    "\"{key}.{part}[{w}]\" has {} headings but \"heading_deg\" has {nb}",
                    row.len()
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::bem::results::Hydrostatics;

    /// A small database with distinct, non-trivial numbers in every entry.
    pub(crate) fn sample() -> HydroResults {
        let omega = vec![0.0, 0.5, 1.25];
        let heading_deg = vec![180.0, 135.0];
        let nw = omega.len();
        let nb = heading_deg.len();
        let m6 = |s: f64| {
            let mut m = [[0.0; 6]; 6];
            for (i, row) in m.iter_mut().enumerate() {
                for (j, c) in row.iter_mut().enumerate() {
                    *c =
                        s * (1.0 + i as f64 + 0.37 * j as f64) * 10f64.powi((i / 3 + j / 3) as i32);
                }
            }
            m
        };
        let cplx = |s: f64| {
            let mut a = ComplexArray::zeros(nw, nb);
            for w in 0..nw {
                for b in 0..nb {
                    for j in 0..6 {
                        a.re[w][b][j] = s * (1.0 + w as f64 + 0.3 * b as f64 - 0.2 * j as f64);
                        a.im[w][b][j] = s * (0.5 - 0.7 * w as f64 + b as f64 + 0.11 * j as f64);
                    }
                }
            }
            a
        };
        let mut r = HydroResults {
            added_mass_zero: None,
            speed_m_s: 0.0,
            radiation_omega: Vec::new(),
            damping_inf: [[0.0; 6]; 6],
            encounter_omega: Vec::new(),
            added_mass_encounter: Vec::new(),
            damping_encounter: Vec::new(),
            speed_terms: None,
            rho: 1025.0,
            g: 9.81,
            depth: None,
            rotation_center: [1.0, 0.0, -0.5],
            panels: 120,
            lid_panels: 20,
            symmetry: true,
            wavenumber: omega.iter().map(|w| w * w / 9.81).collect(),
            omega,
            heading_deg,
            added_mass: (0..nw).map(|w| m6(1000.0 + w as f64)).collect(),
            damping: (0..nw).map(|w| m6(10.0 * w as f64)).collect(),
            added_mass_inf: m6(900.0),
            excitation: cplx(2.0e4),
            froude_krylov: cplx(1.5e4),
            diffraction: cplx(0.5e4),
            hydrostatics: Some(Hydrostatics {
                volume: 10.0,
                cob: [1.0, 0.0, -0.3],
                waterplane_area: 12.0,
                stiffness: m6(1.0e4),
            }),
            mass_matrix: Some(m6(1.0e4)),
            rao: Some(cplx(0.8)),
        };
        r.fill_zero_speed_encounter();
        r
    }

    #[test]
    fn write_then_read_is_identity() {
        let r = sample();
        let mut buf = Vec::new();
        write(&r, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(text.contains("\"format\": \"seaload-hydro\""));
        assert_eq!(from_str(&text, "x.json").unwrap(), r);
    }

    #[test]
    fn errors_name_the_file_and_the_problem() {
        let r = sample();
        let mut buf = Vec::new();
        write(&r, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let e = from_str(&text.replace("\"version\": 2", "\"version\": 7"), "db.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("db.json") && e.contains("version 7"), "{e}");
        let e = from_str("{\"rho\": 1}", "db.json").unwrap_err().to_string();
        assert!(e.contains("not a seaload hydrodynamic database"), "{e}");
        let e = from_str("{", "db.json").unwrap_err().to_string();
        assert!(e.starts_with("db.json:1:"), "{e}");
        let mut short = r.clone();
        short.damping.pop();
        let mut buf = Vec::new();
        write(&short, &mut buf).unwrap();
        let e = from_str(std::str::from_utf8(&buf).unwrap(), "db.json")
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"damping\" has 2 frequencies"), "{e}");
        let e = from_str(
            &text.replace(
                "\"index_order\": \"force,motion\"",
                "\"index_order\": \"motion,force\"",
            ),
            "db.json",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("index_order"), "{e}");
    }

    /// A version-1 file (Capytaine's `[motion][force]` order, no speed, no encounter
    /// arrays) reads as the same database in this version's order.
    #[test]
    fn version_one_files_are_transposed_when_read() {
        let r = sample();
        let mut old = r.clone();
        old.transpose_radiation();
        let mut value = serde_json::to_value(&old).unwrap();
        let map = value.as_object_mut().unwrap();
        for key in [
            "speed_m_s",
            "damping_inf",
            "encounter_omega",
            "added_mass_encounter",
            "damping_encounter",
        ] {
            map.remove(key);
        }
        map.insert("format".into(), FORMAT.into());
        map.insert("version".into(), 1.into());
        let back = from_str(&value.to_string(), "v1.json").unwrap();
        assert_ne!(old.added_mass[1][0][3], old.added_mass[1][3][0]);
        assert_eq!(back, r);
    }
}
