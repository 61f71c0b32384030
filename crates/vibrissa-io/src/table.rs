//! Tables of named columns (names carry units: `time_s`, `torque_Nm`) written as CSV, NPY or NPZ.
//!
//! - `.csv`: a header line with the column names, then one row per sample, numbers in Rust's shortest
//!   round-trip form (NaN is written as `NaN`).
//! - `.npy`: one 2-D float64 array, rows × columns, columns in the order of the CSV header.
//! - `.npz`: one 1-D float64 array per column, named after it.

use crate::atomic::write_atomic;
use crate::error::IoError;
use std::path::Path;

/// Columns of equal length, each with a name that carries its unit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// (name, values) in output order.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Table {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a column (builder style).
    pub fn with(mut self, name: &str, values: Vec<f64>) -> Self {
        self.columns.push((name.to_string(), values));
        self
    }

    /// Number of rows (the length of the first column).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.1.len())
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.0 == name)
            .map(|c| c.1.as_slice())
    }
}

/// Writes `table` to `path`, in the format its extension names (`.csv`, `.npy`, `.npz`), atomically.
pub fn write_table(path: &Path, table: &Table) -> Result<(), IoError> {
    let n = table.rows();
    if let Some((name, c)) = table.columns.iter().find(|c| c.1.len() != n) {
        return Err(IoError::Format {
            path: path.to_path_buf(),
            detail: format!("column {name} has {} rows, expected {n}", c.len()),
        });
    }
    match extension(path).as_deref() {
        Some("csv") => write_atomic(path, |w| {
            let names: Vec<&str> = table.columns.iter().map(|c| c.0.as_str()).collect();
            writeln!(w, "{}", names.join(","))?;
            let mut line = String::new();
            for i in 0..n {
                line.clear();
                for (j, (_, c)) in table.columns.iter().enumerate() {
                    if j > 0 {
                        line.push(',');
                    }
                    line.push_str(&format_number(c[i]));
                }
                writeln!(w, "{line}")?;
            }
            Ok(())
        }),
        Some("npy") => {
            let m = table.columns.len();
            let mut flat = Vec::with_capacity(n * m);
            for i in 0..n {
                flat.extend(table.columns.iter().map(|c| c.1[i]));
            }
            let arr = ndarray::Array2::from_shape_vec((n, m), flat).expect("shape matches");
            write_atomic(path, |w| {
                ndarray_npy::WriteNpyExt::write_npy(&arr, w).map_err(std::io::Error::other)
            })
        }
        Some("npz") => write_atomic(path, |w| {
            let mut buf = std::io::Cursor::new(Vec::new());
            {
                let mut npz = ndarray_npy::NpzWriter::new(&mut buf);
                for (name, c) in &table.columns {
                    let arr = ndarray::Array1::from(c.clone());
                    npz.add_array(name.as_str(), &arr)
                        .map_err(std::io::Error::other)?;
                }
                npz.finish().map_err(std::io::Error::other)?;
            }
            w.write_all(buf.get_ref())
        }),
        _ => Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".csv, .npy or .npz",
        }),
    }
}

/// One named float64 array of any shape (C order) for [`write_npz`].
#[derive(Debug, Clone, PartialEq)]
pub struct NamedArray {
    /// The array's name in the archive (carries the unit: `U_m`, `time_s`).
    pub name: String,
    /// Its shape; the product of the dimensions is `data.len()`.
    pub shape: Vec<usize>,
    /// The values, last index fastest.
    pub data: Vec<f64>,
}

/// Writes `arrays` as an uncompressed `.npz` archive (one `.npy` per array), atomically. The arrays
/// are written from their own values, straight into the file: no copy of them is made in memory.
pub fn write_npz(path: &Path, arrays: &[NamedArray]) -> Result<(), IoError> {
    if extension(path).as_deref() != Some("npz") {
        return Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".npz",
        });
    }
    let mut built = Vec::with_capacity(arrays.len());
    for a in arrays {
        let arr =
            ndarray::ArrayViewD::from_shape(ndarray::IxDyn(&a.shape), &a.data).map_err(|_| {
                IoError::Format {
                    path: path.to_path_buf(),
                    detail: format!(
                        "array {} has {} values, not the {} of shape {:?}",
                        a.name,
                        a.data.len(),
                        a.shape.iter().product::<usize>(),
                        a.shape
                    ),
                }
            })?;
        built.push((a.name.as_str(), arr));
    }
    crate::atomic::write_atomic_seekable(path, |w| {
        let mut npz = ndarray_npy::NpzWriter::new(w);
        for (name, arr) in &built {
            npz.add_array(*name, arr).map_err(std::io::Error::other)?;
        }
        npz.finish().map_err(std::io::Error::other)?;
        Ok(())
    })
}

/// Reads every array of a `.npz` archive (compressed or not) as float64 [`NamedArray`]s, in the
/// archive's order: float64, float32 and integer arrays are accepted and converted; anything else (a
/// boolean, complex or object array) is an error naming the array. Names lose numpy's `.npy` suffix.
pub fn read_npz(path: &Path) -> Result<Vec<NamedArray>, IoError> {
    use ndarray::{ArrayD, OwnedRepr};
    let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
    let fmt = |detail: String| IoError::Format {
        path: path.to_path_buf(),
        detail,
    };
    check_npz_sizes(&file).map_err(fmt)?;
    let mut npz = ndarray_npy::NpzReader::new(file)
        .map_err(|e| fmt(format!("not a readable .npz archive ({e})")))?;
    let names = npz
        .names()
        .map_err(|e| fmt(format!("not a readable .npz archive ({e})")))?;
    let mut out = Vec::with_capacity(names.len());
    for name in names {
        fn conv<T: Copy>(a: ArrayD<T>, f: impl Fn(T) -> f64) -> (Vec<usize>, Vec<f64>) {
            (a.shape().to_vec(), a.iter().map(|&v| f(v)).collect())
        }
        let got = if let Ok(a) = npz.by_name::<OwnedRepr<f64>, ndarray::IxDyn>(&name) {
            conv(a, |v| v)
        } else if let Ok(a) = npz.by_name::<OwnedRepr<f32>, ndarray::IxDyn>(&name) {
            conv(a, f64::from)
        } else if let Ok(a) = npz.by_name::<OwnedRepr<i64>, ndarray::IxDyn>(&name) {
            conv(a, |v| v as f64)
        } else if let Ok(a) = npz.by_name::<OwnedRepr<i32>, ndarray::IxDyn>(&name) {
            conv(a, f64::from)
        } else {
            return Err(fmt(format!(
                "array {name} is not a float or integer array that can be read as float64"
            )));
        };
        out.push(NamedArray {
            name: name.trim_end_matches(".npy").to_string(),
            shape: got.0,
            data: got.1,
        });
    }
    Ok(out)
}

/// The most a deflate stream can expand (1032:1: a match of 258 bytes costs at least 2 bits, as
/// zlib's documentation states): an entry claiming more (plus 4 KiB of margin) is refused.
const DEFLATE_MAX_RATIO: u64 = 1032;

/// Refuses, before anything is allocated, an archive whose arrays claim more bytes than it holds: for
/// each `.npy` entry, the shape × item size of its header against the entry's uncompressed size, and
/// that size against what its compressed bytes can expand to. (ndarray-npy allocates the claimed
/// shape first: a 300-byte file claiming 10¹¹ float64 aborted the program on an 800 GB allocation.)
fn check_npz_sizes(file: &std::fs::File) -> Result<(), String> {
    use std::io::Read;
    let mut zip =
        zip::ZipArchive::new(file).map_err(|e| format!("not a readable .npz archive ({e})"))?;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| format!("not a readable .npz archive ({e})"))?;
        let name = entry
            .name()
            .map_or_else(|_| format!("#{i}"), |n| n.to_string());
        let size = entry.size();
        let packed = entry.compressed_size();
        if size
            > packed
                .saturating_mul(DEFLATE_MAX_RATIO)
                .saturating_add(4096)
        {
            return Err(format!(
                "array {name} claims {size} bytes, more than its {packed} compressed bytes can hold"
            ));
        }
        // The .npy header: magic, version, header length (2 bytes in version 1, 4 after), text.
        let mut head = [0u8; 12];
        if entry.read_exact(&mut head[..10]).is_err() || &head[..6] != b"\x93NUMPY" {
            continue; // not an array: ndarray-npy says so
        }
        let (len, start) = if head[6] == 1 {
            (u16::from_le_bytes([head[8], head[9]]) as u64, 10)
        } else {
            if entry.read_exact(&mut head[10..12]).is_err() {
                continue;
            }
            (
                u32::from_le_bytes([head[8], head[9], head[10], head[11]]) as u64,
                12,
            )
        };
        if len > size {
            return Err(format!(
                "array {name}: its header claims {len} bytes, more than the entry's {size}"
            ));
        }
        let mut text = Vec::new();
        if (&mut entry).take(len).read_to_end(&mut text).is_err() {
            continue;
        }
        let text = String::from_utf8_lossy(&text);
        let Some(bytes) = npy_data_bytes(&text) else {
            continue; // a header ndarray-npy will refuse
        };
        let room = size.saturating_sub(start + len);
        if bytes.is_none_or(|b| b > room) {
            return Err(format!(
                "array {name} claims {} bytes of data ({}), more than the {room} the archive holds for it",
                bytes.map_or("more than 2^64".to_string(), |b| b.to_string()),
                text.trim()
            ));
        }
    }
    Ok(())
}

/// The data size that an `.npy` header dictionary (`{'descr': '<f8', 'fortran_order': False,
/// 'shape': (3, 4), }`) claims: None when it cannot be read, Some(None) on overflow.
fn npy_data_bytes(header: &str) -> Option<Option<u64>> {
    let descr = header.split("'descr':").nth(1)?;
    let descr = descr.split('\'').nth(1)?;
    let digits: String = descr
        .chars()
        .rev()
        .take_while(char::is_ascii_digit)
        .collect();
    let item: u64 = digits.chars().rev().collect::<String>().parse().ok()?;
    let shape = header.split("'shape':").nth(1)?;
    let shape = shape.trim_start().strip_prefix('(')?.split(')').next()?;
    let mut n: Option<u64> = Some(item);
    for d in shape.split(',').map(str::trim).filter(|d| !d.is_empty()) {
        let d: u64 = d.parse().ok()?;
        n = n.and_then(|n| n.checked_mul(d));
    }
    Some(n)
}

/// The array called `name` in `arrays` (as [`read_npz`] returns them), or an error naming the file.
pub fn npz_array<'a>(
    arrays: &'a [NamedArray],
    name: &str,
    origin: &Path,
) -> Result<&'a NamedArray, IoError> {
    arrays
        .iter()
        .find(|a| a.name == name)
        .ok_or_else(|| IoError::Format {
            path: origin.to_path_buf(),
            detail: format!(
                "no array '{name}' (found: {})",
                arrays
                    .iter()
                    .map(|a| a.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}

/// Reads a CSV file with a header line of column names into a [`Table`] of numbers.
/// Empty fields and `NaN` read as NaN; any other non-number is an error naming the row and column.
pub fn read_csv(path: &Path) -> Result<Table, IoError> {
    let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(file));
    let fmt = |detail: String| IoError::Format {
        path: path.to_path_buf(),
        detail,
    };
    let names: Vec<String> = reader
        .headers()
        .map_err(|e| fmt(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if names.is_empty() || names.iter().all(|n| n.is_empty()) {
        return Err(fmt("no header line of column names".into()));
    }
    let mut columns: Vec<(String, Vec<f64>)> = names.into_iter().map(|n| (n, Vec::new())).collect();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| fmt(e.to_string()))?;
        for (j, field) in record.iter().enumerate() {
            let Some(col) = columns.get_mut(j) else {
                return Err(fmt(format!(
                    "row {} has more fields than the header",
                    row + 2
                )));
            };
            let v = if field.is_empty() || field.eq_ignore_ascii_case("nan") {
                f64::NAN
            } else {
                field.parse::<f64>().map_err(|_| {
                    fmt(format!(
                        "row {}, column {}: '{field}' is not a number",
                        row + 2,
                        col.0
                    ))
                })?
            };
            col.1.push(v);
        }
    }
    Ok(Table { columns })
}

impl Table {
    /// The column called `name`, or an error naming the file and the columns it has.
    pub fn require(&self, name: &str, origin: &Path) -> Result<&[f64], IoError> {
        self.column(name).ok_or_else(|| IoError::Format {
            path: origin.to_path_buf(),
            detail: format!(
                "no column '{name}' (columns: {})",
                self.columns
                    .iter()
                    .map(|c| c.0.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
    }
}

/// The lower-cased extension of a path.
pub fn extension(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// A number in the shortest form that reads back to the same f64.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_string()
    } else {
        format!("{x:?}")
    }
}

#[cfg(test)]
mod tests {

    /// An `.npy` header claiming `shape` over `data`, in an archive stored without compression.
    fn crafted_npz(path: &Path, shape: &str, data: &[u8]) {
        use std::io::Write;
        let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape}, }}");
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(' ');
        }
        header.push('\n');
        let mut npy = b"\x93NUMPY\x01\x00".to_vec();
        npy.extend((header.len() as u16).to_le_bytes());
        npy.extend(header.as_bytes());
        npy.extend(data);
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        z.start_file("time_s.npy", opts).unwrap();
        z.write_all(&npy).unwrap();
        z.finish().unwrap();
    }

    /// Found by the npz fuzz target's seed review: a 300-byte archive claiming 10¹¹ float64 made
    /// ndarray-npy allocate 800 GB (an abort). Refused from the header, the shape named.
    #[test]
    fn an_array_claiming_more_bytes_than_the_archive_holds_is_refused_before_allocating() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("huge.npz");
        for shape in ["(100000000000,)", "(4611686018427387904, 4)", "(9, 1)"] {
            crafted_npz(&p, shape, &[0u8; 64]);
            let err = read_npz(&p).unwrap_err().to_string();
            assert!(
                err.contains("claims") && err.contains("time_s"),
                "{shape}: {err}"
            );
        }
        // The same header with its data is read.
        crafted_npz(&p, "(8,)", &[0u8; 64]);
        let a = read_npz(&p).unwrap();
        assert_eq!(
            (a[0].name.as_str(), a[0].shape.as_slice()),
            ("time_s", &[8usize][..])
        );
        assert!(npy_data_bytes("{'descr': '<f8', 'shape': (3, 4), }") == Some(Some(96)));
    }

    use super::*;

    #[test]
    fn npz_round_trips_and_converts_f32() {
        let dir = std::env::temp_dir().join(format!("vibrissa-npz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.npz");
        let arrays = vec![
            NamedArray {
                name: "time_s".into(),
                shape: vec![3],
                data: vec![0.0, 1e-5, f64::NAN],
            },
            NamedArray {
                name: "U_m".into(),
                shape: vec![3, 2],
                data: vec![1.0, 2.0, 3.0, 4.0, 5.0, 1.0 / 3.0],
            },
        ];
        write_npz(&p, &arrays).unwrap();
        let back = read_npz(&p).unwrap();
        assert_eq!(back.len(), 2);
        let u = npz_array(&back, "U_m", &p).unwrap();
        assert_eq!(u.shape, vec![3, 2]);
        assert_eq!(u.data, arrays[1].data);
        assert!(npz_array(&back, "time_s", &p).unwrap().data[2].is_nan());
        assert!(npz_array(&back, "s", &p).is_err());
        // A float32 array (numpy's default for many writers) reads as float64.
        let q = dir.join("b.npz");
        {
            let mut w = ndarray_npy::NpzWriter::new(std::fs::File::create(&q).unwrap());
            w.add_array("s", &ndarray::arr1(&[0.5f32, 1.0])).unwrap();
            w.finish().unwrap();
        }
        assert_eq!(read_npz(&q).unwrap()[0].data, vec![0.5, 1.0]);
        // Not an archive.
        std::fs::write(dir.join("c.npz"), b"nonsense").unwrap();
        assert!(read_npz(&dir.join("c.npz")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn csv_round_trips_numbers() {
        let dir = std::env::temp_dir().join(format!("vibrissa-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        let t = Table::new()
            .with("time_s", vec![0.0, 1e-5])
            .with("torque_Nm", vec![1.0 / 3.0, f64::NAN]);
        write_table(&p, &t).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time_s,torque_Nm");
        let v: f64 = lines[1].split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(v, 1.0 / 3.0);
        assert_eq!(lines[2], "1e-5,NaN");
        assert!(write_table(&dir.join("t.xls"), &t).is_err());
        let back = read_csv(&p).unwrap();
        assert_eq!(back.column("time_s").unwrap(), &[0.0, 1e-5]);
        assert!(back.column("torque_Nm").unwrap()[1].is_nan());
        assert!(
            back.require("angle_rad", &p)
                .unwrap_err()
                .to_string()
                .contains("time_s, torque_Nm")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
