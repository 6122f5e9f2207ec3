"""Observables (osmofilm.study.analysis): contact angle, front position, ridge, speed and
the spreading/arrested/undecided classification on known profiles."""

import numpy as np
import pytest
import xarray as xr

from osmofilm.run.front import stationary_front
from osmofilm.study.analysis import (
    classify,
    contact_angle,
    front_position,
    ridge,
    spreading_speed,
)


def test_contact_angle_of_a_parabola():
    x = np.linspace(0, 200, 2001)
    a, c = 0.004, 40.0
    h = np.maximum(c - a * x**2, 0.0) + 1.0
    # theta = 2 sqrt(a c) of the fitted parabola; here the cap sits on the layer
    # h = 1, so the fit sees c + 1.
    assert contact_angle(x, h) == pytest.approx(2 * np.sqrt(a * (c + 1)), rel=1e-3)


def test_front_position_of_a_tanh_front():
    x = np.linspace(0, 300, 1201)
    for r0 in (100.0, 123.37, 200.1):
        h = 1 + 50 * 0.5 * (1 - np.tanh((x - r0) / 8.0))
        assert front_position(x, h) == pytest.approx(r0, abs=0.01)


def test_front_position_on_a_nonuniform_grid():
    xi = np.linspace(0, 1, 800)
    x = 300 * xi**1.5
    h = 1 + 50 * 0.5 * (1 - np.tanh((x - 150.0) / 8.0))
    assert front_position(x, h) == pytest.approx(150.0, abs=0.05)


def test_no_film_gives_nan():
    x = np.linspace(0, 10, 11)
    assert np.isnan(front_position(x, np.ones(11)))


def test_ridge():
    x = np.linspace(0, 100, 101)
    xi = 0.1 + 2.0 * np.exp(-(((x - 40) / 5) ** 2))
    height, where = ridge(x, xi)
    assert height == pytest.approx(2.0, rel=1e-6) and where == 40.0


def _obs(t, r, status="completed"):
    ds = xr.Dataset({"front_position": ("time", r)}, coords={"time": t})
    ds.attrs["status"] = status
    return ds


def test_speed_and_classification_of_a_steady_front():
    t = np.linspace(0, 9e7, 61)
    obs = _obs(t, 50 + 2e-5 * t)
    fit = spreading_speed(obs)
    assert fit.speed == pytest.approx(2e-5, rel=1e-9)
    assert fit.steady and fit.error < 1e-9
    assert classify(obs) == "spreading"


def test_classification_of_an_arresting_front():
    t = np.concatenate([[0], np.geomspace(1, 4.4e8, 80)])
    obs = _obs(t, 300 - 250 * np.exp(-t / 1e7))
    assert classify(obs) == "arrested"
    assert not spreading_speed(obs).steady


def test_a_creeping_front_is_not_called_arrested():
    # Slows down like t^(1/4): never stationary over [t/3, t], never steady.
    t = np.concatenate([[0], np.geomspace(1, 1e8, 80)])
    obs = _obs(t, 50 + (t / 1e3) ** 0.25)
    assert classify(obs) == "undecided"


def test_short_runs_are_undecided():
    t = np.linspace(0, 1e5, 20)
    assert classify(_obs(t, 50 + 1e-9 * t)) == "undecided"
    assert classify(_obs(t, 50 + 1e-5 * t, status="front_reached_end")) == "spreading"


def test_stationary_front_needs_a_long_window():
    t = np.linspace(0, 2e8, 101)
    r = np.where(t < 1.9e8, 100 + 1e-7 * t, 119.0)  # stopped only for the last 5 %
    assert not stationary_front(t, r)
    assert stationary_front(t, np.full(t.size, 120.0))
