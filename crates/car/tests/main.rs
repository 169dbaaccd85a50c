//! The one integration-test binary of hitch-car.

mod common;
mod dubins;
mod errors;
mod markov;
mod oracle;
mod props;
mod reeds_shepp;
