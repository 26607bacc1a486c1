"""The command line's own errors: one line on stderr and an exit status, before any work."""

import pytest

import ricon
from ricon import cli, report


def test_version(capsys):
    with pytest.raises(SystemExit) as done:
        cli.main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out == f"ricon {ricon.__version__}\n"


def test_a_missing_report_extra_is_one_line(capsys, monkeypatch):
    monkeypatch.setattr(report, "EXTRA", ("ricon_no_such_module",))
    assert cli.main(["demo"]) == 1
    err = capsys.readouterr().err
    assert err == "ricon demo needs the report extra: pip install 'ricon[report]'\n"


def test_a_report_folder_that_cannot_be_written_is_refused(capsys, tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("a file, not a folder")
    for out in ("/proc/forbidden", str(taken), str(taken / "below")):
        assert cli.main(["demo", "--out", out]) == 2
        err = capsys.readouterr().err
        assert (
            err.startswith(f"ricon demo: cannot write the report to {out}: ")
            and err.count("\n") == 1
        )
