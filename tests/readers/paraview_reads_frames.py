# Run by ParaView's pvpython (tests/readers/run_reader_tests.sh paraview): opens RUN.xdmf, the
# sidecar `vibrochute run` writes next to RUN.h5, the way a user does (OpenDataFile, which picks the
# Xdmf3 reader) and with both Xdmf3 readers by name, and checks against the HDF5 arrays (h5py): the
# time steps are /frames/t exactly; at the first, middle and last frame there are two point sets,
# `flowing` and `base`, with one vertex cell per point, whose points, radius, id and velocity (and
# angular_velocity for the flowing grains) equal the run file's, bit for bit.
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview import simple

run, xdmf = sys.argv[1], sys.argv[2]
f = h5py.File(run, "r")
t = f["/frames/t"][:]
sets = {name: {"position": f[f"/frames/{name}/position"], "velocity": f[f"/frames/{name}/velocity"],
               "radius": f[f"/frames/{name}/radius"][:], "id": f[f"/frames/{name}/id"][:]}
        for name in ("flowing", "base")}
sets["flowing"]["angular_velocity"] = f["/frames/flowing/angular_velocity"]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def leaves(data):
    if data.IsA("vtkMultiBlockDataSet"):
        for b in range(data.GetNumberOfBlocks()):
            yield from leaves(data.GetBlock(b))
    elif data.IsA("vtkMultiPieceDataSet"):
        for p in range(data.GetNumberOfPieces()):
            yield from leaves(data.GetPiece(p))
    elif data is not None:
        yield data


def array(grid, name):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    a = grid.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a)


readers = {"OpenDataFile": simple.OpenDataFile(xdmf),
           "Xdmf3ReaderS": simple.Xdmf3ReaderS(FileName=[xdmf]),
           "Xdmf3ReaderT": simple.Xdmf3ReaderT(FileName=[xdmf])}
for label, reader in readers.items():
    reader.UpdatePipelineInformation()
    steps = np.array(reader.TimestepValues)
    print(f"{label} ({reader.GetXMLName()}): {len(steps)} time steps, {len(t)} frames in the run file")
    check(len(steps) == len(t) and np.array_equal(steps, t), f"{label}: time steps are /frames/t")
    for k in sorted({0, len(t) // 2, len(t) - 1}):
        reader.UpdatePipeline(t[k])
        grids = list(leaves(sm.Fetch(reader)))
        by_size = {g.GetNumberOfPoints(): g for g in grids}
        check(len(grids) == 2, f"{label} frame {k}: two point sets, got {len(grids)}")
        for name, ref in sets.items():
            n = len(ref["radius"])
            g = by_size.get(n)
            check(g is not None, f"{label} frame {k}: a set of {n} points ({name})")
            if g is None:
                continue
            from vtkmodules.util.numpy_support import vtk_to_numpy
            points = vtk_to_numpy(g.GetPoints().GetData())
            check(np.array_equal(points, ref["position"][k]), f"{label} frame {k} {name}: positions")
            check(g.GetNumberOfCells() == n, f"{label} frame {k} {name}: one vertex cell per grain")
            check(np.array_equal(array(g, "radius"), ref["radius"]), f"{label} frame {k} {name}: radius")
            check(np.array_equal(array(g, "id"), ref["id"]), f"{label} frame {k} {name}: id")
            check(np.array_equal(array(g, "velocity"), ref["velocity"][k]), f"{label} frame {k} {name}: velocity")
            if "angular_velocity" in ref:
                check(np.array_equal(array(g, "angular_velocity"), ref["angular_velocity"][k]),
                      f"{label} frame {k} {name}: angular_velocity")
        print(f"  frame {k} (t = {t[k]:.4f}): " + ", ".join(f"{g.GetNumberOfPoints()} points" for g in grids))
if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print("ParaView reads the frames: every check passed")
