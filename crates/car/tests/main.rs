//! The one integration-test binary of hitch-car.

// The identity has length exactly 0: exact comparisons are the point there.
#![allow(clippy::float_cmp)]

mod common;
mod dubins;
mod errors;
mod markov;
mod oracle;
mod props;
mod reeds_shepp;
