//! Table 2 and Fig. 4D: the quasi-static torque rates of both presets over d, and the Eq. 12
//! master curve with their scaled points.

use super::*;

/// The quasi-static rates of one whisker over d (Table 2).
#[derive(Debug, Clone, PartialEq)]
pub struct StaticsCurves {
    /// Preset name.
    pub whisker: &'static str,
    /// Distances d from the base (m).
    pub distance: Vec<f64>,
    /// dM_qs/d(Vt) of the fixed whisker (N·m/m).
    pub rate_fixed: Vec<f64>,
    /// dM_qs/dφ of the rotating whisker (N·m/rad).
    pub rate_rotating: Vec<f64>,
}

/// Model points on the Eq. 12 master curve, for one whisker.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterPoints {
    /// Preset name.
    pub whisker: &'static str,
    /// x = d/L.
    pub x: Vec<f64>,
    /// 4/(3Eπ(αb)²)·dM_qs/d(Vt).
    pub ordinate: Vec<f64>,
}

/// Fig. 4D: the master curve and both whiskers' model points.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterCurve {
    /// x = d/L of the curve.
    pub x: Vec<f64>,
    /// 1/x² − 1/x.
    pub curve: Vec<f64>,
    /// The points of each whisker.
    pub points: Vec<MasterPoints>,
}

/// Table 2 for both presets.
pub fn table2(p: &Parameters) -> Result<Vec<StaticsCurves>> {
    presets()
        .into_iter()
        .map(|(name, w)| {
            let x = linspace(0.06, 0.9, p.statics_points.max(2));
            let distance: Vec<f64> = x.iter().map(|x| x * w.length()).collect();
            let mut rate_fixed = Vec::with_capacity(x.len());
            let mut rate_rotating = Vec::with_capacity(x.len());
            for &d in &distance {
                let eps = w.contact_from_distance(d)?;
                rate_fixed.push(statics::torque_rate_fixed(&w, eps)?);
                rate_rotating.push(statics::torque_rate_rotating(&w, eps)?);
            }
            Ok(StaticsCurves {
                whisker: name,
                distance,
                rate_fixed,
                rate_rotating,
            })
        })
        .collect()
}

/// Fig. 4D: the master curve, and the model's fixed-whisker rates of both presets scaled by Eq. 12.
pub fn fig4d(p: &Parameters) -> Result<MasterCurve> {
    let x = linspace(0.06, 0.95, 200);
    let curve = x.iter().map(|&x| statics::master_curve(x)).collect();
    let points = presets()
        .into_iter()
        .map(|(name, w)| {
            let xs = linspace(0.1, 0.9, p.master_points.max(2));
            let ordinate = xs
                .iter()
                .map(|x| {
                    let eps = w.contact_from_distance(x * w.length())?;
                    Ok(statics::master_ordinate(
                        &w,
                        statics::torque_rate_fixed(&w, eps)?,
                    ))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok(MasterPoints {
                whisker: name,
                x: xs,
                ordinate,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(MasterCurve { x, curve, points })
}
