"""Trains the distribution prior on CMA-ES pseudo ground truth (Neural MoCon,
Huang et al., CVPR 2022, supplementary Sec. 1.3).

  python training/train.py [--config training/config.json]

Two stages (docs/prior.md): 1. pre-train the encoder and the pose decoder on
the CMA-ES mean (squared error); 2. add the second decoder branch, the log
std, and refine everything on the KL divergence from the CMA-ES Gaussian to
the predicted one. Split by clip (config.data.train / .val); each stage
keeps the weights of its epoch with the best validation score (mean error,
then KL). Writes a
checkpoint with the weights, normalisation, data files and metrics; export.py
turns it into models/prior.onnx + prior.json.
"""
import argparse
import copy
import json
import math
import os
import random
import time

import numpy as np
import torch

from dataset import load_split
from model import Prior, features

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STD_FLOOR = 1e-3  # normalisation of constant columns (zero-range joint axes)


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    # one thread: bit-identical runs, and the other core stays free
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)


def tensors(d):
    return {k: torch.from_numpy(d[k]) for k in ("state", "reference_prev", "reference", "mean", "std")}


def free_axes(t):
    """Axes CMA-ES searched: Table 3 fixes some (knee z, neck y and z, head z), and there its std is 0."""
    return t["std"].amax(0) > 0


def set_normalisation(model, t):
    with torch.no_grad():
        f = features(t["state"], t["reference_prev"], t["reference"])
        model.feature_mean.copy_(f.mean(0))
        model.feature_std.copy_(f.std(0).clamp_min(STD_FLOOR))
        model.mean_mean.copy_(t["mean"].mean(0))
        model.mean_std.copy_(t["mean"].std(0).clamp_min(STD_FLOOR))
        free = model.free_axes
        ls = torch.log(t["std"][:, free])
        model.log_std_mean.zero_()
        model.log_std_std.fill_(1.0)
        model.log_std_mean[free] = ls.mean(0)
        model.log_std_std[free] = ls.std(0).clamp_min(STD_FLOOR)


def pretrain_loss(model, b):
    z = model.encode(b["state"], b["reference_prev"], b["reference"])
    target = (b["mean"] - model.mean_mean) / model.mean_std
    return ((model.pose_decoder(z) - target) ** 2).mean()


def kl_loss(model, b):
    """KL(N(CMA-ES mean, std) || N(mu, sigma)) per coordinate, averaged over the free axes; radians.

    On a fixed axis CMA-ES's Gaussian has no width (the KL is undefined); the
    sampler pins that axis whatever the prior says (Table 3's bounds).
    """
    mu, sigma = model(b["state"], b["reference_prev"], b["reference"])
    f = model.free_axes
    m, s, mu, sigma = b["mean"][:, f], b["std"][:, f], mu[:, f], sigma[:, f]
    return (torch.log(sigma / s) + (s * s + (m - mu) ** 2) / (2 * sigma * sigma) - 0.5).mean()


@torch.no_grad()
def evaluate(model, t, batch=1024):
    """Mean squared error of mu (rad^2) and the KL of stage 2, over a whole split."""
    model.eval()
    n = len(t["mean"])
    se, kl = 0.0, 0.0
    for i in range(0, n, batch):
        b = {k: v[i:i + batch] for k, v in t.items()}
        mu, _ = model(b["state"], b["reference_prev"], b["reference"])
        se += float(((mu - b["mean"]) ** 2).mean()) * len(b["mean"])
        kl += float(kl_loss(model, b)) * len(b["mean"])
    model.train()
    return {"mean_mse": se / n, "kl": kl / n}


def run_stage(name, model, params, loss_fn, select, t_train, t_val, epochs, cfg, gen, history):
    """Epochs of one stage; the weights of the epoch with the lowest validation `select` are kept."""
    best, best_state, kept = math.inf, None, 0
    opt = torch.optim.AdamW(params, lr=cfg["optim"]["lr"], weight_decay=cfg["optim"]["weight_decay"])
    bs = cfg["optim"]["batch_size"]
    n = len(t_train["mean"])
    for epoch in range(epochs):
        t0 = time.time()
        order = torch.randperm(n, generator=gen)
        total, count = 0.0, 0
        # drop the last short batch: batch norm needs more than one row
        for i in range(0, n - bs + 1, bs):
            b = {k: v[order[i:i + bs]] for k, v in t_train.items()}
            loss = loss_fn(model, b)
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * bs
            count += bs
        row = {"stage": name, "epoch": epoch + 1, "loss": total / max(count, 1),
               "train": evaluate(model, t_train), "val": evaluate(model, t_val), "seconds": time.time() - t0}
        history.append(row)
        print(f"{name} {epoch + 1}/{epochs} loss {row['loss']:.4f} | train mse {row['train']['mean_mse']:.4f} kl {row['train']['kl']:.3f}"
              f" | val mse {row['val']['mean_mse']:.4f} kl {row['val']['kl']:.3f} | {row['seconds']:.1f} s", flush=True)
        if not math.isfinite(row["loss"]):
            raise RuntimeError(f"{name}: loss is not finite at epoch {epoch + 1}")
        if row["val"][select] < best:
            best, best_state, kept = row["val"][select], copy.deepcopy(model.state_dict()), epoch + 1
    model.load_state_dict(best_state)
    return kept


def train(cfg, root=ROOT):
    seed_everything(cfg["seed"])
    data_root = os.path.join(root, cfg["data"]["root"])
    d_train, f_train, n_train = load_split(cfg["data"]["train"], data_root, cfg["data"]["max_cost"])
    d_val, f_val, n_val = load_split(cfg["data"]["val"], data_root, cfg["data"]["max_cost"])
    clips_train = {f["clip"] for f in f_train}
    overlap = [f["file"] for f in f_val if f["file"] in {g["file"] for g in f_train}]
    if overlap:
        raise ValueError(f"config.data: files in both train and val: {overlap[:3]}")
    t_train, t_val = tensors(d_train), tensors(d_val)
    print(f"train {n_train['kept']}/{n_train['pairs']} pairs ({len(f_train)} files, clips {sorted(clips_train)}),"
          f" val {n_val['kept']}/{n_val['pairs']} pairs ({len(f_val)} files)", flush=True)

    m = cfg["model"]
    model = Prior(m["width"], m["encoder_layers"], m["decoder_layers"], m["leaky_slope"], m["log_std_min"], m["log_std_max"])
    model.free_axes = free_axes(t_train)  # not a weight: the losses' mask, kept in the checkpoint below
    print(f"free axes: {int(model.free_axes.sum())} of {len(model.free_axes)}", flush=True)
    set_normalisation(model, t_train)
    gen = torch.Generator().manual_seed(cfg["seed"])
    history = []
    s = cfg["schedule"]
    kept = {}
    kept["pretrain"] = run_stage("pretrain", model, [*model.encoder.parameters(), *model.pose_decoder.parameters()],
              pretrain_loss, "mean_mse", t_train, t_val, s["pretrain_epochs"], cfg, gen, history)
    kept["refine"] = run_stage("refine", model, list(model.parameters()), kl_loss, "kl", t_train, t_val, s["refine_epochs"], cfg, gen, history)

    model.eval()
    probe_rows = torch.randperm(len(t_val["mean"]), generator=gen)[:256]
    ckpt = {
        "config": cfg, "state_dict": model.state_dict(), "history": history, "kept_epochs": kept,
        "free_axes": model.free_axes.nonzero().flatten().tolist(),
        "data": {"train": f_train, "val": f_val, "counts": {"train": n_train, "val": n_val}},
        "final": {"train": evaluate(model, t_train), "val": evaluate(model, t_val)},
        "baseline_val_mean_mse": float((t_val["mean"] ** 2).mean()),
        # validation rows for export's onnxruntime check (inputs in the data's own range)
        "probe": {k: t_val[k][probe_rows].numpy() for k in ("state", "reference_prev", "reference")},
    }
    out = os.path.join(root, cfg["checkpoint"])
    os.makedirs(os.path.dirname(out), exist_ok=True)
    torch.save(ckpt, out)
    print(f"wrote {out}: val mse {ckpt['final']['val']['mean_mse']:.4f} (offset 0: {ckpt['baseline_val_mean_mse']:.4f}),"
          f" val kl {ckpt['final']['val']['kl']:.3f}", flush=True)
    return ckpt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=os.path.join(ROOT, "training/config.json"))
    a = ap.parse_args()
    with open(a.config) as f:
        train(json.load(f))


if __name__ == "__main__":
    main()
