//! Variables and formulas.
//!
//! [`context`] is the leaf both use: the [`EvalContext`] a formula asks for simulation
//! values and the [`VarStore`] it asks for other variables, so `expr` needs neither
//! `variables` nor `command` (the old command/expr/variables import cycle).

pub mod context;
pub mod error;
pub mod expr;
pub mod random;
pub mod variables;

pub use context::{EvalContext, VarStore};
pub use error::EvalError;
