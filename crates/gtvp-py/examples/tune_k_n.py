"""Tune k (scale) and n (order) on stress scenes with Ray Tune.

    maturin develop -m crates/gtvp-py/Cargo.toml -E ray      # Ray and Ray Tune
    python crates/gtvp-py/examples/tune_k_n.py [--samples 8] [--address ADDR]

Each Tune trial runs GTVP with one (k, n) on the same generated scenes and
reports the failure rate and the median minimum clearance; the best by
failure rate, then clearance, is printed.
"""

import argparse

import ray
from ray import tune

from gtvp.tune import trainable

SCENES = {
    "units": "mm",
    "duration": 30.0,
    "families": [
        {"family": "crossing", "count": 2, "seed": 1},
        {"family": "mixed", "count": 2, "seed": 1},
    ],
}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--address", default=None)
    args = parser.parse_args()
    ray.init(address=args.address, include_dashboard=False)
    space = {
        **SCENES,
        "scale": tune.uniform(1.1, 2.0),
        "order": tune.choice([3, 5, 7, 9]),
    }
    tuner = tune.Tuner(
        trainable,
        param_space=space,
        tune_config=tune.TuneConfig(metric="failure_rate", mode="min", num_samples=args.samples),
    )
    results = tuner.fit()
    frame = results.get_dataframe().sort_values(["failure_rate", "median_min_clearance"], ascending=[True, False])
    print(frame[["config/scale", "config/order", "failure_rate", "median_min_clearance", "trials"]].to_string(index=False))


if __name__ == "__main__":
    main()
