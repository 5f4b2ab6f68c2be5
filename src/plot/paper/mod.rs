//! The paper reproduction (golden/paper/README.md): `lmp-rs plot --sweep` analyses a
//! tools/paper-sweep run and draws the paper's figures, `lmp-rs plot --accuracy` the
//! speed-versus-accuracy table of a tools/accuracy-sweep run. [`analysis`] holds the
//! numerics both use (yield point, fits, periods), `tsv` the run-index reader.

pub mod accuracy;
pub mod analysis;
pub mod sweep;
mod tsv;
