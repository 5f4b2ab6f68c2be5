//! Column-by-column comparison of two logs or two dumps, with a readable and a JSON report.

use std::collections::BTreeMap;

use crate::io::read_dump::Frame;
use crate::io::read_log::ThermoBlock;

/// When two numbers agree: |a − b| ≤ atol, or |a − b| ≤ rtol·max(|a|, |b|). NaN agrees
/// only with NaN.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
    /// Also accept |a − b| ≤ rtol·(largest |value| of that column in the reference run),
    /// so a quantity that crosses zero (a shear stress, a residual force) is judged on
    /// the scale it lives on rather than at its zero crossings.
    pub column_scaled: bool,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            rtol: 1e-6,
            atol: 0.0,
            column_scaled: false,
        }
    }
}

impl Tolerance {
    /// The same tolerance with an absolute floor of rtol·`column_max` when column-scaled.
    fn for_column(&self, column_max: f64) -> Tolerance {
        if self.column_scaled && column_max.is_finite() {
            Tolerance {
                atol: self.atol.max(self.rtol * column_max),
                ..*self
            }
        } else {
            *self
        }
    }

    pub fn agrees(&self, a: f64, b: f64) -> bool {
        if a.is_nan() || b.is_nan() {
            return a.is_nan() && b.is_nan();
        }
        if a == b {
            return true;
        }
        let d = (a - b).abs();
        d <= self.atol || d <= self.rtol * a.abs().max(b.abs())
    }
}

/// Relative deviation |a − b| / max(|a|, |b|) (0 when both are 0).
pub fn rel_dev(a: f64, b: f64) -> f64 {
    let m = a.abs().max(b.abs());
    if a == b {
        0.0
    } else if m == 0.0 || !m.is_finite() {
        f64::INFINITY
    } else {
        (a - b).abs() / m
    }
}

/// Worst deviation seen in one column.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ColumnDiff {
    pub column: String,
    pub compared: usize,
    pub failed: usize,
    pub max_abs: f64,
    pub max_rel: f64,
    /// Where the largest relative deviation is (e.g. `run 1 step 400` or `step 400 id 12`).
    pub worst_at: String,
}

/// Thermo columns of wall-clock timing (cpu, tpcpu, spcpu, cpuremain): two runs never
/// agree on them, so a log comparison leaves them out unless `--cols` names them.
pub const TIMING_COLUMNS: &[&str] = &["CPU", "T/CPU", "S/CPU", "CPULeft"];

/// How two logs' rows are paired.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LogOptions {
    /// Compare only the steps both logs have (a resumed run against the whole one):
    /// rows are paired by step, the k-th row of a step with the other's k-th, over all
    /// runs; steps only one log has are not a failure.
    pub common_steps: bool,
}

/// The first value outside the tolerance, in the order the files are read.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FirstFailure {
    pub column: String,
    /// e.g. `run 1 step 400` or `step 400 id 12`.
    pub at: String,
    pub a: f64,
    pub b: f64,
    pub rel: f64,
}

/// The whole comparison.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DiffReport {
    pub kind: &'static str,
    pub tolerance: Tolerance,
    pub columns: Vec<ColumnDiff>,
    /// Structural problems (missing runs, columns, atoms, frames): always a failure.
    pub problems: Vec<String>,
    /// Where the files first differ (None when every value agrees).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<FirstFailure>,
    /// The first value that differs at all, within the tolerance or not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_difference: Option<FirstFailure>,
    /// Columns left out (timing) and, with common steps, how many rows were paired.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl DiffReport {
    pub fn passed(&self) -> bool {
        self.problems.is_empty() && self.columns.iter().all(|c| c.failed == 0)
    }

    /// A table for people.
    pub fn render(&self) -> String {
        let mut s = format!(
            "{} comparison, rtol {:e}, atol {:e}\n{:<16} {:>8} {:>7} {:>12} {:>12}  worst at\n",
            self.kind,
            self.tolerance.rtol,
            self.tolerance.atol,
            "column",
            "values",
            "failed",
            "max abs",
            "max rel"
        );
        for c in &self.columns {
            s.push_str(&format!(
                "{:<16} {:>8} {:>7} {:>12.3e} {:>12.3e}  {}\n",
                c.column, c.compared, c.failed, c.max_abs, c.max_rel, c.worst_at
            ));
        }
        for p in &self.problems {
            s.push_str(&format!("problem: {p}\n"));
        }
        for n in &self.notes {
            s.push_str(&format!("note: {n}\n"));
        }
        if let Some(f) = &self.first_failure {
            s.push_str(&format!(
                "first differs at {} in {}: {:e} against {:e} (rel {:.3e})\n",
                f.at, f.column, f.a, f.b, f.rel
            ));
        }
        if let Some(note) = self.chaos_note() {
            s.push_str(&note);
        }
        s.push_str(if self.passed() { "PASS\n" } else { "FAIL\n" });
        s
    }

    /// When a failing comparison starts at the rounding level and grows by orders of
    /// magnitude, says so: that is how a chaotic trajectory parts from a run summed in
    /// another order, not a difference in the physics.
    pub fn chaos_note(&self) -> Option<String> {
        if self.passed() {
            return None;
        }
        let first = self.first_difference.as_ref()?;
        let worst = self
            .columns
            .iter()
            .map(|c| c.max_rel)
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max);
        let rounding = first.rel > 0.0 && first.rel <= 1e-9;
        if !(rounding && worst >= 1e-6 && worst >= 1e3 * first.rel) {
            return None;
        }
        Some(format!(
            "first differs at {} in {} by {:.1e} relative, then grows to {:.1e}: chaotic \
             divergence. A dense pack amplifies a rounding difference (another summation \
             order: MPI ranks, another release or build) until the trajectories part; judge \
             such runs statistically with verify --ensemble\n",
            first.at, first.column, first.rel, worst
        ))
    }
}

struct Acc {
    tol: Tolerance,
    cols: BTreeMap<String, ColumnDiff>,
    order: Vec<String>,
    first: Option<FirstFailure>,
    first_difference: Option<FirstFailure>,
}

impl Acc {
    fn new(tol: Tolerance) -> Self {
        Acc {
            tol,
            cols: BTreeMap::new(),
            order: Vec::new(),
            first: None,
            first_difference: None,
        }
    }

    fn add(&mut self, col: &str, a: f64, b: f64, tol: &Tolerance, at: impl Fn() -> String) {
        if !self.cols.contains_key(col) {
            self.order.push(col.to_string());
        }
        let e = self
            .cols
            .entry(col.to_string())
            .or_insert_with(|| ColumnDiff {
                column: col.to_string(),
                compared: 0,
                failed: 0,
                max_abs: 0.0,
                max_rel: 0.0,
                worst_at: String::new(),
            });
        e.compared += 1;
        let ok = tol.agrees(a, b);
        if !ok {
            e.failed += 1;
        }
        let abs = if a == b || (a.is_nan() && b.is_nan()) {
            0.0
        } else {
            (a - b).abs()
        };
        let rel = if a.is_nan() && b.is_nan() {
            0.0
        } else {
            rel_dev(a, b)
        };
        if abs > e.max_abs || abs.is_nan() {
            e.max_abs = abs;
        }
        if rel > 0.0 && self.first_difference.is_none() {
            self.first_difference = Some(FirstFailure {
                column: col.to_string(),
                at: at(),
                a,
                b,
                rel,
            });
        }
        let first_missing = !ok && self.first.is_none();
        if rel > e.max_rel || (!ok && e.worst_at.is_empty()) || first_missing {
            let place = at();
            if first_missing {
                self.first = Some(FirstFailure {
                    column: col.to_string(),
                    at: place.clone(),
                    a,
                    b,
                    rel,
                });
            }
            if rel > e.max_rel || (!ok && e.worst_at.is_empty()) {
                e.max_rel = e.max_rel.max(rel);
                e.worst_at = place;
            }
        }
    }

    fn finish(
        mut self,
        kind: &'static str,
        problems: Vec<String>,
        notes: Vec<String>,
    ) -> DiffReport {
        let columns = self
            .order
            .iter()
            .filter_map(|c| self.cols.remove(c))
            .collect();
        DiffReport {
            kind,
            tolerance: self.tol,
            columns,
            problems,
            first_failure: self.first,
            first_difference: self.first_difference,
            notes,
        }
    }
}

/// One tolerance per compared column, scaled by the reference column's largest magnitude
/// when the tolerance asks for it.
fn column_tolerances(
    tol: &Tolerance,
    names: &[&String],
    reference_rows: &[Vec<f64>],
    index: impl Fn(&str) -> Option<usize>,
) -> Vec<Tolerance> {
    names
        .iter()
        .map(|n| {
            let max = index(n)
                .map(|k| {
                    reference_rows
                        .iter()
                        .map(|r| r[k].abs())
                        .filter(|v| v.is_finite())
                        .fold(0.0, f64::max)
                })
                .unwrap_or(0.0);
            tol.for_column(max)
        })
        .collect()
}

/// Compare thermo tables run by run; columns matched by name (optionally only `cols`;
/// timing columns only when named), rows matched by `Step` when both have it.
pub fn diff_logs(
    a: &[ThermoBlock],
    b: &[ThermoBlock],
    tol: Tolerance,
    cols: Option<&[String]>,
) -> DiffReport {
    diff_logs_with(a, b, tol, cols, LogOptions::default())
}

/// [`diff_logs`] with the pairing of `opts`.
pub fn diff_logs_with(
    a: &[ThermoBlock],
    b: &[ThermoBlock],
    tol: Tolerance,
    cols: Option<&[String]>,
    opts: LogOptions,
) -> DiffReport {
    let mut acc = Acc::new(tol);
    let mut problems = Vec::new();
    let mut notes = Vec::new();
    if a.is_empty() && b.is_empty() {
        problems.push("no thermo output in either log".into());
    }
    let names_of = |block: &ThermoBlock| -> Vec<String> {
        match cols {
            Some(c) => c.to_vec(),
            None => block
                .columns
                .iter()
                .filter(|c| !TIMING_COLUMNS.contains(&c.as_str()))
                .cloned()
                .collect(),
        }
    };
    if cols.is_none() {
        let timing: Vec<&str> = TIMING_COLUMNS
            .iter()
            .copied()
            .filter(|t| a.iter().chain(b).any(|blk| blk.column(t).is_some()))
            .collect();
        if !timing.is_empty() {
            notes.push(format!(
                "timing columns {} not compared (name them with --cols to compare)",
                timing.join(", ")
            ));
        }
    }
    if opts.common_steps {
        common_step_rows(a, b, &names_of, &tol, &mut acc, &mut problems, &mut notes);
        return acc.finish("log", problems, notes);
    }
    if a.len() != b.len() {
        problems.push(format!("{} thermo blocks against {}", a.len(), b.len()));
    }
    for (run, (ba, bb)) in a.iter().zip(b).enumerate() {
        let owned = names_of(ba);
        let names: Vec<&String> = owned.iter().collect();
        for name in &names {
            if ba.column(name).is_none() || bb.column(name).is_none() {
                problems.push(format!("run {}: column {name} missing in one log", run + 1));
            }
        }
        if ba.rows.len() != bb.rows.len() {
            problems.push(format!(
                "run {}: {} rows against {}",
                run + 1,
                ba.rows.len(),
                bb.rows.len()
            ));
        }
        let col_tol = column_tolerances(&tol, &names, &bb.rows, |n| bb.column(n));
        let step_a = ba.column("Step");
        let step_b = bb.column("Step");
        for (ra, rb) in ba.rows.iter().zip(&bb.rows) {
            if let (Some(sa), Some(sb)) = (step_a, step_b) {
                if ra[sa] != rb[sb] {
                    problems.push(format!(
                        "run {}: step {} against step {}",
                        run + 1,
                        ra[sa],
                        rb[sb]
                    ));
                    break;
                }
            }
            let step = step_a.map(|s| ra[s]).unwrap_or(f64::NAN);
            for (name, t) in names.iter().zip(&col_tol) {
                if let (Some(ia), Some(ib)) = (ba.column(name), bb.column(name)) {
                    acc.add(name, ra[ia], rb[ib], t, || {
                        format!("run {} step {}", run + 1, step)
                    });
                }
            }
        }
    }
    acc.finish("log", problems, notes)
}

/// `--common-steps`: every (step, occurrence) both logs print, in the first log's order.
fn common_step_rows(
    a: &[ThermoBlock],
    b: &[ThermoBlock],
    names_of: &dyn Fn(&ThermoBlock) -> Vec<String>,
    tol: &Tolerance,
    acc: &mut Acc,
    problems: &mut Vec<String>,
    notes: &mut Vec<String>,
) {
    // (step bits, occurrence) -> (block, row) of each log
    type Key = (u64, usize);
    let index = |log: &[ThermoBlock]| -> Option<Vec<(Key, usize, usize)>> {
        let mut seen: BTreeMap<u64, usize> = BTreeMap::new();
        let mut out = Vec::new();
        for (k, blk) in log.iter().enumerate() {
            let s = blk.column("Step")?;
            for (r, row) in blk.rows.iter().enumerate() {
                let n = seen.entry(row[s].to_bits()).or_insert(0);
                out.push(((row[s].to_bits(), *n), k, r));
                *n += 1;
            }
        }
        Some(out)
    };
    let (Some(ia), Some(ib)) = (index(a), index(b)) else {
        problems.push("--common-steps needs a Step column in both logs".into());
        return;
    };
    let bmap: BTreeMap<Key, (usize, usize)> = ib.iter().map(|&(k, blk, r)| (k, (blk, r))).collect();
    let mut paired = 0;
    // the names and tolerances of each pair of blocks, computed once
    let mut per_pair: BTreeMap<(usize, usize), (Vec<String>, Vec<Tolerance>)> = BTreeMap::new();
    for &(key, ka, r) in &ia {
        let Some(&(kb, rb)) = bmap.get(&key) else {
            continue;
        };
        paired += 1;
        let (ba, bb) = (&a[ka], &b[kb]);
        let (names, col_tol) = per_pair.entry((ka, kb)).or_insert_with(|| {
            let owned = names_of(ba);
            let refs: Vec<&String> = owned.iter().collect();
            let t = column_tolerances(tol, &refs, &bb.rows, |n| bb.column(n));
            (owned, t)
        });
        let step = f64::from_bits(key.0);
        for (name, t) in names.iter().zip(col_tol.iter()) {
            match (ba.column(name), bb.column(name)) {
                (Some(x), Some(y)) => acc.add(name, ba.rows[r][x], bb.rows[rb][y], t, || {
                    format!("step {step}")
                }),
                _ => {
                    let p = format!("step {step}: column {name} missing in one log");
                    if !problems.contains(&p) {
                        problems.push(p);
                    }
                }
            }
        }
    }
    if paired == 0 {
        problems.push("the logs have no step in common".into());
    }
    notes.push(format!(
        "compared the {paired} steps both logs have ({} rows against {})",
        ia.len(),
        ib.len()
    ));
}

/// Compare dumps: frames matched by timestep, atoms by `id`, columns by name. Dumps
/// without an `id` column in either file (dump local) have their rows matched in order.
pub fn diff_dumps(a: &[Frame], b: &[Frame], tol: Tolerance, cols: Option<&[String]>) -> DiffReport {
    let mut acc = Acc::new(tol);
    let mut problems = Vec::new();
    let bmap: BTreeMap<i64, &Frame> = b.iter().map(|f| (f.timestep, f)).collect();
    if a.len() != b.len() {
        problems.push(format!("{} frames against {}", a.len(), b.len()));
    }
    for fa in a {
        let Some(fb) = bmap.get(&fa.timestep) else {
            problems.push(format!("timestep {} only in the first dump", fa.timestep));
            continue;
        };
        let ids = match (fa.column("id"), fb.column("id")) {
            (Some(ida), Some(idb)) => Some((ida, idb)),
            (None, None) => None,
            _ => {
                problems.push("dumps need an id column to match atoms".into());
                break;
            }
        };
        let names: Vec<&String> = match cols {
            Some(c) => c.iter().collect(),
            None => fa.columns.iter().filter(|c| c.as_str() != "id").collect(),
        };
        if fa.rows.len() != fb.rows.len() {
            let what = if ids.is_some() { "atoms" } else { "rows" };
            problems.push(format!(
                "timestep {}: {} {what} against {}",
                fa.timestep,
                fa.rows.len(),
                fb.rows.len()
            ));
        }
        for name in &names {
            if fa.column(name).is_none() || fb.column(name).is_none() {
                problems.push(format!(
                    "timestep {}: column {name} missing in one dump",
                    fa.timestep
                ));
            }
        }
        let col_tol = column_tolerances(&tol, &names, &fb.rows, |n| fb.column(n));
        // (row of a, matching row of b, label for the report)
        let pairs: Vec<(&Vec<f64>, &Vec<f64>, String)> = match ids {
            Some((ida, idb)) => {
                let rows_b: BTreeMap<i64, &Vec<f64>> =
                    fb.rows.iter().map(|r| (r[idb] as i64, r)).collect();
                let mut v = Vec::with_capacity(fa.rows.len());
                for ra in &fa.rows {
                    let id = ra[ida] as i64;
                    match rows_b.get(&id) {
                        Some(rb) => v.push((ra, *rb, format!("id {id}"))),
                        None => problems.push(format!(
                            "timestep {}: atom {id} only in the first dump",
                            fa.timestep
                        )),
                    }
                }
                v
            }
            None => fa
                .rows
                .iter()
                .zip(&fb.rows)
                .enumerate()
                .map(|(k, (ra, rb))| (ra, rb, format!("row {}", k + 1)))
                .collect(),
        };
        for (ra, rb, label) in &pairs {
            for (name, t) in names.iter().zip(&col_tol) {
                if let (Some(ia), Some(ib)) = (fa.column(name), fb.column(name)) {
                    acc.add(name, ra[ia], rb[ib], t, || {
                        format!("step {} {label}", fa.timestep)
                    });
                }
            }
        }
    }
    acc.finish("dump", problems, Vec::new())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::read_log::thermo_blocks;

    fn log(rows: &str) -> Vec<ThermoBlock> {
        thermo_blocks(&format!(
            "Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\nStep KinEng \n{rows}Loop time of 1 on 1 procs for 1 steps with 1 atoms\n"
        ))
    }

    #[test]
    fn tolerance_is_relative_and_absolute() {
        let t = Tolerance {
            rtol: 1e-6,
            atol: 1e-12,
            column_scaled: false,
        };
        assert!(t.agrees(1.0, 1.0 + 5e-7));
        assert!(!t.agrees(1.0, 1.0 + 5e-6));
        assert!(t.agrees(0.0, 1e-13));
        assert!(!t.agrees(f64::NAN, 1.0));
        assert!(t.agrees(f64::NAN, f64::NAN));
    }

    /// A difference that starts at one ulp and grows is named chaotic divergence, with
    /// its first step; a difference that is large from the start is not.
    #[test]
    fn rounding_level_start_that_grows_is_called_chaotic() {
        let a = log("0 1.0\n10 2.0\n20 3.0\n30 4.0\n");
        let b = log("0 1.0\n10 2.0000000000000004\n20 3.0000001\n30 4.4\n");
        let r = diff_logs(&a, &b, Tolerance::default(), None);
        assert!(!r.passed());
        let note = r.chaos_note().expect("a chaos note");
        assert!(
            note.starts_with("first differs at run 1 step 10 in KinEng by 2.2e-16 relative"),
            "{note}"
        );
        assert!(r.render().contains("chaotic divergence"), "{}", r.render());
        let c = log("0 1.0\n10 2.2\n20 3.3\n30 4.4\n");
        assert_eq!(
            diff_logs(&a, &c, Tolerance::default(), None).chaos_note(),
            None
        );
        assert_eq!(
            diff_logs(&a, &a, Tolerance::default(), None).chaos_note(),
            None
        );
    }

    #[test]
    fn logs_within_and_outside_tolerance() {
        let a = log("0 1.0\n10 2.0\n");
        let b = log("0 1.0\n10 2.0000001\n");
        let r = diff_logs(&a, &b, Tolerance::default(), None);
        assert!(r.passed(), "{}", r.render());
        let c = log("0 1.0\n10 2.1\n");
        let r = diff_logs(&a, &c, Tolerance::default(), None);
        assert!(!r.passed());
        assert_eq!(r.columns[1].worst_at, "run 1 step 10");
        // A zero crossing: fails plain relative, passes on the column's scale.
        let z1 = log("0 1.0\n10 1e-9\n");
        let z2 = log("0 1.0\n10 -1e-9\n");
        assert!(!diff_logs(&z1, &z2, Tolerance::default(), None).passed());
        let scaled = Tolerance {
            column_scaled: true,
            ..Tolerance::default()
        };
        assert!(diff_logs(&z1, &z2, scaled, None).passed());
        let d = log("0 1.0\n");
        assert!(!diff_logs(&a, &d, Tolerance::default(), None).passed());
    }

    #[test]
    fn local_dumps_match_rows_in_order() {
        let frame = |rows: Vec<Vec<f64>>| Frame {
            timestep: 6,
            bounds: vec![[0.0, 1.0]; 3],
            periodic: vec![true; 3],
            columns: vec!["c_pl[1]".into(), "c_pl[2]".into()],
            rows,
        };
        let a = [frame(vec![vec![1.0, 2.0], vec![3.0, 4.0]])];
        let same = [frame(vec![vec![1.0, 2.0], vec![3.0, 4.0]])];
        assert!(diff_dumps(&a, &same, Tolerance::default(), None).passed());
        // same rows in another order: a different dump
        let swapped = [frame(vec![vec![3.0, 4.0], vec![1.0, 2.0]])];
        let r = diff_dumps(&a, &swapped, Tolerance::default(), None);
        assert!(!r.passed());
        assert_eq!(r.columns[0].worst_at, "step 6 row 1");
        let fewer = [frame(vec![vec![1.0, 2.0]])];
        assert!(!diff_dumps(&a, &fewer, Tolerance::default(), None).passed());
    }
}
