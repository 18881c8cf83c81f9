"""``storm gui`` in a real headless browser (Debian's chromium driven by Playwright, software WebGL): the
page loads from 127.0.0.1 only, the mechanism appears with its constraints in red and freedoms in black
(STORM Table I; as their Table III patterns, or as bases), a slider re-analyses (DOF and pose change), a
bad file is a message and the server stays up, Ctrl-C stops it with exit code 0.

The mechanism is a spherical wrist written by the test: yaw about z through (0, 0, -0.3), pitch about x
through the origin, roll about z through (0, 0, 0.3). By hand: at pitch 0 the roll axis is the yaw axis,
so the three joint screws span 2 rotations (DOF 2, motion 2R); at any other pitch the three axes meet at
the origin and are not coplanar (DOF 3, 3R).
"""

from __future__ import annotations

import io
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
#: Software WebGL in headless chromium (no GPU on CI).
BROWSER_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox"]
WRIST = """<?xml version="1.0" encoding="utf-8"?>
<mechanism version="1" name="wrist" topology="serial">
  <leg name="chain">
    <joint type="R" name="yaw" point="0 0 -0.3" axis="0 0 1" actuated="true"/>
    <joint type="R" name="pitch" point="0 0 0" axis="1 0 0" actuated="true"/>
    <joint type="R" name="roll" point="0 0 0.3" axis="0 0 1" actuated="true"/>
  </leg>
</mechanism>
"""
TIMEOUT_MS = 30_000
#: Requests the page made to anywhere but the server (none: no CDN, no internet); refused when made.
EXTERNAL: list[str] = []
LOCAL = ("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:")


def _only_local(route) -> None:
    if route.request.url.startswith(LOCAL):
        route.continue_()
    else:
        EXTERNAL.append(route.request.url)
        route.abort()

pytestmark = pytest.mark.skipif(CHROMIUM is None,
                                reason="needs Debian's chromium (scripts/run.sh installs it)")


def start_gui(*args: str, cwd: Path) -> tuple[subprocess.Popen[str], str]:
    """``storm gui ARGS --port 0`` as a process, and the URL it printed."""
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.Popen([sys.executable, "-m", "storm_sim.app.cli", "gui", *args, "--port", "0"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd, env=env)
    assert proc.stdout is not None
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        m = re.search(r"^storm gui: .* at (http://\S+/) \(Ctrl-C to stop\)", line)
        if m:
            return proc, m.group(1)
    proc.kill()
    raise AssertionError(f"storm gui printed no URL; stderr: {proc.communicate()[1][-2000:]}")


@pytest.fixture(scope="module")
def wrist_server(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("gui")
    (folder / "wrist.xml").write_text(WRIST)
    proc, url = start_gui("wrist.xml", cwd=folder)
    yield proc, url, folder
    if proc.poll() is None:
        proc.kill()
        proc.wait(10)


@pytest.fixture(scope="module")
def page(wrist_server):
    sync_api = pytest.importorskip("playwright.sync_api")
    _, url, _ = wrist_server
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=BROWSER_ARGS)
        pg = browser.new_page(viewport={"width": 900, "height": 620})
        pg.set_default_timeout(TIMEOUT_MS)
        pg.route("**/*", _only_local)
        pg.goto(url)
        wait_text(pg, r"DOF 2 · motion 2R")
        # the first frame compiles the shaders (software WebGL: seconds, a minute on a loaded machine)
        settled(pg, lambda img: int((img.max(axis=-1) < 235).sum()), lambda n: n > 2000, timeout=180)
        yield pg
        browser.close()


def wait_text(page, pattern: str, timeout: float = 30.0) -> str:
    """The page's text once it matches ``pattern`` (a regular expression)."""
    deadline = time.monotonic() + timeout
    while True:
        text = " ".join(page.locator("body").inner_text().split())
        if re.search(pattern, text) or time.monotonic() > deadline:
            assert re.search(pattern, text), f"{pattern!r} not on the page: {text[-1500:]}"
            return text
        time.sleep(0.1)


def row_input(page, label: str):
    """The input of the panel row labelled ``label``."""
    return page.locator(f"xpath=//label[normalize-space()='{label}']/ancestor::div"
                        "[contains(@class, 'mantine-Flex-root')][1]//input").first


def canvas(page) -> np.ndarray:
    from PIL import Image

    # the page's pixels where the canvas is (an element screenshot would wait for two stable frames,
    # which software WebGL on a loaded machine may not give within the timeout)
    png = page.screenshot(clip=page.locator("canvas").first.bounding_box())
    if os.environ.get("STORM_GUI_SHOTS"):  # a folder to keep the screenshots in, to look at them
        Path(os.environ["STORM_GUI_SHOTS"], f"shot{time.monotonic():.3f}.png").write_bytes(png)
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    w = img.shape[1]
    return img[:, int(0.3 * w):int(0.6 * w)]  # the scene: not the notices (left), the axes or the panel


def red(img: np.ndarray) -> int:
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.count_nonzero((r > 170) & (g < 90) & (b < 90)))


def settled(page, read, changed, timeout: float = 20.0):
    """Screenshots until ``changed(read(shot))`` holds (the scene update is asynchronous)."""
    deadline = time.monotonic() + timeout
    while True:
        img = canvas(page)
        if changed(read(img)) or time.monotonic() > deadline:
            return img
        time.sleep(0.3)


def test_serves_on_loopback_only(wrist_server) -> None:
    _, url, _ = wrist_server
    host, port = re.match(r"http://([\d.]+):(\d+)/", url).groups()
    assert host == "127.0.0.1"
    # the kernel's table of listening TCP sockets: local address 127.0.0.1 (0100007F), never 0.0.0.0
    listening = [line.split()[1] for line in Path("/proc/net/tcp").read_text().splitlines()[1:]
                 if line.split()[3] == "0A"]
    ours = [a for a in listening if int(a.split(":")[1], 16) == int(port)]
    assert ours == ["0100007F:" + f"{int(port):04X}"]
    with urllib.request.urlopen(url, timeout=10) as response:
        assert response.status == 200
        assert b"<html" in response.read(2000).lower()


def black(img: np.ndarray) -> int:
    """Pixels as dark as Table I's twists (sRGB 26; grey, e.g. 88, is not)."""
    return int(np.count_nonzero(img.max(axis=-1) < 45))


def test_mechanism_appears_with_red_constraints_and_dark_freedoms(page) -> None:
    """At pitch 0 the platform freedoms are the planar pencil of rotations about the lines through the
    wrist centre in the plane of yaw and pitch (Table III): drawn as its pattern, a fan of black lines; as
    its basis (the pattern toggle off), the two lines x and z only."""
    wait_text(page, r"DOF 2 · motion 2R")
    assert EXTERNAL == []  # the page and its client came from the server alone
    shot = canvas(page)
    assert (shot.max(axis=-1) < 235).sum() > 2000  # not blank: links and screws drawn
    with_red = red(shot)
    row_input(page, "leg constraints (wrenches)").uncheck()
    freedoms = settled(page, red, lambda n: n < with_red / 4)
    assert with_red > 100 and red(freedoms) < with_red / 4  # the red pixels are the leg constraints
    fan = black(freedoms)
    row_input(page, "as patterns (Table III)").uncheck()
    basis = black(settled(page, black, lambda n: n < fan - 500))
    assert fan - basis > 500  # the fan's seven members against the basis's two lines
    row_input(page, "platform freedoms (twists)").uncheck()
    none = black(settled(page, black, lambda n: n < basis - 300))
    assert basis - none > 300  # the black ones (beside the dark base) are the platform twists
    row_input(page, "as patterns (Table III)").check()
    row_input(page, "leg constraints (wrenches)").check()
    row_input(page, "platform freedoms (twists)").check()
    settled(page, red, lambda n: n > with_red / 2)


def test_slider_changes_the_pose_and_the_dof(page) -> None:
    row_input(page, "leg constraints (wrenches)").uncheck()
    row_input(page, "platform freedoms (twists)").uncheck()
    time.sleep(1.0)
    before = canvas(page)
    thumb = page.locator("xpath=//label[normalize-space()='pitch']/ancestor::div"
                         "[contains(@class, 'mantine-Flex-root')][1]//*[@role='slider']").first
    thumb.focus()
    for _ in range(20):  # 20 slider states, 0.31 rad in all, as fast as the keyboard gives them
        thumb.press("ArrowRight")
    wait_text(page, r"DOF 3 · motion 3R")
    after = settled(page, lambda img: np.abs(img - before).sum(axis=-1), lambda d: (d > 60).sum() > 300)
    assert (np.abs(after - before).sum(axis=-1) > 60).sum() > 300  # the links moved
    for _ in range(20):
        thumb.press("ArrowLeft")
    wait_text(page, r"DOF 2 · motion 2R")
    row_input(page, "leg constraints (wrenches)").check()
    row_input(page, "platform freedoms (twists)").check()


def test_a_bad_file_is_a_message_and_the_server_stays(page, wrist_server) -> None:
    proc, url, folder = wrist_server
    bad = folder / "bad.xml"
    bad.write_text('<mechanism version="1" name="bad" topology="serial"><leg name="a">'
                   '<joint type="R" name="j" point="0 0" axis="0 0 1"/></leg></mechanism>')
    row_input(page, "file").fill(str(bad))
    page.get_by_role("button", name="open file").click()
    text = wait_text(page, r"error: .*bad\.xml")
    assert proc.poll() is None
    # the previous mechanism stays, and still answers its sliders
    assert "DOF 2 · motion 2R" in text and "wrist" in text
    thumb = page.locator("xpath=//label[normalize-space()='pitch']/ancestor::div"
                         "[contains(@class, 'mantine-Flex-root')][1]//*[@role='slider']").first
    thumb.focus()
    for _ in range(10):
        thumb.press("ArrowRight")
    wait_text(page, r"DOF 3 · motion 3R")
    with urllib.request.urlopen(url, timeout=10) as response:
        assert response.status == 200


def open_path(page, path: Path) -> None:
    row_input(page, "file").fill(str(path))
    page.get_by_role("button", name="open file").click()


def test_pick_from_the_library(page) -> None:
    row_input(page, "library").click()
    page.get_by_role("option", name="four-bar", exact=True).click()
    wait_text(page, r"four-bar: loop.*DOF 1 · motion 1R")  # the crank-rocker: one rotation


def test_upload_a_urdf_file(page) -> None:
    urdf = Path(__file__).resolve().parent / "data" / "planar_2r.urdf"
    page.locator("input[type=file]").first.set_input_files(str(urdf))
    # two parallel hinges: a turn about their axis and a slide in their plane
    wait_text(page, r"serial, 1 leg\(s\), 2 joints.*DOF 2 · motion 1T1R")


def test_edit_a_joint_then_add_and_remove_joints(page, wrist_server) -> None:
    _, _, folder = wrist_server
    open_path(page, folder / "wrist.xml")
    wait_text(page, r"wrist: serial.*DOF 2 · motion 2R · mobility 3")
    page.get_by_text("Edit joints and legs", exact=True).click()  # the folder opens
    # roll made a slide along z: at pitch 0 the twists are z and x rotations and a z translation (1T2R)
    row_input(page, "joint").click()
    page.get_by_role("option", name="roll", exact=True).click()
    row_input(page, "type").click()
    page.get_by_role("option", name="P", exact=True).click()
    page.get_by_role("button", name="apply").click()
    wait_text(page, r"DOF 3 · motion 1T2R")
    # pitch made a U: its axis x stays the first, the proposed second (-z) shows in its own widget; z is the
    # line of yaw's turn, so one more joint freedom and no new twist (mobility 4, still 1T2R)
    row_input(page, "joint").click()
    page.get_by_role("option", name="pitch", exact=True).click()
    row_input(page, "type").click()
    page.get_by_role("option", name="U", exact=True).click()
    page.get_by_text("axis 2", exact=True).wait_for(state="visible")
    second = page.locator("xpath=//label[normalize-space()='axis 2']/ancestor::div"
                          "[contains(@class, 'mantine-Flex-root')][1]//input")
    assert [float(second.nth(k).input_value()) for k in range(3)] == [0.0, 0.0, -1.0]
    page.get_by_role("button", name="apply").click()
    wait_text(page, r"DOF 3 · motion 1T2R · mobility 4")
    # the wrist again; a copy of pitch after pitch: four joints (mobility 4), still DOF 2 at pitch 0
    open_path(page, folder / "wrist.xml")
    wait_text(page, r"DOF 2 · motion 2R · mobility 3")
    page.get_by_text("axis 2", exact=True).wait_for(state="hidden")  # yaw, an R: one axis
    row_input(page, "joint").click()
    page.get_by_role("option", name="pitch", exact=True).click()
    page.get_by_role("button", name="add joint after").click()
    wait_text(page, r"4 joints, 3 actuated.*DOF 2 · motion 2R · mobility 4")
    # and roll removed: two joints, two sliders
    row_input(page, "joint").click()
    page.get_by_role("option", name="roll", exact=True).click()
    page.get_by_role("button", name="remove joint").click()
    text = wait_text(page, r"3 joints, 2 actuated.*DOF 2 · motion 2R · mobility 3")
    assert " roll " not in text


def test_exports(page, wrist_server) -> None:
    _, _, folder = wrist_server
    open_path(page, folder / "wrist.xml")
    wait_text(page, r"wrist: serial, 1 leg\(s\), 3 joints.*DOF 2 · motion 2R")
    page.get_by_text("Export", exact=True).click()
    got = {}
    for label in ("mechanism XML", "report JSON", "report CSV", "PNG (renderer)"):
        with page.expect_download(timeout=TIMEOUT_MS) as info:
            page.get_by_role("button", name=label).click()
        got[label] = Path(info.value.path()).read_bytes()
    assert b'name="pitch"' in got["mechanism XML"] and b"<mechanism" in got["mechanism XML"]
    import json

    report = json.loads(got["report JSON"])
    assert report["dof"] == 2
    assert got["report CSV"].count(b"\n") > 3
    assert got["PNG (renderer)"][:8] == b"\x89PNG\r\n\x1a\n" and len(got["PNG (renderer)"]) > 5000


def test_play_the_motion(page) -> None:
    page.get_by_text("Simulate", exact=True).click()
    before = canvas(page)
    page.get_by_role("button", name="play motion (platform freedoms)").click()
    moved = settled(page, lambda img: (np.abs(img - before).sum(axis=-1) > 60).sum(), lambda n: n > 500)
    assert (np.abs(moved - before).sum(axis=-1) > 60).sum() > 500  # the three joints turn the wrist


@pytest.mark.slow
def test_validate_and_video(page) -> None:
    # each widget typed into until the page's echo of the server's values shows it (the browser's number
    # input may drop a value typed while the page redraws: the echo is what a user checks too)
    typed = (("run length (s)", "0.6", r"of 0\.6 s,"), ("excitation seed", "3", r"seed\(s\) 3\b"),
             ("runs", "1", r"to run: 1 run\(s\)"))
    for label, value, echo in typed:
        for attempt in range(3):
            row_input(page, label).fill(value)
            row_input(page, label).press("Tab")
            try:
                wait_text(page, echo, timeout=10)
                break
            except AssertionError:
                print(f"{label}: typed {value!r}, not held by the server: typing it again")
                if attempt == 2:
                    raise
    wait_text(page, r"to run: 1 run\(s\) of 0.6 s, seed\(s\) 3\b")
    page.get_by_role("button", name="validate in MuJoCo (with its video)").click()
    wait_text(page, r"validation: (agrees|INCONCLUSIVE)\W+\(1 run\(s\), seed\(s\) 3, 0.6 s = \d+ steps",
              timeout=120)
    wait_text(page, r"pass\W+freedoms:", timeout=10)  # the verdict per check
    wait_text(page, r"video: the validation's run \(seed 3, [0-9.]+ s simulated\)", timeout=120)
    assert page.locator("video").count() == 1


def test_ctrl_c_stops_the_server_with_exit_code_0(wrist_server) -> None:
    proc, url, _ = wrist_server
    proc.send_signal(signal.SIGINT)
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)  # twice, as an impatient user (or a shell passing it on) does
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err[-2000:]
    assert "Traceback" not in err
    with pytest.raises(OSError):
        urllib.request.urlopen(url, timeout=5)
