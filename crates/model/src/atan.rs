//! A cheap arctangent for the stroke-driven gear's angles, which are all in [0, pi/2].
//!
//! glibc's `atan2` costs about 145 instructions a call (it is correctly rounded, with a slow
//! path); the gear needs two per step inside a budget of 700 for the whole FMU step. This is
//! the Cephes rational approximation (S. L. Moshier, Cephes Math Library 2.8, free to use; the
//! same coefficients as Go's `math.Atan`), peak relative error 1.8e-16 on its reduced range,
//! in about 40 instructions: tests hold it to 2 ulp of `f64::atan2`.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// tan(3 pi / 8)
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// pi/2 - FRAC_PI_2: the bits the rounded pi/2 lacks.
const PI_2_LOW: f64 = 6.123_233_995_736_766e-17;

/// atan(t) for |t| <= 0.66: `t + t z P(z)/Q(z)`, z = t^2 (odd in t).
fn atan_reduced(t: f64) -> f64 {
    const P: [f64; 5] = [
        -8.750_608_600_031_904e-1,
        -1.615_753_718_733_365e1,
        -7.500_855_792_314_705e1,
        -1.228_866_684_490_136e2,
        -6.485_021_904_942_025e1,
    ];
    const Q: [f64; 5] = [
        2.485_846_490_142_306e1,
        1.650_270_098_316_988_5e2,
        4.328_810_604_912_903e2,
        4.853_903_996_359_137e2,
        1.945_506_571_482_614e2,
    ];
    let z = t * t;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    t + t * (z * p / q)
}

/// The angle of the point (x, y) with x >= 0, y >= 0, not both 0: `atan2(y, x)` in
/// [0, pi/2]. The reduction compares y with multiples of x instead of dividing first, so each
/// branch divides once: by x, by y, or by x + y.
pub(crate) fn atan2_first_quadrant(y: f64, x: f64) -> f64 {
    if y <= 0.66 * x {
        atan_reduced(y / x)
    } else if y > TAN_3PI_8 * x {
        FRAC_PI_2 - atan_reduced(x / y) + PI_2_LOW
    } else {
        // tan(a - pi/4) = (y - x)/(y + x), in (-0.2, 0.42) here.
        FRAC_PI_4 + atan_reduced((y - x) / (y + x)) + 0.5 * PI_2_LOW
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(got: f64, want: f64) -> f64 {
        (got - want).abs() / (want.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    }

    #[test]
    fn agrees_with_the_standard_library_to_two_ulp() {
        // A fixed-seed sweep over the quadrant, dense near each branch boundary and the axes.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0_f64;
        let boundaries = [0.0, 0.66_f64.atan(), FRAC_PI_4, TAN_3PI_8.atan(), FRAC_PI_2];
        for i in 0..400_000 {
            let angle = if i % 2 == 0 {
                FRAC_PI_2 * next()
            } else {
                let b = boundaries[i / 2 % boundaries.len()];
                (b + 1e-6 * (next() - 0.5)).clamp(0.0, FRAC_PI_2)
            };
            let radius = 10f64.powf(8.0 * next() - 4.0);
            let (y, x) = (radius * angle.sin(), radius * angle.cos().max(0.0));
            let want = y.atan2(x);
            worst = worst.max(ulps(atan2_first_quadrant(y, x), want));
        }
        assert!(worst <= 2.0, "{worst} ulp");
    }

    #[test]
    fn exact_on_the_axes_and_the_diagonal() {
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert_eq!(atan2_first_quadrant(0.0, 1e-300), 0.0);
        assert_eq!(atan2_first_quadrant(1.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2_first_quadrant(3.0, 3.0), FRAC_PI_4);
        for t in [1e-20, 1e-8, 0.3] {
            assert!(ulps(atan2_first_quadrant(t, 1.0), t.atan()) <= 1.0);
            assert!(ulps(atan2_first_quadrant(1.0, t), FRAC_PI_2 - t.atan()) <= 1.0);
        }
    }
}
