#!/usr/bin/python3
"""Runs of any size through the real CLI: a sweep killed at random moments (SIGKILL, SIGINT, SIGTERM) and resumed
equals the uninterrupted run dataset by dataset; slices joined by merge equal the single run; resume and merge
refuse what they cannot continue or join (exit 2, files untouched); two runs cannot write one output.

The reference is the uninterrupted run of the same command; tools/h5-same compares every dataset and attribute bit for
bit, leaving out /provenance (wall time, command line, host, resume history).
Run: VIBROSWEEP_CLI=build/vibrosweep /usr/bin/python3 tests/python/test_sweep_runs.py
"""
import hashlib
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
CLI = os.environ.get("VIBROSWEEP_CLI", os.path.join(HERE, "..", "..", "build", "vibrosweep"))

import importlib.machinery  # noqa: E402
import importlib.util  # noqa: E402

_loader = importlib.machinery.SourceFileLoader("h5same", os.path.join(HERE, "..", "..", "tools", "h5-same"))
_spec = importlib.util.spec_from_loader("h5same", _loader)
h5same = importlib.util.module_from_spec(_spec)
_loader.exec_module(h5same)

# About 3 s on two cores, in parts of 128 lanes: a kill at a random moment falls inside some part.
JOB = ["sweep", "--preset", "paper2007", "--omega", "0.5:3.5:3001", "--transient", "600", "--record", "20",
       "--analyze", "--starts", "2", "--part-lanes", "128", "--threads", "2", "--quiet"]


def run(args, **kw):
    return subprocess.run([CLI] + args, capture_output=True, text=True, **kw)


def same(a, b):
    diffs = h5same.compare(a, b, ["/provenance"], set())
    assert not diffs, "\n".join(diffs[:10])


def digest(paths):
    h = hashlib.sha256()
    for p in sorted(paths):
        with open(p, "rb") as f:
            h.update(f.read())
    return h.hexdigest()


def tree(d):
    out = []
    for root, _, files in os.walk(d):
        out += [os.path.join(root, f) for f in files]
    return out


def reference(tmp):
    ref = os.path.join(tmp, "ref.h5")
    r = run(JOB + ["--out", ref])
    assert r.returncode == 0, r.stderr
    assert not os.path.exists(ref + ".parts"), "a complete run removes its parts"
    return ref


def test_killed_at_random_moments_and_resumed_equals_the_uninterrupted_run(tmp, ref):
    rng = random.Random(20)
    for n, sig in enumerate([signal.SIGKILL, signal.SIGKILL, signal.SIGKILL, signal.SIGINT, signal.SIGTERM]):
        out = os.path.join(tmp, f"k{n}.h5")
        args = JOB + ["--out", out]
        p = subprocess.Popen([CLI] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(rng.uniform(0.3, 2.0))
        p.send_signal(sig)
        _, err = p.communicate()
        if p.returncode == 0:  # finished before the signal: nothing to resume
            print(f"  signal {sig} came after the end")
            same(out, ref)
            continue
        assert os.path.isdir(out + ".parts"), f"signal {sig}: no parts directory ({err})"
        if sig == signal.SIGKILL:
            assert p.returncode == -signal.SIGKILL
            assert not os.path.exists(out), "the final name appears only for a complete or stopped run"
        else:
            assert p.returncode == 128 + sig, (p.returncode, err)
            assert "--resume" in err, err
        if n == 1:  # a kill during the resume too
            q = subprocess.Popen([CLI] + args + ["--resume"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(0.3)
            q.kill()
            q.wait()
            if q.returncode == 0:
                print("  the kill of the resume came after its end")
                same(out, ref)
                continue
        r = run(args + ["--resume"])
        assert r.returncode == 0, r.stderr
        assert not os.path.exists(out + ".parts")
        left = [f for f in os.listdir(tmp) if f.startswith(f"k{n}.h5.partial")]
        assert not left, f"stale partial files {left}"
        same(out, ref)


def test_slices_merged_equal_the_single_run(tmp, ref):
    parts = []
    for a, b in [(0, 700), (700, 701), (701, 3001)]:
        out = os.path.join(tmp, f"s{a}.h5")
        r = run(JOB + ["--lanes", f"{a}:{b}", "--out", out])
        assert r.returncode == 0, r.stderr
        parts.append(out)
    merged = os.path.join(tmp, "merged.h5")
    r = run(["merge"] + parts[::-1] + ["--out", merged])
    assert r.returncode == 0, r.stderr
    same(merged, ref)
    # Two slices merged make a slice that merges with the third.
    m2 = os.path.join(tmp, "m2.h5")
    assert run(["merge", parts[0], parts[1], "--out", m2]).returncode == 0
    m3 = os.path.join(tmp, "m3.h5")
    assert run(["merge", m2, parts[2], "--out", m3]).returncode == 0
    same(m3, ref)


def test_merge_refuses_overlapping_missing_or_mismatched_slices(tmp):
    job = JOB[:]
    job[job.index("--transient") + 1] = "10"

    def slice_(a, b, record="20"):
        out = os.path.join(tmp, f"x{a}-{b}-{record}.h5")
        args = job[:]
        args[args.index("--record") + 1] = record
        r = run(args + ["--lanes", f"{a}:{b}", "--out", out])
        assert r.returncode == 0, r.stderr
        return out
    a, b, c = slice_(0, 1000), slice_(500, 2000), slice_(2000, 3001)
    other = slice_(1000, 2000, record="21")
    for inputs, why in [([a, b], "overlap"), ([a, c], "in no input"), ([a, other], "another run")]:
        out = os.path.join(tmp, "bad.h5")
        r = run(["merge"] + inputs + ["--out", out])
        assert r.returncode == 2, (inputs, r.returncode, r.stderr)
        assert why in r.stderr, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert not os.path.exists(out)
    r = run(job + ["--lanes", "2000:4000", "--out", os.path.join(tmp, "no.h5")])
    assert r.returncode == 2 and "--lanes" in r.stderr and "3001" in r.stderr, r.stderr


def test_resume_refuses_what_it_cannot_continue(tmp, ref):
    out = os.path.join(tmp, "r.h5")
    r = run(JOB + ["--out", out, "--resume"])
    assert r.returncode == 2 and "nothing to resume" in r.stderr, r.stderr
    p = subprocess.Popen([CLI] + JOB + ["--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    # A second run with the same output is refused while the first holds it.
    r = run(JOB + ["--out", out, "--resume"])
    assert r.returncode == 2 and "another run" in r.stderr, r.stderr
    p.kill()
    p.wait()
    before = digest(tree(out + ".parts"))
    changed = JOB[:]
    changed[changed.index("--record") + 1] = "21"
    r = run(changed + ["--out", out, "--resume"])
    assert r.returncode == 2 and "differs" in r.stderr, r.stderr
    r = run(JOB + ["--set", "contact.k=2e7", "--out", out, "--resume"])
    assert r.returncode == 2 and "differs" in r.stderr, r.stderr
    r = run(JOB + ["--out", out])  # fresh run over an interrupted one
    assert r.returncode == 2 and "--resume" in r.stderr, r.stderr
    assert digest(tree(out + ".parts")) == before, "a refused command changed the parts"
    assert not os.path.exists(out)
    assert run(JOB + ["--out", out, "--resume"]).returncode == 0
    same(out, ref)
    r = run(JOB + ["--out", out, "--resume"])  # complete: nothing left to resume
    assert r.returncode == 2 and "nothing to resume" in r.stderr, r.stderr
    import h5py
    alien = os.path.join(tmp, "alien.h5")  # an HDF5 file of another program where OUT would be
    with h5py.File(alien, "w") as f:
        f["data"] = [1.0, 2.0]
    before = digest([alien])
    r = run(JOB + ["--out", alien, "--resume"])
    assert r.returncode == 2 and "not a sweep file" in r.stderr, r.stderr
    assert digest([alien]) == before


def test_resume_from_a_stopped_runs_file_when_its_parts_are_gone(tmp, ref):
    import shutil
    out = os.path.join(tmp, "stopped.h5")
    p = subprocess.Popen([CLI] + JOB + ["--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate()
    if p.returncode == 0:
        print("  SIGTERM came after the end")
        return
    assert p.returncode == 128 + signal.SIGTERM, err
    shutil.rmtree(out + ".parts")
    changed = JOB[:]
    changed[changed.index("--record") + 1] = "21"
    before = digest([out])
    r = run(changed + ["--out", out, "--resume"])
    assert r.returncode == 2 and "differs" in r.stderr, r.stderr
    assert digest([out]) == before
    r = run(JOB + ["--out", out, "--resume"])
    assert r.returncode == 0, r.stderr
    same(out, ref)


def killed_run(out, after, until_a_part=False):
    """Starts the job writing `out` and SIGKILLs it `after` seconds later (or, with until_a_part, once a part has
    finished too: a sanitized build may finish none in `after`)."""
    p = subprocess.Popen([CLI] + JOB + ["--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(after)
    start = time.monotonic()
    while until_a_part and p.poll() is None and time.monotonic() - start < 120:
        parts = os.listdir(out + ".parts") if os.path.isdir(out + ".parts") else []
        if any(f.startswith("cols-") and ".partial-" not in f for f in parts):
            break
        time.sleep(0.05)
    p.kill()
    p.wait()


def test_damaged_files_in_the_parts_directory(tmp, ref):
    out = os.path.join(tmp, "damaged.h5")
    killed_run(out, 1.0)
    parts = sorted(f for f in os.listdir(out + ".parts") if f.startswith("cols-"))
    if not parts:
        print("  no part finished before the kill")
        return
    with open(os.path.join(out + ".parts", parts[0]), "r+b") as f:  # a part truncated behind the program's back
        f.truncate(100)
    r = run(JOB + ["--out", out, "--resume"])
    assert r.returncode == 0, r.stderr
    assert parts[0] in r.stderr and "computed again" in r.stderr, r.stderr
    same(out, ref)
    killed_run(out + "2", 0.5)
    with open(out + "2.parts/job.h5", "r+b") as f:  # the run's description damaged: refused, nothing changed
        f.truncate(50)
    before = digest(tree(out + "2.parts"))
    r = run(JOB + ["--out", out + "2", "--resume"])
    assert r.returncode == 2 and "job.h5" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert digest(tree(out + "2.parts")) == before


def test_a_snapshot_of_a_run_in_progress(tmp, ref):
    out = os.path.join(tmp, "snap.h5")
    killed_run(out, 1.0, until_a_part=True)
    snap = os.path.join(tmp, "snapshot.h5")
    r = run(["merge", out + ".parts", "--out", snap])
    assert r.returncode == 0, r.stderr
    import h5py
    import numpy as np
    with h5py.File(snap, "r") as s, h5py.File(ref, "r") as f:
        done = s["lane_status"][:] != 4
        assert s.attrs["complete"] == (1 if done.all() else 0)
        assert done.sum() > 0
        assert np.array_equal(s["lane_status"][:][done], f["lane_status"][:][done])
        assert np.array_equal(s["lyapunov_max"][:][done], f["lyapunov_max"][:][done])


MAP = ["map", "--preset", "paper2007", "--x", "omega:1.8:3.2:301", "--y", "contact.k:5e6:4e7:6", "--transient", "400",
       "--record", "20", "--threads", "2", "--quiet"]


def test_a_map_killed_or_stopped_within_a_row_and_resumed_equals_the_uninterrupted_map(tmp):
    ref = os.path.join(tmp, "map-ref.h5")
    t0 = time.monotonic()
    r = run(MAP + ["--out", ref])
    assert r.returncode == 0, r.stderr
    took = time.monotonic() - t0
    for n, sig in enumerate([signal.SIGKILL, signal.SIGINT]):
        out = os.path.join(tmp, f"map{n}.h5")
        p = subprocess.Popen([CLI] + MAP + ["--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(took * (0.3 + 0.3 * n))
        p.send_signal(sig)
        _, err = p.communicate()
        if p.returncode == 0:
            print(f"  map: signal {sig} came after the end")
        else:
            assert os.path.isdir(out + ".parts"), err
            if sig == signal.SIGINT:
                assert p.returncode == 128 + sig, (p.returncode, err)
                import h5py
                with h5py.File(out, "r") as f:  # the finished cells are kept, and match the full map's
                    assert f.attrs["complete"] == 0 and 0 < f.attrs["cells_done"] < 6 * 301
                    with h5py.File(ref, "r") as g:
                        done = f["label_code"][()] != 7
                        assert (f["lyapunov_max"][()][done] == g["lyapunov_max"][()][done]).all()
            r = run(MAP + ["--out", out, "--resume"])
            assert r.returncode == 0, r.stderr
        same(out, ref)


def test_inputs_that_would_overrun_or_destroy_something_are_refused(tmp):
    import h5py
    import numpy as np
    m4 = os.path.join(tmp, "m4.h5")
    assert run(["modes", "--preset", "paper2007", "--modes", "4", "--out", m4]).returncode == 0
    big = os.path.join(tmp, "m101.h5")  # a well-formed modal file of 101 modes per state: more than the kernel holds
    with h5py.File(m4, "r") as src, h5py.File(big, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        dst.attrs["modes"] = 101

        def copy(name, obj):
            if isinstance(obj, h5py.Dataset):
                a = obj[()]
                if name == "x":
                    dst[name] = a
                elif a.ndim == 2 and name == "T01":
                    dst[name] = np.eye(101)
                elif a.ndim == 2:
                    dst[name] = np.resize(a, (101, a.shape[1]))
                elif name.endswith("omega_rad_s") or name.endswith("omega_star"):
                    dst[name] = a[0] * (1 + np.arange(101.0)) ** 2  # ascending, omega_star = omega_rad_s / omega_1
                else:
                    dst[name] = np.resize(a, 101)
        src.visititems(copy)
        w1 = float(src.attrs["omega1_rad_s"])
        for st in ("state0", "state1"):
            dst[st + "/omega_star"][...] = dst[st + "/omega_rad_s"][()] / w1
    for cmd in (["sweep", "--omega", "1:2:3", "--transient", "2", "--record", "2"], ["trace", "--omega", "1.5"]):
        r = run(cmd + ["--modal", big, "--out", os.path.join(tmp, "o.h5")])
        assert r.returncode == 2 and "[1, 100]" in r.stderr, (cmd, r.returncode, r.stderr)
    r = run(["sweep", "--preset", "paper2007", "--omega", "1:inf:3", "--out", os.path.join(tmp, "o.h5")])
    assert r.returncode == 2 and "finite" in r.stderr, r.stderr
    r = run(["sweep", "--preset", "paper2007", "--omega", "1:2:3", "--starts", "2", "--seed", "-1", "--out",
             os.path.join(tmp, "o.h5")])
    assert r.returncode == 2 and "--seed" in r.stderr, r.stderr
    cfg = os.path.join(tmp, "c.toml")
    with open(cfg, "w") as f:
        f.write("[contact]\nk = 1.33e7\n")
    before = digest([m4, cfg])
    for cmd in (["sweep", "--modal", m4, "--omega", "1:2:3", "--out", m4],
                ["sweep", "--config", cfg, "--omega", "1:2:3", "--out", cfg],
                ["trace", "--modal", m4, "--omega", "1.5", "--out", m4],
                ["modes", "--config", cfg, "--out", cfg]):
        r = run(cmd)
        assert r.returncode == 2 and "input" in r.stderr, (cmd, r.stderr)
    assert digest([m4, cfg]) == before, "an input was changed"
    r = run(["sweep", "--modal", m4, "--set", "contact.k=2e7", "--omega", "1:2:3", "--out", os.path.join(tmp, "o.h5")])
    assert r.returncode == 2 and "contact.k" in r.stderr and "--modal" in r.stderr, r.stderr
    r = run(["sweep", "--modal", m4, "--modes", "6", "--omega", "1:2:3", "--out", os.path.join(tmp, "o.h5")])
    assert r.returncode == 2 and "holds 4 modes" in r.stderr, r.stderr
    cut, solved = os.path.join(tmp, "cut.h5"), os.path.join(tmp, "solved.h5")
    grid = ["--omega", "1:2.5:17", "--transient", "20", "--record", "5"]
    assert run(["sweep", "--modal", m4, "--modes", "2", "--out", cut] + grid).returncode == 0
    assert run(["sweep", "--preset", "paper2007", "--modes", "2", "--out", solved] + grid).returncode == 0
    with h5py.File(cut, "r") as a, h5py.File(solved, "r") as b:  # --modes 2 of a 4-mode file: the 2-mode model
        assert a.attrs["modes"] == 2
        assert np.allclose(a["impacts/impulse_star"][()], b["impacts/impulse_star"][()], rtol=1e-9, atol=0)
    for cmd in (["sweep", "--omega", "1:1:1"], ["trace", "--omega", "1"]):  # they aborted with std::bad_alloc
        r = run(cmd + ["--preset", "paper2007", "--transient", "0", "--record", "100000000", "--out",
                       os.path.join(tmp, "o.h5")])
        assert r.returncode == 2 and "--record" in r.stderr and "1e5" in r.stderr, (cmd, r.returncode, r.stderr)
    k0 = os.path.join(tmp, "k0.h5")  # a stop without stiffness is a valid parameter set: its modal file is read back
    assert run(["modes", "--preset", "paper2007", "--set", "contact.k=0", "--out", k0]).returncode == 0
    r = run(["sweep", "--modal", k0, "--omega", "1:2:3", "--transient", "2", "--record", "2", "--out",
             os.path.join(tmp, "o.h5")])
    assert r.returncode == 0, r.stderr
    fifo = os.path.join(tmp, "fifo.toml")
    os.mkfifo(fifo)
    for config in (tmp, fifo, "/dev/zero"):
        r = run(["modes", "--config", config], timeout=20)
        assert r.returncode == 2 and "regular file" in r.stderr, (config, r.stderr)


def run_checks(checks):
    """Runs (name, function) pairs, printing PASS/FAIL each and the count line; exits 1 if any failed."""
    passed = failed = 0
    for name, fn in checks:
        try:
            fn()
            print(f"PASS {name}")
            passed += 1
        except AssertionError as e:
            print(f"FAIL {name}: {e}")
            failed += 1
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


def main():
    tests = [(k, v) for k, v in globals().items() if k.startswith("test_")]
    with tempfile.TemporaryDirectory() as tmp:
        ref = reference(tmp)

        def bound(fn):
            wants_ref = "ref" in fn.__code__.co_varnames[:fn.__code__.co_argcount]
            return (lambda: fn(tmp, ref)) if wants_ref else (lambda: fn(tmp))
        run_checks([(name, bound(fn)) for name, fn in tests])


if __name__ == "__main__":
    main()
