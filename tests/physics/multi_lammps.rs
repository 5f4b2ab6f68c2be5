//! `neighbor ... multi` (LAMMPS 2021's multi bins, stencils and lists), `neigh_modify
//! collection/type|interval`, `comm_modify mode multi` (cutoff/multi, reduce/multi) and
//! `comm_style tiled` against Debian's LAMMPS (29 Sep 2021), live: the polydisperse packs
//! lammps_decks/physics/in.multi_3d and in.multi_2d (sizes 2, 0.5 or 0.4 and 0.1: a size
//! ratio of 20) under `lmp` and lmp-rs, thermo and %.17g dumps bit for bit, and the same
//! neighbour statistics (list sizes and builds).

use crate::support::live_deck;

use live_deck::{
    compare, lines_with, repo_file, run_lmp, run_lmp_2025, run_lmp_any, run_rs, run_rs_2025, EXACT,
};

fn same_as_lammps(deck: &str, vars: &[(&str, &str)]) {
    let files = vec![repo_file(&format!("lammps_decks/physics/{deck}"))];
    let lmp = run_lmp(&files, deck, vars);
    let rs = run_rs(&files, deck, vars);
    if let Err(report) = compare(&lmp, &rs, EXACT) {
        panic!("{deck} {vars:?} differs from lmp:\n{report}");
    }
    let msgs = [
        "Neighbor list builds",
        "Dangerous builds",
        "Total # of neighbors",
        "Nghost:",
        "  binsize",
        "      pair build",
        "      stencil",
        "      bin:",
    ];
    assert_eq!(
        lines_with(&rs.log, &msgs),
        lines_with(&lmp.log, &msgs),
        "{deck} {vars:?}: neighbour statistics and list info"
    );
}

/// The decks tell the orders apart: under lmp, multi and bin lists give other bits.
#[test]
fn multi_3d_order_differs_from_bin() {
    let deck = "in.multi_3d";
    let files = vec![repo_file(&format!("lammps_decks/physics/{deck}"))];
    let steps = [("steps", "300")];
    let multi = run_lmp(&files, deck, &steps);
    let bin = run_lmp(&files, deck, &[("steps", "300"), ("style", "bin")]);
    assert!(
        compare(&multi, &bin, EXACT).is_err(),
        "multi and bin lists summed the forces in the same order"
    );
}

#[test]
fn multi_3d_by_type_newton_on() {
    same_as_lammps("in.multi_3d", &[("steps", "1500")]);
}

#[test]
fn multi_3d_by_type_newton_off() {
    same_as_lammps("in.multi_3d", &[("steps", "1500"), ("newton", "off")]);
}

#[test]
fn multi_3d_collection_type_comm_multi_cutoff() {
    same_as_lammps(
        "in.multi_3d",
        &[
            ("steps", "1500"),
            ("coll", "collection/type 2 1 2*3"),
            ("comm", "mode multi cutoff/multi 2 1.5"),
        ],
    );
}

#[test]
fn multi_3d_collection_interval_comm_multi_reduce() {
    same_as_lammps(
        "in.multi_3d",
        &[
            ("steps", "1500"),
            ("coll", "collection/interval 3 0.1 0.5 2.0"),
            ("comm", "mode multi reduce/multi"),
        ],
    );
}

#[test]
fn multi_3d_interval_newton_off_comm_multi() {
    same_as_lammps(
        "in.multi_3d",
        &[
            ("steps", "1500"),
            ("newton", "off"),
            ("coll", "collection/interval 2 0.1 2.0"),
            ("comm", "mode multi vel yes"),
        ],
    );
}

/// comm_style tiled on one process: its send boxes, with and without mode multi.
#[test]
fn multi_3d_comm_tiled_newton_off() {
    same_as_lammps(
        "in.multi_3d",
        &[
            ("steps", "1500"),
            ("newton", "off"),
            ("commstyle", "tiled"),
            ("comm", "mode multi vel yes"),
        ],
    );
    same_as_lammps(
        "in.multi_3d",
        &[
            ("steps", "600"),
            ("newton", "off"),
            ("commstyle", "tiled"),
            ("style", "bin"),
        ],
    );
}

/// LAMMPS 2021's CommTiled has no reverse communication for the contact history of a
/// newton-on pair: both stop at the first rebuild, after the same step-0 thermo.
#[test]
fn comm_tiled_newton_on_history_stops_as_lammps() {
    let deck = "in.multi_3d";
    let (name, text) = repo_file(&format!("lammps_decks/physics/{deck}"));
    let text = text
        .replace(
            "variable commstyle index brick",
            "variable commstyle index tiled",
        )
        .replace("variable steps index 2500", "variable steps index 300");
    let files = vec![(name, text)];
    let lmp = run_lmp_any(&files, deck);
    let rs = run_rs(&files, deck, &[]);
    let msg = "Reverse comm fix variable not yet supported by CommTiled";
    assert!(lmp.log.contains(msg), "{}", lmp.log);
    assert!(rs.stderr.contains(msg), "{}", rs.stderr);
    assert_eq!(rs.code, Some(2));
    let thermo = |log: &str| {
        lmp_rs::io::read_log::thermo_blocks(log)
            .iter()
            .flat_map(|b| b.rows.clone())
            .map(|r| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(thermo(&rs.log), thermo(&lmp.log));
}

#[test]
fn multi_2d_by_type_newton_on() {
    same_as_lammps("in.multi_2d", &[("steps", "2000")]);
}

#[test]
fn multi_2d_newton_off_interval_comm_multi() {
    same_as_lammps(
        "in.multi_2d",
        &[
            ("steps", "2000"),
            ("newton", "off"),
            ("coll", "collection/interval 3 0.1 0.4 2.0"),
            ("comm", "mode multi vel yes"),
        ],
    );
}

#[test]
fn multi_2d_collection_type_comm_multi_cutoff_tiled() {
    same_as_lammps(
        "in.multi_2d",
        &[
            ("steps", "2000"),
            ("coll", "collection/type 2 1 2*3"),
            ("comm", "mode multi cutoff/multi 1 3.0"),
        ],
    );
    same_as_lammps(
        "in.multi_2d",
        &[
            ("steps", "1000"),
            ("newton", "off"),
            ("commstyle", "tiled"),
            ("comm", "mode multi vel yes"),
        ],
    );
}

/// LAMMPS 2025 (`-lammps 2025`) lists the same neighbours in the same order.
fn same_as_lammps_2025(deck: &str, vars: &[(&str, &str)]) {
    let files = vec![repo_file(&format!("lammps_decks/physics/{deck}"))];
    let lmp = run_lmp_2025(&files, deck, vars);
    let rs = run_rs_2025(&files, deck, vars);
    if let Err(report) = compare(&lmp, &rs, EXACT) {
        panic!("{deck} {vars:?} differs from LAMMPS 2025:\n{report}");
    }
}

#[test]
fn multi_2025_3d_interval_comm_multi_reduce() {
    same_as_lammps_2025(
        "in.multi_3d",
        &[
            ("steps", "1500"),
            ("coll", "collection/interval 3 0.1 0.5 2.0"),
            ("comm", "mode multi reduce/multi"),
        ],
    );
}

#[test]
fn multi_2025_2d_newton_off_tiled() {
    same_as_lammps_2025(
        "in.multi_2d",
        &[
            ("steps", "1500"),
            ("newton", "off"),
            ("commstyle", "tiled"),
            ("coll", "collection/type 2 1 2*3"),
            ("comm", "mode multi vel yes"),
        ],
    );
}

/// What LAMMPS 2021 refuses around the multi settings, refused by lmp-rs in its words.
#[test]
fn multi_settings_errors_as_lammps() {
    let head = "units lj\natom_style sphere\nregion b block 0 4 0 4 0 4\ncreate_box 3 b\n\
                create_atoms 1 single 1 1 1\ncreate_atoms 2 single 3 3 3\n\
                create_atoms 3 single 2 2 2\nset type 1 diameter 1.0\n\
                set type 2 diameter 0.2\nset type 3 diameter 0.5\ncomm_modify vel yes\n\
                pair_style gran/hooke 2000 NULL 50 NULL 0.5 1\npair_coeff * *\n";
    let cases = [
        (
            "neigh_modify collection/type 2 1 2\n",
            "Cannot use collection/type command without multi setting",
        ),
        (
            "neighbor 0.1 multi\nneigh_modify collection/type 2 1 2\n",
            "Type missing in collection/type commnd",
        ),
        (
            "neighbor 0.1 multi\nneigh_modify collection/type 2 1*2 2*3\n",
            "Type specified more than once in collection/type commnd",
        ),
        (
            "neighbor 0.1 multi\nneigh_modify collection/interval 2 1.0 0.5\n",
            "Nonsequential interval cutoffs in collection/interval setting",
        ),
        (
            "neighbor 0.1 multi\nneigh_modify collection/interval 2 0.5 0.8\nrun 0\n",
            "Atom cutoff exceeds interval cutoffs for multi",
        ),
        (
            "comm_modify mode multi\n",
            "Cannot use comm mode 'multi' without 'multi' style neighbor lists",
        ),
        (
            "neighbor 0.1 multi\ncomm_modify mode multi cutoff 2.0\n",
            "Use cutoff/multi keyword to set cutoff in multi mode",
        ),
        (
            "neighbor 0.1 multi\ncomm_modify cutoff/multi 1 2.0\n",
            "Use cutoff keyword to set cutoff in single mode",
        ),
        (
            "neighbor 0.1 multi\ncomm_modify reduce/multi\n",
            "Use reduce/multi in mode multi only",
        ),
        (
            "neighbor 0.1 multi\ncomm_modify mode multi\nneighbor 0.1 bin\nrun 0\n",
            "Cannot use comm mode multi without multi-style neighbor lists",
        ),
        (
            "neighbor 0.1 multi\ncomm_modify mode multi reduce/multi\ncomm_modify mode single\nrun 0\n",
            "Cannot use multi/reduce communication without mode multi",
        ),
        (
            "comm_modify group nosuch\n",
            "Invalid group in comm_modify command",
        ),
        (
            "group one id 1\ncomm_modify group one\n",
            "Comm_modify group != atom_modify first group",
        ),
        (
            "comm_style tiled\ncomm_modify cutoff 5.0\nrun 0\n",
            "Communication cutoff for comm_style tiled cannot exceed periodic box length",
        ),
    ];
    // newton off (pair and bond) must come before the box
    let newton_off = format!(
        "newton off\n{head}neighbor 0.1 multi\ncomm_modify mode multi reduce/multi\nrun 0\n"
    );
    let cases = cases
        .iter()
        .map(|(b, m)| (format!("{head}{b}"), *m))
        .chain([(
            newton_off,
            "Cannot use multi/reduce communication with Newton off",
        )]);
    for (deck, message) in cases {
        let body = &deck[head.len().min(deck.len())..];
        let files = vec![("in.deck".to_string(), deck.clone())];
        let lmp = run_lmp_any(&files, "in.deck");
        // error->one says "ERROR on proc 0: ..."
        assert!(
            lmp.log.contains(&format!("ERROR: {message}"))
                || lmp.log.contains(&format!("ERROR on proc 0: {message}")),
            "lmp no longer says '{message}' for:\n{body}\n{}",
            lmp.log
        );
        let rs = run_rs(&files, "in.deck", &[]);
        assert_eq!(rs.code, Some(2), "{body}: lmp-rs exit code\n{}", rs.stderr);
        assert!(
            rs.stderr.contains(message),
            "{body}: lmp-rs's error does not say '{message}':\n{}",
            rs.stderr
        );
    }
}
