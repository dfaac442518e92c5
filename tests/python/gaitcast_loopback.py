"""Helpers shared by the Python scripts that start the real services on this host
(tests/bench/service_bench.py, tests/reliability/soak.py, tests/reliability/lossy_link.py).

Network safety: the services and probes they start must use the loopback-only QoS built in
code, so every environment variable that could select a networked DDS profile is removed from
the children's environment (the C++ launcher does the same: tests/system/process.cpp).
"""
import os
import subprocess

UNSAFE_ENV = ("GAITCAST_DDS_PROFILE", "GAITCAST_DDS_DOMAIN", "GAITCAST_DDS_TRANSPORTS",
              "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE", "ROS_DISCOVERY_SERVER")


def rss_kib(pid):
    """Resident set size of a process in KiB, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def loopback_env():
    """This process's environment without the variables that could select a networked profile."""
    e = dict(os.environ)
    for k in UNSAFE_ENV:
        e.pop(k, None)
    return e


def make_model(bin_dir, work):
    """Trains a model on 8 synthetic subjects x 60 s (seed 3) into work/model.json; returns its path."""
    data = os.path.join(work, "synth")
    model = os.path.join(work, "model.json")
    subprocess.run([f"{bin_dir}/gaitcast", "synth", "--subjects", "8", "--duration", "60", "--seed", "3",
                    "--out", data], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=loopback_env())
    subprocess.run([f"{bin_dir}/gaitcast", "train", "--data", data, "--out", model], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=loopback_env())
    return model
