//! The integration tests of hitch-world (one binary, modules).

mod geometry;
mod png_maps;
mod scenario_errors;
mod scenarios;
mod trailer;
mod trailer_check;
