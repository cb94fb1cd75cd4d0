"""camsync experiments: the paper's experiments and the drone recordings behind docs/EVALUATION.md."""

from __future__ import annotations

import click


@click.group()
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

        from ..experiments import paper, real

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

    from ..experiments import drone as drone_experiment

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

    from ..experiments import rtk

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

    from ..experiments import drone_video

    drone_video.run(Path(out), seconds=seconds, seed=seed, echo=click.echo)
