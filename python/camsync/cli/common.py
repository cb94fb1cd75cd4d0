"""What the commands share: exit codes, options for track files, caches and logging, a camera's
tracks from a file or a video, the JSON and summary of a result, the command as run."""

from __future__ import annotations

import functools
import json
import os
import shlex
from pathlib import Path

import click

from ..fields import choices_of, default_of, doc_of, from_paths, leaf_fields
from ..formats.track_files import read_tracks
from ..outputs import atomic_write_text, check_folder_outputs, check_outputs
from ..progress import progress_bar

EXIT_ERROR, EXIT_USAGE, EXIT_UNRELIABLE = 1, 2, 3


def write_json(path, data: dict) -> None:
    """To the file, or to standard output for "-"."""
    if path == "-":
        click.echo(json.dumps(data, indent=2))
        return
    atomic_write_text(path, json.dumps(data, indent=2) + "\n")


def check_run_outputs(inputs: dict, files: dict, report_dir=None, colmap_dir=None) -> None:
    """Before any work: no output file, nor a file a report or export folder gets, is an input."""
    from ..formats.export import COLMAP_FILES
    from ..report.pair import REPORT_FILES

    check_outputs(inputs, files)
    check_folder_outputs(inputs, report_dir, REPORT_FILES)
    check_folder_outputs(inputs, colmap_dir, COLMAP_FILES)


def _parse_columns(ctx, param, value):
    """--columns frame=f,x=u,y=v as {"frame": "f", "x": "u", "y": "v"}."""
    if not value:
        return None
    pairs = [item.split("=", 1) for item in value.split(",") if item.strip()]
    if any(len(p) != 2 or not p[0].strip() or not p[1].strip() for p in pairs):
        raise click.BadParameter(f"expected NAME=COLUMN[,NAME=COLUMN...], got {value!r}")
    return {name.strip(): column.strip() for name, column in pairs}


def track_file_options(command):
    command = click.option("--box-point", type=click.Choice(["centre", "bottom"]), default="centre",
                           show_default=True, help="The point of a bounding box (MOTChallenge columns).")(command)
    return click.option("--columns", callback=_parse_columns, metavar="NAME=COLUMN,...",
                        help="A CSV header's names for frame, time, x, y, track, bb_left, ... "
                             "(e.g. frame=f,track=object_id).")(command)


def motion_option(command):
    """--motion: whether a video's camera moves (pans, zooms, is held in the hand)."""
    from ..video.tracking import MOTIONS

    return click.option("--motion", type=click.Choice(MOTIONS), default="auto", show_default=True,
                        help="moving: the camera pans, tilts, zooms or is hand-held, and objects are tracked in its "
                             "reference view (the first frame's picture extended as a plane); auto: decided from the "
                             "background's motion over the first seconds.")(command)


def _set_verbose(ctx, param, value):
    if value:
        ctx.find_root().obj["verbose"] = True


def verbose_option(command):
    """-v/--verbose after the subcommand too: debug logs and tracebacks."""
    return click.option("--verbose", "-v", is_flag=True, expose_value=False, callback=_set_verbose,
                        help="Debug logs and tracebacks on errors.")(command)


def start_logging(quiet: bool, stages: bool = True) -> None:
    """Every phase on standard error with its time (nothing with --quiet, more with -v; the stages
    of each synchronization only with -v where stages is False)."""
    from ..phases import configure

    obj = click.get_current_context().find_root().obj or {}
    configure(quiet, bool(obj.get("verbose")), stages)


def _writable_folder(ctx, param, value):
    """A folder that exists (made) and can be written, checked before any work is spent."""
    if value is None:
        return value
    try:
        Path(value).mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise click.BadParameter(f"{value}: cannot be made ({error.strerror})") from None
    if not os.access(value, os.W_OK | os.X_OK):
        raise click.BadParameter(f"{value}: not writable")
    return value


def cache_options(command):
    command = click.option("--no-cache", is_flag=True, help="Neither read nor write the track cache of videos.")(command)
    return click.option("--cache", "cache_dir", type=click.Path(file_okay=False), callback=_writable_folder,
                        help="Track cache folder (default: $CAMSYNC_CACHE, else ~/.cache/camsync).")(command)


def cache_argument(cache_dir, no_cache: bool):
    """camsync.video.track's cache from --cache DIR and --no-cache."""
    return False if no_cache else str(cache_dir) if cache_dir is not None else True


def track_video(path, quiet: bool, cache_dir, no_cache: bool, **settings):
    """A video's TrackingRun, with a progress bar over its frames."""
    from ..video import run_tracking

    progress, close = progress_bar(not quiet, f"tracking {path}")
    try:
        return run_tracking(path, cache=cache_argument(cache_dir, no_cache), progress=progress, **settings)
    finally:
        close()


def track_videos(jobs, quiet: bool, cache_dir, no_cache: bool, scheduler=None, workers=None, **chunking) -> list:
    """The TrackingRun of each camsync.video.jobs.TrackJob, every video (every chunk of a long one:
    chunking, camsync.video.jobs.track_all's chunk) a task on the workers (a local process pool, or
    the Dask scheduler), through the cache; a progress bar over the jobs."""
    from dataclasses import replace

    from ..video.jobs import track_all

    jobs = [replace(job, cache=cache_argument(cache_dir, no_cache)) for job in jobs]
    progress, close = progress_bar(not quiet, "videos")
    try:
        return track_all(jobs, scheduler=scheduler, workers=workers, progress=progress, **chunking)
    finally:
        close()


def fitted_camera(camera, path):
    """The calibration for a video's picture size (camsync.Camera.at_resolution), as given for a
    track file or without a calibration."""
    from ..video import is_video, probe

    if camera is None or not is_video(path):
        return camera
    info = probe(path)
    return camera.at_resolution(info.width, info.height, f"the video {path}")


def camera_input(path, file_format: str, quiet: bool, cache_dir, no_cache: bool, columns=None,
                 box_point: str = "centre", motion: str = "auto"):
    """A camera's tracks from a track file, or from a video (tracked, through the cache), with the
    video's TrackingRun (its probe, every frame's time and its camera's motion; None for a track
    file)."""
    from ..video import is_video

    if not is_video(path):
        return read_tracks(path, file_format, columns=columns, box_point=box_point), None
    run = track_video(path, quiet, cache_dir, no_cache, motion=motion)
    return run.require_tracks(), run


def camera_inputs(paths, file_format: str, quiet: bool, cache_dir, no_cache: bool, columns=None,
                  box_point: str = "centre", motion: str = "auto") -> list:
    """Each camera's (tracks, TrackingRun or None), as camera_input gives them; two or more videos
    are tracked at once, each in a process of its own (the machine's cores)."""
    from ..video import is_video
    from ..video.jobs import TrackJob

    videos = [path for path in paths if is_video(path)]
    if len(videos) < 2:
        return [camera_input(path, file_format, quiet, cache_dir, no_cache, columns, box_point, motion)
                for path in paths]
    jobs = [TrackJob(str(path), motion=motion) for path in videos]
    runs = dict(zip(videos, track_videos(jobs, quiet, cache_dir, no_cache, workers=len(jobs))))
    return [(runs[path].require_tracks(), runs[path]) if path in runs
            else (read_tracks(path, file_format, columns=columns, box_point=box_point), None) for path in paths]


def camera_tracks(path, file_format: str, quiet: bool, cache_dir, no_cache: bool, columns=None,
                  box_point: str = "centre"):
    """A camera's tracks from a track file, or from a video (tracked, through the cache)."""
    return camera_input(path, file_format, quiet, cache_dir, no_cache, columns, box_point)[0]


def invocation(ctx) -> str:
    """The command as run: its arguments and every option that differs from its default."""
    parts = ["camsync", *ctx.command_path.split()[1:]]
    for param in ctx.command.params:
        value = ctx.params.get(param.name)
        if isinstance(param, click.Argument):
            parts.append(str(value))
        elif value not in (None, False, param.default):
            option = max(param.opts, key=len)
            if param.is_flag:
                parts.append(option)
            elif isinstance(value, dict):
                parts += [option, ",".join(f"{k}={v}" for k, v in value.items())]
            else:
                parts += [option, *map(str, value if isinstance(value, (tuple, list)) else [value])]
    return shlex.join(parts)


def print_and_write(result, quiet: bool, json_path, stdout_taken: bool = False) -> None:
    """The result's summary (on stderr when the JSON or commands go to standard output) and its JSON."""
    if not quiet:
        click.echo(result.summary(), err=json_path == "-" or stdout_taken)
    if json_path:
        write_json(json_path, result.to_dict())


def options_flags(cls, flags: dict[str, dict], name: str = "options"):
    """Click options for fields of an options class, their defaults, choices and help read from
    the fields (flags: path -> click keywords that differ, such as a CLI's own default); the
    command receives their values as one object of cls, its keyword `name`."""
    def decorate(command):
        @functools.wraps(command)
        def run(*args, **kwargs):
            values = {path: kwargs.pop(_param_name(path, name)) for path in flags}
            return command(*args, **{name: from_paths(cls, values)}, **kwargs)

        known = leaf_fields(cls)
        for path, extra in reversed(flags.items()):
            run = _flag(path, known[path], extra, name)(run)
        return run
    return decorate


def _param_name(path: str, name: str) -> str:
    return f"{name}_" + path.replace(".", "_")


def _flag(path: str, f, extra: dict, name: str):
    """The click option of one field: its default, choices and help (a boolean as --name/--no-name;
    an option left open as a number unless extra says otherwise; extra's aliases: more names)."""
    flag = "--" + path.rsplit(".", 1)[-1].replace("_", "-")
    default, choices = default_of(f), choices_of(f)
    keywords = dict(default=default, help=doc_of(f), show_default=default is not None)
    if isinstance(default, bool):
        flag = f"{flag}/--no-{flag[2:]}"
    elif choices is not None:
        keywords["type"] = click.Choice(choices)
    elif default is None:
        keywords["type"] = float
    extra = dict(extra)
    return click.option(flag, *extra.pop("aliases", ()), _param_name(path, name), **{**keywords, **extra})
