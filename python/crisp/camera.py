"""A camera's newest image, in the manner of crisp_py's Camera: current_image (the newest
frame, (height, width, 3) uint8 RGB, rows from the top), timestamp (the robot's time of the
state it shows, s) and wait_until_ready().

A crisp.SimRobot made with cameras=... renders its simulator's cameras (sim.cameras, and
robot.cameras of sim.connect()) from the loop's newest state, off the 1 kHz thread, when
read: a frame stands for 1/fps of the robot's time, as a camera at that rate would deliver,
and nothing is rendered that nobody reads. The environments take them by name (CartesianEnv(robot, cameras=["wrist"])).
"""

import re
import time

import numpy as np


class CameraNotReadyError(TimeoutError):
    """The camera gave no image within the timeout."""


class Camera:
    """One camera's stream: the newest image and when it was taken.

    read() gives None before the first frame, else (image, timestamp, frame count); a
    SimRobot's cameras read its renderer (which renders on the reading thread, taking a few
    milliseconds, when the newest frame is 1/fps old). name, resolution ((width, height)) and fps describe
    the stream.
    """

    def __init__(self, name, resolution, fps, read, clock=None):
        self.name = str(name)
        self.resolution = (int(resolution[0]), int(resolution[1]))
        self.fps = float(fps)
        self._read = read
        self._clock = clock

    @property
    def shape(self):
        """(height, width, 3): the shape of every image."""
        return (self.resolution[1], self.resolution[0], 3)

    def latest(self):
        """(image, timestamp, frame): the newest image (a copy, (H, W, 3) uint8), the
        robot's time of the state it shows (s) and how many frames came so far. Raises
        CameraNotReadyError before the first frame."""
        frame = self._read()
        if frame is None:
            raise CameraNotReadyError(f"camera {self.name!r}: no image yet "
                                      f"(wait_until_ready() first)")
        return frame

    @property
    def current_image(self):
        """The newest image, (height, width, 3) uint8 RGB, rows from the top."""
        return self.latest()[0]

    @property
    def timestamp(self):
        """The robot's time (s, the loop's clock, as robot.time) of the newest image's state."""
        return self.latest()[1]

    def is_ready(self):
        return self._read() is not None

    def image_age(self, now=None):
        """How old the newest image is (s): `now` (default: the camera's clock, the one its
        timestamps are on: a wire camera's is time.time(), as a ROS node's clock; give
        now=robot.time for the age relative to the robot's newest state) minus its
        timestamp; inf before the first image."""
        frame = self._read()
        if frame is None:
            return float("inf")
        if now is None:
            if self._clock is None:
                raise ValueError(f"camera {self.name!r}: give now (a time on the clock of its "
                                 f"timestamps)")
            now = self._clock()
        return float(now) - float(frame[1])

    def is_stale(self, max_delay, now=None):
        """True when the newest image is older than max_delay seconds (as crisp_py's
        max_image_delay and crisp record --max-image-delay), or there is none yet. now: as
        image_age()."""
        max_delay = float(max_delay)
        if not max_delay >= 0.0:
            raise ValueError(f"max_delay must be >= 0 s, got {max_delay!r}")
        return self.image_age(now) > max_delay

    def wait_until_ready(self, timeout=5.0):
        """Waits for the first image; returns self. Raises CameraNotReadyError after
        timeout seconds."""
        deadline = time.monotonic() + timeout
        while not self.is_ready():
            if time.monotonic() > deadline:
                raise CameraNotReadyError(f"camera {self.name!r}: no image within {timeout} s")
            time.sleep(0.005)
        return self

    def wait_for_frame_after(self, stamp, timeout=1.0):
        """The newest (image, timestamp, frame) once its state is at or after `stamp` (the
        robot's time, s); raises CameraNotReadyError after timeout seconds."""
        deadline = time.monotonic() + timeout
        while True:
            frame = self._read()
            if frame is not None and frame[1] >= stamp:
                return frame
            if time.monotonic() > deadline:
                raise CameraNotReadyError(f"camera {self.name!r}: no image of t >= {stamp:.3f} s "
                                          f"within {timeout} s")
            time.sleep(0.002)

    def __repr__(self):
        return f"Camera({self.name!r}, {self.resolution[0]}x{self.resolution[1]}, {self.fps:g} fps)"


class WireCamera(Camera):
    """A ROS 2 camera driver's stream on DDS (a crisp.Robot's cameras=...): the newest
    sensor_msgs/Image on its topic (or CompressedImage, JPEG or PNG, on TOPIC/compressed),
    decoded to RGB and resized to the size asked for, else kept at the first frame's size
    (the topic that delivers first is read; the other, the same stream, is then ignored).
    timestamp is the message's header stamp (s, CLOCK_REALTIME as robot.time; the arrival
    time when the stamp is zero or not on this computer's clock). fps: the one given, else
    measured from the last 30 arrivals (0 before two frames). resolution is known once a
    frame came when no size was asked for (CameraNotReadyError before)."""

    def __init__(self, name, feed, index, fps=None):
        self.name = str(name)
        self._feed = feed
        self._index = int(index)
        self._given_fps = None if fps is None else float(fps)
        self._read = lambda: feed.frame(self._index)
        self._clock = time.time

    @property
    def status(self):
        """{topic, compressed_topic, width, height, fps, received, invalid, invalid_reason}:
        the DDS topics read and what came on them."""
        return self._feed.status(self._index)

    @property
    def topic(self):
        return self.status["topic"]

    @property
    def resolution(self):
        status = self.status
        if status["width"] == 0:
            raise CameraNotReadyError(f"camera {self.name!r}: its size is the first frame's, and "
                                      f"none came yet on {status['topic']} "
                                      f"(wait_until_ready() first, or give "
                                      f"{self.name}:WIDTHxHEIGHT)")
        return (status["width"], status["height"])

    @property
    def fps(self):
        return self._given_fps if self._given_fps is not None else self.status["fps"]

    def wait_until_ready(self, timeout=5.0):
        """Waits for the first image; returns self. Raises CameraNotReadyError after timeout
        seconds, naming the topics and what was wrong with the images that came, if any."""
        try:
            return super().wait_until_ready(timeout)
        except CameraNotReadyError:
            status = self.status
            problem = (f"; {status['invalid']} image(s) refused: {status['invalid_reason']}"
                       if status["invalid"] else "")
            raise CameraNotReadyError(
                f"camera {self.name!r}: no image within {timeout} s on {status['topic']} "
                f"(sensor_msgs/Image) or {status['compressed_topic']} (CompressedImage){problem}"
                f": start the camera driver (or `crisp run --dds --camera {self.name}`) on the "
                f"robot's domain and namespace") from None

    def __repr__(self):
        status = self.status
        size = f"{status['width']}x{status['height']}" if status["width"] else "size unknown"
        return f"WireCamera({self.name!r}, {size}, {self.fps:g} fps, {status['topic']})"


_CAMERA_NAME = re.compile(r"[A-Za-z0-9_]+\Z")
_CAMERA_SIZE = re.compile(r"([0-9]+)x([0-9]+)\Z")
_TOPIC = re.compile(r"/?[A-Za-z0-9_~]+(/[A-Za-z0-9_]+)*\Z")


def wire_camera_specs(cameras):
    """A crisp.Robot's cameras= ("NAME[:WIDTHxHEIGHT][=TOPIC]" strings, or one) as
    (name, topic, width, height) tuples (0 x 0: the first frame's size); the topic by default
    camera/NAME/color/image_rect_raw (under the robot's namespace; a topic starting with '/'
    is absolute). ValueError naming the spec that is wrong."""
    if cameras is None:
        return []
    if isinstance(cameras, str):
        cameras = [cameras]
    specs = []
    for spec in cameras:
        if not isinstance(spec, str):
            raise ValueError(f"cameras: {spec!r} is not a camera spec (NAME[:WIDTHxHEIGHT]"
                             f"[=TOPIC], e.g. \"wrist\" or \"front:224x224\")")
        left, has_topic, topic = spec.partition("=")
        name, has_size, size = left.partition(":")
        if not _CAMERA_NAME.match(name):
            raise ValueError(f"cameras: {spec!r}: the name {name!r} must be letters, digits and "
                             f"_ (NAME[:WIDTHxHEIGHT][=TOPIC])")
        width = height = 0
        if has_size:
            match = _CAMERA_SIZE.match(size)
            if not match or int(match.group(1)) < 1 or int(match.group(2)) < 1:
                raise ValueError(f"cameras: {spec!r}: the size {size!r} must be WIDTHxHEIGHT, "
                                 f"positive integers (e.g. {name}:224x224)")
            width, height = int(match.group(1)), int(match.group(2))
        if has_topic:
            if not _TOPIC.match(topic):
                raise ValueError(f"cameras: {spec!r}: the topic {topic!r} is not a ROS 2 topic "
                                 f"name (letters, digits, _ between /)")
        else:
            topic = f"camera/{name}/color/image_rect_raw"
        if any(s[0] == name for s in specs):
            raise ValueError(f"cameras: {spec!r}: camera {name!r} is given twice")
        specs.append((name, topic, width, height))
    return specs


def camera_specs(cameras):
    """The SimRobot's cameras= as the simulator's specs: names ("wrist"), "NAME:WIDTHxHEIGHT"
    strings, or a dict {name: (width, height) or None}."""
    if cameras is None:
        return []
    if isinstance(cameras, str):
        cameras = [cameras]
    if isinstance(cameras, dict):
        specs = []
        for name, size in cameras.items():
            if size is None:
                specs.append(str(name))
            else:
                width, height = size
                specs.append(f"{name}:{int(width)}x{int(height)}")
        return specs
    return [str(c) for c in cameras]


def _area_weights(source, stored):
    """(stored, source) weights: row o the share of each source pixel in stored pixel o (the
    mean of the source pixels it covers, partly covered ones by their share; enlarging takes
    the pixel it lies in), as crisp record --image-size resamples."""
    weights = np.zeros((stored, source), dtype=np.float32)
    scale = source / stored
    for o in range(stored):
        start, end = o * scale, (o + 1) * scale
        for i in range(int(np.floor(start)), min(source, int(np.ceil(end)))):
            weights[o, i] = max(0.0, min(i + 1, end) - max(i, start))
        if not weights[o].any():
            weights[o, min(source - 1, int(start))] = 1.0
        weights[o] /= weights[o].sum()
    return weights


class AreaResize:
    """Resamples (H, W, 3) uint8 images to size (width, height) by area averaging."""

    def __init__(self, source_resolution, size):
        self.size = (int(size[0]), int(size[1]))
        if min(self.size) < 1:
            raise ValueError(f"image_size must be (width, height) of at least 1 pixel, "
                             f"got {size!r}")
        self._columns = _area_weights(int(source_resolution[0]), self.size[0])
        self._rows = _area_weights(int(source_resolution[1]), self.size[1])

    def __call__(self, image):
        height, width = image.shape[:2]
        rows = self._rows @ image.reshape(height, width * 3).astype(np.float32)
        rows = rows.reshape(self.size[1], width, 3)
        out = np.tensordot(self._columns, rows, axes=([1], [1])).transpose(1, 0, 2)
        return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def image_space(shape, spaces):
    """Box(0, 255, shape (H, W, 3), uint8) for a camera's images."""
    return spaces.Box(0, 255, shape=tuple(shape), dtype=np.uint8)
