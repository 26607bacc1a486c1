//! Table look-up to cut IK time (SCOPE 2.10): a sine/cosine table with linear interpolation, and
//! a workspace-indexed seed table for the numeric solver.
//!
//! **Trigonometric table.** N + 1 samples of sin over one period, step h = 2π/N; between samples
//! the linear interpolant of a function f errs by at most max|f″|·h²/8, and |sin″| ≤ 1, so
//! |ŝin(x) − sin x| ≤ h²/8 everywhere ([`SinCosTable::bound`]; the bound is reached midway
//! between samples near the peaks).
//!
//! **Seed table.** The tool positions of random configurations within the joint limits bucketed
//! on a grid over the reachable box; a target's cell (or the nearest non-empty one) gives the
//! configuration whose pose is nearest the target's, to seed [`super::numeric::solve`].

use std::f64::consts::TAU;

use nalgebra::Matrix4;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::arm::kinematics::forward_kinematics;
use crate::arm::{ArmData, ArmModel};
use crate::error::{check_finite, Error, Result};

/// sin and cos by linear interpolation in a table of `n` intervals per period.
#[derive(Debug, Clone, PartialEq)]
pub struct SinCosTable {
    values: Vec<f64>,
    inv_step: f64,
}

impl SinCosTable {
    /// A table of `n` ≥ 4 intervals (n + 1 samples of sin over [0, 2π]).
    pub fn new(n: usize) -> Result<Self> {
        if !(4..=1 << 24).contains(&n) {
            return Err(Error::InvalidArgument {
                arg: "n",
                expected: "4 to 2²⁴ intervals".into(),
                got: n.to_string(),
            });
        }
        let h = TAU / n as f64;
        Ok(SinCosTable {
            values: (0..=n).map(|i| (i as f64 * h).sin()).collect(),
            inv_step: 1.0 / h,
        })
    }

    /// The interpolation error bound h²/8.
    pub fn bound(&self) -> f64 {
        let h = 1.0 / self.inv_step;
        h * h / 8.0
    }

    /// ŝin(x) for finite x (reduced to [0, 2π)).
    #[inline]
    pub fn sin(&self, x: f64) -> f64 {
        let u = x.rem_euclid(TAU) * self.inv_step;
        let i = (u as usize).min(self.values.len() - 2);
        let f = u - i as f64;
        self.values[i] + f * (self.values[i + 1] - self.values[i])
    }

    /// ĉos(x) = ŝin(x + π/2).
    #[inline]
    pub fn cos(&self, x: f64) -> f64 {
        self.sin(x + std::f64::consts::FRAC_PI_2)
    }

    /// `f` (such as [`SinCosTable::sin`]) of every angle of `x` (rad), which must be finite.
    pub fn map(&self, x: &[f64], f: fn(&SinCosTable, f64) -> f64) -> Result<Vec<f64>> {
        crate::error::check_finite("x", x)?;
        Ok(x.iter().map(|v| f(self, *v)).collect())
    }
}

/// Seeds for the numeric solver indexed by tool position.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedTable {
    lo: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    /// Per cell: the index of its configuration in `configs`, or usize::MAX when empty.
    cells: Vec<usize>,
    configs: Vec<f64>,
    dof: usize,
}

impl SeedTable {
    /// Sample `samples` configurations of `model` (seeded by `seed`) within its limits (±π, ±1 m
    /// when unlimited) and bucket their tool positions on cubes of `cell` metres.
    pub fn new(model: &ArmModel, samples: usize, cell: f64, seed: u64) -> Result<Self> {
        if !(cell.is_finite() && cell > 0.0) || samples == 0 || samples > 10_000_000 {
            return Err(Error::InvalidArgument {
                arg: "cell",
                expected: "a finite cell size > 0 m and 1 to 10⁷ samples".into(),
                got: format!("cell {cell}, samples {samples}"),
            });
        }
        let n = model.dof();
        let mut data = ArmData::new(model);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut configs = Vec::with_capacity(samples * n);
        let mut points = Vec::with_capacity(samples);
        for _ in 0..samples {
            configs.extend(super::numeric::random_q(model, &mut rng));
            let t = forward_kinematics(model, &mut data, &configs[configs.len() - n..])?;
            points.push([t[(0, 3)], t[(1, 3)], t[(2, 3)]]);
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / cell) as usize + 1).min(1024));
        let mut table = SeedTable {
            lo,
            cell,
            dims,
            cells: vec![usize::MAX; dims[0] * dims[1] * dims[2]],
            configs,
            dof: n,
        };
        for (i, p) in points.iter().enumerate() {
            let c = table.index(p);
            if table.cells[c] == usize::MAX {
                table.cells[c] = i;
            }
        }
        Ok(table)
    }

    fn coords(&self, p: &[f64; 3]) -> [usize; 3] {
        [0, 1, 2]
            .map(|k| (((p[k] - self.lo[k]) / self.cell).max(0.0) as usize).min(self.dims[k] - 1))
    }

    fn index(&self, p: &[f64; 3]) -> usize {
        let c = self.coords(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Joints per configuration.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Occupied cells.
    pub fn filled(&self) -> usize {
        self.cells.iter().filter(|c| **c != usize::MAX).count()
    }

    /// The seed for `target`: the configuration of its cell, or of the nearest occupied cell
    /// (searched in growing shells).
    pub fn seed(&self, target: &Matrix4<f64>) -> Result<&[f64]> {
        let p = [target[(0, 3)], target[(1, 3)], target[(2, 3)]];
        check_finite("T", &p)?;
        let c = self.coords(&p);
        let largest = self.dims.iter().copied().max().unwrap_or(1);
        for r in 0..largest as isize {
            let mut best: Option<(usize, isize)> = None;
            for dz in -r..=r {
                for dy in -r..=r {
                    for dx in -r..=r {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                            continue;
                        }
                        let at = [c[0] as isize + dx, c[1] as isize + dy, c[2] as isize + dz];
                        if (0..3).any(|k| at[k] < 0 || at[k] >= self.dims[k] as isize) {
                            continue;
                        }
                        let i = self.cells[((at[2] as usize * self.dims[1]) + at[1] as usize)
                            * self.dims[0]
                            + at[0] as usize];
                        let d = dx * dx + dy * dy + dz * dz;
                        if i != usize::MAX && best.is_none_or(|(_, b)| d < b) {
                            best = Some((i, d));
                        }
                    }
                }
            }
            if let Some((i, _)) = best {
                return Ok(&self.configs[i * self.dof..(i + 1) * self.dof]);
            }
        }
        Err(Error::InvalidArgument {
            arg: "T",
            expected: "a table with at least one sample".into(),
            got: "an empty table".into(),
        })
    }
}
