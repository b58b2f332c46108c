//! Every rejection rule: the right parameter, and a message with its value and the bound.

use landing_gear_model::{ForceLaw, Gear, ParamError, Params};

fn with(a: f64, b: f64, l0: f64, k_s: f64) -> Params {
    Params {
        a,
        b,
        l0,
        k_s,
        law: ForceLaw::Exact,
    }
}

fn rejected(p: Params) -> ParamError {
    let err = p.validate().expect_err("should be rejected");
    // Gear::new applies the same rules.
    assert_eq!(Gear::new(p).expect_err("should be rejected"), err);
    err
}

fn assert_mentions(err: &ParamError, parameter: &str, parts: &[&str]) {
    assert_eq!(err.parameter, parameter, "{err}");
    let text = err.to_string();
    assert_eq!(text, err.message);
    for part in parts {
        assert!(text.contains(part), "{text:?} lacks {part:?}");
    }
}

#[test]
fn nominal_is_valid() {
    assert_eq!(Params::NOMINAL.validate(), Ok(()));
    assert_eq!(
        Params::NOMINAL,
        Params {
            a: 0.2,
            b: 0.3,
            l0: 0.24,
            k_s: 1e5,
            law: ForceLaw::Exact
        }
    );
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        assert!(Gear::new(Params {
            law,
            ..Params::NOMINAL
        })
        .is_ok());
    }
}

#[test]
fn lengths_and_spring_must_be_positive_and_finite() {
    let cases = [
        (
            with(f64::NAN, 0.3, 0.24, 1e5),
            "a",
            "a = NaN m must be positive and finite",
        ),
        (
            with(-0.2, 0.3, 0.24, 1e5),
            "a",
            "a = -0.2 m must be positive and finite",
        ),
        (
            with(0.2, 0.0, 0.24, 1e5),
            "b",
            "b = 0 m must be positive and finite",
        ),
        (
            with(0.2, f64::INFINITY, 0.24, 1e5),
            "b",
            "b = inf m must be positive and finite",
        ),
        (
            with(0.2, 0.3, -1.0, 1e5),
            "L0",
            "L0 = -1 m must be positive and finite",
        ),
        (
            with(0.2, 0.3, 0.24, -5.0),
            "k_s",
            "k_s = -5 N/m must be positive and finite",
        ),
        (
            with(0.2, 0.3, 0.24, 0.0),
            "k_s",
            "k_s = 0 N/m must be positive and finite",
        ),
        (
            with(0.2, 0.3, 0.24, f64::NAN),
            "k_s",
            "k_s = NaN N/m must be positive and finite",
        ),
    ];
    for (p, name, text) in cases {
        let err = rejected(p);
        assert_mentions(&err, name, &[]);
        assert_eq!(err.message, text);
    }
}

#[test]
fn b_must_exceed_half_a() {
    let err = rejected(with(0.2, 0.05, 0.24, 1e5));
    assert_eq!(
        err.message,
        "b = 0.05 m must be greater than a/2 = 0.1 m: angle DBC (theta4) is undefined"
    );
    assert_mentions(&err, "b", &["theta4"]);
    // Equality is rejected too.
    assert_mentions(
        &rejected(with(0.2, 0.1, 0.1, 1e5)),
        "b",
        &["b = 0.1 m", "a/2 = 0.1 m"],
    );
}

#[test]
fn spring_must_fit_the_linkage() {
    let err = rejected(with(0.2, 0.3, 0.05, 1e5));
    assert_eq!(
        err.message,
        "L0 = 0.05 m must be at least b - a/2 = 0.2 m: the spring would be stretched even at full extension (alpha = 90 deg)"
    );
    assert_mentions(&err, "L0", &[]);
    // Right at the bounds: b - a/2 itself is fine, just below is not.
    assert!(Gear::new(with(0.2, 0.3, 0.3 - 0.1, 1e5)).is_ok());
    let err = rejected(with(0.2, 0.3, 0.199_999_9, 1e5));
    assert_mentions(
        &err,
        "L0",
        &["L0 = 0.1999999 m", "at least b - a/2 = 0.2 m"],
    );
    let err = rejected(with(0.2, 0.1 + 1e-9, 0.24, 1e5));
    assert_mentions(
        &err,
        "L0",
        &[
            "L0 = 0.24 m",
            "at most b + a/2 = 0.200000001 m",
            "never stretch",
        ],
    );
    let err = rejected(with(0.1, 0.15, 0.24, 1e5));
    assert_eq!(
        err.message,
        "L0 = 0.24 m must be at most b + a/2 = 0.2 m: the spring could never stretch"
    );
    // Both ends of the range are accepted for the paper law except the flat one.
    let paper = |l0| Params {
        law: ForceLaw::Paper,
        ..with(0.2, 0.3, l0, 1e5)
    };
    assert!(Gear::new(paper(0.3 - 0.1)).is_ok());
    assert!(Gear::new(paper(0.4 - 1e-9)).is_ok());
    let err = rejected(paper(0.4));
    assert_mentions(
        &err,
        "L0",
        &[
            "L0 = 0.4 m",
            "less than b + a/2 = 0.4 m",
            "paper law",
            "no snap-through peak before the links lie flat",
        ],
    );
}

#[test]
fn exact_law_needs_a_peak_before_the_links_lie_flat() {
    // b = 2.5 a: the bound 3 (b + a/2)^3 / ((3a/2 - b)^2 + 3 (b + a/2)^2), worked by hand for
    // a = 0.1, b = 0.25: 3 * 0.3^3 / (0.01 + 0.27) = 0.081 / 0.28 = 0.2892857142857...
    let (a, b) = (0.1, 0.25);
    let limit = 0.081 / 0.28;
    assert!(Gear::new(with(a, b, limit - 1e-6, 1e5)).is_ok());
    let err = rejected(with(a, b, limit + 1e-6, 1e5));
    assert_mentions(
        &err,
        "L0",
        &[
            "L0 = 0.289286714",
            "0.2892857143 m",
            "exact law",
            "no snap-through peak before the links lie flat",
        ],
    );
    // The paper law has its peak there.
    assert!(Gear::new(Params {
        law: ForceLaw::Paper,
        ..with(a, b, limit + 1e-6, 1e5)
    })
    .is_ok());
    // For b much larger than 1.5 a no L0 at all works with the exact law.
    let (a, b) = (0.1, 1.0);
    for l0 in [0.95, 1.0, 1.04] {
        assert_mentions(
            &rejected(with(a, b, l0, 1e5)),
            "L0",
            &["no snap-through peak"],
        );
    }
}

#[test]
fn values_beyond_floating_point_are_rejected_not_panicking() {
    for p in [
        with(1e200, 3e200, 2.4e200, 1e5),
        with(1e-200, 3e-200, 2.4e-200, 1e5),
        with(0.2, 0.3, 0.24, f64::MAX),
        with(f64::MAX, f64::MAX, f64::MAX, f64::MAX),
        with(f64::MIN_POSITIVE, 0.3, 0.24, 1e5),
    ] {
        let err = rejected(p);
        assert!(["a", "b", "L0", "k_s"].contains(&err.parameter));
        assert!(!err.message.is_empty());
    }
    let g = Gear::new(Params::NOMINAL).unwrap();
    let err = g.with_spring_constant(f64::MAX).unwrap_err();
    assert_mentions(
        &err,
        "k_s",
        &["k_s = 1.7976931348623157e308 N/m", "overflow"],
    );
    // Large but representable is fine, and solves.
    let big = g.with_spring_constant(1e300).unwrap();
    let s = big.solve(0.5 * big.capacity(), None).unwrap();
    assert!((s.state.load - 0.5 * big.capacity()).abs() <= 1e-9 * big.capacity());
    assert_mentions(
        &g.with_spring_constant(-5.0).unwrap_err(),
        "k_s",
        &["k_s = -5 N/m must be positive and finite"],
    );
}

#[test]
fn force_law_codes() {
    assert_eq!(ForceLaw::from_code(1), Some(ForceLaw::Exact));
    assert_eq!(ForceLaw::from_code(2), Some(ForceLaw::Paper));
    for code in [0, 3, -1, i32::MAX, i32::MIN] {
        assert_eq!(ForceLaw::from_code(code), None);
    }
    for law in [ForceLaw::Exact, ForceLaw::Paper] {
        assert_eq!(ForceLaw::from_code(law.code()), Some(law));
    }
    assert_eq!(
        (ForceLaw::Exact.name(), ForceLaw::Paper.name()),
        ("exact", "paper")
    );
}

#[test]
fn error_is_a_std_error() {
    let err: Box<dyn std::error::Error> = Box::new(rejected(with(0.2, 0.3, 0.24, -5.0)));
    assert!(err.to_string().starts_with("k_s = -5"));
}
