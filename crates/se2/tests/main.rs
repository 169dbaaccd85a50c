//! Integration tests of hitch-se2 (one binary, modules).

mod brute_elastica;
mod common;
mod elastica;
mod se2_exp;
mod se2_solve;
