# MotionBenchMaker's bookshelf_small (configs/scenes/bookshelf/scene_small.yaml) in cuRobo's
# world format, in the Panda's base frame: every object moved by the base_offset of
# configs/problems/bookshelf_small_panda.yaml, (0.2, 0, -0.7), identity rotation; no scene
# variation. Boxes: dims as given; cylinders (the cans): MoveIt's [height, radius].
# Source: KavrakiLab/motion_bench_maker f50542777f4d1ae013b0de430bafbf51fdbdc40e, BSD-3-Clause
# (README.md here).
cuboid:
  shelf_bottom:
    dims: [1.2, 1, 0.04]
    pose: [1.2, 0, 0.3, 1, 0, 0, 0]
  side_left:
    dims: [1.2, 0.04, 0.34]
    pose: [1.2, -0.5, 0.45, 1, 0, 0, 0]
  side_right:
    dims: [1.2, 0.04, 0.34]
    pose: [1.2, 0.5, 0.45, 1, 0, 0, 0]
  shelf_top:
    dims: [1.2, 1, 0.04]
    pose: [1.2, 0, 0.6, 1, 0, 0, 0]
cylinder:
  Can1:
    radius: 0.03
    height: 0.14
    pose: [1.1, 0, 0.38, 1, 0, 0, 0]
  Can2:
    radius: 0.03
    height: 0.14
    pose: [0.9, 0, 0.38, 1, 0, 0, 0]
  Can3:
    radius: 0.03
    height: 0.14
    pose: [0.7, 0, 0.38, 1, 0, 0, 0]
