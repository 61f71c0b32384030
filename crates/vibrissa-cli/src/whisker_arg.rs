//! The `--whisker` flag shared by every command: a preset name or a TOML file, with overrides.

use clap::Args;
use std::path::Path;
use vibrissa::{Tip, Whisker};

/// Which whisker, and optional overrides of its tip and damping.
#[derive(Args, Debug, Clone)]
pub struct WhiskerArgs {
    /// A preset (`artificial`, `rat-c1`) or a TOML file with b, alpha, E, rho [, zeta, tip_radius | length | s_tip].
    #[arg(long, value_name = "PRESET|FILE")]
    pub whisker: String,
    /// Override the tip truncation s_tip in [0, 1).
    #[arg(long, value_name = "S", value_parser = crate::units::number)]
    pub tip: Option<f64>,
    /// Override the damping ratio zeta in [0, 1).
    #[arg(long, value_name = "ZETA", value_parser = crate::units::number)]
    pub zeta: Option<f64>,
}

impl WhiskerArgs {
    /// The validated whisker.
    pub fn load(&self) -> anyhow::Result<Whisker> {
        let name = self.whisker.as_str();
        let looks_like_file =
            name.ends_with(".toml") || name.contains('/') || Path::new(name).is_file();
        let mut w = if looks_like_file {
            vibrissa_io::whisker_toml::read_whisker(Path::new(name))?
        } else {
            Whisker::preset(name)?
        };
        if let Some(t) = self.tip {
            w = w.with_tip(Tip::Truncation(t))?;
        }
        if let Some(z) = self.zeta {
            w = w.with_zeta(z)?;
        }
        Ok(w)
    }
}

/// The `--whisker` flag where a whisker is optional (the fits: a reference to compare with, or the
/// known parameters of a law). Tip and damping overrides do not enter the fits, so they are not offered.
#[derive(Args, Debug, Clone)]
pub struct OptionalWhiskerArgs {
    /// A preset (`artificial`, `rat-c1`) or a TOML file with b, alpha, E, rho [, zeta, tip_radius | length | s_tip].
    #[arg(long, value_name = "PRESET|FILE")]
    pub whisker: Option<String>,
}

impl OptionalWhiskerArgs {
    /// The validated whisker, if one was given.
    pub fn load(&self) -> anyhow::Result<Option<Whisker>> {
        self.whisker
            .as_ref()
            .map(|w| {
                WhiskerArgs {
                    whisker: w.clone(),
                    tip: None,
                    zeta: None,
                }
                .load()
            })
            .transpose()
    }
}
