"""The drop test: landings of a 40 kg mass on the four-bar gear, co-simulated
through the packaged FMUs (DropTestRig on FourBarLandingGearStroke).

Modules, one job each:
- balance: the undamped landing's energy balance from the closed forms of
  docs/model.md, independent of the FMUs;
- cosim: the fixed-step master over fmpy's FMU2Slave (one landing, and the
  gear's static curve);
- metrics: peak force, load factor, stroke, absorbed energy, net work and the
  damper's dissipation,
  efficiency, lift-off speed of one landing;
- runs: the landings of docs/drop-test.md;
- certification: the drops of FAR/CS 23.723-23.727 (fourbar certify), with
  weights (the unit's share of the weight) and ssp (the rig/gear pair of a
  drop-test SSP); the communication step's rule is the campaigns' own,
  fourbar.campaign.step_rule;
- damper_study: the damper study of docs/certification.md (the best dampers of
  small campaigns, dropped at three sink speeds);
- figures: docs/figures/drop_test_*.png;
- markdown: docs/drop-test.md, rendered from templates/drop-test.md.

cli runs them in order (`generate`: `fourbar drop-test`).
"""

from __future__ import annotations
