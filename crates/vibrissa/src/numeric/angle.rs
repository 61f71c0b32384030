//! Angles brought back into one turn.

use std::f64::consts::{PI, TAU};

/// `a` (radians) as the angle in (−π, π] of the same direction. An angle already in that range is
/// returned unchanged, to the bit (the usual atan2(sin a, cos a) moves it by an ulp or two and
/// costs a sine, a cosine and an arctangent: the tracer wraps several angles at every step).
pub fn wrap(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let p = a.rem_euclid(TAU);
    if p > PI { p - TAU } else { p }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_angles_point_the_same_way_within_one_turn() {
        for k in -2000..=2000 {
            let a = k as f64 * 0.0137 - 0.3;
            let w = wrap(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            // The same direction: equal sine and cosine.
            assert!((w.sin() - a.sin()).abs() < 1e-12 && (w.cos() - a.cos()).abs() < 1e-12);
            // Against the two-argument arctangent's definition of the same angle.
            assert!((w - a.sin().atan2(a.cos())).abs() < 1e-12, "{a}");
        }
        assert_eq!(wrap(0.25), 0.25);
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-15);
        assert!((wrap(-1.5 * PI) - 0.5 * PI).abs() < 1e-15);
    }
}
