#!/usr/bin/env python3
"""Writes the binary seed inputs of the fuzz targets whose input is not text:
corpus/estimator_step (sample records, see fuzz_estimator_step.cpp) and corpus/msg_conversions
(CDR payloads of the IDL types, see fuzz_msg_conversions.cpp). Re-run after changing either
input format or idl/gaitcast.idl (the wire layout is written out field by field below, in IDL
order). Text seeds (trials, models, configs) are plain files in corpus/."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data, folder="corpus"):
    path = os.path.join(HERE, folder, target, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


# --- estimator_step: flags, shape, then tag records -------------------------------------------
def records(*parts):
    return bytes(b for part in parts for b in part)


clean = lambda n: bytes([0] * n)                        # tag 0: a clean sample
noise = lambda *o: bytes([1]) + struct.pack("6b", *o)   # tag 1: offsets * 0.02 rad/s
jump_ms = lambda ms: bytes([3]) + struct.pack("<h", ms)  # tag 3: time step in ms
raw_dt = lambda dt: bytes([2]) + struct.pack("<d", dt)  # tag 2: raw time step
raw_z = lambda *z: bytes([4]) + struct.pack("<6d", *z)  # tag 4: raw values
special = lambda *k: bytes([5]) + bytes(k)              # tag 5: NaN, Inf, huge... by index
mask = lambda m: bytes([6, m])                          # tag 6: validity mask
event = lambda b, dt: bytes([7, b]) + struct.pack("b", dt)  # tag 7: event near now

write("estimator_step", "startup_clean_walk", bytes([0, 9]) + clean(300))
write("estimator_step", "tracking_faults", bytes([2, 9]) + records(
    clean(60), special(0, 7, 7, 7, 7, 7), clean(20), mask(0), mask(0x07), clean(20),
    jump_ms(-50), jump_ms(400), clean(30), raw_dt(float("nan")), clean(20),
    noise(100, -100, 50, 0, 0, 0), clean(20), raw_z(1e300, 0, 0, 0, 0, 0), clean(20),
    event(0, 0), event(2 | 1, 1), clean(40), raw_dt(1e300), clean(5)))
write("estimator_step", "mean_model_spikes", bytes([1, 4]) + records(
    clean(120), noise(127, 127, 127, -128, -128, -128), clean(60), jump_ms(1000), clean(100)))
write("estimator_step", "full_formulation", bytes([4 | 2, 2]) + clean(40))


# --- msg_conversions: CDR (little endian, DDS_CDR encapsulation) ------------------------------
class Cdr:
    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        while len(self.b) % n:
            self.b.append(0)

    def put(self, fmt, *v):
        self.align(struct.calcsize(fmt[-1]))
        self.b += struct.pack("<" + fmt, *v)

    def string(self, s):
        data = s.encode() + b"\0"
        self.put("I", len(data))
        self.b += data

    def doubles(self, values):  # sequence<double>
        self.put("I", len(values))
        if values:
            self.put("%dd" % len(values), *values)

    def payload(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)  # CDR_LE encapsulation, options 0


def joint_state(stamp_ns, vel, valid=(1,) * 6):
    c = Cdr()
    c.string("s01")
    c.put("Q", 7)                       # seq
    c.put("q", stamp_ns)                # stamp_ns
    c.put("q", 0)                       # wall_stamp_ns
    c.put("q", stamp_ns)                # publish_mono_ns
    c.put("q", 0)                       # source_delay_ns
    c.put("6d", *[0.1] * 6)             # angle_rad
    c.put("6d", *vel)                   # velocity_rad_s
    c.put("6B", *[1] * 6)               # angle_valid
    c.put("6B", *valid)                 # velocity_valid
    return c.payload()


NAN = float("nan")


def gait_state(modes, v=0.9, s_l=12.3, locked=True, mode=3, offsets=(0.01, 0.0, -0.02, 0.03, 0.0, 0.01, 0.0, -0.01),
               ages=(0.4, NAN, NAN, 0.9, NAN,) + (NAN,) * 3, stride=(1.05, NAN), stride_std=(0.02, NAN),
               forecast_bias=(0.012, NAN, NAN, -0.02) + (NAN,) * 4,
               forecast_sd=(0.015, NAN, NAN, 0.03) + (NAN,) * 4):
    n = modes + 3
    c = Cdr()
    c.string("s01")
    c.put("Q", 42)                       # seq
    c.put("q", 5_000_000_000)            # stamp_ns
    c.put("q", 0)                        # wall_stamp_ns
    c.put("Q", 41)                       # joint_seq
    c.put("q", 4_999_000_000)            # joint_publish_mono_ns
    c.put("q", 5_001_000_000)            # publish_mono_ns
    c.string("sha256:0123456789abcdef0123456789abcdef")
    c.put("I", mode)                     # mode
    c.put("7d", v, 0.01, s_l, 0.01, s_l - 0.5, 0.01, 0.5)
    c.doubles([0.1 * (i + 1) for i in range(modes)])   # x_star
    c.doubles([0.05] * modes)                          # x_star_std
    cov = []
    for r in range(n):
        for col in range(r, n):
            cov.append(1e-4 if r == col else 1e-6)
    c.doubles(cov)
    c.put("6d", *[0.2, 0.5, -0.1, 0.3, 0.1, 0.0])      # angle_rad
    c.put("6B", *[1] * 6)                               # angle_valid
    c.put("I", 2)                        # solver_status CONVERGED
    c.put("i", 2)                        # solver_code
    c.put("d", 1.5)                      # cost
    c.put("I", 7)                        # iterations
    c.put("d", 5.8)                      # nis
    c.put("I", 6)                        # nis_dof
    c.put("d", 1.02)                     # nis_window_per_dof
    c.put("B", 1)                        # conforming
    c.put("d", 1.0)                      # variance_scale (the seeds lacked it: never delivered)
    c.put("q", 60_000)                   # compute_ns
    c.put("5B", 1 if locked else 0, 0, 0, 0, 0)  # locked diverged reinitialized after_gap bridging_gap
    c.put("Q", 12)                       # sensed_events_used
    c.put("8d", *offsets)                # event_phase_offset [leg * 4 + event]
    c.put("8d", *ages)                   # sensed_event_age_s (NaN = none)
    c.put("2d", *stride)                 # sensed_stride_s
    c.put("2d", *stride_std)             # sensed_stride_std_s
    c.put("8d", *forecast_bias)          # sensed_forecast_bias_s [leg * 4 + event] (G13)
    c.put("8d", *forecast_sd)            # sensed_forecast_sd_s
    c.put("8d", *ages)                   # sensed_report_age_s (G16)
    c.put("B", 0b1001)                   # sensed_kinds: IC, TO
    return c.payload()


def sensed_event(stamp_ns, leg=0, event=0, confidence=1.0):
    c = Cdr()
    c.string("s01")
    c.string("insole_l")
    c.put("q", stamp_ns)                 # stamp_ns
    c.put("I", leg)                      # leg
    c.put("I", event)                    # event
    c.put("d", confidence)
    return c.payload()


def horizon_request(horizons, mask=15):
    c = Cdr()
    c.string("c1")
    c.put("Q", 3)                        # request_id
    c.string("s01")
    c.put("q", 5_002_000_000)            # request_mono_ns
    c.doubles(horizons)
    c.put("I", mask)
    return c.payload()


def gait_input(state, request):
    return bytes([1]) + struct.pack("<H", len(state)) + state + request


MODES = 4  # data/model_m4.json
write("msg_conversions", "joint_state", bytes([0]) + struct.pack("<q", 1_000_000_000) +
      joint_state(1_010_000_000, [0.5, -1.0, 2.0, 0.1, 0.2, -0.3]))
write("msg_conversions", "joint_state_partly_valid", bytes([0]) + struct.pack("<q", 0) +
      joint_state(20_000_000, [float("nan"), 1.0, 0, 0, 0, 0], valid=(0, 1, 1, 0, 0, 0)))
write("msg_conversions", "gait_state_request",
      gait_input(gait_state(MODES), horizon_request([0.0, 0.1, 0.5, 2.0])))
write("msg_conversions", "gait_state_not_locked",
      gait_input(gait_state(MODES, locked=False, mode=1), horizon_request([0.2], mask=1)))
write("msg_conversions", "gait_state_wrong_modes",
      gait_input(gait_state(MODES + 1), horizon_request([0.2])))
write("msg_conversions", "gait_state_offset_too_big",
      gait_input(gait_state(MODES, offsets=(0.9,) + (0.0,) * 7), horizon_request([0.2])))
write("msg_conversions", "sensed_event", bytes([2]) + struct.pack("<q", 1_000_000_000) +
      sensed_event(1_020_000_000, leg=1, event=3, confidence=0.8))
write("msg_conversions", "sensed_event_bad_enum", bytes([2]) + struct.pack("<q", 0) +
      sensed_event(-5, leg=9, event=0, confidence=float("nan")))
# Past crashes, rewritten in the current wire layout (regressions/, replayed by fuzz_replay_*).
# fuzz_msg_conversions (CI, stop 16): a sensed stride without its spread made the G11 fusion NaN.
write("msg_conversions", "sensed_stride_without_spread_gait_state",
      gait_input(gait_state(MODES, stride=(1.05, NAN), stride_std=(NAN, NAN)), horizon_request([0.2])),
      folder="regressions")
write("msg_conversions", "forecast_bias_without_spread_gait_state",
      gait_input(gait_state(MODES, forecast_sd=(NAN,) * 8), horizon_request([0.2])), folder="regressions")
