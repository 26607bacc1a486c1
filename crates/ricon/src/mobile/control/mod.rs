//! Wheeled-mobile-robot controllers (SCOPE 6.3, 6.8–6.11).
//!
//! Kinematic laws for a unicycle (posture stabilisation by the polar-coordinate law, trajectory
//! tracking after Kanayama), path following for a car (Samson's path-coordinate laws, pure
//! pursuit, Stanley), path following of a tractor with on-axle trailers in chained form, and the
//! Fierro–Lewis backstepping of a kinematic law into the reduced dynamics. Every controller has an
//! allocation-free `step` for a real-time loop. Poses are [x, y, θ] of the robot frame (the axle
//! midpoint; the rear axle of a car) in the floor frame (m, rad); velocities (v, ω) in m/s, rad/s.
//!
//! ```
//! use ricon::mobile::control::{Kanayama, RefPoint, UnicycleController};
//!
//! let mut law = Kanayama::critically_damped(2.0, 4.0)?; // K_θ = 2√K_y = 4
//! let reference = RefPoint::new([1.0, 0.0, 0.0], 1.0, 0.0);
//! let mut command = [0.0; 2];
//! law.step(0.0, &[0.0, 0.0, 0.0], &reference, &mut command)?;
//! assert_eq!(command, [1.0 + 2.0 * 1.0, 0.0]); // v = v_r cos e_θ + K_x e_x, ω = ω_r
//! assert_eq!(law.lyapunov(), Some(0.5)); // V = e_x²/2
//! # Ok::<(), ricon::Error>(())
//! ```

pub mod backstepping;
pub mod chained_control;
pub mod kanayama;
pub mod limiter;
pub mod path;
pub mod posture;
pub mod pure_pursuit;
pub mod samson;
pub mod stanley;

pub use super::car::Car;
pub use backstepping::Backstepping;
pub use chained_control::{jackknifed, ChainedPathFollower, ChainedStabiliser, TrailerController};
pub use kanayama::{check_moving, tracking_error, Kanayama};
pub use limiter::Limiter;
pub use path::{PathPoint, SampledPath};
pub use posture::PolarPosture;
pub use pure_pursuit::PurePursuit;
pub use samson::{Samson, SamsonLaw};
pub use stanley::Stanley;

use crate::error::{check_vector, invalid, Result};

/// The reference at one instant: posture [x_r, y_r, θ_r], velocities (v_r, ω_r) and their rates
/// (v̇_r, ω̇_r), the latter used only by the dynamic controller. A car's reference curvature is
/// κ_r = ω_r/v_r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefPoint {
    pub pose: [f64; 3],
    pub v: f64,
    pub omega: f64,
    pub accel: [f64; 2],
}

impl RefPoint {
    /// A reference moving at constant velocities (zero rates).
    pub fn new(pose: [f64; 3], v: f64, omega: f64) -> Self {
        RefPoint {
            pose,
            v,
            omega,
            accel: [0.0; 2],
        }
    }

    /// Every element finite.
    pub(crate) fn check(&self) -> Result<()> {
        check_vector("reference.pose", &self.pose, 3)?;
        check_vector(
            "reference.velocities",
            &[self.v, self.omega, self.accel[0], self.accel[1]],
            4,
        )
    }
}

/// A kinematic unicycle controller: velocity commands (v, ω) for the measured pose.
pub trait UnicycleController: Send {
    /// Commands `out` = [v, ω] at time `t` (s) for `pose` and the reference `reference`.
    fn step(
        &mut self,
        t: f64,
        pose: &[f64; 3],
        reference: &RefPoint,
        out: &mut [f64; 2],
    ) -> Result<()>;

    /// Forget internal state (limiter history) before a new run.
    fn reset(&mut self) {}

    /// The controller's Lyapunov function at the last step, where it has one.
    fn lyapunov(&self) -> Option<f64> {
        None
    }

    /// Whether the law loses its convergence when the reference stands still (v_r ≡ 0).
    fn needs_reference_motion(&self) -> bool {
        false
    }
}

/// A car-like robot's path follower: the steering angle for the measured rear-axle pose.
pub trait PathFollower: Send {
    /// Steering angle φ (rad, within the car's limit) at rear-axle `pose` driving at speed `v`
    /// (m/s, ≥ 0: the laws here drive forwards).
    fn step(&mut self, pose: &[f64; 3], v: f64) -> Result<f64>;

    /// Forget the path-projection warm start before a new run.
    fn reset(&mut self);

    /// [s, d, θ̃] of the last step: arc length of the projection (m), signed lateral error (m,
    /// positive left of the path) and heading error θ − θ_path (rad) of the follower's reference
    /// point (the rear axle; the front axle for Stanley).
    fn path_error(&self) -> [f64; 3];
}

/// sin x / x, by its series near 0 where the quotient loses precision.
pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// Finite pose and speed of a path follower's step.
pub(crate) fn check_follower_input(pose: &[f64; 3], v: f64) -> Result<()> {
    check_vector("pose", pose, 3)?;
    check_vector("v", &[v], 1)?;
    if v < 0.0 {
        return Err(invalid("v", "a forward speed ≥ 0 m/s", v.to_string()));
    }
    Ok(())
}
