# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Randomness and modelling uncertainty
#
# Every figure of {cite}`wu2022`, and of this book so far, rests on **one** realisation of the
# German track irregularity (Table 3; seed 0 here). The irregularity is a random process: a
# second sample of the same spectrum is an equally valid track. The paper names randomness as
# future work. This chapter asks how much of Section 3 is a property of the bridge and the
# train, how much a property of one sample, and how much a property of the modelling
# decisions the paper leaves open.
#
# ## Findings
#
# **Below 15 Hz the pattern of Section 3.2 belongs to the bridge and the train, whatever the
# track and whatever the open decisions.** In all 100 realisations at the key speeds, at both
# settings, the bridge-band energy orders 585 > 195 > 292.5 km/h and is larger at 195 km/h
# than at 170 and 220 km/h. Over the Fig. 6 grid (100 realisations) the largest bridge-band
# energy of every realisation's sweep lies within 585-595 km/h (the mean peaks at 590 km/h),
# and in every realisation 195 km/h is a local peak over 190 and 200 km/h and the largest
# of 170-220 km/h. In all 54 combinations of the open decisions varied jointly, every
# realisation keeps the order 585 > 195 > 292.5 km/h; the mean bridge-band energy at
# 585 km/h moves only between 0.580 and 0.641 m$^2$/s$^3$, and the amplitude convention
# accounts for that (main effect 0.581 one-sided, 0.639 two-sided). The spread over tracks
# is not small (coefficient of variation 0.28 at 585 and 0.47 at 195 km/h), and seed 0 is a
# quiet track at the lower speeds: 0.0225 m$^2$/s$^3$ at 195 km/h against a mean of 0.0415.
#
# **The total-energy maximum at 480 km/h is a property of seed 0, and no combination of the
# open decisions brings it back.** The mean total energy over the grid is largest at
# 585 km/h. One realisation in 100 has its largest total energy at 480 km/h, three within
# 470-490 km/h; 53 % have it at 585 km/h or above, 19 % at the end of the grid (720 km/h).
# The total at 480 km/h exceeds that at 585 km/h in 21 % of the realisations. Over the 54
# joint combinations the ratio of the mean total energies at 480 and 585 km/h stays between
# 0.51 and 0.70, below the 1 it would need; longer rail elements and the two-sided
# convention raise it most. In the total energy 195 km/h is a local peak over 190 and
# 200 km/h in 78 % of the realisations: above 15 Hz the irregularity, not the bridge, sets
# the energy.
#
# **The Section 3.3 verdicts of seed 0 are representative; only the rail mesh changes three
# of them.** Every claim that holds for seed 0 holds in at least 60 % of 20 further
# realisations, most of them in 90-100 %; every claim that fails for seed 0 fails in at
# least 70 %, most in all. Over the 18 combinations of the matrix decisions with either
# amplitude convention (three tracks each), most tracks reach seed 0's verdict in all 18
# combinations for 16 of the 19 claims. The other three are the excitation statements of
# Figs. 7-9 (only about three loading orders, $A_1 > A_3 > A_2$, a value that does not change
# with speed): they fail at the book's 0.64 m rail elements and hold with the paper's 3.2 m
# elements under the one-sided convention (in 3, 2 and 2 of the 3 tracks). The excitation
# defined here is a train of pulses of width $2 l_{re} / V$, so its spectrum belongs to the
# mesh: these three statements describe the paper's mesh rather than the track.
#
# **The linear contact is outside its range at high speed.** The median peak wheel force is
# twice the static load at 170 km/h and 13 times at 480 km/h; from 440 km/h up every
# realisation exceeds two static loads, so a real wheel would lift off somewhere. The
# findings below 15 Hz, where the deck responds to the train's loading orders, are the ones
# least exposed to this; the total energy above 15 Hz is the most.
#
# ## Method and what was computed
#
# The model is linear in the irregularity, so at one speed all realisations share the same
# time-varying matrices; `ttb.simulate.simulate_batch` runs them as extra right-hand sides of
# one time loop (each equals a separate `ttb.simulate(..., seed=s)` to round-off).
# `ttb.analysis.montecarlo.monte_carlo` reduces every realisation to its measures;
# realisation $k$ uses the seed `realisation_seed(0, k)` at every speed, so column $k$ of the
# results is one complete sweep over one track. `ttb.analysis.randomness` turns the runs into
# probabilities of findings and varies the modelling decisions jointly. Every run below is
# stored by `scripts/run_randomness.py` in `book/data/randomness.json` and `.npz`, with its
# provenance (resumable: every task is a file of its own):
#
# | part | setting | speeds (km/h) | realisations |
# |---|---|---|---|
# | sweep statistics | converged (0.64 m, 0.5 ms) | the Fig. 6 grid: 90-720 every 5 (127) | 100 |
# | key speeds | converged | 170, 195, 220, 292.5, 440, 480, 520, 585 | 100 |
# | sweep statistics | as published (3.2 m, 1 ms) | 15 speeds, 170-720 | 100 |
# | Section 3.3 claims | converged | the ten speeds of Figs. 7-10 | 20 (+ seed 0) |
# | scalogram statistics | converged | 585 | 20 (+ seed 0) |
# | decisions one at a time | converged, 11 variants | 480, 585 | 16 per variant |
# | decisions jointly | converged, 9 x 6 = 54 combinations | 195, 292.5, 480, 585 | 12 per combination |
# | claims jointly | converged, 9 x 2 = 18 combinations | the ten speeds of Figs. 7-10 | 3 (seed 0 + 2) |
#
# The grid and the key speeds carry 100 realisations each; the key speeds hold 292.5 km/h,
# which the 5 km/h grid steps over. With 100 realisations a probability is resolved to about
# $\pm 0.05$ (one standard error at $p = 0.5$) and a mean to its coefficient of variation
# over $\sqrt{100}$. Above 15 Hz the
# published setting is not converged (the resonance chapter), so its total energy is shown
# for comparison only. The runs use a looser force guard (200 static wheel loads instead of
# 50) so that the roughest realisations are counted instead of dropped (see "How far the
# linear contact holds").

# %% tags=["hide-input"]
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown

import ttb
from ttb import data
from ttb.analysis import randomness as rnd
from ttb.analysis.montecarlo import MonteCarlo
from ttb.analysis.section33 import bridge_f1
from ttb.plot import randomness as prand

P = {
    "converged": ttb.recommended_parameters(),
    "as_published": ttb.as_published_parameters(),
}
D = data.load_json("data/randomness.json")
Z = data.load_npz("data/randomness.npz")
for k, p in P.items():
    data.check_provenance(D, p, k)
SWEEPS = data.load_json("data/sweeps.json")["variants"]
SEED0 = {"converged": SWEEPS["recommended"], "as_published": SWEEPS["published"]}
SEED0["grid"] = SEED0["converged"]
LO = "energy_0_15"
SETTING = {
    "converged": "converged",
    "as_published": "as_published",
    "grid": "converged",
}


def run(part):
    """The stored realisations of one part as a MonteCarlo run."""
    names = ("energy", LO, "peak_acc", "peak_force")
    return MonteCarlo(
        np.asarray(Z[f"{part}/speeds_kmh"]),
        np.asarray(D[part]["seeds"]),
        {n: np.asarray(Z[f"{part}/{n}"]) for n in names},
        P[SETTING[part]],
        bands=((0.0, 15.0),),
    )


MC = {k: run(k) for k in ("grid", "converged", "as_published")}
for k, mc in MC.items():
    print(f"{k:>12}: {mc.speeds_kmh.size:3d} speeds x {mc.n_samples} realisations")


def seed0(part, name):
    v = SEED0[part]
    key = "energy" if name == "energy" else "energy_below_split"
    return np.array(v["speeds_kmh"]), np.array(v[key])


def at(mc, v):
    """Index of the speed v (km/h) in a run."""
    return int(np.flatnonzero(np.isclose(mc.speeds_kmh, v))[0])


# %% [markdown]
# ## The sweep over the Fig. 6 grid: mean and 5-95 % band
#
# {numref}`fig-rand-sweep` is Fig. 6 of the paper over realisations: at every speed the mean
# of the signal energy over the realisations, the band from the 5 % to the 95 % percentile,
# and the seed-0 sweep of the resonance chapter on top.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Signal energy $E = \\int a^2 \\, dt$ (Eq. 5) of the mid-span deck acceleration $a(t)$ against speed $V$: mean over the realisations (line), 5-95 % band (shaded) and the seed-0 sweep (thin black), below 15 Hz (top) and in total (bottom). Left: the converged setting ($l_{re} = 0.64$ m, $\\Delta t = 0.5$ ms) over the Fig. 6 grid; right: the published setting ($l_{re} = 3.2$ m, $\\Delta t = 1$ ms) on 15 speeds.", "name": "fig-rand-sweep"}, "image": {"alt": "Mean and 5 to 95 percent band of the deck-acceleration energy against speed, below 15 Hz and in total, converged and published settings, with the seed-0 sweep"}}
fig, axs = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
for j, part in enumerate(("grid", "as_published")):
    for i, (name, what) in enumerate(((LO, "below 15 Hz"), ("energy", "total"))):
        ax = axs[i, j]
        prand.plot_statistics(
            MC[part],
            name,
            ax=ax,
            label=what,
            color="C0" if i == 0 else "C3",
            single=seed0(part, name),
        )
        n = MC[part].n_samples
        ax.set_title(f"{SETTING[part].replace('_', ' ')}: energy {what}, n = {n}")
        ax.set_ylabel("signal energy (m$^2$/s$^3$)")
for ax in axs[1]:
    ax.set_xlabel("speed (km/h)")
fig.tight_layout()
plt.show()

# %% tags=["hide-input"]
KEY_SPEEDS = (195.0, 292.5, 480.0, 585.0)


def row(part, name, v):
    mc = MC[part]
    i = at(mc, v)
    s, e = seed0(part, name)
    e0 = float(e[np.argmin(np.abs(s - v))])
    m, sd = mc.mean(name)[i], mc.std(name)[i]
    p5, p95 = mc.percentile(name, [5, 95])[:, i]
    rank = 100 * np.mean(mc[name][i] < e0)
    return (
        f"| {part.replace('_', ' ')} | {'below 15 Hz' if name == LO else 'total'} | "
        f"{v:g} | {e0:.4f} | {m:.4f} | {sd / m:.2f} | {p5:.4f} | {p95:.4f} | "
        f"{rank:.0f} % |"
    )


lines = [
    "| setting | band | speed (km/h) | seed 0 | mean | CoV | 5 % | 95 % | "
    "seed 0's rank |",
    "|---|---|---|---|---|---|---|---|---|",
]
for part in ("converged", "as_published"):
    for name in (LO, "energy"):
        lines += [row(part, name, v) for v in KEY_SPEEDS]
Markdown(
    "Signal energy (m$^2$/s$^3$) at the named speeds (key speeds, 100 realisations): "
    "seed 0, the mean, the coefficient of variation (std / mean) and the 5-95 % range "
    "over the realisations; *rank*: the fraction of realisations below seed 0.\n\n"
    + "\n".join(lines)
)

# %% [markdown]
# ## Where a realisation's sweep peaks
#
# Realisation $k$ is one complete sweep (the same track at every speed), so "where is the
# maximum of this sweep" and "is 195 km/h a local peak of this sweep" have a yes or no per
# realisation, and the fraction of yes is the probability of the finding over tracks.
# {numref}`fig-rand-argmax` shows, for every speed of the grid, the fraction of realisations
# whose sweep has its largest energy there.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Fraction of realisations whose sweep $E(V)$ over the Fig. 6 grid has its maximum at each speed $V$ (converged setting), in total (top) and below 15 Hz (bottom); dashed: the speed of the maximum of the mean sweep.", "name": "fig-rand-argmax"}, "image": {"alt": "Bar charts of where each realisation's energy sweep has its maximum, total and below 15 Hz"}}
g = MC["grid"]
fig, axs = plt.subplots(2, 1, figsize=(10, 5.6), sharex=True)
for ax, (name, what, c) in zip(
    axs, (("energy", "total", "C3"), (LO, "below 15 Hz", "C0")), strict=True
):
    prand.plot_argmax(
        g.speeds_kmh,
        rnd.argmax_probability(g, name),
        ax=ax,
        color=c,
        label=f"energy {what}",
        mean_argmax=float(g.speeds_kmh[np.argmax(g.mean(name))]),
    )
axs[0].set_xlabel("")
fig.tight_layout()
plt.show()

# %% tags=["hide-input"]
s = g.speeds_kmh
pa = rnd.argmax_probability(g, "energy")
pa_lo = rnd.argmax_probability(g, LO)


def window(p, lo, hi):
    return float(p[(s >= lo) & (s <= hi)].sum())


def peak_in(name, lo, hi, at_lo, at_hi):
    """Fraction of realisations whose maximum over [lo, hi] lies in [at_lo, at_hi]."""
    inw = (s >= lo) & (s <= hi)
    idx = np.argmax(g[name][inw], axis=0)
    v = s[inw][idx]
    return float(np.mean((v >= at_lo) & (v <= at_hi)))


e480, e585 = g["energy"][at(g, 480.0)], g["energy"][at(g, 585.0)]
rows = [
    ("total: maximum of the sweep at 480 km/h", pa[at(g, 480.0)]),
    ("total: maximum within 470-490 km/h", window(pa, 470.0, 490.0)),
    ("total: maximum within 440-520 km/h", window(pa, 440.0, 520.0)),
    ("total: maximum at 585 km/h or above", window(pa, 585.0, 720.0)),
    ("total: energy at 480 km/h above that at 585 km/h", np.mean(e480 > e585)),
    ("below 15 Hz: maximum of the sweep at 585 km/h", pa_lo[at(g, 585.0)]),
    ("below 15 Hz: maximum within 575-595 km/h", window(pa_lo, 575.0, 595.0)),
]
for name, what in ((LO, "below 15 Hz"), ("energy", "total")):
    rows.append(
        (
            f"{what}: 195 km/h a local peak (neighbours 190 and 200 km/h)",
            rnd.local_peak_probability(g, name, 195.0),
        )
    )
    rows.append(
        (
            f"{what}: the largest of 170-220 km/h within 190-200 km/h",
            peak_in(name, 170.0, 220.0, 190.0, 200.0),
        )
    )
for part in ("converged", "as_published"):
    m = MC[part]
    lo = {v: m[LO][at(m, v)] for v in (195.0, 292.5, 585.0)}
    tag = "key speeds" if part == "converged" else "as published"
    rows.append(
        (
            f"below 15 Hz: 585 > 195 > 292.5 km/h ({tag})",
            np.mean((lo[585.0] > lo[195.0]) & (lo[195.0] > lo[292.5])),
        )
    )
    rows.append(
        (
            f"below 15 Hz: 195 km/h above 170 and 220 km/h ({tag})",
            rnd.local_peak_probability(m, LO, 195.0),
        )
    )
m = MC["converged"]
lines = ["| finding (converged setting) | probability over realisations |", "|---|---|"]
lines += [f"| {a} | {float(b):.2f} |" for a, b in rows]
mean_max = {n: float(s[np.argmax(g.mean(n))]) for n in ("energy", LO)}
Markdown(
    f"Over {g.n_samples} realisations of the Fig. 6 grid (the last four rows: the "
    f"key speeds and the published setting, {m.n_samples} realisations). The mean "
    f"sweep has its maximum at {mean_max['energy']:g} km/h in total and at "
    f"{mean_max[LO]:g} km/h below 15 Hz.\n\n"
    + "\n".join(lines)
)

# %% [markdown]
# ## Has the mean converged?
#
# {numref}`fig-rand-convergence`: the running mean over the first $n$ realisations at the key
# speeds, divided by the mean of all 100, with $\pm 2$ standard errors.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Running mean $\\bar E_n = \\frac{1}{n} \\sum_{k \\le n} E_k$ of the signal energy over the first $n$ realisations, divided by $\\bar E_{100}$, with $\\pm 2 s / \\sqrt{n}$ (shaded), at the key speeds (converged setting): below 15 Hz (left) and in total (right).", "name": "fig-rand-convergence"}, "image": {"alt": "Running mean of the energy against the number of realisations at four speeds, settling within a few percent"}}
fig, axs = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
for ax, (name, what) in zip(
    axs, ((LO, "below 15 Hz"), ("energy", "total")), strict=True
):
    prand.plot_convergence(MC["converged"], name, speeds_kmh=KEY_SPEEDS, ax=ax)
    ax.set_title(f"energy {what}")
fig.tight_layout()
plt.show()
for part in ("converged", "grid"):
    mc = MC[part]
    for name in (LO, "energy"):
        rel = mc.sem(name) / mc.mean(name)
        print(
            f"{part:>9} {name:>11}: standard error of the mean at n = {mc.n_samples}: "
            f"{100 * rel.min():.1f}-{100 * rel.max():.1f} % of the mean"
        )
# %% [markdown]
# ## How far the linear contact holds
#
# The wheel-rail contact of the model is a linear spring that also pulls: nothing stops the
# force from changing sign. The peak wheel force of every realisation is stored; where its
# largest value exceeds twice the static wheel load, the dynamic part of the force exceeds
# the static part, and a real wheel would lose contact somewhere (a roughly symmetric dynamic
# part then also makes the force negative). Below: the median peak force and the fraction
# of realisations beyond two static loads, per speed. The roughest realisation at 585 km/h
# (`realisation_seed(0, 12)`) reaches 53 static loads; it is not an instability (halving the
# time step to 0.25 ms gives 67 static loads while its peak deck acceleration moves by 2 %,
# 2.86 to 2.93 m/s$^2$): the peak wheel force is set by the shortest wavelengths of the
# irregularity and is not converged in the time step, the deck response is.

# %% tags=["hide-input"]
W0 = P["converged"].vehicle.static_wheel_load
lines = [
    "| speed (km/h) | median peak force / static load | 95 % | "
    "P(peak > 2 static loads) |",
    "|---|---|---|---|",
]
mc = MC["converged"]
ratio = mc["peak_force"] / W0
for i, v in enumerate(mc.speeds_kmh):
    lines.append(
        f"| {v:g} | {np.median(ratio[i]):.1f} | {np.percentile(ratio[i], 95):.1f} | "
        f"{np.mean(ratio[i] > 2):.2f} |"
    )
Markdown(
    f"Converged setting, {mc.n_samples} realisations, static wheel load "
    f"{W0 / 1e3:.1f} kN.\n\n" + "\n".join(lines)
)

# %% [markdown]
# ## The claims of Section 3.3 over realisations
#
# The scalogram chapter checks each statement of Section 3.3 by a number
# (`ttb.analysis.section33.section33_claims`). Here the same checks run on 20 further
# realisations at the ten speeds of Figs. 7-10 (converged setting): the column *probability*
# is the fraction of them in which the claim holds, next to the verdict for seed 0. Twenty
# realisations resolve a probability to about $\pm 0.1$ (one standard error at $p = 0.5$);
# 0 and 1 mean "in none" and "in all" of the 20.

# %% tags=["hide-input"]
C = D["claims"]


def fmt(x):
    return f"{x:.3g}" if isinstance(x, float) else str(x)


lines = [
    "| Fig. | claim (Section 3.3) | seed 0 | probability over "
    f"{C['n_samples']} realisations |",
    "|---|---|---|---|",
]
for r in C["rows"]:
    ref = (
        "n/a"
        if r["reference_holds"] is None
        else (
            f"{'**holds**' if r['reference_holds'] else 'fails'}: "
            f"{fmt(r['reference_value'])}"
        )
    )
    lines.append(f"| {r['figure']} | {r['claim']} | {ref} | {r['probability']:.2f} |")
same = sum((r["probability"] > 0.5) == r["reference_holds"] for r in C["rows"])
print(
    f"claims where the majority of realisations agrees with seed 0: {same} of "
    f"{len(C['rows'])}"
)
Markdown("\n".join(lines))

# %% [markdown]
# ## The scalogram at the resonant speed, over realisations
#
# {numref}`fig-rand-scalogram`: the scalogram of the mid-span deck acceleration at 585 km/h
# (bump wavelet, L1 norm, as in the scalogram chapter) for seed 0, its mean $|W|$ over 20
# further realisations and the 95 % percentile of $|W|$ at every point.

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Scalogram $|W(t, f)|$ (bump wavelet, L1 norm) of the mid-span deck acceleration at 585 km/h, converged setting: seed 0 (left), the mean of $|W|$ over 20 further realisations (middle) and its 95 % percentile at every $(t, f)$ (right), on one colour scale; the cone of influence is shaded.", "name": "fig-rand-scalogram"}, "image": {"alt": "Three scalograms at 585 km/h: seed 0, the mean and the 95 percent percentile over realisations, each with one band at the bridge frequency"}}
t_w, f_w, coi_w = Z["scalogram/t"], Z["scalogram/freqs"], Z["scalogram/coi"]
panels = (
    ("seed0_abs", "seed 0"),
    ("mean_abs", "mean over realisations"),
    ("p95_abs", "95 % percentile over realisations"),
)
vmax = float(max(np.nanmax(Z[f"scalogram/{k}"]) for k, _ in panels))
fig, axs = plt.subplots(1, 3, figsize=(13, 3.6), sharey=True)
for ax, (k, what) in zip(axs, panels, strict=True):
    prand.plot_mean_scalogram(
        t_w,
        f_w,
        Z[f"scalogram/{k}"],
        ax=ax,
        coi=coi_w,
        vmax=vmax,
        colorbar=ax is axs[-1],
        title=f"{float(Z['scalogram/speed_kmh']):g} km/h: {what}",
    )
fig.tight_layout()
plt.show()
f1 = bridge_f1(P["converged"])
band = (f1 / 1.2, f1 * 1.2)
inb = (f_w >= band[0]) & (f_w <= band[1])
for k, what in panels[:2]:
    A = np.asarray(Z[f"scalogram/{k}"], dtype=float)
    print(
        f"{what:>24}: peak |W| {np.nanmax(A):.3f}, in the bridge band "
        f"{band[0]:.2f}-{band[1]:.2f} Hz {np.nanmax(A[inb]):.3f}"
    )

# %% [markdown]
# ## Modelling decisions: one at a time
#
# The paper leaves several decisions open, and the book had to choose: the two Rayleigh
# frequencies of the rail (6.5 and 160 Hz), the amplitude convention of the irregularity
# (one-sided) and its short-wavelength cut-off ($n_{max} = 2\pi$ rad/m, 1 m), the rail ends
# (clamped) and the rail element length (0.64 m). Each is varied alone about the converged
# setting; every variant runs the same 16 realisations at 480 and 585 km/h, so the
# comparison is between means over the same tracks ({numref}`fig-rand-tornado`).

# %% tags=["hide-input"] mystnb={"figure": {"caption": "One decision at a time: change of the mean over 16 realisations against the baseline, for the total energy $E$ at 480 km/h (top), the energy below 15 Hz at 585 km/h (middle) and the ratio $E_{480} / E_{585}$ of the total energies (bottom). Pinned rail ends give no result (unstable at $\\Delta t = 0.5$ ms).", "name": "fig-rand-tornado"}, "image": {"alt": "Three tornado charts of the change of three findings under each modelling decision varied alone"}}
S = D["sensitivity"]
findings = (
    ("energy_480", "total energy at 480 km/h"),
    ("energy_0_15_585", "energy below 15 Hz at 585 km/h"),
    ("ratio_480_585", "total energy 480 / 585 km/h"),
)
fig, axs = plt.subplots(len(findings), 1, figsize=(8.5, 13))
for ax, (key, title) in zip(axs, findings, strict=True):
    prand.plot_tornado(
        S, key, ax=ax, title=f"{title} (baseline {S['baseline'][key]:.3g})"
    )
fig.tight_layout()
plt.show()

# %% tags=["hide-input"]
lines = [
    "| variation | total 480 km/h | below 15 Hz 585 km/h | total 480 / 585 | "
    "peak acc. 585 km/h (m/s$^2$) |",
    "|---|---|---|---|---|",
]
b = S["baseline"]
lines.append(
    f"| baseline | {b['energy_480']:.3f} | {b['energy_0_15_585']:.3f} | "
    f"{b['ratio_480_585']:.2f} | {b['peak_acc_585']:.2f} |"
)
for v in S["variants"]:
    if v.get("failed"):
        lines.append(f"| {v['parameter']}: {v['label']} | {v['failed']} | | | |")
        continue
    lines.append(
        f"| {v['parameter']}: {v['label']} | {v['energy_480']:.3f} | "
        f"{v['energy_0_15_585']:.3f} | {v['ratio_480_585']:.2f} | "
        f"{v['peak_acc_585']:.2f} |"
    )
Markdown(
    f"Means over {S['n_samples']} realisations (energies in m$^2$/s$^3$).\n\n"
    + "\n".join(lines)
)

# %% [markdown]
# The energy below 15 Hz at 585 km/h moves by less than 1 % when the rail's Rayleigh
# frequencies are halved or doubled, the cut-off wavelength is 2 m or 0.5 m, the rail ends
# are free, or the rail elements are 1.28 or 3.2 m long; only the two-sided amplitude
# convention moves it (+8 %). Reading Eq. (36) as a two-sided spectrum doubles the variance
# of the profile, and with it, the model being linear, the part of the response the
# irregularity drives: the total energy at 480 km/h grows by 97 %. It is doubled too by
# 3.2 m rail elements (+107 %, the setting that is not converged above 15 Hz) and raised by
# 21 % with 1.28 m elements; the Rayleigh frequencies, the cut-off and free rail ends move it
# by 1 % at most. The ratio of the total energies at 480 and 585 km/h stays between 0.53 and
# 0.65 in every variant.

# %% [markdown]
# ## Modelling decisions jointly
#
# One decision at a time cannot show what two decisions do together. The decisions that
# change the matrices (the rail's two Rayleigh frequencies $f_a$ and $f_b$, the rail element
# length $l_{re}$, the rail ends) are crossed in the nine runs of an orthogonal array L9:
# every pair of levels of any two of them appears in exactly one run, and the first run is
# the book's choice. Pinned rail ends are left out: the time integration at 0.5 ms is
# unstable with them (previous section). On every one of the nine runs ride all six
# irregularity decisions (one- or two-sided, $n_{max} = \pi, 2\pi, 4\pi$ rad/m, i.e. a
# shortest wavelength of 2, 1 or 0.5 m), which change only the irregularity:
#
# * a cut-off of the form $k\pi$ keeps the harmonics and phases of a shorter one
#   ($n_{min} = \pi/40$, $\Delta n = \pi/400$), so the three cut-offs of one seed are the
#   same track with more or fewer short waves; each is one batched loop over the 12 seeds;
# * the two-sided reading multiplies every amplitude by $\sqrt{2}$. The model is linear in the
#   irregularity, so every signal is $x = x_0 + \sqrt{2}\,(x_1 - x_0)$, with $x_1$ the
#   one-sided realisation and $x_0$ the crossing of the smooth rail: the convention costs one
#   smooth run per speed (`ttb.analysis.randomness.superposed`, exact under the same
#   linearity as the batching, and tested against a direct two-sided run).
#
# That gives $9 \times 6 = 54$ combinations, each with the same 12 realisations at 195,
# 292.5, 480 and 585 km/h. {numref}`fig-rand-joint` shows three findings in every
# combination; the table after it gives the main effect of each decision (the mean of the
# finding at each of its levels over the design) and the range over the combinations.

# %% tags=["hide-input"]
J = D["joint"]
JR = J["rows"]


def mlab(m):
    fa, fb = m["f_a"], m["f_b"]
    return f"{fa:g}/{fb:g} Hz\n{m['l_re']:g} m\n{m['rail_ends']}"


def ilab(i):
    side = "1-sided" if i["convention"] == "one-sided" else "2-sided"
    return f"{side}, {2 * np.pi / i['n_max']:g} m"


ok = [r for r in JR if r["p_pattern_lo"] is not None]
n_j = J["n_samples"]
print(f"{len(JR)} combinations, {len(ok)} with a result, {n_j} realisations each")

# %% tags=["hide-input"] mystnb={"figure": {"caption": "Three findings in each of the 54 combinations of the joint study (converged setting, 12 realisations each): the fraction of realisations with the energy below 15 Hz ordered $E_{585} > E_{195} > E_{292.5}$ (top); the ratio $\\bar E_{480} / \\bar E_{585}$ of the mean total energies, which must exceed 1 for the total-energy maximum to sit at 480 km/h (middle); the fraction of realisations with $E_{480} > E_{585}$ (bottom). Columns: the nine matrix runs ($f_a / f_b$, $l_{re}$, rail ends); markers: the irregularity decisions (one- or two-sided, shortest wavelength $2\\pi / n_{max}$).", "name": "fig-rand-joint"}, "image": {"alt": "Three findings in 54 combinations of the modelling decisions: the pattern below 15 Hz holds everywhere, the 480 to 585 km/h energy ratio stays below one"}}
panels = (
    ("p_pattern_lo", "P(585 > 195 > 292.5 km/h below 15 Hz)", None, "fraction"),
    ("ratio_480_585", "mean total energy 480 / 585 km/h", 1.0, "ratio"),
    ("p_480_over_585", "P(total energy 480 > 585 km/h)", 0.5, "fraction"),
)
fig, axs = plt.subplots(3, 1, figsize=(11, 10), sharex=True)
for ax, (key, title, ref, unit) in zip(axs, panels, strict=True):
    prand.plot_joint(
        JR,
        key,
        ax=ax,
        reference=ref,
        title=title,
        matrix_label=mlab,
        irregularity_label=ilab,
    )
    ax.set_ylabel(unit)
    if unit == "fraction":
        ax.set_ylim(-0.05, 1.05)
for ax in axs[1:]:
    ax.get_legend().remove()
fig.tight_layout()
plt.show()

# %% tags=["hide-input"]
KEYS = (
    ("p_pattern_lo", "P(pattern below 15 Hz)", "{:.2f}"),
    (f"{LO}_585", "mean energy below 15 Hz, 585 km/h", "{:.3f}"),
    ("ratio_480_585", "total 480 / 585 km/h", "{:.2f}"),
    ("p_480_over_585", "P(total 480 > 585 km/h)", "{:.2f}"),
)
names = {
    "f_a": "rail Rayleigh $f_a$ (Hz)",
    "f_b": "rail Rayleigh $f_b$ (Hz)",
    "l_re": "rail element $l_{re}$ (m)",
    "rail_ends": "rail ends",
    "convention": "irregularity convention",
    "n_max": "cut-off $n_{max}$ (rad/m)",
}
eff = {k: rnd.main_effects(JR, k) for k, _, _ in KEYS}
head = "| decision | level | " + " | ".join(t for _, t, _ in KEYS) + " |"
lines = [head, "|---|---|" + "---|" * len(KEYS)]
for d, label in names.items():
    for lv in eff[KEYS[0][0]][d]:
        cells = [f.format(eff[k][d][lv]) for k, _, f in KEYS]
        lv_txt = f"{float(lv):.3g}" if d == "n_max" else lv
        lines.append(f"| {label} | {lv_txt} | " + " | ".join(cells) + " |")
rng_cells = []
for k, _, f in KEYS:
    vals = [r[k] for r in ok]
    rng_cells.append(f"{f.format(min(vals))} to {f.format(max(vals))}")
lines.append(f"| **all {len(ok)}** | range | " + " | ".join(rng_cells) + " |")
holds = sum(r["pattern_lo_of_means"] for r in ok)
above = sum(r["ratio_480_585"] > 1 for r in ok)
Markdown(
    "Main effects: the mean of each finding at each level of a decision, over the "
    f"combinations that hold it; last row, the range over the {len(ok)} combinations. "
    f"The means order 585 > 195 > 292.5 km/h below 15 Hz in {holds} of {len(ok)} "
    f"combinations; the mean total energy at 480 km/h exceeds that at 585 km/h in "
    f"{above} of {len(ok)}.\n\n" + "\n".join(lines)
)

# %% [markdown]
# The claims of Section 3.3 need the wavelet measures of every realisation at the ten speeds
# of Figs. 7-10, the costliest reduction of all, so they run on the same nine matrix runs,
# one- and two-sided (cut-off 1 m), over seed 0 and two further realisations: 18
# combinations of three tracks. Next to the verdict of seed 0 at the book's choice and the
# probability over 20 realisations from the claims section: the range of the probability
# over the 18 combinations, and in how many of them most of the three tracks agree with the
# seed-0 verdict.

# %% tags=["hide-input"]
JC = D["joint_claims"]
good = [r for r in JC["rows"] if r["claims"] is not None]
base = {(c["figure"], c["claim"]): c for c in D["claims"]["rows"]}
lines = [
    "| Fig. | claim (Section 3.3) | seed 0 | probability (20 realisations) | "
    f"range over the {len(good)} combinations | majority agrees with seed 0 |",
    "|---|---|---|---|---|---|",
]
for c in good[0]["claims"]:
    key = (c["figure"], c["claim"])
    b = base[key]
    ref = b["reference_holds"]
    ps = [
        next(x for x in r["claims"] if (x["figure"], x["claim"]) == key)["probability"]
        for r in good
    ]
    agree = sum((p > 0.5) == ref for p in ps)
    lines.append(
        f"| {c['figure']} | {c['claim']} | {'holds' if ref else 'fails'} | "
        f"{b['probability']:.2f} | {min(ps):.2f}-{max(ps):.2f} | {agree} of {len(ps)} |"
    )
print(
    f"{len(JC['rows'])} combinations, {len(good)} with a result, "
    f"{JC['n_samples']} realisations each"
)
Markdown("\n".join(lines))

# %% [markdown]
# ## The runs as labelled arrays
#
# Every run here is an array over (speed, realisation): `ttb.to_xarray` gives its axes
# names, so that statistics read as what they are, and `ttb.to_netcdf` stores it with the
# model's parameters, the ttb version, the git commit and the command as attributes (the
# optional dependency `ttb[xarray]`). Batched realisations and sweeps get a time axis too:
# dims (speed, sample, time).

# %%
ds = ttb.to_xarray(MC["grid"], command="book: randomness chapter")
band = ds["energy"].quantile([0.05, 0.95], dim="sample")
e585 = ds["energy"].swap_dims(speed="speed_kmh").sel(speed_kmh=585.0)
print(dict(ds.sizes), list(ds.data_vars))
print(f"5-95 % of the total energy at 585 km/h: {float(e585.quantile(0.05)):.3f}-"
      f"{float(e585.quantile(0.95)):.3f} m^2/s^3 over {ds.sizes['sample']} tracks")
