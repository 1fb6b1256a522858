"""The prior end to end, small: pseudo ground truth made here from CMU 01_01
by `npx mocon pseudo-gt` (few CMA-ES generations, ~400 pairs), a few epochs of
both training stages (the loss must fall), ONNX export, and the same outputs
from PyTorch, onnxruntime (Python) and onnxruntime-web (Node, the tracker's
own loader) on 100 random inputs. Bad data files are errors naming the file.
"""
import json
import os
import subprocess
import sys

import numpy as np
import onnxruntime
import pytest
import torch

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "training"))

from dataset import DataError, load_split, read_unit  # noqa: E402
from export import INPUTS, OUTPUTS, export, load_model  # noqa: E402
from train import train  # noqa: E402

CLIP = ".cache/motion/01_01.bvh"
TOLERANCE = 1e-4


def pseudo_gt(out, frames):
    subprocess.run(
        ["npx", "mocon", "pseudo-gt", CLIP, "--out", str(out), "--frames", frames, "--generations", "5",
         "--mirror", "--workers", "2", "--quiet"], cwd=ROOT, check=True)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    d = tmp_path_factory.mktemp("prior")
    pseudo_gt(d / "train", "100:250")
    pseudo_gt(d / "val", "300:350")
    cfg = json.load(open(os.path.join(ROOT, "training/config.json")))
    cfg["data"] = {"root": str(d), "train": ["train/*.npz"], "val": ["val/*.npz"], "max_cost": 25}
    cfg["schedule"] = {"pretrain_epochs": 4, "refine_epochs": 4}
    cfg["checkpoint"] = str(d / "prior.pt")
    ckpt = train(cfg, root=ROOT)
    export(cfg["checkpoint"], str(d / "prior.onnx"), str(d / "prior.json"))
    return d, ckpt


def test_loss_falls_in_both_stages(trained):
    _, ckpt = trained
    for stage in ("pretrain", "refine"):
        losses = [h["loss"] for h in ckpt["history"] if h["stage"] == stage]
        assert len(losses) == 4
        assert losses[-1] < losses[0], f"{stage}: {losses}"


def test_description_lists_the_data_and_the_graph(trained):
    d, ckpt = trained
    desc = json.load(open(d / "prior.json"))
    assert [i["name"] for i in desc["inputs"]] == INPUTS and [o["name"] for o in desc["outputs"]] == OUTPUTS
    assert desc["data"]["counts"]["train"]["pairs"] == 2 * 150 and desc["data"]["counts"]["val"]["pairs"] == 2 * 50
    for f in desc["data"]["train"] + desc["data"]["val"]:
        assert len(f["sha256"]) == 64 and os.path.exists(d / f["file"])
    assert desc["metrics"]["final"]["val"]["mean_mse"] == pytest.approx(ckpt["final"]["val"]["mean_mse"])
    assert len(desc["normalisation"]["feature_mean"]) == 351


def random_inputs(d, n=100, seed=7):
    """n rows near the data: random validation rows plus noise."""
    data, _, _ = load_split(["val/*.npz"], str(d), 1e9)
    rng = np.random.default_rng(seed)
    rows = rng.integers(0, len(data["state"]), n)
    return {k: (data[k][rows] + rng.normal(0, 0.05, (n, 114))).astype(np.float32) for k in INPUTS}


def test_pytorch_onnxruntime_and_onnxruntime_web_agree(trained):
    d, _ = trained
    x = random_inputs(d)
    model = load_model(torch.load(d / "prior.pt", weights_only=False))
    with torch.no_grad():
        want = [t.numpy() for t in model(*(torch.from_numpy(x[k]) for k in INPUTS))]
    sess = onnxruntime.InferenceSession(str(d / "prior.onnx"), providers=["CPUExecutionProvider"])
    ort_py = sess.run(OUTPUTS, x)

    json.dump({"rows": 100, **{k: x[k].ravel().tolist() for k in INPUTS}}, open(d / "in.json", "w"))
    subprocess.run(["npx", "tsx", "tests/training/ort_web_run.mts", str(d / "prior.onnx"), str(d / "in.json"), str(d / "out.json")],
                   cwd=ROOT, check=True)
    web = json.load(open(d / "out.json"))
    ort_web = [np.array(web[k], dtype=np.float32).reshape(100, 51) for k in OUTPUTS]

    assert np.all(want[1] > 0)
    for name, a, b in [("onnxruntime", want, ort_py), ("onnxruntime-web", want, ort_web), ("python vs web", ort_py, ort_web)]:
        diff = max(float(np.abs(p - q).max()) for p, q in zip(a, b))
        assert diff <= TOLERANCE, f"{name}: max |diff| {diff:g}"


def test_bad_data_files_are_errors_naming_them(trained, tmp_path):
    d, _ = trained
    good = sorted((d / "train").glob("*.npz"))[0]
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[:1000])
    with pytest.raises(DataError, match="cut.npz: not a readable pseudo-gt"):
        read_unit(str(cut))
    z = dict(np.load(good))
    z["std"] = z["std"][:, :50]
    bad = tmp_path / "bad.npz"
    np.savez(bad, **z)
    with pytest.raises(DataError, match=r"bad.npz: array 'std' has shape \(\d+, 50\), expected"):
        read_unit(str(bad))
    z = dict(np.load(good))
    z["std"] = z["std"].copy()
    z["std"][0, 0] = 0.0  # one row, a searched axis: not a fixed axis
    np.savez(bad, **z)
    with pytest.raises(DataError, match=r"bad.npz: array 'std' must be positive, or 0 in every row of a fixed axis \(axis 0 mixes both\)"):
        read_unit(str(bad))
    with pytest.raises(DataError, match="nothing/\\*.npz: no pseudo-gt files match"):
        load_split(["nothing/*.npz"], str(tmp_path), 25)


def test_axes_table3_fixes_are_not_searched_and_not_in_the_kl(trained):
    # Table 3 gives zero width to knee z (both), lower neck y and z, upper neck z:
    # CMA-ES keeps them at 0 with std 0, and the KL is taken over the other 46
    d, ckpt = trained
    data, _, _ = load_split(["train/*.npz"], str(d), 25)
    fixed = sorted(set(range(51)) - set(ckpt["free_axes"]))
    assert len(ckpt["free_axes"]) == 46, fixed
    assert np.all(data["std"][:, fixed] == 0) and np.all(data["mean"][:, fixed] == 0)
    assert np.all(data["std"][:, ckpt["free_axes"]] > 0)
    assert all(np.isfinite(row["val"]["kl"]) for row in ckpt["history"])
