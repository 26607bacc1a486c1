//! Kanayama & Hartman's cubic spirals between postures (SCOPE 5.6; Y. Kanayama and
//! B. I. Hartman, "Smooth local path planning for autonomous vehicles", ICRA 1989).
//!
//! A cubic spiral of length L and deflection α turns the heading by a cubic in arc length,
//!
//! θ(s) = θ₀ + α(3σ² − 2σ³),  σ = s/L,  so  κ(s) = 6α σ(1 − σ)/L,  dκ/ds = 6α(1 − 2σ)/L²,
//!
//! with zero curvature at both ends (a cubic spiral is named after its cubic heading; its
//! curvature is the quadratic that vanishes at both ends). Its heading is odd about the
//! midpoint, so its chord points along the mean heading θ₀ + α/2 and has length L·D(α) with
//!
//! D(α) = ∫₀¹ cos(α(3σ² − 2σ³ − ½)) dσ.
//!
//! Two postures are *symmetric* when the chord between them points along the mean of their
//! headings, θ₁ + θ₂ ≡ 2·atan2(Δy, Δx) (mod 2π); they are joined by one spiral with
//! α = −2·wrap(θ₁ − φ) (φ the chord direction, wrap to [−π, π)) and L = d/D(α), provided D(α) > 0
//! (|α| < 4.9036 rad ≈ 1.56π). Other postures are split through an intermediate posture q such that
//! both halves are symmetric: q lies on the circle through both positions, and we take the point
//! of it equidistant from them (equal chords), whose heading in the chord frame is
//! θ_q = −(θ₁ + θ₂)/2 — the paper leaves the choice of q on that circle open. The curvature is
//! continuous (zero) at the join. Positions and headings are evaluated by 16-point
//! Gauss–Legendre quadrature of (cos θ, sin θ), exact to rounding for these smooth integrands.

use std::f64::consts::PI;
use std::sync::OnceLock;

use crate::error::{check_finite, check_len, check_vector, invalid, Result};
use crate::spatial::wrap;

/// One cubic spiral from `start` (pose [x, y, θ]) of `length` (m) and `deflection` α (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpiral {
    pub start: [f64; 3],
    pub length: f64,
    pub deflection: f64,
}

impl CubicSpiral {
    fn sigma(&self, s: f64) -> f64 {
        (s / self.length).clamp(0.0, 1.0)
    }

    /// Heading θ(s) (rad) at arc length `s` (m, clamped to [0, L]).
    pub fn heading(&self, s: f64) -> f64 {
        let u = self.sigma(s);
        self.start[2] + self.deflection * u * u * (3.0 - 2.0 * u)
    }

    /// Curvature κ(s) = 6α σ(1 − σ)/L (1/m).
    pub fn curvature(&self, s: f64) -> f64 {
        let u = self.sigma(s);
        6.0 * self.deflection * u * (1.0 - u) / self.length
    }

    /// dκ/ds = 6α(1 − 2σ)/L² (1/m²).
    pub fn curvature_rate(&self, s: f64) -> f64 {
        6.0 * self.deflection * (1.0 - 2.0 * self.sigma(s)) / (self.length * self.length)
    }

    /// Pose [x, y, θ] at arc length `s` (m, clamped to [0, L]).
    pub fn pose(&self, s: f64) -> [f64; 3] {
        let s = s.clamp(0.0, self.length);
        let (mut x, mut y) = (0.0, 0.0);
        for &(node, weight) in gauss_legendre() {
            let (sn, cn) = self.heading(s * node).sin_cos();
            x += weight * cn;
            y += weight * sn;
        }
        [
            self.start[0] + s * x,
            self.start[1] + s * y,
            self.heading(s),
        ]
    }
}

/// A smooth path of one or two cubic spirals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpiralPath {
    pieces: [CubicSpiral; 2],
    count: usize,
}

impl SpiralPath {
    /// The spirals in order (one between symmetric postures, two otherwise).
    pub fn pieces(&self) -> &[CubicSpiral] {
        &self.pieces[..self.count]
    }

    /// Total arc length (m).
    pub fn length(&self) -> f64 {
        self.pieces().iter().map(|p| p.length).sum()
    }

    /// The piece holding arc length `s` and the arc length within it.
    fn locate(&self, s: f64) -> (&CubicSpiral, f64) {
        let first = &self.pieces[0];
        if self.count == 1 || s <= first.length {
            (first, s)
        } else {
            (&self.pieces[1], s - first.length)
        }
    }

    /// Pose [x, y, θ] at arc length `s` (m, clamped to [0, length]).
    pub fn pose(&self, s: f64) -> [f64; 3] {
        let (p, s) = self.locate(s);
        p.pose(s)
    }

    /// Curvature κ(s) (1/m).
    pub fn curvature(&self, s: f64) -> f64 {
        let (p, s) = self.locate(s);
        p.curvature(s)
    }

    /// dκ/ds (1/m²).
    pub fn curvature_rate(&self, s: f64) -> f64 {
        let (p, s) = self.locate(s);
        p.curvature_rate(s)
    }

    /// dκ/ds (1/m²) at the arc lengths `s` (each finite) into `rates`.
    pub fn curvature_rates(&self, s: &[f64], rates: &mut [f64]) -> Result<()> {
        check_finite("s", s)?;
        check_len("rates", rates, s.len())?;
        for (si, r) in s.iter().zip(rates) {
            *r = self.curvature_rate(*si);
        }
        Ok(())
    }
}

/// Tolerance (rad) of the symmetry test θ₁ + θ₂ ≡ 2φ.
const SYMMETRY_TOL: f64 = 1e-9;

/// The one cubic spiral between the symmetric postures `start` and `goal`; an error if they
/// are not symmetric, coincide, or need a deflection with D(α) ≤ 0.
pub fn symmetric_spiral(start: &[f64], goal: &[f64]) -> Result<CubicSpiral> {
    let (d, phi) = chord(start, goal)?;
    let asymmetry = wrap(start[2] + goal[2] - 2.0 * phi);
    if asymmetry.abs() > SYMMETRY_TOL {
        return Err(invalid(
            "goal",
            "a posture symmetric to the start (θ₁ + θ₂ = 2·chord direction, mod 2π)",
            format!("θ₁ + θ₂ − 2φ = {asymmetry} rad"),
        ));
    }
    spiral(
        [start[0], start[1], start[2]],
        d,
        -2.0 * wrap(start[2] - phi),
    )
}

/// The smooth path of cubic spirals from `start` to `goal` ([x, y, θ] each, distinct
/// positions): one spiral if the postures are symmetric, else two through the intermediate
/// posture equidistant from both.
pub fn cubic_spiral(start: &[f64], goal: &[f64]) -> Result<SpiralPath> {
    let (d, phi) = chord(start, goal)?;
    let (t1, t2) = (wrap(start[2] - phi), wrap(goal[2] - phi));
    let p1 = [start[0], start[1], start[2]];
    if wrap(t1 + t2).abs() <= SYMMETRY_TOL {
        let one = spiral(p1, d, -2.0 * t1)?;
        return Ok(SpiralPath {
            pieces: [one; 2],
            count: 1,
        });
    }
    // Chord frame: q = (d/2, (d/2) tan β) with β = (θ₁ − θ₂)/4, heading θ_q = −(θ₁ + θ₂)/2.
    let beta = (t1 - t2) / 4.0;
    let half = 0.5 * d / beta.cos();
    let first = spiral(p1, half, -(3.0 * t1 + t2) / 2.0)?;
    let (sq, cq) = (phi + beta).sin_cos();
    let q = [
        p1[0] + half * cq,
        p1[1] + half * sq,
        first.heading(first.length),
    ];
    let second = spiral(q, half, (t1 + 3.0 * t2) / 2.0)?;
    Ok(SpiralPath {
        pieces: [first, second],
        count: 2,
    })
}

/// Distance and direction from `start` to `goal`, checked.
fn chord(start: &[f64], goal: &[f64]) -> Result<(f64, f64)> {
    check_vector("start", start, 3)?;
    check_vector("goal", goal, 3)?;
    let (dx, dy) = (goal[0] - start[0], goal[1] - start[1]);
    let d = dx.hypot(dy);
    if d <= 1e-12 * (1.0 + start[0].abs().max(start[1].abs())) {
        return Err(invalid(
            "goal",
            "a position distinct from the start's",
            format!("distance {d} m"),
        ));
    }
    Ok((d, dy.atan2(dx)))
}

/// The spiral of deflection `alpha` whose chord from `start` has length `d`.
fn spiral(start: [f64; 3], d: f64, alpha: f64) -> Result<CubicSpiral> {
    let big_d = chord_ratio(alpha);
    if big_d <= 1e-9 {
        return Err(invalid(
            "goal",
            "postures joined by spirals of deflection |α| with D(α) > 0 (|α| < 4.9036 rad)",
            format!("a spiral of deflection {alpha} rad (D = {big_d})"),
        ));
    }
    Ok(CubicSpiral {
        start,
        length: d / big_d,
        deflection: alpha,
    })
}

/// D(α) = ∫₀¹ cos(α(3σ² − 2σ³ − ½)) dσ, the chord per unit length.
pub fn chord_ratio(alpha: f64) -> f64 {
    gauss_legendre()
        .iter()
        .map(|&(u, w)| w * (alpha * (u * u * (3.0 - 2.0 * u) - 0.5)).cos())
        .sum()
}

/// Nodes of Gauss–Legendre quadrature.
const NODES: usize = 16;

/// The 16-point Gauss–Legendre rule on [0, 1] (nodes, weights), by Newton on P₁₆ once.
fn gauss_legendre() -> &'static [(f64, f64); NODES] {
    static RULE: OnceLock<[(f64, f64); NODES]> = OnceLock::new();
    RULE.get_or_init(|| {
        std::array::from_fn(|i| {
            let n = NODES as f64;
            let mut x = (PI * (i as f64 + 0.75) / (n + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                // P_n(x) and P_n'(x) by the three-term recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=NODES {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                dp = n * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            (0.5 * (1.0 - x), 1.0 / ((1.0 - x * x) * dp * dp))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quadrature_integrates_polynomials_of_degree_31() {
        let sum: f64 = gauss_legendre().iter().map(|(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-14);
        let m31: f64 = gauss_legendre().iter().map(|(u, w)| w * u.powi(31)).sum();
        assert!((m31 - 1.0 / 32.0).abs() < 1e-15);
        // D(0) = 1 and D is even.
        assert!((chord_ratio(0.0) - 1.0).abs() < 1e-15);
        assert!((chord_ratio(2.0) - chord_ratio(-2.0)).abs() < 1e-15);
    }
}
