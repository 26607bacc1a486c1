import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ricon


@pytest.fixture
def puma() -> ricon.ArmModel:
    return ricon.models.puma560()


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


class Fresh:
    """A new virtual environment with ricon installed from the wheelhouse `make test` prepares
    (RICON_WHEELHOUSE: the built wheel, numpy, matplotlib, tqdm and theirs; no PyPI), as a user
    installs it. ``bare_demo`` is ``ricon demo`` run before the report extra was installed."""

    def __init__(self, root: pathlib.Path, wheelhouse: str):
        subprocess.run([sys.executable, "-m", "venv", str(root)], check=True)
        self.bin, self.wheelhouse = root / "bin", wheelhouse
        # This environment only: its bin first, no PYTHONPATH or outer virtual environment.
        outer = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        self.env = outer | {"PATH": f"{self.bin}:/usr/bin:/bin", "MPLBACKEND": "Agg"}
        self.pip("ricon")
        self.bare_demo = self.run("ricon", "demo")
        self.pip("ricon[report]")

    def pip(self, requirement: str) -> None:
        links = ["--no-index", "--find-links", self.wheelhouse]
        self.run("pip", "install", "--quiet", *links, requirement, check=True)

    def run(self, command: str, *args: str, cwd: pathlib.Path | None = None, check: bool = False):
        """``command`` of the environment's bin folder, run from ``cwd`` (default: its root)."""
        return subprocess.run(
            [str(self.bin / command), *args],
            cwd=cwd or self.bin.parent,
            capture_output=True,
            text=True,
            check=check,
            env=self.env,
        )


@pytest.fixture(scope="session")
def fresh(tmp_path_factory) -> Fresh | None:
    """The fresh environment under `make test`, None elsewhere (an editable install)."""
    wheelhouse = os.environ.get("RICON_WHEELHOUSE")
    if not wheelhouse:
        return None
    return Fresh(tmp_path_factory.mktemp("fresh") / "venv", wheelhouse)


@pytest.fixture(scope="session")
def demo_report(fresh, tmp_path_factory) -> tuple[str, pathlib.Path]:
    """``ricon demo``'s standard output and report folder, run once for the whole suite: in the
    fresh environment under `make test`, else with this interpreter."""
    out = tmp_path_factory.mktemp("demo") / "report"
    if fresh is not None:
        run = fresh.run("ricon", "demo", "--out", str(out), "--no-progress", check=True)
    else:
        command = [sys.executable, "-m", "ricon.cli", "demo", "--out", str(out), "--no-progress"]
        run = subprocess.run(command, capture_output=True, text=True, check=True)
    return run.stdout, out
