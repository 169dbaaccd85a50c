//! Probes of `hitch-se2`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
