# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The vectorized readers of an observations CSV: the file in bounded chunks, straight into the
final arrays.

Two readers feed one :class:`ObservationSink`, each on blocks of :data:`CHUNK_BYTES` of rows:
pyarrow's ``read_csv`` (when pyarrow is installed) and numpy's ``loadtxt`` (always available). Before
reading, one pass counts the file's lines, which bounds the rows; the sink allocates the arrays
the triangulation takes at that size (point index int64, camera index int32, pixel 2 x float64,
POINT2D_IDX int64: 36 bytes per row) and every chunk is converted and written into them, so the
memory is those arrays plus one chunk's worth (tens of MB, whatever the file's size).

Point labels are text. A label that is a canonical non-negative decimal integer ("0", "17"; not
"007", "+7" or "1e3") is kept as an int64 key (a table indexed by the label while the labels are
at most about the row count, else a sorted array); any other label as text.
The two key spaces share one counter, so indices follow the order of first appearance either way.
Text keys live in a dict (hashing beats numpy's comparisons of unicode arrays about tenfold).

Anything a reader does not handle (quotes, a NUL byte, a short row, a non-numeric field, a camera
id outside the rig, a non-finite pixel, an empty label, a repeated (point, camera) pair, no rows)
raises :class:`NotTheSimpleCase`; the caller then re-reads the file row by row, which names the
line at fault.
"""

from __future__ import annotations

import io as _io
import warnings
from typing import Dict, Iterator, List, Optional, Tuple

import numpy as np

CHUNK_BYTES = 1 << 22  # 4 MiB of text per chunk (about 130 000 rows of a six-decimal file)
_MAX_DIGITS = 18  # every canonical integer of at most 18 digits fits in int64


class NotTheSimpleCase(Exception):
    """The vectorized readers cannot read this file; the row-by-row scan says what is wrong."""


def count_lines(path: str) -> int:
    """The number of newline characters in the file, plus one (an upper bound on its rows)."""
    n = 1
    buf = bytearray(CHUNK_BYTES)
    with open(path, "rb", buffering=0) as f:
        while True:
            k = f.readinto(buf)
            if not k:
                return n
            n += buf.count(b"\n", 0, k)


def canonical_integers(labels: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(mask, values) for a 1-D unicode array: mask[i] when labels[i] is the canonical decimal text
    of a non-negative integer of at most 18 digits, values[i] that integer (0 elsewhere)."""
    labels = np.ascontiguousarray(labels)
    n = len(labels)
    w = labels.dtype.itemsize // 4
    if n == 0 or w == 0:
        return np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
    code = labels.view(np.uint32).reshape(n, w)
    length = np.count_nonzero(code, axis=1)  # no NUL inside a label: the readers refuse NUL bytes
    ok = (length >= 1) & (length <= _MAX_DIGITS)
    ok &= ~((code[:, 0] == 48) & (length > 1))  # no leading zero
    value = np.zeros(n, dtype=np.int64)
    for j in range(min(w, _MAX_DIGITS, int(length.max()))):
        inside = j < length
        digit = code[:, j].astype(np.int64) - 48
        ok &= ~inside | ((digit >= 0) & (digit <= 9))
        if not ok.any():  # text labels: decided at the first character
            break
        np.copyto(value, value * 10 + digit, where=inside)
    value[~ok] = 0
    return ok, value


class _DenseKeys:
    """Integer keys in [0, limit): table[key] is the key's index, -1 while unseen."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.table = np.full(0, -1, dtype=np.int64)

    def fits(self, keys: np.ndarray) -> bool:
        return len(keys) == 0 or int(keys.max()) < self.limit

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        top = int(keys.max()) if len(keys) else -1
        if top >= len(self.table):
            grown = np.full(min(self.limit, max(top + 1, 2 * len(self.table))), -1, dtype=np.int64)
            grown[: len(self.table)] = self.table
            self.table = grown
        found: np.ndarray = self.table[keys]
        return found

    def insert(self, keys: np.ndarray, index: np.ndarray) -> None:
        self.table[keys] = index

    def items(self) -> Tuple[np.ndarray, np.ndarray]:
        keys = np.flatnonzero(self.table >= 0)
        return keys, self.table[keys]


class _SortedKeys:
    """Integer keys in a sorted array beside their indices."""

    def __init__(self, keys: np.ndarray, index: np.ndarray) -> None:
        self.keys = keys
        self.index = index

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        out = np.full(len(keys), -1, dtype=np.int64)
        if len(self.keys) == 0 or len(keys) == 0:
            return out
        pos = np.searchsorted(self.keys, keys)
        inside = pos < len(self.keys)
        hit = np.zeros(len(keys), dtype=bool)
        hit[inside] = self.keys[pos[inside]] == keys[inside]
        out[hit] = self.index[pos[hit]]
        return out

    def insert(self, keys: np.ndarray, index: np.ndarray) -> None:
        order = np.argsort(keys, kind="stable")
        keys, index = keys[order], index[order]
        pos = np.searchsorted(self.keys, keys)
        self.keys = np.insert(self.keys, pos, keys)
        self.index = np.insert(self.index, pos, index)

    def items(self) -> Tuple[np.ndarray, np.ndarray]:
        return self.keys, self.index


class LabelIndex:
    """Point labels, chunk by chunk, to 0-based indices in order of first appearance.

    ``add(is_int, ints, texts)`` takes a chunk's labels split in two: the rows where ``is_int``
    holds carry the canonical integer ``ints[row]``, the others the text ``texts`` (in row order,
    one per such row). Returns the chunk's indices (int64). Integer keys live in numpy arrays (a
    table or a sorted array), text keys in a dict (hashing beats numpy's string comparisons 10x)."""

    def __init__(self, dense_limit: int) -> None:
        self.count = 0
        self._ints: "_DenseKeys | _SortedKeys" = _DenseKeys(dense_limit)
        self._texts: Dict[str, int] = {}

    def add(self, is_int: np.ndarray, ints: np.ndarray, texts: Optional[List[str]]) -> np.ndarray:
        if texts is None or len(texts) == 0:
            int_rows = np.arange(len(is_int))
            text_rows = np.zeros(0, dtype=np.int64)
            words: List[str] = []
        else:
            int_rows = np.flatnonzero(is_int)
            text_rows = np.flatnonzero(~is_int)
            words = texts if isinstance(texts, list) else list(texts)
        int_keys = ints[int_rows]
        if isinstance(self._ints, _DenseKeys) and not self._ints.fits(int_keys):
            keys, index = self._ints.items()
            self._ints = _SortedKeys(keys, index)
        found_int = self._ints.lookup(int_keys)
        get = self._texts.get
        found_text = np.array([get(w, -1) for w in words], dtype=np.int64)
        # The distinct new keys of each space, and the chunk row where each first appears.
        miss_i = np.flatnonzero(found_int < 0)
        new_i, first_i = np.unique(int_keys[miss_i], return_index=True)
        first_t: Dict[str, int] = {}
        miss_t = np.flatnonzero(found_text < 0).tolist()
        for r in miss_t:
            first_t.setdefault(words[r], r)
        rows = np.concatenate([int_rows[miss_i[first_i]], text_rows[np.fromiter(first_t.values(), np.int64, len(first_t))]])
        if len(rows):
            index = np.empty(len(rows), dtype=np.int64)
            index[np.argsort(rows, kind="stable")] = self.count + np.arange(len(rows))
            self.count += len(rows)
            if len(new_i):
                self._ints.insert(new_i, index[: len(new_i)])
                found_int = self._ints.lookup(int_keys)
            if first_t:
                self._texts.update(zip(first_t, index[len(new_i) :].tolist()))
                texts_index = self._texts
                found_text[miss_t] = [texts_index[words[r]] for r in miss_t]
        out = np.empty(len(is_int), dtype=np.int64)
        out[int_rows] = found_int
        out[text_rows] = found_text
        return out

    def labels(self) -> List[str]:
        """The labels in index order (as text: an integer key as its decimal digits)."""
        out = np.empty(self.count, dtype=object)
        keys, index = self._ints.items()
        out[index] = [str(k) for k in keys.tolist()]
        if self._texts:
            out[np.fromiter(self._texts.values(), np.int64, len(self._texts))] = list(self._texts)
        result: List[str] = out.tolist()
        return result


class ObservationSink:
    """The final arrays, filled chunk by chunk: point index (capacity,) int64, camera index int32,
    pixel (capacity, 2) float64, POINT2D_IDX int64 (the row's index among its camera's rows)."""

    def __init__(self, capacity: int, num_cameras: int) -> None:
        self.V = int(num_cameras)
        self.point_index = np.empty(capacity, dtype=np.int64)
        self.camera_index = np.empty(capacity, dtype=np.int32)
        self.uv = np.empty((capacity, 2), dtype=np.float64)
        self.point2d_index = np.empty(capacity, dtype=np.int64)
        self.per_camera = np.zeros(self.V, dtype=np.int64)
        self.labels = LabelIndex(dense_limit=capacity + 1024)
        self.rows = 0

    def add(self, is_int: np.ndarray, ints: np.ndarray, texts: Optional[List[str]], cams: np.ndarray,
            u: np.ndarray, v: np.ndarray) -> None:
        k = len(cams)
        if k == 0:
            return
        s, e = self.rows, self.rows + k
        if e > len(self.camera_index):
            raise NotTheSimpleCase("more rows than lines")
        if int(cams.min()) < 0 or int(cams.max()) >= self.V:
            raise NotTheSimpleCase("camera id outside the rig")
        if not (np.all(np.isfinite(u)) and np.all(np.isfinite(v))):
            raise NotTheSimpleCase("non-finite pixel")
        c = self.camera_index[s:e]
        c[:] = cams
        self.uv[s:e, 0] = u
        self.uv[s:e, 1] = v
        self.point_index[s:e] = self.labels.add(is_int, ints, texts)
        counts = np.bincount(c, minlength=self.V)
        order = np.argsort(c, kind="stable")
        within = np.empty(k, dtype=np.int64)
        within[order] = np.arange(k) - np.repeat(np.cumsum(counts) - counts, counts)
        self.point2d_index[s:e] = self.per_camera[c] + within
        self.per_camera += counts
        self.rows = e

    def finish(self) -> Tuple[List[str], np.ndarray, np.ndarray, np.ndarray, np.ndarray, List[int]]:
        """(labels, point_index, camera_index, uv, point2d_index, per_camera) after the checks that
        need every row: some rows, each (point, camera) pair once."""
        n = self.rows
        if n == 0:
            raise NotTheSimpleCase("no rows")
        key = self.point_index[:n] * self.V + self.camera_index[:n]
        key.sort()
        if bool(np.any(key[1:] == key[:-1])):
            raise NotTheSimpleCase("a (point, camera) pair twice")
        del key
        return (self.labels.labels(), self.point_index[:n], self.camera_index[:n], self.uv[:n],
                self.point2d_index[:n], [int(x) for x in self.per_camera])


def _text_chunks(path: str, quotes: bool) -> Iterator[bytes]:
    """The rows after the header in blocks of about CHUNK_BYTES, each ending at a line end (every
    line end is a row end: neither reader takes a line break inside a quoted field). A NUL byte, or
    with quotes=False a double quote, is refused."""
    with open(path, "rb") as f:
        f.readline()
        pending: List[bytes] = []  # the start of a line longer than a block, or the end of the last block
        while True:
            block = f.read(CHUNK_BYTES)
            if not block:
                data = b"".join(pending)
                if data:
                    yield _checked(data, quotes)
                return
            cut = block.rfind(b"\n") + 1
            if cut == 0:
                pending.append(block)
                continue
            pending.append(block[:cut])
            data = b"".join(pending)
            pending = [block[cut:]] if cut < len(block) else []
            yield _checked(data, quotes)


def _checked(data: bytes, quotes: bool) -> bytes:
    if b"\x00" in data or (not quotes and b'"' in data):
        raise NotTheSimpleCase("a NUL byte or quotes")
    return data


def _split_labels(labels: np.ndarray) -> Tuple[np.ndarray, np.ndarray, Optional[List[str]]]:
    """(is_int, ints, texts) of a chunk's raw label column (whitespace around a label is not part
    of it; an empty label is refused)."""
    is_int, ints = canonical_integers(labels)
    if bool(np.all(is_int)):
        return is_int, ints, None
    rest = np.char.strip(labels[~is_int])
    if bool(np.any(np.char.str_len(rest) == 0)):
        raise NotTheSimpleCase("empty point_id")
    more, more_ints = canonical_integers(rest)  # " 17 " is the label "17"
    if bool(np.any(more)):
        rows = np.flatnonzero(~is_int)
        is_int = is_int.copy()
        is_int[rows[more]] = True
        ints[rows[more]] = more_ints[more]
        rest = rest[~more]
    texts: List[str] = rest.tolist()
    return is_int, ints, texts


def read_numpy(path: str, col: List[int], num_cameras: int) -> ObservationSink:
    """The observations by numpy.loadtxt, one CHUNK_BYTES block of rows at a time."""
    sink = ObservationSink(count_lines(path), num_cameras)
    width = 8  # label characters; a chunk with a label this long is read again with room for any, and later chunks keep it
    for text in _text_chunks(path, quotes=False):
        while True:
            dtype = [("p", f"U{width}"), ("c", "i8"), ("u", "f8"), ("v", "f8")]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "input contained no data": a chunk of blank lines
                try:
                    data = np.loadtxt(_io.BytesIO(text), delimiter=",", dtype=dtype, usecols=col, comments=None,
                                      ndmin=1, encoding="utf-8")
                except ValueError as e:  # UnicodeDecodeError too
                    raise NotTheSimpleCase(str(e)) from None
            labels = np.ascontiguousarray(data["p"])
            if len(labels) and int(np.char.str_len(labels).max()) >= width:
                width = max(2 * width, max(len(line) for line in text.splitlines()) + 1)  # bytes >= characters
                continue
            break
        is_int, ints, texts = _split_labels(labels)
        sink.add(is_int, ints, texts, data["c"], data["u"], data["v"])
        del data, labels
    return sink


def read_pyarrow(path: str, header: List[str], col: List[int], num_cameras: int) -> ObservationSink:
    """The observations by pyarrow's CSV reader, one CHUNK_BYTES block of rows at a time (its
    streaming reader, open_csv, reads far ahead: about 35 bytes per row of a large file held at once)."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.csv as pacsv

    names = [f"c{i}" for i in range(len(header))]
    read = pacsv.ReadOptions(column_names=names, use_threads=False)  # one 4 MiB chunk: threads cost memory, not time
    convert = pacsv.ConvertOptions(
        include_columns=[names[c] for c in col],
        column_types={names[col[0]]: pa.string(), names[col[1]]: pa.int64(), names[col[2]]: pa.float64(),
                      names[col[3]]: pa.float64()},
        null_values=[], strings_can_be_null=False, quoted_strings_can_be_null=False,
    )
    sink = ObservationSink(count_lines(path), num_cameras)
    canonical = r"^(0|[1-9][0-9]{0,17})$"
    for text in _text_chunks(path, quotes=True):
        table = pacsv.read_csv(pa.py_buffer(text), read_options=read, convert_options=convert)
        if table.num_rows == 0:
            continue
        labels = pc.utf8_trim_whitespace(table.column(names[col[0]]))
        if pc.min(pc.utf8_length(labels)).as_py() == 0:
            raise NotTheSimpleCase("empty point_id")
        mask = pc.match_substring_regex(labels, canonical)
        is_int = mask.to_numpy(zero_copy_only=False)
        ints = pc.cast(pc.if_else(mask, labels, "0"), pa.int64()).to_numpy()
        texts: Optional[List[str]] = None
        if not bool(np.all(is_int)):
            texts = labels.filter(pc.invert(mask)).to_pylist()
        sink.add(is_int, ints, texts, table.column(names[col[1]]).to_numpy(),
                 table.column(names[col[2]]).to_numpy(), table.column(names[col[3]]).to_numpy())
        del table, labels, mask
    return sink
