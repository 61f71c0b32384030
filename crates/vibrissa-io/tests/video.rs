//! Video readers and writers against independent truth: the real Photron recordings' own header
//! values, pixel values decoded by hand from the raw bytes, hand-packed 12-bit bytes, and round trips
//! of synthetic recordings.

use std::path::PathBuf;
use vibrissa_io::video::{
    BitSide, Frame, FrameSource, OpenOptions, VideoFormat, VideoMetadata, cih, for_each_frame,
    mraw, open_video, tiff,
};

mod common;

/// The folder of the real Photron recordings (`../shared/testdata/photron`), or `None` when it is
/// absent: `test` is then skipped, saying so on stderr.
fn photron(test: &str) -> Option<PathBuf> {
    common::shared_testdata("photron", test)
}

fn read_all(src: &mut dyn FrameSource) -> Vec<Frame> {
    let mut out = Vec::new();
    let n = src.metadata().frames;
    for_each_frame(src, 0..n, |_, f| {
        out.push(f.clone());
        Ok(())
    })
    .unwrap();
    out
}

fn is_u8(f: &Frame) -> bool {
    matches!(f.pixels(), vibrissa::track::Pixels::U8(_))
}

fn frame_of(w: usize, h: usize, f: impl Fn(usize, usize) -> u16) -> Frame {
    let px = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| f(x, y))
        .collect();
    Frame::from_pixels(w, h, px).unwrap()
}

#[test]
fn video_beam_cihx_metadata_from_its_header() {
    let Some(dir) = photron("video_beam_cihx_metadata_from_its_header") else {
        return;
    };
    // Values as written in beam.cihx's XML: <width>1024</width> <height>80</height>
    // <totalFrame>4</totalFrame> <bit>16</bit> <effectiveBit><depth>12</depth><side>Lower</side>
    // <recordRate>50000</recordRate> <shutterSpeed>200000</shutterSpeed> (1/200000 s = 5 µs).
    let m = cih::read_header(&dir.join("beam.cihx")).unwrap();
    assert_eq!((m.width, m.height, m.frames), (1024, 80, 4));
    assert_eq!((m.bit_depth, m.effective_bit_depth), (16, 12));
    assert_eq!(m.effective_bit_side, BitSide::Lower);
    assert_eq!(m.fps, Some(50_000.0));
    assert_eq!(m.start_frame, 0);
    assert!((m.exposure_s.unwrap() - 5e-6).abs() < 1e-18);
    assert_eq!(
        m.pixel_size_m, None,
        "uncalibrated: <distanceUnit> is empty"
    );
    assert_eq!(m.camera.as_deref(), Some("FASTCAM SA-Z type 2100K-M-64GB"));
    assert_eq!(m.color_type.as_deref(), Some("Mono"));
    assert_eq!(m.date.as_deref(), Some("2017/7/13"));
}

#[test]
fn video_ball_cihx_metadata_from_its_header() {
    let Some(dir) = photron("video_ball_cihx_metadata_from_its_header") else {
        return;
    };
    // ball_12bit.cihx: 384×384, <totalFrame>15</totalFrame>, <startFrame>52</startFrame>,
    // <type>Raw</type><bit>12</bit>, <recordRate>30000</recordRate>, <shutterSpeed>50000</shutterSpeed>.
    let m = cih::read_header(&dir.join("ball_12bit.cihx")).unwrap();
    assert_eq!(
        (m.width, m.height, m.frames, m.bit_depth),
        (384, 384, 15, 12)
    );
    assert_eq!(m.fps, Some(30_000.0));
    assert_eq!(m.start_frame, 52);
    assert!((m.exposure_s.unwrap() - 2e-5).abs() < 1e-18);
    assert_eq!(m.color_type.as_deref(), Some("Raw"));
    assert!(m.camera.unwrap().starts_with("FASTCAM Nova S16"));
}

#[test]
fn video_cihx_table_of_contents_layout() {
    let Some(dir) = photron("video_cihx_table_of_contents_layout") else {
        return;
    };
    // Read the container by hand: 'CIHX' at 0x100, version 1, 2 blocks, 24-byte entries
    // {u32 kind, u32 reserved, u64 offset, u64 size}; kind 0 is the XML at 0x13c.
    let bytes = std::fs::read(dir.join("ball_12bit.cihx")).unwrap();
    assert_eq!(&bytes[0x100..0x104], b"CIHX");
    let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap());
    let u64_at = |o: usize| u64::from_le_bytes(bytes[o..o + 8].try_into().unwrap());
    assert_eq!((u32_at(0x104), u32_at(0x108)), (1, 2));
    assert_eq!(
        (u32_at(0x10c), u64_at(0x114), u64_at(0x11c)),
        (0, 0x13c, 0x4452)
    );
    assert_eq!(
        (u32_at(0x124), u64_at(0x12c), u64_at(0x134)),
        (4, 0x458e, 0x472)
    );
    assert_eq!(0x458e + 0x472, bytes.len());
    let xml = cih::cihx_xml_block(&bytes).unwrap();
    assert!(xml.starts_with("<?xml") && xml.trim_end().ends_with("</cih>"));
}

#[test]
fn video_beam_pixels_match_hand_decoded_bytes() {
    let Some(dir) = photron("video_beam_pixels_match_hand_decoded_bytes") else {
        return;
    };
    let mut src = open_video(&dir.join("beam.cihx"), &OpenOptions::default()).unwrap();
    let frames = read_all(src.as_mut());
    assert_eq!(frames.len(), 4);
    // beam.mraw at byte 2·((1·80 + 40)·1024 + 500) = 0x3c3e8 holds a2 03 62 03: little-endian
    // 0x03a2 = 930 at (x 500, y 40) of frame 1 and 0x0362 = 866 at x 501.
    let raw = std::fs::read(dir.join("beam.mraw")).unwrap();
    assert_eq!(&raw[0x3c3e8..0x3c3ec], &[0xa2, 0x03, 0x62, 0x03]);
    assert_eq!(frames[1].get(500, 40), 930);
    assert_eq!(frames[1].get(501, 40), 866);
    // The first bytes 4c 00 53 00: 76 and 83 at the start of frame 0.
    assert_eq!((frames[0].get(0, 0), frames[0].get(1, 0)), (0x4c, 0x53));
    // 12 effective bits on the lower side: no value above 4095.
    assert!(frames.iter().all(|f| f.pixels().iter().all(|v| v <= 4095)));
}

#[test]
fn video_ball_12bit_pixels_match_hand_decoded_bytes() {
    let Some(dir) = photron("video_ball_12bit_pixels_match_hand_decoded_bytes") else {
        return;
    };
    // Opened through the .mraw path: the reader finds ball_12bit.cihx beside it.
    let mut src = open_video(&dir.join("ball_12bit.mraw"), &OpenOptions::default()).unwrap();
    assert_eq!(src.metadata().frames, 15);
    // Pixels (200, 123) and (201, 123) of frame 7 are global pixels 1079624 and 1079625, the pair
    // at byte 3·539812 = 1619436, which holds 33 12 ad: p0 = 0x33<<4 | 0x1 = 817,
    // p1 = 0x2<<8 | 0xad = 685.
    let raw = std::fs::read(dir.join("ball_12bit.mraw")).unwrap();
    assert_eq!(&raw[1_619_436..1_619_439], &[0x33, 0x12, 0xad]);
    let mut f = Frame::default();
    src.seek(7).unwrap();
    assert!(src.read_frame(&mut f).unwrap());
    assert_eq!((f.get(200, 123), f.get(201, 123)), (817, 685));
    // Sequential reading reaches the same frame 7, and stops after frame 14.
    let all = read_all(src.as_mut());
    assert_eq!(all[7], f);
    src.seek(14).unwrap();
    assert!(src.read_frame(&mut f).unwrap());
    assert!(!src.read_frame(&mut f).unwrap());
}

#[test]
fn video_12bit_packing_matches_hand_computed_bytes() {
    // Two frames of 1×3 pixels: 6 samples in 9 bytes, the second frame starting mid-pair.
    let dir = common::temp_dir();
    let dir = dir.path();
    let cih_path = dir.join("p.cih");
    let a = Frame::from_pixels(3, 1, vec![0x123, 0x456, 0x789]).unwrap();
    let b = Frame::from_pixels(3, 1, vec![0xabc, 0xdef, 0x010]).unwrap();
    let meta = VideoMetadata::new(VideoFormat::Mraw, 3, 1, 2, 12);
    mraw::write_mraw(&cih_path, &meta, [a.clone(), b.clone()]).unwrap();
    let bytes = std::fs::read(dir.join("p.mraw")).unwrap();
    assert_eq!(
        bytes,
        [0x12, 0x34, 0x56, 0x78, 0x9a, 0xbc, 0xde, 0xf0, 0x10]
    );
    let mut src = open_video(&cih_path, &OpenOptions::default()).unwrap();
    assert_eq!(read_all(src.as_mut()), vec![a, b]);
    // An odd total: one frame of 3 pixels is 5 bytes (the last sample's low nibble padded).
    let c = Frame::from_pixels(3, 1, vec![0x123, 0x456, 0x789]).unwrap();
    mraw::write_mraw(
        &cih_path,
        &VideoMetadata::new(VideoFormat::Mraw, 3, 1, 1, 12),
        [c.clone()],
    )
    .unwrap();
    assert_eq!(
        std::fs::read(dir.join("p.mraw")).unwrap(),
        [0x12, 0x34, 0x56, 0x78, 0x90]
    );
    let mut src = open_video(&cih_path, &OpenOptions::default()).unwrap();
    assert_eq!(read_all(src.as_mut()), vec![c]);
}

#[test]
fn video_mraw_round_trips_at_8_12_16_bits() {
    let dir = common::temp_dir();
    let dir = dir.path();
    for bits in [8u32, 12, 16] {
        let max = (1u32 << bits) - 1;
        // 7×5 = 35 pixels per frame: odd, so 12-bit frames start mid-byte.
        let frames: Vec<Frame> = (0..4)
            .map(|k| {
                frame_of(7, 5, |x, y| {
                    ((x * 131 + y * 71 + k * 997) as u32 % (max + 1)) as u16
                })
            })
            .collect();
        let mut meta = VideoMetadata::new(VideoFormat::Mraw, 7, 5, 0, bits);
        meta.fps = Some(25_000.0);
        meta.exposure_s = Some(4e-5);
        meta.pixel_size_m = Some(60e-6);
        let p = dir.join(format!("r{bits}.cih"));
        let written = mraw::write_mraw(&p, &meta, frames.clone()).unwrap();
        assert_eq!(written.frames, 4);
        let size = std::fs::metadata(dir.join(format!("r{bits}.mraw")))
            .unwrap()
            .len();
        assert_eq!(size, (4 * 35 * bits as u64).div_ceil(8));
        let mut src = open_video(&p, &OpenOptions::default()).unwrap();
        let m = src.metadata().clone();
        assert_eq!((m.width, m.height, m.frames, m.bit_depth), (7, 5, 4, bits));
        assert_eq!(
            (m.fps, m.exposure_s, m.pixel_size_m),
            (meta.fps, meta.exposure_s, meta.pixel_size_m)
        );
        let read = read_all(src.as_mut());
        assert_eq!(read, frames, "{bits}-bit round trip");
        // 8-bit recordings are held in bytes, deeper ones in u16.
        assert!(read.iter().all(|f| is_u8(f) == (bits == 8)));
        // A value beyond the depth is refused.
        let too_big = frame_of(7, 5, |_, _| (max + 1).min(65535) as u16);
        if bits < 16 {
            let e = mraw::write_mraw(&p, &meta, [too_big]).unwrap_err();
            assert!(e.to_string().contains(&format!("≤ {max}")), "{e}");
        }
    }
}

#[test]
fn video_truncated_mraw_and_colour_headers_are_refused() {
    let dir = common::temp_dir();
    let dir = dir.path();
    let p = dir.join("t.cih");
    let meta = VideoMetadata::new(VideoFormat::Mraw, 4, 4, 0, 8);
    mraw::write_mraw(&p, &meta, [Frame::new(4, 4), Frame::new(4, 4)]).unwrap();
    let m = dir.join("t.mraw");
    let bytes = std::fs::read(&m).unwrap();
    std::fs::write(&m, &bytes[..20]).unwrap();
    let e = open_video(&p, &OpenOptions::default()).unwrap_err();
    assert!(e.is_invalid_input());
    let msg = e.to_string();
    assert!(
        msg.contains("20 bytes") && msg.contains("32 bytes"),
        "{msg}"
    );
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("Color Type : Mono", "Color Type : Color");
    std::fs::write(&p, text).unwrap();
    let e = open_video(&p, &OpenOptions::default()).unwrap_err();
    assert!(e.to_string().contains("unsupported colour"), "{e}");
    // A missing header beside an MRAW file, and garbage in a .cihx.
    std::fs::remove_file(&p).unwrap();
    let e = open_video(&m, &OpenOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no header"), "{e}");
    let x = dir.join("g.cihx");
    std::fs::write(&x, [0x00u8, 0xff, 0x13, 0x37].repeat(100)).unwrap();
    let e = open_video(&x, &OpenOptions::default()).unwrap_err();
    assert!(
        e.is_invalid_input() && e.to_string().contains("not a Photron header"),
        "{e}"
    );
}

#[test]
fn video_tiff_round_trips_and_takes_fps() {
    let dir = common::temp_dir();
    let dir = dir.path();
    for bits in [8u32, 16] {
        let max = ((1u32 << bits) - 1) as usize;
        let frames: Vec<Frame> = (0..3)
            .map(|k| {
                frame_of(9, 4, |x, y| {
                    ((x * 37 + y * 1013 + k * 4099) % (max + 1)) as u16
                })
            })
            .collect();
        let p = dir.join(format!("s{bits}.tif"));
        assert_eq!(tiff::write_tiff(&p, bits, frames.clone()).unwrap(), 3);
        let opts = OpenOptions { fps: Some(1000.0) };
        let mut src = open_video(&p, &opts).unwrap();
        let m = src.metadata().clone();
        assert_eq!(
            (m.format, m.width, m.height, m.frames, m.bit_depth),
            (VideoFormat::Tiff, 9, 4, 3, bits)
        );
        assert_eq!(m.fps, Some(1000.0));
        let read = read_all(src.as_mut());
        assert_eq!(read, frames);
        assert!(read.iter().all(|f| is_u8(f) == (bits == 8)));
        src.seek(1).unwrap();
        let mut f = Frame::default();
        assert!(src.read_frame(&mut f).unwrap());
        assert_eq!(f, frames[1]);
    }
    // --fps that contradicts a header's rate is refused.
    let p = dir.join("m.cih");
    let mut meta = VideoMetadata::new(VideoFormat::Mraw, 2, 2, 0, 8);
    meta.fps = Some(500.0);
    mraw::write_mraw(&p, &meta, [Frame::new(2, 2)]).unwrap();
    assert!(open_video(&p, &OpenOptions { fps: Some(500.0) }).is_ok());
    let e = open_video(&p, &OpenOptions { fps: Some(1000.0) }).unwrap_err();
    assert!(e.to_string().contains("header's rate 500"), "{e}");
}

#[test]
fn video_image_sequences_in_natural_order() {
    let dir = common::temp_dir();
    let dir = dir.path();
    // frame{k}.png holds the value k everywhere: the order read back is visible in the pixels.
    for k in [1u16, 2, 10, 3, 20] {
        let img = image::GrayImage::from_pixel(5, 3, image::Luma([k as u8]));
        img.save(dir.join(format!("frame{k}.png"))).unwrap();
    }
    std::fs::write(dir.join("notes.txt"), "not an image").unwrap();
    let mut src = open_video(dir, &OpenOptions { fps: Some(250.0) }).unwrap();
    let read = read_all(src.as_mut());
    assert!(read.iter().all(is_u8));
    let order: Vec<u16> = read.iter().map(|f| f.get(0, 0)).collect();
    assert_eq!(order, [1, 2, 3, 10, 20]);
    assert_eq!(src.metadata().fps, Some(250.0));
    // A glob, 16-bit PNGs and TIFF images in one folder.
    let img16 =
        image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(5, 3, image::Luma([40000u16]));
    img16.save(dir.join("deep_9.png")).unwrap();
    img16.save(dir.join("deep_11.png")).unwrap();
    let mut src = open_video(&dir.join("deep_*.png"), &OpenOptions::default()).unwrap();
    assert_eq!((src.metadata().frames, src.metadata().bit_depth), (2, 16));
    assert!(
        read_all(src.as_mut())
            .iter()
            .all(|f| f.get(4, 2) == 40000 && !is_u8(f))
    );
    // Single-page TIFF images, through the tiff decoder.
    let tifs = dir.join("tifs");
    std::fs::create_dir_all(&tifs).unwrap();
    for k in [10u16, 1, 2] {
        let f = Frame::from_pixels(3, 2, vec![k * 1000; 6]).unwrap();
        tiff::write_tiff(&tifs.join(format!("img{k}.tif")), 16, [f]).unwrap();
    }
    let mut src = open_video(&tifs, &OpenOptions::default()).unwrap();
    let order: Vec<u16> = read_all(src.as_mut()).iter().map(|f| f.get(2, 1)).collect();
    assert_eq!(order, [1000, 2000, 10000]);
    // Mixed sizes are caught when the odd image is reached.
    image::GrayImage::new(6, 3)
        .save(dir.join("frame30.png"))
        .unwrap();
    let mut src = open_video(&dir.join("frame*.png"), &OpenOptions::default()).unwrap();
    let mut f = Frame::default();
    src.seek(5).unwrap();
    let e = src.read_frame(&mut f).unwrap_err();
    assert!(e.to_string().contains("6×3"), "{e}");
}

/// A small deterministic generator (xorshift64*), so that the mutations are the same on every run.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = b.len();
        match rng.below(7) {
            0 => {
                // Flip bytes, half of the time in the table of contents.
                let i = if rng.below(2) == 0 && len > 0x140 {
                    0x100 + rng.below(0x40)
                } else {
                    rng.below(len)
                };
                if i < len {
                    b[i] = rng.next() as u8;
                }
            }
            1 => b.truncate(rng.below(len + 1)),
            2 => {
                let i = rng.below(len + 1);
                let n = rng.below(16);
                let junk: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                b.splice(i..i, junk);
            }
            3 => {
                let i = rng.below(len + 1);
                let j = (i + rng.below(64)).min(len);
                b.drain(i..j);
            }
            4 if len > 0x140 => {
                // A wild u64 into an offset or size field of the table of contents.
                let o = [0x108, 0x114, 0x11c, 0x12c, 0x134][rng.below(5)];
                b[o..o + 8].copy_from_slice(&rng.next().to_le_bytes());
            }
            5 => {
                // Duplicate a chunk elsewhere (repeats tags and lines).
                let i = rng.below(len + 1);
                let j = (i + rng.below(200)).min(len);
                let chunk = b[i..j].to_vec();
                let k = rng.below(len + 1);
                b.splice(k..k, chunk);
            }
            _ => {
                // Replace a digit with a non-digit, or a number with a huge one.
                if let Some(i) = (0..8)
                    .map(|_| rng.below(len))
                    .find(|&i| i < len && b[i].is_ascii_digit())
                {
                    let text: &[u8] =
                        [&b"-1"[..], b"99999999999999999999", b"x", b"1e400", b"0"][rng.below(5)];
                    b.splice(i..i + 1, text.iter().copied());
                }
            }
        }
    }
    b
}

#[test]
fn video_header_parser_survives_seeded_mutations() {
    let meta = {
        let mut m = VideoMetadata::new(VideoFormat::Mraw, 1024, 1024, 100, 12);
        m.fps = Some(25_000.0);
        m.exposure_s = Some(4e-5);
        m
    };
    // Our own text and XML headers always; the real recordings' headers (a binary CIHX container
    // written by Photron's software, and its XML block) when they are beside the project.
    let mut seeds = vec![
        cih::format_cih_text(&meta).into_bytes(),
        cih::format_cihx_xml(&meta).into_bytes(),
    ];
    if let Some(dir) = photron("video_header_parser_survives_seeded_mutations (real headers)") {
        let ball = std::fs::read(dir.join("ball_12bit.cihx")).unwrap();
        let xml = cih::cihx_xml_block(&ball).unwrap().as_bytes().to_vec();
        seeds.extend([std::fs::read(dir.join("beam.cihx")).unwrap(), ball, xml]);
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut ok, mut refused) = (0, 0);
    for seed in &seeds {
        for _ in 0..1500 {
            let input = mutate(&mut rng, seed);
            match cih::parse_header(&input) {
                Ok(m) => {
                    ok += 1;
                    assert!(m.width >= 1 && m.height >= 1 && m.frames >= 1);
                    assert!([8, 12, 16].contains(&m.bit_depth));
                }
                Err(e) => {
                    refused += 1;
                    assert!(!e.to_string().is_empty());
                }
            }
        }
    }
    // Both outcomes occur: the mutations reach past the first check.
    assert!(ok > 100 && refused > 100, "ok {ok}, refused {refused}");
}
