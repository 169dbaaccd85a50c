//! Sampled controls and path (the JSON contract of `hitch park`).

use serde::{Deserialize, Serialize};

/// Sampled controls and path of a plan (the JSON contract of `hitch park`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    /// Times; a switching time appears twice (value before, value after).
    pub t: Vec<f64>,
    /// `u₁(t)`.
    pub u1: Vec<f64>,
    /// `u₂(t)`.
    pub u2: Vec<f64>,
    /// `(t, x, y, θ, φ)` at the same times.
    pub path: Vec<[f64; 5]>,
}
