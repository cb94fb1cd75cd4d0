"""The sound of a rendered scene: sources in the world (the drone's engine, whose pitch follows
its speed, claps now and then, a voice-like sound of a person standing by) heard by each camera
after its distance / 343 m/s, with its own gain and noise, on the camera's clock.

Every source is a function of world time, so a camera's sound is computed a block of samples at a
time (memory stays bounded whatever the length)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SPEED_OF_SOUND = 343.0  # m/s
CLAP_SECONDS = 0.02
CLAP_RATE = 96000  # samples per second of a clap's recorded burst
ENGINE_STEP = 0.01  # s between the engine's pitch samples


@dataclass
class _Clap:
    time: float  # world time, s
    position: np.ndarray
    burst: np.ndarray  # at CLAP_RATE


SOURCES = ("scene", "claps")


class WorldSound:
    """The scene's sound sources over `duration` seconds of world time. sources "scene": the
    drone's engine (engine: its path, world time -> (n, 3) positions), claps about the scene and a
    voice; "claps": claps from one spot alone (a clapperboard: each camera hears them after one
    known travel time)."""

    def __init__(self, rng: np.random.Generator, duration: float, engine=None, sources: str = "scene"):
        if sources not in SOURCES:
            raise ValueError(f"sources must be one of {SOURCES}, got {sources!r}")
        spot = rng.uniform([-4, -1, -3], [4, 2, 3]) if sources == "claps" else None
        self.engine = engine if sources == "scene" else None
        self.claps = [_Clap(float(t), spot if spot is not None else rng.uniform([-4, -1, -3], [4, 2, 3]), _burst(rng))
                      for t in np.sort(rng.uniform(0.2, max(duration - 0.2, 0.3), max(1, int(duration / 2))))]
        self.clap_times = np.array([c.time for c in self.claps])
        self.clap_positions = np.array([c.position for c in self.claps]).reshape(-1, 3)
        self.voice = sources == "scene"
        self.voice_at = rng.uniform([-6, 1.5, -4], [6, 2.5, 4])
        self.voice_pitch = rng.uniform(110, 220)
        self.phase_times = np.arange(-5.0, duration + 5.0, ENGINE_STEP)
        self.engine_phase = None if engine is None else _engine_phase(engine, self.phase_times)

    def heard(self, centre: np.ndarray, world_times: np.ndarray) -> np.ndarray:
        """What a microphone at `centre` records at world_times (s): every source delayed by its
        distance / SPEED_OF_SOUND and weakened with distance."""
        out = np.zeros(len(world_times))
        if self.engine is not None:
            distance = np.linalg.norm(self.engine(world_times) - centre, axis=1)
            emitted = world_times - distance / SPEED_OF_SOUND
            phase = np.interp(emitted, self.phase_times, self.engine_phase)
            out += 0.15 * (np.sin(phase) + 0.4 * np.sin(2 * phase + 0.7)) / np.maximum(distance, 1.0) * 10
        if self.voice:
            distance = float(np.linalg.norm(self.voice_at - centre))
            out += 0.6 * _voice(world_times - distance / SPEED_OF_SOUND, self.voice_pitch) / max(distance, 1.0)
        heard_at = self.clap_times + np.linalg.norm(self.clap_positions - centre, axis=1) / SPEED_OF_SOUND
        near = (heard_at <= world_times[-1]) & (heard_at + CLAP_SECONDS >= world_times[0])  # claps of these times
        for k in np.flatnonzero(near):
            burst, distance = self.claps[k].burst, (heard_at[k] - self.clap_times[k]) * SPEED_OF_SOUND
            offset = (world_times - heard_at[k]) * CLAP_RATE
            inside = (offset >= 0) & (offset < len(burst) - 1)
            out[inside] += np.interp(offset[inside], np.arange(len(burst)), burst) * 8 / max(distance, 1)
        return out


def _burst(rng) -> np.ndarray:
    n = int(CLAP_SECONDS * CLAP_RATE)
    return rng.normal(0, 0.5, n) * np.exp(-np.arange(n) / (0.004 * CLAP_RATE))


def _engine_phase(path, times: np.ndarray) -> np.ndarray:
    """The engine's phase (radians) over world times: its pitch 140 Hz plus 30 Hz per m/s of speed."""
    speed = np.linalg.norm(np.gradient(path(times), times, axis=0), axis=1)
    pitch = 140.0 + 30.0 * speed
    return 2 * np.pi * np.concatenate([[0.0], np.cumsum(0.5 * (pitch[1:] + pitch[:-1]) * np.diff(times))])


def _voice(t: np.ndarray, pitch: float) -> np.ndarray:
    """A voice-like sound: a few harmonics of a wavering pitch in syllables of about 0.2 s, in
    phrases of a few seconds."""
    wavering = pitch * (t + 0.02 * np.sin(2 * np.pi * 0.7 * t))
    tone = sum(np.sin(2 * np.pi * k * wavering) / k for k in range(1, 6))
    syllables = np.maximum(np.sin(2 * np.pi * 4.3 * t), 0) ** 2
    phrases = np.sin(2 * np.pi * 0.17 * t) > -0.2
    return tone * syllables * phrases


class Microphone:
    """A camera's sound: the world heard at `centre`, camera clock time tau read at world time
    start + tau, with its gain and white noise (noise: its standard deviation)."""

    def __init__(self, world: WorldSound, centre: np.ndarray, start: float, gain: float, noise: float, seed: int):
        self.world, self.centre, self.start, self.gain, self.noise = world, centre, start, gain, noise
        self.rng = np.random.default_rng(seed)

    def __call__(self, times: np.ndarray) -> np.ndarray:
        """The samples at camera clock times (s), float32 within [-1, 1]."""
        signal = self.gain * self.world.heard(self.centre, self.start + times)
        signal += self.rng.normal(0, self.noise, len(times))
        return np.clip(signal, -1, 1).astype(np.float32)
