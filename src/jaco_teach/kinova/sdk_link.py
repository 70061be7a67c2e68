"""A :class:`~jaco_teach.kinova.link.Link` through Kinova's communication-layer library (RS-485 pass-through).

The code lives in :mod:`jaco_teach.kinova.sdk` (abi, settings, library, link, probe); this module keeps
its older names importable, and ``python -m jaco_teach.kinova.sdk_link`` runs the first-contact command
(``jaco_teach.nodes.sdk_probe``).

A lab's Jaco2 is reached over USB (or Ethernet) through Kinova's own shared library, which forwards
the 20-byte actuator messages onto the arm's internal RS-485 bus once ``OpenRS485_Activate`` was
called. This module loads that library with ctypes and carries the same :class:`Message` bytes the
python-can link carries, so the driver, the fake arm's protocol and everything above stay unchanged.

Symbols (plain C, found with dlsym; every one returns 1 = ``NO_ERROR_KINOVA`` on success):
USB ``InitCommunication()``, ``OpenRS485_Activate()``, ``OpenRS485_Write(RS485_Message*, int quantity,
int& sent)``, ``OpenRS485_Read(RS485_Message*, int quantity, int& received)``, ``CloseCommunication()``;
Ethernet: the same names prefixed ``Ethernet_Communication_``, started by
``Ethernet_Communication_InitCommunicationEthernet(EthernetCommConfig&)``. A C++ reference is a pointer
at the ABI level, so ``int&`` is bound as ``POINTER(c_int)`` and ``EthernetCommConfig&`` as a pointer.

Traffic pattern (as Kinova's examples and direct-actuator projects do it): writes go out in USB packets
of at most 3 messages; replies are read about 1.25 ms after a burst of writes. :meth:`SdkLink.send`
therefore queues messages and writes whole packets; :meth:`SdkLink.recv` writes any partial packet,
waits out the read delay, then polls the library into an internal queue until ``timeout``.
"""
from __future__ import annotations

import runpy

from .sdk.abi import (ERROR_NO_DEVICE_FOUND, ERROR_RS485_TIMEOUT, KINOVA_ERRORS, NO_ERROR_KINOVA,  # noqa: F401
                      RS485_MESSAGE_MAX_COUNT, EthernetCommConfig, RS485Message, inet_addr, kinova_error_name,
                      message_to_struct, struct_to_message)
from .sdk.library import (ETH_PREFIX, ETHERNET_LIBRARY_NAMES, USB_LIBRARY_NAMES, KinovaCommLibrary,  # noqa: F401
                          LibraryNotFound, SdkLinkError, library_candidates)
from .sdk.link import JOYSTICK_WARNING, ActivationRefused, DeviceNotFound, SdkLink, SdkLinkStats  # noqa: F401
from .sdk.probe import probe  # noqa: F401
from .sdk.settings import (EthernetSettings, SdkLinkConfig, load_sdk_link_config,  # noqa: F401
                           sdk_link_config_from_dict)

if __name__ == "__main__":
    # the command line is an entry point above the kinova layer; run it by name, not by import
    runpy.run_module("jaco_teach.nodes.sdk_probe", run_name="__main__", alter_sys=True)
