"""The lubricant film across an open contact gap (docs/model.md §3.13): its law, its sphere
limit, its config rule and the power balance with it; the spherical cage pocket's film and what it
does to a healthy bearing under a light load (§3.17)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers import power_balance_error, radau

from rotor_rig.config import ConfigError, default_config_path, load_config, with_changes
from rotor_rig.model.assembly import Drive, RotorBearingSystem
from rotor_rig.model.bearing import Bearing
from rotor_rig.model.contact import damping_coefficient
from rotor_rig.model.lubricant_film import ball_pocket_film, ball_race_film, ball_wall_film, pocket_film
from rotor_rig.units import RPM

# the stiff reference's compiled Jacobians, compiled once per run before the first test (conftest)
pytestmark = pytest.mark.usefixtures("reference_jacobians")

C = 36.0        # N s/m, the contact's damping
FILM = 1.5e-4   # N s, 6πηR_xR_y of the paper's inner race in VG 32 at 40 °C


def test_the_film_damps_a_closing_gap_as_one_over_the_gap_and_never_an_opening_one():
    for gap in (1e-6, 5e-6, 20e-6):
        assert damping_coefficient(-gap, 1e-3, C, True, FILM) == pytest.approx(min(C, FILM / gap))
        assert damping_coefficient(-gap, -1e-3, C, True, FILM) == 0.0      # parting: the film cavitates
        assert damping_coefficient(-gap, 1e-3, C, True, 0.0) == 0.0        # dry
        assert damping_coefficient(-gap, -1e-3, C, False, FILM) == C       # the paper's: across any gap
    # capped by the contact's own damping near contact, and that in contact
    assert damping_coefficient(-1e-9, 1e-3, C, True, FILM) == C
    assert damping_coefficient(1e-6, -1e-3, C, True, FILM) == C


def test_the_ball_race_film_is_the_sphere_plane_squeeze_film_in_the_flat_limit():
    """6πηR² ḣ/h for a sphere at a plane (Reynolds, rigid, isoviscous): a race and groove of
    radii far beyond the ball's are the plane."""
    eta, r = 0.0275, 3e-3
    assert ball_wall_film(eta, r) == pytest.approx(6 * math.pi * eta * r * r)
    for concave in (False, True):
        assert ball_race_film(eta, r, 1e6, 1e6, concave) == pytest.approx(ball_wall_film(eta, r), rel=1e-8)
    # a conforming groove (R_y ≫ r_b) and the outer race's concavity raise it
    assert ball_race_film(eta, r, 10e-3, 3.05e-3, False) > 10 * ball_wall_film(eta, r)


def test_an_oil_needs_the_in_contact_damping():
    with pytest.raises(ConfigError, match=r"contact\.oil_viscosity"):
        with_changes(load_config(default_config_path()), **{"contact.oil_viscosity": 0.03})


@pytest.mark.parametrize("pocket", ["flat", "spherical"])
def test_the_power_balance_holds_with_the_film_in_a_clearance(pocket):
    """A radially loaded rotor on two bearings with a clearance and an oil film at 1800 rpm for
    10 ms against Radau: E − E0 = W_in − W_diss (the film's min(c, film/h) δ̇² among W_diss), with
    the flat pocket's film and the spherical pocket's (docs/model.md §3.17)."""
    cfg = with_changes(load_config(default_config_path()), **{
        "contact.preload": 0.0, "contact.damping_model": "in_contact", "bearing.clearance": 10e-6,
        "contact.oil_viscosity": 0.0275, "load.radial_force": 200.0, "load.direction_deg": -90.0,
        "outer_ring.model": "rigid", "bearing.cage.pocket_shape": pocket})
    system = RotorBearingSystem(cfg, drive=Drive.constant_speed(1800 * RPM))
    y0 = system.rolling(system.static_start(), 1800 * RPM)
    res = radau(system, y0, 0.01, t_eval=np.linspace(0.0, 0.01, 11))
    assert power_balance_error(system, y0, res) < 1e-6


def test_the_spherical_pocket_film_is_the_conforming_sphere_pair_and_the_flat_wall_its_limit():
    """A ball in a concave sphere of radius R_p = r_b + c_p/2: 6πηR_e², R_e = r_b R_p/(R_p − r_b) —
    the outer race's law with both radii R_p, the flat wall's (6πηr_b²) as R_p → ∞."""
    eta, r, cp = 0.087, 2.9765e-3, 0.2e-3
    rp = r + cp / 2
    assert ball_pocket_film(eta, r, cp) == pytest.approx(6 * math.pi * eta * (r * rp / (rp - r)) ** 2, rel=1e-12)
    assert ball_pocket_film(eta, r, cp) == pytest.approx(ball_race_film(eta, r, rp, rp, True), rel=1e-12)
    assert ball_pocket_film(eta, r, 1e4) == pytest.approx(ball_wall_film(eta, r), rel=1e-5)
    # the 6202's 0.2 mm pocket: (R_p/(c_p/2))² ≈ 950× the flat wall's, 0.0138 N s in VG 100,
    # above the contact's c = 36 N s/m across the whole gap (h ≤ c_p): min(c, film/h) = c there
    assert ball_pocket_film(eta, r, cp) / ball_wall_film(eta, r) == pytest.approx((rp / (cp / 2)) ** 2, rel=1e-12)
    assert ball_pocket_film(eta, r, cp) == pytest.approx(0.01375, rel=1e-3)
    assert ball_pocket_film(eta, r, cp) / cp > C
    assert pocket_film(eta, r, cp, "flat") == ball_wall_film(eta, r)
    assert pocket_film(eta, r, cp, "spherical") == ball_pocket_film(eta, r, cp)


def test_the_data_set_presets_have_the_spherical_pocket_and_the_paper_presets_the_flat_one():
    for name, shape in (("dataset", "spherical"), ("cwru_like", "spherical"), ("paper", "flat"), ("live", "flat"),
                        ("fast", "flat")):
        cfg = load_config(default_config_path(name))
        assert cfg.bearing.cage.pocket_shape == shape
        b, c = cfg.bearing, cfg.contact
        assert Bearing(cfg, 0).params.film_c == pocket_film(c.oil_viscosity, b.ball_radius,
                                                            b.cage.pocket_clearance, shape)


def test_a_healthy_bearing_under_a_light_load_is_gaussian_in_its_resonance_band():
    """The dataset preset at 1200 rpm under 50 N, healthy (docs/model.md §3.17, docs/datasets.md §5):
    with the flat pocket's film the cage swings across its pocket clearance and strikes a loaded
    ball at ≈ 0.1 m/s once every three ball passes (resonance-band kurtosis 80 over 0.5 s); in the
    spherical pocket's film it arrives at < 1 mm/s and the band is the machine's background."""
    from scipy.signal import butter, sosfiltfilt

    from rotor_rig.jobs.dataset_run import simulate_run
    from rotor_rig.jobs.sweep_plan import plan_sweep

    def band_kurtosis(shape: str) -> float:
        doc = {"base": str(default_config_path("dataset")), "settle": 0.3, "duration": 0.2,
               "set": {"damage.bearing": 1, "bearing.cage.pocket_shape": shape},
               "grid": {"fault": ["healthy"], "speed_rpm": [1200.0], "radial_load": [50.0]}}
        (spec,) = plan_sweep(doc, Path(__file__).resolve().parents[1]).runs
        acc = simulate_run(spec)["accelerometer"]
        x = np.asarray(acc["data"])[:, list(acc["names"]).index("bearing1_90deg_radial")]
        x = sosfiltfilt(butter(4, [8000.0, 24000.0], btype="bandpass", fs=float(np.ravel(acc["rate"])[0]),
                               output="sos"), x)
        x = x - x.mean()
        return float(np.mean(x ** 4) / np.mean(x * x) ** 2)

    assert band_kurtosis("spherical") < 3.5
    assert band_kurtosis("flat") > 10.0   # the flat wall's film (the law before §3.17): the rattle
