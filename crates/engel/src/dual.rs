//! Forward-mode dual numbers with three partials (used for the Jacobian of
//! the unit-time exponential map in the normalized chart (θ, ĉ, α̂)).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value with its gradient with respect to three inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct D {
    pub(crate) v: f64,
    pub(crate) d: [f64; 3],
}

impl D {
    pub(crate) const fn cst(v: f64) -> Self {
        Self { v, d: [0.0; 3] }
    }
    pub(crate) const fn var(v: f64, i: usize) -> Self {
        let mut d = [0.0; 3];
        d[i] = 1.0;
        Self { v, d }
    }
    /// f(self) with f' = `der`.
    #[inline]
    pub(crate) fn chain(self, v: f64, der: f64) -> Self {
        Self {
            v,
            d: [self.d[0] * der, self.d[1] * der, self.d[2] * der],
        }
    }
    /// A value with partials `du` along `u` and `dm` along `m`.
    #[inline]
    pub(crate) fn lift2(v: f64, u: D, du: f64, m: D, dm: f64) -> Self {
        Self {
            v,
            d: [
                u.d[0] * du + m.d[0] * dm,
                u.d[1] * du + m.d[1] * dm,
                u.d[2] * du + m.d[2] * dm,
            ],
        }
    }
    #[inline]
    pub(crate) fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline]
    pub(crate) fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    /// atan2(self, x).
    #[inline]
    pub(crate) fn atan2(self, x: D) -> Self {
        let y = self;
        let r2 = y.v * y.v + x.v * x.v;
        let v = y.v.atan2(x.v);
        let a = x.v / r2;
        let b = -y.v / r2;
        Self {
            v,
            d: [
                a * y.d[0] + b * x.d[0],
                a * y.d[1] + b * x.d[1],
                a * y.d[2] + b * x.d[2],
            ],
        }
    }
}

impl Add for D {
    type Output = D;
    #[inline]
    fn add(self, o: D) -> D {
        D {
            v: self.v + o.v,
            d: [self.d[0] + o.d[0], self.d[1] + o.d[1], self.d[2] + o.d[2]],
        }
    }
}
impl Sub for D {
    type Output = D;
    #[inline]
    fn sub(self, o: D) -> D {
        D {
            v: self.v - o.v,
            d: [self.d[0] - o.d[0], self.d[1] - o.d[1], self.d[2] - o.d[2]],
        }
    }
}
impl Mul for D {
    type Output = D;
    #[inline]
    fn mul(self, o: D) -> D {
        D {
            v: self.v * o.v,
            d: [
                self.d[0] * o.v + self.v * o.d[0],
                self.d[1] * o.v + self.v * o.d[1],
                self.d[2] * o.v + self.v * o.d[2],
            ],
        }
    }
}
impl Div for D {
    type Output = D;
    #[inline]
    fn div(self, o: D) -> D {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        D {
            v,
            d: [
                (self.d[0] - v * o.d[0]) * inv,
                (self.d[1] - v * o.d[1]) * inv,
                (self.d[2] - v * o.d[2]) * inv,
            ],
        }
    }
}
impl Neg for D {
    type Output = D;
    #[inline]
    fn neg(self) -> D {
        D {
            v: -self.v,
            d: [-self.d[0], -self.d[1], -self.d[2]],
        }
    }
}
impl Add<f64> for D {
    type Output = D;
    #[inline]
    fn add(self, o: f64) -> D {
        D {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Sub<f64> for D {
    type Output = D;
    #[inline]
    fn sub(self, o: f64) -> D {
        D {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl Mul<f64> for D {
    type Output = D;
    #[inline]
    fn mul(self, o: f64) -> D {
        D {
            v: self.v * o,
            d: [self.d[0] * o, self.d[1] * o, self.d[2] * o],
        }
    }
}
impl Mul<D> for f64 {
    type Output = D;
    #[inline]
    fn mul(self, o: D) -> D {
        o * self
    }
}
impl Div<f64> for D {
    type Output = D;
    #[inline]
    fn div(self, o: f64) -> D {
        self * (1.0 / o)
    }
}
