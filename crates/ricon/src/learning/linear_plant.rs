//! A discrete-time linear plant x(t+1) = A·x(t) + B·u(t), y(t) = C·x(t): the setting of lifted
//! ILC (SCOPE 6.6). A trial of N samples maps the inputs u(0..N−1) to the outputs y(1..N), so
//! with relative degree one the lifted map y = G·u + C·A^{t}·x(0) is square and G lower
//! block-triangular with the Markov parameters C·A^{i−j}·B below the diagonal.

use nalgebra::{DMatrix, DVector};

use super::trial::check_lifted_size;
use crate::error::{check_vector, invalid, Error, Result};

#[derive(Debug, Clone, PartialEq)]
pub struct LinearPlant {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    /// The nominal initial state x(0) of every trial.
    pub x0: DVector<f64>,
}

impl LinearPlant {
    /// A (nx × nx), B (nx × nu) and C (ny × nx) given row-major, and x(0) (nx).
    pub fn new(
        a: &[f64],
        b: &[f64],
        c: &[f64],
        x0: &[f64],
        (nx, nu, ny): (usize, usize, usize),
    ) -> Result<Self> {
        if nx == 0 || nu == 0 || ny == 0 {
            return Err(Error::Shape {
                arg: "plant",
                expected: "at least one state, input and output".into(),
                got: format!("{nx} states, {nu} inputs, {ny} outputs"),
            });
        }
        check_vector("A", a, nx * nx)?;
        check_vector("B", b, nx * nu)?;
        check_vector("C", c, ny * nx)?;
        check_vector("x0", x0, nx)?;
        Ok(LinearPlant {
            a: DMatrix::from_row_slice(nx, nx, a),
            b: DMatrix::from_row_slice(nx, nu, b),
            c: DMatrix::from_row_slice(ny, nx, c),
            x0: DVector::from_column_slice(x0),
        })
    }

    /// A (nx × nx), B (nx × nu) and C (ny × nx) as matrices, and x(0) (nx; zero when `None`).
    pub fn from_matrices(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        x0: Option<&[f64]>,
    ) -> Result<Self> {
        let nx = a.nrows();
        if a.ncols() != nx || b.nrows() != nx || c.ncols() != nx {
            return Err(Error::Shape {
                arg: "A, B, C",
                expected: "(nx, nx), (nx, nu), (ny, nx)".into(),
                got: format!("{:?}, {:?}, {:?}", a.shape(), b.shape(), c.shape()),
            });
        }
        let zero = vec![0.0; nx];
        let row = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
        let dims = (nx, b.ncols(), c.nrows());
        LinearPlant::new(&row(a), &row(b), &row(c), x0.unwrap_or(&zero), dims)
    }

    pub fn states(&self) -> usize {
        self.a.nrows()
    }

    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }

    /// The outputs y(1..N) (N × ny, row-major) of one trial from `x0` under u(0..N−1) (N × nu),
    /// by the state recursion itself (not the lifted matrix).
    pub fn respond(&self, u: &[f64], x0: &[f64], y: &mut [f64]) -> Result<()> {
        let (nu, ny) = (self.inputs(), self.outputs());
        let samples = u.len() / nu;
        check_vector("u", u, samples * nu)?;
        check_vector("x0", x0, self.states())?;
        crate::error::check_len("y", y, samples * ny)?;
        let mut x = DVector::from_column_slice(x0);
        for (row, out) in u.chunks(nu).zip(y.chunks_mut(ny)) {
            x = &self.a * x + &self.b * DVector::from_column_slice(row);
            out.copy_from_slice((&self.c * &x).as_slice());
        }
        Ok(())
    }

    /// The lifted matrix G ((N·ny) × (N·nu)) of a trial of N ≥ 1 samples: block (i, j) =
    /// C·A^{i−j}·B for i ≥ j, zero above the diagonal. Larger than 1 GiB is an error.
    pub fn lifted(&self, samples: usize) -> Result<DMatrix<f64>> {
        let (nu, ny) = (self.inputs(), self.outputs());
        if samples == 0 {
            return Err(invalid("samples", "at least 1", "0"));
        }
        check_lifted_size(samples.saturating_mul(ny), samples.saturating_mul(nu))?;
        let mut g = DMatrix::zeros(samples * ny, samples * nu);
        let mut power_b = self.b.clone();
        for k in 0..samples {
            let markov = &self.c * &power_b;
            for j in 0..samples - k {
                g.view_mut(((j + k) * ny, j * nu), (ny, nu))
                    .copy_from(&markov);
            }
            power_b = &self.a * power_b;
        }
        Ok(g)
    }
}
