//! Fuzz target: the Norpix StreamPix `.seq` header parser must return a header or a typed error on
//! any bytes, never panic; a header it accepts has a frame size it can read (an image of
//! W·H·bytes per sample, a slot that holds it and its time stamp).
//!
//! Run: `cd fuzz && cargo fuzz run -s none seq_header corpus/seq_header` (scripts/fuzz.sh seeds
//! the corpus from ../shared/testdata/norpix).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibrissa_io::video::HeaderError;

fuzz_target!(|data: &[u8]| {
    match vibrissa_io::video::seq::parse_header(data) {
        Ok(h) => {
            assert!(h.width >= 1 && h.height >= 1);
            assert!([8, 16].contains(&h.bit_depth) && h.bit_depth_real <= h.bit_depth);
            let image = h.width as u64 * h.height as u64 * (h.bit_depth as u64 / 8);
            assert_eq!(h.image_size_bytes as u64, image);
            assert!(h.true_image_size as u64 >= image + h.timestamp_bytes());
        }
        Err(HeaderError::Truncated { len, need, .. }) => {
            assert!(need > len && len == data.len() as u64)
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
