# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""Re-triangulation of a COLMAP model's tracks with the certified, outlier-robust observation path.

:func:`retriangulate_model` takes a read :class:`~fisheyetri.colmap_model.ColmapModel`, lifts every
track element through its image's camera (any COLMAP lens model, rays beyond 90 degrees included),
runs ``triangulateObservations`` with the consensus settings, and returns what the writer needs:
which points are kept, their new XYZ and ERROR (mean reprojection error in px over the kept
observations), which track elements stay linked, and the per-point certificate columns.

A point is kept when its estimate is finite, its status is OK or NOT_CERTIFIED (a valid estimate
the solver could not prove globally optimal; ``exact`` says which) and at least two observations
are inliers. Rejected observations leave the track; the observations of dropped points are all
unlinked. An observation whose pixel does not lift to a ray in its camera (outside the lens model's
valid region) is unlinked, so that it cannot take its point with it: the solve lifts every pixel
once (its viewStatus says which lift) and a point with such an observation is solved again without
it, so each point's result is the one of a solve on its lifting observations alone. (The progress
callback counts the points of the first solve, which include those.)

A track that holds the same image twice (COLMAP allows it: two point2Ds of one image linked to one
point) goes into the solve with one observation of that image, the one that agrees better with the
rest of the track. The whole of it is one C++ call (``fisheyetri.triangulateTracks``; the rows are
lifted, chosen and solved there, and the input model's reprojection errors computed on the way):

1. for each repeated image, the observation of lowest angular error at the input model's point (the
   first lifting one when that point is not finite); the track is solved with it, giving X1;
2. at X1, each repeated image's best-fitting other observation replaces the chosen one where it fits
   better there; a point with such a swap is solved once more (X2), and X2 (with the swapped
   observations) replaces X1 only if its score is lower: the MSAC score of the consensus,
   sum_i min(theta_i^2, tau^2) over the point's solved observations at the returned point (tau =
   maxAngularError; with tau = 0, no consensus, the plain sum of squares), infinite for a point that
   is not kept. A point whose choice already fits best at X1 (X1 may have been pulled toward it)
   has its closest alternative probed: one Newton step from X1 on the swapped rays within tau; it is
   solved once more (X2, kept on a lower score as above) only when the probe scores below X1.

(Until session 12 the first observation was solved first and every point with a repeated image was
solved twice; on the two real models of doc/hard_tail.md this rule scores lower in total, with a
lower mean reprojection error and the same certified share, with 4.7 to 20 times fewer second solves.)
``repeated_images="first"`` keeps the first lifting observation of each image (one solve).

The observations of a repeated image that are not chosen stay unlinked and are counted (``duplicates``;
``repeated_decided`` (point, image) pairs with two or more lifting observations were checked at a
finite X1, ``repeated_changed`` of them kept an observation other than the first, after
``repeated_resolved`` points were solved again).
"""

from __future__ import annotations

import math
import time
import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, TextIO

import numpy as np

import fisheyetri as ft

from .cli_settings import triangulation_settings
from . import record
from .colmap_model import ColmapModel, cameras_for_images

__all__ = ["RetriangulationResult", "retriangulate_model", "write_certificates", "summary_lines", "CERTIFICATE_COLUMNS"]

_LEGACY_CERTIFICATE_COLUMNS = ("point3D_id", "status", "exact", "cost", "bound", "num_inliers")
#: certificates.csv's columns: the historical ones, then every other per-point column of the point
#: record (fisheyetri.record: x, y, z, residual, ..., consensus_proven, solver_status, ...).
CERTIFICATE_COLUMNS = record.table_columns(_LEGACY_CERTIFICATE_COLUMNS)
KEEP_STATUSES = (int(ft.STATUS_OK), int(ft.STATUS_NOT_CERTIFIED))


@dataclass
class RetriangulationResult:
    """Per point (P, the model's rows): keep, xyz, error (px, NaN when dropped), status, exact,
    cost, bound, num_inliers; per track element (M): linked; and the summary figures (error_before and
    error_before_kept, the input model's, are properties computed on first access)."""

    keep: np.ndarray
    xyz: np.ndarray
    error: np.ndarray
    status: np.ndarray
    exact: np.ndarray
    cost: np.ndarray
    bound: np.ndarray
    num_inliers: np.ndarray
    linked: np.ndarray
    duplicates: int
    outside: int
    error_after: float
    seconds_triangulate: float
    columns: Dict[str, np.ndarray] = dataclasses.field(default_factory=dict)  # (P,) every record column (record.point_columns)
    solved: Optional[np.ndarray] = None  # (M,) bool: the element went into the solve (chosen for its image, lifts)
    repeated_decided: int = 0  # (point, image) pairs with two or more lifting observations and a finite X1
    repeated_changed: int = 0  # of those, the pairs that kept a later observation (X2 scored lower)
    repeated_resolved: int = 0  # points solved a second time (X2)
    seconds_repeated: float = 0.0  # 0.0 since session 12: the repeated images are decided inside the one C++ call (seconds_triangulate)
    repeated_rule: str = "best"  # retriangulate_model's repeated_images
    # (P,) the exported certificate of each point (fisheyetri.Certificate, None where none), from the
    # solve whose result the point keeps; None unless retriangulate_model(export_certificates=True).
    certificates: Optional[List[Any]] = None
    # The input model's reprojection errors (error_before, error_before_kept): the summary's, computed on
    # first access from these inputs (cameras, per element its image, the points, per element its point and
    # pixel), off the solve's time.
    _before_inputs: Optional[Any] = dataclasses.field(default=None, repr=False, compare=False)
    _before: Optional["tuple[float, float]"] = dataclasses.field(default=None, repr=False, compare=False)

    def _errors_before(self) -> "tuple[float, float]":
        if self._before is None:
            if self._before_inputs is None:
                self._before = (math.nan, math.nan)
            else:
                cameras, image_of, xyz, point_of, uv = self._before_inputs
                before = _reprojection_errors(cameras, image_of, _rows(xyz, point_of), uv)
                self._before = (_mean(before), _mean(before[self.linked]) if len(before) else math.nan)
                self._before_inputs = None
        return self._before

    @property
    def error_before(self) -> float:
        """Mean reprojection error (px) of the input model over all its observations (computed on first access)."""
        return self._errors_before()[0]

    @property
    def error_before_kept(self) -> float:
        """The same over the observations that stay linked (computed on first access)."""
        return self._errors_before()[1]


def _rows(a: np.ndarray, index: np.ndarray) -> np.ndarray:
    """a[index] for a 2-D or 3-D array, as a new C-contiguous array: np.take along axis 0 gives the same
    values several times faster than fancy indexing of a multi-dimensional array."""
    return np.take(a, index, axis=0)


def _stable_argsort_small(a: np.ndarray) -> np.ndarray:
    """np.argsort(a, kind="stable") of non-negative integers: by numpy's radix sort of uint16 (about ten
    times faster than its timsort of int64) when they fit, else in two stable passes of 16 bits each
    (the low digit, then the high one) below 2^32. A stable sort's permutation is unique, so the
    result is the same either way."""
    if len(a) and a.dtype.kind in "iu" and int(a.min()) >= 0:
        top = int(a.max())
        if top < 65536:
            return np.argsort(a.astype(np.uint16), kind="stable")
        if top < 2 ** 32:
            order = np.argsort((a & 0xFFFF).astype(np.uint16), kind="stable")
            return order[np.argsort((a[order] >> 16).astype(np.uint16), kind="stable")]
    return np.argsort(a, kind="stable")


class _ImageGroups:
    """The rows of each image in one sort: `order` (the rows by image, each image's rows in row
    order) and [start, end) slices of it, one projectPoints / liftPoints call per image on a
    contiguous slice (no per-image gathers or scatters)."""

    def __init__(self, image_index: np.ndarray):
        self.order = _stable_argsort_small(image_index)
        cut = np.flatnonzero(np.diff(image_index[self.order])) + 1 if len(image_index) else np.zeros(0, np.int64)
        self.starts = np.r_[0, cut].astype(np.int64) if len(image_index) else np.zeros(0, np.int64)
        self.ends = np.r_[cut, len(image_index)].astype(np.int64) if len(image_index) else np.zeros(0, np.int64)
        self.images = image_index[self.order[self.starts]] if len(image_index) else np.zeros(0, np.int64)


def _reprojection_errors(cameras: List[Any], image_index: np.ndarray, xyz: np.ndarray, uv: np.ndarray,
                         groups: Optional[_ImageGroups] = None) -> np.ndarray:
    """(M,) |project(xyz[m], cameras[image_index[m]]) - uv[m]| in px (NaN where the point does not
    project), one projectPoints call per image."""
    g = groups if groups is not None else _ImageGroups(image_index)
    out = np.empty(len(image_index))
    out[g.order] = _sorted_reprojection_errors(cameras, g, _rows(xyz, g.order), _rows(uv, g.order))
    return out


def _sorted_reprojection_errors(cameras: List[Any], g: _ImageGroups, xyz_s: np.ndarray, uv_s: np.ndarray) -> np.ndarray:
    """_reprojection_errors in g's order: xyz_s, uv_s and the result are the rows g.order."""
    uv_hat = np.empty((len(uv_s), 2))
    ok = np.zeros(len(uv_s), dtype=bool)
    lift_ok = int(ft.LIFT_OK)
    for a, b, im in zip(g.starts.tolist(), g.ends.tolist(), g.images.tolist()):
        u, st = ft.projectPoints(xyz_s[a:b], cameras[im], return_status=True)
        uv_hat[a:b] = u
        ok[a:b] = st == lift_ok
    d = uv_hat - uv_s
    return np.where(ok, np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]), np.nan)  # np.linalg.norm(d, axis=1)


def _mean(a: np.ndarray) -> float:
    a = a[np.isfinite(a)]
    return float(np.mean(a)) if a.size else float("nan")


def retriangulate_model(
    model: ColmapModel,
    method: int,
    max_angular_error_deg: float = 2.0,
    min_triangulation_angle_deg: float = 0.0,
    progress: Optional[Callable[[int, int], None]] = None,
    inlier_rule: int = ft.INLIERS_AT_POINT_MSAC,
    repeated_images: str = "best",
    export_certificates: bool = False,
) -> RetriangulationResult:
    """Re-triangulates every track of the model (threads: ft.getNumThreads()); see the module doc.
    `inlier_rule`: TriangulationParams.inlierRule (ft.INLIERS_AT_POINT_MSAC, the default: the
    at-point rule's fixed point of lowest MSAC score; ft.INLIERS_AT_POINT: the observations within
    the threshold of the returned point; or ft.INLIERS_MAX_CONSENSUS, the proof-first rule: the
    largest set of observations a point sees within the threshold).
    `repeated_images`: "best" (the default: an image repeated in a track keeps the observation of lower
    MSAC score, the first or the best-fitting later one; module doc) or "first" (the first, one solve,
    the rule before).
    `export_certificates`: also keep each point's certificate (TriangulationParams.exportCertificates;
    RetriangulationResult.certificates), from the same solve as its xyz (doc/certificates.md)."""
    if repeated_images not in ("best", "first"):
        raise ValueError(f"repeated_images must be 'best' or 'first', got {repeated_images!r}")
    cameras = cameras_for_images(model)
    P, M = model.num_points, len(model.track_image)
    point_of = model.track_point_index()
    image_of = model.track_image_index
    uv = _rows(model.p2d_xy, model.track_flat) - 0.5  # COLMAP pixel centres at +0.5 -> ours (colmapToOpenCVPixels)
    settings = triangulation_settings(max_angular_error_deg, min_triangulation_angle_deg, inlier_rule)
    if export_certificates:
        settings = dict(settings, exportCertificates=True)
    certificates: Optional[List[Any]] = [None] * P if export_certificates else None
    xyz = np.full((P, 3), np.nan)
    status = np.full(P, int(ft.STATUS_DEGENERATE), dtype=np.int64)  # an empty track: nothing to triangulate
    exact = np.zeros(P, dtype=bool)
    cost = np.full(P, np.nan)
    bound = np.full(P, np.nan)
    num_inliers = np.zeros(P, dtype=np.int64)
    columns = record.defaults(P)  # every record column; a point not solved keeps the defaults
    inlier = np.zeros(M, dtype=bool)
    rep = np.full(M, np.nan)
    chosen = np.zeros(M, dtype=bool)
    lifts = np.ones(M, dtype=bool)
    decided = changed_pairs = resolved = 0
    t0 = time.perf_counter()
    if M:
        # One C++ call (triangulateTracks): per point one observation per image (the module doc's rule,
        # the input model's points as the priors) and the solves.
        batch, chosen, (decided, changed_pairs, resolved) = ft.triangulateTracks(
            cameras, point_of, image_of.astype(np.int32), uv, model.xyz, repeated_images, progress, method=method,
            **settings)
        lifts = np.asarray(batch.viewStatus) == int(ft.LIFT_OK)
        inlier = np.asarray(batch.inliers, dtype=bool)
        rep = np.asarray(batch.reprojectionErrors)
        # The points with a solve (a point none of whose pixels lifts keeps the defaults: never solved).
        idx = np.asarray(batch.pointIndices, dtype=np.int64)
        take = np.bincount(point_of[chosen], minlength=P)[idx] > 0
        every = len(idx) == P and bool(take.all())  # every point solved: the batch's points are the model's rows
        at: Any = slice(None) if every else idx[take]

        def part(a: Any) -> np.ndarray:
            return np.asarray(a) if every else np.asarray(a)[take]

        xyz[at] = part(batch.points).reshape(-1, 3)
        for dst, src in ((status, batch.status), (exact, batch.exact), (cost, batch.cost), (bound, batch.bound),
                         (num_inliers, batch.numInliers)):
            dst[at] = part(src)
        for c, src in record.point_columns(batch).items():
            columns[c][at] = part(src)
        if certificates is not None:  # the certificate of the solve the point keeps
            points_at = np.arange(P) if every else at
            for p, c in zip(points_at.tolist(), [c for c, t in zip(batch.certificates, take.tolist()) if t]):
                certificates[p] = c
    seconds, seconds_repeated = time.perf_counter() - t0, 0.0
    keep_mask = np.isin(status, KEEP_STATUSES) & np.all(np.isfinite(xyz), axis=1) & (num_inliers >= 2)
    linked = inlier & keep_mask[point_of] & np.isfinite(rep)
    # A kept point needs two linked observations with a finite reprojection error.
    n_linked = np.bincount(point_of[linked], minlength=P) if M else np.zeros(P, np.int64)
    keep_mask &= n_linked >= 2
    linked &= keep_mask[point_of]
    linked_point = point_of[linked]
    sums = np.bincount(linked_point, weights=rep[linked], minlength=P) if M else np.zeros(P)
    counts = np.bincount(linked_point, minlength=P) if M else np.zeros(P)
    error = np.full(P, np.nan)
    np.divide(sums, counts, out=error, where=counts > 0)
    return RetriangulationResult(
        keep=np.flatnonzero(keep_mask), xyz=xyz, error=error, status=status, exact=exact, cost=cost, bound=bound,
        num_inliers=num_inliers, columns=columns, linked=linked, duplicates=int(np.sum(lifts & ~chosen)), outside=int(np.sum(~lifts)),
        error_after=_mean(rep[linked]), seconds_triangulate=seconds,
        solved=chosen, repeated_decided=decided, repeated_changed=changed_pairs, repeated_resolved=resolved,
        seconds_repeated=seconds_repeated, repeated_rule=repeated_images, certificates=certificates,
        _before_inputs=(cameras, image_of, model.xyz, point_of, uv) if M else None,
    )


def write_certificates(f: TextIO, model: ColmapModel, r: RetriangulationResult) -> int:
    """certificates.csv: one row per input point (point3D_id, status name, exact 0/1, cost, bound,
    num_inliers, then the point record's other columns: CERTIFICATE_COLUMNS); returns the rows."""
    names = np.array([ft.statusToString(s) for s in range(8)], dtype=object)
    cols = [
        model.point_ids.astype(str), names[np.clip(r.status, 0, 7)].astype(str), r.exact.astype(np.int64).astype(str),
        r.cost.astype(str), r.bound.astype(str), r.num_inliers.astype(str),
    ]
    for c in CERTIFICATE_COLUMNS[len(_LEGACY_CERTIFICATE_COLUMNS):]:
        v = r.columns[c] if c in r.columns else record.defaults(len(model.point_ids))[c]
        cols.append((v.astype(np.int64) if v.dtype == bool else v).astype(str))
    f.write(",".join(CERTIFICATE_COLUMNS) + "\n")
    rows = [",".join(t) for t in zip(*(c.tolist() for c in cols))]
    for start in range(0, len(rows), 65536):
        f.write("\n".join(rows[start:start + 65536]) + "\n")
    return len(rows)


def _camera_centres(model: ColmapModel) -> np.ndarray:
    """(N, 3) centres of the images (C = -R^T t of cam_from_world)."""
    from .colmap_model import quaternion_to_rotation

    R = quaternion_to_rotation(model.qvec)
    return -np.einsum("nji,nj->ni", R, model.tvec)


def moved_points(model: ColmapModel, r: RetriangulationResult, threshold: float = 0.01) -> "tuple[int, float]":
    """Kept points whose new XYZ lies more than `threshold` of their depth (the distance from the old
    XYZ to the nearest centre of their linked images) from the old one, and the median of their
    triangulation angles (the largest angle between two of their linked rays at the new point, deg)."""
    if len(r.keep) == 0 or not len(r.linked):
        return 0, math.nan
    point_of = model.track_point_index()
    centres = _camera_centres(model)
    el = np.flatnonzero(r.linked)
    p, c = point_of[el], centres[model.track_image_index[el]]
    depth = np.full(model.num_points, np.inf)
    np.minimum.at(depth, p, np.linalg.norm(model.xyz[p] - c, axis=1))
    shift = np.linalg.norm(r.xyz - model.xyz, axis=1)
    moved = np.zeros(model.num_points, dtype=bool)
    moved[r.keep] = shift[r.keep] > threshold * depth[r.keep]
    moved &= np.isfinite(shift)
    ids = np.flatnonzero(moved)
    if len(ids) == 0:
        return 0, math.nan
    rays = r.xyz[p] - c
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    order = np.argsort(p, kind="stable")
    p_sorted, rays_sorted = p[order], rays[order]
    starts = np.searchsorted(p_sorted, ids)
    ends = np.searchsorted(p_sorted, ids, side="right")
    angles = []
    for a, b in zip(starts, ends):
        u = rays_sorted[a:b]
        angles.append(math.degrees(math.acos(float(np.clip((u @ u.T).min(), -1.0, 1.0)))))
    return len(ids), float(np.median(angles))


def _moved_note(n_moved: int, parallax: float) -> str:
    """What the moved points' median triangulation angle says: at low parallax a point slides along its
    rays with little change in reprojection error, which is no failure of the new estimate."""
    if not n_moved:
        return ""
    if parallax < 5.0:
        return (f" (median triangulation angle {parallax:.3g} deg: at low parallax a point moves along its rays with "
                f"little change in reprojection error; --min-triangulation-angle drops such points)")
    return f" (median triangulation angle {parallax:.3g} deg; --min-triangulation-angle drops low-parallax points)"


def summary_lines(model: ColmapModel, r: RetriangulationResult, elapsed: float, method_name: str, threads: int) -> List[str]:
    """The end-of-run table: points kept / changed / moved / dropped, the unlinked observations by
    cause (they add up; "repeated images in a track" counts the observations of a repeated image that
    were not chosen), how many repeated images were decided and changed (module doc), exact rate,
    errors before and after, time."""
    P = model.num_points
    lengths = model.track_lengths
    kept = len(r.keep)
    point_of = model.track_point_index()
    n_linked = np.bincount(point_of[r.linked], minlength=P) if len(r.linked) else np.zeros(P, np.int64)
    changed = int(np.sum(n_linked[r.keep] < lengths[r.keep]))
    exact = int(np.sum(r.exact[r.keep]))
    M = len(r.linked)
    n_moved, parallax = moved_points(model, r)
    # Unlinked observations by cause: a repeated image's observation not chosen, outside the camera's
    # model (neither solved),
    # of a dropped point, an outlier of a kept point.
    solved = r.solved if r.solved is not None else np.ones(M, dtype=bool)
    kept_el = np.zeros(P, dtype=bool)
    kept_el[r.keep] = True
    kept_el = kept_el[point_of] if M else np.zeros(0, dtype=bool)
    of_dropped = int(np.sum(solved & ~kept_el))
    outliers = int(np.sum(solved & kept_el & ~r.linked))
    unlinked = M - int(r.linked.sum())

    def pct(n: int, d: int) -> str:
        return f"{100.0 * n / d:.1f}%" if d else "-"

    def px(v: float) -> str:
        return f"{v:.4g} px" if math.isfinite(v) else "-"

    causes = [f"{outliers} outliers of kept points", f"{of_dropped} of dropped points"]
    if r.outside:
        causes.append(f"{r.outside} outside their camera's valid region")
    if r.duplicates:
        causes.append(f"{r.duplicates} repeated images in a track")
    lines = [
        f"{'points':<34}{P:>10}",
        f"{'  kept':<34}{kept:>10}  {pct(kept, P)}",
        f"{'  changed (observations removed)':<34}{changed:>10}  {pct(changed, P)}",
        f"{'  moved > 1% of their depth':<34}{n_moved:>10}  {pct(n_moved, P)}" + _moved_note(n_moved, parallax),
        f"{'  dropped':<34}{P - kept:>10}  {pct(P - kept, P)}",
        f"{'observations':<34}{M:>10}",
        f"{'  unlinked':<34}{unlinked:>10}  {pct(unlinked, M)}: " + " + ".join(causes),
        f"{'exact (certified) of kept':<34}{exact:>10}  {pct(exact, kept)}",
    ]
    if r.duplicates and r.repeated_rule == "first":
        lines.insert(7, f"{'  repeated images':<34}{'':>10}  the first observation of each image kept (--repeated-images first)")
    elif r.duplicates or r.repeated_decided:
        lines.insert(7, f"{'  repeated images decided':<34}{r.repeated_decided:>10}  (point, image) pairs, each picked at the input "
                        f"model's point and checked at the new one by the track's MSAC score; "
                        f"{r.repeated_changed} kept a later one ({r.repeated_resolved} points solved twice)")
    codes = sorted(set(int(s) for s in r.status))
    for c in codes:
        n = int(np.sum(r.status == c))
        lines.append(f"{'  status ' + ft.statusToString(c):<34}{n:>10}  {pct(n, P)}")
    lines.append(f"mean reprojection error before {px(r.error_before)} (all observations; {px(r.error_before_kept)} "
                 f"on the kept ones), after {px(r.error_after)} (kept observations)")
    lines.append(f"method {method_name}, {threads} thread(s), triangulation {r.seconds_triangulate:.2f} s, "
                 f"total {elapsed:.2f} s")
    return lines
