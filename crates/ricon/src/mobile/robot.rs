//! A wheeled mobile robot as a body with any mix of wheels: the composite robot equation and its
//! actuated inverse and sensed forward solutions (Muir & Neuman 1987; SCOPE 2.13, 3.9–3.14).
//!
//! Stacking the wheel equations v = Jᵢ·q̇ᵢ of all m wheels gives the composite robot equation
//! A·v = B·q̇ with A = [I₃; …; I₃] and B = diag(J₁, …, Jₘ). The *actuated inverse* solves it for the
//! wheel variables of a desired body velocity: each wheel alone, steered wheels first turning to
//! the direction of their contact velocity (which for a car yields the Ackermann angles), and a
//! velocity that a conventional wheel could only follow by sliding sideways is refused. The
//! *sensed forward* solution is the least-squares body velocity from the sensed wheel variables:
//! with Pᵢ the projector that removes wheel i's unsensed variables from its equation, it solves
//! (Σ Pᵢ)·v = Σ Pᵢ·Jᵢˢ·q̇ᵢˢ, and the residual ‖Pᵢ(Jᵢˢq̇ᵢˢ − v)‖ over the wheels measures how far the
//! sensed values are from any rigid motion: wheel slip, or inconsistent commands.
//!
//! Mobility and steerability follow Campion, Bastin & D'Andréa-Novel (1996): with C₁ the
//! no-lateral-slip rows of the conventional (fixed and steered) wheels at the reference steering
//! angles, δₘ = 3 − rank C₁ and δₛ = rank of the steered wheels' rows.

use std::borrow::Cow;

use nalgebra::{DMatrix, Matrix3, Vector2, Vector3};

use super::odometry::integrate;
use super::wheel::{Wheel, WheelKind};
use crate::error::{check_len, check_vector, Error, Result};

/// A mobile robot: a named rigid body on its wheels, with the orders of its variables.
#[derive(Debug, Clone, PartialEq)]
pub struct MobileRobot {
    pub name: String,
    wheels: Vec<Wheel>,
    /// Offset of each wheel's first variable in the vector of all wheel variables.
    offsets: Vec<usize>,
    /// Solvers of the wheels whose heading is fixed, made once (steerable wheels: per call).
    fixed: Vec<Option<WheelSolver>>,
    /// The projector removing the slip of each steered wheel (constant: the contact is on the
    /// steering axis); unused for the other kinds.
    steered_projectors: Vec<Matrix3<f64>>,
    /// (Σ Pᵢ)⁻¹ of the sensed forward solution when no sensed castor makes it vary.
    normal_inverse: Option<Matrix3<f64>>,
    sensed_count: usize,
    mobility: usize,
    steerability: usize,
}

/// Relative tolerance on the residual of a wheel equation before a velocity counts as violating
/// a wheel's constraint.
const CONSTRAINT_TOLERANCE: f64 = 1e-9;

impl MobileRobot {
    /// A robot on `wheels` (unique names); refused when the wheels leave the body no motion.
    pub fn new(name: &str, wheels: Vec<Wheel>) -> Result<MobileRobot> {
        if wheels.is_empty() {
            return Err(Error::Model {
                detail: format!("robot \"{name}\": no wheels"),
            });
        }
        for (i, w) in wheels.iter().enumerate() {
            if wheels[..i].iter().any(|o| o.name == w.name) {
                return Err(Error::Model {
                    detail: format!("robot \"{name}\": two wheels are named \"{}\"", w.name),
                });
            }
        }
        let offsets = wheels
            .iter()
            .scan(0, |acc, w| {
                let o = *acc;
                *acc += w.variables().len();
                Some(o)
            })
            .collect();
        let rows = |steered_only: bool| -> Vec<Vector3<f64>> {
            wheels
                .iter()
                .filter(|w| !steered_only || w.kind == WheelKind::Steered)
                .filter_map(|w| w.constraint(w.heading))
                .collect()
        };
        let mobility = 3 - rank(&rows(false));
        let steerability = rank(&rows(true));
        if mobility == 0 {
            let names: Vec<&str> = wheels
                .iter()
                .filter(|w| w.constraint(0.0).is_some())
                .map(|w| w.name.as_str())
                .collect();
            return Err(Error::Model {
                detail: format!(
                    "robot \"{name}\": the no-lateral-slip constraints of wheels {names:?} leave the body no motion (their axles do not meet in one point)"
                ),
            });
        }
        let sensed_count = count(&wheels, |w| w.sensed);
        let fixed = wheels
            .iter()
            .map(|w| {
                (!w.steerable())
                    .then(|| WheelSolver::new(w, w.heading, true))
                    .transpose()
            })
            .collect::<Result<Vec<_>>>()?;
        let steered_projectors: Vec<Matrix3<f64>> = wheels
            .iter()
            .map(|w| {
                let p = w.contact(w.heading);
                complement(&[Vector3::new(p.y, -p.x, 1.0)])
            })
            .collect();
        // Only a sensed castor makes the normal matrix depend on the steering.
        let constant = wheels
            .iter()
            .all(|w| !(w.sensed && matches!(w.kind, WheelKind::Castor { .. })));
        let normal: Matrix3<f64> = wheels
            .iter()
            .enumerate()
            .filter(|(_, w)| w.sensed)
            .filter_map(|(i, w)| match w.kind {
                WheelKind::Steered => Some(steered_projectors[i]),
                _ => fixed[i].as_ref().map(|s| s.projector),
            })
            .sum();
        let normal_inverse = (constant && rank_of(&normal) == 3)
            .then(|| normal.try_inverse())
            .flatten();
        Ok(MobileRobot {
            name: name.into(),
            wheels,
            offsets,
            fixed,
            steered_projectors,
            normal_inverse,
            sensed_count,
            mobility,
            steerability,
        })
    }

    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// Degree of mobility δₘ: the dimension of the body velocities allowed with the steering held.
    pub fn mobility(&self) -> usize {
        self.mobility
    }

    /// Degree of steerability δₛ: the independent steering angles that move the instantaneous
    /// centre of rotation.
    pub fn steerability(&self) -> usize {
        self.steerability
    }

    /// Number of wheel variables of all wheels together.
    pub fn variable_count(&self) -> usize {
        self.offsets.last().map_or(0, |o| {
            o + self.wheels.last().map_or(0, |w| w.variables().len())
        })
    }

    /// "wheel.variable" names of all wheel variables, in order.
    pub fn variable_names(&self) -> Vec<String> {
        self.wheels
            .iter()
            .flat_map(|w| w.variables().iter().map(move |v| format!("{}.{v}", w.name)))
            .collect()
    }

    /// The reference steering angles (each wheel's heading).
    pub fn reference_steering(&self) -> Vec<f64> {
        self.wheels.iter().map(|w| w.heading).collect()
    }

    /// Number of actuated variables.
    pub fn actuated_count(&self) -> usize {
        count(&self.wheels, |w| w.driven)
    }

    /// Number of sensed variables.
    pub fn sensed_count(&self) -> usize {
        self.sensed_count
    }

    /// Number of sensed variables, refusing (`Error::Singular`) a robot without any: it has no
    /// sensed forward solution.
    pub fn sensed_width(&self) -> Result<usize> {
        match self.sensed_count {
            0 => Err(Error::Singular {
                what: "sensed forward solution",
                detail: format!(
                    "robot \"{}\": no wheel is sensed, so no body velocity can be sensed",
                    self.name
                ),
            }),
            w => Ok(w),
        }
    }

    /// Names of the actuated variables: rolling of driven wheels, steering angle of driven
    /// steered wheels.
    pub fn actuated_names(&self) -> Vec<String> {
        self.selected_names(|w| w.driven)
    }

    /// Names of the sensed variables: rolling of sensed wheels, and the steering angle of sensed
    /// steerable wheels.
    pub fn sensed_names(&self) -> Vec<String> {
        self.selected_names(|w| w.sensed)
    }

    fn selected_names(&self, pick: impl Fn(&Wheel) -> bool) -> Vec<String> {
        let mut names = Vec::new();
        for w in self.wheels.iter().filter(|w| pick(w)) {
            for r in rolling_of(w) {
                names.push(format!("{}.{}", w.name, w.variables()[r]));
            }
            if w.steerable() {
                names.push(format!("{}.steering", w.name));
            }
        }
        names
    }

    fn check_steering(&self, steering: &[f64]) -> Result<()> {
        check_vector("steering", steering, self.wheels.len())
    }

    /// The composite robot equation A·v = B·q̇ at the steering angles `steering` (one per wheel;
    /// read only for steerable wheels): A (3m × 3) and B (3m × variables), row-major.
    pub fn composite(&self, steering: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        self.check_steering(steering)?;
        let (m, k) = (self.wheels.len(), self.variable_count());
        let mut a = vec![0.0; 3 * m * 3];
        let mut b = vec![0.0; 3 * m * k];
        for (i, w) in self.wheels.iter().enumerate() {
            let (j, cols) = w.jacobian(self.gamma(i, steering));
            for r in 0..3 {
                a[(3 * i + r) * 3 + r] = 1.0;
                for c in 0..cols {
                    b[(3 * i + r) * k + self.offsets[i] + c] = j[(r, c)];
                }
            }
        }
        Ok((a, b))
    }

    /// Wheel `i`'s solver: made once for fixed headings, now for steerable wheels at `gamma`
    /// (with the sensed-forward parts when `projection`).
    fn solver(&self, i: usize, gamma: f64, projection: bool) -> Result<Cow<'_, WheelSolver>> {
        match &self.fixed[i] {
            Some(s) => Ok(Cow::Borrowed(s)),
            None => Ok(Cow::Owned(WheelSolver::new(
                &self.wheels[i],
                gamma,
                projection,
            )?)),
        }
    }

    fn gamma(&self, i: usize, steering: &[f64]) -> f64 {
        if self.wheels[i].steerable() {
            steering[i]
        } else {
            self.wheels[i].heading
        }
    }

    /// Actuated inverse solution: every wheel variable (`rates`, in the order of
    /// [`Self::variable_names`]) for the body velocity `v` = [vₓ, v_y, ω]. Steered wheels turn to
    /// their contact velocity (the angle nearer their current one in `steering`, which is
    /// updated; kept when the contact is at rest); castors use their current angle.
    pub fn inverse(&self, v: &[f64], steering: &mut [f64], rates: &mut [f64]) -> Result<()> {
        check_vector("v", v, 3)?;
        self.check_steering(steering)?;
        check_len("rates", rates, self.variable_count())?;
        let v = Vector3::new(v[0], v[1], v[2]);
        for (i, w) in self.wheels.iter().enumerate() {
            if w.kind == WheelKind::Steered {
                // Turned to its contact velocity, the wheel rolls at its speed and turns with the
                // body: no lateral slip is left to check.
                let vc = contact_velocity(&v, &w.contact(steering[i]));
                steering[i] = align(vc, steering[i]);
                let (sn, cs) = steering[i].sin_cos();
                rates[self.offsets[i]] = (cs * vc.x + sn * vc.y) / w.radius;
                rates[self.offsets[i] + 1] = v.z;
                continue;
            }
            let solver = self.solver(i, self.gamma(i, steering), false)?;
            solver.solve(
                w,
                &v,
                &mut rates[self.offsets[i]..self.offsets[i] + solver.cols],
            )?;
        }
        Ok(())
    }

    /// The actuated variables of [`Self::actuated_names`] out of all wheel variables and angles.
    pub fn actuated(&self, rates: &[f64], steering: &[f64], out: &mut [f64]) {
        self.select(|w| w.driven, rates, steering, out);
    }

    /// [`Self::inverse`] then [`Self::actuated`] for each row of body velocities `v` (K rows of
    /// 3) in turn, so each steered wheel picks the angle nearer its previous one in `steering`
    /// (updated): K rows of the actuated variables into `out`. An error names its row.
    pub fn actuated_inverse_rows(
        &self,
        v: &[f64],
        steering: &mut [f64],
        out: &mut [f64],
    ) -> Result<()> {
        let mut rates = vec![0.0; self.variable_count()];
        let width = self.actuated_count().max(1);
        for (row, (vi, o)) in v.chunks(3).zip(out.chunks_mut(width)).enumerate() {
            self.inverse(vi, steering, &mut rates)
                .map_err(|e| in_row(row, e))?;
            self.actuated(&rates, steering, o);
        }
        Ok(())
    }

    fn select(
        &self,
        pick: impl Fn(&Wheel) -> bool,
        rates: &[f64],
        steering: &[f64],
        out: &mut [f64],
    ) {
        let mut k = 0;
        for (i, w) in self.wheels.iter().enumerate().filter(|(_, w)| pick(w)) {
            for r in rolling_of(w) {
                out[k] = rates[self.offsets[i] + r];
                k += 1;
            }
            if w.steerable() {
                out[k] = steering[i];
                k += 1;
            }
        }
    }

    /// [`Self::forward`] for each of the K rows of `sensed` (rows of [`Self::sensed_width`]): K
    /// rows of 3 into `v` and K residuals into `residual`. An error names its row.
    pub fn forward_rows(
        &self,
        sensed: &[f64],
        steering: &[f64],
        v: &mut [f64],
        residual: &mut [f64],
    ) -> Result<()> {
        let width = self.sensed_width()?;
        for (row, (s, (vi, r))) in sensed
            .chunks(width)
            .zip(v.chunks_mut(3).zip(residual.iter_mut()))
            .enumerate()
        {
            *r = self.forward(s, steering, vi).map_err(|e| in_row(row, e))?;
        }
        Ok(())
    }

    /// Dead reckoning from sensed wheel data: the sensed forward solution of each of the K rows
    /// of `sensed`, held over the intervals of `times` (K + 1 instants, s) and integrated exactly
    /// from `pose0` ([`super::odometry::integrate`]): K + 1 poses into `poses` (rows of 3) and
    /// the slip residual of each row into `residual` (K).
    pub fn dead_reckoning(
        &self,
        sensed: &[f64],
        times: &[f64],
        pose0: &[f64; 3],
        steering: &[f64],
        poses: &mut [f64],
        residual: &mut [f64],
    ) -> Result<()> {
        let mut twists = vec![0.0; 3 * residual.len()];
        self.forward_rows(sensed, steering, &mut twists, residual)?;
        integrate(pose0, &twists, times, poses)
    }

    /// Sensed forward solution: the least-squares body velocity `v` from the sensed variables
    /// (in the order of [`Self::sensed_names`]); castors whose angle is not sensed use
    /// `steering`. Returns the residual: zero when the sensed values fit a rigid motion.
    pub fn forward(&self, sensed: &[f64], steering: &[f64], v: &mut [f64]) -> Result<f64> {
        check_vector("sensed", sensed, self.sensed_count)?;
        self.check_steering(steering)?;
        check_len("v", v, 3)?;
        // The first eight wheels' terms are kept for the residual; more wheels are recomputed.
        const KEPT: usize = 8;
        let (mut normal, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
        let mut kept = [(Matrix3::zeros(), Vector3::zeros()); KEPT];
        let mut count = 0;
        self.projections(sensed, steering, |p, b| {
            normal += p;
            rhs += b;
            if count < KEPT {
                kept[count] = (*p, *b);
            }
            count += 1;
        });
        let solution = match self.normal_inverse.as_ref() {
            Some(inverse) => inverse * rhs,
            None => self.solve_normal(&normal, &rhs)?,
        };
        v.copy_from_slice(solution.as_slice());
        let term = |p: &Matrix3<f64>, b: &Vector3<f64>| (b - p * solution).norm_squared();
        let mut residual: f64 = kept[..count.min(KEPT)]
            .iter()
            .map(|(p, b)| term(p, b))
            .sum();
        if count > KEPT {
            let mut k = 0;
            self.projections(sensed, steering, |p, b| {
                if k >= KEPT {
                    residual += term(p, b);
                }
                k += 1;
            });
        }
        Ok(residual.sqrt())
    }

    /// (Σ Pᵢ)·v = rhs, refused when the sensed variables leave v undetermined.
    fn solve_normal(&self, normal: &Matrix3<f64>, rhs: &Vector3<f64>) -> Result<Vector3<f64>> {
        match normal.cholesky() {
            Some(chol) if chol.l_dirty().diagonal().min().powi(2) > 1e-12 * normal.trace() => {
                Ok(chol.solve(rhs))
            }
            _ => Err(Error::Singular {
                what: "sensed forward solution",
                detail: format!(
                    "the sensed variables {:?} do not determine the body velocity (rank {} of 3)",
                    self.sensed_names(),
                    rank_of(normal)
                ),
            }),
        }
    }

    /// For each sensed wheel, the projector P removing its unsensed variables and P·Jˢ·q̇ˢ.
    fn projections(
        &self,
        sensed: &[f64],
        steering: &[f64],
        mut emit: impl FnMut(&Matrix3<f64>, &Vector3<f64>),
    ) {
        let mut k = 0;
        for (i, w) in self.wheels.iter().enumerate().filter(|(_, w)| w.sensed) {
            let rolling = rolling_of(w);
            let measured = &sensed[k..k + rolling.len()];
            k += rolling.len();
            let gamma = if w.steerable() {
                k += 1;
                sensed[k - 1]
            } else {
                self.gamma(i, steering)
            };
            if w.kind == WheelKind::Steered {
                // Its unsensed slip column turns about the steering axis, whatever the angle.
                let p = &self.steered_projectors[i];
                let (sn, cs) = gamma.sin_cos();
                emit(
                    p,
                    &(p * Vector3::new(cs, sn, 0.0) * (w.radius * measured[0])),
                );
                continue;
            }
            let Ok(solver) = self.solver(i, gamma, true) else {
                continue;
            };
            let b: Vector3<f64> = solver
                .sensed
                .iter()
                .zip(measured)
                .map(|(col, q)| col * *q)
                .sum();
            emit(&solver.projector, &b);
        }
    }

    /// Acceleration kinematics A·v̇ = B·q̈ + Ḃ·q̇: the wheel variables' derivatives `accel` for the
    /// body velocity `v` and acceleration `vdot`, at the steering angles `steering` (updated by
    /// the inverse solution as in [`Self::inverse`]); `steering_rate` receives β̇ of every
    /// steerable wheel (zero for the others).
    pub fn inverse_acceleration(
        &self,
        v: &[f64],
        vdot: &[f64],
        steering: &mut [f64],
        rates: &mut [f64],
        accel: &mut [f64],
        steering_rate: &mut [f64],
    ) -> Result<()> {
        check_vector("vdot", vdot, 3)?;
        check_len("accel", accel, self.variable_count())?;
        check_len("steering_rate", steering_rate, self.wheels.len())?;
        self.inverse(v, steering, rates)?;
        let (v, vd) = (
            Vector3::new(v[0], v[1], v[2]),
            Vector3::new(vdot[0], vdot[1], vdot[2]),
        );
        for (i, w) in self.wheels.iter().enumerate() {
            let o = self.offsets[i];
            let gamma = self.gamma(i, steering);
            let cols = w.variables().len();
            steering_rate[i] = match w.kind {
                WheelKind::Steered => {
                    let c = w.contact(gamma);
                    let (vc, ac) = (contact_velocity(&v, &c), contact_velocity(&vd, &c));
                    let n2 = vc.norm_squared();
                    if n2 > 1e-24 {
                        (vc.x * ac.y - vc.y * ac.x) / n2
                    } else {
                        // Starting from rest the wheel must already point along the contact's
                        // acceleration (its steering rate is then unbounded as v → 0; reported 0).
                        steering[i] = align(ac, steering[i]);
                        0.0
                    }
                }
                WheelKind::Castor { .. } => rates[o + 2],
                _ => 0.0,
            };
            let gamma = self.gamma(i, steering);
            let jd = jacobian_rate(w, gamma) * steering_rate[i];
            let qd =
                Vector3::from_iterator((0..3).map(|c| if c < cols { rates[o + c] } else { 0.0 }));
            let target = vd - jd * qd;
            self.solver(i, gamma, false)?
                .solve(w, &target, &mut accel[o..o + cols])?;
        }
        Ok(())
    }
}

/// Number of selected variables (rolling, and steering angles of steerable wheels) of the picked
/// wheels.
fn count(wheels: &[Wheel], pick: impl Fn(&Wheel) -> bool) -> usize {
    wheels
        .iter()
        .filter(|w| pick(w))
        .map(|w| rolling_of(w).len() + usize::from(w.steerable()))
        .sum()
}

/// The columns of the variables a wheel's encoder or motor measures or drives.
fn rolling_of(w: &Wheel) -> std::ops::Range<usize> {
    match w.kind {
        WheelKind::Ball => 0..2,
        _ => 0..1,
    }
}

/// Velocity of the body point at `c` (robot axes).
fn contact_velocity(v: &Vector3<f64>, c: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(v.x - v.z * c.y, v.y + v.z * c.x)
}

/// The heading along `vc` nearer to `current` (a wheel may roll backwards); `current` if `vc` = 0.
/// `e` as the error of row `row` of a batch.
fn in_row(row: usize, e: Error) -> Error {
    Error::Row {
        row,
        source: Box::new(e),
    }
}

fn align(vc: Vector2<f64>, current: f64) -> f64 {
    if vc.norm() <= 1e-12 {
        return current;
    }
    let base = vc.y.atan2(vc.x);
    let wrap = |a: f64| {
        (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    let (d0, d1) = (
        wrap(base - current),
        wrap(base + std::f64::consts::PI - current),
    );
    current + if d0.abs() <= d1.abs() { d0 } else { d1 }
}

/// One wheel's equation v = J·q̇ at one heading, prepared for both solutions: the map from a
/// body velocity to the wheel variables, the normal of the range of a conventional wheel (its
/// constraint), and for the sensed forward solution the projector P that removes the unsensed
/// variables with the columns P·Jˢ of the sensed ones.
#[derive(Debug, Clone, PartialEq)]
struct WheelSolver {
    cols: usize,
    /// Rows 0..cols: q̇ = inverse·v (J⁻¹, or the pseudo-inverse of a two-column J).
    inverse: Matrix3<f64>,
    /// The no-lateral-slip row of a conventional wheel (normal to range(J)): row·v is the
    /// sideways speed its contact would need (m/s).
    normal: Option<Vector3<f64>>,
    projector: Matrix3<f64>,
    sensed: [Vector3<f64>; 2],
}

impl WheelSolver {
    /// The solver at heading `gamma`; the sensed-forward parts only `with_projection`.
    fn new(w: &Wheel, gamma: f64, with_projection: bool) -> Result<Self> {
        let (j, cols) = w.jacobian(gamma);
        let (inverse, normal) = if cols == 3 {
            let inv = j.try_inverse().ok_or_else(|| Error::Singular {
                what: "wheel Jacobian",
                detail: format!(
                    "wheel \"{}\": its variables cannot produce every body velocity here",
                    w.name
                ),
            })?;
            (inv, None)
        } else {
            let (a, b) = (j.column(0).into_owned(), j.column(1).into_owned());
            let g = nalgebra::Matrix2::new(a.dot(&a), a.dot(&b), a.dot(&b), b.dot(&b));
            let gi = g.try_inverse().ok_or_else(|| Error::Singular {
                what: "wheel Jacobian",
                detail: format!(
                    "wheel \"{}\": rolling and slip columns are dependent",
                    w.name
                ),
            })?;
            let mut inv = Matrix3::zeros();
            for r in 0..2 {
                let row = a.transpose() * gi[(r, 0)] + b.transpose() * gi[(r, 1)];
                inv.set_row(r, &row);
            }
            (inv, w.constraint(gamma))
        };
        let (mut projector, mut sensed) = (Matrix3::zeros(), [Vector3::zeros(); 2]);
        if with_projection {
            let rolling = rolling_of(w);
            let mut unsensed = [Vector3::zeros(); 3];
            let mut count = 0;
            for c in (0..cols).filter(|c| !rolling.contains(c)) {
                unsensed[count] = j.column(c).into();
                count += 1;
            }
            projector = complement(&unsensed[..count]);
            for (slot, c) in rolling.enumerate() {
                sensed[slot] = projector * j.column(c);
            }
        }
        Ok(WheelSolver {
            cols,
            inverse,
            normal,
            projector,
            sensed,
        })
    }

    /// q̇ = J⁻¹·t, refusing a `t` that a conventional wheel could only follow sideways.
    fn solve(&self, w: &Wheel, t: &Vector3<f64>, x: &mut [f64]) -> Result<()> {
        if let Some(n) = &self.normal {
            let lateral = n.dot(t);
            if lateral.abs() > CONSTRAINT_TOLERANCE * (1.0 + t.norm()) {
                return Err(Error::InvalidArgument {
                    arg: "v",
                    expected: format!(
                        "a body velocity wheel \"{}\" can follow without sliding sideways (its no-lateral-slip constraint)",
                        w.name
                    ),
                    got: format!("one that needs it to slide sideways at {:.3e} m/s", lateral.abs()),
                });
            }
        }
        let q = self.inverse * t;
        x.copy_from_slice(&q.as_slice()[..self.cols]);
        Ok(())
    }
}

/// ∂J/∂γ: how a wheel's Jacobian turns with its heading.
fn jacobian_rate(w: &Wheel, gamma: f64) -> Matrix3<f64> {
    let un = Wheel::direction(gamma + std::f64::consts::FRAC_PI_2);
    let r = w.radius;
    let roll = Vector3::new(un.x * r, un.y * r, 0.0);
    match w.kind {
        WheelKind::Steered => Matrix3::from_columns(&[roll, Vector3::zeros(), Vector3::zeros()]),
        WheelKind::Castor { offset } => {
            // c = s − d·u, so ∂c/∂γ = −d·u⊥ and the slip column [c_y, −c_x, 1] turns by [−d u⊥_y, d u⊥_x, 0].
            let dc = -un * offset;
            Matrix3::from_columns(&[roll, Vector3::new(dc.y, -dc.x, 0.0), Vector3::zeros()])
        }
        _ => Matrix3::zeros(),
    }
}

/// The projector onto the orthogonal complement of the span of `cols`.
fn complement(cols: &[Vector3<f64>]) -> Matrix3<f64> {
    let mut basis: Vec<Vector3<f64>> = Vec::with_capacity(3);
    for c in cols {
        let mut r = *c;
        for b in &basis {
            r -= b * b.dot(&r);
        }
        if r.norm() > 1e-12 * (1.0 + c.norm()) {
            basis.push(r.normalize());
        }
    }
    let mut p = Matrix3::identity();
    for b in &basis {
        p -= b * b.transpose();
    }
    p
}

fn rank_of(m: &Matrix3<f64>) -> usize {
    let sv = m.singular_values();
    let tol = 1e-10 * sv.max().max(1e-300);
    sv.iter().filter(|s| **s > tol).count()
}

fn rank(rows: &[Vector3<f64>]) -> usize {
    if rows.is_empty() {
        return 0;
    }
    let m = DMatrix::from_fn(rows.len(), 3, |r, c| rows[r][c]);
    m.rank(1e-10 * m.norm().max(1e-300))
}
