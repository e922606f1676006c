# Reads a split run's frames the way ParaView does (VTK's vtkXMLPUnstructuredGridReader, the
# reader behind ParaView's .pvtu): every frame the .pvd names, each .pvtu with its pieces as one
# dataset; checks the point count against summary.json and that every particle id appears once.
# Needs VTK's Python module (`pip install vtk`), so it is not part of CI:
#   mpirun -np 3 target/release/sluice run SCENE --headless --out DIR && python3 tests/tools/check_pvtu.py DIR
import sys, json, re, vtk
from vtk.util.numpy_support import vtk_to_numpy
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
r = vtk.vtkXMLPUnstructuredGridReader()
frames = re.findall(r'file="([^"]+)"', open(f"{d}/particles.pvd").read())
for f in frames:
    r.SetFileName(f"{d}/{f}")
    r.Update()
    g = r.GetOutput()
    ids = vtk_to_numpy(g.GetPointData().GetArray("id"))
    names = [g.GetPointData().GetArrayName(k) for k in range(g.GetPointData().GetNumberOfArrays())]
    assert g.GetNumberOfPoints() == s["particles"], (f, g.GetNumberOfPoints())
    assert len(set(ids.tolist())) == len(ids), "duplicate ids"
    print(f, g.GetNumberOfPoints(), "points,", g.GetNumberOfCells(), "cells, arrays", names)
