//! Fuzz target: the whisker TOML reader (b, alpha, E, rho [, zeta, tip_radius | length | s_tip])
//! must return a valid whisker or an error on any text, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(w) =
            vibrissa_io::whisker_toml::parse_whisker(text, std::path::Path::new("w.toml"))
    {
        assert!(w.length().is_finite() && w.length() > 0.0);
        assert!((0.0..1.0).contains(&w.s_tip()));
    }
});
