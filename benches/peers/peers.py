"""gearwear against its peers, measured side by side on one machine (run by benches/peers/run.sh).

(a) TVMS of the default pair: ROSS GearElementTVMS + Mesh (1000 positions per mesh period)
    against `gearwear tvms` (its own grid); wall time and the stiffness values.
(b) The default scenario's 8-DOF equations (exported by `gearwear integrate --problem`: the same
    parameters, packed mesh tables and initial state) integrated by SciPy solve_ivp RK45 and
    LSODA over a tolerance sweep, and by gearwear's fixed-step RK4 over a step sweep; error of
    the dynamic transmission error against a fine-step gearwear reference (whose own
    convergence is reported); speed ratio at matched error.
(c) TSA of 60 s at 50 kHz (3 M samples, once-per-rev tach): NumPy implementation of the same
    Schmitt-trigger pulses, linear shaft phase, Catmull-Rom resampling to N_s = 2048 and
    averaging, against `gearwear timing` (whose TSA stage also computes the order spectrum,
    decomposition and indicators) and against `gearwear tsa` on the very same recording.
"""

import argparse
import json
import math
import subprocess
import time
from pathlib import Path

import numpy as np


def run_json(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


# ---------------------------------------------------------------------------------------------
# (a) TVMS against ROSS


def tvms_vs_ross(gw, lines):
    import ross
    from ross.gear_element import GearElementTVMS, Mesh

    ours = run_json([gw, "tvms", "--json"])
    timing = {t["stage"]: t["median_ms"] for t in run_json([gw, "timing", "--json", "--repeats", "9"])}
    steel = ross.Material(name="gearwear_default_steel", rho=7850.0, E=2.068e11, Poisson=0.3)

    def gear(n):
        return GearElementTVMS(
            n=n, material=steel, width=0.016, bore_diameter=2 * 0.0132, module=3.2e-3,
            n_teeth=19, pr_angle=math.radians(20.0),
        )

    reps = []
    for _ in range(3):
        t0 = time.perf_counter()
        mesh = Mesh(gear(0), gear(1))
        reps.append(time.perf_counter() - t0)
    ross_ms = 1e3 * sorted(reps)[1]
    k_ross = np.asarray(mesh.stiffness_range, dtype=float)
    k_ours = np.asarray(ours["mesh_stiffness"]["k_n_per_m"], dtype=float)
    n_ross, n_ours = len(k_ross), len(k_ours)
    ours_ms = timing["tvms_one_state"]
    lines.append("## (a) TVMS of the default pair: gearwear vs ROSS\n")
    lines.append(f"ROSS {ross.__version__} `Mesh(GearElementTVMS, GearElementTVMS)`, {n_ross} positions per mesh period; "
                 f"gearwear `tvms` ({n_ours} positions, potential energy with Sainsot foundation, median of 9).\n")
    lines.append("| | gearwear | ROSS | ROSS / gearwear |")
    lines.append("|---|---:|---:|---:|")
    lines.append(f"| wall time of one TVMS curve [ms] | {ours_ms:.3f} | {ross_ms:.1f} | {ross_ms / ours_ms:.0f}× |")
    per_o, per_r = ours_ms / n_ours * 1e3, ross_ms / n_ross * 1e3
    lines.append(f"| wall time per mesh position [µs] | {per_o:.2f} | {per_r:.1f} | {per_r / per_o:.0f}× |")
    for name, f in [("mean", np.mean), ("max", np.max), ("min", np.min)]:
        a, b = f(k_ours), f(k_ross)
        lines.append(f"| k_m {name} [N/m] | {a:.4e} | {b:.4e} | {b / a:.3f} |")
    eps_o = ours["contact_ratio"]
    eps_r = float(mesh.contact_ratio)
    lines.append(f"| contact ratio [-] | {eps_o:.4f} | {eps_r:.4f} | {eps_r / eps_o:.4f} |")
    lines.append("")
    lines.append("The stiffness values differ where the two codes make different modelling choices "
                 "(docs/model.md §3.5): ROSS computes the fillet half-angle θ_f with the gear addendum instead of "
                 "the cutter addendum and drops the −X_c tan α_m term of the foundation lever arm u_f, and "
                 "uses the Hertz stiffness πEW/(4(1−ν²)) of a pair where gearwear uses the same form "
                 "(docs/model.md §3.4) — so means within a few per cent are expected, not equality.\n")


# ---------------------------------------------------------------------------------------------
# (b) dynamics against SciPy solve_ivp


def make_rhs(p, broken=False):
    """The right-hand side of gearwear's DynamicsProblem::rhs, transcribed term by term
    (`broken`: with the mesh damping left out, to show the comparison fails on a wrong
    transcription)."""
    if p["constant_mesh_stiffness_n_per_m"] is not None:
        raise SystemExit("peer run expects the time-varying mesh stiffness")
    rbp, rbg = p["base_radius_m"]
    pk = p["packed"]
    nodes = [list(r) for r in pk["nodes"]]
    last = len(nodes) - 1
    inv_dtheta, period, inv_period = pk["inv_dtheta"], pk["period"], pk["inv_period"]
    engagement, cscale = pk["engagement"], pk["damping_per_stiffness"]
    if broken:
        cscale = 0.0
    ijm, ijp, ijg, ijl = pk["inv_inertia"]
    imp, img = pk["inv_mass"]
    tl = pk["load_torque"]
    kc1, kc2 = p["coupling_stiffness_nm_per_rad"]
    cc1, cc2 = p["coupling_damping_nms_per_rad"]
    kp, kg = p["bearing_stiffness_n_per_m"]
    cp, cg = p["bearing_damping_ns_per_m"]
    tp, w_ref, gain = p["pinion_torque_nm"], p["speed_rad_per_s"], p["regulator_gain_nms_per_rad"]
    regulated = p["drive"] == "SpeedRegulator"

    def rhs(_t, y):
        q0, q1, q2, q3, q4, q5, q6, q7, v0, v1, v2, v3, v4, v5, v6, v7 = y.tolist()
        delta = rbp * q1 - rbg * q2 + q5 - q7
        ddelta = rbp * v1 - rbg * v2 + v5 - v7
        phi = q1 - period * int(q1 * inv_period)
        if phi < 0.0:
            phi += period
        sum_f = sum_ff = mom_p = mom_g = 0.0
        theta, k_pair = phi, 0
        while theta < engagement and k_pair < 4:
            x = theta * inv_dtheta
            i = min(int(x), max(last - 1, 0))
            w = x - i
            a, b = nodes[i], nodes[i + 1]
            k = a[0] + w * (b[0] - a[0])
            comp = delta - (a[1] + w * (b[1] - a[1]))
            f = max(k * (comp + cscale * ddelta), 0.0) if comp > 0.0 else 0.0
            if f > 0.0:
                # mu at the instantaneous load: mu0 + mu1 F, F held in [Fs/2, 3Fs/2]
                # (rows [k, e, l, l R1, l R2, mu0, mu1, Fs])
                fs = a[7] + w * (b[7] - a[7])
                fc = min(max(f, 0.5 * fs), 1.5 * fs)
                fm = f * ((a[5] + w * (b[5] - a[5])) + fc * (a[6] + w * (b[6] - a[6])))
                sum_f += f
                sum_ff += fm * (a[2] + w * (b[2] - a[2]))
                mom_p -= fm * (a[3] + w * (b[3] - a[3]))
                mom_g += fm * (a[4] + w * (b[4] - a[4]))
            k_pair += 1
            theta += period
        t_c1 = kc1 * (q0 - q1) + cc1 * (v0 - v1)
        t_c2 = kc2 * (q2 - q3) + cc2 * (v2 - v3)
        a8 = (tp + gain * (w_ref - v0) - t_c1) * ijm if regulated else 0.0
        return np.array([
            v0, v1, v2, v3, v4, v5, v6, v7,
            a8,
            (t_c1 - rbp * sum_f + mom_p) * ijp,
            (rbg * sum_f + mom_g - t_c2) * ijg,
            (t_c2 - tl) * ijl,
            (-sum_ff - cp * v4 - kp * q4) * imp,
            (-sum_f - cp * v5 - kp * q5) * imp,
            (sum_ff - cg * v6 - kg * q6) * img,
            (sum_f - cg * v7 - kg * q7) * img,
        ])

    return rhs, rbp, rbg


# A peer converges to the reference when its error at its tightest tolerance is below this [-].
CONVERGED = 1e-3


def dynamics_vs_scipy(gw, lines, quick, broken=False):
    """Returns whether SciPy RK45 converged to the reference (error < CONVERGED at its
    tightest tolerance). The transcription has no extended tooth contact (docs/model.md §4.1),
    so the scenario's `contact.extended` is off for both."""
    from scipy.integrate import solve_ivp

    duration, fs = (0.02, 20_000.0) if quick else (0.05, 20_000.0)
    common = ["--duration", str(duration), "--fs", str(fs), "--set", "contact.extended=false"]
    base = run_json([gw, "integrate", "--problem", "--repeats", "1"] + common)
    dt0 = base["time_step_s"]
    t_eval = np.asarray(base["time_s"])
    # reference: gearwear with the step divided by 256, checked against the step divided by
    # 128 and against SciPy's tightest run (an independent integrator) below
    ref = np.asarray(run_json([gw, "integrate", "--repeats", "1", "--time-step", str(dt0 / 256)] + common)["dte_m"])
    ref16 = np.asarray(run_json([gw, "integrate", "--repeats", "1", "--time-step", str(dt0 / 128)] + common)["dte_m"])
    scale = np.sqrt(np.mean((ref - ref.mean()) ** 2))

    def err(x):
        x = np.asarray(x)
        return float(np.sqrt(np.mean((x - ref) ** 2)) / scale)

    rows = []
    tightest = math.nan
    for div in [0.5, 1, 2, 4, 8, 16]:
        dt = dt0 / div
        try:
            r = run_json([gw, "integrate", "--repeats", "5", "--time-step", str(dt)] + common)
        except subprocess.CalledProcessError:
            rows.append(("gearwear RK4", f"Δt = {dt:.3g} s", math.nan, math.nan, "diverged"))
            continue
        rows.append(("gearwear RK4", f"Δt = {dt:.3g} s", r["wall_ms"], err(r["dte_m"]), f"{r['steps']} steps"))

    p = base["problem"]
    rhs, rbp, rbg = make_rhs(p, broken)
    y0 = np.asarray(p["initial_state"])
    typical = np.array([1.0] * 4 + [1e-6] * 4 + [100.0] * 4 + [1e-2] * 4)
    tols = [1e-3, 1e-4, 1e-5, 1e-6] if quick else [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
    for method in ["RK45", "LSODA"]:
        for rtol in tols:
            t0 = time.perf_counter()
            sol = solve_ivp(rhs, (0.0, float(t_eval[-1])), y0, method=method, t_eval=t_eval,
                            rtol=rtol, atol=rtol * typical)
            ms = 1e3 * (time.perf_counter() - t0)
            if not sol.success:
                rows.append((f"SciPy {method}", f"rtol = {rtol:g}", ms, math.nan, sol.message))
                break
            dte = rbp * sol.y[1] - rbg * sol.y[2] + sol.y[5] - sol.y[7]
            e = err(dte)
            rows.append((f"SciPy {method}", f"rtol = {rtol:g}", ms, e, f"{sol.nfev} evaluations"))
            if method == "RK45":
                tightest = e
            if ms > 600_000:
                break

    lines.append("## (b) 8-DOF dynamics: gearwear RK4 vs SciPy solve_ivp on the same equations\n")
    converged = tightest == tightest and tightest < CONVERGED
    lines.append(f"Default scenario with `contact.extended = false` (the transcription has no extended "
                 f"tooth contact), {duration} s from static equilibrium, DTE sampled at {fs:.0f} Hz"
                 f"{' — with the mesh damping left out of the transcription (--broken)' if broken else ''}. "
                 "SciPy integrates the right-hand side transcribed from `DynamicsProblem::rhs` with the packed "
                 "tables exported by `gearwear integrate --problem` (atol = rtol × typical magnitude per state). "
                 f"Error: RMS of (DTE − reference) / RMS of the reference's fluctuation; reference gearwear at "
                 f"Δt = {dt0 / 256:.3g} s (its distance to Δt/128: {err(ref16):.2e}; to SciPy RK45 at the "
                 f"tightest tolerance: {tightest:.2e}).\n")
    lines.append("| integrator | setting | wall time [ms] | error [-] | note |")
    lines.append("|---|---|---:|---:|---|")
    for name, setting, ms, e, note in rows:
        lines.append(f"| {name} | {setting} | {ms:.1f} | {e:.2e} | {note} |")
    lines.append("")
    if not converged:
        lines.append(f"**SciPy RK45 does not converge to the reference: error {tightest:.2e} at its tightest "
                     f"tolerance (≥ {CONVERGED:g}). The transcription and gearwear solve different equations; "
                     "no speed at equal error is reported.**\n")
        return False
    gw = sorted((e, ms) for name, _, ms, e, _ in rows if name == "gearwear RK4" and e == e)

    def gw_time_at(err_target):
        """gearwear's time at a given error: log-log interpolation of its step sweep (or the
        extrapolation of its last two points, marked)."""
        for (e0, t0), (e1, t1) in zip(gw, gw[1:]):
            if e0 <= err_target <= e1:
                f = math.log(err_target / e0) / math.log(e1 / e0)
                return math.exp(math.log(t0) + f * math.log(t1 / t0)), ""
        (e0, t0), (e1, t1) = (gw[0], gw[1]) if err_target < gw[0][0] else (gw[-2], gw[-1])
        f = math.log(err_target / e0) / math.log(e1 / e0)
        return math.exp(math.log(t0) + f * math.log(t1 / t0)), " (extrapolated)"

    lines.append("Speed at equal error: each SciPy run against gearwear's time for the same error "
                 "(log-log interpolation of its step sweep):\n")
    lines.append("| peer run | error [-] | peer [ms] | gearwear at that error [ms] | peer / gearwear |")
    lines.append("|---|---:|---:|---:|---:|")
    for name, setting, ms, e, _ in rows:
        if name.startswith("SciPy") and e == e:
            t, note = gw_time_at(e)
            lines.append(f"| {name} {setting} | {e:.2e} | {ms:.0f} | {t:.2f}{note} | {ms / t:.0f}× |")
    lines.append("")
    return True


# ---------------------------------------------------------------------------------------------
# (c) TSA against NumPy


def synthetic_recording(seconds=60.0, fs=50_000.0, seed=2009):
    """The deterministic part of gearwear::timing::synthetic_recording (noise from NumPy)."""
    t = np.arange(int(round(seconds * fs))) / fs
    ph = 25.0 * t + 0.02 * 25.0 / (2 * np.pi * 0.7) * (1.0 - np.cos(2 * np.pi * 0.7 * t))
    rng = np.random.default_rng(seed)
    vib = np.sin(2 * np.pi * 19.0 * ph) + 0.4 * np.sin(2 * np.pi * 38.0 * ph + 1.0) + 0.5 * (rng.random(t.size) - 0.5)
    tach = np.where(np.mod(ph, 1.0) < 0.5, 5.0, 0.0)
    return fs, vib, tach


def numpy_tsa(fs, vib, tach, ns=2048):
    lo, hi = tach.min() + 0.25 * (tach.max() - tach.min()), tach.min() + 0.75 * (tach.max() - tach.min())
    a, b = tach[:-1], tach[1:]
    up = np.flatnonzero((a < hi) & (b >= hi)) + 1
    below = np.flatnonzero(b < lo) + 1
    # Schmitt trigger: keep an upward crossing only if the signal went below `lo` since the last one
    last_low = np.searchsorted(below, up) - 1
    kept, prev, armed0 = [], -1, tach[0] < lo
    for u, k in zip(up, last_low):
        if (k >= 0 and below[k] > prev) or (prev < 0 and k < 0 and armed0):
            kept.append(u)
            prev = u
    up = np.asarray(kept)
    frac = (hi - tach[up - 1]) / (tach[up] - tach[up - 1])
    pulses = (up - 1 + frac) / fs
    t0, t1 = pulses[:-1], pulses[1:]
    u = (t0[:, None] + (t1 - t0)[:, None] * (np.arange(ns) / ns)[None, :]) * fs
    i = np.clip(np.floor(u).astype(np.int64), 1, vib.size - 3)
    x = u - i
    p0, p1, p2, p3 = vib[i - 1], vib[i], vib[i + 1], vib[i + 2]
    y = p1 + 0.5 * x * (p2 - p0 + x * (2 * p0 - 5 * p1 + 4 * p2 - p3 + x * (3 * (p1 - p2) + p3 - p0)))
    avg = y.mean(axis=0)
    orders = 2 * np.abs(np.fft.rfft(avg)) / ns
    return avg, orders, t0.size


def tsa_vs_numpy(gw, lines, out):
    fs, vib, tach = synthetic_recording()
    reps = []
    for _ in range(5):
        t0 = time.perf_counter()
        _, orders, m = numpy_tsa(fs, vib, tach)
        reps.append(1e3 * (time.perf_counter() - t0))
    np_ms = sorted(reps)[2]
    timing = {t["stage"]: t["median_ms"] for t in run_json([gw, "timing", "--json", "--repeats", "5"])}
    gw_ms = timing["tsa_3M_samples_cubic"]
    path = out / "tsa_recording.csv"
    np.savetxt(path, np.column_stack([np.arange(vib.size) / fs, vib, tach]), fmt="%.9g", delimiter=",",
               header="time_s,vibration,tach_v", comments="")
    rep = run_json([gw, "tsa", "--input", str(path), "--time-col", "0", "--vib-col", "1", "--tach-col", "2",
                    "--teeth", "19", "--samples-per-rev", "2048", "--json"])
    gw_mesh = rep["mesh_harmonics"]
    lines.append("## (c) TSA of 60 s at 50 kHz (3 M samples): gearwear vs NumPy\n")
    lines.append("| | gearwear | NumPy | NumPy / gearwear |")
    lines.append("|---|---:|---:|---:|")
    lines.append(f"| wall time [ms] | {gw_ms:.1f} | {np_ms:.1f} | {np_ms / gw_ms:.1f}× |")
    lines.append(f"| revolutions averaged | {rep['revolutions_averaged']} | {m} | |")
    for h, o in enumerate((19, 38)):
        g = gw_mesh[h]
        lines.append(f"| order {o} amplitude (true {1.0 if o == 19 else 0.4}) | {g:.4f} | {orders[o]:.4f} | |")
    lines.append("")
    lines.append("gearwear's time includes the order spectrum, regular/residual/difference signals and "
                 "the condition indicators as well; NumPy's is pulses, resampling and the average only.\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gearwear", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--broken", action="store_true",
                    help="leave the mesh damping out of the SciPy transcription: the run must fail")
    ap.add_argument("--only-dynamics", action="store_true", help="run (b) alone")
    a = ap.parse_args()
    out = Path(a.out)
    lines = ["# gearwear peer comparison\n"]
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    lines.append(f"Machine: {cpu}, {len(open('/proc/cpuinfo').read().split('processor')) - 1} logical cores; "
                 f"NumPy {np.__version__}.\n")
    if not a.only_dynamics:
        tvms_vs_ross(a.gearwear, lines)
    ok = dynamics_vs_scipy(a.gearwear, lines, a.quick, a.broken)
    if not a.only_dynamics:
        tsa_vs_numpy(a.gearwear, lines, out)
    text = "\n".join(lines)
    (out / "report.md").write_text(text)
    print(text)
    if not ok:
        raise SystemExit("peer comparison failed: SciPy does not converge to gearwear's reference")


if __name__ == "__main__":
    main()
