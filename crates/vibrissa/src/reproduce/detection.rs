//! Fig. 9 and 10: rat C1 whisking against an object, the torque normalized by its free-whisking
//! thresholds around two contacts, and the detection-time maps over ε × φ_c/φ0.

use super::*;

/// The map settings of Fig. 9 and 10: the paper's (§3.4: first-order 80–1000 Hz causal band-pass,
/// k = 3, no noise) with the run's whisking, modes and rate.
pub fn map_config(p: &Parameters) -> MapConfig {
    MapConfig {
        whisking: p.whisking,
        n_free: p.map_modes,
        n_pinned: p.map_modes,
        rate: p.map_rate,
        ..MapConfig::paper()
    }
}

/// The contact ε of the Fig. 9 object (rat C1 at d = `fig9_distance`).
///
/// # Errors
/// [`Error::InvalidParameter`] if the distance is not on the whisker.
pub fn fig9_contact(p: &Parameters) -> Result<f64> {
    Whisker::rat_c1().contact_from_distance(p.fig9_distance)
}

/// One contact of Fig. 9, times relative to its onset.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalizedContact {
    /// φ_c/φ0 of the contact.
    pub phase: f64,
    /// Time from the onset (s): from one whisking period before to 0.9 period after.
    pub time: Vec<f64>,
    /// M/σ_w.
    pub torque: Vec<f64>,
    /// M̃/σ_M̃.
    pub filtered: Vec<f64>,
    /// End of the contact from the onset (s).
    pub end_s: Option<f64>,
    /// τ_M (s), `None` when undetected.
    pub tau_total_s: Option<f64>,
    /// τ_M̃ (s), `None` when undetected.
    pub tau_filtered_s: Option<f64>,
}

/// Fig. 9: rat C1 whisking against an object at H2, two contacts normalized by their free-whisking
/// thresholds (§3.4: detected when M/σ_w > 3, resp. M̃/σ_M̃ > 3).
#[derive(Debug, Clone, PartialEq)]
pub struct Fig9 {
    /// Contact ε of the object.
    pub contact: f64,
    /// σ_w (N·m).
    pub sigma_w: f64,
    /// σ_M̃ (N·m).
    pub sigma_filtered: f64,
    /// The threshold factor k (3).
    pub factor: f64,
    /// The contacts, in the order of [`Parameters::fig9_phases`].
    pub contacts: Vec<NormalizedContact>,
}

/// Fig. 9 from the map's pipeline ([`DetectionMap::trace`]), so its τ are the Fig. 10 map's.
///
/// # Errors
/// A library error of the engine or of the settings.
pub fn fig9(p: &Parameters) -> Result<Fig9> {
    let w = Whisker::rat_c1();
    let map = DetectionMap::new(&w, map_config(p))?;
    let contact = fig9_contact(p)?;
    let period = 1.0 / p.whisking.frequency;
    let contacts = p
        .fig9_phases
        .iter()
        .map(|&phase| {
            let tr = map.trace(
                Cell {
                    contact,
                    phase,
                    index: 0,
                },
                0.9 * period,
            )?;
            let keep: Vec<usize> = (0..tr.time.len())
                .filter(|&i| tr.time[i] >= tr.onset_s - period)
                .collect();
            Ok(NormalizedContact {
                phase,
                time: keep.iter().map(|&i| tr.time[i] - tr.onset_s).collect(),
                torque: keep.iter().map(|&i| tr.torque[i] / map.sigma_w()).collect(),
                filtered: keep
                    .iter()
                    .map(|&i| tr.filtered[i] / map.sigma_filtered())
                    .collect(),
                end_s: tr.end_s.map(|e| e - tr.onset_s),
                tau_total_s: tr.result.tau_total_s,
                tau_filtered_s: tr.result.tau_filtered_s,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Fig9 {
        contact,
        sigma_w: map.sigma_w(),
        sigma_filtered: map.sigma_filtered(),
        factor: map.config().factor,
        contacts,
    })
}

/// Fig. 10A–B: τ_M and τ_M̃ over the grid, with their summaries.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig10 {
    /// The grid (ε × φ_c/φ0).
    pub grid: Grid,
    /// One result per cell, contact-major ([`Grid::cells`]).
    pub cells: Vec<CellResult>,
    /// σ_w (N·m).
    pub sigma_w: f64,
    /// σ_M̃ (N·m).
    pub sigma_filtered: f64,
    /// Summary of τ_M.
    pub total: TauSummary,
    /// Summary of τ_M̃.
    pub filtered: TauSummary,
}

/// Fig. 10A–B: the detection map of rat C1 at the run's settings ([`map_config`]).
///
/// # Errors
/// A library error of the engine or of the settings.
pub fn fig10(p: &Parameters) -> Result<Fig10> {
    let w = Whisker::rat_c1();
    let map = DetectionMap::new(&w, map_config(p))?;
    let (c, r) = (p.map_contacts, p.map_phases);
    let grid = Grid {
        contacts: linspace(c.0, c.1, c.2),
        phases: linspace(r.0, r.1, r.2),
    };
    let cells = map.compute(&grid.cells(), &|_| ())?;
    Ok(Fig10 {
        total: TauSummary::of(cells.iter().map(|c| c.tau_total_s)),
        filtered: TauSummary::of(cells.iter().map(|c| c.tau_filtered_s)),
        sigma_w: map.sigma_w(),
        sigma_filtered: map.sigma_filtered(),
        grid,
        cells,
    })
}
