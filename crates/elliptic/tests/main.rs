//! Integration tests of hitch-elliptic: one binary, modules per concern.

mod domain;
mod props;
mod reference;
