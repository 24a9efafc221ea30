"""The archive is read strictly and readers are bounded; no output is written over an input.

Reference for every case: the archive format of rtgel.archive (one gzip stream holding one tar whose
members are exactly the manifest's files, a manifest of fixed shape), so anything else is refused and
named, with `verify` exiting 1 and no traceback; and the rule that an output never replaces an input.
"""

from __future__ import annotations

import gzip
import io
import json
import os
import tarfile
import time

import pytest

from rtgel import archive
from rtgel.archive import ArchiveError, load_result_set, verify_archive, write_archive
from rtgel.cli import main
from rtgel.measurements import MeasurementError, read_heights, require_regular_file
from test_archive import CONFIG, build


def _tar_bytes(path) -> bytes:
    return gzip.decompress(path.read_bytes())


def _with_manifest(src, dst, text):
    """Copy archive `src` to `dst` with the manifest's bytes replaced by text(manifest dict) (a forger's copy)."""
    with tarfile.open(src, "r:gz") as tin, tarfile.open(dst, "w:gz") as tout:
        for m in tin:
            data = tin.extractfile(m).read()
            if m.name == archive.MANIFEST:
                data = text(json.loads(data))
            info = tarfile.TarInfo(m.name)
            info.size = len(data)
            tout.addfile(info, io.BytesIO(data))
    return dst


def _problems(path) -> str:
    check = verify_archive(path)
    assert not check.ok
    return "\n".join(check.problems)


# ------------------------------------------------------------------ beyond the tar's end and the gzip stream


def test_member_hidden_after_the_end_of_archive_blocks_is_refused(tmp_path):
    """tar stops at its end-of-archive blocks, so a member appended after them is invisible to it. Before:
    verify OK."""
    good = build(tmp_path)
    extra = io.BytesIO()
    with tarfile.open(fileobj=extra, mode="w") as t:
        info = tarfile.TarInfo("results/hidden.csv")
        info.size = 6
        t.addfile(info, io.BytesIO(b"hidden"))
    bad = tmp_path / "hidden.tar.gz"
    bad.write_bytes(gzip.compress(_tar_bytes(good) + extra.getvalue(), mtime=0))
    assert "data after the tar's end-of-archive blocks" in _problems(bad)


@pytest.mark.parametrize("tail", [b"trailing garbage", gzip.compress(b"a second gzip stream"), b"\0" * 10])
def test_bytes_after_the_gzip_stream_are_refused(tmp_path, tail):
    """gzip readers join a second stream or skip trailing bytes silently. Before: verify OK."""
    good = build(tmp_path)
    bad = tmp_path / "tail.tar.gz"
    bad.write_bytes(good.read_bytes() + tail)
    assert "bytes after the end of the gzip stream" in _problems(bad)


def test_the_archive_as_written_still_verifies(tmp_path):
    """Against over-refusal: the record padding of the tar (zero blocks) is part of a good archive."""
    assert verify_archive(build(tmp_path)).ok


# ------------------------------------------------------------------ the manifest's shape


@pytest.mark.parametrize("change, words", [
    (lambda j: {**j, "software": 5}, "'software' is a number, expected an object"),
    (lambda j: {**j, "config": [1, 2]}, "'config' is an array, expected a string"),
    (lambda j: {**j, "git": "abc"}, "'git' is a string, expected an object"),
    (lambda j: {**j, "files": {k: {**v, "sha256": "xyz"} for k, v in j["files"].items()}}, "64 hex digits"),
    (lambda j: {**j, "files": {k: {**v, "size": True} for k, v in j["files"].items()}}, "an integer >= 0"),
    (lambda j: {**j, "software": {**j["software"], "numpy": 2}}, "software versions missing (or not strings)"),
])
def test_wrong_shaped_manifest_is_refused_and_named(tmp_path, change, words, capsys):
    """Before: `"software": 5` and `"config": [...]` gave a Python traceback (TypeError)."""
    bad = _with_manifest(build(tmp_path), tmp_path / "bad.tar.gz", lambda j: json.dumps(change(j)).encode())
    assert main(["verify", str(bad)]) == 1
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err


def test_deeply_nested_manifest_is_refused_without_recursion(tmp_path):
    """Before: 100 000 nested brackets ended in a RecursionError traceback."""
    bad = _with_manifest(build(tmp_path), tmp_path / "deep.tar.gz", lambda j: b"[" * 100_000 + b"]" * 100_000)
    assert "nested 100000 levels deep" in _problems(bad)


def test_manifest_with_a_repeated_key_is_ambiguous(tmp_path):
    """JSON keeps the last of two equal keys silently: which name (or files entry) counts is not said."""
    bad = _with_manifest(build(tmp_path), tmp_path / "dup.tar.gz", lambda j: json.dumps(j)[:-1].encode() + b', "name": "x"}')
    assert "the key 'name' appears twice" in _problems(bad)


def test_oversized_manifest_is_refused_before_it_is_read(tmp_path, monkeypatch):
    """A manifest over MAX_MANIFEST_BYTES is refused by its size in the tar header (lowered here to keep the test small)."""
    good = build(tmp_path)
    monkeypatch.setattr(archive, "MAX_MANIFEST_BYTES", 100)
    assert "more than the 100 a manifest can have" in _problems(good)


def test_manifest_reading_is_linear_in_its_size(tmp_path):
    """Before: the manifest's blocks were concatenated one by one (quadratic: 31 s for 256 MiB). Reference: linear
    time, so 8x the manifest takes at most ~8x as long; measured as CPU time ratio with a wide margin (x 20),
    since timing is noisy on a shared machine. Sizes 1 and 8 MiB of padding."""
    good = build(tmp_path)
    times = []
    for mib in (1, 8):
        path = _with_manifest(good, tmp_path / f"pad{mib}.tar.gz", lambda j: json.dumps({**j, "pad": " " * (mib << 20)}).encode())
        t = time.process_time()
        verify_archive(path)
        times.append(time.process_time() - t)
    assert times[1] < 20 * max(times[0], 0.01)


# ------------------------------------------------------------------ FIFOs, devices, bounded members


def test_fifo_given_as_archive_is_refused_not_waited_on(tmp_path, capsys):
    """Before: `verify FIFO` waited forever for a writer. Now refused from its file type, before any open."""
    fifo = tmp_path / "pipe.tar.gz"
    os.mkfifo(fifo)
    assert main(["verify", str(fifo)]) == 1
    assert "is a FIFO (named pipe)" in capsys.readouterr().err
    assert main(["compare", str(fifo), str(build(tmp_path))]) == 2
    assert "is a FIFO (named pipe)" in capsys.readouterr().err


def test_fifo_given_as_the_tolerance_config_is_refused(tmp_path, capsys):
    """`compare --config FIFO` opened the FIFO and waited for a writer; now exit 2, named."""
    fifo = tmp_path / "config.yaml"
    os.mkfifo(fifo)
    a = build(tmp_path)
    assert main(["compare", str(a), str(a), "--config", str(fifo)]) == 2
    assert "is a FIFO (named pipe), not a regular file: the config file must be one" in capsys.readouterr().err


@pytest.mark.parametrize("what", ["fifo", "device", "directory"])
def test_require_regular_file_refuses_what_cannot_be_read_to_its_end(tmp_path, what):
    """The one shared check (rtgel.measurements): a FIFO waits for a writer, /dev/zero never ends."""
    path = {"fifo": tmp_path / "p", "device": "/dev/zero", "directory": tmp_path}[what]
    if what == "fifo":
        os.mkfifo(path)
    with pytest.raises(MeasurementError, match={"fifo": "FIFO", "device": "a character device", "directory": "a directory"}[what]):
        require_regular_file(path)
    with pytest.raises(MeasurementError):
        read_heights(path)  # a measurement file through the same check


def test_dataset_member_over_the_memory_bound_is_refused(tmp_path, monkeypatch):
    """compare loads each dataset whole: a member over MAX_DATASET_BYTES (lowered here) is refused by its header size."""
    good = build(tmp_path)
    monkeypatch.setattr(archive, "MAX_DATASET_BYTES", 100)
    with pytest.raises(ArchiveError, match="more than the 100 a dataset is loaded with"):
        load_result_set(good)


def test_archive_name_too_long_for_the_file_system_is_named(tmp_path):
    """Before: a 300-character archive.name ended in an OSError traceback (File name too long)."""
    with pytest.raises(ArchiveError, match="choose a shorter archive.name"):
        write_archive(tmp_path / ("x" * 300 + ".tar.gz"), [], name="x", config=CONFIG, root=tmp_path)


# ------------------------------------------------------------------ no output over an input


def test_compare_report_over_an_input_archive_is_refused(tmp_path, capsys):
    """Before: `compare A B -o A` exited 0 and replaced archive A with the report. Now exit 2 and A unchanged."""
    a = build(tmp_path)
    before = a.read_bytes()
    assert main(["compare", str(a), str(a), "-o", str(a)]) == 2
    assert "would replace it" in capsys.readouterr().err
    assert a.read_bytes() == before and verify_archive(a).ok


def test_compare_report_through_a_link_or_inside_a_compared_folder_is_refused(tmp_path, capsys):
    """The same file by another name (a hard link, a symbolic link) and a report inside a compared results folder."""
    a = build(tmp_path)
    os.link(a, tmp_path / "hard.tar.gz")
    os.symlink(a, tmp_path / "soft.tar.gz")
    for out in ("hard.tar.gz", "soft.tar.gz"):
        assert main(["compare", str(a), str(a), "-o", str(tmp_path / out)]) == 2
    assert main(["compare", str(a), str(tmp_path), "-o", str(tmp_path / "results" / "report.md")]) == 2
    err = capsys.readouterr().err
    assert "lies inside the compared folder" in err and not (tmp_path / "results" / "report.md").exists()


def test_compare_report_elsewhere_is_written(tmp_path):
    """Against over-refusal: a report beside the inputs is written."""
    a = build(tmp_path)
    assert main(["compare", str(a), str(a), "-o", str(tmp_path / "report.md")]) == 0
    assert (tmp_path / "report.md").read_text().strip()


def _inputs(tmp_path):
    """Every kind of file `compare A B --config tol.yaml` reads, run in a folder holding config.yaml: the
    archive A, a dataset of the results folder B that links to a file outside it (symbolic and hard
    link), and the two configs; {name: (path, argv of a compare that reads it)}."""
    a = build(tmp_path / "a")
    b = tmp_path / "b"
    build(b)
    outside = tmp_path / "outside"
    outside.mkdir()
    for kind, link in (("symbolic", os.symlink), ("hard", os.link)):
        target = outside / f"{kind}.csv"
        target.write_text("case,value\nfirst,1.5\n")
        link(target, b / "results/fits" / f"{kind}.csv")
    (tmp_path / "config.yaml").write_text("archive: {compare: {rtol: 1.0e-6}}\n")
    (tmp_path / "tol.yaml").write_text("archive: {compare: {rtol: 1.0e-6}}\n")
    plain = ["compare", str(a), str(b)]
    return {
        "archive A": (a, plain),
        "dataset linked into B (symbolic link)": (outside / "symbolic.csv", plain),
        "dataset linked into B (hard link)": (outside / "hard.csv", plain),
        "--config FILE": (tmp_path / "tol.yaml", [*plain, "--config", "tol.yaml"]),
        "./config.yaml, read without --config": (tmp_path / "config.yaml", plain),
    }


@pytest.mark.parametrize("what", ["archive A", "dataset linked into B (symbolic link)", "dataset linked into B (hard link)",
                                  "--config FILE", "./config.yaml, read without --config"])
def test_compare_report_over_any_file_it_reads_is_refused(tmp_path, monkeypatch, capsys, what):
    """Principle: every file compare reads is an input of the -o check, the ones it finds (./config.yaml,
    the datasets of a results folder, wherever their links lead) as the ones it is given; the report over
    one is refused before anything is written, in one line naming -o, the file unchanged. Before:
    `compare A B -o config.yaml` in a folder holding config.yaml replaced the config with the report."""
    monkeypatch.chdir(tmp_path)
    path, argv = _inputs(tmp_path)[what]
    before = path.read_bytes()
    assert main([*argv, "-o", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: cannot compare: -o {path}: ") and err.count("\n") == 1, err
    assert path.read_bytes() == before


def test_compare_report_over_config_yaml_is_written_when_another_config_is_read(tmp_path, monkeypatch):
    """Against over-refusal: with --config FILE, ./config.yaml is not read, so it is no input (and -o may replace it)."""
    monkeypatch.chdir(tmp_path)
    path, argv = _inputs(tmp_path)["--config FILE"]
    assert main([*argv, "-o", "config.yaml"]) == 1  # compared: B has the two linked tables A lacks
    assert (tmp_path / "config.yaml").read_text().startswith("# Comparison of result sets")
