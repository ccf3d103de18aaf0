#!/usr/bin/env python3
"""Property-based soak test of `mfrod solve` (docs/reliability.md, "Soak test").

Generates random VALID models (the rules of docs/model-format.md, the README's key table and
src/model/model.c), solves each with the real program, `mfrod solve MODEL -o DIR --quiet [--json]`,
and checks properties that hold for every model:

  * the exit status is 0 or 2 (1 only for a model the generator got wrong: reported apart, or
    as a finding when mfrod refuses what the contract calls valid); never a signal, a sanitizer
    report or a timeout;
  * no NaN or infinity in result.json, the step CSVs or standard output;
  * exit 0: converged true, every step listed in order, the support reactions balance the applied
    loads at every step, reactions vanish in free directions, held points sit at their positions,
    node and sample counts match, the CSVs agree with result.json;
  * exit 2: converged false, a failure record {stage, step, load_factor, reason} with a reason,
    and exactly the converged steps before it listed (every step, the last one unstable, when the
    kind is unstable_equilibrium);
  * --json prints the result document and nothing else;
  * determinism: a re-run of a sample of the models gives a byte-identical result.json.

Every model has its own random stream, seeded by "SEED-INDEX", so one model is reproduced by
`soak.py --seed SEED --index INDEX`. Failing models are written to --keep DIR with a header saying
what went wrong. python3 standard library only.
"""
import argparse
import concurrent.futures
import copy
import hashlib
import json
import math
import os
import random
import re
import shutil
import resource
import signal
import subprocess
import sys
import tempfile
import threading
import time

INF = float("inf")

# ---- YAML writer -----------------------------------------------------------------------------


def ynum(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if v == INF:
        return ".inf"
    if v == -INF:
        return "-.inf"
    r = repr(float(v))
    return r


def yflow(v):
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, yflow(x)) for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(yflow(x) for x in v) + "]"
    if isinstance(v, str):
        return json.dumps(v)
    return ynum(v)


def to_yaml(model):
    out = []
    for key, val in model.items():
        if key.startswith("_"):
            continue
        if key == "title":
            out.append("title: %s" % json.dumps(val))
        elif isinstance(val, dict):
            out.append("%s:" % key)
            for k, x in val.items():
                if isinstance(x, dict) and key == "ends" and not x:
                    out.append("  %s: {}" % k)
                elif isinstance(x, dict) and key == "ends":
                    out.append("  %s:" % k)
                    for kk, xx in x.items():
                        out.append("    %s: %s" % (kk, yflow(xx)))
                else:
                    out.append("  %s: %s" % (k, yflow(x)))
        elif isinstance(val, list):
            out.append("%s:" % key)
            for item in val:
                out.append("  - %s" % yflow(item))
        else:
            out.append("%s: %s" % (key, yflow(val)))
    return "\n".join(out) + "\n"


# ---- vector helpers --------------------------------------------------------------------------


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def mul(a, c):
    return [x * c for x in a]


def lerp(a, b, t):
    if t >= 1.0:
        return copy.deepcopy(b)
    if isinstance(a, list):
        return [x + t * (y - x) for x, y in zip(a, b)]
    return a + t * (b - a)


AXES = "xyz"

# ---- the generator ---------------------------------------------------------------------------


class Gen:
    """Draws one random valid model. The model is a dict written as YAML; `meta` keeps what the
    checks need to know (planar, seabed, friction, the test functions)."""

    def __init__(self, rng):
        self.r = rng

    def logu(self, lo, hi):
        return 10.0 ** self.r.uniform(lo, hi)

    def chance(self, p):
        return self.r.random() < p

    def rvec(self, scale, planar):
        """A random vector of length `scale` (in the x-z plane when planar)."""
        r = self.r
        while True:
            v = [r.gauss(0, 1), 0.0 if planar else r.gauss(0, 1), r.gauss(0, 1)]
            n = norm(v)
            if n > 1e-3:
                return [x * scale / n for x in v]

    def unit_dir(self, planar, elevation=None):
        r = self.r
        el = math.radians(r.uniform(-70, 70) if elevation is None else elevation)
        az = 0.0 if planar else math.radians(r.uniform(-60, 60))
        return [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)]

    def model(self):
        r = self.r
        kind = r.choices(
            ["catenary", "riser", "cantilever", "column", "mooring", "snag", "free"],
            weights=[26, 12, 12, 8, 18, 8, 16])[0]
        self.kind = kind
        self.planar = self.chance(0.55)
        L = self.logu(-2, 4)
        w0 = self.logu(-3, 4)  # a force per length scale
        self.L, self.w0 = L, w0
        m = {}
        if self.chance(0.3):
            m["title"] = "soak %s" % kind
        rod = {"length": L}
        # EI over many decades, 0 for a cable.
        if kind in ("cantilever", "column"):
            EI = w0 * L ** 3 * self.logu(-3, 1)
        elif self.chance(0.35):
            EI = 0.0
        else:
            EI = w0 * L ** 3 * self.logu(-7, 1)
        if EI > 0 or self.chance(0.7):
            rod["EI"] = EI
        # EA: strain w0 L / EA over 1e-10 .. 0.1, or inextensible.
        if kind not in ("column",) and self.chance(0.14):
            EA = INF
        else:
            EA = w0 * L * self.logu(1, 10)
        rod["EA"] = EA
        self.EA = EA
        if self.chance(0.2):
            rod["stretch_law"] = "garrett"
        elif self.chance(0.1):
            rod["stretch_law"] = "hooke"
        m["rod"] = rod
        self.seabed = None
        getattr(self, "gen_" + kind)(m)
        self.extras(m)
        self.discretization(m)
        self.analysis(m)
        self.stages(m)
        self.output(m)
        planar = self.is_planar(m)
        m["_meta"] = {"kind": kind, "planar": planar}
        return m

    # -- scenarios ------------------------------------------------------------------------------

    def chord_factor(self):
        """The chord between two held points as a fraction of the length between them."""
        r = self.r
        if math.isinf(self.EA):
            u = r.random()
            if u < 0.3:
                return 1.0 - self.logu(-6, -3)  # near the inextensible limit
            return r.uniform(0.3, 0.999)
        u = r.random()
        if u < 0.6:
            return r.uniform(0.3, 0.999)  # slack
        if u < 0.85:
            return 1.0 - self.logu(-6, -3)  # nearly taut
        strain = self.w0 * self.L / self.EA
        return 1.0 + min(0.05, strain * r.uniform(0.1, 3.0))  # stretched beyond its length

    def weight(self, m, p=0.85):
        if self.chance(p):
            m["rod"]["weight"] = self.w0 * (1.0 if self.chance(0.9) else -self.r.uniform(0.1, 1))
        elif self.chance(0.3):
            m["rod"]["weight"] = 0.0

    def gen_catenary(self, m):
        L = self.L
        f = self.chord_factor()
        d = self.unit_dir(self.planar)
        x0 = self.rvec(L * self.logu(-3, 0), self.planar) if self.chance(0.3) else [0.0, 0.0, 0.0]
        end = add(x0, mul(d, f * L))
        m["ends"] = {"start": {"position": x0}, "end": {"position": end}}
        if self.chance(0.3):
            m["ends"]["start"]["fixed"] = "xyz"
        self.weight(m)
        # Some catenaries have a partially held end, loaded in its free direction.
        if self.chance(0.15):
            free = self.r.choice(["x", "z"] + ([] if self.planar else ["y"]))
            held = "".join(a for a in "xyz" if a != free)
            m["ends"]["end"]["fixed"] = held
            fv = [0.0, 0.0, 0.0]
            i = AXES.index(free)
            fv[i] = self.w0 * L * self.r.uniform(-0.5, 2.0)
            m["ends"]["end"]["force"] = fv
        if self.chance(0.15) and self.rod_EI(m) > 0:
            m["ends"]["start"]["tangent"] = [round(x, 6) for x in d]

    def rod_EI(self, m):
        return m["rod"].get("EI", 0.0)

    def gen_riser(self, m):
        L = self.L
        top = [0.0, 0.0, L * self.r.uniform(0.2, 1.5)]
        m["ends"] = {"start": {"position": top}, "end": {}}
        self.weight(m, 0.9)
        if self.chance(0.4) and self.rod_EI(m) > 0:
            m["ends"]["start"]["tangent"] = self.unit_dir(self.planar, self.r.uniform(-90, -30))
        if self.chance(0.6) or m["rod"].get("weight", 0) <= 0 or self.rod_EI(m) == 0:
            # a bottom weight or a pull, mostly downward
            m["ends"]["end"]["force"] = add(
                [0.0, 0.0, -self.w0 * L * self.r.uniform(0.05, 2)],
                self.rvec(self.w0 * L * self.r.uniform(0, 0.3), self.planar))
        if self.chance(0.2):
            # a riser whose foot is held in z only (a slider) or its position given as a guide
            m["ends"]["end"]["position"] = [L * 0.1, 0.0, top[2] - L * 0.9]
            m["ends"]["end"]["fixed"] = "none"

    def gen_cantilever(self, m):
        L = self.L
        EI = self.rod_EI(m)
        m["ends"] = {"start": {"position": [0.0, 0.0, 0.0],
                               "tangent": self.unit_dir(self.planar, self.r.uniform(-30, 30))},
                     "end": {}}
        P = EI / L ** 2 * self.logu(-2, 1)
        m["ends"]["end"]["force"] = self.rvec(P, self.planar)
        self.weight(m, 0.3)
        if "weight" in m["rod"]:
            m["rod"]["weight"] = EI / L ** 3 * self.logu(-2, 1)

    def gen_column(self, m):
        L = self.L
        EI = m["rod"]["EI"]
        Pcr = math.pi ** 2 * EI / L ** 2
        ratio = self.r.uniform(0.2, 3.0)
        m["ends"] = {"start": {"position": [0.0, 0.0, 0.0]},
                     "end": {"position": [L, 0.0, 0.0],
                             "fixed": "z" if self.planar else "yz",
                             "force": [-ratio * Pcr, 0.0, 0.0]}}
        # an imperfection to pick the buckled branch
        m["point_loads"] = [{"s": L * self.r.uniform(0.3, 0.7),
                             "force": self.rvec(Pcr * self.logu(-4, -1), self.planar)}]

    def seabed_stiffness(self, w):
        # penetration w/k over 1e-7 .. 1e-3 of the length
        return w / (self.L * self.logu(-7, -3))

    def gen_mooring(self, m):
        L = self.L
        self.weight(m, 1.0)
        w = abs(m["rod"]["weight"])
        m["rod"]["weight"] = w
        # A laid line needs L < X + H: with more slack than that, the chain would have to fold on a
        # frictionless seabed at zero tension (no unique equilibrium). Between L - H and the
        # chord's limit sqrt(L^2 - H^2), near either end now and then.
        H = L * self.r.uniform(0.05, 0.6)
        lo, hi = L - H, math.sqrt(L ** 2 - H ** 2)
        u = self.r.choice([self.r.uniform(0.05, 0.95), self.r.uniform(0.01, 0.05),
                           self.r.uniform(0.95, 0.995)])
        X = lo + u * (hi - lo)
        y = 0.0 if self.planar else X * self.r.uniform(-0.3, 0.3)
        m["ends"] = {"start": {"position": [0.0, 0.0, 0.0]}, "end": {"position": [X, y, H]}}
        sb = {"z": 0.0}
        if self.chance(0.8):
            sb["stiffness"] = self.seabed_stiffness(w)
        if self.chance(0.45):
            sb["friction"] = self.r.uniform(0.05, 1.0)
        m["seabed"] = sb
        self.seabed = sb

    def gen_snag(self, m):
        L = self.L
        self.weight(m, 1.0)
        w = abs(m["rod"]["weight"])
        m["rod"]["weight"] = w
        span = L * self.r.uniform(0.85, 0.995)
        if math.isinf(self.EA):
            span = min(span, 0.98 * L)
        sa = L * self.r.uniform(0.35, 0.65)
        # the lift must take up the slack (two near-vertical drops of the lift at most), or the
        # laid parts would fold at zero tension
        lift = max(L * self.r.uniform(0.002, 0.05), (L - span) * self.r.uniform(0.8, 3.0))
        m["ends"] = {"start": {"position": [-span / 2, 0.0, 0.0]},
                     "end": {"position": [span / 2, 0.0, 0.0]}}
        xa = -span / 2 + span * sa / L
        ya = 0.0 if self.planar else L * self.r.uniform(-0.03, 0.03)
        m["attachments"] = [{"s": sa, "position": [xa, ya, lift]}]
        if self.chance(0.3):
            m["attachments"][0]["fixed"] = self.r.choice(["xyz", "z", "xz"])
        if self.chance(0.25):
            # a second hook further along
            sb2 = sa + L * self.r.uniform(0.12, 0.3)
            xb = -span / 2 + span * sb2 / L
            m["attachments"].append({"s": sb2, "position": [xb, ya, lift * self.r.uniform(0.3, 1.5)]})
        sb = {"z": 0.0, "stiffness": self.seabed_stiffness(w)}
        if self.chance(0.4):
            sb["friction"] = self.r.uniform(0.05, 1.0)
        m["seabed"] = sb
        self.seabed = sb

    def gen_free(self, m):
        """Random end conditions, drawn until every direction is held somewhere."""
        r = self.r
        L = self.L
        dims = "xz" if self.planar else "xyz"
        while True:
            ends = {}
            held_all = set()
            f = self.chord_factor()
            d = self.unit_dir(self.planar)
            pos = {"start": [0.0, 0.0, 0.0], "end": mul(d, f * L)}
            for name in ("start", "end"):
                e = {}
                kind = r.choice(["pin", "pin", "clamp", "partial", "free", "guide"])
                if kind in ("pin", "clamp", "partial", "guide"):
                    e["position"] = pos[name]
                if kind == "clamp":
                    e["tangent"] = self.unit_dir(self.planar)
                if kind == "partial":
                    k = r.randint(1, len(dims) - 1) if len(dims) > 1 else 1
                    held = "".join(sorted(r.sample(dims, k), key=AXES.index))
                    if not self.planar and "y" not in held and r.random() < 0.5:
                        held = "".join(sorted(held + "y", key=AXES.index))
                    e["fixed"] = held
                elif kind == "guide":
                    e["fixed"] = "none"
                held = set(e.get("fixed", "xyz" if "position" in e else ""))
                if e.get("fixed") == "none":
                    held = set()
                held_all |= held
                if len(held) < 3 and r.random() < 0.7:
                    fv = self.rvec(self.w0 * L * r.uniform(0.01, 2), self.planar)
                    for a in held:
                        fv[AXES.index(a)] = 0.0
                    e["force"] = fv
                if kind == "free" and r.random() < 0.3 and self.rod_EI(m) > 0:
                    e["tangent"] = self.unit_dir(self.planar)
                ends[name] = e
            need = set("xz" if self.planar else "xyz")
            if need <= held_all and ("position" in ends["start"] or "position" in ends["end"]):
                break
        m["ends"] = ends
        self.weight(m, 0.6)
        if self.chance(0.25):
            sb = {"z": -L * r.uniform(0.01, 1.0)}
            w = abs(m["rod"].get("weight", 0.0)) or self.w0
            if self.chance(0.7):
                sb["stiffness"] = self.seabed_stiffness(w)
            if self.chance(0.3):
                sb["friction"] = r.uniform(0.05, 1.0)
            m["seabed"] = sb
            self.seabed = sb

    # -- loads ----------------------------------------------------------------------------------

    def extras(self, m):
        r = self.r
        L = self.L
        if self.kind != "column" and self.chance(0.35):
            n = r.randint(1, 3)
            pl = m.setdefault("point_loads", [])
            for _ in range(n):
                u = r.random()
                s = 0.0 if u < 0.08 else L if u < 0.16 else L * r.random()
                pl.append({"s": s, "force": self.rvec(self.w0 * L * self.logu(-3, -0.3), self.planar)})
        if self.chance(0.3):
            if self.chance(0.5):
                m["rod"]["load"] = self.rvec(self.w0 * self.logu(-3, -0.3), self.planar)
            else:
                k = r.randint(2, 5)
                ss = sorted(r.uniform(0, L) for _ in range(k))
                if r.random() < 0.5:
                    ss[0] = 0.0
                if r.random() < 0.5:
                    ss[-1] = L
                ok = all(ss[i + 1] > ss[i] for i in range(k - 1))
                if ok:
                    vals = [self.rvec(self.w0 * self.logu(-3, -0.3), self.planar) for _ in ss]
                    m["rod"]["load"] = {"s": ss, "value": vals}
        # attachments (besides the snag's): a mid-span support on a catenary
        if self.kind == "catenary" and self.chance(0.15) and "attachments" not in m:
            a = m["ends"]["start"]["position"]
            b = m["ends"]["end"]["position"]
            t = r.uniform(0.3, 0.7)
            p = lerp(a, b, t)
            p[2] -= L * r.uniform(0.0, 0.1)
            if math.isinf(self.EA):
                # keep each span within reach: the chords to the point shorter than the spans
                if norm(sub(p, a)) > 0.99 * t * L or norm(sub(b, p)) > 0.99 * (1 - t) * L:
                    return
            m["attachments"] = [{"s": t * L, "position": p}]

    # -- discretization, analysis, output -----------------------------------------------------

    def discretization(self, m):
        r = self.r
        d = {}
        self.method = "lrpim"
        u = r.random()
        if u < 0.25:
            d["method"] = self.method = "fem"
        elif u < 0.4:
            d["method"] = self.method = "rpim"
        elif u < 0.5:
            d["method"] = "lrpim"
        u = r.random()
        if u < 0.006:
            n = 2  # lrpim and rpim then need polynomial <= 3 (2 x nodes >= polynomial + 1)
        elif u < 0.04:
            n = r.randint(3, 5)
        elif u < 0.85:
            n = r.randint(6, 81)
        else:
            n = r.randint(82, 241)
        if "attachments" in m:
            n = max(n, 11)
        if self.chance(0.2):
            pos = self.graded(n)
            if pos:
                d["positions"] = pos
        if "positions" not in d and (self.chance(0.8) or n != 21):
            d["nodes"] = n
        self.nodes = n
        mesh = self.method in ("lrpim", "rpim")
        if n == 2 and mesh:
            d["polynomial"] = r.choice([1, 2, 3])
        elif mesh and self.chance(0.04):
            d["polynomial"] = min(r.choice([2, 3, 5, 6]), 2 * n - 1)
        if mesh and self.chance(0.12):
            d["support"] = r.uniform(1.2, 3.0)
        if mesh and self.chance(0.08):
            rbf = r.choice(["mq", "gaussian", "tps", "log"])
            d["rbf"] = rbf
            if rbf == "mq":
                d["shape"] = {"alpha_c": r.uniform(0.5, 4.0), "q": r.choice([0.5, 1.5, 2.5, -0.5])}
            elif rbf == "tps":
                d["shape"] = {"q": r.choice([5.0, 7.0, 5.5])}
            elif rbf == "log":
                d["shape"] = {"q": r.choice([6.0, 5.0, 8.0])}
            else:
                d["shape"] = {"alpha_c": r.uniform(0.1, 2.0)}
        if self.chance(0.08):
            d["gauss"] = r.randint(3, 8)
        if self.method == "lrpim" and self.chance(0.05):
            d["test"] = "quartic"
        m["discretization"] = d

    def graded(self, n):
        """Node positions graded toward one or both ends (or clustered mid-span)."""
        r = self.r
        L = self.L
        how = r.choice(["cos", "start", "end", "mid"])
        g = r.uniform(1.2, 3.0)
        pts = []
        for i in range(n):
            t = i / (n - 1)
            if how == "cos":
                u = 0.5 - 0.5 * math.cos(math.pi * t)
            elif how == "start":
                u = t ** g
            elif how == "end":
                u = 1 - (1 - t) ** g
            else:
                u = t + 0.15 * math.sin(2 * math.pi * t) / math.pi
            pts.append(L * u)
        pts[0] = 0.0
        pts[-1] = L
        if any(not (pts[i + 1] > pts[i]) for i in range(n - 1)):
            return None
        return pts

    def analysis(self, m):
        r = self.r
        a = {}
        if self.chance(0.8):
            a["steps"] = r.randint(1, 10)
        if self.chance(0.2):
            a["tolerance"] = self.logu(-12, -8)
        if self.chance(0.15):
            a["max_iterations"] = r.randint(10, 60)
        ends = m["ends"]
        both = "position" in ends["start"] and "position" in ends["end"]
        if self.chance(0.2):
            a["initial"] = r.choice(["straight", "auto"] + (["catenary"] if both else []))
        if a:
            m["analysis"] = a

    def output(self, m):
        if self.chance(0.4):
            m["output"] = {"samples": self.r.choice([2, 3, 11, 51, 101, 257])}

    # -- stages ---------------------------------------------------------------------------------

    def stages(self, m):
        r = self.r
        if not self.chance(0.45):
            return
        nst = r.randint(1, 3)
        st = []
        state = numeric_state(m)
        for _ in range(nst):
            sets = {}
            options = self.stage_options(m, state)
            r.shuffle(options)
            for key, make in options[: r.randint(1, 3)]:
                v = make()
                if v is not None:
                    sets[key] = v
            if not sets:
                continue
            # apply to the state, and keep the stage only if the end state stays valid
            trial = dict(state)
            trial.update(sets)
            if not self.state_valid(m, trial):
                continue
            state = trial
            st.append({"steps": r.randint(1, 8), "set": sets})
        if st:
            m["stages"] = st

    def stage_options(self, m, state):
        r = self.r
        L = state["rod.length"]
        opts = []
        ends = m["ends"]
        for name in ("start", "end"):
            e = ends[name]
            if "position" in e:
                key = "ends.%s.position" % name
                opts.append((key, lambda key=key: add(
                    state[key], self.rvec(L * self.logu(-3, -0.7), self.planar or self.chance(0.8)))))
            if "tangent" in e:
                key = "ends.%s.tangent" % name
                opts.append((key, lambda key=key: self.turn(state[key])))
            held = set(e.get("fixed", "xyz" if "position" in e else ""))
            if e.get("fixed") == "none":
                held = set()
            if len(held) < 3:
                key = "ends.%s.force" % name

                def force(key=key, held=held):
                    fv = self.rvec(self.w0 * L * self.r.uniform(0.01, 2), self.planar)
                    for a in held:
                        fv[AXES.index(a)] = 0.0
                    return fv
                opts.append((key, force))
        # (with discretization.positions too: tests/soak/faults/01-payout-with-positions.yaml)
        if r.random() < 0.7:
            opts.append(("rod.length", lambda: L * r.uniform(0.9, 1.3)))
        if "seabed" in m:
            opts.append(("seabed.z", lambda: state["seabed.z"] + L * r.uniform(-0.05, 0.02)))
            if "stiffness" in m["seabed"] and r.random() < 0.1:
                opts.append(("seabed.stiffness", lambda: m["seabed"]["stiffness"] * self.logu(-1, 1)))
            if "friction" in m["seabed"] and r.random() < 0.1:
                opts.append(("seabed.friction", lambda: r.uniform(0.0, 1.0)))
        if not math.isinf(self.EA) and r.random() < 0.05:
            opts.append(("rod.EA", lambda: self.EA * self.logu(-0.5, 0.5)))
        for i, p in enumerate(m.get("point_loads", [])):
            opts.append(("point_loads.%d.force" % i,
                         lambda: self.rvec(self.w0 * L * self.logu(-2, 0), self.planar)))
            opts.append(("point_loads.%d.s" % i, lambda: L * r.random()))
        for i, a in enumerate(m.get("attachments", [])):
            key = "attachments.%d.position" % i
            opts.append((key, lambda key=key: add(state[key], self.rvec(
                L * self.logu(-3, -1.3), self.planar))))
        if "weight" in m["rod"] and r.random() < 0.3:
            opts.append(("rod.weight", lambda: state["rod.weight"] * r.uniform(0.5, 2.0)))
        if isinstance(m["rod"].get("load"), list) and r.random() < 0.5:
            opts.append(("rod.load", lambda: self.rvec(self.w0 * self.logu(-2, 0), self.planar)))
        if self.rod_EI(m) > 0 and r.random() < 0.1:
            opts.append(("rod.EI", lambda: state["rod.EI"] * self.logu(-1, 1)))
        return opts

    def turn(self, t):
        """A tangent turned by less than 60 degrees (its path never passes through zero)."""
        for _ in range(20):
            u = add(mul(t, 1.0 / norm(t)), self.rvec(self.r.uniform(0.05, 0.8), self.planar))
            if norm(u) > 0.5:
                return u
        return t

    def state_valid(self, m, st):
        """The end state of a stage satisfies the rules on the path too (linear in each key)."""
        L = st["rod.length"]
        smax = 0.0
        load = m["rod"].get("load")
        if isinstance(load, dict):
            smax = max(smax, max(load["s"]))
        for i in range(len(m.get("point_loads", []))):
            if st["point_loads.%d.s" % i] > L:
                return False
        for a in m.get("attachments", []):
            smax = max(smax, a["s"] * 1.25)
        if smax > L:
            return False
        if len(m.get("attachments", [])) > 0 and not attachments_ok(m, L):
            return False
        if math.isinf(self.EA) and not reach_ok(m, st):
            return False
        return True

    def is_planar(self, m):
        def has_y(v):
            return isinstance(v, list) and len(v) == 3 and v[1] != 0.0
        e = m["ends"]
        for name in ("start", "end"):
            for k in ("position", "tangent", "force"):
                if has_y(e[name].get(k)):
                    return False
        load = m["rod"].get("load")
        if isinstance(load, list) and has_y(load):
            return False
        if isinstance(load, dict) and any(has_y(v) for v in load["value"]):
            return False
        for p in m.get("point_loads", []):
            if has_y(p["force"]):
                return False
        for a in m.get("attachments", []):
            if has_y(a["position"]):
                return False
        for s in m.get("stages", []):
            for v in s["set"].values():
                if has_y(v):
                    return False
        return True


def numeric_state(m):
    """The numeric keys a stage may move, at their static values."""
    st = {"rod.length": m["rod"]["length"], "rod.weight": m["rod"].get("weight", 0.0),
          "rod.EI": m["rod"].get("EI", 0.0), "rod.EA": m["rod"]["EA"]}
    load = m["rod"].get("load")
    st["rod.load"] = load if isinstance(load, list) else None
    for name in ("start", "end"):
        e = m["ends"][name]
        if "position" in e:
            st["ends.%s.position" % name] = e["position"]
        if "tangent" in e:
            st["ends.%s.tangent" % name] = e["tangent"]
        st["ends.%s.force" % name] = e.get("force", [0.0, 0.0, 0.0])
    if "seabed" in m:
        st["seabed.z"] = m["seabed"]["z"]
        st["seabed.stiffness"] = m["seabed"].get("stiffness", 1.0e6)
        st["seabed.friction"] = m["seabed"].get("friction", 0.0)
    for i, p in enumerate(m.get("point_loads", [])):
        st["point_loads.%d.s" % i] = p["s"]
        st["point_loads.%d.force" % i] = p["force"]
    for i, a in enumerate(m.get("attachments", [])):
        st["attachments.%d.position" % i] = a["position"]
    return st


def held_set(e):
    if "fixed" in e:
        return set() if e["fixed"] == "none" else set(e["fixed"])
    return set("xyz") if "position" in e else set()


def held_points(m, st):
    """(s, position) of every point held in x, y and z, in order of s."""
    pts = []
    e = m["ends"]
    if "position" in e["start"] and held_set(e["start"]) == set("xyz"):
        pts.append((0.0, st["ends.start.position"]))
    for i, a in enumerate(m.get("attachments", [])):
        if set(a.get("fixed", "xyz")) == set("xyz"):
            pts.append((a["s"], st["attachments.%d.position" % i]))
    if "position" in e["end"] and held_set(e["end"]) == set("xyz"):
        pts.append((st["rod.length"], st["ends.end.position"]))
    return pts


def reach_ok(m, st):
    pts = held_points(m, st)
    for (s0, p0), (s1, p1) in zip(pts, pts[1:]):
        if norm(sub(p1, p0)) > (s1 - s0) * (1 - 1e-7):
            return False
    return True


def model_nodes(m, L=None):
    """The node set as mfrod's mf_model_nodes makes it (attachments move a node onto their s)."""
    d = m["discretization"]
    L0 = m["rod"]["length"]
    L = L0 if L is None else L
    if "positions" in d:
        s = [x * L / L0 for x in d["positions"]]
    else:
        n = d.get("nodes", 21)
        s = [L * i / (n - 1) for i in range(n)]
        s[-1] = L
    n = len(s)
    nodes = []
    for a in m.get("attachments", []):
        sa = a["s"]
        if sa <= s[0]:
            j = 0
        elif sa >= s[-1]:
            j = n - 2
        else:
            lo, hi = 0, n - 1
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if s[mid] <= sa:
                    lo = mid
                else:
                    hi = mid
            j = lo
        if s[j + 1] - sa < sa - s[j]:
            j += 1
        j = min(max(j, 1), n - 2)
        s[j] = sa
        nodes.append(j)
    return s, nodes


def attachments_ok(m, L=None):
    s, nodes = model_nodes(m, L)
    if len(set(nodes)) != len(nodes):
        return False
    for a, j in zip(m.get("attachments", []), nodes):
        if s[j] != a["s"]:
            return False
        # at least two spacings from either neighbour's attachment or end
        if j < 2 or j > len(s) - 3:
            return False
    return True


def generate(seed, index):
    rng = random.Random("%s-%d" % (seed, index))
    for attempt in range(50):
        g = Gen(rng)
        m = g.model()
        if "attachments" in m and not attachments_ok(m):
            continue
        if math.isinf(m["rod"]["EA"]) and not reach_ok(m, numeric_state(m)):
            continue
        m["_meta"]["json"] = rng.random() < 0.25
        m["_meta"]["seabed"] = "seabed" in m
        m["_meta"]["friction"] = m.get("seabed", {}).get("friction", 0.0)
        m["_meta"]["quartic"] = m["discretization"].get("test") == "quartic"
        return m
    raise RuntimeError("generator gave up")


# ---- the expected loads of a step -----------------------------------------------------------


def step_states(m):
    """[(stage, step, lf, state)] for every step the model asks for, in order."""
    out = []
    st0 = numeric_state(m)
    n0 = m.get("analysis", {}).get("steps", 10)
    for k in range(1, n0 + 1):
        out.append((0, k, k / n0, st0))
    cur = st0
    for j, stage in enumerate(m.get("stages", []), 1):
        v0 = cur
        target = dict(cur)
        target.update(stage["set"])
        for k in range(1, stage["steps"] + 1):
            tau = k / stage["steps"]
            s = dict(v0)
            for key, t in stage["set"].items():
                s[key] = lerp(v0[key], t, tau)
            out.append((j, k, 1.0, s))
        cur = target
    return out


def arc_states(m, expected, steps, failure):
    """expected, with every stage that arc length followed (analysis.control arc_length, or auto
    past a limit point: docs/stability.md) replaced by the steps the run lists for it, numbered
    1, 2, ... at the stage parameter each reports (the load factor in stage 0; a later stage's
    keys there, on the line through its start and target, which the path may leave [0, 1] on).
    A stage is arc length's when a listed step of it is numbered past the stage's steps or sits
    at another parameter than step/steps. A run that failed in such a stage may name the step
    after its last listed one (unless its last equilibrium is unstable: then that one). Returns
    (expected, the set of those stages)."""
    n = [m.get("analysis", {}).get("steps", 10)] + [st["steps"] for st in m.get("stages", [])]
    arc = set()
    for s in steps:
        j, k, tau = s.get("stage"), s.get("step"), s.get("stage_parameter")
        if not isinstance(j, int) or not isinstance(k, int) or not 0 <= j < len(n):
            continue
        if k > n[j] or not isinstance(tau, (int, float)) or abs(tau - k / n[j]) > 1e-12:
            arc.add(j)
    if not arc:
        return expected, arc
    starts = [numeric_state(m)]
    for stage in m.get("stages", []):
        target = dict(starts[-1])
        target.update(stage["set"])
        starts.append(target)
    out = []
    for j in range(len(n)):
        if j not in arc:
            out += [e for e in expected if e[0] == j]
            continue
        mine = [s for s in steps if s.get("stage") == j]
        for k, s in enumerate(mine, 1):
            tau = s.get("stage_parameter")
            if j == 0:
                out.append((0, k, tau, starts[0]))
                continue
            st = dict(starts[j - 1])
            for key, tg in m["stages"][j - 1]["set"].items():
                a = starts[j - 1][key]
                st[key] = copy.deepcopy(tg) if tau == 1.0 else (
                    [x + tau * (y - x) for x, y in zip(a, tg)] if isinstance(a, list)
                    else a + tau * (tg - a))
            out.append((j, k, 1.0, st))
        # a failed step after the last listed one; not an unstable last equilibrium, which
        # names the last listed step itself (every step converged)
        if (isinstance(failure, dict) and failure.get("stage") == j
                and failure.get("kind") != "unstable_equilibrium"):
            out.append((j, len(mine) + 1, None, None))
    return out, arc


def table_integral(ss, vals, L):
    tot = [0.0, 0.0, 0.0]
    mag = 0.0
    pieces = [(0.0, ss[0], vals[0], vals[0])]
    for k in range(len(ss) - 1):
        pieces.append((ss[k], ss[k + 1], vals[k], vals[k + 1]))
    pieces.append((ss[-1], L, vals[-1], vals[-1]))
    for a, b, va, vb in pieces:
        h = b - a
        if h <= 0:
            continue
        for c in range(3):
            tot[c] += 0.5 * h * (va[c] + vb[c])
        mag += 0.5 * h * (norm(va) + norm(vb))
    return tot, mag


def applied(m, st, lf):
    """The applied loads' resultant at a step and their magnitude (the load scale)."""
    L = st["rod.length"]
    w = st["rod.weight"]
    tot = [0.0, 0.0, -w * L]
    mag = abs(w) * L
    load = m["rod"].get("load")
    if isinstance(load, dict):
        t, mg = table_integral(load["s"], load["value"], L)
        tot = add(tot, t)
        mag += mg
    elif st.get("rod.load") is not None:
        tot = add(tot, mul(st["rod.load"], L))
        mag += norm(st["rod.load"]) * L
    for i in range(len(m.get("point_loads", []))):
        f = st["point_loads.%d.force" % i]
        tot = add(tot, f)
        mag += norm(f)
    for name in ("start", "end"):
        f = st["ends.%s.force" % name]
        tot = add(tot, f)
        mag += norm(f)
    return mul(tot, lf), mag * lf


# ---- running and checking -------------------------------------------------------------------

# Beyond this fraction of the load scale unbalanced, a step is not converged, whatever its residual.
GROSS = 1e-3
NONFINITE = re.compile(r"(?i)(?<![a-z])(nan|inf|infinity)(?![a-z])")
DOCUMENTED_REFUSALS = [
    "nothing holds the rod", "farther than the inextensible", "has no node of its own",
    "catenary needs both", "x nodes >= polynomial + 1",
]
# Findings already on file (tests/soak/faults/): reported, not counted, until mfrod is fixed.
# Each is (name, a pattern that every finding of the model matches). Faults 01-05 are fixed
# (fa66121, e2cf80d): none is listed, so that a regression fails.
KNOWN = []
# Models of a batch known to be slow or to hang, by (seed, index): reported, not counted.
KNOWN_MODELS = {
    ("20261214", 216): "06-increment-thrashing",  # the CI seed: 31 s (was 100 s; fault 06)
}


def reason_class(reason):
    r = reason.lower()
    for key, name in (("invalid state", "invalid state on a stage path"),
                      ("stalled", "residual stalled above the tolerance (rounding floor)"),
                      ("singular", "singular tangent"),
                      ("non-finite", "non-finite residual / stretch law"),
                      ("line search", "line search failed"),
                      ("diverged", "diverged"),
                      ("did not converge", "Newton did not converge in max_iterations")):
        if key in r:
            return name
    return re.sub(r"[-+]?\d[\d.e+-]*", "#", reason)[:60]


class Outcome:
    def __init__(self):
        self.cls = None  # converged | exit2 | invalid | finding
        self.detail = ""
        self.findings = []
        self.rc = None
        self.seconds = 0.0
        self.stderr = ""
        self.max_imbalance = 0.0


# A run's limit is `timeout` seconds of CPU time (RLIMIT_CPU: SIGXCPU, then SIGKILL), which the
# machine's load does not stretch, and WALL_FACTOR times it of wall clock (a run blocked, not
# computing). A wall-clock limit alone failed models of 7 s CPU on a CI machine shared with
# other jobs.
WALL_FACTOR = 4.0


def cpu_limit(seconds):
    def set_limit():
        lim = int(math.ceil(seconds))
        resource.setrlimit(resource.RLIMIT_CPU, (lim, lim + 5))
    return set_limit


def run_mfrod(mfrod, path, out, use_json, timeout, extra=()):
    cmd = [mfrod, "solve", path, "-o", out, "--quiet"] + (["--json"] if use_json else []) + list(extra)
    t0 = time.time()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=WALL_FACTOR * timeout, preexec_fn=cpu_limit(timeout))
        rc, so, se = p.returncode, p.stdout, p.stderr
        if rc in (-signal.SIGXCPU, -signal.SIGKILL):
            rc = "timeout"
    except subprocess.TimeoutExpired as e:
        rc, so, se = "timeout", e.stdout or b"", e.stderr or b""
    return cmd, rc, so.decode("utf-8", "replace"), se.decode("utf-8", "replace"), time.time() - t0


def walk_finite(v, where, bad):
    if isinstance(v, float) and not math.isfinite(v):
        bad.append(where)
    elif v is None:
        bad.append(where + " is null")
    elif isinstance(v, dict):
        for k, x in v.items():
            walk_finite(x, where + "." + k, bad)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            walk_finite(x, "%s[%d]" % (where, i), bad)


def bad_constant(c):
    raise ValueError("non-finite constant %s in JSON" % c)


def check_model(m, mfrod, workdir, timeout, use_json, tol, retry=6.0):
    """Solves m and checks every property. Returns an Outcome."""
    o = Outcome()
    meta = m["_meta"]
    path = os.path.join(workdir, "model.yaml")
    with open(path, "w") as f:
        f.write(to_yaml(m))
    out = os.path.join(workdir, "out")
    cmd, rc, so, se, secs = run_mfrod(mfrod, path, out, use_json, timeout)
    o.rc, o.seconds, o.stderr = rc, secs, se
    o.cmd = cmd
    F = o.findings.append
    o.slow = None
    if rc == "timeout" and retry <= 1:
        F("hang: no exit within %g s of CPU time or %g s of wall clock" % (timeout, WALL_FACTOR * timeout))
        o.cls = "finding"
        return o
    if rc == "timeout":
        # A wall-clock timeout on a loaded machine is not yet a hang: once more, with `retry`
        # times the time. Finishing then is "slow" (reported, not a finding); not finishing, a hang.
        shutil.rmtree(out, ignore_errors=True)
        cmd, rc, so, se, secs = run_mfrod(mfrod, path, out, use_json, retry * timeout)
        o.rc, o.stderr = rc, se
        o.slow = secs
        if rc == "timeout":
            F("hang: no exit within %g s, nor within %g s" % (timeout, retry * timeout))
            o.cls = "finding"
            return o
    if rc < 0 or rc >= 128:
        F("crash: killed by signal %d" % (-rc if rc < 0 else rc - 128))
    if "AddressSanitizer" in se or "runtime error:" in se or "LeakSanitizer" in se:
        F("sanitizer report: " + next((l for l in se.splitlines() if "ERROR" in l or
                                       "runtime error" in l), se[:200]))
    if rc not in (0, 1, 2) and not o.findings:
        F("exit status %r (want 0 or 2)" % rc)
    if o.findings:
        o.cls = "finding"
        return o
    # (the temporary directory's random name is no number of mfrod's: "soak-x_inf2" ...)
    so_text = so.replace(workdir, "WORKDIR")
    se_text = se.replace(workdir, "WORKDIR")
    if NONFINITE.search(so_text):
        F("standard output holds a non-finite number: %r" % NONFINITE.search(so_text).group(0))
    if rc == 1:
        msg = se.strip().splitlines()[0] if se.strip() else ""
        if os.path.exists(out) and os.listdir(out):
            F("exit 1 but files were written: %s" % sorted(os.listdir(out))[:5])
        if so.strip():
            F("exit 1 but standard output is not empty")
        if any(d in msg for d in DOCUMENTED_REFUSALS):
            o.cls, o.detail = "invalid", re.sub(r"[-+]?\d[\d.e+-]*", "#", msg.split("error: ")[-1])[:80]
        else:
            F("refuses a valid model: " + msg)
        if o.findings:
            o.cls = "finding"
        return o
    # exit 0 or 2
    rj = os.path.join(out, "result.json")
    try:
        text = open(rj).read()
        doc = json.loads(text, parse_constant=bad_constant)
    except (OSError, ValueError) as e:
        F("result.json unreadable: %s" % e)
        o.cls = "finding"
        return o
    o.result_text = text
    hit = NONFINITE.search(re.sub(r'"(title|model)": "(?:[^"\\]|\\.)*"', "",
                                  text.replace(workdir, "WORKDIR")))
    if hit:
        F("result.json holds the text %r" % hit.group(0))
    hit = NONFINITE.search(se_text)
    if hit:
        F("standard error prints a non-finite number: %r in %r" % (hit.group(0), se_text.strip()[:200]))
    bad = []
    walk_finite(doc, "result", bad)
    # A straight rod has no bend radius: the summary says null (the text summary "straight").
    # An error estimate is null where none is honest (docs/accuracy.md, "Error estimate").
    bad = [b for b in bad if b != "result.summary.min_bend_radius is null"
           and ".error_estimate." not in b]
    if bad:
        F("non-finite or null in result.json: %s" % ", ".join(bad[:3]))
    if use_json:
        try:
            sdoc = json.loads(so, parse_constant=bad_constant)
            if sdoc != doc:
                F("--json output differs from result.json")
        except ValueError as e:
            F("--json output is not one JSON document: %s" % e)
    files = sorted(os.listdir(out))
    strays = [f for f in files if not re.match(r"^(result\.json|result\.pvd|history\.csv|\.mfrod\.lock|step_\d{4,}\.(csv|vtp))$", f)]
    if strays:
        F("stray files in the output directory: %s" % strays[:5])
    steps = doc.get("steps", [])
    expected, arc = arc_states(m, step_states(m), steps, doc.get("failure"))
    listed = [(s.get("stage"), s.get("step")) for s in steps]
    want = [(a, b) for a, b, _, _ in expected]
    if rc == 0:
        if doc.get("converged") is not True:
            F("exit 0 but converged is %r" % doc.get("converged"))
        if listed != want:
            F("exit 0 but steps listed %s, want %s" % (short(listed), short(want)))
        if "failure" in doc:
            F("exit 0 with a failure record")
    else:
        fl = doc.get("failure")
        if doc.get("converged") is not False:
            F("exit 2 but converged is %r" % doc.get("converged"))
        if not isinstance(fl, dict) or not all(k in fl for k in ("stage", "step", "load_factor", "reason")):
            F("exit 2 without a complete failure record: %r" % fl)
        else:
            if not (isinstance(fl["reason"], str) and fl["reason"].strip()):
                F("exit 2 with an empty failure reason")
            key = (fl["stage"], fl["step"])
            lfw = fl["load_factor"]
            if key in want and isinstance(lfw, (int, float)) and key[0] not in arc:
                n0 = expected_n0(m)
                lo, hi = ((key[1] - 1) / n0, key[1] / n0) if key[0] == 0 else (0.0, 1.0)
                if not (lo - 1e-12 <= lfw <= hi + 1e-12):
                    F("failure.load_factor %r outside its step's [%g, %g]" % (lfw, lo, hi))
            if key not in want:
                F("failure at %s, not a step of the model" % (key,))
            elif fl.get("kind") == "unstable_equilibrium":
                # every step converged and the last one is unstable: all of them are kept
                if listed != want or key != want[-1]:
                    F("exit 2 (unstable_equilibrium) at %s but steps listed %s, want all %d" % (
                        key, short(listed), len(want)))
                elif steps and steps[-1].get("stable") is not False:
                    F("exit 2 (unstable_equilibrium) but the last step's stable is %r" %
                      steps[-1].get("stable"))
            elif listed != want[: want.index(key)]:
                F("exit 2 at %s but steps listed %s, want the %d before it" % (
                    key, short(listed), want.index(key)))
            o.detail = reason_class(fl["reason"])
    # every listed step
    nodes_want = m["discretization"].get("nodes", 21)
    if "positions" in m["discretization"]:
        nodes_want = len(m["discretization"]["positions"])
    if doc.get("nodes") != nodes_want:
        F("nodes %r, want %d" % (doc.get("nodes"), nodes_want))
    dim_want = 2 if meta["planar"] else 3
    if doc.get("dimension") != dim_want:
        F("dimension %r, want %d" % (doc.get("dimension"), dim_want))
    samples_want = m.get("output", {}).get("samples", 0)
    csvs = [f for f in files if re.match(r"^step_\d{4,}\.csv$", f)]
    if len(csvs) != len(steps):
        F("%d step CSVs for %d steps" % (len(csvs), len(steps)))
    hist = os.path.join(out, "history.csv")
    if not os.path.isfile(hist):
        F("no history.csv")
    else:
        rows = open(hist).read().splitlines()
        if len(rows) != len(steps) + 1:
            F("history.csv has %d rows for %d steps" % (len(rows) - 1, len(steps)))
        elif [r.split(",", 1)[0] for r in rows[1:]] != [str(k + 1) for k in range(len(steps))]:
            F("history.csv's steps are not 1 .. %d" % len(steps))
        if NONFINITE.search(open(hist).read()):
            F("history.csv holds a non-finite number")
    exp = {(a, b): (lf, st) for a, b, lf, st in expected}
    for i, s in enumerate(steps):
        where = "stage %s step %s" % (s.get("stage"), s.get("step"))
        nd = s.get("nodes", {})
        for fld in ("s", "x", "y", "z", "tension", "curvature"):
            if len(nd.get(fld, [])) != nodes_want:
                F("%s: nodes.%s has %d values, want %d" % (where, fld, len(nd.get(fld, [])), nodes_want))
                break
        if samples_want:
            sm = s.get("samples", {})
            if len(sm.get("s", [])) != samples_want:
                F("%s: %d samples, want %d" % (where, len(sm.get("s", [])), samples_want))
        elif "samples" in s:
            F("%s: samples without output.samples" % where)
        key = (s.get("stage"), s.get("step"))
        if key not in exp or bad or exp[key][1] is None:
            continue
        lf, st = exp[key]
        if s["stage"] == 0 and abs(s.get("load_factor", -1) - lf) > 1e-12:
            F("%s: load_factor %r, want %r" % (where, s.get("load_factor"), lf))
        if s["stage"] > 0 and s.get("load_factor") != 1:
            F("%s: load_factor %r in a stage, want 1" % (where, s.get("load_factor")))
        # stage 0 under arc length ends at its step of stage parameter 1, whatever its number
        last0 = s["stage"] == 0 and (s.get("stage_parameter") == 1.0 if 0 in arc
                                     else s["step"] == expected_n0(m))
        check_step(m, s, st, lf, where, F, o, tol, meta, final_of_stage0=last0)
        if i < len(csvs):
            check_csv(os.path.join(out, "step_%04d.csv" % (i + 1)), nd, where, F)
    if o.findings:
        o.cls = "finding"
    elif o.slow is not None:
        o.cls, o.detail = "slow", "over %g s, finished within %g s" % (timeout, retry * timeout)
    elif rc == 0:
        o.cls = "converged"
        if getattr(o, "floor", 0.0) > 0:
            o.cls, o.detail = "floor", "imbalance > %g, explained by the reported residual" % tol
    else:
        o.cls = "exit2"
    return o


def expected_n0(m):
    return m.get("analysis", {}).get("steps", 10)


def short(lst):
    if len(lst) <= 6:
        return str(lst)
    return "[%s ... %s] (%d)" % (lst[0], lst[-1], len(lst))


def check_step(m, s, st, lf, where, F, o, tol, meta, final_of_stage0):
    R = s.get("reactions", {})
    rs = [R.get("start", [0, 0, 0]), R.get("end", [0, 0, 0])] + list(R.get("attachments", []))
    na = len(m.get("attachments", []))
    if len(R.get("attachments", [])) != na:
        F("%s: %d attachment reactions, want %d" % (where, len(R.get("attachments", [])), na))
        return
    # zero in free directions
    supports = [m["ends"]["start"], m["ends"]["end"]] + [
        {"position": a["position"], "fixed": a.get("fixed", "xyz")} for a in m.get("attachments", [])]
    names = ["start", "end"] + ["attachment %d" % i for i in range(na)]
    for sup, r, nm in zip(supports, rs, names):
        held = held_set(sup)
        for c in range(3):
            if AXES[c] not in held and r[c] != 0:
                F("%s: reaction at %s is %r along free %s" % (where, nm, r[c], AXES[c]))
    # equilibrium: reactions + applied loads (+ the seabed's vertical reaction) = 0
    fa, mag = applied(m, st, lf)
    tot = list(fa)
    rmag = 0.0
    for r in rs:
        tot = add(tot, r)
        rmag += norm(r)
    # The load scale as mfrod's (src/physics/problem.c): the full loads' magnitude, at least
    # EI/L^2; with no load at all, EA (a displacement-driven model), or 1 for EA = inf.
    EI = st["rod.EI"]
    _, full = applied(m, st, 1.0)
    fscale = max(full, EI / st["rod.length"] ** 2)
    if not fscale > 0:
        fscale = st["rod.EA"] if math.isfinite(st["rod.EA"]) else 1.0
    scale = max(fscale, rmag)
    comps = [0, 1, 2]
    if meta["seabed"]:
        comps = [0, 1] if (s["stage"] == 0 or meta["friction"] == 0) else []
    if meta["quartic"]:
        comps = []  # the quartic test functions are not a partition of unity
    if scale > 0:
        imb = max([abs(tot[c]) for c in comps] or [0.0]) / scale
        o.max_imbalance = max(o.max_imbalance, imb)
        # Newton may stop on its rounding floor with a scaled residual above the tolerance
        # (README, Convergence) and reports the residual it reached: the force rows then leave
        # up to (their count) x residual x load scale unbalanced. Beyond that, a finding.
        resid = s.get("residual", 0.0)
        nrows = len(s["nodes"]["s"]) * 2
        floor = 4.0 * nrows * resid
        if imb > max(tol, floor):
            F("%s: reactions + loads = %s, %.3g of the load scale %.6g (tolerance %g, "
              "reported residual %.3g)" % (where, ["%.6g" % x for x in tot], imb, scale, tol, resid))
        elif imb > GROSS:
            # the residual says so, but exit 0 promised convergence
            F("%s: a converged step with reactions + loads = %s, %.3g of the load scale "
              "(reported residual %.3g): converged on the rounding floor" % (
                  where, ["%.6g" % x for x in tot], imb, resid))
        elif imb > tol:
            o.floor = max(getattr(o, "floor", 0.0), resid)
    # held points at their positions (every step of a stage; stage 0's last step)
    if s["stage"] == 0 and not final_of_stage0:
        return
    nd = s["nodes"]
    L = st["rod.length"]
    if abs(nd["s"][-1] - L) > 1e-9 * L or nd["s"][0] != 0:
        F("%s: nodes.s runs from %r to %r, want 0 to %r" % (where, nd["s"][0], nd["s"][-1], L))
    pts = []
    for name, j in (("start", 0), ("end", -1)):
        e = m["ends"][name]
        if "position" in e:
            pts.append((name, j, st["ends.%s.position" % name], held_set(e)))
    for i, a in enumerate(m.get("attachments", [])):
        try:
            j = min(range(len(nd["s"])), key=lambda k: abs(nd["s"][k] - a["s"]))
        except ValueError:
            continue
        pts.append(("attachment %d" % i, j, st["attachments.%d.position" % i],
                    set(a.get("fixed", "xyz"))))
    size = L + max([norm(p) for _, _, p, _ in pts] or [0.0])
    for name, j, p, held in pts:
        for c in held:
            k = AXES.index(c)
            got = nd[c][j]
            if abs(got - p[k]) > 1e-6 * size:
                F("%s: %s held at %s = %.9g, want %.9g" % (where, name, c, got, p[k]))


def check_csv(path, nd, where, F):
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        F("%s: %s" % (where, e))
        return
    if not lines or not lines[0].startswith("s,x,y,z,tension,curvature"):
        F("%s: %s header %r" % (where, os.path.basename(path), lines[:1]))
        return
    rows = lines[1:]
    if len(rows) != len(nd.get("s", [])):
        F("%s: %s has %d rows, want %d" % (where, os.path.basename(path), len(rows), len(nd.get("s", []))))
        return
    cols = lines[0].split(",")
    for i, line in enumerate(rows):
        vals = line.split(",")
        for c, v in zip(cols, vals):
            try:
                x = float(v)
            except ValueError:
                F("%s: %s row %d %s = %r" % (where, os.path.basename(path), i + 1, c, v))
                return
            if not math.isfinite(x):
                F("%s: %s row %d %s = %r" % (where, os.path.basename(path), i + 1, c, v))
                return
            if c in nd and abs(x - nd[c][i]) > 1e-12 * (1 + abs(x)):
                F("%s: %s row %d %s = %r, result.json %r" % (
                    where, os.path.basename(path), i + 1, c, v, nd[c][i]))
                return


# ---- the campaign ---------------------------------------------------------------------------


def header(m, o, seed, index, mfrod):
    lines = ["soak finding: seed %s, model %d (%s)" % (seed, index, m["_meta"]["kind"]),
             "reproduce: python3 tests/soak/soak.py --seed %s --index %d --mfrod %s" % (seed, index, mfrod),
             "command: mfrod solve MODEL.yaml -o DIR --quiet%s" % (" --json" if m["_meta"]["json"] else ""),
             "exit: %s" % o.rc]
    for f in o.findings[:8]:
        lines.append("finding: " + f)
    for l in o.stderr.strip().splitlines()[:3]:
        lines.append("stderr: " + l[:300])
    return "".join("# %s\n" % l for l in lines)


def solve_one(args, seed, index, rerun):
    m = generate(seed, index)
    wd = tempfile.mkdtemp(prefix="soak-", dir=args.tmp)
    try:
        try:
            o = check_model(m, args.mfrod, wd, args.timeout, m["_meta"]["json"], args.tol,
                            args.retry_factor)
        except Exception as e:  # a fault of the harness, or a document it did not expect
            o = Outcome()
            o.cls, o.rc, o.slow = "finding", "?", None
            o.findings.append("soak harness error (check the document or soak.py): %r" % e)
        o.deterministic = None
        o.roundtrip = None
        if rerun and o.cls in ("converged", "exit2"):
            wd2 = tempfile.mkdtemp(prefix="soak-", dir=args.tmp)
            try:
                shutil.copy(os.path.join(wd, "model.yaml"), os.path.join(wd2, "model.yaml"))
                # same model path: the result records it
                shutil.rmtree(os.path.join(wd, "out"))
                cmd, rc, so, se, secs = run_mfrod(args.mfrod, os.path.join(wd, "model.yaml"),
                                                  os.path.join(wd, "out"), False, args.timeout)
                text = ""
                try:
                    text = open(os.path.join(wd, "out", "result.json")).read()
                except OSError:
                    pass
                o.deterministic = rc == o.rc and text == o.result_text
                if not o.deterministic:
                    o.findings.append("not deterministic: a re-run gave exit %s and a different "
                                      "result.json" % rc)
                    o.cls = "finding"
                # `mfrod check` prints the resolved model: solving it gives the same result
                p = subprocess.run([args.mfrod, "check", os.path.join(wd, "model.yaml")],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   timeout=args.timeout)
                if p.returncode != 0:
                    o.findings.append("mfrod check exits %d on a model solve accepts: %s" % (
                        p.returncode, p.stderr.decode("utf-8", "replace").strip()[:200]))
                    o.cls = "finding"
                else:
                    resolved = os.path.join(wd2, "model.yaml")
                    with open(resolved, "wb") as f:
                        f.write(p.stdout)
                    _, rc3, _, se3, _ = run_mfrod(args.mfrod, resolved, os.path.join(wd2, "out"),
                                                  False, args.timeout)
                    try:
                        d1 = json.loads(o.result_text)
                        d2 = json.loads(open(os.path.join(wd2, "out", "result.json")).read())
                        d1.pop("model", None)
                        d2.pop("model", None)
                        same = rc3 == o.rc and d1 == d2
                    except (OSError, ValueError):
                        same = False
                    o.roundtrip = same
                    if not same:
                        o.findings.append("the model printed by `mfrod check` solves differently "
                                          "(exit %s): %s" % (rc3, se3.strip()[:200]))
                        o.cls = "finding"
            finally:
                shutil.rmtree(wd2, ignore_errors=True)
        o.straight = None
        if args.probe_straight and o.cls == "exit2":
            # Does the same model converge from a straight start? (a robustness figure)
            out2 = os.path.join(wd, "out-straight")
            _, rc2, _, _, _ = run_mfrod(args.mfrod, os.path.join(wd, "model.yaml"), out2, False,
                                        args.timeout, ["--set", "analysis.initial=straight"])
            o.straight = rc2
        return m, o
    finally:
        shutil.rmtree(wd, ignore_errors=True)


def finding_kind(f):
    f = re.sub(r"stage \d+ step \d+: ", "", f)
    return re.sub(r"[-+]?\d[\d.e+-]*", "#", f)[:70]


def known_match(o, seed=None, index=None):
    if (str(seed), index) in KNOWN_MODELS:
        return KNOWN_MODELS[(str(seed), index)]
    for name, pattern in KNOWN:
        if all(re.search(pattern, f) for f in o.findings):
            return name
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", default="1")
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--start", type=int, default=0, help="first model index")
    ap.add_argument("--index", type=int, help="run only this model (prints it)")
    ap.add_argument("--mfrod", default=os.path.join(os.path.dirname(__file__), "../../build/mfrod"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--retry-factor", type=float, default=6.0,
                    help="a run over --timeout is run again with this many times the limit "
                    "(finishing: slow; not: a hang); <= 1: the first timeout is a hang")
    ap.add_argument("--tol", type=float, default=1e-6,
                    help="equilibrium tolerance, relative to the load scale")
    ap.add_argument("--rerun", type=float, default=0.1, help="fraction re-run for determinism")
    ap.add_argument("--keep", default="soak-failures", help="where failing models are written")
    ap.add_argument("--tmp", default=None)
    ap.add_argument("--print", action="store_true", help="print each model's YAML (with --index)")
    ap.add_argument("--log", help="append one JSON line per model to this file")
    ap.add_argument("--probe-straight", action="store_true",
                    help="re-run each exit-2 model from a straight start (logged as 'straight')")
    args = ap.parse_args()
    args.mfrod = os.path.abspath(args.mfrod)
    if args.index is not None:
        args.start, args.count = args.index, 1
        m = generate(args.seed, args.index)
        sys.stdout.write(to_yaml(m))
    t0 = time.time()
    counts = {}
    findings = []
    times = []
    lock = threading.Lock()
    det_runs = [0, 0, 0, 0]
    logf = open(args.log, "a") if args.log else None

    def job(i):
        rr = random.Random("rerun-%s-%d" % (args.seed, i)).random() < args.rerun
        return i, solve_one(args, args.seed, i, rr)

    stop = [False]

    def note(i, m, o):
        times.append(o.seconds)
        cls = o.cls
        if cls in ("finding", "slow"):
            kn = known_match(o, args.seed, i)
            if kn:
                cls = "known"
                o.detail = kn
        key = cls if cls in ("converged", "finding") else "%s: %s" % (cls, o.detail)
        counts[key] = counts.get(key, 0) + 1
        if o.deterministic is not None:
            det_runs[0] += 1
            det_runs[1] += 1 if o.deterministic else 0
        if o.roundtrip is not None:
            det_runs[2] += 1
            det_runs[3] += 1 if o.roundtrip else 0
        if logf:
            logf.write(json.dumps({"seed": args.seed, "index": i, "kind": m["_meta"]["kind"],
                                   "planar": m["_meta"]["planar"], "cls": cls, "detail": o.detail,
                                   "rc": o.rc, "seconds": round(o.seconds, 4), "method": m["discretization"].get("method", "lrpim"),
                                   "residual_floor": getattr(o, "floor", 0.0),
                                   "imbalance": o.max_imbalance, "straight": o.straight,
                                   "slow": o.slow,
                                   "seabed": m["_meta"]["seabed"],
                                   "findings": o.findings[:3]}) + "\n")
            logf.flush()
        if cls in ("finding", "known", "invalid", "slow"):
            os.makedirs(args.keep, exist_ok=True)
            name = "%s-seed%s-%05d.yaml" % (cls, args.seed, i)
            with open(os.path.join(args.keep, name), "w") as f:
                f.write(header(m, o, args.seed, i, args.mfrod) + to_yaml(m))
            if cls == "finding":
                findings.append((i, m, o, os.path.join(args.keep, name)))
                print("FINDING seed %s model %d (%s): %s" % (args.seed, i, m["_meta"]["kind"],
                                                             "; ".join(o.findings[:3])), flush=True)
                print("  kept as %s; reproduce: python3 %s --seed %s --index %d --mfrod %s --print" % (
                    os.path.join(args.keep, name), sys.argv[0], args.seed, i, args.mfrod), flush=True)
            elif cls == "slow":
                print("slow (not a finding): seed %s model %d took %.1f s" % (args.seed, i, o.slow),
                      flush=True)
            elif cls == "known":
                print("known (not counted) seed %s model %d: %s" % (args.seed, i, o.detail), flush=True)
            else:
                print("generator made an invalid model: seed %s model %d: %s" % (
                    args.seed, i, o.stderr.strip()[:200]), flush=True)

    def handler(signum, frame):
        stop[0] = True
    signal.signal(signal.SIGTERM, handler)
    idx = list(range(args.start, args.start + args.count))
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        pending = set()
        it = iter(idx)
        for i in it:
            pending.add(ex.submit(job, i))
            if len(pending) >= 2 * args.jobs:
                break
        while pending:
            done, pending = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for fut in done:
                i, (m, o) = fut.result()
                with lock:
                    note(i, m, o)
            if not stop[0]:
                for i in it:
                    pending.add(ex.submit(job, i))
                    if len(pending) >= 2 * args.jobs:
                        break
    n = sum(counts.values())
    el = time.time() - t0
    times.sort()
    print("soak: seed %s, %d models in %.1f s (%s jobs; per model median %.3f s, max %.2f s)" % (
        args.seed, n, el, args.jobs, times[len(times) // 2] if times else 0, times[-1] if times else 0))
    for k in sorted(counts, key=lambda k: (-counts[k], k)):
        print("  %6d  %s" % (counts[k], k))
    print("  determinism: %d of %d re-runs identical; %d of %d `mfrod check` round trips "
          "identical" % (det_runs[1], det_runs[0], det_runs[3], det_runs[2]))
    print("  findings: %d" % len(findings))
    if args.index is not None and findings:
        for f in findings[0][2].findings:
            print("   - " + f)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
