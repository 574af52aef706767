"""The URDF text and mesh files handed to MuJoCo's URDF importer.

MuJoCo's importer reads the URDF from a string (``MjSpec.from_string(urdf, assets=...)``) and
its meshes from the ``assets`` given with it, so this module does what a file-based import
would: it finds each collision mesh, reads it, and renames it in the text to its asset name.

* **Lookup**, as nullspace's own loader finds meshes (``MeshOptions::resolve`` in
  nullspace-kinematics): ``package://PKG/FILE`` (or ``model://``) in the URDF's folder, then
  in each of ``robot.mesh_paths`` (the manifest's), then in each folder of
  ``ROS_PACKAGE_PATH``, as ``FOLDER/PKG/FILE`` or, in a folder itself named ``PKG``, as
  ``FOLDER/FILE``; a relative name (or ``file://`` one) in the URDF's folder, then in those
  folders; an absolute one as it is. The first existing file wins.
* **Formats.** MuJoCo reads binary STL and OBJ. An ASCII STL is converted to binary, and a
  simple COLLADA file (triangles over one position source, a ``<unit>`` scale, no node
  transforms) to OBJ: tiago-like has both. A mesh that cannot be found or read is left out with
  a warning; its link keeps its other shapes, and nullspace's own collision model is unaffected.
* **Visuals** are dropped: MuJoCo would discard them anyway, but would first try to open their
  meshes.
"""

from __future__ import annotations

import os
import struct
import xml.etree.ElementTree as ElementTree
from pathlib import Path
from typing import TYPE_CHECKING, Optional, Sequence

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from .._core import Robot

#: URI schemes whose first path component is a package name (ROS, Gazebo).
PACKAGE_SCHEMES = ("package://", "model://")


def mesh_search_paths(robot: "Robot") -> list[Path]:
    """Where a robot's meshes are looked for after its URDF's folder: the manifest's
    ``mesh_paths``, then the folders of ``ROS_PACKAGE_PATH`` (empty entries dropped)."""
    ros = os.environ.get("ROS_PACKAGE_PATH", "")
    return list(robot.mesh_paths) + [Path(folder) for folder in ros.split(os.pathsep) if folder]


def resolve_mesh(filename: str, urdf_folder: Path, search_paths: Sequence[Path]) -> Optional[Path]:
    """The file a URDF's mesh ``filename`` names (lookup order in the module docstring), or
    None when no candidate exists."""
    candidates: list[Path] = []
    scheme = next((s for s in PACKAGE_SCHEMES if filename.startswith(s)), None)
    if scheme is not None:
        package, _, rest = filename[len(scheme) :].partition("/")
        for folder in [urdf_folder, *search_paths]:
            candidates.append(folder / package / rest)
            if folder.resolve().name == package:
                candidates.append(folder / rest)
    else:
        path = Path(filename[len("file://") :] if filename.startswith("file://") else filename)
        if path.is_absolute():
            candidates.append(path)
        else:
            candidates += [folder / path for folder in [urdf_folder, *search_paths]]
    return next((candidate for candidate in candidates if candidate.is_file()), None)


def mesh_asset(path: Path) -> tuple[Optional[bytes], str]:
    """A mesh file as MuJoCo reads it, and the suffix of that format: STL (an ASCII one as
    binary) and OBJ as they are, a simple COLLADA file as OBJ; None for anything else."""
    suffix = path.suffix.lower()
    raw = path.read_bytes()
    if suffix == ".obj":
        return raw, suffix
    if suffix == ".stl":
        is_ascii = raw[:5].lower() == b"solid" and b"facet" in raw[:1000]
        return (binary_stl_from_ascii(raw.decode("utf-8", "replace")) if is_ascii else raw), suffix
    if suffix == ".dae":
        obj = obj_from_collada(raw.decode("utf-8", "replace"))
        return (obj.encode() if obj is not None else None), ".obj"
    return None, suffix


def binary_stl_from_ascii(text: str) -> bytes:
    """An ASCII STL as the binary STL MuJoCo reads (it reads no ASCII STL). Normals are left
    zero: MuJoCo computes its own."""
    vertices = [
        float(value)
        for line in text.splitlines()
        if line.strip().startswith("vertex")
        for value in line.split()[1:4]
    ]
    triangles = len(vertices) // 9
    body = b"".join(
        struct.pack("<12fH", 0.0, 0.0, 0.0, *vertices[9 * i : 9 * i + 9], 0)
        for i in range(triangles)
    )
    return b"\0" * 80 + struct.pack("<I", triangles) + body


def obj_from_collada(text: str) -> Optional[str]:
    """The triangles of a simple COLLADA file (`<triangles>` over one position source, `<unit>`
    scale, no node transforms) as OBJ text; None for anything else, rather than a wrong shape."""
    root = ElementTree.fromstring(text)
    ns = root.tag[: root.tag.index("}") + 1] if root.tag.startswith("{") else ""
    unit = root.find(f"{ns}asset/{ns}unit")
    scale = float(unit.get("meter", "1")) if unit is not None else 1.0
    if (
        root.find(f".//{ns}node/{ns}matrix") is not None
        or root.find(f".//{ns}polylist") is not None
    ):
        return None
    lines: list[str] = []
    offset = 0
    for mesh in root.iter(f"{ns}mesh"):
        points = _collada_positions(mesh, ns)
        if points is None:
            return None
        points = points * scale
        lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in points]
        for triangles in mesh.findall(f"{ns}triangles"):
            inputs = triangles.findall(f"{ns}input")
            indices_text = triangles.findtext(f"{ns}p")
            if not inputs or indices_text is None:
                return None
            stride = 1 + max(int(item.get("offset", "0")) for item in inputs)
            vertex_offset = next(
                (
                    int(item.get("offset", "0"))
                    for item in inputs
                    if item.get("semantic") == "VERTEX"
                ),
                None,
            )
            if vertex_offset is None:
                return None
            indices = np.array(indices_text.split(), dtype=int)[vertex_offset::stride]
            lines += [
                f"f {a + 1 + offset} {b + 1 + offset} {c + 1 + offset}"
                for a, b, c in indices.reshape(-1, 3)
            ]
        offset += len(points)
    return "\n".join(lines) + "\n" if lines else None


def _collada_positions(mesh: ElementTree.Element, ns: str) -> Optional[npt.NDArray[np.float64]]:
    """The (n, 3) vertex positions of a COLLADA `<mesh>`: its `<vertices>` POSITION source's
    float array; None if it has none."""
    vertices = mesh.find(f"{ns}vertices")
    position = vertices.find(f"{ns}input[@semantic='POSITION']") if vertices is not None else None
    if position is None:
        return None
    source_id = position.get("source", "").lstrip("#")
    for source in mesh.findall(f"{ns}source"):
        if source.get("id") == source_id:
            values = source.findtext(f"{ns}float_array")
            return np.array(values.split(), dtype=float).reshape(-1, 3) if values else None
    return None


def prepared_urdf(
    urdf_path: Path, search_paths: Sequence[Path] = ()
) -> tuple[str, dict[str, bytes], list[str]]:
    """The URDF text MuJoCo's importer can read, the mesh files it refers to (by asset name),
    and what was left out on the way (one message each)."""
    tree = ElementTree.parse(urdf_path)
    assets: dict[str, bytes] = {}
    warnings: list[str] = []
    for link in tree.getroot().iter("link"):
        for visual in list(link.findall("visual")):
            link.remove(visual)
        for collision in list(link.findall("collision")):
            mesh = collision.find("geometry/mesh")
            if mesh is None:
                continue
            filename = mesh.get("filename", "")
            resolved = resolve_mesh(filename, urdf_path.parent, search_paths)
            content, suffix = mesh_asset(resolved) if resolved is not None else (None, "")
            if content is None:
                warnings.append(
                    f"link `{link.get('name')}`: collision mesh `{filename}` could not be read; "
                    "left out"
                )
                link.remove(collision)
                continue
            name = f"nullspace_mesh_{len(assets)}{suffix}"
            assets[name] = content
            mesh.set("filename", name)
    return ElementTree.tostring(tree.getroot(), encoding="unicode"), assets, warnings
