//! The table of contacts found by `vibrissa detect` without `--onsets`: the header
//! `detector,onset_s,release_s,duration_s,peak,true_onset_s,delay_s`, then one row per contact, the
//! total-torque detector's (`detector` = `M`) then the band-passed one's (`M~`), each in time order.
//! Numbers are in shortest round-trip form; an unknown value (a release after the end of the record,
//! a contact that matches no known onset) is an empty field, as in the map's table.

use crate::error::IoError;
use crate::table::format_number;
use std::path::Path;

/// The header line of the table.
pub const HEADER: &str = "detector,onset_s,release_s,duration_s,peak,true_onset_s,delay_s";

/// One row: a found contact and, when it detects a known one, that onset and the delay.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRow {
    /// `M` (total torque against kσ_w) or `M~` (band-passed against kσ_M̃).
    pub detector: &'static str,
    /// Onset found (s).
    pub onset_s: f64,
    /// Release found (s), `None` when still above the threshold at the end.
    pub release_s: Option<f64>,
    /// Largest value over the contact, in the signal's unit.
    pub peak: f64,
    /// The known onset this contact detects (s).
    pub true_onset_s: Option<f64>,
    /// Found onset minus the known one (s).
    pub delay_s: Option<f64>,
}

/// Writes `rows` to `path` (`.csv`) atomically.
///
/// # Errors
/// [`IoError::Extension`] for another extension; the file system's errors.
pub fn write_contacts_csv(path: &Path, rows: &[ContactRow]) -> Result<(), IoError> {
    if crate::table::extension(path).as_deref() != Some("csv") {
        return Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".csv",
        });
    }
    let opt = |x: Option<f64>| x.map_or(String::new(), format_number);
    crate::write_atomic(path, |w| {
        writeln!(w, "{HEADER}")?;
        for r in rows {
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                r.detector,
                format_number(r.onset_s),
                opt(r.release_s),
                opt(r.release_s.map(|e| e - r.onset_s)),
                format_number(r.peak),
                opt(r.true_onset_s),
                opt(r.delay_s),
            )?;
        }
        Ok(())
    })
}
