//! Fuzz target: the Photron header parser (`.cih` text, `.cihx` container, plain-XML `.cihx`) must
//! return a value or an error on any bytes, never panic.
//!
//! Run on stable with `cd fuzz && cargo fuzz run -s none cih_header corpus` after seeding `corpus/`
//! with the real headers (`cp ../../shared/testdata/photron/*.cihx corpus/`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = vibrissa_io::video::cih::parse_header(data) {
        assert!(m.width >= 1 && m.height >= 1 && m.frames >= 1);
        assert!([8, 12, 16].contains(&m.bit_depth));
    }
});
