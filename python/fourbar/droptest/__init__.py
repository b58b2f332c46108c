"""The drop test: landings of a 40 kg mass on the four-bar gear, co-simulated
through the packaged FMUs (DropTestRig on FourBarLandingGearStroke).

Modules, one job each:
- balance: the undamped landing's energy balance from the closed forms of
  docs/model.md, independent of the FMUs;
- landing: one landing on the compiled master (fourbar._engine, the
  campaigns' own), with its figures (crates/campaign-engine/src/metrics.rs),
  and the gear's limits and static curve;
- runs: the landings of docs/drop-test.md and their figures by the page's names;
- certification: the drops of FAR/CS 23.723-23.727 (scripts/certify), with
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
