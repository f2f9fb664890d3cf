# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The settings block of the command line, shared by ``fisheyetri triangulate`` and ``fisheyetri
retriangulate``: the options that map to TriangulationParams fields (``--method``,
``--max-angular-error``, ``--inlier-rule``, ``--min-triangulation-angle``), their choices, ranges and
help from the settings table (``fisheyetri.triangulationParamFields()``), and the keywords they give.

Angles are degrees on the command line and radians in the fields; a method or rule is named in
lower case with dashes (``at-point-msac`` for INLIERS_AT_POINT_MSAC).
"""

from __future__ import annotations

import argparse
import math
from typing import Any, Dict, List, Optional, Tuple

import fisheyetri as ft

from .errors import one_line
from .io import InputError

# The command line's angle options: flag -> field (degrees on the command line, radians in the field).
ANGLE_OPTIONS = {"--max-angular-error": "maxAngularError", "--min-triangulation-angle": "minTriangulationAngle"}
# The order of --method's choices in the help (the table lists them as the enum does).
_METHOD_ORDER = ("auto", "sdp", "local", "algebraic")


def field(name: str) -> Dict[str, Any]:
    """The settings table's row of the field `name`."""
    for row in ft.triangulationParamFields():
        if row["name"] == name:
            return dict(row)
    raise KeyError(name)


def choice_names(name: str, prefix: str) -> Dict[str, Tuple[int, str]]:
    """An enum field's choices by their command-line name: {"at-point-msac": (value, doc), ...}."""
    return {c[0][len(prefix):].lower().replace("_", "-"): (int(c[1]), str(c[2])) for c in field(name)["choices"]}


_METHODS = choice_names("method", "METHOD_")
METHODS = tuple(m for m in _METHOD_ORDER if m in _METHODS) + tuple(m for m in _METHODS if m not in _METHOD_ORDER)
# --inlier-rule name -> TriangulationParams.inlierRule.
INLIER_RULES = {name: value for name, (value, _) in choice_names("inlierRule", "INLIERS_").items()}


def _cli_words(text: str) -> str:
    """A table text with the enum constants written as the command line names them."""
    for name in sorted(INLIER_RULES, key=len, reverse=True):
        text = text.replace("INLIERS_" + name.upper().replace("-", "_"), name)
    return text


def degrees_range(name: str) -> str:
    """An angle field's range in degrees, as the table's ends say: "in [0, 90) degrees"."""
    row = field(name)
    lo, hi = math.degrees(row["low"]), math.degrees(row["high"])
    return (f"in {'(' if row['lowOpen'] else '['}{lo:.15g}, {hi:.15g}{')' if row['highOpen'] else ']'} degrees")


def method_code(name: str) -> Tuple[int, str]:
    """METHOD_* and its name for a --method name (auto, sdp, local, algebraic)."""
    code = _METHODS[name][0]
    return code, ft.methodToString(code)


def add_settings_options(parser: argparse.ArgumentParser, *, max_angular_error: float, meaning: Dict[str, str],
                         views: str = "views") -> None:
    """Adds --method, --max-angular-error, --inlier-rule and --min-triangulation-angle to `parser`.
    `max_angular_error`: the front end's default (degrees); `meaning`: each angle flag's first
    words in this front end (what it does to the output); `views`: what a track's elements are
    called ("views", "observations"). Ranges, choices and their descriptions come from the table."""
    parser.add_argument("--method", choices=METHODS, default="auto",
                        help=", ".join(f"{m} ({_METHODS[m][1]})" for m in METHODS) + "; default auto")
    parser.add_argument(
        "--max-angular-error", type=float, default=max_angular_error, metavar="DEG",
        help=f"{meaning['--max-angular-error']} ({degrees_range('maxAngularError')}; which {views}: --inlier-rule; "
             f"0 = off; default {max_angular_error:g})")
    default_rule = next(n for n, v in INLIER_RULES.items() if v == int(ft.TriangulationParams().inlierRule))
    rules = choice_names("inlierRule", "INLIERS_")
    parser.add_argument(
        "--inlier-rule", choices=list(INLIER_RULES), default=default_rule,
        help="with --max-angular-error: " + ", ".join(
            f"{n} ({_cli_words(doc).replace('views', views)})" for n, (_, doc) in rules.items())
        + f"; default {default_rule}")
    parser.add_argument(
        "--min-triangulation-angle", type=float, default=0.0, metavar="DEG",
        help=f"{meaning['--min-triangulation-angle']} ({degrees_range('minTriangulationAngle')}; default 0)")


def triangulation_settings(max_angular_error_deg: float, min_triangulation_angle_deg: float,
                           inlier_rule: int) -> Dict[str, Any]:
    """The TriangulationParams keywords of the angle options (degrees) and an inlier rule."""
    return {
        "maxAngularError": math.radians(max_angular_error_deg),
        "minTriangulationAngle": math.radians(min_triangulation_angle_deg),
        "inlierRule": int(inlier_rule),
    }


def settings_of(args: argparse.Namespace) -> Tuple[int, str, Dict[str, Any]]:
    """(method, its name, the other TriangulationParams keywords) of parsed options, checked by
    TriangulationParams.check(): a value out of range is an InputError naming the flag and the
    field's range (check()'s message)."""
    method, method_name = method_code(args.method)
    settings = triangulation_settings(args.max_angular_error, args.min_triangulation_angle,
                                      INLIER_RULES[args.inlier_rule])
    try:
        ft.TriangulationParams(method=method, **settings).check()
    except ft.error as e:
        message = one_line(e)
        flag: Optional[str] = next((f for f, name in ANGLE_OPTIONS.items() if name in message), None)
        raise InputError(f"{flag or '--inlier-rule'}: {message}") from None
    return method, method_name, settings


def option_fields() -> List[Tuple[str, str]]:
    """(flag, field) of every option of the block that maps to a TriangulationParams field."""
    return [("--method", "method"), *ANGLE_OPTIONS.items(), ("--inlier-rule", "inlierRule")]
