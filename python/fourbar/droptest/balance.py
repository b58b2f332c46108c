"""The energy balance of an undamped landing, from the closed forms of
docs/model.md ("Stroke-driven gear", exact law), independently of the FMUs.

With p = b - 3a/2 and q = b + 3a/2 the pin distance is h = |EF|,
h^2 = p^2 cos^2(alpha) + q^2 sin^2(alpha), and the spring DB has
L^2 = a^2/4 + b^2 + a b cos(2 alpha) (eq. 2). The stroke is x = h0 - h, from
the unloaded state L = L0. The exact law is conservative: the gear's work from
0 to x is the spring energy 1/2 k_s (L(x) - L0)^2, so a mass m touching down at
v0 with wing lift lambda m g stops at the first x_max > 0 with

    1/2 m v0^2 + m g (1 - lambda) x_max = 1/2 k_s (L(x_max) - L0)^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Gear:
    """The paper's nominal gear (Table 1) unless told otherwise; m, N/m."""

    a: float = 0.2
    b: float = 0.3
    L0: float = 0.24
    k_s: float = 1e5

    @property
    def p(self) -> float:
        return self.b - 1.5 * self.a

    @property
    def q(self) -> float:
        return self.b + 1.5 * self.a

    def sin2_alpha_unloaded(self) -> float:
        # L0^2 = a^2/4 + b^2 + a b (1 - 2 sin^2 alpha0)
        return (self.a**2 / 4 + self.b**2 + self.a * self.b - self.L0**2) / (2 * self.a * self.b)

    def height(self, sin2_alpha: float) -> float:
        return math.sqrt(self.p**2 * (1 - sin2_alpha) + self.q**2 * sin2_alpha)

    @property
    def h0(self) -> float:
        return self.height(self.sin2_alpha_unloaded())

    @property
    def travel(self) -> float:
        """Stroke with the links flat (alpha = 0): h0 - |p|."""
        return self.h0 - abs(self.p)

    def spring_length(self, x: float) -> float:
        """L at stroke x, 0 <= x <= travel (closed form, no iteration)."""
        h = self.h0 - x
        sin2 = (h * h - self.p**2) / (self.q**2 - self.p**2)
        return math.sqrt(self.a**2 / 4 + self.b**2 + self.a * self.b * (1 - 2 * sin2))

    def spring_energy(self, x: float) -> float:
        """The exact law's work from 0 to x: 1/2 k_s (L(x) - L0)^2, J."""
        return 0.5 * self.k_s * (self.spring_length(x) - self.L0) ** 2


def max_stroke(
    gear: Gear = Gear(),
    mass: float = 40.0,
    sink_speed: float = 2.0,
    g: float = 9.81,
    lift_factor: float = 0.0,
    drop_height: float = 0.0,
) -> float | None:
    """x_max (m) of the undamped landing: the first root of
    spring_energy(x) - 1/2 m v0^2 - m g (1 - lambda)(d + x) by bisection,
    bracketed by a scan of the travel; None when the mass reaches the end of
    travel (the stop then takes the rest)."""
    weight = mass * g * (1.0 - lift_factor)

    def surplus(x: float) -> float:
        return gear.spring_energy(x) - 0.5 * mass * sink_speed**2 - weight * (drop_height + x)

    n = 2000
    lo = 0.0
    for i in range(1, n + 1):
        hi = gear.travel * i / n
        if surplus(hi) >= 0.0:
            break
        lo = hi
    else:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if surplus(mid) >= 0.0:
            hi = mid
        else:
            lo = mid
        if hi - lo <= 1e-15:
            break
    return 0.5 * (lo + hi)


def frozen_force(gear: Gear = Gear()) -> float:
    """The linkage's force beyond the end of travel, where docs/model.md freezes
    it at its value with the links flat: T h / (3L) at h = |p|, L = b + a/2
    (0 for b = 1.5 a, whose pins E and F then coincide in height)."""
    L = gear.b + gear.a / 2
    return gear.k_s * (L - gear.L0) * abs(gear.p) / (3 * L)


def stop_overshoot(
    k_stop: float,
    gear: Gear = Gear(),
    mass: float = 40.0,
    sink_speed: float = 2.0,
    g: float = 9.81,
    lift_factor: float = 0.0,
    drop_height: float = 0.0,
) -> float:
    """How far beyond the travel (m) the undamped landing goes on the stop
    k_stop (N/m): the energy left at the end of travel,
    E_t = 1/2 m v0^2 + m g (1 - lambda)(d + travel) - spring_energy(travel),
    is taken by the stop and the frozen linkage force W_t against the weight:
    1/2 k_stop delta^2 + (W_t - m g (1 - lambda)) delta = E_t.
    0 when the mass stops before the end of travel."""
    if max_stroke(gear, mass, sink_speed, g, lift_factor, drop_height) is not None:
        return 0.0
    weight = mass * g * (1.0 - lift_factor)
    e_t = 0.5 * mass * sink_speed**2 + weight * (drop_height + gear.travel) - gear.spring_energy(gear.travel)
    b = frozen_force(gear) - weight
    return (-b + math.sqrt(b * b + 2 * k_stop * e_t)) / k_stop
