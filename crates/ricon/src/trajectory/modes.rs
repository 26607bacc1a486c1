//! The playback modes of a taught robot (SCOPE chapter 1) as trajectory builders over a list of
//! taught points: PTP "race", JI "proportional" and CP (replay of a densely recorded path); CTP,
//! straight Cartesian lines through the inverse kinematics, is in [`super::ctp`].
//!
//! Every move starts and ends at rest, so the moves concatenate into one trajectory continuous in
//! position and velocity.

use super::lspb::{lspb_limited, Coordination};
use super::pick_and_place::check_points;
use super::piecewise::Trajectory;
use super::spline::{cubic_spline, SplineEnds};
use crate::arm::{ArmModel, JointKind};
use crate::error::Result;

/// Point-to-point through the rows of `points` (m ≥ 2, n joints): each move coordinated as
/// `mode` says under the limits `v_max`, `a_max`, followed by `dwell` seconds at rest.
pub fn point_to_point(
    points: &[f64],
    n: usize,
    v_max: &[f64],
    a_max: &[f64],
    mode: Coordination,
    dwell: f64,
) -> Result<Trajectory> {
    check_points(points, n, 2)?;
    if !(dwell >= 0.0 && dwell.is_finite()) {
        return Err(super::piecewise::positive_error(
            "dwell",
            dwell,
            "a finite dwell ≥ 0 s",
        ));
    }
    let rows: Vec<&[f64]> = points.chunks(n).collect();
    let mut traj = Trajectory::constant(rows[0], 0.0, 0.0)?;
    for w in rows.windows(2) {
        let mv = lspb_limited(w[0], w[1], v_max, a_max, mode, 0.0)?;
        traj = traj.concatenate(&mv)?;
        if dwell > 0.0 {
            traj = traj.concatenate(&Trajectory::constant(w[1], 0.0, dwell)?)?;
        }
    }
    Ok(traj)
}

/// CP: the recorded samples (K × n rows at the K increasing `times`) replayed as the natural cubic
/// spline through them, starting at time zero; sample it at any rate.
pub fn continuous_path(times: &[f64], samples: &[f64], n: usize) -> Result<Trajectory> {
    let traj = cubic_spline(samples, n, times, &SplineEnds::Natural)?;
    Ok(traj.shifted(0.0))
}

/// Move revolute joints of `q` by multiples of 2π to the values nearest `reference`.
pub(crate) fn unwrap_towards(model: &ArmModel, q: &mut [f64], reference: &[f64]) {
    use std::f64::consts::TAU;
    for ((v, r), link) in q.iter_mut().zip(reference).zip(model.links()) {
        if link.kind == JointKind::Revolute {
            *v -= TAU * ((*v - r) / TAU).round();
        }
    }
}
