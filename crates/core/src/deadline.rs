//! The one notion of "stop": a user's wall-clock limit and counted work.
//!
//! hitch's algorithms decide only on counts of work ([`Budget`]: iterations,
//! expansions, steering calls), so the same input and seed give the same
//! result on any machine and under any load. The one clock is the user's
//! time limit, a [`Deadline`]: when it passes, a search stops and says so
//! (an error or a typed stop reason), it never switches to another method.
//!
//! ```
//! use hitch_core::{Budget, Deadline};
//! use std::time::Duration;
//! let none = Deadline::none();
//! assert!(!none.expired());
//! let soon = Deadline::after(Duration::from_secs(3600));
//! assert!(!soon.expired() && soon.remaining().is_some());
//! let mut work = Budget::new(2);
//! assert!(work.spend(1) && work.spend(1) && !work.spend(1));
//! ```

use std::time::{Duration, Instant};

/// A wall-clock limit set by the user, or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Deadline(Option<Instant>);

impl Deadline {
    /// No limit: [`Deadline::expired`] is always `false`.
    pub const fn none() -> Self {
        Deadline(None)
    }

    /// The limit `limit` from now. A limit too large to represent is no
    /// limit.
    pub fn after(limit: Duration) -> Self {
        Deadline(Instant::now().checked_add(limit))
    }

    /// The limit `seconds` from now. `None` or `+∞` is no limit; `0`, a
    /// negative value or NaN is a limit that has already passed (callers
    /// that must reject such input check it at their boundary).
    pub fn after_secs(seconds: Option<f64>) -> Self {
        match seconds {
            None => Deadline(None),
            Some(s) if s == f64::INFINITY => Deadline(None),
            Some(s) if s.is_finite() && s > 0.0 => {
                Deadline::after(Duration::try_from_secs_f64(s).unwrap_or(Duration::MAX))
            }
            Some(_) => Deadline(Some(Instant::now())),
        }
    }

    /// The limit at `instant`.
    pub const fn at(instant: Instant) -> Self {
        Deadline(Some(instant))
    }

    /// The instant of the limit, if any.
    pub const fn instant(self) -> Option<Instant> {
        self.0
    }

    /// `true` if there is a limit.
    pub const fn is_set(self) -> bool {
        self.0.is_some()
    }

    /// `true` once the limit has passed.
    #[inline]
    pub fn expired(self) -> bool {
        self.0.is_some_and(|t| Instant::now() >= t)
    }

    /// Time left (zero once passed), or `None` without a limit.
    pub fn remaining(self) -> Option<Duration> {
        self.0.map(|t| t.saturating_duration_since(Instant::now()))
    }

    /// The earlier of two deadlines.
    pub fn min(self, other: Deadline) -> Deadline {
        match (self.0, other.0) {
            (Some(a), Some(b)) => Deadline(Some(a.min(b))),
            (a, b) => Deadline(a.or(b)),
        }
    }
}

/// A count of work units that may be spent (iterations, expansions,
/// steering calls): the budget every cascade decision is made on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    limit: u64,
    used: u64,
}

impl Budget {
    /// A budget of `limit` units.
    pub const fn new(limit: u64) -> Self {
        Budget { limit, used: 0 }
    }

    /// No limit.
    pub const fn unlimited() -> Self {
        Budget::new(u64::MAX)
    }

    /// Spend `n` units; `false` (and nothing spent) if fewer than `n` are
    /// left.
    #[inline]
    pub fn spend(&mut self, n: u64) -> bool {
        match self.used.checked_add(n) {
            Some(u) if u <= self.limit => {
                self.used = u;
                true
            }
            _ => false,
        }
    }

    /// Units spent so far.
    pub const fn used(&self) -> u64 {
        self.used
    }

    /// Units left.
    pub const fn left(&self) -> u64 {
        self.limit - self.used
    }

    /// `true` once every unit is spent.
    pub const fn exhausted(&self) -> bool {
        self.used >= self.limit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds() {
        assert!(!Deadline::after_secs(None).is_set());
        assert!(!Deadline::after_secs(Some(f64::INFINITY)).is_set());
        assert!(Deadline::after_secs(Some(0.0)).expired());
        assert!(Deadline::after_secs(Some(-1.0)).expired());
        assert!(Deadline::after_secs(Some(f64::NAN)).expired());
        assert!(!Deadline::after_secs(Some(1e300)).expired());
        let a = Deadline::after_secs(Some(10.0));
        assert_eq!(a.min(Deadline::none()), a);
        assert_eq!(Deadline::none().min(a), a);
    }

    #[test]
    fn budget() {
        let mut b = Budget::new(3);
        assert!(b.spend(2));
        assert!(!b.spend(2));
        assert_eq!(b.used(), 2);
        assert_eq!(b.left(), 1);
        assert!(b.spend(1) && b.exhausted());
        assert!(Budget::unlimited().spend(u64::MAX));
    }
}
