"""``lssa explore`` in a real headless browser: Debian's chromium driven by Playwright.

The server is the real command (``lssa explore sleeve.toml``, test_explore.py's sleeve) on a free port; the test moves sliders by the
keyboard, as a user can, and reads the changed numbers on the page, then presses the button and
reads the design file it wrote.

Without chromium or Playwright the test is skipped with the reason, unless LSSA_REQUIRE_BROWSER=1
(CI's .ci/run exports it), which makes the same condition a failure: in CI the browser test must run.
Playwright cannot download its own browser here (``playwright install``), so it is pointed at
chromium's executable (LSSA_CHROMIUM, else ``chromium`` on the PATH).
A second server runs ``lssa explore sleeve-20.toml --surrogate model.json`` (the sleeve with 20 fold
walls, and a small surrogate of a closed-form stand-in around it: test_explore_surrogate.py's): a moved wall changes Fy(P, 20 mm) and its ± on the page.
LSSA_EXPLORE_SCREENSHOT=PATH writes that page's screenshot there (docs/_static/explore.png).
"""

import math
import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from test_explore import sleeve

from lssa.io.design import load_actuator

REQUIRED = os.environ.get("LSSA_REQUIRE_BROWSER", "") not in ("", "0")
TIMEOUT = 90_000  # [ms] the first page load builds Bokeh's models on a shared 2-core machine

# test_explore.py's sleeve: its pressure area at rest by hand (R1o = R2i = 25.35 mm, R1i = R3i
# = 20 mm, S = 4.33 mm, θ0 = 25°; Eqs 6-8: A2 - A3 = 2π S cos θ0 (R2i - R3i)), and FK(0) = -0.2246 N
AREA = math.pi * (25.35**2 - 20.0**2) + 2 * math.pi * 4.33 * math.cos(math.radians(25.0)) * 5.35
FK0 = -0.2246


def _unavailable(reason: str):
    if REQUIRED:
        pytest.fail(
            f"{reason}: LSSA_REQUIRE_BROWSER is set, so lssa explore's browser test must run "
            "(apt-get install chromium; pip install 'lssa[dev]')",
            pytrace=False,
        )
    pytest.skip(f"{reason} (LSSA_REQUIRE_BROWSER=1 makes this a failure)")


@pytest.fixture(scope="module")
def browser():
    chromium = os.environ.get("LSSA_CHROMIUM") or shutil.which("chromium")
    if not chromium or not Path(chromium).exists():
        _unavailable(f"no chromium executable ({chromium or 'none on the PATH'}; LSSA_CHROMIUM may name one)")
    try:
        from playwright.sync_api import sync_playwright
    except ModuleNotFoundError:
        _unavailable("Playwright is not installed")
    try:
        import panel  # noqa: F401
    except ModuleNotFoundError:
        _unavailable("panel (the explore extra) is not installed")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, headless=True)
        yield b
        b.close()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(tmp_path: Path, design: str, *extra: str):
    """`lssa explore DESIGN` on a free port, writing explored.toml in `tmp_path`: yields (url, port, out)."""
    try:
        import panel  # noqa: F401
    except ModuleNotFoundError:
        _unavailable("panel (the explore extra) is not installed")
    port = _free_port()
    out = tmp_path / "explored.toml"
    log = (tmp_path / "server.log").open("w")
    process = subprocess.Popen(
        [sys.executable, "-m", "lssa", "explore", design, "--port", str(port), "-o", str(out), *extra],
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    url = f"http://127.0.0.1:{port}/"
    deadline = time.monotonic() + 180
    while True:
        if process.poll() is not None:
            pytest.fail(
                f"lssa explore exited ({process.returncode}): {(tmp_path / 'server.log').read_text()}"
            )
        try:
            with urllib.request.urlopen(url, timeout=5) as response:
                if response.status == 200:
                    break
        except OSError:
            pass
        if time.monotonic() > deadline:
            process.terminate()
            log.flush()
            pytest.fail(f"lssa explore did not answer within 180 s: {(tmp_path / 'server.log').read_text()}")
        time.sleep(0.3)
    yield url, port, out
    process.terminate()
    try:
        process.wait(timeout=20)
    except subprocess.TimeoutExpired:
        process.kill()
    log.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("explore")
    yield from _serve(tmp_path, sleeve(tmp_path))


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """The sleeve with 20 fold walls, and a small stiffness surrogate of a closed-form stand-in
    around it (test_explore_surrogate.py's: no FE runs)."""
    pytest.importorskip("sklearn")
    from test_explore_surrogate import train_model

    tmp_path = tmp_path_factory.mktemp("explore-surrogate")
    design, spec, model = train_model(tmp_path)
    return tmp_path, design, model


@pytest.fixture(scope="module")
def surrogate_server(trained):
    tmp_path, design, model = trained
    yield from _serve(tmp_path, design, "--surrogate", str(model))


def _shows(locator, unit: str, expected: float, tolerance: float) -> None:
    """Wait until `locator` shows a number in `unit` within `tolerance` of `expected` (the page
    updates after each key press, and a pane being redrawn is empty for a moment); fail with what
    it last showed."""
    pattern = re.compile(rf"(−?[0-9.]+) {re.escape(unit)}")
    deadline = time.monotonic() + TIMEOUT / 1000
    while True:
        text = locator.inner_text(timeout=TIMEOUT).strip()
        match = pattern.fullmatch(text)
        if match and abs(float(match.group(1).replace("−", "-")) - expected) <= tolerance:
            return
        assert time.monotonic() < deadline, (
            f"the page shows {text!r}, not {expected:.6g} {unit} ± {tolerance:g}"
        )
        time.sleep(0.1)


def _slider(page, title: str):
    return page.locator(".bk-input-group", has_text=title).locator(".noUi-handle")


def test_a_moved_slider_changes_the_numbers_on_the_page(browser, server):
    from playwright.sync_api import expect

    url, port, out = server
    page = browser.new_page(viewport={"width": 1180, "height": 1150})
    page.goto(url)
    blocked = page.locator("#lssa-blocked-force")
    # at 125 kPa: Fy(P, 0) = P A - FK(0) = 0.125 MPa x 894.1 mm² + 0.2246 N = 112.0 N; the page
    # shows 4 significant figures, so it may differ from the hand value by half its last digit
    _shows(blocked, "N", 0.125 * AREA - FK0, 0.05 + 1e-9)

    # the pressure slider down 10 steps of 1 kPa by the keyboard: 115 kPa
    handle = _slider(page, "pressure P [kPa]")
    handle.focus()
    for _ in range(10):
        handle.press("ArrowLeft")
    expect(page.locator("#lssa-pressure")).to_have_text("115 kPa", timeout=TIMEOUT)
    # 0.115 MPa x 894.1 mm² + 0.2246 N = 103.05 N: shown to 0.1 N, so within 0.05 N (+ float rounding)
    _shows(blocked, "N", 0.115 * AREA - FK0, 0.05 + 1e-9)

    # two more fold walls: the stroke n S (1 - sin θ0) = 18 x 4.33 mm x (1 - sin 25°) = 45.00 mm
    stroke = page.locator("#lssa-stroke")
    _shows(stroke, "mm", 16 * 4.33 * (1 - math.sin(math.radians(25))), 0.005)  # 40.00 mm
    walls = _slider(page, "n fold walls [-]")
    walls.focus()
    walls.press("ArrowRight")
    walls.press("ArrowRight")
    _shows(stroke, "mm", 18 * 4.33 * (1 - math.sin(math.radians(25))), 0.005)  # shown to 4 figures

    page.screenshot(path=str(out.with_suffix(".png")), full_page=True)

    # the button writes the design on the page to the one --output path, and only there
    page.get_by_role("button", name=re.compile("^write ")).click()
    expect(page.locator(".lssa-saved")).to_contain_text("wrote", timeout=TIMEOUT)
    written = load_actuator(out)
    assert written.geometry.fold_walls == 18
    assert written.geometry.fold_length == 4.33 and written.geometry.outer_wall_radius == 25.35
    assert "geometry.fold_walls (was 16)" in written.metadata["changed"]
    assert sorted(p.name for p in out.parent.iterdir() if p.suffix == ".toml") == [
        "explored.toml",
        "sleeve.toml",
    ]
    page.close()


def test_the_server_listens_on_the_loopback_address_only(server):
    # /proc/net/tcp lists each socket's local address as hex IP:port; 0100007F is 127.0.0.1
    url, port, out = server
    tables = [Path("/proc/net/tcp"), Path("/proc/net/tcp6")]
    if not tables[0].exists():
        pytest.skip("no /proc/net/tcp on this system")
    listening = []
    for table in tables:
        if table.exists():
            for line in table.read_text().splitlines()[1:]:
                local, state = line.split()[1], line.split()[3]
                address, hex_port = local.rsplit(":", 1)
                if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
                    listening.append(address)
    assert listening == ["0100007F"]


def test_a_value_the_page_sends_outside_its_slider_is_refused(browser, server):
    # a client is not bound by the slider's range: set the pressure model's value to 10⁹ kPa through
    # Bokeh's document in the page, as a crafted client could over the websocket
    from playwright.sync_api import expect

    url, port, out = server
    page = browser.new_page()
    page.goto(url)
    blocked = page.locator("#lssa-blocked-force")
    _shows(blocked, "N", 0.125 * AREA - FK0, 0.05 + 1e-9)
    sent = page.evaluate(
        """() => {
          const doc = Bokeh.documents[0];
          const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
          const slider = models.find(m => typeof m.title === 'string' && m.title.startsWith('pressure P'));
          slider.value = 1e9;
          return slider.value;
        }"""
    )
    assert sent == 1e9
    # one line on the page naming the slider and the value; the numbers stay the last valid design's
    # and the button is disabled until the design is valid again
    expect(page.locator(".lssa-error")).to_have_text(
        "page: pressure P [kPa]: 1e+09: must be in [0, 300] kPa", timeout=TIMEOUT
    )
    _shows(blocked, "N", 0.125 * AREA - FK0, 0.05 + 1e-9)
    expect(page.get_by_role("button", name=re.compile("^write "))).to_be_disabled(timeout=TIMEOUT)
    page.close()


def test_a_websocket_from_another_origin_is_refused(server):
    # another web site open in the same browser could try to drive the page: Bokeh's server refuses a
    # websocket whose Origin is not the page's own (403), and takes the page's own
    import asyncio

    from tornado.httpclient import HTTPClientError, HTTPRequest
    from tornado.websocket import websocket_connect

    url, port, out = server

    async def connect(origin: str):
        request = HTTPRequest(f"ws://127.0.0.1:{port}/ws", headers={"Origin": origin})
        try:
            connection = await websocket_connect(request)
        except HTTPClientError as exc:
            return exc.code
        connection.close()
        return "connected"

    from concurrent.futures import ThreadPoolExecutor

    def run(origin: str):  # in a thread of its own: Playwright's sync API holds this thread's loop
        with ThreadPoolExecutor(1) as pool:
            return pool.submit(asyncio.run, connect(origin)).result(timeout=60)

    assert run("http://evil.example") == 403
    assert run(f"http://127.0.0.1:{port}") == "connected"


def _slider_value(page, title: str) -> float:
    """The value of the slider titled `title` as the page's Bokeh document holds it."""
    return page.evaluate(
        """(title) => {
          const doc = Bokeh.documents[0];
          const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
          return models.find(m => typeof m.title === 'string' && m.title.startsWith(title)).value;
        }""",
        title,
    )


def _shows_pm(locator, unit: str, value: float, pm: float) -> tuple[float, float]:
    """Wait until `locator` shows "value ± pm unit" as the page rounds them (4 and 2 significant
    figures); the two numbers it shows."""
    pattern = re.compile(rf"(−?[0-9.]+) ± ([0-9.]+) {re.escape(unit)}")
    deadline = time.monotonic() + TIMEOUT / 1000
    while True:
        text = locator.inner_text(timeout=TIMEOUT).strip()
        match = pattern.fullmatch(text)
        if match:
            shown = float(match.group(1).replace("−", "-")), float(match.group(2))
            if (
                abs(shown[0] - value) <= 0.5 * 10 ** (math.floor(math.log10(abs(value))) - 3) + 1e-9
                and abs(shown[1] - pm) <= 0.5 * 10 ** (math.floor(math.log10(pm)) - 1) + 1e-12
            ):
                return shown
        assert time.monotonic() < deadline, f"the page shows {text!r}, not {value:.4g} ± {pm:.2g} {unit}"
        time.sleep(0.1)


def test_with_a_surrogate_a_moved_wall_changes_the_force_and_its_band(browser, surrogate_server, trained):
    # the wall thickness is one of the surrogate's parameters: moving it moves FK(y), so Fy(P, 20 mm)
    # and its ± (2 sd of the surrogate's FK) change; the page's numbers are lssa.design.explore's
    from playwright.sync_api import expect

    from lssa.design import explore

    url, port, out = surrogate_server
    tmp_path, design, model = trained
    base = load_actuator(design)
    surrogate = explore.open_surrogate(model, base)
    specs = explore.controls(base)

    def expected(values):
        d, p = explore.design_from(base, specs, values, ties=True)
        return explore.evaluate(d, p, at=20.0, surrogate=surrogate)

    page = browser.new_page(viewport={"width": 1180, "height": 1250})
    page.goto(url)
    force_at = page.locator("#lssa-force-at")
    start = expected({})
    before = _shows_pm(force_at, "N", start.force_at, 2 * start.band.force_at_sd)
    expect(page.locator(".lssa-surrogate")).to_contain_text("inside the sampled space", timeout=TIMEOUT)

    # the wall 4 steps of 0.01 mm thicker by the keyboard (inside the model's 0.42-0.55 mm)
    wall = _slider(page, "wall thickness [mm]")
    wall.focus()
    for _ in range(4):
        wall.press("ArrowRight")
    deadline = time.monotonic() + TIMEOUT / 1000
    while (t := _slider_value(page, "wall thickness")) < 0.5134 - 1e-9:
        assert time.monotonic() < deadline, f"the wall slider is at {t} mm"
        time.sleep(0.1)
    thick = expected({"fem.wall_thickness": t})
    assert thick.band.inside and thick.force_at < start.force_at - 1.0  # a stiffer wall: less force
    after = _shows_pm(force_at, "N", thick.force_at, 2 * thick.band.force_at_sd)
    assert after != before
    limit = thick.band.extension_limit_pm
    _shows_pm(page.locator("#lssa-extension-limit"), "mm", thick.extension_limit, limit)

    shot = os.environ.get("LSSA_EXPLORE_SCREENSHOT")
    page.screenshot(path=shot or str(out.with_suffix(".png")), full_page=True)

    # past the model's 0.55 mm: the page says that the surrogate extrapolates
    for _ in range(6):
        wall.press("ArrowRight")
    expect(page.locator(".lssa-outside")).to_contain_text(
        "outside the sampled space: the surrogate extrapolates", timeout=TIMEOUT
    )
    expect(page.locator(".lssa-outside")).to_contain_text("fem.wall_thickness", timeout=TIMEOUT)
    page.close()
