//! Statistical agreement of chaotic runs: is a reference run (LAMMPS on N ranks, another
//! version, another lmp-rs setting) a plausible member of an ensemble of lmp-rs replicas
//! that differ only at the rounding level?
//!
//! Method, per thermo column (README, "Statistical verification"):
//! 1. Rows are matched by (thermo block, step) across every log.
//! 2. A column on which all replicas agree to the last bit at every row is deterministic:
//!    the reference must match it within `rtol`.
//! 3. Otherwise the replicas have decorrelated from the first row where their spread (the
//!    sample standard deviation across replicas) reaches 10 % of its largest value. Two
//!    statistics are taken per log: the mean of the column over those rows (the window
//!    mean) and its value on the last row (the final state).
//! 4. Each statistic is tested with a pooled two-sample t-test, replicas against
//!    reference runs (K + R − 2 degrees of freedom; with one reference run this is the
//!    t prediction interval for one more draw from the ensemble).
//! 5. Bonferroni: with m tests in all, each rejects at p < α/m, so the chance that a deck
//!    whose reference is just another rounding of the same physics is called different is
//!    at most α (if the statistics are near normal; the measured rate is in README).

use crate::io::read_log::ThermoBlock;

use super::stats::{t_critical, t_two_sided_p};
use super::VerifyError;

/// Columns that measure the machine, not the physics.
const TIMING_COLUMNS: &[&str] = &["CPU", "T/CPU", "S/CPU", "CPULeft"];

/// A replica's spread must reach this fraction of its largest value for the rows to count
/// as decorrelated.
const DECORRELATED_FRACTION: f64 = 0.1;

/// Below this relative spread (sd / |mean| on the last row) the replicas still differ only
/// at the rounding level they started from: the chaos has not grown to physical size, so
/// the test compares round-off patterns and the report says so.
const UNDECORRELATED_SPREAD: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
pub struct EnsembleOptions {
    /// Family-wise false-alarm rate.
    pub alpha: f64,
    /// Tolerance of deterministic columns.
    pub rtol: f64,
}

impl Default for EnsembleOptions {
    fn default() -> Self {
        EnsembleOptions {
            alpha: 0.01,
            rtol: 1e-6,
        }
    }
}

/// One statistic of one column: the replicas' values, the references', and the test.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Statistic {
    pub ensemble_mean: f64,
    pub ensemble_sd: f64,
    pub reference_mean: f64,
    /// Two-sided p of the pooled t-test.
    pub p: f64,
    /// The smallest |reference − ensemble| the test would reject at the per-test level.
    pub detectable: f64,
    pub rejected: bool,
}

#[derive(Clone, Debug, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ColumnResult {
    /// Equal in every replica at every row; the reference is checked against `rtol`.
    Deterministic {
        /// Largest relative deviation of the reference, and the step where it is.
        max_rel: f64,
        worst_step: f64,
        agrees: bool,
    },
    Stochastic {
        /// Step of the first decorrelated row.
        from_step: f64,
        rows: usize,
        window: Statistic,
        last: Statistic,
        /// The replicas' spread on the last row relative to their mean: below
        /// [`UNDECORRELATED_SPREAD`] they have not decorrelated.
        final_relative_spread: f64,
    },
}

impl ColumnResult {
    pub fn agrees(&self) -> bool {
        match self {
            ColumnResult::Deterministic { agrees, .. } => *agrees,
            ColumnResult::Stochastic { window, last, .. } => !window.rejected && !last.rejected,
        }
    }
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ColumnVerdict {
    pub column: String,
    pub result: ColumnResult,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct EnsembleReport {
    pub replicas: usize,
    pub references: usize,
    pub alpha: f64,
    /// α divided by the number of tests.
    pub per_test_alpha: f64,
    pub rows: usize,
    pub columns: Vec<ColumnVerdict>,
}

impl EnsembleReport {
    pub fn passed(&self) -> bool {
        self.columns.iter().all(|c| c.result.agrees())
    }

    /// The stochastic columns whose replicas still differ only at the rounding level, with
    /// their final relative spread.
    pub fn undecorrelated(&self) -> Vec<(&str, f64)> {
        self.columns
            .iter()
            .filter_map(|c| match c.result {
                ColumnResult::Stochastic {
                    final_relative_spread: rel,
                    ..
                } if rel < UNDECORRELATED_SPREAD => Some((c.column.as_str(), rel)),
                _ => None,
            })
            .collect()
    }

    pub fn differing(&self) -> Vec<&str> {
        self.columns
            .iter()
            .filter(|c| !c.result.agrees())
            .map(|c| c.column.as_str())
            .collect()
    }

    /// A table: per column, the ensemble's mean ± spread of each statistic, the reference's
    /// value, p and the verdict.
    pub fn render(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "ensemble comparison: {} replicas, {} reference run(s), {} common rows, family \
             alpha {} (Bonferroni: {:.2e} per test)",
            self.replicas, self.references, self.rows, self.alpha, self.per_test_alpha
        );
        let _ = writeln!(
            s,
            "{:<12} {:>10}  {:<6} {:>24} {:>14} {:>9} {:>11}  verdict",
            "column", "from step", "stat", "ensemble mean ± sd", "reference", "p", "detectable"
        );
        for c in &self.columns {
            match &c.result {
                ColumnResult::Deterministic {
                    max_rel,
                    worst_step,
                    agrees,
                } => {
                    let verdict = if *agrees {
                        "same (deterministic)".to_string()
                    } else {
                        format!("DIFFERS (deterministic: rel {max_rel:.2e} at step {worst_step})")
                    };
                    let _ = writeln!(
                        s,
                        "{:<12} {:>10}  {:<6} {:>24} {:>14} {:>9} {:>11}  {verdict}",
                        c.column, "-", "-", "-", "-", "-", "-"
                    );
                }
                ColumnResult::Stochastic {
                    from_step,
                    window,
                    last,
                    ..
                } => {
                    for (name, st) in [("window", window), ("final", last)] {
                        let verdict = if st.rejected { "DIFFERS" } else { "agrees" };
                        let _ = writeln!(
                            s,
                            "{:<12} {:>10}  {:<6} {:>24} {:>14.6e} {:>9.2e} {:>11.3e}  {verdict}",
                            c.column,
                            from_step,
                            name,
                            format!("{:.6e} ± {:.1e}", st.ensemble_mean, st.ensemble_sd),
                            st.reference_mean,
                            st.p,
                            st.detectable
                        );
                    }
                }
            }
        }
        for (column, rel) in self.undecorrelated() {
            let _ = writeln!(
                s,
                "note: the replicas of {column} have not decorrelated (final spread {rel:.1e} of \
                 the mean): the test compares rounding-level differences, which any other \
                 summation order also makes; run longer, or perturb the physics (--vary)"
            );
        }
        if self.passed() {
            s.push_str("AGREE (no column differs beyond the ensemble's own spread)\n");
        } else {
            let _ = writeln!(s, "DIFFER: {}", self.differing().join(", "));
        }
        s
    }
}

/// A log's thermo as rows keyed by (block, step), column names per block.
struct Series<'a> {
    blocks: &'a [ThermoBlock],
    /// (block, step) → row index (the first row of that step), so a lookup is O(1).
    rows: std::collections::HashMap<(usize, i64), usize>,
}

impl<'a> Series<'a> {
    fn new(blocks: &'a [ThermoBlock]) -> Self {
        let mut rows = std::collections::HashMap::new();
        for (b, blk) in blocks.iter().enumerate() {
            let Some(sc) = blk.column("Step") else {
                continue;
            };
            for (i, r) in blk.rows.iter().enumerate() {
                rows.entry((b, r[sc] as i64)).or_insert(i);
            }
        }
        Series { blocks, rows }
    }

    /// (block, row) of each (block, step), in log order.
    fn keys(&self) -> Vec<(usize, i64)> {
        let mut out = Vec::new();
        for (b, blk) in self.blocks.iter().enumerate() {
            let Some(sc) = blk.column("Step") else {
                continue;
            };
            for r in &blk.rows {
                out.push((b, r[sc] as i64));
            }
        }
        out
    }

    fn value(&self, key: (usize, i64), column: &str) -> Option<f64> {
        let blk = self.blocks.get(key.0)?;
        let c = blk.column(column)?;
        blk.rows.get(*self.rows.get(&key)?).map(|r| r[c])
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn sum_sq(v: &[f64], m: f64) -> f64 {
    v.iter().map(|x| (x - m) * (x - m)).sum()
}

fn sd(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    (sum_sq(v, mean(v)) / (v.len() - 1) as f64).sqrt()
}

/// Pooled two-sample t-test of `refs` against `ens` at the per-test level `level`. When
/// every value is positive the test runs on their logarithms: kinetic energies and
/// pressures of a settling pack spread multiplicatively (one late avalanche in one run), and
/// on a log scale their distribution is near enough normal for the t-test's stated rate.
/// Means, spread and the detectable difference are reported on the original scale.
pub fn t_test(ens: &[f64], refs: &[f64], level: f64) -> Statistic {
    let positive = ens.iter().chain(refs).all(|&x| x > 0.0);
    let (p, scale) = if positive {
        let ln = |v: &[f64]| v.iter().map(|x| x.ln()).collect::<Vec<_>>();
        t_p(&ln(ens), &ln(refs))
    } else {
        t_p(ens, refs)
    };
    let (k, r) = (ens.len() as f64, refs.len() as f64);
    let dof = k + r - 2.0;
    let (me, mr) = (mean(ens), mean(refs));
    let t_crit = t_critical(level, dof);
    // on the log scale the detectable shift is a factor exp(t·scale) of the mean
    let detectable = if positive {
        me.abs() * ((t_crit * scale).exp() - 1.0)
    } else {
        t_crit * scale
    };
    Statistic {
        ensemble_mean: me,
        ensemble_sd: sd(ens),
        reference_mean: mr,
        p,
        detectable,
        rejected: p < level,
    }
}

/// The two-sided p of the pooled t statistic, and the standard error it divides by.
fn t_p(ens: &[f64], refs: &[f64]) -> (f64, f64) {
    let (k, r) = (ens.len() as f64, refs.len() as f64);
    let (me, mr) = (mean(ens), mean(refs));
    let dof = k + r - 2.0;
    let pooled = ((sum_sq(ens, me) + sum_sq(refs, mr)) / dof).sqrt();
    let scale = pooled * (1.0 / k + 1.0 / r).sqrt();
    let p = if scale > 0.0 {
        t_two_sided_p((mr - me) / scale, dof)
    } else if mr == me {
        1.0
    } else {
        0.0
    };
    (p, scale)
}

/// One column across every log: the rows that all logs have it on, and its values per log
/// (replicas first, then references).
struct ColumnSeries {
    name: String,
    rows: Vec<(usize, i64)>,
    values: Vec<Vec<f64>>,
}

/// The columns of the first replica (first-seen order, without Step and timing) on the
/// rows common to every log.
fn column_series(
    series: &[Series],
    first: &[ThermoBlock],
    keys: &[(usize, i64)],
) -> Vec<ColumnSeries> {
    let mut names: Vec<String> = Vec::new();
    for blk in first {
        for c in &blk.columns {
            if c != "Step" && !TIMING_COLUMNS.contains(&c.as_str()) && !names.contains(c) {
                names.push(c.clone());
            }
        }
    }
    let mut out = Vec::new();
    for name in names {
        let mut col = ColumnSeries {
            name,
            rows: Vec::new(),
            values: vec![Vec::new(); series.len()],
        };
        for &key in keys {
            let v: Option<Vec<f64>> = series.iter().map(|s| s.value(key, &col.name)).collect();
            if let Some(v) = v {
                col.rows.push(key);
                for (i, x) in v.into_iter().enumerate() {
                    col.values[i].push(x);
                }
            }
        }
        if !col.rows.is_empty() {
            out.push(col);
        }
    }
    out
}

/// A deterministic column: the largest relative deviation of any reference, within rtol.
fn judge_deterministic(col: &ColumnSeries, k: usize, rtol: f64) -> ColumnResult {
    let (ens, refs) = col.values.split_at(k);
    let (mut max_rel, mut worst_step) = (0.0_f64, col.rows[0].1 as f64);
    for (t, key) in col.rows.iter().enumerate() {
        let a = ens[0][t];
        for r in refs {
            let d = (r[t] - a).abs();
            let rel = if d == 0.0 {
                0.0
            } else {
                d / a.abs().max(r[t].abs())
            };
            if rel > max_rel {
                max_rel = rel;
                worst_step = key.1 as f64;
            }
        }
    }
    ColumnResult::Deterministic {
        max_rel,
        worst_step,
        agrees: max_rel <= rtol,
    }
}

/// A stochastic column: find the decorrelated rows, then test the window means and the
/// last values at the per-test level.
fn judge_stochastic(col: &ColumnSeries, k: usize, level: f64) -> ColumnResult {
    let (ens, refs) = col.values.split_at(k);
    let spread: Vec<f64> = (0..col.rows.len())
        .map(|t| sd(&ens.iter().map(|s| s[t]).collect::<Vec<_>>()))
        .collect();
    let top = spread.iter().cloned().fold(0.0, f64::max);
    let from = spread
        .iter()
        .position(|&s| s >= DECORRELATED_FRACTION * top)
        .unwrap_or(0);
    let last = col.rows.len() - 1;
    let window =
        |logs: &[Vec<f64>]| -> Vec<f64> { logs.iter().map(|s| mean(&s[from..])).collect() };
    let final_row = |logs: &[Vec<f64>]| -> Vec<f64> { logs.iter().map(|s| s[last]).collect() };
    let finals = final_row(ens);
    let m = mean(&finals).abs();
    ColumnResult::Stochastic {
        from_step: col.rows[from].1 as f64,
        rows: col.rows.len() - from,
        window: t_test(&window(ens), &window(refs), level),
        last: t_test(&finals, &final_row(refs), level),
        final_relative_spread: if m > 0.0 {
            sd(&finals) / m
        } else {
            f64::INFINITY
        },
    }
}

/// Compare the reference logs with the replica logs. Errors when fewer than two replicas
/// or no reference are given, or when the logs share no rows.
pub fn compare(
    replicas: &[Vec<ThermoBlock>],
    references: &[Vec<ThermoBlock>],
    opts: EnsembleOptions,
) -> Result<EnsembleReport, VerifyError> {
    if replicas.len() < 2 {
        return Err(VerifyError::Content(
            "an ensemble needs at least 2 replicas".into(),
        ));
    }
    if references.is_empty() {
        return Err(VerifyError::Content(
            "no reference run to compare with the ensemble".into(),
        ));
    }
    let series: Vec<Series> = replicas
        .iter()
        .chain(references)
        .map(|b| Series::new(b))
        .collect();
    let key_sets: Vec<std::collections::HashSet<(usize, i64)>> = series
        .iter()
        .map(|s| s.keys().into_iter().collect())
        .collect();
    let keys: Vec<(usize, i64)> = series[0]
        .keys()
        .into_iter()
        .filter(|k| key_sets.iter().all(|set| set.contains(k)))
        .collect();
    if keys.is_empty() {
        return Err(VerifyError::Content(
            "the logs share no thermo rows (same blocks and steps)".into(),
        ));
    }
    let k = replicas.len();
    let cols = column_series(&series, &replicas[0], &keys);
    let stochastic = cols
        .iter()
        .filter(|c| !deterministic(&c.values[..k]))
        .count();
    let level = opts.alpha / (2 * stochastic).max(1) as f64;
    let columns = cols
        .iter()
        .map(|c| ColumnVerdict {
            column: c.name.clone(),
            result: if deterministic(&c.values[..k]) {
                judge_deterministic(c, k, opts.rtol)
            } else {
                judge_stochastic(c, k, level)
            },
        })
        .collect();
    Ok(EnsembleReport {
        replicas: k,
        references: references.len(),
        alpha: opts.alpha,
        per_test_alpha: level,
        rows: keys.len(),
        columns,
    })
}

/// Every replica equal to the first at every row (to the bit).
fn deterministic(ens: &[Vec<f64>]) -> bool {
    ens.iter().all(|s| {
        s.iter()
            .zip(&ens[0])
            .all(|(a, b)| a.to_bits() == b.to_bits())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic sequence of standard normal draws (Box–Muller on splitmix64).
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn draw(&mut self) -> f64 {
            let (u, v) = (self.uniform(), self.uniform());
            (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
        }
    }

    /// A log of one block: Step, a deterministic column, a noisy column of both signs
    /// (normal, mean `shift`: the plain t-test) and a positive one (log-normal, median
    /// e^shift: the test on logarithms), both with noise from row 3 on (the
    /// "decorrelation").
    fn log(rng: &mut Normal, shift: f64) -> Vec<ThermoBlock> {
        let rows = (0..40)
            .map(|t| {
                let (a, b) = if t < 3 {
                    (0.0, 0.0)
                } else {
                    (rng.draw(), rng.draw())
                };
                vec![(t * 100) as f64, 7.0, shift + a, (shift + b).exp()]
            })
            .collect();
        vec![ThermoBlock {
            columns: vec![
                "Step".into(),
                "Atoms".into(),
                "v_sxy".into(),
                "KinEng".into(),
            ],
            rows,
            line: 1,
        }]
    }

    #[test]
    fn the_false_alarm_rate_is_at_most_alpha_on_exchangeable_draws() {
        // 2000 verdicts with the reference drawn from the ensemble's own distribution
        let mut rng = Normal(1);
        let alpha = 0.05;
        let mut alarms = 0;
        let trials = 2000;
        for _ in 0..trials {
            let ens: Vec<_> = (0..8).map(|_| log(&mut rng, 0.0)).collect();
            let refs = vec![log(&mut rng, 0.0)];
            let rep = compare(&ens, &refs, EnsembleOptions { alpha, rtol: 1e-6 }).unwrap();
            alarms += !rep.passed() as usize;
        }
        let rate = alarms as f64 / trials as f64;
        // Bonferroni over four tests is conservative: the rate is at most alpha
        // (binomial sd at 2000 trials is 0.005)
        assert!(rate <= alpha + 0.01, "false-alarm rate {rate}");
        assert!(
            rate > 0.005,
            "a test that never fires is not a test: {rate}"
        );
    }

    #[test]
    fn a_shift_of_a_few_window_errors_is_detected() {
        // the window mean of 37 unit-variance rows has sd 1/√37 ≈ 0.16, so the test's
        // scale is ≈ 0.17 and it rejects beyond ≈ 4.0 of them (t, 7 dof, 0.005): a shift of
        // 2.0 (≈ 12) is caught every time, a shift of 0.3 (< 2) almost never
        let mut rng = Normal(2);
        let mut caught_small = 0;
        for _ in 0..200 {
            let ens: Vec<_> = (0..8).map(|_| log(&mut rng, 0.0)).collect();
            let refs = vec![log(&mut rng, 2.0)];
            let rep = compare(&ens, &refs, EnsembleOptions::default()).unwrap();
            assert_eq!(rep.differing(), vec!["v_sxy", "KinEng"]);
            let small = compare(&ens, &[log(&mut rng, 0.3)], EnsembleOptions::default()).unwrap();
            caught_small += !small.passed() as usize;
            match &rep.columns[1].result {
                ColumnResult::Stochastic { from_step, .. } => assert_eq!(*from_step, 300.0),
                other => panic!("v_sxy is stochastic: {other:?}"),
            }
        }
        assert!(caught_small < 40, "0.3 caught {caught_small} of 200 times");
    }

    #[test]
    fn replicas_that_differ_only_by_rounding_are_reported_as_not_decorrelated() {
        let mut rng = Normal(4);
        let tiny = |rng: &mut Normal| {
            let mut l = log(rng, 0.0);
            for r in &mut l[0].rows {
                // a positive column whose replicas differ in the 13th digit only
                r[3] = 1.0 + 1e-13 * r[3].ln();
            }
            l
        };
        let ens: Vec<_> = (0..8).map(|_| tiny(&mut rng)).collect();
        let rep = compare(&ens, &[tiny(&mut rng)], EnsembleOptions::default()).unwrap();
        let cols: Vec<&str> = rep.undecorrelated().iter().map(|c| c.0).collect();
        assert_eq!(cols, vec!["KinEng"], "{}", rep.render());
        assert!(rep.render().contains("have not decorrelated"));
        // the ordinary draws have decorrelated: no note
        let ens: Vec<_> = (0..8).map(|_| log(&mut rng, 0.0)).collect();
        let rep = compare(&ens, &[log(&mut rng, 0.0)], EnsembleOptions::default()).unwrap();
        assert!(rep.undecorrelated().is_empty(), "{}", rep.render());
    }

    #[test]
    fn a_deterministic_column_must_match_within_rtol() {
        let mut rng = Normal(3);
        let ens: Vec<_> = (0..4).map(|_| log(&mut rng, 0.0)).collect();
        let mut refs = vec![log(&mut rng, 0.0)];
        let rep = compare(&ens, &refs, EnsembleOptions::default()).unwrap();
        assert!(matches!(
            rep.columns[0].result,
            ColumnResult::Deterministic { agrees: true, .. }
        ));
        refs[0][0].rows[5][1] = 8.0;
        let rep = compare(&ens, &refs, EnsembleOptions::default()).unwrap();
        assert_eq!(rep.differing(), vec!["Atoms"]);
        assert!(rep.render().contains("at step 500"), "{}", rep.render());
    }

    #[test]
    fn the_t_test_matches_a_hand_computed_case() {
        // ensemble −2..=2 (mean 0, ss 10), one reference 3: pooled sd √(10/4), scale
        // √(2.5)·√(1/5 + 1) = √3, t = 3/√3 = √3 with 4 dof (values of both signs: no log)
        let st = t_test(&[-2.0, -1.0, 0.0, 1.0, 2.0], &[3.0], 0.05);
        let want = t_two_sided_p(3f64.sqrt(), 4.0);
        assert!((st.p - want).abs() < 1e-15);
        assert!(!st.rejected);
        assert!((st.detectable - t_critical(0.05, 4.0) * 3f64.sqrt()).abs() < 1e-12);
        // positive values are tested on their logarithms: a factor 2 on every value leaves
        // a shifted copy of the same log-spread
        let ens = [1.0, 2.0, 4.0, 8.0];
        let twice: Vec<f64> = ens.iter().map(|x| 2.0 * x).collect();
        let logs: Vec<f64> = ens.iter().map(|x: &f64| x.log2()).collect();
        let want = t_p(&logs, &logs.iter().map(|x| x + 1.0).collect::<Vec<_>>()).0;
        assert!((t_test(&ens, &twice, 0.05).p - want).abs() < 1e-12);
    }

    #[test]
    fn too_few_replicas_or_no_common_rows_is_an_error() {
        let mut rng = Normal(4);
        let one = vec![log(&mut rng, 0.0)];
        assert!(compare(&one, &one, EnsembleOptions::default()).is_err());
        let ens: Vec<_> = (0..3).map(|_| log(&mut rng, 0.0)).collect();
        let mut other = log(&mut rng, 0.0);
        for r in &mut other[0].rows {
            r[0] += 1.0;
        }
        assert!(compare(&ens, &[other], EnsembleOptions::default()).is_err());
    }
}
