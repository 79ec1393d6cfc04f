#!/usr/bin/env python3
"""Local model of docs/ib.md §12: one wall point of true mass 1 (Δt = 1) under a force of
stiffness a and damping c, with the midpoint predictor and an implicit correction that assumes
the mass θ. Prints the worst growth factor per step over a range of (a, c) for three forms:
  full  F = F_e/(1 + βa + γc)                      (biased on a loaded wall)
  inc   F = F_old + (F_e − F_old)/(1 + βa + γc)    (keeps the load)
  acc   as inc with the predictor X + (Δt/2)(1.5Uⁿ − 0.5Uⁿ⁻¹)
β = 1/(4θ), γ = 1/(2θ). Growth by power iteration (no numpy needed)."""
import math


def growth(a, c, theta, form, n=600):
    x, u, up, f_old = 1.0, 0.3, -0.2, 0.1
    beta, gam = 1 / (4 * theta), 1 / (2 * theta)
    logs = 0.0
    for _ in range(n):
        ue = 1.5 * u - 0.5 * up
        xh = x + 0.5 * (ue if form == "acc" else u)
        fe = -a * xh - c * (ue if form != "full" else u)
        den = 1 + beta * a + gam * c
        f = fe / den if form == "full" else f_old + (fe - f_old) / den
        un = u + f
        x, up, u, f_old = x + 0.5 * (u + un), u, un, f
        nrm = math.sqrt(x * x + u * u + up * up + f_old * f_old)
        logs += math.log(nrm)
        x, u, up, f_old = x / nrm, u / nrm, up / nrm, f_old / nrm
    return math.exp(logs / n)


for form in ["full", "inc", "acc"]:
    for theta in [0.25, 0.5, 0.8, 1.0, 1.2, 2.0]:
        worst, where = 0.0, None
        for ia in range(-8, 33):
            a = 10 ** (ia / 4)
            for c in [0.0] + [10 ** (ic / 2) for ic in range(-4, 13)]:
                g = growth(a, c, theta, form)
                if g > worst:
                    worst, where = g, (a, c)
        print(f"{form} θ = {theta}: worst growth {worst:.4f} at (a, c) = {where}")
