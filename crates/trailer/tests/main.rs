//! Integration tests of hitch-trailer: one binary, one module per topic.

mod approximation;
mod brackets;
mod geometry;
mod inputs;
mod paper;
mod simulate;
mod symmetry;
