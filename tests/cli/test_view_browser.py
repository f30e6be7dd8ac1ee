#!/usr/bin/python3
"""`crisp run --view` in a real browser: headless Chromium (Debian's chromium) opens the page
of a running `crisp run --demo step --scene table-cube` and stays until the run has ended;
then, over the DevTools protocol, the test reads the page's numbers and takes a screenshot. The page must show the run's own numbers (its ticks
are the summary's; the largest tracking error it saw, sampled at the view's 30 Hz, is at most
the summary's and not far below it: each step of the demo peaks at 87 mm), and the
screenshot must show the arm: a PNG that is not blank, with the arm's pixels where the page's
3D view put its end effector.

Usage: test_view_browser.py CRISP_BINARY OUTPUT_DIR"""
import base64
import json
import os
import re
import shutil
import struct
import socket
import subprocess
import sys
import time
import urllib.request
import zlib

WIDTH, HEIGHT = 1100, 700
BANNER, PANEL = 28, 440  # view.css: the banner's height, the panel's width


def read_png(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG, as Chromium writes."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk)
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    width, height, depth, color, _, _, interlace = header
    assert depth == 8 and color in (2, 6) and interlace == 0, header
    channels = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        line = raw[y * (stride + 1):(y + 1) * (stride + 1)]
        kind, row = line[0], bytearray(line[1:])
        for i in range(stride):
            left = row[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                row[i] = (row[i] + left) & 255
            elif kind == 2:
                row[i] = (row[i] + up) & 255
            elif kind == 3:
                row[i] = (row[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                row[i] = (row[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([tuple(row[x * channels:x * channels + 3]) for x in range(width)])
        previous = row
    return width, height, rows


class DevTools:
    """Chromium's DevTools protocol over its WebSocket (a minimal client: the standard library
    has none): evaluate an expression in the page, call a method."""

    def __init__(self, profile):
        port_file = os.path.join(profile, "DevToolsActivePort")
        for _ in range(300):
            if os.path.exists(port_file) and open(port_file).read().count("\n") >= 1:
                break
            time.sleep(0.1)
        port = int(open(port_file).read().split()[0])
        for _ in range(100):
            pages = [t for t in json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
                     if t["type"] == "page"]
            if pages:
                break
            time.sleep(0.1)
        path = pages[0]["webSocketDebuggerUrl"].split(f":{port}", 1)[1]
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=30)
        self.sock.sendall((f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        answer = b""
        while b"\r\n\r\n" not in answer:
            answer += self.sock.recv(1)
        assert b" 101 " in answer.split(b"\r\n")[0], answer
        self.next_id = 0

    def _read(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError("DevTools closed")
            data += chunk
        return data

    def _receive(self):
        message = b""
        while True:
            head = self._read(2)
            length = head[1] & 0x7F
            if length == 126:
                length = struct.unpack(">H", self._read(2))[0]
            elif length == 127:
                length = struct.unpack(">Q", self._read(8))[0]
            message += self._read(length)
            if head[0] & 0x80:
                return json.loads(message)

    def call(self, method, params=None):
        self.next_id += 1
        payload = json.dumps({"id": self.next_id, "method": method, "params": params or {}}).encode()
        mask = os.urandom(4)
        if len(payload) < 126:
            head = struct.pack(">BB", 0x81, 0x80 | len(payload))
        else:
            head = struct.pack(">BBH", 0x81, 0x80 | 126, len(payload))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
        while True:
            reply = self._receive()
            if reply.get("id") == self.next_id:
                return reply["result"]

    def evaluate(self, expression):
        return self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True})[
            "result"].get("value")


def differs(a, b, by=30):
    return max(abs(x - y) for x, y in zip(a, b)) > by


failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def main():
    crisp, out_dir = sys.argv[1], sys.argv[2]
    chromium = shutil.which("chromium")
    if chromium is None:
        print("chromium is not installed (scripts/install-deps installs it)")
        return 1
    os.makedirs(out_dir, exist_ok=True)
    shot = os.path.join(out_dir, "view.png")
    if os.path.exists(shot):
        os.remove(shot)
    run = subprocess.Popen(
        [crisp, "run", "--robot", "fr3", "--scene", "table-cube", "--demo", "step",
         "--duration", "6", "--view", "127.0.0.1:0", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    url = None
    for line in run.stderr:
        match = re.search(r"view at (http://\S+)", line)
        if match:
            url = match.group(1)
            break
    if url is None:
        print("no URL printed:", run.communicate())
        return 1
    profile = os.path.join(out_dir, "chromium-profile")
    shutil.rmtree(profile, ignore_errors=True)
    browser = subprocess.Popen(
        [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
         "--no-first-run", "--remote-debugging-port=0", "--user-data-dir=" + profile,
         f"--window-size={WIDTH},{HEIGHT}", url],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        devtools = DevTools(profile)
        # The page stays until the run has ended: it then holds the last state.
        for _ in range(600):
            if devtools.evaluate("document.body.dataset.ended || ''") == "yes":
                break
            time.sleep(0.1)
        numbers = json.loads(devtools.evaluate(
            "JSON.stringify({ended: document.body.dataset.ended || '', "
            "ticks: $('ticks').textContent, max: $('position-max').textContent, "
            "frames: $('frames').textContent, contacts: $('contacts').textContent, "
            "arrows: document.body.dataset.contacts || '0', x: $('scene3d').dataset.eeX, "
            "y: $('scene3d').dataset.eeY})"))
        with open(shot, "wb") as f:
            f.write(base64.b64decode(devtools.call("Page.captureScreenshot", {"format": "png"})["data"]))
    finally:
        browser.kill()
        browser.wait()
    summary_text, _ = run.communicate(timeout=60)
    summary = json.loads(summary_text)
    text = lambda key: numbers[key]
    print("page: ticks", text("ticks"), "position max", text("max"), "frames",
          text("frames"), "| summary: ticks", summary["ticks"], "position max",
          round(summary["tracking"]["position_max_m"] * 1e3, 3), "mm")

    check(numbers["ended"] == "yes", "the page did not see the run end")
    check(int(text("ticks")) == summary["ticks"], "the page's ticks are not the summary's")
    page_max = float(text("max").split()[0])
    summary_max = summary["tracking"]["position_max_m"] * 1e3
    check(0.5 * summary_max <= page_max <= summary_max + 1e-3,
          f"the page's largest error {page_max} mm does not fit the summary's {summary_max:.3f} mm")
    check(int(text("frames")) >= 30, "the page got fewer than 30 frames")
    check(summary["view"]["sent"] >= int(text("frames")), "the server sent fewer frames than the page got")

    width, height, rows = read_png(shot)
    check(width == WIDTH and height > PANEL // 2, f"screenshot {width}x{height}")
    view_width = width - PANEL - 40  # the 3D view's part of the screenshot, short of its edge
    colours = {rows[y][x] for y in range(BANNER, height, 7) for x in range(0, view_width, 7)}
    check(len(colours) > 50, f"the 3D view is blank ({len(colours)} colours)")
    ex, ey = round(float(numbers["x"])), round(float(numbers["y"]))  # CSS pixels: the PNG's
    sky, floor = rows[BANNER + 5][5], rows[height - 5][5]

    def arm_fraction(cx, cy, half=12):
        pixels = [rows[y][x] for y in range(cy - half, cy + half + 1)
                  for x in range(cx - half, cx + half + 1)
                  if 0 <= x < view_width and BANNER <= y < height]
        return sum(differs(p, sky) and differs(p, floor) for p in pixels) / max(len(pixels), 1)

    at_hand, in_sky = arm_fraction(ex, ey), arm_fraction(30, BANNER + 30)
    print(f"end effector drawn at ({ex}, {ey}): {at_hand:.0%} of the pixels around it are the arm's;"
          f" {in_sky:.0%} in the sky's corner")
    # The end effector's point is between the fingers: the hand and fingers around it.
    check(at_hand >= 0.15, "no arm where the page put the end effector")
    check(in_sky == 0.0, "the sky's corner is not background")
    # The cube rests on the table: its contacts are drawn (table-cube's table is a world geom).
    print("contacts on the page:", numbers["contacts"], "| arrows drawn:", numbers["arrows"])
    check(int(numbers["arrows"]) >= 1 and "crisp_cube-world" in numbers["contacts"],
          "the cube's contacts with the table are not drawn")
    print("failures:", len(failures), "screenshot:", shot)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
