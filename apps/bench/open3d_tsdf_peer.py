#!/usr/bin/python3
"""Open3D's ScalableTSDFVolume on the frames `headon bench --tsdf` hands over (peer for the TSDF bench).

Reads a job JSON (intrinsics with Open3D's integer pixel centres, voxel size, truncation, depth cut,
and per frame a millimetre depth PNG and its camera-to-world pose), integrates every frame (timed per
call, images decoded beforehand), extracts the triangle mesh (timed), checks the mesh is non-empty,
and writes the timings, counts and bounding box as JSON.

Needs Debian's python3-open3d (0.16) under /usr/bin/python3: the PyPI wheel 0.20's legacy
ScalableTSDFVolume returns an empty mesh on this machine (docs/performance.md,
"Peers"). Exits 2 when Open3D is missing.
"""
import argparse
import json
import statistics
import sys
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--job", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    try:
        import numpy as np
        import open3d as o3d
    except ImportError as e:
        print(f"open3d_tsdf_peer: Open3D is not available ({e}); install Debian's python3-open3d", file=sys.stderr)
        return 2
    with open(args.job) as f:
        job = json.load(f)
    intrinsic = o3d.camera.PinholeCameraIntrinsic(job["width"], job["height"], job["fx"], job["fy"], job["cx"], job["cy"])
    volume = o3d.pipelines.integration.ScalableTSDFVolume(
        voxel_length=job["voxel_m"], sdf_trunc=job["sdf_trunc_m"],
        color_type=o3d.pipelines.integration.TSDFVolumeColorType.NoColor)
    frames = []
    for frame in job["frames"]:
        depth = o3d.io.read_image(frame["depth"])
        if np.asarray(depth).size == 0:
            print(f"open3d_tsdf_peer: cannot read {frame['depth']}", file=sys.stderr)
            return 1
        colour = o3d.geometry.Image(np.zeros((job["height"], job["width"], 3), dtype=np.uint8))
        rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(
            colour, depth, depth_scale=1000.0, depth_trunc=job["depth_trunc_m"], convert_rgb_to_intensity=False)
        extrinsic = np.linalg.inv(np.array(frame["camera_to_world"], dtype=np.float64))  # world → camera
        frames.append((rgbd, extrinsic))
    integrate_ms = []
    for i, (rgbd, extrinsic) in enumerate(frames):
        start = time.perf_counter()
        volume.integrate(rgbd, intrinsic, extrinsic)
        integrate_ms.append(1000.0 * (time.perf_counter() - start))
    start = time.perf_counter()
    mesh = volume.extract_triangle_mesh()
    extract_ms = 1000.0 * (time.perf_counter() - start)
    vertices = np.asarray(mesh.vertices)
    triangles = np.asarray(mesh.triangles)
    if len(vertices) == 0 or len(triangles) == 0:
        print("open3d_tsdf_peer: Open3D's mesh is empty: its timings mean nothing (PyPI's 0.20 does this; use "
              "Debian's python3-open3d)", file=sys.stderr)
        return 1
    report = {
        "version": o3d.__version__,
        "frames": len(frames),
        "integrate_ms": statistics.median(integrate_ms),
        "integrate_total_ms": sum(integrate_ms),
        "extract_ms": extract_ms,
        "vertices": int(len(vertices)),
        "triangles": int(len(triangles)),
        "bbox_min": vertices.min(axis=0).tolist(),
        "bbox_max": vertices.max(axis=0).tolist(),
    }
    with open(args.out, "w") as f:
        json.dump(report, f, indent=2)
    print(f"open3d_tsdf_peer: {report['vertices']} vertices, bbox {report['bbox_min']} .. {report['bbox_max']}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
