//! Turning errors into one clear line and an exit status (2: the user's input; 1: a failure).

/// A usage error found by the CLI itself (an inconsistent combination of flags, say): exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Usage(pub String);

/// Builds an `anyhow::Error` for a usage mistake.
pub fn usage(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(Usage(msg.into()))
}

/// The exit status of an error: 2 when any cause in its chain is bad input, else 1.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    for cause in e.chain() {
        if cause.is::<Usage>() {
            return 2;
        }
        if let Some(v) = cause.downcast_ref::<vibrissa::Error>() {
            return if v.is_invalid_input() { 2 } else { 1 };
        }
        if let Some(v) = cause.downcast_ref::<vibrissa_io::IoError>() {
            return if v.is_invalid_input() { 2 } else { 1 };
        }
    }
    1
}

/// The error chain on one line, outermost first (no backtrace, whatever RUST_BACKTRACE says).
pub fn describe(e: &anyhow::Error) -> String {
    let parts: Vec<String> = e.chain().map(|c| c.to_string()).collect();
    let mut out: Vec<String> = Vec::new();
    for p in parts {
        // anyhow context often repeats the inner message; keep each piece once.
        if !out.iter().any(|q| q.contains(&p)) {
            out.push(p);
        }
    }
    out.join(": ")
}
