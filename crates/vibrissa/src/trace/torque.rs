//! The base torque read from a traced whisker's curvature (§2.2, Eq. 2): at an arc a from the base
//! the cone's bending stiffness is EI(s) = EI(1)·s⁴ with s = 1 − a/L, and the bending moment there is
//! EI(s)·(κ − κ_ref), κ_ref the curvature of the unloaded whisker (its intrinsic curvature, and any
//! bias of the measurement). Near the base the moment is the base torque plus the contact force's
//! lever over a, so a stays a small part of the whisker (the paper reads C at the base).

use crate::Whisker;
use crate::error::{Error, Result};

/// Turns curvatures measured at one arc from the base (1/px) into bending moments (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueGauge {
    stiffness: f64,
    pixel_m: f64,
}

impl TorqueGauge {
    /// The gauge of `whisker` at `arc_px` pixels from the base, with pixels of `pixel_m` metres in
    /// the object plane.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a pixel size that is not finite and > 0, or an arc that is
    /// negative or beyond the whisker's tip (named `at`, the flag that sets it).
    pub fn new(whisker: &Whisker, arc_px: f64, pixel_m: f64) -> Result<Self> {
        if !(pixel_m.is_finite() && pixel_m > 0.0) {
            return Err(Error::invalid("pixel_size", pixel_m, "finite and > 0 m"));
        }
        let s = 1.0 - arc_px * pixel_m / whisker.length();
        if !(arc_px.is_finite() && arc_px >= 0.0 && s > whisker.s_tip()) {
            return Err(Error::invalid(
                "at",
                format!("{arc_px} px"),
                format!(
                    "an arc in [0, {}) px from the base (the whisker's real length)",
                    whisker.real_length() / pixel_m
                ),
            ));
        }
        Ok(TorqueGauge {
            stiffness: whisker.bending_stiffness_base() * s.powi(4),
            pixel_m,
        })
    }

    /// EI(s) at the gauge's arc (N·m²).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// The reference curvature: the mean of the finite values among `curvatures_per_px` (frames of
    /// the unloaded whisker); NaN when none is finite.
    pub fn reference(curvatures_per_px: impl IntoIterator<Item = f64>) -> f64 {
        let (sum, n) = curvatures_per_px
            .into_iter()
            .filter(|c| c.is_finite())
            .fold((0.0, 0usize), |(s, n), c| (s + c, n + 1));
        if n > 0 { sum / n as f64 } else { f64::NAN }
    }

    /// The bending moment EI(s)·(κ − κ_ref) (N·m) of a curvature κ (1/px) against κ_ref (1/px).
    pub fn torque(&self, curvature_per_px: f64, reference_per_px: f64) -> f64 {
        self.stiffness * (curvature_per_px - reference_per_px) / self.pixel_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_moment_at_the_base_is_ei_times_the_curvature_change() {
        let w = Whisker::rat_c1();
        let px = 60e-6;
        let g = TorqueGauge::new(&w, 0.0, px).unwrap();
        // EI(1) = E·π·b⁴/4 of Table 1, independently of the whisker type's own method.
        let ei = 3.3e9 * std::f64::consts::PI * 88e-6f64.powi(4) / 4.0;
        assert!((g.stiffness() / ei - 1.0).abs() < 1e-12);
        // A curvature change of 1/(1000 px) is 1/(0.06 m) in 1/m.
        let m = g.torque(0.0015, 0.0005);
        assert!((m - ei * 0.001 / px).abs() < 1e-12 * m.abs());
    }

    #[test]
    fn stiffness_falls_as_the_fourth_power_of_the_radius() {
        let w = Whisker::rat_c1();
        let px = 1e-4;
        // Halfway to the virtual tip the radius is b/2: EI is 1/16 of the base's.
        let half = 0.5 * w.length() / px;
        let g = TorqueGauge::new(&w, half, px).unwrap();
        assert!((g.stiffness() / w.bending_stiffness_base() - 1.0 / 16.0).abs() < 1e-12);
        assert!(TorqueGauge::new(&w, w.real_length() / px + 1.0, px).is_err());
        assert!(TorqueGauge::new(&w, -1.0, px).is_err());
        assert!(TorqueGauge::new(&w, 1.0, 0.0).is_err());
    }

    #[test]
    fn the_reference_ignores_frames_where_the_whisker_was_lost() {
        assert_eq!(TorqueGauge::reference([1.0, f64::NAN, 3.0]), 2.0);
        assert!(TorqueGauge::reference([f64::NAN]).is_nan());
    }
}
