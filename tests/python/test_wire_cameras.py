"""Cameras on the wire for a Python client: `crisp run --robot fr3 --dds --camera wrist:64x48`
(started here) publishes its simulated wrist camera as a ROS 2 driver would, and
crisp.Robot(cameras=[...]) reads it as robot.cameras[name]: the image's size (the first
frame's, or the one asked for), a picture that is not black, the header stamp on robot.time's
clock, the environments' observation["images"], and a camera that stops going stale.
Discovery on a loaded machine can take seconds: generous timeouts, assertions on outcomes."""

import os
import signal
import subprocess
import time
import unittest

import numpy as np

import crisp

CRISP_BINARY = os.environ.get("CRISP_BINARY", "crisp")
DISCOVERY_TIMEOUT = 60.0


def isolated(offset):
    """A namespace of this process and a domain away from the other tests' (by pid)."""
    return f"pycam_{os.getpid()}_{offset}", 1 + (os.getpid() * 13 + 71 + offset) % 200


class WireCameras(unittest.TestCase):
    def test_a_dds_robot_reads_a_camera_driver_and_an_environment_observes_it(self):
        namespace, domain = isolated(0)
        command = [CRISP_BINARY, "run", "--robot", "fr3", "--dds", "--namespace", namespace,
                   "--domain", str(domain), "--camera", "wrist:64x48", "--duration", "120",
                   "--json", "--no-status"]
        # A sanitizer build preloads its runtime for python3 only: crisp carries its own.
        environment = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=environment)
        self.addCleanup(lambda: run.poll() is None and run.kill())
        # The driver's own size, and the same stream resized to 32x24 on a topic given.
        robot = crisp.Robot(namespace, domain, robot="fr3",
                            cameras=["wrist", "small:32x24=camera/wrist/color/image_rect_raw"])
        self.addCleanup(robot.shutdown)
        robot.wait_until_ready(DISCOVERY_TIMEOUT)
        self.assertEqual(sorted(robot.cameras), ["small", "wrist"])
        wrist = robot.cameras["wrist"].wait_until_ready(DISCOVERY_TIMEOUT)
        small = robot.cameras["small"].wait_until_ready(DISCOVERY_TIMEOUT)
        self.assertIsNone(run.poll(), "crisp run ended early")

        self.assertEqual(wrist.resolution, (64, 48))
        self.assertEqual(small.resolution, (32, 24))
        # Past the first frames: the renderer compiles its shaders for the first one, which
        # under a sanitizer build arrives a second or more after the tick it shows.
        first = wrist.latest()
        second = wrist.wait_for_frame_after(first[1] + 1e-6, timeout=10.0)
        image, stamp, frames = wrist.wait_for_frame_after(second[1] + 1e-6, timeout=10.0)
        self.assertEqual(image.shape, (48, 64, 3))
        self.assertEqual(image.dtype, np.uint8)
        self.assertGreater(int(image.max()), 0, "the wrist camera's picture is black")
        self.assertEqual(small.current_image.shape, (24, 32, 3))
        # The header stamp is the tick the picture shows, on robot.time's clock (both
        # CLOCK_REALTIME): not after the newest state by more than the transport's reordering,
        # and at most a few frames behind it.
        now = robot.time
        print(f"wire camera: frame {frames}, stamp {stamp - now:+.3f} s from robot.time, "
              f"{wrist.fps:.1f} fps measured")
        self.assertLess(stamp, now + 0.05)
        self.assertGreater(stamp, now - 1.0)
        # Frames keep coming, and the rate is measured from them.
        later = wrist.wait_for_frame_after(stamp + 1e-6, timeout=10.0)
        self.assertGreater(later[2], frames)
        self.assertGreater(later[1], stamp)
        self.assertGreater(wrist.fps, 0.0)
        self.assertFalse(wrist.is_stale(2.0))

        env = crisp.CartesianEnv(robot, cameras=["wrist"], control_frequency=10.0,
                                 max_episode_steps=None)
        box = env.observation_space["images"]["wrist"]
        self.assertEqual(box.shape, (48, 64, 3))
        self.assertEqual(np.dtype(box.dtype), np.uint8)
        observation, _ = env.reset()
        self.assertEqual(observation["images"]["wrist"].shape, (48, 64, 3))
        self.assertTrue(env.observation_space.contains(observation))
        self.assertGreater(int(observation["images"]["wrist"].max()), 0)

        # The driver stops: the newest frame ages and the camera is stale.
        run.send_signal(signal.SIGINT)
        _, err = run.communicate(timeout=30)
        self.assertEqual(run.returncode, 0, err)
        last = wrist.timestamp
        time.sleep(0.6)
        self.assertEqual(wrist.timestamp, last)
        self.assertTrue(wrist.is_stale(0.5))
        self.assertGreater(wrist.image_age(), 0.5)

    def test_a_bad_camera_spec_is_refused_naming_it(self):
        for spec, says in (("wrist:64by48", "'64by48' must be WIDTHxHEIGHT"),
                           ("wrist:0x48", "'0x48' must be WIDTHxHEIGHT"),
                           ("wr ist", "the name 'wr ist'"),
                           ("wrist=cam era", "the topic 'cam era'")):
            with self.assertRaises(ValueError) as raised:
                crisp.Robot("pycam_bad", 7, cameras=[spec])
            self.assertIn(repr(spec), str(raised.exception))
            self.assertIn(says, str(raised.exception))
        with self.assertRaisesRegex(ValueError, "camera 'wrist' is given twice"):
            crisp.Robot("pycam_bad", 7, cameras=["wrist", "wrist:32x24"])
        with self.assertRaisesRegex(ValueError, "camera_fps: no camera 'front'"):
            crisp.Robot("pycam_bad", 7, cameras=["wrist"], camera_fps={"front": 30})

    def test_a_camera_without_a_driver_names_its_topics_when_it_times_out(self):
        robot = crisp.Robot("pycam_none", 9, cameras=["eye"], camera_fps=15)
        self.addCleanup(robot.shutdown)
        camera = robot.cameras["eye"]
        self.assertEqual(camera.fps, 15.0)
        self.assertTrue(camera.is_stale(1.0))
        with self.assertRaises(crisp.CameraNotReadyError) as raised:
            camera.resolution
        self.assertIn("eye:WIDTHxHEIGHT", str(raised.exception))
        with self.assertRaises(crisp.CameraNotReadyError) as raised:
            camera.wait_until_ready(0.2)
        self.assertIn("rt/pycam_none/camera/eye/color/image_rect_raw", str(raised.exception))
        self.assertIn("/compressed", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
