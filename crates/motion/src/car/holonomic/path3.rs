//! The holonomic path in `(x, y, θ)` of the footprint centre, parametrized
//! by a weighted arc length.

use hitch_car::Pose;

/// A path of the footprint centre in `(x, y, θ)` (θ unwrapped, continuous),
/// linear between nodes, parametrized by `|Δ(x, y)| + ρ|Δθ|`.
pub(crate) struct Path3 {
    pub(crate) pts: Vec<[f64; 3]>,
    pub(crate) cum: Vec<f64>,
    pub(crate) length: f64,
}

impl Path3 {
    pub(crate) fn new(pts: Vec<[f64; 3]>, rho: f64) -> Path3 {
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            let l = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) + rho * (w[1][2] - w[0][2]).abs();
            cum.push(cum.last().copied().unwrap_or(0.0) + l);
        }
        let length = cum.last().copied().unwrap_or(0.0);
        Path3 { pts, cum, length }
    }

    /// Centre configuration at parameter `t`.
    pub(crate) fn at(&self, t: f64) -> [f64; 3] {
        let n = self.pts.len();
        if n < 2 {
            return self.pts.first().copied().unwrap_or([0.0; 3]);
        }
        let i = match self.cum.iter().position(|&c| c > t) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => n - 2,
        }
        .min(n - 2);
        let (p, q) = (self.pts[i], self.pts[i + 1]);
        let l = self.cum[i + 1] - self.cum[i];
        let u = if l > 0.0 {
            ((t - self.cum[i]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [
            p[0] + u * (q[0] - p[0]),
            p[1] + u * (q[1] - p[1]),
            p[2] + u * (q[2] - p[2]),
        ]
    }

    /// Rear-axle pose at parameter `t` for a centre offset `d`.
    pub(crate) fn pose(&self, t: f64, d: f64) -> Pose {
        let [x, y, th] = self.at(t);
        Pose::new(x - d * th.cos(), y - d * th.sin(), th).normalized()
    }
}
