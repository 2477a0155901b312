"""Each robot's ``replay.html`` opened from disk in headless Chromium: the robot is drawn in its
own colours, and the page asks for nothing over the network.

Chromium is driven through its DevTools protocol over a pipe (``--remote-debugging-pipe``: JSON
messages separated by NUL bytes on file descriptors 3 and 4), so every request the page makes
(``Network.requestWillBeSent``) and every uncaught script error is seen, while Chromium's own
background traffic (which is not the page's) is not confused with it. WebGL in headless
Chromium needs a software renderer: SwiftShader through ANGLE.
"""

import base64
import colorsys
import fcntl
import io
import json
import os
import select
import shutil
import subprocess
import time

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv
from PIL import Image

from smclab.experiments.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.needs_tool("chromium", "chromium-browser",
                                  why="the replay is opened in a headless browser")
WIDTH, HEIGHT = 800, 600


def _above(fd, low):
    """``fd`` moved to a descriptor number >= ``low``."""
    moved = fcntl.fcntl(fd, fcntl.F_DUPFD, low)
    os.close(fd)
    return moved


class DevTools:
    """A headless Chromium and its DevTools pipe (commands on fd 3, replies on fd 4)."""

    def __init__(self, profile):
        to_chrome, self._write = os.pipe()
        self._read, from_chrome = os.pipe()
        # Above 4, so that placing one on 3 cannot overwrite the other in the child.
        to_chrome, from_chrome = (_above(fd, 10) for fd in (to_chrome, from_chrome))

        def pipes():  # in the child: the protocol's fixed descriptors
            os.dup2(to_chrome, 3)
            os.dup2(from_chrome, 4)

        self.process = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--remote-debugging-pipe",
             f"--user-data-dir={profile}", "--no-first-run", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", f"--window-size={WIDTH},{HEIGHT}",
             "--proxy-server=127.0.0.1:9", "about:blank"],
            preexec_fn=pipes, pass_fds=(3, 4), stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_chrome)
        os.close(from_chrome)
        self._buffer, self._id, self.events = b"", 0, []

    def _message(self, deadline):
        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._read], [], [], max(0.0, deadline - time.time()))
            if not ready:
                raise TimeoutError("chromium did not answer")
            chunk = os.read(self._read, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed its DevTools pipe")
            self._buffer += chunk
        text, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(text)

    def call(self, method, session=None, timeout=30.0, **params):
        """Send one command; return its result (events that arrive meanwhile are kept)."""
        self._id += 1
        message = {"id": self._id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._write, json.dumps(message).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            reply = self._message(deadline)
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method, timeout=30.0):
        """Wait until an event ``method`` has arrived."""
        deadline = time.time() + timeout
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._message(deadline))

    def close(self):
        try:
            self.call("Browser.close", timeout=5.0)
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()  # reaped, not left a zombie
        os.close(self._write)
        os.close(self._read)


def open_page(path, profile, drawn=None, timeout=30.0):
    """Open ``path`` (a local file) and return ``(rgb image, urls, errors)``.

    Screenshots are taken every half second after the page has loaded until ``drawn(image)``
    holds or ``timeout`` s have passed (the software renderer may be slow on a busy machine);
    without ``drawn``, the first one is returned.
    """
    browser = DevTools(profile)
    try:
        target = browser.call("Target.createTarget", url="about:blank")["targetId"]
        session = browser.call("Target.attachToTarget", targetId=target,
                               flatten=True)["sessionId"]
        for domain in ("Network", "Page", "Runtime"):
            browser.call(f"{domain}.enable", session)
        browser.call("Emulation.setDeviceMetricsOverride", session, width=WIDTH, height=HEIGHT,
                     deviceScaleFactor=1, mobile=False)
        browser.call("Page.navigate", session, url=path.resolve().as_uri())
        browser.wait_for("Page.loadEventFired", timeout=timeout)
        deadline = time.time() + timeout
        while True:
            time.sleep(0.5)  # a few animation frames of the software renderer
            png = base64.b64decode(
                browser.call("Page.captureScreenshot", session, format="png")["data"])
            image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
            if drawn is None or drawn(image) or time.time() > deadline:
                break
    finally:
        browser.close()
    path.with_suffix(".png").write_bytes(png)  # beside the page, to look at when it fails
    urls = [e["params"]["request"]["url"] for e in browser.events
            if e.get("method") == "Network.requestWillBeSent"]
    errors = [e["params"] for e in browser.events if e.get("method") == "Runtime.exceptionThrown"]
    return image, urls, errors


def robot_colours(setup):
    """The saturated diffuse colours of the robot's own illustration geometry (not the
    ground's), as parsed from its URDF."""
    from pydrake.multibody.tree import BodyIndex
    from pydrake.systems.framework import DiagramBuilder

    from smclab.diagrams import get_robot

    robot = get_robot(setup)
    builder = DiagramBuilder()
    plant, _ = robot.add_plant(builder, robot.default_scenario, 0, robot.plant_time_step)
    inspector = builder.GetSubsystemByName("scene_graph").model_inspector()
    colours = set()
    for index in range(1, plant.num_bodies()):  # body 0 is the world (and the ground on it)
        for geometry in plant.GetVisualGeometriesForBody(plant.get_body(BodyIndex(index))):
            rgba = inspector.GetIllustrationProperties(geometry).GetProperty("phong", "diffuse")
            hsv = colorsys.rgb_to_hsv(rgba.r(), rgba.g(), rgba.b())
            if hsv[1] > 0.5:  # greys and whites are not told apart from the background
                colours.add((round(hsv[0], 3), rgba.r(), rgba.g(), rgba.b()))
    return sorted(colours)


def hue_mask(image, hue, tolerance=0.03):
    """Saturated, lit pixels of ``image`` whose hue is within ``tolerance`` (of 1) of ``hue``
    (shading changes a lit colour's value, not its hue)."""
    hsv = rgb_to_hsv(image / 255.0)
    distance = np.abs(hsv[..., 0] - hue)
    return (np.minimum(distance, 1.0 - distance) < tolerance) & (hsv[..., 1] > 0.4) & (
        hsv[..., 2] > 0.1)


@pytest.mark.parametrize("setup", ["arm", "exo", "nao"])
def test_replay_draws_the_robot_offline(setup, tmp_path):
    out = tmp_path / setup
    assert main(["run", setup, "--duration", "1", "--meshcat", "--quiet", "--out",
                 str(out)]) == 0
    replay = out / "replay.html"
    assert replay.is_file() and (out / "run.npz").is_file()
    colours = robot_colours(setup)
    assert len(colours) >= 3

    def pixels(image):
        masks = {c: hue_mask(image, c[0]) for c in colours}
        counts = {f"{r:.2f},{g:.2f},{b:.2f}": int(m.sum()) for (_, r, g, b), m in masks.items()}
        return counts, int(np.logical_or.reduce(list(masks.values())).sum())

    def drawn(image):
        # Each link colour is on screen (a blank or an error page has none of them), and
        # together they make a robot, not a few stray pixels.
        counts, robot = pixels(image)
        return all(n >= 30 for n in counts.values()) and robot >= 500

    image, urls, errors = open_page(replay, tmp_path / "profile", drawn)
    assert image.shape[:2] == (HEIGHT, WIDTH)
    assert errors == []
    # The page itself is the one request; anything else (http, a CDN) would be the network.
    assert urls and all(u.startswith(("file:", "data:", "blob:")) for u in urls), urls
    counts, robot = pixels(image)
    print(f"{setup}: {robot} robot pixels of {image.shape[0] * image.shape[1]}; {counts}")
    assert drawn(image), counts


def test_a_blank_page_that_fetches_a_url_fails_both_checks(tmp_path):
    """The two checks discriminate: no robot colours on a page without one, and a request for
    an address is seen (the proxy points nowhere, so nothing leaves the machine)."""
    page = tmp_path / "blank.html"
    page.write_text('<html><body style="background:#bbb">'
                    '<img src="http://example.invalid/robot.png"></body></html>')
    image, urls, _ = open_page(page, tmp_path / "profile")
    assert "http://example.invalid/robot.png" in urls
    for _, r, g, b in robot_colours("nao"):
        assert hue_mask(image, colorsys.rgb_to_hsv(r, g, b)[0]).sum() == 0
