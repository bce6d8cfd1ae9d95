"""Command line of vsplot: `vsplot KIND FILE.h5 -o FILE.png [options]`."""

import argparse
import importlib
import sys

from .h5schema import InputError

# Plot kinds: name -> module under vsplotlib exposing HELP, add_arguments(parser) and run(args).
# To add a plot (e.g. `map`, `bands` for analysis outputs), write vsplotlib/<name>.py and list it here.
SUBCOMMANDS = {
    "spectrum": "spectrum",
    "trace": "trace",
    "modes": "modes",
    "map": "map",
    "bands": "bands",
}

EXIT_USER_ERROR = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_USER_ERROR)


def build_parser():
    parser = _Parser(prog="vsplot", description="Figures from vibrosweep HDF5 files "
                     "(docs/sweep-schema.md, docs/modal-schema.md).")
    sub = parser.add_subparsers(dest="kind", metavar="KIND", parser_class=_Parser)
    sub.required = True
    for name, module_name in SUBCOMMANDS.items():
        module = importlib.import_module(f".{module_name}", __package__)
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args._run(args)
    except InputError as exc:
        print(f"vsplot {args.kind}: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("vsplot: interrupted", file=sys.stderr)
        return 130
    return 0
