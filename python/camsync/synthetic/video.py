"""Rendered videos: cameras watching moving objects (a small dark drone-like blob, a ball) on
smooth 3D paths, with sensor noise and motion blur, encoded as H.264 (PyAV). Still cameras see a
sky with slowly drifting clouds; where a camera moves (pans, zooms, shakes in the hand: a
CameraPath), every camera sees a textured 3D world (ground, buildings, sky; synthetic.world).
Each camera has its own resolution, frame rate and start time; a phone-like camera records at a
variable frame rate (jittered intervals, dropped frames) written as the container's timestamps.
The renderer keeps every object's true image position in every frame.

Clocks: camera k's timestamp t reads world time start_k + t, so t_b = t_a + (start_a - start_b)
(positive: camera b started earlier, docs/CONVENTIONS.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Callable

import av
import cv2
import numpy as np
from scipy.spatial.transform import Rotation

from .scenes import _look_at, _smooth_curve
from .sound import SPEED_OF_SOUND, Microphone, WorldSound
from .world import CameraPath, Poses, World, project

TIME_BASE = Fraction(1, 90000)  # the container's clock tick, as MPEG streams use
BLUR_SAMPLES = 5  # positions averaged over the exposure
NOISE_BANK = 12  # precomputed sensor-noise frames, drawn at random
SKY_CHROMA = (150, 118)  # U, V of a pale blue sky


@dataclass(frozen=True)
class VideoCamera:
    """width x height px, nominal fps, start: world time (s) of the camera's first frame;
    variable: a phone-like variable frame rate (jittered intervals, some dropped frames);
    rotation: display rotation metadata in degrees counterclockwise (the file stores the coded,
    unrotated picture; truth is as displayed); crf: x264's constant rate factor (lower: more
    bits, more of the sensor noise kept); motion: how the camera moves (None: it stands still);
    sound: its sound track, "aac" (in an .mp4 file, 48 kHz) or "pcm" (16-bit, in a .mov file,
    44.1 kHz), None for none."""

    name: str
    width: int = 640
    height: int = 360
    fps: float = 30.0
    start: float = 0.0
    variable: bool = False
    rotation: int = 0
    crf: int = 23
    motion: CameraPath | None = None
    sound: str | None = None

    @property
    def file_name(self) -> str:
        return f"{self.name}.mov" if self.sound == "pcm" else f"{self.name}.mp4"


@dataclass(frozen=True)
class MovingObject:
    """kind: "drone" (small, dark) or "ball" (larger, lighter); size: its diameter in metres."""

    kind: str = "drone"
    size: float = 0.12


@dataclass
class RenderedVideo:
    """A rendered file: its timestamps (s, camera clock), and per object the true displayed image
    position in every frame, (n_frames, 2), NaN where the object is out of the picture; for a
    moving camera also where the object is in the reference view (the first frame's picture
    extended as a plane), whose pose K, R, t are."""

    path: Path
    camera: VideoCamera
    times: np.ndarray
    truth: list[np.ndarray]
    K: np.ndarray | None = None  # the camera's pose, for scenes of 3D paths: X_cam = R X + t
    R: np.ndarray | None = None
    t: np.ndarray | None = None
    reference: list[np.ndarray] | None = None


@dataclass
class VideoScene:
    videos: list[RenderedVideo]
    objects: list[MovingObject] = field(default_factory=list)
    sound: WorldSound | None = None  # the sources the cameras with sound recorded

    def sound_offset(self, a: int = 0, b: int = 1) -> float:
        """With sound="claps": the offset the sound gives, t_b = t_a + this: the clocks' offset and
        how much later camera b hears the claps than camera a (their travel times)."""
        spot = self.sound.claps[0].position
        far = [float(np.linalg.norm(spot + self.videos[k].R.T @ self.videos[k].t)) for k in (a, b)]
        return self.offset(a, b) + (far[1] - far[0]) / SPEED_OF_SOUND

    def offset(self, a: int = 0, b: int = 1) -> float:
        """The true offset in seconds: t_b = t_a + offset."""
        return self.videos[a].camera.start - self.videos[b].camera.start


def frame_times(camera: VideoCamera, duration: float, rng: np.random.Generator) -> np.ndarray:
    """The camera's timestamps over `duration` seconds, on the container's clock ticks."""
    period = 1.0 / camera.fps
    n = int(duration * camera.fps)
    if camera.variable:
        steps = period * np.clip(1 + 0.15 * rng.standard_normal(n), 0.6, 1.6)
        steps[rng.random(n) < 0.04] *= 2  # a dropped frame
        times = np.concatenate([[0.0], np.cumsum(steps)])
        times = times[times < duration]
    else:
        times = np.arange(n) * period
    ticks = np.unique(np.round(times / float(TIME_BASE)).astype(np.int64))
    return ticks * float(TIME_BASE)


def _texture(rng, shape, scale: float) -> np.ndarray:
    """Smooth noise of unit spread, features about `scale` px across."""
    noise = rng.standard_normal(shape).astype(np.float32)
    smooth = cv2.GaussianBlur(noise, (0, 0), scale)
    return smooth / (smooth.std() + 1e-9)


def _noise_bank(rng, width: int, height: int) -> list[np.ndarray]:
    return [rng.normal(0, 2.0, (height, width)).astype(np.float32) for _ in range(NOISE_BANK)]


class _Sky:
    """A camera's background: a vertical gradient with fixed texture, and clouds drifting slowly."""

    def __init__(self, rng, width: int, height: int):
        rows = np.linspace(0, 1, height, dtype=np.float32)[:, None]
        self.static = 200 - 45 * rows + 3 * _texture(rng, (height, width), width / 60)
        self.small = (max(8, width // 4), max(8, height // 4))
        self.clouds = _texture(rng, (self.small[1], 2 * self.small[0]), self.small[0] / 12)
        self.drift = rng.uniform(0.01, 0.03) * self.small[0]  # small px per second
        self.noise = _noise_bank(rng, width, height)
        self.size = (width, height)

    def image(self, time: float, rng) -> np.ndarray:
        shift = (self.drift * time) % self.small[0]
        moved = cv2.warpAffine(self.clouds, np.float32([[1, 0, -shift], [0, 1, 0]]), self.small,
                               flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
        clouds = cv2.resize(np.clip(moved - 0.5, 0, None) * 10, self.size, interpolation=cv2.INTER_LINEAR)
        return self.static + clouds + self.noise[rng.integers(NOISE_BANK)]


class _WorldView:
    """A camera's background: the world seen at the camera's pose of each instant."""

    def __init__(self, rng, world: World, poses: Poses, width: int, height: int):
        self.world, self.poses, self.size = world, poses, (width, height)
        self.noise = _noise_bank(rng, width, height)

    def image(self, time: float, rng) -> np.ndarray:
        K, R, t = (p[0] for p in self.poses([time]))
        return self.world.image(K, R, t, self.size) + self.noise[rng.integers(NOISE_BANK)]


def _draw(image: np.ndarray, positions: np.ndarray, radius: float, level: float) -> None:
    """Blend a disc of `radius` px moving through `positions` (the exposure's samples, (m, 2)) into
    image, anti-aliased: the average of the discs, in place."""
    height, width = image.shape
    reach = radius + 2
    x0, y0 = np.floor(positions.min(axis=0) - reach).astype(int)
    x1, y1 = np.ceil(positions.max(axis=0) + reach).astype(int) + 1
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, width), min(y1, height)
    if x1 <= x0 or y1 <= y0:
        return
    ys, xs = np.mgrid[y0:y1, x0:x1].astype(np.float32)
    cover = np.zeros(xs.shape, np.float32)
    for x, y in positions:
        cover += np.clip(radius + 0.5 - np.hypot(xs - x, ys - y), 0, 1)
    cover /= len(positions)
    patch = image[y0:y1, x0:x1]
    image[y0:y1, x0:x1] = patch * (1 - cover) + level * cover


def _encoder(path: Path, camera: VideoCamera, coded: tuple[int, int]):
    container = av.open(str(path), "w")
    stream = container.add_stream("libx264", rate=Fraction(camera.fps).limit_denominator(1001))
    stream.width, stream.height = coded
    stream.pix_fmt = "yuv420p"
    stream.time_base = TIME_BASE
    stream.codec_context.time_base = TIME_BASE
    stream.options = {"crf": str(camera.crf), "preset": "veryfast"}
    if camera.rotation:
        stream.set_display_rotation(camera.rotation)
    return container, stream


def _yuv(luma: np.ndarray) -> np.ndarray:
    """A yuv420p frame array (rows: Y, then U and V at half resolution) of a pale blue picture."""
    height, width = luma.shape
    chroma = np.empty((height // 2, width), np.uint8)
    chroma[: height // 4].fill(SKY_CHROMA[0])
    chroma[height // 4:].fill(SKY_CHROMA[1])
    return np.concatenate([luma, chroma])


SOUND_RATES = {"aac": 48000, "pcm": 44100}
SOUND_BLOCK = 1024  # samples per audio frame


class _SoundTrack:
    """A camera's sound written beside its pictures, a block of samples at a time."""

    def __init__(self, container, codec: str, microphone):
        self.rate, self.microphone, self.container = SOUND_RATES[codec], microphone, container
        self.stream = container.add_stream("aac" if codec == "aac" else "pcm_s16le", rate=self.rate)
        self.stream.layout = "mono"
        self.format = "fltp" if codec == "aac" else "s16"
        self.written = 0  # samples

    def until(self, seconds: float) -> None:
        while (self.written + SOUND_BLOCK) / self.rate <= seconds:
            self._write()

    def finish(self, seconds: float) -> None:
        self.until(seconds)
        self.container.mux(self.stream.encode(None))

    def _write(self) -> None:
        samples = self.microphone((self.written + np.arange(SOUND_BLOCK)) / self.rate)
        data = samples[None] if self.format == "fltp" else np.round(samples * 32767).astype(np.int16)[None]
        frame = av.AudioFrame.from_ndarray(data, format=self.format, layout="mono")
        frame.sample_rate, frame.pts = self.rate, self.written
        self.container.mux(self.stream.encode(frame))
        self.written += SOUND_BLOCK


@dataclass
class Sprite:
    """One object as a camera sees it: positions(camera times, s) -> (m, 2) displayed px (NaN
    where it is not seen), drawn as a disc of radius px at grey level."""

    positions: Callable[[np.ndarray], np.ndarray]
    radius: float
    level: float


def projected_sprite(path, obj: MovingObject, camera: VideoCamera, poses: Poses) -> Sprite:
    """A 3D path in world time seen by a camera at its poses; its radius from the median depth."""
    def positions(times):
        times = np.asarray(times, dtype=float)
        return project(poses(times), path(camera.start + times))

    depth = np.median((path(np.linspace(0, 60, 200)) @ poses.R.T - poses.R @ poses.centre)[:, 2])
    radius = max(1.5, 0.5 * obj.size * poses.K[0, 0] / float(depth))
    return Sprite(positions, radius, 40.0 if obj.kind == "drone" else 120.0)


def detections_sprite(track: np.ndarray, first_frame: float, fps: float, radius: float = 4.0,
                      max_gap: float = 1.5) -> Sprite:
    """A recorded track (rows [frame, x, y]) replayed: at file time t, frame first_frame + fps * t,
    interpolated between detections at most max_gap frames apart, unseen elsewhere."""
    frames, points = track[:, 0], track[:, 1:3]

    def positions(times):
        f = first_frame + fps * np.asarray(times, dtype=float)
        after = np.clip(np.searchsorted(frames, f), 1, len(frames) - 1)
        before = after - 1
        weight = (f - frames[before]) / (frames[after] - frames[before])
        out = points[before] + weight[:, None] * (points[after] - points[before])
        seen = (frames[after] - frames[before] <= max_gap) & (weight >= 0) & (weight <= 1)
        out[~seen] = np.nan
        return out

    return Sprite(positions, radius, 40.0)


def render_video(path, camera: VideoCamera, sprites: list[Sprite], times: np.ndarray,
                 rng: np.random.Generator, backdrop=None, microphone=None) -> list[np.ndarray]:
    """Encode the camera's frames at `times` (s) with every sprite drawn, motion-blurred over half
    a frame period, over backdrop (default: the sky), and its sound (camera.sound) from
    microphone (a synthetic.sound.Microphone); returns per sprite its true displayed centre per
    frame (NaN: not seen)."""
    exposure = 0.5 / camera.fps
    offsets = np.linspace(-exposure / 2, exposure / 2, BLUR_SAMPLES)
    k_turns = camera.rotation // 90
    coded = (camera.height, camera.width) if k_turns % 2 else (camera.width, camera.height)
    sky = backdrop or _Sky(rng, camera.width, camera.height)
    truth = [np.full((len(times), 2), np.nan) for _ in sprites]
    container, stream = _encoder(Path(path), camera, coded)
    with container:
        sound = None if camera.sound is None else _SoundTrack(container, camera.sound, microphone)
        for n, time in enumerate(times):
            image = sky.image(time, rng)
            for k, sprite in enumerate(sprites):
                positions = sprite.positions(time + offsets)
                if not np.isfinite(positions).all():
                    continue
                _draw(image, positions, sprite.radius, sprite.level)
                centre = positions.mean(axis=0)
                if (0 <= centre[0] <= camera.width - 1) and (0 <= centre[1] <= camera.height - 1):
                    truth[k][n] = centre
            luma = np.clip(image + 0.5, 0, 255).astype(np.uint8)
            luma = np.ascontiguousarray(np.rot90(luma, -k_turns))  # stored coded: the display turns it back
            frame = av.VideoFrame.from_ndarray(_yuv(luma), format="yuv420p")
            frame.pts = int(round(time / float(TIME_BASE)))
            frame.time_base = TIME_BASE
            container.mux(stream.encode(frame))
            if sound is not None:
                sound.until(time)
        container.mux(stream.encode(None))
        if sound is not None:
            sound.finish(times[-1] + 1.0 / camera.fps)
    return truth


def render_detections(path, camera: VideoCamera, track: np.ndarray, first_frame: int, n_frames: int,
                      radius: float = 4.0, seed: int | None = None) -> RenderedVideo:
    """A camera's recorded detections (rows [frame, x, y] at its resolution) replayed as a
    constant-rate video of n_frames frames from first_frame: the drone as a dark disc wherever it
    was detected, over the renderer's sky. Frame k of the file is the recording's first_frame + k."""
    rng = np.random.default_rng(seed)
    times = np.round(np.arange(n_frames) / camera.fps / float(TIME_BASE)) * float(TIME_BASE)
    truth = render_video(path, camera, [detections_sprite(track, first_frame, camera.fps, radius)], times, rng)
    return RenderedVideo(Path(path), camera, times, truth)


def _intrinsics(camera: VideoCamera) -> np.ndarray:
    focal = 1.2 * camera.width
    return np.array([[focal, 0, (camera.width - 1) / 2], [0, focal, (camera.height - 1) / 2], [0, 0, 1]])


def _object_path(rng, speed: float, height: float):
    """A smooth 3D path in world time (s), moving about `speed` m/s, around `height` m up."""
    curve = _smooth_curve(rng)
    probe = np.linspace(0, 60, 6001)
    metres_per_unit = np.median(np.linalg.norm(np.diff(curve(probe), axis=0), axis=1)) / 0.01
    scale = speed / metres_per_unit
    lift = np.array([0.0, -height, 0.0])
    return lambda world_time: curve(np.asarray(world_time) * scale) + lift


def render_scene(folder, cameras: list[VideoCamera], *, duration: float = 10.0, objects=None, speed: float = 1.5,
                 seed: int | None = None, sound_sources: str = "scene") -> VideoScene:
    """Render every camera (files folder/<name>.mp4) watching the objects (default: one drone)
    for `duration` seconds of each camera's clock. Cameras stand 10-12 m from the scene, spread
    over about 60 degrees around it; speed: the objects' speed in m/s. Where a camera moves,
    every camera sees the textured world (else the sky). Cameras with sound record the scene's
    sound_sources (synthetic.sound.WorldSound)."""
    rng = np.random.default_rng(seed)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    objects = [MovingObject()] if objects is None else list(objects)
    paths = [_object_path(rng, speed, 0.5 * k) for k in range(len(objects))]
    world = World(np.random.default_rng(rng.integers(2**31))) if any(c.motion for c in cameras) else None
    sound_rng = np.random.default_rng(None if seed is None else [seed, 1])  # apart: pictures render as without sound
    latest = max(c.start for c in cameras) + duration
    sound = WorldSound(sound_rng, latest, paths[0], sound_sources) if any(c.sound for c in cameras) else None
    videos = []
    for k, camera in enumerate(cameras):
        angle = (k - (len(cameras) - 1) / 2) * 1.0 / max(1, len(cameras) - 1) + rng.uniform(-0.1, 0.1)
        centre = Rotation.from_rotvec([0.0, angle, 0.0]).apply([0.0, 0.0, -11.0]) + rng.uniform(-1, 1, 3)
        R, t = _look_at(centre, np.array([0.0, -0.25 * len(objects), 0.0]))
        shake_seed = 0 if camera.motion is None else int(rng.integers(2**31))  # still cameras draw as before
        poses = Poses(_intrinsics(camera), R, t, camera.motion, shake_seed)
        path = folder / camera.file_name
        sprites = [projected_sprite(moving, obj, camera, poses) for moving, obj in zip(paths, objects)]
        times = frame_times(camera, duration, rng)
        backdrop = None if world is None else _WorldView(rng, world, poses, camera.width, camera.height)
        microphone = None if sound is None else Microphone(sound, poses.centre, camera.start, sound_rng.uniform(0.6, 1.4),
                                                           0.003, int(sound_rng.integers(2**31)))
        truth = render_video(path, camera, sprites, times, rng, backdrop, microphone)
        K0, R0, t0 = (p[0] for p in poses(times[:1]))
        video = RenderedVideo(path, camera, times, truth, K0, R0, t0)
        if camera.motion is not None:
            still = tuple(np.repeat(p, len(times), 0) for p in poses(times[:1]))
            video.reference = [project(still, moving(camera.start + times)) for moving in paths]
        videos.append(video)
    return VideoScene(videos, objects, sound)


def render_pair(folder, *, seed: int | None = None, duration: float = 10.0, size=(640, 360), fps=(30.0, 25.0),
                offset: float | None = None, variable: bool = False, speed: float = 2.5,
                motion=(None, None), sound: str | None = None) -> VideoScene:
    """Two cameras of `size` at frame rates `fps` watching one drone flying at `speed` m/s;
    camera 2 starts `offset` seconds before camera 1 (default: a draw in [-1.5, 1.5] s);
    variable: camera 2 is phone-like; motion: each camera's CameraPath (None: still); sound:
    both record the scene's sound (camera 1 AAC in cam1.mp4, camera 2 PCM in cam2.mov), "scene"
    (engine, claps, voice) or "claps" (from one spot), None for silent files."""
    rng = np.random.default_rng(seed)
    offset = float(rng.uniform(-1.5, 1.5)) if offset is None else float(offset)
    width, height = size
    codecs = (None, None) if sound is None else ("aac", "pcm")
    cameras = [VideoCamera("cam1", width, height, fps[0], start=max(offset, 0.0), motion=motion[0], sound=codecs[0]),
               VideoCamera("cam2", width, height, fps[1], start=max(-offset, 0.0), variable=variable,
                           motion=motion[1], sound=codecs[1])]
    return render_scene(folder, cameras, duration=duration, speed=speed, seed=int(rng.integers(2**31)),
                        sound_sources=sound or "scene")
