"""Conformance of every registered thrust model to the one contract (esail.thrust.models)."""

import math

import numpy as np
import pytest

from esail.constants import AU, DEG, MM_S2
from esail.errors import InputError
from esail.thrust import REGISTRY, get_model, model_names

A_C = 0.7 * MM_S2
NAMES = model_names()


@pytest.fixture(params=NAMES)
def model(request):
    return get_model(request.param, a_c=A_C)


def _normal(alpha_n, phi=0.3):
    """A sail normal at pitch alpha_n from r_hat = x, rotated by phi about x."""
    return np.stack([np.cos(alpha_n), np.sin(alpha_n) * np.cos(phi), np.sin(alpha_n) * np.sin(phi)], axis=-1)


def test_registry_has_every_model_of_the_papers():
    assert {"radial", "classical", "refined", "circle", "geometric", "shape"} <= set(NAMES)


def test_sun_facing_gives_radial_a_c_at_1au(model):
    a = model.acceleration([AU, 0.0, 0.0], [1.0, 0.0, 0.0])
    np.testing.assert_allclose(a, [A_C, 0.0, 0.0], rtol=1e-14, atol=1e-20)


def test_magnitude_scales_with_the_model_exponent(model):
    r = np.array([0.3, 0.7, 1.0, 1.6, 5.2])[:, None] * np.array([[AU, 0.0, 0.0]])
    n = _normal(np.full(5, 30 * DEG))
    mag = np.linalg.norm(model.acceleration(r, n), axis=-1)
    expected = mag[2] * (1.0 / np.array([0.3, 0.7, 1.0, 1.6, 5.2])) ** model.exponent
    np.testing.assert_allclose(mag, expected, rtol=1e-13)


def test_thrust_lies_between_r_hat_and_n_hat(model):
    alpha_n = np.linspace(0.0, 90 * DEG, 91)
    n = _normal(alpha_n)
    r_hat = np.array([1.0, 0.0, 0.0])
    a = model.acceleration(np.broadcast_to(r_hat * AU, n.shape), n)
    a_hat = a / np.linalg.norm(a, axis=-1, keepdims=True)
    # in the plane of r_hat and n_hat
    normal_to_plane = np.cross(np.broadcast_to(r_hat, n.shape), n)
    assert np.max(np.abs(np.sum(a_hat * normal_to_plane, axis=-1))) < 1e-14
    # between them: angle to r_hat plus angle to n_hat equals the pitch angle
    to_r = np.arccos(np.clip(a_hat @ r_hat, -1, 1))
    to_n = np.arccos(np.clip(np.sum(a_hat * n, axis=-1), -1, 1))
    np.testing.assert_allclose(to_r + to_n, alpha_n, atol=1e-7)


def test_vector_form_agrees_with_cone_angle_and_gamma(model):
    alpha_n = np.linspace(0.0, 90 * DEG, 37)
    n = _normal(alpha_n, phi=-1.1)
    a = model.acceleration(np.broadcast_to([2 * AU, 0.0, 0.0], n.shape), n, tau=1.0)
    scale = model.magnitude_scale(2 * AU)
    np.testing.assert_allclose(np.linalg.norm(a, axis=-1) / scale, model.gamma(alpha_n), rtol=1e-13)
    cone = np.arctan2(np.hypot(a[:, 1], a[:, 2]), a[:, 0])
    np.testing.assert_allclose(cone, model.cone_angle(alpha_n), atol=1e-13)


def test_planar_forms_are_odd_and_even(model):
    x = np.linspace(0.0, 90 * DEG, 91)
    np.testing.assert_allclose(model.cone_angle(-x), -np.asarray(model.cone_angle(x)), atol=0)
    np.testing.assert_allclose(model.gamma(-x), model.gamma(x), atol=0)
    a_r_p, a_t_p = model.planar_acceleration(AU, x)
    a_r_m, a_t_m = model.planar_acceleration(AU, -x)
    np.testing.assert_allclose(a_r_m, a_r_p, atol=0)
    np.testing.assert_allclose(a_t_m, -a_t_p, atol=0)


def test_planar_form_matches_vector_form_in_the_plane(model):
    x = np.linspace(-90 * DEG, 90 * DEG, 61)
    a_r, a_t = model.planar_acceleration(1.3 * AU, x)
    n = np.stack([np.cos(x), np.sin(x), np.zeros_like(x)], axis=-1)  # QM2016 Eq. 8, theta-hat = y
    a = model.acceleration(np.broadcast_to([1.3 * AU, 0.0, 0.0], n.shape), n)
    np.testing.assert_allclose(a[:, 0], a_r, rtol=1e-13, atol=1e-20)
    np.testing.assert_allclose(a[:, 1], a_t, rtol=1e-12, atol=1e-19)


def test_arrays_and_scalars_give_the_same_numbers(model):
    x = np.array([0.0, 0.2, 0.7, 1.2, 1.5])
    cone = model.cone_angle(x)
    gam = model.gamma(x)
    for i, xi in enumerate(x):
        assert isinstance(model.cone_angle(float(xi)), float)
        assert model.cone_angle(float(xi)) == cone[i]
        assert model.gamma(float(xi)) == gam[i]
    n = _normal(x)
    r = np.broadcast_to([AU, 0.0, 0.0], n.shape)
    batch = model.acceleration(r, n)
    for i in range(len(x)):
        np.testing.assert_array_equal(model.acceleration(r[i], n[i]), batch[i])


def test_switch_tau_scales_the_thrust(model):
    n = _normal(np.asarray(0.4))
    on = model.acceleration([AU, 0, 0], n, tau=1.0)
    np.testing.assert_array_equal(model.acceleration([AU, 0, 0], n, tau=0.0), 0.0 * on)
    np.testing.assert_allclose(model.acceleration([AU, 0, 0], n, tau=0.5), 0.5 * on)


def test_normal_towards_the_sun_is_the_same_sail(model):
    n = _normal(np.asarray(0.6))
    np.testing.assert_allclose(model.acceleration([AU, 0, 0], -n), model.acceleration([AU, 0, 0], n))


def test_pitch_angles_invert_the_cone_angle(model):
    amax = model.cone_angle_max
    assert 0.0 <= model.pitch_range[0] < model.pitch_range[1] <= math.pi / 2
    alphas = np.linspace(0.0, amax, 9)
    lo, hi = model.pitch_angles(alphas)
    assert np.all(lo <= hi)
    assert np.all(lo <= model.pitch_at_cone_max + 1e-12)
    np.testing.assert_allclose(model.cone_angle(lo), alphas, atol=1e-12)
    np.testing.assert_allclose(model.cone_angle(hi), alphas, atol=1e-12)


def test_cone_angle_above_the_maximum_is_refused(model):
    with pytest.raises(InputError, match="alpha"):
        model.pitch_angles(model.cone_angle_max + 1e-3)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), 2.0, -1.7])
def test_pitch_outside_the_range_is_refused(model, bad):
    with pytest.raises(InputError, match="alpha_n"):
        model.cone_angle(bad)


@pytest.mark.parametrize("a_c", [0.0, -1e-3, float("nan"), 2.0])
def test_bad_characteristic_acceleration_is_refused(a_c):
    for name in NAMES:
        with pytest.raises(InputError, match="a_c"):
            get_model(name, a_c=a_c)


def test_bad_vectors_are_refused(model):
    with pytest.raises(InputError, match="r = 0"):
        model.acceleration([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    with pytest.raises(InputError, match="n_hat"):
        model.acceleration([AU, 0.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="length 3"):
        model.acceleration([AU, 0.0], [1.0, 0.0])
    with pytest.raises(InputError, match="tau"):
        model.acceleration([AU, 0.0, 0.0], [1.0, 0.0, 0.0], tau=1.5)
    with pytest.raises(InputError, match="finite"):
        model.acceleration([np.nan, 0.0, 0.0], [1.0, 0.0, 0.0])


def test_unknown_model_lists_the_valid_names():
    with pytest.raises(InputError, match="valid names are radial"):
        get_model("yamaguchy", a_c=1e-3)


def test_every_model_documents_itself():
    for cls in REGISTRY.values():
        assert cls.__doc__ and cls.label and cls.source


def test_options_are_the_constructor_arguments_with_one_range():
    """``OPTIONS`` names every constructor option, and the model accepts exactly the declared range
    (the scenario field and the command's option use the same quantity)."""
    import inspect

    from esail.thrust.scenario import ThrustModelSpec

    for name, cls in REGISTRY.items():
        args = [p for p in inspect.signature(cls.__init__).parameters if p not in ("self", "a_c")]
        assert sorted(q.si_name for q in cls.OPTIONS) == sorted(args), name
        for q in cls.OPTIONS:
            assert q.key in ThrustModelSpec.model_fields, (name, q.key)
            for value, ok in ((q.lo, not q.lo_open), (q.hi, not q.hi_open)):
                inside = q.lo + 0.5 * (q.hi - q.lo)
                get_model(name, a_c=1e-3, **{q.si_name: q.to_si(inside)})
                if ok:
                    get_model(name, a_c=1e-3, **{q.si_name: q.to_si(value)})
                else:
                    with pytest.raises(InputError, match=q.si_name):
                        get_model(name, a_c=1e-3, **{q.si_name: q.to_si(value)})
            for beyond in (q.lo - 1e-6 * (q.hi - q.lo), q.hi + 1e-6 * (q.hi - q.lo)):
                with pytest.raises(InputError, match=q.si_name):
                    get_model(name, a_c=1e-3, **{q.si_name: q.to_si(beyond)})
