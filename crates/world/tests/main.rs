//! The integration tests of hitch-world (one binary, modules).

mod geometry;
mod scenario_errors;
