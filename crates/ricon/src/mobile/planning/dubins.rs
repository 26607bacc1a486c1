//! Dubins' shortest paths of bounded curvature driven forwards (SCOPE 5.5, 5.6; L. E. Dubins,
//! "On curves of minimal length with a constraint on average curvature, and with prescribed
//! initial and terminal positions and tangents", Am. J. Math. 79, 1957).
//!
//! The shortest path between two poses for a minimum turning radius r is one of the six words
//! CSC (LSL, RSR, LSR, RSL) and CCC (RLR, LRL), C an arc of radius r and S a line. Each word is
//! solved in closed form from the circles tangent to the start and goal headings: in the start
//! frame and units of r the start circles are centred at (0, ±1) and the goal's at
//! (x ∓ sin φ, y ± cos φ); CSC runs along an outer (same turns) or inner (opposite turns) common
//! tangent, CCC along a third circle touching both (two choices, both tried).

use std::f64::consts::TAU;

use super::segment_path::{normalized, Segment, SegmentPath, Steer};
use crate::error::Result;

/// The six Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DubinsWord {
    Lsl,
    Rsr,
    Lsr,
    Rsl,
    Rlr,
    Lrl,
}

impl DubinsWord {
    /// Every word.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::Lsl,
        DubinsWord::Rsr,
        DubinsWord::Lsr,
        DubinsWord::Rsl,
        DubinsWord::Rlr,
        DubinsWord::Lrl,
    ];

    /// The turns of the three segments.
    pub fn steers(self) -> [Steer; 3] {
        use Steer::*;
        match self {
            DubinsWord::Lsl => [Left, Straight, Left],
            DubinsWord::Rsr => [Right, Straight, Right],
            DubinsWord::Lsr => [Left, Straight, Right],
            DubinsWord::Rsl => [Right, Straight, Left],
            DubinsWord::Rlr => [Right, Left, Right],
            DubinsWord::Lrl => [Left, Right, Left],
        }
    }
}

/// A Dubins path: its word and segments (all driven forwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dubins {
    pub word: DubinsWord,
    pub path: SegmentPath,
}

/// The shortest forward path from `start` to `goal` ([x, y, θ] each) with turning radius
/// `radius` (m, > 0): the best of the six words.
pub fn dubins(start: &[f64], goal: &[f64], radius: f64) -> Result<Dubins> {
    let (start, g) = normalized(start, goal, radius)?;
    let best = DubinsWord::ALL
        .iter()
        .filter_map(|&w| word_lengths(w, g).map(|l| (w, l)))
        .min_by(|a, b| total(&a.1).total_cmp(&total(&b.1)));
    // LSL and RSR exist for every query, so there always is a best word.
    let (word, lengths) = best.expect("LSL always exists");
    let steers = word.steers();
    let unit: [Segment; 3] = std::array::from_fn(|i| Segment {
        steer: steers[i],
        length: lengths[i],
    });
    Ok(Dubins {
        word,
        path: SegmentPath::new(start, radius, &unit),
    })
}

fn total(l: &[f64; 3]) -> f64 {
    l[0] + l[1] + l[2]
}

/// The angle in [0, 2π).
fn turn(a: f64) -> f64 {
    a.rem_euclid(TAU)
}

/// The heading at point p of a circle centred at c turning with `sign` (+1 left, −1 right):
/// p − c = sign·(sin ψ, −cos ψ).
fn heading(p: [f64; 2], c: [f64; 2], sign: f64) -> f64 {
    (sign * (p[0] - c[0])).atan2(-sign * (p[1] - c[1]))
}

/// The segment lengths (units of r) of `word` to the normalised goal `g`, if it exists.
fn word_lengths(word: DubinsWord, [x, y, phi]: [f64; 3]) -> Option<[f64; 3]> {
    let (s, c) = phi.sin_cos();
    let centre = |sign: f64| [x - sign * s, y + sign * c];
    let [a, _, b] = word.steers().map(Steer::sign);
    let (c1, c2) = ([0.0, a], centre(b));
    let v = [c2[0] - c1[0], c2[1] - c1[1]];
    let d2 = v[0] * v[0] + v[1] * v[1];
    let dir = v[1].atan2(v[0]);
    match word {
        DubinsWord::Lsl | DubinsWord::Rsr => {
            Some([turn(a * dir), d2.sqrt(), turn(a * (phi - dir))])
        }
        DubinsWord::Lsr | DubinsWord::Rsl => {
            // Inner tangent: v = p·(cos ψ, sin ψ) + 2a·(sin ψ, −cos ψ).
            (d2 >= 4.0).then(|| {
                let p = (d2 - 4.0).sqrt();
                let psi = dir + a * 2.0f64.atan2(p);
                [turn(a * psi), p, turn(b * (phi - psi))]
            })
        }
        DubinsWord::Rlr | DubinsWord::Lrl => {
            let d = d2.sqrt();
            if !(1e-12..=4.0).contains(&d) {
                return None;
            }
            let h = (4.0 - d2 / 4.0).sqrt();
            [1.0, -1.0]
                .map(|side| {
                    let c3 = [
                        c1[0] + v[0] / 2.0 - side * h * v[1] / d,
                        c1[1] + v[1] / 2.0 + side * h * v[0] / d,
                    ];
                    let m1 = [(c1[0] + c3[0]) / 2.0, (c1[1] + c3[1]) / 2.0];
                    let m2 = [(c3[0] + c2[0]) / 2.0, (c3[1] + c2[1]) / 2.0];
                    let (psi1, psi2) = (heading(m1, c1, a), heading(m2, c3, -a));
                    [
                        turn(a * psi1),
                        turn(-a * (psi2 - psi1)),
                        turn(a * (phi - psi2)),
                    ]
                })
                .into_iter()
                .min_by(|p, q| total(p).total_cmp(&total(q)))
        }
    }
}
