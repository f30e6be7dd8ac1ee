"""Clear errors: no robot within the timeout names the namespace and domain and says how to
start one; bad targets are ValueErrors naming the argument, before anything is sent."""

import os
import unittest

import numpy as np

import crisp


def lonely_client():
    # A namespace no robot uses, on a domain of this process.
    return crisp.Robot(namespace=f"nobody_{os.getpid()}", domain=1 + (os.getpid() * 17) % 200)


class NoRobot(unittest.TestCase):
    def test_wait_until_ready_times_out_with_what_to_do(self):
        robot = lonely_client()
        try:
            with self.assertRaises(crisp.RobotNotReadyError) as raised:
                robot.wait_until_ready(timeout=1.0)
            message = str(raised.exception)
            self.assertIn(f"namespace 'nobody_{os.getpid()}'", message)
            self.assertIn(f"domain {robot.domain}", message)
            self.assertIn("crisp run --robot fr3 --dds", message)
            self.assertIn(f"--namespace nobody_{os.getpid()}", message)
            self.assertIsInstance(raised.exception, TimeoutError)
        finally:
            robot.shutdown()

    def test_state_before_the_robot_answers_is_a_runtime_error(self):
        with lonely_client() as robot:
            with self.assertRaisesRegex(RuntimeError, "wait_until_ready"):
                robot.end_effector_pose

    def test_bad_connection_options_are_value_errors(self):
        with self.assertRaisesRegex(ValueError, "domain"):
            crisp.Robot(domain=999)
        with self.assertRaisesRegex(ValueError, "namespace"):
            crisp.Robot(namespace="/arm/")
        with self.assertRaisesRegex(ValueError, "timeout"):
            lonely_client().wait_until_ready(timeout=-1)

    def test_a_shut_down_client_refuses_targets(self):
        robot = lonely_client()
        robot.shutdown()
        with self.assertRaisesRegex(RuntimeError, "shut down"):
            robot.set_target(crisp.Pose([0.3, 0, 0.5]))


class BadTargets(unittest.TestCase):
    def setUp(self):
        self.robot = lonely_client()

    def tearDown(self):
        self.robot.shutdown()

    def test_wrong_shapes_name_the_argument(self):
        with self.assertRaisesRegex(ValueError, r"set_target: position must have shape \(3,\), got shape \(2,\)"):
            self.robot.set_target(position=[0.1, 0.2], orientation=[0, 0, 0, 1])
        with self.assertRaisesRegex(ValueError, r"set_target: orientation must have shape \(4,\)"):
            self.robot.set_target(position=[0.1, 0.2, 0.3], orientation=[0, 0, 1])
        with self.assertRaisesRegex(ValueError, r"set_target: pose must be a crisp.Pose"):
            self.robot.set_target(np.zeros(5))
        with self.assertRaisesRegex(ValueError, r"set_target_wrench: force must have shape \(3,\)"):
            self.robot.set_target_wrench(force=[1.0, 2.0])
        with self.assertRaisesRegex(ValueError, r"set_stiffness: stiffness must have shape \(6,\)"):
            self.robot.set_stiffness([100.0] * 3)

    def test_nan_and_inf_name_the_argument(self):
        with self.assertRaisesRegex(ValueError, "set_target: position must be finite"):
            self.robot.set_target(position=[np.nan, 0.0, 0.4], orientation=[0, 0, 0, 1])
        with self.assertRaisesRegex(ValueError, "set_target: orientation must be finite"):
            self.robot.set_target(position=[0.3, 0.0, 0.4], orientation=[0, 0, np.inf, 1])
        with self.assertRaisesRegex(ValueError, "set_target_wrench: torque must be finite"):
            self.robot.set_target_wrench(force=[0, 0, 1], torque=[0, np.nan, 0])
        with self.assertRaisesRegex(ValueError, "position must be finite"):
            crisp.Pose([0.0, np.inf, 0.0])

    def test_zero_quaternion_and_negative_stiffness(self):
        with self.assertRaisesRegex(ValueError, "orientation must be a quaternion .* non-zero length"):
            self.robot.set_target(position=[0.3, 0, 0.4], orientation=[0, 0, 0, 0])
        with self.assertRaisesRegex(ValueError, "stiffness must be >= 0"):
            self.robot.set_stiffness([100, 100, 100, -1, 10, 10])

    def test_move_to_checks_its_goal_and_rate(self):
        with self.assertRaisesRegex(ValueError, "move_to: position must be finite"):
            self.robot.move_to(position=[0.3, np.nan, 0.4], orientation=[0, 0, 0, 1])
        with self.assertRaisesRegex(ValueError, "rate must be a finite number > 0"):
            self.robot.move_to(position=[0.3, 0.0, 0.4], orientation=[0, 0, 0, 1], rate=0)


class Catalog(unittest.TestCase):
    def test_unknown_robot_is_a_value_error_listing_the_known_ones(self):
        with self.assertRaisesRegex(ValueError, "unknown robot 'nao'.*fr3"):
            crisp.robot_info("nao")
        with self.assertRaisesRegex(ValueError, "unknown robot 'nao'"):
            crisp.SimRobot("nao")

    def test_unknown_preset_lists_the_available_ones(self):
        with self.assertRaisesRegex(ValueError, "unknown preset 'stiff'.*joint_impedance"):
            crisp.SimRobot("fr3", preset="stiff")

    def test_fr3_description(self):
        info = crisp.robot_info("fr3")
        self.assertEqual(info["joints"], [f"fr3_joint{i}" for i in range(1, 8)])
        np.testing.assert_allclose(info["home"][3], -3 * np.pi / 4)
        self.assertTrue(np.all(info["lower"] < info["home"]) and np.all(info["home"] < info["upper"]))


if __name__ == "__main__":
    unittest.main()
