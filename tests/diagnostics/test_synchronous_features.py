"""Pinion-synchronous crack features: the TSA's accuracy, the features' meaning, templates."""

from __future__ import annotations

import numpy as np
import pytest

from gearmon.diagnostics.features import CrackFeatures, TemplateMatch, with_speed
from gearmon.diagnostics.synchronous_features import (
    CRACK_FEATURE_NAMES,
    _tsa,
    crack_features,
    fit_templates,
    template_statistics,
)
from gearmon.errors import ParameterError, SignalError

FS = 20_000.0


@pytest.mark.parametrize("f", [20.0, 23.7, 29.9])
def test_tsa_reads_a_synchronous_waveform_to_1e_3(f):
    """Orders 36 and 108 (up to 3.2 kHz) of a shaft at a non-integer number of samples per
    revolution: the TSA at M angles equals the waveform within the error of linear reading on
    the 4x grid, (pi f / (4 fs))^2 / 2 of each component's amplitude (the FFT upsampling is
    exact for a periodic record; 20 % margin for the record's ends)."""
    t = np.arange(20_000) / FS
    phase = 2 * np.pi * f * t
    x = np.cos(36 * phase + 0.3) + 0.5 * np.sin(108 * phase)
    avg = _tsa(x, FS, f, 1024)
    a = 2 * np.pi * np.arange(1024) / 1024
    want = np.cos(36 * a + 0.3) + 0.5 * np.sin(108 * a)
    bound = sum(amp * (np.pi * k * f / (4 * FS)) ** 2 / 2 for amp, k in ((1.0, 36), (0.5, 108)))
    err = np.max(np.abs(avg - want))
    assert err < 1.2 * bound
    assert err > 0.2 * bound  # the bound is the error's size, not a loose cap


def test_a_once_per_revolution_dip_shows_in_the_tooth_ratios():
    rng = np.random.default_rng(0)
    t = np.arange(20_000) / FS
    f = 25.0
    mesh = np.sin(2 * np.pi * 36 * f * t)
    angle = (f * t) % 1.0
    dip = np.where(angle < 1 / 36, 0.3 * np.sin(2 * np.pi * 36 * 3 * f * t), 0.0)  # one tooth
    noise = 0.05 * rng.standard_normal(t.size)
    F = crack_features(np.stack([mesh + noise, mesh + dip + noise]), FS, f, 36)
    i = CRACK_FEATURE_NAMES.index("tooth_rms_ratio")
    assert F[1, i] > 5 * F[0, i]
    assert F[0, CRACK_FEATURE_NAMES.index("shaft_hz")] == f


def _pulses(n, m, amplitude, rng, shape):
    out = rng.standard_normal((n, m))
    for r in out:
        r += amplitude * np.roll(shape, rng.integers(m))
    return out


def test_templates_learn_a_shape_at_unknown_positions_and_detect_it():
    rng = np.random.default_rng(1)
    m = 512
    k = np.arange(m)
    shape = np.exp(-0.5 * ((k - 40) / 4.0) ** 2) * np.sin(2 * np.pi * k / 9)
    shape /= np.linalg.norm(shape)
    strong = _pulses(60, m, 12.0, rng, shape)
    centres, temps = fit_templates(strong, np.full(60, 25.0))
    best = np.max(np.abs(np.fft.irfft(np.fft.rfft(temps[0]) * np.conj(np.fft.rfft(shape)), n=m)))
    assert temps.shape == (1, m) and best > 0.9  # the learnt template is the shape, shifted
    weak = _pulses(300, m, 5.0, rng, shape)
    none = rng.standard_normal((300, m))
    s_weak = template_statistics(weak, np.full(300, 25.0), centres, temps)[:, 0]
    s_none = template_statistics(none, np.full(300, 25.0), centres, temps)[:, 0]
    # a matched filter at an unknown shift: the noise's largest of 512 lags is about 3.7 sigma
    # at its 95th percentile, so a 5-sigma pulse is found in about Phi(5 - 3.7) = 0.9
    assert np.mean(s_weak > np.percentile(s_none, 95)) > 0.8


def test_template_stage_in_a_pipeline_and_without_cracked_records():
    rng = np.random.default_rng(2)
    X = with_speed(rng.standard_normal((8, 4000)), 25.0)
    first = CrackFeatures(fs=FS, teeth=36, difference=True).fit(X)
    Z = first.transform(X)
    assert Z.shape == (8, len(CRACK_FEATURE_NAMES) + first.samples_per_rev_)
    tm = TemplateMatch().fit(Z, np.array(["none"] * 8))  # no moderate or severe: no template
    out = tm.transform(Z)
    assert out.shape == (8, len(CRACK_FEATURE_NAMES) + 2) and np.isnan(out[:, -2:]).all()
    with pytest.raises(ParameterError, match="fit\\(X, y\\)"):
        TemplateMatch().fit(Z)
    with pytest.raises(ParameterError, match="difference=True"):
        TemplateMatch().fit(Z[:, : len(CRACK_FEATURE_NAMES)], np.array(["none"] * 8))
    with pytest.raises(SignalError, match="one samples_per_rev"):
        crack_features(X[:, 1:], FS, 25.0, 36, difference=True)
