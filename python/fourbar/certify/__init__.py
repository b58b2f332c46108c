"""The certification drop tests of FAR/CS 23.723-23.727 through the packaged
FMUs: cli (`fourbar certify`: options, the unit's share, the run, the table
and the JSON) and page (docs/certification.md, scripts/certification-report).
The drops themselves are fourbar.droptest.certification."""

from __future__ import annotations
