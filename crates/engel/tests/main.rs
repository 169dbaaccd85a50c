//! Integration tests of hitch-engel (one binary, modules by topic).

// The helpers are `pub` so that `hitch-probe` can include `common.rs` as
// it is; a few tests compare exact values (the origin, length 0) on purpose.
#![allow(unreachable_pub, clippy::float_cmp)]

mod common;
mod exp_ode;
mod figure_eight;
mod maxwell;
mod multiscale;
mod near_line;
mod optimality;
mod partners;
mod roundtrip;
mod special;
