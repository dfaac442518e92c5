"""The same in Python: consumer.py SUBJECT DOMAIN"""
import sys
import time

import gaitcast_client as gc

with gc.Client(sys.argv[1], domain=int(sys.argv[2])) as client:
    client.wait_for_service(10.0)
    status, events = client.latest_events()
    while status != gc.OK:
        time.sleep(0.01)
        status, events = client.latest_events()
    status, horizon = client.horizon([0.1])
    print("py: next right TO in %.3f s; knee_l in 0.1 s %.3f rad: %s" % (
        events.legs[1].events[gc.TO].time_to_next_s, horizon.points[0].angle_rad[1], gc.status_name(status)))
sys.exit(0 if status == gc.OK else 1)
