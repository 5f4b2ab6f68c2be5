//! The figures of the sweep: Fig. 2(a-c), 3, 4 and the rate dependence.

use super::*;

pub(in crate::plot::paper) fn save_chart(
    path: &Path,
    w: u32,
    h: u32,
    panels: &[Chart],
    cols: usize,
) -> Result<(), PlotError> {
    let mut canvas = Canvas::new(w, h);
    let rows = panels.len().div_ceil(cols.max(1));
    canvas.draw(|root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, cols));
        for (a, c) in areas.iter().zip(panels) {
            draw_chart(a, c)?;
        }
        Ok(())
    })?;
    canvas.save(&path.to_string_lossy())
}

pub(super) fn mu_label(mu: f64) -> String {
    format!("μp = {mu}")
}

/// The values `ys` of a run against its gamma (negated with `neg`).
pub(super) fn gamma_series(r: &RunResult, ys: &[f64], neg: bool) -> Vec<(f64, f64)> {
    r.curves
        .gamma
        .iter()
        .zip(ys)
        .map(|(&g, &y)| (g, if neg { -y } else { y }))
        .collect()
}

/// Fig. 3(a) (sigma_xy, log y) and Fig. 3(b) (-sigma_yy with -sigma_xx as inset).
pub(super) fn fig3(out: &Path, disl: &[&RunResult], perf: &[&RunResult]) -> Result<(), PlotError> {
    let n = disl.len();
    // Fig. 3(a): sigma_xy / E vs gamma, log y
    let mut f3a = Chart {
        title: "Fig. 3(a): shear stress (with dislocation; black: perfect, μp = 0)".into(),
        xlabel: "γ".into(),
        ylabel: "σxy / E".into(),
        logy: true,
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f3a.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.sxy, false),
            ramp(i, n),
        ));
    }
    if let Some(p0) = perf.first() {
        let mut s = Series::line(
            "perfect, μp = 0",
            gamma_series(p0, &p0.curves.sxy, false),
            BLACK,
        );
        s.mark = Mark::Dashed { width: 2 };
        f3a.series.push(s);
    }
    save_chart(&out.join("fig3a_sxy.png"), 1000, 700, &[f3a], 1)?;
    // Fig. 3(b): -sigma_yy / E and -sigma_xx / E
    let mut f3b = Chart {
        title: "Fig. 3(b): -σyy / E (with dislocation)".into(),
        xlabel: "γ".into(),
        ylabel: "-σyy / E".into(),
        ..Chart::default()
    };
    let mut f3bi = Chart {
        title: "Fig. 3(b) inset: -σxx / E".into(),
        xlabel: "γ".into(),
        ylabel: "-σxx / E".into(),
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f3b.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.syy, true),
            ramp(i, n),
        ));
        f3bi.series.push(Series::line(
            "",
            gamma_series(r, &r.curves.sxx, true),
            ramp(i, n),
        ));
    }
    save_chart(&out.join("fig3b_syy_sxx.png"), 1400, 600, &[f3b, f3bi], 2)?;
    Ok(())
}

/// Fig. 2(c): the bulk's mean contact number against gamma.
pub(super) fn fig2c(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let n = disl.len();
    // Fig. 2(c): Zbar vs gamma
    let mut f2c = Chart {
        title: "Fig. 2(c): mean contact number of the bulk (with dislocation)".into(),
        xlabel: "γ".into(),
        ylabel: "mean contact number Z".into(),
        ..Chart::default()
    };
    for (i, r) in disl.iter().enumerate() {
        f2c.series.push(Series::line(
            &mu_label(r.info.mu),
            gamma_series(r, &r.curves.zbar, false),
            ramp(i, n),
        ));
    }
    save_chart(&out.join("fig2c_zbar.png"), 1000, 650, &[f2c], 1)
}

/// The rate dependence of sigma_Y: one panel per mu_p of the rate series.
pub(super) fn fig_rate(out: &Path, rate_runs: &[&RunResult]) -> Result<(), PlotError> {
    let mut rate_mus: Vec<f64> = rate_runs.iter().map(|r| r.info.mu).collect();
    rate_mus.sort_by(f64::total_cmp);
    rate_mus.dedup();
    let mut panels = Vec::new();
    for &mu in &rate_mus {
        let pts: Vec<(f64, f64)> = rate_runs
            .iter()
            .filter(|r| r.info.mu == mu)
            .filter_map(|r| r.yield_pt.map(|y| (r.info.rate, y.0)))
            .collect();
        let mut s = Series::line("", pts.clone(), RED);
        s.mark = Mark::Line { width: 1 };
        let mut d = Series::line("with dislocation: first peak", pts, RED);
        d.mark = Mark::Dots { radius: 5 };
        let mut paper = Series::line(
            "paper's fit at this μp (rate 1e-3 /s)",
            vec![
                (1e-3, PAPER_A + PAPER_B * mu),
                (1.0, PAPER_A + PAPER_B * mu),
            ],
            RGBColor(120, 120, 120),
        );
        paper.mark = Mark::Dashed { width: 2 };
        panels.push(Chart {
            title: format!("Rate dependence of σY, μp = {mu}"),
            xlabel: "shear rate (1/s)".into(),
            ylabel: "σY / E".into(),
            logx: true,
            logy: true,
            series: vec![s, d, paper],
            legend: Some(SeriesLabelPosition::LowerRight),
            ..Chart::default()
        });
    }
    if !panels.is_empty() {
        let w = 700 * panels.len() as u32;
        save_chart(&out.join("fig_rate.png"), w, 550, &panels, panels.len())?;
    }
    Ok(())
}

pub(super) fn fig4(
    out: &Path,
    disl: &[&RunResult],
    perf: &[&RunResult],
    fit: Option<LineFit>,
) -> Result<(), PlotError> {
    let pts = |v: &[&RunResult]| -> Vec<(f64, f64)> {
        v.iter()
            .filter_map(|r| r.yield_pt.map(|y| (r.info.mu, y.0)))
            .collect()
    };
    let dots = |label: &str, p: Vec<(f64, f64)>, c: RGBColor| {
        let mut s = Series::line(label, p, c);
        s.mark = Mark::Dots { radius: 5 };
        s
    };
    let xs: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
    let mut paper = Series::line(
        "paper: 9.8e-6 + 1.5e-2 μp",
        xs.iter().map(|&m| (m, PAPER_A + PAPER_B * m)).collect(),
        RGBColor(120, 120, 120),
    );
    paper.mark = Mark::Dashed { width: 2 };
    let fit_series = |upto: f64| {
        fit.map(|f| {
            Series::line(
                &format!("fit μp ≤ 0.1: {:.2e} + {:.2e} μp", f.a, f.b),
                xs.iter()
                    .filter(|&&m| m <= upto)
                    .map(|&m| (m, f.a + f.b * m))
                    .collect(),
                RGBColor(200, 0, 0),
            )
        })
    };
    let mut left = Chart {
        title: "Fig. 4: yield stress vs friction".into(),
        xlabel: "μp".into(),
        ylabel: "σY / E".into(),
        logy: true,
        series: vec![
            dots("with dislocation", pts(disl), RGBColor(214, 39, 40)),
            dots("perfect crystal", pts(perf), RGBColor(31, 119, 180)),
            paper.clone(),
        ],
        legend: Some(SeriesLabelPosition::LowerRight),
        ..Chart::default()
    };
    if let Some(s) = fit_series(1.0) {
        left.series.push(s);
    }
    let small: Vec<&RunResult> = disl
        .iter()
        .copied()
        .filter(|r| r.info.mu <= 0.2 + 1e-12)
        .collect();
    let mut p2 = paper;
    p2.points.retain(|p| p.0 <= 0.2 + 1e-12);
    let mut right = Chart {
        title: "with dislocation, μp ≤ 0.2 (linear axes)".into(),
        xlabel: "μp".into(),
        ylabel: "σY / E".into(),
        series: vec![
            dots("with dislocation", pts(&small), RGBColor(214, 39, 40)),
            p2,
        ],
        ..Chart::default()
    };
    if let Some(s) = fit_series(0.2 + 1e-12) {
        right.series.push(s);
    }
    save_chart(&out.join("fig4_yield.png"), 1400, 600, &[left, right], 2)
}

pub(super) fn fig2a(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let snaps: Vec<(String, Snapshot)> = disl
        .iter()
        .filter_map(|r| {
            let f = r.last_frame.as_ref()?;
            let g = geometry(&r.info);
            let gamma = (f.timestep as f64 - r.curves.step[0]) * DT * r.info.rate;
            let s = Snapshot::from_frame(f, "c_zc", Some(D), View::TOP).ok()?;
            Some((
                format!(
                    "μp = {}, γ = {:.3} (γH/αd = {:.2})",
                    r.info.mu,
                    gamma,
                    gamma * g.h / g.a
                ),
                s,
            ))
        })
        .collect();
    if snaps.is_empty() {
        return Ok(());
    }
    let cols = 3;
    let rows = snaps.len().div_ceil(cols);
    let pw = 500u32;
    let ph = crate::plot::snapshot_height(&snaps[0].1, pw, true);
    let mut canvas = Canvas::new(pw * cols as u32, ph * rows as u32 + 30);
    canvas.draw(|root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (head, body) = root.split_vertically(30);
        crate::plot::chart::register_font();
        head.draw(&Text::new(
            "Fig. 2(a): last dumped frame; yellow Z = 6, red Z ≠ 6",
            (8, 6),
            (crate::plot::chart::FONT, 18.0).into_font().color(&BLACK),
        ))
        .map_err(|e| e.to_string())?;
        for (a, (t, s)) in body.split_evenly((rows, cols)).iter().zip(&snaps) {
            draw_snapshot(a, s, Coloring::Discrete { target: 6.0 }, t)?;
        }
        Ok(())
    })?;
    canvas.save(&out.join("fig2a_snapshots.png").to_string_lossy())
}

pub(super) fn fig2b(out: &Path, disl: &[&RunResult]) -> Result<(), PlotError> {
    let mut panels = Vec::new();
    for r in disl {
        let Some(iface) = &r.interface else { continue };
        let nx = r.info.nx as f64;
        let pts: Vec<(f64, f64)> = iface.points.iter().map(|p| (p.0, p.1)).collect();
        let colors: Vec<RGBColor> = iface
            .points
            .iter()
            .map(|p| if p.2 == 6.0 { MATCH_COLOR } else { OTHER_COLOR })
            .collect();
        let mut s = Series::line("", pts, OTHER_COLOR);
        s.mark = Mark::Dots { radius: 2 };
        s.colors = Some(colors);
        panels.push(Chart {
            title: format!("μp = {} ({} interface atoms)", r.info.mu, iface.natoms),
            xlabel: "x / αd".into(),
            ylabel: "γH / αd".into(),
            xrange: Some((0.0, nx)),
            series: vec![s],
            ..Chart::default()
        });
    }
    if panels.is_empty() {
        return Ok(());
    }
    let cols = 4;
    let rows = panels.len().div_ceil(cols);
    save_chart(
        &out.join("fig2b_trajectories.png"),
        1600,
        420 * rows as u32,
        &panels,
        cols,
    )
}
