//! Geometry: regions (inside tests, surfaces for wall/gran/region, motion).

pub mod region;
