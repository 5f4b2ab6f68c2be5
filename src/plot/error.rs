//! The error of `lmp-rs plot` and `lmp-rs render`: a message for the user, printed as
//! `lmp-rs plot: error: MESSAGE` before the usage.

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct PlotError(String);

impl From<String> for PlotError {
    fn from(message: String) -> Self {
        PlotError(message)
    }
}

impl From<&str> for PlotError {
    fn from(message: &str) -> Self {
        PlotError(message.to_string())
    }
}
