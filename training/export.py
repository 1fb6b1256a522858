"""Exports a trained prior to ONNX and writes its description (prior.json).

  python training/export.py [--checkpoint C] [--onnx models/prior.onnx] [--json models/prior.json]

The graph holds the features and the normalisation, so a host feeds the raw
114-D vectors; batch norms are folded into their linear layers. Before writing prior.json the exported graph is run in
onnxruntime on the validation rows and compared with PyTorch.
"""
import argparse
import copy
import hashlib
import json
import os

import numpy as np
import onnx
import onnxruntime
import torch
from torch import nn
from torch.nn.utils.fusion import fuse_linear_bn_eval

from model import STATE_DIM, TARGET_DIM, Prior

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FORMAT = "mocon-prior/1"
INPUTS = ["state", "reference_prev", "reference"]
OUTPUTS = ["mean", "std"]
OPSET = 17
LAYOUT = {
    "state": "character start state at frame t (114-D layout of web/src/prior/state.ts)",
    "reference_prev": "reference state at frame t (same layout)",
    "reference": "reference state at frame t + 1, the frame to reach (same layout)",
    "mean": "mean of the 51-D target-pose offset (axis-angle per joint, joint order of the character description)",
    "std": "standard deviation of the offset per coordinate (positive)",
}


def load_model(ckpt):
    m = ckpt["config"]["model"]
    model = Prior(m["width"], m["encoder_layers"], m["decoder_layers"], m["leaky_slope"], m["log_std_min"], m["log_std_max"])
    model.load_state_dict(ckpt["state_dict"])
    return model.eval()


def folded(model):
    """A copy with each batch norm folded into the linear layer before it (exact in eval mode):
    fewer graph nodes and one pass less over the activations per layer."""
    m = copy.deepcopy(model).eval()
    for name in ("encoder", "pose_decoder", "std_decoder"):
        layers, out = list(getattr(m, name)), []
        while layers:
            layer = layers.pop(0)
            if isinstance(layer, nn.Linear) and layers and isinstance(layers[0], nn.BatchNorm1d):
                layer = fuse_linear_bn_eval(layer, layers.pop(0))
            out.append(layer)
        setattr(m, name, nn.Sequential(*out))
    return m


def export_onnx(model, path):
    """The graph of `model` with its batch norms folded; parity is checked against `model` itself."""
    x = torch.zeros(4, STATE_DIM)
    with torch.no_grad():
        exported = folded(model)
    torch.onnx.export(
        exported, (x, x, x), path, input_names=INPUTS, output_names=OUTPUTS, opset_version=OPSET,
        dynamic_axes={n: {0: "batch"} for n in INPUTS + OUTPUTS}, dynamo=False,
    )
    onnx.checker.check_model(onnx.load(path))


def max_difference(model, path, inputs):
    """Largest |PyTorch - onnxruntime| over both outputs for the given rows."""
    sess = onnxruntime.InferenceSession(path, providers=["CPUExecutionProvider"])
    got = sess.run(OUTPUTS, {n: inputs[n] for n in INPUTS})
    with torch.no_grad():
        want = model(*(torch.from_numpy(inputs[n]) for n in INPUTS))
    return max(float(np.abs(g - w.numpy()).max()) for g, w in zip(got, want))


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def describe(model, ckpt, onnx_path, parity):
    buffers = {k: v.tolist() for k, v in model.state_dict().items()
               if k.startswith(("feature_", "mean_", "log_std_"))}
    history = ckpt["history"]
    return {
        "format": FORMAT,
        "onnx": {"file": os.path.basename(onnx_path), "sha256": sha256(onnx_path), "opset": OPSET},
        "inputs": [{"name": n, "shape": ["batch", STATE_DIM], "dtype": "float32", "layout": LAYOUT[n]} for n in INPUTS],
        "outputs": [{"name": n, "shape": ["batch", TARGET_DIM], "dtype": "float32", "layout": LAYOUT[n]} for n in OUTPUTS],
        "features": "inside the graph (training/model.py: features): per input, root xy relative to the reference root and"
                    " velocities in the heading frame of the reference root, root orientation as two matrix columns, joints raw",
        "normalisation": buffers,
        "data": ckpt["data"],
        "config": ckpt["config"],
        "metrics": {
            "final": ckpt["final"], "val_mean_mse_of_offset_zero": ckpt["baseline_val_mean_mse"],
            "kept_epochs": ckpt["kept_epochs"],
            "loss_per_epoch": [{"stage": h["stage"], "epoch": h["epoch"], "loss": h["loss"], "val_mean_mse": h["val"]["mean_mse"],
                                "val_kl": h["val"]["kl"]} for h in history],
            "onnxruntime_max_difference": parity,
        },
        "versions": {"torch": torch.__version__, "onnx": onnx.__version__, "onnxruntime": onnxruntime.__version__},
    }


def export(checkpoint, onnx_path, json_path):
    ckpt = torch.load(checkpoint, weights_only=False)
    model = load_model(ckpt)
    os.makedirs(os.path.dirname(os.path.abspath(onnx_path)), exist_ok=True)
    export_onnx(model, onnx_path)
    parity = max_difference(model, onnx_path, ckpt["probe"])
    if parity > 1e-4:
        raise RuntimeError(f"{onnx_path}: onnxruntime differs from PyTorch by {parity:g} (> 1e-4)")
    with open(json_path, "w") as f:
        json.dump(describe(model, ckpt, onnx_path, parity), f, indent=1)
        f.write("\n")
    print(f"wrote {onnx_path} ({os.path.getsize(onnx_path)} bytes) and {json_path}; onnxruntime vs PyTorch max |diff| {parity:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--checkpoint", default=os.path.join(ROOT, ".cache/prior-train/prior.pt"))
    ap.add_argument("--onnx", default=os.path.join(ROOT, "models/prior.onnx"))
    ap.add_argument("--json", default=os.path.join(ROOT, "models/prior.json"))
    a = ap.parse_args()
    export(a.checkpoint, a.onnx, a.json)


if __name__ == "__main__":
    main()
