//! Probes of `hitch-world`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
