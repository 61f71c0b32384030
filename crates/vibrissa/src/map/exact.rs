//! Detection-time maps from the simulator with exact geometry (`vibrissa map --engine exact`,
//! issue 16 item 4): the cells, thresholds and detectors of [`crate::map::fem`], with the base torque
//! of the large-deflection whisker ([`crate::simulate::exact`]) against a pole at its true position.
//!
//! - **The pole** of a cell (ε, R) stands where the *rigid* whisker, rotated to φ_c = Rφ₀, has its
//!   point at the arc length σ_c = L(1 − ε) from the base: R(φ_c)·r₀(σ_c), r₀ the rest shape. For a
//!   straight whisker that is d(cos φ_c, sin φ_c), the place [`crate::simulate::Pole::from_object`]
//!   gives the fem engine's object; for a curved one (`rest`, the parabola y = a·x²) the point of the
//!   rest curve. It stands on the protraction side, fixed; contacts are unilateral and frictionless,
//!   the contact point slides along the deformed whisker, and the whisker can slip past the pole.
//! - **Thresholds**: σ_w and σ_M̃ from one period of the exact simulator's own steady free whisking
//!   (with its rest curvature), fitted by a sinusoid at Ω as the fem engine does. For a curved
//!   whisker or a large amplitude the free torque also has harmonics (centrifugal and geometric
//!   terms); the fit keeps its component at Ω, and the pre-onset warm-up is that sinusoid.
//! - **Shortened runs** (speed): as in the modal engine, a cell is first simulated until
//!   [`PROBE_S`] after its rigid contact time, then [`PROBE_GROWTH`] times longer each time while a
//!   detector has not fired and the contact has not ended, up to the fem engine's full run. The
//!   simulator's steps do not depend on the run's length, so the result is the full run's (tested).
//! - **No sensor noise** (`noise_rms` must be 0); a cell's run starts at the end of a retraction
//!   (φ = −φ₀) in the linearized steady state of the whisking ([`crate::simulate::Start::Steady`]).
//!
//! Cells are computed in parallel (rayon), each on its own, and returned in the order given.

use crate::detect::Contact;
use crate::error::{Error, Result};
use crate::map::config::{check_phase, contact_span};
use crate::map::simulated::SimulatedDetector;
use crate::map::{Cell, CellResult, DetectionEngine, MapConfig, PROBE_GROWTH, PROBE_S};
use crate::simulate::experiments::contact_intervals;
use crate::simulate::{
    BaseMotion, ExactOptions, Experiment, Geometry, Pole, Side, Simulation, simulate,
};
use crate::whisker::Whisker;
use rayon::prelude::*;

/// A detection map on the exact-geometry simulator.
#[derive(Debug, Clone)]
pub struct ExactDetectionMap {
    whisker: Whisker,
    elements: usize,
    options: ExactOptions,
    detector: SimulatedDetector,
}

impl ExactDetectionMap {
    /// Validates the settings (noise must be 0), and computes the steady free whisking of the exact
    /// simulator with `elements` segments and `options` (the rest shape, the integrator's ρ∞ and
    /// substeps; their poles are replaced by the map's), and the thresholds from it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad settings, sensor noise or an element count outside the
    /// simulator's range; the simulator's errors.
    pub fn new(
        whisker: &Whisker,
        config: MapConfig,
        elements: usize,
        options: ExactOptions,
    ) -> Result<Self> {
        let free = ExactOptions {
            poles: Some(Vec::new()),
            ..options.clone()
        };
        let map = ExactDetectionMap {
            whisker: *whisker,
            elements,
            options: options.clone(),
            detector: SimulatedDetector::new(config, "exact", |c| {
                let w = c.whisking;
                let mut one_period = Experiment::new(
                    *whisker,
                    BaseMotion::Whisking(w),
                    Vec::new(),
                    1.0 / w.frequency,
                    c.rate,
                );
                one_period.model.elements = elements;
                one_period.model.geometry = Geometry::Exact(free.clone());
                simulate(&one_period)
            })?,
        };
        Ok(map)
    }

    /// Checks that (contact, phase) is a valid cell: ε in (s_tip, 1), R in (−1, 1).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `contact` or `phase`.
    pub fn check_cell(&self, contact: f64, phase: f64) -> Result<()> {
        self.experiment(
            Cell {
                contact,
                phase,
                index: 0,
            },
            None,
        )
        .map(|_| ())
    }

    /// σ_w of the exact-geometry whisker (N·m).
    pub fn sigma_w(&self) -> f64 {
        self.detector.sigma_w
    }
    /// σ_M̃ of the exact-geometry whisker (N·m).
    pub fn sigma_filtered(&self) -> f64 {
        self.detector.sigma_filtered
    }

    /// The pole of a cell (m): where the rigid whisker, at the base angle φ_c = Rφ₀, has its point
    /// at the arc length L(1 − ε).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `contact` or `phase`.
    pub fn pole_position(&self, contact: f64, phase: f64) -> Result<[f64; 2]> {
        let sigma = self
            .whisker
            .distance_from_contact(self.whisker.check_contact(contact)?);
        check_phase(phase)?;
        let phi = phase * self.detector.config.whisking.amplitude;
        let [x, y] = self.options.rest.point(sigma);
        let (s, c) = phi.sin_cos();
        Ok([c * x - s * y, s * x + c * y])
    }

    /// The full run's length of a cell (s): the fem engine's, until a quarter cycle after the
    /// rigid whisker leaves the pole (or the window ends).
    fn full_duration(&self, phase: f64) -> f64 {
        let c = &self.detector.config;
        let w = self.detector.cell_whisking();
        self.detector.rigid_contact_time(phase)
            + contact_span(phase, &w, c.max_delay_s)
            + 0.25 / w.frequency
    }

    /// The experiment of a cell, `duration` long (`None`: the full run).
    fn experiment(&self, cell: Cell, duration: Option<f64>) -> Result<Experiment> {
        let position = self.pole_position(cell.contact, cell.phase)?;
        let c = &self.detector.config;
        let w = self.detector.cell_whisking();
        let mut exp = Experiment::new(
            self.whisker,
            BaseMotion::Whisking(w),
            Vec::new(),
            duration.unwrap_or_else(|| self.full_duration(cell.phase)),
            c.rate,
        );
        exp.model.elements = self.elements;
        exp.model.geometry = Geometry::Exact(ExactOptions {
            poles: Some(vec![Pole::fixed(position, Side::Protraction)]),
            ..self.options.clone()
        });
        Ok(exp)
    }

    /// The detection times of a cell from one run of it.
    fn detect(&self, cell: Cell, sim: &Simulation) -> Result<(Contact, Option<f64>, Option<f64>)> {
        let w = self.detector.cell_whisking();
        let Some((first, end)) = contact_intervals(&sim.events, 0, 0.25 / w.frequency)
            .into_iter()
            .next()
        else {
            return Err(Error::Numerical {
                context: "map --engine exact",
                detail: format!("no contact at ε = {}, R = {}", cell.contact, cell.phase),
            });
        };
        let contact = Contact {
            onset_s: first.time,
            end_s: end,
        };
        let (total, filtered) = self.detector.taus(&w, &sim.torque, contact)?;
        Ok((contact, total, filtered))
    }

    /// One cell, on runs that grow until both detectors have fired, the contact has ended (a
    /// quarter cycle without contact followed its last release within the run), or the run is the
    /// full one.
    fn cell(&self, cell: Cell, shortened: bool) -> Result<CellResult> {
        let full = self.full_duration(cell.phase);
        let t_c = self.detector.rigid_contact_time(cell.phase);
        let free_time = 0.25 / self.detector.config.whisking.frequency;
        let mut duration = if shortened {
            (t_c + PROBE_S).min(full)
        } else {
            full
        };
        loop {
            let sim = simulate(&self.experiment(cell, Some(duration))?)?;
            let run_end = sim.time.last().copied().unwrap_or(0.0);
            let found = match self.detect(cell, &sim) {
                Ok(found) => Some(found),
                // Not yet touched in a short run: run longer.
                Err(Error::Numerical { .. }) if duration < full => None,
                Err(e) => return Err(e),
            };
            if let Some((contact, tau_total_s, tau_filtered_s)) = found {
                let fired = tau_total_s.is_some() && tau_filtered_s.is_some();
                let ended = contact.end_s.is_some_and(|e| e + free_time <= run_end);
                if fired || ended || duration >= full {
                    return Ok(CellResult {
                        cell,
                        tau_total_s,
                        tau_filtered_s,
                    });
                }
            }
            duration = (t_c + PROBE_GROWTH * (duration - t_c)).min(full);
        }
    }

    /// Every cell, in parallel, in the order given; `on_done` is called as each cell finishes.
    ///
    /// # Errors
    /// Bad cells (checked before any work) and the simulator's errors.
    pub fn compute(
        &self,
        cells: &[Cell],
        on_done: &(dyn Fn(&CellResult) + Sync),
    ) -> Result<Vec<CellResult>> {
        for c in cells {
            self.experiment(*c, None)?;
        }
        cells
            .par_iter()
            .map(|&c| {
                let r = self.cell(c, true)?;
                on_done(&r);
                Ok(r)
            })
            .collect()
    }
}

impl DetectionEngine for ExactDetectionMap {
    fn config(&self) -> &MapConfig {
        &self.detector.config
    }
    fn sigma_w(&self) -> f64 {
        ExactDetectionMap::sigma_w(self)
    }
    fn sigma_filtered(&self) -> f64 {
        ExactDetectionMap::sigma_filtered(self)
    }
    fn check_cell(&self, contact: f64, phase: f64) -> Result<()> {
        ExactDetectionMap::check_cell(self, contact, phase)
    }
    fn compute(
        &self,
        cells: &[Cell],
        on_done: &(dyn Fn(&CellResult) + Sync),
    ) -> Result<Vec<CellResult>> {
        ExactDetectionMap::compute(self, cells, on_done)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elastica::RestShape;
    use crate::map::Grid;
    use crate::map::fem::FemDetectionMap;
    use crate::simulate::Object;

    /// The map settings of the checks: rat C1, the paper's detectors, 10 kHz, whisking at 1°.
    fn small_amplitude() -> MapConfig {
        let mut config = MapConfig {
            rate: 10_000.0,
            ..MapConfig::paper()
        };
        config.whisking.amplitude = 1f64.to_radians();
        config
    }

    /// At 1° the deflections are small and the exact engine is the fem engine's linear model: the
    /// same cone, the same unilateral plastic contact, the pole where the fem engine's object is.
    /// Expected agreement: σ_w within 0.5 % (the chain's h² discretization at 40 segments against
    /// quintic elements), and each detection time within one output sample (0.1 ms) plus the
    /// difference of the two onsets (each simulator places its onset between samples; within a
    /// step, so 1.5 samples in all), since docs/simulator.md measures the torques within 1.7 % of
    /// the peak 4 ms after an onset — except in the bounces after the impact, where the two differ
    /// by up to 12 % (both depend there on modes above the Nyquist frequency), which can move a
    /// crossing to another bounce (one of 23 here, by 32 samples). So: the same cells detected,
    /// nine in ten of the times within 1.5 samples.
    /// The results do not depend on the number of threads. (40 segments, 30 fem elements, 12 cells:
    /// about 2 s in the test profile.)
    #[test]
    fn at_small_amplitude_the_exact_map_is_the_fem_map() {
        let w = Whisker::rat_c1();
        let config = small_amplitude();
        let exact = ExactDetectionMap::new(&w, config, 40, ExactOptions::default()).unwrap();
        let fem = FemDetectionMap::new(&w, config, 30).unwrap();
        assert!((exact.sigma_w() / fem.sigma_w() - 1.0).abs() < 5e-3);
        assert!((exact.sigma_filtered() / fem.sigma_filtered() - 1.0).abs() < 5e-3);
        let grid = Grid {
            contacts: vec![0.2, 0.5, 0.8],
            phases: vec![-0.8, -0.3, 0.3, 0.8],
        };
        let cells = grid.cells();
        let x = exact.compute(&cells, &|_| ()).unwrap();
        let y = fem.compute(&cells, &|_| ()).unwrap();
        let sample = 1.0 / config.rate;
        let (mut within, mut detected) = (0, 0);
        let mut shifts = Vec::new();
        for (a, b) in x.iter().zip(&y) {
            assert_eq!(a.cell, b.cell);
            for (p, q) in [
                (a.tau_total_s, b.tau_total_s),
                (a.tau_filtered_s, b.tau_filtered_s),
            ] {
                assert_eq!(p.is_some(), q.is_some(), "{a:?} vs {b:?}");
                if let (Some(p), Some(q)) = (p, q) {
                    detected += 1;
                    within += usize::from((p - q).abs() <= 1.5 * sample);
                    shifts.push((p - q) / sample);
                }
            }
        }
        assert!(detected >= 18, "{detected} detections");
        assert!(
            10 * within >= 9 * detected,
            "{within} of {detected} within a sample: {shifts:?}"
        );
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| exact.compute(&cells, &|_| ()).unwrap());
        assert_eq!(x, one);
    }

    /// The shortened runs give the full run's result (the simulator's steps do not depend on the
    /// run's length), on a cell detected early (short runs used) and on one whose total-torque
    /// detector never fires (grown to the full run).
    #[test]
    fn shortened_runs_give_the_full_runs_result() {
        let w = Whisker::rat_c1();
        let exact =
            ExactDetectionMap::new(&w, small_amplitude(), 16, ExactOptions::default()).unwrap();
        for (contact, phase) in [(0.6, 0.0), (0.3, 0.8)] {
            let cell = Cell {
                contact,
                phase,
                index: 0,
            };
            let short = exact.cell(cell, true).unwrap();
            assert_eq!(short, exact.cell(cell, false).unwrap());
            assert!(short.tau_filtered_s.is_some(), "{short:?}");
        }
    }

    /// The pole of a cell: for a straight whisker where `Pole::from_object` puts the fem engine's
    /// object (d at φ_c); for a curved one on the rigid rest curve rotated to φ_c, at the arc length
    /// L(1 − ε). Then, whisking slowly (2 Hz, 1°: the inertial deflection, ∝ Ω², is negligible),
    /// the whisker touches it at the base angle φ_c, up to the chain's chord: between two nodes
    /// the 64 straight segments stand off the curve by up to κ₀h²/8 ≈ 3 µm (κ₀ ≤ 2a = 40 /m,
    /// h = 0.75 mm), 1.1e-4 rad seen from the base at 2.6 cm; the tolerance is 3e-4 rad (φ_c is
    /// 5.2e-3 rad).
    #[test]
    fn the_pole_is_where_the_rigid_whisker_meets_it() {
        let w = Whisker::rat_c1();
        let mut config = small_amplitude();
        let phi = 0.3 * config.whisking.amplitude;
        let straight = ExactDetectionMap::new(&w, config, 16, ExactOptions::default()).unwrap();
        let d = w.distance_from_contact(0.5);
        let from_object = Pole::from_object(&Object::fixed_at_angle(d, phi)).unwrap();
        let p = straight.pole_position(0.5, 0.3).unwrap();
        for k in 0..2 {
            assert!((p[k] - from_object.position[k]).abs() < 1e-15, "{p:?}");
        }
        config.whisking.frequency = 2.0;
        let rest = RestShape::parabola(20.0).unwrap();
        let curved = ExactDetectionMap::new(
            &w,
            config,
            64,
            ExactOptions {
                rest,
                ..Default::default()
            },
        )
        .unwrap();
        let p = curved.pole_position(0.5, 0.3).unwrap();
        let r0 = rest.point(d);
        assert!((p[0].hypot(p[1]) / r0[0].hypot(r0[1]) - 1.0).abs() < 1e-12);
        let turned = p[1].atan2(p[0]) - r0[1].atan2(r0[0]);
        assert!((turned - phi).abs() < 1e-12, "{turned} vs {phi}");
        let cell = Cell {
            contact: 0.5,
            phase: 0.3,
            index: 0,
        };
        let t_c = curved.detector.rigid_contact_time(0.3);
        let sim = simulate(&curved.experiment(cell, Some(t_c + 0.01)).unwrap()).unwrap();
        let onset = sim.events.first().expect("a contact");
        assert!((onset.angle - phi).abs() < 3e-4, "{} vs {phi}", onset.angle);
    }

    /// Bad settings and cells are refused naming the parameter.
    #[test]
    fn bad_settings_are_refused() {
        let w = Whisker::rat_c1();
        let noisy = MapConfig {
            noise_rms: 1e-9,
            ..small_amplitude()
        };
        let err = ExactDetectionMap::new(&w, noisy, 16, ExactOptions::default()).unwrap_err();
        assert!(err.to_string().contains("noise"), "{err}");
        let err =
            ExactDetectionMap::new(&w, small_amplitude(), 1, ExactOptions::default()).unwrap_err();
        assert!(err.to_string().contains("elements"), "{err}");
        let map =
            ExactDetectionMap::new(&w, small_amplitude(), 16, ExactOptions::default()).unwrap();
        assert!(
            map.check_cell(1.0, 0.0)
                .unwrap_err()
                .to_string()
                .contains("contact")
        );
        assert!(
            map.check_cell(0.5, 1.0)
                .unwrap_err()
                .to_string()
                .contains("phase")
        );
    }
}

#[cfg(test)]
mod measure {
    use super::*;
    use crate::elastica::RestShape;
    use crate::map::fem::FemDetectionMap;
    use crate::map::{DetectionMap, Grid};

    fn ms(x: Option<f64>) -> String {
        x.map_or("  -  ".to_string(), |v| format!("{:6.3}", v * 1e3))
    }

    #[test]
    #[ignore = "measurement: prints the exact, fem and modal maps of a coarse grid side by side"]
    fn print_exact_vs_fem() {
        let w = Whisker::rat_c1();
        let amp: f64 = std::env::var("AMP_DEG").map_or(1.0, |v| v.parse().unwrap());
        let rate: f64 = std::env::var("RATE").map_or(10e3, |v| v.parse().unwrap());
        let n: usize = std::env::var("ELEMENTS").map_or(40, |v| v.parse().unwrap());
        let a: f64 = std::env::var("REST_A").map_or(0.0, |v| v.parse().unwrap());
        let mut config = MapConfig {
            rate,
            ..MapConfig::paper()
        };
        config.whisking.amplitude = amp.to_radians();
        let t = std::time::Instant::now();
        let exact = ExactDetectionMap::new(
            &w,
            config,
            n,
            ExactOptions {
                rest: RestShape::parabola(a).unwrap(),
                ..Default::default()
            },
        )
        .unwrap();
        println!("exact thresholds {:?}", t.elapsed());
        let fem = FemDetectionMap::new(&w, config, 30).unwrap();
        let modal = DetectionMap::new(&w, config).unwrap();
        println!(
            "sigma_w exact {:e} fem {:e} modal {:e}",
            exact.sigma_w(),
            fem.sigma_w(),
            modal.sigma_w()
        );
        println!(
            "sigma_f exact {:e} fem {:e} modal {:e}",
            exact.sigma_filtered(),
            fem.sigma_filtered(),
            modal.sigma_filtered()
        );
        let grid = Grid {
            contacts: vec![0.2, 0.4, 0.6, 0.8],
            phases: vec![-0.8, -0.4, 0.0, 0.4, 0.8],
        };
        let cells = grid.cells();
        let t = std::time::Instant::now();
        let x = exact.compute(&cells, &|_| ()).unwrap();
        println!("exact {} cells in {:?}", cells.len(), t.elapsed());
        let y = fem.compute(&cells, &|_| ()).unwrap();
        let z = modal.compute(&cells, &|_| ()).unwrap();
        for ((x, y), z) in x.iter().zip(&y).zip(&z) {
            println!(
                "eps {:.1} R {:+.1}: exact {} {} | fem {} {} | modal {} {}",
                x.cell.contact,
                x.cell.phase,
                ms(x.tau_total_s),
                ms(x.tau_filtered_s),
                ms(y.tau_total_s),
                ms(y.tau_filtered_s),
                ms(z.tau_total_s),
                ms(z.tau_filtered_s)
            );
        }
    }
}
