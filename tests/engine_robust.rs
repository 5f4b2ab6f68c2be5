//! No input makes the engine panic: random decks built from real and broken commands
//! must end in Ok or a Diagnostic, in both run and check mode.

#[path = "engine_util.rs"]
mod util;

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
