"""load_map / save_map: dispatch by suffix, file errors, atomic writes."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import navlab.io
from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.io import READ_SUFFIXES, WRITE_SUFFIXES, load_map, save_map

DATA = Path(__file__).resolve().parents[1] / "data"

GRID = GridMap.from_occupancy(
    [[0, 1, 0], [1, 0, 0]], resolution=0.5, origin=(1.0, 2.0, 0.0), name="g"
)


@pytest.mark.parametrize("suffix", WRITE_SUFFIXES)
def test_every_written_suffix_reads_back(tmp_path: Path, suffix: str) -> None:
    p = tmp_path / f"map{suffix}"
    save_map(GRID, p)
    back = load_map(p)
    assert np.array_equal(back.occupancy, GRID.occupancy)
    if suffix in (".yaml", ".yml", ".npz"):
        assert (back.resolution, back.origin) == (0.5, (1.0, 2.0, 0.0))
    expected_name = "g" if suffix == ".npz" else "map"
    assert back.name == expected_name


def test_suffix_is_case_insensitive(tmp_path: Path) -> None:
    save_map(GRID, tmp_path / "UP.MAP")
    assert load_map(tmp_path / "UP.MAP").shape == (2, 3)


@pytest.mark.parametrize("suffix", READ_SUFFIXES)
def test_missing_file_for_every_suffix(tmp_path: Path, suffix: str) -> None:
    p = tmp_path / f"absent{suffix}"
    with pytest.raises(MapFormatError) as info:
        load_map(p)
    assert str(info.value) == f"{p}: no such file"


def test_directory_is_not_a_map(tmp_path: Path) -> None:
    (tmp_path / "d.map").mkdir()
    with pytest.raises(MapFormatError, match="is a directory"):
        load_map(tmp_path / "d.map")


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="needs a non-root POSIX user")
def test_unreadable_file(tmp_path: Path) -> None:
    p = tmp_path / "locked.map"
    p.write_text("type octile\n")
    p.chmod(0)
    with pytest.raises(MapFormatError, match="cannot read"):
        load_map(p)


def test_unknown_suffix_lists_the_known_ones() -> None:
    with pytest.raises(MapFormatError) as info:
        load_map("maps/plan.docx")
    msg = str(info.value)
    assert msg.startswith("maps/plan.docx: unknown map suffix '.docx'")
    assert all(s in msg for s in READ_SUFFIXES)


def test_no_suffix_and_scen_hint() -> None:
    with pytest.raises(MapFormatError, match="no file suffix"):
        load_map("maps/plan")
    with pytest.raises(MapFormatError, match="use read_scenarios"):
        load_map("arena.map.scen")


def test_save_unknown_suffix(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match=r"unknown map suffix '\.jpg': cannot write"):
        save_map(GRID, tmp_path / "x.jpg")
    assert list(tmp_path.iterdir()) == []


def test_save_needs_a_grid(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="expects a GridMap"):
        save_map([[0, 1]], tmp_path / "x.map")  # type: ignore[arg-type]


@pytest.mark.parametrize("value", ["unknown", "", None, 1])
def test_unknown_option_is_checked(value: object) -> None:
    with pytest.raises(InvalidOption, match="unknown must be 'blocked' or 'free'"):
        load_map(DATA / "tiny.map", unknown=value)  # type: ignore[arg-type]


def test_unknown_option_reaches_ros() -> None:
    blocked = load_map(DATA / "ros_trinary.yaml")
    free = load_map(DATA / "ros_trinary.yaml", unknown="free")
    assert int(blocked.occupancy.sum()) - int(free.occupancy.sum()) == 2


@pytest.mark.parametrize("value", [0, -1.0, float("nan"), float("inf"), "0.1", True])
def test_bad_resolution_option(value: object) -> None:
    with pytest.raises(InvalidOption, match="resolution must be a positive number"):
        load_map(DATA / "tiny.map", resolution=value)  # type: ignore[arg-type]


def test_resolution_sets_and_overrides() -> None:
    assert load_map(DATA / "tiny.map", resolution=2).resolution == 2.0
    assert load_map(DATA / "ros_trinary.yaml", resolution=0.5).resolution == 0.5
    assert load_map(DATA / "ros_trinary.yaml").resolution == 0.1


def test_names_are_stems() -> None:
    assert load_map(DATA / "tiny.map").name == "tiny"
    assert load_map(DATA / "room.txt").name == "room"


# ------------------------------------------------------------ atomic writes
def test_missing_directory_leaves_nothing(tmp_path: Path) -> None:
    target = tmp_path / "gone" / "x.map"
    with pytest.raises(MapFormatError) as info:
        save_map(GRID, target)
    assert str(info.value) == f"{target}: cannot write: the directory does not exist"
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_the_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "keep.map"
    target.write_text("old contents\n")

    def full_disk(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(MapFormatError, match="cannot write: No space left on device"):
        save_map(GRID, target)
    assert target.read_text() == "old contents\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.map"]


def test_failed_replace_removes_the_temp_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def refuse(src: object, dst: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(MapFormatError, match="Permission denied"):
        save_map(GRID, tmp_path / "x.npz")
    assert list(tmp_path.iterdir()) == []


def test_ros_pair_is_all_or_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real_fsync = os.fsync
    calls = []

    def second_fails(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(5, "Input/output error")
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", second_fails)
    with pytest.raises(MapFormatError):
        save_map(GRID, tmp_path / "pair.yaml")
    assert list(tmp_path.iterdir()) == []


def test_interrupted_encoding_touches_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(grid: GridMap) -> str:
        raise KeyboardInterrupt

    monkeypatch.setattr(navlab.io.movingai, "format_movingai", broken)
    with pytest.raises(KeyboardInterrupt):
        save_map(GRID, tmp_path / "x.map")
    assert list(tmp_path.iterdir()) == []


def test_written_files_follow_the_umask(tmp_path: Path) -> None:
    mask = os.umask(0o022)
    try:
        save_map(GRID, tmp_path / "m.map")
    finally:
        os.umask(mask)
    assert (tmp_path / "m.map").stat().st_mode & 0o777 == 0o644
