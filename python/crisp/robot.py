"""The client of a robot run by `crisp run --dds` (or crisp.SimRobot), in the manner of
the original crisp_py: read the arm's state, send targets, move with interpolation; its
gripper, if it has one, as robot.gripper (gripper.py)."""

import json
import os
import time

import numpy as np

from . import _crisp
from . import rotations
from ._checks import positive, unit_quaternion, vector
from .camera import WireCamera, wire_camera_specs
from .gripper import Gripper


class RobotNotReadyError(TimeoutError):
    """No robot answered on the namespace and domain within the timeout."""


class ParameterError(ValueError):
    """The robot refused a parameter change (load_parameters, switch_preset,
    set_parameters): the reason names the file, line and key or the limit; the robot keeps
    its running parameters and goes on."""


class Pose:
    """An end-effector pose: position (m, base frame) and orientation (quaternion x, y, z, w)."""

    __slots__ = ("position", "orientation")

    def __init__(self, position, orientation=(0.0, 0.0, 0.0, 1.0)):
        self.position = vector(position, 3, "position")
        self.orientation = unit_quaternion(orientation, "orientation")

    def copy(self):
        return Pose(self.position, self.orientation)

    def as_array(self):
        """(x, y, z, qx, qy, qz, qw)."""
        return np.concatenate([self.position, self.orientation])

    @classmethod
    def from_array(cls, values):
        values = vector(values, 7, "pose")
        return cls(values[:3], values[3:])

    def distance(self, other):
        """(position distance in m, rotation angle in rad) to another pose."""
        return (float(np.linalg.norm(self.position - other.position)),
                rotations.angle_between(self.orientation, other.orientation))

    def __repr__(self):
        p = ", ".join(f"{v:.4f}" for v in self.position)
        q = ", ".join(f"{v:.4f}" for v in self.orientation)
        return f"Pose(position=[{p}], orientation=[{q}])"


def _target_pose(pose, position, orientation, current, name):
    """The pose a set_target/move_to call means: a Pose, or a position (and orientation) with
    whatever is not given kept from `current`."""
    if pose is not None:
        if position is not None or orientation is not None:
            raise ValueError(f"{name}: give a pose, or position/orientation, not both")
        if isinstance(pose, Pose):
            return pose.copy()
        try:
            array = np.asarray(pose, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: pose must be a crisp.Pose or numbers, "
                             f"got {pose!r}") from None
        if array.shape == (3,):
            return Pose(vector(array, 3, f"{name}: position"), current().orientation)
        if array.shape == (7,):
            return Pose(vector(array[:3], 3, f"{name}: position"),
                        unit_quaternion(array[3:], f"{name}: orientation"))
        raise ValueError(f"{name}: pose must be a crisp.Pose, a position of shape (3,) or "
                         f"(x, y, z, qx, qy, qz, qw) of shape (7,), got shape {array.shape}")
    if position is None and orientation is None:
        raise ValueError(f"{name}: give a pose, a position or an orientation")
    base = current() if position is None or orientation is None else None
    return Pose(vector(position, 3, f"{name}: position") if position is not None else base.position,
                unit_quaternion(orientation, f"{name}: orientation") if orientation is not None
                else base.orientation)


# As the loop's (loop/target_trajectory.hpp): points per chunk, how far after its stamp a
# point may be, how far ahead of the robot's clock a stamp may be.
MAX_TRAJECTORY_POINTS = 64
MAX_TRAJECTORY_HORIZON_S = 60.0
MAX_STAMP_LEAD_S = 1.0
# A stamp further than this from the robot's clock is on another clock (the bridge's rule for
# single targets): a sim.time or time.monotonic() value given for robot.time.
_USABLE_STAMP_S = 10.0


def _trajectory_times(count, times, dt, name):
    """The points' times (s after the stamp) from exactly one of times (count increasing
    values) and dt (point i at i * dt, as the JSON lines' "dt"); the checks and wording of
    the loop's trajectoryProblem, so that a chunk refused here names the same field."""
    if (times is None) == (dt is None):
        raise ValueError(f"{name}: give exactly one of times (one per point) and dt, "
                         f"got {'both' if times is not None else 'neither'}")
    if dt is not None:
        dt = positive(dt, f"{name}: dt")
        return dt * np.arange(count, dtype=np.float64)
    try:
        times = np.asarray(times, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: times must be {count} numbers, got {times!r}") from None
    if times.shape != (count,):
        raise ValueError(f"{name}: times must have shape ({count},), one per point, got shape "
                         f"{times.shape}")
    for i, t in enumerate(times):
        if not np.isfinite(t):
            raise ValueError(f"{name}: points[{i}].t: {t} is not a finite time")
        if t < 0:
            raise ValueError(f"{name}: points[{i}].t: {t:g} s is before the stamp (times count "
                             f"from it, >= 0)")
        if t > MAX_TRAJECTORY_HORIZON_S:
            raise ValueError(f"{name}: points[{i}].t: {t:g} s is beyond "
                             f"{MAX_TRAJECTORY_HORIZON_S:g} s after the stamp")
        if i > 0 and not t > times[i - 1]:
            raise ValueError(f"{name}: points[{i}].t: {t:g} s is not after the previous point's "
                             f"{times[i - 1]:g} s (times must increase)")
    return times.copy()


def _point_rows(values, width, name, what):
    """values as a float64 (H, width) array with 1 <= H <= MAX_TRAJECTORY_POINTS, each row
    finite (ValueError naming points[i])."""
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {what} must be numbers of shape (H, {width}), got "
                         f"{values!r}") from None
    if array.ndim != 2 or array.shape[1] not in np.atleast_1d(width):
        raise ValueError(f"{name}: {what} must have shape (H, {width}), got shape {array.shape}")
    if array.shape[0] == 0:
        raise ValueError(f"{name}: points: a trajectory needs at least one point")
    if array.shape[0] > MAX_TRAJECTORY_POINTS:
        raise ValueError(f"{name}: points: {array.shape[0]} points, at most "
                         f"{MAX_TRAJECTORY_POINTS} fit a trajectory (send the rest in the next "
                         f"one)")
    for i, row in enumerate(array):
        if not np.all(np.isfinite(row)):
            raise ValueError(f"{name}: points[{i}]: {row.tolist()} is not finite (NaN or inf)")
    return array.copy()


class Robot:
    """A robot arm behind `crisp run --dds --namespace NS --domain N`.

    Targets are published at once and then repeated at `repeat_rate` Hz until shutdown(),
    as the original's timers do, so that the robot's watchdog (which holds the measured
    pose when a target is silent for 0.5 s) keeps them. The state properties hold the
    newest values received; they raise RuntimeError before the robot has answered. A robot
    with a gripper has it as robot.gripper (crisp.Gripper); else robot.gripper is None.
    robot.cameras: {name: crisp.Camera}, the robot's cameras a client reads: the ROS 2
    camera drivers' streams given as cameras=... (a SimRobot's connect() gives its simulated
    ones; empty otherwise).
    """

    def __init__(self, namespace="", domain=0, *, interface="", repeat_rate=50.0,
                 home_config=None, joint_limits=None, robot=None, topics=None, cameras=None,
                 camera_fps=None):
        """namespace, domain: as given to `crisp run --dds`. interface: empty for loopback
        only (the default of crisp run), else the network interface. topics: the robot
        preset's target topic names where its topics.* keys rename them, e.g.
        {"target_pose": "my_pose"} (keys target_pose, target_joint, target_wrench,
        target_stiffness; a name starting with '/' is absolute). home_config: the joint
        configuration home() goes to (default: the robot's preset if `robot` names one, else
        the configuration seen when the client first connected). joint_limits: (lower, upper)
        arrays, known from `robot` (e.g. "fr3") if given.

        cameras: camera drivers on DDS (same domain, namespace and interface), as
        "NAME[:WIDTHxHEIGHT][=TOPIC]" strings, e.g. ["wrist", "front:224x224"]: each read
        from TOPIC (sensor_msgs/Image; default camera/NAME/color/image_rect_raw under the
        namespace, as the RealSense driver and `crisp run --dds --camera NAME` publish it)
        and TOPIC/compressed (sensor_msgs/CompressedImage, JPEG or PNG), best effort, by one
        thread that keeps each camera's newest frame, resized to WIDTHxHEIGHT if given (else
        the first frame's size): robot.cameras[NAME], a crisp.WireCamera, whose timestamp is
        the header stamp (on robot.time's clock). A wrong spec raises ValueError naming it.
        camera_fps: the cameras' frame rate (a number, or {name: fps}) where known; else
        each camera's fps is measured from its arrivals."""
        self.namespace = str(namespace)
        self.domain = int(domain)
        if repeat_rate < 0 or not np.isfinite(repeat_rate):
            raise ValueError(f"repeat_rate must be >= 0 Hz (0: no repeats), got {repeat_rate!r}")
        # The cameras' specs first: a wrong one is refused before anything connects.
        specs = wire_camera_specs(cameras)
        if isinstance(camera_fps, dict):
            unknown = sorted(set(camera_fps) - {spec[0] for spec in specs})
            if unknown:
                raise ValueError(f"camera_fps: no camera {unknown[0]!r} in cameras= (its "
                                 f"cameras: {', '.join(s[0] for s in specs) or 'none'})")
        fps = {}
        for name, *_ in specs:
            given = camera_fps.get(name) if isinstance(camera_fps, dict) else camera_fps
            fps[name] = None if given is None else positive(given, f"camera_fps of {name}")
        self._info = _crisp.robot_info(robot) if robot is not None else None
        self._client = _crisp.Client(self.namespace, self.domain, str(interface),
                                     float(repeat_rate), dict(topics or {}))
        self._home_config = None if home_config is None else np.asarray(home_config, np.float64)
        if self._home_config is None and self._info is not None:
            self._home_config = np.asarray(self._info["home"])
        self.joint_limits = None
        if joint_limits is not None:
            self.joint_limits = (np.asarray(joint_limits[0], np.float64),
                                 np.asarray(joint_limits[1], np.float64))
        elif self._info is not None:
            self.joint_limits = (np.asarray(self._info["lower"]), np.asarray(self._info["upper"]))
        self._home_pose = None
        self._target_pose = None
        self._target_joint = None
        self._gripper = None
        self._closed = False
        self._camera_feed = None
        self.cameras = {}
        if specs:
            self._camera_feed = _crisp.WireCameras(self.namespace, self.domain, str(interface),
                                                   specs)
            self.cameras = {name: WireCamera(name, self._camera_feed, i, fps[name])
                            for i, (name, *_) in enumerate(specs)}

    # --- connection -------------------------------------------------------------------

    def _where(self):
        ns = f"namespace '{self.namespace}'" if self.namespace else "no namespace"
        return f"{ns}, domain {self.domain}"

    def is_ready(self):
        return self._client.current_pose() is not None and self._client.joint_states() is not None

    def wait_until_ready(self, timeout=10.0):
        """Waits until the robot reads every target topic and its state has arrived; raises
        RobotNotReadyError (a TimeoutError) after `timeout` seconds. Returns self."""
        self._check_open()
        timeout = positive(timeout, "timeout")
        # In slices, so that Ctrl-C (handled between them) stops the wait.
        deadline = time.monotonic() + timeout
        ready = False
        while not ready:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                break
            ready = self._client.wait_for_robot(min(remaining, 0.2))
        if not ready:
            flags = (f" --namespace {self.namespace}" if self.namespace else "") + \
                f" --domain {self.domain}"
            raise RobotNotReadyError(
                f"no robot answered within {timeout:g} s on {self._where()}: start one with "
                f"`crisp run --robot fr3 --dds{flags}` (same namespace and domain; loopback "
                f"unless --dds-interface), or use crisp.SimRobot()")
        if self._home_pose is None:
            self._home_pose = self.end_effector_pose
            if self._home_config is None:
                self._home_config = self.joint_values
        return self

    def shutdown(self):
        """Stops repeating targets and leaves the robot (which then holds its pose, and its
        gripper its target)."""
        if not self._closed:
            if self._gripper is not None:
                self._gripper.shutdown()
            if self._camera_feed is not None:
                self._camera_feed.stop()
            self._client.close()
            self._closed = True

    close = shutdown

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()

    def __del__(self):
        try:
            self.shutdown()
        except Exception:  # interpreter shutdown: nothing left to tell
            pass

    def _check_open(self):
        if self._closed:
            raise RuntimeError(f"the robot client ({self._where()}) was shut down")

    # --- gripper ------------------------------------------------------------------------

    @property
    def gripper(self):
        """The robot's gripper (a crisp.Gripper on this client's connection), or None when the
        robot has none. Known from discovery once wait_until_ready() has returned (a robot
        with a gripper publishes gripper/joint_states); before that, from the robot's
        description when made with robot="fr3"."""
        if self._gripper is None and not self._closed and self._has_gripper():
            self._gripper = Gripper(robot=self)
        return self._gripper

    def _has_gripper(self):
        if self._client.gripper_state_writers() > 0 or \
                self._client.gripper_state() is not None:
            return True
        if self._client.joint_states() is not None:  # discovered: it has none
            return False
        return self._info is not None and self._info.get("gripper") is not None

    # --- state --------------------------------------------------------------------------

    def _state(self, value, what):
        if value is None:
            raise RuntimeError(f"no {what} received yet from the robot on {self._where()}: "
                               "call wait_until_ready() first")
        return value

    @property
    def end_effector_pose(self):
        position, quaternion, _, _ = self._state(self._client.current_pose(), "current_pose")
        return Pose(position, quaternion)

    @property
    def end_effector_twist(self):
        """(vx, vy, vz, wx, wy, wz) in the base frame."""
        linear, angular, _ = self._state(self._client.current_twist(), "current_twist")
        return np.concatenate([linear, angular])

    @property
    def external_wrench(self):
        """(fx, fy, fz, tx, ty, tz): the wrench on the end effector the robot estimates."""
        force, torque, _ = self._state(self._client.external_wrench(), "external_wrench")
        return np.concatenate([force, torque])

    def _joints(self):
        return self._state(self._client.joint_states(), "joint_states")

    @property
    def joint_names(self):
        return list(self._joints()[0])

    @property
    def joint_values(self):
        return self._joints()[1]

    @property
    def joint_velocities(self):
        return self._joints()[2]

    @property
    def joint_efforts(self):
        return self._joints()[3]

    @property
    def nq(self):
        return len(self._joints()[1])

    @property
    def target_pose(self):
        """The newest pose target this client set (None before the first)."""
        return None if self._target_pose is None else self._target_pose.copy()

    @property
    def target_joint(self):
        return None if self._target_joint is None else self._target_joint.copy()

    @property
    def home_pose(self):
        return None if self._home_pose is None else self._home_pose.copy()

    @property
    def home_config(self):
        return None if self._home_config is None else self._home_config.copy()

    # --- targets ------------------------------------------------------------------------

    def set_target(self, pose=None, *, position=None, orientation=None):
        """Pose target: a crisp.Pose, or position (3,) and/or orientation (x, y, z, w); what
        is not given is kept from the current end-effector pose."""
        self._check_open()
        target = _target_pose(pose, position, orientation, lambda: self.end_effector_pose,
                              "set_target")
        self._publish_pose(target)

    def _publish_pose(self, target):
        if not self._client.set_pose(target.position, target.orientation, ""):
            raise RuntimeError(f"DDS refused the pose target on {self._where()}")
        self._target_pose = target

    def set_target_joint(self, q, velocity=None):
        """Joint target (rad, the robot's joint order); velocity (rad/s) optional."""
        self._check_open()
        n = self.nq if self._client.joint_states() is not None else len(np.atleast_1d(q))
        q = vector(q, n, "set_target_joint: q")
        if self.joint_limits is not None:
            lower, upper = self.joint_limits
            outside = np.flatnonzero((q < lower) | (q > upper))
            if outside.size:
                i = int(outside[0])
                raise ValueError(f"set_target_joint: q[{i}] = {q[i]:.4f} rad is outside the "
                                 f"joint's limits [{lower[i]:.4f}, {upper[i]:.4f}]")
        qd = [] if velocity is None else vector(velocity, n, "set_target_joint: velocity")
        if not self._client.set_joint(q, qd, []):
            raise RuntimeError(f"DDS refused the joint target on {self._where()}")
        self._target_joint = q

    def set_target_wrench(self, force=None, torque=None):
        """Wrench target: force (N) and torque (Nm) in the base frame; a 6-vector as force."""
        self._check_open()
        if force is not None and torque is None and np.size(force) == 6:
            wrench = vector(force, 6, "set_target_wrench: wrench")
            force, torque = wrench[:3], wrench[3:]
        force = np.zeros(3) if force is None else vector(force, 3, "set_target_wrench: force")
        torque = np.zeros(3) if torque is None else vector(torque, 3, "set_target_wrench: torque")
        if not self._client.set_wrench(force, torque, ""):
            raise RuntimeError(f"DDS refused the wrench target on {self._where()}")

    def set_stiffness(self, stiffness):
        """Cartesian stiffness target, as the original's target_stiffness: 6 values (the
        diagonal: x, y, z in N/m, rx, ry, rz in Nm/rad), or a 6x6 matrix (shape (6, 6), or
        36 values row-major) coupling the axes, symmetric (within 1e-6) with its diagonal
        >= 0. The robot caps it by its variable_max_stiffness."""
        self._check_open()
        try:
            array = np.asarray(stiffness, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"set_stiffness: stiffness must be 6 numbers, 36 numbers or a 6x6 "
                             f"array, got {stiffness!r}") from None
        if array.shape == (6, 6):
            array = array.reshape(36)
        if array.shape not in ((6,), (36,)):
            raise ValueError(f"set_stiffness: stiffness must have shape (6,) (the diagonal), "
                             f"(36,) or (6, 6) (a matrix), got shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError(f"set_stiffness: stiffness must be finite, got {array.tolist()}")
        diagonal = array if array.size == 6 else np.diag(array.reshape(6, 6))
        if np.any(diagonal < 0):
            raise ValueError(f"set_stiffness: stiffness must be >= 0 on the diagonal, got "
                             f"{diagonal.tolist()}")
        if array.size == 36:
            matrix = array.reshape(6, 6)
            asymmetry = float(np.max(np.abs(matrix - matrix.T)))
            if asymmetry > 1e-6:
                i, j = np.unravel_index(int(np.argmax(np.abs(matrix - matrix.T))), (6, 6))
                raise ValueError(f"set_stiffness: the 6x6 stiffness must be symmetric (within "
                                 f"1e-6): [{i}, {j}] = {matrix[i, j]:g} but [{j}, {i}] = "
                                 f"{matrix[j, i]:g}")
        if not self._client.set_stiffness(array):
            raise RuntimeError(f"DDS refused the stiffness target on {self._where()}")

    set_target_stiffness = set_stiffness

    # --- action chunks ------------------------------------------------------------------

    @property
    def time(self):
        """The robot's clock (s): the stamp of the newest joint state, which is the time of
        the loop tick it was measured at, on CLOCK_REALTIME (crisp-topics(1)). Read it with an
        observation and give it as the stamp of the chunk computed from that observation:
        set_target_trajectory(poses, dt=0.1, stamp=robot.time) has the robot skip the points
        that passed while the policy ran and the chunk travelled (latency compensation). For
        a crisp.SimRobot too (its client is this class); sim.time is the loop's own seconds,
        not a stamp."""
        return float(self._joints()[4])

    def _check_stamp(self, stamp, name):
        if stamp is None:
            return None
        try:
            stamp = float(stamp)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: stamp must be a time in s (robot.time), got "
                             f"{stamp!r}") from None
        if not np.isfinite(stamp):
            raise ValueError(f"{name}: stamp: {stamp} is not a finite time")
        now = self.time
        if abs(stamp - now) > _USABLE_STAMP_S:
            raise ValueError(f"{name}: stamp: {stamp:.6f} s is not on the robot's clock (robot."
                             f"time is {now:.6f} s): stamp with robot.time as read with the "
                             f"observation, or None for times from the chunk's arrival")
        if stamp > now + MAX_STAMP_LEAD_S:
            raise ValueError(f"{name}: stamp: {stamp:.6f} s is {stamp - now:g} s ahead of the "
                             f"robot's clock (now {now:.6f} s); at most {MAX_STAMP_LEAD_S:g} s "
                             f"ahead is taken (stamp with the time of the observation, on the "
                             f"robot's clock)")
        return stamp

    def _wait_for_chunk_reader(self, which, name, timeout=2.0):
        # A chunk is sent once (not repeated): the robot's reader must have matched first.
        index = 0 if which == "target_pose_path" else 1
        deadline = time.monotonic() + timeout
        while self._client.trajectory_readers()[index] == 0:
            if time.monotonic() > deadline:
                raise RuntimeError(f"{name}: no robot reads {which} on {self._where()} (a crisp "
                                   f"run --dds that takes action chunks, started with "
                                   f"trajectory targets?)")
            time.sleep(0.005)

    def set_target_trajectory(self, poses, times=None, dt=None, stamp=None):
        """Sends an action chunk: end-effector poses the robot follows in time, interpolated
        with continuous position and velocity (crisp-run(1), Trajectories); with the preset's
        crisp.feedforward.enabled the law also takes the interpolated velocity.

        poses: H rows (1 <= H <= 64) of (x, y, z, qx, qy, qz, qw), an (H, 7) array-like or a
        list of crisp.Pose; or (H, 8) with the gripper's value last (normalized, 0 closed to
        1 open, as robot.gripper's) when the robot has a gripper. times: H increasing times
        (s after the stamp) or dt: point i at i * dt; exactly one of them. stamp: robot.time
        as read with the observation the chunk was computed from (points already past when
        it arrives are skipped), or None: the times count from the chunk's arrival.

        A new chunk replaces the rest of the previous one without a jump; after the last
        point the robot holds it (and the watchdog applies as to a held target). Sent once
        on target_pose_path (nav_msgs/Path), not repeated; it replaces the repeated pose of
        set_target. The (H, 8) gripper column cannot ride on nav_msgs/Path: the first row's
        value (the one due now) goes to robot.gripper.set_target as one command; later values
        take effect when the next chunk's first row carries them. ValueError naming the field
        (points[i].t, points[i].pose, stamp, ...) for a bad chunk, before anything is sent."""
        self._check_open()
        name = "set_target_trajectory"
        if isinstance(poses, (list, tuple)) and poses and all(isinstance(p, Pose) for p in poses):
            poses = [p.as_array() for p in poses]
        rows = _point_rows(poses, (7, 8), name, "poses")
        count = rows.shape[0]
        times = _trajectory_times(count, times, dt, name)
        quaternions = rows[:, 3:7]
        norms = np.linalg.norm(quaternions, axis=1)
        for i, norm in enumerate(norms):
            if norm < 1e-6:
                raise ValueError(f"{name}: points[{i}].pose: the orientation is not a rotation "
                                 f"(quaternion {quaternions[i].tolist()} of zero length)")
        quaternions = quaternions / norms[:, None]
        gripper = None
        if rows.shape[1] == 8:
            gripper = self.gripper
            if gripper is None:
                raise ValueError(f"{name}: poses of shape (H, 8) carry a gripper value, but the "
                                 f"robot on {self._where()} has no gripper: give (H, 7)")
            for i, value in enumerate(rows[:, 7]):
                if not 0.0 <= value <= 1.0:
                    raise ValueError(f"{name}: points[{i}].gripper: value {value:g} is outside "
                                     f"[0, 1] (0 closed, 1 open)")
        stamp = self._check_stamp(stamp, name)
        self._wait_for_chunk_reader("target_pose_path", name)
        if not self._client.set_pose_path(rows[:, :3], quaternions, times, stamp, ""):
            raise RuntimeError(f"DDS refused the pose chunk on {self._where()}")
        self._target_pose = Pose(rows[-1, :3], quaternions[-1])
        if gripper is not None:
            gripper.set_target(float(rows[0, 7]))

    def set_joint_trajectory(self, q, times=None, dt=None, stamp=None, qd=None):
        """Sends a joint chunk (target_joint_trajectory, trajectory_msgs/JointTrajectory): q
        an (H, n) array-like of joint positions (rad, the robot's joint order, 1 <= H <= 64),
        qd optional (H, n) velocities (rad/s; without them the reference takes the slope
        through the neighbouring points); times, dt and stamp as set_target_trajectory. It
        replaces the repeated target of set_target_joint. ValueError naming the field
        (points[i].q, points[i].t, ...) for a bad chunk, before anything is sent."""
        self._check_open()
        name = "set_joint_trajectory"
        n = self.nq
        positions = _point_rows(q, n, name, "q")
        count = positions.shape[0]
        times = _trajectory_times(count, times, dt, name)
        velocities = []
        if qd is not None:
            velocities = _point_rows(qd, n, name, "qd")
            if velocities.shape[0] != count:
                raise ValueError(f"{name}: qd has {velocities.shape[0]} rows, q {count}: one "
                                 f"velocity per point")
        if self.joint_limits is not None:
            lower, upper = self.joint_limits
            names = self.joint_names
            for i, row in enumerate(positions):
                outside = np.flatnonzero((row < lower) | (row > upper))
                if outside.size:
                    j = int(outside[0])
                    raise ValueError(f"{name}: points[{i}].q: joint {names[j]} = {row[j]:.6g} is "
                                     f"outside its limits [{lower[j]:.6g}, {upper[j]:.6g}]")
        stamp = self._check_stamp(stamp, name)
        self._wait_for_chunk_reader("target_joint_trajectory", name)
        if not self._client.set_joint_trajectory(positions, velocities, times, stamp, []):
            raise RuntimeError(f"DDS refused the joint chunk on {self._where()}")
        self._target_joint = positions[-1].copy()

    # --- parameters ---------------------------------------------------------------------

    def _parameter_answer(self, result, what, timeout):
        if result is None:
            raise TimeoutError(f"{what}: no answer from the robot on {self._where()} within "
                               f"{timeout:g} s (is it a crisp run --dds of this version, on "
                               f"the same namespace and domain?)")
        if not result["accepted"]:
            raise ParameterError(f"{what} refused: {result['reason']}")
        return result

    def load_parameters(self, path, controller=None, *, joint_prefix=None, timeout=5.0):
        """Applies a parameter file on top of the robot's running parameters, as the
        original's load_param_config(file): what the file names changes, the rest stays.
        Any shape crisp-presets(5) reads: a flat file of dotted keys, a crisp preset or a ROS 2
        parameter file (controller: which controller block of it; joint_prefix: the prefix
        its joint names carry). The robot reads the file (a relative path is made absolute
        here, the robot may run elsewhere), checks it as every run-time change (the preset
        checks and the robot's hard layer) and switches at a tick boundary, bumplessly (its
        torque-rate limit). Raises ParameterError with the reason (file:line: key ...) if it
        refused, the old parameters kept and the robot running; TimeoutError if no answer
        came. Returns the answer: {"request", "accepted", "reason", "running"}."""
        self._check_open()
        path = os.path.abspath(os.fspath(path))
        timeout = positive(timeout, "timeout")
        result = self._client.load_parameters(path, "" if controller is None else str(controller),
                                              "" if joint_prefix is None else str(joint_prefix),
                                              timeout)
        return self._parameter_answer(result, f"load_parameters({path!r})", timeout)

    def switch_preset(self, name, *, timeout=5.0):
        """Switches to one of the robot's shipped presets by name (crisp robots lists them),
        in place of the running parameters, as the original's switch_controller(name) between
        episodes; checked and switched as load_parameters. An unknown name raises
        ParameterError listing the known ones."""
        self._check_open()
        timeout = positive(timeout, "timeout")
        result = self._client.switch_preset(str(name), timeout)
        return self._parameter_answer(result, f"switch_preset({name!r})", timeout)

    def set_parameters(self, parameters=None, *, timeout=5.0, **keys):
        """Sets controller parameters by their preset keys, all or none: a dict such as
        {"task.k_pos_x": 800, "nullspace.stiffness": 5}, or keywords for the keys without
        a dot (set_parameters(max_delta_tau=0.3)). Checked and switched as
        load_parameters."""
        self._check_open()
        values = dict(parameters or {})
        values.update(keys)
        if not values:
            raise ValueError("set_parameters: give at least one parameter")
        try:
            pairs = [(str(k), json.dumps(v.tolist() if isinstance(v, np.ndarray) else v))
                     for k, v in values.items()]
        except (TypeError, ValueError) as error:
            raise ValueError(f"set_parameters: values must be numbers, strings, booleans or "
                             f"lists ({error})") from None
        timeout = positive(timeout, "timeout")
        result = self._client.set_parameters(pairs, timeout)
        return self._parameter_answer(result, "set_parameters", timeout)

    # --- motions ------------------------------------------------------------------------

    def move_to(self, pose=None, *, position=None, orientation=None, speed=0.05,
                angular_speed=0.5, duration=None, rate=50.0):
        """Streams targets from the current target (or pose) to `pose`: the position
        linearly, the orientation by slerp, at `rate` Hz over `duration` seconds (default:
        the longer of distance / speed and angle / angular_speed). Returns when the last
        target is sent; the arm arrives shortly after (see wait_until_reached)."""
        self._check_open()
        goal = _target_pose(pose, position, orientation, lambda: self.end_effector_pose,
                            "move_to")
        rate = positive(rate, "rate")
        start = self._target_pose if self._target_pose is not None else self.end_effector_pose
        distance, angle = start.distance(goal)
        if duration is None:
            duration = max(distance / positive(speed, "speed"),
                           angle / positive(angular_speed, "angular_speed"))
        elif not (np.isfinite(duration) and duration >= 0):
            raise ValueError(f"move_to: duration must be >= 0 s, got {duration!r}")
        steps = max(1, int(np.ceil(duration * rate)))
        begin = time.monotonic()
        for k in range(1, steps + 1):
            fraction = k / steps
            self._publish_pose(Pose(start.position + fraction * (goal.position - start.position),
                                    rotations.slerp(start.orientation, goal.orientation, fraction)))
            # Absolute times: a late step does not delay the rest.
            delay = begin + k / rate - time.monotonic()
            if delay > 0 and k < steps:
                time.sleep(delay)
        self._publish_pose(goal)

    def wait_until_reached(self, tolerance=0.002, angle_tolerance=0.02, timeout=5.0, settle=0.3):
        """Waits until the end effector has stayed within tolerance (m, rad) of the pose
        target for `settle` seconds (an impedance overshoots: passing through is not
        arriving); returns the final (position error, angle error). Raises TimeoutError."""
        if self._target_pose is None:
            raise RuntimeError("wait_until_reached: no pose target set")
        deadline = time.monotonic() + positive(timeout, "timeout")
        inside_since = None
        while True:
            error = self.end_effector_pose.distance(self._target_pose)
            now = time.monotonic()
            if error[0] <= tolerance and error[1] <= angle_tolerance:
                inside_since = now if inside_since is None else inside_since
                if now - inside_since >= settle:
                    return error
            else:
                inside_since = None
            if now > deadline:
                raise TimeoutError(f"the end effector did not settle within {tolerance * 1e3:g} mm "
                                   f"and {angle_tolerance:g} rad of the target in {timeout:g} s "
                                   f"(now {error[0] * 1e3:.1f} mm, {error[1]:.3f} rad)")
            time.sleep(0.01)

    def home(self, duration=None, speed=0.05, joint_speed=0.3, rate=50.0):
        """Back home: the end-effector pose seen at the first connection (by linear and
        slerp interpolation) and the home configuration as the joint target (the nullspace
        target of Cartesian control, the target of joint control), both interpolated over
        the same duration (default: by speed in m/s and joint_speed in rad/s)."""
        self._check_open()
        if self._home_pose is None:
            self.wait_until_ready()
        rate = positive(rate, "rate")
        start_pose = self._target_pose if self._target_pose is not None else self.end_effector_pose
        start_q = self.joint_values if self._target_joint is None else self._target_joint
        goal_q = self._home_config
        distance, angle = start_pose.distance(self._home_pose)
        if duration is None:
            duration = max(distance / positive(speed, "speed"), angle / 0.5,
                           float(np.max(np.abs(goal_q - start_q))) / positive(joint_speed,
                                                                              "joint_speed"))
        steps = max(1, int(np.ceil(duration * rate)))
        begin = time.monotonic()
        for k in range(1, steps + 1):
            fraction = k / steps
            self.set_target_joint(start_q + fraction * (goal_q - start_q))
            self._publish_pose(Pose(
                start_pose.position + fraction * (self._home_pose.position - start_pose.position),
                rotations.slerp(start_pose.orientation, self._home_pose.orientation, fraction)))
            delay = begin + k / rate - time.monotonic()
            if delay > 0 and k < steps:
                time.sleep(delay)
