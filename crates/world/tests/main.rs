//! The integration tests of hitch-world (one binary, modules).

mod geometry;
mod index;
mod limits;
mod ros_maps;
mod scenario_errors;
