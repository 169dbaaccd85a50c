//! Integration tests of hitch-se2 (one binary, modules).

// Exact values (energy 0 of the line, signs of determinants, lengths of the
// trivial targets) are compared exactly on purpose.
#![allow(clippy::float_cmp)]

mod brute_elastica;
mod common;
mod elastica;
mod se2_exp;
mod se2_solve;
