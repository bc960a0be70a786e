"""The pipeline's parts on their own: walking passes, the threads, the staging folder, .mot, the
outputs written as the records come."""

import os
import threading

import cv2
import numpy as np
import pytest

from gaitrs import InvalidInputError, Pose, TrackConfig, synth
from gaitrs._staging import staged_folder
from gaitrs._threads import Sink, opencv_in_one_thread, prefetch
from gaitrs.mot import write_mot
from gaitrs.outputs import RecordOutputs
from gaitrs.passes import find_passes
from gaitrs.pipeline import AHEAD_BYTES, TrackOptions, config_for, frames_ahead, track_video
from gaitrs.posecsv import write_pose_csv
from gaitrs.results import FrameRecord
from gaitrs.smoothing import CUTOFF_HZ, Smoother

FPS, STATURE = 25.0, 100.0


def records(xs, facing=-1, partial=()):
    """One record per x (``None``: no person), 25 frames/s."""
    return [FrameRecord(i, i / FPS, None if x is None else Pose(x, 150, hip_l=float(i % 30)), 0.1,
                        "no person" if x is None else "tracked", None if x is None else facing, i in partial)
            for i, x in enumerate(xs)]


def test_a_stand_between_two_walks_is_split_halfway():
    xs = [300 - 3 * i for i in range(40)] + [180] * 20 + [180 + 2 * i for i in range(40)]
    first, second = find_passes(records(xs), FPS, STATURE)
    assert (first.motion, second.motion) == (-1, 1) and first.facing == second.facing == -1
    assert first.first == 0 and second.last == 99 and 45 <= first.last <= 55 and second.first == first.last + 1


def test_a_short_gap_is_bridged_and_a_long_one_ends_the_pass():
    xs = [100 + 3 * i for i in range(20)]
    bridged = find_passes(records(xs[:10] + [None] * 3 + xs[13:]), FPS, STATURE)
    assert [(p.first, p.last, p.statuses.get("no person")) for p in bridged] == [(0, 19, 3)]
    apart = find_passes(records(xs[:8] + [None] * 8 + xs[16:]), FPS, STATURE)
    assert [(p.first, p.last) for p in apart] == [(0, 7), (16, 19)]


def test_frames_cut_by_the_border_do_not_vote_on_the_motion():
    xs = [20 - 2 * i for i in range(8)] + [200 - 3 * i for i in range(30)]  # the model drifts off the edge first
    (walk,) = find_passes(records(xs, partial=range(8)), FPS, STATURE)
    assert (walk.first, walk.last, walk.motion, walk.partial) == (0, 37, -1, 8)


def test_facing_is_the_majority_and_ranges_are_percentiles():
    walk_records = records([100 + 3 * i for i in range(30)])
    walk_records[3] = FrameRecord(3, 3 / FPS, walk_records[3].pose, 0.1, "recovered", 1)
    (walk,) = find_passes(walk_records, FPS, STATURE)
    assert walk.facing == -1 and walk.facing_share == pytest.approx(29 / 30)
    assert walk.angle_ranges["hip_l"] == pytest.approx((1.4, 27.6), abs=0.11)
    assert walk.statuses == {"tracked": 29, "recovered": 1}


def test_a_pass_counts_the_frames_with_a_joint_at_an_end_of_its_range_of_motion():
    walk_records = records([100 + 3 * i for i in range(30)])
    for i in (4, 5, 6):  # the far ankle pinned at its +35 deg dorsiflexion, the knee at its -10
        pose = walk_records[i].pose.replace(ankle_r=35.0, knee_l=-10.0 if i == 6 else 0.0)
        walk_records[i] = FrameRecord(i, i / FPS, pose, 0.1, "tracked", -1)
    walk_records[7] = FrameRecord(7, 7 / FPS, walk_records[7].pose.replace(ankle_r=34.9), 0.1, "tracked", -1)
    (walk,) = find_passes(walk_records, FPS, STATURE)
    assert walk.at_limit == {"knee_l": 1, "ankle_r": 3} and walk.posed == 30
    assert walk.to_json()["at_limit"] == {"knee_l": 1, "ankle_r": 3}


def test_a_joint_at_its_limit_in_a_tenth_of_a_pass_is_warned_of():
    from types import SimpleNamespace

    from gaitrs.pipeline import _warnings

    walk_records = records([100 + 3 * i for i in range(50)])
    for i in range(5):
        walk_records[i] = FrameRecord(i, i / FPS, walk_records[i].pose.replace(ankle_r=35.0), 0.1, "tracked", -1)
    (walk,) = find_passes(walk_records, FPS, STATURE)
    outputs = SimpleNamespace(posed=50, frames=50, passes=[walk])
    (line,) = _warnings(SimpleNamespace(truncation=None), outputs)
    assert "pass 1 (frames 0-49): ankle_r" in line and "5 of 50 frames" in line and "+35" in line
    (fewer,) = find_passes(walk_records[1:], FPS, STATURE)  # 4 of 49: under a tenth
    assert _warnings(SimpleNamespace(truncation=None), SimpleNamespace(posed=49, frames=49, passes=[fewer])) == []
    (short,) = find_passes(walk_records[1:20], FPS, STATURE)  # 4 of 19: a fifth, but only 4 frames
    assert _warnings(SimpleNamespace(truncation=None), SimpleNamespace(posed=19, frames=19, passes=[short])) == []


def test_frames_not_seen_whole_are_left_out_of_the_angle_ranges():
    walk_records = records([100 + 3 * i for i in range(30)], partial=range(5))
    for i in (20, 21):  # marked uncertain, their hips far off
        walk_records[i] = FrameRecord(i, i / FPS, Pose(160 + i, 150, hip_l=80.0), 0.3, "uncertain", -1)
    (walk,) = find_passes(walk_records, FPS, STATURE)
    seen = [float(i % 30) for i in range(5, 30) if i not in (20, 21)]
    assert walk.angle_ranges["hip_l"] == pytest.approx(tuple(np.percentile(seen, (5, 95))), abs=0.051)
    assert walk.statuses == {"tracked": 28, "uncertain": 2}


@pytest.mark.parametrize("threaded", [True, False])
def test_prefetch_yields_in_order_and_hands_on_an_error(threaded):
    assert list(prefetch(range(50), depth=2, threaded=threaded)) == list(range(50))

    def failing():
        yield 1
        raise InvalidInputError("bad frame")

    with pytest.raises(InvalidInputError, match="bad frame"):
        list(prefetch(failing(), threaded=threaded))


@pytest.mark.parametrize("threaded", [True, False])
def test_leaving_a_prefetch_early_closes_its_producer(threaded):
    closed = []

    def endless():
        try:
            while True:
                yield 0
        finally:
            closed.append(True)

    frames = prefetch(endless(), threaded=threaded)
    for _ in frames:
        break
    frames.close()  # as the loop's frame going away does, at once in CPython
    assert closed == [True]


@pytest.mark.parametrize("threaded", [True, False])
def test_a_sink_consumes_everything_and_hands_on_an_error(threaded):
    seen = []
    with Sink(seen.append, depth=2, threaded=threaded) as sink:
        for item in range(20):
            sink.put(item)
    assert seen == list(range(20))

    def consume(item):
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"), Sink(consume, threaded=threaded) as sink:
        sink.put(1)


def test_the_frames_observed_ahead_are_bounded_by_their_images_bytes():
    assert frames_ahead((384, 288)) == frames_ahead((640, 360)) == 32
    assert frames_ahead((1280, 720)) == 9 and frames_ahead((3840, 2160)) == frames_ahead((7680, 4320)) == 4
    assert all(frames_ahead(size) * 3 * size[0] * size[1] <= max(AHEAD_BYTES, 4 * 3 * size[0] * size[1])
               for size in ((100, 100), (640, 480), (1920, 1080), (5000, 3000)))


def test_opencv_runs_in_one_thread_until_the_last_block_in_any_thread_ends():
    before = cv2.getNumThreads()
    cv2.setNumThreads(3)
    try:
        first, second = opencv_in_one_thread(), opencv_in_one_thread()
        first.__enter__()
        inside = threading.Thread(target=second.__enter__)
        inside.start(), inside.join()
        assert cv2.getNumThreads() == 1
        first.__exit__(None, None, None)
        assert cv2.getNumThreads() == 1  # the other thread's block still runs
        second.__exit__(None, None, None)
        assert cv2.getNumThreads() == 3
        with pytest.raises(ValueError), opencv_in_one_thread():
            raise ValueError
        assert cv2.getNumThreads() == 3
    finally:
        cv2.setNumThreads(before)


def test_a_threaded_track_runs_opencv_in_its_own_threads_alone(tmp_path, monkeypatch):
    counts, add = [], RecordOutputs.add

    def counted(self, *arguments):
        counts.append(cv2.getNumThreads())
        add(self, *arguments)

    monkeypatch.setattr(RecordOutputs, "add", counted)
    video = tmp_path / "walk.avi"
    synth.write_sequence(tmp_path, synth.Walker(stature=120), synth.Scene(width=320, height=240, seed=2), 30,
                         video_name=video.name)
    before = cv2.getNumThreads()
    track_video(video, tmp_path / "out")
    assert len(counts) == 30 and set(counts) == {1} and cv2.getNumThreads() == before


def test_without_threads_the_pipeline_starts_none_and_writes_the_same_files(tmp_path, monkeypatch):
    """``threaded=False`` (a batch worker beside others): every stage in the caller's thread,
    and pose.csv, pose.mot and the summary's passes as with the threads. She enters cut by the
    image's side, so that the entry is tracked backward (beside the forward tracker, or not)."""
    video = tmp_path / "walk.avi"
    walker = synth.Walker(stature=120, direction=-1, x0=330)
    synth.write_sequence(tmp_path, walker, synth.Scene(width=320, height=240, seed=2), 40, video_name=video.name)
    threaded = track_video(video, tmp_path / "threaded")
    started = []
    monkeypatch.setattr(threading.Thread, "start", lambda thread: started.append(thread.name))
    alone = track_video(video, tmp_path / "alone", TrackOptions(threaded=False))
    assert started == []
    for name in ("pose.csv", "pose.mot"):
        assert (tmp_path / "alone" / name).read_bytes() == (tmp_path / "threaded" / name).read_bytes(), name
    assert alone.summary["passes"] == threaded.summary["passes"] and alone.summary["statuses"]["tracked"] > 20


def test_a_failed_job_leaves_the_output_folder_as_it_was(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "pose.csv").write_text("old")
    with pytest.raises(RuntimeError), staged_folder(out) as stage:
        (stage / "pose.csv").write_text("half")
        raise RuntimeError
    assert (out / "pose.csv").read_text() == "old" and list(tmp_path.iterdir()) == [out]
    with staged_folder(out) as stage:
        (stage / "pose.csv").write_text("new")
    umask = os.umask(0)
    os.umask(umask)
    assert (out / "pose.csv").read_text() == "new" and (out / "pose.csv").stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_file_written_whole_gets_the_mode_a_new_file_gets(tmp_path):
    """atomic_path's temporary file is 0600; the file it becomes is readable as any file the
    user makes (gaitrs synth's truth.csv, a batch's index were left readable by their owner
    alone)."""
    umask = os.umask(0)
    os.umask(umask)
    files = synth.write_sequence(tmp_path, synth.Walker(stature=60), synth.Scene(96, 72), frames=3)
    for path in (files.truth, files.description, files.video):
        assert path.stat().st_mode & 0o777 == 0o666 & ~umask, path


def test_the_mot_file_leaves_out_frames_without_a_pose(tmp_path):
    write_mot(tmp_path / "a.mot", records([100, None, 106]), name="a")
    lines = (tmp_path / "a.mot").read_text().splitlines()
    assert lines[2] == "nRows=2" and [line.split("\t")[0] for line in lines[7:]] == ["0.000000", "0.080000"]


@pytest.mark.parametrize("cutoff", [0.0, CUTOFF_HZ])
def test_outputs_written_as_records_come_equal_those_written_at_once(tmp_path, cutoff):
    """As fitted (``cutoff`` 0) or low-pass filtered, as the records come and at once."""
    given = records([300 - 3 * i for i in range(40)] + [None] * 10 + [100 + 3 * i for i in range(30)])
    files = {role: tmp_path / name for role, name in (("pose", "pose.csv"), ("mot", "pose.mot"), ("angles", "angles.png"))}
    with RecordOutputs(files, "walk", FPS, "walk", cutoff) as outputs:
        for record in given:
            outputs.add(record, STATURE)
        outputs.finish()
    smoother = Smoother(FPS, cutoff)
    walk = [ready for record in given for ready in smoother.add(record)] + smoother.finish()
    assert (outputs.cutoff is None) == (cutoff == 0) and (walk == given) == (cutoff == 0)
    write_pose_csv(tmp_path / "whole.csv", (record.row() for record in walk))
    write_mot(tmp_path / "whole.mot", walk, name="walk")
    assert files["pose"].read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert files["mot"].read_bytes() == (tmp_path / "whole.mot").read_bytes()
    assert outputs.passes == find_passes(walk, FPS, STATURE) and len(outputs.passes) == 2
    assert (outputs.frames, outputs.first, outputs.last, outputs.posed) == (80, 0, 79, True)
    assert outputs.statuses == {"tracked": 70, "no person": 10} and files["angles"].stat().st_size > 10_000


def test_outputs_left_on_an_error_leave_no_file(tmp_path):
    files = {role: tmp_path / name for role, name in (("pose", "pose.csv"), ("mot", "pose.mot"), ("angles", "angles.png"))}
    with pytest.raises(OSError, match="disk full"), RecordOutputs(files, "walk", FPS, "walk") as outputs:
        for record in records([100, 103, 106]):
            outputs.add(record, STATURE)
        raise OSError("disk full")
    assert list(tmp_path.iterdir()) == []


def test_below_25_frames_a_second_the_tracked_frames_window_widens(tmp_path):
    """A joint turns further between frames of a slower video: ``gaitrs track``'s default
    window is measured at 25 frames/s and widened by 25 / fps below it, left as it is above."""
    assert all(config_for(fps) == TrackConfig() for fps in (25.0, 30.0, 120.0, 0.0, float("nan")))
    assert config_for(12.5).change_window == pytest.approx(2 * TrackConfig().change_window)
    video = tmp_path / "walk.avi"
    synth.write_sequence(tmp_path, synth.Walker(stature=120), synth.Scene(width=320, height=240, fps=12.5, seed=4), 30,
                         video_name=video.name)
    runs = {name: track_video(video, tmp_path / name, TrackOptions(config=config)).files["pose"].read_bytes()
            for name, config in [("default", None), ("widened", TrackConfig(change_window=2.0)),
                                 ("as_at_25", TrackConfig())]}
    assert runs["default"] == runs["widened"] != runs["as_at_25"]
