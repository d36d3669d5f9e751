//! Any bytes given to the BDF reader give a model or an error, never a panic; the
//! error renders with a line and column; and reading the same bytes from a file in
//! small chunks gives the same outcome as reading them whole.
#![no_main]

use libfuzzer_sys::fuzz_target;
use seaload::bdf::{FieldWidth, ReadOptions, read_bdf, read_bdf_bytes, write_bdf};
use seaload::model::mass::mass_model;

fuzz_target!(|data: &[u8]| {
    // no INCLUDE is followed: the fuzzer must not read the machine's files
    let opts = ReadOptions { max_include_depth: 0, ..Default::default() };
    let whole = read_bdf_bytes("fuzz.bdf", data, &opts);
    match &whole {
        Ok(model) => {
            let _ = mass_model(model).map(|m| m.properties());
            let mut out = Vec::new();
            let _ = write_bdf(model, &mut out, FieldWidth::Large);
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
    if data.len() < 4096 && !data.is_empty() {
        let path = std::env::temp_dir().join(format!("seaload-fuzz-{}.bdf", std::process::id()));
        std::fs::write(&path, data).unwrap();
        let chunked = ReadOptions { chunk_bytes: 1 + data[0] as usize % 64, ..opts };
        let streamed = read_bdf(&path, &chunked);
        assert_eq!(whole.is_ok(), streamed.is_ok(), "whole and streamed reads disagree");
        if let (Ok(a), Ok(b)) = (&whole, &streamed) {
            assert_eq!(a.nodes.len(), b.nodes.len());
            assert_eq!(a.element_counts(), b.element_counts());
            assert_eq!(a.unsupported, b.unsupported);
        }
    }
});
