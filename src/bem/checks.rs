//! Physics and mesh checks made before a solve, returned as warnings (the library never
//! prints; the caller shows them). What the solver cannot take at all (panels above the
//! water, repeated panels) is refused instead: [`crate::bem::mesh::mesh_defects`].

use std::collections::HashMap;
use std::fmt;

use crate::bem::mesh::{BemMesh, Symmetry};
use crate::bem::solve::SolveOptions;

/// A reason to doubt the results of a solve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Warning {
    /// Panels larger than an eighth of the shortest wavelength: the largest panel radius
    /// (m) against `λ/8` (m) at the highest frequency (rad/s).
    PanelsTooLarge {
        /// Largest panel radius (centroid to farthest vertex, m).
        max_radius: f64,
        /// `λ/8 = π/(4k)` at the highest frequency (m), `k = ω²/g` in deep water, `k₀` of
        /// `ω² = g k₀ tanh k₀h` in finite depth.
        eighth_wavelength: f64,
        /// The highest frequency (rad/s).
        omega: f64,
    },
    /// The volume enclosed by the hull and the waterplane, `V = Σ z n_z A`, is not
    /// positive: normals point into the body.
    NonPositiveVolume {
        /// The signed volume (m³).
        volume: f64,
    },
    /// Neighbouring panels run along a shared edge in the same direction: their normals
    /// disagree.
    InconsistentNormals {
        /// Number of edges shared by two panels with the same direction.
        edges: usize,
    },
    /// At forward speed, wave pairs whose `τ = U ω_e / g` lies near 1/4, where the group
    /// velocity of the waves the ship makes at ω_e equals its speed, whatever the
    /// incident heading (head-sea pairs reach it at low frequency too): the
    /// encounter-frequency approach, which uses the zero-speed Green function, is least
    /// reliable there.
    NearQuarterTau {
        /// The pairs `(ω rad/s, heading deg, τ)`, at most ten.
        pairs: Vec<(f64, f64, f64)>,
        /// How many pairs in all.
        count: usize,
    },
    /// The dense matrices need more memory than allowed.
    NotEnoughMemory {
        /// Bytes needed by the system matrices.
        needed: u64,
        /// The limit given in the options.
        limit: u64,
    },
}

impl Warning {
    /// A short machine-readable name (`panels_too_large`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Warning::PanelsTooLarge { .. } => "panels_too_large",
            Warning::NonPositiveVolume { .. } => "non_positive_volume",
            Warning::InconsistentNormals { .. } => "inconsistent_normals",
            Warning::NotEnoughMemory { .. } => "not_enough_memory",
            Warning::NearQuarterTau { .. } => "near_quarter_tau",
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::PanelsTooLarge {
                max_radius,
                eighth_wavelength,
                omega,
            } => write!(
                f,
                "largest panel radius {max_radius:.3} m exceeds wavelength/8 = {eighth_wavelength:.3} m at omega = {omega} rad/s"
            ),
            Warning::NonPositiveVolume { volume } => write!(
                f,
                "the hull encloses a volume of {volume:.3e} m^3: normals should point out of the body"
            ),
            Warning::InconsistentNormals { edges } => {
                write!(
                    f,
                    "{edges} shared edges have neighbours with opposite normals"
                )
            }
            Warning::NearQuarterTau { pairs, count } => {
                write!(
                    f,
                    "{count} wave pairs have tau = U omega_e / g within 0.05 of 1/4 (the waves the moving hull makes at omega_e stop travelling ahead of it; the encounter-frequency approach is least reliable there):"
                )?;
                for (w, b, tau) in pairs {
                    write!(f, " omega {w} rad/s heading {b} deg (tau {tau:.3});")?;
                }
                if *count > pairs.len() {
                    write!(f, " ...")?;
                }
                Ok(())
            }
            Warning::NotEnoughMemory { needed, limit } => write!(
                f,
                "the dense BEM matrices need {needed} bytes, more than the {limit} allowed"
            ),
        }
    }
}

/// Run every check on `mesh` for the frequencies of `options`; `system_bytes` is the
/// memory the system matrices need.
pub fn check(mesh: &BemMesh, options: &SolveOptions, system_bytes: u64) -> Vec<Warning> {
    let mut out = Vec::new();
    let all: Vec<_> = mesh.hull.iter().chain(&mesh.lid).collect();
    let max_radius = all.iter().map(|p| p.radius).fold(0.0, f64::max);
    let u = options.speed_m_s;
    let wavenumber = |omega: f64| {
        let nu = omega * omega / options.g;
        match options.depth {
            Some(h) if h.is_finite() && h > 0.0 => {
                crate::bem::green::finite_depth::wavenumber(nu, h).max(nu)
            }
            _ => nu,
        }
    };
    // at speed the Green function's waves are those of the encounter frequencies
    let encounter: Vec<(f64, f64, f64)> = options
        .omegas
        .iter()
        .flat_map(|&w| {
            options.headings_deg.iter().map(move |&b| {
                let we = crate::bem::solve::encounter_omega(w, wavenumber(w), u, b.to_radians());
                (w, b, we)
            })
        })
        .collect();
    if u > 0.0 {
        let near: Vec<(f64, f64, f64)> = encounter
            .iter()
            .map(|&(w, b, we)| (w, b, u * we / options.g))
            .filter(|&(_, _, tau)| (tau - 0.25).abs() < 0.05)
            .collect();
        if !near.is_empty() {
            out.push(Warning::NearQuarterTau {
                count: near.len(),
                pairs: near.into_iter().take(10).collect(),
            });
        }
    }
    let highest = if u > 0.0 {
        encounter
            .iter()
            .map(|&(w, _, we)| we.abs().max(w))
            .reduce(f64::max)
    } else {
        options.omegas.iter().copied().reduce(f64::max)
    };
    if let Some(omega) = highest
        && omega > 0.0
    {
        // λ/8 = π/(4k): deep water k = ω²/g, finite depth the (larger) k₀ of
        // ω² = g k₀ tanh k₀h
        let nu = omega * omega / options.g;
        let k = match options.depth {
            Some(h) if h.is_finite() && h > 0.0 => {
                crate::bem::green::finite_depth::wavenumber(nu, h).max(nu)
            }
            _ => nu,
        };
        let eighth = std::f64::consts::PI / (4.0 * k);
        if max_radius > eighth {
            out.push(Warning::PanelsTooLarge {
                max_radius,
                eighth_wavelength: eighth,
                omega,
            });
        }
    }
    let scale = max_radius.max(1e-300);
    let factor = if mesh.symmetry == Symmetry::PortStarboard {
        2.0
    } else {
        1.0
    };
    let volume: f64 = factor
        * mesh
            .hull
            .iter()
            .map(|p| p.centroid.z * p.normal.z * p.area)
            .sum::<f64>();
    if volume <= 0.0 {
        out.push(Warning::NonPositiveVolume { volume });
    }
    let edges = same_direction_edges(&mesh.hull, 1e-6 * scale);
    if edges > 0 {
        out.push(Warning::InconsistentNormals { edges });
    }
    if system_bytes > options.memory_limit_bytes {
        out.push(Warning::NotEnoughMemory {
            needed: system_bytes,
            limit: options.memory_limit_bytes,
        });
    }
    out
}

/// Number of directed edges that occur more than once (two neighbours traversing their
/// shared edge the same way).
fn same_direction_edges(panels: &[crate::bem::panel::Panel], tol: f64) -> usize {
    let key = |p: &nalgebra::Point3<f64>| {
        (
            (p.x / tol).round() as i64,
            (p.y / tol).round() as i64,
            (p.z / tol).round() as i64,
        )
    };
    let mut count: HashMap<_, usize> = HashMap::new();
    for p in panels {
        let v = p.vertices();
        for i in 0..v.len() {
            let a = key(&v[i]);
            let b = key(&v[(i + 1) % v.len()]);
            if a != b {
                *count.entry((a, b)).or_default() += 1;
            }
        }
    }
    count.values().filter(|&&c| c > 1).count()
}
