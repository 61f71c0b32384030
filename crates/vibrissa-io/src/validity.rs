//! The linear model's range ([`vibrissa::elastica::linear_validity`]) as files: the map as a long
//! table (`d_over_L`, `rotation_rad`, `torque_ratio`; NaN past the slip), the thresholds per d/L as
//! a table and as JSON. Written by `vibrissa elastica --validity-map` and by the report's
//! `validity` figure ([`crate::reproduction`]), so that both have one format.

use crate::Table;
use serde_json::{Value, json};
use vibrissa::elastica::{ERROR_LEVELS, LinearValidity, SlipReason};

/// The name of a slip reason in files: `fold`, `tip`, `release`.
pub fn slip_reason_name(r: SlipReason) -> &'static str {
    match r {
        SlipReason::Fold => "fold",
        SlipReason::Tip => "tip",
        SlipReason::Release => "release",
    }
}

/// Percent of an error level, for names (`5` for 0.05).
fn percent(level: f64) -> u32 {
    (level * 100.0).round() as u32
}

/// The map, one row per (d/L, φ) cell in the map's order (d/L outer): `d_over_L`, `rotation_rad`,
/// `torque_ratio` (M_elastica/M_linear; NaN past the slip).
pub fn map_table(map: &LinearValidity) -> Table {
    let (mut dd, mut rr, mut q) = (Vec::new(), Vec::new(), Vec::new());
    for (i, &d) in map.d_over_l.iter().enumerate() {
        for (j, &r) in map.rotations.iter().enumerate() {
            dd.push(d);
            rr.push(r);
            q.push(map.ratio[i * map.rotations.len() + j]);
        }
    }
    Table::new()
        .with("d_over_L", dd)
        .with("rotation_rad", rr)
        .with("torque_ratio", q)
}

/// The thresholds, one row per d/L: `d_over_L`, then per error level `rotation_5pct_rad` (the
/// rotation past the touch where the error reaches it) and `error_5pct` (the signed error
/// M_elastica/M_linear − 1 there), then `slip_rad`; NaN where the level is not reached before the
/// slip, or there is no slip.
pub fn thresholds_table(map: &LinearValidity) -> Table {
    let col = |f: &dyn Fn(&vibrissa::elastica::ValidityRow) -> Option<f64>| -> Vec<f64> {
        map.rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()
    };
    let mut t = Table::new().with("d_over_L", col(&|r| Some(r.d_over_l)));
    for (k, &level) in ERROR_LEVELS.iter().enumerate() {
        let p = percent(level);
        t = t
            .with(
                &format!("rotation_{p}pct_rad"),
                col(&|r| r.rotation_at_error[k]),
            )
            .with(&format!("error_{p}pct"), col(&|r| r.error_sign[k]));
    }
    t.with("slip_rad", col(&|r| r.slip.map(|s| s.0)))
}

/// The thresholds as JSON: `{"error_levels": [0.05, 0.1], "rows": [{"d_over_L", "rotation_5pct_rad",
/// "rotation_10pct_rad", "error_5pct", "error_10pct", "slip_rad", "slip_reason"}, …]}`, null where
/// there is no value.
pub fn thresholds_json(map: &LinearValidity) -> Value {
    let opt = |x: Option<f64>| x.map_or(Value::Null, num);
    let rows: Vec<Value> = map
        .rows
        .iter()
        .map(|r| {
            let mut o = serde_json::Map::new();
            o.insert("d_over_L".into(), num(r.d_over_l));
            for (k, &level) in ERROR_LEVELS.iter().enumerate() {
                let p = percent(level);
                o.insert(format!("rotation_{p}pct_rad"), opt(r.rotation_at_error[k]));
            }
            for (k, &level) in ERROR_LEVELS.iter().enumerate() {
                o.insert(format!("error_{}pct", percent(level)), opt(r.error_sign[k]));
            }
            o.insert("slip_rad".into(), opt(r.slip.map(|s| s.0)));
            o.insert(
                "slip_reason".into(),
                r.slip.map_or(Value::Null, |s| slip_reason_name(s.1).into()),
            );
            Value::Object(o)
        })
        .collect();
    json!({ "error_levels": ERROR_LEVELS, "rows": rows })
}

/// A float for JSON: NaN and infinities become null.
fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vibrissa::elastica::ValidityRow;

    fn sample() -> LinearValidity {
        LinearValidity {
            d_over_l: vec![0.2, 0.8],
            rotations: vec![0.1, 0.2, 0.3],
            ratio: vec![0.99, 0.97, 0.93, 0.95, 0.8, f64::NAN],
            rows: vec![
                ValidityRow {
                    d_over_l: 0.2,
                    rotation_at_error: [Some(0.38), Some(0.53)],
                    error_sign: [Some(-0.05), Some(-0.1)],
                    slip: Some((1.2, SlipReason::Fold)),
                },
                ValidityRow {
                    d_over_l: 0.8,
                    rotation_at_error: [Some(0.1), None],
                    error_sign: [Some(-0.05), None],
                    slip: None,
                },
            ],
        }
    }

    #[test]
    fn tables_and_json_hold_the_map_cell_for_cell() {
        let m = sample();
        let t = map_table(&m);
        assert_eq!(t.rows(), 6);
        // Cell (d/L = 0.8, φ = 0.2) is row 1·3 + 1.
        assert_eq!(t.column("d_over_L").unwrap()[4], 0.8);
        assert_eq!(t.column("rotation_rad").unwrap()[4], 0.2);
        assert_eq!(t.column("torque_ratio").unwrap()[4], 0.8);
        assert!(t.column("torque_ratio").unwrap()[5].is_nan());
        let th = thresholds_table(&m);
        assert_eq!(th.column("rotation_5pct_rad").unwrap(), &[0.38, 0.1][..]);
        assert!(th.column("rotation_10pct_rad").unwrap()[1].is_nan());
        assert!(th.column("slip_rad").unwrap()[1].is_nan());
        let j = thresholds_json(&m);
        assert_eq!(j["rows"][0]["slip_reason"], "fold");
        assert_eq!(j["rows"][1]["rotation_10pct_rad"], Value::Null);
        assert_eq!(j["rows"][0]["rotation_10pct_rad"], 0.53);
    }
}
