"""Plain images as maps (Pillow)."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
from navlab.io import load_map, occupancy_from_luminance, read_image, save_map, write_image


def save(tmp_path: Path, pixels: np.ndarray, name: str = "m.png", **kw: object) -> Path:
    p = tmp_path / name
    Image.fromarray(pixels).save(p, **kw)
    return p


def test_gray_threshold_at_128(tmp_path: Path) -> None:
    p = save(tmp_path, np.array([[0, 127, 128, 255]], np.uint8))
    g = read_image(p)
    assert g.occupancy.tolist() == [[True, True, False, False]]
    assert g.resolution is None and g.name == "m"


def test_top_row_is_row_zero(tmp_path: Path) -> None:
    px = np.full((3, 2), 255, np.uint8)
    px[0, 1] = 0
    g = read_image(save(tmp_path, px))
    assert not g.is_free((1, 0)) and int(g.occupancy.sum()) == 1


def test_rgb_uses_luminance(tmp_path: Path) -> None:
    # L = 0.299 R + 0.587 G + 0.114 B: pure red 76 (dark), pure green 150 (light)
    px = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 0], [255, 255, 255]]], np.uint8)
    assert read_image(save(tmp_path, px)).occupancy.tolist() == [[True, False, True, False]]


def test_transparent_is_free(tmp_path: Path) -> None:
    px = np.array([[[0, 0, 0, 255], [0, 0, 0, 0], [0, 0, 0, 100], [0, 0, 0, 160]]], np.uint8)
    g = read_image(save(tmp_path, px))
    assert g.occupancy.tolist() == [[True, False, False, True]]


def test_gray_alpha(tmp_path: Path) -> None:
    px = np.array([[[0, 255], [0, 0]]], np.uint8)
    p = tmp_path / "la.png"
    im = Image.merge("LA", [Image.fromarray(px[..., 0]), Image.fromarray(px[..., 1])])
    im.save(p)
    assert read_image(p).occupancy.tolist() == [[True, False]]


def test_palette_with_transparency(tmp_path: Path) -> None:
    im = Image.new("P", (3, 1))
    im.putpalette([0, 0, 0, 255, 255, 255, 0, 0, 0])  # index 2 is black but transparent
    im.putdata([0, 1, 2])
    p = tmp_path / "p.png"
    im.save(p, transparency=2)
    assert read_image(p).occupancy.tolist() == [[True, False, False]]


def test_sixteen_bit_gray(tmp_path: Path) -> None:
    px = np.array([[0, 30000, 40000, 65535]], np.uint16)
    p = tmp_path / "w.png"
    Image.fromarray(px).save(p)
    assert read_image(p).occupancy.tolist() == [[True, True, False, False]]


def test_luminance_threshold_is_pure() -> None:
    lum = np.array([[10.0, 200.0]])
    assert occupancy_from_luminance(lum).tolist() == [[True, False]]
    assert occupancy_from_luminance(lum, threshold=250).tolist() == [[True, True]]


def test_resolution_option(tmp_path: Path) -> None:
    p = save(tmp_path, np.zeros((2, 2), np.uint8))
    assert load_map(p, resolution=0.05).resolution == 0.05


def test_not_an_image(tmp_path: Path) -> None:
    p = tmp_path / "fake.png"
    p.write_text("hello")
    with pytest.raises(MapFormatError) as info:
        load_map(p)
    assert str(info.value).startswith(f"{p}: not a readable image")


def test_writer_is_black_and_white_l(tmp_path: Path) -> None:
    write_image(GridMap.from_occupancy([[1, 0]]), tmp_path / "o.png")
    with Image.open(tmp_path / "o.png") as im:
        assert im.mode == "L" and im.format == "PNG"
        assert np.asarray(im).tolist() == [[0, 255]]


def test_writer_refuses_lossy_suffix(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match=r"cannot write images as '\.jpg'"):
        write_image(GridMap.from_occupancy([[1, 0]]), tmp_path / "o.jpg")
    assert list(tmp_path.iterdir()) == []


@settings(max_examples=30, deadline=None)
@given(
    arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12))),
    st.sampled_from([".png", ".pgm", ".bmp"]),
)
def test_round_trip_random(occ: np.ndarray, suffix: str) -> None:
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"r{suffix}"
        save_map(GridMap.from_occupancy(occ), p)
        back = load_map(p)
    assert np.array_equal(back.occupancy, occ)
