"""The documentation figures are produced from the model (smoke test: files written, sane)."""

from __future__ import annotations

from helpers import PAPER_YAML

from rotor_rig.analysis.doc_figures import campbell_figure, spall_burst_figure
from rotor_rig.config import load_config


def test_figures_are_written(tmp_path):
    cfg = load_config(PAPER_YAML)
    for make, name in ((campbell_figure, "campbell.png"), (spall_burst_figure, "spall_burst.png")):
        path = make(cfg, tmp_path / name)
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
