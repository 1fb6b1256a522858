"""The distribution prior of Neural MoCon (Huang et al., CVPR 2022, supplementary
Sec. 1, 1.3; docs/prior.md).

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


def first_two_columns(aa):
    """Rodrigues for the columns R e_x and R e_y of the rotation of (..., 3) axis-angles, each (..., 3).
    Only these enter the features; written with slices and element-wise ops, no 3 x 3 matrices, because
    onnxruntime-web's time on this small graph goes to the number of nodes rather than to arithmetic."""
    theta = torch.sqrt((aa * aa).sum(-1, keepdim=True) + EPS)
    k = aa / theta
    kx, ky, kz = k[..., 0:1], k[..., 1:2], k[..., 2:3]
    c, s = torch.cos(theta), torch.sin(theta)
    t = 1 - c
    col_x = torch.cat([c + kx * kx * t, kx * ky * t + kz * s, kx * kz * t - ky * s], -1)
    col_y = torch.cat([kx * ky * t - kz * s, c + ky * ky * t, ky * kz * t + kx * s], -1)
    return col_x, col_y


def heading(reference):
    """cos and sin (each (batch, 1)) of the reference root's heading: its body x axis (the subject's left) on the floor."""
    left, _ = first_two_columns(reference[:, 3:6])
    norm = torch.sqrt(left[:, 0:1] ** 2 + left[:, 1:2] ** 2 + EPS)
    return left[:, 0:1] / norm, left[:, 1:2] / norm


def to_heading(x, y, c, s):
    return c * x + s * y, -s * x + c * y


def state_features(v, origin_xy, c, s):
    """117 heading-invariant numbers per 114-D state (layout above); v is (..., 114), c and s (..., 1)."""
    p = to_heading(v[..., 0:1] - origin_xy[..., 0:1], v[..., 1:2] - origin_xy[..., 1:2], c, s)
    col_x, col_y = first_two_columns(v[..., 3:6])
    # heading rotation H = [[c, -s, 0], [s, c, 0], [0, 0, 1]]; rows of H^T R, first two columns: tilt and relative yaw
    row0 = torch.cat([col_x[..., 0:1], col_y[..., 0:1]], -1)
    row1 = torch.cat([col_x[..., 1:2], col_y[..., 1:2]], -1)
    r0x, r0y = to_heading(row0, row1, c, s)
    row2 = torch.cat([col_x[..., 2:3], col_y[..., 2:3]], -1)
    vel = to_heading(v[..., 57:58], v[..., 58:59], c, s)
    return torch.cat([p[0], p[1], v[..., 2:3], r0x, r0y, row2, v[..., 6:57], vel[0], vel[1], v[..., 59:114]], -1)


def features(state, reference_prev, reference):
    """The three states' features side by side (batch, 3 x 117), computed on the three stacked at once."""
    c, s = heading(reference)
    v = torch.stack([state, reference_prev, reference], 1)  # (batch, 3, 114)
    f = state_features(v, reference[:, None, 0:2], c[:, None], s[:, None])
    return f.reshape(-1, FEATURE_DIM)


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
