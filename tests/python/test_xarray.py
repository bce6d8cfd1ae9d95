#!/usr/bin/python3
"""xarray reads vibrosweep's HDF5 files with named dimensions and coordinates (plain unittest; pytest collects it too).

    VIBROSWEEP_CLI=build/vibrosweep /usr/bin/python3 tests/python/test_xarray.py [-v]

Runs the real program (VIBROSWEEP_CLI) on tiny problems: `modes --out`, `trace`, `map` and `sweep --analyze`; opens
every group of each file with xarray.open_dataset(path, engine="h5netcdf", group=...), checks the dimensions, the
coordinates, nearest-neighbour selection and the CF attributes, and that every value equals what h5py reads.
"""

import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np
import xarray as xr

CLI = os.environ.get("VIBROSWEEP_CLI")


def open_xr(path, group=None):
    return xr.open_dataset(path, engine="h5netcdf", group=group)


def h5_groups(path):
    """The root and every group below it, as paths h5py and xarray both take ("" is the root)."""
    names = [""]
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Group) else None)
    return names


def is_scale(path, dataset):
    with h5py.File(path, "r") as f:
        return dataset in f and h5py.h5ds.is_scale(f[dataset].id)


def has_scales(path, dataset):
    with h5py.File(path, "r") as f:
        return dataset in f and all(len(d) > 0 for d in f[dataset].dims)


@unittest.skipUnless(CLI, "VIBROSWEEP_CLI not set")
class XarrayCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="vs-xarray-test-")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def vibrosweep(self, *args):
        r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, f"vibrosweep {' '.join(map(str, args))} failed "
                         f"(exit {r.returncode}):\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")

    def assert_same_as_h5py(self, path, group, ds):
        """Every variable of ds (one group of the file) holds what h5py reads, with the dataset's shape."""
        with h5py.File(path, "r") as f:
            g = f[group] if group else f
            for name, var in ds.variables.items():
                h = g[name]
                expect = h.asstr()[()] if h.dtype.kind == "O" else h[()]
                self.assertEqual(var.shape, h.shape, f"{group}/{name}")
                np.testing.assert_array_equal(var.values, expect, err_msg=f"{group}/{name}")

    def open_every_group(self, path):
        """Opens each group with xarray (fails on any dataset without dimension scales) and checks its values."""
        out = {}
        for group in h5_groups(path):
            ds = open_xr(path, group or None)
            self.assert_same_as_h5py(path, group, ds)
            for name, var in ds.variables.items():
                self.assertIn("long_name", var.attrs, f"{path}: {group}/{name} has no long_name")
            out[group] = ds
        return out

    def assert_units(self, ds, **units):
        for name, u in units.items():
            self.assertEqual(ds[name].attrs.get("units"), u, name)


class TestModal(XarrayCase):
    def test_modes_file(self):
        m = self.path("m.h5")
        self.vibrosweep("modes", "--preset", "paper2007", "--modes", "4", "--out", m)
        groups = self.open_every_group(m)
        root = groups[""]
        self.assertEqual(dict(root.sizes), {"x": 401, "mode_state0": 4, "mode_state1": 4})
        self.assertIn("x", root.indexes)
        self.assertEqual(root.T01.dims, ("mode_state1", "mode_state0"))
        self.assert_units(root, x="m", T01="1")
        self.assertAlmostEqual(float(root.x[-1]), float(root.attrs["L"]))
        for s in (0, 1):
            st = groups[f"state{s}"]
            mode = f"mode_state{s}"
            self.assertEqual(st.shapes.dims, (mode, "x"))
            for name in ("omega_rad_s", "omega_star", "gamma", "psi", "Y", "Theta"):
                self.assertEqual(st[name].dims, (mode,), name)
            self.assert_units(st, omega_rad_s="rad/s", omega_star="1")
            # The group's shapes on the root's grid: nearest-point selection along x.
            shapes = st.shapes.assign_coords(x=root.x)
            near = shapes.sel(x=0.05, method="nearest")
            j = int(np.argmin(np.abs(root.x.values - 0.05)))
            with h5py.File(m, "r") as f:
                np.testing.assert_array_equal(near.values, f[f"state{s}/shapes"][:, j])


class TestTrace(XarrayCase):
    def test_trace_file(self):
        t = self.path("t.h5")
        self.vibrosweep("trace", "--preset", "paper2007", "--omega", "2.04", "--transient", "60",
                        "--record", "3", "--out", t)
        groups = self.open_every_group(t)
        root, events, impacts = groups[""], groups["events"], groups["impacts"]
        self.assertEqual(set(root.dims), {"time_star", "mode"})
        self.assertEqual(root.sizes["mode"], int(root.attrs["modes"]))
        self.assertEqual(root.sizes["time_star"], 3 * int(root.attrs["samples_per_period"]))
        self.assertIn("time_star", root.indexes)
        for name in ("y_star", "theta", "gap_star", "base_star", "state"):
            self.assertEqual(root[name].dims, ("time_star",), name)
        self.assertEqual(root.eta.dims, ("time_star", "mode"))
        self.assertEqual(root.eta_dot.dims, ("time_star", "mode"))
        self.assert_units(root, time_star="1", theta="rad", y_star="1")
        with h5py.File(t, "r") as f:
            times = f["time_star"][()]
            i = int(np.argmin(np.abs(times - (times[0] + 1.0))))
            sample = root.sel(time_star=times[0] + 1.0, method="nearest")
            np.testing.assert_array_equal(sample.eta.values, f["eta"][i])
            self.assertEqual(float(sample.gap_star), f["gap_star"][i])
        self.assertEqual(events.time_star.dims, ("event",))
        self.assertEqual(events.to_state.dims, ("event",))
        for name in ("time_star", "impulse_star", "duration_star"):
            self.assertEqual(impacts[name].dims, ("impact",), name)


class TestMap(XarrayCase):
    def test_map_file(self):
        m = self.path("map.h5")
        self.vibrosweep("map", "--preset", "paper2007", "--x", "omega:1.9:2.5:12", "--y",
                        "damping.xi1:0.01:0.1:3", "--transient", "60", "--record", "8", "--quiet",
                        "--out", m)
        ds = self.open_every_group(m)[""]
        self.assertEqual(dict(ds.sizes), {"y": 3, "x": 12})
        self.assertEqual(set(ds.indexes), {"x", "y"})
        for name in ("period", "impacts_per_cycle", "label_code", "lyapunov_max", "floquet_max", "impulse_max"):
            self.assertEqual(ds[name].dims, ("y", "x"), name)
        self.assertEqual(ds.modes_propagated.dims, ("y",))
        self.assert_units(ds, x="1", y="1", impulse_max="1")
        self.assertIn("damping.xi1", ds.y.attrs["long_name"])
        cell = ds.sel(x=2.2, y=0.05, method="nearest")
        with h5py.File(m, "r") as f:
            ix = int(np.argmin(np.abs(f["x"][()] - 2.2)))
            iy = int(np.argmin(np.abs(f["y"][()] - 0.05)))
            self.assertEqual(int(cell.period), f["period"][iy, ix])
            self.assertEqual(float(cell.impulse_max), f["impulse_max"][iy, ix])
            np.testing.assert_array_equal(ds.lyapunov_max.sel(x=2.2, method="nearest").values,
                                          f["lyapunov_max"][:, ix])


class TestSweep(XarrayCase):
    def test_sweep_file(self):
        s = self.path("s.h5")
        self.vibrosweep("sweep", "--preset", "paper2007", "--omega", "0.5:3.5:37", "--transient", "5",
                        "--record", "5", "--analyze", "--quiet", "--out", s)
        self.assertTrue(is_scale(s, "omega_star"))
        groups = self.open_every_group(s)
        root, imp = groups[""], groups["impacts"]
        self.assertEqual(root.sizes["omega_star"], 37)
        self.assertIn("omega_star", root.indexes)
        for name in ("lane_status", "switches", "period", "label", "lyapunov_max", "floquet_arg"):
            self.assertEqual(root[name].dims, ("omega_star",), name)
        self.assert_units(root, omega_star="1", lane_status="1", floquet_arg="rad")
        lane = root.sel(omega_star=2.3, method="nearest")
        with h5py.File(s, "r") as f:
            i = int(np.argmin(np.abs(f["omega_star"][()] - 2.3)))
            self.assertEqual(float(lane.omega_star), f["omega_star"][i])
            self.assertEqual(int(lane.lane_status), f["lane_status"][i])
            self.assertEqual(int(lane.period), f["period"][i])
            # Lane i's impacts (CSR): [offsets[i], offsets[i + 1]).
            self.assertEqual(imp.offsets.dims, ("lane_edge",))
            self.assertEqual(imp.sizes["lane_edge"], 38)
            self.assertEqual(imp.impulse_star.dims, ("impact",))
            lo, hi = int(imp.offsets[i]), int(imp.offsets[i + 1])
            np.testing.assert_array_equal(imp.impulse_star[lo:hi].values,
                                          f["impacts/impulse_star"][lo:hi])
            self.assertEqual(imp.sizes["impact"], int(f["impacts/offsets"][-1]))
        bands = groups["bands"]
        for name in ("omega_lo", "omega_hi", "label_code", "label", "lanes"):
            self.assertEqual(bands[name].dims, ("band",), name)
        self.assertEqual(int(bands.lanes.sum()), 37)

    def test_sweep_with_starts_uses_a_lane_dimension(self):
        s = self.path("s2.h5")
        self.vibrosweep("sweep", "--preset", "paper2007", "--omega", "1.8:2.6:9", "--transient", "5",
                        "--record", "5", "--starts", "2", "--analyze", "--quiet", "--out", s)
        self.assertTrue(has_scales(s, "lane_status"))
        groups = self.open_every_group(s)
        root = groups[""]
        self.assertEqual(root.lane_status.dims, ("lane",))
        self.assertEqual(root.sizes["lane"], 18)
        self.assertEqual(groups["impacts"].sizes["lane_edge"], 19)
        self.assertEqual(groups["starts"].attractor.dims, ("lane",))
        self.assertEqual(groups["starts"].attractor_count.dims, ("chain_frequency",))
        self.assertEqual(groups["lanes"].frequency_index.dims, ("lane",))


if __name__ == "__main__":
    unittest.main()
