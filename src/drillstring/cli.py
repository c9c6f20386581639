"""Command-line interface: ``drillstring COMMAND CASE``.

Only this layer prints. Library errors (:class:`~drillstring.errors.DrillstringError`) are
turned into one red line on stderr and exit code 2, never a traceback.

Sub-commands live in :mod:`drillstring.commands`, one module each, with a
``register(app: typer.Typer)`` function. A module is imported only when its command runs (its
imports — numba, matplotlib, xarray, the models — cost seconds); ``drillstring --help`` lists
the commands from :data:`COMMAND_HELP` without importing them.
"""
from __future__ import annotations

import importlib
import importlib.util
import logging
import sys

import typer
from rich.console import Console
from rich.markup import escape
from typer.core import TyperGroup

from .errors import DrillstringError

err_console = Console(stderr=True)

# Each command module registers its commands on `app` (module name = command name). Missing
# optional modules are skipped so a partial install still gives the commands that exist.
COMMAND_MODULES = ("check", "well", "tnd", "static", "modal", "run", "plot", "report", "steer", "sweep", "map", "riser",
                   "export", "stability", "compare", "calibrate")

# The first paragraph of each command's docstring, shown by `drillstring --help` without importing
# the module (tests/cli/test_startup.py checks each line against the command's own help). A module
# listed in COMMAND_MODULES but not here is imported when the help is listed, so a new command
# shows up at once; give it a line here to keep `--help` fast.
COMMAND_HELP = {
    "check": "Validate CASE; print the well, hole, string and mesh in brief.",
    "well": "Print the survey table of CASE; write it as CSV with the well figures.",
    "tnd": "Soft-string torque and drag of CASE for the standard load cases.",
    "static": "Stiff-string (FE) static equilibrium of CASE: deflection, contact, axial force, torque, stress.",
    "modal": "Modes, Campbell diagram and critical speeds of CASE.",
    "run": "Transient simulation of CASE; results written while the run goes.",
    "plot": "Figures of RESULT: orbits, whirl, spin, forces at monitors, profiles along MD, hook load\n"
            "(a transient run); or the figures of a static.nc / modal.nc result.",
    "report": "Validate CASE and run well, tnd, static and modal into one output folder (and an HTML report).",
    "steer": "Bit side force over one revolution of the bend and the resultant steering force (seed 004 eqs. 10–14).",
    "sweep": "Run ANALYSIS on every case of a grid of CASE's fields, in parallel; one summary Dataset.",
    "map": "Heatmaps of each metric over the two swept fields, and the combined safe window.",
    "riser": "Static, modal and time response of the riser of CASE in its sea.",
    "export": "Write the results of RESULT (from its store if the run left one) as one netCDF file.",
    "stability": "Collision statistics, damaging force and instability coefficient along the string (seed 002).",
    "compare": "Pearson correlation, RMS and spectra of measured against simulated accelerations.",
    "calibrate": "Fit friction factors per hole section to the measured hook loads and torques of LOG.",
}

_registered: dict[str, list[str]] = {}   # module name -> the command names its register() added


def load_command_module(name: str) -> bool:
    """Import ``commands.<name>`` and register its commands on :data:`app` (once).

    Returns False when the module is not installed (a partial install); a missing dependency
    of an installed module is raised, not hidden.
    """
    if name in _registered:
        return True
    try:
        mod = importlib.import_module(f".commands.{name}", __package__)
    except ModuleNotFoundError as exc:  # only our own missing module, not a missing dependency
        if exc.name != f"{__package__}.commands.{name}":
            raise
        return False
    before = len(app.registered_commands)
    mod.register(app)
    _registered[name] = [_command_name(info) for info in app.registered_commands[before:]]
    return True


def load_all_commands() -> None:
    """Import and register every command module (what the CLI did at import before)."""
    for name in COMMAND_MODULES:
        load_command_module(name)


def _command_name(info) -> str:
    return info.name or typer.main.get_command_name(info.callback.__name__)


class _Pending(typer.core.TyperCommand):
    """Stands for a command whose module is not imported yet: name and help only."""


class LazyGroup(TyperGroup):
    """The root group: commands are placeholders until dispatched, then imported and built.

    Listing (``--help``, the "did you mean" of a typo) uses the placeholders; any other lookup
    imports the module and replaces the placeholder by the real command, so the command's own
    help, options and errors are exactly those of an eager registration.
    """

    def __init__(self, *args, commands=None, **kwargs):
        super().__init__(*args, commands=commands, **kwargs)
        self._listing = False
        built = dict(self.commands)          # commands registered before this group was made
        ordered = {}
        for module in COMMAND_MODULES:
            if module not in _registered and module not in COMMAND_HELP:
                self._build(module, built)   # no help line: import it now to list it
            if module in _registered:
                for name in _registered[module]:
                    if name in built:
                        ordered[name] = built.pop(name)
            elif importlib.util.find_spec(f"{__package__}.commands.{module}") is not None:
                ordered[module] = _Pending(name=module, help=COMMAND_HELP[module], callback=None)
        ordered.update(built)
        self.commands = ordered

    def _build(self, module: str, into: dict) -> None:
        if not load_command_module(module):
            return
        for info in app.registered_commands:
            name = _command_name(info)
            if name not in into or isinstance(into[name], _Pending):
                into[name] = typer.main.get_command_from_info(
                    info, pretty_exceptions_short=app.pretty_exceptions_short,
                    rich_markup_mode=app.rich_markup_mode)

    def get_command(self, ctx, cmd_name: str):
        cmd = self.commands.get(cmd_name)
        if isinstance(cmd, _Pending) and not self._listing:
            self._build(cmd_name, self.commands)
            cmd = self.commands.get(cmd_name)
        return cmd

    def format_help(self, ctx, formatter) -> None:
        self._listing = True                 # the command list needs names and help only
        try:
            return super().format_help(ctx, formatter)
        finally:
            self._listing = False


app = typer.Typer(cls=LazyGroup, add_completion=False, no_args_is_help=True,
                  help="Drill-string mechanics: trajectory, torque and drag, FE statics, modes, dynamics.")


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
