//! Integration tests of hitch-trailer: one binary, one module per topic.

mod approximation;
mod brackets;
mod geometry;
mod inputs;
mod paper;
mod reparking;
mod simulate;
mod symmetry;
