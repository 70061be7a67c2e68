"""Finding and loading Kinova's communication-layer library, with its five RS-485 functions bound.

``library_candidates`` lists where the ``.so`` is looked for (``library`` and ``search_dirs`` of
``config/sdk_link.yaml``, then the dynamic loader); :class:`KinovaCommLibrary` loads the first that exists
and refuses a library that lacks the RS-485 symbols (Kinova's command layer, say), naming what is missing.
"""
from __future__ import annotations

import ctypes
import os
from pathlib import Path
from typing import Sequence

from ..link import LinkError
from .abi import EthernetCommConfig, RS485Message
from .settings import SdkLinkConfig

USB_LIBRARY_NAMES = ("Kinova.API.CommLayerUbuntu.so", "USBCommLayerUbuntu.so")
ETHERNET_LIBRARY_NAMES = ("Kinova.API.EthCommLayerUbuntu.so", "EthCommLayerUbuntu.so")
"""File names Kinova's SDK and kinova-ros ship the communication layers under (x86_64 Linux)."""

ETH_PREFIX = "Ethernet_Communication_"


class SdkLinkError(LinkError):
    """Kinova's library failed or refused; the message says which call and what to check."""


class LibraryNotFound(SdkLinkError):
    """No usable communication-layer library; ``looked`` lists every place tried."""

    def __init__(self, message: str, looked: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.looked = list(looked)


def library_candidates(cfg: SdkLinkConfig) -> list[str]:
    """Paths (or bare names for the dynamic loader) tried in order for ``cfg``'s transport."""
    if cfg.library and ("/" in cfg.library):
        return [os.path.expanduser(cfg.library)]
    names = [cfg.library] if cfg.library else list(USB_LIBRARY_NAMES if cfg.transport == "usb"
                                                   else ETHERNET_LIBRARY_NAMES)
    return [str(Path(d) / n) for d in cfg.search_dirs for n in names] + names


class KinovaCommLibrary:
    """The loaded communication layer with its five functions bound (argument and return types set).

    ``transport``: ``'usb'`` or ``'ethernet'`` (selects the ``Ethernet_Communication_`` names).
    """

    def __init__(self, cdll: ctypes.CDLL, path: str, transport: str) -> None:
        self.cdll = cdll
        self.path = path
        self.transport = transport
        prefix = ETH_PREFIX if transport == "ethernet" else ""
        P_INT = ctypes.POINTER(ctypes.c_int)
        P_MSG = ctypes.POINTER(RS485Message)
        init_name = f"{ETH_PREFIX}InitCommunicationEthernet" if transport == "ethernet" else "InitCommunication"
        table = {
            "init": (init_name, [ctypes.POINTER(EthernetCommConfig)] if transport == "ethernet" else []),
            "activate": (prefix + "OpenRS485_Activate", []),
            "write": (prefix + "OpenRS485_Write", [P_MSG, ctypes.c_int, P_INT]),
            "read": (prefix + "OpenRS485_Read", [P_MSG, ctypes.c_int, P_INT]),
            "close": (prefix + "CloseCommunication", []),
        }
        missing = []
        for attr, (name, argtypes) in table.items():
            try:
                fn = getattr(cdll, name)
            except AttributeError:
                missing.append(name)
                continue
            fn.argtypes = argtypes
            fn.restype = ctypes.c_int
            setattr(self, attr, fn)
        if missing:
            raise LibraryNotFound(
                f"{path} does not export {', '.join(missing)}: it is not Kinova's {transport} communication layer "
                "(the command layer, e.g. USBCommandLayerUbuntu.so, lacks the RS-485 functions; check with "
                f"'nm -D --defined-only {path} | grep RS485')", [path])

    @classmethod
    def load(cls, cfg: SdkLinkConfig) -> "KinovaCommLibrary":
        """Find and load the library for ``cfg``; :class:`LibraryNotFound` lists every place tried."""
        looked, problems = [], []
        for cand in library_candidates(cfg):
            bare = "/" not in cand
            if not bare and not os.path.exists(cand):
                looked.append(cand)
                continue
            try:
                cdll = ctypes.CDLL(cand, mode=ctypes.RTLD_GLOBAL)
            except OSError as exc:
                looked.append(cand if not bare else f"{cand} (dynamic loader: LD_LIBRARY_PATH, ld.so.cache)")
                if not bare:
                    problems.append(f"{cand} exists but cannot be loaded: {exc}")
                continue
            return cls(cdll, cand, cfg.transport)
        why = ("; ".join(problems) + ". ") if problems else ""
        raise LibraryNotFound(
            f"Kinova's {cfg.transport} communication library was not found. {why}Looked in: {', '.join(looked)}. "
            "Install Kinova's Gen2 SDK (or copy the .so from kinova-ros' kinova_driver/lib/x86_64-linux-gnu) and "
            "set 'library' in config/sdk_link.yaml; see docs/real_arm.md", looked)
