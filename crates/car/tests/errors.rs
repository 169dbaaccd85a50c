//! Bad input is a typed error; no finite input panics.

use hitch_car::{Error, Pose, dubins, markov, reeds_shepp};

#[test]
fn bad_input_is_a_typed_error() {
    let o = Pose::ORIGIN;
    let g = Pose::new(1.0, 2.0, 0.3);
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY, -0.0] {
        assert!(
            matches!(dubins::shortest(o, g, r), Err(Error::InvalidRadius { .. })),
            "{r}"
        );
        assert!(
            matches!(
                reeds_shepp::shortest(o, g, r),
                Err(Error::InvalidRadius { .. })
            ),
            "{r}"
        );
        assert!(matches!(
            dubins::shortest_to_point(o, 1.0, 1.0, r),
            Err(Error::InvalidRadius { .. })
        ));
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for p in [
            Pose::new(bad, 0.0, 0.0),
            Pose::new(0.0, bad, 0.0),
            Pose::new(0.0, 0.0, bad),
        ] {
            assert!(matches!(
                dubins::shortest(p, g, 1.0),
                Err(Error::NonFinitePose { which: "start", .. })
            ));
            assert!(matches!(
                dubins::shortest(g, p, 1.0),
                Err(Error::NonFinitePose { which: "goal", .. })
            ));
            assert!(matches!(
                reeds_shepp::shortest(p, g, 1.0),
                Err(Error::NonFinitePose { .. })
            ));
            assert!(matches!(
                dubins::candidates(p, g, 1.0),
                Err(Error::NonFinitePose { .. })
            ));
            assert!(matches!(
                reeds_shepp::candidates(g, p, 1.0),
                Err(Error::NonFinitePose { .. })
            ));
        }
        assert!(matches!(
            markov::shortest(o, bad, 0.0, 1.0),
            Err(Error::NonFinitePoint { .. })
        ));
    }
    let c = reeds_shepp::Cost {
        reverse_factor: f64::NAN,
        gear_change: 0.0,
    };
    assert!(matches!(
        reeds_shepp::shortest_with_cost(o, g, 1.0, c),
        Err(Error::InvalidCost { .. })
    ));
    let p = dubins::shortest(o, g, 1.0).unwrap();
    assert!(matches!(p.sample(-1.0), Err(Error::InvalidStep { .. })));
    assert!(matches!(p.sample(f64::NAN), Err(Error::InvalidStep { .. })));
    assert!(matches!(
        p.sample(1e-300),
        Err(Error::TooManySamples { .. })
    ));
    // Errors display their values.
    let e = dubins::shortest(o, g, -2.0).unwrap_err();
    assert!(e.to_string().contains("-2"));
}

#[test]
fn no_finite_input_panics() {
    let vals = [
        0.0,
        -0.0,
        5e-324,
        1e-300,
        1e-15,
        0.5,
        1.0,
        -3.0,
        1e15,
        1e300,
        f64::MAX,
        -f64::MAX,
    ];
    let angles = [
        0.0,
        -0.0,
        1e-300,
        std::f64::consts::PI,
        -std::f64::consts::PI,
        7.0,
        1e300,
        f64::MAX,
    ];
    let radii = [5e-324, 1e-300, 1e-9, 1e-6, 1.0, 1e6, 1e9, 1e300, f64::MAX];
    let mut ok = 0;
    for &x in &vals {
        for &y in &vals[..6] {
            for &th in &angles {
                for &r in &radii {
                    let g = Pose::new(x, y, th);
                    for res in [
                        dubins::shortest(Pose::ORIGIN, g, r),
                        reeds_shepp::shortest(Pose::ORIGIN, g, r),
                        dubins::shortest_to_point(Pose::ORIGIN, x, y, r),
                    ] {
                        match res {
                            Ok(p) => {
                                assert!(
                                    p.length().is_finite() && p.length() >= 0.0,
                                    "{g} {r}: {p}"
                                );
                                ok += 1;
                            }
                            Err(
                                Error::Overflow { .. }
                                | Error::LengthOverflow { .. }
                                | Error::OutOfDomain { .. },
                            ) => {}
                            Err(e) => panic!("{g} {r}: unexpected {e}"),
                        }
                    }
                }
            }
        }
    }
    assert!(ok > 1000);
}
