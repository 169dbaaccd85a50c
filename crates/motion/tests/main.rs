//! The integration tests of hitch-motion (one binary, modules).

mod car;
mod optimize;
mod optimize_fixtures;
mod hybrid;
mod png_maps;
mod trailer;
