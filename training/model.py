"""The distribution prior of Neural MoCon (seed Sec. 1, 1.3; docs/prior.md).

Inputs, per start state (the 114-D layout of web/src/prior/state.ts):
  state          the character's start state at frame t
  reference_prev the reference state at frame t
  reference      the reference state at frame t + 1 (the frame to reach)
Outputs: mean and std (positive) of the 51-D target-pose offset.

The heading-invariant features are part of the network (and so of the ONNX
graph): the browser and Node feed the raw 114-D vectors and cannot drift
from what training saw.
"""
import torch
from torch import nn

STATE_DIM = 114
TARGET_DIM = 51
# per 114-D vector: root xy relative to the reference root, in the heading
# frame (2), root height (1), root orientation in the heading frame (6: two
# columns of the matrix), joints (51), root linear velocity in the heading
# frame (3), root angular velocity (3), joint angular velocities (51)
FEATURES_PER_STATE = 117
FEATURE_DIM = 3 * FEATURES_PER_STATE
# Keeps the exported graph free of divisions by zero (no rotation, an
# upright-left axis that points straight up).
EPS = 1e-12


def rotation_matrix(aa):
    """Rodrigues: (..., 3) axis-angle -> (..., 3, 3)."""
    theta = torch.sqrt((aa * aa).sum(-1, keepdim=True) + EPS)
    k = aa / theta
    kx, ky, kz = k[..., 0], k[..., 1], k[..., 2]
    zero = torch.zeros_like(kx)
    K = torch.stack([zero, -kz, ky, kz, zero, -kx, -ky, kx, zero], -1).reshape(*aa.shape[:-1], 3, 3)
    s = torch.sin(theta)[..., None]
    c = torch.cos(theta)[..., None]
    eye = torch.eye(3, dtype=aa.dtype, device=aa.device)
    return eye + s * K + (1 - c) * (K @ K)


def heading(reference):
    """cos and sin of the reference root's heading: its body x axis (the subject's left) projected on the floor."""
    left = rotation_matrix(reference[:, 3:6])[:, :, 0]
    norm = torch.sqrt(left[:, 0] ** 2 + left[:, 1] ** 2 + EPS)
    return left[:, 0] / norm, left[:, 1] / norm


def to_heading(x, y, c, s):
    return c * x + s * y, -s * x + c * y


def state_features(v, origin_xy, c, s):
    """117 heading-invariant numbers of one 114-D state (layout above)."""
    px, py = to_heading(v[:, 0] - origin_xy[:, 0], v[:, 1] - origin_xy[:, 1], c, s)
    R = rotation_matrix(v[:, 3:6])
    # heading rotation H = [[c, -s, 0], [s, c, 0], [0, 0, 1]]; H^T R keeps tilt and relative yaw
    r0x, r0y = to_heading(R[:, 0, :], R[:, 1, :], c[:, None], s[:, None])
    local_rot = torch.stack([r0x, r0y, R[:, 2, :]], 1)[:, :, :2].reshape(-1, 6)
    vx, vy = to_heading(v[:, 57], v[:, 58], c, s)
    return torch.cat([
        px[:, None], py[:, None], v[:, 2:3], local_rot, v[:, 6:57],
        vx[:, None], vy[:, None], v[:, 59:60], v[:, 60:114],
    ], 1)


def features(state, reference_prev, reference):
    c, s = heading(reference)
    origin = reference[:, 0:2]
    return torch.cat([state_features(v, origin, c, s) for v in (state, reference_prev, reference)], 1)


def mlp(sizes, slope, last_plain):
    """Fully-connected layers with batch norm and LeakyReLU; the last one plain when it is an output layer."""
    layers = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if not (last_plain and i == len(sizes) - 2):
            layers += [nn.BatchNorm1d(b), nn.LeakyReLU(slope)]
    return nn.Sequential(*layers)


class Prior(nn.Module):
    def __init__(self, width, encoder_layers, decoder_layers, leaky_slope, log_std_min, log_std_max):
        super().__init__()
        self.encoder = mlp([FEATURE_DIM] + [width] * encoder_layers, leaky_slope, last_plain=False)
        dec = [width] * decoder_layers + [TARGET_DIM]
        self.pose_decoder = mlp(dec, leaky_slope, last_plain=True)
        # the second branch (stage 2 of the schedule): log std of the offset
        self.std_decoder = mlp(dec, leaky_slope, last_plain=True)
        self.log_std_min = log_std_min
        self.log_std_max = log_std_max
        # normalisation (set from the training set, travels with the weights and into the ONNX graph)
        self.register_buffer("feature_mean", torch.zeros(FEATURE_DIM))
        self.register_buffer("feature_std", torch.ones(FEATURE_DIM))
        self.register_buffer("mean_mean", torch.zeros(TARGET_DIM))
        self.register_buffer("mean_std", torch.ones(TARGET_DIM))
        self.register_buffer("log_std_mean", torch.zeros(TARGET_DIM))
        self.register_buffer("log_std_std", torch.ones(TARGET_DIM))

    def encode(self, state, reference_prev, reference):
        x = (features(state, reference_prev, reference) - self.feature_mean) / self.feature_std
        return self.encoder(x)

    def forward(self, state, reference_prev, reference):
        z = self.encode(state, reference_prev, reference)
        mean = self.pose_decoder(z) * self.mean_std + self.mean_mean
        log_std = self.std_decoder(z) * self.log_std_std + self.log_std_mean
        std = torch.exp(torch.clamp(log_std, self.log_std_min, self.log_std_max))
        return mean, std
