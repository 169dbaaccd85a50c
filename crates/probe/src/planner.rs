//! Probes of `hitch-planner`.

use crate::Probe;

pub(crate) fn probes() -> Vec<Probe> {
    vec![]
}
