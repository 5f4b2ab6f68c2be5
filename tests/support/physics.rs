//! Test harness for the physics side: one description of a small system becomes both a
//! World built by hand (the setup side is another helper's) and a LAMMPS deck; the deck is
//! run with Debian's `lmp` into a temporary directory and its `%.17g` dump is compared with
//! the engine's state at the same steps.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command as Proc;

pub use super::command;
use lmp_rs::engine::physics::{ForceFlags, Physics};
use lmp_rs::engine::state::system::{Domain, Face, Units};
use lmp_rs::engine::state::world::World;

#[derive(Clone, Debug)]
pub struct Particle {
    pub type_: usize,
    pub x: [f64; 3],
    pub diameter: f64,
    pub density: f64,
    pub v: [f64; 3],
    pub omega: [f64; 3],
}

impl Particle {
    pub fn new(x: [f64; 3], diameter: f64, density: f64) -> Self {
        Particle {
            type_: 1,
            x,
            diameter,
            density,
            v: [0.0; 3],
            omega: [0.0; 3],
        }
    }
    pub fn vel(mut self, v: [f64; 3]) -> Self {
        self.v = v;
        self
    }
    pub fn spin(mut self, w: [f64; 3]) -> Self {
        self.omega = w;
        self
    }
    pub fn of_type(mut self, t: usize) -> Self {
        self.type_ = t;
        self
    }
}

#[derive(Clone, Debug)]
pub struct Case {
    pub name: String,
    pub dimension: usize,
    /// e.g. "p p p"
    pub boundary: String,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub ntypes: usize,
    pub newton: bool,
    /// `atom_modify sort N binsize` (None: LAMMPS default 1000 / half cutoff).
    pub sort: Option<(i64, f64)>,
    pub particles: Vec<Particle>,
    /// Groups by atom ID (IDs are 1-based creation order).
    pub groups: Vec<(String, Vec<usize>)>,
    /// pair_style, pair_coeff, neighbor, neigh_modify and fix lines, in deck order.
    pub physics: Vec<String>,
    pub dt: f64,
    pub steps: i64,
    pub dump_every: i64,
    /// Also compare the per-atom virial (dumped as `compute stress/atom NULL virial`).
    pub virial: bool,
    /// Also compare `compute contact/atom` (group all) with `Physics::contact_counts`.
    pub contacts: bool,
    /// Several `run` commands (steps, pre yes/no) instead of one `run steps`.
    pub runs: Vec<(i64, bool)>,
    /// A `lattice` line (style, scale) before the physics lines; sets the lattice spacing
    /// that `units lattice` (the fix move default) multiplies by.
    pub lattice: Option<(String, f64)>,
    /// Group of the contact/atom compute (default all).
    pub contacts_group: String,
    /// Physics lines issued after run k (index k) and before the next run.
    pub interludes: Vec<Vec<String>>,
    /// `comm_modify cutoff` (0: not given).
    pub comm_cutoff: f64,
    /// Also compare `compute coord/atom cutoff rc` (group all).
    pub coord: Option<f64>,
    /// Also compare `compute pair/local` rows (`cutoff radius` when true).
    pub pair_local: Option<bool>,
    /// Lines only for the LAMMPS deck, after the thermo settings (e.g. thermo_modify).
    pub deck_only: Vec<String>,
}

impl Case {
    pub fn new(name: &str, dimension: usize) -> Self {
        Case {
            name: name.into(),
            dimension,
            boundary: "p p p".into(),
            lo: [-0.05, -0.05, -0.001],
            hi: [0.05, 0.05, 0.001],
            ntypes: 1,
            newton: true,
            sort: None,
            particles: Vec::new(),
            groups: Vec::new(),
            physics: Vec::new(),
            dt: 1e-6,
            steps: 100,
            dump_every: 10,
            virial: false,
            contacts: false,
            runs: Vec::new(),
            lattice: None,
            contacts_group: "all".into(),
            interludes: Vec::new(),
            comm_cutoff: 0.0,
            coord: None,
            pair_local: None,
            deck_only: Vec::new(),
        }
    }

    pub fn segments(&self) -> Vec<(i64, bool)> {
        if self.runs.is_empty() {
            vec![(self.steps, true)]
        } else {
            self.runs.clone()
        }
    }

    pub fn deck(&self, dump: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "units si\ndimension {}\natom_style sphere",
            self.dimension
        );
        let _ = writeln!(s, "boundary {}", self.boundary);
        let _ = writeln!(s, "newton {}", if self.newton { "on" } else { "off" });
        if self.comm_cutoff > 0.0 {
            let _ = writeln!(s, "comm_modify vel yes cutoff {:e}", self.comm_cutoff);
        } else {
            let _ = writeln!(s, "comm_modify vel yes");
        }
        match self.sort {
            Some((n, b)) => {
                let _ = writeln!(s, "atom_modify map array sort {n} {b:e}");
            }
            None => {
                let _ = writeln!(s, "atom_modify map array");
            }
        }
        let _ = writeln!(
            s,
            "region box block {:e} {:e} {:e} {:e} {:e} {:e} units box",
            self.lo[0], self.hi[0], self.lo[1], self.hi[1], self.lo[2], self.hi[2]
        );
        let _ = writeln!(s, "create_box {} box", self.ntypes);
        for p in &self.particles {
            let _ = writeln!(
                s,
                "create_atoms {} single {:e} {:e} {:e} units box",
                p.type_, p.x[0], p.x[1], p.x[2]
            );
        }
        for (k, p) in self.particles.iter().enumerate() {
            let id = k + 1;
            let _ = writeln!(
                s,
                "set atom {id} diameter {:e} density {:e}",
                p.diameter, p.density
            );
            if self.dimension == 3 {
                let _ = writeln!(
                    s,
                    "set atom {id} vx {:e} vy {:e} vz {:e}",
                    p.v[0], p.v[1], p.v[2]
                );
                let _ = writeln!(
                    s,
                    "set atom {id} omega {:e} {:e} {:e}",
                    p.omega[0], p.omega[1], p.omega[2]
                );
            } else {
                let _ = writeln!(s, "set atom {id} vx {:e} vy {:e}", p.v[0], p.v[1]);
                let _ = writeln!(s, "set atom {id} omega 0 0 {:e}", p.omega[2]);
            }
        }
        for (g, ids) in &self.groups {
            let list: Vec<String> = ids.iter().map(|i| i.to_string()).collect();
            let _ = writeln!(s, "group {g} id {}", list.join(" "));
        }
        if let Some((style, a)) = &self.lattice {
            let _ = writeln!(s, "lattice {style} {a:e}");
        }
        for l in &self.physics {
            let _ = writeln!(s, "{l}");
        }
        let _ = writeln!(s, "timestep {:e}", self.dt);
        let mut cols = String::from("id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz");
        if self.virial {
            let _ = writeln!(s, "compute s all stress/atom NULL virial");
            cols.push_str(" c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6]");
        }
        if self.contacts {
            let _ = writeln!(s, "compute ca {} contact/atom", self.contacts_group);
            cols.push_str(" c_ca");
        }
        if let Some(rc) = self.coord {
            let _ = writeln!(s, "compute cn all coord/atom cutoff {rc:e}");
            cols.push_str(" c_cn");
        }
        let _ = writeln!(s, "dump d all custom {} {dump} {cols}", self.dump_every);
        if let Some(radius) = self.pair_local {
            let cut = if radius { " cutoff radius" } else { "" };
            let _ = writeln!(
                s,
                "compute pl all pair/local dist force fx fy fz p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12{cut}"
            );
            let cols: Vec<String> = (1..=17).map(|k| format!("c_pl[{k}]")).collect();
            let _ = writeln!(
                s,
                "dump dl all local {} dump.local {}",
                self.dump_every,
                cols.join(" ")
            );
            let _ = writeln!(s, "dump_modify dl format float %.17g");
        }
        let _ = writeln!(s, "dump_modify d format float %.17g sort id");
        if self.virial {
            // Global virial through the virial-only pressure tensor, full precision.
            let _ = writeln!(s, "compute p all pressure NULL virial");
            let _ = writeln!(
                s,
                "thermo_style custom step c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]"
            );
            let _ = writeln!(s, "thermo_modify format float %.17g");
            let _ = writeln!(s, "thermo {}", self.dump_every);
        } else {
            let _ = writeln!(s, "thermo {}", self.steps);
        }
        for l in &self.deck_only {
            let _ = writeln!(s, "{l}");
        }
        for (k, (n, pre)) in self.segments().into_iter().enumerate() {
            let _ = writeln!(s, "run {n}{}", if pre { "" } else { " pre no" });
            for l in self.interludes.get(k).into_iter().flatten() {
                let _ = writeln!(s, "{l}");
            }
        }
        s
    }

    /// The same system as a World built by hand, with the physics lines already handed to
    /// the engine.
    pub fn build(&self) -> (World, Physics) {
        let mut w = World::new();
        w.units = Units::si();
        w.dt = w.units.dt;
        w.dimension = self.dimension;
        let faces: Vec<Face> = self
            .boundary
            .split_whitespace()
            .map(|b| match b {
                "p" => Face::Periodic,
                "f" => Face::Fixed,
                "s" => Face::Shrink,
                _ => Face::ShrinkMin,
            })
            .collect();
        w.domain = Some(Domain {
            dimension: self.dimension,
            lo: self.lo,
            hi: self.hi,
            boundary: [[faces[0]; 2], [faces[1]; 2], [faces[2]; 2]],
        });
        w.ntypes = self.ntypes;
        w.newton_pair = self.newton;
        w.comm_vel = true;
        w.comm_cutoff = self.comm_cutoff;
        w.atom_map = true;
        if let Some((n, b)) = self.sort {
            w.sort_every = n;
            w.sort_binsize = b;
        }
        for (k, p) in self.particles.iter().enumerate() {
            // Same parse path as LAMMPS: the deck prints with {:e}, so round-trip it.
            let rt = |v: f64| format!("{v:e}").parse::<f64>().unwrap();
            w.atoms.push_default(
                (k + 1) as i64,
                p.type_,
                [rt(p.x[0]), rt(p.x[1]), rt(p.x[2])],
            );
            let r = 0.5 * rt(p.diameter);
            w.atoms.radius[k] = r;
            w.atoms.rmass[k] = 4.0 * std::f64::consts::PI / 3.0 * r * r * r * rt(p.density);
            w.atoms.v[k] = [
                rt(p.v[0]),
                rt(p.v[1]),
                if self.dimension == 3 { rt(p.v[2]) } else { 0.0 },
            ];
            w.atoms.omega[k] = if self.dimension == 3 {
                [rt(p.omega[0]), rt(p.omega[1]), rt(p.omega[2])]
            } else {
                [0.0, 0.0, rt(p.omega[2])]
            };
        }
        for (g, ids) in &self.groups {
            w.groups.push(g.clone());
            let bit = 1u32 << (w.groups.len() - 1);
            for &id in ids {
                w.atoms.mask[id - 1] |= bit;
            }
        }
        if let Some((style, a)) = &self.lattice {
            // sq/sq2/hex in 2-d, sc in 3-d: spacing a in x, hex has sqrt(3)·a in y.
            let y = if style == "hex" { 3f64.sqrt() * a } else { *a };
            w.lattice_spacing = [*a, y, *a];
        }
        let mut phys = Physics::new();
        for l in &self.physics {
            let c = command(l);
            match phys.command(&c, &mut w) {
                Ok(true) => {}
                Ok(false) => panic!("physics did not accept `{l}`"),
                Err(d) => panic!("`{l}`: {}", d.message),
            }
        }
        w.dt = format!("{:e}", self.dt).parse().unwrap();
        (w, phys)
    }
}

/// One dump frame: step → id → values (in dump column order after id).
pub type Frames = Vec<(i64, HashMap<i64, Vec<f64>>)>;

/// The frames of a `%.17g` dump (id first), read by `lmp_rs::io::read_dump`.
pub fn parse_dump(text: &str) -> Frames {
    super::frames(text)
        .into_iter()
        .map(|f| {
            let m = f
                .rows
                .iter()
                .map(|r| (r[0] as i64, r[1..].to_vec()))
                .collect();
            (f.timestep, m)
        })
        .collect()
}

/// `dump local` frames: step → rows (the first frame of a step), read by
/// `lmp_rs::io::read_dump`.
pub fn parse_local(text: &str) -> HashMap<i64, Vec<Vec<f64>>> {
    let mut out = HashMap::new();
    for f in super::frames(text) {
        out.entry(f.timestep).or_insert(f.rows);
    }
    out
}

/// Run the deck with Debian's lmp. Fails loudly when lmp is missing.
pub fn run_lammps(case: &Case) -> Frames {
    run_lammps_log(case).0
}

/// (frames, log text).
pub fn run_lammps_log(case: &Case) -> (Frames, String) {
    let dir = tempfile::tempdir().unwrap();
    let deck = case.deck("dump.out");
    // PHYSICS_WRITE_DECKS=dir keeps a copy of every generated deck (lammps_decks/physics).
    if let Ok(keep) = std::env::var("PHYSICS_WRITE_DECKS") {
        let _ = std::fs::create_dir_all(&keep);
        let _ = std::fs::write(Path::new(&keep).join(format!("in.{}", case.name)), &deck);
    }
    std::fs::write(dir.path().join("in.deck"), &deck).unwrap();
    let lmp = super::LMP;
    let out = Proc::new(lmp)
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir.path())
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run LAMMPS (`{lmp}`): {e}; the physics tests need Debian's lmp")
        });
    let log = std::fs::read_to_string(dir.path().join("log.lammps")).unwrap_or_default();
    assert!(
        out.status.success(),
        "lmp failed for {}:\n{deck}\n{log}",
        case.name
    );
    if std::env::var("PHYSICS_KEEP").is_ok() {
        let keep = Path::new("target").join(format!("physics-{}", case.name));
        let _ = std::fs::create_dir_all(&keep);
        let _ = std::fs::write(keep.join("in.deck"), &deck);
        let _ = std::fs::write(keep.join("log.lammps"), &log);
        let _ = std::fs::copy(dir.path().join("dump.out"), keep.join("dump.out"));
    }
    let local = dir.path().join("dump.local");
    if local.exists() {
        let _ = std::fs::copy(
            &local,
            std::env::temp_dir().join(format!("physics-{}.local", case.name)),
        );
    }
    (
        parse_dump(&std::fs::read_to_string(dir.path().join("dump.out")).unwrap()),
        log,
    )
}

/// Thermo rows `step c_p[1..6]` of a log (runs with `virial`), read by
/// `lmp_rs::io::read_log` (through `support::thermo`, which also sees `run N pre no` tables).
pub fn parse_thermo(log: &str) -> HashMap<i64, Vec<f64>> {
    let mut m = HashMap::new();
    for b in super::thermo(log) {
        if b.columns.len() < 2 || b.columns[0] != "Step" || b.columns[1] != "c_p[1]" {
            continue;
        }
        for v in b.rows.iter().filter(|v| v.len() == 7) {
            // A run boundary prints the step twice; the first row is the end of the run.
            m.entry(v[0] as i64).or_insert_with(|| v[1..].to_vec());
        }
    }
    m
}

/// The engine's virial-only pressure tensor (LAMMPS `compute pressure NULL virial`).
pub fn pressure_vector(w: &World, phys: &Physics) -> Vec<f64> {
    let d = w.domain.as_ref().unwrap();
    let vir = phys.virial_global();
    if w.dimension == 3 {
        let inv = 1.0 / (d.len(0) * d.len(1) * d.len(2));
        vir.iter().map(|v| v * inv * w.units.nktv2p).collect()
    } else {
        let inv = 1.0 / (d.len(0) * d.len(1));
        let f = |k: usize| vir[k] * inv * w.units.nktv2p;
        vec![f(0), f(1), 0.0, f(3), 0.0, 0.0]
    }
}

/// An integer after `key` in the last run summary of a log.
pub fn log_value(log: &str, key: &str) -> Option<u64> {
    log.lines()
        .rev()
        .find_map(|l| l.strip_prefix(key)?.trim().parse().ok())
}

/// The engine's values in dump column order, by tag.
pub fn snapshot(w: &World, phys: &Physics, virial: bool) -> HashMap<i64, Vec<f64>> {
    snapshot_with(w, phys, virial, false)
}

pub fn snapshot_with(
    w: &World,
    phys: &Physics,
    virial: bool,
    contacts: bool,
) -> HashMap<i64, Vec<f64>> {
    snapshot_group(w, phys, virial, contacts, "all", None)
}

pub fn snapshot_group(
    w: &World,
    phys: &Physics,
    virial: bool,
    contacts: bool,
    group: &str,
    coord_rc: Option<f64>,
) -> HashMap<i64, Vec<f64>> {
    let a = &w.atoms;
    let mut m = HashMap::new();
    let vat = phys.virial_atom();
    let coord = coord_rc.map(|rc| phys.coord_counts(w, rc, 1, 1).expect("coord/atom").0);
    let counts = if contacts {
        phys.contact_counts(w, w.group_bit(group).expect("contact group"))
    } else {
        Vec::new()
    };
    for i in 0..a.len() {
        let mut v = Vec::new();
        v.extend_from_slice(&a.x[i]);
        v.extend_from_slice(&a.v[i]);
        v.extend_from_slice(&a.omega[i]);
        v.extend_from_slice(&a.f[i]);
        v.extend_from_slice(&a.torque[i]);
        if virial {
            for k in 0..6 {
                v.push(-vat.get(i).map(|r| r[k]).unwrap_or(f64::NAN));
            }
        }
        if contacts {
            v.push(counts[i]);
        }
        if let Some(cn) = &coord {
            v.push(cn[i]);
        }
        m.insert(a.tag[i], v);
    }
    m
}

/// Result of a comparison: the worst relative deviation and where it was.
#[derive(Debug, Default)]
pub struct Deviation {
    pub max_rel: f64,
    pub where_: String,
    pub compared: usize,
    pub identical: usize,
}

/// Relative deviation with a floor: |a-b| / max(|a|,|b|, floor·scale) per column, where
/// scale is the column's largest magnitude in the frame (so values that are zero up to
/// roundoff do not dominate).
pub fn compare_frame(
    step: i64,
    lmp: &HashMap<i64, Vec<f64>>,
    ours: &HashMap<i64, Vec<f64>>,
    dev: &mut Deviation,
) {
    assert_eq!(lmp.len(), ours.len(), "atom count differs at step {step}");
    let ncol = lmp.values().next().map(|v| v.len()).unwrap_or(0);
    let mut scale = vec![0.0f64; ncol];
    for v in lmp.values() {
        for (c, x) in v.iter().enumerate() {
            scale[c] = scale[c].max(x.abs());
        }
    }
    const NAMES: [&str; 22] = [
        "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tqx", "tqy", "tqz",
        "s1", "s2", "s3", "s4", "s5", "s6", "c_ca",
    ];
    for (id, lv) in lmp {
        let ov = ours
            .get(id)
            .unwrap_or_else(|| panic!("atom {id} missing at step {step}"));
        for c in 0..ncol {
            let (a, b) = (lv[c], ov[c]);
            dev.compared += 1;
            let name = if c < 15 {
                NAMES[c].to_string()
            } else {
                format!("extra column {c} (virial/c_ca/c_cn)")
            };
            if a == b || (a == 0.0 && b == 0.0) {
                dev.identical += 1;
                continue;
            }
            let den = a.abs().max(b.abs()).max(1e-9 * scale[c]);
            let rel = if den > 0.0 { (a - b).abs() / den } else { 0.0 };
            let rel = if rel.is_nan() { f64::INFINITY } else { rel };
            if rel > dev.max_rel {
                dev.max_rel = rel;
                dev.where_ = format!("step {step} atom {id} {name}: lmp {a:e} ours {b:e}");
            }
        }
    }
}

/// Run both and compare at every dump step.
pub fn run_and_compare(case: &Case) -> Deviation {
    let (frames, log) = run_lammps_log(case);
    let (mut w, mut phys) = case.build();
    let flags = ForceFlags {
        virial_global: case.virial,
        virial_atom: case.virial,
    };
    let mut dev = Deviation::default();
    let mut fi = frames.iter().peekable();
    let thermo = parse_thermo(&log);
    let local = case.pair_local.map(|_| {
        let f = std::env::temp_dir().join(format!("physics-{}.local", case.name));
        let l = parse_local(&std::fs::read_to_string(&f).expect("dump.local"));
        let _ = std::fs::remove_file(f);
        l
    });
    let compare_local = |step: i64, w: &World, phys: &Physics, dev: &mut Deviation| {
        let (Some(local), Some(radius)) = (&local, case.pair_local) else {
            return;
        };
        let Some(rows) = local.get(&step) else { return };
        let ours = phys.pair_local(w, 1, radius).expect("pair/local");
        assert_eq!(
            rows.len(),
            ours.len(),
            "{}: pair/local rows at step {step}",
            case.name
        );
        for (k, (a, b)) in rows.iter().zip(&ours).enumerate() {
            let mut v = vec![b.dist, b.force, b.fxyz[0], b.fxyz[1], b.fxyz[2]];
            v.extend_from_slice(&b.p);
            for c in 0..17 {
                dev.compared += 1;
                if a[c] == v[c] {
                    dev.identical += 1;
                    continue;
                }
                let rel = (a[c] - v[c]).abs() / a[c].abs().max(v[c].abs());
                if rel > dev.max_rel {
                    dev.max_rel = rel;
                    dev.where_ = format!(
                        "step {step} pair/local row {k} col {c}: lmp {:e} ours {:e}",
                        a[c], v[c]
                    );
                }
            }
        }
    };
    if case.virial {
        assert!(
            !thermo.is_empty(),
            "{}: no thermo rows in the log",
            case.name
        );
    }
    let compare_thermo = |step: i64, w: &World, phys: &Physics, dev: &mut Deviation| {
        if let Some(row) = thermo.get(&step) {
            let ours = pressure_vector(w, phys);
            for k in 0..6 {
                dev.compared += 1;
                let (a, b) = (row[k], ours[k]);
                if a == b {
                    dev.identical += 1;
                    continue;
                }
                let rel = (a - b).abs() / a.abs().max(b.abs());
                if rel > dev.max_rel {
                    dev.max_rel = rel;
                    dev.where_ = format!("step {step} pressure[{k}]: lmp {a:e} ours {b:e}");
                }
            }
        }
    };
    let mut end = 0;
    for (k, (n, pre)) in case.segments().into_iter().enumerate() {
        if k == 0 || pre {
            phys.setup(&mut w, flags)
                .unwrap_or_else(|d| panic!("setup: {}", d.message));
        }
        if k == 0 {
            if let Some((0, f)) = fi.peek() {
                compare_frame(
                    0,
                    f,
                    &snapshot_group(
                        &w,
                        &phys,
                        case.virial,
                        case.contacts,
                        &case.contacts_group,
                        case.coord,
                    ),
                    &mut dev,
                );
                compare_thermo(0, &w, &phys, &mut dev);
                compare_local(0, &w, &phys, &mut dev);
                fi.next();
            }
        }
        end += n;
        while let Some((step, f)) = fi.peek() {
            if *step > end {
                break;
            }
            while w.ntimestep < *step {
                let last = w.ntimestep + 1 == *step;
                let fl = if last { flags } else { ForceFlags::default() };
                phys.step(&mut w, fl)
                    .unwrap_or_else(|d| panic!("step {}: {}", w.ntimestep, d.message));
            }
            compare_frame(
                *step,
                f,
                &snapshot_group(
                    &w,
                    &phys,
                    case.virial,
                    case.contacts,
                    &case.contacts_group,
                    case.coord,
                ),
                &mut dev,
            );
            compare_thermo(*step, &w, &phys, &mut dev);
            compare_local(*step, &w, &phys, &mut dev);
            fi.next();
        }
        while w.ntimestep < end {
            phys.step(&mut w, ForceFlags::default()).unwrap();
        }
        for l in case.interludes.get(k).into_iter().flatten() {
            match phys.command(&command(l), &mut w) {
                Ok(true) => {}
                other => panic!("interlude `{l}`: {other:?}"),
            }
        }
    }
    assert!(dev.compared > 0, "nothing compared for {}", case.name);
    eprintln!(
        "{}: {} values, {} identical, max rel {:e} ({})",
        case.name, dev.compared, dev.identical, dev.max_rel, dev.where_
    );
    // Neighbour list info block and ghost count.
    let info = phys.neighbor_info(&w);
    let grab = |key: &str| -> Option<f64> {
        log.lines().rev().find_map(|l| {
            let r = l.trim_start().strip_prefix(key)?;
            r.split(|c: char| c == ',' || c.is_whitespace())
                .find(|t| !t.is_empty())?
                .parse()
                .ok()
        })
    };
    let close =
        |a: f64, b: Option<f64>| b.map(|b| (a - b).abs() <= 1e-7 * b.abs()).unwrap_or(false);
    assert!(
        close(info.cutneighmax, grab("master list distance cutoff =")),
        "{}: cutoff {}",
        case.name,
        info.cutneighmax
    );
    assert!(
        close(info.cutghost, grab("ghost atom cutoff =")),
        "{}: ghost cutoff {}",
        case.name,
        info.cutghost
    );
    assert!(
        close(info.binsize, grab("binsize =")),
        "{}: binsize {}",
        case.name,
        info.binsize
    );
    let bins_line = log
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with("binsize ="))
        .unwrap_or("");
    let bins: Vec<f64> = bins_line
        .split("bins =")
        .nth(1)
        .unwrap_or("")
        .split_whitespace()
        .filter_map(|t| t.parse().ok())
        .collect();
    assert_eq!(bins, info.bins.to_vec(), "{}: bins", case.name);
    assert_eq!(
        Some(info.nghost as f64),
        grab("Nghost:"),
        "{}: ghosts",
        case.name
    );
    // Neighbour statistics of the run summary.
    let (total, builds, dangerous) = phys.neighbor_stats();
    assert_eq!(
        Some(builds),
        log_value(&log, "Neighbor list builds ="),
        "{}: builds",
        case.name
    );
    if !log.contains("Dangerous builds not checked") {
        assert_eq!(
            Some(dangerous),
            log_value(&log, "Dangerous builds ="),
            "{}: dangerous builds",
            case.name
        );
    }
    // With coord/atom, LAMMPS reports the larger of the pair list and its full list.
    let total = match case.coord {
        Some(rc) => total.max(phys.coord_counts(&w, rc, 1, 1).expect("coord/atom").1),
        None => total,
    };
    assert_eq!(
        Some(total as u64),
        log_value(&log, "Total # of neighbors ="),
        "{}: neighbours",
        case.name
    );
    dev
}
