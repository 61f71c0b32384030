//! Valid base commands of the bad-input tests (`bad_inputs.rs`, `bad_numbers.rs`): each runs as
//! written from a folder that holds the fixtures of `bad_inputs.rs` one level up (`../in.tif`,
//! `../p.npz`, ...); a test appends the one flag it spoils.

pub const TRACK: &[&str] = &[
    "track",
    "../in.tif",
    "--fps",
    "500",
    "--base",
    "5,30",
    "--direction",
    "+x",
    "--roi",
    "5,0,110,60",
    "--polarity",
    "bright",
    "--pixel-size",
    "30um",
    "--whisker",
    "rat-c1",
    "--out",
    "p.npz",
];
pub const TRACE: &[&str] = &[
    "trace",
    "../in.tif",
    "--fps",
    "500",
    "--base",
    "5,30",
    "--pixel-size",
    "30um",
    "-o",
    "t.npz",
];
pub const MAP: &[&str] = &[
    "map",
    "--whisker",
    "rat-c1",
    "--contact",
    "0.3:0.5:2",
    "--phase",
    "-0.5:0.5:2",
    "--modes",
    "4",
    "--out",
    "m.csv",
];
pub const MAP_DEFAULT_MODES: &[&str] = &[
    "map",
    "--whisker",
    "rat-c1",
    "--contact",
    "0.3:0.5:2",
    "--phase",
    "-0.5:0.5:2",
    "--out",
    "m.csv",
];
pub const RENDER: &[&str] = &[
    "render",
    "--whisker",
    "artificial",
    "--shock",
    "--contact",
    "0.44",
    "--velocity",
    "0.689",
    "--out",
    "r.tif",
];
pub const SHOCK: &[&str] = &[
    "shock",
    "--whisker",
    "artificial",
    "--contact",
    "0.44",
    "--velocity",
    "0.5",
];
pub const DETECT: &[&str] = &[
    "detect",
    "../sig.csv",
    "--rate",
    "50kHz",
    "--onsets",
    "0.1372",
];
pub const SPECTRUM: &[&str] = &[
    "spectrum",
    "../sig.csv",
    "--rate",
    "50kHz",
    "--onsets",
    "0.1372",
];
pub const ELASTICA: &[&str] = &[
    "elastica",
    "--whisker",
    "rat-c1",
    "--pole",
    "2cm,0.3cm",
    "--angle",
    "10deg",
];
pub const WAVEFRONT: &[&str] = &[
    "wavefront",
    "--whisker",
    "rat-c1",
    "--contact",
    "0.2",
    "--velocity",
    "1",
];
pub const TORQUE: &[&str] = &[
    "torque",
    "../p.npz",
    "--whisker",
    "rat-c1",
    "--out",
    "tq.csv",
];
