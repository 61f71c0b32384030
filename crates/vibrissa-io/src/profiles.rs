//! The NPZ schema of displacement profiles, as `vibrissa simulate` writes them (`profiles.npz`)
//! and `vibrissa render --profiles` reads them (one definition for both). Keys (units in the
//! names): `time_s` (T), `s` (N, the coordinate of §2.3, 1 at the base) and `U_m` (T × N, m).

use crate::error::IoError;
use crate::table::{NamedArray, npz_array, read_npz};
use std::path::Path;

/// Profiles as the schema holds them: `u_m` time-major, `time_s.len()` rows of `s.len()` values.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfilesFile {
    /// The grid of s.
    pub s: Vec<f64>,
    /// The time of each profile (s).
    pub time_s: Vec<f64>,
    /// U (m), time-major.
    pub u_m: Vec<f64>,
}

/// The arrays of the schema for the simulator's snapshots.
pub fn profiles_arrays(p: &vibrissa::simulate::Profiles) -> Vec<NamedArray> {
    let arr = |name: &str, shape: Vec<usize>, data: Vec<f64>| NamedArray {
        name: name.into(),
        shape,
        data,
    };
    vec![
        arr("time_s", vec![p.time.len()], p.time.clone()),
        arr("s", vec![p.s.len()], p.s.clone()),
        arr(
            "U_m",
            vec![p.time.len(), p.s.len()],
            p.displacement.iter().flatten().copied().collect(),
        ),
    ]
}

/// Reads profiles from an NPZ of the schema; an [`IoError::Format`] names the shapes when they
/// do not fit (1-d `time_s` and `s`, `U_m` of `time_s` × `s`).
pub fn read_profiles(path: &Path) -> Result<ProfilesFile, IoError> {
    let arrays = read_npz(path)?;
    let (t, s, u) = (
        npz_array(&arrays, "time_s", path)?,
        npz_array(&arrays, "s", path)?,
        npz_array(&arrays, "U_m", path)?,
    );
    if t.shape.len() != 1 || s.shape.len() != 1 || u.shape != [t.data.len(), s.data.len()] {
        return Err(IoError::Format {
            path: path.to_path_buf(),
            detail: format!(
                "expected 1-d time_s (T) and s (N) and U_m of T x N, got shapes {:?}, {:?}, {:?}",
                t.shape, s.shape, u.shape
            ),
        });
    }
    Ok(ProfilesFile {
        s: s.data.clone(),
        time_s: t.data.clone(),
        u_m: u.data.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_round_trip_and_bad_shapes_are_refused() {
        let dir = std::env::temp_dir().join(format!("vibrissa-profiles-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = vibrissa::simulate::Profiles {
            s: vec![1.0, 0.7, 0.4],
            time: vec![0.0, 1e-3],
            displacement: vec![vec![0.0, 1e-4, 2e-4], vec![0.0, 3e-4, 6e-4]],
        };
        let path = dir.join("p.npz");
        crate::write_npz(&path, &profiles_arrays(&p)).unwrap();
        let back = read_profiles(&path).unwrap();
        assert_eq!(back.s, p.s);
        assert_eq!(back.time_s, p.time);
        assert_eq!(back.u_m, [0.0, 1e-4, 2e-4, 0.0, 3e-4, 6e-4]);
        let mut bad = profiles_arrays(&p);
        bad[2].shape = vec![3, 2];
        crate::write_npz(&path, &bad).unwrap();
        let e = read_profiles(&path).unwrap_err().to_string();
        assert!(e.contains("U_m of T x N"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
