"""The four-bar landing gear's Python package: the FMUs' drop tests,
certification drops, landing campaigns on Dask through the compiled master
(`fourbar._engine`, crates/campaign-engine) and the validation report.

Subpackages, one job each:
- campaign: landing campaigns (`fourbar campaign`);
- certify: the certification drops of FAR/CS 23.723-23.727 (`fourbar certify`)
  and docs/certification.md;
- droptest: the drop test's master (the reference, over fmpy), metrics,
  energy balance and docs/drop-test.md (`fourbar drop-test`);
- report: the seed paper reproduced from the FMU, docs/validation.md
  (`fourbar report`);
- fmus: where the packaged FMUs and SSPs are;
- cli: the `fourbar` command."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("fourbar")
except PackageNotFoundError:  # pragma: no cover - a source checkout without install
    __version__ = "0"
