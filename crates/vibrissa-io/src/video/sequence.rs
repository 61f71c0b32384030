//! A recording stored as one image per frame: every `.png`, `.tif` or `.tiff` file of a folder, or the
//! files matching a pattern with `*` and `?` in its file name (`shots/frame*.png`), in natural order
//! (`frame2` before `frame10`). PNG through `image`, TIFF (first page) through `tiff`; 8- or 16-bit
//! grey only. Images are decoded one at a time; the first fixes the size and depth.

use super::{Frame, FrameSource, VideoFormat, VideoMetadata, format_error};
use crate::error::IoError;
use std::cmp::Ordering;
use std::path::{Path, PathBuf};

/// A folder or glob of images, read one image per frame.
#[derive(Debug)]
pub struct SequenceReader {
    pub(crate) meta: VideoMetadata,
    path: PathBuf,
    files: Vec<PathBuf>,
    next: usize,
}

/// True when the file name of `path` holds a wildcard (`*` or `?`).
pub fn is_pattern(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|n| n.to_string_lossy().contains(['*', '?']))
}

/// True when `name` matches `pattern`, where `*` is any run of characters and `?` any one character.
pub fn wildcard_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    // Classic greedy matching with backtracking to the last star.
    let (mut i, mut j) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some((i, j));
            i += 1;
        } else if let Some((si, sj)) = star {
            i = si + 1;
            j = sj + 1;
            star = Some((si, sj + 1));
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

/// Natural order of file names: runs of digits compare as numbers, the rest character by character.
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        match (a.chars().next(), b.chars().next()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let da = a.len() - a.trim_start_matches(|c: char| c.is_ascii_digit()).len();
                let db = b.len() - b.trim_start_matches(|c: char| c.is_ascii_digit()).len();
                let (na, nb) = (&a[..da], &b[..db]);
                let (ta, tb) = (na.trim_start_matches('0'), nb.trim_start_matches('0'));
                let ord = ta
                    .len()
                    .cmp(&tb.len())
                    .then_with(|| ta.cmp(tb))
                    .then_with(|| na.len().cmp(&nb.len()));
                if ord != Ordering::Equal {
                    return ord;
                }
                a = &a[da..];
                b = &b[db..];
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                a = &a[x.len_utf8()..];
                b = &b[y.len_utf8()..];
            }
        }
    }
}

fn is_image(path: &Path) -> bool {
    matches!(
        crate::table::extension(path).as_deref(),
        Some("png" | "tif" | "tiff")
    )
}

/// The image files a folder or pattern names, in natural order.
pub fn list_images(path: &Path) -> Result<Vec<PathBuf>, IoError> {
    let (dir, pattern) = if path.is_dir() {
        (path.to_path_buf(), None)
    } else if is_pattern(path) {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let pat = path.file_name().map(|n| n.to_string_lossy().into_owned());
        (dir, pat)
    } else {
        return Ok(vec![path.to_path_buf()]);
    };
    if dir.to_string_lossy().contains(['*', '?']) {
        return Err(format_error(
            path,
            "wildcards are allowed in the file name only, not in folder names",
        ));
    }
    let entries = std::fs::read_dir(&dir).map_err(|e| IoError::os(&dir, e))?;
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| IoError::os(&dir, e))?;
        let p = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        let wanted = match &pattern {
            Some(pat) => wildcard_match(pat, &name),
            None => is_image(&p),
        };
        if wanted && p.is_file() {
            files.push((name, p));
        }
    }
    files.sort_by(|a, b| natural_cmp(&a.0, &b.0));
    Ok(files.into_iter().map(|f| f.1).collect())
}

/// Decodes one image file (PNG, or the first page of a TIFF) into `frame`; returns its bit depth.
pub fn read_image(path: &Path, frame: &mut Frame) -> Result<u32, IoError> {
    match crate::table::extension(path).as_deref() {
        Some("tif" | "tiff") => {
            let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
            let mut d = ::tiff::decoder::Decoder::new(std::io::BufReader::new(file))
                .map_err(|e| super::tiff::tiff_error(path, e))?;
            let colour = d
                .colortype()
                .map_err(|e| super::tiff::tiff_error(path, e))?;
            let bits = super::tiff::grey_bits(path, 0, colour)?;
            super::tiff::decode_page(path, &mut d, frame)?;
            Ok(bits)
        }
        Some("png") => {
            let reader = image::ImageReader::open(path)
                .map_err(|e| IoError::os(path, e))?
                .with_guessed_format()
                .map_err(|e| IoError::os(path, e))?;
            let img = reader
                .decode()
                .map_err(|e| format_error(path, format!("not a readable PNG: {e}")))?;
            let (w, h) = (img.width() as usize, img.height() as usize);
            match img {
                image::DynamicImage::ImageLuma8(b) => {
                    frame.reset_u8(w, h).copy_from_slice(b.as_raw());
                    Ok(8)
                }
                image::DynamicImage::ImageLuma16(b) => {
                    frame.reset_u16(w, h).copy_from_slice(b.as_raw());
                    Ok(16)
                }
                other => Err(format_error(
                    path,
                    format!(
                        "unsupported colour image ({:?}): only 8- or 16-bit grey images are read",
                        other.color()
                    ),
                )),
            }
        }
        _ => Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".png, .tif or .tiff",
        }),
    }
}

impl SequenceReader {
    /// Lists the images of a folder or pattern and decodes the first to learn the size and depth.
    pub fn open(path: &Path) -> Result<Self, IoError> {
        let files = list_images(path)?;
        let Some(first) = files.first() else {
            return Err(format_error(
                path,
                "no images (.png, .tif, .tiff) found for this folder or pattern",
            ));
        };
        let mut frame = Frame::default();
        let bits = read_image(first, &mut frame)?;
        let meta = VideoMetadata::new(
            VideoFormat::ImageSequence,
            frame.width(),
            frame.height(),
            files.len(),
            bits,
        );
        Ok(SequenceReader {
            meta,
            path: path.to_path_buf(),
            files,
            next: 0,
        })
    }

    /// The image files, in frame order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }
}

impl FrameSource for SequenceReader {
    fn metadata(&self) -> &VideoMetadata {
        &self.meta
    }

    fn path(&self) -> &Path {
        &self.path
    }

    fn seek(&mut self, index: usize) -> Result<(), IoError> {
        self.next = index;
        Ok(())
    }

    fn read_frame(&mut self, frame: &mut Frame) -> Result<bool, IoError> {
        let Some(file) = self.files.get(self.next) else {
            return Ok(false);
        };
        let bits = read_image(file, frame)?;
        let m = &self.meta;
        if (frame.width(), frame.height(), bits) != (m.width, m.height, m.bit_depth) {
            return Err(format_error(
                file,
                format!(
                    "is {}×{} at {bits} bits, but the first image is {}×{} at {} bits",
                    frame.width(),
                    frame.height(),
                    m.width,
                    m.height,
                    m.bit_depth
                ),
            ));
        }
        self.next += 1;
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn natural_order_and_wildcards() {
        let mut v = vec![
            "frame10.png",
            "frame2.png",
            "frame1.png",
            "frame02.png",
            "a.png",
        ];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(
            v,
            [
                "a.png",
                "frame1.png",
                "frame2.png",
                "frame02.png",
                "frame10.png"
            ]
        );
        assert!(wildcard_match("frame*.png", "frame12.png"));
        assert!(wildcard_match("f?ame*", "frame"));
        assert!(!wildcard_match("frame*.png", "frame12.tif"));
        assert!(wildcard_match("*a*b", "xxaybzb"));
        assert!(!wildcard_match("a", "ab"));
    }
}
