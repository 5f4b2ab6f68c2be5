//! Numbers the paper reads off its curves: the yield stress (first peak of sigma_xy), the
//! Orowan period of the gliding dislocation, and straight-line fits.

/// How the yield point is picked from a sigma_xy(gamma) curve.
///
/// Rule ("first window maximum"): scanning the rows in order, sigma_Y is the first row i
/// with gamma_i >= `gamma_skip` and sigma_i > 0 whose sigma_i is strictly larger than every
/// other sigma in the strain window [gamma_i - window, gamma_i + window]; the window must
/// be covered by data on the right (a curve still rising at its end has no yield point).
/// `gamma_skip` drops the start-up transient when the wall starts moving; `window` makes a
/// wiggle that is overtaken within `window` not count as a peak. The value is the raw
/// (unsmoothed) sigma at that row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YieldRule {
    pub gamma_skip: f64,
    pub window: f64,
}

impl Default for YieldRule {
    /// gamma_skip 2e-4: the start-up elastic wave crosses the reduced box in ~1e-3 s
    /// (estimate), i.e. gamma ~ 1e-4 at rate 0.05 /s. window 1e-3: under half the Peierls
    /// oscillation period of sigma_xy (alpha d / (H (N_x + 1)) = 3.5e-3 at N_x 24, N_y 12),
    /// so the first glide peak is not swallowed by the next one; `plot --sweep` narrows it
    /// to 0.4 alpha d / (H (N_x + 1)) for larger boxes.
    fn default() -> Self {
        YieldRule {
            gamma_skip: 2e-4,
            window: 1e-3,
        }
    }
}

/// The picked yield point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YieldPoint {
    pub index: usize,
    pub gamma: f64,
    pub sigma: f64,
}

/// Apply [`YieldRule`] to a curve (gamma ascending). Non-finite rows are skipped.
pub fn pick_yield(gamma: &[f64], sigma: &[f64], rule: YieldRule) -> Option<YieldPoint> {
    let n = gamma.len().min(sigma.len());
    let last_gamma = gamma[..n].iter().rev().copied().find(|g| g.is_finite())?;
    for i in 0..n {
        let (g, s) = (gamma[i], sigma[i]);
        if !(g.is_finite() && s.is_finite()) || g < rule.gamma_skip || s <= 0.0 {
            continue;
        }
        if g + rule.window > last_gamma {
            return None;
        }
        let dominates = (0..n).all(|j| {
            j == i
                || !gamma[j].is_finite()
                || !sigma[j].is_finite()
                || (gamma[j] - g).abs() > rule.window
                || sigma[j] < s
        });
        if dominates {
            return Some(YieldPoint {
                index: i,
                gamma: g,
                sigma: s,
            });
        }
    }
    None
}

/// Least-squares line y = a + b x with the standard errors of a and b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    pub a: f64,
    pub b: f64,
    pub se_a: f64,
    pub se_b: f64,
    pub n: usize,
}

/// Ordinary least squares over the finite points; None for fewer than 2 distinct x.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .map(|(&a, &b)| (a, b))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let n = pts.len();
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let (se_a, se_b) = if n > 2 {
        let rss: f64 = pts.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
        let s2 = rss / (nf - 2.0);
        ((s2 * (1.0 / nf + mx * mx / sxx)).sqrt(), (s2 / sxx).sqrt())
    } else {
        (f64::NAN, f64::NAN)
    };
    Some(LineFit {
        a,
        b,
        se_a,
        se_b,
        n,
    })
}

/// Undo periodic wrapping of a position series: a jump larger than half the period is
/// taken as a wrap through the box face. NaN entries (no dislocation found) are kept and
/// do not reset the unwrapping.
pub fn unwrap_periodic(x: &[f64], period: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(x.len());
    let mut shift = 0.0;
    let mut prev: Option<f64> = None;
    for &v in x {
        if !v.is_finite() {
            out.push(f64::NAN);
            continue;
        }
        if let Some(p) = prev {
            let d = v - p;
            if d > 0.5 * period {
                shift -= period;
            } else if d < -0.5 * period {
                shift += period;
            }
        }
        prev = Some(v);
        out.push(v + shift);
    }
    out
}

/// A straight-line fit to a gliding defect's unwrapped position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlideFit {
    /// t-span of one pass through the box: box_len / |velocity|.
    pub period: f64,
    pub fit: LineFit,
    /// RMS distance of the unwrapped positions from the line, in units of box_len: small
    /// for steady glide (site-by-site steps give ~0.3 / N_sites), large for a core that
    /// sticks and then jumps.
    pub rms: f64,
}

/// Orowan period from a wrapped position x(t) of a defect gliding through a periodic box
/// of length `box_len` (a sawtooth): unwrap, fit x = x0 + v t, period = box_len / |v|.
/// Needs the samples to be closer than half a pass apart in x.
pub fn orowan_period(t: &[f64], x_wrapped: &[f64], box_len: f64) -> Option<GlideFit> {
    let xu = unwrap_periodic(x_wrapped, box_len);
    let fit = fit_line(t, &xu)?;
    if fit.b == 0.0 || !fit.b.is_finite() || box_len <= 0.0 {
        return None;
    }
    let res: Vec<f64> = t
        .iter()
        .zip(&xu)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (b - fit.a - fit.b * a).powi(2))
        .collect();
    let rms = (res.iter().sum::<f64>() / res.len().max(1) as f64).sqrt() / box_len;
    Some(GlideFit {
        period: box_len / fit.b.abs(),
        fit,
        rms,
    })
}

/// Mean period of an oscillating signal from its upward crossings of its own mean
/// (linear interpolation between rows): (t_last - t_first) / (crossings - 1). A crossing
/// only counts after the signal has been below mean - `hysteresis` since the previous
/// one, so noise near the mean does not add crossings. Needs 3 crossings, and None when
/// the gaps between crossings scatter by more than 25 % (no single period).
pub fn oscillation_period(t: &[f64], y: &[f64], hysteresis: f64) -> Option<f64> {
    let n = t.len().min(y.len());
    let finite: Vec<usize> = (0..n)
        .filter(|&i| t[i].is_finite() && y[i].is_finite())
        .collect();
    if finite.len() < 3 {
        return None;
    }
    let mean = finite.iter().map(|&i| y[i]).sum::<f64>() / finite.len() as f64;
    let mut crossings = Vec::new();
    let mut armed = false;
    for w in finite.windows(2) {
        let (i, j) = (w[0], w[1]);
        if y[i] < mean - hysteresis {
            armed = true;
        }
        if armed && y[i] < mean && y[j] >= mean {
            let f = (mean - y[i]) / (y[j] - y[i]);
            crossings.push(t[i] + f * (t[j] - t[i]));
            armed = false;
        }
    }
    if crossings.len() < 3 {
        return None;
    }
    let gaps: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    let mean_gap = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let var = gaps.iter().map(|g| (g - mean_gap).powi(2)).sum::<f64>() / gaps.len() as f64;
    // an irregular (stick-slip) signal has no single period
    if var.sqrt() > 0.25 * mean_gap {
        return None;
    }
    Some((crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
}

/// Centre of a set of points on a periodic line [0, box_len): the circular mean, so a
/// cluster straddling the box face is not averaged to the middle of the box.
pub fn periodic_centre(x: &[f64], box_len: f64) -> Option<f64> {
    if x.is_empty() || box_len <= 0.0 {
        return None;
    }
    let k = std::f64::consts::TAU / box_len;
    let (s, c) = x.iter().fold((0.0, 0.0), |(s, c), &v| {
        (s + (k * v).sin(), c + (k * v).cos())
    });
    if s.hypot(c) < 1e-9 * x.len() as f64 {
        return None;
    }
    Some(s.atan2(c).rem_euclid(std::f64::consts::TAU) / k)
}

/// How tightly points cluster on a periodic line: |mean of exp(2 pi i x / box_len)|, 1 for
/// a single point, sin(pi f) / (pi f) for points spread evenly over a fraction f of the
/// box, 0 for an even spread over the whole box (or no points).
pub fn periodic_concentration(x: &[f64], box_len: f64) -> f64 {
    if x.is_empty() || box_len <= 0.0 {
        return 0.0;
    }
    let k = std::f64::consts::TAU / box_len;
    let (s, c) = x.iter().fold((0.0, 0.0), |(s, c), &v| {
        (s + (k * v).sin(), c + (k * v).cos())
    });
    s.hypot(c) / x.len() as f64
}
