//! Scenario errors: one line, naming the key.

use std::fmt;

/// An invalid scenario: the dotted key of the offending value and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// Dotted key, e.g. `chief.eccentricity` or `deputy[2].position_m`; empty for a syntax error
    /// that has no key.
    pub key: String,
    /// What is wrong, in one line.
    pub message: String,
}

impl ScenarioError {
    /// An error on `key`. Line breaks in either (a value quoted from the file, a multi-line
    /// string) are written `\n` and `\r`, so that the error stays one line.
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        ScenarioError {
            key: without_breaks(key.to_string()),
            message: without_breaks(message.into()),
        }
    }

    /// From a TOML deserialisation error with its path, locating it by line in `text`.
    pub(crate) fn from_toml(e: serde_path_to_error::Error<toml::de::Error>, text: &str) -> Self {
        let key = path_to_key(e.path());
        Self::from_toml_at(key, e.into_inner(), text)
    }

    /// From a TOML error of `text` found at `key` (empty for a syntax error, which has no key
    /// yet), locating it by line in `text`.
    pub(crate) fn from_toml_at(mut key: String, inner: toml::de::Error, text: &str) -> Self {
        // toml's own message, without its multi-line source excerpt.
        let mut message = one_line(inner.message());
        if let Some(span) = inner.span() {
            let start = span.start.min(text.len());
            // An integer outside TOML's 64-bit range fails in the parser, before any key is
            // known: the key and the value are read off the source line.
            if key.is_empty() && message.contains("number too large") {
                if let Some((k, value)) = key_and_value_at(text, start) {
                    key = k;
                    message = format!(
                        "= {value} is out of range (allowed: integers up to {}, TOML's 64-bit \
                         range; this key's own range is narrower)",
                        i64::MAX
                    );
                }
            }
            let line = 1 + text.as_bytes()[..start]
                .iter()
                .filter(|b| **b == b'\n')
                .count();
            message = format!("{message} (line {line})");
        }
        ScenarioError::new(&key, message)
    }
}

/// The dotted key and the value text of the `key = value` line holding byte `offset` of
/// `text`, with the table header above it (`[chief]`, `[[deputy]]` as `deputy[i]`).
fn key_and_value_at(text: &str, offset: usize) -> Option<(String, String)> {
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next()?;
    let (lhs, rhs) = line.split_once('=')?;
    let key = lhs.trim().trim_matches('"');
    let value = rhs.split('#').next()?.trim().to_string();
    let mut table = None;
    let before: Vec<&str> = text[..line_start].lines().map(str::trim).collect();
    for (i, l) in before.iter().enumerate().rev() {
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let header = format!("[[{name}]]");
            let index = before[..i]
                .iter()
                .filter(|p| p.starts_with(&header))
                .count();
            table = Some(format!("{}[{index}]", name.trim()));
            break;
        }
        if let Some(name) = l.strip_prefix('[').and_then(|r| r.split(']').next()) {
            table = Some(name.trim().to_string());
            break;
        }
    }
    let key = match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    };
    Some((key, value))
}

impl ScenarioError {
    /// From the error of any serde source with its path (a Python dict, JSON): the key path
    /// and the source's own message, on one line.
    pub fn from_path_error<E: fmt::Display>(e: serde_path_to_error::Error<E>) -> Self {
        let key = path_to_key(e.path());
        let message = one_line(&e.into_inner().to_string());
        ScenarioError::new(&key, message)
    }
}

/// Renders a serde path as a dotted key with `[index]` for sequences, e.g. `deputy[0].cd`.
fn path_to_key(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => {}
        }
    }
    if out == "." {
        out.clear();
    }
    out
}

/// `s` with its line breaks escaped (`\n`, `\r`).
fn without_breaks(s: String) -> String {
    if s.contains(['\n', '\r']) {
        s.replace('\n', "\\n").replace('\r', "\\r")
    } else {
        s
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.key, self.message)
        }
    }
}

impl std::error::Error for ScenarioError {}
