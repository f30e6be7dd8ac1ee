"""Gymnasium-style environments on a crisp.Robot: Cartesian pose actions (relative or
absolute, clipped to a workspace box) and joint actions, Dict observations, a fixed control
frequency (30 Hz by default). They subclass gymnasium.Env and use gymnasium.spaces when
gymnasium is importable, and crisp.spaces (numpy alone) otherwise; the contract is the same.

Observations: joint_positions (n), joint_velocities (n), ee_pose (x, y, z, qx, qy, qz, qw),
target (the pose target, 7, or the joint target, n) and external_wrench (fx..tz); with a
gripper also gripper (its normalized value, 0 closed to 1 open, shape (1,)) and
gripper_grasp (the verdict's code in crisp.GRASP_STATES: 0 none, 1 moving, 2 reached,
3 held, 4 lost). With cameras=[...] (names of robot.cameras, or crisp.Camera objects; a
crisp.SimRobot(cameras=...) gives its robot those), also images: {name: the camera's newest
image}, each in Box(0, 255, (H, W, 3), uint8), and env.image_timestamps {name: the robot's
time of the state it shows}. image_size=(width, height): every image resampled to the
policy's size by area averaging (as crisp record --image-size), whatever the camera gives.

Actions: the arm's, and with a gripper one more value, last, whose meaning gripper_mode
says (as crisp_gym's gripper modes): "absolute" (the target value, 0 closed to 1 open),
"binary" (open at or above gripper_threshold, default 0.5, else close) or "delta" (a step of
the target value, within +-gripper_max_delta, the target kept within [0, 1]). The mode and
the action's layout are in env.metadata["gripper_mode"] and env.metadata["action_layout"].
A robot without a gripper (robot.gripper None) keeps the arm's spaces alone.
"""

import time

import numpy as np

from . import rotations
from .camera import AreaResize, Camera, image_space
from ._checks import positive, vector
from .gripper import GRASP_STATES
from .robot import Pose

try:
    import gymnasium as _gymnasium
    from gymnasium import spaces
    _EnvBase = _gymnasium.Env
    HAVE_GYMNASIUM = True
except ImportError:
    from . import spaces
    HAVE_GYMNASIUM = False

    class _EnvBase:
        """What crisp's environments use of gymnasium.Env: np_random seeded by reset()."""

        metadata = {"render_modes": []}
        render_mode = None
        _np_random = None

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random = np.random.default_rng(seed)

        def close(self):
            pass

        @property
        def unwrapped(self):
            return self

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.close()


# Observed joints may pass a limit by the loop's fault margin (0.05 rad) before it faults.
_JOINT_OBSERVATION_MARGIN = 0.1

GRIPPER_MODES = ("absolute", "binary", "delta")


class _RobotEnv(_EnvBase):
    def __init__(self, robot, *, control_frequency=30.0, max_episode_steps=300, reward_fn=None,
                 termination_fn=None, reset_noise=0.0, ready_timeout=10.0, gripper_mode=None,
                 gripper_threshold=0.5, gripper_max_delta=0.1, cameras=None, image_size=None):
        self.robot = robot
        self.control_frequency = positive(control_frequency, "control_frequency")
        if max_episode_steps is not None and int(max_episode_steps) < 1:
            raise ValueError(f"max_episode_steps must be >= 1 or None, got {max_episode_steps!r}")
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.reward_fn = reward_fn
        self.termination_fn = termination_fn
        if not (np.isfinite(reset_noise) and reset_noise >= 0):
            raise ValueError(f"reset_noise must be >= 0, got {reset_noise!r}")
        self.reset_noise = float(reset_noise)
        self.robot.wait_until_ready(ready_timeout)
        self.nq = len(robot.joint_values)
        self._setup_gripper(gripper_mode, gripper_threshold, gripper_max_delta, ready_timeout)
        self._setup_cameras(cameras, image_size, ready_timeout)
        self._steps = 0
        self._next_step_time = None
        self._started = False

    # Subclasses: _target_observation(), _apply(action) -> (clipped: bool), _reset_target(rng),
    # then _finish_spaces(arm action space, target space, arm action names).

    def _setup_gripper(self, mode, threshold, max_delta, ready_timeout):
        gripper = getattr(self.robot, "gripper", None)
        if mode is not None and mode != "none" and mode not in GRIPPER_MODES:
            raise ValueError(f"gripper_mode must be one of {', '.join(GRIPPER_MODES)} or 'none', "
                             f"got {mode!r}")
        if gripper is None and mode not in (None, "none"):
            raise ValueError(f"gripper_mode={mode!r}: the robot has no gripper")
        self.gripper = None if mode == "none" else gripper
        self.gripper_mode = None if self.gripper is None else (mode or "absolute")
        if not (np.isfinite(threshold) and 0.0 <= threshold <= 1.0):
            raise ValueError(f"gripper_threshold must be within [0, 1], got {threshold!r}")
        if not (np.isfinite(max_delta) and 0.0 < max_delta <= 1.0):
            raise ValueError(f"gripper_max_delta must be within (0, 1], got {max_delta!r}")
        self.gripper_threshold = float(threshold)
        self.gripper_max_delta = float(max_delta)
        self._gripper_target = 1.0
        if self.gripper is not None:
            self.gripper.wait_until_ready(ready_timeout)

    def _setup_cameras(self, cameras, image_size, ready_timeout):
        """self.cameras {name: Camera}: the cameras= given, names looked up in robot.cameras;
        each waited for until it has an image; with image_size, its resampler."""
        available = getattr(self.robot, "cameras", None) or {}
        chosen = {}
        for camera in ([] if cameras is None else [cameras] if isinstance(cameras, str)
                       else cameras):
            if not isinstance(camera, Camera):
                if camera not in available:
                    raise ValueError(f"cameras: the robot has no camera {camera!r} (its cameras: "
                                     f"{', '.join(available) or 'none'})")
                camera = available[camera]
            if camera.name in chosen:
                raise ValueError(f"cameras: camera {camera.name!r} is chosen twice")
            chosen[camera.name] = camera
        self.cameras = chosen
        self.image_timestamps = {}
        if image_size is not None and not chosen:
            raise ValueError("image_size needs cameras=[...] (the images it sizes)")
        # First the images: a wire camera's size may be its first frame's.
        for camera in chosen.values():
            camera.wait_until_ready(ready_timeout)
        self._resize = {name: AreaResize(camera.resolution, image_size)
                        for name, camera in chosen.items()} if image_size is not None else {}

    def _image_shape(self, name):
        """(H, W, 3) of camera name's observed images: image_size's, else the camera's."""
        resize = self._resize.get(name)
        return (resize.size[1], resize.size[0], 3) if resize else self.cameras[name].shape

    def _finish_spaces(self, arm_space, target_space, arm_names):
        """action_space (the arm's, and the gripper's value last), observation_space and
        metadata."""
        self.arm_action_size = arm_space.shape[0]
        layout = list(arm_names)
        if self.gripper is None:
            self.action_space = arm_space
        else:
            if self.gripper_mode == "delta":
                low, high = -self.gripper_max_delta, self.gripper_max_delta
            else:
                low, high = 0.0, 1.0
            self.action_space = spaces.Box(np.append(arm_space.low, low),
                                           np.append(arm_space.high, high), dtype=np.float64)
            layout.append(f"gripper ({self.gripper_mode})")
        self.observation_space = self._observation_space(target_space)
        self.metadata = dict(getattr(type(self), "metadata", None) or {},
                             gripper_mode=self.gripper_mode,
                             action_layout=layout)

    def _gripper_value(self, action):
        """The gripper target an action's last value means in gripper_mode."""
        if self.gripper_mode == "binary":
            return 1.0 if action >= self.gripper_threshold else 0.0
        if self.gripper_mode == "delta":
            return float(np.clip(self._gripper_target + action, 0.0, 1.0))
        return float(np.clip(action, 0.0, 1.0))

    def _send_gripper(self, value):
        self._gripper_target = float(value)
        self.gripper.set_target(self._gripper_target)

    def _observation_space(self, target_space):
        inf = np.inf
        if getattr(self.robot, "joint_limits", None) is not None:
            lower = np.asarray(self.robot.joint_limits[0]) - _JOINT_OBSERVATION_MARGIN
            upper = np.asarray(self.robot.joint_limits[1]) + _JOINT_OBSERVATION_MARGIN
        else:
            lower, upper = np.full(self.nq, -inf), np.full(self.nq, inf)
        pose_low = np.array([-inf, -inf, -inf, -1, -1, -1, -1], dtype=np.float64)
        observations = {
            "joint_positions": spaces.Box(lower, upper, dtype=np.float64),
            "joint_velocities": spaces.Box(-inf, inf, shape=(self.nq,), dtype=np.float64),
            "ee_pose": spaces.Box(pose_low, -pose_low, dtype=np.float64),
            "target": target_space,
            "external_wrench": spaces.Box(-inf, inf, shape=(6,), dtype=np.float64),
        }
        if self.gripper is not None:
            observations["gripper"] = spaces.Box(0.0, 1.0, shape=(1,), dtype=np.float64)
            observations["gripper_grasp"] = spaces.Discrete(len(GRASP_STATES))
        if self.cameras:
            observations["images"] = spaces.Dict(
                {name: image_space(self._image_shape(name), spaces) for name in self.cameras})
        return spaces.Dict(observations)

    def _observation(self):
        # The robot's clock at this observation: the stamp of the chunk computed from it.
        self.observation_time = getattr(self.robot, "time", None)
        pose = self.robot.end_effector_pose
        observation = {
            "joint_positions": np.asarray(self.robot.joint_values, dtype=np.float64).copy(),
            "joint_velocities": np.asarray(self.robot.joint_velocities, dtype=np.float64).copy(),
            "ee_pose": np.concatenate([pose.position, pose.orientation]),
            "target": self._target_observation(),
            "external_wrench": np.asarray(self.robot.external_wrench, dtype=np.float64).copy(),
        }
        if self.gripper is not None:
            observation["gripper"] = np.array([self.gripper.value], dtype=np.float64)
            observation["gripper_grasp"] = np.int64(self.gripper.grasp_code)
        if self.cameras:
            observation["images"] = {}
            for name, camera in self.cameras.items():
                image, stamp, _ = camera.latest()
                resize = self._resize.get(name)
                observation["images"][name] = resize(image) if resize else image
                self.image_timestamps[name] = stamp
        return observation

    def _wait_for_next_step(self):
        # Absolute step times: a slow step shortens the next wait instead of shifting all.
        now = time.monotonic()
        period = 1.0 / self.control_frequency
        if self._next_step_time is None or self._next_step_time < now - period:
            self._next_step_time = now
        self._next_step_time += 1.0 / self.control_frequency
        delay = self._next_step_time - time.monotonic()
        if delay > 0:
            time.sleep(delay)

    def reset(self, *, seed=None, options=None):
        """Back home (the robot's home()), then, with reset_noise > 0 or options["target"], to
        a target near it; the gripper (if any) opens, or goes to options["gripper"] (a value,
        0 closed to 1 open); returns (observation, info)."""
        super().reset(seed=seed)
        options = options or {}
        self.robot.home()
        info = {"reset_target": self._reset_target(self.np_random, options.get("target"))}
        if self.gripper is not None:
            value = float(options.get("gripper", 1.0))
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"options['gripper'] must be within [0, 1], got {value!r}")
            self._send_gripper(value)
            info["gripper_target"] = self._gripper_target
        self._steps = 0
        self._next_step_time = None
        self._started = True
        self._wait_for_next_step()
        observation = self._observation()
        info["steps"] = 0
        return observation, info

    def step(self, action):
        if not self._started:
            raise RuntimeError("step() before reset(): call reset() first")
        if len(self.action_space.shape) == 2:  # a chunk (CartesianEnv's action_mode "chunk")
            action = self._chunk_action(action)
            in_space = self.action_space.contains(action)
            action = np.clip(action, self.action_space.low, self.action_space.high)
            clipped = self._apply_chunk(action)
        else:
            action = vector(action, self.action_space.shape[0], "action")
            in_space = self.action_space.contains(action)
            action = np.clip(action, self.action_space.low, self.action_space.high)
            clipped = self._apply(action[:self.arm_action_size])
            if self.gripper is not None:
                self._send_gripper(self._gripper_value(float(action[-1])))
        self._steps += 1
        self._wait_for_next_step()
        observation = self._observation()
        info = {"steps": self._steps, "action_clipped": not in_space, "target_clipped": clipped}
        if self.gripper is not None:
            info["gripper_target"] = self._gripper_target
        reward = float(self.reward_fn(observation, action, info)) if self.reward_fn else 0.0
        terminated = bool(self.termination_fn(observation, info)) if self.termination_fn else False
        truncated = self.max_episode_steps is not None and self._steps >= self.max_episode_steps
        return observation, reward, terminated, bool(truncated), info


class CartesianEnv(_RobotEnv):
    """End-effector pose actions.

    action_mode "relative" (default): (dx, dy, dz, rx, ry, rz), a step of the pose target by a
    translation (m) and a rotation vector (rad), both in the base frame, each within
    +-max_position_step / +-max_rotation_step. "absolute": (x, y, z, rx, ry, rz), the target
    position and orientation as a rotation vector. The target's position is clipped to the
    workspace box (default: the home position +- workspace_half_extent). With a gripper, a 7th
    value last: the gripper's, as gripper_mode says (module docstring), so the action space is
    a Box of shape (7,).

    action_mode "chunk": an action chunk, as diffusion policies and VLAs give, of chunk_size
    rows (default 16) of absolute poses (x, y, z, qx, qy, qz, qw), a Box of shape (H, 7); with
    a gripper (H, 8), its value last in each row (normalized, 0 closed to 1 open; gripper_mode
    does not apply). Row i is the target i + 1 control periods (1 / control_frequency) after
    the observation the chunk was computed from; step() sends it with
    robot.set_target_trajectory, stamped with that observation's time on the robot's clock
    (env.observation_time, robot.time when the last observation was taken), so the robot
    skips what passed while the policy ran and interpolates the rest; the next step's chunk
    replaces what is left of it. Positions are clipped to the workspace, quaternions
    normalized; the chunk's gripper value due first is the one sent (robot.py,
    set_target_trajectory). The target observation is the chunk's last pose.
    """

    def __init__(self, robot, *, action_mode="relative", workspace=None,
                 workspace_half_extent=(0.2, 0.2, 0.2), max_position_step=0.02,
                 max_rotation_step=0.1, chunk_size=16, **options):
        if action_mode not in ("relative", "absolute", "chunk"):
            raise ValueError(f"action_mode must be 'relative', 'absolute' or 'chunk', got "
                             f"{action_mode!r}")
        if not 1 <= int(chunk_size) <= 64 or int(chunk_size) != chunk_size:
            raise ValueError(f"chunk_size must be an integer within [1, 64] (the robot's "
                             f"trajectory capacity), got {chunk_size!r}")
        self.chunk_size = int(chunk_size)
        super().__init__(robot, **options)
        self.action_mode = action_mode
        home = robot.home_pose if robot.home_pose is not None else robot.end_effector_pose
        self.home_pose = home
        if workspace is None:
            half = vector(workspace_half_extent, 3, "workspace_half_extent")
            workspace = (home.position - half, home.position + half)
        low = vector(workspace[0], 3, "workspace low")
        high = vector(workspace[1], 3, "workspace high")
        if np.any(low > high):
            raise ValueError(f"workspace: low {low} must be <= high {high}")
        self.workspace = spaces.Box(low, high, dtype=np.float64)
        if action_mode == "chunk":
            self._finish_chunk_spaces(low, high)
            self._target = home.copy()
            return
        if action_mode == "relative":
            step = np.array([max_position_step] * 3 + [max_rotation_step] * 3, dtype=np.float64)
            arm_space = spaces.Box(-step, step, dtype=np.float64)
            names = ["dx", "dy", "dz", "rx", "ry", "rz"]
        else:
            arm_space = spaces.Box(np.concatenate([low, [-np.pi] * 3]),
                                   np.concatenate([high, [np.pi] * 3]), dtype=np.float64)
            names = ["x", "y", "z", "rx", "ry", "rz"]
        pose_low = np.concatenate([low, [-1.0] * 4])
        pose_high = np.concatenate([high, [1.0] * 4])
        self._finish_spaces(arm_space, spaces.Box(pose_low, pose_high, dtype=np.float64), names)
        self._target = home.copy()

    def _target_observation(self):
        return self._target.as_array()

    def _finish_chunk_spaces(self, low, high):
        row_low = np.concatenate([low, [-1.0] * 4])
        row_high = np.concatenate([high, [1.0] * 4])
        layout = ["x", "y", "z", "qx", "qy", "qz", "qw"]
        if self.gripper is not None:
            row_low, row_high = np.append(row_low, 0.0), np.append(row_high, 1.0)
            layout.append("gripper (absolute)")
        self.arm_action_size = 7
        self.action_space = spaces.Box(np.tile(row_low, (self.chunk_size, 1)),
                                       np.tile(row_high, (self.chunk_size, 1)), dtype=np.float64)
        self.observation_space = self._observation_space(
            spaces.Box(row_low[:7], row_high[:7], dtype=np.float64))
        self.metadata = dict(getattr(type(self), "metadata", None) or {},
                             gripper_mode=self.gripper_mode, action_layout=layout,
                             chunk_size=self.chunk_size,
                             chunk_dt=1.0 / self.control_frequency)

    def _chunk_action(self, action):
        shape = self.action_space.shape
        try:
            chunk = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"action: a chunk of shape {shape} numbers, got {action!r}") from None
        if chunk.shape != shape:
            raise ValueError(f"action: a chunk must have shape {shape} ({shape[0]} rows of "
                             f"{', '.join(self.metadata['action_layout'])}), got shape "
                             f"{chunk.shape}")
        if not np.all(np.isfinite(chunk)):
            raise ValueError("action: the chunk must be finite (NaN or inf in it)")
        return chunk.copy()

    def _apply_chunk(self, chunk):
        """Sends the (clipped) chunk stamped with the last observation's time; True if a
        position was clipped to the workspace."""
        positions = np.clip(chunk[:, :3], self.workspace.low, self.workspace.high)
        clipped = bool(np.any(positions != chunk[:, :3]))
        rows = chunk.copy()
        rows[:, :3] = positions
        dt = 1.0 / self.control_frequency
        times = dt * np.arange(1, rows.shape[0] + 1)
        self.robot.set_target_trajectory(rows, times=times, stamp=self.observation_time)
        self._target = Pose(rows[-1, :3], rows[-1, 3:7])
        if self.gripper is not None:
            self._gripper_target = float(rows[0, 7])
        return clipped

    def _send(self, position, orientation):
        clipped_position = np.clip(position, self.workspace.low, self.workspace.high)
        self._target = Pose(clipped_position, orientation)
        self.robot.set_target(self._target)
        return bool(np.any(clipped_position != position))

    def _reset_target(self, rng, target):
        if target is not None:
            pose = target if isinstance(target, Pose) else Pose.from_array(target)
            self._send(pose.position, pose.orientation)
        else:
            noise = rng.uniform(-self.reset_noise, self.reset_noise, size=3)
            self._send(self.home_pose.position + noise, self.home_pose.orientation)
        return self._target.as_array()

    def _apply(self, action):
        if self.action_mode == "relative":
            position = self._target.position + action[:3]
            orientation = rotations.multiply(rotations.from_rotation_vector(action[3:]),
                                             self._target.orientation)
        else:
            position = action[:3]
            orientation = rotations.from_rotation_vector(action[3:])
        return self._send(position, orientation)


class JointEnv(_RobotEnv):
    """Joint position actions (rad, the robot's joint order), for a robot under joint control
    (e.g. crisp run --preset joint_impedance).

    action_mode "absolute" (default): the joint target, within the joint limits (needed:
    robot.joint_limits or joint_limits=(lower, upper)). "relative": a step of the joint target
    within +-max_joint_step. The target is clipped to the joint limits when they are known.
    With a gripper, one more value last: the gripper's, as gripper_mode says (module
    docstring), so the action space of a 7-joint arm is a Box of shape (8,).
    """

    def __init__(self, robot, *, action_mode="absolute", joint_limits=None, max_joint_step=0.05,
                 **options):
        if action_mode not in ("relative", "absolute"):
            raise ValueError(f"action_mode must be 'relative' or 'absolute', got {action_mode!r}")
        super().__init__(robot, **options)
        self.action_mode = action_mode
        limits = joint_limits if joint_limits is not None else getattr(robot, "joint_limits", None)
        if limits is None and action_mode == "absolute":
            raise ValueError("JointEnv(action_mode='absolute') needs joint limits: give "
                             "joint_limits=(lower, upper) or a robot that knows them "
                             "(crisp.Robot(robot='fr3'), crisp.SimRobot().connect())")
        n = self.nq
        if limits is None:
            self.joint_low, self.joint_high = np.full(n, -np.inf), np.full(n, np.inf)
        else:
            self.joint_low = vector(limits[0], n, "joint_limits lower")
            self.joint_high = vector(limits[1], n, "joint_limits upper")
        if action_mode == "absolute":
            arm_space = spaces.Box(self.joint_low, self.joint_high, dtype=np.float64)
            names = [f"q{i + 1}" for i in range(n)]
        else:
            arm_space = spaces.Box(-max_joint_step, max_joint_step, shape=(n,), dtype=np.float64)
            names = [f"dq{i + 1}" for i in range(n)]
        self._finish_spaces(arm_space, spaces.Box(self.joint_low, self.joint_high,
                                                  dtype=np.float64), names)
        home = robot.home_config
        self.home_config = np.asarray(home if home is not None else robot.joint_values, np.float64)
        self._target = self.home_config.copy()

    def _target_observation(self):
        return self._target.copy()

    def _send(self, q):
        clipped = np.clip(q, self.joint_low, self.joint_high)
        self._target = clipped
        self.robot.set_target_joint(clipped)
        return bool(np.any(clipped != q))

    def _reset_target(self, rng, target):
        if target is not None:
            self._send(vector(target, self.nq, "options['target']"))
        else:
            self._send(self.home_config + rng.uniform(-self.reset_noise, self.reset_noise,
                                                      size=self.nq))
        return self._target.copy()

    def _apply(self, action):
        return self._send(self._target + action if self.action_mode == "relative" else action)
