"""crisp: the Python client of crisp's 1 kHz torque controller.

    import crisp
    robot = crisp.Robot(namespace="arm").wait_until_ready()   # crisp run --dds --namespace arm
    sim, robot = crisp.start_sim("fr3")                       # or a simulated arm in-process

    robot.gripper.close()                                     # its gripper, if it has one

Robot and Pose (robot.py), Gripper (gripper.py: crisp_py's calls and the grasp verdict),
Camera (camera.py: a camera's newest image and its time), SimRobot and start_sim (sim.py;
its cameras= renders the simulator's), CartesianEnv and JointEnv (envs.py), Box, Dict and Discrete
spaces in numpy alone (spaces.py).
"""

from . import camera, rotations, spaces
from .camera import Camera, CameraNotReadyError, WireCamera
from .envs import CartesianEnv, JointEnv
from .gripper import GRASP_STATES, Gripper, GripperNotReadyError
from .robot import ParameterError, Pose, Robot, RobotNotReadyError
from .sim import SimRobot, robot_info, start_sim

__all__ = ["ParameterError", "Pose", "Robot", "RobotNotReadyError", "SimRobot", "start_sim", "robot_info",
           "Gripper", "GripperNotReadyError", "GRASP_STATES",
           "CartesianEnv", "JointEnv", "spaces", "rotations", "Camera", "CameraNotReadyError", "WireCamera"]
