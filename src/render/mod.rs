//! The output layer beside the driver: what lgnc puts on disk.
//!
//! [`mod@write`] is the one way every command writes a file (`-o`, `--csv`,
//! `--plot`, `--svg`, `fmt`, `report`, `export`, `merge`, `sim -o DIR`):
//! bytes and a path → the file in place, or a [`write::WriteError`] naming
//! the path, with nothing half-written and no temporary file left behind.
//! Numeric modules produce text; they never import this module.

pub mod axis;
pub mod bode;
pub mod bode_data;
pub mod chapter4;
pub mod chart;
pub mod contour;
pub mod frf;
pub mod html;
pub mod json;
pub mod landing;
pub mod mode_shape;
pub mod participation;
pub mod sim;
pub mod svg;
pub mod tables;
pub mod write;

pub use write::{write_file, write_files, Journal, WriteError};
