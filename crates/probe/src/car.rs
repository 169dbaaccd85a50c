//! Probes of `hitch-car`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
