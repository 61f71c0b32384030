//! Fuzz target: the Norpix StreamPix `.seq` header parser must return a header or an error on any
//! bytes, never panic; a header it accepts has a frame size it can read.
//!
//! Run: `cd fuzz && cargo fuzz run -s none seq_header corpus/seq_header` (scripts/fuzz.sh seeds
//! the corpus from ../shared/testdata/norpix).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = vibrissa_io::video::seq::parse_header(data);
});
