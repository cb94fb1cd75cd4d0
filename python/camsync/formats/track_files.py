"""Reading and writing track files.

Formats (one file per camera):
- "text": whitespace-separated rows ``frame x y``, an optional header line; rows with x = y = 0
  mean "not visible" and are dropped (the drone data set's convention).
- "csv": rows ``frame,x,y[,track]``, or ``frame,time,x,y,track`` with each sample's time in seconds
  (what ``camsync track`` writes; for a moving camera x, y in its reference view, then
  ``h11,...,h33``: each sample's homography from its frame's picture to the reference view, row by
  row, so that picture = H^-1 (x, y, 1)); a header line names the columns in any order (frame, x and y
  required; time and track (or id) optional); no track column: one track. MOTChallenge files
  (``frame,id,bb_left,bb_top,bb_width,bb_height,conf,...``, with or without that header) give each
  box's centre, or its bottom centre (box_point="bottom"), as the point; their conf, class,
  visibility and world x, y, z are ignored. ``columns`` maps camsync's names to a header's others.
- "twoview": the TwoViewUnsynch track format, one line per frame (frame = line number, from 0):
  ``n id1 x1 y1 ... idn xn yn``, n points with their track ids.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..outputs import atomic_open
from ..tracks.container import Tracks
from ..validate import InputError, MissingFile

FORMATS = ("text", "csv", "twoview")  # written and read
READ_FORMATS = FORMATS + ("mot",)  # "mot": MOTChallenge's CSV, its 9 or 10 columns required


class TrackFileError(InputError):
    """A track file that cannot be read; the message names the file and line."""

    def __init__(self, path, line: int | None, message: str):
        where = f"{path}:{line}" if line is not None else f"{path}"
        super().__init__(f"{where}: {message}")


def _numbers(tokens, path, line):
    try:
        values = [float(t) for t in tokens]
    except ValueError:
        raise TrackFileError(path, line, f"not a number in {' '.join(tokens)!r}") from None
    if not all(np.isfinite(values)):
        raise TrackFileError(path, line, f"non-finite value in {' '.join(tokens)!r}")
    return values


def _is_header(tokens) -> bool:
    try:
        [float(t) for t in tokens]
        return False
    except ValueError:
        return True


def detect_format(path) -> str:
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return "csv"
    headers = 0
    with open(path) as f:
        for line in f:
            tokens = line.replace(",", " ").split()
            if not tokens or _is_header(tokens):
                headers += bool(tokens)
                continue
            if "," in line:
                return "csv"
            if len(tokens) == 3:
                return "text"
            if len(tokens) >= 1 and float(tokens[0]).is_integer() and len(tokens) == 1 + 3 * int(float(tokens[0])):
                return "twoview"
            raise TrackFileError(path, None, f"unknown track format (a line has {len(tokens)} columns)")
    if headers > 1:
        raise TrackFileError(path, None, "not a track file: no line holds numbers (frame x y)")
    raise TrackFileError(path, None, "empty file: no track rows")


def _tracks_from_rows(rows_by_track, path, timed: bool = False) -> Tracks:
    """rows_by_track: track id -> [((frame, x, y[, time]), line number)]."""
    tracks, times = [], []
    for track_id in sorted(rows_by_track):
        rows = rows_by_track[track_id]
        values = np.array([r[0] for r in rows], dtype=float)
        for column, what in ((0, "frames"), (3, "times")) if timed else ((0, "frames"),):
            bad = np.flatnonzero(np.diff(values[:, column]) <= 0)
            if len(bad):
                k = bad[0] + 1
                raise TrackFileError(path, rows[k][1], f"{what} must increase: {values[k, column]:g} after "
                                                      f"{values[k - 1, column]:g}")
        tracks.append(values[:, :3])
        if timed:
            times.append(values[:, 3])
    if not tracks:
        raise TrackFileError(path, None, "no visible points")
    return Tracks(tracks, str(path), times if timed else None)


CSV_COLUMNS = ("frame", "time", "x", "y", "track")
BOX = ("bb_left", "bb_top", "bb_width", "bb_height")
HOMOGRAPHY_COLUMNS = tuple(f"h{row}{col}" for row in (1, 2, 3) for col in (1, 2, 3))  # a moving camera's
IGNORED = ("conf", "class", "visibility", "z") + HOMOGRAPHY_COLUMNS  # columns that say nothing of the point
ALIASES = {"id": "track"}
MOT = ("frame", "track") + BOX + ("conf",)
CSV_DEFAULT_COLUMNS = {3: ("frame", "x", "y"), 4: ("frame", "x", "y", "track"), 5: CSV_COLUMNS,
                       9: MOT + ("class", "visibility"), 10: MOT + ("x", "y", "z")}
BOX_POINTS = ("centre", "bottom")


def _csv_columns(header, path, columns: dict[str, str] | None) -> tuple[str, ...]:
    """The columns a CSV header names (renamed by columns: camsync name -> the header's), or
    TrackFileError for unknown, missing or repeated ones (a header is never read by position)."""
    renamed = {v.lower(): k for k, v in (columns or {}).items()}
    names = tuple(ALIASES.get(n, n) for n in (renamed.get(h.lower(), h.lower()) for h in header))
    known = CSV_COLUMNS + BOX + IGNORED
    unknown = [h for h, n in zip(header, names) if n not in known]
    boxed = all(b in names for b in BOX)
    missing = [n for n in ("frame",) + (() if boxed else ("x", "y")) if n not in names]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if unknown or missing or repeated:
        problem = (f"unknown column(s) {', '.join(unknown)}" if unknown else f"no {', '.join(missing)} column"
                   if missing else f"{', '.join(repeated)} named twice")
        raise TrackFileError(path, 1, f"header {','.join(header)!r}: {problem}; expected frame and x, y (or "
                                      f"bb_left, bb_top, bb_width, bb_height), optionally time and track (or id); "
                                      f"other names can be mapped (--columns frame=NAME,x=NAME,...)")
    return names


def _point(value: dict, box_point: str) -> tuple[float, float]:
    """The sample's point: x, y, or a box's centre or bottom centre."""
    if "bb_left" not in value:
        return value["x"], value["y"]
    x = value["bb_left"] + value["bb_width"] / 2
    return x, value["bb_top"] + (value["bb_height"] if box_point == "bottom" else value["bb_height"] / 2)


def _read_csv(f, path, rows, names: dict[str, str] | None, box_point: str, mot: bool = False) -> bool:
    """CSV rows into rows (track id -> [((frame, x, y[, time]), line)]); whether they carry times.
    mot: MOTChallenge's columns are required (9 or 10 of them, or a header that names its boxes)."""
    columns, first = None, True
    for number, fields in enumerate(csv.reader(f), start=1):
        fields = [x.strip() for x in fields]
        if not fields or not any(fields):
            continue
        if first and _is_header(fields):
            columns, first = _csv_columns(fields, path, names), False
            continue
        first = False
        if columns is None:
            columns = CSV_DEFAULT_COLUMNS.get(len(fields))
            if mot and "bb_left" not in (columns or ()):
                raise TrackFileError(path, number, f"expected MOTChallenge's 9 or 10 columns (frame,id,bb_left,"
                                                   f"bb_top,bb_width,bb_height,conf,...), got {len(fields)}")
            if columns is None:
                raise TrackFileError(path, number, f"expected frame,x,y[,track], frame,time,x,y,track or "
                                                   f"MOTChallenge's 9 or 10 columns, got {len(fields)} columns")
        if len(fields) != len(columns):
            raise TrackFileError(path, number, f"expected {len(columns)} columns ({','.join(columns)}), "
                                               f"got {len(fields)}")
        value = dict(zip(columns, _numbers(fields, path, number)))
        if "bb_width" in value and not (value["bb_width"] > 0 and value["bb_height"] > 0):
            raise TrackFileError(path, number, f"a box needs a positive width and height, got "
                                               f"{value['bb_width']:g} x {value['bb_height']:g}")
        track = _track_id(value["track"], path, number) if "track" in value else 0
        sample = (value["frame"], *_point(value, box_point)) + ((value["time"],) if "time" in value else ())
        rows[track].append((sample, number))
    return columns is not None and "time" in columns


def _track_id(value: float, path, line: int) -> int:
    """A track id as written: an integer, never a truncated fraction."""
    if not value.is_integer():
        raise TrackFileError(path, line, f"track id must be an integer, got {value:g}")
    return int(value)


def read_tracks(path, format: str = "auto", *, columns: dict[str, str] | None = None,
                box_point: str = "centre") -> Tracks:
    """A camera's tracks from a file.

    Parameters
    ----------
    path : str or Path
        A track file (see the module docstring for the formats).
    format : "auto", "text", "csv", "twoview" or "mot"
        "auto": CSV for a .csv name or commas, "text" for 3 columns, else TwoViewUnsynch; "mot":
        MOTChallenge's CSV, whose 9 or 10 columns are then required.
    columns : dict, optional
        A CSV header's names for camsync's columns, e.g. {"frame": "f", "track": "object"}.
    box_point : "centre" or "bottom"
        The point of a bounding box (MOTChallenge columns): its centre or its bottom centre.

    Returns
    -------
    Tracks
        One track per track id (one for files without ids), frames increasing; with a time
        column, each sample's time.

    Raises
    ------
    TrackFileError (a ValueError)
        Naming the file and line: no such file, not text, an unknown format or header, a
        non-number, frames or times that do not increase.
    """
    if box_point not in BOX_POINTS:
        raise ValueError(f"box_point must be one of {BOX_POINTS}, got {box_point!r}")
    path = Path(path)
    if not path.is_file():
        raise MissingFile(path)
    try:
        format = detect_format(path) if format == "auto" else format
    except UnicodeDecodeError as error:
        raise TrackFileError(path, None, f"not a text file ({error.reason} at byte {error.start})") from None
    if format not in READ_FORMATS:
        raise TrackFileError(path, None, f"unknown format {format!r} (expected one of {READ_FORMATS})")
    rows = defaultdict(list)  # track id -> [((frame, x, y), line number)]
    timed = False
    try:
        with open(path, newline="") as f:
            if format in ("csv", "mot"):
                timed = _read_csv(f, path, rows, columns, box_point, mot=format == "mot")
            elif format == "text":
                for number, line in enumerate(f, start=1):
                    tokens = line.split()
                    if not tokens or (number == 1 and _is_header(tokens)):
                        continue
                    if len(tokens) != 3:
                        raise TrackFileError(path, number, f"expected 'frame x y', got {len(tokens)} columns")
                    frame, x, y = _numbers(tokens, path, number)
                    if x == 0 and y == 0:
                        continue  # not visible
                    rows[0].append(((frame, x, y), number))
            else:
                for number, line in enumerate(f, start=1):
                    tokens = line.split()
                    if not tokens:
                        continue
                    values = _numbers(tokens, path, number)
                    n = values[0]
                    if not n.is_integer() or n < 0 or len(values) != 1 + 3 * int(n):
                        raise TrackFileError(path, number, f"expected 'n id x y ...' with n points, got {len(values)} numbers")
                    for k in range(int(n)):
                        track_id, x, y = values[1 + 3 * k: 4 + 3 * k]
                        rows[_track_id(track_id, path, number)].append(((number - 1, x, y), number))
    except UnicodeDecodeError as error:
        raise TrackFileError(path, None, f"not a text file ({error.reason} at byte {error.start})") from None
    return _tracks_from_rows(rows, path, timed)


def write_tracks(tracks: Tracks, path, format: str = "text", homographies=None) -> None:
    """Write tracks to a file.

    Parameters
    ----------
    tracks : Tracks
    path : str or Path
    format : "text", "csv" or "twoview"
        "text" holds a single track; "csv" writes frame,time,x,y,track when the tracks carry
        times, else frame,x,y,track.
    homographies : list of (n_k, 3, 3) arrays, optional
        "csv": each sample's homography from its frame's picture to the view its x, y are in (a
        moving camera's), written as columns h11..h33 after the others.

    Raises
    ------
    ValueError
        An unknown format, or several tracks for "text".
    """
    path = Path(path)
    if format not in FORMATS:
        raise ValueError(f"unknown format {format!r} (expected one of {FORMATS})")
    if homographies is not None and format != "csv":
        raise ValueError(f"homographies are written to csv files only, not {format!r}")
    writer = {"text": _text_lines, "csv": lambda t: _csv_lines(t, homographies), "twoview": _twoview_lines}[format]
    lines = writer(tracks)
    with atomic_open(path) as f:
        f.writelines(lines)


def _text_lines(tracks: Tracks):
    if len(tracks) != 1:
        raise ValueError(f"the text format holds one track, got {len(tracks)}: use csv or twoview")
    yield "frame x y\n"
    for frame, x, y in tracks.tracks[0]:
        yield f"{frame:.10g} {x:.6f} {y:.6f}\n"


def _csv_lines(tracks: Tracks, homographies=None):
    timed = tracks.timed
    extra = "" if homographies is None else "," + ",".join(HOMOGRAPHY_COLUMNS)
    yield ("frame,time,x,y,track" if timed else "frame,x,y,track") + extra + "\n"
    for k, t in enumerate(tracks):
        seconds = tracks.times[k] if timed else [None] * len(t)
        matrices = [None] * len(t) if homographies is None else homographies[k]
        for (frame, x, y), time, H in zip(t, seconds, matrices):
            clock = "" if time is None else f"{time:.9f},"
            tail = "" if H is None else "," + ",".join(f"{v:.10g}" for v in np.ravel(H))
            yield f"{frame:.10g},{clock}{x:.6f},{y:.6f},{k}{tail}\n"


# The twoview format spends a line on every frame from 0: frame numbers far beyond the samples
# (timecode, millisecond timestamps) would make a file of mostly empty lines without bound.
MAX_EMPTY_LINES_PER_SAMPLE = 100
MAX_TWOVIEW_SLACK = 1_000_000


def _twoview_lines(tracks: Tracks):
    by_frame = defaultdict(list)
    for k, t in enumerate(tracks):
        for frame, x, y in t:
            if not float(frame).is_integer() or frame < 0:
                raise ValueError("the twoview format needs integer frames >= 0")
            by_frame[int(frame)].append((k, x, y))
    last = max(by_frame) if by_frame else -1
    if last + 1 > MAX_TWOVIEW_SLACK + MAX_EMPTY_LINES_PER_SAMPLE * tracks.n_samples:
        raise ValueError(f"the twoview format writes a line for every frame from 0, and the last frame is {last}: "
                         f"{last + 1} lines for {tracks.n_samples} samples; use csv")
    return [" ".join([str(len(by_frame.get(frame, [])))] +
                     [f"{k} {x:.6f} {y:.6f}" for k, x, y in by_frame.get(frame, [])]) + "\n"
            for frame in range(last + 1)]


FRAME_TABLE_COLUMNS = ("frame1", "time1", "frame2", "time2", "index2", "inside2")
WHOLE_COLUMNS = ("index2", "inside2")  # written as whole numbers


def write_frame_table(table: np.ndarray, path, names=FRAME_TABLE_COLUMNS) -> None:
    """A frame-mapping CSV.

    Parameters
    ----------
    table : (n, k) array
        Rows [frame1, time1, frame2, time2, index2, inside2] (SyncResult.frame_table); NaN for an
        unknown value.
    path : str or Path
    names : the header's column names, one per column of table

    The file holds the header, then one row per frame; an unknown value is an empty field;
    index2 (camera 2's own frame index at the instant) and inside2 (1: camera 2 records there, 0:
    the instant lies outside its recording) are whole numbers.
    """
    if np.ndim(table) != 2 or np.shape(table)[1] != len(names):
        raise ValueError(f"a frame table has one column per name {names}, got shape {np.shape(table)}")
    whole = [name in WHOLE_COLUMNS for name in names]
    with atomic_open(path, newline="") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for row in table:
            writer.writerow(["" if not np.isfinite(v) else f"{v:.0f}" if w else f"{v:.6f}" for v, w in zip(row, whole)])
