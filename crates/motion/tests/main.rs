//! The integration tests of hitch-motion (one binary, modules).

mod car;
mod png_maps;
mod trailer;
