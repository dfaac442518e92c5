#!/usr/bin/env python3
"""Checks a running gaitcast-dashboard over HTTP (tests/deploy/dashboard_test.sh).

  dashboard_check.py URL TOKEN SUBJECT...
The token refusal (401 without or with a wrong token, 405 for a POST), /api/subjects listing
every SUBJECT with fresh, locked data within a deadline, /api/subject/<id> (phases, event
countdowns, predicted angles with their std, measured angles), 404 for an unknown subject,
and the /events stream rate (>= 10 frames/s, every frame with all subjects).
"""
import json
import sys
import time
import urllib.error
import urllib.request

url, token, subjects = sys.argv[1].rstrip("/"), sys.argv[2], sys.argv[3:]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def get(path, tok=token, method="GET", timeout=5):
    sep = "&" if "?" in path else "?"
    full = url + path + (sep + "token=" + tok if tok else "")
    req = urllib.request.Request(full, method=method)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


check(get("/api/subjects", tok="")[0] == 401, "no token: 401")
check(get("/api/subjects", tok=token + "x")[0] == 401, "wrong token: 401")
check(get("/", tok="")[0] == 401, "the page without token: 401")
check(get("/api/subjects", method="POST")[0] == 405, "POST: 405 (read-only)")
status, body = get("/chart.js")
check(status == 200 and b"Chart.js v" in body[:200], "/chart.js: Debian's Chart.js served")


def fresh(panel):
    st = panel.get("state") or {}
    ages = panel["age_s"]  # -1 = none received yet
    return (st.get("locked") and all(0 <= ages[k] < 0.5 for k in ("gait_state", "gait_events"))
            and panel.get("events_locked")
            and panel["predicted"] is not None and len(panel["measured"]["t_s"]) >= 25
            # the measured series (the monitor topic's 25 Hz, G55) must already span what the
            # checks below expect (> 0.8 s); a count alone did not (a fresh-clone run failed on that)
            and panel["measured"]["t_s"][0] < -0.8)


deadline = time.monotonic() + 25.0  # the estimator locks within a few strides
ready = False
while time.monotonic() < deadline and not ready:
    status, body = get("/api/subjects")
    listed = json.loads(body)["subjects"] if status == 200 else []
    ready = set(subjects) <= set(listed) and all(
        fresh(json.loads(get("/api/subject/" + s)[1])) for s in subjects)
    if not ready:
        time.sleep(0.2)
check(ready, f"/api/subjects lists {subjects}, each locked with fresh data (before the deadline)")

for s in subjects:
    status, body = get("/api/subject/" + s)
    p = json.loads(body)
    check(status == 200 and p["id"] == s, f"/api/subject/{s}: 200")
    legs = p["legs"]
    check(len(legs) == 2 and all(0.0 <= l.get("phase", -1) < 1.0 for l in legs), f"{s}: both legs' phases in [0, 1)")
    ev = [l.get("events", {}).get(e, {"available": False}) for l in legs for e in ("IC", "FF", "HO", "TO")]
    check(all(e["available"] and -0.5 < e["time_to_next_s"] < 2.0 and e["std_s"] > 0 for e in ev),
          f"{s}: countdowns to IC/FF/HO/TO with sigma for both legs")
    pr = p["predicted"]
    ts = pr["t_s"]
    check(abs(ts[0] + 1.0) < 1e-9 and abs(ts[-1] - 1.0) < 1e-9 and len(pr["deg"]) == 6
          and all(sd > 0 for ch in pr["std_deg"] for t, sd in zip(ts, ch) if abs(t) > 0.1),
          f"{s}: predicted angles -1..1 s with std > 0 away from 0 s")
    m = p["measured"]
    check(-1.0 <= m["t_s"][0] < -0.8 and len(m["deg"]) == 6, f"{s}: measured angles over the last second")
    # The trajectory through the current estimate passes near the latest measured angle.
    last = [m["deg"][c][-1] for c in range(6)]
    i0 = min(range(len(ts)), key=lambda i: abs(ts[i]))
    at0 = [pr["deg"][c][i0] for c in range(6)]
    check(max(abs(a - b) for a, b in zip(last, at0)) < 10.0, f"{s}: prediction at 0 s within 10 deg of measured")
    check(p["state"]["mode"] == "tracking" and p["state"]["model_match"], f"{s}: tracking, same model")
check(get("/api/subject/nobody")[0] == 404, "unknown subject: 404")
status, body = get("/api/services")
names = {x["service"] for x in json.loads(body)["services"]} if status == 200 else set()
check({"encoder-bridge", "estimator", "prediction"} <= names, f"/api/services: all three services ({sorted(names)})")

# /events: frames counted over 2 s after the first one.
req = urllib.request.Request(url + "/events?token=" + token)
frames, first, ok_frames = 0, None, True
with urllib.request.urlopen(req, timeout=5) as r:
    check(r.headers.get("Content-Type", "").startswith("text/event-stream"), "/events: text/event-stream")
    while True:
        line = r.readline()
        if not line:
            break
        if not line.startswith(b"data: "):
            continue
        now = time.monotonic()
        if first is None:
            first = now
            continue
        frames += 1
        d = json.loads(line[6:])
        ok_frames &= set(subjects) <= {p["id"] for p in d["subjects"]}
        if now - first >= 2.0:
            break
rate = frames / (time.monotonic() - first) if first else 0.0
print(f"     /events: {frames} frames in {time.monotonic() - first:.2f} s = {rate:.1f} Hz")
check(rate >= 10.0, f"/events rate >= 10 Hz ({rate:.1f})")
check(ok_frames, "/events: every frame has all subjects")

if failures:
    print(f"FAIL: {len(failures)} check(s) failed")
    sys.exit(1)
print("PASS: dashboard HTTP checks")
