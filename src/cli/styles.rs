//! `lmp-rs styles [--markdown|--compact]`: every command and style with its support level
//! (plain text: also every LAMMPS and LIGGGHTS style lmp-rs does not know, from the
//! binaries' `-h` lists; `--markdown`: STYLES.md's table; `--compact`: README's one row
//! per kind).

/// `args` still holds the subcommand name (the switches may stand anywhere).
pub(super) fn styles(args: &[String]) -> i32 {
    let table = if args.iter().any(|a| a == "--compact") {
        crate::registry::render_compact()
    } else if args.iter().any(|a| a == "--markdown") {
        crate::registry::render(true)
    } else {
        crate::registry::names::render_all()
    };
    print!("{table}");
    0
}
