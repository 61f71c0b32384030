//! Fuzz target: the CSV tables (vibrissa_io::table::read_csv, a header line of column names, then
//! numbers) must return a rectangular table or an error naming the row and column, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("vibrissa-fuzz-csv-{}.csv", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(t) = vibrissa_io::read_csv(&path) {
        let rows = t.rows();
        for name in ["time_s", "torque_Nm"] {
            if let Some(c) = t.column(name) {
                assert_eq!(c.len(), rows);
            }
        }
    }
});
