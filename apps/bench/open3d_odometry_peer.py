#!/usr/bin/env python3
"""Peer benchmark: Open3D's tensor RGB-D odometry on a 7-Scenes sequence (a benchmark, not a test).

What it measures, so HeadOn's ICP can be put next to it (the same frames, as a
ratio: docs/performance.md):
  * frame-to-frame odometry: source = frame k, target = frame k-1, identity initial guess, using
    o3d.t.pipelines.odometry.rgbd_odometry_multi_scale on the CPU with Open3D's default convergence
    criteria and loss parameters; depth_scale 1000 (7-Scenes depth is millimetres) and depth_max 4.0 m
    (Open3D's default is 3.0 m; 4.0 m keeps the far kitchen wall that a Kinect v1 still measures, and is
    the engine's DepthParams default, so both see the same depth range). --depth-max changes it.
  * the chained trajectory starts at the ground-truth pose of the first frame;
  * ATE RMSE (Horn alignment, rotation + translation, no scale) and RPE with delta = 1 frame (RMSE of
    translation and of rotation angle of E_i = (Q_i^-1 Q_{i+1})^-1 (P_i^-1 P_{i+1})), the same
    definitions as compute/eval/trajectory_metrics.h; also "unaligned_rmse_m", the position RMSE without
    any alignment (the chain is anchored at the ground-truth first pose), which is NOT the TUM ATE;
  * time of each odometry call only (images are loaded before timing; Open3D's own preprocessing
    inside the call -- depth conversion, pyramids, vertex and normal maps -- is included), as the median
    over all pairs and repeats.

Run apps/bench/setup_peer_venv.sh first, then e.g.
  .venv-bench/bin/python apps/bench/open3d_odometry_peer.py \
      --sequence ../shared/data/rgbd/7scenes_redkitchen --first 0 --last 99 --method both --json out.json
"""

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import open3d as o3d

ODOMETRY = o3d.t.pipelines.odometry
METHODS = {"PointToPlane": ODOMETRY.Method.PointToPlane, "Hybrid": ODOMETRY.Method.Hybrid}
DEFAULT_INTRINSICS = np.array([[585.0, 0.0, 320.0], [0.0, 585.0, 240.0], [0.0, 0.0, 1.0]])


def fail(message):
    print(f"open3d_odometry_peer: error: {message}", file=sys.stderr)
    sys.exit(2)


def frames_dir(sequence):
    return sequence / "frames" if (sequence / "frames").is_dir() else sequence


def frame_file(sequence, frame_id, suffix):
    return frames_dir(sequence) / f"frame-{frame_id:06d}.{suffix}"


def read_intrinsics(sequence):
    path = sequence / "camera-intrinsics.txt"
    if not path.exists():
        return DEFAULT_INTRINSICS, "7-Scenes default (no camera-intrinsics.txt)"
    try:
        k = np.loadtxt(path, dtype=np.float64)
    except ValueError as e:
        fail(f"'{path}': {e}")
    if k.shape != (3, 3):
        fail(f"'{path}': expected a 3x3 matrix, got shape {k.shape}")
    return k, str(path)


def read_pose(path):
    try:
        m = np.loadtxt(path, dtype=np.float64)
    except (OSError, ValueError) as e:
        fail(f"'{path}': {e}")
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        fail(f"'{path}': expected 4x4 finite numbers")
    return m


def read_rgbd(sequence, frame_id):
    depth_path = frame_file(sequence, frame_id, "depth.png")
    color_path = frame_file(sequence, frame_id, "color.jpg")
    for path in (depth_path, color_path):
        if not path.exists():
            fail(f"'{path}': no such file")
    depth = o3d.t.io.read_image(str(depth_path))
    color = o3d.t.io.read_image(str(color_path))
    if depth.is_empty() or depth.dtype != o3d.core.uint16 or depth.channels != 1:
        fail(f"'{depth_path}': expected a 16-bit single-channel PNG")
    if color.is_empty():
        fail(f"'{color_path}': could not decode")
    if (depth.rows, depth.columns) != (color.rows, color.columns):
        fail(f"'{color_path}' is {color.columns}x{color.rows} but '{depth_path}' is {depth.columns}x{depth.rows}")
    return o3d.t.geometry.RGBDImage(color, depth)


def horn_alignment(estimated, groundtruth):
    """Rotation R and translation t minimising sum |R e_i + t - g_i|^2 (no scale)."""
    e_mean, g_mean = estimated.mean(axis=0), groundtruth.mean(axis=0)
    h = (estimated - e_mean).T @ (groundtruth - g_mean)
    u, _, vt = np.linalg.svd(h)
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T)) or 1.0])
    r = vt.T @ d @ u.T
    return r, g_mean - r @ e_mean


def rotation_angle(r):
    # atan2 form: acos((trace - 1) / 2) loses half the digits for the small angles odometry produces.
    s = np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return np.arctan2(s, np.trace(r) - 1.0)


def trajectory_errors(estimated, groundtruth):
    est = np.array([p[:3, 3] for p in estimated])
    gt = np.array([p[:3, 3] for p in groundtruth])
    r, t = horn_alignment(est, gt)
    ate = float(np.sqrt(np.mean(np.sum((est @ r.T + t - gt) ** 2, axis=1))))
    # Also without alignment: the chain starts at the ground-truth pose, so this is the drift as a user
    # sees it. It is not the TUM ATE (several times larger here) and is reported only under its own name.
    unaligned = float(np.sqrt(np.mean(np.sum((est - gt) ** 2, axis=1))))
    trans, rot = [], []
    for i in range(len(estimated) - 1):
        gt_step = np.linalg.inv(groundtruth[i]) @ groundtruth[i + 1]
        est_step = np.linalg.inv(estimated[i]) @ estimated[i + 1]
        e = np.linalg.inv(gt_step) @ est_step
        trans.append(np.linalg.norm(e[:3, 3]))
        rot.append(rotation_angle(e[:3, :3]))
    return {
        "ate_rmse_m": ate,
        "unaligned_rmse_m": unaligned,
        "rpe_trans_m": float(np.sqrt(np.mean(np.square(trans)))),
        "rpe_rot_deg": float(np.degrees(np.sqrt(np.mean(np.square(rot))))),
    }


def write_atomically(path, text):
    path = Path(path)
    temporary = path.with_name(path.name + ".tmp")
    try:
        temporary.write_text(text)
        os.replace(temporary, path)
    except OSError as e:
        temporary.unlink(missing_ok=True)
        fail(f"cannot write '{path}': {e}")


def quaternion_xyzw(r):
    """Unit quaternion of a rotation matrix, w >= 0 (branch on the largest term for stability)."""
    t = np.trace(r)
    if t > 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4, (r[1, 0] - r[0, 1]) / s]
    q = np.array(q) / np.linalg.norm(q)
    return -q if q[3] < 0 else q


def tum_text(frame_ids, poses):
    """TUM format with the frame id as timestamp, for cross-checking with engine/io/tum_trajectory.h."""
    lines = ["# timestamp tx ty tz qx qy qz qw (timestamp = 7-Scenes frame id)"]
    for frame_id, p in zip(frame_ids, poses):
        values = [float(frame_id), *p[:3, 3], *quaternion_xyzw(p[:3, :3])]
        lines.append(" ".join(repr(float(v)) for v in values))
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sequence", type=Path, required=True, help="7-Scenes folder")
    parser.add_argument("--first", type=int, default=0)
    parser.add_argument("--last", type=int, default=99)
    parser.add_argument("--method", choices=["PointToPlane", "Hybrid", "both"], default="both")
    parser.add_argument("--json", type=Path, help="write the figures here (atomically)")
    parser.add_argument("--repeat", type=int, default=1, help="times each pair is run (timing samples)")
    parser.add_argument("--depth-max", type=float, default=4.0, help="metres (Open3D's own default: 3.0)")
    parser.add_argument("--trajectory-dir", type=Path, help="also write open3d_<method>.txt in TUM format")
    args = parser.parse_args()

    if not args.sequence.is_dir():
        fail(f"'{args.sequence}': no such directory")
    if args.last <= args.first:
        fail("--last must be greater than --first")
    if args.repeat < 1:
        fail("--repeat must be at least 1")

    intrinsics_np, intrinsics_source = read_intrinsics(args.sequence)
    intrinsics = o3d.core.Tensor(intrinsics_np, o3d.core.float64)
    frame_ids = list(range(args.first, args.last + 1))
    groundtruth = [read_pose(frame_file(args.sequence, i, "pose.txt")) for i in frame_ids]
    images = [read_rgbd(args.sequence, i) for i in frame_ids]  # loaded before any timing
    identity = o3d.core.Tensor(np.eye(4), o3d.core.float64)

    methods = list(METHODS) if args.method == "both" else [args.method]
    report = {
        "open3d_version": o3d.__version__,
        "sequence": str(args.sequence),
        "first": args.first,
        "last": args.last,
        "depth_scale": 1000.0,
        "depth_max_m": args.depth_max,
        "intrinsics": intrinsics_source,
        "repeat": args.repeat,
        "cpu_threads": len(os.sched_getaffinity(0)),
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
        "load_average_1min_before": os.getloadavg()[0],  # timings on a shared machine need this context
        "method": {},
    }
    for name in methods:
        samples_ms = []
        poses = [groundtruth[0]]
        first_run_steps = []
        repeat_step_diff = 0.0
        for run in range(args.repeat):
            for k in range(1, len(frame_ids)):
                start = time.perf_counter()
                result = ODOMETRY.rgbd_odometry_multi_scale(
                    images[k], images[k - 1], intrinsics, identity, 1000.0, args.depth_max,
                    method=METHODS[name])
                samples_ms.append((time.perf_counter() - start) * 1e3)
                step = result.transformation.numpy()  # maps camera k into camera k-1
                if run == 0:
                    first_run_steps.append(step)
                    poses.append(poses[-1] @ step)
                else:  # Open3D reduces in float32 across threads, so repeats differ slightly
                    repeat_step_diff = max(repeat_step_diff, float(np.abs(step - first_run_steps[k - 1]).max()))
        figures = trajectory_errors(poses, groundtruth)
        figures["median_ms"] = statistics.median(samples_ms)
        figures["frames"] = len(frame_ids)
        figures["pairs_timed"] = len(samples_ms)
        figures["max_repeat_step_diff"] = repeat_step_diff
        report["method"][name] = figures
        if args.trajectory_dir:
            write_atomically(args.trajectory_dir / f"open3d_{name}.txt", tum_text(frame_ids, poses))

    report["load_average_1min_after"] = os.getloadavg()[0]
    print(f"Open3D {o3d.__version__}, frames {args.first}..{args.last}, depth_max {args.depth_max} m, "
          f"{report['cpu_threads']} CPU threads, {args.repeat} repeat(s), load average "
          f"{report['load_average_1min_before']:.2f} -> {report['load_average_1min_after']:.2f}")
    print(f"{'method':<14}{'ATE cm':>9}{'unaligned cm':>14}{'RPE mm':>9}{'RPE deg':>9}{'median ms':>11}")
    for name, f in report["method"].items():
        print(f"{name:<14}{f['ate_rmse_m'] * 100:9.2f}{f['unaligned_rmse_m'] * 100:14.2f}"
              f"{f['rpe_trans_m'] * 1000:9.2f}{f['rpe_rot_deg']:9.3f}{f['median_ms']:11.1f}")
    if args.json:
        write_atomically(args.json, json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
