//! Signal tools for base-torque traces (§3.3.2, §3.4): time derivatives of sampled signals.

pub mod derivative;

pub use derivative::central_difference;
