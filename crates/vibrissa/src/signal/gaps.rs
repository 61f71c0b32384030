//! Short gaps in a sampled record (frames where a tracker lost the whisker, NaN) bridged by the
//! straight line between the samples on either side, so that filters and detectors that need every
//! sample can run; longer gaps, and gaps at either end, are refused rather than invented.

use crate::error::{Error, Result};

/// A copy of `x` with every run of at most `max_gap` non-finite samples between two finite ones
/// replaced by linear interpolation, and the number of samples filled.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the first sample of a run that is longer than `max_gap`, or
/// that starts or ends the record (nothing to interpolate from).
///
/// ```
/// use vibrissa::signal::gaps::fill_gaps;
/// let (y, n) = fill_gaps(&[1.0, f64::NAN, f64::NAN, 4.0], 2).unwrap();
/// assert_eq!((y, n), (vec![1.0, 2.0, 3.0, 4.0], 2));
/// assert!(fill_gaps(&[1.0, f64::NAN, f64::NAN, 4.0], 1).is_err());
/// ```
pub fn fill_gaps(x: &[f64], max_gap: usize) -> Result<(Vec<f64>, usize)> {
    let mut y = x.to_vec();
    let mut filled = 0;
    let mut i = 0;
    while i < y.len() {
        if y[i].is_finite() {
            i += 1;
            continue;
        }
        let start = i;
        while i < y.len() && !y[i].is_finite() {
            i += 1;
        }
        let len = i - start;
        if start == 0 || i == y.len() {
            return Err(Error::invalid(
                format!("sample {start}"),
                x[start],
                format!(
                    "a finite number: {len} missing sample(s) at the {} of the record cannot be \
                     interpolated (leave those frames out)",
                    if start == 0 { "start" } else { "end" }
                ),
            ));
        }
        if len > max_gap {
            return Err(Error::invalid(
                format!("sample {start}"),
                x[start],
                format!(
                    "a finite number: a gap of {len} missing samples, longer than the {max_gap} \
                     that may be filled"
                ),
            ));
        }
        let (a, b) = (y[start - 1], y[i]);
        for (k, v) in y[start..i].iter_mut().enumerate() {
            let t = (k + 1) as f64 / (len + 1) as f64;
            *v = a + t * (b - a);
        }
        filled += len;
    }
    Ok((y, filled))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_are_bridged_by_a_line_or_refused() {
        let nan = f64::NAN;
        let (y, n) = fill_gaps(&[0.0, nan, 2.0, nan, nan, nan, 10.0], 3).unwrap();
        assert_eq!(n, 4);
        assert_eq!(y, vec![0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(fill_gaps(&[1.0, 2.0], 0).unwrap(), (vec![1.0, 2.0], 0));
        let e = fill_gaps(&[0.0, nan, nan, 3.0], 1).unwrap_err().to_string();
        assert!(e.contains("sample 1") && e.contains("gap of 2"), "{e}");
        assert!(fill_gaps(&[nan, 1.0, 2.0], 5).is_err());
        assert!(fill_gaps(&[1.0, 2.0, f64::INFINITY], 5).is_err());
    }
}
