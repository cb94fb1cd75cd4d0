"""camsync sync and camsync sync3d: two cameras, or a camera against a 3D log."""

from __future__ import annotations

import sys
import time
from dataclasses import replace

import click

from ..audio.check import SoundResult, audio_check
from ..formats.track_files import READ_FORMATS, write_frame_table
from ..geometry.camera import Camera
from ..log3d.options import Sync3DOptions
from ..pair.options import SyncOptions
from ..pair.sound_window import sound_window
from ..pair.sync import synchronize
from ..progress import progress_bar
from ..video.decode import VideoError
from .common import (
    EXIT_UNRELIABLE,
    cache_options,
    camera_inputs,
    camera_tracks,
    check_run_outputs,
    fitted_camera,
    invocation,
    motion_option,
    options_flags,
    print_and_write,
    start_logging,
    track_file_options,
    verbose_option,
)

# The options of camsync.SyncOptions that `camsync sync` takes, with the CLI's own defaults.
SYNC_FLAGS = {
    "model": {}, "method": {}, "fps1": {}, "fps2": {}, "rho": {}, "threshold": {},
    "seed": dict(type=int, default=0, show_default=True, help="Random seed (same seed, same result)."),
    "walk.beta0": {}, "walk.variant": {}, "walk.p_min": {}, "walk.p_max": {}, "walk.k_max": {},
    "interpolation": {}, "max_gap": {}, "error": {}, "solver": {}, "refine": {},
}


@click.command()
@click.argument("cam1", type=click.Path(dir_okay=False))
@click.argument("cam2", type=click.Path(dir_okay=False))
@options_flags(SyncOptions, SYNC_FLAGS)
@click.option("--calib1", type=click.Path(dir_okay=False),
              help="Calibration of camera 1: camsync JSON (K-matrix, distCoeff, fps), OpenCV YAML/XML (of a stereo "
                   "file, K1/M1 and D1) or COLMAP cameras.txt; points are undistorted.")
@click.option("--calib2", type=click.Path(dir_okay=False),
              help="Calibration of camera 2 (as --calib1; of a stereo file, K2/M2 and D2).")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the result as JSON here ('-': standard output, the summary then goes to standard error).")
@click.option("--format", "file_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Track file format.")
@click.option("--match", type=click.Choice(["auto", "given"]),
              help="given: track k of both cameras sees the same point; auto: found from geometry and time "
                   "(default: auto for videos and for different numbers of tracks, else given).")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html with figures (trajectories, search, residuals).")
@click.option("--mapping", "mapping_path", type=click.Path(dir_okay=False),
              help="Write a CSV frame1,time1,frame2,time2,index2,inside2: each frame of camera 1, camera 2's "
                   "clock frame and time at the same instant, camera 2's own frame index nearest it (a video's "
                   "file frame, also at a variable frame rate) and 1 where camera 2 records then, else 0.")
@click.option("--ffmpeg", "ffmpeg_dir", type=click.Path(file_okay=False),
              help="Two videos: print the ffmpeg commands that cut both to their common interval, into "
                   "DIR/<name>.synced.mp4, so the clips play in sync (to a frame).")
@click.option("--export-opencv", "opencv_path", type=click.Path(dir_okay=False),
              help="With both calibrations: write K1, D1, K2, D2, R, T, E, F as an OpenCV FileStorage (.yaml or .xml).")
@click.option("--export-colmap", "colmap_dir", type=click.Path(file_okay=False),
              help="With both calibrations: write the two views as a COLMAP text model (cameras.txt, images.txt, "
                   "points3D.txt); a folder that holds another model is refused without --force.")
@click.option("--force", is_flag=True, help="--export-colmap: replace the model files of a folder that holds one.")
@track_file_options
@motion_option
@cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@verbose_option
def sync(cam1, cam2, options, calib1, calib2, json_path, file_format, match, report_dir, mapping_path, ffmpeg_dir,
         opencv_path, colmap_dir, force, columns, box_point, motion, cache_dir, no_cache, quiet):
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
    start_logging(quiet)
    check_run_outputs({"camera 1's file": cam1, "camera 2's file": cam2, "--calib1 file": calib1, "--calib2 file": calib2},
                   {"--json": json_path, "--mapping": mapping_path, "--export-opencv": opencv_path}, report_dir,
                   colmap_dir)
    if colmap_dir and not force:
        from ..formats.export import check_colmap_folder

        check_colmap_folder(colmap_dir)
    start = time.perf_counter()
    camera1 = fitted_camera(Camera.from_file(calib1, camera=1) if calib1 else None, cam1)
    camera2 = fitted_camera(Camera.from_file(calib2, camera=2) if calib2 else None, cam2)
    sound = _videos_sound(cam1, cam2)
    visual_outputs = {"--mapping": mapping_path, "--report": report_dir, "--export-opencv": opencv_path,
                      "--export-colmap": colmap_dir}  # what an answer of the sound alone cannot write
    try:
        (tracks1, run1), (tracks2, run2) = camera_inputs((cam1, cam2), file_format, quiet, cache_dir, no_cache, columns,
                                                         box_point, motion)
    except VideoError as error:  # a video without a moving object: the sound may still tell
        if sound is None or not sound.reliable:
            raise
        _sound_only(SoundResult(sound, [str(error)]), (cam1, cam2), None, quiet, json_path, ffmpeg_dir, visual_outputs)
    videos = (run1.info, run2.info) if run1 and run2 else None  # their probes, read once by the tracking
    if sound is not None and sound.reliable:  # the search keeps to the sound's travel time
        window = sound_window(tracks1, tracks2, sound.offset_seconds, sound.time1, options, camera1, camera2)
        options = replace(options, search=replace(options.search, window=window))
    progress, close = progress_bar(not quiet)
    try:
        result = synchronize(tracks1, tracks2, camera1=camera1, camera2=camera2, match=match, options=options,
                             progress=progress)
    finally:
        close()
    if sound is not None and result.timed:
        result.audio = audio_check(sound, result)
    if not result.reliable and sound is not None and sound.reliable:
        _sound_only(SoundResult(sound, result.reasons), (cam1, cam2), videos, quiet, json_path, ffmpeg_dir,
                    visual_outputs)
    if run1 or run2:
        result.camera_motion = [None if run is None else run.motion.to_dict() for run in (run1, run2)]
    print_and_write(result, quiet, json_path, stdout_taken=bool(ffmpeg_dir))
    if mapping_path:
        write_frame_table(result.frame_table(None if run2 is None else run2.frame_times), mapping_path)
    if ffmpeg_dir:
        for cut in _pair_cuts(videos, result, ffmpeg_dir):
            click.echo(cut.shell())
    if opencv_path or colmap_dir:
        from ..formats.export import write_colmap, write_opencv

        if opencv_path:
            write_opencv(result, opencv_path)
        if colmap_dir:
            write_colmap(result, colmap_dir, force=force)
    if report_dir:
        motions = tuple(None if run is None else run.motion for run in (run1, run2))
        _sync_report(report_dir, result, (cam1, cam2), (calib1, calib2), videos, motions, time.perf_counter() - start,
                     quiet)
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


def _videos_sound(path1, path2):
    """Two videos' sound (camsync.audio.videos_sound), None where either is a track file."""
    from ..audio import videos_sound
    from ..video import is_video

    return videos_sound(path1, path2) if is_video(path1) and is_video(path2) else None


def _sound_only(result, paths, videos, quiet: bool, json_path, ffmpeg_dir, visual_outputs: dict) -> None:
    """The answer of the sound alone (a SoundResult): its summary, JSON and cuts (videos: both
    probes where the tracking read them, else read here), and the exit; the outputs that need the
    pictures' answer are not written, and said so."""
    from ..video import probe
    from ..video.cut import common_cuts

    print_and_write(result, quiet, json_path, stdout_taken=bool(ffmpeg_dir))
    for flag, value in visual_outputs.items():
        if value:
            click.echo(f"{flag} not written: it needs an answer from the pictures, and this one is the sound's",
                       err=True)
    if ffmpeg_dir:
        infos = videos or [probe(path) for path in paths]
        for cut in common_cuts(list(zip(paths, infos)), [(1.0, 0.0), result.clock_line], ffmpeg_dir):
            click.echo(cut.shell())
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


def _sync_report(report_dir, result, inputs, calibrations, videos, motions, seconds: float, quiet: bool) -> None:
    """The pair's report; of two videos synchronized in time (videos: their probes; motions: how
    their cameras moved), with both frames at synced instants and both videos playing in sync."""
    from ..report.page import provenance
    from ..report.pair import write_sync_report

    videos = videos if result.timed else None
    files = [("camera 1", inputs[0]), ("camera 2", inputs[1]), ("calibration 1", calibrations[0]),
             ("calibration 2", calibrations[1])]
    path = write_sync_report(report_dir, result, provenance=provenance(
        files, invocation(click.get_current_context()), seconds), videos=videos, motions=motions)
    if not quiet:
        click.echo(f"report  {path}", err=True)

# The options of camsync.Sync3DOptions that `camsync sync3d` takes, with the CLI's own defaults.
SYNC3D_FLAGS = {
    "fps": {}, "log_rate": dict(aliases=("--rate",)), "rho": {}, "resolution": dict(type=(int, int), metavar="W H"), "threshold": {},
    "max_gap": {}, "seed": SYNC_FLAGS["seed"],
}


@click.command()
@click.argument("tracks", metavar="VIDEO_OR_TRACKS", type=click.Path(dir_okay=False))
@click.argument("log", metavar="LOG", type=click.Path(dir_okay=False))
@click.option("--calib", type=click.Path(dir_okay=False),
              help="Calibration of the camera (camsync JSON, OpenCV YAML/XML or COLMAP cameras.txt); without it "
                   "the focal length is estimated.")
@options_flags(Sync3DOptions, SYNC3D_FLAGS)
@click.option("--format", "file_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Format of a track file.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the result as JSON (- for standard output).")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html: the samples beside the projected log, the reprojection error along the "
                   "recording, the clock's evidence.")
@track_file_options
@cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@verbose_option
def sync3d(tracks, log, calib, options, file_format, json_path, report_dir, columns, box_point, cache_dir, no_cache,
           quiet):
    """Synchronize a camera with a 3D trajectory log (GPS, RTK, flight log) of the object it films.

    LOG holds rows 'sample x y z' (or 'x y z', samples 0, 1, ...) on the log's own clock, in a
    metric frame. The camera's frame i is the log's time k = rho * i + beta; the command prints
    the mapping, the log's rate, and the camera's pose in the log's frame. A video is tracked
    first; every track is taken as a piece of the object's track (other objects are outliers).

    \b
    Examples:
      camsync sync3d cam5.txt rtk.txt --calib sonyG.json --json cam5.json
      camsync sync3d drone.mp4 flight.csv --log-rate 10 --resolution 1920 1080
    """
    start_logging(quiet)
    check_run_outputs({"track file": tracks, "log": log, "--calib file": calib}, {"--json": json_path}, report_dir)
    from ..log3d.sync3d import synchronize_3d

    start = time.perf_counter()
    camera = fitted_camera(Camera.from_file(calib) if calib else None, tracks)
    samples = camera_tracks(tracks, file_format, quiet, cache_dir, no_cache, columns, box_point)
    progress, close = progress_bar(not quiet)
    try:
        result = synchronize_3d(samples, log, camera=camera, options=options, progress=progress)
    finally:
        close()
    print_and_write(result, quiet, json_path)
    if report_dir:
        _sync3d_report(report_dir, result, log, calib, tracks, time.perf_counter() - start, quiet)
    sys.exit(0 if result.reliable else EXIT_UNRELIABLE)


def _sync3d_report(report_dir, result, log, calib, tracks, seconds: float, quiet: bool) -> None:
    """The 3D sync's report, against the log as the synchronization read it (its max_gap)."""
    from ..log3d.trajectory3d import Trajectory3D
    from ..report.log3d import write_sync3d_report
    from ..report.page import provenance

    read = Trajectory3D.coerce(log)
    trajectory = Trajectory3D(read.samples, read.points, read.name, result.options["max_gap"])
    files = [("track file", tracks), ("log", log), ("calibration", calib)]
    path = write_sync3d_report(report_dir, result, trajectory,
                               provenance(files, invocation(click.get_current_context()), seconds))
    if not quiet:
        click.echo(f"report  {path}", err=True)


def _pair_cuts(videos, result, folder):
    """The cuts of two synchronized videos (their probes) to their common interval."""
    from ..video.cut import common_cuts

    if videos is None or not result.timed or result.matrix is None:
        raise ValueError("--ffmpeg needs two videos synchronized in time")
    return common_cuts([(info.path, info) for info in videos], [(1.0, 0.0), result.clock_line], folder)
