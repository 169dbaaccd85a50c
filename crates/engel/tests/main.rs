//! Integration tests of hitch-engel (one binary, modules by topic).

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
