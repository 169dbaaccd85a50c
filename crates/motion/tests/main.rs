//! The integration tests of hitch-motion (one binary, modules).

mod car;
mod hybrid;
mod png_maps;
mod trailer;
