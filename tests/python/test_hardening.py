#!/usr/bin/python3
"""Faults and hostile inputs through the real CLI: a full disk at creation and while merging (one line, exit 2, no
partial file, finished parts resumable), a signal before any work (exit 128 + signal, nothing written), run sizes over
the limits (refused at input time, naming option, value and limit), an allocation failure (one line, no abort) and
values outside the parameter ranges (named with the range).

The full-disk checks mount a small tmpfs in a private mount namespace (`unshare`); where that is not permitted they
are skipped, and say so.
Run: VIBROSWEEP_CLI=build/vibrosweep /usr/bin/python3 tests/python/test_hardening.py
"""
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_sweep_runs import CLI, h5same, run, run_checks, same  # noqa: E402

SMALL = ["--transient", "2", "--record", "2"]
SKIPPED = []


def built_with(marker):
    """Whether the CLI binary holds these bytes (a symbol or compiler note)."""
    with open(CLI, "rb") as f:
        return marker in f.read()


def one_line(stderr):
    lines = [l for l in stderr.splitlines() if l.strip()]
    return len(lines) == 1


def small_fs(tmp, size, script):
    """Runs a sh script with $D a fresh tmpfs of `size` and $R a directory outside it, in a private mount namespace
    (nothing to unmount afterwards); returns $R, or None where no namespace or tmpfs can be made."""
    d, r = tempfile.mkdtemp(dir=tmp), tempfile.mkdtemp(dir=tmp)
    env = dict(os.environ, D=d, R=r, CLI=CLI)
    body = f'mount -t tmpfs -o size={size} tmpfs "$D" || exit 97\nset -u\n{script}'
    if shutil.which("unshare") is None:
        return None
    for ns in (["unshare", "--mount"], ["unshare", "--map-root-user", "--mount"]):
        p = subprocess.run(ns + ["sh", "-c", body], env=env, capture_output=True, text=True)
        if p.returncode == 0:
            return r
        assert p.returncode in (1, 97), p.stderr  # 1: unshare refused; 97: mount refused
    return None


def result(r, name):
    with open(os.path.join(r, name + ".rc")) as f:
        rc = int(f.read())
    with open(os.path.join(r, name + ".err")) as f:
        err = f.read()
    with open(os.path.join(r, name + ".ls")) as f:
        ls = f.read().split()
    return rc, err, ls


def step(name, command):
    """A script line running a CLI command, keeping its exit code, stderr and the tmpfs listing in $R."""
    return (f'"$CLI" {command} > /dev/null 2> "$R/{name}.err"; echo $? > "$R/{name}.rc"; '
            f'ls -A "$D" > "$R/{name}.ls"\n')


def test_no_space_at_creation_refuses_in_one_line_and_leaves_nothing(tmp):
    cmds = {"modes": "modes --modes 2 --out $D/m.h5",
            "sweep": "sweep --omega 1:2:3 " + " ".join(SMALL) + " --out $D/s.h5",
            "trace": "trace --omega 1.5 " + " ".join(SMALL) + " --out $D/t.h5",
            "map": "map --x omega:1:2:2 --y contact.c:0:1e-6:2 " + " ".join(SMALL) + " --out $D/p.h5"}
    script = 'dd if=/dev/zero of="$D/fill" bs=4096 2> /dev/null\n' + "".join(step(n, c) for n, c in cmds.items())
    r = small_fs(tmp, "64k", script)
    if r is None:
        SKIPPED.append("full disk: no private mount namespace with a tmpfs here")
        return
    for name in cmds:
        rc, err, ls = result(r, name)
        assert rc == 2 and one_line(err) and "No space left on device" in err, (name, rc, err)
        assert ls == ["fill"], (name, ls)  # no partial file, no parts directory


def test_disk_full_while_merging_keeps_the_parts_for_resume(tmp):
    job = ["sweep", "--preset", "paper2007", "--omega", "0.5:3.5:2000", "--transient", "5", "--record", "40",
           "--part-lanes", "500", "--threads", "2", "--quiet"]
    ref = os.path.join(tmp, "full-ref.h5")
    assert run(job + ["--out", ref]).returncode == 0
    # 3 MB hold the parts but not them and the merged file together; then the tmpfs grows and --resume merges the
    # parts the failed merge kept.
    args = " ".join(job)
    script = (step("full", f"{args} --out $D/o.h5") + 'mount -o remount,size=32m "$D"\n' +
              step("resume", f"{args} --resume --out $D/o.h5") + 'cp "$D/o.h5" "$R/o.h5"\n')
    r = small_fs(tmp, "3m", script)
    if r is None:
        SKIPPED.append("full disk: no private mount namespace with a tmpfs here")
        return
    rc, err, ls = result(r, "full")
    assert rc == 2 and one_line(err) and "No space left on device" in err, (rc, err)
    assert ls == ["o.h5.parts"], ls  # no output, no partial file: the finished parts only
    rc, err, ls = result(r, "resume")
    assert rc == 0 and ls == ["o.h5"], (rc, err, ls)
    same(os.path.join(r, "o.h5"), ref)


def catches(pid, sig):
    """Whether process pid has a handler for sig (its SigCgt mask in /proc)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            mask = next(int(l.split()[1], 16) for l in f if l.startswith("SigCgt:"))
    except (OSError, StopIteration):
        return False
    return bool(mask >> (sig - 1) & 1)


def interrupted_early(tmp, cmd, sig, after, within):
    """Runs a command and sends sig `after` seconds in, or later once it has a handler for it, but no later than
    `within` seconds; returns (returncode, files left, stderr)."""
    d = tempfile.mkdtemp(dir=tmp)
    p = subprocess.Popen([CLI] + cmd + ["--out", os.path.join(d, "o.h5")], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    start = time.monotonic()
    time.sleep(after)
    while not catches(p.pid, sig) and time.monotonic() - start < within and p.poll() is None:
        time.sleep(0.001)
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    return p.returncode, sorted(os.listdir(d)), err


def test_a_signal_before_any_work_exits_cleanly(tmp):
    # The signal lands as soon as the process has a handler for it (at most 0.3 s in), during the modal solve of
    # --modes 100 (about 0.1 s on an idle machine), before any output exists. Before the handlers were installed first, there was none
    # until after the solve and the default action killed the process (returncode -signal).
    for cmd, sig in ((["modes", "--modes", "100"], signal.SIGINT),
                     (["sweep", "--modes", "100", "--omega", "1:2:3"] + SMALL, signal.SIGTERM),
                     (["trace", "--modes", "100", "--omega", "1.5"] + SMALL, signal.SIGINT),
                     (["map", "--modes", "100", "--x", "omega:1:2:2", "--y", "contact.c:0:1e-6:2"] + SMALL,
                      signal.SIGTERM)):
        rc, left, err = interrupted_early(tmp, cmd, sig, 0.0, 0.3)
        assert rc == 128 + sig and left == [], (cmd, rc, left, err)


def test_sizes_over_the_limits_are_refused_at_input_time(tmp):
    out = os.path.join(tmp, "limits.h5")
    cases = [(["sweep", "--omega", "0.5:3.5:1e9"], ["--omega COUNT", "1e9", "1e8"]),
             (["sweep", "--omega", "0.5:3.5:100000", "--starts", "1001"], ["--starts", "1001", "1e8"]),
             (["sweep", "--omega", "0.5:3.5:1000000", "--chain", "contact.c=" + ",".join(["0"] * 101)],
              ["--chain", "101", "1e8"]),
             (["map", "--x", "omega:1:2:10", "--y", "contact.c:0:1e-4:100000000"], ["--y COUNT", "100000000", "1e5"]),
             (["map", "--x", "omega:1:2:10000", "--y", "contact.c:0:1e-4:100000"], ["--x", "--y", "1e8"])]
    for cmd, words in cases:  # each ran until memory or the disk ran out
        r = run(cmd + ["--out", out], timeout=60)
        assert r.returncode == 2 and one_line(r.stderr) and all(w in r.stderr for w in words), (cmd, r.stderr)
        assert not os.path.exists(out) and not os.path.exists(out + ".parts"), cmd


def test_an_allocation_failure_is_one_line_not_an_abort(tmp):
    # --record 1e5 keeps 16 impacts per period per lane of a block: over 1 GB for two threads, more than the address
    # space allowed here. The std::bad_alloc inside the OpenMP region aborted the process (SIGABRT).
    if built_with(b"__asan_init"):  # ASan reserves terabytes of shadow address space at start
        SKIPPED.append("allocation failure under RLIMIT_AS: an ASan build cannot start under an address-space limit")
        return

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
    out = os.path.join(tmp, "oom.h5")
    r = subprocess.run([CLI, "sweep", "--omega", "1:1.1:64", "--transient", "0", "--record", "100000",
                        "--precision", "float", "--threads", "2", "--quiet", "--out", out],
                       capture_output=True, text=True, preexec_fn=limit, timeout=120)
    assert r.returncode == 1 and one_line(r.stderr) and "out of memory" in r.stderr, (r.returncode, r.stderr)
    assert not os.path.exists(out) and not [f for f in os.listdir(tmp) if f.startswith("oom.h5.partial")]


def test_values_outside_the_parameter_ranges_name_key_value_and_range(tmp):
    # They passed a bare "> 0" and ended in "modal solver: cannot bracket mode 1", naming no key.
    for key, value in (("beam1.E", "1e308"), ("beam2.h", "1e-300"), ("body.m", "1e300"), ("contact.k", "1e300")):
        r = run(["modes", "--set", f"{key}={value}"])
        assert r.returncode == 2 and one_line(r.stderr), r.stderr
        assert r.stderr.startswith(f"vibrosweep: {key} = ") and "must be in [" in r.stderr, r.stderr
    # Each value inside its range, but a combination the solver does not resolve (a rotary inertia that holds the body
    # still: repeated frequencies): one line naming the structure's keys, exit 2 (it was "error: ...", exit 1).
    r = run(["modes", "--set", "body.J=1e6", "--set", "contact.a=0"])
    assert r.returncode == 2 and one_line(r.stderr) and "body.*" in r.stderr and "modal solver" in r.stderr, r.stderr


def test_an_hdf5_input_that_is_no_regular_file_is_refused(tmp):
    # A FIFO as --modal blocked in H5Fopen until a writer came; a directory or a device is no HDF5 file either.
    fifo = os.path.join(tmp, "modal.fifo")
    os.mkfifo(fifo)
    out = os.path.join(tmp, "o.h5")
    for modal in (fifo, tmp, "/dev/zero"):
        for cmd in (["sweep", "--omega", "1:2:3"] + SMALL, ["trace", "--omega", "1.5"] + SMALL):
            r = run(cmd + ["--modal", modal, "--out", out], timeout=20)
            assert r.returncode == 2 and one_line(r.stderr) and modal in r.stderr, (cmd, modal, r.stderr)
            assert "regular file" in r.stderr or "directory" in r.stderr, (cmd, modal, r.stderr)
            assert not os.path.exists(out), (cmd, modal)
    r = run(["merge", fifo, "--out", out], timeout=20)
    assert r.returncode == 2 and "regular file" in r.stderr and not os.path.exists(out), r.stderr


def test_targets_agree_except_on_the_lanes_flagged_sensitive(tmp):
    # After 100 transient periods the band omega* 0.82-0.84 is chaotic: there scalar and SSE2 (rounded like each
    # other) and AVX2/AVX-512 (another order of the same operations) end with other impacts. The promise
    # (docs/reliability.md): AVX2 and AVX-512 files are equal bit for bit; every target agrees with AVX2 to 1e-9
    # relative on each lane that is_sensitive() leaves unflagged; the run says how many lanes are flagged.
    import h5py
    import numpy as np
    job = ["sweep", "--preset", "paper2007", "--omega", "0.8:0.86:61", "--transient", "100", "--record", "50",
           "--analyze", "--threads", "2"]
    files, notes = {}, {}
    for t in ("avx2", "avx512", "sse2", "scalar"):
        files[t] = os.path.join(tmp, f"target-{t}.h5")
        r = run(job + ["--target", t, "--out", files[t]])
        if r.returncode == 2 and "does not support" in r.stderr:
            SKIPPED.append(f"--target {t}: not on this CPU")
            del files[t]
            continue
        assert r.returncode == 0, (t, r.stderr)
        notes[t] = [l for l in r.stderr.splitlines() if "may differ between instruction sets" in l]
    if "avx512" in files and built_with(b"clang version"):  # the promise is the g++ build's (docs/reliability.md)
        SKIPPED.append("AVX2 = AVX-512 bit for bit: a clang build (they differ there on sensitive lanes)")
    elif "avx512" in files:  # every dataset bit for bit; the attributes differ only where they name the target
        diffs = h5same.compare(files["avx2"], files["avx512"], ["/provenance"], {"target", "identity"})
        assert not diffs, diffs[:5]

    def lanes(path):
        with h5py.File(path, "r") as f:
            off, imp = f["impacts/offsets"][()], f["impacts/impulse_star"][()]
            flagged = (np.isin(f["label_code"][()], [4, 5, 6]) | (f["bifurcation_flag"][()] != 0) |
                       (f["grazing_flag"][()] != 0))
        return [imp[off[l]:off[l + 1]] for l in range(len(off) - 1)], flagged

    ref, ref_flagged = lanes(files["avx2"])
    assert notes["avx2"] and f" {int(ref_flagged.sum())} lanes" in notes["avx2"][0], notes["avx2"]
    differing = 0
    for t in ("sse2", "scalar"):
        if t not in files:
            continue
        got, flagged = lanes(files[t])
        for l, (a, b) in enumerate(zip(ref, got)):
            agree = len(a) == len(b) and np.allclose(a, b, rtol=1e-9, atol=0)
            differing += not agree
            assert agree or (ref_flagged[l] and flagged[l]), (t, l, len(a), len(b))
    assert differing > 0 or len(files) < 3, "the band is expected to show differences (else the test checks nothing)"


def main():
    tests = [(k, v) for k, v in globals().items() if k.startswith("test_")]
    with tempfile.TemporaryDirectory() as tmp:
        def bound(fn):
            return lambda: fn(tmp)
        try:
            run_checks([(name, bound(fn)) for name, fn in tests])
        finally:
            for why in SKIPPED:
                print(f"SKIPPED {why}")


if __name__ == "__main__":
    main()
