"""The ``ricon`` command line: ``ricon demo [--out DIR]`` writes the report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def demo(out: Path, progress: bool) -> int:
    from ricon.report import build

    index, chapters = build(out, progress=progress)
    print(f"ricon demo: report written to {index}")
    for chapter in chapters:
        print(f"  {chapter.title}")
        for line in chapter.summary:
            print(f"    - {line}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="ricon", description="ricon robot modelling and control")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="write the report on the built-in robots")
    d.add_argument("--out", type=Path, default=Path("ricon-report"), help="report folder")
    d.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args(argv)
    if args.command == "demo":
        return demo(args.out, not args.no_progress)
    return 2


if __name__ == "__main__":
    sys.exit(main())
