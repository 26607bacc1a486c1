//! Conversion of driftless two-input kinematics to the (2, n) chained form (SCOPE 5.5, 6.10):
//!
//! ż₁ = u₁,  ż₂ = u₂,  ż_i = z_{i−1}·u₁ (i = 3 … n),
//!
//! for the unicycle and the kinematic car (Murray & Sastry, "Nonholonomic motion planning:
//! steering using sinusoids", IEEE TAC 38(5), 1993) and the tractor with n on-axle trailers
//! (Sørdalen, "Conversion of the kinematics of a car with n trailers into a chained form",
//! ICRA 1993). In every case z₁ is the x coordinate of a point of the robot and z_n its y
//! coordinate, and z_{n−k} = dᵏy/dxᵏ along the motion, so the maps are regular only while that
//! point moves with a positive x component: the heading of the reference body must satisfy
//! |θ| < π/2 (headings are taken modulo 2π, and the inverse maps return them in (−π/2, π/2)).

use std::f64::consts::FRAC_PI_4;

use crate::error::{check_distance, check_len, check_vector, invalid, Error, Result};
use crate::mobile::trailer::{self, TractorTrailer};
use crate::mobile::Car;
use crate::spatial::wrap;

/// A kinematic model with a (2, n) chained form: state and input maps both ways.
///
/// Physical states and inputs are named by each implementation; chained states z have
/// [`Self::dim`] elements and chained inputs are (u₁, u₂).
pub trait ChainedForm {
    /// Number of states n, equal to the number of chained coordinates.
    fn dim(&self) -> usize;
    /// The chained coordinates z of the physical `state` into `z`.
    fn to_chained(&self, state: &[f64], z: &mut [f64]) -> Result<()>;
    /// The physical state of the chained coordinates `z` into `state`.
    fn to_state(&self, z: &[f64], state: &mut [f64]) -> Result<()>;
    /// The chained inputs (u₁, u₂) of the physical `inputs` at `state`.
    fn inputs_to_chained(&self, state: &[f64], inputs: [f64; 2]) -> Result<[f64; 2]>;
    /// The physical inputs that produce the chained inputs `u` at `state`.
    fn inputs_to_physical(&self, state: &[f64], u: [f64; 2]) -> Result<[f64; 2]>;
}

/// `angle` wrapped to [−π, π), refused as singular unless |angle| < π/2.
fn regular(arg: &'static str, angle: f64) -> Result<f64> {
    let a = wrap(angle);
    if a.abs() < std::f64::consts::FRAC_PI_2 {
        Ok(a)
    } else {
        Err(Error::Singular {
            what: "chained-form transformation",
            detail: format!("{arg} = {angle} rad; expected |{arg}| < π/2 (modulo 2π)"),
        })
    }
}

/// Every element of `z` finite and `state` of length `n`.
fn check_maps(z: &[f64], state: &[f64], n: usize) -> Result<()> {
    check_vector("z", z, n)?;
    check_len("state", state, n)
}

/// The unicycle ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω with state [x, y, θ] and inputs (v, ω):
/// z = (x, tan θ, y), u₁ = v cos θ, u₂ = ω / cos²θ.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Unicycle;

impl ChainedForm for Unicycle {
    fn dim(&self) -> usize {
        3
    }

    fn to_chained(&self, state: &[f64], z: &mut [f64]) -> Result<()> {
        check_vector("state", state, 3)?;
        check_len("z", z, 3)?;
        let theta = regular("theta", state[2])?;
        z.copy_from_slice(&[state[0], theta.tan(), state[1]]);
        Ok(())
    }

    fn to_state(&self, z: &[f64], state: &mut [f64]) -> Result<()> {
        check_maps(z, state, 3)?;
        state.copy_from_slice(&[z[0], z[2], z[1].atan()]);
        Ok(())
    }

    fn inputs_to_chained(&self, state: &[f64], [v, omega]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("state", state, 3)?;
        check_vector("inputs", &[v, omega], 2)?;
        let c = regular("theta", state[2])?.cos();
        Ok([v * c, omega / (c * c)])
    }

    fn inputs_to_physical(&self, state: &[f64], [u1, u2]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("state", state, 3)?;
        check_vector("u", &[u1, u2], 2)?;
        let c = regular("theta", state[2])?.cos();
        Ok([u1 / c, u2 * c * c])
    }
}

/// cos θ, sin θ, tan φ and cos²φ of a checked car state [x, y, θ, φ].
fn car_angles(state: &[f64]) -> Result<(f64, f64, f64, f64)> {
    check_vector("state", state, 4)?;
    let (s, c) = regular("theta", state[2])?.sin_cos();
    let phi = regular("phi", state[3])?;
    let cp = phi.cos();
    Ok((c, s, phi.tan(), cp * cp))
}

/// The drift term 3 v sin θ tan²φ/(l² cos⁴θ) of a car's u₂ per unit v (wheelbase `l`, m).
fn car_drift(l: f64, c: f64, s: f64, tp: f64) -> f64 {
    3.0 * s * tp * tp / (l * l * c.powi(4))
}

/// Murray & Sastry's chained form of the [`Car`] (state [x, y, θ, φ] of the rear axle with φ
/// the steering angle, inputs (v, φ̇) with v the rear-axle speed): z = (x, tan φ/(L cos³θ),
/// tan θ, y) with u₁ = v cos θ and u₂ = ż₂ = φ̇/(L cos²φ cos³θ) + 3 v sin θ tan²φ/(L² cos⁴θ).
/// The steering limit plays no part.
impl ChainedForm for Car {
    fn dim(&self) -> usize {
        4
    }

    fn to_chained(&self, state: &[f64], z: &mut [f64]) -> Result<()> {
        let (c, _, tp, _) = car_angles(state)?;
        check_len("z", z, 4)?;
        let tt = regular("theta", state[2])?.tan();
        z.copy_from_slice(&[state[0], tp / (self.wheelbase * c.powi(3)), tt, state[1]]);
        Ok(())
    }

    fn to_state(&self, z: &[f64], state: &mut [f64]) -> Result<()> {
        check_maps(z, state, 4)?;
        let theta = z[2].atan();
        let phi = (self.wheelbase * theta.cos().powi(3) * z[1]).atan();
        state.copy_from_slice(&[z[0], z[3], theta, phi]);
        Ok(())
    }

    fn inputs_to_chained(&self, state: &[f64], [v, phid]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("inputs", &[v, phid], 2)?;
        let (c, s, tp, cp2) = car_angles(state)?;
        let u2 =
            phid / (self.wheelbase * cp2 * c.powi(3)) + v * car_drift(self.wheelbase, c, s, tp);
        Ok([v * c, u2])
    }

    fn inputs_to_physical(&self, state: &[f64], [u1, u2]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("u", &[u1, u2], 2)?;
        let (c, s, tp, cp2) = car_angles(state)?;
        let v = u1 / c;
        let phid =
            (u2 - v * car_drift(self.wheelbase, c, s, tp)) * self.wheelbase * cp2 * c.powi(3);
        Ok([v, phid])
    }
}

/// The largest number of trailers [`OnAxleTrailers`] converts (its series are fixed-size).
pub const MAX_TRAILERS: usize = 10;

/// Series length: derivatives up to order n + 2 of the last trailer's path.
const ORDERS: usize = MAX_TRAILERS + 3;

/// A tractor pulling n trailers hitched on the axle in front, the kinematics of
/// [`TractorTrailer`]: state [x, y, θ₀, θ₁ … θₙ] with (x, y) the tractor's axle midpoint, inputs
/// (v₀, ω₀) of the tractor.
///
/// Sørdalen's chained form takes the last trailer's axle (xₙ, yₙ) = (x, y) − Σ dᵢ(cos θᵢ, sin θᵢ)
/// as the flat output: z₁ = xₙ, z_{n+3} = yₙ and z_{n+3−k} = dᵏyₙ/dxₙᵏ (k = 1 … n + 1), with
/// u₁ = ẋₙ = v₀ cos θₙ Πᵢ cos(θᵢ₋₁ − θᵢ) and u₂ = ż₂. The recursive construction is carried out
/// exactly for any n ≤ [`MAX_TRAILERS`] by Taylor-series arithmetic: along the motion with ω₀ = 0,
/// parametrised by xₙ, dθᵢ/dxₙ = tan(θᵢ₋₁ − θᵢ)/(dᵢ cos θₙ Π_{j>i} cos(θⱼ₋₁ − θⱼ)) and
/// dyₙ/dxₙ = tan θₙ, whose series coefficients are the derivatives. The map is singular at
/// |θₙ| ≥ π/2 and at a jackknife |θᵢ₋₁ − θᵢ| ≥ π/2. With n = 0 it is the unicycle's form, with
/// n = 1 the car's (wheelbase d₁, steering angle θ₀ − θ₁).
#[derive(Debug, Clone, PartialEq)]
pub struct OnAxleTrailers {
    hitches: Vec<f64>,
}

impl OnAxleTrailers {
    /// Trailers of hitch lengths d₁ … dₙ (m, each finite and > 0, n ≤ [`MAX_TRAILERS`]).
    pub fn new(hitches: &[f64]) -> Result<Self> {
        if hitches.len() > MAX_TRAILERS {
            return Err(invalid(
                "hitches",
                format!("at most {MAX_TRAILERS} trailers"),
                format!("{}", hitches.len()),
            ));
        }
        for &d in hitches {
            check_distance("hitches", d)?;
        }
        Ok(Self {
            hitches: hitches.to_vec(),
        })
    }

    /// The chained form of a [`TractorTrailer`] model.
    pub fn of(model: &TractorTrailer) -> Result<Self> {
        Self::new(&model.hitches)
    }

    /// Number of trailers n.
    pub fn trailers(&self) -> usize {
        self.hitches.len()
    }

    /// The last trailer's axle midpoint of `state` = [x, y, θ₀ … θₙ] (of length n + 3).
    pub fn last_axle(&self, state: &[f64]) -> [f64; 2] {
        trailer::last_axle(&self.hitches, state)
    }

    /// Checks `state` and every heading for singularity; returns the last axle position.
    fn checked(&self, state: &[f64]) -> Result<(f64, f64)> {
        let n = self.trailers();
        check_vector("state", state, n + 3)?;
        regular("theta_n", state[n + 2])?;
        for w in state[2..].windows(2) {
            regular("theta_(i-1) - theta_i", w[0] - w[1])?;
        }
        let [x, y] = self.last_axle(state);
        Ok((x, y))
    }

    /// ∂z₂/∂θ₀ at `headings` = [θ₀ … θₙ]: z₂ is affine in tan(θ₀ − θ₁) (tan θ₀ when n = 0).
    fn z2_slope(&self, headings: &[f64]) -> f64 {
        if headings.len() == 1 {
            return 1.0 / headings[0].cos().powi(2);
        }
        let (slope, _) = self.affine(headings);
        slope / (headings[0] - headings[1]).cos().powi(2)
    }

    /// z = A·tan(θ_m − θ_{m+1}) + B for the chained coordinate fixed by `headings` =
    /// [θ_m … θₙ] (m ≥ 0, at least two headings): (A, B) from two evaluations.
    fn affine(&self, headings: &[f64]) -> (f64, f64) {
        let k = headings.len();
        let hitches = &self.hitches[self.trailers() + 1 - k..];
        let mut trial = [0.0; MAX_TRAILERS + 1];
        trial[..k].copy_from_slice(headings);
        let mut d = [0.0; ORDERS];
        let mut at = |offset: f64| {
            trial[0] = trial[1] + offset;
            derivatives(hitches, &trial[..k], k, &mut d);
            d[k]
        };
        let b = at(0.0);
        (at(FRAC_PI_4) - b, b)
    }
}

impl ChainedForm for OnAxleTrailers {
    fn dim(&self) -> usize {
        self.trailers() + 3
    }

    fn to_chained(&self, state: &[f64], z: &mut [f64]) -> Result<()> {
        let n = self.trailers();
        let (x, y) = self.checked(state)?;
        check_len("z", z, n + 3)?;
        let mut d = [0.0; ORDERS];
        derivatives(&self.hitches, &state[2..], n + 1, &mut d);
        z[0] = x;
        z[n + 2] = y;
        for k in 1..=n + 1 {
            z[n + 2 - k] = d[k];
        }
        Ok(())
    }

    fn to_state(&self, z: &[f64], state: &mut [f64]) -> Result<()> {
        let n = self.trailers();
        check_maps(z, state, n + 3)?;
        let headings = &mut state[2..];
        headings[n] = z[n + 1].atan();
        // Each coordinate z_{n+2−k} fixes θ_{n−k} through tan(θ_{n−k} − θ_{n−k+1}), affinely.
        for k in 1..=n {
            let (a, b) = self.affine(&headings[n - k..]);
            headings[n - k] = headings[n - k + 1] + ((z[n + 1 - k] - b) / a).atan();
        }
        let (mut x, mut y) = (z[0], z[n + 2]);
        for (d, th) in self.hitches.iter().zip(&state[3..]) {
            let (s, c) = th.sin_cos();
            x += d * c;
            y += d * s;
        }
        state[..2].copy_from_slice(&[x, y]);
        Ok(())
    }

    fn inputs_to_chained(&self, state: &[f64], [v0, omega0]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("inputs", &[v0, omega0], 2)?;
        let (u1_per_v, drift) = self.input_terms(state)?;
        let u1 = v0 * u1_per_v;
        Ok([u1, drift * u1 + self.z2_slope(&state[2..]) * omega0])
    }

    fn inputs_to_physical(&self, state: &[f64], [u1, u2]: [f64; 2]) -> Result<[f64; 2]> {
        check_vector("u", &[u1, u2], 2)?;
        let (u1_per_v, drift) = self.input_terms(state)?;
        Ok([
            u1 / u1_per_v,
            (u2 - drift * u1) / self.z2_slope(&state[2..]),
        ])
    }
}

impl OnAxleTrailers {
    /// u₁/v₀ = cos θₙ Π cos(θᵢ₋₁ − θᵢ) and dz₂/dxₙ along the motion with ω₀ = 0.
    fn input_terms(&self, state: &[f64]) -> Result<(f64, f64)> {
        let n = self.trailers();
        self.checked(state)?;
        let headings = &state[2..];
        let per_v = headings
            .windows(2)
            .map(|w| (w[0] - w[1]).cos())
            .product::<f64>();
        let mut d = [0.0; ORDERS];
        derivatives(&self.hitches, headings, n + 2, &mut d);
        Ok((per_v * headings[n].cos(), d[n + 2]))
    }
}

/// The derivatives dᵏy/dxᵏ (k = 1 … `order`, into `out[k]`) of the last axle's path along the
/// motion of the bodies with `headings` [θ_m … θₙ] and `hitches` [d_{m+1} … dₙ], the first body
/// turning at rate 0: the Taylor coefficients of the solution of dθᵢ/dx = tan(θᵢ₋₁ − θᵢ)·wᵢ,
/// wᵢ = 1/(dᵢ cos θₙ Π_{j>i} cos(θⱼ₋₁ − θⱼ)), dy/dx = tan θₙ, built one order at a time.
fn derivatives(hitches: &[f64], headings: &[f64], order: usize, out: &mut [f64; ORDERS]) {
    let h = headings.len();
    let mut th = [[0.0; ORDERS]; MAX_TRAILERS + 1];
    for (series, &value) in th.iter_mut().zip(headings) {
        series[0] = value;
    }
    let mut y = [0.0; ORDERS];
    for k in 0..order {
        // The degree-k coefficients of the rates need the states only up to degree k.
        let (s, c) = sin_cos(&th[h - 1], k);
        y[k + 1] = quotient(&s, &c, k)[k] / (k + 1) as f64;
        let mut denom = c;
        for i in (1..h).rev() {
            let delta: [f64; ORDERS] = std::array::from_fn(|j| th[i - 1][j] - th[i][j]);
            let (sd, cd) = sin_cos(&delta, k);
            let rate = quotient(&sd, &product(&cd, &denom, k), k)[k] / hitches[i - 1];
            th[i][k + 1] = rate / (k + 1) as f64;
            denom = product(&denom, &cd, k);
        }
    }
    let mut factorial = 1.0;
    for k in 1..=order {
        factorial *= k as f64;
        out[k] = factorial * y[k];
    }
}

/// Truncated power series (coefficients up to degree `k`): a·b.
fn product(a: &[f64; ORDERS], b: &[f64; ORDERS], k: usize) -> [f64; ORDERS] {
    let mut p = [0.0; ORDERS];
    for (j, pj) in p.iter_mut().enumerate().take(k + 1) {
        *pj = (0..=j).map(|i| a[i] * b[j - i]).sum();
    }
    p
}

/// a/b to degree `k` (b₀ ≠ 0).
fn quotient(a: &[f64; ORDERS], b: &[f64; ORDERS], k: usize) -> [f64; ORDERS] {
    let mut q = [0.0; ORDERS];
    for j in 0..=k {
        let known: f64 = (1..=j).map(|i| b[i] * q[j - i]).sum();
        q[j] = (a[j] - known) / b[0];
    }
    q
}

/// (sin a, cos a) to degree `k`, from s' = c·a', c' = −s·a'.
fn sin_cos(a: &[f64; ORDERS], k: usize) -> ([f64; ORDERS], [f64; ORDERS]) {
    let (mut s, mut c) = ([0.0; ORDERS], [0.0; ORDERS]);
    (s[0], c[0]) = a[0].sin_cos();
    for j in 1..=k {
        let (mut ds, mut dc) = (0.0, 0.0);
        for i in 1..=j {
            ds += i as f64 * a[i] * c[j - i];
            dc -= i as f64 * a[i] * s[j - i];
        }
        s[j] = ds / j as f64;
        c[j] = dc / j as f64;
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_of_tan_match_its_derivatives() {
        // tan(x0 + x): coefficients 1/cos², tan/cos², … at x0 = 0.3.
        let mut a = [0.0; ORDERS];
        (a[0], a[1]) = (0.3, 1.0);
        let (s, c) = sin_cos(&a, 3);
        let t = quotient(&s, &c, 3);
        let (tn, sec2) = (0.3f64.tan(), 1.0 / 0.3f64.cos().powi(2));
        assert!((t[0] - tn).abs() < 1e-15 && (t[1] - sec2).abs() < 1e-14);
        assert!((t[2] - sec2 * tn).abs() < 1e-14);
        assert!((t[3] - sec2 * (1.0 + 3.0 * tn * tn) / 3.0).abs() < 1e-13);
    }
}
