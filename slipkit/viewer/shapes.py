"""Meshcat primitives placed in the world: tubes, arrows, frames, labels.

All points and directions are in the frame of the meshcat node drawn into
(the scene's world frame, see :mod:`slipkit.viewer.compose`), in metres.
meshcat's ``Cylinder`` lies along its local ``y`` axis, centred on its origin;
the helpers here hide that.
"""

from __future__ import annotations

import io

import meshcat.geometry as mg
import numpy as np

from slipkit.core.rotations import perpendicular, unit

TUBE_SIDES = 10


def color_int(rgb) -> int:
    """``(r, g, b)`` in [0, 1] to the 0xRRGGBB integer meshcat wants."""
    r, g, b = (int(round(255 * float(c))) for c in rgb[:3])
    return (r << 16) + (g << 8) + b


def material(rgb, opacity: float = 1.0, shaded: bool = True, **kwargs):
    """A Phong (lit) or basic (unlit) material of one colour."""
    kind = mg.MeshPhongMaterial if shaded else mg.MeshBasicMaterial
    return kind(color=color_int(rgb), opacity=opacity, **kwargs)


def homogeneous(world_R_local: np.ndarray, world_p_local) -> np.ndarray:
    """4x4 transform ``world_T_local``."""
    world_T_local = np.eye(4)
    world_T_local[:3, :3] = world_R_local
    world_T_local[:3, 3] = world_p_local
    return world_T_local


def rotation_y_along(direction) -> np.ndarray:
    """A rotation ``world_R_local`` whose local ``y`` axis is ``direction``."""
    y = unit(direction)
    x = perpendicular(y)
    z = np.cross(x, y)
    return np.column_stack([x, y, z])


def cylinder_transform(start, end) -> np.ndarray:
    """Placement of a meshcat cylinder of height ``|end - start|`` spanning the two points."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    return homogeneous(rotation_y_along(end - start), 0.5 * (start + end))


def set_cylinder(node, start, end, radius: float, rgb, opacity: float = 1.0) -> None:
    """A solid cylinder from ``start`` to ``end``."""
    height = float(np.linalg.norm(np.asarray(end, float) - np.asarray(start, float)))
    node.set_object(mg.Cylinder(height, radius), material(rgb, opacity))
    node.set_transform(cylinder_transform(start, end))


def set_arrow(node, start, direction, length: float, radius: float, rgb) -> None:
    """An arrow of ``length`` from ``start`` along ``direction``: shaft and cone."""
    direction = unit(direction)
    start = np.asarray(start, float)
    head = min(6.0 * radius, 0.35 * length)
    shaft_end = start + (length - head) * direction
    set_cylinder(node["shaft"], start, shaft_end, radius, rgb)
    node["head"].set_object(mg.Cylinder(head, radiusTop=0.0, radiusBottom=2.5 * radius), material(rgb))
    node["head"].set_transform(cylinder_transform(shaft_end, start + length * direction))


def set_triad(node, world_T_frame: np.ndarray, length: float, radius: float) -> None:
    """The axes of a frame: x red, y green, z blue."""
    origin = world_T_frame[:3, 3]
    for index, (name, rgb) in enumerate((("x", (0.9, 0.1, 0.1)), ("y", (0.1, 0.75, 0.1)),
                                         ("z", (0.1, 0.25, 0.95)))):
        set_cylinder(node[name], origin, origin + length * world_T_frame[:3, index], radius, rgb)


def tube_geometry(points: np.ndarray, radius: float, rgb_per_point: np.ndarray | None = None):
    """A closed-sided tube along a polyline, as a triangle mesh.

    ``points``: (n, 3), n >= 2; ``rgb_per_point``: optional (n, 3) colours,
    drawn with a ``vertexColors`` material. The ring frames are carried along
    the curve by parallel transport, so the tube does not twist.
    """
    points = np.asarray(points, dtype=float)
    tangents = np.gradient(points, axis=0)
    tangents /= np.maximum(np.linalg.norm(tangents, axis=1, keepdims=True), 1e-12)
    normal = perpendicular(tangents[0])
    angles = np.linspace(0.0, 2.0 * np.pi, TUBE_SIDES, endpoint=False)
    rings = []
    for tangent in tangents:
        normal = unit(normal - (normal @ tangent) * tangent)
        binormal = np.cross(tangent, normal)
        rings.append(np.outer(np.cos(angles), normal) + np.outer(np.sin(angles), binormal))
    vertices = (points[:, None, :] + radius * np.asarray(rings)).reshape(-1, 3)
    faces = []
    for i in range(len(points) - 1):
        for j in range(TUBE_SIDES):
            a, b = i * TUBE_SIDES + j, i * TUBE_SIDES + (j + 1) % TUBE_SIDES
            faces += [(a, b, b + TUBE_SIDES), (a, b + TUBE_SIDES, a + TUBE_SIDES)]
    colors = None if rgb_per_point is None else np.repeat(np.asarray(rgb_per_point, float), TUBE_SIDES, axis=0)
    return mg.TriangularMeshGeometry(vertices, np.asarray(faces), color=colors)


def set_tube(node, points, radius: float, rgb=(0.5, 0.5, 0.5), rgb_per_point=None,
             opacity: float = 1.0) -> None:
    """A tube along ``points``, one colour or coloured point by point."""
    geometry = tube_geometry(points, radius, rgb_per_point)
    if rgb_per_point is None:
        node.set_object(geometry, material(rgb, opacity))
    else:
        node.set_object(geometry, mg.MeshLambertMaterial(vertexColors=True, opacity=opacity))


def text_png(text: str, height_px: int = 96, rgb=(0.1, 0.1, 0.1)) -> tuple[bytes, float]:
    """``text`` rendered on a transparent PNG; returns (bytes, width / height)."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=int(0.8 * height_px))
    left, top, right, bottom = font.getbbox(text)
    width = right - left + height_px // 2
    image = Image.new("RGBA", (width, height_px), (255, 255, 255, 0))
    fill = tuple(int(255 * c) for c in rgb) + (255,)
    ImageDraw.Draw(image).text((height_px // 4 - left, (height_px - (bottom - top)) // 2 - top),
                               text, font=font, fill=fill)
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue(), width / height_px


def set_label(node, text: str, center, right, up, height: float, rgb=(0.1, 0.1, 0.1)) -> None:
    """A flat text label centred at ``center``, reading along ``right``, upright along ``up``."""
    data, aspect = text_png(text, rgb=rgb)
    texture = mg.ImageTexture(image=mg.PngImage(data))
    # Front side only: the thin box's back face would show the text mirrored through it.
    label_material = mg.MeshBasicMaterial(map=texture, transparent=True, side=0)
    width = aspect * height
    node.set_object(mg.Box([width, height, 1e-4]), label_material)
    right = unit(right)
    up = unit(up - (up @ right) * right)
    node.set_transform(homogeneous(np.column_stack([right, up, np.cross(right, up)]), center))
