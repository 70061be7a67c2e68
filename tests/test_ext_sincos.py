"""The kernels' vector sincos (vec_math.hpp) against long double sin and cos (80-bit on x86-64), in
units in the last place of the double result."""
import numpy as np
import pytest

from jaco_teach import kinova_kdl_ext as ext


@pytest.fixture(params=[1, 0], ids=["avx2", "portable"])
def simd_mode(request):
    ext._set_simd_level(request.param)
    yield ext.simd_level()
    ext._set_simd_level(2)


def _ulps(got, x, fn):
    # Error against fn(x) in long double, in units of the last place of that value rounded to double.
    want = fn(np.asarray(x, np.longdouble))
    ulp = np.spacing(np.abs(want).astype(float)).astype(np.longdouble)
    return (np.abs(got.astype(np.longdouble) - want) / ulp).astype(float)


def _angles():
    rng = np.random.default_rng(31)
    near = np.arange(-400, 401) * (np.pi / 4)  # around the reduction's quadrant boundaries and octants
    return np.concatenate([rng.uniform(-np.pi, np.pi, 200000), rng.uniform(-50, 50, 100000),
                           rng.uniform(-1e6, 1e6, 50000) * 0.999999, near, np.nextafter(near, 0), [0.0, -0.0, 1e-300]])


def test_sincos_within_two_ulps(simd_mode):
    x = _angles()
    s, c = ext._sincos(x)
    assert s.shape == c.shape == x.shape
    # The claim in vec_math.hpp: within 2 units in the last place for |x| < 1e6 (1.54 seen).
    assert _ulps(s, x, np.sin).max() <= 2.0
    assert _ulps(c, x, np.cos).max() <= 2.0


def test_sincos_of_every_length_and_beyond_the_vector_range(simd_mode):
    # Lengths not a multiple of four take the masked tail; beyond 1e6 rad the C library's path.
    for n in range(1, 10):
        x = np.linspace(-3.0, 3.0, n)
        s, c = ext._sincos(x)
        assert _ulps(s, x, np.sin).max() <= 2.0 and _ulps(c, x, np.cos).max() <= 2.0
    x = np.array([1.5, 3e6, -7e8, 2.0])
    s, c = ext._sincos(x)
    np.testing.assert_allclose(s, np.sin(x), rtol=0, atol=1e-15)
    np.testing.assert_allclose(c, np.cos(x), rtol=0, atol=1e-15)


def test_sincos_rejects_non_finite_input():
    with pytest.raises(ValueError, match="x"):
        ext._sincos(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="x"):
        ext._sincos(np.zeros((2, 2)))
