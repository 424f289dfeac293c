#!/usr/bin/python3
"""The spectrum analysis of scripts/validate_bending_rigidity.py on synthetic surfaces with known
modes (runs in seconds; registered in tests/CMakeLists.txt)."""
import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import validate_bending_rigidity as vbr  # noqa: E402


def fibonacci_directions(n):
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = math.pi * (1 + math.sqrt(5)) * k
    s = np.sqrt(1 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1)


def surface(dirs, radius, coeffs, lmax):
    """Points r = R (1 + sum a_lm Y_lm) along the unit vectors dirs."""
    theta = np.arccos(dirs[:, 2])
    phi = np.arctan2(dirs[:, 1], dirs[:, 0])
    u = vbr.real_sph_harm(lmax, theta, phi) @ coeffs
    return radius * (1 + u)[:, None] * dirs


def test_harmonics_orthonormal():
    # quadrature on 20000 Fibonacci points (weight 4 pi / n): Gram matrix = identity to ~1e-3
    d = fibonacci_directions(20000)
    y = vbr.real_sph_harm(8, np.arccos(d[:, 2]), np.arctan2(d[:, 1], d[:, 0]))
    gram = y.T @ y * 4 * math.pi / len(d)
    err = np.abs(gram - np.eye(gram.shape[0])).max()
    assert err < 2e-3, err


def test_imposed_modes_recovered():
    # one l = 2..7 mode each with known amplitude on a 500-point sphere: each S_l = a^2 / (2l+1)
    # (one nonzero m of 2l+1). The centroid shift and the <r> normalisation change the
    # amplitudes only at second order (a^2 ~ 1e-4), so 2% is the tolerance.
    lmax = 10
    coeffs = np.zeros((lmax + 1) ** 2)
    amp = {l: 0.01 / l for l in range(2, 8)}
    for l, a in amp.items():
        coeffs[l * l + l + (l % 3) - 1] = a
    s = vbr.mode_spectrum(surface(fibonacci_directions(500), 5.7, coeffs, lmax), lmax)
    for l, a in amp.items():
        want = a * a / (2 * l + 1)
        assert abs(s[l] - want) < 0.02 * want, (l, s[l], want)
    assert s[8:].max() < 1e-3 * s[7], s


def test_thermal_ensemble_gives_kappa():
    # 400 surfaces with independent Gaussian a_lm of variance theory(l, kappa = 20, sigma = 5),
    # l = 2..10: the fit over l = 3..7 must return kappa within 3 jackknife errors and within
    # 10% (the statistical error of 400 samples of 2l+1 modes is ~3%).
    rng = np.random.default_rng(4)
    kappa, sigma, lmax = 20.0, 5.0, 10
    dirs = fibonacci_directions(500)
    var = np.zeros((lmax + 1) ** 2)
    for l in range(2, lmax + 1):
        var[l * l:(l + 1) ** 2] = vbr.theory(l, kappa, sigma)
    spectra = [vbr.mode_spectrum(surface(dirs, 5.7, rng.normal(size=var.size) * np.sqrt(var), lmax), lmax)
               for _ in range(400)]
    r = vbr.spectrum_fit(spectra, list(range(3, 8)), 8)
    assert abs(r["kappa"] - kappa) < max(3 * r["kappa_err"], 0.02 * kappa), r
    assert abs(r["kappa"] - kappa) < 0.1 * kappa, r
    assert r["kappa_err"] < 0.1 * kappa, r


def test_fit_exact_spectrum():
    ls = np.arange(3, 8)
    k, s, _ = vbr.fit_kappa(ls, vbr.theory(ls, 37.0, 12.0), 0.01 * vbr.theory(ls, 37.0, 12.0))
    assert abs(k - 37.0) < 1e-4 * 37 and abs(s - 12.0) < 1e-3, (k, s)


def test_reads_vtp_points():
    pts = np.array([[0.5, -1.25, 2.0], [3.0, 4.0, 5.0]])
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "membrane_0.vtp")
        with open(path, "w") as f:
            f.write('<VTKFile><PolyData><Piece><Points><DataArray type="Float64" NumberOfComponents="3" '
                    'format="ascii">\n0.5 -1.25 2\n3 4 5\n</DataArray></Points></Piece></PolyData></VTKFile>\n')
        assert np.array_equal(vbr.read_vtp_points(path), pts)


if __name__ == "__main__":
    tests = [v for k, v in sorted(globals().items()) if k.startswith("test_")]
    for t in tests:
        t()
        print(f"[ok] {t.__name__}", flush=True)
    print(f"{len(tests)} tests passed")
