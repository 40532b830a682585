"""The viewer's server without a browser: a gizmo move solves and moves the drawn arm, the
panels follow, the branches are drawn as ghosts, a scene's closest pair, path playback, a
URDF's visual meshes, and ``eosma view`` from the command line."""

from __future__ import annotations

import signal
import subprocess
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("viser", reason="the viewer needs viser: pip install 'eosma[view]'")

from eosma.collision import Scene
from eosma.collision.place import body_frames
from eosma.kinematics import get_robot
from eosma.view import show
from eosma.view.arm import ARM, RED
from eosma.view.server import free_port, pose_of

DATA = Path(__file__).parents[1] / "data"


@pytest.fixture
def viewer(request):
    v = show(request.param if hasattr(request, "param") else "panda", port=0, shadows=False)
    yield v
    v.stop()


def _drawn(v) -> np.ndarray:
    """The body frames' world positions as the scene nodes hold them."""
    return np.array([h.position for h in v.arm.bodies])


def test_a_gizmo_move_solves_and_moves_the_arm_and_the_panels(viewer, rng):
    chain = viewer.state.chain
    q = chain.lower + (0.3 + 0.4 * rng.random(chain.dof)) * (chain.upper - chain.lower)
    viewer.set_joints(q)
    for _ in range(5):
        q = q + rng.uniform(-0.02, 0.02, chain.dof)
        T = chain.fk(q)
        viewer.gizmo.position = T[:3, 3]  # as the browser's drag sets it, then its callback
        viewer.gizmo.wxyz = _wxyz(T)
        viewer.worker.put(pose_of(viewer.gizmo.position, viewer.gizmo.wxyz))
        assert viewer.wait()
        st = viewer.state
        assert st.status.success, st.status.text()
        assert np.abs(chain.fk(st.q)[:3, 3] - T[:3, 3]).max() < 1e-6  # float32 gizmo
        np.testing.assert_allclose(_drawn(viewer), body_frames(chain, st.q)[:, :3, 3],
                                   atol=1e-6)
        np.testing.assert_allclose([s.value for s in viewer.panels.sliders], st.q, atol=1e-6)
        assert "reached" in viewer.panels.status.content
    assert viewer.solves == 5 and viewer.arm.color == ARM


def _wxyz(T):
    from eosma.view.arm import wxyz_of

    return wxyz_of(T[:3, :3])


def test_out_of_reach_tints_the_arm_red_and_warns(viewer):
    T = viewer.state.tool().copy()
    T[:3, 3] = [3.0, 0.0, 0.0]
    viewer.move_target(T)
    assert viewer.arm.color == RED and "NOT REACHED" in viewer.panels.status.content
    viewer.move_target(viewer.state.tool())  # back in reach: the arm's own colour again
    assert viewer.arm.color == ARM


def test_a_joint_slider_is_forward_kinematics(viewer):
    s = viewer.panels.sliders[3]
    s.value = float(s.value) + 0.2  # a slider set from Python calls its callback, as a drag
    q = viewer.state.q
    assert q[3] == pytest.approx(float(s.value))
    np.testing.assert_allclose(viewer.gizmo.position, viewer.state.chain.fk(q)[:3, 3],
                               atol=1e-6)


def test_branches_are_drawn_as_ghosts_and_one_is_picked(viewer, rng):
    chain = viewer.state.chain
    viewer.move_target(chain.fk(chain.random_q(rng)))
    n = viewer.show_branches()
    assert n >= 2 and len(viewer.ghosts) == n
    assert list(viewer.panels.branch.options) == [f"branch {k + 1}" for k in range(n)]
    ghost = viewer.ghosts[0]
    np.testing.assert_allclose([h.position for h in ghost.bodies],
                               body_frames(chain, viewer.state.branches[0])[:, :3, 3],
                               atol=1e-6)
    pick = viewer.state.branches[0].copy()
    viewer.panels.branch.value = "branch 1"
    viewer.panels._pick()
    np.testing.assert_array_equal(viewer.state.q, pick)
    assert len(viewer.ghosts) == n


def test_goal_toggles_solve_again(viewer):
    viewer.panels.free_roll.value = True
    assert viewer.state.goals.free_roll and viewer.state.status.success
    viewer.panels.free_roll.value = False
    assert not viewer.state.goals.free_roll


def test_a_scene_shows_the_clearance_and_the_closest_pair():
    scene = Scene.from_yaml(DATA / "curobo" / "collision_table.yml")
    v = show("panda", scene=scene, port=0, shadows=False)
    try:
        c = v.state.clearance
        assert c is not None and c.pair is not None
        assert f"{c.distance:.4f} m" in v.panels.clearance.content
        assert v.closest is not None and v.closest.line is not None
        assert v.closest.label.text.startswith(f"{c.distance:.3f} m")
        p, r = v.closest.line.points[0]
        # the drawn line is as long as the clearance (its ends sampled on the shape's axis)
        assert abs(np.linalg.norm(np.subtract(p, r)) - abs(c.distance)) < 0.01
    finally:
        v.stop()


def test_a_path_plays_back_with_its_slider(rng):
    chain = get_robot("iiwa14")
    q = chain.random_q(rng) * 0.5 + np.linspace(0, 0.3, 20)[:, None]
    q[12:, 0] += 0.8  # a reconfiguration at pose 12
    v = show(chain, path=q, port=0, shadows=False)
    try:
        assert v.state.path.reconfigurations == (12,)
        v.panels.time.value = 7
        np.testing.assert_allclose(v.state.q, q[7])
        np.testing.assert_allclose(_drawn(v), body_frames(chain, q[7])[:, :3, 3], atol=1e-6)
        v.panels.set_playing(True)
        start = v.state.path_index
        for _ in range(200):
            if v.state.path_index != start:
                break
            v.panels._stop.wait(0.02)
        v.panels.set_playing(False)
        assert v.state.path_index != start
        assert "reconfigurations at poses: 12" in v.panels.path_info.content
    finally:
        v.stop()


def test_a_urdf_draws_its_visual_meshes(tmp_path):
    """A URDF with primitive visuals (no mesh files): drawn by ViserUrdf, moved with q."""
    links = "".join(
        f'<link name="l{i}"><visual><geometry><cylinder radius="0.03" length="0.3"/>'
        f"</geometry></visual></link>" for i in range(4))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.3"/><axis xyz="{"0 1 0" if i % 2 else "0 0 1"}"/>'
        f'<limit lower="-2" upper="2" effort="1" velocity="1"/></joint>' for i in range(3))
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(f'<robot name="arm">{links}{joints}</robot>')
    v = show(urdf, port=0, shadows=False)
    try:
        assert v.arm.urdf is not None and v.arm.links == []
        q = np.array([0.3, -0.5, 0.7])
        v.set_joints(q)
        np.testing.assert_allclose(v.arm.urdf._urdf.cfg, q)
    finally:
        v.stop()


def test_a_port_in_use_is_a_clear_error():
    v = show("paper7dof", port=0, shadows=False)
    try:
        with pytest.raises(OSError, match=f"port {v.port} .* in use"):
            free_port("127.0.0.1", v.port)
    finally:
        v.stop()


def test_eosma_view_serves_the_page_and_stops_on_ctrl_c():
    proc = subprocess.Popen([sys.executable, "-m", "eosma", "view", "--robot", "panda",
                             "--port", "0", "--no-shadows"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()  # the first line of stdout (viser's banner: stderr)
        assert line.startswith("eosma view: panda at http://127.0.0.1:"), line
        url = line.split(" at ")[1].split()[0]
        with urllib.request.urlopen(url, timeout=10) as page:
            assert page.status == 200 and b"<html" in page.read().lower()
        proc.send_signal(signal.SIGINT)
        assert proc.wait(30) == 0
    finally:
        proc.kill()
        proc.communicate()


@pytest.mark.parametrize("argv, message", [
    (["view", "nosuch"], "unknown robot 'nosuch'"),
    (["view", "panda", "--robot", "iiwa14"], "give the robot once"),
    (["view", "--scene", "missing.yml"], "--scene missing.yml"),
    (["view", "panda", "--path", "missing.csv"], "--path missing.csv"),
])
def test_eosma_view_bad_input(capsys, argv, message):
    from eosma.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
