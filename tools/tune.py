#!/usr/bin/env python3
"""Checks a model's default gains against the flight-quality targets (issue 10), and sweeps them.

For one model it flies, with `build/dronesim run`:
  step_x, step_z   a 1 m step at t = 5 s (x, then z), without and with a 1.5 m/s steady side wind
  far_x            a 4 m step along x, the same way, with its altitude excursion max |z - z_ref|
  push             a push worth 3 m/s (m * 3 N s over 0.3 s) along x at t = 5 s, without and with wind
and prints overshoot, 2 % settling time after the step, the error 4 s after the step (and for
far_x the largest altitude excursion after it, target 5 cm), and the
error 3 s after the push ends. Gains given on the command line override the model's, and
--model KEY=VALUE changes a top-level key of the model file itself (e.g. motor_tau=0.025), to
check the gains against a vehicle that differs from the nominal one.

Usage: tools/tune.py MODEL [--model motor_tau=0.025 ...] [--set gains.kp=6,6,8 ...] [--sweep gains.kd=4,6,8 ...]
"""
import csv, itertools, json, os, re, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "dronesim")
MASS = {"seed_quad": 1.0, "crazyflie": 0.027, "lee2010": 4.34}


MODEL_CHANGES = {}


def model_ref(model, d):
    """The scene's `model:` value: the name, or a changed copy of the model file written into d."""
    if not MODEL_CHANGES:
        return model
    text = open(os.path.join(ROOT, "assets", "drones", model + ".yaml")).read()
    for key, value in MODEL_CHANGES.items():
        text, n = re.subn(rf"^{re.escape(key)}:.*$", f"{key}: {value}", text, flags=re.M)
        if n != 1:
            sys.exit(f"tune.py: --model {key}: no top-level key '{key}' in {model}.yaml")
    path = os.path.join(d, "changed_model.yaml")
    open(path, "w").write(text)
    return "changed_model.yaml"


def scene(model, kind, wind, gains, ref=None):
    g = ", ".join(f"{k.split('.')[-1]}: [{v}]" if "," in v else f"{k.split('.')[-1]}: {v}" for k, v in gains.items())
    ctrl = f", controller: {{gains: {{{g}}}}}" if gains else ""
    w = "[0, 1.5, 0]" if wind else "[0, 0, 0]"
    ev = ""
    if kind == "step_x":
        ev = "events:\n  - {t: 5.0, drone: d, target: [1, 0, 2]}\n"
    elif kind == "far_x":
        ev = "events:\n  - {t: 5.0, drone: d, target: [4, 0, 2]}\n"
    elif kind == "step_z":
        ev = "events:\n  - {t: 5.0, drone: d, target: [0, 0, 3]}\n"
    else:
        f = MASS[model] * 3.0 / 0.3
        ev = f"events:\n  - {{t: 5.0, drone: d, push: {{force: [{f}, 0, 0], duration: 0.3}}}}\n"
    return (f"name: tune\nduration: 12\nworld: {{physics_hz: 1000, wind: {{velocity: {w}}}}}\n"
            f"drones:\n  - {{name: d, model: {ref or model}, position: [0, 0, 2]{ctrl}}}\n" + ev)


def fly(model, kind, wind, gains):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "s.yaml")
        open(path, "w").write(scene(model, kind, wind, gains, model_ref(model, d)))
        subprocess.run([BIN, "run", path, "--out", d], check=True, capture_output=True)
        summary = json.load(open(os.path.join(d, "summary.json")))["drones"][0]
        rows = list(csv.DictReader(open(os.path.join(d, "telemetry.csv"))))
    def err_at(t):
        r = min(rows, key=lambda r: abs(float(r["t"]) - t))
        return sum((float(r[a]) - float(r[a + "_ref"])) ** 2 for a in "xyz") ** 0.5
    if kind == "push":
        return {"err_3s_after": err_at(5.3 + 3.0), "max": summary["max_error_m"]}
    settle = summary["settling_time_s"]
    dz = max(abs(float(r["z"]) - float(r["z_ref"])) for r in rows if float(r["t"]) >= 5.0)
    return {"overshoot": summary["overshoot_pct"], "settling": None if settle is None else settle,
            "err_4s_after": err_at(9.0), "max_dz": dz}


def check(model, gains):
    out = {}
    for kind in ("step_x", "step_z", "far_x", "push"):
        for wind in (False, True):
            out[(kind, wind)] = fly(model, kind, wind, gains)
    return out


def report(model, gains):
    res = check(model, gains)
    limit = 2.0 if model == "crazyflie" else 2.5
    ok = True
    for (kind, wind), m in res.items():
        tag = f"{kind:7s} {'wind' if wind else 'calm'}"
        if kind == "push":
            good = m["err_3s_after"] <= 0.02
            print(f"  {tag}: error 3 s after the push {100 * m['err_3s_after']:.2f} cm  {'ok' if good else 'MISS'}")
        else:
            s = m["settling"]
            good = (m["overshoot"] or 0) <= 10 and s is not None and s <= limit and m["err_4s_after"] <= 0.01
            excursion = ""
            if kind == "far_x":
                good = good and m["max_dz"] <= 0.05
                excursion = f", altitude excursion {100 * m['max_dz']:.2f} cm"
            print(f"  {tag}: overshoot {m['overshoot'] or 0:.1f} %, settling {s if s is None else round(s, 2)} s, "
                  f"error 4 s after {100 * m['err_4s_after']:.2f} cm{excursion}  {'ok' if good else 'MISS'}")
        ok = ok and good
    return ok


def main():
    model = sys.argv[1]
    fixed, sweep = {}, {}
    args = sys.argv[2:]
    for i in range(0, len(args), 2):
        k, v = args[i + 1].split("=", 1)
        {"--set": fixed, "--sweep": sweep, "--model": MODEL_CHANGES}[args[i]][k] = v
    if not sweep:
        print(model, MODEL_CHANGES or "", fixed or "(model defaults)")
        sys.exit(0 if report(model, fixed) else 1)
    keys = list(sweep)
    for combo in itertools.product(*[sweep[k].split(";") for k in keys]):
        gains = dict(fixed, **dict(zip(keys, combo)))
        print(model, gains)
        report(model, gains)


if __name__ == "__main__":
    main()
