//! Syntax and the interpreter: logical lines, words, substitution, control flow.
//!
//! STUB: the front end fills this in.
