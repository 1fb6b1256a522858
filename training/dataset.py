"""Pseudo ground truth (`npx mocon pseudo-gt`, docs/pseudo-gt.md) for training.

Reads the .npz units of one split, checks their arrays, keeps the pairs that
CMA-ES solved (cost at most `max_cost`) and records every file's sha256.
"""
import glob
import hashlib
import json
import os
import zipfile

import numpy as np

FORMAT = "mocon-pseudo-gt/1"
ARRAYS = {"state": 114, "reference_prev": 114, "reference": 114, "mean": 51, "std": 51}


class DataError(ValueError):
    pass


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def files_of(patterns, root):
    """Sorted .npz files matched by the globs (relative to root); a pattern matching nothing is an error."""
    out = []
    for p in patterns:
        hits = sorted(glob.glob(os.path.join(root, p), recursive=True))
        if not hits:
            raise DataError(f"{p}: no pseudo-gt files match (run `npx mocon pseudo-gt`, docs/prior.md)")
        out += [h for h in hits if h.endswith(".npz")]
    return sorted(set(out))


def read_unit(path):
    try:
        z = np.load(path, allow_pickle=False)
        meta = json.loads(str(z["meta"]))
        arrays = {k: np.asarray(z[k], dtype=np.float64) for k in (*ARRAYS, "cost")}
    except (OSError, KeyError, ValueError, zipfile.BadZipFile) as e:
        raise DataError(f"{path}: not a readable pseudo-gt .npz ({e})") from e
    if meta.get("key", {}).get("format") != FORMAT:
        raise DataError(f"{path}: meta.key.format is {meta.get('key', {}).get('format')!r}, expected {FORMAT!r}")
    n = len(arrays["cost"])
    for k, d in ARRAYS.items():
        if arrays[k].shape != (n, d):
            raise DataError(f"{path}: array '{k}' has shape {arrays[k].shape}, expected ({n}, {d})")
    std = arrays["std"]
    # 0 only on an axis Table 3 fixes, and then in every row (CMA-ES does not search it)
    zero = std == 0
    mixed = [i for i in range(std.shape[1]) if zero[:, i].any() and not zero[:, i].all()]
    if not np.all(np.isfinite(std) & (std >= 0)) or mixed:
        raise DataError(f"{path}: array 'std' must be positive, or 0 in every row of a fixed axis"
                        f"{f' (axis {mixed[0]} mixes both)' if mixed else ''}")
    return arrays, meta["key"]


def load_split(patterns, root, max_cost):
    """Arrays of every kept pair (float32), the file list with sha256, and counts."""
    files = files_of(patterns, root)
    parts, listed, total = [], [], 0
    for f in files:
        a, key = read_unit(f)
        total += len(a["cost"])
        keep = np.isfinite(a["cost"]) & (a["cost"] <= max_cost)
        for k in ARRAYS:
            if not np.all(np.isfinite(a[k])):
                raise DataError(f"{f}: array '{k}' has non-finite numbers")
        parts.append({k: v[keep] for k, v in a.items()})
        listed.append({
            "file": os.path.relpath(f, root), "sha256": sha256_file(f), "pairs": int(len(keep)),
            "clip": key["clip"], "clip_sha256": key["clipSha256"], "mirror": key["mirror"],
        })
    data = {k: np.concatenate([p[k] for p in parts]).astype(np.float32) for k in parts[0]}
    return data, listed, {"pairs": total, "kept": int(len(data["cost"]))}
