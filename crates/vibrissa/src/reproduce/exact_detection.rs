//! Beyond the paper: how far the detection times of Fig. 10 move with real geometry. The paper's
//! modal map beside the exact-geometry engine ([`crate::map::exact`]) for a straight whisker and a
//! curved one (the rest shape y = a·x² of the literature), at the paper's whisking, on a grid coarser
//! than Fig. 10's (the exact simulator costs ~0.1 s per cell), with the shifts' statistics.

use super::*;
use crate::elastica::RestShape;
use crate::map::exact::ExactDetectionMap;

/// How one engine's map differs from the reference's, for one detector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Median of τ − τ_reference over the cells both detect (s); NaN when none.
    pub median_s: f64,
    /// The largest |τ − τ_reference| over the cells both detect (s), with its sign; NaN when none.
    pub worst_s: f64,
    /// Fraction of the cells both detect whose τ moves by more than one sample.
    pub moved_fraction: f64,
    /// Cells detected by this engine and not by the reference.
    pub only_here: usize,
    /// Cells detected by the reference and not by this engine.
    pub only_reference: usize,
    /// Cells both detect.
    pub both: usize,
}

impl Shift {
    /// The shift of `taus` from `reference` (cell by cell), one sample being `1/rate`.
    pub fn of(taus: &[Option<f64>], reference: &[Option<f64>], rate: f64) -> Self {
        let mut d: Vec<f64> = Vec::new();
        let (mut only_here, mut only_reference) = (0, 0);
        for (a, b) in taus.iter().zip(reference) {
            match (a, b) {
                (Some(a), Some(b)) => d.push(a - b),
                (Some(_), None) => only_here += 1,
                (None, Some(_)) => only_reference += 1,
                (None, None) => {}
            }
        }
        let both = d.len();
        let moved = d.iter().filter(|x| x.abs() > 1.0 / rate).count();
        let worst = d.iter().copied().fold(f64::NAN, |w, x| {
            if w.is_nan() || x.abs() > w.abs() {
                x
            } else {
                w
            }
        });
        let mut sorted = d.clone();
        sorted.sort_by(f64::total_cmp);
        let median = match both {
            0 => f64::NAN,
            n if n % 2 == 1 => sorted[n / 2],
            n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
        };
        Shift {
            median_s: median,
            worst_s: worst,
            moved_fraction: if both > 0 {
                moved as f64 / both as f64
            } else {
                f64::NAN
            },
            only_here,
            only_reference,
            both,
        }
    }
}

/// One exact-geometry map and its shifts from the modal map.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactMap {
    /// The rest shape's a (1/m); 0 for the straight whisker.
    pub rest_curvature: f64,
    /// One result per cell, contact-major.
    pub cells: Vec<CellResult>,
    /// σ_w of the exact whisker (N·m).
    pub sigma_w: f64,
    /// The shift of τ_M from the modal map.
    pub total: Shift,
    /// The shift of τ_M̃ from the modal map.
    pub filtered: Shift,
}

/// The comparison: the modal (paper's) map and the exact maps of a straight and a curved whisker.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactDetection {
    /// The grid.
    pub grid: Grid,
    /// The modal map, one result per cell.
    pub modal: Vec<CellResult>,
    /// The straight whisker, then the curved one.
    pub exact: Vec<ExactMap>,
}

/// The comparison at the run's settings ([`map_config`]) on the grid of
/// [`Parameters::exact_map_contacts`] × [`Parameters::exact_map_phases`], with
/// [`Parameters::exact_map_elements`] segments and the curved whisker's
/// [`Parameters::exact_rest_curvature`].
///
/// # Errors
/// A library error of an engine.
pub fn exact_detection(p: &Parameters) -> Result<ExactDetection> {
    let w = Whisker::rat_c1();
    let config = map_config(p);
    let (c, r) = (p.exact_map_contacts, p.exact_map_phases);
    let grid = Grid {
        contacts: linspace(c.0, c.1, c.2),
        phases: linspace(r.0, r.1, r.2),
    };
    let cells = grid.cells();
    let modal = DetectionMap::new(&w, config)?.compute(&cells, &|_| ())?;
    let pick = |v: &[CellResult], total: bool| -> Vec<Option<f64>> {
        v.iter()
            .map(|r| {
                if total {
                    r.tau_total_s
                } else {
                    r.tau_filtered_s
                }
            })
            .collect()
    };
    let exact = [0.0, p.exact_rest_curvature]
        .into_iter()
        .map(|a| {
            let map = ExactDetectionMap::new(
                &w,
                config,
                p.exact_map_elements,
                crate::simulate::ExactOptions {
                    rest: RestShape::parabola(a)?,
                    ..Default::default()
                },
            )?;
            let results = map.compute(&cells, &|_| ())?;
            Ok(ExactMap {
                rest_curvature: a,
                total: Shift::of(&pick(&results, true), &pick(&modal, true), config.rate),
                filtered: Shift::of(&pick(&results, false), &pick(&modal, false), config.rate),
                sigma_w: map.sigma_w(),
                cells: results,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ExactDetection { grid, modal, exact })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The statistics of a shift, on a hand-made case: median, worst (signed), the cells moved by
    /// more than a sample, and those detected by one side only.
    #[test]
    fn shift_counts_as_documented() {
        let ms = |x: f64| Some(x * 1e-3);
        let here = [ms(1.0), ms(2.5), ms(3.0), None, ms(4.0)];
        let reference = [ms(1.0), ms(2.0), ms(3.05), ms(1.0), None];
        let s = Shift::of(&here, &reference, 10e3);
        assert_eq!((s.both, s.only_here, s.only_reference), (3, 1, 1));
        assert!((s.median_s - 0.0).abs() < 1e-12, "{s:?}");
        assert!((s.worst_s - 0.5e-3).abs() < 1e-12, "{s:?}");
        assert!((s.moved_fraction - 1.0 / 3.0).abs() < 1e-12, "{s:?}");
        let none = Shift::of(&[None], &[None], 10e3);
        assert!(none.median_s.is_nan() && none.worst_s.is_nan() && none.both == 0);
    }
}
