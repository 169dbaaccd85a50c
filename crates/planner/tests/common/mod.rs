//! Test material shared with the `hitch paper` command and `hitch-probe`
//! (each file is self-contained and included there by `#[path]`).

pub(crate) mod paper_examples;
pub(crate) mod paper_table;
pub(crate) mod random_queries;
