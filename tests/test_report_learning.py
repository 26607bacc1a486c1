"""The learning chapter's reported error histories, checked against ILC theory."""

import numpy as np
import pytest

from ricon.report import learning as chapter


@pytest.fixture(scope="module")
def gains() -> chapter.Gains:
    return chapter.experiment_gains(scale_trials=6)


def test_ilc_histories_fall_as_the_laws_promise():
    r = chapter.experiment_ilc(trials=12)
    assert all(len(w) == 12 for w in r.worst.values())
    pid = r.worst["PID-type beside PD (Φ = Kp, Γ = Kd, Ψ = M̂/2)"]
    # Ψ = M̂/2 with an exact model contracts by ρ = |1 − 1/2| per trial, or faster.
    assert np.all(pid[1:] / pid[:-1] <= 0.5 * 1.02)
    lifted = r.worst["lifted norm-optimal on the linearised arm (20 ms)"]
    assert np.all(np.diff(lifted) < 0)  # norm-optimal: monotonic


def test_scalar_lifted_laws_have_the_spectral_radius_of_the_theory(gains):
    # y(t+1) = 0.9·y + u has first Markov parameter 1, so ρ(I − ΓG) = |1 − Γ|.
    half, large = gains.scalar["P-type Γ = 0.5"], gains.scalar["P-type Γ = 2.5"]
    assert half.spectral_radius == pytest.approx(0.5, abs=1e-12)
    assert large.spectral_radius == pytest.approx(1.5, abs=1e-12)
    assert half.norm > 1 > half.spectral_radius  # hence the transient growth
    assert half.error_norm.max() > 100 * half.error_norm[0] > 1e6 * half.error_norm[-1]
    assert large.error_norm[-1] > 1e10 * large.error_norm[0]
    optimal = gains.scalar["norm-optimal q = 1, r = 0.1"]
    assert optimal.spectral_radius == pytest.approx(optimal.norm)
    assert optimal.norm < 1
    falling = optimal.error_norm[optimal.error_norm > 1e-14]
    assert np.all(np.diff(falling) < 0)
    # ‖e‖₂ of the first trial is that of the sine reference itself.
    n = chapter.SCALAR_SAMPLES
    sine = np.sin(2 * np.pi * np.arange(1, n + 1) / n)
    assert half.error_norm[0] == pytest.approx(np.linalg.norm(sine), rel=1e-12)


def test_inertia_scale_sets_the_contraction(gains):
    for scale, rho in gains.contraction.items():
        assert rho == pytest.approx(abs(1 - scale), abs=1e-9)
    first = {scale: worst[0] for scale, worst in gains.worst.items()}
    assert len(set(first.values())) == 1  # the same first trial: PD alone
    # After the first trial, the smaller ρ the smaller the error.
    order = sorted(gains.contraction, key=gains.contraction.__getitem__)
    assert [gains.worst[s][3] for s in order] == sorted(gains.worst[s][3] for s in order)


def test_cmac_learns_and_ilc_starts_from_pd():
    r = chapter.experiment_cmac(trials=4)
    assert r.ilc[0] == r.pd  # no feed-forward learned yet: PD alone
    assert np.all(np.diff(r.cmac) < 0) and r.cmac[0] < r.pd
    assert r.ilc[-1] < r.cmac[-1]  # ILC learns one task faster
