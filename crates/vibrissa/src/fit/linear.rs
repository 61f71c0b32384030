//! Ordinary least-squares straight lines, y = a·x (through the origin) and y = a·x + c, with the
//! standard errors of the coefficients from their covariance s²·(XᵀX)⁻¹.

use super::check_pair;
use crate::error::{Error, Result};

/// A fitted straight line and its uncertainties.
///
/// The covariance of (slope, intercept) is s²·(XᵀX)⁻¹, where X is the design matrix (columns x and, for
/// a line with an intercept, 1) and s² = Σr²/(n − p) the residual variance with p = 1 or 2 coefficients.
/// The standard errors are the square roots of its diagonal: with Gaussian noise of unknown variance, the
/// estimate ± 1 standard error covers the truth with the probability P(|t| < 1) of Student's t with
/// n − p degrees of freedom (0.68 for many points).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFit {
    /// Slope a (unit of y per unit of x).
    pub slope: f64,
    /// Standard error of the slope.
    pub slope_stderr: f64,
    /// Intercept c (unit of y); exactly 0 for a fit through the origin.
    pub intercept: f64,
    /// Standard error of the intercept; 0 for a fit through the origin.
    pub intercept_stderr: f64,
    /// Covariance of slope and intercept (0 for a fit through the origin).
    pub covariance_slope_intercept: f64,
    /// Whether the line was forced through the origin.
    pub through_origin: bool,
    /// Residual variance s² = Σr²/(n − p) (unit of y squared).
    pub residual_variance: f64,
    /// Degrees of freedom n − p.
    pub dof: usize,
    /// Residuals rᵢ = yᵢ − (a·xᵢ + c), in the order of the input.
    pub residuals: Vec<f64>,
    /// Coefficient of determination. With an intercept, the usual 1 − Σr²/Σ(y − ȳ)²; through the origin,
    /// the uncentred 1 − Σr²/Σy² (the convention of R's `lm` without intercept), which stays in [0, 1].
    pub r_squared: f64,
}

impl LinearFit {
    /// The fitted value a·x + c.
    pub fn predict(&self, x: f64) -> f64 {
        self.slope * x + self.intercept
    }
}

/// Least-squares line through the origin, y = a·x: a = Σxy/Σx², var(a) = s²/Σx², s² = Σr²/(n − 1).
///
/// Needs at least 2 points, all finite, with x not all zero.
pub fn fit_through_origin(x: &[f64], y: &[f64]) -> Result<LinearFit> {
    through_origin_named(x, y, "x", "y")
}

/// Least-squares line with an intercept, y = a·x + c, computed about the mean of x for accuracy:
/// a = Sxy/Sxx, c = ȳ − a·x̄, var(a) = s²/Sxx, var(c) = s²(1/n + x̄²/Sxx), cov(a, c) = −x̄·s²/Sxx,
/// s² = Σr²/(n − 2).
///
/// Needs at least 3 points, all finite, with at least two distinct x.
pub fn fit_line(x: &[f64], y: &[f64]) -> Result<LinearFit> {
    line_named(x, y, "x", "y")
}

/// [`fit_through_origin`] with errors naming the quantities `xname` and `yname`.
pub(crate) fn through_origin_named(
    x: &[f64],
    y: &[f64],
    xname: &str,
    yname: &str,
) -> Result<LinearFit> {
    check_pair(xname, x, yname, y, 2)?;
    let sxx: f64 = x.iter().map(|v| v * v).sum();
    if sxx == 0.0 {
        return Err(Error::invalid(
            xname,
            "all zero",
            "not all zero (a line through the origin needs some x ≠ 0)",
        ));
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let slope = sxy / sxx;
    let residuals: Vec<f64> = x.iter().zip(y).map(|(a, b)| b - slope * a).collect();
    let rss: f64 = residuals.iter().map(|r| r * r).sum();
    let dof = x.len() - 1;
    let s2 = rss / dof as f64;
    let syy: f64 = y.iter().map(|v| v * v).sum();
    let fit = LinearFit {
        slope,
        slope_stderr: (s2 / sxx).sqrt(),
        intercept: 0.0,
        intercept_stderr: 0.0,
        covariance_slope_intercept: 0.0,
        through_origin: true,
        residual_variance: s2,
        dof,
        residuals,
        r_squared: r_squared(rss, syy),
    };
    finite_or_numerical(fit)
}

/// [`fit_line`] with errors naming the quantities `xname` and `yname`.
pub(crate) fn line_named(x: &[f64], y: &[f64], xname: &str, yname: &str) -> Result<LinearFit> {
    check_pair(xname, x, yname, y, 3)?;
    let n = x.len() as f64;
    let xm = x.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
    // All-equal x: Sxx is zero, or only rounding noise of the mean.
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if sxx <= (1e-14 * scale).powi(2) * n {
        return Err(Error::invalid(
            xname,
            format!("all equal to {}", x[0]),
            "at least two distinct values (the slope is undetermined)",
        ));
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - xm) * (b - ym)).sum();
    let slope = sxy / sxx;
    let intercept = ym - slope * xm;
    let residuals: Vec<f64> = x
        .iter()
        .zip(y)
        .map(|(a, b)| b - (slope * a + intercept))
        .collect();
    let rss: f64 = residuals.iter().map(|r| r * r).sum();
    let dof = x.len() - 2;
    let s2 = rss / dof as f64;
    let syy: f64 = y.iter().map(|v| (v - ym).powi(2)).sum();
    let fit = LinearFit {
        slope,
        slope_stderr: (s2 / sxx).sqrt(),
        intercept,
        intercept_stderr: (s2 * (1.0 / n + xm * xm / sxx)).sqrt(),
        covariance_slope_intercept: -xm * s2 / sxx,
        through_origin: false,
        residual_variance: s2,
        dof,
        residuals,
        r_squared: r_squared(rss, syy),
    };
    finite_or_numerical(fit)
}

/// 1 − rss/tss, or 1 when the data are all on the line and have no spread to explain.
fn r_squared(rss: f64, tss: f64) -> f64 {
    if tss > 0.0 { 1.0 - rss / tss } else { 1.0 }
}

/// Overflow (finite inputs near f64::MAX) is reported rather than returned as infinities.
fn finite_or_numerical(fit: LinearFit) -> Result<LinearFit> {
    if [
        fit.slope,
        fit.intercept,
        fit.slope_stderr,
        fit.intercept_stderr,
    ]
    .iter()
    .all(|v| v.is_finite())
    {
        Ok(fit)
    } else {
        Err(Error::Numerical {
            context: "linear fit",
            detail: "overflow: rescale the data".into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::test_support::{binomial_tolerance, coverage_t, normal_rng};
    use rand_distr::{Distribution, Normal};

    #[test]
    fn exact_lines_are_recovered() {
        let x = [0.5, 1.0, 2.0, 3.5];
        let y: Vec<f64> = x.iter().map(|v| 2.5 * v - 1.0).collect();
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope - 2.5).abs() < 1e-12 && (f.intercept + 1.0).abs() < 1e-12);
        assert!(f.slope_stderr < 1e-12 && (f.r_squared - 1.0).abs() < 1e-12);
        let y: Vec<f64> = x.iter().map(|v| -4.0 * v).collect();
        let f = fit_through_origin(&x, &y).unwrap();
        assert!((f.slope + 4.0).abs() < 1e-12 && f.residuals.iter().all(|r| r.abs() < 1e-12));
    }

    #[test]
    fn closed_form_standard_errors() {
        // Three points (0,0), (1,1), (2,3): a = 1.5, c = −1/6, residuals (1/6, −1/3, 1/6),
        // s² = (1/6)/1, Sxx = 2 → se(a) = √(1/12), se(c) = √(s²(1/3 + 1/2)) = √(5/36).
        let f = fit_line(&[0.0, 1.0, 2.0], &[0.0, 1.0, 3.0]).unwrap();
        assert!((f.slope - 1.5).abs() < 1e-14 && (f.intercept + 1.0 / 6.0).abs() < 1e-14);
        assert!((f.slope_stderr - (1.0f64 / 12.0).sqrt()).abs() < 1e-14);
        assert!((f.intercept_stderr - (5.0f64 / 36.0).sqrt()).abs() < 1e-14);
        assert_eq!(f.dof, 1);
    }

    #[test]
    fn bad_input_is_a_clear_error() {
        let e = fit_line(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).unwrap_err();
        assert!(e.to_string().contains("distinct"), "{e}");
        let e = fit_line(&[1.0, 2.0], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains(">= 3"), "{e}");
        let e = fit_through_origin(&[1.0, f64::NAN], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("x[1]"), "{e}");
        let e = fit_through_origin(&[0.0, 0.0], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("all zero"), "{e}");
        assert!(fit_through_origin(&[1.0, 2.0], &[1.0]).is_err());
        assert!(fit_through_origin(&[1e300, 1e300], &[1e300, -1e300]).is_err());
    }

    /// Repeated noisy fits: the estimates scatter around the truth with the reported standard error,
    /// and ±1σ covers the truth with Student's probability for n − p degrees of freedom.
    #[test]
    fn standard_errors_have_the_right_coverage() {
        let (n, reps, sigma) = (12, 1000, 0.3);
        let x: Vec<f64> = (0..n).map(|i| 0.2 + 0.1 * i as f64).collect();
        let mut rng = normal_rng(11);
        let noise = Normal::new(0.0, sigma).unwrap();
        let (mut cover_a, mut cover_c, mut cover_o) = (0, 0, 0);
        for _ in 0..reps {
            let y: Vec<f64> = x
                .iter()
                .map(|v| 2.0 * v + 0.5 + noise.sample(&mut rng))
                .collect();
            let f = fit_line(&x, &y).unwrap();
            cover_a += usize::from((f.slope - 2.0).abs() < f.slope_stderr);
            cover_c += usize::from((f.intercept - 0.5).abs() < f.intercept_stderr);
            let y0: Vec<f64> = x.iter().map(|v| 2.0 * v + noise.sample(&mut rng)).collect();
            let g = fit_through_origin(&x, &y0).unwrap();
            cover_o += usize::from((g.slope - 2.0).abs() < g.slope_stderr);
        }
        let (p2, p1) = (coverage_t(n - 2), coverage_t(n - 1));
        let tol = binomial_tolerance(p2, reps);
        for (got, p) in [(cover_a, p2), (cover_c, p2), (cover_o, p1)] {
            let frac = got as f64 / reps as f64;
            eprintln!("coverage {frac:.3} (expected {p:.3})");
            assert!(
                (frac - p).abs() < tol,
                "coverage {frac}, expected {p} ± {tol}"
            );
        }
    }
}
