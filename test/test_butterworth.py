"""The background's Butterworth filters (``rotor_rig/engine/butterworth.py``, docs/model.md §7.1):
the same design as SciPy's ``butter(..., output="sos")`` and the same filtering as its
``sosfilt``, chunk-exact, bad edges refused; and a rig that starts without importing
``scipy.signal`` (a second of every start)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from helpers import REPO
from scipy.signal import butter, sosfilt, sosfreqz

from rotor_rig.engine.butterworth import butterworth_sos, sos_filter, sos_response

CASES = [   # order, edges (Hz), rate (Hz), kind: the presets' bands and corners, narrow, wide, odd orders
    (4, (200.0, 30000.0), 128000.0, "bandpass"),
    (4, (500.0, 10000.0), 64000.0, "bandpass"),
    (3, (200.0, 30000.0), 128000.0, "bandpass"),
    (5, (1000.0, 1500.0), 64000.0, "bandpass"),
    (4, (0.5, 20.0), 128000.0, "bandpass"),
    (1, 2000.0, 128000.0, "lowpass"),
    (2, 5.0, 128000.0, "lowpass"),
    (3, 1000.0, 10000.0, "lowpass"),
    (6, 20000.0, 48000.0, "lowpass"),
]


@pytest.mark.parametrize("order, edges, rate, kind", CASES)
def test_the_design_is_scipys_and_filters_as_sosfilt(order, edges, rate, kind):
    """Frequency response over 0 … Nyquist (a geometric grid too: a narrow low edge) to 1e-10 of
    its peak (2.6e-11 for the 0.5–20 Hz band and 1.1e-12 for the 5 Hz corner at 128 kHz, poles
    within 1e-3 of the unit circle; ≤ 1e-13 for the others), and a white signal filtered to
    1e-10 of its largest sample against SciPy; with the sections in SciPy's order where it pairs
    them as this module does, every coefficient to 1e-14."""
    mine = butterworth_sos(order, edges, rate, kind)
    ref = butter(order, list(edges) if kind == "bandpass" else edges, btype=kind, fs=rate, output="sos")
    assert mine.shape == ref.shape
    f = np.unique(np.concatenate([np.linspace(0.0, rate / 2, 8001), np.geomspace(1e-3, rate / 2, 4001)]))
    _, h_ref = sosfreqz(ref, worN=f, fs=rate)
    h = sos_response(mine, f, rate)
    assert np.max(np.abs(h - h_ref)) < 1e-10 * np.max(np.abs(h_ref))
    x = np.random.default_rng(3).standard_normal((20000, 3))
    y, _ = sos_filter(mine, x, np.zeros((mine.shape[0], 2, 3)))
    y_ref = sosfilt(ref, x, axis=0)
    assert np.max(np.abs(y - y_ref)) < 1e-10 * np.max(np.abs(y_ref))
    if kind == "bandpass" or order % 2 == 0:
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-14 * np.max(np.abs(ref)))


def test_a_signal_filtered_in_chunks_is_the_signal_filtered_at_once():
    """The state carried from chunk to chunk: split anywhere, bit for bit the one block; the
    inputs are left as they were."""
    sos = butterworth_sos(4, (200.0, 30000.0), 128000.0, "bandpass")
    x = np.random.default_rng(5).standard_normal((5000, 4))
    zero = np.zeros((sos.shape[0], 2, 4))
    whole, _ = sos_filter(sos, x, zero)
    parts, state = [], zero
    for a, b in ((0, 1), (1, 777), (777, 778), (778, 5000)):
        y, state = sos_filter(sos, x[a:b], state)
        parts.append(y)
    np.testing.assert_array_equal(np.concatenate(parts), whole)
    assert not zero.any()


@pytest.mark.parametrize("order, edges, kind, words", [
    (0, 1000.0, "lowpass", "order 0"),
    (2, 64000.0, "lowpass", "Nyquist"),
    (2, 0.0, "lowpass", "Nyquist"),
    (2, (3000.0, 2000.0), "bandpass", "low below high"),
    (2, (100.0, 70000.0), "bandpass", "Nyquist"),
    (2, 1000.0, "bandpass", "a bandpass two"),
    (2, 1000.0, "highpass", "kind"),
])
def test_bad_designs_are_refused_naming_the_value(order, edges, kind, words):
    with pytest.raises(ValueError, match=words):
        butterworth_sos(order, edges, 128000.0, kind)


def test_a_rig_with_a_background_starts_without_scipy_signal():
    """The live preset (the sim node's default: a broadband background) built and stepped in a
    fresh process, the sim node's module imported too: ``scipy.signal`` never imported (before:
    its import, about a second of CPU, at every start of a rig with a background)."""
    code = ("import sys\nimport rotor_rig.nodes.sim\nfrom rotor_rig.config import load_config\n"
            "from rotor_rig.engine.engine import Engine\n"
            f"e = Engine(load_config({str(REPO / 'config' / 'live.yaml')!r}))\n"
            "assert e.config.background.broadband_rms > 0\ne.advance(20 * e.h)\n"
            "print(sorted(m for m in sys.modules if m.startswith('scipy.signal')))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.split("\n")[-2] == "[]", proc.stdout
