//! Cusps as a driver feels them, one count for every path of the crate.
//!
//! A path is a sequence of moves, each with a direction (the sign of the
//! speed: forward `> 0`, reverse `< 0`) and a length driven. Consecutive
//! moves of one direction form a run; a run shorter than
//! [`DRIVER_MIN`] (1 mm) is not felt and is ignored; a cusp is a change of
//! direction between two felt runs. So a forward path with a `4e-15` m
//! reverse piece at its end has no cusp, and two reverse pieces of 0.6 mm
//! in a row (1.2 mm together) make two.

/// The shortest run of one direction a driver feels (metres).
pub(crate) const DRIVER_MIN: f64 = 1e-3;

/// Cusps of the moves `(direction, length)` (module docs); moves of zero
/// direction or of zero or non-finite length are skipped.
pub(crate) fn count(moves: impl IntoIterator<Item = (f64, f64)>) -> usize {
    // Runs of one direction.
    let mut runs: Vec<(bool, f64)> = Vec::new();
    for (dir, len) in moves {
        if dir.is_nan() || dir.abs() < f64::MIN_POSITIVE || !(len.is_finite() && len > 0.0) {
            continue;
        }
        let fwd = dir > 0.0;
        match runs.last_mut() {
            Some((g, l)) if *g == fwd => *l += len,
            _ => runs.push((fwd, len)),
        }
    }
    let mut last: Option<bool> = None;
    let mut n = 0;
    for (g, _) in runs.into_iter().filter(|r| r.1 >= DRIVER_MIN) {
        if last.is_some_and(|h| h != g) {
            n += 1;
        }
        last = Some(g);
    }
    n
}

#[cfg(test)]
mod tests {
    use super::count;

    #[test]
    fn runs_shorter_than_a_millimetre_are_not_felt() {
        assert_eq!(count([(1.0, 5.0), (-1.0, 4.4e-15)]), 0);
        assert_eq!(count([(1.0, 5.0), (-1.0, 5e-4), (1.0, 2.0)]), 0);
        // Two short reverse moves together are felt.
        assert_eq!(
            count([(1.0, 5.0), (-1.0, 6e-4), (-1.0, 6e-4), (1.0, 2.0)]),
            2
        );
        assert_eq!(count([(1.0, 5.0), (-1.0, 1.0), (1.0, 2.0), (0.0, 3.0)]), 2);
        assert_eq!(count([(1.0, f64::NAN), (-1.0, 1.0)]), 0);
        assert_eq!(count(std::iter::empty()), 0);
    }
}
