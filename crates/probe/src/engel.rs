//! Probes of `hitch-engel`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
