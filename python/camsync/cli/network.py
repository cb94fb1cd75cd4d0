"""camsync network: N cameras on one timeline from a configuration file."""

from __future__ import annotations

import sys

import click

from ..fields import doc_of, leaf_fields, with_keywords
from ..network.config import read_config
from ..network.options import NetworkOptions
from ..network.run import synchronize_network
from ..network.selection import SELECTIONS
from ..pair.result import motion_words
from ..progress import progress_bar
from .common import (
    EXIT_UNRELIABLE,
    cache_options,
    check_run_outputs,
    options_flags,
    start_logging,
    track_videos,
    verbose_option,
    write_json,
)

_OPTIONS = leaf_fields(NetworkOptions)
# A flag given wins over the configuration file's key, which wins over the option's default.
NETWORK_FLAGS = {
    "seed": dict(type=int, default=None, show_default=False,
                 help=doc_of(_OPTIONS["seed"]) + " Default: the configuration's seed, else 0."),
    "pairs": dict(type=click.Choice(SELECTIONS), default=None, show_default=False,
                  help=doc_of(_OPTIONS["pairs"]) + " Default: the configuration's pairs, else auto."),
}


def _network_cuts(net, videos, folder):
    """The cuts of every placed video of a network to their common interval."""
    from ..video import probe
    from ..video.cut import common_cuts

    placed = [(path, net.clock_mapping(k)) for k, path in enumerate(videos or []) if path is not None]
    placed = [(path, clock) for path, clock in placed if clock is not None]
    if len(placed) < 2:
        raise ValueError("--ffmpeg needs two or more videos placed on the timeline")
    return common_cuts([(path, probe(path)) for path, _ in placed], [clock for _, clock in placed], folder)


@click.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--json", "json_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the timeline as JSON here ('-': standard output, the summary then goes to standard error).")
@click.option("--workers", type=int, help="Local processes (default: every core), for the videos and the pairs.")
@click.option("--scheduler", help="Dask scheduler address (tcp://host:8786): track the videos and run the pairs on "
                                  "that cluster (its workers reach the videos by the same paths).")
@options_flags(NetworkOptions, NETWORK_FLAGS, name="flags")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="Write DIR/report.html with the timeline and the pair graph.")
@click.option("--ffmpeg", "ffmpeg_dir", type=click.Path(file_okay=False),
              help="Print the ffmpeg commands that cut every placed video to the common interval, into "
                   "DIR/<name>.synced.mp4, so the clips play in sync (to a frame).")
@cache_options
@click.option("--quiet", "-q", is_flag=True, help="Print nothing but errors.")
@verbose_option
def network(config, json_path, workers, scheduler, flags, report_dir, ffmpeg_dir, cache_dir, no_cache, quiet):
    """Synchronize N cameras on one timeline from a configuration file (JSON or YAML).

    \b
    The configuration lists per camera its detection file (or video), fps and optional
    calibration, and 3D logs of the filmed object as trajectory entries:
      cameras:
        - {name: cam0, detections: cam0.txt, calibration: gopro3.json}
        - {name: cam1, detections: cam1.txt, fps: 30}
        - {name: phone, video: phone.mp4}
        - {name: rtk, trajectory: rtk.txt}
      model: auto
    Examples:
      camsync network cameras.yaml --json timeline.json
      camsync network cameras.yaml --report out/network --ffmpeg out/clips | sh
    One line per pair (each pair's stages with -v). Exit code 3 when some camera could not be
    placed on the timeline reliably.
    """
    start_logging(quiet, stages=False)
    check_run_outputs({"configuration": config}, {"--json": json_path}, report_dir)
    motions = {}  # video -> how its camera moved

    def tracked(jobs):
        runs = track_videos(jobs, quiet, cache_dir, no_cache, scheduler, workers)
        motions.update({job.path: run.motion.to_dict() for job, run in zip(jobs, runs)})
        return [run.require_tracks() for run in runs]

    cfg = read_config(config, tracked,
                      check_inputs=lambda inputs: check_run_outputs(inputs, {"--json": json_path}, report_dir))
    progress, close = progress_bar(not quiet, "pairs")
    try:
        net = synchronize_network(cfg.tracks, fps=cfg.fps, cameras=cfg.cameras, scheduler=scheduler, workers=workers,
                                  names=cfg.names, progress=progress, trajectories=cfg.trajectories,
                                  trajectory_names=cfg.trajectory_names,
                                  options=with_keywords(NetworkOptions, cfg.options, seed=flags.seed, pairs=flags.pairs))
    finally:
        close()
    camera_motion = [None if video is None else motions.get(str(video)) for video in cfg.videos or []]
    if not quiet:
        moved = [f"camera {k} {motion_words(m)}" for k, m in enumerate(camera_motion) if m and m["chosen"] == "moving"]
        click.echo("\n".join([net.summary(), *moved]), err=json_path == "-" or bool(ffmpeg_dir))
    if json_path:
        write_json(json_path, {**net.to_dict(), "camera_motion": camera_motion or None})
    if ffmpeg_dir:
        for cut in _network_cuts(net, cfg.videos, ffmpeg_dir):
            click.echo(cut.shell())
    if report_dir:
        from ..report.network import write_network_report

        path = write_network_report(report_dir, net, cfg.tracks, trajectories=cfg.trajectories)
        if not quiet:
            click.echo(f"report  {path}", err=True)
    sys.exit(0 if net.reliable.all() else EXIT_UNRELIABLE)
