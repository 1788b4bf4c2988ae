"""Text in a Meshcat scene: a flat panel whose texture is the text.

Drake's Meshcat draws shapes, meshes and point clouds but has no text primitive. A panel here is
a rectangle (two triangles) in an embedded glTF file: the text is drawn into a PNG by
Pillow and carried inside the glTF as a data URI, with the unlit material
extension so it reads the same whatever the lighting. The glTF goes to Meshcat as an in-memory
mesh (``InMemoryMesh``), so no file is written and nothing is left behind. ``SetText`` replaces
the panel at a Meshcat path; setting the same text again sends nothing.
"""

from __future__ import annotations

import base64
import functools
import io
import json

import numpy as np
from pydrake.common import MemoryFile
from pydrake.geometry import InMemoryMesh, Mesh
from pydrake.math import RigidTransform

_PIXELS_PER_METRE = 1000


@functools.lru_cache(maxsize=8)
def _font(pixels: int):
    from matplotlib import font_manager
    from PIL import ImageFont

    return ImageFont.truetype(font_manager.findfont("DejaVu Sans Mono"), pixels)


def _text_png(lines: list[str], width: float, height: float, font_size: float) -> bytes:
    """The text drawn black on cream, ``font_size`` in points at 100 dpi (Pillow; the font is
    matplotlib's DejaVu Sans Mono, which ships with it)."""
    from PIL import Image, ImageDraw

    size = (int(width * _PIXELS_PER_METRE), int(height * _PIXELS_PER_METRE))
    image = Image.new("RGB", size, (255, 255, 245))
    font = _font(int(font_size * 100 / 72))
    draw = ImageDraw.Draw(image)
    line_height = int(font_size * 100 / 72 * 1.35)
    for index, line in enumerate(lines):
        draw.text(
            (int(0.02 * size[0]), int(0.05 * size[1]) + index * line_height),
            line,
            fill=(0, 0, 0),
            font=font,
        )
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def _data_uri(mime: str, data: bytes) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def panel_gltf(lines: list[str], width: float, height: float, font_size: float = 14) -> dict:
    """An embedded glTF 2.0 document: a ``width`` x ``height`` m rectangle in the panel frame's
    y-z plane, read from -x (its left edge at +y, top line at +z), textured with ``lines``."""
    w, h = width / 2, height / 2
    # Corners in Drake's z-up panel frame (bottom-left, bottom-right, top-right, top-left as
    # seen from -x), written in glTF's y-up axes, which Meshcat turns back: (x, y, z) -> (x, z, -y).
    corners = np.array([[0, w, -h], [0, -w, -h], [0, -w, h], [0, w, h]])
    positions = np.column_stack([corners[:, 0], corners[:, 2], -corners[:, 1]]).astype(np.float32)
    uvs = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float32)
    indices = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint16)
    blob = positions.tobytes() + uvs.tobytes() + indices.tobytes()
    return {
        "asset": {"version": "2.0", "generator": "apprentice meshcat_text"},
        "extensionsUsed": ["KHR_materials_unlit"],
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [
            {
                "primitives": [
                    {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}
                ]
            }
        ],
        "materials": [
            {
                "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0},
                "doubleSided": True,
                "extensions": {"KHR_materials_unlit": {}},
            }
        ],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9729}],
        "images": [{"uri": _data_uri("image/png", _text_png(lines, width, height, font_size))}],
        "buffers": [{"byteLength": len(blob), "uri": _data_uri("application/octet-stream", blob)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": positions.nbytes, "target": 34962},
            {
                "buffer": 0,
                "byteOffset": positions.nbytes,
                "byteLength": uvs.nbytes,
                "target": 34962,
            },
            {
                "buffer": 0,
                "byteOffset": positions.nbytes + uvs.nbytes,
                "byteLength": indices.nbytes,
                "target": 34963,
            },
        ],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": 4,
                "type": "VEC3",
                "min": [float(v) for v in positions.min(axis=0)],
                "max": [float(v) for v in positions.max(axis=0)],
            },
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
    }


class TextPanel:
    """A text panel at one Meshcat path; ``SetText`` redraws it only when the text changes."""

    def __init__(
        self,
        meshcat,
        path: str,
        X_WP: RigidTransform,
        width: float,
        height: float,
        font_size: float = 14,
    ):
        self._meshcat = meshcat
        self._path = path
        self._X_WP = X_WP
        self._size = (width, height)
        self._font_size = font_size
        self._lines: list[str] | None = None

    @property
    def lines(self) -> list[str]:
        """The text shown now (empty before the first ``SetText``)."""
        return list(self._lines or [])

    def SetText(self, lines: list[str]) -> None:
        """Show ``lines`` (one string per line) on the panel."""
        lines = [str(line) for line in lines]
        if lines == self._lines:
            return
        self._lines = lines
        gltf = json.dumps(panel_gltf(lines, *self._size, self._font_size))
        panel = InMemoryMesh(mesh_file=MemoryFile(gltf, ".gltf", "panel.gltf"))
        self._meshcat.SetObject(self._path, Mesh(panel))
        self._meshcat.SetTransform(self._path, self._X_WP)
