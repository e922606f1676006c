//! Writing results: particle frames (VTU + PVD index, or CSV), probe CSVs and `summary.json`.
//! Every file is written to a temporary name and renamed, so no partial file has a final name.

pub mod checkpoint;
pub mod export;
pub mod files;
pub mod frames;
pub mod read;

pub use export::{ExportPlugin, Summary, write_final_outputs};
