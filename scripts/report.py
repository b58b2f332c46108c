"""Reproduces the seed paper's figures and tables by driving the packaged FMU.

Every equilibrium number comes from target/fmu/FourBarLandingGear.fmu through
fmpy's FMU2Slave (the product path). Only two things are closed forms of
docs/model.md, evaluated with the parameters read back from the
FMU: joint positions (not FMU outputs) and configurations beyond the
snap-through, which no load can reach. Those are labelled "geometric".

Usage: scripts/report [DOCS_DIR]   (default: docs/ of the repository)
Importable: generate(docs_dir) writes everything and returns the numbers.
"""

import ctypes
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
FMU_PATH = REPO / "target" / "fmu" / "FourBarLandingGear.fmu"
FMU_REL = "target/fmu/FourBarLandingGear.fmu"

NOMINAL = {"a": 0.2, "b": 0.3, "L0": 0.24, "k_s": 1e5}  # Table 1
MASS, G = 40.0, 9.81
W40 = MASS * G  # 392.4 N
SCALES = (0.5, 0.75, 1.0, 1.25, 1.5)  # Models 1-5 (Table 2, L0 scaled too)
KS_FACTORS = (0.6, 0.8, 1.0, 1.2, 1.4)  # Figure 8
LAWS = {1: "exact (virtual work)", 2: "paper eq. 8"}

# The paper's printed tables: model -> (slope N/m, intercept N) and
# model -> (X_m maximum m, static deflection m).
PRINTED_TABLE3 = {1: (3425.8, 284.86), 2: (3425.8, 427.29), 3: (3425.8, 569.72),
                  4: (3425.8, 712.15), 5: (3425.8, 854.57)}
PRINTED_TABLE4 = {1: ("0.26", "0.157"), 2: ("0.39", "0.236"), 3: ("0.52", "0.314"),
                  4: ("0.65", "0.393"), 5: ("0.78", "0.472")}

# Table 3 fit: deflection from beta = 120 deg, 1-degree grid; the paper's
# 120-150 deg range cut at the last grid point below the snap-through.
FIT_BETAS_DEG = tuple(range(120, 142))

REAL_OUTPUTS = ("verticalLoad", "deflection", "height", "alpha", "beta", "theta3", "theta4",
                "springLength", "springForce", "stiffness", "capacity")
FMI2_WARNING, FMI2_ERROR = 1, 3


def model_params(s):
    """Model of scale s (Table 2): a, b and L0 all scaled."""
    return {"a": 0.2 * s, "b": 0.3 * s, "L0": 0.24 * s, "k_s": NOMINAL["k_s"]}


# --------------------------------------------------------------------------
# closed forms of physics.md (C at the origin, e = (cos a, sin a))


def joints(alpha, a, b):
    """Joint positions A-F as 2-vectors."""
    e = np.array([math.cos(alpha), math.sin(alpha)])
    B = b * np.array([math.cos(alpha), -math.sin(alpha)])
    D, E = -(a / 2) * e, (a / 2) * e
    return {"A": B + D, "B": B, "C": np.zeros(2), "D": D, "E": E, "F": B - a * e}


def spring_length(alpha, a, b):
    return math.sqrt(a * a / 4 + b * b + a * b * math.cos(2 * alpha))  # eq. 2


def x_m(alpha, a, b):
    return (1.5 * a + b) * math.sin(alpha)  # eq. 6


def theta3(alpha, a, b):
    return math.atan((b - a / 2) / (b + a / 2) * math.tan(alpha))  # eq. 5


def theta4(alpha, a, b):
    L, xx, c = spring_length(alpha, a, b), a * math.cos(alpha), b - a / 2  # eqs. 3, 4
    return math.acos((L * L + c * c - xx * xx) / (2 * L * c))


def load_closed_form(alpha, a, b, L0, k_s, law):
    """W of physics.md (exact: T h / (3L); eq. 8: T a sin(alpha) / (2L))."""
    L = spring_length(alpha, a, b)
    T = k_s * (L - L0)
    if law == 1:
        j = joints(alpha, a, b)
        return T * float(np.linalg.norm(j["E"] - j["F"])) / (3 * L)
    return T * a * math.sin(alpha) / (2 * L)


# --------------------------------------------------------------------------
# the FMU through fmpy


class Unreachable(ValueError):
    """A configuration no static load reaches (beyond the snap-through)."""


_LOGS = []  # fmpy's logger proxy is process-global: its target must never be freed


class FmuLog:
    """Collects the FMU's log messages: (instance, status, category, message)."""

    def __init__(self):
        from fmpy.fmi2 import fmi2CallbackLoggerTYPE

        self.records = []
        self._thunk = fmi2CallbackLoggerTYPE(self._log)
        self._keep = []  # callback structs must outlive their instances
        _LOGS.append(self)

    def _log(self, env, name, status, category, message):
        def text(b):
            return b.decode("utf-8", "replace") if b is not None else ""

        self.records.append((text(name), int(status), text(category), text(message)))

    def callbacks(self):
        from fmpy import calloc, free
        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions)
        from fmpy.logging import addLoggerProxy

        cb = fmi2CallbackFunctions()
        cb.logger = self._thunk
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = None
        addLoggerProxy(ctypes.byref(cb))  # fmpy formats the printf-style message
        self._keep.append(cb)
        return cb

    def at_least(self, status):
        return [r for r in self.records if r[1] >= status]


class Gear:
    """One initialized FMU instance: a, b, L0, forceLaw fixed; k_s tunable.

    Each solve sets mass = 0 and load = W (so W is the total load) and does one
    doStep, which solves the equilibrium; outputs are read after the step."""

    def __init__(self, session, name, params, law):
        from fmpy.fmi2 import FMU2Slave

        self.session, self.law, self.name = session, law, name
        self.vr = session.vr
        self.slave = FMU2Slave(guid=session.md.guid, unzipDirectory=session.unzipped,
                               modelIdentifier=session.md.coSimulation.modelIdentifier,
                               instanceName=name)
        self.slave.instantiate(callbacks=session.log.callbacks(), loggingOn=True)
        self.slave.setDebugLogging(True, ["logStatusWarning", "logStatusError", "logStatusFatal"])
        self._freed = False
        try:
            self.slave.setupExperiment(startTime=0.0)
            self.slave.setInteger([self.vr["forceLaw"]], [int(law)])
            for key, value in params.items():
                self.slave.setReal([self.vr[key]], [float(value)])
            self.slave.enterInitializationMode()
            self.slave.exitInitializationMode()
        except Exception:
            self.free()
            raise
        self.t = 0.0
        self.steps = 0
        self.beta_solves, self.worst_beta_error = 0, 0.0
        self._refresh()

    def _refresh(self):
        self.unloaded = self.solve(0.0)
        self.capacity = self.unloaded["capacity"]
        # W = capacity is the last equilibrium; the FMU flags the limit itself
        # as overloaded (the z <= 0 side of its event indicator capacity - W).
        self.peak = self.solve(self.capacity)
        if not self.peak["overloaded"]:
            raise RuntimeError(f"{self.name}: the FMU does not flag its capacity as the limit")

    def param(self, name):
        return self.slave.getReal([self.vr[name]])[0]

    @property
    def geometry(self):
        """a, b, L0, k_s as the FMU holds them."""
        return {k: self.param(k) for k in ("a", "b", "L0", "k_s")}

    def set_k_s(self, k_s):
        self.slave.setReal([self.vr["k_s"]], [float(k_s)])  # tunable between steps
        self._refresh()

    def outputs(self):
        out = dict(zip(REAL_OUTPUTS, self.slave.getReal([self.vr[n] for n in REAL_OUTPUTS])))
        out["overloaded"] = bool(self.slave.getBoolean([self.vr["overloaded"]])[0])
        return out

    def solve(self, W, mass=0.0):
        """Equilibrium under the total load mass*g + W."""
        self.slave.setReal([self.vr["mass"], self.vr["load"]], [float(mass), float(W)])
        self.slave.doStep(self.t, 1.0)
        self.t += 1.0
        self.steps += 1
        return self.outputs()

    def sweep(self, n=121):
        """Outputs for n loads from 0 to the capacity, spaced so that the
        deflections are roughly even (W is quadratic in x near the peak)."""
        t = np.linspace(0.0, 1.0, n)
        rows = [self.solve(self.capacity * (1.0 - (1.0 - ti) ** 2)) for ti in t]
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}

    def at_beta(self, beta, tol=1e-13):
        """The equilibrium whose beta output is `beta` (rad), found by a
        bracketed Newton iteration on the load: dW/dbeta = k_t dx/dbeta with
        k_t the FMU's stiffness output and dx/dbeta the secant of its last two
        (deflection, beta) outputs. Raises Unreachable outside [beta0, peak]."""
        lo, hi = 0.0, self.capacity
        b_lo, b_hi = self.unloaded["beta"], self.peak["beta"]
        if not b_lo <= beta <= b_hi:
            raise Unreachable(
                f"beta = {math.degrees(beta):.4f} deg is outside the stable range "
                f"[{math.degrees(b_lo):.4f}, {math.degrees(b_hi):.4f}] deg of {self.name}")
        prev = self.unloaded
        W = lo + (beta - b_lo) / (b_hi - b_lo) * (hi - lo)
        for _ in range(200):
            out = self.solve(W)
            err = out["beta"] - beta
            if abs(err) <= tol:
                return self._solved(out, err)
            if err < 0:
                lo = W
            else:
                hi = W
            W_next = math.nan
            if out["beta"] != prev["beta"]:  # equal near the peak, where beta(W) is flat in doubles
                dxdb = (out["deflection"] - prev["deflection"]) / (out["beta"] - prev["beta"])
                W_next = W - err * out["stiffness"] * dxdb
            if not lo < W_next < hi:
                W_next = 0.5 * (lo + hi)
            if W_next == W:
                return self._solved(out, err)
            prev, W = out, W_next
        raise RuntimeError(f"{self.name}: no load found for beta = {math.degrees(beta)} deg")

    def _solved(self, out, err):
        self.beta_solves += 1
        self.worst_beta_error = max(self.worst_beta_error, abs(err))
        return out

    def free(self):
        if not self._freed:
            self._freed = True
            self.slave.freeInstance()


class Session:
    """The FMU extracted once; gears cached by (parameters, law)."""

    def __init__(self, fmu_path=FMU_PATH):
        import fmpy

        fmu_path = Path(fmu_path)
        if not fmu_path.is_file():
            raise FileNotFoundError(f"{FMU_REL} not found: run `cargo build --release` first")
        self.fmu_path = fmu_path
        self.md = fmpy.read_model_description(str(fmu_path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self._tmp = tempfile.mkdtemp(prefix="fourbar-report-")
        self.unzipped = fmpy.extract(str(fmu_path), unzipdir=self._tmp)
        self.log = FmuLog()
        self._gears = {}

    def gear(self, params=None, law=1):
        params = dict(NOMINAL if params is None else params)
        key = (tuple(sorted(params.items())), law)
        if key not in self._gears:
            name = f"law{law}-" + "-".join(f"{k}{v:g}" for k, v in sorted(params.items()))
            self._gears[key] = Gear(self, name, params, law)
        return self._gears[key]

    def try_initialize(self, params, law=1):
        """(ok, error messages) for parameters the FMU may refuse."""
        from fmpy.fmi1 import FMICallException

        before = len(self.log.records)
        try:
            Gear(self, "probe", params, law).free()
            return True, []
        except FMICallException:
            return False, [m for (_, s, _, m) in self.log.records[before:] if s >= FMI2_ERROR]

    @property
    def total_steps(self):
        return sum(g.steps for g in self._gears.values())

    @property
    def beta_solves(self):
        """(number of load solves for a beta, largest |beta - target| rad)."""
        gears = self._gears.values()
        return sum(g.beta_solves for g in gears), max((g.worst_beta_error for g in gears), default=0.0)

    def close(self):
        for g in self._gears.values():
            g.free()
        self._gears.clear()
        shutil.rmtree(self._tmp, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# --------------------------------------------------------------------------
# the numbers


def deg(x):
    return math.degrees(x)


def rad(x):
    return math.radians(x)


def configuration(gear, out):
    """Joints from the FMU's alpha output, checked against its outputs."""
    p = gear.geometry
    j = joints(out["alpha"], p["a"], p["b"])
    checks = {
        "|DB| - springLength": float(np.linalg.norm(j["B"] - j["D"])) - out["springLength"],
        "E_y - F_y - X_m": (j["E"][1] - j["F"][1]) - x_m(out["alpha"], p["a"], p["b"]),
        "theta3 - eq. 5": out["theta3"] - theta3(out["alpha"], p["a"], p["b"]),
        "theta4 - eq. 4": out["theta4"] - theta4(out["alpha"], p["a"], p["b"]),
        "alpha + beta - pi": out["alpha"] + out["beta"] - math.pi,
    }
    if gear.law == 1:
        checks["|EF| - height"] = float(np.linalg.norm(j["E"] - j["F"])) - out["height"]
    else:
        checks["E_y - F_y - height"] = (j["E"][1] - j["F"][1]) - out["height"]
    return j, checks


def nominal_states(session):
    """Unloaded, 40 kg and snap-through states of the Table 1 gear, both laws."""
    rows = {}
    for law in LAWS:
        g = session.gear(law=law)
        at40 = g.solve(0.0, mass=MASS)
        # k_s (dL/dx)^2 of physics.md, dL/dx = a sin(alpha) / L for b = 1.5 a
        rows[law] = {"unloaded": g.unloaded, "40 kg": at40, "peak": g.peak,
                     "k_t0 formula": g.geometry["k_s"] * (g.geometry["a"] * math.sin(g.unloaded["alpha"])
                                                          / g.unloaded["springLength"]) ** 2}
    return rows


def table4(session):
    """X_m at beta = 120 deg through the FMU (paper's law, height = X_m) and
    X_m at 160 deg from eq. 6 (beyond the snap-through: geometric)."""
    rows = {}
    for i, s in enumerate(SCALES, start=1):
        g = session.gear(model_params(s), law=2)
        out = g.at_beta(rad(120.0))
        g1 = session.gear(model_params(s), law=1)
        out1 = g1.at_beta(rad(120.0))
        p = g.geometry
        xm160 = x_m(math.pi - rad(160.0), p["a"], p["b"])
        try:
            g.at_beta(rad(160.0))
            raise AssertionError("beta = 160 deg should be unreachable")
        except Unreachable:
            pass
        rows[i] = {"s": s, "load120": out["verticalLoad"], "beta120": out["beta"],
                   "xm_max": out["height"], "height120_law1": out1["height"], "xm160": xm160,
                   "deflection": out["height"] - xm160,
                   "xm_max_exact": (1.5 * p["a"] + p["b"]) * math.sin(rad(60.0)),
                   "deflection_exact": (1.5 * p["a"] + p["b"]) * (math.sin(rad(60.0)) - math.sin(rad(20.0)))}
    return rows


def fit_rows(gear, betas_deg=FIT_BETAS_DEG):
    """(x, W) with x = h(120 deg) - h, W the FMU's load, for each beta."""
    outs = [gear.at_beta(rad(b)) for b in betas_deg]
    h0 = outs[0]["height"]
    return np.array([h0 - o["height"] for o in outs]), np.array([o["verticalLoad"] for o in outs]), outs


def table3(session):
    """Straight-line fits of W against x over the reachable part of the
    paper's range, for each model and law."""
    rows = {}
    for law in LAWS:
        for i, s in enumerate(SCALES, start=1):
            g = session.gear(model_params(s), law=law)
            x, W, outs = fit_rows(g)
            slope, intercept = np.polyfit(x, W, 1)
            # same line with x from the unloaded state (the FMU's deflection output)
            x_unl = np.array([o["deflection"] for o in outs])
            slope_u, intercept_u = np.polyfit(x_unl, W, 1)
            rows[(law, i)] = {"s": s, "slope": slope, "intercept": intercept,
                              "slope_unloaded": slope_u, "intercept_unloaded": intercept_u,
                              "k_t0": g.unloaded["stiffness"], "capacity": g.capacity,
                              "beta_peak": g.peak["beta"], "n": len(x),
                              "beta_last": outs[-1]["beta"]}
    return rows


def physics_md_reading(session, betas_deg=tuple(range(120, 151)), law=2):
    """physics.md's closest reading (eq. 8, x from 120 deg, fit 120-150 deg):
    closed form with the FMU's parameters, since 141.66-150 deg is beyond the
    snap-through. Returns (slope, intercept) of the nominal gear (s = 1)."""
    p = session.gear(law=law).geometry
    al = [math.pi - rad(b) for b in betas_deg]
    x = np.array([x_m(al[0], p["a"], p["b"]) - x_m(a_, p["a"], p["b"]) for a_ in al])
    W = np.array([load_closed_form(a_, p["a"], p["b"], p["L0"], p["k_s"], law) for a_ in al])
    return tuple(np.polyfit(x, W, 1))


def energy_check(session):
    """Work of the load, integrated over the FMU's sweep with its own
    stiffness (cubic Hermite rule), against the spring energy k_s (L-L0)^2 / 2:
    the energy-consistent law gives the ratio 1."""
    rows = {}
    for law in LAWS:
        g = session.gear(law=law)
        sw = g.sweep(401)
        x, W, k = sw["deflection"], sw["verticalLoad"], sw["stiffness"]
        dx = np.diff(x)
        work = float(np.sum(dx * (W[1:] + W[:-1]) / 2 + dx ** 2 * (k[:-1] - k[1:]) / 12))
        energy = 0.5 * g.geometry["k_s"] * (sw["springLength"][-1] - g.geometry["L0"]) ** 2
        rows[law] = {"work": work, "energy": energy, "ratio": work / energy}
    return rows


def law_ratio(session, betas_deg=(120.0, 130.0, 140.0)):
    """W(eq. 8) / W(exact) at the same beta, both through the FMU."""
    out = {}
    for b in betas_deg:
        w1 = session.gear(law=1).at_beta(rad(b))["verticalLoad"]
        w2 = session.gear(law=2).at_beta(rad(b))["verticalLoad"]
        out[b] = (w1, w2, w2 / w1)
    return out


def other_proportions(session):
    """b != 1.5 a: the laws' snap-through angles differ (physics.md claims
    they always coincide)."""
    rows = []
    for p in ({"a": 0.2, "b": 0.4, "L0": 0.35, "k_s": 1e5}, {"a": 0.2, "b": 0.2, "L0": 0.2, "k_s": 1e5}):
        r = {"params": p}
        for law in LAWS:
            g = session.gear(p, law=law)
            r[law] = (g.capacity, g.unloaded["beta"], g.peak["beta"])
        rows.append(r)
    return rows


def fixed_l0_models(session):
    """Table 2 with L0 kept at 0.24 m: which models the FMU accepts."""
    rows = {}
    for i, s in enumerate(SCALES, start=1):
        p = dict(model_params(s), L0=0.24)
        rows[i] = session.try_initialize(p)
    return rows


# --------------------------------------------------------------------------
# figures


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path):
    fig.savefig(path, dpi=110, metadata={"Software": None})
    _plt().close(fig)
    return path


# A small copy of figure 3 goes into the FMU's documentation/ folder; the
# packaging picks it up from docs/figures, and the .fmu must stay small.
FMU_FIGURE = "fmu_load_deflection.png"


def _save_compact(fig, path):
    from PIL import Image

    fig.savefig(path, dpi=60, metadata={"Software": None})
    with Image.open(path) as im:
        small = im.convert("RGB").quantize(colors=32)
    small.save(path, optimize=True)
    return path


def _zigzag(p, q, turns=7, width=0.012):
    d = q - p
    n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    t = np.linspace(0.0, 1.0, 2 * turns + 3)
    off = np.zeros_like(t)
    off[2:-2] = width * np.where(np.arange(len(t) - 4) % 2 == 0, 1.0, -1.0)
    pts = p[None, :] + t[:, None] * d[None, :] + off[:, None] * n[None, :]
    return pts[:, 0], pts[:, 1]


def fig1_linkage(session, path):
    """The linkage at beta0, 120, 135, peak (FMU) and 150 deg (geometric)."""
    plt = _plt()
    g1, g2 = session.gear(law=1), session.gear(law=2)
    p = g1.geometry
    cases = [("unloaded", g1.unloaded, g2.unloaded)]
    for b in (120.0, 135.0):
        cases.append(("loaded", g1.at_beta(rad(b)), g2.at_beta(rad(b))))
    cases.append(("snap-through", g1.peak, g2.peak))
    cases.append(("150 geometric", None, None))
    fig, axes = plt.subplots(1, len(cases), figsize=(16, 6.4), sharey=True)
    checks = []
    for ax, (label, o1, o2) in zip(axes, cases):
        if o1 is None:
            alpha = math.pi - rad(150.0)
            j, style = joints(alpha, p["a"], p["b"]), "--"
            title = "geometric: $\\beta$ = 150.00°\nbeyond the snap-through:\nno static load reaches it"
        else:
            j, c = configuration(g1, o1)
            checks.append(c)
            checks.append(configuration(g2, o2)[1])
            alpha, style = o1["alpha"], "-"
            title = (f"{label}: $\\beta$ = {deg(o1['beta']):.2f}°\n"
                     f"W = {o1['verticalLoad']:.1f} N (exact)\nW = {o2['verticalLoad']:.1f} N (eq. 8)")
        shift = -j["F"]  # drawn with the wheel pin F on the ground line y = 0
        P = {k: v + shift for k, v in j.items()}
        ax.axhline(0.0, color="0.6", lw=1, label="ground (wheel pin F at y = 0)")
        ax.plot(*zip(P["D"], P["E"]), style, color="tab:blue", lw=4, label="link DE (a)")
        ax.plot(*zip(P["B"], P["F"]), style, color="tab:green", lw=4, label="link BF (a)")
        ax.plot(*zip(P["C"], P["B"]), style, color="tab:orange", lw=3, label="link BC (b)")
        ax.plot(*zip(P["D"], P["A"]), style, color="tab:purple", lw=3, label="link AD (b)")
        ax.plot(*_zigzag(P["D"], P["B"]), color="tab:red", lw=1.3, label="spring DB (L)")
        ax.plot(*P["E"], "s", color="k", ms=9, label="mass pin E")
        ax.plot(*P["F"], "o", color="k", mfc="white", ms=9, mew=2, label="wheel pin F")
        for k, v in P.items():
            ax.annotate(k, v, textcoords="offset points", xytext=(6, 4), fontsize=10)
        ax.plot([P["E"][0]] * 2, [0.0, P["E"][1]], ":", color="0.3", lw=1,
                label="mechanism height X_m = |EF|")
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(-0.25, 0.25)
        ax.set_xticks([-0.2, -0.1, 0.0, 0.1, 0.2])
        ax.set_xlabel("x (m)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y (m)")
    axes[0].set_ylim(-0.05, 0.62)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=9, frameon=False)
    fig.suptitle("Nominal gear (a = 0.2 m, b = 0.3 m, L0 = 0.24 m, k_s = 1e5 N/m): configurations "
                 "from the FMU's alpha output (solid) and at 150° from eq. 1-6 (dashed)", fontsize=11)
    # equal-aspect panels: tight_layout misplaces the figure legend, so fixed margins
    fig.subplots_adjust(left=0.05, right=0.99, top=0.80, bottom=0.22, wspace=0.08)
    return _save(fig, path), checks


def fig2_angles(session, path):
    """alpha and beta against theta3, beta 120-160 deg."""
    plt = _plt()
    g = session.gear(law=2)
    p = g.geometry
    outs = [g.at_beta(rad(b)) for b in FIT_BETAS_DEG] + [g.peak]
    checks = [configuration(g, o)[1] for o in outs]
    b_peak = deg(g.peak["beta"])
    be_in = np.linspace(120.0, b_peak, 200)
    be_out = np.linspace(b_peak, 160.0, 100)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, name in zip(axes, ("alpha", "beta")):
        th = [deg(o["theta3"]) for o in outs]
        y = [deg(o[name]) for o in outs]
        for be, style, lab in ((be_in, "-", "eq. 5 closed form, reachable"),
                               (be_out, "--", "eq. 5 closed form: geometric, beyond snap-through")):
            al = np.pi - np.radians(be)
            t3 = [deg(theta3(a_, p["a"], p["b"])) for a_ in al]
            ax.plot(t3, np.degrees(al) if name == "alpha" else be, style, color="0.4", lw=1.5, label=lab)
        ax.plot(th[:-1], y[:-1], "o", color="tab:blue", ms=5,
                label="FMU equilibria (β = 120°, 121°, …, 141°)")
        ax.plot(th[-1], y[-1], "*", color="tab:red", ms=14,
                label=f"FMU snap-through (β = {b_peak:.2f}°, W = capacity)")
        t3_peak = deg(g.peak["theta3"])
        left = deg(theta3(math.pi - rad(160.0), p["a"], p["b"])) - 1.0
        ax.axvspan(left, t3_peak, color="tab:red", alpha=0.07, label="unreachable: beyond snap-through")
        ax.set_xlim(left, deg(theta3(math.pi - rad(120.0), p["a"], p["b"])) + 1.0)
        ax.set_xlabel("spring inclination $\\theta_3$ (deg)")
        ax.set_ylabel(f"$\\{name}$ (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9)
    axes[0].set_title("(a) $\\alpha$ against $\\theta_3$")
    axes[1].set_title("(b) $\\beta$ against $\\theta_3$")
    fig.suptitle("Link angles of the nominal gear over β = 120°–160° (Figure 6)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path), checks


def fig3_load_deflection(session, path):
    """W against x for Models 1-5, both laws, capacities marked."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(11, 6.5))
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(SCALES)))
    for i, (s, c) in enumerate(zip(SCALES, colors), start=1):
        for law, style in ((1, "-"), (2, "--")):
            g = session.gear(model_params(s), law=law)
            sw = g.sweep()
            ax.plot(sw["deflection"] * 1e3, sw["verticalLoad"], style, color=c, lw=1.8,
                    label=f"Model {i} (s = {s:g}), {LAWS[law]}")
            ax.plot(g.peak["deflection"] * 1e3, g.capacity, "x" if law == 1 else "+", color=c,
                    ms=10, mew=2)
    ax.plot([], [], "kx", ms=10, mew=2, label="capacity (snap-through), exact")
    ax.plot([], [], "k+", ms=10, mew=2, label="capacity (snap-through), eq. 8")
    ax.axhline(W40, color="tab:red", lw=1.2, label=f"40 kg: W = {W40:.1f} N")
    ax.set_xlabel("deflection x from the unloaded state (mm)")
    ax.set_ylabel("vertical load W (N)")
    ax.set_title("Load against deflection, Models 1-5 (a = 0.2·s m, b = 0.3·s m, L0 = 0.24·s m, "
                 "k_s = 1e5 N/m), through the FMU (Figure 7)", fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2, loc="upper left")
    fig.tight_layout()
    _save_compact(fig, path.with_name(FMU_FIGURE))
    return _save(fig, path)


def fig4_ks(session, path):
    """W against x for k_s = 0.6-1.4 k_s0, Model 1; k_s tuned between steps."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(13, 6), sharey=True)
    colors = plt.cm.plasma(np.linspace(0.0, 0.85, len(KS_FACTORS)))
    caps = {}
    for ax, law in zip(axes, LAWS):
        g = session.gear(model_params(0.5), law=law)
        for f, c in zip(KS_FACTORS, colors):
            g.set_k_s(f * NOMINAL["k_s"])
            sw = g.sweep()
            caps[(law, f)] = (g.capacity, g.unloaded["stiffness"])
            ax.plot(sw["deflection"] * 1e3, sw["verticalLoad"], color=c, lw=1.8,
                    label=f"k_s = {f:g} k_s0 = {f * NOMINAL['k_s']:.0f} N/m")
            ax.plot(g.peak["deflection"] * 1e3, g.capacity, "x", color=c, ms=10, mew=2)
        g.set_k_s(NOMINAL["k_s"])
        ax.plot([], [], "kx", ms=10, mew=2, label="capacity (snap-through)")
        ax.axhline(W40, color="tab:red", lw=1.2, label=f"40 kg: W = {W40:.1f} N")
        ax.set_title(f"({'ab'[law - 1]}) {LAWS[law]}")
        ax.set_xlabel("deflection x from the unloaded state (mm)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9, loc="upper left")
    axes[0].set_ylabel("vertical load W (N)")
    fig.suptitle("Load against deflection of Model 1 (a = 0.1 m, b = 0.15 m, L0 = 0.12 m) for "
                 "k_s = 0.6-1.4 k_s0, k_s tuned between steps of one FMU instance (Figure 8)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path), caps


def fig5_stiffness(session, path, fitted_slope):
    """Tangent stiffness against deflection, nominal gear, both laws."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(11, 6.5))
    for law, color in ((1, "tab:blue"), (2, "tab:orange")):
        g = session.gear(law=law)
        sw = g.sweep(241)
        ax.plot(sw["deflection"] * 1e3, sw["stiffness"], color=color, lw=2,
                label=f"tangent stiffness dW/dx, {LAWS[law]}")
        o = g.solve(0.0, mass=MASS)
        ax.plot(o["deflection"] * 1e3, o["stiffness"], "o", color=color, ms=8,
                label=f"40 kg equilibrium, {LAWS[law]}: {o['stiffness']:.0f} N/m")
        ax.plot(g.peak["deflection"] * 1e3, g.peak["stiffness"], "x", color=color, ms=11, mew=2,
                label=f"snap-through, {LAWS[law]}: capacity {g.capacity:.1f} N")
    ax.axhline(PRINTED_TABLE3[3][0], color="0.3", ls=":", lw=1.5,
               label=f"paper's Table 3 slope {PRINTED_TABLE3[3][0]} N/m")
    ax.axhline(fitted_slope, color="0.3", ls="-.", lw=1.2,
               label=f"our Table 3 slope, eq. 8 fit 120°-141°: {fitted_slope:.1f} N/m")
    ax.set_xlabel("deflection x from the unloaded state (mm)")
    ax.set_ylabel("tangent stiffness $k_t$ = dW/dx (N/m)")
    ax.set_title("Softening of the nominal gear: stiffness output of the FMU from no load to the "
                 "capacity", fontsize=10)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


FIGURES = ("fig1_linkage.png", "fig2_angles.png", "fig3_load_deflection.png", "fig4_ks.png",
           "fig5_stiffness.png")


# --------------------------------------------------------------------------
# docs/validation.md


def _rel(ours, printed):
    return (ours - printed) / printed


def _half_unit(text):
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def _versions():
    import fmpy
    import matplotlib

    return f"fmpy {fmpy.__version__}, numpy {np.__version__}, matplotlib {matplotlib.__version__}"


def validation_markdown(r):
    n = r["nominal"]
    t3, t4 = r["table3"], r["table4"]
    L = []
    add = L.append
    add("# Validation: the seed paper reproduced from the FMU\n")
    add("Generated by `scripts/report` (do not edit by hand): every equilibrium below comes from the "
        f"packaged FMU `{FMU_REL}` driven through fmpy's `FMU2Slave` ({_versions()}; "
        f"{r['steps']} `doStep` calls). Each step solves the equilibrium for the current inputs; the "
        "report sets `mass = 0` and `load = W`, so `W` is the total vertical load. Configurations at a "
        "prescribed β are found by a bracketed Newton iteration on the load that uses the FMU's own "
        "`stiffness` output and the secant of its `deflection`/`beta` outputs "
        f"({r['beta_solves'][0]} such solves, largest |β − target| {r['beta_solves'][1]:.1e} rad). Two things are not FMU outputs and come from the closed forms of "
        "[docs/model.md](model.md), evaluated with the parameters read back from the FMU: the joint positions A-F "
        "(from the FMU's `alpha` output), and configurations beyond the snap-through (β = 150°, 160°), "
        "which no load reaches; those are labelled *geometric*.\n")
    add("Paper: Son, Adipta & Bur, *Analysis of the static behavior of a new landing gear model based "
        "on a four-bar linkage mechanism*, Int. J. Technology 10(8), 2019. Its figures are lost; we "
        "redraw them from the captions.\n")

    add("## Nominal gear (Table 1: a = 0.2 m, b = 0.3 m, L0 = 0.24 m, k_s = 1e5 N/m)\n")
    add("| state | law | W (N) | β (deg) | α (deg) | θ3 (deg) | height (m) | deflection (mm) | "
        "spring L (m) | spring force (N) | k_t (N/m) |")
    add("|---|---|---|---|---|---|---|---|---|---|---|")
    for state in ("unloaded", "40 kg", "peak"):
        for law in LAWS:
            o = n[law][state]
            name = {"peak": "snap-through (W = capacity)"}.get(state, state)
            add(f"| {name} | {LAWS[law]} | {o['verticalLoad']:.2f} | {deg(o['beta']):.4f} | "
                f"{deg(o['alpha']):.4f} | {deg(o['theta3']):.4f} | {o['height']:.6f} | "
                f"{o['deflection'] * 1e3:.3f} | {o['springLength']:.6f} | {o['springForce']:.2f} | "
                f"{o['stiffness']:.1f} |")
    c1, c2 = n[1]["peak"]["verticalLoad"], n[2]["peak"]["verticalLoad"]
    add("")
    add(f"- Unloaded β0 = {deg(n[1]['unloaded']['beta']):.4f}° and snap-through β = "
        f"{deg(n[1]['peak']['beta']):.4f}° are the same under both laws (for b = 1.5 a), as physics.md "
        f"says (β0 ≈ 112.52°, β_peak ≈ 141.66°). The capacity is {c1:.2f} N (exact) and {c2:.2f} N "
        f"(eq. 8), ratio {c2 / c1:.12f}.")
    add(f"- The 40 kg gear (W = {W40:.1f} N) deflects {n[1]['40 kg']['deflection'] * 1e3:.3f} mm under "
        f"the exact law and {n[2]['40 kg']['deflection'] * 1e3:.3f} mm under eq. 8: "
        f"{W40 / c1 * 100:.1f} % and {W40 / c2 * 100:.1f} % of the capacity.")
    add(f"- At no load the FMU's stiffness is {n[1]['unloaded']['stiffness']:.4f} N/m (exact) and "
        f"{n[2]['unloaded']['stiffness']:.4f} N/m (eq. 8); k_s (dL/dx)^2 with dL/dx = a sin α0 / L0 is "
        f"{n[1]['k_t0 formula']:.4f} N/m, i.e. the exact law's value only (see the physics.md notes).\n")

    add("## Table 4: static deflection (reproduces, to the printed rounding)\n")
    add("\"X_m maximum\" is X_m at β = 120°, reached through the FMU (paper's law, `height` = X_m; the "
        "exact law's `height` = |EF| agrees to the digits shown for b = 1.5 a). \"Static deflection\" is "
        "X_m(120°) − X_m(160°), with X_m(160°) geometric: β = 160° lies beyond the snap-through, so the "
        "FMU refuses it (the report checks that the load solve raises). It is a stroke, not an "
        "equilibrium.\n")
    add("| model | s | W at 120° (N, eq. 8) | X_m max printed | X_m max ours (FMU) | rel. diff | "
        "X_m(160°) geometric | deflection printed | deflection ours | rel. diff | within rounding |")
    add("|---|---|---|---|---|---|---|---|---|---|---|")
    worst4 = 0.0
    for i, row in t4.items():
        pm, pd = PRINTED_TABLE4[i]
        rm, rd = _rel(row["xm_max"], float(pm)), _rel(row["deflection"], float(pd))
        worst4 = max(worst4, abs(rm), abs(rd))
        ok = (abs(row["xm_max"] - float(pm)) <= _half_unit(pm)
              and abs(row["deflection"] - float(pd)) <= _half_unit(pd))
        add(f"| {i} | {row['s']:g} | {row['load120']:.3f} | {pm} | {row['xm_max']:.6f} | {rm:+.2e} | "
            f"{row['xm160']:.6f} | {pd} | {row['deflection']:.6f} | {rd:+.2e} | {'yes' if ok else 'NO'} |")
    e4 = max(max(abs(row["xm_max"] / row["xm_max_exact"] - 1), abs(row["deflection"] / row["deflection_exact"] - 1))
             for row in t4.values())
    e4h = max(abs(row["height120_law1"] / row["xm_max"] - 1) for row in t4.values())
    add("")
    add("Every printed value is our value rounded to the printed digits. The exact values are "
        "X_m(120°) = 3a sin 60° = 0.519615·s m and X_m(120°) − X_m(160°) = 3a (sin 60° − sin 20°) = "
        "0.3144032·s m (physics.md's \"0.3144·s\"); the FMU route matches them to "
        f"{e4:.1e} relative, and the two laws' heights at 120° agree to {e4h:.1e}.\n")
    add(f"The issue asked for 5e-4 relative agreement with the printed values. That is not reachable by "
        f"any model: the printed values carry 2-3 significant digits and their rounding alone exceeds "
        f"5e-4 (the largest of our relative differences above is {worst4:.2e}; e.g. 0.314 printed vs "
        f"0.314403 exact is 1.28e-3, 0.52 vs 0.519615 is 7.4e-4). The honest criterion is half a unit of "
        f"the last printed digit, which every entry meets; the tests check that and the exact closed "
        f"form to 1e-9.\n")

    add("## Table 3: linear spring equations (structure reproduces, numbers do not)\n")
    r3 = t3[(2, 3)]
    add(f"Fit used here: the paper's load law (eq. 8, forceLaw = 2); deflection measured from β = 120° "
        f"(x = h(120°) − h, the closest reading of physics.md); least-squares line W = k x + c through the "
        f"{r3['n']} FMU equilibria at β = 120°, 121°, …, 141°, i.e. the paper's 120°-150° range on a 1° "
        f"grid cut at the last point the FMU can reach below the snap-through (β_peak = "
        f"{deg(r3['beta_peak']):.4f}°). The exact law's fit is listed too (exactly twice).\n")
    add("| model | s | printed k (N/m) | printed c (N) | ours k, eq. 8 | ours c, eq. 8 | c / s | "
        "rel. diff k | rel. diff c | ours k, exact | ours c, exact | k_t at no load, eq. 8 |")
    add("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for i, s in enumerate(SCALES, start=1):
        pk, pc = PRINTED_TABLE3[i]
        a2, a1 = t3[(2, i)], t3[(1, i)]
        add(f"| {i} | {s:g} | {pk} | {pc} | {a2['slope']:.2f} | {a2['intercept']:.2f} | "
            f"{a2['intercept'] / s:.2f} | {_rel(a2['slope'], pk):+.3f} | {_rel(a2['intercept'], pc):+.3f} | "
            f"{a1['slope']:.2f} | {a1['intercept']:.2f} | {a2['k_t0']:.2f} |")
    sl = [t3[(2, i)]["slope"] for i in range(1, 6)]
    cs = [t3[(2, i)]["intercept"] / s for i, s in enumerate(SCALES, start=1)]
    su = t3[(2, 3)]
    add("")
    add(f"- **Structure, exact.** The whole gear scales with s (a, b, L0; the load scales with s at "
        f"equal angles, the deflection too), so the slope is the same for every model and the intercept "
        f"is proportional to s, as in the printed table. Through the FMU the five slopes agree to "
        f"{(max(sl) - min(sl)) / np.mean(sl):.1e} relative and c/s to "
        f"{(max(cs) - min(cs)) / np.mean(cs):.1e}. The printed intercepts are also exactly "
        f"proportional (284.86 = 569.72 / 2, 854.57 ≈ 1.5 × 569.72).")
    add(f"- **Numbers, not reproduced.** Ours: k = {su['slope']:.2f} N/m, c = {su['intercept']:.2f}·s N "
        f"(eq. 8); printed: 3425.8 N/m and 569.72·s N ({_rel(su['slope'], 3425.8):+.0%} and "
        f"{_rel(su['intercept'], 569.72):+.0%}). Measuring x from the unloaded state instead (the FMU's "
        f"`deflection` output) keeps the slope and gives c = {su['intercept_unloaded']:.2f}·s N.")
    pk, pc = r["physics_md"]
    add(f"- physics.md's closest reading fits over the full 120°-150° range, which needs the "
        f"configurations from 141.66° to 150° that no load reaches; evaluated geometrically (closed "
        f"form of eq. 8 with the FMU's parameters, 31 points at 1° steps) it gives k = {pk:.2f} N/m and "
        f"c = {pc:.2f}·s N, physics.md's 3643 and 1171·s. That fit depends on the sampling "
        f"(a 0.1° grid gives {r['physics_md_fine'][0]:.1f} N/m and {r['physics_md_fine'][1]:.1f}·s N), "
        f"and it uses the unstable falling branch past the peak, which the paper's static analysis "
        f"cannot have produced as equilibria.")
    add(f"- No reading we tried gives the printed numbers. A slope as low as the printed one needs the "
        f"falling branch beyond the snap-through in the fit, as physics.md's reading has (3643 N/m, still "
        f"{_rel(pk, 3425.8):+.1%} off, intercept {_rel(pc, 569.72):+.0%} off). On the reachable branch the "
        f"gear is much stiffer: {t3[(2, 3)]['k_t0']:.1f} N/m tangent stiffness with no load under eq. 8 "
        f"({t3[(1, 3)]['k_t0']:.1f} N/m exact; the same for every model: the paper's linear region), and "
        f"the secant from no load to the eq. 8 capacity ({t3[(2, 3)]['capacity']:.1f} N at "
        f"{n[2]['peak']['deflection'] * 1e3:.1f} mm) is "
        f"{n[2]['peak']['verticalLoad'] / n[2]['peak']['deflection']:.0f} N/m. We report the structure "
        f"and do not fit the printed values.\n")

    add("## The factor one half of eq. 8\n")
    add("Eq. 8's bracket simplifies exactly to a sin α / (2L), so W = k_s (L − L0) a sin α / (2L); virtual "
        "work gives W = T dL/d(−h) = T a sin α / L for b = 1.5 a. The FMU's two laws at the same β:\n")
    add("| β (deg) | W exact (N) | W eq. 8 (N) | ratio |")
    add("|---|---|---|---|")
    for b, (w1, w2, q) in r["law_ratio"].items():
        add(f"| {b:g} | {w1:.4f} | {w2:.4f} | {q:.12f} |")
    e = r["energy"]
    add("")
    add(f"Energy settles which is right, again from FMU outputs only: the work of the load from no load "
        f"to the capacity, ∫ W dx over a 401-point sweep (cubic Hermite rule with the FMU's stiffness "
        f"output), against the spring energy k_s (L − L0)² / 2 at the snap-through: ratio "
        f"{e[1]['ratio']:.9f} for the exact law ({e[1]['work']:.4f} J vs {e[1]['energy']:.4f} J) and "
        f"{e[2]['ratio']:.9f} for eq. 8. Eq. 8 lets the spring store twice the work the load does. The "
        f"slip, as physics.md reads it: eq. 8 resolves the spring force along link DE as if DE were a two-force "
        f"member, but DE carries the load at E and pivots at C (its joint with BC) as well as D: a "
        f"three-force member, whose force at D is not along DE.\n")

    add("## Kinematics checked against the FMU's outputs\n")
    add("Joints from the FMU's `alpha` output with physics.md's formulas (C at the origin, "
        "e = (cos α, sin α), D = −(a/2)e, E = (a/2)e, B = b(cos α, −sin α), A = B + D, F = B − a e), "
        f"over the {r['n_checked']} FMU configurations of Figures 1 and 2 (both laws):\n")
    add("| check | largest abs. difference |")
    add("|---|---|")
    for k, v in r["kinematics"].items():
        add(f"| {k.replace('|', chr(92) + '|')} | {v:.1e} |")
    add("")

    add("## Models with L0 kept at 0.24 m\n")
    add("Table 3 only makes sense with L0 scaled too (0.24·s m). With L0 = 0.24 m for every model, the FMU "
        "refuses the models without an unloaded state (b − a/2 ≤ L0 ≤ b + a/2 fails):\n")
    add("| model | a (m) | b (m) | FMU | message |")
    add("|---|---|---|---|---|")
    for i, (ok, msgs) in r["fixed_l0"].items():
        s = SCALES[i - 1]
        msg = "; ".join(m.replace("|", "\\|") for m in msgs) if msgs else ""
        add(f"| {i} | {0.2 * s:g} | {0.3 * s:g} | {'accepted' if ok else 'refused'} | {msg} |")
    add("")

    add("## Figures\n")
    k_caps = r["ks_caps"]
    q1 = [k_caps[(1, f)][0] / f for f in KS_FACTORS]
    q2 = [k_caps[(2, f)][0] / f for f in KS_FACTORS]
    k1 = [k_caps[(1, f)][1] / f for f in KS_FACTORS]
    k2 = [k_caps[(2, f)][1] / f for f in KS_FACTORS]
    add("![linkage](figures/fig1_linkage.png)\n")
    add("**Figure 1** (paper's Figure 5). The nominal linkage, drawn with the wheel pin F on the ground: "
        f"unloaded (β0 = {deg(n[1]['unloaded']['beta']):.2f}°), β = 120° and 135° (reached by a load through "
        f"the FMU), the snap-through (W = capacity, β = {deg(n[1]['peak']['beta']):.2f}°) and β = 150°, "
        "dashed: geometric, beyond the snap-through, not reachable by any load. Titles give the load "
        "under each law. E stays above F (b = 1.5 a).\n")
    add("![angles](figures/fig2_angles.png)\n")
    add("**Figure 2** (paper's Figure 6). α and β against the spring inclination θ3 over β = 120°-160°: FMU "
        "equilibria on a 1° grid up to 141° plus the snap-through, on the eq. 5 curve; the rest of the "
        "curve (dashed, shaded) is geometric, beyond the snap-through. Loading lowers α and θ3 and "
        "raises β, as the paper says.\n")
    add("![load-deflection](figures/fig3_load_deflection.png)\n")
    add("**Figure 3** (paper's Figure 7). Load against deflection (from the unloaded state) for Models 1-5, "
        "exact law solid, eq. 8 dashed, each up to its capacity (marked). Every curve is stiff at "
        "first and softens to zero stiffness at the capacity; larger models deflect more under the "
        "same load (red line: 40 kg) while their initial stiffness is the same, the paper's conclusion. "
        "The capacities scale with s.\n")
    add("![k_s](figures/fig4_ks.png)\n")
    add("**Figure 4** (paper's Figure 8). Model 1 with k_s = 0.6-1.4 k_s0, k_s tuned between steps of one FMU "
        f"instance. The curves are one shape scaled in load: capacity × k_s0/k_s = {np.mean(q1):.4f} N (exact) "
        f"and {np.mean(q2):.4f} N (eq. 8) for all five k_s (spread "
        f"{max((max(v) - min(v)) / np.mean(v) for v in (q1, q2)):.0e}), and the no-load stiffness "
        f"× k_s0/k_s = {np.mean(k1):.2f} N/m (exact) and {np.mean(k2):.2f} N/m (eq. 8) (spread "
        f"{max((max(v) - min(v)) / np.mean(v) for v in (k1, k2)):.0e}): every load and stiffness is linear in k_s. Larger k_s, stiffer gear, as the paper "
        f"says; k_s = 1.2 k_s0 under eq. 8 gives the same curve as 0.6 k_s0 under the exact law.\n")
    add("![stiffness](figures/fig5_stiffness.png)\n")
    add("**Figure 5**. The FMU's tangent stiffness dW/dx of the nominal gear against deflection: highest "
        f"with no load ({n[1]['unloaded']['stiffness']:.0f} N/m exact, "
        f"{n[2]['unloaded']['stiffness']:.0f} N/m eq. 8), falling to zero at the capacity: the softening "
        "(high static, low dynamic stiffness) the paper concludes. Lines: the printed Table 3 slope and "
        "ours.\n")

    add("## Notes on physics.md\n")
    add("physics.md is the team's reading of the paper that the model was built against (a design "
        "document outside this repository); [docs/model.md](model.md) is the model as built. Where "
        "the FMU and physics.md disagree:\n")
    add("- \"Both laws ... share the same unloaded state and the same snap-through angle\" holds only for "
        f"b = 1.5 a (the paper's proportions). For other b the exact law is W = T h / (3L) with "
        f"h = |EF| ≠ K sin α, so the peaks differ. Through the FMU (k_s = 1e5 N/m):")
    for row in r["other"]:
        p = row["params"]
        (c1_, b01, bp1), (c2_, b02, bp2) = row[1], row[2]
        same = f"{deg(b01):.4f}° for both" if b01 == b02 else f"{deg(b01):.4f}° vs {deg(b02):.4f}°"
        add(f"  - a = {p['a']:g} m, b = {p['b']:g} m, L0 = {p['L0']:g} m: snap-through at β = {deg(bp1):.4f}° "
            f"(exact) vs {deg(bp2):.4f}° (eq. 8), capacities {c1_:.1f} N vs {c2_:.1f} N (ratio "
            f"{c2_ / c1_:.4f}, not 1/2); β0 = {same}.")
    add(f"- \"At the unloaded state [k_t] is k_s (dL/dx)²\" is the exact law's value "
        f"({n[1]['unloaded']['stiffness']:.4f} N/m for the nominal gear); under eq. 8 it is half of it "
        f"({n[2]['unloaded']['stiffness']:.4f} N/m), since eq. 8 is T · (dL/dx) / 2.")
    add(f"- \"slope 3643 N/m and intercept 1171·s N\" is a fit on a 1° grid (31 points) over 120°-150° "
        f"through unreachable configurations; it moves with the grid ({r['physics_md_fine'][0]:.1f} N/m, "
        f"{r['physics_md_fine'][1]:.1f}·s N on a 0.1° grid). Restricted to the reachable 120°-141° it is "
        f"{su['slope']:.1f} N/m and {su['intercept']:.1f}·s N.")
    add("- Everything else we checked holds: β0, β_peak, the capacity, the factor one half, eq. 2-6 "
        "(including eq. 4's θ4 being the angle DBC), the Table 4 values, and that Models 1, 4 and 5 "
        "have no unloaded state with L0 = 0.24 m.")
    return "\n".join(L) + "\n"


# --------------------------------------------------------------------------


def generate(docs_dir=REPO / "docs", fmu_path=FMU_PATH, progress=print):
    """Writes docs_dir/figures/*.png and docs_dir/validation.md; returns the
    numbers behind them."""
    docs_dir = Path(docs_dir)
    figs = docs_dir / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    r = {}
    with Session(fmu_path) as session:
        r["nominal"] = nominal_states(session)
        r["table4"] = table4(session)
        r["table3"] = table3(session)
        r["physics_md"] = physics_md_reading(session)
        r["physics_md_fine"] = physics_md_reading(session, tuple(np.round(np.arange(120, 150.05, 0.1), 1)))
        r["law_ratio"] = law_ratio(session)
        r["energy"] = energy_check(session)
        r["other"] = other_proportions(session)
        r["fixed_l0"] = fixed_l0_models(session)

        _, c1 = fig1_linkage(session, figs / FIGURES[0])
        progress(f"report: figure 1/5 {FIGURES[0]}: linkage at beta0, 120, 135, snap-through, 150 deg")
        _, c2 = fig2_angles(session, figs / FIGURES[1])
        progress(f"report: figure 2/5 {FIGURES[1]}: alpha and beta against theta3, 120-160 deg")
        fig3_load_deflection(session, figs / FIGURES[2])
        progress(f"report: figure 3/5 {FIGURES[2]}: load-deflection of Models 1-5, both laws")
        _, r["ks_caps"] = fig4_ks(session, figs / FIGURES[3])
        progress(f"report: figure 4/5 {FIGURES[3]}: load-deflection of Model 1 for k_s = 0.6-1.4 k_s0")
        fig5_stiffness(session, figs / FIGURES[4], r["table3"][(2, 3)]["slope"])
        progress(f"report: figure 5/5 {FIGURES[4]}: tangent stiffness of the nominal gear")

        checks = c1 + c2
        r["n_checked"] = len(checks)
        keys = sorted({k for c in checks for k in c})
        r["kinematics"] = {k: max(abs(c[k]) for c in checks if k in c) for k in keys}
        r["steps"] = session.total_steps
        r["beta_solves"] = session.beta_solves
        errors = session.log.at_least(FMI2_ERROR)
        r["fmu_errors"] = errors
        r["fmu_warnings"] = [m for m in session.log.records if m[1] == FMI2_WARNING]
    (docs_dir / "validation.md").write_text(validation_markdown(r))
    progress(f"report: {docs_dir.name}/validation.md: Tables 3 and 4, nominal states, checks")
    # the only errors expected are the refused fixed-L0 models, the only
    # warnings those of the loads exactly at a capacity
    unexpected = [m for m in r["fmu_warnings"] if "at or above the capacity" not in m[3]]
    if any("L0" not in m[3] for m in errors) or unexpected:
        raise RuntimeError(f"unexpected FMU messages: {errors + unexpected}")
    return r


def main(argv):
    docs = Path(argv[1]) if len(argv) > 1 else REPO / "docs"
    try:
        generate(docs)
    except FileNotFoundError as e:
        print(f"report: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
