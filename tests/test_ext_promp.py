"""ProMP kernels of the extension held against the NumPy reference in reference_kernels.py."""
import numpy as np
import pytest

from jaco_teach import kinova_kdl_ext as ext
import reference_kernels as ref


@pytest.mark.parametrize("k,sigma", [(1, 0.2), (5, 0.1), (20, 0.04), (30, 0.03)])
def test_basis_matches_reference(k, sigma):
    z = np.linspace(0, 1, 257)
    for got, want in zip(ext.basis(z, k, sigma), ref.basis(z, k, sigma)):
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10)


def test_basis_is_a_partition_of_unity_and_derivatives_are_consistent():
    z = np.linspace(0, 1, 2001)
    phi, dphi, ddphi = ext.basis(z, 12, 0.06)
    np.testing.assert_allclose(phi.sum(1), 1.0, atol=1e-12)
    np.testing.assert_allclose(dphi.sum(1), 0.0, atol=1e-10)
    h = z[1] - z[0]
    np.testing.assert_allclose(np.gradient(phi, h, axis=0)[5:-5], dphi[5:-5], atol=2e-3 * np.abs(dphi).max())
    np.testing.assert_allclose(np.gradient(dphi, h, axis=0)[5:-5], ddphi[5:-5], atol=2e-3 * np.abs(ddphi).max())


@pytest.mark.parametrize("k,n", [(20, 100), (20, 1000), (30, 1000), (7, 2)])
def test_mean_trajectory_matches_reference(k, n):
    rng = np.random.default_rng(k * n)
    w = rng.normal(size=6 * k)
    t, pos, vel = ext.promp_mean(w, 6, n, 2.5, 0.5 / k)
    t_r, pos_r, vel_r = ref.promp_mean(w, 6, n, 2.5, 0.5 / k)
    np.testing.assert_allclose(t, t_r, atol=1e-14)
    np.testing.assert_allclose(pos, pos_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vel, vel_r, rtol=1e-10, atol=1e-10)


def test_velocity_scales_with_duration():
    w = np.random.default_rng(0).normal(size=60)
    _, p1, v1 = ext.promp_mean(w, 6, 200, 1.0, 0.05)
    _, p2, v2 = ext.promp_mean(w, 6, 200, 4.0, 0.05)
    np.testing.assert_allclose(p1, p2)
    np.testing.assert_allclose(v1, 4.0 * v2, rtol=1e-12)


def test_sampling_matches_reference_and_uses_only_the_lower_triangle():
    rng = np.random.default_rng(3)
    dk = 6 * 8
    mean = rng.normal(size=dk)
    a = rng.normal(size=(dk, dk))
    L = np.linalg.cholesky(a @ a.T + dk * np.eye(dk))
    junk_above = L + np.triu(rng.normal(size=(dk, dk)), 1)
    eps = rng.normal(size=(2, dk))
    w, pos, vel = ext.promp_sample(mean, junk_above, eps, 6, 150, 3.0, 0.07)
    w_r, pos_r, vel_r = ref.promp_sample(mean, L, eps, 6, 150, 3.0, 0.07)
    np.testing.assert_allclose(w, w_r, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(pos, pos_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vel, vel_r, rtol=1e-10, atol=1e-10)


def test_sample_statistics_follow_the_covariance():
    rng = np.random.default_rng(4)
    dk = 6 * 3
    L = np.tril(rng.normal(size=(dk, dk))) * 0.1 + np.eye(dk) * 0.2
    w, _, _ = ext.promp_sample(np.zeros(dk), L, rng.normal(size=(20000, dk)), 6, 2, 1.0, 0.2)
    np.testing.assert_allclose(np.cov(w.T), L @ L.T, atol=0.02)


def test_fit_matches_reference_and_recovers_weights():
    rng = np.random.default_rng(5)
    k = 10
    w_true = rng.normal(size=6 * k)
    t, pos, _ = ext.promp_mean(w_true, 6, 400, 3.0, 0.08)
    t = t + 7.0  # recordings start at an arbitrary clock time
    w_fit = ext.promp_fit(t, pos, k, 0.08, 1e-10)
    np.testing.assert_allclose(w_fit, ref.promp_fit(t, pos, k, 0.08, 1e-10), rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(w_fit, w_true, atol=1e-5)
    w_ridge = ext.promp_fit(t, pos, k, 0.08, 1e-2)
    np.testing.assert_allclose(w_ridge, ref.promp_fit(t, pos, k, 0.08, 1e-2), rtol=1e-9, atol=1e-10)


@pytest.fixture(params=[2, 1, 0], ids=["avx512", "avx2", "portable"])
def simd_mode(request):
    # Paths the CPU lacks fall back to the next one down; each available one is held to the reference.
    ext._set_simd_level(request.param)
    yield ext.simd_level()
    ext._set_simd_level(2)


@pytest.mark.parametrize("d", [1, 3, 6, 7, 17])
def test_both_evaluation_paths_match_reference(simd_mode, d):
    rng = np.random.default_rng(d)
    k = 15
    w = rng.normal(size=d * k)
    _, pos, vel = ext.promp_mean(w, d, 300, 1.7, 0.03)
    _, pos_r, vel_r = ref.promp_mean(w, d, 300, 1.7, 0.03)
    np.testing.assert_allclose(pos, pos_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vel, vel_r, rtol=1e-10, atol=1e-10)
    L = np.eye(d * k) * 0.1
    eps = rng.normal(size=(3, d * k))
    _, ps, vs = ext.promp_sample(w, L, eps, d, 300, 1.7, 0.03)
    _, ps_r, vs_r = ref.promp_sample(w, L, eps, d, 300, 1.7, 0.03)
    np.testing.assert_allclose(ps, ps_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vs, vs_r, rtol=1e-10, atol=1e-10)


def test_positions_only_evaluation_matches_the_full_one(simd_mode):
    rng = np.random.default_rng(9)
    w = rng.normal(size=6 * 20)
    t, pos, vel = ext.promp_mean(w, 6, 500, 2.0, 0.025)
    t2, pos2, none = ext.promp_mean(w, 6, 500, 2.0, 0.025, with_velocity=False)
    assert none is None
    np.testing.assert_array_equal(t, t2)
    np.testing.assert_allclose(pos2, pos, rtol=0, atol=1e-15)
    L = np.eye(120) * 0.1
    eps = rng.normal(size=(2, 120))
    ws, ps, _ = ext.promp_sample(w, L, eps, 6, 500, 2.0, 0.025)
    ws2, ps2, none = ext.promp_sample(w, L, eps, 6, 500, 2.0, 0.025, with_velocity=False)
    assert none is None
    np.testing.assert_array_equal(ws, ws2)
    np.testing.assert_allclose(ps2, ps, rtol=0, atol=1e-15)


@pytest.mark.parametrize("d,k,n", [(6, 10, 151), (6, 10, 2), (6, 10, 3), (6, 10, 5), (1, 4, 7), (2, 5, 9),
                                   (3, 8, 13), (4, 6, 11), (5, 10, 151), (7, 10, 151), (6, 70, 40), (6, 20, 1000)])
def test_kernel_of_fixed_size_matches_reference(simd_mode, d, k, n):
    # The learner's size, short trajectories (partial blocks), odd and even joint counts, more than six
    # joints, a basis too wide for the paired kernel and a banded one: every path against numpy.
    rng = np.random.default_rng(d * 1000 + k * 10 + n)
    kernel = ext.Promp(d, k, n, 2.3, 0.6 / k)
    w = rng.normal(size=d * k)
    t_r, pos_r, vel_r = ref.promp_mean(w, d, n, 2.3, 0.6 / k)
    pos, vel = kernel.mean(w)
    np.testing.assert_allclose(kernel.t, t_r, rtol=0, atol=1e-15)
    np.testing.assert_allclose(pos, pos_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vel, vel_r, rtol=1e-10, atol=1e-10)
    pos2, none = kernel.mean(w, with_velocity=False)
    assert none is None
    np.testing.assert_array_equal(pos2, pos)


@pytest.mark.parametrize("d,k,s", [(6, 10, 1), (6, 10, 2), (6, 10, 3), (5, 3, 5), (1, 1, 2), (7, 9, 4)])
def test_kernel_samples_match_reference_and_read_only_the_lower_triangle(simd_mode, d, k, s):
    # Sample counts odd and even (draws go in pairs) and weight counts that are not a multiple of four.
    rng = np.random.default_rng(d * 100 + k * 10 + s)
    dk = d * k
    a = rng.normal(size=(dk, dk))
    L = np.linalg.cholesky(a @ a.T + dk * np.eye(dk))
    junk = L + np.triu(rng.normal(size=(dk, dk)) * 1e3, 1)
    mean = rng.normal(size=dk)
    eps = rng.normal(size=(s, dk))
    kernel = ext.Promp(d, k, 60, 1.5, 0.1)
    w, pos, vel = kernel.sample(mean, junk, eps)
    w_r, pos_r, vel_r = ref.promp_sample(mean, L, eps, d, 60, 1.5, 0.1)
    np.testing.assert_allclose(w, w_r, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(pos, pos_r, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(vel, vel_r, rtol=1e-10, atol=1e-10)
    w2, pos2, none = kernel.sample(mean, junk, eps, with_velocity=False)
    assert none is None
    np.testing.assert_array_equal(w2, w)
    np.testing.assert_array_equal(pos2, pos)


def test_kernel_and_functions_agree():
    w = np.random.default_rng(31).normal(size=60)
    kernel = ext.Promp(6, 10, 151, 3.0, 0.06)
    t, pos, vel = ext.promp_mean(w, 6, 151, 3.0, 0.06)
    np.testing.assert_array_equal(kernel.t, t)
    p2, v2 = kernel.mean(w)
    np.testing.assert_array_equal(p2, pos)
    np.testing.assert_array_equal(v2, vel)
    assert (kernel.n_dof, kernel.n_basis, kernel.n_steps, kernel.n_weights) == (6, 10, 151, 60)
    assert kernel.duration == 3.0 and kernel.sigma == 0.06
