//! Photron camera information headers, the metadata of an MRAW recording.
//!
//! Three forms are read:
//! - `.cih` text: `Key : Value` lines (`Record Rate(fps) : 25000`, `Image Width : 1024`, …); lines
//!   without ` : ` (the `#Camera Information Header` banner, section marks) are ignored.
//! - `.cihx` container, as written by Photron FASTCAM Viewer 4: a text banner, then at byte 0x100 the
//!   magic `CIHX`, a u32 version (1), a u32 block count, and one 24-byte entry per block
//!   {u32 kind, u32 reserved, u64 offset, u64 size} (all little-endian; offsets from the start of the
//!   file). The block of kind 0 is the UTF-8 XML document whose root is `<cih>`; the other blocks
//!   (kind 4 in the cameras seen) are binary and not needed.
//! - `.cihx` as plain XML (the `<cih>` document on its own).
//!
//! In the XML, `recordInfo/shutterSpeed` is the reciprocal of the exposure in s (`200000` is 5 µs).
//! The pixel scale is taken from `plugin/calibration` when `distanceUnit` names a length unit
//! (`sizeOfPixel` in that unit); an uncalibrated header (empty unit) has none. The text form has no
//! standard pixel-scale key: vibrissa reads and writes its own `Pixel Size(m)`.

use super::{BitSide, HeaderError, VideoFormat, VideoMetadata};
use crate::error::IoError;
use std::path::Path;

/// Largest width or height accepted (the biggest Photron sensors are 2048 wide; this leaves room
/// while refusing the absurd sizes of a corrupt header before anything is allocated).
pub const MAX_SIDE: usize = 1 << 16;

/// Offset of the `.cihx` table of contents.
pub const CIHX_TOC_OFFSET: usize = 0x100;
/// Size of one `.cihx` table-of-contents entry.
pub const CIHX_ENTRY_SIZE: usize = 24;
/// Block kind of the XML document in a `.cihx` container.
pub const CIHX_KIND_XML: u32 = 0;

/// Reads the header `path` (`.cih` text or `.cihx`, told apart by content, not by extension); a
/// header that cannot be read is an [`IoError::Header`] holding the [`HeaderError`].
pub fn read_header(path: &Path) -> Result<VideoMetadata, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    parse_header(&bytes).map_err(|source| IoError::Header {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses header bytes of any of the three forms.
///
/// # Errors
/// [`HeaderError::NotAHeader`] for bytes that are neither a `.cihx` container nor text with
/// `Key : Value` lines nor XML; otherwise the errors of [`cihx_xml_block`], [`parse_cihx_xml`] and
/// [`parse_cih_text`].
pub fn parse_header(bytes: &[u8]) -> Result<VideoMetadata, HeaderError> {
    if bytes.len() >= CIHX_TOC_OFFSET + 4 && &bytes[CIHX_TOC_OFFSET..CIHX_TOC_OFFSET + 4] == b"CIHX"
    {
        return parse_cihx_xml(cihx_xml_block(bytes)?);
    }
    let text = std::str::from_utf8(bytes)
        .map_err(|_| HeaderError::NotAHeader {
            format: PHOTRON,
            reason: "neither a CIHX container (no 'CIHX' table of contents at 0x100) nor UTF-8 \
                     text"
                .into(),
        })?
        .trim_start_matches('\u{feff}');
    let head = text.trim_start();
    if head.starts_with('<') {
        parse_cihx_xml(text)
    } else {
        parse_cih_text(text)
    }
}

/// The format named by [`HeaderError::NotAHeader`] for Photron headers.
const PHOTRON: &str = "Photron";

/// The XML block of a `.cihx` container (see the module documentation for the layout).
///
/// # Errors
/// [`HeaderError::Truncated`] when the table of contents ends early,
/// [`HeaderError::BlockPastEnd`] when the XML block lies beyond the end of `bytes`,
/// [`HeaderError::NotUtf8`] for a block that is not text, [`HeaderError::NoXmlBlock`] when the table
/// lists no XML block.
pub fn cihx_xml_block(bytes: &[u8]) -> Result<&str, HeaderError> {
    let u32_at = |o: usize| -> Option<u32> {
        Some(u32::from_le_bytes(bytes.get(o..o + 4)?.try_into().ok()?))
    };
    let u64_at = |o: usize| -> Option<u64> {
        Some(u64::from_le_bytes(bytes.get(o..o + 8)?.try_into().ok()?))
    };
    let truncated = |need: usize| HeaderError::Truncated {
        part: "CIHX table of contents",
        len: bytes.len() as u64,
        need: need as u64,
    };
    let first = CIHX_TOC_OFFSET + 12;
    let count = u32_at(CIHX_TOC_OFFSET + 8).ok_or_else(|| truncated(first))? as usize;
    for i in 0..count {
        let e = first + i * CIHX_ENTRY_SIZE;
        if e + CIHX_ENTRY_SIZE > bytes.len() {
            return Err(truncated(e + CIHX_ENTRY_SIZE));
        }
        let entry = |o: usize| truncated(e + o);
        let kind = u32_at(e).ok_or_else(|| entry(4))?;
        if kind != CIHX_KIND_XML {
            continue;
        }
        let offset = u64_at(e + 8).ok_or_else(|| entry(16))?;
        let size = u64_at(e + 16).ok_or_else(|| entry(24))?;
        let end = offset
            .checked_add(size)
            .filter(|&x| x <= bytes.len() as u64);
        let Some(end) = end else {
            return Err(HeaderError::BlockPastEnd {
                offset,
                size,
                file_len: bytes.len() as u64,
            });
        };
        let block = &bytes[offset as usize..end as usize];
        let text = std::str::from_utf8(block).map_err(|e| HeaderError::NotUtf8 {
            part: "CIHX XML block",
            detail: e.to_string(),
        })?;
        return Ok(text.trim_start_matches('\u{feff}').trim_end_matches('\0'));
    }
    Err(HeaderError::NoXmlBlock {
        blocks: count as u64,
    })
}

/// Parses the `<cih>` XML document.
///
/// # Errors
/// [`HeaderError::MalformedXml`] for a document that does not parse or whose root is not `<cih>`;
/// otherwise as [`parse_cih_text`], naming the XML elements (`width`, `totalFrame`, `recordRate`).
pub fn parse_cihx_xml(xml: &str) -> Result<VideoMetadata, HeaderError> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| HeaderError::MalformedXml {
        detail: e.to_string(),
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "cih" {
        return Err(HeaderError::MalformedXml {
            detail: format!("the root is <{}>, expected <cih>", root.tag_name().name()),
        });
    }
    let get = |path: &str| -> Option<String> {
        let mut node = root;
        for part in path.split('/') {
            node = node
                .children()
                .find(|c| c.is_element() && c.tag_name().name() == part)?;
        }
        Some(node.text().unwrap_or("").trim().to_string())
    };
    let pixel = match (
        get("plugin/calibration/distanceUnit"),
        get("plugin/calibration/sizeOfPixel"),
    ) {
        (Some(unit), Some(size)) if !unit.is_empty() => match length_unit(&unit) {
            Some(f) => Some(f * parse_positive("sizeOfPixel", &size)?),
            None => None,
        },
        _ => None,
    };
    let exposure = match get("recordInfo/shutterSpeed") {
        Some(s) if !s.is_empty() => Some(1.0 / parse_positive("shutterSpeed", &s)?),
        _ => None,
    };
    let fields = Fields {
        width: get("imageDataInfo/resolution/width")
            .or_else(|| get("imageFileInfo/resolution/width")),
        height: get("imageDataInfo/resolution/height")
            .or_else(|| get("imageFileInfo/resolution/height")),
        frames: get("frameInfo/totalFrame"),
        bits: get("imageDataInfo/colorInfo/bit"),
        color_type: get("imageDataInfo/colorInfo/type"),
        effective_depth: get("imageDataInfo/effectiveBit/depth"),
        effective_side: get("imageDataInfo/effectiveBit/side"),
        fps: get("recordInfo/recordRate"),
        start_frame: get("frameInfo/startFrame"),
        file_format: get("imageFileInfo/fileFormat"),
        names: Names {
            width: "width",
            height: "height",
            frames: "totalFrame",
            bits: "colorInfo/bit",
            color_type: "colorInfo/type",
            effective_depth: "effectiveBit/depth",
            effective_side: "effectiveBit/side",
            fps: "recordRate",
            start_frame: "startFrame",
            file_format: "fileFormat",
        },
    };
    let mut m = fields.into_metadata()?;
    m.exposure_s = exposure;
    m.pixel_size_m = pixel;
    m.camera = get("deviceInfo/deviceName").filter(|s| !s.is_empty());
    m.date = get("fileInfo/date").filter(|s| !s.is_empty());
    m.comment = get("basicInfo/comment").filter(|s| !s.is_empty());
    Ok(m)
}

/// Parses the text form (`Key : Value` lines).
///
/// # Errors
/// [`HeaderError::NotAHeader`] for a text without a `Key : Value` line;
/// [`HeaderError::MissingField`] naming the first of `Image Width`, `Image Height`, `Total Frame`,
/// `Color Bit` that is absent; [`HeaderError::BadValue`] naming the field, its value and its valid
/// range; [`HeaderError::UnsupportedBitDepth`], [`HeaderError::UnsupportedColour`] and
/// [`HeaderError::Unsupported`] (a file format other than MRAW) for frames the reader does not
/// decode.
pub fn parse_cih_text(text: &str) -> Result<VideoMetadata, HeaderError> {
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    for line in text.lines() {
        let line = line.trim_end_matches('\r');
        if line.starts_with('#') {
            continue;
        }
        if let Some((k, v)) = line.split_once(" : ") {
            pairs.push((k.trim(), v.trim()));
        }
    }
    if pairs.is_empty() {
        return Err(HeaderError::NotAHeader {
            format: PHOTRON,
            reason: "no 'Key : Value' lines (and not a CIHX file)".into(),
        });
    }
    let get = |key: &str| -> Option<String> {
        pairs
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.to_string())
    };
    let exposure = match get("Shutter Speed(s)") {
        Some(s) if !s.is_empty() => Some(parse_shutter(&s)?),
        _ => None,
    };
    let pixel = match get("Pixel Size(m)") {
        Some(s) => Some(parse_positive("Pixel Size(m)", &s)?),
        None => None,
    };
    let names = Names {
        width: "Image Width",
        height: "Image Height",
        frames: "Total Frame",
        bits: "Color Bit",
        color_type: "Color Type",
        effective_depth: "EffectiveBit Depth",
        effective_side: "EffectiveBit Side",
        fps: "Record Rate(fps)",
        start_frame: "Start Frame",
        file_format: "File Format",
    };
    let fields = Fields {
        width: get(names.width),
        height: get(names.height),
        frames: get(names.frames),
        bits: get(names.bits),
        color_type: get(names.color_type),
        effective_depth: get(names.effective_depth),
        effective_side: get(names.effective_side),
        fps: get(names.fps),
        start_frame: get(names.start_frame),
        file_format: get(names.file_format),
        names,
    };
    let mut m = fields.into_metadata()?;
    m.exposure_s = exposure;
    m.pixel_size_m = pixel;
    m.camera = get("Camera Type").filter(|s| !s.is_empty());
    m.date = get("Date").filter(|s| !s.is_empty());
    m.comment = get("Comment Text").filter(|s| !s.is_empty());
    Ok(m)
}

/// The text header vibrissa writes beside an MRAW file: the keys Photron's own `.cih` uses for the
/// fields of `meta`, plus `Pixel Size(m)` when known.
pub fn format_cih_text(meta: &VideoMetadata) -> String {
    let mut s = String::from("#Camera Information Header\n");
    let mut kv = |k: &str, v: String| {
        s.push_str(k);
        s.push_str(" : ");
        s.push_str(&v);
        s.push('\n');
    };
    if let Some(d) = &meta.date {
        kv("Date", d.clone());
    }
    if let Some(c) = &meta.camera {
        kv("Camera Type", c.clone());
    }
    if let Some(f) = meta.fps {
        kv("Record Rate(fps)", format!("{f:?}"));
    }
    if let Some(e) = meta.exposure_s {
        kv("Shutter Speed(s)", format!("{e:?}"));
    }
    kv("Total Frame", meta.frames.to_string());
    kv("Original Total Frame", meta.frames.to_string());
    kv("Start Frame", meta.start_frame.to_string());
    kv("Image Width", meta.width.to_string());
    kv("Image Height", meta.height.to_string());
    kv("Color Type", "Mono".into());
    kv("Color Bit", meta.bit_depth.to_string());
    kv("File Format", "MRaw".into());
    kv("EffectiveBit Depth", meta.effective_bit_depth.to_string());
    kv(
        "EffectiveBit Side",
        match meta.effective_bit_side {
            BitSide::Lower => "Lower",
            BitSide::Higher => "Higher",
        }
        .into(),
    );
    if let Some(p) = meta.pixel_size_m {
        kv("Pixel Size(m)", format!("{p:?}"));
    }
    if let Some(c) = &meta.comment {
        kv("Comment Text", c.replace(['\n', '\r'], " "));
    }
    s
}

/// The plain-XML `.cihx` header vibrissa writes beside an MRAW file (the `<cih>` document that
/// [`parse_cihx_xml`] reads, without the binary container): size, depth, rate, exposure (as
/// `shutterSpeed`, its reciprocal) and the pixel calibration in mm.
pub fn format_cihx_xml(meta: &VideoMetadata) -> String {
    fn esc(s: &str) -> String {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<cih>\n");
    if let Some(d) = &meta.date {
        s.push_str(&format!("  <fileInfo><date>{}</date></fileInfo>\n", esc(d)));
    }
    if let Some(c) = &meta.comment {
        s.push_str(&format!(
            "  <basicInfo><comment>{}</comment></basicInfo>\n",
            esc(c)
        ));
    }
    if let Some(c) = &meta.camera {
        s.push_str(&format!(
            "  <deviceInfo><deviceName>{}</deviceName></deviceInfo>\n",
            esc(c)
        ));
    }
    s.push_str("  <recordInfo>\n");
    if let Some(f) = meta.fps {
        s.push_str(&format!("    <recordRate>{f:?}</recordRate>\n"));
    }
    if let Some(e) = meta.exposure_s {
        s.push_str(&format!("    <shutterSpeed>{:?}</shutterSpeed>\n", 1.0 / e));
    }
    s.push_str("  </recordInfo>\n");
    s.push_str(&format!(
        "  <frameInfo><totalFrame>{}</totalFrame><startFrame>{}</startFrame></frameInfo>\n",
        meta.frames, meta.start_frame
    ));
    let side = match meta.effective_bit_side {
        BitSide::Lower => "Lower",
        BitSide::Higher => "Higher",
    };
    s.push_str(&format!(
        "  <imageDataInfo>\n    <resolution><width>{}</width><height>{}</height></resolution>\n    \
         <colorInfo><type>Mono</type><bit>{}</bit></colorInfo>\n    \
         <effectiveBit><depth>{}</depth><side>{side}</side></effectiveBit>\n  </imageDataInfo>\n",
        meta.width, meta.height, meta.bit_depth, meta.effective_bit_depth
    ));
    s.push_str("  <imageFileInfo><fileFormat>MRaw</fileFormat></imageFileInfo>\n");
    if let Some(p) = meta.pixel_size_m {
        s.push_str(&format!(
            "  <plugin><calibration><distanceUnit>mm</distanceUnit><sizeOfPixel>{:?}</sizeOfPixel>\
             </calibration></plugin>\n",
            p * 1e3
        ));
    }
    s.push_str("</cih>\n");
    s
}

/// The header's names of the fields common to both forms, for the errors.
struct Names {
    width: &'static str,
    height: &'static str,
    frames: &'static str,
    bits: &'static str,
    color_type: &'static str,
    effective_depth: &'static str,
    effective_side: &'static str,
    fps: &'static str,
    start_frame: &'static str,
    file_format: &'static str,
}

/// The raw text of the fields common to both header forms.
struct Fields {
    width: Option<String>,
    height: Option<String>,
    frames: Option<String>,
    bits: Option<String>,
    color_type: Option<String>,
    effective_depth: Option<String>,
    effective_side: Option<String>,
    fps: Option<String>,
    start_frame: Option<String>,
    file_format: Option<String>,
    names: Names,
}

impl Fields {
    fn into_metadata(self) -> Result<VideoMetadata, HeaderError> {
        let n = &self.names;
        let need =
            |v: Option<String>, field: &'static str| v.ok_or(HeaderError::MissingField { field });
        let width = parse_count(n.width, &need(self.width, n.width)?)?;
        let height = parse_count(n.height, &need(self.height, n.height)?)?;
        for (field, v) in [(n.width, width), (n.height, height)] {
            if v == 0 || v > MAX_SIDE {
                return Err(HeaderError::BadValue {
                    field,
                    value: v.to_string(),
                    expected: format!("1..={MAX_SIDE}"),
                });
            }
        }
        let frames = parse_count(n.frames, &need(self.frames, n.frames)?)?;
        if frames == 0 {
            return Err(HeaderError::BadValue {
                field: n.frames,
                value: "0".into(),
                expected: "at least 1 (the recording has no frames)".into(),
            });
        }
        if let Some(ff) = &self.file_format
            && !ff.eq_ignore_ascii_case("mraw")
        {
            return Err(HeaderError::Unsupported {
                field: n.file_format,
                value: ff.clone(),
                supported: "only MRAW frames are read (export TIFF recordings as multi-page \
                            TIFF)",
            });
        }
        if let Some(ct) = &self.color_type {
            // "Raw" is what newer monochrome cameras write: one sample per pixel, read as is.
            if !(ct.eq_ignore_ascii_case("mono") || ct.eq_ignore_ascii_case("raw")) {
                return Err(HeaderError::UnsupportedColour {
                    field: n.color_type,
                    value: ct.clone(),
                });
            }
        }
        let bits = parse_count(n.bits, &need(self.bits, n.bits)?)?;
        let Some(bits) = u32::try_from(bits)
            .ok()
            .filter(|b| VideoFormat::Mraw.bit_depths().contains(b))
        else {
            return Err(HeaderError::UnsupportedBitDepth {
                field: n.bits,
                bits: bits as u64,
                format: VideoFormat::Mraw,
            });
        };
        let effective_bit_depth = match self.effective_depth {
            Some(s) if !s.is_empty() => {
                let e = parse_count(n.effective_depth, &s)?;
                if e == 0 || e > bits as usize {
                    return Err(HeaderError::BadValue {
                        field: n.effective_depth,
                        value: e.to_string(),
                        expected: format!("1..={bits} for {bits}-bit pixels"),
                    });
                }
                e as u32
            }
            _ => bits,
        };
        let effective_bit_side = match self.effective_side.as_deref() {
            None | Some("") => BitSide::Lower,
            Some(s) if s.eq_ignore_ascii_case("lower") => BitSide::Lower,
            Some(s) if s.eq_ignore_ascii_case("higher") => BitSide::Higher,
            Some(s) => {
                return Err(HeaderError::BadValue {
                    field: n.effective_side,
                    value: s.to_string(),
                    expected: "Lower or Higher".into(),
                });
            }
        };
        let fps = match self.fps {
            Some(s) if !s.is_empty() => Some(parse_positive(n.fps, &s)?),
            _ => None,
        };
        let start_frame = match self.start_frame {
            Some(s) if !s.is_empty() => s.parse::<i64>().map_err(|_| HeaderError::BadValue {
                field: n.start_frame,
                value: s.clone(),
                expected: "an integer".into(),
            })?,
            _ => 0,
        };
        let mut m = VideoMetadata::new(VideoFormat::Mraw, width, height, frames, bits);
        m.effective_bit_depth = effective_bit_depth;
        m.effective_bit_side = effective_bit_side;
        m.fps = fps;
        m.start_frame = start_frame;
        m.color_type = self.color_type;
        Ok(m)
    }
}

fn parse_count(field: &'static str, s: &str) -> Result<usize, HeaderError> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| HeaderError::BadValue {
            field,
            value: s.to_string(),
            expected: "a non-negative integer".into(),
        })
}

fn parse_positive(field: &'static str, s: &str) -> Result<f64, HeaderError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(HeaderError::BadValue {
            field,
            value: s.to_string(),
            expected: "a finite number > 0".into(),
        }),
    }
}

/// `Shutter Speed(s)` of a text header: `1/5000` (a fraction of a second) or a number of seconds.
fn parse_shutter(s: &str) -> Result<f64, HeaderError> {
    let field = "Shutter Speed(s)";
    match s.split_once('/') {
        Some((a, b)) => {
            let bad = |_| HeaderError::BadValue {
                field,
                value: s.to_string(),
                expected: "a number of seconds > 0 or a fraction 1/N".into(),
            };
            let a = parse_positive(field, a).map_err(bad)?;
            let b = parse_positive(field, b).map_err(bad)?;
            Ok(a / b)
        }
        None => parse_positive(field, s),
    }
}

/// Metres per unit of a calibration's `distanceUnit`.
fn length_unit(unit: &str) -> Option<f64> {
    Some(match unit.trim().to_ascii_lowercase().as_str() {
        "m" => 1.0,
        "cm" => 1e-2,
        "mm" | "milimeters (mm)" | "millimeters (mm)" => 1e-3,
        "um" | "µm" | "μm" => 1e-6,
        "nm" => 1e-9,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `.cihx` container (banner, table of contents at 0x100, a binary block, the XML block).
    fn container(xml: &str) -> Vec<u8> {
        let mut b = b"Photron CIHX (synthetic)".to_vec();
        b.resize(CIHX_TOC_OFFSET, 0);
        b.extend_from_slice(b"CIHX");
        b.extend_from_slice(&1u32.to_le_bytes());
        b.extend_from_slice(&2u32.to_le_bytes());
        let data = CIHX_TOC_OFFSET + 12 + 2 * CIHX_ENTRY_SIZE;
        for (kind, off, size) in [(4u32, data, 16usize), (CIHX_KIND_XML, data + 16, xml.len())] {
            b.extend_from_slice(&kind.to_le_bytes());
            b.extend_from_slice(&0u32.to_le_bytes());
            b.extend_from_slice(&(off as u64).to_le_bytes());
            b.extend_from_slice(&(size as u64).to_le_bytes());
        }
        b.extend_from_slice(&[0xAB; 16]);
        b.extend_from_slice(xml.as_bytes());
        b
    }

    #[test]
    fn parser_survives_random_mutations() {
        // The fuzz target of fuzz/ on the stable toolchain, bounded: 3 × 20000 deterministic random
        // mutations (byte flips, insertions, deletions, truncations, splices of other seeds) of a
        // text header, a plain-XML header and a binary container must each give a value or an
        // error, never a panic; a value must be a readable recording's.
        let mut m = VideoMetadata::new(VideoFormat::Mraw, 640, 48, 30, 12);
        m.fps = Some(25_000.0);
        m.exposure_s = Some(4e-5);
        m.pixel_size_m = Some(60e-6);
        let xml = format_cihx_xml(&m);
        let seeds = [
            format_cih_text(&m).into_bytes(),
            xml.clone().into_bytes(),
            container(&xml),
        ];
        for s in &seeds {
            assert_eq!(parse_header(s).unwrap().width, 640, "seed must parse");
        }
        // xorshift64*: deterministic, no dependency.
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            state.wrapping_mul(0x2545_F491_4F6C_DD1D)
        };
        let interesting: [&[u8]; 8] = [
            b"0",
            b"-1",
            b"99999999999999999999",
            b" : ",
            b"<",
            b"</cih>",
            b"\xff\xfe",
            b"NaN",
        ];
        let mut parsed = 0usize;
        for seed in &seeds {
            for _ in 0..20_000 {
                let mut d = seed.clone();
                for _ in 0..1 + next() % 4 {
                    let len = d.len().max(1);
                    let at = (next() as usize) % len;
                    match next() % 6 {
                        0 if !d.is_empty() => d[at] ^= 1 << (next() % 8),
                        1 => d.insert(at.min(d.len()), next() as u8),
                        2 if !d.is_empty() => {
                            let n = ((next() % 16) as usize).min(d.len() - at);
                            d.drain(at..at + n);
                        }
                        3 => d.truncate(at),
                        4 => {
                            let w = interesting[(next() % 8) as usize];
                            let at = at.min(d.len());
                            d.splice(at..at, w.iter().copied());
                        }
                        _ => {
                            let other = &seeds[(next() % 3) as usize];
                            let from = (next() as usize) % other.len();
                            let n = ((next() % 64) as usize).min(other.len() - from);
                            let at = at.min(d.len());
                            d.splice(at..at, other[from..from + n].iter().copied());
                        }
                    }
                }
                if let Ok(h) = parse_header(&d) {
                    parsed += 1;
                    assert!(h.width >= 1 && h.height >= 1 && h.frames >= 1);
                    assert!(h.width <= MAX_SIDE && h.height <= MAX_SIDE);
                    assert!([8, 12, 16].contains(&h.bit_depth));
                    assert!(h.effective_bit_depth >= 1 && h.effective_bit_depth <= h.bit_depth);
                }
            }
        }
        // The mutants must reach the parser's depths, not only its first check: thousands still parse (5896 when written).
        assert!(parsed > 3_000, "only {parsed} of 60000 mutants parsed");
    }

    #[test]
    fn cihx_xml_written_reads_back() {
        let mut m = VideoMetadata::new(VideoFormat::Mraw, 320, 48, 17, 12);
        m.fps = Some(25_000.0);
        m.exposure_s = Some(2.0e-5);
        m.pixel_size_m = Some(60e-6);
        m.start_frame = -3;
        m.comment = Some("a <b> & c".into());
        let back = parse_header(format_cihx_xml(&m).as_bytes()).unwrap();
        assert_eq!(
            (back.width, back.height, back.frames, back.bit_depth),
            (320, 48, 17, 12)
        );
        assert_eq!(back.fps, Some(25_000.0));
        assert_eq!(back.start_frame, -3);
        assert_eq!(back.comment.as_deref(), Some("a <b> & c"));
        assert!((back.exposure_s.unwrap() / 2.0e-5 - 1.0).abs() < 1e-12);
        assert!((back.pixel_size_m.unwrap() / 60e-6 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn text_header_round_trips() {
        let mut m = VideoMetadata::new(VideoFormat::Mraw, 640, 480, 7, 12);
        m.fps = Some(25_000.0);
        m.exposure_s = Some(4e-5);
        m.pixel_size_m = Some(60e-6);
        m.start_frame = -3;
        m.comment = Some("two\nlines".into());
        let text = format_cih_text(&m);
        let back = parse_header(text.as_bytes()).unwrap();
        m.comment = Some("two lines".into());
        assert_eq!(back, m);
    }

    #[test]
    fn photron_text_header_fields() {
        // Keys and value forms as Photron FASTCAM Viewer writes them.
        let text = "#Camera Information Header\r\nDate : 2016/03/01\r\nCamera Type : FASTCAM APX RS\r\n\
            Record Rate(fps) : 5000\r\nShutter Speed(s) : 1/5000\r\nTotal Frame : 100\r\n\
            Start Frame : -50\r\nImage Width : 1024\r\nImage Height : 1024\r\nColor Type : Mono\r\n\
            Color Bit : 8\r\nFile Format : MRaw\r\nEffectiveBit Depth : 8\r\n";
        let m = parse_header(text.as_bytes()).unwrap();
        assert_eq!(
            (m.width, m.height, m.frames, m.bit_depth),
            (1024, 1024, 100, 8)
        );
        assert_eq!(m.fps, Some(5000.0));
        assert_eq!(m.exposure_s, Some(1.0 / 5000.0));
        assert_eq!(m.start_frame, -50);
        assert_eq!(m.camera.as_deref(), Some("FASTCAM APX RS"));
        assert_eq!(m.pixel_size_m, None);
    }

    /// A valid text header with the line starting with `key` left out, or its value replaced.
    fn text_with(key: &str, value: Option<&str>) -> String {
        let mut m = VideoMetadata::new(VideoFormat::Mraw, 8, 4, 2, 12);
        m.fps = Some(25_000.0);
        m.exposure_s = Some(4e-5);
        format_cih_text(&m)
            .lines()
            .filter_map(|l| match (l.starts_with(&format!("{key} : ")), value) {
                (false, _) => Some(l.to_string()),
                (true, None) => None,
                (true, Some(v)) => Some(format!("{key} : {v}")),
            })
            .map(|l| l + "\n")
            .collect()
    }

    #[test]
    fn errors_are_variants_naming_the_field() {
        // The unchanged header parses: the variants below come from the one change each makes.
        assert!(parse_header(text_with("Date", None).as_bytes()).is_ok());
        // A missing field of each kind that the reader cannot do without.
        for key in ["Image Width", "Image Height", "Total Frame", "Color Bit"] {
            let e = parse_header(text_with(key, None).as_bytes()).unwrap_err();
            assert_eq!(e, HeaderError::MissingField { field: key }, "{key}");
        }
        // Without its frame rate, the text header still parses (the rate is then given by --fps);
        // with a bad one, the error names the field and the value.
        let m = parse_header(text_with("Record Rate(fps)", None).as_bytes()).unwrap();
        assert_eq!(m.fps, None);
        for bad in ["0", "-25000", "fast", "inf"] {
            match parse_header(text_with("Record Rate(fps)", Some(bad)).as_bytes()) {
                Err(HeaderError::BadValue { field, value, .. }) => {
                    assert_eq!((field, value.as_str()), ("Record Rate(fps)", bad));
                }
                other => panic!("{bad}: {other:?}"),
            }
        }
        match parse_header(text_with("Image Width", Some("0")).as_bytes()) {
            Err(HeaderError::BadValue {
                field, expected, ..
            }) => {
                assert_eq!(field, "Image Width");
                assert!(expected.contains(&MAX_SIDE.to_string()), "{expected}");
            }
            other => panic!("{other:?}"),
        }
        match parse_header(text_with("Total Frame", Some("0")).as_bytes()) {
            Err(HeaderError::BadValue { field, .. }) => assert_eq!(field, "Total Frame"),
            other => panic!("{other:?}"),
        }
        // More effective bits than stored bits.
        match parse_header(text_with("EffectiveBit Depth", Some("14")).as_bytes()) {
            Err(HeaderError::BadValue { field, value, .. }) => {
                assert_eq!((field, value.as_str()), ("EffectiveBit Depth", "14"));
            }
            other => panic!("{other:?}"),
        }
        match parse_header(text_with("Shutter Speed(s)", Some("1/0")).as_bytes()) {
            Err(HeaderError::BadValue { field, .. }) => assert_eq!(field, "Shutter Speed(s)"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn colour_and_odd_depths_are_refused_clearly() {
        let e = parse_header(text_with("Color Type", Some("Color")).as_bytes()).unwrap_err();
        assert_eq!(
            e,
            HeaderError::UnsupportedColour {
                field: "Color Type",
                value: "Color".into()
            }
        );
        assert!(e.to_string().contains("unsupported colour"), "{e}");
        for bits in [10u64, 24] {
            let text = text_with("Color Bit", Some(&bits.to_string()))
                .replace("EffectiveBit Depth : 12\n", "");
            let e = parse_header(text.as_bytes()).unwrap_err();
            assert_eq!(
                e,
                HeaderError::UnsupportedBitDepth {
                    field: "Color Bit",
                    bits,
                    format: VideoFormat::Mraw
                }
            );
            assert!(
                e.to_string().contains(&format!("Color Bit = {bits}")),
                "{e}"
            );
        }
        let e = parse_header(text_with("File Format", Some("TIFF")).as_bytes()).unwrap_err();
        assert!(
            matches!(e, HeaderError::Unsupported { field: "File Format", ref value, .. } if value == "TIFF"),
            "{e:?}"
        );
        let e = parse_header(b"Image Width : 8\n").unwrap_err();
        assert_eq!(
            e,
            HeaderError::MissingField {
                field: "Image Height"
            }
        );
        assert!(e.to_string().contains("no Image Height"), "{e}");
    }

    #[test]
    fn not_a_header_malformed_xml_and_broken_containers() {
        assert!(matches!(
            parse_header(&[0xff, 0xfe, 0x00, 0x80]),
            Err(HeaderError::NotAHeader {
                format: "Photron",
                ..
            })
        ));
        assert!(matches!(
            parse_header(b"no key value lines here\n"),
            Err(HeaderError::NotAHeader { .. })
        ));
        assert!(matches!(
            parse_header(b"<cih><imageDataInfo>"),
            Err(HeaderError::MalformedXml { .. })
        ));
        assert!(matches!(
            parse_header(b"<other/>"),
            Err(HeaderError::MalformedXml { .. })
        ));
        // The XML names its own elements.
        let m = VideoMetadata::new(VideoFormat::Mraw, 8, 4, 2, 8);
        let xml = format_cihx_xml(&m).replace("<totalFrame>2</totalFrame>", "");
        assert_eq!(
            parse_header(xml.as_bytes()).unwrap_err(),
            HeaderError::MissingField {
                field: "totalFrame"
            }
        );
        // A container: cut inside its table, its XML block moved past the end, no XML block.
        let good = container(&format_cihx_xml(&m));
        assert!(parse_header(&good).is_ok());
        let cut = &good[..CIHX_TOC_OFFSET + 12 + CIHX_ENTRY_SIZE + 4];
        match parse_header(cut) {
            Err(HeaderError::Truncated { len, need, .. }) => {
                assert_eq!(len, cut.len() as u64);
                assert!(need > len);
            }
            other => panic!("{other:?}"),
        }
        let xml_entry = CIHX_TOC_OFFSET + 12 + CIHX_ENTRY_SIZE;
        let mut past = good.clone();
        past[xml_entry + 8..xml_entry + 16].copy_from_slice(&(good.len() as u64).to_le_bytes());
        assert!(matches!(
            parse_header(&past),
            Err(HeaderError::BlockPastEnd { offset, file_len, .. })
                if offset == good.len() as u64 && file_len == good.len() as u64
        ));
        let mut none = good.clone();
        none[xml_entry..xml_entry + 4].copy_from_slice(&4u32.to_le_bytes());
        assert_eq!(
            parse_header(&none).unwrap_err(),
            HeaderError::NoXmlBlock { blocks: 2 }
        );
    }

    #[test]
    fn plain_xml_cihx_and_calibration() {
        let xml = "<?xml version=\"1.0\"?><cih><imageDataInfo><resolution><width>4</width>\
            <height>2</height></resolution><colorInfo><type>Mono</type><bit>8</bit></colorInfo>\
            </imageDataInfo><frameInfo><totalFrame>3</totalFrame><startFrame>5</startFrame>\
            </frameInfo><recordInfo><recordRate>1000</recordRate><shutterSpeed>2000</shutterSpeed>\
            </recordInfo><plugin><calibration><distanceUnit>mm</distanceUnit>\
            <sizeOfPixel>0.06</sizeOfPixel></calibration></plugin></cih>";
        let m = parse_header(xml.as_bytes()).unwrap();
        assert_eq!((m.width, m.height, m.frames, m.start_frame), (4, 2, 3, 5));
        assert_eq!(m.exposure_s, Some(1.0 / 2000.0));
        assert!((m.pixel_size_m.unwrap() - 60e-6).abs() < 1e-18);
        assert!(parse_header(b"<cih><imageDataInfo>").is_err());
    }
}
