"""`make bench`: runs every bench/bench_*.py (each has ``main(results: dict)``), prints their tables
and writes all figures to one JSON file."""
from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import sys
import time
from pathlib import Path


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", default=".build/bench.json", help="where to write the figures")
    ap.add_argument("only", nargs="*", help="run only these benchmark modules (e.g. bench_ext)")
    args = ap.parse_args()
    # One core per measurement, as the published figures are: an idle multi-threaded BLAS keeps its
    # worker threads spinning after each call and takes the other (possibly sibling) core.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    here = Path(__file__).resolve().parent
    sys.path.insert(0, str(here))
    results: dict = {"machine": {"python": platform.python_version(), "machine": platform.machine(),
                                 "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}}
    failed = []
    for path in sorted(here.glob("bench_*.py")):
        if args.only and path.stem not in args.only:
            continue
        print(f"\n=== {path.stem} ===", flush=True)
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        try:
            spec.loader.exec_module(mod)
            section: dict = {}
            mod.main(section)
            results[path.stem] = section
        except Exception as exc:  # one broken benchmark must not hide the others' figures
            failed.append(path.stem)
            print(f"{path.stem} FAILED: {type(exc).__name__}: {exc}", flush=True)
            results[path.stem] = {"error": f"{type(exc).__name__}: {exc}"}
    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=2, default=float))
    print(f"\nfigures written to {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
