"""The ``reactive-gest`` command line: one program, a subcommand per job."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import (
    avatar_cmd,
    broker_cmd,
    check_cmd,
    compile_cmd,
    estimate_cmd,
    export_cmd,
    fmt_cmd,
    keys_cmd,
    laws_cmd,
    parse_cmd,
    play_cmd,
    plot_cmd,
    render_cmd,
    run_cmd,
    score_cmd,
    send_cmd,
    serve_cmd,
    simulate_cmd,
    space_cmd,
)

#: In the order `--help` lists them: the language, performing, looking, the model.
_COMMANDS = (
    check_cmd,
    fmt_cmd,
    parse_cmd,
    score_cmd,
    compile_cmd,
    estimate_cmd,
    simulate_cmd,
    render_cmd,
    plot_cmd,
    export_cmd,
    serve_cmd,
    send_cmd,
    play_cmd,
    broker_cmd,
    run_cmd,
    keys_cmd,
    avatar_cmd,
    space_cmd,
    laws_cmd,
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="reactive-gest",
        description="Specify communicative gestures in QSL and animate them.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in _COMMANDS:
        command.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; exit 0 on success, 1 on errors in the input, 2 on bad usage."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1


if __name__ == "__main__":
    sys.exit(main())
