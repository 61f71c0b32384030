//! Curvature–torque calibration (§3.1, Fig. 3A): M = K·C, with K expected to be EI(1) = Eπb⁴/4 (Eq. 2).

use super::linear::{LinearFit, line_named, through_origin_named};
use crate::error::Result;
use crate::whisker::Whisker;

/// The calibration factor K (N·m²) of M = K·C, from torque vs base curvature.
///
/// K is the slope of the fit through the origin (the paper's proportionality, Fig. 3A). The fit with an
/// intercept is kept as a check: an offset of the torque sensor or of the reference profile shows as an
/// intercept several standard errors from 0, and as a slope that differs from K.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// M = K·C through the origin: `slope` is K (N·m²).
    pub through_origin: LinearFit,
    /// M = K'·C + M₀, the check: `slope` is K' (N·m²), `intercept` M₀ (N·m).
    pub with_intercept: LinearFit,
}

/// K measured against the bending stiffness of a whisker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessComparison {
    /// EI(1) = Eπb⁴/4 of the whisker (N·m²), from [`Whisker::bending_stiffness_base`].
    pub model: f64,
    /// K / EI(1).
    pub ratio: f64,
    /// (K − EI(1)) / se(K): the distance in standard errors of K (the whisker's own uncertainty on E and
    /// b is not included; with b to ±2 %, EI is known to ±8 % at best).
    pub deviation_in_stderr: f64,
}

impl Calibration {
    /// K (N·m²), the slope through the origin.
    pub fn k(&self) -> f64 {
        self.through_origin.slope
    }
    /// Standard error of K (N·m²).
    pub fn k_stderr(&self) -> f64 {
        self.through_origin.slope_stderr
    }
    /// Compares K with Eπb⁴/4 of `whisker`.
    pub fn compare(&self, whisker: &Whisker) -> StiffnessComparison {
        let model = whisker.bending_stiffness_base();
        StiffnessComparison {
            model,
            ratio: self.k() / model,
            deviation_in_stderr: (self.k() - model) / self.k_stderr(),
        }
    }
}

/// Fits M = K·C (through the origin) and M = K'·C + M₀ to simultaneous samples of the base curvature
/// `curvature` (1/m) and the base torque `torque` (N·m).
///
/// Needs at least 3 finite pairs with at least two distinct curvatures.
pub fn calibrate(curvature: &[f64], torque: &[f64]) -> Result<Calibration> {
    let with_intercept = line_named(curvature, torque, "curvature", "torque")?;
    let through_origin = through_origin_named(curvature, torque, "curvature", "torque")?;
    Ok(Calibration {
        through_origin,
        with_intercept,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::test_support::normal_rng;
    use rand_distr::{Distribution, Normal};

    /// A synthetic Fig. 3A: the artificial whisker indented quasi-statically, C(t) sampled at 3000 fps with
    /// 2 % noise on the torque; K must come back as Eπb⁴/4 within a few standard errors.
    #[test]
    fn recovers_ei_of_the_artificial_whisker() {
        let w = Whisker::artificial();
        let ei = w.bending_stiffness_base();
        let mut rng = normal_rng(3);
        let c: Vec<f64> = (0..60).map(|i| 0.05 * i as f64).collect(); // 1/m
        let m_max = ei * c[59];
        let noise = Normal::new(0.0, 0.02 * m_max).unwrap();
        let m: Vec<f64> = c.iter().map(|v| ei * v + noise.sample(&mut rng)).collect();
        let cal = calibrate(&c, &m).unwrap();
        let cmp = cal.compare(&w);
        assert!(cmp.deviation_in_stderr.abs() < 4.0, "{cmp:?}");
        assert!((cmp.ratio - 1.0).abs() < 0.05);
        let ck = &cal.with_intercept;
        assert!(ck.intercept.abs() < 4.0 * ck.intercept_stderr);
        assert!((ck.slope - ei).abs() < 4.0 * ck.slope_stderr);
        assert!(cal.through_origin.r_squared > 0.99);
    }

    #[test]
    fn an_offset_shows_in_the_intercept_check() {
        let c: Vec<f64> = (1..20).map(|i| i as f64).collect();
        let m: Vec<f64> = c.iter().map(|v| 2e-4 * v + 1e-3).collect();
        let cal = calibrate(&c, &m).unwrap();
        assert!((cal.with_intercept.intercept - 1e-3).abs() < 1e-12);
        assert!((cal.k() - 2e-4).abs() > 5.0 * cal.k_stderr());
    }

    #[test]
    fn errors_name_the_quantity() {
        let e = calibrate(&[0.1, 0.1, 0.1], &[1.0, 2.0, 3.0]).unwrap_err();
        assert!(e.to_string().contains("curvature"), "{e}");
        let e = calibrate(&[0.1, 0.2, 0.3], &[1.0, f64::NAN, 3.0]).unwrap_err();
        assert!(e.to_string().contains("torque[1]"), "{e}");
    }
}
