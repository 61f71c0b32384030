//! What is wrong with a recording's header ([`HeaderError`]): the errors of the Photron header
//! parsers ([`super::cih`]) and of the StreamPix `.seq` header parser ([`super::seq`]), with variants
//! a caller can match. The readers wrap them, with the file's path, in [`crate::IoError::Header`].

use super::VideoFormat;

/// A header that cannot be read: not a header of the format at all, cut short, missing a field,
/// holding a bad value, or describing frames the readers do not decode. Each message names the
/// header's own field (`Record Rate(fps)`, `recordRate`, `ImageBitDepth`) and, for a value, what
/// was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum HeaderError {
    /// The bytes are not a header of the format: neither of a `.cihx` container nor text, a text
    /// without one `Key : Value` line, a file that does not start with the `.seq` magic.
    #[error("not a {format} header: {reason}")]
    NotAHeader {
        /// The format looked for (`Photron`, `StreamPix sequence`).
        format: &'static str,
        /// What was found instead.
        reason: String,
    },
    /// The header (or a table in it) ends before its fields do.
    #[error("{part} is truncated: {len} bytes, {need} needed")]
    Truncated {
        /// What is cut short (`CIHX table of contents`, `StreamPix sequence header`).
        part: &'static str,
        /// Bytes there are.
        len: u64,
        /// Bytes the part needs.
        need: u64,
    },
    /// A `.cihx` container whose table of contents lists no XML block (kind 0).
    #[error("CIHX table of contents lists {blocks} blocks and none is the XML header (kind 0)")]
    NoXmlBlock {
        /// Blocks the table lists.
        blocks: u64,
    },
    /// A `.cihx` container whose XML block lies (partly) beyond the end of the file.
    #[error(
        "CIHX XML block at offset {offset}, size {size} runs past the end of the file ({file_len} \
         bytes)"
    )]
    BlockPastEnd {
        /// Where the block starts (bytes from the start of the file).
        offset: u64,
        /// The block's size in bytes.
        size: u64,
        /// The file's size in bytes.
        file_len: u64,
    },
    /// Text that is not UTF-8 where the format has UTF-8.
    #[error("{part} is not UTF-8 ({detail})")]
    NotUtf8 {
        /// Which text (`CIHX XML block`).
        part: &'static str,
        /// Where the decoding failed.
        detail: String,
    },
    /// The XML document does not parse, or its root is not `<cih>`.
    #[error("CIHX XML is malformed: {detail}")]
    MalformedXml {
        /// The XML parser's message, or the root found.
        detail: String,
    },
    /// A field the readers need is absent.
    #[error("header has no {field}")]
    MissingField {
        /// The header's name of the field (`Record Rate(fps)`, `totalFrame`).
        field: &'static str,
    },
    /// A field holds a value outside its valid range, or one that contradicts other fields.
    #[error("{field} = '{value}': expected {expected}")]
    BadValue {
        /// The header's name of the field.
        field: &'static str,
        /// The value found, as written in the header (or as read from it).
        value: String,
        /// What the field may hold.
        expected: String,
    },
    /// A sample depth the readers do not decode.
    #[error("unsupported {field} = {bits}: {}", supported_depths(*format, *bits))]
    UnsupportedBitDepth {
        /// The header's name of the field (`Color Bit`, `ImageBitDepth`).
        field: &'static str,
        /// The depth found.
        bits: u64,
        /// The container, whose depths ([`VideoFormat::bit_depths`]) are the ones read.
        format: VideoFormat,
    },
    /// A colour recording (only monochrome frames are read).
    #[error("unsupported colour recording ({field} '{value}'): only monochrome frames are read")]
    UnsupportedColour {
        /// The header's name of the field (`Color Type`, `ImageFormat`).
        field: &'static str,
        /// The value found (with its meaning for a numeric code).
        value: String,
    },
    /// Another storage the readers do not decode: a file format other than MRAW, compressed
    /// frames, a monochrome layout other than plain samples.
    #[error("unsupported {field} '{value}': {supported}")]
    Unsupported {
        /// The header's name of the field (`File Format`, `CompressionFormat`, `ImageFormat`).
        field: &'static str,
        /// The value found (with its meaning for a numeric code).
        value: String,
        /// What is read, and what to do otherwise.
        supported: &'static str,
    },
}

/// The depths the readers of `format` decode, in words, with a hint for colour depths.
fn supported_depths(format: VideoFormat, bits: u64) -> String {
    let names: Vec<String> = format
        .bit_depths()
        .iter()
        .map(|&b| match (b, format) {
            (12, VideoFormat::Mraw) => "12 (packed)".to_string(),
            _ => b.to_string(),
        })
        .collect();
    let list = match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => "no depth".to_string(),
    };
    let hint = if bits >= 24 {
        " (24 or more bits is a colour recording)"
    } else {
        ""
    };
    format!("only {list} bits per sample are read{hint}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_field_the_value_and_what_is_read() {
        let e = HeaderError::BadValue {
            field: "Image Width",
            value: "0".into(),
            expected: "1..=65536".into(),
        };
        assert_eq!(e.to_string(), "Image Width = '0': expected 1..=65536");
        let e = HeaderError::UnsupportedBitDepth {
            field: "Color Bit",
            bits: 24,
            format: VideoFormat::Mraw,
        };
        assert_eq!(
            e.to_string(),
            "unsupported Color Bit = 24: only 8, 12 (packed) and 16 bits per sample are read \
             (24 or more bits is a colour recording)"
        );
        let e = HeaderError::UnsupportedBitDepth {
            field: "ImageBitDepth",
            bits: 12,
            format: VideoFormat::Seq,
        };
        assert_eq!(
            e.to_string(),
            "unsupported ImageBitDepth = 12: only 8 and 16 bits per sample are read"
        );
    }
}
