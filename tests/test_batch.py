"""``gaitrs batch``, run as a user runs it, on a small tree of short synthetic walks with one
corrupt file: the index, failures that stop nothing, resuming, one worker against two, a
worker process that dies, Ctrl-C, and the same batch on a Dask cluster on loopback."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gaitrs import synth
from gaitrs._pool import DIED, Job, Outcome, run_local
from gaitrs.batch import INDEX_COLUMNS, find_inputs, run_batch
from gaitrs.errors import GaitrsError
from gaitrs.pipeline import TrackOptions

SCENE = synth.Scene(192, 144, fps=25.0, seed=5)
FRAMES = 24
TRACKED = ["a/b/walk1.avi", "a/walk0.mp4", "c/masks", "c/walk2.mp4"]
CORRUPT = "bad/corrupt.mp4"


def gaitrs(*arguments, cwd, timeout=120):
    return subprocess.run([sys.executable, "-m", "gaitrs", *map(str, arguments)], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)


def index(out: Path) -> dict[str, dict[str, str]]:
    with open(out / "index.csv", newline="") as table:
        reader = csv.DictReader(table)
        assert tuple(reader.fieldnames) == INDEX_COLUMNS
        return {row["input"]: row for row in reader}


def poses(out: Path) -> dict[str, bytes]:
    return {name: (out / name / "pose.csv").read_bytes() for name in TRACKED}


def leftovers(out: Path) -> list[Path]:
    """Hidden files and folders below ``out``: staging folders, temporary files."""
    return list(out.rglob(".*"))


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    """Three short walks (mp4, MJPG avi, one with its silhouettes as a folder of PNGs), a
    corrupt "video", a text file and a hidden folder, which are not inputs."""
    root = tmp_path_factory.mktemp("batch") / "walks"
    for number, (folder, name) in enumerate([("a", "walk0.mp4"), ("a/b", "walk1.avi"), ("c", "walk2.mp4")]):
        walker = synth.Walker(stature=100, direction=1 if number != 1 else -1, phase=0.3 * number)
        synth.write_sequence(root / folder, walker, SCENE, FRAMES, video_name=name, masks=folder == "c")
    (root / "bad").mkdir()
    (root / CORRUPT).write_text("not a video")
    (root / "notes.txt").write_text("walks for the batch test")
    (root / ".cache").mkdir()
    shutil.copy(root / "a" / "walk0.mp4", root / ".cache" / "walk0.mp4")
    return root


@pytest.fixture(scope="module")
def one_worker(tree):
    """The tree batched by one worker process."""
    out = tree.parent / "one"
    return out, gaitrs("batch", tree, "-o", out, "--workers", 1, "--quiet", cwd=tree.parent)


def test_the_inputs_are_the_videos_and_frame_folders_in_the_tree(tree):
    assert [path.as_posix() for path in find_inputs(tree)] == ["a/b/walk1.avi", "a/walk0.mp4", CORRUPT, *TRACKED[2:]]


def test_a_corrupt_file_fails_alone_and_the_index_says_so(tree, one_worker):
    out, result = one_worker
    assert result.returncode == 3, result.stderr
    assert result.stderr.splitlines() == [
        "gaitrs batch: failed: bad/corrupt.mp4: not a video OpenCV can read (or damaged before its first frame)",
        f"gaitrs batch: warning: 1 failed; see {out / 'index.csv'}",
    ]
    assert "5 inputs in" in result.stdout and "4 tracked, 0 done before, 1 failed" in result.stdout
    rows = index(out)
    assert list(rows) == ["a/b/walk1.avi", "a/walk0.mp4", CORRUPT, "c/masks", "c/walk2.mp4"]
    assert rows[CORRUPT]["status"] == "failed" and rows[CORRUPT]["frames"] == ""
    assert rows[CORRUPT]["message"].startswith("not a video")
    for name in TRACKED:
        assert (rows[name]["status"], rows[name]["frames"], rows[name]["output"]) == ("done", str(FRAMES), name)
        assert float(rows[name]["seconds"]) > 0 and rows[name]["message"] == ""
        summary = json.loads((out / name / "summary.json").read_text())
        assert summary["frames"] == FRAMES and summary["input"] == str((tree / name).absolute())
        assert len((out / name / "pose.csv").read_text().splitlines()) == FRAMES + 1
    assert json.loads((out / "c/masks/summary.json").read_text())["kind"] == "silhouettes"
    assert not (out / CORRUPT).exists() and not leftovers(out)


def test_the_outputs_are_those_of_gaitrs_track(tree, one_worker, tmp_path):
    out, _ = one_worker
    assert gaitrs("track", tree / "a/walk0.mp4", "-o", tmp_path / "alone", "--quiet", cwd=tmp_path).returncode == 0
    assert (tmp_path / "alone" / "pose.csv").read_bytes() == (out / "a/walk0.mp4/pose.csv").read_bytes()
    assert sorted(p.name for p in (tmp_path / "alone").iterdir()) == sorted(p.name for p in (out / "a/walk0.mp4").iterdir())


def test_two_workers_write_the_same_poses_bit_for_bit(tree, one_worker):
    out, _ = one_worker
    result = gaitrs("batch", tree, "-o", tree.parent / "two", "--workers", 2, "--quiet", cwd=tree.parent)
    assert result.returncode == 3, result.stderr
    assert poses(tree.parent / "two") == poses(out)
    for name in TRACKED:
        assert (tree.parent / "two" / name / "pose.mot").read_bytes() == (out / name / "pose.mot").read_bytes()
        summaries = [json.loads((folder / name / "summary.json").read_text()) for folder in (out, tree.parent / "two")]
        for summary in summaries:
            del summary["seconds"], summary["cpu_seconds"]
        assert summaries[0] == summaries[1], name
    assert {k: r["status"] for k, r in index(tree.parent / "two").items()} == {k: r["status"] for k, r in index(out).items()}


@pytest.mark.parametrize("workers, given, threaded, tail", [(1, None, True, True), (2, None, False, True),
                                                            (4, None, False, True), (2, True, True, False),
                                                            (1, False, False, False), (2, False, False, False)])
def test_workers_as_many_as_the_cores_run_their_stages_in_turn(tree, tmp_path, monkeypatch, workers, given, threaded,
                                                               tail):
    """The pool alone keeps the cores busy once it has a worker per core: then each worker's
    pipeline runs without threads, but for the last inputs (``--threaded`` / ``--no-threaded``
    say otherwise for all)."""
    ran = []
    monkeypatch.setattr("gaitrs._pool.cores", lambda: 2)
    monkeypatch.setattr("gaitrs._pool.run_local",
                        lambda jobs, count, report, tail_threaded: ran.append((count, jobs, tail_threaded)))
    run_batch(tree, tmp_path / "out", workers=workers, threaded=given)
    ((count, jobs, tail_threaded),) = ran
    assert count == workers and {job.options.threaded for job in jobs.values()} == {threaded}
    assert tail_threaded == tail


def test_the_last_jobs_run_threaded_when_the_tail_is(tmp_path):
    """With ``tail_threaded`` a job started while fewer jobs wait than there are workers runs
    threaded: the last two of five with two workers; none without it."""
    jobs = {number: Job(tmp_path / f"in{number}", tmp_path / f"out{number}", TrackOptions(threaded=False))
            for number in range(5)}
    for tail, expected in ((True, [False, False, False, True, True]), (False, [False] * 5)):
        seen = {}
        run_local(jobs, 2, lambda number, outcome: seen.setdefault(number, outcome.message), threads_of, tail)
        assert [seen[number] == "threaded" for number in range(5)] == expected, tail


def test_a_second_run_skips_finished_outputs_and_redoes_half_finished_ones(tree, one_worker, tmp_path):
    """A run killed while moving walk0's files in left them without summary.json, and a
    staging folder; a run killed mid-job left a staging folder beside a finished output."""
    out = tmp_path / "out"
    shutil.copytree(one_worker[0], out)
    (out / "a/walk0.mp4/summary.json").unlink()
    (out / "a/walk0.mp4/pose.csv").write_text("frame,time_s\n0,")
    for stale in (out / "a/.walk0.mp4.partial-dead", out / "c/.masks.partial-dead"):
        stale.mkdir()
        (stale / "overlay.mp4").write_bytes(b"half")
    kept = {name: (out / name / "summary.json").stat().st_mtime_ns for name in TRACKED if name != "a/walk0.mp4"}
    result = gaitrs("batch", tree, "-o", out, "--quiet", cwd=tmp_path)
    assert result.returncode == 3 and "1 tracked, 3 done before, 1 failed" in result.stdout, result.stderr
    rows = index(out)
    assert {name: row["status"] for name, row in rows.items()} == {
        "a/b/walk1.avi": "skipped", "a/walk0.mp4": "done", CORRUPT: "failed", "c/masks": "skipped",
        "c/walk2.mp4": "skipped"}
    assert all(rows[name]["frames"] == str(FRAMES) and float(rows[name]["seconds"]) > 0 for name in TRACKED)
    assert kept == {name: (out / name / "summary.json").stat().st_mtime_ns for name in kept}
    assert poses(out) == poses(one_worker[0]) and not leftovers(out)


def threads_of(job: Job) -> Outcome:
    """A job that says whether it was to run threaded."""
    return Outcome("done", 1, 0.0, "threaded" if job.options.threaded else "in turn")


def crash_on_corrupt(job: Job) -> Outcome:
    """A job that kills its worker process on the corrupt file (as a crashing decoder would)."""
    if job.input.name == "corrupt.mp4":
        os._exit(11)
    time.sleep(0.2)
    return Outcome("done", 1, 0.2)


def test_a_job_that_kills_its_worker_fails_alone(tree, tmp_path):
    names = ["a/walk0.mp4", CORRUPT, "c/walk2.mp4", "a/b/walk1.avi"]
    jobs = {number: Job(tree / name, tmp_path / name) for number, name in enumerate(names)}
    outcomes: dict[int, list[Outcome]] = {}
    run_local(jobs, 2, lambda number, outcome: outcomes.setdefault(number, []).append(outcome), crash_on_corrupt)
    assert outcomes == {0: [Outcome("done", 1, 0.2)], 1: [Outcome("failed", message=DIED)],
                        2: [Outcome("done", 1, 0.2)], 3: [Outcome("done", 1, 0.2)]}


def test_ctrl_c_stops_the_workers_leaves_nothing_half_written_and_writes_the_index(tree, tmp_path):
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, "-m", "gaitrs", "batch", str(tree), "-o", str(out), "--workers", "2",
                                "--quiet"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not list(out.rglob(".*.partial-*")) and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.005)
    process.send_signal(signal.SIGINT)  # to the batch only, as `kill -INT` does: it tells its workers
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130 and stderr.splitlines() == [
        "gaitrs batch: interrupted; no file was left half-written"]
    rows = index(out)
    assert len(rows) == 5 and {row["status"] for row in rows.values()} <= {"done", "failed", "not run"}
    assert "not run" in {row["status"] for row in rows.values()} and not leftovers(out)
    assert all((out / name / "summary.json").exists() == (row["status"] == "done") for name, row in rows.items())


def test_bad_arguments_get_one_line_and_exit_2(tree, tmp_path):
    (tmp_path / "empty").mkdir()
    for arguments, message in [((tmp_path / "missing", "-o", "out"), "no such folder"),
                               ((tmp_path / "empty", "-o", "out"), "no video (.mp4"),
                               ((tree, "-o", "out", "--workers", 0), "--workers must be at least 1"),
                               ((tree, "-o", tree), "must not be the input folder")]:
        result = gaitrs("batch", *arguments, cwd=tmp_path)
        lines = result.stderr.strip().splitlines()
        assert result.returncode == 2 and len(lines) == 1 and message in lines[0], result.stderr
    assert not (tmp_path / "out").exists() and not (tree / "index.csv").exists()


def test_without_dask_the_scheduler_option_says_what_to_install(tree, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now raises ImportError
    with pytest.raises(GaitrsError, match=r"pip install 'gaitrs\[cluster\]'"):
        run_batch(tree, tmp_path / "out", scheduler="tcp://127.0.0.1:8786")
    assert not (tmp_path / "out").exists()


def scheduler_address(file: Path) -> str:
    """The address in the scheduler's file, once it is written whole."""
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        try:
            return json.loads(file.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.05)
    raise AssertionError("the Dask scheduler did not start within 30 s")


@pytest.fixture
def dask_cluster(tmp_path):
    """A Dask scheduler and two single-threaded worker processes on loopback, as a user
    starts them (``dask scheduler``, ``dask worker``); the scheduler's address."""
    pytest.importorskip("distributed", reason="Dask is an optional extra: pip install 'gaitrs[cluster]'")
    file = tmp_path / "scheduler.json"
    common = ["--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(file)]
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", *common], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--nworkers", "2",
                                "--nthreads", "1", "--host", "127.0.0.1", *common],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        yield scheduler_address(file)
    finally:
        for process in (workers, scheduler):
            process.terminate()
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()


def test_a_dask_cluster_writes_what_a_local_run_writes(tree, one_worker, dask_cluster, tmp_path):
    out = tmp_path / "out"
    result = gaitrs("batch", tree, "-o", out, "--scheduler", dask_cluster, "--quiet", cwd=tmp_path)
    assert result.returncode == 3, result.stderr
    assert poses(out) == poses(one_worker[0])
    assert {k: (r["status"], r["frames"]) for k, r in index(out).items()} == {
        k: (r["status"], r["frames"]) for k, r in index(one_worker[0]).items()}
    assert not leftovers(out)


def test_a_batch_without_overlays_and_plots_writes_the_same_tables(tree, one_worker):
    """``--no-overlay --no-plot``, for a gait database that wants the angles alone: each
    finished folder holds pose.csv, pose.mot and summary.json, the same tables as with every
    output."""
    out, _ = one_worker
    lean = tree.parent / "lean"
    result = gaitrs("batch", tree, "-o", lean, "--workers", 1, "--quiet", "--no-overlay", "--no-plot", cwd=tree.parent)
    assert result.returncode == 3, result.stderr  # the corrupt file, as in every run
    for name in TRACKED:
        assert sorted(path.name for path in (lean / name).iterdir()) == ["pose.csv", "pose.mot", "summary.json"]
        for table in ("pose.csv", "pose.mot"):
            assert (lean / name / table).read_bytes() == (out / name / table).read_bytes(), (name, table)
