"""ROS map_server YAML + image maps."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.io import (
    RosMapMeta,
    load_map,
    parse_ros_yaml,
    read_ros_yaml,
    ros_classify,
    save_map,
    write_ros_yaml,
)

DATA = Path(__file__).resolve().parents[1] / "data"

YAML = "image: {image}\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n{extra}"


def pgm(values: list[list[int]]) -> bytes:
    """A binary PGM written by hand, independent of the writer under test."""
    h, w = len(values), len(values[0])
    return f"P5\n{w} {h}\n255\n".encode() + bytes(v for row in values for v in row)


def make_map(
    folder: Path, values: list[list[int]], extra: str = "", name: str = "m"
) -> Path:
    (folder / f"{name}.pgm").write_bytes(pgm(values))
    y = folder / f"{name}.yaml"
    y.write_text(YAML.format(image=f"{name}.pgm", extra=extra))
    return y


# ------------------------------------------------------------ trinary semantics
def test_trinary_0_205_254(tmp_path: Path) -> None:
    y = make_map(tmp_path, [[0, 205, 254]])
    g = read_ros_yaml(y)
    assert g.unknown is not None
    assert g.unknown.tolist() == [[False, True, False]]
    assert g.occupancy.tolist() == [[True, True, False]]  # unknown -> blocked
    g = read_ros_yaml(y, unknown="free")
    assert g.occupancy.tolist() == [[True, False, False]]
    assert g.unknown.tolist() == [[False, True, False]]


def test_negate_flips_the_probability(tmp_path: Path) -> None:
    # negate: p = v / 255: 0 -> 0 free, 100 -> 0.39 unknown, 205 -> 0.80 and 254 -> occupied
    y = make_map(tmp_path, [[0, 100, 205, 254]], "negate: 1\n")
    g = read_ros_yaml(y, unknown="free")
    assert g.occupancy.tolist() == [[False, False, True, True]]
    assert g.unknown.tolist() == [[False, True, False, False]]


def test_thresholds_are_honoured(tmp_path: Path) -> None:
    # p = (255 - v) / 255: v=102 -> 0.6, v=153 -> 0.4, v=204 -> 0.2
    y = make_map(tmp_path, [[102, 153, 204]], "occupied_thresh: 0.5\nfree_thresh: 0.3\n")
    g = read_ros_yaml(y, unknown="free")
    assert g.occupancy.tolist() == [[True, False, False]]
    assert g.unknown.tolist() == [[False, True, False]]


def test_p2_fixture_and_world_frame() -> None:
    g = load_map(DATA / "ros_trinary.yaml")
    assert g.name == "ros_trinary"
    assert g.shape == (3, 4)
    assert g.unknown.tolist() == [
        [False, True, False, False],
        [False, False, True, False],
        [False, False, False, False],
    ]
    assert g.occupancy[0, 0] and g.occupancy[1, 3] and not g.occupancy[2].any()
    assert g.resolution == 0.1
    assert g.origin == (-3.5, 2.0, 0.0)
    # ROS origin = lower-left corner: the bottom-left cell's centre is origin + res / 2
    assert g.cell_to_world((0, g.height - 1)) == pytest.approx([-3.45, 2.05])
    # image row 0 is the top (largest world y)
    assert g.cell_to_world((3, 0)) == pytest.approx([-3.5 + 0.35, 2.0 + 0.25])
    assert g.world_to_cell((-3.49, 2.01)).tolist() == [0, 2]


def test_rgb_uses_the_channel_mean(tmp_path: Path) -> None:
    # red (255, 0, 0): mean 85, p = 0.667 > 0.65 -> occupied; light gray -> free
    Image.fromarray(np.array([[[255, 0, 0], [250, 250, 250]]], dtype=np.uint8)).save(
        tmp_path / "c.png"
    )
    (tmp_path / "c.yaml").write_text(YAML.format(image="c.png", extra=""))
    g = read_ros_yaml(tmp_path / "c.yaml", unknown="free")
    assert g.occupancy.tolist() == [[True, False]]


@pytest.mark.parametrize("mode", ["trinary", "scale"])
def test_transparent_pixels_are_unknown(tmp_path: Path, mode: str) -> None:
    rgba = np.array([[[0, 0, 0, 255], [0, 0, 0, 0], [255, 255, 255, 0], [255] * 4]], np.uint8)
    Image.fromarray(rgba).save(tmp_path / "a.png")
    (tmp_path / "a.yaml").write_text(YAML.format(image="a.png", extra=f"mode: {mode}\n"))
    g = read_ros_yaml(tmp_path / "a.yaml", unknown="free")
    assert g.unknown.tolist() == [[False, True, True, False]]
    assert g.occupancy.tolist() == [[True, False, False, False]]


def test_scale_mode_keeps_the_middle_unknown(tmp_path: Path) -> None:
    y = make_map(tmp_path, [[0, 128, 254]], "mode: scale\n")
    g = read_ros_yaml(y, unknown="free")
    assert g.unknown.tolist() == [[False, True, False]]
    assert g.occupancy.tolist() == [[True, False, False]]


def test_raw_mode_values_are_occupancy(tmp_path: Path) -> None:
    values = [[0, 19, 20, 64, 65, 100, 101, 255]]
    y = make_map(tmp_path, values, "mode: raw\nnegate: 1\n")  # negate ignored in raw
    g = read_ros_yaml(y, unknown="free")
    assert g.occupancy.tolist() == [[False, False, False, False, True, True, False, False]]
    assert g.unknown.tolist() == [[False, False, True, True, False, False, True, True]]


def test_ros_classify_is_pure() -> None:
    v = np.array([[0.0, 205.0]])
    meta = RosMapMeta("x.pgm", 1.0, (0.0, 0.0, 0.0))
    occ, unk = ros_classify(v, None, meta)
    assert occ.tolist() == [[True, False]] and unk.tolist() == [[False, True]]
    assert v.tolist() == [[0.0, 205.0]]


def test_defaults_when_optional_keys_are_missing() -> None:
    m = parse_ros_yaml("image: a.pgm\nresolution: 1e-3\norigin: [1, 2, 0.5]\n")
    assert (m.negate, m.occupied_thresh, m.free_thresh, m.mode) == (False, 0.65, 0.196, "trinary")
    assert m.resolution == 0.001  # YAML 1.1 reads '1e-3' as a string; accepted as a number
    assert m.origin == (1.0, 2.0, 0.5)


def test_absolute_image_path(tmp_path: Path) -> None:
    (tmp_path / "pics").mkdir()
    (tmp_path / "pics" / "p.pgm").write_bytes(pgm([[0, 254]]))
    y = tmp_path / "abs.yaml"
    y.write_text(YAML.format(image=str(tmp_path / "pics" / "p.pgm"), extra=""))
    assert read_ros_yaml(y).occupancy.tolist() == [[True, False]]


# ------------------------------------------------------------ error messages
def yaml_error(tmp_path: Path, text: str) -> MapFormatError:
    y = tmp_path / "bad.yaml"
    y.write_text(text)
    (tmp_path / "m.pgm").write_bytes(pgm([[0]]))
    with pytest.raises(MapFormatError) as info:
        read_ros_yaml(y)
    assert info.value.path == str(y)
    return info.value


@pytest.mark.parametrize("key", ["image", "resolution", "origin"])
def test_missing_required_key(tmp_path: Path, key: str) -> None:
    lines = {
        "image": "image: m.pgm",
        "resolution": "resolution: 0.05",
        "origin": "origin: [0, 0, 0]",
    }
    text = "\n".join(v for k, v in lines.items() if k != key) + "\n"
    e = yaml_error(tmp_path, text)
    assert str(e) == f"{tmp_path / 'bad.yaml'}: missing required key {key!r}"


@pytest.mark.parametrize(
    ("extra", "line", "fragment"),
    [
        ("occupied_thresh: 1.5\n", 4, "occupied_thresh: expected a number between 0 and 1"),
        ("free_thresh: -0.1\n", 4, "free_thresh: expected a number between 0 and 1"),
        (
            "occupied_thresh: 0.3\nfree_thresh: 0.5\n",
            5,
            "free_thresh (0.5) must be less than occupied_thresh (0.3)",
        ),
        ("free_thresh: 0.65\n", 4, "free_thresh (0.65) must be less than occupied_thresh"),
        ("occupied_thresh: high\n", 4, "occupied_thresh: expected a number between 0 and 1"),
        ("negate: 2\n", 4, "negate: expected 0 or 1, got 2"),
        ("mode: fancy\n", 4, "mode: expected one of trinary, scale, raw, got 'fancy'"),
    ],
)
def test_bad_values_name_key_and_line(
    tmp_path: Path, extra: str, line: int, fragment: str
) -> None:
    e = yaml_error(tmp_path, YAML.format(image="m.pgm", extra=extra))
    assert e.line == line
    assert str(e).startswith(f"{tmp_path / 'bad.yaml'}:{line}: ")
    assert fragment in str(e)


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n", 2, "resolution: expected a positive"),
        ("image: m.pgm\nresolution: true\norigin: [0, 0, 0]\n", 2, "resolution: expected"),
        ("image: m.pgm\nresolution: 1\norigin: [0, 0]\n", 3, "origin: expected [x, y, yaw]"),
        ("image: m.pgm\nresolution: 1\norigin: {x: 1}\n", 3, "origin: expected [x, y, yaw]"),
        ("image: [m.pgm]\nresolution: 1\norigin: [0, 0, 0]\n", 1, "image: expected a file name"),
    ],
)
def test_bad_types(tmp_path: Path, text: str, line: int, fragment: str) -> None:
    e = yaml_error(tmp_path, text)
    assert e.line == line and fragment in str(e)


def test_yaml_syntax_error_gives_the_yaml_line(tmp_path: Path) -> None:
    e = yaml_error(tmp_path, "image: m.pgm\nresolution: 0.05\n  bad: indent\n")
    assert str(e) == f"{tmp_path / 'bad.yaml'}:3: invalid YAML: mapping values are not allowed here"


def test_not_a_mapping(tmp_path: Path) -> None:
    e = yaml_error(tmp_path, "- image\n- resolution\n")
    assert "expected a mapping" in str(e)


def test_missing_image_names_the_yaml(tmp_path: Path) -> None:
    y = tmp_path / "office.yaml"
    y.write_text("resolution: 0.05\nimage: gone.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFormatError) as info:
        read_ros_yaml(y)
    assert str(info.value).startswith(f"{y}:2: image file 'gone.pgm' not found")


def test_unreadable_image_names_the_yaml(tmp_path: Path) -> None:
    (tmp_path / "junk.pgm").write_bytes(b"not an image at all")
    y = tmp_path / "j.yaml"
    y.write_text(YAML.format(image="junk.pgm", extra=""))
    with pytest.raises(MapFormatError) as info:
        read_ros_yaml(y)
    assert str(info.value).startswith(f"{y}:1: image 'junk.pgm': not a readable image")


def test_bad_unknown_option(tmp_path: Path) -> None:
    with pytest.raises(InvalidOption, match="unknown must be 'blocked' or 'free'"):
        read_ros_yaml(DATA / "ros_trinary.yaml", unknown="maybe")


# ---------------------------------------------------------------- writing
def test_writer_files(tmp_path: Path) -> None:
    occ = np.array([[1, 0, 1], [0, 0, 0]], bool)
    unk = np.array([[0, 0, 1], [0, 0, 0]], bool)
    g = GridMap(occ, resolution=0.25, origin=(1.5, -2.0, 0.1), unknown=unk)
    write_ros_yaml(g, tmp_path / "lab.yaml")
    raw = (tmp_path / "lab.pgm").read_bytes()
    assert raw == b"P5\n3 2\n255\n" + bytes([0, 254, 205, 254, 254, 254])
    meta = parse_ros_yaml((tmp_path / "lab.yaml").read_text())
    assert meta == RosMapMeta("lab.pgm", 0.25, (1.5, -2.0, 0.1), False, 0.65, 0.196, "trinary")


def test_writer_defaults_resolution_to_one(tmp_path: Path) -> None:
    save_map(GridMap.from_occupancy([[0, 1]]), tmp_path / "n.yml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["n.pgm", "n.yml"]
    assert load_map(tmp_path / "n.yml").resolution == 1.0


@settings(max_examples=30, deadline=None)
@given(
    arrays(np.bool_, st.tuples(st.integers(1, 10), st.integers(1, 10))),
    st.data(),
    st.floats(1e-4, 1e3, allow_nan=False),
    st.tuples(*[st.floats(-1e4, 1e4, allow_nan=False)] * 3),
)
def test_round_trip_random(
    occ: np.ndarray, data: st.DataObject, res: float, origin: tuple[float, float, float]
) -> None:
    unk = data.draw(arrays(np.bool_, occ.shape))
    g = GridMap(occ | unk, resolution=res, origin=origin, unknown=unk)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "r.yaml"
        save_map(g, p)
        back = load_map(p)
        free_back = load_map(p, unknown="free")
    assert np.array_equal(back.occupancy, g.occupancy)
    assert np.array_equal(back.unknown, unk)
    assert np.array_equal(free_back.occupancy, occ & ~unk)
    assert back.resolution == res
    assert back.origin == origin
