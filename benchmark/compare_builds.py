"""Two builds of camsync side by side on the iterative-sync target, interleaved in one process.

    python benchmark/compare_builds.py OLD_DIR NEW_DIR [--scenes 20] [--method iterative|auto|drone]

OLD_DIR and NEW_DIR each hold a `camsync` package with its built `_core` (for example a checkout's
`python/` folder after copying the extension in). Both synchronize the same pairs, alternating
which goes first, so that the machine's drifting speed affects both alike: the medians and their
ratio are what to quote, not the absolute times. --method iterative (default): 10k samples per
camera, shifts of 45-50 frames, Algorithm 1 from beta0 = 0. --method auto: 3k samples per camera,
shifts anywhere in +-1000 frames, no prior; the answers of both builds are compared too.
--method drone (needs the drone data, $CAMSYNC_DATA): every camera pair of datasets 4, 1 and 2 as
`camsync experiments drone` synchronizes them (calibrated cameras, nominal fps, seed 0), each pair's
reliability and mapping at camera 1's middle frame from both builds side by side.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
from pathlib import Path

import numpy as np


def without_installed_camsync() -> None:
    """Drops the import hooks of an installed camsync (an editable install redirects every
    `camsync.*` import to its own tree), so that the builds load from their directories."""
    sys.meta_path[:] = [f for f in sys.meta_path if "camsync" not in type(f).__module__]


def _camsync_modules() -> list[str]:
    return [m for m in sys.modules if m == "camsync" or m.startswith("camsync.")]


# Extension modules loaded so far, by the bytes of their file. nanobind registers a core's types once
# per process, so two builds with the same core share its one loaded module.
_EXTENSIONS: dict[bytes, object] = {}


def _shared_extensions(directory: str) -> dict:
    """sys.modules entries for this build's extension modules that an earlier build loaded from
    identical files; SystemExit where a core differs (two cores cannot share one process)."""
    shared = {}
    for path in Path(directory, "camsync").glob("_*.so"):
        name = "camsync." + path.name.split(".")[0]
        content = path.read_bytes()
        if content in _EXTENSIONS:
            shared[name] = _EXTENSIONS[content]
        elif any(module.__name__ == name for module in _EXTENSIONS.values()):
            raise SystemExit(f"{path}: this build's {name} differs from the other build's; nanobind registers a "
                             f"core's types once per process, so time such builds in two runs")
    return shared


def _remember_extensions(directory: str) -> None:
    for path in Path(directory, "camsync").glob("_*.so"):
        name = "camsync." + path.name.split(".")[0]
        if name in sys.modules:
            _EXTENSIONS.setdefault(path.read_bytes(), sys.modules[name])


def load(directory: str):
    """The camsync package in `directory`, imported afresh (its modules import each other relatively),
    with its modules kept for `use`."""
    for name in _camsync_modules():
        del sys.modules[name]
    sys.modules.update(_shared_extensions(directory))
    sys.path.insert(0, directory)
    try:
        package = importlib.import_module("camsync")
        # The drone loader, while this build is the one "camsync" names (a build's layout may differ).
        for name in ("camsync.formats.drone", "camsync.drone"):
            try:
                package.drone_loader = importlib.import_module(name)
                break
            except ImportError:
                continue
        package.modules = {name: sys.modules[name] for name in _camsync_modules()}
        _remember_extensions(directory)
        return package
    finally:
        sys.path.pop(0)


def use(build):
    """The build, with its own modules under the camsync names: an import made while it runs (inside
    a function) finds this build's module, whatever the other's layout."""
    for name in _camsync_modules():
        del sys.modules[name]
    sys.modules.update(build.modules)
    return build


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--scenes", type=int, default=20)
    parser.add_argument("--method", choices=("iterative", "auto", "drone"), default="iterative")
    args = parser.parse_args()
    without_installed_camsync()
    builds = {"old": load(args.old), "new": load(args.new)}
    if args.method == "drone":
        return drone_pairs(builds)
    make_scene = builds["new"].synthetic.make_scene
    rng = np.random.default_rng(7)
    if args.method == "iterative":
        samples, shifts = 10_000, rng.uniform(45.0, 50.0, args.scenes) * rng.choice([-1, 1], args.scenes)
    else:
        samples, shifts = 3000, rng.uniform(-1000.0, 1000.0, args.scenes)
    seconds = {name: [] for name in builds}
    errors = {name: [] for name in builds}
    for k, beta in enumerate(shifts):
        scene = make_scene(samples, beta=float(beta), seed=200 + k)
        for name in (("old", "new") if k % 2 == 0 else ("new", "old")):
            start = time.perf_counter()
            r = use(builds[name]).synchronize(scene.cam1, scene.cam2, rho=1.0, method=args.method, seed=k)
            seconds[name].append(time.perf_counter() - start)
            errors[name].append(abs(r.beta - beta))
    print(f"{args.scenes} pairs, {samples} samples, {args.method}, interleaved")
    for name, directory in (("old", args.old), ("new", args.new)):
        e = np.array(errors[name])
        print(f"{name} ({directory}): median {1e3 * np.median(seconds[name]):.1f} ms, "
              f"within 1 frame {100 * np.mean(e < 1.0):.0f} %, median error {np.median(e):.4f} frames")
    print(f"new / old median time: {np.median(seconds['new']) / np.median(seconds['old']):.2f}")


def drone_pairs(builds: dict) -> None:
    """Every drone pair through both builds, alternating which goes first."""
    print(f"{'pair':<14}{'old':>9}{'new':>9}{'new - old at the middle':>25}{'old s':>8}{'new s':>8}")
    seconds = {name: [] for name in builds}
    same, differ = 0, []
    for dataset in ("dataset4", "dataset1", "dataset2"):
        data = {name: b.drone_loader.load(dataset) for name, b in builds.items()}
        count = len(data["new"].tracks)
        for k, (a, b) in enumerate((a, b) for a in range(count) for b in range(a + 1, count)):
            results = {}
            for name in (("old", "new") if k % 2 == 0 else ("new", "old")):
                ds = data[name]
                start = time.perf_counter()
                results[name] = use(builds[name]).synchronize(ds.tracks[a], ds.tracks[b], camera1=ds.cameras[a],
                                                         camera2=ds.cameras[b], seed=0)
                seconds[name].append(time.perf_counter() - start)
            old, new = results["old"], results["new"]
            middle = float(np.mean(data["new"].tracks[a].frame_range))
            gap = new.mapping(middle) - old.mapping(middle)
            same += old.reliable == new.reliable
            if old.reliable != new.reliable or (old.reliable and abs(gap) > 0.5):
                differ.append(f"{dataset} {a}-{b}")
            print(f"{f'{dataset} {a}-{b}':<14}{'yes' if old.reliable else 'no':>9}{'yes' if new.reliable else 'no':>9}"
                  f"{gap:>+25.3f}{seconds['old'][-1]:>8.2f}{seconds['new'][-1]:>8.2f}")
    print(f"same reliability: {same} of {len(seconds['new'])} pairs; reliable in either with a different answer "
          f"(> 0.5 frame) or reliability: {', '.join(differ) or 'none'}")
    print(f"median time per pair: old {np.median(seconds['old']):.2f} s, new {np.median(seconds['new']):.2f} s, "
          f"new / old {np.median(seconds['new']) / np.median(seconds['old']):.2f}")


if __name__ == "__main__":
    main()
