//! The integration tests of hitch-world (one binary, modules).

mod geometry;
mod index;
mod limits;
mod scenario_errors;
