//! `compute pair/local` and `dump local` against Debian's lmp: a 48-atom granular pack
//! with rolling and twisting friction (all 18 values, `cutoff type` and `cutoff radius`,
//! `index`, `dump_modify label/format/every`), byte for byte, with newton on and off;
//! compute reduce over local rows; and the errors LAMMPS gives for mismatched references.

use crate::support::engine as util;

use util::*;

/// A periodic-in-x,y pack on a lattice closer than the diameter, so every lattice
/// neighbour overlaps, with random velocities and one spinning atom.
fn pack_deck(newton: &str, dump_pl: &str, dump_pr: &str) -> String {
    format!(
        "units si\ndimension 3\natom_style sphere\nboundary p p p\nnewton {newton}\n\
         atom_modify map array\ncomm_modify vel yes\nlattice sc 0.00099\n\
         region box block 0 4 0 4 0 3\ncreate_box 2 box\ncreate_atoms 1 box\n\
         set group all diameter 0.001 density 1000.0\n\
         set type 1 type/fraction 2 0.5 12345\n\
         velocity all create 4e12 4928459 dist gaussian\n\
         set atom 5 omega 10 -20 30\n\
         pair_style granular\n\
         pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3 rolling sds 1e3 1e2 0.1 twisting marshall\n\
         neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 8.9e-6\n\
         fix integ all nve/sphere\n\
         compute pl all pair/local dist eng force fx fy fz p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12\n\
         compute pr all pair/local p4 cutoff radius\n\
         dump dl all local 10 {dump_pl} index c_pl[*]\n\
         dump d2 all local 40 {dump_pr} c_pr index\n\
         dump_modify d2 label CONTACTS format float %.17g every 20\n\
         run 40\nrun 20\n"
    )
}

#[test]
fn pair_local_dumps_match_lmp_byte_for_byte() {
    for newton in ["on", "off"] {
        let theirs = tempdir();
        let mine = tempdir();
        run_lmp(theirs.path(), &pack_deck(newton, "pl.dump", "pr.dump"));
        let deck = pack_deck(
            newton,
            &path_str(mine.path(), "pl.dump"),
            &path_str(mine.path(), "pr.dump"),
        );
        let ours = run_ours(&deck, false);
        assert!(ours.error.is_none(), "newton {newton}: {:?}", ours.error);
        for f in ["pl.dump", "pr.dump"] {
            let t = std::fs::read_to_string(theirs.path().join(f)).unwrap();
            let o = std::fs::read_to_string(mine.path().join(f)).unwrap();
            // the test must see contacts: rows with a nonzero tangential force
            assert!(t.lines().count() > 200, "{f}: too few lines");
            assert_eq!(o, t, "newton {newton}: {f} differs from lmp");
        }
    }
}

/// Run `deck` with lmp expecting an error; returns the log.
fn lmp_error(deck: &str) -> String {
    let dir = tempdir();
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .env("OMP_NUM_THREADS", "1")
        .status()
        .expect("run lmp (Debian's LAMMPS must be installed)");
    assert!(!st.success(), "lmp accepted:\n{deck}");
    std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default()
}

#[test]
fn pair_local_reference_errors_match_lmp() {
    let base = "units si\natom_style sphere\nregion box block 0 1 0 1 0 1 units box\n\
                create_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5 units box\ncomm_modify vel yes\n\
                pair_style granular\npair_coeff * * hooke 1e5 0.1 tangential linear_nohistory 1.0 0.3\n\
                compute pl all pair/local dist force\ncompute pr all pair/local p4\n\
                compute ke all ke/atom\ncompute pa all property/atom mass\n";
    let cases = [
        (
            "dump d all local 1 /dev/null c_pl\nrun 0\n",
            "Dump local compute does not calculate local vector",
        ),
        (
            "dump d all local 1 /dev/null c_pr[1]\nrun 0\n",
            "Dump local compute does not calculate local array",
        ),
        (
            "dump d all local 1 /dev/null c_pl[3]\nrun 0\n",
            "Dump local compute vector is accessed out-of-range",
        ),
        (
            "dump d all local 1 /dev/null c_pa\nrun 0\n",
            "Dump local compute does not compute local info",
        ),
        (
            "dump d all local 1 /dev/null c_nope\nrun 0\n",
            "Could not find dump local compute ID",
        ),
        (
            "dump d all local 1 /dev/null index\nrun 0\n",
            "Dump local attributes contain no compute or fix",
        ),
        (
            "dump d all local 1 /dev/null c_pl[1]\ndump_modify d sort id\nrun 0\n",
            "Dump local cannot sort by atom ID",
        ),
        (
            "compute p13 all pair/local p13\nrun 0\n",
            "Pair style does not have extra field requested by compute pair/local",
        ),
        (
            "compute bad all pair/local dist pq\nrun 0\n",
            "Invalid keyword in compute pair/local command",
        ),
        (
            "dump d all custom 1 /dev/null id c_pl[1]\nrun 0\n",
            "Dump custom compute pl does not compute per-atom info",
        ),
    ];
    for (tail, msg) in cases {
        // ke/atom is not implemented by lmp-rs; keep it out of our deck
        let ours_deck = format!("{base}{tail}").replace("compute ke all ke/atom\n", "");
        let ours = run_ours(&ours_deck, false);
        let got = ours.error.map(|e| e.message).unwrap_or_default();
        assert!(
            got.contains(msg),
            "ours for {tail:?}: {got:?}, want {msg:?}"
        );
        let log = lmp_error(&format!("{base}{tail}"));
        assert!(log.contains(msg), "lmp for {tail:?} says:\n{log}");
    }
}

/// `write_dump ... local` between runs needs the compute current, as in LAMMPS; after
/// a run whose dump used it, it writes the same text as lmp.
#[test]
fn write_dump_local_matches_lmp() {
    let deck = |f: &str| {
        format!(
            "units si\natom_style sphere\nregion box block 0 0.01 0 0.01 0 0.01 units box\n\
             create_box 1 box\ncomm_modify vel yes\ncreate_atoms 1 single 0.004 0.005 0.005 units box\n\
             create_atoms 1 single 0.0049 0.0052 0.005 units box\n\
             set group all diameter 0.001 density 1000\n\
             pair_style granular\npair_coeff * * hertz/material 1e6 0.6 0.45 tangential mindlin NULL 1.0 0.3\n\
             compute pl all pair/local dist force p1 p2 p3\n\
             dump d all local 1 /dev/null c_pl[1]\nrun 0\n\
             write_dump all local {f} c_pl[*] index modify format float %.17g\n"
        )
    };
    let theirs = tempdir();
    let mine = tempdir();
    run_lmp(theirs.path(), &deck("w.dump"));
    let ours = run_ours(&deck(&path_str(mine.path(), "w.dump")), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let t = std::fs::read_to_string(theirs.path().join("w.dump")).unwrap();
    let o = std::fs::read_to_string(mine.path().join("w.dump")).unwrap();
    assert!(t.contains("ITEM: NUMBER OF ENTRIES\n1\n"), "{t}");
    assert_eq!(o, t);
}

/// compute reduce over local rows (sum/ave/max/min/avesq of pair/local columns; the
/// reduce group does not filter rows, `ave` divides by the row count), in thermo with
/// `norm yes`, and its errors, against lmp.
#[test]
fn reduce_of_pair_local_matches_lmp() {
    let base = "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n\
                lattice sc 0.00099\nregion box block 0 4 0 4 0 3\ncreate_box 1 box\n\
                create_atoms 1 box\nset group all diameter 0.001 density 1000.0\n\
                velocity all create 4e12 4928459 dist gaussian\ngroup half id <= 24\n\
                pair_style granular\n\
                pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3\n\
                neighbor 0.0002 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 8.9e-6\n\
                fix integ all nve/sphere\ncompute pl all pair/local dist force p4\n\
                compute pf half pair/local force cutoff radius\n";
    let deck = format!(
        "{base}compute r1 all reduce sum c_pl[2] c_pl[3]\ncompute r2 half reduce ave c_pl[1]\n\
         compute r3 all reduce max c_pf\ncompute r4 all reduce min c_pl[2]\n\
         compute r5 all reduce avesq c_pf\n\
         thermo_style custom step c_r1[1] c_r1[2] c_r2 c_r3 c_r4 c_r5\n\
         thermo_modify format float %.17g norm yes\nthermo 10\nrun 30\n"
    );
    let dir = tempdir();
    let t = thermo_block(&run_lmp(dir.path(), &deck));
    let ours = run_ours(&deck, false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert_eq!(t.len(), 1 + 4 + 1, "{t:?}");
    assert_eq!(thermo_block(&ours.screen), t);
    for (tail, msg) in [
        (
            "compute bad all reduce sum c_pl\n",
            "Compute reduce compute does not calculate a local vector",
        ),
        (
            "compute bad all reduce sum c_pf[1]\n",
            "Compute reduce compute does not calculate a local array",
        ),
        (
            "compute bad all reduce sum c_pl[4]\n",
            "Compute reduce compute array is accessed out-of-range",
        ),
        (
            "compute bad all reduce sum c_thermo_temp\n",
            "Compute reduce compute calculates global values",
        ),
    ] {
        let got = run_ours(&format!("{base}{tail}"), false)
            .error
            .map(|e| e.message)
            .unwrap_or_default();
        assert_eq!(got, msg, "ours for {tail:?}");
        let log = lmp_error(&format!("{base}{tail}"));
        assert!(log.contains(msg), "lmp for {tail:?}:\n{log}");
    }
}
