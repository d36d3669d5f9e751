//! Nastran bulk data: reader and writer.
//!
//! See `formats/bdf.md` for what is read and written, card by card.

pub mod card;
pub mod cards;
pub mod lexer;
pub mod number;
pub mod reader;
pub mod writer;

pub use reader::{ReadOptions, read_bdf, read_bdf_bytes};
pub use writer::{FieldWidth, write_bdf};
