#!/usr/bin/env python3
"""Paper 3's LSTM at fixed work through the path a user runs: `tactile eval` on an exported
`.npy` against the Keras peer (`../shared/peers/p3_lstm.py --index`) on the same sequences.

The peer's synthetic generator (300 sequences, 107 channels, 5 classes) at ONE length
(`--length`, default 600: a `.npy` holds equal lengths; the criterion bench covers 200-1000)
is written once as `seqs.npy` (N, T, C) + `labels.csv` for tactile and as one CSV per
sequence + `index.csv` for Keras. Then, back to back:
  tactile eval --npy-kind sequences ... --config lstm(epochs E) --folds 5 --jobs 1
      -> 5 fits on 240 sequences each; seconds per epoch = wall / (5 E)  (reading the file,
         predicting the held-out fold and writing the report included: an upper bound)
  p3_lstm.py --index index.csv --epochs E --threads 1 (and TF's default threads)
      -> one fit on 240 sequences (80/20 split); its steady epoch (median of epochs 2..E)
Same E on both sides (fixed work, no early stopping), hidden 64, batch 32.

  /tmp/peers/bin/python tools/p3_lstm_cli_speed.py --tactile target/release/tactile [--epochs 5]
"""
import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PEERS = os.path.join(HERE, "..", "..", "shared", "peers")
sys.path.insert(0, PEERS)
from p3_lstm import make_synthetic  # noqa: E402


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tactile", default="target/release/tactile")
    ap.add_argument("--epochs", type=int, default=5)
    ap.add_argument("--length", type=int, default=600)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="p3cli_")
    seqs, labels, _, _ = make_synthetic(n=300, lmin=a.length, lmax=a.length)
    x = np.stack(seqs).astype(np.float32)
    np.save(os.path.join(tmp, "seqs.npy"), x)
    with open(os.path.join(tmp, "labels.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["class_name"])
        w.writerows([[f"c{k}"] for k in labels])
    with open(os.path.join(tmp, "index.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["file", "label"])
        for i, (s, k) in enumerate(zip(seqs, labels)):
            p = os.path.join(tmp, f"s{i}.csv")
            np.savetxt(p, s, delimiter=",", header=",".join(f"c{j}" for j in range(s.shape[1])), comments="")
            w.writerow([p, k])
    cfg = os.path.join(tmp, "lstm.json")
    with open(cfg, "w") as f:
        json.dump({"classifiers": [{"name": "lstm", "params": {"epochs": a.epochs}}]}, f)
    out = {"cpu": cpu_model(), "epochs": a.epochs, "length": a.length, "sequences": 300}
    t0 = time.perf_counter()
    r = subprocess.run([a.tactile, "eval", "--data", os.path.join(tmp, "seqs.npy"), "--labels",
                        os.path.join(tmp, "labels.csv"), "--label-col", "class_name", "--npy-kind",
                        "sequences", "--config", cfg, "--folds", "5", "--jobs", "1", "--out",
                        os.path.join(tmp, "out"), "--force"], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"tactile eval failed: {r.stderr}")
    out["tactile_cli_wall_s"] = wall
    out["tactile_cli_s_per_epoch"] = wall / (5 * a.epochs)
    for threads in (1, 0):
        r = subprocess.run([sys.executable, os.path.join(PEERS, "p3_lstm.py"), "--index",
                            os.path.join(tmp, "index.csv"), "--epochs", str(a.epochs), "--threads",
                            str(threads)], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"p3_lstm.py failed: {r.stderr[-2000:]}")
        d = json.loads(r.stdout)
        out[f"keras_threads_{threads or 'default'}_steady_epoch_s"] = d["steady_epoch_s"]
    out["load_average"] = os.getloadavg()
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
