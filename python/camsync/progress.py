"""Progress bars on a terminal (tqdm), fed by progress(done, total) callbacks."""

from __future__ import annotations

import sys


def progress_bar(enabled: bool, desc: str = "sync"):
    """A tqdm bar fed by progress(done, total) on a terminal, nothing otherwise."""
    if not enabled or not sys.stderr.isatty():
        return None, lambda: None
    from tqdm import tqdm

    bar = tqdm(desc=desc, leave=False, file=sys.stderr)

    def update(done, total):
        # A finished stage closes its bar rather than sit at 100 %: the phase log says what follows.
        if done >= total:
            bar.close()
            return
        bar.total = total
        bar.n = done
        bar.refresh()

    return update, bar.close
