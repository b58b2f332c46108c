"""The communication step rule of a drop (docs/model.md, "The two-mass drop
test"): the step h must resolve the stiffest pair of the system, omega h <= 0.05,
with omega the largest of

- the bottoming stop under the carriage, sqrt(k_stop / m1);
- with a wheel, the wheel on the tyre and the strut, sqrt((k_t + k_strut) / m2),
  and the carriage and the wheel ringing on the top-out stop,
  sqrt(k_stop (1/m1 + 1/m2)).
"""

import math

OMEGA_H = 0.05


def largest_step(m1, k_stop, m2=0.0, k_tyre=0.0, k_strut=0.0):
    """(largest step in s, the pair that sets it, its omega in rad/s) for the carriage m1
    (kg) on the stop k_stop (N/m), with a wheel m2 > 0 on the tyre k_tyre under a strut of
    stiffness k_strut (N/m)."""
    pairs = [("the bottoming stop under the carriage, sqrt(k_stop/m1)", math.sqrt(k_stop / m1))]
    if m2 > 0.0:
        pairs.append(
            ("the wheel on the tyre and the strut, sqrt((k_t + k_strut)/m2)", math.sqrt((k_tyre + k_strut) / m2))
        )
        pairs.append(
            (
                "the carriage and the wheel on the top-out stop, sqrt(k_stop (1/m1 + 1/m2))",
                math.sqrt(k_stop * (1.0 / m1 + 1.0 / m2)),
            )
        )
    name, omega = max(pairs, key=lambda pair: pair[1])
    return OMEGA_H / omega, name, omega
