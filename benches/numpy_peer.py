#!/usr/bin/env python3
"""The numpy peer of a hexadob campaign: N vehicles of paper-case3-hover in
lockstep, RotorPy style (one array operation per step for all vehicles).

The same loop as hexadob's: the rigid-body attitude plant (quaternion
kinematics, eq. 2; Euler's equation, eq. 4) advanced by classic RK4 with
`plant_steps_per_control` steps per controller step, the eq. 48 sine entering
at the input (tau = J V (u + w), w at the RK4 stage times); per controller
step the error state of section 3 (x1 = eta - r, x2 = W(eta) Omega, x3 the
rectangle-rule integral, updated after the step), the LQR law u = -K x
(eq. 22) plus the observer's compensation -Delta_hat (eqs. 31-34, RK4 on the
held inputs, bumpless start). K, V^N and g come from `hexadob design --json`,
so both loops fly the same controller. This is a benchmark, not a test.

    python3 benches/numpy_peer.py --hexadob target/release/hexadob --vehicles 1000
    python3 benches/numpy_peer.py --hexadob target/release/hexadob --check DIR/timeseries.csv

--check runs one vehicle for the duration of `hexadob simulate`'s
timeseries.csv and prints the largest difference of the tracking error.
"""

import argparse
import csv
import json
import pathlib
import subprocess
import sys
import time
import tomllib

import numpy as np

PRESET = pathlib.Path(__file__).resolve().parent.parent / "crates/study/presets/paper-case3-hover.toml"


def load(hexadob):
    """Scenario constants from the preset, the controller from `hexadob design`."""
    scenario = tomllib.loads(PRESET.read_text())
    design = json.loads(
        subprocess.run(
            [hexadob, "design", "--preset", "paper-case3-hover", "--json"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )
    v_nominal = np.array(design["v_nominal"])
    return {
        "inertia": np.array(scenario["vehicle"]["inertia_kg_m2"]),
        "v_true": np.array(scenario["uncertainty"]["input_gain_scale"]) * v_nominal,
        "v_nominal": v_nominal,
        "k": np.array(design["k"]),
        "g": np.array(design["observer_bandwidth_rad_s"]),
        "amp": np.array(scenario["disturbance"]["sine"][0]["amplitude"]),
        "freq": np.array(scenario["disturbance"]["sine"][0]["frequency_rad_s"]),
        "phase": np.array(scenario["disturbance"]["sine"][0]["phase_rad"]),
        "rate_hz": scenario["controller"]["rate_hz"],
        "substeps": scenario["simulation"]["plant_steps_per_control"],
        "duration_s": scenario["simulation"]["duration_s"],
    }


def quat_to_euler_zyx(q):
    """(phi, theta, psi) of unit quaternions q = (w, x, y, z), shape (N, 4)."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    phi = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    theta = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    psi = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return np.stack([phi, theta, psi], axis=1)


def euler_rates(eta, omega):
    """eta_dot = W(eta) Omega (ZYX angles)."""
    phi, theta = eta[:, 0], eta[:, 1]
    sp, cp, tt, ct = np.sin(phi), np.cos(phi), np.tan(theta), np.cos(theta)
    p, q, r = omega[:, 0], omega[:, 1], omega[:, 2]
    return np.stack(
        [p + sp * tt * q + cp * tt * r, cp * q - sp * r, (sp * q + cp * r) / ct], axis=1
    )


def plant_derivative(q, omega, accel, gyro):
    """(q_dot, Omega_dot): q_dot = q (x) (0, Omega) / 2, Omega_dot = tau/J + gyro o P(Omega)."""
    w, a, b, c = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    p, qq, r = omega[:, 0], omega[:, 1], omega[:, 2]
    q_dot = 0.5 * np.stack(
        [-(a * p + b * qq + c * r), w * p + (b * r - c * qq), w * qq + (c * p - a * r), w * r + (a * qq - b * p)],
        axis=1,
    )
    prod = np.stack([qq * r, r * p, p * qq], axis=1)
    return q_dot, accel + gyro * prod


def run(c, n, duration_s, record=False):
    """N vehicles for duration_s; returns the wall time and (if record) vehicle 0's errors, deg."""
    h = 1.0 / c["rate_hz"]
    steps = int(round(duration_s * c["rate_hz"]))
    hp = h / c["substeps"]
    j = c["inertia"]
    gyro = np.array([(j[1] - j[2]) / j[0], (j[2] - j[0]) / j[1], (j[0] - j[1]) / j[2]])
    v, vn, g, k = c["v_true"], c["v_nominal"], c["g"], c["k"]
    k1, k2, k3 = k[:, 0:3].T, k[:, 3:6].T, k[:, 6:9].T
    q = np.zeros((n, 4))
    q[:, 0] = 1.0
    omega = np.zeros((n, 3))
    x3 = np.zeros((n, 3))
    obs_q1 = np.zeros((n, 3))
    obs_q2 = np.zeros((n, 3))
    started = False
    errors = []

    def w_at(t):
        return c["amp"] * np.sin(c["freq"] * t + c["phase"])

    def obs_deriv(q1, q2, x1, u):
        return -g * q1 - g * g * x1 + vn * u, -g * q2 + 2.0 * g * x1 + q1

    start = time.perf_counter()
    for step in range(steps):
        t = step * h
        eta = quat_to_euler_zyx(q)
        x1 = eta  # the hover reference is 0
        x2 = euler_rates(eta, omega)
        if not started:  # bumpless start
            obs_q1 = x2 - g * x1
            obs_q2 = x1.copy()
            started = True
        if record:
            errors.append(np.degrees(x1[0]).copy())
        u_lqr = -((x3 @ k3 + x1 @ k1) + x2 @ k2)
        delta_hat = g * g * (x1 - obs_q2) / vn
        u = u_lqr - delta_hat
        # Observer (RK4, held inputs) and the integral, after the law.
        a1, b1 = obs_deriv(obs_q1, obs_q2, x1, u)
        a2, b2 = obs_deriv(obs_q1 + 0.5 * h * a1, obs_q2 + 0.5 * h * b1, x1, u)
        a3, b3 = obs_deriv(obs_q1 + 0.5 * h * a2, obs_q2 + 0.5 * h * b2, x1, u)
        a4, b4 = obs_deriv(obs_q1 + h * a3, obs_q2 + h * b3, x1, u)
        obs_q1 = obs_q1 + (h / 6.0) * (a1 + 2.0 * (a2 + a3) + a4)
        obs_q2 = obs_q2 + (h / 6.0) * (b1 + 2.0 * (b2 + b3) + b4)
        x3 = x3 + h * x1
        # Plant: tau/J = V (u + w(t)) at each RK4 stage time.
        for sub in range(c["substeps"]):
            ts = t + sub * hp
            acc = [v * (u + w_at(ts + f * hp)) for f in (0.0, 0.5, 1.0)]
            kq1, kw1 = plant_derivative(q, omega, acc[0], gyro)
            kq2, kw2 = plant_derivative(q + 0.5 * hp * kq1, omega + 0.5 * hp * kw1, acc[1], gyro)
            kq3, kw3 = plant_derivative(q + 0.5 * hp * kq2, omega + 0.5 * hp * kw2, acc[1], gyro)
            kq4, kw4 = plant_derivative(q + hp * kq3, omega + hp * kw3, acc[2], gyro)
            q = q + (hp / 6.0) * (kq1 + 2.0 * (kq2 + kq3) + kq4)
            omega = omega + (hp / 6.0) * (kw1 + 2.0 * (kw2 + kw3) + kw4)
            q = q / np.linalg.norm(q, axis=1, keepdims=True)
    wall = time.perf_counter() - start
    return wall, steps, np.array(errors)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hexadob", default="target/release/hexadob")
    ap.add_argument("--vehicles", type=int, default=1000)
    ap.add_argument("--duration-s", type=float, default=None)
    ap.add_argument("--check", type=pathlib.Path, help="hexadob simulate's timeseries.csv")
    args = ap.parse_args()
    c = load(args.hexadob)
    if args.check:
        with args.check.open() as f:
            rows = list(csv.DictReader(f))
        ref = np.array([[float(r[f"err_{a}_deg"]) for a in ("phi", "theta", "psi")] for r in rows])
        duration = len(rows) / c["rate_hz"]
        _, _, err = run(c, 1, duration, record=True)
        m = min(len(err), len(ref))
        diff = np.abs(err[:m] - ref[:m]).max(axis=0)
        scale = np.abs(ref[:m]).max(axis=0)
        print(f"{m} samples: max |numpy - hexadob| of the error = {diff.tolist()} deg "
              f"(largest |error| {scale.tolist()} deg)")
        return
    duration = args.duration_s if args.duration_s is not None else c["duration_s"]
    wall, steps, _ = run(c, args.vehicles, duration)
    print(f"numpy, {args.vehicles} vehicles x {steps} steps in {wall:.3f} s: "
          f"{args.vehicles * steps / wall:.4g} vehicle-steps/s (numpy {np.__version__})")


if __name__ == "__main__":
    sys.exit(main())
