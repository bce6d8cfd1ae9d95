#!/usr/bin/python3
"""MPI runs through the real CLI (mpirun from Debian's OpenMPI): `mpirun -np 2` and `-np 3 --oversubscribe` write the
file the serial run writes (a sweep, and a map on 3 ranks) (every dataset and attribute bit for bit; /provenance records the ranks), and an MPI run
killed at a random moment (every process of the job, as a node failure would) and resumed with MPI equals it too.
Run: VIBROSWEEP_CLI=build/vibrosweep /usr/bin/python3 tests/python/test_mpi_sweep.py
"""
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_sweep_runs import CLI, h5same, run_checks  # noqa: E402

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
JOB = ["sweep", "--preset", "paper2007", "--set", "contact.k=3.99e7", "--set", "damping.xi1=0.05", "--omega",
       "2.0:3.3:1501", "--transient", "1200", "--record", "20", "--analyze", "--starts", "2", "--part-lanes", "96",
       "--threads", "1", "--quiet"]


def mpirun(np_, args, **kw):
    return ["mpirun", "-np", str(np_), "--oversubscribe", CLI] + args


def same(a, b):
    diffs = h5same.compare(a, b, ["/provenance"], set())
    assert not diffs, "\n".join(diffs[:10])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        ref = os.path.join(tmp, "serial.h5")
        r = subprocess.run([CLI] + JOB + ["--out", ref], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        checks = []
        for np_ in (2, 3):
            def ranks(np_=np_):
                out = os.path.join(tmp, f"np{np_}.h5")
                r = subprocess.run(mpirun(np_, JOB + ["--out", out]), capture_output=True, text=True, env=ENV)
                assert r.returncode == 0, r.stderr
                same(out, ref)
                import h5py
                with h5py.File(out, "r") as f:
                    assert f["provenance"].attrs["ranks"] == str(np_)
                    busy = [float(x) for x in f["provenance"].attrs["rank_busy_seconds"].split()]
                    assert len(busy) == np_ and all(b > 0 for b in busy), busy
            checks.append((f"np {np_} equals the serial run", ranks))

        def killed_and_resumed():
            out = os.path.join(tmp, "killed.h5")
            rng = random.Random(3)
            p = subprocess.Popen(mpirun(2, JOB + ["--out", out]), env=ENV, start_new_session=True,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(rng.uniform(0.9, 1.6))
            ranks = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
            for pid in ranks + [str(p.pid)]:  # every process of the job at once, as a node failure would
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except ProcessLookupError:
                    pass
            p.wait()
            time.sleep(0.5)  # every rank gone
            r = subprocess.run(mpirun(2, JOB + ["--out", out, "--resume"]), capture_output=True, text=True, env=ENV)
            if r.returncode == 2 and "nothing to resume" in r.stderr:  # it had finished before the kill
                print("  the kill came after the end")
            else:
                assert r.returncode == 0, r.stderr
            same(out, ref)
        checks.append(("a killed MPI run resumed equals the serial run", killed_and_resumed))

        def more_ranks_than_parts():
            out = os.path.join(tmp, "one-part.h5")
            one = JOB[:]
            one[one.index("--part-lanes") + 1] = "1000000"  # a single part for three ranks
            r = subprocess.run(mpirun(3, one + ["--out", out]), capture_output=True, text=True, env=ENV)
            assert r.returncode == 0, r.stderr
            same(out, ref)
        checks.append(("more ranks than parts is no error", more_ranks_than_parts))

        def map_ranks():
            job = ["map", "--preset", "paper2007", "--x", "omega:1.8:3.2:157", "--y", "contact.k:5e6:4e7:5",
                   "--transient", "200", "--record", "20", "--threads", "1", "--quiet"]
            serial, ranks = os.path.join(tmp, "map1.h5"), os.path.join(tmp, "map3.h5")
            r = subprocess.run([CLI] + job + ["--out", serial], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            r = subprocess.run(mpirun(3, job + ["--out", ranks]), capture_output=True, text=True, env=ENV)
            assert r.returncode == 0, r.stderr
            same(ranks, serial)
        checks.append(("a map on 3 ranks equals the serial map", map_ranks))
        run_checks(checks)


if __name__ == "__main__":
    main()
