//! The integration tests of hitch-motion (one binary, modules).

mod car;
mod car_auto;
mod hybrid;
mod optimize;
mod optimize_fixtures;
mod png_maps;
mod trailer;
mod trailer_optimize;
mod truck;
