"""The camsync command line: camsync sync, network, demo, experiments."""

from __future__ import annotations

import json
import os
import shlex
import sys
import time
from pathlib import Path

import click
import numpy as np

from . import __version__
from .camera import Camera
from .config import read_config
from .io import READ_FORMATS, read_tracks, write_frame_table, write_tracks
from .network import synchronize_network
from .outputs import OutputClash, atomic_write_text, check_folder_outputs, check_outputs
from .progress import progress_bar
from .selection import MAX_ALL_PAIRS, SELECTIONS
from .sync import synchronize
from .validate import MissingFile
from .synthetic import make_scene

EXIT_ERROR, EXIT_USAGE, EXIT_UNRELIABLE = 1, 2, 3


def _write_json(path, data: dict) -> None:
    """To the file, or to standard output for "-"."""
    if path == "-":
        click.echo(json.dumps(data, indent=2))
        return
    atomic_write_text(path, json.dumps(data, indent=2) + "\n")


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


def _check_outputs(inputs: dict, files: dict, report_dir=None, colmap_dir=None) -> None:
    """Before any work: no output file, nor a file a report or export folder gets, is an input."""
    from .relative_pose import COLMAP_FILES
    from .report import REPORT_FILES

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


def _track_file_options(command):
    command = click.option("--box-point", type=click.Choice(["centre", "bottom"]), default="centre",
                           show_default=True, help="The point of a bounding box (MOTChallenge columns).")(command)
    return click.option("--columns", callback=_parse_columns, metavar="NAME=COLUMN,...",
                        help="A CSV header's names for frame, time, x, y, track, bb_left, ... "
                             "(e.g. frame=f,track=object_id).")(command)


@main.command()
@click.argument("source", type=click.Path(dir_okay=False))
@click.argument("target", type=click.Path(dir_okay=False))
@click.option("--from", "source_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Format of SOURCE.")
@click.option("--to", "target_format", type=click.Choice(["text", "csv", "twoview"]),
              help="Format of TARGET (default: csv for a .csv name, else text for one track, twoview for several).")
@_track_file_options
def convert(source, target, source_format, target_format, columns, box_point):
    """Convert a track file between the formats (text 'frame x y', CSV, TwoViewUnsynch).

    \b
    Examples:
      camsync convert cam0.txt cam0.csv
      camsync convert tracks.csv tracks.txt --to twoview
    """
    check_outputs({"source": source}, {"target": target})
    tracks = read_tracks(source, source_format, columns=columns, box_point=box_point)
    if target_format is None:
        target_format = "csv" if target.lower().endswith(".csv") else "text" if len(tracks) == 1 else "twoview"
    write_tracks(tracks, target, target_format)


def _set_verbose(ctx, param, value):
    if value:
        ctx.find_root().obj["verbose"] = True


def _verbose_option(command):
    """-v/--verbose after the subcommand too: debug logs and tracebacks."""
    return click.option("--verbose", "-v", is_flag=True, expose_value=False, callback=_set_verbose,
                        help="Debug logs and tracebacks on errors.")(command)


def _start_logging(quiet: bool) -> None:
    """Every phase on standard error with its time (nothing with --quiet, more with -v)."""
    from .phases import configure

    obj = click.get_current_context().find_root().obj or {}
    configure(quiet, bool(obj.get("verbose")))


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


def _cache_options(command):
    command = click.option("--no-cache", is_flag=True, help="Neither read nor write the track cache of videos.")(command)
    return click.option("--cache", "cache_dir", type=click.Path(file_okay=False), callback=_writable_folder,
                        help="Track cache folder (default: $CAMSYNC_CACHE, else ~/.cache/camsync).")(command)


def _track_video(path, quiet: bool, cache_dir, no_cache: bool, **settings):
    """A video's TrackingRun, with a progress bar over its frames."""
    from .video import run_tracking

    progress, close = progress_bar(not quiet, f"tracking {path}")
    try:
        return run_tracking(path, cache_folder=cache_dir, use_cache=not no_cache, progress=progress, **settings)
    finally:
        close()


def _camera_tracks(path, file_format: str, quiet: bool, cache_dir, no_cache: bool, columns=None,
                   box_point: str = "centre"):
    """A camera's tracks from a track file, or from a video (tracked, through the cache)."""
    from .video import is_video

    if not is_video(path):
        return read_tracks(path, file_format, columns=columns, box_point=box_point)
    return _track_video(path, quiet, cache_dir, no_cache).require_tracks()


@main.command()
@click.argument("video", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="Track file to write, CSV frame,time,x,y,track (default: VIDEO's name with .tracks.csv).")
@click.option("--mask", type=click.Path(dir_okay=False, exists=True),
              help="Image of the displayed picture, not black where nothing is to be detected.")
@click.option("--start", type=float, help="First time to process, seconds on the video's clock.")
@click.option("--end", type=float, help="Time to stop at, seconds on the video's clock.")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html: the tracks over a frame, detections per second, track lengths.")
@_cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@_verbose_option
def track(video, output, mask, start, end, report_dir, cache_dir, no_cache, quiet):
    """Track the moving objects of one video from a static camera.

    Every sample carries its frame index, its time in seconds (the container's timestamps, exact
    for variable frame rates) and x, y in the picture as displayed.

    \b
    Examples:
      camsync track phone.mp4 -o phone.csv --report out/phone
      camsync track cam.mov --mask overlay.png --start 10 --end 70
    """
    _start_logging(quiet)
    output = output or str(Path(video).with_suffix("")) + ".tracks.csv"
    _check_outputs({"video": video, "mask": mask}, {"--output": output}, report_dir)
    run = _track_video(video, quiet, cache_dir, no_cache, start=start, end=end, mask=mask)
    if report_dir:
        from .report import write_tracking_report

        path = write_tracking_report(report_dir, run)
        if not quiet:
            click.echo(f"report  {path}", err=True)
    tracks = run.require_tracks()
    write_tracks(tracks, output, "csv")
    if not quiet:
        info = run.info
        click.echo(f"{video}: {info.width}x{info.height}, {info.fps:.3f} fps nominal"
                   f"{' (variable frame rate)' if info.variable_frame_rate else ''}, {len(run.frame_times)} frames")
        click.echo(f"tracks  {len(tracks)}, {tracks.n_samples} samples -> {output}")


@main.command()
@click.argument("cam1", type=click.Path(dir_okay=False))
@click.argument("cam2", type=click.Path(dir_okay=False))
@click.option("--fps1", type=float, help="Frame rate of camera 1 (default: from --calib1).")
@click.option("--fps2", type=float, help="Frame rate of camera 2 (default: from --calib2).")
@click.option("--calib1", type=click.Path(dir_okay=False),
              help="Calibration of camera 1: camsync JSON (K-matrix, distCoeff, fps), OpenCV YAML/XML (of a stereo "
                   "file, K1/M1 and D1) or COLMAP cameras.txt; points are undistorted.")
@click.option("--calib2", type=click.Path(dir_okay=False),
              help="Calibration of camera 2 (as --calib1; of a stereo file, K2/M2 and D2).")
@click.option("--model", type=click.Choice(["F", "H"]), default="F", show_default=True,
              help="F for a general scene, H for points on a plane (or a distant scene).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the result as JSON here ('-': standard output, the summary then goes to standard error).")
@click.option("--method", type=click.Choice(["auto", "iterative"]), default="auto", show_default=True,
              help="auto: global search over every shift, rho refined; iterative: the paper's Algorithm 1 from --beta0.")
@click.option("--beta0", type=float, default=0.0, show_default=True, help="Start shift in frames of camera 2.")
@click.option("--rho", type=float,
              help="Nominal time scale fps2/fps1 (default: from the frame rates; none known: estimated).")
@click.option("--variant", type=click.Choice(["pmax0", "pmax6", "pmaxvar"]), help="The paper's variant of Algorithm 1.")
@click.option("--threshold", type=float, help="Inlier threshold in pixels.")
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed (same seed, same result).")
@click.option("--format", "file_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Track file format.")
@click.option("--match", type=click.Choice(["auto", "given"]),
              help="given: track k of both cameras sees the same point; auto: found from geometry and time "
                   "(default: auto for videos and for different numbers of tracks, else given).")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html with figures (trajectories, search, residuals).")
@click.option("--mapping", "mapping_path", type=click.Path(dir_okay=False),
              help="Write a CSV frame1,time1,frame2,time2: each frame of camera 1 and camera 2's frame and "
                   "time at the same instant.")
@click.option("--ffmpeg", "ffmpeg_dir", type=click.Path(file_okay=False),
              help="Two videos: print the ffmpeg commands that cut both to their common interval, into "
                   "DIR/<name>.synced.mp4, so the clips play in sync (to a frame).")
@click.option("--export-opencv", "opencv_path", type=click.Path(dir_okay=False),
              help="With both calibrations: write K1, D1, K2, D2, R, T, E, F as an OpenCV FileStorage (.yaml or .xml).")
@click.option("--export-colmap", "colmap_dir", type=click.Path(file_okay=False),
              help="With both calibrations: write the two views as a COLMAP text model (cameras.txt, images.txt, "
                   "points3D.txt); a folder that holds another model is refused without --force.")
@click.option("--force", is_flag=True, help="--export-colmap: replace the model files of a folder that holds one.")
@_track_file_options
@_cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@_verbose_option
def sync(cam1, cam2, fps1, fps2, calib1, calib2, model, json_path, method, beta0, rho, variant, threshold, seed,
         file_format, match, report_dir, mapping_path, ffmpeg_dir, opencv_path, colmap_dir, force, columns, box_point,
         cache_dir, no_cache, quiet):
    """Synchronize two cameras from their track files or videos.

    A video (.mp4, .mov, ...) is tracked first (camsync track; the tracks are cached), and which
    of its tracks sees which of the other camera's is found with the mapping (--match auto).
    When both cameras' tracks carry times (videos, or CSV files with a time column), the clocks
    are related in seconds, t2 = rate * t1 + offset, exactly also for variable frame rates.

    \b
    Examples:
      camsync sync cam0.txt cam1.txt --fps1 59.94 --fps2 30 --json sync.json
      camsync sync cam0.txt cam1.txt --calib1 gopro3.json --calib2 p20pro.json \\
          --export-colmap out/colmap --export-opencv out/stereo.yaml
      camsync sync a.csv b.csv                       # frame rates unknown: rho estimated
      camsync sync phone.mp4 gopro.mp4 --report out/sync
      camsync sync phone.mp4 gopro.mp4 --ffmpeg out/clips | sh   # both cut to their common interval
    """
    _start_logging(quiet)
    _check_outputs({"camera 1's file": cam1, "camera 2's file": cam2, "--calib1 file": calib1, "--calib2 file": calib2},
                   {"--json": json_path, "--mapping": mapping_path, "--export-opencv": opencv_path}, report_dir,
                   colmap_dir)
    if colmap_dir and not force:
        from .relative_pose import check_colmap_folder

        check_colmap_folder(colmap_dir)
    start = time.perf_counter()
    camera1 = Camera.from_file(calib1, camera=1) if calib1 else None
    camera2 = Camera.from_file(calib2, camera=2) if calib2 else None
    tracks1, tracks2 = (_camera_tracks(path, file_format, quiet, cache_dir, no_cache, columns, box_point)
                        for path in (cam1, cam2))
    progress, close = progress_bar(not quiet)
    try:
        result = synchronize(tracks1, tracks2, model=model, rho=rho, method=method, beta0=beta0, camera1=camera1,
                             camera2=camera2, variant=variant, threshold=threshold, seed=seed, fps1=fps1, fps2=fps2,
                             match=match, progress=progress)
    finally:
        close()
    _print_and_write(result, quiet, json_path, stdout_taken=bool(ffmpeg_dir))
    if mapping_path:
        write_frame_table(result.frame_table(), mapping_path)
    if ffmpeg_dir:
        for cut in _pair_cuts(cam1, cam2, result, ffmpeg_dir):
            click.echo(cut.shell())
    if opencv_path or colmap_dir:
        from .relative_pose import write_colmap, write_opencv

        if opencv_path:
            write_opencv(result, opencv_path)
        if colmap_dir:
            write_colmap(result, colmap_dir, force=force)
    if report_dir:
        from .report import write_sync_report

        from .report import provenance

        files = [("camera 1", cam1), ("camera 2", cam2), ("calibration 1", calib1), ("calibration 2", calib2)]
        path = write_sync_report(report_dir, result, provenance=provenance(
            files, _invocation(click.get_current_context()), time.perf_counter() - start))
        if not quiet:
            click.echo(f"report  {path}", err=True)
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


@main.command()
@click.argument("tracks", metavar="VIDEO_OR_TRACKS", type=click.Path(dir_okay=False))
@click.argument("log", metavar="LOG", type=click.Path(dir_okay=False))
@click.option("--calib", type=click.Path(dir_okay=False),
              help="Calibration of the camera (camsync JSON, OpenCV YAML/XML or COLMAP cameras.txt); without it "
                   "the focal length is estimated.")
@click.option("--fps", type=float, help="The camera's frame rate (default: from --calib, or the video's clock).")
@click.option("--rate", type=float, help="The log's time units per second (default: the common log rates are tried).")
@click.option("--rho", type=float, help="The log's time units per camera frame, if known.")
@click.option("--resolution", type=(int, int), metavar="W H",
              help="Image size without --calib: the principal point is its centre.")
@click.option("--threshold", type=float, help="Reprojection inlier threshold in pixels.")
@click.option("--max-gap", type=float, help="Longest gap of the log interpolated across, in its time units.")
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed (same seed, same result).")
@click.option("--format", "file_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Format of a track file.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the result as JSON (- for standard output).")
@_track_file_options
@_cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@_verbose_option
def sync3d(tracks, log, calib, fps, rate, rho, resolution, threshold, max_gap, seed, file_format, json_path,
           columns, box_point, cache_dir, no_cache, quiet):
    """Synchronize a camera with a 3D trajectory log (GPS, RTK, flight log) of the object it films.

    LOG holds rows 'sample x y z' (or 'x y z', samples 0, 1, ...) on the log's own clock, in a
    metric frame. The camera's frame i is the log's time k = rho * i + beta; the command prints
    the mapping, the log's rate, and the camera's pose in the log's frame. A video is tracked
    first; every track is taken as a piece of the object's track (other objects are outliers).

    \b
    Examples:
      camsync sync3d cam5.txt rtk.txt --calib sonyG.json --json cam5.json
      camsync sync3d drone.mp4 flight.csv --rate 10 --resolution 1920 1080
    """
    _start_logging(quiet)
    _check_outputs({"track file": tracks, "log": log, "--calib file": calib}, {"--json": json_path})
    from .sync3d import synchronize_3d

    camera = Camera.from_file(calib) if calib else None
    samples = _camera_tracks(tracks, file_format, quiet, cache_dir, no_cache, columns, box_point)
    progress, close = progress_bar(not quiet)
    try:
        result = synchronize_3d(samples, log, camera=camera, rho=rho, rate=rate, fps=fps, resolution=resolution,
                                threshold=threshold, seed=seed, max_gap=max_gap, progress=progress)
    finally:
        close()
    _print_and_write(result, quiet, json_path)
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


def _pair_cuts(path1, path2, result, folder):
    """The cuts of two synchronized videos to their common interval."""
    from .cut import common_cuts
    from .video import is_video, probe

    if not (is_video(path1) and is_video(path2)) or not result.timed or result.matrix is None:
        raise ValueError("--ffmpeg needs two videos synchronized in time")
    return common_cuts([(path1, probe(path1)), (path2, probe(path2))], [(1.0, 0.0), result.clock_line],
                       folder)


def _network_cuts(net, videos, folder):
    """The cuts of every placed video of a network to their common interval."""
    from .cut import common_cuts
    from .video import probe

    placed = [(path, net.clock_mapping(k)) for k, path in enumerate(videos or []) if path is not None]
    placed = [(path, clock) for path, clock in placed if clock is not None]
    if len(placed) < 2:
        raise ValueError("--ffmpeg needs two or more videos placed on the timeline")
    return common_cuts([(path, probe(path)) for path, _ in placed], [clock for _, clock in placed], folder)


def _invocation(ctx) -> str:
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


def _print_and_write(result, quiet: bool, json_path, stdout_taken: bool = False) -> None:
    """The result's summary (on stderr when the JSON or commands go to standard output) and its JSON."""
    if not quiet:
        click.echo(result.summary(), err=json_path == "-" or stdout_taken)
    if json_path:
        _write_json(json_path, result.to_dict())


DEMO_DRIFT = 1.0005  # camera 2's true clock against the nominal 30 / 30 fps


@main.command()
@click.option("--seed", type=int, default=None, help="Scene seed (default: random).")
@click.option("--frames", type=int, default=3000, show_default=True, help="Frames per camera.")
@click.option("--model", type=click.Choice(["F", "H"]), default="F", show_default=True)
@click.option("--video", is_flag=True, help="Render two videos of a drone instead, track them and synchronize them.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="With --video: keep the rendered videos in this folder and print the commands to try on them.")
def demo(seed, frames, model, video, out_dir):
    """Synchronize a synthetic pair with an unknown offset of up to half the recording.

    A point moves along a smooth random 3D curve in front of two 1000x1000 px cameras (~8 px per
    frame, 0.5 px noise, 10 % gross outliers). Both claim 30 fps, but camera 2's clock runs 0.05 %
    fast (1.5 frames over 3000). camsync finds the offset with no prior, refines the time scale and
    reports both with standard errors (method "auto").

    With --video: two 640x360 H.264 videos of a small drone over a cloudy sky (10 s; 30 fps, and
    a phone-like 25 fps camera with a variable frame rate) are rendered, tracked and synchronized
    in seconds.

    \b
    Examples:
      camsync demo --seed 1
      camsync demo --video --seed 1 --out out/demo
    """
    if out_dir and not video:
        raise click.UsageError("--out keeps rendered videos: it needs --video")
    seed = int(np.random.SeedSequence().entropy % 2**31) if seed is None else seed
    result = _video_demo(seed, model, out_dir) if video else _trajectory_demo(seed, frames, model)
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


def _trajectory_demo(seed: int, frames: int, model: str):
    scene = make_scene(frames, model=model, seed=seed, max_shift=frames / 2, rho=DEMO_DRIFT)
    start = time.perf_counter()
    result = synchronize(scene.cam1, scene.cam2, model=model, seed=seed, fps1=30.0, fps2=30.0)
    elapsed = time.perf_counter() - start
    click.echo(f"synthetic scene: seed {seed}, {frames} frames per camera, model {model}")
    click.echo(f"truth   beta {scene.beta:+.3f} frames, rho {scene.rho:.6f} (nominal 1)")
    click.echo(result.summary())
    middle = frames / 2
    click.echo(f"error   {result.mapping(middle) - (scene.rho * middle + scene.beta):+.3f} frames at the middle, "
               f"beta {result.beta - scene.beta:+.3f}, rho {result.rho - scene.rho:+.1e}")
    click.echo(f"time    {elapsed:.2f} s")
    return result


def _video_demo(seed: int, model: str, out_dir=None):
    import tempfile
    from contextlib import nullcontext

    from .synthetic import render_pair
    from .video import track as track_video

    kept = nullcontext(out_dir) if out_dir else tempfile.TemporaryDirectory()
    with kept as folder:
        start = time.perf_counter()
        scene = render_pair(folder, seed=seed, variable=True)
        rendered = time.perf_counter()
        tracks = [track_video(v.path, use_cache=False) for v in scene.videos]
        tracked = time.perf_counter()
        result = synchronize(*tracks, model=model, seed=seed)
        done = time.perf_counter()
    fps2 = scene.videos[1].camera.fps
    click.echo(f"rendered videos: seed {seed}, 640x360, 30 fps and {fps2:g} fps with a variable frame rate, "
               f"{tracks[0].n_samples} and {tracks[1].n_samples} samples tracked")
    click.echo(f"truth   offset {scene.offset():+.4f} s, rate 1")
    click.echo(result.summary())
    click.echo(f"error   offset {result.offset_seconds - scene.offset():+.5f} s "
               f"({(result.offset_seconds - scene.offset()) * fps2:+.3f} frames of camera 2), "
               f"rate {result.rate - 1:+.1e}")
    click.echo(f"time    render {rendered - start:.1f} s, track {tracked - rendered:.1f} s, sync {done - tracked:.1f} s")
    if out_dir:
        first, second = (shlex.quote(str(v.path)) for v in scene.videos)
        folder = shlex.quote(str(out_dir))
        click.echo("try next:")
        for command in (f"camsync track {first} --report {folder}/track1",
                        f"camsync sync {first} {second} --report {folder}/sync --json {folder}/sync.json",
                        f"camsync sync {first} {second} --ffmpeg {folder}/clips -q | sh"):
            click.echo(f"  {command}")
    return result


@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the timeline as JSON here ('-': standard output, the summary then goes to standard error).")
@click.option("--workers", type=int, help="Local processes (default: every core).")
@click.option("--scheduler", help="Dask scheduler address (tcp://host:8786): run the pairs on that cluster.")
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed (pair k uses seed + k).")
@click.option("--pairs", type=click.Choice(SELECTIONS), default="auto", show_default=True,
              help=f"Pairs to synchronize: all, or a spanning set with redundancy chosen from co-visibility "
                   f"evidence (auto: all up to {MAX_ALL_PAIRS} cameras).")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html with the timeline and the pair graph.")
@click.option("--ffmpeg", "ffmpeg_dir", type=click.Path(file_okay=False),
              help="Print the ffmpeg commands that cut every placed video to the common interval, into "
                   "DIR/<name>.synced.mp4, so the clips play in sync (to a frame).")
@_cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@_verbose_option
def network(config, json_path, workers, scheduler, seed, pairs, report_dir, ffmpeg_dir, cache_dir, no_cache, quiet):
    """Synchronize N cameras on one timeline from a configuration file (JSON or YAML).

    \b
    The configuration lists per camera its detection file (or video), fps and optional calibration:
      cameras:
        - {name: cam0, detections: cam0.txt, calibration: gopro3.json}
        - {name: cam1, detections: cam1.txt, fps: 30}
        - {name: phone, video: phone.mp4}
    Example:
      camsync sync3d cam5.txt rtk.txt --calib sonyG.json
      camsync network cameras.yaml --json timeline.json
    Exit code 3 when some camera could not be placed on the timeline reliably.
    """
    _start_logging(quiet)
    _check_outputs({"configuration": config}, {"--json": json_path}, report_dir)
    cfg = read_config(config, lambda path, **part: _track_video(path, quiet, cache_dir, no_cache, **part).require_tracks(),
                      check_inputs=lambda inputs: _check_outputs(inputs, {"--json": json_path}, report_dir))
    progress, close = progress_bar(not quiet, "pairs")
    try:
        net = synchronize_network(cfg.tracks, fps=cfg.fps, cameras=cfg.cameras, model=cfg.model,
                                  reference=cfg.reference, seed=seed, scheduler=scheduler, workers=workers,
                                  names=cfg.names, progress=progress, pairs=pairs, trajectories=cfg.trajectories,
                                  trajectory_names=cfg.trajectory_names)
    finally:
        close()
    if not quiet:
        click.echo(net.summary(), err=json_path == "-" or bool(ffmpeg_dir))
    if json_path:
        _write_json(json_path, net.to_dict())
    if ffmpeg_dir:
        for cut in _network_cuts(net, cfg.videos, ffmpeg_dir):
            click.echo(cut.shell())
    if report_dir:
        from .report import write_network_report

        path = write_network_report(report_dir, net, cfg.tracks, trajectories=cfg.trajectories)
        if not quiet:
            click.echo(f"report  {path}", err=True)
    sys.exit(0 if net.reliable.all() else EXIT_UNRELIABLE)


@main.group()
def experiments():
    """Experiments behind docs/EVALUATION.md (each prints its table and writes CSVs to --out)."""


PAPER_EXPERIMENTS = {
    "fig3": "One RANSAC from beta0 = 0: estimated beta and inlier ratio vs beta_gt per d, beside 7pt-F / 4pt-H.",
    "fig5": "Sub-frame error of Algorithm 1 vs beta_gt for noise 0, 0.5, 1, 2 px.",
    "fig8": "Rotation and translation error of the pose from F (known K) vs beta_gt, beside 7pt-F.",
    "table1": "RANSACs per synchronization of pmax0 / pmax6 / pmaxvar per |beta_gt| bin.",
    "real": "dataset4: success rate of every algorithm vs start shift from the ground truth (needs the data).",
}


def _paper_experiment(name: str, help_text: str):
    @click.option("--quick", is_flag=True, help="A reduced grid, under two minutes.")
    @click.option("--out", type=click.Path(file_okay=False), default="out/experiments", show_default=True)
    @click.option("--seed", type=int, default=0, show_default=True)
    @click.option("--scenes", type=int, help="Scenes (real: runs) per point; default: the paper's (100 / 20 / 5).")
    def command(quick, out, seed, scenes):
        from pathlib import Path

        from .experiments import paper, real

        target = Path(out)
        if name == "real":
            real.run(target, quick=quick, seed=seed, echo=click.echo, scenes=scenes)
        else:
            getattr(paper, name)(target, quick=quick, seed=seed, echo=click.echo, scenes=scenes)
        click.echo(f"wrote {target / (name + '.csv')}" + ("" if name == "table1" else f" and {target / (name + '.png')}"))

    files = f"{name}.csv (every run)" + ("" if name == "table1" else f" and {name}.png")
    command.__doc__ = f"""{help_text}

    Writes {files} to --out.

    \b
    Example:
      camsync experiments {name} --quick --out out/{name}
    """
    return experiments.command(name)(command)


for _name, _help in PAPER_EXPERIMENTS.items():
    _paper_experiment(_name, _help)


@experiments.command("drone")
@click.option("--out", type=click.Path(file_okay=False), default="out/experiments", show_default=True)
@click.option("--dataset", "datasets", multiple=True, type=click.Choice(["dataset4", "dataset1", "dataset2"]),
              help="Data sets to run (default: all three).")
@click.option("--workers", type=int, help="Local processes (default: every core).")
@click.option("--scheduler", help="Dask scheduler address: run the pairs on that cluster.")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--clutter", type=int, default=0, show_default=True,
              help="Random-walk tracks added to each camera's detections; the matching is then found (match auto).")
def experiments_drone(out, datasets, workers, scheduler, seed, clutter):
    """The drone recordings with no prior: every dataset4 pair and the network against the ground
    truth; cycle consistency on datasets 1 and 2. Needs the data ($CAMSYNC_DATA).

    \b
    Example:
      CAMSYNC_DATA=/data/drone camsync experiments drone --out out/drone
      CAMSYNC_DATA=/data/drone camsync experiments drone --dataset dataset4 --clutter 3
    """
    from pathlib import Path

    from .experiments import drone as drone_experiment

    drone_experiment.run(Path(out), datasets=datasets or ("dataset4", "dataset1", "dataset2"), workers=workers,
                         scheduler=scheduler, seed=seed, clutter=clutter, echo=click.echo)


@experiments.command("rtk")
@click.option("--out", type=click.Path(file_okay=False), default="out/experiments", show_default=True)
@click.option("--dataset", "datasets", multiple=True, type=click.Choice(["dataset4", "dataset1", "dataset2"]),
              help="Data sets to run (default: all three).")
@click.option("--workers", type=int, help="Local processes for the pairs (default: every core).")
@click.option("--seed", type=int, default=0, show_default=True)
def experiments_rtk(out, datasets, workers, seed):
    """Every drone camera against its data set's RTK log, and every camera pair against the
    mapping the two logs imply (beside dataset4's published table). Needs the data ($CAMSYNC_DATA).

    \b
    Example:
      CAMSYNC_DATA=/data/drone camsync experiments rtk --out out/rtk
    """
    from pathlib import Path

    from .experiments import rtk

    rtk.run(Path(out), datasets=datasets or rtk.DATASETS, workers=workers, seed=seed, echo=click.echo)


@experiments.command("drone-video")
@click.option("--out", type=click.Path(file_okay=False), default="out/experiments", show_default=True)
@click.option("--seconds", type=float, default=60.0, show_default=True, help="Length of the excerpt per camera.")
@click.option("--seed", type=int, default=0, show_default=True)
def experiments_drone_video(out, seconds, seed):
    """dataset4's detections replayed as videos at each camera's resolution and frame rate,
    tracked back and synchronized, beside the detections route and the ground truth. Needs the
    data ($CAMSYNC_DATA).

    \b
    Example:
      CAMSYNC_DATA=/data/drone camsync experiments drone-video --seconds 60 --out out/drone
    """
    from pathlib import Path

    from .experiments import drone_video

    drone_video.run(Path(out), seconds=seconds, seed=seed, echo=click.echo)


if __name__ == "__main__":
    main()
