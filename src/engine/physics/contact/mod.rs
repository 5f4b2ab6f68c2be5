//! The contact side shared by the pair styles and the wall fixes: the one granular contact
//! law (law.rs), glibc-exact math (libm.rs), the critical-timestep estimate
//! (stability.rs) and the model-name checks of `pair_coeff` / `fix wall/gran`
//! (validate.rs).

pub mod classic;
pub mod law;
pub(crate) mod libm;
pub mod model;
pub mod stability;
pub mod validate;
