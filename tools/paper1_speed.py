#!/usr/bin/env python3
"""Paper 1's speed target, measured in one run: our 10-fold CV of the five classifiers
(criterion, `paper1_protocol` bench) against `p1_classifiers_cv.py` on the same CSV.

    python3 tools/paper1_speed.py --peer-python /tmp/peers/bin/python

Steps (each can be skipped when its output already exists):
1. `tactile reproduce paper1 --out OUT` writes OUT/paper1/palpations.csv (--reproduce);
2. `cargo bench -p tactile-eval --bench paper1_protocol -- cv10` (skip with --no-bench to
   reuse the last criterion estimates in $CARGO_TARGET_DIR/criterion);
3. the peer script on the CSV, one BLAS thread;
then one Markdown table: per classifier our criterion mean, scikit-learn's wall time, and
the ratio, plus the five together. Run it on a machine at rest: both sides are timed by
wall clock. Standard library only on our side; the peer needs its own venv
(../shared/peers/README.md).
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

# criterion bench id -> key in the peer's JSON
PAIRS = [
    ("decision_tree", "decision_tree"),
    ("gaussian_nb", "gaussian_nb"),
    ("knn", "knn"),
    ("svm_rbf", "svm_rbf"),
    ("mlp", "mlp"),
]


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, **kw)


def main():
    root = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--peer-python", default="/tmp/peers/bin/python")
    ap.add_argument("--peer-script", default=str(root.parent / "shared/peers/p1_classifiers_cv.py"))
    ap.add_argument("--out", default=str(root / "out"), help="reproduction output folder")
    ap.add_argument("--reproduce", action="store_true", help="re-run `tactile reproduce paper1` first")
    ap.add_argument("--no-bench", action="store_true", help="reuse the last criterion estimates")
    args = ap.parse_args()

    csv = Path(args.out) / "paper1" / "palpations.csv"
    if args.reproduce or not csv.exists():
        run(["cargo", "run", "--release", "-q", "-p", "tactile-eval", "--bin", "tactile", "--",
             "reproduce", "paper1", "--out", args.out, "--force"], cwd=root)
    if not args.no_bench:
        run(["cargo", "bench", "-q", "-p", "tactile-eval", "--bench", "paper1_protocol", "--", "cv10"],
            cwd=root, stdout=subprocess.DEVNULL)
    target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    ours = {}
    for name, _ in PAIRS:
        est = target / "criterion" / "paper1" / "cv10" / name / "new" / "estimates.json"
        if not est.exists():
            sys.exit(f"no criterion estimate at {est}: run without --no-bench")
        e = json.loads(est.read_text())
        # the estimate criterion prints: the slope when it sampled linearly, else the mean
        ours[name] = (e.get("slope") or e["mean"])["point_estimate"] / 1e9

    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    peer_json = Path(args.out) / "paper1" / "peer_p1_classifiers_cv.json"
    run([args.peer_python, args.peer_script, "--csv", str(csv), "--label-col", "label",
         "--out", str(peer_json)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    peer = json.loads(peer_json.read_text())["classifiers"]

    print("| 10-fold CV, paper 1 CSV | tactile (criterion estimate) | scikit-learn | ratio | accuracy (sklearn) |")
    print("|---|---|---|---|---|")
    tot_ours = tot_peer = 0.0
    for name, key in PAIRS:
        o, p = ours[name], peer[key]["cv_wall_s"]
        tot_ours += o
        tot_peer += p
        print(f"| {name} | {o * 1e3:.2f} ms | {p * 1e3:.1f} ms | {p / o:.1f}x | {peer[key]['accuracy']:.4f} |")
    print(f"| **the five together** | **{tot_ours:.3f} s** | **{tot_peer:.3f} s** | **{tot_peer / tot_ours:.2f}x** | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
