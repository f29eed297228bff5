//! Typed results → JSON text: pretty-printed, keys in the order serde
//! gives them, one trailing newline, as every `--format json` prints.

use serde::Serialize;

/// `value` as pretty-printed JSON with a trailing newline (`{}` if it
/// cannot be serialised, which a derived `Serialize` never refuses).
pub fn pretty<T: Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).unwrap_or_else(|_| "{}".to_string()) + "\n"
}
