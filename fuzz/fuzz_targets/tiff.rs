//! Fuzz target: the multi-page TIFF reader must open and read every page or return an error on any
//! bytes, never panic nor allocate beyond what the file can hold.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibrissa_io::video::FrameSource;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("vibrissa-fuzz-tiff-{}.tif", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(mut r) = vibrissa_io::video::tiff::TiffReader::open(&path) {
        let (w, h, n) = {
            let m = r.metadata();
            (m.width, m.height, m.frames)
        };
        let mut frame = vibrissa_io::video::Frame::new(1, 1);
        let mut k = 0;
        while let Ok(true) = r.read_frame(&mut frame) {
            assert_eq!((frame.width(), frame.height()), (w, h));
            k += 1;
            assert!(k <= n);
        }
    }
});
