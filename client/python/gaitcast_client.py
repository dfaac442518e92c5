"""gaitcast_client: gaitcast's gait events and horizon predictions from Python.

ctypes over the C API of libgaitcast_client (<gaitcast/client.h>; semantics, statuses and
threads as in <gaitcast/client.hpp>), nothing compiled, nothing outside the standard library.

    import gaitcast_client as gc
    with gc.Client("walker", domain=0) as client:
        client.wait_for_service(5.0)
        status, events = client.latest_events()
        if status == gc.OK:
            print(events.legs[0].events[gc.IC].time_to_next_s)
        status, horizon = client.horizon([0.1, 0.2])

Every query returns (status, data); status is one of the constants below (OK = 0). The data
is filled also for NOT_LOCKED and STALE (the old data). Errors of the call itself (bad
options, DDS entities not created) raise GaitcastError.

The library is found through $GAITCAST_CLIENT_LIBRARY, else next to the installed module
(the prefix's library folder), else by the dynamic loader's search path.
"""
import ctypes
import os

JOINTS, LEGS, EVENTS, MAX_HORIZONS = 6, 2, 4, 64
IC, FF, HO, TO = range(4)
JOINT_NAMES = ("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r")
SIGNAL_ANGLE, SIGNAL_VELOCITY, SIGNAL_ACCELERATION, SIGNAL_JERK = 1, 2, 4, 8
(OK, NOT_LOCKED, NO_ESTIMATE, STALE, SERVICE_ABSENT, TIMED_OUT, UNKNOWN_SUBJECT, BAD_REQUEST, CLOSED,
 ERROR) = range(10)
INVALID_ARGUMENT, CREATE_FAILED = -1, -2

_c_int32, _c_int64, _c_uint32, _c_uint64, _c_double = (ctypes.c_int32, ctypes.c_int64, ctypes.c_uint32,
                                                        ctypes.c_uint64, ctypes.c_double)


class GaitcastError(RuntimeError):
    pass


class Options(ctypes.Structure):
    _fields_ = [("subject", ctypes.c_char * 33), ("domain", _c_int32), ("profiles_file", ctypes.c_char * 256),
                ("profile", ctypes.c_char * 64), ("shared_memory", _c_int32), ("client_id", ctypes.c_char * 33),
                ("request_timeout_ms", _c_int32), ("stale_after_ms", _c_int32),
                ("health_stale_after_ms", _c_int32), ("exclusive_ownership", _c_int32)]


class EventForecast(ctypes.Structure):
    _fields_ = [("available", _c_int32), ("time_to_next_s", _c_double), ("time_to_next_std_s", _c_double),
                ("predicted_stamp_ns", _c_int64)]


class LegEvents(ctypes.Structure):
    _fields_ = [("phase", _c_double), ("events", EventForecast * EVENTS)]


class Events(ctypes.Structure):
    _fields_ = [("seq", _c_uint64), ("stamp_ns", _c_int64), ("received_mono_ns", _c_int64),
                ("joint_publish_mono_ns", _c_int64), ("locked", _c_int32), ("bridging_gap", _c_int32),
                ("legs", LegEvents * LEGS)]


class GaitState(ctypes.Structure):
    _fields_ = [("seq", _c_uint64), ("stamp_ns", _c_int64), ("received_mono_ns", _c_int64), ("mode", _c_int32),
                ("locked", _c_int32), ("bridging_gap", _c_int32), ("conforming", _c_int32), ("v_hz", _c_double),
                ("v_std_hz", _c_double), ("s_l", _c_double), ("s_r", _c_double), ("s_l_std", _c_double),
                ("s_r_std", _c_double), ("angle_rad", _c_double * JOINTS), ("angle_valid", _c_int32 * JOINTS),
                ("compute_ns", _c_int64), ("sensed_events_used", _c_uint64)]


class HorizonPoint(ctypes.Structure):
    _fields_ = [("horizon_s", _c_double), ("target_stamp_ns", _c_int64)] + [
        (name, _c_double * JOINTS) for name in
        ("angle_rad", "angle_std_rad", "velocity_rad_s", "velocity_std_rad_s", "acceleration_rad_s2",
         "acceleration_std_rad_s2", "jerk_rad_s3", "jerk_std_rad_s3")]


class Horizon(ctypes.Structure):
    _fields_ = [("state_seq", _c_uint64), ("state_stamp_ns", _c_int64), ("estimate_age_ns", _c_int64),
                ("round_trip_ns", _c_int64), ("locked", _c_int32), ("bridging_gap", _c_int32),
                ("angle_valid", _c_int32 * JOINTS), ("signal_mask", _c_uint32), ("count", _c_uint32),
                ("points", HorizonPoint * MAX_HORIZONS), ("detail", ctypes.c_char * 65)]


class ServiceHealth(ctypes.Structure):
    _fields_ = [("service", ctypes.c_char * 33), ("instance", ctypes.c_char * 33), ("detail", ctypes.c_char * 129),
                ("health", _c_int32), ("received_mono_ns", _c_int64), ("uptime_ns", _c_int64),
                ("subjects", _c_uint32), ("received", _c_uint64), ("rejected", _c_uint64), ("dropped", _c_uint64),
                ("published", _c_uint64), ("latency_p50_ns", _c_int64), ("latency_p99_ns", _c_int64)]


EVENTS_CALLBACK = ctypes.CFUNCTYPE(None, ctypes.POINTER(Events), ctypes.c_void_p)
HORIZON_CALLBACK = ctypes.CFUNCTYPE(None, ctypes.c_int, ctypes.POINTER(Horizon), ctypes.c_void_p)


def _load():
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.environ.get("GAITCAST_CLIENT_LIBRARY", ""),
                  os.path.join(here, "@GAITCAST_PY_TO_LIB@", "@GAITCAST_CLIENT_SONAME@"), "@GAITCAST_CLIENT_SONAME@"]
    errors = []
    for path in candidates:
        if not path or (os.sep in path and not os.path.exists(path)):
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            errors.append(str(e))
    raise GaitcastError("libgaitcast_client not found (set GAITCAST_CLIENT_LIBRARY): " + "; ".join(errors))


_lib = _load()
_P = ctypes.POINTER
for _name, _args in {
        "gaitcast_client_options_init": [_P(Options), ctypes.c_char_p],
        "gaitcast_client_create": [_P(Options), _P(ctypes.c_void_p)],
        "gaitcast_client_wait_for_service": [ctypes.c_void_p, _c_int32],
        "gaitcast_client_latest_events": [ctypes.c_void_p, _P(Events)],
        "gaitcast_client_on_events": [ctypes.c_void_p, EVENTS_CALLBACK, ctypes.c_void_p],
        "gaitcast_client_gait_state": [ctypes.c_void_p, _P(GaitState)],
        "gaitcast_client_horizon": [ctypes.c_void_p, _P(_c_double), _c_uint32, _c_uint32, _c_int32, _P(Horizon)],
        "gaitcast_client_horizon_async": [ctypes.c_void_p, _P(_c_double), _c_uint32, _c_uint32, _c_int32,
                                          HORIZON_CALLBACK, ctypes.c_void_p],
        "gaitcast_client_service_health": [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p, _P(ServiceHealth)],
}.items():
    getattr(_lib, _name).argtypes = _args
    getattr(_lib, _name).restype = ctypes.c_int
_lib.gaitcast_client_destroy.argtypes = [ctypes.c_void_p]
_lib.gaitcast_client_destroy.restype = None
_lib.gaitcast_client_last_error.restype = ctypes.c_char_p
_lib.gaitcast_status_name.argtypes = [ctypes.c_int]
_lib.gaitcast_status_name.restype = ctypes.c_char_p


def status_name(status):
    return _lib.gaitcast_status_name(status).decode()


def _check(rc):
    if rc < 0:
        raise GaitcastError("%s: %s" % (status_name(rc), _lib.gaitcast_client_last_error().decode()))
    return rc


class Client:
    """One subject's events, state and horizons (gaitcast::client::Client). Callbacks run on
    the client's own threads (client.hpp), so they hold the GIL while they run: keep them short."""

    def __init__(self, subject, domain=None, profile=None, profiles_file=None, client_id=None,
                 request_timeout_s=None, stale_after_s=None, exclusive_ownership=None):
        """exclusive_ownership: read with EXCLUSIVE ownership, as the services run as primary and
        standby (dds.ownership = exclusive); None: from GAITCAST_DDS_OWNERSHIP, else shared."""
        opts = Options()
        _check(_lib.gaitcast_client_options_init(ctypes.byref(opts), subject.encode()))
        if domain is not None:
            opts.domain = domain
        if profile is not None:
            opts.profile = profile.encode()
        if profiles_file is not None:
            opts.profiles_file = profiles_file.encode()
        if client_id is not None:
            opts.client_id = client_id.encode()
        if request_timeout_s is not None:
            opts.request_timeout_ms = int(request_timeout_s * 1000)
        if stale_after_s is not None:
            opts.stale_after_ms = int(stale_after_s * 1000)
        if exclusive_ownership is not None:
            opts.exclusive_ownership = 1 if exclusive_ownership else 0
        handle = ctypes.c_void_p()
        _check(_lib.gaitcast_client_create(ctypes.byref(opts), ctypes.byref(handle)))
        self._handle = handle
        self._keep = []  # ctypes callback objects must outlive every call of them
        self._pending = []  # the same for horizon_async completions

    def close(self):
        if self._handle:
            _lib.gaitcast_client_destroy(self._handle)  # waits for running callbacks
            self._handle = None
            self._keep, self._pending = [], []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_handle", None):
            self.close()

    def wait_for_service(self, timeout_s):
        return _check(_lib.gaitcast_client_wait_for_service(self._handle, int(timeout_s * 1000))) == OK

    def latest_events(self):
        out = Events()
        return _check(_lib.gaitcast_client_latest_events(self._handle, ctypes.byref(out))), out

    def on_events(self, callback):
        """callback(events) on the client's event thread; None removes it."""
        if callback is None:
            _check(_lib.gaitcast_client_on_events(self._handle, EVENTS_CALLBACK(), None))
            return
        fn = EVENTS_CALLBACK(lambda ev, _user: callback(ev.contents))
        self._keep.append(fn)
        _check(_lib.gaitcast_client_on_events(self._handle, fn, None))

    def gait_state(self):
        out = GaitState()
        return _check(_lib.gaitcast_client_gait_state(self._handle, ctypes.byref(out))), out

    def horizon(self, horizons_s, signals=SIGNAL_ANGLE | SIGNAL_VELOCITY, timeout_s=None):
        """(status, Horizon); Horizon.points[:Horizon.count] in request order."""
        arr = (_c_double * len(horizons_s))(*horizons_s)
        out = Horizon()
        timeout_ms = -1 if timeout_s is None else int(timeout_s * 1000)
        rc = _lib.gaitcast_client_horizon(self._handle, arr, len(horizons_s), signals, timeout_ms, ctypes.byref(out))
        return _check(rc), out

    def horizon_async(self, horizons_s, done, signals=SIGNAL_ANGLE | SIGNAL_VELOCITY, timeout_s=None):
        """done(status, horizon) once, on the client's request thread."""
        arr = (_c_double * len(horizons_s))(*horizons_s)
        entry = [None, False]  # the ctypes thunk, completed; pruned at a later call, never in its own

        def call(status, h, _user):
            entry[1] = True
            done(status, h.contents)
        entry[0] = fn = HORIZON_CALLBACK(call)
        self._pending = [e for e in self._pending if not e[1]] + [entry]
        timeout_ms = -1 if timeout_s is None else int(timeout_s * 1000)
        _check(_lib.gaitcast_client_horizon_async(self._handle, arr, len(horizons_s), signals, timeout_ms, fn, None))

    def service_health(self, service, instance="main"):
        out = ServiceHealth()
        rc = _lib.gaitcast_client_service_health(self._handle, service.encode(), instance.encode(), ctypes.byref(out))
        return _check(rc), out
