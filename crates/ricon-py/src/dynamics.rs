//! The dynamics methods of `ricon.ArmModel`: inverse and forward dynamics, M, C, g and energy.

use numpy::PyArrayDyn;
use pyo3::prelude::*;
use ricon::arm::dynamics as dyn_;
use ricon::arm::ArmData;

use crate::arm::PyArmModel;
use crate::convert::{map_items, map_stacked};

type Out<'py> = PyResult<Bound<'py, PyArrayDyn<f64>>>;

#[pymethods]
impl PyArmModel {
    /// Joint torques τ = M(q)q̈ + C(q, q̇)q̇ + g(q) (n,), or (N, n) for stacks, by recursive
    /// Newton–Euler. `actuators=True` adds motor inertia G²Jm·q̈ and friction (see the docs).
    #[pyo3(signature = (q, qd, qdd, actuators=false))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        actuators: bool,
    ) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let args = [(q, "q"), (qd, "qd"), (qdd, "qdd")];
        let mut guard = self.data.lock().expect("workspace lock");
        map_stacked(
            py,
            &args,
            n,
            &[n],
            Some(&mut *guard),
            || ArmData::new(model),
            |data, x, tau| {
                dyn_::inverse_dynamics(
                    model,
                    data,
                    &x[..n],
                    &x[n..2 * n],
                    &x[2 * n..],
                    actuators,
                    tau,
                )
            },
        )
    }

    /// Joint accelerations q̈ (n,) or (N, n) for torques τ at (q, q̇): M⁻¹(τ − C q̇ − g), with the
    /// actuator terms when `actuators=True`. Raises SingularError if M is not positive definite.
    #[pyo3(signature = (q, qd, tau, actuators=false))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        actuators: bool,
    ) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let args = [(q, "q"), (qd, "qd"), (tau, "tau")];
        let mut guard = self.data.lock().expect("workspace lock");
        map_stacked(
            py,
            &args,
            n,
            &[n],
            Some(&mut *guard),
            || ArmData::new(model),
            |data, x, qdd| {
                dyn_::forward_dynamics(
                    model,
                    data,
                    &x[..n],
                    &x[n..2 * n],
                    &x[2 * n..],
                    actuators,
                    qdd,
                )
            },
        )
    }

    /// The mass matrix M(q) (n, n), or (N, n, n), by the composite rigid body algorithm; with
    /// `actuators=True` the reflected motor inertias G²Jm are added to the diagonal.
    #[pyo3(signature = (q, actuators=false))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        actuators: bool,
    ) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let mut guard = self.data.lock().expect("workspace lock");
        map_items(
            py,
            q,
            "q",
            &[n],
            &[n, n],
            None,
            Some(&mut *guard),
            || ArmData::new(model),
            |data, q, m| {
                dyn_::mass_matrix(model, data, q, m)?;
                if actuators {
                    dyn_::actuator::add_reflected_inertia(model, m);
                }
                Ok(())
            },
        )
    }

    /// The Coriolis/centrifugal matrix C(q, q̇) (n, n), or (N, n, n), with Ṁ − 2C skew-symmetric.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let args = [(q, "q"), (qd, "qd")];
        let mut guard = self.data.lock().expect("workspace lock");
        map_stacked(
            py,
            &args,
            n,
            &[n, n],
            Some(&mut *guard),
            || ArmData::new(model),
            |data, x, c| dyn_::coriolis_matrix(model, data, &x[..n], &x[n..], c),
        )
    }

    /// Gravity torques g(q) (n,), or (N, n): the torques that hold the arm still.
    fn gravity_torque<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let mut guard = self.data.lock().expect("workspace lock");
        map_items(
            py,
            q,
            "q",
            &[n],
            &[n],
            None,
            Some(&mut *guard),
            || ArmData::new(model),
            |data, q, g| dyn_::gravity_torque(model, data, q, g),
        )
    }

    /// Kinetic and potential energy [T, V] (2,), or (N, 2), of the rigid arm (J, V = 0 with every
    /// centre of mass at the world origin).
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> Out<'py> {
        let (model, n) = (&self.model, self.model.dof());
        let args = [(q, "q"), (qd, "qd")];
        let mut guard = self.data.lock().expect("workspace lock");
        map_stacked(
            py,
            &args,
            n,
            &[2],
            Some(&mut *guard),
            || ArmData::new(model),
            |data, x, e| {
                (e[0], e[1]) = dyn_::energy(model, data, &x[..n], &x[n..])?;
                Ok(())
            },
        )
    }
}
