"""The simulator's cameras in Python: crisp.SimRobot(cameras=...) renders them off the loop
thread when read, robot.cameras reads them as crisp.Camera (newest image and its time), and the
environments put them in observation["images"][name] as Box(0, 255, (H, W, 3), uint8).
Asserted on what the pictures show and on the spaces, never on how fast the machine was."""

import time
import unittest

import numpy as np

import crisp

WRIST = (64, 48)  # width, height
FRONT = (80, 60)


def wait_for_sim_time(sim, t, timeout=30.0):
    """Until the simulation's clock reaches t (s): the arm's progress is judged in plant time."""
    deadline = time.monotonic() + timeout
    while sim.time < t:
        if time.monotonic() > deadline:
            raise TimeoutError(f"the simulation reached {sim.time:.3f} s, not {t:.3f} s")
        time.sleep(0.005)


class Cameras(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sim, cls.robot = crisp.start_sim(
            "fr3", timeout=30.0, scene="table-cube",
            cameras={"wrist": WRIST, "front": FRONT}, quiet=True)

    @classmethod
    def tearDownClass(cls):
        cls.robot.shutdown()
        cls.sim.stop()

    def test_the_robot_has_the_chosen_cameras_with_their_sizes(self):
        self.assertEqual(sorted(self.robot.cameras), ["front", "wrist"])
        for name, (width, height) in (("wrist", WRIST), ("front", FRONT)):
            camera = self.robot.cameras[name].wait_until_ready(10.0)
            self.assertIs(camera, self.sim.cameras[name])
            self.assertEqual(camera.resolution, (width, height))
            self.assertGreater(camera.fps, 0)
            image = camera.current_image
            self.assertEqual(image.shape, (height, width, 3))
            self.assertEqual(image.dtype, np.uint8)
            self.assertGreater(int(image.max()), 0, f"{name}: a black picture")
            # The stamp is the robot's clock (the loop's), at most a few frames behind it.
            stamp = camera.timestamp
            self.assertLessEqual(stamp, self.sim.time + 1e-9)
            self.assertGreater(stamp, self.sim.time - 5.0 / camera.fps - 0.1)

    def test_a_frame_is_never_older_than_a_period_and_reads_never_exceed_the_rate(self):
        camera = self.robot.cameras["front"].wait_until_ready(10.0)
        period = 1.0 / camera.fps
        _, first_stamp, first_frame = camera.latest()
        stamps = []
        deadline = time.monotonic() + 30.0
        while self.sim.time < first_stamp + 0.5 and time.monotonic() < deadline:
            before = self.sim.time
            _, stamp, frame = camera.latest()
            # The state shown is less than one period older than the robot's clock at the read.
            self.assertGreater(stamp, before - period - 1e-9)
            stamps.append(stamp)
            time.sleep(0.002)
        self.assertTrue(np.all(np.diff(stamps) >= 0), "stamps went back")
        frames = frame - first_frame
        # Read every 2 ms for half a second of loop time: about fps / 2 frames, never more.
        self.assertGreaterEqual(frames, 1)
        self.assertLessEqual(frames, camera.fps * (stamps[-1] - first_stamp) + 1)

    def test_an_environment_observes_the_images_in_its_space_and_they_change_as_the_arm_moves(self):
        env = crisp.CartesianEnv(self.robot, cameras=["front", "wrist"], control_frequency=10.0,
                                 max_episode_steps=None)
        images = env.observation_space["images"]
        self.assertEqual(sorted(images.keys()), ["front", "wrist"])
        for name, (width, height) in (("wrist", WRIST), ("front", FRONT)):
            box = images[name]
            self.assertEqual(box.shape, (height, width, 3))
            self.assertEqual(np.dtype(box.dtype), np.uint8)
            self.assertEqual(int(np.min(box.low)), 0)
            self.assertEqual(int(np.max(box.high)), 255)
        observation, _ = env.reset()
        self.assertTrue(env.observation_space.contains(observation))
        before = {name: image.copy() for name, image in observation["images"].items()}
        stamps = dict(env.image_timestamps)
        # 10 steps of 2 cm down and to the side: 0.2 m of travel across both pictures.
        for _ in range(10):
            observation, *_ = env.step(np.array([0.0, 0.02, -0.02, 0.0, 0.0, 0.0, 1.0]))
        wait_for_sim_time(self.sim, self.sim.time + 1.0)
        observation, *_ = env.step(np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]))
        self.assertTrue(env.observation_space.contains(observation))
        for name in ("front", "wrist"):
            image = observation["images"][name]
            self.assertEqual(image.dtype, np.uint8)
            self.assertGreater(env.image_timestamps[name], stamps[name])
            changed = np.mean(np.any(image != before[name], axis=2))
            self.assertGreater(changed, 0.02, f"{name}: the arm moved 0.2 m, "
                                              f"{changed:.1%} of the pixels changed")
        env.reset()

    def test_a_camera_the_robot_lacks_is_a_value_error_naming_its_cameras(self):
        with self.assertRaisesRegex(ValueError, r"the robot has no camera 'eye' \(its cameras: "):
            crisp.CartesianEnv(self.robot, cameras=["eye"])
        with self.assertRaisesRegex(ValueError, r"cameras: eye: robot 'fr3' has no camera 'eye' "
                                                r"\(its cameras: wrist, front, side\)"):
            crisp.SimRobot("fr3", cameras=["eye"], quiet=True)
        with self.assertRaisesRegex(ValueError, "expected NAME or NAME:WIDTHxHEIGHT"):
            crisp.SimRobot("fr3", cameras=["wrist:64by48"], quiet=True)

    def test_image_size_resamples_every_image_to_the_policys_size(self):
        env = crisp.CartesianEnv(self.robot, cameras=["front", "wrist"], image_size=(32, 24))
        for name in ("front", "wrist"):
            self.assertEqual(env.observation_space["images"][name].shape, (24, 32, 3))
        observation, _ = env.reset()
        self.assertTrue(env.observation_space.contains(observation))
        self.assertEqual(observation["images"]["wrist"].shape, (24, 32, 3))
        # Area averaging: an integer shrink is the mean of each block (the front camera's 80x60
        # to 40x30 is 2 x 2 blocks), a flat image stays flat, enlarging repeats pixels.
        image = self.robot.cameras["front"].current_image
        halves = crisp.camera.AreaResize((80, 60), (40, 30))(image).astype(float)
        means = image.astype(float).reshape(30, 2, 40, 2, 3).mean(axis=(1, 3))
        self.assertLessEqual(np.abs(halves - means).max(), 0.5 + 1e-4)
        flat = np.full((60, 80, 3), 77, dtype=np.uint8)
        self.assertTrue(np.all(crisp.camera.AreaResize((80, 60), (224, 224))(flat) == 77))
        small = np.arange(12, dtype=np.uint8).reshape(2, 2, 3)
        twice = crisp.camera.AreaResize((2, 2), (4, 4))(small)
        self.assertTrue(np.array_equal(twice, small.repeat(2, axis=0).repeat(2, axis=1)))
        with self.assertRaisesRegex(ValueError, r"image_size needs cameras="):
            crisp.CartesianEnv(self.robot, image_size=(32, 24))

    def test_a_simulator_gone_leaves_the_cameras_of_another_rendering(self):
        # Both render on this thread through the process's one EGL display: the first one's
        # end must not end the second one's context.
        first = crisp.SimRobot("fr3", cameras=["wrist:32x24"], quiet=True)
        second = crisp.SimRobot("fr3", cameras=["wrist:32x24"], quiet=True)
        first.cameras["wrist"].wait_until_ready(10.0)
        first.stop()
        del first
        import gc
        gc.collect()
        camera = second.cameras["wrist"].wait_until_ready(10.0)
        _, stamp, _ = camera.latest()
        wait_for_sim_time(second, stamp + 0.2)
        image, later, _ = camera.latest()
        self.assertGreater(later, stamp, "no new frame after the first simulator went")
        self.assertGreater(int(image.max()), 0)
        second.stop()
        # And this class's simulator still renders.
        self.assertTrue(self.robot.cameras["front"].is_ready())

    def test_without_cameras_there_is_no_images_key(self):
        env = crisp.CartesianEnv(self.robot)
        self.assertNotIn("images", env.observation_space.keys())
        self.assertEqual(env.cameras, {})


if __name__ == "__main__":
    unittest.main()
