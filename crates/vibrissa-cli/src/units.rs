//! Numbers with optional unit suffixes on the command line (`10deg`, `68.9cm/s`, `25kHz`, `600um`,
#![allow(dead_code)] // one parser per dimension; not every command uses every one
//! `10ms`), converted to SI. A bare number is already SI.

/// The physical dimension a flag expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dim {
    /// m
    Length,
    /// s
    Time,
    /// Hz
    Frequency,
    /// rad
    Angle,
    /// m/s
    Velocity,
    /// rad/s
    AngularVelocity,
    /// N·m
    Torque,
    /// no unit
    None,
}

fn factor(dim: Dim, unit: &str) -> Option<f64> {
    use std::f64::consts::PI;
    let u = unit.trim();
    Some(match dim {
        Dim::Length => match u {
            "m" => 1.0,
            "cm" => 1e-2,
            "mm" => 1e-3,
            "um" | "µm" => 1e-6,
            "nm" => 1e-9,
            _ => return None,
        },
        Dim::Time => match u {
            "s" => 1.0,
            "ms" => 1e-3,
            "us" | "µs" => 1e-6,
            _ => return None,
        },
        Dim::Frequency => match u {
            "Hz" | "hz" => 1.0,
            "kHz" | "khz" => 1e3,
            "MHz" => 1e6,
            "fps" => 1.0,
            "kfps" => 1e3,
            _ => return None,
        },
        Dim::Angle => match u {
            "rad" => 1.0,
            "mrad" => 1e-3,
            "deg" | "°" => PI / 180.0,
            _ => return None,
        },
        Dim::Velocity => match u {
            "m/s" => 1.0,
            "cm/s" => 1e-2,
            "mm/s" => 1e-3,
            _ => return None,
        },
        Dim::AngularVelocity => match u {
            "rad/s" => 1.0,
            "deg/s" => PI / 180.0,
            _ => return None,
        },
        Dim::Torque => match u {
            "Nm" | "N·m" | "N.m" => 1.0,
            "uNm" | "µNm" => 1e-6,
            _ => return None,
        },
        Dim::None => return None,
    })
}

fn units_of(dim: Dim) -> &'static str {
    match dim {
        Dim::Length => "m, cm, mm, um",
        Dim::Time => "s, ms, us",
        Dim::Frequency => "Hz, kHz, MHz, fps, kfps",
        Dim::Angle => "rad, mrad, deg",
        Dim::Velocity => "m/s, cm/s, mm/s",
        Dim::AngularVelocity => "rad/s, deg/s",
        Dim::Torque => "Nm, uNm",
        Dim::None => "no unit",
    }
}

/// Parses `text` as a number of dimension `dim`, returning it in SI units.
pub fn parse(text: &str, dim: Dim) -> Result<f64, String> {
    let t = text.trim();
    // NaN and infinities parse (so that validation, not the parser, names the parameter and its range).
    if let Ok(v) = t.parse::<f64>() {
        return Ok(v);
    }
    let split = t
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '-'
                || c == '+'
                || ((c == 'e' || c == 'E') && i > 0 && {
                    // an exponent only if followed by a digit or sign
                    t[i + 1..].starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+')
                }))
        })
        .map_or(t.len(), |(i, _)| i);
    let (num, unit) = t.split_at(split);
    let Ok(value) = num.parse::<f64>() else {
        return Err(format!("'{text}' is not a number"));
    };
    if unit.trim().is_empty() {
        return Ok(value);
    }
    match factor(dim, unit) {
        Some(f) => Ok(value * f),
        None => Err(format!(
            "unknown unit '{}' in '{text}' (use SI or one of: {})",
            unit.trim(),
            units_of(dim)
        )),
    }
}

/// clap value parsers, one per dimension.
pub fn length(s: &str) -> Result<f64, String> {
    parse(s, Dim::Length)
}
/// Time in s.
pub fn time(s: &str) -> Result<f64, String> {
    parse(s, Dim::Time)
}
/// Frequency in Hz.
pub fn frequency(s: &str) -> Result<f64, String> {
    parse(s, Dim::Frequency)
}
/// Angle in rad.
pub fn angle(s: &str) -> Result<f64, String> {
    parse(s, Dim::Angle)
}
/// Velocity in m/s.
pub fn velocity(s: &str) -> Result<f64, String> {
    parse(s, Dim::Velocity)
}
/// Angular velocity in rad/s.
pub fn angular_velocity(s: &str) -> Result<f64, String> {
    parse(s, Dim::AngularVelocity)
}
/// A plain number.
pub fn number(s: &str) -> Result<f64, String> {
    parse(s, Dim::None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_convert_to_si() {
        assert!((parse("10deg", Dim::Angle).unwrap() - 10f64.to_radians()).abs() < 1e-15);
        assert!((parse("68.9cm/s", Dim::Velocity).unwrap() - 0.689).abs() < 1e-15);
        assert_eq!(parse("25kHz", Dim::Frequency).unwrap(), 25e3);
        assert!((parse("600um", Dim::Length).unwrap() - 600e-6).abs() < 1e-18);
        assert_eq!(parse("1e-3", Dim::Length).unwrap(), 1e-3);
        assert_eq!(parse("10ms", Dim::Time).unwrap(), 0.01);
        assert!(parse("3furlongs", Dim::Length).is_err());
        assert!(parse("abc", Dim::Length).is_err());
        assert!(parse("NaN", Dim::None).unwrap().is_nan());
    }
}
