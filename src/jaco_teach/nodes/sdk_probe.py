"""Command line: first contact with a real Jaco2 through Kinova's library (reads the six joints, moves nothing).

``./run.sh scripts/sdk_probe`` or ``python -m jaco_teach.nodes.sdk_probe`` (docs/real_arm.md). No ROS:
this is the check to run before the driver node, on the PC the arm is plugged into.
"""
from __future__ import annotations

import logging
import sys

from jaco_teach.config import ConfigError
from jaco_teach.kinova.link import LinkError
from jaco_teach.kinova.sdk.link import SdkLink
from jaco_teach.kinova.sdk.probe import probe
from jaco_teach.kinova.sdk.settings import load_sdk_link_config


def main(argv: list[str] | None = None) -> int:
    """``python -m jaco_teach.nodes.sdk_probe [--config YAML] [--transport usb|ethernet] [--library PATH]``
    (also ``python -m jaco_teach.kinova.sdk_link``): open the link, read every joint once, print it, close.
    Exit 0 when all six answered, 1 when some did not, 2 when the link could not be opened."""
    import argparse

    ap = argparse.ArgumentParser(description="First contact with a real Jaco2 through Kinova's library: "
                                             "reads the six joints once (nothing moves).")
    ap.add_argument("--config", default=None, help="sdk_link YAML (default config/sdk_link.yaml)")
    ap.add_argument("--transport", choices=("usb", "ethernet"), default=None)
    ap.add_argument("--library", default=None, help="path of Kinova's communication-layer .so")
    args = ap.parse_args(argv)
    # the link's warnings (Python logging) on stderr, as "WARNING: ..."
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s", stream=sys.stderr)
    try:
        cfg = load_sdk_link_config(args.config, transport=args.transport, library=args.library)
        link = SdkLink.open(cfg)
    except (ConfigError, LinkError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        states = probe(link)
    except LinkError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    finally:
        link.close()
    print(f"library: {link.lib.path} ({cfg.transport})")
    for a in (0x10, 0x11, 0x12, 0x13, 0x14, 0x15):
        s = states.get(a)
        print(f"joint {a - 0x0F} (0x{a:02X}): " + (f"{s.position:8.2f} deg  {s.speed:6.2f} deg/s  {s.torque:6.2f} N m"
                                                  if s else "no answer"))
    return 0 if len(states) == 6 else 1


if __name__ == "__main__":
    sys.exit(main())
