//! The work account of [`super::time_optimal`]: a [`Budget`] of model
//! integration steps, never the clock, and the caller's [`Deadline`].
//!
//! One unit is one phase of the closed-form flow of a constant control, or
//! one RK4 step of a singular arc; a run of the true simulator costs its
//! vector-field evaluations divided by 4 (an RK4 step's worth). Solvers
//! [`Work::spend`] before they integrate and stop when refused; the
//! verification of a result already paid for is [`Work::charge`]d (never
//! refused), so a refused unit never drops a computed answer.

use std::cell::Cell;

use hitch_core::{Budget, Deadline};

/// Why the account refused work.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Halt {
    /// The budget is spent.
    Budget,
    /// The caller's deadline passed.
    Deadline,
}

/// The solver's work account (shared by reference: interior mutability).
#[derive(Debug)]
pub(crate) struct Work {
    budget: Cell<Budget>,
    deadline: Deadline,
    halt: Cell<Option<Halt>>,
}

impl Work {
    /// A budget of `limit` units and the caller's deadline.
    pub(crate) fn new(limit: u64, deadline: Deadline) -> Self {
        Self {
            budget: Cell::new(Budget::new(limit)),
            deadline,
            halt: Cell::new(None),
        }
    }

    /// Spend `n` units: `false` (nothing spent, and every later call
    /// refused) once the budget cannot pay them or the deadline has passed.
    pub(crate) fn spend(&self, n: u64) -> bool {
        if self.halt.get().is_some() {
            return false;
        }
        if self.deadline.expired() {
            self.halt.set(Some(Halt::Deadline));
            return false;
        }
        let mut b = self.budget.get();
        if !b.spend(n) {
            self.halt.set(Some(Halt::Budget));
            return false;
        }
        self.budget.set(b);
        true
    }

    /// Record `n` units already spent (a verification): never refused; the
    /// budget ends exhausted if it cannot pay them.
    pub(crate) fn charge(&self, n: u64) {
        let mut b = self.budget.get();
        if !b.spend(n) {
            let left = b.left();
            b.spend(left);
            if self.halt.get().is_none() {
                self.halt.set(Some(Halt::Budget));
            }
        }
        self.budget.set(b);
    }

    /// Units spent.
    pub(crate) fn used(&self) -> u64 {
        self.budget.get().used()
    }

    /// Why work was refused, if it was.
    pub(crate) fn halted(&self) -> Option<Halt> {
        self.halt.get()
    }

    /// `true` if the deadline has passed (checked now).
    pub(crate) fn expired(&self) -> bool {
        if self.deadline.expired() {
            if self.halt.get().is_none() {
                self.halt.set(Some(Halt::Deadline));
            }
            return true;
        }
        false
    }

    /// The caller's deadline (for the solvers that check it themselves).
    pub(crate) fn deadline(&self) -> Deadline {
        self.deadline
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spending_stops_at_the_limit_and_charges_exhaust() {
        let w = Work::new(10, Deadline::none());
        assert!(w.spend(6));
        assert!(!w.spend(5));
        assert_eq!(w.used(), 6);
        assert_eq!(w.halted(), Some(Halt::Budget));
        // Refused from now on, even what would fit.
        assert!(!w.spend(1));
        let w = Work::new(10, Deadline::none());
        w.charge(25);
        assert_eq!(w.used(), 10);
        assert!(!w.spend(1));
        let w = Work::new(10, Deadline::after_secs(Some(0.0)));
        assert!(!w.spend(1));
        assert_eq!(w.halted(), Some(Halt::Deadline));
    }
}
