//! Support code shared by the integration tests (`mod support;` in a test file).
//!
//! Each test binary that declares `mod support;` compiles all of it but uses only a part,
//! hence the `dead_code` allowance.
#![allow(dead_code)]

pub mod hydro_run;
pub mod mesh;
pub mod solvers;
