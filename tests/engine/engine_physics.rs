//! End-to-end checks that need the physics side (pair granular, fix nve/sphere,
//! enforce2d). They are ignored until `engine::physics` lands; run them with
//! `cargo test --test engine_physics -- --ignored`.

use crate::support::engine as util;

use util::*;

/// Three overlapping discs in a row plus a free one, static (`run 0`): per-atom stress
/// (pair + ke), contact counts, their reductions, and the thermo pressure.
fn overlap_deck(dump: &str, newton: &str) -> String {
    format!(
        "\
units si
dimension 2
atom_style sphere
boundary p p p
newton {newton}
comm_modify vel yes
atom_modify map array
region box block -0.05 0.05 -0.05 0.05 -0.001 0.001 units box
create_box 1 box
create_atoms 1 single -0.0095 0.0 0.0 units box
create_atoms 1 single 0.0 0.0005 0.0 units box
create_atoms 1 single 0.0093 -0.001 0.0 units box
create_atoms 1 single 0.03 0.03 0.0 units box
create_atoms 1 single 0.0 0.0099 0.0 units box
set type 1 diameter 0.01 density 2500
set atom 2 vx 0.5 vy -0.1 omega 0 0 7
set atom 4 vx -0.2
pair_style granular
pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.5
neighbor 0.002 bin
neigh_modify delay 0 every 1 check yes
timestep 1e-6
compute s all stress/atom NULL
compute sp all stress/atom NULL pair
compute ca all contact/atom
compute red all reduce sum c_s[1] c_s[2] c_s[4] c_ca
compute p all pressure NULL virial
thermo_style custom step press pxx pyy pxy c_red[1] c_red[2] c_red[3] c_red[4] c_p c_p[1] c_p[4]
thermo_modify format float %.17g
dump d all custom 1 {dump} id x y c_s[1] c_s[2] c_s[4] c_sp[1] c_sp[4] c_ca fx fy tqz
dump_modify d format float %.17g sort id
run 0
"
    )
}

fn compare_files(theirs: &std::path::Path, mine: &std::path::Path, name: &str) {
    let t = std::fs::read_to_string(theirs.join(name)).expect("lmp file");
    let o = std::fs::read_to_string(mine.join(name)).expect("our file");
    let (tl, ol): (Vec<&str>, Vec<&str>) = (t.lines().collect(), o.lines().collect());
    for (k, (x, y)) in tl.iter().zip(&ol).enumerate() {
        assert_eq!(y, x, "{name} line {k} differs");
    }
    assert_eq!(tl.len(), ol.len(), "{name} line count");
}

fn compare_run(deck_for: impl Fn(&str) -> String, files: &[&str]) {
    let theirs = tempdir();
    let mine = tempdir();
    let log = run_lmp(theirs.path(), &deck_for(files[0]));
    let ours = run_ours(&deck_for(&path_str(mine.path(), files[0])), false);
    if let Some(e) = &ours.error {
        panic!("our engine failed: {} at {:?}", e.message, e.span);
    }
    let a = thermo_block(&log);
    let b = thermo_block(&ours.screen);
    assert_eq!(b, a, "thermo block");
    for f in files {
        compare_files(theirs.path(), mine.path(), f);
    }
}

#[test]

fn stress_atom_and_contact_atom_on_static_overlaps_match_lmp_newton_on() {
    compare_run(|d| overlap_deck(d, "on"), &["s.dump"]);
}

#[test]

fn stress_atom_and_contact_atom_on_static_overlaps_match_lmp_newton_off() {
    compare_run(|d| overlap_deck(d, "off"), &["s.dump"]);
}

/// The reference §0 collision deck, 400 steps, dumped every 10 with %.17g.
fn collision_deck(dump: &str) -> String {
    format!(
        "\
units si
dimension 2
atom_style sphere
boundary p p p
newton off
comm_modify vel yes
atom_modify map array
region box block -0.05 0.05 -0.05 0.05 -0.001 0.001 units box
create_box 1 box
create_atoms 1 single -0.0051 0.0 0.0 units box
create_atoms 1 single  0.0051 0.0015 0.0 units box
set type 1 diameter 0.01 density 2500
set atom 1 vx 1.0 vy 0.0 omega 0 0 30
set atom 2 vx -1.0 vy 0.0 omega 0 0 -10
pair_style granular
pair_coeff * * hertz/material 1e7 0.8 0.3 damping tsuji tangential mindlin NULL 1.0 0.5
neighbor 0.002 bin
neigh_modify delay 0 every 1 check yes
timestep 1e-6
fix 1 all nve/sphere disc
fix 2 all enforce2d
compute ke all ke
compute rot all erotate/sphere
thermo 50
thermo_style custom step atoms ke c_ke c_rot press pxx pyy pxy
thermo_modify format float %.17g
dump d1 all custom 10 {dump} id type x y z vx vy vz omegaz fx fy tqz mass radius
dump_modify d1 format float %.17g sort id
run 250
run 150 pre no
"
    )
}

#[test]

fn two_disc_collision_run_matches_lmp() {
    compare_run(collision_deck, &["t1.dump"]);
}
