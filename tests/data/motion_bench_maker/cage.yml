# MotionBenchMaker's cage (configs/scenes/cage/scene_cage.yaml) in cuRobo's world format, in
# the Panda's base frame: every object moved by the base_offset of
# configs/problems/cage_panda.yaml, (0, 0, -0.18), identity rotation; no scene variation.
# Source: KavrakiLab/motion_bench_maker f50542777f4d1ae013b0de430bafbf51fdbdc40e, BSD-3-Clause
# (README.md here).
cuboid:
  Cube1:
    dims: [0.07, 0.07, 0.07]
    pose: [0.8, 0, 0.34, 1, 0, 0, 0]
  base:
    dims: [0.7, 0.7, 0.04]
    pose: [0.8, 0, 0.26, 1, 0, 0, 0]
  side_left:
    dims: [0.7, 0.04, 0.7]
    pose: [0.8, -0.35, 0.62, 1, 0, 0, 0]
  side_right:
    dims: [0.7, 0.04, 0.7]
    pose: [0.8, 0.35, 0.62, 1, 0, 0, 0]
  side_frontB:
    dims: [0.04, 0.7, 0.04]
    pose: [0.45, 0, 0.72, 1, 0, 0, 0]
  side_frontA:
    dims: [0.04, 0.7, 0.04]
    pose: [0.45, 0, 0.42, 1, 0, 0, 0]
  side_cap:
    dims: [0.65, 0.65, 0.04]
    pose: [0.85, 0, 0.97, 1, 0, 0, 0]
  side_back:
    dims: [0.04, 0.7, 0.7]
    pose: [1.15, 0, 0.62, 1, 0, 0, 0]
