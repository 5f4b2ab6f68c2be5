//! The error of evaluating a formula or handling a variable.

use crate::diag::Diagnostic;
use crate::io::printf::FormatError;

/// A formula or variable error. Its text is LAMMPS's message, word for word (the
/// interpreter puts it on the offending word). One type without variants: callers only
/// ever report it, and the `Variable NAME:` prefix LAMMPS adds depends on the wording.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct EvalError(String);

impl EvalError {
    pub fn new(message: impl Into<String>) -> Self {
        EvalError(message.into())
    }

    /// LAMMPS's message.
    pub fn message(&self) -> &str {
        &self.0
    }
}

impl From<String> for EvalError {
    fn from(message: String) -> Self {
        EvalError(message)
    }
}

impl From<&str> for EvalError {
    fn from(message: &str) -> Self {
        EvalError(message.to_string())
    }
}

/// Comparing with the message (tests, and callers that place an error by its wording).
impl PartialEq<&str> for EvalError {
    fn eq(&self, other: &&str) -> bool {
        self.0 == *other
    }
}

/// A bad format of a format-style variable or of `$(x:%fmt)`.
impl From<FormatError> for EvalError {
    fn from(e: FormatError) -> Self {
        EvalError(e.to_string())
    }
}

impl From<EvalError> for Diagnostic {
    fn from(e: EvalError) -> Self {
        Diagnostic::error(e.0)
    }
}
