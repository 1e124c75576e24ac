"""The exit codes of ``godhs-bt``, one set for every command.

0 the search found the target (or a non-search tree succeeded), 1 it ended without success,
2 a usage, spec or config error or a language model that cannot be reached (a message, no
traceback), 3 an internal error (the traceback with ``--debug``), 130 interrupted.
"""

from __future__ import annotations

EXIT_FOUND, EXIT_NOT_FOUND, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
# 128 + SIGINT, as a shell reports a program that Ctrl-C ended.
EXIT_INTERRUPTED = 130
