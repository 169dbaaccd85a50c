//! Integration tests of hitch-trailer (one binary, modules per topic).

mod approximation;
