"""The ``reactive-gest`` command line: one program, a subcommand per job."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

#: The subcommands, in the order `--help` lists them (the language, performing, looking,
#: the model); each is the module `<name>_cmd` of this package, with `register` and
#: `run`. Only the one named on the command line is imported: `check` need not load
#: the avatar, ZeroMQ and the service to read a file.
COMMANDS = (
    "check", "fmt", "parse", "import", "score", "compile", "estimate", "simulate", "render",
    "batch", "plot", "export", "serve", "send", "play", "view", "broker", "run", "keys",
    "avatar", "space", "laws", "verify",
)  # fmt: skip


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand, or of `only` (the others then not imported)."""
    parser = argparse.ArgumentParser(
        prog="reactive-gest",
        description="Specify communicative gestures in QSL and animate them.",
    )
    parser.add_argument("--version", action=_Version, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        if only is None or name == only:
            importlib.import_module(f".{name}_cmd", __name__).register(sub)
    return parser


class _Version(argparse.Action):
    """`--version`, the version looked up only when asked for."""

    def __init__(self, option_strings: Sequence[str], dest: str, help: str | None = None):
        super().__init__(option_strings, dest, nargs=0, help=help)

    def __call__(self, parser: argparse.ArgumentParser, *_: object) -> None:
        print(f"{parser.prog} {_version()}")
        parser.exit()


def _version() -> str:
    from importlib import metadata  # here: a tenth of `check`'s start-up, for --version

    try:
        return metadata.version("reactive-gest")
    except metadata.PackageNotFoundError:  # run from a source tree, not installed
        return "unknown"


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; exit 0 on success, 1 on errors in the input, 2 on bad usage."""
    given = list(sys.argv[1:] if argv is None else argv)
    only = given[0] if given and given[0] in COMMANDS else None
    args = build_parser(only).parse_args(given)
    try:
        return int(args.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1


if __name__ == "__main__":
    sys.exit(main())
