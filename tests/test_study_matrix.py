"""Matrix expansion (product, zip, exclusions, overrides), case ids and content hashes."""

import pytest
from hypothesis import given, settings, strategies as st

from awdcli.study.hashing import content_hash
from awdcli.study.matrix import CasePoint, MatrixError, apply_point, case_ids, expand, value_label

FIELDS = ("vehicle", "soil", "layout", "fluid", "manoeuvre", "solver")


def test_full_product_in_declaration_order():
    pts = expand({"soil": ["clay", "loam"], "layout": ["O-O-O", "O-L-O", "FWD"]})
    assert [p.as_dict() for p in pts][:3] == [
        {"soil": "clay", "layout": "O-O-O"}, {"soil": "clay", "layout": "O-L-O"},
        {"soil": "clay", "layout": "FWD"}]
    assert len(pts) == 6
    assert case_ids(pts)[:2] == ["clay_O-O-O", "clay_O-L-O"]


def test_zip_groups_vary_together():
    pts = expand({"fluid": ["A", "B", "C"], "soil": ["clay", "sand"], "layout": ["O-VC-O", "O-SS-O", "O-SC-O"]},
                 zip_groups=[["fluid", "layout"]])
    assert len(pts) == 6
    combos = {(p.as_dict()["fluid"], p.as_dict()["layout"]) for p in pts}
    assert combos == {("A", "O-VC-O"), ("B", "O-SS-O"), ("C", "O-SC-O")}
    # zip group placed where its first key is declared: fluid varies slowest
    assert [p.as_dict()["fluid"] for p in pts] == ["A", "A", "B", "B", "C", "C"]


def test_exclusions_with_lists():
    pts = expand({"soil": ["clay", "loam", "sand"], "layout": ["FWD", "RWD", "O-L-O"]},
                 exclude=[{"soil": "sand", "layout": ["FWD", "RWD"]}, {"soil": "loam", "layout": "O-L-O"}])
    got = {tuple(p.as_dict().values()) for p in pts}
    assert len(got) == 6
    assert ("sand", "FWD") not in got and ("sand", "RWD") not in got and ("loam", "O-L-O") not in got


@pytest.mark.parametrize("matrix,zips,exclude,field", [
    ({"soil": []}, [], [], "matrix.soil"),
    ({"soil": ["clay"], "layout": ["O-O-O", "FWD"]}, [["soil", "layout"]], [], "zip[0]"),
    ({"soil": ["clay"]}, [["soil", "fluid"]], [], "zip[0]"),
    ({"soil": ["clay"]}, [], [{"layout": "FWD"}], "exclude[0]"),
    ({"soil": ["clay"], "fluid": ["A"]}, [["soil"]], [], "zip[0]"),
])
def test_bad_matrix_names_the_field(matrix, zips, exclude, field):
    with pytest.raises(MatrixError) as e:
        expand(matrix, zips, exclude)
    assert e.value.field == field


def test_apply_point_replaces_fields_and_walks_dotted_paths():
    base = {"vehicle": "defender110", "soil": "clay", "manoeuvre": {"type": "drawbar_pull", "speed_kmh": 15}}
    p = CasePoint((("soil", "sand"), ("manoeuvre.speed_kmh", 10.0),
                   ("vehicle.tyre.inflation_pressure_front_bar", 1.0)))
    case = apply_point(base, p, FIELDS)
    assert case["soil"] == "sand"
    assert case["manoeuvre"] == {"type": "drawbar_pull", "speed_kmh": 10.0}
    # the vehicle is a reference: the dotted value becomes an override of the resolved case
    assert case["overrides"] == {"vehicle.tyre.inflation_pressure_front_bar": 1.0}
    assert base["soil"] == "clay" and "overrides" not in base  # base untouched
    with pytest.raises(MatrixError):
        apply_point(base, CasePoint((("tyre.x", 1),)), FIELDS)


def test_ids_readable_and_unique():
    pts = expand({"layout": ["O-O-O@30:70", "O-O-O@30/70"], "vehicle.tyre.inflation_pressure_front_bar": [1.9]})
    ids = case_ids(pts)
    assert ids[0].startswith("O-O-O@30-70_inflation-pressure-front-bar1.9")
    assert len(set(ids)) == 2 and "~" in ids[0]  # sanitising made them equal: digest suffix
    assert case_ids(expand({})) == ["base"]
    assert value_label({"type": "ramp_steer", "speed_kmh": 75}) == "ramp_steer-speed_kmh75"


def test_ids_stable_across_calls():
    m = {"soil": ["clay", "loam"], "fluid": ["A", "B"]}
    assert case_ids(expand(m)) == case_ids(expand(dict(m)))


def test_hash_stable_order_independent_and_sensitive():
    a = {"vehicle": {"mass": 2950.0, "tyre": {"p": 1.9}}, "soil": "clay", "name": "x"}
    b = {"soil": "clay", "name": "y", "vehicle": {"tyre": {"p": 1.9}, "mass": 2950.0}}
    assert content_hash(a, "m:f") == content_hash(b, "m:f")  # key order and name ignored
    c = {"soil": "clay", "vehicle": {"tyre": {"p": 1.91}, "mass": 2950.0}}
    assert content_hash(a, "m:f") != content_hash(c, "m:f")
    assert content_hash(a, "m:f") != content_hash(a, "m:g")
    assert len(content_hash(a, "m:f")) == 64


@settings(max_examples=40, deadline=None)
@given(st.dictionaries(st.sampled_from(["soil", "layout", "fluid", "speed"]),
                       st.lists(st.integers(0, 5), min_size=1, max_size=3, unique=True),
                       min_size=1, max_size=4))
def test_product_size_and_unique_ids(matrix):
    pts = expand(matrix)
    n = 1
    for v in matrix.values():
        n *= len(v)
    assert len(pts) == n
    assert len(set(case_ids(pts))) == n


def test_code_fingerprint_follows_the_sources(tmp_path, monkeypatch):
    """The case hash includes a fingerprint of the package's code, so results of other code
    are not reused from a study's output folder."""
    from awdcli.study import hashing

    pkg = tmp_path / "pkg"
    (pkg / "sub" / "__pycache__").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    (pkg / "sub" / "__pycache__" / "b.cpython-311.py").write_text("cache\n")
    first = hashing.code_fingerprint(pkg)
    hashing.code_fingerprint.cache_clear()
    (pkg / "sub" / "__pycache__" / "b.cpython-311.py").write_text("other cache\n")
    (pkg / "notes.txt").write_text("not code\n")
    assert hashing.code_fingerprint(pkg) == first
    hashing.code_fingerprint.cache_clear()
    (pkg / "sub" / "b.py").write_text("y = 3\n")
    assert hashing.code_fingerprint(pkg) != first
    hashing.code_fingerprint.cache_clear()
    assert len(hashing.code_fingerprint()) == 64
    a = {"soil": "clay", "vehicle": {"mass": 2950.0}}
    before = content_hash(a, "m:f")
    monkeypatch.setattr(hashing, "code_fingerprint", lambda root=hashing.PACKAGE_DIR: "edited")
    assert content_hash(a, "m:f") != before
