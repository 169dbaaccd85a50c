//! The domain of the second-kind chart (`docs/math/trailer.md#the-second-kind-chart`):
//! where its coordinates exist the answer reproduces the pose; elsewhere the
//! chart answers `OutsideChart` with the point where the inverse of `Ψ`
//! stops and `det DΨ` there.

use hitch_trailer::coords::SecondKindFrame;
use hitch_trailer::{TrailerError, TrailerPose, TrailerRobot};

/// `(l_r, l_t, q₀, φ₁)` with `q₁ = (0.2, −0.3, 0.1, φ₁)`.
type Case = (f64, f64, [f64; 4], f64);

/// Queries on which the former Newton solve (damped, from the linear
/// guess) stalled, from a seeded sweep of the property test's ranges
/// (200 queries, seed 1).
const FORMER_STALLS: &[Case] = &[
    (
        1.1735067890788689,
        0.6953963767056379,
        [
            -0.08019045171565797,
            -0.906444561296909,
            0.32386207926686805,
            -0.9276615832523047,
        ],
        -0.8311408903618027,
    ),
    (
        1.4016737672830792,
        1.1144489907877226,
        [
            -0.9375751777761092,
            0.9963074987855376,
            -0.3999278598397644,
            0.698684242752937,
        ],
        0.2596809949850074,
    ),
    (
        1.7997245890659592,
        0.7479852041922057,
        [
            0.08406105578549683,
            -0.8657605390774037,
            -0.05829014554457701,
            -0.9254653739366474,
        ],
        -0.6816144765569179,
    ),
    (
        1.8546785944938866,
        0.7215051995183487,
        [
            -0.5972841109344287,
            -0.7919569569795888,
            0.2076548239568532,
            -0.2731010163249561,
        ],
        -0.08997914158625542,
    ),
    (
        1.3654665591056427,
        0.5075397335301295,
        [
            0.8018123204319667,
            0.6644513538350854,
            0.7476557027985808,
            0.6943048735934743,
        ],
        0.43260079843754906,
    ),
    (
        0.7610157945444416,
        0.6497042698715384,
        [
            0.15676381894390157,
            0.7345502423968888,
            0.7866346730512634,
            -0.6776529874636674,
        ],
        0.4718453996269847,
    ),
    (
        1.6339864320601263,
        0.7738927990084944,
        [
            -0.4004388425395067,
            -0.8995987639722944,
            0.5859250647674408,
            0.8397542021403872,
        ],
        0.21219611877577682,
    ),
];

/// Where the former Newton stalled: the first two have second-kind
/// coordinates (the answer reproduces the pose to 1e-12); the others are
/// outside the domain, each with the point where the inverse stops
/// (`0 < τ < 1`) and, at a fold, `det DΨ` at most 1e-2 of its value at the
/// centre.
#[test]
fn former_newton_stalls() {
    for (i, &(lr, lt, q0, ph1)) in FORMER_STALLS.iter().enumerate() {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q1 = TrailerPose::new(0.2, -0.3, 0.1, ph1);
        let q0 = TrailerPose::new(q0[0], q0[1], q0[2], q0[3]);
        let f = SecondKindFrame::new(&r, &q1).unwrap();
        match f.second_kind(&q0) {
            Ok(a) => {
                let back = f.from_second_kind(&a).unwrap();
                assert!(back.distance(&q0) < 1e-12, "case {i}: {back:?}");
                // And the Engel coordinates are E(a).
                let e = f.to_engel(&q0).unwrap();
                assert!(f.from_engel(&e).unwrap().distance(&q0) < 1e-12);
            }
            Err(TrailerError::OutsideChart {
                tau,
                det_ratio,
                reason,
            }) => {
                assert!(i >= 2, "case {i} has coordinates: {reason}");
                assert!(tau > 0.0 && tau < 1.0, "case {i}: tau {tau}");
                if reason.contains("fold") {
                    assert!(det_ratio.abs() <= 1e-2, "case {i}: {det_ratio}");
                }
            }
            Err(e) => panic!("case {i}: {e}"),
        }
    }
}
