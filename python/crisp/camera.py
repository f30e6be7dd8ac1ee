"""A camera's newest image, in the manner of crisp_py's Camera: current_image (the newest
frame, (height, width, 3) uint8 RGB, rows from the top), timestamp (the robot's time of the
state it shows, s) and wait_until_ready().

A crisp.SimRobot made with cameras=... renders its simulator's cameras (sim.cameras, and
robot.cameras of sim.connect()) from the loop's newest state, off the 1 kHz thread, when
read: a frame stands for 1/fps of the robot's time, as a camera at that rate would deliver,
and nothing is rendered that nobody reads. The environments take them by name (CartesianEnv(robot, cameras=["wrist"])).
"""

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

    def __init__(self, name, resolution, fps, read):
        self.name = str(name)
        self.resolution = (int(resolution[0]), int(resolution[1]))
        self.fps = float(fps)
        self._read = read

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
