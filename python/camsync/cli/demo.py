"""camsync demo: a synthetic pair (or two rendered videos) synchronized against its truth."""

from __future__ import annotations

import shlex
import sys
import time

import click

from ..fields import draw_seed
from ..pair.sync import synchronize
from ..synthetic import make_scene
from ..synthetic.world import CameraPath
from .common import EXIT_UNRELIABLE

DEMO_DRIFT = 1.0005  # camera 2's true clock against the nominal 30 / 30 fps
# --video --moving: camera 1 pans and zooms, camera 2 is held in the hand.
DEMO_MOTION = (CameraPath(pan=15, zoom=1.3, tremor=0.2), CameraPath(tilt=3, roll=2, tremor=0.3, period=6))


@click.command()
@click.option("--seed", type=int, default=None, help="Scene seed (default: random).")
@click.option("--frames", type=int, default=3000, show_default=True, help="Frames per camera.")
@click.option("--model", type=click.Choice(["F", "H"]), default="F", show_default=True)
@click.option("--video", is_flag=True, help="Render two videos of a drone instead, track them and synchronize them.")
@click.option("--moving", is_flag=True, help="With --video: both cameras move (camera 1 pans and zooms, camera 2 is "
                                            "held in the hand) in front of a textured world.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="With --video: keep the rendered videos in this folder and print the commands to try on them.")
def demo(seed, frames, model, video, moving, out_dir):
    """Synchronize a synthetic pair with an unknown offset of up to half the recording.

    A point moves along a smooth random 3D curve in front of two 1000x1000 px cameras (~8 px per
    frame, 0.5 px noise, 10 % gross outliers). Both claim 30 fps, but camera 2's clock runs 0.05 %
    fast (1.5 frames over 3000). camsync finds the offset with no prior, refines the time scale and
    reports both with standard errors (method "auto").

    With --video: two 640x360 H.264 videos of a small drone over a cloudy sky (10 s; 30 fps, and
    a phone-like 25 fps camera with a variable frame rate), each with the scene's sound (the
    drone's engine, claps, a voice; AAC in MP4 and PCM in MOV), are rendered, tracked and
    synchronized in seconds, the sound beside the answer. With --moving as well, camera 1 pans and zooms and camera 2 is held in the hand,
    in front of ground and buildings: each is tracked in its reference view.

    \b
    Examples:
      camsync demo --seed 1
      camsync demo --video --seed 1 --out out/demo
      camsync demo --video --moving --seed 1
    """
    if out_dir and not video:
        raise click.UsageError("--out keeps rendered videos: it needs --video")
    if moving and not video:
        raise click.UsageError("--moving moves the rendered cameras: it needs --video")
    seed = draw_seed() if seed is None else seed
    result = _video_demo(seed, model, out_dir, moving) if video else _trajectory_demo(seed, frames, model)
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


def _video_demo(seed: int, model: str, out_dir=None, moving: bool = False):
    import tempfile
    from contextlib import nullcontext

    from ..audio import audio_check, videos_sound
    from ..synthetic import render_pair
    from ..video import run_tracking

    kept = nullcontext(out_dir) if out_dir else tempfile.TemporaryDirectory()
    with kept as folder:
        start = time.perf_counter()
        scene = render_pair(folder, seed=seed, variable=True, motion=DEMO_MOTION if moving else (None, None),
                            sound="scene")
        rendered = time.perf_counter()
        runs = [run_tracking(v.path, cache=False) for v in scene.videos]
        tracks = [run.require_tracks() for run in runs]
        tracked = time.perf_counter()
        result = synchronize(*tracks, model=model, seed=seed)
        done = time.perf_counter()
        result.audio = audio_check(videos_sound(*(v.path for v in scene.videos)), result)
    result.camera_motion = [run.motion.to_dict() for run in runs]
    fps2 = scene.videos[1].camera.fps
    click.echo(f"rendered videos: seed {seed}, 640x360, 30 fps and {fps2:g} fps with a variable frame rate, "
               f"{'moving cameras, ' if moving else ''}{tracks[0].n_samples} and {tracks[1].n_samples} samples tracked")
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
