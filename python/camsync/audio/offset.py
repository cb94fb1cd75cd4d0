"""The offset between two cameras' clocks from their sound: GCC-PHAT cross-correlation over the
whole overlap (by FFT, decimated where long), the peak refined to a fraction of a sample in
windows along the recording, whose drift gives the clock rate.

The sound's travel time biases the answer (3 ms per metre of path difference): it is the audio's
offset, not the clocks' (docs/CONVENTIONS.md: offset_seconds = t2 - t1 at the same instant)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assess import audio_peak_clear, audio_reasons
from .decode import Audio, read_audio

MAX_COARSE_SAMPLES = 2**21  # per signal in the whole-overlap pass: longer sound is decimated first
RIVAL_SECONDS = 0.05  # a rival peak lies at least this far from the best
WINDOW_SECONDS = 4.0  # the windows whose local peaks refine the offset and give the rate
MIN_WINDOWS_FOR_RATE = 3
SEARCH_SECONDS = 0.02  # a window's peak is looked for this close to the whole-overlap peak
SILENCE = 1e-4  # rms of a signal with nothing to correlate


@dataclass
class AudioOffset:
    """t2 = time2 + rate * (t1 - time1) by the sound: offset_seconds = time2 - time1 at camera 1's
    time1 (the middle of the overlap); contrast: the correlation peak over the best elsewhere."""

    offset_seconds: float
    rate: float
    time1: float
    contrast: float
    windows: int  # windows whose local peak refined the offset
    reasons: list[str]

    @property
    def reliable(self) -> bool:
        return not self.reasons

    def to_dict(self) -> dict:
        return {"offset_seconds": self.offset_seconds, "rate": self.rate, "time1": self.time1,
                "contrast": self.contrast, "windows": self.windows, "reliable": self.reliable,
                "reasons": list(self.reasons)}


def audio_offset(a, b) -> AudioOffset:
    """The sound's offset and rate between camera 1 (a) and camera 2 (b): each a video's path or
    an Audio (camsync.audio.read_audio). ValueError for a file without readable sound; silence or
    no clear peak gives reliable=False with the reason."""
    a, b = (x if isinstance(x, Audio) else read_audio(x) for x in (a, b))
    if a.rate != b.rate:
        raise ValueError(f"{a.path} and {b.path}: sounds at different rates ({a.rate} and {b.rate} Hz)")
    for x in (a, b):
        if _silent(x.samples):
            return AudioOffset(np.nan, np.nan, np.nan, 0.0, 0, [f"{x.path}: its sound is silent"])
    middle = 0.5 * len(a.samples)  # camera 1's middle sample, where the offset is quoted
    stretch, offset, contrast, windows = 1.0, np.nan, 0.0, 0
    for _ in range(2):  # the second pass on camera 2's sound stretched to camera 1's clock rate
        warped = _stretched(b.samples, stretch)
        lag, contrast = _coarse_lag(a.samples, warped, a.rate)
        times, lags = _window_lags(a.samples, warped, a.rate, lag)
        slope, at_middle = _line(times, lags, middle / a.rate, lag)
        # Camera 2's sample at the middle, in its own samples, and its clock's rate against camera 1's.
        offset = b.start - a.start + ((middle + at_middle) * stretch - middle) / a.rate
        stretch *= 1.0 + slope / a.rate
        windows = len(times)
    time1 = a.start + middle / a.rate
    return AudioOffset(float(offset), float(stretch), float(time1), float(contrast), windows, audio_reasons(contrast))


def _silent(x: np.ndarray) -> bool:
    """Nothing to correlate: no samples, or an rms under SILENCE."""
    return len(x) == 0 or float(np.sqrt(np.mean(x.astype(np.float64) ** 2))) < SILENCE


def _stretched(x: np.ndarray, stretch: float) -> np.ndarray:
    """x read every `stretch` samples (a clock running stretch times faster slowed to 1)."""
    if stretch == 1.0:
        return x
    return np.interp(np.arange(0.0, len(x) - 1, stretch), np.arange(len(x)), x).astype(np.float32)


def _line(times: np.ndarray, lags: np.ndarray, middle: float, lag: float) -> tuple[float, float]:
    """(slope per second, lag at the middle) of the windows' lags; the whole overlap's lag and no
    slope with too few windows."""
    if len(times) >= MIN_WINDOWS_FOR_RATE:
        slope, at_middle = np.polyfit(times - middle, lags, 1)
        return float(slope), float(at_middle)
    return 0.0, float(np.median(lags)) if len(times) else lag


def gcc_phat(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, int]:
    """The phase-transform cross-correlation of b against a at every lag (b delayed by L samples:
    index L), and the FFT length (negative lags wrap to its end)."""
    n = 1 << int(np.ceil(np.log2(len(a) + len(b))))
    spectrum = np.conj(np.fft.rfft(a, n)) * np.fft.rfft(b, n)
    spectrum /= np.maximum(np.abs(spectrum), 1e-12 * np.abs(spectrum).max() + 1e-30)
    return np.fft.irfft(spectrum, n), n


def _coarse_lag(a: np.ndarray, b: np.ndarray, rate: int) -> tuple[float, float]:
    """The whole overlap's peak lag (samples at rate) and its contrast over the best peak at least
    RIVAL_SECONDS away."""
    factor = max(1, int(np.ceil(max(len(a), len(b)) / MAX_COARSE_SAMPLES)))
    da, db = (_decimated(x, factor) for x in (a, b))
    r, n = gcc_phat(da, db)
    lags = np.arange(n)
    lags[lags > n // 2] -= n
    valid = (lags > -len(da)) & (lags < len(db))
    best = int(np.argmax(np.where(valid, r, -np.inf)))
    away = np.abs(lags - lags[best]) > RIVAL_SECONDS * rate / factor
    rival = float(np.max(np.where(valid & away, r, -np.inf)))
    contrast = float(r[best] / rival) if rival > 0 else np.inf
    return float(lags[best] * factor), contrast


def _decimated(x: np.ndarray, factor: int) -> np.ndarray:
    """Block means of factor samples (a low-pass that keeps the envelope the coarse pass needs)."""
    if factor == 1:
        return x.astype(np.float64)
    usable = len(x) // factor * factor
    return x[:usable].reshape(-1, factor).mean(axis=1).astype(np.float64)


def _window_lags(a: np.ndarray, b: np.ndarray, rate: int, lag: float) -> tuple[np.ndarray, np.ndarray]:
    """(camera 1's window centres in seconds from its first sample, the windows' lags in samples,
    to a fraction) for the windows of a whose partner in b lies inside b."""
    size = int(WINDOW_SECONDS * rate)
    reach = int(SEARCH_SECONDS * rate)
    times, lags = [], []
    for start in range(0, len(a) - size + 1, size):
        at = start + int(round(lag))
        if at - reach < 0 or at + size + reach > len(b):
            continue
        piece_a = a[start:start + size].astype(np.float64)
        if _silent(piece_a):
            continue
        r, n = gcc_phat(piece_a, b[at - reach:at + size + reach].astype(np.float64))
        local = r[:2 * reach + 1]  # b's piece starts reach samples early: index reach is lag 0
        k = int(np.argmax(local))
        if not audio_peak_clear(local[k], float(np.max(r[2 * reach + 1:]))):
            continue  # nothing heard by both in this window (a pause between claps): its peak is noise
        if 0 < k < len(local) - 1:
            shift = 0.5 * (local[k - 1] - local[k + 1]) / (local[k - 1] - 2 * local[k] + local[k + 1])
        else:
            shift = 0.0
        times.append((start + size / 2) / rate)
        lags.append(at - start + k - reach + shift)
    return np.array(times), np.array(lags)
