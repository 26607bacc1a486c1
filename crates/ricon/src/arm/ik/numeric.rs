//! Numeric inverse kinematics for any serial arm (SCOPE 2.9): damped least squares with
//! Levenberg–Marquardt acceptance.
//!
//! With the pose error e = [p* − p; θk] (θk the angle–axis vector of R*·Rᵀ, base frame), the
//! task mask W = diag(m) and E = ½eᵀWe, each iteration solves (JᵀWJ + λI)·Δq = JᵀWe with the
//! base-frame geometric Jacobian J. The damping λ is
//! - Sugihara (2011): λ = E + w̄ (w̄ small), which vanishes with the error and converges
//!   quadratically near a regular solution;
//! - Chan & Lawrence (1988): λ = k·E;
//! - Wampler (1986): a constant λ.
//!
//! A step that does not lower E is refused and λ multiplied by 10 until one does. Joint
//! limits are respected by clamping each step. When a solve fails, up to `restarts` more start
//! from seeded random configurations within the limits (±π for unlimited revolute joints).
//!
//! For redundant arms (more joints than task directions) a [`Posture`] picks one solution of the
//! self-motion: once the task is met, Newton steps in the null space of the Jacobian (sequential
//! quadratic programming on the reduced Hessian, curvature of the self-motion included) move
//! towards a goal posture (a rest posture, or the centre of the joint limits as in Liégeois
//! 1977) without moving the task to first order; the task is re-met after each.

use nalgebra::{DMatrix, DVector, Matrix4, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::arm::jacobian::{jacobian, Frame};
use crate::arm::kinematics::forward_kinematics;
use crate::arm::{ArmData, ArmModel, JointKind};
use crate::error::{check_vector, invalid, Error, Result};
use crate::spatial::transform::ROTATION_TOLERANCE;
use crate::spatial::{angle_axis, check_transform};

/// The damping law of the least-squares step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    Sugihara { bias: f64 },
    Chan { gain: f64 },
    Wampler { lambda: f64 },
}

/// Settings of a numeric solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericOptions {
    /// Tolerances on the position (m) and orientation (rad) error.
    pub position_tolerance: f64,
    pub rotation_tolerance: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Extra starts from random configurations when a start fails, and their seed.
    pub restarts: usize,
    pub seed: u64,
    /// Which of [x, y, z, rx, ry, rz] are solved for (false: free).
    pub mask: [bool; 6],
    /// Clamp every step into the joint limits.
    pub respect_limits: bool,
    pub damping: Damping,
    /// A secondary objective in the null space of the task (redundant arms).
    pub posture: Option<Posture>,
}

/// A goal posture for the self-motion: minimise ½Σ wᵢ(qᵢ − goalᵢ)² among the task's solutions.
#[derive(Debug, Clone, PartialEq)]
pub struct Posture {
    pub goal: Vec<f64>,
    pub weights: Vec<f64>,
}

impl Posture {
    /// Stay close to `rest`, every joint weighted alike.
    pub fn rest(rest: &[f64]) -> Self {
        Posture {
            goal: rest.to_vec(),
            weights: vec![1.0; rest.len()],
        }
    }

    /// Keep away from the joint limits (Liégeois 1977): the centre of each range, weighted by
    /// 1/range²; unlimited joints are free.
    pub fn limits_centre(model: &ArmModel) -> Self {
        let (goal, weights) = model
            .links()
            .iter()
            .map(|l| {
                let (lo, hi) = l.limits;
                if lo.is_finite() && hi.is_finite() && hi > lo {
                    (0.5 * (lo + hi), 1.0 / ((hi - lo) * (hi - lo)))
                } else {
                    (0.0, 0.0)
                }
            })
            .unzip();
        Posture { goal, weights }
    }

    fn check(&self, n: usize) -> Result<()> {
        check_vector("posture goal", &self.goal, n)?;
        check_vector("posture weights", &self.weights, n)?;
        if self.weights.iter().any(|w| *w < 0.0) {
            return Err(invalid(
                "posture weights",
                "weights ≥ 0",
                format!("{:?}", self.weights),
            ));
        }
        Ok(())
    }

    /// A Newton step for the objective along the self-motion at `q`, where the task is met:
    /// with Z a basis of the null space of the masked Jacobian J and λ = J⁺ᵀ·W(q − goal) the
    /// task's multipliers, Δq = −Z·H⁻¹·ZᵀW(q − goal) for the reduced Hessian
    /// H = Zᵀ(W − ∂(Jᵀλ)/∂q)Z (the last term, the self-motion's curvature, by central
    /// differences along Z). Falls back to H = ZᵀWZ where that is not positive definite, and
    /// caps the step at 0.5 (rad or m) so the task can be re-met after it.
    fn step(
        &self,
        model: &ArmModel,
        data: &mut ArmData,
        q: &[f64],
        mask: &[bool; 6],
    ) -> Result<DVector<f64>> {
        let n = q.len();
        let jm = masked_jacobian(model, data, q, mask)?;
        // Padded to at least n rows so the SVD returns all n right singular vectors.
        let mut padded = DMatrix::zeros(6.max(n), n);
        padded.rows_mut(0, 6).copy_from(&jm);
        let svd = padded.svd(true, true);
        let (u, v_t) = (svd.u.expect("SVD with U"), svd.v_t.expect("SVD with Vᵀ"));
        let cutoff = 1e-9 * svd.singular_values.max().max(f64::MIN_POSITIVE);
        let (task, free): (Vec<usize>, Vec<usize>) =
            (0..n).partition(|&i| svd.singular_values[i] > cutoff);
        if free.is_empty() {
            return Ok(DVector::zeros(n));
        }
        let w = DMatrix::from_diagonal(&DVector::from_column_slice(&self.weights));
        let grad = &w * DVector::from_iterator(n, (0..n).map(|i| q[i] - self.goal[i]));
        let z = v_t.select_rows(&free).transpose();
        // λ = U Σ⁻¹ Vᵀ ∇ over the task directions (the first six rows of U are J's).
        let mut lambda = DVector::<f64>::zeros(6);
        for &i in &task {
            let c = v_t.row(i).dot(&grad.transpose()) / svd.singular_values[i];
            lambda += u.fixed_view::<6, 1>(0, i) * c;
        }
        let h = 1e-6;
        let mut curvature = DMatrix::zeros(n, free.len());
        let mut shifted = q.to_vec();
        for (c, zc) in z.column_iter().enumerate() {
            let mut side = |sign: f64| -> Result<DVector<f64>> {
                for i in 0..n {
                    shifted[i] = q[i] + sign * h * zc[i];
                }
                Ok(masked_jacobian(model, data, &shifted, mask)?.tr_mul(&lambda))
            };
            let d = (side(1.0)? - side(-1.0)?) / (2.0 * h);
            curvature.set_column(c, &d);
        }
        let base = z.tr_mul(&w) * &z;
        let bent = z.tr_mul(&curvature);
        let reduced = &base - (&bent + bent.transpose()) * 0.5;
        let g = z.tr_mul(&grad);
        let s = match reduced.cholesky() {
            Some(c) => c.solve(&g),
            None => {
                let scale = 1e-12 * base.trace().max(f64::MIN_POSITIVE);
                let regular = base + DMatrix::identity(free.len(), free.len()) * scale;
                regular.cholesky().map_or(g.clone(), |c| c.solve(&g))
            }
        };
        let mut dq = -(z * s);
        let norm = dq.norm();
        if norm > 0.5 {
            dq *= 0.5 / norm;
        }
        Ok(dq)
    }
}

impl Default for NumericOptions {
    fn default() -> Self {
        NumericOptions {
            position_tolerance: 1e-10,
            rotation_tolerance: 1e-10,
            max_iterations: 100,
            restarts: 0,
            seed: 0,
            mask: [true; 6],
            respect_limits: true,
            damping: Damping::Sugihara { bias: 1e-9 },
            posture: None,
        }
    }
}

/// A numeric solution: joints, whether both tolerances were met, the residuals, the iterations
/// spent (all starts), the starts used, and why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericSolution {
    pub q: Vec<f64>,
    pub success: bool,
    pub position_error: f64,
    pub rotation_error: f64,
    pub iterations: usize,
    pub starts: usize,
    pub reason: Option<String>,
}

impl NumericOptions {
    pub fn check(&self) -> Result<()> {
        for (arg, v) in [
            ("position_tolerance", self.position_tolerance),
            ("rotation_tolerance", self.rotation_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(arg, "a finite tolerance > 0", v.to_string()));
            }
        }
        if self.max_iterations == 0 {
            return Err(invalid("max_iterations", "at least 1", "0"));
        }
        if !self.mask.iter().any(|m| *m) {
            return Err(invalid("mask", "at least one task direction", "none"));
        }
        let (name, value) = match self.damping {
            Damping::Sugihara { bias } => ("bias", bias),
            Damping::Chan { gain } => ("gain", gain),
            Damping::Wampler { lambda } => ("lambda", lambda),
        };
        if !(value.is_finite() && value > 0.0) {
            return Err(invalid(
                name,
                "a finite damping parameter > 0",
                value.to_string(),
            ));
        }
        Ok(())
    }
}

/// The masked pose error e (6) of `q` against `target`, and its position and angle parts.
fn pose_error(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    target: &Matrix4<f64>,
    mask: &[bool; 6],
    e: &mut DVector<f64>,
) -> Result<(f64, f64)> {
    let t = forward_kinematics(model, data, q)?;
    let dp: Vector3<f64> = target.fixed_view::<3, 1>(0, 3) - t.fixed_view::<3, 1>(0, 3);
    let r = target.fixed_view::<3, 3>(0, 0) * t.fixed_view::<3, 3>(0, 0).transpose();
    let (angle, axis) = angle_axis(&r.into_owned());
    let dr = axis * angle;
    for i in 0..3 {
        e[i] = if mask[i] { dp[i] } else { 0.0 };
        e[i + 3] = if mask[i + 3] { dr[i] } else { 0.0 };
    }
    let masked = |v: &Vector3<f64>, o: usize| {
        (0..3)
            .filter(|&i| mask[i + o])
            .map(|i| v[i] * v[i])
            .sum::<f64>()
            .sqrt()
    };
    Ok((masked(&dp, 0), masked(&dr, 3)))
}

/// Solve for `target` (a homogeneous transform of the tool in the world frame) from `q0`.
pub fn solve(
    model: &ArmModel,
    data: &mut ArmData,
    target: &Matrix4<f64>,
    q0: &[f64],
    options: &NumericOptions,
) -> Result<NumericSolution> {
    let n = model.dof();
    check_vector("q0", q0, n)?;
    check_transform("target", target, ROTATION_TOLERANCE)?;
    options.check()?;
    if let Some(p) = &options.posture {
        p.check(n)?;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut best: Option<NumericSolution> = None;
    let mut iterations = 0;
    for start in 0..=options.restarts {
        let q = if start == 0 {
            q0.to_vec()
        } else {
            random_q(model, &mut rng)
        };
        let mut s = descend(model, data, target, q, options)?;
        iterations += s.iterations;
        s.iterations = iterations;
        s.starts = start + 1;
        let better = best.as_ref().is_none_or(|b| {
            s.position_error + s.rotation_error < b.position_error + b.rotation_error
        });
        if s.success {
            return Ok(s);
        }
        if better {
            best = Some(s);
        }
    }
    let mut s = best.expect("at least one start");
    s.iterations = iterations;
    s.starts = options.restarts + 1;
    Ok(s)
}

/// A random configuration within the joint limits (±π, ±1 m where unlimited).
pub(crate) fn random_q(model: &ArmModel, rng: &mut ChaCha8Rng) -> Vec<f64> {
    model
        .links()
        .iter()
        .map(|l| {
            let wide = if l.kind == JointKind::Revolute {
                std::f64::consts::PI
            } else {
                1.0
            };
            let (lo, hi) = (l.limits.0.max(-wide), l.limits.1.min(wide));
            if lo < hi {
                rng.gen_range(lo..hi)
            } else {
                lo
            }
        })
        .collect()
}

/// The base-frame Jacobian with the rows the mask frees set to zero.
fn masked_jacobian(
    model: &ArmModel,
    data: &mut ArmData,
    q: &[f64],
    mask: &[bool; 6],
) -> Result<DMatrix<f64>> {
    let j = jacobian(model, data, q, Frame::Base)?;
    let mut jm = DMatrix::from_column_slice(6, q.len(), j.as_slice());
    for (r, &on) in mask.iter().enumerate() {
        if !on {
            jm.row_mut(r).fill(0.0);
        }
    }
    Ok(jm)
}

/// One damped least-squares descent from `q`.
fn descend(
    model: &ArmModel,
    data: &mut ArmData,
    target: &Matrix4<f64>,
    mut q: Vec<f64>,
    o: &NumericOptions,
) -> Result<NumericSolution> {
    let n = model.dof();
    let clamp = |q: &mut [f64]| {
        if o.respect_limits {
            for (x, l) in q.iter_mut().zip(model.links()) {
                *x = x.clamp(l.limits.0, l.limits.1);
            }
        }
    };
    clamp(&mut q);
    let mut e = DVector::zeros(6);
    let mut trial_e = DVector::zeros(6);
    let (mut pos, mut rot) = pose_error(model, data, &q, target, &o.mask, &mut e)?;
    let mut energy = 0.5 * e.norm_squared();
    let mut trial = vec![0.0; n];
    let mut boost = 1.0;
    let mut it = 0;
    let met = |pos: f64, rot: f64| pos <= o.position_tolerance && rot <= o.rotation_tolerance;
    // The last configuration that met the task, should a posture step leave it unmet at the end.
    let mut last_met: Option<(Vec<f64>, f64, f64)> = None;
    while it < o.max_iterations {
        if met(pos, rot) {
            let Some(posture) = &o.posture else { break };
            it += 1;
            let dq = posture.step(model, data, &q, &o.mask)?;
            if dq.norm() < 1e-10 {
                break;
            }
            last_met = Some((q.clone(), pos, rot));
            for i in 0..n {
                q[i] += dq[i];
            }
            clamp(&mut q);
            (pos, rot) = pose_error(model, data, &q, target, &o.mask, &mut e)?;
            energy = 0.5 * e.norm_squared();
            boost = 1.0;
            continue;
        }
        it += 1;
        let mut jm = masked_jacobian(model, data, &q, &o.mask)?;
        let lambda = boost
            * match o.damping {
                Damping::Sugihara { bias } => energy + bias,
                Damping::Chan { gain } => gain * energy,
                Damping::Wampler { lambda } => lambda,
            };
        let solve = |jm: &DMatrix<f64>| {
            let mut a = jm.tr_mul(jm);
            for i in 0..n {
                a[(i, i)] += lambda.max(f64::MIN_POSITIVE);
            }
            a.cholesky().map(|c| c.solve(&jm.tr_mul(&e)))
        };
        let Some(mut step) = solve(&jm) else {
            boost *= 10.0;
            continue;
        };
        // A joint resting on a limit that the step pushes further out is frozen and the step
        // re-solved without it, so the other joints take up its share instead of the clamped
        // step leaving the pose error where it was.
        if o.respect_limits {
            let mut frozen = false;
            for (i, l) in model.links().iter().enumerate() {
                if (q[i] <= l.limits.0 && step[i] < 0.0) || (q[i] >= l.limits.1 && step[i] > 0.0) {
                    jm.column_mut(i).fill(0.0);
                    frozen = true;
                }
            }
            if frozen {
                let Some(s) = solve(&jm) else {
                    boost *= 10.0;
                    continue;
                };
                step = s;
            }
        }
        for i in 0..n {
            trial[i] = q[i] + step[i];
        }
        clamp(&mut trial);
        let (p, r) = pose_error(model, data, &trial, target, &o.mask, &mut trial_e)?;
        let trial_energy = 0.5 * trial_e.norm_squared();
        if trial_energy < energy {
            q.copy_from_slice(&trial);
            e.copy_from(&trial_e);
            (pos, rot, energy) = (p, r, trial_energy);
            boost = (boost * 0.5).max(1.0);
        } else {
            boost *= 10.0;
            if boost > 1e12 {
                break;
            }
        }
    }
    if let (false, Some(previous)) = (met(pos, rot), last_met) {
        (q, pos, rot) = previous;
    }
    let success = met(pos, rot);
    let reason = (!success).then(|| {
        format!(
            "did not converge in {it} iterations: position error {pos:.3e} m (tolerance {:.1e}), \
             rotation error {rot:.3e} rad (tolerance {:.1e})",
            o.position_tolerance, o.rotation_tolerance
        )
    });
    Ok(NumericSolution {
        q,
        success,
        position_error: pos,
        rotation_error: rot,
        iterations: it,
        starts: 1,
        reason,
    })
}

/// Width of one row of [`solve_batch`]'s output for `n` joints: q, then success (0/1), the
/// position and rotation errors, the iterations and the starts used.
pub fn batch_width(n: usize) -> usize {
    n + 5
}

/// Solve N targets (`targets`: N row-major 4×4 transforms) from the seeds `q0` (one row of n
/// used for every target, or N rows), in parallel; with `warm_start` in order instead, each
/// target seeded by the previous solution (for poses along a path). Rows as [`batch_width`].
pub fn solve_batch(
    model: &ArmModel,
    targets: &[f64],
    q0: &[f64],
    options: &NumericOptions,
    warm_start: bool,
    out: &mut [f64],
) -> Result<()> {
    let n = model.dof();
    let count = targets.len() / 16;
    if count * 16 != targets.len() {
        return Err(Error::Shape {
            arg: "T",
            expected: "(N, 4, 4)".into(),
            got: format!("{} values", targets.len()),
        });
    }
    if q0.len() != n && q0.len() != count * n {
        return Err(Error::Shape {
            arg: "q0",
            expected: format!("({n},) or ({count}, {n})"),
            got: format!("{} values", q0.len()),
        });
    }
    options.check()?;
    let seed = |i: usize| {
        if q0.len() == n {
            &q0[..n]
        } else {
            &q0[i * n..(i + 1) * n]
        }
    };
    let write = |s: &NumericSolution, row: &mut [f64]| {
        row[..n].copy_from_slice(&s.q);
        row[n..].copy_from_slice(&[
            f64::from(u8::from(s.success)),
            s.position_error,
            s.rotation_error,
            s.iterations as f64,
            s.starts as f64,
        ]);
    };
    let target = |i: usize| Matrix4::from_row_slice(&targets[16 * i..16 * (i + 1)]);
    if warm_start {
        crate::error::check_len("out", out, count * batch_width(n))?;
        let mut data = ArmData::new(model);
        let mut previous = seed(0).to_vec();
        for (i, row) in out.chunks_mut(batch_width(n)).enumerate() {
            let s = solve(model, &mut data, &target(i), &previous, options).map_err(|e| {
                Error::Row {
                    row: i,
                    source: Box::new(e),
                }
            })?;
            write(&s, row);
            if s.success {
                previous.copy_from_slice(&s.q);
            }
        }
        return Ok(());
    }
    crate::batch::map_indexed(
        count,
        out,
        batch_width(n),
        || ArmData::new(model),
        |data, i, row| {
            let s = solve(model, data, &target(i), seed(i), options)?;
            write(&s, row);
            Ok(())
        },
    )
}
