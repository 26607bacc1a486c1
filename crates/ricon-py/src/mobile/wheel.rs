//! `ricon.mobile.Wheel` (core `ricon::mobile::wheel`).

use pyo3::prelude::*;
use ricon::mobile::{Wheel, WheelKind};

use crate::errors::{raise, IntoPy};

/// One wheel: `kind` "fixed", "steered", "castor" (with `offset`, m), "mecanum" (with
/// `roller_angle` η, rad, its sign the roller hand) or "ball"; hip `position` (x, y) in the robot
/// frame (m), `heading` (rad; the reference steering angle of steered wheels and castors),
/// `radius` (m); `driven` wheels have a motor (and an encoder), `sensed` ones an encoder.
#[pyclass(name = "Wheel", module = "ricon.mobile", frozen)]
#[derive(Clone)]
pub struct PyWheel {
    pub(super) inner: Wheel,
}

#[pymethods]
impl PyWheel {
    #[new]
    #[pyo3(signature = (name, kind="fixed", position=(0.0, 0.0), heading=0.0, radius=0.1, offset=None, roller_angle=None, driven=false, sensed=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        name: &str,
        kind: &str,
        position: (f64, f64),
        heading: f64,
        radius: f64,
        offset: Option<f64>,
        roller_angle: Option<f64>,
        driven: bool,
        sensed: bool,
    ) -> PyResult<Self> {
        let extra = |what: &str, given: bool| {
            if given {
                Err(raise(
                    "ArgumentError",
                    format!(
                        "wheel \"{name}\": {what} applies only to {}",
                        if what == "offset" {
                            "castors"
                        } else {
                            "Mecanum wheels"
                        }
                    ),
                ))
            } else {
                Ok(())
            }
        };
        let kind = match kind {
            "fixed" | "steered" | "ball" => {
                extra("offset", offset.is_some())?;
                extra("roller_angle", roller_angle.is_some())?;
                match kind {
                    "fixed" => WheelKind::Fixed,
                    "steered" => WheelKind::Steered,
                    _ => WheelKind::Ball,
                }
            }
            "castor" => {
                extra("roller_angle", roller_angle.is_some())?;
                let Some(offset) = offset else {
                    return Err(raise("ArgumentError", format!("wheel \"{name}\": a castor needs its offset (m)")));
                };
                WheelKind::Castor { offset }
            }
            "mecanum" => {
                extra("offset", offset.is_some())?;
                let Some(roller_angle) = roller_angle else {
                    return Err(raise("ArgumentError", format!("wheel \"{name}\": a Mecanum wheel needs its roller_angle (rad; its sign is the roller hand)")));
                };
                WheelKind::Mecanum { roller_angle }
            }
            other => {
                return Err(raise(
                    "ArgumentError",
                    format!("kind: expected \"fixed\", \"steered\", \"castor\", \"mecanum\" or \"ball\", got {other:?}"),
                ))
            }
        };
        let mut inner =
            Wheel::new(name, kind, [position.0, position.1], heading, radius).py_err()?;
        if driven {
            inner = inner.driven();
        } else if sensed {
            inner = inner.sensed();
        }
        Ok(PyWheel { inner })
    }

    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner.kind {
            WheelKind::Fixed => "fixed",
            WheelKind::Steered => "steered",
            WheelKind::Castor { .. } => "castor",
            WheelKind::Mecanum { .. } => "mecanum",
            WheelKind::Ball => "ball",
        }
    }

    #[getter]
    fn position(&self) -> (f64, f64) {
        (self.inner.position[0], self.inner.position[1])
    }

    #[getter]
    fn heading(&self) -> f64 {
        self.inner.heading
    }

    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }

    /// Castor offset (m) or Mecanum roller angle (rad); None for the other kinds.
    #[getter]
    fn parameter(&self) -> Option<f64> {
        match self.inner.kind {
            WheelKind::Castor { offset } => Some(offset),
            WheelKind::Mecanum { roller_angle } => Some(roller_angle),
            _ => None,
        }
    }

    #[getter]
    fn driven(&self) -> bool {
        self.inner.driven
    }

    #[getter]
    fn sensed(&self) -> bool {
        self.inner.sensed
    }

    fn __repr__(&self) -> String {
        let w = &self.inner;
        format!(
            "Wheel({:?}, {}, at ({}, {}), heading {}, radius {})",
            w.name,
            self.kind(),
            w.position[0],
            w.position[1],
            w.heading,
            w.radius
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWheel>()
}
