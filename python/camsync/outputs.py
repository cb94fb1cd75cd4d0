"""Writing output files safely: atomically (a temporary file beside the target, then a rename, so an
interrupted run leaves the old file or the new one), never over one of the command's inputs, and
with names that stay unique when several inputs share one."""

from __future__ import annotations

import os
import uuid
from collections import Counter
from contextlib import contextmanager
from pathlib import Path


class OutputClash(ValueError):
    """An output path that would replace one of the command's inputs (a usage mistake)."""


@contextmanager
def atomic_path(path):
    """A temporary path beside `path` that becomes `path` when the block ends without an error
    (and is removed when it fails). The temporary name keeps the target's suffix, for writers
    that choose their format by it (matplotlib, OpenCV's FileStorage, numpy's savez)."""
    path = Path(path)
    partial = path.with_name(f".{uuid.uuid4().hex[:12]}.partial.{path.name}")
    try:
        yield partial
        os.replace(partial, path)
    finally:
        if partial.exists():
            partial.unlink()


@contextmanager
def atomic_open(path, mode: str = "w", **kwargs):
    """open() for writing whose file appears whole at `path` once the block ends."""
    with atomic_path(path) as partial:
        with open(partial, mode, **kwargs) as f:
            yield f


def atomic_write_text(path, text: str) -> None:
    with atomic_open(path) as f:
        f.write(text)


def _same_file(a: Path, b: Path) -> bool:
    if a.exists() and b.exists():
        return os.path.samefile(a, b)
    return a.resolve() == b.resolve()


def check_outputs(inputs: dict, outputs: dict) -> None:
    """Raise OutputClash when an output file is one of the inputs.

    inputs: {label: path or None}; outputs: {label: path or None}, "-" (standard output) and None
    skipped. Run before any work, so that a clash costs nothing and loses nothing."""
    given = [(label, Path(p)) for label, p in inputs.items() if p not in (None, "-")]
    for out_label, out in outputs.items():
        if out in (None, "-"):
            continue
        for in_label, path in given:
            if _same_file(Path(out), path):
                raise OutputClash(f"{out_label} {out} is the {in_label}: it would be overwritten; "
                                  f"choose another output path")


def check_folder_outputs(inputs: dict, folder, names) -> None:
    """check_outputs for the files `names` that a command writes into `folder`."""
    if folder is None:
        return
    check_outputs(inputs, {f"{folder}/{name}": Path(folder) / name for name in names})


def unique_stems(paths) -> list[str]:
    """A distinct name per path for outputs named after their inputs: the file's stem, led by as many
    of its parent folders as tell it apart from the others ("left_GOPR0001", "right_GOPR0001"),
    else numbered."""
    paths = [Path(p) for p in paths]
    names = [p.stem for p in paths]
    for depth in range(1, max((len(p.parts) for p in paths), default=1)):
        counts = Counter(names)
        if all(counts[n] == 1 for n in names):
            return names
        names = [("_".join(p.parent.parts[-depth:] + (p.stem,)) if counts[n] > 1 else n).lstrip("/_")
                 for p, n in zip(paths, names)]
    counts, seen = Counter(names), Counter()
    unique = []
    for n in names:
        seen[n] += 1
        unique.append(n if counts[n] == 1 else f"{n}-{seen[n]}")
    return unique
