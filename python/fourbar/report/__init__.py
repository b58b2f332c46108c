"""The validation report: the seed paper's figures and tables, computed by
driving the packaged FMU through fmpy.

Modules, one job each:
- geometry: closed forms of docs/model.md (joints, eq. 2-6, both load laws),
  for what the FMU does not output (joint positions) or cannot reach (beyond
  the snap-through);
- fmu: the FMU through fmpy (one session, one instance per gear and law);
- tables: the numbers behind the tables and checks of docs/validation.md;
- figures: the PNG figures in docs/figures/;
- markdown: docs/validation.md, rendered from templates/validation.md.

cli runs them in order (`generate`: `fourbar report`).
"""

from __future__ import annotations
