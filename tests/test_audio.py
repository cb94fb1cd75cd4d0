"""Sound as a second clock: audio decoded on the file's own clock (AAC in MP4, PCM in MOV, at
different rates), the offset by GCC-PHAT within a millisecond, the clock rate from its drift, and
clear reasons for silence and for a file without sound."""

import av
import numpy as np
import pytest

import camsync
from camsync.audio import AudioError, audio_offset, read_audio

WORLD_RATE = 96000


def world_sound(seconds: float, seed: int) -> np.ndarray:
    """An engine whose pitch wanders, claps now and then, and a little noise, at WORLD_RATE."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds * WORLD_RATE)) / WORLD_RATE
    sound = 0.2 * np.sin(2 * np.pi * (180 * t + 20 * np.sin(0.3 * t))) + rng.normal(0, 0.02, len(t))
    length = int(0.02 * WORLD_RATE)
    for clap in rng.uniform(0, seconds - 0.1, int(seconds / 2)):
        k = int(clap * WORLD_RATE)
        sound[k:k + length] += rng.normal(0, 0.8, length) * np.exp(-np.arange(length) / (0.004 * WORLD_RATE))
    return sound


def recording(path, sound, first: float, seconds: float, rate: int, codec: str, clock_rate: float = 1.0,
              late: float = 0.0, gain: float = 1.0):
    """The world's sound from world time `first` for `seconds`, sampled by a camera whose clock runs
    clock_rate times the world's, written with its timestamps from `late` seconds (a stream that
    starts late on its file's clock), `gain` times as loud (clipped at full scale)."""
    times = first + np.arange(int(seconds * rate)) / (rate * clock_rate)
    signal = np.clip(gain * np.interp(times, np.arange(len(sound)) / WORLD_RATE, sound), -1, 1)
    fmt = "fltp" if codec == "aac" else "s16"
    with av.open(str(path), "w") as container:
        stream = container.add_stream(codec, rate=rate)
        stream.layout = "mono"
        for k in range(0, len(signal), 1024):
            piece = signal[k:k + 1024].astype(np.float32)
            data = piece.reshape(1, -1) if fmt == "fltp" else (np.clip(piece, -1, 1) * 32000).astype(np.int16)[None]
            frame = av.AudioFrame.from_ndarray(data, format=fmt, layout="mono")
            frame.sample_rate, frame.pts = rate, k + int(round(late * rate))
            for packet in stream.encode(frame):
                container.mux(packet)
        for packet in stream.encode(None):
            container.mux(packet)
    return path


@pytest.fixture(scope="module")
def sound():
    return world_sound(45.0, seed=1)


def test_the_offset_of_two_recordings_within_a_millisecond(tmp_path, sound):
    # Camera 1 (AAC, 48 kHz) records world time 2-32 s, camera 2 (PCM, 44.1 kHz) 5-40 s; each clock
    # starts at 0 with its recording, so at one instant camera 2's clock reads 3 s less.
    a = recording(tmp_path / "a.mp4", sound, 2.0, 30.0, 48000, "aac")
    b = recording(tmp_path / "b.mov", sound, 5.0, 35.0, 44100, "pcm_s16le")
    result = camsync.audio_offset(a, b)
    assert result.reliable and abs(result.offset_seconds - (-3.0)) < 1e-3, result
    assert abs(result.rate - 1.0) < 1e-5 and result.windows >= 3 and result.contrast > 5
    assert result.to_dict()["reliable"] is True


def test_a_stream_that_starts_late_and_one_that_clips_keep_their_offset(tmp_path, sound):
    # Camera 2's sound starts 1.5 s into its file's clock: its clock read 1.5 s at world time 5.
    a = recording(tmp_path / "a.mov", sound, 2.0, 30.0, 16000, "pcm_s16le", gain=12.0)  # mostly clipped
    b = recording(tmp_path / "b.mov", sound, 5.0, 20.0, 16000, "pcm_s16le", late=1.5)
    result = audio_offset(a, b)
    assert result.reliable and abs(result.offset_seconds - (-1.5)) < 1e-3, result


def test_the_rate_of_a_drifting_clock(tmp_path, sound):
    a = recording(tmp_path / "a.mov", sound, 1.0, 40.0, 16000, "pcm_s16le")
    b = recording(tmp_path / "b.mov", sound, 1.5, 40.0, 16000, "pcm_s16le", clock_rate=1.0005)
    result = audio_offset(a, b)
    # Camera 2's clock reads 1.0005 s per world second from world 1.5 s: at camera 1's time t1 it
    # reads 1.0005 (t1 + 1 - 1.5).
    assert result.reliable and abs(result.rate - 1.0005) < 2e-5, result
    expected = 1.0005 * (result.time1 - 0.5)
    assert abs(result.offset_seconds - (expected - result.time1)) < 1e-3


def test_silence_and_a_file_without_sound_say_why(tmp_path, sound):
    quiet = recording(tmp_path / "quiet.mov", np.zeros_like(sound), 0.0, 10.0, 16000, "pcm_s16le")
    loud = recording(tmp_path / "loud.mov", sound, 0.0, 10.0, 16000, "pcm_s16le")
    result = audio_offset(loud, quiet)
    assert not result.reliable and "its sound is silent" in result.reasons[0]
    assert read_audio(loud).rate == 8000 and abs(read_audio(loud).duration - 10.0) < 0.01
    video = tmp_path / "video.mp4"
    with av.open(str(video), "w") as container:
        stream = container.add_stream("libx264", rate=25)
        stream.width, stream.height, stream.pix_fmt = 64, 64, "yuv420p"
        for k in range(5):
            frame = av.VideoFrame.from_ndarray(np.full((64, 64, 3), 20 * k, np.uint8), format="rgb24")
            for packet in stream.encode(frame):
                container.mux(packet)
        for packet in stream.encode(None):
            container.mux(packet)
    with pytest.raises(AudioError, match="video.mp4: no audio stream"):
        audio_offset(loud, video)
    with pytest.raises(ValueError, match="no such video"):
        audio_offset(loud, tmp_path / "missing.mp4")


def with_sound(video, out, sound, start: float, delay: float):
    """The video with a sound track added: at its clock time t the world's sound of time
    t + start - delay (heard delay seconds late), AAC at 48 kHz."""
    rate = 48000
    with av.open(str(video)) as source, av.open(str(out), "w") as target:
        picture = target.add_stream_from_template(source.streams.video[0])
        audio = target.add_stream("aac", rate=rate)
        audio.layout = "mono"
        for packet in source.demux(source.streams.video[0]):
            if packet.dts is not None:
                packet.stream = picture
                target.mux(packet)
        seconds = float(source.duration) / 1e6 if source.duration else 10.0
        times = np.arange(int(seconds * rate)) / rate + start - delay
        signal = np.interp(times, np.arange(len(sound)) / WORLD_RATE, sound).astype(np.float32)
        for k in range(0, len(signal), 1024):
            frame = av.AudioFrame.from_ndarray(signal[k:k + 1024].reshape(1, -1), format="fltp", layout="mono")
            frame.sample_rate, frame.pts = rate, k
            for packet in audio.encode(frame):
                target.mux(packet)
        for packet in audio.encode(None):
            target.mux(packet)
    return out


@pytest.mark.slow
def test_sync_of_two_videos_reports_their_sound_and_its_travel_delay(tmp_path):
    import json

    from click.testing import CliRunner

    from camsync.cli import main
    from camsync.synthetic import render_pair

    scene = render_pair(tmp_path / "videos", seed=1, variable=True)
    sound = world_sound(30.0, seed=4)
    # Camera 2 hears the scene 25 ms later than camera 1 (8.6 m farther from the sound).
    paths = [with_sound(v.path, tmp_path / f"sound{k}.mp4", sound, 5.0 + v.camera.start, 0.025 * k)
             for k, v in enumerate(scene.videos)]
    run = CliRunner().invoke(main, ["sync", *map(str, paths), "--json", "-", "--no-cache", "-q"])
    assert run.exit_code == 0, run.output
    data = json.loads(run.output)
    audio = data["audio"]
    assert audio["reliable"] and abs(audio["delay_seconds"] - 0.025) < 2e-3, audio
    assert abs(audio["offset_seconds"] - (scene.offset() + 0.025)) < 2e-3 and abs(audio["distance_m"] - 8.6) < 0.7
    # The visual answer stands alone: the sound never moves it.
    assert abs(data["offset_seconds"] - scene.offset()) * 25 < 0.1


@pytest.fixture(scope="module")
def clapped(tmp_path_factory):
    """Two rendered cameras that hear claps from one spot: camera 1 AAC in MP4, camera 2 PCM in MOV."""
    from camsync.synthetic import render_pair

    return render_pair(tmp_path_factory.mktemp("clapped"), seed=3, variable=True, sound="claps")


def test_the_renderer_records_each_cameras_sound_after_its_travel_time(clapped):
    codecs = []
    for video in clapped.videos:
        with av.open(str(video.path)) as container:
            codecs.append((video.path.suffix, container.streams.audio[0].codec_context.name))
    assert codecs == [(".mp4", "aac"), (".mov", "pcm_s16le")]
    result = audio_offset(*(v.path for v in clapped.videos))
    assert result.reliable and abs(result.offset_seconds - clapped.sound_offset()) < 1e-3


def test_the_sound_narrows_the_search_and_a_window_elsewhere_finds_nothing_reliable(clapped):
    from camsync.pair.options import SearchOptions, SyncOptions
    from camsync.pair.sound_window import sound_window
    from camsync.video import track

    tracks = [track(v.path, cache=False) for v in clapped.videos]
    sound = audio_offset(*(v.path for v in clapped.videos))
    window = sound_window(*tracks, sound.offset_seconds, sound.time1)
    free = camsync.synchronize(*tracks, seed=0)
    narrowed = camsync.synchronize(*tracks, options=SyncOptions(seed=0, search=SearchOptions(window=window)))
    assert narrowed.reliable and abs(narrowed.offset_seconds - free.offset_seconds) < 1e-3
    assert narrowed.n_ransac <= free.n_ransac
    elsewhere = sound_window(*tracks, sound.offset_seconds + 3.0, sound.time1)
    lost = camsync.synchronize(*tracks, options=SyncOptions(seed=0, search=SearchOptions(window=elsewhere)))
    assert not lost.reliable or abs(lost.offset_seconds - clapped.offset()) < 0.01


def test_a_search_window_must_be_ordered():
    from camsync.pair.options import SearchOptions, SyncOptions, resolved

    with pytest.raises(ValueError, match=r"search\.window must be finite with j_low < j_high"):
        resolved(SyncOptions(model="F", search=SearchOptions(window=(0.0, 5.0, 1.0))))


@pytest.mark.slow
def test_without_a_moving_object_the_answer_comes_from_the_sound(tmp_path):
    import json

    from click.testing import CliRunner

    from camsync.cli import main
    from camsync.synthetic import render_pair

    scene = render_pair(tmp_path / "still", seed=1, variable=True, sound="claps", speed=0.0, duration=6.0)
    out = tmp_path / "sync.json"
    run = CliRunner().invoke(main, ["sync", *(str(v.path) for v in scene.videos), "--json", str(out), "--no-cache",
                                    "--report", str(tmp_path / "report")])
    assert run.exit_code == 0, run.output
    data = json.loads(out.read_text())
    assert data["time_source"] == "audio" and data["reliable"]
    assert abs(data["offset_seconds"] - scene.sound_offset()) < 2e-3
    assert "no moving object tracked" in data["visual_reasons"][0]
    assert "--report not written" in run.output
