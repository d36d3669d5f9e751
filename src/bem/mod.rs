//! Boundary-element method for the linear radiation/diffraction problem (DESIGN.md §5).
//!
//! - [`panel`]: flat constant-strength panels; [`mesh`]: hull, lid and symmetry.
//! - [`green`]: Rankine integrals over panels and the deep-water wave term;
//!   [`kernel`]: the wave term behind a trait (a second Green function plugs in there)
//!   and the integration of its free-surface logarithm.
//! - [`assembly`]: the influence matrices (ω-independent Rankine parts cached).
//! - [`solve`]: LU per frequency for every right-hand side, symmetry, lid, A(∞), RAOs;
//!   [`gmres`]: the iterative solve that replaces the LU on large systems.
//! - [`results`]: the database type (DESIGN.md §4 keys); [`database`]: its versioned
//!   file (formats/hydro.md); [`wamit`]: WAMIT `.1`/`.3`/`.4` export and import; [`field`]: potential and
//!   pressure anywhere in the fluid; [`checks`]: warnings before a solve.
//!
//! Typical use:
//!
//! ```no_run
//! use seaload::bem::{mesh::BemMesh, solve::{solve, SolveOptions}};
//! # let panels = Vec::new();
//! let mesh = BemMesh::new(panels).detect_symmetry(1e-6);
//! let options = SolveOptions { omegas: vec![0.5, 1.0], ..SolveOptions::default() };
//! let solution = solve(&mesh, &options, None, &|_done, _total| {}).unwrap();
//! println!("{:?}", solution.results.added_mass[0]);
//! ```

pub mod assembly;
pub mod checks;
pub mod cpu;
pub mod database;
pub mod field;
pub mod gmres;
pub mod green;
pub mod kernel;
pub mod mesh;
pub mod panel;
pub mod results;
pub mod solve;
pub mod wamit;
