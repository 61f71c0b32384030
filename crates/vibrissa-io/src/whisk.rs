//! Janelia whisk's output files (Clack et al. 2012, PLoS Comput. Biol. 8:e1002591): the traced
//! segments of a `.whiskers` file and their measurements in a `.measurements` file, read so that
//! vibrissa measures curvature, torque and contacts on the curves whisk traced.
//!
//! Formats read (little-endian, as whisk writes them on the usual machines):
//! - `.whiskers`, `bwhiskbin1`: the 11-byte magic `bwhiskbin1\0` and one pad byte; per segment
//!   `int32 id, int32 frame, int32 n`, then `float32 x[n], y[n], thick[n], score[n]`; a final
//!   `int32` count of the segments. Pixel centres at integer coordinates, x = column, y = row.
//! - `.measurements`, `measv3`: the magic `measv3\0` and one pad byte, `int32 rows, int32 columns`;
//!   per row ten `int32` (row, frame, segment id, state, face x, face y, the data columns of the
//!   follicle's x and y, valid velocity, n = columns), one `char` (the face axis), `float64
//!   data[columns]`, `float64 velocity[columns]`. The data are whisk's length (px), score, angle
//!   (degrees), curvature (1/px), follicle x, y and tip x, y; `state` is the whisker's identity after
//!   whisk's `classify` (−1: not a whisker), 0 or −1 before it.
//!
//! Any other version (text `.whiskers`, `whiskbin1`, older measurement versions) is refused with an
//! error naming the file and the magic found. Every count is checked against the bytes left in the
//! file before anything is allocated: a truncated or corrupt file is an error naming the record,
//! never a panic or a huge allocation. (One truncation the format cannot reveal: a `.whiskers` file
//! cut 4 bytes into a segment's header whose id happens to equal the number of segments before it
//! reads as complete, those 4 bytes standing for the final count.)

use crate::error::IoError;
use std::io::{BufReader, Read};
use std::path::Path;

/// The magic of the `.whiskers` files read here (then one pad byte).
pub const WHISKERS_MAGIC: &[u8] = b"bwhiskbin1\0";
/// The magic of the `.measurements` files read here (then one pad byte).
pub const MEASUREMENTS_MAGIC: &[u8] = b"measv3\0";

/// One traced segment of a `.whiskers` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// whisk's id of the segment in its frame (the measurements' `segment_id`).
    pub id: i32,
    /// The frame (0 = the first frame whisk traced).
    pub frame: i32,
    /// Columns of the points (pixels), in whisk's order (not necessarily from the follicle).
    pub x: Vec<f32>,
    /// Rows of the points (pixels).
    pub y: Vec<f32>,
    /// whisk's thickness estimate at each point (pixels).
    pub thick: Vec<f32>,
    /// whisk's line-detector score at each point.
    pub score: Vec<f32>,
}

impl Segment {
    /// The points as f64 (x, y).
    pub fn points(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.x.iter().map(|&v| f64::from(v)).collect(),
            self.y.iter().map(|&v| f64::from(v)).collect(),
        )
    }
}

/// One row of a `.measurements` file: whisk's measurement of one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// The row number whisk wrote.
    pub row: i32,
    /// The frame of the segment.
    pub frame: i32,
    /// The segment's id in its frame ([`Segment::id`]).
    pub segment_id: i32,
    /// The identity after whisk's `classify` (≥ 0 a whisker, −1 not one); 0 or −1 before it.
    pub state: i32,
    /// The face position given to `measure` (pixels).
    pub face: [i32; 2],
    /// The data columns of the follicle's x and y.
    pub follicle_columns: [usize; 2],
    /// Whether `velocity` was computed.
    pub valid_velocity: bool,
    /// The face axis (`x` or `y`).
    pub face_axis: char,
    /// length (px), score, angle (deg), curvature (1/px), follicle x, y, tip x, y, then any others.
    pub data: Vec<f64>,
    /// The frame-to-frame change of each datum (when `valid_velocity`).
    pub velocity: Vec<f64>,
}

impl Measurement {
    /// whisk's length of the segment (pixels).
    pub fn length_px(&self) -> f64 {
        self.data[0]
    }
    /// whisk's score of the segment.
    pub fn score(&self) -> f64 {
        self.data[1]
    }
    /// whisk's angle at the follicle (degrees, whisk's convention).
    pub fn angle_deg(&self) -> f64 {
        self.data[2]
    }
    /// whisk's curvature (1/px, whisk's convention).
    pub fn curvature(&self) -> f64 {
        self.data[3]
    }
    /// The follicle end (pixels).
    pub fn follicle(&self) -> [f64; 2] {
        [
            self.data[self.follicle_columns[0]],
            self.data[self.follicle_columns[1]],
        ]
    }
    /// The tip end (pixels): the two columns after the follicle's y (whisk's layout).
    pub fn tip(&self) -> [f64; 2] {
        [self.data[6], self.data[7]]
    }
}

/// The first bytes of a file as text for an error message: up to the first NUL or line end, at
/// most 16 bytes, anything unprintable escaped.
fn magic_found(head: &[u8]) -> String {
    let end = head
        .iter()
        .position(|&b| b == 0 || b == b'\n' || b == b'\r')
        .unwrap_or(head.len())
        .min(16);
    if end == 0 {
        return "nothing readable".into();
    }
    let text: String = head[..end]
        .iter()
        .flat_map(|&b| std::ascii::escape_default(b))
        .map(char::from)
        .collect();
    format!("'{text}'")
}

/// A little-endian reader that knows how many bytes are left and names the file in its errors.
struct Cursor<'p> {
    inner: BufReader<std::fs::File>,
    left: u64,
    offset: u64,
    path: &'p Path,
}

impl<'p> Cursor<'p> {
    fn open(path: &'p Path) -> Result<Self, IoError> {
        let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
        let left = file.metadata().map_err(|e| IoError::os(path, e))?.len();
        Ok(Cursor {
            inner: BufReader::new(file),
            left,
            offset: 0,
            path,
        })
    }

    fn format(&self, detail: String) -> IoError {
        IoError::Format {
            path: self.path.to_path_buf(),
            detail,
        }
    }

    /// Reads exactly `buf.len()` bytes (`what` names them in the error).
    fn bytes(&mut self, buf: &mut [u8], what: &dyn Fn() -> String) -> Result<(), IoError> {
        if (buf.len() as u64) > self.left {
            return Err(self.format(format!(
                "truncated: the file ends inside {} (byte {}, {} bytes needed, {} left)",
                what(),
                self.offset,
                buf.len(),
                self.left
            )));
        }
        self.inner.read_exact(buf).map_err(|e| {
            if e.kind() == std::io::ErrorKind::UnexpectedEof {
                self.format(format!(
                    "truncated while reading: the file ends inside {} (byte {})",
                    what(),
                    self.offset
                ))
            } else {
                IoError::os(self.path, e)
            }
        })?;
        self.left -= buf.len() as u64;
        self.offset += buf.len() as u64;
        Ok(())
    }

    fn i32s<const N: usize>(&mut self, what: &dyn Fn() -> String) -> Result<[i32; N], IoError> {
        let mut buf = vec![0u8; 4 * N];
        self.bytes(&mut buf, what)?;
        let mut out = [0i32; N];
        for (o, c) in out.iter_mut().zip(buf.chunks_exact(4)) {
            *o = i32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        }
        Ok(out)
    }

    /// `n` float32 values; `n` must fit in the bytes left (checked before allocating).
    fn f32s(&mut self, n: usize, what: &dyn Fn() -> String) -> Result<Vec<f32>, IoError> {
        let mut buf = vec![0u8; 4 * n];
        self.bytes(&mut buf, what)?;
        Ok(buf
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }

    fn f64s(&mut self, n: usize, what: &dyn Fn() -> String) -> Result<Vec<f64>, IoError> {
        let mut buf = vec![0u8; 8 * n];
        self.bytes(&mut buf, what)?;
        Ok(buf
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect())
    }

    /// Checks the magic (then skips the pad byte); the error names the magic found.
    fn magic(&mut self, magic: &[u8], kind: &str, hint: &str) -> Result<(), IoError> {
        let mut head = vec![0u8; magic.len() + 1];
        let n = (head.len() as u64).min(self.left) as usize;
        self.inner
            .read_exact(&mut head[..n])
            .map_err(|e| IoError::os(self.path, e))?;
        self.left -= n as u64;
        self.offset += n as u64;
        if n < head.len() || &head[..magic.len()] != magic {
            // Up to 16 bytes for the message.
            head.truncate(n);
            let more = 16usize.saturating_sub(n).min(self.left as usize);
            let mut extra = vec![0u8; more];
            if self.inner.read_exact(&mut extra).is_ok() {
                head.extend(extra);
            }
            let n = head.len();
            let want = String::from_utf8_lossy(&magic[..magic.len() - 1]).into_owned();
            return Err(self.format(format!(
                "not a {kind} file of whisk's {want} format (magic found: {}); {hint}",
                magic_found(&head[..n])
            )));
        }
        Ok(())
    }
}

/// Reads every segment of a whisk `.whiskers` file (`bwhiskbin1`), in the file's order.
///
/// # Errors
/// [`IoError::Os`] when the file cannot be read; [`IoError::Format`] for another magic (naming the
/// one found), a truncated file, a count the file cannot hold, a negative frame, a point that is not
/// finite, or a final count that does not match the segments read.
pub fn read_whiskers(path: &Path) -> Result<Vec<Segment>, IoError> {
    let mut c = Cursor::open(path)?;
    c.magic(
        WHISKERS_MAGIC,
        ".whiskers",
        "text whiskers and the older binary versions are not read: save them again as \
         bwhiskbin1 with whisk (its default binary format)",
    )?;
    let mut out = Vec::new();
    loop {
        if c.left == 4 {
            let k = out.len();
            let [count] = c.i32s::<1>(&|| "the final segment count".into())?;
            if usize::try_from(count).ok() != Some(k) {
                return Err(c.format(format!(
                    "the final segment count is {count}, but the file holds {k} segments"
                )));
            }
            return Ok(out);
        }
        if c.left < 12 {
            return Err(c.format(format!(
                "truncated: {} bytes after segment {} are neither a segment nor the final count \
                 (byte {})",
                c.left,
                out.len(),
                c.offset
            )));
        }
        let k = out.len();
        let [id, frame, n] = c.i32s::<3>(&|| format!("the header of segment {k}"))?;
        let room = (c.left.saturating_sub(4)) / 16;
        if n < 0 || n as u64 > room {
            return Err(c.format(format!(
                "segment {k} (frame {frame}, id {id}) claims {n} points, but the file holds at \
                 most {room} more (byte {}): truncated or not a bwhiskbin1 file",
                c.offset - 12
            )));
        }
        if frame < 0 {
            return Err(c.format(format!(
                "segment {k} (id {id}) is in frame {frame}: frames are ≥ 0"
            )));
        }
        let n = n as usize;
        let what = || format!("the points of segment {k} (frame {frame})");
        let x = c.f32s(n, &what)?;
        let y = c.f32s(n, &what)?;
        let thick = c.f32s(n, &what)?;
        let score = c.f32s(n, &what)?;
        if let Some(i) = (0..n).find(|&i| !(x[i].is_finite() && y[i].is_finite())) {
            return Err(c.format(format!(
                "segment {k} (frame {frame}, id {id}): point {i} is ({}, {}), not finite",
                x[i], y[i]
            )));
        }
        out.push(Segment {
            id,
            frame,
            x,
            y,
            thick,
            score,
        });
    }
}

/// The fewest data columns of a measurements row: length, score, angle, curvature, follicle x, y,
/// tip x, y.
pub const MEASUREMENT_COLUMNS: usize = 8;

/// Reads every row of a whisk `.measurements` file (`measv3`), in the file's order.
///
/// # Errors
/// [`IoError::Os`] when the file cannot be read; [`IoError::Format`] for another magic (naming the
/// one found), fewer than [`MEASUREMENT_COLUMNS`] columns, a row count the file cannot hold, a row
/// whose n differs from the columns or whose follicle columns are outside them, a truncated file or
/// bytes after the last row.
pub fn read_measurements(path: &Path) -> Result<Vec<Measurement>, IoError> {
    let mut c = Cursor::open(path)?;
    c.magic(
        MEASUREMENTS_MAGIC,
        ".measurements",
        "older measurement versions are not read: measure the .whiskers file again with a \
         current whisk (measure writes measv3)",
    )?;
    let [rows, columns] = c.i32s::<2>(&|| "the header (rows, columns)".into())?;
    if columns < MEASUREMENT_COLUMNS as i32 {
        return Err(c.format(format!(
            "rows of {columns} data columns, expected at least {MEASUREMENT_COLUMNS} (length, \
             score, angle, curvature, follicle x, y, tip x, y)"
        )));
    }
    let cols = columns as usize;
    let row_bytes = 41 + 16 * cols as u64;
    let room = c.left / row_bytes;
    if rows < 0 || rows as u64 > room {
        return Err(c.format(format!(
            "the header claims {rows} rows of {row_bytes} bytes, but the file holds at most \
             {room}: truncated or not a measv3 file"
        )));
    }
    let mut out = Vec::with_capacity(rows as usize);
    for r in 0..rows as usize {
        let what = || format!("row {r}");
        let h = c.i32s::<10>(&what)?;
        let mut axis = [0u8; 1];
        c.bytes(&mut axis, &what)?;
        let data = c.f64s(cols, &what)?;
        let velocity = c.f64s(cols, &what)?;
        let [row, frame, segment_id, state, fx, fy, cx, cy, valid, n] = h;
        if n != columns {
            return Err(c.format(format!(
                "row {r} (frame {frame}, segment {segment_id}) holds n = {n}, but the header \
                 says {columns} columns"
            )));
        }
        let col = |v: i32| usize::try_from(v).ok().filter(|&v| v < cols);
        let (Some(cx), Some(cy)) = (col(cx), col(cy)) else {
            return Err(c.format(format!(
                "row {r} (frame {frame}, segment {segment_id}): follicle columns {cx}, {cy} are \
                 not among the {columns} data columns"
            )));
        };
        out.push(Measurement {
            row,
            frame,
            segment_id,
            state,
            face: [fx, fy],
            follicle_columns: [cx, cy],
            valid_velocity: valid != 0,
            face_axis: char::from(axis[0]),
            data,
            velocity,
        });
    }
    if c.left > 0 {
        return Err(c.format(format!(
            "{} bytes after the last of the {rows} rows the header announces",
            c.left
        )));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment_bytes(id: i32, frame: i32, pts: &[(f32, f32)]) -> Vec<u8> {
        let mut b = Vec::new();
        for v in [id, frame, pts.len() as i32] {
            b.extend(v.to_le_bytes());
        }
        type Field = fn(&(f32, f32)) -> f32;
        let fields: [Field; 4] = [|p| p.0, |p| p.1, |_| 2.0, |_| 100.0];
        for f in fields {
            for p in pts {
                b.extend(f(p).to_le_bytes());
            }
        }
        b
    }

    fn whiskers_file(segments: &[Vec<u8>], count: i32) -> Vec<u8> {
        let mut b = WHISKERS_MAGIC.to_vec();
        b.push(0);
        for s in segments {
            b.extend(s);
        }
        b.extend(count.to_le_bytes());
        b
    }

    #[test]
    fn written_segments_read_back_and_damage_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.whiskers");
        // Ids other than 0 and 1: a file cut 4 bytes into segment k's header, k = its id, ends in
        // what reads as a valid final count, which the format cannot tell apart (module doc).
        let s0 = segment_bytes(3, 3, &[(1.0, 2.0), (2.0, 2.5)]);
        let s1 = segment_bytes(7, 3, &[(7.5, 1.0)]);
        let good = whiskers_file(&[s0.clone(), s1.clone()], 2);
        std::fs::write(&p, &good).unwrap();
        let segs = read_whiskers(&p).unwrap();
        assert_eq!(segs.len(), 2);
        assert_eq!((segs[0].id, segs[0].frame), (3, 3));
        assert_eq!(segs[0].y, vec![2.0, 2.5]);
        assert_eq!(segs[1].x, vec![7.5]);
        assert_eq!(segs[1].score, vec![100.0]);
        let err = |bytes: &[u8]| {
            std::fs::write(&p, bytes).unwrap();
            read_whiskers(&p).unwrap_err().to_string()
        };
        // Cut anywhere: an error, never a panic.
        for cut in 0..good.len() {
            let e = err(&good[..cut]);
            assert!(e.contains("a.whiskers"), "{e}");
        }
        // A huge count: refused before any allocation.
        let mut huge = good.clone();
        huge[20..24].copy_from_slice(&i32::MAX.to_le_bytes());
        assert!(err(&huge).contains("claims 2147483647 points"));
        assert!(err(&whiskers_file(&[s0, s1], 5)).contains("final segment count is 5"));
        let e = err(b"1\n0 0 3 1 2 3\n");
        assert!(e.contains("magic found: '1'"), "{e}");
        let e = err(b"whiskbin1\0\0\0\0\0\0\0");
        assert!(e.contains("'whiskbin1'"), "{e}");
    }

    #[test]
    fn measurement_rows_read_back_and_damage_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.measurements");
        let mut b = MEASUREMENTS_MAGIC.to_vec();
        b.push(0);
        b.extend(1i32.to_le_bytes());
        b.extend(8i32.to_le_bytes());
        for v in [0, 4, 2, 1, -150, 113, 4, 5, 0, 8] {
            b.extend(i32::to_le_bytes(v));
        }
        b.push(b'y');
        for v in [90.5, 300.0, 12.0, -0.003, 10.0, 20.0, 50.0, 60.0] {
            b.extend(f64::to_le_bytes(v));
        }
        for _ in 0..8 {
            b.extend(0f64.to_le_bytes());
        }
        std::fs::write(&p, &b).unwrap();
        let rows = read_measurements(&p).unwrap();
        assert_eq!(rows.len(), 1);
        let m = &rows[0];
        assert_eq!(
            (m.frame, m.segment_id, m.state, m.face_axis),
            (4, 2, 1, 'y')
        );
        assert_eq!(m.face, [-150, 113]);
        assert_eq!((m.length_px(), m.curvature()), (90.5, -0.003));
        assert_eq!((m.follicle(), m.tip()), ([10.0, 20.0], [50.0, 60.0]));
        for cut in 0..b.len() {
            std::fs::write(&p, &b[..cut]).unwrap();
            assert!(read_measurements(&p).is_err());
        }
        let mut huge = b.clone();
        huge[8..12].copy_from_slice(&1_000_000_000i32.to_le_bytes());
        std::fs::write(&p, &huge).unwrap();
        let e = read_measurements(&p).unwrap_err().to_string();
        assert!(e.contains("claims 1000000000 rows"), "{e}");
        let mut old = b.clone();
        old[..7].copy_from_slice(b"measv2\0");
        std::fs::write(&p, &old).unwrap();
        let e = read_measurements(&p).unwrap_err().to_string();
        assert!(e.contains("magic found: 'measv2'"), "{e}");
        let mut extra = b.clone();
        extra.push(1);
        std::fs::write(&p, &extra).unwrap();
        assert!(read_measurements(&p).is_err());
    }
}

/// Whiskers of a `.whiskers` file, measured frame by frame ([`measure_whiskers`]).
#[derive(Debug, Clone, Default)]
pub struct MeasuredWhiskers {
    /// Every frame number from the file's first to its last.
    pub frames: Vec<u64>,
    /// One row per frame: one measurement per identity (lost where none was assigned).
    pub rows: Vec<Vec<vibrissa::trace::Traced>>,
    /// Per identity, the distance (px) from its base to the assigned segment's end, frame by frame
    /// where one was assigned.
    pub distances_px: Vec<Vec<f64>>,
}

/// True when whisk's classify has labelled the rows (measure alone leaves every state 0).
pub fn has_labels(measurements: &[Measurement]) -> bool {
    measurements.iter().any(|m| m.state != 0)
}

/// whisk's label and follicle of each segment, from its measurements (None without them).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SegmentLabels {
    /// The row's `state` (whisk's identity after classify; 0 before), per segment.
    pub label: Vec<Option<i64>>,
    /// The follicle point of the row, per segment.
    pub follicle: Vec<Option<[f64; 2]>>,
}

/// Joins the rows of a `.measurements` file to the segments of the `.whiskers` file at `path` by
/// (frame, segment id).
///
/// # Errors
/// [`IoError::Format`] when a row names a segment the file does not hold: not the measurements of
/// these whiskers.
pub fn join_measurements(
    path: &Path,
    segments: &[Segment],
    measurements: Option<(&Path, &[Measurement])>,
) -> Result<SegmentLabels, IoError> {
    use std::collections::HashMap;
    let key: HashMap<(i32, i32), usize> = segments
        .iter()
        .enumerate()
        .map(|(i, s)| ((s.frame, s.id), i))
        .collect();
    let mut label: Vec<Option<i64>> = vec![None; segments.len()];
    let mut follicle: Vec<Option<[f64; 2]>> = vec![None; segments.len()];
    if let Some((mpath, rows)) = measurements {
        for m in rows {
            let Some(&i) = key.get(&(m.frame, m.segment_id)) else {
                return Err(IoError::Format {
                    path: mpath.to_path_buf(),
                    detail: format!(
                        "row {} measures segment {} of frame {}, which {} does not hold: not the \
                         measurements of these whiskers",
                        m.row,
                        m.segment_id,
                        m.frame,
                        path.display()
                    ),
                });
            };
            label[i] = Some(i64::from(m.state));
            follicle[i] = Some(m.follicle());
        }
    }
    Ok(SegmentLabels { label, follicle })
}

/// Names and measures the whiskers of `segments` (read from `path`) in every frame: per frame, the
/// segments are the candidates of [`vibrissa::trace::assign`] for `identities` (with their labels
/// and follicles, [`join_measurements`]), and each assigned segment, oriented from its base end, is
/// measured by [`vibrissa::trace::measure_polyline`].
///
/// # Errors
/// [`IoError::Format`] naming the frame and segment of a curve that cannot be measured.
pub fn measure_whiskers(
    path: &Path,
    segments: &[Segment],
    labels: &SegmentLabels,
    identities: &[vibrissa::trace::Identity],
    options: &vibrissa::trace::MeasureOptions,
) -> Result<MeasuredWhiskers, IoError> {
    use std::collections::BTreeMap;
    use vibrissa::trace::{Candidate, Traced, assign, measure_polyline};
    let (label, follicle) = (&labels.label, &labels.follicle);
    let mut by_frame: BTreeMap<i32, Vec<usize>> = BTreeMap::new();
    for (i, s) in segments.iter().enumerate() {
        by_frame.entry(s.frame).or_default().push(i);
    }
    let first = *by_frame.keys().next().unwrap_or(&0);
    let last = *by_frame.keys().next_back().unwrap_or(&0);
    let points: Vec<(Vec<f64>, Vec<f64>)> = segments.iter().map(|s| s.points()).collect();
    let nw = identities.len();
    let mut out = MeasuredWhiskers {
        distances_px: vec![Vec::new(); nw],
        ..MeasuredWhiskers::default()
    };
    if segments.is_empty() {
        return Ok(out);
    }
    for f in first..=last {
        let members = by_frame.get(&f).map(Vec::as_slice).unwrap_or_default();
        let candidates: Vec<Candidate<'_>> = members
            .iter()
            .map(|&i| Candidate {
                x: &points[i].0,
                y: &points[i].1,
                label: label[i],
                follicle: follicle[i],
            })
            .collect();
        let mut row = Vec::with_capacity(nw);
        for (k, m) in assign(&candidates, identities).iter().enumerate() {
            let Some(m) = m else {
                row.push(Traced::lost());
                continue;
            };
            let (x, y) = m.points(&candidates[m.candidate]);
            let t = measure_polyline(&x, &y, options).map_err(|e| IoError::Format {
                path: path.to_path_buf(),
                detail: format!(
                    "frame {f}, segment {}: {e}",
                    segments[members[m.candidate]].id
                ),
            })?;
            out.distances_px[k].push(m.distance_px);
            row.push(t);
        }
        out.rows.push(row);
        out.frames.push(f as u64);
    }
    Ok(out)
}
