"""Generated URDF fragments and study specs: each is refused with a clear error (URDFError,
SpecError, ValueError, TypeError) or gives a chain whose FK is finite and a spec that loads."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from eosma.bench.errors import SpecError
from eosma.bench.spec import ExperimentSpec
from eosma.kinematics.urdf import URDFError, load_urdf

pytest.importorskip("yourdfpy")

NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10),
                   st.sampled_from(["nan", "1e308", "-1e308", "x", ""]))
LINKS = ["a", "b", "c", "d", ""]


@st.composite
def urdf_fragment(draw):
    joints = []
    for k in range(draw(st.integers(0, 5))):
        kind = draw(st.sampled_from(["revolute", "prismatic", "continuous", "fixed", "ball", ""]))
        lo, hi = draw(NUMBER), draw(NUMBER)
        axis = " ".join(str(draw(NUMBER)) for _ in range(3))
        xyz = " ".join(str(draw(NUMBER)) for _ in range(3))
        joints.append(
            f'<joint name="j{k}" type="{kind}"><parent link="{draw(st.sampled_from(LINKS))}"/>'
            f'<child link="{draw(st.sampled_from(LINKS))}"/><origin xyz="{xyz}"/>'
            f'<axis xyz="{axis}"/><limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/>'
            "</joint>")
    links = "".join(f'<link name="{n}"/>' for n in draw(st.lists(st.sampled_from(LINKS[:4]),
                                                                   unique=True)))
    return f'<robot name="r">{links}{"".join(joints)}</robot>'


@given(xml=urdf_fragment(), tip=st.sampled_from([None, "a", "b", "c", "d"]))
def test_generated_urdf_is_a_chain_or_a_clear_error(xml, tip):
    try:
        chain = load_urdf(xml, tip_link=tip)
    except (URDFError, ValueError, TypeError) as exc:
        assert str(exc) and "Traceback" not in str(exc)
        return
    assert np.all(np.isfinite(chain.lower)) and np.all(chain.lower <= chain.upper)
    q = chain.random_q(np.random.default_rng(0), 5)
    assert np.all(np.isfinite(chain.fk(q)))


SPEC_VALUES = st.one_of(NUMBER, st.text(max_size=8), st.booleans(), st.none(),
                        st.lists(st.sampled_from(["EOSMA", "DE", "EOSMA-LM", "nope", 3]),
                                 max_size=3),
                        st.dictionaries(st.sampled_from(["count", "seed", "pose", "file", "x"]),
                                        NUMBER, max_size=2))
SPEC_KEYS = ["name", "robot", "mode", "targets", "algorithms", "runs", "pop_size", "max_iter",
             "metric", "seed", "max_failures", "archive_size", "ref", "bogus"]


@given(data=st.dictionaries(st.sampled_from(SPEC_KEYS), SPEC_VALUES, max_size=6))
def test_generated_spec_loads_or_says_why(data):
    try:
        spec = ExperimentSpec.from_dict(data)
    except (SpecError, ValueError, TypeError) as exc:
        assert str(exc)
        return
    assert spec.mode in ("position", "pose", "biobjective") and spec.algorithms
