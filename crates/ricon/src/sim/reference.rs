//! The reference an arm run follows: one row of q, q̇, q̈ per control step, built from a held
//! set-point, a sampled trajectory or given rows. The number of rows follows the one sampling
//! rule of [`crate::trajectory::sample_count`].

use crate::error::{check_finite, check_time_step, check_vector, invalid, Error, Result};
use crate::trajectory::{sample_count, sample_times, Trajectory};

/// A sampled reference motion of an arm: K rows of n joint positions, velocities and
/// accelerations, one row per control step.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Joint positions, K × n row-major (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities, K × n.
    pub qd: Vec<f64>,
    /// Joint accelerations, K × n.
    pub qdd: Vec<f64>,
}

impl Reference {
    /// Check K ≥ 1 rows of `n` finite values in each of q, q̇ and q̈.
    pub fn new(q: Vec<f64>, qd: Vec<f64>, qdd: Vec<f64>, n: usize) -> Result<Self> {
        let steps = q.len() / n.max(1);
        if steps == 0 || q.len() != steps * n {
            return Err(Error::Shape {
                arg: "reference",
                expected: format!("(K, {n}) with K ≥ 1"),
                got: format!("{} values", q.len()),
            });
        }
        for (arg, r) in [
            ("reference q", &q),
            ("reference qd", &qd),
            ("reference qdd", &qdd),
        ] {
            check_vector(arg, r, steps * n)?;
        }
        Ok(Reference { q, qd, qdd })
    }

    /// Number of samples K.
    pub fn steps(&self, n: usize) -> usize {
        self.q.len() / n
    }

    /// The initial state [q_d(0); q̇_d(0)].
    pub fn start(&self, n: usize) -> Vec<f64> {
        [&self.q[..n], &self.qd[..n]].concat()
    }

    /// The set-point `q` (n,) held at rest for `t_end` seconds, sampled every `dt` seconds.
    pub fn hold(q: &[f64], dt: f64, t_end: Option<f64>) -> Result<Self> {
        check_time_step("dt", dt)?;
        let n = q.len();
        let k = sample_count(held_span(t_end)?, dt, 3 * n)?;
        check_finite("reference", q)?;
        Self::new(q.repeat(k), vec![0.0; k * n], vec![0.0; k * n], n)
    }

    /// `traj` for an arm of `n` joints sampled every `dt` seconds from its start: for `t_end`
    /// seconds when given (holding its end after it), else over its duration.
    pub fn sample(traj: &Trajectory, n: usize, dt: f64, t_end: Option<f64>) -> Result<Self> {
        check_time_step("dt", dt)?;
        if traj.dof() != n {
            return Err(Error::Shape {
                arg: "reference",
                expected: format!("({n},) per sample, one value per joint"),
                got: format!(
                    "({},) from a trajectory of {} joints",
                    traj.dof(),
                    traj.dof()
                ),
            });
        }
        let span = match t_end {
            None => traj.duration(),
            Some(_) => held_span(t_end)?,
        };
        let times = sample_times(traj.start(), span, dt, 3 * n)?;
        let mut rows = [0, 1, 2].map(|_| vec![0.0; times.len() * n]);
        for (order, r) in rows.iter_mut().enumerate() {
            traj.sample(&times, order, r)?;
        }
        let [q, qd, qdd] = rows;
        Self::new(q, qd, qdd, n)
    }
}

/// `t_end`, which must be given, finite and > 0 (s).
fn held_span(t_end: Option<f64>) -> Result<f64> {
    match t_end {
        Some(t) if t.is_finite() && t > 0.0 => Ok(t),
        other => Err(invalid(
            "t_end",
            "a finite duration > 0 s",
            other.map_or("none".into(), |t| t.to_string()),
        )),
    }
}
