//! Fuzz target: whisk's `.whiskers` and `.measurements` readers must return their content or an
//! error naming the file on any bytes, never panic nor allocate beyond what the file can hold.
//! The readers take a path: each input is written to a file of this process first.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("vibrissa-fuzz-whisk-{}", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(segments) = vibrissa_io::whisk::read_whiskers(&path) {
        for s in &segments {
            assert!(s.x.len() == s.y.len());
        }
    }
    let _ = vibrissa_io::whisk::read_measurements(&path);
});
