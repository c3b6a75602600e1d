// `dustdem collide --snapshots`: a small collision's frames read back with serial h5py, and
// the XDMF parsed as XML with every dataset it names checked against the HDF5 file.

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace dem::cli_test {
namespace {

/// Checks s.h5 and s.xdmf in the working folder; argv[1] = N, argv[2] = N_tar. Prints
/// "frames K" and exits 0 if everything holds, else raises (exit 1 with the reason).
const char* check_script = R"PY(
import sys
import xml.etree.ElementTree as ET
import h5py
import numpy as np

n, n_tar = int(sys.argv[1]), int(sys.argv[2])
expected = {
    "position_m": ((n, 3), np.float64, "m"),
    "velocity_m_s": ((n, 3), np.float64, "m s^-1"),
    "fragment": ((n,), np.uint32, "1"),
    "origin": ((n,), np.uint8, "1"),
}
with h5py.File("s.h5", "r") as f:
    assert f.attrs["format"] == "dustdem-snapshots", dict(f.attrs)
    assert f.attrs["n_tar"] == n_tar and f.attrs["n_pro"] == n - n_tar, dict(f.attrs)
    names = sorted(f["frames"])
    assert len(names) >= 3, names
    assert names == ["%06d" % k for k in range(len(names))], names
    times, steps = [], []
    for name in names:
        g = f["frames"][name]
        assert set(g) == set(expected), (name, list(g))
        for key, (shape, dtype, units) in expected.items():
            d = g[key]
            assert d.shape == shape, (name, key, d.shape)
            assert d.dtype == dtype, (name, key, d.dtype)
            assert d.attrs["units"] == units, (name, key, d.attrs["units"])
        origin = g["origin"][...]
        assert (origin[:n_tar] == 0).all() and (origin[n_tar:] == 1).all(), (name, origin)
        assert np.isfinite(g["position_m"][...]).all(), name
        times.append(float(g.attrs["time_s"]))
        steps.append(int(g.attrs["step"]))
    assert times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:])), times
    assert all(b > a for a, b in zip(steps, steps[1:])), steps
    shapes = {"/frames/%s/%s" % (name, key): f["frames"][name][key].shape
              for name in names for key in expected}
    ids = f["particle_id"]
    assert ids.dtype == np.uint32 and ids.attrs["units"] == "1", ids
    assert (ids[...] == np.arange(n)).all(), ids[...]
    shapes["/particle_id"] = ids.shape

root = ET.parse("s.xdmf").getroot()
assert root.tag == "Xdmf", root.tag
collection = root.find("Domain/Grid")
assert collection.get("GridType") == "Collection", collection.attrib
assert collection.get("CollectionType") == "Temporal", collection.attrib
grids = collection.findall("Grid")
assert len(grids) == len(names), (len(grids), len(names))
named = set()
for k, grid in enumerate(grids):
    assert grid.get("GridType") == "Uniform", grid.attrib
    assert float(grid.find("Time").get("Value")) == times[k], k
    topology = grid.find("Topology")
    assert topology.get("TopologyType") == "Polyvertex", topology.attrib
    assert int(topology.get("NumberOfElements")) == n, topology.attrib
    assert topology.find("DataItem").text.strip() == "s.h5:/particle_id", "connectivity"
    assert grid.find("Geometry").get("GeometryType") == "XYZ"
    kinds = {a.get("Name"): a.get("AttributeType") for a in grid.findall("Attribute")}
    assert kinds == {"velocity_m_s": "Vector", "fragment": "Scalar", "origin": "Scalar"}, kinds
    for item in grid.iter("DataItem"):
        assert item.get("Format") == "HDF", item.attrib
        file_name, path = item.text.strip().split(":", 1)
        assert file_name == "s.h5", item.text
        assert path in shapes, path
        dims = tuple(int(v) for v in item.get("Dimensions").split())
        assert dims == shapes[path], (path, dims, shapes[path])
        assert path == "/particle_id" or path.startswith("/frames/%06d/" % k), (k, path)
        named.add(path)
assert named == set(shapes), set(shapes) - named
print("frames", len(names))
)PY";

class Snapshots : public CliTest {};

TEST_F(Snapshots, FramesAndXdmfAgree) {
    if (!have_h5py()) GTEST_SKIP() << DUSTDEM_PYTHON << " cannot import h5py; install python3-h5py";
    const auto r = dustdem("collide --n-tot 40 --v-col 20 --threads 1 --snapshots s.h5 "
                           "--snapshot-every-us 0.2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(files(), (std::vector<std::string>{"s.h5", "s.xdmf"}));
    write_text(folder() / "check.py", check_script);
    const auto check = run_shell(std::string(DUSTDEM_PYTHON) + " check.py 40 20", folder());
    EXPECT_EQ(check.exit_code, 0) << check.err;
    EXPECT_EQ(check.out.rfind("frames ", 0), 0u) << check.out;
    // 0.2 µs apart over a run of at least the 1 µs floor: at least 5 frames after t = 0.
    EXPECT_GE(std::stoi(check.out.substr(7)), 6) << check.out;
}

TEST_F(Snapshots, RunThatFailsHalfWayIsExit1AndLeavesValidFiles) {
    if (!have_h5py()) GTEST_SKIP() << DUSTDEM_PYTHON << " cannot import h5py; install python3-h5py";
    // A step cap of 20000 steps (0.39 µs at Δt = 19.4 ps) stops the run well before its end:
    // SimulationError, exit 1, no result file, and the frames so far readable.
    write_text(folder() / "c.json", R"({"max_steps": 20000})");
    const auto r = dustdem("collide --config c.json --n-tot 40 --v-col 20 --threads 1 "
                           "--snapshots s.h5 --snapshot-every-us 0.05 --out r.json");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("step cap"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(files(), (std::vector<std::string>{"c.json", "s.h5", "s.xdmf"}));
    write_text(folder() / "check.py", check_script);
    const auto check = run_shell(std::string(DUSTDEM_PYTHON) + " check.py 40 20", folder());
    EXPECT_EQ(check.exit_code, 0) << check.err;
}

}  // namespace
}  // namespace dem::cli_test
