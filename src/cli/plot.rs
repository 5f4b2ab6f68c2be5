//! `lmp-rs plot`: thermo columns of logs as a PNG chart, and the paper figures
//! (`--sweep`, `--accuracy`); the plotting lives in [`crate::plot`].

pub(super) fn plot(args: &[String]) -> i32 {
    crate::plot::plot_main(args)
}
