//! Test material shared with the `hitch paper` command, the bench and
//! `hitch-probe` (each file is self-contained and included by `#[path]`):
//! the paper's examples and its table live with `hitch paper`
//! (`src/cli/paper/`), the seeded queries here.

#[path = "../../../../src/cli/paper/paper_examples.rs"]
pub(crate) mod paper_examples;
#[path = "../../../../src/cli/paper/paper_table.rs"]
pub(crate) mod paper_table;
pub(crate) mod random_queries;
