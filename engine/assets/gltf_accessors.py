"""Checked access to a glTF document: typed JSON fields, buffers, buffer views, accessors.

Every read validates first and names the JSON path on failure
(``accessors[3].count``). Accessor bounds (``byteOffset + stride * (count - 1)
+ element size``) are checked against the buffer view, and the view against
its buffer, before a single element is read, so a huge declared count fails
fast without allocating.
"""

from __future__ import annotations

import numpy as np

from engine.assets.errors import ModelLoadError
from engine.assets.gltf_container import GltfFile, read_external, resolve_uri

Array = np.ndarray

COMPONENT_TYPES: dict[int, np.dtype] = {
    5120: np.dtype("<i1"),
    5121: np.dtype("<u1"),
    5122: np.dtype("<i2"),
    5123: np.dtype("<u2"),
    5125: np.dtype("<u4"),
    5126: np.dtype("<f4"),
}
"""glTF componentType -> little-endian numpy dtype."""

TYPE_SIZES: dict[str, int] = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
"""glTF accessor type -> number of components."""

MAX_ZERO_FILLED_BYTES = 1 << 28
"""Largest accessor without a bufferView (all zeros) we agree to allocate, in bytes."""


class GltfDocument:
    """A glTF document with checked field access and cached buffers.

    Args:
        gltf: the parsed file.
    """

    def __init__(self, gltf: GltfFile) -> None:
        self.file = gltf
        self.path = gltf.path
        self._buffers: dict[int, bytes] = {}
        self._arrays: dict[str, list[dict]] = {}

    def fail(self, where: str, problem: str) -> ModelLoadError:
        """The error for ``problem`` at JSON path ``where`` (to be raised by the caller)."""
        return ModelLoadError(self.path, where, problem)

    # -- typed JSON fields --------------------------------------------------------------------

    def array(self, name: str) -> list[dict]:
        """Top-level array ``name`` (empty if absent), each entry checked to be an object.

        Checked once and cached: references look their collection up for every
        node, so re-checking would make loading quadratic in the node count.
        """
        cached = self._arrays.get(name)
        if cached is not None:
            return cached
        value = self.file.doc.get(name, [])
        if not isinstance(value, list):
            raise self.fail(name, "must be an array")
        for i, item in enumerate(value):
            if not isinstance(item, dict):
                raise self.fail(f"{name}[{i}]", "must be an object")
        self._arrays[name] = value
        return value

    def integer(self, obj: dict, key: str, where: str, *, default: int | None = None,
                minimum: int = 0) -> int:
        """Integer field ``obj[key]`` >= ``minimum``; ``default`` if absent (required when None)."""
        value = obj.get(key)
        if value is None:
            if default is None:
                raise self.fail(_join(where, key), "is required")
            return default
        return self.whole_number(value, _join(where, key), minimum)

    def whole_number(self, value: object, where: str, minimum: int = 0) -> int:
        """A raw JSON integer ``value`` >= ``minimum`` (at JSON path ``where``)."""
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(where, f"must be an integer, got {value!r}")
        if value < minimum:
            raise self.fail(where, f"must be >= {minimum}, got {value}")
        return value

    def ref(self, value: object, where: str, collection: str) -> int:
        """A raw reference ``value`` (at JSON path ``where``) into top-level array ``collection``."""
        i = self.whole_number(value, where, 0)
        count = len(self.array(collection))
        if i >= count:
            raise self.fail(where, f"is {i} but there are {count} {collection}")
        return i

    def index(self, obj: dict, key: str, where: str, collection: str,
              required: bool = True) -> int | None:
        """A reference ``obj[key]`` into top-level array ``collection``, range-checked."""
        if key not in obj:
            if required:
                raise self.fail(_join(where, key), "is required")
            return None
        return self.ref(obj[key], _join(where, key), collection)

    def numbers(self, obj: dict, key: str, where: str, length: int, default: tuple[float, ...]) -> Array:
        """A fixed-length array of finite numbers ``obj[key]`` (``default`` when absent)."""
        value = obj.get(key, default)
        ok = isinstance(value, list | tuple) and len(value) == length and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        if not ok:
            raise self.fail(_join(where, key), f"must be an array of {length} numbers")
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise self.fail(_join(where, key), "holds NaN or infinity")
        return arr

    # -- bytes --------------------------------------------------------------------------------

    def buffer(self, i: int) -> bytes:
        """The bytes of ``buffers[i]``, exactly ``byteLength`` long."""
        if i in self._buffers:
            return self._buffers[i]
        where = f"buffers[{i}]"
        spec = self.array("buffers")[i]
        length = self.integer(spec, "byteLength", where, minimum=1)
        if "uri" in spec:
            file_path, data = resolve_uri(self.file, spec["uri"], f"{where}.uri")
            if file_path is not None:
                data = read_external(self.file, file_path, length, f"{where}.byteLength")
        elif i == 0 and self.file.glb_bin is not None:
            data = self.file.glb_bin
        else:
            raise self.fail(f"{where}.uri", "is missing and there is no GLB BIN chunk for it")
        if len(data) < length:
            raise self.fail(f"{where}.byteLength", f"is {length} but only {len(data)} bytes are present")
        self._buffers[i] = data[:length]
        return self._buffers[i]

    def buffer_view(self, i: int) -> tuple[bytes, int, int, int | None]:
        """``(buffer bytes, byteOffset, byteLength, byteStride or None)`` of ``bufferViews[i]``, checked."""
        where = f"bufferViews[{i}]"
        view = self.array("bufferViews")[i]
        buf_index = self.index(view, "buffer", where, "buffers")
        offset = self.integer(view, "byteOffset", where, default=0)
        length = self.integer(view, "byteLength", where, minimum=1)
        stride = view.get("byteStride")
        if stride is not None:
            stride = self.integer(view, "byteStride", where, minimum=4)
            if stride > 252 or stride % 4:
                raise self.fail(f"{where}.byteStride", f"must be a multiple of 4 in [4, 252], got {stride}")
        data = self.buffer(buf_index)
        if offset + length > len(data):
            raise self.fail(f"{where}.byteLength", f"byteOffset {offset} + byteLength {length} exceeds "
                            f"buffers[{buf_index}].byteLength {len(data)}")
        return data, offset, length, stride

    def view_bytes(self, i: int) -> bytes:
        """The bytes of ``bufferViews[i]`` (e.g. an embedded image)."""
        data, offset, length, _ = self.buffer_view(i)
        return data[offset:offset + length]

    # -- accessors ----------------------------------------------------------------------------

    def accessor(self, i: int, *, types: tuple[str, ...] | None = None,
                 components: tuple[int, ...] | None = None, finite: bool = True) -> Array:
        """Elements of ``accessors[i]`` as a numpy array.

        Args:
            i: accessor index (already range-checked by the caller via :meth:`index`).
            types: accepted accessor types (``"VEC3"``, ...), None for any.
            components: accepted componentTypes, None for any.
            finite: refuse NaN / infinity in float data.

        Returns:
            ``(count, n)`` for SCALAR/VECn (n = 1..4), ``(count, k, k)`` matrices
            (row-major, already transposed from glTF's column-major). Normalised
            integers are converted to float in [-1, 1] / [0, 1]; other integers keep
            an integer dtype.
        """
        where = f"accessors[{i}]"
        acc = self.array("accessors")[i]
        ctype = self.integer(acc, "componentType", where)
        if ctype not in COMPONENT_TYPES:
            raise self.fail(f"{where}.componentType", f"{ctype} is not a glTF component type "
                            f"(expected one of {sorted(COMPONENT_TYPES)})")
        if components is not None and ctype not in components:
            raise self.fail(f"{where}.componentType",
                            f"{ctype} not allowed here (expected {list(components)})")
        kind = acc.get("type")
        if not isinstance(kind, str) or kind not in TYPE_SIZES:
            raise self.fail(f"{where}.type", f"{kind!r} is not a glTF accessor type")
        if types is not None and kind not in types:
            raise self.fail(f"{where}.type", f"is {kind} but {'/'.join(types)} is expected here")
        if kind.startswith("MAT") and ctype != 5126:
            raise self.fail(f"{where}.componentType", "integer matrices are not supported")
        count = self.integer(acc, "count", where, minimum=1)
        ncomp = TYPE_SIZES[kind]
        dtype = COMPONENT_TYPES[ctype]
        elem = ncomp * dtype.itemsize
        offset = self.integer(acc, "byteOffset", where, default=0)
        view_index = self.index(acc, "bufferView", where, "bufferViews", required=False)
        if view_index is None:
            if count * elem > MAX_ZERO_FILLED_BYTES:
                raise self.fail(f"{where}.count", f"{count} elements without a bufferView exceed the "
                                f"loader's limit of {MAX_ZERO_FILLED_BYTES} bytes")
            out = np.zeros((count, ncomp), dtype=dtype)
        else:
            data, view_offset, view_length, stride = self.buffer_view(view_index)
            stride = stride or elem
            if stride < elem:
                raise self.fail(f"bufferViews[{view_index}].byteStride",
                                f"{stride} is smaller than the {elem}-byte elements of {where}")
            if offset % dtype.itemsize:
                raise self.fail(f"{where}.byteOffset", f"{offset} is not a multiple of the component size")
            needed = offset + stride * (count - 1) + elem
            if needed > view_length:
                raise self.fail(f"{where}.count", f"{count} elements of {elem} bytes (stride {stride}, "
                                f"byteOffset {offset}) need {needed} bytes but bufferViews[{view_index}] "
                                f"has {view_length}")
            out = np.ndarray((count, ncomp), dtype=dtype, buffer=data, offset=view_offset + offset,
                             strides=(stride, dtype.itemsize)).copy()
        if "sparse" in acc:
            self._apply_sparse(out, acc["sparse"], f"{where}.sparse", dtype)
        if ctype == 5126:
            if finite and not np.all(np.isfinite(out)):
                raise self.fail(where, "float data holds NaN or infinity")
            out = out.astype(np.float64)
        elif acc.get("normalized", False):
            info = np.iinfo(dtype)
            out = np.maximum(out.astype(np.float64) / info.max, -1.0)
        if kind.startswith("MAT"):
            k = int(round(ncomp ** 0.5))
            out = np.swapaxes(out.reshape(count, k, k), 1, 2)
        return out

    def _apply_sparse(self, out: Array, sparse: object, where: str, dtype: np.dtype) -> None:
        """Overwrite elements of ``out`` ``(count, n)`` with a sparse substitution, in place."""
        if not isinstance(sparse, dict):
            raise self.fail(where, "must be an object")
        count = self.integer(sparse, "count", where, minimum=1)
        if count > out.shape[0]:
            raise self.fail(f"{where}.count", f"{count} exceeds the accessor's count {out.shape[0]}")
        parts = []
        for part, part_dtype in (("indices", None), ("values", dtype)):
            spec = sparse.get(part)
            if not isinstance(spec, dict):
                raise self.fail(f"{where}.{part}", "must be an object")
            pwhere = f"{where}.{part}"
            if part_dtype is None:
                ctype = self.integer(spec, "componentType", pwhere)
                if ctype not in (5121, 5123, 5125):
                    raise self.fail(f"{pwhere}.componentType", f"{ctype} is not an unsigned integer type")
                part_dtype = COMPONENT_TYPES[ctype]
            view_index = self.index(spec, "bufferView", pwhere, "bufferViews")
            data, view_offset, view_length, _ = self.buffer_view(view_index)
            offset = self.integer(spec, "byteOffset", pwhere, default=0)
            ncomp = 1 if part == "indices" else out.shape[1]
            needed = offset + count * ncomp * part_dtype.itemsize
            if needed > view_length:
                raise self.fail(f"{pwhere}.byteOffset", f"{count} sparse {part} need {needed} bytes but "
                                f"bufferViews[{view_index}] has {view_length}")
            parts.append(np.frombuffer(data, dtype=part_dtype, count=count * ncomp,
                                       offset=view_offset + offset).reshape(count, ncomp))
        indices, values = parts[0][:, 0].astype(np.int64), parts[1]
        if indices.max() >= out.shape[0]:
            raise self.fail(f"{where}.indices",
                            f"index {int(indices.max())} >= accessor count {out.shape[0]}")
        if np.any(np.diff(indices) <= 0):
            raise self.fail(f"{where}.indices", "must be strictly increasing")
        out[indices] = values


def _join(where: str, key: str) -> str:
    """JSON path of ``key`` inside ``where`` (``where`` empty at the top level)."""
    return f"{where}.{key}" if where else key
