//! The adaptive Dormand–Prince 5(4) method (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.4–5): fifth-order steps with an embedded fourth-order error estimate and
//! step-size control, the same pair as MATLAB's ode45 and SciPy's RK45.

use crate::error::{Error, Result};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus the embedded fourth-order ones: the error estimate's coefficients.
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];
/// Coefficients of the fourth-order continuous extension (dense output) of the method, as in
/// Hairer & Wanner's `dopri5` code: y(t₀ + θh) = y₀ + θ(r₂ + (1 − θ)(r₃ + θ(r₄ + (1 − θ)r₅))).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];
/// Steps taken within one call before giving up (a stiff or singular plant).
const MAX_STEPS: usize = 100_000;

/// Stage buffers and the step size carried from one call to the next.
#[derive(Debug, Clone)]
pub(crate) struct DormandPrince {
    k: [Vec<f64>; 7],
    /// x' at the start, which the caller writes before each call (it has it from other work).
    pub start: Vec<f64>,
    stage: Vec<f64>,
    next: Vec<f64>,
    h: f64,
}

impl DormandPrince {
    pub fn new(len: usize) -> Self {
        let z = || vec![0.0; len];
        DormandPrince {
            k: [z(), z(), z(), z(), z(), z(), z()],
            start: z(),
            stage: z(),
            next: z(),
            h: 0.0,
        }
    }

    /// Advance x' = f(t, x) from t over `span` to within the tolerances, from x' at t in `start`;
    /// returns the steps taken.
    /// The solution at each of the increasing `outputs` times (within (t, t + span]) is written to
    /// `dense` (one row of x.len() values each) from the continuous extension of the step that
    /// contains it, so output times never shorten the steps.
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
        t: f64,
        x: &mut [f64],
        span: f64,
        rtol: f64,
        atol: f64,
        outputs: &[f64],
        dense: &mut [f64],
    ) -> Result<usize> {
        let n = x.len();
        let end = t + span;
        let mut now = t;
        if self.h <= 0.0 || self.h > span {
            self.h = span;
        }
        self.k[0].copy_from_slice(&self.start);
        let mut steps = 0;
        let mut next_output = 0;
        // Stop within round-off of the end rather than take a vanishing last step.
        while end - now > 1e-12 * span {
            if steps == MAX_STEPS {
                return Err(Error::Diverged { time: now, detail: format!("Dormand–Prince needed more than {MAX_STEPS} steps in {span} s; the plant is too stiff for the tolerances") });
            }
            let h = self.h.min(end - now);
            for s in 1..7 {
                for (i, (stage, xi)) in self.stage.iter_mut().zip(x.iter()).enumerate() {
                    let sum: f64 = (0..s).map(|j| A[s][j] * self.k[j][i]).sum();
                    *stage = xi + h * sum;
                }
                let (_, rest) = self.k.split_at_mut(s);
                f(now + C[s] * h, &self.stage, &mut rest[0])?;
            }
            // The seventh stage is evaluated at the fifth-order solution (first same as last).
            self.next.copy_from_slice(&self.stage);
            let mut err = 0.0;
            for (i, (xi, next)) in x.iter().zip(&self.next).enumerate() {
                let e: f64 = (0..7).map(|j| E[j] * self.k[j][i]).sum::<f64>() * h;
                let scale = atol + rtol * xi.abs().max(next.abs());
                err += (e / scale).powi(2);
            }
            let err = (err / n as f64).sqrt();
            if !err.is_finite() {
                return Err(Error::Diverged {
                    time: now,
                    detail: "the Dormand–Prince error estimate is not finite".into(),
                });
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                while next_output < outputs.len() && outputs[next_output] <= now + h + 1e-12 * span
                {
                    let theta = (outputs[next_output] - now) / h;
                    let row = &mut dense[next_output * n..(next_output + 1) * n];
                    for (i, y) in row.iter_mut().enumerate() {
                        let (y0, y1) = (x[i], self.next[i]);
                        let r2 = y1 - y0;
                        let r3 = h * self.k[0][i] - r2;
                        let r4 = r2 - h * self.k[6][i] - r3;
                        let r5 = h * (0..7).map(|j| D[j] * self.k[j][i]).sum::<f64>();
                        *y = y0
                            + theta
                                * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)));
                    }
                    next_output += 1;
                }
                now += h;
                x.copy_from_slice(&self.next);
                self.k.swap(0, 6);
                steps += 1;
                if h == self.h {
                    self.h *= factor;
                }
            } else {
                self.h = h * factor;
            }
        }
        Ok(steps)
    }
}
