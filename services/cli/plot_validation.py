#!/usr/bin/env python3
"""Figures of a `gaitcast validate` run, like Figs. 4-7 of Tanghe et al., from the CSV files the
validator writes into OUTDIR. Usage: plot_validation.py OUTDIR. Needs matplotlib (Debian:
python3-matplotlib). Writes fig4_knee_velocity.png, fig5_time_to_ic.png, fig6_event_errors.png
and fig7_ratios.png into OUTDIR."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

DPI = 85  # keeps each PNG well under 200 KB
FIG4_MAX_S = 8.0   # long trials: Fig. 4 shows the first seconds only (readable)
FIG5_MAX_S = 15.0


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x not in ("", None) else math.nan


def figure_trial(out):
    for r in read_csv(os.path.join(out, "trials.csv")):
        if r["figure"] == "1":
            return r["trial"], num(r["warmup_end_s"])
    return None, math.nan


def title_suffix(metrics):
    return f"{metrics['protocol']}, {metrics['subjects']} subjects, input {metrics['config']['input']['mode']}"


def fig4(out, trial, warm_end, metrics):
    """Fig. 4: measured and predicted knee velocity; predictions of the whole next stride made
    at a few instants (top) and the predicted value at A, B, C against the target time (bottom)."""
    rows = [r for r in read_csv(os.path.join(out, "instants.csv")) if r["trial"] == trial]
    snaps = [r for r in read_csv(os.path.join(out, "fig4_snapshots.csv")) if r["trial"] == trial]
    t = [num(r["t_s"]) for r in rows]
    meas = [math.degrees(num(r["knee_l_meas_now"])) for r in rows]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for ax in (ax1, ax2):
        ax.plot(t, meas, color="tab:blue", lw=1.6, label="measured")
        if not math.isnan(warm_end):
            ax.axvspan(t[0] if t else 0, warm_end, color="0.9", zorder=0, label="warm-up stride")
        ax.set_ylabel("knee_l velocity (deg/s)")
        ax.grid(alpha=0.3)
    by_pred = {}
    for r in snaps:
        by_pred.setdefault(num(r["t_pred_s"]), []).append(r)
    for k, (tp, pts) in enumerate(sorted(by_pred.items())):
        tt = [num(p["t_target_s"]) for p in pts]
        pv = [math.degrees(num(p["predicted"])) for p in pts]
        ax1.plot(tt, pv, color="tab:red", lw=1.0, alpha=0.85, label="predicted next stride" if k == 0 else None)
        ax1.plot([tt[0]], [pv[0]], "o", color="tab:red", ms=3)
        n = len(pts) - 1
        for frac, letter in ((0.1, "A"), (0.5, "B"), (1.0, "C")):
            i = round(frac * n)
            ax1.plot([tt[i]], [pv[i]], "x", color="k", ms=4)
            if k == 0:
                ax1.annotate(letter, (tt[i], pv[i]), textcoords="offset points", xytext=(2, 4), fontsize=8)
    ax1.set_title(f"Fig. 4-like: trial {trial} ({title_suffix(metrics)})", fontsize=10)
    ax1.legend(fontsize=8, loc="upper right")
    colors = {"0.1": "tab:green", "0.5": "tab:orange", "1.0": "tab:red"}
    for h, letter in (("0.1", "A"), ("0.5", "B"), ("1.0", "C")):
        tt = [num(r[f"knee_l_target_{h}"]) for r in rows]
        pv = [math.degrees(num(r[f"knee_l_pred_{h}"])) for r in rows]
        # Points, not lines: consecutive instants' targets move back in time when the stride
        # estimate shortens, and lines would draw loops.
        ax2.plot(tt, pv, ".", color=colors[h], ms=2.0, label=f"predicted {letter} ({float(h) * 100:.0f} % stride ahead)")
    if t and t[-1] - t[0] > FIG4_MAX_S:
        ax2.set_xlim(t[0], t[0] + FIG4_MAX_S)
        ax1.set_title(f"Fig. 4-like: trial {trial}, first {FIG4_MAX_S:.0f} s ({title_suffix(metrics)})", fontsize=10)
    ax2.set_xlabel("time (s), predictions drawn at their target time")
    ax2.legend(fontsize=8, loc="upper right", markerscale=4)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig4_knee_velocity.png"), dpi=DPI)
    plt.close(fig)


def fig5(out, trial, warm_end, metrics):
    """Fig. 5: predicted vs true time to the next IC, both legs."""
    rows = [r for r in read_csv(os.path.join(out, "instants.csv")) if r["trial"] == trial]
    t = [num(r["t_s"]) for r in rows]
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for ax, leg in zip(axes, ("l", "r")):
        ax.plot(t, [num(r[f"ttic_{leg}_true"]) for r in rows], color="tab:red", lw=1.6, label="true time to IC")
        ax.plot(t, [num(r[f"ttic_{leg}_nextcycle"]) for r in rows], color="tab:blue", lw=1.0,
                label="predicted (next-cycle, eq. 36)")
        ax.plot(t, [num(r[f"ttic_{leg}_grace"]) for r in rows], color="tab:cyan", lw=0.8, ls="--",
                label="predicted (grace)")
        if not math.isnan(warm_end):
            ax.axvspan(t[0] if t else 0, warm_end, color="0.9", zorder=0, label="warm-up stride")
        ax.set_ylabel(f"time to IC, {'left' if leg == 'l' else 'right'} (s)")
        ax.grid(alpha=0.3)
    axes[0].set_title(f"Fig. 5-like: trial {trial} ({title_suffix(metrics)})", fontsize=10)
    axes[0].legend(fontsize=8, loc="upper right")
    if t and t[-1] - t[0] > FIG5_MAX_S:
        axes[1].set_xlim(t[0], t[0] + FIG5_MAX_S)
        axes[0].set_title(f"Fig. 5-like: trial {trial}, first {FIG5_MAX_S:.0f} s ({title_suffix(metrics)})", fontsize=10)
    axes[1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_time_to_ic.png"), dpi=DPI)
    plt.close(fig)


def fig6(out, metrics):
    """Fig. 6: event error box plots (box 25-75 %, whiskers 5-95 %, median line), main block."""
    rows = [r for r in read_csv(os.path.join(out, "event_errors.csv")) if r["block"] == "main"]
    default = metrics["default_event_rule"]
    series = [("latent", default), ("latent", "next-cycle" if default == "grace" else "grace"), ("baseline", default)]
    labels = {("latent", default): f"latent, {default}",
              series[1]: f"latent, {series[1][1]}", ("baseline", default): f"mean only, {default}"}
    colors = ["tab:blue", "tab:cyan", "tab:gray"]
    events = [e for e in ("IC", "FF", "HO", "TO") if any(r["event"] == e for r in rows)]
    fig, ax = plt.subplots(figsize=(9, 4.8))
    width = 0.25
    lo, hi = 0.0, 0.0
    for k, (model, rule) in enumerate(series):
        data, pos, outl = [], [], []
        for i, e in enumerate(events):
            v = [num(r["error_ms"]) for r in rows if r["event"] == e and r["model"] == model and r["rule"] == rule]
            data.append(v)
            pos.append(i + (k - 1) * width)
            outl.append(sum(1 for x in v if abs(x) > 1000))
        bp = ax.boxplot(data, positions=pos, widths=width * 0.9, whis=(5, 95), showfliers=False, patch_artist=True,
                        medianprops={"color": "red"})
        for b in bp["boxes"]:
            b.set_facecolor(colors[k])
            b.set_alpha(0.6)
        for w in bp["whiskers"]:
            lo, hi = min(lo, w.get_ydata().min()), max(hi, w.get_ydata().max())
        ax.plot([], [], "s", color=colors[k], alpha=0.6, label=labels[(model, rule)])
        for p, n in zip(pos, outl):
            if n:
                ax.annotate(f"{n} > 1 s", (p, 0), xytext=(0, -30), textcoords="offset points", ha="center", fontsize=7)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(range(len(events)))
    ax.set_xticklabels(events)
    ax.set_ylim(lo - 20, hi + 20)
    ax.set_ylabel("predicted − true event time (ms), 0.2 s ahead")
    ax.set_title(f"Fig. 6-like: event prediction errors ({title_suffix(metrics)}); whiskers 5-95 %", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_event_errors.png"), dpi=DPI)
    plt.close(fig)


def fig7(out, metrics):
    """Fig. 7: ratio latent / mean-only of trajectory error std (per joint, signal, horizon) and of
    the event IQRs; below 1 = the latent variables help."""
    rows = read_csv(os.path.join(out, "ratios.csv"))
    traj = [r for r in rows if r["kind"] == "trajectory_std"]
    ev = [r for r in rows if r["kind"] == "event_iqr"]
    sym = {"angle": "q", "velocity": "q'", "acceleration": "q''", "jerk": "q'''"}
    groups = []
    for r in traj:
        j, s, _ = r["name"].split("/")
        if (j, s) not in groups:
            groups.append((j, s))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    colors = {"0.1": "tab:green", "0.5": "tab:orange", "1.0": "tab:red"}
    for k, h in enumerate(("0.1", "0.5", "1.0")):
        xs, ys = [], []
        for i, (j, s) in enumerate(groups):
            r = next(x for x in traj if x["name"] == f"{j}/{s}/{h}")
            xs.append(i + (k - 1) * 0.27)
            ys.append(num(r["ratio"]))
        ax.bar(xs, ys, width=0.27, color=colors[h], label=f"trajectory std, {'ABC'[k]} ({float(h) * 100:.0f} %)")
    base = len(groups) + 0.5
    for i, r in enumerate(ev):
        ax.bar(base + i, num(r["ratio"]), width=0.6, color="tab:purple", label="event IQR" if i == 0 else None)
    ax.axhline(1.0, color="k", lw=0.8)
    top = max([num(r["ratio"]) for r in rows if not math.isnan(num(r["ratio"]))] + [1.0])
    ax.set_ylim(0, top * 1.35)  # room for the legend above the bars
    ax.set_xticks(list(range(len(groups))) + [base + i for i in range(len(ev))])
    ax.set_xticklabels([f"{j}\n{sym[s]}" for j, s in groups] + [r["name"] for r in ev], fontsize=8)
    ax.set_ylabel("latent / mean-only")
    ax.set_title(f"Fig. 7-like: latent vs mean-only ({title_suffix(metrics)}); paper w/o exo: 0.70-0.95",
                 fontsize=10)
    ax.legend(fontsize=8, ncol=4, loc="upper left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7_ratios.png"), dpi=DPI)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_validation.py OUTDIR")
    out = sys.argv[1]
    with open(os.path.join(out, "metrics.json")) as f:
        metrics = json.load(f)
    trial, warm_end = figure_trial(out)
    if trial:
        fig4(out, trial, warm_end, metrics)
        fig5(out, trial, warm_end, metrics)
    fig6(out, metrics)
    fig7(out, metrics)
    print(f"[plot] figures written to {out}")


if __name__ == "__main__":
    main()
