"""The bodies in the XDMF indexes, read back with real readers (issue 19 item 3).

Runs a tilted disk and a sphere falling in a small box with volume snapshots, then reads
fields/fields.xmf with ElementTree and the HDF5 it points to with h5py, as ParaView would:
every snapshot lists each body as a triangle mesh whose DataItems resolve, the mesh is closed
(each edge once in each direction), and its centroid lies within a cell of the body's position
in trajectory.h5 at that step. The same for trajectory.xmf (the bodies alone at every
trajectory row, from bodies.h5, each time step a hyperslab of the points).

  python3 check_body_surfaces.py SETTLER_BINARY WORK_DIR
"""
import json
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

import h5py
import numpy as np

SCENE = {
    "settler_scene": 1, "name": "surfaces", "domain": {"cells": [24, 40, 24]},
    "fluid": {"viscosity": 0.1},
    # y periodic: the sphere, started low and moving down, crosses the bottom face and must be
    # drawn at the top, where the fluid is, not at its unwrapped position below the domain.
    "boundaries": {f"{a}_{s}": ("periodic" if a == "y" else "wall")
                   for a in "xyz" for s in ("lo", "hi")},
    "gravity": [0, -1e-4, 0],
    "bodies": [
        {"name": "disk", "shape": {"kind": "cylinder", "diameter": 10, "length": 3},
         "density": 1.5, "position": [12, 28, 12], "orientation": {"axis": [1, 0.2, 0], "angle_deg": 70},
         "motion": "free"},
        {"name": "ball", "shape": {"kind": "sphere", "diameter": 6}, "density": 8,
         "position": [12, 0.8, 12], "velocity": [0, -0.06, 0], "motion": "free"}],
    "run": {"steps": 120},
    "output": {"trajectory_every": 40, "fields_every": 40, "volume": True},
}


PERIOD = np.array([0.0, 40.0, 0.0])  # the domain's length along its periodic axes


def drawn_at(position):
    """Where a picture draws a body: its position brought into the domain on periodic axes."""
    wrapped = np.array(position, dtype=float)
    for a in range(3):
        if PERIOD[a] > 0:
            wrapped[a] %= PERIOD[a]
    return wrapped


def data(item, base):
    file, path = item.text.strip().split(":", 1)
    with h5py.File(base / file, "r") as f:
        return f[path][()]


def hyperslab(item, base):
    """An XDMF HyperSlab DataItem: start, stride, count (one row each) over an HDF5 dataset."""
    spec, source = item.findall("DataItem")
    start, stride, count = np.array(spec.text.split(), dtype=int).reshape(3, -1)
    whole = data(source, base)
    index = tuple(slice(a, a + s * c, s) for a, s, c in zip(start, stride, count))
    return whole[index].reshape(-1, 3)


def closed(triangles):
    directed = Counter((int(t[k]), int(t[(k + 1) % 3])) for t in triangles for k in range(3))
    return all(c == 1 and directed[(b, a)] == 1 for (a, b), c in directed.items())


def check_trajectory_index(run, traj):
    root = ET.parse(run / "trajectory.xmf").getroot()
    grids = {g.get("Name"): g for g in root.find("Domain").findall("Grid")}
    checked = 0
    for name in ("disk", "ball"):
        series = grids[f"body_{name}"].findall("Grid")
        steps = list(traj[f"bodies/{name}/step"][()])
        assert len(series) == len(steps), (name, len(series), len(steps))
        for g in series:
            step = int(float(g.find("Time").get("Value")))
            points = hyperslab(g.find("Geometry/DataItem"), run)
            triangles = data(g.find("Topology/DataItem"), run)
            assert closed(triangles), f"{name} at step {step}: not closed"
            where = drawn_at(traj[f"bodies/{name}/position"][steps.index(step)])
            off = np.linalg.norm(points.mean(axis=0) - where)
            assert off < 1.0, f"{name} at step {step}: centroid {off:.3f} cells off (trajectory)"
            checked += 1
    return checked


def main():
    binary, work = sys.argv[1], Path(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    (work / "scene.json").write_text(json.dumps(SCENE))
    subprocess.run([binary, "run", str(work / "scene.json"), "--out", str(work / "run"),
                    "--threads", "1", "--quiet"], check=True)
    fields = work / "run" / "fields"
    root = ET.parse(fields / "fields.xmf").getroot()
    grids = {g.get("Name"): g for g in root.find("Domain").findall("Grid")}
    assert "volume" in grids, sorted(grids)
    traj = h5py.File(work / "run" / "trajectory.h5", "r")
    checked = crossed = 0
    for name in ("disk", "ball"):
        series = grids[f"body_{name}"].findall("Grid")
        assert len(series) == 3, (name, len(series))
        steps = list(traj[f"bodies/{name}/step"][()])
        for g in series:
            step = int(float(g.find("Time").get("Value")))
            points = data(g.find("Geometry/DataItem"), fields)
            triangles = data(g.find("Topology/DataItem"), fields)
            assert int(g.find("Topology").get("NumberOfElements")) == len(triangles)
            assert triangles.min() == 0 and triangles.max() == len(points) - 1
            assert closed(triangles), f"{name} at step {step}: the surface is not closed"
            attributes = {a.get("Name"): data(a.find("DataItem"), fields)
                          for a in g.findall("Attribute")}
            assert set(attributes) == {"body_id", "velocity", "angular_velocity"}, attributes
            assert len(attributes["velocity"]) == len(points)
            unwrapped = traj[f"bodies/{name}/position"][steps.index(step)]
            crossed += name == "ball" and unwrapped[1] < 0
            off = np.linalg.norm(points.mean(axis=0) - drawn_at(unwrapped))
            assert off < 1.0, f"{name} at step {step}: centroid {off:.3f} cells from its position"
            velocity = traj[f"bodies/{name}/velocity"][steps.index(step)]
            assert np.allclose(attributes["velocity"][0], velocity, rtol=1e-5, atol=1e-7)
            checked += 1
    assert crossed > 0, "the sphere never crossed the periodic face: the wrap went untested"
    along = check_trajectory_index(work / "run", traj)
    print(f"{checked} body surfaces of the field snapshots and {along} of trajectory.xmf read "
          "back closed and in place")


if __name__ == "__main__":
    main()
