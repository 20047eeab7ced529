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
    /// An error on `key`.
    pub fn new(key: &str, message: impl Into<String>) -> Self {
        ScenarioError {
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// From a TOML deserialisation error with its path, locating it by line in `text`.
    pub(crate) fn from_toml(e: serde_path_to_error::Error<toml::de::Error>, text: &str) -> Self {
        let key = path_to_key(e.path());
        let inner = e.into_inner();
        // toml's own message, without its multi-line source excerpt.
        let message = one_line(inner.message());
        let message = match inner.span() {
            Some(span) => {
                let line = 1 + text.as_bytes()[..span.start.min(text.len())]
                    .iter()
                    .filter(|b| **b == b'\n')
                    .count();
                format!("{message} (line {line})")
            }
            None => message,
        };
        ScenarioError { key, message }
    }
}

impl ScenarioError {
    /// From the error of any serde source with its path (a Python dict, JSON): the key path
    /// and the source's own message, on one line.
    pub fn from_path_error<E: fmt::Display>(e: serde_path_to_error::Error<E>) -> Self {
        let key = path_to_key(e.path());
        let message = one_line(&e.into_inner().to_string());
        ScenarioError { key, message }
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
