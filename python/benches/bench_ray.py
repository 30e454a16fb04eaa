"""Ray throughput on a local cluster with 1 and 2 workers, and Ray's per-task overhead.

    python python/benches/bench_ray.py [--clouds 400] [--points 1000] [--chunk 16]

Writes a dataset of synthetic clouds to a temporary folder, then fits it with
`supershape.datasets.run_ray` on a local cluster of 1 and of 2 CPUs (fresh results each time),
with `run_local` (rayon, no Ray) for comparison, and times empty tasks to isolate what Ray
itself costs per task.
"""

import argparse
import os
import statistics
import tempfile
import time

import supershape
import supershape.datasets as ds


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--clouds", type=int, default=400)
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--chunk", type=int, default=16)
    args = parser.parse_args()
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    import ray

    with tempfile.TemporaryDirectory() as root:
        for k in range(args.clouds):
            points, _, _ = supershape.synth("noise", index=k, points=args.points, seed=3)
            supershape.write_points(os.path.join(root, f"cloud_{k:05}.ply"), points)
        paths = ds.inputs(root)

        start = time.perf_counter()
        ds.run_local(paths, os.path.join(root, "local.jsonl"), progress=False)
        local = time.perf_counter() - start
        print(f"{args.clouds} clouds of {args.points} points")
        print(f"  run_local (rayon, {os.cpu_count()} cores): {args.clouds / local:.0f} clouds/s")

        for cpus in (1, 2):
            ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False, configure_logging=False)
            try:
                noop = ray.remote(num_cpus=1)(lambda: None)
                ray.get([noop.remote() for _ in range(20)])  # workers started
                start = time.perf_counter()
                ray.get([noop.remote() for _ in range(1000)])
                per_task = (time.perf_counter() - start) / 1000
                out = os.path.join(root, f"ray_{cpus}.jsonl")
                start = time.perf_counter()
                ds.run_ray(paths, out, chunk=args.chunk, progress=False)
                seconds = time.perf_counter() - start
                print(f"  run_ray, {cpus} worker(s), chunk {args.chunk}: {args.clouds / seconds:.0f} clouds/s; "
                      f"an empty task costs {1e3 * per_task:.2f} ms")
            finally:
                ray.shutdown()


if __name__ == "__main__":
    main()
