"""camsync convert and camsync track: track files between formats, and a video's tracks."""

from __future__ import annotations

from pathlib import Path

import click

from ..formats.track_files import READ_FORMATS, read_tracks, write_tracks
from ..outputs import check_outputs
from ..pair.result import motion_words
from ..video.chunks import CHUNK_SECONDS
from ..video.detect import DetectorSettings
from ..video.jobs import TrackJob, chunks_of
from ..video.tracker import TrackerSettings
from .common import (
    cache_options,
    check_run_outputs,
    motion_option,
    options_flags,
    start_logging,
    track_file_options,
    track_video,
    track_videos,
    verbose_option,
)


@click.command()
@click.argument("source", type=click.Path(dir_okay=False))
@click.argument("target", type=click.Path(dir_okay=False))
@click.option("--from", "source_format", type=click.Choice(["auto", *READ_FORMATS]), default="auto",
              show_default=True, help="Format of SOURCE.")
@click.option("--to", "target_format", type=click.Choice(["text", "csv", "twoview"]),
              help="Format of TARGET (default: csv for a .csv name, else text for one track, twoview for several).")
@track_file_options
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


@click.command()
@click.argument("video", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False),
              help="Track file to write, CSV frame,time,x,y,track (default: VIDEO's name with .tracks.csv).")
@click.option("--mask", type=click.Path(dir_okay=False, exists=True),
              help="Image of the displayed picture, not black where nothing is to be detected.")
@click.option("--start", type=float, help="First time to process, seconds on the video's clock.")
@click.option("--end", type=float, help="Time to stop at, seconds on the video's clock.")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html: the tracks over a frame, detections per second, track lengths.")
@options_flags(DetectorSettings, {path: {} for path in ("subtractor", "min_area", "max_area")}, name="detector")
@options_flags(TrackerSettings, {path: {} for path in ("gate", "max_missed", "min_length", "min_travel")},
               name="tracker")
@motion_option
@click.option("--chunk", type=click.FloatRange(min=1.0), default=CHUNK_SECONDS, show_default=True,
              help="A still camera's video longer than 1.5 times this many seconds is tracked in chunks of it, "
                   "one per worker process.")
@click.option("--workers", type=click.IntRange(min=1), help="Processes for the chunks (default: every core).")
@cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@verbose_option
def track(video, output, mask, start, end, report_dir, detector, tracker, motion, chunk, workers, cache_dir,
          no_cache, quiet):
    """Track the moving objects of one video, from a still or a moving camera.

    Every sample carries its frame index, its time in seconds (the container's timestamps, exact
    for variable frame rates) and x, y in the picture as displayed. For a moving camera x, y are
    in its reference view (the first frame's picture, extended as a plane), and the columns
    h11..h33 hold the sample's homography from its frame's picture to the reference view.

    \b
    Examples:
      camsync track phone.mp4 -o phone.csv --report out/phone
      camsync track cam.mov --mask overlay.png --start 10 --end 70
      camsync track handheld.mp4 --motion moving
    """
    start_logging(quiet)
    output = output or str(Path(video).with_suffix("")) + ".tracks.csv"
    check_run_outputs({"video": video, "mask": mask}, {"--output": output}, report_dir)
    job = TrackJob(str(video), start, end, mask, motion, detector=detector, tracker=tracker)
    if len(chunks_of(job, chunk).spans) > 1:
        (run,) = track_videos([job], quiet, cache_dir, no_cache, workers=workers, chunk=chunk)
    else:  # one job: in this process, with a progress bar over its frames
        run = track_video(video, quiet, cache_dir, no_cache, start=start, end=end, mask=mask, detector=detector,
                          tracker=tracker, motion=motion)
    if report_dir:
        from ..report.tracking import write_tracking_report

        path = write_tracking_report(report_dir, run)
        if not quiet:
            click.echo(f"report  {path}", err=True)
    tracks = run.require_tracks()
    write_tracks(tracks, output, "csv", run.motion.sample_homographies(tracks) if run.motion.moving else None)
    if not quiet:
        info = run.info
        click.echo(f"{video}: {info.width}x{info.height}, {info.fps:.3f} fps nominal"
                   f"{' (variable frame rate)' if info.variable_frame_rate else ''}, {len(run.frame_times)} frames")
        click.echo(f"camera  {motion_words(run.motion.to_dict())}")
        for caveat in tracks.caveats:
            click.echo(f"warning {caveat}")
        click.echo(f"tracks  {len(tracks)}, {tracks.n_samples} samples -> {output}")
