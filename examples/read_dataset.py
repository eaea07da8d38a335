#!/usr/bin/env python3
"""Reads socnav's expert data set with h5py (layout: docs/formats.md, "The expert data set (HDF5)").

    python3 examples/read_dataset.py data/small.h5
"""
import argparse

import h5py
import numpy as np


def text(attribute) -> str:
    """socnav writes string attributes as fixed-length bytes."""
    return attribute.decode() if isinstance(attribute, bytes) else str(attribute)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dataset", help="an HDF5 file written by `socnav collect`")
    args = parser.parse_args()

    with h5py.File(args.dataset, "r") as f:
        assert text(f.attrs["format"]) == "socnav-expert-dataset", "not a socnav data set"
        names = text(f["provenance"].attrs["scenario_names"]).split(",")
        print(f"{args.dataset}: format_version {f.attrs['format_version']}, "
              f"frames {f.attrs['height']} x {f.attrs['width']}, made by {text(f['provenance'].attrs['software'])}")
        for key, item in f.items():
            if isinstance(item, h5py.Dataset):
                print(f"  {key:14s} {str(item.shape):18s} {item.dtype}")

        # the small columns at once; images one chunk at a time (16 frames per chunk)
        scenario, split, perspective = (f[k][:] for k in ("scenario", "split", "perspective"))
        for s, name in enumerate(names):
            rows = scenario == s
            print(f"  {name:22s} train {np.sum(rows & (split == 0)):6d}  held out {np.sum(rows & (split == 1)):6d}  "
                  f"robot's camera {np.mean(perspective[rows] == 0):.0%}")
        depth = f["depth"][:16]
        seen = depth[depth > 0]
        print(f"  first 16 frames: {np.mean(depth > 0):.0%} of pixels hit, depth {seen.min():.2f} to {seen.max():.2f} m")
        action = f["action"][:]
        print(f"  expert action: forward {action[:, 0].mean():+.2f} +- {action[:, 0].std():.2f}, "
              f"left {action[:, 1].mean():+.2f} +- {action[:, 1].std():.2f} (of the top speed)")


if __name__ == "__main__":
    main()
