//! Control of a tractor with n on-axle trailers in its chained form (Sørdalen, "Conversion of
//! the kinematics of a car with n trailers into a chained form", ICRA 1993): following a straight
//! or curved path by the linear chained-form law (Samson 1995; on a curve in the moving tangent
//! frame with the path's derivatives as reference, [`ChainedPathFollower::along`]), and stabilisation to a posture by the
//! σ-process (A. Astolfi, "Discontinuous control of nonholonomic systems", Systems & Control
//! Letters 27, 1996).
//!
//! Both work in a frame [x₀, y₀, θ₀] (the path's start, or the goal), where the chained
//! coordinates of [`OnAxleTrailers`] are z₁ = xₙ (the last axle's abscissa), z_{n+3} = yₙ and
//! z_{n+3−k} = dᵏyₙ/dxₙᵏ, with ż₁ = u₁, ż₂ = u₂, ż_i = z_{i−1} u₁. The forms are regular only for
//! |θₙ − θ₀| < π/2 and hitch angles |θᵢ₋₁ − θᵢ| < π/2; a hitch angle reaching the jackknife limit
//! is reported as an [`Error::Singular`] naming the hitch.
//!
//! **Path following** ([`ChainedPathFollower`]) of the frame's x axis: with xₙ as the independent
//! variable, dz₂/dxₙ = u₂/u₁ =: w is the (n + 2)-th derivative of yₙ, and
//!
//! w = −Σ_{k=0}^{n+1} a_{n+2−k} z_{n+3−k},   (s + λ)^{n+2} = s^{n+2} + a₁ s^{n+1} + … + a_{n+2},
//!
//! makes yₙ(xₙ) decay like e^{−λ xₙ} (every pole at −λ per metre of progress). The tractor drives
//! forwards at speed v₀; u₁ follows from v₀ and u₂ = w·u₁.
//!
//! **Stabilisation** ([`ChainedStabiliser`]) to the frame's origin with every body along θ₀:
//! u₁ = −k z₁ makes z₁ = z₁(0)e^{−kt}, and in the σ-process coordinates ξᵢ = zᵢ/z₁^{i−2}
//! (i = 2 … n + 3) the rest becomes linear and time-invariant, ξ̇₂ = u₂,
//! ξ̇ᵢ = −k ξᵢ₋₁ + (i − 2) k ξᵢ; u₂ = −K ξ places all its poles at −λ (Ackermann's formula), so
//! zᵢ = ξᵢ z₁^{i−2} → 0. The law is discontinuous at z₁ = 0: a start with z₁ = 0 (the last axle
//! on the goal's normal line) away from the goal is refused; the commands are zero once every
//! |zᵢ| is within the tolerance. Rounding ε in zᵢ reaches ξᵢ amplified by |z₁|^{−(i−2)}, so the
//! tolerance should exceed (ε·scale)^{1/(n+1)} by a margin: for positions of order metres about
//! 10⁻⁴ with one trailer, 10⁻³ with two (a tolerance too small ends in a σ-process error).

use nalgebra::DMatrix;

use super::path::SampledPath;
use crate::error::{check_positive, check_vector, invalid, Error, Result};
use crate::mobile::planning::{ChainedForm, OnAxleTrailers, MAX_TRAILERS};
use crate::mobile::trailer::hitch_angles;
use crate::spatial::wrap;

/// A tractor–trailer controller: tractor inputs (v₀, ω₀) for the state [x, y, θ₀, θ₁ … θₙ].
pub trait TrailerController: Send {
    /// Tractor inputs (v₀ m/s, ω₀ rad/s) at `state`.
    fn step(&mut self, state: &[f64]) -> Result<[f64; 2]>;
    /// The chained coordinates (n + 3) of the last step, in the controller's frame.
    fn chained(&self) -> &[f64];
}

/// The first hitch i (1-based) of `state` = [x, y, θ₀ … θₙ] with |θᵢ₋₁ − θᵢ| ≥ `limit` (rad),
/// if any.
pub fn jackknifed(state: &[f64], limit: f64) -> Option<usize> {
    hitch_angles(state.get(2..)?)
        .position(|a| a.abs() >= limit)
        .map(|i| i + 1)
}

/// The chained form in a frame, with the jackknife check and buffers shared by both laws.
#[derive(Debug, Clone, PartialEq)]
struct FrameChained {
    form: OnAxleTrailers,
    frame: [f64; 3],
    jackknife: f64,
    /// The state in the frame and its chained coordinates.
    local: [f64; MAX_TRAILERS + 3],
    z: [f64; MAX_TRAILERS + 3],
}

impl FrameChained {
    fn new(form: OnAxleTrailers, frame: [f64; 3], jackknife: f64) -> Result<Self> {
        check_vector("frame", &frame, 3)?;
        check_positive("jackknife", jackknife)?;
        if jackknife > std::f64::consts::FRAC_PI_2 {
            return Err(invalid(
                "jackknife",
                "a hitch-angle limit ≤ π/2 rad (the chained form is singular there)",
                jackknife.to_string(),
            ));
        }
        Ok(FrameChained {
            form,
            frame,
            jackknife,
            local: [0.0; MAX_TRAILERS + 3],
            z: [0.0; MAX_TRAILERS + 3],
        })
    }

    /// Checks `state` (values, jackknife) and fills `local` and `z`.
    fn update(&mut self, state: &[f64]) -> Result<()> {
        let m = self.form.dim();
        check_vector("state", state, m)?;
        if let Some(i) = jackknifed(state, self.jackknife) {
            return Err(Error::Singular {
                what: "tractor–trailer (jackknife)",
                detail: format!(
                    "hitch {i}: |θ{} − θ{i}| = {} rad reached the limit {} rad",
                    i - 1,
                    wrap(state[1 + i] - state[2 + i]).abs(),
                    self.jackknife
                ),
            });
        }
        let [x0, y0, th0] = self.frame;
        let (s, c) = th0.sin_cos();
        let (dx, dy) = (state[0] - x0, state[1] - y0);
        let local = &mut self.local[..m];
        local[0] = c * dx + s * dy;
        local[1] = -s * dx + c * dy;
        for (l, th) in local[2..].iter_mut().zip(&state[2..]) {
            *l = th - th0;
        }
        self.form.to_chained(local, &mut self.z[..m])
    }

    /// The tractor inputs of the chained inputs `u` at the last state.
    fn physical(&self, u: [f64; 2]) -> Result<[f64; 2]> {
        self.form
            .inputs_to_physical(&self.local[..self.form.dim()], u)
    }

    fn z(&self) -> &[f64] {
        &self.z[..self.form.dim()]
    }
}

/// Line following of a tractor–trailer by the linear chained-form law.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainedPathFollower {
    chained: FrameChained,
    /// a₁ … a_{n+2}.
    coefficients: [f64; MAX_TRAILERS + 2],
    speed: f64,
    /// A curved path to follow instead of the frame's x axis, and the last projection's segment.
    path: Option<(SampledPath, Option<usize>)>,
    /// κ and dκ/ds at the last projection.
    curvature: [f64; 2],
}

impl ChainedPathFollower {
    /// Follow the x axis of `line` = [x₀, y₀, θ₀] at tractor speed `speed` (m/s, > 0) with every
    /// pole at −`rate` (1/m, > 0); a hitch angle of `jackknife` (rad, in (0, π/2]) is refused.
    pub fn new(
        form: OnAxleTrailers,
        line: [f64; 3],
        speed: f64,
        rate: f64,
        jackknife: f64,
    ) -> Result<Self> {
        check_positive("speed", speed)?;
        check_positive("rate", rate)?;
        let order = form.trailers() + 2;
        let mut coefficients = [0.0; MAX_TRAILERS + 2];
        // Binomial coefficients of (s + λ)^order.
        let mut binomial = 1.0;
        for (j, a) in coefficients.iter_mut().enumerate().take(order) {
            binomial *= (order - j) as f64 / (j + 1) as f64;
            *a = binomial * rate.powi(j as i32 + 1);
        }
        Ok(ChainedPathFollower {
            chained: FrameChained::new(form, line, jackknife)?,
            coefficients,
            speed,
            path: None,
            curvature: [0.0; 2],
        })
    }

    /// Follow a curved `path` with the last axle: each step the frame is the path's tangent at
    /// the projection of the last axle, and the chained error is taken relative to the path's
    /// own derivatives there, y = 0, y′ = 0, y″ = κ, y‴ = κ′, y⁗ = 3κ³ (higher ones, and κ″,
    /// taken as zero: exact on lines and circles, second order in the curvature's variation
    /// otherwise), with the (n + 2)-th derivative as feed-forward.
    pub fn along(
        form: OnAxleTrailers,
        path: SampledPath,
        speed: f64,
        rate: f64,
        jackknife: f64,
    ) -> Result<Self> {
        let mut f = Self::new(form, path.poses()[0], speed, rate, jackknife)?;
        f.path = Some((path, None));
        Ok(f)
    }

    /// The path's y⁽ᵏ⁾(0) in its tangent frame at the last projection (zero for a line).
    fn path_derivative(&self, k: usize) -> f64 {
        match (&self.path, k) {
            (Some(_), 2) => self.curvature[0],
            (Some(_), 3) => self.curvature[1],
            (Some(_), 4) => 3.0 * self.curvature[0].powi(3),
            _ => 0.0,
        }
    }
}

impl TrailerController for ChainedPathFollower {
    fn step(&mut self, state: &[f64]) -> Result<[f64; 2]> {
        if let Some((path, hint)) = &mut self.path {
            check_vector("state", state, self.chained.form.dim())?;
            let foot = path.project(self.chained.form.last_axle(state), *hint);
            *hint = Some(foot.segment);
            self.chained.frame = foot.pose;
            self.curvature = [foot.curvature, foot.curvature_rate];
        }
        self.chained.update(state)?;
        let z = self.chained.z();
        let m = z.len();
        // z[m − 1 − k] = dᵏyₙ/dxₙᵏ, against the path's own; w = dz₂/dxₙ = y⁽ᵐ⁻¹⁾.
        let w: f64 = self.path_derivative(m - 1)
            - (0..m - 1)
                .map(|k| self.coefficients[m - 2 - k] * (z[m - 1 - k] - self.path_derivative(k)))
                .sum::<f64>();
        let local = &self.chained.local[..m];
        let [u1, _] = self
            .chained
            .form
            .inputs_to_chained(local, [self.speed, 0.0])?;
        self.chained.physical([u1, w * u1])
    }

    fn chained(&self) -> &[f64] {
        self.chained.z()
    }
}

/// Posture stabilisation of a tractor–trailer by the σ-process in chained form.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainedStabiliser {
    chained: FrameChained,
    k: f64,
    /// The state feedback K of the σ-process coordinates ξ₂ … ξ_{n+3}.
    gains: [f64; MAX_TRAILERS + 2],
    tolerance: f64,
}

impl ChainedStabiliser {
    /// Stabilise to `goal` = [x, y, θ] (the last axle there, every body along θ) with
    /// u₁ = −`k` z₁ (1/s, > 0), the σ-process poles at −`rate` (1/s, > 0), arrival within
    /// `tolerance` (> 0) of every chained coordinate, and the `jackknife` limit as for
    /// [`ChainedPathFollower`].
    pub fn new(
        form: OnAxleTrailers,
        goal: [f64; 3],
        k: f64,
        rate: f64,
        tolerance: f64,
        jackknife: f64,
    ) -> Result<Self> {
        check_positive("k", k)?;
        check_positive("rate", rate)?;
        check_positive("tolerance", tolerance)?;
        let p = form.trailers() + 2;
        let feedback = sigma_feedback(p, k, rate)?;
        let mut gains = [0.0; MAX_TRAILERS + 2];
        gains[..p].copy_from_slice(&feedback);
        Ok(ChainedStabiliser {
            chained: FrameChained::new(form, goal, jackknife)?,
            k,
            gains,
            tolerance,
        })
    }
}

/// Ackermann's formula K = [0 … 0 1]·C⁻¹·(A + λI)^p for the σ-process system of size `p`
/// (ξ̇₂ = u₂, ξ̇ᵢ = −k ξᵢ₋₁ + (i − 2) k ξᵢ), C = [B, AB, …, A^{p−1}B] with B = e₁.
fn sigma_feedback(p: usize, k: f64, rate: f64) -> Result<Vec<f64>> {
    let mut a = DMatrix::zeros(p, p);
    for j in 1..p {
        a[(j, j - 1)] = -k;
        a[(j, j)] = j as f64 * k;
    }
    let mut c = DMatrix::zeros(p, p);
    c[(0, 0)] = 1.0;
    for j in 1..p {
        let next = &a * c.column(j - 1);
        c.set_column(j, &next);
    }
    let shifted = &a + DMatrix::identity(p, p) * rate;
    let mut poly = DMatrix::identity(p, p);
    for _ in 0..p {
        poly = &poly * &shifted;
    }
    let inverse = c.try_inverse().ok_or_else(|| Error::Singular {
        what: "σ-process controllability matrix",
        detail: format!("k = {k}"),
    })?;
    let row = inverse.row(p - 1) * poly;
    Ok(row.iter().copied().collect())
}

impl TrailerController for ChainedStabiliser {
    fn step(&mut self, state: &[f64]) -> Result<[f64; 2]> {
        self.chained.update(state)?;
        let z = self.chained.z();
        if z.iter().all(|v| v.abs() <= self.tolerance) {
            return Ok([0.0; 2]);
        }
        let z1 = z[0];
        if z1.abs() <= self.tolerance {
            return Err(Error::Singular {
                what: "σ-process",
                detail: format!(
                    "z₁ = {z1} (the last axle on the goal's normal line) away from the goal; \
                     move it off that line first"
                ),
            });
        }
        // u₂ = −Σ Kⱼ ξⱼ with ξ = zᵢ / z₁^{i−2}.
        let (mut scale, mut u2) = (1.0, 0.0);
        for (g, zi) in self.gains.iter().zip(&z[1..]) {
            u2 -= g * zi / scale;
            scale *= z1;
        }
        self.chained.physical([-self.k * z1, u2])
    }

    fn chained(&self) -> &[f64] {
        self.chained.z()
    }
}
