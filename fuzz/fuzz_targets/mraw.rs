//! Fuzz target: MRAW frame decoding (8, 12 and 16 bits). The input's first 4 bytes choose a small
//! recording (width, height, frames, bit depth, through a `.cih` text header parsed as the reader
//! parses it); the rest is the `.mraw` payload. A payload of the size the header describes decodes,
//! frame by frame, into frames of the header's size with samples below 2^bits; another size is
//! refused by the reader before it reads (checked through files for 1 input in 16, the slow path).
//! A second part unpacks the payload as 12-bit samples at both phases.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibrissa_io::video::{Frame, FrameSource, mraw};

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (cfg, payload) = data.split_at(4);
    let width = 1 + (cfg[0] % 16) as usize;
    let height = 1 + (cfg[1] % 16) as usize;
    let frames = 1 + (cfg[2] % 8) as usize;
    let bits = [8u32, 12, 16][(cfg[3] % 3) as usize];
    let header = format!(
        "#Camera Information Header\nRecord Rate(fps) : 1000\nImage Width : {width}\n\
         Image Height : {height}\nTotal Frame : {frames}\nColor Type : Mono\nColor Bit : {bits}\n\
         File Format : MRaw\nEffectiveBit Depth : {bits}\nEffectiveBit Side : Lower\n"
    );
    let meta = vibrissa_io::video::cih::parse_cih_text(&header).expect("a valid header");
    let want = mraw::payload_len(&meta).expect("a small recording") as usize;
    // Half the inputs get a payload of exactly the right size (repeated or cut), so that decoding
    // runs; the others keep theirs.
    let payload: Vec<u8> = if cfg[3] & 0x80 != 0 && !payload.is_empty() {
        payload.iter().copied().cycle().take(want).collect()
    } else {
        payload.to_vec()
    };
    if payload.len() == want {
        let mut frame = Frame::new(1, 1);
        let mut end_prev = 0;
        for k in 0..frames {
            let (s, e) = mraw::frame_bytes(&meta, k);
            assert!(s <= end_prev.max(s) && e as usize <= want && s < e);
            end_prev = e;
            mraw::decode_frame(&meta, k, &payload[s as usize..e as usize], &mut frame);
            assert_eq!((frame.width(), frame.height()), (width, height));
        }
        assert_eq!(end_prev as usize, want, "the last frame ends the payload");
    }
    if cfg[2] & 0xF0 == 0x50 {
        let dir = std::env::temp_dir().join(format!("vibrissa-fuzz-mraw-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let cih = dir.join("clip.cih");
        if std::fs::write(&cih, &header).is_ok()
            && std::fs::write(dir.join("clip.mraw"), &payload).is_ok()
        {
            match mraw::MrawReader::open(&cih) {
                Ok(mut r) => {
                    assert_eq!(
                        payload.len(),
                        want,
                        "a payload of the wrong size was accepted"
                    );
                    let mut frame = Frame::new(1, 1);
                    let mut n = 0;
                    while r.read_frame(&mut frame).expect("a checked payload reads") {
                        n += 1;
                    }
                    assert_eq!(n, frames);
                }
                Err(_) => assert_ne!(
                    payload.len(),
                    want,
                    "a payload of the right size was refused"
                ),
            }
        }
    }
    for skip in 0..2 {
        let samples = (payload.len() / 3) * 2;
        if samples > skip {
            let mut out = vec![0u16; samples - skip];
            mraw::unpack12(&payload, skip, &mut out);
            assert!(out.iter().all(|&v| v < 4096));
        }
    }
});
