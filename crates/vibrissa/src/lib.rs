//! # vibrissa
//!
//! The whisker mechanics of Claverie, Boubenec, Debrégeas, Prevost & Wandersman, "Whisker Contact
//! Detection of Rodents Based on Slow and Fast Mechanical Inputs", Front. Behav. Neurosci. 10:251 (2017).
//!
//! - [`whisker`]: the truncated elastic cone and every quantity derived from it (§2.3, Table 1).
//! - [`statics`]: quasi-static profiles and base torques of the shock experiments (Eq. 4, Table 2, Eq. 12–13).
//! - [`signal`]: filters, spectra and derivatives of sampled signals (§3.3.2, §3.4).
//! - [`track`]: whisker profiles, displacement, base curvature and torque from video frames (§2.2, §3.1).
//!
//! The library computes on values in memory: it never prints, reads files or exits.
//!
//! ```
//! use vibrissa::{statics, Whisker};
//! let w = Whisker::rat_c1();
//! // Quasi-static base torque per metre of indentation at ε = 0.44 (Table 2):
//! let rate = statics::torque_rate_fixed(&w, 0.44).unwrap();
//! assert!(rate > 0.0);
//! ```
#![deny(missing_docs)]

pub mod error;
pub mod signal;
pub mod statics;
pub mod track;
pub mod whisker;

pub use error::{Error, Result};
pub use whisker::{Tip, Whisker};
