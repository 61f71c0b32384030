//! Whisker tracking in high-speed video (§2.2, §3.1): frames in memory → sub-pixel positions per
//! column ([`barycenter`]) → profile on an arc-length grid, displacement, smoothing, clamped cubic
//! fit and base curvature ([`profile`]) → base torque M = K·C.
//!
//! [`Tracker`] holds the region, base and direction and tracks frames (in parallel over a batch);
//! [`CurvatureModel`] turns a profile and a reference into U(s), C and M for a given whisker;
//! [`wavefront`] follows the minimum of the deflection after a shock (§3.3.1); [`whisking`] removes
//! the rigid motion of a whisking experiment by sine fits (§2.2, second bullet); [`tracked`] holds
//! a whole recording's tracked positions and turns them into profiles.

pub mod background;
pub mod barycenter;
pub mod frame;
pub mod profile;
pub mod run;
pub mod tracked;
pub mod wavefront;
pub mod whisking;

pub use background::{Background, Polarity};
pub use barycenter::{Axis, BarycenterOptions, Direction, Roi, barycenters};
pub use frame::{Frame, Pixels, Sample, SharedBytes, Values};
pub use profile::{ClampedCubic, WhiskerInImage, arc_profile, mean_profile, sliding_mean};
pub use run::{BackgroundChoice, InMemory, TrackOutput, TrackRun, WhiskingReference};
pub use tracked::{
    TrackedProfiles, WhiskingSettings, arc_grid_px, direction_of_vector, direction_vector, rows_in,
    whisking_displacements,
};
pub use wavefront::front_position;
pub use whisking::{ProfileSeries, PulsationRanges, SineFit, WhiskingCorrection};

use crate::error::{Error, Result};
use crate::whisker::Whisker;
use rayon::prelude::*;

/// Where and how to look for the whisker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackConfig {
    /// The region searched.
    pub roi: Roi,
    /// The base and the direction toward the tip.
    pub geometry: WhiskerInImage,
    /// Polarity, window and contrast threshold of the barycenters.
    pub barycenter: BarycenterOptions,
}

/// Tracks the whisker in frames of one size.
#[derive(Debug, Clone)]
pub struct Tracker {
    config: TrackConfig,
    grid_px: Vec<f64>,
}

impl Tracker {
    /// A tracker for `width × height` frames. The arc-length grid runs from 0 in steps of one pixel
    /// to the farthest tracked line from the base; the region must reach in front of the base.
    pub fn new(config: TrackConfig, width: usize, height: usize) -> Result<Self> {
        let r = config.roi;
        let roi = Roi::new(r.x0, r.y0, r.x1, r.y1, width, height)?;
        let g = config.geometry;
        let (w, h) = (width as f64, height as f64);
        if !(g.base_x >= -w && g.base_x <= 2.0 * w && g.base_y >= -h && g.base_y <= 2.0 * h) {
            return Err(Error::invalid(
                "base",
                format!("{},{}", g.base_x, g.base_y),
                format!("within one frame size of the {width}×{height} image"),
            ));
        }
        let lines = roi.lines(config.geometry.direction.axis);
        let far = lines
            .map(|l| config.geometry.along(l))
            .fold(f64::NEG_INFINITY, f64::max);
        if far.is_nan() || far < 1.0 {
            return Err(Error::invalid(
                "roi",
                format!("{},{},{},{}", r.x0, r.y0, r.x1, r.y1),
                "a region reaching in front of the base, in the direction of the tip",
            ));
        }
        let grid_px = (0..=far.floor() as usize).map(|k| k as f64).collect();
        Ok(Tracker { config, grid_px })
    }

    /// The configuration.
    pub fn config(&self) -> &TrackConfig {
        &self.config
    }

    /// The lines tracked (columns for a whisker along x, rows along y).
    pub fn lines(&self) -> std::ops::Range<usize> {
        self.config.roi.lines(self.config.geometry.direction.axis)
    }

    /// Arc length from the base of the profile samples (pixels).
    pub fn grid_px(&self) -> &[f64] {
        &self.grid_px
    }

    /// Sub-pixel whisker position across each line of `frame` (see [`barycenters`]).
    pub fn positions(
        &self,
        frame: &Frame,
        background: Option<&Background>,
        out: &mut Vec<f64>,
    ) -> Result<()> {
        let c = &self.config;
        barycenters(
            frame,
            background,
            &c.roi,
            c.geometry.direction.axis,
            &c.barycenter,
            out,
        )
    }

    /// [`Tracker::positions`] of a batch of frames, in parallel: `out` holds one row of
    /// `lines().len()` positions per frame.
    pub fn positions_batch(
        &self,
        frames: &[Frame],
        background: Option<&Background>,
        out: &mut Vec<f64>,
    ) -> Result<()> {
        let n = self.lines().len();
        out.clear();
        out.resize(frames.len() * n, f64::NAN);
        out.par_chunks_mut(n.max(1))
            .zip(frames.par_iter())
            .try_for_each_init(Vec::new, |buf, (row, f)| {
                self.positions(f, background, buf)?;
                row.copy_from_slice(buf);
                Ok(())
            })
    }

    /// The profile of tracked `positions` on [`Tracker::grid_px`] (pixels across, from the base).
    pub fn profile(&self, positions: &[f64], out: &mut Vec<f64>) {
        arc_profile(
            &self.config.geometry,
            self.lines(),
            positions,
            &self.grid_px,
            out,
        )
    }
}

/// The whisker-dependent part: pixel scale, smoothing, L and the torque constant K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvatureModel {
    /// Size of a pixel in the object plane (m).
    pub pixel_size_m: f64,
    /// Sliding-window width of the smoothing (samples of the 1-pixel grid; §2.2 uses 10).
    pub smooth_px: usize,
    /// L = b/α of the whisker (m), for s = 1 − a/L.
    pub length_m: f64,
    /// K of M = K·C (N·m²): a calibration (§3.1) or EI at the base, Eπb⁴/4 (Eq. 2).
    pub stiffness_nm2: f64,
}

/// U, C and M of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseCurvature {
    /// Smoothed displacement on the grid (m); NaN where untracked.
    pub u_m: Vec<f64>,
    /// The fitted cubic (None when too few samples are tracked).
    pub fit: Option<ClampedCubic>,
    /// C = U''(base) (1/m); NaN without a fit.
    pub curvature_per_m: f64,
    /// M = K·C (N·m).
    pub torque_nm: f64,
}

pub use crate::trace::torque::MAX_CALIBRATION_NM2;

impl CurvatureModel {
    /// The model of `whisker` seen at `pixel_size_m`, with K = `calibration` when given (N·m²), else
    /// the whisker's EI at the base.
    pub fn new(
        whisker: &Whisker,
        pixel_size_m: f64,
        smooth_px: usize,
        calibration: Option<f64>,
    ) -> Result<Self> {
        let pixel_size_m = profile::check_pixel_size(pixel_size_m)?;
        let stiffness_nm2 = match calibration {
            Some(k) if k.is_finite() && k != 0.0 && k.abs() <= MAX_CALIBRATION_NM2 => k,
            Some(k) => {
                return Err(Error::invalid(
                    "calibration K",
                    k,
                    format!("≠ 0 and in [-{MAX_CALIBRATION_NM2}, {MAX_CALIBRATION_NM2}] N·m²"),
                ));
            }
            None => whisker.bending_stiffness_base(),
        };
        Ok(CurvatureModel {
            pixel_size_m,
            smooth_px,
            length_m: whisker.length(),
            stiffness_nm2,
        })
    }

    /// Arc length from the base (m) of the grid samples.
    pub fn arc_m(&self, grid_px: &[f64]) -> Vec<f64> {
        grid_px.iter().map(|g| g * self.pixel_size_m).collect()
    }

    /// s = 1 − a/L of the grid samples (1 at the base).
    pub fn s(&self, grid_px: &[f64]) -> Vec<f64> {
        grid_px
            .iter()
            .map(|g| 1.0 - g * self.pixel_size_m / self.length_m)
            .collect()
    }

    /// U = (profile − reference)·pixel size, smoothed, fitted, and C and M at the base.
    pub fn analyse(
        &self,
        grid_px: &[f64],
        reference_px: &[f64],
        profile_px: &[f64],
    ) -> BaseCurvature {
        let raw: Vec<f64> = profile_px
            .iter()
            .zip(reference_px)
            .map(|(p, r)| (p - r) * self.pixel_size_m)
            .collect();
        let u_m = sliding_mean(&raw, self.smooth_px);
        let fit = ClampedCubic::fit(&self.arc_m(grid_px), &u_m);
        let curvature_per_m = fit.map_or(f64::NAN, |f| f.base_curvature());
        BaseCurvature {
            u_m,
            fit,
            curvature_per_m,
            torque_nm: self.stiffness_nm2 * curvature_per_m,
        }
    }
}

#[cfg(test)]
mod tests;
