//! The one rule that turns a time span and a time step into samples.
//!
//! A span of `span` seconds sampled every `dt` gives the times 0, dt, 2·dt, … up to and including
//! `span` when it lies on the grid within a relative 1e-9: floor(span/dt + 1e-9) + 1 samples. So
//! one second at 1 ms gives 1001 samples, whether it is a trajectory's duration or a set-point's
//! `t_end`.

use crate::error::{check_time_step, invalid, Result};

/// The most values a sampled grid may hold (10⁹ f64, 8 GB): a guard against a mistyped `dt` or
/// `t_end`, checked before anything is allocated.
pub const MAX_SAMPLE_VALUES: f64 = 1e9;

/// Number of samples of `span` seconds (≥ 0) every `dt` seconds, each of `width` values, by the
/// rule of this module; refused above [`MAX_SAMPLE_VALUES`] values.
pub fn sample_count(span: f64, dt: f64, width: usize) -> Result<usize> {
    check_time_step("dt", dt)?;
    let k = (span / dt + 1e-9).floor() + 1.0;
    let values = k * width.max(1) as f64;
    if k.is_nan() || values > MAX_SAMPLE_VALUES {
        return Err(invalid(
            "dt",
            format!(
                "at most {MAX_SAMPLE_VALUES:e} values ({} GB)",
                8.0 * MAX_SAMPLE_VALUES / 1e9
            ),
            format!(
                "{dt} s over {span} s: {k} samples of {width} values ({:.3e} bytes)",
                8.0 * values
            ),
        ));
    }
    Ok(k as usize)
}

/// The sample times start, start + dt, … of a span of `span` seconds (s), for samples of `width`
/// values each (the size guard of [`sample_count`]).
pub fn sample_times(start: f64, span: f64, dt: f64, width: usize) -> Result<Vec<f64>> {
    let k = sample_count(span, dt, width)?;
    Ok((0..k).map(|i| start + i as f64 * dt).collect())
}
