//! Evenly spaced grids.

/// `count` evenly spaced values from `start` to `end` inclusive (one value: `start`; none for 0).
/// Value i is `start + (end − start)·i/(count − 1)`, and the last value is `end` itself (the
/// formula can miss it by an ulp: 0.2 + 0.8·399/399 is 1 + 2⁻⁵², outside a domain [0.2, 1]).
pub fn linspace(start: f64, end: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![start],
        _ => (0..count)
            .map(|i| {
                if i == count - 1 {
                    end
                } else {
                    start + (end - start) * i as f64 / (count - 1) as f64
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_are_exact_and_steps_equal() {
        let x = linspace(0.1, 0.9, 41);
        assert_eq!((x[0], x[40]), (0.1, 0.9));
        for w in x.windows(2) {
            assert!((w[1] - w[0] - 0.02).abs() < 1e-15);
        }
        assert_eq!(linspace(3.0, 7.0, 1), vec![3.0]);
        // The formula alone ends at 1 + 2^-52 here.
        assert_eq!(*linspace(0.2, 1.0, 400).last().unwrap(), 1.0);
        assert!(linspace(3.0, 7.0, 0).is_empty());
    }
}
