"""A report in a real browser (Debian's chromium and chromium-driver, through Selenium): the synced
player of two videos seeks camera 2 to the mapping of camera 1's time."""

import json
import shutil

import pytest
from click.testing import CliRunner

from camsync.cli import main
from camsync.synthetic import render_pair
from camsync.video import probe

webdriver = pytest.importorskip("selenium.webdriver")
CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not (CHROMIUM and CHROMEDRIVER), reason="chromium and chromium-driver are not installed")]


def browser():
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--autoplay-policy=no-user-gesture-required"):
        options.add_argument(argument)
    options.binary_location = CHROMIUM
    return webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))


def wait_for(driver, script: str, seconds: float = 20.0):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, seconds, poll_frequency=0.05).until(lambda d: d.execute_script(script))


def test_the_synced_player_follows_the_mapping_in_a_real_browser(tmp_path):
    scene = render_pair(tmp_path / "videos", seed=1, variable=True)  # camera 2: a 25 fps phone, variable rate
    paths = [str(v.path) for v in scene.videos]
    report, out = tmp_path / "report", tmp_path / "sync.json"
    run = CliRunner().invoke(main, ["sync", *paths, "--report", str(report), "--json", str(out), "--no-cache", "-q"])
    assert run.exit_code == 0, run.output
    data = json.loads(out.read_text())
    ref, rate = data["reference"], data["rate"]
    start1, start2 = (probe(path).start_time for path in paths)
    driver = browser()
    try:
        driver.get((report / "report.html").as_uri())
        ready = "return ['video1', 'video2'].every(id => document.getElementById(id).readyState >= 2)"
        wait_for(driver, ready)
        for t1 in (2.0, 5.5, 8.0):
            driver.execute_script("seek(arguments[0])", t1)
            wait_for(driver, "return ['video1', 'video2'].every(id => !document.getElementById(id).seeking)")
            shown1, shown2 = driver.execute_script(
                "return ['video1', 'video2'].map(id => document.getElementById(id).currentTime)")
            assert abs(shown1 - (t1 - start1)) < 1e-3
            # Camera 2 at camera 1's instant by the JSON's mapping, within a frame of the phone.
            expected = ref["time2"] + rate * (shown1 + start1 - ref["time1"]) - start2
            assert abs(shown2 - expected) <= 1 / 25, (t1, shown2, expected)
    finally:
        driver.quit()
