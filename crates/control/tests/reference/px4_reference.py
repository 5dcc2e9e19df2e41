#!/usr/bin/env python3
"""Reference generator for the PX4 port (crates/control/tests/rivals_px4.rs).

Written from PX4's equations (v1.14/v1.15: AttitudeControl::update,
RateControl::update/updateIntegral, MulticopterRateControl's dt guard and yaw
torque AlphaFilter, VehicleAngularVelocity's LowPassFilter2p gyro filter and
AlphaFilter D-term filter, matrix::Quaternion's two-vector constructor and
canonical()), in plain Python floats (IEEE double), independently of the Rust
code. It drives a hand-made sequence of attitudes, gyro rates, setpoints and
allocator caps and writes

  px4_params.csv    the PX4 parameters used (name,value), read by from_params
  px4_sequence.csv  one row per step: inputs and the expected outputs

Run from this folder:  python3 px4_reference.py
"""

import csv
import math
import os

DT = 1.0 / 400.0
STEPS = 80
OMEGA_MAX = 4000.0  # rad/s, the airframe's top rotor speed (torque scale)

PARAMS = [
    ("MC_ROLL_P", 6.5),
    ("MC_PITCH_P", 6.5),
    ("MC_YAW_P", 2.8),
    ("MC_YAW_WEIGHT", 0.4),
    ("MC_ROLLRATE_MAX", 220.0),
    ("MC_PITCHRATE_MAX", 220.0),
    ("MC_YAWRATE_MAX", 200.0),
    ("MC_ROLLRATE_P", 0.15),
    ("MC_ROLLRATE_I", 0.2),
    ("MC_RR_INT_LIM", 0.05),
    ("MC_ROLLRATE_D", 0.003),
    ("MC_ROLLRATE_FF", 0.05),
    ("MC_ROLLRATE_K", 1.2),
    ("MC_PITCHRATE_P", 0.15),
    ("MC_PITCHRATE_I", 0.4),
    ("MC_PR_INT_LIM", 0.02),
    ("MC_PITCHRATE_D", 0.003),
    ("MC_PITCHRATE_FF", 0.0),
    ("MC_PITCHRATE_K", 1.0),
    ("MC_YAWRATE_P", 0.2),
    ("MC_YAWRATE_I", 0.1),
    ("MC_YR_INT_LIM", 0.3),
    ("MC_YAWRATE_D", 0.001),
    ("MC_YAWRATE_FF", 0.0),
    ("MC_YAWRATE_K", 1.0),
    ("MC_YAW_TQ_CUTOFF", 2.0),
    ("IMU_GYRO_CUTOFF", 40.0),
    ("IMU_DGYRO_CUTOFF", 20.0),
]
P = dict(PARAMS)
FLT_EPSILON = 1.1920928955078125e-07


# ---- quaternions (w, x, y, z), Hamilton product -------------------------------------------
def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qnormalize(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def q_from_euler(phi, theta, psi):
    """q_z(psi) * q_y(theta) * q_x(phi)."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def dcm_z(q):
    w, x, y, z = q
    return (2 * (w * y + x * z), 2 * (y * z - w * x), w * w - x * x - y * y + z * z)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


def q_two_vectors(src, dst, eps=1e-5):
    cr = cross(src, dst)
    dt = dot(src, dst)
    if norm(cr) < eps and dt < 0:
        a = [abs(c) for c in src]
        if a[0] < a[1]:
            e = (1.0, 0.0, 0.0) if a[0] < a[2] else (0.0, 0.0, 1.0)
        else:
            e = (0.0, 1.0, 0.0) if a[1] < a[2] else (0.0, 0.0, 1.0)
        w = 0.0
        cr = cross(src, e)
    else:
        w = dt + math.sqrt(dot(src, src) * dot(dst, dst))
    return qnormalize((w, cr[0], cr[1], cr[2]))


def canonical(q):
    for c in q:
        if abs(c) > 1e-6:
            return q if c >= 0 else tuple(-x for x in q)
    return q


def clamp(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


# ---- PX4 filters -----------------------------------------------------------------------------
class LowPass2p:
    def __init__(self, fs, fc):
        self.enabled = fc > 0 and fc < fs / 2
        if self.enabled:
            fr = fs / fc
            ohm = math.tan(math.pi / fr)
            c = 1 + 2 * math.cos(math.pi / 4) * ohm + ohm * ohm
            self.b0 = ohm * ohm / c
            self.b1 = 2 * self.b0
            self.b2 = self.b0
            self.a1 = 2 * (ohm * ohm - 1) / c
            self.a2 = (1 - 2 * math.cos(math.pi / 4) * ohm + ohm * ohm) / c
        self.d1 = 0.0
        self.d2 = 0.0

    def apply(self, x):
        if not self.enabled:
            return x
        d0 = x - self.d1 * self.a1 - self.d2 * self.a2
        y = d0 * self.b0 + self.d1 * self.b1 + self.d2 * self.b2
        self.d2 = self.d1
        self.d1 = d0
        return y

    def reset(self, x):
        if self.enabled:
            self.d1 = self.d2 = x / (1 + self.a1 + self.a2)
        return self.apply(x)


class Alpha:
    def __init__(self, fc):
        self.tau = 1 / (2 * math.pi * fc) if fc > 0 else 0.0
        self.state = 0.0

    def update(self, x, dt):
        den = self.tau + dt
        a = dt / den if den > FLT_EPSILON else 1.0
        self.state = self.state + a * (x - self.state)
        return self.state


# ---- the torque scale of the eq. 9 hexarotor (ControlAllocationPseudoInverse) ---------------
def torque_scale(omega_max):
    angles = [-30, -90, -150, 150, 90, 30]
    spin = [1, -1, 1, -1, 1, -1]
    roll = [math.sin(math.radians(a)) for a in angles]
    pitch = [math.cos(math.radians(a)) for a in angles]
    # Rows of M are orthogonal: M+ = M^T diag(1/|row|^2).
    cols = []
    for row in (roll, pitch, spin):
        n2 = sum(r * r for r in row)
        cols.append([r / n2 for r in row])

    def rp(col):
        largest = max(abs(c) for c in col)
        acting = sum(1 for c in col if abs(c) > 1e-3 * largest)
        return math.sqrt(sum(c * c for c in col) / (acting / 2))

    s_rp = max(rp(cols[0]), rp(cols[1]))
    s_yaw = max(cols[2])
    w2 = omega_max * omega_max
    return (w2 / s_rp, w2 / s_rp, w2 / s_yaw)


# ---- the controller -------------------------------------------------------------------------
class Px4:
    def __init__(self):
        self.att_p = [P["MC_ROLL_P"], P["MC_PITCH_P"], P["MC_YAW_P"]]
        self.yaw_w = clamp(P["MC_YAW_WEIGHT"], 0, 1)
        if self.yaw_w > 1e-4:
            self.att_p[2] /= self.yaw_w
        self.rate_limit = [math.radians(P[n]) for n in ("MC_ROLLRATE_MAX", "MC_PITCHRATE_MAX", "MC_YAWRATE_MAX")]
        ax = ("ROLL", "PITCH", "YAW")
        k = [P["MC_%sRATE_K" % a] for a in ax]
        self.gp = [k[i] * P["MC_%sRATE_P" % a] for i, a in enumerate(ax)]
        self.gi = [k[i] * P["MC_%sRATE_I" % a] for i, a in enumerate(ax)]
        self.gd = [k[i] * P["MC_%sRATE_D" % a] for i, a in enumerate(ax)]
        self.gff = [P["MC_%sRATE_FF" % a] for a in ax]
        self.lim = [P["MC_RR_INT_LIM"], P["MC_PR_INT_LIM"], P["MC_YR_INT_LIM"]]
        self.lpf = [LowPass2p(1 / DT, P["IMU_GYRO_CUTOFF"]) for _ in range(3)]
        self.dlpf = [Alpha(P["IMU_DGYRO_CUTOFF"]) for _ in range(3)]
        self.yaw_lpf = Alpha(P["MC_YAW_TQ_CUTOFF"])
        self.integral = [0.0, 0.0, 0.0]
        self.prev = [0.0, 0.0, 0.0]
        self.started = False
        self.g = torque_scale(OMEGA_MAX)
        self.req = [0.0, 0.0, 0.0]
        self.delivered = [0.0, 0.0, 0.0]

    def attitude(self, q, qd, yawspeed):
        e_z = dcm_z(q)
        e_z_d = dcm_z(qd)
        qd_red = q_two_vectors(e_z, e_z_d)
        if abs(qd_red[1]) > 1 - 1e-5 or abs(qd_red[2]) > 1 - 1e-5:
            qd_red = qd
        else:
            qd_red = qmul(qd_red, q)
        q_mix = list(canonical(qmul(qconj(qd_red), qd)))
        q_mix[0] = clamp(q_mix[0], -1, 1)
        q_mix[3] = clamp(q_mix[3], -1, 1)
        w = self.yaw_w
        qd2 = qmul(qd_red, (math.cos(w * math.acos(q_mix[0])), 0.0, 0.0, math.sin(w * math.asin(q_mix[3]))))
        qe = canonical(qmul(qconj(q), qd2))
        eq = [2 * qe[1], 2 * qe[2], 2 * qe[3]]
        zb = dcm_z(qconj(q))
        sp = [eq[i] * self.att_p[i] + zb[i] * yawspeed for i in range(3)]
        return [clamp(sp[i], -self.rate_limit[i], self.rate_limit[i]) for i in range(3)]

    def step(self, q, omega, qd, yawspeed, dt):
        dt_rate = clamp(dt, 0.000125, 0.02)
        dt_diff = clamp(dt, 0.00002, 0.02)
        if not self.started:
            rate = [self.lpf[i].reset(omega[i]) for i in range(3)]
            self.prev = list(omega)
            for f in self.dlpf:
                f.state = 0.0
            self.started = True
        else:
            rate = [self.lpf[i].apply(omega[i]) for i in range(3)]
        accel = []
        for i in range(3):
            raw = (rate[i] - self.prev[i]) / dt_diff
            self.prev[i] = rate[i]
            accel.append(self.dlpf[i].update(raw, DT))
        sp = self.attitude(q, qd, yawspeed)
        err = [sp[i] - rate[i] for i in range(3)]
        torque = [self.gp[i] * err[i] + self.integral[i] - self.gd[i] * accel[i] + self.gff[i] * sp[i] for i in range(3)]
        sat_pos, sat_neg = [], []
        for i in range(3):
            unallocated = (self.req[i] - self.delivered[i]) / self.g[i]
            sat_pos.append(unallocated > FLT_EPSILON)
            sat_neg.append(unallocated < -FLT_EPSILON)
        for i in range(3):
            e = err[i]
            if sat_pos[i]:
                e = min(e, 0.0)
            if sat_neg[i]:
                e = max(e, 0.0)
            f = e / math.radians(400.0)
            f = max(0.0, 1 - f * f)
            nxt = self.integral[i] + f * self.gi[i] * e * dt_rate
            self.integral[i] = clamp(nxt, -self.lim[i], self.lim[i])
        torque[2] = self.yaw_lpf.update(torque[2], dt_rate)
        u = [torque[i] * self.g[i] for i in range(3)]
        self.req = u
        return sp, torque, list(self.integral), u, sat_pos, sat_neg


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "px4_params.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["name", "value"])
        for name, value in PARAMS:
            w.writerow([name, repr(value)])

    c = Px4()
    rows = []
    for k in range(STEPS):
        t = k * DT
        eta = [0.15 * math.sin(2 * math.pi * 0.7 * t), -0.1 * math.cos(2 * math.pi * 0.5 * t) + 0.05, 0.4 + 0.3 * t]
        if k == 50:
            eta = [3.14159, 0.0, 0.3]  # upside down: the opposite-thrust-axis branch
        if k == 51:
            eta = [3.141585, 0.0, 0.3]
        q = q_from_euler(*eta)
        if 60 <= k < 70:
            q = tuple(-c for c in q)  # the same attitude, the other sign (w < 0)
        omega = [0.8 * math.sin(3 * t + 0.2), -0.5 * math.cos(2 * t), 0.3 + 0.2 * math.sin(5 * t)]
        if k >= 20:
            omega[0] += 0.6
        if k < 40:
            mode, r, r_dot = "setpoint", [0.2, -0.15, 1.6], [0.0, 0.0, 0.0]
        else:
            mode, r, r_dot = "trajectory", [0.1 * math.sin(t), 0.05, 0.6 + 0.5 * t], [0.1 * math.cos(t), 0.0, 0.5]
        if k == 50:
            r, r_dot = [0.0, 0.0, 0.9], [0.0, 0.0, 0.0]  # level setpoint: thrust axes opposite
        if k == 51:
            # The same with q_d = -1: the error q^-1 q_d has w < 0 (rotation beyond pi).
            r, r_dot = [0.0, 0.0, 2.0 * math.pi], [0.0, 0.0, 0.0]
        qd = qnormalize(q_from_euler(*r))
        cap = [math.inf, math.inf, math.inf]
        if 10 <= k < 30:
            cap[0] = 0.02 * c.g[0]
        if 45 <= k < 60:
            cap[2] = 0.01 * c.g[2]
        sp, torque, integral, u, sp_pos, sp_neg = c.step(q, omega, qd, r_dot[2], DT)
        c.delivered = [clamp(u[i], -cap[i], cap[i]) for i in range(3)]
        rows.append(
            [k, mode]
            + list(q)
            + omega
            + r
            + r_dot
            + cap
            + sp
            + torque
            + integral
            + u
            + [int(x) for x in sp_pos]
            + [int(x) for x in sp_neg]
        )

    header = (
        ["step", "mode", "qw", "qx", "qy", "qz", "w0", "w1", "w2", "r0", "r1", "r2", "rdot0", "rdot1", "rdot2"]
        + ["cap0", "cap1", "cap2", "rate_sp0", "rate_sp1", "rate_sp2", "tau0", "tau1", "tau2"]
        + ["int0", "int1", "int2", "u0", "u1", "u2", "sat_pos0", "sat_pos1", "sat_pos2", "sat_neg0", "sat_neg1", "sat_neg2"]
    )
    with open(os.path.join(here, "px4_sequence.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["# dt_s", repr(DT), "omega_max_rad_s", repr(OMEGA_MAX)])
        w.writerow(header)
        for row in rows:
            w.writerow([x if isinstance(x, (str, int)) else repr(x) for x in row])


if __name__ == "__main__":
    main()
