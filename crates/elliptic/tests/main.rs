//! Integration tests of hitch-elliptic: one binary, modules per concern.

mod props;
mod reference;
