"""``--report D``: ``D/fit.json`` (everything the fit found) and ``D/fit.png`` (measured
against simulated, before and after the fit, and the residuals over time). The picture needs
matplotlib (``fit`` checks for it before any run)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from ..outfile import OutputFile
from ..physics.outputs import unit
from .errors import FitError
from .free import TIME_OFFSET

PATHS = (("sensor_x", "sensor_y"), ("x", "y"))
"""Column pairs drawn as a ground path, the first pair the log has."""


def write_report(result, folder) -> None:
    """Write fit.json and fit.png into ``folder`` (created if missing)."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with OutputFile(folder / "fit.json") as f, f.open("w") as fh:
            json.dump(result.summary(), fh, indent=2)
            fh.write("\n")
    except OSError as err:
        raise FitError(f"--report: cannot write {folder / 'fit.json'}: {err.strerror or err}") from None
    import matplotlib   # fit() checked that it is there

    matplotlib.use("Agg")
    fig = _figure(result)
    try:
        with OutputFile(folder / "fit.png") as f:
            fig.savefig(f.stage(), dpi=110, format="png")
    except OSError as err:
        raise FitError(f"--report: cannot write {folder / 'fit.png'}: {err.strerror or err}") from None
    finally:
        import matplotlib.pyplot as plt
        plt.close(fig)


PANEL_COLUMNS = 3
"""Panels per row of ``fit.png``: the path, each fitted column against time, the residuals."""


def _figure(result):
    """The report's picture: per case (the fit, the validation) the measured path and each
    measured column against the run before and after the fit, and the residuals, three panels
    a row, every axis with its unit."""
    import matplotlib.pyplot as plt

    res = result.residuals
    offset = result.values.get(TIME_OFFSET, 0.0)
    cases = [("fit", res, result.run_before, result.run_after, offset)]
    if result.validation is not None:
        v = result.validation
        cases.append(("validation", v.residuals, v.run_before, v.run_after, 0.0))
    rows = [math.ceil((len(r.columns) + 2) / PANEL_COLUMNS) for _, r, *_ in cases]
    fig, axes = plt.subplots(sum(rows), PANEL_COLUMNS, figsize=(4.2 * PANEL_COLUMNS, 3.4 * sum(rows)), squeeze=False)
    at = 0
    for n, (label, r, before, after, off) in zip(rows, cases):
        panels = list(axes[at:at + n].reshape(-1))
        at += n
        _path_panel(panels[0], label, r, before, after)
        for ax, c in zip(panels[1:], r.columns):
            ax.plot(r.times[c], r.measured[c], ".", ms=3, color="k", label="measured")
            ax.plot(r.times[c], r.simulated(before, c), color="tab:red", label="before")  # offset 0
            ax.plot(r.times[c], r.simulated(after, c, off), color="tab:blue", label="after")
            ax.set(title=f"{label}: {c}", xlabel="t [s]", ylabel=_label(c))
            ax.legend(fontsize=7)
        ax = panels[len(r.columns) + 1]
        for c in r.columns:
            scale = r.sigma[c] if label == "fit" else 1.0
            ax.plot(r.times[c], (r.simulated(after, c, off) - r.measured[c]) / scale, lw=0.8, label=c)
        ax.set(title=f"{label}: residuals after the fit", xlabel="t [s]",
               ylabel="residual [noise units]" if label == "fit" else "residual [SI: m, rad]")
        ax.legend(fontsize=7)
        for ax in panels[len(r.columns) + 2:]:
            ax.axis("off")
    title = ", ".join(f"{k} = {v:.4g} ± {_se(result.std_error[k])}" for k, v in result.values.items())
    fig.suptitle(f"trackforce fit: {title}", fontsize=10)
    fig.tight_layout()
    return fig


def _label(column: str) -> str:
    u = unit(column)
    return f"{column} [{u}]" if u else column


def _path_panel(ax, label, r, before, after):
    pair = next((p for p in PATHS if set(p) <= set(r.columns)), None)
    if pair is None:
        ax.axis("off")
        return
    cx, cy = pair
    ax.plot(r.measured[cx], r.measured[cy], ".", ms=3, color="k", label="measured")
    ax.plot(before[cx], before[cy], color="tab:red", label="before")
    ax.plot(after[cx], after[cy], color="tab:blue", label="after")
    ax.set(title=f"{label}: path ({cx}, {cy})", xlabel=_label(cx), ylabel=_label(cy), aspect="equal",
           adjustable="datalim")
    ax.legend(fontsize=7)


def _se(v: float) -> str:
    return f"{v:.2g}" if math.isfinite(v) else "inf"


def summary_lines(result) -> list[str]:
    """The fit as a few lines of text (what ``trackforce fit`` prints)."""
    res = result.residuals
    out = [f"{result.scenario} fitted to {result.log} ({', '.join(res.columns)}; {res.size} "
           f"samples, loss {result.loss}): {result.runs} runs, {result.iterations} iterations, "
           f"{result.wall_time:.1f} s"]
    width = max(len(k) for k in result.values)
    for k, v in result.values.items():
        out.append(f"  {k:<{width}}  {v:.6g} ± {_se(result.std_error[k])}  (white-noise ± "
                   f"{_se(result.std_error_white[k])}; start {result.start[k]:.6g})")
    keys = list(result.values)
    for i in range(len(keys)):
        for j in range(i):
            c = result.correlation[i, j]
            out.append(f"  correlation {keys[j]}, {keys[i]}: " + (f"{c:+.3f}" if math.isfinite(c) else "n/a"))
    for c in res.columns:
        out.append(f"  RMS {c}: {result.rms_before[c]:.4g} -> {result.rms_after[c]:.4g} "
                   f"(noise {result.sigma[c]:.3g}; {result.effective_samples[c]:.1f} effective samples)")
    if result.validation is not None:
        v = result.validation
        out.append(f"validation {v.scenario} with {v.log}: "
                   + "; ".join(f"RMS {c} {v.rms_before[c]:.4g} -> {v.rms_after[c]:.4g}" for c in v.rms_after))
    return out
