//! `lmp-rs render DUMP`: a 2-D dump frame as discs coloured by a column; the drawing
//! lives in [`crate::plot`].

pub(super) fn render(args: &[String]) -> i32 {
    crate::plot::render_main(args)
}
