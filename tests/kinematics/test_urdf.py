
import numpy as np
import pytest

from eosma.kinematics import get_robot
from eosma.kinematics.urdf import URDFError, load_urdf
from tests.support.paths import DATA

yourdfpy = pytest.importorskip("yourdfpy")
PANDA = DATA / "panda_arm.urdf"
IIWA = DATA / "lbr_iiwa.urdf"


@pytest.mark.parametrize(("path", "base", "tip"), [(PANDA, "panda_link0", "panda_link8"),
                                                   (IIWA, None, None)])
def test_urdf_chain_matches_yourdfpy_forward_kinematics(path, base, tip, rng):
    chain = load_urdf(path, base_link=base, tip_link=tip)
    model = yourdfpy.URDF.load(str(path), load_meshes=False)
    tip = tip or "lbr_iiwa_link_7"
    base = base or "lbr_iiwa_link_0"
    for q in chain.random_q(rng, 20):
        model.update_cfg(dict(zip(chain.joint_names, q, strict=True)))
        np.testing.assert_allclose(chain.fk(q), model.get_transform(tip, base), atol=1e-14)


def test_builtin_panda_dh_matches_its_urdf(rng):
    urdf = load_urdf(PANDA, base_link="panda_link0", tip_link="panda_link8")
    dh = get_robot("panda")
    Q = dh.random_q(rng, 50)
    np.testing.assert_allclose(dh.fk(Q), urdf.fk(Q), atol=1e-10)
    np.testing.assert_allclose(dh.fk(np.zeros(7))[:3, 3], [0.088, 0.0, 0.926], atol=1e-12)


def test_builtin_iiwa_dh_matches_its_urdf_plus_flange(rng):
    urdf = load_urdf(IIWA)
    flange = np.eye(4)
    flange[2, 3] = 0.045
    dh = get_robot("iiwa14")
    Q = dh.random_q(rng, 50)
    np.testing.assert_allclose(dh.fk(Q), urdf.fk(Q) @ flange, atol=1e-10)
    np.testing.assert_allclose(urdf.lower, dh.lower, atol=1e-9)


def test_limits_names_and_continuous_and_prismatic_joints():
    xml = """<robot name="toy">
      <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
        <axis xyz="0 1 0"/></joint>
      <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
        <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5"/></joint>
      <joint name="tool" type="fixed"><parent link="c"/><child link="d"/>
        <origin xyz="0 0 0.2"/></joint>
    </robot>"""
    chain = load_urdf(xml)
    assert chain.joint_names == ("spin", "slide") and chain.dof == 2
    np.testing.assert_allclose(chain.lower, [-np.pi, 0.0])
    T = chain.fk([np.pi / 2, 0.3])  # rotate about y by 90°, then slide along the rotated x
    c, s = 0.0, 1.0
    R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    np.testing.assert_allclose(T[:3, :3], R, atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], R @ np.array([0.4, 0.0, 0.2]), atol=1e-12)


@pytest.mark.parametrize(("source", "kwargs", "message"), [
    ("<robot name='x'><link name='a'>", {}, "malformed"),
    ("<notarobot/>", {}, "root element"),
    (str(DATA / "missing.urdf"), {}, "not found"),
    (PANDA, {"base_link": "panda_link0"}, "branches at link"),
    (PANDA, {"tip_link": "no_such_link"}, "not in the URDF"),
    (PANDA, {"base_link": "panda_link8", "tip_link": "panda_link0"}, "does not descend"),
])
def test_bad_urdf_gives_clear_errors(source, kwargs, message):
    with pytest.raises(URDFError, match=message):
        load_urdf(source, **kwargs)


def test_external_entities_are_not_resolved(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    xml = f"""<?xml version="1.0"?>
    <!DOCTYPE robot [<!ENTITY leak SYSTEM "file://{secret}">]>
    <robot name="r&leak;"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1"/></joint></robot>"""
    path = tmp_path / "evil.urdf"
    path.write_text(xml)
    try:
        chain = load_urdf(path)
    except URDFError:
        return  # refusing the file is fine too
    assert "TOPSECRET" not in chain.name + chain.description


@pytest.mark.parametrize("links", [{"base_link": "a"}, {"tip_link": "b"},
                                   {"base_link": "a", "tip_link": "b"}, {}])
def test_a_cycle_of_joints_is_refused_not_followed(links):
    joint = ('<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/>'
             '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
             '</joint>')
    xml = ('<robot name="cyc"><link name="a"/><link name="b"/>' + joint.format("j1", "a", "b")
           + joint.format("j2", "b", "a") + "</robot>")
    with pytest.raises(URDFError, match=r"cycle|root"):
        load_urdf(xml, **links)
