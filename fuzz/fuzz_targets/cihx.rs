//! Fuzz target: the Photron `.cihx` container (a binary preamble, then the XML block) and its XML
//! parser must return a value or a typed error on any bytes, never panic; an accepted header
//! describes a frame the MRAW reader can size, and an XML block taken from the container lies
//! inside it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibrissa_io::video::HeaderError;

fuzz_target!(|data: &[u8]| {
    match vibrissa_io::video::cih::cihx_xml_block(data) {
        Ok(xml) => {
            assert!(xml.len() <= data.len());
            if let Ok(m) = vibrissa_io::video::cih::parse_cihx_xml(xml) {
                assert!(m.width >= 1 && m.height >= 1 && m.frames >= 1);
                assert!([8, 12, 16].contains(&m.bit_depth));
            }
        }
        Err(HeaderError::Truncated { len, need, .. }) => {
            assert!(need > len && len == data.len() as u64)
        }
        Err(HeaderError::BlockPastEnd { file_len, .. }) => assert_eq!(file_len, data.len() as u64),
        Err(_) => {}
    }
    // The XML parser on any text too (not only what the container framing lets through).
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = vibrissa_io::video::cih::parse_cihx_xml(text);
    }
});
