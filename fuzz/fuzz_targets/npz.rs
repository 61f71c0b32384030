//! Fuzz target: the NPZ reader and the schemas read from it — tracked profiles (`vibrissa track`)
//! and traced curves (`vibrissa trace`) — must return their content or an error naming the file on
//! any bytes, never panic nor allocate beyond what the file can hold.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("vibrissa-fuzz-npz-{}.npz", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(arrays) = vibrissa_io::read_npz(&path) {
        for a in &arrays {
            assert_eq!(a.shape.iter().product::<usize>(), a.data.len());
        }
        let _ = vibrissa_io::tracked::tracked_from_arrays(&arrays, &path);
        let _ = vibrissa_io::traced::traced_from_arrays(&arrays, &path);
    }
});
