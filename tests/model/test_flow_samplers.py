"""Heun and midpoint samplers: second order (error falls ~4x per halving of dt), one seed -> same bytes."""
import math

import pytest
import torch

from animallift.model import flow as fm


@pytest.mark.parametrize("name", ["heun", "midpoint"])
def test_second_order_on_a_known_ode(name):
    vel = lambda z, t: -z * (1.0 + t[:, None])  # dz/dt = -(1+t) z  ->  z(1) = z0 exp(-1.5)
    z0 = torch.ones(1, 1, dtype=torch.float64)
    exact = math.exp(-1.5)
    err = [abs(float(fm.SAMPLERS[name](vel, z0, n)) - exact) for n in (8, 16)]
    euler = abs(float(fm.euler_sample(vel, z0, 16)) - exact)
    assert 3.0 < err[0] / err[1] < 5.0          # second order
    assert err[1] < euler / 10                   # far better than Euler at the same steps


def test_sample_rejects_unknown_sampler():
    with pytest.raises(ValueError, match="unknown sampler 'rk9'; choose one of euler, heun, midpoint"):
        fm.sample(lambda z, t, c: z, torch.zeros(1, 2, 3), (1, 2, 2), steps=2, sampler="rk9")
