#!/usr/bin/env python3
"""Writes the collision meshes of robots/tiago-like: simple solids of our own, in each format
real URDFs ship (binary and ASCII STL, Wavefront OBJ, COLLADA), so that loading all of them is
exercised; and crate.stl, a mesh obstacle of self_collision.toml. Run it from anywhere; it writes next to itself and is deterministic:

    python3 robots/tiago-like/meshes/make_meshes.py

Sizes are in metres unless a file says otherwise (forearm.dae is in millimetres through its
<unit>; upper_arm.obj is a unit tube that the URDF scales). Python 3 standard library only.
"""

import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def prism(polygon, z0, z1):
    """Triangles of the closed prism over a polygon (counter-clockwise, star-shaped from its
    first vertex) between heights z0 and z1."""
    n = len(polygon)
    bottom = [(x, y, z0) for x, y in polygon]
    top = [(x, y, z1) for x, y in polygon]
    triangles = []
    for i in range(1, n - 1):
        triangles.append((bottom[0], bottom[i + 1], bottom[i]))
        triangles.append((top[0], top[i], top[i + 1]))
    for i in range(n):
        j = (i + 1) % n
        triangles.append((bottom[i], bottom[j], top[j]))
        triangles.append((bottom[i], top[j], top[i]))
    return triangles


def box(x0, y0, z0, x1, y1, z1):
    return prism([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1)


def polygon(sides, radius):
    return [
        (radius * math.cos(2 * math.pi * k / sides), radius * math.sin(2 * math.pi * k / sides))
        for k in range(sides)
    ]


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u = (bx - ax, by - ay, bz - az)
    v = (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(c * c for c in n)) or 1.0
    return tuple(c / length for c in n)


def write_binary_stl(name, triangles):
    header = b"nullspace tiago-like collision mesh (ours)".ljust(80, b" ")
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(header)
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            f.write(struct.pack("<3f", *normal(t)))
            for vertex in t:
                f.write(struct.pack("<3f", *vertex))
            f.write(struct.pack("<H", 0))


def write_ascii_stl(name, triangles):
    lines = ["solid " + name]
    for t in triangles:
        lines.append("  facet normal %.6g %.6g %.6g" % normal(t))
        lines.append("    outer loop")
        for vertex in t:
            lines.append("      vertex %.6g %.6g %.6g" % vertex)
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid " + name)
    with open(os.path.join(HERE, name), "w") as f:
        f.write("\n".join(lines) + "\n")


def indexed(triangles):
    vertices, index, faces = [], {}, []
    for t in triangles:
        face = []
        for vertex in t:
            key = tuple(round(c, 9) for c in vertex)
            if key not in index:
                index[key] = len(vertices)
                vertices.append(key)
            face.append(index[key])
        faces.append(face)
    return vertices, faces


def write_obj(name, triangles):
    vertices, faces = indexed(triangles)
    lines = ["# nullspace tiago-like collision mesh (ours)", "o " + name.split(".")[0]]
    lines += ["v %.6g %.6g %.6g" % v for v in vertices]
    lines += ["f %d %d %d" % tuple(i + 1 for i in f) for f in faces]
    with open(os.path.join(HERE, name), "w") as f:
        f.write("\n".join(lines) + "\n")


def write_dae(name, triangles, unit=1.0):
    vertices, faces = indexed(triangles)
    positions = " ".join("%.6g %.6g %.6g" % v for v in vertices)
    indices = " ".join(" ".join(str(i) for i in f) for f in faces)
    geometry = name.split(".")[0]
    text = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <contributor><authoring_tool>nullspace make_meshes.py</authoring_tool></contributor>
    <unit name="unit" meter="{unit}"/>
    <up_axis>Z_UP</up_axis>
  </asset>
  <library_geometries>
    <geometry id="{geometry}-mesh" name="{geometry}">
      <mesh>
        <source id="{geometry}-positions">
          <float_array id="{geometry}-positions-array" count="{3 * len(vertices)}">{positions}</float_array>
          <technique_common>
            <accessor source="#{geometry}-positions-array" count="{len(vertices)}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="{geometry}-vertices">
          <input semantic="POSITION" source="#{geometry}-positions"/>
        </vertices>
        <triangles count="{len(faces)}">
          <input semantic="VERTEX" source="#{geometry}-vertices" offset="0"/>
          <p>{indices}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="{geometry}" name="{geometry}" type="NODE">
        <instance_geometry url="#{geometry}-mesh" name="{geometry}"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#Scene"/>
  </scene>
</COLLADA>
"""
    with open(os.path.join(HERE, name), "w") as f:
        f.write(text)


def main():
    # The fixed torso column on the platform (binary STL).
    write_binary_stl("torso_fixed.stl", box(-0.11, -0.11, 0.25, 0.11, 0.11, 0.95))
    # The lifting torso: a column with the shoulder block in front, an L in side view
    # (binary STL; not convex: its hull fills the notch under the shoulder).
    l_shape = [(-0.12, -0.14), (0.12, -0.14), (0.12, 0.0), (0.24, 0.0), (0.24, 0.16), (-0.12, 0.16)]
    # The L lies in x-z: build it in x-y, swap y and z (a mirror, so the triangles turn over).
    triangles = [tuple(reversed([(x, z, y) for (x, y, z) in t])) for t in prism(l_shape, -0.11, 0.11)]
    write_binary_stl("torso_lift.stl", triangles)
    # Shoulder housing of arm_1 (COLLADA, metres): an octagonal drum.
    write_dae("shoulder.dae", prism(polygon(8, 0.065), -0.02, 0.12))
    # Upper arm: a unit octagonal tube the URDF scales to radius 0.05 m, length 0.3 m (OBJ).
    write_obj("upper_arm.obj", prism(polygon(8, 1.0), 0.0, 1.0))
    # Elbow block (ASCII STL).
    write_ascii_stl("elbow.stl", box(-0.055, -0.055, -0.06, 0.055, 0.055, 0.06))
    # Forearm tube in millimetres (COLLADA <unit meter="0.001">).
    write_dae("forearm.dae", prism(polygon(8, 42.0), 0.0, 280.0), unit=0.001)
    # Wrist and a two-finger gripper: a palm with two fingers, a U (binary STL, not convex).
    gripper = box(-0.04, -0.05, 0.0, 0.04, 0.05, 0.06)
    gripper += box(-0.02, -0.05, 0.06, 0.02, -0.03, 0.14)
    gripper += box(-0.02, 0.03, 0.06, 0.02, 0.05, 0.14)
    write_binary_stl("gripper.stl", gripper)
    # Not a robot part: the crate obstacle of self_collision.toml (ASCII STL), 0.24 m square
    # with 0.04 m chamfers on its vertical edges, 0.2 m tall, its origin at the bottom's centre.
    c, h = 0.12, 0.04
    crate = [(-c + h, -c), (c - h, -c), (c, -c + h), (c, c - h), (c - h, c), (-c + h, c), (-c, c - h), (-c, -c + h)]
    write_ascii_stl("crate.stl", prism(crate, 0.0, 0.2))


if __name__ == "__main__":
    main()
