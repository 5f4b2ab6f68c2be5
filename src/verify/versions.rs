//! `lmp-rs diff-versions`: run a deck under two LAMMPS releases' semantics (lmp-rs
//! only) and say where the runs part: the first thermo step and column, the first dump
//! frame, atom and column, and which of the release differences the deck exercises
//! ([`crate::engine::version::SWITCHES`], each an item of golden/lammps-2025/README.md).
//!
//! The deck's commands are read by a dry run (as `lmp-rs check` does) with an executor
//! that notes every command after substitution; the styles and keywords named there
//! decide which switches the run consults.

use std::path::{Path, PathBuf};
use std::process::Command as Process;

use super::VerifyError;
use crate::diag::Diagnostic;
use crate::engine::version::{LammpsVersion, SwitchInfo, SWITCHES};
use crate::engine::Engine;
use crate::io::printf::fmt_g;
use crate::io::{read_dump, read_log};
use crate::script::command::{Command, Env, Executor, Flow};
use crate::script::vars::context::EvalContext;
use crate::script::vars::EvalError;

/// The first place where two runs differ.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Parting {
    /// `run 1 step 800` (log) or `timestep 400 id 12` (dump).
    pub at: String,
    pub column: String,
    pub a: f64,
    pub b: f64,
}

/// One output file of the two runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FileParting {
    pub file: String,
    /// `None`: every value equal to the last bit.
    pub first: Option<Parting>,
    /// Structural differences (rows, frames, atoms, columns).
    pub problem: Option<String>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VersionsReport {
    pub a: &'static str,
    pub b: &'static str,
    pub files: Vec<FileParting>,
    /// The switches the deck consults whose values differ between the two releases.
    pub causes: Vec<SwitchInfo>,
}

impl VersionsReport {
    pub fn identical(&self) -> bool {
        self.files
            .iter()
            .all(|f| f.first.is_none() && f.problem.is_none())
    }

    pub fn render(&self) -> String {
        let (a, b) = (self.a, self.b);
        let mut s = String::new();
        for f in &self.files {
            match (&f.first, &f.problem) {
                (None, None) => s.push_str(&format!("{}: identical\n", f.file)),
                (Some(p), _) => s.push_str(&format!(
                    "{}: first differs at {}, column {}: {a} {} vs {b} {} (difference {})\n",
                    f.file,
                    p.at,
                    p.column,
                    g17(p.a),
                    g17(p.b),
                    fmt_g(p.b - p.a, 3)
                )),
                (None, Some(why)) => s.push_str(&format!("{}: {why}\n", f.file)),
            }
            if let (Some(_), Some(why)) = (&f.first, &f.problem) {
                s.push_str(&format!("  then: {why}\n"));
            }
        }
        let differ = !self.identical();
        if self.causes.is_empty() {
            s.push_str(&format!(
                "the deck uses none of the {a}/{b} differences lmp-rs reproduces\n"
            ));
        } else {
            let lead = match (differ, self.causes.len()) {
                (true, 1) => "cause (golden/lammps-2025/README.md)",
                (true, _) => "causes, one or more of (golden/lammps-2025/README.md)",
                (false, _) => {
                    "differences the deck uses, without effect here (golden/lammps-2025/README.md)"
                }
            };
            s.push_str(&format!("{lead}:\n"));
            for c in &self.causes {
                s.push_str(&format!("  §{} {}: {}\n", c.item, c.name, c.what));
            }
        }
        s.push_str(if differ { "DIFFER\n" } else { "IDENTICAL\n" });
        s
    }
}

fn g17(x: f64) -> String {
    fmt_g(x, 17)
}

/// Which switches (names of [`SWITCHES`]) the commands consult.
pub fn consulted(cmds: &[Command]) -> Vec<&'static str> {
    let mut used: Vec<&'static str> = Vec::new();
    let add = |n: &'static str, used: &mut Vec<&'static str>| {
        if !used.contains(&n) {
            used.push(n);
        }
    };
    let mut granular = false;
    let mut any_pair = false;
    let mut delay_set = false;
    let mut box_defined = false;
    for c in cmds {
        let words: Vec<&str> = c.args.iter().map(|w| w.text.as_str()).collect();
        match c.name.text.as_str() {
            "pair_style" => {
                granular = words.first() == Some(&"granular");
                any_pair = true;
                if !box_defined && !matches!(words.first(), Some(&"none" | &"gran")) {
                    add("pair_style_needs_box", &mut used);
                }
            }
            "create_box" | "read_data" | "read_restart" => box_defined = true,
            "pair_coeff" if granular => contact_words(&words, true, &mut |n| add(n, &mut used)),
            "compute" if words.get(2) == Some(&"msd") => add("msd_count_fixed", &mut used),
            "compute" if granular && words.get(2) == Some(&"pair/local") => {
                add("pair_single", &mut used)
            }
            "fix" => match words.get(2).copied() {
                Some("ave/chunk") => add("ave_chunk_count_shortest", &mut used),
                Some("deposit") => add("deposit_warn_once", &mut used),
                Some("pour") => {
                    add("pour_nfreq_at_init", &mut used);
                    add("pour_timestep_error", &mut used);
                }
                Some("wall/gran" | "wall/gran/region") => {
                    add("wall_touch_strict", &mut used);
                    if words.get(3) == Some(&"granular") {
                        add("wall_granular_model", &mut used);
                        contact_words(&words, false, &mut |n| add(n, &mut used));
                    } else {
                        // hooke, hooke/history, hertz/history: 2025's shared model
                        add("wall_classic_model", &mut used);
                    }
                }
                _ => {}
            },
            "neigh_modify" if words.contains(&"delay") => delay_set = true,
            "create_atoms" if words.get(1) == Some(&"random") => {
                add("create_atoms_overlap", &mut used)
            }
            _ => {}
        }
    }
    if any_pair && !delay_set {
        add("neigh_delay_default", &mut used);
    }
    used
}

/// The contact-law switches a pair_coeff (or a granular wall's) words consult.
/// `pair`: pair granular, whose default damping is viscoelastic.
fn contact_words(words: &[&str], pair: bool, add: &mut dyn FnMut(&'static str)) {
    let has = |w: &str| words.contains(&w);
    if ["hertz", "hertz/material", "dmt", "jkr"]
        .iter()
        .any(|w| has(w))
    {
        add("elastic_order");
    }
    if has("tsuji") {
        add("tsuji_form");
        add("tsuji_alpha_sum");
        if has("dmt") || has("jkr") {
            add("tsuji_refuses_cohesion");
        }
    }
    if has("dmt") {
        add("dmt_fncrit_own_cohesion");
    }
    if has("jkr") {
        add("jkr_form");
    }
    if has("viscoelastic") || (pair && !has("damping")) {
        add("viscoelastic_order");
    }
    let history = [
        "linear_history",
        "mindlin",
        "mindlin_rescale",
        "mindlin/force",
        "mindlin_rescale/force",
    ];
    if history.iter().any(|w| has(w)) {
        add("coulomb_cap");
    }
    if has("mindlin/force") || has("mindlin_rescale/force") {
        add("force_increment");
    }
    let after = |key: &str, val: &str| words.windows(2).any(|p| p[0] == key && p[1] == val);
    if after("twisting", "marshall") {
        add("twist_form");
    }
    if after("rolling", "sds") {
        add("rolling_form");
    }
    if words
        .windows(2)
        .any(|p| (p[0] == "rolling" || p[0] == "twisting") && p[1] != "none")
    {
        add("torque_accumulation");
    }
}

/// A dry-run engine that notes every command it executes (after substitution).
struct Watch<'a> {
    engine: &'a mut Engine,
    seen: Vec<Command>,
}

impl EvalContext for Watch<'_> {
    fn box_exists(&self) -> bool {
        self.engine.box_exists()
    }
    fn thermo_keyword(&mut self, name: &str) -> Option<Result<f64, EvalError>> {
        self.engine.thermo_keyword(name)
    }
    fn compute_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.engine.compute_global(id, i, j)
    }
    fn fix_global(&mut self, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        self.engine.fix_global(id, i, j)
    }
    fn atom_value(&mut self, name: &str, id: i64) -> Result<f64, EvalError> {
        self.engine.atom_value(name, id)
    }
    fn per_atom(&mut self, name: &str) -> Option<Result<Vec<f64>, EvalError>> {
        self.engine.per_atom(name)
    }
    fn nlocal(&self) -> usize {
        self.engine.nlocal()
    }
    fn group_function(&mut self, func: &str, group: &str, args: &[&str]) -> Result<f64, EvalError> {
        self.engine.group_function(func, group, args)
    }
    fn special_function(&mut self, func: &str, args: &[&str]) -> Result<f64, EvalError> {
        self.engine.special_function(func, args)
    }
    fn run_window(&mut self) -> Option<(i64, i64, f64)> {
        self.engine.run_window()
    }
}

impl Executor for Watch<'_> {
    fn execute(&mut self, cmd: &Command, env: &mut Env) -> Result<Flow, Diagnostic> {
        self.seen.push(cmd.clone());
        self.engine.execute(cmd, env)
    }
    fn clear(&mut self) {
        self.engine.clear();
    }
    fn finish(&mut self, env: &mut Env) {
        self.engine.finish(env);
    }
}

/// The commands a dry run of the deck executes (`interp` in check mode collects the
/// deck's errors among its diagnostics).
pub fn deck_commands(
    interp: &mut crate::script::Interpreter,
    name: &str,
    text: &str,
    wall_law: crate::engine::state::world::WallLaw,
) -> Vec<Command> {
    let mut engine = Engine::new(true);
    engine.world.wall_law = wall_law;
    let mut watch = Watch {
        engine: &mut engine,
        seen: Vec::new(),
    };
    // a fatal error is among the diagnostics too
    let _ = interp.run_str(name, text, &mut watch);
    watch.seen
}

/// Run lmp-rs (this executable) on the deck under each release, in scratch directories,
/// and compare what both wrote.
pub fn compare(
    deck: &Path,
    vars: &[(String, Vec<String>)],
    releases: [LammpsVersion; 2],
    cmds: &[Command],
) -> Result<VersionsReport, VerifyError> {
    let deck: PathBuf = std::fs::canonicalize(deck).map_err(|e| {
        VerifyError::Io(format!("cannot open input script {}: {e}", deck.display()))
    })?;
    let me = std::env::current_exe().map_err(|e| VerifyError::Run(e.to_string()))?;
    let mut dirs = Vec::new();
    for v in releases {
        let dir = tempfile::Builder::new()
            .prefix(&format!("lmp-rs-versions-{}-", v.name()))
            .tempdir()
            .map_err(|e| VerifyError::Io(e.to_string()))?;
        let out = Process::new(&me)
            .args(["-lammps", v.name(), "-in"])
            .arg(&deck)
            .args(super::run::var_args(vars))
            .args(["-log", "log.lammps", "-screen", "none"])
            .current_dir(dir.path())
            .output()
            .map_err(|e| VerifyError::Run(format!("cannot start lmp-rs: {e}")))?;
        if !out.status.success() {
            return Err(VerifyError::Run(format!(
                "lmp-rs -lammps {} failed ({}):\n{}",
                v.name(),
                out.status,
                String::from_utf8_lossy(&out.stderr)
            )));
        }
        dirs.push(dir);
    }
    let mut names: Vec<String> = std::fs::read_dir(dirs[0].path())
        .map_err(|e| VerifyError::Io(e.to_string()))?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let read = |p: PathBuf| {
        std::fs::read_to_string(&p).map_err(|e| VerifyError::Io(format!("{}: {e}", p.display())))
    };
    let mut files = Vec::new();
    for name in names {
        let pb = dirs[1].path().join(&name);
        if !pb.exists() {
            continue;
        }
        let ta = read(dirs[0].path().join(&name))?;
        let tb = read(pb)?;
        let parting = if name == "log.lammps" {
            log_parting(&read_log::thermo_blocks(&ta), &read_log::thermo_blocks(&tb))
        } else if ta.starts_with("ITEM: TIMESTEP") {
            let fa =
                read_dump::frames(&ta).map_err(|e| VerifyError::Content(format!("{name}: {e}")))?;
            let fb =
                read_dump::frames(&tb).map_err(|e| VerifyError::Content(format!("{name}: {e}")))?;
            dump_parting(&fa, &fb)
        } else {
            continue;
        };
        files.push(FileParting {
            file: name,
            first: parting.0,
            problem: parting.1,
        });
    }
    if files.is_empty() {
        return Err(VerifyError::Content(
            "the two runs wrote no log or dump to compare".into(),
        ));
    }
    let used = consulted(cmds);
    let (sa, sb) = (releases[0].semantics(), releases[1].semantics());
    let causes = SWITCHES
        .iter()
        .filter(|s| used.contains(&s.name) && sa.differs_on(sb, s.name))
        .copied()
        .collect();
    Ok(VersionsReport {
        a: releases[0].name(),
        b: releases[1].name(),
        files,
        causes,
    })
}

/// Bitwise inequality (NaN equal to NaN).
fn differ(a: f64, b: f64) -> bool {
    a.to_bits() != b.to_bits() && !(a.is_nan() && b.is_nan())
}

/// The first (run, row, column) whose values differ, and structural differences.
fn log_parting(
    a: &[read_log::ThermoBlock],
    b: &[read_log::ThermoBlock],
) -> (Option<Parting>, Option<String>) {
    let mut problem = (a.len() != b.len()).then(|| format!("{} runs against {}", a.len(), b.len()));
    for (run, (ba, bb)) in a.iter().zip(b).enumerate() {
        if ba.columns != bb.columns || ba.rows.len() != bb.rows.len() {
            problem.get_or_insert_with(|| {
                format!(
                    "run {}: {} rows of {} against {} rows of {}",
                    run + 1,
                    ba.rows.len(),
                    ba.columns.join(" "),
                    bb.rows.len(),
                    bb.columns.join(" ")
                )
            });
        }
        let step = ba.column("Step");
        for (ra, rb) in ba.rows.iter().zip(&bb.rows) {
            for (k, name) in ba.columns.iter().enumerate() {
                let Some(kb) = bb.column(name) else { continue };
                if differ(ra[k], rb[kb]) {
                    let at = match step {
                        Some(s) => format!("run {} step {}", run + 1, ra[s]),
                        None => format!("run {}", run + 1),
                    };
                    let first = Parting {
                        at,
                        column: name.clone(),
                        a: ra[k],
                        b: rb[kb],
                    };
                    return (Some(first), problem);
                }
            }
        }
    }
    (None, problem)
}

/// The first (frame, atom by id or row, column) whose values differ.
fn dump_parting(
    a: &[read_dump::Frame],
    b: &[read_dump::Frame],
) -> (Option<Parting>, Option<String>) {
    let mut problem = None;
    for (fa, fb) in a.iter().zip(b) {
        if fa.timestep != fb.timestep || fa.rows.len() != fb.rows.len() {
            problem = Some(format!(
                "frame at timestep {} ({} rows) against timestep {} ({} rows)",
                fa.timestep,
                fa.rows.len(),
                fb.timestep,
                fb.rows.len()
            ));
            return (None, problem);
        }
        let id = fa.column("id");
        let mut order_a: Vec<usize> = (0..fa.rows.len()).collect();
        let mut order_b = order_a.clone();
        if let (Some(ia), Some(ib)) = (id, fb.column("id")) {
            order_a.sort_by(|&x, &y| fa.rows[x][ia].total_cmp(&fa.rows[y][ia]));
            order_b.sort_by(|&x, &y| fb.rows[x][ib].total_cmp(&fb.rows[y][ib]));
        }
        for (&ra, &rb) in order_a.iter().zip(&order_b) {
            for (k, name) in fa.columns.iter().enumerate() {
                let Some(kb) = fb.column(name) else { continue };
                let (x, y) = (fa.rows[ra][k], fb.rows[rb][kb]);
                if differ(x, y) {
                    let who = match id {
                        Some(i) => format!("id {}", fa.rows[ra][i]),
                        None => format!("row {}", ra + 1),
                    };
                    let first = Parting {
                        at: format!("timestep {} {who}", fa.timestep),
                        column: name.clone(),
                        a: x,
                        b: y,
                    };
                    return (Some(first), problem);
                }
            }
        }
    }
    if a.len() != b.len() {
        problem = Some(format!("{} frames against {}", a.len(), b.len()));
    }
    (None, problem)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(line: &str) -> Command {
        crate::script::command::command_from_line(line)
    }

    #[test]
    fn styles_name_the_switches_they_consult() {
        let deck = [
            "pair_style granular",
            "pair_coeff * * hertz/material 1e6 0.6 0.45 damping tsuji tangential mindlin NULL 1.0 0.3 twisting marshall",
            "neigh_modify delay 0",
            "fix w all wall/gran hooke 1 1 1 1 0.5 0 zplane 0 NULL",
        ];
        let cmds: Vec<Command> = deck.iter().map(|l| cmd(l)).collect();
        let used = consulted(&cmds);
        for s in [
            "elastic_order",
            "tsuji_form",
            "tsuji_alpha_sum",
            "coulomb_cap",
            "twist_form",
            "torque_accumulation",
        ] {
            assert!(used.contains(&s), "{s}: {used:?}");
        }
        for s in [
            "viscoelastic_order",
            "neigh_delay_default",
            "pour_nfreq_at_init",
        ] {
            assert!(!used.contains(&s), "{s}: {used:?}");
        }
        // the classic wall keywords go through 2025's shared model (README §2)
        for s in ["wall_classic_model", "wall_touch_strict"] {
            assert!(used.contains(&s), "{s}: {used:?}");
        }
        // classic pair styles consult none of the contact-law switches (README §3)
        let used = consulted(&[
            cmd("create_box 1 b"),
            cmd("pair_style gran/hooke 1 1 1 1 0.5 0"),
        ]);
        assert_eq!(used, vec!["neigh_delay_default"]);
        // before the box, 2021 refuses any granular pair style (2025 README §11)
        let used = consulted(&[cmd("pair_style gran/hooke 1 1 1 1 0.5 0")]);
        assert_eq!(used, vec!["pair_style_needs_box", "neigh_delay_default"]);
    }

    #[test]
    fn the_first_differing_value_is_found() {
        let blk = |rows: Vec<Vec<f64>>| read_log::ThermoBlock {
            columns: vec!["Step".into(), "KinEng".into(), "c_z".into()],
            rows,
            line: 0,
        };
        let a = [blk(vec![vec![0.0, 1.0, 2.0], vec![10.0, 1.0, 2.0]])];
        let b = [blk(vec![vec![0.0, 1.0, 2.0], vec![10.0, 1.0, 2.5]])];
        let (p, problem) = log_parting(&a, &b);
        let p = p.unwrap();
        assert_eq!((p.at.as_str(), p.column.as_str()), ("run 1 step 10", "c_z"));
        assert_eq!((p.a, p.b), (2.0, 2.5));
        assert!(problem.is_none());
        assert_eq!(log_parting(&a, &a), (None, None));
    }
}
