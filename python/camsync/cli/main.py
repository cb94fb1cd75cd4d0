"""The camsync command group: every command, and unexpected failures as one line and an exit code."""

from __future__ import annotations

import sys

import click

from .. import __version__
from ..outputs import OutputClash
from ..validate import MissingFile
from .common import EXIT_ERROR, EXIT_USAGE
from .demo import demo
from .experiments import experiments
from .network import network
from .pair import sync, sync3d
from .tracks import convert, track


class _Group(click.Group):
    """Unexpected failures are one line on stderr and exit code 1; --verbose shows the traceback."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.exceptions.Abort, click.ClickException, SystemExit):
            raise
        except Exception as error:  # noqa: BLE001 - the last line of defence of a command-line tool
            if ctx.obj and ctx.obj.get("verbose"):
                raise
            # Bad input (ValueError, TrackFileError) already names the file and line; a missing
            # input file is a usage mistake.
            message = str(error) if isinstance(error, ValueError) else (
                f"{type(error).__name__}: {error} (rerun with --verbose for details)")
            click.echo(f"camsync: error: {message}", err=True)
            sys.exit(EXIT_USAGE if isinstance(error, (MissingFile, OutputClash)) else EXIT_ERROR)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="camsync")
@click.option("--verbose", "-v", is_flag=True, help="Tracebacks on errors.")
@click.pass_context
def main(ctx, verbose):
    """camsync: time shift, time scale and two-view geometry of unsynchronized cameras.

    Camera 1's frame i corresponds to camera 2's frame j = rho * i + beta (beta in frames of
    camera 2; offset in seconds = beta / fps2). Exit codes: 0 ok, 1 error (bad input, named with
    its file and line), 2 usage (bad options, a missing input file), 3 ran but the result is
    unreliable.

    \b
    Examples:
      camsync demo
      camsync sync cam0.txt cam1.txt --fps1 59.94 --fps2 30 --report out/sync
      camsync sync phone.mp4 gopro.mp4 --report out/sync
      camsync track phone.mp4 -o phone.csv --report out/phone
      camsync sync3d cam5.txt rtk.txt --calib sonyG.json
      camsync network cameras.yaml --json timeline.json
      camsync convert cam0.txt cam0.csv
    """
    ctx.obj = {"verbose": verbose}


for _command in (convert, track, sync, sync3d, network, demo, experiments):
    main.add_command(_command)
