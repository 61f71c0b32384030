//! What `vibrissa render` draws for one whisker: profiles U(s, t) at the camera's frame times —
//! given (the simulator's snapshots) or made from the fixed-whisker experiment of §2.1.2, the
//! modal shock response (Eq. 6–7) or the quasi-static push U = V·t·Φ(s) of Table 2 — with the truth
//! (base curvature and torque) that tracking the recording should give back, and the frame that
//! holds the whisker ([`Layout`]).

use super::{Camera, Placement, Renderer};
use crate::dynamics::shock::{Shock, ShockKind};
use crate::error::{Error, Result};
use crate::numeric::sampling::MAX_SERIES_SAMPLES;
use crate::statics::{self, QuasiStaticShape, Setup};
use crate::track::{Axis, Direction, Polarity};
use crate::whisker::Whisker;

/// The levels (fractions of full scale) of the background and of the whisker for a polarity: a
/// bright whisker (85 %) on a dark field (5 %), as the paper films it, or a dark whisker (10 %) on a
/// bright field (80 %), as back-lit videos show it.
pub fn default_levels(polarity: Polarity) -> (f64, f64) {
    match polarity {
        Polarity::Bright => (0.05, 0.85),
        Polarity::Dark => (0.80, 0.10),
    }
}

/// Displacement profiles to draw: U (m) on a grid of s (1 at the base), one row per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameProfiles {
    /// The grid of s.
    pub s: Vec<f64>,
    /// The time of each frame (s).
    pub time_s: Vec<f64>,
    /// One profile per frame, `s.len()` values each.
    pub u_m: Vec<Vec<f64>>,
    /// Frame rate of the recording (Hz).
    pub fps: f64,
}

impl FrameProfiles {
    /// FrameProfiles `u_m` (time-major: `time_s.len()` rows of `s.len()` values) at `time_s`. The frame
    /// rate is `fps` when given, else 1/spacing of `time_s`, which must then be uniform (to 1e-6).
    pub fn new(s: Vec<f64>, time_s: Vec<f64>, u_m: &[f64], fps: Option<f64>) -> Result<Self> {
        let (nt, ns) = (time_s.len(), s.len());
        if nt == 0 {
            return Err(Error::invalid("time_s", "empty", "at least one time"));
        }
        if u_m.len() != nt * ns {
            return Err(Error::invalid(
                "U_m",
                format!("{} values", u_m.len()),
                format!("time_s x s = {nt} x {ns} values"),
            ));
        }
        if time_s.iter().any(|v| !v.is_finite()) || time_s.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::invalid(
                "time_s",
                format!("{nt} values"),
                "finite and increasing",
            ));
        }
        let fps = match fps {
            Some(f) if f.is_finite() && f > 0.0 => f,
            Some(f) => return Err(Error::invalid("fps", f, "finite and > 0 Hz")),
            None if nt >= 2 => {
                let dt = (time_s[nt - 1] - time_s[0]) / (nt - 1) as f64;
                if !time_s
                    .windows(2)
                    .all(|w| ((w[1] - w[0]) / dt - 1.0).abs() < 1e-6)
                {
                    return Err(Error::invalid(
                        "fps",
                        "none",
                        "given when time_s is not uniformly spaced",
                    ));
                }
                1.0 / dt
            }
            None => {
                return Err(Error::invalid(
                    "fps",
                    "none",
                    "given for a single profile (it has no frame rate)",
                ));
            }
        };
        Ok(FrameProfiles {
            u_m: u_m.chunks(ns.max(1)).map(<[f64]>::to_vec).collect(),
            s,
            time_s,
            fps,
        })
    }

    /// Checks that `renderer` can draw every profile; the error names the first that it cannot.
    pub fn check(&self, renderer: &Renderer) -> Result<()> {
        for (k, u) in self.u_m.iter().enumerate() {
            renderer.check_profile(u).map_err(|e| match e {
                Error::InvalidParameter {
                    name,
                    value,
                    expected,
                } => Error::InvalidParameter {
                    name: format!("{name} of profile {k} (time {} s)", self.time_s[k]),
                    value,
                    expected,
                },
                other => other,
            })?;
        }
        Ok(())
    }
}

/// The fixed-whisker experiment to draw (§2.1.2, Fig. 1C left).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// The modal shock response of Eq. 6–7 with `modes` clamped–pinned modes.
    Shock {
        /// Number of modes.
        modes: usize,
    },
    /// The quasi-static push U = V·t·Φ(s) of Table 2 (no dynamics).
    QuasiStatic,
}

/// When the camera records the experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Frame rate (Hz).
    pub fps: f64,
    /// Frames recorded before the contact (the straight reference).
    pub before: usize,
    /// Duration recorded after the contact (s).
    pub duration_s: f64,
    /// Where the contact falls between two frames, as a fraction of a frame in [0, 1).
    pub offset: f64,
}

impl Timing {
    /// The defaults of `vibrissa render`: 25 kHz (above the paper's 5 kHz, to resolve the shock),
    /// 5 frames before the contact, 4 ms after it, the contact on a frame.
    pub fn default_shock() -> Self {
        Timing {
            fps: 25_000.0,
            before: 5,
            duration_s: 4e-3,
            offset: 0.0,
        }
    }
}

/// The truth of a drawn experiment: the base curvature (1/m) and torque (N·m) at time t.
#[derive(Debug, Clone)]
pub enum Truth {
    /// The modal shock response (Eq. 6–7).
    Shock(Box<Shock>),
    /// The quasi-static push: M = V·t·dM_qs/d(Vt) and C = M/EI(1) (Table 2).
    QuasiStatic {
        /// V·dM_qs/d(Vt) (N·m/s).
        torque_rate: f64,
        /// V·dC_qs/d(Vt) (1/(m·s)).
        curvature_rate: f64,
    },
}

impl Truth {
    /// Base curvature C(t) (1/m), 0 before the contact.
    pub fn curvature(&self, t: f64) -> f64 {
        match self {
            Truth::Shock(s) => s.curvature(t),
            Truth::QuasiStatic { curvature_rate, .. } => curvature_rate * t.max(0.0),
        }
    }
    /// Base torque M(t) (N·m), 0 before the contact.
    pub fn torque(&self, t: f64) -> f64 {
        match self {
            Truth::Shock(s) => s.torque(t),
            Truth::QuasiStatic { torque_rate, .. } => torque_rate * t.max(0.0),
        }
    }
}

/// The fixed-whisker experiment at `contact` ε and object velocity `velocity` (m/s), sampled at the
/// camera's frame times from `timing.before` frames before the contact, on a grid of s of about
/// half a pixel of arc (`pixel_size_m`) from the base to the contact.
pub fn fixed_experiment(
    whisker: &Whisker,
    contact: f64,
    velocity: f64,
    motion: Motion,
    timing: Timing,
    pixel_size_m: f64,
) -> Result<(FrameProfiles, Truth)> {
    let shock = match motion {
        Motion::Shock { modes } => Some(Shock::new(
            whisker,
            contact,
            ShockKind::Fixed { velocity },
            modes,
        )?),
        Motion::QuasiStatic => None,
    };
    let eps = whisker.check_contact(contact)?;
    let vmax = crate::dynamics::shock::MAX_VELOCITY;
    if !(velocity.is_finite() && velocity > 0.0 && velocity <= vmax) {
        return Err(Error::invalid(
            "velocity",
            velocity,
            format!("in (0, {vmax}] m/s"),
        ));
    }
    crate::track::profile::check_pixel_size(pixel_size_m)?;
    let Timing {
        fps,
        before,
        duration_s,
        offset,
    } = timing;
    let fps = crate::numeric::sampling::check_rate("fps", fps)?;
    if !(offset.is_finite() && (0.0..1.0).contains(&offset)) {
        return Err(Error::invalid("offset", offset, "in [0, 1) frame"));
    }
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(Error::invalid("duration", duration_s, "finite and > 0 s"));
    }
    let after = (duration_s * fps).round();
    if after + before as f64 > 1e6 {
        return Err(Error::invalid(
            "duration",
            format!("{duration_s} s with before = {before} frames"),
            "such that before plus the frames of the duration are at most 1e6",
        ));
    }
    let arc = whisker.length() * (1.0 - eps);
    let n = ((2.0 * arc / pixel_size_m).ceil() as usize).clamp(2, 200_000) + 1;
    let s: Vec<f64> = (0..n)
        .map(|k| (1.0 - (1.0 - eps) * k as f64 / (n - 1) as f64).max(eps))
        .collect();
    let frames = before + after as usize + 1;
    // The profiles are held in memory (8 bytes per sample); the frames are drawn one at a time.
    if (frames as f64) * (n as f64) > MAX_SERIES_SAMPLES {
        return Err(Error::invalid(
            "duration",
            duration_s,
            format!(
                "short enough that {frames} frames x {n} samples of s stay under \
                 {MAX_SERIES_SAMPLES:e} (or a lower fps, or a larger pixel size)"
            ),
        ));
    }
    let time_s: Vec<f64> = (0..frames)
        .map(|j| (j as f64 - before as f64 - offset) / fps)
        .collect();
    let (u_m, truth) = match shock {
        Some(sh) => {
            let grid = sh.profile_grid(&s)?;
            let u = time_s.iter().map(|&t| grid.at(t)).collect();
            (u, Truth::Shock(Box::new(sh)))
        }
        None => {
            let shape = QuasiStaticShape::fixed(eps);
            let phi: Vec<f64> = s.iter().map(|&x| shape.value(x)).collect();
            let u = time_s
                .iter()
                .map(|&t| phi.iter().map(|p| velocity * t.max(0.0) * p).collect())
                .collect();
            let truth = Truth::QuasiStatic {
                torque_rate: velocity * statics::torque_rate(whisker, Setup::Fixed, eps)?,
                curvature_rate: velocity * statics::curvature_rate(whisker, Setup::Fixed, eps)?,
            };
            (u, truth)
        }
    };
    Ok((
        FrameProfiles {
            s,
            time_s,
            u_m,
            fps,
        },
        truth,
    ))
}

/// The frame that holds a drawn whisker: its size and where the base sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Frame width (columns).
    pub width: usize,
    /// Frame height (rows).
    pub height: usize,
    /// The whisker's base (pixels, pixel centres at integers).
    pub placement: Placement,
}

/// The margin (pixels) kept between the whisker's base and the frame's edge.
pub const MARGIN_PX: f64 = 10.0;

impl Layout {
    /// The smallest frame that holds `profiles` of `whisker` pointing along `direction`: the arc
    /// drawn and the range of deflections, plus the whisker's half-width, four blur widths and
    /// [`MARGIN_PX`] on each side; the base [`MARGIN_PX`] in from the edge it leaves from.
    pub fn fit(
        whisker: &Whisker,
        profiles: &FrameProfiles,
        pixel_size_m: f64,
        blur_px: f64,
        direction: Direction,
    ) -> Result<Self> {
        crate::track::profile::check_pixel_size(pixel_size_m)?;
        let px = pixel_size_m;
        let arc_px = profiles
            .s
            .iter()
            .fold(0.0f64, |m, &s| m.max(whisker.length() * (1.0 - s) / px));
        let (umin, umax) = profiles
            .u_m
            .iter()
            .flatten()
            .filter(|u| u.is_finite())
            .fold((0.0f64, 0.0f64), |(lo, hi), &u| {
                (lo.min(u / px), hi.max(u / px))
            });
        let pad = whisker.base_radius() / px + 4.0 * blur_px.max(0.0) + MARGIN_PX;
        let long = (arc_px + 2.0 * MARGIN_PX).ceil();
        let across = (umax - umin + 2.0 * pad).ceil();
        let b_across = (pad - umin).round();
        let along = if direction.increasing {
            MARGIN_PX
        } else {
            long - 1.0 - MARGIN_PX
        };
        let (width, height, x, y) = match direction.axis {
            Axis::X => (long, across, along, b_across),
            Axis::Y => (across, long, b_across, along),
        };
        Ok(Layout {
            width: width as usize,
            height: height as usize,
            placement: Placement {
                base_x: x,
                base_y: y,
                direction,
            },
        })
    }

    /// A frame of `width` × `height` with the base at `base` (x, y), or by default [`MARGIN_PX`]
    /// in from the edge the whisker leaves from, centred across.
    pub fn sized(
        width: usize,
        height: usize,
        base: Option<[f64; 2]>,
        direction: Direction,
    ) -> Self {
        let (sw, sh) = (width as f64, height as f64);
        let [x, y] = base.unwrap_or(match (direction.axis, direction.increasing) {
            (Axis::X, true) => [MARGIN_PX, sh / 2.0],
            (Axis::X, false) => [sw - 1.0 - MARGIN_PX, sh / 2.0],
            (Axis::Y, true) => [sw / 2.0, MARGIN_PX],
            (Axis::Y, false) => [sw / 2.0, sh - 1.0 - MARGIN_PX],
        });
        Layout {
            width,
            height,
            placement: Placement {
                base_x: x,
                base_y: y,
                direction,
            },
        }
    }

    /// `camera` with this frame's size.
    pub fn camera(&self, camera: Camera) -> Camera {
        Camera {
            width: self.width,
            height: self.height,
            ..camera
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rat() -> Whisker {
        Whisker::preset("rat-c1").unwrap()
    }

    #[test]
    fn the_quasi_static_push_is_table_2_in_time() {
        // Independent of the code under test: U(ε) = V·t by the boundary condition of Table 2, and
        // the base torque EI(1)/L²·U''(1) with U'' taken by a finite difference of the profile.
        let w = rat();
        let (eps, v) = (0.4, 0.5);
        let timing = Timing {
            fps: 10_000.0,
            before: 2,
            duration_s: 1e-3,
            offset: 0.25,
        };
        let (p, truth) = fixed_experiment(&w, eps, v, Motion::QuasiStatic, timing, 60e-6).unwrap();
        assert_eq!(p.time_s.len(), 2 + 10 + 1);
        assert!((p.time_s[2] + 0.25e-4).abs() < 1e-15, "{}", p.time_s[2]);
        let last = p.u_m.len() - 1;
        let t = p.time_s[last];
        let tip = p.u_m[last][p.s.len() - 1];
        assert!((p.s[p.s.len() - 1] - eps).abs() < 1e-15);
        assert!(
            (tip / (v * t) - 1.0).abs() < 1e-12,
            "U(ε) = {tip}, V t = {}",
            v * t
        );
        // Second difference of the drawn profile at the base (s = 1 is the first sample).
        let h = p.s[0] - p.s[1];
        let u = &p.u_m[last];
        let d2 = (2.0 * u[0] - 5.0 * u[1] + 4.0 * u[2] - u[3]) / (h * h);
        let m = w.bending_stiffness_base() / (w.length() * w.length()) * d2;
        assert!(
            (m / truth.torque(t) - 1.0).abs() < 1e-3,
            "{m} vs {}",
            truth.torque(t)
        );
        assert!(
            (truth.curvature(t) * w.bending_stiffness_base() / truth.torque(t) - 1.0).abs() < 1e-12
        );
        assert_eq!(truth.torque(p.time_s[0]), 0.0);
    }

    #[test]
    fn the_shock_truth_is_the_modal_response() {
        let w = rat();
        let timing = Timing::default_shock();
        let (p, truth) =
            fixed_experiment(&w, 0.44, 0.689, Motion::Shock { modes: 20 }, timing, 60e-6).unwrap();
        let sh = Shock::new(&w, 0.44, ShockKind::Fixed { velocity: 0.689 }, 20).unwrap();
        for (k, &t) in p.time_s.iter().enumerate().step_by(17) {
            assert_eq!(truth.torque(t), sh.torque(t));
            let j = p.s.len() / 2;
            let u = sh.profile(p.s[j], t).unwrap();
            assert!((p.u_m[k][j] - u).abs() <= 1e-12 * u.abs().max(1e-9), "{k}");
        }
    }

    #[test]
    fn bad_timing_names_the_parameter() {
        let w = rat();
        let base = Timing::default_shock();
        let cases = [
            (
                Timing {
                    duration_s: 0.0,
                    ..base
                },
                "duration",
            ),
            (
                Timing {
                    duration_s: 100.0,
                    ..base
                },
                "duration",
            ),
            (
                Timing {
                    offset: 1.0,
                    ..base
                },
                "offset",
            ),
            (
                Timing {
                    fps: f64::NAN,
                    ..base
                },
                "fps",
            ),
        ];
        for (t, name) in cases {
            let e = fixed_experiment(&w, 0.4, 0.5, Motion::QuasiStatic, t, 60e-6).unwrap_err();
            assert!(e.to_string().contains(name), "{e}");
        }
        let e = fixed_experiment(&w, 0.4, -1.0, Motion::QuasiStatic, base, 60e-6).unwrap_err();
        assert!(e.to_string().contains("velocity"), "{e}");
    }

    #[test]
    fn the_fitted_frame_holds_the_whole_whisker() {
        // The arc from the base to the contact and the largest deflection, drawn at the layout's
        // placement, stay inside the frame by the margin, in every direction.
        let w = rat();
        let (p, _) = fixed_experiment(
            &w,
            0.3,
            0.5,
            Motion::QuasiStatic,
            Timing::default_shock(),
            60e-6,
        )
        .unwrap();
        let arc = w.length() * 0.7 / 60e-6;
        let umax = p.u_m.iter().flatten().fold(0.0f64, |m, u| m.max(*u)) / 60e-6;
        for d in ["+x", "-x", "+y", "-y"] {
            let dir = Direction::parse(d).unwrap();
            let l = Layout::fit(&w, &p, 60e-6, 1.0, dir).unwrap();
            let (bx, by) = (l.placement.base_x, l.placement.base_y);
            let sign = if dir.increasing { 1.0 } else { -1.0 };
            let (tip_x, tip_y, side_x, side_y) = match dir.axis {
                Axis::X => (bx + sign * arc, by, bx, by + umax),
                Axis::Y => (bx, by + sign * arc, bx + umax, by),
            };
            for (x, y) in [(bx, by), (tip_x, tip_y), (side_x, side_y)] {
                assert!(
                    x >= MARGIN_PX - 1.0
                        && x <= l.width as f64 - MARGIN_PX
                        && y >= MARGIN_PX - 1.0
                        && y <= l.height as f64 - MARGIN_PX,
                    "{d}: ({x}, {y}) outside {}x{}",
                    l.width,
                    l.height
                );
            }
        }
    }

    #[test]
    fn profiles_need_a_frame_rate_and_their_shape() {
        let s = vec![1.0, 0.5];
        assert!(FrameProfiles::new(s.clone(), vec![0.0, 1e-3], &[0.0; 4], None).is_ok());
        let p = FrameProfiles::new(s.clone(), vec![0.0, 1e-3, 3e-3], &[0.0; 6], None).unwrap_err();
        assert!(p.to_string().contains("fps"), "{p}");
        let p = FrameProfiles::new(s.clone(), vec![0.0], &[0.0; 2], None).unwrap_err();
        assert!(p.to_string().contains("fps"), "{p}");
        let p = FrameProfiles::new(s, vec![0.0, 1e-3], &[0.0; 3], None).unwrap_err();
        assert!(p.to_string().contains("U_m"), "{p}");
        let fps = FrameProfiles::new(vec![1.0, 0.5], vec![0.0, 2e-4], &[0.0; 4], None)
            .unwrap()
            .fps;
        assert!((fps - 5000.0).abs() < 1e-9);
    }
}
