"""The analysis and the bounds of tests/reliability/lossy_link.py. Times are CLOCK_MONOTONIC ns,
one clock for both namespaces; the lines are gaitcast-link-probe's (link_probe.cpp)."""
import json

# Bounds, with margin for a shared 2-core host (docs/reliability.md "Lossy and interrupted link").
DELIVERED_MIN = {5: 0.95, 20: 0.85}      # fraction of the estimator's steps that became events
E2E_P99_MAX_MS = {5: 150.0, 20: 200.0}   # JointState publication -> GaitEvents at the controller
STALE_FLAG_MAX_MS = 450.0   # partition start -> the client says not ok (stale_after 250 ms, G50)
HORIZON_STALE_MAX_MS = 450.0  # partition start -> horizon replies say estimate_stale (max_age_s 0.1)
OLD_AS_FRESH_MS = 400.0     # a poll calling data this old (since its JointState) "ok" is a violation
CURRENT_MS = 50.0           # "current": the controller holds data at most this old
RECOVERY_MAX_MS = 1000.0    # partition end -> current again (issue 13)
EXO_RATE_MIN = 0.95         # GaitStates on the exo side during the partition and the stall, of 100 Hz
SERVICE_RATE_MIN_HZ = 95.0  # estimator and bridge "published" counters across an outage (100 Hz)
MISSED_MAX = 0.05           # estimator steps missing (input gaps) or overrun across an outage
EXO_GAP_MAX_MS = 60.0       # longest pause between two published GaitStates
EXO_LATENCY_P99_MAX_MS = 10.0  # JointState -> GaitState on the exo side: one estimator period
RSS_GROWTH_MAX_KIB = 2048   # estimator and bridge, an outage and its recovery vs just before


class Logs:
    """The two probes' JSON lines, read incrementally while the run goes on."""

    def __init__(self, exo_path, labpc_path):
        self.paths = {"exo": exo_path, "labpc": labpc_path}
        self.offsets = {"exo": 0, "labpc": 0}
        self.lines = {"st": [], "ev": [], "poll": [], "hz": [], "ss": []}

    def read(self):
        for side, path in self.paths.items():
            try:
                with open(path, "rb") as f:
                    f.seek(self.offsets[side])
                    data = f.read()
            except OSError:
                continue
            end = data.rfind(b"\n") + 1  # complete lines only
            self.offsets[side] += end
            for line in data[:end].splitlines():
                j = json.loads(line)
                self.lines[j["k"]].append(j)

    def controller_ok_for(self, seconds):
        self.read()
        polls = self.lines["poll"]
        if not polls or polls[-1]["s"] != "ok":
            return False
        first = len(polls) - 1
        while first > 0 and polls[first - 1]["s"] == "ok":
            first -= 1
        return polls[-1]["t"] - polls[first]["t"] >= seconds * 1e9


def pct(values, q):
    if not values:
        return None
    v = sorted(values)
    return v[int(q * (len(v) - 1))]


def ms(ns):
    return None if ns is None else round(ns / 1e6, 2)


def exo_view(states, start, end):
    """The exoskeleton side between start and end: states published, longest pause, latency."""
    pub = sorted(s["p"] for s in states if start <= s["p"] < end)
    edges = [start] + pub + [end]  # a loop that stops stays paused until the window's end
    gaps = [b - a for a, b in zip(edges, edges[1:])]
    lat = [s["p"] - s["j"] for s in states if start <= s["p"] < end]
    return {"states": len(pub), "rate_fraction": round(len(pub) / ((end - start) / 1e7), 3),
            "max_gap_ms": ms(max(gaps)), "latency_p99_ms": ms(pct(lat, 0.99))}


def step_delivery(states, events, start, end):
    """Steps whose JointState was published in [start, end): offered by the estimator, delivered."""
    offered = {s["js"] for s in states if not s["b"] and start <= s["j"] < end}
    first = {}
    for e in events:
        if e["js"] in offered and e["js"] not in first:
            first[e["js"]] = e["r"] - e["j"]
    e2e = list(first.values())
    return {"offered": len(offered), "delivered": len(first),
            "delivered_fraction": round(len(first) / len(offered), 4) if offered else 0.0,
            "e2e_p50_ms": ms(pct(e2e, 0.5)), "e2e_p99_ms": ms(pct(e2e, 0.99)), "e2e_max_ms": ms(max(e2e) if e2e else None)}


def counters_across(statuses, service, t0, t1):
    """A service's own counters from its last status before t0 to its first after t1: what it did
    while the link was out, whether or not its samples reached anyone then."""
    mine = sorted((s for s in statuses if s["svc"] == service), key=lambda s: s["t"])
    a = next((s for s in reversed(mine) if s["t"] < t0), None)
    b = next((s for s in mine if s["t"] > t1), None)
    if not a or not b:
        return None
    dt = (b["t"] - a["t"]) / 1e9
    return {"seconds": round(dt, 2), "published_hz": round((b["pub"] - a["pub"]) / dt, 1),
            "missing": b["miss"] - a["miss"], "overruns": b["ovr"] - a["ovr"], "dropped": b["drop"] - a["drop"]}


def judge(logs, phases, rss):
    st, ev, polls, hz, ss = (logs.lines[k] for k in ("st", "ev", "poll", "hz", "ss"))
    v = []
    out = {"phases": [], "violations": v}
    for p in phases:
        row = {"name": p["name"], "seconds": round((p["end"] - p["start"]) / 1e9, 2),
               "measured_loss": round(p["dropped"] / p["packets"], 4) if p["packets"] else None,
               "packets": p["packets"], "dropped": p["dropped"], "exo": exo_view(st, p["start"], p["end"])}
        if p["mode"] not in ("partition", "stall"):
            row.update(step_delivery(st, ev, p["start"], p["end"]))
        if isinstance(p["mode"], int):
            n = p["mode"]
            if row["delivered_fraction"] < DELIVERED_MIN[n]:
                v.append(f"{p['name']}: delivered {row['delivered_fraction']:.3f} of steps < {DELIVERED_MIN[n]}")
            if row["e2e_p99_ms"] is None or row["e2e_p99_ms"] > E2E_P99_MAX_MS[n]:
                v.append(f"{p['name']}: e2e p99 {row['e2e_p99_ms']} ms > {E2E_P99_MAX_MS[n]} ms")
        out["phases"].append(row)

    for i, p in enumerate(phases):
        if p["mode"] in ("partition", "stall"):
            out[p["name"]] = outage(p, phases[i + 1], st, ss, polls, hz, rss, v)
    old_fresh = [q["t"] - q["j"] for q in polls if phases[0]["start"] <= q["t"] and q["s"] == "ok"
                 and q["t"] - q["j"] > OLD_AS_FRESH_MS * 1e6]
    out["old_data_called_fresh"] = {"polls": len(old_fresh), "max_age_ms": ms(max(old_fresh) if old_fresh else None)}
    if old_fresh:
        v.append(f"{len(old_fresh)} polls called data older than {OLD_AS_FRESH_MS} ms ok "
                 f"(oldest {out['old_data_called_fresh']['max_age_ms']} ms)")
    return out


def outage(part, rec, st, ss, polls, hz, rss, v):
    """A phase in which nothing crosses the link (part) and the clean phase after it (rec)."""
    name, t0, t1 = part["name"], part["start"], part["end"]
    stale = next((q["t"] for q in polls if q["t"] >= t0 and q["s"] != "ok"), None)
    hz_stale = next((h["t"] for h in hz if h["t"] >= t0 and h["s"] == "stale"), None)
    flag_ns = STALE_FLAG_MAX_MS * 1e6
    ok_during = sum(1 for q in polls if t0 + flag_ns <= q["t"] < t1 and q["s"] == "ok")
    hz_ok_during = sum(1 for h in hz if t0 + flag_ns <= h["t"] < t1 and h["s"] == "ok")
    exo = exo_view(st, t0, t1)
    current = next((q["t"] for q in polls if q["t"] >= t1 and q["s"] == "ok" and q["t"] - q["j"] <= CURRENT_MS * 1e6),
                   None)
    after = [q for q in polls if current is not None and current <= q["t"] < rec["end"]]
    before = [r for r in rss if r["t"] < t0]
    later = [r for r in rss if t0 <= r["t"] < rec["end"]]
    growth = {}
    for proc in ("estimator", "bridge"):
        b = before[-1][proc] if before and before[-1][proc] else None
        m = max((r[proc] for r in later if r[proc]), default=None)
        growth[proc] = {"before_kib": b, "max_after_kib": m, "growth_kib": (m - b) if b and m else None}
    pr = {
        "stale_flagged_after_ms": ms(stale - t0) if stale else None,
        "horizon_stale_after_ms": ms(hz_stale - t0) if hz_stale else None,
        "ok_polls_during": ok_during, "ok_horizon_replies_during": hz_ok_during, "exo": exo,
        "recovery_ms": ms(current - t1) if current else None,
        "ok_fraction_after_recovery": round(sum(q["s"] == "ok" for q in after) / len(after), 3) if after else None,
        "rss": growth,
        "estimator_counters": counters_across(ss, "estimator", t0, t1),
        "estimator_counters_after": counters_across(ss, "estimator", t1, rec["end"] - 1.1e9),
        "bridge_counters": counters_across(ss, "encoder-bridge", t0, t1),
    }
    # Everywhere: the exoskeleton's services keep their 100 Hz (their own counters), the link is
    # current again within RECOVERY_MAX_MS, memory stays flat.
    for proc in ("estimator", "bridge"):
        c = pr[f"{proc}_counters"]
        if not c or c["published_hz"] < SERVICE_RATE_MIN_HZ:
            v.append(f"{name}: the {proc} did not keep {SERVICE_RATE_MIN_HZ} Hz across it ({c})")
        elif proc == "estimator" and c["missing"] + c["overruns"] > MISSED_MAX * 100 * c["seconds"]:
            v.append(f"{name}: the estimator missed {c['missing']} inputs and overran {c['overruns']} steps ({c})")
    c = pr["estimator_counters_after"]  # status periods inside the recovery phase
    if not c or c["published_hz"] < SERVICE_RATE_MIN_HZ:
        v.append(f"after {name}: the estimator did not keep {SERVICE_RATE_MIN_HZ} Hz ({c})")
    if current is None or pr["recovery_ms"] > RECOVERY_MAX_MS:
        v.append(f"after {name}: not current within {RECOVERY_MAX_MS} ms ({pr['recovery_ms']})")
    for proc, g in growth.items():
        if g["growth_kib"] is None or g["growth_kib"] > RSS_GROWTH_MAX_KIB:
            v.append(f"{name}: {proc} RSS grew {g['growth_kib']} KiB (> {RSS_GROWTH_MAX_KIB})")
    if stale is None or pr["stale_flagged_after_ms"] > STALE_FLAG_MAX_MS:
        v.append(f"{name}: the client did not call the data stale within {STALE_FLAG_MAX_MS} ms "
                 f"({pr['stale_flagged_after_ms']})")
    if hz_stale is None or pr["horizon_stale_after_ms"] > HORIZON_STALE_MAX_MS:
        v.append(f"{name}: no estimate_stale horizon reply within {HORIZON_STALE_MAX_MS} ms "
                 f"({pr['horizon_stale_after_ms']})")
    if ok_during or hz_ok_during:
        v.append(f"{name}: {ok_during} polls and {hz_ok_during} horizon replies said ok with no data crossing")
    # Same-host subscribers share the estimator's socket: on a stalled link it must not fill (G35).
    if exo["rate_fraction"] < EXO_RATE_MIN or exo["max_gap_ms"] > EXO_GAP_MAX_MS:
        v.append(f"{name}: the exoskeleton side published {exo['states']} states "
                 f"({exo['rate_fraction']} of 100 Hz), longest pause {exo['max_gap_ms']} ms")
    if exo["latency_p99_ms"] is None or exo["latency_p99_ms"] > EXO_LATENCY_P99_MAX_MS:
        v.append(f"{name}: exo JointState -> GaitState p99 {exo['latency_p99_ms']} ms > {EXO_LATENCY_P99_MAX_MS}")
    return pr


def table(s):
    lines = ["| phase | measured loss | steps delivered | e2e p50 / p99 / max ms | exo states, max gap ms |",
             "|---|---|---|---|---|"]
    for p in s["phases"]:
        d = f"{p['delivered']}/{p['offered']} ({100 * p['delivered_fraction']:.1f} %)" if "offered" in p else "-"
        e = f"{p['e2e_p50_ms']} / {p['e2e_p99_ms']} / {p['e2e_max_ms']}" if "offered" in p else "-"
        loss = f"{100 * p['measured_loss']:.1f} %" if p["measured_loss"] is not None else "-"
        lines.append(f"| {p['name']} | {loss} | {d} | {e} | {p['exo']['states']}, {p['exo']['max_gap_ms']} |")
    for name in ("partition", "stalled link"):
        pr = s.get(name)
        if not pr:
            continue
        lines.append(f"{name}: stale flagged after {pr['stale_flagged_after_ms']} ms, estimate_stale reply after "
                     f"{pr['horizon_stale_after_ms']} ms, recovery {pr['recovery_ms']} ms, exo "
                     f"{pr['exo']['rate_fraction']} of 100 Hz (JointState->GaitState p99 {pr['exo']['latency_p99_ms']} ms,"
                     f" longest pause {pr['exo']['max_gap_ms']} ms as received on the exo), estimator counters "
                     f"{pr['estimator_counters']}, bridge counters {pr['bridge_counters']}, RSS "
                     + ", ".join(f"{k} {g['before_kib']} -> {g['max_after_kib']} KiB" for k, g in pr["rss"].items()))
    o = s["old_data_called_fresh"]
    lines.append(f"old data called fresh: {o['polls']} polls (oldest {o['max_age_ms']} ms)")
    return "\n".join(lines)
