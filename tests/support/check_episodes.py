"""Reads an episode file of crisp record with h5py and checks the robomimic layout.

usage: check_episodes.py FILE --demos demo_0:30,demo_1:15 --fps 30 --rate 1000 --dof 7
       --robot fr3 --preset cartesian_impedance [--gripper] [--object] [--no-control]
       [--images NAME:WIDTHxHEIGHT,...]

--gripper: the robot has a gripper (obs/gripper_opening, gripper_force, gripper_grasp and an
8th action column, its normalized target); --object: the scene's object (obs/object_pose).

Every demo's control stream (control/<column>, the log CSV's columns at every loop tick from
its first sample to its last) is checked too: its columns, dtypes, compression, no tick
missing, and sample k's state in the row of its tick.

Prints one line per demo and "ok"; an assertion error (exit 1) says what differs.
"""
import argparse
import json
import sys

import h5py
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("file")
parser.add_argument("--demos", required=True, help="NAME:SAMPLES,... exactly the demos expected")
parser.add_argument("--fps", type=float, required=True)
parser.add_argument("--rate", type=float, required=True)
parser.add_argument("--dof", type=int, required=True)
parser.add_argument("--robot", required=True)
parser.add_argument("--preset", required=True)
parser.add_argument("--gripper", action="store_true")
parser.add_argument("--object", action="store_true")
parser.add_argument("--no-control", action="store_true", help="written without the control stream")
parser.add_argument("--images", default="", help="NAME:WIDTHxHEIGHT,...: the cameras' frames stored")
args = parser.parse_args()

expected = {}
for item in args.demos.split(","):
    name, samples = item.split(":")
    expected[name] = int(samples)

OBS = {  # key: width (0: one per joint)
    "joint_positions": 0, "joint_velocities": 0, "joint_torques": 0,
    "joint_torques_commanded": 0, "ee_pos": 3, "ee_quat": 4, "target_pos": 3,
    "target_quat": 4, "external_wrench": 6,
}
if args.gripper:
    OBS.update({"gripper_opening": 1, "gripper_force": 1})
if args.object:
    OBS["object_pose"] = 7
IMAGES = {}
for item in filter(None, args.images.split(",")):
    name, size = item.split(":")
    width, height = size.split("x")
    IMAGES[name] = (int(width), int(height))
KEYS = sorted(list(OBS) + (["gripper_grasp"] if args.gripper else [])
              + [name + "_image" for name in IMAGES])


def log_columns(dof, gripper):
    """The log CSV's header (crisp/log/log_schema.hpp) for dof joints, with or without a gripper."""
    joints = lambda prefix: [f"{prefix}{j + 1}" for j in range(dof)]
    return (["t"] + joints("q") + joints("qd") + joints("tau") + joints("tau_cmd")
            + [f"target_{a}" for a in ("x", "y", "z", "qx", "qy", "qz", "qw")]
            + [f"ee_{a}" for a in ("x", "y", "z", "qx", "qy", "qz", "qw")]
            + [f"e_{a}" for a in ("x", "y", "z", "rx", "ry", "rz")]
            + ["position_error", "rotation_error", "flags", "tick", "wakeup_latency_us",
               "compute_us"]
            + (["gripper_opening", "gripper_target", "gripper_force", "gripper_grasp"]
               if gripper else []))


def check_control(name, demo, n):
    """control/: one row per tick from the first sample's to the last's, the samples among them."""
    control = demo["control"]
    columns = log_columns(args.dof, args.gripper)
    assert control.attrs["columns"].split(",") == columns, control.attrs["columns"]
    assert sorted(control.keys()) == sorted(columns), sorted(control.keys())
    assert int(control.attrs["rows_lost"]) == 0, f"{name}: control rows lost"
    ticks = demo["ticks"][()]
    tick = control["tick"][()]
    rows = int(ticks[-1] - ticks[0]) + 1
    for column in columns:
        d = control[column]
        dtype = {"tick": np.uint64, "flags": np.uint32, "gripper_grasp": np.uint8}.get(column, np.float64)
        assert d.shape == (rows,) and d.dtype == dtype, f"{name}/control/{column}: {d.shape} {d.dtype}, expected ({rows},) {np.dtype(dtype)}"
        assert d.compression == "gzip" and d.chunks is not None, f"{name}/control/{column}: {d.compression} {d.chunks}"
    assert np.array_equal(tick, np.arange(ticks[0], ticks[-1] + 1, dtype=np.uint64)), f"{name}: control ticks not every tick"
    assert np.allclose(control["t"][()], tick / args.rate), f"{name}: control t is not tick / rate"
    k = (ticks - ticks[0]).astype(np.int64)  # the row of each sample's tick
    obs = demo["obs"]
    per_joint = {"q": "joint_positions", "qd": "joint_velocities", "tau": "joint_torques",
                 "tau_cmd": "joint_torques_commanded"}
    for prefix, key in per_joint.items():
        stream = np.stack([control[f"{prefix}{j + 1}"][()][k] for j in range(args.dof)], axis=1)
        assert np.array_equal(stream, obs[key][()]), f"{name}: control {prefix} at the sample ticks differs from obs/{key}"
    for prefix, pos, quat in (("ee", "ee_pos", "ee_quat"), ("target", "target_pos", "target_quat")):
        stream = np.stack([control[f"{prefix}_{a}"][()][k] for a in ("x", "y", "z", "qx", "qy", "qz", "qw")], axis=1)
        assert np.array_equal(stream, np.hstack([obs[pos][()], obs[quat][()]])), f"{name}: control {prefix} pose differs from obs"
    if args.gripper:
        for column, key in (("gripper_opening", "gripper_opening"), ("gripper_force", "gripper_force"),
                            ("gripper_grasp", "gripper_grasp")):
            assert np.array_equal(control[column][()][k], obs[key][()][:, 0]), f"{name}: control {column} at the sample ticks differs from obs/{key}"
    return rows

with h5py.File(args.file, "r") as f:
    data = f["data"]
    assert sorted(data.keys()) == sorted(expected), f"demos {sorted(data.keys())}, expected {sorted(expected)}"
    env = json.loads(data.attrs["env_args"])
    kwargs = env["env_kwargs"]
    assert env["type"] == "crisp" and env["env_name"] == "crisp/" + args.robot, env
    assert kwargs["robot"] == args.robot, kwargs["robot"]
    assert kwargs["preset"] == args.preset, kwargs["preset"]
    assert kwargs["fps"] == args.fps and kwargs["rate_hz"] == args.rate, kwargs
    assert isinstance(kwargs["controller"], dict) and kwargs["controller"], "no controller parameters"
    assert sorted(kwargs["obs_keys"]) == KEYS, kwargs["obs_keys"]
    action_width = 8 if args.gripper else 7
    columns = ["x", "y", "z", "qx", "qy", "qz", "qw"] + (["gripper"] if args.gripper else [])
    assert kwargs["action_columns"] == columns, kwargs["action_columns"]
    total = 0
    for name, samples in expected.items():
        demo = data[name]
        n = int(demo.attrs["num_samples"])
        assert n == samples, f"{name}: num_samples {n}, expected {samples}"
        assert int(demo.attrs["samples_expected"]) == n, f"{name}: samples lost"
        assert float(demo.attrs["fps"]) == args.fps
        assert sorted(demo["obs"].keys()) == KEYS, sorted(demo["obs"].keys())
        for key, width in OBS.items():
            d = demo["obs"][key]
            shape = (n, width or args.dof)
            assert d.shape == shape and d.dtype == np.float64, f"{name}/obs/{key}: {d.shape} {d.dtype}, expected {shape} float64"
            assert np.all(np.isfinite(d[()])), f"{name}/obs/{key} not finite"
        actions = demo["actions"][()]
        assert actions.shape == (n, action_width) and actions.dtype == np.float64, actions.shape
        # The action is the commanded target pose at that sample (and the gripper's target).
        target = np.hstack([demo["obs"]["target_pos"][()], demo["obs"]["target_quat"][()]])
        assert np.array_equal(actions[:, :7], target), "actions differ from the target pose"
        if args.gripper:
            g = actions[:, 7]
            assert np.all((g >= 0.0) & (g <= 1.0)), f"gripper action outside [0, 1]: {g.min()}..{g.max()}"
            grasp = demo["obs"]["gripper_grasp"]
            assert grasp.shape == (n, 1) and grasp.dtype == np.uint8, f"gripper_grasp {grasp.shape} {grasp.dtype}"
            assert np.all(grasp[()] <= 4), "gripper_grasp beyond the states"
            assert "held" in grasp.attrs["states"], grasp.attrs["states"]
            lo, hi = kwargs["gripper"]["opening_min_m"], kwargs["gripper"]["opening_max_m"]
            opening = demo["obs"]["gripper_opening"][()][:, 0]
            assert np.all((opening >= lo - 5e-3) & (opening <= hi + 5e-3)), "opening beyond the range"
        if args.object:
            quat = demo["obs"]["object_pose"][()][:, 3:]
            assert np.allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-9), "object quaternions not unit"
        assert np.allclose(np.linalg.norm(actions[:, 3:7], axis=1), 1.0, atol=1e-9), "quaternions not unit"
        assert demo["rewards"].shape == (n,) and demo["dones"].dtype == np.uint8
        dones = demo["dones"][()]
        assert dones[-1] == 1 and dones[:-1].sum() == 0, "dones"
        t = demo["timestamps"][()]
        ticks = demo["ticks"][()]
        assert t.shape == (n,) and ticks.dtype == np.uint64
        dt = np.diff(t)
        # Samples are the ticks nearest to k / fps: spacing 1/fps within one loop period.
        assert np.all(dt > 0), "timestamps not increasing"
        assert np.all(np.abs(dt - 1.0 / args.fps) <= 1.0 / args.rate + 1e-9), f"spacing {dt.min()}..{dt.max()}"
        assert np.allclose(t, ticks / args.rate), "timestamps are not tick / rate"
        # No sample skipped: the span of the ticks holds exactly n samples.
        span = (ticks[-1] - ticks[0]) / args.rate
        assert round(span * args.fps) == n - 1, f"{name}: {n} samples over {span} s"
        total += n
        for camera, (width, height) in IMAGES.items():
            images = demo["obs"][camera + "_image"]
            shape = (n, height, width, 3)
            assert images.shape == shape and images.dtype == np.uint8, f"{name}/obs/{camera}_image: {images.shape} {images.dtype}, expected {shape} uint8"
            assert images.compression == "gzip" and images.chunks == (1, height, width, 3), f"{name}/obs/{camera}_image: {images.compression} {images.chunks}"
            assert np.array_equal(demo["image_timestamps"][camera][()], t), f"{name}: {camera}'s stamps are not the samples'"
        rows = 0 if args.no_control else check_control(name, demo, n)
        assert args.no_control or "control" in demo, f"{name}: no control stream"
        print(f"{name}: {n} samples, t {t[0]:.3f}..{t[-1]:.3f} s, obs {len(OBS)} keys, actions {actions.shape}, control {rows} rows")
    assert int(data.attrs["total"]) == total, f"total {data.attrs['total']}, expected {total}"
print("ok")
