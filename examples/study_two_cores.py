"""A small comparison study on two cores: EOSMA against DE and EOSMA-LM on random Panda poses,
stored in SQLite as each task finishes (rerun to resume), then its report.

    python examples/study_two_cores.py [--targets 10] [--runs 2] [--iterations 1000] [--out DIR]
"""

import argparse
from pathlib import Path

from eosma.cli import main

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--targets", type=int, default=10)
parser.add_argument("--runs", type=int, default=2)
parser.add_argument("--iterations", type=int, default=1000)
parser.add_argument("--out", default="study-two-cores")
args = parser.parse_args()

out = Path(args.out)
out.mkdir(exist_ok=True)
spec = out.with_suffix(".toml")
spec.write_text(f'''name = "two-cores"
mode = "pose"
robot = "panda"
metric = "geodesic"
seed = 7
runs = {args.runs}
pop_size = 50
max_iter = {args.iterations}
algorithms = ["EOSMA", "DE", "EOSMA-LM"]

[targets]
count = {args.targets}
''')
if __name__ == "__main__":  # the workers are processes of their own
    assert main(["bench", "run", str(spec), "--out", str(out), "--workers", "2",
                 "--quiet"]) == 0
    assert main(["bench", "report", str(out)]) == 0
    print((out / "report.md").read_text().split("\n\n")[1])
