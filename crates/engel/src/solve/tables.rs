//! The precomputed tables of the solver: the table of starts
//! ([`super::table`]) and the table of elliptic starts
//! ([`super::elliptic`]).

use super::elliptic::{ETable, build_etable};
use super::table::{Table, build_table};

/// Both tables of the solver.
pub(super) struct Tables {
    /// The covector-chart starts.
    pub(super) starts: Table,
    /// The elliptic-chart starts.
    pub(super) elliptic: ETable,
}

impl Tables {
    /// Build both, each on plain scoped threads (never on rayon's pool:
    /// see [`super::table::build_map`]).
    pub(super) fn build() -> Self {
        Tables {
            starts: build_table(),
            elliptic: build_etable(),
        }
    }
}
