//! Maps of the detection times τ_M and τ_M̃ over the contact position ε and the phase of the contact
//! in the protraction R = φ_c/φ₀ (§3.4, Fig. 10).
//!
//! One cell (ε, R) is one steady whisking run against a point object at s = ε, met when the base angle
//! passes φ_c = R·φ₀ in protraction ([`WhiskingContact`] with [`Placement::SteadyContact`]): the first
//! contact of a steady run is at the rigid contact time t_c exactly. The choices, with the paper's
//! words they follow:
//!
//! - **Thresholds** (§3.4, "σ_w can be computed … by considering a whisker oscillating in air"):
//!   σ_w and σ_M̃ are measured once, on the same pipeline as the cells, from a free-whisking trace
//!   without object — the steady torque sampled at the map's rate, plus the sensor noise if any —
//!   over [`SIGMA_CYCLES`] whole whisking cycles after [`warm_up_cycles`] cycles that let the causal
//!   filter settle ([`noise_level`], standard deviation). They are the same for every cell. Without
//!   noise σ_w equals [`crate::whisking::FreeWhisking::sigma_w`] to sampling accuracy.
//! - **Detectors** (§3.4, Fig. 9B–C): τ_M is the delay from the onset to the first sample with
//!   M > k·σ_w, τ_M̃ to the first sample with M̃ > k·σ_M̃, k = 3, M̃ the torque through the causal
//!   first-order 80–1000 Hz Butterworth band-pass (causal: the detector cannot look ahead; zero-phase
//!   filters are refused). Crossings are signed ([`Crossing::Signed`]: the contact torque is positive,
//!   Table 2).
//! - **Undetected** (the white zones of Fig. 10): no crossing before the contact ends (the engine's
//!   first Detach, when φ falls back below φ_c) or, with a window, within `max_delay_s` of the onset
//!   ([`detection_time`] semantics).
//! - **Filter start-up**: each cell's trace begins [`warm_up_cycles`] whole whisking cycles before the
//!   onset (at least one cycle and at least [`WARM_UP_TIME_CONSTANTS`] time constants 1/(2πf_low) of
//!   the filter's lowest cut-off), so that the causal filter, started from rest, has forgotten its
//!   start. Before the onset the whisker is in steady free whisking, which is the same for every ε:
//!   that part of the trace is the steady torque M_ss(t) = c₁ sin(Ωt + ψ) + c₂ cos(Ωt + ψ) (c₁, c₂
//!   from two evaluations of [`FreeWhisking::torque_steady`]), sampled once per R and shared by every ε.
//! - **Sampling**: the engine starts half a sample before t_c (in air, as it must), so the onset falls
//!   between samples as in a recording; the trace is uniform at `rate` from the first warm-up sample.
//! - **Shortened runs** (speed): a cell is first simulated for [`PROBE_S`] after the onset; while
//!   a detector has not fired it is run again, [`PROBE_GROWTH`] times longer each time, up to the end
//!   of the contact (or of the window).
//!   The engine's samples, the causal filter and the noise do not depend on the run length, so the
//!   result is the one of the full run.
//! - **Caching**: the clamped–free modes are computed once; each ε builds its clamped–pinned modes and
//!   projections once ([`WhiskingContact::with_free_modes`]) and moves the object for each R
//!   ([`WhiskingContact::set_contact_angle`]).
//! - **Noise** (robustness sweeps): optional white Gaussian sensor noise of RMS `noise_rms` (N·m) is
//!   added to the torque before both detectors. Cell `index` (its position in the whole grid) draws
//!   from ChaCha8 stream `index + 1` of `seed`, the free-whisking threshold trace from stream 0, so the
//!   result of a cell does not depend on threads, shards or resumption.
//! - **Parallelism**: cells are grouped by ε and the groups run on rayon's pool; results come back
//!   in the order the cells were given, so the output is the same with any number of threads.

pub mod fem;

use crate::contact::{EventKind, Placement, Start, WhiskingContact};
use crate::detect::{Contact, Crossing, NoiseMeasure, TimeWindow, detection_time, noise_level};
use crate::error::{Error, Result};
use crate::modes::{Boundary, ModeSet};
use crate::signal::filter::{Band, FilterSpec, Sos, SosFilter, butter, sosfilt};
use crate::whisker::Whisker;
use crate::whisking::{FreeWhisking, Whisking};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

/// Whole whisking cycles over which σ_w and σ_M̃ are measured.
pub const SIGMA_CYCLES: usize = 4;
/// The warm-up before each onset lasts at least this many time constants 1/(2πf_low) of the filter.
pub const WARM_UP_TIME_CONSTANTS: f64 = 10.0;
/// Length of the first, short run after the onset (s).
pub const PROBE_S: f64 = 4e-3;
/// Each further run is this many times longer than the last, up to the end of the contact.
pub const PROBE_GROWTH: f64 = 4.0;

/// The settings of a map (the paper's with [`MapConfig::paper`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapConfig {
    /// The whisking program (paper: 15 Hz, 10°).
    pub whisking: Whisking,
    /// Number of clamped–free modes (whisking in air).
    pub n_free: usize,
    /// Number of clamped–pinned modes (in contact).
    pub n_pinned: usize,
    /// Sampling rate of the torque (Hz).
    pub rate: f64,
    /// The filter that makes M̃ (paper: first order, 80–1000 Hz, causal).
    pub filter: FilterSpec,
    /// Threshold factor k (paper: 3).
    pub factor: f64,
    /// Longest detection delay searched (s); `None`: until the contact ends.
    pub max_delay_s: Option<f64>,
    /// RMS of the white sensor noise added to the torque (N·m); 0 for none.
    pub noise_rms: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl MapConfig {
    /// The paper's settings (§3.4): 15 Hz and 10° whisking, first-order 80–1000 Hz causal band-pass,
    /// k = 3, no noise; 20 + 20 modes at 50 kHz.
    pub fn paper() -> Self {
        MapConfig {
            whisking: Whisking::paper(),
            n_free: 20,
            n_pinned: 20,
            rate: 50e3,
            filter: FilterSpec::default(),
            factor: 3.0,
            max_delay_s: None,
            noise_rms: 0.0,
            seed: 0,
        }
    }
}

impl MapConfig {
    /// Checks the settings every engine needs: whisking, rate (finite, at least twice f_w), a causal
    /// filter, the threshold factor, the window and the noise level.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the setting.
    pub fn validate(&self) -> Result<()> {
        let c = self;
        c.whisking.validate()?;
        if !(c.rate.is_finite() && c.rate > 0.0) {
            return Err(Error::invalid("rate", c.rate, "finite and > 0 Hz"));
        }
        if c.filter.zero_phase {
            return Err(Error::invalid(
                "filter",
                "zero-phase",
                "causal (a detector cannot look ahead)",
            ));
        }
        if !(c.factor.is_finite() && c.factor > 0.0) {
            return Err(Error::invalid("threshold", c.factor, "finite and > 0"));
        }
        if let Some(w) = c.max_delay_s {
            if !(w.is_finite() && w > 0.0) {
                return Err(Error::invalid("window", w, "finite and > 0 s"));
            }
        }
        if !(c.noise_rms.is_finite() && c.noise_rms >= 0.0) {
            return Err(Error::invalid("noise", c.noise_rms, "finite and >= 0 N·m"));
        }
        if c.whisking.frequency * 2.0 > c.rate {
            return Err(Error::invalid(
                "rate",
                c.rate,
                "at least twice the whisking frequency",
            ));
        }
        Ok(())
    }

    /// The times of the threshold trace: `n_warm` warm-up cycles, then [`SIGMA_CYCLES`] whole cycles,
    /// sampled at the rate from t = 0.
    pub(crate) fn threshold_times(&self, n_warm: usize) -> Vec<f64> {
        let total = (n_warm + SIGMA_CYCLES) as f64 / self.whisking.frequency;
        let n = (total * self.rate).ceil() as usize + 2;
        (0..n).map(|i| i as f64 / self.rate).collect()
    }

    /// σ_w and σ_M̃ (§3.4) from a steady free-whisking `torque` sampled at
    /// [`MapConfig::threshold_times`]: the standard deviations over the whole cycles after the warm-up,
    /// of the torque and of its causal filtering by `sos`.
    pub(crate) fn thresholds(
        &self,
        torque: &[f64],
        sos: &Sos,
        n_warm: usize,
    ) -> Result<(f64, f64)> {
        let period = 1.0 / self.whisking.frequency;
        let total = (n_warm + SIGMA_CYCLES) as f64 * period;
        let filtered = sosfilt(sos, torque);
        let window = TimeWindow::new(n_warm as f64 * period, total + 0.5 / self.rate);
        let f = self.whisking.frequency;
        let sigma = |x: &[f64]| noise_level(x, self.rate, 0.0, window, f, NoiseMeasure::StdDev);
        Ok((sigma(torque)?, sigma(&filtered)?))
    }
}

/// Cell indices grouped by contact ε (bitwise), in first-seen order: every engine builds its model
/// once per contact.
pub(crate) fn group_by_contact(cells: &[Cell]) -> Vec<(f64, Vec<usize>)> {
    let mut groups: Vec<(f64, Vec<usize>)> = Vec::new();
    for (k, c) in cells.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|g| g.0.to_bits() == c.contact.to_bits())
        {
            Some(g) => g.1.push(k),
            None => groups.push((c.contact, vec![k])),
        }
    }
    groups
}

/// The results of the groups put back in the order of the `n` cells.
pub(crate) fn in_cell_order(
    done: Vec<Vec<(usize, CellResult)>>,
    n: usize,
    context: &'static str,
) -> Result<Vec<CellResult>> {
    let mut out: Vec<Option<CellResult>> = vec![None; n];
    for (k, r) in done.into_iter().flatten() {
        out[k] = Some(r);
    }
    out.into_iter()
        .map(|r| {
            r.ok_or(Error::Numerical {
                context,
                detail: "a cell was not computed".into(),
            })
        })
        .collect()
}

/// A cell of the map: the contact ε, the phase R = φ_c/φ₀ and the cell's index in the whole grid
/// (which selects its noise stream).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Contact position ε (s at the object), in (s_tip, 1).
    pub contact: f64,
    /// Phase R = φ_c/φ₀, in (−1, 1): −1 at the start of the protraction, 1 at its end.
    pub phase: f64,
    /// Position in the whole grid (row-major over contact then phase, see [`Grid::cells`]).
    pub index: u64,
}

/// The outcome of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellResult {
    /// The cell.
    pub cell: Cell,
    /// τ_M (s): delay until M > k·σ_w; `None` when undetected.
    pub tau_total_s: Option<f64>,
    /// τ_M̃ (s): delay until M̃ > k·σ_M̃; `None` when undetected.
    pub tau_filtered_s: Option<f64>,
}

/// A rectangular grid of contacts × phases.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Contact positions ε.
    pub contacts: Vec<f64>,
    /// Phases R = φ_c/φ₀.
    pub phases: Vec<f64>,
}

impl Grid {
    /// `count` evenly spaced values from `start` to `end` inclusive (one value: `start`).
    pub fn linspace(start: f64, end: f64, count: usize) -> Vec<f64> {
        match count {
            0 => Vec::new(),
            1 => vec![start],
            _ => (0..count)
                .map(|i| start + (end - start) * i as f64 / (count - 1) as f64)
                .collect(),
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.contacts.len() * self.phases.len()
    }

    /// True when the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every cell, contact-major: index = i_contact · n_phases + i_phase.
    pub fn cells(&self) -> Vec<Cell> {
        let np = self.phases.len();
        self.contacts
            .iter()
            .enumerate()
            .flat_map(|(i, &contact)| {
                self.phases.iter().enumerate().map(move |(j, &phase)| Cell {
                    contact,
                    phase,
                    index: (i * np + j) as u64,
                })
            })
            .collect()
    }
}

/// The whole-cycle warm-up before each onset: at least one whisking cycle and at least
/// [`WARM_UP_TIME_CONSTANTS`] time constants of the filter's lowest cut-off.
pub fn warm_up_cycles(whisking: &Whisking, filter: &FilterSpec) -> usize {
    let f_low = match filter.band {
        Band::Lowpass(f) | Band::Highpass(f) | Band::Bandpass(f, _) => f,
    };
    let tau = 1.0 / (2.0 * std::f64::consts::PI * f_low.max(f64::MIN_POSITIVE));
    ((WARM_UP_TIME_CONSTANTS * tau * whisking.frequency).ceil() as usize).clamp(1, 1000)
}

/// The map's engine for one whisker and one set of settings: thresholds and shared modes.
#[derive(Debug, Clone)]
pub struct DetectionMap {
    whisker: Whisker,
    config: MapConfig,
    free: ModeSet,
    sos: Sos,
    /// Steady torque M_ss(t) = c₁ sin(Ωt + ψ) + c₂ cos(Ωt + ψ) (N·m).
    c1: f64,
    c2: f64,
    n_warm: usize,
    sigma_w: f64,
    sigma_filtered: f64,
}

impl DetectionMap {
    /// Validates the settings, computes the free modes and the thresholds σ_w, σ_M̃.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad whisking, mode counts, rate, filter (or a zero-phase one),
    /// factor, window, or noise.
    pub fn new(whisker: &Whisker, config: MapConfig) -> Result<Self> {
        let c = &config;
        c.validate()?;
        let sos = butter(c.filter.order, c.filter.band, c.rate)?;
        let free = ModeSet::new(
            Boundary::ClampedFree {
                tip: whisker.s_tip(),
            },
            c.n_free,
        )?;
        // Checks the pinned count once, with the cheapest contact.
        if c.n_pinned == 0 || c.n_pinned > crate::modes::MAX_MODES {
            return Err(Error::invalid(
                "pinned modes",
                c.n_pinned,
                format!("in [1, {}]", crate::modes::MAX_MODES),
            ));
        }
        let fw = FreeWhisking::new(whisker, c.whisking, c.n_free)?;
        let w = c.whisking;
        // Ωt + ψ = 0 and π/2.
        let c2 = fw.torque_steady(-w.phase / w.omega());
        let c1 = fw.torque_steady((0.5 * std::f64::consts::PI - w.phase) / w.omega());
        let n_warm = warm_up_cycles(&w, &c.filter);
        let mut map = DetectionMap {
            whisker: *whisker,
            config,
            free,
            sos,
            c1,
            c2,
            n_warm,
            sigma_w: 0.0,
            sigma_filtered: 0.0,
        };
        let mut torque: Vec<f64> = c
            .threshold_times(n_warm)
            .iter()
            .map(|&t| map.steady_torque(t))
            .collect();
        map.add_noise(&mut torque, 0);
        (map.sigma_w, map.sigma_filtered) = c.thresholds(&torque, &map.sos, n_warm)?;
        Ok(map)
    }

    /// σ_w: level of the total torque in free whisking (N·m).
    pub fn sigma_w(&self) -> f64 {
        self.sigma_w
    }
    /// σ_M̃: level of the filtered torque in free whisking (N·m).
    pub fn sigma_filtered(&self) -> f64 {
        self.sigma_filtered
    }
    /// The settings.
    pub fn config(&self) -> &MapConfig {
        &self.config
    }
    /// Whole whisking cycles of warm-up before each onset.
    pub fn warm_up(&self) -> usize {
        self.n_warm
    }

    fn steady_torque(&self, t: f64) -> f64 {
        let x = self.config.whisking.omega() * t + self.config.whisking.phase;
        self.c1 * x.sin() + self.c2 * x.cos()
    }

    fn add_noise(&self, x: &mut [f64], stream: u64) {
        if self.config.noise_rms > 0.0 {
            let mut rng = ChaCha8Rng::seed_from_u64(self.config.seed);
            rng.set_stream(stream);
            for v in x {
                let z: f64 = StandardNormal.sample(&mut rng);
                *v += self.config.noise_rms * z;
            }
        }
    }

    /// Checks a cell's contact and phase.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`]: `contact` outside (s_tip, 1), `phase` outside (−1, 1).
    pub fn check_cell(&self, contact: f64, phase: f64) -> Result<()> {
        self.whisker.check_contact(contact)?;
        if !(phase.is_finite() && phase > -1.0 && phase < 1.0) {
            return Err(Error::invalid("phase", phase, "in (−1, 1) (φ_c/φ0)"));
        }
        Ok(())
    }

    /// Computes `cells` (any subset of a grid, in any order) and returns their results in the same
    /// order. `on_done` is called once per finished cell, from the worker threads, in completion order
    /// (for progress and checkpoints).
    ///
    /// # Errors
    /// As [`DetectionMap::check_cell`] for every cell (checked before any work), and numerical failures
    /// of the engine.
    pub fn compute(
        &self,
        cells: &[Cell],
        on_done: &(dyn Fn(&CellResult) + Sync),
    ) -> Result<Vec<CellResult>> {
        for c in cells {
            self.check_cell(c.contact, c.phase)?;
        }
        let groups = group_by_contact(cells);
        // The warm-up trace depends on the phase only: computed once per phase, by the first cell
        // that needs it (every engine gives the same onset time for the same phase).
        let mut phases: Vec<u64> = cells.iter().map(|c| c.phase.to_bits()).collect();
        phases.sort_unstable();
        phases.dedup();
        let pre_cache: Vec<std::sync::OnceLock<(Vec<f64>, SosFilter)>> =
            phases.iter().map(|_| std::sync::OnceLock::new()).collect();
        let done: Vec<Vec<(usize, CellResult)>> = groups
            .par_iter()
            .map(|(eps, members)| {
                let phi0 = self.config.whisking.amplitude;
                let first = cells[members[0]].phase * phi0;
                let mut engine = WhiskingContact::with_free_modes(
                    &self.whisker,
                    self.config.whisking,
                    *eps,
                    first,
                    Placement::SteadyContact,
                    &self.free,
                    self.config.n_pinned,
                )?;
                members
                    .iter()
                    .map(|&k| {
                        let cell = cells[k];
                        engine.set_contact_angle(cell.phase * phi0, Placement::SteadyContact)?;
                        let slot = phases.binary_search(&cell.phase.to_bits()).map_err(|_| {
                            Error::Numerical {
                                context: "map",
                                detail: "phase missing from the cache".into(),
                            }
                        })?;
                        let (pre, state) =
                            pre_cache[slot].get_or_init(|| self.warm_up_filtered(&engine));
                        let r = self.cell_with(&engine, cell, pre, state)?;
                        on_done(&r);
                        Ok((k, r))
                    })
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        in_cell_order(done, cells.len(), "map")
    }

    /// One cell, alone (builds its own engine).
    ///
    /// # Errors
    /// As [`DetectionMap::compute`].
    pub fn cell(&self, cell: Cell) -> Result<CellResult> {
        self.compute(&[cell], &|_| ())?
            .pop()
            .ok_or(Error::Numerical {
                context: "map",
                detail: "no result".into(),
            })
    }

    /// The trace of one cell (Fig. 9): [`DetectionMap::warm_up`] whole cycles of steady free whisking
    /// before the engine starts half a sample before the rigid contact time, then `after_s` of the
    /// engine's run (the whisker may touch the object again on later cycles).
    ///
    /// # Errors
    /// As [`DetectionMap::check_cell`]; [`Error::InvalidParameter`] for `after_s` not finite and > 0
    /// s or over 10 s; [`Error::Numerical`] if the run has no contact.
    pub fn trace(&self, cell: Cell, after_s: f64) -> Result<CellTrace> {
        self.check_cell(cell.contact, cell.phase)?;
        if !(after_s.is_finite() && after_s > 0.0 && after_s <= 10.0) {
            return Err(Error::invalid("after", after_s, "finite, in (0, 10] s"));
        }
        let c = &self.config;
        let fs = c.rate;
        let engine = WhiskingContact::with_free_modes(
            &self.whisker,
            c.whisking,
            cell.contact,
            cell.phase * c.whisking.amplitude,
            Placement::SteadyContact,
            &self.free,
            c.n_pinned,
        )?;
        let (pre, state) = self.warm_up_filtered(&engine);
        let result = self.cell_with(&engine, cell, &pre, &state)?;
        let t_e = engine.next_rigid_contact_time(0.0) - 0.5 / fs;
        let run = engine.run(t_e, Start::Steady, after_s + 0.5 / fs, fs)?;
        let onset_s = run
            .events
            .iter()
            .find(|e| e.kind == EventKind::Contact)
            .map(|e| e.time)
            .ok_or_else(|| Error::Numerical {
                context: "map::trace",
                detail: format!("no contact at ε = {}, R = {}", cell.contact, cell.phase),
            })?;
        let end_s = run
            .events
            .iter()
            .find(|e| e.kind == EventKind::Detach)
            .map(|e| e.time);
        let n_pre = pre.len();
        let mut torque = pre;
        torque.extend_from_slice(&run.torque);
        self.add_noise(&mut torque, cell.index.wrapping_add(1));
        let filtered = sosfilt(&self.sos, &torque);
        let time = (0..torque.len())
            .map(|i| t_e + (i as f64 - n_pre as f64) / fs)
            .collect();
        Ok(CellTrace {
            time,
            torque,
            filtered,
            onset_s,
            end_s,
            result,
        })
    }

    /// The steady free-whisking torque at the warm-up samples before the engine's first sample.
    fn warm_up_trace(&self, engine: &WhiskingContact) -> Vec<f64> {
        let fs = self.config.rate;
        let t_e = engine.next_rigid_contact_time(0.0) - 0.5 / fs;
        let n_pre = (self.n_warm as f64 * fs / self.config.whisking.frequency).ceil() as usize;
        (0..n_pre)
            .map(|j| self.steady_torque(t_e - (n_pre - j) as f64 / fs))
            .collect()
    }

    /// The warm-up trace and the filter's state after it (from rest): shared by every cell of the
    /// phase when there is no noise.
    fn warm_up_filtered(&self, engine: &WhiskingContact) -> (Vec<f64>, SosFilter) {
        let pre = self.warm_up_trace(engine);
        let mut state = SosFilter::new(&self.sos);
        if self.config.noise_rms == 0.0 {
            state.process(&pre);
        }
        (pre, state)
    }

    /// The cell with an engine whose object is already placed for it, its warm-up trace and the
    /// filter state after it ([`DetectionMap::warm_up_filtered`]). Without noise the warm-up is not
    /// filtered again: the run continues from a copy of the state, which is bit for bit the filter of
    /// the whole trace ([`SosFilter`]); with noise (a stream per cell) the whole trace is filtered.
    fn cell_with(
        &self,
        engine: &WhiskingContact,
        cell: Cell,
        pre: &[f64],
        state: &SosFilter,
    ) -> Result<CellResult> {
        let c = &self.config;
        let fs = c.rate;
        let w = c.whisking;
        let t_c = engine.next_rigid_contact_time(0.0);
        let t_e = t_c - 0.5 / fs;
        // Contact ends when φ falls back to φ_c: at phase π − asin(R) after asin(R).
        let theta = cell.phase.asin();
        let contact_len = (std::f64::consts::PI - 2.0 * theta) / w.omega();
        let full = match c.max_delay_s {
            Some(win) => contact_len.min(win),
            None => contact_len,
        } + 0.5 / fs
            + 2.0 / fs;
        let n_pre = pre.len();
        let level_total = c.factor * self.sigma_w;
        let level_filtered = c.factor * self.sigma_filtered;
        let mut duration = PROBE_S.min(full);
        loop {
            let run = engine.run(t_e, Start::Steady, duration, fs)?;
            let Some(onset) = run
                .events
                .iter()
                .find(|e| e.kind == EventKind::Contact)
                .map(|e| e.time)
            else {
                if duration < full {
                    duration = (PROBE_GROWTH * duration).min(full);
                    continue;
                }
                return Err(Error::Numerical {
                    context: "map",
                    detail: format!(
                        "no contact at ε = {}, R = {} within {duration} s",
                        cell.contact, cell.phase
                    ),
                });
            };
            let end = run
                .events
                .iter()
                .find(|e| e.kind == EventKind::Detach)
                .map(|e| e.time);
            let (trace, filtered) = if c.noise_rms == 0.0 {
                let filtered = state.clone().process(&run.torque);
                (run.torque, filtered)
            } else {
                let mut trace = Vec::with_capacity(n_pre + run.torque.len());
                trace.extend_from_slice(pre);
                trace.extend_from_slice(&run.torque);
                self.add_noise(&mut trace, cell.index.wrapping_add(1));
                let filtered = sosfilt(&self.sos, &trace);
                (trace.split_off(n_pre), filtered[n_pre..].to_vec())
            };
            let contact = Contact {
                onset_s: onset,
                end_s: end,
            };
            let tau = |x: &[f64], level: f64| {
                detection_time(x, fs, t_e, contact, level, Crossing::Signed, c.max_delay_s)
            };
            let tau_total_s = tau(&trace, level_total)?;
            let tau_filtered_s = tau(&filtered, level_filtered)?;
            let finished = tau_total_s.is_some() && tau_filtered_s.is_some();
            if finished || end.is_some() || duration >= full {
                return Ok(CellResult {
                    cell,
                    tau_total_s,
                    tau_filtered_s,
                });
            }
            duration = (PROBE_GROWTH * duration).min(full);
        }
    }
}

/// One cell's torque around its contact, on the map's own pipeline (Fig. 9): the steady free-whisking
/// warm-up, then the engine's run through the contact and `after_s` beyond its onset.
#[derive(Debug, Clone, PartialEq)]
pub struct CellTrace {
    /// Sample times (s), uniform at the map's rate; the warm-up samples come first.
    pub time: Vec<f64>,
    /// Base torque M (N·m), with the sensor noise if any.
    pub torque: Vec<f64>,
    /// M̃: `torque` through the map's causal band-pass (N·m).
    pub filtered: Vec<f64>,
    /// Contact onset (s): the engine's first Contact event.
    pub onset_s: f64,
    /// End of that contact (s), if it ends within the trace.
    pub end_s: Option<f64>,
    /// The map's result for the cell (the same as [`DetectionMap::compute`] gives).
    pub result: CellResult,
}

/// Statistics of the detection times over the detected cells of a map (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TauSummary {
    /// Detected cells / all cells (NaN for no cell).
    pub detected_fraction: f64,
    /// Number of detected cells.
    pub detected: usize,
    /// Median τ (NaN when none is detected).
    pub median_s: f64,
    /// Interquartile range, Q3 − Q1 (linear interpolation between order statistics).
    pub iqr_s: f64,
    /// Standard deviation (population, /n).
    pub std_s: f64,
}

impl TauSummary {
    /// The summary of the values `taus` (`None`: undetected).
    pub fn of(taus: impl IntoIterator<Item = Option<f64>>) -> Self {
        let mut n = 0usize;
        let mut v: Vec<f64> = Vec::new();
        for t in taus {
            n += 1;
            if let Some(t) = t {
                v.push(t);
            }
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| {
            if v.is_empty() {
                return f64::NAN;
            }
            let x = p * (v.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            let j = (i + 1).min(v.len() - 1);
            v[i] + f * (v[j] - v[i])
        };
        let m = v.len() as f64;
        let mean = v.iter().sum::<f64>() / m;
        let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / m).sqrt();
        TauSummary {
            detected_fraction: v.len() as f64 / n as f64,
            detected: v.len(),
            median_s: q(0.5),
            iqr_s: q(0.75) - q(0.25),
            std_s: if v.is_empty() { f64::NAN } else { std },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coarse() -> MapConfig {
        MapConfig {
            n_free: 8,
            n_pinned: 8,
            rate: 25e3,
            ..MapConfig::paper()
        }
    }

    #[test]
    fn thresholds_match_the_closed_form_sigma_w() {
        let w = Whisker::rat_c1();
        let m = DetectionMap::new(&w, coarse()).unwrap();
        let fw = FreeWhisking::new(&w, Whisking::paper(), 8).unwrap();
        // Whole cycles of 1666.67 samples are rounded to whole samples: ~1e-4 relative.
        assert!((m.sigma_w() / fw.sigma_w() - 1.0).abs() < 1e-3);
        // The first-order band-pass passes 15 Hz at |H| ≈ 0.18 (80 Hz low cut-off).
        let r = m.sigma_filtered() / m.sigma_w();
        assert!(r > 0.1 && r < 0.3, "{r}");
    }

    #[test]
    fn moving_the_object_is_building_anew() {
        let w = Whisker::rat_c1();
        let wk = Whisking::paper();
        let mut a = WhiskingContact::new(&w, wk, 0.5, 0.0, Placement::SteadyContact, 8, 8).unwrap();
        a.set_contact_angle(0.1, Placement::SteadyContact).unwrap();
        let b = WhiskingContact::new(&w, wk, 0.5, 0.1, Placement::SteadyContact, 8, 8).unwrap();
        let t = b.next_rigid_contact_time(0.0) - 1e-3;
        let ra = a.run(t, Start::Steady, 0.01, 20e3).unwrap();
        let rb = b.run(t, Start::Steady, 0.01, 20e3).unwrap();
        assert_eq!(ra.torque, rb.torque);
        assert_eq!(ra.events, rb.events);
        assert!(a.set_contact_angle(1.0, Placement::SteadyContact).is_err());
    }

    #[test]
    fn the_probe_gives_the_full_run_result() {
        // A cell detected late by the total torque (beyond the probe) and an undetected one.
        let w = Whisker::rat_c1();
        let m = DetectionMap::new(&w, coarse()).unwrap();
        for (eps, r) in [(0.3, 0.0), (0.5, 0.9), (0.8, -0.6)] {
            let cell = Cell {
                contact: eps,
                phase: r,
                index: 0,
            };
            let got = m.cell(cell).unwrap();
            // Reference: one run to the end of the contact, searched by detect::detection_time.
            let e = WhiskingContact::new(
                &w,
                Whisking::paper(),
                eps,
                r * Whisking::paper().amplitude,
                Placement::SteadyContact,
                8,
                8,
            )
            .unwrap();
            let fs = 25e3;
            let t_e = e.next_rigid_contact_time(0.0) - 0.5 / fs;
            let run = e.run(t_e, Start::Steady, 0.07, fs).unwrap();
            let on = run.events[0].time;
            let end = run.events.get(1).map(|e| e.time);
            let n_pre = (m.warm_up() as f64 * fs / 15.0).ceil() as usize;
            let mut trace: Vec<f64> = (0..n_pre)
                .map(|j| m.steady_torque(t_e - (n_pre - j) as f64 / fs))
                .collect();
            trace.extend_from_slice(&run.torque);
            let filt = FilterSpec::default().apply(&trace, fs).unwrap();
            let c = Contact {
                onset_s: on,
                end_s: end,
            };
            let tt = detection_time(
                &trace[n_pre..],
                fs,
                t_e,
                c,
                3.0 * m.sigma_w(),
                Crossing::Signed,
                None,
            )
            .unwrap();
            let tf = detection_time(
                &filt[n_pre..],
                fs,
                t_e,
                c,
                3.0 * m.sigma_filtered(),
                Crossing::Signed,
                None,
            )
            .unwrap();
            assert_eq!((got.tau_total_s, got.tau_filtered_s), (tt, tf), "{eps} {r}");
        }
    }

    #[test]
    fn same_results_with_one_and_two_threads_and_with_noise() {
        let w = Whisker::rat_c1();
        let grid = Grid {
            contacts: Grid::linspace(0.3, 0.8, 3),
            phases: Grid::linspace(-0.8, 0.8, 3),
        };
        let cells = grid.cells();
        let cfg = MapConfig {
            noise_rms: 2e-8,
            seed: 7,
            ..coarse()
        };
        let m = DetectionMap::new(&w, cfg).unwrap();
        let on = |n: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap();
            pool.install(|| m.compute(&cells, &|_| ()).unwrap())
        };
        let (a, b) = (on(1), on(2));
        let bits = |v: &[CellResult]| {
            v.iter()
                .map(|r| {
                    (
                        r.tau_total_s.map(f64::to_bits),
                        r.tau_filtered_s.map(f64::to_bits),
                    )
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
        // A cell's result does not depend on which other cells are computed with it (shards).
        let alone = m.cell(cells[4]).unwrap();
        assert_eq!(alone, a[4]);
        // Noise raises the thresholds: σ_w² ≈ σ_w,clean² + noise².
        let clean = DetectionMap::new(&w, coarse()).unwrap();
        let expect = (clean.sigma_w().powi(2) + 4e-16).sqrt();
        assert!((m.sigma_w() / expect - 1.0).abs() < 0.05, "{}", m.sigma_w());
    }

    #[test]
    fn a_cell_trace_is_free_whisking_then_the_contact_and_gives_the_cell_result() {
        let w = Whisker::rat_c1();
        let m = DetectionMap::new(&w, coarse()).unwrap();
        let fs = 25e3;
        // Near the end of the protraction (Fig. 9, contact 1) and early in it (contact 2).
        for (phase, after) in [(0.8, 0.03), (-0.5, 0.06)] {
            let cell = Cell {
                contact: 0.45,
                phase,
                index: 0,
            };
            let tr = m.trace(cell, after).unwrap();
            assert_eq!(tr.result, m.cell(cell).unwrap());
            assert_eq!(tr.time.len(), tr.torque.len());
            assert!((tr.time[1] - tr.time[0] - 1.0 / fs).abs() < 1e-12);
            // Before the onset: Eq. 11's steady torque, evaluated directly (not through c₁, c₂).
            let fw = FreeWhisking::new(&w, Whisking::paper(), 8).unwrap();
            let amp = fw.steady_amplitude();
            for (t, x) in tr.time.iter().zip(&tr.torque).step_by(37) {
                if *t < tr.onset_s - 1e-3 {
                    assert!((x - fw.torque_steady(*t)).abs() < 1e-9 * amp, "t = {t}");
                }
            }
            // The contact ends when φ falls back to φ_c: (π − 2 asin R)/Ω after the onset.
            let expect = (std::f64::consts::PI - 2.0 * phase.asin()) / Whisking::paper().omega();
            let end = tr.end_s.unwrap();
            assert!(((end - tr.onset_s) / expect - 1.0).abs() < 0.05, "{end}");
            // τ is the delay of the first sample after the onset above k·σ, read off the trace.
            let first_above = |x: &[f64], level: f64| {
                tr.time
                    .iter()
                    .zip(x)
                    .find(|(t, v)| **t >= tr.onset_s && **t < end && **v > level)
                    .map(|(t, _)| t - tr.onset_s)
            };
            let tf = first_above(&tr.filtered, 3.0 * m.sigma_filtered());
            let tt = first_above(&tr.torque, 3.0 * m.sigma_w());
            let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(a), Some(b)) => (a - b).abs() < 1e-9,
                (None, None) => true,
                _ => false,
            };
            assert!(
                close(tf, tr.result.tau_filtered_s),
                "{tf:?} {:?}",
                tr.result
            );
            assert!(close(tt, tr.result.tau_total_s), "{tt:?} {:?}", tr.result);
        }
        let bad = Cell {
            contact: 0.45,
            phase: 0.0,
            index: 0,
        };
        assert!(m.trace(bad, 0.0).is_err());
        assert!(m.trace(bad, f64::NAN).is_err());
    }

    #[test]
    fn summary_statistics() {
        let s = TauSummary::of([Some(1.0), None, Some(3.0), Some(2.0), Some(4.0)]);
        assert_eq!(s.detected, 4);
        assert!((s.detected_fraction - 0.8).abs() < 1e-15);
        assert!((s.median_s - 2.5).abs() < 1e-15);
        assert!((s.iqr_s - 1.5).abs() < 1e-15);
        assert!((s.std_s - 1.25f64.sqrt()).abs() < 1e-15);
        assert!(TauSummary::of([None]).median_s.is_nan());
    }
}
