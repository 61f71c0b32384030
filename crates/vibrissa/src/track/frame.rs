//! One grey-level image of a recording, as the camera stored it (§2.1.2: 8-bit frames of the
//! Photron APX-RS; other cameras store 12 or 16 bits). 8-bit frames are held as bytes, so that a
//! 1024×1024 frame is 1 MB and tracking reads half the memory it would in 16-bit samples.

use crate::error::{Error, Result};

/// A stored sample type: `u8` for 8-bit frames, `u16` for 12- and 16-bit ones. Tracking code is
/// written once over this trait; a sample is always read as its value widened to `u16`, so both
/// storages give the same numbers.
pub trait Sample: Copy + Send + Sync + 'static {
    /// The sample's value.
    fn value(self) -> u16;
}

impl Sample for u8 {
    #[inline(always)]
    fn value(self) -> u16 {
        self as u16
    }
}

impl Sample for u16 {
    #[inline(always)]
    fn value(self) -> u16 {
        self
    }
}

/// The pixels of a [`Frame`], row by row, in the frame's storage.
#[derive(Debug, Clone, Copy)]
pub enum Pixels<'a> {
    /// 8-bit samples.
    U8(&'a [u8]),
    /// 12- or 16-bit samples.
    U16(&'a [u16]),
}

impl<'a> Pixels<'a> {
    /// Number of pixels.
    pub fn len(&self) -> usize {
        match self {
            Pixels::U8(p) => p.len(),
            Pixels::U16(p) => p.len(),
        }
    }
    /// True for a frame without pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Pixel `i` (row by row) as a `u16`; panics if `i ≥ len()`.
    pub fn at(&self, i: usize) -> u16 {
        match self {
            Pixels::U8(p) => p[i] as u16,
            Pixels::U16(p) => p[i],
        }
    }
    /// The values, row by row, as `u16`.
    pub fn iter(&self) -> Values<'a> {
        match *self {
            Pixels::U8(p) => Values::U8(p.iter()),
            Pixels::U16(p) => Values::U16(p.iter()),
        }
    }
}

/// The values of [`Pixels`] as `u16`, from [`Pixels::iter`].
#[derive(Debug, Clone)]
pub enum Values<'a> {
    /// Over 8-bit samples.
    U8(std::slice::Iter<'a, u8>),
    /// Over 16-bit samples.
    U16(std::slice::Iter<'a, u16>),
}

impl Iterator for Values<'_> {
    type Item = u16;
    fn next(&mut self) -> Option<u16> {
        match self {
            Values::U8(i) => i.next().map(|&v| v as u16),
            Values::U16(i) => i.next().copied(),
        }
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        match self {
            Values::U8(i) => i.size_hint(),
            Values::U16(i) => i.size_hint(),
        }
    }
}

impl ExactSizeIterator for Values<'_> {}

/// Bytes held elsewhere and shared by the frames that view them (a memory-mapped recording of
/// 8-bit frames, say): [`Frame::from_shared_u8`]. The frames only read them.
pub type SharedBytes = std::sync::Arc<dyn AsRef<[u8]> + Send + Sync>;

/// The storage of a frame's pixels.
#[derive(Clone)]
enum Buffer {
    U8(Vec<u8>),
    U16(Vec<u16>),
    /// 8-bit pixels at `start..start + width·height` of shared bytes.
    Shared {
        bytes: SharedBytes,
        start: usize,
    },
}

impl std::fmt::Debug for Buffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Buffer::U8(p) => f.debug_tuple("U8").field(p).finish(),
            Buffer::U16(p) => f.debug_tuple("U16").field(p).finish(),
            Buffer::Shared { bytes, start } => f
                .debug_struct("Shared")
                .field("bytes", &(**bytes).as_ref().len())
                .field("start", start)
                .finish(),
        }
    }
}

/// A `width × height` grey-level image, row by row: pixel (x, y) is column x (the image x axis) of
/// row y (the image y axis, pointing down), with pixel centres at integer coordinates. Values are the
/// stored samples (8, 12 or 16 significant bits), held as `u8` for 8-bit recordings and as `u16`
/// otherwise ([`Frame::pixels`]); [`Frame::get`] reads either as `u16`. Two frames are equal when
/// they have the same size and the same values, whatever their storage.
#[derive(Debug, Clone)]
pub struct Frame {
    width: usize,
    height: usize,
    pixels: Buffer,
}

impl Default for Frame {
    fn default() -> Self {
        Frame::new(0, 0)
    }
}

impl PartialEq for Frame {
    fn eq(&self, other: &Self) -> bool {
        if (self.width, self.height) != (other.width, other.height) {
            return false;
        }
        match (self.pixels(), other.pixels()) {
            (Pixels::U8(a), Pixels::U8(b)) => a == b,
            (Pixels::U16(a), Pixels::U16(b)) => a == b,
            (a, b) => a.iter().eq(b.iter()),
        }
    }
}

impl Eq for Frame {}

fn check_len(width: usize, height: usize, len: usize) -> Result<()> {
    if width.checked_mul(height) != Some(len) {
        return Err(Error::invalid(
            "pixels",
            format!("{len} values"),
            format!("width · height = {width} · {height} values"),
        ));
    }
    Ok(())
}

impl Frame {
    /// A black frame of `width × height` 16-bit pixels.
    pub fn new(width: usize, height: usize) -> Self {
        Frame {
            width,
            height,
            pixels: Buffer::U16(vec![0; width * height]),
        }
    }

    /// A frame from its 16-bit pixels, row by row; `pixels.len()` must be `width · height`.
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<u16>) -> Result<Self> {
        check_len(width, height, pixels.len())?;
        Ok(Frame {
            width,
            height,
            pixels: Buffer::U16(pixels),
        })
    }

    /// A frame from its 8-bit pixels, row by row; `pixels.len()` must be `width · height`.
    pub fn from_pixels_u8(width: usize, height: usize, pixels: Vec<u8>) -> Result<Self> {
        check_len(width, height, pixels.len())?;
        Ok(Frame {
            width,
            height,
            pixels: Buffer::U8(pixels),
        })
    }

    /// An 8-bit frame that views `bytes[start..start + width·height]` without copying them (frames
    /// of a memory-mapped recording); it reads as [`Frame::from_pixels_u8`] of those bytes would.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `pixels` when the bytes end before the frame does.
    pub fn from_shared_u8(
        width: usize,
        height: usize,
        bytes: SharedBytes,
        start: usize,
    ) -> Result<Self> {
        let len = (*bytes).as_ref().len();
        let fits = width
            .checked_mul(height)
            .and_then(|n| start.checked_add(n))
            .is_some_and(|end| end <= len);
        if !fits {
            return Err(Error::invalid(
                "pixels",
                format!("{width}×{height} bytes from byte {start}"),
                format!("within the {len} bytes shared"),
            ));
        }
        Ok(Frame {
            width,
            height,
            pixels: Buffer::Shared { bytes, start },
        })
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// All pixels, row by row, in the frame's storage.
    pub fn pixels(&self) -> Pixels<'_> {
        match &self.pixels {
            Buffer::U8(p) => Pixels::U8(p),
            Buffer::U16(p) => Pixels::U16(p),
            Buffer::Shared { bytes, start } => {
                Pixels::U8(&(**bytes).as_ref()[*start..*start + self.width * self.height])
            }
        }
    }
    /// The pixel at column `x`, row `y` (panics outside the frame).
    pub fn get(&self, x: usize, y: usize) -> u16 {
        assert!(x < self.width && y < self.height, "pixel outside the frame");
        self.pixels().at(y * self.width + x)
    }
    /// Makes the frame an 8-bit `width × height` frame, reusing its buffer when it already holds
    /// 8-bit pixels of its own (a frame of [`Frame::from_shared_u8`] gets a buffer), and returns its pixels for writing (their values are then unspecified).
    pub fn reset_u8(&mut self, width: usize, height: usize) -> &mut [u8] {
        self.width = width;
        self.height = height;
        if !matches!(self.pixels, Buffer::U8(_)) {
            self.pixels = Buffer::U8(Vec::new());
        }
        match &mut self.pixels {
            Buffer::U8(p) => {
                p.resize(width * height, 0);
                p
            }
            Buffer::U16(_) | Buffer::Shared { .. } => unreachable!("made 8-bit above"),
        }
    }
    /// Makes the frame a 16-bit `width × height` frame, reusing its buffer when it already holds
    /// 16-bit pixels, and returns its pixels for writing (their values are then unspecified).
    pub fn reset_u16(&mut self, width: usize, height: usize) -> &mut [u16] {
        self.width = width;
        self.height = height;
        if !matches!(self.pixels, Buffer::U16(_)) {
            self.pixels = Buffer::U16(Vec::new());
        }
        match &mut self.pixels {
            Buffer::U16(p) => {
                p.resize(width * height, 0);
                p
            }
            Buffer::U8(_) | Buffer::Shared { .. } => unreachable!("made 16-bit above"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storages_read_alike_and_compare_by_value() {
        let a = Frame::from_pixels_u8(3, 2, vec![0, 1, 2, 253, 254, 255]).unwrap();
        let b = Frame::from_pixels(3, 2, vec![0, 1, 2, 253, 254, 255]).unwrap();
        assert!(matches!(a.pixels(), Pixels::U8(_)));
        assert!(matches!(b.pixels(), Pixels::U16(_)));
        assert_eq!(a, b);
        assert_eq!(a.get(2, 1), 255);
        assert_eq!(
            a.pixels().iter().collect::<Vec<_>>(),
            [0, 1, 2, 253, 254, 255]
        );
        let c = Frame::from_pixels(3, 2, vec![0, 1, 2, 253, 254, 256]).unwrap();
        assert_ne!(a, c);
        assert_ne!(
            a,
            Frame::from_pixels_u8(2, 3, vec![0, 1, 2, 253, 254, 255]).unwrap()
        );
        assert!(Frame::from_pixels_u8(3, 2, vec![0; 5]).is_err());
    }

    #[test]
    fn shared_bytes_read_as_the_frame_they_hold() {
        // Two 3×2 frames after a 1-byte header, viewed in place.
        let bytes: Vec<u8> = vec![99, 0, 1, 2, 253, 254, 255, 9, 8, 7, 6, 5, 4];
        let shared: SharedBytes = std::sync::Arc::new(bytes.clone());
        let a = Frame::from_shared_u8(3, 2, shared.clone(), 1).unwrap();
        let b = Frame::from_shared_u8(3, 2, shared.clone(), 7).unwrap();
        assert!(matches!(a.pixels(), Pixels::U8(_)));
        assert_eq!(
            a,
            Frame::from_pixels_u8(3, 2, bytes[1..7].to_vec()).unwrap()
        );
        assert_eq!(
            a,
            Frame::from_pixels(3, 2, vec![0, 1, 2, 253, 254, 255]).unwrap()
        );
        assert_eq!((b.get(0, 0), b.get(2, 1)), (9, 4));
        assert_ne!(a, b);
        // The last byte is the frame's end; one more is refused, as is an overflowing size.
        assert!(Frame::from_shared_u8(3, 2, shared.clone(), 8).is_err());
        assert!(Frame::from_shared_u8(usize::MAX, 2, shared.clone(), 0).is_err());
        // Resetting a shared frame gives it a buffer of its own; the shared bytes are untouched.
        let mut c = a.clone();
        c.reset_u8(2, 1).copy_from_slice(&[5, 6]);
        assert_eq!((c.width(), c.get(1, 0)), (2, 6));
        assert_eq!(a.get(0, 1), 253);
    }

    #[test]
    fn reset_switches_storage_and_size() {
        let mut f = Frame::new(2, 2);
        f.reset_u8(3, 1).copy_from_slice(&[7, 8, 9]);
        assert!(matches!(f.pixels(), Pixels::U8(_)));
        assert_eq!((f.width(), f.height(), f.get(2, 0)), (3, 1, 9));
        f.reset_u16(1, 2).copy_from_slice(&[1000, 2000]);
        assert!(matches!(f.pixels(), Pixels::U16(_)));
        assert_eq!((f.width(), f.height(), f.get(0, 1)), (1, 2, 2000));
    }
}
