#!/usr/bin/python3
"""Tests of tools/vsplot (plain unittest; run with Debian's /usr/bin/python3).

    /usr/bin/python3 tools/test_vsplot.py [-v]
    VIBROSWEEP_CLI=build/vibrosweep /usr/bin/python3 tools/test_vsplot.py   # also plots real runs

Small HDF5 files following docs/sweep-schema.md and docs/modal-schema.md are written with h5py;
every plot kind runs as a subprocess and its PNG is checked (header, size in pixels, bytes).
User errors must give exit code 2 and one line on stderr naming the file or object.
"""

import os
import struct
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
VSPLOT = os.path.join(HERE, "vsplot")
sys.path.insert(0, HERE)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run_vsplot(*args, timeout=180):
    env = dict(os.environ, MPLBACKEND="Agg")
    env.setdefault("MPLCONFIGDIR", tempfile.gettempdir())
    return subprocess.run([sys.executable, VSPLOT, *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, env=env)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != PNG_MAGIC or head[12:16] != b"IHDR":
        raise AssertionError(f"{path}: not a PNG file")
    return struct.unpack(">II", head[16:24])


# ------------------------------------------------------------------------------------------------
# writers of small schema-conforming files

PARAMS_TOML = """
[beam1]
E = 6.9e+10
rho = 2690.0
b = 0.0254
h = 0.00302
L = 0.0635
[beam2]
E = 6.9e+10
rho = 2690.0
b = 0.0254
h = 0.00302
L = 0.0635
[body]
Lm = 0.0254
m = 0.033
J = 2.786e-06
[contact]
k = 1330000.0
a = 0.0127
c = 0.0
[damping]
xi0 = 0.01
xi1 = 0.01
[model]
modes = 8
"""

COMMON_ATTRS = dict(omega1_rad_s=2967.97, k_b=3.7706e5, L=0.1524, params_toml=PARAMS_TOML,
                    program="vibrosweep", program_version="0.1.0")


def write_sweep(path, n=60, record=20, period=False, lyapunov=False, complete=True,
                bad_status=False, drop=None, schema="vibrosweep-sweep-1", analyzed=False):
    """A sweep whose spectrum has a resonance peak, a P-2 region and a chaotic band."""
    rng = np.random.default_rng(1)
    omega = np.linspace(0.5, 3.5, n)
    T = 2 * np.pi / omega
    times, imps, durs, counts = [], [], [], []
    per = np.ones(n, np.int32)
    lam = np.full(n, -0.02)
    for i, w in enumerate(omega):
        base = 1e-5 + 4e-4 / (1 + ((w - 1.36) / 0.03) ** 2)
        if 2.3 < w < 2.6:
            vals = np.tile([base * 1.2, base * 0.8], record)[:record]
            per[i] = 2
        elif 2.9 < w < 3.2:
            vals = base * rng.uniform(0.05, 1.5, record)
            per[i], lam[i] = 0, 0.03
        else:
            vals = np.full(record, base)
        t0 = 100 * T[i] + T[i] * np.arange(record)
        times.append(t0)
        imps.append(vals)
        durs.append(np.full(record, 0.3 * T[i]))
        counts.append(record)
    status = np.zeros(n, np.int32)
    if bad_status:
        status[3], status[7], status[11] = 1, 2, 3
    if not complete:
        status[n // 2:] = 4
        for i in range(n // 2, n):
            counts[i] = 0
            times[i] = times[i][:0]
            imps[i] = imps[i][:0]
            durs[i] = durs[i][:0]
    offsets = np.concatenate(([0], np.cumsum(counts))).astype(np.int64)
    with h5py.File(path, "w") as f:
        f.attrs.update(COMMON_ATTRS)
        f.attrs.update(schema=schema, contact_k=1.33e6, modes=np.int64(8), precision="double",
                       target="scalar", transient=np.int64(100), record=np.int64(record),
                       steps_per_period=np.int64(32), graze_resolution=1e-12,
                       lanes_done=np.int64(n if complete else n // 2), seconds=0.1,
                       modal_source="exact", complete=np.int64(1 if complete else 0))
        datasets = {
            "omega_star": omega,
            "impacts/offsets": offsets,
            "impacts/time_star": np.concatenate(times),
            "impacts/impulse_star": np.concatenate(imps),
            "impacts/duration_star": np.concatenate(durs),
            "lane_status": status,
            "switches": np.int64(2) * np.asarray(counts, np.int64),
        }
        if period or analyzed:
            datasets["period"] = per
        if lyapunov or analyzed:
            datasets["lyapunov_max"] = lam
        if analyzed:
            code = np.where(per == 1, 1, np.where(per == 2, 3, 5)).astype(np.int32)
            ipc = np.where(per == 1, 1, np.where(per == 2, 2, 0)).astype(np.int32)
            text = {1: "P-1, 1 impact (n = 1 harmonic)", 3: "P-2, 2 impacts", 5: "chaotic"}
            datasets["label_code"] = code
            datasets["impacts_per_cycle"] = ipc
            cut = np.flatnonzero(np.diff(code) != 0) + 1
            first = np.concatenate(([0], cut))
            last = np.concatenate((cut - 1, [n - 1]))
            datasets["bands/omega_lo"] = omega[first]
            datasets["bands/omega_hi"] = omega[last]
            datasets["bands/label_code"] = code[first]
            datasets["bands/period"] = per[first]
            datasets["bands/impacts_per_cycle"] = ipc[first]
            datasets["bands/lanes"] = (last - first + 1).astype(np.int32)
            datasets["bands/label"] = np.array([text[c] for c in code[first]], dtype=object)
        for name, data in datasets.items():
            if name != drop and not (drop and name.startswith(drop + "/")):
                if data.dtype == object:
                    f.create_dataset(name, data=data, dtype=h5py.string_dtype())
                else:
                    f[name] = data


def write_map(path, nx=40, ny=12, y_key="contact.k", rows_done=None, drop=None, shape=None,
              schema="vibrosweep-map-1"):
    """A map with a P-1 region, a P-2 tongue, a chaotic corner and a no-contact strip."""
    x = np.linspace(1.0, 3.0, nx)
    y = np.linspace(1e6, 4e7, ny) if y_key == "contact.k" else np.linspace(0.01, 0.15, ny)
    X, Y = np.meshgrid(x, np.arange(ny))
    period = np.ones((ny, nx), np.int32)
    period[(X > 2.2) & (X < 2.6)] = 2
    period[(X > 2.8) & (Y > ny // 2)] = 0
    code = np.where(period == 1, 1, np.where(period == 2, 3, 5)).astype(np.int32)
    code[:, :2] = 0
    ipc = np.where(period > 0, period, 0).astype(np.int32)
    lam = np.where(period > 0, -0.02 - 0.001 * Y, 0.01 + 0.002 * Y)
    imax = 1e-5 + 4e-4 / (1 + ((X - 1.36) / 0.05) ** 2)
    imax[code == 0] = 0.0
    done = ny if rows_done is None else rows_done
    for a in (period, code, ipc):
        a[done:] = 7 if a is code else 0
    lam[done:] = 0.0
    imax[done:] = 0.0
    datasets = {"x": x, "y": y, "period": period, "impacts_per_cycle": ipc, "label_code": code,
                "lyapunov_max": lam, "floquet_max": np.abs(lam), "impulse_max": imax}
    if shape is not None:
        datasets["period"] = period[:, :shape]
    with h5py.File(path, "w") as f:
        f.attrs.update(params_toml=PARAMS_TOML, program="vibrosweep", program_version="0.1.0",
                       schema=schema, x_key="omega_star", y_key=y_key, rows_done=np.int64(done),
                       transient=np.int64(100), record=np.int64(20), analysis_pmax=np.int64(64),
                       complete=np.int64(1 if done == ny else 0))
        for name, data in datasets.items():
            if name != drop:
                f[name] = data


def write_trace(path, omega_star=2.04, periods=3, spp=64, modes=8, drop=None):
    s = periods * spp
    T = 2 * np.pi / omega_star
    t = 616.0 + np.arange(s) * T / spp
    y = 1e-5 * (np.sin(2 / 3 * omega_star * t) + 0.3)
    state = (y < 0).astype(np.int32)
    eta = np.zeros((s, modes))
    eta_dot = np.zeros((s, modes))
    for i in range(modes):
        eta[:, i] = 5e-7 / (i + 1) ** 2 * np.sin((i + 1) * omega_star * t) * (1 + 0.05 * state)
        eta_dot[:, i] = 5e-7 / (i + 1) * np.cos((i + 1) * omega_star * t)
    cross = np.flatnonzero(np.diff(state) != 0)
    ev_t = t[cross] + 0.5 * T / spp
    ev_to = state[cross + 1]
    imp = ev_to == 1
    datasets = {
        "time_star": t, "y_star": y, "theta": np.zeros(s), "gap_star": y,
        "base_star": 1.75e-6 * np.sin(omega_star * t), "state": state, "eta": eta,
        "eta_dot": eta_dot, "events/time_star": ev_t, "events/to_state": ev_to.astype(np.int32),
        "impacts/time_star": ev_t[imp], "impacts/impulse_star": np.full(imp.sum(), 1.8e-5),
        "impacts/duration_star": np.full(imp.sum(), 1.5),
    }
    with h5py.File(path, "w") as f:
        f.attrs.update(COMMON_ATTRS)
        f.attrs.update(schema="vibrosweep-trace-1", omega_star=omega_star, modes=np.int64(modes),
                       transient=np.int64(200), record=np.int64(periods),
                       samples_per_period=np.int64(spp), lane_status=np.int64(0),
                       complete=np.int64(1))
        for name, data in datasets.items():
            if name != drop:
                f[name] = data


def write_modal(path, modes=6, points=201, shapes_points=None):
    L = 0.1524
    x = np.linspace(0.0, L, points)
    xs = x / L
    w0 = 2967.97 * np.array([1.0, 3.46, 8.73, 11.10, 23.3, 25.1][:modes])
    w1 = 2967.97 * np.array([2.12, 3.46, 8.76, 11.10, 23.3, 25.1][:modes])
    with h5py.File(path, "w") as f:
        f.attrs.update(schema="vibrosweep-modal-1", modes=np.int64(modes), omega1_rad_s=w0[0],
                       k_b=3.7706e5, L=L, contact_k=1.33e6, contact_c=0.0, contact_d=0.0,
                       params_toml=PARAMS_TOML, program="test", complete=np.int64(1))
        f["x"] = x
        for s, w in enumerate((w0, w1)):
            g = f.create_group(f"state{s}")
            g["omega_rad_s"], g["omega_star"] = w, w / w0[0]
            for name in ("gamma", "psi", "Y", "Theta"):
                g[name] = np.linspace(0.1, 1.0, modes)
            shapes = np.array([5 * np.sin((i + 1) * np.pi * xs) * (1 - 0.1 * s) for i in range(modes)])
            if shapes_points is not None:
                shapes = shapes[:, :shapes_points]
            g["shapes"] = shapes
        f["T01"] = np.eye(modes)


# ------------------------------------------------------------------------------------------------


class PlotCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="vsplot-test-")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def assert_plot(self, *args, size=(1500, 600), min_bytes=10_000):
        out = self.path("out.png")
        if os.path.exists(out):
            os.unlink(out)
        r = run_vsplot(*args, "-o", out)
        self.assertEqual(r.returncode, 0, f"vsplot {' '.join(map(str, args))} failed:\n{r.stderr}")
        self.assertNotIn("Traceback", r.stderr)
        self.assertTrue(os.path.exists(out), "no PNG written")
        self.assertEqual(png_size(out), size)
        self.assertGreater(os.path.getsize(out), min_bytes)
        self.assertEqual([n for n in os.listdir(self.dir) if ".partial-" in n], [])
        return r

    def assert_user_error(self, args, *fragments):
        out = self.path("err.png")
        r = run_vsplot(*args, "-o", out)
        self.assertEqual(r.returncode, 2, f"expected exit 2, got {r.returncode}:\n{r.stderr}")
        self.assertNotIn("Traceback", r.stderr)
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        self.assertEqual(len(lines), 1, f"expected one line on stderr, got:\n{r.stderr}")
        for fragment in fragments:
            self.assertIn(fragment, lines[0])
        self.assertFalse(os.path.exists(out), "an image was written despite the error")
        return lines[0]


class TestPlots(PlotCase):
    def test_spectrum_log_and_linear(self):
        f = self.path("s.h5")
        write_sweep(f)
        self.assert_plot("spectrum", f)
        self.assert_plot("spectrum", f, "--linear", "--xlim", "1", "3", "--title", "zoom")
        self.assert_plot("spectrum", f, "--log", "--ylim", "1e-6", "1e-3")

    def test_spectrum_size_and_dpi(self):
        f = self.path("s.h5")
        write_sweep(f)
        self.assert_plot("spectrum", f, "--size", "8,3", "--dpi", "100", size=(800, 300),
                         min_bytes=5_000)

    def test_spectrum_color_by(self):
        f = self.path("s.h5")
        write_sweep(f, period=True, lyapunov=True)
        self.assert_plot("spectrum", f, "--color-by", "period")
        self.assert_plot("spectrum", f, "--color-by", "lyapunov")

    def test_spectrum_interrupted_and_failed_lanes(self):
        f = self.path("s.h5")
        write_sweep(f, complete=False, bad_status=True)
        r = self.assert_plot("spectrum", f)
        self.assertIn("interrupted", r.stderr)

    def test_spectrum_many_lanes(self):
        f = self.path("s.h5")
        write_sweep(f, n=20_000, record=15)  # 300k impacts: exercises the de-duplication path
        self.assert_plot("spectrum", f)

    def test_trace(self):
        f = self.path("t.h5")
        write_trace(f)
        self.assert_plot("trace", f)
        self.assert_plot("trace", f, "--absolute", "--no-base")
        self.assert_plot("trace", f, "--phase", "1")
        self.assert_plot("trace", f, "--phase", "3", "--xlim", "617", "622")

    def test_modes(self):
        f = self.path("m.h5")
        write_modal(f)
        self.assert_plot("modes", f)
        self.assert_plot("modes", f, "-k", "6", "--normalize", "max")
        self.assert_plot("modes", f, "-k", "50")  # more than stored: all of them

    def test_map_quantities(self):
        f = self.path("map.h5")
        write_map(f)
        self.assert_plot("map", f)
        for q in ("period", "impacts", "lyapunov", "impulse"):
            self.assert_plot("map", f, "--quantity", q)
        g = self.path("map_xi.h5")
        write_map(g, y_key="damping.xi1", nx=1, ny=1)  # one cell: edges still defined
        self.assert_plot("map", g, "--quantity", "lyapunov", min_bytes=5_000)

    def test_map_interrupted(self):
        f = self.path("map.h5")
        write_map(f, rows_done=5)
        r = self.assert_plot("map", f, "--quantity", "impulse")
        self.assertIn("interrupted", r.stderr)

    def test_bands(self):
        f = self.path("s.h5")
        write_sweep(f, analyzed=True)
        self.assert_plot("bands", f, size=(1500, 450))
        self.assert_plot("bands", f, "--spectrum", size=(1500, 900))
        self.assert_plot("bands", f, "--spectrum", "--linear", "--xlim", "2", "3.3",
                         "--no-tags", "--size", "10,4", size=(1500, 600))

    def test_pdf_output(self):
        f = self.path("m.h5")
        write_modal(f)
        out = self.path("m.pdf")
        r = run_vsplot("modes", f, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out, "rb") as fh:
            self.assertEqual(fh.read(5), b"%PDF-")


class TestUserErrors(PlotCase):
    def test_missing_file(self):
        missing = self.path("nope.h5")
        for kind in ("spectrum", "trace", "modes"):
            self.assert_user_error((kind, missing), missing, "no such file")

    def test_not_hdf5(self):
        f = self.path("text.h5")
        with open(f, "w") as fh:
            fh.write("not an hdf5 file\n" * 100)
        for kind in ("spectrum", "trace", "modes"):
            self.assert_user_error((kind, f), f, "not an HDF5 file")

    def test_missing_dataset(self):
        f = self.path("s.h5")
        write_sweep(f, drop="lane_status")
        self.assert_user_error(("spectrum", f), f, "lane_status")
        write_sweep(f, drop="impacts/offsets")
        self.assert_user_error(("spectrum", f), f, "impacts/offsets")
        t = self.path("t.h5")
        write_trace(t, drop="eta")
        self.assert_user_error(("trace", t), t, "'eta'")

    def test_color_by_without_dataset(self):
        f = self.path("s.h5")
        write_sweep(f)
        self.assert_user_error(("spectrum", f, "--color-by", "period"), f, "/period")
        self.assert_user_error(("spectrum", f, "--color-by", "lyapunov"), f, "/lyapunov_max")

    def test_wrong_schema(self):
        t = self.path("t.h5")
        write_trace(t)
        self.assert_user_error(("spectrum", t), t, "vibrosweep-trace-1", "vibrosweep-sweep-1")
        self.assert_user_error(("modes", t), t, "vibrosweep-modal-1")
        f = self.path("odd.h5")
        write_sweep(f, schema="vibrosweep-sweep-9")
        self.assert_user_error(("spectrum", f), f, "vibrosweep-sweep-9")
        g = self.path("plain.h5")
        with h5py.File(g, "w") as h:
            h["data"] = np.arange(3)
        self.assert_user_error(("trace", g), g, "schema")

    def test_map_errors(self):
        f = self.path("map.h5")
        write_map(f, drop="lyapunov_max")
        self.assert_user_error(("map", f), f, "lyapunov_max")
        write_map(f, shape=7)
        self.assert_user_error(("map", f), f, "'period'", "[12][40]")
        write_map(f, schema="vibrosweep-map-0")
        self.assert_user_error(("map", f), f, "vibrosweep-map-0", "vibrosweep-map-1")
        s = self.path("s.h5")
        write_sweep(s)
        self.assert_user_error(("map", s), s, "vibrosweep-sweep-1", "vibrosweep-map-1")
        self.assert_user_error(("map", self.path("none.h5")), "no such file")
        r = run_vsplot("map", f, "--quantity", "nonsense", "-o", self.path("x.png"))
        self.assertEqual(r.returncode, 2)
        self.assertNotIn("Traceback", r.stderr)

    def test_bands_errors(self):
        s = self.path("s.h5")
        write_sweep(s)
        self.assert_user_error(("bands", s), s, "/bands", "--analyze")
        write_sweep(s, analyzed=True, drop="bands/period")
        self.assert_user_error(("bands", s), s, "bands/period")
        m = self.path("m.h5")
        write_map(m)
        self.assert_user_error(("bands", m), m, "vibrosweep-map-1")
        write_sweep(s, analyzed=True)
        self.assert_user_error(("bands", s, "--xlim", "3", "1"), "--xlim")

    def test_wrong_shape(self):
        m = self.path("m.h5")
        write_modal(m, shapes_points=50)
        self.assert_user_error(("modes", m), m, "state0/shapes")

    def test_bad_options(self):
        t = self.path("t.h5")
        write_trace(t)
        self.assert_user_error(("trace", t, "--phase", "9"), "--phase 9", "1..8")
        s = self.path("s.h5")
        write_sweep(s)
        self.assert_user_error(("spectrum", s, "--ylim", "0", "1"), "log axis")
        self.assert_user_error(("spectrum", s, "--xlim", "3", "1"), "--xlim")
        r = run_vsplot("spectrum", s, "-o", self.path("no/such/dir/x.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("does not exist", r.stderr)
        r = run_vsplot("spectrum", s, "-o", self.path("x.unknownext"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown image format", r.stderr)
        r = run_vsplot("nosuchkind", s, "-o", self.path("x.png"))
        self.assertEqual(r.returncode, 2)
        self.assertNotIn("Traceback", r.stderr)


class TestExtensionPoint(unittest.TestCase):
    def test_subcommand_modules(self):
        from vsplotlib import cli

        self.assertTrue({"spectrum", "trace", "modes", "map", "bands"} <= set(cli.SUBCOMMANDS))
        parser = cli.build_parser()
        for name in cli.SUBCOMMANDS:
            args = parser.parse_args([name, "x.h5", "-o", "x.png"])
            self.assertTrue(callable(args._run))


@unittest.skipUnless(os.environ.get("VIBROSWEEP_CLI"), "VIBROSWEEP_CLI not set")
class TestRealBinary(PlotCase):
    """Plots files written by the real program (VIBROSWEEP_CLI = path of vibrosweep)."""

    def vibrosweep(self, *args):
        cli = os.environ["VIBROSWEEP_CLI"]
        r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, f"vibrosweep {' '.join(map(str, args))} failed "
                         f"(exit {r.returncode}):\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")

    def test_sweep_spectrum(self):
        s = self.path("s.h5")
        self.vibrosweep("sweep", "--preset", "paper2007", "--omega", "1:3:50", "--transient", "30",
                        "--record", "10", "--quiet", "--out", s)
        self.assert_plot("spectrum", s)
        self.assert_plot("spectrum", s, "--linear")
        self.assert_user_error(("spectrum", s, "--color-by", "period"), "/period")

    def test_analyzed_sweep_color_by(self):
        s = self.path("sa.h5")
        self.vibrosweep("sweep", "--preset", "paper2007", "--omega", "1.8:2.5:50", "--transient",
                        "100", "--record", "10", "--analyze", "--quiet", "--out", s)
        self.assert_plot("spectrum", s, "--color-by", "period")
        self.assert_plot("spectrum", s, "--color-by", "lyapunov", "--linear")

    def test_trace_plot(self):
        t = self.path("t.h5")
        self.vibrosweep("trace", "--preset", "paper2007", "--omega", "2.04", "--transient", "60",
                        "--record", "3", "--out", t)
        self.assert_plot("trace", t, "--phase", "1")
        self.assert_plot("trace", t, "--absolute")

    def test_map_and_bands_plots(self):
        m = self.path("map.h5")
        self.vibrosweep("map", "--preset", "paper2007", "--x", "omega:1.9:2.5:24", "--y",
                        "damping.xi1:0.01:0.1:3", "--transient", "60", "--record", "8", "--quiet",
                        "--out", m)
        for q in ("period", "lyapunov", "impulse"):
            self.assert_plot("map", m, "--quantity", q)
        s = self.path("sa.h5")
        self.vibrosweep("sweep", "--preset", "paper2007", "--omega", "1.8:2.5:40", "--transient",
                        "100", "--record", "10", "--analyze", "--quiet", "--out", s)
        self.assert_plot("bands", s, "--spectrum", size=(1500, 900))

    def test_modes_plot(self):
        m = self.path("m.h5")
        self.vibrosweep("modes", "--preset", "paper2007", "--out", m)
        self.assert_plot("modes", m)


if __name__ == "__main__":
    unittest.main()
