"""The survey end to end in a real headless browser (Debian's chromium, driven by Selenium).

`taskgrasp survey serve` runs as a real server process on a free loopback port; three scripted
participants take the survey in their own browser sessions with known choices; the database
then holds exactly those rows, `taskgrasp survey export` + `survey_analysis` give the
percentages those choices imply, and a screenshot of an object page is kept in
``test-artifacts/survey/``. `make test` installs chromium and chromium-driver when absent
(and sets TASKGRASP_REQUIRE_BROWSER=1, so a missing browser fails instead of skipping).
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time

import mlflow
import pytest

from taskgrasp import paths
from taskgrasp.planning.dataset import save_grasps
from taskgrasp.survey.build import build_survey, load_key
from taskgrasp.survey.db import response_rows
from tests.survey._plans import plan_both

CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")
ARTIFACTS = paths.project_root() / "test-artifacts" / "survey"
TOKEN = "test-admin-token-0123456789"
CLUES = ("thumb", "graspit", "planner", "_sa", "annealing")

if not (CHROMIUM and CHROMEDRIVER):
    if os.environ.get("TASKGRASP_REQUIRE_BROWSER") == "1":
        raise RuntimeError("chromium and chromedriver are missing: apt-get install chromium "
                           "chromium-driver (make test does it)")  # fmt: skip
    pytest.skip("no chromium/chromedriver (make test installs them)", allow_module_level=True)

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support import expected_conditions  # noqa: E402
from selenium.webdriver.support.wait import WebDriverWait  # noqa: E402

pytestmark = pytest.mark.slow


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _browser():
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,1400",
                "--disable-dev-shm-usage"):  # fmt: skip
        options.add_argument(arg)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


@pytest.fixture
def survey(experiment):
    """A survey of two planners on two objects, published in the test's store."""
    store = experiment.store
    results = plan_both(store, "mug") + plan_both(store, "banana")
    source = save_grasps(store, results, name="browser_grasps")
    built = build_survey(store, [source.ref], name="browser")
    assert built.pages == 2 and built.grasps == 4
    return built.items_ref, load_key(store, built.items_ref)


@pytest.fixture
def server(experiment, survey):
    """`taskgrasp survey serve` on a free loopback port; stopped afterwards."""
    ref, _ = survey
    port, db = _free_port(), experiment.root / "survey.db"
    env = dict(experiment.env, TASKGRASP_SURVEY_ADMIN_TOKEN=TOKEN)
    proc = subprocess.Popen(
        [sys.executable, "-m", "taskgrasp.cli", "survey", "serve", ref, "--db", f"sqlite:///{db}",
         "--port", str(port)],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            break
        except OSError:
            if proc.poll() is not None:
                pytest.fail(f"survey serve exited: {proc.stdout.read()}")
            time.sleep(0.2)
    else:
        proc.kill()
        pytest.fail("survey serve did not listen within 60 s")
    yield f"http://127.0.0.1:{port}", f"sqlite:///{db}"
    proc.terminate()
    proc.wait(timeout=20)


def _choose(participant: int, planner: str) -> bool:
    """Participant 0 selects the thumb planner's grasps, 1 every grasp, 2 none."""
    return {0: planner == "thumb_grid", 1: True, 2: False}[participant]


def _submit(browser) -> None:
    """Click the form's submit button and wait until the next page has replaced this one."""
    page = browser.find_element(By.TAG_NAME, "html")
    browser.find_element(By.CSS_SELECTOR, "button[type=submit]").click()
    WebDriverWait(browser, 20).until(expected_conditions.staleness_of(page))


def _take(browser, url: str, participant: int, key: dict) -> tuple[list, list[str]]:
    """One participant through the pages; their (page, grasp, position, selected) and the
    HTML of every page they saw."""
    seen, html = [], []
    browser.get(url)
    html.append(browser.page_source)
    browser.find_element(By.NAME, "consent").click()
    _submit(browser)
    while "/page/" in browser.current_url:
        html.append(browser.page_source)
        obj = browser.find_element(By.CSS_SELECTOR, "span.object").text
        boxes = browser.find_elements(By.NAME, "selected")
        for position, box in enumerate(boxes):
            grasp = box.get_attribute("value")
            assert key[grasp]["object"] == obj
            chosen = _choose(participant, key[grasp]["planner"])
            seen.append((f"barrett:{obj}", grasp, position, chosen))
            if chosen:
                box.click()
        if participant == 1:
            browser.find_element(By.NAME, "comment").send_keys("<b>handle</b> & rim")
        if participant == 0 and not (ARTIFACTS / "object_page.png").exists():
            _check_viewer_and_screenshot(browser)
        _submit(browser)
    assert browser.current_url.endswith("/thanks")
    html.append(browser.page_source)
    return seen, html


def _check_viewer_and_screenshot(browser) -> None:
    """The 3-D viewers drew in the real browser; a screenshot of the page is kept."""
    deadline = time.monotonic() + 15
    painted = 0
    while time.monotonic() < deadline:
        painted = browser.execute_script(
            "let n = 0; for (const c of document.querySelectorAll('canvas.viewer')) {"
            " const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
            " for (let i = 3; i < d.length; i += 4) if (d[i] > 0) { n++; break; } }"
            " return n;"
        )
        if painted == len(browser.find_elements(By.CSS_SELECTOR, "canvas.viewer")):
            break
        time.sleep(0.2)
    assert painted == 2, "the 3-D viewers did not draw in chromium"
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(ARTIFACTS / "object_page.png"))


def test_three_participants_in_chromium_then_export_and_analysis(
    experiment, survey, server
):  # fmt: skip
    ref, key = survey
    url, db = server
    (ARTIFACTS / "object_page.png").unlink(missing_ok=True)
    expected, pages = {}, []
    for participant in range(3):
        browser = _browser()  # a fresh profile: a new participant
        try:
            seen, html = _take(browser, url, participant, key)
        finally:
            browser.quit()
        expected[participant] = seen
        pages += html
    assert (ARTIFACTS / "object_page.png").stat().st_size > 10_000
    # blinding: nothing the browser received names a planner or its order
    for text in pages:
        assert not any(clue in text.lower() for clue in CLUES)
    # the database holds exactly the choices made, one row per participant x page x grasp
    rows = response_rows(db, ref)
    assert len(rows) == 3 * 4
    by_participant: dict[str, list] = {}
    for r in rows:
        by_participant.setdefault(r["participant"], []).append(
            (r["page"], r["grasp_id"], r["position"], r["selected"])
        )
    assert sorted(map(sorted, by_participant.values())) == sorted(
        map(sorted, expected.values())
    )  # fmt: skip
    comments = {r["comment"] for r in rows if r["comment"]}
    assert comments == {"<b>handle</b> & rim"}  # stored verbatim (shown escaped)
    # export + analysis: participant 0 chose the thumb grasps, 1 all, 2 none
    done = subprocess.run(
        [sys.executable, "-m", "taskgrasp.cli", "survey", "export", ref, "--db", db,
         "--source", "synthetic"], env=experiment.env, capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    export = experiment.store.resolve("survey_responses")
    assert experiment.store.manifest(export).provenance.source == "synthetic"
    experiment("survey_analysis", f"survey.responses={export}", "survey.first=thumb_grid")
    (run,) = mlflow.search_runs(experiment_names=["survey_analysis"], output_format="list")
    m = run.data.metrics
    assert m["survey_responses_barrett_first_pct"] == pytest.approx(200 / 3)
    assert m["survey_responses_barrett_second_pct"] == pytest.approx(100 / 3)
    assert m["survey_responses_barrett_difference_pct"] == pytest.approx(100 / 3)
