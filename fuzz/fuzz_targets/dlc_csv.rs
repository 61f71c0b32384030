//! Fuzz target: DeepLabCut's CSV reader must return a table or an error on any bytes, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("vibrissa-fuzz-dlc-{}.csv", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(t) = vibrissa_io::dlc::read_dlc_csv(&path) {
        let chain = vibrissa_io::dlc::NodeChain::parse("w1_");
        if let Ok(c) = t.chain(&chain, None, &path) {
            for r in 0..t.frames.len() {
                let _ = t.polyline(&c, r, 0.5);
            }
        }
    }
});
