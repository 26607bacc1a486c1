//! The canonical Unimation PUMA 560 (SCOPE 2.7, 4.4).
//!
//! Sources of the numbers:
//! - Kinematics, standard DH (Paul's link twists, so the zero configuration is a right-handed arm):
//!   a₂ = 0.4318 m, a₃ = 0.0203 m, d₃ = 0.15005 m, d₄ = 0.4318 m, α = (90°, 0, −90°, 90°, −90°, 0),
//!   all other a, d zero — the consensus of P. Corke and B. Armstrong-Hélouvry, "A search for
//!   consensus among model parameters reported for the PUMA 560 robot", ICRA 1994, pp. 1608–1613.
//!   Frame 0 is at the shoulder; the 0.67183 m pedestal (B. Armstrong, O. Khatib, J. Burdick, "The
//!   explicit dynamic model and inertial parameters of the PUMA 560 arm", ICRA 1986, pp. 510–518)
//!   is an optional base transform, [`PEDESTAL_HEIGHT`].
//! - Link masses, centres of mass (link frame, m) and inertias about the centre of mass (kg·m²):
//!   Armstrong, Khatib & Burdick 1986, as converted to standard DH frames in Corke &
//!   Armstrong-Hélouvry 1994 (with the Tarn et al. corrections to the centres of mass of links 2
//!   and 3). Link 1 has no mass given; its inertia about z₀ is 0.35 kg·m² (entered as I_yy of frame 1,
//!   whose y axis is z₀).
//! - Actuators (motor inertia Jm, gear ratio G, viscous B and Coulomb Tc⁺/Tc⁻ friction at the motor):
//!   Corke & Armstrong-Hélouvry 1994, table of drive parameters.
//! - Joint limits: Wang & Chen, "A combined optimization method for solving the inverse kinematics
//!   problem", IEEE Trans. Robotics and Automation 7(4), 1991.
//!
//! Named configurations (P. Corke, Robotics Toolbox): qz (all zero, the "L"), qr (ready, arm
//! vertical), qs (stretched horizontally along x), qn (nominal table-top pose, non-singular; its
//! θ₃ = π is −π modulo 2π, inside the limits).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use nalgebra::{Matrix3, Vector3};

use crate::arm::model::{Actuator, ArmModel, Inertial, JointKind, Link};

/// Height of the shoulder axis above the floor mounting surface (m), Armstrong et al. 1986.
pub const PEDESTAL_HEIGHT: f64 = 0.67183;

struct Row {
    a: f64,
    alpha: f64,
    d: f64,
    limits_deg: (f64, f64),
    mass: f64,
    com: [f64; 3],
    /// Ixx, Iyy, Izz about the centre of mass (products of inertia are zero in this data set).
    inertia: [f64; 3],
    jm: f64,
    gear: f64,
    viscous: f64,
    coulomb: (f64, f64),
}

const TABLE: [Row; 6] = [
    Row {
        a: 0.0,
        alpha: FRAC_PI_2,
        d: 0.0,
        limits_deg: (-160.0, 160.0),
        mass: 0.0,
        com: [0.0, 0.0, 0.0],
        inertia: [0.0, 0.35, 0.0],
        jm: 200e-6,
        gear: -62.6111,
        viscous: 1.48e-3,
        coulomb: (0.395, -0.435),
    },
    Row {
        a: 0.4318,
        alpha: 0.0,
        d: 0.0,
        limits_deg: (-45.0, 225.0),
        mass: 17.4,
        com: [-0.3638, 0.006, 0.2275],
        inertia: [0.13, 0.524, 0.539],
        jm: 200e-6,
        gear: 107.815,
        viscous: 0.817e-3,
        coulomb: (0.126, -0.071),
    },
    Row {
        a: 0.0203,
        alpha: -FRAC_PI_2,
        d: 0.15005,
        limits_deg: (-225.0, 45.0),
        mass: 4.8,
        com: [-0.0203, -0.0141, 0.070],
        inertia: [0.066, 0.086, 0.0125],
        jm: 200e-6,
        gear: -53.7063,
        viscous: 1.38e-3,
        coulomb: (0.132, -0.105),
    },
    Row {
        a: 0.0,
        alpha: FRAC_PI_2,
        d: 0.4318,
        limits_deg: (-110.0, 170.0),
        mass: 0.82,
        com: [0.0, 0.019, 0.0],
        inertia: [1.8e-3, 1.3e-3, 1.8e-3],
        jm: 33e-6,
        gear: 76.0364,
        viscous: 71.2e-6,
        coulomb: (11.2e-3, -16.9e-3),
    },
    Row {
        a: 0.0,
        alpha: -FRAC_PI_2,
        d: 0.0,
        limits_deg: (-100.0, 100.0),
        mass: 0.34,
        com: [0.0, 0.0, 0.0],
        inertia: [0.3e-3, 0.4e-3, 0.3e-3],
        jm: 33e-6,
        gear: 71.923,
        viscous: 82.6e-6,
        coulomb: (9.26e-3, -14.5e-3),
    },
    Row {
        a: 0.0,
        alpha: 0.0,
        d: 0.0,
        limits_deg: (-266.0, 266.0),
        mass: 0.09,
        com: [0.0, 0.0, 0.032],
        inertia: [0.15e-3, 0.15e-3, 0.04e-3],
        jm: 33e-6,
        gear: 76.686,
        viscous: 36.7e-6,
        coulomb: (3.96e-3, -10.5e-3),
    },
];

/// The PUMA 560 with frame 0 at the shoulder, no tool, and gravity −9.81 m/s² along z₀.
pub fn puma560() -> ArmModel {
    let links = TABLE
        .iter()
        .enumerate()
        .map(|(i, r)| {
            Link::standard_dh(JointKind::Revolute, r.a, r.alpha, r.d, 0.0)
                .with_name(&format!("joint{}", i + 1))
                .with_limits(r.limits_deg.0.to_radians(), r.limits_deg.1.to_radians())
                .with_inertial(Inertial {
                    mass: r.mass,
                    com: Vector3::from(r.com),
                    inertia: Matrix3::from_diagonal(&Vector3::from(r.inertia)),
                })
                .with_actuator(Actuator {
                    motor_inertia: r.jm,
                    gear_ratio: r.gear,
                    viscous: r.viscous,
                    coulomb_positive: r.coulomb.0,
                    coulomb_negative: r.coulomb.1,
                })
        })
        .collect();
    let mut arm = ArmModel::new("PUMA 560", links).expect("the PUMA 560 table is a valid model");
    for (name, q) in [
        ("qz", [0.0; 6]),
        ("qr", [0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0]),
        ("qs", [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0]),
        ("qn", [0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0]),
    ] {
        arm.add_configuration(name, &q).expect("six finite values");
    }
    arm
}
