//! Steering of the (2, n) chained system ż₁ = u₁, ż₂ = u₂, ż_i = z_{i−1}·u₁ between two
//! configurations (SCOPE 5.5; Murray & Sastry, "Nonholonomic motion planning: steering using
//! sinusoids", IEEE TAC 38(5), 1993):
//!
//! * sinusoids — a first stage of constant inputs brings z₁, z₂ to their goals; stage k = 2 … n−1
//!   then applies u₁ = a sin ωt, u₂ = b cos((k−1)ωt) over one period 2π/ω, which returns
//!   z₁ … z_k to their values and moves z_{k+1} by an amount proportional to b (πab/ω² for k = 2),
//!   so b is chosen to put z_{k+1} on its goal;
//! * polynomials — u₁ constant and u₂ = Σᵢ bᵢ (t/T)ⁱ (i = 0 … n−2), the bᵢ from the linear system
//!   that puts z₂ … z_n on their goals at T.
//!
//! Both inputs are sums of tᵖ·cos(mωt) and tᵖ·sin(mωt) terms, a set closed under products and
//! integration, so every state is kept in closed form: a [`ChainedPath`] evaluates inputs and
//! states exactly at any time, without allocation.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};

use crate::error::{check_len, check_vector, invalid, Error, Result};

/// Σ_{p,m} tᵖ (c_{p,m} cos mωt + s_{p,m} sin mωt) for p < `powers`, m < `harmonics`.
#[derive(Debug, Clone, PartialEq)]
struct Quasi {
    powers: usize,
    harmonics: usize,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Quasi {
    fn zero(powers: usize, harmonics: usize) -> Self {
        let n = powers * harmonics;
        Self {
            powers,
            harmonics,
            cos: vec![0.0; n],
            sin: vec![0.0; n],
        }
    }

    /// The single term tᵖ (c cos mωt + s sin mωt).
    fn term(p: usize, m: usize, c: f64, s: f64) -> Self {
        let mut q = Self::zero(p + 1, m + 1);
        let i = q.at(p, m);
        (q.cos[i], q.sin[i]) = (c, s);
        q
    }

    fn at(&self, p: usize, m: usize) -> usize {
        p * self.harmonics + m
    }

    fn product(&self, other: &Self) -> Self {
        let mut out = Self::zero(
            self.powers + other.powers - 1,
            self.harmonics + other.harmonics - 1,
        );
        for (p1, m1, c1, s1) in self.terms() {
            for (p2, m2, c2, s2) in other.terms() {
                let (sum, diff) = (m1 + m2, m1.abs_diff(m2));
                let sign = if m1 >= m2 { 0.5 } else { -0.5 };
                let (p, i, j) = (p1 + p2, out.at(p1 + p2, sum), out.at(p1 + p2, diff));
                debug_assert!(p < out.powers);
                // Products to sums: cos·cos, sin·sin, cos·sin and sin·cos.
                out.cos[i] += 0.5 * (c1 * c2 - s1 * s2);
                out.cos[j] += 0.5 * (c1 * c2 + s1 * s2);
                out.sin[i] += 0.5 * (c1 * s2 + s1 * c2);
                out.sin[j] += sign * (s1 * c2 - c1 * s2);
            }
        }
        out
    }

    /// The non-zero terms (p, m, c, s).
    fn terms(&self) -> impl Iterator<Item = (usize, usize, f64, f64)> + '_ {
        let h = self.harmonics;
        (0..self.cos.len())
            .filter(|&i| self.cos[i] != 0.0 || self.sin[i] != 0.0)
            .map(move |i| (i / h, i % h, self.cos[i], self.sin[i]))
    }

    /// ∫₀ᵗ of the series plus `start`, by ∫ tᵖ cos kt = tᵖ sin kt / k − (p/k) ∫ tᵖ⁻¹ sin kt and
    /// ∫ tᵖ sin kt = −tᵖ cos kt / k + (p/k) ∫ tᵖ⁻¹ cos kt.
    fn integral(&self, omega: f64, start: f64) -> Self {
        let mut out = Self::zero(self.powers + 1, self.harmonics);
        for (p, m, c, s) in self.terms() {
            out.antiderivative(p, m, false, c, omega);
            out.antiderivative(p, m, true, s, omega);
        }
        let at_zero: f64 = (0..out.harmonics).map(|m| out.cos[m]).sum();
        out.cos[0] += start - at_zero;
        out
    }

    fn antiderivative(&mut self, p: usize, m: usize, sine: bool, coef: f64, omega: f64) {
        if coef == 0.0 {
            return;
        }
        if m == 0 {
            if !sine {
                let i = self.at(p + 1, 0);
                self.cos[i] += coef / (p + 1) as f64;
            }
            return;
        }
        let k = m as f64 * omega;
        let i = self.at(p, m);
        if sine {
            self.cos[i] -= coef / k;
        } else {
            self.sin[i] += coef / k;
        }
        if p > 0 {
            let next = if sine { 1.0 } else { -1.0 } * coef * p as f64 / k;
            self.antiderivative(p - 1, m, !sine, next, omega);
        }
    }

    /// The value at local time `t`; cos mωt and sin mωt by the angle-addition recurrence.
    fn eval(&self, t: f64, omega: f64) -> f64 {
        let (s1, c1) = (omega * t).sin_cos();
        let mut total = 0.0;
        let (mut cm, mut sm) = (1.0, 0.0);
        for m in 0..self.harmonics {
            let mut tp = 1.0;
            for p in 0..self.powers {
                let i = self.at(p, m);
                total += tp * (self.cos[i] * cm + self.sin[i] * sm);
                tp *= t;
            }
            (cm, sm) = (cm * c1 - sm * s1, sm * c1 + cm * s1);
        }
        total
    }
}

/// One interval of constant input form: inputs and the resulting states in local time.
#[derive(Debug, Clone, PartialEq)]
struct Stage {
    start: f64,
    duration: f64,
    omega: f64,
    inputs: [Quasi; 2],
    states: Vec<Quasi>,
}

impl Stage {
    /// The chained system from `z0` under `inputs`, integrated in closed form.
    fn new(z0: &[f64], inputs: [Quasi; 2], omega: f64, start: f64, duration: f64) -> Self {
        let mut states = Vec::with_capacity(z0.len());
        states.push(inputs[0].integral(omega, z0[0]));
        states.push(inputs[1].integral(omega, z0[1]));
        for &zi in &z0[2..] {
            let rate = states[states.len() - 1].product(&inputs[0]);
            states.push(rate.integral(omega, zi));
        }
        Self {
            start,
            duration,
            omega,
            inputs,
            states,
        }
    }

    fn end(&self, out: &mut [f64]) {
        for (o, q) in out.iter_mut().zip(&self.states) {
            *o = q.eval(self.duration, self.omega);
        }
    }
}

/// A motion of the chained system: its inputs (u₁, u₂) and states z over [0, duration] s.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainedPath {
    dim: usize,
    stages: Vec<Stage>,
}

impl ChainedPath {
    /// Number of chained coordinates n.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Total time (s).
    pub fn duration(&self) -> f64 {
        self.stages.last().map_or(0.0, |s| s.start + s.duration)
    }

    /// The stage holding time `t` and the local time in it.
    fn locate(&self, t: f64) -> Result<(&Stage, f64)> {
        let end = self.duration();
        if !(0.0..=end).contains(&t) {
            return Err(invalid(
                "t",
                format!("a time in [0, {end}] s"),
                format!("{t}"),
            ));
        }
        let i = self.stages.partition_point(|s| s.start + s.duration < t);
        let stage = &self.stages[i.min(self.stages.len() - 1)];
        Ok((stage, t - stage.start))
    }

    /// The chained inputs (u₁, u₂) at time `t` (s, in [0, duration]).
    pub fn inputs(&self, t: f64) -> Result<[f64; 2]> {
        let (stage, tau) = self.locate(t)?;
        Ok(stage.inputs.each_ref().map(|u| u.eval(tau, stage.omega)))
    }

    /// The chained state z at time `t` (s, in [0, duration]) into `z` (n values).
    pub fn state(&self, t: f64, z: &mut [f64]) -> Result<()> {
        check_len("z", z, self.dim)?;
        let (stage, tau) = self.locate(t)?;
        for (o, q) in z.iter_mut().zip(&stage.states) {
            *o = q.eval(tau, stage.omega);
        }
        Ok(())
    }

    /// [`Self::inputs`] at each of the times `t` (s): rows of 2 into `out`.
    pub fn inputs_at(&self, t: &[f64], out: &mut [f64]) -> Result<()> {
        check_len("out", out, 2 * t.len())?;
        for (&ti, o) in t.iter().zip(out.chunks_exact_mut(2)) {
            o.copy_from_slice(&self.inputs(ti)?);
        }
        Ok(())
    }

    /// [`Self::state`] at each of the times `t` (s): rows of n into `out`.
    pub fn states_at(&self, t: &[f64], out: &mut [f64]) -> Result<()> {
        check_len("out", out, self.dim * t.len())?;
        for (&ti, z) in t.iter().zip(out.chunks_exact_mut(self.dim)) {
            self.state(ti, z)?;
        }
        Ok(())
    }
}

/// The chained system driven from `z0` by u₁ = a sin ωt, u₂ = b cos(kωt) for `duration` s, with
/// `harmonic` k ≥ 0 — one sinusoidal stage of Murray & Sastry, in closed form.
pub fn sinusoid_inputs(
    z0: &[f64],
    [a, b]: [f64; 2],
    omega: f64,
    harmonic: usize,
    duration: f64,
) -> Result<ChainedPath> {
    check_start(z0)?;
    check_vector("amplitudes", &[a, b], 2)?;
    check_vector("omega", &[omega], 1)?;
    check_time(duration)?;
    let inputs = [Quasi::term(0, 1, 0.0, a), Quasi::term(0, harmonic, b, 0.0)];
    Ok(ChainedPath {
        dim: z0.len(),
        stages: vec![Stage::new(z0, inputs, omega, 0.0, duration)],
    })
}

/// Murray & Sastry's sinusoidal steering from `z0` to `z1` (n ≥ 2 values each): a stage of
/// constant inputs, then one period of u₁ = a sin ωt, u₂ = b cos((k−1)ωt) for each z_{k+1}
/// (k = 2 … n−1), every stage `stage_time` s long (ω = 2π/`stage_time`) with u₁ amplitude
/// `amplitude` (≠ 0; it sets z₁'s excursion 2a/ω, the b of each stage follows).
pub fn steer_sinusoids(
    z0: &[f64],
    z1: &[f64],
    stage_time: f64,
    amplitude: f64,
) -> Result<ChainedPath> {
    check_ends(z0, z1)?;
    check_time(stage_time)?;
    check_vector("amplitude", &[amplitude], 1)?;
    if amplitude == 0.0 {
        return Err(invalid("amplitude", "a u₁ amplitude ≠ 0", "0"));
    }
    let n = z0.len();
    let omega = TAU / stage_time;
    let first = [0, 1].map(|i| Quasi::term(0, 0, (z1[i] - z0[i]) / stage_time, 0.0));
    let mut stages = vec![Stage::new(z0, first, omega, 0.0, stage_time)];
    let mut z = z0.to_vec();
    for k in 2..n {
        stages[k - 2].end(&mut z);
        let start = (k - 1) as f64 * stage_time;
        let stage = |b: f64| {
            let inputs = [
                Quasi::term(0, 1, 0.0, amplitude),
                Quasi::term(0, k - 1, b, 0.0),
            ];
            Stage::new(&z, inputs, omega, start, stage_time)
        };
        let reached = |b: f64| {
            let mut end = vec![0.0; n];
            stage(b).end(&mut end);
            end[k]
        };
        // z_{k+1}(T) is affine in b.
        let (base, gain) = (reached(0.0), reached(1.0) - reached(0.0));
        stages.push(stage((z1[k] - base) / gain));
    }
    Ok(ChainedPath { dim: n, stages })
}

/// Polynomial steering from `z0` to `z1` (n ≥ 2 values each) in `duration` s: u₁ = (z1₁ − z0₁)/T
/// (so z₁ must change), u₂ = Σᵢ bᵢ (t/T)ⁱ, i = 0 … n−2, with z₂ … z_n met exactly at T.
pub fn steer_polynomial(z0: &[f64], z1: &[f64], duration: f64) -> Result<ChainedPath> {
    check_ends(z0, z1)?;
    check_time(duration)?;
    let n = z0.len();
    let dz1 = z1[0] - z0[0];
    if dz1.abs() <= 1e-12 * (1.0 + z0[0].abs()) {
        return Err(invalid(
            "z1",
            "a goal whose first chained coordinate differs from the start's",
            format!("z0[0] = {}, z1[0] = {}", z0[0], z1[0]),
        ));
    }
    let stage = |b: &[f64]| {
        let mut u2 = Quasi::zero(n - 1, 1);
        for (i, bi) in b.iter().enumerate() {
            u2.cos[i] = bi / duration.powi(i as i32);
        }
        let u1 = Quasi::term(0, 0, dz1 / duration, 0.0);
        Stage::new(z0, [u1, u2], 0.0, 0.0, duration)
    };
    let reached = |b: &[f64]| {
        let mut end = vec![0.0; n];
        stage(b).end(&mut end);
        DVector::from_column_slice(&end[1..])
    };
    // The final z₂ … z_n are affine in b: columns from unit coefficients.
    let base = reached(&vec![0.0; n - 1]);
    let mut m = DMatrix::zeros(n - 1, n - 1);
    for i in 0..n - 1 {
        let mut unit = vec![0.0; n - 1];
        unit[i] = 1.0;
        m.set_column(i, &(reached(&unit) - &base));
    }
    let rhs = DVector::from_column_slice(&z1[1..]) - base;
    let b = m.lu().solve(&rhs).ok_or_else(|| Error::Singular {
        what: "polynomial steering system",
        detail: format!("no input polynomial for Δz₁ = {dz1} over {duration} s"),
    })?;
    Ok(ChainedPath {
        dim: n,
        stages: vec![stage(b.as_slice())],
    })
}

fn check_start(z0: &[f64]) -> Result<()> {
    if z0.len() < 2 {
        return Err(Error::Shape {
            arg: "z0",
            expected: "(n,) with n ≥ 2".into(),
            got: format!("({},)", z0.len()),
        });
    }
    check_vector("z0", z0, z0.len())
}

fn check_ends(z0: &[f64], z1: &[f64]) -> Result<()> {
    check_start(z0)?;
    check_vector("z1", z1, z0.len())
}

fn check_time(t: f64) -> Result<()> {
    check_vector("duration", &[t], 1)?;
    if t > 0.0 {
        Ok(())
    } else {
        Err(invalid("duration", "a time > 0 s", format!("{t}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_and_product_of_terms_are_exact() {
        // ∫₀ᵗ s·cos(2s) ds = t sin 2t / 2 + (cos 2t − 1)/4; (sin s)·(cos 3s) = (sin 4s − sin 2s)/2.
        let q = Quasi::term(1, 1, 1.0, 0.0).integral(2.0, 0.0);
        let t = 0.7f64;
        let want = t * (2.0 * t).sin() / 2.0 + ((2.0 * t).cos() - 1.0) / 4.0;
        assert!((q.eval(t, 2.0) - want).abs() < 1e-15);
        let p = Quasi::term(0, 1, 0.0, 1.0).product(&Quasi::term(0, 3, 1.0, 0.0));
        let want = ((4.0 * t).sin() - (2.0 * t).sin()) / 2.0;
        assert!((p.eval(t, 1.0) - want).abs() < 1e-15);
    }
}
