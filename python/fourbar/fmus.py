"""Where the FMUs and SSPs are: the package's own data folder `fourbar/data/`
(fmu/*.fmu, fmu/fmi3/*.fmu, ssp/*.ssp) when installed from a wheel
(scripts/wheel copies them in), else the source checkout's target/fmu and
target/ssp (built by `cargo build --release`).

A checkout's package (`python/fourbar`, installed editable by
scripts/python-env) always uses target/: a data folder left there by an
interrupted scripts/wheel is never read."""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
DATA = PACKAGE / "data"


def _checkout() -> Path | None:
    """The repository root when this package is the checkout's python/fourbar."""
    root = PACKAGE.parents[1]
    if PACKAGE.parent.name == "python" and (root / "Cargo.toml").is_file() and (root / "crates").is_dir():
        return root
    return None


REPO = _checkout()
"""The source checkout holding this package, or None (installed from a wheel)."""

FMU_DIR = REPO / "target" / "fmu" if REPO else DATA / "fmu"
FMU3_DIR = FMU_DIR / "fmi3"
SSP_DIR = REPO / "target" / "ssp" if REPO else DATA / "ssp"


def _shown(path: Path) -> str:
    return str(path.relative_to(REPO)) if REPO and path.is_relative_to(REPO) else str(path)


def missing(path: Path) -> str:
    """Why path, one of this package's FMUs or SSPs, is not there, and what to do."""
    if REPO:
        return f"{_shown(path)} not found: run `cargo build --release` at the repository root first"
    return f"{path} not found: this fourbar package was built without it (scripts/wheel packages every FMU)"


def _existing(path: Path) -> Path:
    if not path.is_file():
        raise FileNotFoundError(missing(path))
    return path


def fmu(name: str, fmi_version: int = 2) -> Path:
    """The path of the FMU NAME.fmu (FMI 2.0, or 3.0 with fmi_version=3); FileNotFoundError
    with what to do when it is not there."""
    if fmi_version not in (2, 3):
        raise ValueError(f"fmi_version = {fmi_version}: must be 2 or 3")
    return _existing((FMU_DIR if fmi_version == 2 else FMU3_DIR) / f"{name}.fmu")


def ssp(name: str) -> Path:
    """The path of the SSP NAME.ssp; FileNotFoundError with what to do when it is not there."""
    return _existing(SSP_DIR / f"{name}.ssp")


def repository() -> Path:
    """The source checkout, for the jobs that write its docs/ (the report pages);
    RuntimeError when this package is installed from a wheel."""
    if REPO is None:
        raise RuntimeError("this job writes the repository's docs/: run it from a source checkout of the project")
    return REPO
