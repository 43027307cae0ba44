"""Runs the quick study to failure (so that cracks form), opens its XDMF in ParaView's XDMF
reader and checks it against the results file: one time step per snapshot at its time,
particle / contact / crack counts, field names, crack modes and stages. Fails if the file
does not load. Exit code 77 (ctest: skipped) without ParaView.

    pvpython --force-offscreen-rendering xdmf_paraview.py STUDY.toml OUT_DIR CACHE_DIR
(with PYTHONPATH reaching the creepdem module, which runs the study and reads results.h5 for
the expected values)."""
import math
import pathlib
import sys

try:
    from paraview import servermanager
    from paraview.simple import XDMFReader
except ImportError as e:
    print(f"skipped: ParaView's Python modules are not available ({e}); scripts/setup.sh --with-paraview")
    sys.exit(77)

import creepdem

study = creepdem.load_study(sys.argv[1]).with_settings({"test.continue_to_failure": True})
out = pathlib.Path(sys.argv[2])
creepdem.run(study, out, cache_dir=sys.argv[3])
xdmf, h5 = out / "results.xdmf", out / "results.h5"
rec = creepdem.read_results(h5)
snaps = [s for s in rec.snapshots if len(s["particles"]["x"]) > 0]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


reader = XDMFReader(FileNames=[str(xdmf)])
times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else [reader.TimestepValues]
check(len(times) == len(snaps), f"{len(times)} time steps, {len(snaps)} snapshots")
blocks_seen = set()
for k, (t, snap) in enumerate(zip(times, snaps)):
    check(math.isclose(t, snap["t_dem"], rel_tol=1e-12), f"step {k}: time {t} != t_dem {snap['t_dem']}")
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    grids = {}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        name = it.GetCurrentMetaData().Get(data.NAME())
        grids[name] = it.GetCurrentDataObject()
        it.GoToNextItem()
    n_cracks = int((rec.cracks["time"] <= snap["t_dem"]).sum())
    expected = {"particles": (len(snap["particles"]["x"]), ["radius", "velocity", "omega"], "point"),
                "contacts": (len(snap["contacts"]["i"]), ["is_fj", "fn", "fs", "moment", "bonded_elements"], "cell")}
    if n_cracks:
        expected["cracks"] = (n_cracks, ["mode", "time", "stage"], "point")
    for kind, (count, fields, center) in expected.items():
        grid = next((g for name, g in grids.items() if name.endswith("_" + kind)), None)
        if grid is None:
            failures.append(f"step {k}: no {kind} grid among {sorted(grids)}")
            continue
        blocks_seen.add(kind)
        n = grid.GetNumberOfPoints() if kind != "contacts" else grid.GetNumberOfCells()
        check(n == count, f"step {k}: {kind}: {n} elements, expected {count}")
        arrays = grid.GetPointData() if center == "point" else grid.GetCellData()
        names = {arrays.GetArrayName(i) for i in range(arrays.GetNumberOfArrays())}
        check(set(fields) <= names, f"step {k}: {kind}: fields {sorted(names)}, expected {fields}")
        if kind == "cracks" and "mode" in names:
            lo, hi = arrays.GetArray("mode").GetRange()
            check(0 <= lo and hi <= 1, f"step {k}: crack modes in [{lo}, {hi}]")
            sel = rec.cracks["time"] <= snap["t_dem"]
            want = (float(rec.cracks["stage"][sel].min()), float(rec.cracks["stage"][sel].max()))
            got = arrays.GetArray("stage").GetRange()
            check(tuple(got) == want, f"step {k}: crack stages {got}, expected {want}")
check(blocks_seen == {"particles", "contacts", "cracks"}, f"grids seen: {sorted(blocks_seen)}")
check(rec.failure["failed"] and len(rec.cracks["time"]) > 0, "the run to failure formed no crack")
if failures:
    print("XDMF check failed:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"{xdmf}: {len(times)} time steps; grids {sorted(blocks_seen)}; "
      f"{len(snaps[-1]['particles']['x'])} particles, {int((rec.cracks['time'] <= snaps[-1]['t_dem']).sum())} cracks "
      f"at the last step: ok")
