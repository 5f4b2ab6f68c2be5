//! No input makes the engine panic: random decks built from real and broken commands
//! must end in Ok or a Diagnostic, in both run and check mode.

use crate::support::engine as util;

use proptest::prelude::*;

const LINES: &[&str] = &[
    "units si",
    "units lj",
    "units bogus",
    "dimension 2",
    "dimension 3",
    "dimension 7",
    "boundary p p p",
    "boundary p f p",
    "boundary pf p p",
    "boundary x",
    "atom_style sphere",
    "atom_style atomic",
    "atom_modify map array sort 0 0",
    "atom_modify sort -1",
    "comm_modify vel yes cutoff 0.01",
    "newton off",
    "newton on off",
    "timestep 1e-6",
    "timestep nan",
    "lattice hex 0.01",
    "lattice sq 0.01 origin 0.5 0.5 0",
    "lattice fcc 0.8442",
    "lattice custom 1 a1 1 0 0 a2 0 0 0",
    "lattice custom 0.01 basis 0 0 0 basis 0.5 0.5 0",
    "lattice none 0",
    "lattice sq 1 orient x 1 1 0 orient y 1 1 0",
    "region box block 0 10 0 10 -0.5 0.5",
    "region box block 0 10 0 10 -0.5 0.5 units box",
    "region s sphere 5 5 0 2 side out",
    "region c cylinder z 5 5 2 INF EDGE",
    "region e block EDGE EDGE INF INF 0 1",
    "region box delete",
    "region z block 1 0 0 1 0 1",
    "create_box 2 box",
    "create_box 0 box",
    "create_box 2 s",
    "create_atoms 1 box",
    "create_atoms 2 region s",
    "create_atoms 1 region c basis 1 2",
    "create_atoms 1 single 1 1 0",
    "create_atoms 3 box",
    "create_atoms 1 single 1e30 1e30 0 units box remap yes",
    "set type 1 diameter 0.01 density 2500",
    "set type 1*2 density/disc 10 mass 0",
    "set atom * vx 1 vy v_nope",
    "set region s omega 1 2",
    "set group all type 9",
    "set type 5 mass 1",
    "group g1 type 1",
    "group g2 id 1:10:2 20",
    "group g3 id <> 5",
    "group g4 subtract all g1",
    "group g1 delete",
    "group all clear",
    "group g5 region nowhere",
    "velocity all set 1 0 0",
    "velocity all create 300 1234 dist gaussian",
    "velocity all create 0 -1",
    "velocity g1 zero linear",
    "velocity all set NULL NULL 1",
    "compute k all ke",
    "compute s all stress/atom NULL",
    "compute r all reduce sum c_s[*] c_k",
    "compute r2 all reduce ave c_s[9]",
    "compute p all pressure NULL",
    "compute pa all property/atom id radius",
    "compute c all contact/atom",
    "compute x all frobnicate",
    "uncompute k",
    "thermo 0",
    "thermo -5",
    "thermo_style custom step temp ke press c_k c_r[1] c_p[*] pxy",
    "thermo_style custom step c_nope[2]",
    "thermo_style one",
    "thermo_modify format float %.17g norm yes",
    "thermo_modify format line \"%d %g\"",
    "thermo_modify format 99 %d",
    "thermo_modify format int %s",
    "dump d all custom 1 /dev/null id type x y c_s[1] c_pa[*]",
    "dump d2 all atom 0 /dev/null",
    "dump_modify d sort id format float %.3e",
    "dump_modify nope every 2",
    "undump d",
    "write_dump all custom /dev/null id x modify sort id",
    "reset_timestep 5",
    "reset_timestep -1",
    "run 0",
    "run 3",
    "run 2 pre no post no",
    "run 10 upto",
    "run 1 start 100",
    "pair_style granular",
    "fix 1 all nve/sphere",
    "frobnicate 1 2",
    "compute ts all temp/sphere dof rotate",
    "compute ts2 all temp/sphere bias x",
    "thermo_modify temp ts",
    "thermo_modify temp k",
    "compute_modify ts extra/dof 7 dynamic/dof yes",
    "compute_modify nope extra 1",
    "region u union 2 s c",
    "region i intersect 3 s c nope",
    "region u2 union 1 s",
    "set type 1 type/fraction 2 0.5 42",
    "set type 1 type/fraction 9 2 -1",
    "velocity all create 1 99 loop local mom no",
    "processors 2 1 1",
    "processors * * *",
    "thermo_style custom step c_r[*] c_s[*] c_pa[2*]",
    "dump d3 all custom 1 /dev/null id c_s[*] c_pa[*]",
    "thermo_modify lost warn",
    "timestep 1e-4",
    "variable t equal step*0.01",
    "region p plane 0 0 0 0 0 1 rotate v_t 0 0 0 0 0 1",
    "region mv block 0 1 0 1 0 1 move v_t NULL v_nope",
    "fix wr all wall/gran/region hooke 1 NULL 1 NULL 0.5 0 region p",
    "fix wr2 all wall/gran/region granular hertz 1 1 tangential linear_history 1 0.5 0.5 region mv",
    "delete_atoms overlap 0.1 all all",
    "delete_atoms region s compress no",
    "displace_atoms all random 0.1 0.1 0.1 5",
    "displace_atoms all rotate 0 0 0 0 0 1 45",
    "balance 1.0 shift x 5 1.1",
    "",
];

fn deck() -> impl Strategy<Value = String> {
    proptest::collection::vec(0..LINES.len(), 1..40).prop_map(|idx| {
        idx.into_iter()
            .map(|i| LINES[i])
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn random_decks_never_panic(d in deck(), dry in any::<bool>()) {
        let _ = util::run_ours_all(&d, dry);
    }
}

// A fixed prefix that builds a valid world, then random commands: exercises the
// commands past their "before box" checks.
proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn random_commands_on_a_world_never_panic(d in deck(), dry in any::<bool>()) {
        let prefix = "units si\ndimension 2\natom_style sphere\nlattice hex 0.01\n\
                      region box block 0 10 0 10 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 box\n";
        let _ = util::run_ours_all(&format!("{prefix}{d}"), dry);
    }
}

// ---- engine faults, critical timestep, invalid physical input ----

const PAIR3: &str = "units si
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
region box block 0 0.1 0 0.1 -0.001 0.001 units box
create_box 1 box
create_atoms 1 single 0.05 0.05 0 units box
create_atoms 1 single 0.0595 0.05 0 units box
create_atoms 1 single 0.069 0.05 0 units box
set type 1 diameter 0.01 density 2500
pair_style gran/hooke 1e3 NULL 0 NULL 0 0
pair_coeff * *
fix 1 all nve/sphere
fix 2 all enforce2d
";

/// m* = m/2 with m = 2500·(4/3)π·0.005³; Hooke bound 2·sqrt(m*/kn), kn = 1e3.
fn hooke_bound() -> f64 {
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.005f64.powi(3);
    2.0 * (0.5 * m / 1e3).sqrt()
}

#[test]
fn critical_timestep_api_matches_the_closed_form() {
    use lmp_rs::engine::physics::contact::stability::{critical_timestep, ContactLaw};
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.005f64.powi(3);
    let dt = critical_timestep(ContactLaw::Hooke { kn: 1e3 }, 0.5 * m, 0.0);
    assert!((dt - hooke_bound()).abs() <= 1e-15 * dt, "{dt}");
}

#[test]
fn timestep_above_the_safe_fraction_warns_once() {
    let bound = hooke_bound();
    let warn = "WARNING: Timestep";
    // 0.05 of the bound: below the 0.1 safe fraction, no warning
    let ours = util::run_ours(&format!("{PAIR3}timestep {}\nrun 1\n", 0.05 * bound), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert!(!ours.screen.contains(warn), "{}", ours.screen);
    // 0.5 of the bound: warned once, with the estimate and the law
    let ours = util::run_ours(
        &format!("{PAIR3}timestep {}\nrun 1\nrun 1\n", 0.5 * bound),
        false,
    );
    assert!(ours.error.is_none(), "{:?}", ours.error);
    assert_eq!(ours.screen.matches(warn).count(), 1, "{}", ours.screen);
    let line = ours.screen.lines().find(|l| l.contains(warn)).unwrap();
    assert!(
        line.contains("is 0.5x the estimated critical timestep"),
        "{line}"
    );
    assert!(line.contains("hooke, types 1-1"), "{line}");
}

fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_lmp-rs"))
}

#[test]
fn non_finite_state_stops_the_run_naming_step_atom_and_cause() {
    let dir = util::tempdir();
    // two atoms at the same place: the contact normal is 0/0 from the first force pass
    let deck = format!(
        "{PAIR3}create_atoms 1 single 0.05 0.05 0 units box\nset atom 4 diameter 0.01 density 2500\ntimestep 1e-5\nthermo 10\n\
         dump d all custom 5 dump.out id x y vx\nrun 2000\n"
    );
    std::fs::write(dir.path().join("in.nan"), deck).unwrap();
    let out = bin()
        .args(["-in", "in.nan", "-log", "log.nan"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("Non-finite"), "{err}");
    assert!(err.contains("of atom "), "{err}");
    assert!(
        err.contains("Non-finite force of atom 1 at step 0 "),
        "{err}"
    );
    assert!(err.contains("overlapping"), "{err}");
    assert!(err.contains("in.nan:21:1"), "{err}");
    // the log has the error; no snapshot of NaN was dumped
    let log = std::fs::read_to_string(dir.path().join("log.nan")).unwrap();
    assert!(log.contains("ERROR: Non-finite force"), "{log}");
    let dump = std::fs::read_to_string(dir.path().join("dump.out")).unwrap_or_default();
    assert!(!dump.contains("nan"), "{dump}");
}

#[test]
fn lost_atoms_name_their_ids_and_the_timestep_cause() {
    let deck = format!(
        "{}timestep {}\nthermo 100\nthermo_modify lost error\nvelocity all set 0 0 0\nset atom 3 vy 400\nrun 300\n",
        PAIR3.replace("boundary p p p", "boundary p f p"),
        2.0 * hooke_bound()
    );
    let ours = util::run_ours(&deck, false);
    let e = ours.error.expect("lost atoms must stop the run");
    let m = &e.message;
    assert!(m.starts_with("Lost atoms: original 3 current "), "{m}");
    assert!(
        m.contains(" left the box by step 100; likely cause: the timestep "),
        "{m}"
    );
    assert!(m.contains(" is 2x the estimated critical timestep "), "{m}");
}

#[test]
fn invalid_physical_input_is_an_error_at_the_word() {
    let base = PAIR3.replace(
        "pair_style gran/hooke 1e3 NULL 0 NULL 0 0\npair_coeff * *\n",
        "pair_style granular\n",
    );
    let cases = [
        ("pair_coeff * * hertz/material 1e7 0.5 0.7 tangential linear_nohistory 1 0.3", "0.7", "Poisson's ratio 0.7 must lie in (-1, 0.5]"),
        ("pair_coeff * * hertz/material 1e7 0.5 -1 tangential linear_nohistory 1 0.3", "-1", "Poisson's ratio -1"),
        ("pair_coeff * * hertz/material -1e7 0.5 0.3 tangential linear_nohistory 1 0.3", "-1e7", "Young's modulus E -1e7 must be > 0"),
        ("pair_coeff * * hertz/material 1e7 1.5 0.3 damping tsuji tangential linear_nohistory 1 0.3", "1.5", "restitution coefficient (damping tsuji) 1.5 must lie in [0, 1]"),
        ("pair_coeff * * hooke 1e3 0.5 tangential linear_history NULL 1 -0.3", "-0.3", "friction coefficient -0.3 must be >= 0"),
        ("fix w all wall/gran granular hertz/material 1e7 0.5 0.6 tangential mindlin NULL 1 0.3 yplane 0 NULL", "0.6", "Poisson's ratio 0.6"),
        ("set atom 1 density 0", "0", "Invalid density"),
        ("set atom 1 mass -1", "-1", "Invalid mass"),
        ("set atom 1 diameter -0.01", "-0.01", "Invalid diameter"),
        ("set atom 1 vx 1e999", "1e999", "out of range"),
    ];
    for (line, word, want) in cases {
        let deck = format!("{base}{line}\n");
        let ours = util::run_ours(&deck, false);
        let e = ours.error.unwrap_or_else(|| panic!("{line}: accepted"));
        assert!(e.message.contains(want), "{line}: {}", e.message);
        let sp = e.span.expect("span");
        let lineno = deck.lines().count() as u32;
        assert_eq!(sp.line, lineno, "{line}");
        let col = line.find(&format!(" {word}")).unwrap() as u32 + 2;
        assert_eq!(sp.col, col, "{line}: {}", e.message);
    }
}
