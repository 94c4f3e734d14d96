"""``trackforce fit``: the subcommand (``add_parser`` registers it, ``main`` runs it).

Exit status: 0 the fit finished (warnings, e.g. a parameter not identifiable, are printed on
stderr but do not fail it); 2 bad input (scenario, log, options: a short message naming the
file, line and column or the option); 3 the scenario as written does not run.
"""

from __future__ import annotations

import argparse
import sys

from ..cli.console import error
from ..cli.exits import EXIT_BAD_INPUT, EXIT_NON_FINITE, EXIT_OK


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``fit`` on an argparse ``subparsers`` object; sets ``command=main``."""
    from ..cli.parsers import subcommand
    from .free import DEFAULT_SIGMA, TIME_OFFSET
    from .solve import LOSSES

    p = subcommand(
        subparsers, "fit", "fit terrain or vehicle parameters to a measured run",
        """Fit scenario keys (e.g. terrain.friction, terrain.shear_modulus) so that the scenario,
        driven by its recorded [input], matches a measured log: weighted least squares of
        simulated minus measured columns. Prints the fitted values with standard errors
        (corrected for correlated residuals), their correlations, the RMS per column before
        and after, and a warning for a parameter the run cannot identify. Needs scipy
        (trackforce[fit]).""",
        examples=["trackforce fit examples/fit/step_steer.toml --log examples/fit/step_steer_log.csv \\",
                  "    --free terrain.friction,terrain.shear_modulus --out out/fit/fitted.toml --report out/fit/"],
        status="0 fitted, 2 bad input, 3 the scenario as written does not run")
    p.add_argument("scenario", metavar="S.toml", help="the scenario of the recorded run (its [input] "
                   "the recorded track or sprocket speeds)")
    p.add_argument("--log", required=True, metavar="MEASURED.csv",
                   help="the measured log: a column t [s] and any output columns (sensor_x, "
                        "sensor_y, yaw, vx, omega ...), SI; an empty cell is 'not measured'")
    p.add_argument("--free", required=True, action="append", metavar="KEY[=LOW:HIGH],...",
                   help="scenario keys to fit, comma-separated, with bounds (default: the key's "
                        f"physical range); {TIME_OFFSET}: the log's delay behind the inputs [s]")
    p.add_argument("--sigma", action="append", metavar="COLUMN=NOISE,...",
                   help="measurement noise per column, SI (default: "
                        + ", ".join(f"{k} {v:.3g}" for k, v in DEFAULT_SIGMA.items()) + ")")
    p.add_argument("--loss", default="linear", choices=LOSSES,
                   help="linear: least squares; the others are robust to outliers")
    p.add_argument("--loss-scale", type=float, default=3.0, metavar="N",
                   help="residuals beyond N noise units count less with a robust loss (default 3)")
    p.add_argument("--out", metavar="FITTED.toml", help="write the scenario with the fitted values")
    p.add_argument("--report", metavar="DIR", help="write DIR/fit.json and DIR/fit.png")
    p.add_argument("--validate", metavar="OTHER.toml", help="a second recorded manoeuvre to "
                   "predict with the fitted values (needs --validate-log)")
    p.add_argument("--validate-log", metavar="OTHER.csv", help="the measured log of --validate")
    p.add_argument("--pool", default="threads", choices=("threads", "processes"),
                   help="where the Jacobian's runs go in parallel (default threads)")
    p.add_argument("--workers", type=int, metavar="N", help="parallel runs (default: the cores)")
    p.add_argument("--max-iterations", type=int, default=50, metavar="N",
                   help="most residual evaluations of the optimiser (default 50)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors and warnings")
    p.set_defaults(command=main)
    return p


def main(args: argparse.Namespace) -> int:
    """Run ``trackforce fit`` with parsed ``args``; the exit status."""
    from ..scenario.runner import DivergedError
    from ..scenario.spec import ScenarioError
    from .errors import FitError
    from .fitting import fit
    from .report import summary_lines

    try:
        result = fit(args.scenario, args.log, args.free, sigma=args.sigma, loss=args.loss,
                     loss_scale=args.loss_scale, pool=args.pool, workers=args.workers,
                     max_iterations=args.max_iterations, validate=args.validate,
                     validate_log=args.validate_log, out=args.out, report=args.report)
    except (FitError, ScenarioError) as err:
        error(str(err))
        return EXIT_BAD_INPUT
    except DivergedError as err:
        error(str(err))
        return EXIT_NON_FINITE
    if not args.quiet:
        print("\n".join(summary_lines(result)), flush=True)
    for w in result.warnings:
        print(f"trackforce: warning: {w}", file=sys.stderr, flush=True)
    return EXIT_OK
