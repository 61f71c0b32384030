//! Where the paper's linear model holds (beyond the paper; docs/model.md §10.1): the ratio of the
//! elastica's base torque to Table 2's rotating-whisker law over (d/L, rotation φ past the first
//! touch) for both presets, the rotations at which the error passes 5 % and 10 %, and the slip
//! ([`crate::elastica::linear_validity`]); the same thresholds at the paper's whisking contacts
//! H1–H3 (rat C1); and how far the two presets' maps differ.

use super::*;
use crate::elastica::{ElasticaOptions, LinearValidity, linear_validity};
use rayon::prelude::*;

/// The map of one preset.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidityMap {
    /// Preset name.
    pub whisker: &'static str,
    /// M_elastica/M_linear over (d/L, φ), the thresholds and the slip per d/L.
    pub map: LinearValidity,
}

/// The linear model's range for both presets.
#[derive(Debug, Clone, PartialEq)]
pub struct Validity {
    /// One map per preset (`artificial`, `rat-c1`), on the grid of [`Parameters::validity_d`] ×
    /// [`Parameters::validity_rotations`].
    pub maps: Vec<ValidityMap>,
    /// Rat C1 at the distances of the paper's whisking contacts H1–H3
    /// ([`Parameters::f0_distances`]): the rows (thresholds and slip) only, no rotation grid.
    pub contacts: LinearValidity,
    /// The two presets compared, cell by cell and threshold by threshold.
    pub presets: PresetDifference,
}

/// How far the maps of the two presets differ. The ratio is dimensionless; for a straight cone of
/// uniform modulus it can depend on d/L and s_tip only (E and b scale out, EI ∝ s⁴ is
/// self-similar), and both presets have s_tip = 0.05: this measures whether it does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresetDifference {
    /// Largest |r_a/r_b − 1| over the cells where both ratios are finite.
    pub ratio: f64,
    /// Largest |φ_a/φ_b − 1| over the 5 % and 10 % rotations and the slips that both maps have.
    pub thresholds: f64,
    /// Cells finite in one map and not in the other, plus thresholds and slips present in one map
    /// and not in the other (0 when the two maps have the same shape).
    pub mismatched: usize,
}

/// The map of both presets, the thresholds at H1–H3, and the difference between the presets.
/// Each (preset, d/L) row is computed on its own, in parallel (rayon); the result does not depend
/// on the number of threads.
///
/// # Errors
/// A library error of the elastica (a d/L out of [0.02, 1 − s_tip), a rotation ≤ 0).
pub fn validity(p: &Parameters) -> Result<Validity> {
    let rotations = {
        let (a, b, n) = p.validity_rotations;
        linspace(a, b, n)
    };
    let options = ElasticaOptions::default();
    let rat = Whisker::rat_c1();
    let contacts_d = p
        .f0_distances
        .iter()
        .map(|d| d / rat.length())
        .collect::<Vec<_>>();
    // Every row one task: both presets' grids, then rat C1 at H1–H3 (without a rotation grid).
    let mut tasks: Vec<(usize, Whisker, f64, &[f64])> = Vec::new();
    for (k, (_, w)) in presets().into_iter().enumerate() {
        for &x in &p.validity_d {
            tasks.push((k, w, x, &rotations));
        }
    }
    for &x in &contacts_d {
        tasks.push((2, rat, x, &[]));
    }
    let rows: Vec<(usize, LinearValidity)> = tasks
        .into_par_iter()
        .map(|(k, w, x, phi)| Ok((k, linear_validity(&w, &[x], phi, &options)?)))
        .collect::<Result<_>>()?;
    let merged = |k: usize, phi: &[f64]| {
        let mut m = LinearValidity {
            d_over_l: Vec::new(),
            rotations: phi.to_vec(),
            ratio: Vec::new(),
            rows: Vec::new(),
        };
        for (_, r) in rows.iter().filter(|(j, _)| *j == k) {
            m.d_over_l.extend_from_slice(&r.d_over_l);
            m.ratio.extend_from_slice(&r.ratio);
            m.rows.extend_from_slice(&r.rows);
        }
        m
    };
    let maps: Vec<ValidityMap> = presets()
        .into_iter()
        .enumerate()
        .map(|(k, (name, _))| ValidityMap {
            whisker: name,
            map: merged(k, &rotations),
        })
        .collect();
    let presets = difference(&maps[0].map, &maps[1].map);
    Ok(Validity {
        maps,
        contacts: merged(2, &[]),
        presets,
    })
}

/// The cell-by-cell and threshold-by-threshold difference of two maps on the same grid.
fn difference(a: &LinearValidity, b: &LinearValidity) -> PresetDifference {
    let rel = |x: f64, y: f64| (x / y - 1.0).abs();
    let mut d = PresetDifference {
        ratio: 0.0,
        thresholds: 0.0,
        mismatched: 0,
    };
    for (&x, &y) in a.ratio.iter().zip(&b.ratio) {
        match (x.is_finite(), y.is_finite()) {
            (true, true) => d.ratio = d.ratio.max(rel(x, y)),
            (false, false) => {}
            _ => d.mismatched += 1,
        }
    }
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        let pairs = ra
            .rotation_at_error
            .iter()
            .zip(&rb.rotation_at_error)
            .map(|(x, y)| (*x, *y))
            .chain([(ra.slip.map(|s| s.0), rb.slip.map(|s| s.0))]);
        for pair in pairs {
            match pair {
                (Some(x), Some(y)) => d.thresholds = d.thresholds.max(rel(x, y)),
                (None, None) => {}
                _ => d.mismatched += 1,
            }
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_computed_apart_and_in_parallel_are_the_library_map() {
        // Plumbing: the merged maps are what linear_validity gives for the whole grid at once.
        let mut p = Parameters::quick();
        p.validity_d = vec![0.3, 0.8];
        p.validity_rotations = (0.05, 0.4, 4);
        let v = validity(&p).unwrap();
        let phi = linspace(0.05, 0.4, 4);
        for (m, (name, w)) in v.maps.iter().zip(presets()) {
            assert_eq!(m.whisker, name);
            let whole =
                linear_validity(&w, &p.validity_d, &phi, &ElasticaOptions::default()).unwrap();
            assert_eq!(m.map.d_over_l, whole.d_over_l);
            assert_eq!(m.map.rows, whole.rows);
            assert_eq!(m.map.ratio.len(), whole.ratio.len());
            for (a, b) in m.map.ratio.iter().zip(&whole.ratio) {
                assert!(a == b || (a.is_nan() && b.is_nan()), "{a} vs {b}");
            }
        }
        let rat = Whisker::rat_c1();
        assert_eq!(v.contacts.rows.len(), 3);
        for (r, d) in v.contacts.rows.iter().zip(p.f0_distances) {
            assert!((r.d_over_l * rat.length() / d - 1.0).abs() < 1e-12);
        }
        assert!(v.contacts.ratio.is_empty());
    }

    #[test]
    fn the_preset_difference_sees_a_changed_cell_and_a_missing_threshold() {
        let mut p = Parameters::quick();
        p.validity_d = vec![0.5];
        p.validity_rotations = (0.1, 0.3, 3);
        let m = validity(&p).unwrap().maps[0].map.clone();
        let same = difference(&m, &m);
        assert_eq!(
            (same.ratio, same.thresholds, same.mismatched),
            (0.0, 0.0, 0)
        );
        let mut other = m.clone();
        other.ratio[1] *= 1.01;
        other.rows[0].rotation_at_error[0] = None;
        let d = difference(&m, &other);
        assert!(
            (d.ratio - (1.0 / 1.01 - 1.0f64).abs()).abs() < 1e-12,
            "{d:?}"
        );
        assert_eq!(d.mismatched, 1);
    }
}
