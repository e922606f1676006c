//! Comparing a simulated time series with a measured one: crossings, windowed means, RMS
//! differences at the measurement's own sample times, and the high-frequency part of a signal.

use crate::reference::martin_moyce::interpolate;
use crate::reference::table::read_table;
use std::ops::RangeInclusive;
use std::path::Path;

/// Least-squares slope of y against x (NaN when the x values do not spread).
pub fn least_squares_slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx > 0.0 { sxy / sxx } else { f64::NAN }
}

/// Columns `(0, column)` of a reference table, sorted by the first.
pub fn reference_series(path: &Path, column: usize) -> Result<Vec<(f64, f64)>, String> {
    let mut s: Vec<(f64, f64)> = read_table(path)?
        .into_iter()
        .filter(|r| r.len() > column)
        .map(|r| (r[0], r[column]))
        .collect();
    s.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(s)
}

/// The first time the series rises above `threshold` (NaN if never).
pub fn first_above(s: &[(f64, f64)], threshold: f64) -> f64 {
    s.iter()
        .find(|p| p.1 > threshold)
        .map(|p| p.0)
        .unwrap_or(f64::NAN)
}

/// Mean of the values with times in `window`.
pub fn window_mean(s: &[(f64, f64)], window: RangeInclusive<f64>) -> f64 {
    let v: Vec<f64> = s
        .iter()
        .filter(|p| window.contains(&p.0))
        .map(|p| p.1)
        .collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The simulation interpolated at the reference's times inside `window`.
pub fn at_reference_times(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
) -> Vec<(f64, f64, f64)> {
    reference
        .iter()
        .filter(|p| window.contains(&p.0))
        .filter_map(|&(t, r)| interpolate(sim, t).map(|s| (t, s, r)))
        .collect()
}

/// RMS of simulation − reference at the reference's times inside `window`.
pub fn rms_difference(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
) -> f64 {
    let d = at_reference_times(sim, reference, window);
    (d.iter().map(|(_, s, r)| (s - r).powi(2)).sum::<f64>() / d.len().max(1) as f64).sqrt()
}

/// Mean of simulation − reference at the reference's times inside `window`: the bias a
/// quasi-static load shows, insensitive to the timing of sharp peaks.
pub fn mean_difference(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    window: RangeInclusive<f64>,
) -> f64 {
    let d = at_reference_times(sim, reference, window);
    d.iter().map(|(_, s, r)| s - r).sum::<f64>() / d.len().max(1) as f64
}

/// The centred moving average of a series over `width` (in its time unit).
pub fn moving_average(s: &[(f64, f64)], width: f64) -> Vec<(f64, f64)> {
    let (mut lo, mut hi, mut acc) = (0usize, 0usize, 0.0f64);
    s.iter()
        .map(|&(t, _)| {
            while hi < s.len() && s[hi].0 <= t + 0.5 * width {
                acc += s[hi].1;
                hi += 1;
            }
            while s[lo].0 < t - 0.5 * width {
                acc -= s[lo].1;
                lo += 1;
            }
            (t, acc / (hi - lo) as f64)
        })
        .collect()
}

/// RMS of the high-frequency part of a signal in `window`: the signal minus its moving average
/// over `width` (in the time unit of the series). Pressure noise at a wall, separated from the load.
pub fn high_frequency_rms(s: &[(f64, f64)], window: RangeInclusive<f64>, width: f64) -> f64 {
    // Average over the whole series, so that the window's ends see a centred average too.
    let smooth = moving_average(s, width);
    let residuals: Vec<f64> = s
        .iter()
        .zip(&smooth)
        .filter(|(a, _)| window.contains(&a.0))
        .map(|(a, b)| (a.1 - b.1).powi(2))
        .collect();
    (residuals.iter().sum::<f64>() / residuals.len().max(1) as f64).sqrt()
}

/// Mean frequency of the part of `s` faster than a `width` moving average, over `window`, from
/// its zero crossings (crossings / (2 · duration)), in cycles per unit of `s`'s time.
pub fn ringing_frequency(s: &[(f64, f64)], window: RangeInclusive<f64>, width: f64) -> f64 {
    let smooth = moving_average(s, width);
    let r: Vec<(f64, f64)> = s
        .iter()
        .zip(&smooth)
        .filter(|(a, _)| window.contains(&a.0))
        .map(|(a, b)| (a.0, a.1 - b.1))
        .collect();
    let crossings = r.windows(2).filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0)).count();
    let duration = r.last().map_or(0.0, |l| l.0) - r.first().map_or(0.0, |f| f.0);
    crossings as f64 / (2.0 * duration.max(1e-300))
}

#[cfg(test)]
mod tests {
    //! Contract: the moving-average split returns ~zero for a straight line and the amplitude/√2
    //! of a fast sine riding on a slow load.
    use super::*;

    #[test]
    fn ringing_frequency_of_a_fast_sine_on_a_slow_load() {
        // 40 cycles per unit on a slow ramp, sampled 2000 times per unit: read within 2 %.
        let s: Vec<(f64, f64)> = (0..4000)
            .map(|k| {
                let t = k as f64 / 2000.0;
                (t, 0.5 * t + 0.1 * (2.0 * std::f64::consts::PI * 40.0 * t + 0.3).sin())
            })
            .collect();
        let f = ringing_frequency(&s, 0.3..=1.7, 0.2);
        assert!((f - 40.0).abs() < 0.8, "{f}");
    }

    #[test]
    fn high_frequency_part() {
        // A line's centred average is the line (to one sample's rounding at the window's edge:
        // 0.025/51 here).
        let line: Vec<(f64, f64)> = (0..1000)
            .map(|k| (k as f64 * 1e-3, k as f64 * 1e-3))
            .collect();
        assert!(high_frequency_rms(&line, 0.1..=0.9, 0.05) < 1e-3);
        let wavy: Vec<(f64, f64)> = (0..10000)
            .map(|k| {
                let t = k as f64 * 1e-4;
                (
                    t,
                    5.0 * t + 0.3 * (2.0 * std::f64::consts::PI * 400.0 * t).sin(),
                )
            })
            .collect();
        // A 10-period window averages the sine out almost exactly.
        let r = high_frequency_rms(&wavy, 0.1..=0.9, 0.025);
        assert!((r - 0.3 / 2f64.sqrt()).abs() < 0.01, "{r}");
    }
}
