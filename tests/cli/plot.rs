//! The paper-reproduction analysis (yield picker, Orowan period, fits) on synthetic curves
//! with known answers, and `plot` / `render` writing PNGs that are decoded back.

use lmp_rs::plot::paper::analysis::{
    fit_line, orowan_period, oscillation_period, periodic_centre, periodic_concentration,
    pick_yield, unwrap_periodic, YieldRule,
};
use lmp_rs::plot::{plot_main, render_main};

fn grid(n: usize, dg: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dg).collect()
}

/// Elastic rise from a negative residual to a first peak at gamma_p, then a Peierls-like
/// oscillation (period 4e-3) whose later peaks are higher than the first (as at mu_p 0.01).
fn glide_curve(gamma: &[f64], gamma_p: f64, peak: f64) -> Vec<f64> {
    gamma
        .iter()
        .map(|&g| {
            if g <= gamma_p {
                -0.05 * peak + 1.05 * peak * g / gamma_p
            } else {
                let phase = ((g - gamma_p) / 4e-3).fract();
                // drop by 5 % over the first half period, recover and rise slowly
                let base = peak * (1.0 + 2.0 * (g - gamma_p));
                base * (1.0 - 0.05 * (std::f64::consts::PI * phase).sin())
                    + 0.02 * peak * (g - gamma_p) / 4e-3
            }
        })
        .collect()
}

#[test]
fn yield_is_the_first_peak_not_a_later_higher_one() {
    let g = grid(2000, 1e-5); // gamma 0 .. 0.02
    let s = glide_curve(&g, 4.5e-3, 1.6e-4);
    assert!(
        s.iter().cloned().fold(f64::MIN, f64::max) > 1.6e-4 * 1.01,
        "later peaks are higher"
    );
    let y = pick_yield(&g, &s, YieldRule::default()).expect("a peak");
    assert!((y.gamma - 4.5e-3).abs() < 1.5e-5, "gamma_Y = {}", y.gamma);
    assert!((y.sigma - 1.6e-4).abs() < 1e-8, "sigma_Y = {}", y.sigma);
}

#[test]
fn start_up_spike_is_skipped() {
    let g = grid(2000, 1e-5);
    let mut s = glide_curve(&g, 4.5e-3, 1.6e-4);
    // an inertial spike right after the wall starts, 3x the real yield stress
    for (i, v) in s.iter_mut().enumerate().take(15).skip(5) {
        *v = 4.8e-4 * (1.0 - (i as f64 - 10.0).abs() / 6.0);
    }
    let y = pick_yield(&g, &s, YieldRule::default()).expect("a peak");
    assert!((y.gamma - 4.5e-3).abs() < 1.5e-5, "gamma_Y = {}", y.gamma);
    // without the skip the spike would be taken: the rule is what removes it
    let naive = YieldRule {
        gamma_skip: 0.0,
        ..YieldRule::default()
    };
    let y0 = pick_yield(&g, &s, naive).expect("a peak");
    assert!(y0.gamma < 2e-4, "naive pick at {}", y0.gamma);
}

#[test]
fn wiggle_overtaken_within_the_window_is_not_a_peak() {
    let g = grid(1500, 1e-5);
    // linear rise with a small local maximum at 2e-3 that the rise overtakes by 2.5e-3,
    // then the real peak at 8e-3
    let s: Vec<f64> = g
        .iter()
        .map(|&x| {
            let wig = 2e-6 * (-((x - 2e-3) / 1e-4).powi(2)).exp();
            if x <= 8e-3 {
                x * 1e-2 + wig
            } else {
                8e-5 - (x - 8e-3) * 1e-2
            }
        })
        .collect();
    let y = pick_yield(&g, &s, YieldRule::default()).expect("a peak");
    assert!((y.gamma - 8e-3).abs() < 1.5e-5, "gamma_Y = {}", y.gamma);
    // a curve still rising at its end has no yield point
    assert!(pick_yield(&g[..700], &s[..700], YieldRule::default()).is_none());
    // a curve that never gets positive has none either
    let neg: Vec<f64> = s.iter().map(|v| -v - 1.0).collect();
    assert!(pick_yield(&g, &neg, YieldRule::default()).is_none());
}

#[test]
fn line_fit_recovers_slope_and_intercept() {
    let x = [0.0, 0.01, 0.02, 0.05, 0.075, 0.1];
    let y: Vec<f64> = x.iter().map(|m| 9.8e-6 + 1.5e-2 * m).collect();
    let f = fit_line(&x, &y).unwrap();
    assert!((f.a - 9.8e-6).abs() < 1e-15 && (f.b - 1.5e-2).abs() < 1e-13);
    assert!(f.se_b < 1e-12);
    // with alternating +-1e-6 scatter the slope's standard error is positive and small
    let yn: Vec<f64> = y
        .iter()
        .enumerate()
        .map(|(i, v)| v + if i % 2 == 0 { 1e-6 } else { -1e-6 })
        .collect();
    let g = fit_line(&x, &yn).unwrap();
    assert!(g.se_b > 0.0 && g.se_b < 1e-4 && (g.b - 1.5e-2).abs() < 1e-4);
    assert!(fit_line(&[1.0, 1.0], &[2.0, 3.0]).is_none());
}

#[test]
fn orowan_period_of_a_sawtooth() {
    // core at x = x0 + v t wrapped into [0, L): period L / v in t
    let l = 24.0 * 0.95e-3;
    let period = 24.0 / 25.0;
    let v = l / period;
    let t = grid(300, 0.01); // 3.1 passes
    let wrapped: Vec<f64> = t
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let jitter = 2e-4 * l * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
            (0.3 * l + v * t + jitter).rem_euclid(l)
        })
        .collect();
    assert!(wrapped.iter().any(|&x| x < 0.1 * l) && wrapped.iter().any(|&x| x > 0.9 * l));
    let g = orowan_period(&t, &wrapped, l).unwrap();
    assert!(
        (g.period - period).abs() < 1e-3 * period,
        "period {}",
        g.period
    );
    assert!(g.rms < 1e-3, "steady glide, rms {}", g.rms);
    // gliding to -x gives the same period
    let back: Vec<f64> = wrapped.iter().map(|x| (l - x).rem_euclid(l)).collect();
    let gb = orowan_period(&t, &back, l).unwrap();
    assert!((gb.period - period).abs() < 1e-3 * period && gb.fit.b < 0.0);
    // a core stuck for half the time, then gliding fast, is far from a straight line
    let stick: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t < 1.5 {
                0.3 * l
            } else {
                (0.3 * l + 3.0 * v * (t - 1.5)).rem_euclid(l)
            }
        })
        .collect();
    let gs = orowan_period(&t, &stick, l).unwrap();
    assert!(gs.rms > 0.2, "stick-then-jump rms {}", gs.rms);
    // unwrapping keeps NaN holes without losing count of the wraps
    let mut holed = wrapped.clone();
    holed[100] = f64::NAN;
    let u = unwrap_periodic(&holed, l);
    assert!(u[100].is_nan());
    assert!((u[299] - (0.3 * l + v * t[299])).abs() < 1e-3 * l);
}

#[test]
fn oscillation_period_of_a_sawtooth_stress() {
    // sigma rises linearly and drops (stick-slip), period 1/25
    let t = grid(2000, 1e-4);
    let y: Vec<f64> = t
        .iter()
        .map(|&t| ((t * 25.0).fract() - 0.5) * 1e-5)
        .collect();
    let p = oscillation_period(&t, &y, 1e-6).unwrap();
    assert!((p - 0.04).abs() < 2e-4, "period {p}");
    // irregular stick-slip: teeth of 0.02, 0.02, 0.08 (mid-tooth crossings 0.02, 0.05,
    // 0.05 apart) have no single period
    let mut irregular = Vec::new();
    let mut t0 = 0.0;
    for k in 0..40 {
        let gap = if k % 3 == 2 { 0.08 } else { 0.02 };
        for i in 0..20 {
            irregular.push((t0 + gap * i as f64 / 20.0, (i as f64 / 20.0 - 0.5) * 1e-5));
        }
        t0 += gap;
    }
    let (ti, yi): (Vec<f64>, Vec<f64>) = irregular.into_iter().unzip();
    assert!(oscillation_period(&ti, &yi, 1e-6).is_none());
    let flat = vec![1.0; 50];
    assert!(oscillation_period(&t[..50], &flat, 0.1).is_none());
}

#[test]
fn periodic_centre_straddles_the_face() {
    let c = periodic_centre(&[9.8, 9.9, 0.1, 0.2], 10.0).unwrap();
    assert!((c - 10.0).abs() < 1e-9 || c.abs() < 1e-9, "centre {c}");
    let c = periodic_centre(&[4.0, 5.0, 6.0], 10.0).unwrap();
    assert!((c - 5.0).abs() < 1e-9);
    assert!(periodic_centre(&[], 10.0).is_none());
    // concentration: one point 1; evenly over a fraction f of the box sin(pi f) / (pi f)
    assert!((periodic_concentration(&[3.0], 10.0) - 1.0).abs() < 1e-12);
    let spread = |f: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| f * 10.0 * (i as f64 + 0.5) / n as f64)
            .collect()
    };
    for f in [0.25, 0.5, 1.0] {
        let want = (std::f64::consts::PI * f).sin() / (std::f64::consts::PI * f);
        let got = periodic_concentration(&spread(f, 400), 10.0);
        assert!((got - want).abs() < 1e-4, "f {f}: {got} vs {want}");
    }
    assert_eq!(periodic_concentration(&[], 10.0), 0.0);
}

fn decode(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(img: &(u32, u32, Vec<u8>), x: u32, y: u32) -> [u8; 3] {
    let i = ((y * img.0 + x) * 3) as usize;
    [img.2[i], img.2[i + 1], img.2[i + 2]]
}

fn args(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

const LOG: &str = "LAMMPS (29 Sep 2021 - Update 2)\n\
Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\n\
Step v_gamma v_sxy v_syy \n\
0 0 -5 -9000 \n\
100 0.001 10 -9100 \n\
200 0.002 20 -9200 \n\
Loop time of 0.1 on 1 procs for 200 steps with 585 atoms\n\
Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\n\
Step v_gamma v_sxy v_syy \n\
200 0.002 20 -9200 \n\
300 0.003 15 -9300 \n\
Loop time of 0.1 on 1 procs for 100 steps with 585 atoms\n";

#[test]
fn plot_writes_a_png_of_the_requested_size_with_the_curve() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log.lammps");
    std::fs::write(&log, LOG).unwrap();
    let out = dir.path().join("p.png");
    let (l, o) = (log.to_str().unwrap(), out.to_str().unwrap());
    let code = plot_main(&args(&[
        l, "--x", "v_gamma", "--y", "v_sxy", "--size", "640x480", "-o", o,
    ]));
    assert_eq!(code, 0);
    let img = decode(&out);
    assert_eq!((img.0, img.1), (640, 480));
    // the single series is drawn in ramp(0, 1) = HSL(240, 0.85, 0.45) = (17, 17, 212)
    let blue = img.2.chunks(3).filter(|p| p == &[17, 17, 212]).count();
    assert!(blue > 200, "{blue} pixels of the series colour");
    assert_eq!(pixel(&img, 2, 2), [255, 255, 255]);
    // two columns, log y, second run only
    let code = plot_main(&args(&[
        l,
        "--x",
        "v_gamma",
        "--y",
        "v_sxy,v_syy",
        "--logy",
        "--run",
        "2",
        "-o",
        o,
    ]));
    assert_eq!(code, 0);
    assert_eq!((decode(&out).0, decode(&out).1), (900, 600));
    // bad input: exit code 1, no panic
    for bad in [
        vec![l, "--x", "v_gamma", "--y", "nope", "-o", o],
        vec![l, "--x", "v_gamma", "--y", "v_sxy", "--run", "3", "-o", o],
        vec![l, "--x", "v_gamma", "--y", "v_sxy"],
        vec![l, "--x", "v_gamma", "--y", "v_sxy", "--size", "9x", "-o", o],
        vec!["/nonexistent/log", "--x", "a", "--y", "b", "-o", o],
        vec![l, "--x"],
    ] {
        assert_eq!(plot_main(&args(&bad)), 2, "{bad:?}");
    }
}

fn dump_text() -> String {
    // box 0..10 x 0..5; atom 1 (Z = 6) at (2.5, 2.5), atom 2 (Z = 4) at (7.5, 2.5), d = 1
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 10\n0 5\n-0.5 0.5\n\
ITEM: ATOMS id type x y c_zc\n1 1 2.5 2.5 6\n2 1 7.5 2.5 4\n\
ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 10\n0 5\n-0.5 0.5\n\
ITEM: ATOMS id type x y c_zc\n1 1 2.5 1.0 4\n2 1 7.5 1.0 6\n"
        .to_string()
}

#[test]
fn render_colours_discs_at_the_atom_positions() {
    let dir = tempfile::tempdir().unwrap();
    let dump = dir.path().join("dump.t");
    std::fs::write(&dump, dump_text()).unwrap();
    let out = dir.path().join("r.png");
    let (d, o) = (dump.to_str().unwrap(), out.to_str().unwrap());
    let code = render_main(&args(&[
        d,
        "--frame",
        "100",
        "--color",
        "c_zc",
        "--discrete",
        "6",
        "--diameter",
        "1",
        "--width",
        "408",
        "--title",
        "",
        "-o",
        o,
    ]));
    assert_eq!(code, 0);
    let img = decode(&out);
    assert_eq!(img.0, 408);
    // layout: 4 px border, then the box plus half a diameter on each side fills the width:
    // scale = (408 - 8) / (10 + 1) px per unit, box corner at 4 + 0.5 * scale
    let scale = 400.0 / 11.0;
    let px = |x: f64| (4.0 + 0.5 * scale + x * scale).round() as u32;
    let py = |y: f64| (4.0 + 0.5 * scale + (5.0 - y) * scale).round() as u32;
    assert_eq!(img.1, (8.0 + 6.0 * scale + 2.0_f64).ceil() as u32);
    assert_eq!(
        pixel(&img, px(2.5), py(2.5)),
        [255, 236, 139],
        "Z = 6 is light yellow"
    );
    assert_eq!(
        pixel(&img, px(7.5), py(2.5)),
        [214, 39, 40],
        "Z != 6 is red"
    );
    assert_eq!(
        pixel(&img, px(5.0), py(2.5)),
        [255, 255, 255],
        "empty space is white"
    );
    // the last frame by default: the colours have swapped and the atoms moved down
    assert_eq!(
        render_main(&args(&[
            d,
            "--color",
            "c_zc",
            "--discrete",
            "6",
            "--diameter",
            "1",
            "--width",
            "408",
            "--title",
            "",
            "-o",
            o
        ])),
        0
    );
    let img = decode(&out);
    assert_eq!(pixel(&img, px(2.5), py(1.0)), [214, 39, 40]);
    assert_eq!(pixel(&img, px(7.5), py(1.0)), [255, 236, 139]);
    assert_eq!(pixel(&img, px(2.5), py(2.5)), [255, 255, 255]);
    // bad input: exit code 1, no panic
    for bad in [
        vec![d, "--color", "c_zc", "-o", o],                    // no size
        vec![d, "--color", "nope", "--diameter", "1", "-o", o], // no such column
        vec![
            d,
            "--frame",
            "150",
            "--color",
            "c_zc",
            "--diameter",
            "1",
            "-o",
            o,
        ],
        vec![d, "--color", "c_zc", "--diameter", "-1", "-o", o],
        vec![d, "--color", "c_zc", "--diameter", "1"],
    ] {
        assert_eq!(render_main(&args(&bad)), 2, "{bad:?}");
    }
    // a zero-width box would give an unbounded pixel scale
    let flat = dump_text().replace("\n0 10\n", "\n3 3\n");
    std::fs::write(&dump, flat).unwrap();
    assert_eq!(
        render_main(&args(&[d, "--color", "c_zc", "--diameter", "1", "-o", o])),
        2
    );
    std::fs::write(&dump, "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n").unwrap();
    assert_eq!(
        render_main(&args(&[d, "--color", "c_zc", "--diameter", "1", "-o", o])),
        2
    );
}

#[test]
fn thermo_columns_joins_runs_and_drops_the_repeated_boundary_row() {
    use lmp_rs::plot::thermo_columns;
    let all = thermo_columns(LOG, &["Step", "v_sxy"], None).unwrap();
    assert_eq!(all[0], [0.0, 100.0, 200.0, 300.0]);
    assert_eq!(all[1], [-5.0, 10.0, 20.0, 15.0]);
    let second = thermo_columns(LOG, &["Step"], Some(2)).unwrap();
    assert_eq!(second[0], [200.0, 300.0]);
    assert!(thermo_columns(LOG, &["Step"], Some(0)).is_err());
    assert!(thermo_columns(LOG, &["nope"], None).is_err());
    assert!(thermo_columns("no thermo here", &["Step"], None).is_err());
}

/// A 3-D frame (box 0..10 on each axis, periodic in x and y): A at z 2 and B at z 8 on
/// the same x-y spot, C crossing the periodic x face, D outside the box in x (unwrapped).
fn dump_3d() -> String {
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n\
ITEM: ATOMS id type x y z c_v\n1 1 5 5 2 1\n2 1 5 5 8 2\n3 1 9.8 2 5 1\n4 1 10.3 7 5 1\n"
        .to_string()
}

#[test]
fn render_shows_a_plane_a_slab_and_wraps_periodic_faces() {
    let dir = tempfile::tempdir().unwrap();
    let dump = dir.path().join("dump.3d");
    std::fs::write(&dump, dump_3d()).unwrap();
    let out = dir.path().join("r.png");
    let (d, o) = (dump.to_str().unwrap(), out.to_str().unwrap());
    let draw = |extra: &[&str]| {
        let mut a = vec![
            d,
            "--color",
            "c_v",
            "--discrete",
            "1",
            "--diameter",
            "1",
            "--width",
            "408",
            "--title",
            "",
            "-o",
            o,
        ];
        a.extend_from_slice(extra);
        assert_eq!(render_main(&args(&a)), 0, "{extra:?}");
        decode(&out)
    };
    // both axes of the picture span 10 plus one diameter: scale as in the 2-D test
    let scale = 400.0 / 11.0;
    let px = |x: f64| (4.0 + 0.5 * scale + x * scale).round() as u32;
    let py = |y: f64| (4.0 + 0.5 * scale + (10.0 - y) * scale).round() as u32;
    const YELLOW: [u8; 3] = [255, 236, 139];
    const RED: [u8; 3] = [214, 39, 40];
    const WHITE: [u8; 3] = [255, 255, 255];
    // side view x-z: A low, B high
    let img = draw(&["--plane", "xz"]);
    assert_eq!(pixel(&img, px(5.0), py(2.0)), YELLOW, "A at z 2");
    assert_eq!(pixel(&img, px(5.0), py(8.0)), RED, "B at z 8");
    // top view, slabs in z: only A below 4, only B above 6
    assert_eq!(pixel(&draw(&["--slab", "0:4"]), px(5.0), py(5.0)), YELLOW);
    assert_eq!(pixel(&draw(&["--slab", "6:10"]), px(5.0), py(5.0)), RED);
    // periodic x: C's image inside the left face, nothing beyond the right face; D wrapped
    let img = draw(&[]);
    assert_eq!(pixel(&img, px(9.6), py(2.0)), YELLOW, "C itself");
    assert_eq!(pixel(&img, px(0.1), py(2.0)), YELLOW, "C's periodic image");
    assert_eq!(pixel(&img, px(10.2), py(2.0)), WHITE, "C cut at the face");
    assert_eq!(
        pixel(&img, px(0.3), py(7.0)),
        YELLOW,
        "D wrapped into the box"
    );
    for bad in [
        ["--plane", "zx"],
        ["--slab", "4"],
        ["--slab", "5:1"],
        ["--slab", "a:b"],
    ] {
        let mut a = vec![d, "--color", "c_v", "--diameter", "1", "-o", o];
        a.extend_from_slice(&bad);
        assert_eq!(render_main(&args(&a)), 2, "{bad:?}");
    }
}

/// A title longer than the picture is shrunk to fit: no ink in the top row or at the
/// right edge, and some ink in the title band.
#[test]
fn render_keeps_a_long_title_inside_the_frame() {
    let dir = tempfile::tempdir().unwrap();
    let dump = dir.path().join("dump.3d");
    std::fs::write(&dump, dump_3d()).unwrap();
    let out = dir.path().join("r.png");
    let (d, o) = (dump.to_str().unwrap(), out.to_str().unwrap());
    let title = "a very long title that would run far past the right edge of a small picture";
    let a = [
        d,
        "--color",
        "c_v",
        "--diameter",
        "1",
        "--width",
        "300",
        "--title",
        title,
        "-o",
        o,
    ];
    assert_eq!(render_main(&args(&a)), 0);
    let img = decode(&out);
    let band = (300 / 24).clamp(14, 30);
    let dark = |x: u32, y: u32| pixel(&img, x, y).iter().all(|&c| c < 128);
    assert!((0..img.0).all(|x| !dark(x, 0)), "ink in the top row");
    assert!(
        (0..band).all(|y| (img.0 - 4..img.0).all(|x| !dark(x, y))),
        "ink at the right edge"
    );
    assert!(
        (0..band).any(|y| (0..img.0).any(|x| dark(x, y))),
        "no title drawn"
    );
}
