"""Python overhead of `supershape.fit` and the throughput of `fit_many`, in one run.

    python python/benches/bench_fit.py [--clouds 200] [--points 1000]

For each cloud the wall time of the Python call is set against the time the Rust fit itself
took (the `seconds` its document reports, timed inside Rust around the fit), so the ratio is
the cost of crossing into Python: array conversion, the GIL release, JSON and the result class.
Build the package in release mode first (`pip install ./python`).
"""

import argparse
import os
import statistics
import time

import supershape


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--clouds", type=int, default=200)
    parser.add_argument("--points", type=int, default=1000)
    parser.add_argument("--set", default="noise")
    args = parser.parse_args()
    clouds = [supershape.synth(args.set, index=k, points=args.points, seed=1)[0] for k in range(args.clouds)]
    supershape.fit(clouds[0])  # warm up

    wall, inside = [], []
    for cloud in clouds:
        start = time.perf_counter()
        f = supershape.fit(cloud)
        wall.append(time.perf_counter() - start)
        inside.append(f.seconds)
    ratios = [w / r for w, r in zip(wall, inside)]
    print(f"{args.set}, {args.points} points, {args.clouds} clouds, one thread")
    print(f"  Python fit  median {1e3 * statistics.median(wall):.3f} ms")
    print(f"  Rust fit    median {1e3 * statistics.median(inside):.3f} ms")
    print(f"  overhead    median {100 * (statistics.median(ratios) - 1):.2f} %  (per call {1e6 * statistics.median(w - r for w, r in zip(wall, inside)):.1f} µs)")

    start = time.perf_counter()
    for cloud in clouds:
        supershape.fit(cloud)
    sequential = time.perf_counter() - start
    start = time.perf_counter()
    supershape.fit_many(clouds)
    parallel = time.perf_counter() - start
    print(f"  fit_many    {args.clouds / parallel:.0f} clouds/s on {os.cpu_count()} cores "
          f"({args.clouds / sequential:.0f} clouds/s one by one; ×{sequential / parallel:.2f})")


if __name__ == "__main__":
    main()
