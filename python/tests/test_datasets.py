"""Datasets: manifests, shards, resumable JSON lines, on this machine and on a local Ray cluster."""

import json
import os

import numpy as np
import pytest

import supershape
import supershape.datasets as ds
from conftest import volumetric_agreement

CLOUDS = 56


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    """56 clouds of four recipes in a folder tree, one unreadable file, and a manifest."""
    root = tmp_path_factory.mktemp("dataset")
    truths = {}
    recipes = ["noise", "outlier20", "clean", "noise_outlier20"]
    for k in range(CLOUDS):
        recipe = recipes[k % len(recipes)]
        points, truth, _ = supershape.synth(recipe, index=k, points=500, seed=21)
        folder = root / recipe / f"batch_{k // 10}"
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / f"cloud_{k:03}.ply"
        supershape.write_points(path, points)
        truths[str(path)] = truth
    broken = root / "broken.xyz"
    broken.write_text("1 2 three\n")
    # Beside the tree, not in it (a .txt file in the tree is an input), with relative paths.
    manifest = tmp_path_factory.mktemp("lists") / "manifest.txt"
    relative = [os.path.relpath(p, manifest.parent) for p in sorted(truths) + [str(broken)]]
    manifest.write_text("# every input\n" + "\n".join(relative) + "\n")
    return root, manifest, truths


def read_lines(path):
    return [json.loads(line) for line in open(path) if line.strip()]


def check_results(lines, truths, broken_name="broken.xyz"):
    files = [line["file"] for line in lines]
    assert len(files) == len(set(files)) == len(truths) + 1, "every input exactly once"
    for line in lines:
        if line["file"].endswith(broken_name):
            assert "error" in line and broken_name in line["error"]
            continue
        assert "error" not in line, line
        fitted = supershape.Superquadric.from_entry(line["superquadrics"][0])
        assert volumetric_agreement(fitted, truths[line["file"]]) > 0.8, line["file"]


def test_inputs_manifests_and_shards(dataset):
    root, manifest, truths = dataset
    tree = ds.inputs(root)
    assert set(tree) == set(truths) | {str(root / "broken.xyz")} and tree == sorted(tree)
    assert len(ds.inputs(manifest)) == CLOUDS + 1
    shards = [ds.shard(tree, i, 5) for i in range(5)]
    assert sorted(sum(shards, [])) == sorted(tree)
    with pytest.raises(ValueError):
        ds.shard(tree, 5, 5)
    with pytest.raises(ValueError, match="colour"):
        ds.run_local(tree, root / "x.jsonl", colour="red", progress=False)
    assert not (root / "x.jsonl").exists()


def test_local_run_resumes(dataset, tmp_path):
    root, manifest, truths = dataset
    out = tmp_path / "local.jsonl"
    first = ds.run_local(ds.shard(ds.inputs(manifest), 0, 2), out, progress=False)
    assert first["skipped"] == 0 and first["succeeded"] + first["failed"] == (CLOUDS + 2) // 2
    second = ds.run_local(manifest, out, progress=False)
    assert second["skipped"] == first["succeeded"] + first["failed"]
    assert second["failed"] + first["failed"] == 1
    check_results(read_lines(out), truths)
    # Each line is the document a direct fit gives.
    line = next(l for l in read_lines(out) if "error" not in l)
    direct = supershape.fit(supershape.read_points(line["file"]))
    assert direct.to_dict()["superquadrics"] == line["superquadrics"]


def test_abstraction_jobs(dataset, tmp_path):
    root, _, truths = dataset
    some = sorted(truths)[:3]
    out = tmp_path / "parts.jsonl"
    summary = ds.run_local(some, out, job="abstract", max_primitives=4, progress=False)
    assert summary["succeeded"] == 3
    assert all(1 <= len(l["superquadrics"]) <= 4 and l["coverage"] > 0.5 for l in read_lines(out))


def test_ray_run_on_a_local_cluster_resumes_and_records_errors(dataset, tmp_path):
    ray = pytest.importorskip("ray")
    root, manifest, truths = dataset
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        out = tmp_path / "ray.jsonl"
        everything = ds.inputs(manifest)
        first = ds.run_ray(everything[:20], out, chunk=4, progress=False)
        assert first == {"total": 20, "skipped": 0, "succeeded": 20, "failed": 0}
        # A run stopped mid-line leaves a torn line; the resumed run ends it and redoes that input.
        with open(out, "a") as f:
            f.write('{"file": "' + everything[20])
        second = ds.run_ray(manifest, out, chunk=4, progress=False)
        assert second["total"] == CLOUDS + 1 and second["skipped"] == 20
        assert second["succeeded"] == CLOUDS - 20 and second["failed"] == 1
        lines = [json.loads(l) for l in open(out) if l.strip().endswith("}")]
        check_results(lines, truths)
        third = ds.run_ray(manifest, out, chunk=4, progress=False)
        assert third["skipped"] == CLOUDS + 1 and third["succeeded"] == 0
        # Ray and the local engine write the same documents.
        local = tmp_path / "local.jsonl"
        ds.run_local(manifest, local, progress=False)
        strip = lambda l: {k: v for k, v in l.items() if k != "seconds"}
        by_file = {l["file"]: strip(l) for l in read_lines(local)}
        assert all(by_file[l["file"]] == strip(l) for l in lines)
    finally:
        ray.shutdown()
