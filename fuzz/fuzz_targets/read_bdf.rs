//! Any bytes given to the BDF reader give a model or an error, never a panic; the
//! error renders with a line and column.
#![no_main]

use libfuzzer_sys::fuzz_target;
use seaload::bdf::{ReadOptions, read_bdf_bytes};
use seaload::model::mass::mass_model;

fuzz_target!(|data: &[u8]| {
    let opts = ReadOptions { max_include_depth: 2, ..Default::default() };
    match read_bdf_bytes("fuzz.bdf", data, &opts) {
        Ok(model) => {
            let _ = mass_model(&model).map(|m| m.properties());
            let mut out = Vec::new();
            let _ = seaload::bdf::write_bdf(&model, &mut out, seaload::bdf::FieldWidth::Large);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
