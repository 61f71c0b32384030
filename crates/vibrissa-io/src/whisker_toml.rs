//! Whiskers described in a TOML file, in SI units:
//!
//! ```toml
//! b = 88e-6          # base radius (m)
//! alpha = 1.8e-3     # conicity (rad)
//! E = 3.3e9          # Young's modulus (Pa)
//! rho = 1100.0       # density (kg/m³)
//! zeta = 0.041       # damping ratio (optional, default 0.041)
//! tip_radius = 4.4e-6   # or: length = 0.0465 (real length, m), or: s_tip = 0.05 (optional, default 0.05)
//! ```
//! Unknown keys are errors.

use crate::error::IoError;
use serde::Deserialize;
use std::path::Path;
use vibrissa::whisker::{PRESET_S_TIP, PRESET_ZETA};
use vibrissa::{Tip, Whisker};

/// The keys of a whisker file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WhiskerSpec {
    /// Base radius (m).
    pub b: f64,
    /// Conicity (rad).
    pub alpha: f64,
    /// Young's modulus (Pa).
    #[serde(rename = "E")]
    pub young: f64,
    /// Density (kg/m³).
    pub rho: f64,
    /// Damping ratio.
    pub zeta: Option<f64>,
    /// Tip radius (m).
    pub tip_radius: Option<f64>,
    /// Real length (m).
    pub length: Option<f64>,
    /// Normalized tip coordinate.
    pub s_tip: Option<f64>,
}

impl WhiskerSpec {
    /// The validated whisker.
    pub fn to_whisker(&self) -> Result<Whisker, vibrissa::Error> {
        let tips = [
            self.tip_radius.is_some(),
            self.length.is_some(),
            self.s_tip.is_some(),
        ];
        if tips.iter().filter(|&&t| t).count() > 1 {
            return Err(vibrissa::Error::invalid(
                "tip_radius/length/s_tip",
                "several given",
                "at most one of tip_radius, length, s_tip",
            ));
        }
        let tip = match (self.tip_radius, self.length, self.s_tip) {
            (Some(r), _, _) => Tip::Radius(r),
            (_, Some(l), _) => Tip::Length(l),
            (_, _, Some(s)) => Tip::Truncation(s),
            _ => Tip::Truncation(PRESET_S_TIP),
        };
        Whisker::new(
            self.b,
            self.alpha,
            self.young,
            self.rho,
            self.zeta.unwrap_or(PRESET_ZETA),
            tip,
        )
    }
}

/// Parses a whisker from TOML text (`origin` names it in messages).
pub fn parse_whisker(text: &str, origin: &Path) -> Result<Whisker, IoError> {
    let spec: WhiskerSpec = toml::from_str(text).map_err(|e| IoError::Format {
        path: origin.to_path_buf(),
        detail: format!("not a valid whisker file: {}", e.message()),
    })?;
    spec.to_whisker().map_err(|source| IoError::Invalid {
        path: origin.to_path_buf(),
        source,
    })
}

/// Reads a whisker file.
pub fn read_whisker(path: &Path) -> Result<Whisker, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    parse_whisker(&text, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_whisker_and_rejects_unknown_keys() {
        let p = Path::new("w.toml");
        let w = parse_whisker(
            "b = 88e-6\nalpha = 1.8e-3\nE = 3.3e9\nrho = 1100\ntip_radius = 4.4e-6\n",
            p,
        )
        .unwrap();
        assert!((w.s_tip() - 0.05).abs() < 1e-12);
        assert_eq!(w, Whisker::rat_c1());
        let e = parse_whisker(
            "b = 88e-6\nalpha = 1.8e-3\nE = 3.3e9\nrho = 1100\nbeta = 1\n",
            p,
        )
        .unwrap_err();
        assert!(e.to_string().contains("beta"), "{e}");
        let e =
            parse_whisker("b = 88e-6\nalpha = 1.8e-3\nE = -3.3e9\nrho = 1100\n", p).unwrap_err();
        assert!(e.to_string().contains("E = -3300000000"), "{e}");
    }
}
