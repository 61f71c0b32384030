//! Fuzz target: the Photron header parser (`.cih` text, `.cihx` container, plain-XML `.cihx`) must
//! return a value or a typed error on any bytes, never panic; an error's data must be consistent
//! with what it says (a truncated table is shorter than needed, a block past the end lies past it).
//!
//! Run on stable with `cd fuzz && cargo fuzz run -s none cih_header corpus` after seeding `corpus/`
//! with the real headers (`cp ../../shared/testdata/photron/*.cihx corpus/`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibrissa_io::video::HeaderError;

fuzz_target!(|data: &[u8]| {
    match vibrissa_io::video::cih::parse_header(data) {
        Ok(m) => {
            assert!(m.width >= 1 && m.height >= 1 && m.frames >= 1);
            assert!([8, 12, 16].contains(&m.bit_depth));
        }
        Err(e) => {
            assert!(!e.to_string().is_empty());
            match e {
                HeaderError::Truncated { len, need, .. } => {
                    assert!(need > len && len == data.len() as u64)
                }
                HeaderError::BlockPastEnd {
                    offset,
                    size,
                    file_len,
                } => assert!(offset.checked_add(size).is_none_or(|end| end > file_len)),
                HeaderError::MissingField { field } | HeaderError::BadValue { field, .. } => {
                    assert!(!field.is_empty())
                }
                HeaderError::UnsupportedBitDepth { bits, .. } => {
                    assert!(![8, 12, 16].contains(&bits))
                }
                _ => {}
            }
        }
    }
});
