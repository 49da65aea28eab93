//! Angle wrapping shared by the robots and the plugins.

use std::f64::consts::{PI, TAU};

/// `a` mapped to [-π, π), rad: `(a + π).rem_euclid(2π) − π`, bit for bit.
///
/// When `a + π` already lies in [0, 2π) the remainder is `a + π` itself (`fmod` is
/// exact and returns its argument when it is smaller than the divisor), so that case
/// skips the `fmod` call: the wrapped angles of a control tick (attitude filters, CoM
/// estimator, gait phase) are nearly always in range, and `fmod` is a library call
/// of some 30 instructions.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    let x = a + PI;
    let r = if (0.0..TAU).contains(&x) {
        x
    } else {
        x.rem_euclid(TAU)
    };
    r - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(a: f64) -> f64 {
        (a + PI).rem_euclid(TAU) - PI
    }

    #[test]
    fn equals_rem_euclid_bit_for_bit() {
        let mut specials = vec![
            0.0,
            -0.0,
            PI,
            -PI,
            TAU,
            -TAU,
            PI - 1e-16,
            -PI + 1e-16,
            3.0 * PI,
            -3.0 * PI,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        // Around the edges of the fast path, ulp by ulp.
        for edge in [-PI, PI, TAU - PI] {
            let mut x = edge;
            for _ in 0..50 {
                x = f64::from_bits(x.to_bits() - 1);
            }
            for _ in 0..100 {
                specials.push(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
        }
        // A sweep of ordinary angles.
        specials.extend((-20_000..20_000).map(|i| f64::from(i) * 0.000_731));
        for a in specials {
            let (got, want) = (wrap_angle(a), reference(a));
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "a = {a:e}: {got:e} vs {want:e}"
            );
        }
    }
}
