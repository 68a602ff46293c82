""".npy occupancy arrays and .npz whole maps."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
from navlab.io import load_map, read_npy, read_npz, save_map, write_npz


def npy(tmp_path: Path, a: np.ndarray, name: str = "a.npy") -> Path:
    p = tmp_path / name
    np.save(p, a)
    return p


@pytest.mark.parametrize(
    "array",
    [
        np.array([[True, False]]),
        np.array([[7, 0]], np.int16),
        np.array([[-0.5, 0.0]]),
        np.array([[255, 0]], np.uint8),
    ],
)
def test_npy_nonzero_is_obstacle(tmp_path: Path, array: np.ndarray) -> None:
    g = load_map(npy(tmp_path, array))
    assert g.occupancy.tolist() == [[True, False]]
    assert g.name == "a"


def test_npy_nan_names_the_file(tmp_path: Path) -> None:
    p = npy(tmp_path, np.array([[0.0, 1.0], [np.nan, 0.0]]))
    with pytest.raises(MapFormatError) as info:
        read_npy(p)
    assert str(info.value) == f"{p}: NaN at cell 0,1 (row 1, column 0)"


@pytest.mark.parametrize("shape", [(3,), (2, 2, 2), (0, 3)])
def test_npy_must_be_2d(tmp_path: Path, shape: tuple[int, ...]) -> None:
    p = npy(tmp_path, np.zeros(shape))
    with pytest.raises(MapFormatError) as info:
        read_npy(p)
    assert str(info.value) == f"{p}: expected a non-empty 2D array, got shape {shape}"


def test_npy_refuses_pickles_and_strings(tmp_path: Path) -> None:
    p = tmp_path / "o.npy"
    np.save(p, np.array([[{"a": 1}]], dtype=object), allow_pickle=True)
    with pytest.raises(MapFormatError, match=r"not a valid \.npy file"):
        read_npy(p)
    with pytest.raises(MapFormatError, match="got dtype <U1"):
        read_npy(npy(tmp_path, np.array([["a"]]), "s.npy"))


def test_npy_garbage(tmp_path: Path) -> None:
    p = tmp_path / "g.npy"
    p.write_bytes(b"garbage")
    with pytest.raises(MapFormatError, match=r"not a valid \.npy file"):
        load_map(p)


def test_npz_full_round_trip(tmp_path: Path) -> None:
    g = GridMap(
        [[0, 1], [0, 0]],
        cost=[[1.0, 1.0], [3.5, 1.25]],
        resolution=0.05,
        origin=(1.0, -2.0, 0.5),
        unknown=[[False, True], [False, False]],
        name="lab",
    )
    save_map(g, tmp_path / "x.npz")
    back = load_map(tmp_path / "x.npz")
    assert back.name == "lab"  # the stored name wins over the stem
    assert np.array_equal(back.occupancy, g.occupancy)
    assert np.array_equal(back.cost, g.cost)
    assert np.array_equal(back.unknown, g.unknown)
    assert (back.resolution, back.origin) == (0.05, (1.0, -2.0, 0.5))


def test_npz_without_optional_parts(tmp_path: Path) -> None:
    np.savez(tmp_path / "bare.npz", occupancy=np.array([[0, 1]], np.uint8))
    g = read_npz(tmp_path / "bare.npz")
    assert g.occupancy.tolist() == [[False, True]]
    assert g.cost is None and g.unknown is None and g.resolution is None
    assert g.name == "bare"


@pytest.mark.parametrize(
    ("arrays_", "fragment"),
    [
        ({"grid": np.zeros((2, 2))}, "no 'occupancy' array (found ['grid'])"),
        ({"occupancy": np.zeros((2, 2)), "cost": np.ones((3, 3))}, "'cost' has shape (3, 3)"),
        ({"occupancy": np.zeros((1, 1)), "cost": np.zeros((1, 1))}, "cost must be finite and >= 1"),
        ({"occupancy": np.zeros((1, 1)), "unknown": np.zeros((1, 1))}, "'unknown' must be a bool"),
        ({"occupancy": np.zeros((1, 1)), "origin": np.zeros(4)}, "'origin' must be 3 numbers"),
        ({"occupancy": np.zeros((1, 1)), "resolution": np.array(-1.0)}, "resolution must be"),
        ({"occupancy": np.zeros((1, 1)), "name": np.array(3)}, "'name' must be a string"),
    ],
)
def test_npz_bad_contents(tmp_path: Path, arrays_: dict, fragment: str) -> None:
    p = tmp_path / "bad.npz"
    np.savez(p, **arrays_)
    with pytest.raises(MapFormatError) as info:
        read_npz(p)
    assert str(info.value).startswith(f"{p}: ")
    assert fragment in str(info.value)


def test_npz_is_not_npy(tmp_path: Path) -> None:
    p = npy(tmp_path, np.zeros((2, 2)), "single.npy")
    q = tmp_path / "single.npz"
    q.write_bytes(p.read_bytes())
    with pytest.raises(MapFormatError, match="found a single array"):
        read_npz(q)


names = st.text(
    st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=12
)


@settings(max_examples=40, deadline=None)
@given(
    arrays(np.bool_, st.tuples(st.integers(1, 10), st.integers(1, 10))),
    st.data(),
    st.one_of(st.none(), st.floats(1e-6, 1e6)),
    st.tuples(*[st.floats(-1e6, 1e6)] * 3),
    names,
)
def test_round_trip_random(
    occ: np.ndarray,
    data: st.DataObject,
    res: float | None,
    origin: tuple[float, float, float],
    name: str,
) -> None:
    cost = data.draw(st.none() | arrays(np.float64, occ.shape, elements=st.floats(1, 1e6)))
    unknown = data.draw(st.none() | arrays(np.bool_, occ.shape))
    g = GridMap(occ, cost, resolution=res, origin=origin, unknown=unknown, name=name)
    with tempfile.TemporaryDirectory() as d:
        write_npz(g, Path(d) / "r.npz")
        back = load_map(Path(d) / "r.npz")
        save_map(g, Path(d) / "o.npy")
        occ_back = load_map(Path(d) / "o.npy")
    assert np.array_equal(back.occupancy, occ)
    assert np.array_equal(occ_back.occupancy, occ)
    assert back.resolution == res
    assert back.origin == origin
    assert back.name == (name or "r")
    if cost is None:
        assert back.cost is None
    else:
        assert np.array_equal(back.cost, g.cost)
    if unknown is None:
        assert back.unknown is None
    else:
        assert np.array_equal(back.unknown, unknown)
