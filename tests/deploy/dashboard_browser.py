#!/usr/bin/env python3
"""Drives headless Chromium over its DevTools pipe (--remote-debugging-pipe: JSON messages
ending in NUL on fds 3/4; Python's standard library only) for tests/deploy/dashboard_test.sh.

  dashboard_browser.py CHROMIUM URL PROFILE_DIR DOM_OUT PNG_OUT SUBJECT...
Opens URL, waits (deadline 40 s) until every SUBJECT's panel has rendered >= 10 /events
frames, then saves the page's HTML and a screenshot. A headless --dump-dom/--screenshot would
shoot at the load event, which does not wait for the stream: too early on a loaded machine.
"""
import base64
import json
import os
import subprocess
import sys
import time

chromium, url, profile, dom_out, png_out = sys.argv[1:6]
subjects = sys.argv[6:]
to_chrome_r, to_chrome_w = os.pipe()
from_chrome_r, from_chrome_w = os.pipe()


def child_fds():  # the pipe ends as fds 3 (commands) and 4 (replies) of chromium
    os.dup2(to_chrome_r, 3)
    os.dup2(from_chrome_w, 4)


proc = subprocess.Popen([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                         "--disable-extensions", "--hide-scrollbars", "--window-size=1480,1020",
                         "--remote-debugging-pipe", "--user-data-dir=" + profile, "about:blank"],
                        pass_fds=(3, 4), preexec_fn=child_fds, stdout=subprocess.DEVNULL,
                        stderr=open(profile + ".log", "w"))
os.close(to_chrome_r)
os.close(from_chrome_w)
buf = b""
next_id = 0


def call(method, params=None, session=None, timeout=20.0):
    global buf, next_id
    next_id += 1
    msg = {"id": next_id, "method": method, "params": params or {}}
    if session:
        msg["sessionId"] = session
    os.write(to_chrome_w, json.dumps(msg).encode() + b"\0")
    deadline = time.monotonic() + timeout
    import select
    while time.monotonic() < deadline:
        while b"\0" in buf:
            raw, buf = buf.split(b"\0", 1)
            reply = json.loads(raw)
            if reply.get("id") == next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
        ready, _, _ = select.select([from_chrome_r], [], [], 0.5)
        if ready:
            chunk = os.read(from_chrome_r, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe")
            buf += chunk
    raise RuntimeError(f"{method}: no reply in {timeout} s")


rc = 1
try:
    target = call("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    call("Page.enable", session=session)
    call("Page.navigate", {"url": url}, session=session)
    probe = ("JSON.stringify(Array.from(document.querySelectorAll('section.panel')).map("
             "p => [p.dataset.subject, Number(p.dataset.frames || 0)]))")
    deadline = time.monotonic() + 40.0
    seen = {}
    while time.monotonic() < deadline:
        res = call("Runtime.evaluate", {"expression": probe, "returnByValue": True}, session=session)
        seen = dict(json.loads(res["result"].get("value") or "[]"))
        if all(seen.get(s, 0) >= 10 for s in subjects):
            break
        time.sleep(0.2)
    print(f"     panels and frames rendered: {seen}")
    html = call("Runtime.evaluate", {"expression": "document.documentElement.outerHTML", "returnByValue": True},
                session=session)["result"]["value"]
    with open(dom_out, "w", encoding="utf-8") as f:
        f.write(html)
    shot = call("Page.captureScreenshot", {"format": "png"}, session=session)["data"]
    with open(png_out, "wb") as f:
        f.write(base64.b64decode(shot))
    rc = 0
except Exception as e:  # reported; the shell checks the files
    print(f"FAIL browser: {e}")
finally:
    try:
        call("Browser.close", timeout=5.0)
    except Exception:
        pass
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
sys.exit(rc)
