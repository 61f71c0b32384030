//! Printing results: a JSON summary with `--json`, readable lines otherwise.

use serde_json::Value;

/// Prints `value` as pretty JSON when `json` is set, else the lines of `text`.
pub fn emit(json: bool, value: &Value, text: &str) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(value)?);
    } else {
        print!("{text}");
    }
    Ok(())
}

/// A float for JSON: NaN and infinities become null (JSON has no such numbers).
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}
