"""Action chunks from Python (issue 21): robot.set_target_trajectory and
set_joint_trajectory to an in-process SimRobot over DDS, stamped with robot.time, with the
preset's crisp.feedforward.enabled; bad chunks refused naming the field before anything is
sent; CartesianEnv's "chunk" action mode. Asserted on what the arm did (tracking in the
plant's time, from the state stamps), never on how fast the machine was."""

import time
import unittest

import numpy as np

import crisp

PERIOD = 8.0  # s: the figure-eight of crisp run --demo-path (4 cm/s at its centre)
CHUNK_POINTS = 16
CHUNK_DT = 0.05  # s between a chunk's points
CHUNK_INTERVAL = 0.1  # s of robot time between chunks (a 10 Hz policy)
DURATION = 5.0  # s of figure-eight
SETTLE = 1.0  # s: the start (the arm at rest, the curve already moving) is not judged
# m, RMS; the goal of issue 21 is 0.5 mm (measured 0.47 mm here, in real time beside other
# work): the bound leaves room for a loaded machine. The plant carries the robot's friction, as
# the preset's compensation expects: without it the compensation drives the arm ahead of its
# reference (1.4 mm, the arm some 30 ms early).
TRACKING_TOLERANCE = 0.001


def figure_eight(start, t):
    """Positions (len(t), 3) at times t (s): the lemniscate of crisp run --demo-path
    figure-eight (0.1 m wide in y, 0.05 m high in z) through `start`."""
    phase = 2.0 * np.pi * np.asarray(t, dtype=np.float64) / PERIOD
    offsets = np.stack([np.zeros_like(phase), 0.05 * np.sin(phase), 0.025 * np.sin(2.0 * phase)],
                       axis=1)
    return np.asarray(start) + offsets


def wait_for_robot_time(robot, t, timeout=30.0):
    """Until a joint state stamped at or after t (robot clock, s) has arrived."""
    deadline = time.monotonic() + timeout
    while robot.time < t:
        if time.monotonic() > deadline:
            raise TimeoutError(f"the robot's clock reached {robot.time:.3f} s, not {t:.3f} s")
        time.sleep(0.001)


class Chunks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim, cls.robot = crisp.start_sim("fr3", timeout=30.0, pose_rate=1000.0,
                                          plant_friction=True)
        cls.robot.set_parameters({"crisp.feedforward.enabled": True})

    @classmethod
    def tearDownClass(cls):
        cls.robot.shutdown()
        cls.sim.stop()
        summary = cls.sim.summary()
        print("sim summary:", {k: summary[k] for k in ("ticks", "time_s", "faults", "overruns")})
        assert summary["faults"] == [], summary["faults"]

    def test_a_chunked_figure_eight_tracks_with_feed_forward(self):
        robot = self.robot
        start = robot.end_effector_pose
        origin = robot.time
        orientation = np.tile(start.orientation, (CHUNK_POINTS, 1))
        errors = []
        next_chunk = origin
        last_stamp = None
        while True:
            observed = robot.time
            if observed >= next_chunk and observed < origin + DURATION:
                # A chunk from the observation at `observed`, stamped with it.
                times = CHUNK_DT * np.arange(CHUNK_POINTS)
                positions = figure_eight(start.position, observed - origin + times)
                robot.set_target_trajectory(np.hstack([positions, orientation]), dt=CHUNK_DT,
                                            stamp=observed)
                next_chunk += CHUNK_INTERVAL
            position, _, stamp, _ = robot._client.current_pose()
            if stamp != last_stamp:
                last_stamp = stamp
                t = stamp - origin
                if SETTLE <= t <= DURATION:
                    wanted = figure_eight(start.position, [t])[0]
                    errors.append(float(np.linalg.norm(position - wanted)))
                if t > DURATION:
                    break
            time.sleep(0.002)
        errors = np.asarray(errors)
        rms = float(np.sqrt(np.mean(errors ** 2)))
        print(f"chunked figure-eight: {errors.size} poses, position RMS {rms * 1e3:.3f} mm, "
              f"max {errors.max() * 1e3:.3f} mm")
        self.assertGreater(errors.size, 100)
        self.assertLess(rms, TRACKING_TOLERANCE)
        self.assertLess(float(errors.max()), 1.5 * TRACKING_TOLERANCE)

    def test_b_bad_chunks_are_refused_naming_the_field(self):
        robot = self.robot
        home = robot.end_effector_pose.as_array()
        poses = np.tile(home, (3, 1))
        cases = [
            (dict(poses=poses, times=[0.0, 0.2, 0.1]), r"points\[2\]\.t: 0\.1 s is not after"),
            (dict(poses=poses, times=[0.0, 0.1, 0.2], dt=0.1), r"give exactly one of times .* got both"),
            (dict(poses=poses), r"give exactly one of times .* got neither"),
            (dict(poses=poses[:, :6], dt=0.1), r"poses must have shape \(H, \[7 8\]\)|shape"),
            (dict(poses=poses, times=[0.0, 0.1]), r"times must have shape \(3,\)"),
            (dict(poses=np.tile(home, (65, 1)), dt=0.01), r"points: 65 points, at most 64"),
            (dict(poses=np.vstack([poses[:2], np.append(home[:3], [0, 0, 0, 0])]), dt=0.1),
             r"points\[2\]\.pose: the orientation is not a rotation"),
            (dict(poses=np.hstack([poses, [[1.0], [0.5], [1.5]]]), dt=0.1),
             r"points\[2\]\.gripper: value 1\.5 is outside \[0, 1\]"),
            (dict(poses=poses, dt=0.1, stamp=self.sim.time), r"stamp: .* not on the robot's clock"),
            (dict(poses=poses, dt=0.1, stamp=robot.time + 5.0), r"stamp: .* ahead of the robot"),
        ]
        for arguments, message in cases:
            with self.subTest(message=message):
                with self.assertRaisesRegex(ValueError, "set_target_trajectory: " + message):
                    robot.set_target_trajectory(**arguments)
        q = np.tile(robot.joint_values, (2, 1))
        q[1, 3] = 10.0
        with self.assertRaisesRegex(ValueError, r"set_joint_trajectory: points\[1\]\.q: joint "
                                    r"fr3_joint4 = 10 is outside its limits"):
            robot.set_joint_trajectory(q, dt=0.1)
        with self.assertRaisesRegex(ValueError, r"set_joint_trajectory: q must have shape"):
            robot.set_joint_trajectory(q[:, :6], dt=0.1)

    def test_c_a_joint_chunk_and_a_gripper_column_reach_the_robot(self):
        robot = self.robot
        q0 = robot.joint_values
        goal = q0.copy()
        goal[6] += 0.1
        robot.set_joint_trajectory(np.linspace(q0, goal, 5)[1:], dt=0.1, stamp=robot.time)
        wait_for_robot_time(robot, robot.time + 1.0)
        self.assertAlmostEqual(float(robot.joint_values[6]), float(goal[6]), delta=0.01)
        # (H, 8): the first row's gripper value goes to the gripper as one command.
        pose = robot.end_effector_pose.as_array()
        robot.set_target_trajectory(np.hstack([np.tile(pose, (2, 1)), [[0.4], [0.9]]]),
                                    times=[0.0, 0.2], stamp=robot.time)
        self.assertAlmostEqual(robot.gripper.target, 0.4)

    def test_d_the_environment_takes_chunks(self):
        env = crisp.CartesianEnv(self.robot, action_mode="chunk", chunk_size=8,
                                 control_frequency=10.0, max_episode_steps=4)
        self.assertEqual(env.action_space.shape, (8, 8))  # the fr3 has a gripper
        self.assertEqual(env.metadata["chunk_dt"], 0.1)
        observation, _ = env.reset()
        self.assertIsNotNone(env.observation_time)
        start = observation["ee_pose"]
        goal = start.copy()
        goal[2] -= 0.02
        for step in range(4):
            rows = np.linspace(start, goal, 9)[1:]
            chunk = np.hstack([rows, np.full((8, 1), 1.0)])
            observation, _, _, truncated, info = env.step(chunk)
            self.assertTrue(env.observation_space.contains(observation))
            self.assertFalse(info["target_clipped"])
        self.assertTrue(truncated)
        np.testing.assert_allclose(observation["target"], goal, atol=1e-9)
        wait_for_robot_time(self.robot, self.robot.time + 1.0)  # past the last chunk's end
        np.testing.assert_allclose(self.robot.end_effector_pose.position, goal[:3], atol=0.003)
        with self.assertRaisesRegex(ValueError, r"action: a chunk must have shape \(8, 8\)"):
            env.step(np.zeros((8, 7)))


if __name__ == "__main__":
    unittest.main()
