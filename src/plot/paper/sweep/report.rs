//! The tables (sweep.csv, rate.csv) and summary.txt of the sweep.

use super::*;

/// sweep.csv (one row per sweep run) and rate.csv (one per rate run).
pub(super) fn write_tables(
    out: &Path,
    disl: &[&RunResult],
    perf: &[&RunResult],
    rate_runs: &[&RunResult],
    modulus: f64,
) -> Result<(), PlotError> {
    let mut csv = String::from(
        "mu_p,crystal,sigma_Y_over_E,gamma_Y,sigma_xx_over_E_end,sigma_yy_over_E_end,zbar_end,gamma_end,intact,wall_s,orowan_period_core,orowan_period_sxy\n",
    );
    for r in disl.iter().chain(perf) {
        let gend = r.curves.gamma.last().copied().unwrap_or(f64::NAN);
        let _ = writeln!(
            csv,
            "{},{},{},{},{:.6e},{:.6e},{:.6},{:.5},{},{:.1},{},{}",
            r.info.mu,
            r.info.crystal,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1)),
            r.end.0,
            r.end.1,
            r.end.2,
            gend,
            u8::from(r.intact),
            r.info.wall_s,
            fmt_opt(r.orowan_dump),
            fmt_opt(r.orowan_sxy),
        );
    }
    write(&out.join("sweep.csv"), &csv)?;
    let mut rcsv = String::from("rate,mu_p,inertia_number,sigma_Y_over_E,gamma_Y,wall_s\n");
    for r in rate_runs {
        let inertia = r.info.rate * D / (r.end.1.abs() * modulus / RHO).sqrt();
        let _ = writeln!(
            rcsv,
            "{},{},{:.3e},{},{},{:.1}",
            r.info.rate,
            r.info.mu,
            inertia,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1)),
            r.info.wall_s
        );
    }
    write(&out.join("rate.csv"), &rcsv)?;

    Ok(())
}

/// The line fit over mu_p <= 0.1 (dislocation) and summary.txt (also printed); returns
/// the fit for Fig. 4.
pub(super) fn write_summary(
    out: &Path,
    results: &[RunResult],
    disl: &[&RunResult],
    perf: &[&RunResult],
    rate_runs: &[&RunResult],
    rule: YieldRule,
    windows: &[String],
) -> Result<Option<LineFit>, PlotError> {
    let (fx, fy): (Vec<f64>, Vec<f64>) = disl
        .iter()
        .filter(|r| r.info.mu <= 0.1 + 1e-12)
        .filter_map(|r| r.yield_pt.map(|y| (r.info.mu, y.0)))
        .unzip();
    let fit = fit_line(&fx, &fy);
    let mut summary = String::new();
    let geo = disl
        .first()
        .or(perf.first())
        .map(|r| (r.info.nx, r.info.ny, r.info.rate));
    if let Some((nx, ny, rate)) = geo {
        let _ = writeln!(
            summary,
            "size N_x {nx}, N_y {ny}, rate {rate} /s (paper: N_x 150, N_y 60, rate 1e-3 /s)"
        );
    }
    let _ = writeln!(
        summary,
        "sigma_Y rule: first row with gamma >= {:e} and sigma_xy > 0 that is the strict maximum of sigma_xy over gamma +- window, window = {} (min(1e-3, 0.4 alpha d / (H (N_x + 1))) unless --window)",
        rule.gamma_skip,
        windows.join(", ")
    );
    match fit {
        Some(f) => {
            let _ = writeln!(
                summary,
                "fit (dislocation, mu_p <= 0.1, {} points): sigma_Y/E = {:.3e} (+- {:.1e}) + {:.3e} (+- {:.1e}) mu_p",
                f.n, f.a, f.se_a, f.b, f.se_b
            );
        }
        None => {
            let _ = writeln!(summary, "fit: not enough yield points with mu_p <= 0.1");
        }
    }
    let _ = writeln!(
        summary,
        "paper: sigma_Y/E = {PAPER_A:.1e} + {PAPER_B:.1e} mu_p"
    );
    for r in disl {
        if r.orowan_dump.is_some() || r.orowan_sxy.is_some() {
            let nx = r.info.nx as f64;
            let _ = writeln!(
                summary,
                "Orowan period gamma H/(alpha d), mu_p {}: core position {}, sigma_xy oscillation {} (expected N_x/(N_x+1) = {:.4}; paper's Eq. 6: 1)",
                r.info.mu,
                r.orowan_dump.map(|v| format!("{v:.4}")).unwrap_or("n/a".into()),
                r.orowan_sxy.map(|v| format!("{v:.4}")).unwrap_or("n/a".into()),
                nx / (nx + 1.0)
            );
        }
    }
    for r in rate_runs {
        let _ = writeln!(
            summary,
            "rate {} /s, mu_p {}: sigma_Y/E = {} at gamma {}",
            r.info.rate,
            r.info.mu,
            fmt_opt(r.yield_pt.map(|y| y.0)),
            fmt_opt(r.yield_pt.map(|y| y.1))
        );
    }
    let total: f64 = results.iter().map(|r| r.info.wall_s).sum();
    let _ = writeln!(
        summary,
        "simulation time (sum of wall times of all runs): {total:.0} s"
    );
    write(&out.join("summary.txt"), &summary)?;
    print!("{summary}");

    Ok(fit)
}
