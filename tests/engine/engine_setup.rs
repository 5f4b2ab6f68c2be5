//! Setup commands against Debian's lmp: atom positions, IDs and types from lattices and
//! regions (bit-exact, via `%.17g` dumps), masses and radii from `set`, velocities,
//! groups, and the informative lines LAMMPS prints.

use crate::support::engine as util;

use util::*;

/// Deck text run by both; lmp additionally dumps everything with %.17g and `run 0`s.
fn compare_atoms(setup: &str) -> (Ours, Snapshot) {
    let dir = tempdir();
    let dump = path_str(dir.path(), "atoms.dump");
    let lmp_deck = format!(
        "{setup}\ndump d all custom 1 {dump} id type x y z vx vy vz omegax omegay omegaz mass radius\n\
         dump_modify d format float %.17g sort id\nrun 0\n"
    );
    run_lmp(dir.path(), &lmp_deck);
    let text = std::fs::read_to_string(&dump).expect("lmp dump");
    let snap = parse_dump(&text).into_iter().next().expect("one snapshot");
    let ours = run_ours(setup, false);
    if let Some(e) = &ours.error {
        panic!("our engine failed: {} at {:?}", e.message, e.span);
    }
    (ours, snap)
}

/// Every atom: same ID order, type, and bit-identical x, v, ω, mass, radius.
fn assert_same_atoms(ours: &Ours, snap: &Snapshot) {
    let a = &ours.engine.world.atoms;
    assert_eq!(a.len(), snap.rows.len(), "atom count");
    let mut order: Vec<usize> = (0..a.len()).collect();
    order.sort_by_key(|&i| a.tag[i]);
    for (row, &i) in order.iter().enumerate() {
        assert_eq!(a.tag[i], col(snap, row, "id") as i64, "id at row {row}");
        assert_eq!(
            a.type_[i] as f64,
            col(snap, row, "type"),
            "type of atom {}",
            a.tag[i]
        );
        let checks = [
            ("x", a.x[i][0]),
            ("y", a.x[i][1]),
            ("z", a.x[i][2]),
            ("vx", a.v[i][0]),
            ("vy", a.v[i][1]),
            ("vz", a.v[i][2]),
            ("omegax", a.omega[i][0]),
            ("omegay", a.omega[i][1]),
            ("omegaz", a.omega[i][2]),
            ("mass", a.rmass[i]),
            ("radius", a.radius[i]),
        ];
        for (name, ours_v) in checks {
            let theirs = col(snap, row, name);
            assert_eq!(
                ours_v.to_bits(),
                theirs.to_bits(),
                "{name} of atom {}: ours {ours_v:e} lmp {theirs:e}",
                a.tag[i]
            );
        }
    }
}

/// The informative lines both print (CPU timings excluded), in order.
fn info_lines(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| {
            l.starts_with("Created ")
                || (l.starts_with("  using ") && !l.contains("OpenMP"))
                || l.starts_with("Lattice spacing")
                || l.starts_with("Setting atom values")
                || l.contains(" settings made for ")
                || l.contains(" atoms in group ")
                || l.contains("MPI processor grid")
        })
        .map(String::from)
        .collect()
}

fn compare_info(setup: &str, ours: &Ours) {
    let dir = tempdir();
    let log = run_lmp(dir.path(), setup);
    assert_eq!(
        info_lines(&ours.screen),
        info_lines(&log),
        "informative lines differ"
    );
}

const HEX_2D: &str = "\
units si
dimension 2
atom_style sphere
boundary p p p
atom_modify map array
lattice hex 0.01
region box block 0 10 0 6 -0.5 0.5
create_box 3 box
region r1 block 1 5 1 3 INF INF
create_atoms 1 region r1
create_atoms 2 single 7 4 0
create_atoms 3 single 0.0712 0.03 0 units box
region c1 cylinder z 0.07 0.07 0.021 INF INF units box
create_atoms 2 region c1
region s1 sphere 3 4.5 0 1.1
create_atoms 3 region s1
";

#[test]
fn hex_lattice_regions_and_singles_match_lmp() {
    let (ours, snap) = compare_atoms(HEX_2D);
    assert!(
        ours.engine.world.atoms.len() > 30,
        "deck should create a fair number of atoms"
    );
    assert_same_atoms(&ours, &snap);
    compare_info(HEX_2D, &ours);
}

/// Sites on the upper periodic faces must not be created twice; a fixed axis keeps them.
#[test]
fn create_atoms_box_periodic_faces_match_lmp() {
    for boundary in ["p p p", "f p p", "p f p"] {
        let deck = format!(
            "units si\ndimension 2\natom_style sphere\nboundary {boundary}\nlattice sq 0.01\n\
             region box block 0 8 0 5 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box\n"
        );
        let (ours, snap) = compare_atoms(&deck);
        assert_same_atoms(&ours, &snap);
        compare_info(&deck, &ours);
    }
}

#[test]
fn rotated_fcc_with_origin_lj_units_matches_lmp() {
    let deck = "\
units lj
dimension 3
atom_style sphere
boundary p p f
lattice fcc 0.8442 orient x 1 1 0 orient y -1 1 0 orient z 0 0 1 origin 0.1 0.2 0.3
region box block 0 3 0 3 0 2
create_box 2 box
create_atoms 1 box basis 2 2
region out sphere 1.5 1.5 1 1 side out
group outside region out
";
    let (ours, snap) = compare_atoms(deck);
    assert_same_atoms(&ours, &snap);
    compare_info(deck, &ours);
}

#[test]
fn custom_skew_lattice_with_spacing_matches_lmp() {
    let deck = "\
units si
dimension 2
atom_style sphere
boundary p p p
lattice custom 0.005 a1 1 0 0 a2 0.5 0.8660254037844386 0 a3 0 0 1 basis 0 0 0 basis 0.3 0.5 0 spacing 1 0.8660254037844386 1
region box block 0 12 0 9 -1 1
create_box 2 box
region blob sphere 6 4 0 3.3
create_atoms 1 region blob basis 2 2
region band block INF INF 6.5 7.5 INF INF
create_atoms 2 region band
";
    let (ours, snap) = compare_atoms(deck);
    assert!(ours.engine.world.atoms.len() > 40);
    assert_same_atoms(&ours, &snap);
    compare_info(deck, &ours);
}

#[test]
fn hex_lj_reduced_density_matches_lmp() {
    let deck = "\
units lj
dimension 2
atom_style sphere
boundary p p p
lattice hex 0.7
region box block 0 6 0 4 -0.5 0.5
create_box 1 box
create_atoms 1 box
";
    let (ours, snap) = compare_atoms(deck);
    assert_eq!(ours.engine.world.atoms.len(), 48);
    assert_same_atoms(&ours, &snap);
    compare_info(deck, &ours);
}

/// `set` keywords apply left to right with LAMMPS's exact mass formulas; groups and
/// velocity set (lattice units by default, NULL, sum) match too.
#[test]
fn set_group_velocity_match_lmp() {
    let deck = format!(
        "{HEX_2D}\
set type 1 diameter 0.01 density 2500
set type 2 density 2500 diameter 0.004
set type 3 density/disc 1200
set atom 3*5 mass 0.5
region r2 block 2 4 0 6 INF INF
set region r2 diameter 0.006 density/disc 3000
group g1 type 1 2
group g2 id 1:20:3
group g3 subtract all g1
group g4 region r2
group g5 intersect g1 g4
group g6 union g2 g5
group g7 id <> 4 9
group g8 type != 1
set group g5 type 3
velocity g1 set 1 0.5 0
velocity g2 set NULL 2 0 sum yes units box
set atom 7 omega 0 0 30 vx 0.1
set atom 8 vy -0.25 omega 1 2 3
group g6 clear
group g7 delete
group g9 type 3
velocity g9 zero linear
"
    );
    let (ours, snap) = compare_atoms(&deck);
    assert_same_atoms(&ours, &snap);
    compare_info(&deck, &ours);
}

#[test]
fn ordering_errors_are_caught_in_check_mode() {
    let cases: &[(&str, &str, u32)] = &[
        ("units si\ncreate_atoms 1 single 0 0 0\n", "Create_atoms command before simulation box is defined", 1),
        (
            "units si\natom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 nobox\n",
            "Create_box region ID does not exist",
            14,
        ),
        ("units si\natom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\nunits lj\n", "Units command after simulation box is defined", 1),
        (
            "atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\nthermo_style custom step c_nope\n",
            "Could not find thermo custom compute ID",
            26,
        ),
        ("atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\nset type 1 mass 1\n", "Set command with no atoms existing", 1),
        ("region b block 0 1 0 EDGE 0 1\n", "Cannot use region INF or EDGE when box does not exist", 22),
        ("atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\ngroup g region zz\n", "Group region ID does not exist", 16),
        ("atom_style atomic\n", "Atom style atomic is not supported by lmp-rs yet", 12),
        ("units metal\n", "Units style metal is not supported by lmp-rs yet", 7),
        ("minimize 1e-4 1e-6 100 1000\n", "Command minimize is not supported by lmp-rs yet", 1),
        ("dimension 2\nlattice fcc 1.0\n", "Lattice style incompatible with simulation dimension", 9),
        (
            "atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\nset atom 1 density -2\n",
            "Invalid density in set command",
            20,
        ),
        (
            "atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 2 b\ncreate_atoms 3 single 0.5 0.5 0.5\n",
            "Invalid atom type in create_atoms command",
            14,
        ),
        ("timestep 1e-3x\n", "Expected floating point parameter instead of '1e-3x' in input script or data file", 10),
        ("atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\ncompute 1 all stress/atom nope\n", "Could not find compute stress/atom temperature ID", 27),
    ];
    for (deck, msg, col) in cases {
        let ours = run_ours(deck, true);
        let e = ours
            .error
            .unwrap_or_else(|| panic!("no error for deck:\n{deck}"));
        assert_eq!(&e.message, msg, "deck:\n{deck}");
        let span = e.span.expect("span");
        assert_eq!(
            span.line as usize,
            deck.lines().count(),
            "error line for deck:\n{deck}"
        );
        assert_eq!(span.col, *col, "error column for deck:\n{deck}");
    }
}

#[test]
fn unknown_command_gets_a_suggestion() {
    let ours = run_ours("creat_box 1 b\n", true);
    let e = ours.error.expect("error");
    assert!(
        e.message.starts_with("Unknown command: creat_box"),
        "{}",
        e.message
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `create_box`?"));
}

/// Each of these errors is also an error in lmp (the deck fails there too).
#[test]
fn lmp_agrees_these_decks_are_errors() {
    for deck in [
        "units si\ncreate_atoms 1 single 0 0 0\n",
        "region b block 0 1 0 EDGE 0 1\n",
        "dimension 2\nlattice fcc 1.0\n",
        "atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 2 b\ncreate_atoms 3 single 0.5 0.5 0.5\n",
    ] {
        let dir = tempdir();
        std::fs::write(dir.path().join("in.deck"), deck).expect("write");
        assert!(std::path::Path::new(LMP).exists(), "{LMP} missing");
        let st = std::process::Command::new(LMP)
            .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
            .current_dir(dir.path())
            .status()
            .expect("run lmp");
        assert!(!st.success(), "lmp accepted deck:\n{deck}");
        let ours = run_ours(deck, true);
        assert!(ours.error.is_some(), "we accepted deck:\n{deck}");
    }
}

/// `velocity create` (Park–Miller per atom ID, or per local atom with loop local),
/// momentum zeroing and the rescale to T, bit-identical with lmp.
#[test]
fn velocity_create_matches_lmp() {
    let base = "\
units si
dimension DIM
atom_style sphere
boundary p p p
lattice LAT 0.01
region box block 0 5 0 4 ZLO ZHI
create_box 2 box
create_atoms 1 box
set type 1 diameter 0.008 density 2500
set atom 1*7 type 2 diameter 0.006
group g2 type 2
";
    for (dim, lat, zlo, zhi) in [("2", "hex", "-0.5", "0.5"), ("3", "fcc", "0", "2")] {
        let setup = base
            .replace("DIM", dim)
            .replace("LAT", lat)
            .replace("ZLO", zlo)
            .replace("ZHI", zhi);
        for extra in [
            "velocity all create 300 4928459\n",
            "velocity all create 1e-3 87287 dist gaussian\n",
            "velocity g2 create 5 12345 mom no loop local\n",
            "velocity all set 0.1 0 0 units box\nvelocity g2 create 2 777 sum yes dist gaussian\n",
        ] {
            let deck = format!("{setup}{extra}");
            let (ours, snap) = compare_atoms(&deck);
            assert_same_atoms(&ours, &snap);
        }
    }
}

/// `set ... type/fraction` seeds a Park–Miller generator from (seed, x) per atom.
#[test]
fn set_type_fraction_matches_lmp() {
    let deck = format!(
        "{HEX_2D}set type 1 type/fraction 2 0.3 12345\nregion r2 block 2 4 0 6 INF INF\n\
         set region r2 type/fraction 3 0.5 999\nset group all type/fraction 1 0.05 7\n"
    );
    let (ours, snap) = compare_atoms(&deck);
    assert_same_atoms(&ours, &snap);
    compare_info(&deck, &ours);
}

#[test]
fn union_and_intersect_regions_match_lmp() {
    let deck = "\
units si
dimension 2
atom_style sphere
boundary p p p
lattice sq 0.01
region box block 0 12 0 10 -0.5 0.5
create_box 3 box
region a sphere 3 3 0 2.2
region b block 6 9 1 4 INF INF
region c sphere 8 7 0 2.5
region hole sphere 8 7 0 1.2 side out
region u union 2 a b
region i intersect 2 c hole
region o union 2 a c side out
create_atoms 1 region u
create_atoms 2 region i
group outside region o
set group outside type 3
region ring sphere 6 5 0 3 side out
create_atoms 2 region ring
";
    let (ours, snap) = compare_atoms(deck);
    assert!(ours.engine.world.atoms.len() > 30);
    assert_same_atoms(&ours, &snap);
    compare_info(deck, &ours);
}

/// write_data (with its init-time periodic wrap), then read_data of that file, against
/// lmp's files and atoms.
#[test]
fn write_data_and_read_data_match_lmp() {
    let theirs = tempdir();
    let mine = tempdir();
    let deck = |dir: &std::path::Path| {
        let out = path_str(dir, "out.data");
        let back = path_str(dir, "back.data");
        format!(
            "units si\ndimension 2\natom_style sphere\nboundary p f p\nlattice hex 0.01\n\
             region box block 0 4 0 3 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 box\n\
             set atom 3*5 type 2 diameter 0.004 density 1000\nset atom 7 density/disc 300\n\
             velocity all set 0.1 0.2 0 units box\nset atom 2 omega 0 0 5\nset atom 4 x -0.001\n\
             write_data {out}\nclear\nunits si\ndimension 2\natom_style sphere\nboundary p f p\n\
             read_data {out}\nwrite_data {back} noinit\n"
        )
    };
    let log = run_lmp(theirs.path(), &deck(theirs.path()));
    let ours = run_ours(&deck(mine.path()), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    for f in ["out.data", "back.data"] {
        let t = std::fs::read_to_string(theirs.path().join(f)).unwrap();
        let o = std::fs::read_to_string(mine.path().join(f)).unwrap();
        assert_eq!(o, t, "{f}");
    }
    let pick = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| {
                l.starts_with("Reading data")
                    || l.starts_with("  orthogonal box")
                    || l.starts_with("  reading")
                    || l.ends_with(" atoms") && l.starts_with("  ")
                    || l.ends_with(" velocities")
                    || l.starts_with("System init")
            })
            .map(String::from)
            .collect()
    };
    assert_eq!(pick(&ours.screen), pick(&log));
}

/// `processors`: a count of 0 means "any", like `*` (LAMMPS's Comm::set_processors reads
/// it so), and a negative count is illegal, in lmp and in lmp-rs alike.
#[test]
fn processors_zero_means_any_as_in_lmp() {
    for (line, accepted) in [
        ("processors * * 0", true),
        ("processors 0 1 *", true),
        ("processors * * -1", false),
    ] {
        let deck = format!(
            "units lj\natom_style sphere\n{line}\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n"
        );
        let dir = util::tempdir();
        std::fs::write(dir.path().join("in.p"), &deck).expect("deck");
        for program in [crate::support::LMP, crate::support::LMP_RS] {
            let out = std::process::Command::new(program)
                .args(["-in", "in.p", "-log", "none"])
                .current_dir(dir.path())
                .output()
                .expect("runs");
            let text = String::from_utf8_lossy(&out.stdout).to_string()
                + &String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.success(),
                accepted,
                "{program} on {line}: {text}"
            );
            if !accepted {
                assert!(
                    text.contains("Illegal processors command"),
                    "{program}: {text}"
                );
            }
        }
    }
}
