//! LAMMPS formula parsing and evaluation (equal- and atom-style), with LAMMPS's operator
//! precedence (every binary operator left-associative, unary minus above `^`).
//!
//! STUB: the front end fills this in.
