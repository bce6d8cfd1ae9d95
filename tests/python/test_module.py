#!/usr/bin/python3
"""The Python module against the real program: for the same runs its files equal the CLI's bit for bit (tools/h5-same:
every dataset and attribute but /provenance) and its arrays equal the CLI file's datasets; its errors carry the CLI's
messages; KeyboardInterrupt keeps the finished lanes; arrays outlive their result; threads do not change results.

    VIBROSWEEP_CLI=build/vibrosweep PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_module.py
"""

import ctypes
import gc
import importlib.machinery
import importlib.util
import os
import signal
import struct
import subprocess
import sys
import sysconfig
import threading
import time
import zlib

import h5py
import numpy as np
import pytest

import vibrosweep as vs

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
CLI = os.environ.get("VIBROSWEEP_CLI", os.path.join(ROOT, "build", "vibrosweep"))

_loader = importlib.machinery.SourceFileLoader("h5same", os.path.join(ROOT, "tools", "h5-same"))
_spec = importlib.util.spec_from_loader("h5same", _loader)
h5same = importlib.util.module_from_spec(_spec)
_loader.exec_module(h5same)


def cli(*args, ok=True):
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)
    if ok:
        assert r.returncode == 0, r.stderr
    return r


def cli_message(*args):
    """The CLI's error message for a refused command line (stderr without the 'vibrosweep: ' prefix)."""
    r = cli(*args, ok=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("vibrosweep: ")
    return line[len("vibrosweep: "):]


def same_files(a, b, ignore_attr=()):
    diffs = h5same.compare(a, b, ["/provenance"], set(ignore_attr))
    assert not diffs, "\n".join(diffs[:10])


def sweep_pair(tmp_path, cli_args, **kw):
    """The CLI's sweep file and the module's result and file for the same run."""
    ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
    cli("sweep", "--preset", "paper2007", "--quiet", "--out", ref, *cli_args)
    r = vs.sweep("paper2007", progress=False, **kw)
    r.to_hdf5(mine)
    return ref, mine, r


LANE_FIELDS = ["lane_status", "switches", "period", "impacts_per_cycle", "label_code", "lyapunov_max", "lyapunov_err",
               "lyapunov_benettin", "floquet_max", "floquet_arg", "bifurcation_flag", "graze_approach", "grazing_flag"]


def check_arrays(r, ref):
    """The result's arrays equal the datasets of the CLI's file, bit for bit."""
    with h5py.File(ref, "r") as f:
        shape = r.lane_status.shape
        for name in LANE_FIELDS:
            if hasattr(r, name):
                assert getattr(r, name).tobytes() == f[name][()].astype(getattr(r, name).dtype).reshape(shape).tobytes(), name
        np.testing.assert_array_equal(r.offsets, f["impacts/offsets"][()])
        for name in ("time_star", "impulse_star", "duration_star"):
            assert np.ascontiguousarray(getattr(r, name)).tobytes() == f["impacts/" + name][()].tobytes(), name
        assert r.omega_star.tobytes() == f["omega_star"][()][: r.omega_star.size].tobytes()
        if hasattr(r, "label"):
            assert [s.decode() if isinstance(s, bytes) else s for s in f["label"][()]] == list(r.label.ravel())


def test_sweep_equals_the_cli_file(tmp_path):
    ref, mine, r = sweep_pair(tmp_path, ["--omega", "0.5:3.5:97", "--transient", "200", "--record", "20"],
                              omega=(0.5, 3.5, 97), transient=200, record=20)
    same_files(ref, mine)
    check_arrays(r, ref)
    assert r.complete and r.lanes_done == 97 and r.lane_status.shape == (1, 1, 97)


def test_analyzed_chain_with_starts_equals_the_cli_file(tmp_path):
    ref, mine, r = sweep_pair(tmp_path, ["--omega", "1.2:2.4:24", "--transient", "150", "--record", "20", "--analyze",
                                         "--starts", "2", "--chain", "damping.xi0=0.01,0.02"],
                              omega=(1.2, 2.4, 24), transient=150, record=20, analyze=True, starts=2,
                              chain=("damping.xi0", [0.01, 0.02]))
    same_files(ref, mine)
    check_arrays(r, ref)
    assert r.period.shape == (2, 2, 24) and r.attractor_count.shape == (2, 24)
    with h5py.File(ref, "r") as f:
        assert r.attractor.tobytes() == f["starts/attractor"][()].tobytes()


def test_an_array_of_omega_continuation_down_equals_the_cli_file(tmp_path):
    w = np.linspace(1.5, 2.5, 30)
    ref, mine, r = sweep_pair(tmp_path, ["--omega-list", ",".join(repr(float(x)) for x in w), "--transient", "150",
                                         "--record", "16", "--continuation", "down"],
                              omega=w, transient=150, record=16, continuation="down")
    same_files(ref, mine)
    check_arrays(r, ref)


def test_modes_auto_and_precision_auto_equal_the_cli_file(tmp_path):
    ref, mine, r = sweep_pair(tmp_path, ["--omega", "0.5:3.5:130", "--transient", "100", "--record", "16", "--modes",
                                         "auto", "--modes-max", "6", "--modes-pilot", "4", "--precision", "auto"],
                              omega=(0.5, 3.5, 130), transient=100, record=16, modes="auto", modes_max=6,
                              modes_pilot=4, precision="auto")
    same_files(ref, mine, ["seconds"])  # /modes_auto's seconds: the pilot's time, different in every run
    check_arrays(r, ref)
    assert r.modes_auto["chosen"] == r.modes
    with h5py.File(ref, "r") as f:
        np.testing.assert_array_equal(r.precision_used.ravel(), f["precision_used"][()])


def test_trace_equals_the_cli_file(tmp_path):
    ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
    cli("trace", "--preset", "paper2007", "--omega", "1.9", "--transient", "60", "--record", "4", "--out", ref)
    t = vs.trace("paper2007", 1.9, transient=60, record=4)
    t.to_hdf5(mine)
    same_files(ref, mine)
    with h5py.File(ref, "r") as f:
        for name in ("time_star", "y_star", "theta", "gap_star", "base_star", "state", "eta"):
            assert getattr(t, name).tobytes() == f[name][()].tobytes(), name
        assert np.ascontiguousarray(t.impact_impulse_star).tobytes() == f["impacts/impulse_star"][()].tobytes()


def test_map_equals_the_cli_file(tmp_path):
    for y, key in ((("damping.xi1", 0.01, 0.03, 3), "damping.xi1:0.01:0.03:3"), (("contact.kstar", 2.0, 4.0, 2),
                                                                               "contact.kstar:2:4:2")):
        ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
        cli("map", "--preset", "paper2007", "--x", "omega:1:3:12", "--y", key, "--transient", "100", "--record", "16",
            "--quiet", "--out", ref)
        m = vs.map("paper2007", x=(1.0, 3.0, 12), y=y, transient=100, record=16, progress=False)
        m.to_hdf5(mine)
        same_files(ref, mine)
        with h5py.File(ref, "r") as f:
            for name in ("period", "impacts_per_cycle", "label_code", "lyapunov_max", "floquet_max", "impulse_max"):
                assert getattr(m, name).tobytes() == f[name][()].tobytes(), name
        os.remove(ref), os.remove(mine)


def test_modes_equal_the_cli_file(tmp_path):
    ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
    cli("modes", "--preset", "paper2007", "--set", "contact.k=1.33e7", "--grid", "51", "--out", ref)
    ms = vs.modes(vs.Parameters("paper2007").set("contact.k", 1.33e7), grid=51)
    ms.to_hdf5(mine)
    same_files(ref, mine)
    with h5py.File(ref, "r") as f:
        for s in (0, 1):
            for name in ("omega_star", "omega_rad_s", "gamma", "psi", "Y", "Theta", "shapes"):
                assert getattr(ms, name)[s].tobytes() == f[f"state{s}/{name}"][()].tobytes(), (s, name)
        assert ms.T01.tobytes() == f["T01"][()].tobytes() and ms.x.tobytes() == f["x"][()].tobytes()


def test_parameter_errors_carry_the_cli_messages():
    cases = [("contact.k", -2.5), ("damping.xi0", 1.5), ("model.modes", 0), ("beam1.nosuch", 1.25)]
    for key, value in cases:
        with pytest.raises(ValueError) as e:
            vs.Parameters().set(key, value)
        assert str(e.value) == cli_message("modes", "--set", f"{key}={value}")
        assert key.split(".")[1] in str(e.value)
    with pytest.raises(ValueError) as e:
        vs.Parameters({"damping.xi1": -0.5})
    assert str(e.value) == cli_message("modes", "--set", "damping.xi1=-0.5")
    with pytest.raises(ValueError) as e:
        vs.Parameters("nosuch")
    assert str(e.value) == cli_message("modes", "--preset", "nosuch")
    p = vs.Parameters().set("contact.k", 1.33e7)
    assert p["contact.k"] == 1.33e7 and p["damping.xi0"] == 0.01
    with pytest.raises(TypeError):
        p.set("contact.k", "stiff")


def test_a_toml_file_gives_the_cli_files_parameters_and_errors(tmp_path):
    config = tmp_path / "model.toml"
    config.write_text("[contact]\nk = 1.33e7\n[damping]\nxi1 = 0.05\n")
    ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
    cli("modes", "--preset", "paper2007", "--config", config, "--grid", "51", "--out", ref)
    p = vs.Parameters.from_toml(config)
    assert p["contact.k"] == 1.33e7 and p["damping.xi1"] == 0.05
    vs.modes(p, grid=51).to_hdf5(mine)
    same_files(ref, mine)
    config.write_text("[contact]\nk = -1.0\n")
    with pytest.raises(ValueError) as e:
        vs.Parameters.from_toml(config)
    assert str(e.value) == cli_message("modes", "--config", config)
    with pytest.raises(ValueError) as e:
        vs.Parameters.from_toml(tmp_path / "none.toml")
    assert str(e.value) == cli_message("modes", "--config", tmp_path / "none.toml")


def test_sweep_errors_carry_the_cli_messages():
    base = ["sweep", "--preset", "paper2007", "--out", "/tmp/never-written.h5"]
    cases = [(dict(transient=-1), ["--omega", "1:2:4", "--transient", "-1"]),
             (dict(starts=0), ["--omega", "1:2:4", "--starts", "0"]),
             (dict(precision="half"), ["--omega", "1:2:4", "--precision", "half"]),
             (dict(continuation="sideways"), ["--omega", "1:2:4", "--continuation", "sideways"]),
             (dict(spread=0.0), ["--omega", "1:2:4", "--spread", "0"]),
             (dict(chain=("contact.k", [1.0])), ["--omega", "1:2:4", "--chain", "contact.k=1"])]
    for kw, args in cases:
        with pytest.raises(ValueError) as e:
            vs.sweep(omega=(1.0, 2.0, 4), progress=False, **kw)
        assert str(e.value) == cli_message(*base, *args), kw
    with pytest.raises(ValueError) as e:
        vs.sweep(omega=np.array([1.0, float("nan")]), progress=False)
    assert str(e.value) == cli_message(*base, "--omega-list", "1,nan")
    for kw, args in [(dict(omega=(1.0, 2.0, -4)), ["--omega", "1:2:-4"]),
                     (dict(omega=(float("nan"), 2.0, 4)), ["--omega", "nan:2:4"]),
                     (dict(omega=(1.0, 2.0, 4), spread=float("nan")), ["--omega", "1:2:4", "--spread", "nan"]),
                     (dict(omega=(1.0, 2.0, 4), period_tol=float("nan"), analyze=True),
                      ["--omega", "1:2:4", "--period-tol", "nan", "--analyze"])]:
        with pytest.raises(ValueError) as e:
            vs.sweep(progress=False, **kw)
        assert str(e.value) == cli_message(*base, *args), kw
    with pytest.raises(ValueError) as e:
        vs.Parameters().set("contact.k", float("nan"))
    assert str(e.value) == cli_message("modes", "--set", "contact.k=nan")


def test_bad_arguments_are_type_or_value_errors():
    w = np.linspace(1, 2, 8)
    for bad, exc in [(w.astype(np.float32), TypeError), (w.reshape(2, 4), ValueError), (w[::2], ValueError),
                     ((1.0, 2.0, 4.5), TypeError), ("1:2", ValueError), (np.array([], dtype=float), ValueError),
                     (["a"], TypeError)]:
        with pytest.raises(exc):
            vs.sweep(omega=bad, progress=False)
    for kw, exc in [(dict(transient="100"), TypeError), (dict(transient=1.5), TypeError),
                    (dict(threads=-2), ValueError), (dict(record=0), ValueError), (dict(modes_tol=0.1), ValueError),
                    (dict(progress="yes"), TypeError)]:
        with pytest.raises(exc):
            vs.sweep(omega=w, **kw)
    with pytest.raises(TypeError):
        vs.sweep(params=3.0, omega=w, progress=False)
    with pytest.raises(TypeError):
        vs.trace(omega="1.9")


def interrupted(call, delay=0.5):
    """Runs call() with SIGINT sent to this process `delay` s after it starts (from a timer thread); returns the
    Interrupted it raised and the seconds from the signal to the return."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    sent = []
    timer = threading.Timer(delay, lambda: (sent.append(time.monotonic()), os.kill(os.getpid(), signal.SIGINT)))
    try:
        timer.start()
        with pytest.raises(vs.Interrupted) as e:
            call()
        back = time.monotonic()
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert sent and isinstance(e.value, KeyboardInterrupt)
    return e.value, back - sent[0]


def test_keyboard_interrupt_keeps_the_finished_lanes(tmp_path):
    n = 20000  # about a minute on two cores: the signal comes long before the end
    e, latency = interrupted(lambda: vs.sweep(omega=(0.5, 3.5, n), transient=400, record=20, threads=2,
                                              progress=False))
    r = e.result
    assert not r.complete and 0 < r.lanes_done < n, r.lanes_done
    # One block (8 lanes x 420 periods) takes milliseconds; the rest of the run would take most of a minute.
    assert latency < 1.0, latency
    # The finished lanes are those of the CLI's run of just those frequencies.
    ref, mine = str(tmp_path / "cli.h5"), str(tmp_path / "py.h5")
    cli("sweep", "--omega", f"0.5:3.5:{n}", "--transient", "400", "--record", "20", "--lanes", f"0:{r.lanes_done}",
        "--quiet", "--out", ref)
    check_arrays(r, ref)
    r.to_hdf5(mine)
    with h5py.File(mine, "r") as f:
        assert f.attrs["complete"] == 0 and f.attrs["lanes_done"] == r.lanes_done
        assert (f["lane_status"][r.lanes_done:] == 4).all()
    assert not os.path.exists(mine + ".parts")


def test_keyboard_interrupt_stops_a_map_and_keeps_its_finished_cells(tmp_path):
    e, latency = interrupted(lambda: vs.map(x=(0.5, 3.5, 400), y=("damping.xi1", 0.01, 0.05, 40), transient=400,
                                            record=16, threads=2, progress=False))
    m = e.result
    assert not m.complete and latency < 1.0, latency
    assert m.period.shape == (40, 400) and (m.label_code[-1] == 7).all()  # the last row never ran: class failed
    m.to_hdf5(str(tmp_path / "map.h5"))
    with h5py.File(tmp_path / "map.h5", "r") as f:
        assert f.attrs["complete"] == 0 and 0 < f.attrs["cells_done"] < 40 * 400
        assert f["period"][()].tobytes() == m.period.tobytes()


def test_arrays_are_views_that_outlive_their_result():
    r = vs.sweep(omega=(1.0, 3.0, 40), transient=100, record=20, analyze=True, progress=False)
    impulse, period, status = r.impulse_star, r.period, r.lane_status
    assert not impulse.flags.owndata and not period.flags.writeable
    lane = int(np.argmax(np.diff(r.offsets) > 0))
    assert np.shares_memory(r.impacts(lane).impulse_star, impulse)
    kept = [a.copy() for a in (impulse, period, status)]
    del r
    gc.collect()
    junk = [np.full(1 << 16, 7.0) for _ in range(64)]  # reuse of freed memory would show
    for a, b in zip((impulse, period, status), kept):
        np.testing.assert_array_equal(a, b)
    del junk


def test_one_and_two_threads_give_the_same_results(tmp_path):
    kw = dict(omega=(0.5, 3.5, 64), transient=150, record=20, analyze=True, progress=False)
    one, two = vs.sweep(threads=1, **kw), vs.sweep(threads=2, **kw)
    one.to_hdf5(str(tmp_path / "1.h5")), two.to_hdf5(str(tmp_path / "2.h5"))
    same_files(str(tmp_path / "1.h5"), str(tmp_path / "2.h5"))
    assert one.impulse_star.tobytes() == two.impulse_star.tobytes()


def test_threads_zero_after_threads_one_runs_on_the_default_count():
    gomp = ctypes.CDLL("libgomp.so.1")  # the OpenMP runtime the module runs on, already loaded in this process
    default = gomp.omp_get_max_threads()
    if default < 2:
        pytest.skip("one OpenMP thread by default: nothing to tell apart")
    kw = dict(omega=(1.0, 2.0, 16), transient=20, record=5, progress=False)
    vs.sweep(threads=1, **kw)
    assert gomp.omp_get_max_threads() == 1  # the sweep set the process-wide count, and this sees it
    vs.sweep(threads=0, **kw)
    assert gomp.omp_get_max_threads() == default


def test_progress_callback_and_its_exceptions():
    calls = []
    vs.sweep(omega=(1.0, 2.0, 32), transient=50, record=10, progress=lambda d, t, s: calls.append((d, t)))
    assert calls and calls[-1] == (32, 32) and all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))

    def fail(done, total, seconds):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        vs.sweep(omega=(1.0, 2.0, 32), transient=50, record=10, progress=fail)


def test_progress_true_draws_a_tqdm_bar_and_none_draws_none_off_a_terminal(capsys):
    pytest.importorskip("tqdm")
    vs.sweep(omega=(1.0, 2.0, 32), transient=50, record=10, progress=True)
    err = capsys.readouterr().err
    assert "32/32" in err and "lane" in err, err
    vs.sweep(omega=(1.0, 2.0, 32), transient=50, record=10)  # stderr is captured here, not a terminal
    assert capsys.readouterr().err == ""


def test_cmake_install_puts_an_importable_package_into_the_prefix(tmp_path):
    build = os.environ.get("VIBROSWEEP_BUILD")
    if not build:
        pytest.skip("VIBROSWEEP_BUILD (the build tree) not given")
    prefix = tmp_path / "prefix"
    r = subprocess.run([os.environ.get("VIBROSWEEP_CMAKE", "cmake"), "--install", build, "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    # The prefix's site-packages as the interpreter itself names it, and an environment without the build tree.
    site = sysconfig.get_path("purelib", "posix_prefix", {"base": str(prefix)})
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site
    code = ("import vibrosweep as vs; r = vs.sweep(omega=(1.0, 2.0, 8), transient=20, record=5, progress=False); "
            "print(vs.__file__); print(r.lanes_done)")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    where, lanes = r.stdout.split()
    assert where == os.path.join(site, "vibrosweep", "__init__.py") and lanes == "8"


def test_a_sweep_releases_the_gil():
    count, done = [0], threading.Event()
    worker = threading.Thread(target=lambda: (vs.sweep(omega=(0.5, 3.5, 2000), transient=300, record=10, threads=1,
                                                        progress=False), done.set()))
    worker.start()
    time.sleep(0.05)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 0.3 and not done.is_set():
        count[0] += 1
    worker.join()
    assert count[0] > 10000, count[0]


def test_to_xarray_labels_the_arrays():
    xr = pytest.importorskip("xarray")
    r = vs.sweep(omega=(1.0, 2.0, 8), transient=50, record=10, analyze=True, starts=2, progress=False)
    ds = r.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds.period.dims == ("chain", "start", "omega_star")
    np.testing.assert_array_equal(ds.omega_star.values, r.omega_star)
    np.testing.assert_array_equal(ds.impacts.values.ravel(), np.diff(r.offsets))


def png_ok(path):
    """A PNG whose chunks' CRCs hold and that has an image header and an end."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, kinds = 8, []
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        assert zlib.crc32(data[at + 4:at + 8 + n]) == struct.unpack(">I", data[at + 8 + n:at + 12 + n])[0]
        kinds.append(kind)
        at += 12 + n
    return kinds[0] == b"IHDR" and kinds[-1] == b"IEND" and b"IDAT" in kinds


def test_the_fig7a_example_writes_its_png_with_the_papers_peaks(tmp_path):
    """Run as a user runs it: no arguments, from another directory; its PNG and the peaks of the paper's Fig. 7(a)."""
    script = os.path.join(ROOT, "docs", "examples", "fig7a.py")
    r = subprocess.run([sys.executable, script], cwd=tmp_path, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr
    assert png_ok(tmp_path / "fig7a.png")
    peaks = {}
    for line in r.stdout.splitlines():  # "n = 1 peak: omega* = 1.3587, I* = 4.4e-04"
        name, rest = line.split(" peak: ")
        w, i = (float(part.split(" = ")[1]) for part in rest.split(", "))
        peaks[name] = (w, i)
    # The paper on Fig. 7(a): n = 1 at 1.36, n = 2 at exactly twice it (2.72) with 20% of its amplitude.
    assert abs(peaks["n = 1"][0] - 1.36) < 0.005 and abs(peaks["n = 2"][0] - 2.72) < 0.005, peaks
    assert abs(peaks["n = 2"][1] / peaks["n = 1"][1] - 0.20) < 0.03, peaks
