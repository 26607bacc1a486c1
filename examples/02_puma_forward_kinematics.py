"""PUMA 560 forward kinematics
===========================

PUMA 560 forward kinematics, Jacobians and manipulability, single and batch."""

import time

import numpy as np

import ricon

puma = ricon.models.puma560()
print(puma)

for name, q in puma.configurations.items():
    p = puma.forward_kinematics(q)[:3, 3]
    w = puma.manipulability(q)
    print(f"{name}: tool at {np.round(p, 4)} m, manipulability {w:.4f}")

# Jacobian in the world and tool frames; both Paul's and the geometric method.
J = puma.jacobian(puma.qn)
print("J(qn) =\n", np.round(J, 4))
assert np.allclose(J, puma.jacobian(puma.qn, method="paul"))

# One call for 100,000 configurations, spread over all cores.
q = np.random.default_rng(0).uniform(-np.pi, np.pi, (100_000, 6))
start = time.perf_counter()
T = puma.forward_kinematics(q)
seconds = time.perf_counter() - start
print(f"FK of {len(q):,} configurations in {seconds * 1e3:.1f} ms")
