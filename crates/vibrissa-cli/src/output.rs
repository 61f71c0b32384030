//! Printing results: a JSON summary with `--json`, readable lines otherwise.

use serde_json::Value;

/// Prints `value` as pretty JSON when `json` is set, else the lines of `text`. A closed pipe
/// (`vibrissa ... | head`) ends the output quietly instead of panicking as `println!` would.
pub fn emit(json: bool, value: &Value, text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let out = if json {
        format!("{}\n", serde_json::to_string_pretty(value)?)
    } else {
        text.to_string()
    };
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// A float for JSON: NaN and infinities become null (JSON has no such numbers).
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}
