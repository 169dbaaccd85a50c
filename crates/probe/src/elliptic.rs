//! Probes of `hitch-elliptic`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
