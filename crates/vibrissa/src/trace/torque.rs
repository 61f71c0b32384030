//! The base torque of a traced whisker from the change of its curvature: M = EI(s)·(κ − κ_ref),
//! the moment of the Euler–Bernoulli cone (Eq. 2 at the arc where κ is measured: EI(s) = Eπ(bs)⁴/4,
//! s = 1 − a/L), or M = K·(κ − κ_ref) with a calibrated K (§3.1). κ is measured in 1/px and turned
//! into 1/m by the pixel size. Sign: κ > 0 bends counter-clockwise as displayed (docs/video.md).

use crate::error::{Error, Result};
use crate::whisker::Whisker;

/// The factor turning a curvature change (1/px) into a base torque (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvatureTorque {
    /// EI at the arc of the curvature, or the calibrated K (N·m²).
    pub stiffness_nm2: f64,
    /// The pixel size in the object plane (m).
    pub pixel_m: f64,
}

fn check_pixel(pixel_m: f64) -> Result<()> {
    crate::track::profile::check_pixel_size(pixel_m).map(|_| ())
}

/// The largest calibrated K taken (N·m²): ten times E·π·b⁴/4 of the stiffest documented whisker
/// (b = 2 mm, E = 100 GPa: 1.3 N·m²).
pub const MAX_CALIBRATION_NM2: f64 = 10.0;

impl CurvatureTorque {
    /// EI(s) of `whisker` at `arc_px` from the base (where the curvature is measured:
    /// [`super::CurvatureAt::arc_px`]), pixels of `pixel_m` metres.
    ///
    /// # Errors
    /// A pixel size that is not > 0, or an arc at or beyond the whisker's tip (named `at`).
    pub fn new(whisker: &Whisker, arc_px: f64, pixel_m: f64) -> Result<Self> {
        check_pixel(pixel_m)?;
        let s = 1.0 - arc_px * pixel_m / whisker.length();
        if !(arc_px.is_finite() && arc_px >= 0.0 && s > whisker.s_tip()) {
            return Err(Error::invalid(
                "at",
                format!("{arc_px} px"),
                format!(
                    "an arc before the whisker's tip ({} px)",
                    whisker.real_length() / pixel_m
                ),
            ));
        }
        Ok(CurvatureTorque {
            stiffness_nm2: whisker.bending_stiffness(s),
            pixel_m,
        })
    }

    /// A calibrated K of M = K·C (N·m², §3.1), pixels of `pixel_m` metres.
    ///
    /// # Errors
    /// A K or a pixel size that is not finite and > 0.
    pub fn calibrated(k_nm2: f64, pixel_m: f64) -> Result<Self> {
        check_pixel(pixel_m)?;
        if !(k_nm2.is_finite() && k_nm2 > 0.0 && k_nm2 <= MAX_CALIBRATION_NM2) {
            return Err(Error::invalid(
                "calibration",
                k_nm2,
                format!("in (0, {MAX_CALIBRATION_NM2}] N·m²"),
            ));
        }
        Ok(CurvatureTorque {
            stiffness_nm2: k_nm2,
            pixel_m,
        })
    }

    /// The reference curvature κ_ref (1/px): the mean of the finite values among
    /// `curvatures_per_px` (frames of the unloaded whisker); NaN when none is finite (the whisker
    /// was lost in every reference frame).
    pub fn reference(curvatures_per_px: impl IntoIterator<Item = f64>) -> f64 {
        let (sum, n) = curvatures_per_px
            .into_iter()
            .filter(|c| c.is_finite())
            .fold((0.0, 0usize), |(s, n), c| (s + c, n + 1));
        if n > 0 { sum / n as f64 } else { f64::NAN }
    }

    /// The base torque (N·m) of curvature `kappa_per_px` against the reference `reference_per_px`.
    pub fn torque_nm(&self, kappa_per_px: f64, reference_per_px: f64) -> f64 {
        self.stiffness_nm2 * (kappa_per_px - reference_per_px) / self.pixel_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::CurvatureAt;

    #[test]
    fn the_stiffness_is_the_cone_s_at_the_arc() {
        // rat C1: L = b/α; at a = L/2 (s = 1/2) EI = EI(1)/16.
        let w = Whisker::rat_c1();
        let pixel = 1e-5;
        let arc_px = 0.5 * w.length() / pixel;
        let at = CurvatureAt::Interval {
            from_px: arc_px - 10.0,
            to_px: arc_px + 10.0,
        };
        let t = CurvatureTorque::new(&w, at.arc_px(), pixel).unwrap();
        let ei = w.youngs_modulus() * std::f64::consts::PI * (0.5 * w.base_radius()).powi(4) / 4.0;
        assert!((t.stiffness_nm2 - ei).abs() < 1e-12 * ei);
        // Δκ of 1e-3 /px = 100 /m.
        let m = t.torque_nm(2e-3, 1e-3);
        assert!((m - ei * 100.0).abs() < 1e-9 * m.abs());
        // Beyond the tip, or a bad pixel size: refused.
        assert!(CurvatureTorque::new(&w, w.length() / pixel, pixel).is_err());
        assert!(CurvatureTorque::new(&w, arc_px, 0.0).is_err());
        assert!(CurvatureTorque::calibrated(-1.0, pixel).is_err());
    }

    #[test]
    fn at_the_base_the_stiffness_is_table_1_s_e_pi_b4_over_4() {
        // EI(1) from Table 1's rat C1 values, independently of the whisker type's own method.
        let w = Whisker::rat_c1();
        let t = CurvatureTorque::new(&w, 0.0, 60e-6).unwrap();
        let ei = 3.3e9 * std::f64::consts::PI * 88e-6f64.powi(4) / 4.0;
        assert!((t.stiffness_nm2 / ei - 1.0).abs() < 1e-12);
        assert!(CurvatureTorque::new(&w, -1.0, 60e-6).is_err());
    }

    #[test]
    fn the_reference_ignores_frames_where_the_whisker_was_lost() {
        assert_eq!(CurvatureTorque::reference([1.0, f64::NAN, 3.0]), 2.0);
        assert!(CurvatureTorque::reference([f64::NAN]).is_nan());
    }
}
