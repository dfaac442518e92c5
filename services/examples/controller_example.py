#!/usr/bin/env python3
"""The example controller in Python, on the gaitcast_client module (ctypes over the C API).

Counts the subject's ok gait events through a callback, asks for the knee angles 0.1 s ahead
every 0.5 s, and exits 0 once it has EVENTS ok events and one ok reply (1 when the time is up).

    controller_example.py SUBJECT [EVENTS] [SECONDS]
Domain and profile: GAITCAST_DDS_DOMAIN, GAITCAST_DDS_PROFILE (none: loopback only).
"""
import sys
import threading
import time

import gaitcast_client as gc

subject = sys.argv[1] if len(sys.argv) > 1 else "synth01"
need_events = int(sys.argv[2]) if len(sys.argv) > 2 else 20
seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 20.0
ok_events, ok_replies, lock = 0, 0, threading.Lock()


def on_events(ev):  # the client's event thread: count and return
    global ok_events
    if ev.locked or ev.bridging_gap:
        with lock:
            ok_events += 1


with gc.Client(subject) as client:
    if not client.wait_for_service(10.0):
        print("no prediction service yet", file=sys.stderr)
    client.on_events(on_events)
    end = time.monotonic() + seconds
    while time.monotonic() < end and (ok_events < need_events or ok_replies < 1):
        status, h = client.horizon([0.1])
        if status == gc.OK and h.count == 1:
            ok_replies += 1
            p = h.points[0]
            print("horizon %.3f s: knee_l %.3f rad (+-%.3f)" % (p.horizon_s, p.angle_rad[1], p.angle_std_rad[1]))
        else:
            print("horizon: %s %s" % (gc.status_name(status), h.detail.decode()))
        status, health = client.service_health("prediction")
        print("events so far %d; prediction service: %s" % (ok_events, gc.status_name(status)), flush=True)
        time.sleep(0.5)
    client.on_events(None)
met = ok_events >= need_events and ok_replies >= 1
print("controller-py: ok events %d, ok replies %d -> %s" % (ok_events, ok_replies, "ok" if met else "NOT MET"))
sys.exit(0 if met else 1)
