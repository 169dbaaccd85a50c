//! The progress bar of long runs on stderr: one line naming the planner's
//! current stage (as its progress reports name it, numbered in the order
//! they come), the fraction of that stage done, its estimated time left
//! and the time since the start. Drawn only on a terminal and only once a
//! run has taken a second; nothing is written when stderr is a file or a
//! pipe.

use std::cell::RefCell;
use std::io::IsTerminal as _;
use std::time::{Duration, Instant};

/// The bar's line: stage number and name, bar, percent of the stage,
/// its time left, the time since the start (no `pos/len` count).
const TEMPLATE: &str = "{prefix} [{bar:30}] {percent:>3} %  ETA {eta}  ({elapsed} in all)";

/// Steps of the bar within one stage.
const STEPS: u64 = 1000;

/// The bar (fed by the planners' `(stage, fraction)` reports).
pub(crate) struct Bar {
    bar: indicatif::ProgressBar,
    t0: Instant,
    enabled: bool,
    /// The current stage and its number.
    stage: RefCell<(String, usize)>,
}

impl Bar {
    /// A bar, hidden until the first report after a second; never drawn
    /// when stderr is not a terminal.
    pub(crate) fn new() -> Bar {
        Bar {
            bar: indicatif::ProgressBar::hidden(),
            t0: Instant::now(),
            enabled: std::io::stderr().is_terminal(),
            stage: RefCell::new((String::new(), 0)),
        }
    }

    /// The style: `stage 2 · shortcuts [=====>    ]  45 %  ETA 3s  (12s)`.
    fn style() -> Option<indicatif::ProgressStyle> {
        indicatif::ProgressStyle::with_template(TEMPLATE)
            .ok()
            .map(|s| s.progress_chars("=> "))
    }

    /// A report: `fraction` of `stage` done.
    pub(crate) fn report(&self, stage: &str, fraction: f64) {
        let mut cur = self.stage.borrow_mut();
        let new_stage = cur.0 != stage;
        if new_stage {
            cur.0 = stage.to_string();
            cur.1 += 1;
        }
        if !self.enabled || self.t0.elapsed() < Duration::from_secs(1) {
            return;
        }
        if self.bar.is_hidden() {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.bar.set_length(STEPS);
            if let Some(style) = Self::style() {
                self.bar.set_style(style);
            }
            self.bar.set_prefix(format!("stage {} · {}", cur.1, cur.0));
        }
        if new_stage {
            // A fresh estimate of the time left for each stage.
            self.bar.reset();
            self.bar.set_prefix(format!("stage {} · {}", cur.1, cur.0));
        }
        self.bar
            .set_position((fraction.clamp(0.0, 1.0) * STEPS as f64) as u64);
    }

    /// Clear the bar.
    pub(crate) fn done(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_are_numbered_in_order_and_the_bar_stays_quiet_off_a_terminal() {
        let b = Bar {
            enabled: false,
            ..Bar::new()
        };
        for (s, f) in [
            ("laumond", 0.0),
            ("laumond", 0.5),
            ("shortcuts", 0.1),
            ("shortcuts", 0.9),
        ] {
            b.report(s, f);
        }
        assert_eq!(*b.stage.borrow(), ("shortcuts".to_string(), 2));
        assert!(b.bar.is_hidden());
        assert!(Bar::style().is_some());
        assert!(TEMPLATE.contains("{eta}") && TEMPLATE.contains("{prefix}"));
        assert!(!TEMPLATE.contains("{pos}") && !TEMPLATE.contains("{len}"));
    }
}
