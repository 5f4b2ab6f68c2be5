//! `EvalContext` as the variable evaluator sees the engine: group functions, indexed atom
//! values (which need `atom_modify map`), thermo keywords and per-atom vectors, compared
//! with what lmp's immediate variables print for the same configuration.

use crate::support::engine as util;

use lmp_rs::script::vars::context::EvalContext;
use util::*;

const SETUP: &str = "\
units si
dimension 2
atom_style sphere
boundary p p p
atom_modify map array
lattice hex 0.01
region box block 0 6 0 4 -0.5 0.5
create_box 2 box
create_atoms 1 box
set type 1 diameter 0.009 density 2500
set atom 1*10 type 2
velocity all set 0.3 -0.2 0 units box
set atom 5 vx 1.5 omega 0 0 20
group g2 type 2
";

/// lmp prints `VAL <name> <value>` lines; returns them as (name, value).
fn lmp_values(queries: &[(&str, &str)]) -> Vec<(String, f64)> {
    let mut deck = SETUP.to_string();
    for (name, expr) in queries {
        deck.push_str(&format!("print \"VAL {name} $({expr}:%.17g)\"\n"));
    }
    let dir = tempdir();
    let log = run_lmp(dir.path(), &deck);
    log.lines()
        .filter_map(|l| l.strip_prefix("VAL "))
        .map(|l| {
            let mut it = l.split_whitespace();
            let n = it.next().unwrap_or("").to_string();
            let v: f64 = it.next().and_then(|t| t.parse().ok()).unwrap_or(f64::NAN);
            (n, v)
        })
        .collect()
}

#[test]
fn group_functions_and_atom_values_match_lmp() {
    let queries = [
        ("xcm", "xcm(g2,x)"),
        ("ycm", "xcm(all,y)"),
        ("vcm", "vcm(all,y)"),
        ("vcmx", "vcm(g2,x)"),
        ("fcm", "fcm(all,x)"),
        ("mass", "mass(g2)"),
        ("count", "count(all)"),
        ("ymax", "bound(all,ymax)"),
        ("xmin", "bound(g2,xmin)"),
        ("x3", "x[3]"),
        ("vx5", "vx[5]"),
        ("m2", "mass[2]"),
        ("type7", "type[7]"),
        ("lx", "lx"),
        ("vol", "vol"),
        ("step", "step"),
    ];
    let theirs = lmp_values(&queries);
    assert_eq!(theirs.len(), queries.len(), "lmp printed {theirs:?}");
    let mut ours = run_ours(SETUP, false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let e = &mut ours.engine;
    let mine: Vec<f64> = vec![
        e.group_function("xcm", "g2", &["x"]).unwrap(),
        e.group_function("xcm", "all", &["y"]).unwrap(),
        e.group_function("vcm", "all", &["y"]).unwrap(),
        e.group_function("vcm", "g2", &["x"]).unwrap(),
        e.group_function("fcm", "all", &["x"]).unwrap(),
        e.group_function("mass", "g2", &[]).unwrap(),
        e.group_function("count", "all", &[]).unwrap(),
        e.group_function("bound", "all", &["ymax"]).unwrap(),
        e.group_function("bound", "g2", &["xmin"]).unwrap(),
        e.atom_value("x", 3).unwrap(),
        e.atom_value("vx", 5).unwrap(),
        e.atom_value("mass", 2).unwrap(),
        e.atom_value("type", 7).unwrap(),
        e.thermo_keyword("lx").unwrap().unwrap(),
        e.thermo_keyword("vol").unwrap().unwrap(),
        e.thermo_keyword("step").unwrap().unwrap(),
    ];
    for ((name, t), m) in theirs.iter().zip(&mine) {
        assert_eq!(m.to_bits(), t.to_bits(), "{name}: ours {m:e} lmp {t:e}");
    }
}

#[test]
fn indexed_atom_values_need_an_atom_map() {
    let deck = SETUP.replace("atom_modify map array\n", "");
    let mut ours = run_ours(&deck, false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let err = ours.engine.atom_value("x", 3).unwrap_err();
    assert_eq!(
        err.message(),
        "Indexed per-atom vector x in variable formula without atom map"
    );
    // and lmp agrees that this is an error
    let dir = tempdir();
    std::fs::write(
        dir.path().join("in.deck"),
        format!("{deck}print \"$(x[3])\"\n"),
    )
    .unwrap();
    let st = std::process::Command::new(LMP)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .status()
        .expect("run lmp");
    assert!(!st.success());
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    assert!(log.contains("without atom map"), "{log}");
}

#[test]
fn per_atom_vectors_are_in_local_order() {
    let mut ours = run_ours(SETUP, false);
    let e = &mut ours.engine;
    let n = e.nlocal();
    assert_eq!(n, 48);
    let vx = e.per_atom("vx").unwrap().unwrap();
    assert_eq!(vx.len(), n);
    assert_eq!(vx[4], 1.5);
    assert_eq!(vx[0], 0.3);
    let ty = e.per_atom("type").unwrap().unwrap();
    assert_eq!(ty.iter().filter(|&&t| t == 2.0).count(), 10);
    assert!(e.per_atom("nonsense").is_none());
}

/// c_ID[i] of a per-atom vector and c_ID[i][j] of a per-atom array give atom i's value.
#[test]
fn indexed_per_atom_compute_values_match_lmp() {
    let extra = "compute pa all property/atom mass\ncompute s all stress/atom NULL\n\
                 dump d all custom 1 /dev/null id c_pa c_s[1] c_s[4]\nrun 0\n";
    let mut deck = format!("{SETUP}{extra}");
    for q in ["c_pa[3]", "c_s[5][1]", "c_s[7][4]"] {
        deck.push_str(&format!("print \"VAL {q} $({q}:%.17g)\"\n"));
    }
    let dir = tempdir();
    let log = run_lmp(dir.path(), &deck);
    let theirs: Vec<f64> = log
        .lines()
        .filter_map(|l| l.strip_prefix("VAL "))
        .filter_map(|l| l.split_whitespace().nth(1)?.parse().ok())
        .collect();
    assert_eq!(theirs.len(), 3, "{log}");
    let mut ours = run_ours(&format!("{SETUP}{extra}"), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let e = &mut ours.engine;
    let mine = [
        e.compute_global("pa", 3, 0).unwrap(),
        e.compute_global("s", 5, 1).unwrap(),
        e.compute_global("s", 7, 4).unwrap(),
    ];
    for (m, t) in mine.iter().zip(&theirs) {
        assert_eq!(m.to_bits(), t.to_bits(), "ours {m:e} lmp {t:e}");
    }
    assert!(e.compute_global("s", 5, 7).is_err());
}

/// sum/min/max/ave/trap/slope over a compute's global vector, is_defined, and the
/// per-atom masks, against lmp's values.
#[test]
fn special_functions_and_masks_match_lmp() {
    let extra = "compute r all reduce sum vx vy x y\nthermo_style custom step c_r[1]\nrun 0\n\
                 region left block INF 0.02 INF INF INF INF units box\n";
    let mut deck = format!("{SETUP}{extra}");
    let queries = [
        "sum(c_r)",
        "min(c_r)",
        "max(c_r)",
        "ave(c_r)",
        "trap(c_r)",
        "slope(c_r)",
        "is_defined(compute,r)",
        "is_defined(group,g2)",
        "is_defined(region,nope)",
    ];
    for (k, q) in queries.iter().enumerate() {
        deck.push_str(&format!("print \"VAL q{k} $({q}:%.17g)\"\n"));
    }
    deck.push_str("variable gm atom gmask(g2)*rmask(left)+2*grmask(all,left)\n");
    deck.push_str("compute gs all reduce sum v_gm\nthermo_style custom step c_gs\nthermo_modify format float %.17g\nrun 0\n");
    let dir = tempdir();
    let log = run_lmp(dir.path(), &deck);
    let theirs: Vec<f64> = log
        .lines()
        .filter_map(|l| l.strip_prefix("VAL "))
        .filter_map(|l| l.split_whitespace().nth(1)?.parse().ok())
        .collect();
    assert_eq!(theirs.len(), queries.len(), "{log}");
    let mut ours = run_ours(&format!("{SETUP}{extra}"), false);
    assert!(ours.error.is_none(), "{:?}", ours.error);
    let e = &mut ours.engine;
    for ((q, t), k) in queries.iter().zip(&theirs).zip(0..) {
        let (func, rest) = q.split_once('(').unwrap();
        let args: Vec<&str> = rest.trim_end_matches(')').split(',').collect();
        let m = e
            .special_function(func, &args)
            .unwrap_or_else(|err| panic!("{q}: {err}"));
        assert_eq!(m.to_bits(), t.to_bits(), "q{k} {q}: ours {m:e} lmp {t:e}");
    }
    // masks: the sum over atoms of the same atom-style expression
    let g = e.per_atom("gmask(g2)").unwrap().unwrap();
    let r = e.per_atom("rmask(left)").unwrap().unwrap();
    let gr = e.per_atom("grmask(all,left)").unwrap().unwrap();
    let mut total = 0.0;
    for i in 0..g.len() {
        total += g[i] * r[i] + 2.0 * gr[i];
    }
    let lmp_total = crate::support::thermo(&log)
        .iter()
        .rev()
        .flat_map(|b| b.rows.iter().rev())
        .find(|r| r[0] == 0.0)
        .expect("a thermo row of step 0")[1];
    assert_eq!(total, lmp_total);
    assert!(e.per_atom("gmask(nope)").unwrap().is_err());
    assert_eq!(e.run_window(), None, "no run window between runs");
}
