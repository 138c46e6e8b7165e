#!/usr/bin/env python3
"""scikit-learn baseline for the real squeeze-and-hold recordings of
../shared/data/phac2-hold-biotac (6 objects x 10 trials), beside `tactile eval`'s LSTM.

Same protocol as the README's `tactile eval` runs: stratified 5-fold CV (shuffled, seed 0),
one channel set at a time:
  electrodes  (60, 2, 19, 1000) -> 38 channels
  pdc         (60, 2, 1000)     -> 2 channels (static pressure)
  joints      (60, 3, 1000)     -> 3 channels (effort, position, velocity)
Features: (a) the whole series flattened (time-major), (b) summary statistics per channel
(mean, std, min, max, first and last value, mean of the first and second half).
Classifier: StandardScaler + SVC(rbf, C=1, gamma='scale') fitted inside each fold.

  /tmp/peers/bin/python tools/phac2_baseline.py [--data ../shared/data/phac2-hold-biotac]
Prints one JSON document.
"""
import argparse
import csv
import json
import os
import time

import numpy as np
from sklearn.model_selection import StratifiedKFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC


def summary(x):
    """x: (N, C, T) -> (N, 8 C) summary statistics per channel."""
    h = x.shape[2] // 2
    parts = [x.mean(2), x.std(2), x.min(2), x.max(2), x[:, :, 0], x[:, :, -1],
             x[:, :, :h].mean(2), x[:, :, h:].mean(2)]
    return np.concatenate(parts, axis=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="../shared/data/phac2-hold-biotac")
    a = ap.parse_args()
    with open(os.path.join(a.data, "labels.csv")) as f:
        y = np.array([r["class_name"] for r in csv.DictReader(f)])
    sets = {
        "electrodes": np.load(os.path.join(a.data, "electrodes_u16.npy")).astype(float).reshape(60, 38, -1),
        "pdc": np.load(os.path.join(a.data, "pdc_u16.npy")).astype(float),
        "joints": np.load(os.path.join(a.data, "joint_eff_pos_vel_f64.npy")).astype(float),
    }
    cv = StratifiedKFold(n_splits=5, shuffle=True, random_state=0)
    out = {"protocol": "stratified 5-fold (shuffled, seed 0); StandardScaler + SVC(rbf)", "results": []}
    for name, x in sets.items():
        flat = np.transpose(x, (0, 2, 1)).reshape(len(x), -1)
        for feat, X in (("flattened", flat), ("summary", summary(x))):
            t0 = time.perf_counter()
            s = cross_val_score(make_pipeline(StandardScaler(), SVC()), X, y, cv=cv)
            out["results"].append({"channels": name, "features": feat, "n_features": int(X.shape[1]),
                                   "accuracy": float(s.mean()), "fold_std": float(s.std()),
                                   "seconds": time.perf_counter() - t0})
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
