//! A tractor pulling n trailers, each hitched on the axle of the body in front (SCOPE 2.13,
//! 5.5): the standard n-trailer kinematics. With tractor speed v₀ and turn rate ω₀, trailer i
//! (hitch length dᵢ from the previous axle to its own) has vᵢ = vᵢ₋₁·cos(θᵢ₋₁ − θᵢ) and
//! θ̇ᵢ = vᵢ₋₁·sin(θᵢ₋₁ − θᵢ)/dᵢ. Trailer i's axle midpoint lies dᵢ behind the one in front,
//! along its heading θᵢ.

use crate::error::{check_len, check_vector, Error, Result};
use crate::spatial::wrap;

/// A tractor with n on-axle trailers: its state is [x, y, θ₀, θ₁ … θₙ], the tractor's axle
/// midpoint (m) and every body's heading (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct TractorTrailer {
    /// Hitch lengths d₁ … dₙ (m).
    pub hitches: Vec<f64>,
    /// Half the track of every axle (m) and the wheel radius (m).
    pub half_track: f64,
    pub radius: f64,
}

impl TractorTrailer {
    /// A tractor pulling trailers of hitch lengths `hitches` (m), every axle of half track
    /// `half_track` (m) on wheels of radius `radius` (m); all finite and > 0, else `Error::Model`.
    pub fn new(hitches: Vec<f64>, half_track: f64, radius: f64) -> Result<Self> {
        for (i, d) in hitches.iter().enumerate() {
            if !(*d > 0.0 && d.is_finite()) {
                return Err(Error::Model {
                    detail: format!(
                        "trailer {}: hitch length {d}; expected a finite length > 0 m",
                        i + 1
                    ),
                });
            }
        }
        for (what, v) in [("half track", half_track), ("wheel radius", radius)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::Model {
                    detail: format!("{what} {v}; expected a finite length > 0 m"),
                });
            }
        }
        Ok(Self {
            hitches,
            half_track,
            radius,
        })
    }

    /// Number of trailers.
    pub fn trailers(&self) -> usize {
        self.hitches.len()
    }

    /// Every body's axle midpoint [x, y] (m) of `state` (n + 3), tractor first, into `out`
    /// (n + 1 rows of 2).
    pub fn axles(&self, state: &[f64], out: &mut [f64]) -> Result<()> {
        check_vector("state", state, self.trailers() + 3)?;
        check_len("out", out, 2 * (self.trailers() + 1))?;
        for (o, p) in out.chunks_mut(2).zip(axles(&self.hitches, state)) {
            o.copy_from_slice(&p);
        }
        Ok(())
    }

    /// The last trailer's axle pose [xₙ, yₙ, θₙ] (m, rad) of `state` (n + 3): the point whose
    /// path the chained form and the trailer controllers steer.
    pub fn last_axle(&self, state: &[f64]) -> Result<[f64; 3]> {
        let n = self.trailers();
        check_vector("state", state, n + 3)?;
        let [x, y] = last_axle(&self.hitches, state);
        Ok([x, y, state[n + 2]])
    }

    /// State rates for the state [x, y, θ₀, θ₁ … θₙ] (the tractor's axle midpoint and every
    /// body's heading) under tractor inputs (v₀, ω₀); also each body's axle speed into `speeds`.
    pub fn rates(
        &self,
        state: &[f64],
        v0: f64,
        omega0: f64,
        rates: &mut [f64],
        speeds: &mut [f64],
    ) -> Result<()> {
        let n = self.trailers();
        check_vector("state", state, n + 3)?;
        check_vector("inputs", &[v0, omega0], 2)?;
        check_len("rates", rates, n + 3)?;
        check_len("speeds", speeds, n + 1)?;
        let (s, c) = state[2].sin_cos();
        rates[0] = v0 * c;
        rates[1] = v0 * s;
        rates[2] = omega0;
        speeds[0] = v0;
        for i in 1..=n {
            let (sd, cd) = (state[1 + i] - state[2 + i]).sin_cos();
            rates[2 + i] = speeds[i - 1] * sd / self.hitches[i - 1];
            speeds[i] = speeds[i - 1] * cd;
        }
        Ok(())
    }

    /// The rolling rates (left, right) of every body's axle (n + 1 pairs) for the rates of
    /// [`Self::rates`].
    pub fn wheel_rates(&self, rates: &[f64], speeds: &[f64], out: &mut [f64]) -> Result<()> {
        let n = self.trailers();
        check_len("out", out, 2 * (n + 1))?;
        for i in 0..=n {
            let turn = rates[2 + i] * self.half_track;
            out[2 * i] = (speeds[i] - turn) / self.radius;
            out[2 * i + 1] = (speeds[i] + turn) / self.radius;
        }
        Ok(())
    }
}

/// The axle midpoints of `state` = [x, y, θ₀ … θₙ] for hitch lengths `hitches` (d₁ … dₙ): the
/// tractor's (x, y), then each trailer's dᵢ(cos θᵢ, sin θᵢ) behind the one in front.
pub(crate) fn axles<'a>(
    hitches: &'a [f64],
    state: &'a [f64],
) -> impl Iterator<Item = [f64; 2]> + 'a {
    let start = [state[0], state[1]];
    std::iter::once(start).chain(
        hitches
            .iter()
            .zip(&state[3..])
            .scan(start, |[x, y], (d, th)| {
                *x -= d * th.cos();
                *y -= d * th.sin();
                Some([*x, *y])
            }),
    )
}

/// The last axle midpoint of [`axles`].
pub(crate) fn last_axle(hitches: &[f64], state: &[f64]) -> [f64; 2] {
    axles(hitches, state).last().expect("the tractor's axle")
}

/// The hitch angles θᵢ₋₁ − θᵢ (rad, wrapped to [−π, π)) of the headings [θ₀ … θₙ].
pub(crate) fn hitch_angles(headings: &[f64]) -> impl Iterator<Item = f64> + '_ {
    headings.windows(2).map(|w| wrap(w[0] - w[1]))
}
