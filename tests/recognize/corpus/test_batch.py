"""Batches of recordings: a process pool and a real Dask cluster give, in input order,
exactly what one worker gives; bad files get their error line and the others go on."""

import io
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from bags import LEFT_TOPIC, POSE_TOPIC, RIGHT_TOPIC, write_recording_bag

from recognize.corpus import dask_cluster
from recognize.corpus.batch import RecognitionJob, ordered_map
from recognize.exceptions import RecognizeError
from recognize.readers.csv_text import parse_csv_columns
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main

BAG_FLAGS = ["--pose-topic", POSE_TOPIC, "--left-wrench", LEFT_TOPIC, "--right-wrench", RIGHT_TOPIC]


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    """Six simulated recordings (one a ROS 1 bag) and three bad files (one a truncated bag)."""
    folder = tmp_path_factory.mktemp("corpus")
    rng = np.random.default_rng(11)
    paths = []
    for k, (base, interaction) in enumerate([("axial", "slip"), ("prismatic", "rigid"), ("planar", "free"),
                                             ("axial", "rigid"), ("prismatic", "slip"), ("axial", "free")]):
        demo = simulate(random_scenario(base, interaction, rng), seed=k)
        csv_path = write_demonstration(demo, folder / f"rec{k}.csv")[0]
        paths.append(str(csv_path))
    columns, _ = parse_csv_columns((folder / "rec4.csv").read_text(), "rec4.csv")
    paths[4] = str(write_recording_bag(folder / "rec4.bag", "ros1", columns))
    broken = folder / "broken.csv"
    broken.write_text("t,x,y,z\n0,1,2\n")
    cut = folder / "cut.bag"
    cut.write_bytes(Path(paths[4]).read_bytes()[:5000])
    paths.insert(2, str(broken))
    paths.insert(4, str(cut))
    paths.append(str(folder / "absent.csv"))
    return paths


def _output(argv, capsys):
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_two_workers_print_what_one_worker_prints(corpus, capsys):
    one = _output(["recognize", "--json", *corpus, *BAG_FLAGS], capsys)
    two = _output(["recognize", "--json", *corpus, *BAG_FLAGS, "--workers", "2"], capsys)
    assert one == two
    status, out, err = one
    lines = [json.loads(line) for line in out.splitlines()]
    assert status == 2 and err == ""  # JSON Lines: errors are lines too, no progress bar off a terminal
    assert [line["file"] for line in lines] == corpus
    errors = [k for k, line in enumerate(lines) if "error" in line]
    assert errors == [2, 4, len(corpus) - 1]
    assert "broken.csv: row 1" in lines[2]["error"] and "absent.csv" in lines[-1]["error"]
    assert lines[4]["error"].startswith(f"{corpus[4]}: cannot read the bag")
    assert (lines[6]["base"], lines[6]["interaction"]) == ("prismatic", "slip")  # the bag


def test_summaries_in_order_and_errors_on_stderr_with_workers(corpus, capsys):
    status, out, err = _output(["recognize", *corpus[:4], "--workers", "2"], capsys)
    assert status == 2
    positions = [out.index(f"{path}: ") for path in (corpus[0], corpus[1], corpus[3])]
    assert positions == sorted(positions)
    assert err.count("\n") == 1 and err.startswith(f"slipkit recognize: error: {corpus[2]}: row 1")


class SlowEcho:
    """A job whose earlier items take longer, so a pool finishes them out of order."""

    def __call__(self, item):
        time.sleep(0.02 * (6 - item))
        return item * item


def test_answers_come_in_input_order():
    assert list(ordered_map(SlowEcho(), range(6), workers=3)) == [0, 1, 4, 9, 16, 25]


def test_progress_bar_counts_every_file(capsys):
    assert list(ordered_map(SlowEcho(), range(6), workers=1, progress=True)) == [0, 1, 4, 9, 16, 25]
    err = capsys.readouterr().err
    assert "6/6" in err and "100%" in err


def test_progress_bar_only_on_a_terminal(monkeypatch):
    from slipkit.cli import recognize as cli_recognize

    monkeypatch.setattr("sys.stderr.isatty", lambda: True, raising=False)
    assert cli_recognize.progress_wanted(3) and not cli_recognize.progress_wanted(1)
    monkeypatch.setattr("sys.stderr.isatty", lambda: False, raising=False)
    assert not cli_recognize.progress_wanted(3)


def test_workers_must_be_positive(corpus):
    with pytest.raises(RecognizeError, match="--workers 0: must be 1 or more"):
        list(ordered_map(RecognitionJob(), corpus, workers=0))


def test_bag_without_pose_topic_is_its_own_error_line(corpus, capsys):
    status, out, _ = _output(["recognize", "--json", corpus[0], corpus[6]], capsys)
    lines = [json.loads(line) for line in out.splitlines()]
    assert status == 2 and "base" in lines[0]
    assert lines[1] == {"file": corpus[6], "error": f"{corpus[6]}: a ROS bag needs --pose-topic "
                                                    "(and the wrench topics it has)"}


def _module_loaded(module: str, argv) -> tuple[bool, str]:
    """Whether ``slipkit recognize ARGV`` run in a fresh process imports ``module``, and what it printed."""
    code = ("import sys\nfrom slipkit.cli import main\nmain(sys.argv[2:])\n"
            "print('loaded', sys.argv[1] in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, module, "recognize", "--json", *argv], capture_output=True,
                         text=True, check=True).stdout
    return out.splitlines()[-1] == "loaded True", out


def _rosbag_reader_loaded(argv) -> tuple[bool, str]:
    return _module_loaded("recognize.readers.rosbag", argv)


def test_a_batch_of_csv_files_does_not_import_the_bag_reader(corpus):
    csv_files = [path for path in corpus if path.endswith(".csv")]
    loaded, out = _rosbag_reader_loaded(csv_files[:2])
    assert not loaded and out.count('"base"') == 2
    loaded, out = _rosbag_reader_loaded([csv_files[0], corpus[6], *BAG_FLAGS])  # a bag among them: read as a bag
    assert loaded and out.count('"base"') == 2


def test_dask_cluster_answers_like_local(corpus, capsys):
    import multiprocessing

    import dask
    import distributed

    local = _output(["recognize", "--json", *corpus, *BAG_FLAGS], capsys)
    # A scheduler here and one worker in its own process, on the loopback only; bounded
    # waits, so a cluster that cannot start fails the test instead of hanging it.
    with dask.config.set({"distributed.comm.timeouts.connect": "20s"}), \
            distributed.LocalCluster(host="127.0.0.1", n_workers=1, threads_per_worker=2, processes=True,
                                     dashboard_address=None, worker_dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        remote = _output(["recognize", "--json", *corpus, *BAG_FLAGS, "--dask", cluster.scheduler_address],
                         capsys)
    assert remote == local
    assert multiprocessing.active_children() == []  # the worker's process is gone


def test_unreachable_dask_scheduler_is_one_line(corpus, capsys, monkeypatch):
    monkeypatch.setattr(dask_cluster, "DASK_CONNECT_TIMEOUT_S", 1)
    status, out, err = _output(["recognize", "--json", corpus[0], "--dask", "tcp://127.0.0.1:9"], capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("slipkit recognize: error: --dask tcp://127.0.0.1:9: "
                                                   "cannot reach the Dask scheduler")


def test_a_file_out_of_bounds_or_out_of_memory_is_its_own_line(corpus, tmp_path, capsys, monkeypatch):
    """Issue 19 (3): a CSV whose last t is 1e9 and a recognition out of memory are lines of
    their own; the other files are answered, with workers too."""
    lines = Path(corpus[0]).read_text().splitlines()
    last = lines[-1].split(",")
    far = tmp_path / "far.csv"
    far.write_text("\n".join(lines[:-1] + [",".join(["1e9", *last[1:]])]) + "\n")
    paths = [corpus[0], str(far), corpus[1]]
    status, out, _ = _output(["recognize", "--json", *paths, "--workers", "2"], capsys)
    answers = [json.loads(line) for line in out.splitlines()]
    assert status == 2 and [answer["file"] for answer in answers] == paths
    assert "base" in answers[0] and "base" in answers[2]
    assert "at most 60 s between rows" in answers[1]["error"]
    from recognize import recognizer

    def out_of_memory(*args, **kwargs):
        raise MemoryError("Unable to allocate 263. GiB")

    monkeypatch.setattr(recognizer, "recognize", out_of_memory)
    assert RecognitionJob()(corpus[0]) == {
        "file": corpus[0], "error": f"{corpus[0]}: out of memory in recognition (Unable to allocate 263. GiB)"}


def test_progress_bar_is_full_when_the_consumer_stops_at_the_last_answer(monkeypatch):
    # zip(inputs, answers) takes the last answer and never resumes the generator.
    terminal = io.StringIO()
    terminal.isatty = lambda: True
    monkeypatch.setattr("sys.stderr", terminal)
    items = list(range(5))
    pairs = list(zip(items, ordered_map(SlowEcho(), items, workers=1, progress=True)))
    assert pairs == [(k, k * k) for k in items]
    assert re.findall(r"(\d+)/(\d+) \[", terminal.getvalue())[-1] == ("5", "5")


def test_a_batch_that_only_prints_does_not_import_tempfile(corpus, tmp_path):
    csv_files = [path for path in corpus if path.endswith(".csv")][:2]
    loaded, out = _module_loaded("tempfile", csv_files)
    assert not loaded and out.count('"base"') == 2
    loaded, out = _module_loaded("tempfile", [*csv_files, "-o", str(tmp_path)])  # writing: the atomic write's part file
    assert loaded and len(list(tmp_path.glob("*.result.json"))) == 2
