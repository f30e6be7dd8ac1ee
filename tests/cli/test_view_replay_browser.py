#!/usr/bin/python3
"""`crisp view FILE` in a real browser: headless Chromium (Debian's chromium) opens the replay
of a log CSV (from `crisp run --log`) and of an episode file's demo (from `crisp record`), over
the DevTools protocol. The page must show the file's own ticks: at the slider's end the log's
last row (its tick + 1 = its rows, its t) and the demo's last sample (its tick and time, read
back with h5py); the slider moves time (its middle shows the frame there, the arm drawn where
the page puts its end effector, and the demo's camera image of that frame, pixel for pixel as
the file has it); play moves time forward and pause holds it.

Usage: test_view_replay_browser.py CRISP_BINARY OUTPUT_DIR"""
import base64
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_view_browser import BANNER, HEIGHT, PANEL, WIDTH, DevTools, differs, read_png  # noqa: E402

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def start_view(crisp, args):
    view = subprocess.Popen([crisp, "view", *args, "--view", "127.0.0.1:0"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    for line in view.stderr:
        print(line.rstrip())
        match = re.search(r"\) at (http://\S+)", line)
        if match:
            return view, match.group(1)
    view.wait()
    raise RuntimeError("crisp view printed no URL")


def open_page(chromium, url, profile):
    shutil.rmtree(profile, ignore_errors=True)
    browser = subprocess.Popen(
        [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
         "--no-first-run", "--remote-debugging-port=0", "--user-data-dir=" + profile,
         f"--window-size={WIDTH},{HEIGHT}", url],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return browser, DevTools(profile)


def wait_for(devtools, expression, seconds=60):
    for _ in range(int(seconds * 10)):
        if devtools.evaluate(expression):
            return True
        time.sleep(0.1)
    return False


READ = ("JSON.stringify({ticks: $('ticks').textContent, time: $('time').textContent, "
        "index: document.body.dataset.replayIndex, playing: document.body.dataset.playing || '', "
        "max: $('position-max').textContent, slider_max: $('replay-slider').max, "
        "x: $('scene3d').dataset.eeX, y: $('scene3d').dataset.eeY, banner: $('banner').textContent})")


def read(devtools):
    return json.loads(devtools.evaluate(READ))


def seek(devtools, index):
    devtools.evaluate(f"(() => {{ const s = $('replay-slider'); s.value = {index}; "
                      "s.dispatchEvent(new Event('input')); })()")
    time.sleep(0.3)  # a render at the new frame
    return read(devtools)


def seconds(text):
    return float(text.split()[0])


def arm_at_end_effector(shot, page):
    width, height, rows = read_png(shot)
    view_width = width - PANEL - 40
    sky = rows[BANNER + 5][5]
    floor = rows[height - 5][5]
    ex, ey = round(float(page["x"])), round(float(page["y"]))
    pixels = [rows[y][x] for y in range(ey - 12, ey + 13) for x in range(ex - 12, ex + 13)
              if 0 <= x < view_width and BANNER <= y < height]
    fraction = sum(differs(p, sky) and differs(p, floor) for p in pixels) / max(len(pixels), 1)
    colours = {rows[y][x] for y in range(BANNER, height, 7) for x in range(0, view_width, 7)}
    return fraction, len(colours)


def screenshot(devtools, path):
    with open(path, "wb") as f:
        f.write(base64.b64decode(devtools.call("Page.captureScreenshot", {"format": "png"})["data"]))


def replay_in_browser(chromium, crisp, out_dir, name, args, first_t, last_tick, last_t, period,
                      camera=None):
    """Opens the replay, checks the slider's end, its middle, play and pause; returns the page's
    frame count."""
    view, url = start_view(crisp, args)
    browser, devtools = open_page(chromium, url, os.path.join(out_dir, "profile-" + name))
    try:
        check(wait_for(devtools, "document.body.dataset.replay === 'ready'"),
              f"{name}: the replay did not load")
        devtools.evaluate("$('replay-play').click()")  # pause: it plays from the start
        frames = int(read(devtools)["slider_max"]) + 1
        end = seek(devtools, frames - 1)
        print(f"{name}: end of the replay: page ticks {end['ticks']} t {end['time']}"
              f" | file: last tick {last_tick} t {last_t:.3f} s | {frames} frames")
        check(int(end["ticks"]) == last_tick + 1, f"{name}: the page's ticks at the end are not the file's")
        check(abs(seconds(end["time"]) - last_t) < 1e-3, f"{name}: the page's time at the end is not the file's")
        middle_index = frames // 2
        middle = seek(devtools, middle_index)
        t_middle = seconds(middle["time"])
        print(f"{name}: slider at frame {middle_index}: t {middle['time']}, ticks {middle['ticks']}")
        check(int(middle["index"]) == middle_index, f"{name}: the slider did not move the frame")
        expected = first_t + (last_t - first_t) * middle_index / (frames - 1)
        check(abs(t_middle - expected) < 2 * period,
              f"{name}: the slider's middle frame is at {t_middle} s, not near {expected:.3f} s")
        if camera is not None:
            camera_name, frames_rgb = camera
            caption = f"{camera_name} at {t_middle:.2f} s"
            shown = wait_for(devtools, f"$('camera-caption-{camera_name}').textContent === '{caption}'", 20)
            got = devtools.evaluate(f"$('camera-caption-{camera_name}').textContent")
            check(shown, f"{name}: the camera's image of the frame did not come ({got})")
            pixels = devtools.evaluate(
                f"(() => {{ const c = $('camera-{camera_name}'); return Array.from(c.getContext('2d')"
                ".getImageData(0, 0, c.width, c.height).data); })()")
            expected = frames_rgb[middle_index]
            height, width = expected.shape[0], expected.shape[1]
            differences = sum(abs(pixels[4 * (y * width + x) + k] - int(expected[y, x, k]))
                              for y in range(0, height, 4) for x in range(0, width, 4) for k in range(3))
            print(f"{name}: camera {camera_name} at frame {middle_index}: {caption}; "
                  f"sum of |page - file| over sampled pixels: {differences}")
            check(shown and differences == 0, f"{name}: the page's camera image is not the file's frame")
        shot = os.path.join(out_dir, f"replay-{name}.png")
        screenshot(devtools, shot)
        fraction, colours = arm_at_end_effector(shot, middle)
        print(f"{name}: screenshot {shot}: {fraction:.0%} of the pixels at the end effector are the arm's,"
              f" {colours} colours")
        check(colours > 50, f"{name}: the 3D view is blank")
        check(fraction >= 0.15, f"{name}: no arm where the page put the end effector")
        # Play: time moves on from the middle; pause: it holds.
        devtools.evaluate("$('replay-play').click()")
        time.sleep(0.6)
        devtools.evaluate("$('replay-play').click()")
        paused = read(devtools)
        time.sleep(0.5)
        held = read(devtools)
        print(f"{name}: played 0.6 s from {t_middle} s to {paused['time']}; paused: {held['time']}")
        check(paused["playing"] == "no", f"{name}: pause did not pause")
        check(seconds(paused["time"]) > t_middle + 0.1, f"{name}: play did not move time")
        check(held["time"] == paused["time"], f"{name}: time moved while paused")
    finally:
        browser.kill()
        browser.wait()
        view.send_signal(2)
        view.communicate(timeout=30)
    check(view.returncode == 0, f"{name}: crisp view exited with {view.returncode}")
    return frames


def main():
    crisp, out_dir = sys.argv[1], sys.argv[2]
    chromium = shutil.which("chromium")
    if chromium is None:
        print("chromium is not installed (scripts/install-deps installs it)")
        return 1
    os.makedirs(out_dir, exist_ok=True)
    log = os.path.join(out_dir, "run.csv")
    episodes = os.path.join(out_dir, "episodes")
    for path in [log] + glob.glob(os.path.join(out_dir, "*.png")):
        os.remove(path) if os.path.exists(path) else None
    shutil.rmtree(episodes, ignore_errors=True)

    run = subprocess.run([crisp, "run", "--robot", "fr3", "--scene", "table-cube", "--demo", "step",
                          "--duration", "4", "--fast", "--log", log, "--json"],
                         capture_output=True, text=True, check=True)
    summary = json.loads(run.stdout)
    rows = open(log).read().splitlines()[1:]
    header = open(log).readline().strip().split(",")
    last = dict(zip(header, rows[-1].split(",")))
    check(summary["log"]["rows"] == len(rows), "the log's rows are not the summary's")
    frames = replay_in_browser(chromium, crisp, out_dir, "log", [log, "--scene", "table-cube"],
                               float(rows[0].split(",")[0]), int(last["tick"]), float(last["t"]), 1 / 30)
    # A log's 1 kHz rows sampled at the view's 30 Hz, its last row kept.
    check(abs(frames - (4 * 30 + 1)) <= 1, f"log: {frames} frames for 4 s at 30 Hz")

    subprocess.run([crisp, "record", "--robot", "fr3", "--scene", "table-cube", "--demo", "figure-eight",
                    "--fast", "--duration", "5", "--out", episodes, "--episode-length", "2",
                    "--episodes", "2", "--camera", "front"], capture_output=True, text=True, check=True)
    path = glob.glob(os.path.join(episodes, "*.hdf5"))[0]
    import h5py
    with h5py.File(path, "r") as f:
        ticks = f["data/demo_1/ticks"][:]
        stamps = f["data/demo_1/timestamps"][:]
        images = f["data/demo_1/obs/front_image"][:]
    frames = replay_in_browser(chromium, crisp, out_dir, "episode", [path, "--demo", "demo_1"],
                               float(stamps[0]), int(ticks[-1]), float(stamps[-1]), 1 / 30,
                               camera=("front", images))
    check(frames == len(ticks), f"episode: {frames} frames for {len(ticks)} samples")
    print("failures:", len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
