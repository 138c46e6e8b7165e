#!/usr/bin/env python3
"""Fold-by-fold accuracies of scikit-learn's Gaussian NB and kNN on fixed, given folds.

The folds come from the table itself (a `fold` column holding the test fold of each
sample, as written by `tactile export --folds K`), so scikit-learn is evaluated on exactly
the splits our Rust cross-validation uses and the per-fold accuracies can be compared
one to one (see tactile-eval/tests/golden_peer_folds.rs).

  /tmp/peers/bin/python tools/peer_folds.py --csv table.csv --label-col label --fold-col fold

Every column except the label, fold and group columns is a feature. For each fold id
(ascending), the two models are trained on all other rows and scored on that fold:
  gaussian_nb: GaussianNB()                                     (no scaling)
  knn:         Pipeline(StandardScaler(), KNeighborsClassifier(5))
Classes are numbered in sorted order of their names (scikit-learn's `classes_` order,
which decides tied kNN votes). Output: one JSON document on stdout.
"""
import argparse
import csv
import json
import sys

import numpy as np


def read_table(path, label_col, fold_col, group_col):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    for name in (label_col, fold_col):
        if name not in header:
            sys.exit(f"{path}: no column `{name}` (columns: {', '.join(header[:5])}...)")
    skip = {label_col, fold_col, group_col}
    feat_idx = [i for i, h in enumerate(header) if h not in skip]
    li, fi = header.index(label_col), header.index(fold_col)
    x = np.array([[float(r[i]) for i in feat_idx] for r in rows], dtype=np.float64)
    labels = np.array([r[li] for r in rows])
    folds = np.array([int(r[fi]) for r in rows])
    return x, labels, folds, [header[i] for i in feat_idx]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--label-col", default="label")
    ap.add_argument("--fold-col", default="fold")
    ap.add_argument("--group-col", default="group", help="ignored as a feature if present")
    ap.add_argument("--k", type=int, default=5, help="neighbours of kNN")
    ap.add_argument("--predictions", action="store_true", help="also print out-of-fold predictions")
    a = ap.parse_args()

    import sklearn
    from sklearn.naive_bayes import GaussianNB
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler

    x, labels, folds, names = read_table(a.csv, a.label_col, a.fold_col, a.group_col)
    classes = sorted(set(labels.tolist()))
    y = np.array([classes.index(v) for v in labels])
    models = {
        "gaussian_nb": lambda: GaussianNB(),
        "knn": lambda: Pipeline([("scale", StandardScaler()),
                                 ("knn", KNeighborsClassifier(n_neighbors=a.k))]),
    }
    out = {
        "sklearn": sklearn.__version__,
        "numpy": np.__version__,
        "csv": a.csv,
        "n_samples": int(x.shape[0]),
        "n_features": int(x.shape[1]),
        "classes": classes,
        "fold_ids": sorted(set(folds.tolist())),
        "fold_sizes": [int((folds == f).sum()) for f in sorted(set(folds.tolist()))],
    }
    for name, make in models.items():
        accs, hits, preds = [], [], np.full(len(y), -1)
        for f in out["fold_ids"]:
            test = folds == f
            m = make().fit(x[~test], y[~test])
            p = m.predict(x[test])
            preds[test] = p
            hits.append(int((p == y[test]).sum()))
            accs.append(float(hits[-1] / test.sum()))
        out[name] = {"fold_accuracy": accs, "fold_hits": hits,
                     "accuracy": float((preds == y).mean())}
        if a.predictions:
            out[name]["predictions"] = preds.tolist()
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
