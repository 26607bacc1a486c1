//! CTP, the controllable path of a taught robot (SCOPE chapter 1): straight Cartesian lines
//! (Paul's drive, rest to rest) whose intermediate points are solved by the inverse kinematics of
//! one configuration branch, chained from the arm's joint values. [`ClosedForm`] is that solver
//! for a PUMA-type arm; [`super::Program::play`] and the language bindings both build CTP moves
//! here.

use nalgebra::Matrix4;

use super::cartesian::{CartesianPath, Orientation, Timing};
use super::modes::unwrap_towards;
use super::piecewise::{check_positive, Trajectory};
use super::spline::{cubic_spline, SplineEnds};
use crate::arm::ik::{Config, IkOptions, Puma560Ik};
use crate::arm::kinematics::forward_kinematics_pose;
use crate::arm::{ArmData, ArmModel};
use crate::error::{check_time_step, check_vector, Error, Result};
use crate::spatial::Pose;

/// The inverse kinematics of one configuration branch: joint values for a world pose, `near` being
/// the joint values the solution should be continuous with.
pub trait BranchIk {
    fn solve(
        &mut self,
        model: &ArmModel,
        data: &mut ArmData,
        pose: &Pose,
        near: &[f64],
    ) -> Result<Vec<f64>>;
}

impl<F> BranchIk for F
where
    F: FnMut(&ArmModel, &mut ArmData, &Pose, &[f64]) -> Result<Vec<f64>>,
{
    fn solve(
        &mut self,
        model: &ArmModel,
        data: &mut ArmData,
        pose: &Pose,
        near: &[f64],
    ) -> Result<Vec<f64>> {
        self(model, data, pose, near)
    }
}

/// CTP: from joint values `q0` along the straight line (Paul's drive, rest to rest) to pose `goal`
/// in `duration` seconds, with intermediate points every `dt` computed by `ik`; the joint
/// trajectory is the clamped cubic spline through them, at rest at both ends.
pub fn controlled_path(
    model: &ArmModel,
    data: &mut ArmData,
    q0: &[f64],
    goal: &Matrix4<f64>,
    duration: f64,
    dt: f64,
    ik: &mut dyn BranchIk,
) -> Result<Trajectory> {
    let n = model.dof();
    check_vector("q0", q0, n)?;
    check_positive("duration", duration)?;
    check_time_step("dt", dt)?;
    let start = forward_kinematics_pose(model, data, q0).to_homogeneous();
    let line = CartesianPath::new(
        &[start, *goal],
        &[0.0, duration],
        0.0,
        Timing::Quintic,
        Orientation::Drive,
    )?;
    let steps = (duration / dt).ceil();
    if steps > 1e7 {
        return Err(Error::InvalidArgument {
            arg: "dt",
            expected: format!("at most 10^7 intermediate points over {duration} s"),
            got: format!("dt = {dt:e} s ({steps:e} points)"),
        });
    }
    let k = (steps as usize).max(2);
    let times: Vec<f64> = (0..=k).map(|i| duration * i as f64 / k as f64).collect();
    let mut samples = q0.to_vec();
    let mut near = q0.to_vec();
    for (i, &t) in times.iter().enumerate().skip(1) {
        let mut q =
            ik.solve(model, data, &line.pose(t), &near)
                .map_err(|e| Error::Unreachable {
                    reason: format!("CTP line at t = {t:.4} s of {duration} s (sample {i}): {e}"),
                })?;
        unwrap_towards(model, &mut q, &near);
        samples.extend_from_slice(&q);
        near = q;
    }
    // The line starts where the arm is; its first inverse solution must be the arm's own branch.
    let mut first = ik.solve(model, data, &line.pose(0.0), q0)?;
    unwrap_towards(model, &mut first, q0);
    if let Some(j) = (0..n).find(|&j| (first[j] - q0[j]).abs() > 1e-6) {
        return Err(Error::InvalidArgument {
            arg: "config",
            expected: "a branch that contains the arm's current joint values".into(),
            got: format!("joint {j} at {} where the arm is at {}", first[j], q0[j]),
        });
    }
    let rest = SplineEnds::Clamped {
        qd0: vec![0.0; n],
        qd1: vec![0.0; n],
    };
    cubic_spline(&samples, n, &times, &rest)
}

/// CTP through `goals`: from joint values `q0` one straight line per world pose (4 × 4), each in
/// its `durations` entry (s) with intermediate points every `dt` s solved by `ik`; the moves are
/// concatenated into one trajectory from t = 0, at rest at every goal.
pub fn ctp(
    model: &ArmModel,
    data: &mut ArmData,
    q0: &[f64],
    goals: &[Matrix4<f64>],
    durations: &[f64],
    dt: f64,
    ik: &mut dyn BranchIk,
) -> Result<Trajectory> {
    if durations.len() != goals.len() {
        return Err(Error::Shape {
            arg: "durations",
            expected: format!("({},), one per pose", goals.len()),
            got: format!("({},)", durations.len()),
        });
    }
    check_vector("q0", q0, model.dof())?;
    let mut traj = Trajectory::constant(q0, 0.0, 0.0)?;
    for (goal, &duration) in goals.iter().zip(durations) {
        let q = traj.at(traj.end(), 0);
        let line = controlled_path(model, data, &q, goal, duration, dt, ik)?;
        traj = traj.concatenate(&line)?;
    }
    Ok(traj)
}

/// The closed-form inverse kinematics of a PUMA-type arm in the branch `config`, as the solver of
/// Cartesian moves: at the wrist singularity θ₄ is kept at the value of the joints it continues.
#[derive(Debug, Clone, Copy)]
pub struct ClosedForm<'a> {
    /// The arm's closed form, built for the model the moves are solved on.
    pub ik: &'a Puma560Ik,
    /// The branch every pose is solved in.
    pub config: Config,
}

impl BranchIk for ClosedForm<'_> {
    fn solve(
        &mut self,
        model: &ArmModel,
        data: &mut ArmData,
        pose: &Pose,
        near: &[f64],
    ) -> Result<Vec<f64>> {
        let options = IkOptions {
            theta4_ref: near[3],
            ..Default::default()
        };
        let s = self
            .ik
            .solve(model, data, &pose.to_homogeneous(), self.config, &options)?;
        match s.failure {
            None => Ok(s.q.to_vec()),
            Some(f) => Err(Error::Unreachable {
                reason: f.to_string(),
            }),
        }
    }
}
