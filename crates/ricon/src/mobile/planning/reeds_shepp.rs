//! Reeds–Shepp shortest paths for a car that drives forwards and backwards (SCOPE 5.5, 5.6;
//! J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both forwards and
//! backwards", Pacific J. Math. 145(2), 1990).
//!
//! The shortest path is one of 48 words of at most five segments (arcs C of the minimum radius,
//! lines S, cusps |) in the families CSC, C|C|C, C|CC, CC|C, CC|CC, C|CC|C, C|C(π/2)SC,
//! CSC(π/2)|C, C|C(π/2)SC(π/2)|C. The paper's section 8 solves one base word of each family in
//! closed form for a goal (x, y, φ) in the start frame and units of the radius (formulas
//! 8.1–8.11); the others follow from three symmetries of the problem:
//!
//! * time flip (x, y, φ) → (−x, y, −φ): every segment driven in the other direction;
//! * reflection (x, y, φ) → (x, −y, −φ): left and right exchanged;
//! * backwards (x, y, φ) → (x cos φ + y sin φ, x sin φ − y cos φ, φ): the segments in reverse
//!   order (used for the families that are not their own reverse: CCC and CCSC).
//!
//! Every candidate is generated and the shortest (by driven length) returned.

use std::f64::consts::{FRAC_PI_2, PI};

use super::segment_path::{normalized, Segment, SegmentPath, Steer, MAX_SEGMENTS};
use crate::error::Result;
use crate::spatial::wrap;

/// Tolerance of the sign conditions on segment lengths (units of the radius).
const EPS: f64 = 1e-10;

/// A candidate in units of the radius.
#[derive(Clone, Copy)]
struct Word {
    segments: [Segment; MAX_SEGMENTS],
    count: usize,
}

impl Word {
    fn new(steers: &[Steer], lengths: &[f64]) -> Self {
        let mut segments = [Segment {
            steer: Steer::Straight,
            length: 0.0,
        }; MAX_SEGMENTS];
        for ((s, &steer), &length) in segments.iter_mut().zip(steers).zip(lengths) {
            *s = Segment { steer, length };
        }
        Self {
            segments,
            count: steers.len(),
        }
    }

    fn length(&self) -> f64 {
        self.segments[..self.count]
            .iter()
            .map(|s| s.length.abs())
            .sum()
    }
}

/// Radius and angle of (x, y).
fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

use Steer::{Left as L, Right as R, Straight as S};

/// 8.1, L⁺S⁺L⁺.
fn csc_same(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    let v = wrap(phi - t);
    (t >= -EPS && v >= -EPS).then(|| Word::new(&[L, S, L], &[t, u, v]))
}

/// 8.2, L⁺S⁺R⁺.
fn csc_opposite(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    if u1 * u1 < 4.0 {
        return None;
    }
    let u = (u1 * u1 - 4.0).sqrt();
    let t = wrap(t1 + 2.0f64.atan2(u));
    let v = wrap(t - phi);
    (t >= -EPS && v >= -EPS).then(|| Word::new(&[L, S, R], &[t, u, v]))
}

/// 8.3–8.4, L⁺R⁻L (the last arc either way).
fn ccc(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 > 4.0 {
        return None;
    }
    let u = -2.0 * (u1 / 4.0).asin();
    let t = wrap(theta + u / 2.0 + PI);
    let v = wrap(phi - t + u);
    (t >= -EPS && u <= EPS).then(|| Word::new(&[L, R, L], &[t, u, v]))
}

/// The first and last arcs of the CCCC words (the paper's τ and ω) for middle arcs u and v.
fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = wrap(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 { wrap(t1 + PI) } else { wrap(t1) };
    (tau, wrap(tau - u + v - phi))
}

/// 8.7, L⁺R⁺ᵤL⁻ᵤR⁻.
fn cccc_inner_cusp(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (2.0 + xi.hypot(eta)) / 4.0;
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    let (t, v) = tau_omega(u, -u, xi, eta, phi);
    (t >= -EPS && v <= EPS).then(|| Word::new(&[L, R, L, R], &[t, u, -u, v]))
}

/// 8.8, L⁺R⁻ᵤL⁻ᵤR⁺.
fn cccc_two_cusps(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -FRAC_PI_2 {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, phi);
    (t >= -EPS && v >= -EPS).then(|| Word::new(&[L, R, L, R], &[t, u, u, v]))
}

/// 8.9, L⁺R⁻(π/2)S⁻L⁻.
fn ccsc_same(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho < 2.0 {
        return None;
    }
    let r = (rho * rho - 4.0).sqrt();
    let u = 2.0 - r;
    let t = wrap(theta + r.atan2(-2.0));
    let v = wrap(phi - FRAC_PI_2 - t);
    (t >= -EPS && u <= EPS && v <= EPS).then(|| Word::new(&[L, R, S, L], &[t, -FRAC_PI_2, u, v]))
}

/// 8.10, L⁺R⁻(π/2)S⁻R⁻.
fn ccsc_opposite(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (rho, t) = polar(-eta, xi);
    if rho < 2.0 {
        return None;
    }
    let u = 2.0 - rho;
    let v = wrap(t + FRAC_PI_2 - phi);
    (t >= -EPS && u <= EPS && v <= EPS).then(|| Word::new(&[L, R, S, R], &[t, -FRAC_PI_2, u, v]))
}

/// 8.11, L⁺R⁻(π/2)S⁻L⁻(π/2)R⁺.
fn ccscc(x: f64, y: f64, phi: f64) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = xi.hypot(eta);
    if rho < 2.0 {
        return None;
    }
    let u = 4.0 - (rho * rho - 4.0).sqrt();
    if u > EPS {
        return None;
    }
    let t = wrap(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    let v = wrap(t - phi);
    (t >= -EPS && v >= -EPS)
        .then(|| Word::new(&[L, R, S, L, R], &[t, -FRAC_PI_2, u, -FRAC_PI_2, v]))
}

type Family = fn(f64, f64, f64) -> Option<Word>;

/// The base words and whether their reverse is another family member.
const FAMILIES: [(Family, bool); 8] = [
    (csc_same, false),
    (csc_opposite, false),
    (ccc, true),
    (cccc_inner_cusp, false),
    (cccc_two_cusps, false),
    (ccsc_same, true),
    (ccsc_opposite, true),
    (ccscc, false),
];

/// Every candidate word to the normalised goal `g`, each transformed back to the query.
fn candidates([x, y, phi]: [f64; 3], mut each: impl FnMut(&Word)) {
    let (s, c) = phi.sin_cos();
    for (family, reversible) in FAMILIES {
        for backwards in [false, true] {
            if backwards && !reversible {
                continue;
            }
            let (bx, by) = if backwards {
                (x * c + y * s, x * s - y * c)
            } else {
                (x, y)
            };
            for (flip, reflect) in [(false, false), (true, false), (false, true), (true, true)] {
                let fx = if flip { -bx } else { bx };
                let fy = if reflect { -by } else { by };
                let fphi = if flip != reflect { -phi } else { phi };
                if let Some(mut w) = family(fx, fy, fphi) {
                    let segs = &mut w.segments[..w.count];
                    for seg in segs.iter_mut() {
                        if flip {
                            seg.length = -seg.length;
                        }
                        if reflect {
                            seg.steer = seg.steer.mirrored();
                        }
                    }
                    if backwards {
                        segs.reverse();
                    }
                    each(&w);
                }
            }
        }
    }
}

/// The shortest path from `start` to `goal` ([x, y, θ] each) for a car of minimum turning
/// radius `radius` (m, > 0) that drives both ways; segment lengths are signed (negative
/// backwards) and [`SegmentPath::length`] is the distance driven.
pub fn reeds_shepp(start: &[f64], goal: &[f64], radius: f64) -> Result<SegmentPath> {
    let (start, g) = normalized(start, goal, radius)?;
    let mut best: Option<Word> = None;
    candidates(g, |w| {
        if best.is_none_or(|b| w.length() < b.length()) {
            best = Some(*w);
        }
    });
    // L⁺S⁺L⁺ or one of its symmetric images exists for every goal.
    let w = best.expect("a CSC word always exists");
    Ok(SegmentPath::new(start, radius, &w.segments[..w.count]))
}

/// Every Reeds–Shepp candidate path from `start` to `goal` (all words the formulas admit, not
/// only the shortest), passed to `each` in turn.
pub fn reeds_shepp_candidates(
    start: &[f64],
    goal: &[f64],
    radius: f64,
    mut each: impl FnMut(&SegmentPath),
) -> Result<()> {
    let (start, g) = normalized(start, goal, radius)?;
    candidates(g, |w| {
        each(&SegmentPath::new(start, radius, &w.segments[..w.count]))
    });
    Ok(())
}
