//! Whisker tracking in high-speed video (§2.2): frames in memory → sub-pixel profiles → displacement,
//! base curvature and base torque.

pub mod frame;

pub use frame::Frame;
