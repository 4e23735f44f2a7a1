"""Unit conversions used across the package (SI everywhere else)."""

import math

__all__ = ["RPM"]

RPM = 2.0 * math.pi / 60.0
"""One revolution per minute in rad/s: ``speed_rad_s = rpm * RPM``, ``rpm = speed_rad_s / RPM``."""
