"""An in-process simulated robot: the MuJoCo plant, the 1 kHz controller loop and the DDS
bridge of `crisp run --dds`, started in this process on a namespace of its own, so that a
crisp.Robot talks to it exactly as to a robot in another process."""

import itertools
import json
import os
from pathlib import Path

from . import _crisp
from .camera import Camera, camera_specs
from .robot import Robot

_instances = itertools.count()


def _installed_data_dir():
    """<prefix>/share/crisp next to an installed package (<prefix>/lib/python3*/*/crisp), when
    neither CRISP_DATA_DIR nor the source tree the module was built from says otherwise."""
    if os.environ.get("CRISP_DATA_DIR"):
        return ""
    candidate = Path(__file__).resolve().parent.parents[3] / "share" / "crisp"
    return str(candidate) if (candidate / "robots").is_dir() else ""


def robot_info(robot="fr3", data_dir=None):
    """A shipped robot's joints, home configuration, joint limits, presets and gripper:
    None, or {"joints", "opening_range" (m, closed and open), "max_speed", "default_speed"
    (m/s of the opening), "force_continuous", "force_peak" (N), "source"}."""
    return _crisp.robot_info(robot, data_dir if data_dir is not None else _installed_data_dir())


class SimRobot:
    """A simulated arm running in this process (real time, 1 kHz).

        with crisp.SimRobot("fr3") as sim:
            robot = sim.connect()
            robot.move_to(position=robot.end_effector_pose.position + [0, 0, -0.05])

    namespace and domain default to ones unique to this process and instance; preset is
    one of the robot's controller presets (default cartesian_impedance; joint_impedance for
    joint targets). A robot with a gripper (the fr3's and the panda's Franka Hand) has it
    simulated too: sim.connect().gripper, and its state in summary()["gripper"].

    cameras: the simulator's cameras to render (the robot preset's, as `crisp info` lists
    them): names, "NAME:WIDTHxHEIGHT" strings or a dict {name: (width, height) or None for
    the preset's size}, e.g. cameras=["wrist", "front:224x224"]. Each is rendered from the
    loop's newest state (off the 1 kHz thread) when read, at most at its preset fps, and
    read as a crisp.Camera: sim.cameras[name], and robot.cameras of sim.connect(). An unknown camera is
    a ValueError naming those the robot has.
    """

    def __init__(self, robot="fr3", preset=None, *, namespace=None, domain=None, scene="none",
                 payload=0.0, plant_friction=True, pose_rate=500.0, joint_rate=1000.0,
                 data_dir=None, quiet=False, cameras=None):
        instance = next(_instances)
        self.namespace = namespace if namespace is not None else \
            f"crisp_sim_{os.getpid()}_{instance}"
        # Away from the domains the C++ tests pick (1 + (pid * 7 + k) % 200 for small k).
        self.domain = int(domain) if domain is not None else \
            1 + (os.getpid() * 13 + 101 + instance) % 200
        self._native = _crisp.SimRobot(
            robot, preset or "", self.namespace, self.domain, 1000.0, float(pose_rate),
            float(joint_rate), scene, float(payload), bool(plant_friction),
            data_dir if data_dir is not None else _installed_data_dir(), not quiet,
            camera_specs(cameras))
        self.info = self._native.info
        native = self._native
        self.cameras = {
            c["name"]: Camera(c["name"], (c["width"], c["height"]), c["fps"],
                              lambda i=i: native.camera_frame(i),
                              clock=lambda: native.time)
            for i, c in enumerate(native.cameras)}
        self._native.start()

    def connect(self, timeout=10.0, **options):
        """A crisp.Robot on this simulation, ready (wait_until_ready done), its cameras
        (robot.cameras) this simulation's."""
        options.setdefault("home_config", self.info["home"])
        options.setdefault("joint_limits", (self.info["lower"], self.info["upper"]))
        robot = Robot(self.namespace, self.domain, **options).wait_until_ready(timeout)
        robot.cameras = dict(self.cameras)
        return robot

    @property
    def running(self):
        return self._native.running

    @property
    def faulted(self):
        """The loop is in its safe state (reasons in summary() after stop())."""
        return self._native.faulted

    @property
    def time(self):
        """Simulated seconds since start."""
        return self._native.time

    def summary(self):
        """Ticks, time, the gripper's state (opening_m, force_n, grasp, target_m) if the robot
        has one, and after stop() the faults and the DDS bridge's statistics."""
        return json.loads(self._native.summary())

    def stop(self):
        self._native.stop()

    close = stop

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def start_sim(robot="fr3", preset=None, timeout=10.0, **options):
    """(sim, robot): a SimRobot and a ready crisp.Robot client on it."""
    sim = SimRobot(robot, preset, **options)
    try:
        return sim, sim.connect(timeout)
    except BaseException:
        sim.stop()
        raise
