"""The device comparison of the report: designs, ride tables, ranking and findings.

Markdown pieces of ``carbody run``'s report.md (studies.report.run_report) from the results of
studies.analyses.device_variants and the designs of studies.run.run_designs: the realisable values
where a result has them (semi-active forces realised), else the linear ones.
"""

from ..analyses.device_systems import at_nearest_speed

__all__ = ["TIE", "active_section", "conclusions", "designs_section", "device_table",
           "ranking_section", "realisation_section", "ride_tables", "speeds_of"]


TIE = 1e-3  # realisable centre RMS values within 0.1 % rank alike in the conclusions


def _cell(value, digits):
    return "n/a" if value is None else f"{value:.{digits}f}"


def speeds_of(devices):
    """The speeds (km/h) of the device results (all share them)."""
    return next(iter(devices.values()))["speeds_kmh"]


def _realisable(r, key):
    """The realisable values of ``key`` (``rms_mps2`` or ``sperling``) if computed, else linear."""
    return r.get(f"realisable_{key}") or r[key]


def device_table(devices, key, point, digits):
    """Markdown table of ``key`` at output ``point`` per device and speed (realisable)."""
    speeds = speeds_of(devices)
    lines = ["| device | kind | " + " | ".join(f"{v:g} km/h" for v in speeds) + " |",
             "|:---|:---|" + "---:|" * len(speeds)]
    for name, r in devices.items():
        cells = [_cell(None if v is None else v[point], digits) for v in _realisable(r, key)]
        lines.append(f"| {name} | {r.get('kind', '')} | " + " | ".join(cells) + " |")
    return lines


def _span(values, digits=3):
    values = [v for v in values if v is not None]
    if not values:
        return "n/a"
    lo, hi = min(values), max(values)
    return f"{lo:.{digits}g}" if f"{lo:.{digits}g}" == f"{hi:.{digits}g}" else \
        f"{lo:.{digits}g}-{hi:.{digits}g}"


def _parameter(design, key):
    p = design.get("parameters") or design.get("base_parameters")
    paper = design.get("paper_parameters")
    cell = f"{p[key]:.4g}"
    if paper is not None and f"{paper[key]:.4g}" != cell:
        cell += f" (paper {paper[key]:.4g})"
    return cell


def ride_tables(results):
    """Each variant's ride of a run as its JSON contract (:meth:`DeviceRide.to_json`)."""
    return {name: ride.to_json() for name, ride in results.devices.items()}


def designs_section(results):
    """The designs used: passive parameters, LQR weights per speed, and what tuning gained."""
    designs, devices = results.designs, ride_tables(results)
    if not designs or not designs["devices"]:
        return []
    tuned = designs["designs"] == "tuned"
    how = (f"tuned for this body on `{designs['objective']}` (`tuning:` section; "
           "`carbody run --designs paper` runs the papers' designs)" if tuned else
           "the papers' designs (Wang et al. 2022's PT, the configured PIB, Wang et al. 2022's "
           "LQR weights; `carbody run` without `--designs paper` tunes them for this body)")
    lines = ["## Device designs", "", f"Designs: {how}.", "",
             "| variant | kind | k (N/m) | c (N s/m) | b (kg) | objective: paper -> tuned |",
             "|:---|:---|---:|---:|---:|:---|"]
    for name, d in designs["devices"].items():
        objective = d.get("objective")
        if objective is None:
            change = "not tuned"
        elif isinstance(objective["paper"], list):
            change = (f"per speed, {_span(objective['paper'], 4)} -> "
                      f"{_span(objective['tuned'], 4)}")
        else:
            change = f"{objective['paper']:.4g} -> {objective['tuned']:.4g}"
        kind = devices.get(name, {}).get("kind", "")
        lines.append(f"| {name} | {kind} | {_parameter(d, 'stiffness')} | "
                     f"{_parameter(d, 'damping')} | {_parameter(d, 'inertance')} | {change} |")
    if "LQG" in devices:
        lines.append("| LQG | active | the passive PIB vehicle | | | Khadanga and Lee's weights, "
                     "not tuned |")
    lqr = {n: d for n, d in designs["devices"].items() if "weights" in d}
    if lqr:
        speeds = speeds_of(devices)
        lines += ["", "LQR output weights q1, q2, q3 (on z_b'', theta_b'', the device's "
                  "acceleration; force weight 1e-9 1/N^2):", "",
                  "| variant | " + " | ".join(f"{v:g} km/h" for v in speeds) + " |",
                  "|:---|" + ":---|" * len(speeds)]
        for name, d in lqr.items():
            cells = []
            for kmh in speeds:
                q = at_nearest_speed(d["weights"], kmh)
                cells.append("none" if q is None else ", ".join(f"{w:.2g}" for w in q))
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines + [""]


def realisation_section(devices):
    """Linear against realised semi-active force, per variant and speed."""
    semi = {n: r for n, r in devices.items() if any(r.get("realisation") or [])}
    if not semi:
        return []
    lines = ["### Semi-active: linear LQR force against the realisable force", "",
             "| variant | km/h | RMS linear | RMS realisable | +- | Wz linear | Wz realisable | "
             "force linear (N) | force realised (N) | injects | clipped | track (km) |",
             "|:---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, r in semi.items():
        for k, kmh in enumerate(r["speeds_kmh"]):
            q = r["realisation"][k]
            if q is None:
                lines.append(f"| {name} | {kmh:g} | n/a | n/a | | | | | | | | |")
                continue
            lines.append(
                f"| {name} | {kmh:g} | {r['rms_mps2'][k][0]:.4f} | "
                f"{r['realisable_rms_mps2'][k][0]:.4f} | {100 * q['ratio_error'][0]:.2g} % | "
                f"{r['sperling'][k][0]:.3f} | {r['realisable_sperling'][k][0]:.3f} | "
                f"{q['linear_force_rms_n'][0]:.3g} | {q['realised_force_rms_n'][0]:.3g} | "
                f"{100 * q['power_injection_share'][0]:.0f} % | "
                f"{100 * q['clipped_share'][0]:.1f} % | {q['length_m'] / 1e3:.1f} |")
    ranges = any(r.get("ranges") for r in semi.values())
    lines += ["", "Centre values (RMS in m/s^2). The realisable force is the LQR demand clipped "
              "to what the device's adjustable damper (and, SAIB, inerter) can give, the totals "
              + "; ".join(_ranges(n, r["ranges"]) for n, r in semi.items() if r.get("ranges"))
              + "; "
              "run in the time domain on a seeded random track of the configured spectrum. The "
              "realisable value is the PEM value of the linear loop times the realised-to-linear "
              "ratio on that track; +- is the ratio's standard error (batch means, below 2 % by "
              "construction). *injects*: share of time the linear demand would inject power; "
              "*clipped*: share of time the realised force differs from it." if ranges else "",
              ""]
    return lines


def _ranges(name, ranges):
    c, b = ranges["damping_n_s_per_m"], ranges["inertance_kg"]
    text = f"{name}: c in [{c[0]:.4g}, {c[1]:.4g}] N s/m"
    return text + (f", b in [{b[0]:.4g}, {b[1]:.4g}] kg" if b[1] > 0 else ", no inerter")


def active_section(devices):
    """Force and power of the active variants (ideal actuators), per speed."""
    active = {n: r for n, r in devices.items() if r.get("kind") == "active"
              and any(r["force_rms_n"])}
    if not active:
        return []
    lines = ["### Active: actuator force and power", "",
             "| variant | km/h | force RMS (N) | mean power (W) | mean abs. power (W) | "
             "injects |", "|:---|---:|---:|---:|---:|---:|"]
    for name, r in active.items():
        for k, kmh in enumerate(r["speeds_kmh"]):
            if r["force_rms_n"][k] is None:
                lines.append(f"| {name} | {kmh:g} | n/a | n/a | n/a | n/a |")
                continue
            lines.append(f"| {name} | {kmh:g} | "
                         + " / ".join(f"{f:.3g}" for f in r["force_rms_n"][k]) + " | "
                         + " / ".join(f"{p:.3g}" for p in r["mean_power_w"][k]) + " | "
                         + " / ".join(f"{p:.3g}" for p in r["absolute_power_w"][k]) + " | "
                         + " / ".join(f"{100 * x:.0f} %" for x in r["injection_share"][k])
                         + " |")
    lines += ["", "Per actuator (one per bogie), from the PEM covariance of the linear loop in "
              "the physical convention: mean power E[F v] (> 0: the actuator delivers energy "
              "on average), E|F v|, and the share of time it delivers (F v > 0; Sheppard's "
              "formula for Gaussian F and v). An ideal actuator: a semi-active damper cannot "
              "give these forces.", ""]
    return lines


def _ranking(devices, k, key="rms_mps2"):
    """[(name, value)] of the variants at speed index k, best (lowest centre value) first."""
    values = [(n, _realisable(r, key)[k][0]) for n, r in devices.items()
              if _realisable(r, key)[k] is not None]
    return sorted(values, key=lambda item: item[1])


def ranking_section(devices):
    """The variants per speed by their realisable centre RMS, lowest first (Markdown)."""
    speeds = speeds_of(devices)
    n = len(devices)
    lines = ["### Ranking by the realisable centre RMS", "",
             "| km/h | " + " | ".join(f"{i + 1}." for i in range(n)) + " |",
             "|---:|" + ":---|" * n]
    for k, kmh in enumerate(speeds):
        cells = [f"{name} {value:.4f}" for name, value in _ranking(devices, k)]
        lines.append(f"| {kmh:g} | " + " | ".join(cells + [""] * (n - len(cells))) + " |")
    return lines + ["", "Centre RMS vertical acceleration (m/s^2), semi-active forces realised; "
                    "LQG is active.", ""]


def _change(devices, a, b, key="rms_mps2"):
    """Percent change of a's realisable centre value against b's, per speed (None dropped)."""
    return [100 * (ra[0] / rb[0] - 1) for ra, rb in
            zip(_realisable(devices[a], key), _realisable(devices[b], key), strict=True)
            if ra is not None and rb is not None]


def _pct_span(change):
    lo, hi = min(change), max(change)
    return f"{lo:+.1f} %" if f"{lo:+.1f}" == f"{hi:+.1f}" else f"{lo:+.1f} .. {hi:+.1f} %"


def conclusions(results):
    """One sentence per finding of a run, as Markdown list items."""
    devices, conv = ride_tables(results), results.convergence
    designs = results.designs or {"designs": None, "devices": {}}
    return [*_ranking_findings(devices), *_design_findings(designs, results.config.tuning.bounds),
            *_device_findings(devices), *_convergence_findings(conv)]


def _ranking_findings(devices):
    """Per speed: which realisable variant rides best, and what the active one would give."""
    lines = []
    for k, kmh in enumerate(speeds_of(devices)):
        ranked = _ranking(devices, k)
        if not ranked:
            continue
        realisable = [(n, v) for n, v in ranked if devices[n].get("kind") != "active"]
        name, value = realisable[0] if realisable else ranked[0]
        wz = _realisable(devices[name], "sperling")[k][0]
        alike = [n for n, v in realisable[1:] if v <= value * (1 + TIE)]
        who = (f"**{name}** rides best of the realisable variants" if not alike else
               ", ".join(f"**{n}**" for n in [name, *alike])
               + f" ride best of the realisable variants, alike within {100 * TIE:g} %")
        line = f"- {kmh:g} km/h: {who} (centre RMS {value:.4f} m/s^2, Sperling {wz:.3f})"
        active = [(n, v) for n, v in ranked if devices[n].get("kind") == "active"]
        if active and realisable:
            n_a, v_a = active[0]
            line += (f"; the active {n_a} would give {v_a:.4f} m/s^2 "
                     f"({100 * (v_a / value - 1):+.1f} %)")
        lines.append(line + ".")
    return lines


def _design_findings(designs, bounds):
    """What tuning the passive devices gained, and an inertance left on its lower bound."""
    lines = []
    for name in ("PT", "PIB"):
        d = designs["devices"].get(name)
        if designs["designs"] == "tuned" and d and d.get("objective"):
            o, p = d["objective"], d["parameters"]
            gain = 100 * (o["tuned"] / o["paper"] - 1)
            lines.append(
                f"- Tuned for this body, the {name}'s objective ({designs['objective']}) goes "
                f"from {o['paper']:.4g} to {o['tuned']:.4g} ({gain:+.1f} %), with "
                f"k {p['stiffness']:.3g} N/m, c {p['damping']:.3g} N s/m"
                + (f", b {p['inertance']:.3g} kg" if name == "PIB" else "") + ".")
            if name == "PIB" and p["inertance"] <= bounds.inertance[0] * (1 + 1e-3):
                lines.append(f"- The tuned PIB puts its inertance on the lower bound of its "
                             f"search ({bounds.inertance[0]:g} kg): on this body an inerter "
                             "does not help the passive device.")
    return lines


def _device_findings(devices):
    """PIB against PT, the semi-active variants realised, the LQG's force and power, failures."""
    lines = []
    speeds = speeds_of(devices)
    if "PIB" in devices and "PT" in devices and _change(devices, "PIB", "PT"):
        lines.append(f"- PIB against PT: centre RMS {_pct_span(_change(devices, 'PIB', 'PT'))} "
                     "over the speeds.")
    for name, base in (("SAT", "PT"), ("SAIB", "PIB")):
        r = devices.get(name)
        if not r or base not in devices:
            continue
        real = [q for q in r.get("realisation") or [] if q is not None]
        if real:
            lin = [100 * (a[0] / b[0] - 1) for a, b in
                   zip(r["realisable_rms_mps2"], r["rms_mps2"], strict=True) if a is not None]
            force = _span([q["linear_force_rms_n"][0] for q in real])
            injects = _span([100 * q["power_injection_share"][0] for q in real], 2)
            lines.append(
                f"- {name}: the realisable force changes its linear LQR's centre RMS by "
                f"{_pct_span(lin)}; the linear force ({force} N RMS) would inject power "
                f"{injects} % of the time.")
        change = _change(devices, name, base)
        if change:
            verdict = (f"rides within 0.5 % of the passive {base} at every speed: the LQR on "
                       "Wang et al. 2022's outputs adds nothing here" if max(map(abs, change)) < 0.5
                       else f"against the passive {base}: centre RMS {_pct_span(change)}")
            lines.append(f"- {name} (realisable) {verdict}.")
    if "LQG" in devices and "PIB" in devices and _change(devices, "LQG", "PIB"):
        r = devices["LQG"]
        forces = [max(f) for f in r["force_rms_n"] if f]
        power = [max(p) for p in r["absolute_power_w"] if p]
        lines.append(f"- LQG (active) against the passive PIB: centre RMS "
                     f"{_pct_span(_change(devices, 'LQG', 'PIB'))}, with up to "
                     f"{max(forces):.3g} N RMS actuator force and {max(power):.3g} W mean "
                     "absolute power per actuator.")
    failed = {n: sum(e is not None for e in r["errors"]) for n, r in devices.items()}
    for name, count in failed.items():
        if count:
            lines.append(f"- {name}: no stabilising design at {count} of {len(speeds)} speeds "
                         "(see errors in results.json).")
    return lines


def _convergence_findings(conv):
    """How many modes are enough, and what the last mesh refinement changes."""
    lines = []
    lines.append(f"- Modes: **{conv.converged_n_modes}** elastic modes keep every RMS and "
                 f"Sperling value within {100 * conv.tolerance:g} % of "
                 f"{conv.n_modes[-1]} modes ({conv.converged_n_modes_residual} with "
                 "residual-flexibility modes).")
    mesh = conv.mesh
    if mesh:
        change = max(mesh.change_finest_percent)
        lines.append(f"- Mesh: the last refinement changes the tracked frequencies by up to "
                     f"{change:.2g} % (observed orders: "
                     + ", ".join("-" if p is None else f"{p:.1f}" for p in mesh.observed_order)
                     + ").")
    return lines
