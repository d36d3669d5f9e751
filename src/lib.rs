//! # seaload
//!
//! seaload turns a ship's structural finite-element deck (Nastran BDF or Abaqus INP)
//! into seakeeping load cases for that same deck, following Tuitman, Sireta, Malenica and
//! Bosman (ISOPE 2009): the same mesh and the same masses are used for the loads and for
//! the accelerations, so the loads balance by construction.
//!
//! ## The pipeline
//!
//! ```text
//! deck ──read──▶ Model ──mass──▶ MassModel ──▶ hull ──▶ balance ──▶ hydro mesh ──▶ BEM
//!      ──▶ pressure transfer ──▶ time domain ──▶ events ──▶ load decks ──▶ check
//! ```
//!
//! This version holds the first stages: [`bdf`] and [`inp`] read Nastran bulk data and
//! Abaqus/CalculiX input into the format-neutral [`model::Model`] and write it back
//! ([`deck`] picks the format by extension); [`model::mass`] builds the nodal-mass model
//! and its rigid-body properties; [`fixture`] generates parametric ship decks. [`hull`]
//! selects and orients the outer shell and puts Gauss points on it; [`hydrostatics`]
//! clips a hull surface at the calm water (or a wave surface), integrates volume, centre
//! of buoyancy, waterplane and the 6×6 hydrostatic stiffness, and finds the still-water
//! balance; [`hydromesh`] builds the hydrodynamic panel mesh from transverse sections of
//! the hull at its floating position (earth frame) and reads and writes mesh files (GDF,
//! Nemoh, STL); [`bem`] solves the linear radiation/diffraction problem on a panel mesh
//! (added mass, damping, excitation, RAOs, field pressures); [`transfer`] evaluates the
//! solution's pressures at the wetted FEM Gauss points and integrates them into nodal
//! force coefficients per mode, frequency and heading (and the rigid-body coefficients of
//! the FEM mesh, to compare with the hydro mesh's); [`loads`] builds balanced
//! load cases, chooses a determinate support, writes load decks and checks any deck's
//! equilibrium; [`report`] writes files for viewing (`hull.vtu`, `mesh.vtu`). Modules
//! depend one way: [`units`], [`source`] → [`model`] → ([`bdf`], [`inp`]) → [`hull`] →
//! [`hydrostatics`] → [`hydromesh`] → [`bem`] → [`transfer`] → [`timedomain`] → [`loads`] →
//! [`report`] → [`pipeline`] → `cli` (in the binary) and the Python module (python/, a
//! crate of its own over [`pipeline`]). Nothing in the library prints. [`cancel`] holds
//! the stop flag the long kernels look at, so that a caller can stop a run within a
//! stage.
//!
//! For the time domain: [`waves`] holds spectra, wave trains and the incident-wave
//! elevation, pressure and kinematics (with phase recurrences for many points and steps);
//! [`radiation`] holds retardation functions (Ogilvie), the convolution of the radiation
//! memory and its state-space identification (Perez and Fossen); [`timedomain`] solves
//! Cummins' equation with RK4, nonlinear Froude–Krylov and hydrostatic pressure on the
//! FEM outer shell's Gauss points (or any integration surface) and linear radiation and
//! diffraction from [`timedomain::LinearHydro`], and writes the time series.
//!
//! From the time series to load cases: [`loads::events`] selects instants (extremes of
//! the sectional vertical bending moment or shear force, heave force, pitch moment,
//! relative motion, or given times, spaced); [`loads::hydro_case`] builds the balanced
//! load case at an instant from nodal Froude–Krylov and hydrostatic forces on the hull's
//! Gauss points, optional nodal diffraction, radiation and A∞ forces from
//! [`transfer::NodalCoefficients`] ([`transfer::reconstruct`]), the d'Alembert loads of
//! the solved rigid-body acceleration and gravity; [`loads::sections`] gives the shear
//! forces and bending and torsional moments along the hull.
//!
//! The whole job is [`pipeline`]: a [`pipeline::Job`] (a configuration checked in
//! full) run by [`pipeline::Pipeline::run`] up to any [`pipeline::Stage`], each stage's
//! output a typed value in the [`pipeline::RunOutcome`], the files into an
//! [`pipeline::OutputSink`] (a folder, memory, nowhere), the BEM database and the transfer
//! in a [`pipeline::Cache`] by content hash, progress and warnings to a
//! [`pipeline::Reporter`]. `seaload run`, `simulate` and `loads` are this call:
//!
//! ```no_run
//! use seaload::pipeline::{Job, MemorySink, Pipeline, RunContext, Silent, Stage};
//!
//! let job = Job::builtin(RunContext::from_process());
//! let mut pipeline = Pipeline::new(MemorySink::default());
//! let outcome = pipeline.run(&job, Stage::Check, &mut Silent)?;
//! for case in &outcome.check.as_ref().expect("ran to the check").cases {
//!     println!("{} case {}: imbalance {:.1e}", case.deck, case.id, case.imbalance);
//! }
//! # Ok::<(), seaload::pipeline::PipelineError>(())
//! ```
//!
//! `examples/barge_loads.rs` runs the barge fixture this way.
//!
//! ## Conventions (used everywhere in seaload)
//!
//! - **Units.** SI inside the library: m, kg, s, N, Pa, rad (angles in decks stay in
//!   degrees where the card says degrees). A deck declares its unit system
//!   ([`units::UnitSystem`], `--units`, default `m-kg-s`); values are converted when
//!   read and converted back when written. Nastran's `PARAM,WTMASS` scales every mass
//!   input (density, CONM2, NSM) and is honoured. JSON output is SI.
//! - **Frames.** The model frame is the deck's basic frame. Default ship axes: x
//!   forward, y to port, z up. The earth frame has z up and z = 0 on the calm water. The
//!   body frame is the model frame moving with the ship; rigid-body quantities are taken
//!   about the centre of gravity. Variables carry their frame in their name
//!   (`cg_model`, `force_body`).
//! - **Floating position**: a rigid transformation model → earth given by sinkage, heel
//!   (about x, positive starboard down) and trim (about y, positive bow down).
//! - **Time dependence** `exp(−iωt)`: a complex amplitude X means `Re(X e^{−iωt})`.
//! - **Waves.** Heading β is the direction of propagation from +x towards +y; β = 180°
//!   is head seas for a ship with its bow at +x. `η = Re(a e^{i(k(x cos β + y sin β) − ωt)})`,
//!   deep water `k = ω²/g`.
//! - **Rigid-body modes**: surge, sway, heave, roll, pitch, yaw, about the CG unless a
//!   rotation centre is given. Excitation is per unit wave amplitude.
//! - **Normals** of the hull and of the hydro mesh point out of the ship, into the water.
//! - **Pressure** is positive in compression; the force on the hull is `F = −∫ p n dS`.
//! - **Inertia tensors** have a positive diagonal and products with the minus sign
//!   (`I_xy = −Σ m x y`).
#![deny(missing_docs)]
// numerical kernels index several arrays with one counter: clearer than zipped iterators
#![allow(clippy::needless_range_loop)]

pub mod bdf;
pub mod bem;
pub mod cancel;
pub mod deck;
pub mod fixture;
pub mod hull;
pub mod hydromesh;
pub mod hydrostatics;
pub mod inp;
pub mod loads;
pub mod model;
pub mod pipeline;
pub mod radiation;
pub mod report;
pub mod source;
pub mod timedomain;
pub mod transfer;
pub mod units;
pub mod waves;
