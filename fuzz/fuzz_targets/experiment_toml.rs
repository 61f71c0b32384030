//! Fuzz target: experiment files of `vibrissa simulate` must parse to an experiment or an error
//! naming the key, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = vibrissa_io::experiment_toml::parse_experiment(
            text,
            std::path::Path::new("/nonexistent/fuzz.toml"),
        );
    }
});
