"""Landing campaigns of the four-bar landing gear on Dask.

- ``fourbar._engine.System``: the compiled master (crates/campaign-engine)
  over an SSP's FMI 2.0 Co-Simulation FMUs;
- ``worker``: what runs on a Dask worker (the SSP's bytes unpacked once per
  worker, one System per worker thread, a batch of landings per task);
- ``spec``, ``sampling``, ``campaign``, ``report``, ``cli``: the client side of
  ``fourbar campaign``;
- ``docs``: docs/campaigns.md (scripts/campaign-docs); ``bench``: the campaign
  figures of docs/performance.md (scripts/bench)."""

from __future__ import annotations

from .. import __version__

__all__ = ["__version__"]
