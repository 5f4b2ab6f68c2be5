//! Regions as walls and the atom-editing commands: closed forms for displace_atoms and
//! delete_atoms, and the refusals and errors of fix wall/gran/region (the comparisons
//! with lmp are the golden cases `region_*`, tests/golden.rs).

use crate::support::engine as util;

const BOX: &str = "units lj\natom_style sphere\nboundary f f f\n\
    region b block 0 10 0 10 0 10 units box\ncreate_box 1 b\n";

fn atoms(o: &util::Ours) -> Vec<(i64, [f64; 3])> {
    let a = &o.engine.world.atoms;
    let mut v: Vec<(i64, [f64; 3])> = (0..a.len()).map(|i| (a.tag[i], a.x[i])).collect();
    v.sort_by_key(|p| p.0);
    v
}

fn ok(deck: &str) -> util::Ours {
    let o = util::run_ours(deck, false);
    assert!(o.error.is_none(), "{:?}\n{}", o.error, o.screen);
    o
}

fn err(deck: &str) -> String {
    let o = util::run_ours(deck, false);
    o.error.expect("the deck should fail").message
}

#[test]
fn displace_atoms_rotate_ramp_and_move_closed_forms() {
    let o = ok(&format!(
        "{BOX}create_atoms 1 single 7 5 1 units box\ncreate_atoms 1 single 5 5 9 units box\n\
         displace_atoms all rotate 5 5 0 0 0 1 90 units box\n\
         displace_atoms all ramp y 0 1 z 1 9 units box\n\
         lattice sc 0.125\ndisplace_atoms all move 0.5 0 0\n"
    ));
    let a = atoms(&o);
    // (7,5) turned 90° about (5,5) is (5,7); ramp adds 0 at z 1 and 1 at z 9; lattice 2
    let want = [[6.0, 7.0, 1.0], [6.0, 6.0, 9.0]];
    for (k, w) in want.iter().enumerate() {
        for d in 0..3 {
            assert!((a[k].1[d] - w[d]).abs() < 1e-12, "atom {k}: {:?}", a[k].1);
        }
    }
    assert!(o.screen.contains("Displacing atoms ..."));
}

#[test]
fn delete_atoms_overlap_follows_lammps_order_and_compresses_ids() {
    let o = ok(&format!(
        "{BOX}create_atoms 1 single 2 2 2 units box\ncreate_atoms 1 single 2.3 2 2 units box\n\
         create_atoms 1 single 6 6 6 units box\ncreate_atoms 1 single 2 2.2 2.1 units box\n\
         pair_style gran/hooke 1000 NULL 10 NULL 0.5 0\npair_coeff * *\n\
         delete_atoms overlap 0.5 all all\n"
    ));
    // LAMMPS's rule in local order: 1 goes (2 overlaps it), 2 goes (4 overlaps it and is
    // not yet deleted), 4 stays (its partners are gone); the last atom is copied into
    // each hole, so the order is 4, 3 and compress numbers them 1, 2
    assert!(
        o.screen.contains("Deleted 2 atoms, new total = 2"),
        "{}",
        o.screen
    );
    let a = atoms(&o);
    assert_eq!(a.len(), 2);
    assert_eq!((a[0].0, a[0].1), (1, [2.0, 2.2, 2.1]));
    assert_eq!((a[1].0, a[1].1), (2, [6.0, 6.0, 6.0]));
}

#[test]
fn delete_atoms_region_follows_a_rotated_region_and_compress_no_keeps_ids() {
    // variables need the interpreter: run the binary
    let dir = std::env::temp_dir().join(format!("lmp-rs-regions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let deck = format!(
        "{BOX}create_atoms 1 single 5 8 5 units box\ncreate_atoms 1 single 8 5 5 units box\n\
         variable t equal PI/2\n\
         region r block 7 9 4 6 INF INF units box rotate v_t 5 5 0 0 0 1\n\
         delete_atoms region r compress no\n\
         write_dump all custom left.dump id x y z\n"
    );
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
        .args(["-in", "in.deck", "-log", "none"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let screen = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{screen}");
    assert!(
        screen.contains("Deleted 1 atoms, new total = 1"),
        "{screen}"
    );
    // the block around (8,5) turned 90° about (5,5) covers (5,8): atom 2 is left
    let dump = std::fs::read_to_string(dir.join("left.dump")).unwrap();
    let last = dump.lines().last().unwrap();
    assert_eq!(last.split_whitespace().next(), Some("2"), "{dump}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wall_gran_region_refusals_and_errors() {
    let pre = format!(
        "{BOX}create_atoms 1 single 5 5 5 units box\n\
         region s sphere 5 5 5 4 units box\nregion u union 2 s b\n"
    );
    let m = err(&format!(
        "{pre}fix w all wall/gran/region hooke 1 NULL 1 NULL 0.5 0 region nope\n"
    ));
    assert!(
        m.contains("Region ID for fix wall/gran/region does not exist"),
        "{m}"
    );
    let m = err(&format!(
        "{pre}fix w all wall/gran/region hooke 1 NULL 1 NULL 0.5 0 region u contacts\n"
    ));
    assert!(m.contains("not supported"), "{m}");
    let m = err(&format!(
        "{pre}fix w all wall/gran/region hooke 1 NULL 1 NULL 0.5 0 region s wiggle z 1 1\n"
    ));
    assert!(m.contains("Cannot wiggle or shear"), "{m}");
    let m = err(&format!(
        "{pre}region m sphere 5 5 5 4 units box move v_nox NULL NULL\n\
         fix 1 all nve/sphere\n\
         fix w all wall/gran/region hooke 1 NULL 1 NULL 0.5 0 region m\nrun 1\n"
    ));
    assert!(m.contains("Variable name for region does not exist"), "{m}");
    let m = err(&format!("{pre}delete_atoms porosity s 0.5 1\n"));
    assert!(m.contains("not supported"), "{m}");
    let m = err(&format!("{pre}delete_atoms overlap 0.5 all all\n"));
    assert!(m.contains("requires a pair style"), "{m}");
}

#[test]
fn balance_changes_nothing_on_one_process() {
    let deck = format!(
        "{BOX}create_atoms 1 single 5 5 5 units box\ncreate_atoms 1 single 3 4 5 units box\n"
    );
    let a = ok(&deck);
    let b = ok(&format!(
        "{deck}balance 1.1 shift xy 5 1.1\nfix 0 all balance 100 1.0 shift xy 5 1.1\n"
    ));
    assert!(b.screen.contains("Balancing ..."));
    assert_eq!(atoms(&a), atoms(&b));
    assert_eq!(b.engine.physics.fix_scalar("0"), Some(0.0));
}
