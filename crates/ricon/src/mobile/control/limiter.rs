//! Velocity and acceleration limits on unicycle commands (Kanayama et al. 1990, §V: the
//! commanded speeds are bounded, and so are their changes per control period, so that the
//! wheels can follow them).
//!
//! Each period the command (v, ω) is first clipped to |v| ≤ v_max, |ω| ≤ ω_max, then moved from
//! the previous output by at most a_max·dt and α_max·dt. The first command after a reset is
//! only clipped.

use crate::error::{check_positive, Result};

/// Bounds on |v|, |ω| and their changes per control period, with the previous output.
#[derive(Debug, Clone, PartialEq)]
pub struct Limiter {
    v_max: f64,
    omega_max: f64,
    accel_max: f64,
    alpha_max: f64,
    dt: f64,
    last: Option<[f64; 2]>,
}

impl Limiter {
    /// Limits |v| ≤ `v_max` (m/s), |ω| ≤ `omega_max` (rad/s), |Δv| ≤ `accel_max`·dt (m/s²),
    /// |Δω| ≤ `alpha_max`·dt (rad/s²) per control period `dt` (s); each finite and > 0
    /// (`f64::INFINITY` is refused: leave a bound out by giving a large value).
    pub fn new(
        v_max: f64,
        omega_max: f64,
        accel_max: f64,
        alpha_max: f64,
        dt: f64,
    ) -> Result<Self> {
        for (arg, value) in [
            ("v_max", v_max),
            ("omega_max", omega_max),
            ("accel_max", accel_max),
            ("alpha_max", alpha_max),
            ("dt", dt),
        ] {
            check_positive(arg, value)?;
        }
        Ok(Limiter {
            v_max,
            omega_max,
            accel_max,
            alpha_max,
            dt,
            last: None,
        })
    }

    /// Limit `command` = [v, ω] in place and remember it as the previous output.
    pub fn apply(&mut self, command: &mut [f64; 2]) {
        let bounds = [self.v_max, self.omega_max];
        let rates = [self.accel_max * self.dt, self.alpha_max * self.dt];
        for i in 0..2 {
            let mut c = command[i].clamp(-bounds[i], bounds[i]);
            if let Some(last) = self.last {
                c = c.clamp(last[i] - rates[i], last[i] + rates[i]);
            }
            command[i] = c;
        }
        self.last = Some(*command);
    }

    /// Forget the previous output.
    pub fn reset(&mut self) {
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clips_values_then_rates() {
        let mut l = Limiter::new(1.0, 2.0, 10.0, 20.0, 0.01).unwrap();
        let mut c = [5.0, -5.0];
        l.apply(&mut c);
        assert_eq!(c, [1.0, -2.0]);
        let mut c = [-1.0, 2.0];
        l.apply(&mut c);
        assert!((c[0] - 0.9).abs() < 1e-15 && (c[1] + 1.8).abs() < 1e-15);
    }
}
