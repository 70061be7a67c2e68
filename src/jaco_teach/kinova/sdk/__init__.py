"""The link through Kinova's communication-layer library, by role.

- :mod:`.abi`: return codes, the ``RS485_Message`` and ``EthernetCommConfig`` structures, byte copies;
- :mod:`.settings`: ``config/sdk_link.yaml`` on the one config reader;
- :mod:`.library`: finding and loading the ``.so``, binding its five functions;
- :mod:`.link`: :class:`~.link.SdkLink`, the :class:`~jaco_teach.kinova.link.Link` over it;
- :mod:`.probe`: read every joint once (the first-contact check; its command line is
  ``jaco_teach.nodes.sdk_probe``).

``jaco_teach.kinova.sdk_link`` keeps the older single-module names.
"""
