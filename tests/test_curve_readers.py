"""One reader for curves and numbers: a fold spec's interface, a CURVE.toml of buckle/path and a curve file of fem
read an arc the same way, refuse the same bad value with the same words naming its field, and take κg as
``geodesic_curvature`` (``curvature``, its old name, still read; not both)."""
import math

import numpy as np
import pytest

from symfold.errors import SpecError
from symfold.fem import curve as fem_curve
from symfold.geometry.spec import load_spec
from symfold.mechanics import reference_curve

SPEC = """
[crease]
type = "curvature_torsion"
length = 1.2
curvature = 1.5
torsion = 0.0
[left.interface]
type = "arc"
{key} = {value}
[left.outer]
type = "offset"
distance = 0.05
[right.interface]
type = "arc"
{key} = -1.0
[right.outer]
type = "offset"
distance = 0.05
[mesh]
stations = 20
points_per_generator = 3
"""


def _read(kind, key, value, tmp_path):
    """The arc of a fold spec's left interface, a CURVE.toml or a fem curve file with ``key = value``."""
    if kind == "spec":
        path = tmp_path / "spec.toml"
        path.write_text(SPEC.format(key=key, value=value))
        interface = load_spec(path).left_interface
        return float(interface.curvature(np.array([0.3]))[0]), float(interface.length)
    path = tmp_path / "curve.toml"
    path.write_text(f'[curve]\ntype = "arc"\n{key} = {value}\nlength = 1.2\n')
    if kind == "buckle":
        curve = reference_curve.load_curve(path)
        return float(curve.geodesic_curvature(np.array([0.3]))[0]), curve.length
    arc = fem_curve.load_curve(path)
    return arc.geodesic_curvature, arc.length


READERS = ("spec", "buckle", "fem")
WHERE = {"spec": "left.interface", "buckle": "curve", "fem": "curve"}


@pytest.mark.parametrize("kind", READERS)
def test_geodesic_curvature_and_its_old_name_read_the_same_arc(kind, tmp_path):
    new = _read(kind, "geodesic_curvature", 1.0, tmp_path)
    old = _read(kind, "curvature", 1.0, tmp_path)
    assert new == old and new[0] == pytest.approx(1.0, rel=1e-12) and new[1] == pytest.approx(1.2, rel=1e-12)


@pytest.mark.parametrize("kind", READERS)
def test_both_names_at_once_are_refused_naming_the_old_one(kind, tmp_path):
    with pytest.raises(SpecError) as error:
        _read(kind, "geodesic_curvature", "1.0\ncurvature = 1.0", tmp_path)
    assert error.value.field == f"{WHERE[kind]}.curvature" and "not both" in str(error.value)


@pytest.mark.parametrize("value, words", [('"1.0"', "must be a number, got str '1.0'"),
                                          ("true", "must be a number, got True"),
                                          ("nan", "must be a finite number, got nan")])
@pytest.mark.parametrize("key", ["geodesic_curvature", "curvature"])
def test_a_bad_number_gets_the_same_words_from_every_reader(key, value, words, tmp_path):
    """The same message, naming the field as the file spells it, from all three readers."""
    messages = set()
    for kind in READERS:
        with pytest.raises(SpecError) as error:
            _read(kind, key, value, tmp_path)
        assert error.value.field == f"{WHERE[kind]}.{key}", (kind, error.value.field)
        messages.add(str(error.value).split(": ", 1)[1])
    assert messages == {words}


def test_the_curvature_type_takes_geodesic_curvature(tmp_path):
    """CURVE.toml's κg(s) table: ``type = "geodesic_curvature"`` (``"curvature"`` still read), the same curve."""
    curves = []
    for kind, key in (("geodesic_curvature", "geodesic_curvature"), ("curvature", "curvature"),
                      ("curvature", "geodesic_curvature")):
        path = tmp_path / "curve.toml"
        path.write_text(f'[curve]\ntype = "{kind}"\n{key} = "0.02 + 0.001*s"\nlength = 50.0\n')
        curves.append(reference_curve.load_curve(path))
    for curve in curves:
        assert curve.turning_angle == pytest.approx(0.02 * 50 + 0.0005 * 50**2, rel=1e-9)
        assert curve.chord == curves[0].chord
    path.write_text('[curve]\ntype = "geodesic_curvature"\nlength = 50.0\n')
    with pytest.raises(SpecError, match="missing required field") as error:
        reference_curve.load_curve(path)
    assert error.value.field == "curve.geodesic_curvature"


@pytest.mark.parametrize("text, words", [(None, "file not found"), ("a = [", "is not valid TOML"),
                                         (b"\xff\xfe", "is not UTF-8 text")])
def test_one_file_reader_for_specs_and_curve_files(text, words, tmp_path):
    """A missing or unreadable file: the same words from the fold spec's, buckle's, fem's and design's readers,
    each naming its own field (spec, curve, --curve, goal)."""
    from symfold.inverse.goal import load_goal

    path = tmp_path / "file.toml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    elif text is not None:
        path.write_text(text)
    for read, field in ((load_spec, "spec"), (reference_curve.load_curve, "curve"), (fem_curve.load_curve, "--curve"),
                        (load_goal, "goal")):
        with pytest.raises(SpecError, match=words) as error:
            read(path)
        assert error.value.field == field


def test_fem_keeps_its_arc_only_rule_and_radius_range(tmp_path):
    """The fem reader's own checks on top of the shared ones, naming the key as spelled."""
    path = tmp_path / "curve.toml"
    path.write_text('[curve]\ntype = "arc"\ngeodesic_curvature = 1e9\nlength = 1e-9\n')
    with pytest.raises(SpecError, match="1/R must lie between") as error:
        fem_curve.load_curve(path)
    assert error.value.field == "curve.geodesic_curvature"
    path.write_text('[curve]\ntype = "arc"\ngeodesic_curvature = -0.5\nlength = 3.0\n')
    arc = fem_curve.load_curve(path)
    assert arc.radius == 2.0 and arc.arc_angle_deg == pytest.approx(math.degrees(1.5))
    assert arc.to_dict()["geodesic_curvature"] == -0.5
