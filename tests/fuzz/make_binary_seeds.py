#!/usr/bin/env python3
"""Writes the binary seeds of fuzz_can_reply and fuzz_dds_target (their input formats are
described at the top of each target) into corpus/. Run from anywhere; deterministic."""
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    path = os.path.join(HERE, "corpus", target, name)
    with open(path, "wb") as f:
        f.write(data)


# --- CAN: the 2-joint map of fuzz_can_reply.cpp -----------------------------------------
DM4310 = (12.5, 30.0, 10.0)  # p_max, v_max, t_max
AK80_9 = (12.5, 50.0, 18.0)


def to_uint(x, lo, hi, bits):
    top = (1 << bits) - 1
    x = min(max(x, lo), hi)
    return min(int((x - lo) * top / (hi - lo)), top)


def reply_bytes(limits, byte0, p, v, t, byte6, byte7):
    p_max, v_max, t_max = limits
    pu = to_uint(p, -p_max, p_max, 16)
    vu = to_uint(v, -v_max, v_max, 12)
    tu = to_uint(t, -t_max, t_max, 12)
    return bytes([byte0, pu >> 8, pu & 0xFF, vu >> 4, ((vu & 0xF) << 4) | (tu >> 8), tu & 0xFF,
                  byte6, byte7])


def frame(can_id, data, length=8):
    return b"\x00" + struct.pack("<IB", can_id, length) + data


def tick(tau_a, tau_b, records):
    return struct.pack("<dd", tau_a, tau_b) + bytes([len(records)]) + b"".join(records)


def damiao(p, v=0.0, t=0.0, state=1):
    return frame(0x11, reply_bytes(DM4310, 0x01 | (state << 4), p, v, t, 35, 37))


def ak(p, v=0.0, t=0.0, error=0):
    return frame(0x00, reply_bytes(AK80_9, 0x02, p, v, t, 40, error))


write("can_reply", "good_ticks.bin",
      b"".join(tick(0.5 * i, -0.2 * i, [damiao(0.0005 * i, 0.1, 0.2), ak(-0.0004 * i, -0.1)])
               for i in range(4)))
write("can_reply", "reversed_order_and_unknown_id.bin",
      tick(0.0, 0.0, [ak(0.0), frame(0x123, bytes(8)), damiao(0.0)]) +
      tick(1.0, 1.0, [damiao(0.0), ak(0.0)]))
write("can_reply", "motor_error.bin", tick(0.0, 0.0, [damiao(0.0), ak(0.0, error=2)]))
write("can_reply", "damiao_disabled.bin", tick(0.0, 0.0, [damiao(0.0, state=0), ak(0.0)]))
write("can_reply", "position_jump.bin",
      tick(0.0, 0.0, [damiao(0.0), ak(0.0)]) + tick(0.0, 0.0, [damiao(3.0), ak(0.0)]))
write("can_reply", "short_and_raw_records.bin",
      tick(0.0, 0.0, [frame(0x11, reply_bytes(DM4310, 0x11, 0, 0, 0, 0, 0), length=6),
                      b"\x83\x01\x02\x03", ak(0.0)]) +
      tick(0.0, 0.0, [b"\x90" + bytes(16)]))
write("can_reply", "silence.bin", tick(0.0, 0.0, []) * 4)
write("can_reply", "nan_torque.bin", tick(float("nan"), 0.0, [damiao(0.0), ak(0.0)]))


# --- DDS: messages as fuzz_dds_target.cpp reads them -----------------------------------
def text(s):
    b = s.encode()
    return bytes([len(b)]) + b


def stamp(sec=1700000000, nanosec=5):
    return struct.pack("<iI", sec, nanosec)


def doubles(values):
    return bytes([len(values)]) + b"".join(struct.pack("<d", v) for v in values)


def pose(xyz, quat, frame_id="base"):
    return b"\x00" + stamp() + text(frame_id) + b"".join(struct.pack("<d", v) for v in xyz + quat)


def joint(names, q, qd=(), effort=()):
    out = b"\x01" + stamp() + text("")
    out += bytes([len(names)])
    for n in names:
        out += bytes([254, n]) if isinstance(n, int) else text(n)
    return out + doubles(list(q)) + doubles(list(qd)) + doubles(list(effort))


def wrench(force, torque):
    return b"\x02" + stamp() + text("fr3_hand_tcp") + b"".join(
        struct.pack("<d", v) for v in force + torque)


def multi_array(topic, values, dims=1):
    out = bytes([topic, dims])
    for _ in range(dims):
        out += text("") + struct.pack("<II", len(values), len(values))
    return out + struct.pack("<I", 0) + doubles(values)


def stiffness(values, dims=1):
    return multi_array(3, values, dims)


def gripper(values, dims=0):
    """gripper/gripper_position_controller/commands: [finger m, finger speed m/s, force N]."""
    return multi_array(4, values, dims)


HOME = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
h = math.sqrt(0.5)
write("dds_target", "pose.bin", pose([0.3, 0.0, 0.5], [1.0, 0.0, 0.0, 0.0]))
write("dds_target", "pose_unnormalized.bin", pose([0.4, 0.1, 0.4], [0.0, 0.0, h * 1.05, h]))
write("dds_target", "joint_in_model_order.bin", joint([], HOME, [0.0] * 7))
write("dds_target", "joint_by_name.bin", joint([6, 5, 4, 3, 2, 1, 0], list(reversed(HOME))))
write("dds_target", "joint_wrong_names.bin",
      joint(["fr3_joint1", "fr3_joint1", 2, 3, 4, 5, 6], HOME))
write("dds_target", "wrench_and_stiffness.bin",
      wrench([0.0, 0.0, -5.0], [0.0, 0.1, 0.0]) + stiffness([600, 600, 600, 30, 30, 30]))
write("dds_target", "stiffness_negative.bin", stiffness([600, -1, 600, 30, 30, 30], dims=0))
write("dds_target", "all_topics.bin",
      pose([0.3, 0.0, 0.5], [0.0, 0.0, 0.0, 1.0]) + joint([], HOME) +
      wrench([1.0, 0.0, 0.0], [0.0, 0.0, 0.0]) + stiffness([100] * 6))
write("dds_target", "gripper_commands.bin",
      gripper([0.04]) + gripper([0.0, 0.05, 70.0]) + gripper([0.02, 0.0], dims=1))
write("dds_target", "gripper_refused.bin",
      gripper([0.05]) + gripper([-0.001]) + gripper([float("nan")]) + gripper([]) +
      gripper([0.02, 0.2]) + gripper([0.02, 0.05, 150.0]) + gripper([0.0, 0.0, 0.0, 0.0]) +
      gripper([float("inf"), 0.0, 70.0]))
write("dds_target", "all_topics_and_gripper.bin",
      pose([0.3, 0.0, 0.5], [0.0, 0.0, 0.0, 1.0]) + gripper([0.01, 0.1, 140.0]) +
      joint([], HOME) + gripper([0.04, 0.0, 0.0]))
