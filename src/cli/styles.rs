//! `lmp-rs styles [--markdown|--compact]`: every command and style with its support level
//! (plain text; `--markdown`: STYLES.md's table; `--compact`: README's one row per kind).

/// `args` still holds the subcommand name (the switches may stand anywhere).
pub(super) fn styles(args: &[String]) -> i32 {
    let table = if args.iter().any(|a| a == "--compact") {
        crate::registry::render_compact()
    } else {
        crate::registry::render(args.iter().any(|a| a == "--markdown"))
    };
    print!("{table}");
    0
}
