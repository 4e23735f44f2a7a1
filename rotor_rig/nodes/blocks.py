"""Sample blocks as ``sensor_msgs/PointCloud2`` "typed tables", and back.

A block of n samples of k channels is one PointCloud2 with ``height = 1``, ``width = n``
and one point per sample:

=========  =======  =====================================================================
field      type     meaning
=========  =======  =====================================================================
``t``      FLOAT64  simulated time of the sample (s); ``header.stamp`` = t of sample 0
``index``  UINT32   running sample number since the last reset (a gap ⇒ a dropped block)
channel    FLOAT32  one field per channel, named ``<channel>[<unit>]``, e.g.
                    ``bearing1_0deg_radial[m/s^2]``
=========  =======  =====================================================================

The sample rate is 1/(t[1] − t[0]) and ``index`` · (1/rate) = t exactly; ``header.frame_id``
names the stream (``rotor_rig/accelerometer``). Why PointCloud2: it is a standard message
every ROS tool records and plots, it carries named, typed columns with their layout, and its
``data`` is one contiguous buffer, so a subscriber reads a block with one ``np.frombuffer``
(:func:`block_array`); a custom message would need an interface package that colcon cannot
find inside this ament_python package.
"""

from __future__ import annotations

import array
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from sensor_msgs.msg import PointCloud2, PointField

__all__ = ["block_array", "block_channels", "block_message", "block_rate", "stamp", "to_seconds"]

_NUMPY = {PointField.FLOAT32: "<f4", PointField.FLOAT64: "<f8", PointField.UINT32: "<u4", PointField.INT32: "<i4",
          PointField.UINT16: "<u2", PointField.INT16: "<i2", PointField.UINT8: "u1", PointField.INT8: "i1"}


def stamp(t: float):
    """builtin_interfaces/Time of ``t`` seconds (t ≥ 0)."""
    from builtin_interfaces.msg import Time

    sec = math.floor(t)
    nsec = round((t - sec) * 1e9)
    if nsec >= 1_000_000_000:
        sec, nsec = sec + 1, nsec - 1_000_000_000
    return Time(sec=int(sec), nanosec=int(nsec))


def to_seconds(time_msg) -> float:
    return time_msg.sec + 1e-9 * time_msg.nanosec


def block_message(frame: str, t0: float, rate: float, first_index: int, names: Sequence[str],
                  units: Sequence[str], data: NDArray[np.float64]) -> PointCloud2:
    """One block (``data``: samples × channels) as a PointCloud2 typed table (module docstring)."""
    n, k = data.shape
    fields = [PointField(name="t", offset=0, datatype=PointField.FLOAT64, count=1),
              PointField(name="index", offset=8, datatype=PointField.UINT32, count=1)]
    for j, (name, unit) in enumerate(zip(names, units, strict=True)):
        fields.append(PointField(name=f"{name}[{unit}]", offset=12 + 4 * j, datatype=PointField.FLOAT32, count=1))
    step = 12 + 4 * k
    table = np.empty(n, dtype=np.dtype({"names": [f.name for f in fields],
                                        "formats": [_NUMPY[f.datatype] for f in fields],
                                        "offsets": [f.offset for f in fields], "itemsize": step}))
    idx = first_index + np.arange(n)
    table["t"] = idx / rate
    table["index"] = idx.astype(np.uint32)
    for j, f in enumerate(fields[2:]):
        table[f.name] = data[:, j]
    msg = PointCloud2()
    msg.header.stamp = stamp(t0)
    msg.header.frame_id = frame
    msg.height = 1
    msg.width = n
    msg.fields = fields
    msg.is_bigendian = False
    msg.point_step = step
    msg.row_step = step * n
    msg.is_dense = True
    msg.data = array.array("B", table.tobytes())   # array.array: ~100× faster than a list or ndarray
    return msg


def block_array(msg: PointCloud2) -> np.ndarray:
    """The block as a numpy structured array (fields ``t``, ``index``, ``<channel>[<unit>]``)."""
    dtype = np.dtype({"names": [f.name for f in msg.fields], "formats": [_NUMPY[f.datatype] for f in msg.fields],
                      "offsets": [f.offset for f in msg.fields], "itemsize": msg.point_step})
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width * msg.height)


def block_channels(msg: PointCloud2) -> list[tuple[str, str]]:
    """(channel, unit) of every data column."""
    out = []
    for f in msg.fields:
        if f.name in ("t", "index"):
            continue
        name, _, unit = f.name.partition("[")
        out.append((name, unit.rstrip("]")))
    return out


def block_rate(msg: PointCloud2) -> float:
    """Sample rate (Hz) of a block with at least two samples."""
    a = block_array(msg)
    return float((a["index"][-1] - a["index"][0]) / (a["t"][-1] - a["t"][0]))
