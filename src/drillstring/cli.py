"""Command-line interface: ``drillstring COMMAND CASE``.

Only this layer prints. Library errors (:class:`~drillstring.errors.DrillstringError`) are
turned into one red line on stderr and exit code 2, never a traceback.

Sub-commands live in :mod:`drillstring.commands`, one module each, with a
``register(app: typer.Typer)`` function; they are added here.
"""
from __future__ import annotations

import importlib
import logging
import sys

import typer
from rich.console import Console
from rich.markup import escape

from .errors import DrillstringError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Drill-string mechanics: trajectory, torque and drag, FE statics, modes, dynamics.")
err_console = Console(stderr=True)

# Each command module registers its commands on `app`. Missing optional modules are skipped
# so a partial install still gives the commands that exist.
COMMAND_MODULES = ("check", "well", "tnd", "static", "modal", "run", "plot", "report", "steer", "sweep", "map", "riser",
                   "export", "stability", "compare", "calibrate")

for _name in COMMAND_MODULES:
    try:
        _mod = importlib.import_module(f".commands.{_name}", __package__)
    except ModuleNotFoundError as exc:  # only our own missing module, not a missing dependency
        if exc.name != f"{__package__}.commands.{_name}":
            raise
        continue
    _mod.register(app)


def _print_version(value: bool) -> None:
    if value:
        from . import __version__
        typer.echo(f"drillstring {__version__}")
        raise typer.Exit()


@app.callback()
def _root(verbose: bool = typer.Option(False, "--verbose", "-v", help="Log progress to stderr."),
          version: bool = typer.Option(False, "--version", callback=_print_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    logging.basicConfig(level=logging.INFO if verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")


def main() -> None:
    """Entry point of the ``drillstring`` console script.

    Usage errors are handled by typer (standalone mode, exit 2); the package's own typed errors
    arrive here and become one line on stderr with exit code 2.
    """
    try:
        app()
    except DrillstringError as exc:   # a run stopped by a signal exits 128 + signal, as a shell expects
        _error_line(str(exc), getattr(exc, "exit_code", 2))
    except OSError as exc:   # an output folder that is a file, a folder that cannot be written …
        where = f": {exc.filename}" if exc.filename else ""
        _error_line(f"cannot write or read{where} ({exc.strerror or exc})")


def _error_line(message: str, code: int = 2) -> None:
    """One line on stderr, exit code 2. The message is user text (file names, case names,
    units): escaped so rich prints ``[length]`` or ``[/x]`` as written instead of reading them
    as markup (which drops the first and raises on the second); control characters shown."""
    text = " ".join(message.replace("\x1b", "\\x1b").split())
    err_console.print(f"[bold red]error:[/] {escape(text)}", highlight=False, soft_wrap=True)
    sys.exit(code)


if __name__ == "__main__":
    main()
