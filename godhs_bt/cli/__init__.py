"""The ``godhs-bt`` command line: run, render, nodes, bench, report, sweep, ask, eval-reasoner,
scene, map, plan.

One module per command (:mod:`godhs_bt.cli.run`, :mod:`godhs_bt.cli.render`, ...), each
declaring its subparser and its handler; :mod:`godhs_bt.cli.parser` puts them together and
:func:`main` runs the one asked for. Here is only what every command shares: the errors a user
sees as a message without a traceback, and the exit codes (:mod:`godhs_bt.cli.exits`): 0 the
search found the target (or a non-search tree succeeded), 1 it ended without success, 2 a
usage, spec or config error or a language model that cannot be reached, 3 an internal error
(the traceback with ``--debug``), 130 interrupted.

Heavy modules are imported inside the commands that need them, so that
``godhs-bt --help`` starts fast.
"""

from __future__ import annotations

import logging
import os
import sys
import traceback
from collections.abc import Sequence

from godhs_bt.cli.exits import EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_NOT_FOUND, EXIT_USAGE
from godhs_bt.cli.parser import build_parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``godhs-bt``; returns the exit code."""
    from godhs_bt.deps import one_blas_thread

    one_blas_thread()
    args = build_parser().parse_args(argv)
    from godhs_bt.errors import GodhsError

    _show_log_messages()

    try:
        return int(args.handler(args))
    except GodhsError as exc:
        print(f"godhs-bt: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("godhs-bt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (e.g. `| head`): stop quietly, as Unix tools do.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_NOT_FOUND
    except Exception as exc:
        print(f"godhs-bt: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        if args.debug:
            traceback.print_exc()
        else:
            print("godhs-bt: run again with --debug for the traceback", file=sys.stderr)
        return EXIT_INTERNAL


class _AfterStdout(logging.StreamHandler):
    """Writes log messages to stderr after what stdout holds, so they print in the order they happened."""

    def emit(self, record: logging.LogRecord) -> None:
        sys.stdout.flush()
        super().emit(record)


def _show_log_messages() -> None:
    """Warnings of godhs-bt's modules (a fallback answer, a skipped entry point) on stderr, in order."""
    logger = logging.getLogger("godhs_bt")
    if not any(isinstance(h, _AfterStdout) for h in logger.handlers):
        handler = _AfterStdout(sys.stderr)
        handler.setLevel(logging.WARNING)
        handler.setFormatter(logging.Formatter("godhs-bt: %(levelname)s: %(message)s"))
        logger.addHandler(handler)
