# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The CLI's ``--certificates-json PATH`` (doc/certificates.md): the exported certificates of a
run as JSON Lines, one JSON object per line and per certified point, in point order:

    {"point_id": "17", "kind": 1, "centers": [[...], ...], "bearings": [[...], ...], "point": [x, y, z],
     "mu": [...], "l": [[...], ...], "tau": ..., "lowerBound": ...}

the fields of fisheyetri.Certificate (opencv2/fisheyetri/certificate.hpp states what they prove)
with the point's label. Numbers are Python's repr of the doubles (the shortest text that reads
back to the same double), so a reader gets the certificate bit for bit; they are always finite.
Points without a certificate (not certified, or certified by a step whose certificates are not
exported) have no line. test/certificate_checker.py reads such a file and checks every line."""

import argparse
import json
from typing import Any, Dict, Optional, Sequence, TextIO

FIELDS = ("kind", "centers", "bearings", "point", "mu", "l", "tau", "lowerBound", "proof")


def add_option(parser: argparse.ArgumentParser, more: str = "") -> None:
    parser.add_argument(
        "--certificates-json", metavar="PATH", default=None,
        help="also write the certificate of every certified point here, as JSON Lines (one object per point: "
        "point_id and the fields of fisheyetri.Certificate, exact doubles; kinds 1, 2 and 4, "
        "opencv2/fisheyetri/certificate.hpp); turns on exportCertificates" + more)


def record(point_id: Any, certificate: Any) -> Dict[str, Any]:
    """The JSON object of one certificate: point_id, then the Certificate's fields as lists."""
    out: Dict[str, Any] = {"point_id": point_id}
    for name in FIELDS:
        value = getattr(certificate, name)
        out[name] = value.tolist() if hasattr(value, "tolist") else value
    return out


def write_jsonl(f: TextIO, point_ids: Sequence[Any], certificates: Sequence[Optional[Any]]) -> int:
    """One line per certificate that is not None (certificates aligned with point_ids); returns the
    number of lines. json.dumps writes floats with repr: they read back to the same doubles."""
    if len(point_ids) != len(certificates):
        raise ValueError(f"{len(point_ids)} point ids for {len(certificates)} certificates")
    written = 0
    for label, c in zip(point_ids, certificates):
        if c is None:
            continue
        f.write(json.dumps(record(label, c), allow_nan=False, separators=(",", ":")) + "\n")
        written += 1
    return written
