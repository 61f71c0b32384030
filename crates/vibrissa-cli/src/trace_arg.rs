//! The sampled signal shared by the signal commands: a CSV file, the column to analyse, its time
//! column and the sampling rate, validated once into a [`Trace`].

use clap::Args;
use std::path::PathBuf;
use vibrissa::Error;

/// Where the signal comes from.
#[derive(Args, Debug, Clone)]
pub struct TraceArgs {
    /// CSV file with a header line of column names (units in the names: time_s, torque_Nm).
    #[arg(value_name = "SIGNAL.csv")]
    pub signal: PathBuf,
    /// Sampling rate (Hz, or with a unit: 25kHz).
    #[arg(long, value_name = "R", value_parser = crate::units::frequency, allow_hyphen_values = true)]
    pub rate: f64,
    /// The column to analyse.
    #[arg(long, value_name = "NAME", default_value = "torque_Nm")]
    pub column: String,
    /// The column of sample times (s); when the file has it, its first value is the start time and
    /// its steps must match --rate. Without it the first sample is at t = 0.
    #[arg(long, value_name = "NAME", default_value = "time_s")]
    pub time_column: String,
    /// Bridge runs of at most N missing samples (NaN: frames where a tracker lost the whisker) by
    /// the straight line between their neighbours; longer runs, or runs at either end, are refused.
    /// Default 0: every sample must be a number.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub fill_gaps: usize,
}

/// A uniformly sampled signal: sample i at t0 + i/fs.
pub struct Trace {
    /// Samples, in the column's unit.
    pub x: Vec<f64>,
    /// Sampling rate (Hz).
    pub fs: f64,
    /// Time of the first sample (s).
    pub t0: f64,
    /// The column's unit, from its name (`torque_Nm` → `Nm`, `curvature_per_m` → `1/m`), or empty.
    pub unit: String,
    /// Missing samples bridged (`--fill-gaps`).
    pub filled: usize,
}

impl Trace {
    /// Time of the last sample (s).
    pub fn t_end(&self) -> f64 {
        self.t0 + (self.x.len().max(1) - 1) as f64 / self.fs
    }
}

impl TraceArgs {
    /// Reads and checks the signal: a finite, positive rate; the column present and all finite; the
    /// time column (if present) uniform at the rate.
    pub fn load(&self) -> anyhow::Result<Trace> {
        let fs = self.rate;
        let max = vibrissa::numeric::sampling::MAX_RATE_HZ;
        if !(fs.is_finite() && fs > 0.0 && fs <= max) {
            return Err(Error::invalid("--rate", fs, format!("in (0, {max:e}] Hz")).into());
        }
        let table = vibrissa_io::read_csv(&self.signal)?;
        let x = table.require(&self.column, &self.signal)?.to_vec();
        let where_ = |name: &str, i: usize| {
            format!("{}: column {name}, row {}", self.signal.display(), i + 2)
        };
        if x.len() < 2 {
            return Err(Error::invalid(
                format!("{}: column {}", self.signal.display(), self.column),
                format!("{} samples", x.len()),
                "at least 2 samples",
            )
            .into());
        }
        let (x, filled) = vibrissa::signal::gaps::fill_gaps(&x, self.fill_gaps).map_err(|_| {
            // The run refused: the first one at an end or longer than --fill-gaps.
            let (mut i, mut run) = (0, 0);
            let mut k = 0;
            while k < x.len() {
                let n = x[k..].iter().take_while(|v| !v.is_finite()).count();
                if n > 0 && (k == 0 || k + n == x.len() || n > self.fill_gaps) {
                    (i, run) = (k, n);
                    break;
                }
                k += n.max(1);
            }
            Error::invalid(
                where_(&self.column, i),
                x[i],
                format!(
                    "a finite number (a run of {run} missing sample(s){}; --fill-gaps N bridges \
                     runs of at most N between two numbers)",
                    if self.fill_gaps > 0 {
                        format!(", --fill-gaps {}", self.fill_gaps)
                    } else {
                        String::new()
                    }
                ),
            )
        })?;
        let t0 = match table.column(&self.time_column) {
            None => 0.0,
            Some(t) => {
                if let Some(i) = t.iter().position(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        where_(&self.time_column, i),
                        t[i],
                        "a finite time (s)",
                    )
                    .into());
                }
                // Uniform sampling at the given rate, to half a sample.
                if let Some(i) = (0..t.len()).find(|&i| ((t[i] - t[0]) * fs - i as f64).abs() > 0.5)
                {
                    return Err(Error::invalid(
                        "--rate",
                        fs,
                        format!(
                            "the rate of column {} (row {} is at {} s, expected {} s)",
                            self.time_column,
                            i + 2,
                            t[i],
                            t[0] + i as f64 / fs
                        ),
                    )
                    .into());
                }
                t[0]
            }
        };
        // `torque_Nm` → `Nm`; `curvature_per_m`, `w0_curvature_per_px` → `1/m`, `1/px`.
        let unit = match self.column.rsplit_once("_per_") {
            Some((_, u)) if !u.contains('_') => format!("1/{u}"),
            _ => self
                .column
                .rsplit_once('_')
                .map(|(_, u)| u.to_string())
                .unwrap_or_default(),
        };
        Ok(Trace {
            x,
            fs,
            t0,
            unit,
            filled,
        })
    }
}
