//! The library's error type: every failure names what went wrong and, for bad input, the parameter,
//! its value and the range it must lie in.

/// Result alias used throughout the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in a library call.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter is outside its valid range (the caller's mistake; the CLI exits with status 2).
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// The parameter's name as the user knows it (`contact`, `E`, `s_tip`, ...).
        name: String,
        /// The value that was given, formatted.
        value: String,
        /// The valid range or form, in words (`in (0.05, 1)`, `finite and > 0`).
        expected: String,
    },
    /// A numerical procedure failed (a root could not be bracketed, a factorization broke down).
    #[error("numerical failure in {context}: {detail}")]
    Numerical {
        /// Where it happened.
        context: &'static str,
        /// What happened.
        detail: String,
    },
}

impl Error {
    /// An [`Error::InvalidParameter`] for `name = value`, which must be `expected`.
    pub fn invalid(
        name: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// True when the error is the caller's (bad input), false when it arose while computing.
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, Error::InvalidParameter { .. })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, "finite and > 0"))
    }
}
