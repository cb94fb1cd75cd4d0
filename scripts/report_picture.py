"""Writes docs/figures/report.png, the README's picture of a report: two rendered videos (the video
demo's, seed 1) synchronized with --report, the page's top drawn by headless chromium.

    .venv/bin/python scripts/report_picture.py
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from click.testing import CliRunner
from PIL import Image

from camsync.cli import main
from camsync.synthetic import render_pair

WINDOW = (1300, 1500)  # px of the browser window drawn
WIDTH = 1000  # px of the picture


def main_picture() -> None:
    chromium = shutil.which("chromium")
    if chromium is None:
        raise SystemExit("report_picture.py needs chromium (apt-get install chromium)")
    out = Path(__file__).resolve().parents[1] / "docs" / "figures" / "report.png"
    with tempfile.TemporaryDirectory() as folder:
        scene = render_pair(Path(folder) / "videos", seed=1, variable=True, sound="scene")
        report = Path(folder) / "report"
        run = CliRunner().invoke(main, ["sync", *(str(v.path) for v in scene.videos), "--report", str(report),
                                        "--no-cache", "-q"])
        if run.exit_code != 0:
            raise SystemExit(run.output)
        shot = Path(folder) / "shot.png"
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        f"--screenshot={shot}", f"--window-size={WINDOW[0]},{WINDOW[1]}",
                        (report / "report.html").as_uri()], check=True, capture_output=True, timeout=120)
        image = Image.open(shot).convert("RGB")
        image = image.resize((WIDTH, round(image.height * WIDTH / image.width)), Image.LANCZOS)
        image.save(out, optimize=True)
    print(f"wrote {out}")


if __name__ == "__main__":
    main_picture()
